//! `sin_cos` and the roots of `a cos x + b sin x + c = 0`, the primitives every closed-form
//! step reduces to.
//!
//! Range reduction is Cody-Waite with three parts of pi/2 (exact for |x| < 2^20 pi/2); the
//! kernels are fdlibm's minimax polynomials on [-pi/4, pi/4]. The result is within a few units
//! in the last place of `f64::sin` and `f64::cos` for |x| < 2^20 pi/2; a larger angle (rare:
//! no joint turns a million radians) is reduced exactly by `f64::sin_cos` instead, and NaN or
//! infinite input gives NaN.

/// `(sin x, cos x)` with one range reduction (the quadrant selects by bit masks), exact range
/// reduction past `2^20 pi/2`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ([s], [c]) = sin_cos_lanes([x]);
    (s, c)
}

/// [`sin_cos`] of several angles at once, written lane by lane so that the compiler evaluates
/// them with packed instructions. `N` is a constant, so the loop unrolls into straight-line
/// code.
#[inline(always)]
#[allow(
    clippy::excessive_precision,
    clippy::approx_constant,
    clippy::needless_range_loop
)]
pub fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    const INV_PIO2: f64 = 6.36619772367581382433e-01;
    const PIO2_1: f64 = 1.57079632673412561417e+00;
    const PIO2_2: f64 = 6.07710050630396597660e-11;
    const PIO2_3: f64 = 2.02226624871116645580e-21;
    // Round to nearest by the 1.5 * 2^52 shift: the low bits of the shifted value are the
    // quadrant, with no call and no branch.
    const SHIFT: f64 = 6755399441055744.0;
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    for i in 0..N {
        let shifted = x[i] * INV_PIO2 + SHIFT;
        let k = shifted - SHIFT;
        let quadrant = shifted.to_bits();
        let r = ((x[i] - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
        // Estrin's scheme on fdlibm's kernels for [-pi/4, pi/4].
        let z = r * r;
        let z2 = z * z;
        let z4 = z2 * z2;
        let ps = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03)
            + z2 * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06)
            + z4 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
        let pc = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03)
            + z2 * (2.48015872894767294178e-05 + z * -2.75573143513906633035e-07)
            + z4 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11);
        let sr = (r + (r * z) * ps).to_bits();
        let cr = ((1.0 - 0.5 * z) + z2 * pc).to_bits();
        // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s), by bit selects.
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let sin_sign = (quadrant & 2) << 62;
        let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
        s[i] = f64::from_bits(((sr & !swap) | (cr & swap)) ^ sin_sign);
        c[i] = f64::from_bits(((cr & !swap) | (sr & swap)) ^ cos_sign);
    }
    // past the exact reduction's range (one well-predicted test for all the lanes): the
    // standard library's, which reduces any angle exactly
    if x.iter().any(|v| past_exact_range(*v)) {
        exactly_reduced(&x, &mut s, &mut c);
    }
    (s, c)
}

/// The lanes of `x` past [`EXACT_REDUCTION`] (or NaN) by `f64::sin_cos`, out of line so that
/// the common path stays small where it is inlined.
#[cold]
#[inline(never)]
fn exactly_reduced<const N: usize>(x: &[f64; N], s: &mut [f64; N], c: &mut [f64; N]) {
    for i in 0..N {
        if past_exact_range(x[i]) {
            (s[i], c[i]) = x[i].sin_cos();
        }
    }
}

/// Whether `x` is past [`EXACT_REDUCTION`] or NaN.
#[inline(always)]
fn past_exact_range(x: f64) -> bool {
    x.is_nan() || x.abs() > EXACT_REDUCTION
}

/// The largest angle the three-part Cody-Waite reduction of [`sin_cos_lanes`] reduces
/// exactly: `2^20 pi/2`.
pub const EXACT_REDUCTION: f64 = 1_647_099.0;

/// Why `a cos x + b sin x + c = 0` has no root to report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoRoot {
    /// `c^2 > a^2 + b^2`: no real angle satisfies the equation.
    Infeasible,
    /// `a = b = 0` (or a coefficient is not finite): the equation does not determine the angle.
    Degenerate,
}

/// The real roots of `a cos x + b sin x + c = 0` in `(-pi, pi]`, or why there are none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrigRoots {
    /// The two roots (equal at a tangent).
    Two([f64; 2]),
    /// `c^2 > a^2 + b^2`: no real angle satisfies the equation.
    Infeasible,
    /// `a = b = 0`: the equation does not determine the angle.
    Degenerate,
}

