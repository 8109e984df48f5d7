//! The inverse kinematics of the hybrid manipulator (Section 4), driven by the generated
//! step functions of `models/hybrid.dh`: the spherical angles of a row of the rotation
//! (`theta2`, `theta3`), the rotation about the base axis (`theta1`), the translation `T2`
//! seen from frame `4_u` (`theta4`, `theta5`, `L4`), then the leg lengths.

use crate::hybrid::{Hybrid, HybridParams};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// Why a matrix is not a rigid transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RigidityDefect {
    /// An entry is NaN or infinite.
    NonFinite,
    /// The last row is not `[0, 0, 0, 1]`.
    LastRow,
    /// `R^T R` differs from the identity by `deviation` (largest entry).
    NotOrthonormal { deviation: f64 },
    /// `det R < 0`: a reflection.
    Reflection,
}

/// Why the inverse kinematics has no solution to report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InverseError {
    /// The given pose is not a rigid transform (tolerance [`RIGID_TOLERANCE`]).
    NotRigid(RigidityDefect),
    /// Every branch needs an active joint outside its range: the first such one.
    OutOfReach {
        active: &'static str,
        value: f64,
        range: (f64, f64),
    },
    /// Every branch is degenerate: the joint the pose leaves undetermined.
    Singular { unknown: &'static str },
}

impl std::fmt::Display for InverseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InverseError::NotRigid(RigidityDefect::NonFinite) => {
                write!(
                    f,
                    "the pose is not a rigid transform: an entry is not finite"
                )
            }
            InverseError::NotRigid(RigidityDefect::LastRow) => {
                write!(
                    f,
                    "the pose is not a rigid transform: its last row is not 0 0 0 1"
                )
            }
            InverseError::NotRigid(RigidityDefect::NotOrthonormal { deviation }) => write!(
                f,
                "the pose is not a rigid transform: its rotation is not orthonormal (R^T R \
                 differs from I by {deviation:.3e})"
            ),
            InverseError::NotRigid(RigidityDefect::Reflection) => write!(
                f,
                "the pose is not a rigid transform: its rotation is a reflection (det < 0)"
            ),
            InverseError::OutOfReach {
                active,
                value,
                range,
            } => write!(
                f,
                "the pose is out of reach: limb {active} would need {value:.6}, outside \
                 [{}, {}]",
                range.0, range.1
            ),
            InverseError::Singular { unknown } => write!(
                f,
                "the pose is singular: it does not determine {unknown} (a continuum of solutions)"
            ),
        }
    }
}

impl std::error::Error for InverseError {}

/// The largest deviation of `R^T R` from `I` accepted as a rotation.
pub const RIGID_TOLERANCE: f64 = 1e-6;

/// Below this, a radius of spherical coordinates (of a unit vector) counts as zero: the
/// angle it would determine is free.
const DEGENERATE: f64 = 1e-12;

/// Below this times `1 + |p|` (the pose's translation, cm), the translation `T2` counts as
/// zero: rounding in `(T1 C)^-1 T` is of that order, and `L4` would be noise.
const DEGENERATE_LENGTH: f64 = 1e-10;

/// Which solutions to return and which active values are admissible.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InverseOptions {
    /// Also the solutions with negative limb lengths (footnotes 11 and 12): 16 instead of 4.
    pub negative_lengths: bool,
    /// The admissible range of each active joint, in the order of `Hybrid::ACTIVE`.
    pub limits: Option<[(f64, f64); 6]>,
}

/// One joint-space solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseSolution {
    /// `[theta1, theta2, theta3, theta4, theta5, L4]` (the order of `Hybrid::JOINTS`).
    pub joints: [f64; 6],
    /// `[theta2, L2, L3, L4, L5, L6]` (the order of `Hybrid::ACTIVE`).
    pub active: [f64; 6],
    /// The index of its configuration: solutions with the same actives and the same lower
    /// joints differ only in the universal joints of the upper legs (Section 4.2).
    pub configuration: usize,
}

/// One branch of the inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InverseBranch {
    Solved(InverseSolution),
    /// The pose does not determine this joint (a radius of spherical coordinates vanished).
    Degenerate {
        unknown: &'static str,
    },
    /// The branch needs this active joint outside its range.
    OutOfRange {
        active: &'static str,
        value: f64,
    },
}

/// Every branch: the first `count` entries of `branches` (4, or 16 with negative lengths).
#[derive(Clone, Copy, Debug)]
pub struct InverseSolutions {
    pub branches: [InverseBranch; 16],
    pub count: usize,
    /// The number of distinct configurations among the solved branches.
    pub configurations: usize,
}

impl InverseSolutions {
    /// The solved branches, in branch order.
    pub fn solutions(&self) -> impl Iterator<Item = &InverseSolution> {
        self.branches[..self.count].iter().filter_map(|b| match b {
            InverseBranch::Solved(s) => Some(s),
            _ => None,
        })
    }
}

