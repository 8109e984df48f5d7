//! Closed-loop mechanisms declared as a reference chain plus points and legs: the leg
//! constraints, `J_p` and `D` (`D dTheta/dt = J_p dq/dt`), `J_s` (the twist of the end body at
//! the tool point), their determinants as factors, and the singularity types.

use super::chain::{derive_chain, SerialChain};
use super::decl::{ChainDecl, PointDecl};
use super::elements::{frame_index, relative};
use crate::cas::{canonical, collect, factor_trig, CasError, Factorization, Matrix, Poly, Symbol};

/// One leg: its length symbol, the squared distance of its points (in the earlier of their
/// frames), and the constraint `|leg|^2 - length^2`.
#[derive(Clone, Debug)]
pub struct Leg {
    /// The leg's length symbol.
    pub length: Symbol,
    /// `|leg|^2` in the joint variables.
    pub squared: Poly,
    /// `|leg|^2 - length^2`.
    pub constraint: Poly,
}

/// A singularity condition: a factor and the determinants it divides.
#[derive(Clone, Debug, PartialEq)]
pub struct Singularity {
    /// The factor (irreducible as far as the factorization goes).
    pub factor: Poly,
    /// `A` (of `det J_p`), `B` (of `det J_s` or `det D`), `C` (of both `det J_p` and `det J_s`).
    pub kind: char,
}

/// One step of the forward solution: `a cos x + b sin x + c = 0` for the unknown `x`, with
/// `a`, `b`, `c` in the actives, the parameters and the unknowns solved before.
#[derive(Clone, Debug)]
pub struct ForwardStep {
    /// The joint the step solves for.
    pub unknown: Symbol,
    /// The combined constraint (a sum or difference of leg constraints).
    pub equation: Poly,
    /// `[a, b, c]`.
    pub coefficients: [Poly; 3],
    /// The constraints combined, as written (`L6 - L5`).
    pub source: String,
}

/// A declared point of a mechanism.
#[derive(Clone, Debug)]
pub struct Point {
    /// Its name.
    pub name: String,
    /// The frame it is declared in (`base`, `end` or a frame of the table).
    pub frame: String,
    /// Its position in the base frame.
    pub position: [Poly; 3],
}

/// A closed-loop mechanism: a reference chain with legs and actives, and what is derived from them.
#[derive(Clone, Debug)]
pub struct Mechanism {
    /// The reference chain.
    pub chain: SerialChain,
    /// The legs.
    pub legs: Vec<Leg>,
    /// The actives: chain joints or leg lengths.
    pub active: Vec<Symbol>,
    /// Rows in the order of `active`: a unit row for an active chain joint, `d/dq (|leg|^2/2)`
    /// for a leg.
    pub jp: Matrix,
    /// `D = diag(1 or leg length)`.
    pub d: Vec<Poly>,
    /// The rows of the twist `[omega; v]` the mechanism controls (its task space).
    pub task_rows: Vec<usize>,
    /// Those rows of the twist of the end body at the tool point, by joint.
    pub js: Matrix,
    /// `det J_p` as factors.
    pub det_jp: Factorization,
    /// `det J_s` as factors.
    pub det_js: Factorization,
    /// `det D` as factors (the leg lengths).
    pub det_d: Factorization,
    /// The declared forward solution, step by step.
    pub forward: Vec<ForwardStep>,
    /// Every declared point, in the declared order.
    pub points: Vec<Point>,
    /// The points each leg joins (`[from, to]`, indices into `points`), in the order of `legs`.
    pub leg_ends: Vec<[usize; 2]>,
    /// The forward kinematics eliminated to one polynomial (`solve forward;` without steps).
    pub elimination: Option<super::elimination::Elimination>,
    /// A platform held at three points by pairs of legs, whose forward kinematics goes
    /// through one polynomial of degree 16 (`solve forward;` where neither steps nor the
    /// elimination apply).
    pub paired: Option<super::paired::PairedLegs>,
}

