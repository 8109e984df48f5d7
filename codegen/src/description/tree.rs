//! A declaration as a numeric tree of joint frames, for the formats that describe robots that
//! way (URDF, MJCF). Each D-H row is its four elementary factors (`rotz(theta) transz(b)
//! transx(a) rotx(alpha)`, or the proximal order); a factor whose cell is `+-q + c` is the
//! motion of joint `q` about or along that factor's axis, after the constant `c`, and every
//! constant between two motions is carried into the next joint's pose. Parameters take their
//! declared defaults.

use crate::cas::{canonical, Expr, Poly, Symbol, SymbolKind};
use crate::kinematics::Convention;
use crate::model::{ChainDecl, Row};
use std::collections::HashMap;

/// A rigid transform, row-major.
pub type M4 = [[f64; 4]; 4];

/// The identity.
pub fn identity() -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

/// `a b`.
pub fn mul(a: &M4, b: &M4) -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

/// A rotation about axis 0 (x), 1 (y) or 2 (z).
pub fn rot(axis: usize, t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    let mut m = identity();
    let (i, j) = [(1, 2), (2, 0), (0, 1)][axis];
    m[i][i] = c;
    m[j][j] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m
}

/// A translation along axis 0 (x), 1 (y) or 2 (z).
pub fn shift(axis: usize, d: f64) -> M4 {
    let mut m = identity();
    m[axis][3] = d;
    m
}

/// One joint of the tree.
#[derive(Clone, Debug)]
pub struct TreeJoint {
    /// The joint variable.
    pub symbol: Symbol,
    /// Whether it moves an earlier joint's variable again (a coupled row, `-theta5`).
    pub repeat: bool,
    /// Revolute (a hinge) or prismatic (a slide).
    pub revolute: bool,
    /// The axis in its own frame: 0 (x) or 2 (z), times `sign`.
    pub axis: usize,
    /// `+1` or `-1`: the joint's coefficient in its cell.
    pub sign: f64,
    /// Its frame in the previous joint's frame (the base's for the first), at zero.
    pub pose: M4,
}

/// The tree: its joints in order (each the child of the one before), where each frame of the
/// declaration sits, and the end.
#[derive(Clone, Debug)]
pub struct Tree {
    /// The joints.
    pub joints: Vec<TreeJoint>,
    /// The frame after each number of table elements: the joint it moves with (`None`: the
    /// base) and its pose in that joint's frame.
    pub frames: Vec<(Option<usize>, M4)>,
    /// The end frame (tool included).
    pub end: (Option<usize>, M4),
}

/// The joint of one cell, `sign * q + c`, or an error where a joint enters otherwise.
fn cell_joint(
    cell: &Expr,
    joints: &[Symbol],
    rotation: bool,
) -> Result<Option<(Symbol, f64)>, String> {
    let p = canonical(cell).map_err(|e| e.to_string())?;
    let mut found = None;
    for j in joints.iter().filter(|j| p.involves(j)) {
        let atom = *Poly::sym(j)
            .atoms()
            .iter()
            .next()
            .ok_or_else(|| "a joint without its atom".to_string())?;
        let coefficients = p.coefficients_in(atom);
        let unit = |q: &crate::cas::Q| q.is_integer() && q.numer().magnitude() == &1u32.into();
        let linear = coefficients.len() == 2
            && coefficients[1].as_constant().is_some_and(|q| unit(&q))
            && !joints.iter().any(|o| coefficients[0].involves(o));
        let fits = (j.kind() == SymbolKind::Revolute) == rotation;
        if !linear || !fits || found.is_some() {
            return Err(format!(
                "joint `{}` enters its cell as `{}`; a joint of a tree is `+-q + c` in one cell (an angle cell for a revolute joint, a length cell for a prismatic one)",
                j.name(),
                crate::cas::print::text(cell)
            ));
        }
        let sign = crate::cas::number::to_f64(&coefficients[1].as_constant().unwrap_or_default());
        found = Some((j.clone(), sign));
    }
    Ok(found)
}

/// The constant part of an angle cell (`+-q + c`, or a constant) from its exact value, reduced
/// modulo `2 pi` before it is rounded: `r pi + s` with rationals `r` and `s` (a large `s`
/// keeps its fraction of a turn); `None` where the cell holds a parameter or another constant.
fn angle_value(cell: &Expr, joints: &[Symbol]) -> Option<f64> {
    let p = canonical(cell).ok()?;
    let pi = crate::cas::AtomId::of(crate::cas::Atom::Pi);
    let joint_atoms: Vec<_> = joints.iter().flat_map(|j| Poly::sym(j).atoms()).collect();
    let (mut of_pi, mut rest) = (crate::cas::Q::from_i64(0), crate::cas::Q::from_i64(0));
    for (m, q) in p.terms() {
        match m.factors() {
            [] => rest = &rest + q,
            [(a, 1)] if *a == pi => of_pi = &of_pi + q,
            [(a, 1)] if joint_atoms.contains(a) => {}
            _ => return None,
        }
    }
    // r pi with r reduced modulo 2, exactly
    let two = crate::cas::Q::from_i64(2);
    let turns = (&of_pi / &two).floor();
    let r = &of_pi - &(&turns * &two);
    Some(
        crate::cas::number::to_f64(&r) * std::f64::consts::PI
            + crate::cas::number::reduced_angle(&rest),
    )
}

