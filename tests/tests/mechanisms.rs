//! The article's lower and upper mechanisms declared alone (`models/lower.dh`,
//! `models/upper.dh`): three degrees of freedom each, so `J_s` keeps the task rows (declared
//! for the lower, found for the upper); forward and inverse kinematics through the generic
//! solvers only.
#![forbid(unsafe_code)]

use dh_runtime::{Chain, Mechanism};
use generated::lower::{LowerMechanism, LowerMechanismParams};
use generated::upper::{UpperMechanism, UpperMechanismParams};
use std::f64::consts::PI;
use tests::round_trip::{round_trip, Rng};

/// Whether every forward step is well conditioned (`a^2 + b^2` not small against `c^2`), so
/// that 1e-9 is a fair demand on its roots.
/// A generated forward step function.
type Step<P, const K: usize> = fn(&[f64; K], &P) -> [f64; 6];

fn conditioned<const K: usize, P>(
    steps: &[Step<P, K>],
    index: &[usize],
    q: &[f64],
    active: &[f64],
    p: &P,
) -> bool {
    let mut known = [0.0; K];
    known[..q.len()].copy_from_slice(q);
    for (i, a) in index.iter().zip(active) {
        known[*i] = *a;
    }
    steps.iter().all(|step| {
        let [a, b, c, ..] = step(&known, p);
        let r2 = a * a + b * b;
        r2 - c * c > 1e-3 * r2
    })
}

fn lower_sample(rng: &mut Rng) -> (LowerMechanismParams, [f64; 3]) {
    let d = LowerMechanismParams::default();
    let mut f = || rng.range(0.6, 1.4);
    let p = LowerMechanismParams {
        L1: d.L1 * f(),
        b2: d.b2 * f(),
        b3x: d.b3x * f(),
        b3z: d.b3z * f(),
        h1: d.h1 * f(),
    };
    let q = [
        rng.range(-PI, PI),
        rng.range(0.2, PI - 0.2) * rng.sign(),
        rng.range(-PI, PI),
    ];
    (p, q)
}

fn upper_sample(rng: &mut Rng) -> (UpperMechanismParams, [f64; 3]) {
    let d = UpperMechanismParams::default();
    let mut f = || rng.range(0.6, 1.4);
    let p = UpperMechanismParams {
        h1: d.h1 * f(),
        h2: d.h2 * f(),
    };
    let q = [
        rng.range(0.2, PI - 0.2) * rng.sign(),
        rng.range(-PI / 2.0 + 0.2, PI / 2.0 - 0.2),
        rng.range(20.0, 120.0),
    ];
    (p, q)
}

#[test]
fn lower_mechanism_round_trips_on_10000_random_designs() {
    let run = round_trip::<LowerMechanism, 3, 3>(0x10E5, 10_000, lower_sample, |q, a, p| {
        conditioned(
            &LowerMechanism::FORWARD_STEPS,
            &LowerMechanism::ACTIVE_INDEX,
            q,
            a,
            p,
        )
    });
    assert!(run.drawn < 20_000, "{run:?}");
}

#[test]
fn upper_mechanism_round_trips_on_10000_random_designs() {
    let run = round_trip::<UpperMechanism, 3, 3>(0x0BBE, 10_000, upper_sample, |q, a, p| {
        conditioned(
            &UpperMechanism::FORWARD_STEPS,
            &UpperMechanism::ACTIVE_INDEX,
            q,
            a,
            p,
        )
    });
    assert!(run.drawn < 20_000, "{run:?}");
}