/// The transform of the frame after the first `k` elements of the table, in the base frame.
pub fn frame_transform(chain: &SerialChain, k: usize) -> Result<Matrix, CasError> {
    let (decl, elems) = (&chain.decl, &chain.rows);
    let mut m = relative(decl, elems, None, Some(k.min(decl.rows.len())))?;
    if k >= decl.rows.len() {
        // `relative` adds the tool at the end; a frame named last is before the tool
        if decl.tool.is_some() {
            let mut base = match &decl.base {
                Some(b) => Matrix::from_exprs(4, 4, b)?,
                None => Matrix::identity(4),
            };
            for e in elems {
                base = base.mul(e)?;
            }
            m = base;
        }
    }
    Ok(m)
}

/// The end transform (tool included) seen from the frame after the first `k` elements.
pub fn frame_to_end(chain: &SerialChain, k: usize) -> Result<Matrix, CasError> {
    let decl = &chain.decl;
    relative(decl, &chain.rows, Some(k), Some(decl.rows.len()))
}

fn point_in(
    decl: &ChainDecl,
    elements: &[Matrix],
    name: &str,
    frame: Option<usize>,
) -> Result<[Poly; 3], CasError> {
    let (p, local) = declared_point(decl, name)?;
    let own = frame_index(decl, &p.frame.value);
    let m = relative(decl, elements, frame, own)?;
    Ok(std::array::from_fn(|r| {
        (0..3).fold(m.get(r, 3).clone(), |acc, k| {
            acc.add(&m.get(r, k).mul(&local[k]))
        })
    }))
}

/// The declared point `name` and its coordinates in its own frame.
fn declared_point<'a>(
    decl: &'a ChainDecl,
    name: &str,
) -> Result<(&'a PointDecl, [Poly; 3]), CasError> {
    let p = (decl.points.iter())
        .find(|p| p.name.value == name)
        .ok_or_else(|| CasError::Unsupported(format!("unknown point `{name}`")))?;
    let [x, y, z] = &p.coords;
    Ok((p, [canonical(x)?, canonical(y)?, canonical(z)?]))
}

/// Derives a mechanism from a chain declaration with points, legs and actives.
pub fn derive_mechanism(decl: &ChainDecl) -> Result<Mechanism, CasError> {
    derive_mechanism_spanned(derive_chain(decl)?).map_err(|(_, e)| e)
}

/// A mechanism on its derived chain (which the caller has already, so it is not derived
/// twice), with each error's byte offset in the declaration: the forward step it is about, or
/// the chain's name.
pub fn derive_mechanism_spanned(chain: SerialChain) -> Result<Mechanism, (usize, CasError)> {
    let decl = chain.decl.clone();
    let at_chain = |e: CasError| (decl.name.offset, e);
    // the table's elements, made once by the chain's derivation, for the legs and the points
    let elems = &chain.rows;
    let (legs, active) = legs_and_actives(&decl, elems).map_err(at_chain)?;
    let forward = forward_steps(&decl, &legs, &active)?;
    let points = declared_points(&decl, elems).map_err(at_chain)?;
    let mut m = finish(&decl, chain, legs, active, forward, points).map_err(at_chain)?;
    if decl.forward_requested && m.forward.is_empty() {
        // one-unknown steps where the legs have them, else the elimination
        match found_forward_steps(&decl, &m.legs, &m.active) {
            Some(steps) => m.forward = steps,
            None => {
                let loops = super::elimination::Loops {
                    chain: &m.chain,
                    legs: m.legs.iter().map(|l| (&l.length, &l.constraint)).collect(),
                    active: &m.active,
                };
                match super::elimination::eliminate(&loops) {
                    Ok(elimination) => m.elimination = Some(elimination),
                    Err(e) => {
                        // a point in `end` is its declared coordinates in the end frame
                        // (the tool's, where the chain has one)
                        let local = |name: &str| declared_point(&decl, name).map(|(_, c)| c);
                        let end_of = |k: usize| {
                            let p = &m.points[k];
                            (p.name.as_str(), p.frame.as_str(), &p.position)
                        };
                        let legs: Vec<_> = (m.legs.iter().zip(&m.leg_ends))
                            .map(|(l, [from, to])| (&l.length, [end_of(*from), end_of(*to)]))
                            .collect();
                        let sets = (&m.chain.joints[..], &m.active[..]);
                        let paired = super::paired::paired_legs(sets, &legs, local);
                        let paired = paired.map_err(|p| {
                            at_chain(CasError::Unsupported(format!(
                                "no leg and no sum or difference of two leaves one unknown \
                                 joint alone in the form `a cos x + b sin x + c`, {e}, and {p}"
                            )))
                        })?;
                        m.paired = Some(paired);
                    }
                }
            }
        }
    }
    Ok(m)
}

