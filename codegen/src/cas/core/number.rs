//! Exact rationals and the integer helpers the algebra needs.

use num_bigint::BigInt;
use num_traits::{One, ToPrimitive, Zero};

pub use crate::cas::core::rational::Q;

/// The rational `n`.
pub fn int(n: i64) -> Q {
    Q::from_i64(n)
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
    a.gcd_nonzero(b)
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

/// `round(pi 2^bits)`, by Machin's formula `pi = 16 atan(1/5) - 4 atan(1/239)` in fixed point
/// (for reducing exact angles; error below one unit).
pub fn pi_scaled(bits: u64) -> BigInt {
    // 16 guard bits absorb the truncations of the series
    let scale = BigInt::one() << (bits + 16);
    let atan_inv = |x: u64| {
        let x2 = BigInt::from(x * x);
        let mut term = &scale / BigInt::from(x);
        let mut sum = BigInt::zero();
        let mut k = 0u64;
        while !term.is_zero() {
            let t = &term / BigInt::from(2 * k + 1);
            if k.is_multiple_of(2) {
                sum += t;
            } else {
                sum -= t;
            }
            term /= &x2;
            k += 1;
        }
        sum
    };
    let pi = atan_inv(5) * 16 - atan_inv(239) * 4;
    (pi + (BigInt::one() << 15)) >> 16
}

/// `q - 2 pi k` for the integer `k` nearest to `q / (2 pi)`, as the nearest `f64`: an exact
/// angle reduced to `(-pi, pi]` before it is rounded, so a large one keeps its fraction of a
/// turn (`10^16 + 0.3` rad is not `10^16` rad).
pub fn reduced_angle(q: &Q) -> f64 {
    let v = to_f64(q);
    if v.abs() <= std::f64::consts::PI {
        return v;
    }
    let (n, d) = (q.numer(), q.denom());
    // enough bits for the integer part of the turns and 64 more for the fraction
    let bits = n.bits().saturating_sub(d.bits()) + 80;
    let two_pi = pi_scaled(bits) << 1;
    // k = round(n 2^bits / (d 2 pi 2^bits))
    let scaled = &n << bits;
    let denom = &d * &two_pi;
    let k = num_integer::Integer::div_floor(&(&scaled + (&denom >> 1)), &denom);
    // (n 2^bits - k d 2 pi 2^bits) / (d 2^bits)
    let rest = Q::new(scaled - k * denom, d << bits);
    to_f64(&rest)
}
