//! The canonical form: sparse polynomials over Q in [`AtomId`]s.
//!
//! Terms are sorted by monomial and have nonzero coefficients. A *reduced* polynomial has no
//! `sin` atom and no radical with exponent above one; [`Poly::mul`] keeps polynomials reduced,
//! [`Poly::mul_free`] multiplies in the free polynomial ring (used by factoring).

use crate::cas::core::atom::{Atom, AtomId, DisplayKey, Reduction};
use crate::cas::core::expr::Expr;
pub(crate) use crate::cas::core::mono::Factors;
pub use crate::cas::core::mono::Mono;
use crate::cas::core::number::{int, to_f64, Q};
use crate::cas::core::symbol::Symbol;
use crate::cas::{limits, CasError};
use num_bigint::BigInt;
use num_traits::{One, Zero};
use rustc_hash::FxHashMap;
use smallvec::SmallVec;
use std::cmp::Ordering;
use std::collections::BTreeSet;

/// The extra work of an operation on rationals of `limbs` words: each normalizes by a gcd,
/// quadratic in the length (binary gcd: a shift and a subtraction a bit), which past four
/// words costs far more than the product it follows. Nothing below, so that the budgets of
/// ordinary declarations (numbers of a word or two) are what they were.
fn long_number_cost(limbs: u64) -> u64 {
    if limbs > 4 {
        limbs.saturating_mul(limbs) / 8
    } else {
        0
    }
}

/// The most term products a product sorts (about 6 MB of terms); larger ones merge equal
/// monomials in a map as they come.
const SORTED_PRODUCT: usize = 1 << 16;

/// A polynomial over Q in atoms; see the module docs.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Poly {
    terms: Vec<(Mono, Q)>,
}

