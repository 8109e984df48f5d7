//! A chain's derivation as data rather than Rust: its functions as straight-line programs,
//! its formulas in three forms and its determinant's factors, for a host that loads a model at
//! run time and has no Rust compiler (the Python package).
//!
//! The programs are the graphs the Rust emitter prints, checked against the derivation in the
//! same way ([`crate::emit::emit_chain`] makes both), so a program and the generated function
//! compute the same operations.

use crate::cas::print;
use crate::cas::{CasError, SymbolKind};
use crate::emit::program::Program;
use crate::emit::Dag;
use crate::model::{self, ArmStepKind, ArmTask, Formula};

/// A factor of the Jacobian's determinant.
#[derive(Clone, Debug, PartialEq)]
pub struct DetFactor {
    /// The factor in the article's notation, in LaTeX and as SymPy source.
    pub forms: Formula,
    /// Its power in the determinant.
    pub multiplicity: u32,
    /// The joints and parameters in it (`joints q2, q3; parameters a2`).
    pub involve: String,
}

/// The determinant `unit * product(factor^multiplicity)` of the Jacobian's task rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Determinant {
    /// The constant factor.
    pub unit: f64,
    /// The factors, in the order of the program `det_factors`'s outputs.
    pub factors: Vec<DetFactor>,
    /// The Jacobian rows it is taken over ([`model::DET_ROW_NAMES`]).
    pub rows: Vec<&'static str>,
    /// Whether every factor is proved irreducible.
    pub proved: bool,
}

/// One step of an arm's inverse: how it solves its joint, and its coefficients as a program
/// of the joints, then the pose (rotation row-major, then translation).
#[derive(Clone, Debug, PartialEq)]
pub struct InverseStep {
    /// Two roots of `a cos x + b sin x + c`, one of a pair of such equations, one root of
    /// `a x + b` or two of `a x^2 + b x + c`.
    pub kind: ArmStepKind,
    /// The joint it solves (an index into the joints).
    pub joint: usize,
    /// Whether its equations are lengths rather than rotation entries.
    pub length_scaled: bool,
    /// `(partner, cos, sin)`: its value at some nodes from a sibling's.
    pub mirror: Option<(usize, f64, f64)>,
    /// The coefficients.
    pub program: Program,
}

/// An arm's closed-form inverse as data: what the runtime's arm driver runs.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedInverse {
    /// The steps in order.
    pub steps: Vec<InverseStep>,
    /// The part of the pose the steps read and reach.
    pub task: ArmTask,
    /// The number of branches (2 to the number of two-root steps).
    pub branches: usize,
    /// The joints the caller gives (`solve inverse { free q7; }`), as indices.
    pub given: Vec<usize>,
    /// A six-revolute arm's general elimination, where no closed form decouples it (then
    /// `steps` is empty).
    pub general: Option<LoadedGeneral>,
}

/// The general elimination of a six-revolute arm as programs, for `dh_runtime::GeneralPlan`.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedGeneral {
    /// The joint in each role: `u`, `a`, `b`, `r1`, `r2`, `e`.
    pub roles: [usize; 6],
    /// Whether `e` is the first joint.
    pub from_tool: bool,
    /// The pose vectors from the pose (12 inputs, 6 outputs).
    pub vectors: Program,
    /// The left side (6 inputs, 378 outputs).
    pub lhs: Program,
    /// The right side (6 inputs, 126 outputs).
    pub rhs: Program,
    /// The last joint's axis (the 6 joints, 3 outputs).
    pub axis: Program,
    /// The Jacobian of the end frame's origin (the joints, 36 outputs, row-major).
    pub jacobian: Program,
}

/// A singularity factor of a mechanism.
#[derive(Clone, Debug, PartialEq)]
pub struct SingularityFactor {
    /// The factor in three forms.
    pub forms: Formula,
    /// `A` (of `det J_p`), `B` (of `det J_s`), `C` (of both).
    pub kind: char,
    /// The joints and parameters in it.
    pub involve: String,
}

/// A closed-loop declaration's mechanism as data: what the generated `jp`,
/// `singularity_factors`, `leg_squared` and `points` compute, as programs, with the names of
/// their rows.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMechanism {
    /// The actives, in the order of `J_p`'s rows and `D`'s diagonal.
    pub active: Vec<String>,
    /// Whether each active is a leg's length (else a joint of the chain).
    pub is_leg: Vec<bool>,
    /// The legs' lengths.
    pub legs: Vec<String>,
    /// The declared points, in the order `points` returns them.
    pub points: Vec<String>,
    /// The rows of the chain's Jacobian that make `J_s` (the task rows).
    pub task_rows: Vec<usize>,
    /// The factors `singularity_factors` returns, in order (the legs' lengths, the factors
    /// of `det D`, are not among them).
    pub singularities: Vec<SingularityFactor>,
    /// `jp`, `singularity_factors`, `constraints`, `leg_squared`, `points` and the forward
    /// steps.
    pub programs: Vec<Program>,
}