/// The legs and the actives.
fn legs_and_actives(
    decl: &ChainDecl,
    elems: &[Matrix],
) -> Result<(Vec<Leg>, Vec<Symbol>), CasError> {
    let mut legs = Vec::new();
    for leg in &decl.legs {
        let frame_of = |n: &str| {
            decl.points
                .iter()
                .find(|p| p.name.value == n)
                .and_then(|p| frame_index(decl, &p.frame.value))
        };
        let (ft, ff) = (frame_of(&leg.to.value), frame_of(&leg.from.value));
        // the earlier of the two frames (the world before any named frame)
        let common = match (ft, ff) {
            (Some(a), Some(b)) => Some(a.min(b)),
            _ => None,
        };
        let to = point_in(decl, elems, &leg.to.value, common)?;
        let from = point_in(decl, elems, &leg.from.value, common)?;
        let d: [Poly; 3] = std::array::from_fn(|k| to[k].sub(&from[k]));
        let squared = Poly::dot(d.iter().zip(&d));
        let l = Poly::sym(&leg.length);
        legs.push(Leg {
            length: leg.length.clone(),
            constraint: squared.sub(&l.mul(&l)),
            squared,
        });
    }
    let active: Vec<Symbol> = decl.active.iter().map(|a| a.value.clone()).collect();
    Ok((legs, active))
}

/// Every declared point in the base frame, and the points each leg joins.
fn declared_points(
    decl: &ChainDecl,
    elems: &[Matrix],
) -> Result<(Vec<Point>, Vec<[usize; 2]>), CasError> {
    let points = decl
        .points
        .iter()
        .map(|p| {
            Ok(Point {
                name: p.name.value.clone(),
                frame: p.frame.value.clone(),
                position: point_in(decl, elems, &p.name.value, None)?,
            })
        })
        .collect::<Result<Vec<_>, CasError>>()?;
    let index = |name: &str| decl.points.iter().position(|p| p.name.value == name);
    let leg_ends = decl
        .legs
        .iter()
        .map(|l| match (index(&l.from.value), index(&l.to.value)) {
            (Some(a), Some(b)) => Ok([a, b]),
            _ => Err(CasError::Unsupported(format!(
                "leg `{}` joins an undeclared point",
                l.length
            ))),
        })
        .collect::<Result<Vec<_>, CasError>>()?;
    Ok((points, leg_ends))
}

/// `J_p`, `D`, the task rows, `J_s` and the determinants.
fn finish(
    decl: &ChainDecl,
    chain: SerialChain,
    legs: Vec<Leg>,
    active: Vec<Symbol>,
    forward: Vec<ForwardStep>,
    (points, leg_ends): (Vec<Point>, Vec<[usize; 2]>),
) -> Result<Mechanism, CasError> {
    let half = Poly::constant(crate::cas::number::ratio(1, 2));
    let n = chain.joints.len();
    let mut jp = Matrix::zeros(active.len(), n);
    let mut d = Vec::with_capacity(active.len());
    for (r, a) in active.iter().enumerate() {
        if let Some(c) = chain.joints.iter().position(|j| j == a) {
            jp.set(r, c, Poly::one());
            d.push(Poly::one());
        } else if let Some(leg) = legs.iter().find(|l| &l.length == a) {
            let half_sq = leg.squared.mul(&half);
            for (c, q) in chain.joints.iter().enumerate() {
                jp.set(r, c, half_sq.diff(q)?);
            }
            d.push(Poly::sym(a));
        } else {
            return Err(CasError::Unsupported(format!(
                "`{a}` is neither a joint nor a leg"
            )));
        }
    }
    if active.len() != n {
        return Err(CasError::Unsupported(format!(
            "{} actives for {} joints: `J_p` must be square, so name one active per joint",
            active.len(),
            n
        )));
    }
    let det_jp = jp.det_factors()?;
    let task_rows = task_rows(decl, &chain.jacobian, n)?;
    let js = Matrix::from_fn(task_rows.len(), n, |r, c| {
        chain.jacobian.get(task_rows[r], c).clone()
    });
    let det_js = js.det_factors()?;
    let det_d = factor_trig(&d.iter().fold(Poly::one(), |acc, x| acc.mul(x)))?;
    Ok(Mechanism {
        chain,
        legs,
        active,
        jp,
        d,
        task_rows,
        js,
        det_jp,
        det_js,
        det_d,
        forward,
        points,
        leg_ends,
        elimination: None,
        paired: None,
    })
}

