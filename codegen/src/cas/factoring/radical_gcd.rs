//! The monic gcd in one variable over `K = Q(sqrt(p_1), ..., sqrt(p_k))` modulo primes, where
//! Euclid's algorithm over `K` itself lets its remainders' rational coefficients grow at every
//! step.
//!
//! Modulo a prime `P` where every `p_j` is a square (roots `rho_j`), each choice of signs
//! `sigma` is a homomorphism `K -> F_P` (`sqrt(p_j) -> sigma_j rho_j`), and it takes the monic
//! gcd `G` of `a` and `b` to the monic gcd of their images, at all but finitely many primes.
//! A coefficient of `G` is `sum_S c_S prod_(j in S) sqrt(p_j)` over the sets `S` of radicals;
//! its images under the `2^k` sign choices are a Walsh-Hadamard transform of the
//! `c_S prod rho_j`, so one prime gives every `c_S` modulo `P`. The primes' images are combined
//! by the Chinese remainder theorem and read as rationals (rational reconstruction); the caller
//! checks the candidate by exact division, so a wrong one is never returned as the gcd.

use crate::cas::core::atom::{AtomId, Reduction};
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::factoring::modular::trim;
use crate::cas::limits;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

/// Primes tried before giving up (each adds about 62 bits to the modulus).
const MAX_PRIMES: usize = 48;

/// The most radicals handled (`2^k` images a prime).
const MAX_RADICALS: usize = 6;

/// `a b mod p`.
fn mul(a: u64, b: u64, p: u64) -> u64 {
    ((u128::from(a) * u128::from(b)) % u128::from(p)) as u64
}

fn pow(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1u64;
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, a, p);
        }
        a = mul(a, a, p);
        e >>= 1;
    }
    r
}

fn inv(a: u64, p: u64) -> u64 {
    pow(a, p - 2, p)
}

/// Whether `n` (odd, above 3) is prime: Miller-Rabin with the bases that decide every `u64`.
fn is_prime(n: u64) -> bool {
    let (mut d, mut s) = (n - 1, 0);
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37]
        .iter()
        .all(|&a| {
            let mut x = pow(a % n, d, n);
            if a % n == 0 || x == 1 || x == n - 1 {
                return true;
            }
            for _ in 1..s {
                x = mul(x, x, n);
                if x == n - 1 {
                    return true;
                }
            }
            false
        })
}

/// Work counted for one primality test (about as long as this many term products).
const PRIMALITY_WORK: u64 = 8;

/// The primes below `2^62`, descending, that are `3 mod 4` (so `sqrt(a) = a^((P+1)/4)`) and
/// make every radicand a square, each with the radicands' roots; they end with the budget
/// (about `2^k` primes are tested for each one kept, `k` the number of radicands).
fn primes(radicands: &[u64]) -> impl Iterator<Item = (u64, Vec<u64>)> + '_ {
    let mut n = (1u64 << 62) - 1; // 3 mod 4
    std::iter::from_fn(move || {
        while n > 1 << 40 {
            let p = n;
            n -= 4;
            if !limits::spend(PRIMALITY_WORK) {
                return None;
            }
            if !is_prime(p) {
                continue;
            }
            let roots: Option<Vec<u64>> = radicands
                .iter()
                .map(|&r| {
                    let a = r % p;
                    let root = pow(a, (p + 1) / 4, p);
                    (a != 0 && mul(root, root, p) == a).then_some(root)
                })
                .collect();
            if let Some(roots) = roots {
                return Some((p, roots));
            }
        }
        None
    })
}

fn q_mod(q: &Q, p: u64) -> Option<u64> {
    let m = BigInt::from(p);
    let reduce = |n: &BigInt| u64::try_from(n.mod_floor(&m)).unwrap_or(0);
    let d = reduce(&q.denom());
    (d != 0).then(|| mul(reduce(&q.numer()), inv(d, p), p))
}

/// The image of `f` (in `x` and the radicals only) under the signs `signs` (bit `j` set: the
/// root of radical `j` negated); `None` where a denominator vanishes.
fn image(
    f: &Poly,
    x: AtomId,
    radicals: &[AtomId],
    roots: &[u64],
    signs: usize,
    p: u64,
) -> Option<Vec<u64>> {
    let mut out = vec![0u64; f.degree(x) as usize + 1];
    for (m, q) in f.terms() {
        let mut t = q_mod(q, p)?;
        for &(y, _) in m.factors() {
            if y == x {
                continue;
            }
            let j = radicals.iter().position(|&r| r == y)?;
            let root = if signs >> j & 1 == 1 {
                p - roots[j]
            } else {
                roots[j]
            };
            t = mul(t, root, p);
        }
        let slot = &mut out[m.degree(x) as usize];
        *slot = (*slot + t) % p;
    }
    trim(&mut out);
    Some(out)
}

