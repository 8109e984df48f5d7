//! The forward kinematics of a closed-loop mechanism from its declared steps: each step is
//! `a cos x + b sin x + c = 0` in one unknown, whose coefficients the generated step function
//! computes from the actives and the unknowns solved before. Two roots per step make a binary
//! tree of `2^steps` branches; a step is solved once per distinct choice of the earlier roots
//! it reads, so branches that differ only in roots a step ignores share its result.

use crate::rigid::affine_mul;
use crate::trig::{root_sin_cos_within, roots_sin_cos_within, NoRoot, TANGENT_TOLERANCE};
use nalgebra::Matrix4;

/// A step function: `[a, b, c, na, nb, nc]` from the known values and their `[sin, cos]`:
/// the coefficients of `a cos x + b sin x + c = 0` and the sizes their rounding is judged by
/// (see [`vanishing`]).
pub type StepFn<P, const K: usize> = fn(&[f64; K], &[[f64; 2]; K], &P) -> [f64; 6];

/// Within this many units of `f64`'s precision of their sizes, `a` and `b` of a step count as
/// zero: what is left of them is the rounding of the inputs (an angle one unit in the last
/// place from `pi/2`) and of the arithmetic.
pub const VANISHING: f64 = 16.0 * f64::EPSILON;

/// `[a, b, c]` of a step's outputs, `a` and `b` zero where they vanish within their rounding
/// (`|a| <= VANISHING na` and `|b| <= VANISHING nb`): the equation does not determine the
/// unknown there, which the driver reports as degenerate instead of a root of the noise. With
/// them, the rounding of `a^2 + b^2 - c^2` (the discriminant): within it of zero, the roots
/// are the double root.
#[inline(always)]
pub fn vanishing([a, b, c, na, nb, nc]: [f64; 6]) -> ([f64; 3], f64) {
    let double = 2.0 * VANISHING * (a.abs() * na + b.abs() * nb + c.abs() * nc);
    if a.abs() <= VANISHING * na && b.abs() <= VANISHING * nb {
        ([0.0, 0.0, c], double)
    } else {
        ([a, b, c], double)
    }
}

/// The known values and their `[sin, cos]` before the first step: the actives in their places,
/// the sine and cosine of each active angle (straight-line generated code).
pub type StartFn<const A: usize, const K: usize> = fn(&[f64; A]) -> ([f64; K], [[f64; 2]; K]);

/// The actives of a joint vector (the generated `actives`): how a branch that took a
/// tangent root is checked.
pub type ActivesFn<P, const J: usize, const A: usize> = fn(&[f64; J], &P) -> [f64; A];

/// A transform from the joints and their `[sin, cos]`.
pub type TransformFn<P, const J: usize> = fn(&[f64; J], &[[f64; 2]; J], &P) -> Matrix4<f64>;

/// How the end pose of a branch is computed: at once, or as the transform of a named frame
/// times the transform from it to the end, each computed once per distinct choice of the roots
/// that fix the joints it reads.
#[derive(Clone, Copy)]
pub enum PoseMap<P: 'static, const J: usize> {
    /// The end transform.
    Whole(TransformFn<P, J>),
    /// `prefix * suffix`; `prefix_mask` and `suffix_mask` are the branch bits each depends on.
    Split {
        /// The named frame's transform.
        prefix: TransformFn<P, J>,
        /// The end seen from the named frame.
        suffix: TransformFn<P, J>,
        /// The branch bits the prefix depends on.
        prefix_mask: usize,
        /// The branch bits the suffix depends on.
        suffix_mask: usize,
    },
}

/// A mechanism's forward solution as data: what the generated code hands the driver.
///
/// `J` joints, `K` known values (the joints, then the leg lengths), `S` steps, `A` actives.
pub struct ForwardPlan<P: 'static, const J: usize, const K: usize, const S: usize, const A: usize> {
    /// The names of the known values.
    pub known: [&'static str; K],
    /// The index in `known` of each step's unknown (always a joint).
    pub unknowns: [usize; S],
    /// The branch bits each step's result depends on: the steps it reads, and theirs.
    pub read_masks: [usize; S],
    /// The known values before the first step.
    pub start: StartFn<A, K>,
    /// The step functions.
    pub steps: [StepFn<P, K>; S],
    /// The end pose of a branch.
    pub pose: PoseMap<P, J>,
    /// The actives of a joint vector, to check the branches that took a tangent root.
    pub actives: ActivesFn<P, J, A>,
}

