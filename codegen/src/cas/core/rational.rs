//! The exact rational of the algebra: machine words while they suffice, big integers past.
//!
//! Nearly every coefficient of a kinematic expansion is a small integer or has a small
//! denominator. `BigRational` keeps each part on the heap (two allocations a coefficient), so
//! copying a polynomial was mostly `malloc`. Here a value whose numerator and denominator fit
//! in an `i64` is stored inline, and only a larger one is boxed.
//!
//! The representation is canonical: a value is `Small` exactly when its reduced parts fit,
//! so equality and hashing compare representations.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::num::NonZeroI64;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// An exact rational number.
#[derive(Clone, PartialEq, Eq)]
pub struct Q(Repr);

#[derive(Clone, PartialEq, Eq)]
enum Repr {
    /// `n / d` in lowest terms with `d > 0`. The denominator is never zero, which leaves
    /// `Big` room in its place: a coefficient is two words rather than three, and a term
    /// of a polynomial a sixth smaller.
    Small(i64, NonZeroI64),
    /// A value whose reduced parts do not both fit in an `i64`.
    Big(Box<BigRational>),
}

/// The denominator of an integer.
const ONE: NonZeroI64 = match NonZeroI64::new(1) {
    Some(one) => one,
    None => NonZeroI64::MAX,
};

/// `n / d` in lowest terms with `d > 0` (every caller's `d` is a positive denominator).
#[inline]
fn small(n: i64, d: i64) -> Repr {
    match NonZeroI64::new(d) {
        Some(d) => Repr::Small(n, d),
        None => Repr::Big(Box::new(BigRational::new_raw(
            BigInt::from(n),
            BigInt::from(d),
        ))),
    }
}

/// `gcd(|a|, |b|)` of two `i64`s (Stein's binary gcd, no division).
#[inline]
fn gcd_i64(a: i64, b: i64) -> u64 {
    a.unsigned_abs().gcd(&b.unsigned_abs())
}

