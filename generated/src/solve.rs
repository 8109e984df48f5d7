//! Runtime primitives of the closed-form solvers, and the forward kinematics of the hybrid
//! manipulator driven by the generated coefficient functions (`models/hybrid.dh`).

use crate::hybrid::{Hybrid, HybridParams};

/// The real roots of `a cos x + b sin x + c = 0` in `(-pi, pi]`, or why there are none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrigRoots {
    Two([f64; 2]),
    /// `c^2 > a^2 + b^2`: no real angle satisfies the equation.
    Infeasible,
    /// `a = b = 0`: the equation does not determine the angle.
    Degenerate,
}

/// Solves `a cos x + b sin x + c = 0`: `x = atan2(b, a) ± acos(-c / hypot(a, b))`.
#[inline]
pub fn trig_roots(a: f64, b: f64, c: f64) -> TrigRoots {
    match roots_sin_cos(a, b, c) {
        Ok([r0, r1]) => TrigRoots::Two([r0[0], r1[0]]),
        Err(e) => e,
    }
}

/// `(r^2, sqrt(r^2 - c^2))` of `a cos x + b sin x + c = 0`, or why it has no roots: the one
/// feasibility rule of every solver here (`|c| <= (1 + 1e-12) r`, so that a tangent case
/// rounded just past it counts as tangent). Without a square root before the test, as the
/// single-branch solve is a hot path.
#[inline(always)]
fn solvable(a: f64, b: f64, c: f64) -> Result<(f64, f64), TrigRoots> {
    const TANGENT: f64 = (1.0 + 1e-12) * (1.0 + 1e-12);
    let r2 = a * a + b * b;
    if r2.is_nan() || r2 <= 0.0 || !r2.is_finite() || !c.is_finite() {
        return Err(TrigRoots::Degenerate);
    }
    if c * c > TANGENT * r2 {
        return Err(TrigRoots::Infeasible);
    }
    Ok((r2, (r2 - c * c).max(0.0).sqrt()))
}

/// `-c / r`, the cosine of the roots' half distance, within `[-1, 1]`.
#[inline(always)]
fn half_angle_cos(c: f64, r2: f64) -> f64 {
    (-c / r2.sqrt()).clamp(-1.0, 1.0)
}

/// The two roots as `[angle, sin, cos]`, in the order of [`trig_roots`]: the angles
/// `atan2(b, a) ± acos(-c / r)`, their sines and cosines from `a`, `b`, `c` alone
/// (`cos x = (-a c ∓ b d) / r^2`, `sin x = (-b c ± a d) / r^2`, `d = sqrt(r^2 - c^2)`), so a
/// caller that goes on with them needs no `sin_cos`.
#[inline]
pub fn roots_sin_cos(a: f64, b: f64, c: f64) -> Result<[[f64; 3]; 2], TrigRoots> {
    let (r2, d) = solvable(a, b, c)?;
    let (phi, delta) = (b.atan2(a), half_angle_cos(c, r2).acos());
    let inv = 1.0 / r2;
    Ok([
        [
            wrap(phi + delta),
            (-b * c + a * d) * inv,
            (-a * c - b * d) * inv,
        ],
        [
            wrap(phi - delta),
            (-b * c - a * d) * inv,
            (-a * c + b * d) * inv,
        ],
    ])
}

/// Brings `x` in `(-2 pi, 2 pi]` into `(-pi, pi]`.
#[inline]
fn wrap(x: f64) -> f64 {
    use std::f64::consts::PI;
    if x > PI {
        x - 2.0 * PI
    } else if x <= -PI {
        x + 2.0 * PI
    } else {
        x
    }
}

/// One joint-space solution of the forward kinematics, or the step where its branch fails.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForwardBranch {
    /// `[theta1, theta2, theta3, theta4, theta5, L4]`.
    Solved([f64; 6]),
    /// No real solution: the unknown that has none (an index into `Hybrid::KNOWN`).
    Infeasible { unknown: usize },
    /// The step's equation vanished identically (a singular configuration).
    Degenerate { unknown: usize },
}