/// The relative tolerance of the feasibility test by default: `|c| <= (1 + 1e-12) r`, so that a
/// tangent case rounded just past it counts as tangent.
pub const TANGENT_TOLERANCE: f64 = 1e-12;

/// Solves `a cos x + b sin x + c = 0`: `x = atan2(b, a) ± acos(-c / hypot(a, b))`.
#[inline]
pub fn trig_roots(a: f64, b: f64, c: f64) -> TrigRoots {
    match roots_sin_cos(a, b, c, TANGENT_TOLERANCE) {
        Ok([r0, r1]) => TrigRoots::Two([r0[0], r1[0]]),
        Err(NoRoot::Infeasible) => TrigRoots::Infeasible,
        Err(NoRoot::Degenerate) => TrigRoots::Degenerate,
    }
}

/// A solvable equation: its coefficients (scaled by a positive factor where squaring them
/// would overflow or underflow, which changes no root), `r^2 = a^2 + b^2` and
/// `d = sqrt(r^2 - c^2)` (zero at a tangent, and where `c^2` rounded just past `r^2`).
#[derive(Clone, Copy)]
struct Solvable {
    a: f64,
    b: f64,
    c: f64,
    r2: f64,
    d: f64,
}

/// The equation ready to solve, or why there are no roots; no square root before the test,
/// as the single-branch solve is a hot path.
#[inline(always)]
fn solvable(a: f64, b: f64, c: f64, tangent: f64) -> Result<Solvable, NoRoot> {
    solvable_within(a, b, c, tangent, 0.0)
}

/// [`solvable`] with `r^2 - c^2` at most `double` (its rounding) taken for zero: the two
/// roots are then the double root, exactly.
#[inline(always)]
fn solvable_within(a: f64, b: f64, c: f64, tangent: f64, double: f64) -> Result<Solvable, NoRoot> {
    let (r2, c2) = (a * a + b * b, c * c);
    // squares within range (NaN fails the test too): the common case
    if !((f64::MIN_POSITIVE..=1e300).contains(&r2) && c2 <= 1e300) {
        let (m, (a, b, c)) = rescaled(a, b, c)?;
        let mut e = feasible(a, b, c, a * a + b * b, tangent)?;
        if e.r2 - e.c * e.c <= double / (m * m) {
            e.d = 0.0;
        }
        return Ok(e);
    }
    let mut e = feasible(a, b, c, r2, tangent)?;
    if r2 - c2 <= double {
        e.d = 0.0;
    }
    Ok(e)
}

/// Coefficients whose squares leave the range of `f64`, divided by the largest, so that huge
/// or tiny (but finite) ones keep their roots; or why there are none.
#[cold]
fn rescaled(a: f64, b: f64, c: f64) -> Result<(f64, (f64, f64, f64)), NoRoot> {
    let m = a.abs().max(b.abs()).max(c.abs());
    if !m.is_finite() || a.is_nan() || b.is_nan() || c.is_nan() || m == 0.0 {
        return Err(NoRoot::Degenerate);
    }
    let (a, b, c) = (a / m, b / m, c / m);
    if a == 0.0 && b == 0.0 {
        // `a = b = 0`: no angle is singled out
        return Err(NoRoot::Degenerate);
    }
    // `a`, `b` too small beside `c` to square: `r^2` rounds to zero and the test below
    // finds the equation infeasible
    Ok((m, (a, b, c)))
}

/// The feasibility test `c^2 <= (1 + tangent)^2 r^2`, then `d`.
#[inline(always)]
fn feasible(a: f64, b: f64, c: f64, r2: f64, tangent: f64) -> Result<Solvable, NoRoot> {
    let slack = (1.0 + tangent) * (1.0 + tangent);
    if c * c > slack * r2 {
        return Err(NoRoot::Infeasible);
    }
    Ok(Solvable {
        a,
        b,
        c,
        r2,
        d: (r2 - c * c).max(0.0).sqrt(),
    })
}

