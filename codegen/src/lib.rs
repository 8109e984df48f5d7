//! Exact computer algebra and code generation for the kinematics of robot manipulators.
//!
//! The [`cas`] module is an in-tree computer algebra system built for the expressions that
//! kinematics produces: polynomials over the rationals in parameters, joint variables,
//! `cos`/`sin` of joint angles and square roots of integers. Every expression has a
//! canonical form that decides equality exactly.
//!
//! ```
//! use codegen::cas::{Expr, Symbol, canonical};
//!
//! let t = Expr::sym(&Symbol::revolute("theta1"));
//! let one = t.cos().pow(2) + t.sin().pow(2);
//! assert!(canonical(&one).unwrap().is_one());
//! ```
#![forbid(unsafe_code)]

pub mod cas;
pub mod kinematics;
