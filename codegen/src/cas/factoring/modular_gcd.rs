//! The gcd of two polynomials with integer coefficients by Brown's dense modular algorithm,
//! modulo the prime `2^61 - 1`: the last variable is evaluated at points, the gcds of the
//! images found the same way down to one variable (Euclid), and the gcd interpolated back,
//! its leading coefficient fixed by the gcd of the inputs' leading coefficients.
//!
//! The result is only a candidate until checked over the integers: it must divide both inputs
//! exactly, and its degree in the main variable must equal the degree of the gcd of one pair
//! of univariate images where the leading coefficients survive, which the true gcd's degree
//! cannot exceed. A candidate dividing both is a divisor of the gcd; with that degree, and
//! both inputs primitive in the main variable, it is the gcd. Remainder sequences swell on
//! small multivariate inputs (an 18-term product in five atoms ran past two million term
//! products); the images cost univariate gcds of small degree.

use crate::cas::core::atom::AtomId;
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Factors, Mono, Poly};
use crate::cas::factoring::modular::{
    add_mod, gcd as gcd_uni, gcd_degree_mod, image_mod, inv_mod, mul_mod, pow_mod, q_mod, quotient,
    sub_mod, trim, MODULUS,
};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::Signed;
use rustc_hash::FxHashMap;

/// A polynomial modulo the prime: `(exponent of each variable, coefficient)`, sorted by the
/// exponents in descending lexicographic order (variable 0 first), no zero coefficient.
type Mp = Vec<(Vec<u32>, u64)>;

/// Points tried per variable before giving up.
const MAX_POINTS: u64 = 256;

/// `gcd(a, b)` for `a`, `b` with integer coefficients and primitive in `x`, or `None` when
/// the algorithm gives up or its candidate fails the check (the caller then uses the
/// remainder sequences).
pub(in crate::cas) fn modular_gcd(a: &Poly, b: &Poly, x: AtomId) -> Option<Poly> {
    let integral = |p: &Poly| p.terms().iter().all(|(_, q)| q.is_integer());
    if a.is_zero() || b.is_zero() || !integral(a) || !integral(b) {
        return None;
    }
    let mut vars = vec![x];
    vars.extend(a.atoms().union(&b.atoms()).copied().filter(|&y| y != x));
    let exponents = |m: &Mono| -> Vec<u32> { vars.iter().map(|&v| m.degree(v)).collect() };
    let image = |p: &Poly| -> Option<Mp> {
        let mut terms = FxHashMap::default();
        for (m, q) in p.terms() {
            terms.insert(exponents(m), q_mod(q)?);
        }
        Some(sorted(terms))
    };
    let (ma, mb) = (image(a)?, image(b)?);
    if ma.is_empty() || mb.is_empty() {
        return None;
    }
    let h = gcd_mod(&ma, &mb, vars.len() - 1)?;
    // the leading coefficient (lexicographic, in this order of the variables) of the gcd
    // divides those of `a` and `b`, so scaled to their gcd `delta` the candidate is
    // `delta / lc(G)` times the gcd `G`: integers, recovered from their residues
    let lead = |p: &Poly| -> Option<BigInt> {
        let (_, q) = p
            .terms()
            .iter()
            .max_by(|s, t| exponents(&s.0).cmp(&exponents(&t.0)))?;
        Some(q.numer().abs())
    };
    let delta = lead(a)?.gcd(&lead(b)?);
    let scale = mul_mod(q_mod(&Q::from_integer(delta))?, inv_mod(h.first()?.1));
    let candidate = Poly::from_terms(h.iter().map(|(e, c)| {
        let v = mul_mod(*c, scale);
        let lifted = if v > MODULUS / 2 {
            i128::from(v) - i128::from(MODULUS)
        } else {
            i128::from(v)
        };
        let mut factors: Factors = vars
            .iter()
            .zip(e)
            .filter(|(_, &k)| k > 0)
            .map(|(&v, &k)| (v, k))
            .collect();
        factors.sort();
        (Mono(factors), Q::from_integer(BigInt::from(lifted)))
    }));
    let candidate = crate::cas::factoring::content::primitive(&candidate).1;
    if candidate.is_zero()
        || a.div_exact(&candidate).is_none()
        || b.div_exact(&candidate).is_none()
        || image_gcd_degree(a, b, x)? != candidate.degree(x) as usize
    {
        return None;
    }
    Some(candidate)
}

/// The degree in `x` of the gcd of univariate images of `a` and `b` at a point where both
/// leading coefficients in `x` survive: at least the degree of their gcd.
fn image_gcd_degree(a: &Poly, b: &Poly, x: AtomId) -> Option<usize> {
    for attempt in 0..3u64 {
        let value = |y: AtomId| -> u64 {
            let h = (u64::from(y.slot_number()) + 3).wrapping_mul(0xA076_1D64_78BD_642F)
                ^ (attempt.wrapping_mul(0xE703_7ED1_A0B4_28DB) + 5);
            h % MODULUS
        };
        let (ua, ub) = (image_mod(a, x, &value)?, image_mod(b, x, &value)?);
        if ua.len() as u32 == a.degree(x) + 1 && ub.len() as u32 == b.degree(x) + 1 {
            return Some(gcd_degree_mod(ua, ub));
        }
    }
    None
}