/// The two roots' `[sin, cos]`: `cos x = (-a c ∓ b d) / r^2`, `sin x = (-b c ± a d) / r^2`.
#[inline(always)]
fn root_pair(e: &Solvable) -> [[f64; 2]; 2] {
    let Solvable { a, b, c, r2, d } = *e;
    let inv = 1.0 / r2;
    [
        [(-b * c + a * d) * inv, (-a * c - b * d) * inv],
        [(-b * c - a * d) * inv, (-a * c + b * d) * inv],
    ]
}

/// The two roots as `[angle, sin, cos]`, in the order of [`trig_roots`]: `atan2(b, a) ±
/// acos(-c / r)`. Each angle is the `atan2` of its own sine and cosine, computed from `a`,
/// `b`, `c` alone, so the three agree to the last bits even at a double root (where the
/// angle itself is fixed only to about `sqrt(eps)`) and a caller that goes on with them
/// needs no `sin_cos`. `tangent` is the relative tolerance of the feasibility test
/// ([`TANGENT_TOLERANCE`]).
#[inline]
pub fn roots_sin_cos(a: f64, b: f64, c: f64, tangent: f64) -> Result<[[f64; 3]; 2], NoRoot> {
    roots_sin_cos_within(a, b, c, tangent, 0.0)
}

/// [`roots_sin_cos`] with `r^2 - c^2` at most `double` taken for zero: a discriminant within
/// its rounding of zero is a double root, whose sine and cosine (`-b c / r^2`, `-a c / r^2`)
/// are then exact where the equation is (`cos x = 0` at `x = pi/2`, not `1e-8`), so that a
/// later step the root makes singular sees it singular.
#[inline]
pub fn roots_sin_cos_within(
    a: f64,
    b: f64,
    c: f64,
    tangent: f64,
    double: f64,
) -> Result<[[f64; 3]; 2], NoRoot> {
    let [[s0, c0], [s1, c1]] = root_pair(&solvable_within(a, b, c, tangent, double)?);
    Ok([[s0.atan2(c0), s0, c0], [s1.atan2(c1), s1, c1]])
}

/// [`roots_sin_cos`] with the fast [`atan2`], and the second angle from the first where a
/// term is missing.
#[inline]
pub fn roots_sin_cos_fast(a: f64, b: f64, c: f64, tangent: f64) -> Result<[[f64; 3]; 2], NoRoot> {
    let [[s0, c0], [s1, c1]] = root_pair(&solvable(a, b, c, tangent)?);
    let x0 = atan2(s0, c0);
    // a missing term (mostly a derived constant zero, so the tests fold away) relates the
    // roots: `b = 0`: `±x` (exact, `atan2` being odd in `y`); `c = 0`: `x + pi`; `a = 0`:
    // `pi - x`
    let x1 = if b == 0.0 {
        -x0
    } else if c == 0.0 {
        wrap(x0 + std::f64::consts::PI)
    } else if a == 0.0 {
        wrap(std::f64::consts::PI - x0)
    } else {
        atan2(s1, c1)
    };
    Ok([[x0, s0, c0], [x1, s1, c1]])
}

/// One root of [`roots_sin_cos`] (`second`: the `-acos` one), computing only that one, and its
/// angle only when `ANGLE` (else NaN: a caller that needs the sine and cosine alone skips the
/// `atan2`).
#[inline(always)]
pub fn root_sin_cos<const ANGLE: bool>(
    a: f64,
    b: f64,
    c: f64,
    second: bool,
    tangent: f64,
) -> Result<[f64; 3], NoRoot> {
    root_sin_cos_within::<ANGLE>(a, b, c, second, tangent, 0.0)
}

/// [`root_sin_cos`] with `r^2 - c^2` at most `double` (its rounding: see
/// [`roots_sin_cos_within`]) taken for zero.
#[inline]
pub fn root_sin_cos_within<const ANGLE: bool>(
    a: f64,
    b: f64,
    c: f64,
    second: bool,
    tangent: f64,
    double: f64,
) -> Result<[f64; 3], NoRoot> {
    let Solvable { a, b, c, r2, d } = solvable_within(a, b, c, tangent, double)?;
    let inv = 1.0 / r2;
    let sign = if second { -1.0 } else { 1.0 };
    let (sin, cos) = ((-b * c + sign * a * d) * inv, (-a * c - sign * b * d) * inv);
    let angle = if ANGLE { sin.atan2(cos) } else { f64::NAN };
    Ok([angle, sin, cos])
}

