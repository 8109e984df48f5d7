//! The heuristic gcd of Char, Geddes and Gonnet (1989), tried before the remainder sequences:
//! one variable is evaluated at a large integer `xi`, the gcd of the images is taken the same
//! way (down to integers), and a candidate is read back from the digits of its coefficients in
//! base `xi`. It is kept only if it divides both inputs; with `xi > 2 min(|a|, |b|) + 1` (max
//! norms) such a candidate is the gcd (their Theorem 1). Remainder sequences blow up on small
//! multivariate inputs (a 27-term product in five atoms took millions of term products); the
//! heuristic needs a few evaluations and divisions there, and any failure falls back to them.

use crate::cas::core::atom::AtomId;
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

/// Tries per variable, each with a larger `xi` (as in SymPy's `heugcd`).
const TRIES: usize = 6;

/// Above this many bits in an image's coefficients (about `xi`'s bits times the degree) the
/// heuristic gives up: the numbers would cost more than the remainder sequences.
const MAX_IMAGE_BITS: u64 = 50_000;

/// The gcd of two polynomials with integer coefficients (up to sign), or `None` when the
/// heuristic does not find it (the caller then uses the remainder sequences) or the work
/// budget runs out.
pub(crate) fn heuristic_gcd(a: &Poly, b: &Poly) -> Option<Poly> {
    if a.is_zero() || b.is_zero() {
        return None;
    }
    let (ca, a) = integer_primitive(a)?;
    let (cb, b) = integer_primitive(b)?;
    let c = Q::from_integer(ca.gcd(&cb));
    if a.is_constant() || b.is_constant() {
        return Some(Poly::constant(c));
    }
    // a variable of both if there is one (one of a single side evaluates away as well)
    let (aa, ba) = (a.atoms(), b.atoms());
    let x = aa
        .intersection(&ba)
        .next()
        .or_else(|| aa.iter().next())
        .copied()?;
    let bound = a.degree(x).min(b.degree(x));
    let top = u64::from(a.degree(x).max(b.degree(x)));
    let norm = max_norm(&a).min(max_norm(&b));
    let norm_bits = norm.bits();
    let mut xi: BigInt = norm * 2u32 + 29u32;
    for _ in 0..TRIES {
        let image_bits = top.saturating_mul(xi.bits()).saturating_add(norm_bits);
        // charged by the size of the numbers too: a term of 64 bits is one unit
        let work = ((a.len() + b.len()) as u64).saturating_mul(1 + image_bits / 64);
        if image_bits > MAX_IMAGE_BITS || !crate::cas::limits::spend(work) {
            return None;
        }
        let (ea, eb) = (evaluate(&a, x, &xi), evaluate(&b, x, &xi));
        if !ea.is_zero() && !eb.is_zero() {
            if let Some(h) = heuristic_gcd(&ea, &eb) {
                if let Some(g) = interpolate(&h, x, &xi, bound) {
                    if let Some((_, g)) = integer_primitive(&g) {
                        if !g.is_zero() && a.div_exact(&g).is_some() && b.div_exact(&g).is_some() {
                            return Some(g.scale(&c));
                        }
                    }
                }
            }
        }
        // the next try, about 2.7 times as large and not a multiple of the last
        xi = xi.clone() * 73794u32 * xi.sqrt().sqrt() / 27011u32;
    }
    None
}

/// `(content, p / content)` for a polynomial with integer coefficients; `None` otherwise.
fn integer_primitive(p: &Poly) -> Option<(BigInt, Poly)> {
    if !p.terms().iter().all(|(_, q)| q.is_integer()) {
        return None;
    }
    let c = crate::cas::factoring::content::content_q(p);
    if c.is_zero() {
        return Some((BigInt::zero(), Poly::zero()));
    }
    Some((c.numer().clone(), p.scale(&c.recip())))
}

fn max_norm(p: &Poly) -> BigInt {
    p.terms()
        .iter()
        .map(|(_, q)| q.numer().abs())
        .max()
        .unwrap_or_default()
}

/// `p` with `x = v`.
pub(in crate::cas) fn evaluate(p: &Poly, x: AtomId, v: &BigInt) -> Poly {
    let mut powers = vec![BigInt::one()];
    Poly::from_terms(p.terms().iter().map(|(m, q)| {
        let e = m.degree(x) as usize;
        while powers.len() <= e {
            let next = powers[powers.len() - 1].clone() * v;
            powers.push(next);
        }
        let rest = m.div(&Mono::atom(x, e as u32)).unwrap_or_else(|| m.clone());
        (rest, q * Q::from_integer(powers[e].clone()))
    }))
}

/// The polynomial in `x` whose value at `xi` is `h`, its coefficients the symmetric digits of
/// `h`'s in base `xi`; `None` past degree `bound`.
fn interpolate(h: &Poly, x: AtomId, xi: &BigInt, bound: u32) -> Option<Poly> {
    let half: BigInt = xi / 2u32;
    let mut rest = h.clone();
    let mut terms = Vec::new();
    let mut degree = 0u32;
    while !rest.is_zero() {
        if degree > bound || !crate::cas::limits::spend(rest.len() as u64) {
            return None;
        }
        let mut digit = Vec::with_capacity(rest.len());
        for (m, q) in rest.terms() {
            let mut r = q.numer().mod_floor(xi);
            if r > half {
                r -= xi;
            }
            if !r.is_zero() {
                digit.push((m.clone(), Q::from_integer(r)));
            }
        }
        let digit = Poly::from_terms(digit);
        for (m, q) in digit.terms() {
            terms.push((m.mul(&Mono::atom(x, degree)), q.clone()));
        }
        rest = rest.sub(&digit).scale(&Q::new(BigInt::one(), xi.clone()));
        degree += 1;
    }
    Some(Poly::from_terms(terms))
}
