//! Constant angles that are not multiples of `pi/12` (a rational, a rational multiple of `pi`,
//! an expression of parameters, a turn in a fixed transform): each is an angle with its own
//! cosine and sine, so the transform, the Jacobian, the determinant and the closed-form inverse
//! are derived as for any other table, and the emitted code agrees with numeric D-H products.
#![forbid(unsafe_code)]

use codegen::cas::{canonical, equal, Symbol, SymbolTable};
use dh_macro::dh_chain;
use dh_runtime::nalgebra::{Matrix4, Vector3};
use generated::offset_arm::{OffsetArm, OffsetArmParams};
use std::f64::consts::PI;
use tests::arm_round_trip::arm_round_trip;
use tests::frames::{distal, fd_jacobian, rx, ry, tr};
use tests::round_trip::Rng;

dh_chain! {
    // Twists of 0.3 rad and pi/5, a twist that is half a parameter, a joint offset of
    // -0.0427 rad, and a fixed turn of 0.2 rad between rows.
    chain Twisted {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2 = 0.4, beta = 0.7 }
        joints { revolute q1, q2, q3; }
        table {
            q1, 0.1, 0, 0.3;
            q2, 0, a2, pi/5;
            fixed: roty(0.2);
            q3 - 0.0427, 0.2, 0.1, beta/2;
        }
    }
}

fn twisted_ref(q: &[f64; 3], p: &TwistedParams) -> Matrix4<f64> {
    distal(0.1, q[0], 0., 0.3)
        * distal(0., q[1], p.a2, PI / 5.)
        * ry(0.2)
        * distal(0.2, q[2] - 0.0427, 0.1, p.beta / 2.)
}

fn offset_arm_ref(q: &[f64; 6], p: &OffsetArmParams) -> Matrix4<f64> {
    distal(0., q[0], 0., PI / 2.)
        * distal(0., q[1] - 0.0427, p.a2, 0.)
        * distal(p.d3, q[2], p.a3, -PI / 2.)
        * distal(p.d4, q[3], 0., PI / 2.)
        * distal(0., q[4], 0., -PI / 2.)
        * distal(0., q[5] + 5. * PI / 9., 0., 0.)
        * rx(0.3)
        * tr(0., 0., 0.1)
}

fn close(a: &Matrix4<f64>, b: &Matrix4<f64>) -> bool {
    (a - b).abs().max() <= 1e-13 * (1.0 + b.abs().max())
}

#[test]
fn transforms_and_jacobians_equal_the_numeric_references() {
    let mut rng = Rng(11);
    let (pt, pa) = (TwistedParams::default(), OffsetArmParams::default());
    let other = TwistedParams {
        a2: 0.3,
        beta: -1.1,
    };
    for _ in 0..500 {
        let q3: [f64; 3] = std::array::from_fn(|_| rng.range(-PI, PI));
        assert!(close(&Twisted::transform(&q3, &pt), &twisted_ref(&q3, &pt)));
        // the twist `beta/2` is a parameter's: it follows the parameter at run time
        assert!(close(
            &Twisted::transform(&q3, &other),
            &twisted_ref(&q3, &other)
        ));
        let fd = fd_jacobian(|q| twisted_ref(q, &other), &q3, Vector3::zeros());
        assert!((Twisted::jacobian(&q3, &other) - fd).abs().max() < 1e-7);
        let q6: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
        assert!(close(
            &OffsetArm::transform(&q6, &pa),
            &offset_arm_ref(&q6, &pa)
        ));
        let fd = fd_jacobian(|q| offset_arm_ref(q, &pa), &q6, Vector3::zeros());
        assert!((OffsetArm::jacobian(&q6, &pa) - fd).abs().max() < 1e-7);
    }
}

#[test]
fn a_constant_angle_has_its_pythagorean_identity_and_no_derivative() {
    let t = SymbolTable::with(&[Symbol::revolute("q1"), Symbol::constant("beta")]);
    let q1 = Symbol::revolute("q1");
    let poly = |e: &str| canonical(&t.parse(e).unwrap()).unwrap();
    let eq = |a: &str, b: &str| equal(&t.parse(a).unwrap(), &t.parse(b).unwrap()).unwrap();
    for angle in ["3/10", "pi/5", "5*pi/9", "beta/2", "0.3 + pi/7"] {
        assert!(
            eq(&format!("cos({angle})^2 + sin({angle})^2"), "1"),
            "{angle}"
        );
        // an offset joint's angle expands over the joint's own sine and cosine
        let shifted = format!("cos(q1 - ({angle}))");
        let expanded = format!("cos(q1) cos({angle}) + sin(q1) sin({angle})");
        assert!(eq(&shifted, &expanded), "{angle}");
        let d = poly(&shifted).diff(&q1).unwrap();
        assert_eq!(d, poly(&format!("-sin(q1 - ({angle}))")), "{angle}");
        // the angle is constant: its sine has no derivative in the joint
        assert!(poly(&format!("sin({angle})")).diff(&q1).unwrap().is_zero());
        // cos(-x) and cos(x) are one atom
        assert!(eq(&format!("cos(-({angle}))"), &format!("cos({angle})")));
        assert!(eq(&format!("sin(-({angle}))"), &format!("-sin({angle})")));
    }
    // multiples of pi/12 still fold to exact values
    assert!(eq(
        "cos(q1 + pi/4)",
        "sqrt(2)/2 cos(q1) - sqrt(2)/2 sin(q1)"
    ));
    // a joint inside a non-integer multiple stays opaque (its derivative is refused)
    assert!(poly("cos(q1/2 + 0.3)").diff(&q1).is_err());
}