/// The rational approximation of `atan` on `[0, 0.66]`: its numerator's coefficients.
const ATAN_P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136_2e2,
    -6.485_021_904_942_025e1,
];
/// Its denominator's (the leading 1 implied).
const ATAN_Q: [f64; 5] = [
    2.485_846_490_142_306_3e1,
    1.650_270_098_316_988_6e2,
    4.328_810_604_912_902_6e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

/// `atan(n / d)` for `0 <= n <= d`: Moshier's reduction (past `n / d = 0.66`, `pi/4 +
/// atan((n - d) / (n + d))`) and his rational approximation of degree 4/5 in the square
/// (Cephes `atan.c`), good to about one unit in the last place; one division for the ratio.
#[inline(always)]
fn atan_ratio(n: f64, d: f64) -> f64 {
    const P: [f64; 5] = ATAN_P;
    const Q: [f64; 5] = ATAN_Q;
    // pi/4 split into its double and the rest
    const QUARTER_PI: f64 = std::f64::consts::FRAC_PI_4;
    const QUARTER_PI_LO: f64 = 3.061_616_997_868_383e-17;
    let (base, lo, x) = if n > 0.66 * d {
        (QUARTER_PI, QUARTER_PI_LO, (n - d) / (n + d))
    } else {
        (0.0, 0.0, n / d)
    };
    let z = x * x;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    base + (x * (z * p / q) + lo + x)
}

/// `y.atan2(x)` in a few nanoseconds: `atan` of the smaller over the larger magnitude, then
/// the octant. Agrees with [`f64::atan2`] to a few units in the last place; zeros,
/// infinities and NaN go to [`f64::atan2`] itself.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    if !(ax.is_finite() && ay.is_finite()) || (ax == 0.0 && ay == 0.0) {
        return y.atan2(x);
    }
    // the half-pi constants' rounding error, so that `pi/2 - small` keeps its last bits
    const HALF_PI_LO: f64 = 6.123_233_995_736_766e-17;
    let r = if ay > ax {
        (FRAC_PI_2 - atan_ratio(ax, ay)) + HALF_PI_LO
    } else {
        atan_ratio(ay, ax)
    };
    let r = if x.is_sign_negative() {
        (PI - r) + 2.0 * HALF_PI_LO
    } else {
        r
    };
    r.copysign(y)
}

/// [`atan2`] of many pairs at once (`out[k] = atan2(y[k], x[k])` over the shortest of the
/// three), written without branches so that the lanes are computed side by side (an
/// inverse's roots: two per active limb joint). Each lane takes the same operations as
/// [`atan2`], so the two agree to the bit; zeros, infinities and NaN go to [`f64::atan2`]
/// lane by lane.
#[inline]
pub fn atan2_lanes(y: &[f64], x: &[f64], out: &mut [f64]) {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const P: [f64; 5] = ATAN_P;
    const Q: [f64; 5] = ATAN_Q;
    const QUARTER_PI_LO: f64 = 3.061_616_997_868_383e-17;
    const HALF_PI_LO: f64 = 6.123_233_995_736_766e-17;
    let n = y.len().min(x.len()).min(out.len());
    let (y, x, out) = (&y[..n], &x[..n], &mut out[..n]);
    for k in 0..n {
        let (ax, ay) = (x[k].abs(), y[k].abs());
        let swap = ay > ax;
        let (small, large) = (ax.min(ay), ax.max(ay));
        // the same reduction as `atan_ratio`, each choice a select
        let big = small > 0.66 * large;
        let num = if big { small - large } else { small };
        let den = if big { small + large } else { large };
        let (base, lo) = if big {
            (FRAC_PI_4, QUARTER_PI_LO)
        } else {
            (0.0, 0.0)
        };
        let t = num / den;
        let z = t * t;
        let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
        let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
        let a = base + (t * (z * p / q) + lo + t);
        let r = if swap {
            (FRAC_PI_2 - a) + HALF_PI_LO
        } else {
            a
        };
        let r = if x[k].is_sign_negative() {
            (PI - r) + 2.0 * HALF_PI_LO
        } else {
            r
        };
        out[k] = r.copysign(y[k]);
    }
    for k in 0..n {
        let (ax, ay) = (x[k].abs(), y[k].abs());
        if !(ax.is_finite() && ay.is_finite()) || (ax == 0.0 && ay == 0.0) {
            out[k] = y[k].atan2(x[k]);
        }
    }
}

