//! The inverse kinematics of a mechanism whose end transform decouples: the orientation
//! fixes the joints before a named frame and the rest is a translation seen from that frame.
//!
//! Two kinds of steps are derived, each checked exactly by the CAS:
//! - spherical: a vector read from the given transform (a row of its rotation, or the
//!   translation seen from a frame divided by a length) equals `M u`, with `M` a constant
//!   orthogonal matrix and `u = (cos b, sin b cos c, sin b sin c)` (or with `sin b` and
//!   `cos b` exchanged) for two joints `b` (polar) and `c` (azimuth);
//! - azimuth: the rotation is `Rz(a) Q'` with `Q'` free of the joint `a`, so `2 cos a` and
//!   `2 sin a` are sums over the three columns, which never vanish together.

use super::decl::{ChainDecl, InverseSource};
use super::elements::{elements, frame_index, relative};
use crate::cas::{collect, CasError, Matrix, Poly, Symbol};

/// `v = M u` for the unit vector `u` of two joint angles (see the module documentation).
#[derive(Clone, Debug)]
pub struct SphericalStep {
    /// The polar angle's joint.
    pub polar: Symbol,
    /// The azimuth's joint.
    pub azimuth: Symbol,
    /// The prismatic joint the translation is divided by (`None` for a rotation row).
    pub radius: Option<Symbol>,
    /// `u[0]` is `cos polar` (else `sin polar`, and `u[1..]` carry `cos polar`).
    pub lone_is_cos: bool,
    /// The row of the rotation read (for an orientation step).
    pub row: Option<usize>,
    /// The frame the translation is seen from (for a translation step).
    pub frame: Option<String>,
    /// The derived entries of the vector read, in the joint variables.
    pub relation: [Poly; 3],
    /// `u` as monomials in the two joints.
    pub basis: [Poly; 3],
    /// `u` in terms of the vector read (`inputs`), before the division by the radius.
    pub unit: [Poly; 3],
    /// The symbols standing for the vector read.
    pub inputs: [Symbol; 3],
}

/// `R = Rz(joint) Q'`: the joint from the columns of `R` and `Q'`.
#[derive(Clone, Debug)]
pub struct AzimuthStep {
    /// The joint the step yields.
    pub joint: Symbol,
    /// `Q' = Rz(joint)^T R`, free of `joint`.
    pub rest: Matrix,
    /// `2 cos joint` and `2 sin joint` in the rotation entries and the earlier joints.
    pub cos2: Poly,
    /// `2 sin joint`, likewise.
    pub sin2: Poly,
    /// Per column `k`: `(|Q'_xy,k|^2, |Q'_xy,k|^2 cos, |Q'_xy,k|^2 sin)`, the one-column
    /// solution, which fails where the weight vanishes.
    pub columns: Vec<[Poly; 3]>,
}

/// One derived inverse step.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // a handful per model, never moved in a loop
pub enum InverseStep {
    /// Spherical angles of a rotation row or of a translation divided by a length.
    Spherical(SphericalStep),
    /// The rotation about the base axis.
    Azimuth(AzimuthStep),
}

/// The declared inverse solution, derived.
#[derive(Clone, Debug)]
pub struct Inverse {
    /// The steps in order.
    pub steps: Vec<InverseStep>,
    /// The symbols standing for the given rotation, `q11 ... q33` row-major.
    pub rotation: [Symbol; 9],
    /// The symbols standing for a translation read in a frame, `rx, ry, rz`.
    pub translation: [Symbol; 3],
}

fn err(msg: String) -> CasError {
    CasError::Unsupported(msg)
}

fn only_involves(p: &Poly, joints: &[Symbol], allowed: &[&Symbol]) -> bool {
    joints
        .iter()
        .all(|j| allowed.contains(&j) || !p.involves(j))
}

struct Fit {
    polar: Symbol,
    azimuth: Symbol,
    lone_is_cos: bool,
    m: [[Poly; 3]; 3],
    basis: [Poly; 3],
}

