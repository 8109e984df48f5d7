//! Derivatives, coefficients and matrices of canonical polynomials.

pub(in crate::cas) mod collect;
pub(in crate::cas) mod diff;
pub(in crate::cas) mod matrix;
