//! The forward kinematics of the article's manipulator (Section 3) against Table III and
//! Eq. 70, with the coefficient formulas against Eq. 16 and 33.
#![forbid(unsafe_code)]

use codegen::cas::canonical;
use codegen::model::{derive_mechanism, parse_declaration};
use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::PI;
use tests::angle_close;
use tests::article_table;
use tests::solvers::{forward, trig_roots, ForwardBranch, TrigRoots};

/// Table III: (theta1, theta3, theta4, theta5), rad.
const TABLE_III: [[f64; 4]; 16] = [
    [-2.7628, -2.7336, 1.7935, 0.7515],
    [-2.7628, -2.7336, -1.3481, 2.3901],
    [-2.7628, -2.7336, -1.7935, 0.7515],
    [-2.7628, -2.7336, 1.3481, 2.3901],
    [-2.7628, 1.5209, 1.7935, 0.7515],
    [-2.7628, 1.5209, -1.3481, 2.3901],
    [-2.7628, 1.5209, -1.7935, 0.7515],
    [-2.7628, 1.5209, 1.3481, 2.3901],
    [-1.9496, -2.5702, 1.7935, 0.7515],
    [-1.9496, -2.5702, -1.3481, 2.3901],
    [-1.9496, -2.5702, -1.7935, 0.7515],
    [-1.9496, -2.5702, 1.3481, 2.3901],
    [-1.9496, 1.6808, 1.7935, 0.7515],
    [-1.9496, 1.6808, -1.3481, 2.3901],
    [-1.9496, 1.6808, -1.7935, 0.7515],
    [-1.9496, 1.6808, 1.3481, 2.3901],
];

/// Eq. 69: theta2, L2, L3, L4, L5, L6.
const EQ_69: [f64; 6] = [PI / 3.0, 49.0, 81.0, 60.0, 59.0, 70.0];

fn solutions() -> Vec<[f64; 6]> {
    forward(&EQ_69, &HybridParams::default())
        .iter()
        .map(|b| match b {
            ForwardBranch::Solved(q) => *q,
            other => panic!("branch without a solution: {other:?}"),
        })
        .collect()
}

#[test]
fn all_16_rows_of_table_iii() {
    let sols = solutions();
    assert_eq!(sols.len(), 16);
    let mut used = [false; 16];
    for row in TABLE_III {
        let k = sols.iter().enumerate().position(|(k, q)| {
            !used[k]
                && angle_close(q[0], row[0], 2e-4)
                && angle_close(q[2], row[1], 2e-4)
                && angle_close(q[3], row[2], 2e-4)
                && angle_close(q[4], row[3], 2e-4)
        });
        let k = k.unwrap_or_else(|| panic!("no solution for row {row:?} among {sols:?}"));
        used[k] = true;
    }
    // Every solution satisfies the four leg constraints.
    let p = HybridParams::default();
    for q in &sols {
        let mut known = [0.0; 10];
        known[..6].copy_from_slice(q);
        for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(EQ_69) {
            known[*i] = a;
        }
        for (step, unknown) in Hybrid::FORWARD_STEPS.iter().zip(Hybrid::FORWARD_UNKNOWNS) {
            let [a, b, c, ..] = step(&known, &p);
            let x = known[unknown];
            assert!((a * x.cos() + b * x.sin() + c).abs() < 1e-9 * (a.abs() + b.abs() + c.abs()));
        }
    }
}