/// The two roots of `a cos x + b sin x + c = 0` as `[sin, cos]` each, in the order of
/// [`roots_sin_cos`], without their angles: for a caller that takes many angles at once
/// ([`atan2_lanes`]).
#[inline]
pub fn roots_sin_cos_pair(a: f64, b: f64, c: f64, tangent: f64) -> Result<[[f64; 2]; 2], NoRoot> {
    Ok(root_pair(&solvable(a, b, c, tangent)?))
}

/// [`roots_sin_cos_pair`] of many equations at once (`[a, b, c]` each), written without
/// branches so that the lanes are computed side by side (an inverse's active limb joints);
/// a lane whose squares leave the range of `f64` goes to [`roots_sin_cos_pair`] itself, so
/// the two agree to the bit.
#[inline(always)]
pub fn roots_sin_cos_pairs<const A: usize>(
    equations: &[[f64; 3]; A],
    tangent: f64,
) -> [Result<[[f64; 2]; 2], NoRoot>; A] {
    let slack = (1.0 + tangent) * (1.0 + tangent);
    // each lane's arithmetic first, with no test between: what `solvable` and `root_pair`
    // compute on the common path
    let mut pairs = [[[0.0; 2]; 2]; A];
    let (mut common, mut infeasible) = ([false; A], [false; A]);
    for (k, &[a, b, c]) in equations.iter().enumerate() {
        let (r2, c2) = (a * a + b * b, c * c);
        common[k] = (f64::MIN_POSITIVE..=1e300).contains(&r2) && c2 <= 1e300;
        infeasible[k] = c2 > slack * r2;
        let d = (r2 - c2).max(0.0).sqrt();
        pairs[k] = root_pair(&Solvable { a, b, c, r2, d });
    }
    let mut out = [Err(NoRoot::Infeasible); A];
    for k in 0..A {
        if !common[k] {
            out[k] = uncommon(equations[k], tangent);
        } else if !infeasible[k] {
            out[k] = Ok(pairs[k]);
        }
    }
    out
}

/// [`roots_sin_cos_pair`] of a lane off the common path, out of the lanes' way.
#[cold]
#[inline(never)]
fn uncommon([a, b, c]: [f64; 3], tangent: f64) -> Result<[[f64; 2]; 2], NoRoot> {
    roots_sin_cos_pair(a, b, c, tangent)
}

