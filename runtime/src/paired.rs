//! The forward kinematics of a platform held at three points, each by two legs from the base
//! (a 6-3 Gough-Stewart platform, and the octahedral 3-3 where the base anchors pair up too):
//! every assembly mode from one polynomial of degree 16.
//!
//! Each platform point lies on the circle where its two legs' spheres meet,
//! `P_k(phi_k) = c_k + r_k (cos phi_k u_k + sin phi_k w_k)`. The platform's three side
//! lengths are three equations `E_kl(phi_k, phi_l) = |P_k - P_l|^2 - d_kl^2 = 0`, biquadratic
//! in the half-angle tangents `t_k`, `t_l`. The resultant of `E_01` and `E_12` in `t_1` is `R(t_0, t_2)`, of
//! degree 4 in each, and the resultant of `R` and `E_20` in `t_2` is the univariate `U(t_0)`
//! of degree `2 * 4 + 4 * 2 = 16`: each real root is a mode, with `t_2` the common root of `R`
//! and `E_20`, and `t_1` that of `E_01` and `E_12`. The points give the platform's pose, the
//! pose the chain's joints (its inverse), and Newton's method on the legs polishes them.
//!
//! The resultants are taken in closed form over polynomial coefficients, with no division:
//! two quadratics' by their Bezout matrix, a quartic's and a quadratic's by the power sums of
//! the quadratic's roots, homogenised by its leading coefficient.

use crate::eliminated::{ClosesFn, Modes, PolishFn};
use crate::forward::{ForwardBranch, ForwardOptions, ForwardSolutions};
use crate::roots::{real_roots, real_roots_within};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// The degree of the univariate: the most assembly modes.
pub const PAIRED_DEGREE: usize = 16;

/// The geometry of a platform held at three points: for each point its two base anchors
/// (base frame) and its position in the end frame (or, inverted, the base's three points'
/// platform anchors in the end frame and their positions in the base frame).
pub type PairedGeometry = ([[[f64; 3]; 2]; 3], [[f64; 3]; 3]);

/// A platform on three pairs of legs as data: what the generated code hands the driver. `J`
/// joints, six actives (the legs' lengths).
pub struct PairedForward<P: 'static, const J: usize> {
    /// The chain's joint names.
    pub joints: [&'static str; J],
    /// For each platform point, the actives (indices) of its two legs, in the order of the
    /// anchors `geometry` gives.
    pub pairs: [[usize; 2]; 3],
    /// The anchors and the platform's points.
    pub geometry: fn(&P) -> PairedGeometry,
    /// Whether the roles are swapped (a 3-6 platform): the anchors are in the end frame, the
    /// three points in the base frame, and the transform found is the base's in the end
    /// frame, the pose's inverse.
    pub inverted: bool,
    /// The chain's joints at a pose (its inverse, any one solution), `None` where it has none.
    pub joints_at: fn(&Matrix4<f64>, &P) -> Option<[f64; J]>,
    /// Newton's method from a configuration to the actives (the generated `forward_near`).
    pub polish: PolishFn<P, J>,
    /// Whether a configuration closes the legs for the actives.
    pub closes: ClosesFn<P, J, J>,
}

/// A platform point's circle: centre, radius and two unit vectors spanning its plane.
#[derive(Clone, Copy)]
struct Circle {
    centre: Vector3<f64>,
    radius: f64,
    u: Vector3<f64>,
    w: Vector3<f64>,
}

impl Circle {
    /// Where the spheres about `a` and `b` of radii `la` and `lb` meet, `None` where they do
    /// not (or the anchors coincide). With `normal`, the normal of a plane holding both
    /// anchors, `w` is that normal: the mirror image through the plane is then the angle's
    /// negative.
    fn of(
        a: Vector3<f64>,
        b: Vector3<f64>,
        (la, lb): (f64, f64),
        normal: Option<Vector3<f64>>,
    ) -> Option<Circle> {
        let n = b - a;
        let d = n.norm();
        if d.is_nan() || d == 0.0 {
            return None;
        }
        let e = n / d;
        let x = (la * la - lb * lb + d * d) / (2.0 * d);
        let r2 = la * la - x * x;
        if r2.is_nan() || r2 < 0.0 {
            return None;
        }
        // the axis least along `e` gives the plane's first direction
        let k = (0..3)
            .min_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs()))
            .unwrap_or(0);
        let u = e.cross(&normal.unwrap_or(Vector3::ith(k, 1.0))).normalize();
        Some(Circle {
            centre: a + x * e,
            radius: r2.sqrt(),
            u,
            w: e.cross(&u),
        })
    }

    /// The point at angle `phi`.
    fn at(&self, phi: f64) -> Vector3<f64> {
        let (s, c) = phi.sin_cos();
        self.centre + self.radius * (c * self.u + s * self.w)
    }
}

