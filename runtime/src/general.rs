//! The inverse kinematics of a six-revolute arm of any structure, from the fourteen
//! equations the build step derived (Raghavan and Roth): every real solution of a pose.
//!
//! The equations are `A(u) m(a, b) = R m(r1, r2)`, with `m` the nine products of `(1, cos,
//! sin)` of two joints and `A` linear in `cos u`, `sin u`. Per pose:
//!
//! 1. a Householder QR of the right side's eight non-constant columns leaves six equations
//!    free of `r1`, `r2`: `S(u) m(a, b) = 0`;
//! 2. in the half-angle tangents of `a` and `b`, these six and their products with the
//!    tangent of `a` are twelve equations, linear in twelve monomials: `M(u) y = 0`;
//! 3. `det M(u)` is a trigonometric polynomial of degree 8 in `u` (its half-angle form, of
//!    degree 24, has `(1 + x^2)^4` as a factor), so seventeen samples give it exactly by
//!    the discrete Fourier transform; its real roots come certified from [`crate::real_roots_touching`] in
//!    the tangent of `u` measured from a sample where it is largest (no root at infinity);
//! 4. each root's null vector of `M(u)` gives `a` and `b`; the QR's triangle gives `r1`, `r2`;
//!    the pose gives the last joint `e` as a turn about its axis;
//! 5. Newton's method on the pose equations with the chain's Jacobian polishes each solution,
//!    and the pose check decides it.
//!
//! Sixteen branches: one per root of the degree-16 polynomial. A real root whose
//! configuration reproduces the pose is solved; one that does not (a complex pair that
//! rounding made real) is infeasible with how far it missed; a second root at the same
//! configuration (a double root: two solutions meeting at a singular set) is degenerate; the
//! complex roots are infeasible at an infinite distance.

use crate::rigid::{check_rigid, length_scale, pose_deviation};
use crate::roots::{real_roots_touching, RealRoots, RootKind};
use crate::solutions::{InverseBranch, InverseOptions, InverseSolution, InverseSolutions};
use nalgebra::{Matrix4, SMatrix};
use std::f64::consts::{PI, TAU};

/// The solutions of a general six-revolute arm: one per root of its degree-16 polynomial.
pub const GENERAL_BRANCHES: usize = 16;

/// The number of equations.
const EQUATIONS: usize = 14;

/// How near zero a local minimum of the univariate counts as a double root (relative to
/// the size of its terms): the sampled determinant carries the rounding of twelve-fold
/// products. Only a candidate, which Newton's method and the pose check decide.
const TOUCH: f64 = 1e-6;

/// The samples of `det M(u)`: `2 * 8 + 1`.
const SAMPLES: usize = 17;

/// A general arm's inverse as data: the generated functions that give its equations.
pub struct GeneralPlan<P: 'static> {
    /// The joint names.
    pub joints: [&'static str; 6],
    /// The joint in each role: `u` (the univariate's), `a`, `b`, `r1`, `r2`, `e`.
    pub roles: [usize; 6],
    /// Whether `e` is the first joint (the loop read from the tool) rather than the last.
    pub from_tool: bool,
    /// The six pose vectors of the right side, from the pose (rotation row-major, then
    /// translation).
    pub vectors: fn(&[f64; 12], &P) -> [f64; 6],
    /// The left side's coefficients, 14 x 27.
    pub lhs: fn(&[f64; 6], &P) -> [f64; 378],
    /// The right side's coefficients from the pose vectors, 14 x 9.
    pub rhs: fn(&[f64; 6], &P) -> [f64; 126],
    /// The axis of `e` in the frame it turns in.
    pub axis: fn(&[f64; 6], &P) -> [f64; 3],
    /// The chain's end transform.
    pub transform: fn(&[f64; 6], &P) -> Matrix4<f64>,
    /// The Jacobian `[omega; v]` of the end frame's origin.
    pub jacobian: fn(&[f64; 6], &P) -> SMatrix<f64, 6, 6>,
}

type Square = [[f64; 12]; 12];

/// The QR factorisation of the right side's columns: reflectors and triangle.
struct Householder {
    /// Each reflector `I - tau v v^T`, zero above its column.
    v: [[f64; EQUATIONS]; 8],
    /// `2 / |v|^2` of each (zero for a column already reduced).
    tau: [f64; 8],
    /// The diagonal of the triangle.
    diagonal: [f64; 8],
    /// The triangle above the diagonal (the columns after the reflections).
    r: [[f64; EQUATIONS]; 8],
}

