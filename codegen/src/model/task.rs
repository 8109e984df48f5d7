//! The part of the end pose a serial chain controls: all of it for six joints; for fewer, its
//! task, declared (`task { position + yaw }`) or found where exactly one row of the twist per
//! joint does not vanish identically (a planar arm's `wz, vx, vy`). The inverse is solved on
//! the task, and the determinant of its rows gives the singularities.

use super::decl::{ChainDecl, TASK_DIRECTION, TWIST_ROWS};
use crate::cas::{CasError, Matrix};

/// How much of the end rotation a task controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskRotation {
    /// None of it.
    Free,
    /// The rotation about the base's z axis (`wz`): the end frame's z axis stays along the
    /// base's, and its x axis's azimuth is controlled.
    Yaw,
    /// The end frame's z axis (two degrees of freedom), not the rotation about it.
    Direction,
    /// All of it.
    Full,
}

/// The controlled part of the pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArmTask {
    /// Which of the translation's `x`, `y`, `z` are controlled.
    pub position: [bool; 3],
    /// How much of the rotation.
    pub rotation: TaskRotation,
}

impl ArmTask {
    /// The whole pose.
    pub fn full() -> ArmTask {
        ArmTask {
            position: [true; 3],
            rotation: TaskRotation::Full,
        }
    }

    /// Whether it is the whole pose.
    pub fn is_full(&self) -> bool {
        *self == ArmTask::full()
    }

    /// The task of rows of the twist (`0..6`, `[wx, wy, wz, vx, vy, vz]`) and
    /// [`TASK_DIRECTION`], or `None` where the rotation rows are not one of the forms.
    pub fn from_rows(rows: &[usize]) -> Option<ArmTask> {
        let has = |r: usize| rows.contains(&r);
        let rotation = match (has(0), has(1), has(2), has(TASK_DIRECTION)) {
            (false, false, false, false) => TaskRotation::Free,
            (false, false, true, false) => TaskRotation::Yaw,
            (true, true, true, false) => TaskRotation::Full,
            (false, false, false, true) => TaskRotation::Direction,
            _ => return None,
        };
        Some(ArmTask {
            position: [has(3), has(4), has(5)],
            rotation,
        })
    }

    /// The degrees of freedom it controls.
    pub fn dof(&self) -> usize {
        let rotation = match self.rotation {
            TaskRotation::Free => 0,
            TaskRotation::Yaw => 1,
            TaskRotation::Direction => 2,
            TaskRotation::Full => 3,
        };
        self.position.iter().filter(|&&p| p).count() + rotation
    }

    /// The rows its determinant is taken over, in the order of
    /// [`super::decl::DET_ROW_NAMES`]: the rotation's (`wz`; `wx, wy, wz`; the end frame's
    /// `wx_end, wy_end` for a direction), then the translation's.
    pub fn det_rows(&self) -> Vec<usize> {
        let mut rows = match self.rotation {
            TaskRotation::Free => vec![],
            TaskRotation::Yaw => vec![2],
            TaskRotation::Direction => vec![6, 7],
            TaskRotation::Full => vec![0, 1, 2],
        };
        rows.extend((0..3).filter(|&k| self.position[k]).map(|k| 3 + k));
        rows
    }

    /// Which of the pose's twelve entries (the rotation row-major, then the translation) the
    /// inverse reads: the controlled translation; `r11`, `r21` for the yaw (the x axis's
    /// azimuth); the third column for a direction; the whole rotation.
    pub fn readable(&self) -> [bool; 12] {
        let mut out = [false; 12];
        out[9..].copy_from_slice(&self.position);
        let rotation: &[usize] = match self.rotation {
            TaskRotation::Free => &[],
            TaskRotation::Yaw => &[0, 3],
            TaskRotation::Direction => &[2, 5, 8],
            TaskRotation::Full => &[0, 1, 2, 3, 4, 5, 6, 7, 8],
        };
        for &k in rotation {
            out[k] = true;
        }
        out
    }

    /// `position + yaw`, `x, y + yaw`, `orientation`: the task as the declaration names it.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        match self.position {
            [true, true, true] => parts.push("position".to_string()),
            [false, false, false] => {}
            p => {
                let axes: Vec<&str> = (0..3)
                    .filter(|&k| p[k])
                    .map(|k| TWIST_ROWS[3 + k])
                    .collect();
                parts.push(axes.join(", "));
            }
        }
        match self.rotation {
            TaskRotation::Free => {}
            TaskRotation::Yaw => parts.push("yaw".into()),
            TaskRotation::Direction => parts.push("direction".into()),
            TaskRotation::Full => parts.push("orientation".into()),
        }
        parts.join(" + ")
    }
}

/// The rows of the twist (`0..6`) in which some column of `jacobian` does not vanish
/// identically: the task found where none is declared, for chains and mechanisms alike.
pub(super) fn nonvanishing_rows(jacobian: &Matrix) -> Vec<usize> {
    (0..6)
        .filter(|&r| (0..jacobian.cols()).any(|c| !jacobian.get(r, c).is_zero()))
        .collect()
}

/// The task of a serial chain: declared; else the whole pose for six joints; else the rows of
/// the twist that do not vanish identically, where they are one per joint. An error says
/// why there is none.
pub fn chain_task(decl: &ChainDecl, jacobian: &Matrix) -> Result<ArmTask, CasError> {
    let n = decl.joints.len();
    let rows: Vec<usize> = match &decl.task {
        Some(t) => t.iter().map(|r| r.value).collect(),
        None if n >= 6 => return Ok(ArmTask::full()),
        None => nonvanishing_rows(jacobian),
    };
    let task = ArmTask::from_rows(&rows).filter(|t| t.dof() == n);
    task.ok_or_else(|| {
        let name = |r: usize| TWIST_ROWS.get(r).copied().unwrap_or("direction");
        let names: Vec<&str> = rows.iter().map(|&r| name(r)).collect();
        CasError::Unsupported(format!(
            "the chain has {n} joints and the rows of its twist that do not vanish \
             identically are {}; declare the part of the pose it controls, e.g. \
             `task {{ position + yaw }}` (a SCARA), `task {{ position }}` or \
             `task {{ position + direction }}` (a five-axis arm)",
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ))
    })
}
