//! FK, then IK, then FK again for an arm of fewer than six joints on its task, written against
//! the `dh_runtime` traits only: the start must be among the solutions, and every solution
//! must reproduce the pose (which FK made reachable) to `1e-9 (1 + |p|)`.

use crate::arm_round_trip::distance;
use crate::round_trip::Rng;
use dh_runtime::nalgebra::{DMatrix, Matrix4};
use dh_runtime::{Chain, InverseBranch, PoseTask, TaskRotation};

/// What a run measured.
#[derive(Debug, Default, Clone, Copy)]
pub struct TaskRun {
    /// Samples drawn.
    pub samples: usize,
    /// Samples more than `filter` from a singular set of the task.
    pub filtered: usize,
    /// Of those, the samples whose start is not among the solutions to 1e-6.
    pub misses: usize,
    /// The largest distance from a filtered start to the nearest solution.
    pub worst: f64,
    /// Solutions found in all (each checked to reproduce the controlled part of the pose).
    pub solutions: usize,
    /// The largest difference of a solution's controlled part from the given pose's,
    /// relative to `1 + |p|`.
    pub worst_controlled: f64,
    /// The largest difference of a solution's whole pose from the given one, relative to
    /// `1 + |p|` (the uncontrolled part, where the options accept it).
    pub worst_pose: f64,
}

/// The first three rows of a transform, row-major.
pub fn rows(t: &Matrix4<f64>) -> [f64; 12] {
    std::array::from_fn(|k| t[(k / 4, k % 4)])
}

/// The smallest singular value of the task's rows of the Jacobian, the velocity rows over
/// `reach` (a direction's rows are the end frame's angular velocity about its own x and y
/// axes): about the distance from a singular set of the task, in radians.
pub fn task_singular_distance<M: Chain<J>, const J: usize>(
    q: &[f64; J],
    p: &M::Params,
    task: &PoseTask,
    reach: f64,
) -> f64 {
    let jac = M::jacobian(q, p);
    let t = M::transform(q, p);
    let mut out: Vec<[f64; J]> = Vec::new();
    let row = |r: usize| -> [f64; J] { std::array::from_fn(|c| jac[(r, c)]) };
    match task.rotation {
        TaskRotation::Free => {}
        TaskRotation::Yaw => out.push(row(2)),
        TaskRotation::Full => out.extend([row(0), row(1), row(2)]),
        TaskRotation::Direction => {
            for axis in 0..2 {
                out.push(std::array::from_fn(|c| {
                    (0..3).map(|k| t[(k, axis)] * jac[(k, c)]).sum()
                }));
            }
        }
    }
    for k in 0..3 {
        if task.position[k] {
            out.push(row(3 + k).map(|x| x / reach));
        }
    }
    let m = DMatrix::from_fn(out.len(), J, |r, c| out[r][c]);
    let s = m.svd(false, false).singular_values;
    s.iter().fold(f64::INFINITY, |m, x| m.min(*x))
}

/// `count` configurations from `sample`, each solved by `solve` (the arm's inverse with some
/// options): every solution is asserted to reproduce the controlled part of the pose to
/// `1e-9 (1 + |p|)`, to report as its `deviation` how far its whole pose is from the given
/// one, and, unless `accepting` (the options accept an uncontrolled part that differs), to
/// reproduce the whole pose; the misses among the samples more than `filter` from a singular
/// set are counted.
pub fn task_round_trip<M, S, const J: usize>(
    seed: u64,
    count: usize,
    (reach, filter, accepting): (f64, f64, bool),
    task: &PoseTask,
    mut sample: impl FnMut(&mut Rng) -> [f64; J],
    p: &M::Params,
    solve: impl Fn(&Matrix4<f64>) -> S,
) -> TaskRun
where
    M: Chain<J>,
    S: AsRef<[InverseBranch<J, J>]>,
{
    let mut rng = Rng(seed);
    let mut run = TaskRun::default();
    for _ in 0..count {
        let q = sample(&mut rng);
        let t = M::transform(&q, p);
        let ik = solve(&t);
        let scale = 1.0 + (0..3).fold(0.0f64, |m, r| m.max(t[(r, 3)].abs()));
        let mut nearest = f64::INFINITY;
        for s in ik.as_ref().iter().filter_map(|b| b.solution()) {
            run.solutions += 1;
            let again = M::transform(&s.joints, p);
            let off = (again - t).abs().max();
            let controlled = task.controlled_deviation(&rows(&t), &rows(&again)) / scale;
            assert!(
                controlled <= 1e-9 && (accepting || off <= 1e-9 * scale),
                "{}: q = {q:?}, solution {:?} is off the pose by {off:e} ({controlled:e} in the task)",
                M::NAME,
                s.joints
            );
            assert!(
                (s.deviation - off).abs() <= 1e-9 * scale,
                "{}: deviation {:e} reported, {off:e} measured",
                M::NAME,
                s.deviation
            );
            run.worst_controlled = run.worst_controlled.max(controlled);
            run.worst_pose = run.worst_pose.max(off / scale);
            nearest = nearest.min(distance(&M::REVOLUTE, &q, &s.joints));
        }
        run.samples += 1;
        if task_singular_distance::<M, J>(&q, p, task, reach) > filter {
            run.filtered += 1;
            run.worst = run.worst.max(nearest);
            if nearest > 1e-6 {
                run.misses += 1;
            }
        }
    }
    run
}
