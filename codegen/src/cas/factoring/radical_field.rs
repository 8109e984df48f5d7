//! Factoring over the field a radical generates (`K = Q(sqrt(3))`), by Trager's norm method.
//!
//! The free-ring factoring takes each radical `r = sqrt(p)` as an indeterminate, so a factor
//! it proves irreducible may still split once `r^2 = p` (`x^2 - 3 y^2 = (x - r y)(x + r y)`,
//! and the half-angle image of `sqrt(3) c + s` is `-(t - r)(r t + 1)`). The norm `N(g)`, the
//! product of `g` and its conjugate (`r -> -r`), is a polynomial over `Q`, and `g = G H` over
//! `K` gives `N(g) = N(G) N(H)`, both of positive degree: an irreducible norm proves `g`
//! irreducible over `K`. When the norm is square-free, its irreducible factors `N_i` over `Q`
//! give the irreducible factors `gcd(g, N_i)` of `g` over `K` (Trager). The norm of a rational
//! `g` is `g^2`; a shift `x -> x + m r` (an automorphism of `K[x]`) makes it square-free first.
//! With several radicals (`sqrt(2)`, `sqrt(3)`) the norm is over all of them (the product of
//! the `2^k` conjugates, a shift by `m (r_1 + ... + r_k)`, a primitive element), and the gcds
//! and divisions are over `Q(r_1, ..., r_k)`, a divisor's other conjugates making its norm
//! rational; the quadratic shortcut and the cheap content test are for one radical only.

use crate::cas::core::atom::{AtomId, Reduction};
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::factoring::content::primitive;
use crate::cas::factoring::factor::factor_within;
use crate::cas::factoring::field::{conjugate, Field};
use crate::cas::factoring::irreducible::{
    irreducible_factors, proved_by_degree_patterns, split_by_support,
};
use crate::cas::factoring::modular::{image_mod, norm_image};
use crate::cas::limits;
use crate::cas::CasError;

/// Shifts `x -> x + m r` tried until the norm is square-free (`0` only where `g` has `r`).
const SHIFTS: [i64; 4] = [0, 1, 2, 3];

/// What the field of the radicals does to a factor irreducible in the free ring.
#[derive(Debug)]
pub(in crate::cas) enum OverField {
    /// Irreducible over the field too (or a unit of it, `sqrt(3)` alone).
    Irreducible,
    /// Its irreducible factors over the field, each with a rational leading coefficient.
    Split(Vec<Poly>),
    /// Not decided: no shift gave a square-free norm, or the norm or a gcd over the field did
    /// not finish within reach.
    Unknown,
}

/// The radicals among the atoms of `p`.
pub(in crate::cas) fn radicals_of(p: &Poly) -> Vec<AtomId> {
    p.atoms()
        .into_iter()
        .filter(|a| matches!(a.reduction(), Reduction::Radical(_)))
        .collect()
}

/// Work the factoring over the field may spend on one factor before it is left whole as not
/// proved (and never more than half of what is left).
const FIELD_WORK: u64 = 1_000_000;

/// Factors `g` (irreducible with the `radicals` as indeterminates, content one) over the
/// field they generate (see the module docs).
pub(in crate::cas) fn over_radicals(g: &Poly, radicals: &[AtomId]) -> OverField {
    if radicals.is_empty() {
        return OverField::Irreducible;
    }
    let work = FIELD_WORK.min(limits::remaining() / 2);
    limits::with_work_limit(work, || {
        Ok::<_, CasError>(over_radicals_within(g, radicals))
    })
    .unwrap_or(OverField::Unknown)
}

