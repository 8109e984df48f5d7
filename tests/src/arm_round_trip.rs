//! FK, then IK, then FK again through the closed-form inverse of any generated six-joint arm,
//! written against the `dh_runtime` traits only, over unfiltered random configurations.

use crate::round_trip::Rng;
use dh_runtime::nalgebra::{Matrix4, SMatrix};
use dh_runtime::{Chain, InverseKinematics};

/// What a run measured, over all samples and over those at least `FILTER` from a singular set.
#[derive(Debug, Default, Clone, Copy)]
pub struct ArmRun {
    /// Samples drawn.
    pub samples: usize,
    /// Samples whose start is not among the solutions to 1e-9.
    pub misses: usize,
    /// The largest distance from the start to the nearest solution.
    pub worst: f64,
    /// Samples at least `FILTER` from a singular set.
    pub filtered: usize,
    /// Misses among those.
    pub filtered_misses: usize,
    /// The largest distance among those.
    pub filtered_worst: f64,
    /// Solutions found in all (each checked to reproduce the pose).
    pub solutions: usize,
}

/// The distance from a singular set below which a sample is not held to 1e-9.
pub const FILTER: f64 = 1e-6;

/// The smallest singular value of the Jacobian with its velocity rows divided by `reach`: a
/// configuration `d` from a singular set (in radians) has about `d` here.
pub fn singular_distance(j: &SMatrix<f64, 6, 6>, reach: f64) -> f64 {
    let mut scaled = *j;
    for r in 3..6 {
        for c in 0..6 {
            scaled[(r, c)] /= reach;
        }
    }
    let s = scaled.svd(false, false).singular_values;
    s.iter().fold(f64::INFINITY, |m, x| m.min(*x))
}

/// The largest joint difference (angles on the circle).
pub fn distance<const J: usize>(revolute: &[bool; J], a: &[f64; J], b: &[f64; J]) -> f64 {
    (0..J).fold(0.0f64, |m, k| {
        m.max(if revolute[k] {
            crate::angle_diff(a[k], b[k])
        } else {
            (a[k] - b[k]).abs()
        })
    })
}

/// `count` configurations from `sample`: the start must be among the solutions to 1e-9
/// where it is at least [`FILTER`] from a singular set (asserted), and every solution must
/// reproduce the pose to `1e-9 (1 + |p|)` (asserted); the misses elsewhere are counted.
pub fn arm_round_trip<M>(
    seed: u64,
    count: usize,
    reach: f64,
    mut sample: impl FnMut(&mut Rng) -> [f64; 6],
    p: &M::Params,
) -> ArmRun
where
    M: Chain<6> + InverseKinematics<6, 6>,
{
    let mut rng = Rng(seed);
    let mut run = ArmRun::default();
    for k in 0..count {
        let q = sample(&mut rng);
        let t: Matrix4<f64> = M::transform(&q, p);
        let ik = M::inverse(&t, p);
        let mut nearest = f64::INFINITY;
        for b in ik.as_ref() {
            if let Some(s) = b.solution() {
                run.solutions += 1;
                let again = M::transform(&s.joints, p);
                let scale = 1.0 + (0..3).fold(0.0f64, |m, r| m.max(t[(r, 3)].abs()));
                assert!(
                    (again - t).abs().max() <= 1e-9 * scale,
                    "{} sample {k}: a solution misses the pose: q = {q:?}, {s:?}",
                    M::NAME
                );
                nearest = nearest.min(distance(&M::REVOLUTE, &s.joints, &q));
            }
        }
        let far = singular_distance(&M::jacobian(&q, p), reach) >= FILTER;
        run.samples += 1;
        run.worst = run.worst.max(nearest);
        let miss = nearest > 1e-9;
        run.misses += usize::from(miss);
        if far {
            run.filtered += 1;
            run.filtered_worst = run.filtered_worst.max(nearest);
            run.filtered_misses += usize::from(miss);
            assert!(
                !miss,
                "{} sample {k}: the start is not among the solutions (nearest {nearest:e}), \
                 q = {q:?}, {:?}",
                M::NAME,
                ik.as_ref()
            );
        }
    }
    run
}
