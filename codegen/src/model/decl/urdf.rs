//! URDF in: the joints of a URDF file between two links, as a chain's table.
//!
//! Each joint is its `origin` (`trans(xyz) rotz(yaw) roty(pitch) rotx(roll)`, URDF's fixed-axis
//! roll-pitch-yaw), then its motion about (or along) its `axis`. A motion about `z` is a D-H
//! row `theta = q`; about any other axis `u` it is `A rotz(q) A^T` with `A` the rotation taking
//! `z` to `u` (`roty(pi/2)` for `x`, `rotx(-pi/2)` for `y`, `rotz(phi) roty(theta)` in
//! general), so every joint is one row and the constant transforms between rows merge into
//! one fixed element. Numbers are the exact decimals the file writes (`0.0427` is
//! `427/10000`), angles that are no multiple of `pi/12` are constant angles of the algebra,
//! and with `snap` an angle within the tolerance of a multiple of `pi/12` becomes it, each snap
//! reported.

use super::ast::{ChainDecl, Column, DeclError, Joint, Row, Spanned, UrdfOrigin};
use super::lex::Tok;
use super::limits;
use super::lower::lowered_task;
use super::parse::Parser;
use crate::cas::{Expr, Symbol, Q};
use crate::kinematics::Convention;
use crate::kinematics::{identity, mat_mul, rotation};
use num_bigint::BigInt;
use std::collections::{HashMap, HashSet};

/// A chain read from a URDF file.
#[derive(Clone, Debug)]
pub struct UrdfChain {
    /// The movable joints from the base link to the tip link.
    pub joints: Vec<Joint>,
    /// The table: one D-H row per joint, fixed elements between them.
    pub rows: Vec<Row>,
    /// The constant transform after the last joint (to the tip link), if not the identity.
    pub tool: Option<Vec<Expr>>,
    /// Each joint's range (`(-inf, inf)` for a continuous joint).
    pub limits: Vec<(f64, f64)>,
    /// The angles snapped to multiples of `pi/12`, one line each.
    pub snaps: Vec<String>,
}

