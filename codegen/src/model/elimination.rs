//! The forward kinematics of a mechanism with no step decomposition, eliminated to one
//! polynomial in one unknown: every assembly mode is a real root of it.
//!
//! The class eliminated here: the unknown joints are one angle `θ` and `k` lengths `p`, with
//! `k + 1` leg constraints whose part of degree two in `p` is the same up to a rational factor
//! in each (a distance `|p + R(θ) b - a|^2`: `|p|^2` in every leg), as a planar 3-RPR on a
//! virtual chain of its platform's pose; or no angle and `k` lengths on `k` such legs (a point
//! on three distances), where the differences give all lengths but the last in it and the
//! pivot is the univariate in the last. With the angle:
//!
//! 1. each constraint less its multiple of a pivot constraint is linear in `p`: `A(θ) p = -b`;
//! 2. Cramer's rule gives `p = N(θ) / D(θ)`, and the pivot times `D^2` is `F(cos θ, sin θ)`;
//! 3. the half-angle tangent `t = tan(θ / 2)` makes it a polynomial `U(t)` in the actives and
//!    parameters;
//! 4. its content in the actives (the gcd of its coefficients as a polynomial in them, free of
//!    the actives: `1 + t^2` from the substitution, factors of `D`) is dropped exactly: no
//!    actuation has those roots as assembly modes, for a geometry that is not special.
//!
//! What remains is the univariate whose real roots are the assembly modes; the generated
//! code isolates them and back-substitutes `p = N(t) / D(t)`.

use super::chain::SerialChain;
use crate::cas::{gcd, Atom, AtomId, CasError, Matrix, Mono, Poly, Symbol, SymbolKind, Q};
use rustc_hash::FxHashMap;

/// The eliminated forward kinematics of a mechanism.
#[derive(Clone, Debug)]
pub struct Elimination {
    /// The joint the univariate is in: an angle, by its half-angle tangent, or a length.
    pub variable: Symbol,
    /// For an angle, the tangent's symbol `t = tan(angle / 2)` in the polynomials below;
    /// `None` for a length, which they are in directly.
    pub tangent: Option<Symbol>,
    /// The univariate's coefficients, `t^0` first, in the actives and parameters.
    pub univariate: Vec<Poly>,
    /// The other unknowns (lengths), each with its numerator `N(t)`.
    pub numerators: Vec<(Symbol, Poly)>,
    /// The common denominator `D(t)` of the lengths.
    pub denominator: Poly,
    /// The factor dropped (the content in the actives), `1` when there is none.
    pub dropped: Poly,
    /// The degree before the factor was dropped.
    pub degree_before: usize,
}

impl Elimination {
    /// The univariate's degree in the tangent: the most assembly modes.
    pub fn degree(&self) -> usize {
        self.univariate.len().saturating_sub(1)
    }

    /// The symbol the univariate and the back-substitution are in: the tangent, or the
    /// length itself.
    pub fn in_symbol(&self) -> &Symbol {
        self.tangent.as_ref().unwrap_or(&self.variable)
    }
}

fn unsupported(why: &str) -> CasError {
    CasError::Unsupported(format!(
        "the forward kinematics has no elimination here: {why}; it is eliminated for one \
         unknown angle (or none) and lengths whose legs share their quadratic part (a planar \
         3-RPR, or a point on distance legs, on a virtual chain of its pose), otherwise declare its steps with `solve forward {{ ... }}`"
    ))
}

/// What an elimination reads of a mechanism: its chain, each leg's length and constraint,
/// and the values the constraints are in besides the chain's joints and the parameters (the
/// actives, or the coefficients of a mechanism of limbs' rods in its unknowns).
pub struct Loops<'a> {
    pub chain: &'a SerialChain,
    pub legs: Vec<(&'a Symbol, &'a Poly)>,
    pub active: &'a [Symbol],
}

