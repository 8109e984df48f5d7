//! Velocity analysis of the hybrid manipulator (Section 6-7): `J_eq = J_s J_p^-1 D` and the
//! manipulability index `w_m = |det J_eq|` (Eq. 98).

use crate::hybrid::{Hybrid, HybridParams};
use nalgebra::{Matrix6, SMatrix};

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