fn over_radicals_within(g: &Poly, radicals: &[AtomId]) -> OverField {
    let Some(x) = g
        .atoms()
        .into_iter()
        .filter(|a| !radicals.contains(a))
        .min_by_key(|&a| (g.degree(a), a))
    else {
        return OverField::Irreducible;
    };
    let rational = !radicals.iter().any(|&r| g.degree(r) > 0);
    let theta = radicals
        .iter()
        .fold(Poly::zero(), |acc, &r| acc.add(&Poly::atom(r)));
    let Some(field) = Field::of_all(radicals) else {
        return OverField::Irreducible;
    };
    let unit_content = field.content_is_unit(g, x);
    // of degree one in `x` with no content over `K`: a factor of degree zero in `x` would
    // divide the content, so there is none but a unit
    if unit_content && g.degree(x) == 1 {
        return OverField::Irreducible;
    }
    // the cheap proof first: the norm's images modulo the prime, and no content over `K`
    if let [r] = radicals {
        if unit_content && !rational && proved_by_norm_images(g, x, *r) {
            return OverField::Irreducible;
        }
    }
    // a content over `K` the free ring did not see (both factors have a radical)
    if !unit_content {
        let content = field.content(g, x);
        if !field.is_unit(&content) && !limits::exhausted() {
            return match field.div(g, &content) {
                Some(rest) => split_into(&[content, rest], radicals),
                None => OverField::Unknown,
            };
        }
    }
    if let [r] = radicals {
        if let Some(result) = quadratic_over(g, *r) {
            return result;
        }
    }
    for m in SHIFTS {
        if m == 0 && rational {
            continue;
        }
        let shift = Poly::atom(x).add(&theta.scale(&Q::from_integer(m.into())));
        let shifted = substitute(g, x, &shift);
        if let [r] = radicals {
            // the cheap proof, after a shift
            let field = Field::of(r);
            if m > 0 && proved_by_norm_images(&shifted, x, *r) && field.content_is_unit(&shifted, x)
            {
                return OverField::Irreducible;
            }
        }
        let n = radicals
            .iter()
            .fold(shifted.clone(), |n, &r| n.mul(&conjugate(&n, r)));
        if limits::exhausted() {
            return OverField::Unknown;
        }
        let Some(norm_factors) = factors_over_q(&n) else {
            if limits::exhausted() {
                return OverField::Unknown;
            }
            if m == 0 {
                // `g` itself may be no square-free over `K` ((x - r)^2 = x^2 - 2 r x + 3)
                if let Some(split) = square_part(g, x, radicals) {
                    return split;
                }
            }
            continue; // not square-free: the next shift
        };
        if norm_factors.len() == 1 {
            return OverField::Irreducible;
        }
        return split_by_norm(g, x, radicals, (m, &shifted), &norm_factors);
    }
    OverField::Unknown
}

/// `g` split over the field from the factors over `Q` of the norm of its shift `shifted`
/// (`x -> x + m theta`, `theta` the radicals' sum): each norm factor `N_i = G conj(G)` gives
/// one factor `G` of the shift, shifted back.
fn split_by_norm(
    g: &Poly,
    x: AtomId,
    radicals: &[AtomId],
    (m, shifted): (i64, &Poly),
    norm_factors: &[Poly],
) -> OverField {
    let Some(field) = Field::of_all(radicals) else {
        return OverField::Unknown;
    };
    let theta = radicals
        .iter()
        .fold(Poly::zero(), |acc, &r| acc.add(&Poly::atom(r)));
    let back = Poly::atom(x).sub(&theta.scale(&Q::from_integer(m.into())));
    // `N_i = G conj(G)`: where it is quadratic in a variable, `G` is one of its two
    // linear factors over `K`, found without a gcd; of the others all but the last by a
    // gcd, the last as the cofactor
    let mut found = Vec::new();
    let mut rest = Vec::new();
    for ni in norm_factors {
        let quadratic = match radicals {
            [r] => quadratic_factor_dividing(ni, shifted, *r),
            _ => None,
        };
        match quadratic {
            Some(piece) => found.push(piece),
            None => rest.push(ni),
        }
    }
    // the gcds with the shortest, the longest as the cofactor
    rest.sort_by_key(|n| n.len());
    if let Some((_, first)) = rest.split_last() {
        for ni in first {
            found.push(field.gcd(shifted, ni));
        }
        let known = found.iter().fold(Poly::one(), |acc, f| acc.mul(f));
        match field.div(shifted, &known) {
            Some(cofactor) => found.push(cofactor),
            None => return OverField::Unknown,
        }
    }
    let mut pieces = Vec::new();
    for piece in found {
        if field.is_unit(&piece) || limits::exhausted() {
            return OverField::Unknown;
        }
        pieces.push(field.normalized(&substitute(&piece, x, &back)));
    }
    // the pieces multiply back to `g` up to a unit of the field
    let product = pieces.iter().fold(Poly::one(), |acc, f| acc.mul(f));
    match field.div(g, &product) {
        Some(u) if field.is_unit(&u) && !limits::exhausted() => OverField::Split(pieces),
        _ => OverField::Unknown,
    }
}

