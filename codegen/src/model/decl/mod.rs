//! The declaration grammar. One text syntax serves model files and the `dh_chain!` macro (whose
//! tokens are printed into it); every error carries the byte offset of the offending text.
//!
//! ```text
//! chain Puma560 {
//!     convention: distal;                 // or proximal
//!     columns: theta, d, a, alpha;        // any order of b (or d), theta, a, alpha
//!     parameters { a2 = 0.4318, d4 }      // symbolic, supplied at run time; defaults optional
//!     constants { half = 1/2 }            // folded into the formulas; a value is required
//!     joints { revolute q1, q2, q3; prismatic d3; }
//!     table {
//!         q1, 0, 0, pi/2;
//!         fixed: roty(-pi/3);             // a constant transform between rows
//!         ...
//!     }
//!     base: trans(0, 0, 0.5) * rotz(pi/2);   // optional fixed transforms
//!     tool: trans(0, 0, 0.1);
//!     tool_point flange: [0, 0, 0.05];       // optional (named) point in the last frame
//! }
//! ```

mod ast;
mod entries;
mod files;
mod lex;
mod limbs;
mod lower;
mod names;
mod parse;
mod urdf;
mod xml_depth;

pub use ast::{
    ChainDecl, Column, DeclError, Declaration, InverseSource, InverseStepDecl, Joint, LegDecl,
    LimbDecl, Param, PointDecl, RodDecl, Row, SolveStep, Spanned, UrdfOrigin, DET_ROW_NAMES,
    TASK_DIRECTION, TWIST_ROWS,
};
pub use files::{read_regular_file, read_relative_to, FileLoader, Folder, MAX_FILE};
pub use urdf::{urdf_chain, UrdfChain};

use lex::{lex, Tok};
use parse::{error, Parser};

/// The size limits of a declaration (beyond them, derivation time and memory grow past what a
/// build step should spend; the algebra's own limits are in `cas::limits`).
pub mod limits {
    /// Largest declaration text, in bytes.
    pub const MAX_SOURCE: usize = 1 << 20;
    /// Most joints in one chain.
    pub const MAX_JOINTS: usize = 12;
    /// Most table elements (D-H rows and fixed transforms) in one chain.
    pub const MAX_ROWS: usize = 24;
    /// Most limbs in one chain (each within `MAX_JOINTS` and `MAX_ROWS` of its own).
    pub const MAX_LIMBS: usize = 12;
    /// Most rods in one chain.
    pub const MAX_RODS: usize = 24;
    /// The work budget (term products) of the search for an arm's closed-form inverse, within
    /// its chain's: an arm that does not fit has no inverse rather than no code.
    pub const MAX_ARM_INVERSE_WORK: u64 = 1_000_000;
    /// Most joints (fixed ones included) on a URDF's path from the base link to the tip.
    pub const MAX_URDF_PATH: usize = 256;
}

/// Parses a declaration; a URDF file it names is read relative to the current directory.
pub fn parse_declaration(src: &str) -> Result<Declaration, DeclError> {
    parse_declaration_with(src, &read_relative_to(std::path::Path::new(".")))
}

/// Parses a declaration, reading the files it names with `load`.
pub fn parse_declaration_with(src: &str, load: FileLoader<'_>) -> Result<Declaration, DeclError> {
    if src.len() > limits::MAX_SOURCE {
        return Err(error(
            src,
            0,
            1,
            format!(
                "the declaration is {} bytes long; at most {} are accepted",
                src.len(),
                limits::MAX_SOURCE
            ),
        ));
    }
    let tokens = lex(src).map_err(|(at, m)| error(src, at, 1, m))?;
    let mut p = Parser {
        src,
        tokens,
        pos: 0,
        load,
    };
    let mut chains: Vec<ChainDecl> = Vec::new();
    while p.peek() != &Tok::End {
        let kw = p.ident("`chain`")?;
        if kw.value != "chain" {
            return Err(p.err_at(
                kw.offset,
                kw.value.len(),
                format!("expected `chain`, found `{}`", kw.value),
            ));
        }
        let c = p.chain()?;
        if let Some(x) = chains
            .iter()
            .find(|x| types_of(x).iter().any(|t| types_of(&c).contains(t)))
        {
            return Err(p.err_on(
                &c.name,
                format!(
                    "chain `{}` and chain `{}` would generate the same type",
                    c.name.value, x.name.value
                ),
            ));
        }
        chains.push(c);
    }
    if chains.is_empty() {
        return Err(error(src, 0, 1, "the declaration has no `chain`".into()));
    }
    names_across_chains(&p, &chains)?;
    Ok(Declaration { chains })
}

/// The types a chain generates: `NAME` and `NAMEParams`.
fn types_of(c: &ChainDecl) -> [String; 2] {
    [c.name.value.clone(), format!("{}Params", c.name.value)]
}

/// No chain's joint, parameter or leg is named like a type another chain of the declaration
/// generates (the generated items are siblings, so a `let` of it would be a pattern).
fn names_across_chains(p: &Parser, chains: &[ChainDecl]) -> Result<(), DeclError> {
    let types: Vec<[String; 2]> = chains.iter().map(types_of).collect();
    for c in chains {
        let names = (c.parameters.iter().map(|x| (x.symbol.name(), x.offset)))
            .chain(c.joints.iter().map(|j| (j.symbol.name(), j.offset)))
            .chain(c.legs.iter().map(|l| (l.length.name(), l.offset)));
        for (name, offset) in names {
            if let Some(owner) = chains
                .iter()
                .zip(&types)
                .find(|(_, t)| t.iter().any(|t| t == name))
            {
                return Err(p.err_at(
                    offset,
                    name.len(),
                    format!(
                        "`{name}` names a type that chain `{}` generates; choose another name",
                        owner.0.name.value
                    ),
                ));
            }
        }
    }
    Ok(())
}