/// Eliminates the mechanism's forward kinematics to one polynomial, or says why it cannot.
pub fn eliminate(m: &Loops) -> Result<Elimination, CasError> {
    let chain = m.chain;
    let unknowns: Vec<&Symbol> = (chain.joints.iter())
        .filter(|j| !m.active.contains(j))
        .collect();
    let angles: Vec<&Symbol> = (unknowns.iter().copied())
        .filter(|j| j.kind() == SymbolKind::Revolute)
        .collect();
    let lengths: Vec<&Symbol> = (unknowns.iter().copied())
        .filter(|j| j.kind() != SymbolKind::Revolute)
        .collect();
    let all_lengths: Vec<AtomId> = lengths
        .iter()
        .map(|s| AtomId::of(Atom::Sym((*s).clone())))
        .collect();
    let constraints: Vec<&Poly> = m.legs.iter().map(|(_, c)| *c).collect();
    // an active angle enters through its cosine and sine
    let actives: Vec<AtomId> = (m.active.iter())
        .flat_map(|a| match a.kind() {
            SymbolKind::Revolute => vec![
                AtomId::of(Atom::Cos(a.clone())),
                AtomId::of(Atom::Sin(a.clone())),
            ],
            _ => vec![AtomId::of(Atom::Sym(a.clone()))],
        })
        .collect();
    match angles[..] {
        [angle] => eliminate_with_angle(m, angle, (&lengths, &all_lengths), &constraints, &actives),
        [] => eliminate_lengths(&lengths, &all_lengths, &constraints, &actives),
        _ => Err(unsupported(&format!(
            "{} unknown angles, not one or none",
            angles.len()
        ))),
    }
}

/// One angle and `k` lengths on `k + 1` legs: the univariate in the angle's half-angle
/// tangent.
fn eliminate_with_angle(
    m: &Loops,
    angle: &Symbol,
    (lengths, length_atoms): (&[&Symbol], &[AtomId]),
    constraints: &[&Poly],
    actives: &[AtomId],
) -> Result<Elimination, CasError> {
    if constraints.len() != lengths.len() + 1 {
        return Err(unsupported(&format!(
            "{} legs for one angle and {} unknown lengths, not one more than the lengths",
            constraints.len(),
            lengths.len()
        )));
    }
    let (pivot, linear) = linear_combinations(constraints, length_atoms)?;
    let (denominator, numerators) = cramer(&linear, length_atoms)?;
    let cleared = substituted(constraints[pivot], length_atoms, &numerators, &denominator)?;
    let tangent = tangent_symbol(m, angle);
    let t = AtomId::of(Atom::Sym(tangent.clone()));
    let (c, s) = (
        AtomId::of(Atom::Cos(angle.clone())),
        AtomId::of(Atom::Sin(angle.clone())),
    );
    let whole = half_angle(&[&cleared], (c, s), t, None)?.remove(0);
    let (univariate, dropped, degree_before) = without_content(&whole, actives, t)?;
    // the lengths as N(t) / D(t), both to the same power of 1 + t^2
    let mut parts: Vec<&Poly> = numerators.iter().collect();
    parts.push(&denominator);
    let power = parts
        .iter()
        .map(|p| trig_degree(p, (c, s)))
        .max()
        .unwrap_or(0);
    let mut converted = half_angle(&parts, (c, s), t, Some(power))?;
    let denominator = converted.pop().unwrap_or_else(Poly::one);
    Ok(Elimination {
        variable: angle.clone(),
        tangent: Some(tangent),
        univariate,
        numerators: lengths
            .iter()
            .map(|s| (*s).clone())
            .zip(converted)
            .collect(),
        denominator,
        dropped,
        degree_before,
    })
}

/// `k` lengths on `k` legs and no angle (a point on three distances): the legs' differences
/// give all lengths but the last in it, and the pivot the univariate in the last.
fn eliminate_lengths(
    lengths: &[&Symbol],
    all: &[AtomId],
    constraints: &[&Poly],
    actives: &[AtomId],
) -> Result<Elimination, CasError> {
    let (Some((last, others)), Some(&variable)) = (all.split_last(), lengths.last()) else {
        return Err(unsupported("no unknown joint"));
    };
    if constraints.len() != lengths.len() {
        return Err(unsupported(&format!(
            "{} legs for {} unknown lengths and no angle, not as many",
            constraints.len(),
            lengths.len()
        )));
    }
    let (pivot, linear) = linear_combinations(constraints, all)?;
    let (denominator, numerators) = if others.is_empty() {
        (Poly::one(), Vec::new())
    } else {
        cramer(&linear, others)?
    };
    let cleared = substituted(constraints[pivot], others, &numerators, &denominator)?;
    let (univariate, dropped, degree_before) = without_content(&cleared, actives, *last)?;
    Ok(Elimination {
        variable: variable.clone(),
        tangent: None,
        univariate,
        numerators: lengths[..lengths.len() - 1]
            .iter()
            .map(|s| (*s).clone())
            .zip(numerators)
            .collect(),
        denominator,
        dropped,
        degree_before,
    })
}