/// One branch of the forward kinematics: solved, or the step where it fails and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForwardBranch<const J: usize> {
    /// The joints, in declaration order.
    Solved([f64; J]),
    /// No real root: the actives are outside this branch's workspace.
    Infeasible {
        /// The unknown that has no real value.
        unknown: &'static str,
    },
    /// The step's equation vanished identically (a singular configuration): its unknown is
    /// free.
    Degenerate {
        /// The unknown left free.
        unknown: &'static str,
    },
    /// The step's coefficients are not finite numbers: an active or parameter is not finite,
    /// or so large that its square overflows `f64` (beyond about `1e150`).
    NotFinite {
        /// The unknown of that step.
        unknown: &'static str,
    },
    /// The unknown is outside its limits ([`ForwardOptions::limits`]).
    OutOfRange {
        /// The joint outside its limits.
        unknown: &'static str,
        /// Its value.
        value: f64,
    },
}

impl<const J: usize> ForwardBranch<J> {
    /// The joints of a solved branch.
    pub fn solved(&self) -> Option<&[f64; J]> {
        match self {
            ForwardBranch::Solved(q) => Some(q),
            _ => None,
        }
    }

    /// The unknown a failed branch names.
    pub fn unknown(&self) -> Option<&'static str> {
        match self {
            ForwardBranch::Solved(_) => None,
            ForwardBranch::Infeasible { unknown }
            | ForwardBranch::Degenerate { unknown }
            | ForwardBranch::NotFinite { unknown }
            | ForwardBranch::OutOfRange { unknown, .. } => Some(unknown),
        }
    }
}

/// What the forward driver accepts: tolerances and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardOptions<const J: usize> {
    /// Relative slack of the feasibility test `|c| <= (1 + tangent) hypot(a, b)`. A step
    /// inside the slack but past `|c| = hypot(a, b)` takes the double root, and its branch is
    /// kept only if its joints give back the actives to `closure`: rounding may put a true
    /// tangent (a configuration on the workspace boundary) on either side.
    pub tangent: f64,
    /// How closely (relative, `|a' - a| <= closure (1 + |a|)`) the joints of a branch that
    /// took a tangent root must give back the actives.
    pub closure: f64,
    /// The admissible range of each joint (angles in `(-pi, pi]`); `None` admits all.
    pub limits: Option<[(f64, f64); J]>,
}

impl<const J: usize> ForwardOptions<J> {
    /// Whether `value` of joint `joint` is outside its limits (never without limits).
    pub(crate) fn outside_limits(&self, joint: usize, value: f64) -> bool {
        let range = self.limits.as_ref().and_then(|l| l.get(joint));
        range.is_some_and(|(lo, hi)| !(*lo..=*hi).contains(&value))
    }
}

impl<const J: usize> Default for ForwardOptions<J> {
    fn default() -> Self {
        ForwardOptions {
            tangent: FORWARD_TANGENT_TOLERANCE,
            closure: FORWARD_CLOSURE_TOLERANCE,
            limits: None,
        }
    }
}

/// The forward driver's tangent slack by default: wide, since every branch that uses it is
/// checked against the actives ([`ForwardOptions::closure`]).
pub const FORWARD_TANGENT_TOLERANCE: f64 = 1e-7;

/// The closure a tangent branch must reach by default ([`ForwardOptions::closure`]).
pub const FORWARD_CLOSURE_TOLERANCE: f64 = 1e-12;

/// Below this times the squared size of the actives (`(1 + max |a|)^2`: the steps are in
/// lengths or their squares), the `c` of a step with `a = b = 0` counts as zero: the unknown
/// is free. Above, `c = 0` is false: the branch is infeasible.
const DEGENERATE_TOLERANCE: f64 = 1e-9;

/// All `B = 2^steps` branches; branch `k` takes root `bit s of k` at step `s`.
#[derive(Clone, Copy, Debug)]
pub struct ForwardSolutions<const J: usize, const B: usize> {
    branches: [ForwardBranch<J>; B],
}

/// The solved tree: every branch's known values with their `[sin, cos]`, and the step where it
/// failed, if any.
struct Tree<const J: usize, const K: usize, const B: usize> {
    known: [[f64; K]; B],
    sc: [[[f64; 2]; K]; B],
    failed: [Option<ForwardBranch<J>>; B],
}