impl std::hash::Hash for Poly {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.terms.len().hash(state);
        for (m, q) in &self.terms {
            m.hash(state);
            q.hash(state);
        }
    }
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }
    /// The polynomial `1`.
    pub fn one() -> Poly {
        Poly::constant(Q::one())
    }
    /// A constant.
    pub fn constant(q: Q) -> Poly {
        if q.is_zero() {
            Poly::zero()
        } else {
            Poly {
                terms: vec![(Mono::one(), q)],
            }
        }
    }
    /// An integer constant.
    pub fn int(n: i64) -> Poly {
        Poly::constant(int(n))
    }
    /// One atom.
    pub fn atom(a: AtomId) -> Poly {
        Poly::term(Mono::atom(a, 1), Q::one())
    }
    /// One term `q m`.
    pub fn term(m: Mono, q: Q) -> Poly {
        if q.is_zero() {
            Poly::zero()
        } else {
            Poly {
                terms: vec![(m, q)],
            }
        }
    }
    /// A symbol.
    pub fn sym(s: &Symbol) -> Poly {
        Poly::atom(AtomId::of(Atom::Sym(s.clone())))
    }
    /// `cos` of a symbol.
    pub fn cos_of(s: &Symbol) -> Poly {
        Poly::atom(AtomId::of(Atom::Cos(s.clone())))
    }
    /// `sin` of a symbol.
    pub fn sin_of(s: &Symbol) -> Poly {
        Poly::atom(AtomId::of(Atom::Sin(s.clone())))
    }

    /// Builds a polynomial from terms in any order, merging equal monomials.
    pub fn from_terms<I: IntoIterator<Item = (Mono, Q)>>(terms: I) -> Poly {
        Poly::from_unsorted(terms.into_iter().collect())
    }

    /// The terms, sorted by monomial, none zero.
    pub fn terms(&self) -> &[(Mono, Q)] {
        &self.terms
    }
    /// The terms, moved out.
    pub fn into_terms(self) -> Vec<(Mono, Q)> {
        self.terms
    }
    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether there is no term (the zero polynomial).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// Whether this is the polynomial `1`.
    pub fn is_one(&self) -> bool {
        self.as_constant().is_some_and(|q| q.is_one())
    }
    /// The value of a constant polynomial (zero included).
    pub fn as_constant(&self) -> Option<Q> {
        match self.terms.as_slice() {
            [] => Some(Q::zero()),
            [(m, q)] if m.is_one() => Some(q.clone()),
            _ => None,
        }
    }
    /// Whether no term has an atom.
    pub fn is_constant(&self) -> bool {
        self.as_constant().is_some()
    }

    /// Every atom that occurs.
    pub fn atoms(&self) -> BTreeSet<AtomId> {
        self.terms
            .iter()
            .flat_map(|(m, _)| m.0.iter().map(|(a, _)| *a))
            .collect()
    }
    /// Whether an opaque function application occurs (the canonical form is then not unique).
    pub fn has_opaque(&self) -> bool {
        self.distinct_atoms().into_iter().any(AtomId::is_opaque)
    }
    /// Whether the symbol occurs, by itself or inside `cos`, `sin` or an opaque atom.
    pub fn involves(&self, s: &Symbol) -> bool {
        self.distinct_atoms().into_iter().any(|a| a.involves(s))
    }
    /// Every atom that occurs, once: a sorted vector, cheaper than [`Poly::atoms`]'s set for
    /// the questions asked of each atom in turn.
    pub(crate) fn distinct_atoms(&self) -> Vec<AtomId> {
        let mut atoms: Vec<AtomId> = self
            .terms
            .iter()
            .flat_map(|(m, _)| m.0.iter().map(|(a, _)| *a))
            .collect();
        atoms.sort_unstable();
        atoms.dedup();
        atoms
    }
    /// The largest exponent of `a`.
    pub fn degree(&self, a: AtomId) -> u32 {
        self.terms
            .iter()
            .map(|(m, _)| m.degree(a))
            .max()
            .unwrap_or(0)
    }

    /// The sum.
    pub fn add(&self, other: &Poly) -> Poly {
        self.merge(other, false)
    }
    /// `self + other`, or `self - other` when `negate`: one merge of the sorted terms.
    fn merge(&self, other: &Poly, negate: bool) -> Poly {
        let (a, b) = (&self.terms, &other.terms);
        let other_term = |t: &(Mono, Q)| {
            if negate {
                (t.0.clone(), -&t.1)
            } else {
                t.clone()
            }
        };
        // a merge costs about a quarter of a term product per term, more for long numbers
        let limbs = self.max_limbs().max(other.max_limbs());
        let per_term = 1 + limbs / 8 + long_number_cost(limbs);
        if !limits::spend(((a.len() + b.len()) as u64).saturating_mul(per_term) / 4) {
            return Poly::zero();
        }
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(other_term(&b[j]));
                    j += 1;
                }
                Ordering::Equal => {
                    let q = if negate {
                        &a[i].1 - &b[j].1
                    } else {
                        &a[i].1 + &b[j].1
                    };
                    if !q.is_zero() {
                        out.push((a[i].0.clone(), q));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend(b[j..].iter().map(other_term));
        Poly { terms: out }
    }
    /// A hash that a polynomial and its negation share, so that one lookup finds either.
    pub fn hash_up_to_sign(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = rustc_hash::FxHasher::default();
        for (m, q) in &self.terms {
            m.hash(&mut h);
            q.hash_magnitude(&mut h);
        }
        h.finish()
    }
    /// Whether `self = -other`, without making the negation.
    pub fn is_negation_of(&self, other: &Poly) -> bool {
        self.terms.len() == other.terms.len()
            && self
                .terms
                .iter()
                .zip(&other.terms)
                .all(|((m, p), (n, q))| m == n && (p + q).is_zero())
    }
    /// The negation.
    pub fn neg(&self) -> Poly {
        Poly {
            terms: self.terms.iter().map(|(m, q)| (m.clone(), -q)).collect(),
        }
    }
    /// The difference.
    pub fn sub(&self, other: &Poly) -> Poly {
        self.merge(other, true)
    }
    /// Every coefficient times `q`.
    pub fn scale(&self, q: &Q) -> Poly {
        if q.is_zero() {
            return Poly::zero();
        }
        if q.is_one() {
            return self.clone();
        }
        Poly {
            terms: self.terms.iter().map(|(m, c)| (m.clone(), c * q)).collect(),
        }
    }
    /// Multiplies by a monomial (free ring: no reduction).
    pub fn mul_mono(&self, m: &Mono) -> Poly {
        let mut terms: Vec<(Mono, Q)> = self
            .terms
            .iter()
            .map(|(t, c)| (t.mul(m), c.clone()))
            .collect();
        terms.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        Poly { terms }
    }

    /// The longest coefficient, in 64-bit limbs (numerator and denominator).
    fn max_limbs(&self) -> u64 {
        self.terms
            .iter()
            .map(|(_, c)| c.bits() / 64 + 1)
            .max()
            .unwrap_or(1)
    }

    /// The reduced product.
    pub fn mul(&self, other: &Poly) -> Poly {
        self.product(other, true)
    }
    /// The reduced product, refused when it would take more than
    /// [`limits::MAX_PRODUCT_WORK`] term multiplications.
    pub fn try_mul(&self, other: &Poly) -> Result<Poly, CasError> {
        let work = self.len().saturating_mul(other.len());
        if work > limits::MAX_PRODUCT_WORK {
            return Err(CasError::TooLarge(format!(
                "the product of a {}-term and a {}-term polynomial exceeds the limit of {} term products",
                self.len(),
                other.len(),
                limits::MAX_PRODUCT_WORK
            )));
        }
        let p = self.mul(other);
        p.check_size()?;
        Ok(p)
    }

    /// The product in the free polynomial ring (no `s^2` or `r^2` reduction).
    pub fn mul_free(&self, other: &Poly) -> Poly {
        self.product(other, false)
    }

    fn product(&self, other: &Poly, reduce: bool) -> Poly {
        if self.is_zero() || other.is_zero() || !Poly::charge(self, other) {
            return Poly::zero();
        }
        if let Some(q) = other.as_constant() {
            return self.scale(&q);
        }
        if let Some(q) = self.as_constant() {
            return other.scale(&q);
        }
        Poly::sum_of_products(&[(self, other)], reduce)
    }

    /// Spends the work of `a b` from the enclosing `limits::with_work_limit`; `false` once it
    /// is spent (the products then stop, and the scope discards whatever they gave and reports
    /// `TooLarge`). A term product costs more with long coefficients (a remainder sequence
    /// grows them).
    fn charge(a: &Poly, b: &Poly) -> bool {
        let terms = a.len().saturating_mul(b.len()) as u64;
        let (la, lb) = (a.max_limbs(), b.max_limbs());
        let per_term = la.saturating_mul(lb) / 8 + long_number_cost(la.saturating_add(lb));
        limits::spend(terms.saturating_add(terms.saturating_mul(per_term)))
    }

    /// `sum_k a_k b_k` (reduced): every term product into one buffer, sorted and merged
    /// once, rather than a polynomial a product and a merge a sum.
    pub fn dot<'a>(pairs: impl IntoIterator<Item = (&'a Poly, &'a Poly)>) -> Poly {
        let pairs: SmallVec<[(&Poly, &Poly); 4]> = pairs
            .into_iter()
            .filter(|(a, b)| !a.is_zero() && !b.is_zero())
            .collect();
        if !pairs.iter().all(|(a, b)| Poly::charge(a, b)) {
            return Poly::zero();
        }
        // one product by a number (a rigid transform's entries are often 0 and ±1): a scaled
        // copy, already reduced and in order
        if let [(a, b)] = pairs[..] {
            if let Some(q) = a.as_constant() {
                return b.scale(&q);
            }
            if let Some(q) = b.as_constant() {
                return a.scale(&q);
            }
        }
        Poly::sum_of_products(&pairs, true)
    }

    /// The term products of `pairs`, merged (their work already charged).
    fn sum_of_products(pairs: &[(&Poly, &Poly)], reduce: bool) -> Poly {
        let work = pairs.iter().fold(0usize, |w, (a, b)| {
            w.saturating_add(a.len().saturating_mul(b.len()))
        });
        // up to `SORTED_PRODUCT` term products: all of them, then sorted and merged (faster
        // than hashing). Past it a map merges equal monomials as they come, so that memory
        // stays with the distinct monomials rather than every term product
        let mut terms: Vec<(Mono, Q)> = Vec::with_capacity(work.min(SORTED_PRODUCT));
        let mut map: FxHashMap<Mono, Q> = FxHashMap::default();
        let mut scratch: Vec<(Mono, Q)> = Vec::new();
        let merged = work > SORTED_PRODUCT;
        for (a, b) in pairs {
            for (ma, ca) in &a.terms {
                for (mb, cb) in &b.terms {
                    let m = ma.mul(mb);
                    let c = ca * cb;
                    if reduce && m.needs_reduction() {
                        // a reduction can expand one term into many (s^12 -> (1 - c^2)^6)
                        if merged {
                            scratch.clear();
                            reduce_term(m, c, &mut scratch);
                            if !limits::spend(scratch.len() as u64) {
                                return Poly::zero();
                            }
                            for (m, c) in scratch.drain(..) {
                                *map.entry(m).or_insert_with(Q::zero) += &c;
                            }
                        } else {
                            let before = terms.len();
                            reduce_term(m, c, &mut terms);
                            if !limits::spend((terms.len() - before) as u64) {
                                return Poly::zero();
                            }
                        }
                    } else if merged {
                        *map.entry(m).or_insert_with(Q::zero) += &c;
                    } else {
                        terms.push((m, c));
                    }
                }
            }
        }
        if merged {
            terms.extend(map.into_iter().filter(|(_, q)| !q.is_zero()));
        }
        Poly::from_unsorted(terms)
    }

    /// Sorts terms by monomial and merges equal ones, dropping zeros.
    fn from_unsorted(mut terms: Vec<(Mono, Q)>) -> Poly {
        terms.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        // merged in place: `terms[..kept]` holds the merged terms so far, none zero but
        // perhaps the last
        let mut kept = 0;
        for next in 0..terms.len() {
            if kept > 0 && terms[kept - 1].0 == terms[next].0 {
                let (merged, rest) = terms.split_at_mut(next);
                merged[kept - 1].1 += &rest[0].1;
                continue;
            }
            if kept > 0 && terms[kept - 1].1.is_zero() {
                kept -= 1;
            }
            terms.swap(kept, next);
            kept += 1;
        }
        if kept > 0 && terms[kept - 1].1.is_zero() {
            kept -= 1;
        }
        terms.truncate(kept);
        // a product's buffer holds every term product: past twice the merged terms, the
        // rest is given back
        if terms.capacity() > 2 * terms.len() + 8 {
            terms.shrink_to_fit();
        }
        Poly { terms }
    }

    /// Reduces a polynomial of the free ring (e.g. a product of factors) to canonical form.
    pub fn reduced(&self) -> Poly {
        if !self.terms.iter().any(|(m, _)| m.needs_reduction()) {
            return self.clone();
        }
        let mut terms = Vec::with_capacity(self.terms.len());
        for (m, c) in &self.terms {
            reduce_term(m.clone(), c.clone(), &mut terms);
        }
        Poly::from_unsorted(terms)
    }

    /// `self^n`, reduced.
    pub fn pow(&self, n: u32) -> Result<Poly, CasError> {
        let bits = self.terms.iter().map(|(_, c)| c.bits()).max().unwrap_or(0);
        if bits.saturating_mul(u64::from(n)) > limits::MAX_NUMBER_BITS {
            return Err(CasError::TooLarge(format!(
                "a power whose coefficients would exceed {} bits",
                limits::MAX_NUMBER_BITS
            )));
        }
        if n > limits::MAX_EXPONENT && !self.is_constant() {
            return Err(CasError::TooLarge(format!(
                "exponent {n} exceeds the limit of {}",
                limits::MAX_EXPONENT
            )));
        }
        let mut acc = Poly::one();
        let mut base = self.clone();
        let mut e = n;
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.try_mul(&base)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.try_mul(&base)?;
            }
        }
        Ok(acc)
    }

    pub(crate) fn check_size(&self) -> Result<(), CasError> {
        if self.len() > limits::MAX_TERMS {
            Err(CasError::TooLarge(format!(
                "a polynomial of {} terms exceeds the limit of {}",
                self.len(),
                limits::MAX_TERMS
            )))
        } else {
            Ok(())
        }
    }

    /// The coefficients of `self` as a polynomial in `a`: entry `k` multiplies `a^k`.
    pub fn coefficients_in(&self, a: AtomId) -> Vec<Poly> {
        let deg = self.degree(a) as usize;
        let mut sizes = vec![0usize; deg + 1];
        for (m, _) in &self.terms {
            sizes[m.degree(a) as usize] += 1;
        }
        let mut parts: Vec<Vec<(Mono, Q)>> = sizes.into_iter().map(Vec::with_capacity).collect();
        for (m, q) in &self.terms {
            let k = m.degree(a);
            let rest = Mono(m.0.iter().copied().filter(|(x, _)| *x != a).collect());
            parts[k as usize].push((rest, q.clone()));
        }
        parts.into_iter().map(Poly::from_terms).collect()
    }

    /// The inverse of [`Poly::coefficients_in`] (free ring).
    pub fn from_coefficients(a: AtomId, coeffs: &[Poly]) -> Poly {
        Poly::from_terms(coeffs.iter().enumerate().flat_map(|(k, c)| {
            let m = Mono::atom(a, k as u32);
            c.terms.iter().map(move |(t, q)| (t.mul(&m), q.clone()))
        }))
    }

    /// The derivative with respect to atom `a` as an independent variable of the free ring.
    pub fn formal_derivative(&self, a: AtomId) -> Poly {
        Poly::from_terms(self.terms.iter().filter_map(|(m, q)| {
            let e = m.degree(a);
            (e > 0).then(|| {
                let rest = m.div(&Mono::atom(a, 1)).unwrap_or_default();
                (rest, q * int(e as i64))
            })
        }))
    }

    /// The leading term in lexicographic order.
    pub fn lex_leading(&self) -> Option<&(Mono, Q)> {
        self.terms.iter().max_by(|x, y| x.0.lex_cmp(&y.0))
    }

    /// Exact division in the free ring; `None` when `d` does not divide `self`.
    pub fn div_exact(&self, d: &Poly) -> Option<Poly> {
        if d.is_zero() {
            return None;
        }
        if let Some(q) = d.as_constant() {
            return Some(self.scale(&q.recip()));
        }
        let (dm, dq) = d.lex_leading()?.clone();
        let mut rem = self.clone();
        let mut quot = Vec::new();
        let mut steps = 0usize;
        while let Some((rm, rq)) = rem.lex_leading().cloned() {
            let m = rm.div(&dm)?;
            let q = &rq / &dq;
            rem = rem.sub(&d.mul_mono(&m).scale(&q));
            quot.push((m, q));
            steps += 1;
            if steps > limits::MAX_TERMS {
                return None;
            }
        }
        Some(Poly::from_terms(quot))
    }

    /// Evaluates with f64 arithmetic.
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, CasError> {
        self.eval_with(value, &mut FxHashMap::default())
    }

    /// [`Poly::eval`] with the atoms' values kept in `cache`, for several polynomials at one
    /// point.
    pub(crate) fn eval_with(
        &self,
        value: &dyn Fn(&Symbol) -> Option<f64>,
        cache: &mut FxHashMap<AtomId, f64>,
    ) -> Result<f64, CasError> {
        let mut acc = 0.0;
        for (m, q) in &self.terms {
            let mut t = to_f64(q);
            for &(a, e) in &m.0 {
                let v = match cache.get(&a) {
                    Some(v) => *v,
                    None => {
                        let v = a.to_expr().eval(value)?;
                        cache.insert(a, v);
                        v
                    }
                };
                t *= v.powi(e as i32);
            }
            acc += t;
        }
        Ok(acc)
    }

    /// The polynomial as a plain sum of monomials in display order.
    pub fn to_expr(&self) -> Expr {
        let mut terms: Vec<&(Mono, Q)> = self.terms.iter().collect();
        terms.sort_by_cached_key(|(m, _)| display_sort_key(m));
        Expr::add_all(terms.into_iter().map(|(m, q)| mono_expr(m, q)))
    }

    /// The sign of the first term in display order (used to normalize factors).
    pub fn leading_sign_positive(&self) -> bool {
        self.terms
            .iter()
            .min_by_key(|(m, _)| display_sort_key(m))
            .is_none_or(|(_, q)| q.is_positive())
    }
}

