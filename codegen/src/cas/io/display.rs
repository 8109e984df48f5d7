//! The display step: a readable expression for a canonical polynomial, checked equal to it.
//!
//! For each angle it keeps whichever of `c^2` and `1 - s^2` gives fewer terms, pulls out the
//! numeric and monomial content and the square-free factors, and collects each factor by its
//! most frequent atom (a multivariate Horner form).

use crate::cas::core::atom::{Atom, AtomId};
use crate::cas::core::canon::canonical;
use crate::cas::core::expr::Expr;
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::factoring::content::primitive_owned;
use crate::cas::factoring::factor::factor;
use crate::cas::CasError;
use num_traits::One;

/// A readable form of `p`, proven equal to it through the canonical form.
///
/// The factored and collected form gets three quarters of the budget; past that, the
/// expanded canonical form is shown instead (also checked equal), so that a polynomial the
/// algebra could build can always be displayed.
pub fn display(p: &Poly) -> Result<Expr, CasError> {
    if let Some(e) = crate::cas::core::memo::display_of(p) {
        return Ok(e);
    }
    let e = made(p, true)?;
    crate::cas::core::memo::keep_display(p, &e);
    Ok(e)
}

/// A display form and whether it is proven equal to its polynomial yet.
pub(crate) enum Shown {
    /// Proven (made and checked earlier in the expansion, or just now).
    Checked(Expr),
    /// Made but not checked: the caller evaluates it exactly anyway (the code graph computes
    /// every node's polynomial), compares, and records it with [`checked_display`].
    ToCheck(Expr),
}

/// [`display`] with the check left to a caller that evaluates the form exactly in any case,
/// so that the form is not canonicalized twice.
pub(crate) fn display_to_check(p: &Poly) -> Result<Shown, CasError> {
    if let Some(e) = crate::cas::core::memo::display_of(p) {
        return Ok(Shown::Checked(e));
    }
    Ok(Shown::ToCheck(made(p, false)?))
}

/// Records `e`, which the caller has found equal to `p`, as `p`'s display form.
pub(crate) fn checked_display(p: &Poly, e: &Expr) {
    crate::cas::core::memo::keep_display(p, e);
}

/// The readable form within its budget, else the expanded one; checked when `check`.
fn made(p: &Poly, check: bool) -> Result<Expr, CasError> {
    let budget = crate::cas::limits::MAX_EXPRESSION_WORK;
    // an expression holds no atom: the ones made on the way are released
    crate::cas::core::atom::released(|| {
        crate::cas::limits::with_work_limit(budget, || {
            match crate::cas::limits::with_work_limit(budget / 4 * 3, || readable(p, check)) {
                Err(CasError::TooLarge(_)) => expanded(p, check),
                other => other,
            }
        })
    })
}

/// The canonical form as an expression, checked equal when `check`.
fn expanded(p: &Poly, check: bool) -> Result<Expr, CasError> {
    let e = p.to_expr();
    if check && canonical(&e)? != *p {
        return Err(CasError::Unsupported(format!(
            "the display form {e} differs from its input"
        )));
    }
    Ok(e)
}

fn readable(p: &Poly, check: bool) -> Result<Expr, CasError> {
    let chosen = choose_trig_basis(p);
    let f = factor(&chosen)?;
    let mut parts = vec![Expr::num(f.unit.clone())];
    for (g, e) in f.factors {
        parts.push(horner(g).pow(e as i64));
    }
    let e = Expr::mul_all(parts);
    if check && canonical(&e)? != *p {
        return Err(CasError::Unsupported(format!(
            "the display form {e} differs from its input"
        )));
    }
    Ok(e)
}

/// For each angle, rewrites `c^2k` as `(1 - s^2)^k` (free ring) when that has fewer terms.
fn choose_trig_basis(p: &Poly) -> Poly {
    let mut current = p.clone();
    for a in p.atoms() {
        let Atom::Cos(x) = &*a.atom() else { continue };
        if current.degree(a) < 2 {
            continue;
        }
        let s = AtomId::of(Atom::Sin(x.clone()));
        let one_minus_s2 = Poly::one().sub(&Poly::term(Mono::atom(s, 2), Q::one()));
        let mut alt = Poly::zero();
        for (m, q) in current.terms() {
            let e = m.degree(a);
            let rest = m.div(&Mono::atom(a, e)).unwrap_or_default();
            let mut t = Poly::term(rest.mul(&Mono::atom(a, e % 2)), q.clone());
            for _ in 0..e / 2 {
                t = t.mul_free(&one_minus_s2);
            }
            alt = alt.add(&t);
        }
        if alt.len() < current.len() {
            current = alt;
        }
    }
    current
}

/// A nested form collected by the most frequent atom, with numeric content pulled out.
fn horner(p: Poly) -> Expr {
    if p.len() <= 1 {
        return p.to_expr();
    }
    let (c, q) = primitive_owned(p);
    if !c.is_one() {
        return Expr::mul_all([Expr::num(c), horner(q)]);
    }
    // how many terms each atom is in, in the order of the atoms (a handful per polynomial)
    let mut counts: Vec<(AtomId, usize)> = Vec::with_capacity(8);
    for (m, _) in q.terms() {
        for (a, _) in m.factors() {
            match counts.iter_mut().find(|(b, _)| b == a) {
                Some(slot) => slot.1 += 1,
                None => counts.push((*a, 1)),
            }
        }
    }
    counts.sort_unstable_by_key(|&(a, _)| a);
    let best = counts.iter().filter(|(_, n)| *n >= 2).max_by(|x, y| {
        x.1.cmp(&y.1)
            .then_with(|| y.0.display_key().cmp(&x.0.display_key()))
    });
    let Some(&(a, _)) = best else {
        return q.to_expr();
    };
    let (mut with, mut without) = (Vec::with_capacity(q.len()), Vec::with_capacity(q.len()));
    for (m, c) in q.into_terms() {
        if m.degree(a) > 0 {
            with.push((m, c));
        } else {
            without.push((m, c));
        }
    }
    let k = with.iter().map(|(m, _)| m.degree(a)).min().unwrap_or(1);
    let inner = Poly::from_terms(
        with.into_iter()
            .map(|(m, q)| (m.div(&Mono::atom(a, k)).unwrap_or_default(), q)),
    );
    let collected = Expr::mul_all([horner(inner), a.to_expr().pow(i64::from(k))]);
    if without.is_empty() {
        collected
    } else {
        Expr::add_all([collected, horner(Poly::from_terms(without))])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::Symbol;

    #[test]
    fn prefers_the_shorter_trig_basis() {
        let t = Symbol::revolute("theta1");
        // 1 - c^2 displays as s^2
        let p = Poly::one().sub(&Poly::cos_of(&t).mul(&Poly::cos_of(&t)));
        let e = display(&p).unwrap();
        assert_eq!(crate::cas::core::print::text(&e), "s_1^2");
    }
}
