//! Several evaluations of one straight-line function at once: generated code written over
//! [`Lanes`] computes `L` independent inputs lane by lane, which the compiler turns into
//! packed instructions. The arm driver checks its solutions against the pose this way, four
//! at a time, where one at a time the check cost a third of the solve.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `L` values that every operation acts on lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        Lanes([x; L])
    }

    /// `f` of each lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Lanes(self.0.map(f))
    }

    /// `f` of each pair of lanes.
    #[inline(always)]
    pub fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Lanes(std::array::from_fn(|i| f(self.0[i], other.0[i])))
    }

    /// The sine and cosine of each lane (as [`crate::sin_cos`]).
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = crate::trig::sin_cos_lanes(self.0);
        (Lanes(s), Lanes(c))
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Lanes(std::array::from_fn(|i| self.0[i] $op other.0[i]))
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Lanes(self.0.map(|x| -x))
    }
}

/// A transform over lanes: the joints' lanes and their sines' and cosines' lanes
/// (`sc[j] = [sin, cos]`) give the first three rows of the end transform, row-major, a lane
/// per evaluation.
pub type TransformLanesFn<P, const J: usize> =
    fn(&[Lanes<4>; J], &[[Lanes<4>; 2]; J], &P) -> [Lanes<4>; 12];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lane_is_computed_alone() {
        let a = Lanes([1.0, 2.0, 3.0, 4.0]);
        let b = Lanes::splat(2.0);
        assert_eq!((a + b).0, [3.0, 4.0, 5.0, 6.0]);
        assert_eq!((a - b).0, [-1.0, 0.0, 1.0, 2.0]);
        assert_eq!((a * b).0, [2.0, 4.0, 6.0, 8.0]);
        assert_eq!((a / b).0, [0.5, 1.0, 1.5, 2.0]);
        assert_eq!((-a).0, [-1.0, -2.0, -3.0, -4.0]);
        assert_eq!(a.map(f64::sqrt).0[3], 2.0);
        assert_eq!(a.zip(b, f64::powf).0, [1.0, 4.0, 9.0, 16.0]);
        let (s, c) = a.sin_cos();
        for i in 0..4 {
            let (si, ci) = crate::sin_cos(a.0[i]);
            assert_eq!((s.0[i], c.0[i]), (si, ci));
        }
    }
}
