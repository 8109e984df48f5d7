//! Seven-joint arms whose caller gives one joint (`solve inverse { free q7; }`): the found
//! inverse solves for the other six, on the Franka Panda (its table in `generated/models` and
//! its maker's URDF) and the KUKA LBR iiwa; and a six-joint arm decoupled from the tool side (a spherical
//! shoulder), which the translations of the splits' inverses decouple.

use dh_runtime::nalgebra::{Matrix4, SMatrix};
use dh_runtime::{InverseBranch, InverseSolutions};
use generated::iiwa::{Iiwa, IiwaParams};
use generated::panda::{Panda, PandaParams};
use tests::arm_round_trip::{arm_round_trip, singular_distance};
use tests::round_trip::Rng;

dh_macro::dh_chain! {
    // the Panda's URDF as its maker ships it: seven joints with their limits
    chain PandaUrdf {
        urdf: "urdf/panda.urdf", base: "panda_link0", tip: "panda_link8";
        solve inverse { free panda_joint7; }
    }
}

dh_macro::dh_chain! {
    // six joints whose first three axes meet (the Panda with its last joint fixed): decoupled
    // from the tool side, by the shoulder's position seen from the end frame
    chain Shoulder6 {
        convention: proximal;
        columns: a, alpha, d, theta;
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            0, 0, 0.333, q1;
            0, -pi/2, 0, q2;
            0, pi/2, 0.316, q3;
            0.0825, pi/2, 0, q4;
            -0.0825, -pi/2, 0.384, q5;
            0, pi/2, 0, q6;
            0.088, pi/2, 0.05, 0.3;
        }
        tool: trans(0, 0, 0.107);
        solve inverse;
    }
}

/// The largest joint difference, on the circle.
fn distance<const J: usize>(a: &[f64; J], b: &[f64; J]) -> f64 {
    (0..J).fold(0.0f64, |m, k| m.max(tests::angle_diff(a[k], b[k])))
}

/// The smallest singular value of the Jacobian without the given joint's column (velocity
/// rows over the arm's reach): how far the six solved joints are from a singular set.
fn distance_from_singular(j: &SMatrix<f64, 6, 7>, given: usize, reach: f64) -> f64 {
    let six = SMatrix::<f64, 6, 6>::from_fn(|r, c| j[(r, if c < given { c } else { c + 1 })]);
    singular_distance(&six, reach)
}

/// What a run of random configurations found.
struct Run {
    filtered: usize,
    misses: usize,
    solutions: usize,
}

/// `count` configurations from `sample` through `transform`, `inverse` (given `q[given]`)
/// and `transform` again: every solution reproduces the pose to `1e-9 (1 + |p|)` and keeps
/// the given joint (asserted), and the start is among the solutions (counted, where the six
/// solved joints are at least 1e-3 from a singular set).
fn given_round_trip<const B: usize>(
    count: usize,
    seed: u64,
    sample: impl Fn(&mut Rng) -> [f64; 7],
    given: usize,
    (transform, jacobian): (
        impl Fn(&[f64; 7]) -> Matrix4<f64>,
        impl Fn(&[f64; 7]) -> SMatrix<f64, 6, 7>,
    ),
    inverse: impl Fn(&Matrix4<f64>, f64) -> InverseSolutions<7, 7, B>,
) -> Run {
    let mut rng = Rng(seed);
    let mut run = Run {
        filtered: 0,
        misses: 0,
        solutions: 0,
    };
    for k in 0..count {
        let q = sample(&mut rng);
        let t = transform(&q);
        let sols = inverse(&t, q[given]);
        let scale = 1.0 + (0..3).fold(0.0f64, |m, r| m.max(t[(r, 3)].abs()));
        let mut nearest = f64::INFINITY;
        for s in sols.solutions() {
            run.solutions += 1;
            assert!(
                (transform(&s.joints) - t).abs().max() <= 1e-9 * scale,
                "sample {k}: a solution misses the pose: q = {q:?}, {s:?}"
            );
            assert_eq!(
                s.joints[given], q[given],
                "the given joint is kept as given"
            );
            nearest = nearest.min(distance(&s.joints, &q));
        }
        if distance_from_singular(&jacobian(&q), given, 1.0) >= 1e-3 {
            run.filtered += 1;
            run.misses += usize::from(nearest > 1e-9);
        }
    }
    eprintln!(
        "{count} poses: {} at least 1e-3 from a singular set, {} of them missed; {} solutions",
        run.filtered, run.misses, run.solutions
    );
    run
}

#[test]
fn the_panda_given_its_last_joint_solves_for_the_other_six() {
    let p = PandaParams::default();
    assert_eq!(Panda::GIVEN_JOINTS, ["q7"]);
    let run = given_round_trip(
        1000,
        0x5eed_0001,
        |r| std::array::from_fn(|_| r.range(-2.8, 2.8)),
        6,
        (|q| Panda::transform(q, &p), |q| Panda::jacobian(q, &p)),
        |t, g| Panda::inverse(t, &[g], &p),
    );
    assert!(
        run.filtered >= 900,
        "{} far from singular sets",
        run.filtered
    );
    assert!(run.misses <= 1, "{} of {} missed", run.misses, run.filtered);
    // the elbow's two roots, the shoulder's two and the wrist's two: up to 8 solutions
    assert!(run.solutions >= 2 * 1000, "{} solutions", run.solutions);
}