/// A `g` of degree two in some variable `x`, with no content in `x` over `K = Q(r)`: it splits
/// exactly when its discriminant `D` is a square in `K[...]` (a unique factorization domain),
/// into the primitive parts of `2 A x + B - S` and the cofactor. `S = (T + r U) / 2` with
/// `T = S + conj(S)`, `r U = S - conj(S)` rational: `T^2 = D + conj(D) + 2 M`,
/// `p U^2 = D + conj(D) - 2 M`, `M = S conj(S)` the square root of the norm of `D`. `None`
/// where no variable has degree two or the content is not a unit.
fn quadratic_over(g: &Poly, r: AtomId) -> Option<OverField> {
    let field = Field::of(&r);
    let x = g
        .atoms()
        .into_iter()
        .find(|&x| x != r && g.degree(x) == 2)?;
    if !field.content_is_unit(g, x) {
        return None;
    }
    let Some(f) = field.linear_factors(g, x).and_then(|mut fs| fs.next()) else {
        return Some(OverField::Irreducible);
    };
    let f = field.normalized(&f);
    let h = field.normalized(&field.div(g, &f)?);
    Some(OverField::Split(vec![f, h]))
}

/// The factor over `K = Q(r)` of `n` (rational, irreducible over `Q`, of degree two in some
/// variable) that divides `g`, if one of its two linear factors does.
fn quadratic_factor_dividing(n: &Poly, g: &Poly, r: AtomId) -> Option<Poly> {
    let field = Field::of(&r);
    let y = n.atoms().into_iter().find(|&y| n.degree(y) == 2)?;
    field
        .linear_factors(n, y)?
        .find(|f| field.div(g, f).is_some())
}

/// Where `g` has a repeated factor `d = gcd(g, dg/dx)` over `K` (the radicals' field): `g = d (g / d)`, each
/// factored over `K` in turn; `None` when `g` is square-free over `K`.
fn square_part(g: &Poly, x: AtomId, radicals: &[AtomId]) -> Option<OverField> {
    let field = Field::of_all(radicals)?;
    let d = field.gcd(g, &g.formal_derivative(x));
    if field.is_unit(&d) || limits::exhausted() {
        return None;
    }
    let rest = field.div(g, &d)?;
    Some(split_into(&[d, rest], radicals))
}

/// The factors over `K` (the radicals' field) of the product of `parts`, each factored in
/// turn (units dropped).
fn split_into(parts: &[Poly], radicals: &[AtomId]) -> OverField {
    let Some(field) = Field::of_all(radicals) else {
        return OverField::Unknown;
    };
    let mut pieces = Vec::new();
    for part in parts {
        if field.is_unit(part) {
            continue;
        }
        match over_radicals_within(part, radicals) {
            OverField::Irreducible => pieces.push(field.normalized(part)),
            OverField::Split(more) => pieces.extend(more),
            OverField::Unknown => return OverField::Unknown,
        }
    }
    OverField::Split(pieces)
}

