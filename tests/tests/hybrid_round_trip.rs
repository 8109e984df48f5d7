//! FK, then IK, then FK again on 10,000 random designs and configurations: the starting
//! configuration is among the solutions each time, and every solution closes the legs.
#![forbid(unsafe_code)]

use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::PI;
use tests::accuracy::design;
use tests::angle_diff;
use tests::round_trip::Rng;
use tests::solvers::{actives_of, forward, ForwardBranch};
use tests::solvers::{inverse, InverseOptions};

fn joints_close(a: &[f64; 6], b: &[f64; 6], tol: f64) -> bool {
    (0..6).all(|k| {
        if Hybrid::REVOLUTE[k] {
            angle_diff(a[k], b[k]) <= tol
        } else {
            (a[k] - b[k]).abs() <= tol * (1.0 + a[k].abs())
        }
    })
}

/// `| |leg| - length |` of every leg, in cm.
fn leg_residuals(q: &[f64; 6], active: &[f64; 6], p: &HybridParams) -> f64 {
    let squared = Hybrid::leg_squared(q, p);
    let mut worst: f64 = 0.0;
    for (k, sq) in squared.iter().enumerate() {
        let name = Hybrid::LEGS[k];
        let i = Hybrid::ACTIVE.iter().position(|a| *a == name).unwrap();
        worst = worst.max((sq.sqrt() - active[i].abs()).abs());
    }
    worst
}

/// A design within ±40% of Eq. 68 and a configuration away from the singular sets of
/// Section 6 (the factors `s2`, `s4`, `c5` and the forward steps' `a^2 + b^2` bounded from
/// zero), where the roots of every step are well conditioned.
fn sample(rng: &mut Rng) -> (HybridParams, [f64; 6]) {
    let p = design(rng);
    let q = [
        rng.range(-PI, PI),
        rng.range(0.2, PI - 0.2) * if rng.uniform() < 0.5 { 1.0 } else { -1.0 },
        rng.range(-PI, PI),
        rng.range(0.2, PI - 0.2) * if rng.uniform() < 0.5 { 1.0 } else { -1.0 },
        rng.range(-PI / 2.0 + 0.2, PI / 2.0 - 0.2),
        rng.range(20.0, 120.0),
    ];
    (p, q)
}

/// Whether every forward step is well conditioned at `q` (its `a^2 + b^2` not small against
/// `c^2`, and the two roots apart), so that 1e-9 is a fair demand on the roots.
fn well_conditioned(q: &[f64; 6], active: &[f64; 6], p: &HybridParams) -> bool {
    let mut known = [0.0; 10];
    known[..6].copy_from_slice(q);
    for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(active) {
        known[*i] = *a;
    }
    Hybrid::FORWARD_STEPS.iter().all(|step| {
        let [a, b, c, ..] = step(&known, p);
        let r2 = a * a + b * b;
        r2 - c * c > 1e-3 * r2
    })
}

#[test]
fn fk_ik_fk_on_10000_random_designs() {
    let mut rng = Rng(0x5EED_1234);
    let mut checked = 0;
    let mut sample_no = 0;
    while checked < 10_000 {
        sample_no += 1;
        let (p, q) = sample(&mut rng);
        let active = actives_of(&q, &p);
        if !well_conditioned(&q, &active, &p) {
            continue;
        }
        checked += 1;
        let ctx = format!("sample {sample_no}: q = {q:?}, params = {p:?}");
        // FK: the starting configuration is among the 16 branches
        let fk: Vec<[f64; 6]> = forward(&active, &p)
            .iter()
            .filter_map(|b| match b {
                ForwardBranch::Solved(q) => Some(*q),
                _ => None,
            })
            .collect();
        assert!(
            fk.iter().any(|s| joints_close(s, &q, 1e-9)),
            "FK misses the start: {ctx}, {fk:?}"
        );
        for s in &fk {
            let r = leg_residuals(s, &active, &p);
            assert!(r <= 1e-9, "FK residual {r} cm: {ctx}");
        }
        // IK of its pose: the start (joints and actives) is among the solutions
        let t = Hybrid::transform(&q, &p);
        let ik =
            inverse(&t, &p, &InverseOptions::default()).unwrap_or_else(|e| panic!("{e}: {ctx}"));
        assert!(
            ik.solutions().any(|s| joints_close(&s.joints, &q, 1e-9)
                && (0..6)
                    .all(|k| (s.active[k] - active[k]).abs() <= 1e-7 * (1.0 + active[k].abs()))),
            "IK misses the start: {ctx}"
        );
        for s in ik.solutions() {
            let r = leg_residuals(&s.joints, &s.active, &p);
            assert!(r <= 1e-9, "IK residual {r} cm: {ctx}");
            // FK again from each IK solution's actives reaches the same pose
            let again = forward(&s.active, &p);
            let reached = again.iter().any(|b| match b {
                ForwardBranch::Solved(q2) => {
                    (Hybrid::transform(q2, &p) - t).abs().max() <= 1e-7 * (1.0 + t.abs().max())
                }
                _ => false,
            });
            assert!(
                reached,
                "FK of an IK solution misses the pose: {ctx}, {s:?}"
            );
        }
    }
    // the conditioning filter keeps most samples
    assert!(
        sample_no < 20_000,
        "{sample_no} samples drawn for 10,000 checked"
    );
}
