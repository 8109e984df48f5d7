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

pub(crate) mod atom;
mod canon;
mod collect;
mod diff;
mod display;
mod error;
mod expr;
mod factor;
mod hensel;
mod heuristic_gcd;
mod kronecker;
mod lattice;
mod matrix;
pub(crate) mod memo;
mod modular;
mod modular_gcd;
pub mod number;
mod padic;
mod parse;
mod poly;
pub mod print;
mod radical_field;
mod radical_gcd;
mod rational;
mod symbol;
mod trig_factor;
mod van_hoeij;

pub use atom::{atom_count, released, Atom, AtomId, OpaqueFn};
pub use canon::{canonical, equal};
pub use collect::{collect, Collected};
pub use diff::time_derivative;
pub use display::display;
pub(crate) use display::{checked_display, display_to_check, Shown};
pub use error::CasError;
pub(crate) use expr::arity_error;
pub use expr::{Expr, Func, Node};
pub use factor::{factor, gcd, Factorization};
pub use matrix::{BlockStructure, Matrix};
pub use memo::with_expansion_memo;
pub use number::Q;
pub use parse::position;
pub use parse::{parse, ParseError, ParseOptions, SymbolTable};
pub use poly::{Mono, Poly};
pub use symbol::{Symbol, SymbolKind};
pub use trig_factor::{factor_trig, factor_trig_within, TRIG_FACTOR_WORK};

/// Limits that keep a single operation from exhausting memory or time.
pub mod limits {
    /// Largest exponent accepted by [`super::Poly::pow`] and in canonicalization.
    pub const MAX_EXPONENT: u32 = 64;
    /// Largest integer multiple of an angle expanded inside `sin` or `cos`.
    pub const MAX_ANGLE_MULTIPLE: u32 = 64;
    /// Largest number of terms of one polynomial.
    pub const MAX_TERMS: usize = 200_000;
    /// Largest number of term products in one polynomial multiplication.
    pub const MAX_PRODUCT_WORK: usize = 10_000_000;
    /// Largest integer whose square root is reduced to prime radicals.
    pub const MAX_RADICAND: u64 = 1_000_000_000_000;
    /// Largest diagonal block expanded by the determinant.
    pub const MAX_DET_BLOCK: usize = 16;
    /// Most digits in a number literal.
    pub const MAX_NUMBER_DIGITS: usize = 100;
    /// Largest size, in bits, of a number a power may produce.
    pub const MAX_NUMBER_BITS: u64 = 16_384;

    /// The size of a rational in bits (numerator and denominator).
    pub fn number_bits(q: &super::Q) -> u64 {
        q.bits()
    }

    /// Work one `canonical` or `display` call may spend (within any enclosing limit).
    pub const MAX_EXPRESSION_WORK: u64 = 200_000;
    /// Term products `expand_declaration` may spend on one chain (the article's manipulator
    /// needs about 60,000; one unit is about 2 µs).
    pub const MAX_CHAIN_WORK: u64 = 2_000_000;
    /// Term products `expand_declaration` may spend on all the chains of one declaration.
    pub const MAX_DECLARATION_WORK: u64 = 4_000_000;

    use std::cell::Cell;

    thread_local! {
        static REMAINING: Cell<u64> = const { Cell::new(u64::MAX) };
        static EXHAUSTED: Cell<bool> = const { Cell::new(false) };
        static SPENT: Cell<u64> = const { Cell::new(0) };
    }

    /// Work is counted in term products of polynomial multiplication, plus the terms a
    /// reduction `s^2 -> 1 - c^2` expands into, plus a quarter per term of an addition.
    /// Takes `work` term products from the current budget; `false` once it is spent.
    pub(crate) fn spend(work: u64) -> bool {
        SPENT.with(|s| s.set(s.get().saturating_add(work)));
        REMAINING.with(|r| {
            let left = r.get();
            if work > left {
                r.set(0);
                EXHAUSTED.with(|e| e.set(true));
                false
            } else {
                r.set(left - work);
                true
            }
        })
    }

    /// What is left of the innermost budget.
    pub(crate) fn remaining() -> u64 {
        REMAINING.with(|r| r.get())
    }

    /// Term products spent on this thread so far (for measuring budgets).
    pub fn work_spent() -> u64 {
        SPENT.with(|s| s.get())
    }

    /// Whether the innermost budget is spent.
    pub(crate) fn exhausted() -> bool {
        EXHAUSTED.with(|e| e.get())
    }

    /// An entered budget scope. Leaving it, by return or by unwinding, restores the enclosing
    /// budget less what was spent inside: a panic caught by the host (a proc-macro server
    /// reuses its threads) never leaves the thread's budget spent.
    struct Scope {
        outer: u64,
        outer_exhausted: bool,
        limit: u64,
        left: bool,
    }

    impl Scope {
        fn enter(limit: u64) -> Scope {
            let outer = REMAINING.with(|r| r.get());
            let outer_exhausted = EXHAUSTED.with(|e| e.replace(false));
            REMAINING.with(|r| r.set(outer.min(limit)));
            Scope {
                outer,
                outer_exhausted,
                limit,
                left: false,
            }
        }

        /// Restores the enclosing budget; whether this scope's was spent.
        fn leave(&mut self) -> bool {
            let left = REMAINING.with(|r| r.get());
            let exhausted = EXHAUSTED.with(|e| e.get());
            let used = self.outer.min(self.limit).saturating_sub(left);
            REMAINING.with(|r| r.set(self.outer.saturating_sub(used)));
            EXHAUSTED
                .with(|e| e.set(self.outer_exhausted || (exhausted && self.outer <= self.limit)));
            self.left = true;
            exhausted
        }
    }

    impl Drop for Scope {
        fn drop(&mut self) {
            if !self.left {
                self.leave();
            }
        }
    }

    /// Runs `f` with at most `limit` term products of polynomial multiplication (within any
    /// enclosing limit). Past it the products stop and the result is
    /// `CasError::TooLarge`, whatever `f` returned: an expression or declaration that would
    /// take unbounded time is refused instead. The enclosing budget is restored however `f`
    /// ends, a panic included.
    pub fn with_work_limit<T, E: From<super::CasError>>(
        limit: u64,
        f: impl FnOnce() -> Result<T, E>,
    ) -> Result<T, E> {
        let mut scope = Scope::enter(limit);
        let result = f();
        if scope.leave() {
            return Err(E::from(super::CasError::TooLarge(format!(
                "the computation exceeds its budget of {limit} term products"
            ))));
        }
        result
    }
}