/// Whether the images of the norm `A^2 - p B^2` of `g = A + r B` modulo the prime prove the
/// norm free of factors of positive degree in `x` (see
/// [`crate::cas::factoring::irreducible::proved_by_degree_patterns`]).
fn proved_by_norm_images(g: &Poly, x: AtomId, r: AtomId) -> bool {
    let Reduction::Radical(p) = r.reduction() else {
        return false;
    };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (m, q) in g.terms() {
        if m.degree(r) == 0 {
            a.push((m.clone(), q.clone()));
        } else {
            let rest = Mono(
                m.factors()
                    .iter()
                    .copied()
                    .filter(|(y, _)| *y != r)
                    .collect(),
            );
            b.push((rest, q.clone()));
        }
    }
    let (a, b) = (Poly::from_terms(a), Poly::from_terms(b));
    proved_by_degree_patterns(2 * g.degree(x) as usize, |value| {
        Some(norm_image(
            &image_mod(&a, x, value)?,
            &image_mod(&b, x, value)?,
            p,
        ))
    })
}

/// `h` as the factor among `candidates` it is associated to over `K = Q(r)` (the rational
/// grouping's form, so that what the field does not change prints as before), else in its
/// normal form.
pub(in crate::cas) fn associate(h: &Poly, candidates: &[(Poly, u32)], radicals: &[AtomId]) -> Poly {
    let Some(field) = Field::of_all(radicals) else {
        return h.clone();
    };
    candidates
        .iter()
        .find(|(f, _)| field.div(f, h).is_some_and(|u| field.is_unit(&u)))
        .map_or_else(|| field.normalized(h), |(f, _)| f.clone())
}

/// The factors with the unit of `K` (the radicals' field) that `p / product` leaves, where it
/// is irrational,
/// multiplied into a factor that divides once, or else a factor of its own; `None` when the
/// product does not divide `p`.
pub(in crate::cas) fn with_unit(
    p: &Poly,
    mut factors: Vec<(Poly, u32)>,
    radicals: &[AtomId],
) -> Option<Vec<(Poly, u32)>> {
    let field = Field::of_all(radicals)?;
    let mut product = Poly::one();
    for (f, e) in &factors {
        product = product.mul(&f.pow(*e).ok()?);
    }
    let unit = field.div(p, &product)?;
    if !field.is_unit(&unit) {
        return None;
    }
    if unit.is_constant() {
        return Some(factors);
    }
    match factors
        .iter_mut()
        .filter(|(_, e)| *e == 1)
        .max_by_key(|(f, _)| radicals.iter().map(|&r| f.degree(r)).sum::<u32>())
    {
        Some(slot) => slot.0 = primitive(&slot.0.mul(&unit)).1,
        // every factor repeats: the unit stays a factor of its own (`sqrt(3)`)
        None => factors.push((primitive(&unit).1, 1)),
    }
    Some(factors)
}

/// `g` with `x` replaced by `value` (Horner's rule, reduced).
fn substitute(g: &Poly, x: AtomId, value: &Poly) -> Poly {
    g.coefficients_in(x)
        .iter()
        .rev()
        .fold(Poly::zero(), |acc, c| acc.mul(value).add(c))
}