/// Orders terms for display: by atoms in display order, higher powers first; radicals and
/// `pi` are treated as part of the coefficient.
pub(crate) fn display_sort_key(m: &Mono) -> Vec<(DisplayKey, std::cmp::Reverse<u32>)> {
    let mut key: Vec<_> =
        m.0.iter()
            .map(|(a, e)| (a.display_key(), std::cmp::Reverse(*e)))
            .filter(|(k, _)| k.0 > 1)
            .collect();
    key.sort();
    // A monomial that lacks an atom sorts after one that has it.
    key.push(((u8::MAX, "".into(), 0), std::cmp::Reverse(0)));
    key
}

pub(crate) fn mono_expr(m: &Mono, q: &Q) -> Expr {
    let mut factors = Vec::with_capacity(m.0.len() + 1);
    factors.push(Expr::num(q.clone()));
    for (a, e) in m.display_factors() {
        factors.push(a.to_expr().pow(e as i64));
    }
    Expr::mul_all(factors)
}

/// Applies `r^2 -> p` and `s^2 -> 1 - c^2` to one term.
fn reduce_term(m: Mono, mut c: Q, into: &mut Vec<(Mono, Q)>) {
    let mut base = Factors::new();
    let mut sin_excess: SmallVec<[(AtomId, u32); 4]> = SmallVec::new();
    for &(a, e) in &m.0 {
        match a.reduction() {
            Reduction::Radical(p) if e >= 2 => {
                c *= &crate::cas::core::number::q_pow(&int(p as i64), (e / 2) as i64);
                if e % 2 == 1 {
                    base.push((a, 1));
                }
            }
            Reduction::Sin(cos) if e >= 2 => {
                sin_excess.push((cos, e / 2));
                if e % 2 == 1 {
                    base.push((a, 1));
                }
            }
            _ => base.push((a, e)),
        }
    }
    let base = Mono(base);
    match sin_excess[..] {
        [] => {
            into.push((base, c));
            return;
        }
        // one sine's excess, the usual case: its binomials straight into the output
        [(cos, k)] if k <= 60 => {
            push_binomials(&base, &c, cos, k, into);
            return;
        }
        _ => {}
    }
    let mut out = vec![(base, c)];
    for (cos, k) in sin_excess {
        let mut next = Vec::with_capacity(out.len() * (k as usize + 1));
        if k <= 60 {
            for (m, q) in &out {
                push_binomials(m, q, cos, k, &mut next);
            }
            out = next;
            continue;
        }
        // s^2k = (1 - c^2)^k: the binomials in integers (exact division at each step), not
        // rationals, whose every product and quotient reduces by gcds
        let mut binom = BigInt::one();
        for j in 0..=k {
            let signed = if j % 2 == 0 {
                binom.clone()
            } else {
                -binom.clone()
            };
            let coefficient = Q::from_integer(signed);
            let cm = Mono::atom(cos, 2 * j);
            for (m, q) in &out {
                next.push((m.mul(&cm), q * &coefficient));
            }
            binom = binom * (k - j) / (j + 1);
        }
        out = next;
    }
    into.extend(out);
}