/// A serial chain of a declaration, derived.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedChain {
    /// The chain's name.
    pub name: String,
    /// The joint variables, in the order of the joint array.
    pub joints: Vec<String>,
    /// Whether each joint is revolute (else prismatic).
    pub revolute: Vec<bool>,
    /// The parameters and their declared defaults, in the order the programs read them.
    pub parameters: Vec<(String, Option<f64>)>,
    /// `transform`, `frames`, the named frames, `jacobian` and `det_factors`.
    pub programs: Vec<Program>,
    /// `T11..T34`, `J11..J6n` and `det_J`.
    pub formulas: Vec<Formula>,
    /// The determinant's factors, for a chain whose Jacobian has square task rows.
    pub determinant: Option<Determinant>,
    /// Whether the declaration closes loops with legs or rods (its mechanism's solvers are not
    /// part of this data; a mechanism of limbs has no inverse here, and no `mechanism`).
    pub closed_loop: bool,
    /// The arm's closed-form inverse, or why there is none.
    pub inverse: Result<LoadedInverse, String>,
    /// The declared joint limits (a URDF's), which the inverse keeps by default.
    pub limits: Option<Vec<(f64, f64)>>,
    /// The mechanism of a closed-loop declaration.
    pub mechanism: Option<LoadedMechanism>,
}

impl LoadedChain {
    /// The program of the function `name`: the chain's, or its mechanism's.
    pub fn program(&self, name: &str) -> Option<&Program> {
        self.all_programs().find(|p| p.name == name)
    }

    /// The chain's programs, then its mechanism's.
    pub fn all_programs(&self) -> impl Iterator<Item = &Program> {
        let mechanism = self.mechanism.iter().flat_map(|m| m.programs.iter());
        self.programs.iter().chain(mechanism)
    }
}

/// Derives `decl` and keeps its programs and formulas.
pub(crate) fn load_chain(decl: &model::ChainDecl) -> Result<LoadedChain, CasError> {
    let chain = model::derive_chain(decl)?;
    let code = crate::emit::emit_chain(&chain)?;
    let determinant = match &chain.det_factors {
        None => None,
        Some(f) => {
            let factors = f
                .factors
                .iter()
                .map(|(p, m)| {
                    Ok(DetFactor {
                        forms: model::formula("f", p)?,
                        multiplicity: *m,
                        involve: crate::emit::involved(p),
                    })
                })
                .collect::<Result<_, CasError>>()?;
            Some(Determinant {
                unit: crate::cas::number::to_f64(&f.unit),
                factors,
                rows: chain
                    .det_rows
                    .iter()
                    .map(|&r| model::DET_ROW_NAMES[r])
                    .collect(),
                proved: f.proved,
            })
        }
    };
    let inverse = arm_inverse(decl, &chain)?;
    let mechanism = match decl.legs.is_empty() {
        true => None,
        false => Some(mechanism(chain.clone())?),
    };
    Ok(LoadedChain {
        name: chain.name.clone(),
        joints: chain.joints.iter().map(|s| s.name().to_string()).collect(),
        revolute: chain
            .joints
            .iter()
            .map(|s| s.kind() == SymbolKind::Revolute)
            .collect(),
        parameters: chain
            .parameters
            .iter()
            .map(|p| (p.symbol.name().to_string(), p.default))
            .collect(),
        programs: code.reuse.programs,
        formulas: chain.formulas()?,
        determinant,
        closed_loop: !(decl.legs.is_empty() && decl.rods.is_empty()),
        inverse,
        limits: decl.limits.clone(),
        mechanism,
    })
}

/// The mechanism of a closed-loop chain, derived and emitted as `expand_declaration` does.
fn mechanism(chain: model::SerialChain) -> Result<LoadedMechanism, CasError> {
    let m = model::derive_mechanism_spanned(chain).map_err(|(_, e)| e)?;
    let programs = crate::emit::emit_mechanism(&m)?.reuse;
    let leg_names: Vec<String> = m.legs.iter().map(|l| l.length.name().to_string()).collect();
    let singularities = m
        .joint_singularities()
        .into_iter()
        .map(|s| {
            Ok(SingularityFactor {
                forms: model::formula("f", &s.factor)?,
                kind: s.kind,
                involve: crate::emit::involved(&s.factor),
            })
        })
        .collect::<Result<_, CasError>>()?;
    Ok(LoadedMechanism {
        active: m.active.iter().map(|s| s.name().to_string()).collect(),
        is_leg: m
            .active
            .iter()
            .map(|a| m.legs.iter().any(|l| &l.length == a))
            .collect(),
        legs: leg_names,
        points: m.points.iter().map(|p| p.name.clone()).collect(),
        task_rows: m.task_rows.clone(),
        singularities,
        programs,
    })
}