/// `x` as the exact decimal it prints as (the shortest that reads back as `x`).
fn decimal(x: f64, what: &str) -> Result<Expr, String> {
    if !x.is_finite() {
        return Err(format!("{what} is {x}, not a finite number"));
    }
    let text = format!("{x:e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let exponent: i32 = exponent
        .parse()
        .map_err(|_| format!("{what}: cannot read {text}"))?;
    let negative = mantissa.starts_with('-');
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let fraction = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let power = exponent - fraction;
    if power.abs() > 40 {
        return Err(format!(
            "{what} is {x}: numbers between 1e-40 and 1e40 are accepted"
        ));
    }
    let n: BigInt = digits
        .parse()
        .map_err(|_| format!("{what}: cannot read {text}"))?;
    let n = if negative { -n } else { n };
    let ten = BigInt::from(10u32).pow(power.unsigned_abs());
    let q = if power >= 0 {
        Q::from_integer(n * ten)
    } else {
        Q::new(n, ten)
    };
    Ok(Expr::num(q))
}

/// An angle: a multiple of `pi/12` where `snap` allows (reported), else its decimal.
fn angle(x: f64, what: &str, snap: Option<f64>, snaps: &mut Vec<String>) -> Result<Expr, String> {
    let step = std::f64::consts::PI / 12.0;
    let k = (x / step).round();
    if let Some(tol) = snap {
        let off = (x - k * step).abs();
        if off <= tol && k.abs() <= 48.0 {
            let k = k as i64;
            if off > 0.0 || x != 0.0 {
                snaps.push(format!("{what}: {x} -> {} (off by {off:.1e})", twelfths(k)));
            }
            return Ok(Expr::rational(k, 12) * Expr::pi());
        }
    }
    decimal(x, what)
}

/// `k pi / 12` in lowest terms, as text.
fn twelfths(k: i64) -> String {
    if k == 0 {
        return "0".into();
    }
    let g = gcd(k.unsigned_abs(), 12) as i64;
    let (n, d) = (k / g, 12 / g);
    let n = match n {
        1 => String::new(),
        -1 => "-".into(),
        n => format!("{n}*"),
    };
    if d == 1 {
        format!("{n}pi")
    } else {
        format!("{n}pi/{d}")
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn translation(xyz: [Expr; 3]) -> Vec<Expr> {
    let mut m = identity();
    let [x, y, z] = xyz;
    m[3] = x;
    m[7] = y;
    m[11] = z;
    m
}

fn transpose(m: &[Expr]) -> Vec<Expr> {
    // rotations only: the translation column of the factors it is used on is zero
    (0..16).map(|k| m[(k % 4) * 4 + k / 4].clone()).collect()
}

/// A constant transform as the algebra holds it. One whose entries are exact without constant
/// angles (axis-aligned, or snapped to multiples of `pi/12`) stays as it is; any other is
/// folded into one rational rotation, exactly orthogonal and within about 1e-16 of the
/// file's, and a rational translation: a product of several constant angles would multiply
/// their sines and cosines into every entry of the chain.
fn fold(m: Vec<Expr>, what: &str) -> Result<Vec<Expr>, String> {
    let polys = m
        .iter()
        .map(crate::cas::canonical)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("{what}: {e}"))?;
    if polys.iter().all(|p| !p.has_opaque()) {
        return Ok(m);
    }
    let v = polys
        .iter()
        .map(|p| p.eval(&|_| None))
        .collect::<Result<Vec<f64>, _>>()
        .map_err(|e| format!("{what}: {e}"))?;
    let r = |i: usize, j: usize| v[i * 4 + j];
    // a half turn has no Cayley parameters: take it out as an exact flip about an axis
    let flips: [[f64; 3]; 4] = [
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ];
    let det3 = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let flipped = |f: &[f64; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| r(i, j) * f[j]))
    };
    let plus_i = |a: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + if i == j { 1.0 } else { 0.0 }))
    };
    let flip = flips
        .iter()
        .max_by(|a, b| {
            det3(plus_i(flipped(a)))
                .abs()
                .total_cmp(&det3(plus_i(flipped(b))).abs())
        })
        .copied()
        .unwrap_or([1.0; 3]);
    let m3 = flipped(&flip);
    // the Cayley vector of M = (I - K)^-1 (I + K): tan(angle/2) times the axis
    let trace = m3[0][0] + m3[1][1] + m3[2][2];
    let k = [
        m3[2][1] - m3[1][2],
        m3[0][2] - m3[2][0],
        m3[1][0] - m3[0][1],
    ]
    .map(|x| x / (1.0 + trace));
    // k = n / d with integers n and one denominator d = 2^50 (k to about 1e-15): the entries
    // `((d^2 - n.n) I + 2 d [n]x + 2 n n^T) / (d^2 + n.n)` then share one denominator of
    // about 31 digits, which keeps the exact arithmetic downstream fast
    const DENOMINATOR: u64 = 1 << 50;
    let d = BigInt::from(DENOMINATOR);
    let n: Vec<BigInt> = k
        .iter()
        .map(|&x| {
            let scaled = (x * DENOMINATOR as f64).round();
            if scaled.is_finite() && scaled.abs() < 1e30 {
                Ok(BigInt::from(scaled as i128))
            } else {
                Err(format!("{what}: its rotation has no Cayley parameters"))
            }
        })
        .collect::<Result<_, String>>()?;
    let nn: BigInt = n.iter().map(|x| x * x).sum();
    let den = &d * &d + &nn;
    let cross = |i: usize, j: usize| -> BigInt {
        match (i, j) {
            (2, 1) => n[0].clone(),
            (1, 2) => -n[0].clone(),
            (0, 2) => n[1].clone(),
            (2, 0) => -n[1].clone(),
            (1, 0) => n[2].clone(),
            (0, 1) => -n[2].clone(),
            _ => BigInt::from(0),
        }
    };
    let mut out = identity();
    for i in 0..3 {
        for j in 0..3 {
            let diagonal = if i == j {
                &d * &d - &nn
            } else {
                BigInt::from(0)
            };
            let two = BigInt::from(2);
            let numer = diagonal + &two * &d * cross(i, j) + &two * &n[i] * &n[j];
            let entry = Q::new(numer, den.clone());
            // times the flip (a sign per column)
            let entry = if flip[j] < 0.0 { -entry } else { entry };
            out[i * 4 + j] = Expr::num(entry);
        }
        out[i * 4 + 3] = Expr::num(rational(v[i * 4 + 3], what)?);
    }
    Ok(out)
}