#[test]
fn eight_distinct_poses_and_eq_70() {
    let p = HybridParams::default();
    let poses: Vec<_> = solutions()
        .iter()
        .map(|q| Hybrid::transform(q, &p))
        .collect();
    let mut distinct: Vec<nalgebra::Matrix4<f64>> = Vec::new();
    for t in &poses {
        if !distinct
            .iter()
            .any(|d| (d - t).abs().max() < 1e-9 * (1.0 + t.abs().max()))
        {
            distinct.push(*t);
        }
    }
    assert_eq!(distinct.len(), 8);
    // The library's grouping agrees, and pairs the branches as Section 3.2 says.
    let (_, grouped) = Hybrid::forward_with_poses(&EQ_69, &p);
    assert_eq!(grouped.count, 8);
    for i in 0..8 {
        assert_eq!(grouped.pose_of.iter().filter(|x| **x == Some(i)).count(), 2);
    }
    // Eq. 70 is the pose of Table III's 4th solution (theta4 = 1.3481, theta5 = 2.3901).
    let eq70 = dh_runtime::nalgebra::Matrix4::new(
        0.9834, 0.1551, -0.0941, 2.181, 0.1778, -0.9262, 0.3324, -4.249, -0.0355, -0.3436, -0.9384,
        -23.403, 0., 0., 0., 1.,
    );
    let q4 = solutions()
        .into_iter()
        .find(|q| {
            angle_close(q[0], -2.7628, 2e-4)
                && angle_close(q[2], -2.7336, 2e-4)
                && angle_close(q[3], 1.3481, 2e-4)
        })
        .unwrap();
    let t = Hybrid::transform(&q4, &p);
    assert!((t - eq70).abs().max() < 2e-3, "{t}");
}

#[test]
fn infeasible_branches_are_reported() {
    // L2 far longer than the lower mechanism can reach: theta1 has no real solution.
    let mut active = EQ_69;
    active[1] = 500.0;
    for b in forward(&active, &HybridParams::default()) {
        assert_eq!(b, ForwardBranch::Infeasible { unknown: "theta1" });
    }
    assert_eq!(trig_roots(0.0, 0.0, 1.0), TrigRoots::Degenerate);
    assert_eq!(trig_roots(1.0, 0.0, 2.0), TrigRoots::Infeasible);
}

#[test]
fn coefficients_against_eq_16_and_33() {
    let decl = parse_declaration(include_str!("../../generated/models/hybrid.dh")).unwrap();
    let m = derive_mechanism(&decl.chains[0]).unwrap();
    let t = article_table();
    let poly = |s: &str| canonical(&t.parse(s).unwrap()).unwrap();
    // Eq. 14, 16: p1 c1 + p2 s1 + p3 = 0
    let [a, b, c] = &m.forward[0].coefficients;
    assert_eq!(a, &poly("2√3 b2 h1 s2"));
    assert_eq!(b, &poly("2 L1 b2"));
    assert_eq!(c, &poly("L1^2 - L2^2 + b2^2 + 3 h1^2"));
    // Eq. 15, 16, 19 with theta1 known: k1 = q5 c1 + q3, k2 = q6 s1 + q4, k3 = q1 c1 + q2 s1 + q7
    let [k1, k2, k3] = &m.forward[1].coefficients;
    assert_eq!(k2, &poly("-3 h1 b3x s1 - 3 h1 L1"));
    assert_eq!(
        k3,
        &poly(
            "√3 h1 b3x s2 c1 + 2 L1 b3x s1 + √3 h1 b3z c2 + L1^2 - L3^2 + b3x^2 + b3z^2 + 3 h1^2"
        )
    );
    // Erratum: Eq. 16 prints q3 = 3 h1 b3z; the derivation gives 3 h1 b3z s2.
    let printed_k1 = poly("-3 h1 b3x c2 c1 + 3 h1 b3z");
    let corrected_k1 = poly("-3 h1 b3x c2 c1 + 3 h1 b3z s2");
    assert_ne!(k1, &printed_k1);
    assert_eq!(k1, &corrected_k1);
    // Eq. 31, 33 (the difference L6 - L5 is the article's (29) - (30) negated)
    let [a5, b5, c5] = &m.forward[2].coefficients;
    assert!(a5.is_zero());
    assert_eq!(b5.neg(), poly("-2√3 L4 (h1 - h2)"));
    assert_eq!(c5.neg(), poly("L6^2 - L5^2"));
    // Eq. 32, 33, 36: w1 = g1 c5, w2 = g2
    let [w1, w2, w3] = &m.forward[3].coefficients;
    assert_eq!(w1, &poly("-6 L4 (h1 - h2) c5"));
    assert!(w2.is_zero());
    assert_eq!(w3, &poly("2 L4^2 - L5^2 - L6^2 + 6 (h1 - h2)^2"));
}