/// The arm's inverse, searched for as `expand_declaration` does (for six joints or a declared
/// task, within a share of the chain's budget): an error only where the declaration asks for
/// it (`solve inverse;`), else the reason there is none.
fn arm_inverse(
    decl: &model::ChainDecl,
    chain: &model::SerialChain,
) -> Result<Result<LoadedInverse, String>, CasError> {
    if !decl.rods.is_empty() {
        // its pose chain's inverse would answer with the platform's coordinates where the
        // caller asks for the actives
        return Ok(Err(
            "a mechanism of limbs and rods is not loaded at run time: its \
                       solvers and formulas come from compiling the model (the build step \
                       or `dh_chain!`)"
                .into(),
        ));
    }
    let arm = decl.legs.is_empty()
        && decl.inverse.is_empty()
        && (chain.joints.len() == 6 || decl.task.is_some());
    if !(arm || decl.inverse_requested) {
        return Ok(Err(match decl.legs.is_empty() {
            true => "a closed-form inverse is searched for six joints or a declared task".into(),
            false => "a closed-loop declaration's solvers are not loaded at run time".into(),
        }));
    }
    let share = || model::limits::MAX_ARM_INVERSE_WORK.min(crate::cas::limits::remaining() / 2);
    let found = crate::cas::limits::with_work_limit(share(), || {
        let inv = model::derive_arm_inverse(chain)?;
        as_data(chain, &inv)
    });
    // where no closed form decouples a six-revolute arm (or its search ran out), the general
    // elimination, as the build step does
    let found = match found {
        Err(e @ (CasError::Unsupported(_) | CasError::TooLarge(_))) => {
            crate::cas::limits::with_work_limit(share(), || {
                general_as_data(chain, &model::general_after(chain, e)?)
            })
        }
        found => found,
    };
    match found {
        Ok(inv) => Ok(Ok(inv)),
        Err(e) if decl.inverse_requested => Err(e),
        Err(e) => Ok(Err(format!(
            "the table has no closed-form inverse here: {e}"
        ))),
    }
}

/// A derived inverse's steps as programs.
fn as_data(chain: &model::SerialChain, inv: &model::ArmInverse) -> Result<LoadedInverse, CasError> {
    let mut inputs = chain.joints.clone();
    inputs.extend(inv.pose.iter().cloned());
    let parameters: Vec<String> = chain
        .parameters
        .iter()
        .map(|p| p.symbol.name().to_string())
        .collect();
    let mut steps = Vec::with_capacity(inv.steps.len());
    for (k, step) in inv.steps.iter().enumerate() {
        let (dag, nodes) = Dag::of_polys(&inputs, step.coefficients.iter())?;
        let name = format!("inverse_step_{}", k + 1);
        steps.push(InverseStep {
            kind: step.kind,
            joint: chain
                .joints
                .iter()
                .position(|s| *s == step.joint)
                .unwrap_or(0),
            length_scaled: step.length_scaled,
            mirror: crate::emit::mirror_partner(inv, k),
            program: Program::compile(&name, &dag, &nodes, &parameters)?,
        });
    }
    let two_roots = inv
        .steps
        .iter()
        .filter(|s| matches!(s.kind, ArmStepKind::Trig | ArmStepKind::Quadratic))
        .count();
    let given = (chain.decl.free_joints.iter())
        .filter_map(|g| chain.joints.iter().position(|s| *s == g.value))
        .collect();
    Ok(LoadedInverse {
        steps,
        task: inv.task,
        branches: 1usize << two_roots,
        given,
        general: None,
    })
}

/// A six-revolute arm's general elimination as programs.
fn general_as_data(
    chain: &model::SerialChain,
    g: &model::GeneralInverse,
) -> Result<LoadedInverse, CasError> {
    let parameters: Vec<String> = (chain.parameters.iter())
        .map(|p| p.symbol.name().to_string())
        .collect();
    let program = |name: &str, inputs: &[crate::cas::Symbol], polys: &[crate::cas::Poly]| {
        let (dag, nodes) = Dag::of_polys(inputs, polys.iter())?;
        Program::compile(name, &dag, &nodes, &parameters)
    };
    let origin: [crate::cas::Poly; 3] = std::array::from_fn(|r| chain.transform.get(r, 3).clone());
    // the chain's own where its tool point is the end frame's origin
    let jacobian = if chain.tool_point == origin {
        chain.jacobian.clone()
    } else {
        model::geometric_jacobian(&chain.transform, &origin, &chain.joints)?
    };
    Ok(LoadedInverse {
        steps: Vec::new(),
        task: model::ArmTask::full(),
        branches: crate::emit::GENERAL_DEGREE,
        given: Vec::new(),
        general: Some(LoadedGeneral {
            roles: g.roles,
            from_tool: g.from_tool,
            vectors: program("inverse_general_vectors", &g.pose, &g.vectors)?,
            lhs: program("inverse_general_lhs", &g.vector_symbols, &g.lhs)?,
            rhs: program("inverse_general_rhs", &g.vector_symbols, &g.rhs)?,
            axis: program("inverse_general_axis", &chain.joints, &g.axis)?,
            jacobian: program(
                "inverse_general_jacobian",
                &chain.joints,
                jacobian.entries(),
            )?,
        }),
    })
}

/// The SymPy name of each joint and parameter of `chain`, which its formulas' SymPy source
/// uses (a Python keyword gets a trailing `_`).
pub fn sympy_names(chain: &LoadedChain) -> Vec<String> {
    chain
        .joints
        .iter()
        .chain(chain.parameters.iter().map(|(n, _)| n))
        .map(|n| print::sympy_name(n))
        .collect()
}
