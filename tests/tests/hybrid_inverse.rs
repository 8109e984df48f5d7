//! The inverse kinematics of the article's manipulator (Section 4) against Table IV and
//! Eq. 71, its derived relations against Eq. 39-64, and its errors.
#![forbid(unsafe_code)]

use codegen::cas::{canonical, Poly, Symbol};
use codegen::model::{derive_inverse, parse_declaration, Inverse, InverseStep};
use dh_runtime::nalgebra::Matrix4;
use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::PI;
use tests::angle_close;
use tests::solvers::{inverse, InverseBranch, InverseError, InverseOptions, RigidityDefect};
use tests::{article_table, WORKED_EXAMPLE_Q};

const MODEL: &str = include_str!("../../generated/models/hybrid.dh");

/// Table IV as printed (theta2 = ±1.0472 is ±pi/3 rounded, kept as the article prints it).
#[allow(clippy::approx_constant)]
/// Table IV: theta1, theta2, theta3, L2, L3, theta4, theta5, L4, L5, L6 (rad, cm).
const TABLE_IV: [[f64; 10]; 4] = [
    [
        0.3788, -1.0472, 0.4080, 92.467, 62.623, 1.3642, -0.0039, 68.855, 67.986, 67.916,
    ],
    [
        0.3788, -1.0472, 0.4080, 92.467, 62.623, -1.7774, 3.1455, 68.855, 67.986, 67.916,
    ],
    [
        -2.7628, 1.0472, -2.7336, 49.0, 81.0, 1.3481, 2.3901, 60.0, 59.0, 70.0,
    ],
    [
        -2.7628, 1.0472, -2.7336, 49.0, 81.0, -1.7935, 0.7515, 60.0, 59.0, 70.0,
    ],
];

/// Eq. 69.
const EQ_69: [f64; 6] = [PI / 3.0, 49.0, 81.0, 60.0, 59.0, 70.0];

/// The exact pose of Table III's 4th solution: the forward solution of Eq. 69 nearest to it.
fn worked_example_pose() -> (Matrix4<f64>, [f64; 6]) {
    let p = HybridParams::default();
    let q = Hybrid::forward(&EQ_69, &p)
        .iter()
        .filter_map(|b| match b {
            dh_runtime::ForwardBranch::Solved(q) => Some(*q),
            _ => None,
        })
        .find(|q| (0..6).all(|k| angle_close(q[k], WORKED_EXAMPLE_Q[k], 2e-4) || k == 5))
        .expect("Table III's 4th solution");
    (Hybrid::transform(&q, &p), q)
}

/// A solution as a row of Table IV.
fn as_row(s: &dh_runtime::InverseSolution<6, 6>) -> [f64; 10] {
    let [t1, t2, t3, t4, t5, l4] = s.joints;
    let [_, l2, l3, _, l5, l6] = s.active;
    [t1, t2, t3, l2, l3, t4, t5, l4, l5, l6]
}

fn matches(s: &dh_runtime::InverseSolution<6, 6>, row: &[f64; 10], tol: f64) -> bool {
    let got = as_row(s);
    (0..10).all(|k| match k {
        0 | 1 | 2 | 5 | 6 => angle_close(got[k], row[k], tol),
        _ => (got[k] - row[k]).abs() <= tol,
    })
}

#[test]
fn all_4_rows_of_table_iv_in_2_configurations() {
    let (t, _) = worked_example_pose();
    let sols = inverse(&t, &HybridParams::default(), &InverseOptions::default()).unwrap();
    assert_eq!(sols.iter().count(), 4);
    let found: Vec<_> = sols.solutions().copied().collect();
    assert_eq!(found.len(), 4);
    let mut used = [false; 4];
    for row in &TABLE_IV {
        let k = found
            .iter()
            .enumerate()
            .position(|(k, s)| !used[k] && matches(s, row, 2e-3))
            .unwrap_or_else(|| panic!("no solution for {row:?} among {found:?}"));
        used[k] = true;
    }
    assert_eq!(sols.configurations(), 2);
    // Rows 1-2 and 3-4 share a configuration.
    let config = |row: &[f64; 10]| {
        found
            .iter()
            .find(|s| matches(s, row, 2e-3))
            .map(|s| s.configuration)
    };
    assert_eq!(config(&TABLE_IV[0]), config(&TABLE_IV[1]));
    assert_eq!(config(&TABLE_IV[2]), config(&TABLE_IV[3]));
    assert_ne!(config(&TABLE_IV[0]), config(&TABLE_IV[2]));
}

