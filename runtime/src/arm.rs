//! The closed-form inverse kinematics of a serial arm, from its derived steps: each step
//! yields one joint from equations in the pose and the joints before it, with two roots
//! (`a cos x + b sin x + c = 0`, a quadratic in a prismatic joint) or one (a pair of such
//! equations solved for `cos x` and `sin x`, a linear equation). The two-root steps make a
//! binary tree; each step runs once per node and is shared by the branches below it, and the
//! tree is walked depth first, each depth its own instantiation (so the plan, a constant,
//! folds into straight code).

use crate::lanes::{Lanes, TransformLanesFn};
use crate::rigid::{check_rigid, length_scale};
use crate::solutions::{
    unit_rate, CoupledSolution, InverseBranch, InverseOptions, InverseSolution, InverseSolutions,
    FREE_STEP,
};
use crate::task::PoseTask;
use crate::trig::{atan2, roots_sin_cos_fast, wrap, NoRoot, TANGENT_TOLERANCE};
use nalgebra::Matrix4;

/// A step's coefficients from the joints followed by the pose (rotation row-major, then
/// translation) and `[sin, cos]` of the joints.
pub type ArmFn<P, const Q: usize, const J: usize, const N: usize> =
    fn(&[f64; Q], &[[f64; 2]; J], &P) -> [f64; N];

/// One derived step, as data.
pub enum ArmStep<P: 'static, const Q: usize, const J: usize> {
    /// `a cos x + b sin x + c = 0`: `[a, b, c]`, two roots.
    Trig {
        /// The joint index.
        joint: usize,
        /// `[a, b, c]`.
        coefficients: ArmFn<P, Q, J, 3>,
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
        coefficients: ArmFn<P, Q, J, 6>,
        /// Whether the equations are lengths (their determinant is compared with the squared
        /// size of the pose's translation) rather than rotation entries.
        length_scaled: bool,
        /// Its value at some nodes from a sibling's, where the derivation proved it.
        mirror: Option<Mirror>,
    },
    /// `a x + b = 0` for a prismatic joint.
    Linear {
        /// The joint index.
        joint: usize,
        /// `[a, b]`.
        coefficients: ArmFn<P, Q, J, 2>,
    },
    /// `a x^2 + b x + c = 0` for a prismatic joint: two roots.
    Quadratic {
        /// The joint index.
        joint: usize,
        /// `[a, b, c]`.
        coefficients: ArmFn<P, Q, J, 3>,
    },
}

/// A one-root step's value at the nodes below an earlier two-root step's second root,
/// from its value at the matching node below the first (derived: the equations there are
/// its own with the signs of `cos x`, `sin x` changed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    /// The bit in which a node's index differs from its partner's (set at the second root).
    pub partner: usize,
    /// `cos x` at the node is `cos` times the partner's.
    pub cos: f64,
    /// `sin x` at the node is `sin` times the partner's.
    pub sin: f64,
}

impl Mirror {
    /// The value from the partner's: `x`, `-x`, `pi - x` or `x + pi`, in `(-pi, pi]`.
    #[inline(always)]
    fn apply(&self, (x, [s, c]): (f64, [f64; 2])) -> (f64, [f64; 2]) {
        use std::f64::consts::PI;
        let angle = match (self.cos > 0.0, self.sin > 0.0) {
            (true, true) => x,
            (true, false) => -x,
            (false, true) => wrap(PI - x),
            (false, false) => wrap(x + PI),
        };
        (angle, [self.sin * s, self.cos * c])
    }
}

// by hand: a derive would ask `P: Copy`, though a step holds only function pointers
impl<P: 'static, const Q: usize, const J: usize> Clone for ArmStep<P, Q, J> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P: 'static, const Q: usize, const J: usize> Copy for ArmStep<P, Q, J> {}

impl<P: 'static, const Q: usize, const J: usize> ArmStep<P, Q, J> {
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
    pub steps: [ArmStep<P, Q, J>; S],
    /// The end transform of four solutions at once, to check them against the pose.
    pub transform_lanes: TransformLanesFn<P, J>,
    /// The part of the pose the steps read and must reproduce ([`PoseTask::FULL`] for six
    /// joints).
    pub task: PoseTask,
}

