//! URDF out: a serial chain's declaration as a URDF robot, for ROS, MoveIt, Pinocchio,
//! PyBullet or any other tool that reads one: its tree of joint frames ([`super::tree`]), each
//! joint's pose as its `origin`, the tool as a fixed joint to a `tool` link.

use super::tree::{escape, num, tree, M4};
use crate::model::ChainDecl;
use std::fmt::Write;

/// `origin xyz rpy` of a rigid transform (URDF's `R = Rz(yaw) Ry(pitch) Rx(roll)`).
fn origin(m: &M4) -> ([f64; 3], [f64; 3]) {
    let xyz = [m[0][3], m[1][3], m[2][3]];
    let cp = (m[0][0] * m[0][0] + m[1][0] * m[1][0]).sqrt();
    let pitch = (-m[2][0]).atan2(cp);
    let (roll, yaw) = if cp > 1e-12 {
        (m[2][1].atan2(m[2][2]), m[1][0].atan2(m[0][0]))
    } else {
        // pitch = +-pi/2: only roll - yaw (or roll + yaw) is defined; take yaw = 0
        ((-m[1][2]).atan2(m[1][1]), 0.0)
    };
    (xyz, [roll, pitch, yaw])
}

fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// The chain as a URDF robot; parameters without a default are an error.
pub fn chain_urdf(decl: &ChainDecl) -> Result<String, String> {
    if !decl.legs.is_empty() {
        return Err(
            "it has legs, and URDF describes trees: a closed-loop mechanism does not fit".into(),
        );
    }
    let t = tree(decl)?;
    let mut xml = String::new();
    let name = escape(&decl.name.value);
    let _ = writeln!(xml, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        xml,
        "<!-- chain {name}, written by codegen::description::urdf -->"
    );
    let _ = writeln!(xml, "<robot name=\"{name}\">");
    let _ = writeln!(xml, "  <link name=\"base\"/>");
    let mut parent = "base".to_string();
    for j in &t.joints {
        if j.repeat {
            return Err(format!(
                "joint `{}` moves two rows; URDF has no coupled joints",
                j.symbol.name()
            ));
        }
        let (xyz, rpy) = origin(&j.pose);
        let jname = escape(j.symbol.name());
        let child = format!("{jname}_link");
        let limit = decl.limits.as_ref().and_then(|l| {
            decl.joints
                .iter()
                .position(|d| d.symbol == j.symbol)
                .and_then(|k| l.get(k).copied())
        });
        let bounded = limit.filter(|(lo, hi)| lo.is_finite() && hi.is_finite());
        let (kind, limit) = match (j.revolute, bounded) {
            (true, Some(l)) => ("revolute", Some(l)),
            (true, None) => ("continuous", None),
            (false, Some(l)) => ("prismatic", Some(l)),
            // URDF asks a prismatic joint for limits; none declared: a range no arm reaches
            (false, None) => ("prismatic", Some((-1e6, 1e6))),
        };
        let mut axis = [0.0; 3];
        axis[j.axis] = j.sign;
        let _ = writeln!(xml, "  <link name=\"{child}\"/>");
        let _ = writeln!(xml, "  <joint name=\"{jname}\" type=\"{kind}\">");
        let _ = writeln!(xml, "    <parent link=\"{parent}\"/>");
        let _ = writeln!(xml, "    <child link=\"{child}\"/>");
        let _ = writeln!(
            xml,
            "    <origin xyz=\"{}\" rpy=\"{}\"/>",
            triple(xyz),
            triple(rpy)
        );
        let _ = writeln!(xml, "    <axis xyz=\"{}\"/>", triple(axis));
        if let Some((lo, hi)) = limit {
            let _ = writeln!(
                xml,
                "    <limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                num(lo),
                num(hi)
            );
        }
        let _ = writeln!(xml, "  </joint>");
        parent = child;
    }
    let (xyz, rpy) = origin(&t.end.1);
    let _ = writeln!(xml, "  <link name=\"tool\"/>");
    let _ = writeln!(xml, "  <joint name=\"tool_fixed\" type=\"fixed\">");
    let _ = writeln!(xml, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(xml, "    <child link=\"tool\"/>");
    let _ = writeln!(
        xml,
        "    <origin xyz=\"{}\" rpy=\"{}\"/>",
        triple(xyz),
        triple(rpy)
    );
    let _ = writeln!(xml, "  </joint>");
    let _ = writeln!(xml, "</robot>");
    Ok(xml)
}
