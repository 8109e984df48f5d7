//! The inverse kinematics of a mechanism whose end transform decouples, from its declared
//! steps: spherical angles of a row of the rotation, the rotation about the base axis, and the
//! translation seen from a named frame as a length times spherical angles. Every spherical
//! step has two signs, and with negative lengths every length two more, so the branches form
//! a binary tree; a step is computed once per node and shared by the branches below it.

use crate::forward::TransformFn;
use crate::rigid::{check_rigid, length_scale, pose_deviation};
use crate::solutions::{
    unit_rate, CoupledSolution, InverseBranch, InverseOptions, InverseSolution, InverseSolutions,
    FREE_STEP,
};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// `M^T v` of a spherical step: the unit vector `u` from the vector read.
pub type UnitFn<P> = fn(&[f64; 3], &P) -> [f64; 3];

/// A function of the joints followed by the given rotation (row-major) and their `[sin, cos]`.
pub type RotationFn<P, const Q: usize, const N: usize> =
    fn(&[f64; Q], &[[f64; 2]; Q], &P) -> [f64; N];

/// The squared leg lengths from the joints and their `[sin, cos]`.
pub type LegsFn<P, const J: usize, const L: usize> = fn(&[f64; J], &[[f64; 2]; J], &P) -> [f64; L];

/// One declared inverse step, as data.
#[derive(Clone, Copy)]
pub enum InverseStep<P: 'static, const J: usize, const Q: usize> {
    /// Row `row` of the rotation is `M u(polar, azimuth)`.
    Row {
        /// The row of the given rotation.
        row: usize,
        /// `u = M^T v`.
        unit: UnitFn<P>,
        /// The joint index of the polar angle.
        polar: usize,
        /// The joint index of the azimuth.
        azimuth: usize,
        /// Whether `u[0]` is the polar angle's cosine (else its sine).
        lone_is_cos: bool,
    },
    /// `R = Rz(joint) Q'`: `[2 cos, 2 sin]` of the joint from the earlier joints and `R`.
    Azimuth {
        /// The joint index.
        joint: usize,
        /// `[2 cos joint, 2 sin joint]`.
        cos_sin: RotationFn<P, Q, 2>,
    },
    /// The end translation seen from `frame` (the world when `None`) is `radius * M u`.
    Translation {
        /// The frame's transform.
        frame: Option<TransformFn<P, J>>,
        /// `M^T r`.
        unit: UnitFn<P>,
        /// The joint index of the polar angle.
        polar: usize,
        /// The joint index of the azimuth.
        azimuth: usize,
        /// The joint index of the length.
        radius: usize,
        /// Whether `u[0]` is the polar angle's cosine (else its sine).
        lone_is_cos: bool,
    },
}

/// Which parts of the given pose the steps do not reproduce by construction, so that each
/// solution is compared with the pose there (a mechanism with fewer than six degrees of
/// freedom cannot reach every pose).
#[derive(Clone, Copy)]
pub struct PoseCheck<P: 'static, const J: usize> {
    /// The end transform.
    pub transform: TransformFn<P, J>,
    /// Compare the rotation.
    pub rotation: bool,
    /// Compare the translation.
    pub translation: bool,
}

/// A mechanism's inverse solution as data: what the generated code hands the driver.
///
/// `J` joints, `Q = J + 9` (the joints, then the rotation), `S` steps, `L` legs, `A` actives.
pub struct InversePlan<
    P: 'static,
    const J: usize,
    const Q: usize,
    const S: usize,
    const L: usize,
    const A: usize,
