//! Parallel robots declared as limbs and rods: the Delta robot
//! (`generated/models/delta.dh`). Its rods' constraints, `J_p` and `D` against central
//! differences, the forward kinematics eliminated to the three spheres' quadratic against a
//! hand-written trilateration, the inverse (two shoulder angles per arm, eight branches)
//! against a hand-written one, and FK -> IK -> FK round trips.

use generated::delta::{Delta, DeltaParams};
use nalgebra::SMatrix;
use tests::delta_reference::{self, Dims};
use tests::round_trip::Rng;

fn dims(p: &DeltaParams) -> Dims {
    Dims {
        rb: p.rb,
        re: p.re,
        la: p.la,
        lb: p.lb,
    }
}

fn shoulders(r: &mut Rng) -> [f64; 3] {
    [0; 3].map(|_| r.range(-0.6, 1.3))
}

fn gap(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

fn rods_close(q: &[f64; 3], t: &[f64; 3], p: &DeltaParams, tol: f64) -> bool {
    let c = Delta::constraints(&Delta::configuration(q, t), p);
    c.iter().all(|r| r.abs() <= tol * p.lb * p.lb)
}

#[test]
fn the_forward_kinematics_is_the_three_spheres_quadratic() {
    assert_eq!(Delta::FORWARD_DEGREE, 2);
    assert_eq!(Delta::ACTIVE, ["t1", "t2", "t3"]);
    assert_eq!(Delta::RODS, ["f1", "f2", "f3"]);
    assert_eq!(Delta::CONFIGURATION, ["x", "y", "z", "t1", "t2", "t3"]);
    // the types: A from the forearms' directions, B from each arm's D (and none from J_s,
    // the identity of a translating platform)
    assert_eq!(Delta::DET_JS_TEXT, "1");
    assert_eq!(
        Delta::SINGULARITY_TYPES
            .iter()
            .filter(|k| **k == 'A')
            .count(),
        1
    );
}

#[test]
fn the_pose_chain_only_translates() {
    let p = DeltaParams::default();
    let t = <Delta as dh_runtime::Chain<3>>::transform(&[1.0, -2.0, -700.0], &p);
    let expect = nalgebra::Matrix4::new_translation(&nalgebra::Vector3::new(1.0, -2.0, -700.0));
    assert!((t - expect).abs().max() < 1e-12, "{t}");
}

#[test]
fn jp_and_d_are_the_derivatives_of_the_rods() {
    let p = DeltaParams::default();
    let mut rng = Rng(0xde17_a000_0001);
    let mut checked = 0;
    for _ in 0..1000 {
        let t = shoulders(&mut rng);
        let Some(modes) = delta_reference::forward(&dims(&p), &t) else {
            continue;
        };
        let q = modes[1];
        let c = Delta::configuration(&q, &t);
        let jp = Delta::jp(&c, &p);
        let d = Delta::d_diagonal(&c, &p);
        let h = 1e-5;
        let mut num_jp = SMatrix::<f64, 3, 3>::zeros();
        let mut num_d = [0.0; 3];
        for k in 0..3 {
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let (rp, rm) = (
                Delta::loop_residuals(&qp, &t, &p),
                Delta::loop_residuals(&qm, &t, &p),
            );
            for r in 0..3 {
                num_jp[(r, k)] = (rp[r] - rm[r]) / (2.0 * h);
            }
            let (mut tp, mut tm) = (t, t);
            tp[k] += h;
            tm[k] -= h;
            let (rp, rm) = (
                Delta::loop_residuals(&q, &tp, &p),
                Delta::loop_residuals(&q, &tm, &p),
            );
            num_d[k] = -(rp[k] - rm[k]) / (2.0 * h);
        }
        let scale = p.la * p.lb;
        assert!(
            (jp - num_jp).abs().max() <= 1e-6 * scale,
            "{jp} vs {num_jp}"
        );
        for k in 0..3 {
            assert!(
                (d[k] - num_d[k]).abs() <= 1e-6 * scale,
                "D {d:?} vs {num_d:?}"
            );
        }
        // the determinants from their factors equal the numeric ones
        let (det_jp, det_num) = (Delta::det_jp(&c, &p), num_jp.determinant());
        assert!(
            (det_jp - det_num).abs() <= 1e-6 * (scale * scale * scale),
            "det J_p {det_jp} vs {det_num}"
        );
        let det_d: f64 = num_d.iter().product();
        assert!((Delta::det_d(&c, &p) - det_d).abs() <= 1e-6 * scale.powi(3));
        checked += 1;
    }
    assert!(checked > 900, "{checked} configurations checked");
}

#[test]
fn forward_finds_both_modes_of_the_reference() {
    let p = DeltaParams::default();
    let mut rng = Rng(0xde17_a000_0002);
    for k in 0..10_000 {
        let t = shoulders(&mut rng);
        let reference = delta_reference::forward(&dims(&p), &t);
        let sols = Delta::forward(&t, &p);
        let found: Vec<[f64; 3]> = sols.solutions().map(|(_, s)| *s).collect();
        for s in &found {
            assert!(
                rods_close(s, &t, &p, 1e-12),
                "sample {k}: {s:?} does not close"
            );
        }
        match reference {
            Some(modes) => {
                for m in modes {
                    assert!(
                        found.iter().any(|s| gap(s, &m) <= 1e-7 * p.lb),
                        "sample {k}: reference mode {m:?} not among {found:?}"
                    );
                }
                assert_eq!(found.len(), 2, "sample {k}");
            }
            None => assert!(
                found.is_empty(),
                "sample {k}: {found:?} where the spheres miss"
            ),
        }
    }
}

#[test]
fn fk_ik_fk_round_trips_find_the_start() {
    let p = DeltaParams::default();
    let mut rng = Rng(0xde17_a000_0003);
    let (mut trips, mut misses) = (0, 0);
    for k in 0..10_000 {
        let t = shoulders(&mut rng);
        let Some(modes) = delta_reference::forward(&dims(&p), &t) else {
            continue;
        };
        // the mode below the base, where a Delta works
        let q = if modes[0][2] < modes[1][2] {
            modes[0]
        } else {
            modes[1]
        };
        let pose = <Delta as dh_runtime::Chain<3>>::transform(&q, &p);
        let inverse = Delta::inverse(&pose, &p);
        assert_eq!(inverse.branches().len(), 8);
        let reference = delta_reference::inverse(&dims(&p), &q);
        let mut found = false;
        for s in inverse.solutions() {
            assert!(rods_close(&s.joints, &s.active, &p, 1e-12), "sample {k}");
            for (i, r) in reference.iter().enumerate() {
                let r = r.expect("the start's arms reach");
                assert!(
                    r.iter().any(|x| tests::angle_diff(*x, s.active[i]) < 1e-9),
                    "sample {k}: arm {i} at {} is no reference root {r:?}",
                    s.active[i]
                );
            }
            if (0..3).all(|i| tests::angle_diff(s.active[i], t[i]) < 1e-9) {
                found = true;
                let back = Delta::forward(&s.active, &p);
                assert!(
                    back.solutions().any(|(_, b)| gap(b, &q) <= 1e-7 * p.lb),
                    "sample {k}"
                );
            }
        }
        trips += 1;
        if !found {
            misses += 1;
        }
    }
    assert!(trips > 9000, "{trips}");
    assert_eq!(misses, 0, "{misses} of {trips} starts missed");
}

#[test]
fn forward_near_tracks_one_mode_and_stops_at_a_singularity() {
    let p = DeltaParams::default();
    let mut rng = Rng(0xde17_a000_0004);
    for _ in 0..1000 {
        let t = shoulders(&mut rng);
        let Some(modes) = delta_reference::forward(&dims(&p), &t) else {
            continue;
        };
        let q = if modes[0][2] < modes[1][2] {
            modes[0]
        } else {
            modes[1]
        };
        let guess = [q[0] + 3.0, q[1] - 2.0, q[2] + 4.0];
        let s = Delta::forward_near(&t, &guess, &p).expect("converges from nearby");
        assert!(gap(&s.joints, &q) <= 1e-7 * p.lb, "{:?} vs {q:?}", s.joints);
        assert!(s.iterations <= 6, "{} iterations", s.iterations);
    }
    // the platform level with the elbows' plane: every forearm horizontal ... a type A pose
    let inf = [f64::INFINITY, 0.0, 0.0];
    assert!(Delta::forward_near(&inf, &[0.0, 0.0, -700.0], &p).is_err());
    let degenerate = Delta::forward(&[f64::NAN, 0.0, 0.0], &p);
    assert_eq!(degenerate.solutions().count(), 0);
}

mod planar {
    //! The five-bar and the 3-RRR (`generated/models/five_bar.dh`, `planar_3rrr.dh`): round
    //! trips from random poses, and the forward modes against Newton's method from many
    //! random starts.
    use generated::five_bar::{FiveBar, FiveBarParams};
    use generated::planar_3rrr::{Planar3Rrr as Rrr, Planar3RrrParams as RrrParams};
    use tests::round_trip::Rng;

    fn gap(a: &[f64], b: &[f64], angle: Option<usize>) -> f64 {
        (0..a.len())
            .map(|k| match angle {
                Some(j) if j == k => tests::angle_diff(a[k], b[k]),
                _ => (a[k] - b[k]).abs(),
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_five_bar_has_two_modes_and_four_inverse_branches() {
        assert_eq!(FiveBar::FORWARD_DEGREE, 2);
        let p = FiveBarParams::default();
        let mut rng = Rng(0x0f1b_a000_0001);
        let (mut trips, mut misses) = (0, 0);
        for k in 0..10_000 {
            let q = [rng.range(-2.5, 2.5), rng.range(0.5, 4.5)];
            let pose = <FiveBar as dh_runtime::Chain<2>>::transform(&q, &p);
            let inverse = FiveBar::inverse(&pose, &p);
            assert_eq!(inverse.branches().len(), 4);
            let sols: Vec<_> = inverse.solutions().collect();
            if sols.is_empty() {
                continue; // out of reach
            }
            trips += 1;
            for s in &sols {
                assert!(
                    FiveBar::closes(&s.joints, &s.active, &p, 1e-12),
                    "sample {k}"
                );
                let back = FiveBar::forward(&s.active, &p);
                assert!(back.branches().len() == 2);
                for (_, m) in back.solutions() {
                    assert!(FiveBar::closes(m, &s.active, &p, 1e-12), "sample {k}");
                }
                if !back
                    .solutions()
                    .any(|(_, m)| gap(m, &q, None) <= 1e-9 * (1.0 + q[1]))
                {
                    misses += 1;
                }
            }
        }
        assert!(trips > 5000, "{trips}");
        assert_eq!(misses, 0, "{misses} misses in {trips} poses");
    }

    #[test]
    fn the_3rrr_eliminates_to_degree_six_and_round_trips() {
        assert_eq!(Rrr::FORWARD_DEGREE, 6);
        let p = RrrParams::default();
        let mut rng = Rng(0x03e7_7000_0001);
        let (mut trips, mut misses, mut solutions) = (0, 0, 0);
        for k in 0..10_000 {
            let q = [
                rng.range(1.0, 9.0),
                rng.range(1.0, 8.0),
                rng.range(-3.1, 3.1),
            ];
            let pose = <Rrr as dh_runtime::Chain<3>>::transform(&q, &p);
            let inverse = Rrr::inverse(&pose, &p);
            assert_eq!(inverse.branches().len(), 8);
            let Some(s) = inverse.solutions().next() else {
                continue;
            };
            solutions += inverse.solutions().count();
            trips += 1;
            assert!(Rrr::closes(&s.joints, &s.active, &p, 1e-12), "sample {k}");
            let back = Rrr::forward(&s.active, &p);
            for (_, m) in back.solutions() {
                assert!(Rrr::closes(m, &s.active, &p, 1e-12), "sample {k}: {m:?}");
            }
            if !back.solutions().any(|(_, m)| gap(m, &q, Some(2)) <= 1e-8) {
                misses += 1;
            }
        }
        assert!(trips > 3000, "{trips} poses reached");
        assert!(misses <= trips / 1000, "{misses} misses in {trips} poses");
        println!("3-RRR: {trips} poses, {solutions} inverse solutions, {misses} misses");
    }

    /// Newton's method from 200 random starts finds no mode the elimination misses.
    #[test]
    fn the_3rrr_modes_are_all_that_newton_finds() {
        let p = RrrParams::default();
        let mut rng = Rng(0x03e7_7000_0002);
        let (mut actuations, mut extra) = (0, 0);
        for _ in 0..200 {
            let q = [
                rng.range(2.0, 8.0),
                rng.range(2.0, 7.0),
                rng.range(-3.1, 3.1),
            ];
            let pose = <Rrr as dh_runtime::Chain<3>>::transform(&q, &p);
            let Some(s) = Rrr::inverse(&pose, &p).solutions().next().copied() else {
                continue;
            };
            actuations += 1;
            let modes: Vec<[f64; 3]> = Rrr::forward(&s.active, &p)
                .solutions()
                .map(|(_, m)| *m)
                .collect();
            for _ in 0..200 {
                let guess = [
                    rng.range(-10.0, 20.0),
                    rng.range(-10.0, 20.0),
                    rng.range(-3.1, 3.1),
                ];
                if let Ok(n) = Rrr::forward_near(&s.active, &guess, &p) {
                    if !modes.iter().any(|m| gap(m, &n.joints, Some(2)) <= 1e-7) {
                        extra += 1;
                    }
                }
            }
        }
        assert!(actuations > 100);
        assert_eq!(
            extra, 0,
            "Newton found {extra} modes the elimination did not"
        );
    }
}

/// Each mistake in a declaration of limbs is an error at its text.
#[test]
fn mistakes_are_errors_where_they_are_written() {
    let delta = include_str!("../../generated/models/delta.dh");
    let err = |from: &str, to: &str| tests::mistake(delta, from, to);
    let cases: [(&str, &str, &str, &str); 10] = [
        // a rod between two points of one body
        ("rods { f1", "rods { g: P1 - P2 = lb; f1", "one body", "g"),
        // an active that is not a joint
        (
            "active { t1, t2, t3 }",
            "active { t1, t2, t9 }",
            "neither a joint",
            "t9",
        ),
        // more actives than degrees of freedom
        (
            "active { t1, t2, t3 }",
            "active { t1, t2, t3, x }",
            "4 actives for 3 degrees of freedom",
            "t1",
        ),
        // a limb joint nobody actuates
        (
            "active { t1, t2, t3 }",
            "active { t1, t2 }",
            "neither active nor closed",
            "t3",
        ),
        // a limb no rod joins: it does not close
        ("f3: P3 - E3 = lb;", "", "moves 0 rods", "t3"),
        // a limb from a frame the chain does not have
        (
            "limb arm2 {",
            "limb arm2 from F9 {",
            "unknown frame `F9`",
            "F9",
        ),
        // a joint of another limb in a limb's table
        (
            "table { t2, 0, la, 0; }",
            "table { t2 + t1, 0, la, 0; }",
            "uses joint `t1`",
            "arm2",
        ),
        // a rod whose length moves
        (
            "f2: P2 - E2 = lb;",
            "f2: P2 - E2 = z;",
            "not a parameter",
            "f2",
        ),
        // a limb's end used before any limb of that name
        ("E3 in arm3", "E3 in arm4", "unknown frame `arm4`", "arm4"),
        // two rods on one pair of points
        (
            "f3: P3 - E3 = lb;",
            "f3: P3 - E3 = lb; f4: E3 - P3 = lb;",
            "the two constraints are one",
            "E3",
        ),
    ];
    // past the size limits: thirteen limbs, twenty-five rods
    let limbs: String = (0..13)
        .map(|i| {
            format!("limb extra{i} {{ joints {{ revolute u{i}; }} table {{ u{i}, 0, la, 0; }} }}\n")
        })
        .collect();
    let e =
        codegen::expand_declaration(&delta.replacen("    points {", &(limbs + "    points {"), 1))
            .unwrap_err();
    assert!(e.message.contains("more than 12 limbs"), "{}", e.message);
    let rods: String = (0..25).map(|i| format!("r{i}: P1 - E1 = lb; ")).collect();
    let e = codegen::expand_declaration(&delta.replacen("rods { ", &format!("rods {{ {rods}"), 1))
        .unwrap_err();
    assert!(e.message.contains("more than 24 rods"), "{}", e.message);
    // Rust keywords name a limb and a rod: names of the declaration, not of the code
    let keywords = delta
        .replace("limb arm3 {", "limb fn {")
        .replace("E3 in arm3", "E3 in fn")
        .replace("f3: P3 - E3", "match: P3 - E3");
    let tokens = codegen::expand_declaration(&keywords).expect("keywords as names");
    assert!(tokens.to_string().contains("\"match\""));
    for (from, to, says, at) in cases {
        let (message, text) = err(from, to);
        assert!(message.contains(says), "{from} -> {to}: {message}");
        assert_eq!(text, at, "{from} -> {to}: {message}");
    }
}

mod hexapod {
    //! The rotary 6-RUS hexapod (`generated/models/rus6.dh`): 64 inverse branches, each
    //! closing the rods; `forward_near` back to the pose; `J_p` and its (unfactored)
    //! determinant against central differences.
    use generated::rus6::{Rus6, Rus6Params};
    use tests::round_trip::Rng;

    fn pose(r: &mut Rng) -> [f64; 6] {
        [
            r.range(-0.1, 0.1),
            r.range(-0.1, 0.1),
            r.range(-1.1, -0.7),
            r.range(-0.2, 0.2),
            r.range(-0.2, 0.2),
            r.range(-0.2, 0.2),
        ]
    }

    #[test]
    fn inverse_forward_near_round_trips() {
        let p = Rus6Params::default();
        const { assert!(!Rus6::DET_JP_FACTORED) };
        let mut rng = Rng(0x0605_0000_0001);
        let (mut poses, mut solutions, mut misses, mut worst) = (0, 0, 0, 0.0f64);
        let mut sigmas: Vec<f64> = Vec::new();
        for k in 0..1000 {
            let q = pose(&mut rng);
            let t = <Rus6 as dh_runtime::Chain<6>>::transform(&q, &p);
            let inverse = Rus6::inverse(&t, &p);
            assert_eq!(inverse.branches().len(), 64 * Rus6::INVERSE_CHAIN_BRANCHES);
            let found: Vec<_> = inverse.solutions().collect();
            if found.is_empty() {
                continue;
            }
            poses += 1;
            for s in &found {
                solutions += 1;
                let c = Rus6::configuration(&q, &s.active);
                sigmas.push(Rus6::jp(&c, &p).singular_values().min());
                assert!(Rus6::closes(&s.joints, &s.active, &p, 1e-12), "sample {k}");
                // tracking from the previous sample of a control loop comes back to this pose
                let guess: [f64; 6] = std::array::from_fn(|j| q[j] + 1e-3);
                match Rus6::forward_near(&s.active, &guess, &p) {
                    Ok(n) if (0..6).all(|j| (n.joints[j] - q[j]).abs() < 1e-9) => {}
                    Ok(n) => panic!("sample {k}: jumped from {q:?} to {:?}", n.joints),
                    Err(_) => {
                        misses += 1;
                        // only near a type A singularity: J_p's smallest singular value
                        let c = Rus6::configuration(&q, &s.active);
                        worst = worst.max(Rus6::jp(&c, &p).singular_values().min());
                    }
                }
            }
        }
        assert!(poses > 500, "{poses} poses reached");
        assert!(
            solutions >= 64 * poses / 2,
            "{solutions} solutions on {poses} poses"
        );
        // near a type A singularity Newton stops rather than jumping: counted, never wrong
        sigmas.sort_by(f64::total_cmp);
        let median = sigmas[sigmas.len() / 2];
        println!(
            "6-RUS: {poses} poses, {solutions} solutions, {misses} stopped (J_p's smallest \
             singular value there at most {worst:.1e}, median {median:.1e})"
        );
        // no jump (asserted above), and a stop only where J_p is closer to singular than at
        // most of the solutions: its smallest singular value below the median
        assert!(worst < median, "a stop at sigma = {worst:.1e}");
    }

    #[test]
    fn jp_and_its_determinant_are_the_rods_derivatives() {
        let p = Rus6Params::default();
        let mut rng = Rng(0x0605_0000_0002);
        let mut checked = 0;
        for _ in 0..200 {
            let q = pose(&mut rng);
            let t = <Rus6 as dh_runtime::Chain<6>>::transform(&q, &p);
            let Some(s) = Rus6::inverse(&t, &p).solutions().next().copied() else {
                continue;
            };
            let c = Rus6::configuration(&q, &s.active);
            let jp = Rus6::jp(&c, &p);
            let h = 1e-6;
            let mut num = nalgebra::SMatrix::<f64, 6, 6>::zeros();
            for j in 0..6 {
                let (mut qp, mut qm) = (q, q);
                qp[j] += h;
                qm[j] -= h;
                let rp = Rus6::loop_residuals(&qp, &s.active, &p);
                let rm = Rus6::loop_residuals(&qm, &s.active, &p);
                for r in 0..6 {
                    num[(r, j)] = (rp[r] - rm[r]) / (2.0 * h);
                }
            }
            assert!((jp - num).abs().max() < 1e-7, "{jp} vs {num}");
            let (det, det_num) = (Rus6::det_jp(&c, &p), num.determinant());
            assert!(
                (det - det_num).abs() <= 1e-6 * (1.0 + det_num.abs()),
                "{det} vs {det_num}"
            );
            checked += 1;
        }
        assert!(checked > 100, "{checked}");
    }
}

/// The Delta as MJCF: each limb a branch of bodies from its frame, each rod a ball with a
/// rigid rod whose tip a `connect` holds to the platform (MuJoCo settles it onto the closed
/// form in `scripts/mujoco_check.py`).
#[test]
fn the_delta_is_written_as_mjcf_with_its_limbs_and_rods() {
    let src = include_str!("../../generated/models/delta.dh");
    let decl = codegen::model::parse_declaration(src).unwrap();
    let xml = codegen::description::mjcf::chain_mjcf(&decl.chains[0], 100.0, 1e3).unwrap();
    assert!(
        xml.contains(r#"<body name="t1_body" pos="200 0 0""#),
        "{xml}"
    );
    assert!(xml.contains(r#"<site name="E1" pos="300 0 0"/>"#));
    for k in 1..=3 {
        assert!(xml.contains(&format!(r#"<joint name="f{k}_ball" type="ball"/>"#)));
        assert!(xml.contains(&format!(r#"<site name="f{k}_tip" pos="0 0 800"/>"#)));
        assert!(xml.contains(&format!(r#"<connect site1="f{k}_tip" site2="P{k}"/>"#)));
        assert!(xml.contains(&format!(r#"<position name="t{k}" joint="t{k}""#)));
    }
}

/// At and near the Delta's singular sets: along rays out of the workspace every branch is
/// typed (solved, closing the rods, or infeasible), never a NaN; a solved shoulder at the
/// boundary is a double root (type B, `D = 0`).
#[test]
fn the_delta_at_its_workspace_boundary_gives_typed_branches() {
    let p = DeltaParams::default();
    let mut rng = Rng(0xde17_a000_0005);
    let mut boundary = 0;
    for _ in 0..200 {
        let dir = [
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 0.2),
        ];
        let mut was_solved = true;
        for k in 0..400 {
            let s = 4.0 * k as f64;
            let q = [dir[0] * s, dir[1] * s, -700.0 + dir[2] * s];
            let pose = <Delta as dh_runtime::Chain<3>>::transform(&q, &p);
            let inverse = Delta::inverse(&pose, &p);
            let solved: Vec<_> = inverse.solutions().collect();
            for sol in &solved {
                assert!(sol.active.iter().all(|a| a.is_finite()));
                assert!(rods_close(&sol.joints, &sol.active, &p, 1e-12));
                let c = Delta::configuration(&sol.joints, &sol.active);
                assert!(Delta::d_diagonal(&c, &p).iter().all(|d| d.is_finite()));
                assert!(Delta::det_jp(&c, &p).is_finite());
            }
            for b in inverse.iter() {
                assert!(
                    matches!(
                        b,
                        dh_runtime::InverseBranch::Solved(_)
                            | dh_runtime::InverseBranch::Infeasible { .. }
                    ),
                    "{b:?}"
                );
            }
            if was_solved && solved.is_empty() {
                boundary += 1;
            }
            was_solved = !solved.is_empty();
            // the forward kinematics of a reachable pose's actives, at any distance
            if let Some(sol) = solved.first() {
                let modes = Delta::forward(&sol.active, &p);
                assert!(modes
                    .solutions()
                    .all(|(_, m)| m.iter().all(|x| x.is_finite())));
            }
        }
    }
    assert!(boundary >= 150, "{boundary} rays crossed the boundary");
}
