//! Univariate polynomials modulo the prime `2^61 - 1`: the images that prove a gcd trivial
//! and a factor irreducible. Coefficients are listed from degree 0 up, with no trailing zero.

use crate::cas::core::atom::AtomId;
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};

/// The Mersenne prime 2^61 - 1.
pub(in crate::cas) const MODULUS: u64 = (1 << 61) - 1;

/// `a b mod p` for `a, b < p`: as `2^61 = 1 (mod p)`, the product's high bits fold onto its
/// low ones, with no 128-bit division.
#[inline]
pub(in crate::cas) fn mul_mod(a: u64, b: u64) -> u64 {
    let x = u128::from(a) * u128::from(b);
    // x < 2^122, so each part is below 2^61 and their sum below 2p
    let folded = (x as u64 & MODULUS) + (x >> 61) as u64;
    if folded >= MODULUS {
        folded - MODULUS
    } else {
        folded
    }
}

/// `a + b mod p` for `a, b < p`.
#[inline]
pub(in crate::cas) fn add_mod(a: u64, b: u64) -> u64 {
    let s = a + b;
    if s >= MODULUS {
        s - MODULUS
    } else {
        s
    }
}

/// `a - b mod p` for `a, b < p`.
#[inline]
pub(in crate::cas) fn sub_mod(a: u64, b: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + MODULUS - b
    }
}

pub(in crate::cas) fn pow_mod(mut a: u64, mut e: u64) -> u64 {
    let mut acc = 1;
    while e > 0 {
        if e & 1 == 1 {
            acc = mul_mod(acc, a);
        }
        a = mul_mod(a, a);
        e >>= 1;
    }
    acc
}

/// The inverse modulo the prime (0 for 0, as `a^(p-2)` gives), by the extended Euclidean
/// algorithm: a few steps for the small denominators coefficients have, where the power
/// takes 120 products.
pub(in crate::cas) fn inv_mod(a: u64) -> u64 {
    let (mut r0, mut r1) = (MODULUS, a % MODULUS);
    let (mut t0, mut t1) = (0i128, 1i128);
    while r1 != 0 {
        let q = r0 / r1;
        (r0, r1) = (r1, r0 - q * r1);
        (t0, t1) = (t1, t0 - i128::from(q) * t1);
    }
    if r0 != 1 {
        return 0;
    }
    t0.rem_euclid(i128::from(MODULUS)) as u64
}

/// A rational modulo the prime (`None` when the denominator vanishes there).
pub(in crate::cas) fn q_mod(q: &Q) -> Option<u64> {
    use num_bigint::BigInt;
    // machine words for the usual small coefficient, and no inverse for an integer
    if let Some((n, d)) = q.small_parts() {
        let reduce = |v: i64| i128::from(v).rem_euclid(i128::from(MODULUS)) as u64;
        let n = reduce(n);
        return match d {
            1 => Some(n),
            _ => {
                let d = reduce(d);
                (d != 0).then(|| mul_mod(n, inv_mod(d)))
            }
        };
    }
    let m = BigInt::from(MODULUS);
    let reduce = |n: &BigInt| -> u64 {
        let r = ((n % &m) + &m) % &m;
        u64::try_from(r).unwrap_or(0)
    };
    let d = reduce(&q.denom());
    (d != 0).then(|| mul_mod(reduce(&q.numer()), inv_mod(d)))
}

/// The coefficients (by degree in `x`) of `p` modulo the prime, other atoms replaced by
/// `value`.
pub(in crate::cas) fn image_mod(
    p: &Poly,
    x: AtomId,
    value: &dyn Fn(AtomId) -> u64,
) -> Option<Vec<u64>> {
    let mut out = vec![0u64; p.degree(x) as usize + 1];
    for (m, q) in p.terms() {
        let t = term_mod(m, q, value, Some(x))?;
        let slot = &mut out[m.degree(x) as usize];
        *slot = add_mod(*slot, t);
    }
    trim(&mut out);
    Some(out)
}

/// The term `q m` modulo the prime, its atoms replaced by `value` (but for `skip`, left out);
/// `None` when the denominator vanishes there.
pub(in crate::cas) fn term_mod(
    m: &Mono,
    q: &Q,
    value: &dyn Fn(AtomId) -> u64,
    skip: Option<AtomId>,
) -> Option<u64> {
    let mut t = q_mod(q)?;
    for &(y, e) in m.factors() {
        if Some(y) != skip {
            t = mul_mod(t, pow_mod(value(y), u64::from(e)));
        }
    }
    Some(t)
}

