//! From expressions to the canonical form, and the equality decision built on it.

use crate::cas::core::atom::{Atom, AtomId, OpaqueFn};
use crate::cas::core::expr::{Expr, Func, Node};
use crate::cas::core::number::{int, ratio, square_free_split, Q};
use crate::cas::core::poly::{Mono, Poly};
use crate::cas::core::symbol::{Symbol, SymbolKind};
use crate::cas::{limits, CasError};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{ToPrimitive, Zero};
use rustc_hash::FxHashMap;

/// The canonical form of `e`: expanded, trigonometric functions of sums expanded, exact values
/// at the supported multiples of `pi`, `s^2 -> 1 - c^2`, `r^2 -> p`.
///
/// Refused with [`CasError::TooLarge`] past [`crate::cas::limits::MAX_EXPRESSION_WORK`].
pub fn canonical(e: &Expr) -> Result<Poly, CasError> {
    crate::cas::limits::with_work_limit(crate::cas::limits::MAX_EXPRESSION_WORK, || {
        Canonicalizer::default().run(e)
    })
}

/// Decides `a == b` for the class described in the [module docs](crate::cas).
///
/// Returns `Ok(true)` whenever the canonical forms agree (a proof, whatever the atoms),
/// `Ok(false)` when they differ and contain no opaque atom, and
/// [`CasError::Undecidable`] when they differ only through opaque atoms.
pub fn equal(a: &Expr, b: &Expr) -> Result<bool, CasError> {
    // the answer holds no atom: the ones made on the way are released
    crate::cas::core::atom::released(|| {
        crate::cas::limits::with_work_limit(crate::cas::limits::MAX_EXPRESSION_WORK, || {
            equal_within(a, b)
        })
    })
}

fn equal_within(a: &Expr, b: &Expr) -> Result<bool, CasError> {
    let d = canonical(a)?.sub(&canonical(b)?);
    if d.is_zero() {
        Ok(true)
    } else if d.has_opaque() {
        Err(CasError::Undecidable(format!(
            "the difference {} contains opaque atoms",
            d.to_expr()
        )))
    } else {
        Ok(false)
    }
}

/// One traversal: the forms of the shared nodes met so far (an expression is a DAG).
#[derive(Default)]
struct Canonicalizer {
    memo: FxHashMap<Expr, Poly>,
}

impl Canonicalizer {
    fn run(&mut self, e: &Expr) -> Result<Poly, CasError> {
        // a leaf is made as quickly as it is looked up, so only shared inner nodes are kept
        let leaf = matches!(e.node(), Node::Num(_) | Node::Sym(_) | Node::Pi);
        let shared = !leaf && e.is_shared();
        if shared {
            if let Some(p) = self.memo.get(e) {
                return Ok(p.clone());
            }
        }
        let p = match e.node() {
            Node::Num(q) => Poly::constant(q.clone()),
            Node::Sym(s) => Poly::sym(s),
            Node::Pi => Poly::atom(AtomId::of(Atom::Pi)),
            Node::Add(ts) => {
                // the first term's form is the start, not a copy added to zero
                let mut acc: Option<Poly> = None;
                for t in ts {
                    let p = self.run(t)?;
                    acc = Some(match acc {
                        None => p,
                        Some(a) => a.add(&p),
                    });
                }
                acc.unwrap_or_else(Poly::zero)
            }
            Node::Mul(fs) => {
                // every factor is canonicalized, even after a zero one: `0 * (1/0)` is an
                // error, not 0
                let mut acc: Option<Poly> = None;
                for f in fs {
                    let g = self.run(f)?;
                    acc = Some(match acc {
                        None => g,
                        Some(a) if a.is_zero() => a,
                        Some(a) => a.try_mul(&g)?,
                    });
                }
                acc.unwrap_or_else(Poly::one)
            }
            Node::Pow(b, n) => {
                let base = self.run(b)?;
                let exp = u32::try_from(n.unsigned_abs())
                    .map_err(|_| CasError::TooLarge(format!("exponent {n} exceeds the limit")))?;
                if *n >= 0 {
                    base.pow(exp)?
                } else {
                    inverse(&base)?.pow(exp)?
                }
            }
            Node::Sin(a) => trig(&self.run(a)?)?.1,
            Node::Cos(a) => trig(&self.run(a)?)?.0,
            Node::Call(Func::Sqrt, args) if args.len() == 1 => sqrt(&self.run(&args[0])?)?,
            Node::Call(f, args) => {
                let args = args
                    .iter()
                    .map(|a| self.run(a))
                    .collect::<Result<Vec<_>, _>>()?;
                opaque(OpaqueFn::Call(*f), args)
            }
        };
        if shared {
            self.memo.insert(e.clone(), p.clone());
        }
        Ok(p)
    }
}

