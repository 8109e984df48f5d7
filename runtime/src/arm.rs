//! The closed-form inverse kinematics of a serial arm, from its derived steps: each step
//! yields one joint from equations in the pose and the joints before it, with two roots
//! (`a cos x + b sin x + c = 0`, a quadratic in a prismatic joint) or one (a pair of such
//! equations solved for `cos x` and `sin x`, a linear equation). The two-root steps make a
//! binary tree; each step runs once per node and is shared by the branches below it.

use crate::forward::TransformFn;
use crate::inverse::{
    CoupledSolution, InverseBranch, InverseOptions, InverseSolution, InverseSolutions, RotationFn,
};
use crate::rigid::check_rigid;
use crate::trig::{roots_sin_cos, wrap, NoRoot, TANGENT_TOLERANCE};
use nalgebra::Matrix4;

/// One derived step, as data. The coefficient functions read the joints, then the pose
/// (rotation row-major, then translation), with `[sin, cos]` of each.
#[derive(Clone, Copy)]
pub enum ArmStep<P: 'static, const Q: usize> {
    /// `a cos x + b sin x + c = 0`: `[a, b, c]`, two roots.
    Trig {
        /// The joint index.
        joint: usize,
        /// `[a, b, c]`.
        coefficients: RotationFn<P, Q, 3>,
        /// Whether the equation is in lengths (a translation entry: units of length; a
        /// squared length: its square) rather than rotation entries, which sets the scale
        /// against which `c` counts as zero where `a = b = 0`.
        length_scaled: bool,
    },
    /// `a1 cos x + b1 sin x + c1 = 0` and `a2 cos x + b2 sin x + c2 = 0`: one root.
    Pair {
        /// The joint index.
        joint: usize,
        /// `[a1, b1, c1, a2, b2, c2]`.
        coefficients: RotationFn<P, Q, 6>,
        /// Whether the equations are lengths (their determinant is compared with the squared
        /// size of the pose's translation) rather than rotation entries.
        length_scaled: bool,
    },
    /// `a x + b = 0` for a prismatic joint.
    Linear {
        /// The joint index.
        joint: usize,
        /// `[a, b]`.
        coefficients: RotationFn<P, Q, 2>,
    },
    /// `a x^2 + b x + c = 0` for a prismatic joint: two roots.
    Quadratic {
        /// The joint index.
        joint: usize,
        /// `[a, b, c]`.
        coefficients: RotationFn<P, Q, 3>,
    },
}

impl<P: 'static, const Q: usize> ArmStep<P, Q> {
    fn joint(&self) -> usize {
        match *self {
            ArmStep::Trig { joint, .. }
            | ArmStep::Pair { joint, .. }
            | ArmStep::Linear { joint, .. }
            | ArmStep::Quadratic { joint, .. } => joint,
        }
    }

    fn two_roots(&self) -> bool {
        matches!(self, ArmStep::Trig { .. } | ArmStep::Quadratic { .. })
    }
}

/// An arm's inverse solution as data: what the generated code hands the driver.
///
/// `J` joints, `Q = J + 12` (the joints, then the pose), `S` steps.
pub struct ArmPlan<P: 'static, const J: usize, const Q: usize, const S: usize> {
    /// The joint names.
    pub joints: [&'static str; J],
    /// Whether each joint is revolute.
    pub revolute: [bool; J],
    /// The steps in order, one per joint.
    pub steps: [ArmStep<P, Q>; S],
    /// The end transform, to check each solution against the pose.
    pub transform: TransformFn<P, J>,
}

/// The most steps a plan may have (the walk has one level per step).
pub const MAX_ARM_STEPS: usize = 8;

/// Below this (relative), a pair's determinant counts as zero: the joint is free.
const SINGULAR: f64 = 1e-20;

/// What one step gives at a node.
enum Outcome {
    /// The values with `[sin, cos]` (the second equal to the first for one root).
    Roots([(f64, [f64; 2]); 2]),
    /// The step does not determine its joint (a singular pose).
    Free,
    /// No real value.
    Infeasible,
}

/// A node of the branch tree: the branch bits chosen so far, which bits those are, and the
/// first step whose joint the pose left free on the way here.
#[derive(Clone, Copy)]
struct Node {
    bits: usize,
    assigned: usize,
    free: Option<usize>,
}

struct Walk<'a, const J: usize, const Q: usize, const B: usize> {
    known: [f64; Q],
    sc: [[f64; 2]; Q],
    pose: &'a Matrix4<f64>,
    options: &'a InverseOptions<J>,
    out: &'a mut [InverseBranch<J, J>; B],
    count: usize,
    bit: [usize; MAX_ARM_STEPS],
}

