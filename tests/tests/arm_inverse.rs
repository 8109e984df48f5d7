//! The closed-form inverse of five industrial arms, derived from their tables alone.
#![forbid(unsafe_code)]

use dh_runtime::{ArmPlan, ArmStep, InverseBranch, InverseError, InverseOptions, Mirror};
use generated::article_limb::{ReferenceLimb, ReferenceLimbParams};
use generated::irb140::{Irb140, Irb140Params};
use generated::kr5::{Kr5, Kr5Params};
use generated::puma560::{Puma560, Puma560Params};
use generated::stanford::{Stanford, StanfordParams};
use generated::ur10::{Ur10, Ur10Params};
use generated::ur3::{Ur3, Ur3Params};
use generated::ur5::{Ur5, Ur5Params};
use std::f64::consts::PI;
use tests::arm_round_trip::{arm_round_trip, singular_distance, ArmRun, FILTER};
use tests::round_trip::Rng;

const SAMPLES: usize = 100_000;

fn angles(r: &mut Rng) -> [f64; 6] {
    std::array::from_fn(|_| r.range(-PI, PI))
}

/// Prints the run and checks it: a handful of misses at most (each within 1e-6 of a singular
/// set, the filtered samples having none), and at least `per_pose` solutions per pose on
/// average. Every genuine solution satisfies every equation, so it is on some branch; fewer
/// than 8 is the geometry (with a shoulder offset, or for the UR arms, the second shoulder
/// solution is out of reach for part of the workspace), and the bound catches a branch lost.
fn report(name: &str, run: &ArmRun, per_pose: f64) {
    eprintln!(
        "{name}: {} samples, {} misses (worst {:.1e}); {} at least 1e-6 from a singular set, {} misses (worst {:.1e}); {:.2} solutions per pose",
        run.samples,
        run.misses,
        run.worst,
        run.filtered,
        run.filtered_misses,
        run.filtered_worst,
        run.solutions as f64 / run.samples as f64
    );
    assert!(run.misses <= 5, "{name}: {run:?}");
    assert!(
        run.solutions as f64 >= per_pose * run.samples as f64,
        "{name}: {run:?}"
    );
}

#[test]
fn puma560_round_trip() {
    let run = arm_round_trip::<Puma560>(1, SAMPLES, 1.0, angles, &Puma560Params::default());
    report("PUMA 560", &run, 8.0);
}

#[test]
fn irb140_round_trip() {
    let run = arm_round_trip::<Irb140>(2, SAMPLES, 1.0, angles, &Irb140Params::default());
    report("IRB 140", &run, 7.3);
}

#[test]
fn kr5_round_trip() {
    let run = arm_round_trip::<Kr5>(3, SAMPLES, 1.5, angles, &Kr5Params::default());
    report("KR5", &run, 7.1);
}

#[test]
fn stanford_round_trip() {
    let sample = |r: &mut Rng| {
        let mut q = angles(r);
        q[2] = r.range(0.3048, 1.27);
        q
    };
    let run = arm_round_trip::<Stanford>(4, SAMPLES, 1.5, sample, &StanfordParams::default());
    report("Stanford", &run, 8.0);
}

#[test]
fn ur3_and_ur10_round_trips() {
    let run = arm_round_trip::<Ur3>(8, 20_000, 0.6, angles, &Ur3Params::default());
    report("UR3", &run, 6.75);
    let run = arm_round_trip::<Ur10>(9, 20_000, 1.5, angles, &Ur10Params::default());
    report("UR10", &run, 7.15);
}

#[test]
fn ur5_round_trip() {
    let run = arm_round_trip::<Ur5>(5, SAMPLES, 1.0, angles, &Ur5Params::default());
    report("UR5", &run, 7.1);
}

