//! The equations of an arm: for every split of its elements into `L M R`, the twelve entries
//! of `L^-1 T R^-1 = M` and the squared length of its translation, each exact on the poses
//! because every element's inverse is checked exactly (and the pose's rotation is one).

use crate::cas::number::int;
use crate::cas::{CasError, Matrix, Poly, Symbol};
use crate::model::decl::ChainDecl;

/// One scalar equation `poly = 0` of a split.
pub(super) struct Equation {
    pub(super) poly: Poly,
    pub(super) source: String,
    pub(super) length_scaled: bool,
    /// Whether it involves each joint.
    pub(super) joints: Vec<bool>,
}

pub(super) fn unsupported(msg: String) -> CasError {
    CasError::Unsupported(msg)
}

/// `[R^T, -R^T t]`, checked to be the inverse exactly.
fn rigid_inverse(m: &Matrix, what: &str) -> Result<Matrix, CasError> {
    let mut inv = Matrix::identity(4);
    for r in 0..3 {
        for c in 0..3 {
            inv.set(r, c, m.get(c, r).clone());
        }
        let t = Poly::dot((0..3).map(|k| (m.get(k, r), m.get(k, 3)))).neg();
        inv.set(r, 3, t);
    }
    let product = inv.mul(m)?;
    if product != Matrix::identity(4) {
        return Err(unsupported(format!(
            "{what} is not a rigid transform exactly (its rotation is not orthogonal), so the \
             inverse kinematics cannot move it across"
        )));
    }
    Ok(inv)
}

/// Names for the pose symbols that no joint or parameter uses.
pub(super) fn pose_symbols(decl: &ChainDecl) -> [Symbol; 12] {
    let taken = |n: &str| {
        decl.parameters.iter().any(|p| p.symbol.name() == n)
            || decl.joints.iter().any(|j| j.symbol.name() == n)
    };
    let mut prefix = String::from("pose_");
    while (0..12).any(|k| taken(&format!("{prefix}{}", pose_name(k)))) {
        prefix.push('_');
    }
    std::array::from_fn(|k| Symbol::constant(&format!("{prefix}{}", pose_name(k))))
}

fn pose_name(k: usize) -> String {
    if k < 9 {
        format!("r{}{}", k / 3 + 1, k % 3 + 1)
    } else {
        ["x", "y", "z"][k - 9].to_string()
    }
}

/// Every equation of every split of the elements.
pub(super) fn equations(
    elems: &[Matrix],
    names: &[String],
    pose: &[Symbol; 12],
) -> Result<Vec<Equation>, CasError> {
    let n = elems.len();
    let t = Matrix::from_fn(4, 4, |r, c| match (r, c) {
        (3, 3) => Poly::one(),
        (3, _) => Poly::zero(),
        (r, 3) => Poly::sym(&pose[9 + r]),
        (r, c) => Poly::sym(&pose[3 * r + c]),
    });
    let inverses = elems
        .iter()
        .zip(names)
        .map(|(e, name)| rigid_inverse(e, name))
        .collect::<Result<Vec<_>, _>>()?;
    // T R^-1 for each start m of R
    let mut t_right = vec![t.clone(); n + 1];
    for m in (0..n).rev() {
        t_right[m] = t_right[m + 1].mul(&inverses[m])?;
    }
    let translation = |m: &Matrix| {
        [
            m.get(0, 3).clone(),
            m.get(1, 3).clone(),
            m.get(2, 3).clone(),
        ]
    };
    let dot = |a: &[Poly; 3], b: &[Poly; 3]| Poly::dot(a.iter().zip(b));
    // |t(L^-1 X)|^2 = |t(X) - t(L)|^2 for a rigid L (every element's inverse is checked), so
    // the squared length of each split's left side comes from |t(X)|^2 once per right end,
    // |t(L)|^2 once per left end and one dot product.
    //
    // For X = T R^-1, t(X) = t + P v with P, t the pose's rotation and translation and v the
    // translation of R^-1. On a pose, P is a rotation, so
    //     |t(X)|^2 = |t|^2 + 2 (P^T t) . v + |v|^2:
    // the pose enters linearly, where squaring t(X) term by term would carry `v^T P^T P v`
    // (every product of two rotation entries) into the equation and its coefficients
    let pose_t = translation(&t);
    let pose_square = dot(&pose_t, &pose_t);
    // P^T t: the pose's translation in the end frame
    let pose_back: [Poly; 3] =
        std::array::from_fn(|j| Poly::dot((0..3).map(|i| (t.get(i, j), &pose_t[i]))));
    let mut right_inverse = Matrix::identity(4);
    let mut right_squares = vec![Poly::zero(); n + 1];
    for m in (0..=n).rev() {
        if m < n {
            right_inverse = right_inverse.mul(&inverses[m])?;
        }
        let v = translation(&right_inverse);
        right_squares[m] = pose_square
            .add(&dot(&pose_back, &v).scale(&int(2)))
            .add(&dot(&v, &v));
    }
    let mut out = Vec::new();
    let mut left = Matrix::identity(4);
    // `L^-1 T R^-1` for the current left end, for each right end: moving the left end on is
    // one product with a single element's inverse, whose entries are short
    let mut sides = t_right.clone();
    for k in 0..n {
        if k > 0 {
            left = left.mul(&elems[k - 1])?;
            for side in &mut sides[k + 1..] {
                *side = inverses[k - 1].mul(side)?;
            }
        }
        let left_t = translation(&left);
        let left_square = dot(&left_t, &left_t);
        let mut middle = Matrix::identity(4);
        for m in k + 1..=n {
            middle = middle.mul(&elems[m - 1])?;
            let lhs = &sides[m];
            let split = format!(
                "{}T{} = {}",
                names[..k]
                    .iter()
                    .rev()
                    .map(|s| format!("{s}^-1 "))
                    .collect::<String>(),
                names[m..]
                    .iter()
                    .rev()
                    .map(|s| format!(" {s}^-1"))
                    .collect::<String>(),
                names[k..m].join(" ")
            );
            for r in 0..3 {
                for c in 0..4 {
                    let poly = lhs.get(r, c).sub(middle.get(r, c));
                    if !poly.is_zero() {
                        out.push(Equation {
                            poly,
                            source: format!("entry ({}, {}) of {split}", r + 1, c + 1),
                            length_scaled: c == 3,
                            joints: Vec::new(),
                        });
                    }
                }
            }
            let middle_t = translation(&middle);
            let lhs_square = right_squares[m]
                .sub(&dot(&translation(&t_right[m]), &left_t).scale(&int(2)))
                .add(&left_square);
            let poly = lhs_square.sub(&dot(&middle_t, &middle_t));
            if !poly.is_zero() {
                out.push(Equation {
                    poly,
                    source: format!("the squared length of the translation of {split}"),
                    length_scaled: true,
                    joints: Vec::new(),
                });
            }
        }
    }
    Ok(out)
}