#[test]
fn every_solution_reproduces_the_pose_and_the_legs() {
    let (t, _) = worked_example_pose();
    let p = HybridParams::default();
    let options = InverseOptions {
        negative_lengths: true,
        limits: None,
        ..Default::default()
    };
    let sols = inverse(&t, &p, &options).unwrap();
    assert_eq!(sols.iter().count(), 16);
    assert_eq!(sols.solutions().count(), 16);
    let mut negative = 0;
    for s in sols.solutions() {
        let back = Hybrid::transform(&s.joints, &p);
        assert!((back - t).abs().max() < 1e-9, "{back} vs {t}");
        let mut known = [0.0; 10];
        known[..6].copy_from_slice(&s.joints);
        for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(&s.active) {
            known[*i] = *a;
        }
        for c in Hybrid::constraints(&known, &p) {
            assert!(c.abs() < 1e-9, "constraint residual {c}");
        }
        // the lower legs share a sign, and the upper legs share L4's (footnotes 11, 12)
        let [_, l2, l3, l4, l5, l6] = s.active;
        assert_eq!(l2.signum(), l3.signum());
        assert_eq!(l4.signum(), l5.signum());
        assert_eq!(l4.signum(), l6.signum());
        if l2 < 0.0 || l4 < 0.0 {
            negative += 1;
        }
    }
    assert_eq!(negative, 12);
}

#[test]
fn eq_71_the_decoupled_translation() {
    let (t, _) = worked_example_pose();
    let p = HybridParams::default();
    let sols = inverse(&t, &p, &InverseOptions::default()).unwrap();
    let s = sols
        .solutions()
        .find(|s| matches(s, &TABLE_IV[0], 2e-3))
        .unwrap();
    // T2 = (T1 C)^-1 T
    let t2 = Hybrid::frame_f4u(&s.joints, &p).try_inverse().unwrap() * t;
    let eq71 = Matrix4::new(
        1., 0., 0., 14.124, 0., 1., 0., 67.390, 0., 0., 1., -0.274, 0., 0., 0., 1.,
    );
    assert!((t2 - eq71).abs().max() < 2e-3, "{t2}");
}

#[test]
fn limits_make_a_pose_out_of_reach_naming_the_limb() {
    let (t, _) = worked_example_pose();
    let p = HybridParams::default();
    let mut limits = [
        (-PI, PI),
        (0.0, 100.0),
        (0.0, 100.0),
        (0.0, 100.0),
        (0.0, 100.0),
        (0.0, 100.0),
    ];
    // L2 at most 60: only the configuration of Eq. 69 (L2 = 49) remains.
    limits[1] = (0.0, 60.0);
    let options = InverseOptions {
        negative_lengths: false,
        limits: Some(limits),
        ..Default::default()
    };
    let sols = inverse(&t, &p, &options).unwrap();
    assert_eq!(sols.solutions().count(), 2);
    assert_eq!(sols.configurations(), 1);
    let rejected = sols.branches()[..4]
        .iter()
        .filter(|b| matches!(b, InverseBranch::OutOfRange { active: "L2", .. }))
        .count();
    assert_eq!(rejected, 2);
    // L3 at most 50 as well: no branch remains, and the error names the limb.
    limits[2] = (0.0, 50.0);
    let options = InverseOptions {
        negative_lengths: false,
        limits: Some(limits),
        ..Default::default()
    };
    match inverse(&t, &p, &options) {
        Err(InverseError::OutOfReach {
            active,
            value,
            range,
        }) => {
            assert!(active == "L2" || active == "L3", "{active}");
            assert!(value < range.0 || value > range.1);
            let msg = InverseError::OutOfReach {
                active,
                value,
                range,
            }
            .to_string();
            assert!(msg.contains(active), "{msg}");
        }
        other => panic!("expected out of reach, got {other:?}"),
    }
}

