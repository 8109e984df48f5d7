//! The planar translation of Section 5.3: platform H moves along `X_8` in a plane at a
//! perpendicular distance from the mid-platform M, whose pose is held fixed. Every sample is
//! solved by IK, continued from the previous one, and measured back through FK.

use dh_runtime::{InverseError, InverseOptions};
use generated::hybrid::{Hybrid, HybridParams};

/// One joint-space solution of the hybrid's inverse kinematics.
pub type InverseSolution = dh_runtime::InverseSolution<6, 6>;
use dh_runtime::nalgebra::{Matrix3, Matrix4};
use dh_runtime::ForwardBranch;

/// The motion: the pose of the mid-platform (frame `4_l`), the distance of the plane of motion
/// from it, and the legs of the motion along `X_8` (signed displacements, cm).
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// The pose of platform M (frame 4_l) held during the motion.
    pub mid_platform: Matrix4<f64>,
    /// The distance from M of the plane H moves in, cm.
    pub distance: f64,
    /// Successive displacements along `X_8`, e.g. `[-50, 100]` (Section 5.3).
    pub legs: Vec<f64>,
    /// Speed along the path, cm/s.
    pub speed: f64,
    /// Samples per second.
    pub rate: f64,
}

/// The nearest rotation to the 3x3 block of `m` (its orthonormal polar factor), keeping the
/// translation: Eq. 72 is printed to 4 digits, 1e-4 from a rotation.
pub fn nearest_rigid(m: &Matrix4<f64>) -> Matrix4<f64> {
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
    // a bounded number of sweeps: a matrix the SVD cannot settle is returned as it is
    let Some(svd) = r.try_svd(true, true, f64::EPSILON, 1000) else {
        return *m;
    };
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return *m;
    };
    let mut out = *m;
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(u * v_t));
    out.fixed_view_mut::<1, 4>(3, 0)
        .copy_from(&dh_runtime::nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0));
    out
}

/// `C_u^l` (Eq. 1) from the generated frames: `frame_f4u = frame_f4l * C` at any joints.
fn fixed_c(p: &HybridParams) -> Option<Matrix4<f64>> {
    let q0 = [0.0; 6];
    Some(Hybrid::frame_f4l(&q0, p).try_inverse()? * Hybrid::frame_f4u(&q0, p))
}

/// The pose of platform M nearest `m` that the lower mechanism can take: the lower joints
/// fixed by `m`'s orientation (IK of a pose above M), the configuration whose frame `4_l` is
/// nearest `m`. Eq. 72, printed to 4 digits, is 1e-3 cm from one.
pub fn reachable_mid_platform(m: &Matrix4<f64>, p: &HybridParams) -> Option<Matrix4<f64>> {
    let m = nearest_rigid(m);
    let c = fixed_c(p)?;
    let probe =
        m * c * Matrix4::new_translation(&dh_runtime::nalgebra::Vector3::new(0.0, 50.0, 0.0));
    let sols = Hybrid::inverse(&probe, p).into_result().ok()?;
    sols.solutions()
        .map(|s| Hybrid::frame_f4l(&s.joints, p))
        .min_by(|a, b| (a - m).abs().max().total_cmp(&(b - m).abs().max()))
}

/// One sample of the motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Seconds from the start.
    pub time: f64,
    /// The commanded displacement along `X_8` from the start, cm.
    pub commanded: f64,
    /// The IK solution followed.
    pub solution: InverseSolution,
    /// The displacement along `X_8` of the pose FK gives back for the solution's actives.
    pub measured: f64,
    /// The commanded position of H along `X_8`, `Y_8`, `Z_8` (frame `4_u`'s axes, which
    /// frame 8 keeps), cm: the displacement, the distance from M, 0.
    pub commanded_position: [f64; 3],
    /// The position FK gives back, on the same axes, cm.
    pub measured_position: [f64; 3],
    /// The largest entry of `T_fk - T_commanded`.
    pub pose_error: f64,
    /// The first active joint outside its limit, if any.
    pub outside: Option<(&'static str, f64)>,
}

/// Why the motion cannot be followed.
#[derive(Clone, Debug, PartialEq)]
pub enum TrajectoryError {
    /// No IK solution at this time.
    Inverse {
        /// Seconds from the start.
        time: f64,
        /// Why the inverse kinematics failed.
        error: InverseError,
    },
    /// FK of the IK solution does not give the commanded pose back.
    Forward {
        /// Seconds from the start.
        time: f64,
    },
    /// No solution keeps platform M at its commanded pose (the branch that would is singular).
    MidPlatform {
        /// Seconds from the start.
        time: f64,
    },
    /// A speed or rate that is not positive and finite, or too many samples.
    BadTiming,
}

impl std::fmt::Display for TrajectoryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrajectoryError::Inverse { time, error } => write!(f, "at t = {time:.3} s: {error}"),
            TrajectoryError::Forward { time } => write!(
                f,
                "at t = {time:.3} s: the forward kinematics of the IK solution misses the pose"
            ),
            TrajectoryError::MidPlatform { time } => write!(
                f,
                "at t = {time:.3} s: no regular solution keeps platform M at its commanded pose"
            ),
            TrajectoryError::BadTiming => write!(
                f,
                "speed and rate must be positive and finite, with at most {MAX_SAMPLES} samples"
            ),
        }
    }
}

