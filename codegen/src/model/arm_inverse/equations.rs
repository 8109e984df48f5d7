//! The equations of an arm: for every split of its elements into `L M R`, the twelve entries
//! of `L^-1 T R^-1 = M`, the squared length of its translation and the translation of its
//! inverse `R T^-1 L = M^-1` (where `M`'s first joint leaves the point it turns about out:
//! a spherical shoulder seen from the tool), each exact on the poses because every element's
//! inverse is checked exactly (and the pose's rotation is one).

use super::poses::{pose_entry, OnPoses};
use crate::cas::number::int;
use crate::cas::{CasError, Matrix, Poly, Symbol};
use crate::model::decl::ChainDecl;
use crate::model::task::{ArmTask, TaskRotation};
use std::rc::Rc;

/// One scalar equation `poly = 0` of a split.
pub(super) struct Equation {
    pub(super) poly: Poly,
    pub(super) source: Source,
    pub(super) length_scaled: bool,
    /// The joints it involves, bit `j` for joint `j` (an arm has six).
    pub(super) joints: u64,
}

/// Where an equation comes from: an entry of a split, or its translation's squared length.
/// Written out only for the steps chosen (an arm has hundreds of equations).
pub(super) struct Source {
    /// The split, `A1^-1 T = A2 A3` (shared by its equations).
    split: Rc<str>,
    /// Which of the split's equations.
    entry: Entry,
}

/// One of a split's scalar equations.
#[derive(Clone, Copy)]
enum Entry {
    /// The entry at a row and column (from 1).
    At(usize, usize),
    /// The squared length of the translation.
    SquaredLength,
    /// A row (from 1) of the translation of the inverse of both sides.
    InverseTranslation(usize),
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.entry {
            Entry::At(r, c) => write!(f, "entry ({r}, {c}) of {}", self.split),
            Entry::SquaredLength => {
                write!(f, "the squared length of the translation of {}", self.split)
            }
            Entry::InverseTranslation(r) => write!(
                f,
                "entry ({r}, 4) of the inverse of both sides of {}",
                self.split
            ),
        }
    }
}

pub(super) fn unsupported(msg: String) -> CasError {
    CasError::Unsupported(msg)
}

/// `[R^T, -R^T t]`, checked to be the inverse exactly.
fn rigid_inverse(m: &Matrix, what: &str) -> Result<Matrix, CasError> {
    let inv = crate::model::chain::rigid_inverse(m);
    let product = inv.mul(m)?;
    if product != Matrix::identity(4) {
        return Err(unsupported(format!(
            "{what} is not a rigid transform exactly (its rotation is not orthogonal), so the \
             inverse kinematics cannot move it across"
        )));
    }
    Ok(inv)
}

