//! Hensel lifting of a factorization modulo the prime `p = 2^61 - 1` to one modulo `p^k`.
//!
//! Zassenhaus's method recombines the factors of an integer polynomial modulo a prime into
//! its integer factors, which is exact while those factors' coefficients (times the leading
//! coefficient) stay below half the modulus (Mignotte's bound). A polynomial whose bound
//! passes `p / 4` (a norm over `Q(sqrt(2), sqrt(3))` of degree 16 has one near `10^22`) needs
//! the factors modulo `p^k`: `f = g h (mod p^j)` becomes `mod p^(j+1)` by the correction
//! `a h + b g = (f - g h) / p^j (mod p)`, solved with the cofactors `s g + t h = 1 (mod p)`.
//! Several factors are lifted one against the product of the rest.

use crate::cas::factoring::modular::{
    add_mod, div_rem, inv_mod, mul, mul_mod, reduce_integers, sub_mod, trim, MODULUS,
};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Zero};

/// `a - b` modulo the prime.
fn sub(a: &[u64], b: &[u64]) -> Vec<u64> {
    let mut out: Vec<u64> = (0..a.len().max(b.len()))
        .map(|k| {
            sub_mod(
                a.get(k).copied().unwrap_or(0),
                b.get(k).copied().unwrap_or(0),
            )
        })
        .collect();
    trim(&mut out);
    out
}

/// `(s, t)` with `s g + t h = 1` modulo the prime, for coprime `g` and `h`; `None` when they
/// share a factor there.
fn cofactors(g: &[u64], h: &[u64]) -> Option<(Vec<u64>, Vec<u64>)> {
    // invariants: r0 = s0 g + t0 h, r1 = s1 g + t1 h
    let (mut r0, mut r1) = (g.to_vec(), h.to_vec());
    let (mut s0, mut s1) = (vec![1u64], Vec::new());
    let (mut t0, mut t1) = (Vec::new(), vec![1u64]);
    while !r1.is_empty() {
        let (q, r) = div_rem(r0, &r1);
        let s = sub(&s0, &mul(&q, &s1));
        let t = sub(&t0, &mul(&q, &t1));
        (r0, r1) = (r1, r);
        (s0, s1) = (s1, s);
        (t0, t1) = (t1, t);
    }
    // r0 is the gcd: a nonzero constant when coprime
    if r0.len() != 1 {
        return None;
    }
    let inv = inv_mod(r0[0]);
    let scaled = |v: Vec<u64>| v.into_iter().map(|c| mul_mod(c, inv)).collect::<Vec<u64>>();
    Some((scaled(s0), scaled(t0)))
}

/// `a * b` modulo `m`, coefficients in `[0, m)`.
fn mul_big(a: &[BigInt], b: &[BigInt], m: &BigInt) -> Vec<BigInt> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![BigInt::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out.iter_mut().for_each(|c| *c = c.mod_floor(m));
    out
}

/// Monic `g`, `h` with `f = g h (mod p)` lifted to `f = G H (mod p^k)`, `f` monic modulo
/// `p^k` (`modulus`); `None` when `g` and `h` are not coprime modulo the prime, or past the
/// work budget.
fn lift_pair(
    f: &[BigInt],
    g: &[u64],
    h: &[u64],
    k: u32,
    modulus: &BigInt,
) -> Option<(Vec<BigInt>, Vec<BigInt>)> {
    let (s, t) = cofactors(g, h)?;
    let p = BigInt::from(MODULUS);
    let big = |v: &[u64]| v.iter().map(|&c| BigInt::from(c)).collect::<Vec<BigInt>>();
    let (mut gg, mut hh) = (big(g), big(h));
    let mut pj = p.clone();
    for _ in 1..k {
        // the step's products of integers, counted in the work budget
        let n = f.len() as u64;
        if !crate::cas::limits::spend(n * n / 16 + 1) {
            return None;
        }
        // e = (f - g h) / p^j modulo p: the error this step removes
        let gh = mul_big(&gg, &hh, modulus);
        let diff: Vec<BigInt> = (0..f.len().max(gh.len()))
            .map(|i| {
                let fi = f.get(i).cloned().unwrap_or_default();
                let ghi = gh.get(i).cloned().unwrap_or_default();
                (fi - ghi).mod_floor(modulus)
            })
            .collect();
        let e: Vec<BigInt> = diff.iter().map(|c| c / &pj).collect();
        let e = reduce_integers(&e);
        // a h + b g = e with deg b < deg h: b = e s mod h, a = e t + (e s div h) g
        let (q, b) = div_rem(mul(&e, &s), h);
        let a = {
            let mut a = mul(&e, &t);
            let qg = mul(&q, g);
            a.resize(a.len().max(qg.len()), 0);
            for (x, y) in a.iter_mut().zip(&qg) {
                *x = add_mod(*x, *y);
            }
            trim(&mut a);
            a
        };
        // each correction is below its factor's degree (a h = e - b g): both stay monic
        let add = |v: &mut Vec<BigInt>, c: &[u64]| {
            if v.len() < c.len() {
                v.resize(c.len(), BigInt::zero());
            }
            for (x, &y) in v.iter_mut().zip(c) {
                *x = (&*x + &pj * BigInt::from(y)).mod_floor(modulus);
            }
        };
        add(&mut gg, &a);
        add(&mut hh, &b);
        pj *= &p;
    }
    Some((gg, hh))
}

