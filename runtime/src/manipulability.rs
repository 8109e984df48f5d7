//! Yoshikawa's manipulability of a Jacobian of any shape, branch-free: the measure of a
//! redundant arm's (or a short chain's) distance from its singular set, where a factored
//! determinant of each square minor is out of reach.

use nalgebra::SMatrix;

/// `sqrt(det(J J^T))` for `N >= 6` joints (`|det J|` for six), `sqrt(det(J^T J))` for fewer:
/// the product of the diagonal of the Gram matrix's Cholesky factor. No pivoting is needed
/// (the Gram matrix is positive semi-definite), and a pivot that rounds to zero or below is
/// taken as zero by a select, not a branch: the measure is then zero, never NaN.
pub fn manipulability<const N: usize>(j: &SMatrix<f64, 6, N>) -> f64 {
    const MAX: usize = 6;
    let m = N.min(MAX);
    let mut g = [[0.0f64; MAX]; MAX];
    for a in 0..m {
        for b in 0..=a {
            g[a][b] = if N >= MAX {
                (0..N).map(|k| j[(a, k)] * j[(b, k)]).sum()
            } else {
                (0..6).map(|r| j[(r, a)] * j[(r, b)]).sum()
            };
        }
    }
    // Cholesky, lower triangle in place
    let mut product = 1.0f64;
    for i in 0..m {
        let d = g[i][i] - (0..i).map(|k| g[i][k] * g[i][k]).sum::<f64>();
        let l = d.max(0.0).sqrt();
        let inv = if l > 0.0 { 1.0 / l } else { 0.0 };
        g[i][i] = l;
        for r in i + 1..m {
            g[r][i] = (g[r][i] - (0..i).map(|k| g[r][k] * g[i][k]).sum::<f64>()) * inv;
        }
        product *= l;
    }
    if product.is_nan() {
        0.0
    } else {
        product
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    #[test]
    fn equals_the_square_root_of_the_gram_determinant() {
        let mut s = 1u64;
        for _ in 0..200 {
            let j7 = SMatrix::<f64, 6, 7>::from_fn(|_, _| lcg(&mut s));
            let want = (j7 * j7.transpose()).determinant().sqrt();
            assert!((manipulability(&j7) - want).abs() <= 1e-12 * (1.0 + want));
            let j6 = SMatrix::<f64, 6, 6>::from_fn(|_, _| lcg(&mut s));
            assert!((manipulability(&j6) - j6.determinant().abs()).abs() <= 1e-12);
            let j3 = SMatrix::<f64, 6, 3>::from_fn(|_, _| lcg(&mut s));
            let want = (j3.transpose() * j3).determinant().sqrt();
            assert!((manipulability(&j3) - want).abs() <= 1e-12 * (1.0 + want));
        }
        // rank deficient: a 6x7 with a zero row (no motion in that direction), a 6x3 with a
        // zero column (a joint that moves nothing)
        let mut j7 = SMatrix::<f64, 6, 7>::from_fn(|_, _| lcg(&mut s));
        j7.set_row(4, &SMatrix::<f64, 1, 7>::zeros());
        assert_eq!(manipulability(&j7), 0.0);
        let mut j3 = SMatrix::<f64, 6, 3>::from_fn(|_, _| lcg(&mut s));
        j3.set_column(2, &SMatrix::<f64, 6, 1>::zeros());
        assert_eq!(manipulability(&j3), 0.0);
        assert!(manipulability(&SMatrix::<f64, 6, 7>::zeros()) == 0.0);
        let nan = SMatrix::<f64, 6, 7>::from_element(f64::NAN);
        assert_eq!(manipulability(&nan), 0.0);
    }
}