fn sorted(terms: FxHashMap<Vec<u32>, u64>) -> Mp {
    let mut v: Mp = terms.into_iter().filter(|(_, c)| *c != 0).collect();
    v.sort_unstable_by(|s, t| t.0.cmp(&s.0));
    v
}

/// `p` with variable `k` replaced by `alpha`.
fn evaluate(p: &Mp, k: usize, alpha: u64) -> Mp {
    let mut terms: FxHashMap<Vec<u32>, u64> = FxHashMap::default();
    for (e, c) in p {
        let mut rest = e.clone();
        let t = mul_mod(*c, pow_mod(alpha, u64::from(rest[k])));
        rest[k] = 0;
        let slot = terms.entry(rest).or_insert(0);
        *slot = add_mod(*slot, t);
    }
    sorted(terms)
}

/// `p` as a polynomial in the variables before `k` with coefficients univariate in variable
/// `k` (dense, degree 0 first), by descending monomial.
fn in_variable(p: &Mp, k: usize) -> Vec<(Vec<u32>, Vec<u64>)> {
    let mut groups: FxHashMap<Vec<u32>, Vec<u64>> = FxHashMap::default();
    for (e, c) in p {
        let mut rest = e.clone();
        let d = rest[k] as usize;
        rest[k] = 0;
        let g = groups.entry(rest).or_default();
        if g.len() <= d {
            g.resize(d + 1, 0);
        }
        g[d] = add_mod(g[d], *c);
    }
    let mut out: Vec<(Vec<u32>, Vec<u64>)> = groups.into_iter().collect();
    out.sort_unstable_by(|s, t| t.0.cmp(&s.0));
    out
}

fn from_groups(groups: &[(Vec<u32>, Vec<u64>)], k: usize) -> Mp {
    let mut terms = FxHashMap::default();
    for (rest, u) in groups {
        for (d, &c) in u.iter().enumerate() {
            if c != 0 {
                let mut e = rest.clone();
                e[k] = d as u32;
                terms.insert(e, c);
            }
        }
    }
    sorted(terms)
}

/// The content of `p` in variable `k` (monic, univariate) and `p` divided by it.
fn split_content(p: &Mp, k: usize) -> (Vec<u64>, Mp) {
    let groups = in_variable(p, k);
    let content = groups
        .iter()
        .fold(Vec::new(), |g, (_, u)| gcd_uni(g, u.clone()));
    if content.len() <= 1 {
        return (vec![1], p.clone());
    }
    let divided: Vec<(Vec<u32>, Vec<u64>)> = groups
        .into_iter()
        .map(|(rest, u)| (rest, quotient(u, &content)))
        .collect();
    (content, from_groups(&divided, k))
}

/// `p` times the univariate `u` in variable `k`.
fn times_univariate(p: &Mp, u: &[u64], k: usize) -> Mp {
    let mut terms: FxHashMap<Vec<u32>, u64> = FxHashMap::default();
    for (e, c) in p {
        for (d, &uc) in u.iter().enumerate() {
            if uc != 0 {
                let mut f = e.clone();
                f[k] += d as u32;
                let slot = terms.entry(f).or_insert(0);
                *slot = add_mod(*slot, mul_mod(*c, uc));
            }
        }
    }
    sorted(terms)
}

fn value_at(u: &[u64], alpha: u64) -> u64 {
    u.iter()
        .rev()
        .fold(0, |acc, &c| add_mod(mul_mod(acc, alpha), c))
}

fn degree_in(p: &Mp, k: usize) -> usize {
    p.iter().map(|(e, _)| e[k] as usize).max().unwrap_or(0)
}