fn opaque(f: OpaqueFn, args: Vec<Poly>) -> Poly {
    Poly::atom(AtomId::of(Atom::Opaque(f, args)))
}

/// `1/p`: exact for a nonzero rational times radicals, an opaque atom otherwise.
fn inverse(p: &Poly) -> Result<Poly, CasError> {
    if p.is_zero() {
        return Err(CasError::DivisionByZero);
    }
    if let [(m, q)] = p.terms() {
        let mut scale = q.clone();
        let mut radicals_only = true;
        for &(a, e) in m.factors() {
            match *a.atom() {
                Atom::Radical(r) if e == 1 => scale *= int(r as i64),
                _ => radicals_only = false,
            }
        }
        if radicals_only {
            return Ok(Poly::term(m.clone(), scale.recip()));
        }
        // 1/(q/x) = x/q: the reciprocal atom exists only for a nonzero x
        if let [(a, 1)] = m.factors() {
            if let Atom::Opaque(OpaqueFn::Recip, args) = &*a.atom() {
                if let [x] = args.as_slice() {
                    return Ok(x.scale(&q.recip()));
                }
            }
        }
    }
    Ok(opaque(OpaqueFn::Recip, vec![p.clone()]))
}

/// `sqrt(p)`: prime radicals for a rational, an opaque atom otherwise.
fn sqrt(p: &Poly) -> Result<Poly, CasError> {
    let Some(q) = p.as_constant() else {
        return Ok(opaque(OpaqueFn::Call(Func::Sqrt), vec![p.clone()]));
    };
    if q.is_negative() {
        return Err(CasError::SqrtOfNegative(q.to_string()));
    }
    if q.is_zero() {
        return Ok(Poly::zero());
    }
    // sqrt(n/d) = sqrt(n*d)/d
    let nd: BigInt = q.numer() * q.denom();
    let Some((k, primes)) = square_free_split(&nd) else {
        return Err(CasError::TooLarge(format!(
            "sqrt({q}): radicands above {} are not reduced",
            limits::MAX_RADICAND
        )));
    };
    let mono = Mono({
        let mut v: crate::cas::core::poly::Factors = primes
            .into_iter()
            .map(|p| (AtomId::of(Atom::Radical(p)), 1))
            .collect();
        v.sort();
        v
    });
    Ok(Poly::term(mono, Q::new(k, q.denom().clone())))
}

/// `(cos a, sin a)` for a canonical argument `a`: `a = k1 x1 + ... + r pi + C` expands into
/// the sines and cosines of the symbols, the exact values at multiples of `pi/12`, and, for
/// the rest `C` that no joint enters (`3/10`, `pi/5`, `beta/2`), the atoms `cos C`, `sin C`
/// (related by `sin^2 = 1 - cos^2`, constant in time).
fn trig(a: &Poly) -> Result<(Poly, Poly), CasError> {
    let Some((angles, pi_multiple, rest)) = affine_angles(a) else {
        return Ok((
            opaque(OpaqueFn::Cos, vec![a.clone()]),
            opaque(OpaqueFn::Sin, vec![a.clone()]),
        ));
    };
    // one angle, once, and nothing else (a joint's `cos q`, the usual case): its own atoms
    if let ([(s, k @ (1 | -1))], true, true) = (&angles[..], pi_multiple.is_zero(), rest.is_zero())
    {
        let si = Poly::sin_of(s);
        return Ok((Poly::cos_of(s), if *k < 0 { si.neg() } else { si }));
    }
    let mut z = pi_values(&pi_multiple);
    for (s, k) in angles {
        let c = Poly::cos_of(&s);
        let si = if k < 0 {
            Poly::sin_of(&s).neg()
        } else {
            Poly::sin_of(&s)
        };
        for _ in 0..k.unsigned_abs() {
            z = complex_mul(&z, &(c.clone(), si.clone()));
        }
    }
    if !rest.is_zero() {
        // one atom pair per angle up to its sign: cos(-C) = cos C, sin(-C) = -sin C
        let (arg, sign) = if rest.leading_sign_positive() {
            (rest, false)
        } else {
            (rest.neg(), true)
        };
        let c = opaque(OpaqueFn::Cos, vec![arg.clone()]);
        let si = opaque(OpaqueFn::Sin, vec![arg]);
        z = complex_mul(&z, &(c, if sign { si.neg() } else { si }));
    }
    Ok(z)
}

fn complex_mul(x: &(Poly, Poly), y: &(Poly, Poly)) -> (Poly, Poly) {
    (
        x.0.mul(&y.0).sub(&x.1.mul(&y.1)),
        x.0.mul(&y.1).add(&x.1.mul(&y.0)),
    )
}

/// An angle split as `k1 x1 + ... + kn xn`, `r` of `r pi`, and the rest `C`.
type AngleParts = (Vec<(Symbol, i64)>, Q, Poly);

