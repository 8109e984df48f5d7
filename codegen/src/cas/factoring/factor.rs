//! Factoring in the free polynomial ring over Q: numeric content, monomial content,
//! multivariate GCD (primitive remainder sequences) and square-free decomposition (Yun).
//!
//! A canonical polynomial has `sin` and radical atoms of degree at most one per term, and so
//! has every factor of it in the free ring, so the factors are canonical too and their reduced
//! product is the input. [`factor`] checks that product before it returns.

use crate::cas::core::atom::{AtomId, DisplayKey};
use crate::cas::core::expr::Expr;
use crate::cas::core::number::Q;
use crate::cas::core::poly::Poly;
use crate::cas::factoring::content::{divide_mono, monomial_content, primitive, primitive_fast};
use crate::cas::factoring::modular::{
    add_mod, gcd_degree_mod, inv_mod, mul_mod, pow_mod, term_mod, trim, MODULUS,
};
use crate::cas::CasError;
use num_traits::{One, Zero};

/// `unit * product(factor^multiplicity)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Factorization {
    /// The constant factor (rational).
    pub unit: Q,
    /// Primitive factors with integer coefficients and positive leading term, in display order.
    pub factors: Vec<(Poly, u32)>,
    /// Whether every factor is proved irreducible in the ring of trigonometric polynomials
    /// over the rationals extended by the input's radicals, or is a unit of that field (see
    /// [`crate::cas::factor_trig`]); the free-ring [`factor`] does not try.
    pub proved: bool,
}

impl Factorization {
    /// The reduced product, equal to the factored polynomial.
    pub fn product(&self) -> Poly {
        let mut acc = Poly::constant(self.unit.clone());
        for (f, e) in &self.factors {
            for _ in 0..*e {
                acc = acc.mul(f);
            }
        }
        acc
    }

    /// The product in the free ring (no reduction): equal to the input of [`factor`].
    pub fn product_free(&self) -> Poly {
        let mut acc = Poly::constant(self.unit.clone());
        for (f, e) in &self.factors {
            for _ in 0..*e {
                acc = acc.mul_free(f);
            }
        }
        acc
    }

    /// The factorization as an expression: `unit * f1^e1 * ...`, each factor as a plain sum.
    pub fn to_expr(&self) -> Expr {
        let mut parts = vec![Expr::num(self.unit.clone())];
        for (f, e) in &self.factors {
            parts.push(f.to_expr().pow(*e as i64));
        }
        Expr::mul_all(parts)
    }

    /// True when `f` (up to a constant) is one of the factors.
    pub fn contains(&self, f: &Poly) -> bool {
        let (_, f) = primitive(f);
        self.factors.iter().any(|(g, _)| *g == f)
    }
}

/// Factors `p`; see the module docs.
pub fn factor(p: &Poly) -> Result<Factorization, CasError> {
    crate::cas::limits::with_work_limit(FACTOR_WORK, || factor_within(p))
}

/// Work one `factor` call may spend (within any enclosing limit): factoring either completes
/// within it or is refused with `TooLarge`, never left partial.
pub const FACTOR_WORK: u64 = 2_000_000;

pub(in crate::cas) fn factor_within(p: &Poly) -> Result<Factorization, CasError> {
    if p.is_zero() {
        return Ok(Factorization {
            unit: Q::zero(),
            factors: Vec::new(),
            proved: true,
        });
    }
    let mc = monomial_content(p);
    let rest = divide_mono(p, &mc);
    let mut factors: Vec<(Poly, u32)> = mc
        .factors()
        .iter()
        .map(|&(a, e)| (Poly::atom(a), e))
        .collect();
    for (f, e) in square_free(&primitive_fast(&rest).1)? {
        factors.push((primitive(&f).1, e));
    }
    checked(p, factors, false, false)
}

/// The factorization of `p` with these factors (merged, constants dropped, in display order),
/// its unit the ratio of one coefficient, checked: the product (reduced when `reduced`, else
/// in the free ring) equals `p`.
pub(in crate::cas) fn checked(
    p: &Poly,
    factors: Vec<(Poly, u32)>,
    proved: bool,
    reduced: bool,
) -> Result<Factorization, CasError> {
    let mut merged: Vec<(Poly, u32)> = Vec::new();
    for (f, e) in factors {
        if f.is_constant() {
            continue;
        }
        match merged.iter_mut().find(|(g, _)| *g == f) {
            Some(slot) => slot.1 += e,
            None => merged.push((f, e)),
        }
    }
    sort_for_display(&mut merged);
    let mut out = Factorization {
        unit: Q::one(),
        factors: merged,
        proved,
    };
    let product = |f: &Factorization| {
        if reduced {
            f.product()
        } else {
            f.product_free()
        }
    };
    // p = unit * product, so the unit is the ratio of any one coefficient.
    let (pm, pq) = &p.terms()[0];
    let monic = product(&out);
    out.unit = monic
        .terms()
        .iter()
        .find(|(m, _)| m == pm)
        .map_or(Q::zero(), |(_, fq)| pq / fq);
    if crate::cas::limits::exhausted() {
        return Err(CasError::TooLarge("factoring exceeds its budget".into()));
    }
    if monic.scale(&out.unit) != *p {
        return Err(CasError::Unsupported(format!(
            "factorization check failed for {}",
            p.to_expr()
        )));
    }
    Ok(out)
}

