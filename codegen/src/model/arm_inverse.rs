//! The closed-form inverse kinematics of a serial arm, found from its table alone.
//!
//! The end transform is `T = E_0 E_1 ... E_n` (base, rows, tool). For every split of the
//! elements into `L M R`, `L^-1 T R^-1 = M` gives twelve scalar equations, and the squared
//! length of its translation one more (`|t(L^-1 T R^-1)|^2 = |t(M)|^2`, which no rotation at
//! either end of `M` enters: the wrist centre's distance for a spherical wrist, the law of
//! cosines for three parallel axes). Each equation is exact, because `E^-1 E = I` is checked
//! exactly for every element. The search then takes the joints one at a time, each from
//! equations in which it is the only unknown left:
//!
//! - two equations `a_i cos x + b_i sin x + c_i = 0` whose determinant `a_1 b_2 - a_2 b_1` is
//!   not identically zero give `cos x` and `sin x`, so one root (preferred: no branch);
//! - one such equation gives two roots, `atan2(b, a) ± acos(-c / hypot(a, b))`;
//! - for a prismatic joint, an equation linear (one root) or quadratic (two) in it.
//!
//! A step whose determinant is a non-zero constant is taken before one whose determinant
//! can vanish, so a singular set (the wrist's `s_5 = 0`) is met by as few steps as possible.

use super::decl::ChainDecl;
use super::mechanism::elements;
use crate::cas::number::to_f64;
use crate::cas::{collect, AtomId, CasError, Matrix, Mono, Poly, Symbol, SymbolKind};
use std::collections::HashMap;
use std::rc::Rc;

/// How a step finds its joint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ArmStepKind {
    /// `a cos x + b sin x + c = 0`: two roots.
    Trig,
    /// Two such equations: `cos x`, `sin x` by Cramer's rule, one root.
    Pair,
    /// `a x + b = 0` for a prismatic joint: one root.
    Linear,
    /// `a x^2 + b x + c = 0` for a prismatic joint: two roots.
    Quadratic,
}

/// One derived step.
#[derive(Clone, Debug)]
pub struct ArmStep {
    /// The joint it yields.
    pub joint: Symbol,
    /// How.
    pub kind: ArmStepKind,
    /// `[a, b, c]` (trig, quadratic), `[a1, b1, c1, a2, b2, c2]` (pair), `[a, b]` (linear),
    /// in the pose entries, the parameters and the joints of earlier steps.
    pub coefficients: Vec<Poly>,
    /// The determinant of a pair (`a1 b2 - a2 b1`), the leading coefficient of a linear step.
    pub determinant: Option<Poly>,
    /// Where the equations come from, for the documentation.
    pub sources: Vec<String>,
    /// The determinant (or, for two roots, `a^2 + b^2`; for a prismatic joint the leading
    /// coefficient) as a polynomial in the joints over the poses the arm reaches: where it
    /// vanishes, the step does not determine its joint.
    pub on_poses: Option<Poly>,
    /// Whether the equations are lengths (the translation) rather than rotation entries,
    /// which sets the scale a vanishing determinant is measured against.
    pub length_scaled: bool,
}

/// The derived inverse.
#[derive(Clone, Debug)]
pub struct ArmInverse {
    /// The steps in order: one per joint.
    pub steps: Vec<ArmStep>,
    /// The symbols standing for the pose: the rotation row-major, then the translation.
    pub pose: [Symbol; 12],
}

/// One scalar equation `poly = 0` of a split.
struct Equation {
    poly: Poly,
    source: String,
    length_scaled: bool,
    /// Whether it involves each joint.
    joints: Vec<bool>,
}

fn unsupported(msg: String) -> CasError {
    CasError::Unsupported(msg)
}

