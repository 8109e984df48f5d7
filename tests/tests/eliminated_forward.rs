//! A mechanism with no step decomposition, `solve forward;`: its forward kinematics
//! eliminated to one polynomial at build time, every real root an assembly mode. The planar
//! 3-RPR of Gosselin and Angeles on a virtual chain of its platform's pose
//! (`generated/models/planar_3rpr.dh`): degree 6.

use codegen::cas::{Atom, Q};
use dh_runtime::{ForwardBranch, NearOptions};
use tests::round_trip::{sign_change, Rng};

use generated::planar_3rpr::{Planar3Rpr as Rpr, Planar3RprParams as RprParams};

/// The largest difference, the angle on the circle.
fn gap(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (a[0] - b[0])
        .abs()
        .max((a[1] - b[1]).abs())
        .max(tests::angle_diff(a[2], b[2]))
}

fn closes(q: &[f64; 3], active: &[f64; 3], p: &RprParams) -> bool {
    let back = Rpr::actives(q, p);
    back.iter()
        .zip(active)
        .all(|(b, a)| (b - a).abs() <= 1e-12 * (1.0 + a.abs()))
}

fn pose(r: &mut Rng) -> [f64; 3] {
    [r.range(1.0, 9.0), r.range(1.0, 9.0), r.range(-3.1, 3.1)]
}

#[test]
fn the_3rpr_eliminates_to_degree_six() {
    assert_eq!(Rpr::FORWARD_DEGREE, 6);
    assert!(Rpr::FORWARD_ELIMINATION.contains("degree 6"));
    assert_eq!(
        Rpr::forward(&[5.0, 6.0, 7.0], &RprParams::default())
            .branches()
            .len(),
        6
    );
}

#[test]
fn every_pose_comes_back_among_the_modes_and_every_mode_closes_the_legs() {
    let p = RprParams::default();
    let mut rng = Rng(0xe11a_0001);
    let (mut far, mut misses, mut modes) = (0, 0, 0);
    for k in 0..1000 {
        let q = pose(&mut rng);
        let active = Rpr::actives(&q, &p);
        let sols = Rpr::forward(&active, &p);
        let mut nearest = f64::INFINITY;
        for (_, s) in sols.solutions() {
            assert!(
                closes(s, &active, &p),
                "sample {k}: {s:?} does not close the legs"
            );
            nearest = nearest.min(gap(s, &q));
            modes += 1;
        }
        // the distance from a type A singularity: det J_p over its size
        let scale = active.iter().fold(1.0f64, |m, a| m.max(*a));
        if Rpr::det_jp(&q, &p).abs() / scale.powi(3) > 1e-6 {
            far += 1;
            misses += usize::from(nearest > 1e-9);
        }
    }
    eprintln!("{far} far from a type A singularity, {misses} missed, {modes} modes");
    assert!(far >= 990 && misses <= 1, "{misses} of {far} missed");
}

#[test]
fn the_modes_are_those_newton_finds_from_many_starts() {
    let p = RprParams::default();
    let mut rng = Rng(0xe11a_0002);
    let mut most = 0;
    let options = NearOptions {
        max_iterations: 60,
        ..NearOptions::default()
    };
    for k in 0..200 {
        let q = pose(&mut rng);
        let active = Rpr::actives(&q, &p);
        let ours: Vec<[f64; 3]> = Rpr::forward(&active, &p)
            .solutions()
            .map(|(_, s)| *s)
            .collect();
        most = most.max(ours.len());
        // Newton from 300 random starts: every mode it reaches is one of ours
        let mut reached: Vec<[f64; 3]> = Vec::new();
        for _ in 0..300 {
            let guess = [
                rng.range(-15.0, 25.0),
                rng.range(-15.0, 25.0),
                rng.range(-3.2, 3.2),
            ];
            if let Ok(s) = Rpr::forward_near_with(&active, &guess, &p, &options) {
                if closes(&s.joints, &active, &p)
                    && !reached.iter().any(|r| gap(r, &s.joints) < 1e-7)
                {
                    reached.push(s.joints);
                }
            }
        }
        for r in &reached {
            assert!(
                ours.iter().any(|o| gap(o, r) < 1e-7),
                "sample {k}: Newton reached {r:?}, not among {ours:?}"
            );
        }
        assert!(reached.len() <= ours.len());
    }
    // some actuations have four or more real modes
    eprintln!("at most {most} modes");
    assert!(most >= 4, "at most {most} modes");
}

