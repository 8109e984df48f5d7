//! What is derived for a serial chain: the transform of every frame, the end transform, the
//! geometric Jacobian of the tool point and, for a square Jacobian, its determinant's factors.

use super::decl::{ChainDecl, Param, Row};
use crate::cas::{
    display, print, Atom, AtomId, CasError, Factorization, Matrix, OpaqueFn, Poly, Symbol,
};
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
    /// As Python source for SymPy's `parse_expr` (symbols by their declared names).
    pub sympy: String,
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
    let rows = super::elements::elements(decl)?;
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
    // `orthogonal`: every element's rotation is orthogonal exactly (checked by the element-wise
    // Jacobian, which needs it)
    let (jacobian, orthogonal) = match element_jacobian(&elements, &prefixes, &tool_point, &joints)?
    {
        Some(j) => (j, true),
        None => (geometric_jacobian(&transform, &tool_point, &joints)?, false),
    };
    let n = joints.len();
    // a chain of fewer than six joints has a determinant over the rows of its declared task,
    // or where exactly as many rows of its twist do not vanish identically (a planar chain:
    // wz, vx, vy)
    let nonzero = super::task::nonvanishing_rows(&jacobian);
    let declared = match &decl.task {
        Some(_) if decl.legs.is_empty() => Some(super::task::chain_task(decl, &jacobian)?),
        _ => None,
    };
    let det_rows: Vec<usize> = if let Some(task) = &declared {
        task.det_rows()
    } else if n == 6 {
        (0..6).collect()
    } else if nonzero.len() == n {
        nonzero
    } else {
        Vec::new()
    };
    let det_factors = if det_rows.is_empty() {
        None
    } else {
        let twists = if n == 6 && orthogonal {
            middle_frame_twists(&elements, &joints)?
        } else {
            None
        };
        let square = match twists {
            Some(t) => t,
            None => task_rows(&jacobian, &transform, &det_rows),
        };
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

/// The rows `rows` of the Jacobian (of [`super::decl::DET_ROW_NAMES`]): those of the twist,
/// and the end frame's angular velocity about its own x and y axes (`R^T omega`, a
/// direction task's), square.
fn task_rows(jacobian: &Matrix, transform: &Matrix, rows: &[usize]) -> Matrix {
    let n = jacobian.cols();
    let mut m = Matrix::zeros(rows.len(), n);
    for (r, &row) in rows.iter().enumerate() {
        for c in 0..n {
            let entry = match row {
                0..6 => jacobian.get(row, c).clone(),
                // column `row - 6` of R dotted with omega
                _ => Poly::dot((0..3).map(|k| (transform.get(k, row - 6), jacobian.get(k, c)))),
            };
            m.set(r, c, entry);
        }
    }
    m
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

/// The joints' twists in a frame in the middle of the chain, about its origin: column `q` is
/// `sum_k Ad(A_k) xi_k` over the elements `E_k` that move with `q`, where `A_k` is the
/// transform from the middle frame to the one before `E_k` and `xi_k = vee(dE_k/dq E_k^-1)`
/// is the element's own twist. These are the Jacobian's columns times `Ad(M^-1) [I 0; [p]x I]`
/// (`M` the middle frame, `p` the tool point), a matrix of determinant 1 where every rotation
/// is orthogonal exactly, so their determinant is the Jacobian's, polynomial for polynomial
/// (the canonical form is unique where each angle's only relation is `c^2 + s^2 = 1`);
/// but each entry is a product of the few elements between its joint and the middle frame,
/// where the Jacobian's run over the whole chain (the offset arm's determinant took 60% of
/// its expansion). The caller has checked every rotation orthogonal exactly (as the
/// element-wise Jacobian does). `None` where an opaque atom other than a constant angle's
/// sine or cosine occurs (its canonical form need not be unique), or no element moves.
fn middle_frame_twists(elements: &[Matrix], joints: &[Symbol]) -> Result<Option<Matrix>, CasError> {
    let moves = |e: &Matrix, q: &Symbol| e.entries().iter().any(|p| p.involves(q));
    let Some(middle) = joints
        .get(joints.len() / 2)
        .and_then(|q| elements.iter().position(|e| moves(e, q)))
    else {
        return Ok(None);
    };
    // atoms whose canonical forms are unique: symbols, their sines and cosines, radicals, pi,
    // and the sine and cosine of a constant (an angle of its own, `c^2 + s^2 = 1`)
    let plain = |a: AtomId| match &*a.atom() {
        Atom::Opaque(OpaqueFn::Sin | OpaqueFn::Cos, _) => !joints.iter().any(|q| a.involves(q)),
        Atom::Opaque(..) => false,
        _ => true,
    };
    let all_plain = elements
        .iter()
        .flat_map(Matrix::entries)
        .all(|p| p.distinct_atoms().into_iter().all(plain));
    if !all_plain {
        return Ok(None);
    }
    // A_k: forward products from the middle frame, inverse products back from it
    let mut from_middle: Vec<Matrix> = vec![Matrix::identity(4); elements.len()];
    for k in middle + 1..elements.len() {
        from_middle[k] = from_middle[k - 1].mul(&elements[k - 1])?;
    }
    for k in (0..middle).rev() {
        from_middle[k] = from_middle[k + 1].mul(&rigid_inverse(&elements[k]))?;
    }
    let column =
        |m: &Matrix, c: usize| -> [Poly; 3] { std::array::from_fn(|r| m.get(r, c).clone()) };
    let mut twists = Matrix::zeros(6, joints.len());
    for (c, q) in joints.iter().enumerate() {
        let mut twist: [Poly; 6] = std::array::from_fn(|_| Poly::zero());
        for (e, a) in elements.iter().zip(&from_middle) {
            if !moves(e, q) {
                continue;
            }
            // the element's own twist: vee(dR R^T), and dt - omega x t
            let omega = omega_of(&rotation(e)?, q)?;
            let t = column(e, 3);
            let dt: Vec<Poly> = t.iter().map(|x| x.diff(q)).collect::<Result<_, _>>()?;
            let turn = cross(&omega, &t);
            let v: [Poly; 3] = std::array::from_fn(|r| dt[r].sub(&turn[r]));
            // Ad(A): [R omega; R v + t_A x (R omega)]
            let rotate = |x: &[Poly; 3]| -> [Poly; 3] {
                std::array::from_fn(|r| Poly::dot((0..3).map(|k| (a.get(r, k), &x[k]))))
            };
            let (w, rv) = (rotate(&omega), rotate(&v));
            let shift = cross(&column(a, 3), &w);
            for r in 0..3 {
                twist[r] = twist[r].add(&w[r]);
                twist[3 + r] = twist[3 + r].add(&rv[r].add(&shift[r]));
            }
        }
        for (r, x) in twist.into_iter().enumerate() {
            twists.set(r, c, x);
        }
    }
    Ok(Some(twists))
}

/// `a x b`.
fn cross(a: &[Poly; 3], b: &[Poly; 3]) -> [Poly; 3] {
    let term = |i: usize, j: usize| a[i].mul(&b[j]).sub(&a[j].mul(&b[i]));
    [term(1, 2), term(2, 0), term(0, 1)]
}

/// `[R^T, -R^T t]`: the inverse of a transform whose rotation is orthogonal exactly.
pub(super) fn rigid_inverse(m: &Matrix) -> Matrix {
    let mut inv = Matrix::identity(4);
    for r in 0..3 {
        for c in 0..3 {
            inv.set(r, c, m.get(c, r).clone());
        }
        inv.set(
            r,
            3,
            Poly::dot((0..3).map(|k| (m.get(k, r), m.get(k, 3)))).neg(),
        );
    }
    inv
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
                sympy: print::sympy(&e),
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
        sympy: print::sympy(&e),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The twists in the middle frame have the Jacobian's determinant, polynomial for
    /// polynomial: with constant angles (a shoulder offset, a flange turn, a tilted tool), a
    /// base, a fixed transform, a prismatic joint and a coupled one, in both conventions; and a
    /// chain with an opaque atom other than a constant angle's keeps the Jacobian.
    #[test]
    fn middle_frame_twists_have_the_jacobians_determinant() {
        let chains = [
            "chain A { convention: distal; columns: theta, d, a, alpha;
               parameters { a2 = 0.4318, a3 = 0.0203, d3 = 0.15, d4 = 0.43 }
               joints { revolute q1, q2, q3, q4, q5, q6; }
               table { q1, 0, 0, pi/2; q2 - 0.0427, 0, a2, 0; q3, d3, a3, -pi/2;
                       q4, d4, 0, pi/2; q5, 0, 0, -pi/2; q6 + 5*pi/9, 0, 0, 0; }
               tool: rotx(0.3) * trans(0, 0, 0.1); }",
            "chain B { convention: proximal; columns: alpha, a, theta, d;
               parameters { l1 = 0.3, l2 = 0.25 }
               joints { revolute q1, q2, q3; prismatic d4; revolute q5, q6; }
               base: trans(0, 0, 0.5) * rotz(0.2);
               table { 0, 0, q1, 0.1; pi/2, 0.05, q2, 0; 0, l1, -q2 + q3, 0;
                       -pi/2, 0, 0.4, d4; fixed: roty(-pi/5); pi/2, 0, q5, l2;
                       -pi/2, 0.02, q6, 0; } }",
        ];
        for src in chains {
            let decl = crate::model::parse_declaration(src).unwrap();
            let chain = derive_chain(&decl.chains[0]).unwrap();
            let mut elements = Vec::new();
            if decl.chains[0].base.is_some() {
                elements.push(fixed(&decl.chains[0].base).unwrap());
            }
            elements.extend(crate::model::elements::elements(&decl.chains[0]).unwrap());
            if decl.chains[0].tool.is_some() {
                elements.push(fixed(&decl.chains[0].tool).unwrap());
            }
            let twists = middle_frame_twists(&elements, &chain.joints)
                .unwrap()
                .expect("every atom is plain");
            assert_ne!(twists, chain.jacobian, "{src}");
            assert_eq!(
                twists.det().unwrap(),
                chain.jacobian.det().unwrap(),
                "{src}"
            );
        }
        let opaque = "chain C { convention: distal; columns: theta, d, a, alpha;
            parameters { l = 0.4 }
            joints { revolute q1, q2; }
            table { q1, 0, sqrt(l), 0; q2, 0, l, 0; } }";
        let decl = crate::model::parse_declaration(opaque).unwrap();
        let elements = crate::model::elements::elements(&decl.chains[0]).unwrap();
        let joints: Vec<Symbol> = decl.chains[0]
            .joints
            .iter()
            .map(|j| j.symbol.clone())
            .collect();
        assert!(middle_frame_twists(&elements, &joints).unwrap().is_none());
    }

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