/// `a^2 - p b^2` modulo the prime: the image of the norm `(A + r B)(A - r B)`, `r = sqrt(p)`,
/// from the images of `A` and `B` (no square root of `p` modulo the prime is needed).
pub(in crate::cas) fn norm_image(a: &[u64], b: &[u64], p: u64) -> Vec<u64> {
    let square = |f: &[u64]| {
        let mut out = vec![0u64; (2 * f.len()).saturating_sub(1)];
        for (i, &x) in f.iter().enumerate() {
            for (j, &y) in f.iter().enumerate() {
                out[i + j] = add_mod(out[i + j], mul_mod(x, y));
            }
        }
        out
    };
    let (mut out, b2) = (square(a), square(b));
    if out.len() < b2.len() {
        out.resize(b2.len(), 0);
    }
    let p = p % MODULUS;
    for (slot, y) in out.iter_mut().zip(b2) {
        *slot = sub_mod(*slot, mul_mod(p, y));
    }
    trim(&mut out);
    out
}

pub(in crate::cas) fn trim(a: &mut Vec<u64>) {
    while a.last() == Some(&0) {
        a.pop();
    }
}

/// `a mod b` (`b` not zero).
fn rem(a: Vec<u64>, b: &[u64]) -> Vec<u64> {
    reduce(a, b, None)
}

/// `a / b` for `b` dividing `a`.
pub(in crate::cas) fn quotient(a: Vec<u64>, b: &[u64]) -> Vec<u64> {
    div_rem(a, b).0
}

/// `(a div b, a mod b)` (`b` not zero).
pub(in crate::cas) fn div_rem(a: Vec<u64>, b: &[u64]) -> (Vec<u64>, Vec<u64>) {
    let mut q = vec![0u64; (a.len() + 1).saturating_sub(b.len())];
    let r = reduce(a, b, Some(&mut q));
    trim(&mut q);
    (q, r)
}

/// `a mod b`, each quotient coefficient written into `quotient` when given (as long as
/// `a` less `b` plus one).
fn reduce(mut a: Vec<u64>, b: &[u64], mut quotient: Option<&mut Vec<u64>>) -> Vec<u64> {
    trim(&mut a);
    let inv_lead = inv_mod(b[b.len() - 1]);
    while a.len() >= b.len() && !a.is_empty() {
        let shift = a.len() - b.len();
        let f = mul_mod(a[a.len() - 1], inv_lead);
        if let Some(q) = quotient.as_deref_mut() {
            q[shift] = f;
        }
        for (k, bk) in b.iter().enumerate() {
            a[k + shift] = sub_mod(a[k + shift], mul_mod(f, *bk));
        }
        trim(&mut a);
    }
    a
}

/// The monic gcd (Euclid).
pub(in crate::cas) fn gcd(mut a: Vec<u64>, mut b: Vec<u64>) -> Vec<u64> {
    while !b.is_empty() {
        let r = rem(a, &b);
        a = b;
        b = r;
    }
    monic(a)
}

fn monic(a: Vec<u64>) -> Vec<u64> {
    match a.last() {
        Some(&lead) => {
            let inv = inv_mod(lead);
            a.into_iter().map(|c| mul_mod(c, inv)).collect()
        }
        None => a,
    }
}

/// The degree of the gcd of two univariate polynomials modulo the prime.
pub(in crate::cas) fn gcd_degree_mod(a: Vec<u64>, b: Vec<u64>) -> usize {
    gcd(a, b).len().saturating_sub(1)
}

/// `a * b` modulo the prime.
pub(in crate::cas) fn mul(a: &[u64], b: &[u64]) -> Vec<u64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![0u64; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] = add_mod(out[i + j], mul_mod(x, y));
        }
    }
    trim(&mut out);
    out
}

fn mul_rem(a: &[u64], b: &[u64], f: &[u64]) -> Vec<u64> {
    rem(mul(a, b), f)
}

/// `h^MODULUS mod f`.
fn pow_prime_rem(h: &[u64], f: &[u64]) -> Vec<u64> {
    pow_rem(h, MODULUS, f)
}

fn derivative(a: &[u64]) -> Vec<u64> {
    let mut out: Vec<u64> = a
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, &c)| mul_mod(c, k as u64 % MODULUS))
        .collect();
    trim(&mut out);
    out
}

/// The degrees of the irreducible factors of a square-free `f` of degree at least one, or
/// `None` when `f` is not square-free modulo the prime.
pub(in crate::cas) fn factor_degrees(f: &[u64]) -> Option<Vec<usize>> {
    let parts = distinct_degree(f)?;
    Some(
        parts
            .iter()
            .flat_map(|(g, d)| std::iter::repeat_n(*d, (g.len() - 1) / d))
            .collect(),
    )
}