/// The article's reference limb (`article_limb.dh`), whose last two rows undo its fourth and
/// fifth joints: the rotation gives `theta1..theta3`, the translation `theta4, theta5, L4`, found
/// from the table as for any arm (each joint in two rows), with both signs of `L4`.
#[test]
fn the_reference_limb_round_trips() {
    let sample = |r: &mut Rng| {
        let mut q = angles(r);
        q[5] = r.range(40.0, 80.0);
        q
    };
    let p = ReferenceLimbParams::default();
    let run = arm_round_trip::<ReferenceLimb>(10, 20_000, 100.0, sample, &p);
    report("reference limb", &run, 7.9);
    assert_eq!(ReferenceLimb::INVERSE_PLAN.steps.len(), 6);
}

/// PUMA 560 joint limits (Robotics Toolbox for Python, `Puma560.py`), in radians.
const PUMA_LIMITS: [(f64, f64); 6] = [
    (-2.792_526_803_190_927, 2.792_526_803_190_927),
    (-1.919_862_177_193_762_6, 1.919_862_177_193_762_6),
    (-0.907_571_211_037_051_4, 4.014_257_279_586_958),
    (-4.642_575_810_304_916, 1.745_329_251_994_33),
    (-1.745_329_251_994_33, 1.745_329_251_994_33),
    (-4.642_575_810_304_916, 4.642_575_810_304_916),
];

fn angle_close(a: f64, b: f64) -> bool {
    tests::angle_diff(a, b) < 1e-9
}

#[test]
fn a_generic_puma_pose_has_eight_distinct_solutions() {
    let p = Puma560Params::default();
    let q = [0.3, -0.5, 0.4, 0.7, 1.1, -0.2];
    let t = Puma560::transform(&q, &p);
    let ik = Puma560::inverse(&t, &p);
    assert_eq!(ik.branches().len(), 8);
    assert_eq!(ik.configurations(), 8);
    assert!(ik.iter().all(|b| matches!(b, InverseBranch::Solved(_))));
    // the wrist flip of each arm configuration: q4 + pi, -q5, q6 + pi
    let found: Vec<[f64; 6]> = ik.solutions().map(|s| s.joints).collect();
    let flip = [q[0], q[1], q[2], q[3] + PI, -q[4], q[5] + PI];
    for want in [q, flip] {
        assert!(found
            .iter()
            .any(|s| (0..6).all(|k| angle_close(s[k], want[k]))));
    }
}

#[test]
fn at_the_wrist_singularity_the_sum_or_difference_of_the_wrist_angles_is_determined() {
    let p = Puma560Params::default();
    for (q5, sign) in [(0.0, 1.0), (PI, -1.0)] {
        let q = [0.3, -0.5, 0.4, 0.7, q5, -0.2];
        let t = Puma560::transform(&q, &p);
        let ik = Puma560::inverse(&t, &p);
        let coupled: Vec<_> = ik.coupled().copied().collect();
        assert!(!coupled.is_empty(), "{:?}", ik.branches());
        for c in &coupled {
            assert_eq!(c.free, "q4");
            // q5 = 0: q4 + q6 is fixed; q5 = pi: q4 - q6
            assert_eq!(c.determined(&Puma560::JOINTS), Some(("q6", sign)), "{c:?}");
            let s = c.solution.joints;
            assert!((Puma560::transform(&s, &p) - t).abs().max() < 1e-9);
            assert_eq!(s[3], 0.0, "the free joint takes zero without a preference");
        }
        let found = coupled.iter().any(|c| {
            let s = c.solution.joints;
            angle_close(s[3] + sign * s[5], q[3] + sign * q[5])
        });
        assert!(found, "{coupled:?}");
        // with the start preferred, the free joint takes its value and the start comes back
        let options = InverseOptions {
            preferred: Some(q),
            ..InverseOptions::default()
        };
        let ik = Puma560::inverse_with(&t, &p, &options);
        assert!(ik
            .solutions()
            .any(|s| (0..6).all(|k| angle_close(s.joints[k], q[k]))));
    }
}

