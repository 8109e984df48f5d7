//! Parallel robots declared as limbs: a reference chain carrying the end body (the pose
//! chain), limbs from the base whose joints are the actives (a Delta robot's shoulders), and
//! rods of fixed length between points of the two. Each rod carries one active limb joint:
//! `|to - from|^2 - length^2 = 0`.
//!
//! With `Phi` the rods' constraints halved, `q` the chain's joints and `theta` the actives,
//! `(dPhi/dq) dq/dt + (dPhi/dtheta) dtheta/dt = 0`, so `J_p = dPhi/dq` (a row per active, a
//! unit row for an active chain joint) and `D = -dPhi/dtheta` (diagonal: one active per rod):
//! the same `D dTheta/dt = J_p dq/dt` as a mechanism of legs, whose `D` is its lengths.

use super::chain::SerialChain;
use super::decl::{ChainDecl, LimbDecl};
use super::elements::{elements, frame_index, relative};
use super::mechanism::{frame_transform, task_rows, typed_singularities, Point, Singularity};
use crate::cas::{
    canonical, collect, factor_trig, CasError, Factorization, Matrix, Poly, Symbol, SymbolKind,
};

/// A rod: a distance of fixed length between two points.
#[derive(Clone, Debug)]
pub struct Rod {
    /// Its name.
    pub name: String,
    /// `|to - from|^2 - length^2`, in the chain's joints, the limbs' joints and the parameters.
    pub constraint: Poly,
    /// Its length, in the parameters.
    pub length: Poly,
    /// The points it joins, `[from, to]` as indices into the mechanism's points.
    pub ends: [usize; 2],
}

/// A mechanism of limbs and what is derived from it.
#[derive(Clone, Debug)]
pub struct LimbMechanism {
    /// The reference chain (the end body's pose).
    pub chain: SerialChain,
    /// The rods, in declared order.
    pub rods: Vec<Rod>,
    /// The actives: limb joints (each carried by one rod) or chain joints.
    pub active: Vec<Symbol>,
    /// For each active, the rod that carries it (`None`: an active chain joint).
    pub carrier: Vec<Option<usize>>,
    /// The configuration every function of both joint sets reads: the chain's joints, then
    /// the actives that are limb joints.
    pub configuration: Vec<Symbol>,
    /// `J_p`: a row per active, columns the chain's joints.
    pub jp: Matrix,
    /// The diagonal of `D`, per active.
    pub d: Vec<Poly>,
    /// The rows of the end body's twist the mechanism controls.
    pub task_rows: Vec<usize>,
    /// Those rows of the end body's twist, by chain joint.
    pub js: Matrix,
    /// `det J_p` as factors (`None`: too large to expand within its share of the budget).
    pub det_jp: Option<Factorization>,
    /// `det J_s` as factors.
    pub det_js: Factorization,
    /// `det D` as factors.
    pub det_d: Factorization,
    /// Every declared point in the base frame, in declared order.
    pub points: Vec<Point>,
    /// For each active limb joint (order of `active`), its rod's constraint as
    /// `a cos x + b sin x + c`, `[a, b, c]` in the chain's joints: the inverse's last step.
    pub steps: Vec<Option<[Poly; 3]>>,
    /// The forward kinematics eliminated to one polynomial (`solve forward;`), in the
    /// rods' coefficients rather than the actives.
    pub elimination: Option<super::elimination::Elimination>,
    /// The rods' coefficients: each coefficient of a rod's constraint, as a polynomial in
    /// the unknown joints, that moves with the actives, as a symbol with its value in the
    /// actives and the parameters (equal coefficients one symbol).
    pub coefficients: Vec<Coefficient>,
    /// The rods' constraints in the chain's joints and the coefficients.
    pub generic: Vec<Poly>,
}

/// A coefficient of a rod's constraint as a symbol, with its value in the actives.
pub type Coefficient = (Symbol, Poly);

impl LimbMechanism {
    /// Every factor of the three determinants with its singularity type.
    pub fn singularities(&self) -> Vec<Singularity> {
        let none = Factorization {
            unit: crate::cas::Q::from(1),
            factors: Vec::new(),
            proved: false,
        };
        let det_jp = self.det_jp.as_ref().unwrap_or(&none);
        typed_singularities(det_jp, &[&self.det_js, &self.det_d])
    }
}