/// Radicals first, then factors by their first atom in display order, then by their text:
/// the text is printed only for factors whose first atoms tie.
pub(in crate::cas) fn sort_for_display(factors: &mut [(Poly, u32)]) {
    if factors.len() < 2 {
        return;
    }
    let first = |f: &Poly| {
        f.atoms()
            .into_iter()
            .map(AtomId::display_key)
            .min()
            .unwrap_or_default()
    };
    let mut keyed: Vec<(DisplayKey, Option<String>, (Poly, u32))> = factors
        .iter_mut()
        .map(|f| (first(&f.0), None, std::mem::take(f)))
        .collect();
    let tied: Vec<bool> = (0..keyed.len())
        .map(|i| (0..keyed.len()).any(|j| j != i && keyed[j].0 == keyed[i].0))
        .collect();
    for (k, tie) in keyed.iter_mut().zip(tied) {
        if tie {
            k.1 = Some(crate::cas::core::print::text(&k.2 .0.to_expr()));
        }
    }
    keyed.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
    for (slot, (_, _, f)) in factors.iter_mut().zip(keyed) {
        *slot = f;
    }
}

/// The greatest common divisor in the free ring, primitive, with the sign that prints fewer
/// minus signs.
pub fn gcd(a: &Poly, b: &Poly) -> Result<Poly, CasError> {
    crate::cas::limits::with_work_limit(FACTOR_WORK, || Ok(primitive(&gcd_fast(a, b)?).1))
}

/// Charges `n` term products to the enclosing work budget; false once it is spent (the
/// remainder sequences then stop, and the enclosing `with_work_limit` reports `TooLarge`).
fn charge(n: usize) -> bool {
    crate::cas::limits::spend(n as u64)
}

/// Work the remainder sequences get before the heuristic gcd is tried.
const QUICK_GCD_WORK: u64 = 20_000;

/// Work the heuristic gcd gets before the remainder sequences and the modular gcd.
const HEURISTIC_GCD_WORK: u64 = 100_000;

/// The gcd up to a constant factor (sign normalized by the internal term order), or
/// [`CasError::TooLarge`] when its remainder sequences exceed the work limit.
fn gcd_fast(a: &Poly, b: &Poly) -> Result<Poly, CasError> {
    if a.is_zero() {
        return Ok(primitive_fast(b).1);
    }
    if b.is_zero() {
        return Ok(primitive_fast(a).1);
    }
    let (ma, mb) = (monomial_content(a), monomial_content(b));
    let (a, b) = (divide_mono(a, &ma), divide_mono(b, &mb));
    // remainder sequences first, within a small budget: fastest where they do not swell; where
    // they do (many atoms), the heuristic, and if it gives up the remainder sequences again
    // with the modular gcd tried first past degree one
    let quick = crate::cas::limits::with_work_limit(QUICK_GCD_WORK, || {
        Ok::<_, CasError>(gcd_rec(&a, &b, false))
    });
    let g = match quick {
        Ok(g) => g,
        Err(_) => {
            // within a budget of its own: where its numbers grow it gives up, and the
            // remainder sequences (with the modular gcd) get the rest
            let heuristic = crate::cas::limits::with_work_limit(HEURISTIC_GCD_WORK, || {
                Ok::<_, CasError>(crate::cas::factoring::heuristic_gcd::heuristic_gcd(
                    &primitive_fast(&a).1,
                    &primitive_fast(&b).1,
                ))
            });
            match heuristic {
                Ok(Some(g)) => g,
                _ => gcd_rec(&a, &b, true),
            }
        }
    };
    if crate::cas::limits::exhausted() {
        return Err(CasError::TooLarge(format!(
            "the gcd of a {}-term and a {}-term polynomial exceeds the work budget",
            a.len(),
            b.len()
        )));
    }
    Ok(primitive_fast(&g.mul_mono(&ma.gcd(&mb))).1)
}

