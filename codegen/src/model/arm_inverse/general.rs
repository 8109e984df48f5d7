//! The inverse of a six-revolute arm that no closed form decouples: Raghavan and Roth's
//! fourteen equations, from which the generated code eliminates two joints numerically and
//! a third by a 12 x 12 determinant, leaving one polynomial of degree 16 in a fourth.
//!
//! The loop `E_1 ... E_6 T^-1 = I` is read as `L E_e W = I` with `L` three consecutive joints
//! `u a b`, `E_e` the joint eliminated and `W` the pose and two joints `r1 r2`. A point `o`
//! and the direction `w` of `E_e`'s axis are where `E_e` leaves them, so
//!
//! ```text
//!     p = L o = W^-1 E_e(0)^-1 o,    l = L w = W^-1 E_e(0)^-1 w
//! ```
//!
//! free of `E_e`'s joint, with `L`'s frame moved to a point of `u`'s axis. The fourteen
//! equations are `p`, `l`, `p.p`, `p.l`, `p x l` and `(p.p) l - 2 (p.l) p`: each side is
//! linear in the nine products of `(1, cos, sin)` of two joints (`a b` on the left, with
//! coefficients linear in `cos u`, `sin u`; `r1 r2` on the right), which this module checks
//! term by term. The pose enters the right side only through `W^-1`'s first factor applied
//! to constant vectors, six numbers the generated code computes first.

use super::equations::unsupported;
use crate::cas::{Atom, AtomId, CasError, Matrix, Poly, Symbol, SymbolKind};

/// The number of equations.
pub const EQUATIONS: usize = 14;

/// The derived elimination of a six-revolute arm.
#[derive(Clone, Debug)]
pub struct GeneralInverse {
    /// The chain's joint index in each role: the univariate's `u`, the left side's `a`, `b`,
    /// the right side's `r1`, `r2`, and the joint `e` found last from the pose.
    pub roles: [usize; 6],
    /// Whether the loop is read from the tool (`e` the first joint) rather than the base
    /// (`e` the last).
    pub from_tool: bool,
    /// The six pose vectors: `W^-1`'s first factor applied to `E_e(0)^-1 o` and to
    /// `E_e(0)^-1 w`, in the pose symbols and the parameters.
    pub vectors: [Poly; 6],
    /// The symbols standing for them in `rhs`.
    pub vector_symbols: [Symbol; 6],
    /// The left side: for each equation, the coefficient of `(1, cos u, sin u)_i (1, cos a,
    /// sin a)_j (1, cos b, sin b)_k` at `9 i + 3 j + k`, in the parameters.
    pub lhs: Vec<Poly>,
    /// The right side: for each equation, the coefficient of `(1, cos r1, sin r1)_i (1, cos
    /// r2, sin r2)_j` at `3 i + j`, in the vector symbols and the parameters.
    pub rhs: Vec<Poly>,
    /// The direction of `e`'s axis in the frame where the generated code turns it: the end
    /// frame of the chain at `e = 0` (from the base) or the base frame (from the tool).
    pub axis: [Poly; 3],
    /// The pose symbols (rotation row-major, then translation).
    pub pose: [Symbol; 12],
    /// The loop as the equations read it, in the elements' names (`A3 A4 A5 = A2^-1 A1^-1 T
    /// A6^-1`).
    pub split: String,
}

/// One element of the loop with its inverse (kept as given, so that the pose's inverse is
/// `T` itself rather than `[P^T, -P^T t]` inverted) and its joint.
#[derive(Clone)]
struct Element {
    m: Matrix,
    inverse: Matrix,
    joint: Option<usize>,
}

type Vec3 = [Poly; 3];

