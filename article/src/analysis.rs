//! Velocity analysis of the hybrid manipulator (Section 6-7): `J_eq = J_s J_p^-1 D` and the
//! manipulability index `w_m = |det J_eq|` (Eq. 98).

use dh_runtime::nalgebra::{Matrix6, SMatrix};
use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};

/// Why `J_eq` does not exist at a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VelocityError {
    /// `J_p` is singular (a type A singularity): `J_eq` is undefined there.
    GainSingular,
}

/// `J_eq = J_s J_p^-1 D` at joints `q = [theta1..theta5, L4]` with actives
/// `[theta2, L2, L3, L4, L5, L6]`, in the model's units (cm, rad).
pub fn j_eq(
    q: &[f64; 6],
    active: &[f64; 6],
    p: &HybridParams,
) -> Result<Matrix6<f64>, VelocityError> {
    let jp: SMatrix<f64, 6, 6> = Hybrid::jp(q, p);
    let js: SMatrix<f64, 6, 6> = Hybrid::jacobian(q, p);
    let inv = jp.try_inverse().ok_or(VelocityError::GainSingular)?;
    let d = Matrix6::from_diagonal(&Hybrid::d_diagonal(active).into());
    Ok(js * inv * d)
}

/// `w_m = |det J_eq|` in the model's units (lengths in cm).
pub fn manipulability(
    q: &[f64; 6],
    active: &[f64; 6],
    p: &HybridParams,
) -> Result<f64, VelocityError> {
    Ok(j_eq(q, active, p)?.determinant().abs())
}

/// `w_m` in metres, seconds and radians (footnote 14) from a configuration in cm: the twist's
/// three linear rows scale by 1/100 and the five length columns by 100, so
/// `det J_eq` scales by `100^5 / 100^3 = 10^4`.
pub fn manipulability_si(
    q: &[f64; 6],
    active: &[f64; 6],
    p: &HybridParams,
) -> Result<f64, VelocityError> {
    Ok(manipulability(q, active, p)? * 1e4)
}

/// A Newton-Raphson solve of the leg constraints for the passive joints
/// `[theta1, theta3, theta4, theta5]` from a start `q0`: the usual numeric alternative to the
/// closed form, which finds one solution near the start. Returns the joints and the iterations
/// used, or `None` when it does not converge within `max_iter`.
pub fn newton_forward(
    active: &[f64; 6],
    q0: &[f64; 6],
    p: &HybridParams,
    max_iter: usize,
) -> Option<([f64; 6], usize)> {
    const PASSIVE: [usize; 4] = [0, 2, 3, 4];
    const LEG_ROWS: [usize; 4] = [1, 2, 4, 5];
    let mut q = *q0;
    q[1] = active[0];
    q[5] = active[3];
    for iter in 0..max_iter {
        let mut known = [0.0; 10];
        known[..6].copy_from_slice(&q);
        for (i, &a) in Hybrid::ACTIVE_INDEX.iter().zip(active) {
            known[*i] = a;
        }
        let r = Hybrid::constraints(&known, p);
        if r.iter().all(|x| x.abs() < 1e-10) {
            return Some((q, iter));
        }
        let jp = Hybrid::jp(&q, p);
        // d(|leg|^2 - L^2)/dq = 2 J_p row
        let j = dh_runtime::nalgebra::Matrix4::from_fn(|a, b| 2.0 * jp[(LEG_ROWS[a], PASSIVE[b])]);
        let step = j.lu().solve(&dh_runtime::nalgebra::Vector4::from(r))?;
        for (k, &c) in PASSIVE.iter().enumerate() {
            q[c] -= step[k];
        }
    }
    None
}

/// The singularity type of a configuration (Section 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SingularityKind {
    /// `det J_p = 0`: a gain of freedom (the actives no longer fix the passive joints).
    A,
    /// `det J_s = 0` or `det D = 0`: a loss of freedom of the platform.
    B,
    /// Both at once.
    C,
}

/// Every singularity factor at a configuration and what vanishes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityReport {
    /// The value of each factor of `Hybrid::SINGULARITY_TEXT` (in its own units: cm to the
    /// power of its degree in lengths).
    pub factors: [f64; 9],
    /// Whether each factor is within the tolerance of zero.
    pub vanishing: [bool; 9],
    /// The leg lengths (the factors of `det D`), in the order of `Hybrid::LEGS`.
    pub legs: [f64; 4],
    /// The type, or `None` away from every singular set.
    pub kind: Option<SingularityKind>,
}

