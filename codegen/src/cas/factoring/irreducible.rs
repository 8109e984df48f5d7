//! Irreducibility in the free ring: a factor split by its content in every variable, then
//! each part proved irreducible by the degrees of its modular images or factored completely.
//! The trigonometric factoring and the factoring over radical fields both prove their free
//! factors here.

use crate::cas::core::atom::AtomId;
use crate::cas::core::poly::Poly;
use crate::cas::factoring::content::primitive;
use crate::cas::factoring::factor::content_in;
use crate::cas::factoring::kronecker::{factor_complete, split_quadratic};
use crate::cas::factoring::modular::{factor_degrees, image_mod, MODULUS};
use crate::cas::{limits, CasError};

/// Points tried in the modular proof of irreducibility before the complete factoring is asked
/// instead (an irreducible factor is mostly proved at the first few; a reducible one never).
const IRREDUCIBILITY_ATTEMPTS: u64 = 8;

/// The highest degree the modular proof of irreducibility works in (its cost grows as the
/// cube, and is not counted in the work budget).
const MAX_PROOF_DEGREE: usize = 32;

/// Work the complete factoring of one factor may take (and never more than half of what is
/// left) before the factor is left whole, not proved.
const COMPLETE_WORK: u64 = 1_000_000;

/// Splits `f` into factors that each have content one in every variable (the gcd of their
/// coefficients as a polynomial in it).
pub(crate) fn split_by_support(f: &Poly) -> Result<Vec<Poly>, CasError> {
    let mut out = Vec::new();
    let mut todo = vec![primitive(f).1];
    while let Some(f) = todo.pop() {
        if limits::exhausted() {
            return Err(CasError::TooLarge("content splitting".into()));
        }
        let split = f.atoms().into_iter().find_map(|x| {
            let c = content_in(&f, x);
            (!c.is_constant()).then(|| f.div_exact(&c).map(|rest| (c, rest)))
        });
        match split {
            Some(Some((c, rest))) => {
                todo.push(primitive(&c).1);
                todo.push(primitive(&rest).1);
            }
            Some(None) => {
                return Err(CasError::Unsupported("content division failed".into()));
            }
            None => {
                if !f.is_constant() {
                    out.push(f);
                }
            }
        }
    }
    Ok(out)
}

/// The irreducible factors of `g` (content one in every variable): `g` itself when it is proved
/// irreducible, else its complete factorization; `g` with `proved` cleared when that is out of
/// reach.
pub(crate) fn irreducible_factors(g: Poly, proved: &mut bool) -> Vec<Poly> {
    if proved_irreducible(&g) {
        return vec![g];
    }
    match split_quadratic(&g) {
        Some(Some((f, h))) => return vec![f, h],
        Some(None) => return vec![g],
        None => {}
    }
    // within a budget of its own: out of it, `g` is left whole and not proved
    let work = COMPLETE_WORK.min(limits::remaining() / 2);
    match limits::with_work_limit(work, || Ok::<_, CasError>(factor_complete(&g))) {
        Ok(Some(fs)) => fs,
        _ => {
            *proved = false;
            vec![g]
        }
    }
}

/// Whether `g` (content one in every variable) is proved irreducible; see the module docs.
pub(crate) fn proved_irreducible(g: &Poly) -> bool {
    let atoms = g.atoms();
    let degrees: Vec<(u32, AtomId)> = atoms.iter().map(|&x| (g.degree(x), x)).collect();
    if degrees.iter().any(|&(d, _)| d == 1) {
        return true;
    }
    // one variable alone: its complete factorization is as cheap
    if degrees.len() < 2 {
        return false;
    }
    // the variables of lowest degree in turn (at most three: the proof is not counted in
    // the work budget): a proof in any one is a proof
    let mut order: Vec<(u32, AtomId)> = degrees
        .into_iter()
        .filter(|&(d, _)| d > 1 && d as usize <= MAX_PROOF_DEGREE)
        .collect();
    order.sort();
    order
        .into_iter()
        .take(3)
        .any(|(n, x)| proved_by_degree_patterns(n as usize, |value| image_mod(g, x, value)))
}

/// Whether the univariate images of a polynomial of degree `n` in some variable, `image_at`
/// points modulo the prime, prove it irreducible: at each point where the degree survives and
/// the image is square-free, the degrees of the image's factors are those of a split of the
/// image that a factorization of the polynomial would give; none admitting a factor of
/// degree `1..n` is a proof.
pub(crate) fn proved_by_degree_patterns(
    n: usize,
    image_at: impl Fn(&dyn Fn(AtomId) -> u64) -> Option<Vec<u64>>,
) -> bool {
    if n > 2 * MAX_PROOF_DEGREE {
        return false;
    }
    // possible[k]: a factor of degree k in `x` is not ruled out yet
    let mut possible = vec![true; n + 1];
    for attempt in 0..IRREDUCIBILITY_ATTEMPTS {
        let value = |y: AtomId| -> u64 {
            let h = (u64::from(y.slot_number()) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ (attempt.wrapping_mul(0xD1B5_4A32_D192_ED03) + 0x2545_F491);
            h % MODULUS
        };
        let Some(image) = image_at(&value) else {
            return false;
        };
        if image.len() != n + 1 {
            continue; // the leading coefficient vanished at this point
        }
        let Some(degrees) = factor_degrees(&image) else {
            continue;
        };
        let mut sums = vec![false; n + 1];
        sums[0] = true;
        for d in degrees {
            for k in (d..=n).rev() {
                sums[k] |= sums[k - d];
            }
        }
        for (p, s) in possible.iter_mut().zip(&sums) {
            *p &= *s;
        }
        if possible[1..n].iter().all(|p| !p) {
            return true;
        }
    }
    false
}