/// The task rows: declared, or the rows of the twist that do not vanish identically; as many as
/// there are joints, so that `J_s` is square.
pub(super) fn task_rows(
    decl: &ChainDecl,
    twist: &Matrix,
    n: usize,
) -> Result<Vec<usize>, CasError> {
    let rows: Vec<usize> = match &decl.task {
        Some(t) => t.iter().map(|r| r.value).collect(),
        None => super::task::nonvanishing_rows(twist),
    };
    if rows.len() != n {
        let names: Vec<&str> = rows.iter().map(|&r| super::decl::TWIST_ROWS[r]).collect();
        return Err(CasError::Unsupported(format!(
            "the task space has {} rows ({}) for {n} joints; {}",
            rows.len(),
            names.join(", "),
            if decl.task.is_some() {
                "name one twist component per joint in `task { ... }`"
            } else {
                "declare the rows the mechanism controls, e.g. `task { wx, wy, wz }`"
            }
        )));
    }
    Ok(rows)
}

/// Collects each declared combination of constraints as `a cos x + b sin x + c` and checks
/// that nothing unknown is left in `a`, `b`, `c`.
fn forward_steps(
    decl: &ChainDecl,
    legs: &[Leg],
    active: &[Symbol],
) -> Result<Vec<ForwardStep>, (usize, CasError)> {
    let mut known: Vec<Symbol> = active.to_vec();
    let mut out = Vec::new();
    for step in &decl.forward {
        let at = |e: CasError| (step.unknown.offset, e);
        let (step_out, x) = forward_step(decl, legs, &known, step).map_err(at)?;
        known.push(x);
        out.push(step_out);
    }
    // a declared forward solution determines every joint the actives do not
    if let Some(first) = decl.forward.first() {
        if let Some(j) = decl.joints.iter().find(|j| !known.contains(&j.symbol)) {
            return Err((
                first.unknown.offset,
                CasError::Unsupported(format!(
                    "the forward solution does not determine joint `{}`: add a step \
                     `{} from LEG;` (a joint no step determines has no value)",
                    j.symbol.name(),
                    j.symbol.name()
                )),
            ));
        }
    }
    Ok(out)
}

/// The forward solution searched for as the declared one is checked: unknown by unknown (in
/// the order of the joints), the first leg, or sum or difference of two, that leaves it the
/// only unknown of `a cos x + b sin x + c = 0`, single legs before pairs; `None` where the
/// unknowns are not all found so.
fn found_forward_steps(
    decl: &ChainDecl,
    legs: &[Leg],
    active: &[Symbol],
) -> Option<Vec<ForwardStep>> {
    let spanned = |s: &Symbol| super::decl::Spanned {
        value: s.clone(),
        offset: decl.name.offset,
    };
    let mut combinations: Vec<Vec<(i64, super::decl::Spanned<Symbol>)>> =
        legs.iter().map(|l| vec![(1, spanned(&l.length))]).collect();
    for (i, a) in legs.iter().enumerate() {
        for b in &legs[i + 1..] {
            for sign in [-1, 1] {
                combinations.push(vec![(1, spanned(&b.length)), (sign, spanned(&a.length))]);
            }
        }
    }
    let mut known: Vec<Symbol> = active.to_vec();
    let unknowns: Vec<Symbol> = (decl.joints.iter())
        .map(|j| j.symbol.clone())
        .filter(|j| !active.contains(j))
        .collect();
    // every joint no active is must be an angle (a step solves `a cos x + b sin x + c = 0`)
    if unknowns
        .iter()
        .any(|j| j.kind() != crate::cas::SymbolKind::Revolute)
    {
        return None;
    }
    let mut steps = Vec::new();
    while steps.len() < unknowns.len() {
        let next = (unknowns.iter())
            .filter(|x| !known.contains(x))
            .find_map(|x| {
                combinations.iter().find_map(|legs_of| {
                    let step = super::decl::SolveStep {
                        unknown: spanned(x),
                        legs: legs_of.clone(),
                    };
                    forward_step(decl, legs, &known, &step).ok()
                })
            });
        let (step, x) = next?;
        known.push(x);
        steps.push(step);
    }
    Some(steps)
}