#[test]
fn a_pose_out_of_reach_is_infeasible_on_every_branch() {
    let p = Puma560Params::default();
    let mut t = Puma560::transform(&[0.0; 6], &p);
    t[(0, 3)] = 5.0;
    let ik = Puma560::inverse(&t, &p);
    assert!(ik
        .iter()
        .all(|b| matches!(b, InverseBranch::Infeasible { .. })));
    assert!(matches!(
        ik.into_result(),
        Err(InverseError::Infeasible { .. })
    ));
}

#[test]
fn limits_and_a_preferred_configuration_choose_among_the_solutions() {
    let p = Puma560Params::default();
    let q = [0.3, -0.5, 0.4, 0.7, 1.1, -0.2];
    let t = Puma560::transform(&q, &p);
    let options = InverseOptions {
        limits: Some(PUMA_LIMITS),
        ..InverseOptions::default()
    };
    let ik = Puma560::inverse_with(&t, &p, &options);
    let outside = ik
        .iter()
        .filter(|b| matches!(b, InverseBranch::OutOfRange { .. }))
        .count();
    assert!(outside > 0 && outside < 8, "{:?}", ik.branches());
    for s in ik.solutions() {
        assert!(s
            .joints
            .iter()
            .zip(&PUMA_LIMITS)
            .all(|(x, (lo, hi))| (lo..=hi).contains(&x)));
    }
    // a preferred configuration past a turn: each angle is the representative nearest it
    let turned = q.map(|x| x + 2.0 * PI);
    let options = InverseOptions {
        preferred: Some(turned),
        ..InverseOptions::default()
    };
    let ik = Puma560::inverse_with(&t, &p, &options);
    let near = ik.nearest(&turned, &Puma560::REVOLUTE).unwrap();
    assert!((0..6).all(|k| (near.joints[k] - turned[k]).abs() < 1e-9));
}

#[test]
fn a_matrix_that_is_not_a_rotation_is_refused() {
    let p = Puma560Params::default();
    let mut t = Puma560::transform(&[0.1; 6], &p);
    t[(0, 0)] *= 1.1;
    let ik = Puma560::inverse(&t, &p);
    assert!(ik.iter().all(|b| matches!(b, InverseBranch::NotRigid(_))));
}

#[test]
fn the_stanford_arm_reports_its_negative_extensions_out_of_range() {
    let p = StanfordParams::default();
    let q = [0.4, -0.9, 0.8, 0.3, 0.7, -1.2];
    let t = Stanford::transform(&q, &p);
    let mut limits = [(-PI, PI); 6];
    limits[2] = (0.3048, 1.27);
    let options = InverseOptions {
        limits: Some(limits),
        ..InverseOptions::default()
    };
    let ik = Stanford::inverse_with(&t, &p, &options);
    let solved: Vec<_> = ik.solutions().collect();
    assert_eq!(solved.len(), 4, "{:?}", ik.branches());
    assert!(ik.iter().any(|b| matches!(
        b,
        InverseBranch::OutOfRange { active: "d3", value } if *value < 0.0
    )));
}

#[test]
fn the_ur5_wrist_singularity_gives_one_consistent_solution() {
    let p = Ur5Params::default();
    let q = [0.3, -0.5, 0.4, 0.7, 0.0, -0.2];
    let t = Ur5::transform(&q, &p);
    let ik = Ur5::inverse(&t, &p);
    let coupled: Vec<_> = ik.coupled().copied().collect();
    assert!(!coupled.is_empty(), "{:?}", ik.branches());
    for c in coupled {
        assert!((Ur5::transform(&c.solution.joints, &p) - t).abs().max() < 1e-9);
        // moving the free joint moves others with it
        assert!(
            c.moves.iter().filter(|m| m.abs() > 1e-6).count() >= 2,
            "{c:?}"
        );
    }
}

