//! Every real root of a polynomial, each isolated between the critical points around it and
//! certified by a sign change that rounding cannot explain.
//!
//! Between two consecutive real roots of `p'` the polynomial is monotone, so it has at most
//! one root there, and exactly one where its values at the ends have opposite signs. The roots
//! of `p'` come the same way from those of `p''`, down to a linear derivative. Each root is
//! then found in its bracket by Newton's method kept inside the bracket (bisection where a
//! step would leave it). A root is **certified** where the values at its bracket's ends exceed
//! Horner's rounding bound (`gamma(2n) sum |c_i| |x|^i`) with opposite signs: the polynomial
//! with these `f64` coefficients has a root there. Where `|p|` at a critical point is within
//! that bound and no root was found beside it, the polynomial touches zero there: a
//! **multiple** root as far as `f64` can tell (two assembly modes meeting).

/// How a root was established.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootKind {
    /// A certified sign change brackets it: a simple root.
    Simple,
    /// A sign change within rounding: a root, but possibly one of a close pair.
    Uncertain,
    /// `|p|` vanishes to rounding at a critical point without a sign change: a double root (or
    /// one of even multiplicity), or two roots too close to separate in `f64`.
    Multiple,
}

/// The real roots found, in increasing order: the first `count` entries.
#[derive(Clone, Copy, Debug)]
pub struct RealRoots<const N: usize> {
    /// The roots.
    pub roots: [f64; N],
    /// How each was established.
    pub kinds: [RootKind; N],
    /// How many there are.
    pub count: usize,
}

impl<const N: usize> RealRoots<N> {
    /// The roots with their kinds.
    pub fn iter(&self) -> impl Iterator<Item = (f64, RootKind)> + '_ {
        self.roots[..self.count]
            .iter()
            .copied()
            .zip(self.kinds[..self.count].iter().copied())
    }
}

/// The unit roundoff of `f64`.
const UNIT: f64 = f64::EPSILON / 2.0;

/// `p(x)` and Horner's rounding bound for it, for ascending coefficients `c[..=d]`.
fn eval_with_bound(c: &[f64], d: usize, x: f64) -> (f64, f64) {
    let (mut v, mut abs) = (c[d], c[d].abs());
    let ax = x.abs();
    for k in (0..d).rev() {
        v = v * x + c[k];
        abs = abs * ax + c[k].abs();
    }
    let n = (2 * d + 1) as f64 * UNIT;
    (v, abs * n / (1.0 - n))
}

/// `p(x)` and `p'(x)` for `p = c[..=d]` and its derivative's coefficients `dc`, in one
/// pass: the same Horner sums as evaluating each alone.
#[inline]
fn eval_with_slope(c: &[f64], dc: &[f64], d: usize, x: f64) -> (f64, f64) {
    let (mut v, mut s) = (c[d], if d > 0 { dc[d - 1] } else { 0.0 });
    for k in (0..d).rev() {
        v = v * x + c[k];
        if k > 0 {
            s = s * x + dc[k - 1];
        }
    }
    (v, s)
}