/// `E_kl` with the half-angle tangents: `m[a][b]` multiplies `t_k^a t_l^b`, the equation
/// times `(1 + t_k^2)(1 + t_l^2)`.
fn side_equation(k: &Circle, l: &Circle, side: f64) -> [[f64; 3]; 3] {
    let delta = k.centre - l.centre;
    let (rk, rl) = (k.radius, l.radius);
    let constant = delta.norm_squared() + rk * rk + rl * rl - side * side;
    // the coefficients of 1, cos, sin in `phi_k` (rows) and `phi_l` (columns)
    let f = [
        [
            constant,
            -2.0 * rl * delta.dot(&l.u),
            -2.0 * rl * delta.dot(&l.w),
        ],
        [
            2.0 * rk * delta.dot(&k.u),
            -2.0 * rk * rl * k.u.dot(&l.u),
            -2.0 * rk * rl * k.u.dot(&l.w),
        ],
        [
            2.0 * rk * delta.dot(&k.w),
            -2.0 * rk * rl * k.w.dot(&l.u),
            -2.0 * rk * rl * k.w.dot(&l.w),
        ],
    ];
    // 1, cos and sin times `1 + t^2`, by powers of `t`
    const HALF: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];
    let mut m = [[0.0; 3]; 3];
    for (i, row) in f.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            for a in 0..3 {
                for b in 0..3 {
                    m[a][b] += v * HALF[i][a] * HALF[j][b];
                }
            }
        }
    }
    m
}

/// The product of two polynomials (ascending coefficients) into `out`, which is cleared;
/// terms past its length are dropped.
fn mul(a: &[f64], b: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for (i, x) in a.iter().enumerate() {
        for (o, y) in out.iter_mut().skip(i).zip(b) {
            *o += x * y;
        }
    }
}

/// A bivariate polynomial in `(x, y)`, `c[i][j]` multiplying `x^i y^j`, degree 4 in each.
type Bi = [[f64; 5]; 5];

/// `a(x) b(y)` for quadratics.
fn outer(a: &[f64; 3], b: &[f64; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i] * b[j]))
}

/// `p q` for bivariate quadratics (degree 2 in each variable), degree 4 in each.
fn bi_mul(p: &[[f64; 3]; 3], q: &[[f64; 3]; 3]) -> Bi {
    let mut out = [[0.0; 5]; 5];
    for (i1, row1) in p.iter().enumerate() {
        for (j1, x) in row1.iter().enumerate() {
            for (i2, row2) in q.iter().enumerate() {
                for (j2, y) in row2.iter().enumerate() {
                    out[i1 + i2][j1 + j2] += x * y;
                }
            }
        }
    }
    out
}

fn sub(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] - b[i][j]))
}