fn unsupported(m: String) -> CasError {
    CasError::Unsupported(m)
}

/// A limb as a chain of its own, in the mechanism's convention (its rows, base and frames;
/// no tool), for the helpers of a chain's elements and of its numeric tree.
pub fn limb_chain(decl: &ChainDecl, limb: &LimbDecl) -> ChainDecl {
    let mut own = decl.clone();
    own.joints = limb.joints.clone();
    own.rows = limb.rows.clone();
    own.base = limb.base.clone();
    own.tool = None;
    own.frames = limb.frames.clone();
    own
}

/// Each point's position in the base frame: on the chain, or on a limb after the frame of
/// the chain it starts from.
fn points_in_base(chain: &SerialChain) -> Result<Vec<Point>, CasError> {
    let decl = &chain.decl;
    let limbs: Vec<(ChainDecl, Vec<Matrix>, Matrix)> = (decl.limbs.iter())
        .map(|l| {
            let own = limb_chain(decl, l);
            let elems = elements(&own)?;
            let start = match l.from.value.as_str() {
                "base" => Matrix::identity(4),
                f => frame_transform(chain, frame_index(decl, f).unwrap_or(0))?,
            };
            Ok((own, elems, start))
        })
        .collect::<Result<_, CasError>>()?;
    let mut out = Vec::with_capacity(decl.points.len());
    for p in &decl.points {
        let f = p.frame.value.as_str();
        let owner = (decl.limbs.iter())
            .position(|l| l.name.value == f || l.frames.iter().any(|(n, _)| n.value == f));
        let m = match owner {
            None => relative(decl, &chain.rows, None, frame_index(decl, f))?,
            Some(k) => {
                let (own, elems, start) = &limbs[k];
                let at = if decl.limbs[k].name.value == f {
                    Some(own.rows.len())
                } else {
                    frame_index(own, f)
                };
                start.mul(&relative(own, elems, None, at)?)?
            }
        };
        let local = (p.coords.iter().map(canonical)).collect::<Result<Vec<_>, _>>()?;
        let position = std::array::from_fn(|r| {
            (0..3).fold(m.get(r, 3).clone(), |acc, k| {
                acc.add(&m.get(r, k).mul(&local[k]))
            })
        });
        out.push(Point {
            name: p.name.value.clone(),
            frame: p.frame.value.clone(),
            position,
        });
    }
    Ok(out)
}

/// The rods' constraints.
fn rods(decl: &ChainDecl, points: &[Point]) -> Result<Vec<Rod>, CasError> {
    let index = |n: &str| points.iter().position(|p| p.name == n);
    let mut out = Vec::new();
    for r in &decl.rods {
        let (Some(from), Some(to)) = (index(&r.from.value), index(&r.to.value)) else {
            return Err(unsupported(format!(
                "rod `{}` joins an undeclared point",
                r.name.value
            )));
        };
        let d: [Poly; 3] =
            std::array::from_fn(|k| points[to].position[k].sub(&points[from].position[k]));
        let length = canonical(&r.length)?;
        let constraint = Poly::dot(d.iter().zip(&d)).sub(&length.mul(&length));
        out.push(Rod {
            name: r.name.value.clone(),
            constraint,
            length,
            ends: [from, to],
        });
    }
    Ok(out)
}

