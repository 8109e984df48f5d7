//! Exact rationals and the integer helpers the algebra needs.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An exact rational over big integers.
pub type Q = num_rational::BigRational;

/// Hashes a rational by its reduced numerator and denominator. `BigRational`'s own `Hash`
/// walks the continued fraction recursively, one frame per partial quotient, which an input
/// with long numbers can drive past any stack.
pub fn hash_q<H: std::hash::Hasher>(q: &Q, state: &mut H) {
    use std::hash::Hash;
    q.numer().hash(state);
    q.denom().hash(state);
}

/// `(numerator, denominator)` of `q` when both fit in an `i64`: the arithmetic below then
/// runs in `i128` with one machine gcd, not `Ratio`'s gcds over heap digits.
#[inline]
fn small(q: &Q) -> Option<(i64, i64)> {
    Some((q.numer().to_i64()?, q.denom().to_i64()?))
}

/// `n / d` with `d > 0` and `n / d` in lowest terms, no reduction again.
#[inline]
fn reduced_ratio(n: i128, d: i128) -> Q {
    Q::new_raw(BigInt::from(n), BigInt::from(d))
}

/// `a * b`. Most coefficients of a kinematic expansion are integers or have small
/// denominators, and `Ratio`'s product reduces by two gcds over big digits even then; small
/// ones multiply in machine words.
#[inline]
pub fn q_mul(a: &Q, b: &Q) -> Q {
    if a.is_integer() && b.is_integer() {
        return Q::from_integer(a.numer() * b.numer());
    }
    match (small(a), small(b)) {
        (Some((n1, d1)), Some((n2, d2))) => {
            // cross-cancel, so the product is in lowest terms (and within i128)
            let (g1, g2) = (n1.gcd(&d2).max(1), n2.gcd(&d1).max(1));
            let n = (n1 / g1) as i128 * (n2 / g2) as i128;
            let d = (d1 / g2) as i128 * (d2 / g1) as i128;
            reduced_ratio(n, d)
        }
        _ => a * b,
    }
}

/// `a + b`, integers and small rationals in machine words (see [`q_mul`]).
#[inline]
pub fn q_add(a: &Q, b: &Q) -> Q {
    if a.is_integer() && b.is_integer() {
        return Q::from_integer(a.numer() + b.numer());
    }
    match (small(a), small(b)) {
        (Some((n1, d1)), Some((n2, d2))) => {
            let (n1, d1, n2, d2) = (n1 as i128, d1 as i128, n2 as i128, d2 as i128);
            // each product is below 2^126, so the sum stays within i128
            let (n, d) = (n1 * d2 + n2 * d1, d1 * d2);
            let g = n.gcd(&d).max(1);
            reduced_ratio(n / g, d / g)
        }
        _ => a + b,
    }
}

/// `*a += b`, integers and small rationals in machine words (see [`q_mul`]).
#[inline]
pub fn q_add_assign(a: &mut Q, b: &Q) {
    *a = q_add(a, b);
}

/// The rational `n`.
pub fn int(n: i64) -> Q {
    Q::from_integer(BigInt::from(n))
}

/// The rational `n / d` (`d` not zero).
pub fn ratio(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

/// `q^n` for any integer `n` (the caller ensures `q != 0` when `n < 0`).
pub fn q_pow(q: &Q, n: i64) -> Q {
    let mut base = if n < 0 { q.recip() } else { q.clone() };
    let mut e = n.unsigned_abs();
    let mut acc = Q::one();
    while e > 0 {
        if e & 1 == 1 {
            acc *= &base;
        }
        base = &base * &base;
        e >>= 1;
    }
    acc
}

/// Greatest common divisor of two rationals: gcd of numerators over lcm of denominators.
pub fn q_gcd(a: &Q, b: &Q) -> Q {
    if a.is_zero() {
        return b.abs();
    }
    if b.is_zero() {
        return a.abs();
    }
    Q::new(a.numer().gcd(b.numer()), a.denom().lcm(b.denom()))
}

/// Splits `n > 0` into `(k, primes)` with `n = k^2 * product(primes)`, primes distinct.
/// Returns `None` when `n` exceeds [`crate::cas::limits::MAX_RADICAND`].
pub fn square_free_split(n: &BigInt) -> Option<(BigInt, Vec<u64>)> {
    let v = n.to_u64()?;
    if v > crate::cas::limits::MAX_RADICAND || v == 0 {
        return None;
    }
    let mut rest = v;
    let mut k: u64 = 1;
    let mut primes = Vec::new();
    let mut p: u64 = 2;
    while p * p <= rest {
        let mut e = 0;
        while rest % p == 0 {
            rest /= p;
            e += 1;
        }
        k *= p.pow(e / 2);
        if e % 2 == 1 {
            primes.push(p);
        }
        p += if p == 2 { 1 } else { 2 };
    }
    if rest > 1 {
        primes.push(rest);
    }
    Some((BigInt::from(k), primes))
}

/// The nearest `f64` (for emission and evaluation only).
pub fn to_f64(q: &Q) -> f64 {
    q.to_f64().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The machine-word paths agree with `Ratio`'s own arithmetic, at the edges of `i64`
    /// (where the cross products need all of `i128`) and past them (the big-digit path).
    #[test]
    fn small_rational_arithmetic_matches_ratio() {
        let big = BigInt::from(i64::MAX) * BigInt::from(3);
        let values = [
            int(0),
            int(1),
            int(-7),
            ratio(1, 2),
            ratio(-3, 10),
            ratio(2159, 5000),
            ratio(i64::MAX, 3),
            ratio(i64::MIN, 5),
            ratio(1, i64::MAX),
            ratio(-5, i64::MAX - 1),
            Q::from_integer(BigInt::from(i64::MIN)),
            Q::new(big.clone(), BigInt::from(7)),
            Q::new(BigInt::from(5), big),
        ];
        for a in &values {
            for b in &values {
                assert_eq!(q_mul(a, b), a * b, "{a} * {b}");
                assert_eq!(q_add(a, b), a + b, "{a} + {b}");
                let mut c = a.clone();
                q_add_assign(&mut c, b);
                assert_eq!(c, a + b, "{a} += {b}");
                // in lowest terms with a positive denominator, as `Ratio::new` leaves it
                let p = q_mul(a, b);
                assert!(p.denom().is_positive() && p.numer().gcd(p.denom()).is_one());
                let s = q_add(a, b);
                assert!(s.denom().is_positive() && s.numer().gcd(s.denom()).is_one());
            }
        }
    }
}
