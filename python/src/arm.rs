//! The closed-form inverse of an arm loaded at run time: the runtime's arm driver (the one the
//! generated `inverse` calls) over the loaded steps, each coefficient function a program run
//! for one node of the branch tree at a time, the pose check a program over four lanes.
//!
//! The driver's plan holds plain function pointers and sizes known at compile time, so there
//! is one instantiation per number of joints (1 to 7) and of steps (the joints less those the
//! caller gives), and one function per step index; the programs themselves travel in the
//! parameter value the driver hands every function.

use crate::arrays::filled;
use crate::interpreter::evaluate_few;
use codegen::emit::program::Program;
use codegen::loaded::{InverseStep, LoadedChain, LoadedInverse};
use codegen::model::{ArmStepKind, TaskRotation};
use dh_runtime::nalgebra::Matrix4;
use dh_runtime::{ArmFn, ArmPlan, ArmStep, InverseBranch, InverseOptions, Lanes, Mirror, PoseTask};

/// The most branches a loaded arm's inverse has (six two-root steps).
pub const MAX_BRANCHES: usize = 64;

/// What every function of a loaded plan reads: the parameters and the programs.
pub struct Loaded {
    params: Vec<f64>,
    steps: Vec<Program>,
    transform: Program,
}

/// Step `K`'s coefficients at one node.
fn coefficients<const K: usize, const N: usize, const Q: usize, const J: usize>(
    known: &[f64; Q],
    _sc: &[[f64; 2]; J],
    p: &Loaded,
) -> [f64; N] {
    let mut out = [f64::NAN; N];
    if let Some(program) = p.steps.get(K).filter(|s| s.outputs.len() == N) {
        evaluate_few::<1>(program, known, &p.params, &mut out);
    }
    out
}

/// The end transform of four joint vectors.
fn transform_lanes<const J: usize>(
    q: &[Lanes<4>; J],
    _sc: &[[Lanes<4>; 2]; J],
    p: &Loaded,
) -> [Lanes<4>; 12] {
    // J is at most 7
    let mut rows = [0.0; 28];
    let rows = &mut rows[..4 * J];
    for (j, lanes) in q.iter().enumerate() {
        for l in 0..4 {
            rows[l * J + j] = lanes.0[l];
        }
    }
    let mut out = [0.0; 64];
    evaluate_few::<4>(&p.transform, rows, &p.params, &mut out);
    std::array::from_fn(|k| Lanes(std::array::from_fn(|l| out[l * 16 + k])))
}

/// The function of step `k` returning `N` coefficients.
fn step_fn<const N: usize, const Q: usize, const J: usize>(
    k: usize,
) -> Option<ArmFn<Loaded, Q, J, N>> {
    let f: ArmFn<Loaded, Q, J, N> = match k {
        0 => coefficients::<0, N, Q, J>,
        1 => coefficients::<1, N, Q, J>,
        2 => coefficients::<2, N, Q, J>,
        3 => coefficients::<3, N, Q, J>,
        4 => coefficients::<4, N, Q, J>,
        5 => coefficients::<5, N, Q, J>,
        _ => return None,
    };
    Some(f)
}

/// The driver's step of a loaded one.
fn step<const Q: usize, const J: usize>(
    k: usize,
    s: &InverseStep,
) -> Option<ArmStep<Loaded, Q, J>> {
    Some(match s.kind {
        ArmStepKind::Trig => ArmStep::Trig {
            joint: s.joint,
            coefficients: step_fn::<3, Q, J>(k)?,
            length_scaled: s.length_scaled,
        },
        ArmStepKind::Pair => ArmStep::Pair {
            joint: s.joint,
            coefficients: step_fn::<6, Q, J>(k)?,
            length_scaled: s.length_scaled,
            mirror: s
                .mirror
                .map(|(partner, cos, sin)| Mirror { partner, cos, sin }),
        },
        ArmStepKind::Linear => ArmStep::Linear {
            joint: s.joint,
            coefficients: step_fn::<2, Q, J>(k)?,
        },
        ArmStepKind::Quadratic => ArmStep::Quadratic {
            joint: s.joint,
            coefficients: step_fn::<3, Q, J>(k)?,
        },
    })
}