/// The irreducible factors over `Q` of a square-free `n`, each proved; `None` when `n` is not
/// square-free or a factor is out of reach.
fn factors_over_q(n: &Poly) -> Option<Vec<Poly>> {
    let free = factor_within(n).ok()?;
    if free.factors.iter().any(|(_, e)| *e > 1) {
        return None;
    }
    let mut out = Vec::new();
    let mut proved = true;
    for (f, _) in &free.factors {
        for g in split_by_support(f).ok()? {
            out.extend(irreducible_factors(g, &mut proved));
        }
    }
    (proved && !out.is_empty()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::core::atom::Atom;
    use crate::cas::core::symbol::Symbol;

    fn sym(name: &str) -> Poly {
        Poly::atom(AtomId::of(Atom::Sym(Symbol::constant(name))))
    }

    fn int(n: i64) -> Q {
        Q::from_integer(n.into())
    }

    fn split(g: &Poly, r: &Poly) -> Vec<Poly> {
        match over_radicals(g, &radicals_of(r)) {
            OverField::Split(pieces) => pieces,
            other => panic!("{g:?}: {other:?}"),
        }
    }

    #[test]
    fn the_conjugates_one_radical_at_a_time_are_every_other_conjugate() {
        let r = [2, 3, 5].map(|p| AtomId::of(Atom::Radical(p)));
        let x = sym("x");
        // x + 2 r2 - r3 r5 + 3 r2 r3 x + 1
        let d = x
            .add(&Poly::atom(r[0]).scale(&int(2)))
            .sub(&Poly::atom(r[1]).mul(&Poly::atom(r[2])))
            .add(
                &Poly::atom(r[0])
                    .mul(&Poly::atom(r[1]))
                    .mul(&x)
                    .scale(&int(3)),
            )
            .add(&Poly::one());
        let field = Field::of_all(&r).unwrap();
        let mut every = Poly::one();
        for signs in 1..8usize {
            let flipped = (0..3)
                .filter(|i| signs >> i & 1 == 1)
                .fold(d.clone(), |c, i| conjugate(&c, r[i]));
            every = every.mul(&flipped);
        }
        let product = field.conjugates(&d);
        assert_eq!(product, every);
        let norm = d.mul(&product);
        assert!(norm.atoms().iter().all(|a| !r.contains(a)), "{norm:?}");
        assert_eq!(norm.degree(x.atoms().into_iter().next().unwrap()), 8);
    }

    #[test]
    fn a_difference_of_squares_splits_over_the_radical() {
        let (x, y, r) = (sym("x"), sym("y"), Poly::atom(AtomId::of(Atom::Radical(3))));
        let g = x.mul(&x).sub(&y.mul(&y).scale(&int(3)));
        let pieces = split(&g, &r);
        assert_eq!(pieces.len(), 2);
        let product = pieces[0].mul(&pieces[1]);
        assert_eq!(product, g);
        // x^2 - 2 y^2 stays irreducible over Q(sqrt 3)
        let h = x.mul(&x).sub(&y.mul(&y).scale(&int(2)));
        assert!(matches!(
            over_radicals(&h, &radicals_of(&r)),
            OverField::Irreducible
        ));
    }

    #[test]
    fn a_factor_with_the_radical_splits_or_is_proved_by_its_norm() {
        let (x, y, r) = (sym("x"), sym("y"), Poly::atom(AtomId::of(Atom::Radical(3))));
        // x^2 + r x y + y^2: norm x^4 - x^2 y^2 + y^4, irreducible
        let g = x.mul(&x).add(&r.mul(&x).mul(&y)).add(&y.mul(&y));
        assert!(matches!(
            over_radicals(&g, &radicals_of(&r)),
            OverField::Irreducible
        ));
        // r t^2 - 2 t - r = -(t - r)(r t + 1): the half-angle image of sqrt(3) c + s
        let t = sym("t");
        let image = r.mul(&t).mul(&t).sub(&t.scale(&int(2))).sub(&r);
        let pieces = split(&image, &r);
        assert_eq!(pieces.len(), 2);
        for p in &pieces {
            assert_eq!(p.degree(t.atoms().into_iter().next().unwrap()), 1);
        }
        // two variables: (x + r y + 1)(x - r y + r), free-ring irreducible once reduced
        let f1 = x.add(&r.mul(&y)).add(&Poly::one());
        let f2 = x.sub(&r.mul(&y)).add(&r);
        let pieces = split(&f1.mul(&f2), &r);
        assert_eq!(pieces.len(), 2);
    }
}