#[test]
fn only_the_corrected_q3_reproduces_table_iii() {
    // Solving Eq. 18 with the printed q3 = 3 h1 b3z (no s2) moves theta3 off Table III.
    let p = HybridParams::default();
    let (h1, b3x, b3z) = (p.h1, p.b3x, p.b3z);
    let s2 = (PI / 3.0).sin();
    let theta1 = -2.7628f64;
    let c1 = theta1.cos();
    let mut known = [0.0; 10];
    for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(EQ_69) {
        known[*i] = a;
    }
    known[0] = theta1;
    let [_, k2, k3, ..] = Hybrid::FORWARD_STEPS[1](&known, &p);
    let printed_k1 = -3.0 * h1 * b3x * (PI / 3.0).cos() * c1 + 3.0 * h1 * b3z;
    let corrected_k1 = printed_k1 - 3.0 * h1 * b3z + 3.0 * h1 * b3z * s2;
    let hits = |k1: f64| match trig_roots(k1, k2, k3) {
        TrigRoots::Two(r) => r
            .iter()
            .filter(|x| angle_close(**x, -2.7336, 2e-4) || angle_close(**x, 1.5209, 2e-4))
            .count(),
        _ => 0,
    };
    assert_eq!(hits(corrected_k1), 2);
    assert_eq!(hits(printed_k1), 0);
}

#[test]
fn manipulability_index_and_its_units() {
    use article::analysis::{manipulability, manipulability_si, VelocityError};
    let p = HybridParams::default();
    let q = tests::WORKED_EXAMPLE_Q;
    let w = manipulability(&q, &EQ_69, &p).unwrap();
    // det J_eq = det J_s det D / det J_p, with det J_s = L4^2 s2 c5 (Eq. 93) and
    // det D = L2 L3 L5 L6, against the generated J_p's determinant.
    let det_jp = Hybrid::jp(&q, &p).determinant();
    let expected =
        (q[5] * q[5] * q[1].sin() * q[4].cos() * 49.0 * 81.0 * 59.0 * 70.0 / det_jp).abs();
    assert!((w - expected).abs() < 1e-9 * expected, "{w} vs {expected}");
    // The same configuration in metres gives the SI index directly (footnote 14).
    let si = HybridParams {
        L1: p.L1 / 100.0,
        b2: p.b2 / 100.0,
        b3x: p.b3x / 100.0,
        b3z: p.b3z / 100.0,
        h1: p.h1 / 100.0,
        h2: p.h2 / 100.0,
    };
    let mut q_si = q;
    q_si[5] /= 100.0;
    let mut active_si = EQ_69;
    for a in &mut active_si[1..] {
        *a /= 100.0;
    }
    let direct = manipulability(&q_si, &active_si, &si).unwrap();
    let scaled = manipulability_si(&q, &EQ_69, &p).unwrap();
    assert!(
        (direct - scaled).abs() < 1e-9 * direct,
        "{direct} vs {scaled}"
    );
    // At a type A singularity (theta4 = 0 makes s4 = 0) J_eq does not exist.
    let mut q0 = q;
    q0[3] = 0.0;
    assert_eq!(
        manipulability(&q0, &EQ_69, &p),
        Err(VelocityError::GainSingular)
    );
}

