//! Emitters: straight-line Rust from exact derivations.
//!
//! [`Dag`] records every arithmetic step together with its exact value (a canonical
//! polynomial), so equal values are computed once (common subexpressions across all outputs),
//! steps whose value is a constant vanish, and every output is proven equal to the derivation
//! it stands for. [`rust`] prints a `Dag` as a Rust function with `quote`.

mod arm_inverse;
mod chain;
mod dag;
mod eliminated;
mod general_inverse;
mod inverse;
mod items;
mod limbs;
mod mechanism;
mod origins;
mod paired;
pub mod program;
pub mod rust;
mod solvers;

pub use arm_inverse::emit_arm_inverse;
pub(crate) use arm_inverse::mirror_partner;
pub use chain::emit_chain;
pub(crate) use chain::involved;
pub use dag::{Dag, NodeId, Op};
pub use general_inverse::{emit_general_inverse, GENERAL_DEGREE};
pub use inverse::emit_inverse;
pub use items::{ChainCode, ChainGraphs, Emitted};
pub use limbs::emit_limb_mechanism;
pub use mechanism::emit_mechanism;
pub use solvers::{emit_inverse_solver, emit_mechanism_solvers};
