//! MJCF out: a declaration as a MuJoCo model, closed loops included. The chain is a tree of
//! bodies, one per joint (a hinge or slide about its `z` axis, with the row's constant part
//! before the joint as the body's pose, as in URDF); a joint that moves a second row (the
//! `-theta5` of a UPU limb) is a second hinge held to the first by a `joint` equality. Each
//! leg is a ball joint at its first point and a slide along the leg, whose tip site is held
//! to its second point by a `connect` equality; a rod is a ball at its first point and a
//! rigid rod of its length to a tip held the same way. Each limb is a branch of bodies from
//! the frame it starts at. Every active has a position actuator. Points
//! are sites in their frames' bodies, so a script can read them. Parameters take their
//! defaults; lengths keep the declaration's unit.

use super::tree::{escape, identity, num, point, tree, M4};
use crate::model::ChainDecl;
use std::collections::HashMap;
use std::fmt::Write;

/// A body of the tree.
struct Body {
    name: String,
    parent: Option<usize>,
    /// Pose in the parent's frame (the world's for `None`).
    pose: M4,
    /// `(name, type, axis, sign)`.
    joint: Option<(String, &'static str, usize, f64)>,
    sites: Vec<Site>,
}

/// A site: `(name, position, orientation)` in its body's frame.
type Site = (String, [f64; 3], Option<[f64; 4]>);

/// `w x y z` of a rotation matrix (Shepperd's method).
fn quaternion(m: &M4) -> [f64; 4] {
    let t = m[0][0] + m[1][1] + m[2][2];
    let q = if t > 0.0 {
        let s = (t + 1.0).sqrt() * 2.0;
        [
            0.25 * s,
            (m[2][1] - m[1][2]) / s,
            (m[0][2] - m[2][0]) / s,
            (m[1][0] - m[0][1]) / s,
        ]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
        [
            (m[2][1] - m[1][2]) / s,
            0.25 * s,
            (m[0][1] + m[1][0]) / s,
            (m[0][2] + m[2][0]) / s,
        ]
    } else if m[1][1] > m[2][2] {
        let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
        [
            (m[0][2] - m[2][0]) / s,
            (m[0][1] + m[1][0]) / s,
            0.25 * s,
            (m[1][2] + m[2][1]) / s,
        ]
    } else {
        let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
        [
            (m[1][0] - m[0][1]) / s,
            (m[0][2] + m[2][0]) / s,
            (m[1][2] + m[2][1]) / s,
            0.25 * s,
        ]
    };
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    q.map(|x| x / n)
}

/// The declaration as MJCF text. `joint_damping` damps every joint (the loops settle), `kp`
/// is the actuators' stiffness.
pub fn chain_mjcf(decl: &ChainDecl, joint_damping: f64, kp: f64) -> Result<String, String> {
    let t = tree(decl)?;
    let (mut bodies, couplings) = joint_bodies(&t);
    // points as sites in their frames' bodies, and the end frame's origin
    let mut world_sites: Vec<Site> = Vec::new();
    let mut place = |body: Option<usize>, site: Site, bodies: &mut Vec<Body>| match body {
        Some(b) => bodies[b].sites.push(site),
        None => world_sites.push(site),
    };
    let mut site_body: HashMap<String, (Option<usize>, [f64; 3])> = HashMap::new();
    let on_limb = |f: &str| {
        (decl.limbs.iter()).any(|l| l.name.value == f || l.frames.iter().any(|(n, _)| n.value == f))
    };
    for p in decl.points.iter().filter(|p| !on_limb(&p.frame.value)) {
        let at = point(decl, &t, &p.name.value)?;
        site_body.insert(p.name.value.clone(), at);
        place(at.0, (escape(&p.name.value), at.1, None), &mut bodies);
    }
    // the end frame, turned as it is (a script reads the pose there)
    let end = [t.end.1[0][3], t.end.1[1][3], t.end.1[2][3]];
    place(
        t.end.0,
        ("end".to_string(), end, Some(quaternion(&t.end.1))),
        &mut bodies,
    );
    // limbs: their joints' bodies from the frame each starts at; their points as sites
    limb_bodies(decl, &t, &mut bodies, &mut world_sites, &mut site_body)?;
    // legs: a ball at the first point, a slide along the leg, the tip held to the second
    let mut connects = Vec::new();
    for leg in &decl.legs {
        let (body, at) = site_body
            .get(&leg.from.value)
            .copied()
            .ok_or_else(|| format!("leg `{}`: no point `{}`", leg.length.name(), leg.from.value))?;
        let name = escape(leg.length.name());
        bodies.push(Body {
            name: format!("{name}_ball"),
            parent: body,
            pose: translation(at),
            joint: Some((format!("{name}_ball"), "ball", 2, 1.0)),
            sites: Vec::new(),
        });
        let ball = bodies.len() - 1;
        bodies.push(Body {
            name: format!("{name}_rod"),
            parent: Some(ball),
            pose: identity(),
            joint: Some((name.clone(), "slide", 2, 1.0)),
            sites: vec![(format!("{name}_tip"), [0.0; 3], None)],
        });
        connects.push((format!("{name}_tip"), escape(&leg.to.value)));
    }
    // rods: a ball at the first point and a rigid rod of the rod's length along its z, the
    // tip held to the second point
    for rod in &decl.rods {
        let (body, at) = site_body
            .get(&rod.from.value)
            .copied()
            .ok_or_else(|| format!("rod `{}`: no point `{}`", rod.name.value, rod.from.value))?;
        let defaults: HashMap<_, _> = (decl.parameters.iter())
            .filter_map(|p| p.default.map(|d| (p.symbol.clone(), d)))
            .collect();
        let length = (rod.length.eval(&|s| defaults.get(s).copied()))
            .map_err(|e| format!("rod `{}`: {e}", rod.name.value))?;
        let name = escape(&rod.name.value);
        bodies.push(Body {
            name: format!("{name}_ball"),
            parent: body,
            pose: translation(at),
            joint: Some((format!("{name}_ball"), "ball", 2, 1.0)),
            sites: vec![(format!("{name}_tip"), [0.0, 0.0, length], None)],
        });
        connects.push((format!("{name}_tip"), escape(&rod.to.value)));
    }
    Ok(document(
        decl,
        &Parts {
            bodies: &bodies,
            world_sites: &world_sites,
            connects: &connects,
            couplings: &couplings,
        },
        joint_damping,
        kp,
    ))
}

/// The translation to `at`.
fn translation(at: [f64; 3]) -> M4 {
    let mut pose = identity();
    for (k, x) in at.iter().enumerate() {
        pose[k][3] = *x;
    }
    pose
}

/// Each limb's joints as bodies (the first a child of the chain's body its `from` frame moves
/// with, posed there), and the points of its frames as sites in them.
fn limb_bodies(
    decl: &ChainDecl,
    chain: &super::tree::Tree,
    bodies: &mut Vec<Body>,
    world_sites: &mut Vec<Site>,
    site_body: &mut HashMap<String, (Option<usize>, [f64; 3])>,
) -> Result<(), String> {
    for limb in &decl.limbs {
        let mut own = crate::model::limb_chain(decl, limb);
        // the limb's end is its own `end`
        own.points = (decl.points.iter())
            .filter(|p| {
                p.frame.value == limb.name.value
                    || limb.frames.iter().any(|(f, _)| f.value == p.frame.value)
            })
            .cloned()
            .map(|mut p| {
                if p.frame.value == limb.name.value {
                    p.frame.value = "end".into();
                }
                p
            })
            .collect();
        let t = tree(&own)?;
        // `base` is the world, before the chain's own base transform
        let (start_body, start) = match limb.from.value.as_str() {
            "base" => (None, identity()),
            f => super::tree::frame(decl, chain, f)?,
        };
        let offset = bodies.len();
        let (mut own_bodies, _) = joint_bodies(&t);
        for (k, b) in own_bodies.iter_mut().enumerate() {
            if k == 0 {
                b.parent = start_body;
                b.pose = super::tree::mul(&start, &b.pose);
            } else {
                b.parent = b.parent.map(|p| p + offset);
            }
        }
        bodies.extend(own_bodies);
        for p in &own.points {
            let (joint, at) = point(&own, &t, &p.name.value)?;
            let (body, at) = match joint {
                Some(j) => (Some(offset + j), at),
                // before the limb's first joint: in the frame it starts from
                None => (start_body, super::tree::apply(&start, at)),
            };
            site_body.insert(p.name.value.clone(), (body, at));
            let site = (escape(&p.name.value), at, None);
            match body {
                Some(b) => bodies[b].sites.push(site),
                None => world_sites.push(site),
            }
        }
    }
    Ok(())
}

/// A body per joint, in order, each the child of the one before; a coupled row's second hinge
/// is named apart, with the joint it repeats.
fn joint_bodies(t: &super::tree::Tree) -> (Vec<Body>, Vec<(String, String)>) {
    let mut bodies: Vec<Body> = Vec::new();
    // (second hinge, the joint it repeats): the first occurrence keeps the joint's name
    let mut couplings: Vec<(String, String)> = Vec::new();
    for (k, j) in t.joints.iter().enumerate() {
        let base = j.symbol.name().to_string();
        let name = if j.repeat {
            let n = format!("{base}_{}", k + 1);
            couplings.push((n.clone(), base));
            n
        } else {
            base
        };
        bodies.push(Body {
            name: format!("{name}_body"),
            parent: k.checked_sub(1),
            pose: j.pose,
            joint: Some((
                name,
                if j.revolute { "hinge" } else { "slide" },
                j.axis,
                j.sign,
            )),
            sites: Vec::new(),
        });
    }
    (bodies, couplings)
}

/// What the document holds: the bodies, the world's sites, the legs' tips held to their
/// points and the coupled hinges.
struct Parts<'a> {
    bodies: &'a [Body],
    world_sites: &'a [Site],
    connects: &'a [(String, String)],
    couplings: &'a [(String, String)],
}

