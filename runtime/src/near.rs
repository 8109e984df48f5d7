//! Forward kinematics by tracking: Newton's method on the actives from a nearby configuration,
//! for a control loop that follows one assembly mode. Each iteration evaluates the actives and
//! `J_p` once and solves one linear system: `J_p dq = D (target - actives(q))`, from
//! `D dTheta = J_p dq`.
//!
//! It stays in the guess's assembly mode or says it cannot: it stops where `J_p` is near
//! singular (a type A singularity, where the modes meet) and where the residual fails to
//! shrink (the guess was too far), rather than taking a step that could land in another mode.

use crate::traits::Mechanism;

/// How [`forward_near`] iterates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearOptions {
    /// Converged when every active is within this of its target, relative to the target's
    /// size (`tolerance * (1 + |target|)`).
    pub tolerance: f64,
    /// The most iterations.
    pub max_iterations: usize,
    /// Near singular when the smallest pivot of `J_p`'s LU factors is below this times the
    /// largest (a type A singularity, where the forward solution's modes meet).
    pub singular_ratio: f64,
}

impl Default for NearOptions {
    /// `1e-12` relative, 12 iterations (Newton converges in three to five from a guess of a
    /// control loop's previous sample), pivots within `1e-10` of each other.
    fn default() -> Self {
        NearOptions {
            tolerance: 1e-12,
            max_iterations: 12,
            singular_ratio: 1e-10,
        }
    }
}

/// A converged configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearSolution<const J: usize> {
    /// The joints.
    pub joints: [f64; J],
    /// The iterations taken.
    pub iterations: usize,
    /// The largest difference between the actives of `joints` and the target, relative to
    /// the target's size.
    pub residual: f64,
}

/// Why [`forward_near`] stopped without a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NearError {
    /// `J_p` is near singular here (a type A singularity): the actives do not fix the
    /// joints to first order, and the assembly modes meet.
    NearSingular {
        /// The iteration it was met at (0: at the guess).
        iteration: usize,
        /// The smallest pivot over the largest.
        ratio: f64,
    },
    /// The residual did not shrink: the guess is outside the reach of Newton's method for
    /// this mode (too far from the target, or the target unreachable in it).
    NotConverging {
        /// The iteration it grew at.
        iteration: usize,
        /// The residual then.
        residual: f64,
    },
    /// The iterations ran out before the tolerance was met.
    MaxIterations {
        /// The residual at the end.
        residual: f64,
    },
    /// A target, a guess or a value met on the way is not a finite number.
    NotFinite,
}

impl std::fmt::Display for NearError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NearError::NearSingular { iteration, ratio } => write!(
                f,
                "J_p is near singular at iteration {iteration} (pivot ratio {ratio:.1e}): a type A \
                 singularity, where the assembly modes meet"
            ),
            NearError::NotConverging {
                iteration,
                residual,
            } => write!(
                f,
                "the residual grew to {residual:.1e} at iteration {iteration}: the guess is too far"
            ),
            NearError::MaxIterations { residual } => {
                write!(f, "the iterations ran out at residual {residual:.1e}")
            }
            NearError::NotFinite => write!(f, "a value is not a finite number"),
        }
    }
}

impl std::error::Error for NearError {}

/// The largest difference between `actives` and `target`, relative to the target's size.
fn residual<const A: usize>(actives: &[f64; A], target: &[f64; A]) -> f64 {
    actives
        .iter()
        .zip(target)
        .map(|(a, t)| (t - a).abs() / (1.0 + t.abs()))
        .fold(0.0, f64::max)
}