/// The monic irreducible factors of a square-free `f` of degree at least one: distinct-degree
/// factorization, then Cantor and Zassenhaus's equal-degree splitting with a fixed sequence of
/// trial polynomials (deterministic). `None` when `f` is not square-free modulo the prime.
pub(in crate::cas) fn factor_mod(f: &[u64]) -> Option<Vec<Vec<u64>>> {
    let mut out = Vec::new();
    for (g, d) in distinct_degree(f)? {
        split_equal_degree(g, d, &mut out);
    }
    Some(out)
}

/// `(product of the irreducible factors of degree d, d)` for each degree that occurs.
fn distinct_degree(f: &[u64]) -> Option<Vec<(Vec<u64>, usize)>> {
    let mut f = monic(f.to_vec());
    if f.len() < 2 || gcd(f.clone(), derivative(&f)).len() != 1 {
        return None;
    }
    let mut out = Vec::new();
    let mut h = vec![0u64, 1];
    let mut d = 1;
    while 2 * d < f.len() {
        h = pow_prime_rem(&h, &f);
        let mut hx = h.clone();
        hx.resize(hx.len().max(2), 0);
        hx[1] = sub_mod(hx[1], 1);
        trim(&mut hx);
        let g = gcd(f.clone(), hx);
        if g.len() > 1 {
            f = quotient(f, &g);
            h = rem(h, &f);
            out.push((g, d));
        }
        d += 1;
    }
    if f.len() > 1 {
        let d = f.len() - 1;
        out.push((f, d));
    }
    Some(out)
}

/// Splits a monic product of distinct irreducibles of degree `d` into them.
fn split_equal_degree(f: Vec<u64>, d: usize, out: &mut Vec<Vec<u64>>) {
    let mut todo = vec![f];
    let mut seed: u64 = 0x853C_49E6_748F_EA9B;
    while let Some(f) = todo.pop() {
        if f.len() - 1 == d {
            out.push(f);
            continue;
        }
        loop {
            // a trial polynomial of degree below deg f
            let a: Vec<u64> = (0..f.len() - 1)
                .map(|_| {
                    seed = seed
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    (seed >> 3) % MODULUS
                })
                .collect();
            let mut a = a;
            trim(&mut a);
            if a.len() < 2 {
                continue;
            }
            // a^((p^d - 1) / 2) = (a^(1 + p + ... + p^(d-1)))^((p - 1) / 2)
            let mut frob = a.clone();
            let mut norm = a.clone();
            for _ in 1..d {
                frob = pow_prime_rem(&frob, &f);
                norm = mul_rem(&norm, &frob, &f);
            }
            let mut b = pow_rem(&norm, (MODULUS - 1) / 2, &f);
            if b.is_empty() {
                b.push(0);
            }
            b[0] = sub_mod(b[0], 1);
            trim(&mut b);
            let g = gcd(f.clone(), b);
            if g.len() > 1 && g.len() < f.len() {
                let rest = quotient(f.clone(), &g);
                todo.push(g);
                todo.push(monic(rest));
                break;
            }
        }
    }
}

fn pow_rem(h: &[u64], mut e: u64, f: &[u64]) -> Vec<u64> {
    let mut acc = vec![1u64];
    let mut base = rem(h.to_vec(), f);
    while e > 0 {
        if e & 1 == 1 {
            acc = mul_rem(&acc, &base, f);
        }
        base = mul_rem(&base, &base, f);
        e >>= 1;
    }
    acc
}

/// A polynomial with integer coefficients modulo the prime.
pub(in crate::cas) fn reduce_integers(f: &[num_bigint::BigInt]) -> Vec<u64> {
    use num_bigint::BigInt;
    let m = BigInt::from(MODULUS);
    let mut out: Vec<u64> = f
        .iter()
        .map(|n| u64::try_from(((n % &m) + &m) % &m).unwrap_or(0))
        .collect();
    trim(&mut out);
    out
}