/// The Kinova Jaco as Robotics Toolbox declares it (two 60-degree twists in the wrist): no
/// closed form, and the general elimination's determinant vanishes identically on it.
const SIXTY_DEGREE_WRIST: &str = "
chain Jaco {
    convention: distal;
    columns: theta, d, a, alpha;
    parameters { d1 = 0.2755, a2 = 0.41, d3 = -0.0098, d4 = -0.2502, d5 = -0.0858, d6 = -0.2116 }
    joints { revolute q1, q2, q3, q4, q5, q6; }
    table {
        q1, d1, 0,  pi/2;
        q2, 0,  a2, pi;
        q3, d3, 0,  pi/2;
        q4, d4, 0,  pi/3;
        q5, d5, 0,  pi/3;
        q6, d6, 0,  pi;
    }
    SOLVE
}";

#[test]
fn a_table_that_does_not_decouple_is_an_error_only_where_the_inverse_is_asked_for() {
    let asked = SIXTY_DEGREE_WRIST.replace("SOLVE", "solve inverse;");
    let err = codegen::expand_declaration(&asked).unwrap_err();
    assert!(
        err.message.contains("chain `Jaco`")
            && err.message.contains("does not decouple")
            && err.message.contains("vanishes identically"),
        "{}",
        err.message
    );
    assert!(err
        .message
        .contains("spherical wrist or three parallel axes"));
    // without the request the chain still compiles and says why it has no inverse
    let quiet = SIXTY_DEGREE_WRIST.replace("SOLVE", "");
    let code = codegen::expand_declaration(&quiet).unwrap().to_string();
    assert!(code.contains("INVERSE_UNAVAILABLE") && code.contains("does not decouple"));
    assert!(!code.contains("INVERSE_PLAN"));
    // asked for twice, on a chain of seven joints, or on a spatial chain of three joints
    // whose task is not declared (a planar one's is found: `tests/tests/task_inverse.rs`)
    let twice = SIXTY_DEGREE_WRIST.replace("SOLVE", "solve inverse; solve inverse;");
    let err = codegen::expand_declaration(&twice).unwrap_err();
    assert!(err.message.contains("given twice"), "{}", err.message);
    let long = "chain Seven { convention: distal; columns: theta, d, a, alpha; \
                joints { revolute q1, q2, q3, q4, q5, q6, q7; } table { q1, 0, 0, pi/2; \
                q2, 0, 0, -pi/2; q3, 1, 0, pi/2; q4, 0, 0, -pi/2; q5, 1, 0, pi/2; \
                q6, 0, 0, -pi/2; q7, 0, 0, 0; } solve inverse; }";
    let err = codegen::expand_declaration(long).unwrap_err();
    assert!(err.message.contains("six joints"), "{}", err.message);
    let short = "chain Three { convention: distal; columns: theta, d, a, alpha; \
                 joints { revolute q1, q2, q3; } table { q1, 0, 1, pi/2; q2, 0, 1, 0; q3, 0, 1, 0; } \
                 solve inverse; }";
    let err = codegen::expand_declaration(short).unwrap_err();
    assert!(
        err.message
            .contains("declare the part of the pose it controls"),
        "{}",
        err.message
    );
}

dh_macro::dh_chain! {
    // the UR5 on a turned, raised base with a tool: the base and the tool move across the
    // equations like any other element
    chain MountedUr5 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { d1 = 0.089459, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        base: trans(0.2, 0, 0.5) * rotz(pi/2);
        table {
            q1, d1, 0,  pi/2;
            q2, 0,  a2, 0;
            q3, 0,  a3, 0;
            q4, d4, 0,  pi/2;
            q5, d5, 0,  -pi/2;
            q6, d6, 0,  0;
        }
        tool: trans(0, 0.03, 0.15) * rotx(pi/2);
        solve inverse;
    }
}

#[test]
fn a_declared_arm_with_base_and_tool_solves_itself() {
    let run = arm_round_trip::<MountedUr5>(6, 10_000, 1.0, angles, &MountedUr5Params::default());
    report("UR5 with base and tool", &run, 7.1);
}