/// `|t(E_i ... E_{j-1})|^2` at `[i][j]` for `i <= j`, each from the one before it: for a
/// rigid `M` and the next element `E`,
///     |t(M E)|^2 = |t(M)|^2 - 2 t(M^-1) . t(E) + |t(E)|^2,
///     t((M E)^-1) = R(E)^T t(M^-1) + t(E^-1),
/// products of a long polynomial with an element's short entries, where squaring `t(M E)`
/// multiplies two long ones. The same polynomials: every element's inverse is exact.
///
/// With them, `t((E_i ... E_{j-1})^-1)` at `[i][j]`, which the recurrence computes on the way.
fn squared_lengths(elems: &[Matrix], inverses: &[Matrix]) -> (Vec<Vec<Poly>>, Vec<Vec<[Poly; 3]>>) {
    let n = elems.len();
    let column =
        |m: &Matrix, c: usize| -> [Poly; 3] { std::array::from_fn(|r| m.get(r, c).clone()) };
    let dot = |a: &[Poly; 3], b: &[Poly; 3]| Poly::dot(a.iter().zip(b));
    let zero = || -> [Poly; 3] { std::array::from_fn(|_| Poly::zero()) };
    let mut out = Vec::with_capacity(n + 1);
    let mut backs = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let mut row = vec![Poly::zero(); n + 1];
        let mut back_row = vec![zero(); n + 1];
        // t(M^-1) for M = E_i ... E_{j-1}
        let mut back: [Poly; 3] = zero();
        for j in i..n {
            let (e, inv) = (&elems[j], &inverses[j]);
            let t_e = column(e, 3);
            row[j + 1] = row[j]
                .sub(&dot(&back, &t_e).scale(&int(2)))
                .add(&dot(&t_e, &t_e));
            let t_inv = column(inv, 3);
            back = std::array::from_fn(|r| {
                Poly::dot((0..3).map(|c| (inv.get(r, c), &back[c]))).add(&t_inv[r])
            });
            back_row[j + 1] = back.clone();
        }
        out.push(row);
        backs.push(back_row);
    }
    (out, backs)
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
/// With `inverse_translations`, the translation of each split's inverse as well.
pub(super) fn equations(
    elems: &[Matrix],
    names: &[String],
    pose: &[Symbol; 12],
    inverse_translations: bool,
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
    let (squares, inverse_translations_of_runs) = squared_lengths(elems, &inverses);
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
        // |v|^2 = |t(R)|^2, R rigid
        right_squares[m] = pose_square
            .add(&dot(&pose_back, &v).scale(&int(2)))
            .add(&squares[m][n]);
    }
    // R = E_m ... E_{n-1} for each start m
    let runs = if inverse_translations { n + 1 } else { 0 };
    let mut rights = vec![Matrix::identity(4); runs];
    for m in (0..runs.saturating_sub(1)).rev() {
        rights[m] = elems[m].mul(&rights[m + 1])?;
    }
    // P^T (t(L) - t): the pose's inverse applied to a point
    let pose_rotation_back = |point: &[Poly; 3]| -> [Poly; 3] {
        std::array::from_fn(|j| {
            Poly::dot((0..3).map(|i| (t.get(i, j), &point[i]))).sub(&pose_back[j])
        })
    };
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
        let left_square = &squares[0][k];
        // P^T (t(L) - t), for the translations of the inverses
        let left_back = if inverse_translations {
            pose_rotation_back(&left_t)
        } else {
            std::array::from_fn(|_| Poly::zero())
        };
        let mut middle = Matrix::identity(4);
        for m in k + 1..=n {
            middle = middle.mul(&elems[m - 1])?;
            let lhs = &sides[m];
            // a merged element (`A3 A4`) is inverted as a whole: `(A3 A4)^-1`
            let inverse = |s: &String| {
                if s.contains(' ') {
                    format!("({s})^-1")
                } else {
                    format!("{s}^-1")
                }
            };
            let split: Rc<str> = Rc::from(format!(
                "{}T{} = {}",
                names[..k]
                    .iter()
                    .rev()
                    .map(|s| format!("{} ", inverse(s)))
                    .collect::<String>(),
                names[m..]
                    .iter()
                    .rev()
                    .map(|s| format!(" {}", inverse(s)))
                    .collect::<String>(),
                names[k..m].join(" ")
            ));
            for r in 0..3 {
                for c in 0..4 {
                    let poly = lhs.get(r, c).sub(middle.get(r, c));
                    push(&mut out, poly, (&split, Entry::At(r + 1, c + 1)), c == 3);
                }
            }
            let lhs_square = right_squares[m]
                .sub(&dot(&translation(&t_right[m]), &left_t).scale(&int(2)))
                .add(left_square);
            let poly = lhs_square.sub(&squares[k][m]);
            push(&mut out, poly, (&split, Entry::SquaredLength), true);
            if !inverse_translations {
                continue;
            }
            let inverse_side = inverse_translation(&rights[m], &left_back);
            let middle_inverse = &inverse_translations_of_runs[k][m];
            for (r, (side, mid)) in inverse_side.iter().zip(middle_inverse).enumerate() {
                let entry = Entry::InverseTranslation(r + 1);
                push(&mut out, side.sub(mid), (&split, entry), true);
            }
        }
    }
    Ok(out)
}

/// `poly = 0` from `split`'s `entry`, unless `poly` is zero identically.
fn push(out: &mut Vec<Equation>, poly: Poly, (split, entry): (&Rc<str>, Entry), scaled: bool) {
    if !poly.is_zero() {
        out.push(Equation {
            poly,
            source: Source {
                split: split.clone(),
                entry,
            },
            length_scaled: scaled,
            joints: 0,
        });
    }
}

/// The translation of `R T^-1 L` from `R` and `w = P^T (t(L) - t)`, the pose's inverse
/// applied to `L`'s origin: `R(R) w + t(R)`. Linear in the pose where the entries of
/// `(L^-1 T R^-1)^-1` squared out would carry products of rotation entries.
fn inverse_translation(right: &Matrix, w: &[Poly; 3]) -> [Poly; 3] {
    std::array::from_fn(|r| {
        Poly::dot((0..3).map(|c| (right.get(r, c), &w[c]))).add(right.get(r, 3))
    })
}