/// The elimination for the arm's six elements (each turned by one revolute joint), or why
/// there is none: the loop read from the base, else from the tool.
///
/// `accept` decides each reading (the first it accepts is returned): the caller's check that
/// its determinant does not vanish identically on the declared arm.
pub(super) fn derive_general(
    (elems, names, joints): (&[Matrix], &[String], &[Symbol]),
    pose: &[Symbol; 12],
    taken: &dyn Fn(&str) -> bool,
    accept: &dyn Fn(&GeneralInverse) -> Result<bool, CasError>,
) -> Result<GeneralInverse, CasError> {
    if joints.len() != 6 || joints.iter().any(|j| j.kind() != SymbolKind::Revolute) {
        return Err(unsupported(
            "the elimination of a general arm takes six revolute joints".into(),
        ));
    }
    let mut owner = Vec::with_capacity(elems.len());
    for e in elems {
        let moved: Vec<usize> = (0..joints.len())
            .filter(|&j| e.entries().iter().any(|p| p.involves(&joints[j])))
            .collect();
        match moved[..] {
            [j] => owner.push(j),
            _ => {
                return Err(unsupported(
                    "the elimination of a general arm needs each joint in an element of its \
                     own (no angle that sums joints)"
                        .into(),
                ))
            }
        }
    }
    if owner.len() != 6 || (0..6).any(|j| owner[j] != j) {
        return Err(unsupported(
            "the elimination of a general arm needs its six joints in order, one per element"
                .into(),
        ));
    }
    let t = pose_matrix(pose);
    let t_inv = crate::model::chain::rigid_inverse(&t);
    let prefix = pose[0].name().trim_end_matches("r11").to_string();
    let mut vector_symbols: Vec<Symbol> = Vec::with_capacity(6);
    for k in 0..6 {
        let mut name = format!("{prefix}v{}", k + 1);
        while taken(&name) {
            name.insert(0, '_');
        }
        vector_symbols.push(Symbol::constant(&name));
    }
    let vector_symbols: [Symbol; 6] = std::array::from_fn(|k| vector_symbols[k].clone());
    let setting = Loop {
        elems,
        names,
        joints,
        pose,
        vector_symbols: &vector_symbols,
        t: &t,
        t_inv: &t_inv,
    };
    let mut first_error = None;
    for from_tool in [false, true] {
        let g = match setting.reading(from_tool) {
            Ok(g) => g,
            Err(e @ CasError::TooLarge(_)) => return Err(e),
            Err(e) => {
                first_error = first_error.or(Some(e));
                continue;
            }
        };
        // each left joint may be the univariate's: the left side is linear in all three
        for turn in 0..3 {
            let reading = rotate_univariate(&g, turn);
            if accept(&reading)? {
                return Ok(reading);
            }
        }
        first_error = first_error.or(Some(unsupported(VANISHES.into())));
    }
    Err(first_error.unwrap_or_else(|| unsupported(VANISHES.into())))
}

/// Why no reading serves.
const VANISHES: &str = "the 12 x 12 determinant of the general elimination vanishes \
     identically on this arm, with each of its three left joints as the unknown, the loop read \
     from the base and from the tool (axes that meet or are parallel make it singular; such \
     arms need an elimination of their own)";

/// What the two readings of the loop are made from.
struct Loop<'a> {
    elems: &'a [Matrix],
    names: &'a [String],
    joints: &'a [Symbol],
    pose: &'a [Symbol; 12],
    vector_symbols: &'a [Symbol; 6],
    t: &'a Matrix,
    t_inv: &'a Matrix,
}

impl Loop<'_> {
    /// The loop read from the base (`E1 ... E6 T^-1 = I`, `e` the last joint) or from the
    /// tool (`T E6^-1 ... E1^-1 = I`, `e` the first).
    fn reading(&self, from_tool: bool) -> Result<GeneralInverse, CasError> {
        let (elems, names, joints) = (self.elems, self.names, self.joints);
        let joint = |k: usize| {
            let (m, inverse) = (
                elems[k].clone(),
                crate::model::chain::rigid_inverse(&elems[k]),
            );
            if from_tool {
                (inverse, m)
            } else {
                (m, inverse)
            }
        };
        let element =
            |(m, inverse): (Matrix, Matrix), joint: Option<usize>| Element { m, inverse, joint };
        let pose = |m: &Matrix, inverse: &Matrix| element((m.clone(), inverse.clone()), None);
        let mut g = if from_tool {
            let mut cycle = vec![pose(self.t, self.t_inv)];
            cycle.extend((0..6).rev().map(|k| element(joint(k), Some(k))));
            let mut g = formulate(&cycle, 6, joints, (self.vector_symbols, true))?;
            g.axis = axis_of(&elems[0], &joints[0])?.0;
            g.split = format!(
                "{}^-1 {}^-1 {}^-1 = {} {} T^-1 {}",
                names[3], names[2], names[1], names[4], names[5], names[0]
            );
            g
        } else {
            let mut cycle: Vec<Element> = (0..6).map(|k| element(joint(k), Some(k))).collect();
            cycle.push(pose(self.t_inv, self.t));
            let mut g = formulate(&cycle, 5, joints, (self.vector_symbols, false))?;
            g.axis = end_axis(&elems[5], &joints[5])?;
            g.split = format!(
                "{} {} {} = {}^-1 {}^-1 T {}^-1",
                names[2], names[3], names[4], names[1], names[0], names[5]
            );
            g
        };
        g.pose = self.pose.clone();
        Ok(g)
    }
}