impl Q {
    /// `n / d` already in lowest terms with `d > 0`, as small or big.
    #[inline]
    fn from_reduced_i128(n: i128, d: i128) -> Q {
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Q(small(n, d)),
            _ => Q(Repr::Big(Box::new(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            )))),
        }
    }

    /// `n / d` with `d != 0`, reduced.
    #[inline]
    fn from_i128(n: i128, d: i128) -> Q {
        // the callers' values come from products of `i64`s, so they stay above `i128::MIN`
        // and negate safely
        let g = n.unsigned_abs().gcd(&d.unsigned_abs()) as i128;
        let (n, d) = (n / g, d / g);
        if d < 0 {
            Q::from_reduced_i128(-n, -d)
        } else {
            Q::from_reduced_i128(n, d)
        }
    }

    /// A reduced big rational, stored small when it fits.
    fn from_big(r: BigRational) -> Q {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) => Q(small(n, d)),
            _ => Q(Repr::Big(Box::new(r))),
        }
    }

    /// The big rational of the same value (for the rare paths past machine words).
    pub fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(d.get())),
            Repr::Big(r) => (**r).clone(),
        }
    }

    /// `(numerator, denominator)` when both fit in an `i64` (the denominator positive).
    #[inline]
    pub fn small_parts(&self) -> Option<(i64, i64)> {
        match self.0 {
            Repr::Small(n, d) => Some((n, d.get())),
            Repr::Big(_) => None,
        }
    }

    /// `n / d`, reduced. Panics when `d` is zero, as division by zero does.
    pub fn new(n: BigInt, d: BigInt) -> Q {
        if let (Some(n), Some(d)) = (n.to_i64(), d.to_i64()) {
            assert!(d != 0, "denominator == 0");
            return Q::from_i128(n as i128, d as i128);
        }
        Q::from_big(BigRational::new(n, d))
    }

    /// `n / d` with the caller's word that it is in lowest terms and `d > 0`.
    pub fn new_raw(n: BigInt, d: BigInt) -> Q {
        Q::from_big(BigRational::new_raw(n, d))
    }

    /// The integer `n`.
    pub fn from_integer(n: BigInt) -> Q {
        match n.to_i64() {
            Some(n) => Q(Repr::Small(n, ONE)),
            None => Q(Repr::Big(Box::new(BigRational::from_integer(n)))),
        }
    }

    /// The integer `n`.
    #[inline]
    pub fn from_i64(n: i64) -> Q {
        Q(Repr::Small(n, ONE))
    }

    /// The numerator of the reduced form (its sign is the value's).
    pub fn numer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(n, _) => BigInt::from(*n),
            Repr::Big(r) => r.numer().clone(),
        }
    }

    /// The denominator of the reduced form, positive.
    pub fn denom(&self) -> BigInt {
        match &self.0 {
            Repr::Small(_, d) => BigInt::from(d.get()),
            Repr::Big(r) => r.denom().clone(),
        }
    }

    /// The size in bits of the numerator's magnitude plus the denominator's.
    pub fn bits(&self) -> u64 {
        match &self.0 {
            Repr::Small(n, d) => {
                u64::from(64 - n.unsigned_abs().leading_zeros())
                    + u64::from(64 - d.get().unsigned_abs().leading_zeros())
            }
            Repr::Big(r) => r.numer().bits() + r.denom().bits(),
        }
    }

    /// `gcd(numerators) / lcm(denominators)` of two nonzero rationals: the largest rational
    /// both are integer multiples of.
    pub(crate) fn gcd_nonzero(&self, other: &Q) -> Q {
        if let (Repr::Small(n1, d1), Repr::Small(n2, d2)) = (&self.0, &other.0) {
            let g = gcd_i64(*n1, *n2) as i128;
            let (d1, d2) = (d1.get(), d2.get());
            let l = d1 as i128 / gcd_i64(d1, d2) as i128 * d2 as i128;
            // gcd(g, l) = 1 as g divides coprime-to-their-denominators numerators
            return Q::from_reduced_i128(g, l);
        }
        Q::new(
            self.numer().gcd(&other.numer()),
            self.denom().lcm(&other.denom()),
        )
    }

    /// Whether the denominator is one.
    #[inline]
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small(_, d) => d.get() == 1,
            Repr::Big(r) => r.is_integer(),
        }
    }

    /// `1 / self`. Panics on zero, as division by zero does.
    pub fn recip(&self) -> Q {
        match self.0 {
            Repr::Small(n, d) => {
                assert!(n != 0, "denominator == 0");
                Q::from_i128(d.get() as i128, n as i128)
            }
            Repr::Big(ref r) => Q::from_big(r.recip()),
        }
    }

    /// `|self|`.
    pub fn abs(&self) -> Q {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }

    /// Whether `self < 0`.
    #[inline]
    pub fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small(n, _) => *n < 0,
            Repr::Big(r) => r.is_negative(),
        }
    }

    /// Whether `self > 0`.
    #[inline]
    pub fn is_positive(&self) -> bool {
        match &self.0 {
            Repr::Small(n, _) => *n > 0,
            Repr::Big(r) => r.is_positive(),
        }
    }

    /// `-1`, `0` or `1`.
    pub fn signum(&self) -> Q {
        Q::from_i64(match self.cmp(&Q::zero()) {
            Ordering::Less => -1,
            Ordering::Equal => 0,
            Ordering::Greater => 1,
        })
    }

    /// The integer part, rounded toward zero.
    pub fn to_integer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(n, d) => BigInt::from(n / d.get()),
            Repr::Big(r) => r.to_integer(),
        }
    }

    /// The nearest integer, halves away from zero.
    pub fn round(&self) -> Q {
        Q::from_big(self.to_big().round())
    }

    /// The largest integer not above `self`.
    pub fn floor(&self) -> Q {
        match self.0 {
            Repr::Small(n, d) => Q::from_i64(n.div_euclid(d.get())),
            Repr::Big(ref r) => Q::from_big(r.floor()),
        }
    }

    /// The nearest `f64`, when there is one.
    pub fn to_f64(&self) -> Option<f64> {
        const EXACT: u64 = 1 << 53;
        match self.0 {
            // both parts exact in f64, so one division rounds correctly
            Repr::Small(n, d) if n.unsigned_abs() <= EXACT && d.get().unsigned_abs() <= EXACT => {
                Some(n as f64 / d.get() as f64)
            }
            _ => self.to_big().to_f64(),
        }
    }

    /// Hashes `|self|`: a value and its negation hash alike, whichever representation each
    /// has (`i64::MIN`'s negation is boxed, and hashes as the words its small twin does).
    pub fn hash_magnitude<H: Hasher>(&self, state: &mut H) {
        match &self.0 {
            Repr::Small(n, d) => {
                state.write_u64(n.unsigned_abs());
                state.write_u64(d.get() as u64);
            }
            Repr::Big(r) => match (r.numer().magnitude().to_u64(), r.denom().to_u64()) {
                (Some(n), Some(d)) => {
                    state.write_u64(n);
                    state.write_u64(d);
                }
                _ => {
                    r.numer().magnitude().hash(state);
                    r.denom().hash(state);
                }
            },
        }
    }

    /// The value as an `i64`, when it is an integer that fits.
    pub fn to_i64(&self) -> Option<i64> {
        match self.0 {
            Repr::Small(n, d) if d.get() == 1 => Some(n),
            _ => None,
        }
    }
}

