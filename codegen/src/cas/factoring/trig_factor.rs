//! Factoring in the ring of trigonometric polynomials, where `c^2 + s^2 = 1` for each angle.
//!
//! That ring is not a unique factorization domain (`s^2 = (1 - c)(1 + c)`), so the free-ring
//! factoring of [`crate::cas::factor()`] misses every factorization that needs the relation: PUMA
//! 560's `(d_4 c_3 + a_3 s_3)(a_2 c_2 + a_3 c_23 - d_4 s_23)` expands into one polynomial with
//! no factor in the free ring. The half-angle substitution `c = (1 - t^2)/(1 + t^2)`,
//! `s = 2t/(1 + t^2)` (scaled by `(1 + t^2)^d` for an angle of degree `d`) maps the ring into
//! polynomials in `t`, a unique factorization domain. There the factors are found by content
//! in every variable and square-free decomposition, and each is proved irreducible (below).
//! A factor of odd degree in some `t` is no trigonometric polynomial on its own (`t` stands for
//! `sin(q/2)`); the fewest such factors whose degrees are even together are grouped, and each
//! group (`sin(q/2) cos(q/2) = s/2`) is mapped back to sines and cosines. A group that has no
//! smaller even part is irreducible in the trigonometric ring.
//!
//! Proof of irreducibility, per factor `g` of the image (content one in every variable): it
//! is linear in some variable, or at points modulo the prime `2^61 - 1` where its leading
//! coefficient in `x` survives and it stays square-free, the degrees of the factors of its
//! univariate images admit no factor of `g` (a factorization of `g` would factor every such
//! image with the same degrees). Radicals (`sqrt(3)`) are indeterminates in that free ring;
//! each factor is then factored over the field the radicals generate
//! ([`crate::cas::factoring::radical_field`]) before the pairing. The free-ring factors of the input are
//! taken first, each with an image of its own (smaller than the whole's).

use crate::cas::core::atom::{Atom, AtomId, OpaqueFn, Reduction};
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::core::symbol::Symbol;
use crate::cas::factoring::content::primitive;
use crate::cas::factoring::factor::{checked, factor, factor_within, Factorization};
use crate::cas::factoring::irreducible::{irreducible_factors, split_by_support};
use crate::cas::factoring::radical_field::{
    associate, over_radicals, radicals_of, with_unit, OverField,
};
use crate::cas::{limits, CasError};
use std::collections::BTreeMap;

/// Work the trigonometric factoring of one polynomial may spend before the free-ring
/// factorization is returned instead (marked as not proved).
pub const TRIG_FACTOR_WORK: u64 = 4_000_000;

/// Factors `p` in the ring of trigonometric polynomials over the rationals extended by its
/// radicals (see the module docs). Within its budget every factor is proved irreducible there
/// and [`Factorization::proved`] is set; a factor out of reach is left whole with `proved`
/// unset, and past the whole budget the free-ring factorization is returned with `proved`
/// unset. The reduced product of the factors is checked to equal `p` either way.
pub fn factor_trig(p: &Poly) -> Result<Factorization, CasError> {
    factor_trig_within(p, TRIG_FACTOR_WORK)
}

/// [`factor_trig`] with `work` term products for the trigonometric factoring instead of
/// [`TRIG_FACTOR_WORK`] (and never more than half of the enclosing budget's rest).
pub fn factor_trig_within(p: &Poly, work: u64) -> Result<Factorization, CasError> {
    // at most half of what is left, so that running out here leaves the enclosing budget
    // enough for the free-ring factorization
    let work = work.min(limits::remaining() / 2);
    match limits::with_work_limit(work, || trig_within(p)) {
        Ok(f) => Ok(f),
        Err(CasError::TooLarge(_)) => factor(p),
        Err(e) => Err(e),
    }
}

/// An angle of the polynomial: its cosine and sine atoms, the variable `t = tan(q/2)` that
/// stands for them in the image, and its degree (the most `c` and `s` in a term).
struct Angle {
    cos: AtomId,
    sin: AtomId,
    tan: AtomId,
    degree: u32,
}

/// The most angles a polynomial may have (their parities are bits of a `u64`).
const MAX_ANGLES: usize = 64;