/// Joint names for the driver's results, which this module reads by index only.
const NAMES: [&str; 7] = ["q1", "q2", "q3", "q4", "q5", "q6", "q7"];

/// Every branch of every pose: joints `(rows, branches, J)` (NaN where unsolved), status codes
/// and each solution's deviation (NaN where unsolved); an error names a pose that is not rigid.
pub struct Solved {
    pub joints: Vec<f64>,
    pub status: Vec<u8>,
    pub deviation: Vec<f64>,
}

/// How to solve: the options the generated `inverse_with` takes.
pub struct Options {
    pub accept_uncontrolled: bool,
    pub limits: Option<Vec<(f64, f64)>>,
}

/// The poses to solve (rows of 16) and the given joints' values for each (rows of as many
/// as the inverse has given joints).
pub struct Batch<'a> {
    pub poses: &'a [f64],
    pub given: &'a [f64],
}

fn solve_all<const J: usize, const Q: usize, const S: usize>(
    chain: &LoadedChain,
    inv: &LoadedInverse,
    batch: &Batch,
    params: Vec<f64>,
    options: &Options,
) -> Result<Solved, String> {
    let poses = batch.poses;
    let steps: Vec<ArmStep<Loaded, Q, J>> = inv
        .steps
        .iter()
        .enumerate()
        .map(|(k, s)| step::<Q, J>(k, s))
        .collect::<Option<_>>()
        .ok_or("a step has no driver function")?;
    let steps: [ArmStep<Loaded, Q, J>; S] = steps
        .try_into()
        .map_err(|_| format!("{} steps for {S} unknown joints", inv.steps.len()))?;
    let transform = chain.program("transform").ok_or("no transform")?.clone();
    let loaded = Loaded {
        params,
        steps: inv.steps.iter().map(|s| s.program.clone()).collect(),
        transform,
    };
    let plan = ArmPlan {
        joints: std::array::from_fn(|j| NAMES[j]),
        revolute: std::array::from_fn(|j| chain.revolute[j]),
        steps,
        transform_lanes: transform_lanes::<J>,
        task: PoseTask {
            position: inv.task.position,
            rotation: match inv.task.rotation {
                TaskRotation::Free => dh_runtime::TaskRotation::Free,
                TaskRotation::Yaw => dh_runtime::TaskRotation::Yaw,
                TaskRotation::Direction => dh_runtime::TaskRotation::Direction,
                TaskRotation::Full => dh_runtime::TaskRotation::Full,
            },
        },
    };
    let limits = match &options.limits {
        Some(l) if l.len() == J => Some(std::array::from_fn(|j| l[j])),
        Some(l) => return Err(format!("{} joint limits for {J} joints", l.len())),
        None => None,
    };
    let opts = InverseOptions::<J> {
        limits,
        accept_uncontrolled: options.accept_uncontrolled,
        ..InverseOptions::default()
    };
    let rows = poses.len() / 16;
    let b = inv.branches;
    let too_many = |_| format!("{rows} poses: not enough memory for their solutions");
    let mut out = Solved {
        joints: filled(rows * b * J, f64::NAN).map_err(too_many)?,
        status: filled(rows * b, crate::hybrid::ABSENT).map_err(too_many)?,
        deviation: filled(rows * b, f64::NAN).map_err(too_many)?,
    };
    // the driver's arrays are as large as its branch count: 8 where they fit, not 64
    if b <= FEW_BRANCHES {
        each_pose::<J, Q, S, FEW_BRANCHES>(&plan, (&loaded, &opts), inv, batch, &mut out)?;
    } else {
        each_pose::<J, Q, S, MAX_BRANCHES>(&plan, (&loaded, &opts), inv, batch, &mut out)?;
    }
    Ok(out)
}