/// Derives a mechanism of limbs on its derived reference chain, each error with the byte
/// offset of the text it is about (a rod, a joint, an active, or the chain's name).
pub fn derive_limb_mechanism(chain: SerialChain) -> Result<LimbMechanism, (usize, CasError)> {
    let decl = chain.decl.clone();
    let at_chain = |e: CasError| (decl.name.offset, e);
    let points = points_in_base(&chain).map_err(at_chain)?;
    let rods = rods(&decl, &points).map_err(at_chain)?;
    let limb_joints: Vec<Symbol> = (decl.limbs.iter())
        .flat_map(|l| l.joints.iter().map(|j| j.symbol.clone()))
        .collect();
    let active: Vec<Symbol> = decl.active.iter().map(|a| a.value.clone()).collect();
    let moves = |c: &Poly, s: &Symbol| c.atoms().iter().any(|a| a.involves(s));
    for (rod, decl_rod) in rods.iter().zip(&decl.rods) {
        if !(chain.joints.iter().chain(&limb_joints)).any(|j| moves(&rod.constraint, j)) {
            return Err((
                decl_rod.name.offset,
                unsupported(format!(
                    "rod `{}` joins two points of one body: its length never changes, so it \
                 constrains nothing",
                    decl_rod.name.value
                )),
            ));
        }
    }
    let limb_joint_decls = decl.limbs.iter().flat_map(|l| &l.joints);
    if let Some(j) = limb_joint_decls
        .clone()
        .find(|j| !active.contains(&j.symbol))
    {
        return Err((
            j.offset,
            unsupported(format!(
                "limb joint `{}` is neither active nor closed: passive joints close a limb \
                 at a point (`coincide`), and every joint left is an active carried by a rod",
                j.symbol.name()
            )),
        ));
    }
    let carrier = carriers(&rods, &decl, &limb_joints, &chain.joints)?;
    let n = chain.joints.len();
    let freedom = degrees_of_freedom(&chain, &rods, &limb_joints).map_err(at_chain)?;
    if active.len() != freedom {
        let at = decl.active.first().map_or(decl.name.offset, |a| a.offset);
        return Err((
            at,
            unsupported(format!(
                "{} actives for {freedom} degrees of freedom ({} joints, {n} of the chain \
                 and {} of the limbs, less the rank {} of the rods' constraint Jacobian): \
                 name one active per degree of freedom",
                active.len(),
                n + limb_joints.len(),
                limb_joints.len(),
                n + limb_joints.len() - freedom
            )),
        ));
    }
    if active.len() != n {
        return Err(at_chain(unsupported(format!(
            "{} actives for the chain's {n} joints: the chain carries the end body's pose, \
             one joint per degree of freedom",
            active.len(),
        ))));
    }
    let (jp, d, steps) = rows(&chain.joints, &rods, &active, &carrier).map_err(at_chain)?;
    // past its share of the budget `det J_p` is left unfactored (a 6-RUS hexapod's is of
    // hundreds of thousands of terms): evaluated from `J_p` instead, its factors unknown
    let share = crate::cas::limits::remaining() / 3;
    let det_jp = match crate::cas::limits::with_work_limit(share, || jp.det_factors()) {
        Ok(f) => Some(f),
        Err(CasError::TooLarge(_)) => None,
        Err(e) => return Err(at_chain(e)),
    };
    let task_rows = task_rows(&decl, &chain.jacobian, n).map_err(at_chain)?;
    let js = Matrix::from_fn(task_rows.len(), n, |r, c| {
        chain.jacobian.get(task_rows[r], c).clone()
    });
    let det_js = js.det_factors().map_err(at_chain)?;
    let det_d = diagonal_factors(&d).map_err(at_chain)?;
    let mut configuration = chain.joints.clone();
    configuration.extend(active.iter().filter(|a| !chain.joints.contains(a)).cloned());
    let mut m = LimbMechanism {
        chain,
        rods,
        active,
        carrier,
        configuration,
        jp,
        d,
        task_rows,
        js,
        det_jp,
        det_js,
        det_d,
        points,
        steps,
        elimination: None,
        coefficients: Vec::new(),
        generic: Vec::new(),
    };
    if decl.forward_requested {
        let (coefficients, constraints) = generic_constraints(&m, &limb_joints);
        let names: Vec<Symbol> = m.rods.iter().map(|r| Symbol::constant(&r.name)).collect();
        let inputs: Vec<Symbol> = coefficients.iter().map(|(s, _)| s.clone()).collect();
        let loops = super::elimination::Loops {
            chain: &m.chain,
            legs: names.iter().zip(&constraints).collect(),
            active: &inputs,
        };
        m.elimination = Some(super::elimination::eliminate(&loops).map_err(at_chain)?);
        m.coefficients = coefficients;
        m.generic = constraints;
    }
    Ok(m)
}

