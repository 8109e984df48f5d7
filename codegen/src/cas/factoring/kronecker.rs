//! Complete factoring over the rationals of a polynomial that no cheaper test splits or proves
//! irreducible. One variable `x` is kept; Kronecker's substitution `y_k -> y^(e_k)` (mixed
//! radix, so that distinct monomials of bounded degree stay distinct) maps the others to one
//! variable `y`; that image in `x` and `y` is factored by Hensel lifting (see
//! [`crate::cas::factoring::hensel`]); then products of the image's factors are mapped back and tried as exact
//! divisors, fewest first. Every factor of the input maps to a product of the image's
//! irreducible factors, so every factor is found. One variable alone is factored over the
//! integers by Zassenhaus's method: factors modulo the prime `2^61 - 1`, recombined, which the
//! prime's size makes exact while the factors' coefficients stay below its half (Mignotte's
//! bound); past that, the factors are first lifted to a power of the prime
//! ([`crate::cas::factoring::padic`]). Out of reach (`None`): an image of degree above [`MAX_IMAGE_DEGREE`] in
//! `y`, a content the substitution created, coefficients past `p^8 / 4`, or too many
//! combinations.

use crate::cas::core::atom::{Atom, AtomId};
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Factors, Mono, Poly};
use crate::cas::core::symbol::Symbol;
use crate::cas::factoring::content::primitive;
use crate::cas::factoring::hensel::{self, Bi, Uni};
use crate::cas::factoring::modular::{factor_mod, lifted_product, reduce_integers, MODULUS};
use num_bigint::BigInt;
use num_traits::{ToPrimitive, Zero};

/// The highest degree of the one-variable image tried.
pub(in crate::cas) const MAX_IMAGE_DEGREE: u32 = 96;

/// The most sub-products tried at either stage.
const MAX_COMBINATIONS: usize = 1 << 14;

/// The irreducible factors of `g` (primitive, square-free, content one in every variable), or
/// `None` when out of reach (see the module docs).
pub(in crate::cas) fn factor_complete(g: &Poly) -> Option<Vec<Poly>> {
    let mut vars: Vec<AtomId> = g.atoms().into_iter().collect();
    if vars.len() == 1 {
        return integer_factors(g, vars[0]);
    }
    vars.sort_by_key(|&x| (g.degree(x), x));
    for &x in vars.iter().take(3) {
        let others: Vec<AtomId> = vars.iter().copied().filter(|&v| v != x).collect();
        let mut weights = Vec::with_capacity(others.len());
        let mut radix: u64 = 1;
        for &v in &others {
            weights.push(radix);
            radix = radix.saturating_mul(u64::from(g.degree(v)) + 1);
        }
        if radix - 1 > u64::from(MAX_IMAGE_DEGREE) {
            continue;
        }
        let image = to_bi(g, x, &others, &weights);
        // the substitution may create a content in y (1 + t^2 and 1 + t^10 share 1 + t^2):
        // its factors are pieces too
        let content = content_in_x(&image);
        let Some(mut pieces) = bivariate_factors(&hensel::divide_rows(&image, &content)) else {
            continue;
        };
        if content.len() > 1 {
            let Some(parts) = univariate_factors(&content) else {
                continue;
            };
            pieces.extend(
                parts
                    .into_iter()
                    .map(|f| f.into_iter().map(|c| vec![c]).collect()),
            );
        }
        let decode = |p: &Bi| -> Poly {
            let mut terms = Vec::new();
            for (j, row) in p.iter().enumerate() {
                let mut factors = Factors::new();
                let mut e = j as u64;
                for (k, &v) in others.iter().enumerate() {
                    let base = weights.get(k + 1).map_or(u64::MAX, |w| w / weights[k]);
                    let digit = e % base;
                    e /= base;
                    if digit > 0 {
                        factors.push((v, digit as u32));
                    }
                }
                for (i, q) in row.iter().enumerate().filter(|(_, q)| !q.is_zero()) {
                    let mut f = factors.clone();
                    if i > 0 {
                        f.push((x, i as u32));
                    }
                    f.sort_unstable();
                    terms.push((Mono(f), q.clone()));
                }
            }
            Poly::from_terms(terms)
        };
        return recombine(g, &pieces, |subset| {
            let product = subset
                .iter()
                .skip(1)
                .fold(subset[0].clone(), |acc, f| hensel::product(&acc, f));
            decode(&product)
        });
    }
    None
}