/// `c * product(factors)` modulo the prime, each coefficient lifted to `(-p/2, p/2]`.
pub(in crate::cas) fn lifted_product(c: u64, factors: &[&Vec<u64>]) -> Vec<i64> {
    let mut acc = vec![c % MODULUS];
    for f in factors {
        let mut out = vec![0u64; acc.len() + f.len() - 1];
        for (i, &x) in acc.iter().enumerate() {
            for (j, &y) in f.iter().enumerate() {
                out[i + j] = add_mod(out[i + j], mul_mod(x, y));
            }
        }
        acc = out;
    }
    acc.into_iter()
        .map(|v| {
            if v > MODULUS / 2 {
                -((MODULUS - v) as i64)
            } else {
                v as i64
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The folded arithmetic agrees with 128-bit remainders on residues at the edges.
    #[test]
    fn folded_arithmetic_matches_remainders() {
        let p = u128::from(MODULUS);
        let edges = [0, 1, 2, 3, 1 << 60, (1 << 61) - 3, MODULUS - 2, MODULUS - 1];
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let randoms = (0..64).map(|_| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % MODULUS
        });
        let values: Vec<u64> = edges.into_iter().chain(randoms).collect();
        for &a in &values {
            for &b in &values {
                let (a128, b128) = (u128::from(a), u128::from(b));
                assert_eq!(u128::from(mul_mod(a, b)), a128 * b128 % p, "{a} * {b}");
                assert_eq!(u128::from(add_mod(a, b)), (a128 + b128) % p, "{a} + {b}");
                assert_eq!(
                    u128::from(sub_mod(a, b)),
                    (a128 + p - b128) % p,
                    "{a} - {b}"
                );
            }
            // the Euclidean inverse is Fermat's
            assert_eq!(inv_mod(a), pow_mod(a, MODULUS - 2), "1 / {a}");
            if a != 0 {
                assert_eq!(mul_mod(a, inv_mod(a)), 1, "{a} / {a}");
            }
        }
    }

    /// The residue of a rational: `q_mod(n / d) * d = n` modulo the prime, for machine-word
    /// and big parts, negative numerators and a denominator that is a multiple of the prime.
    #[test]
    fn residues_of_rationals() {
        use num_bigint::BigInt;
        let m = BigInt::from(MODULUS);
        let residue = |n: &BigInt| -> u64 { u64::try_from(((n % &m) + &m) % &m).unwrap() };
        let big: BigInt = BigInt::from(i64::MAX) * BigInt::from(1_000_003) + BigInt::from(17);
        let cases = [
            (BigInt::from(0), BigInt::from(1)),
            (BigInt::from(-7), BigInt::from(1)),
            (BigInt::from(i64::MIN), BigInt::from(3)),
            (BigInt::from(2159), BigInt::from(5000)),
            (BigInt::from(-1), BigInt::from(i64::MAX)),
            (big.clone(), BigInt::from(9)),
            (BigInt::from(5), big.clone()),
            (-big, BigInt::from(2)),
        ];
        for (n, d) in cases {
            let q = Q::new(n.clone(), d.clone());
            let r = q_mod(&q).unwrap();
            let (qn, qd) = (residue(&q.numer()), residue(&q.denom()));
            assert_eq!(mul_mod(r, qd), qn, "{q}");
        }
        assert_eq!(q_mod(&Q::new(BigInt::from(1), BigInt::from(MODULUS))), None);
        assert_eq!(
            q_mod(&Q::new(
                BigInt::from(MODULUS) * 2 + 1,
                BigInt::from(MODULUS)
            )),
            None
        );
    }

    #[test]
    fn degrees_of_known_factorizations() {
        // (x - 1)(x - 2)(x^2 + 1) has two linear factors modulo 2^61 - 1 (-1 is not a square
        // modulo a prime 3 mod 4, so x^2 + 1 stays whole)
        let m = MODULUS;
        let f = vec![2, m - 3, 3, m - 3, 1];
        let mut d = factor_degrees(&f).unwrap();
        d.sort_unstable();
        assert_eq!(d, vec![1, 1, 2]);
        // x^2 is not square-free
        assert_eq!(factor_degrees(&[0, 0, 1]), None);
        // x^3 - 2: 2^61 - 1 = 1 mod 3, so the cube roots of 2 may or may not exist; the
        // degrees always add up to 3
        let d = factor_degrees(&[m - 2, 0, 0, 1]).unwrap();
        assert_eq!(d.iter().sum::<usize>(), 3);
    }

    #[test]
    fn modular_factors_multiply_back() {
        let m = MODULUS;
        // (x - 1)(x - 2)(x - 3)(x + 5)(x^2 + 1)
        let linear = |r: u64| vec![(m - r) % m, 1];
        let mut f = vec![1u64];
        for g in [
            linear(1),
            linear(2),
            linear(3),
            linear(m - 5),
            vec![1, 0, 1],
        ] {
            let mut out = vec![0u64; f.len() + g.len() - 1];
            for (i, &x) in f.iter().enumerate() {
                for (j, &y) in g.iter().enumerate() {
                    out[i + j] = add_mod(out[i + j], mul_mod(x, y));
                }
            }
            f = out;
        }
        let factors = factor_mod(&f).unwrap();
        let mut degrees: Vec<usize> = factors.iter().map(|g| g.len() - 1).collect();
        degrees.sort_unstable();
        assert_eq!(degrees, vec![1, 1, 1, 1, 2]);
        let refs: Vec<&Vec<u64>> = factors.iter().collect();
        let back = lifted_product(1, &refs);
        let expect: Vec<i64> = f
            .iter()
            .map(|&v| {
                if v > m / 2 {
                    -((m - v) as i64)
                } else {
                    v as i64
                }
            })
            .collect();
        assert_eq!(back, expect);
    }
}