/// `q m (1 - c^2)^k` term by term, the binomials in machine words (`C(60, 30) < 2^60`).
fn push_binomials(m: &Mono, q: &Q, cos: AtomId, k: u32, into: &mut Vec<(Mono, Q)>) {
    let mut binom: i64 = 1;
    for j in 0..=k {
        let coefficient = int(if j % 2 == 0 { binom } else { -binom });
        into.push((m.mul(&Mono::atom(cos, 2 * j)), q * &coefficient));
        // exact: C(k, j) (k - j) is divisible by j + 1
        binom = (i128::from(binom) * i128::from(k - j) / i128::from(j + 1)) as i64;
    }
}

impl std::ops::Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        Poly::add(self, rhs)
    }
}
impl std::ops::Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        Poly::sub(self, rhs)
    }
}
impl std::ops::Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        Poly::mul(self, rhs)
    }
}
impl std::ops::Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly::neg(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Monomial products on the stack and, past twelve factors, in a vector, against the
    /// exponents added atom by atom.
    #[test]
    fn monomial_products_add_exponents() {
        let atoms: Vec<AtomId> = (0..20)
            .map(|k| AtomId::of(Atom::Sym(Symbol::constant(&format!("m{k}")))))
            .collect();
        let mono = |picks: &[(usize, u32)]| {
            let mut f: Vec<(AtomId, u32)> = picks.iter().map(|&(k, e)| (atoms[k], e)).collect();
            f.sort_unstable_by_key(|&(a, _)| a);
            Mono(f.into_iter().collect())
        };
        for n in 0..=10 {
            for m in [0, 1, 3, 6, 10] {
                let a: Vec<(usize, u32)> = (0..n).map(|k| (2 * k, 1 + k as u32)).collect();
                let b: Vec<(usize, u32)> = (0..m).map(|k| (k, 2)).collect();
                let mut want = std::collections::BTreeMap::new();
                for &(k, e) in a.iter().chain(&b) {
                    *want.entry(atoms[k]).or_insert(0) += e;
                }
                let want = Mono(want.into_iter().collect());
                assert_eq!(mono(&a).mul(&mono(&b)), want, "{n} x {m}");
                assert_eq!(mono(&b).mul(&mono(&a)), want, "{m} x {n}");
            }
        }
    }

    /// `s^2k` reduces to `(1 - c^2)^k` on both sides of the machine-word binomials (k <= 60)
    /// and with an odd power of `s` left over.
    #[test]
    fn sine_powers_reduce_to_binomials() {
        let x = Symbol::revolute("x");
        let (s, c) = (Poly::sin_of(&x), Poly::cos_of(&x));
        let one_minus_c2 = Poly::one().sub(&c.mul_free(&c));
        for k in [1u32, 2, 7, 30, 60, 61, 62] {
            let mut want = Poly::one();
            for _ in 0..k {
                want = want.mul_free(&one_minus_c2);
            }
            let power = Poly::term(Mono::atom(*s.atoms().iter().next().unwrap(), 2 * k), int(3));
            assert_eq!(power.reduced(), want.scale(&int(3)), "s^{}", 2 * k);
            let odd = Poly::term(
                Mono::atom(*s.atoms().iter().next().unwrap(), 2 * k + 1),
                int(1),
            );
            assert_eq!(odd.reduced(), want.mul_free(&s), "s^{}", 2 * k + 1);
        }
    }
}
