//! Complete factoring over the rationals of a polynomial that no cheaper test splits or proves
//! irreducible: Kronecker's substitution `x_j -> y^(e_j)` (mixed radix, so that distinct
//! monomials of bounded degree stay distinct) maps it to one variable; that image is factored
//! over the integers by Zassenhaus's method (square-free parts, factors modulo the prime
//! `2^61 - 1`, and recombination of those factors, which the prime's size makes exact while
//! the factors' coefficients stay below its half by Mignotte's bound); then sub-products of the
//! image's factors are mapped back and tried as exact divisors. Every factor of the input maps
//! to a product of the image's irreducible factors, so trying them all, fewest first, finds
//! every factor. Out of reach (`None`): a substitution of degree above
//! [`MAX_IMAGE_DEGREE`], coefficients too large for the prime, or too many combinations.

use super::atom::{Atom, AtomId};
use super::factor::{factor, primitive};
use super::modular::{factor_mod, lifted_product, reduce_integers, MODULUS};
use super::number::Q;
use super::poly::{Mono, Poly};
use super::symbol::Symbol;
use num_bigint::BigInt;
use num_traits::{ToPrimitive, Zero};

/// The highest degree of the one-variable image tried.
pub(super) const MAX_IMAGE_DEGREE: u32 = 48;

/// The most sub-products tried at either stage.
const MAX_COMBINATIONS: usize = 1 << 14;

/// The irreducible factors of `g` (primitive, square-free, content one in every variable), or
/// `None` when out of reach (see the module docs).
pub(super) fn factor_complete(g: &Poly) -> Option<Vec<Poly>> {
    let vars: Vec<AtomId> = g.atoms().into_iter().collect();
    let mut weights = Vec::with_capacity(vars.len());
    let mut radix: u64 = 1;
    for &x in &vars {
        weights.push(radix);
        radix = radix.checked_mul(u64::from(g.degree(x)) + 1)?;
    }
    if radix - 1 > u64::from(MAX_IMAGE_DEGREE) {
        return None;
    }
    let y = AtomId::of(Atom::Sym(Symbol::constant("kronecker·y")));
    if vars.contains(&y) {
        return None;
    }
    let image = Poly::from_terms(g.terms().iter().map(|(m, q)| {
        let e: u64 = vars
            .iter()
            .zip(&weights)
            .map(|(&x, w)| u64::from(m.degree(x)) * w)
            .sum();
        (Mono::atom(y, e as u32), q.clone())
    }));
    // the image's irreducible factors over the integers, with multiplicities
    let mut pieces: Vec<(Poly, u32)> = Vec::new();
    for (s, e) in factor(&image).ok()?.factors {
        if s.degree(y) == 1 {
            pieces.push((s, e));
            continue;
        }
        for f in integer_factors(&s, y)? {
            pieces.push((f, e));
        }
    }
    // sub-products of the pieces, fewest first, tried as divisors of what is left of `g`
    let decode = |p: &Poly| -> Poly {
        Poly::from_terms(p.terms().iter().map(|(m, q)| {
            let mut e = u64::from(m.degree(y));
            let mut factors = Vec::with_capacity(vars.len());
            for (k, &x) in vars.iter().enumerate() {
                let base = weights.get(k + 1).map_or(u64::MAX, |w| w / weights[k]);
                let digit = e % base;
                e /= base;
                if digit > 0 {
                    factors.push((x, digit as u32));
                }
            }
            (Mono(factors), q.clone())
        }))
    };
    let mut left: Vec<u32> = pieces.iter().map(|(_, e)| *e).collect();
    let combinations: usize = left
        .iter()
        .try_fold(1usize, |acc, &e| acc.checked_mul(e as usize + 1))?;
    if combinations > MAX_COMBINATIONS {
        return None;
    }
    let mut rest = g.clone();
    let mut out = Vec::new();
    let mut size = 1;
    while size < left.iter().sum::<u32>() {
        let found = sub_multisets(&left, size).into_iter().find_map(|counts| {
            let mut product = Poly::one();
            for (k, &c) in counts.iter().enumerate() {
                for _ in 0..c {
                    product = product.mul_free(&pieces[k].0);
                }
            }
            let candidate = primitive(&decode(&product)).1;
            if candidate.is_constant() {
                return None;
            }
            rest.div_exact(&candidate).map(|q| (counts, candidate, q))
        });
        match found {
            Some((counts, candidate, q)) => {
                for (l, c) in left.iter_mut().zip(&counts) {
                    *l -= c;
                }
                out.push(candidate);
                rest = q;
            }
            None => size += 1,
        }
    }
    let rest = primitive(&rest).1;
    if !rest.is_constant() {
        out.push(rest);
    }
    Some(out)
}