fn gcd_rec(a: &Poly, b: &Poly, modular: bool) -> Poly {
    if a.is_constant() || b.is_constant() || !charge(1) {
        return Poly::one();
    }
    // a term's divisors are terms: the gcd is the monomial contents' (often so for the
    // coefficients a content is taken of)
    if a.len() == 1 || b.len() == 1 {
        let g = monomial_content(a).gcd(&monomial_content(b));
        return Poly::term(g, Q::one());
    }
    // The variables the gcd can involve: present in both, and not ruled out by a
    // univariate image.
    let (aa, ba) = (a.atoms(), b.atoms());
    let shared: Vec<AtomId> = aa.intersection(&ba).copied().collect();
    let candidates: Vec<AtomId> = shared
        .iter()
        .zip(coprime_in_each(a, b, &shared))
        .filter(|(_, coprime)| !coprime)
        .map(|(&x, _)| x)
        .collect();
    // Prefer the variable of lowest degree: the shortest remainder sequence.
    let Some(x) = candidates
        .iter()
        .copied()
        .min_by_key(|&x| (a.degree(x) + b.degree(x), x))
    else {
        return Poly::one();
    };
    // Variables of only one side cannot occur in the gcd: take contents in them first.
    if let Some(&y) = aa.symmetric_difference(&ba).next() {
        return if a.degree(y) > 0 {
            gcd_rec(&content_with(a, y, modular), b, modular)
        } else {
            gcd_rec(a, &content_with(b, y, modular), modular)
        };
    }
    let (ca, cb) = (content_with(a, x, modular), content_with(b, x, modular));
    let pa = a.div_exact(&ca).unwrap_or_else(|| a.clone());
    let pb = b.div_exact(&cb).unwrap_or_else(|| b.clone());
    let c = gcd_rec(&ca, &cb, modular);
    // past degree one the remainder sequences can swell; the modular gcd's images do not
    let g = if modular && pa.degree(x).min(pb.degree(x)) >= 2 && pa.len().min(pb.len()) >= 2 {
        crate::cas::factoring::modular_gcd::modular_gcd(&pa, &pb, x)
    } else {
        None
    };
    let g = g.unwrap_or_else(|| prs(pa, pb, x));
    primitive_fast(&c.mul_free(&g)).1
}

