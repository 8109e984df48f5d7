//! Numbers, symbols, expressions, atoms and the canonical form: what every other layer builds on.

pub(crate) mod atom;
pub(in crate::cas) mod canon;
pub(in crate::cas) mod expr;
pub(crate) mod memo;
pub(in crate::cas) mod mono;
pub mod number;
pub(in crate::cas) mod poly;
pub mod print;
pub(in crate::cas) mod rational;
pub(in crate::cas) mod symbol;