/// The univariate in `t` with its content in the actives dropped: its coefficients, the
/// factor dropped and the degree before.
fn without_content(
    whole: &Poly,
    actives: &[AtomId],
    t: AtomId,
) -> Result<(Vec<Poly>, Poly, usize), CasError> {
    let degree_before = whole.degree(t) as usize;
    let dropped = content_in(whole, actives, t)?;
    let reduced = whole.div_exact(&dropped).ok_or_else(|| {
        CasError::Unsupported("the content does not divide the univariate".into())
    })?;
    if reduced.degree(t) == 0 {
        return Err(unsupported(
            "the eliminated polynomial does not involve its unknown (the legs do not fix it)",
        ));
    }
    Ok((reduced.coefficients_in(t), dropped, degree_before))
}

/// The pivot (a constraint with a quadratic part) and the others less their multiples of it,
/// linear in the lengths.
fn linear_combinations(
    constraints: &[&Poly],
    lengths: &[AtomId],
) -> Result<(usize, Vec<Poly>), CasError> {
    let quadratic: Vec<Poly> = constraints
        .iter()
        .map(|f| quadratic_part(f, lengths))
        .collect::<Result<_, _>>()?;
    let Some(pivot) = quadratic.iter().position(|q| !q.is_zero()) else {
        return Err(unsupported("no leg is quadratic in the lengths"));
    };
    let base = &quadratic[pivot];
    if base
        .terms()
        .iter()
        .any(|(m, _)| m.factors().iter().any(|(a, _)| !lengths.contains(a)))
    {
        return Err(unsupported(
            "the legs' quadratic part in the lengths has coefficients that are not numbers",
        ));
    }
    let (lead_mono, lead_q) = &base.terms()[0];
    let mut linear = Vec::with_capacity(constraints.len() - 1);
    for (i, (f, q)) in constraints.iter().zip(&quadratic).enumerate() {
        if i == pivot {
            continue;
        }
        let ratio = q
            .terms()
            .iter()
            .find(|(m, _)| m == lead_mono)
            .map_or_else(|| Q::from(0), |(_, c)| c / lead_q);
        if !q.sub(&base.scale(&ratio)).is_zero() {
            return Err(unsupported(
                "the legs' quadratic parts in the lengths are not multiples of one another",
            ));
        }
        linear.push(f.sub(&constraints[pivot].scale(&ratio)));
    }
    Ok((pivot, linear))
}

/// The terms of `f` of total degree two in the lengths, or an error past degree two.
fn quadratic_part(f: &Poly, lengths: &[AtomId]) -> Result<Poly, CasError> {
    let mut out = Vec::new();
    for (m, q) in f.terms() {
        let e: u32 = lengths.iter().map(|a| m.degree(*a)).sum();
        if e > 2 {
            return Err(unsupported("a leg is of degree above two in the lengths"));
        }
        if e == 2 {
            out.push((m.clone(), q.clone()));
        }
    }
    Ok(Poly::from_terms(out))
}

/// `D = det A` and the numerators of Cramer's rule for `A p + b = 0`, read off the linear
/// equations.
fn cramer(linear: &[Poly], lengths: &[AtomId]) -> Result<(Poly, Vec<Poly>), CasError> {
    let k = lengths.len();
    let mut a = Vec::with_capacity(k * k);
    let mut b = Vec::with_capacity(k);
    for g in linear {
        let mut rest = g.clone();
        for &x in lengths {
            let parts = rest.coefficients_in(x);
            if parts.len() > 2 {
                return Err(unsupported(
                    "a difference of legs is not linear in the lengths",
                ));
            }
            let coefficient = parts.get(1).cloned().unwrap_or_else(Poly::zero);
            if lengths.iter().any(|y| coefficient.degree(*y) > 0) {
                return Err(unsupported(
                    "a difference of legs is not linear in the lengths",
                ));
            }
            a.push(coefficient);
            rest = parts.into_iter().next().unwrap_or_else(Poly::zero);
        }
        b.push(rest.neg());
    }
    let matrix = Matrix::new(k, k, a)?;
    let d = matrix.det()?;
    if d.is_zero() {
        return Err(unsupported(
            "the differences of the legs do not determine the lengths (their determinant vanishes)",
        ));
    }
    let mut numerators = Vec::with_capacity(k);
    for col in 0..k {
        let replaced = Matrix::from_fn(k, k, |r, c| {
            if c == col {
                b[r].clone()
            } else {
                matrix.get(r, c).clone()
            }
        });
        numerators.push(replaced.det()?);
    }
    Ok((d, numerators))
}