/// Brings `x` in `(-2 pi, 2 pi]` into `(-pi, pi]`.
#[inline]
pub fn wrap(x: f64) -> f64 {
    use std::f64::consts::PI;
    if x > PI {
        x - 2.0 * PI
    } else if x <= -PI {
        x + 2.0 * PI
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_agrees_with_std() {
        let mut worst = 0.0f64;
        let mut x = -1e6;
        while x < 1e6 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 997.123;
        }
        for k in -2000..2000 {
            let x = k as f64 * 0.00371;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 1e-15, "{worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    #[test]
    fn atan2_agrees_with_std() {
        let mut worst = 0.0f64;
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for k in 0..1_000_000 {
            let scale = 10f64.powi((k % 21) - 10);
            let (y, x) = (next() * scale, next());
            let (a, b) = (atan2(y, x), y.atan2(x));
            let ulp = f64::EPSILON * b.abs().max(f64::MIN_POSITIVE);
            worst = worst.max((a - b).abs() / ulp);
        }
        assert!(worst <= 4.0, "{worst} ulp");
        for (y, x) in [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (-1.0, -0.0),
            (f64::INFINITY, 1.0),
            (1.0, f64::NEG_INFINITY),
            (1.0, 1.0),
            (-1.0, -1.0),
        ] {
            let (a, b) = (atan2(y, x), y.atan2(x));
            assert!(
                (a - b).abs() <= 2.0 * f64::EPSILON * b.abs(),
                "{y} {x}: {a} {b}"
            );
            assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{y} {x}");
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
    }

    /// Uniform numbers in `[-1, 1)` from a seed (xorshift).
    fn uniform(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    #[test]
    fn atan2_lanes_is_atan2_to_the_bit() {
        let mut next = uniform(0x0fed_cba9_8765_4321u64);
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut ys: Vec<f64> = (0..10_000)
            .map(|k| next() * 10f64.powi((k % 21) - 10))
            .collect();
        let mut xs: Vec<f64> = (0..10_000).map(|_| next()).collect();
        for (i, y) in special.iter().enumerate() {
            for (j, x) in special.iter().enumerate() {
                ys[7 * i + j] = *y;
                xs[7 * i + j] = *x;
            }
        }
        // equal halves too, where the reduction switches
        ys[100] = 0.66;
        xs[100] = 1.0;
        ys[101] = 1.0;
        xs[101] = 1.0;
        let mut out = vec![0.0; ys.len()];
        atan2_lanes(&ys, &xs, &mut out);
        for k in 0..ys.len() {
            let a = atan2(ys[k], xs[k]);
            assert!(
                a.to_bits() == out[k].to_bits() || (a.is_nan() && out[k].is_nan()),
                "{} {}: {a} {}",
                ys[k],
                xs[k],
                out[k]
            );
        }
        // the shortest of the three slices bounds the lanes
        let mut short = [7.0; 2];
        atan2_lanes(&[1.0, 1.0, 1.0], &[1.0; 3], &mut short);
        assert_eq!(short, [atan2(1.0, 1.0); 2]);
    }

    #[test]
    fn roots_sin_cos_pairs_is_the_single_solve_to_the_bit() {
        let mut next = uniform(0x1234_5678_9abc_def1u64);
        let special = [0.0, -0.0, 1.0, -1.0, 1e200, 1e-200, f64::INFINITY, f64::NAN];
        let mut equations: Vec<[f64; 3]> = (0..10_000)
            .map(|k| [next(), next(), next() * 1.5].map(|x| x * 10f64.powi((k % 9) - 4)))
            .collect();
        // every triple of special values, and tangents (`c = -r` exactly)
        for (i, e) in equations.iter_mut().take(512).enumerate() {
            *e = [special[i % 8], special[(i / 8) % 8], special[i / 64]];
        }
        equations[600] = [3.0, 4.0, -5.0];
        equations[601] = [0.6, 0.8, 1.0];
        for chunk in equations.chunks_exact(4) {
            let chunk: &[[f64; 3]; 4] = chunk.try_into().unwrap();
            let lanes = roots_sin_cos_pairs(chunk, TANGENT_TOLERANCE);
            for (&[a, b, c], lane) in chunk.iter().zip(lanes) {
                let single = roots_sin_cos_pair(a, b, c, TANGENT_TOLERANCE);
                let bits = |r: Result<[[f64; 2]; 2], NoRoot>| {
                    r.map(|p| {
                        p.as_flattened()
                            .iter()
                            .map(|x| x.to_bits())
                            .collect::<Vec<_>>()
                    })
                };
                assert_eq!(bits(lane), bits(single), "{a} {b} {c}");
            }
        }
    }

    #[test]
    fn roots_satisfy_the_equation_and_carry_their_sines() {
        let (a, b, c) = (1.3, -0.4, 0.7);
        let TrigRoots::Two(r) = trig_roots(a, b, c) else {
            panic!("feasible")
        };
        for x in r {
            assert!((a * x.cos() + b * x.sin() + c).abs() < 1e-14);
        }
        let both = roots_sin_cos(a, b, c, TANGENT_TOLERANCE).unwrap();
        for (k, root) in both.iter().enumerate() {
            assert!((root[1] - root[0].sin()).abs() < 1e-15);
            assert!((root[2] - root[0].cos()).abs() < 1e-15);
            let one = root_sin_cos::<true>(a, b, c, k == 1, TANGENT_TOLERANCE).unwrap();
            assert_eq!(&one, root);
            let fast = roots_sin_cos_fast(a, b, c, TANGENT_TOLERANCE).unwrap()[k];
            assert!((fast[0] - root[0]).abs() < 1e-15 && fast[1..] == root[1..]);
        }
        assert_eq!(trig_roots(1.0, 0.0, 2.0), TrigRoots::Infeasible);
        assert_eq!(trig_roots(0.0, 0.0, 2.0), TrigRoots::Degenerate);
        assert_eq!(trig_roots(f64::NAN, 0.0, 2.0), TrigRoots::Degenerate);
        // a tangent rounded just past r still counts as tangent
        let TrigRoots::Two([x, y]) = trig_roots(1.0, 0.0, -(1.0 + 1e-14)) else {
            panic!("tangent")
        };
        assert_eq!(x, y);
    }
}