/// The rods' constraints with each of their coefficients in the unknown joints (of each
/// monomial in the unknown lengths and an unknown angle's cosine and sine) that moves with
/// the actives replaced by a symbol, and those coefficients with their values: the
/// elimination then runs on a few generic symbols, as on a 3-RPR's fixed anchors, and the
/// generated code computes the coefficients from the actives first (a Delta's univariate in
/// 245 operations, where in the actives' sines and cosines it took 1,444).
fn generic_constraints(m: &LimbMechanism, limb_joints: &[Symbol]) -> (Vec<Coefficient>, Vec<Poly>) {
    use crate::cas::{Atom, AtomId};
    // the unknowns' atoms: each unknown length, and an unknown angle's cosine and sine
    let unknown: Vec<AtomId> = (m.chain.joints.iter())
        .filter(|j| !m.active.contains(j))
        .flat_map(|j| match j.kind() {
            SymbolKind::Revolute => vec![
                AtomId::of(Atom::Cos(j.clone())),
                AtomId::of(Atom::Sin(j.clone())),
            ],
            _ => vec![AtomId::of(Atom::Sym(j.clone()))],
        })
        .collect();
    let moves = |p: &Poly| limb_joints.iter().any(|j| p.involves(j));
    let decl = &m.chain.decl;
    let taken = |n: &str| {
        decl.parameters.iter().any(|p| p.symbol.name() == n)
            || m.configuration.iter().any(|j| j.name() == n)
            || m.rods.iter().any(|r| r.name == n)
    };
    let mut coefficients: Vec<Coefficient> = Vec::new();
    let mut constraints = Vec::with_capacity(m.rods.len());
    for rod in &m.rods {
        let mut generic = Poly::zero();
        for (mono, c) in super::elimination::grouped(&rod.constraint, &unknown) {
            let c = if moves(&c) {
                let symbol = match coefficients.iter().find(|(_, v)| *v == c) {
                    Some((s, _)) => s.clone(),
                    None => {
                        let mut name = format!("{}_k{}", rod.name, coefficients.len());
                        while taken(&name) {
                            name.push('_');
                        }
                        let s = Symbol::constant(&name);
                        coefficients.push((s.clone(), c));
                        s
                    }
                };
                Poly::sym(&symbol)
            } else {
                c
            };
            generic = generic.add(&Poly::from_terms([(mono, crate::cas::Q::from(1))]).mul(&c));
        }
        constraints.push(generic);
    }
    (coefficients, constraints)
}

/// The rod that carries each active limb joint: the only rod whose constraint involves it,
/// and which involves no other active limb joint (so that `D` is diagonal); each error at the
/// active's text.
fn carriers(
    rods: &[Rod],
    decl: &ChainDecl,
    limb_joints: &[Symbol],
    chain_joints: &[Symbol],
) -> Result<Vec<Option<usize>>, (usize, CasError)> {
    let moves = |c: &Poly, s: &Symbol| c.atoms().iter().any(|a| a.involves(s));
    let mut out = Vec::with_capacity(decl.active.len());
    for spanned in &decl.active {
        let (a, at) = (&spanned.value, spanned.offset);
        if chain_joints.contains(a) {
            out.push(None);
            continue;
        }
        if a.kind() != SymbolKind::Revolute {
            return Err((
                at,
                unsupported(format!(
                    "`{}` is not a revolute limb joint: a rod carries a revolute limb joint \
                     here (an actuated length is a leg)",
                    a.name()
                )),
            ));
        }
        let on: Vec<usize> = (0..rods.len())
            .filter(|&k| moves(&rods[k].constraint, a))
            .collect();
        let [k] = on[..] else {
            return Err((
                at,
                unsupported(format!(
                    "active `{}` moves {} rods: each active limb joint moves exactly one rod \
                     (a limb no rod joins does not close)",
                    a.name(),
                    on.len()
                )),
            ));
        };
        if let Some(other) = limb_joints
            .iter()
            .find(|j| *j != a && moves(&rods[k].constraint, j))
        {
            return Err((
                at,
                unsupported(format!(
                    "rod `{}` moves with both `{}` and `{}`: each rod carries one active",
                    rods[k].name,
                    a.name(),
                    other.name()
                )),
            ));
        }
        out.push(Some(k));
    }
    Ok(out)
}

/// The degrees of freedom: every joint (the chain's and the limbs') less the rank of the
/// rods' constraint Jacobian, taken at a generic configuration (joints at fixed irrational
/// values, parameters at their defaults), where it has its largest rank.
fn degrees_of_freedom(
    chain: &SerialChain,
    rods: &[Rod],
    limb_joints: &[Symbol],
) -> Result<usize, CasError> {
    let joints: Vec<&Symbol> = chain.joints.iter().chain(limb_joints).collect();
    let defaults = &chain.decl.parameters;
    let value = |s: &Symbol| -> Option<f64> {
        if let Some(k) = joints.iter().position(|j| *j == s) {
            return Some(0.3 + 0.7548776662466927 * (k + 1) as f64);
        }
        defaults
            .iter()
            .find(|p| &p.symbol == s)
            .and_then(|p| p.default)
    };
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(rods.len());
    for rod in rods {
        let row = (joints.iter())
            .map(|j| rod.constraint.diff(j)?.eval(&value))
            .collect::<Result<Vec<f64>, CasError>>()?;
        rows.push(row);
    }
    Ok(joints.len() - numeric_rank(rows))
}