/// `D^2 f(N / D)` for a constraint `f` of degree two in the lengths: each of its parts in
/// the lengths, `c x^i y^j`, as `c N_x^i N_y^j D^(2 - i - j)`.
fn substituted(
    f: &Poly,
    lengths: &[AtomId],
    numerators: &[Poly],
    denominator: &Poly,
) -> Result<Poly, CasError> {
    let mut out = Poly::zero();
    for (mono, coefficient) in grouped(f, lengths) {
        let mut value = coefficient;
        let mut total = 0;
        for (x, n) in lengths.iter().zip(numerators) {
            let e = mono.degree(*x);
            if e > 0 {
                value = value.try_mul(&n.pow(e)?)?;
                total += e;
            }
        }
        value = value.try_mul(&denominator.pow(2 - total)?)?;
        out = out.add(&value);
    }
    Ok(out)
}

/// `p` as a sum of monomials in `vars` times polynomials free of them: each such monomial
/// with its coefficient, in the monomials' order.
pub(super) fn grouped(p: &Poly, vars: &[AtomId]) -> Vec<(Mono, Poly)> {
    type Terms = Vec<(Mono, Q)>;
    let mut groups: FxHashMap<Vec<(AtomId, u32)>, Terms> = FxHashMap::default();
    for (m, q) in p.terms() {
        let (inside, outside): (Vec<_>, Vec<_>) = m
            .factors()
            .iter()
            .copied()
            .partition(|(a, _)| vars.contains(a));
        groups
            .entry(inside)
            .or_default()
            .push((Mono(outside.into_iter().collect()), q.clone()));
    }
    let mut out: Vec<(Vec<(AtomId, u32)>, Poly)> = (groups.into_iter())
        .map(|(key, terms)| (key, Poly::from_terms(terms)))
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out.into_iter()
        .map(|(key, c)| (Mono(key.into_iter().collect()), c))
        .collect()
}

/// The largest `deg_cos + deg_sin` of a term.
fn trig_degree(p: &Poly, (c, s): (AtomId, AtomId)) -> u32 {
    p.terms()
        .iter()
        .map(|(m, _)| m.degree(c) + m.degree(s))
        .max()
        .unwrap_or(0)
}

/// Each polynomial in `cos θ`, `sin θ` times `(1 + t^2)^n` with `cos θ = (1 - t^2) / (1 + t^2)`,
/// `sin θ = 2 t / (1 + t^2)`: a polynomial in `t`. `n` is the largest trigonometric degree
/// unless given.
fn half_angle(
    polys: &[&Poly],
    (c, s): (AtomId, AtomId),
    t: AtomId,
    power: Option<u32>,
) -> Result<Vec<Poly>, CasError> {
    let n = power.unwrap_or_else(|| {
        polys
            .iter()
            .map(|p| trig_degree(p, (c, s)))
            .max()
            .unwrap_or(0)
    });
    let tt = Poly::atom(t);
    let t2 = tt.mul(&tt);
    let (minus, plus) = (Poly::one().sub(&t2), Poly::one().add(&t2));
    let two_t = tt.scale(&Q::from(2));
    let powers = |base: &Poly| -> Result<Vec<Poly>, CasError> {
        let mut out = vec![Poly::one()];
        for k in 1..=n as usize {
            out.push(out[k - 1].try_mul(base)?);
        }
        Ok(out)
    };
    let (minus_k, plus_k, two_t_k) = (powers(&minus)?, powers(&plus)?, powers(&two_t)?);
    let mut out = Vec::with_capacity(polys.len());
    for p in polys {
        let mut sum = Poly::zero();
        for (mono, coefficient) in grouped(p, &[c, s]) {
            let (ec, es) = (mono.degree(c), mono.degree(s));
            let rest = n.checked_sub(ec + es).ok_or_else(|| {
                CasError::Unsupported("a trigonometric degree above the power".into())
            })?;
            let factor = minus_k[ec as usize]
                .try_mul(&two_t_k[es as usize])?
                .try_mul(&plus_k[rest as usize])?;
            sum = sum.add(&coefficient.try_mul(&factor)?);
        }
        out.push(sum);
    }
    Ok(out)
}