/// The monic gcd of `a` and `b` in `F_p[x]` (coefficients ascending).
fn gcd_mod(mut a: Vec<u64>, mut b: Vec<u64>, p: u64) -> Vec<u64> {
    while !b.is_empty() {
        let lead = inv(b[b.len() - 1], p);
        while a.len() >= b.len() {
            let c = mul(a[a.len() - 1], lead, p);
            let shift = a.len() - b.len();
            for (i, &bi) in b.iter().enumerate() {
                let v = &mut a[shift + i];
                *v = (*v + p - mul(c, bi, p)) % p;
            }
            trim(&mut a);
        }
        std::mem::swap(&mut a, &mut b);
    }
    if let Some(&l) = a.last() {
        let l = inv(l, p);
        for v in &mut a {
            *v = mul(*v, l, p);
        }
    }
    a
}

/// The rational `n / d` with `n ≡ d u (mod m)` and `|n|, d` below `sqrt(m / 2)`, if any.
fn rational(u: &BigInt, m: &BigInt) -> Option<Q> {
    let bound = (m / 2u32).sqrt();
    let (mut r0, mut r1) = (m.clone(), u.mod_floor(m));
    let (mut t0, mut t1) = (BigInt::zero(), BigInt::one());
    while r1 > bound {
        let q = &r0 / &r1;
        (r0, r1) = (r1.clone(), &r0 - &q * &r1);
        (t0, t1) = (t1.clone(), &t0 - &q * &t1);
    }
    if t1.is_zero() || t1.abs() > bound {
        return None;
    }
    Some(Q::new(r1, t1))
}

/// The monic gcd of `a` and `b` (in `x` and the `radicals` only) over `K`, as a candidate the
/// caller checks by division; `None` when the primes or the budget run out first.
pub(in crate::cas) fn monic_gcd(
    a: &Poly,
    b: &Poly,
    x: AtomId,
    radicals: &[AtomId],
) -> Option<Poly> {
    let k = radicals.len();
    if k == 0 || k > MAX_RADICALS {
        return None;
    }
    let radicands: Vec<u64> = radicals
        .iter()
        .map(|r| match r.reduction() {
            Reduction::Radical(p) => Some(p),
            _ => None,
        })
        .collect::<Option<_>>()?;
    let only_x_and_radicals = |f: &Poly| f.atoms().iter().all(|y| *y == x || radicals.contains(y));
    if !only_x_and_radicals(a) || !only_x_and_radicals(b) {
        return None;
    }
    let embeddings = 1usize << k;
    // per coefficient of the gcd and set of radicals: the residue so far
    let mut residues: Vec<Vec<BigInt>> = Vec::new();
    let mut modulus = BigInt::one();
    let mut degree = usize::MAX;
    let mut previous: Option<Poly> = None;
    // a prime's images: every term mapped, and Euclid on dense vectors of the degrees' length
    // (about 64 products modulo the prime to a unit)
    let (da, db) = (u64::from(a.degree(x)) + 1, u64::from(b.degree(x)) + 1);
    let per_prime =
        ((a.len() + b.len()) as u64 + (da * db).div_ceil(64)).saturating_mul(embeddings as u64);
    for (p, roots) in primes(&radicands).take(MAX_PRIMES) {
        if !limits::spend(per_prime) {
            return None;
        }
        let mut images = Vec::with_capacity(embeddings);
        for signs in 0..embeddings {
            let (Some(ia), Some(ib)) = (
                image(a, x, radicals, &roots, signs, p),
                image(b, x, radicals, &roots, signs, p),
            ) else {
                break;
            };
            // a leading coefficient that vanishes here: an unlucky prime
            if ia.len() as u64 != da || ib.len() as u64 != db {
                break;
            }
            images.push(gcd_mod(ia, ib, p));
        }
        if images.len() != embeddings {
            continue;
        }
        let d = images[0].len();
        if images.iter().any(|g| g.len() != d) || d > degree {
            continue; // unlucky: a larger gcd than the gcd's image
        }
        if d < degree {
            degree = d;
            residues = vec![vec![BigInt::zero(); embeddings]; d];
            modulus = BigInt::one();
            previous = None;
        }
        if d <= 1 {
            return Some(Poly::one());
        }
        let coordinates = coordinates(&images, &roots, p);
        // the Chinese remainder theorem with the primes before
        combine(&mut residues, &mut modulus, &coordinates, p);
        // the rationals they stand for, once stable over one more prime
        let Some(candidate) = candidate(&residues, &modulus, x, radicals) else {
            continue;
        };
        if previous.as_ref() == Some(&candidate) {
            return Some(candidate);
        }
        previous = Some(candidate);
    }
    None
}

