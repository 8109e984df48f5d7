//! Coefficients of a polynomial with respect to chosen monomials, e.g. a constraint written
//! as `p1 c1 + p2 s1 + p3`.

use crate::cas::core::number::Q;
use crate::cas::core::poly::{Factors, Mono, Poly};
use crate::cas::CasError;
use num_traits::One;
use std::collections::BTreeSet;

/// The coefficients found by [`collect`], in the order of the monomials asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Collected {
    /// The monomials collected by, in the order asked for.
    pub monomials: Vec<Poly>,
    /// The coefficient of each monomial (the last collects the rest when a `1` is asked for).
    pub coefficients: Vec<Poly>,
}

impl Collected {
    /// The coefficient of the `k`-th monomial.
    pub fn coefficient(&self, k: usize) -> Option<&Poly> {
        self.coefficients.get(k)
    }
    /// `sum coefficient_k * monomial_k`, which equals the collected polynomial.
    pub fn recombine(&self) -> Poly {
        self.monomials
            .iter()
            .zip(&self.coefficients)
            .fold(Poly::zero(), |acc, (m, c)| acc.add(&m.mul(c)))
    }
}

/// Writes `p = sum c_k m_k` where each `m_k` is a monomial with coefficient 1 (the constant 1
/// included) and no `c_k` contains an atom of any `m_k`. A term that fits no `m_k` is an error.
pub fn collect(p: &Poly, monomials: &[Poly]) -> Result<Collected, CasError> {
    let mut keys: Vec<Mono> = Vec::with_capacity(monomials.len());
    for m in monomials {
        match m.terms() {
            // the constant 1 is the empty monomial with coefficient 1
            [(mono, q)] if q.is_one() => keys.push(mono.clone()),
            _ => {
                return Err(CasError::NotCollectable(format!(
                    "{} is not a monomial with coefficient 1",
                    m.to_expr()
                )))
            }
        }
    }
    let chosen: BTreeSet<_> = keys
        .iter()
        .flat_map(|m| m.factors().iter().map(|f| f.0))
        .collect();
    let mut parts: Vec<Vec<(Mono, Q)>> = vec![Vec::new(); keys.len()];
    for (m, q) in p.terms() {
        let (inside, outside): (Factors, Factors) = m
            .factors()
            .iter()
            .copied()
            .partition(|(a, _)| chosen.contains(a));
        let inside = Mono(inside);
        let Some(k) = keys.iter().position(|key| *key == inside) else {
            return Err(CasError::NotCollectable(format!(
                "the term {} matches none of the monomials",
                Poly::term(m.clone(), q.clone()).to_expr()
            )));
        };
        parts[k].push((Mono(outside), q.clone()));
    }
    Ok(Collected {
        monomials: monomials.to_vec(),
        coefficients: parts.into_iter().map(Poly::from_terms).collect(),
    })
}