/// For each atom `x` of `xs`, a proof that `gcd(a, b)` does not involve `x`: at a point for
/// the other atoms where both leading coefficients in `x` survive (modulo a prime), the
/// univariate images have a constant gcd modulo that prime. Reduction modulo a prime can only
/// raise the degree of a gcd, so `true` is a proof; `false` means "not proven", never "shares
/// a factor".
///
/// Each term is evaluated at the point once, for all of `xs`: the image in `x` takes the
/// term's value divided by `x`'s part.
fn coprime_in_each(a: &Poly, b: &Poly, xs: &[AtomId]) -> Vec<bool> {
    let mut proved = vec![false; xs.len()];
    let mut decided = vec![false; xs.len()];
    for attempt in 0..3u64 {
        let value = |y: AtomId| -> u64 {
            // A deterministic spread of values per atom and attempt.
            let h = (u64::from(y.slot_number()) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ (attempt.wrapping_mul(0xD1B5_4A32_D192_ED03) + 17);
            h % MODULUS
        };
        let (Some(va), Some(vb)) = (term_values(a, &value), term_values(b, &value)) else {
            return proved;
        };
        for (k, &x) in xs.iter().enumerate() {
            if decided[k] {
                continue;
            }
            let vx = value(x);
            if vx == 0 {
                continue; // the term's value cannot be divided by x's part here
            }
            let inverse = inv_mod(vx);
            let image = |p: &Poly, values: &[u64]| {
                let mut out = vec![0u64; p.degree(x) as usize + 1];
                for ((m, _), &v) in p.terms().iter().zip(values) {
                    let e = m.degree(x);
                    let slot = &mut out[e as usize];
                    *slot = add_mod(*slot, mul_mod(v, pow_mod(inverse, u64::from(e))));
                }
                trim(&mut out);
                out
            };
            let (ua, ub) = (image(a, &va), image(b, &vb));
            if ua.len() as u32 != a.degree(x) + 1 || ub.len() as u32 != b.degree(x) + 1 {
                continue; // a leading coefficient vanished at this point
            }
            decided[k] = true;
            proved[k] = gcd_degree_mod(ua, ub) == 0;
        }
        if decided.iter().all(|&d| d) {
            break;
        }
    }
    proved
}

/// Each term of `p` at the point modulo the prime (`None` where a denominator vanishes).
fn term_values(p: &Poly, value: &dyn Fn(AtomId) -> u64) -> Option<Vec<u64>> {
    p.terms()
        .iter()
        .map(|(m, q)| term_mod(m, q, value, None))
        .collect()
}

/// The gcd of the coefficients of `p` as a polynomial in `x`.
pub(in crate::cas) fn content_in(p: &Poly, x: AtomId) -> Poly {
    content_with(p, x, false)
}

/// [`content_in`], its gcds with the modular gcd when `modular`.
fn content_with(p: &Poly, x: AtomId, modular: bool) -> Poly {
    let mut g = Poly::zero();
    for c in p.coefficients_in(x).into_iter().filter(|c| !c.is_zero()) {
        g = if g.is_zero() {
            primitive_fast(&c).1
        } else {
            gcd_rec(&g, &c, modular)
        };
        if g.is_one() {
            break;
        }
    }
    g
}

/// The gcd of two polynomials primitive in `x` by the primitive remainder sequence.
fn prs(mut a: Poly, mut b: Poly, x: AtomId) -> Poly {
    if a.degree(x) < b.degree(x) {
        std::mem::swap(&mut a, &mut b);
    }
    loop {
        let r = pseudo_remainder(&a, &b, x, false);
        if r.is_zero() {
            let c = content_in(&b, x);
            return primitive_fast(&b.div_exact(&c).unwrap_or(b)).1;
        }
        if r.degree(x) == 0 {
            return Poly::one();
        }
        let c = content_in(&r, x);
        a = b;
        b = primitive_fast(&r.div_exact(&c).unwrap_or(r)).1;
    }
}

/// The pseudo-remainder of `a` by `b` as polynomials in `x`, with the reduced products
/// (`r^2 = p`: over the field of a radical) when `reduced`, else in the free ring.
pub(in crate::cas) fn pseudo_remainder(a: &Poly, b: &Poly, x: AtomId, reduced: bool) -> Poly {
    let times = |f: &Poly, g: &Poly| if reduced { f.mul(g) } else { f.mul_free(g) };
    let mut ac = a.coefficients_in(x);
    let bc = b.coefficients_in(x);
    let db = bc.len() - 1;
    let lb = &bc[db];
    while ac.len() > db && !ac.iter().all(Poly::is_zero) {
        let da = ac.len() - 1;
        let la = ac[da].clone();
        let shift = da - db;
        let work: usize = ac.iter().map(Poly::len).sum::<usize>() * lb.len().max(la.len());
        if !charge(work) {
            return Poly::zero();
        }
        for (k, slot) in ac.iter_mut().enumerate() {
            let mut v = times(lb, slot);
            if k >= shift {
                v = v.sub(&times(&la, &bc[k - shift]));
            }
            *slot = v;
        }
        while ac.last().is_some_and(Poly::is_zero) {
            ac.pop();
        }
    }
    Poly::from_coefficients(x, &ac)
}

/// Square-free decomposition of a polynomial without monomial content.
fn square_free(f: &Poly) -> Result<Vec<(Poly, u32)>, CasError> {
    if f.is_constant() {
        return Ok(Vec::new());
    }
    // the variable of least degree: its content takes the factors without it, and the
    // remainder sequences in it are shortest
    let Some(x) = f.atoms().into_iter().min_by_key(|&x| (f.degree(x), x)) else {
        return Ok(Vec::new());
    };
    let c = content_in(f, x);
    if crate::cas::limits::exhausted() {
        return Err(CasError::TooLarge(
            "square-free decomposition exceeds the work budget".into(),
        ));
    }
    let pp = f
        .div_exact(&c)
        .ok_or_else(|| CasError::Unsupported("content division failed".into()))?;
    let mut out = square_free(&c)?;
    out.extend(yun(&pp, x)?);
    Ok(out)
}

/// Yun's algorithm in `x` for `f` primitive in `x` (characteristic zero).
fn yun(f: &Poly, x: AtomId) -> Result<Vec<(Poly, u32)>, CasError> {
    let fail =
        || CasError::Unsupported("exact division failed in square-free decomposition".into());
    // primitive and linear in `x`: irreducible, so square-free (the gcd with the derivative
    // would take the content in `x` again)
    if f.degree(x) == 1 {
        return Ok(vec![(f.clone(), 1)]);
    }
    let fp = f.formal_derivative(x);
    let g = gcd_fast(f, &fp)?;
    let mut b = f.div_exact(&g).ok_or_else(fail)?;
    let c = fp.div_exact(&g).ok_or_else(fail)?;
    let mut d = c.sub(&b.formal_derivative(x));
    let mut out = Vec::new();
    let mut i = 1;
    while !b.is_constant() {
        let a = gcd_fast(&b, &d)?;
        b = b.div_exact(&a).ok_or_else(fail)?;
        let c = d.div_exact(&a).ok_or_else(fail)?;
        d = c.sub(&b.formal_derivative(x));
        if !a.is_constant() {
            out.push((a, i));
        }
        i += 1;
        if i > 10_000 {
            return Err(fail());
        }
    }
    Ok(out)
}