/// Finds `M` and the roles of `b`, `c` such that `w = M u(polar, azimuth)` exactly.
fn spherical_fit(w: &[Poly; 3], b: &Symbol, c: &Symbol) -> Option<Fit> {
    for (polar, azimuth) in [(b, c), (c, b)] {
        for lone_is_cos in [true, false] {
            let (lone, other) = if lone_is_cos {
                (Poly::cos_of(polar), Poly::sin_of(polar))
            } else {
                (Poly::sin_of(polar), Poly::cos_of(polar))
            };
            let basis = [
                lone.clone(),
                other.mul(&Poly::cos_of(azimuth)),
                other.mul(&Poly::sin_of(azimuth)),
            ];
            let mut m: [[Poly; 3]; 3] = Default::default();
            let mut ok = true;
            for (k, entry) in w.iter().enumerate() {
                match collect(entry, &basis) {
                    Ok(col) if col.recombine() == *entry => {
                        for (j, coef) in col.coefficients.iter().enumerate() {
                            // constant coefficients only: no joint, no remaining trig
                            if coef.involves(polar) || coef.involves(azimuth) {
                                ok = false;
                            }
                            m[k][j] = coef.clone();
                        }
                    }
                    _ => ok = false,
                }
            }
            if !ok || !orthogonal(&m) {
                continue;
            }
            return Some(Fit {
                polar: polar.clone(),
                azimuth: azimuth.clone(),
                lone_is_cos,
                m,
                basis,
            });
        }
    }
    None
}

/// `M M^T = I`, exactly.
fn orthogonal(m: &[[Poly; 3]; 3]) -> bool {
    (0..3).all(|i| {
        (0..3).all(|j| {
            let dot = Poly::dot((0..3).map(|k| (&m[i][k], &m[j][k])));
            if i == j {
                dot.is_one()
            } else {
                dot.is_zero()
            }
        })
    })
}

/// The given end transform's symbols, the chain's joints, its elements and the end rotation
/// they make: what every inverse step reads.
struct Given {
    rotation: [Symbol; 9],
    translation: [Symbol; 3],
    joints: Vec<Symbol>,
    elems: Vec<Matrix>,
    rot: Vec<Poly>,
}

/// A derived step and the joints it solves.
type Derived = (InverseStep, Vec<Symbol>);

/// Derives the declared inverse steps; an error carries the offset of the step it is about.
pub fn derive_inverse(decl: &ChainDecl) -> Result<Inverse, (usize, CasError)> {
    let rotation: [Symbol; 9] =
        std::array::from_fn(|k| Symbol::constant(&format!("q{}{}", k / 3 + 1, k % 3 + 1)));
    let translation = ["rx", "ry", "rz"].map(Symbol::constant);
    let joints: Vec<Symbol> = decl.joints.iter().map(|j| j.symbol.clone()).collect();
    let at_chain = |e: CasError| (decl.name.offset, e);
    for s in rotation.iter().chain(&translation) {
        if decl.parameters.iter().any(|p| p.symbol.name() == s.name())
            || joints.iter().any(|j| j.name() == s.name())
        {
            return Err(at_chain(err(format!(
                "`{}` names the given transform in the inverse solution; rename the chain's `{}`",
                s.name(),
                s.name()
            ))));
        }
    }
    let elems = elements(decl).map_err(at_chain)?;
    let end = relative(decl, &elems, None, Some(decl.rows.len())).map_err(at_chain)?;
    let rot: Vec<Poly> = (0..9).map(|k| end.get(k / 3, k % 3).clone()).collect();
    let given = Given {
        rotation,
        translation,
        joints,
        elems,
        rot,
    };
    let mut known: Vec<Symbol> = Vec::new();
    let mut steps = Vec::new();
    for step in &decl.inverse {
        let names: Vec<&Symbol> = step.unknowns.iter().map(|u| &u.value).collect();
        let list = names
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", ");
        let derived = match (&step.source, names.as_slice()) {
            (InverseSource::Orientation, [b, c]) => row_step(&given, b, c, &list),
            (InverseSource::Orientation, [a]) => azimuth_step(&given, a, &known),
            (InverseSource::Translation(frame), [b, c, l]) => {
                translation_step(decl, &given, &frame.value, [b, c, l], &known)
            }
            _ => Err(err(format!(
                "`{list} from ...` is not an inverse step: expected two joints or one from \
                 `orientation`, or three from `translation FRAME`"
            ))),
        };
        let (derived, solved) = derived.map_err(|e| (step.offset, e))?;
        known.extend(solved);
        steps.push(derived);
    }
    if let Some(j) = given.joints.iter().find(|j| !known.contains(j)) {
        return Err(at_chain(err(format!(
            "the inverse solution does not determine joint `{}`",
            j.name()
        ))));
    }
    Ok(Inverse {
        steps,
        rotation: given.rotation,
        translation: given.translation,
    })
}

