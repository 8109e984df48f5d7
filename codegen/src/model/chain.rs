//! What is derived for a serial chain: the transform of every frame, the end transform, the
//! geometric Jacobian of the tool point and, for a square Jacobian, its determinant's factors.

use super::decl::{ChainDecl, Param, Row};
use crate::cas::{display, print, CasError, Factorization, Matrix, Poly, Symbol};
use crate::kinematics::Convention;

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
    /// The transform of each row of the table (D-H or fixed), in order: made once here for
    /// the emitters and the inverse, which use them again and again.
    pub rows: Vec<Matrix>,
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
    // the elements in order (base, rows, fixed transforms, tool) with the product before each
    let mut elements = Vec::with_capacity(decl.rows.len() + 2);
    if decl.base.is_some() {
        elements.push(fixed(&decl.base)?);
    }
    let rows = super::mechanism::elements(decl)?;
    let mut row_ends = Vec::with_capacity(decl.rows.len());
    for (row, m) in decl.rows.iter().zip(&rows) {
        elements.push(m.clone());
        if matches!(row, Row::Dh(_)) {
            row_ends.push(elements.len());
        }
    }
    if decl.tool.is_some() {
        elements.push(fixed(&decl.tool)?);
    }
    let mut prefixes = vec![Matrix::identity(4)];
    for e in &elements {
        let next = prefixes[prefixes.len() - 1].mul(e)?;
        prefixes.push(next);
    }
    let frames: Vec<Matrix> = row_ends.iter().map(|&k| prefixes[k].clone()).collect();
    let transform = prefixes[elements.len()].clone();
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
    let jacobian = match element_jacobian(&elements, &prefixes, &tool_point, &joints)? {
        Some(j) => j,
        None => geometric_jacobian(&transform, &tool_point, &joints)?,
    };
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
        rows,
        frames,
        transform,
        tool_point,
        jacobian,
        det_rows,
        det_factors,
    })
}

/// `vee((dR/dq) R^T)` of a rotation `R`: the product is skew, so only the three entries that
/// make `omega` are computed, each the dot product of a row of `dR/dq` with a row of `R`.
fn omega_of(r: &Matrix, q: &Symbol) -> Result<[Poly; 3], CasError> {
    let dr = r.diff(q)?;
    let entry = |a: usize, b: usize| Poly::dot((0..3).map(|k| (dr.get(a, k), r.get(b, k))));
    Ok([entry(2, 1), entry(0, 2), entry(1, 0)])
}

/// Column `c` of the Jacobian: `omega`, then `v = dp/dq` of the tool point `p`.
fn set_twist(
    j: &mut Matrix,
    c: usize,
    omega: [Poly; 3],
    p: &[Poly; 3],
    q: &Symbol,
) -> Result<(), CasError> {
    for (row, w) in omega.into_iter().enumerate() {
        j.set(row, c, w);
    }
    for (k, pk) in p.iter().enumerate() {
        j.set(3 + k, c, pk.diff(q)?);
    }
    Ok(())
}

/// The rotation block of a transform.
fn rotation(m: &Matrix) -> Result<Matrix, CasError> {
    m.block(0, 0, 3, 3)
}

