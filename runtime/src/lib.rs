//! What generated kinematics code calls at run time, and nothing else: one [`sin_cos`], the
//! roots of `a cos x + b sin x + c = 0`, the rigidity check of a pose, and the drivers that
//! walk the branch tree of a declared forward or inverse solution. It re-exports
//! [`nalgebra`], and generated code names everything by absolute path
//! (`::dh_runtime::nalgebra::Matrix4`), so a crate with generated code needs this one
//! dependency.
//!
//! ```
//! use dh_runtime::{roots_sin_cos, sin_cos, TANGENT_TOLERANCE};
//!
//! // 2 cos x + sin x - 1 = 0: two roots, each with its sine and cosine
//! let roots = roots_sin_cos(2.0, 1.0, -1.0, TANGENT_TOLERANCE).unwrap();
//! for [x, s, c] in roots {
//!     assert!((2.0 * x.cos() + x.sin() - 1.0).abs() < 1e-15);
//!     let (sx, cx) = sin_cos(x);
//!     assert!((sx - s).abs() < 1e-15 && (cx - c).abs() < 1e-15);
//! }
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod arm;
pub mod eliminated;
pub mod forward;
pub mod found;
pub mod general;
pub mod inverse;
pub mod lanes;
pub mod limbs;
pub mod manipulability;
pub mod near;
pub mod paired;
pub mod rigid;
pub mod roots;
pub mod solutions;
pub mod task;
pub mod traits;
pub mod trig;

pub use arm::{ArmFn, ArmPlan, ArmStep, Mirror, MAX_ARM_STEPS};
pub use eliminated::EliminatedForward;
pub use forward::{
    vanishing, ActivesFn, ForwardBranch, ForwardOptions, ForwardPlan, ForwardSolutions, PoseMap,
    Poses, FORWARD_CLOSURE_TOLERANCE, FORWARD_TANGENT_TOLERANCE, VANISHING,
};
pub use found::FoundInverse;
pub use general::{GeneralPlan, GENERAL_BRANCHES};
pub use inverse::{InversePlan, InverseStep, PoseCheck};
pub use lanes::{Lanes, TransformLanesFn};
pub use limbs::{LimbInverse, RodLoops};
pub use manipulability::manipulability;
pub use nalgebra;
pub use near::{forward_near, NearError, NearOptions, NearSolution};
pub use paired::{PairedForward, PairedGeometry, PAIRED_DEGREE};
pub use rigid::{check_rigid, length_scale, pose_deviation, RigidityDefect, RIGID_TOLERANCE};
pub use roots::{real_roots, real_roots_touching, real_roots_within, RealRoots, RootKind};
pub use solutions::{
    CoupledSolution, InverseBranch, InverseError, InverseOptions, InverseSolution, InverseSolutions,
};
pub use task::{PoseTask, TaskRotation};
pub use traits::{Chain, ForwardKinematics, InverseKinematics, Mechanism};
pub use trig::{
    atan2, atan2_lanes, root_sin_cos, root_sin_cos_within, roots_sin_cos, roots_sin_cos_fast,
    roots_sin_cos_pair, roots_sin_cos_pairs, roots_sin_cos_within, sin_cos, sin_cos_lanes,
    trig_roots, wrap, NoRoot, TrigRoots, TANGENT_TOLERANCE,
};