/// The part in `t` of the gcd of `p`'s coefficients as a polynomial in `vars` (free of
/// them), with a positive leading coefficient; `1` where no factor involving `t` divides
/// them all (a factor in the parameters alone moves no root).
///
/// Proved first at one point of the parameters: if some of the coefficients there have a
/// constant gcd in `t` and their leading coefficients in `t` do not vanish there, no common
/// factor involves `t` (its leading coefficient divides theirs, so its degree in `t` survives
/// the specialisation). Else the gcd is taken in all its variables.
fn content_in(p: &Poly, vars: &[AtomId], t: AtomId) -> Result<Poly, CasError> {
    // the smallest first: a gcd with a short polynomial is cheap, and usually already 1
    let mut parts: Vec<Poly> = grouped(p, vars).into_iter().map(|(_, c)| c).collect();
    parts.sort_by(|a, b| {
        (a.len(), a.terms())
            .partial_cmp(&(b.len(), b.terms()))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut at_point = Poly::zero();
    for part in &parts {
        // a radical has no rational value that keeps `r^2 = p`: no proof at a point
        let Some(special) = at_a_point(part, t) else {
            break;
        };
        if special.degree(t) != part.degree(t) {
            break;
        }
        at_point = if at_point.is_zero() {
            special
        } else {
            gcd(&at_point, &special)?
        };
        if at_point.degree(t) == 0 {
            return Ok(Poly::one());
        }
    }
    let mut g = Poly::zero();
    for part in parts {
        g = if g.is_zero() { part } else { gcd(&g, &part)? };
        if g.degree(t) == 0 {
            return Ok(Poly::one());
        }
    }
    Ok(if g.leading_sign_positive() {
        g
    } else {
        g.neg()
    })
}

/// `p` with every atom but `t` replaced by a fixed rational (`u = (7 k + 3) / 11` for the
/// `k`-th in order; a cosine and sine of one angle by the point `((1 - u^2), 2 u) / (1 + u^2)`
/// of the unit circle, so that `s^2 = 1 - c^2` still holds): a point of the parameters chosen
/// once, so the result is deterministic. `None` where `p` holds a radical.
fn at_a_point(p: &Poly, t: AtomId) -> Option<Poly> {
    let mut atoms: Vec<AtomId> = p.atoms().into_iter().filter(|a| *a != t).collect();
    atoms.sort();
    let u = |k: usize| Q::from(7 * k as i64 + 3) / Q::from(11);
    let mut values: Vec<(AtomId, Q)> = Vec::with_capacity(atoms.len());
    for (k, &a) in atoms.iter().enumerate() {
        let value = match &*a.atom() {
            Atom::Radical(_) => return None,
            Atom::Cos(x) | Atom::Sin(x) => {
                // the angle's place among the atoms: its cosine's, for both
                let cos = AtomId::of(Atom::Cos(x.clone()));
                let k = atoms.iter().position(|b| *b == cos).unwrap_or(k);
                let (u, one) = (u(k), Q::from(1));
                let w = &one + &(&u * &u);
                if matches!(&*a.atom(), Atom::Cos(_)) {
                    &(&one - &(&u * &u)) / &w
                } else {
                    &(&Q::from(2) * &u) / &w
                }
            }
            _ => u(k),
        };
        values.push((a, value));
    }
    let value = |a: AtomId| {
        (values.iter().find(|(b, _)| *b == a)).map_or_else(|| Q::from(0), |(_, v)| v.clone())
    };
    Some(Poly::from_terms(p.terms().iter().map(|(m, q)| {
        let mut c = q.clone();
        for &(a, e) in m.factors() {
            if a != t {
                for _ in 0..e {
                    c = &c * &value(a);
                }
            }
        }
        (Mono::atom(t, m.degree(t)), c)
    })))
}

/// A name for the tangent that no joint, parameter or leg of the mechanism has.
fn tangent_symbol(m: &Loops, angle: &Symbol) -> Symbol {
    let decl = &m.chain.decl;
    let taken = |n: &str| {
        decl.parameters.iter().any(|p| p.symbol.name() == n)
            || decl.joints.iter().any(|j| j.symbol.name() == n)
            || m.legs.iter().any(|(l, _)| l.name() == n)
    };
    let mut name = format!("tan_half_{}", angle.name());
    while taken(&name) {
        name.push('_');
    }
    Symbol::constant(&name)
}
