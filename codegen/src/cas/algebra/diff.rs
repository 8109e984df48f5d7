//! Partial and time derivatives of canonical polynomials.

use crate::cas::core::atom::{Atom, AtomId};
use crate::cas::core::number::int;
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::core::symbol::Symbol;
use crate::cas::CasError;

impl Poly {
    /// `d self / d s`. Opaque atoms that contain `s` have no derivative in the canonical
    /// class and give [`CasError::Unsupported`].
    pub fn diff(&self, s: &Symbol) -> Result<Poly, CasError> {
        let mut out = Poly::zero();
        for (m, q) in self.terms() {
            for &(a, e) in m.factors() {
                let da = match atom_derivative(a, s)? {
                    Some(d) => d,
                    None => continue,
                };
                let rest = m.div(&Mono::atom(a, 1)).unwrap_or_default();
                let term = Poly::term(rest, q * int(e as i64));
                out = out.add(&term.mul(&da));
            }
        }
        Ok(out)
    }
}

/// `d a / d s`, or `None` when `a` does not depend on `s`.
fn atom_derivative(a: AtomId, s: &Symbol) -> Result<Option<Poly>, CasError> {
    Ok(match &*a.atom() {
        Atom::Sym(x) if x == s => Some(Poly::one()),
        Atom::Cos(x) if x == s => Some(Poly::sin_of(x).neg()),
        Atom::Sin(x) if x == s => Some(Poly::cos_of(x)),
        Atom::Opaque(..) if a.involves(s) => {
            return Err(CasError::Unsupported(format!(
                "the derivative of the opaque atom {} with respect to {s}",
                a.to_expr()
            )))
        }
        _ => None,
    })
}

/// `d p / dt` when the symbols in `depends_on_time` vary with time: the sum of
/// `dp/dq * q_dot` over them, with `q_dot` the symbol [`Symbol::rate`].
pub fn time_derivative(p: &Poly, depends_on_time: &[Symbol]) -> Result<Poly, CasError> {
    let mut out = Poly::zero();
    for q in depends_on_time {
        let d = p.diff(q)?;
        if !d.is_zero() {
            out = out.add(&d.mul(&Poly::sym(&q.rate())));
        }
    }
    Ok(out)
}
