//! One module per subcommand of `hybrid`, each with its arguments (`Args`) and `run`, and
//! the JSON and pose helpers they share.

pub mod delta;
pub mod derive;
pub mod export;
pub mod fk;
pub mod ik;
pub mod optimize;
pub mod paper;
pub mod shards;
pub mod show;
pub mod singular;
pub mod trajectory;

use crate::stdout::say;
use generated::hybrid::HybridParams;
use serde_json::{json, Value};

/// The trajectory of Section 5.3 by default: distance from M (cm), speed (cm/s), samples per
/// second (`trajectory`, `show --trajectory` and `paper`).
pub(crate) const SECTION_5_3: (f64, f64, f64) = (50.0, 10.0, 10.0);

/// Prints `v` as indented JSON.
pub(crate) fn print_json(v: &Value) {
    say!("{}", serde_json::to_string_pretty(v).unwrap_or_default());
}

/// The design parameters as a JSON object.
pub(crate) fn params_json(p: &HybridParams) -> Value {
    json!({"L1": p.L1, "b2": p.b2, "b3x": p.b3x, "b3z": p.b3z, "h1": p.h1, "h2": p.h2})
}

/// A pose as position, roll-pitch-yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`, rad) and unit
/// quaternion `[w, x, y, z]`.
pub(crate) fn pose_parts(t: &dh_runtime::nalgebra::Matrix4<f64>) -> ([f64; 3], [f64; 3], [f64; 4]) {
    use dh_runtime::nalgebra::{Matrix3, Rotation3, UnitQuaternion};
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let rotation = Rotation3::from_matrix_unchecked(r);
    let (roll, pitch, yaw) = rotation.euler_angles();
    let q = UnitQuaternion::from_rotation_matrix(&rotation);
    (
        [t[(0, 3)], t[(1, 3)], t[(2, 3)]],
        [roll, pitch, yaw],
        [q.w, q.i, q.j, q.k],
    )
}

/// A 4x4 matrix as a JSON array of its rows.
pub(crate) fn rows(t: &dh_runtime::nalgebra::Matrix4<f64>) -> Value {
    json!((0..4)
        .map(|r| (0..4).map(|c| t[(r, c)]).collect::<Vec<f64>>())
        .collect::<Vec<_>>())
}

/// `x` for a caption: `digits` decimals, or in exponent form from a million up (a value of
/// `1e100` is not 101 digits).
pub(crate) fn short(x: f64, digits: usize) -> String {
    if x.abs() >= 1e6 {
        format!("{x:.digits$e}")
    } else {
        format!("{x:.digits$}")
    }
}

/// A number as JSON: an infinity as the string `"Infinity"` (JSON has no such number, and
/// `null` means undefined), NaN as `null`.
pub(crate) fn number_json(x: f64) -> Value {
    match x {
        f64::INFINITY => json!("Infinity"),
        f64::NEG_INFINITY => json!("-Infinity"),
        x => json!(x),
    }
}