/// The resultant in `y` of `f = sum_b a_b(x) y^b` and `g = sum_b b_b(z) y^b` (quadratics in
/// `y` whose coefficients are quadratics in `x` and in `z`): `(a2 b0 - a0 b2)^2 - (a2 b1 -
/// a1 b2)(a1 b0 - a0 b1)`, the determinant of their Bezout matrix, in `(x, z)`.
fn quadratic_resultant(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> Bi {
    let p = |i: usize, j: usize| outer(&a[i], &b[j]);
    let d20 = sub(&p(2, 0), &p(0, 2));
    let d21 = sub(&p(2, 1), &p(1, 2));
    let d10 = sub(&p(1, 0), &p(0, 1));
    let (s, t) = (bi_mul(&d20, &d20), bi_mul(&d21, &d10));
    std::array::from_fn(|i| std::array::from_fn(|j| s[i][j] - t[i][j]))
}

/// The resultant in `y` of `r = sum_m r_m(x) y^m` (degree 4 in `y`) and `c = sum_a c_a(x) y^a`
/// (degree 2): with `tau_1, tau_2` the roots of `c`,
/// `c_2^4 r(tau_1) r(tau_2) = sum_m r_m^2 c_0^m c_2^(4-m) + sum_(m<n) r_m r_n c_0^m c_2^(4-n) P_(n-m)`,
/// where `P_k = c_2^k (tau_1^k + tau_2^k)` follows `P_0 = 2`, `P_1 = -c_1` and
/// `P_k = -c_1 P_(k-1) - c_0 c_2 P_(k-2)`. Each `r_m r_n` has degree 8 in `x`, and so has
/// each factor in the `c_a` beside it (homogeneous of degree 4 in them).
fn quartic_quadratic_resultant(r: &[[f64; 5]; 5], c: &[[f64; 3]; 3]) -> [f64; 17] {
    // polynomials in x of degree at most 8, the products over each one's length
    type P = [f64; 9];
    let times = |a: &P, la: usize, b: &P, lb: usize| -> P {
        let mut out = [0.0; 9];
        mul(&a[..la], &b[..lb], &mut out[..(la + lb - 1).min(9)]);
        out
    };
    let pad = |s: &[f64]| -> P { std::array::from_fn(|i| s.get(i).copied().unwrap_or(0.0)) };
    let (c0, c1, c2) = (pad(&c[0]), pad(&c[1]), pad(&c[2]));
    // c0^k and c2^k (degree 2 k), the power sums P_k (degree 2 k)
    let mut c0_pow = [pad(&[1.0]); 5];
    let mut c2_pow = [pad(&[1.0]); 5];
    for k in 1..5 {
        c0_pow[k] = times(&c0_pow[k - 1], 2 * k - 1, &c0, 3);
        c2_pow[k] = times(&c2_pow[k - 1], 2 * k - 1, &c2, 3);
    }
    let c0c2 = times(&c0, 3, &c2, 3);
    let mut sums = [pad(&[2.0]), c1.map(|x| -x), [0.0; 9], [0.0; 9], [0.0; 9]];
    for k in 2..5 {
        let a = times(&c1, 3, &sums[k - 1], 2 * k - 1);
        let b = times(&c0c2, 5, &sums[k - 2], 2 * k - 3);
        sums[k] = std::array::from_fn(|i| -a[i] - b[i]);
    }
    let rows: [P; 5] = std::array::from_fn(|m| pad(&r[m]));
    let mut out = [0.0; 17];
    for m in 0..5 {
        for n in m..5 {
            // c0^m c2^(4-n), times P_(n-m) off the diagonal: degree 8
            let mut factor = times(&c0_pow[m], 2 * m + 1, &c2_pow[4 - n], 9 - 2 * n);
            if n > m {
                factor = times(&factor, 9 - 2 * (n - m), &sums[n - m], 2 * (n - m) + 1);
            }
            let rr = times(&rows[m], 5, &rows[n], 5);
            for (i, x) in rr.iter().enumerate() {
                for (o, y) in out[i..].iter_mut().zip(&factor) {
                    *o += x * y;
                }
            }
        }
    }
    out
}

/// The coefficients of `m` (`m[a][b]` on `x^a y^b`) as a quadratic in `y`, each a quadratic
/// in `x`: `out[b][a]`.
fn in_second(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|b| std::array::from_fn(|a| m[a][b]))
}

/// The value of a polynomial at `x` (Horner).
fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |v, k| v * x + k)
}

/// The value at `x`, and at an infinite `x` the leading coefficient: the polynomial over
/// `x^degree` there, the same scale for every coefficient of a polynomial in another
/// variable whose coefficients have one degree in `x`.
fn at(c: &[f64], x: f64) -> f64 {
    match x.is_infinite() {
        true => c.last().copied().unwrap_or(0.0),
        false => eval(c, x),
    }
}

/// `|p(x)|` relative to the size of its terms there, `sum |c_i| |x|^i`: how nearly `x` is a
/// root, comparable between roots of different sizes; at an infinite `x`, the leading
/// coefficient relative to the largest.
fn relative(c: &[f64], x: f64) -> f64 {
    if x.is_infinite() {
        let largest = c.iter().fold(0.0f64, |m, k| m.max(k.abs()));
        return c.last().map_or(f64::NAN, |l| l.abs() / largest);
    }
    let size = c.iter().rev().fold(0.0, |v, k| v * x.abs() + k.abs());
    eval(c, x).abs() / size
}

/// Of the two roots of `c[0] + c[1] t + c[2] t^2` (a negative discriminant taken as zero,
/// its double root the nearest real one), the one where `residual` (not negative) is the
/// smaller, as the angle `2 atan t` and its tangent (a vanishing leading coefficient puts a
/// root at `pi`, the tangent infinite).
fn better_root(c: [f64; 3], residual: impl Fn(f64) -> f64) -> (f64, f64) {
    let disc = (c[1] * c[1] - 4.0 * c[2] * c[0]).max(0.0);
    let q = -0.5 * (c[1] + c[1].signum() * disc.sqrt());
    let [a, b] = [q / c[2], c[0] / q];
    let t = match residual(a) <= residual(b) || residual(b).is_nan() {
        true => a,
        false => b,
    };
    (2.0 * t.atan(), t)
}

