//! Kinematic building blocks on top of the algebra: Denavit-Hartenberg transforms.

use crate::cas::{CasError, Expr, Matrix};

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
    let (ct, st) = (row.theta.cos(), row.theta.sin());
    let (ca, sa) = (row.alpha.cos(), row.alpha.sin());
    let (a, b) = (&row.a, &row.b);
    let z = Expr::zero();
    let one = Expr::one();
    #[rustfmt::skip]
    let entries = match convention {
        Convention::Distal => vec![
            ct.clone(), -(&st * &ca), &st * &sa, a * &ct,
            st.clone(), &ct * &ca, -(&ct * &sa), a * &st,
            z.clone(), sa.clone(), ca.clone(), b.clone(),
            z.clone(), z.clone(), z.clone(), one,
        ],
        Convention::Proximal => vec![
            ct.clone(), -st.clone(), z.clone(), a.clone(),
            &st * &ca, &ct * &ca, -sa.clone(), -(b * &sa),
            &st * &sa, &ct * &sa, ca.clone(), b * &ca,
            z.clone(), z.clone(), z.clone(), one,
        ],
    };
    Matrix::from_exprs(4, 4, &entries)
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
