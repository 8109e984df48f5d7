//! Conversions to `rs-opw-kinematics`, for comparing the derived arm inverse with it on the
//! same arm and poses.

use dh_runtime::nalgebra::Matrix4;
use generated::opw::OpwParams;
use rs_opw_kinematics::glam::{DMat3, DQuat, DVec3};
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use rs_opw_kinematics::pose::Pose;

/// OPW's parameters for the declared OPW arm (no joint offsets or sign changes: the
/// declaration's joints are OPW's).
pub fn parameters(p: &OpwParams) -> Parameters {
    Parameters {
        a1: p.a1,
        a2: p.a2,
        b: p.b,
        c1: p.c1,
        c2: p.c2,
        c3: p.c3,
        c4: p.c4,
        ..Parameters::new()
    }
}

/// The declared arm's parameters for OPW's.
pub fn params_of(p: &Parameters) -> OpwParams {
    OpwParams {
        a1: p.a1,
        a2: p.a2,
        b: p.b,
        c1: p.c1,
        c2: p.c2,
        c3: p.c3,
        c4: p.c4,
    }
}

/// A rigid transform as OPW's pose.
pub fn pose_of(t: &Matrix4<f64>) -> Pose {
    let m = DMat3::from_cols(
        DVec3::new(t[(0, 0)], t[(1, 0)], t[(2, 0)]),
        DVec3::new(t[(0, 1)], t[(1, 1)], t[(2, 1)]),
        DVec3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]),
    );
    Pose::from_parts(
        DVec3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
        DQuat::from_mat3(&m),
    )
}