/// The best rational approximation of `x` with a denominator of at most 10^8 (a convergent
/// of its continued fraction: off by less than `1/q^2`, about 1e-16): small numbers keep the
/// algebra's exact arithmetic fast where a 17-digit decimal would not.
fn rational(x: f64, what: &str) -> Result<Q, String> {
    if !x.is_finite() || x.abs() > 1e9 {
        return Err(format!("{what}: {x} is out of range"));
    }
    const MAX_DEN: i64 = 100_000_000;
    let (mut p0, mut q0, mut p1, mut q1) = (0i64, 1i64, 1i64, 0i64);
    let mut r = x.abs();
    for _ in 0..64 {
        let a = r.floor();
        if a > 1e12 {
            break;
        }
        let a = a as i64;
        let (p2, q2) = (a * p1 + p0, a * q1 + q0);
        if q2 > MAX_DEN {
            break;
        }
        (p0, q0, p1, q1) = (p1, q1, p2, q2);
        let frac = r - a as f64;
        if frac < 1e-18 || (p1 as f64 / q1 as f64 - x.abs()).abs() <= f64::EPSILON * x.abs() {
            break;
        }
        r = 1.0 / frac;
    }
    if q1 == 0 {
        return Err(format!("{what}: {x} has no rational approximation"));
    }
    let q = Q::new(p1.into(), q1.into());
    Ok(if x < 0.0 { -q } else { q })
}

/// Whether `m` is the identity as written (exact zero and one literals).
fn is_identity(m: &[Expr]) -> bool {
    m.iter()
        .zip(identity())
        .all(|(a, b)| crate::cas::canonical(a).ok() == crate::cas::canonical(&b).ok())
}

/// The rotation taking `z` to the unit axis `u` (and a sign for the joint, so that `-z` needs
/// no rotation).
fn axis_frame(
    u: [f64; 3],
    what: &str,
    snap: Option<f64>,
    snaps: &mut Vec<String>,
) -> Result<(Vec<Expr>, i64), String> {
    let norm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(format!("{what} is {u:?}: an axis needs a direction"));
    }
    let u = u.map(|x| x / norm);
    let exact = |a: f64, b: f64, c: f64| u == [a, b, c];
    let half = Expr::rational(1, 2) * Expr::pi();
    Ok(if exact(0.0, 0.0, 1.0) {
        (identity(), 1)
    } else if exact(0.0, 0.0, -1.0) {
        (identity(), -1)
    } else if exact(1.0, 0.0, 0.0) || exact(-1.0, 0.0, 0.0) {
        (rotation("roty", &half), if u[0] > 0.0 { 1 } else { -1 })
    } else if exact(0.0, 1.0, 0.0) || exact(0.0, -1.0, 0.0) {
        (rotation("rotx", &-half), if u[1] > 0.0 { 1 } else { -1 })
    } else {
        // z -> (sin t cos p, sin t sin p, cos t): rotz(p) roty(t)
        let t = angle(
            u[2].clamp(-1.0, 1.0).acos(),
            &format!("{what} polar angle"),
            snap,
            snaps,
        )?;
        let p = angle(u[1].atan2(u[0]), &format!("{what} azimuth"), snap, snaps)?;
        (mat_mul(&rotation("rotz", &p), &rotation("roty", &t)), 1)
    })
}

/// The name a URDF joint gets in the chain: its own where it is an identifier, else with each
/// other character replaced by `_` (and `j_` before a leading digit or a name a declaration
/// cannot give).
fn joint_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty()
        || s.starts_with(|c: char| c.is_ascii_digit())
        || super::names::refused(&s).is_some()
    {
        s = format!("j_{s}");
    }
    s
}

