//! Rust generated from the model files in `models/` by the build step (`build.rs`, which calls
//! `codegen::build`): one module per file, nothing written by hand.
//!
//! ```
//! use generated::hybrid::{Hybrid, HybridParams};
//!
//! let p = HybridParams::default(); // Eq. 68
//! let q = [0.1, 1.1, 0.2, 0.3, 0.4, 60.0];
//! let active = Hybrid::actives(&q, &p);
//! let back = Hybrid::forward(&active, &p);
//! assert!(back.iter().filter_map(|b| b.solved()).any(|s| {
//!     s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)
//! }));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

/// From `models/article_limb.dh`: Table I (`Lower`), Table II (`Upper`) and the whole reference
/// limb `T1 C_u^l T2` (`ReferenceLimb`).
pub mod article_limb {
    include!(concat!(env!("OUT_DIR"), "/article_limb.rs"));
}

/// From `models/puma560.dh`: the PUMA 560, a reference serial arm.
pub mod puma560 {
    include!(concat!(env!("OUT_DIR"), "/puma560.rs"));
}

/// From `models/panda.dh`: the Franka Emika Panda (seven joints, the last one given to the
/// inverse).
pub mod panda {
    include!(concat!(env!("OUT_DIR"), "/panda.rs"));
}

/// From `models/iiwa.dh`: the KUKA LBR iiwa 14 R820 (seven joints, the elbow's roll given
/// to the inverse).
pub mod iiwa {
    include!(concat!(env!("OUT_DIR"), "/iiwa.rs"));
}

/// From `models/planar_3rpr.dh`: the planar 3-RPR, its forward kinematics eliminated to a
/// polynomial of degree 6.
pub mod planar_3rpr {
    include!(concat!(env!("OUT_DIR"), "/planar_3rpr.rs"));
}

/// From `models/octahedral.dh`: the octahedral 3-3 Gough-Stewart platform, its forward
/// kinematics through one polynomial of degree 16.
pub mod octahedral {
    include!(concat!(env!("OUT_DIR"), "/octahedral.rs"));
}

/// From `models/irb140.dh`: the ABB IRB 140 (a spherical wrist).
pub mod irb140 {
    include!(concat!(env!("OUT_DIR"), "/irb140.rs"));
}

/// From `models/kr5.dh`: the KUKA KR5 (a spherical wrist, offsets at the shoulder).
pub mod kr5 {
    include!(concat!(env!("OUT_DIR"), "/kr5.rs"));
}

/// From `models/opw.dh`: the ortho-parallel arm of OPW kinematics in its own geometry (the
/// PUMA 560's lengths by default), for comparisons with OPW solvers.
pub mod opw {
    include!(concat!(env!("OUT_DIR"), "/opw.rs"));
}

/// From `models/general_6r.dh`: a six-revolute arm with no two axes meeting or parallel, whose
/// inverse is the elimination to degree 16.
pub mod general_6r {
    include!(concat!(env!("OUT_DIR"), "/general_6r.rs"));
}

/// From `models/offset_arm.dh`: a PUMA-like arm with constant angles off the multiples of
/// `pi/12` (a shoulder offset, a turned flange, a tilted tool).
pub mod offset_arm {
    include!(concat!(env!("OUT_DIR"), "/offset_arm.rs"));
}

/// From `models/stanford.dh`: the Stanford arm (a prismatic third joint, a spherical wrist).
pub mod stanford {
    include!(concat!(env!("OUT_DIR"), "/stanford.rs"));
}

/// From `models/ur3.dh`: the Universal Robots UR3 (three parallel axes).
pub mod ur3 {
    include!(concat!(env!("OUT_DIR"), "/ur3.rs"));
}

/// From `models/ur10.dh`: the Universal Robots UR10 (three parallel axes).
pub mod ur10 {
    include!(concat!(env!("OUT_DIR"), "/ur10.rs"));
}

/// From `models/ur5.dh`: the Universal Robots UR5 (three parallel axes).
pub mod ur5 {
    include!(concat!(env!("OUT_DIR"), "/ur5.rs"));
}

/// From `models/ur5_urdf.dh`: the UR5 read from its URDF file (`models/ur5.urdf`).
pub mod ur5_urdf {
    include!(concat!(env!("OUT_DIR"), "/ur5_urdf.rs"));
}

/// From `models/hybrid.dh`: the article's whole manipulator, its reference limb with the legs
/// of both parallel mechanisms (`jacobian` and `js` are `J_s` at the end effector).
pub mod hybrid {
    include!(concat!(env!("OUT_DIR"), "/hybrid.rs"));
}

/// The generated source text of each module, for tools that show the emitted code.
pub mod sources {
    /// `hybrid.rs`, generated from `models/hybrid.dh`.
    pub const HYBRID: &str = include_str!(concat!(env!("OUT_DIR"), "/hybrid.rs"));
}

/// From `models/lower.dh`: the article's lower mechanism (1-RRR 2-SPS) alone.
pub mod lower {
    include!(concat!(env!("OUT_DIR"), "/lower.rs"));
}

/// From `models/upper.dh`: the article's upper mechanism (3-UPU) alone on a fixed base.
pub mod upper {
    include!(concat!(env!("OUT_DIR"), "/upper.rs"));
}

/// From `models/scara.dh`: a four-axis SCARA (position and yaw).
pub mod scara {
    include!(concat!(env!("OUT_DIR"), "/scara.rs"));
}

/// From `models/palletizer.dh`: a four-axis palletizer whose flange stays level (position
/// and yaw).
pub mod palletizer {
    include!(concat!(env!("OUT_DIR"), "/palletizer.rs"));
}

/// From `models/five_axis.dh`: a five-axis arm (position and the direction of the tool).
pub mod five_axis {
    include!(concat!(env!("OUT_DIR"), "/five_axis.rs"));
}

/// From `models/delta.dh`: the Delta robot (Clavel), declared as limbs and rods.
pub mod delta {
    include!(concat!(env!("OUT_DIR"), "/delta.rs"));
}

/// From `models/five_bar.dh`: the planar five-bar linkage, declared as limbs and rods.
pub mod five_bar {
    include!(concat!(env!("OUT_DIR"), "/five_bar.rs"));
}

/// From `models/planar_3rrr.dh`: the planar 3-RRR parallel mechanism, declared as limbs and
/// rods.
pub mod planar_3rrr {
    include!(concat!(env!("OUT_DIR"), "/planar_3rrr.rs"));
}

/// From `models/rus6.dh`: a rotary 6-RUS hexapod, declared as limbs and rods.
pub mod rus6 {
    include!(concat!(env!("OUT_DIR"), "/rus6.rs"));
}
