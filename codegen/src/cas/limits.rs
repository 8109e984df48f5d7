//! Limits that keep a single operation from exhausting memory or time: the size limits, and
//! the work budget every multiplication, reduction, addition and gcd step draws from. The
//! ground floor of the algebra: it depends on nothing in it but the error type.

/// Largest exponent accepted by [`crate::cas::Poly::pow`] and in canonicalization.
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

/// Work one `canonical` or `display` call may spend (within any enclosing limit).
pub const MAX_EXPRESSION_WORK: u64 = 200_000;
/// Term products `expand_declaration` may spend on one serial chain (the article's
/// manipulator needs about 60,000; one unit is about 2 µs).
pub const MAX_CHAIN_WORK: u64 = 2_000_000;
/// Term products it may spend on a chain with legs or rods, whose mechanism factors `det J_p`
/// and `det J_s` besides (a general 6-6 Gough-Stewart platform on a virtual chain of its pose
/// needs 2.4 million; the planar 3-RRR's elimination about 3 million).
pub const MAX_MECHANISM_WORK: u64 = 4_000_000;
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
        EXHAUSTED.with(|e| e.set(self.outer_exhausted || (exhausted && self.outer <= self.limit)));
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
pub fn with_work_limit<T, E: From<crate::cas::CasError>>(
    limit: u64,
    f: impl FnOnce() -> Result<T, E>,
) -> Result<T, E> {
    let mut scope = Scope::enter(limit);
    let result = f();
    if scope.leave() {
        return Err(E::from(crate::cas::CasError::TooLarge(format!(
            "the computation exceeds its budget of {limit} term products"
        ))));
    }
    result
}
