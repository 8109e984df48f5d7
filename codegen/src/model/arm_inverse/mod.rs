//! The closed-form inverse kinematics of a serial arm, found from its table alone.
//!
//! The end transform is `T = E_0 E_1 ... E_n` (base, rows, tool). For every split of the
//! elements into `L M R`, `L^-1 T R^-1 = M` gives twelve scalar equations, and the squared
//! length of its translation one more (`|t(L^-1 T R^-1)|^2 = |t(M)|^2`, which no rotation at
//! either end of `M` enters: the wrist centre's distance for a spherical wrist, the law of
//! cosines for three parallel axes). Each equation is exact on the poses, because `E^-1 E = I`
//! is checked exactly for every element and the pose's rotation is orthogonal. The search then takes the joints one at a time, each from
//! equations in which it is the only unknown left:
//!
//! - two equations `a_i cos x + b_i sin x + c_i = 0` whose determinant `a_1 b_2 - a_2 b_1` is
//!   not identically zero give `cos x` and `sin x`, so one root (preferred: no branch);
//! - one such equation gives two roots, `atan2(b, a) ± acos(-c / hypot(a, b))`;
//! - for a prismatic joint, an equation linear (one root) or quadratic (two) in it.
//!
//! A step whose determinant is a non-zero constant is taken before one whose determinant
//! can vanish, so a singular set (the wrist's `s_5 = 0`) is met by as few steps as possible.

mod equations;
mod general;
mod general_check;
mod mirror;
mod poses;

use super::chain::SerialChain;
use super::decl::ChainDecl;
use super::task::{chain_task, ArmTask};
use crate::cas::{Atom, AtomId, CasError, Matrix, Mono, Poly, Symbol, SymbolKind, Q};
use equations::{equations, on_task, pose_symbols, unsupported, Equation};
pub use general::{GeneralInverse, EQUATIONS as GENERAL_EQUATIONS};
pub use mirror::{describe as describe_mirror, StepMirror};
use poses::{behaviour, pair_behaviour, OnPoses, Sampled, Samples};
use rustc_hash::{FxHashMap, FxHashSet};

/// How a step finds its joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
    /// Where the equations come from, for the documentation.
    pub sources: Vec<String>,
    /// The determinant (or, for two roots, `a^2 + b^2`; for a prismatic joint the leading
    /// coefficient) as a polynomial in the joints over the poses the arm reaches: where it
    /// vanishes, the step does not determine its joint.
    pub on_poses: Option<Poly>,
    /// Whether the equations are lengths (the translation) rather than rotation entries,
    /// which sets the scale a vanishing determinant is measured against.
    pub length_scaled: bool,
    /// Its value at the second root of an earlier two-root step, from its value at the first.
    pub mirror: Option<StepMirror>,
    /// The equations used (by index among the arm's), in the order of the coefficients.
    used: Vec<usize>,
}

/// The derived inverse.
#[derive(Clone, Debug)]
pub struct ArmInverse {
    /// The steps in order: one per joint.
    pub steps: Vec<ArmStep>,
    /// The symbols standing for the pose: the rotation row-major, then the translation.
    pub pose: [Symbol; 12],
    /// The part of the pose the steps read and reach: the whole pose for six joints.
    pub task: ArmTask,
}

fn size(ps: &[Poly]) -> usize {
    ps.iter().map(Poly::len).sum()
}

/// The joint a step solves for, with its cosine's and sine's atoms and its bit in the joint
/// masks, made once per joint rather than once per equation looked at.
struct Unknown<'a> {
    symbol: &'a Symbol,
    cos: AtomId,
    sin: AtomId,
    bit: u64,
}