> {
    /// The joint names.
    pub joints: [&'static str; J],
    /// The active names.
    pub active: [&'static str; A],
    /// The steps in order.
    pub steps: [InverseStep<P, J, Q>; S],
    /// The squared leg lengths.
    pub leg_squared: LegsFn<P, J, L>,
    /// Whether each leg's length depends on each joint.
    pub leg_joints: [[bool; J]; L],
    /// Each active's index in the joints followed by the legs.
    pub active_index: [usize; A],
    /// The comparison with the pose, where the steps do not determine all of it.
    pub check: Option<PoseCheck<P, J>>,
}

/// Below this, a radius of spherical coordinates (of a unit vector) counts as zero: the
/// angle it would determine is free.
const DEGENERATE: f64 = 1e-12;

/// Below this times `1 + |p|` (the pose's translation), a translation seen from a frame counts
/// as zero: rounding in the frame change is of that order, and the length would be noise.
const DEGENERATE_LENGTH: f64 = 1e-10;

/// Spherical angles from `u = (lone, f cos az, f sin az)`, `f = ±|(u1, u2)|`: for each sign,
/// `[polar, azimuth]` with their `[sin, cos]`, or `None` when `f` vanishes and the azimuth is
/// free. The second sign's angles follow from the first's (`polar -> -polar` or `pi - polar`,
/// `azimuth -> azimuth ± pi`), so both cost one pair of `atan2`.
type Spherical = ([f64; 2], [[f64; 2]; 2]);

/// The two children of a spherical step at its pole (`u` along the axis, so the azimuth is
/// undetermined): the polar angle the pole fixes and the azimuth `azimuth`, the same for both
/// signs.
fn pole_pair(u: [f64; 3], lone_is_cos: bool, azimuth: f64) -> [Spherical; 2] {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (sa, ca) = (azimuth.sin(), azimuth.cos());
    let one = if lone_is_cos {
        // u0 = cos polar = ±1
        let polar = if u[0] >= 0.0 { 0.0 } else { PI };
        ([polar, azimuth], [[0.0, polar.cos()], [sa, ca]])
    } else {
        // u0 = sin polar = ±1
        let polar = FRAC_PI_2.copysign(u[0]);
        ([polar, azimuth], [[1f64.copysign(u[0]), 0.0], [sa, ca]])
    };
    [one, one]
}

#[inline]
fn spherical_pair(u: [f64; 3], lone_is_cos: bool) -> Option<[Spherical; 2]> {
    use std::f64::consts::PI;
    let rho = (u[1] * u[1] + u[2] * u[2]).sqrt();
    if rho.is_nan() || rho <= DEGENERATE {
        return None;
    }
    let norm = (rho * rho + u[0] * u[0]).sqrt();
    let (sa, ca) = (u[2] / rho, u[1] / rho);
    let azimuth = sa.atan2(ca);
    // atan2(-sa, -ca), within (-pi, pi] as atan2 gives it
    let azimuth_minus = if azimuth > 0.0 {
        azimuth - PI
    } else if azimuth < 0.0 {
        azimuth + PI
    } else if sa.is_sign_negative() {
        PI
    } else {
        -PI
    };
    let (lone, f) = (u[0] / norm, rho / norm);
    let (plus, minus) = if lone_is_cos {
        // u0 = cos polar, f = sin polar
        let polar = rho.atan2(u[0]);
        (
            ([polar, azimuth], [[f, lone], [sa, ca]]),
            ([-polar, azimuth_minus], [[-f, lone], [-sa, -ca]]),
        )
    } else {
        // u0 = sin polar, f = cos polar
        let polar = u[0].atan2(rho);
        let mirrored = if u[0].is_sign_negative() {
            -PI - polar
        } else {
            PI - polar
        };
        (
            ([polar, azimuth], [[lone, f], [sa, ca]]),
            ([mirrored, azimuth_minus], [[lone, -f], [-sa, -ca]]),
        )
    };
    Some([plus, minus])
}

/// A node of the branch tree: the branch bits chosen so far and which bits those are.
#[derive(Clone, Copy)]
struct Node {
    bits: usize,
    assigned: usize,
    /// The joint the pose left free above this node (an azimuth at its pole), if any.
    free: Option<usize>,
}

impl Node {
    fn choose(self, bit: usize, of: usize) -> Node {
        Node {
            bits: self.bits | bit,
            assigned: self.assigned | of,
            free: self.free,
        }
    }
}

/// The depth-first walk over the tree. The values live here, not in the nodes: each step
/// writes only its own joints, so a node's values are its ancestors' plus its own, and a
/// sibling overwrites the same entries.
struct Walk<'a, const J: usize, const Q: usize, const A: usize, const B: usize> {
    /// The joints, then the given rotation (row-major).
    known: [f64; Q],
    /// `[sin, cos]` of each.
    sc: [[f64; 2]; Q],
    pose: &'a Matrix4<f64>,
    options: &'a InverseOptions<A>,
    out: &'a mut [InverseBranch<J, A>; B],
    count: usize,
    /// The bit of each step's sign, and of each translation step's length.
    sign_bit: [usize; MAX_STEPS],
    length_bit: [usize; MAX_STEPS],
    /// The bit of the sign of the legs no translation length moves.
    other_bit: usize,
    /// The value an azimuth the pose leaves free takes.
    free_value: f64,
}

impl<const J: usize, const Q: usize, const A: usize, const B: usize> Walk<'_, J, Q, A, B> {
    fn fail(&mut self, node: &Node, why: InverseBranch<J, A>) {
        if node.assigned + 1 == self.count {
            // a leaf: one branch
            if let Some(b) = self.out.get_mut(node.bits) {
                *b = why;
            }
            return;
        }
        for k in 0..self.count {
            if k & node.assigned == node.bits {
                self.out[k] = why;
            }
        }
    }
}

