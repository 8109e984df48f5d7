//! Generated code for serial chains against independent numeric references: the product of
//! the D-H matrices in nalgebra, central finite differences, and the appendix (A3-A4).
#![forbid(unsafe_code)]

use codegen::cas::{canonical, equal};
use dh_macro::dh_chain;
use generated::article_limb::{
    Lower, LowerParams, ReferenceLimb, ReferenceLimbParams, Upper, UpperParams,
};
use nalgebra::{Matrix4, Vector3};
use std::f64::consts::PI;
use tests::frames::{distal, fd_jacobian, proximal, rx, ry, rz, tr};
use tests::{article_table, entry, parse_fixture};

dh_chain! {
    // PUMA 560, standard (distal) D-H parameters as published by Corke and Armstrong.
    chain Puma560 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, 0, 0, pi/2;
            q2, 0, a2, 0;
            q3, d3, a3, -pi/2;
            q4, d4, 0, pi/2;
            q5, 0, 0, -pi/2;
            q6, 0, 0, 0;
        }
    }

    // The Stanford arm (Spong's frames): a prismatic third joint.
    chain Stanford {
        convention: distal;
        columns: d, theta, a, alpha;
        parameters { d1 = 0.412, d2 = 0.154, d6 = 0.263 }
        joints { revolute q1, q2; prismatic d3; revolute q4, q5, q6; }
        table {
            d1, q1, 0, -pi/2;
            d2, q2, 0, pi/2;
            d3, 0, 0, 0;
            0, q4, 0, -pi/2;
            0, q5, 0, pi/2;
            d6, q6, 0, 0;
        }
        tool_point flange: [0, 0, 0.05];
    }

    // A proximal (modified) chain with a coupled cell, a prismatic joint, base and tool.
    chain Proximal4 {
        convention: proximal;
        columns: alpha, a, theta, d;
        parameters { l1 = 0.3, l2 = 0.4 }
        joints { revolute q1, q2, q3; prismatic s4; }
        table {
            0, 0, q1, l1;
            -pi/2, 0.1, q2, 0;
            0, l2, q3 - pi/2, 0.05;
            pi/3, 0, 2*q1, s4;
        }
        base: trans(0.1, 0, 0.2) * rotz(pi/6);
        tool: rotx(pi/4) * trans(0, 0, 0.12);
    }
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn angles<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| (self.next() * 2.0 - 1.0) * PI)
    }
}

fn close(a: &Matrix4<f64>, b: &Matrix4<f64>, rel: f64) -> bool {
    (a - b).abs().max() <= rel * (1.0 + b.abs().max())
}

fn puma_ref(q: &[f64; 6], p: &Puma560Params) -> Matrix4<f64> {
    distal(0., q[0], 0., PI / 2.)
        * distal(0., q[1], p.a2, 0.)
        * distal(p.d3, q[2], p.a3, -PI / 2.)
        * distal(p.d4, q[3], 0., PI / 2.)
        * distal(0., q[4], 0., -PI / 2.)
        * distal(0., q[5], 0., 0.)
}
fn stanford_ref(q: &[f64; 6], p: &StanfordParams) -> Matrix4<f64> {
    distal(p.d1, q[0], 0., -PI / 2.)
        * distal(p.d2, q[1], 0., PI / 2.)
        * distal(q[2], 0., 0., 0.)
        * distal(0., q[3], 0., -PI / 2.)
        * distal(0., q[4], 0., PI / 2.)
        * distal(p.d6, q[5], 0., 0.)
}
fn proximal_ref(q: &[f64; 4], p: &Proximal4Params) -> Matrix4<f64> {
    tr(0.1, 0., 0.2)
        * rz(PI / 6.)
        * proximal(0., 0., q[0], p.l1)
        * proximal(-PI / 2., 0.1, q[1], 0.)
        * proximal(0., p.l2, q[2] - PI / 2., 0.05)
        * proximal(PI / 3., 0., 2. * q[0], q[3])
        * rx(PI / 4.)
        * tr(0., 0., 0.12)
}
fn lower_ref(q: &[f64; 3], l1: f64) -> Matrix4<f64> {
    distal(0., q[0], 0., -PI / 2.) * distal(l1, q[1], 0., -PI / 2.) * distal(0., q[2], 0., 0.)
}
fn upper_ref(q: &[f64; 3]) -> Matrix4<f64> {
    distal(0., q[0], 0., PI / 2.)
        * distal(0., q[1], q[2], 0.)
        * distal(0., -q[1], 0., -PI / 2.)
        * distal(0., -q[0], 0., 0.)
}

