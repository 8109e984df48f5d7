//! The computer algebra system.
//!
//! * [`Expr`]: interned expression trees, as written or parsed.
//! * [`Poly`]: the canonical form, a polynomial over Q in [`Atom`]s reduced by
//!   `s^2 -> 1 - c^2` and `r^2 -> p`; equal canonical forms mean equal expressions.
//! * [`canonical`] / [`equal`]: from one to the other, and the equality decision.
//! * [`Matrix`]: matrices of canonical polynomials, with a block-triangular determinant.
//! * [`factor()`]: content, multivariate GCD and square-free decomposition.
//! * [`collect()`]: coefficients with respect to chosen monomials.
//! * [`parse()`]: the article's notation into [`Expr`]; [`print`](mod@print): text and LaTeX;
//!   [`display()`]: a readable form (collected, factored) proven equal to its input.
//!
//! # Where `equal` is a decision
//!
//! [`equal`] decides equality for every expression built from rationals, `pi`, square roots of
//! non-negative rationals, symbols, sums, products, non-negative integer powers, division by
//! nonzero constants (including radicals), and `sin`/`cos` of an argument of the form
//! `k1*x1 + ... + kn*xn + r*pi` with integer `ki` and rational `r`: the canonical form of such
//! an expression is unique, because the atoms (symbols, `cos x`/`sin x` pairs subject only to
//! `c^2 + s^2 = 1`, square roots of distinct primes, `pi`) are algebraically independent apart
//! from the reductions applied. `cos(r*pi)` and `sin(r*pi)` are exact when the denominator of
//! `r` is 1, 2, 3, 4 or 6.
//!
//! Anything else (`sqrt` of a non-constant, `atan2`, a negative power of a non-constant,
//! trigonometric functions of other arguments, `cos(pi/5)`) becomes an *opaque atom* keyed by
//! its canonical arguments. Equal canonical forms still prove equality, but different ones do
//! not prove inequality, so [`equal`] returns [`CasError::Undecidable`] instead of `false`.

//! # Layers
//!
//! Each layer imports only from the layers below it (a test in `tests/tests/guarantees.rs`
//! checks every `use` and path):
//!
//! 1. [`limits`] and [`CasError`]: the size limits and the work budget, the ground floor.
//! 2. `core`: numbers, symbols, expressions, atoms, the canonical polynomial form, the
//!    written form of an expression (an opaque atom is ordered by it) and the expansion memo.
//! 3. `factoring`: content, gcds (free ring, modular, heuristic, over radical fields) and
//!    factoring in the free ring, over radical fields and in the trigonometric ring.
//! 4. `algebra`: derivatives, coefficients and matrices (whose determinants are factored).
//! 5. `io`: the parser of the article's notation and the display step (a readable form,
//!    factored and collected, checked equal to its input).

mod algebra;
mod core;
mod error;
mod factoring;
mod io;
pub mod limits;

pub use self::algebra::collect::{collect, Collected};
pub use self::algebra::diff::time_derivative;
pub use self::algebra::matrix::{BlockStructure, Matrix};
pub use self::core::atom::{atom_count, released, Atom, AtomId, OpaqueFn};
pub use self::core::canon::{canonical, equal};
pub(crate) use self::core::expr::arity_error;
pub use self::core::expr::{Expr, Func, Node};
pub(crate) use self::core::memo;
pub use self::core::memo::with_expansion_memo;
pub use self::core::number::{self, Q};
pub use self::core::poly::{Mono, Poly};
pub use self::core::print;
pub use self::core::symbol::{Symbol, SymbolKind};
pub use self::error::CasError;
pub use self::factoring::factor::{factor, gcd, Factorization};
pub use self::factoring::trig_factor::{factor_trig, factor_trig_within, TRIG_FACTOR_WORK};
pub use self::io::display::display;
pub(crate) use self::io::display::{checked_display, display_to_check, Shown};
pub use self::io::parse::{is_pi_name, parse, position, ParseError, ParseOptions, SymbolTable};