/// `a cos x + b sin x + c` with `a`, `b`, `c` free of `x`, read off the terms: each is `cos x`
/// or `sin x` (to the first power, not both) times a monomial free of `x`, or free of `x`
/// (the recombination is checked only for the steps chosen, in [`confirm`]). `involved`
/// holds the joints each atom involves (bit `j` for joint `j`).
fn trig_form(e: &Equation, x: &Unknown, involved: &FxHashMap<AtomId, u64>) -> Option<Vec<Poly>> {
    let (cos, sin) = (x.cos, x.sin);
    let mut parts: [Vec<(Mono, Q)>; 3] = Default::default();
    for (m, q) in e.poly.terms() {
        let (dc, ds) = (m.degree(cos), m.degree(sin));
        let part = match (dc, ds) {
            (1, 0) => 0,
            (0, 1) => 1,
            (0, 0) => 2,
            _ => return None,
        };
        let rest = Mono(
            m.factors()
                .iter()
                .copied()
                .filter(|&(a, _)| a != cos && a != sin)
                .collect(),
        );
        for &(a, _) in rest.factors() {
            let free = involved
                .get(&a)
                .map_or_else(|| !a.involves(x.symbol), |mask| mask & x.bit == 0);
            if !free {
                return None;
            }
        }
        parts[part].push((rest, q.clone()));
    }
    Some(parts.into_iter().map(Poly::from_terms).collect())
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

/// `a cos x + b sin x + c` of an equation, with `a`, `b` at the samples.
struct TrigForm {
    coefficients: Vec<Poly>,
    sampled: [Sampled; 2],
}

/// Where a candidate stands among a joint's: a single equation `k` at `(k, 0)`, the pair
/// `k < l` at `(k, l)`. The best step is the least (rank, position), so the choice does not
/// depend on the order the candidates are looked at.
type Position = (usize, usize);

/// How a step ranks, lower first (see `Ranked`).
type Rank = (u8, usize, usize);

/// The best candidate so far, with its rank and position.
type Best = Option<(Rank, Position, ArmStep)>;

/// What the search knows of one revolute joint from the stages so far. An equation in which
/// the joint is the only unknown left stays so as more joints are solved, so each stage
/// looks only at the equations new to it (alone and in pairs with every one before), and the
/// best of the earlier ones stands.
#[derive(Default)]
struct TrigCandidates<'a> {
    /// The equations looked at (by index), whether or not they gave a form.
    looked: FxHashSet<usize>,
    /// Those that gave one: index, equation, form and the size of its coefficients.
    forms: Vec<(usize, &'a Equation, TrigForm, usize)>,
    best: Best,
}

/// The form, or `None` where the equation is not one or its `a`, `b` vanish on the poses (it
/// says nothing of `x` there).
fn trig_form_sampled(
    e: &Equation,
    x: &Unknown,
    involved: &FxHashMap<AtomId, u64>,
    samples: &mut Samples,
) -> Result<Option<TrigForm>, CasError> {
    let Some(c) = trig_form(e, x, involved) else {
        return Ok(None);
    };
    if c[0].is_zero() && c[1].is_zero() {
        return Ok(None);
    }
    let sampled = [samples.eval(&c[0])?, samples.eval(&c[1])?];
    let [a, b] = &sampled;
    let vanishes = (0..a.values.len())
        .all(|k| a.values[k].abs() + b.values[k].abs() <= poses::tolerance(a.size[k] + b.size[k]));
    Ok((!vanishes).then_some(TrigForm {
        coefficients: c,
        sampled,
    }))
}

/// A step and how it ranks (lower first): a determinant constant on the poses, one that can
/// vanish (the fewer joints it depends on, the better: a singular set, not an accident of the
/// equations chosen), two roots; then the size of the coefficients.
type Ranked = (Rank, ArmStep);

/// The best step for `x` from the equations in which it is the only unknown left.
fn best_step<'a>(
    unknown: &Unknown,
    involved: &FxHashMap<AtomId, u64>,
    equations: &[(usize, &'a Equation)],
    samples: &mut Samples,
    known: &mut TrigCandidates<'a>,
) -> Result<Option<Ranked>, CasError> {
    let x = unknown.symbol;
    // a step is built (its coefficients cloned) only when it ranks better than the best so
    // far: the pairs alone are quadratic in the equations
    if x.kind() == SymbolKind::Prismatic {
        return polynomial_step(x, equations, samples);
    }
    let old = known.forms.len();
    for &(k, e) in equations {
        if known.looked.insert(k) {
            if let Some(f) = trig_form_sampled(e, unknown, involved, samples)? {
                let cost = size(&f.coefficients);
                known.forms.push((k, e, f, cost));
            }
        }
    }
    let beats = |best: &Best, rank: Rank, at: Position| {
        best.as_ref().is_none_or(|(r, p, _)| (rank, at) < (*r, *p))
    };
    for (k, e, f, cost) in &known.forms[old..] {
        let rank = (2, 0, *cost);
        if beats(&known.best, rank, (*k, 0)) {
            let s = arm_step(x, ArmStepKind::Trig, f.coefficients.clone(), &[(*k, e)]);
            known.best = Some((rank, (*k, 0), s));
        }
    }
    known.best = best_pair(known, old, x);
    Ok(known.best.as_ref().map(|(rank, _, s)| (*rank, s.clone())))
}

/// The best step for the prismatic joint `x`: a linear or quadratic polynomial in it.
fn polynomial_step(
    x: &Symbol,
    equations: &[(usize, &Equation)],
    samples: &mut Samples,
) -> Result<Option<Ranked>, CasError> {
    let step =
        |kind, coefficients, used: &[(usize, &Equation)]| arm_step(x, kind, coefficients, used);
    let mut best: Option<Ranked> = None;
    let better = |best: &Option<Ranked>, rank: Rank| best.as_ref().is_none_or(|(r, _)| rank < *r);
    for &(k, e) in equations {
        let Some(c) = polynomial_form(e, x) else {
            continue;
        };
        let cost = size(&c);
        let lead = c.last().cloned().unwrap_or_else(Poly::zero);
        let values = samples.eval(&lead)?;
        let b = behaviour(&values, &values.size, |_| usize::MAX);
        if b.zero {
            continue;
        }
        if c.len() == 2 {
            let rank = (u8::from(!b.constant), b.depends, cost);
            if better(&best, rank) {
                let s = step(
                    ArmStepKind::Linear,
                    vec![c[1].clone(), c[0].clone()],
                    &[(k, e)],
                );
                best = Some((rank, s));
            }
        } else if better(&best, (2, 0, cost)) {
            let s = step(
                ArmStepKind::Quadratic,
                vec![c[2].clone(), c[1].clone(), c[0].clone()],
                &[(k, e)],
            );
            best = Some(((2, 0, cost), s));
        }
    }
    Ok(best)
}

/// A step for `x` of `kind` from the equations `used`.
fn arm_step(
    x: &Symbol,
    kind: ArmStepKind,
    coefficients: Vec<Poly>,
    used: &[(usize, &Equation)],
) -> ArmStep {
    ArmStep {
        joint: x.clone(),
        kind,
        coefficients,
        sources: used.iter().map(|(_, e)| e.source.to_string()).collect(),
        on_poses: None,
        length_scaled: used.iter().any(|(_, e)| e.length_scaled),
        mirror: None,
        used: used.iter().map(|&(k, _)| k).collect(),
    }
}

/// The best of the best so far and the pairs of trigonometric forms with a new equation (one
/// at `old` or after): ranked by their determinant on the samples.
fn best_pair<'a>(known: &mut TrigCandidates<'a>, old: usize, x: &Symbol) -> Best {
    let beats = |best: &Best, rank: Rank, at: Position| {
        best.as_ref().is_none_or(|(r, p, _)| (rank, at) < (*r, *p))
    };
    // The pairs with a new equation, by their cost: no pair ranks better than a constant
    // determinant of its cost, so once that cannot beat the best so far, neither can any pair
    // after it.
    let mut by_cost: Vec<usize> = (0..known.forms.len()).collect();
    by_cost.sort_by_key(|&i| (known.forms[i].3, known.forms[i].0));
    let cannot_beat = |best: &Best, cost| best.as_ref().is_some_and(|(r, _, _)| (0, 0, cost) > *r);
    let forms = &known.forms;
    let mut best = known.best.take();
    // the pairs' determinants and their tolerances at the samples, in two buffers for all
    let mut det = match forms.first() {
        Some((_, _, f, _)) => f.sampled[0].clone(),
        None => return None,
    };
    let mut tol = det.values.clone();
    for (a, &first) in by_cost.iter().enumerate() {
        // the cheapest pair left pairs this one with the next: past the best, all are
        if let Some(&next) = by_cost.get(a + 1) {
            if cannot_beat(&best, forms[first].3 + forms[next].3) {
                break;
            }
        }
        for &second in &by_cost[a + 1..] {
            let cost = forms[first].3 + forms[second].3;
            if cannot_beat(&best, cost) {
                break;
            }
            if first < old && second < old {
                continue;
            }
            let (i, j) = if forms[first].0 < forms[second].0 {
                (first, second)
            } else {
                (second, first)
            };
            let ((k, e, f, _), (l, g, h, _)) = (&forms[i], &forms[j]);
            // the joints a determinant depends on matter only against a best of the same kind
            let most = |constant: bool| match &best {
                Some(((kind, depends, _), _, _)) => match u8::from(!constant).cmp(kind) {
                    std::cmp::Ordering::Greater => 0,
                    std::cmp::Ordering::Equal => *depends,
                    std::cmp::Ordering::Less => usize::MAX,
                },
                None => usize::MAX,
            };
            let b = pair_behaviour(&f.sampled, &h.sampled, &mut det, &mut tol, most);
            if b.zero {
                continue;
            }
            let rank = (u8::from(!b.constant), b.depends, cost);
            if beats(&best, rank, (*k, *l)) {
                let mut coefficients = f.coefficients.clone();
                coefficients.extend(h.coefficients.iter().cloned());
                let s = arm_step(x, ArmStepKind::Pair, coefficients, &[(*k, e), (*l, g)]);
                best = Some((rank, (*k, *l), s));
            }
        }
    }
    best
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
        let back = Poly::dot(basis.iter().zip(part));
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
///
/// The search runs first on the entries and squared lengths of the splits; only where they
/// do not decouple the table does it run again with the translations of the splits'
/// inverses as well (a chain decoupled from the tool side), so an arm that decoupled without
/// them keeps its steps.
pub fn derive_arm_inverse(chain: &SerialChain) -> Result<ArmInverse, CasError> {
    let decl = &chain.decl;
    let task = chain_task(decl, &chain.jacobian)?;
    let joints = arm_joints(decl, &task)?;
    let pose = pose_symbols(decl);
    let (elems, names) = arm_elements(chain, &joints)?;
    let setting = Setting {
        chain,
        task: &task,
        joints: &joints,
        pose: &pose,
        elems: &elems,
    };
    let steps = match search(&setting, equations(&elems, &names, &pose, false)?)? {
        Ok(steps) => steps,
        // where the second search runs out of budget, the first one's stop is the reason
        Err(first) => {
            match equations(&elems, &names, &pose, true).and_then(|all| search(&setting, all)) {
                Ok(Ok(steps)) => steps,
                Ok(Err(stopped)) => return Err(not_decoupled(&stopped, &joints, &task)),
                Err(_) => return Err(not_decoupled(&first, &joints, &task)),
            }
        }
    };
    Ok(ArmInverse { steps, pose, task })
}

/// The elimination of a six-revolute arm of full pose that the closed forms do not reach
/// (Raghavan and Roth's fourteen equations, [`GeneralInverse`]), or why there is none.
pub fn derive_general_inverse(chain: &SerialChain) -> Result<GeneralInverse, CasError> {
    let decl = &chain.decl;
    let task = chain_task(decl, &chain.jacobian)?;
    let mechanism = !decl.legs.is_empty() || !decl.rods.is_empty();
    if !task.is_full() || !decl.free_joints.is_empty() || mechanism {
        return Err(unsupported(
            "the elimination of a general arm takes a serial chain of six joints and the whole \
             pose"
                .into(),
        ));
    }
    let joints = arm_joints(decl, &task)?;
    let pose = pose_symbols(decl);
    let (elems, names) = arm_elements(chain, &joints)?;
    if elems.len() != 6 {
        return Err(unsupported(format!(
            "the elimination of a general arm needs each of its six joints in an element of              its own, and it has {} elements",
            elems.len()
        )));
    }
    let taken = |n: &str| {
        decl.parameters.iter().any(|p| p.symbol.name() == n)
            || decl.joints.iter().any(|j| j.symbol.name() == n)
    };
    let accept = |g: &GeneralInverse| Ok(!general_check::vanishes(chain, g)?);
    general::derive_general((&elems, &names, &chain.joints), &pose, &taken, &accept)
}

/// The general elimination of an arm whose closed-form search failed with `failed`: where
/// the table does not decouple, the elimination or both reasons; where the search ran out of
/// budget, the elimination or that stop.
pub fn general_after(chain: &SerialChain, failed: CasError) -> Result<GeneralInverse, CasError> {
    match failed {
        CasError::Unsupported(why) => derive_general_inverse(chain).map_err(|e| match e {
            CasError::Unsupported(general) => unsupported(format!("{why}; and {general}")),
            e => e,
        }),
        CasError::TooLarge(why) => {
            derive_general_inverse(chain).map_err(|_| CasError::TooLarge(why))
        }
        e => Err(e),
    }
}

/// What one search of the steps works on.
struct Setting<'a> {
    chain: &'a SerialChain,
    task: &'a ArmTask,
    /// The joints to solve for (the chain's, less those the caller gives).
    joints: &'a [Symbol],
    pose: &'a [Symbol; 12],
    elems: &'a [Matrix],
}

/// The steps from the equations `all`, or the steps found before no equation was left with
/// one unknown.
fn search(
    at: &Setting,
    all: Vec<Equation>,
) -> Result<Result<Vec<ArmStep>, Vec<ArmStep>>, CasError> {
    let Setting {
        chain,
        task,
        joints,
        pose,
        elems,
    } = *at;
    let decl = &chain.decl;
    let holder = holders(elems, joints);
    // the end transform the chain's derivation already has: base, rows and tool
    let fk = &chain.transform;
    let mut all = all;
    if !task.is_full() {
        all = on_task(all, task, pose, fk, joints)?;
    }
    let mut all = without_repeats(all);
    let involved = mark_joints(&mut all, joints);
    let on_poses = OnPoses::new(pose, fk);
    let mut samples = Samples::new(decl, joints, &holder, pose, elems)?;
    let mut solved = vec![false; joints.len()];
    let mut known: Vec<TrigCandidates> = joints.iter().map(|_| TrigCandidates::default()).collect();
    let unknowns: Vec<Unknown> = joints
        .iter()
        .enumerate()
        .map(|(k, j)| Unknown {
            symbol: j,
            cos: AtomId::of(Atom::Cos(j.clone())),
            sin: AtomId::of(Atom::Sin(j.clone())),
            bit: 1 << k,
        })
        .collect();
    // the equations in which one unknown is left, refilled for each joint at each stage
    let mut alone: Vec<(usize, &Equation)> = Vec::with_capacity(all.len());
    let mut steps: Vec<ArmStep> = Vec::new();
    while steps.len() < joints.len() {
        let mut best: Option<((u8, usize, usize), usize, ArmStep)> = None;
        let solved_mask = (0..joints.len())
            .filter(|&j| solved[j])
            .fold(0u64, |mask, j| mask | 1 << j);
        for (index, x) in unknowns.iter().enumerate() {
            if solved[index] {
                continue;
            }
            alone.clear();
            alone.extend(
                all.iter()
                    .enumerate()
                    .filter(|(_, e)| e.joints & !solved_mask == x.bit),
            );
            let ranked = best_step(x, &involved, &alone, &mut samples, &mut known[index])?;
            if let Some((rank, s)) = ranked {
                if best
                    .as_ref()
                    .is_none_or(|(r, i, _)| (rank, index) < (*r, *i))
                {
                    best = Some((rank, index, s));
                }
            }
        }
        let Some((_, _, mut step)) = best else {
            return Ok(Err(steps));
        };
        // the equations in the order of the step's coefficients
        let used: Vec<&Equation> = step.used.iter().filter_map(|&k| all.get(k)).collect();
        step.on_poses = Some(confirm(&step, &used, &on_poses)?);
        if let Some(i) = joints.iter().position(|j| *j == step.joint) {
            solved[i] = true;
        }
        steps.push(step);
    }
    mirror::find_mirrors(&mut steps);
    Ok(Ok(steps))
}

/// The joints of a chain whose inverse can be searched for, one per degree of freedom of its
/// task, or why not.
fn arm_joints(decl: &ChainDecl, task: &ArmTask) -> Result<Vec<Symbol>, CasError> {
    // a mechanism's chain is searched as an arm's where the pose determines its joints
    if !decl.legs.is_empty() && !decl.inverse_requested && decl.inverse.is_empty() {
        return Err(unsupported(
            "a closed-loop mechanism's inverse comes from its declared steps, or from its \
             chain's with `solve inverse;`"
                .into(),
        ));
    }
    if !decl.inverse.is_empty() {
        return Err(unsupported(
            "the chain declares its inverse steps; `solve inverse;` asks for them to be found \
             instead, so give one or the other"
                .into(),
        ));
    }
    let given = |s: &Symbol| decl.free_joints.iter().any(|g| g.value == *s);
    let joints: Vec<Symbol> = (decl.joints.iter())
        .map(|j| j.symbol.clone())
        .filter(|s| !given(s))
        .collect();
    let name_them = || {
        let last = decl.joints.last().map_or("q7", |j| j.symbol.name());
        format!(
            "; name the joints the caller gives with `solve inverse {{ free {last}; }}` and the \
             inverse solves for the others"
        )
    };
    if joints.len() > 6 {
        return Err(unsupported(format!(
            "a closed-form inverse needs six joints for a full pose, this chain has {}{}",
            joints.len(),
            if decl.free_joints.is_empty() {
                name_them()
            } else {
                format!(" besides the {} given", decl.free_joints.len())
            }
        )));
    }
    if joints.len() != task.dof() {
        let more = joints.len() > task.dof() && decl.free_joints.is_empty();
        return Err(unsupported(format!(
            "the task `{}` has {} degrees of freedom and the chain {} joints{}{}",
            task.describe(),
            task.dof(),
            joints.len(),
            if decl.free_joints.is_empty() {
                String::new()
            } else {
                format!(
                    " to solve for (besides the {} given)",
                    decl.free_joints.len()
                )
            },
            if more { name_them() } else { String::new() }
        )));
    }
    Ok(joints)
}

/// The arm's elements (base, rows, tool), each constant one merged into its neighbour, with
/// their names in the equations' sources (`B`, `A1`, ..., `T_tool`).
fn arm_elements(
    chain: &SerialChain,
    joints: &[Symbol],
) -> Result<(Vec<Matrix>, Vec<String>), CasError> {
    let decl = &chain.decl;
    let mut elems = Vec::new();
    let mut names = Vec::new();
    if let Some(b) = &decl.base {
        elems.push(Matrix::from_exprs(4, 4, b)?);
        names.push("B".to_string());
    }
    for (k, e) in chain.rows.iter().enumerate() {
        elems.push(e.clone());
        names.push(format!("A{}", k + 1));
    }
    if let Some(t) = &decl.tool {
        elems.push(Matrix::from_exprs(4, 4, t)?);
        names.push("T_tool".to_string());
    }
    // a constant element (a fixed transform, a row without a joint) joins the next one (the
    // last joins the one before): fewer elements, fewer splits to search, the same equations
    merge_constants(elems, names, joints)
}

/// The elements each joint is in (one, or more where a row's angle is a sum of joints, as a
/// parallelogram's that keeps a flange level).
fn holders(elems: &[Matrix], joints: &[Symbol]) -> Vec<Vec<usize>> {
    (joints.iter())
        .map(|j| {
            (0..elems.len())
                .filter(|&k| elems[k].entries().iter().any(|p| p.involves(j)))
                .collect()
        })
        .collect()
}

/// Marks each equation with the joints it involves (bit `j` for joint `j`), and returns the
/// joints of each atom, found once per atom (an equation involves their union).
fn mark_joints(all: &mut [Equation], joints: &[Symbol]) -> FxHashMap<AtomId, u64> {
    let mut involved: FxHashMap<AtomId, u64> = FxHashMap::default();
    for e in all.iter_mut() {
        let mut flags = 0;
        for (m, _) in e.poly.terms() {
            for &(a, _) in m.factors() {
                flags |= *involved.entry(a).or_insert_with(|| {
                    (joints.iter().enumerate())
                        .filter(|(_, j)| a.involves(j))
                        .fold(0, |mask, (k, _)| mask | 1 << k)
                });
            }
        }
        e.joints = flags;
    }
    involved
}

/// Why the search stopped: what it found, and the joints no equation leaves alone.
fn not_decoupled(steps: &[ArmStep], joints: &[Symbol], task: &ArmTask) -> CasError {
    let quoted = |j: &Symbol| format!("`{}`", j.name());
    let found: Vec<String> = steps.iter().map(|s| quoted(&s.joint)).collect();
    let left: Vec<String> = (joints.iter())
        .filter(|j| !steps.iter().any(|s| s.joint == **j))
        .map(quoted)
        .collect();
    unsupported(format!(
        "the table does not decouple: after {} no equation of a split `L^-1 T R^-1 = M` \
         (of its translation's length, or of the translation of its inverse) leaves one of \
         {} alone in the form \
         `a cos x + b sin x + c = 0` (or a polynomial of degree at most 2 in a \
         prismatic joint){}; closed forms exist for a spherical wrist or three parallel \
         axes",
        if found.is_empty() {
            "nothing".to_string()
        } else {
            found.join(", ")
        },
        left.join(", "),
        if task.is_full() {
            String::new()
        } else {
            format!(" reading only the task `{}`", task.describe())
        }
    ))
}

/// The equations with each one that repeats an earlier one (or its negation) dropped: about
/// half of an arm's splits give an equation another split gave. A repeat has the same form
/// and cost as the first and comes after it, and a pair with the first is degenerate, so it
/// never ranks better; without it, the pairs the search looks at are about a quarter.
fn without_repeats(all: Vec<Equation>) -> Vec<Equation> {
    let mut seen: FxHashMap<u64, Vec<usize>> = FxHashMap::default();
    let mut out: Vec<Equation> = Vec::with_capacity(all.len());
    for e in all {
        let same = seen.entry(e.poly.hash_up_to_sign()).or_default();
        let repeat = same
            .iter()
            .any(|&k| out[k].poly == e.poly || out[k].poly.is_negation_of(&e.poly));
        if !repeat {
            same.push(out.len());
            out.push(e);
        }
    }
    out
}

/// `elements` with each constant one multiplied into the one before (as a D-H row's
/// constant part follows its joint), those before the first joint into the first; the names
/// joined (`A2 F1`).
fn merge_constants(
    elements: Vec<Matrix>,
    names: Vec<String>,
    joints: &[Symbol],
) -> Result<(Vec<Matrix>, Vec<String>), CasError> {
    let moves = |m: &Matrix| {
        m.entries()
            .iter()
            .any(|p| joints.iter().any(|j| p.involves(j)))
    };
    let mut out: Vec<(Matrix, String)> = Vec::new();
    let mut leading: Option<(Matrix, String)> = None;
    for (m, n) in elements.into_iter().zip(names) {
        if moves(&m) {
            let (m, n) = match leading.take() {
                Some((c, cn)) => (c.mul(&m)?, format!("{cn} {n}")),
                None => (m, n),
            };
            out.push((m, n));
        } else {
            match out.pop() {
                Some((p, pn)) => out.push((p.mul(&m)?, format!("{pn} {n}"))),
                None => {
                    leading = Some(match leading.take() {
                        Some((c, cn)) => (c.mul(&m)?, format!("{cn} {n}")),
                        None => (m, n),
                    })
                }
            }
        }
    }
    if let Some(c) = leading {
        out.push(c);
    }
    Ok(out.into_iter().unzip())
}
