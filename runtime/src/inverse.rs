//! The inverse kinematics of a mechanism whose end transform decouples, from its declared
//! steps: spherical angles of a row of the rotation, the rotation about the base axis, and the
//! translation seen from a named frame as a length times spherical angles. Every spherical
//! step has two signs, and with negative lengths every length two more, so the branches form
//! a binary tree; a step is computed once per node and shared by the branches below it.

use crate::forward::TransformFn;
use crate::rigid::{check_rigid, length_scale, pose_deviation, RigidityDefect, RIGID_TOLERANCE};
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

/// Which solutions to return and which active values are admissible.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseOptions<const A: usize> {
    /// Also the solutions with negative lengths (a leg or a prismatic joint through its
    /// anchor): each length of a translation step, and the other legs together, take both
    /// signs.
    pub negative_lengths: bool,
    /// The admissible range of each active, in the order of `ACTIVE`.
    pub limits: Option<[(f64, f64); A]>,
    /// The largest deviation of `R^T R` from `I` accepted as a rotation.
    pub rigid_tolerance: f64,
    /// The largest deviation from the given pose accepted where the steps do not determine
    /// it (relative to `1 + |translation|`).
    pub pose_tolerance: f64,
    /// A configuration to stay near (a serial arm's: its joints): a joint the pose leaves
    /// free takes its value here, and each revolute joint of a solution is the one of its
    /// values `x + 2 pi k` nearest to it (within the limits).
    pub preferred: Option<[f64; A]>,
}

impl<const A: usize> Default for InverseOptions<A> {
    fn default() -> Self {
        InverseOptions {
            negative_lengths: false,
            limits: None,
            rigid_tolerance: RIGID_TOLERANCE,
            pose_tolerance: 1e-9,
            preferred: None,
        }
    }
}

/// One joint-space solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseSolution<const J: usize, const A: usize> {
    /// The joints, in declaration order.
    pub joints: [f64; J],
    /// The actives, in the order of `ACTIVE`.
    pub active: [f64; A],
    /// The index of its configuration: solutions with the same actives and the same joints
    /// of the orientation steps share one.
    pub configuration: usize,
}

/// One branch of the inverse kinematics: solved, or why not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InverseBranch<const J: usize, const A: usize> {
    /// A solution.
    Solved(InverseSolution<J, A>),
    /// The pose does not determine this joint (a radius of spherical coordinates vanished).
    Degenerate {
        /// The joint left free.
        unknown: &'static str,
    },
    /// The branch needs this active outside its range.
    OutOfRange {
        /// The active outside its range.
        active: &'static str,
        /// Its value.
        value: f64,
    },
    /// The mechanism cannot reach the pose: the joints that reproduce the parts the steps
    /// read leave the rest of the pose off by `deviation`.
    Unreachable {
        /// The largest entry of the difference.
        deviation: f64,
    },
    /// The given matrix is not a rigid transform (every branch says so).
    NotRigid(RigidityDefect),
    /// No real value of this joint satisfies its equation: the pose is out of the reach of
    /// this branch.
    Infeasible {
        /// The joint with no real value.
        unknown: &'static str,
    },
    /// A solution at a singular pose: `free` is not determined by the pose, and moving it
    /// moves the other joints by `moves` times as much (at a wrist singularity, `[.., 1, 0,
    /// -1]`: the sum of the two wrist angles is what the pose fixes). The solution is the
    /// one with `free` at its preferred value (zero when none is given).
    Coupled(CoupledSolution<J, A>),
}

/// A solution of a pose that leaves one joint free.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoupledSolution<const J: usize, const A: usize> {
    /// One consistent solution.
    pub solution: InverseSolution<J, A>,
    /// The joint the pose leaves free.
    pub free: &'static str,
    /// How every joint moves per unit of the free one, along the solutions of the pose.
    pub moves: [f64; J],
}

impl<const J: usize, const A: usize> CoupledSolution<J, A> {
    /// `(joint, sign)` when exactly one other joint moves with the free one, by `-sign` per
    /// unit: then `free + sign * joint` is what the pose determines (`+1`: the sum).
    pub fn determined(&self, names: &[&'static str; J]) -> Option<(&'static str, f64)> {
        let free = names.iter().position(|n| *n == self.free)?;
        let moving: Vec<usize> = (0..J)
            .filter(|&j| j != free && self.moves[j].abs() > 1e-6)
            .collect();
        match moving.as_slice() {
            [j] if (self.moves[*j].abs() - 1.0).abs() < 1e-6 => {
                Some((names[*j], -self.moves[*j].signum()))
            }
            _ => None,
        }
    }
}

impl<const J: usize, const A: usize> InverseBranch<J, A> {
    /// The joints of a solved branch (a coupled one included: one consistent choice).
    pub fn solved(&self) -> Option<&[f64; J]> {
        self.solution().map(|s| &s.joints)
    }

