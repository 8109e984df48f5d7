//! URDF out: a serial chain's declaration as a URDF robot, for ROS, MoveIt, Pinocchio, PyBullet
//! or any other tool that reads one. Each D-H row becomes a joint about (or along) its `z`
//! axis, the constant part of the row before the joint its `origin`, the rest carried into the
//! next one; fixed transforms, the base and the tool fold into the origins (the tool as a fixed
//! joint to a `tool` link). Parameters take their declared defaults.

use crate::cas::{canonical, Expr, Poly, Symbol, SymbolKind};
use crate::kinematics::Convention;
use crate::model::{ChainDecl, Row};
use std::collections::HashMap;
use std::fmt::Write;

type M4 = [[f64; 4]; 4];

fn identity() -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

fn mul(a: &M4, b: &M4) -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

fn rot(axis: usize, t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    let mut m = identity();
    let (i, j) = [(1, 2), (2, 0), (0, 1)][axis];
    m[i][i] = c;
    m[j][j] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m
}

fn trans(x: f64, y: f64, z: f64) -> M4 {
    let mut m = identity();
    m[0][3] = x;
    m[1][3] = y;
    m[2][3] = z;
    m
}

/// `origin xyz rpy` of a rigid transform (URDF's `R = Rz(yaw) Ry(pitch) Rx(roll)`).
fn origin(m: &M4) -> ([f64; 3], [f64; 3]) {
    let xyz = [m[0][3], m[1][3], m[2][3]];
    let cp = (m[0][0] * m[0][0] + m[1][0] * m[1][0]).sqrt();
    let pitch = (-m[2][0]).atan2(cp);
    let (roll, yaw) = if cp > 1e-12 {
        (m[2][1].atan2(m[2][2]), m[1][0].atan2(m[0][0]))
    } else {
        // pitch = +-pi/2: only roll - yaw (or roll + yaw) is defined; take yaw = 0
        ((-m[1][2]).atan2(m[1][1]), 0.0)
    };
    (xyz, [roll, pitch, yaw])
}

/// A number as URDF writes it: the shortest decimal that reads back as the value, with
/// signed zeros and rounding dust (below 1e-15) written as 0.
fn num(x: f64) -> String {
    if x.abs() < 1e-15 {
        "0".into()
    } else {
        format!("{x}")
    }
}

fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// XML's five escapes, for names and attribute values.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// The joint of a D-H row, with `cell = sign * joint + constant`: which cell, the sign, the
/// joint; an error where a joint enters otherwise (URDF has no coupled joints).
fn row_joint(cells: &[Expr; 4], joints: &[Symbol]) -> Result<Option<(usize, f64, Symbol)>, String> {
    let mut found = None;
    for (k, cell) in cells.iter().enumerate() {
        let p = canonical(cell).map_err(|e| e.to_string())?;
        for j in joints {
            if !p.involves(j) {
                continue;
            }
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
            let column_fits = matches!(
                (k, j.kind()),
                (1, SymbolKind::Revolute) | (0, SymbolKind::Prismatic)
            );
            if !linear || !column_fits || found.is_some() {
                return Err(format!(
                    "joint `{}` enters its row as `{}`; URDF takes a row with one joint, as `theta = +-q + c` (revolute) or `d = +-q + c` (prismatic)",
                    j.name(),
                    crate::cas::print::text(cell)
                ));
            }
            let sign =
                crate::cas::number::to_f64(&coefficients[1].as_constant().unwrap_or_default());
            found = Some((k, sign, j.clone()));
        }
    }
    Ok(found)
}