#[test]
fn transforms_equal_the_numeric_dh_product() {
    let mut rng = Rng(7);
    for _ in 0..500 {
        let q: [f64; 6] = rng.angles();
        let pp = Puma560Params {
            a2: 0.2 + rng.next(),
            ..Puma560Params::default()
        };
        assert!(close(
            &Puma560::transform(&q, &pp),
            &puma_ref(&q, &pp),
            1e-12
        ));
        let mut qs = q;
        qs[2] = rng.next() + 0.2;
        let ps = StanfordParams::default();
        assert!(close(
            &Stanford::transform(&qs, &ps),
            &stanford_ref(&qs, &ps),
            1e-12
        ));
        let q4 = [q[0], q[1], q[2], rng.next()];
        let pr = Proximal4Params {
            l1: rng.next(),
            l2: rng.next(),
        };
        assert!(close(
            &Proximal4::transform(&q4, &pr),
            &proximal_ref(&q4, &pr),
            1e-12
        ));
        let l1 = 10.0 + 100.0 * rng.next();
        let ql = [q[0], q[1], q[2]];
        assert!(close(
            &Lower::transform(&ql, &LowerParams { L1: l1 }),
            &lower_ref(&ql, l1),
            1e-12
        ));
        let qu = [q[3], q[4], 20.0 + 50.0 * rng.next()];
        assert!(close(
            &Upper::transform(&qu, &UpperParams {}),
            &upper_ref(&qu),
            1e-12
        ));
        // The reference limb T1 C T2, with C = Ry(-pi/3) (Eq. 1).
        let qr = [q[0], q[1], q[2], qu[0], qu[1], qu[2]];
        let t = lower_ref(&ql, l1) * ry(-PI / 3.) * upper_ref(&qu);
        assert!(close(
            &ReferenceLimb::transform(&qr, &ReferenceLimbParams { L1: l1 }),
            &t,
            1e-12
        ));
    }
}

#[test]
fn frames_are_the_partial_products() {
    let mut rng = Rng(11);
    let q: [f64; 6] = rng.angles();
    let p = Puma560Params::default();
    let frames = Puma560::frames(&q, &p);
    let rows = [
        distal(0., q[0], 0., PI / 2.),
        distal(0., q[1], p.a2, 0.),
        distal(p.d3, q[2], p.a3, -PI / 2.),
        distal(p.d4, q[3], 0., PI / 2.),
        distal(0., q[4], 0., -PI / 2.),
        distal(0., q[5], 0., 0.),
    ];
    let mut acc = Matrix4::identity();
    for (k, r) in rows.iter().enumerate() {
        acc *= r;
        assert!(close(&frames[k], &acc, 1e-12), "frame {k}");
    }
}

/// Central differences of a transform: `[omega; v]` of the point `local` (in the last frame).
#[test]
fn jacobians_agree_with_central_differences() {
    let mut rng = Rng(3);
    for _ in 0..50 {
        let q: [f64; 6] = rng.angles();
        let p = Puma560Params::default();
        let fd = fd_jacobian(|q| Puma560::transform(q, &p), &q, Vector3::zeros());
        assert!((Puma560::jacobian(&q, &p) - fd).abs().max() < 1e-7);
        let mut qs = q;
        qs[2] = 0.3 + rng.next();
        let ps = StanfordParams::default();
        let fd = fd_jacobian(
            |q| Stanford::transform(q, &ps),
            &qs,
            Vector3::new(0., 0., 0.05),
        );
        assert!((Stanford::jacobian(&qs, &ps) - fd).abs().max() < 1e-7);
        let q4 = [q[0], q[1], q[2], rng.next()];
        let pr = Proximal4Params::default();
        let fd = fd_jacobian(|q| Proximal4::transform(q, &pr), &q4, Vector3::zeros());
        assert!((Proximal4::jacobian(&q4, &pr) - fd).abs().max() < 1e-7);
        let ql = [q[0], q[1], q[2]];
        let fd = fd_jacobian(
            |q| Lower::transform(q, &LowerParams::default()),
            &ql,
            Vector3::zeros(),
        );
        assert!(
            (Lower::jacobian(&ql, &LowerParams::default()) - fd)
                .abs()
                .max()
                < 1e-6
        );
        let qu = [q[3], q[4], 30. + 40. * rng.next()];
        let fd = fd_jacobian(
            |q| Upper::transform(q, &UpperParams {}),
            &qu,
            Vector3::zeros(),
        );
        assert!((Upper::jacobian(&qu, &UpperParams {}) - fd).abs().max() < 1e-6);
        let qr = [q[0], q[1], q[2], q[3], q[4], 30. + 40. * rng.next()];
        let pl = ReferenceLimbParams::default();
        let fd = fd_jacobian(|q| ReferenceLimb::transform(q, &pl), &qr, Vector3::zeros());
        let scale = 1.0 + fd.abs().max();
        assert!((ReferenceLimb::jacobian(&qr, &pl) - fd).abs().max() < 1e-7 * scale);
    }
}

