//! A [`Dag`]'s straight-line code as data: numbered registers and instructions, for a host
//! that evaluates the derived functions without a Rust compiler (the Python package runs them
//! over many inputs at once). The same graph the Rust emitter prints, so the same operations
//! in the same order; registers are reused once a value is dead.

use super::dag::{Dag, NodeId, Op};
use crate::cas::{CasError, Func};
use rustc_hash::FxHashMap;

/// A register's index.
pub type Reg = u32;

/// One instruction: `dst = op(a, b)`; `dst` is the register written, `a` and `b` those read,
/// `index` the input's position and `f` the function.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)]
pub enum Instr {
    /// Joint `index` of the input.
    Joint { dst: Reg, index: u32 },
    /// Parameter `index` (in the order of the program's `parameters`).
    Param { dst: Reg, index: u32 },
    /// A literal.
    Const { dst: Reg, value: f64 },
    /// `sin x` into `sin` and `cos x` into `cos`, one range reduction (a register the program
    /// does not read is `None`).
    SinCos {
        sin: Option<Reg>,
        cos: Option<Reg>,
        x: Reg,
    },
    /// `a + b`.
    Add { dst: Reg, a: Reg, b: Reg },
    /// `a - b`.
    Sub { dst: Reg, a: Reg, b: Reg },
    /// `a * b`.
    Mul { dst: Reg, a: Reg, b: Reg },
    /// `a / b`.
    Div { dst: Reg, a: Reg, b: Reg },
    /// `-a`.
    Neg { dst: Reg, a: Reg },
    /// A function of one argument.
    Unary { dst: Reg, f: Func, a: Reg },
    /// `atan2(a, b)`.
    Atan2 { dst: Reg, a: Reg, b: Reg },
}

/// A function's straight-line program: inputs are the joints and the parameters, outputs
/// are registers read after the last instruction. No instruction writes a register it reads,
/// and the register of a constant or a parameter is never written again, so a host that runs
/// the program over many inputs may write those once.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// The function's name (`transform`, `jacobian`, `det_factors`).
    pub name: String,
    /// The instructions, in order.
    pub instrs: Vec<Instr>,
    /// How many registers the instructions use.
    pub registers: usize,
    /// The register of each output (an output may repeat a register).
    pub outputs: Vec<Reg>,
    /// The length of the joint array.
    pub joints: usize,
    /// The operations the Rust emitter counts for the same outputs ([`Dag::ops`]).
    pub ops: usize,
}

/// Registers handed out and taken back as values die.
struct Registers {
    free: Vec<Reg>,
    count: Reg,
}

impl Registers {
    /// A free register, or a new one.
    fn take(&mut self) -> Reg {
        self.free.pop().unwrap_or_else(|| self.fresh())
    }
    /// A register no instruction has written (a constant's or a parameter's: nothing else
    /// ever writes it).
    fn fresh(&mut self) -> Reg {
        self.count += 1;
        self.count - 1
    }
}

impl Program {
    /// The program of `outputs` of `dag`, whose parameters are read by name from
    /// `parameters` (their order is the program's parameter order).
    pub fn compile(
        name: &str,
        dag: &Dag,
        outputs: &[NodeId],
        parameters: &[String],
    ) -> Result<Program, CasError> {
        let order = dag.schedule(outputs);
        // the last instruction reading each node (outputs stay live to the end)
        let mut last_use: FxHashMap<NodeId, usize> = FxHashMap::default();
        let mut partner: FxHashMap<NodeId, [Option<NodeId>; 2]> = FxHashMap::default();
        for (at, &n) in order.iter().enumerate() {
            for a in arguments(dag.op(n)) {
                last_use.insert(a, at);
            }
            match dag.op(n) {
                Op::Sin(x) => partner.entry(*x).or_default()[0] = Some(n),
                Op::Cos(x) => partner.entry(*x).or_default()[1] = Some(n),
                _ => {}
            }
        }
        for &n in outputs {
            last_use.insert(n, usize::MAX);
        }
        let mut regs = Registers {
            free: Vec::new(),
            count: 0,
        };
        let mut of: FxHashMap<NodeId, Reg> = FxHashMap::default();
        let mut instrs = Vec::with_capacity(order.len());
        for (at, &n) in order.iter().enumerate() {
            // the other half of a `sin_cos` is bound already
            if !of.contains_key(&n) {
                let instr = instruction(name, dag, n, parameters, &partner, &mut of, &mut regs)?;
                if let Some(dst) = destination(&instr) {
                    of.insert(n, dst);
                }
                instrs.push(instr);
            }
            // registers whose last reader this was are free for the next instruction (never
            // for this one: no instruction writes what it reads), but for those of constants
            // and parameters, which hold for every input
            for a in arguments(dag.op(n)) {
                let invariant = matches!(dag.op(a), Op::Const(_) | Op::Param(_));
                if !invariant && last_use.get(&a) == Some(&at) {
                    if let Some(reg) = of.remove(&a) {
                        regs.free.push(reg);
                    }
                }
            }
        }
        let ops = dag.ops(outputs);
        let outputs = outputs.iter().map(|n| of[n]).collect();
        Ok(Program {
            name: name.to_string(),
            instrs,
            registers: regs.count as usize,
            outputs,
            joints: dag.joint_count(),
            ops,
        })
    }
}