impl<const J: usize, const K: usize, const B: usize> Tree<J, K, B> {
    #[inline(always)]
    fn solutions(&self) -> ForwardSolutions<J, B> {
        ForwardSolutions {
            branches: std::array::from_fn(|k| match self.failed[k] {
                Some(e) => e,
                None => ForwardBranch::Solved(std::array::from_fn(|i| self.known[k][i])),
            }),
        }
    }
}

impl<const J: usize, const B: usize> ForwardSolutions<J, B> {
    /// Solutions made of their branches (by a driver of this crate).
    pub(crate) fn from_branches(branches: [ForwardBranch<J>; B]) -> Self {
        ForwardSolutions { branches }
    }

    /// The branches in branch order.
    pub fn iter(&self) -> std::slice::Iter<'_, ForwardBranch<J>> {
        self.branches.iter()
    }

    /// The branches as an array.
    pub fn branches(&self) -> &[ForwardBranch<J>; B] {
        &self.branches
    }

    /// The solved branches: `(branch index, joints)`.
    pub fn solutions(&self) -> impl Iterator<Item = (usize, &[f64; J])> {
        self.branches
            .iter()
            .enumerate()
            .filter_map(|(k, b)| b.solved().map(|q| (k, q)))
    }
}

impl<const J: usize, const B: usize> AsRef<[ForwardBranch<J>]> for ForwardSolutions<J, B> {
    fn as_ref(&self) -> &[ForwardBranch<J>] {
        &self.branches
    }
}

impl<'a, const J: usize, const B: usize> IntoIterator for &'a ForwardSolutions<J, B> {
    type Item = &'a ForwardBranch<J>;
    type IntoIter = std::slice::Iter<'a, ForwardBranch<J>>;
    fn into_iter(self) -> Self::IntoIter {
        self.branches.iter()
    }
}

/// The distinct end poses of the solved branches.
#[derive(Clone, Copy, Debug)]
pub struct Poses<const B: usize> {
    /// For each solved branch, the index of its pose in `poses`.
    pub pose_of: [Option<usize>; B],
    /// The distinct poses (the first `count` entries).
    pub poses: [Matrix4<f64>; B],
    /// How many distinct poses there are.
    pub count: usize,
}

impl<const B: usize> Poses<B> {
    /// The distinct poses.
    pub fn distinct(&self) -> &[Matrix4<f64>] {
        &self.poses[..self.count]
    }
}

/// Why a step has no root: `c` and the squared size of the actives tell a vanished
/// equation (`0 = 0`, the unknown free) from a false one (`c = 0`, infeasible) and from one
/// that could not be evaluated.
fn no_root<const J: usize>(
    e: NoRoot,
    [a, b, c]: [f64; 3],
    size: f64,
    unknown: &'static str,
) -> ForwardBranch<J> {
    if !(a.is_finite() && b.is_finite() && c.is_finite()) {
        return ForwardBranch::NotFinite { unknown };
    }
    match e {
        NoRoot::Degenerate if c.abs() <= DEGENERATE_TOLERANCE * size => {
            ForwardBranch::Degenerate { unknown }
        }
        NoRoot::Degenerate | NoRoot::Infeasible => ForwardBranch::Infeasible { unknown },
    }
}

/// `(1 + max |a|)^2`: the squared size of the actives.
fn squared_size<const A: usize>(active: &[f64; A]) -> f64 {
    let m = 1.0 + active.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    m * m
}

/// Whether `a cos x + b sin x + c = 0` was solved past its tangent (inside the slack).
#[inline(always)]
fn past_tangent([a, b, c]: [f64; 3]) -> bool {
    c * c > a * a + b * b
}