/// The root of `c[..=d]` in `[lo, hi]`, where `f(lo)` and `f(hi)` have opposite signs, to
/// `tolerance` relative, by Newton's method kept in the bracket (bisection where a step would
/// leave it), from the end where `|f|` is smaller; `dc` holds the derivative's coefficients.
fn bracketed(
    c: &[f64],
    dc: &[f64],
    d: usize,
    (mut lo, mut hi): (f64, f64),
    (f_lo, f_hi): (f64, f64),
    tolerance: f64,
) -> f64 {
    let rising = f_lo < 0.0;
    // each end is a critical point of the polynomial (or the bound), where Newton's step is
    // useless; the quadratic through it, `f + f'' (x - e)^2 / 2`, says where the root is
    let second = |x: f64| {
        let mut v = 0.0;
        for k in (2..=d).rev() {
            v = v * x + c[k] * (k * (k - 1)) as f64;
        }
        v
    };
    let from = |e: f64, fe: f64, toward: f64| {
        let step = (-2.0 * fe / second(e)).sqrt();
        let x = e + toward * step;
        (x > lo && x < hi).then_some(x)
    };
    let guess = if f_lo.abs() < f_hi.abs() {
        from(lo, f_lo, 1.0).or_else(|| from(hi, f_hi, -1.0))
    } else {
        from(hi, f_hi, -1.0).or_else(|| from(lo, f_lo, 1.0))
    };
    let mut x = guess.unwrap_or(0.5 * (lo + hi));
    let (mut fx, mut slope) = eval_with_slope(c, dc, d, x);
    if fx == 0.0 {
        return x;
    }
    // the bracket's ends' values, for a false-position step where Newton's leaves it; the
    // end kept twice running has its value halved (Illinois), so both ends move
    let (mut flo, mut fhi) = (f_lo, f_hi);
    if (fx < 0.0) == rising {
        (lo, flo) = (x, fx);
    } else {
        (hi, fhi) = (x, fx);
    }
    let mut kept = 0i8;
    for _ in 0..200 {
        let newton = x - fx / slope;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            let secant = (lo * fhi - hi * flo) / (fhi - flo);
            if secant > lo && secant < hi {
                secant
            } else {
                0.5 * (lo + hi)
            }
        };
        let width = (next - x).abs();
        x = next;
        (fx, slope) = eval_with_slope(c, dc, d, x);
        if fx == 0.0 || width <= tolerance * x.abs() || hi - lo <= tolerance * x.abs() {
            return x;
        }
        if (fx < 0.0) == rising {
            lo = x;
            flo = fx;
            if kept > 0 {
                fhi *= 0.5;
            }
            kept = kept.max(0) + 1;
        } else {
            hi = x;
            fhi = fx;
            if kept < 0 {
                flo *= 0.5;
            }
            kept = kept.min(0) - 1;
        }
    }
    x
}

/// Fujiwara's bound on the roots of `c[..=d]`: `2 max |c_(d-k) / c_d|^(1/k)`.
fn root_bound(c: &[f64], d: usize) -> f64 {
    let top = c[d];
    let mut b = 0.0f64;
    for k in 1..=d {
        let r = (c[d - k] / top).abs();
        if r > 0.0 {
            let r = if k == d { r / 2.0 } else { r };
            b = b.max(r.powf(1.0 / k as f64));
        }
    }
    2.0 * b
}

/// How far past Horner's bound for the evaluation `|p|` at a critical point still counts as
/// zero: the coefficients carry the rounding of their own computation, which the bound does
/// not see. A pair of complex roots this close to the real axis is reported as a multiple
/// root, which it is within that rounding.
const MULTIPLE_SLACK: f64 = 256.0;

/// How closely the derivatives' roots are found (relative): they only bound the intervals
/// the polynomial is monotone on, and its sign at them is all that is read.
const CRITICAL_TOLERANCE: f64 = 1e-7;

/// A quadratic's real roots in closed form, certified by the sign of the discriminant
/// against its rounding: two simple roots beyond [`MULTIPLE_SLACK`] times that rounding, two
/// uncertain ones within it, one multiple root where it is zero to that slack, none below.
fn quadratic<const N: usize>(c: &[f64; N], mut out: RealRoots<N>) -> RealRoots<N> {
    let (a, b, k) = (c[2], c[1], c[0]);
    let disc = b * b - 4.0 * a * k;
    let rounding = 4.0 * UNIT * (b * b + (4.0 * a * k).abs());
    if disc > rounding {
        // the root of larger size from the sum without cancellation, the other from the
        // product of the roots
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        let (r1, r2) = (q / a, k / q);
        let kind = if disc > MULTIPLE_SLACK * rounding {
            RootKind::Simple
        } else {
            RootKind::Uncertain
        };
        out.roots[0] = r1.min(r2);
        out.roots[1] = r1.max(r2);
        out.kinds[0] = kind;
        out.kinds[1] = kind;
        out.count = 2;
    } else if disc >= -MULTIPLE_SLACK * rounding {
        out.roots[0] = -b / (2.0 * a);
        out.kinds[0] = RootKind::Multiple;
        out.count = 1;
    }
    out
}