/// `g` with the left side's joint `turn` (0: `u`, 1: `a`, 2: `b`) as the univariate's, the
/// other two in their order: the left side's slots permuted.
fn rotate_univariate(g: &GeneralInverse, turn: usize) -> GeneralInverse {
    let mut out = g.clone();
    let [u, a, b, r1, r2, e] = g.roles;
    // the new digits (i, j, k) in the old order (u, a, b)
    let old = |i: usize, j: usize, k: usize| match turn {
        0 => 9 * i + 3 * j + k,
        1 => 9 * j + 3 * i + k,
        _ => 9 * j + 3 * k + i,
    };
    out.roles = match turn {
        0 => [u, a, b, r1, r2, e],
        1 => [a, u, b, r1, r2, e],
        _ => [b, u, a, r1, r2, e],
    };
    for eq in 0..EQUATIONS {
        for slot in 0..27 {
            let (i, j, k) = (slot / 9, slot / 3 % 3, slot % 3);
            out.lhs[27 * eq + slot] = g.lhs[27 * eq + old(i, j, k)].clone();
        }
    }
    out
}

/// The pose as a symbolic matrix.
fn pose_matrix(pose: &[Symbol; 12]) -> Matrix {
    Matrix::from_fn(4, 4, |r, c| match (r, c) {
        (3, 3) => Poly::one(),
        (3, _) => Poly::zero(),
        (r, 3) => Poly::sym(&pose[9 + r]),
        (r, c) => Poly::sym(&pose[3 * r + c]),
    })
}

/// `p` at `joint = 0`: `cos joint = 1`, `sin joint = 0`.
fn at_zero(p: &Poly, joint: &Symbol) -> Poly {
    let sin = AtomId::of(Atom::Sin(joint.clone()));
    let cos = AtomId::of(Atom::Cos(joint.clone()));
    let without_sin = p
        .coefficients_in(sin)
        .into_iter()
        .next()
        .unwrap_or_else(Poly::zero);
    (without_sin.coefficients_in(cos).iter()).fold(Poly::zero(), |s, c| s.add(c))
}

/// The coefficient of `atom` to the first power (and of `sin joint` to none, for `cos`).
fn coefficient(p: &Poly, joint: &Symbol, of_sin: bool) -> Poly {
    let sin = AtomId::of(Atom::Sin(joint.clone()));
    let cos = AtomId::of(Atom::Cos(joint.clone()));
    let by_sin = p.coefficients_in(sin);
    if of_sin {
        return by_sin.get(1).cloned().unwrap_or_else(Poly::zero);
    }
    let without_sin = by_sin.into_iter().next().unwrap_or_else(Poly::zero);
    without_sin
        .coefficients_in(cos)
        .get(1)
        .cloned()
        .unwrap_or_else(Poly::zero)
}