/// The unit normal of the plane holding every anchor (to rounding), if one does: a plane
/// base, whose mirror image of each mode is a mode.
fn anchors_plane(anchors: &[[[f64; 3]; 2]; 3]) -> Option<Vector3<f64>> {
    let points: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::from(anchors[i / 2][i % 2]));
    let scale = points
        .iter()
        .fold(0.0f64, |m, p| m.max((p - points[0]).norm()));
    // the widest triangle with the first anchor gives the normal
    let normal = (1..6)
        .flat_map(|i| (i + 1..6).map(move |j| (i, j)))
        .map(|(i, j)| (points[i] - points[0]).cross(&(points[j] - points[0])))
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))?;
    // a NaN anchor or three in a line: no plane
    if normal.norm().is_nan() || normal.norm() <= 1e-6 * scale * scale {
        return None;
    }
    let normal = normal.normalize();
    let flat = points
        .iter()
        .all(|p| normal.dot(&(p - points[0])).abs() <= 1e-12 * scale);
    flat.then_some(normal)
}

/// The univariate's real roots in increasing order, at most 16, and their number. On a plane
/// base the univariate is even (a mode's mirror image negates every tangent): its roots are
/// `±sqrt(s)` for the non-negative roots `s` of the polynomial of degree 8 in `t^2`.
fn tangents(u: &[f64; 17], even: bool) -> ([f64; 16], usize) {
    let mut out = [0.0; 16];
    let mut count = 0;
    if even {
        let half: [f64; 9] = std::array::from_fn(|i| u[2 * i]);
        // the squares' roots from just below zero, so that a root at zero is kept
        let squares = real_roots_within(&half, -f64::MIN_POSITIVE, f64::INFINITY);
        for (s, _) in squares.iter() {
            let s = s.max(0.0);
            let t = s.sqrt();
            if t > 0.0 && count < 16 {
                out[count] = -t;
                count += 1;
            }
            if count < 16 {
                out[count] = t;
                count += 1;
            }
        }
    } else {
        for (t, _) in real_roots(u).iter().take(16) {
            out[count] = t;
            count += 1;
        }
    }
    // a leading coefficient that vanished exactly lowered the degree: the root at infinity,
    // the first angle `pi`, is a candidate too (one merely small has its root far out)
    if u[16] == 0.0 && u.iter().any(|k| *k != 0.0) && count < 16 {
        out[count] = f64::INFINITY;
        count += 1;
    }
    (out, count)
}

/// The orthonormal frame of a triangle: `x` along its first side, `z` its normal.
fn triangle_frame(p: &[Vector3<f64>; 3]) -> Matrix3<f64> {
    let x = (p[1] - p[0]).normalize();
    let z = x.cross(&(p[2] - p[0])).normalize();
    Matrix3::from_columns(&[x, z.cross(&x), z])
}