#[test]
fn missing_modes_are_reported_and_bad_actives_give_no_solution() {
    let p = RprParams::default();
    let sols = Rpr::forward(&[5.0, 6.0, 7.0], &p);
    let solved = sols.solutions().count();
    let infeasible = sols
        .iter()
        .filter(|b| matches!(b, ForwardBranch::Infeasible { unknown: "phi" }))
        .count();
    let degenerate = sols
        .iter()
        .filter(|b| matches!(b, ForwardBranch::Degenerate { .. }))
        .count();
    assert_eq!(solved + infeasible + degenerate, 6);
    // legs that cannot meet: no mode
    assert_eq!(Rpr::forward(&[0.1, 0.1, 0.1], &p).solutions().count(), 0);
    let nan = Rpr::forward(&[f64::NAN, 6.0, 7.0], &p);
    assert!(nan
        .iter()
        .all(|b| matches!(b, ForwardBranch::NotFinite { .. })));
    let huge = Rpr::forward(&[1e300, 6.0, 7.0], &p);
    assert_eq!(huge.solutions().count(), 0);
    // a negative length is no leg's: every branch infeasible
    let q = [4.0, 5.0, 0.3];
    let mut active = Rpr::actives(&q, &p);
    assert!(Rpr::forward(&active, &p).solutions().count() > 0);
    active[1] = -active[1];
    let negative = Rpr::forward(&active, &p);
    assert!(negative
        .iter()
        .all(|b| matches!(b, ForwardBranch::Infeasible { .. })));
}

#[test]
fn solve_forward_is_checked_where_it_is_written() {
    let serial = "chain S { convention: distal; columns: theta, d, a, alpha;
        joints { revolute q1; } table { q1, 0, 1, 0; } solve forward; }";
    let e = codegen::expand_declaration(serial).unwrap_err();
    assert!(e.message.contains("serial chain"), "{}", e.message);
    assert_eq!(&serial[e.offset..e.offset + e.len], "forward");
    // a mechanism of three unknown angles is not of the class eliminated: the reason
    let stewart = include_str!("../../generated/models/planar_3rpr.dh")
        .replace(
            "joints { prismatic x, y; revolute phi; }",
            "joints { prismatic x; revolute y, phi; }",
        )
        .replace("pi/2, y, 0, -pi/2;", "y, 0, 0, -pi/2;")
        .replace("solve forward;", "task { wy, wz, vx } solve forward;");
    let e = codegen::expand_declaration(&stewart).unwrap_err();
    assert!(
        e.message.contains("2 unknown angles, not one"),
        "{}",
        e.message
    );
    // declared steps and `solve forward;` together
    let both = include_str!("../../generated/models/planar_3rpr.dh").replace(
        "solve forward;",
        "solve forward; solve forward { phi from r1; }",
    );
    let e = codegen::expand_declaration(&both).unwrap_err();
    assert!(e.message.contains("one or the other"), "{}", e.message);
}

