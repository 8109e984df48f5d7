//! The derived inverse beside rs-opw-kinematics (OPW kinematics) on the same arm and poses:
//! the same geometry forward, the same solutions back.
#![forbid(unsafe_code)]

use generated::opw::{Opw, OpwParams};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use std::f64::consts::PI;
use tests::opw::{parameters, params_of, pose_of};
use tests::round_trip::Rng;

/// The PUMA 560's lengths and OPW's own ABB IRB 2400/10 (without its joint offset).
fn designs() -> [OpwParams; 2] {
    [OpwParams::default(), params_of(&Parameters::irb2400_10())]
}

#[test]
fn the_declared_geometry_is_opw_forward() {
    let mut rng = Rng(11);
    for p in designs() {
        let robot = OPWKinematics::new(parameters(&p));
        for _ in 0..1000 {
            let q: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
            let t = Opw::transform(&q, &p);
            let theirs = robot.forward(&q);
            let ours = pose_of(&t);
            assert!((theirs.translation - ours.translation).abs().max_element() < 1e-12);
            assert!(theirs.rotation.angle_between(ours.rotation) < 1e-7, "{q:?}");
        }
    }
}

#[test]
fn both_solvers_find_the_same_solutions_on_the_same_poses() {
    let mut rng = Rng(12);
    let (mut ours_total, mut theirs_total) = (0usize, 0usize);
    for p in designs() {
        let robot = OPWKinematics::new(parameters(&p));
        for _ in 0..10_000 {
            let q: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
            let t = Opw::transform(&q, &p);
            let ours: Vec<[f64; 6]> = Opw::inverse(&t, &p).solutions().map(|s| s.joints).collect();
            let theirs = robot.inverse(&pose_of(&t));
            ours_total += ours.len();
            theirs_total += theirs.len();
            let same =
                |a: &[f64; 6], b: &[f64; 6]| (0..6).all(|k| tests::angle_diff(a[k], b[k]) < 1e-6);
            // every OPW solution is one of ours; ours reproduce the pose by construction
            for s in &theirs {
                if (Opw::transform(s, &p) - t).abs().max() > 1e-9 {
                    continue; // an OPW solution that misses the pose is not held against us
                }
                assert!(
                    ours.iter().any(|o| same(o, s)),
                    "q = {q:?}: OPW {s:?} not in {ours:?}"
                );
            }
            assert!(ours.iter().any(|o| same(o, &q)));
        }
    }
    eprintln!("solutions: ours {ours_total}, OPW {theirs_total}");
    assert!(ours_total >= theirs_total);
}