#[test]
fn determinant_factors_multiply_to_the_determinant() {
    let mut rng = Rng(5);
    for _ in 0..100 {
        let q: [f64; 6] = rng.angles();
        let p = Puma560Params::default();
        let f = Puma560::det_factors(&q, &p);
        let product = f
            .iter()
            .zip(Puma560::DET_MULTIPLICITIES)
            .fold(Puma560::DET_UNIT, |acc, (v, m)| acc * v.powi(m as i32));
        let det = Puma560::jacobian(&q, &p).determinant();
        assert!(
            (product - det).abs() < 1e-12 * (1.0 + det.abs()),
            "{product} vs {det}"
        );
    }
    assert_eq!(Stanford::TOOL_POINT, "flange");
    assert_eq!(Puma560::TOOL_POINT, "origin");
    // The wrist singularity s5 = 0 is one of the factors, found by the block structure.
    assert!(Puma560::DET_FACTORS_TEXT.contains(&"sin(q_5)"));
    // a_2, the elbow, the shoulder and the wrist, each proved irreducible, named by what is in
    // it
    const { assert!(Puma560::DET_FACTORS_PROVED) };
    let mut involve = Puma560::DET_FACTORS_INVOLVE.to_vec();
    involve.sort_unstable();
    assert_eq!(
        involve,
        [
            "joints q2, q3; parameters a2, a3, d4",
            "joints q3; parameters a3, d4",
            "joints q5",
            "parameters a2",
        ]
    );
}

#[test]
fn generated_reference_limb_equals_appendix_a3_a4() {
    let table = article_table();
    let printed = parse_fixture(include_str!("../fixtures/paper/a3_a4.txt"), &table).unwrap();
    for (k, text) in ReferenceLimb::TRANSFORM_TEXT.iter().enumerate() {
        let derived = table.parse(text).unwrap();
        let name = format!("t{}{}", k / 4 + 1, k % 4 + 1);
        assert_eq!(
            equal(&derived, entry(&printed, &name)),
            Ok(true),
            "{name}: {text}"
        );
    }
    // The numeric code agrees with the printed appendix at random configurations.
    let mut rng = Rng(13);
    for _ in 0..100 {
        let q: [f64; 6] = rng.angles();
        let p = ReferenceLimbParams {
            L1: 50.0 + rng.next() * 20.0,
        };
        let t = ReferenceLimb::transform(&q, &p);
        let value = |s: &codegen::cas::Symbol| match s.name() {
            "L1" => Some(p.L1),
            "L4" => Some(q[5]),
            n => n
                .strip_prefix("theta")
                .and_then(|k| k.parse::<usize>().ok())
                .map(|k| q[k - 1]),
        };
        for k in 0..12 {
            let name = format!("t{}{}", k / 4 + 1, k % 4 + 1);
            let want = canonical(entry(&printed, &name))
                .unwrap()
                .eval(&value)
                .unwrap();
            assert!(
                (t[(k / 4, k % 4)] - want).abs() < 1e-12 * (1.0 + want.abs()),
                "{name}"
            );
        }
    }
}

#[test]
fn operation_counts() {
    // Deterministic counts of the emitted code; wrenfold's Rust for the same 3x4 matrix has 113.
    assert_eq!(ReferenceLimb::TRANSFORM_OPS, 74);
    const { assert!(ReferenceLimb::TRANSFORM_OPS <= 80) };
    assert_eq!(Upper::TRANSFORM_OPS, 6);
    assert_eq!(Puma560::TRANSFORM_OPS, 106);
}