/// The branch count of the driver's smaller instantiation (three two-root steps).
const FEW_BRANCHES: usize = 8;

/// The driver on every pose of the batch, `B` branches at a time, into `out`.
fn each_pose<const J: usize, const Q: usize, const S: usize, const B: usize>(
    plan: &ArmPlan<Loaded, J, Q, S>,
    (loaded, opts): (&Loaded, &InverseOptions<J>),
    inv: &LoadedInverse,
    batch: &Batch,
    out: &mut Solved,
) -> Result<(), String> {
    let (poses, b, g) = (batch.poses, inv.branches, inv.given.len());
    let mut given = [(0usize, 0.0f64); 7];
    for i in 0..poses.len() / 16 {
        let t = Matrix4::from_row_slice(&poses[16 * i..16 * i + 16]);
        for (k, &j) in inv.given.iter().enumerate() {
            given[k] = (j, batch.given[i * g + k]);
        }
        let solutions = plan.solve_given::<B>(&t, &given[..g], loaded, opts);
        record(&solutions, i, b, out)?;
    }
    Ok(())
}

/// Pose `i`'s first `b` branches into `out`; an error where the pose is not rigid.
pub fn record<const J: usize, const B: usize>(
    solutions: &dh_runtime::InverseSolutions<J, J, B>,
    i: usize,
    b: usize,
    out: &mut Solved,
) -> Result<(), String> {
    for (k, branch) in solutions.iter().enumerate().take(b) {
        if let InverseBranch::NotRigid(d) = branch {
            return Err(format!("poses[{i}] is not a rigid transform: {d:?}"));
        }
        out.status[i * b + k] = crate::hybrid::inverse_status(branch);
        if let Some(s) = branch.solution() {
            out.joints[(i * b + k) * J..(i * b + k + 1) * J].copy_from_slice(&s.joints);
            out.deviation[i * b + k] = s.deviation;
        }
    }
    Ok(())
}

/// Every branch of the inverse of each pose (rows of 16, row-major, checked finite), with
/// the given joints' values of each (checked finite, as many rows).
pub fn solve(
    chain: &LoadedChain,
    inv: &LoadedInverse,
    batch: &Batch,
    params: Vec<f64>,
    options: &Options,
) -> Result<Solved, String> {
    if let Some(general) = &inv.general {
        return crate::general::solve(chain, general, batch, params, options);
    }
    let g = inv.given.len();
    if batch.given.len() != batch.poses.len() / 16 * g {
        return Err(format!(
            "`given` has {} rows for {} poses",
            batch.given.len() / g.max(1),
            batch.poses.len() / 16
        ));
    }
    if inv.branches > MAX_BRANCHES {
        return Err(format!(
            "{} branches: a loaded arm's inverse runs at most {MAX_BRANCHES}",
            inv.branches
        ));
    }
    match (chain.joints.len(), inv.steps.len()) {
        (1, 1) => solve_all::<1, 13, 1>(chain, inv, batch, params, options),
        (2, 2) => solve_all::<2, 14, 2>(chain, inv, batch, params, options),
        (3, 3) => solve_all::<3, 15, 3>(chain, inv, batch, params, options),
        (4, 4) => solve_all::<4, 16, 4>(chain, inv, batch, params, options),
        (5, 5) => solve_all::<5, 17, 5>(chain, inv, batch, params, options),
        (6, 6) => solve_all::<6, 18, 6>(chain, inv, batch, params, options),
        (6, 5) => solve_all::<6, 18, 5>(chain, inv, batch, params, options),
        (7, 6) => solve_all::<7, 19, 6>(chain, inv, batch, params, options),
        (7, 5) => solve_all::<7, 19, 5>(chain, inv, batch, params, options),
        (n, s) => Err(format!(
            "a loaded arm's inverse takes up to 7 joints and 6 steps, this one has {n} \
             joints and {s} steps"
        )),
    }
}