/// The gcd of `a` and `b` (nonzero, in variables `0..=k`) modulo the prime, up to a
/// constant; `None` when the points run out or the work budget is spent.
fn gcd_mod(a: &Mp, b: &Mp, k: usize) -> Option<Mp> {
    // charged by the exponents handled: each term carries one per variable
    if !crate::cas::limits::spend(((a.len() + b.len()) * (k + 1)) as u64) {
        return None;
    }
    if k == 0 {
        let dense = |p: &Mp| {
            let mut u = vec![0u64; degree_in(p, 0) + 1];
            for (e, c) in p {
                u[e[0] as usize] = *c;
            }
            trim(&mut u);
            u
        };
        let g = gcd_uni(dense(a), dense(b));
        let n = a[0].0.len();
        return Some(from_groups(&[(vec![0; n], g)], 0));
    }
    let (ca, a) = split_content(a, k);
    let (cb, b) = split_content(b, k);
    let content = gcd_uni(ca, cb);
    let lead = |p: &Mp| in_variable(p, k).into_iter().next().map(|(_, u)| u);
    let (lead_a, lead_b) = (lead(&a)?, lead(&b)?);
    let gamma = gcd_uni(lead_a.clone(), lead_b.clone());
    let bound = (gamma.len() - 1) + degree_in(&a, k).min(degree_in(&b, k));
    // Newton interpolation of the images, each scaled to leading coefficient gamma(alpha)
    let mut h: Option<(Mp, Vec<u32>)> = None;
    let mut q: Vec<u64> = vec![1];
    let mut points = 0usize;
    for alpha in 1..=MAX_POINTS {
        // where a leading coefficient vanishes the image's degree drops: not a lucky point
        let g_alpha = value_at(&gamma, alpha);
        if g_alpha == 0 || value_at(&lead_a, alpha) == 0 || value_at(&lead_b, alpha) == 0 {
            continue;
        }
        let (ea, eb) = (evaluate(&a, k, alpha), evaluate(&b, k, alpha));
        if ea.is_empty() || eb.is_empty() {
            continue;
        }
        let g = gcd_mod(&ea, &eb, k - 1)?;
        let s = mul_mod(g_alpha, inv_mod(g.first()?.1));
        let g: Mp = g.into_iter().map(|(e, c)| (e, mul_mod(c, s))).collect();
        let monomial = g[0].0.clone();
        match &mut h {
            Some((_, known)) if monomial > *known => continue,
            Some((current, known)) if monomial == *known => {
                let at = evaluate(current, k, alpha);
                let mut diff: FxHashMap<Vec<u32>, u64> = g.into_iter().collect();
                for (e, c) in at {
                    let slot = diff.entry(e).or_insert(0);
                    *slot = sub_mod(*slot, c);
                }
                let diff = sorted(diff);
                if !diff.is_empty() {
                    let w = inv_mod(value_at(&q, alpha));
                    let scaled: Mp = diff.into_iter().map(|(e, c)| (e, mul_mod(c, w))).collect();
                    let step = times_univariate(&scaled, &q, k);
                    let mut sum: FxHashMap<Vec<u32>, u64> = current.drain(..).collect();
                    for (e, c) in step {
                        let slot = sum.entry(e).or_insert(0);
                        *slot = add_mod(*slot, c);
                    }
                    *current = sorted(sum);
                }
                points += 1;
            }
            // the first image, or one of lower degree: the earlier ones were unlucky
            _ => {
                h = Some((g, monomial));
                q = vec![1];
                points = 1;
            }
        }
        q = times_linear(&q, alpha);
        if points > bound {
            let (current, _) = h?;
            let (_, primitive) = split_content(&current, k);
            return Some(times_univariate(&primitive, &content, k));
        }
    }
    None
}

/// `u (y - alpha)`.
fn times_linear(u: &[u64], alpha: u64) -> Vec<u64> {
    let mut out = vec![0u64; u.len() + 1];
    for (d, &c) in u.iter().enumerate() {
        out[d + 1] = add_mod(out[d + 1], c);
        out[d] = sub_mod(out[d], mul_mod(c, alpha));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::{canonical, Symbol, SymbolTable};

    fn table(names: &[&str]) -> SymbolTable {
        let symbols: Vec<Symbol> = names.iter().map(|n| Symbol::constant(n)).collect();
        SymbolTable::with(&symbols)
    }

    fn poly(t: &SymbolTable, s: &str) -> Poly {
        canonical(&t.parse(s).unwrap()).unwrap()
    }

    /// The gcd of a product the remainder sequences could not finish within two million term
    /// products: `f^2 g` and its derivative share `f`.
    #[test]
    fn finds_the_gcd_the_remainder_sequences_ran_past() {
        let t = table(&["h1", "h2", "L4", "b2", "c1"]);
        let f = poly(&t, "-3 h1^2 h2^2 L4^2 - h1^2 h2^2 b2 c1 - 3 L4 b2^2 c1");
        let g = poly(&t, "-1 + 3 h1^2 c1^2 - 3 h2^2 L4^2 b2^2 c1");
        let p = f.pow(2).unwrap().mul_free(&g);
        let c1 = *poly(&t, "c1").atoms().iter().next().unwrap();
        let d = p.formal_derivative(c1);
        let found = modular_gcd(&p, &d, c1).expect("the modular gcd");
        let expected = crate::cas::factoring::content::primitive(&f).1;
        assert!(found == expected || found == expected.neg(), "{found:?}");
    }

    /// Coprime inputs give a constant; a gcd with a large coefficient is recovered.
    #[test]
    fn coprime_and_large_coefficients() {
        let t = table(&["x", "y", "z"]);
        let x = *poly(&t, "x").atoms().iter().next().unwrap();
        let a = poly(&t, "x^2 y + z + 1");
        let b = poly(&t, "x y z - 2");
        assert_eq!(modular_gcd(&a, &b, x).unwrap().degree(x), 0);
        let g = poly(&t, "123456789012 x y - 98765432109 z^2 + 7");
        let (u, v) = (poly(&t, "x + y z"), poly(&t, "x z - 3 y"));
        let found = modular_gcd(&g.mul_free(&u), &g.mul_free(&v), x).unwrap();
        assert!(found == g || found == g.neg());
    }
}