/// The most steps a plan may have (the walk has one level per step).
pub const MAX_ARM_STEPS: usize = 8;

/// Below this (relative), a pair's determinant counts as zero: the joint is free.
const SINGULAR: f64 = 1e-20;

/// What one step gives at a node.
#[derive(Clone, Copy)]
enum Outcome {
    /// The values with `[sin, cos]` (the second equal to the first for one root).
    Roots([Root; 2]),
    /// The step does not determine its joint (a singular pose).
    Free,
    /// No real value: the value nearest to one (where the equation's residual is least),
    /// which the steps below take to say how near the branch comes.
    Infeasible(Root),
}

/// What the steps above a node left: the first whose joint the pose left free, and the first
/// with no real value.
#[derive(Clone, Copy, Default)]
struct Above {
    free: Option<usize>,
    infeasible: Option<usize>,
}

/// A joint's value with its `[sin, cos]`.
type Root = (f64, [f64; 2]);

/// A depth of the tree, as a type: the walk's steps are instantiated one per depth, so each
/// step's coefficient function is a constant the compiler inlines.
trait Depth {
    const N: usize;
    type Next: Depth;
}

macro_rules! depths {
    ($($name:ident = $n:literal -> $next:ident;)*) => {$(
        struct $name;
        impl Depth for $name {
            const N: usize = $n;
            type Next = $next;
        }
    )*};
}

depths! {
    D0 = 0 -> D1;
    D1 = 1 -> D2;
    D2 = 2 -> D3;
    D3 = 3 -> D4;
    D4 = 4 -> D5;
    D5 = 5 -> D6;
    D6 = 6 -> D7;
    D7 = 7 -> D8;
    D8 = 8 -> D8;
}