fn angles_of(p: &Poly) -> Vec<Angle> {
    let mut pairs: BTreeMap<AtomId, AtomId> = BTreeMap::new();
    for a in p.atoms() {
        if let Reduction::Sin(c) = a.reduction() {
            pairs.insert(c, a);
            continue;
        }
        let sin = match &*a.atom() {
            Atom::Cos(s) => Atom::Sin(s.clone()),
            Atom::Opaque(OpaqueFn::Cos, args) => Atom::Opaque(OpaqueFn::Sin, args.clone()),
            _ => continue,
        };
        pairs.entry(a).or_insert_with(|| AtomId::of(sin));
    }
    pairs
        .into_iter()
        .enumerate()
        .map(|(k, (cos, sin))| Angle {
            cos,
            sin,
            // a name no declaration can spell, one per position: the table stays bounded
            tan: AtomId::of(Atom::Sym(Symbol::constant(&format!("tan_half·{k}")))),
            degree: p
                .terms()
                .iter()
                .map(|(m, _)| m.degree(cos) + m.degree(sin))
                .max()
                .unwrap_or(0),
        })
        .collect()
}

/// Work the free-ring factoring of `p` may take before the trigonometric one.
const PRE_SPLIT_WORK: u64 = 200_000;

/// The free-ring factors of `p` first (cheap, and a smaller image for each), then each
/// factored in the trigonometric ring.
fn trig_within(p: &Poly) -> Result<Factorization, CasError> {
    if p.is_zero() {
        return factor(p);
    }
    // the radicals of `p` extend the field for every factor
    let radicals = radicals_of(p);
    // within a small budget of its own: where it runs out, the image of `p` whole
    let free = match limits::with_work_limit(PRE_SPLIT_WORK, || factor_within(p)) {
        Ok(free) if !matches!(free.factors.as_slice(), [(_, 1)]) => free,
        _ => return trig_one(p, &radicals),
    };
    let mut factors = Vec::new();
    let mut proved = true;
    for (f, e) in &free.factors {
        let one = trig_one(f, &radicals)?;
        proved &= one.proved;
        factors.extend(one.factors.into_iter().map(|(g, k)| (g, k * e)));
    }
    checked(p, factors, proved, true)
}

/// The factoring of `p` in the trigonometric ring over the field of `radicals` (see the
/// module docs).
fn trig_one(p: &Poly, radicals: &[AtomId]) -> Result<Factorization, CasError> {
    let angles = angles_of(p);
    if angles.len() > MAX_ANGLES || angles.iter().any(|a| p.atoms().contains(&a.tan)) {
        return factor(p);
    }
    let image = half_angle_image(p, &angles)?;
    let free = factor_within(&image)?;
    // the parts over Q (radicals as indeterminates), and over the field of the radicals
    let (mut parts, mut field_parts) = (Vec::new(), Vec::new());
    let mut proved = true;
    let mut split = false;
    for (f, e) in &free.factors {
        let mut irreducible = Vec::new();
        for g in split_by_support(f)? {
            irreducible.extend(irreducible_factors(g, &mut proved));
        }
        for g in irreducible {
            add_part(&mut parts, g.clone(), *e, &angles);
            match over_radicals(&g, radicals) {
                OverField::Irreducible => add_part(&mut field_parts, g, *e, &angles),
                OverField::Split(pieces) => {
                    split = true;
                    for piece in pieces {
                        add_part(&mut field_parts, piece, *e, &angles);
                    }
                }
                OverField::Unknown => {
                    proved = false;
                    add_part(&mut field_parts, g, *e, &angles);
                }
            }
        }
    }
    // degree lost at t = infinity: factors `cos(q/2)` of the homogeneous image
    for (i, a) in angles.iter().enumerate() {
        let deficit = 2 * a.degree - image.degree(a.tan);
        if deficit > 0 {
            for list in [&mut parts, &mut field_parts] {
                list.push(Part {
                    poly: None,
                    multiplicity: deficit,
                    parity: 1 << i,
                });
            }
        }
    }
    if limits::exhausted() {
        return Err(CasError::TooLarge("trigonometric factoring".into()));
    }
    let factors = grouped(&parts, &angles)?;
    if !split {
        return checked(p, factors, proved, true);
    }
    // over the field: each factor as the rational grouping has it where they agree, and the
    // field's unit taken into one simple factor
    let field_factors: Vec<(Poly, u32)> = grouped(&field_parts, &angles)?
        .into_iter()
        .map(|(h, e)| (associate(&h, &factors, radicals), e))
        .collect();
    match with_unit(p, field_factors, radicals) {
        Some(field_factors) => checked(p, field_factors, proved, true),
        None => checked(p, factors, false, true),
    }
}