/// The chain of `urdf` from link `base` to link `tip`. `offset` is where the declaration
/// names the file (the joints' declared position).
pub fn urdf_chain(
    urdf: &str,
    base: &str,
    tip: &str,
    snap: Option<f64>,
    offset: usize,
) -> Result<UrdfChain, String> {
    super::xml_depth::check_depth(urdf)?;
    let robot =
        urdf_rs::read_from_string(urdf).map_err(|e| format!("the URDF does not read: {e}"))?;
    let path = joint_path(&robot, base, tip)?;
    if path.len() > limits::MAX_URDF_PATH {
        return Err(format!(
            "the path from `{base}` to `{tip}` has {} joints; a chain reads at most {}",
            path.len(),
            limits::MAX_URDF_PATH
        ));
    }
    let mut snaps = Vec::new();
    let mut pending = identity();
    let mut out = UrdfChain {
        joints: Vec::new(),
        rows: Vec::new(),
        tool: None,
        limits: Vec::new(),
        snaps: Vec::new(),
    };
    let mut names = HashSet::new();
    for j in path {
        let what = format!("joint `{}`", j.name);
        let origin = joint_origin(j, &what, snap, &mut snaps)?;
        pending = mat_mul(&pending, &origin);
        use urdf_rs::JointType as T;
        let prismatic = match j.joint_type {
            T::Fixed => continue,
            T::Revolute | T::Continuous => false,
            T::Prismatic => true,
            ref other => {
                return Err(format!(
                    "{what} is {other:?}: a chain takes revolute, continuous, prismatic and fixed joints"
                ))
            }
        };
        let name = joint_name(&j.name);
        if !names.insert(name.clone()) {
            return Err(format!("{what}: a second joint is named `{name}`"));
        }
        let (frame, sign) = axis_frame(j.axis.xyz.0, &format!("{what} axis"), snap, &mut snaps)?;
        pending = mat_mul(&pending, &frame);
        if !is_identity(&pending) {
            out.rows.push(Row::Fixed(fold(
                pending,
                &format!("the transform before {what}"),
            )?));
        }
        let symbol = if prismatic {
            Symbol::prismatic(&name)
        } else {
            Symbol::revolute(&name)
        };
        let q = Expr::int(sign) * Expr::sym(&symbol);
        let zero = Expr::int(0);
        let cells = if prismatic {
            [q, zero.clone(), zero.clone(), zero]
        } else {
            [zero.clone(), q, zero.clone(), zero]
        };
        out.rows.push(Row::Dh(Spanned {
            value: cells,
            offset,
        }));
        out.joints.push(Joint { symbol, offset });
        out.limits.push(joint_limits(j, &what)?);
        pending = transpose(&frame);
    }
    if out.joints.is_empty() {
        return Err(format!(
            "between `{base}` and `{tip}` the URDF has no revolute, continuous or prismatic joint"
        ));
    }
    if !is_identity(&pending) {
        out.tool = Some(fold(pending, &format!("the transform to link `{tip}`"))?);
    }
    out.snaps = snaps;
    Ok(out)
}

/// The joints from link `base` down to link `tip`, in order.
fn joint_path<'u>(
    robot: &'u urdf_rs::Robot,
    base: &str,
    tip: &str,
) -> Result<Vec<&'u urdf_rs::Joint>, String> {
    let links: HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    for (role, link) in [("base", base), ("tip", tip)] {
        if !links.contains(link) {
            let mut known: Vec<&str> = links.iter().copied().collect();
            known.sort_unstable();
            known.truncate(12);
            return Err(format!(
                "the {role} link `{link}` is not in the URDF (its links include {})",
                known.join(", ")
            ));
        }
    }
    let parent_joint: HashMap<&str, &urdf_rs::Joint> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j))
        .collect();
    // from the tip up to the base (a cycle or a second root cannot run longer than this)
    let mut path = Vec::new();
    let mut link = tip;
    while link != base {
        let Some(j) = parent_joint.get(link) else {
            return Err(format!(
                "the tip link `{tip}` is not below the base link `{base}` (`{link}` has no parent joint)"
            ));
        };
        if path.len() > robot.joints.len() {
            return Err("the URDF's joints form a cycle".into());
        }
        path.push(*j);
        link = j.parent.link.as_str();
    }
    path.reverse();
    Ok(path)
}

