//! Calls one solver N times on fixed poses (or actuations), for instruction counts under
//! `valgrind --tool=callgrind`: `arm_calls SOLVER N` (SOLVER: derived, opw, puma,
//! puma-unchecked, ur5, newton, delta, delta-reference, octahedral and rpr: the forward kinematics of
//! the octahedral platform and of the planar 3-RPR, every mode; general: the general six-revolute
//! arm's inverse).

use dh_runtime::nalgebra::Matrix4;
use generated::delta::{Delta, DeltaParams};
use generated::opw::{Opw, OpwParams};
use generated::puma560::{Puma560, Puma560Params};
use generated::ur5::{Ur5, Ur5Params};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::pose::Pose;
use std::hint::black_box;
use tests::opw::{parameters, pose_of};
use tests::round_trip::Rng;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let solver = args.get(1).map(String::as_str).unwrap_or("derived");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let mut rng = Rng(1);
    let qs: Vec<[f64; 6]> = (0..64)
        .map(|_| std::array::from_fn(|_| rng.range(-std::f64::consts::PI, std::f64::consts::PI)))
        .collect();
    let p = OpwParams::default();
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| Opw::transform(q, &p)).collect();
    let opw_poses: Vec<Pose> = poses.iter().map(pose_of).collect();
    let robot = OPWKinematics::new(parameters(&p));
    let pp = Puma560Params::default();
    let puma: Vec<Matrix4<f64>> = qs.iter().map(|q| Puma560::transform(q, &pp)).collect();
    let up = Ur5Params::default();
    let ur5: Vec<Matrix4<f64>> = qs.iter().map(|q| Ur5::transform(q, &up)).collect();
    let delta = DeltaParams::default();
    let dims = tests::delta_reference::Dims {
        rb: delta.rb,
        re: delta.re,
        la: delta.la,
        lb: delta.lb,
    };
    let positions: Vec<[f64; 3]> = std::iter::repeat_with(|| [0; 3].map(|_| rng.range(-0.6, 1.3)))
        .filter_map(|t| tests::delta_reference::forward(&dims, &t).map(|m| m[0]))
        .take(64)
        .collect();
    let delta_poses: Vec<Matrix4<f64>> = (positions.iter())
        .map(|q| <Delta as dh_runtime::Chain<3>>::transform(q, &delta))
        .collect();
    let octahedral = generated::octahedral::OctahedralParams::default();
    let legs: Vec<[f64; 6]> = (0..64)
        .map(|_| {
            let q = tests::round_trip::platform_pose(&mut rng);
            generated::octahedral::Octahedral::actives(&q, &octahedral)
        })
        .collect();
    let rpr = generated::planar_3rpr::Planar3RprParams::default();
    let rpr_legs: Vec<[f64; 3]> = (0..64)
        .map(|_| {
            let q = [
                rng.range(1.0, 9.0),
                rng.range(1.0, 9.0),
                rng.range(-3.1, 3.1),
            ];
            generated::planar_3rpr::Planar3Rpr::actives(&q, &rpr)
        })
        .collect();
    let gp = generated::general_6r::General6rParams::default();
    let general: Vec<Matrix4<f64>> = (qs.iter())
        .map(|q| generated::general_6r::General6r::transform(q, &gp))
        .collect();
    let mut found = 0usize;
    for k in 0..n {
        let i = k % 64;
        found += match solver {
            "derived" => black_box(Opw::inverse(&poses[i], &p)).solutions().count(),
            "opw" => black_box(robot.inverse(&opw_poses[i])).len(),
            "puma" => black_box(Puma560::inverse(&puma[i], &pp))
                .solutions()
                .count(),
            "puma-unchecked" => black_box(Puma560::inverse_with(
                &puma[i],
                &pp,
                &dh_runtime::InverseOptions {
                    pose_tolerance: f64::INFINITY,
                    ..Default::default()
                },
            ))
            .solutions()
            .count(),
            "ur5" => black_box(Ur5::inverse(&ur5[i], &up)).solutions().count(),
            "newton" => {
                black_box(tests::newton::newton::<Opw>(
                    &poses[i],
                    qs[i].map(|x| x + 0.05),
                    &p,
                ))
                .1
            }
            "delta" => black_box(Delta::inverse(&delta_poses[i], &delta))
                .solutions()
                .count(),
            "delta-reference" => (black_box(tests::delta_reference::inverse(&dims, &positions[i]))
                .iter())
            .flatten()
            .count(),
            "octahedral" => black_box(generated::octahedral::Octahedral::forward(
                &legs[i],
                &octahedral,
            ))
            .solutions()
            .count(),
            "rpr" => black_box(generated::planar_3rpr::Planar3Rpr::forward(
                &rpr_legs[i],
                &rpr,
            ))
            .solutions()
            .count(),
            "general" => black_box(generated::general_6r::General6r::inverse(&general[i], &gp))
                .solutions()
                .count(),
            _ => 0,
        };
    }
    println!("{solver}: {found}");
}