impl Householder {
    /// Factorises the columns `a[c]` (each a column of 14).
    fn new(mut a: [[f64; EQUATIONS]; 8]) -> Householder {
        let mut v = [[0.0; EQUATIONS]; 8];
        let mut tau = [0.0; 8];
        let mut diagonal = [0.0; 8];
        for c in 0..8 {
            let norm = a[c][c..].iter().map(|x| x * x).sum::<f64>().sqrt();
            let alpha = if a[c][c] > 0.0 { -norm } else { norm };
            let mut h = [0.0; EQUATIONS];
            h[c..].copy_from_slice(&a[c][c..]);
            h[c] -= alpha;
            let hh: f64 = h[c..].iter().map(|x| x * x).sum();
            tau[c] = if hh > 0.0 { 2.0 / hh } else { 0.0 };
            diagonal[c] = alpha;
            v[c] = h;
            for col in a.iter_mut().skip(c + 1) {
                reflect(&h, tau[c], c, col);
            }
        }
        Householder {
            v,
            tau,
            diagonal,
            r: a,
        }
    }

    /// `Q^T x`.
    fn apply(&self, x: &mut [f64; EQUATIONS]) {
        for (c, h) in self.v.iter().enumerate() {
            reflect(h, self.tau[c], c, x);
        }
    }

    /// The least-squares solution of the columns against `b` (already `Q^T b`).
    fn solve(&self, qb: &[f64; EQUATIONS]) -> [f64; 8] {
        let mut x = [0.0; 8];
        for i in (0..8).rev() {
            let above: f64 = (i + 1..8).map(|j| self.r[j][i] * x[j]).sum();
            x[i] = (qb[i] - above) / self.diagonal[i];
        }
        x
    }
}

/// `x - tau (h . x) h` for `h` zero before `from`.
fn reflect(h: &[f64; EQUATIONS], tau: f64, from: usize, x: &mut [f64; EQUATIONS]) {
    let f = tau
        * (h[from..].iter().zip(&x[from..]))
            .map(|(a, b)| a * b)
            .sum::<f64>();
    for (x, h) in x[from..].iter_mut().zip(&h[from..]) {
        *x -= f * h;
    }
}

/// `(1 + t^2) (1, cos, sin)` in the half-angle tangent `t`, ascending powers.
const HALF_ANGLE: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];

/// The LU factorisation of `m` with partial pivoting, in place: the row order and the sign
/// of its permutation.
fn lu(m: &mut Square) -> ([usize; 12], f64) {
    let mut order: [usize; 12] = std::array::from_fn(|k| k);
    let mut sign = 1.0;
    for c in 0..12 {
        let mut p = c;
        for r in c + 1..12 {
            if m[r][c].abs() > m[p][c].abs() {
                p = r;
            }
        }
        if p != c {
            m.swap(p, c);
            order.swap(p, c);
            sign = -sign;
        }
        let pivot = m[c];
        if pivot[c] == 0.0 {
            continue;
        }
        let inverse = 1.0 / pivot[c];
        for row in m.iter_mut().skip(c + 1) {
            let f = row[c] * inverse;
            row[c] = f;
            for (x, y) in row[c + 1..].iter_mut().zip(&pivot[c + 1..]) {
                *x -= f * y;
            }
        }
    }
    (order, sign)
}

/// The determinant by elimination with partial pivoting.
fn det(mut m: Square) -> f64 {
    let (_, sign) = lu(&mut m);
    (0..12).fold(sign, |d, k| d * m[k][k])
}