/// `b, c from orientation`: the spherical angles of the row of the end rotation that depends
/// on `b` and `c` alone.
fn row_step(given: &Given, b: &Symbol, c: &Symbol, list: &str) -> Result<Derived, CasError> {
    let Given {
        rotation,
        joints,
        rot,
        ..
    } = given;
    let row = (0..3).find(|&r| {
        (0..3).all(|k| only_involves(&rot[3 * r + k], joints, &[b, c]))
            && (0..3).any(|k| rot[3 * r + k].involves(b) || rot[3 * r + k].involves(c))
    });
    let Some(row) = row else {
        return Err(err(format!(
            "no row of the end rotation depends on `{list}` alone"
        )));
    };
    let w = [0, 1, 2].map(|k| rot[3 * row + k].clone());
    let Some(fit) = spherical_fit(&w, b, c) else {
        return Err(err(format!(
            "row {} of the end rotation is not an orthogonal image of spherical \
                 coordinates in `{list}`",
            row + 1
        )));
    };
    let inputs = [0, 1, 2].map(|k| rotation[3 * row + k].clone());
    let unit = transpose_apply(&fit.m, &inputs);
    let solved = vec![fit.polar.clone(), fit.azimuth.clone()];
    let step = InverseStep::Spherical(SphericalStep {
        polar: fit.polar,
        azimuth: fit.azimuth,
        radius: None,
        lone_is_cos: fit.lone_is_cos,
        basis: fit.basis,
        row: Some(row),
        frame: None,
        relation: w,
        unit,
        inputs,
    });
    Ok((step, solved))
}

/// `a from orientation`: the rotation about the base axis, `R = Rz(a) Q'` with `Q'` in the
/// joints solved before.
fn azimuth_step(given: &Given, a: &Symbol, known: &[Symbol]) -> Result<Derived, CasError> {
    let Given {
        rotation,
        joints,
        rot,
        ..
    } = given;
    let (ca, sa) = (Poly::cos_of(a), Poly::sin_of(a));
    // Rz(a)^T R
    let rest = Matrix::from_fn(3, 3, |r, c| match r {
        0 => ca.mul(&rot[c]).add(&sa.mul(&rot[3 + c])),
        1 => ca.mul(&rot[3 + c]).sub(&sa.mul(&rot[c])),
        _ => rot[6 + c].clone(),
    });
    let known_refs: Vec<&Symbol> = known.iter().collect();
    if !rest
        .entries()
        .iter()
        .all(|p| only_involves(p, joints, &known_refs))
    {
        return Err(err(format!(
            "the end rotation is not a rotation by `{}` about the base z axis \
                 followed by one in the joints solved before",
            a.name()
        )));
    }
    let q = |r: usize, c: usize| Poly::sym(&rotation[3 * r + c]);
    let mut columns = Vec::new();
    let (mut cos2, mut sin2) = (Poly::zero(), Poly::zero());
    for c in 0..3 {
        let (x, y) = (rest.get(0, c), rest.get(1, c));
        let weight = x.mul(x).add(&y.mul(y));
        let cos_w = x.mul(&q(0, c)).add(&y.mul(&q(1, c)));
        let sin_w = x.mul(&q(1, c)).sub(&y.mul(&q(0, c)));
        cos2 = cos2.add(&cos_w);
        sin2 = sin2.add(&sin_w);
        columns.push([weight, cos_w, sin_w]);
    }
    let total = columns.iter().fold(Poly::zero(), |acc, c| acc.add(&c[0]));
    if total != Poly::int(2) {
        return Err(err(format!(
            "the rows 1 and 2 of the rotation after `{}` do not have total weight 2",
            a.name()
        )));
    }
    let step = InverseStep::Azimuth(AzimuthStep {
        joint: a.clone(),
        rest,
        cos2,
        sin2,
        columns,
    });
    Ok((step, vec![a.clone()]))
}