/// Adds `g` to the parts, or its multiplicity to the equal part.
fn add_part(parts: &mut Vec<Part>, g: Poly, multiplicity: u32, angles: &[Angle]) {
    let parity = parity_of(&g, angles);
    match parts.iter_mut().find(|x| x.poly.as_ref() == Some(&g)) {
        Some(x) => x.multiplicity += multiplicity,
        None => parts.push(Part {
            poly: Some(g),
            multiplicity,
            parity,
        }),
    }
}

/// The parts grouped into trigonometric polynomials (see [`group`]) and mapped back.
fn grouped(parts: &[Part], angles: &[Angle]) -> Result<Vec<(Poly, u32)>, CasError> {
    let mut factors: Vec<(Poly, u32)> = Vec::new();
    for (members, multiplicity) in group(parts) {
        let back = map_back(&members, parts, angles)?;
        factors.push((primitive(&back).1, multiplicity));
    }
    Ok(factors)
}

/// A factor of the image (`None`: `cos(q/2)` of the angle its parity names), how often it
/// divides, and which angles it has odd degree in.
struct Part {
    poly: Option<Poly>,
    multiplicity: u32,
    parity: u64,
}

fn parity_of(g: &Poly, angles: &[Angle]) -> u64 {
    angles
        .iter()
        .enumerate()
        .filter(|(_, a)| g.degree(a.tan) % 2 == 1)
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// `(1 + t^2)^d p(c, s)` with `c = 1 - t^2`, `s = 2t` over that power, for each angle.
fn half_angle_image(p: &Poly, angles: &[Angle]) -> Result<Poly, CasError> {
    let powers = |a: &Angle, sign: i64| -> Vec<Poly> {
        let t2 = Poly::term(Mono::atom(a.tan, 2), Q::from_integer(sign.into()));
        let base = Poly::one().add(&t2);
        let mut out = vec![Poly::one()];
        for k in 0..a.degree as usize {
            out.push(out[k].mul_free(&base));
        }
        out
    };
    let minus: Vec<Vec<Poly>> = angles.iter().map(|a| powers(a, -1)).collect();
    let plus: Vec<Vec<Poly>> = angles.iter().map(|a| powers(a, 1)).collect();
    let mut terms: Vec<(Mono, Q)> = Vec::new();
    for (m, q) in p.terms() {
        let rest = Mono(
            m.factors()
                .iter()
                .copied()
                .filter(|(x, _)| !angles.iter().any(|a| a.cos == *x || a.sin == *x))
                .collect(),
        );
        let mut term = Poly::term(rest, q.clone());
        for (i, a) in angles.iter().enumerate() {
            let (c, s) = (m.degree(a.cos), m.degree(a.sin));
            if c + s > a.degree {
                return Err(CasError::Unsupported("angle degree".into()));
            }
            let two_t = Poly::term(
                Mono::atom(a.tan, s),
                Q::from_integer((1i64 << s.min(62)).into()),
            );
            term = term
                .mul_free(&minus[i][c as usize])
                .mul_free(&two_t)
                .mul_free(&plus[i][(a.degree - c - s) as usize]);
        }
        if limits::exhausted() {
            return Err(CasError::TooLarge("half-angle image".into()));
        }
        terms.extend(term.terms().iter().cloned());
    }
    Ok(Poly::from_terms(terms))
}

/// Groups the parts into factors of even degree in every angle: each even part alone, two odd
/// parts of the same parity together, an odd part with itself when it divides twice, and
/// otherwise the fewest parts whose parities cancel. Returns `(members with counts,
/// multiplicity)`.
fn group(parts: &[Part]) -> Vec<(Vec<(usize, u32)>, u32)> {
    let mut out = Vec::new();
    let mut left: Vec<u32> = parts.iter().map(|p| p.multiplicity).collect();
    for i in 0..parts.len() {
        if parts[i].parity == 0 {
            out.push((vec![(i, 1)], left[i]));
            left[i] = 0;
        }
    }
    for i in 0..parts.len() {
        while left[i] > 0 {
            let partner = (0..parts.len())
                .find(|&j| j != i && left[j] > 0 && parts[j].parity == parts[i].parity);
            if let Some(j) = partner {
                let k = left[i].min(left[j]);
                out.push((vec![(i, 1), (j, 1)], k));
                left[i] -= k;
                left[j] -= k;
                continue;
            }
            if left[i] >= 2 {
                out.push((vec![(i, 2)], left[i] / 2));
                left[i] %= 2;
                continue;
            }
            let others: Vec<usize> = (0..parts.len())
                .filter(|&j| j != i && left[j] > 0)
                .collect();
            let members = smallest_cancelling(parts[i].parity, &others, parts);
            left[i] -= 1;
            let mut group = vec![(i, 1)];
            for j in members {
                left[j] -= 1;
                group.push((j, 1));
            }
            out.push((group, 1));
        }
    }
    out
}

/// The fewest of `others` whose parities together equal `target` (all of them if no smaller
/// set does: the parities of all parts cancel, as the image has even degree in every angle).
fn smallest_cancelling(target: u64, others: &[usize], parts: &[Part]) -> Vec<usize> {
    let n = others.len();
    if n <= 16 {
        let mut best: Option<u32> = None;
        for mask in 1u32..(1 << n) {
            let parity = (0..n)
                .filter(|k| mask & (1 << k) != 0)
                .fold(0, |acc, k| acc ^ parts[others[k]].parity);
            if parity == target && best.is_none_or(|b| mask.count_ones() < b.count_ones()) {
                best = Some(mask);
            }
        }
        if let Some(mask) = best {
            return (0..n)
                .filter(|k| mask & (1 << k) != 0)
                .map(|k| others[k])
                .collect();
        }
    }
    others.to_vec()
}

/// The trigonometric polynomial of a group: `t^a` of an angle whose group degree is `2k`
/// becomes `sin(q/2)^a cos(q/2)^(2k - a)`, in `c` and `s`.
fn map_back(members: &[(usize, u32)], parts: &[Part], angles: &[Angle]) -> Result<Poly, CasError> {
    let mut g = Poly::one();
    let mut half_degree = vec![0u32; angles.len()];
    for &(i, count) in members {
        let part = &parts[i];
        match &part.poly {
            Some(f) => {
                for _ in 0..count {
                    g = g.mul(f); // reduced: factors over the field of a radical share it
                }
                for (k, a) in angles.iter().enumerate() {
                    half_degree[k] += count * f.degree(a.tan);
                }
            }
            None => {
                let k = part.parity.trailing_zeros() as usize;
                half_degree[k] += count;
            }
        }
    }
    // sin(q/2)^a cos(q/2)^(2k - a) for each angle and a <= 2k
    let half = Q::new(1.into(), 2.into());
    let mut tables: Vec<Vec<Poly>> = Vec::with_capacity(angles.len());
    for (a, &d) in angles.iter().zip(&half_degree) {
        let k = d / 2;
        let c = Poly::atom(a.cos);
        let sin2 = Poly::one().sub(&c).scale(&half);
        let cos2 = Poly::one().add(&c).scale(&half);
        let sc = Poly::atom(a.sin).scale(&half);
        let table = (0..=2 * k)
            .map(|e| {
                let (pairs, odd) = (e / 2, e % 2 == 1);
                let mut v = sin2.pow(pairs)?.mul(&cos2.pow(k - pairs - u32::from(odd))?);
                if odd {
                    v = v.mul(&sc);
                }
                Ok(v)
            })
            .collect::<Result<Vec<_>, CasError>>()?;
        tables.push(table);
    }
    // collect the terms by their exponents of t, then map each exponent vector once
    let mut by_exponents: BTreeMap<Vec<u32>, Vec<(Mono, Q)>> = BTreeMap::new();
    for (m, q) in g.terms() {
        let exps: Vec<u32> = angles.iter().map(|a| m.degree(a.tan)).collect();
        let rest = Mono(
            m.factors()
                .iter()
                .copied()
                .filter(|(x, _)| !angles.iter().any(|a| a.tan == *x))
                .collect(),
        );
        by_exponents
            .entry(exps)
            .or_default()
            .push((rest, q.clone()));
    }
    let mut out = Poly::zero();
    for (exps, terms) in by_exponents {
        let mut v = Poly::from_terms(terms);
        for (k, e) in exps.iter().enumerate() {
            let Some(factor) = tables[k].get(*e as usize) else {
                return Err(CasError::Unsupported("half-angle degree".into()));
            };
            v = v.mul(factor);
        }
        out = out.add(&v);
    }
    Ok(out)
}