/// The state of the depth-first walk: the values of the joints solved on the way down (each
/// step reads only the joints above it, so one array serves every node), and the roots a
/// mirrored step's later nodes take from their partners.
struct Walk<'a, P, const J: usize, const Q: usize, const S: usize, const B: usize> {
    known: [f64; Q],
    sc: [[f64; 2]; J],
    /// The joints the caller fixed, kept as given (no other turn of them is taken).
    given: &'a [(usize, f64)],
    /// The root of a mirrored step at each node, where it was solved with nothing free.
    mirrored: [[Option<Root>; B]; S],
    p: &'a P,
    scale: f64,
    options: &'a InverseOptions<J>,
    branches: &'a mut [InverseBranch<J, J>; B],
    /// The sines and cosines at each leaf, for the pose check after the walk.
    leaf_sc: [[[f64; 2]; J]; B],
    /// The joints at each infeasible leaf (with the nearest values), for the same.
    leaf_q: &'a mut [[f64; J]; B],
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
        self.solve_given(t, &[], p, options)
    }

    /// [`Self::solve`] for an arm with more joints than its task has degrees of freedom:
    /// `given` holds `(joint, value)` for each joint the caller fixes (a seven-joint arm's
    /// redundant one), which the steps read as known and every solution keeps as given.
    #[inline(always)]
    pub fn solve_given<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        given: &[(usize, f64)],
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
        let count = (1usize << self.branch_bits().1).min(B);
        let mut out = InverseSolutions::to_fill(count, options.limits, self.joints);
        if let Err(d) = check_rigid(t, options.rigid_tolerance) {
            out.branches[..count].fill(InverseBranch::NotRigid(d));
            return out;
        }
        let mut leaf_q = [[0.0; J]; B];
        let mut known = [0.0; Q];
        for k in 0..12 {
            let (r, c) = if k < 9 { (k / 3, k % 3) } else { (k - 9, 3) };
            known[J + k] = t[(r, c)];
        }
        let mut sc = [[0.0, 1.0]; J];
        for &(j, value) in given {
            if j < J {
                known[j] = value;
                sc[j] = [value.sin(), value.cos()];
            }
        }
        let mut w = Walk {
            known,
            sc,
            given,
            mirrored: [[None; B]; S],
            p,
            scale: length_scale(t),
            options,
            branches: &mut out.branches,
            leaf_sc: [[[0.0, 1.0]; J]; B],
            leaf_q: &mut leaf_q,
        };
        self.node::<D0, B>(&mut w, 0, Above::default());
        // an infinite tolerance skips the check (the steps are exact: a rigid pose the steps
        // solve is reached; the check guards against rounding and poses that are not)
        if options.pose_tolerance.is_finite() {
            let tolerance = options.pose_tolerance * w.scale;
            let accept = options.accept_uncontrolled;
            self.check_poses(
                &mut w.branches[..count],
                (&w.leaf_sc, &*w.leaf_q),
                t,
                p,
                (tolerance, accept),
            );
        }
        // each solution's configuration: the first solution with the same joints numbers it
        let mut representatives = [[0.0; J]; B];
        let mut configurations = 0;
        for branch in &mut out.branches[..count] {
            if let Some(s) = branch.solution_mut() {
                let known = representatives[..configurations]
                    .iter()
                    .position(|r| same_configuration(r, &s.joints));
                s.configuration = known.unwrap_or_else(|| {
                    representatives[configurations] = s.joints;
                    configurations += 1;
                    configurations - 1
                });
            }
        }
        out.configurations = configurations;
        out
    }

    /// The branch bit of each two-root step (the last such step is bit 0) and their number.
    #[inline(always)]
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
        sc: &[[f64; 2]; J],
        p: &P,
        scale: f64,
    ) -> Outcome {
        match self.steps[s] {
            ArmStep::Trig {
                coefficients,
                length_scaled,
                ..
            } => {
                let [a, b, c] = coefficients(known, sc, p);
                match roots_sin_cos_fast(a, b, c, TANGENT_TOLERANCE) {
                    Ok([r0, r1]) => {
                        Outcome::Roots([(r0[0], [r0[1], r0[2]]), (r1[0], [r1[1], r1[2]])])
                    }
                    // `a cos x + b sin x = r cos(x - atan2(b, a))` nearest `-c`
                    Err(NoRoot::Infeasible) => {
                        let x = if c < 0.0 { atan2(b, a) } else { atan2(-b, -a) };
                        Outcome::Infeasible((x, [x.sin(), x.cos()]))
                    }
                    // `0 = c`: any angle where `c` vanishes too, none otherwise
                    Err(NoRoot::Degenerate) => {
                        let size = if length_scaled { scale * scale } else { 1.0 };
                        if c.abs() <= 1e-9 * size {
                            Outcome::Free
                        } else {
                            Outcome::Infeasible((0.0, [0.0, 1.0]))
                        }
                    }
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
                // cos x = X / det, sin x = Y / det: the angle and the unit vector need only
                // X and Y with the determinant's sign
                let sign = 1.0f64.copysign(det);
                let (x, y) = (sign * (b1 * c2 - b2 * c1), sign * (a2 * c1 - a1 * c2));
                // `cos x = sin x = 0` is no angle (a yaw read off an x axis along z)
                let norm = x * x + y * y;
                if norm == 0.0 || norm.is_nan() {
                    return Outcome::Infeasible((0.0, [0.0, 1.0]));
                }
                let inv = 1.0 / norm.sqrt();
                let one = (atan2(y, x), [y * inv, x * inv]);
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
                    // the vertex, where `|a x^2 + b x + c|` is least
                    let x = -b / (2.0 * a);
                    return Outcome::Infeasible((x, [0.0, 1.0]));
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

    /// The node `i` of depth `D` (its index: the roots taken at the two-root steps above it,
    /// the last such step's in bit 0), then the subtree below it; a leaf is finished.
    /// `free` is the first step above whose joint the pose left free.
    #[inline(always)]
    fn node<D: Depth, const B: usize>(
        &self,
        w: &mut Walk<'_, P, J, Q, S, B>,
        i: usize,
        above: Above,
    ) {
        let n = D::N;
        if n >= S {
            if i < B {
                w.branches[i] = self.finish(w, i, above);
                w.leaf_sc[i] = w.sc;
                if above.infeasible.is_some() {
                    w.leaf_q[i] = std::array::from_fn(|j| w.known[j]);
                }
            }
            return;
        }
        let step = self.steps[n];
        let joint = step.joint();
        let two = step.two_roots();
        let mirror = match step {
            ArmStep::Pair { mirror, .. } => mirror,
            _ => None,
        };
        // a mirrored node takes its partner's root (visited first: its index is lower),
        // unless a singular pose left a joint free, or an infeasible step a value, on either
        // side
        let plain = above.free.is_none() && above.infeasible.is_none();
        let partner = mirror
            .filter(|m| i & m.partner != 0 && plain)
            .and_then(|m| w.mirrored[n][i ^ m.partner].map(|r| m.apply(r)));
        let outcome = match partner {
            Some(r) => Outcome::Roots([r, r]),
            None => self.outcome(n, &w.known, &w.sc, w.p, w.scale),
        };
        let roots = match outcome {
            Outcome::Roots(r) => {
                if mirror.is_some() && plain && i < B {
                    w.mirrored[n][i] = Some(r[0]);
                }
                r
            }
            // the leaves below are infeasible; they go on from the nearest value, to say how
            // far the pose is from what the branch reaches
            Outcome::Infeasible(r) => [r, r],
            Outcome::Free => {
                let value = self.free_value(joint, w.options);
                [value, value]
            }
        };
        let above = match outcome {
            Outcome::Free => Above {
                free: above.free.or(Some(n)),
                ..above
            },
            Outcome::Infeasible(_) => Above {
                infeasible: above.infeasible.or(Some(n)),
                ..above
            },
            Outcome::Roots(_) => above,
        };
        for (k, root) in roots.iter().enumerate().take(if two { 2 } else { 1 }) {
            w.known[joint] = root.0;
            w.sc[joint] = root.1;
            let child = if two { 2 * i + k } else { i };
            self.node::<D::Next, B>(w, child, above);
        }
    }

    /// A leaf: the preferred representatives, the limits, and at a singular pose how the
    /// other joints move with the free one (the pose check follows for all leaves at once).
    #[inline(always)]
    fn finish<const B: usize>(
        &self,
        w: &Walk<'_, P, J, Q, S, B>,
        i: usize,
        above: Above,
    ) -> InverseBranch<J, J> {
        if let Some(s) = above.infeasible {
            // the distance follows with the pose check
            return InverseBranch::Infeasible {
                unknown: self.joints[self.steps[s].joint()],
                distance: f64::NAN,
            };
        }
        let free = above.free;
        let (options, p, scale) = (w.options, w.p, w.scale);
        let mut joints: [f64; J] = std::array::from_fn(|j| w.known[j]);
        let turns = |j: usize| self.revolute[j] && !w.given.iter().any(|&(g, _)| g == j);
        if let Err(out) = admit(&mut joints, turns, options, &self.joints) {
            return out;
        }
        let solution = InverseSolution {
            joints,
            active: joints,
            configuration: 0,
            deviation: 0.0,
        };
        match free {
            None => InverseBranch::Solved(solution),
            Some(s) => InverseBranch::Coupled(CoupledSolution {
                solution,
                free: self.joints[self.steps[s].joint()],
                moves: self.moves(s, i, &w.known, &w.sc, p, scale),
            }),
        }
    }

    /// Each solution's transform against the pose, four solutions at a time: a solution
    /// off the pose by more than `tolerance` (the relative tolerance times the pose's length
    /// scale) is [`InverseBranch::Unreachable`], unless only the part the task does not
    /// control is off and `accept` (the options' `accept_uncontrolled`) says to take it. An
    /// infeasible branch gets its distance: how far the controlled part of the pose is from
    /// the one its leaf reaches (with the nearest values where there are no real ones).
    #[inline(always)]
    fn check_poses(
        &self,
        branches: &mut [InverseBranch<J, J>],
        (leaf_sc, leaf_q): (&[[[f64; 2]; J]], &[[f64; J]]),
        pose: &Matrix4<f64>,
        p: &P,
        (tolerance, accept): (f64, bool),
    ) {
        // the pose's first three rows, row-major, as the lanes' transform gives them
        let target: [f64; 12] = std::array::from_fn(|k| pose[(k / 4, k % 4)]);
        let leaves = leaf_sc.chunks(4).zip(leaf_q.chunks(4));
        for (chunk, (scs, qs)) in branches.chunks_mut(4).zip(leaves) {
            let mut q = [Lanes::splat(0.0); J];
            let mut sc = [[Lanes::splat(0.0), Lanes::splat(1.0)]; J];
            for (lane, ((branch, s), leaf)) in chunk.iter().zip(scs).zip(qs).enumerate() {
                let joints = match branch {
                    InverseBranch::Infeasible { .. } => Some(leaf),
                    other => other.solution().map(|s| &s.joints),
                };
                if let Some(joints) = joints {
                    for j in 0..J {
                        q[j].0[lane] = joints[j];
                        sc[j][0].0[lane] = s[j][0];
                        sc[j][1].0[lane] = s[j][1];
                    }
                }
            }
            let t = (self.transform_lanes)(&q, &sc, p);
            // the largest difference (`maxpd`, which passes over NaN) and their sum, which a
            // NaN difference makes NaN
            let (mut deviation, mut sum) = (Lanes::splat(0.0), Lanes::splat(0.0));
            for (entry, want) in t.iter().zip(target) {
                let d = (*entry - Lanes::splat(want)).map(f64::abs);
                deviation = deviation.zip(d, |m, d| if d > m { d } else { m });
                sum = sum + d;
            }
            let controlled = if self.task.is_full() {
                None
            } else {
                Some(self.task.controlled_deviation_lanes(&target, &t))
            };
            for (lane, branch) in chunk.iter_mut().enumerate() {
                let deviation = if sum.0[lane].is_nan() {
                    f64::NAN
                } else {
                    deviation.0[lane]
                };
                let controlled = controlled.map_or(deviation, |c| c.0[lane]);
                if let InverseBranch::Infeasible { distance, .. } = branch {
                    *distance = controlled;
                }
                let Some(solution) = branch.solution_mut() else {
                    continue;
                };
                if controlled.is_nan() || controlled > tolerance {
                    *branch = InverseBranch::Unreachable {
                        deviation: controlled,
                    };
                } else if deviation.is_nan() || (deviation > tolerance && !accept) {
                    *branch = InverseBranch::Unreachable { deviation };
                } else {
                    solution.deviation = deviation;
                }
            }
        }
    }

    /// How the joints move per unit of the joint of step `free`: the steps after it run
    /// again with that joint moved, on the same roots.
    #[cold]
    fn moves(
        &self,
        free: usize,
        bits: usize,
        known: &[f64; Q],
        sc: &[[f64; 2]; J],
        p: &P,
        scale: f64,
    ) -> [f64; J] {
        let (mut known, mut sc) = (*known, *sc);
        let joint = self.steps[free].joint();
        let before: [f64; J] = std::array::from_fn(|i| known[i]);
        known[joint] += FREE_STEP;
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
                Outcome::Infeasible(_) => return [f64::NAN; J],
            }
        }
        std::array::from_fn(|i| {
            let d = known[i] - before[i];
            unit_rate(if self.revolute[i] { wrap(d) } else { d })
        })
    }
}

/// A solution's joints as the options want them: each angle that `turns` at its turn nearest
/// the preferred configuration (within the limits), or, without one, a turn inside its range
/// where the value found is outside; `OutOfRange` where a joint is outside its range still.
pub(crate) fn admit<const J: usize, const A: usize>(
    joints: &mut [f64; J],
    turns: impl Fn(usize) -> bool,
    options: &InverseOptions<J>,
    names: &[&'static str; J],
) -> Result<(), InverseBranch<J, A>> {
    if let Some(q) = options.preferred {
        for j in 0..J {
            if turns(j) {
                joints[j] = nearest_turn(joints[j], q[j], options.limits.map(|l| l[j]));
            }
        }
    } else if let Some(limits) = &options.limits {
        // without a preference, an angle outside its range may still have a turn inside
        for j in 0..J {
            if turns(j) {
                joints[j] = nearest_turn(joints[j], joints[j], Some(limits[j]));
            }
        }
    }
    if let Some(limits) = &options.limits {
        for (j, (&value, &(lo, hi))) in joints.iter().zip(limits).enumerate() {
            if !(lo..=hi).contains(&value) {
                return Err(InverseBranch::OutOfRange {
                    active: names[j],
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Whether two solutions are one configuration: equal joints to `1e-9 (1 + |q|)`.
#[inline(always)]
fn same_configuration<const J: usize>(a: &[f64; J], b: &[f64; J]) -> bool {
    let tol = 1e-9 * (1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs())));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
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
