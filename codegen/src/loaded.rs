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
use crate::model::{self, Formula};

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
    /// Whether the declaration closes loops with legs (its mechanism's solvers are not part
    /// of this data).
    pub closed_loop: bool,
}

impl LoadedChain {
    /// The program of the function `name`.
    pub fn program(&self, name: &str) -> Option<&Program> {
        self.programs.iter().find(|p| p.name == name)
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
        closed_loop: !decl.legs.is_empty(),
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
