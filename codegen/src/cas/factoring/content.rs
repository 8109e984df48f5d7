//! The content of a polynomial: the gcd of its coefficients, with the sign that prints
//! fewer minus signs, and the gcd of its monomials. Every gcd and factoring starts by taking
//! it out, so it sits below them all.

use crate::cas::core::number::{q_gcd, Q};
use crate::cas::core::poly::{Mono, Poly};
use num_traits::{One, Zero};

/// The gcd of the monomials of `p` (one for zero).
pub(crate) fn monomial_content(p: &Poly) -> Mono {
    let mut it = p.terms().iter();
    let Some((first, _)) = it.next() else {
        return Mono::one();
    };
    it.fold(first.clone(), |g, (m, _)| g.gcd(m))
}

/// `p` with every monomial divided by `m` (which divides each).
pub(crate) fn divide_mono(p: &Poly, m: &Mono) -> Poly {
    Poly::from_terms(
        p.terms()
            .iter()
            .map(|(t, q)| (t.div(m).unwrap_or_default(), q.clone())),
    )
}

/// The gcd of the coefficients of `p` (zero for zero), positive.
pub(crate) fn content_q(p: &Poly) -> Q {
    p.terms().iter().fold(Q::zero(), |g, (_, q)| q_gcd(&g, q))
}

/// `(c, p / c)` with the lexicographically leading coefficient of `p / c` positive.
pub(crate) fn primitive_fast(p: &Poly) -> (Q, Poly) {
    let mut c = content_q(p);
    if c.is_zero() {
        return (Q::one(), Poly::zero());
    }
    if p.lex_leading().is_some_and(|(_, q)| q.is_negative()) {
        c = -c;
    }
    (c.clone(), p.scale(&c.recip()))
}

/// `(c, p / c)` with at least as many positive as negative terms in `p / c`, and the first
/// term in display order positive on a tie: the sign that prints fewer minus signs.
pub(crate) fn primitive(p: &Poly) -> (Q, Poly) {
    divided_by_content(p, signed_content(p))
}

/// [`primitive`] of an owned polynomial: returned as it is when already primitive.
pub(crate) fn primitive_owned(p: Poly) -> (Q, Poly) {
    let c = signed_content(&p);
    if c.is_one() {
        return (c, p);
    }
    divided_by_content(&p, c)
}

/// `(c, p / c)` for `p`'s signed content `c`; `(1, 0)` for zero.
fn divided_by_content(p: &Poly, c: Q) -> (Q, Poly) {
    if c.is_zero() {
        return (Q::one(), Poly::zero());
    }
    let q = p.scale(&c.recip());
    (c, q)
}

/// The content of `p` with the sign that leaves most coefficients positive (zero for zero).
fn signed_content(p: &Poly) -> Q {
    let c = content_q(p);
    if c.is_zero() {
        return c;
    }
    let negative = p.terms().iter().filter(|(_, q)| q.is_negative()).count();
    let flip = 2 * negative > p.len() || (2 * negative == p.len() && !p.leading_sign_positive());
    if flip {
        -c
    } else {
        c
    }
}