/// The monic factors `factors` of `f / lc(f)` modulo the prime, lifted to monic factors
/// modulo `p^k` whose product times `lc(f)` is `f` there; with `p^k`. `None` when the
/// leading coefficient vanishes modulo the prime or two factors are not coprime there.
pub(in crate::cas) fn lift(
    f: &[BigInt],
    factors: &[Vec<u64>],
    k: u32,
) -> Option<(BigInt, Vec<Vec<BigInt>>)> {
    let p = BigInt::from(MODULUS);
    let modulus = num_traits::pow(p.clone(), k as usize);
    let lead = f.last()?.mod_floor(&p);
    if lead.is_zero() {
        return None;
    }
    // f / lc(f) modulo p^k: lc(f) is invertible there, as it is modulo p
    let inv = modular_inverse(&f.last()?.mod_floor(&modulus), &modulus)?;
    let mut rest: Vec<BigInt> = f.iter().map(|c| (c * &inv).mod_floor(&modulus)).collect();
    // the product of the factors after each, modulo the prime, made once from the end
    let mut after = vec![vec![1u64]; factors.len()];
    for i in (0..factors.len().saturating_sub(1)).rev() {
        after[i] = mul(&after[i + 1], &factors[i + 1]);
    }
    let mut out = Vec::with_capacity(factors.len());
    for (i, g) in factors.iter().enumerate() {
        if i + 1 == factors.len() {
            out.push(rest);
            break;
        }
        let (gg, hh) = lift_pair(&rest, g, &after[i], k, &modulus)?;
        out.push(gg);
        rest = hh;
    }
    Some((modulus, out))
}

/// `a^-1` modulo `m` (coprime).
fn modular_inverse(a: &BigInt, m: &BigInt) -> Option<BigInt> {
    let e = a.extended_gcd(m);
    e.gcd.is_one().then(|| e.x.mod_floor(m))
}

/// `c * product(factors)` modulo `m`, each coefficient lifted to `(-m/2, m/2]`; empty (no
/// candidate) past the work budget, as the recombination may try thousands of products.
pub(in crate::cas) fn lifted_product(
    c: &BigInt,
    factors: &[&Vec<BigInt>],
    m: &BigInt,
) -> Vec<BigInt> {
    let mut acc = vec![c.mod_floor(m)];
    for f in factors {
        if !crate::cas::limits::spend((acc.len() * f.len()) as u64 / 16 + 1) {
            return Vec::new();
        }
        acc = mul_big(&acc, f, m);
    }
    acc.into_iter().map(|v| symmetric(v, m)).collect()
}

/// `c` times the factors' constant terms modulo `m`, lifted to `(-m/2, m/2]`: the constant
/// term of [`lifted_product`], from one product of numbers.
pub(in crate::cas) fn lifted_constant(c: &BigInt, factors: &[&Vec<BigInt>], m: &BigInt) -> BigInt {
    let product = factors.iter().fold(c.mod_floor(m), |acc, f| {
        (acc * f.first().cloned().unwrap_or_default()).mod_floor(m)
    });
    symmetric(product, m)
}

/// A residue in `[0, m)` as the one in `(-m/2, m/2]`.
pub(in crate::cas) fn symmetric(v: BigInt, m: &BigInt) -> BigInt {
    if v > m / 2 {
        v - m
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::factoring::modular::{factor_mod, reduce_integers};

    /// `(x - A)(x - B)(x + C)` with roots far past the prime: its factors modulo the prime,
    /// lifted to `p^5` (past its coefficients), multiply back to it, and each is the integer
    /// factor.
    #[test]
    fn factors_modulo_the_prime_lift_to_the_integer_factors() {
        let (a, b, c): (BigInt, BigInt, BigInt) = (
            BigInt::from(10u64).pow(30u32) + BigInt::from(7),
            BigInt::from(3u64).pow(50u32),
            BigInt::from(2u64).pow(90u32) + BigInt::one(),
        );
        let linear = |r: &BigInt| vec![-r.clone(), BigInt::one()];
        let (fa, fb, fc) = (linear(&a), linear(&b), linear(&(-c.clone())));
        let mul_z = |x: &[BigInt], y: &[BigInt]| {
            let mut out = vec![BigInt::zero(); x.len() + y.len() - 1];
            for (i, u) in x.iter().enumerate() {
                for (j, v) in y.iter().enumerate() {
                    out[i + j] += u * v;
                }
            }
            out
        };
        // a leading coefficient too: 5 (x - A)(x - B)(x + C)
        let f: Vec<BigInt> = mul_z(&mul_z(&fa, &fb), &fc)
            .into_iter()
            .map(|x| x * BigInt::from(5))
            .collect();
        let modular = factor_mod(&reduce_integers(&f)).unwrap();
        assert_eq!(modular.len(), 3);
        let (m, lifted) = lift(&f, &modular, 5).unwrap();
        let all: Vec<&Vec<BigInt>> = lifted.iter().collect();
        assert_eq!(lifted_product(&BigInt::from(5), &all, &m), f);
        for want in [&fa, &fb, &fc] {
            assert!(
                lifted
                    .iter()
                    .any(|g| lifted_product(&BigInt::one(), &[g], &m) == *want),
                "{want:?}"
            );
        }
    }
}