/// The chain as a URDF robot; parameters without a default are an error.
pub fn chain_urdf(decl: &ChainDecl) -> Result<String, String> {
    if !decl.legs.is_empty() {
        return Err(
            "it has legs, and URDF describes trees: a closed-loop mechanism does not fit".into(),
        );
    }
    let defaults: HashMap<Symbol, f64> = decl
        .parameters
        .iter()
        .filter_map(|p| p.default.map(|d| (p.symbol.clone(), d)))
        .collect();
    let joints: Vec<Symbol> = decl.joints.iter().map(|j| j.symbol.clone()).collect();
    let value = |e: &Expr| -> Result<f64, String> {
        e.eval(&|s| {
            defaults
                .get(s)
                .copied()
                .or_else(|| joints.contains(s).then_some(0.0))
        })
        .map_err(|err| format!("{err} (URDF needs every parameter's value: give it a default)"))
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
    let mut xml = String::new();
    let name = escape(&decl.name.value);
    let _ = writeln!(xml, "<?xml version=\"1.0\"?>");
    let _ = writeln!(xml, "<!-- chain {name}, written by codegen::emit::urdf -->");
    let _ = writeln!(xml, "<robot name=\"{name}\">");
    let _ = writeln!(xml, "  <link name=\"base\"/>");
    let mut parent = "base".to_string();
    let mut seen: Vec<Symbol> = Vec::new();
    for (index, row) in decl.rows.iter().enumerate() {
        let cells = match row {
            Row::Fixed(m) => {
                pending = mul(&pending, &matrix(m)?);
                continue;
            }
            Row::Dh(cells) => &cells.value,
        };
        let (b, theta, a, alpha) = (&cells[0], &cells[1], &cells[2], &cells[3]);
        let found = row_joint(cells, &joints)?;
        if let Some((_, _, j)) = &found {
            if seen.contains(j) {
                return Err(format!(
                    "joint `{}` moves two rows; URDF has no coupled joints",
                    j.name()
                ));
            }
            seen.push(j.clone());
        }
        let Some((cell, sign, joint)) = found else {
            pending = mul(
                &pending,
                &dh(
                    decl.convention,
                    [value(b)?, value(theta)?, value(a)?, value(alpha)?],
                ),
            );
            continue;
        };
        // the row's cells with the joint at zero: its constant part
        let [b0, t0, a0, al0] = [value(b)?, value(theta)?, value(a)?, value(alpha)?];
        let (before, after) = match (decl.convention, cell) {
            (Convention::Distal, 1) => (
                rot(2, t0),
                mul(
                    &trans(0.0, 0.0, b0),
                    &mul(&trans(a0, 0.0, 0.0), &rot(0, al0)),
                ),
            ),
            (Convention::Distal, _) => (
                mul(&rot(2, t0), &trans(0.0, 0.0, b0)),
                mul(&trans(a0, 0.0, 0.0), &rot(0, al0)),
            ),
            (Convention::Proximal, 1) => (
                mul(&mul(&rot(0, al0), &trans(a0, 0.0, 0.0)), &rot(2, t0)),
                trans(0.0, 0.0, b0),
            ),
            (Convention::Proximal, _) => (
                mul(
                    &mul(&rot(0, al0), &trans(a0, 0.0, 0.0)),
                    &mul(&rot(2, t0), &trans(0.0, 0.0, b0)),
                ),
                identity(),
            ),
        };
        let (xyz, rpy) = origin(&mul(&pending, &before));
        pending = after;
        let jname = escape(joint.name());
        let child = format!("{jname}_link");
        let limit = decl.limits.as_ref().and_then(|l| {
            l.get(
                decl.joints
                    .iter()
                    .position(|j| j.symbol == joint)
                    .unwrap_or(index),
            )
            .copied()
        });
        let revolute = joint.kind() == SymbolKind::Revolute;
        let (kind, limit) = match (revolute, limit) {
            (true, Some((lo, hi))) if lo.is_finite() && hi.is_finite() => {
                ("revolute", Some((lo, hi)))
            }
            (true, _) => ("continuous", None),
            (false, Some((lo, hi))) if lo.is_finite() && hi.is_finite() => {
                ("prismatic", Some((lo, hi)))
            }
            // URDF asks a prismatic joint for limits; none declared: a range no arm reaches
            (false, _) => ("prismatic", Some((-1e6, 1e6))),
        };
        let _ = writeln!(xml, "  <link name=\"{child}\"/>");
        let _ = writeln!(xml, "  <joint name=\"{jname}\" type=\"{kind}\">");
        let _ = writeln!(xml, "    <parent link=\"{parent}\"/>");
        let _ = writeln!(xml, "    <child link=\"{child}\"/>");
        let _ = writeln!(
            xml,
            "    <origin xyz=\"{}\" rpy=\"{}\"/>",
            triple(xyz),
            triple(rpy)
        );
        let _ = writeln!(xml, "    <axis xyz=\"0 0 {}\"/>", num(sign));
        if let Some((lo, hi)) = limit {
            let _ = writeln!(
                xml,
                "    <limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                num(lo),
                num(hi)
            );
        }
        let _ = writeln!(xml, "  </joint>");
        parent = child;
    }
    if let Some(t) = &decl.tool {
        pending = mul(&pending, &matrix(t)?);
    }
    let (xyz, rpy) = origin(&pending);
    let _ = writeln!(xml, "  <link name=\"tool\"/>");
    let _ = writeln!(xml, "  <joint name=\"tool_fixed\" type=\"fixed\">");
    let _ = writeln!(xml, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(xml, "    <child link=\"tool\"/>");
    let _ = writeln!(
        xml,
        "    <origin xyz=\"{}\" rpy=\"{}\"/>",
        triple(xyz),
        triple(rpy)
    );
    let _ = writeln!(xml, "  </joint>");
    let _ = writeln!(xml, "</robot>");
    Ok(xml)
}

/// A numeric D-H row in `b, theta, a, alpha`.
fn dh(convention: Convention, [b, theta, a, alpha]: [f64; 4]) -> M4 {
    match convention {
        Convention::Distal => mul(
            &mul(&rot(2, theta), &trans(0.0, 0.0, b)),
            &mul(&trans(a, 0.0, 0.0), &rot(0, alpha)),
        ),
        Convention::Proximal => mul(
            &mul(&rot(0, alpha), &trans(a, 0.0, 0.0)),
            &mul(&rot(2, theta), &trans(0.0, 0.0, b)),
        ),
    }
}