/// The coordinates `c_S` of each coefficient of the gcd modulo `p` over the products of the
/// radicals, from its images under every choice of the roots' signs (`images[signs]`): the
/// inverse Hadamard transform, the signed sum over the sign choices over `2^k` and over the
/// product of `S`'s roots.
fn coordinates(images: &[Vec<u64>], roots: &[u64], p: u64) -> Vec<Vec<u64>> {
    let d = images.first().map_or(0, Vec::len);
    let (embeddings, k) = (images.len(), roots.len());
    let transform_scale = inv(embeddings as u64, p);
    let set_scales: Vec<u64> = (0..embeddings)
        .map(|set| {
            let roots_product = (0..k)
                .filter(|j| set >> j & 1 == 1)
                .fold(1u64, |acc, j| mul(acc, roots[j], p));
            mul(transform_scale, inv(roots_product, p), p)
        })
        .collect();
    let mut coordinates = vec![vec![0u64; embeddings]; d];
    for (i, coordinate) in coordinates.iter_mut().enumerate() {
        for (set, c) in coordinate.iter_mut().enumerate() {
            let mut sum = 0u64;
            for (signs, g) in images.iter().enumerate() {
                let negative = (set & signs).count_ones() % 2 == 1;
                sum = if negative {
                    (sum + p - g[i]) % p
                } else {
                    (sum + g[i]) % p
                };
            }
            *c = mul(sum, set_scales[set], p);
        }
    }
    coordinates
}

/// The residues modulo `modulus` extended by the coordinates modulo `p` (the Chinese
/// remainder theorem), `modulus` times `p` after.
fn combine(residues: &mut [Vec<BigInt>], modulus: &mut BigInt, coordinates: &[Vec<u64>], p: u64) {
    let pb = BigInt::from(p);
    let m_inv = BigInt::from(inv(u64::try_from(modulus.mod_floor(&pb)).unwrap_or(0), p));
    for (row, coordinate) in residues.iter_mut().zip(coordinates) {
        for (r, &c) in row.iter_mut().zip(coordinate) {
            let delta = (BigInt::from(c) - &*r).mod_floor(&pb) * &m_inv % &pb;
            *r += &*modulus * delta;
        }
    }
    *modulus *= &pb;
}

/// The polynomial in `x` and the radicals the residues stand for, by rational
/// reconstruction; `None` while some coefficient is not read yet.
fn candidate(
    residues: &[Vec<BigInt>],
    modulus: &BigInt,
    x: AtomId,
    radicals: &[AtomId],
) -> Option<Poly> {
    let mut terms = Vec::new();
    let mut readable = true;
    'coefficients: for (i, row) in residues.iter().enumerate() {
        for (set, r) in row.iter().enumerate() {
            if r.is_zero() {
                continue;
            }
            let Some(q) = rational(r, modulus) else {
                readable = false;
                break 'coefficients;
            };
            let mut m = Mono::atom(x, i as u32);
            for (j, &radical) in radicals.iter().enumerate() {
                if set >> j & 1 == 1 {
                    m = m.mul(&Mono::atom(radical, 1));
                }
            }
            terms.push((m, q));
        }
    }
    if !readable {
        return None;
    }
    Some(Poly::from_terms(terms))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::core::atom::Atom;
    use crate::cas::core::symbol::Symbol;

    #[test]
    fn the_gcd_over_three_radicals_comes_back_from_its_images() {
        let x = AtomId::of(Atom::Sym(Symbol::constant("x")));
        let r: Vec<AtomId> = [2, 3, 5]
            .iter()
            .map(|&p| AtomId::of(Atom::Radical(p)))
            .collect();
        let (px, r2, r3, r5) = (
            Poly::atom(x),
            Poly::atom(r[0]),
            Poly::atom(r[1]),
            Poly::atom(r[2]),
        );
        let half = Q::new(1.into(), 2.into());
        // g = x^2 + (r2 - r3 r5 / 2) x + 3 r5 - 7, times two cofactors without common factor
        let g = px
            .mul(&px)
            .add(&px.mul(&r2.sub(&r3.mul(&r5).scale(&half))))
            .add(&r5.scale(&Q::from_i64(3)))
            .sub(&Poly::constant(Q::from_i64(7)));
        let a = g.mul(&px.add(&r3));
        let b = g.mul(&px.mul(&px).sub(&r2.scale(&Q::from_i64(5))));
        assert_eq!(monic_gcd(&a, &b, x, &r), Some(g));
        // coprime: the gcd is one
        assert_eq!(
            monic_gcd(&px.add(&r3), &px.sub(&r3), x, &r),
            Some(Poly::one())
        );
    }

    #[test]
    fn a_sparse_input_of_high_degree_is_charged_by_its_degree() {
        let x = AtomId::of(Atom::Sym(Symbol::constant("x")));
        let r: Vec<AtomId> = [2, 3]
            .iter()
            .map(|&p| AtomId::of(Atom::Radical(p)))
            .collect();
        let power = |e: u32| Poly::from_terms([(Mono::atom(x, e), Q::from_i64(1))]);
        let a = power(4000).add(&Poly::atom(r[0]));
        let b = power(3999).add(&Poly::atom(r[1]));
        // two terms each, but Euclid on dense vectors of 4,000 entries: past this budget
        let out = limits::with_work_limit(100_000, || {
            Ok::<_, crate::cas::CasError>(monic_gcd(&a, &b, x, &r))
        });
        assert!(matches!(
            out,
            Err(crate::cas::CasError::TooLarge(_)) | Ok(None)
        ));
    }
}