/// The bits of the branch index a step's result depends on: the steps it reads, and the
/// steps those read.
const fn read_mask(s: usize) -> usize {
    let mut mask = 0;
    let mut t = 0;
    while t < s {
        if Hybrid::FORWARD_READS[s][t] {
            mask |= (1 << t) | read_mask(t);
        }
        t += 1;
    }
    mask
}

const READ_MASKS: [usize; Hybrid::FORWARD_STEPS.len()] = {
    let mut m = [0; Hybrid::FORWARD_STEPS.len()];
    let mut s = 0;
    while s < m.len() {
        m[s] = read_mask(s);
        s += 1;
    }
    m
};

/// The 16 branches after all steps: the known values of each (joints, then leg lengths),
/// their sines and cosines, and the step that failed, if any.
struct Nodes {
    known: [[f64; 10]; 16],
    sc: [[[f64; 2]; 10]; 16],
    failed: [Option<ForwardBranch>; 16],
}

impl Nodes {
    /// Level `s` of the tree holds the 2^s partial branches; a step is solved once per
    /// distinct choice of the earlier roots it reads (`READ_MASKS`).
    fn solve(active: &[f64; 6], p: &HybridParams) -> Nodes {
        let mut start = [0.0; 10];
        let mut start_sc = [[0.0, 1.0]; 10];
        for (i, &a) in Hybrid::ACTIVE_INDEX.iter().zip(active) {
            start[*i] = a;
            if *i < Hybrid::REVOLUTE.len() && Hybrid::REVOLUTE[*i] {
                let (sin, cos) = a.sin_cos();
                start_sc[*i] = [sin, cos];
            }
        }
        let mut n = Nodes {
            known: [start; 16],
            sc: [start_sc; 16],
            failed: [None; 16],
        };
        for (s, (&unknown, &mask)) in Hybrid::FORWARD_UNKNOWNS.iter().zip(&READ_MASKS).enumerate() {
            let width = 1usize << s;
            let mut outcome: [Option<Result<[[f64; 3]; 2], TrigRoots>>; 16] = [None; 16];
            for j in 0..width {
                if n.failed[j].is_some() {
                    n.failed[j + width] = n.failed[j];
                    continue;
                }
                let roots = *outcome[j & mask].get_or_insert_with(|| {
                    let [a, b, c] = Hybrid::FORWARD_STEPS_SC[s](&n.known[j], &n.sc[j], p);
                    roots_sin_cos(a, b, c)
                });
                // children of node j are j (root 0) and j + width (root 1)
                match roots {
                    Ok([r0, r1]) => {
                        n.known[j + width] = n.known[j];
                        n.sc[j + width] = n.sc[j];
                        n.known[j][unknown] = r0[0];
                        n.sc[j][unknown] = [r0[1], r0[2]];
                        n.known[j + width][unknown] = r1[0];
                        n.sc[j + width][unknown] = [r1[1], r1[2]];
                    }
                    Err(e) => {
                        n.failed[j] = Some(match e {
                            TrigRoots::Infeasible => ForwardBranch::Infeasible { unknown },
                            _ => ForwardBranch::Degenerate { unknown },
                        });
                        n.failed[j + width] = n.failed[j];
                    }
                }
            }
        }
        n
    }

    fn branch(&self, k: usize) -> ForwardBranch {
        match self.failed[k] {
            Some(e) => e,
            None => ForwardBranch::Solved(self.joints(k)),
        }
    }

    fn joints(&self, k: usize) -> [f64; 6] {
        std::array::from_fn(|i| self.known[k][i])
    }

    fn joint_sc(&self, k: usize) -> [[f64; 2]; 6] {
        std::array::from_fn(|i| self.sc[k][i])
    }
}

/// All `2^steps = 16` branches of the forward kinematics for the actives
/// `[theta2, L2, L3, L4, L5, L6]` (cm, rad); branch `k` takes root `bit s of k` at step `s`.
/// A step is solved once per distinct choice of the earlier roots it reads
/// (`Hybrid::FORWARD_READS`): for the article's order 1 + 2 + 1 + 2 solves instead of 15.
pub fn forward(active: &[f64; 6], p: &HybridParams) -> [ForwardBranch; 16] {
    let nodes = Nodes::solve(active, p);
    std::array::from_fn(|k| nodes.branch(k))
}