    /// The whole solution of a solved branch (a coupled one included).
    pub fn solution(&self) -> Option<&InverseSolution<J, A>> {
        match self {
            InverseBranch::Solved(s) => Some(s),
            InverseBranch::Coupled(c) => Some(&c.solution),
            _ => None,
        }
    }

    pub(crate) fn solution_mut(&mut self) -> Option<&mut InverseSolution<J, A>> {
        match self {
            InverseBranch::Solved(s) => Some(s),
            InverseBranch::Coupled(c) => Some(&mut c.solution),
            _ => None,
        }
    }
}

/// Why the inverse kinematics has no solution to report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InverseError {
    /// The given pose is not a rigid transform.
    NotRigid(RigidityDefect),
    /// Every branch needs an active outside its range: the first such one.
    OutOfReach {
        /// The active outside its range.
        active: &'static str,
        /// Its value.
        value: f64,
        /// Its range.
        range: (f64, f64),
    },
    /// Every branch is degenerate: the joint the pose leaves undetermined.
    Singular {
        /// The joint left free.
        unknown: &'static str,
    },
    /// The mechanism cannot reach the pose (fewer degrees of freedom than it has).
    Unreachable {
        /// The smallest deviation over the branches.
        deviation: f64,
    },
    /// The pose is out of reach: this joint has no real value on any branch.
    Infeasible {
        /// The first joint with no real value.
        unknown: &'static str,
    },
}

impl std::fmt::Display for InverseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InverseError::NotRigid(d) => write!(f, "the pose is not a rigid transform: {d}"),
            InverseError::OutOfReach {
                active,
                value,
                range,
            } => write!(
                f,
                "the pose is out of reach: limb {active} would need {value:.6}, outside \
                 [{}, {}]",
                range.0, range.1
            ),
            InverseError::Singular { unknown } => write!(
                f,
                "the pose is singular: it does not determine {unknown} (a continuum of solutions)"
            ),
            InverseError::Unreachable { deviation } => write!(
                f,
                "the mechanism cannot reach the pose: the closest solution is off by {deviation:.3e}"
            ),
            InverseError::Infeasible { unknown } => write!(
                f,
                "the pose is out of reach: no real value of {unknown} satisfies its equation"
            ),
        }
    }
}

impl std::error::Error for InverseError {}

/// Every branch: the first `count` entries of `branches`.
#[derive(Clone, Copy, Debug)]
pub struct InverseSolutions<const J: usize, const A: usize, const B: usize> {
    pub(crate) branches: [InverseBranch<J, A>; B],
    pub(crate) count: usize,
    pub(crate) configurations: usize,
    pub(crate) limits: Option<[(f64, f64); A]>,
    pub(crate) names: [&'static str; A],
}

impl<const J: usize, const A: usize, const B: usize> InverseSolutions<J, A, B> {
    /// The branches in branch order.
    pub fn iter(&self) -> std::slice::Iter<'_, InverseBranch<J, A>> {
        self.branches[..self.count].iter()
    }

    /// The branches as a slice.
    pub fn branches(&self) -> &[InverseBranch<J, A>] {
        &self.branches[..self.count]
    }

    /// The solved branches, in branch order.
    pub fn solutions(&self) -> impl Iterator<Item = &InverseSolution<J, A>> {
        self.iter().filter_map(InverseBranch::solution)
    }

    /// The coupled branches (singular poses), in branch order.
    pub fn coupled(&self) -> impl Iterator<Item = &CoupledSolution<J, A>> {
        self.iter().filter_map(|b| match b {
            InverseBranch::Coupled(c) => Some(c),
            _ => None,
        })
    }

    /// The number of distinct configurations among the solved branches.
    pub fn configurations(&self) -> usize {
        self.configurations
    }

    /// The solution nearest to `q` (the largest joint difference, angles compared modulo
    /// `2 pi` when `revolute`), if there is one.
    pub fn nearest(&self, q: &[f64; J], revolute: &[bool; J]) -> Option<&InverseSolution<J, A>> {
        let distance = |s: &InverseSolution<J, A>| {
            (0..J).fold(0.0f64, |m, j| {
                let d = s.joints[j] - q[j];
                let d = if revolute[j] {
                    crate::trig::wrap(d.rem_euclid(2.0 * std::f64::consts::PI))
                } else {
                    d
                };
                m.max(d.abs())
            })
        };
        self.solutions()
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
    }

