//! Lattice basis reduction (Lenstra, Lenstra and Lovász) in exact integer arithmetic, for the
//! recombination of modular factors ([`crate::cas::factoring::van_hoeij`]).
//!
//! The integral variant (Cohen, *A Course in Computational Algebraic Number Theory*, Algorithm
//! 2.6.7) keeps the Gram-Schmidt data as integers: `d[i]`, the Gram determinant of the first
//! `i` vectors (so `|b*_i|^2 = d[i+1] / d[i]`), and `lambda[k][j] = d[j+1] mu[k][j]`. Every
//! division in it is exact, so no rounding can make it wrong; it is slower than a floating
//! version, which the small dimensions of a recombination (a few dozen) allow.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{Signed, Zero};

/// A reduced basis and its Gram-Schmidt data.
pub(in crate::cas) struct Reduced {
    /// The basis vectors, reduced with `delta = 99/100`.
    pub basis: Vec<Vec<BigInt>>,
    /// `d[i]`: the product of `|b*_j|^2` for `j < i` (`d[0] = 1`).
    pub d: Vec<BigInt>,
}

impl Reduced {
    /// Whether `|b*_i|^2 > bound`, the test that a vector of norm at most `sqrt(bound)` has
    /// no component along `b_i` when it holds for `i` and every later vector.
    pub fn gram_schmidt_exceeds(&self, i: usize, bound: &BigInt) -> bool {
        self.d[i + 1] > bound * &self.d[i]
    }
}

/// `delta = DELTA_NUMER / DELTA_DENOM` in Lovász's condition.
const DELTA_NUMER: u32 = 99;
const DELTA_DENOM: u32 = 100;

