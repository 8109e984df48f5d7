//! Monomials of the canonical form: atoms with positive exponents, sorted by id, inline up
//! to six atoms.

use crate::cas::core::atom::{AtomId, DisplayKey, Reduction};
use smallvec::SmallVec;
use std::cmp::Ordering;

/// The factors of a monomial, inline up to six atoms: nearly every monomial of a kinematic
/// expansion is that short, so copying a polynomial does not allocate one buffer a term.
pub(crate) type Factors = SmallVec<[(AtomId, u32); INLINE_FACTORS]>;

/// How many factors a monomial holds without allocating.
const INLINE_FACTORS: usize = 6;

/// A monomial: atoms with positive exponents, sorted by id.
#[derive(Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Mono(pub(crate) Factors);

// by hand: the factors are `Copy`, so a clone is one copy of the slice rather than
// `SmallVec`'s element-by-element extend
impl Clone for Mono {
    #[inline]
    fn clone(&self) -> Mono {
        Mono(Factors::from_slice(&self.0))
    }
}

impl Mono {
    /// The empty monomial, `1`.
    pub fn one() -> Mono {
        Mono(Factors::new())
    }
    /// `a^e`.
    pub fn atom(a: AtomId, e: u32) -> Mono {
        if e == 0 {
            Mono::one()
        } else {
            Mono(smallvec::smallvec![(a, e)])
        }
    }
    /// Whether this is the empty monomial.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }
    /// The atoms and their exponents, sorted by atom.
    pub fn factors(&self) -> &[(AtomId, u32)] {
        &self.0
    }
    /// The exponent of `a`.
    pub fn degree(&self, a: AtomId) -> u32 {
        self.0.iter().find(|(x, _)| *x == a).map_or(0, |(_, e)| *e)
    }
    /// The sum of the exponents.
    pub fn total_degree(&self) -> u32 {
        self.0.iter().map(|(_, e)| e).sum()
    }
    /// The product (exponents added, no reduction).
    pub fn mul(&self, other: &Mono) -> Mono {
        let (a, b) = (&self.0[..], &other.0[..]);
        let (Some(&first), false) = (a.first(), b.is_empty()) else {
            return if a.is_empty() {
                other.clone()
            } else {
                self.clone()
            };
        };
        // merged in a buffer on the stack (past twelve factors, on the heap) and copied once:
        // pushing each factor would check the small vector's capacity and storage every time
        let n = a.len() + b.len();
        let mut stack = [first; 2 * INLINE_FACTORS];
        let mut heap = Vec::new();
        let buf: &mut [(AtomId, u32)] = if n <= stack.len() {
            &mut stack
        } else {
            heap.resize(n, first);
            &mut heap
        };
        let (mut i, mut j, mut k) = (0, 0, 0);
        while i < a.len() && j < b.len() {
            buf[k] = match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    i += 1;
                    a[i - 1]
                }
                Ordering::Greater => {
                    j += 1;
                    b[j - 1]
                }
                Ordering::Equal => {
                    i += 1;
                    j += 1;
                    (a[i - 1].0, a[i - 1].1 + b[j - 1].1)
                }
            };
            k += 1;
        }
        for &f in a[i..].iter().chain(&b[j..]) {
            buf[k] = f;
            k += 1;
        }
        Mono(Factors::from_slice(&buf[..k]))
    }
    /// `self / other` when `other` divides `self`.
    pub fn div(&self, other: &Mono) -> Option<Mono> {
        let mut out = Factors::new();
        let mut j = 0;
        for &(a, e) in &self.0 {
            let d = if j < other.0.len() && other.0[j].0 == a {
                j += 1;
                other.0[j - 1].1
            } else {
                0
            };
            match e.cmp(&d) {
                Ordering::Less => return None,
                Ordering::Equal => {}
                Ordering::Greater => out.push((a, e - d)),
            }
        }
        if j < other.0.len() {
            return None;
        }
        Some(Mono(out))
    }
    /// The greatest common divisor of two monomials.
    pub fn gcd(&self, other: &Mono) -> Mono {
        Mono(
            self.0
                .iter()
                .filter_map(|&(a, e)| {
                    let d = other.degree(a);
                    (d > 0).then(|| (a, e.min(d)))
                })
                .collect(),
        )
    }
    /// Lexicographic order on exponent vectors (smaller id = more significant variable),
    /// a monomial order used for division.
    pub fn lex_cmp(&self, other: &Mono) -> Ordering {
        let (a, b) = (&self.0, &other.0);
        for k in 0..a.len().min(b.len()) {
            if a[k].0 != b[k].0 {
                return if a[k].0 < b[k].0 {
                    Ordering::Greater
                } else {
                    Ordering::Less
                };
            }
            if a[k].1 != b[k].1 {
                return a[k].1.cmp(&b[k].1);
            }
        }
        a.len().cmp(&b.len())
    }
    pub(in crate::cas) fn needs_reduction(&self) -> bool {
        self.0
            .iter()
            .any(|&(a, e)| e >= 2 && a.reduction() != Reduction::None)
    }
    /// The atoms in display order with their exponents.
    pub fn display_factors(&self) -> Factors {
        // keyed on the stack: a monomial has a handful of factors, and `sort_by_cached_key`
        // would allocate its keys on the heap for each one (ties keep their order)
        let mut keyed: SmallVec<[(DisplayKey, usize); INLINE_FACTORS]> = self
            .0
            .iter()
            .enumerate()
            .map(|(k, (a, _))| (a.display_key(), k))
            .collect();
        keyed.sort_unstable();
        keyed.iter().map(|&(_, k)| self.0[k]).collect()
    }
}