#[test]
fn each_gets_a_square_task_jacobian_and_its_factors() {
    // Eq. 75's blocks: det J_s of the whole manipulator is the product of the two alone
    assert_eq!(LowerMechanism::DET_JS_TEXT, "s_2");
    assert_eq!(UpperMechanism::DET_JS_TEXT, "L_4^2 c_5");
    // Eq. 82, the upper block of det J_p
    assert_eq!(
        UpperMechanism::DET_JP_TEXT,
        "3/2 √3 (h_1 - h_2)^2 L_4^2 s_4 c_5^2"
    );
    assert_eq!(
        LowerMechanism::SINGULARITY_TEXT,
        [
            "L_1 c_1 - √3 h_1 s_1 s_2",
            "L_1 c_3 - (c_1 c_2 s_3 - s_1 c_3)b_3x + b_3z s_2 s_3",
            "b_2",
            "h_1",
            "s_2"
        ]
    );
    assert_eq!(LowerMechanism::SINGULARITY_TYPES, ['A', 'A', 'A', 'A', 'B']);
    assert_eq!(
        UpperMechanism::SINGULARITY_TEXT,
        ["h_1 - h_2", "L_4", "s_4", "c_5"]
    );
    assert_eq!(UpperMechanism::SINGULARITY_TYPES, ['A', 'C', 'A', 'C']);
    // the whole manipulator's factors are the two mechanisms' factors together
    let mut whole: Vec<&str> = generated::hybrid::Hybrid::SINGULARITY_TEXT.to_vec();
    let mut parts: Vec<&str> = LowerMechanism::SINGULARITY_TEXT
        .iter()
        .chain(&UpperMechanism::SINGULARITY_TEXT)
        .copied()
        .collect();
    whole.sort_unstable();
    parts.sort_unstable();
    parts.dedup();
    assert_eq!(whole, parts);
    assert_eq!(LowerMechanism::TASK, ["wx", "wy", "wz"]);
    assert_eq!(UpperMechanism::TASK, ["vx", "vy", "vz"]);
    // the task rows of J_s are those rows of the chain's twist, and det J_s its determinant
    let (pl, pu) = (
        LowerMechanismParams::default(),
        UpperMechanismParams::default(),
    );
    let ql = [0.3, 1.1, -0.4];
    let qu = [0.5, 0.2, 60.0];
    let (jl, js) = (
        LowerMechanism::jacobian(&ql, &pl),
        LowerMechanism::js(&ql, &pl),
    );
    for r in 0..3 {
        for c in 0..3 {
            assert_eq!(js[(r, c)], jl[(r, c)]);
        }
    }
    let (ju, jsu) = (
        UpperMechanism::jacobian(&qu, &pu),
        UpperMechanism::js(&qu, &pu),
    );
    for c in 0..3 {
        for r in 0..3 {
            assert_eq!(ju[(r, c)], 0.0, "the upper platform does not rotate");
            assert_eq!(jsu[(r, c)], ju[(3 + r, c)]);
        }
    }
    for (d, m) in [
        (LowerMechanism::det_js(&ql, &pl), js.determinant()),
        (
            LowerMechanism::det_jp(&ql, &pl),
            LowerMechanism::jp(&ql, &pl).determinant(),
        ),
        (UpperMechanism::det_js(&qu, &pu), jsu.determinant()),
        (
            UpperMechanism::det_jp(&qu, &pu),
            UpperMechanism::jp(&qu, &pu).determinant(),
        ),
    ] {
        assert!((d - m).abs() <= 1e-9 * (1.0 + m.abs()), "{d} vs {m}");
    }
    // through the traits, as generic code sees them
    fn det_js<M: Mechanism<3, 3>>(q: &[f64; 3], p: &M::Params) -> f64 {
        M::det_js(q, p)
    }
    assert_eq!(
        det_js::<UpperMechanism>(&qu, &pu),
        UpperMechanism::det_js(&qu, &pu)
    );
    assert_eq!(<LowerMechanism as Chain<3>>::NAME, "LowerMechanism");
}