/// The factors of `whole` among the products of `pieces` (each used at most once), fewest
/// first, tried as exact divisors; what is left is the last factor.
fn recombine<T>(whole: &Poly, pieces: &[T], product: impl Fn(&[&T]) -> Poly) -> Option<Vec<Poly>> {
    let mut left: Vec<usize> = (0..pieces.len()).collect();
    let mut rest = whole.clone();
    let mut out = Vec::new();
    let mut size = 1;
    let mut tried = 0usize;
    while 2 * size <= left.len() {
        tried = tried.saturating_add(binomial(left.len(), size));
        if tried > MAX_COMBINATIONS {
            return None;
        }
        let found = subsets(left.len(), size).into_iter().find_map(|subset| {
            let chosen: Vec<&T> = subset.iter().map(|&k| &pieces[left[k]]).collect();
            let candidate = primitive(&product(&chosen)).1;
            if candidate.is_constant() {
                return None;
            }
            rest.div_exact(&candidate).map(|q| (subset, candidate, q))
        });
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

/// `g` as a polynomial in `x` and `y`, each of `others` replaced by `y^weight`.
fn to_bi(g: &Poly, x: AtomId, others: &[AtomId], weights: &[u64]) -> Bi {
    let mut out: Bi = Vec::new();
    for (m, q) in g.terms() {
        let j: u64 = others
            .iter()
            .zip(weights)
            .map(|(&v, w)| u64::from(m.degree(v)) * w)
            .sum();
        *hensel::slot(&mut out, m.degree(x) as usize, j as usize) += q;
    }
    out
}

/// The gcd of the coefficients in `x` (polynomials in `y`), monic.
fn content_in_x(p: &Bi) -> Uni {
    let n = p.iter().map(Vec::len).max().unwrap_or(0);
    let mut g: Uni = Vec::new();
    for i in 0..n {
        g = hensel::gcd(&g, &hensel::column(p, i));
        if g.len() == 1 {
            break;
        }
    }
    g
}

/// The irreducible factors over the rationals of a polynomial in one variable, each as often
/// as it divides (square-free parts first, then each over the integers).
fn univariate_factors(u: &Uni) -> Option<Vec<Uni>> {
    let t = AtomId::of(Atom::Sym(Symbol::constant("hensel·y")));
    let poly = Poly::from_terms(
        u.iter()
            .enumerate()
            .filter(|(_, q)| !q.is_zero())
            .map(|(i, q)| (Mono::atom(t, i as u32), q.clone())),
    );
    let mut out = Vec::new();
    for (f, e) in crate::cas::factoring::factor::factor(&poly).ok()?.factors {
        for g in integer_factors(&f, t)? {
            let coefficients: Uni = g
                .coefficients_in(t)
                .iter()
                .map(|c| c.as_constant().unwrap_or_else(Q::zero))
                .collect();
            for _ in 0..e {
                out.push(coefficients.clone());
            }
        }
    }
    Some(out)
}

/// The irreducible factors of `p` (content one in `x`) in `x` and `y`, or `None` when no point
/// of the first few keeps its image square-free with its degree, or the image's factors are out
/// of reach.
fn bivariate_factors(p: &Bi) -> Option<Vec<Bi>> {
    let (xa, ya) = (
        AtomId::of(Atom::Sym(Symbol::constant("hensel·x"))),
        AtomId::of(Atom::Sym(Symbol::constant("hensel·y"))),
    );
    let to_poly = |b: &Bi| -> Poly {
        Poly::from_terms(b.iter().enumerate().flat_map(|(j, row)| {
            row.iter()
                .enumerate()
                .filter(|(_, q)| !q.is_zero())
                .map(move |(i, q)| {
                    let mut f = Factors::new();
                    if i > 0 {
                        f.push((xa, i as u32));
                    }
                    if j > 0 {
                        f.push((ya, j as u32));
                    }
                    f.sort_unstable();
                    (Mono(f), q.clone())
                })
        }))
    };
    let from_poly = |q: &Poly| -> Bi {
        let mut out: Bi = Vec::new();
        for (m, c) in q.terms() {
            *hensel::slot(&mut out, m.degree(xa) as usize, m.degree(ya) as usize) += c;
        }
        out
    };
    let n = p.iter().map(Vec::len).max().unwrap_or(0).saturating_sub(1);
    for a in [0i64, 1, -1, 2, -2, 3, -3, 5, -5, 7] {
        let a = Q::from_integer(a.into());
        let h = hensel::shift(p, &a);
        let lead = hensel::leading(&h);
        let image = h.first().cloned().unwrap_or_default();
        if lead.first().is_none_or(Q::is_zero) || image.len() != n + 1 {
            continue;
        }
        if hensel::gcd(&image, &hensel::derivative(&image)).len() != 1 {
            continue;
        }
        // the image's factors over the integers, monic
        let image_poly = Poly::from_terms(
            image
                .iter()
                .enumerate()
                .filter(|(_, q)| !q.is_zero())
                .map(|(i, q)| (Mono::atom(xa, i as u32), q.clone())),
        );
        let factors = integer_factors(&image_poly, xa)?;
        if factors.len() == 1 {
            return Some(vec![p.clone()]);
        }
        let w: Vec<Uni> = factors
            .iter()
            .map(|f| hensel::make_monic(&from_poly(f).swap_remove(0)))
            .collect();
        let d = hensel::y_degree(&h) + lead.len() + 1;
        let lifted = hensel::lift(&hensel::monic(&h, d), &w, d)?;
        let whole = to_poly(&h);
        let found = recombine(&whole, &lifted, |subset| {
            let c = hensel::candidate(&lead, subset, d);
            let c = to_poly(&c);
            let content = crate::cas::factoring::factor::content_in(&c, xa);
            c.div_exact(&content).unwrap_or(c)
        })?;
        let minus_a = -a;
        return Some(
            found
                .iter()
                .map(|f| hensel::shift(&from_poly(f), &minus_a))
                .collect(),
        );
    }
    None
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
    if bound.is_nan() || bound.is_infinite() {
        return None;
    }
    let modular = factor_mod(&reduce_integers(&coefficients))?;
    let from_coefficients = |c: Vec<BigInt>| {
        Poly::from_terms(
            c.into_iter()
                .enumerate()
                .filter(|(_, c)| !c.is_zero())
                .map(|(k, c)| (Mono::atom(y, k as u32), Q::from_integer(c))),
        )
    };
    if modular.len() > MAX_ZASSENHAUS_PIECES {
        return lattice_factors(&s, &coefficients, &modular, bound, &from_coefficients);
    }
    // a factor A times lc(s) / lc(A) is lc(s) times a product of the monic modular factors,
    // its coefficients within the bound: the product lifted to (-p/2, p/2] is that exactly
    if bound < (MODULUS / 4) as f64 {
        let lead = *reduce_integers(&coefficients[n..]).first()?;
        return recombine(&s, &modular, |chosen| {
            from_coefficients(
                lifted_product(lead, chosen)
                    .into_iter()
                    .map(BigInt::from)
                    .collect(),
            )
        });
    }
    // past it, the factors lifted to a power p^k with p^k / 4 above the bound: p^k is above
    // 2^(61 k - 1)
    let bits = bound.log2().ceil() + 2.0;
    let k = ((bits + 1.0) / 61.0).floor() as u32 + 1;
    if k > MAX_LIFT {
        return None;
    }
    let (modulus, lifted) = crate::cas::factoring::padic::lift(&coefficients, &modular, k)?;
    // lc(s) s(0) is a multiple of a divisor's candidate constant term, lc(s) A(0) / lc(A):
    // one product of constants rules most sub-products out before their polynomial product
    let test = &coefficients[n] * &coefficients[0];
    recombine(&s, &lifted, |chosen| {
        let constant =
            crate::cas::factoring::padic::lifted_constant(&coefficients[n], chosen, &modulus);
        let divides = if constant.is_zero() {
            test.is_zero()
        } else {
            (&test % &constant).is_zero()
        };
        if !divides {
            return Poly::zero();
        }
        from_coefficients(crate::cas::factoring::padic::lifted_product(
            &coefficients[n],
            chosen,
            &modulus,
        ))
    })
}

/// The highest power of the prime the factors modulo it are lifted to (about 2^490).
const MAX_LIFT: u32 = 8;

/// The most modular factors recombined by trying sub-products; more go to the lattice.
const MAX_ZASSENHAUS_PIECES: usize = 10;

/// The highest power of the prime lifted to for the lattice's power sums (about 2^975).
const MAX_LATTICE_LIFT: u32 = 16;

/// The power sums the lattice's precision is chosen for.
const LATTICE_POWERS: usize = 4;

/// [`integer_factors`] by lattice recombination ([`crate::cas::factoring::van_hoeij`]) of the `modular`
/// factors, lifted far enough for Mignotte's `bound` and the first power sums.
fn lattice_factors(
    s: &Poly,
    coefficients: &[BigInt],
    modular: &[Vec<u64>],
    bound: f64,
    from_coefficients: &dyn Fn(Vec<BigInt>) -> Poly,
) -> Option<Vec<Poly>> {
    let n = coefficients.len() - 1;
    let powers = LATTICE_POWERS.min(n);
    let bits = (bound.log2().ceil() as u64 + 2).max(
        crate::cas::factoring::van_hoeij::precision_bits(coefficients, modular.len(), powers),
    );
    let k = (bits + 1).div_ceil(61) as u32 + 1;
    if k > MAX_LATTICE_LIFT {
        return None;
    }
    let (modulus, lifted) = crate::cas::factoring::padic::lift(coefficients, modular, k)?;
    let lead = &coefficients[n];
    crate::cas::factoring::van_hoeij::recombine(coefficients, &lifted, &modulus, |parts| {
        let mut rest = s.clone();
        let mut out = Vec::with_capacity(parts.len());
        for part in &parts[..parts.len() - 1] {
            let chosen: Vec<&Vec<BigInt>> = part.iter().map(|&i| &lifted[i]).collect();
            let candidate = primitive(&from_coefficients(
                crate::cas::factoring::padic::lifted_product(lead, &chosen, &modulus),
            ))
            .1;
            rest = rest.div_exact(&candidate)?;
            out.push(candidate);
        }
        out.push(primitive(&rest).1);
        Some(out)
    })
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
pub(in crate::cas) fn split_quadratic(g: &Poly) -> Option<Option<(Poly, Poly)>> {
    let x = g.atoms().into_iter().find(|&x| g.degree(x) == 2)?;
    let c = g.coefficients_in(x);
    let four = Q::from_integer(4.into());
    let discriminant = c[1].mul_free(&c[1]).sub(&c[2].mul_free(&c[0]).scale(&four));
    let Some(root) = square_root(&discriminant) else {
        return Some(None);
    };
    let two_a = c[2].scale(&Q::from_integer(2.into()));
    let linear = Poly::from_coefficients(x, &[c[1].sub(&root), two_a]);
    let content = crate::cas::factoring::factor::content_in(&linear, x);
    let f = primitive(&linear.div_exact(&content)?).1;
    let h = primitive(&g.div_exact(&f)?).1;
    Some(Some((f, h)))
}

/// The exact square root of `d` (free ring), if it has one, with a positive leading term.
/// Each step fixes the leading term of `d - root^2`; the terms come in decreasing order, and
/// none of a root squares below the least monomial of `d` (that one is the least term of the
/// root, squared) or has more than half the degree of `d` in an atom, which ends the search.
pub(in crate::cas) fn square_root(d: &Poly) -> Option<Poly> {
    if d.is_zero() {
        return Some(Poly::zero());
    }
    let lead_root = |(m, q): &(Mono, Q)| -> Option<(Mono, Q)> {
        if q.numer().sign() == num_bigint::Sign::Minus {
            return None;
        }
        let (n, k) = (q.numer().sqrt(), q.denom().sqrt());
        if &n * &n != q.numer() || &k * &k != q.denom() {
            return None;
        }
        let factors = m
            .factors()
            .iter()
            .map(|&(a, e)| (e % 2 == 0).then_some((a, e / 2)))
            .collect::<Option<Factors>>()?;
        Some((Mono(factors), Q::new(n, k)))
    };
    let first = lead_root(d.lex_leading()?)?;
    let mut root = Poly::term(first.0.clone(), first.1.clone());
    let twice_first = Poly::term(first.0, first.1 * Q::from_integer(2.into()));
    let least = d
        .terms()
        .iter()
        .map(|(m, _)| m)
        .min_by(|a, b| a.lex_cmp(b))?;
    loop {
        let rest = d.sub(&root.mul_free(&root));
        let Some(lead) = rest.lex_leading() else {
            return Some(root);
        };
        let next = Poly::term(lead.0.clone(), lead.1.clone()).div_exact(&twice_first)?;
        let (m, _) = next.lex_leading()?;
        let outside = m.factors().iter().any(|&(a, e)| 2 * e > d.degree(a))
            || m.mul(m).lex_cmp(least) == std::cmp::Ordering::Less;
        if outside || crate::cas::limits::exhausted() {
            return None;
        }
        root = root.add(&next);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `P(x + sqrt(a)) P(x - sqrt(a))` for `P` with integer coefficients (ascending).
    fn norm_shifted(p: &[BigInt], a: i64) -> Vec<BigInt> {
        // P(x + y) = A(x) + y B(x) with y^2 = a: the even and the odd powers of y
        let n = p.len();
        let (mut even, mut odd) = (vec![BigInt::zero(); n], vec![BigInt::zero(); n]);
        for (i, c) in p.iter().enumerate() {
            let mut binomial = BigInt::from(1);
            for j in 0..=i {
                // the term c binom(i, j) x^(i-j) y^j
                let term = c * &binomial * num_traits::pow(BigInt::from(a), j / 2);
                if j % 2 == 0 {
                    even[i - j] += term;
                } else {
                    odd[i - j] += term;
                }
                binomial = binomial * (i - j) / (j + 1);
            }
        }
        let square = |u: &[BigInt]| {
            let mut out = vec![BigInt::zero(); 2 * n - 1];
            for (i, x) in u.iter().enumerate() {
                for (j, y) in u.iter().enumerate() {
                    out[i + j] += x * y;
                }
            }
            out
        };
        let (e, o) = (square(&even), square(&odd));
        let mut out: Vec<BigInt> = e.iter().zip(&o).map(|(x, y)| x - y * a).collect();
        while out.last().is_some_and(Zero::is_zero) {
            out.pop();
        }
        out
    }

    /// The Swinnerton-Dyer polynomial of the square roots of `radicals`, shifted by `c`:
    /// irreducible, and modulo every prime a product of factors of degree at most two.
    fn swinnerton_dyer(radicals: &[i64], c: i64) -> Vec<BigInt> {
        radicals
            .iter()
            .fold(vec![BigInt::from(c), BigInt::from(1)], |p, &a| {
                norm_shifted(&p, a)
            })
    }

    fn poly(y: AtomId, c: &[BigInt]) -> Poly {
        Poly::from_terms(
            c.iter()
                .enumerate()
                .map(|(k, c)| (Mono::atom(y, k as u32), Q::from_integer(c.clone()))),
        )
    }

    #[test]
    fn many_modular_factors_recombine_by_the_lattice() {
        let y = AtomId::of(Atom::Sym(Symbol::constant("y")));
        let (a, b) = (
            poly(y, &swinnerton_dyer(&[2, 3, 5, 7], 0)),
            poly(y, &swinnerton_dyer(&[2, 3, 5, 7], 1)),
        );
        let product = a.mul(&b);
        let modular = factor_mod(&reduce_integers(
            &product
                .coefficients_in(y)
                .iter()
                .map(|c| c.as_constant().expect("rational").numer().clone())
                .collect::<Vec<_>>(),
        ))
        .expect("square-free modulo the prime");
        assert!(
            modular.len() > MAX_ZASSENHAUS_PIECES,
            "{} modular factors: too few for the lattice",
            modular.len()
        );
        let factors = integer_factors(&product, y).expect("within reach");
        assert_eq!(factors.len(), 2, "{factors:?}");
        for f in &factors {
            assert!(*f == a || *f == b, "{f:?} is neither factor");
        }
        // irreducible, of degree 32, with sixteen or more modular factors: proved whole
        let whole = poly(y, &swinnerton_dyer(&[2, 3, 5, 7, 11], 0));
        assert_eq!(integer_factors(&whole, y), Some(vec![whole.clone()]));
    }
}