fn dot(a: &[BigInt], b: &[BigInt]) -> BigInt {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The nearest integer to `a / b` (`b > 0`).
fn round_div(a: &BigInt, b: &BigInt) -> BigInt {
    let twice: BigInt = 2 * a + b;
    twice.div_floor(&(2 * b))
}

/// Reduces `basis` (linearly independent rows of one length). `None` when the rows are
/// dependent or the work budget runs out.
pub(in crate::cas) fn reduce(mut b: Vec<Vec<BigInt>>) -> Option<Reduced> {
    let n = b.len();
    let mut d = vec![BigInt::from(1); n + 1];
    if n == 0 {
        return Some(Reduced { basis: b, d });
    }
    d[1] = dot(&b[0], &b[0]);
    if d[1].is_zero() {
        return None;
    }
    let mut lambda: Vec<Vec<BigInt>> = (0..n).map(|k| vec![BigInt::zero(); k]).collect();
    let (mut k, mut kmax) = (1usize, 0usize);
    let width = b[0].len() as u64;
    while k < n {
        if !crate::cas::limits::spend(step_work(k, width, &d[kmax.max(1)])) {
            return None;
        }
        if k > kmax {
            kmax = k;
            for j in 0..=k {
                let mut u = dot(&b[k], &b[j]);
                for i in 0..j {
                    u = (&d[i + 1] * u - &lambda[k][i] * &lambda[j][i]) / &d[i];
                }
                if j < k {
                    lambda[k][j] = u;
                } else {
                    if u.is_zero() {
                        return None;
                    }
                    d[k + 1] = u;
                }
            }
        }
        size_reduce(&mut b, &mut lambda, &d, k, k - 1);
        let l = &lambda[k][k - 1];
        let lovasz_fails = BigInt::from(DELTA_DENOM) * (&d[k + 1] * &d[k - 1])
            < BigInt::from(DELTA_NUMER) * (&d[k] * &d[k]) - BigInt::from(DELTA_DENOM) * (l * l);
        if lovasz_fails {
            swap(&mut b, &mut lambda, &mut d, k, kmax);
            k = (k - 1).max(1);
        } else {
            for l in (0..k - 1).rev() {
                size_reduce(&mut b, &mut lambda, &d, k, l);
            }
            k += 1;
        }
    }
    Some(Reduced { basis: b, d })
}

/// Machine-word operations counted as one unit of work (one unit stands for about as much
/// time as a term product of polynomial multiplication).
const WORD_OPERATIONS_PER_UNIT: u64 = 1024;

/// The work of one step at `k`: its size reductions are about `k` row operations of `width`
/// entries, on numbers about as long as the Gram determinants.
fn step_work(k: usize, width: u64, d: &BigInt) -> u64 {
    let words = d.bits() / 64 + 1;
    ((k as u64 + 1) * width * words).div_ceil(WORD_OPERATIONS_PER_UNIT)
}

/// `b_k -= round(mu[k][l]) b_l`, with its Gram-Schmidt data.
fn size_reduce(
    b: &mut [Vec<BigInt>],
    lambda: &mut [Vec<BigInt>],
    d: &[BigInt],
    k: usize,
    l: usize,
) {
    let twice = 2 * lambda[k][l].abs();
    if twice <= d[l + 1] {
        return;
    }
    let q = round_div(&lambda[k][l], &d[l + 1]);
    let (head, tail) = b.split_at_mut(k);
    for (x, y) in tail[0].iter_mut().zip(&head[l]) {
        *x -= &q * y;
    }
    lambda[k][l] -= &q * &d[l + 1];
    let (head, tail) = lambda.split_at_mut(k);
    for i in 0..l {
        tail[0][i] -= &q * &head[l][i];
    }
}

/// Exchanges `b_k` and `b_(k-1)`, updating the Gram-Schmidt data (Cohen's SWAP).
fn swap(
    b: &mut [Vec<BigInt>],
    lambda: &mut [Vec<BigInt>],
    d: &mut [BigInt],
    k: usize,
    kmax: usize,
) {
    b.swap(k, k - 1);
    let (head, tail) = lambda.split_at_mut(k);
    head[k - 1][..k - 1].swap_with_slice(&mut tail[0][..k - 1]);
    let l = lambda[k][k - 1].clone();
    let big = (&d[k - 1] * &d[k + 1] + &l * &l) / &d[k];
    for row in lambda.iter_mut().take(kmax + 1).skip(k + 1) {
        let t = row[k].clone();
        row[k] = (&d[k + 1] * &row[k - 1] - &l * &t) / &d[k];
        row[k - 1] = (&big * &t + &l * &row[k]) / &d[k + 1];
    }
    d[k] = big;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(v: &[&[i64]]) -> Vec<Vec<BigInt>> {
        v.iter()
            .map(|r| r.iter().map(|&x| BigInt::from(x)).collect())
            .collect()
    }

    #[test]
    fn a_reduced_basis_spans_the_same_lattice_and_is_short() {
        // the lattice of (x, y, z) with x + 1000 y + 10^6 z over the integers: reduction finds
        // the short vectors (1000, -1, 0) and (0, 1000, -1) and the like
        let basis = rows(&[&[1, 0, 0, 1_000_000], &[0, 1, 0, 1_000], &[0, 0, 1, 1]]);
        let reduced = reduce(basis.clone()).expect("independent");
        let det = |m: &[Vec<BigInt>]| {
            // |det| of the Gram matrix, which a change of basis keeps
            let g: Vec<Vec<BigInt>> = m
                .iter()
                .map(|a| m.iter().map(|b| dot(a, b)).collect())
                .collect();
            &g[0][0] * (&g[1][1] * &g[2][2] - &g[1][2] * &g[2][1])
                - &g[0][1] * (&g[1][0] * &g[2][2] - &g[1][2] * &g[2][0])
                + &g[0][2] * (&g[1][0] * &g[2][1] - &g[1][1] * &g[2][0])
        };
        assert_eq!(det(&reduced.basis), det(&basis));
        assert_eq!(reduced.d[3], det(&basis));
        let first = dot(&reduced.basis[0], &reduced.basis[0]);
        assert!(first <= BigInt::from(1_000_001 * 2), "{first}");
        // each reduced vector is an integer combination of the original ones: its last
        // entry is the combination's weighted sum
        for v in &reduced.basis {
            assert_eq!(
                &v[0] * 1_000_000 + &v[1] * 1_000 + &v[2],
                v[3],
                "{v:?} is in the lattice"
            );
        }
    }

    #[test]
    fn dependent_rows_are_refused() {
        assert!(reduce(rows(&[&[1, 2], &[2, 4]])).is_none());
    }
}
