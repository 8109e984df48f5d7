//! Sibling branches that mirror each other. Where a two-root step's equation lacks a term
//! (`b = 0`: the roots are `x` and `-x`; `c = 0`: `x` and `x + pi`; `a = 0`: `x` and
//! `pi - x`), its second root is the first with the sine and/or cosine negated. A later
//! one-root step whose equations, with those signs substituted, are its own equations with
//! the signs of `cos`/`sin` of its joint changed (each equation possibly negated) has its
//! value at the second root's nodes in closed form from the first's: the PUMA's wrist flip,
//! `q4 + pi, -q5, q6 + pi`, found rather than written. The driver then skips those nodes'
//! steps (a fifth of its work for a spherical wrist).

use super::{ArmStep, ArmStepKind};
use crate::cas::{AtomId, Poly, Symbol};

/// How a step's joint at the second root of an earlier two-root step follows from its value
/// at the first: `cos x' = cos * cos x`, `sin x' = sin * sin x`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepMirror {
    /// The two-root step (an index into the steps).
    pub of: usize,
    /// The sign of the cosine.
    pub cos: i8,
    /// The sign of the sine.
    pub sin: i8,
}

/// The signs relating a two-root step's second root to its first, from the term it lacks.
fn root_signs(step: &ArmStep) -> Option<(i8, i8)> {
    if step.kind != ArmStepKind::Trig {
        return None;
    }
    let c = &step.coefficients;
    if c[1].is_zero() {
        Some((1, -1))
    } else if c[2].is_zero() {
        Some((-1, -1))
    } else if c[0].is_zero() {
        Some((-1, 1))
    } else {
        None
    }
}

/// The sine and cosine atoms of a joint.
fn sin_cos_atoms(joint: &Symbol) -> Option<(AtomId, AtomId)> {
    let s = *Poly::sin_of(joint).atoms().iter().next()?;
    let c = *Poly::cos_of(joint).atoms().iter().next()?;
    Some((s, c))
}

/// `p` with the sine and cosine of each joint in `flips` multiplied by its signs.
fn flipped(p: &Poly, flips: &[(AtomId, AtomId, i8, i8)]) -> Poly {
    Poly::from_terms(p.terms().iter().map(|(mono, q)| {
        let negative = flips.iter().fold(false, |neg, &(s, c, cos, sin)| {
            let odd = |atom, sign: i8| sign < 0 && mono.degree(atom) % 2 == 1;
            neg ^ odd(s, sin) ^ odd(c, cos)
        });
        (mono.clone(), if negative { -q.clone() } else { q.clone() })
    }))
}

/// `p` times `sign`.
fn signed(p: &Poly, sign: i8) -> Poly {
    if sign < 0 {
        p.neg()
    } else {
        p.clone()
    }
}

/// The signs `(cos, sin)` such that the flipped equations `a' cos x + b' sin x + c' = 0` are
/// the equations in `cos * cos x`, `sin * sin x`, each up to its sign: exact polynomial
/// identities, so the mirrored root solves the flipped equations.
fn pair_signs(coefficients: &[Poly], flips: &[(AtomId, AtomId, i8, i8)]) -> Option<(i8, i8)> {
    let turned: Vec<Poly> = coefficients.iter().map(|p| flipped(p, flips)).collect();
    for (cos, sin) in [(1, 1), (1, -1), (-1, -1), (-1, 1)] {
        let holds = coefficients.chunks(3).zip(turned.chunks(3)).all(|(e, t)| {
            [1, -1].into_iter().any(|l: i8| {
                t[0] == signed(&e[0], l * cos)
                    && t[1] == signed(&e[1], l * sin)
                    && t[2] == signed(&e[2], l)
            })
        });
        if holds {
            return Some((cos, sin));
        }
    }
    None
}

