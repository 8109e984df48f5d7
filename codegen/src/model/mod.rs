//! Kinematic models: the declaration grammar shared by `dh_chain!` and the build step, and
//! what is derived from a declaration.

mod arm_inverse;
mod chain;
mod closure;
mod decl;
mod elements;
mod elimination;
mod inverse;
mod limbs;
mod mechanism;
mod paired;
mod task;

pub use arm_inverse::{
    derive_arm_inverse, derive_general_inverse, describe_mirror, general_after, ArmInverse,
    ArmStep, ArmStepKind, GeneralInverse, StepMirror, GENERAL_EQUATIONS,
};
pub use chain::{derive_chain, formula, geometric_jacobian, Formula, SerialChain};
pub use decl::limits;
pub use decl::{
    parse_declaration, parse_declaration_with, read_regular_file, read_relative_to, ChainDecl,
    Column, DeclError, Declaration, FileLoader, Folder, InverseSource, InverseStepDecl, Joint,
    LimbDecl, Param, RodDecl, Row, Spanned, UrdfOrigin, DET_ROW_NAMES, MAX_FILE, TASK_DIRECTION,
    TWIST_ROWS,
};
pub use decl::{urdf_chain, UrdfChain};
pub use elimination::{eliminate, Elimination};
pub use inverse::{derive_inverse, AzimuthStep, Inverse, InverseStep, SphericalStep};
pub use limbs::{derive_limb_mechanism, limb_chain, Coefficient, LimbMechanism, Rod};
pub use mechanism::{
    derive_mechanism, derive_mechanism_spanned, frame_to_end, frame_transform, ForwardStep, Leg,
    Mechanism, Point, Singularity,
};
pub use paired::{paired_legs, PairedLegs, PAIRED_DEGREE};
pub use task::{chain_task, ArmTask, TaskRotation};