impl<P: 'static, const J: usize, const K: usize, const S: usize, const A: usize>
    ForwardPlan<P, J, K, S, A>
{
    fn limit(
        &self,
        options: &ForwardOptions<J>,
        unknown: usize,
        value: f64,
    ) -> Option<ForwardBranch<J>> {
        options
            .outside_limits(unknown, value)
            .then_some(ForwardBranch::OutOfRange {
                unknown: self.known[unknown],
                value,
            })
    }

    /// Every branch for the actives (`B` must be `2^S`). Inlined into the generated caller,
    /// where the plan is a constant: the step functions are then called directly.
    #[inline(always)]
    pub fn solve<const B: usize>(
        &self,
        active: &[f64; A],
        p: &P,
        options: &ForwardOptions<J>,
    ) -> ForwardSolutions<J, B> {
        self.tree::<B>(active, p, options).solutions()
    }

    /// [`ForwardPlan::solve`] and the end pose of every solved branch, grouped: two branches
    /// share a pose when their transforms agree to `1e-9 (1 + |translation|_max)`. The poses
    /// are computed from the sines and cosines the solver found, each factor of a split once
    /// per distinct choice of the roots it depends on.
    #[inline(always)]
    pub fn solve_with_poses<const B: usize>(
        &self,
        active: &[f64; A],
        p: &P,
        options: &ForwardOptions<J>,
    ) -> (ForwardSolutions<J, B>, Poses<B>) {
        let tree = self.tree::<B>(active, p, options);
        (tree.solutions(), self.poses(&tree, p))
    }

    #[inline(always)]
    fn tree<const B: usize>(
        &self,
        active: &[f64; A],
        p: &P,
        options: &ForwardOptions<J>,
    ) -> Tree<J, K, B> {
        let (start, start_sc) = (self.start)(active);
        let mut known = [start; B];
        let mut sc = [start_sc; B];
        let mut failed: [Option<ForwardBranch<J>>; B] = [None; B];
        // the branches that took a root past its tangent, to be checked at the end
        let mut tangent: [Option<usize>; B] = [None; B];
        let size = squared_size(active);
        for s in 0..S.min(usize::BITS as usize - 1) {
            let (unknown, mask) = (self.unknowns[s], self.read_masks[s]);
            let width = 1usize << s;
            if 2 * width > B {
                break;
            }
            type Roots = Result<[[f64; 3]; 2], NoRoot>;
            let mut outcome: [Option<([f64; 3], Roots)>; B] = [None; B];
            for j in 0..width {
                if failed[j].is_some() {
                    failed[j + width] = failed[j];
                    continue;
                }
                let (coefficients, roots) = *outcome[j & mask].get_or_insert_with(|| {
                    let ([a, b, c], double) = vanishing((self.steps[s])(&known[j], &sc[j], p));
                    (
                        [a, b, c],
                        roots_sin_cos_within(a, b, c, options.tangent, double),
                    )
                });
                // children of node j are j (root 0) and j + width (root 1)
                match roots {
                    Ok([r0, r1]) => {
                        // the children share the parent's joints; the actives (the known
                        // values past the joints) are the same in every branch already
                        for i in 0..J.min(K) {
                            known[j + width][i] = known[j][i];
                            sc[j + width][i] = sc[j][i];
                        }
                        known[j][unknown] = r0[0];
                        sc[j][unknown] = [r0[1], r0[2]];
                        known[j + width][unknown] = r1[0];
                        sc[j + width][unknown] = [r1[1], r1[2]];
                        failed[j] = self.limit(options, unknown, r0[0]);
                        failed[j + width] = self.limit(options, unknown, r1[0]);
                        let past = tangent[j].or(past_tangent(coefficients).then_some(unknown));
                        tangent[j] = past;
                        tangent[j + width] = past;
                    }
                    Err(e) => {
                        let why = no_root(e, coefficients, size, self.known[unknown]);
                        // past a tangent, the branch's first infeasible step is that one
                        failed[j] = Some(match (why, tangent[j]) {
                            (ForwardBranch::Infeasible { .. }, Some(u)) => {
                                ForwardBranch::Infeasible {
                                    unknown: self.known[u],
                                }
                            }
                            _ => why,
                        });
                        failed[j + width] = failed[j];
                    }
                }
            }
        }
        for k in 0..B {
            if let (Some(unknown), None) = (tangent[k], failed[k]) {
                failed[k] = self.unclosed(&known[k], unknown, active, p, options);
            }
        }
        Tree { known, sc, failed }
    }

    /// A branch that took a tangent root (for `unknown`), checked: infeasible there unless
    /// its joints give back the actives to [`ForwardOptions::closure`].
    #[cold]
    fn unclosed(
        &self,
        known: &[f64; K],
        unknown: usize,
        active: &[f64; A],
        p: &P,
        options: &ForwardOptions<J>,
    ) -> Option<ForwardBranch<J>> {
        let q: [f64; J] = std::array::from_fn(|i| known.get(i).copied().unwrap_or(0.0));
        let back = (self.actives)(&q, p);
        let closed = back
            .iter()
            .zip(active)
            .all(|(x, a)| (x - a).abs() <= options.closure * (1.0 + a.abs()));
        (!closed).then(|| ForwardBranch::Infeasible {
            unknown: self.known[unknown],
        })
    }

    #[inline(always)]
    fn poses<const B: usize>(&self, tree: &Tree<J, K, B>, p: &P) -> Poses<B> {
        let mut out = Poses {
            pose_of: [None; B],
            poses: [Matrix4::zeros(); B],
            count: 0,
        };
        let mut prefixes: [Option<Matrix4<f64>>; B] = [None; B];
        let mut suffixes: [Option<Matrix4<f64>>; B] = [None; B];
        for k in (0..B).filter(|&k| tree.failed[k].is_none()) {
            let q: [f64; J] = std::array::from_fn(|i| tree.known[k][i]);
            let sc: [[f64; 2]; J] = std::array::from_fn(|i| tree.sc[k][i]);
            let (q, sc) = (&q, &sc);
            let t = match self.pose {
                PoseMap::Whole(f) => f(q, sc, p),
                PoseMap::Split {
                    prefix,
                    suffix,
                    prefix_mask,
                    suffix_mask,
                } => {
                    let a = *prefixes[k & prefix_mask].get_or_insert_with(|| prefix(q, sc, p));
                    let b = *suffixes[k & suffix_mask].get_or_insert_with(|| suffix(q, sc, p));
                    affine_mul(&a, &b)
                }
            };
            // rotation entries are at most 1 in size, so the translation sets the scale
            let scale = 1e-9 * (1.0 + t[12].abs().max(t[13].abs()).max(t[14].abs()));
            let close = |d: &Matrix4<f64>, i: usize| (d[i] - t[i]).abs() <= scale;
            // translations first (column-major indices 12..15): distinct poses differ there
            let same = (0..out.count).find(|&i| {
                let d = &out.poses[i];
                close(d, 12) && close(d, 13) && close(d, 14) && (0..12).all(|e| close(d, e))
            });
            out.pose_of[k] = Some(same.unwrap_or_else(|| {
                out.poses[out.count] = t;
                out.count += 1;
                out.count - 1
            }));
        }
        out
    }

    /// One branch only (`k` as in [`ForwardPlan::solve`]), each step solved for the chosen
    /// root alone: the joints and their `[sin, cos]`, or why the branch fails. Without
    /// `ANGLES` the angles are left NaN (only their sines and cosines are computed, which is
    /// all the generated `_sc` functions read).
    #[inline(always)]
    pub fn branch<const ANGLES: bool>(
        &self,
        active: &[f64; A],
        p: &P,
        k: usize,
    ) -> Result<([f64; J], [[f64; 2]; J]), ForwardBranch<J>> {
        let (mut known, mut sc) = (self.start)(active);
        for s in 0..S {
            let unknown = self.unknowns[s];
            let ([a, b, c], double) = vanishing((self.steps[s])(&known, &sc, p));
            let second = s < usize::BITS as usize && (k >> s) & 1 == 1;
            let r = root_sin_cos_within::<ANGLES>(a, b, c, second, TANGENT_TOLERANCE, double)
                .map_err(|e| no_root(e, [a, b, c], squared_size(active), self.known[unknown]))?;
            if let (Some(x), Some(t)) = (known.get_mut(unknown), sc.get_mut(unknown)) {
                *x = r[0];
                *t = [r[1], r[2]];
            }
        }
        Ok((
            std::array::from_fn(|i| known[i]),
            std::array::from_fn(|i| sc[i]),
        ))
    }
}

impl<const J: usize, const B: usize> std::ops::Index<usize> for ForwardSolutions<J, B> {
    type Output = ForwardBranch<J>;
    fn index(&self, k: usize) -> &ForwardBranch<J> {
        &self.branches[k]
    }
}

impl<const J: usize, const B: usize> IntoIterator for ForwardSolutions<J, B> {
    type Item = ForwardBranch<J>;
    type IntoIter = std::array::IntoIter<ForwardBranch<J>, B>;
    fn into_iter(self) -> Self::IntoIter {
        self.branches.into_iter()
    }
}
