//! How accurate the article's manipulator's solvers are over random configurations with no
//! filtering: each forward miss is compared with what rounding alone allows there (the
//! sensitivity of the joints to the actives times the actives' rounding), and every reported
//! solution's closure (its actives given back) is measured.

use crate::round_trip::Rng;
use dh_runtime::nalgebra::Matrix6;
use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::PI;

/// What [`unfiltered`] measured.
#[derive(Debug, Default)]
pub struct Accuracy {
    /// Configurations drawn.
    pub samples: usize,
    /// Forward misses: the start not among the solutions to 1e-9 (rad; lengths relative).
    pub fk_misses: usize,
    /// The largest forward error at a miss.
    pub fk_worst: f64,
    /// Forward misses where the error exceeds 4 times [`rounding_bound`].
    pub fk_unexplained: usize,
    /// Samples whose [`rounding_bound`] is at most 1e-10 (where 1e-9 is a fair demand).
    pub well_posed: usize,
    /// Forward misses among those.
    pub well_posed_misses: usize,
    /// The worst closure of any forward solution: `max |a' - a| / (1 + |a|)` over its actives.
    pub fk_worst_closure: f64,
    /// Inverse misses (joints to 1e-9).
    pub ik_misses: usize,
    /// The largest inverse error at a miss.
    pub ik_worst: f64,
    /// The worst closure of any inverse solution (its actives against its joints).
    pub ik_worst_closure: f64,
}

/// The forward error rounding alone allows at `q`: `max_r sum_c |dq_r / da_c| (1 + |a_c|)
/// eps` (the actives are known to their last bit, no better), infinite where the Jacobian
/// of the actives is singular.
pub fn rounding_bound(q: &[f64; 6], p: &HybridParams) -> f64 {
    let h = 1e-6;
    let active = Hybrid::actives(q, p);
    let jac = Matrix6::from_fn(|r, c| {
        let (mut a, mut b) = (*q, *q);
        a[c] += h;
        b[c] -= h;
        (Hybrid::actives(&a, p)[r] - Hybrid::actives(&b, p)[r]) / (2.0 * h)
    });
    jac.try_inverse().map_or(f64::INFINITY, |m| {
        (0..6)
            .map(|r| {
                (0..6)
                    .map(|c| m[(r, c)].abs() * (1.0 + active[c].abs()))
                    .sum::<f64>()
            })
            .fold(0.0f64, f64::max)
            * f64::EPSILON
    })
}

/// The distance of two joint vectors: angles on the circle, lengths relative to their size.
pub fn joint_error(a: &[f64; 6], q: &[f64; 6]) -> f64 {
    (0..6)
        .map(|k| {
            if Hybrid::REVOLUTE[k] {
                crate::angle_diff(a[k], q[k])
            } else {
                (a[k] - q[k]).abs() / (1.0 + q[k].abs())
            }
        })
        .fold(0.0f64, f64::max)
}

/// How closely `q` gives back the actives `a`: `max |a' - a| / (1 + |a|)`.
pub fn closure(q: &[f64; 6], a: &[f64; 6], p: &HybridParams) -> f64 {
    let back = Hybrid::actives(q, p);
    (0..6)
        .map(|k| (back[k].abs() - a[k].abs()).abs() / (1.0 + a[k].abs()))
        .fold(0.0f64, f64::max)
}

/// A design within ±40% of Eq. 68.
pub fn design(rng: &mut Rng) -> HybridParams {
    let d = HybridParams::default();
    let mut f = || rng.range(0.6, 1.4);
    HybridParams {
        L1: d.L1 * f(),
        b2: d.b2 * f(),
        b3x: d.b3x * f(),
        b3z: d.b3z * f(),
        h1: d.h1 * f(),
        h2: d.h2 * f(),
    }
}

/// A [`design`] and a configuration anywhere in the joint ranges (`theta5` in
/// `[-pi/2, pi/2]`, `L4` in `[20, 120]`).
pub fn sample(rng: &mut Rng) -> (HybridParams, [f64; 6]) {
    let p = design(rng);
    let q = [
        rng.range(-PI, PI),
        rng.range(-PI, PI),
        rng.range(-PI, PI),
        rng.range(-PI, PI),
        rng.range(-PI / 2.0, PI / 2.0),
        rng.range(20.0, 120.0),
    ];
    (p, q)
}

/// FK and IK of `n` unfiltered samples.
pub fn unfiltered(seed: u64, n: usize) -> Accuracy {
    let mut rng = Rng(seed);
    let mut m = Accuracy {
        samples: n,
        ..Accuracy::default()
    };
    for _ in 0..n {
        let (p, q) = sample(&mut rng);
        let active = Hybrid::actives(&q, &p);
        let fk = Hybrid::forward(&active, &p);
        let mut best = f64::INFINITY;
        for (_, s) in fk.solutions() {
            best = best.min(joint_error(s, &q));
            m.fk_worst_closure = m.fk_worst_closure.max(closure(s, &active, &p));
        }
        let bound = rounding_bound(&q, &p);
        let well_posed = bound <= 1e-10;
        m.well_posed += usize::from(well_posed);
        if best > 1e-9 {
            m.fk_misses += 1;
            m.fk_worst = m.fk_worst.max(best);
            m.fk_unexplained += usize::from(best > 4.0 * bound);
            m.well_posed_misses += usize::from(well_posed);
        }
        let t = Hybrid::transform(&q, &p);
        let ik = Hybrid::inverse(&t, &p);
        let mut best = f64::INFINITY;
        for s in ik.solutions() {
            best = best.min(joint_error(&s.joints, &q));
            m.ik_worst_closure = m.ik_worst_closure.max(closure(&s.joints, &s.active, &p));
        }
        if best > 1e-9 {
            m.ik_misses += 1;
            m.ik_worst = m.ik_worst.max(best);
        }
    }
    m
}