#[test]
fn newton_raphson_finds_the_nearby_closed_form_solution() {
    let p = HybridParams::default();
    let mut start = tests::WORKED_EXAMPLE_Q;
    for k in [0, 2, 3, 4] {
        start[k] += 0.05;
    }
    let (q, iters) = article::analysis::newton_forward(&EQ_69, &start, &p, 50).unwrap();
    assert!(iters < 10, "{iters} iterations");
    let closed = solutions();
    assert!(closed
        .iter()
        .any(|c| (0..6).all(|k| angle_close(c[k], q[k], 1e-8) || (c[k] - q[k]).abs() < 1e-8)));
    // The emitted constraints vanish on every closed-form solution.
    for c in &closed {
        let mut known = [0.0; 10];
        known[..6].copy_from_slice(c);
        for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(EQ_69) {
            known[*i] = a;
        }
        assert!(Hybrid::constraints(&known, &p)
            .iter()
            .all(|r| r.abs() < 1e-8));
    }
}

#[test]
fn singularity_classification_at_a_configuration() {
    use article::analysis::{classify, SingularityKind};
    let p = HybridParams::default();
    let q = tests::WORKED_EXAMPLE_Q;
    // The worked example is regular: every factor is far from zero.
    let r = classify(&q, &EQ_69, &p, 1e-9);
    assert_eq!(r.kind, None);
    assert!(r.factors.iter().all(|f| f.abs() > 1e-3), "{:?}", r.factors);
    let at = |k: usize, v: f64| {
        let mut q = q;
        q[k] = v;
        classify(&q, &EQ_69, &p, 1e-9).kind
    };
    // s4 = 0: type A (Eq. 82); s2 = 0: type B (Eq. 93); c5 = 0: both, type C.
    assert_eq!(at(3, 0.0), Some(SingularityKind::A));
    assert_eq!(at(1, 0.0), Some(SingularityKind::B));
    assert_eq!(at(4, PI / 2.0), Some(SingularityKind::C));
    // Just outside the tolerance the configuration is regular again.
    assert_eq!(at(3, 1e-6), None);
    // Eq. 76 (type A case 1): L1 c1 = √3 h1 s1 s2 at theta1 = atan(L1 / (√3 h1 s2)).
    let theta1 = (p.L1 / (3f64.sqrt() * p.h1 * q[1].sin())).atan();
    assert_eq!(at(0, theta1), Some(SingularityKind::A));
    // A leg of zero length is a zero of det D: type B.
    let mut active = EQ_69;
    active[2] = 0.0;
    assert_eq!(
        classify(&q, &active, &p, 1e-9).kind,
        Some(SingularityKind::B)
    );
}

#[test]
fn one_branch_and_the_factored_manipulability_agree_with_the_full_forms() {
    use article::analysis::{
        manipulability, manipulability_from_factors, manipulability_of_actives,
        worked_example_branch,
    };
    let p = HybridParams::default();
    let all = forward(&EQ_69, &p);
    for (k, b) in all.iter().enumerate() {
        let ForwardBranch::Solved(q) = b else {
            panic!("{b:?}")
        };
        let (q1, sc) = Hybrid::forward_branch(&EQ_69, &p, k).unwrap();
        assert!(q.iter().zip(&q1).all(|(a, b)| (a - b).abs() < 1e-12));
        for (x, [s, c]) in q1.iter().zip(sc).take(5) {
            assert!((x.sin() - s).abs() < 1e-12 && (x.cos() - c).abs() < 1e-12);
        }
        // |det J_s det D / det J_p| from the factors equals |det J_eq| of the matrices
        let full = manipulability(&q1, &EQ_69, &p).unwrap();
        let fast = manipulability_from_factors(&q1, &sc, &EQ_69, &p).unwrap();
        assert!((full - fast).abs() <= 1e-9 * full, "{full} vs {fast}");
    }
    let k = worked_example_branch();
    let ForwardBranch::Solved(q) = all[k] else {
        panic!()
    };
    assert!((q[3] - 1.3481).abs() < 2e-4 && (q[4] - 2.3901).abs() < 2e-4);
    let si = manipulability_of_actives(&EQ_69, &p, k).unwrap();
    let cm = manipulability(&q, &EQ_69, &p).unwrap();
    assert!((si - cm * 1e4).abs() <= 1e-9 * si);
}
