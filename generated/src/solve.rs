//! Runtime primitives of the closed-form solvers, and the forward kinematics of the hybrid
//! manipulator driven by the generated coefficient functions (`models/hybrid.dh`).

use crate::hybrid::{Hybrid, HybridParams};
use std::f64::consts::PI;

/// The real roots of `a cos x + b sin x + c = 0` in `(-pi, pi]`, or why there are none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrigRoots {
    Two([f64; 2]),
    /// `c^2 > a^2 + b^2`: no real angle satisfies the equation.
    Infeasible,
    /// `a = b = 0`: the equation does not determine the angle.
    Degenerate,
}

fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI {
        y + 2.0 * PI
    } else {
        y
    }
}

/// Solves `a cos x + b sin x + c = 0`: `x = atan2(b, a) ± acos(-c / hypot(a, b))`.
pub fn trig_roots(a: f64, b: f64, c: f64) -> TrigRoots {
    let r = a.hypot(b);
    if r.is_nan() || r <= 0.0 || !r.is_finite() || !c.is_finite() {
        return TrigRoots::Degenerate;
    }
    let ratio = -c / r;
    // Rounding can push a tangent case just past 1.
    let ratio = if ratio.abs() > 1.0 && ratio.abs() < 1.0 + 1e-12 {
        ratio.signum()
    } else {
        ratio
    };
    if ratio.abs() > 1.0 {
        return TrigRoots::Infeasible;
    }
    let phi = b.atan2(a);
    let delta = ratio.acos();
    TrigRoots::Two([wrap(phi + delta), wrap(phi - delta)])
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

/// All `2^steps = 16` branches of the forward kinematics for the actives
/// `[theta2, L2, L3, L4, L5, L6]` (cm, rad); branch `k` takes root `bit s of k` at step `s`.
/// Branches share the steps before they split, so the 4 steps cost 1 + 2 + 4 + 8 solves.
pub fn forward(active: &[f64; 6], p: &HybridParams) -> [ForwardBranch; 16] {
    const STEPS: usize = Hybrid::FORWARD_STEPS.len();
    let mut start = [0.0; 10];
    for (i, &a) in Hybrid::ACTIVE_INDEX.iter().zip(active) {
        start[*i] = a;
    }
    // level s holds the 2^s partial branches after s steps (None once a branch has failed)
    let mut level: [Result<[f64; 10], ForwardBranch>; 16] = [Ok(start); 16];
    for s in 0..STEPS {
        let width = 1usize << s;
        let unknown = Hybrid::FORWARD_UNKNOWNS[s];
        let step = Hybrid::FORWARD_STEPS[s];
        // children of node j are j (root 0) and j + width (root 1)
        for j in 0..width {
            let parent = level[j];
            let (first, second) = match parent {
                Ok(known) => {
                    let [a, b, c] = step(&known, p);
                    match trig_roots(a, b, c) {
                        TrigRoots::Two(r) => {
                            let (mut k0, mut k1) = (known, known);
                            k0[unknown] = r[0];
                            k1[unknown] = r[1];
                            (Ok(k0), Ok(k1))
                        }
                        TrigRoots::Infeasible => {
                            let e = Err(ForwardBranch::Infeasible { unknown });
                            (e, e)
                        }
                        TrigRoots::Degenerate => {
                            let e = Err(ForwardBranch::Degenerate { unknown });
                            (e, e)
                        }
                    }
                }
                Err(e) => (Err(e), Err(e)),
            };
            level[j] = first;
            level[j + width] = second;
        }
    }
    level.map(|b| match b {
        Ok(k) => ForwardBranch::Solved([k[0], k[1], k[2], k[3], k[4], k[5]]),
        Err(e) => e,
    })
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

/// [`forward`] plus `T` of every branch; two branches share a pose when their transforms
/// agree to `1e-9` relative (Section 3.2: the 16 joint-space solutions give 8 poses).
pub fn forward_with_poses(active: &[f64; 6], p: &HybridParams) -> ForwardSolutions {
    let branches = forward(active, p);
    let mut out = ForwardSolutions {
        branches,
        pose_of: [None; 16],
        poses: [nalgebra::Matrix4::zeros(); 16],
        pose_count: 0,
    };
    for (k, b) in branches.iter().enumerate() {
        let ForwardBranch::Solved(q) = b else {
            continue;
        };
        let t = Hybrid::transform(q, p);
        let scale = 1e-9 * (1.0 + t.abs().max());
        let same = (0..out.pose_count).find(|&i| (out.poses[i] - t).abs().max() <= scale);
        out.pose_of[k] = Some(same.unwrap_or_else(|| {
            out.poses[out.pose_count] = t;
            out.pose_count += 1;
            out.pose_count - 1
        }));
    }
    out
}