/// The axis of the element `m` turned by `joint`, in the frame before it: its direction `w`
/// (a unit vector) and the point `o` of it nearest the origin. `E(q) E(0)^-1` is the turn by
/// `q` about that line, `w w^T + cos q (I - w w^T) + sin q [w]x` with translation
/// `(1 - cos q) o - sin q (w x o)`: both are read off its coefficients and checked exactly.
fn axis_of(m: &Matrix, joint: &Symbol) -> Result<(Vec3, Vec3), CasError> {
    let zero = m.map(|p| at_zero(p, joint));
    let turn = m.mul(&crate::model::chain::rigid_inverse(&zero))?;
    let k = |r: usize, c: usize| coefficient(turn.get(r, c), joint, true);
    let w: Vec3 = [k(2, 1), k(0, 2), k(1, 0)];
    let o: Vec3 = std::array::from_fn(|r| coefficient(turn.get(r, 3), joint, false).neg());
    let unit = dot(&w, &w)?.sub(&Poly::one());
    let skew = (0..3).all(|r| (0..3).all(|c| k(r, c) == k(c, r).neg()));
    if !unit.is_zero() || !skew || !dot(&o, &w)?.is_zero() {
        return Err(unsupported(format!(
            "the element turned by `{}` is not a rotation about one axis exactly",
            joint.name()
        )));
    }
    Ok((w, o))
}

/// The last joint's axis in the chain's end frame at that joint's zero: `R(0)^T w`.
fn end_axis(m: &Matrix, joint: &Symbol) -> Result<Vec3, CasError> {
    let (w, _) = axis_of(m, joint)?;
    let zero = m.map(|p| at_zero(p, joint));
    Ok(std::array::from_fn(|c| {
        Poly::dot((0..3).map(|r| (zero.get(r, c), &w[r])))
    }))
}

fn dot(a: &Vec3, b: &Vec3) -> Result<Poly, CasError> {
    let mut s = Poly::zero();
    for k in 0..3 {
        s = s.add(&a[k].try_mul(&b[k])?);
    }
    Ok(s)
}

fn cross(a: &Vec3, b: &Vec3) -> Result<Vec3, CasError> {
    let c = |i: usize, j: usize| -> Result<Poly, CasError> {
        Ok(a[i].try_mul(&b[j])?.sub(&a[j].try_mul(&b[i])?))
    };
    Ok([c(1, 2)?, c(2, 0)?, c(0, 1)?])
}

/// `m` applied to the point `x` (`point`) or the direction.
fn apply(m: &Matrix, x: &Vec3, point: bool) -> Vec3 {
    std::array::from_fn(|r| {
        let rotated = Poly::dot((0..3).map(|c| (m.get(r, c), &x[c])));
        if point {
            rotated.add(m.get(r, 3))
        } else {
            rotated
        }
    })
}

/// The fourteen sides of one of the loop's two sides, from its `p` and `l`.
fn fourteen(p: &Vec3, l: &Vec3) -> Result<Vec<Poly>, CasError> {
    let pp = dot(p, p)?;
    let pl = dot(p, l)?;
    let pxl = cross(p, l)?;
    let mut out: Vec<Poly> = p.iter().chain(l.iter()).cloned().collect();
    out.push(pp.clone());
    out.push(pl.clone());
    out.extend(pxl);
    for k in 0..3 {
        let two = Poly::int(2);
        out.push(pp.try_mul(&l[k])?.sub(&two.try_mul(&pl)?.try_mul(&p[k])?));
    }
    Ok(out)
}

