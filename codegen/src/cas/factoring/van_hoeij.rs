//! Recombination of many modular factors by lattice reduction (van Hoeij's knapsack method),
//! where trying their sub-products one by one (Zassenhaus) would take exponentially long.
//!
//! A norm over a field of several radicals is the worst case: its roots generate an abelian
//! field, so modulo every prime it splits into factors of degree one or two, and a degree-32
//! norm of two degree-16 factors gives sixteen or more pieces to choose among.
//!
//! For a factor `g` of `f` (leading coefficient `l`), the power sums of the roots of `g`,
//! scaled to `l^k p_k(g)`, are integers below `deg(f) (l R)^k` (`R` bounds the roots), and
//! modulo `p^a` they are the sums of the same numbers for the modular factors it is made of.
//! So the 0/1 vector that picks `g`'s modular factors, with the `p^a` multiples that bring
//! each sum down to the small integer, is a short vector of the lattice spanned by the unit
//! vectors extended by the factors' scaled power sums and by `p^a` in each power's column.
//! Reduce it, drop the last vectors whose Gram-Schmidt length exceeds every such vector's
//! bound (no short vector needs them), and read the rest's first coordinates: when they are
//! the indicator vectors of a partition, each part is tried as a factor.
//!
//! Sound whatever the lattice gives: the irreducible factors' vectors lie in the span kept,
//! so their number is at most the number of parts; when every part divides, each is a product
//! of irreducible factors, so there are as many of them as parts and each part is one. A
//! partition that does not divide is answered with one more power (or `None`).

use crate::cas::factoring::lattice;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::Zero;

/// The most power sums added as columns.
const MAX_POWERS: usize = 12;

/// The bits of information each column carries above its bound (`2^COLUMN_BITS` is about the
/// size of its entries after scaling).
fn column_bits(pieces: usize) -> u64 {
    2 * pieces as u64 + 24
}

/// An upper bound on `log2 |x|`, `-1` for zero.
fn log2_above(x: &BigInt) -> f64 {
    if x.is_zero() {
        -1.0
    } else {
        x.bits() as f64
    }
}

/// Upper bounds on the bits of `l^k p_k(g)` for `k = 1..=powers`, for any factor `g` of `f`
/// (coefficients ascending), from Fujiwara's root bound `2 max |f_(n-j) / f_n|^(1/j)`.
pub(in crate::cas) fn power_sum_bits(f: &[BigInt], powers: usize) -> Vec<u64> {
    let n = f.len() - 1;
    let lead = &f[n];
    let lead_low = lead.bits() as f64 - 1.0;
    let root = (1..=n)
        .filter(|&j| !f[n - j].is_zero())
        .map(|j| (log2_above(&f[n - j]) - lead_low) / j as f64)
        .fold(f64::NEG_INFINITY, f64::max)
        .max(0.0)
        + 1.0;
    let scaled_root = log2_above(lead) + root;
    (1..=powers)
        .map(|k| ((n as f64).log2() + k as f64 * scaled_root).ceil() as u64 + 2)
        .collect()
}

/// The bits of `p^a` needed for `powers` columns of `pieces` factors.
pub(in crate::cas) fn precision_bits(f: &[BigInt], pieces: usize, powers: usize) -> u64 {
    power_sum_bits(f, powers).last().copied().unwrap_or(0) + column_bits(pieces)
}

/// The power sums `p_1..=p_powers` of the roots of monic `h` (coefficients ascending) modulo
/// `m`, by Newton's identities.
fn power_sums(h: &[BigInt], powers: usize, m: &BigInt) -> Vec<BigInt> {
    let deg = h.len() - 1;
    let c = |i: usize| &h[deg - i];
    let mut p: Vec<BigInt> = Vec::with_capacity(powers);
    for k in 1..=powers {
        let mut s = BigInt::zero();
        for j in 1..k.min(deg + 1) {
            s += c(j) * &p[k - j - 1];
        }
        if k <= deg {
            s += BigInt::from(k) * c(k);
        }
        p.push((-s).mod_floor(m));
    }
    p
}

/// The nearest integer to `x / 2^s`.
fn scaled_down(x: &BigInt, s: u64) -> BigInt {
    if s == 0 {
        return x.clone();
    }
    let half = BigInt::from(1) << (s - 1);
    (x + half).div_floor(&(BigInt::from(1) << s))
}