/// `[R^T, -R^T t]`, checked to be the inverse exactly.
fn rigid_inverse(m: &Matrix, what: &str) -> Result<Matrix, CasError> {
    let mut inv = Matrix::identity(4);
    for r in 0..3 {
        for c in 0..3 {
            inv.set(r, c, m.get(c, r).clone());
        }
        let t = (0..3).fold(Poly::zero(), |acc, k| {
            acc.sub(&m.get(k, r).mul(m.get(k, 3)))
        });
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
fn pose_symbols(decl: &ChainDecl) -> [Symbol; 12] {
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
fn equations(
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
    let mut out = Vec::new();
    let mut left_inv = Matrix::identity(4);
    for k in 0..n {
        if k > 0 {
            left_inv = inverses[k - 1].mul(&left_inv)?;
        }
        let mut middle = Matrix::identity(4);
        for m in k + 1..=n {
            middle = middle.mul(&elems[m - 1])?;
            let lhs = left_inv.mul(&t_right[m])?;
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
            let square = |m: &Matrix| {
                (0..3).fold(Poly::zero(), |acc, r| {
                    acc.add(&m.get(r, 3).mul(m.get(r, 3)))
                })
            };
            let poly = square(&lhs).sub(&square(&middle));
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

fn size(ps: &[Poly]) -> usize {
    ps.iter().map(Poly::len).sum()
}

/// `a cos x + b sin x + c` with `a`, `b`, `c` free of `x` (`collect` splits the terms, so
/// the recombination is checked only for the steps chosen, in [`confirm`]).
fn trig_form(e: &Equation, x: &Symbol) -> Option<Vec<Poly>> {
    let basis = [Poly::cos_of(x), Poly::sin_of(x), Poly::one()];
    let col = collect(&e.poly, &basis).ok()?;
    if col.coefficients.iter().any(|c| c.involves(x)) {
        return None;
    }
    Some(col.coefficients)
}

/// The coefficients in a prismatic `x`, constant term first, when of degree 1 or 2.
fn polynomial_form(e: &Equation, x: &Symbol) -> Option<Vec<Poly>> {
    let atom = *Poly::sym(x).atoms().iter().next()?;
    let coeffs = e.poly.coefficients_in(atom);
    if !(2..=3).contains(&coeffs.len()) || coeffs.iter().any(|c| c.involves(x)) {
        return None;
    }
    Some(coeffs)
}

/// `p` with the pose symbols replaced by the end transform's entries: its value at every
/// pose the arm reaches, as a polynomial in the joints. The pose symbols are not independent
/// (the rotation is orthogonal, the pose reachable), so whether a determinant or a
/// coefficient vanishes is decided on the poses, not on `p`.
struct OnPoses {
    atoms: Vec<(AtomId, Poly)>,
}

impl OnPoses {
    fn new(pose: &[Symbol; 12], fk: &Matrix) -> OnPoses {
        let atoms = (0..12)
            .filter_map(|k| {
                let atom = *Poly::sym(&pose[k]).atoms().iter().next()?;
                let entry = if k < 9 {
                    fk.get(k / 3, k % 3).clone()
                } else {
                    fk.get(k - 9, 3).clone()
                };
                Some((atom, entry))
            })
            .collect();
        OnPoses { atoms }
    }

    fn apply(&self, p: &Poly) -> Result<Poly, CasError> {
        let mut out = Poly::zero();
        for (mono, q) in p.terms() {
            let mut term = Poly::one();
            let mut rest = Vec::new();
            for &(a, e) in mono.factors() {
                match self.atoms.iter().find(|(b, _)| *b == a) {
                    Some((_, value)) => term = term.try_mul(&value.pow(e)?)?,
                    None => rest.push((a, e)),
                }
            }
            let rest = Poly::term(Mono(rest), q.clone());
            out = out.add(&term.try_mul(&rest)?);
        }
        Ok(out)
    }
}

/// Sample poses the arm reaches, to rank candidate steps quickly: each a configuration with
/// its pose, and the same with one joint moved at a time (which tells the joints a
/// determinant depends on over the poses). The chosen step is then confirmed exactly.
struct Samples {
    /// `points[k][0]` is configuration `k`; `points[k][1 + j]` has joint `j` moved.
    points: Vec<Vec<HashMap<AtomId, f64>>>,
    values: Vec<Vec<HashMap<String, f64>>>,
}

const SAMPLES: usize = 3;

impl Samples {
    fn new(
        decl: &ChainDecl,
        joints: &[Symbol],
        pose: &[Symbol; 12],
        fk: &Matrix,
    ) -> Result<Samples, CasError> {
        // a fixed sequence: the ranking, hence the emitted code, is deterministic
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut values = Vec::new();
        for _ in 0..SAMPLES {
            let mut base = HashMap::new();
            for p in &decl.parameters {
                let d = p.default.unwrap_or(1.0);
                base.insert(
                    p.symbol.name().to_string(),
                    d * (0.8 + 0.4 * next()) + 0.01 * next(),
                );
            }
            for j in joints {
                base.insert(j.name().to_string(), 2.0 * next() - 1.0 + 0.3);
            }
            let mut row = vec![base.clone()];
            for j in joints {
                let mut moved = base.clone();
                moved.insert(j.name().to_string(), base[j.name()] + 0.7 + next());
                row.push(moved);
            }
            for v in &mut row {
                let lookup = |s: &Symbol| v.get(s.name()).copied();
                let m = fk.eval(&lookup)?;
                for k in 0..12 {
                    let x = if k < 9 {
                        m[4 * (k / 3) + k % 3]
                    } else {
                        m[4 * (k - 9) + 3]
                    };
                    v.insert(pose[k].name().to_string(), x);
                }
            }
            values.push(row);
        }
        let points = values
            .iter()
            .map(|r| r.iter().map(|_| HashMap::new()).collect())
            .collect();
        Ok(Samples { points, values })
    }

    /// `p` at every sample: `[k][variant]`.
    fn eval(&mut self, p: &Poly) -> Result<Vec<Vec<f64>>, CasError> {
        let mut out = Vec::with_capacity(self.values.len());
        for (row, cache_row) in self.values.iter().zip(&mut self.points) {
            let mut r = Vec::with_capacity(row.len());
            for (v, cache) in row.iter().zip(cache_row.iter_mut()) {
                let mut acc = 0.0;
                for (mono, q) in p.terms() {
                    let mut t = to_f64(q);
                    for &(a, e) in mono.factors() {
                        let x = match cache.get(&a) {
                            Some(x) => *x,
                            None => {
                                let lookup = |s: &Symbol| v.get(s.name()).copied();
                                let x = a.to_expr().eval(&lookup)?;
                                cache.insert(a, x);
                                x
                            }
                        };
                        t *= x.powi(e as i32);
                    }
                    acc += t;
                }
                r.push(acc);
            }
            out.push(r);
        }
        Ok(out)
    }
}

/// How a sampled quantity behaves over the poses.
struct Behaviour {
    zero: bool,
    constant: bool,
    /// The number of joints it depends on.
    depends: usize,
}

/// `values[k][variant]` with `scale[k][variant]` the size of the terms it was made of.
fn behaviour(values: &[Vec<f64>], scale: &[Vec<f64>]) -> Behaviour {
    let tol = |k: usize, v: usize| 1e-9 * (1.0 + scale[k][v]);
    let zero = values
        .iter()
        .enumerate()
        .all(|(k, r)| r.iter().enumerate().all(|(v, x)| x.abs() <= tol(k, v)));
    let first = values[0][0];
    let constant = values.iter().enumerate().all(|(k, r)| {
        r.iter()
            .enumerate()
            .all(|(v, x)| (x - first).abs() <= tol(k, v))
    });
    let variants = values[0].len();
    let depends = (1..variants)
        .filter(|&j| {
            values
                .iter()
                .enumerate()
                .any(|(k, r)| (r[j] - r[0]).abs() > tol(k, j).max(tol(k, 0)))
        })
        .count();
    Behaviour {
        zero,
        constant,
        depends,
    }
}

/// `a cos x + b sin x + c` of an equation, with `a`, `b` at the samples.
struct TrigForm {
    coefficients: Vec<Poly>,
    sampled: [Vec<Vec<f64>>; 2],
}

/// The trig form of each (equation, joint) met so far: the search asks again at every stage.
type FormCache = HashMap<(usize, usize), Option<Rc<TrigForm>>>;

/// The form, or `None` where the equation is not one or its `a`, `b` vanish on the poses (it
/// says nothing of `x` there).
fn trig_form_sampled(
    e: &Equation,
    x: &Symbol,
    samples: &mut Samples,
) -> Result<Option<TrigForm>, CasError> {
    let Some(c) = trig_form(e, x) else {
        return Ok(None);
    };
    if c[0].is_zero() && c[1].is_zero() {
        return Ok(None);
    }
    let sampled = [samples.eval(&c[0])?, samples.eval(&c[1])?];
    let vanishes = sampled[0]
        .iter()
        .flatten()
        .zip(sampled[1].iter().flatten())
        .all(|(a, b)| a.abs() + b.abs() < 1e-9);
    Ok((!vanishes).then_some(TrigForm {
        coefficients: c,
        sampled,
    }))
}

/// A step and how it ranks (lower first): a determinant constant on the poses, one that can
/// vanish (the fewer joints it depends on, the better: a singular set, not an accident of the
/// equations chosen), two roots; then the size of the coefficients.
type Ranked = ((u8, usize, usize), ArmStep);

/// The best step for `x` from the equations in which it is the only unknown left.
fn best_step(
    (joint, x): (usize, &Symbol),
    equations: &[(usize, &Equation)],
    samples: &mut Samples,
    cache: &mut FormCache,
) -> Result<Option<Ranked>, CasError> {
    let step = |kind, coefficients: Vec<Poly>, determinant, used: &[&Equation]| ArmStep {
        joint: x.clone(),
        kind,
        coefficients,
        determinant,
        sources: used.iter().map(|e| e.source.clone()).collect(),
        on_poses: None,
        length_scaled: used.iter().any(|e| e.length_scaled),
    };
    let mut best: Option<Ranked> = None;
    let mut offer = |rank: (u8, usize, usize), s: ArmStep| {
        if best.as_ref().is_none_or(|(r, _)| rank < *r) {
            best = Some((rank, s));
        }
    };
    let abs = |v: &[Vec<f64>]| {
        v.iter()
            .map(|r| r.iter().map(|x| x.abs()).collect())
            .collect::<Vec<Vec<f64>>>()
    };
    if x.kind() == SymbolKind::Prismatic {
        for &(_, e) in equations {
            let Some(c) = polynomial_form(e, x) else {
                continue;
            };
            let cost = size(&c);
            let lead = c.last().cloned().unwrap_or_else(Poly::zero);
            let values = samples.eval(&lead)?;
            let b = behaviour(&values, &abs(&values));
            if b.zero {
                continue;
            }
            if c.len() == 2 {
                let rank = (u8::from(!b.constant), b.depends, cost);
                let s = step(
                    ArmStepKind::Linear,
                    vec![c[1].clone(), c[0].clone()],
                    Some(c[1].clone()),
                    &[e],
                );
                offer(rank, s);
            } else {
                let s = step(
                    ArmStepKind::Quadratic,
                    vec![c[2].clone(), c[1].clone(), c[0].clone()],
                    None,
                    &[e],
                );
                offer((2, 0, cost), s);
            }
        }
        return Ok(best);
    }
    let mut forms: Vec<(&Equation, Rc<TrigForm>)> = Vec::new();
    for &(k, e) in equations {
        let form = match cache.get(&(k, joint)) {
            Some(f) => f.clone(),
            None => {
                let f = trig_form_sampled(e, x, samples)?.map(Rc::new);
                cache.insert((k, joint), f.clone());
                f
            }
        };
        if let Some(f) = form {
            forms.push((e, f));
        }
    }
    for (i, (e, f)) in forms.iter().enumerate() {
        let (c, ab) = (&f.coefficients, &f.sampled);
        offer(
            (2, 0, size(c)),
            step(ArmStepKind::Trig, c.clone(), None, &[e]),
        );
        for (g, h) in &forms[i + 1..] {
            let (d, cd) = (&h.coefficients, &h.sampled);
            let mut det = vec![vec![0.0; ab[0][0].len()]; ab[0].len()];
            let mut scale = det.clone();
            for k in 0..det.len() {
                for v in 0..det[k].len() {
                    let (p, q) = (ab[0][k][v] * cd[1][k][v], cd[0][k][v] * ab[1][k][v]);
                    det[k][v] = p - q;
                    scale[k][v] = p.abs() + q.abs();
                }
            }
            let b = behaviour(&det, &scale);
            if b.zero {
                continue;
            }
            let mut coefficients = c.clone();
            coefficients.extend(d.iter().cloned());
            let rank = (u8::from(!b.constant), b.depends, size(&coefficients));
            offer(rank, step(ArmStepKind::Pair, coefficients, None, &[e, g]));
        }
    }
    Ok(best)
}

/// Confirms exactly what the samples suggested for the chosen step: its equation determines
/// the joint on the poses (a determinant, a leading coefficient, or `a`, `b` not identically
/// zero there). Returns the determinant on the poses (or `a^2 + b^2` for two roots).
fn confirm(step: &ArmStep, equations: &[&Equation], on_poses: &OnPoses) -> Result<Poly, CasError> {
    let c = &step.coefficients;
    // each equation is its coefficients times `cos x`, `sin x`, `1` (or the powers of x)
    let x = &step.joint;
    let basis = match step.kind {
        ArmStepKind::Trig | ArmStepKind::Pair => {
            vec![Poly::cos_of(x), Poly::sin_of(x), Poly::one()]
        }
        ArmStepKind::Linear => vec![Poly::sym(x), Poly::one()],
        ArmStepKind::Quadratic => vec![Poly::sym(x).mul(&Poly::sym(x)), Poly::sym(x), Poly::one()],
    };
    for (k, e) in equations.iter().enumerate() {
        let part = &c[k * basis.len()..(k + 1) * basis.len()];
        let back = basis
            .iter()
            .zip(part)
            .fold(Poly::zero(), |acc, (m, c)| acc.add(&m.mul(c)));
        if back != e.poly {
            return Err(unsupported(format!(
                "the coefficients found for `{}` do not recombine to {}",
                x.name(),
                e.source
            )));
        }
    }
    let value = match step.kind {
        ArmStepKind::Pair => {
            let (a1, b1, a2, b2) = (
                on_poses.apply(&c[0])?,
                on_poses.apply(&c[1])?,
                on_poses.apply(&c[3])?,
                on_poses.apply(&c[4])?,
            );
            a1.try_mul(&b2)?.sub(&a2.try_mul(&b1)?)
        }
        ArmStepKind::Trig => {
            let (a, b) = (on_poses.apply(&c[0])?, on_poses.apply(&c[1])?);
            a.try_mul(&a)?.add(&b.try_mul(&b)?)
        }
        ArmStepKind::Linear | ArmStepKind::Quadratic => on_poses.apply(&c[0])?,
    };
    if value.is_zero() {
        return Err(unsupported(format!(
            "the equations chosen for `{}` vanish identically on the poses ({})",
            step.joint.name(),
            step.sources.join("; ")
        )));
    }
    Ok(value)
}

/// Derives the closed-form inverse of a serial chain, or says why there is none.
pub fn derive_arm_inverse(decl: &ChainDecl) -> Result<ArmInverse, CasError> {
    if !decl.legs.is_empty() {
        return Err(unsupported(
            "a closed-loop mechanism's inverse comes from its declared steps".into(),
        ));
    }
    if !decl.inverse.is_empty() {
        return Err(unsupported(
            "the chain declares its inverse steps; `solve inverse;` asks for them to be found \
             instead, so give one or the other"
                .into(),
        ));
    }
    let joints: Vec<Symbol> = decl.joints.iter().map(|j| j.symbol.clone()).collect();
    if joints.len() != 6 {
        return Err(unsupported(format!(
            "a closed-form inverse needs six joints for a full pose, this chain has {}",
            joints.len()
        )));
    }
    let pose = pose_symbols(decl);
    let mut elems = Vec::new();
    let mut names = Vec::new();
    if let Some(b) = &decl.base {
        elems.push(Matrix::from_exprs(4, 4, b)?);
        names.push("B".to_string());
    }
    for (k, e) in elements(decl)?.into_iter().enumerate() {
        elems.push(e);
        names.push(format!("A{}", k + 1));
    }
    if let Some(t) = &decl.tool {
        elems.push(Matrix::from_exprs(4, 4, t)?);
        names.push("T_tool".to_string());
    }
    for j in &joints {
        let holders = elems
            .iter()
            .filter(|e| e.entries().iter().any(|p| p.involves(j)))
            .count();
        if holders != 1 {
            return Err(unsupported(format!(
                "joint `{}` appears in {holders} rows; the closed-form inverse needs each joint \
                 in one row",
                j.name()
            )));
        }
    }
    let all = equations(&elems, &names, &pose)?;
    let fk = elems
        .iter()
        .try_fold(Matrix::identity(4), |acc, e| acc.mul(e))?;
    let on_poses = OnPoses::new(&pose, &fk);
    let mut samples = Samples::new(decl, &joints, &pose, &fk)?;
    let mut known: Vec<Symbol> = Vec::new();
    let mut solved = vec![false; joints.len()];
    let mut cache = FormCache::new();
    let mut all = all;
    for e in &mut all {
        e.joints = joints.iter().map(|j| e.poly.involves(j)).collect();
    }
    let mut steps = Vec::new();
    while known.len() < joints.len() {
        let mut best: Option<((u8, usize, usize), usize, ArmStep)> = None;
        for (index, x) in joints.iter().enumerate() {
            if known.contains(x) {
                continue;
            }
            let alone: Vec<(usize, &Equation)> = all
                .iter()
                .enumerate()
                .filter(|(_, e)| {
                    e.joints[index]
                        && (0..joints.len()).all(|j| j == index || solved[j] || !e.joints[j])
                })
                .collect();
            if let Some((rank, s)) = best_step((index, x), &alone, &mut samples, &mut cache)? {
                if best
                    .as_ref()
                    .is_none_or(|(r, i, _)| (rank, index) < (*r, *i))
                {
                    best = Some((rank, index, s));
                }
            }
        }
        let Some((_, _, step)) = best else {
            let left: Vec<&str> = joints
                .iter()
                .filter(|j| !known.contains(j))
                .map(Symbol::name)
                .collect();
            return Err(unsupported(format!(
                "the table does not decouple: after {} no equation of a split `L^-1 T R^-1 = M` \
                 (or of its translation's length) leaves one of {} alone in the form \
                 `a cos x + b sin x + c = 0` (or a polynomial of degree at most 2 in a \
                 prismatic joint); closed forms exist for a spherical wrist or three parallel \
                 axes",
                if known.is_empty() {
                    "nothing".to_string()
                } else {
                    known
                        .iter()
                        .map(|j| format!("`{}`", j.name()))
                        .collect::<Vec<_>>()
                        .join(", ")
                },
                left.iter()
                    .map(|j| format!("`{j}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        };
        let mut step = step;
        let used: Vec<&Equation> = all
            .iter()
            .filter(|e| step.sources.contains(&e.source))
            .collect();
        step.on_poses = Some(confirm(&step, &used, &on_poses)?);
        if step.kind == ArmStepKind::Pair {
            let c = &step.coefficients;
            step.determinant = Some(c[0].mul(&c[4]).sub(&c[3].mul(&c[1])));
        }
        if let Some(i) = joints.iter().position(|j| *j == step.joint) {
            solved[i] = true;
        }
        known.push(step.joint.clone());
        steps.push(step);
    }
    Ok(ArmInverse { steps, pose })
}