/// Finds each one-root (pair) step's mirror, against the latest two-root step before it that
/// has one; the joints the step reads must be those solved before that step, its joint, and
/// the joints mirrored with it (any other joint is computed independently on each side).
pub(super) fn find_mirrors(steps: &mut [ArmStep]) {
    for m in 0..steps.len() {
        if steps[m].kind != ArmStepKind::Pair {
            continue;
        }
        let found = (0..m).rev().find_map(|k| {
            let (cos, sin) = root_signs(&steps[k])?;
            let mut flips = vec![(steps[k].joint.clone(), cos, sin)];
            for s in &steps[k + 1..m] {
                if let Some(mirror) = s.mirror.filter(|mm| mm.of == k) {
                    flips.push((s.joint.clone(), mirror.cos, mirror.sin));
                }
            }
            let independent = steps[k + 1..m]
                .iter()
                .map(|s| &s.joint)
                .filter(|j| flips.iter().all(|(f, _, _)| f != *j));
            let reads = |j: &Symbol| steps[m].coefficients.iter().any(|p| p.involves(j));
            if independent.clone().any(reads) {
                return None;
            }
            let atoms: Vec<(AtomId, AtomId, i8, i8)> = flips
                .iter()
                .map(|(j, cos, sin)| sin_cos_atoms(j).map(|(s, c)| (s, c, *cos, *sin)))
                .collect::<Option<_>>()?;
            let (cos, sin) = pair_signs(&steps[m].coefficients, &atoms)?;
            Some(StepMirror { of: k, cos, sin })
        });
        steps[m].mirror = found;
    }
}

/// The mirrored value's formula, for the documentation: `x`, `-x`, `x + pi`, `pi - x`.
pub fn describe(joint: &str, cos: i8, sin: i8) -> String {
    match (cos, sin) {
        (1, 1) => joint.to_string(),
        (1, _) => format!("-{joint}"),
        (_, 1) => format!("pi - {joint}"),
        _ => format!("{joint} + pi"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::Symbol;

    fn step(joint: &Symbol, kind: ArmStepKind, coefficients: Vec<Poly>) -> ArmStep {
        ArmStep {
            joint: joint.clone(),
            kind,
            coefficients,
            sources: Vec::new(),
            on_poses: None,
            length_scaled: false,
            mirror: None,
            used: Vec::new(),
        }
    }

    #[test]
    fn a_step_follows_a_root_only_where_its_flipped_equations_are_its_own() {
        let (x, y, z) = (
            Symbol::revolute("x"),
            Symbol::revolute("y"),
            Symbol::revolute("z"),
        );
        let (sx, cx) = (Poly::sin_of(&x), Poly::cos_of(&x));
        let r = Poly::sym(&Symbol::constant("r"));
        // `cos x = r`: roots `±x` (b = 0)
        let first = step(
            &x,
            ArmStepKind::Trig,
            vec![Poly::one(), Poly::zero(), r.neg()],
        );
        // `sin x cos y = r`, `sin x sin y = 1`: y + pi at -x
        let flips = step(
            &y,
            ArmStepKind::Pair,
            vec![
                sx.clone(),
                Poly::zero(),
                r.neg(),
                Poly::zero(),
                sx.clone(),
                Poly::int(-1),
            ],
        );
        // `cos z = sin x`, `sin z = cos x`: at -x, z's cosine flips and its sine does not
        let half_turn = step(
            &z,
            ArmStepKind::Pair,
            vec![
                Poly::one(),
                Poly::zero(),
                sx.neg(),
                Poly::zero(),
                Poly::one(),
                cx.neg(),
            ],
        );
        let mut steps = vec![first, flips, half_turn];
        find_mirrors(&mut steps);
        assert_eq!(
            steps[1].mirror,
            Some(StepMirror {
                of: 0,
                cos: -1,
                sin: -1
            })
        );
        assert_eq!(
            steps[2].mirror,
            Some(StepMirror {
                of: 0,
                cos: -1,
                sin: 1
            })
        );
        // a step reading a joint solved on each side independently follows nothing
        let w = Symbol::revolute("w");
        let middle = step(
            &w,
            ArmStepKind::Trig,
            vec![Poly::one(), Poly::one(), r.neg()],
        );
        let reads_w = step(
            &z,
            ArmStepKind::Pair,
            vec![
                sx.clone(),
                Poly::zero(),
                Poly::cos_of(&w),
                Poly::zero(),
                sx,
                Poly::int(-1),
            ],
        );
        let first = step(
            &x,
            ArmStepKind::Trig,
            vec![Poly::one(), Poly::zero(), r.neg()],
        );
        let mut steps = vec![first, middle, reads_w];
        find_mirrors(&mut steps);
        assert_eq!(steps[2].mirror, None);
        assert_eq!(describe("q4", -1, -1), "q4 + pi");
        assert_eq!(describe("q4", 1, -1), "-q4");
        assert_eq!(describe("q4", -1, 1), "pi - q4");
    }
}