#[test]
fn forward_then_inverse_then_forward_comes_back_to_the_actives() {
    let p = RprParams::default();
    let mut rng = Rng(0xe11a_0003);
    let mut modes = 0;
    for k in 0..1000 {
        let active = Rpr::actives(&pose(&mut rng), &p);
        for (_, q) in Rpr::forward(&active, &p).solutions() {
            // each mode's pose, solved back: its joints among the inverse's, with its actives
            let t = Rpr::transform(q, &p);
            let back = Rpr::inverse(&t, &p);
            let found = back.solutions().any(|s| {
                gap(&s.joints, q) < 1e-9
                    && s.active
                        .iter()
                        .zip(&active)
                        .all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + b))
            });
            assert!(
                found,
                "sample {k}: mode {q:?} does not come back through the inverse"
            );
            modes += 1;
        }
    }
    assert!(modes > 2000, "{modes} modes");
}

dh_macro::dh_chain! {
    // a point on three distance legs of actuated length (a tripod, the way a Delta's
    // forearms meet): the point's position as three prismatic joints, no angle
    chain Tripod {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2x = 1, a3x = 0.3, a3y = 0.9, a3z = 0.1 }
        joints { prismatic x, y, z; }
        base: roty(pi/2);
        table {
            0,    x, 0, -pi/2;
            pi/2, y, 0, -pi/2;
            0,    z, 0, 0;
        }
        points {
            A1 in base = [0, 0, 0];
            A2 in base = [a2x, 0, 0];
            A3 in base = [a3x, a3y, a3z];
            P in end = [0, 0, 0];
        }
        legs { l1 = P - A1; l2 = P - A2; l3 = P - A3; }
        active { l1, l2, l3 }
        task { vx, vy, vz }
        solve forward;
    }
}

#[test]
fn a_point_on_three_legs_eliminates_to_degree_two_in_one_length() {
    assert_eq!(Tripod::FORWARD_DEGREE, 2);
    assert!(Tripod::FORWARD_ELIMINATION
        .starts_with("z from the real roots of a polynomial of degree 2 in z"));
    let p = TripodParams::default();
    let mut rng = Rng(0xe11a_0004);
    for k in 0..1000 {
        let q = [
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(0.3, 2.0),
        ];
        let active = Tripod::actives(&q, &p);
        let modes: Vec<[f64; 3]> = Tripod::forward(&active, &p)
            .solutions()
            .map(|(_, s)| *s)
            .collect();
        // the point and its mirror in the plane of the three anchors
        assert_eq!(modes.len(), 2, "sample {k}: {modes:?}");
        assert!(
            modes
                .iter()
                .any(|m| (0..3).all(|i| (m[i] - q[i]).abs() < 1e-9)),
            "sample {k}"
        );
        for m in &modes {
            let back = Tripod::actives(m, &p);
            assert!(back
                .iter()
                .zip(&active)
                .all(|(b, a)| (b - a).abs() <= 1e-12 * (1.0 + a)));
        }
    }
    // legs too short to meet: no mode, two infeasible branches
    let none = Tripod::forward(&[0.1, 0.1, 0.1], &p);
    assert!(none
        .iter()
        .all(|b| matches!(b, ForwardBranch::Infeasible { unknown: "z" })));
}

dh_macro::dh_chain! {
    // the 3-RPR with Rust keywords for names, and a parameter named as the tangent would be
    chain KeywordRpr {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2x = 10, tan_half_type = 3, a3x = 4, a3y = 9, b2x = 5, b3x = 2, b3y = 4 }
        joints { prismatic x, y; revolute type; }
        base: roty(pi/2);
        table {
            0,    x, 0, -pi/2;
            pi/2, y, 0, -pi/2;
            type,  0, 0, 0;
        }
        points {
            A1 in base = [0, 0, 0];
            A2 in base = [a2x, 0, 0];
            A3 in base = [a3x, a3y, 0];
            B1 in end = [0, 0, 0];
            B2 in end = [b2x, 0, 0];
            B3 in end = [b3x, b3y, 0];
        }
        legs { match = B1 - A1; r2 = B2 - A2; r3 = B3 - A3; }
        active { match, r2, r3 }
        solve forward;
        solve inverse;
    }
}

