//! The part of a pose an arm controls: all of it for six joints; for fewer, its task (a SCARA:
//! the position and the yaw). The inverse reads only that part, and each solution is compared
//! with the given pose there (it must be reproduced) and everywhere (the rest tells how far
//! the pose is from the poses the arm reaches).

use crate::lanes::Lanes;

/// How much of the end rotation a task controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskRotation {
    /// None of it.
    Free,
    /// The azimuth of the end frame's x axis about the base's z axis (the end frame's z axis
    /// stays along the base's).
    Yaw,
    /// The end frame's z axis, not the rotation about it.
    Direction,
    /// All of it.
    Full,
}

/// The controlled part of a pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PoseTask {
    /// Which of the translation's `x`, `y`, `z` are controlled.
    pub position: [bool; 3],
    /// How much of the rotation.
    pub rotation: TaskRotation,
}

impl PoseTask {
    /// The whole pose (a six-joint arm's).
    pub const FULL: PoseTask = PoseTask {
        position: [true; 3],
        rotation: TaskRotation::Full,
    };

    /// Whether it is the whole pose.
    #[inline(always)]
    pub fn is_full(&self) -> bool {
        *self == PoseTask::FULL
    }

    /// The largest difference between the controlled parts of `given` and `reached`, each the
    /// first three rows of a transform, row-major (`[r11, r12, r13, x, r21, ...]`): the
    /// controlled coordinates of the translation; for the yaw, the horizontal directions of
    /// the x axes (the given one normalized: a tilted pose has the azimuth of its x axis);
    /// for a direction, the z axes; else every entry of the rotation. NaN where either is.
    pub fn controlled_deviation(&self, given: &[f64; 12], reached: &[f64; 12]) -> f64 {
        let reached: [Lanes<1>; 12] = std::array::from_fn(|k| Lanes([reached[k]]));
        self.controlled_deviation_lanes(given, &reached).0[0]
    }

    /// [`Self::controlled_deviation`] of `L` reached poses at once (one pose per lane).
    #[inline(always)]
    pub fn controlled_deviation_lanes<const L: usize>(
        &self,
        given: &[f64; 12],
        reached: &[Lanes<L>; 12],
    ) -> Lanes<L> {
        let (targets, count) = self.targets(given);
        // the largest difference (which passes over NaN) and their sum (which a NaN makes NaN)
        let (mut worst, mut sum) = (Lanes::splat(0.0), Lanes::splat(0.0));
        for &(k, want) in &targets[..count] {
            let d = (reached[k] - Lanes::splat(want)).map(f64::abs);
            worst = worst.zip(d, |m, d| if d > m { d } else { m });
            sum = sum + d;
        }
        worst.zip(sum, |m, s| if s.is_nan() { f64::NAN } else { m })
    }

    /// The entries of the controlled part (their index in the three rows, row-major) with
    /// their values in `given`, and how many there are.
    #[inline(always)]
    fn targets(&self, given: &[f64; 12]) -> ([(usize, f64); 12], usize) {
        let mut out = [(0, 0.0); 12];
        let mut n = 0;
        let mut push = |k: usize, value: f64| {
            out[n] = (k, value);
            n += 1;
        };
        for k in 0..3 {
            if self.position[k] {
                push(4 * k + 3, given[4 * k + 3]);
            }
        }
        match self.rotation {
            TaskRotation::Free => {}
            TaskRotation::Yaw => {
                let (x, y) = (given[0], given[4]);
                let norm = (x * x + y * y).sqrt();
                // an x axis along the base's z axis has no azimuth: its entries are compared
                let scale = if norm > 1e-12 { norm } else { 1.0 };
                push(0, x / scale);
                push(4, y / scale);
            }
            TaskRotation::Direction => {
                for r in 0..3 {
                    push(4 * r + 2, given[4 * r + 2]);
                }
            }
            TaskRotation::Full => {
                for r in 0..3 {
                    for c in 0..3 {
                        push(4 * r + c, given[4 * r + c]);
                    }
                }
            }
        }
        (out, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(yaw: f64, tilt: f64, t: [f64; 3]) -> [f64; 12] {
        // Rz(yaw) Rx(tilt)
        let (sy, cy) = yaw.sin_cos();
        let (st, ct) = tilt.sin_cos();
        [
            cy,
            -sy * ct,
            sy * st,
            t[0],
            sy,
            cy * ct,
            -cy * st,
            t[1],
            0.0,
            st,
            ct,
            t[2],
        ]
    }

    /// A tilt about the end frame's x axis leaves the position and the yaw where they were,
    /// and moves the direction and the whole rotation by about the tilt.
    #[test]
    fn a_tilt_is_off_the_direction_and_the_rotation_but_not_the_yaw() {
        let reached = pose(0.7, 0.0, [0.3, -0.2, 0.5]);
        let given = pose(0.7, 0.01, [0.3, -0.2, 0.5]);
        let yaw = PoseTask {
            position: [true; 3],
            rotation: TaskRotation::Yaw,
        };
        assert!(yaw.controlled_deviation(&given, &reached) < 1e-15);
        // the z axis moves by 0.01 along Rz(0.7) y, the y axis by 0.01 along z
        let turned = [
            (TaskRotation::Direction, 0.01 * 0.7f64.cos()),
            (TaskRotation::Full, 0.01),
        ];
        for (rotation, want) in turned {
            let task = PoseTask {
                position: [true; 3],
                rotation,
            };
            let d = task.controlled_deviation(&given, &reached);
            assert!((d - want).abs() < 1e-5, "{rotation:?}: {d}");
        }
        let moved = pose(0.7, 0.0, [0.3, -0.2, 0.6]);
        let planar = PoseTask {
            position: [true, true, false],
            rotation: TaskRotation::Yaw,
        };
        assert_eq!(planar.controlled_deviation(&moved, &reached), 0.0);
        assert!((PoseTask::FULL.controlled_deviation(&moved, &reached) - 0.1).abs() < 1e-12);
        let mut broken = given;
        broken[3] = f64::NAN;
        assert!(yaw.controlled_deviation(&broken, &reached).is_nan());
    }
}