/// The MJCF document of the parts.
fn document(decl: &ChainDecl, parts: &Parts, joint_damping: f64, kp: f64) -> String {
    let Parts {
        bodies,
        world_sites,
        connects,
        couplings,
    } = parts;
    let mut xml = String::new();
    let model = escape(&decl.name.value);
    let _ = writeln!(xml, "<mujoco model=\"{model}\">");
    let _ = writeln!(
        xml,
        "  <!-- written by codegen::description::mjcf: lengths in the declaration's unit -->"
    );
    let _ = writeln!(xml, "  <compiler angle=\"radian\"/>");
    let _ = writeln!(
        xml,
        "  <option timestep=\"0.0001\" gravity=\"0 0 0\" integrator=\"implicitfast\"/>"
    );
    let _ = writeln!(xml, "  <default>");
    let _ = writeln!(
        xml,
        "    <joint damping=\"{}\" armature=\"0.01\"/>",
        num(joint_damping)
    );
    let _ = writeln!(xml, "    <equality solref=\"0.0005 1\"/>");
    let _ = writeln!(xml, "    <site size=\"0.5\"/>");
    let _ = writeln!(xml, "  </default>");
    let _ = writeln!(xml, "  <worldbody>");
    for site in world_sites.iter() {
        write_site(&mut xml, "    ", site);
    }
    write_bodies(&mut xml, bodies, None, 2);
    let _ = writeln!(xml, "  </worldbody>");
    let _ = writeln!(xml, "  <equality>");
    for (tip, point) in connects.iter() {
        let _ = writeln!(xml, "    <connect site1=\"{tip}\" site2=\"{point}\"/>");
    }
    for (second, of) in couplings.iter() {
        let _ = writeln!(
            xml,
            "    <joint joint1=\"{}\" joint2=\"{}\" polycoef=\"0 1 0 0 0\"/>",
            escape(second),
            escape(of)
        );
    }
    let _ = writeln!(xml, "  </equality>");
    let _ = writeln!(xml, "  <actuator>");
    for a in &decl.active {
        let n = escape(a.value.name());
        let _ = writeln!(
            xml,
            "    <position name=\"{n}\" joint=\"{n}\" kp=\"{}\"/>",
            num(kp)
        );
    }
    let _ = writeln!(xml, "  </actuator>");
    let _ = writeln!(xml, "</mujoco>");
    xml
}