/// Every way to take `size` pieces from `left[k]` copies of each piece.
fn sub_multisets(left: &[u32], size: u32) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    let mut counts = vec![0u32; left.len()];
    fn walk(k: usize, need: u32, left: &[u32], counts: &mut Vec<u32>, out: &mut Vec<Vec<u32>>) {
        if k == left.len() {
            if need == 0 {
                out.push(counts.clone());
            }
            return;
        }
        for c in 0..=left[k].min(need) {
            counts[k] = c;
            walk(k + 1, need - c, left, counts, out);
        }
        counts[k] = 0;
    }
    walk(0, size, left, &mut counts, &mut out);
    out
}

/// The irreducible factors over the integers of a square-free, primitive `s` in `y` alone.
fn integer_factors(s: &Poly, y: AtomId) -> Option<Vec<Poly>> {
    let s = primitive(s).1;
    let coefficients: Vec<BigInt> = s
        .coefficients_in(y)
        .iter()
        .map(|c| {
            let q = c.as_constant().unwrap_or_else(Q::zero);
            q.is_integer().then(|| q.numer().clone())
        })
        .collect::<Option<_>>()?;
    let n = coefficients.len() - 1;
    // Mignotte: a factor's coefficients, times the leading coefficient, below p / 4
    let norm = coefficients
        .iter()
        .map(|c| c.to_f64().unwrap_or(f64::INFINITY).powi(2))
        .sum::<f64>()
        .sqrt();
    let lead = coefficients[n].to_f64().unwrap_or(f64::INFINITY).abs();
    let bound = lead * 2f64.powi(n as i32) * norm;
    if bound.is_nan() || bound >= (MODULUS / 4) as f64 {
        return None;
    }
    let modular = factor_mod(&reduce_integers(&coefficients))?;
    let mut left: Vec<usize> = (0..modular.len()).collect();
    let mut rest = s;
    let mut out = Vec::new();
    let mut size = 1;
    let mut tried = 0usize;
    while 2 * size <= left.len() {
        let lead = rest.coefficients_in(y).last()?.as_constant()?;
        let lead = u64::try_from(
            ((lead.numer() % BigInt::from(MODULUS)) + BigInt::from(MODULUS))
                % BigInt::from(MODULUS),
        )
        .ok()?;
        tried += binomial(left.len(), size);
        if tried > MAX_COMBINATIONS {
            return None;
        }
        let mut found = None;
        for subset in subsets(left.len(), size) {
            let chosen: Vec<&Vec<u64>> = subset.iter().map(|&k| &modular[left[k]]).collect();
            let lifted = lifted_product(lead, &chosen);
            let candidate = primitive(&Poly::from_terms(
                lifted
                    .iter()
                    .enumerate()
                    .filter(|&(_, &c)| c != 0)
                    .map(|(k, &c)| (Mono::atom(y, k as u32), Q::from_integer(c.into()))),
            ))
            .1;
            if let Some(q) = rest.div_exact(&candidate) {
                found = Some((subset, candidate, q));
                break;
            }
        }
        match found {
            Some((subset, candidate, q)) => {
                for &k in subset.iter().rev() {
                    left.remove(k);
                }
                out.push(candidate);
                rest = q;
            }
            None => size += 1,
        }
    }
    let rest = primitive(&rest).1;
    if !rest.is_constant() {
        out.push(rest);
    }
    Some(out)
}