impl<P: 'static, const J: usize> PairedForward<P, J> {
    /// Every assembly mode for the legs' lengths `active`: the solved branches, then one per
    /// missing mode (degenerate where two meet, infeasible where a pair of roots is complex).
    pub fn solve(
        &self,
        active: &[f64; J],
        p: &P,
        options: &ForwardOptions<J>,
    ) -> ForwardSolutions<J, PAIRED_DEGREE> {
        let name = self.joints.first().copied().unwrap_or("");
        let every = |branch| ForwardSolutions::from_branches([branch; PAIRED_DEGREE]);
        let infeasible = || every(ForwardBranch::Infeasible { unknown: name });
        if active.iter().any(|a| !a.is_finite()) {
            return every(ForwardBranch::NotFinite { unknown: name });
        }
        let (anchors, platform) = (self.geometry)(p);
        let length = |i: usize| active.get(i).copied().unwrap_or(f64::NAN);
        let normal = anchors_plane(&anchors);
        let mut circles = [None; 3];
        for (k, circle) in circles.iter_mut().enumerate() {
            let [i, j] = self.pairs[k];
            let [a, b] = anchors[k].map(Vector3::from);
            if length(i) < 0.0 || length(j) < 0.0 {
                return infeasible();
            }
            *circle = Circle::of(a, b, (length(i), length(j)), normal);
        }
        let [Some(c0), Some(c1), Some(c2)] = circles else {
            return infeasible();
        };
        let circles = [c0, c1, c2];
        let b = platform.map(Vector3::from);
        let side = |k: usize, l: usize| (b[k] - b[l]).norm();
        let e01 = side_equation(&c0, &c1, side(0, 1));
        let e12 = side_equation(&c1, &c2, side(1, 2));
        let e20 = side_equation(&c2, &c0, side(2, 0));
        // in t1: E01's coefficients are in t0, E12's in t2
        let e01_in_t1 = in_second(&e01);
        let r = quadratic_resultant(&e01_in_t1, &e12);
        // R(t0, t2) by powers of t2, and E20 in t2 with coefficients in t0
        let r_in_t2: [[f64; 5]; 5] = std::array::from_fn(|m| std::array::from_fn(|i| r[i][m]));
        let u = quartic_quadratic_resultant(&r_in_t2, &e20);
        if u.iter().any(|x| !x.is_finite()) {
            return every(ForwardBranch::NotFinite { unknown: name });
        }
        let frame_b = triangle_frame(&b);
        let mut modes = Modes::<J, PAIRED_DEGREE>::new();
        let (roots, count) = tangents(&u, normal.is_some());
        for &t0 in &roots[..count] {
            let phi0 = 2.0 * t0.atan();
            // t2: the root of E20(t2, t0) where R(t0, t2) vanishes
            let e20_t2: [f64; 3] = std::array::from_fn(|a| at(&e20[a], t0));
            let r_t2: [f64; 5] = std::array::from_fn(|m| at(&r_in_t2[m], t0));
            let (phi2, t2) = better_root(e20_t2, |t| relative(&r_t2, t));
            // t1: the root of E01(t0, t1) where E12(t1, t2) vanishes
            let e01_t1: [f64; 3] = std::array::from_fn(|j| at(&e01_in_t1[j], t0));
            let e12_t1: [f64; 3] = std::array::from_fn(|i| at(&e12[i], t2));
            let (phi1, _) = better_root(e01_t1, |t| relative(&e12_t1, t));
            let points = [
                circles[0].at(phi0),
                circles[1].at(phi1),
                circles[2].at(phi2),
            ];
            let rotation = triangle_frame(&points) * frame_b.transpose();
            let position = points[0] - rotation * b[0];
            let (rotation, position) = match self.inverted {
                false => (rotation, position),
                true => (rotation.transpose(), -(rotation.transpose() * position)),
            };
            let mut pose = Matrix4::identity();
            pose.fixed_view_mut::<3, 3>(0, 0).copy_from(&rotation);
            pose.fixed_view_mut::<3, 1>(0, 3).copy_from(&position);
            let Some(start) = (self.joints_at)(&pose, p) else {
                continue;
            };
            let closes = |q: &[f64; J]| (self.closes)(q, active, active, p, options.closure);
            let polish = |q: &[f64; J]| (self.polish)(active, q, p).ok().map(|s| s.joints);
            modes.offer(start, closes, polish, true);
        }
        modes.branches(&self.joints, name, options)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial constant in the coefficients' variable.
    fn constant<const M: usize, const K: usize>(c: [f64; M]) -> [[f64; K]; M] {
        c.map(|x| std::array::from_fn(|i| if i == 0 { x } else { 0.0 }))
    }

    /// Three points of a platform at the identity pose, each with its two anchors.
    struct Platform {
        points: [[f64; 3]; 3],
        anchors: [[[f64; 3]; 2]; 3],
    }

    /// The "joints" of a pose here: its first three rows, row-major.
    fn rows(t: &Matrix4<f64>, _: &Platform) -> Option<[f64; 12]> {
        Some(std::array::from_fn(|k| t[(k / 4, k % 4)]))
    }

    /// The legs' lengths at the pose `q` (its rows), the rest zero.
    fn lengths(q: &[f64; 12], p: &Platform) -> [f64; 12] {
        let mut out = [0.0; 12];
        for k in 0..3 {
            let b = Vector3::from(p.points[k]);
            let r = Matrix3::from_fn(|i, j| q[4 * i + j]);
            let at = r * b + Vector3::new(q[3], q[7], q[11]);
            for m in 0..2 {
                out[2 * k + m] = (at - Vector3::from(p.anchors[k][m])).norm();
            }
        }
        out
    }

    fn closes(q: &[f64; 12], a: &[f64; 12], _: &[f64; 12], p: &Platform, tol: f64) -> bool {
        let l = lengths(q, p);
        (0..6).all(|i| (l[i] - a[i]).abs() <= tol * (1.0 + a[i]))
    }

    fn no_polish(
        _: &[f64; 12],
        _: &[f64; 12],
        _: &Platform,
    ) -> Result<crate::near::NearSolution<12>, crate::near::NearError> {
        Err(crate::near::NearError::NotFinite)
    }

    #[test]
    fn a_mode_at_the_first_circle_s_angle_pi_is_found() {
        // the first point's anchors on the z axis: its circle's `u` is the y axis, and the
        // point at -y from the centre sits at angle pi, the tangent at infinity
        let p = Platform {
            points: [[0.0, -1.0, 0.3], [1.2, 0.4, 0.5], [-0.8, 0.9, 0.2]],
            anchors: [
                [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
                [[2.0, 0.0, 0.0], [1.0, 1.5, -0.2]],
                [[-1.5, 0.0, 0.0], [-0.5, 2.0, 0.1]],
            ],
        };
        fn geometry(p: &Platform) -> PairedGeometry {
            (p.anchors, p.points)
        }
        let plan = PairedForward::<Platform, 12> {
            joints: ["q"; 12],
            pairs: [[0, 1], [2, 3], [4, 5]],
            geometry,
            inverted: false,
            joints_at: rows,
            polish: no_polish,
            closes,
        };
        let identity = rows(&Matrix4::identity(), &p).unwrap_or([0.0; 12]);
        let legs = lengths(&identity, &p);
        let modes = plan.solve(&legs, &p, &ForwardOptions::default());
        let found = (modes.solutions())
            .any(|(_, q)| q.iter().zip(&identity).all(|(a, b)| (a - b).abs() < 1e-9));
        assert!(found, "{:?}", modes.branches());
        // found once: its root far out on the tangent is no second, degenerate mode
        assert!(
            modes
                .iter()
                .all(|b| !matches!(b, ForwardBranch::Degenerate { .. })),
            "{:?}",
            modes.branches()
        );
    }

    #[test]
    fn the_resultants_are_the_products_over_the_roots() {
        // f = 2 (y - 1)(y + 3), g = -1 (y - 0.5)(y - 2): a2^2 b2^2 prod(alpha - beta)
        let f = constant([-6.0, 4.0, 2.0]);
        let g = constant([-1.0, 2.5, -1.0]);
        let want = 4.0 * ((1.0 - 0.5) * (1.0 - 2.0) * (-3.0 - 0.5) * (-3.0 - 2.0));
        let r = quadratic_resultant(&f, &g);
        assert!((r[0][0] - want).abs() < 1e-12, "{} {want}", r[0][0]);
        assert!(r.iter().flatten().skip(1).all(|x| *x == 0.0));
        // r = (y - 2)(y + 1)(y^2 + 1), c = 3 (y - 1)(y + 4): c2^4 r(1) r(-4)
        let quartic = constant([-2.0, -1.0, -1.0, -1.0, 1.0]);
        let quadratic = constant([-12.0, 9.0, 3.0]);
        let at = |y: f64| (y - 2.0) * (y + 1.0) * (y * y + 1.0);
        let want = 81.0 * at(1.0) * at(-4.0);
        let u = quartic_quadratic_resultant(&quartic, &quadratic);
        assert!((u[0] - want).abs() < 1e-9 * want.abs(), "{} {want}", u[0]);
        assert!(u[1..].iter().all(|x| *x == 0.0));
    }

    #[test]
    fn shared_roots_in_the_coefficients_variables_make_the_resultants_vanish() {
        // f = (y - 0.5)(y + x), g = (y - 0.5)(2 y + z): a root shared at every (x, z)
        let a = [[0.0, -0.5, 0.0], [-0.5, 1.0, 0.0], [1.0, 0.0, 0.0]];
        let b = [[0.0, -0.5, 0.0], [-1.0, 1.0, 0.0], [2.0, 0.0, 0.0]];
        let r = quadratic_resultant(&a, &b);
        assert!(r.iter().flatten().all(|x| x.abs() < 1e-15), "{r:?}");
        // r = (y - 2)(1 + x y^2), c = (y - 2)(y + 3)
        let quartic = [
            [-2.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, -2.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0; 5],
        ];
        let quadratic = constant([-6.0, 1.0, 1.0]);
        let u = quartic_quadratic_resultant(&quartic, &quadratic);
        assert!(u.iter().all(|c| c.abs() < 1e-12), "{u:?}");
    }
}
