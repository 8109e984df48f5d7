//! The inverse of a mechanism whose pose determines its chain's joints: the chain's arm
//! inverse (found by the algebra, as for a serial arm), then the actives of each solution from
//! its joints (the active joints and the legs' lengths). No declared step: a Gough-Stewart
//! platform or a 3-RPR declared on a virtual chain of its pose gets its inverse this way.

use crate::arm::ArmPlan;
use crate::forward::ActivesFn;
use crate::solutions::{
    CoupledSolution, InverseBranch, InverseOptions, InverseSolution, InverseSolutions,
};
use nalgebra::Matrix4;

/// A mechanism's inverse as data: its chain's arm plan and the actives of a joint vector.
pub struct FoundInverse<P: 'static, const J: usize, const Q: usize, const S: usize, const A: usize>
{
    /// The chain's inverse.
    pub arm: ArmPlan<P, J, Q, S>,
    /// The actives of a joint vector (the generated `actives`).
    pub actives: ActivesFn<P, J, A>,
    /// The actives' names, in the order of the active array.
    pub active: [&'static str; A],
}

impl<P: 'static, const J: usize, const Q: usize, const S: usize, const A: usize>
    FoundInverse<P, J, Q, S, A>
{
    /// Every branch for the pose `t`: the chain's branches, each solution with its actives,
    /// out of range where an active is outside `options.limits`. The actives' limits are the
    /// mechanism's; the chain's joints are not limited here.
    #[inline(always)]
    pub fn solve<const B: usize>(
        &self,
        t: &Matrix4<f64>,
        p: &P,
        options: &InverseOptions<A>,
    ) -> InverseSolutions<J, A, B> {
        let arm_options = options.for_chain::<J>();
        let chain = self.arm.solve::<B>(t, p, &arm_options);
        let with_actives =
            |s: &InverseSolution<J, J>| -> Result<InverseSolution<J, A>, InverseBranch<J, A>> {
                let active = (self.actives)(&s.joints, p);
                if let Some(limits) = &options.limits {
                    for (k, (&v, &(lo, hi))) in active.iter().zip(limits).enumerate() {
                        if !(lo <= v && v <= hi) {
                            return Err(InverseBranch::OutOfRange {
                                active: self.active[k],
                                value: v,
                            });
                        }
                    }
                }
                Ok(InverseSolution {
                    joints: s.joints,
                    active,
                    configuration: s.configuration,
                    deviation: s.deviation,
                })
            };
        let mut branches = [InverseBranch::Degenerate { unknown: "" }; B];
        for (out, b) in branches.iter_mut().zip(chain.iter()) {
            *out = match b {
                InverseBranch::Solved(s) => match with_actives(s) {
                    Ok(s) => InverseBranch::Solved(s),
                    Err(e) => e,
                },
                InverseBranch::Coupled(c) => match with_actives(&c.solution) {
                    Ok(s) => InverseBranch::Coupled(CoupledSolution {
                        solution: s,
                        free: c.free,
                        moves: c.moves,
                    }),
                    Err(e) => e,
                },
                other => other
                    .unsolved()
                    .unwrap_or(InverseBranch::Degenerate { unknown: "" }),
            };
        }
        let count = chain.branches().len();
        // the chain's configurations that keep a solution
        let mut kept = [false; B];
        for s in branches[..count].iter().filter_map(InverseBranch::solution) {
            if let Some(k) = kept.get_mut(s.configuration) {
                *k = true;
            }
        }
        let configurations = kept.iter().filter(|k| **k).count();
        InverseSolutions {
            branches,
            count,
            configurations,
            limits: options.limits,
            names: self.active,
        }
    }
}
