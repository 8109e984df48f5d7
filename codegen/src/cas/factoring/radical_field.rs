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
use crate::cas::factoring::factor::{factor_within, gcd, pseudo_remainder};
use crate::cas::factoring::heuristic_gcd::evaluate;
use crate::cas::factoring::irreducible::{
    irreducible_factors, proved_by_degree_patterns, split_by_support,
};
use crate::cas::factoring::kronecker::square_root;
use crate::cas::factoring::modular::{gcd_degree_mod, image_mod, norm_image, MODULUS};
use crate::cas::limits;
use crate::cas::CasError;
use num_bigint::BigInt;
use num_traits::Zero;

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

/// Points an evaluation gcd tries per variable beyond its degree bound, for unlucky ones.
const SPARE_POINTS: usize = 6;

/// `g` with the sign of the radical `r` flipped.
fn conjugate(g: &Poly, r: AtomId) -> Poly {
    Poly::from_terms(g.terms().iter().map(|(m, q)| {
        let q = if m.degree(r) % 2 == 1 {
            -q.clone()
        } else {
            q.clone()
        };
        (m.clone(), q)
    }))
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

/// Arithmetic in `K[x, ...]`, `K = Q(r_1, ..., r_k)`: polynomials reduced by `r_i^2 = p_i`.
/// `r` is the first radical: the square roots and norm images work with one radical only.
#[derive(Clone, Copy)]
struct Field<'a> {
    r: AtomId,
    all: &'a [AtomId],
}

