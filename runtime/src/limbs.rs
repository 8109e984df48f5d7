//! What the generated code of a mechanism declared as limbs calls: Newton's method on its
//! rods ([`RodLoops`]: tracking, and the polish of the eliminated forward kinematics) and its
//! inverse ([`LimbInverse`]: the chain's joints from the pose, then each active limb joint
//! from its rod, two roots each).
//!
//! A rod's constraint is `|to - from|^2 - length^2`; its row of `J_p` is the derivative of
//! half of it in the chain's joints, so one Newton step solves `J_p dq = -residual`.

use crate::arm::ArmPlan;
use crate::near::{solve_in_place, NearError, NearOptions, NearSolution};
use crate::solutions::{InverseBranch, InverseOptions, InverseSolution, InverseSolutions};
use crate::trig::{atan2_lanes, roots_sin_cos_pairs, NoRoot, TANGENT_TOLERANCE};
use nalgebra::{Matrix4, SMatrix};

/// A mechanism of limbs for Newton's method, as the generated functions that give it: `J`
/// chain joints and as many actives (rows of `J_p`).
pub struct RodLoops<P: 'static, const J: usize> {
    /// Each row's residual at `(q, active)`: half its rod's constraint, or `q_j - active`
    /// for an active chain joint.
    pub residuals: fn(&[f64; J], &[f64; J], &P) -> [f64; J],
    /// `J_p` at `(q, active)`.
    pub jp: fn(&[f64; J], &[f64; J], &P) -> SMatrix<f64, J, J>,
    /// Each row's scale: `length (1 + length)` for a rod (its residual over that is the
    /// relative error of its length, to first order), 1 for a joint.
    pub scales: fn(&P) -> [f64; J],
}

impl<P: 'static, const J: usize> RodLoops<P, J> {
    /// The largest residual relative to its row's scale.
    pub fn residual(&self, q: &[f64; J], active: &[f64; J], p: &P) -> f64 {
        measure(&(self.residuals)(q, active, p), &(self.scales)(p))
    }

    /// Whether the rods close at `(q, active)` to `closure` (relative).
    pub fn closes(&self, q: &[f64; J], active: &[f64; J], p: &P, closure: f64) -> bool {
        q.iter().all(|x| x.is_finite()) && self.residual(q, active, p) <= closure
    }

    /// The configuration for `target` nearest `guess` by Newton's method on the rods: the
    /// guess's assembly mode, or why not. It stops near a type A singularity (a small pivot
    /// of `J_p`, or steps that shrink linearly, by more than a quarter each, as they do by
    /// half towards a double root) rather than walk to another mode.
    pub fn near(
        &self,
        target: &[f64; J],
        guess: &[f64; J],
        p: &P,
        options: &NearOptions,
    ) -> Result<NearSolution<J>, NearError> {
        if !(target.iter().chain(guess).all(|x| x.is_finite())) {
            return Err(NearError::NotFinite);
        }
        let mut q = *guess;
        // the scales once, and each configuration's residuals once: measured for the
        // step's acceptance, then the next step's right-hand side
        let scales = (self.scales)(p);
        let mut res = (self.residuals)(&q, target, p);
        let mut r = measure(&res, &scales);
        // Newton's steps shrink quadratically in the guess's basin, but only by half near a
        // type A singularity, where two modes meet: a step more than a quarter of the one
        // before is that, or the start of a walk towards another mode
        let mut previous = f64::INFINITY;
        for iteration in 0..options.max_iterations {
            if !r.is_finite() {
                return Err(NearError::NotFinite);
            }
            if r <= options.tolerance {
                return self.in_basin(q, guess, target, p, iteration, r);
            }
            let jp = (self.jp)(&q, target, p);
            let mut a = rows(&jp);
            let mut b = res.map(|x| -x);
            let ratio = solve_in_place(&mut a, &mut b, J);
            if ratio.is_nan() || ratio <= options.singular_ratio {
                return Err(NearError::NearSingular { iteration, ratio });
            }
            let size = (b.iter().zip(&q))
                .map(|(d, x)| d.abs() / (1.0 + x.abs()))
                .fold(0.0, f64::max);
            if size > 0.25 * previous {
                return Err(NearError::NotConverging {
                    iteration,
                    residual: r,
                });
            }
            previous = size;
            // the full step, or half of it while the residual grows (at most three halvings)
            let mut scale = 1.0;
            let (next_q, next_res, next) = loop {
                let trial: [f64; J] = std::array::from_fn(|j| q[j] + scale * b[j]);
                let trial_res = (self.residuals)(&trial, target, p);
                let next = measure(&trial_res, &scales);
                if next < r || next <= options.tolerance || scale < 0.2 {
                    break (trial, trial_res, next);
                }
                scale *= 0.5;
            };
            if next.is_nan() || (next >= r && next > options.tolerance) {
                return Err(NearError::NotConverging {
                    iteration: iteration + 1,
                    residual: next,
                });
            }
            q = next_q;
            res = next_res;
            r = next;
        }
        if r <= options.tolerance {
            return self.in_basin(q, guess, target, p, options.max_iterations, r);
        }
        Err(NearError::MaxIterations { residual: r })
    }

    /// The converged `q` if the guess is in its basin as Kantorovich's theorem estimates it:
    /// with `e` the guess less `q`, the residual's second-order part `|r(guess) - J_p e|`
    /// over `|e|^2` estimates the curvature `L`, and the guess must be within half of
    /// `sigma / L` of `q` (`sigma`, `J_p`'s smallest pivot, near its smallest singular value).
    /// Near a type A singularity, where two modes meet, `sigma` is small and Newton's method
    /// may have crossed to the other mode: that is reported instead.
    fn in_basin(
        &self,
        q: [f64; J],
        guess: &[f64; J],
        target: &[f64; J],
        p: &P,
        iterations: usize,
        residual: f64,
    ) -> Result<NearSolution<J>, NearError> {
        let jp = (self.jp)(&q, target, p);
        let e: [f64; J] = std::array::from_fn(|j| guess[j] - q[j]);
        let r = (self.residuals)(guess, target, p);
        let mut remainder = 0.0;
        for (i, ri) in r.iter().enumerate() {
            let linear: f64 = (0..J).map(|j| jp[(i, j)] * e[j]).sum();
            remainder += (ri - linear) * (ri - linear);
        }
        let size = e.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut a = rows(&jp);
        let largest = (a.iter().flatten()).fold(0.0f64, |m, x| m.max(x.abs()));
        let mut b = [0.0; J];
        let ratio = solve_in_place(&mut a, &mut b, J);
        let sigma = ratio * largest;
        // |r - J e| <= L |e|^2 / 2 with L the curvature: the guess is in the basin where
        // L |e| <= sigma / 2
        let curvature = 2.0 * remainder.sqrt() / (size * size).max(f64::MIN_POSITIVE);
        let inside = curvature * size <= 0.5 * sigma;
        if size > 0.0 && !inside {
            return Err(NearError::NearSingular {
                iteration: iterations,
                ratio,
            });
        }
        Ok(NearSolution {
            joints: q,
            iterations,
            residual,
        })
    }
}

