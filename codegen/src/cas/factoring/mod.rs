//! Content, gcds and factoring: in the free ring over the rationals, over fields of radicals, and in the ring of trigonometric polynomials.

pub(in crate::cas) mod content;
pub(in crate::cas) mod factor;
pub(in crate::cas) mod field;
pub(in crate::cas) mod hensel;
pub(in crate::cas) mod heuristic_gcd;
pub(in crate::cas) mod irreducible;
pub(in crate::cas) mod kronecker;
pub(in crate::cas) mod lattice;
pub(in crate::cas) mod modular;
pub(in crate::cas) mod modular_gcd;
pub(in crate::cas) mod padic;
pub(in crate::cas) mod radical_field;
pub(in crate::cas) mod radical_gcd;
pub(in crate::cas) mod trig_factor;
pub(in crate::cas) mod van_hoeij;
