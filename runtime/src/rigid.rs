//! Whether a 4x4 matrix is a rigid transform: the first check of every inverse solution.

use nalgebra::{Matrix3, Matrix4};

/// Why a matrix is not a rigid transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RigidityDefect {
    /// An entry is NaN or infinite.
    NonFinite,
    /// The last row is not `[0, 0, 0, 1]`.
    LastRow,
    /// `R^T R` differs from the identity by `deviation` (largest entry).
    NotOrthonormal {
        /// The largest entry of `|R^T R - I|`.
        deviation: f64,
    },
    /// `det R < 0`: a reflection.
    Reflection,
}

impl std::fmt::Display for RigidityDefect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RigidityDefect::NonFinite => write!(f, "an entry is not finite"),
            RigidityDefect::LastRow => write!(f, "its last row is not 0 0 0 1"),
            RigidityDefect::NotOrthonormal { deviation } => write!(
                f,
                "its rotation is not orthonormal (R^T R differs from I by {deviation:.3e})"
            ),
            RigidityDefect::Reflection => write!(f, "its rotation is a reflection (det < 0)"),
        }
    }
}

/// The largest deviation of `R^T R` from `I` accepted as a rotation by default.
pub const RIGID_TOLERANCE: f64 = 1e-6;

/// Checks that `t` is a rigid transform, `R^T R` within `tolerance` of the identity.
pub fn check_rigid(t: &Matrix4<f64>, tolerance: f64) -> Result<(), RigidityDefect> {
    if t.iter().any(|x| !x.is_finite()) {
        return Err(RigidityDefect::NonFinite);
    }
    if t[(3, 0)] != 0.0 || t[(3, 1)] != 0.0 || t[(3, 2)] != 0.0 || t[(3, 3)] != 1.0 {
        return Err(RigidityDefect::LastRow);
    }
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let deviation = (r.transpose() * r - Matrix3::identity()).abs().max();
    if deviation.is_nan() || deviation > tolerance {
        return Err(RigidityDefect::NotOrthonormal { deviation });
    }
    if r.determinant() < 0.0 {
        return Err(RigidityDefect::Reflection);
    }
    Ok(())
}

/// `1 + |p|` (the largest translation entry): the scale of lengths in a pose, which
/// tolerances on lengths are relative to.
pub fn length_scale(pose: &Matrix4<f64>) -> f64 {
    1.0 + (0..3).fold(0.0f64, |m, r| m.max(pose[(r, 3)].abs()))
}

/// The largest entry of `t - pose` over the rotation and/or the translation (NaN when an
/// entry is): how far a solution's transform is from the pose it solves.
#[inline]
pub fn pose_deviation(
    t: &Matrix4<f64>,
    pose: &Matrix4<f64>,
    rotation: bool,
    translation: bool,
) -> f64 {
    // branch-free: the largest difference, and whether any was NaN
    let mut deviation = 0.0f64;
    let mut nan = false;
    let first = if rotation { 0 } else { 3 };
    let last = if translation { 4 } else { 3 };
    // column-major: entry (r, c) is at 4 c + r
    let (t, pose) = (t.as_slice(), pose.as_slice());
    for c in first..last {
        for r in 0..3 {
            let d = (t[4 * c + r] - pose[4 * c + r]).abs();
            nan |= d.is_nan();
            deviation = deviation.max(d);
        }
    }
    if nan {
        f64::NAN
    } else {
        deviation
    }
}

/// `a * b` for rigid transforms (last rows `0 0 0 1`), without the last row's products.
#[inline]
pub fn affine_mul(a: &Matrix4<f64>, b: &Matrix4<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    for r in 0..3 {
        for c in 0..4 {
            m[(r, c)] = a[(r, 0)] * b[(0, c)] + a[(r, 1)] * b[(1, c)] + a[(r, 2)] * b[(2, c)];
        }
        m[(r, 3)] += a[(r, 3)];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_defect_is_named() {
        let mut t = Matrix4::identity();
        assert_eq!(check_rigid(&t, RIGID_TOLERANCE), Ok(()));
        t[(0, 3)] = f64::NAN;
        assert_eq!(
            check_rigid(&t, RIGID_TOLERANCE),
            Err(RigidityDefect::NonFinite)
        );
        t[(0, 3)] = 0.0;
        t[(3, 0)] = 1.0;
        assert_eq!(
            check_rigid(&t, RIGID_TOLERANCE),
            Err(RigidityDefect::LastRow)
        );
        t[(3, 0)] = 0.0;
        t[(0, 0)] = -1.0;
        assert_eq!(
            check_rigid(&t, RIGID_TOLERANCE),
            Err(RigidityDefect::Reflection)
        );
        t[(0, 0)] = 1.1;
        assert!(matches!(
            check_rigid(&t, RIGID_TOLERANCE),
            Err(RigidityDefect::NotOrthonormal { .. })
        ));
        assert_eq!(check_rigid(&t, 0.5), Ok(()));
    }
}
