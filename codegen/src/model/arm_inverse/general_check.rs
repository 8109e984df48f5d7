//! Whether a reading of the general elimination works on the declared arm: its 12 x 12
//! determinant can vanish identically where axes meet or are parallel (an offset wrist, a
//! 60-degree wrist), which the equations' structure does not show. The check evaluates the
//! elimination once, in `f64`, at a configuration and the declared parameter values, and
//! measures `det M(u)` against the product of its rows' lengths (Hadamard's bound) at a
//! few `u`: identically zero leaves only rounding there.

use super::general::{GeneralInverse, EQUATIONS};
use crate::cas::{CasError, Symbol};
use crate::model::chain::SerialChain;
use rustc_hash::FxHashMap;

/// Below this, `|det M| / prod |rows|` is rounding: the determinant vanishes identically.
const VANISHES: f64 = 1e-9;

/// The largest `|det M(u)| / prod |rows|` over a few `u`, at a fixed configuration and the
/// declared parameters (a parameter without a default at 0.3).
pub(super) fn determinant_size(chain: &SerialChain, g: &GeneralInverse) -> Result<f64, CasError> {
    let mut values: FxHashMap<Symbol, f64> = FxHashMap::default();
    for p in &chain.parameters {
        values.insert(p.symbol.clone(), p.default.unwrap_or(0.3));
    }
    for (k, j) in chain.joints.iter().enumerate() {
        values.insert(j.clone(), 0.37 + 0.91 * k as f64);
    }
    let t = chain.transform.eval(&|s| values.get(s).copied())?;
    for (k, s) in g.pose.iter().enumerate() {
        let (r, c) = if k < 9 { (k / 3, k % 3) } else { (k - 9, 3) };
        values.insert(s.clone(), t[4 * r + c]);
    }
    for (s, v) in g.vector_symbols.iter().zip(&g.vectors) {
        let x = v.eval(&|s| values.get(s).copied())?;
        values.insert(s.clone(), x);
    }
    let lookup = |s: &Symbol| values.get(s).copied();
    let lhs = (g.lhs.iter().map(|p| p.eval(&lookup))).collect::<Result<Vec<f64>, _>>()?;
    let rhs = (g.rhs.iter().map(|p| p.eval(&lookup))).collect::<Result<Vec<f64>, _>>()?;
    // the left null space of the right side's eight non-constant columns, by elimination
    // on [columns | left sides]: the rows left after eight pivots
    let mut rows: Vec<Vec<f64>> = (0..EQUATIONS)
        .map(|k| {
            let mut row: Vec<f64> = rhs[9 * k + 1..9 * k + 9].to_vec();
            let mut left = lhs[27 * k..27 * k + 27].to_vec();
            left[0] -= rhs[9 * k];
            row.extend(left);
            row
        })
        .collect();
    for c in 0..8 {
        let Some(p) = (c..EQUATIONS).max_by(|&i, &j| rows[i][c].abs().total_cmp(&rows[j][c].abs()))
        else {
            return Ok(0.0);
        };
        rows.swap(p, c);
        let pivot = rows[c].clone();
        if pivot[c] == 0.0 {
            continue;
        }
        for row in rows.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, y) in row.iter_mut().zip(&pivot) {
                *x -= f * y;
            }
        }
    }
    let mut largest = 0.0f64;
    for u in [0.3f64, 1.7, -2.2, 2.9] {
        let (su, cu) = u.sin_cos();
        let mut m = vec![vec![0.0; 12]; 12];
        // (1 + t^2) (1, cos, sin) in a half-angle tangent, ascending powers
        let half = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];
        for (r, row) in rows[8..].iter().enumerate() {
            for j in 0..3 {
                for k in 0..3 {
                    let i = 3 * j + k;
                    let c = row[8 + i] + cu * row[8 + 9 + i] + su * row[8 + 18 + i];
                    for (pa, ha) in half[j].iter().enumerate() {
                        for (pb, hb) in half[k].iter().enumerate() {
                            m[r][3 * pa + pb] += c * ha * hb;
                            m[r + 6][3 * (pa + 1) + pb] += c * ha * hb;
                        }
                    }
                }
            }
        }
        let bound: f64 = (m.iter())
            .map(|row| row.iter().map(|x| x * x).sum::<f64>().sqrt())
            .product();
        if bound > 0.0 {
            largest = largest.max(det(m) / bound);
        }
    }
    Ok(largest)
}

/// Whether the determinant of a reading vanishes identically on the declared arm.
pub(super) fn vanishes(chain: &SerialChain, g: &GeneralInverse) -> Result<bool, CasError> {
    let size = determinant_size(chain, g)?;
    Ok(size.is_nan() || size <= VANISHES)
}

/// `|det m|` by elimination with partial pivoting.
fn det(mut m: Vec<Vec<f64>>) -> f64 {
    let n = m.len();
    let mut d = 1.0f64;
    for c in 0..n {
        let Some(p) = (c..n).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs())) else {
            return 0.0;
        };
        m.swap(p, c);
        let pivot = m[c].clone();
        if pivot[c] == 0.0 {
            return 0.0;
        }
        d *= pivot[c].abs();
        for row in m.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, y) in row.iter_mut().zip(&pivot) {
                *x -= f * y;
            }
        }
    }
    d
}