fn write_bodies(xml: &mut String, bodies: &[Body], parent: Option<usize>, depth: usize) {
    let pad = "  ".repeat(depth);
    for (i, b) in bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.parent == parent)
    {
        let p = [b.pose[0][3], b.pose[1][3], b.pose[2][3]];
        let q = quaternion(&b.pose);
        let _ = writeln!(
            xml,
            "{pad}<body name=\"{}\" pos=\"{} {} {}\" quat=\"{} {} {} {}\">",
            escape(&b.name),
            num(p[0]),
            num(p[1]),
            num(p[2]),
            num(q[0]),
            num(q[1]),
            num(q[2]),
            num(q[3])
        );
        // light bodies: a kinematic model, whose damped loops then settle in a simulated
        // second or two
        let _ = writeln!(
            xml,
            "{pad}  <inertial pos=\"0 0 0\" mass=\"0.001\" diaginertia=\"0.001 0.001 0.001\"/>"
        );
        if let Some((name, kind, axis, sign)) = &b.joint {
            if *kind == "ball" {
                let _ = writeln!(
                    xml,
                    "{pad}  <joint name=\"{}\" type=\"ball\"/>",
                    escape(name)
                );
            } else {
                let mut a = [0.0; 3];
                a[*axis] = *sign;
                let _ = writeln!(
                    xml,
                    "{pad}  <joint name=\"{}\" type=\"{kind}\" axis=\"{} {} {}\"/>",
                    escape(name),
                    num(a[0]),
                    num(a[1]),
                    num(a[2])
                );
            }
        }
        for site in &b.sites {
            write_site(xml, &format!("{pad}  "), site);
        }
        write_bodies(xml, bodies, Some(i), depth + 1);
        let _ = writeln!(xml, "{pad}</body>");
    }
}

fn write_site(xml: &mut String, pad: &str, (name, p, q): &Site) {
    let turn = match q {
        Some(q) => format!(
            " quat=\"{} {} {} {}\"",
            num(q[0]),
            num(q[1]),
            num(q[2]),
            num(q[3])
        ),
        None => String::new(),
    };
    let _ = writeln!(
        xml,
        "{pad}<site name=\"{name}\" pos=\"{} {} {}\"{turn}/>",
        num(p[0]),
        num(p[1]),
        num(p[2])
    );
}