/// The rank of a matrix by Gaussian elimination with full pivoting, pivots below `1e-9`
/// times the largest entry counted as zero.
pub(super) fn numeric_rank(mut rows: Vec<Vec<f64>>) -> usize {
    let scale = (rows.iter().flatten()).fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return 0;
    }
    let mut rank = 0;
    while rank < rows.len() {
        let mut best = (0.0, 0, 0);
        for (r, row) in rows.iter().enumerate().skip(rank) {
            for (c, x) in row.iter().enumerate() {
                if x.abs() > best.0 {
                    best = (x.abs(), r, c);
                }
            }
        }
        if best.0 <= 1e-9 * scale {
            break;
        }
        rows.swap(rank, best.1);
        let pivot = rows[rank].clone();
        for row in rows.iter_mut().skip(rank + 1) {
            let f = row[best.2] / pivot[best.2];
            for (x, p) in row.iter_mut().zip(&pivot) {
                *x -= f * p;
            }
        }
        rank += 1;
    }
    rank
}

/// The rod's constraint as `a cos x + b sin x + c` in the active limb joint `x`, the
/// coefficients in the chain's joints and the parameters.
fn step(rod: &Rod, x: &Symbol) -> Result<[Poly; 3], CasError> {
    let c = collect(
        &rod.constraint,
        &[Poly::cos_of(x), Poly::sin_of(x), Poly::one()],
    )
    .map_err(|e| {
        unsupported(format!(
            "rod `{}` is not of the form a cos + b sin + c in `{x}`: {e}",
            rod.name
        ))
    })?;
    let coefficients = [
        c.coefficients[0].clone(),
        c.coefficients[1].clone(),
        c.coefficients[2].clone(),
    ];
    Ok(coefficients)
}

/// `J_p` (a row per active: the derivative of half the carrying rod's constraint in the
/// chain's joints, or a unit row), the diagonal of `D` and each active limb joint's step.
#[allow(clippy::type_complexity)]
fn rows(
    joints: &[Symbol],
    rods: &[Rod],
    active: &[Symbol],
    carrier: &[Option<usize>],
) -> Result<(Matrix, Vec<Poly>, Vec<Option<[Poly; 3]>>), CasError> {
    let n = joints.len();
    let half = Poly::constant(crate::cas::number::ratio(1, 2));
    let mut jp = Matrix::zeros(n, n);
    let mut d = Vec::with_capacity(n);
    let mut steps = Vec::with_capacity(n);
    for (r, (a, c)) in active.iter().zip(carrier).enumerate() {
        match c {
            None => {
                let col = joints.iter().position(|j| j == a).unwrap_or(0);
                jp.set(r, col, Poly::one());
                d.push(Poly::one());
                steps.push(None);
            }
            Some(k) => {
                let phi = rods[*k].constraint.mul(&half);
                for (col, q) in joints.iter().enumerate() {
                    jp.set(r, col, phi.diff(q)?);
                }
                d.push(phi.diff(a)?.neg());
                steps.push(Some(step(&rods[*k], a)?));
            }
        }
    }
    Ok((jp, d, steps))
}

/// The factors of a diagonal matrix's determinant: each entry's, merged (the product of the
/// entries would be expanded first, which for six rods is far larger than its factors).
fn diagonal_factors(d: &[Poly]) -> Result<Factorization, CasError> {
    let mut out = Factorization {
        unit: crate::cas::Q::from(1),
        factors: Vec::new(),
        proved: true,
    };
    for x in d {
        let f = factor_trig(x)?;
        out.unit = &out.unit * &f.unit;
        out.proved &= f.proved;
        for (g, m) in f.factors {
            match out.factors.iter_mut().find(|(h, _)| *h == g) {
                Some((_, k)) => *k += m,
                None => out.factors.push((g, m)),
            }
        }
    }
    Ok(out)
}
