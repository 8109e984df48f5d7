//! Arithmetic over the field the radicals generate, `K = Q(sqrt(p_1), ..., sqrt(p_k))`:
//! polynomials reduced by `r_i^2 = p_i`, their units, inverses and division, content and
//! gcds over `K` (by values and interpolation, modulo primes, Euclid where those fail).

use crate::cas::core::atom::{AtomId, Reduction};
use crate::cas::core::number::Q;
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::factoring::content::primitive;
use crate::cas::factoring::factor::{gcd, pseudo_remainder};
use crate::cas::factoring::heuristic_gcd::evaluate;
use crate::cas::factoring::kronecker::square_root;
use crate::cas::factoring::modular::{gcd_degree_mod, image_mod, norm_image, MODULUS};
use crate::cas::limits;
use num_bigint::BigInt;
use num_traits::Zero;

/// Points an evaluation gcd tries per variable beyond its degree bound, for unlucky ones.
const SPARE_POINTS: usize = 6;

/// Arithmetic in `K[x, ...]`, `K = Q(r_1, ..., r_k)`: polynomials reduced by `r_i^2 = p_i`.
/// `r` is the first radical: the square roots and norm images work with one radical only.
#[derive(Clone, Copy)]
pub(in crate::cas) struct Field<'a> {
    r: AtomId,
    all: &'a [AtomId],
}

impl<'a> Field<'a> {
    /// The field of one radical.
    pub(in crate::cas) fn of(r: &'a AtomId) -> Field<'a> {
        Field {
            r: *r,
            all: std::slice::from_ref(r),
        }
    }

    /// The field of several radicals (at least one).
    pub(in crate::cas) fn of_all(all: &'a [AtomId]) -> Option<Field<'a>> {
        Some(Field {
            r: *all.first()?,
            all,
        })
    }

    /// Whether `a` is a nonzero constant of the field.
    pub(in crate::cas) fn is_unit(&self, a: &Poly) -> bool {
        !a.is_zero() && a.atoms().iter().all(|x| self.all.contains(x))
    }

    /// The product of the conjugates of `d` other than `d` itself (every nonempty set of the
    /// radicals' signs flipped): `d` times it is the norm, free of the radicals. Taken one
    /// radical at a time: `n_0 = d`, `n_i = n_(i-1) conj_i(n_(i-1))` is free of the first `i`
    /// radicals, and the product of the `conj_i(n_(i-1))` runs over every nonempty set of
    /// flips once, so `k` radicals cost `2k` products instead of `2^k - 1` of full size.
    pub(in crate::cas) fn conjugates(&self, d: &Poly) -> Poly {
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
    pub(in crate::cas) fn div(&self, a: &Poly, d: &Poly) -> Option<Poly> {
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
    pub(in crate::cas) fn monomials_free(&self, p: &Poly) -> bool {
        p.atoms()
            .iter()
            .all(|x| self.all.contains(x) || matches!(x.reduction(), Reduction::None))
    }

    /// `1 / c` for a nonzero constant `c` of the field: its other conjugates over its norm.
    pub(in crate::cas) fn inverse(&self, c: &Poly) -> Option<Poly> {
        let conj = self.conjugates(c);
        let norm = c.mul(&conj).as_constant().filter(|q| !q.is_zero())?;
        Some(conj.scale(&norm.recip()))
    }

    /// The lexicographically greatest monomial of `p` without the radicals, with its
    /// coefficient (a constant of the field); `None` for zero.
    pub(in crate::cas) fn leading(&self, p: &Poly) -> Option<(Mono, Poly)> {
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
    pub(in crate::cas) fn normalized(&self, a: &Poly) -> Poly {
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
    pub(in crate::cas) fn linear_factors(
        self,
        g: &Poly,
        x: AtomId,
    ) -> Option<impl Iterator<Item = Poly> + 'a> {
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
    pub(in crate::cas) fn square_root(&self, d: &Poly) -> Option<Poly> {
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
    pub(in crate::cas) fn gcd(&self, a: &Poly, b: &Poly) -> Poly {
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
    pub(in crate::cas) fn gcd_by_values(&self, a: &Poly, b: &Poly, x: AtomId) -> Option<Poly> {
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
    pub(in crate::cas) fn scaled_gcd(
        &self,
        a: &Poly,
        b: &Poly,
        x: AtomId,
        gamma: &Poly,
    ) -> Option<Poly> {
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
    pub(in crate::cas) fn univariate_gcd(&self, a: &Poly, b: &Poly, x: AtomId) -> Option<Poly> {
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
    pub(in crate::cas) fn monic(&self, p: &Poly, x: AtomId) -> Option<Poly> {
        let lc = p.coefficients_in(x).pop()?;
        Some(p.mul(&self.inverse(&lc)?))
    }

    /// Whether the content of `p` in `x` is a unit: cheaply where the norms of two
    /// coefficients are coprime over `Q` (a common factor `c` over `K` would leave `N(c)` in
    /// both), else by the gcd over `K`.
    pub(in crate::cas) fn content_is_unit(&self, p: &Poly, x: AtomId) -> bool {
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
    pub(in crate::cas) fn norms_coprime(&self, a: &Poly, b: &Poly) -> bool {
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
    pub(in crate::cas) fn content(&self, p: &Poly, x: AtomId) -> Poly {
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
    pub(in crate::cas) fn primitive_in(&self, p: &Poly, x: AtomId) -> Poly {
        let c = self.content(p, x);
        primitive(&self.div(p, &c).unwrap_or_else(|| p.clone())).1
    }

    /// The gcd of two polynomials primitive in `x`.
    pub(in crate::cas) fn prs(&self, mut a: Poly, mut b: Poly, x: AtomId) -> Poly {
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

/// `g` with the sign of the radical `r` flipped.
pub(in crate::cas) fn conjugate(g: &Poly, r: AtomId) -> Poly {
    Poly::from_terms(g.terms().iter().map(|(m, q)| {
        let q = if m.degree(r) % 2 == 1 {
            -q.clone()
        } else {
            q.clone()
        };
        (m.clone(), q)
    }))
}