/// The forward kinematics with the end transform of every branch, grouped into distinct poses.
#[derive(Clone, Debug)]
pub struct ForwardSolutions {
    pub branches: [ForwardBranch; 16],
    /// For each solved branch, the index of its pose in `poses`.
    pub pose_of: [Option<usize>; 16],
    /// The distinct poses (the first `pose_count` entries).
    pub poses: [nalgebra::Matrix4<f64>; 16],
    pub pose_count: usize,
}

/// The joints the transform of frame `4_u` reads; the rest are read by the transform from it.
const SPLIT: usize = Hybrid::FRAME_F4U_JOINTS;

/// The branch bits that fix the joints `lo..hi`: the steps solving them and what they read.
const fn joint_mask(lo: usize, hi: usize) -> usize {
    let mut mask = 0;
    let mut s = 0;
    while s < Hybrid::FORWARD_UNKNOWNS.len() {
        let u = Hybrid::FORWARD_UNKNOWNS[s];
        if u >= lo && u < hi {
            mask |= (1 << s) | read_mask(s);
        }
        s += 1;
    }
    mask
}
const PREFIX_MASK: usize = joint_mask(0, SPLIT);
const SUFFIX_MASK: usize = joint_mask(SPLIT, 6);

/// `a * b` for rigid transforms (last rows `0 0 0 1`).
#[inline]
fn affine_mul(a: &nalgebra::Matrix4<f64>, b: &nalgebra::Matrix4<f64>) -> nalgebra::Matrix4<f64> {
    let mut m = nalgebra::Matrix4::identity();
    for r in 0..3 {
        for c in 0..4 {
            m[(r, c)] = a[(r, 0)] * b[(0, c)] + a[(r, 1)] * b[(1, c)] + a[(r, 2)] * b[(2, c)];
        }
        m[(r, 3)] += a[(r, 3)];
    }
    m
}

/// [`forward`] plus `T` of every branch; two branches share a pose when their transforms
/// agree to `1e-9 (1 + |translation|_max)` (Section 3.2: the 16 joint-space solutions give 8 poses).
/// `T = frame_f4u * frame_f4u_to_end`, each factor computed once per distinct choice of the
/// roots that fix the joints it reads.
pub fn forward_with_poses(active: &[f64; 6], p: &HybridParams) -> ForwardSolutions {
    let nodes = Nodes::solve(active, p);
    let mut out = ForwardSolutions {
        branches: std::array::from_fn(|k| nodes.branch(k)),
        pose_of: [None; 16],
        poses: [nalgebra::Matrix4::zeros(); 16],
        pose_count: 0,
    };
    let mut prefixes: [Option<nalgebra::Matrix4<f64>>; 16] = [None; 16];
    let mut suffixes: [Option<nalgebra::Matrix4<f64>>; 16] = [None; 16];
    for k in 0..16 {
        if nodes.failed[k].is_some() {
            continue;
        }
        let (q, sc) = (&nodes.joints(k), &nodes.joint_sc(k));
        let prefix =
            *prefixes[k & PREFIX_MASK].get_or_insert_with(|| Hybrid::frame_f4u_sc(q, sc, p));
        let suffix =
            *suffixes[k & SUFFIX_MASK].get_or_insert_with(|| Hybrid::frame_f4u_to_end_sc(q, sc, p));
        let t = affine_mul(&prefix, &suffix);
        // rotation entries are at most 1 in size, so the translation sets the scale
        let scale = 1e-9 * (1.0 + t[12].abs().max(t[13].abs()).max(t[14].abs()));
        let close = |d: &nalgebra::Matrix4<f64>, i: usize| (d[i] - t[i]).abs() <= scale;
        // translations first (column-major indices 12..15): distinct poses differ there
        let same = (0..out.pose_count).find(|&i| {
            let d = &out.poses[i];
            close(d, 12) && close(d, 13) && close(d, 14) && (0..12).all(|e| close(d, e))
        });
        out.pose_of[k] = Some(same.unwrap_or_else(|| {
            out.poses[out.pose_count] = t;
            out.pose_count += 1;
            out.pose_count - 1
        }));
    }
    out
}

