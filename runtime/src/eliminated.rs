//! The forward kinematics of a mechanism eliminated to one polynomial at build time: every
//! real root of the univariate (in the half-angle tangent `t` of one angle, or in one length) is an assembly mode.
//! The driver isolates the roots ([`crate::roots`]), back-substitutes the other joints
//! (`N(t) / D(t)`), polishes each configuration by Newton's method on the leg constraints and
//! keeps it only where the legs close to the options' `closure`.

use crate::forward::{ForwardBranch, ForwardOptions, ForwardSolutions};
use crate::near::{NearError, NearSolution};
use crate::roots::real_roots;
use crate::traits::Mechanism;

/// Newton's method from a configuration to actives: the generated `forward_near`.
pub type PolishFn<P, const J: usize> =
    fn(&[f64; J], &[f64; J], &P) -> Result<NearSolution<J>, NearError>;

/// A mechanism's eliminated forward kinematics as data: what the generated code hands the
/// driver. `J` joints and as many actives, `N` coefficients (degree `N - 1`, as many
/// branches), `I` values the univariate is in (the actives themselves, or a mechanism of
/// limbs' rod coefficients, computed from them once per call).
pub struct EliminatedForward<P: 'static, const J: usize, const N: usize, const I: usize = J> {
    /// The joint names.
    pub joints: [&'static str; J],
    /// The joint the univariate is in.
    pub variable: usize,
    /// Whether it is an angle, the univariate in its half-angle tangent (else a length, the
    /// univariate in it).
    pub tangent: bool,
    /// What the univariate is in, from the actives ([`actives_as_inputs`] where it is in
    /// the actives).
    pub inputs: fn(&[f64; J], &P) -> [f64; I],
    /// The univariate's coefficients (`t^0` first) from the inputs.
    pub univariate: fn(&[f64; I], &P) -> [f64; N],
    /// At a root `t`: each other length's numerator `N(t)` at its joint's place, the common
    /// denominator `D(t)` at the variable's; the actives that are joints are taken as given.
    pub back: fn(f64, &[f64; I], &P) -> [f64; J],
    /// The chain joint each active is (`None`: a leg's length or a limb's joint).
    pub joint_of: [Option<usize>; J],
    /// Whether each active is a leg's length, which no mode has negative.
    pub lengths: [bool; J],
    /// Newton's method from a configuration to the actives (the generated `forward_near`).
    pub polish: PolishFn<P, J>,
    /// Whether a configuration closes the loops for the actives (and the inputs made of
    /// them) to a relative tolerance: its actives are the given ones ([`actives_close`]), or
    /// its rods close.
    pub closes: ClosesFn<P, J, I>,
}

/// Whether a configuration closes the loops: `(q, active, inputs, p, closure)`.
pub type ClosesFn<P, const J: usize, const I: usize> =
    fn(&[f64; J], &[f64; J], &[f64; I], &P, f64) -> bool;

/// The actives as the univariate's inputs: a mechanism of legs', whose univariate is in them.
pub fn actives_as_inputs<P, const J: usize>(active: &[f64; J], _: &P) -> [f64; J] {
    *active
}

/// Whether the actives of configuration `q` are `active` to `closure` (relative): the
/// closure test of a mechanism whose actives follow from its joints.
pub fn actives_close<M: Mechanism<J, J>, const J: usize>(
    q: &[f64; J],
    active: &[f64; J],
    _inputs: &[f64; J],
    p: &M::Params,
    closure: f64,
) -> bool {
    let back = M::actives(q, p);
    q.iter().all(|x| x.is_finite())
        && back
            .iter()
            .zip(active)
            .all(|(b, a)| (b - a).abs() <= closure * (1.0 + a.abs()))
}

/// Below this times the largest coefficient, the leading one counts as zero: for an angle,
/// `pi` (the tangent at infinity) is tried as a mode as well.
const AT_INFINITY: f64 = 1e-12;

/// Two polished modes this close (relative) are one: two roots meeting.
const SAME_MODE: f64 = 1e-9;