/// The subsets of `0..n` of `size` elements, each in increasing order.
fn subsets(n: usize, size: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut current = Vec::with_capacity(size);
    fn walk(
        start: usize,
        n: usize,
        size: usize,
        current: &mut Vec<usize>,
        out: &mut Vec<Vec<usize>>,
    ) {
        if current.len() == size {
            out.push(current.clone());
            return;
        }
        for k in start..n {
            current.push(k);
            walk(k + 1, n, size, current, out);
            current.pop();
        }
    }
    walk(0, n, size, &mut current, &mut out);
    out
}

/// `n choose k`, saturating.
fn binomial(n: usize, k: usize) -> usize {
    (0..k).fold(1usize, |acc, i| acc.saturating_mul(n - i) / (i + 1))
}

/// A polynomial of degree two in some variable `x` (content one in `x`): `Some(None)` when it
/// is irreducible, `Some(Some((f, g)))` with `f`, `g` linear in `x` when it splits, `None`
/// when no variable has degree two. `A x^2 + B x + C` splits exactly when `B^2 - 4AC` is the
/// square of a polynomial `S` (the coefficient ring is a unique factorization domain), into the
/// primitive parts of `2A x + B -+ S`.
pub(super) fn split_quadratic(g: &Poly) -> Option<Option<(Poly, Poly)>> {
    let x = g.atoms().into_iter().find(|&x| g.degree(x) == 2)?;
    let c = g.coefficients_in(x);
    let four = Q::from_integer(4.into());
    let discriminant = c[1].mul_free(&c[1]).sub(&c[2].mul_free(&c[0]).scale(&four));
    let Some(root) = square_root(&discriminant) else {
        return Some(None);
    };
    let two_a = c[2].scale(&Q::from_integer(2.into()));
    let linear = Poly::from_coefficients(x, &[c[1].sub(&root), two_a]);
    let content = super::factor::content_in(&linear, x);
    let f = primitive(&linear.div_exact(&content)?).1;
    let h = primitive(&g.div_exact(&f)?).1;
    Some(Some((f, h)))
}

/// The exact square root of `d` (free ring), if it has one, with a positive leading term.
fn square_root(d: &Poly) -> Option<Poly> {
    if d.is_zero() {
        return Some(Poly::zero());
    }
    let lead_root = |(m, q): &(Mono, Q)| -> Option<(Mono, Q)> {
        if q.numer().sign() == num_bigint::Sign::Minus {
            return None;
        }
        let (n, k) = (q.numer().sqrt(), q.denom().sqrt());
        if &(&n * &n) != q.numer() || &(&k * &k) != q.denom() {
            return None;
        }
        let factors = m
            .factors()
            .iter()
            .map(|&(a, e)| (e % 2 == 0).then_some((a, e / 2)))
            .collect::<Option<Vec<_>>>()?;
        Some((Mono(factors), Q::new(n, k)))
    };
    let first = lead_root(d.lex_leading()?)?;
    let mut root = Poly::term(first.0.clone(), first.1.clone());
    let twice_first = Poly::term(first.0, first.1 * Q::from_integer(2.into()));
    // each step fixes the leading term of d - root^2: a root has at most as many terms as d
    for _ in 0..=d.len() {
        let rest = d.sub(&root.mul_free(&root));
        let Some(lead) = rest.lex_leading() else {
            return Some(root);
        };
        let next = Poly::term(lead.0.clone(), lead.1.clone()).div_exact(&twice_first)?;
        root = root.add(&next);
    }
    None
}
