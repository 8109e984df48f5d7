//! Whether a 4x4 matrix is a rigid transform: the first check of every inverse solution.

use nalgebra::Matrix4;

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
///
/// Written on the column-major slice, with the six distinct entries of the symmetric
/// `R^T R`: it runs before every inverse solve, where nalgebra's iterators and full
/// product cost as much as a step.
#[inline]
pub fn check_rigid(t: &Matrix4<f64>, tolerance: f64) -> Result<(), RigidityDefect> {
    let m = t.as_slice();
    // a NaN or an infinity makes `0 * x` NaN
    let mut poison = 0.0;
    for x in m {
        poison += 0.0 * x;
    }
    if poison != 0.0 {
        return Err(RigidityDefect::NonFinite);
    }
    // column-major: entry (r, c) is at 4 c + r; the last row is 3, 7, 11, 15
    if m[3] != 0.0 || m[7] != 0.0 || m[11] != 0.0 || m[15] != 1.0 {
        return Err(RigidityDefect::LastRow);
    }
    let column = |c: usize| [m[4 * c], m[4 * c + 1], m[4 * c + 2]];
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (x, y, z) = (column(0), column(1), column(2));
    let deviation = (dot(x, x) - 1.0)
        .abs()
        .max((dot(y, y) - 1.0).abs())
        .max((dot(z, z) - 1.0).abs())
        .max(dot(x, y).abs())
        .max(dot(x, z).abs())
        .max(dot(y, z).abs());
    if deviation.is_nan() || deviation > tolerance {
        return Err(RigidityDefect::NotOrthonormal { deviation });
    }
    // det R = x . (y x z)
    let cross = [
        y[1] * z[2] - y[2] * z[1],
        y[2] * z[0] - y[0] * z[2],
        y[0] * z[1] - y[1] * z[0],
    ];
    if dot(x, cross) < 0.0 {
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