impl<P: 'static, const J: usize, const N: usize, const I: usize> EliminatedForward<P, J, N, I> {
    /// Every assembly mode for `active`: the solved branches first, in increasing order of
    /// the tangent, then one branch per missing mode: infeasible (a pair of complex roots) or
    /// degenerate (two modes meeting at a type A singularity, or a root whose configuration
    /// does not close the legs). `B` is the degree, `N - 1`.
    pub fn solve<const B: usize>(
        &self,
        active: &[f64; J],
        p: &P,
        options: &ForwardOptions<J>,
    ) -> ForwardSolutions<J, B> {
        const {
            assert!(N >= 2, "a univariate of degree at least 1");
        };
        let name = self.joints.get(self.variable).copied().unwrap_or("");
        let mut branches = [ForwardBranch::Infeasible { unknown: name }; B];
        if active.iter().any(|a| !a.is_finite()) {
            branches.fill(ForwardBranch::NotFinite { unknown: name });
            return ForwardSolutions::from_branches(branches);
        }
        // a leg's length is not negative: no mode reaches one
        let negative_leg = (self.lengths.iter().zip(active)).any(|(l, a)| *l && *a < 0.0);
        if negative_leg {
            return ForwardSolutions::from_branches(branches);
        }
        let inputs = (self.inputs)(active, p);
        let c = (self.univariate)(&inputs, p);
        if c.iter().any(|x| !x.is_finite()) {
            branches.fill(ForwardBranch::NotFinite { unknown: name });
            return ForwardSolutions::from_branches(branches);
        }
        let roots = real_roots(&c);
        let largest = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let at_infinity = self.tangent && c[N - 1].abs() <= AT_INFINITY * largest;
        let candidates = (roots.iter().map(|(t, _)| Some(t))).chain(at_infinity.then_some(None));
        let mut modes = Modes::<J, B>::new();
        for t in candidates {
            let start = self.configuration(t, active, &inputs, p);
            let closes = |q: &[f64; J]| (self.closes)(q, active, &inputs, p, options.closure);
            let polish = |q: &[f64; J]| (self.polish)(active, q, p).ok().map(|s| s.joints);
            // a tangent at infinity that is no mode is not reported
            modes.offer(start, closes, polish, t.is_some());
        }
        modes.branches(&self.joints, name, options)
    }

    /// The joints at the tangent `t` (`None`: at infinity, the angle `pi`).
    fn configuration(
        &self,
        t: Option<f64>,
        active: &[f64; J],
        inputs: &[f64; I],
        p: &P,
    ) -> [f64; J] {
        // at infinity: the limit of N(t) / D(t), read far out on the tangent
        let at = t.unwrap_or(1e8);
        let parts = (self.back)(at, inputs, p);
        let d = parts.get(self.variable).copied().unwrap_or(f64::NAN);
        let mut q = [0.0; J];
        for j in 0..J {
            q[j] = if j != self.variable {
                parts[j] / d
            } else if !self.tangent {
                at
            } else {
                match t {
                    Some(t) => 2.0 * t.atan(),
                    None => std::f64::consts::PI,
                }
            };
        }
        for (a, joint) in self.joint_of.iter().enumerate() {
            if let Some(j) = *joint {
                if j < J {
                    q[j] = active[a];
                }
            }
        }
        q
    }
}

/// The assembly modes found from candidate configurations (a root's each), at most `B`.
pub(crate) struct Modes<const J: usize, const B: usize> {
    modes: [[f64; J]; B],
    found: usize,
    degenerate: usize,
}

impl<const J: usize, const B: usize> Modes<J, B> {
    pub(crate) fn new() -> Self {
        Modes {
            modes: [[0.0; J]; B],
            found: 0,
            degenerate: 0,
        }
    }

    /// A candidate: kept where it closes the loops (after Newton's method where it does not
    /// at once) and is no mode found before. One that does not close is a degenerate branch
    /// where `reported` (at a multiple root, or one within rounding of another, two modes
    /// meet: a type A singularity, where Newton's method stops), as is a repeated one.
    pub(crate) fn offer(
        &mut self,
        start: [f64; J],
        closes: impl Fn(&[f64; J]) -> bool,
        polish: impl FnOnce(&[f64; J]) -> Option<[f64; J]>,
        reported: bool,
    ) {
        // a configuration with a non-finite joint closes nothing
        let closes = |q: &[f64; J]| q.iter().all(|x| x.is_finite()) && closes(q);
        // the root's configuration usually closes the loops already; Newton where not
        let q = if closes(&start) {
            start
        } else {
            match polish(&start) {
                Some(q) if closes(&q) => q,
                _ => {
                    self.degenerate += usize::from(reported);
                    return;
                }
            }
        };
        if self.modes[..self.found].iter().any(|m| same(m, &q)) {
            self.degenerate += 1;
            return;
        }
        if self.found < B {
            self.modes[self.found] = q;
            self.found += 1;
        }
    }

    /// The branches: the modes (or out of range), then the degenerate ones, the rest
    /// infeasible (pairs of complex roots).
    pub(crate) fn branches(
        &self,
        joints: &[&'static str; J],
        name: &'static str,
        options: &ForwardOptions<J>,
    ) -> ForwardSolutions<J, B> {
        let mut branches = [ForwardBranch::Infeasible { unknown: name }; B];
        for (branch, q) in branches.iter_mut().zip(&self.modes[..self.found]) {
            *branch = match (0..J).find(|&j| options.outside_limits(j, q[j])) {
                Some(j) => ForwardBranch::OutOfRange {
                    unknown: joints[j],
                    value: q[j],
                },
                None => ForwardBranch::Solved(*q),
            };
        }
        for b in branches.iter_mut().skip(self.found).take(self.degenerate) {
            *b = ForwardBranch::Degenerate { unknown: name };
        }
        ForwardSolutions::from_branches(branches)
    }
}

fn same<const J: usize>(a: &[f64; J], b: &[f64; J]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= SAME_MODE * (1.0 + x.abs()))
}
