//! All solutions of the closed-form inverse beside rs-opw-kinematics on the same poses, and
//! beside one Newton-Raphson solve from a nearby start.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dh_runtime::nalgebra::Matrix4;
use generated::five_axis::{FiveAxis, FiveAxisParams};
use generated::iiwa::{Iiwa, IiwaParams};
use generated::opw::{Opw, OpwParams};
use generated::panda::{Panda, PandaParams};
use generated::puma560::{Puma560, Puma560Params};
use generated::scara::{Scara, ScaraParams};
use generated::ur5::{Ur5, Ur5Params};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::pose::Pose;
use std::f64::consts::PI;
use tests::bench::keep;
use tests::newton::newton;
use tests::opw::{parameters, pose_of};
use tests::round_trip::Rng;

const POSES: usize = 64;

fn configurations(seed: u64) -> Vec<[f64; 6]> {
    let mut rng = Rng(seed);
    (0..POSES)
        .map(|_| std::array::from_fn(|_| rng.range(-PI, PI)))
        .collect()
}

fn nearby(q: &[f64; 6]) -> [f64; 6] {
    q.map(|x| x + 0.05)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("arm inverse, per pose");
    // the PUMA 560 in OPW's geometry: both solvers on the same poses
    let p = OpwParams::default();
    let qs = configurations(1);
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| Opw::transform(q, &p)).collect();
    let opw_poses: Vec<Pose> = poses.iter().map(pose_of).collect();
    let robot = OPWKinematics::new(parameters(&p));
    let mut k = 0;
    g.bench_function("PUMA 560 (OPW geometry), derived, all 8", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Opw::inverse(black_box(&poses[k]), &p))
        })
    });
    let unchecked = dh_runtime::InverseOptions {
        pose_tolerance: f64::INFINITY,
        ..dh_runtime::InverseOptions::default()
    };
    g.bench_function(
        "PUMA 560 (OPW geometry), derived, all 8, no pose check",
        |b| {
            b.iter(|| {
                k = (k + 1) % POSES;
                keep(Opw::inverse_with(black_box(&poses[k]), &p, &unchecked))
            })
        },
    );
    g.bench_function("PUMA 560 (OPW geometry), rs-opw-kinematics, all 8", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(robot.inverse(black_box(&opw_poses[k])))
        })
    });
    g.bench_function("PUMA 560 (OPW geometry), Newton-Raphson, one", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(newton::<Opw>(black_box(&poses[k]), nearby(&qs[k]), &p))
        })
    });
    // the Robotics Toolbox tables
    let p = Puma560Params::default();
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| Puma560::transform(q, &p)).collect();
    g.bench_function("PUMA 560 (D-H table), derived, all 8", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Puma560::inverse(black_box(&poses[k]), &p))
        })
    });
    let p = Ur5Params::default();
    let qs = configurations(2);
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| Ur5::transform(q, &p)).collect();
    g.bench_function("UR5, derived, all 8", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Ur5::inverse(black_box(&poses[k]), &p))
        })
    });
    g.bench_function("UR5, Newton-Raphson, one", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(newton::<Ur5>(black_box(&poses[k]), nearby(&qs[k]), &p))
        })
    });
    // arms of fewer than six joints on their tasks
    let p = ScaraParams::default();
    let mut rng = Rng(3);
    let poses: Vec<Matrix4<f64>> = (0..POSES)
        .map(|_| {
            let q = [
                rng.range(-PI, PI),
                rng.range(-PI, PI),
                rng.range(0.0, 0.3),
                rng.range(-PI, PI),
            ];
            Scara::transform(&q, &p)
        })
        .collect();
    g.bench_function("SCARA (position + yaw), derived, all 2", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Scara::inverse(black_box(&poses[k]), &p))
        })
    });
    let p = FiveAxisParams::default();
    let poses: Vec<Matrix4<f64>> = (0..POSES)
        .map(|_| FiveAxis::transform(&std::array::from_fn(|_| rng.range(-PI, PI)), &p))
        .collect();
    g.bench_function(
        "five-axis arm (position + direction), derived, all 8",
        |b| {
            b.iter(|| {
                k = (k + 1) % POSES;
                keep(FiveAxis::inverse(black_box(&poses[k]), &p))
            })
        },
    );
    // seven-joint arms, one joint given
    let p = PandaParams::default();
    let cases: Vec<(Matrix4<f64>, f64)> = (0..POSES)
        .map(|_| {
            let q: [f64; 7] = std::array::from_fn(|_| rng.range(-2.8, 2.8));
            (Panda::transform(&q, &p), q[6])
        })
        .collect();
    g.bench_function("Panda (q7 given), derived, all 8", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let (t, q7) = &cases[k];
            keep(Panda::inverse(black_box(t), &[*q7], &p))
        })
    });
    let p = IiwaParams::default();
    let cases: Vec<(Matrix4<f64>, f64)> = (0..POSES)
        .map(|_| {
            let q: [f64; 7] = std::array::from_fn(|_| rng.range(-2.8, 2.8));
            (Iiwa::transform(&q, &p), q[2])
        })
        .collect();
    g.bench_function("iiwa (q3 given), derived, all 8", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let (t, q3) = &cases[k];
            keep(Iiwa::inverse(black_box(t), &[*q3], &p))
        })
    });
    g.finish();
}

/// The derivation: a whole arm declaration (transforms, Jacobian, det factors, inverse,
/// code), and the inverse's search alone.
fn derivation(c: &mut Criterion) {
    let mut g = c.benchmark_group("arm derivation");
    g.sample_size(20);
    for (name, model) in [
        (
            "PUMA 560",
            include_str!("../../generated/models/puma560.dh"),
        ),
        ("UR5", include_str!("../../generated/models/ur5.dh")),
        (
            "Panda (q7 given)",
            include_str!("../../generated/models/panda.dh"),
        ),
    ] {
        g.bench_function(format!("{name}: expand the declaration"), |b| {
            b.iter(|| keep(codegen::expand_declaration(black_box(model)).unwrap()))
        });
        let decl = codegen::model::parse_declaration(model).unwrap();
        let chain = codegen::model::derive_chain(&decl.chains[0]).unwrap();
        g.bench_function(format!("{name}: derive the inverse alone"), |b| {
            b.iter(|| keep(codegen::model::derive_arm_inverse(black_box(&chain)).unwrap()))
        });
    }
    // the same arm from its URDF file (joints read, quarter turns snapped, limits kept)
    let models = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/models"));
    let load = codegen::model::read_relative_to(models);
    let model = include_str!("../../generated/models/ur5_urdf.dh");
    g.bench_function("UR5 from its URDF: expand the declaration", |b| {
        b.iter(|| keep(codegen::expand_declaration_with(black_box(model), &load).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench, derivation);
criterion_main!(benches);
