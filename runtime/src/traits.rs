//! One interface over every generated chain and mechanism, so that code can be generic over
//! manipulators. `J` is the number of joints, `A` the number of actives.

use crate::forward::ForwardBranch;
use crate::solutions::InverseBranch;
use nalgebra::{Matrix4, SMatrix};

/// A serial chain: joints in, transform and Jacobian out.
pub trait Chain<const J: usize> {
    /// The design parameters, supplied at run time.
    type Params;
    /// The chain's name in its declaration.
    const NAME: &'static str;
    /// The joint names, in the order of the joint array `q`.
    const JOINTS: [&'static str; J];
    /// Whether each joint is revolute (else prismatic).
    const REVOLUTE: [bool; J];
    /// The parameter names.
    const PARAMETERS: &'static [&'static str];
    /// The end transform from the joints.
    fn transform(q: &[f64; J], p: &Self::Params) -> Matrix4<f64>;
    /// The geometric Jacobian `[omega; v]` of the tool point from the joints.
    fn jacobian(q: &[f64; J], p: &Self::Params) -> SMatrix<f64, 6, J>;
    /// `det` of the Jacobian from its factors (joints), where the Jacobian is square.
    fn jacobian_det(q: &[f64; J], p: &Self::Params) -> Option<f64>;
}

/// A closed-loop mechanism on a chain: legs, actives, `J_p`, `D` and `J_s`.
pub trait Mechanism<const J: usize, const A: usize>: Chain<J> {
    /// The active names, in the order of the active array.
    const ACTIVE: [&'static str; A];
    /// The actives (leg lengths, active joints) of a joint vector.
    fn actives(q: &[f64; J], p: &Self::Params) -> [f64; A];
    /// `J_p` of `D dTheta/dt = J_p dq/dt`, from the joints.
    fn jp(q: &[f64; J], p: &Self::Params) -> SMatrix<f64, A, J>;
    /// The diagonal of `D`, from the actives.
    fn d_diagonal(active: &[f64; A]) -> [f64; A];
    /// `J_s`, the rows of the end body's twist the mechanism controls, from the joints.
    fn js(q: &[f64; J], p: &Self::Params) -> SMatrix<f64, A, J>;
    /// `det J_p` from its factors, from the joints.
    fn det_jp(q: &[f64; J], p: &Self::Params) -> f64;
    /// `det J_s` from its factors, from the joints.
    fn det_js(q: &[f64; J], p: &Self::Params) -> f64;
}

/// A mechanism with a declared forward solution.
pub trait ForwardKinematics<const J: usize, const A: usize>: Mechanism<J, A> {
    /// Every branch of the forward kinematics.
    type Solutions: AsRef<[ForwardBranch<J>]>;
    /// Every branch for the actives.
    fn forward(active: &[f64; A], p: &Self::Params) -> Self::Solutions;
}

/// A chain or mechanism with a declared inverse solution.
pub trait InverseKinematics<const J: usize, const A: usize>: Chain<J> {
    /// Every branch of the inverse kinematics.
    type Solutions: AsRef<[InverseBranch<J, A>]>;
    /// Every branch for the pose of the end frame.
    fn inverse(pose: &Matrix4<f64>, p: &Self::Params) -> Self::Solutions;
}