/// The largest residual relative to its row's scale (NaN if any is).
fn measure<const J: usize>(residuals: &[f64; J], scales: &[f64; J]) -> f64 {
    (residuals.iter().zip(scales))
        .map(|(r, s)| r.abs() / s.abs().max(f64::MIN_POSITIVE))
        .fold(
            0.0,
            |m: f64, x| if x.is_nan() { f64::NAN } else { m.max(x) },
        )
}

/// A matrix's rows as arrays, for the elimination that solves in place.
fn rows<const J: usize>(m: &SMatrix<f64, J, J>) -> [[f64; J]; J] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// The inverse of a mechanism of limbs as data: the chain's arm plan, then each active limb
/// joint from its rod's `a cos x + b sin x + c = 0`, both roots.
/// `C` is the number of the chain's branches.
pub struct LimbInverse<
    P: 'static,
    const J: usize,
    const Q: usize,
    const S: usize,
    const A: usize,
    const C: usize,
> {
    /// The chain's inverse.
    pub arm: ArmPlan<P, J, Q, S>,
    /// Each active's `[a, b, c]` from the chain's joints (unread for an active chain joint).
    pub steps: fn(&[f64; J], &P) -> [[f64; 3]; A],
    /// The chain joint each active is (`None`: a limb joint, solved from its rod).
    pub joint_of: [Option<usize>; A],
    /// The actives' names.
    pub active: [&'static str; A],
}

impl<
        P: 'static,
        const J: usize,
        const Q: usize,
        const S: usize,
        const A: usize,
        const C: usize,
    > LimbInverse<P, J, Q, S, A, C>
{
    /// Every branch for the pose `t`: for each of the chain's `C` branches, `2^k` branches
    /// for its `k` active limb joints (branch `c 2^k + m` takes the second root of the
    /// `i`-th limb joint where bit `k - 1 - i` of `m` is set). `B = C 2^k`.
    pub fn solve<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<A>,
    ) -> InverseSolutions<J, A, B> {
        let arm_options = options.for_chain::<J>();
        let chain = self.arm.solve::<C>(t, p, &arm_options);
        // which bit of a branch's root choice picks each active limb joint's second root
        let limb: usize = self.joint_of.iter().filter(|j| j.is_none()).count();
        let mut bits = [None; A];
        let mut i = 0;
        for (bit, joint) in bits.iter_mut().zip(&self.joint_of) {
            if joint.is_none() {
                *bit = Some(limb - 1 - i);
                i += 1;
            }
        }
        let per = 1usize << limb;
        let mut out = InverseSolutions::to_fill(0, options.limits, self.active);
        let (mut count, mut solved) = (0, 0);
        for (c, b) in chain.iter().enumerate() {
            let first = c * per;
            let Some(these) = out.branches.get_mut(first..(first + per).min(B)) else {
                break;
            };
            count = first + these.len();
            let solution = match b {
                InverseBranch::Solved(s) => s,
                InverseBranch::Coupled(cs) => &cs.solution,
                _ => {
                    let why = b
                        .unsolved()
                        .unwrap_or(InverseBranch::Degenerate { unknown: "" });
                    these.fill(why);
                    continue;
                }
            };
            // each active limb joint's two roots, solved once for the chain's solution; an
            // active without them leaves every branch of this solution without
            let roots = match self.roots(solution, p) {
                Ok(roots) => roots,
                Err(why) => {
                    these.fill(why);
                    continue;
                }
            };
            for (m, branch) in these.iter_mut().enumerate() {
                let active: [f64; A] = std::array::from_fn(|k| {
                    let second = bits[k].is_some_and(|bit| (m >> bit) & 1 == 1);
                    roots[k][usize::from(second)]
                });
                *branch = match outside(&active, &options.limits) {
                    Some(k) => InverseBranch::OutOfRange {
                        active: self.active[k],
                        value: active[k],
                    },
                    None => {
                        solved += 1;
                        InverseBranch::Solved(InverseSolution {
                            joints: solution.joints,
                            active,
                            configuration: first + m,
                            deviation: solution.deviation,
                        })
                    }
                };
            }
        }
        // each solved branch is a configuration of its own
        out.count = count;
        out.configurations = solved;
        out
    }

    /// Each active's two values on the chain's solution `s`: the chain joint's twice, or the
    /// two roots of its rod's equation; or the branch of the first active that has none.
    fn roots(
        &self,
        s: &InverseSolution<J, J>,
        p: &P,
    ) -> Result<[[f64; 2]; A], InverseBranch<J, A>> {
        let pairs = roots_sin_cos_pairs(&(self.steps)(&s.joints, p), TANGENT_TOLERANCE);
        // every root's angle at once, the lanes side by side: lane `2 k + i` is root `i` of
        // active `k` (a chain joint's lanes unread)
        let (mut sines, mut cosines) = ([[0.0; 2]; A], [[1.0; 2]; A]);
        for (k, pair) in pairs.iter().enumerate() {
            match (self.joint_of[k], pair) {
                (Some(_), _) => {}
                (None, Ok([[s0, c0], [s1, c1]])) => {
                    (sines[k], cosines[k]) = ([*s0, *s1], [*c0, *c1]);
                }
                (None, Err(NoRoot::Infeasible)) => {
                    return Err(InverseBranch::Infeasible {
                        unknown: self.active[k],
                        distance: f64::NAN,
                    })
                }
                (None, Err(NoRoot::Degenerate)) => {
                    return Err(InverseBranch::Degenerate {
                        unknown: self.active[k],
                    })
                }
            }
        }
        let mut angles = [[0.0; 2]; A];
        atan2_lanes(
            sines.as_flattened(),
            cosines.as_flattened(),
            angles.as_flattened_mut(),
        );
        for (k, joint) in self.joint_of.iter().enumerate() {
            if let Some(j) = *joint {
                angles[k] = [s.joints.get(j).copied().unwrap_or(f64::NAN); 2];
            }
        }
        Ok(angles)
    }
}

/// The first active outside its range, if any.
fn outside<const A: usize>(active: &[f64; A], limits: &Option<[(f64, f64); A]>) -> Option<usize> {
    let limits = limits.as_ref()?;
    (active.iter().zip(limits)).position(|(&v, &(lo, hi))| !(lo <= v && v <= hi))
}