#[test]
fn a_pose_a_three_dof_mechanism_cannot_take_is_unreachable() {
    use dh_runtime::nalgebra::{Matrix4, Rotation3, Vector3};
    use dh_runtime::{InverseBranch, InverseError, RigidityDefect};
    let (pl, pu) = (
        LowerMechanismParams::default(),
        UpperMechanismParams::default(),
    );
    // the upper platform only translates: a rotated pose is out of its reach
    let t = UpperMechanism::transform(&[0.5, 0.2, 60.0], &pu);
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.1).to_homogeneous();
    let rotated = turn * t;
    let sols = UpperMechanism::inverse(&rotated, &pu);
    assert!(sols.iter().count() > 0);
    assert!(sols
        .iter()
        .all(|b| matches!(b, InverseBranch::Unreachable { deviation } if *deviation > 1e-3)));
    assert!(matches!(
        sols.into_result(),
        Err(InverseError::Unreachable { .. })
    ));
    // accepted, the legs that reach the translation are solved, each with how far the rotation
    // is off
    let accept = dh_runtime::InverseOptions {
        accept_uncontrolled: true,
        ..dh_runtime::InverseOptions::default()
    };
    let sols = UpperMechanism::inverse_with(&rotated, &pu, &accept);
    assert!(sols.solutions().count() > 0, "{:?}", sols.branches());
    for s in sols.solutions() {
        let reached = UpperMechanism::transform(&s.joints, &pu);
        let moved = (0..3).fold(0.0f64, |m, r| {
            m.max((reached[(r, 3)] - rotated[(r, 3)]).abs())
        });
        assert!(moved < 1e-9, "{s:?}");
        assert!(s.deviation > 1e-3 && s.deviation < 0.2, "{s:?}");
    }
    // the lower platform's position follows from its orientation: a shifted pose is unreachable
    let mut shifted = LowerMechanism::transform(&[0.3, 1.1, -0.4], &pl);
    shifted[(0, 3)] += 1.0;
    let sols = LowerMechanism::inverse(&shifted, &pl);
    assert!(sols
        .iter()
        .all(|b| matches!(b, InverseBranch::Unreachable { .. })));
    // the unshifted pose is reached; the orientation's second solution (theta1 + pi, -theta2)
    // moves the platform's centre to the other side, so it cannot take this pose
    let exact = LowerMechanism::inverse(&LowerMechanism::transform(&[0.3, 1.1, -0.4], &pl), &pl);
    assert_eq!(exact.solutions().count(), 1);
    assert_eq!(
        exact
            .iter()
            .filter(|b| matches!(b, InverseBranch::Unreachable { deviation } if *deviation > 1.0))
            .count(),
        1
    );
    // a matrix that is not rigid: every branch says why
    let mut bad = Matrix4::identity();
    bad[(0, 0)] = -1.0;
    let sols = UpperMechanism::inverse(&bad, &pu);
    assert!(sols
        .iter()
        .all(|b| *b == InverseBranch::NotRigid(RigidityDefect::Reflection)));
}

/// The emitted `points` are the declared points in the base frame: each leg's length is the
/// distance of the points `LEG_ENDS` names, and a point declared in the base frame is where
/// it was declared.
#[test]
fn the_points_place_every_leg() {
    use generated::hybrid::{Hybrid, HybridParams};
    let mut rng = Rng(7);
    let p = HybridParams::default();
    for _ in 0..1000 {
        let q: [f64; 6] = std::array::from_fn(|k| {
            if k == 5 {
                rng.range(20.0, 90.0)
            } else {
                rng.range(-PI, PI)
            }
        });
        let points = Hybrid::points(&q, &p);
        let squared = Hybrid::leg_squared(&q, &p);
        for (k, [from, to]) in Hybrid::LEG_ENDS.iter().enumerate() {
            let d: f64 = (0..3)
                .map(|r| (points[*to][r] - points[*from][r]).powi(2))
                .sum();
            assert!(
                (d - squared[k]).abs() <= 1e-9 * (1.0 + squared[k]),
                "{}",
                Hybrid::LEGS[k]
            );
        }
        let b2 = Hybrid::POINTS.iter().position(|n| *n == "B2").unwrap();
        assert_eq!(Hybrid::POINT_FRAMES[b2], "base");
        assert_eq!(points[b2], [p.b2, 0.0, 0.0]);
        // a point of the end frame moves with it
        let h2 = Hybrid::POINTS.iter().position(|n| *n == "H2").unwrap();
        let t = Hybrid::transform(&q, &p);
        let local = t.try_inverse().unwrap()
            * dh_runtime::nalgebra::Vector4::new(points[h2][0], points[h2][1], points[h2][2], 1.0);
        let want = [1.5 * p.h2, 0.0, 3f64.sqrt() / 2.0 * p.h2];
        for r in 0..3 {
            assert!((local[r] - want[r]).abs() < 1e-9, "{local:?}");
        }
    }
    let lower = LowerMechanism::POINTS.len();
    assert_eq!(LowerMechanism::LEG_ENDS.len(), LowerMechanism::LEGS.len());
    assert!(lower >= 2);
}