/// A vector `y` with `m y = 0` as nearly as `m` (singular to rounding at a root) allows: two
/// steps of inverse iteration from a fixed vector, each of which magnifies the null direction
/// by the ratio of the two smallest singular values (the second also where the first vector
/// happened to lie near the range).
fn null_vector(mut m: Square) -> [f64; 12] {
    let size = m.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    let (order, _) = lu(&mut m);
    // a zero pivot is the null direction itself: a tiny one keeps the solve finite
    let floor = f64::EPSILON * size.max(f64::MIN_POSITIVE);
    let mut y: [f64; 12] = std::array::from_fn(|k| 1.0 + (1.7 * k as f64).sin() / 2.0);
    for _ in 0..2 {
        let mut z: [f64; 12] = std::array::from_fn(|i| y[order[i]]);
        for i in 0..12 {
            let below: f64 = m[i][..i].iter().zip(&z[..i]).map(|(a, b)| a * b).sum();
            z[i] -= below;
        }
        for i in (0..12).rev() {
            let above: f64 = (m[i][i + 1..].iter().zip(&z[i + 1..]))
                .map(|(a, b)| a * b)
                .sum();
            let pivot = if m[i][i].abs() < floor {
                floor
            } else {
                m[i][i]
            };
            z[i] = (z[i] - above) / pivot;
        }
        let scale = z.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        if !(scale > 0.0 && scale.is_finite()) {
            break;
        }
        y = z.map(|x| x / scale);
    }
    y
}

/// An angle from its half-angle tangent's monomials `y[i]` and `y[i + step]` (the tangent is
/// their ratio), read where they are largest.
fn half_angle(y: &[f64; 12], pairs: impl Iterator<Item = usize>, step: usize) -> f64 {
    let (mut num, mut den, mut best) = (0.0, 1.0, -1.0);
    for i in pairs {
        let size = y[i].abs() + y[i + step].abs();
        if size > best {
            (num, den, best) = (y[i + step], y[i], size);
        }
    }
    // tan(x / 2) = num / den for either sign of both
    2.0 * num.atan2(den)
}

/// The axis-angle vector of a rotation near the identity (exact in direction, `sin` of the
/// angle in length), enough for Newton's steps.
fn vee(r: &nalgebra::Matrix3<f64>) -> [f64; 3] {
    [
        0.5 * (r[(2, 1)] - r[(1, 2)]),
        0.5 * (r[(0, 2)] - r[(2, 0)]),
        0.5 * (r[(1, 0)] - r[(0, 1)]),
    ]
}

/// The six equations free of `r1`, `r2` and the QR that found them.
struct Eliminated {
    /// `M(u) = m[0] + m[1] cos u + m[2] sin u`.
    m: [Square; 3],
    /// The fourteen equations' left sides less the right side's constant: `A(u)`.
    a: [[f64; 27]; EQUATIONS],
    qr: Householder,
}