dh_chain! {
    // One revolute joint: the transform holds cos q1 and sin q1 from the emitted `sin_cos`.
    chain OneJoint {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute q1; }
        table {
            q1, 0, 1, 0;
        }
    }
}

#[test]
fn emitted_sin_cos_matches_the_standard_library() {
    let p = OneJointParams {};
    let mut rng = Rng(17);
    let mut worst = 0.0f64;
    for k in 0..200_000 {
        // Small angles, quadrant boundaries and large arguments up to 1e6.
        let x = match k % 4 {
            0 => (rng.next() * 2.0 - 1.0) * 4.0,
            1 => (k as f64) * PI / 4.0 * if k % 8 == 1 { -1.0 } else { 1.0 },
            2 => (rng.next() * 2.0 - 1.0) * 1e3,
            _ => (rng.next() * 2.0 - 1.0) * 1e6,
        };
        let t = OneJoint::transform(&[x], &p);
        let err = (t[(0, 0)] - x.cos()).abs().max((t[(1, 0)] - x.sin()).abs());
        worst = worst.max(err);
    }
    assert!(
        worst < 1e-15,
        "largest difference from f64::sin_cos: {worst:e}"
    );
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let t = OneJoint::transform(&[bad], &p);
        assert!(t[(0, 0)].is_nan() && t[(1, 0)].is_nan());
    }
}

#[test]
fn both_front_ends_generate_the_same_chain() {
    // The PUMA 560 from the macro above and from generated/models/puma560.dh.
    let mut rng = Rng(19);
    for _ in 0..100 {
        let q: [f64; 6] = rng.angles();
        let a = Puma560::transform(&q, &Puma560Params::default());
        let b = generated::puma560::Puma560::transform(
            &q,
            &generated::puma560::Puma560Params::default(),
        );
        assert_eq!(a, b);
    }
    assert_eq!(
        Puma560::TRANSFORM_TEXT,
        generated::puma560::Puma560::TRANSFORM_TEXT
    );
}

dh_chain! {
    // A planar 3R arm: its twist has three rows that vanish identically (wx, wy, vz).
    chain Planar3 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { l1 = 1.0, l2 = 0.8, l3 = 0.3 }
        joints { revolute q1, q2, q3; }
        table {
            q1, 0, l1, 0;
            q2, 0, l2, 0;
            q3, 0, l3, 0;
        }
    }
}

#[test]
fn a_planar_chain_gets_the_determinant_of_its_planar_jacobian() {
    use dh_runtime::Chain;
    assert_eq!(Planar3::DET_ROWS, ["wz", "vx", "vy"]);
    // the elbow: det = l1 l2 sin(q2), whatever the wrist
    assert_eq!(
        Planar3::DET_FACTORS_TEXT.len(),
        3,
        "{:?}",
        Planar3::DET_FACTORS_TEXT
    );
    assert!(
        Planar3::DET_FACTORS_TEXT.contains(&"sin(q_2)"),
        "{:?}",
        Planar3::DET_FACTORS_TEXT
    );
    let p = Planar3Params::default();
    for q in [[0.3, 1.1, -0.4], [1.0, -0.2, 2.0], [0.0, 0.0, 0.5]] {
        let j = Planar3::jacobian(&q, &p);
        let planar = dh_runtime::nalgebra::Matrix3::from_fn(|r, c| j[([2, 3, 4][r], c)]);
        let det = <Planar3 as Chain<3>>::jacobian_det(&q, &p).unwrap();
        assert!((det - planar.determinant()).abs() < 1e-12, "{det}");
        assert!((det - p.l1 * p.l2 * q[1].sin()).abs() < 1e-12);
    }
    // Table II alone only translates its end: its Jacobian's velocity rows give Eq. 75's
    // upper block
    assert_eq!(generated::article_limb::Upper::DET_ROWS, ["vx", "vy", "vz"]);
    assert_eq!(
        generated::article_limb::Upper::DET_FACTORS_TEXT,
        ["L_4", "c_5"]
    );
    assert_eq!(generated::article_limb::Upper::DET_MULTIPLICITIES, [2, 1]);
}