impl<const J: usize, const Q: usize, const B: usize> Walk<'_, J, Q, B> {
    fn fail(&mut self, node: &Node, why: InverseBranch<J, J>) {
        for k in 0..self.count {
            if k & node.assigned == node.bits {
                self.out[k] = why;
            }
        }
    }

    fn set(&mut self, joint: usize, value: (f64, [f64; 2])) {
        if let (Some(x), Some(t)) = (self.known.get_mut(joint), self.sc.get_mut(joint)) {
            *x = value.0;
            *t = value.1;
        }
    }
}

macro_rules! levels {
    ($(($n:expr, $this:ident, $next:ident)),*) => {
        $(
            #[inline(always)]
            fn $this<const B: usize>(&self, node: Node, p: &P, walk: &mut Walk<J, Q, B>) {
                if $n >= S {
                    self.finish(node, p, walk);
                } else {
                    self.level($n, node, p, walk, #[inline(always)] |n, w| self.$next(n, p, w));
                }
            }
        )*
    };
}

impl<P: 'static, const J: usize, const Q: usize, const S: usize> ArmPlan<P, J, Q, S> {
    /// Every branch for the pose `t` of the end frame (`B` = 2 to the number of two-root
    /// steps). Inlined into the generated caller, where the plan is a constant.
    #[inline(always)]
    pub fn solve<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<J>,
    ) -> InverseSolutions<J, J, B> {
        const {
            assert!(
                S <= MAX_ARM_STEPS,
                "an arm plan has at most MAX_ARM_STEPS steps"
            );
            assert!(Q == J + 12, "the known values are the joints and the pose");
        };
        let mut out = InverseSolutions {
            branches: [InverseBranch::Degenerate { unknown: "" }; B],
            count: 0,
            configurations: 0,
            limits: options.limits,
            names: self.joints,
        };
        let mut walk = Walk {
            known: [0.0; Q],
            sc: [[0.0, 1.0]; Q],
            pose: t,
            options,
            out: &mut out.branches,
            count: 0,
            bit: [0; MAX_ARM_STEPS],
        };
        let (bits, two_roots) = self.branch_bits();
        walk.bit = bits;
        walk.count = (1usize << two_roots).min(B);
        if let Err(d) = check_rigid(t, options.rigid_tolerance) {
            walk.out.fill(InverseBranch::NotRigid(d));
            out.count = walk.count;
            return out;
        }
        for k in 0..12 {
            let (r, c) = if k < 9 { (k / 3, k % 3) } else { (k - 9, 3) };
            walk.known[J + k] = t[(r, c)];
        }
        let root = Node {
            bits: 0,
            assigned: 0,
            free: None,
        };
        self.level_0(root, p, &mut walk);
        out.count = walk.count;
        self.configurations(&mut out);
        out
    }

    /// The branch bit of each two-root step (the last such step is bit 0) and their number.
    fn branch_bits(&self) -> ([usize; MAX_ARM_STEPS], usize) {
        let mut bits = [0; MAX_ARM_STEPS];
        let mut next = 0;
        for s in (0..S.min(MAX_ARM_STEPS)).rev() {
            if self.steps[s].two_roots() {
                bits[s] = 1 << next;
                next += 1;
            }
        }
        (bits, next)
    }

    /// The value a free joint takes: the preferred one, else zero.
    fn free_value(&self, joint: usize, options: &InverseOptions<J>) -> (f64, [f64; 2]) {
        let x = options
            .preferred
            .and_then(|q| q.get(joint).copied())
            .unwrap_or(0.0);
        (x, [x.sin(), x.cos()])
    }

    /// Step `s` with the known values.
    #[inline(always)]
    fn outcome(
        &self,
        s: usize,
        known: &[f64; Q],
        sc: &[[f64; 2]; Q],
        p: &P,
        scale: f64,
    ) -> Outcome {
        match self.steps[s] {
            ArmStep::Trig { coefficients, .. } => {
                let [a, b, c] = coefficients(known, sc, p);
                match roots_sin_cos(a, b, c, TANGENT_TOLERANCE) {
                    Ok([r0, r1]) => {
                        Outcome::Roots([(r0[0], [r0[1], r0[2]]), (r1[0], [r1[1], r1[2]])])
                    }
                    Err(NoRoot::Infeasible) => Outcome::Infeasible,
                    Err(NoRoot::Degenerate) => Outcome::Free,
                }
            }
            ArmStep::Pair {
                coefficients,
                length_scaled,
                ..
            } => {
                let [a1, b1, c1, a2, b2, c2] = coefficients(known, sc, p);
                let det = a1 * b2 - a2 * b1;
                let size = if length_scaled { scale * scale } else { 1.0 };
                if det.is_nan() || det.abs() <= SINGULAR * size * size {
                    return Outcome::Free;
                }
                let (c, s) = ((b1 * c2 - b2 * c1) / det, (a2 * c1 - a1 * c2) / det);
                let n = (c * c + s * s).sqrt();
                let one = (s.atan2(c), [s / n, c / n]);
                Outcome::Roots([one, one])
            }
            ArmStep::Linear { coefficients, .. } => {
                let [a, b] = coefficients(known, sc, p);
                if a.is_nan() || a.abs() <= 1e-12 {
                    return Outcome::Free;
                }
                let x = -b / a;
                Outcome::Roots([(x, [0.0, 1.0]), (x, [0.0, 1.0])])
            }
            ArmStep::Quadratic { coefficients, .. } => {
                let [a, b, c] = coefficients(known, sc, p);
                if a.is_nan() || a.abs() <= 1e-12 {
                    if b.abs() <= 1e-12 {
                        return Outcome::Free;
                    }
                    let x = -c / b;
                    return Outcome::Roots([(x, [0.0, 1.0]), (x, [0.0, 1.0])]);
                }
                let disc = b * b - 4.0 * a * c;
                // a tangent rounded just below zero is a double root
                if disc < -TANGENT_TOLERANCE * (b * b + (4.0 * a * c).abs()) || disc.is_nan() {
                    return Outcome::Infeasible;
                }
                let d = disc.max(0.0).sqrt();
                // the root of larger magnitude first, the other from the product of the roots
                let big = -(b + d.copysign(b)) / (2.0 * a);
                let small = if big == 0.0 { 0.0 } else { c / (a * big) };
                let (hi, lo) = if big >= small {
                    (big, small)
                } else {
                    (small, big)
                };
                Outcome::Roots([(hi, [0.0, 1.0]), (lo, [0.0, 1.0])])
            }
        }
    }

    #[inline(always)]
    fn level<const B: usize>(
        &self,
        s: usize,
        node: Node,
        p: &P,
        walk: &mut Walk<J, Q, B>,
        mut next: impl FnMut(Node, &mut Walk<J, Q, B>),
    ) {
        let joint = self.steps[s].joint();
        let bit = walk.bit.get(s).copied().unwrap_or(0);
        let outcome = self.outcome(s, &walk.known, &walk.sc, p, pose_scale(walk.pose));
        let children: &[usize] = if bit == 0 { &[0] } else { &[0, 1] };
        for &k in children {
            let child = Node {
                bits: node.bits | if k == 1 { bit } else { 0 },
                assigned: node.assigned | bit,
                free: node.free,
            };
            match outcome {
                Outcome::Roots(r) => walk.set(joint, r[k]),
                Outcome::Infeasible => {
                    walk.fail(
                        &child,
                        InverseBranch::Infeasible {
                            unknown: self.joints[joint],
                        },
                    );
                    continue;
                }
                Outcome::Free => {
                    let value = self.free_value(joint, walk.options);
                    walk.set(joint, value);
                    let child = Node {
                        free: child.free.or(Some(s)),
                        ..child
                    };
                    next(child, walk);
                    continue;
                }
            }
            next(child, walk);
        }
    }

    levels!(
        (0, level_0, level_1),
        (1, level_1, level_2),
        (2, level_2, level_3),
        (3, level_3, level_4),
        (4, level_4, level_5),
        (5, level_5, level_6),
        (6, level_6, level_7),
        (7, level_7, level_end)
    );

    #[inline(always)]
    fn level_end<const B: usize>(&self, node: Node, p: &P, walk: &mut Walk<J, Q, B>) {
        self.finish(node, p, walk);
    }

    /// A leaf: the preferred representatives, the limits, the pose check, and at a singular
    /// pose how the other joints move with the free one.
    #[inline(always)]
    fn finish<const B: usize>(&self, node: Node, p: &P, walk: &mut Walk<J, Q, B>) {
        let mut joints: [f64; J] = std::array::from_fn(|i| walk.known[i]);
        let sc: [[f64; 2]; J] = std::array::from_fn(|i| walk.sc[i]);
        if let Some(q) = walk.options.preferred {
            for j in 0..J {
                if self.revolute[j] {
                    joints[j] = nearest_turn(joints[j], q[j], walk.options.limits.map(|l| l[j]));
                }
            }
        }
        if let Some(limits) = &walk.options.limits {
            for (j, (&value, &(lo, hi))) in joints.iter().zip(limits).enumerate() {
                if !(lo..=hi).contains(&value) {
                    walk.fail(
                        &node,
                        InverseBranch::OutOfRange {
                            active: self.joints[j],
                            value,
                        },
                    );
                    return;
                }
            }
        }
        let t = (self.transform)(&joints, &sc, p);
        let pose = walk.pose;
        let mut deviation = 0.0f64;
        for r in 0..3 {
            for c in 0..4 {
                deviation = deviation.max((t[(r, c)] - pose[(r, c)]).abs());
            }
        }
        if deviation.is_nan() || deviation > walk.options.pose_tolerance * pose_scale(pose) {
            walk.fail(&node, InverseBranch::Unreachable { deviation });
            return;
        }
        let solution = InverseSolution {
            joints,
            active: joints,
            configuration: 0,
        };
        let branch = match node.free {
            None => InverseBranch::Solved(solution),
            Some(s) => InverseBranch::Coupled(CoupledSolution {
                solution,
                free: self.joints[self.steps[s].joint()],
                moves: self.moves(s, node.bits, &walk.known, &walk.sc, p, pose_scale(pose)),
            }),
        };
        walk.fail(&node, branch);
    }

    /// How the joints move per unit of the joint of step `free`: the steps after it run
    /// again with that joint moved, on the same roots.
    #[cold]
    fn moves(
        &self,
        free: usize,
        bits: usize,
        known: &[f64; Q],
        sc: &[[f64; 2]; Q],
        p: &P,
        scale: f64,
    ) -> [f64; J] {
        const DELTA: f64 = 1e-6;
        let (mut known, mut sc) = (*known, *sc);
        let joint = self.steps[free].joint();
        let before: [f64; J] = std::array::from_fn(|i| known[i]);
        known[joint] += DELTA;
        sc[joint] = [known[joint].sin(), known[joint].cos()];
        let (order, _) = self.branch_bits();
        for (s, step) in self.steps.iter().enumerate().skip(free + 1) {
            let j = step.joint();
            match self.outcome(s, &known, &sc, p, scale) {
                Outcome::Roots(r) => {
                    let k = usize::from(bits & order.get(s).copied().unwrap_or(0) != 0);
                    known[j] = r[k].0;
                    sc[j] = r[k].1;
                }
                Outcome::Free => {}
                Outcome::Infeasible => return [f64::NAN; J],
            }
        }
        std::array::from_fn(|i| {
            let d = known[i] - before[i];
            let d = if self.revolute[i] { wrap(d) } else { d };
            // the exact ratios are small integers; round off the finite difference
            ((d / DELTA) * 1e4).round() / 1e4
        })
    }

    /// Numbers the configurations: solutions with equal joints share one.
    fn configurations<const B: usize>(&self, out: &mut InverseSolutions<J, J, B>) {
        let mut first = [0usize; B];
        let mut n = 0;
        for k in 0..out.count {
            let Some(s) = out.branches[k].solution().copied() else {
                continue;
            };
            let tol = 1e-9 * (1.0 + s.joints.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            let same = first.iter().take(n).position(|&f| {
                out.branches[f]
                    .solution()
                    .is_some_and(|o| (0..J).all(|j| (o.joints[j] - s.joints[j]).abs() <= tol))
            });
            let c = same.unwrap_or_else(|| {
                first[n] = k;
                n += 1;
                n - 1
            });
            if let Some(s) = out.branches[k].solution_mut() {
                s.configuration = c;
            }
        }
        out.configurations = n;
    }
}

/// `1 + |p|`: the scale of lengths in the pose.
fn pose_scale(pose: &Matrix4<f64>) -> f64 {
    1.0 + (0..3).fold(0.0f64, |m, r| m.max(pose[(r, 3)].abs()))
}

/// `x + 2 pi k` nearest to `preferred`, within `limits` when some such value is.
fn nearest_turn(x: f64, preferred: f64, limits: Option<(f64, f64)>) -> f64 {
    use std::f64::consts::TAU;
    if !preferred.is_finite() {
        return x;
    }
    let k = ((preferred - x) / TAU).round();
    let best = x + k * TAU;
    match limits {
        Some((lo, hi)) if !(lo..=hi).contains(&best) => [best - TAU, best + TAU, x]
            .into_iter()
            .filter(|v| (lo..=hi).contains(v))
            .min_by(|a, b| (a - preferred).abs().total_cmp(&(b - preferred).abs()))
            .unwrap_or(x),
        _ => best,
    }
}