    /// The solutions, or the reason there is none: not rigid, out of reach (the first active
    /// outside its range), unreachable, or singular.
    pub fn into_result(self) -> Result<Self, InverseError> {
        if self.configurations > 0 {
            return Ok(self);
        }
        let branches = self.branches();
        if let Some(InverseBranch::NotRigid(d)) = branches.first() {
            return Err(InverseError::NotRigid(*d));
        }
        for b in branches {
            if let InverseBranch::OutOfRange { active, value } = *b {
                let i = self.names.iter().position(|n| *n == active);
                let range = match (self.limits, i) {
                    (Some(l), Some(i)) => l[i],
                    _ => (f64::NAN, f64::NAN),
                };
                return Err(InverseError::OutOfReach {
                    active,
                    value,
                    range,
                });
            }
        }
        let worst = branches
            .iter()
            .filter_map(|b| match b {
                InverseBranch::Unreachable { deviation } => Some(*deviation),
                _ => None,
            })
            .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.min(d))));
        if let Some(deviation) = worst {
            return Err(InverseError::Unreachable { deviation });
        }
        if let Some(unknown) = branches.iter().find_map(|b| match b {
            InverseBranch::Infeasible { unknown } => Some(*unknown),
            _ => None,
        }) {
            return Err(InverseError::Infeasible { unknown });
        }
        let unknown = branches
            .iter()
            .find_map(|b| match b {
                InverseBranch::Degenerate { unknown } => Some(*unknown),
                _ => None,
            })
            .unwrap_or("");
        Err(InverseError::Singular { unknown })
    }
}

impl<const J: usize, const A: usize, const B: usize> AsRef<[InverseBranch<J, A>]>
    for InverseSolutions<J, A, B>
{
    fn as_ref(&self) -> &[InverseBranch<J, A>] {
        self.branches()
    }
}

impl<'a, const J: usize, const A: usize, const B: usize> IntoIterator
    for &'a InverseSolutions<J, A, B>
{
    type Item = &'a InverseBranch<J, A>;
    type IntoIter = std::slice::Iter<'a, InverseBranch<J, A>>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// Below this, a radius of spherical coordinates (of a unit vector) counts as zero: the
/// angle it would determine is free.
const DEGENERATE: f64 = 1e-12;

/// Below this times `1 + |p|` (the pose's translation), a translation seen from a frame counts
/// as zero: rounding in the frame change is of that order, and the length would be noise.
const DEGENERATE_LENGTH: f64 = 1e-10;

/// The step by which a free joint is moved to see how the others move with it.
pub(crate) const FREE_STEP: f64 = 1e-6;

/// How far a joint moves per unit of the free one, from its move `delta` over
/// [`FREE_STEP`]: the exact ratios are small integers, so the finite difference is rounded
/// off.
pub(crate) fn unit_rate(delta: f64) -> f64 {
    ((delta / FREE_STEP) * 1e4).round() / 1e4
}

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
        let mut out = InverseSolutions {
            branches: [InverseBranch::Degenerate { unknown: "" }; B],
            count: 0,
            configurations: 0,
            limits: options.limits,
            names: self.active,
        };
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
            let why = self.reject(&joints, &sc, &active, p, walk);
            let solution = InverseSolution {
                joints,
                active,
                configuration: 0,
            };
            let branch = why.unwrap_or(match node.free {
                None => InverseBranch::Solved(solution),
                // the moves are filled in once every branch is known
                Some(j) => InverseBranch::Coupled(CoupledSolution {
                    solution,
                    free: self.joints[j],
                    moves: [0.0; J],
                }),
            });
            walk.fail(&leaf, branch);
        }
    }

    #[inline(always)]
    fn reject<const B: usize>(
        &self,
        joints: &[f64; J],
        sc: &[[f64; 2]; J],
        active: &[f64; A],
        p: &P,
        walk: &Walk<J, Q, A, B>,
    ) -> Option<InverseBranch<J, A>> {
        if let Some(limits) = &walk.options.limits {
            for (i, (&value, &(lo, hi))) in active.iter().zip(limits).enumerate() {
                if !(lo..=hi).contains(&value) {
                    return Some(InverseBranch::OutOfRange {
                        active: self.active[i],
                        value,
                    });
                }
            }
        }
        let check = self.check.as_ref()?;
        let t = (check.transform)(joints, sc, p);
        let deviation = pose_deviation(&t, walk.pose, check.rotation, check.translation);
        let scale = length_scale(walk.pose);
        (deviation.is_nan() || deviation > walk.options.pose_tolerance * scale)
            .then_some(InverseBranch::Unreachable { deviation })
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

impl<const J: usize, const A: usize, const B: usize> std::ops::Index<usize>
    for InverseSolutions<J, A, B>
{
    type Output = InverseBranch<J, A>;
    fn index(&self, k: usize) -> &InverseBranch<J, A> {
        &self.branches()[k]
    }
}

impl<const J: usize, const A: usize, const B: usize> IntoIterator for InverseSolutions<J, A, B> {
    type Item = InverseBranch<J, A>;
    type IntoIter = std::iter::Take<std::array::IntoIter<InverseBranch<J, A>, B>>;
    fn into_iter(self) -> Self::IntoIter {
        self.branches.into_iter().take(self.count)
    }
}