/// The most coefficients [`real_roots`] takes (degree 64): its work arrays live on the stack.
pub const MAX_COEFFICIENTS: usize = 65;

/// Every real root of `c[0] + c[1] t + ... + c[N-1] t^(N-1)` (leading coefficients that are
/// zero lower the degree), in increasing order. Coefficients that are not finite give none.
pub fn real_roots<const N: usize>(c: &[f64; N]) -> RealRoots<N> {
    real_roots_within(c, f64::NEG_INFINITY, f64::INFINITY)
}

/// [`real_roots`] in the open interval `(lo, hi)` only (infinite ends taken as the roots'
/// bound): each derivative's roots are looked for there alone, which saves their search
/// outside it (a univariate in `t^2`, whose negative roots give no real `t`).
pub fn real_roots_within<const N: usize>(c: &[f64; N], lo: f64, hi: f64) -> RealRoots<N> {
    real_roots_touching(c, (lo, hi), 0.0)
}

/// [`real_roots_within`], where a local minimum of `|p|` within `touch` of the size of its
/// terms (`sum |c_i| |x|^i`) also counts as a [`RootKind::Multiple`] root: for coefficients
/// computed with an error of about `touch` relative (a sampled determinant), a pair of
/// complex roots that close to the real axis may be a real double root. Only a candidate:
/// the caller checks it against the equations the polynomial came from.
pub fn real_roots_touching<const N: usize>(
    c: &[f64; N],
    (lo, hi): (f64, f64),
    touch: f64,
) -> RealRoots<N> {
    const {
        assert!(
            N <= MAX_COEFFICIENTS,
            "real_roots takes at most MAX_COEFFICIENTS coefficients"
        );
    };
    let mut out = RealRoots {
        roots: [0.0; N],
        kinds: [RootKind::Simple; N],
        count: 0,
    };
    if c.iter().any(|x| !x.is_finite()) {
        return out;
    }
    let Some(d) = c.iter().rposition(|x| *x != 0.0) else {
        return out;
    };
    if d == 0 {
        return out;
    }
    if d == 2 {
        let mut all = quadratic(c, out);
        let mut count = 0;
        for k in 0..all.count {
            if lo < all.roots[k] && all.roots[k] < hi {
                (all.roots[count], all.kinds[count]) = (all.roots[k], all.kinds[k]);
                count += 1;
            }
        }
        all.count = count;
        return all;
    }
    // scaled to a largest coefficient of 1: no overflow in the derivatives' factorials
    let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // derivatives[j]: the j-th derivative over j!, degree d - j
    let mut derivatives = [[0.0; N]; N];
    for (k, v) in c.iter().enumerate().take(d + 1) {
        derivatives[0][k] = v / scale;
    }
    for j in 1..d {
        for k in 0..=(d - j) {
            derivatives[j][k] = derivatives[j - 1][k + 1] * (k + 1) as f64 / j as f64;
        }
    }
    // a bound on every derivative's roots (each polynomial's roots bound its derivative's),
    // a little wider so that the ends' signs are the polynomial's beyond its roots
    let bound = 1.0625 * root_bound(&derivatives[0], d) + f64::MIN_POSITIVE;
    // the roots of the level below, from the highest derivative (linear) down
    // how near zero `|p|` at a critical point counts as touching it: rounding, or for the
    // polynomial itself (level 0) `touch` of its terms' size (Horner's bound over gamma)
    let touching = |j: usize, bound: f64, deg: usize| {
        let gamma = (2 * deg + 1) as f64 * UNIT;
        let slack = if j == 0 {
            MULTIPLE_SLACK.max(touch / gamma)
        } else {
            MULTIPLE_SLACK
        };
        slack * bound
    };
    let mut crit = [0.0; N];
    let mut crit_count = 0;
    let mut level = [0.0; N];
    for j in (0..d).rev() {
        let deg = d - j;
        let p = &derivatives[j];
        let mut slope = [0.0; N];
        for k in 0..deg {
            slope[k] = p[k + 1] * (k + 1) as f64;
        }
        let mut count = 0;
        let mut kinds = [RootKind::Simple; N];
        let mut left = lo.max(-bound);
        for i in 0..=crit_count {
            let right = crit
                .get(i)
                .copied()
                .filter(|_| i < crit_count)
                .unwrap_or(hi.min(bound));
            let (fl, el) = eval_with_bound(p, deg, left);
            let (fr, er) = eval_with_bound(p, deg, right);
            if fl == 0.0 && i > 0 {
                // a root at the critical point itself: counted once, as multiple
                if count == 0 || level[count - 1] != left {
                    level[count] = left;
                    kinds[count] = RootKind::Multiple;
                    count += 1;
                }
            } else if (fl < 0.0) != (fr < 0.0) && fr != 0.0 {
                // the derivative's roots are where a double root is looked for: to full
                // precision, as the roots themselves
                let tolerance = if j <= 1 {
                    2.0 * f64::EPSILON
                } else {
                    CRITICAL_TOLERANCE
                };
                level[count] = bracketed(p, &slope, deg, (left, right), (fl, fr), tolerance);
                kinds[count] = if fl.abs() > el && fr.abs() > er {
                    RootKind::Simple
                } else {
                    RootKind::Uncertain
                };
                count += 1;
            } else if i > 0
                && fl.abs() <= touching(j, el, deg)
                && (count == 0 || level[count - 1] < left)
            {
                // touches zero at the critical point with no sign change beside it
                let right_has_root = (fl < 0.0) != (fr < 0.0);
                if !right_has_root {
                    level[count] = left;
                    kinds[count] = RootKind::Multiple;
                    count += 1;
                }
            }
            left = right;
        }
        crit[..count].copy_from_slice(&level[..count]);
        crit_count = count;
        if j == 0 {
            out.roots[..count].copy_from_slice(&level[..count]);
            out.kinds[..count].copy_from_slice(&kinds[..count]);
            out.count = count;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_roots<const N: usize>(roots: &[f64]) -> [f64; N] {
        let mut c = [0.0; N];
        c[0] = 1.0;
        for (k, r) in roots.iter().enumerate() {
            for i in (0..=k + 1).rev() {
                let lower = if i > 0 { c[i - 1] } else { 0.0 };
                c[i] = lower - r * c[i];
            }
        }
        c
    }

    #[test]
    fn the_roots_within_an_interval_are_those_of_the_whole_line_there() {
        let want = [-3.5, -1.0, 0.0, 0.25, 2.0, 7.0, 11.0, 11.5];
        let c = from_roots::<9>(&want);
        let all = real_roots(&c);
        for (lo, hi) in [
            (-f64::MIN_POSITIVE, f64::INFINITY),
            (-2.0, 5.0),
            (0.3, 11.2),
            (20.0, 30.0),
        ] {
            let inside: Vec<f64> = all
                .iter()
                .map(|(x, _)| x)
                .filter(|x| lo < *x && *x < hi)
                .collect();
            let within: Vec<f64> = real_roots_within(&c, lo, hi)
                .iter()
                .map(|(x, _)| x)
                .collect();
            assert_eq!(inside.len(), within.len(), "({lo}, {hi})");
            for (a, b) in inside.iter().zip(&within) {
                assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "{a} {b}");
            }
        }
        // a quadratic's roots too
        let q = real_roots_within(&from_roots::<3>(&[-1.0, 2.0]), 0.0, f64::INFINITY);
        assert_eq!(q.iter().map(|(x, _)| x).collect::<Vec<_>>(), [2.0]);
    }

    #[test]
    fn the_roots_of_a_product_of_linear_factors_are_found_in_order() {
        let want = [-3.5, -1.0, 0.25, 2.0, 7.0, 11.0];
        let r = real_roots(&from_roots::<7>(&want));
        assert_eq!(r.count, 6);
        for (k, (x, kind)) in r.iter().enumerate() {
            assert!((x - want[k]).abs() < 1e-12, "{x} against {}", want[k]);
            assert_eq!(kind, RootKind::Simple);
        }
    }

    /// Products of separated real roots and complex pairs, multiplied out: each real root
    /// comes back, certified, and no other.
    #[test]
    fn random_products_give_back_their_real_roots() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..2000 {
            let reals = (next() * 7.0) as usize;
            let pairs = (next() * 3.0) as usize;
            let mut roots: Vec<f64> = Vec::new();
            while roots.len() < reals {
                let r = 20.0 * next() - 10.0;
                if roots.iter().all(|x| (x - r).abs() > 1e-2) {
                    roots.push(r);
                }
            }
            let mut c = [0.0; 13];
            c[0] = 1.0 + next();
            let mut d = 0;
            for r in &roots {
                d += 1;
                for i in (0..=d).rev() {
                    let lower = if i > 0 { c[i - 1] } else { 0.0 };
                    c[i] = lower - r * c[i];
                }
            }
            for _ in 0..pairs {
                // t^2 - 2 a t + a^2 + b^2 with b at least 0.1
                let (a, b) = (10.0 * next() - 5.0, 0.1 + 3.0 * next());
                let q = [a * a + b * b, -2.0 * a, 1.0];
                let mut out = [0.0; 13];
                for i in 0..=d {
                    for (k, qk) in q.iter().enumerate() {
                        out[i + k] += c[i] * qk;
                    }
                }
                c = out;
                d += 2;
            }
            roots.sort_by(f64::total_cmp);
            let found = real_roots(&c);
            assert_eq!(
                found.count,
                roots.len(),
                "case {case}: {c:?} gave {found:?}, not {roots:?}"
            );
            for (k, (x, kind)) in found.iter().enumerate() {
                assert!(
                    (x - roots[k]).abs() < 1e-9 * (1.0 + roots[k].abs()),
                    "case {case}: {x} against {}",
                    roots[k]
                );
                assert_eq!(kind, RootKind::Simple, "case {case}");
            }
        }
    }

    #[test]
    fn complex_pairs_give_no_roots_and_a_double_root_is_multiple() {
        // (t^2 + 1)(t^2 + 4)(t - 2): one root
        let c = [-8.0, 4.0, -10.0, 5.0, -2.0, 1.0];
        let r = real_roots(&c);
        assert_eq!(r.count, 1);
        assert!((r.roots[0] - 2.0).abs() < 1e-14);
        // (t - 1)^2 (t + 2): a simple root at -2, and at 1 either one multiple root or two
        // uncertain ones within rounding (sqrt(eps)) of it, never a certified pair
        let r = real_roots(&from_roots::<4>(&[1.0, 1.0, -2.0]));
        assert!((r.roots[0] + 2.0).abs() < 1e-14 && r.kinds[0] == RootKind::Simple);
        assert!(r.count == 2 || r.count == 3, "{r:?}");
        for (x, kind) in r.iter().skip(1) {
            assert!((x - 1.0).abs() < 1e-7 && kind != RootKind::Simple, "{r:?}");
        }
    }

    #[test]
    fn zeros_and_non_finite_coefficients_give_no_roots() {
        assert_eq!(real_roots(&[0.0; 5]).count, 0);
        assert_eq!(real_roots(&[3.0, 0.0, 0.0]).count, 0);
        assert_eq!(real_roots(&[1.0, f64::NAN, 1.0]).count, 0);
        // a lower degree than the array: 2 t - 1
        let r = real_roots(&[-1.0, 2.0, 0.0, 0.0]);
        assert_eq!(r.count, 1);
        assert_eq!(r.roots[0], 0.5);
    }
}