/// The equations of the loop `cycle` read with `e` eliminated, the pose right after it.
fn formulate(
    cycle: &[Element],
    e: usize,
    joints: &[Symbol],
    (vector_symbols, from_tool): (&[Symbol; 6], bool),
) -> Result<GeneralInverse, CasError> {
    let at = |k: isize| &cycle[(e as isize + k).rem_euclid(7) as usize];
    let (u, a, b) = (at(-3), at(-2), at(-1));
    let (pose, r1, r2) = (at(1), at(2), at(3));
    let (Some(ju), Some(ja), Some(jb), Some(jr1), Some(jr2), Some(je), None) = (
        u.joint,
        a.joint,
        b.joint,
        r1.joint,
        r2.joint,
        cycle[e].joint,
        pose.joint,
    ) else {
        return Err(unsupported(
            "the loop is not three joints, one, the pose and two".into(),
        ));
    };
    let q = |j: usize| &joints[j];
    let (w_e, o_e) = axis_of(&cycle[e].m, q(je))?;
    let (_, o_u) = axis_of(&u.m, q(ju))?;
    // the left side, in a frame with its origin on u's axis
    let left = u.m.mul(&a.m)?.mul(&b.m)?;
    let shift = |x: Vec3| -> Vec3 { std::array::from_fn(|k| x[k].sub(&o_u[k])) };
    let p_left = shift(apply(&left, &o_e, true));
    let l_left = apply(&left, &w_e, false);
    // the right side: the pose's factor on E_e(0)^-1 o and E_e(0)^-1 w, then r2^-1 r1^-1
    let zero_inv = crate::model::chain::rigid_inverse(&cycle[e].m.map(|p| at_zero(p, q(je))));
    let (v, n) = (apply(&zero_inv, &o_e, true), apply(&zero_inv, &w_e, false));
    let (v, n) = (
        apply(&pose.inverse, &v, true),
        apply(&pose.inverse, &n, false),
    );
    let symbol = |k: usize| Poly::sym(&vector_symbols[k]);
    let (vs, ns): (Vec3, Vec3) = (
        std::array::from_fn(symbol),
        std::array::from_fn(|k| symbol(3 + k)),
    );
    let back = r2.inverse.mul(&r1.inverse)?;
    let p_right = shift(apply(&back, &vs, true));
    let l_right = apply(&back, &ns, false);
    let lhs_sides = fourteen(&p_left, &l_left)?;
    let rhs_sides = fourteen(&p_right, &l_right)?;
    let mut lhs = Vec::with_capacity(EQUATIONS * 27);
    let mut rhs = Vec::with_capacity(EQUATIONS * 9);
    for (k, (l, r)) in lhs_sides.iter().zip(&rhs_sides).enumerate() {
        lhs.extend(split(l, &[q(ju), q(ja), q(jb)], joints, k)?);
        rhs.extend(split(r, &[q(jr1), q(jr2)], joints, k)?);
    }
    Ok(GeneralInverse {
        roles: [ju, ja, jb, jr1, jr2, je],
        from_tool,
        vectors: [
            v[0].clone(),
            v[1].clone(),
            v[2].clone(),
            n[0].clone(),
            n[1].clone(),
            n[2].clone(),
        ],
        vector_symbols: vector_symbols.clone(),
        lhs,
        rhs,
        axis: [Poly::zero(), Poly::zero(), Poly::zero()],
        pose: std::array::from_fn(|_| Symbol::constant("_")),
        split: String::new(),
    })
}