/// Checks that `t` is a rigid transform.
pub fn check_rigid(t: &Matrix4<f64>) -> Result<(), RigidityDefect> {
    if t.iter().any(|x| !x.is_finite()) {
        return Err(RigidityDefect::NonFinite);
    }
    if t[(3, 0)] != 0.0 || t[(3, 1)] != 0.0 || t[(3, 2)] != 0.0 || t[(3, 3)] != 1.0 {
        return Err(RigidityDefect::LastRow);
    }
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let deviation = (r.transpose() * r - Matrix3::identity()).abs().max();
    if deviation > RIGID_TOLERANCE {
        return Err(RigidityDefect::NotOrthonormal { deviation });
    }
    if r.determinant() < 0.0 {
        return Err(RigidityDefect::Reflection);
    }
    Ok(())
}

/// Spherical angles from `u = (lone, f cos az, f sin az)`, `f = sign * |(u1, u2)|`:
/// `[polar, azimuth]` with their `[sin, cos]`, or `None` when `f` vanishes and the azimuth
/// is free.
#[inline]
fn spherical(u: [f64; 3], lone_is_cos: bool, sign: f64) -> Option<([f64; 2], [[f64; 2]; 2])> {
    let rho = (u[1] * u[1] + u[2] * u[2]).sqrt();
    if rho <= DEGENERATE {
        return None;
    }
    let f = sign * rho;
    let norm = (rho * rho + u[0] * u[0]).sqrt();
    let (polar, polar_sc) = if lone_is_cos {
        (f.atan2(u[0]), [f / norm, u[0] / norm])
    } else {
        (u[0].atan2(f), [u[0] / norm, f / norm])
    };
    let (sa, ca) = (sign * u[2] / rho, sign * u[1] / rho);
    Some(([polar, sa.atan2(ca)], [polar_sc, [sa, ca]]))
}

const LOWER: [usize; 2] = Hybrid::INVERSE_STEP_1_JOINTS;
const AZIMUTH: usize = Hybrid::INVERSE_STEP_2_JOINTS[0];
const UPPER: [usize; 3] = Hybrid::INVERSE_STEP_3_JOINTS;
const _: () = assert!(Hybrid::INVERSE_STEPS == 3);

/// Whether a leg moves with the upper mechanism (its length follows the sign of `L4`).
fn upper_leg(k: usize) -> bool {
    Hybrid::LEG_JOINTS[k][UPPER[2]]
}