/// One declared forward step, collected and checked.
fn forward_step(
    decl: &ChainDecl,
    legs: &[Leg],
    known: &[Symbol],
    step: &super::decl::SolveStep,
) -> Result<(ForwardStep, Symbol), CasError> {
    {
        let x = &step.unknown.value;
        let mut equation = Poly::zero();
        for (sign, l) in &step.legs {
            let leg = legs
                .iter()
                .find(|g| g.length == l.value)
                .ok_or_else(|| CasError::Unsupported(format!("unknown leg `{}`", l.value)))?;
            equation = equation.add(&leg.constraint.scale(&crate::cas::number::int(*sign)));
        }
        let c =
            collect(&equation, &[Poly::cos_of(x), Poly::sin_of(x), Poly::one()]).map_err(|e| {
                CasError::Unsupported(format!(
                    "the equation for `{x}` is not of the form a cos + b sin + c: {e}"
                ))
            })?;
        let coefficients = [
            c.coefficients[0].clone(),
            c.coefficients[1].clone(),
            c.coefficients[2].clone(),
        ];
        for p in &coefficients {
            for a in p.atoms() {
                let ok = decl
                    .joints
                    .iter()
                    .all(|j| !a.involves(&j.symbol) || known.contains(&j.symbol));
                if !ok {
                    return Err(CasError::Unsupported(format!(
                        "the equation for `{x}` still involves an unknown joint through {}",
                        a.to_expr()
                    )));
                }
            }
        }
        if coefficients[0].is_zero() && coefficients[1].is_zero() {
            return Err(CasError::Unsupported(format!(
                "the combined constraint does not involve `{x}`: it cannot determine it"
            )));
        }
        let source = (step.legs.iter().enumerate())
            .map(|(k, (sign, l))| match (k, *sign < 0) {
                (0, false) => l.value.name().to_string(),
                (0, true) => format!("-{}", l.value.name()),
                (_, false) => format!(" + {}", l.value.name()),
                (_, true) => format!(" - {}", l.value.name()),
            })
            .collect();
        Ok((
            ForwardStep {
                unknown: x.clone(),
                equation,
                coefficients,
                source,
            },
            x.clone(),
        ))
    }
}

impl Mechanism {
    /// The singularity factors in the joints and parameters: every factor of the three
    /// determinants but the leg lengths (the factors of `det D`), with its type.
    pub fn joint_singularities(&self) -> Vec<Singularity> {
        self.singularities()
            .into_iter()
            .filter(|s| !self.legs.iter().any(|l| s.factor.involves(&l.length)))
            .collect()
    }

    /// Every factor of the three determinants with its singularity type, the leg lengths
    /// included.
    pub fn singularities(&self) -> Vec<Singularity> {
        typed_singularities(&self.det_jp, &[&self.det_js, &self.det_d])
    }
}

/// Every factor of `det J_p` (type `A`) and of the determinants of type `B`, a factor of both
/// being `C`; constants (numbers, radicals) left out, as they never vanish.
pub(super) fn typed_singularities(
    det_jp: &Factorization,
    type_b: &[&Factorization],
) -> Vec<Singularity> {
    let mut out: Vec<Singularity> = Vec::new();
    let mut add = |f: &Poly, kind: char| {
        let constant = f.atoms().iter().all(|a| {
            matches!(
                *a.atom(),
                crate::cas::Atom::Radical(_) | crate::cas::Atom::Pi
            )
        });
        if constant {
            return;
        }
        match out.iter_mut().find(|s| s.factor == *f) {
            Some(s) if s.kind != kind => s.kind = 'C',
            Some(_) => {}
            None => out.push(Singularity {
                factor: f.clone(),
                kind,
            }),
        }
    };
    for (f, _) in &det_jp.factors {
        add(f, 'A');
    }
    for (f, _) in type_b.iter().flat_map(|d| &d.factors) {
        add(f, 'B');
    }
    out
}