impl<P: 'static> GeneralPlan<P> {
    /// Every branch for the pose `t` of the end frame. Inlined into the generated caller.
    #[inline(always)]
    pub fn solve<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<6>,
    ) -> InverseSolutions<6, 6, B> {
        let count = GENERAL_BRANCHES.min(B);
        let mut out = InverseSolutions::to_fill(count, options.limits, self.joints);
        if let Err(d) = check_rigid(t, options.rigid_tolerance) {
            out.branches[..count].fill(InverseBranch::NotRigid(d));
            return out;
        }
        // a complex root: no real configuration at any distance
        let no_root = InverseBranch::Infeasible {
            unknown: self.joints[self.roles[0]],
            distance: f64::INFINITY,
        };
        out.branches[..count].fill(no_root);
        let e = self.eliminate(t, p);
        let (roots, shift) = self.univariate(&e);
        let scale = length_scale(t);
        let mut found = [[0.0; 6]; GENERAL_BRANCHES];
        let mut n = 0;
        // a double root (or a near-double one) takes two branches: the second is the first's
        // twin (degenerate) where it solves, and as the first where it does not
        for (x, kind) in roots.iter() {
            let double = kind == RootKind::Multiple;
            if n + usize::from(double) >= count {
                break;
            }
            let u = wrap(shift + 2.0 * x.atan());
            let q = self.back_substitute(&e, u, t, p);
            let (q, deviation) = self.polish(q, t, p, scale);
            out.branches[n] = self.branch(q, deviation, &found[..n], options, scale);
            found[n] = q;
            n += 1;
            if double {
                out.branches[n] = match out.branches[n - 1] {
                    InverseBranch::Solved(_) => InverseBranch::Degenerate {
                        unknown: self.joints[self.roles[0]],
                    },
                    b => b,
                };
                found[n] = q;
                n += 1;
            }
        }
        let mut configurations = 0;
        for branch in out.branches[..count].iter_mut() {
            if let Some(s) = branch.solution_mut() {
                s.configuration = configurations;
                configurations += 1;
            }
        }
        out.configurations = configurations;
        out
    }

    /// Steps 1 and 2: the six equations free of the right side's joints.
    #[inline(always)]
    fn eliminate(&self, t: &Matrix4<f64>, p: &P) -> Eliminated {
        let mut pose = [0.0; 12];
        for (k, x) in pose.iter_mut().enumerate() {
            let (r, c) = if k < 9 { (k / 3, k % 3) } else { (k - 9, 3) };
            *x = t[(r, c)];
        }
        let v = (self.vectors)(&pose, p);
        let lhs = (self.lhs)(&v, p);
        let rhs = (self.rhs)(&v, p);
        // equations in lengths to the power 1, 0, 2, 1, 1, 3: each divided by the largest
        // length's (the scales' index 0: one length, 1: none, 2: two, 3: three)
        let length = (0..27 * 3)
            .fold(0.0f64, |m, k| m.max(lhs[k].abs()))
            .max(f64::MIN_POSITIVE);
        let inverse = 1.0 / length;
        let scales = [inverse, 1.0, inverse * inverse, inverse * inverse * inverse];
        let powers = [0, 0, 0, 1, 1, 1, 2, 0, 0, 0, 0, 3, 3, 3];
        let mut a = [[0.0; 27]; EQUATIONS];
        let mut columns = [[0.0; EQUATIONS]; 8];
        for k in 0..EQUATIONS {
            let f = scales[powers[k]];
            for i in 0..27 {
                a[k][i] = f * lhs[27 * k + i];
            }
            a[k][0] -= f * rhs[9 * k];
            for c in 0..8 {
                columns[c][k] = f * rhs[9 * k + 1 + c];
            }
        }
        let qr = Householder::new(columns);
        // S(u) = s[0] + s[1] cos u + s[2] sin u, 6 x 9, then M's three parts from it
        let mut m = [[[0.0; 12]; 12]; 3];
        for (part, mp) in m.iter_mut().enumerate() {
            for (j, half_a) in HALF_ANGLE.iter().enumerate() {
                for (k, half_b) in HALF_ANGLE.iter().enumerate() {
                    let mut col: [f64; EQUATIONS] =
                        std::array::from_fn(|e| a[e][9 * part + 3 * j + k]);
                    qr.apply(&mut col);
                    for r in 0..6 {
                        let c = col[8 + r];
                        for (pa, ha) in half_a.iter().enumerate() {
                            for (pb, hb) in half_b.iter().enumerate() {
                                let w = c * ha * hb;
                                mp[r][3 * pa + pb] += w;
                                mp[r + 6][3 * (pa + 1) + pb] += w;
                            }
                        }
                    }
                }
            }
        }
        Eliminated { m, a, qr }
    }

    /// `M(u)`: the six equations and their products with `a`'s tangent, in the twelve
    /// monomials `t_a^i t_b^j` at `3 i + j`.
    fn matrix(e: &Eliminated, u: f64) -> Square {
        let (su, cu) = u.sin_cos();
        let [m0, mc, ms] = &e.m;
        std::array::from_fn(|r| std::array::from_fn(|c| m0[r][c] + cu * mc[r][c] + su * ms[r][c]))
    }

    /// Step 3: the real roots of `det M(u)` as tangents of `(u - shift) / 2`, and `shift`.
    #[inline(always)]
    fn univariate(&self, e: &Eliminated) -> (RealRoots<17>, f64) {
        let mut g = [0.0; SAMPLES];
        let step = TAU / SAMPLES as f64;
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = det(Self::matrix(e, step * i as f64));
        }
        let largest = (0..SAMPLES)
            .max_by(|&i, &j| g[i].abs().total_cmp(&g[j].abs()))
            .unwrap_or(0);
        let size = g[largest].abs();
        let size = if size > 0.0 && size.is_finite() {
            size
        } else {
            1.0
        };
        // the Fourier coefficients of g(shift + phi), with phi = pi at the largest sample
        let shift = step * largest as f64 - PI;
        let mut a = [0.0; 9];
        let mut b = [0.0; 9];
        for (i, gi) in g.iter().enumerate() {
            let phi = step * i as f64 - shift;
            for k in 0..9 {
                let (s, c) = (k as f64 * phi).sin_cos();
                a[k] += gi / size * c;
                b[k] += gi / size * s;
            }
        }
        let n = SAMPLES as f64;
        a[0] /= n;
        for k in 1..9 {
            a[k] *= 2.0 / n;
            b[k] *= 2.0 / n;
        }
        let c = tangent_polynomial(&a, &b);
        (
            real_roots_touching(&c, (f64::NEG_INFINITY, f64::INFINITY), TOUCH),
            shift,
        )
    }

    /// Step 4: the configuration of the root `u`.
    #[inline(always)]
    fn back_substitute(&self, e: &Eliminated, u: f64, t: &Matrix4<f64>, p: &P) -> [f64; 6] {
        let [ju, ja, jb, jr1, jr2, je] = self.roles;
        let y = null_vector(Self::matrix(e, u));
        let qa = half_angle(&y, (0..3).flat_map(|i| (0..3).map(move |j| 3 * i + j)), 3);
        let qb = half_angle(&y, (0..4).flat_map(|i| (0..2).map(move |j| 3 * i + j)), 1);
        let (pa, pb) = ([1.0, qa.cos(), qa.sin()], [1.0, qb.cos(), qb.sin()]);
        let m: [f64; 9] = std::array::from_fn(|i| pa[i / 3] * pb[i % 3]);
        let (su, cu) = u.sin_cos();
        let mut b: [f64; EQUATIONS] = std::array::from_fn(|k| {
            (0..9)
                .map(|i| (e.a[k][i] + cu * e.a[k][9 + i] + su * e.a[k][18 + i]) * m[i])
                .sum()
        });
        e.qr.apply(&mut b);
        let x = e.qr.solve(&b);
        // columns: the products 3 i + j (i for r1, j for r2) less the constant
        let (c1, s1, c2, s2) = (x[2], x[5], x[0], x[1]);
        let mut q = [0.0; 6];
        q[ju] = u;
        q[ja] = qa;
        q[jb] = qb;
        q[jr1] = s1.atan2(c1);
        q[jr2] = s2.atan2(c2);
        q[je] = 0.0;
        // e: the turn about its axis that takes the chain at e = 0 to the pose
        let f = (self.transform)(&q, p);
        let (fr, tr) = (f.fixed_view::<3, 3>(0, 0), t.fixed_view::<3, 3>(0, 0));
        let turn = if self.from_tool {
            tr * fr.transpose()
        } else {
            fr.transpose() * tr
        };
        let w = (self.axis)(&q, p);
        let sin = vee(&turn).iter().zip(w).map(|(a, b)| a * b).sum::<f64>();
        let cos = 0.5 * (turn.trace() - 1.0);
        q[je] = sin.atan2(cos);
        q
    }

    /// Step 5: Newton's method on the pose from `q`, and the deviation it leaves.
    #[inline(always)]
    fn polish(&self, mut q: [f64; 6], t: &Matrix4<f64>, p: &P, scale: f64) -> ([f64; 6], f64) {
        let mut f = (self.transform)(&q, p);
        let mut deviation = pose_deviation(&f, t, true, true);
        for _ in 0..8 {
            // done, or NaN
            if deviation.is_nan() || deviation <= 1e-14 * scale {
                break;
            }
            let rotation = t.fixed_view::<3, 3>(0, 0) * f.fixed_view::<3, 3>(0, 0).transpose();
            let w = vee(&rotation);
            let mut err = nalgebra::Vector6::zeros();
            for k in 0..3 {
                err[k] = w[k];
                err[3 + k] = t[(k, 3)] - f[(k, 3)];
            }
            let Some(dq) = (self.jacobian)(&q, p).lu().solve(&err) else {
                break;
            };
            let mut next = q;
            for k in 0..6 {
                next[k] += dq[k];
            }
            let g = (self.transform)(&next, p);
            let d = pose_deviation(&g, t, true, true);
            // no better, or NaN
            if d.is_nan() || d >= deviation {
                break;
            }
            (q, f, deviation) = (next, g, d);
        }
        for x in q.iter_mut() {
            *x = wrap(*x);
        }
        (q, deviation)
    }

    /// The branch of a root's configuration: solved where it reproduces the pose (a repeat
    /// of an earlier one is degenerate), infeasible by how far it misses where it does not.
    fn branch(
        &self,
        q: [f64; 6],
        deviation: f64,
        earlier: &[[f64; 6]],
        options: &InverseOptions<6>,
        scale: f64,
    ) -> InverseBranch<6, 6> {
        let tolerance = options.pose_tolerance * scale;
        let misses = deviation.is_nan() || deviation > tolerance;
        if misses && options.pose_tolerance.is_finite() {
            // NaN where the configuration overflowed: no real configuration near
            return InverseBranch::Infeasible {
                unknown: self.joints[self.roles[0]],
                distance: if deviation.is_nan() {
                    f64::INFINITY
                } else {
                    deviation
                },
            };
        }
        let same = |a: &[f64; 6]| a.iter().zip(&q).all(|(x, y)| wrap(x - y).abs() <= 1e-7);
        if earlier.iter().any(same) {
            return InverseBranch::Degenerate {
                unknown: self.joints[self.roles[0]],
            };
        }
        let mut joints = q;
        if let Err(out) = crate::arm::admit(&mut joints, |_| true, options, &self.joints) {
            return out;
        }
        InverseBranch::Solved(InverseSolution {
            joints,
            active: joints,
            configuration: 0,
            deviation,
        })
    }
}