/// The instruction of node `n`, its registers taken from `regs` (both halves of a `sin_cos`
/// bound in `of`).
fn instruction(
    name: &str,
    dag: &Dag,
    n: NodeId,
    parameters: &[String],
    partner: &FxHashMap<NodeId, [Option<NodeId>; 2]>,
    of: &mut FxHashMap<NodeId, Reg>,
    regs: &mut Registers,
) -> Result<Instr, CasError> {
    let r = |m: &NodeId| of[m];
    let instr = match dag.op(n) {
        Op::Joint(i, _) => Instr::Joint {
            dst: regs.take(),
            index: *i as u32,
        },
        Op::Param(s) => {
            let index = parameters
                .iter()
                .position(|p| p == s.name())
                .ok_or_else(|| {
                    CasError::Unsupported(format!(
                        "`{name}` reads `{}`, which is not a parameter",
                        s.name()
                    ))
                })?;
            Instr::Param {
                dst: regs.fresh(),
                index: index as u32,
            }
        }
        Op::Const(v) => Instr::Const {
            dst: regs.fresh(),
            value: *v,
        },
        Op::Sin(x) | Op::Cos(x) => {
            let [s, c] = partner.get(x).copied().unwrap_or_default();
            let mut half = |m: Option<NodeId>| {
                m.map(|m| {
                    let reg = regs.take();
                    of.insert(m, reg);
                    reg
                })
            };
            let (sin, cos) = (half(s), half(c));
            Instr::SinCos { sin, cos, x: of[x] }
        }
        Op::Add(a, b) => Instr::Add {
            dst: regs.take(),
            a: r(a),
            b: r(b),
        },
        Op::Sub(a, b) => Instr::Sub {
            dst: regs.take(),
            a: r(a),
            b: r(b),
        },
        Op::Mul(a, b) => Instr::Mul {
            dst: regs.take(),
            a: r(a),
            b: r(b),
        },
        Op::Div(a, b) => Instr::Div {
            dst: regs.take(),
            a: r(a),
            b: r(b),
        },
        Op::Neg(a) => Instr::Neg {
            dst: regs.take(),
            a: r(a),
        },
        Op::Call(Func::Atan2, args) if args.len() == 2 => Instr::Atan2 {
            dst: regs.take(),
            a: r(&args[0]),
            b: r(&args[1]),
        },
        Op::Call(f, args) if args.len() == 1 && *f != Func::Atan2 => Instr::Unary {
            dst: regs.take(),
            f: *f,
            a: r(&args[0]),
        },
        Op::Call(f, args) => {
            return Err(CasError::Unsupported(format!(
                "`{}` with {} arguments in `{name}`",
                f.name(),
                args.len()
            )))
        }
    };
    Ok(instr)
}

/// The register an instruction writes (a `sin_cos` writes two, bound as it is made).
fn destination(i: &Instr) -> Option<Reg> {
    match *i {
        Instr::Joint { dst, .. }
        | Instr::Param { dst, .. }
        | Instr::Const { dst, .. }
        | Instr::Add { dst, .. }
        | Instr::Sub { dst, .. }
        | Instr::Mul { dst, .. }
        | Instr::Div { dst, .. }
        | Instr::Neg { dst, .. }
        | Instr::Unary { dst, .. }
        | Instr::Atan2 { dst, .. } => Some(dst),
        Instr::SinCos { .. } => None,
    }
}

/// The nodes an operation reads.
fn arguments(op: &Op) -> Vec<NodeId> {
    match op {
        Op::Sin(x) | Op::Cos(x) | Op::Neg(x) => vec![*x],
        Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => vec![*a, *b],
        Op::Call(_, args) => args.clone(),
        Op::Joint(..) | Op::Param(_) | Op::Const(_) => Vec::new(),
    }
}
