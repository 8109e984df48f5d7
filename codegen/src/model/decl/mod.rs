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
mod lower;
mod parse;
mod urdf;

pub use ast::{
    ChainDecl, Column, DeclError, Declaration, InverseSource, InverseStepDecl, Joint, Param, Row,
    SolveStep, Spanned, UrdfOrigin, TWIST_ROWS,
};
pub use files::{read_relative_to, FileLoader};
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
    /// The work budget (term products) of the search for an arm's closed-form inverse, within
    /// its chain's: an arm that does not fit has no inverse rather than no code.
    pub const MAX_ARM_INVERSE_WORK: u64 = 1_000_000;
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
        if chains.iter().any(|x| x.name.value == c.name.value) {
            return Err(p.err_on(
                &c.name,
                format!("chain `{}` is declared twice", c.name.value),
            ));
        }
        chains.push(c);
    }
    if chains.is_empty() {
        return Err(error(src, 0, 1, "the declaration has no `chain`".into()));
    }
    Ok(Declaration { chains })
}