impl std::error::Error for TrajectoryError {}

/// The most samples one motion may have.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The commanded displacement along the path at time `t`.
fn displacement(legs: &[f64], s: f64) -> f64 {
    let mut x = 0.0;
    let mut left = s;
    for &l in legs {
        let step = left.min(l.abs());
        x += step * l.signum();
        left -= step;
        if left <= 0.0 {
            break;
        }
    }
    x
}

/// Follows the motion: IK at every sample (among the solutions that keep M at its commanded
/// pose, the one nearest the previous actives), FK back, limits checked.
pub fn follow(
    motion: &Motion,
    p: &HybridParams,
    limits: Option<[(f64, f64); 6]>,
) -> Result<Vec<Sample>, TrajectoryError> {
    let positive = |x: f64| x > 0.0 && x.is_finite();
    if !(positive(motion.speed) && positive(motion.rate)) {
        return Err(TrajectoryError::BadTiming);
    }
    let length: f64 = motion.legs.iter().map(|l| l.abs()).sum();
    let duration = length / motion.speed;
    let samples = (duration * motion.rate).round();
    if samples.is_nan() || samples > MAX_SAMPLES as f64 {
        return Err(TrajectoryError::BadTiming);
    }
    let n = samples as usize;
    let c = fixed_c(p).unwrap_or_else(Matrix4::identity);
    let options = InverseOptions::default();
    let mut out = Vec::with_capacity(n + 1);
    let mut previous: Option<InverseSolution> = None;
    for i in 0..=n {
        let time = i as f64 / motion.rate;
        let commanded = displacement(&motion.legs, (time * motion.speed).min(length));
        let t2 = Matrix4::new_translation(&dh_runtime::nalgebra::Vector3::new(
            commanded,
            motion.distance,
            0.0,
        ));
        let pose = motion.mid_platform * c * t2;
        let sols = Hybrid::inverse_with(&pose, p, &options)
            .into_result()
            .map_err(|error| TrajectoryError::Inverse { time, error })?;
        // the solutions that keep the mid-platform where it is commanded, nearest the last
        let scale = 1e-6 * (1.0 + motion.mid_platform.abs().max());
        let keeps_m = |s: &&InverseSolution| {
            (Hybrid::frame_f4l(&s.joints, p) - motion.mid_platform)
                .abs()
                .max()
                <= scale
        };
        let solution =
            sols.solutions()
                .filter(keeps_m)
                .min_by(|a, b| match previous {
                    Some(prev) => distance(&a.active, &prev.active)
                        .total_cmp(&distance(&b.active, &prev.active)),
                    None => std::cmp::Ordering::Equal,
                })
                .copied()
                .ok_or(TrajectoryError::MidPlatform { time })?;
        previous = Some(solution);
        // measured: the pose FK gives for these actives, nearest the commanded one
        let (fk, poses) = Hybrid::forward_with_poses(&solution.active, p);
        let (pose_error, measured_pose) = (0..poses.count)
            .map(|k| ((poses.poses[k] - pose).abs().max(), poses.poses[k]))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .ok_or(TrajectoryError::Forward { time })?;
        if !fk.iter().any(|b| matches!(b, ForwardBranch::Solved(_))) || pose_error > 1e-6 {
            return Err(TrajectoryError::Forward { time });
        }
        // the displacement along X_8 seen from frame 4_u at the start
        let seen = (motion.mid_platform * c)
            .try_inverse()
            .unwrap_or_else(Matrix4::identity)
            * measured_pose;
        let outside = limits.and_then(|l| {
            (0..6)
                .find(|&k| !(l[k].0..=l[k].1).contains(&solution.active[k]))
                .map(|k| (Hybrid::ACTIVE[k], solution.active[k]))
        });
        out.push(Sample {
            time,
            commanded,
            solution,
            measured: seen[(0, 3)],
            commanded_position: [commanded, motion.distance, 0.0],
            measured_position: [seen[(0, 3)], seen[(1, 3)], seen[(2, 3)]],
            pose_error,
            outside,
        });
    }
    Ok(out)
}

fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// The samples as CSV: time, commanded and measured displacement, the actives, the error.
pub fn csv(samples: &[Sample]) -> String {
    let mut s = String::from(
        "t_s,commanded_x8_cm,measured_x8_cm,theta2_rad,L2_cm,L3_cm,L4_cm,L5_cm,L6_cm,pose_error,\
         measured_y8_cm,measured_z8_cm\n",
    );
    for x in samples {
        let a = x.solution.active;
        s.push_str(&format!(
            "{:.4},{:.6},{:.6},{:.9},{:.6},{:.6},{:.6},{:.6},{:.6},{:.3e},{:.6},{:.6}\n",
            x.time,
            x.commanded,
            x.measured,
            a[0],
            a[1],
            a[2],
            a[3],
            a[4],
            a[5],
            x.pose_error,
            x.measured_position[1],
            x.measured_position[2]
        ));
    }
    s
}