#[test]
fn the_iiwa_given_its_elbow_roll_solves_for_the_other_six() {
    let p = IiwaParams::default();
    assert_eq!(Iiwa::GIVEN_JOINTS, ["q3"]);
    let run = given_round_trip(
        1000,
        0x5eed_0002,
        |r| std::array::from_fn(|_| r.range(-2.9, 2.9)),
        2,
        (|q| Iiwa::transform(q, &p), |q| Iiwa::jacobian(q, &p)),
        |t, g| Iiwa::inverse(t, &[g], &p),
    );
    assert!(
        run.filtered >= 900,
        "{} far from singular sets",
        run.filtered
    );
    assert!(run.misses <= 1, "{} of {} missed", run.misses, run.filtered);
}

#[test]
fn the_panda_urdf_solves_within_its_limits() {
    let p = PandaUrdfParams::default();
    let limits = PandaUrdf::JOINT_LIMITS;
    let run = given_round_trip(
        1000,
        0x5eed_0003,
        |r| std::array::from_fn(|k| r.range(limits[k].0 + 1e-3, limits[k].1 - 1e-3)),
        6,
        (
            |q| PandaUrdf::transform(q, &p),
            |q| PandaUrdf::jacobian(q, &p),
        ),
        |t, g| PandaUrdf::inverse(t, &[g], &p),
    );
    assert!(
        run.filtered >= 900,
        "{} far from singular sets",
        run.filtered
    );
    assert!(run.misses <= 1, "{} of {} missed", run.misses, run.filtered);
    // the URDF's table is the documented one: the same poses
    let q = [0.3, -0.5, 0.7, -1.9, 0.4, 1.6, -0.8];
    let (a, b) = (
        Panda::transform(&q, &PandaParams::default()),
        PandaUrdf::transform(&q, &p),
    );
    assert!((a - b).abs().max() < 1e-12, "{a} against {b}");
}

#[test]
fn a_given_joint_out_of_its_limits_is_reported_on_every_branch() {
    let p = PandaUrdfParams::default();
    let q = [0.3, -0.5, 0.7, -1.9, 0.4, 1.6, -0.8];
    let t = PandaUrdf::transform(&q, &p);
    let sols = PandaUrdf::inverse(&t, &[3.0], &p);
    assert!(sols.solutions().next().is_none());
    assert!(sols.iter().all(|b| matches!(
        b,
        InverseBranch::OutOfRange { .. } | InverseBranch::Infeasible { .. }
    )));
    // NaN given: no panic, no solution
    let sols = PandaUrdf::inverse(&t, &[f64::NAN], &p);
    assert!(sols.solutions().next().is_none());
}

#[test]
fn a_spherical_shoulder_decouples_from_the_tool_side() {
    let p = Shoulder6Params::default();
    let run = arm_round_trip::<Shoulder6>(
        0x5eed_0004,
        1000,
        1.0,
        |r| std::array::from_fn(|_| r.range(-2.8, 2.8)),
        &p,
    );
    assert!(run.filtered_misses == 0 && run.filtered >= 900, "{run:?}");
    assert!(Shoulder6::INVERSE_TEXT
        .iter()
        .any(|s| s.contains("the inverse of both sides")));
}

#[test]
fn free_joints_are_checked_where_they_are_named() {
    let arm = |solve: &str| {
        format!(
            "chain A {{ convention: distal; columns: theta, d, a, alpha;
              joints {{ revolute q1, q2, q3, q4, q5, q6, q7; }}
              table {{ q1, 0.36, 0, -pi/2; q2, 0, 0, pi/2; q3, 0.42, 0, pi/2;
                       q4, 0, 0, -pi/2; q5, 0.4, 0, -pi/2; q6, 0, 0, pi/2; q7, 0.1, 0, 0; }}
              {solve} }}"
        )
    };
    let error = |solve: &str| {
        let src = arm(solve);
        let e = codegen::expand_declaration(&src).expect_err(solve);
        let at = &src[e.offset..e.offset + e.len.max(1)];
        (e.message.clone(), at.to_string())
    };
    let (message, at) = error("solve inverse { free q9; }");
    assert!(message.contains("`q9` is not a joint"), "{message}");
    assert_eq!(at, "q9");
    let (message, at) = error("solve inverse { free q3, q3; }");
    assert!(message.contains("given twice"), "{message}");
    assert_eq!(at, "q3");
    let (message, _) = error("solve inverse;");
    assert!(message.contains("solve inverse { free q7; }"), "{message}");
    let (message, _) = error("solve inverse { free q2, q3; }");
    assert!(message.contains("besides the 2 given"), "{message}");
    let (message, _) = error("solve inverse { free q3; } solve inverse;");
    assert!(
        message.contains("twice") || message.contains("already"),
        "{message}"
    );
    let (message, at) = error("solve inverse { q1 from orientation; free q3; }");
    assert!(message.contains("one or the other"), "{message}");
    assert_eq!(at, "q3");
    // a joint named `free` is still a step's unknown
    assert!(codegen::expand_declaration(&arm("solve inverse { free q3; }")).is_ok());
}