/// Recombines the monic `lifted` factors of `f / lc(f)` modulo `m`: `try_parts` gets each
/// partition of their indices the lattice proposes and gives back the factors when every part
/// divides `f`. The result is then the complete factorization (see the module docs); `None`
/// when no partition was proposed that divides, within the powers and the work budget.
pub(in crate::cas) fn recombine<T>(
    f: &[BigInt],
    lifted: &[Vec<BigInt>],
    m: &BigInt,
    mut try_parts: impl FnMut(&[Vec<usize>]) -> Option<Vec<T>>,
) -> Option<Vec<T>> {
    let r = lifted.len();
    let n = f.len() - 1;
    let modulus_bits = m.bits();
    let powers = MAX_POWERS.min(n);
    let bounds = power_sum_bits(f, powers);
    let lead = &f[n];
    // l^k p_k(f_i) modulo m, in (-m/2, m/2]
    let sums: Vec<Vec<BigInt>> = lifted.iter().map(|h| power_sums(h, powers, m)).collect();
    let mut basis: Vec<Vec<BigInt>> = (0..r)
        .map(|i| (0..r).map(|j| BigInt::from(u8::from(i == j))).collect())
        .collect();
    let mut lead_power = BigInt::from(1);
    let mut columns = 0usize;
    for k in 0..powers {
        lead_power = (lead_power * lead).mod_floor(m);
        let bound_bits = bounds[k];
        if bound_bits + 8 > modulus_bits {
            break;
        }
        let shift = bound_bits.max(modulus_bits.saturating_sub(column_bits(r)));
        let column: Vec<BigInt> = sums
            .iter()
            .map(|s| {
                scaled_down(
                    &crate::cas::factoring::padic::symmetric((&s[k] * &lead_power).mod_floor(m), m),
                    shift,
                )
            })
            .collect();
        for row in basis.iter_mut() {
            let value: BigInt = row[..r].iter().zip(&column).map(|(a, b)| a * b).sum();
            row.push(value);
        }
        let mut modulus_row = vec![BigInt::zero(); r + columns + 1];
        modulus_row[r + columns] = scaled_down(m, shift);
        basis.push(modulus_row);
        columns += 1;
        let reduced = lattice::reduce(basis)?;
        // a factor's vector: at most r ones, each column at most 2 + 3r/4 (the true sum
        // below 2^shift, and the rounding of each entry and of the modulus multiple)
        let entry = BigInt::from(2 + r);
        let bound = BigInt::from(r) + BigInt::from(columns) * &entry * &entry;
        let mut keep = reduced.basis.len();
        while keep > 1 && reduced.gram_schmidt_exceeds(keep - 1, &bound) {
            keep -= 1;
        }
        basis = reduced.basis;
        basis.truncate(keep);
        if let Some(parts) = partition(&basis, r) {
            if let Some(found) = try_parts(&parts) {
                return Some(found);
            }
        }
    }
    None
}

/// The partition of `0..r` whose indicator vectors span the rows' first `r` coordinates, if
/// there is one: indices are in one part when their columns agree, and the rows span the
/// parts' indicators when there are as many parts as rows.
fn partition(rows: &[Vec<BigInt>], r: usize) -> Option<Vec<Vec<usize>>> {
    let mut parts: Vec<Vec<usize>> = Vec::new();
    let column = |i: usize| rows.iter().map(move |row| &row[i]);
    for i in 0..r {
        if column(i).all(Zero::is_zero) {
            return None;
        }
        match parts.iter_mut().find(|p| column(p[0]).eq(column(i))) {
            Some(p) => p.push(i),
            None => parts.push(vec![i]),
        }
    }
    (parts.len() == rows.len()).then_some(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_sums_of_known_roots() {
        // (x - 1)(x - 2)(x - 3) = x^3 - 6x^2 + 11x - 6: p_k = 1 + 2^k + 3^k
        let h: Vec<BigInt> = [-6, 11, -6, 1].iter().map(|&c| BigInt::from(c)).collect();
        let m = BigInt::from(1_000_003);
        let sums = power_sums(&h, 5, &m);
        let expected: Vec<BigInt> = (1..=5u32)
            .map(|k| BigInt::from(1 + 2i64.pow(k) + 3i64.pow(k)))
            .collect();
        assert_eq!(sums, expected);
    }

    #[test]
    fn parts_are_read_from_equal_columns() {
        let rows: Vec<Vec<BigInt>> = [[1, 0, 1, 0, 7], [0, 1, 0, 1, -3]]
            .iter()
            .map(|r| r.iter().map(|&x| BigInt::from(x)).collect())
            .collect();
        assert_eq!(partition(&rows, 4), Some(vec![vec![0, 2], vec![1, 3]]));
        // three parts for two rows: the rows do not span them
        let rows: Vec<Vec<BigInt>> = [[1, 0, 2], [0, 1, 2]]
            .iter()
            .map(|r| r.iter().map(|&x| BigInt::from(x)).collect())
            .collect();
        assert_eq!(partition(&rows, 3), None);
    }
}
