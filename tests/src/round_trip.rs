//! FK, then IK, then FK again through the generic solvers of any generated mechanism, written
//! against the `dh_runtime` traits only: what a user's own mechanism gets from its declaration.

use dh_runtime::{ForwardKinematics, InverseKinematics};
use std::fmt::Debug;

/// A deterministic generator (SplitMix64), so a failure names a reproducible sample.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// `-1` or `1`.
    pub fn sign(&mut self) -> f64 {
        if self.uniform() < 0.5 {
            -1.0
        } else {
            1.0
        }
    }
}

/// Whether two joint vectors agree: angles on the circle, lengths relative to their size.
pub fn joints_close<const J: usize>(
    revolute: &[bool; J],
    a: &[f64; J],
    b: &[f64; J],
    tol: f64,
) -> bool {
    (0..J).all(|k| {
        if revolute[k] {
            crate::angle_diff(a[k], b[k]) <= tol
        } else {
            (a[k] - b[k]).abs() <= tol * (1.0 + a[k].abs())
        }
    })
}

fn actives_close<const A: usize>(a: &[f64; A], b: &[f64; A], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tol * (1.0 + x.abs()))
}

/// What a round-trip run measured.
#[derive(Debug, Default)]
pub struct RoundTrip {
    /// Samples drawn.
    pub drawn: usize,
    /// Samples checked (those `conditioned` kept).
    pub checked: usize,
}

/// `count` samples from `sample`, each kept where `conditioned` says its forward steps are
/// well conditioned: the start is among the forward solutions of its actives to 1e-9, every
/// forward solution has those actives (its legs closed) to 1e-9, the start is among the inverse
/// solutions of its pose, and every inverse solution's actives lead forward to that pose again.
pub fn round_trip<M, const J: usize, const A: usize>(
    seed: u64,
    count: usize,
    mut sample: impl FnMut(&mut Rng) -> (M::Params, [f64; J]),
    conditioned: impl Fn(&[f64; J], &[f64; A], &M::Params) -> bool,
) -> RoundTrip
where
    M: ForwardKinematics<J, A> + InverseKinematics<J, A>,
    M::Params: Debug,
{
    let mut rng = Rng(seed);
    let mut run = RoundTrip::default();
    while run.checked < count {
        run.drawn += 1;
        let (p, q) = sample(&mut rng);
        let active = M::actives(&q, &p);
        if !conditioned(&q, &active, &p) {
            continue;
        }
        run.checked += 1;
        let ctx = format!(
            "{} sample {}: q = {q:?}, params = {p:?}",
            M::NAME,
            run.drawn
        );
        let fk = M::forward(&active, &p);
        let solved: Vec<[f64; J]> = fk
            .as_ref()
            .iter()
            .filter_map(|b| b.solved().copied())
            .collect();
        assert!(
            solved
                .iter()
                .any(|s| joints_close(&M::REVOLUTE, s, &q, 1e-9)),
            "FK misses the start: {ctx}, {solved:?}"
        );
        for s in &solved {
            let back = M::actives(s, &p);
            assert!(
                actives_close(&back, &active, 1e-9),
                "FK leaves a leg open: {ctx}, {s:?}"
            );
        }
        let t = M::transform(&q, &p);
        let ik = M::inverse(&t, &p);
        let solutions: Vec<_> = ik
            .as_ref()
            .iter()
            .filter_map(|b| b.solution().copied())
            .collect();
        assert!(
            solutions
                .iter()
                .any(|s| joints_close(&M::REVOLUTE, &s.joints, &q, 1e-9)
                    && actives_close(&s.active, &active, 1e-7)),
            "IK misses the start: {ctx}, {:?}",
            ik.as_ref()
        );
        for s in &solutions {
            let back = M::actives(&s.joints, &p);
            assert!(
                actives_close(&back, &s.active, 1e-9),
                "IK leaves a leg open: {ctx}"
            );
            let again = M::forward(&s.active, &p);
            let reached =
                again.as_ref().iter().filter_map(|b| b.solved()).any(|q2| {
                    (M::transform(q2, &p) - t).abs().max() <= 1e-7 * (1.0 + t.abs().max())
                });
            assert!(
                reached,
                "FK of an IK solution misses the pose: {ctx}, {s:?}"
            );
        }
    }
    run
}

/// A Gough-Stewart platform's pose on its virtual chain `x, y, z, r1, r2, r3`: position near
/// `(0, 0, 0.8)` above a base of unit radius, angles within 0.4.
pub fn platform_pose(rng: &mut Rng) -> [f64; 6] {
    [
        rng.range(-0.2, 0.2),
        rng.range(-0.2, 0.2),
        rng.range(0.6, 1.0),
        rng.range(-0.4, 0.4),
        rng.range(-0.4, 0.4),
        rng.range(-0.4, 0.4),
    ]
}

/// The first sign change of `f` over `steps` steps of `step` from `start`, bisected 60 times:
/// the left end of the last bracket (where `f` still has its sign at that step's start), or
/// `None` where `f` keeps its sign. A singular set crossed along one joint.
pub fn sign_change(f: impl Fn(f64) -> f64, start: f64, step: f64, steps: usize) -> Option<f64> {
    let k = (0..steps).find(|&k| {
        let a = start + step * k as f64;
        f(a).signum() != f(a + step).signum()
    })?;
    let (mut a, mut b) = (start + step * k as f64, start + step * (k + 1) as f64);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if f(m).signum() == f(a).signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Some(a)
}