#[test]
fn keywords_and_a_parameter_named_as_the_tangent_do_not_disturb_the_elimination() {
    let (p, pk) = (RprParams::default(), KeywordRprParams::default());
    let q = [4.0, 5.0, 0.3];
    let active = Rpr::actives(&q, &p);
    let a: Vec<[f64; 3]> = Rpr::forward(&active, &p)
        .solutions()
        .map(|(_, s)| *s)
        .collect();
    let b: Vec<[f64; 3]> = KeywordRpr::forward(&active, &pk)
        .solutions()
        .map(|(_, s)| *s)
        .collect();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!(gap(x, y) < 1e-12, "{x:?} against {y:?}");
    }
    assert!(KeywordRpr::FORWARD_ELIMINATION.contains("tan_half_type_ = tan(type/2)"));
}

/// Near a type A singularity (two modes meeting: a double root of the univariate), at
/// distances from 1e-2 to 1e-10 along the angle: no NaN, every solved mode closing the legs,
/// the start found to 1e-6 down to 1e-6 from the set, and down to 1e-8 either found or
/// reported as a degenerate branch (the modes within rounding of each other). Nearer, the
/// rounding of the univariate's coefficients (about 1e-12 of their size) is more than the
/// depth of the double root, and the pair may read as complex: infeasible branches.
#[test]
fn near_a_type_a_singularity_the_branches_stay_typed_and_the_start_comes_back() {
    let p = RprParams::default();
    let mut rng = Rng(0xe11a_0005);
    let mut reported = Vec::new();
    let mut crossings = 0;
    while crossings < 20 {
        let q0 = pose(&mut rng);
        let det = |phi: f64| Rpr::det_jp(&[q0[0], q0[1], phi], &p);
        // a sign change of det J_p along phi, bisected to the singular angle
        let Some(a) = sign_change(det, -3.1, 0.1, 64) else {
            continue;
        };
        crossings += 1;
        for e in 1..=10 {
            let d = 10f64.powi(-e);
            let q = [q0[0], q0[1], a + d];
            let active = Rpr::actives(&q, &p);
            let sols = Rpr::forward(&active, &p);
            let mut nearest = f64::INFINITY;
            for b in sols.iter() {
                if let Some(s) = b.solved() {
                    assert!(s.iter().all(|x| x.is_finite()));
                    assert!(closes(s, &active, &p), "d = {d:e}: {s:?} does not close");
                    nearest = nearest.min(gap(s, &q));
                }
            }
            // nearer, the two modes are within rounding of each other: found, or reported as
            // meeting (degenerate), never dropped
            let meeting = sols
                .iter()
                .any(|b| matches!(b, ForwardBranch::Degenerate { unknown: "phi" }));
            assert!(
                nearest < 1e-6 || (e > 6 && meeting) || e > 8,
                "d = {d:e}: nearest mode {nearest:e} from the start, {:?}",
                sols.branches()
            );
            reported.push((d, nearest));
        }
    }
    for e in [2, 4, 6, 8, 10] {
        let d = 10f64.powi(-e);
        let worst = reported
            .iter()
            .filter(|(x, _)| *x == d)
            .map(|(_, n)| *n)
            .fold(0.0f64, f64::max);
        eprintln!("at {d:e} from the singular set: the start within {worst:e}");
    }
}

/// `p mod d` over the rationals (ascending coefficients, `d` with a nonzero leading one).
fn remainder(p: &[Q], d: &[Q]) -> Vec<Q> {
    let mut r = p.to_vec();
    let lead = d.last().cloned().unwrap_or_else(|| Q::from(1));
    while r.len() >= d.len() {
        let top = r.last().cloned().unwrap_or_else(|| Q::from(0));
        let shift = r.len() - d.len();
        let factor = &top / &lead;
        for (k, c) in d.iter().enumerate() {
            r[shift + k] = &r[shift + k] - &(&factor * c);
        }
        r.pop();
        while r.last().is_some_and(|c| *c == Q::from(0)) {
            r.pop();
        }
    }
    r
}