#[test]
fn the_offset_arm_gets_its_factored_determinant_and_its_inverse() {
    let p = OffsetArmParams::default();
    let mut rng = Rng(12);
    // the determinant's factors multiply to det J at random configurations
    for _ in 0..200 {
        let q: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
        let det = OffsetArm::jacobian(&q, &p).determinant();
        let f = OffsetArm::det_factors(&q, &p);
        let product = OffsetArm::DET_MULTIPLICITIES
            .iter()
            .zip(f)
            .fold(OffsetArm::DET_UNIT, |d, (&m, x)| d * x.powi(m as i32));
        assert!(
            (det - product).abs() <= 1e-12 * (1.0 + det.abs()),
            "{det} {product}"
        );
    }
    // the wrist singularity is a factor of its own, at q5 = 0 whatever the offsets
    assert!(OffsetArm::DET_FACTORS_TEXT.contains(&"sin(q_5)"));
    let mut q: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
    q[4] = 0.0;
    assert!(OffsetArm::jacobian(&q, &p).determinant().abs() < 1e-15);
    // and the closed-form inverse, found from the table, round-trips
    let run = arm_round_trip::<OffsetArm>(
        21,
        20_000,
        1.0,
        |r| std::array::from_fn(|_| r.range(-PI, PI)),
        &p,
    );
    assert_eq!(run.filtered_misses, 0, "{run:?}");
    assert!(run.misses <= 2, "{run:?}");
    assert!(run.solutions as f64 >= 7.9 * run.samples as f64, "{run:?}");
}

dh_chain! {
    // Franka Emika Panda, modified (proximal) D-H as Franka publishes it: seven joints
    chain Panda {
        convention: proximal;
        columns: a, d, alpha, theta;
        joints { revolute q1, q2, q3, q4, q5, q6, q7; }
        table {
            0, 0.333, 0, q1;
            0, 0, -pi/2, q2;
            0, 0.316, pi/2, q3;
            0.0825, 0, pi/2, q4;
            -0.0825, 0.384, -pi/2, q5;
            0, 0, pi/2, q6;
            0.088, 0, pi/2, q7;
        }
        tool: trans(0, 0, 0.107);
    }
}

#[test]
fn a_redundant_arm_gets_its_manipulability() {
    let p = PandaParams {};
    let mut rng = Rng(13);
    for _ in 0..500 {
        let q: [f64; 7] = std::array::from_fn(|_| rng.range(-PI, PI));
        let j = Panda::jacobian(&q, &p);
        let want = (j * j.transpose()).determinant().max(0.0).sqrt();
        let w = Panda::manipulability(&q, &p);
        assert!((w - want).abs() <= 1e-12 * (1.0 + want), "{w} {want}");
        // a short chain's: sqrt(det(J^T J))
        let q3 = [q[0], q[1], q[2]];
        let jt = Twisted::jacobian(&q3, &TwistedParams::default());
        let want = (jt.transpose() * jt).determinant().max(0.0).sqrt();
        let w = Twisted::manipulability(&q3, &TwistedParams::default());
        assert!((w - want).abs() <= 1e-12 * (1.0 + want), "{w} {want}");
    }
    // stretched out with q2 = q4 = q6 = 0 the axes of q1, q3, q5 and q7 line up: singular
    let straight = [0.4, 0.0, -0.3, 0.0, 0.7, 0.0, 0.2];
    assert!(Panda::manipulability(&straight, &p) < 1e-9);
    // a six-joint arm's is |det J|
    let pa = OffsetArmParams::default();
    let q6 = [0.1, 0.5, -0.4, 0.3, 1.0, -0.2];
    let det = OffsetArm::jacobian(&q6, &pa).determinant().abs();
    assert!((OffsetArm::manipulability(&q6, &pa) - det).abs() <= 1e-12);
}