/// `b, c, l from translation FRAME`: the end frame a pure translation of `FRAME`, `l` times
/// spherical coordinates in `b` and `c`.
fn translation_step(
    decl: &ChainDecl,
    given: &Given,
    frame: &str,
    [b, c, l]: [&Symbol; 3],
    known: &[Symbol],
) -> Result<Derived, CasError> {
    let Given {
        translation,
        joints,
        elems,
        ..
    } = given;
    let from = frame_index(decl, frame);
    let before = relative(decl, elems, None, from)?;
    let known_refs: Vec<&Symbol> = known.iter().collect();
    if !before
        .entries()
        .iter()
        .all(|p| only_involves(p, joints, &known_refs))
    {
        return Err(err(format!(
            "frame `{}` depends on joints not solved before this step",
            frame
        )));
    }
    let after = relative(decl, elems, from, Some(decl.rows.len()))?;
    for r in 0..3 {
        for k in 0..3 {
            let want = if r == k { Poly::one() } else { Poly::zero() };
            if *after.get(r, k) != want {
                return Err(err(format!(
                    "the end frame is not a pure translation of frame `{}`",
                    frame
                )));
            }
        }
    }
    let t = [0, 1, 2].map(|r| after.get(r, 3).clone());
    let mut w: [Poly; 3] = Default::default();
    let lp = Poly::sym(l);
    for k in 0..3 {
        w[k] = t[k].diff(l)?;
        if w[k].mul(&lp) != t[k] || w[k].involves(l) {
            return Err(err(format!(
                "the translation from frame `{}` is not `{}` times a vector free of it",
                frame,
                l.name()
            )));
        }
    }
    let Some(fit) = spherical_fit(&w, b, c) else {
        return Err(err(format!(
            "the translation from frame `{}` divided by `{}` is not an orthogonal \
                 image of spherical coordinates in the other two unknowns",
            frame,
            l.name()
        )));
    };
    let unit = transpose_apply(&fit.m, translation);
    let solved = vec![fit.polar.clone(), fit.azimuth.clone(), l.clone()];
    let step = InverseStep::Spherical(SphericalStep {
        polar: fit.polar,
        azimuth: fit.azimuth,
        radius: Some(l.clone()),
        lone_is_cos: fit.lone_is_cos,
        basis: fit.basis,
        row: None,
        frame: Some(frame.to_string()),
        relation: t,
        unit,
        inputs: translation.clone(),
    });
    Ok((step, solved))
}

/// `M^T v` for symbols `v`.
fn transpose_apply(m: &[[Poly; 3]; 3], v: &[Symbol; 3]) -> [Poly; 3] {
    std::array::from_fn(|j| {
        let v: [Poly; 3] = std::array::from_fn(|k| Poly::sym(&v[k]));
        Poly::dot((0..3).map(|k| (&m[k][j], &v[k])))
    })
}