impl Hash for Q {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // the representation is canonical; a big value hashes its parts (not `Ratio`'s own
        // hash, which recurses once per partial quotient of the continued fraction)
        match &self.0 {
            Repr::Small(n, d) => {
                state.write_i64(*n);
                state.write_i64(d.get());
            }
            Repr::Big(r) => {
                r.numer().hash(state);
                r.denom().hash(state);
            }
        }
    }
}

impl PartialOrd for Q {
    fn partial_cmp(&self, other: &Q) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Q {
    fn cmp(&self, other: &Q) -> Ordering {
        match (&self.0, &other.0) {
            (Repr::Small(n1, d1), Repr::Small(n2, d2)) => {
                (*n1 as i128 * d2.get() as i128).cmp(&(*n2 as i128 * d1.get() as i128))
            }
            _ => self.to_big().cmp(&other.to_big()),
        }
    }
}

impl fmt::Display for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small(n, d) if d.get() == 1 => write!(f, "{n}"),
            Repr::Small(n, d) => write!(f, "{n}/{d}"),
            Repr::Big(r) => write!(f, "{r}"),
        }
    }
}

impl fmt::Debug for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl From<i64> for Q {
    fn from(n: i64) -> Q {
        Q::from_i64(n)
    }
}

impl From<BigInt> for Q {
    fn from(n: BigInt) -> Q {
        Q::from_integer(n)
    }
}

impl From<BigRational> for Q {
    fn from(r: BigRational) -> Q {
        Q::from_big(r)
    }
}

fn add_q(a: &Q, b: &Q) -> Q {
    match (&a.0, &b.0) {
        (Repr::Small(n1, d1), Repr::Small(n2, d2)) if d1.get() == 1 && d2.get() == 1 => {
            let n = *n1 as i128 + *n2 as i128;
            Q::from_reduced_i128(n, 1)
        }
        (Repr::Small(n1, d1), Repr::Small(n2, d2)) if d1 == d2 => {
            // one denominator: the sum's gcd is with it alone, in machine words when it fits
            let n = *n1 as i128 + *n2 as i128;
            match i64::try_from(n) {
                Ok(n) => {
                    let g = gcd_i64(n, d1.get()) as i64;
                    Q(small(n / g, d1.get() / g))
                }
                Err(_) => Q::from_i128(n, d1.get() as i128),
            }
        }
        (Repr::Small(n1, d1), Repr::Small(n2, d2)) => {
            let (n1, d1, n2, d2) = (*n1 as i128, d1.get() as i128, *n2 as i128, d2.get() as i128);
            // each product is below 2^126 in magnitude, so the sum stays within i128
            Q::from_i128(n1 * d2 + n2 * d1, d1 * d2)
        }
        _ => Q::from_big(a.to_big() + b.to_big()),
    }
}

fn mul_q(a: &Q, b: &Q) -> Q {
    match (&a.0, &b.0) {
        (Repr::Small(n1, d1), Repr::Small(n2, d2)) if d1.get() == 1 && d2.get() == 1 => {
            Q::from_reduced_i128(*n1 as i128 * *n2 as i128, 1)
        }
        (Repr::Small(n1, d1), Repr::Small(n2, d2)) => {
            let (d1, d2) = (d1.get(), d2.get());
            // cross-cancel, so the product is in lowest terms; each gcd divides a positive
            // denominator, so it fits an `i64` and the quotients are machine divisions
            let g1 = gcd_i64(*n1, d2).max(1) as i64;
            let g2 = gcd_i64(*n2, d1).max(1) as i64;
            let n = (n1 / g1) as i128 * (n2 / g2) as i128;
            let d = (d1 / g2) as i128 * (d2 / g1) as i128;
            Q::from_reduced_i128(n, d)
        }
        _ => Q::from_big(a.to_big() * b.to_big()),
    }
}

fn neg_q(a: &Q) -> Q {
    match a.0 {
        Repr::Small(n, d) => Q::from_reduced_i128(-(n as i128), d.get() as i128),
        Repr::Big(ref r) => Q::from_big(-(**r).clone()),
    }
}

fn div_q(a: &Q, b: &Q) -> Q {
    mul_q(a, &b.recip())
}

fn sub_q(a: &Q, b: &Q) -> Q {
    add_q(a, &neg_q(b))
}

/// The four forms of a binary operator, and its assigning form, by one function of refs.
macro_rules! binary {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident, $f:ident) => {
        impl $Op<&Q> for &Q {
            type Output = Q;
            #[inline]
            fn $op(self, b: &Q) -> Q {
                $f(self, b)
            }
        }
        impl $Op<Q> for &Q {
            type Output = Q;
            #[inline]
            fn $op(self, b: Q) -> Q {
                $f(self, &b)
            }
        }
        impl $Op<&Q> for Q {
            type Output = Q;
            #[inline]
            fn $op(self, b: &Q) -> Q {
                $f(&self, b)
            }
        }
        impl $Op<Q> for Q {
            type Output = Q;
            #[inline]
            fn $op(self, b: Q) -> Q {
                $f(&self, &b)
            }
        }
        impl $OpAssign<&Q> for Q {
            #[inline]
            fn $op_assign(&mut self, b: &Q) {
                *self = $f(self, b);
            }
        }
        impl $OpAssign<Q> for Q {
            #[inline]
            fn $op_assign(&mut self, b: Q) {
                *self = $f(self, &b);
            }
        }
    };
}

