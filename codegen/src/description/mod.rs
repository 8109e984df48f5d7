//! Robot descriptions: a declaration written for the tools that describe robots as trees of
//! joint frames (URDF for ROS, MoveIt, Pinocchio and PyBullet; MJCF for MuJoCo). Numeric at
//! the parameters' defaults; nothing here emits Rust.

pub mod mjcf;
pub mod tree;
pub mod urdf;