#[test]
fn non_rigid_poses_are_rejected() {
    let (t, _) = worked_example_pose();
    let p = HybridParams::default();
    let opts = InverseOptions::default();
    let mut scaled = t;
    for r in 0..3 {
        for c in 0..3 {
            scaled[(r, c)] *= 1.01;
        }
    }
    assert!(matches!(
        inverse(&scaled, &p, &opts),
        Err(InverseError::NotRigid(
            RigidityDefect::NotOrthonormal { .. }
        ))
    ));
    let mut mirrored = t;
    for c in 0..3 {
        mirrored[(0, c)] = -mirrored[(0, c)];
    }
    assert_eq!(
        inverse(&mirrored, &p, &opts).err(),
        Some(InverseError::NotRigid(RigidityDefect::Reflection))
    );
    let mut nan = t;
    nan[(1, 3)] = f64::NAN;
    assert_eq!(
        inverse(&nan, &p, &opts).err(),
        Some(InverseError::NotRigid(RigidityDefect::NonFinite))
    );
    let mut row = t;
    row[(3, 0)] = 0.5;
    assert_eq!(
        inverse(&row, &p, &opts).err(),
        Some(InverseError::NotRigid(RigidityDefect::LastRow))
    );
}

#[test]
fn spherical_degeneracies_are_reported_not_nan() {
    let p = HybridParams::default();
    // s2 = 0 (theta2 = 0): row 3 of the rotation no longer determines theta3.
    let q = [0.3, 0.0, 0.7, 0.4, 0.5, 55.0];
    let t = Hybrid::transform(&q, &p);
    assert_eq!(
        inverse(&t, &p, &InverseOptions::default()).err(),
        Some(InverseError::Singular { unknown: "theta3" })
    );
    // c5 = 0 (theta5 = pi/2): T2 points along z_4u and theta4 is free in the branches of
    // that lower configuration, though the actives are fixed (a coupled branch with theta4
    // free); the other lower configuration sees another T2 and solves.
    let q = [0.3, 1.0, 0.7, 0.4, PI / 2.0, 55.0];
    let t = Hybrid::transform(&q, &p);
    let sols = inverse(&t, &p, &InverseOptions::default()).unwrap();
    let coupled = sols.branches()[..4]
        .iter()
        .filter(|b| matches!(b, InverseBranch::Coupled(c) if c.free == "theta4"))
        .count();
    assert_eq!(coupled, 2);
    assert_eq!(sols.solutions().count(), 4);
    for s in sols.solutions() {
        assert!((Hybrid::transform(&s.joints, &p) - t).abs().max() < 1e-9);
    }
    // Near (not at) those sets the solutions are finite and reproduce the pose.
    for q in [
        [0.3, 1e-7, 0.7, 0.4, 0.5, 55.0],
        [0.3, 1.0, 0.7, 0.4, PI / 2.0 - 1e-7, 55.0],
    ] {
        let t = Hybrid::transform(&q, &p);
        let sols = inverse(&t, &p, &InverseOptions::default()).unwrap();
        for s in sols.solutions() {
            assert!(s.joints.iter().chain(&s.active).all(|x| x.is_finite()));
            let back = Hybrid::transform(&s.joints, &p);
            assert!((back - t).abs().max() < 1e-6, "{back} vs {t}");
        }
    }
}

// ---- the derived relations against Section 4 ----

fn derived() -> Inverse {
    let decl = parse_declaration(MODEL).unwrap();
    derive_inverse(&decl.chains[0]).unwrap()
}

fn table() -> codegen::cas::SymbolTable {
    let mut t = article_table();
    for r in 1..=3 {
        for c in 1..=3 {
            t.insert(Symbol::constant(&format!("q{r}{c}")));
        }
    }
    for s in ["rx", "ry", "rz"] {
        t.insert(Symbol::constant(s));
    }
    t
}

fn poly(s: &str) -> Poly {
    canonical(&table().parse(s).unwrap()).unwrap()
}