binary!(Add, add, AddAssign, add_assign, add_q);
binary!(Sub, sub, SubAssign, sub_assign, sub_q);
binary!(Mul, mul, MulAssign, mul_assign, mul_q);
binary!(Div, div, DivAssign, div_assign, div_q);

impl Neg for Q {
    type Output = Q;
    #[inline]
    fn neg(self) -> Q {
        neg_q(&self)
    }
}

impl Neg for &Q {
    type Output = Q;
    #[inline]
    fn neg(self) -> Q {
        neg_q(self)
    }
}

impl Zero for Q {
    fn zero() -> Q {
        Q(Repr::Small(0, ONE))
    }
    fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small(0, _))
    }
}

impl Default for Q {
    fn default() -> Q {
        Q::zero()
    }
}

impl One for Q {
    fn one() -> Q {
        Q(Repr::Small(1, ONE))
    }
    fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small(1, d) if d.get() == 1)
    }
}

impl std::iter::Sum for Q {
    fn sum<I: Iterator<Item = Q>>(iter: I) -> Q {
        iter.fold(Q::zero(), |acc, x| acc + x)
    }
}

impl<'a> std::iter::Sum<&'a Q> for Q {
    fn sum<I: Iterator<Item = &'a Q>>(iter: I) -> Q {
        iter.fold(Q::zero(), |acc, x| acc + x)
    }
}

impl std::iter::Product for Q {
    fn product<I: Iterator<Item = Q>>(iter: I) -> Q {
        iter.fold(Q::one(), |acc, x| acc * x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn big(n: i128, d: i128) -> BigRational {
        BigRational::new(BigInt::from(n), BigInt::from(d))
    }

    /// Every operation agrees with `BigRational`'s, at and past the edges of `i64`, and the
    /// representation stays canonical (small exactly when the reduced parts fit).
    #[test]
    fn arithmetic_matches_big_rationals_at_the_word_edges() {
        let m = i64::MAX as i128;
        let values = [
            (0, 1),
            (1, 1),
            (-7, 1),
            (1, 2),
            (-3, 10),
            (2159, 5000),
            (m, 3),
            (-m - 1, 5),
            (-m - 1, 1),
            (m, 1),
            (1, m),
            (-5, m - 1),
            (m + 1, 1),
            (-m - 2, 7),
            (5, 3 * m),
            (m * 3, m - 2),
        ];
        let qs: Vec<(Q, BigRational)> = values
            .iter()
            .map(|&(n, d)| (Q::from(big(n, d)), big(n, d)))
            .collect();
        let canonical = |q: &Q, r: &BigRational| {
            assert_eq!(q.to_big(), *r);
            let fits = r.numer().to_i64().is_some() && r.denom().to_i64().is_some();
            assert_eq!(q.small_parts().is_some(), fits, "{r}");
        };
        for (a, ra) in &qs {
            canonical(a, ra);
            canonical(&-a, &-ra);
            canonical(&a.abs(), &ra.abs());
            assert_eq!(a.to_string(), ra.to_string());
            assert_eq!(a.to_f64(), ra.to_f64());
            assert_eq!(a.floor().to_big(), ra.floor());
            assert_eq!(a.to_integer(), ra.to_integer());
            assert_eq!(a.bits(), ra.numer().bits() + ra.denom().bits());
            let hash = |q: &Q| {
                let mut h = std::collections::hash_map::DefaultHasher::new();
                q.hash_magnitude(&mut h);
                h.finish()
            };
            assert_eq!(hash(a), hash(&-a), "{ra}");
            if !ra.is_zero() {
                canonical(&a.recip(), &ra.recip());
            }
            for (b, rb) in &qs {
                canonical(&(a + b), &(ra + rb));
                canonical(&(a - b), &(ra - rb));
                canonical(&(a * b), &(ra * rb));
                if !rb.is_zero() {
                    canonical(&(a / b), &(ra / rb));
                }
                assert_eq!(a.cmp(b), ra.cmp(rb), "{ra} <=> {rb}");
                assert_eq!(a == b, ra == rb);
                if !ra.is_zero() && !rb.is_zero() {
                    let g =
                        BigRational::new(ra.numer().gcd(rb.numer()), ra.denom().lcm(rb.denom()));
                    canonical(&a.gcd_nonzero(b), &g);
                }
            }
        }
    }
}