/// The parameters' declared defaults: the values the numeric tree is built at.
fn defaults(decl: &ChainDecl) -> HashMap<Symbol, f64> {
    decl.parameters
        .iter()
        .filter_map(|p| p.default.map(|d| (p.symbol.clone(), d)))
        .collect()
}

/// The tree of a declaration.
pub fn tree(decl: &ChainDecl) -> Result<Tree, String> {
    let defaults = defaults(decl);
    let symbols: Vec<Symbol> = decl.joints.iter().map(|j| j.symbol.clone()).collect();
    let value = |e: &Expr| -> Result<f64, String> {
        e.eval(&|s| {
            defaults
                .get(s)
                .copied()
                .or_else(|| symbols.contains(s).then_some(0.0))
        })
        .map_err(|err| format!("{err} (every parameter needs its value here: give it a default)"))
    };
    let matrix = |m: &[Expr]| -> Result<M4, String> {
        let mut out = identity();
        for (k, e) in m.iter().enumerate() {
            out[k / 4][k % 4] = value(e)?;
        }
        Ok(out)
    };
    let mut pending = match &decl.base {
        Some(b) => matrix(b)?,
        None => identity(),
    };
    let mut joints: Vec<TreeJoint> = Vec::new();
    let mut frames = vec![(None, pending)];
    for row in &decl.rows {
        match row {
            Row::Fixed(m) => pending = mul(&pending, &matrix(m)?),
            Row::Dh(cells) => {
                let [b, theta, a, alpha] = &cells.value;
                // (cell, is a rotation, axis) in the order the convention multiplies them
                let factors: [(&Expr, bool, usize); 4] = match decl.convention {
                    Convention::Distal => [
                        (theta, true, 2),
                        (b, false, 2),
                        (a, false, 0),
                        (alpha, true, 0),
                    ],
                    Convention::Proximal => [
                        (alpha, true, 0),
                        (a, false, 0),
                        (theta, true, 2),
                        (b, false, 2),
                    ],
                };
                for (cell, rotation, axis) in factors {
                    let c = if rotation {
                        angle_value(cell, &symbols).map_or_else(|| value(cell), Ok)?
                    } else {
                        value(cell)?
                    };
                    let constant = if rotation {
                        rot(axis, c)
                    } else {
                        shift(axis, c)
                    };
                    pending = mul(&pending, &constant);
                    if let Some((symbol, sign)) = cell_joint(cell, &symbols, rotation)? {
                        let repeat = joints.iter().any(|j| j.symbol == symbol);
                        joints.push(TreeJoint {
                            revolute: symbol.kind() == SymbolKind::Revolute,
                            symbol,
                            repeat,
                            axis,
                            sign,
                            pose: pending,
                        });
                        pending = identity();
                    }
                }
            }
        }
        frames.push((joints.len().checked_sub(1), pending));
    }
    if let Some(t) = &decl.tool {
        pending = mul(&pending, &matrix(t)?);
    }
    Ok(Tree {
        end: (joints.len().checked_sub(1), pending),
        joints,
        frames,
    })
}

/// A frame by name (`base`, `end` or one named in the table): the joint it moves with and its
/// pose there.
pub fn frame(decl: &ChainDecl, tree: &Tree, name: &str) -> Result<(Option<usize>, M4), String> {
    match name {
        "base" => Ok(tree.frames[0]),
        "end" => Ok(tree.end),
        f => decl
            .frames
            .iter()
            .find(|(n, _)| n.value == f)
            .map(|(_, k)| tree.frames[(*k).min(tree.frames.len() - 1)])
            .ok_or_else(|| format!("no frame `{f}`")),
    }
}

/// A point given in a frame's coordinates, in the frame of the joint that frame moves with.
pub fn point(
    decl: &ChainDecl,
    tree: &Tree,
    name: &str,
) -> Result<(Option<usize>, [f64; 3]), String> {
    let p = decl
        .points
        .iter()
        .find(|p| p.name.value == name)
        .ok_or_else(|| format!("no point `{name}`"))?;
    let (joint, pose) = frame(decl, tree, &p.frame.value)?;
    let defaults = defaults(decl);
    let mut local = [0.0; 3];
    for (k, c) in p.coords.iter().enumerate() {
        local[k] = c
            .eval(&|s| defaults.get(s).copied())
            .map_err(|e| format!("point `{name}`: {e}"))?;
    }
    Ok((joint, apply(&pose, local)))
}

/// `m p`.
pub fn apply(m: &M4, p: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| m[r][3] + (0..3).map(|k| m[r][k] * p[k]).sum::<f64>())
}

/// A number as URDF and MJCF write it: the shortest decimal that reads back as the value,
/// with rounding dust (below 1e-15) written as 0.
pub fn num(x: f64) -> String {
    if x.abs() < 1e-15 {
        "0".into()
    } else {
        format!("{x}")
    }
}

/// XML's five escapes, for names and attribute values.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}
