//! Kinematic building blocks on top of the algebra: Denavit-Hartenberg transforms.

use crate::cas::{canonical, CasError, Expr, Matrix, Poly};

/// The Denavit-Hartenberg convention of a chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Classical: `Rz(theta) Tz(b) Tx(a) Rx(alpha)`.
    Distal,
    /// Modified: `Rx(alpha) Tx(a) Rz(theta) Tz(b)`.
    Proximal,
}

/// One row of a D-H table.
#[derive(Clone, Debug)]
pub struct DhRow {
    /// Offset along z (`b` in the article, `d` elsewhere).
    pub b: Expr,
    /// Rotation about z.
    pub theta: Expr,
    /// Length along x.
    pub a: Expr,
    /// Twist about x.
    pub alpha: Expr,
}

/// The 4x4 homogeneous transform of one D-H row, in canonical form.
pub fn dh_transform(convention: Convention, row: &DhRow) -> Result<Matrix, CasError> {
    // each cell's cosine and sine canonicalized once, then multiplied as polynomials: the
    // products' canonical forms are the same, and a cell's trig expansion is the costly part
    let (ct, st) = (canonical(&row.theta.cos())?, canonical(&row.theta.sin())?);
    let (ca, sa) = (canonical(&row.alpha.cos())?, canonical(&row.alpha.sin())?);
    let (a, b) = (canonical(&row.a)?, canonical(&row.b)?);
    let (z, one) = (Poly::zero(), Poly::one());
    #[rustfmt::skip]
    let entries = match convention {
        Convention::Distal => vec![
            ct.clone(), st.try_mul(&ca)?.neg(), st.try_mul(&sa)?, a.try_mul(&ct)?,
            st.clone(), ct.try_mul(&ca)?, ct.try_mul(&sa)?.neg(), a.try_mul(&st)?,
            z.clone(), sa.clone(), ca.clone(), b.clone(),
            z.clone(), z.clone(), z, one,
        ],
        Convention::Proximal => vec![
            ct.clone(), st.neg(), z.clone(), a,
            st.try_mul(&ca)?, ct.try_mul(&ca)?, sa.neg(), b.try_mul(&sa)?.neg(),
            st.try_mul(&sa)?, ct.try_mul(&sa)?, ca.clone(), b.try_mul(&ca)?,
            z.clone(), z.clone(), z, one,
        ],
    };
    Matrix::new(4, 4, entries)
}

/// The product of the transforms of a whole table.
pub fn chain_transform(convention: Convention, rows: &[DhRow]) -> Result<Matrix, CasError> {
    let mut t = Matrix::identity(4);
    for row in rows {
        t = t.mul(&dh_transform(convention, row)?)?;
    }
    Ok(t)
}

/// A 4x4 matrix of constant expressions (e.g. `C_u^l`), canonicalized.
pub fn constant_transform(entries: &[Expr]) -> Result<Matrix, CasError> {
    Matrix::from_exprs(4, 4, entries)
}

pub(crate) fn identity() -> Vec<Expr> {
    (0..16)
        .map(|k| {
            if k % 5 == 0 {
                Expr::one()
            } else {
                Expr::zero()
            }
        })
        .collect()
}

pub(crate) fn rotation(axis: &str, e: &Expr) -> Vec<Expr> {
    let (c, s) = (e.cos(), e.sin());
    let mut m = identity();
    let (i, j) = match axis {
        "rotx" => (1, 2),
        "roty" => (2, 0),
        _ => (0, 1),
    };
    m[i * 4 + i] = c.clone();
    m[j * 4 + j] = c;
    m[i * 4 + j] = -s.clone();
    m[j * 4 + i] = s;
    m
}

pub(crate) fn mat_mul(a: &[Expr], b: &[Expr]) -> Vec<Expr> {
    (0..16)
        .map(|k| {
            let (r, c) = (k / 4, k % 4);
            Expr::add_all((0..4).map(|i| &a[r * 4 + i] * &b[i * 4 + c]))
        })
        .collect()
}