/// A joint's origin (`xyz`, then `rpy` as `rotz(yaw) roty(pitch) rotx(roll)`) as exact
/// expressions, its angles snapped within `snap` of a multiple of `pi/12`.
fn joint_origin(
    j: &urdf_rs::Joint,
    what: &str,
    snap: Option<f64>,
    snaps: &mut Vec<String>,
) -> Result<Vec<Expr>, String> {
    let [x, y, z] = j.origin.xyz.0;
    let [roll, pitch, yaw] = j.origin.rpy.0;
    let mut origin = translation([
        decimal(x, &format!("{what} origin x"))?,
        decimal(y, &format!("{what} origin y"))?,
        decimal(z, &format!("{what} origin z"))?,
    ]);
    for (axis, value, label) in [
        ("rotz", yaw, "yaw"),
        ("roty", pitch, "pitch"),
        ("rotx", roll, "roll"),
    ] {
        if value != 0.0 {
            let a = angle(value, &format!("{what} origin {label}"), snap, snaps)?;
            origin = mat_mul(&origin, &rotation(axis, &a));
        }
    }
    Ok(origin)
}

/// A joint's range: unbounded for a continuous joint or one without a `limit`.
fn joint_limits(j: &urdf_rs::Joint, what: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = (j.limit.lower, j.limit.upper);
    use urdf_rs::JointType as T;
    Ok(match j.joint_type {
        // a revolute joint without a `limit` element reads as [0, 0]: no range given
        T::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ if lo == 0.0 && hi == 0.0 => (f64::NEG_INFINITY, f64::INFINITY),
        _ if lo.is_nan() || hi.is_nan() || lo > hi => {
            return Err(format!("{what}: its limits [{lo}, {hi}] are no range"))
        }
        _ => (lo, hi),
    })
}