/// The nearest solution's distance from `q` (angles on the circle), and whether every branch
/// that gave a solution reproduces the pose.
fn nearest_solution(q: &[f64; 6], p: &Puma560Params) -> f64 {
    let t = Puma560::transform(q, p);
    let ik = Puma560::inverse(&t, p);
    let scale = 1.0 + (0..3).fold(0.0f64, |m, r| m.max(t[(r, 3)].abs()));
    ik.solutions()
        .map(|s| {
            assert!((Puma560::transform(&s.joints, p) - t).abs().max() <= 1e-9 * scale);
            (0..6).fold(0.0f64, |m, k| m.max(tests::angle_diff(s.joints[k], q[k])))
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn near_every_singular_set_the_start_comes_back() {
    let p = Puma560Params::default();
    // the wrist (q5 = 0), the elbow and the shoulder factors of det J, approached from 1e-1
    // to 1e-12
    let base = [0.3, -0.5, 0.4, 0.7, 1.1, -0.2];
    let text = Puma560::DET_FACTORS_TEXT;
    let elbow = text
        .iter()
        .position(|t| t.contains("q_3") && !t.contains("q_2"))
        .expect("an elbow factor in q3 alone");
    let shoulder = text
        .iter()
        .position(|t| t.contains("q_3") && t.contains("q_2"))
        .expect("a shoulder factor in q2 and q3");
    let mut sets = Vec::new();
    for factor in [elbow, shoulder] {
        let value = |q3: f64| {
            let mut q = base;
            q[2] = q3;
            Puma560::det_factors(&q, &p)[factor]
        };
        // a root of the factor along q3, by bisection
        let (mut lo, mut hi) = (-PI, -PI);
        let mut k = 0;
        while value(lo) * value(hi) > 0.0 && k < 720 {
            lo = hi;
            hi = -PI + (k + 1) as f64 * PI / 360.0;
            k += 1;
        }
        assert!(
            value(lo) * value(hi) <= 0.0,
            "{} has a root in q3",
            text[factor]
        );
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if value(lo) * value(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        sets.push(0.5 * (lo + hi));
    }
    for e in 1..=12 {
        let d = 10f64.powi(-e);
        let mut wrist = base;
        wrist[4] = d;
        let mut near = vec![wrist];
        for root in &sets {
            let mut q = base;
            q[2] = root + d;
            near.push(q);
        }
        for q in near {
            let miss = nearest_solution(&q, &p);
            // 1e-9 rad where at least 1e-6 from every singular set, by the measure of the
            // round trips (the Jacobian's smallest singular value: a point 1e-5 from the
            // shoulder set along q3 is much nearer the singular set where it meets the
            // elbow's); a solution reproducing the pose always
            let distance = singular_distance(&Puma560::jacobian(&q, &p), 1.0);
            if distance >= FILTER {
                assert!(
                    miss < 1e-9,
                    "{distance:e} from a singular set: off by {miss:e}"
                );
            } else {
                assert!(miss.is_finite(), "{distance:e}: no solution");
            }
        }
    }
}

#[test]
fn an_arm_whose_inverse_exceeds_its_budget_still_compiles_without_one() {
    // a UR5 whose every length is a sum of parameters (`rows` of them) and a tool whose offset
    // is a sum of `tool` of them: the chain fits its budget, but with seven in the rows the
    // inverse's code does not (its search does), and with three in the rows and sixteen in
    // the tool the chain leaves its search too little (with four and five, as until the
    // determinant was taken in the middle frame, the chain now leaves it enough)
    let sum = |n: usize| {
        (0..n)
            .map(|k| format!("k{k}"))
            .collect::<Vec<_>>()
            .join(" + ")
    };
    for (rows, tool, reason) in [
        (7, 0, "writing its code was stopped"),
        (3, 16, "search for a closed-form inverse was stopped"),
    ] {
        let params = (0..rows.max(tool))
            .map(|k| format!("k{k} = 0.0{}", k + 1))
            .collect::<Vec<_>>()
            .join(", ");
        let (s, t) = (sum(rows), sum(tool));
        let tool = if tool > 0 {
            format!("tool: rotx(0.3) * roty(0.2) * trans({t}, {t}, {t});")
        } else {
            String::new()
        };
        let src = format!(
            "chain Big {{ convention: distal; columns: theta, d, a, alpha; parameters {{ {params} }}
             joints {{ revolute q1, q2, q3, q4, q5, q6; }}
             table {{ q1, {s}, 0, pi/2; q2, 0, {s}, 0; q3, 0, {s}, 0; q4, {s}, 0, pi/2;
                      q5, {s}, 0, -pi/2; q6, {s}, 0, 0; }} {tool} SOLVE }}"
        );
        let code = codegen::expand_declaration(&src.replace("SOLVE", ""))
            .unwrap()
            .to_string();
        assert!(
            code.contains("INVERSE_UNAVAILABLE") && code.contains(reason),
            "{rows}, {reason}"
        );
        assert!(code.contains("pub fn jacobian"));
        let err = codegen::expand_declaration(&src.replace("SOLVE", "solve inverse;")).unwrap_err();
        assert!(err.message.contains("budget"), "{rows}: {}", err.message);
    }
}

dh_macro::dh_chain! {
    // keywords for joints and a parameter named like the solver's own pose symbols
    chain Keywords {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { pose_x = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 }
        joints { revolute type, fn, loop, q4, q5, q6; }
        table {
            type, 0,  0,      pi/2;
            fn,   0,  pose_x, 0;
            loop, d3, a3,     -pi/2;
            q4,   d4, 0,      pi/2;
            q5,   0,  0,      -pi/2;
            q6,   0,  0,      0;
        }
        solve inverse;
    }
}

#[test]
fn keywords_and_clashing_names_do_not_disturb_the_inverse() {
    let run = arm_round_trip::<Keywords>(7, 2_000, 1.0, angles, &KeywordsParams::default());
    report("PUMA with keyword joints", &run, 8.0);
    assert_eq!(Keywords::JOINTS[0], "type");
}

#[test]
fn poses_of_extreme_or_undefined_numbers_give_reasons_not_nan() {
    let p = Puma560Params::default();
    let good = Puma560::transform(&[0.3, -0.5, 0.4, 0.7, 1.1, -0.2], &p);
    for (r, c, v) in [
        (0, 3, f64::NAN),
        (1, 3, f64::INFINITY),
        (2, 3, 1e200),
        (0, 3, 1e-300),
        (0, 0, f64::NAN),
    ] {
        let mut t = good;
        t[(r, c)] = v;
        let ik = Puma560::inverse(&t, &p);
        assert_eq!(ik.branches().len(), 8);
        for s in ik.solutions() {
            assert!(s.joints.iter().all(|x| x.is_finite()), "{v}: {s:?}");
            assert!((Puma560::transform(&s.joints, &p) - t).abs().max() < 1e-6);
        }
        if !v.is_finite() || v.abs() > 1e3 {
            assert!(ik.solutions().next().is_none(), "{v}: {:?}", ik.branches());
        }
    }
}

#[test]
fn the_operation_counts_are_the_readme_s() {
    // README, "Inverse kinematics of an arm"
    assert_eq!(Puma560::INVERSE_OPS, 111);
    assert_eq!(Irb140::INVERSE_OPS, 153);
    assert_eq!(Kr5::INVERSE_OPS, 132);
    assert_eq!(Stanford::INVERSE_OPS, 85);
    assert_eq!(Ur5::INVERSE_OPS, 130);
    assert_eq!(Ur3::INVERSE_OPS, 130);
    assert_eq!(Ur10::INVERSE_OPS, 130);
    // the steps found, in order, and their kinds
    assert!(Puma560::INVERSE_TEXT[0].starts_with("q1: a cos q1 + b sin q1 + c = 0"));
    assert!(
        Puma560::INVERSE_TEXT[1].starts_with("q3:")
            && Puma560::INVERSE_TEXT[1].contains("squared length")
    );
    let order: Vec<&str> = Ur5::INVERSE_TEXT.iter().map(|t| &t[..2]).collect();
    assert_eq!(order, ["q1", "q5", "q6", "q3", "q2", "q4"]);
    assert!(Stanford::INVERSE_TEXT[2].starts_with("d3: a d3 + b = 0"));
}

#[test]
fn an_equation_that_reads_zero_equals_c_is_infeasible_unless_c_vanishes() {
    // the PUMA's wrist centre on the base axis: q1's equation is `0 cos q1 + 0 sin q1 + d3 =
    // 0` (the shoulder offset keeps the wrist centre d3 from that axis), so no q1 exists
    let p = Puma560Params::default();
    let mut t = dh_runtime::nalgebra::Matrix4::identity();
    t[(2, 3)] = 0.5;
    let ik = Puma560::inverse(&t, &p);
    assert!(
        ik.iter()
            .all(|b| matches!(b, InverseBranch::Infeasible { unknown: "q1", .. })),
        "{:?}",
        ik.branches()
    );
}

/// The plan with every mirror removed: each node's steps computed from its own equations.
fn without_mirrors<P, const J: usize, const Q: usize, const S: usize>(
    plan: &ArmPlan<P, J, Q, S>,
) -> ArmPlan<P, J, Q, S> {
    ArmPlan {
        joints: plan.joints,
        revolute: plan.revolute,
        steps: plan.steps.map(|s| match s {
            ArmStep::Pair {
                joint,
                coefficients,
                length_scaled,
                ..
            } => ArmStep::Pair {
                joint,
                coefficients,
                length_scaled,
                mirror: None,
            },
            other => other,
        }),
        transform_lanes: plan.transform_lanes,
        task: plan.task,
    }
}

fn mirrors<P, const J: usize, const Q: usize, const S: usize>(
    plan: &ArmPlan<P, J, Q, S>,
) -> Vec<(&'static str, Mirror)> {
    plan.steps
        .iter()
        .filter_map(|s| match s {
            ArmStep::Pair {
                joint,
                mirror: Some(m),
                ..
            } => Some((plan.joints[*joint], *m)),
            _ => None,
        })
        .collect()
}

#[test]
fn the_wrist_flip_is_derived_and_agrees_with_solving_each_branch() {
    // the algebra finds the textbook flip: at q5's second root (-q5), q4 + pi and q6 + pi
    let flip = Mirror {
        partner: 1,
        cos: -1.0,
        sin: -1.0,
    };
    assert_eq!(mirrors(Puma560::INVERSE_PLAN), [("q4", flip), ("q6", flip)]);
    assert_eq!(
        mirrors(Stanford::INVERSE_PLAN),
        [("q4", flip), ("q6", flip)]
    );
    // the UR5's q2, q4 follow q3, which has no mirror: only q6 flips with q5
    assert_eq!(mirrors(Ur5::INVERSE_PLAN), [("q6", flip)]);
    assert!(Puma560::INVERSE_TEXT[4]
        .contains("q4 = q4 + pi (of its value at the first root) at the second root of q5"));
    // every branch equals the one solved from its own equations, to rounding, generic and
    // at the wrist singularity (where the mirrored nodes solve for themselves)
    let (p, plain) = (
        Puma560Params::default(),
        without_mirrors(Puma560::INVERSE_PLAN),
    );
    let (u, plain_ur5) = (Ur5Params::default(), without_mirrors(Ur5::INVERSE_PLAN));
    let options = InverseOptions::default();
    let mut rng = Rng(41);
    let mut compared = 0;
    for k in 0..20_000 {
        let mut q = angles(&mut rng);
        if k % 10 == 0 {
            q[4] = 0.0;
        }
        let pairs = [
            (
                Puma560::inverse(&Puma560::transform(&q, &p), &p),
                plain.solve::<8>(&Puma560::transform(&q, &p), &p, &options),
            ),
            (
                Ur5::inverse(&Ur5::transform(&q, &u), &u),
                plain_ur5.solve::<8>(&Ur5::transform(&q, &u), &u, &options),
            ),
        ];
        for (fast, slow) in &pairs {
            for (a, b) in fast.iter().zip(slow.iter()) {
                match (a.solution(), b.solution()) {
                    (Some(a), Some(b)) => {
                        for j in 0..6 {
                            assert!(
                                tests::angle_diff(a.joints[j], b.joints[j]) < 1e-12,
                                "{q:?}: joint {j}: {a:?} != {b:?}"
                            );
                        }
                        compared += 1;
                    }
                    (None, None) => {}
                    _ => panic!("{q:?}: {a:?} against {b:?}"),
                }
            }
        }
    }
    assert!(compared > 250_000, "{compared}");
}

/// The transform over four lanes (the driver's pose check) against the scalar transform,
/// lane by lane, for every arm: each lane its own configuration.
#[test]
fn the_four_lane_transform_is_the_transform_in_each_lane() {
    use dh_runtime::Lanes;
    fn agree<P>(
        name: &str,
        lanes: dh_runtime::TransformLanesFn<P, 6>,
        scalar: fn(&[f64; 6], &P) -> dh_runtime::nalgebra::Matrix4<f64>,
        p: &P,
    ) {
        let mut r = Rng(17);
        for _ in 0..200 {
            let qs: [[f64; 6]; 4] = std::array::from_fn(|_| angles(&mut r));
            let q: [Lanes<4>; 6] = std::array::from_fn(|j| Lanes(qs.map(|c| c[j])));
            let sc: [[Lanes<4>; 2]; 6] = std::array::from_fn(|j| {
                [Lanes(qs.map(|c| c[j].sin())), Lanes(qs.map(|c| c[j].cos()))]
            });
            let t = lanes(&q, &sc, p);
            for (lane, c) in qs.iter().enumerate() {
                let want = scalar(c, p);
                for (k, entry) in t.iter().enumerate() {
                    let (row, col) = (k / 4, k % 4);
                    assert!(
                        (entry.0[lane] - want[(row, col)]).abs() < 1e-12,
                        "{name}: lane {lane}, entry ({row}, {col})"
                    );
                }
            }
        }
    }
    agree(
        "PUMA 560",
        Puma560::transform_lanes::<4>,
        Puma560::transform,
        &Puma560Params::default(),
    );
    agree(
        "Stanford",
        Stanford::transform_lanes::<4>,
        Stanford::transform,
        &StanfordParams::default(),
    );
    agree(
        "UR5",
        Ur5::transform_lanes::<4>,
        Ur5::transform,
        &Ur5Params::default(),
    );
    agree(
        "IRB140",
        Irb140::transform_lanes::<4>,
        Irb140::transform,
        &Irb140Params::default(),
    );
}

/// A pose rigid to the default tolerance (1e-6) but off every reachable pose by about 1e-7:
/// the steps solve it, and the check after them reports each branch `Unreachable` with how
/// far off it is; an infinite tolerance skips the check.
#[test]
fn a_pose_the_steps_solve_but_the_arm_cannot_reach_is_unreachable() {
    let p = Puma560Params::default();
    let mut t = Puma560::transform(&[0.3, -0.5, 0.4, 0.7, 1.1, -0.2], &p);
    // a shear of the rotation's third column: R^T R moves by about 2e-7
    t[(0, 2)] += 2e-7;
    assert!(dh_runtime::check_rigid(&t, dh_runtime::RIGID_TOLERANCE).is_ok());
    let ik = Puma560::inverse(&t, &p);
    assert_eq!(ik.solutions().count(), 0, "{:?}", ik.branches());
    let unreachable = ik
        .iter()
        .filter(|b| matches!(b, InverseBranch::Unreachable { deviation } if *deviation > 1e-8 && *deviation < 1e-5))
        .count();
    assert!(unreachable >= 4, "{:?}", ik.branches());
    let unchecked = InverseOptions {
        pose_tolerance: f64::INFINITY,
        ..InverseOptions::default()
    };
    assert_eq!(
        Puma560::inverse_with(&t, &p, &unchecked)
            .solutions()
            .count(),
        8
    );
}