/// Classifies the configuration `q` with actives `active`: a factor vanishes when its
/// absolute value is at most `tolerance`; its type (`Hybrid::SINGULARITY_TYPES`) says which
/// determinants it divides, and a leg of zero length makes `det D` vanish.
pub fn classify(
    q: &[f64; 6],
    active: &[f64; 6],
    p: &HybridParams,
    tolerance: f64,
) -> SingularityReport {
    let factors = Hybrid::singularity_factors(q, p);
    let vanishing = factors.map(|f| f.abs() <= tolerance);
    let legs: [f64; 4] = std::array::from_fn(|k| {
        let i = Hybrid::ACTIVE
            .iter()
            .position(|a| *a == Hybrid::LEGS[k])
            .unwrap_or(0);
        active[i]
    });
    let (mut a, mut b) = (false, false);
    for (v, kind) in vanishing.iter().zip(Hybrid::SINGULARITY_TYPES) {
        if *v {
            a |= kind != 'B';
            b |= kind != 'A';
        }
    }
    b |= legs.iter().any(|l| l.abs() <= tolerance);
    let kind = match (a, b) {
        (true, true) => Some(SingularityKind::C),
        (true, false) => Some(SingularityKind::A),
        (false, true) => Some(SingularityKind::B),
        (false, false) => None,
    };
    SingularityReport {
        factors,
        vanishing,
        legs,
        kind,
    }
}

/// `prod(factor^multiplicity)` over the singularity factors.
#[inline]
fn factor_product(factors: &[f64; 9], multiplicities: &[u32; 9]) -> f64 {
    let mut p = 1.0;
    for (f, &m) in factors.iter().zip(multiplicities) {
        for _ in 0..m {
            p *= f;
        }
    }
    p
}

/// `w_m = |det J_s det D / det J_p|` (Eq. 98) from the factored determinants: no matrix is
/// formed. `sc` holds `[sin, cos]` of each joint (as the forward solvers return them); cm.
#[inline]
pub fn manipulability_from_factors(
    q: &[f64; 6],
    sc: &[[f64; 2]; 6],
    active: &[f64; 6],
    p: &HybridParams,
) -> Result<f64, VelocityError> {
    let f = Hybrid::singularity_factors_sc(q, sc, p);
    let det_jp = Hybrid::DET_JP_CONSTANT * factor_product(&f, &Hybrid::DET_JP_MULTIPLICITIES);
    if det_jp == 0.0 || !det_jp.is_finite() {
        return Err(VelocityError::GainSingular);
    }
    let det_js = Hybrid::DET_JS_CONSTANT * factor_product(&f, &Hybrid::DET_JS_MULTIPLICITIES);
    let det_d: f64 = Hybrid::d_diagonal(active).iter().product();
    Ok((det_js * det_d / det_jp).abs())
}

/// Why the manipulability at given actives is not defined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ManipulabilityError {
    /// The chosen forward branch has no solution there.
    Unreachable(ForwardBranch<6>),
    /// `J_p` is singular there.
    GainSingular,
}

/// `w_m` in SI units (footnote 14) at the actives `[theta2, L2, ..., L6]` (cm), for forward
/// branch `branch` (the assembly mode).
#[inline]
pub fn manipulability_of_actives(
    active: &[f64; 6],
    p: &HybridParams,
    branch: usize,
) -> Result<f64, ManipulabilityError> {
    let (q, sc) = Hybrid::forward_branch_sin_cos(active, p, branch)
        .map_err(ManipulabilityError::Unreachable)?;
    manipulability_from_factors(&q, &sc, active, p)
        .map(|w| w * 1e4)
        .map_err(|_| ManipulabilityError::GainSingular)
}

/// The forward branch of the article's worked example (Table III's 4th solution, the pose of
/// Eq. 70): the assembly mode used for its figures and the design optimization.
pub fn worked_example_branch() -> usize {
    let target = [-2.7628, -2.7336, 1.3481, 2.3901];
    let branches = Hybrid::forward(&crate::designs::EQ69_ACTIVE, &crate::designs::eq68());
    let distance = |q: &[f64; 6]| {
        [q[0], q[2], q[3], q[4]]
            .iter()
            .zip(target)
            .map(|(a, b)| (a - b).abs())
            .sum::<f64>()
    };
    (0..16)
        .min_by(|&i, &j| {
            let d = |k: usize| match branches[k] {
                ForwardBranch::Solved(q) => distance(&q),
                _ => f64::INFINITY,
            };
            d(i).total_cmp(&d(j))
        })
        .unwrap_or(0)
}