/// The coefficients of `side` on the products of `(1, cos x, sin x)` over `vars` (the first
/// varying slowest), or why the side is not linear in them. `side` may involve no other joint.
fn split(
    side: &Poly,
    vars: &[&Symbol],
    joints: &[Symbol],
    k: usize,
) -> Result<Vec<Poly>, CasError> {
    let atoms: Vec<(AtomId, AtomId)> = (vars.iter())
        .map(|v| {
            (
                AtomId::of(Atom::Cos((*v).clone())),
                AtomId::of(Atom::Sin((*v).clone())),
            )
        })
        .collect();
    let slots = 3usize.pow(vars.len() as u32);
    let mut parts: Vec<Vec<(crate::cas::Mono, crate::cas::Q)>> = vec![Vec::new(); slots];
    let not_linear = || {
        unsupported(format!(
            "equation {} of the elimination is not linear in the products of the sines and \
             cosines of {}",
            k + 1,
            vars.iter()
                .map(|v| format!("`{}`", v.name()))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    };
    for (m, c) in side.terms() {
        let mut slot = 0;
        for &(cos, sin) in &atoms {
            let digit = match (m.degree(cos), m.degree(sin)) {
                (0, 0) => 0,
                (1, 0) => 1,
                (0, 1) => 2,
                _ => return Err(not_linear()),
            };
            slot = 3 * slot + digit;
        }
        let rest = crate::cas::Mono(
            (m.factors().iter().copied())
                .filter(|&(a, _)| !atoms.iter().any(|&(c, s)| a == c || a == s))
                .collect(),
        );
        if rest
            .factors()
            .iter()
            .any(|&(a, _)| joints.iter().any(|j| a.involves(j)))
        {
            return Err(not_linear());
        }
        parts[slot].push((rest, c.clone()));
    }
    Ok(parts.into_iter().map(Poly::from_terms).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{derive_chain, derive_general_inverse, parse_declaration};

    /// A six-revolute arm with every `a`, `d` and twist away from the special values.
    const GENERAL_6R: &str = "chain General {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a1 = 0.12, a2 = 0.41, a3 = 0.07, a4 = 0.05, a5 = 0.06, a6 = 0.03,
                     d1 = 0.33, d2 = 0.09, d3 = 0.05, d4 = 0.38, d5 = 0.04, d6 = 0.08 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, d1, a1, 1.2;
            q2, d2, a2, 0.3;
            q3, d3, a3, -1.1;
            q4, d4, a4, 1.3;
            q5, d5, a5, -1.4;
            q6, d6, a6, 0.2;
        }
    }";

    /// Each of the fourteen equations holds at random configurations, both ways of reading
    /// the loop: the left side's coefficients on its joints' products equal the right's.
    #[test]
    fn fourteen_equations_hold_on_the_poses() {
        let decl = parse_declaration(GENERAL_6R).unwrap();
        let chain = derive_chain(&decl.chains[0]).unwrap();
        let spent = crate::cas::limits::work_spent();
        let g = derive_general_inverse(&chain).unwrap();
        let derived = crate::cas::limits::work_spent() - spent;
        crate::emit::emit_general_inverse(&chain, &g).unwrap();
        let emitted = crate::cas::limits::work_spent() - spent - derived;
        // the derivation and its code are cheap beside the chain's (deterministic counts)
        assert!(derived < 20_000 && emitted < 20_000, "{derived}, {emitted}");
        assert!(!g.from_tool);
        assert_eq!(g.roles, [2, 3, 4, 0, 1, 5]);
        assert_eq!((g.lhs.len(), g.rhs.len()), (14 * 27, 14 * 9));
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 6.0 - 3.0
        };
        for _ in 0..5 {
            let q: Vec<f64> = (0..6).map(|_| next()).collect();
            let value = |s: &Symbol| -> Option<f64> {
                if let Some(k) = chain.joints.iter().position(|j| j == s) {
                    return Some(q[k]);
                }
                chain
                    .parameters
                    .iter()
                    .find(|p| p.symbol == *s)
                    .and_then(|p| p.default)
            };
            let t = chain.transform.eval(&value).unwrap();
            let with_pose = |s: &Symbol| -> Option<f64> {
                match g.pose.iter().position(|p| p == s) {
                    Some(k) if k < 9 => Some(t[4 * (k / 3) + k % 3]),
                    Some(k) => Some(t[4 * (k - 9) + 3]),
                    None => value(s),
                }
            };
            let vectors: Vec<f64> = g
                .vectors
                .iter()
                .map(|v| v.eval(&with_pose).unwrap())
                .collect();
            let with_vectors = |s: &Symbol| -> Option<f64> {
                match g.vector_symbols.iter().position(|v| v == s) {
                    Some(k) => Some(vectors[k]),
                    None => value(s),
                }
            };
            let products = |joints: &[usize]| -> Vec<f64> {
                let mut out = vec![1.0];
                for &j in joints {
                    let (c, s) = (q[j].cos(), q[j].sin());
                    out = out.iter().flat_map(|&x| [x, x * c, x * s]).collect();
                }
                out
            };
            let (left, right) = (products(&g.roles[..3]), products(&g.roles[3..5]));
            for k in 0..EQUATIONS {
                let l: f64 = (0..27)
                    .map(|i| g.lhs[27 * k + i].eval(&value).unwrap() * left[i])
                    .sum();
                let r: f64 = (0..9)
                    .map(|i| g.rhs[9 * k + i].eval(&with_vectors).unwrap() * right[i])
                    .sum();
                assert!(
                    (l - r).abs() < 1e-12 * (1.0 + l.abs()),
                    "equation {k}: {l} vs {r}"
                );
            }
        }
    }
}