impl Parser<'_> {
    /// `: TOL;` after `snap`: a tolerance in radians below 0.1.
    pub(super) fn snap_tolerance(&mut self) -> Result<f64, DeclError> {
        self.punct(':')?;
        let (at, len) = self.here();
        let tol = match self.peek().clone() {
            Tok::Number(n) => n.parse::<f64>().ok().filter(|t| (0.0..0.1).contains(t)),
            _ => None,
        };
        let Some(tol) = tol else {
            return Err(self.err_at(
                at,
                len,
                "expected a tolerance in radians below 0.1 (`snap: 0.0001;`)".into(),
            ));
        };
        self.bump();
        self.punct(';')?;
        Ok(tol)
    }

    /// A chain read from a URDF file: `urdf: "arm.urdf", base: "base_link", tip: "tool0";`,
    /// then optionally `snap: 0.0001;` (angles within that many radians of a multiple of
    /// `pi/12` become it) and `solve inverse;`.
    pub(super) fn urdf_chain(&mut self, name: Spanned<String>) -> Result<ChainDecl, DeclError> {
        let file = self.string_entry("urdf")?;
        self.punct(',')?;
        let base = self.string_entry("base")?;
        self.punct(',')?;
        let tip = self.string_entry("tip")?;
        self.punct(';')?;
        let (mut snap, mut inverse_requested, mut task) = (None, false, None);
        let mut free_raw: Vec<Spanned<String>> = Vec::new();
        loop {
            if self.peek() == &Tok::Punct('}') {
                self.bump();
                break;
            }
            let key = self.ident(
                "`snap`, `task`, `solve inverse;` or `}` (a URDF chain's table is the file's)",
            )?;
            match key.value.as_str() {
                "snap" => {
                    self.dup(&key, snap.is_some())?;
                    snap = Some(self.snap_tolerance()?);
                }
                "task" => {
                    self.dup(&key, task.is_some())?;
                    task = Some(self.task_list()?);
                }
                "solve" => {
                    let kind = self.ident("`inverse`")?;
                    let block = self.peek() == &Tok::Punct('{');
                    if kind.value != "inverse" || !(block || self.peek() == &Tok::Punct(';')) {
                        return Err(self.err_on(&kind, "a URDF chain takes `solve inverse;` or `solve inverse { free JOINT; }` (the closed-form inverse, found from its joints)".into()));
                    }
                    self.dup(&kind, inverse_requested)?;
                    self.bump();
                    if block {
                        while self.peek() != &Tok::Punct('}') {
                            self.keyword("free")?;
                            free_raw.extend(self.free_list()?);
                        }
                        self.bump();
                    }
                    inverse_requested = true;
                }
                other => {
                    return Err(self.err_on(&key, format!("unknown entry `{other}` of a URDF chain: expected `snap`, `task` or `solve inverse;` (its joints and table come from the file)")))
                }
            }
        }
        let at_file =
            |p: &Self, message: String| p.err_at(file.offset, file.value.len() + 2, message);
        let text = (self.load)(&file.value)
            .map_err(|e| at_file(self, format!("cannot read the URDF file: {e}")))?;
        let chain = urdf_chain(&text, &base.value, &tip.value, snap, file.offset)
            .map_err(|e| at_file(self, format!("{}: {e}", file.value)))?;
        if chain.joints.len() > limits::MAX_JOINTS || chain.rows.len() > limits::MAX_ROWS {
            return Err(at_file(self, format!(
                "{}: {} joints and {} table elements between `{}` and `{}`; a chain has at most {} and {}",
                file.value, chain.joints.len(), chain.rows.len(), base.value, tip.value, limits::MAX_JOINTS, limits::MAX_ROWS
            )));
        }
        for j in &chain.joints {
            if j.symbol.name() == name.value {
                return Err(at_file(
                    self,
                    format!("joint `{}` has the chain's name", j.symbol.name()),
                ));
            }
        }
        if let Some(t) = &task {
            self.check_task(t, &chain.joints, &[])?;
        }
        let free_joints = self.resolve_free(&free_raw, &chain.joints, false)?;
        Ok(ChainDecl {
            name,
            convention: Convention::Distal,
            columns: [Column::B, Column::Theta, Column::A, Column::Alpha],
            parameters: Vec::new(),
            joints: chain.joints,
            rows: chain.rows,
            base: None,
            tool: chain.tool,
            tool_point: None,
            tool_point_name: None,
            frames: Vec::new(),
            points: Vec::new(),
            legs: Vec::new(),
            limbs: Vec::new(),
            rods: Vec::new(),
            closures: Vec::new(),
            active: Vec::new(),
            task: task.map(lowered_task),
            forward: Vec::new(),
            inverse: Vec::new(),
            inverse_requested,
            free_joints,
            forward_requested: false,
            limits: Some(chain.limits),
            urdf: Some(UrdfOrigin {
                file: file.value,
                links: (base.value, tip.value),
                snaps: chain.snaps,
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact_and_names_are_identifiers() {
        let eq = |x: f64, n: i64, d: i64| {
            crate::cas::equal(&decimal(x, "x").unwrap(), &Expr::rational(n, d)).unwrap()
        };
        assert!(eq(0.0427, 427, 10000));
        assert!(eq(-1.25, -5, 4));
        assert!(eq(2e-7, 2, 10_000_000));
        assert!(eq(120.0, 120, 1));
        assert!(decimal(f64::NAN, "x").is_err());
        assert!(decimal(1e300, "x").is_err());
        assert_eq!(joint_name("shoulder-pan joint"), "shoulder_pan_joint");
        assert_eq!(joint_name("2nd"), "j_2nd");
        assert_eq!(joint_name("self"), "j_self");
        assert_eq!(twelfths(6), "pi/2");
        assert_eq!(twelfths(-3), "-pi/4");
        assert_eq!(twelfths(8), "2*pi/3");
    }
}