/// `x` in `(-pi, pi]`.
fn wrap(x: f64) -> f64 {
    crate::trig::wrap(x)
}

/// `(1 + x^2)^8 g` for `g(phi) = a_0 + sum a_k cos k phi + b_k sin k phi` and `x = tan(phi /
/// 2)`: `cos k phi + i sin k phi = (1 + i x)^(2k) / (1 + x^2)^k`. Ascending coefficients.
fn tangent_polynomial(a: &[f64; 9], b: &[f64; 9]) -> [f64; 17] {
    let mut out = [0.0; 17];
    // (1 + i x)^(2k) as (re, im) coefficient arrays, and (1 + x^2)^(8 - k)
    let mut re = [0.0; 17];
    let mut im = [0.0; 17];
    re[0] = 1.0;
    for k in 0..9 {
        if k > 0 {
            // multiply by (1 + i x)^2 = 1 - x^2 + 2 i x
            let (r0, i0) = (re, im);
            re = [0.0; 17];
            im = [0.0; 17];
            for d in 0..15 {
                re[d] += r0[d];
                im[d] += i0[d];
                re[d + 2] -= r0[d];
                im[d + 2] -= i0[d];
                re[d + 1] -= 2.0 * i0[d];
                im[d + 1] += 2.0 * r0[d];
            }
        }
        let mut term = [0.0; 17];
        for d in 0..17 {
            term[d] = a[k] * re[d] + b[k] * im[d];
        }
        for _ in k..8 {
            // times (1 + x^2)
            for d in (2..17).rev() {
                term[d] += term[d - 2];
            }
        }
        for d in 0..17 {
            out[d] += term[d];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tangent form of a trigonometric polynomial agrees with it at every angle.
    #[test]
    fn tangent_polynomial_is_the_trigonometric_one() {
        let a: [f64; 9] = std::array::from_fn(|k| 0.3 * k as f64 - 1.0);
        let b: [f64; 9] = std::array::from_fn(|k| if k == 0 { 0.0 } else { 0.7 - 0.2 * k as f64 });
        let c = tangent_polynomial(&a, &b);
        for i in 0..50 {
            let phi = -3.0 + 0.12 * i as f64;
            let g: f64 = (0..9)
                .map(|k| a[k] * (k as f64 * phi).cos() + b[k] * (k as f64 * phi).sin())
                .sum();
            let x = (phi / 2.0).tan();
            let p: f64 = c.iter().rev().fold(0.0, |s, v| s * x + v);
            let expected = g * (1.0 + x * x).powi(8);
            assert!(
                (p - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                "{phi}: {p} vs {expected}"
            );
        }
    }

    /// The null vector of a matrix of rank 11 is its kernel.
    #[test]
    fn null_vector_of_rank_eleven() {
        let mut m = [[0.0; 12]; 12];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { 3.0 } else { 0.0 };
            }
        }
        // the last row a combination of two others
        m[11] = std::array::from_fn(|j| 2.0 * m[0][j] - m[5][j]);
        let y = null_vector(m);
        let size = y.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for row in &m {
            let r: f64 = row.iter().zip(&y).map(|(a, b)| a * b).sum();
            assert!(r.abs() < 1e-12 * size, "{r}");
        }
        let hadamard: f64 = m
            .iter()
            .map(|row| row.iter().map(|x| x * x).sum::<f64>().sqrt())
            .product();
        assert!(
            det(m).abs() < 1e-12 * hadamard,
            "{} against {hadamard}",
            det(m)
        );
    }
}