/// The equations on the poses of a task short of the whole pose, reading only what it
/// controls ([`ArmTask::readable`]): each entry it does not read is replaced by its value where
/// that is the same on every pose the arm reaches (a constant, as `r33 = -1` for a SCARA; for
/// the yaw, `r12` and `r22` by the x axis's entries they equal up to sign), and an equation
/// that still reads another entry is dropped. The equations left hold on every pose whose
/// controlled part the arm reaches, whatever the rest of it.
pub(super) fn on_task(
    all: Vec<Equation>,
    task: &ArmTask,
    pose: &[Symbol; 12],
    fk: &Matrix,
    joints: &[Symbol],
) -> Result<Vec<Equation>, CasError> {
    let readable = task.readable();
    let mut values: Vec<(usize, Poly)> = Vec::new();
    if task.rotation == TaskRotation::Yaw {
        let sigma = yaw_sign(fk)?;
        values.push((1, Poly::sym(&pose[3]).scale(&int(-sigma))));
        values.push((4, Poly::sym(&pose[0]).scale(&int(sigma))));
    }
    for (k, &read) in readable.iter().enumerate() {
        let entry = pose_entry(fk, k);
        let fixed = !joints.iter().any(|j| entry.involves(j));
        if !read && fixed && !values.iter().any(|(j, _)| *j == k) {
            values.push((k, entry.clone()));
        }
    }
    let substitution = OnPoses::substituting(pose, values);
    let mut out = Vec::with_capacity(all.len());
    for e in all {
        let poly = substitution.apply(&e.poly)?;
        let unread = (0..12).any(|k| !readable[k] && poly.involves(&pose[k]));
        if !poly.is_zero() && !unread {
            out.push(Equation { poly, ..e });
        }
    }
    Ok(out)
}

/// `r33` (`1` or `-1`) of an arm whose end frame's z axis is along the base's on every pose,
/// with `r12 = -r33 r21` and `r22 = r33 r11` there (checked exactly), or why the yaw is no
/// task of this arm.
fn yaw_sign(fk: &Matrix) -> Result<i64, CasError> {
    let r = |k: usize| pose_entry(fk, k);
    let sigma = if r(8).is_one() {
        1
    } else if r(8).is_negation_of(&Poly::one()) {
        -1
    } else {
        0
    };
    let vertical = sigma != 0 && [2, 5, 6, 7].iter().all(|&k| r(k).is_zero());
    let block = vertical
        && r(1).add(&r(3).scale(&int(sigma))).is_zero()
        && r(4).sub(&r(0).scale(&int(sigma))).is_zero();
    if !block {
        return Err(unsupported(
            "a yaw task needs the end frame's z axis along the base's z axis on every pose \
             (`r13 = r23 = r31 = r32 = 0`, `r33 = 1` or `-1`): the yaw is then the azimuth of \
             its x axis; turn the end frame with a `tool` transform, or declare another task"
                .into(),
        ));
    }
    Ok(sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recurrence gives the squared length of every run of elements and the translation
    /// of its inverse, computed directly,
    /// on an arm with offsets, a constant twist that is no multiple of `pi/12` and a prismatic
    /// joint.
    #[test]
    fn squared_lengths_are_the_squares_of_the_translations() {
        let src = "chain Offsets {
            convention: distal;
            columns: theta, d, a, alpha;
            parameters { a2 = 0.4, d3 = 0.15, d4 = 0.43 }
            joints { revolute q1, q2, q3; prismatic q4; revolute q5; }
            table {
                q1, 0.2, 0.1, pi/2;
                q2 + 0.3, 0, a2, 0.3;
                q3, d3, 0.02, -pi/2;
                0, q4, 0, pi/5;
                q5, d4, a2, 0;
            }
        }";
        let decl = crate::model::parse_declaration(src).unwrap();
        let elems = crate::model::elements::elements(&decl.chains[0]).unwrap();
        let inverses: Vec<Matrix> = elems
            .iter()
            .map(|e| rigid_inverse(e, "element").unwrap())
            .collect();
        let (squares, backs) = squared_lengths(&elems, &inverses);
        for (i, row) in squares.iter().enumerate() {
            let mut run = Matrix::identity(4);
            assert!(row[i].is_zero());
            for (j, e) in elems.iter().enumerate().skip(i) {
                run = run.mul(e).unwrap();
                let t: Vec<&Poly> = (0..3).map(|r| run.get(r, 3)).collect();
                let direct = Poly::dot(t.iter().copied().zip(t.iter().copied()));
                assert_eq!(row[j + 1], direct, "elements {i}..{j}");
                // and the translation of the run's inverse, -R^T t
                for (c, back) in backs[i][j + 1].iter().enumerate() {
                    let direct = Poly::dot((0..3).map(|r| (run.get(r, c), run.get(r, 3)))).neg();
                    assert_eq!(*back, direct, "the inverse of elements {i}..{j}, row {c}");
                }
            }
        }
    }
}