/// The most steps a plan may have (the walk has one level per step).
pub const MAX_STEPS: usize = 16;

/// One walk level per depth: step `$n` with the next level as its continuation.
macro_rules! levels {
    ($(($n:expr, $this:ident, $next:ident)),*) => {
        $(
            #[inline(always)]
            fn $this<const B: usize>(&self, node: Node, p: &P, walk: &mut Walk<J, Q, A, B>) {
                if $n >= S {
                    self.finish(node, p, walk);
                } else {
                    self.step($n, node, p, walk, #[inline(always)] |n, w| self.$next(n, p, w));
                }
            }
        )*
    };
}

impl<
        P: 'static,
        const J: usize,
        const Q: usize,
        const S: usize,
        const L: usize,
        const A: usize,
    > InversePlan<P, J, Q, S, L, A>
{
    /// Every branch for the pose `t` of the end frame (`B` at least the number of branches
    /// with negative lengths). Inlined into the generated caller, where the plan is a constant.
    #[inline(always)]
    pub fn solve<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<A>,
    ) -> InverseSolutions<J, A, B> {
        let mut out = InverseSolutions::to_fill(0, options.limits, self.active);
        out.count = self.walk(t, p, options, 0.0, &mut out.branches);
        if out
            .branches
            .iter()
            .any(|b| matches!(b, InverseBranch::Coupled(_)))
        {
            self.moves(t, p, options, &mut out.branches);
        }
        self.configurations(&mut out);
        out
    }

    /// A singular pose left an azimuth free: how every joint moves per unit of it, from the
    /// same branches solved again with the free joint moved (rounded off: the exact ratios
    /// are small integers). A branch whose actives move with it is degenerate in that joint
    /// instead: the pose does not determine the actuators there.
    #[cold]
    fn moves<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<A>,
        branches: &mut [InverseBranch<J, A>; B],
    ) {
        let mut moved = [InverseBranch::Degenerate { unknown: "" }; B];
        self.walk(t, p, options, FREE_STEP, &mut moved);
        for (b, m) in branches.iter_mut().zip(&moved) {
            let InverseBranch::Coupled(c) = b else {
                continue;
            };
            // the actuators must not move with the free joint: else the pose does not
            // determine them, and the branch is degenerate in it
            let fixed = match m {
                InverseBranch::Coupled(d) => c
                    .solution
                    .active
                    .iter()
                    .zip(&d.solution.active)
                    .all(|(x, y)| (x - y).abs() <= 1e-3 * FREE_STEP * (1.0 + x.abs())),
                _ => false,
            };
            match m {
                InverseBranch::Coupled(d) if fixed => {
                    c.moves = std::array::from_fn(|i| {
                        unit_rate(d.solution.joints[i] - c.solution.joints[i])
                    });
                }
                _ => *b = InverseBranch::Degenerate { unknown: c.free },
            }
        }
    }

    /// Walks the tree into `branches` with a free azimuth at `free_value`; the number of
    /// branches.
    #[inline(always)]
    fn walk<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<A>,
        free_value: f64,
        branches: &mut [InverseBranch<J, A>; B],
    ) -> usize {
        let mut walk = Walk {
            known: [0.0; Q],
            sc: [[0.0, 1.0]; Q],
            pose: t,
            options,
            out: branches,
            count: 0,
            sign_bit: [0; MAX_STEPS],
            length_bit: [0; MAX_STEPS],
            other_bit: 0,
            free_value,
        };
        // bits: the spherical steps' signs, the last step first; then the lengths
        let mut next = 0;
        for s in (0..S.min(MAX_STEPS)).rev() {
            if !matches!(self.steps[s], InverseStep::Azimuth { .. }) {
                walk.sign_bit[s] = 1 << next;
                next += 1;
            }
        }
        if options.negative_lengths {
            for s in (0..S.min(MAX_STEPS)).rev() {
                if matches!(self.steps[s], InverseStep::Translation { .. }) {
                    walk.length_bit[s] = 1 << next;
                    next += 1;
                }
            }
            if self.other_legs().next().is_some() {
                walk.other_bit = 1 << next;
                next += 1;
            }
        }
        walk.count = (1usize << next).min(B);
        if let Err(d) = check_rigid(t, options.rigid_tolerance) {
            walk.out.fill(InverseBranch::NotRigid(d));
            return walk.count;
        }
        for k in 0..9 {
            if let Some(x) = walk.known.get_mut(J + k) {
                *x = t[(k / 3, k % 3)];
            }
        }
        let root = Node {
            bits: 0,
            assigned: 0,
            free: None,
        };
        const {
            assert!(
                S <= MAX_STEPS,
                "an inverse plan has at most MAX_STEPS steps"
            )
        };
        self.level_0(root, p, &mut walk);
        walk.count
    }

    fn other_legs(&self) -> impl Iterator<Item = usize> + '_ {
        (0..L).filter(|&l| {
            !self.steps.iter().any(|s| match s {
                InverseStep::Translation { radius, .. } => self.leg_joints[l][*radius],
                _ => false,
            })
        })
    }

    /// Step `s` at `node`, then `next` at each child (the leaf work once the steps run out).
    /// The levels below chain one `step` per depth with the next level as `next`, each
    /// inlined: with the plan a constant in the generated caller, every step's kind and
    /// functions are known where it runs, so the calls are direct and inlined.
    #[inline(always)]
    fn step<const B: usize>(
        &self,
        s: usize,
        node: Node,
        p: &P,
        walk: &mut Walk<J, Q, A, B>,
        mut next: impl FnMut(Node, &mut Walk<J, Q, A, B>),
    ) {
        let Some(step) = self.steps.get(s) else {
            self.finish(node, p, walk);
            return;
        };
        let signs = |bit: usize| [(1.0, 0), (-1.0, bit)];
        let sign_bit = walk.sign_bit.get(s).copied().unwrap_or(0);
        let length_bit = walk.length_bit.get(s).copied().unwrap_or(0);
        match *step {
            InverseStep::Row {
                row,
                unit,
                polar,
                azimuth,
                lone_is_cos,
            } => {
                let v = [
                    walk.pose[(row, 0)],
                    walk.pose[(row, 1)],
                    walk.pose[(row, 2)],
                ];
                let u = unit(&v, p);
                let joints = (polar, azimuth, None);
                self.spherical_children((u, lone_is_cos), node, sign_bit, joints, walk, &mut next);
            }
            InverseStep::Azimuth { joint, cos_sin } => {
                let [c, sn] = cos_sin(&walk.known, &walk.sc, p);
                let n = (c * c + sn * sn).sqrt();
                if n.is_nan() || n <= DEGENERATE {
                    walk.fail(
                        &node,
                        InverseBranch::Degenerate {
                            unknown: self.joints[joint],
                        },
                    );
                    return;
                }
                set(walk, joint, sn.atan2(c), [sn / n, c / n]);
                next(node, walk);
            }
            InverseStep::Translation {
                frame,
                unit,
                polar,
                azimuth,
                radius,
                lone_is_cos,
            } => {
                let position =
                    Vector3::new(walk.pose[(0, 3)], walk.pose[(1, 3)], walk.pose[(2, 3)]);
                let r = match frame {
                    None => position,
                    Some(f) => {
                        let q: [f64; J] = std::array::from_fn(|i| walk.known[i]);
                        let sc: [[f64; 2]; J] = std::array::from_fn(|i| walk.sc[i]);
                        let m = f(&q, &sc, p);
                        let rot: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
                        let origin = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
                        rot.transpose() * (position - origin)
                    }
                };
                let w = unit(&[r.x, r.y, r.z], p);
                let norm = r.norm();
                let degenerate =
                    norm.is_nan() || norm <= DEGENERATE_LENGTH * (1.0 + position.norm());
                for (len_sign, len_bit) in signs(length_bit) {
                    if len_bit == 0 && len_sign < 0.0 {
                        continue;
                    }
                    let mid = node.choose(len_bit, length_bit);
                    if degenerate {
                        walk.fail(
                            &mid,
                            InverseBranch::Degenerate {
                                unknown: self.joints[radius],
                            },
                        );
                        continue;
                    }
                    let length = len_sign * norm;
                    let u = [w[0] / length, w[1] / length, w[2] / length];
                    let joints = (polar, azimuth, Some((radius, length)));
                    self.spherical_children(
                        (u, lone_is_cos),
                        mid,
                        sign_bit,
                        joints,
                        walk,
                        &mut next,
                    );
                }
            }
        }
    }

    /// The two children of a spherical step, one per sign (`sign_bit` set for the second):
    /// each gets its polar angle, azimuth (and length), then `next`; both are degenerate when
    /// the azimuth is free.
    #[inline(always)]
    fn spherical_children<const B: usize>(
        &self,
        (u, lone_is_cos): ([f64; 3], bool),
        node: Node,
        sign_bit: usize,
        (polar, azimuth, radius): (usize, usize, Option<(usize, f64)>),
        walk: &mut Walk<J, Q, A, B>,
        next: &mut impl FnMut(Node, &mut Walk<J, Q, A, B>),
    ) {
        let pair = spherical_pair(u, lone_is_cos);
        let pole = (pair.is_none() && u.iter().all(|x| x.is_finite())).then_some(u);
        for (k, bit) in [0, sign_bit].into_iter().enumerate() {
            let mut child = node.choose(bit, sign_bit);
            // at the pole the azimuth is free: it takes `walk.free_value` and the branch
            // says so (the polar angle and everything else the pose still determines)
            let Some(both) =
                pair.or_else(|| pole.map(|u| pole_pair(u, lone_is_cos, walk.free_value)))
            else {
                walk.fail(
                    &child,
                    InverseBranch::Degenerate {
                        unknown: self.joints[azimuth],
                    },
                );
                continue;
            };
            if pair.is_none() {
                child.free = child.free.or(Some(azimuth));
            }
            let (angles, trig) = both[k];
            set(walk, polar, angles[0], trig[0]);
            set(walk, azimuth, angles[1], trig[1]);
            if let Some((r, length)) = radius {
                if let Some(x) = walk.known.get_mut(r) {
                    *x = length;
                }
            }
            next(child, walk);
        }
    }

    #[inline(always)]
    fn level_end<const B: usize>(&self, node: Node, p: &P, walk: &mut Walk<J, Q, A, B>) {
        self.finish(node, p, walk);
    }

    levels!(
        (0, level_0, level_1),
        (1, level_1, level_2),
        (2, level_2, level_3),
        (3, level_3, level_4),
        (4, level_4, level_5),
        (5, level_5, level_6),
        (6, level_6, level_7),
        (7, level_7, level_8),
        (8, level_8, level_9),
        (9, level_9, level_10),
        (10, level_10, level_11),
        (11, level_11, level_12),
        (12, level_12, level_13),
        (13, level_13, level_14),
        (14, level_14, level_15),
        (15, level_15, level_end)
    );

    /// A leaf: the leg lengths (with each sign of the legs no translation length moves, when
    /// negative lengths are asked for), the actives, the limits and the pose check.
    #[inline(always)]
    fn finish<const B: usize>(&self, node: Node, p: &P, walk: &mut Walk<J, Q, A, B>) {
        let joints: [f64; J] = std::array::from_fn(|i| walk.known[i]);
        let sc: [[f64; 2]; J] = std::array::from_fn(|i| walk.sc[i]);
        let squared = (self.leg_squared)(&joints, &sc, p);
        let signs: &[(bool, usize)] = if walk.other_bit == 0 {
            &[(false, 0)]
        } else {
            &[(false, 0), (true, walk.other_bit)]
        };
        for &(other_negative, bit) in signs {
            let leaf = node.choose(bit, walk.other_bit);
            let legs: [f64; L] = std::array::from_fn(|l| {
                // a leg moved by a translation length takes that length's sign
                let by_length = self.steps.iter().find_map(|s| match s {
                    InverseStep::Translation { radius, .. } if self.leg_joints[l][*radius] => {
                        Some(joints[*radius] < 0.0)
                    }
                    _ => None,
                });
                let len = squared[l].max(0.0).sqrt();
                if by_length.unwrap_or(other_negative) {
                    -len
                } else {
                    len
                }
            });
            let active: [f64; A] = std::array::from_fn(|i| {
                let k = self.active_index[i];
                if k < J {
                    joints[k]
                } else {
                    legs.get(k - J).copied().unwrap_or(f64::NAN)
                }
            });
            let deviation = match self.reject(&joints, &sc, &active, p, walk) {
                Ok(d) => d,
                Err(why) => {
                    walk.fail(&leaf, why);
                    continue;
                }
            };
            let solution = InverseSolution {
                joints,
                active,
                configuration: 0,
                deviation,
            };
            let branch = match node.free {
                None => InverseBranch::Solved(solution),
                // the moves are filled in once every branch is known
                Some(j) => InverseBranch::Coupled(CoupledSolution {
                    solution,
                    free: self.joints[j],
                    moves: [0.0; J],
                }),
            };
            walk.fail(&leaf, branch);
        }
    }

    /// The limits and the pose check of a leaf: how far it is from the pose, or why it fails.
    #[inline(always)]
    fn reject<const B: usize>(
        &self,
        joints: &[f64; J],
        sc: &[[f64; 2]; J],
        active: &[f64; A],
        p: &P,
        walk: &Walk<J, Q, A, B>,
    ) -> Result<f64, InverseBranch<J, A>> {
        if let Some(limits) = &walk.options.limits {
            for (i, (&value, &(lo, hi))) in active.iter().zip(limits).enumerate() {
                if !(lo..=hi).contains(&value) {
                    return Err(InverseBranch::OutOfRange {
                        active: self.active[i],
                        value,
                    });
                }
            }
        }
        let Some(check) = self.check.as_ref() else {
            return Ok(0.0);
        };
        let t = (check.transform)(joints, sc, p);
        let deviation = pose_deviation(&t, walk.pose, check.rotation, check.translation);
        let scale = length_scale(walk.pose);
        let off = deviation > walk.options.pose_tolerance * scale;
        if deviation.is_nan() || (off && !walk.options.accept_uncontrolled) {
            return Err(InverseBranch::Unreachable { deviation });
        }
        Ok(deviation)
    }

    /// Numbers the configurations: equal actives and equal joints of the orientation steps.
    #[inline(always)]
    fn configurations<const B: usize>(&self, out: &mut InverseSolutions<J, A, B>) {
        let mut orientation = [false; J];
        for s in &self.steps {
            match *s {
                InverseStep::Row { polar, azimuth, .. } => {
                    orientation[polar.min(J - 1)] = true;
                    orientation[azimuth.min(J - 1)] = true;
                }
                InverseStep::Azimuth { joint, .. } => orientation[joint.min(J - 1)] = true,
                InverseStep::Translation { .. } => {}
            }
        }
        // the branch index of each configuration's first solution
        let mut first = [0usize; B];
        let mut n = 0;
        for k in 0..out.count {
            let InverseBranch::Solved(s) = &out.branches[k] else {
                continue;
            };
            let mut scale = 0.0f64;
            for x in s.active.iter().chain(&s.joints) {
                scale = scale.max(x.abs());
            }
            let tol = 1e-9 * (1.0 + scale);
            let mut same = None;
            for (i, &f) in first.iter().enumerate().take(n) {
                let InverseBranch::Solved(o) = &out.branches[f] else {
                    continue;
                };
                let equal = (0..A).all(|a| (o.active[a] - s.active[a]).abs() <= tol)
                    && (0..J).all(|j| !orientation[j] || (o.joints[j] - s.joints[j]).abs() <= tol);
                if equal {
                    same = Some(i);
                    break;
                }
            }
            let c = same.unwrap_or_else(|| {
                first[n] = k;
                n += 1;
                n - 1
            });
            if let InverseBranch::Solved(s) = &mut out.branches[k] {
                s.configuration = c;
            }
        }
        out.configurations = n;
    }
}

fn set<const J: usize, const Q: usize, const A: usize, const B: usize>(
    walk: &mut Walk<J, Q, A, B>,
    joint: usize,
    angle: f64,
    trig: [f64; 2],
) {
    if let (Some(x), Some(t)) = (walk.known.get_mut(joint), walk.sc.get_mut(joint)) {
        *x = angle;
        *t = trig;
    }
}
