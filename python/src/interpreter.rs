//! Runs a [`Program`] over many inputs: each instruction over a block of `LANES` inputs at a
//! time, so that the cost of reading an instruction is shared by the block and the arithmetic
//! is a short loop the compiler turns into packed instructions. `sin_cos` is the runtime's,
//! the one the generated Rust calls.

use codegen::cas::Func;
use codegen::emit::program::{Instr, Program};

/// Inputs per block: of 16, 32, 64 and 128 lanes, 64 ran the PUMA's transform and Jacobian
/// fastest (the registers of a block still fit the first-level cache).
pub const LANES: usize = 64;

/// Where a batch is wrong for a program: a length that is not a whole number of rows.
#[derive(Debug, Clone, PartialEq)]
pub enum Mismatch {
    /// The joint array's length is not a multiple of the program's joints.
    Joints { len: usize, joints: usize },
    /// The parameter array has another length than the program reads.
    Parameters { len: usize, expected: usize },
    /// The output array does not hold one row of outputs per row of joints.
    Outputs { len: usize, expected: usize },
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Mismatch::Joints { len, joints } => write!(
                f,
                "{len} joint values are not a whole number of rows of {joints} joints"
            ),
            Mismatch::Parameters { len, expected } => {
                write!(f, "{len} parameter values given, the model has {expected}")
            }
            Mismatch::Outputs { len, expected } => {
                write!(f, "an output array of {len} values for {expected} outputs")
            }
        }
    }
}

/// `regs[dst] = f(regs[a], regs[b])`, lane by lane. The arguments are copied out first: the
/// compiler then knows that the block written is none of those read, and packs the loop.
#[inline(always)]
fn binary<const L: usize>(
    regs: &mut [[f64; L]],
    dst: u32,
    a: u32,
    b: u32,
    f: impl Fn(f64, f64) -> f64,
) {
    let (x, y) = (regs[a as usize], regs[b as usize]);
    let mut out = [0.0; L];
    for l in 0..L {
        out[l] = f(x[l], y[l]);
    }
    regs[dst as usize] = out;
}

/// `regs[dst] = f(regs[a])`, lane by lane.
#[inline(always)]
fn unary<const L: usize>(regs: &mut [[f64; L]], dst: u32, a: u32, f: impl Fn(f64) -> f64) {
    let x = regs[a as usize];
    let mut out = [0.0; L];
    for l in 0..L {
        out[l] = f(x[l]);
    }
    regs[dst as usize] = out;
}

fn function(f: Func) -> fn(f64) -> f64 {
    match f {
        Func::Sqrt => f64::sqrt,
        Func::Asin => f64::asin,
        Func::Acos => f64::acos,
        Func::Atan => f64::atan,
        Func::Tan => f64::tan,
        Func::Abs => f64::abs,
        Func::Exp => f64::exp,
        Func::Ln => f64::ln,
        // a two-argument function is its own instruction
        Func::Atan2 => |_| f64::NAN,
    }
}

/// Evaluates `program` on every row of `joints` (row-major, `program.joints` a row) with the
/// parameters `params`, writing each row's outputs to a row of `out` (`program.outputs.len()`
/// a row), which must hold one row per input row. On a processor with AVX2 the same loops run
/// four lanes to an instruction instead of two (the same operations in the same order, so the
/// same results).
pub fn evaluate(
    program: &Program,
    joints: &[f64],
    params: &[f64],
    expected_params: usize,
    out: &mut [f64],
) -> Result<(), Mismatch> {
    let n = program.joints.max(1);
    if !joints.len().is_multiple_of(n) || (program.joints == 0 && !joints.is_empty()) {
        return Err(Mismatch::Joints {
            len: joints.len(),
            joints: program.joints,
        });
    }
    if params.len() != expected_params {
        return Err(Mismatch::Parameters {
            len: params.len(),
            expected: expected_params,
        });
    }
    if out.len() != joints.len() / n * program.outputs.len() {
        return Err(Mismatch::Outputs {
            len: out.len(),
            expected: joints.len() / n * program.outputs.len(),
        });
    }
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: `run_avx2` needs AVX2, which the processor has (checked just above).
        unsafe { run_avx2(program, joints, params, out) };
        return Ok(());
    }
    run::<LANES>(program, joints, params, out);
    Ok(())
}

/// `program` on `rows` rows of `joints` at once (at most `L`), for a caller that has a few
/// rows at a time (the arm driver's nodes): the lengths must be checked by the caller, as
/// [`evaluate`] checks them.
#[inline(always)]
pub fn evaluate_few<const L: usize>(
    program: &Program,
    joints: &[f64],
    params: &[f64],
    out: &mut [f64],
) {
    run::<L>(program, joints, params, out)
}

/// [`run`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
#[target_feature(enable = "avx2")]
unsafe fn run_avx2(program: &Program, joints: &[f64], params: &[f64], out: &mut [f64]) {
    run::<LANES>(program, joints, params, out)
}

/// The loop over blocks of inputs (the lengths checked by [`evaluate`]). Constants and
/// parameters are written once: their registers are never reused.
#[inline(always)]
fn run<const L: usize>(program: &Program, joints: &[f64], params: &[f64], out: &mut [f64]) {
    let n = program.joints.max(1);
    let rows = joints.len() / n;
    let width = program.outputs.len();
    let mut regs = vec![[0.0; L]; program.registers];
    for instr in &program.instrs {
        match *instr {
            Instr::Param { dst, index } => {
                regs[dst as usize] = [params.get(index as usize).copied().unwrap_or(f64::NAN); L]
            }
            Instr::Const { dst, value } => regs[dst as usize] = [value; L],
            _ => {}
        }
    }
    for start in (0..rows).step_by(L) {
        let m = L.min(rows - start);
        for instr in &program.instrs {
            match *instr {
                Instr::Joint { dst, index } => {
                    let r = &mut regs[dst as usize];
                    for l in 0..m {
                        r[l] = joints[(start + l) * n + index as usize];
                    }
                    r[m..].fill(0.0);
                }
                Instr::Param { .. } | Instr::Const { .. } => {}
                Instr::SinCos { sin, cos, x } => {
                    let (s, c) = dh_runtime::sin_cos_lanes(regs[x as usize]);
                    if let Some(r) = sin {
                        regs[r as usize] = s;
                    }
                    if let Some(r) = cos {
                        regs[r as usize] = c;
                    }
                }
                Instr::Add { dst, a, b } => binary(&mut regs, dst, a, b, |x, y| x + y),
                Instr::Sub { dst, a, b } => binary(&mut regs, dst, a, b, |x, y| x - y),
                Instr::Mul { dst, a, b } => binary(&mut regs, dst, a, b, |x, y| x * y),
                Instr::Div { dst, a, b } => binary(&mut regs, dst, a, b, |x, y| x / y),
                Instr::Atan2 { dst, a, b } => binary(&mut regs, dst, a, b, f64::atan2),
                Instr::Neg { dst, a } => unary(&mut regs, dst, a, |x| -x),
                Instr::Unary { dst, f, a } => unary(&mut regs, dst, a, function(f)),
            }
        }
        let rows_out = &mut out[start * width..(start + m) * width];
        for (k, &r) in program.outputs.iter().enumerate() {
            let block = &regs[r as usize];
            for (l, row) in rows_out.chunks_exact_mut(width).enumerate() {
                row[k] = block[l];
            }
        }
    }
}