impl<'a> Field<'a> {
    /// The field of one radical.
    fn of(r: &'a AtomId) -> Field<'a> {
        Field {
            r: *r,
            all: std::slice::from_ref(r),
        }
    }

    /// The field of several radicals (at least one).
    fn of_all(all: &'a [AtomId]) -> Option<Field<'a>> {
        Some(Field {
            r: *all.first()?,
            all,
        })
    }

    /// Whether `a` is a nonzero constant of the field.
    fn is_unit(&self, a: &Poly) -> bool {
        !a.is_zero() && a.atoms().iter().all(|x| self.all.contains(x))
    }

    /// The product of the conjugates of `d` other than `d` itself (every nonempty set of the
    /// radicals' signs flipped): `d` times it is the norm, free of the radicals. Taken one
    /// radical at a time: `n_0 = d`, `n_i = n_(i-1) conj_i(n_(i-1))` is free of the first `i`
    /// radicals, and the product of the `conj_i(n_(i-1))` runs over every nonempty set of
    /// flips once, so `k` radicals cost `2k` products instead of `2^k - 1` of full size.
    fn conjugates(&self, d: &Poly) -> Poly {
        let mut product = Poly::one();
        let mut norm = d.clone();
        for &r in self.all {
            let flipped = conjugate(&norm, r);
            product = product.mul(&flipped);
            norm = norm.mul(&flipped);
        }
        product
    }

    /// `a / d` over the field, if `d` divides `a`: long division by `d`'s leading term in the
    /// lexicographic order of the monomials without the radicals, whose coefficient is a
    /// constant of the field and so invertible (one divisor is a Groebner basis of the ideal it
    /// generates: the remainder is zero exactly when `d` divides `a`). Where another atom
    /// reduces (`s^2 -> 1 - c^2`) the monomials are not free: `a c / N(d)` with `c` the other
    /// conjugates of `d` and `N(d) = d c` free of the radicals, which costs `2k` products
    /// of growing size ([`Self::conjugates`]).
    fn div(&self, a: &Poly, d: &Poly) -> Option<Poly> {
        if !self.monomials_free(a) || !self.monomials_free(d) {
            let c = self.conjugates(d);
            return a.mul(&c).div_exact(&d.mul(&c));
        }
        let (lead, lc) = self.leading(d)?;
        let inverse = self.inverse(&lc)?;
        let mut rest = a.clone();
        let mut quotient = Poly::zero();
        let mut steps = 0usize;
        while let Some((m, c)) = self.leading(&rest) {
            let q = c.mul(&inverse).mul_mono(&m.div(&lead)?);
            steps += 1;
            if steps > limits::MAX_TERMS || !limits::spend((d.len() * q.len()) as u64) {
                return None;
            }
            rest = rest.sub(&d.mul(&q));
            quotient = quotient.add(&q);
        }
        Some(quotient)
    }

    /// Whether no atom of `p` but the radicals reduces, so that its monomials without the
    /// radicals are those of a free polynomial ring over the field.
    fn monomials_free(&self, p: &Poly) -> bool {
        p.atoms()
            .iter()
            .all(|x| self.all.contains(x) || matches!(x.reduction(), Reduction::None))
    }

    /// `1 / c` for a nonzero constant `c` of the field: its other conjugates over its norm.
    fn inverse(&self, c: &Poly) -> Option<Poly> {
        let conj = self.conjugates(c);
        let norm = c.mul(&conj).as_constant().filter(|q| !q.is_zero())?;
        Some(conj.scale(&norm.recip()))
    }

    /// The lexicographically greatest monomial of `p` without the radicals, with its
    /// coefficient (a constant of the field); `None` for zero.
    fn leading(&self, p: &Poly) -> Option<(Mono, Poly)> {
        let part = |m: &Mono, radical: bool| {
            Mono(
                m.factors()
                    .iter()
                    .copied()
                    .filter(|(x, _)| self.all.contains(x) == radical)
                    .collect(),
            )
        };
        let lead = p
            .terms()
            .iter()
            .map(|(m, _)| part(m, false))
            .max_by(|x, y| x.lex_cmp(y))?;
        let coefficient = Poly::from_terms(
            p.terms()
                .iter()
                .filter(|(m, _)| part(m, false) == lead)
                .map(|(m, q)| (part(m, true), q.clone())),
        );
        Some((lead, coefficient))
    }

    /// `a` times the unit that makes its leading coefficient (lexicographic, the radical
    /// aside) rational, primitive over `Q`, or that times `r` where its coefficients are
    /// smaller: one representative of its associates.
    fn normalized(&self, a: &Poly) -> Poly {
        let Some((_, lc)) = self.leading(a) else {
            return a.clone();
        };
        let rational_lead = primitive(&a.mul(&self.conjugates(&lc))).1;
        if self.all.len() > 1 {
            return rational_lead;
        }
        // `3 b - r c` is `r (r b - c)`: of it and its `r` multiple, the smaller coefficients
        let times_r = primitive(&rational_lead.mul(&Poly::atom(self.r))).1;
        let height = |p: &Poly| -> usize { p.terms().iter().map(|(_, q)| q.bits() as usize).sum() };
        if height(&times_r) < height(&rational_lead) {
            times_r
        } else {
            rational_lead
        }
    }

    /// The primitive parts of `2 A x + B - S` and `2 A x + B + S` (each made when asked for)
    /// for `g = A x^2 + B x + C` over the field, `S` the square root of the discriminant;
    /// `None` when it has none there.
    fn linear_factors(self, g: &Poly, x: AtomId) -> Option<impl Iterator<Item = Poly> + 'a> {
        let c = g.coefficients_in(x);
        let d = c[1]
            .mul(&c[1])
            .sub(&c[2].mul(&c[0]).scale(&Q::from_integer(4.into())));
        let s = self.square_root(&d)?;
        let two_a = c[2].scale(&Q::from_integer(2.into()));
        Some(
            [c[1].sub(&s), c[1].add(&s)].into_iter().map(move |b| {
                self.primitive_in(&Poly::from_coefficients(x, &[b, two_a.clone()]), x)
            }),
        )
    }

    /// The square root of `d` in `K[...]`, if it has one (see [`quadratic_over`]).
    fn square_root(&self, d: &Poly) -> Option<Poly> {
        let Reduction::Radical(p) = self.r.reduction() else {
            return None;
        };
        let conj = conjugate(d, self.r);
        let trace = d.add(&conj);
        let m = square_root(&d.mul(&conj))?;
        let half = Q::new(1.into(), 2.into());
        let root = Poly::atom(self.r);
        for sign in [1i64, -1] {
            let twice_m = m.scale(&Q::from_integer((2 * sign).into()));
            let Some(t) = square_root(&trace.add(&twice_m)) else {
                continue;
            };
            let Some(u) = square_root(&trace.sub(&twice_m).scale(&Q::new(1.into(), p.into())))
            else {
                continue;
            };
            for s in [t.add(&root.mul(&u)), t.sub(&root.mul(&u))] {
                let s = s.scale(&half);
                if s.mul(&s) == *d {
                    return Some(s);
                }
            }
        }
        None
    }

    /// The gcd over the field, up to a unit: primitive remainder sequences with contents over
    /// `K[other variables]`, as in the free ring.
    fn gcd(&self, a: &Poly, b: &Poly) -> Poly {
        if a.is_zero() {
            return b.clone();
        }
        if b.is_zero() {
            return a.clone();
        }
        if self.is_unit(a) || self.is_unit(b) || !limits::spend(1) {
            return Poly::one();
        }
        let vars = |p: &Poly| {
            let mut v = p.atoms();
            v.retain(|x| !self.all.contains(x));
            v
        };
        let (va, vb) = (vars(a), vars(b));
        if let Some(&y) = va.symmetric_difference(&vb).next() {
            return if a.degree(y) > 0 {
                self.gcd(&self.content(a, y), b)
            } else {
                self.gcd(a, &self.content(b, y))
            };
        }
        let Some(x) = va
            .iter()
            .copied()
            .min_by_key(|&x| (a.degree(x) + b.degree(x), x))
        else {
            return Poly::one();
        };
        let (ca, cb) = (self.content(a, x), self.content(b, x));
        let (Some(pa), Some(pb)) = (self.div(a, &ca), self.div(b, &cb)) else {
            return Poly::one();
        };
        let primitive_gcd = match self.gcd_by_values(&pa, &pb, x) {
            Some(g) => g,
            None if limits::exhausted() => return Poly::one(),
            None => self.prs(pa, pb, x),
        };
        self.gcd(&ca, &cb).mul(&primitive_gcd)
    }

    /// The gcd of `a` and `b`, primitive in `x`, by Brown's evaluation and interpolation over
    /// the field: each other variable in turn set to small integers, the gcds of the images in
    /// `x` alone by Euclid's algorithm (monic: the field inverts their leading coefficients),
    /// scaled to the gcd of the inputs' leading coefficients so that images at different
    /// points agree, and interpolated back. Remainder sequences over `K[y]` swell past any
    /// budget (a 19-term norm factor and a 12-term polynomial over `Q(sqrt 2, sqrt 3)` ran past
    /// forty million term products); the images are univariate. A candidate is the gcd when it
    /// divides both (its degree in `x` is then no more than the gcd's, and an image's is never
    /// less); `None` when it does not (an unlucky point), a leading coefficient vanishes at
    /// every point tried, or an atom other than the radicals reduces.
    fn gcd_by_values(&self, a: &Poly, b: &Poly, x: AtomId) -> Option<Poly> {
        if !self.monomials_free(a) || !self.monomials_free(b) {
            return None;
        }
        let lead = |p: &Poly| p.coefficients_in(x).pop().unwrap_or_else(Poly::zero);
        let gamma = self.gcd(&lead(a), &lead(b));
        let h = self.scaled_gcd(a, b, x, &gamma)?;
        let g = self.primitive_in(&h, x);
        (self.div(a, &g).is_some() && self.div(b, &g).is_some()).then_some(g)
    }

    /// A candidate for `gamma gcd(a, b) / lc(gcd(a, b))` (leading coefficient in `x` equal to
    /// `gamma`, a multiple of the gcd's), from images at points of the other variables.
    fn scaled_gcd(&self, a: &Poly, b: &Poly, x: AtomId, gamma: &Poly) -> Option<Poly> {
        let others = |p: &Poly| {
            let mut v = p.atoms();
            v.retain(|y| *y != x && !self.all.contains(y));
            v
        };
        let Some(&y) = others(a).union(&others(b)).last() else {
            return self.univariate_gcd(a, b, x).map(|g| g.mul(gamma));
        };
        let bound = (a.degree(y).min(b.degree(y)) + gamma.degree(y)) as usize;
        let (da, db) = (a.degree(x), b.degree(x));
        let mut degree = u32::MAX;
        let mut points: Vec<Q> = Vec::new();
        let mut interpolant = Poly::zero();
        for point in 1..=(bound + 1 + SPARE_POINTS) as i64 {
            if !limits::spend((a.len() + b.len()) as u64) {
                return None;
            }
            let point = BigInt::from(point);
            let at = |p: &Poly| evaluate(p, y, &point);
            let (av, bv, gv) = (at(a), at(b), at(gamma));
            if gv.is_zero() || av.degree(x) != da || bv.degree(x) != db {
                continue;
            }
            let image = self.scaled_gcd(&av, &bv, x, &gv)?;
            let d = image.degree(x);
            if d > degree {
                continue; // unlucky: the image's gcd is larger than the gcd's image
            }
            if d < degree {
                // every earlier point was unlucky
                degree = d;
                points.clear();
                interpolant = Poly::zero();
            }
            // Newton's step: add (image - H(v)) / prod(v - v_i) * prod(y - v_i)
            let v = Q::from_integer(point.clone());
            let mut basis = Poly::one();
            let mut scale = Q::from_integer(1.into());
            for u in &points {
                basis = basis.mul(&Poly::atom(y).sub(&Poly::constant(u.clone())));
                scale = &scale * &(&v - u);
            }
            let correction = image.sub(&at(&interpolant));
            interpolant = interpolant.add(&basis.mul(&correction).scale(&scale.recip()));
            points.push(v);
            if degree == 0 {
                return Some(gamma.clone());
            }
            if points.len() > bound {
                return Some(interpolant);
            }
        }
        None
    }

    /// The monic gcd of `a` and `b` in `x` alone over the field (Euclid's algorithm).
    fn univariate_gcd(&self, a: &Poly, b: &Poly, x: AtomId) -> Option<Poly> {
        // modulo primes first (no growth of coefficients), checked by division
        if let Some(g) = crate::cas::factoring::radical_gcd::monic_gcd(a, b, x, self.all) {
            if self.div(a, &g).is_some() && self.div(b, &g).is_some() {
                return Some(g);
            }
        }
        let (mut a, mut b) = (self.monic(a, x)?, self.monic(b, x)?);
        if a.degree(x) < b.degree(x) {
            std::mem::swap(&mut a, &mut b);
        }
        while !b.is_zero() {
            // a mod b, b monic
            let db = b.degree(x);
            let mut r = a;
            while !r.is_zero() && r.degree(x) >= db {
                let k = r.degree(x);
                let c = r.coefficients_in(x).pop()?;
                if !limits::spend((b.len() * c.len()) as u64 + 1) {
                    return None;
                }
                r = r.sub(&b.mul(&c).mul_mono(&Mono::atom(x, k - db)));
            }
            a = b;
            b = if r.is_zero() { r } else { self.monic(&r, x)? };
        }
        Some(a)
    }

    /// `p` divided by its leading coefficient in `x` (a constant of the field); `None` for
    /// zero.
    fn monic(&self, p: &Poly, x: AtomId) -> Option<Poly> {
        let lc = p.coefficients_in(x).pop()?;
        Some(p.mul(&self.inverse(&lc)?))
    }

    /// Whether the content of `p` in `x` is a unit: cheaply where the norms of two
    /// coefficients are coprime over `Q` (a common factor `c` over `K` would leave `N(c)` in
    /// both), else by the gcd over `K`.
    fn content_is_unit(&self, p: &Poly, x: AtomId) -> bool {
        let coefficients: Vec<Poly> = p
            .coefficients_in(x)
            .into_iter()
            .filter(|c| !c.is_zero())
            .collect();
        if coefficients.iter().any(|c| self.is_unit(c)) {
            return true;
        }
        // the two shortest coefficients' norms coprime, by their images modulo the prime
        let mut by_size: Vec<&Poly> = coefficients.iter().collect();
        by_size.sort_by_key(|c| c.len());
        if let ([a, b, ..], 1) = (by_size.as_slice(), self.all.len()) {
            if self.norms_coprime(a, b) {
                return true;
            }
        }
        let norms: Vec<Poly> = coefficients
            .iter()
            .map(|c| c.mul(&self.conjugates(c)))
            .collect();
        let mut common: Option<Poly> = None;
        for n in &norms {
            let next = match &common {
                None => n.clone(),
                Some(g) => match gcd(g, n) {
                    Ok(g) => g,
                    Err(_) => break,
                },
            };
            if next.is_constant() {
                return true;
            }
            common = Some(next);
        }
        self.is_unit(&self.content(p, x))
    }

    /// Whether `N(a)` and `N(b)` are proved coprime over `Q`: a common factor involves some
    /// variable `y` of both, and would then divide their univariate images in `y` (at a point
    /// modulo the prime where the leading coefficients survive); a constant gcd of those
    /// images, for every such `y`, rules that out. The images of a norm come from those of
    /// `A` and `B` in `A + r B`, with no symbolic norm.
    fn norms_coprime(&self, a: &Poly, b: &Poly) -> bool {
        let Reduction::Radical(p) = self.r.reduction() else {
            return false;
        };
        let parts = |f: &Poly| {
            let (mut even, mut odd) = (Vec::new(), Vec::new());
            for (m, q) in f.terms() {
                if m.degree(self.r) == 0 {
                    even.push((m.clone(), q.clone()));
                } else {
                    let rest = m.factors().iter().copied().filter(|(y, _)| *y != self.r);
                    odd.push((Mono(rest.collect()), q.clone()));
                }
            }
            (Poly::from_terms(even), Poly::from_terms(odd))
        };
        let (pa, pb) = (parts(a), parts(b));
        let shared: Vec<AtomId> = a
            .atoms()
            .intersection(&b.atoms())
            .copied()
            .filter(|&y| y != self.r)
            .collect();
        shared.iter().all(|&y| {
            (0..3u64).any(|attempt| {
                let value = |v: AtomId| -> u64 {
                    let h = (u64::from(v.slot_number()) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                        ^ (attempt.wrapping_mul(0xD1B5_4A32_D192_ED03) + 0x6A09_E667);
                    h % MODULUS
                };
                let image = |(even, odd): &(Poly, Poly), degree: u32| {
                    let n =
                        norm_image(&image_mod(even, y, &value)?, &image_mod(odd, y, &value)?, p);
                    (n.len() == 2 * degree as usize + 1).then_some(n)
                };
                match (image(&pa, a.degree(y)), image(&pb, b.degree(y))) {
                    (Some(na), Some(nb)) => gcd_degree_mod(na, nb) == 0,
                    _ => false,
                }
            })
        })
    }

    /// The gcd of the coefficients of `p` in `x`.
    fn content(&self, p: &Poly, x: AtomId) -> Poly {
        let mut g = Poly::zero();
        for c in p.coefficients_in(x).into_iter().filter(|c| !c.is_zero()) {
            g = self.gcd(&g, &c);
            if self.is_unit(&g) || limits::exhausted() {
                return Poly::one();
            }
        }
        g
    }

    /// `p` divided by its content in `x`, primitive over `Q`.
    fn primitive_in(&self, p: &Poly, x: AtomId) -> Poly {
        let c = self.content(p, x);
        primitive(&self.div(p, &c).unwrap_or_else(|| p.clone())).1
    }

    /// The gcd of two polynomials primitive in `x`.
    fn prs(&self, mut a: Poly, mut b: Poly, x: AtomId) -> Poly {
        if a.degree(x) < b.degree(x) {
            std::mem::swap(&mut a, &mut b);
        }
        loop {
            let r = pseudo_remainder(&a, &b, x, true);
            if r.is_zero() || limits::exhausted() {
                return self.primitive_in(&b, x);
            }
            if r.degree(x) == 0 {
                return Poly::one();
            }
            a = b;
            b = self.primitive_in(&r, x);
        }
    }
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
