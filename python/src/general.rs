//! The general elimination of a six-revolute arm loaded at run time: the runtime's
//! `GeneralPlan` (the driver the generated `inverse` calls) over the loaded programs, which
//! travel in the parameter value the driver hands every function.

use crate::arm::{Batch, Options, Solved};
use crate::arrays::filled;
use crate::interpreter::evaluate_few;
use codegen::emit::program::Program;
use codegen::loaded::{LoadedChain, LoadedGeneral};
use dh_runtime::nalgebra::{Matrix4, SMatrix};
use dh_runtime::{GeneralPlan, InverseOptions, GENERAL_BRANCHES};

/// What every function of the loaded plan reads: the parameters and the programs.
struct Loaded {
    params: Vec<f64>,
    general: LoadedGeneral,
    transform: Program,
}

/// `program` on `inputs`, `N` outputs (NaN where its outputs are not `N`).
fn run<const N: usize>(program: &Program, inputs: &[f64], params: &[f64]) -> [f64; N] {
    let mut out = [f64::NAN; N];
    if program.outputs.len() == N {
        evaluate_few::<1>(program, inputs, params, &mut out);
    }
    out
}

fn vectors(pose: &[f64; 12], p: &Loaded) -> [f64; 6] {
    run(&p.general.vectors, pose, &p.params)
}

fn lhs(v: &[f64; 6], p: &Loaded) -> [f64; 378] {
    run(&p.general.lhs, v, &p.params)
}

fn rhs(v: &[f64; 6], p: &Loaded) -> [f64; 126] {
    run(&p.general.rhs, v, &p.params)
}

fn axis(q: &[f64; 6], p: &Loaded) -> [f64; 3] {
    run(&p.general.axis, q, &p.params)
}

fn transform(q: &[f64; 6], p: &Loaded) -> Matrix4<f64> {
    Matrix4::from_row_slice(&run::<16>(&p.transform, q, &p.params))
}

fn jacobian(q: &[f64; 6], p: &Loaded) -> SMatrix<f64, 6, 6> {
    SMatrix::from_row_slice(&run::<36>(&p.general.jacobian, q, &p.params))
}

/// Every branch (sixteen) of the general inverse of each pose (rows of 16, row-major).
pub fn solve(
    chain: &LoadedChain,
    general: &LoadedGeneral,
    batch: &Batch,
    params: Vec<f64>,
    options: &Options,
) -> Result<Solved, String> {
    if chain.joints.len() != 6 {
        return Err(format!(
            "the general elimination takes six joints, `{}` has {}",
            chain.name,
            chain.joints.len()
        ));
    }
    let limits = match &options.limits {
        Some(l) if l.len() == 6 => Some(std::array::from_fn(|j| l[j])),
        Some(l) => return Err(format!("{} joint limits for 6 joints", l.len())),
        None => None,
    };
    let loaded = Loaded {
        params,
        general: general.clone(),
        transform: chain.program("transform").ok_or("no transform")?.clone(),
    };
    let plan = GeneralPlan {
        joints: ["q1", "q2", "q3", "q4", "q5", "q6"],
        roles: general.roles,
        from_tool: general.from_tool,
        vectors,
        lhs,
        rhs,
        axis,
        transform,
        jacobian,
    };
    let opts = InverseOptions::<6> {
        limits,
        ..InverseOptions::default()
    };
    let rows = batch.poses.len() / 16;
    let b = GENERAL_BRANCHES;
    let too_many = |_| format!("{rows} poses: not enough memory for their solutions");
    let mut out = Solved {
        joints: filled(rows * b * 6, f64::NAN).map_err(too_many)?,
        status: filled(rows * b, crate::hybrid::ABSENT).map_err(too_many)?,
        deviation: filled(rows * b, f64::NAN).map_err(too_many)?,
    };
    for i in 0..rows {
        let t = Matrix4::from_row_slice(&batch.poses[16 * i..16 * i + 16]);
        let solutions = plan.solve::<GENERAL_BRANCHES>(&t, &loaded, &opts);
        crate::arm::record(&solutions, i, b, &mut out)?;
    }
    Ok(out)
}