#[test]
fn lower_relations_eq_39_to_46() {
    let inv = derived();
    let InverseStep::Spherical(s) = &inv.steps[0] else {
        panic!("step 1 is spherical");
    };
    assert_eq!(s.row, Some(2));
    // Eq. 39-41: row 3 of Q
    assert_eq!(s.relation[0], poly("-s2 c3/2 - √3 c2/2"));
    assert_eq!(s.relation[1], poly("s2 s3"));
    assert_eq!(s.relation[2], poly("√3 s2 c3/2 - c2/2"));
    // Eq. 42, 43 and 40 solved: (c2, s2 c3, s2 s3)
    assert_eq!(s.basis, [poly("c2"), poly("s2 c3"), poly("s2 s3")]);
    assert_eq!(s.unit[0], poly("-(√3 q31 + q33)/2"));
    assert_eq!(s.unit[1], poly("-(q31 - √3 q33)/2"));
    assert_eq!(s.unit[2], poly("q32"));
    // Eq. 44: tan theta3 = s2 s3 / (s2 c3) = -2 q32 / (q31 - √3 q33)
    assert_eq!(
        s.unit[2].mul(&poly("q31 - √3 q33")),
        poly("-2 q32").mul(&s.unit[1])
    );
}

#[test]
fn theta1_relations_eq_47_to_52() {
    let inv = derived();
    let InverseStep::Azimuth(a) = &inv.steps[1] else {
        panic!("step 2 is the azimuth");
    };
    // Eq. 47, 48: q12 and q22 from R = Rz(theta1) Q'
    let q12 = poly("c1")
        .mul(a.rest.get(0, 1))
        .sub(&poly("s1").mul(a.rest.get(1, 1)));
    let q22 = poly("s1")
        .mul(a.rest.get(0, 1))
        .add(&poly("c1").mul(a.rest.get(1, 1)));
    assert_eq!(q12, poly("s1 c3 - c1 c2 s3"));
    assert_eq!(q22, poly("-c1 c3 - s1 c2 s3"));
    // Column 2 alone is Eq. 49-52: weight a1 = b1, a1 s1 = -a2, b1 c1 = -b2.
    let [weight, cos_w, sin_w] = &a.columns[1];
    assert_eq!(*weight, poly("c3^2 + c2^2 s3^2"));
    assert_eq!(*sin_w, poly("-(-c3 q12 + c2 s3 q22)"));
    assert_eq!(*cos_w, poly("-(c2 s3 q12 + c3 q22)"));
    // The three columns together never vanish: their weights sum to 2.
    let total = a.columns.iter().fold(Poly::zero(), |acc, c| acc.add(&c[0]));
    assert_eq!(total, Poly::int(2));
}

#[test]
fn upper_relations_eq_57_to_64() {
    let inv = derived();
    let InverseStep::Spherical(s) = &inv.steps[2] else {
        panic!("step 3 is spherical");
    };
    assert_eq!(s.frame.as_deref(), Some("F4u"));
    // Eq. 57-60: the translation of T2
    assert_eq!(s.relation[0], poly("L4 c4 c5"));
    assert_eq!(s.relation[1], poly("L4 s4 c5"));
    assert_eq!(s.relation[2], poly("L4 s5"));
    // Eq. 63, 64, 62: s5 = rz / L4, c5 s4 = ry / L4, c5 c4 = rx / L4
    assert_eq!(s.basis, [poly("s5"), poly("c5 c4"), poly("c5 s4")]);
    assert_eq!(s.unit, [poly("rz"), poly("rx"), poly("ry")]);
    // Eq. 61: the basis is a unit vector, so L4 = sqrt(rx^2 + ry^2 + rz^2)
    let norm = s
        .basis
        .iter()
        .fold(Poly::zero(), |acc, b| acc.add(&b.mul(b)));
    assert!(norm.is_one());
}

#[test]
fn inverse_formulas_snapshot() {
    insta::assert_snapshot!(
        "inverse_formulas",
        [
            Hybrid::INVERSE_RELATIONS_TEXT.join("\n"),
            Hybrid::INVERSE_TEXT.join("\n"),
        ]
        .join("\n\n")
    );
    // What the snapshot shows is decided by the exact comparisons above; here, that the
    // printed constants are the derived ones.
    let inv = derived();
    let InverseStep::Spherical(s) = &inv.steps[0] else {
        panic!()
    };
    let text = codegen::model::formula("", &s.unit[0]).unwrap().text;
    assert_eq!(Hybrid::INVERSE_TEXT[0], format!("c_2 = {text}"));
    assert_eq!(Hybrid::INVERSE_STEP_1_OPS, 6);
    assert_eq!(Hybrid::INVERSE_STEP_3_OPS, 0);
}