/// Solves the leading `n x n` block of `a x = b` in place (`x` into `b`) by Gaussian elimination with partial pivoting,
/// and returns the smallest pivot over the largest (0 for a singular `a`).
#[allow(clippy::needless_range_loop)] // a matrix's rows and columns by index read clearest
pub(crate) fn solve_in_place<const J: usize>(
    a: &mut [[f64; J]; J],
    b: &mut [f64; J],
    n: usize,
) -> f64 {
    let (mut small, mut large) = (f64::INFINITY, 0.0f64);
    for k in 0..n {
        let pivot = (k..n).fold(k, |m, i| if a[i][k].abs() > a[m][k].abs() { i } else { m });
        a.swap(k, pivot);
        b.swap(k, pivot);
        let akk = a[k][k];
        small = small.min(akk.abs());
        large = large.max(akk.abs());
        if akk == 0.0 {
            return 0.0;
        }
        for i in k + 1..n {
            let f = a[i][k] / akk;
            for j in k..n {
                a[i][j] -= f * a[k][j];
            }
            b[i] -= f * b[k];
        }
    }
    for k in (0..n).rev() {
        let mut x = b[k];
        for j in k + 1..n {
            x -= a[k][j] * b[j];
        }
        b[k] = x / a[k][k];
    }
    if large > 0.0 {
        small / large
    } else {
        0.0
    }
}

/// The configuration of mechanism `M` with actives `target` nearest `guess` in the sense of
/// Newton's method: the assembly mode of the guess, or an error that says why not. `J_p`
/// must be square (as many actives as joints). `joint_of[a]` is the chain joint active `a`
/// is (`None` for a leg): those joints take their targets at once, and Newton's method runs
/// on the others against the legs' rows of `J_p`.
pub fn forward_near<M: Mechanism<J, J>, const J: usize>(
    target: &[f64; J],
    guess: &[f64; J],
    p: &M::Params,
    joint_of: &[Option<usize>; J],
    options: &NearOptions,
) -> Result<NearSolution<J>, NearError> {
    if !(target.iter().chain(guess).all(|x| x.is_finite())) {
        return Err(NearError::NotFinite);
    }
    let mut q = *guess;
    // the legs' rows and the joints no active fixes: as many of each, J_p being square
    let (mut legs, mut passive) = ([0usize; J], [0usize; J]);
    let (mut nl, mut np) = (0, 0);
    for (a, j) in joint_of.iter().enumerate() {
        match *j {
            Some(j) if j < J => q[j] = target[a],
            _ => {
                legs[nl] = a;
                nl += 1;
            }
        }
    }
    for j in 0..J {
        if !joint_of.contains(&Some(j)) {
            passive[np] = j;
            np += 1;
        }
    }
    if nl != np {
        return Err(NearError::NearSingular {
            iteration: 0,
            ratio: 0.0,
        });
    }
    let mut actives = M::actives(&q, p);
    let mut r = residual(&actives, target);
    for iteration in 0..options.max_iterations {
        if !r.is_finite() {
            return Err(NearError::NotFinite);
        }
        if r <= options.tolerance {
            return Ok(NearSolution {
                joints: q,
                iterations: iteration,
                residual: r,
            });
        }
        let jp = M::jp(&q, p);
        let d = M::d_diagonal(&actives);
        let mut a = [[0.0; J]; J];
        let mut b = [0.0; J];
        for r in 0..nl {
            for c in 0..np {
                a[r][c] = jp[(legs[r], passive[c])];
            }
            b[r] = d[legs[r]] * (target[legs[r]] - actives[legs[r]]);
        }
        let ratio = solve_in_place(&mut a, &mut b, nl);
        if ratio.is_nan() || ratio <= options.singular_ratio {
            return Err(NearError::NearSingular { iteration, ratio });
        }
        let step = b;
        // the full step, or half of it while the residual grows (at most three halvings):
        // shorter steps, never longer, so the mode does not change
        let mut scale = 1.0;
        let (next_q, next_actives, next) = loop {
            let mut trial = q;
            for c in 0..np {
                trial[passive[c]] += scale * step[c];
            }
            let a = M::actives(&trial, p);
            let next = residual(&a, target);
            if next < r || next <= options.tolerance || scale < 0.2 {
                break (trial, a, next);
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
        actives = next_actives;
        r = next;
    }
    if r <= options.tolerance {
        return Ok(NearSolution {
            joints: q,
            iterations: options.max_iterations,
            residual: r,
        });
    }
    Err(NearError::MaxIterations { residual: r })
}