/// All joint-space solutions for the pose `t` of platform H (frame 8 in the base frame, cm).
///
/// Branch `k` takes the second spherical sign of the upper mechanism if bit 0 is set, of the
/// lower if bit 1, and (with `negative_lengths`) negative upper lengths if bit 2, negative
/// lower lengths if bit 3.
pub fn inverse(
    t: &Matrix4<f64>,
    p: &HybridParams,
    options: &InverseOptions,
) -> Result<InverseSolutions, InverseError> {
    check_rigid(t).map_err(InverseError::NotRigid)?;
    let count = if options.negative_lengths { 16 } else { 4 };
    let mut out = InverseSolutions {
        branches: [InverseBranch::Degenerate { unknown: "" }; 16],
        count,
        configurations: 0,
    };
    let row = Hybrid::INVERSE_STEP_1_ROW;
    let v = [t[(row, 0)], t[(row, 1)], t[(row, 2)]];
    let u = Hybrid::inverse_step_1(&v, p);
    let mut known = [0.0; 15];
    for r in 0..3 {
        for c in 0..3 {
            known[6 + 3 * r + c] = t[(r, c)];
        }
    }
    let position = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
    for lower in 0..2 {
        let sign = if lower == 0 { 1.0 } else { -1.0 };
        let Some((angles, trig)) = spherical(u, Hybrid::INVERSE_STEP_1_LONE_IS_COS, sign) else {
            for k in (0..count).filter(|k| (k >> 1) & 1 == lower) {
                out.branches[k] = InverseBranch::Degenerate {
                    unknown: Hybrid::JOINTS[LOWER[1]],
                };
            }
            continue;
        };
        let mut sc = [[0.0, 1.0]; 15];
        for i in 0..2 {
            known[LOWER[i]] = angles[i];
            sc[LOWER[i]] = trig[i];
        }
        let [c, s] = Hybrid::inverse_step_2_sc(&known, &sc, p);
        known[AZIMUTH] = s.atan2(c);
        let n = (c * c + s * s).sqrt();
        sc[AZIMUTH] = [s / n, c / n];
        let mut joints = [0.0; 6];
        joints.copy_from_slice(&known[..6]);
        let mut joint_sc = [[0.0, 1.0]; 6];
        joint_sc.copy_from_slice(&sc[..6]);
        let frame = Hybrid::frame_f4u_sc(&joints, &joint_sc, p);
        let rot: Matrix3<f64> = frame.fixed_view::<3, 3>(0, 0).into();
        let origin = Vector3::new(frame[(0, 3)], frame[(1, 3)], frame[(2, 3)]);
        let r = rot.transpose() * (position - origin);
        let w = Hybrid::inverse_step_3(&[r.x, r.y, r.z], p);
        let norm = r.norm();
        let norm = if norm <= DEGENERATE_LENGTH * (1.0 + position.norm()) {
            0.0
        } else {
            norm
        };
        for k in (0..count).filter(|k| (k >> 1) & 1 == lower) {
            let upper_sign = if k & 1 == 0 { 1.0 } else { -1.0 };
            let (upper_len, lower_len) = (
                if (k >> 2) & 1 == 0 { 1.0 } else { -1.0 },
                if (k >> 3) & 1 == 0 { 1.0 } else { -1.0 },
            );
            out.branches[k] = branch(
                (joints, joint_sc),
                (norm, w),
                (upper_sign, upper_len, lower_len),
                p,
                options,
            );
        }
    }
    // configurations: equal actives and equal lower joints
    let mut seen: [[f64; 9]; 16] = [[0.0; 9]; 16];
    for k in 0..count {
        if let InverseBranch::Solved(s) = &mut out.branches[k] {
            let mut key = [0.0; 9];
            key[..6].copy_from_slice(&s.active);
            key[6..].copy_from_slice(&s.joints[..3]);
            let tol = 1e-9 * (1.0 + key.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            let same = (0..out.configurations)
                .find(|&i| seen[i].iter().zip(&key).all(|(a, b)| (a - b).abs() <= tol));
            s.configuration = same.unwrap_or_else(|| {
                seen[out.configurations] = key;
                out.configurations += 1;
                out.configurations - 1
            });
        }
    }
    if out.configurations == 0 {
        return Err(first_failure(&out, options));
    }
    Ok(out)
}

/// One branch from the lower joints and the translation `T2` (its norm and `M^T r`).
#[inline]
fn branch(
    (mut joints, mut sc): ([f64; 6], [[f64; 2]; 6]),
    (norm, w): (f64, [f64; 3]),
    (upper_sign, upper_len, lower_len): (f64, f64, f64),
    p: &HybridParams,
    options: &InverseOptions,
) -> InverseBranch {
    if norm == 0.0 {
        return InverseBranch::Degenerate {
            unknown: Hybrid::JOINTS[UPPER[2]],
        };
    }
    let length = upper_len * norm;
    let u = [w[0] / length, w[1] / length, w[2] / length];
    let Some((angles, trig)) = spherical(u, Hybrid::INVERSE_STEP_3_LONE_IS_COS, upper_sign) else {
        return InverseBranch::Degenerate {
            unknown: Hybrid::JOINTS[UPPER[1]],
        };
    };
    for i in 0..2 {
        joints[UPPER[i]] = angles[i];
        sc[UPPER[i]] = trig[i];
    }
    joints[UPPER[2]] = length;
    let squared = Hybrid::leg_squared_sc(&joints, &sc, p);
    let mut known = [0.0; 10];
    known[..6].copy_from_slice(&joints);
    for (k, sq) in squared.iter().enumerate() {
        let sign = if upper_leg(k) { upper_len } else { lower_len };
        known[6 + k] = sign * sq.max(0.0).sqrt();
    }
    let active: [f64; 6] = std::array::from_fn(|i| known[Hybrid::ACTIVE_INDEX[i]]);
    if let Some(limits) = &options.limits {
        for (i, (&value, &(lo, hi))) in active.iter().zip(limits).enumerate() {
            if !(lo..=hi).contains(&value) {
                return InverseBranch::OutOfRange {
                    active: Hybrid::ACTIVE[i],
                    value,
                };
            }
        }
    }
    InverseBranch::Solved(InverseSolution {
        joints,
        active,
        configuration: 0,
    })
}

/// The error for a pose with no solved branch: out of reach if a branch failed a range,
/// else singular.
fn first_failure(out: &InverseSolutions, options: &InverseOptions) -> InverseError {
    for b in &out.branches[..out.count] {
        if let InverseBranch::OutOfRange { active, value } = *b {
            let i = Hybrid::ACTIVE
                .iter()
                .position(|a| *a == active)
                .unwrap_or(0);
            let range = options.limits.map_or((f64::NAN, f64::NAN), |l| l[i]);
            return InverseError::OutOfReach {
                active,
                value,
                range,
            };
        }
    }
    for b in &out.branches[..out.count] {
        if let InverseBranch::Degenerate { unknown } = *b {
            return InverseError::Singular { unknown };
        }
    }
    InverseError::Singular { unknown: "" }
}
