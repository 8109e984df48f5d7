//! What is derived for a serial chain: the transform of every frame, the end transform, the
//! geometric Jacobian of the tool point and, for a square Jacobian, its determinant's factors.

use super::decl::{ChainDecl, Param, Row};
use crate::cas::{display, print, CasError, Factorization, Matrix, Poly, Symbol};
use crate::kinematics::{dh_transform, Convention, DhRow};

/// A derived formula in the article's notation and in LaTeX.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula {
    /// The formula's name (`T14`, `J23`, ...).
    pub name: String,
    /// In the article's notation.
    pub text: String,
    /// In LaTeX.
    pub latex: String,
}

/// A serial chain with everything derived from its declaration, in canonical form.
#[derive(Clone, Debug)]
pub struct SerialChain {
    /// The chain's name.
    pub name: String,
    /// Its declaration.
    pub decl: ChainDecl,
    /// Its D-H convention.
    pub convention: Convention,
    /// The joint variables, in declaration order.
    pub joints: Vec<Symbol>,
    /// The design parameters.
    pub parameters: Vec<Param>,
    /// `base * A1 * ... * Ai` for each row `i`.
    pub frames: Vec<Matrix>,
    /// `base * A1 * ... * An * tool`.
    pub transform: Matrix,
    /// The tool point in the base frame (the end frame's origin when none is declared).
    pub tool_point: [Poly; 3],
    /// `[omega; v]` of the tool point, 6 x joints.
    pub jacobian: Matrix,
    /// The rows of the Jacobian its determinant is taken over: all six for six joints, the rows
    /// that do not vanish identically for fewer (a planar chain); empty when there is none.
    pub det_rows: Vec<usize>,
    /// The determinant of the Jacobian's `det_rows` as factors.
    pub det_factors: Option<Factorization>,
}

fn fixed(entries: &Option<Vec<crate::cas::Expr>>) -> Result<Matrix, CasError> {
    match entries {
        Some(e) => Matrix::from_exprs(4, 4, e),
        None => Ok(Matrix::identity(4)),
    }
}

/// Derives a serial chain from its declaration.
pub fn derive_chain(decl: &ChainDecl) -> Result<SerialChain, CasError> {
    let mut t = fixed(&decl.base)?;
    let mut frames = Vec::with_capacity(decl.rows.len());
    for row in &decl.rows {
        match row {
            Row::Dh(row) => {
                let [b, theta, a, alpha] = row.value.clone();
                t = t.mul(&dh_transform(
                    decl.convention,
                    &DhRow { b, theta, a, alpha },
                )?)?;
                frames.push(t.clone());
            }
            Row::Fixed(m) => t = t.mul(&Matrix::from_exprs(4, 4, m)?)?,
        }
    }
    let transform = t.mul(&fixed(&decl.tool)?)?;
    let local = match &decl.tool_point {
        Some(p) => p
            .iter()
            .map(crate::cas::canonical)
            .collect::<Result<Vec<_>, _>>()?,
        None => vec![Poly::zero(), Poly::zero(), Poly::zero()],
    };
    let tool_point: [Poly; 3] = std::array::from_fn(|r| {
        (0..3).fold(transform.get(r, 3).clone(), |acc, k| {
            acc.add(&transform.get(r, k).mul(&local[k]))
        })
    });
    let joints: Vec<Symbol> = decl.joints.iter().map(|j| j.symbol.clone()).collect();
    let jacobian = geometric_jacobian(&transform, &tool_point, &joints)?;
    let n = joints.len();
    // a chain of fewer than six joints has a determinant where exactly as many rows of its
    // twist do not vanish identically (a planar chain: wz, vx, vy)
    let nonzero: Vec<usize> = (0..6)
        .filter(|&r| (0..n).any(|c| !jacobian.get(r, c).is_zero()))
        .collect();
    let det_rows: Vec<usize> = if n == 6 {
        (0..6).collect()
    } else if nonzero.len() == n {
        nonzero
    } else {
        Vec::new()
    };
    let det_factors = if det_rows.is_empty() {
        None
    } else {
        let square = Matrix::from_fn(n, n, |r, c| jacobian.get(det_rows[r], c).clone());
        Some(square.det_factors()?)
    };
    Ok(SerialChain {
        name: decl.name.value.clone(),
        decl: decl.clone(),
        convention: decl.convention,
        joints,
        parameters: decl.parameters.clone(),
        frames,
        transform,
        tool_point,
        jacobian,
        det_rows,
        det_factors,
    })
}

/// Column `j`: `omega = vee(dR/dq_j R^T)`, `v = dp/dq_j`. Exact for joints that appear in
/// several cells (coupled joints such as `-theta5`).
pub fn geometric_jacobian(
    t: &Matrix,
    p: &[Poly; 3],
    joints: &[Symbol],
) -> Result<Matrix, CasError> {
    let r = t.block(0, 0, 3, 3)?;
    let mut j = Matrix::zeros(6, joints.len());
    for (c, q) in joints.iter().enumerate() {
        // omega^ = (dR/dq) R^T is skew: only the three entries that make omega are computed,
        // each the dot product of a row of dR/dq with a row of R
        let dr = r.diff(q)?;
        let entry = |a: usize, b: usize| {
            (0..3).fold(Poly::zero(), |acc, k| {
                acc.add(&dr.get(a, k).mul(r.get(b, k)))
            })
        };
        j.set(0, c, entry(2, 1));
        j.set(1, c, entry(0, 2));
        j.set(2, c, entry(1, 0));
        for (k, pk) in p.iter().enumerate() {
            j.set(3 + k, c, pk.diff(q)?);
        }
    }
    Ok(j)
}

impl SerialChain {
    /// The formulas of the end transform (3x4), the Jacobian and the determinant factors.
    pub fn formulas(&self) -> Result<Vec<Formula>, CasError> {
        let mut out = Vec::new();
        for r in 0..3 {
            for c in 0..4 {
                out.push(formula(
                    &format!("T{}{}", r + 1, c + 1),
                    self.transform.get(r, c),
                )?);
            }
        }
        for r in 0..6 {
            for c in 0..self.jacobian.cols() {
                out.push(formula(
                    &format!("J{}{}", r + 1, c + 1),
                    self.jacobian.get(r, c),
                )?);
            }
        }
        if let Some(f) = &self.det_factors {
            let e = f.to_expr();
            out.push(Formula {
                name: "det_J".into(),
                text: print::text(&e),
                latex: print::latex(&e),
            });
        }
        Ok(out)
    }
}

/// The display form of `p` as a named formula.
pub fn formula(name: &str, p: &Poly) -> Result<Formula, CasError> {
    let e = display(p)?;
    Ok(Formula {
        name: name.to_string(),
        text: print::text(&e),
        latex: print::latex(&e),
    })
}