/// [`geometric_jacobian`] by the product rule over the elements `E_k` of the chain:
/// `omega = sum_k P_k vee(dR_k/dq R_k^T)`, with `P_k` the rotation before `E_k`. Where every
/// element's rotation is orthogonal exactly, this is `vee(dR/dq R^T)` of the whole rotation
/// in the ring where `cos^2 + sin^2 = 1`, whose canonical form is unique, so the polynomials
/// are the same; but each product is of one element's few terms, and a D-H row's
/// `vee(dR R^T)` is a unit axis, so `omega` is a column of `P_k` with no product at all.
/// `None` when some element's rotation is not orthogonal exactly (a fixed transform written
/// with rounded entries): the whole rotation's derivative then defines `omega`.
fn element_jacobian(
    elements: &[Matrix],
    prefixes: &[Matrix],
    p: &[Poly; 3],
    joints: &[Symbol],
) -> Result<Option<Matrix>, CasError> {
    let rotations = elements
        .iter()
        .map(rotation)
        .collect::<Result<Vec<_>, _>>()?;
    for r in &rotations {
        if r.mul(&r.transpose())? != Matrix::identity(3) {
            return Ok(None);
        }
    }
    let mut j = Matrix::zeros(6, joints.len());
    for (c, q) in joints.iter().enumerate() {
        let mut omega = [Poly::zero(), Poly::zero(), Poly::zero()];
        for (k, r) in rotations.iter().enumerate() {
            if !r.entries().iter().any(|e| e.involves(q)) {
                continue;
            }
            let local = omega_of(r, q)?;
            let before = &prefixes[k];
            for (row, w) in omega.iter_mut().enumerate() {
                for (i, l) in local.iter().enumerate() {
                    if !l.is_zero() {
                        *w = w.add(&before.get(row, i).mul(l));
                    }
                }
            }
        }
        set_twist(&mut j, c, omega, p, q)?;
    }
    Ok(Some(j))
}

/// Column `j`: `omega = vee(dR/dq_j R^T)`, `v = dp/dq_j`. Exact for joints that appear in
/// several cells (coupled joints such as `-theta5`).
pub fn geometric_jacobian(
    t: &Matrix,
    p: &[Poly; 3],
    joints: &[Symbol],
) -> Result<Matrix, CasError> {
    let r = rotation(t)?;
    let mut j = Matrix::zeros(6, joints.len());
    for (c, q) in joints.iter().enumerate() {
        set_twist(&mut j, c, omega_of(&r, q)?, p, q)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The element-wise Jacobian is the whole rotation's, polynomial for polynomial: with
    /// constant angles, a coupled joint (in two rows), a prismatic joint, fixed transforms,
    /// base and tool, in both conventions; and a rotation that is not orthogonal exactly
    /// falls back to the whole rotation's derivative.
    #[test]
    fn element_jacobian_is_the_whole_rotations() {
        let chains = [
            "chain A { convention: distal; columns: theta, d, a, alpha;
               parameters { a2 = 0.4, d4 = 0.4 }
               joints { revolute q1, q2, q3; prismatic d5; revolute q6; }
               base: trans(0, 0, 0.5) * rotz(0.2);
               table { q1, 0, 0, pi/2; q2 - 0.0427, 0, a2, 0; -q2 + q3, 0, 0.02, -pi/2;
                       q1, d4 + d5, 0, 0.3; fixed: roty(-pi/5); q6 + 5*pi/9, 0, 0, 0; }
               tool: rotx(0.3) * trans(0, 0, 0.1); }",
            "chain B { convention: proximal; columns: alpha, a, theta, d;
               joints { revolute q1, q2, q3; }
               table { 0, 0, q1, 0; pi/2, 0.1, q2, 0; 0, 0.3, q3, 0.05; } }",
        ];
        for src in chains {
            let decl = crate::model::parse_declaration(src).unwrap();
            let chain = derive_chain(&decl.chains[0]).unwrap();
            let whole =
                geometric_jacobian(&chain.transform, &chain.tool_point, &chain.joints).unwrap();
            assert_eq!(chain.jacobian, whole, "{src}");
        }
        let skewed = Matrix::from_fn(4, 4, |r, c| match (r, c) {
            (0, 0) | (1, 1) => Poly::constant(crate::cas::number::ratio(7071, 10000)),
            (0, 1) => Poly::constant(crate::cas::number::ratio(-7071, 10000)),
            (1, 0) => Poly::constant(crate::cas::number::ratio(7071, 10000)),
            (r, c) if r == c => Poly::one(),
            _ => Poly::zero(),
        });
        let prefixes = [Matrix::identity(4), skewed.clone()];
        let zero = [Poly::zero(), Poly::zero(), Poly::zero()];
        assert!(element_jacobian(&[skewed], &prefixes, &zero, &[])
            .unwrap()
            .is_none());
    }
}