/// One branch of the forward kinematics only (`k` as in [`forward`]): each step solved for
/// the chosen root alone. Returns the joints and their `[sin, cos]`, or why the branch fails.
#[inline]
pub fn forward_branch(
    active: &[f64; 6],
    p: &HybridParams,
    k: usize,
) -> Result<([f64; 6], [[f64; 2]; 6]), ForwardBranch> {
    branch_solve::<true>(active, p, k)
}

/// [`forward_branch`] without the angles (left NaN): only their sines and cosines, which
/// is all the generated `_sc` functions read, at no `atan2` or `acos`.
#[inline]
pub fn forward_branch_sin_cos(
    active: &[f64; 6],
    p: &HybridParams,
    k: usize,
) -> Result<([f64; 6], [[f64; 2]; 6]), ForwardBranch> {
    branch_solve::<false>(active, p, k)
}

#[inline(always)]
fn branch_solve<const ANGLES: bool>(
    active: &[f64; 6],
    p: &HybridParams,
    k: usize,
) -> Result<([f64; 6], [[f64; 2]; 6]), ForwardBranch> {
    let mut known = [0.0; 10];
    let mut sc = [[0.0, 1.0]; 10];
    for (i, &a) in Hybrid::ACTIVE_INDEX.iter().zip(active) {
        known[*i] = a;
        if *i < Hybrid::REVOLUTE.len() && Hybrid::REVOLUTE[*i] {
            let (sin, cos) = Hybrid::sin_cos(a);
            sc[*i] = [sin, cos];
        }
    }
    for (s, &unknown) in Hybrid::FORWARD_UNKNOWNS.iter().enumerate() {
        let [a, b, c] = Hybrid::FORWARD_STEPS_SC[s](&known, &sc, p);
        let r = root_sin_cos::<ANGLES>(a, b, c, (k >> s) & 1 == 1).map_err(|e| match e {
            TrigRoots::Infeasible => ForwardBranch::Infeasible { unknown },
            _ => ForwardBranch::Degenerate { unknown },
        })?;
        known[unknown] = r[0];
        sc[unknown] = [r[1], r[2]];
    }
    Ok((
        std::array::from_fn(|i| known[i]),
        std::array::from_fn(|i| sc[i]),
    ))
}

/// One root of [`roots_sin_cos`] (`second`: the `-acos` one), computing only that one (and
/// its angle only when `ANGLES`).
#[inline(always)]
fn root_sin_cos<const ANGLES: bool>(
    a: f64,
    b: f64,
    c: f64,
    second: bool,
) -> Result<[f64; 3], TrigRoots> {
    let (r2, d) = solvable(a, b, c)?;
    let inv = 1.0 / r2;
    let sign = if second { -1.0 } else { 1.0 };
    let (sin, cos) = ((-b * c + sign * a * d) * inv, (-a * c - sign * b * d) * inv);
    let angle = if ANGLES {
        wrap(b.atan2(a) + sign * half_angle_cos(c, r2).acos())
    } else {
        f64::NAN
    };
    Ok([angle, sin, cos])
}

/// The actives `[theta2, L2, ..., L6]` of a configuration `q = [theta1..theta5, L4]`: its
/// chain joints and the (positive) lengths of its legs. Every forward solution of these
/// actives closes the legs; one of them is `q`.
pub fn actives_of(q: &[f64; 6], p: &HybridParams) -> [f64; 6] {
    let mut known = [0.0; 10];
    known[..6].copy_from_slice(q);
    for (k, sq) in Hybrid::leg_squared(q, p).iter().enumerate() {
        known[6 + k] = sq.sqrt();
    }
    std::array::from_fn(|i| known[Hybrid::ACTIVE_INDEX[i]])
}
