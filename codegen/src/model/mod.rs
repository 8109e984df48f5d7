//! Kinematic models: the declaration grammar shared by `dh_chain!` and the build step, and
//! what is derived from a declaration.

mod chain;
mod decl;
mod mechanism;

pub use chain::{derive_chain, formula, geometric_jacobian, Formula, SerialChain};
pub use decl::{
    parse_declaration, ChainDecl, Column, DeclError, Declaration, Joint, Param, Row, Spanned,
};
pub use mechanism::{derive_mechanism, ForwardStep, Leg, Mechanism, Singularity};