/// Splits `a = k1 x1 + ... + kn xn + r pi + C` with small integers `ki` and `C` free of
/// joints (and of the symbols taken as angles); `None` where a joint enters otherwise.
fn affine_angles(a: &Poly) -> Option<AngleParts> {
    let mut angles = Vec::new();
    let mut r = Q::zero();
    let mut rest = Vec::new();
    for (m, q) in a.terms() {
        let single = match m.factors() {
            [(atom, 1)] => Some(atom.atom()),
            _ => None,
        };
        match single.as_deref() {
            Some(Atom::Pi) => r += q,
            Some(Atom::Sym(s)) if q.is_integer() => {
                let k = q.to_integer().to_i64()?;
                if k.unsigned_abs() > u64::from(limits::MAX_ANGLE_MULTIPLE) {
                    return None;
                }
                angles.push((s.clone(), k));
            }
            _ => rest.push((m.clone(), q.clone())),
        }
    }
    let rest = Poly::from_terms(rest);
    let moves = |s: &Symbol| s.kind() != SymbolKind::Constant;
    if rest.atoms().iter().any(|atom| match &*atom.atom() {
        Atom::Sym(s) | Atom::Cos(s) | Atom::Sin(s) => moves(s),
        _ => atom.is_opaque() && rest_moves(*atom, &moves),
    }) {
        return None;
    }
    angles.sort();
    Some((angles, r, rest))
}

/// Whether an opaque atom's arguments involve a symbol that is not a constant.
fn rest_moves(atom: AtomId, moves: &dyn Fn(&Symbol) -> bool) -> bool {
    match &*atom.atom() {
        Atom::Opaque(_, args) => args.iter().any(|p| {
            p.atoms().iter().any(|a| match &*a.atom() {
                Atom::Sym(s) | Atom::Cos(s) | Atom::Sin(s) => moves(s),
                _ => rest_moves(*a, moves),
            })
        }),
        _ => false,
    }
}

/// `(cos r pi, sin r pi)`: exact when `12 r` is an integer that is a multiple of 2 or 3
/// (denominators 1, 2, 3, 4, 6), opaque atoms otherwise.
fn pi_values(r: &Q) -> (Poly, Poly) {
    let twelfths = r * int(12);
    if twelfths.is_integer() {
        let m = twelfths.to_integer().mod_floor(&BigInt::from(24));
        let m = m.to_i64().unwrap_or(0);
        if m % 2 == 0 || m % 3 == 0 {
            return (cos_twelfths(m), cos_twelfths((m - 6).rem_euclid(24)));
        }
    }
    // One atom pair per angle up to symmetry: r into [0, 2), then `2 - r` (cos even, sin
    // odd) and `1 - r` (cos odd, sin even) bring it into (0, 1/2), so that cos(-pi/5),
    // cos(9pi/5) and -cos(4pi/5) are one atom
    let (one, two) = (int(1), int(2));
    let mut r = r - &two * (r / &two).floor();
    let mut sin_sign = false;
    let mut cos_sign = false;
    if r > one {
        r = &two - &r;
        sin_sign = true;
    }
    if &r * &two > one {
        r = &one - &r;
        cos_sign = true;
    }
    let arg = Poly::term(Mono::atom(AtomId::of(Atom::Pi), 1), r);
    let (c, s) = (
        opaque(OpaqueFn::Cos, vec![arg.clone()]),
        opaque(OpaqueFn::Sin, vec![arg]),
    );
    (
        if cos_sign { c.neg() } else { c },
        if sin_sign { s.neg() } else { s },
    )
}

/// `cos(m pi / 12)` for `m` in `0..24` with `m` a multiple of 2 or 3.
fn cos_twelfths(m: i64) -> Poly {
    let (num, den, radical) = match m {
        0 => (1, 1, 1),
        2 | 22 => (1, 2, 3),
        3 | 21 => (1, 2, 2),
        4 | 20 => (1, 2, 1),
        6 | 18 => (0, 1, 1),
        8 | 16 => (-1, 2, 1),
        9 | 15 => (-1, 2, 2),
        10 | 14 => (-1, 2, 3),
        _ => (-1, 1, 1),
    };
    let c = Poly::constant(ratio(num, den));
    if radical == 1 {
        c
    } else {
        c.mul(&Poly::atom(AtomId::of(Atom::Radical(radical))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pi_table_matches_f64() {
        for m in 0..24 {
            if m % 2 == 0 || m % 3 == 0 {
                let c = cos_twelfths(m).eval(&|_| None).unwrap();
                let x = (m as f64) * std::f64::consts::PI / 12.0;
                assert!((c - x.cos()).abs() < 1e-15, "m = {m}");
            }
        }
    }
}
