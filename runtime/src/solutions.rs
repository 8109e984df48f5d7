//! What the inverse drivers return: each branch solved (or coupled, at a singular pose) or
//! why not, the options that choose which solutions are admissible, and the errors of a pose
//! that cannot be solved at all. The mechanisms' driver (`inverse.rs`) and the arms'
//! (`arm.rs`) share them.

use crate::rigid::{RigidityDefect, RIGID_TOLERANCE};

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
    /// Accept a pose whose uncontrolled part (what an arm of fewer than six joints, or a
    /// mechanism of fewer than six degrees of freedom, does not control) is off the poses it
    /// reaches: a solution that reproduces the controlled part is solved, with
    /// [`InverseSolution::deviation`] saying how far off the rest is. Without it such a
    /// solution is [`InverseBranch::Unreachable`].
    pub accept_uncontrolled: bool,
}

impl<const A: usize> InverseOptions<A> {
    /// The options of a mechanism's chain, whose joints its inverse solves first: the same
    /// tolerances and negative lengths, no limits (the actives' are the mechanism's) and no
    /// preferred configuration.
    pub fn for_chain<const J: usize>(&self) -> InverseOptions<J> {
        InverseOptions {
            negative_lengths: self.negative_lengths,
            limits: None,
            rigid_tolerance: self.rigid_tolerance,
            pose_tolerance: self.pose_tolerance,
            preferred: None,
            accept_uncontrolled: self.accept_uncontrolled,
        }
    }
}

impl<const A: usize> Default for InverseOptions<A> {
    fn default() -> Self {
        InverseOptions {
            negative_lengths: false,
            limits: None,
            rigid_tolerance: RIGID_TOLERANCE,
            pose_tolerance: 1e-9,
            preferred: None,
            accept_uncontrolled: false,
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
    /// The largest entry of the difference between the given pose and this solution's
    /// (rounding, for a pose it reaches; with `accept_uncontrolled`, how far the given pose
    /// is from the poses the arm reaches). Zero where the pose check is off (an infinite
    /// `pose_tolerance`) or the steps reproduce the whole pose by construction.
    pub deviation: f64,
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
    /// The mechanism or the arm cannot reach the pose: the joints that reproduce the parts
    /// the steps read leave the rest of the pose off by `deviation` (or, for an arm's task,
    /// its controlled part: the given pose's controlled part is no pose the arm reaches).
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
        /// How far the pose is from what the branch reaches: the largest entry of the
        /// difference in the part of the pose the arm controls, at the joints' values nearest
        /// to a solution (each step with no real root at the value where its equation misses
        /// least; a SCARA asked past its reach: how far past). NaN where the pose check is off
        /// (an infinite `pose_tolerance`).
        distance: f64,
    },
    /// A solution at a singular pose: `free` is not determined by the pose, and moving it
    /// moves the other joints by `moves` times as much (at a wrist singularity, `[.., 1, 0,
    /// -1]`: the sum of the two wrist angles is what the pose fixes). The solution is the
    /// one with `free` at its preferred value (zero when none is given).
    Coupled(CoupledSolution<J, A>),
}

impl<const J: usize, const A: usize> InverseBranch<J, A> {
    /// A branch without a solution as the same branch of a solver with `B` actives (a
    /// mechanism's, over its chain's); `None` for a solved or coupled one.
    pub fn unsolved<const B: usize>(&self) -> Option<InverseBranch<J, B>> {
        Some(match *self {
            InverseBranch::Degenerate { unknown } => InverseBranch::Degenerate { unknown },
            InverseBranch::OutOfRange { active, value } => {
                InverseBranch::OutOfRange { active, value }
            }
            InverseBranch::Unreachable { deviation } => InverseBranch::Unreachable { deviation },
            InverseBranch::NotRigid(d) => InverseBranch::NotRigid(d),
            InverseBranch::Infeasible { unknown, distance } => {
                InverseBranch::Infeasible { unknown, distance }
            }
            InverseBranch::Solved(_) | InverseBranch::Coupled(_) => return None,
        })
    }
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
    /// No branch yet, `count` of them to fill: the drivers build their result in place, as
    /// its branches are most of its size.
    pub(crate) fn to_fill(
        count: usize,
        limits: Option<[(f64, f64); A]>,
        names: [&'static str; A],
    ) -> Self {
        InverseSolutions {
            branches: [InverseBranch::Degenerate { unknown: "" }; B],
            count,
            configurations: 0,
            limits,
            names,
        }
    }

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
            InverseBranch::Infeasible { unknown, .. } => Some(*unknown),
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

/// The step by which a free joint is moved to see how the others move with it.
pub(crate) const FREE_STEP: f64 = 1e-6;

/// How far a joint moves per unit of the free one, from its move `delta` over
/// [`FREE_STEP`]: the exact ratios are small integers, so the finite difference is rounded
/// off.
pub(crate) fn unit_rate(delta: f64) -> f64 {
    ((delta / FREE_STEP) * 1e4).round() / 1e4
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