/// The number of distinct real roots of `p` (ascending, exact), by Sturm's theorem: the sign
/// changes of the Sturm sequence at minus infinity less those at plus infinity.
fn sturm_count(p: &[Q]) -> usize {
    let derivative: Vec<Q> = p
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| c * &Q::from(k as i64))
        .collect();
    let mut sequence = vec![p.to_vec(), derivative];
    while sequence.last().is_some_and(|s| s.len() > 1) {
        let n = sequence.len();
        let r = remainder(&sequence[n - 2], &sequence[n - 1]);
        if r.is_empty() {
            break;
        }
        sequence.push(r.into_iter().map(|c| -c).collect());
    }
    let changes = |at_plus: bool| {
        let signs: Vec<bool> = sequence
            .iter()
            .filter_map(|s| s.last().map(|lead| (lead.is_positive(), s.len() - 1)))
            .map(|(positive, degree)| positive == (at_plus || degree % 2 == 0))
            .collect();
        signs.windows(2).filter(|w| w[0] != w[1]).count()
    };
    changes(false) - changes(true)
}

/// The count of real modes against an exact one: the build step's univariate itself,
/// evaluated exactly at rational leg lengths (the parameters at their integer defaults), its
/// distinct real roots counted by Sturm's theorem over the rationals.
#[test]
fn the_number_of_modes_is_the_exact_number_of_real_roots() {
    let src = include_str!("../../generated/models/planar_3rpr.dh");
    let decl = codegen::model::parse_declaration(src).unwrap();
    let m = codegen::model::derive_mechanism(&decl.chains[0]).unwrap();
    let e = m.elimination.as_ref().expect("eliminated");
    assert_eq!(e.degree(), 6);
    let p = RprParams::default();
    let defaults: Vec<(String, Q)> = decl.chains[0]
        .parameters
        .iter()
        .map(|q| {
            (
                q.symbol.name().to_string(),
                Q::from(q.default.unwrap() as i64),
            )
        })
        .collect();
    let mut rng = Rng(0xe11a_0006);
    let (mut agree, mut total, mut most) = (0, 0, 0);
    for _ in 0..1000 {
        let r: [i64; 3] = std::array::from_fn(|_| (rng.range(16.0, 192.0)) as i64);
        let value = |name: &str| -> Q {
            match name {
                "r1" => Q::new(r[0].into(), 16.into()),
                "r2" => Q::new(r[1].into(), 16.into()),
                "r3" => Q::new(r[2].into(), 16.into()),
                other => defaults.iter().find(|(n, _)| n == other).unwrap().1.clone(),
            }
        };
        let exact: Vec<Q> = e
            .univariate
            .iter()
            .map(|c| {
                c.terms()
                    .iter()
                    .map(|(mono, q)| {
                        mono.factors().iter().fold(q.clone(), |acc, (a, k)| {
                            let Atom::Sym(s) = &*a.atom() else {
                                panic!("a coefficient reads {:?}", a.to_expr())
                            };
                            (0..*k).fold(acc, |x, _| &x * &value(s.name()))
                        })
                    })
                    .sum()
            })
            .collect();
        let mut exact = exact;
        while exact.last().is_some_and(|c| *c == Q::from(0)) {
            exact.pop();
        }
        let want = sturm_count(&exact);
        let active = r.map(|x| x as f64 / 16.0);
        let sols = Rpr::forward(&active, &p);
        let got = sols.solutions().count();
        total += 1;
        most = most.max(want);
        if got == want {
            agree += 1;
        } else {
            // only where two modes meet within rounding, and said so
            assert!(
                sols.iter()
                    .any(|b| matches!(b, ForwardBranch::Degenerate { .. })),
                "legs {active:?}: {got} modes, {want} real roots: {:?}",
                sols.branches()
            );
        }
    }
    eprintln!("{agree} of {total} agree exactly; up to {most} real roots");
    assert!(agree >= 999, "{agree} of {total}");
}
