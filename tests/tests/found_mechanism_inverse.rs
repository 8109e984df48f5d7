//! Mechanisms with no declared step whose pose determines their chain's joints: `solve
//! inverse;` finds the chain's inverse as an arm's and gives each solution's actives (the
//! legs' lengths). A planar 3-RPR and a general 6-6 Gough-Stewart platform, each declared on
//! a virtual chain of its platform's pose.

use dh_runtime::nalgebra::Matrix4;
use dh_runtime::{InverseBranch, InverseOptions};

// a planar 3-RPR (Gosselin and Angeles) on a virtual chain of its platform's pose, from
// `generated/models/planar_3rpr.dh`
use generated::planar_3rpr::{Planar3Rpr, Planar3RprParams};

dh_macro::dh_chain! {
    // a general 6-6 Gough-Stewart platform: the platform's position (three prismatic joints
    // along the base's axes) and orientation (three revolute joints, a spherical wrist), six
    // legs between anchors in no special position
    chain Stewart66 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { h = 1 }
        joints { prismatic x, y, z; revolute r1, r2, r3; }
        base: roty(pi/2);
        table {
            0,         x, 0, -pi/2;
            pi/2,      y, 0, -pi/2;
            0,         z, 0, 0;
            r1,        0, 0, -pi/2;
            r2 + pi/2, 0, 0, pi/2;
            r3,        0, 0, 0;
        }
        points {
            A1 in base = [1.0, 0.1, 0];
            A2 in base = [0.4, 0.9, 0.05];
            A3 in base = [-0.6, 0.8, 0];
            A4 in base = [-0.9, -0.2, -0.04];
            A5 in base = [-0.3, -1.0, 0];
            A6 in base = [0.6, -0.7, 0.02];
            B1 in end = [0.5, 0.2, 0];
            B2 in end = [-0.1, 0.55, 0.03];
            B3 in end = [-0.45, 0.3, 0];
            B4 in end = [-0.4, -0.35, -0.02];
            B5 in end = [0.05, -0.6, 0];
            B6 in end = [0.45, -0.25, 0.01];
        }
        legs {
            L1 = B1 - A1; L2 = B2 - A2; L3 = B3 - A3;
            L4 = B4 - A4; L5 = B5 - A5; L6 = B6 - A6;
        }
        active { L1, L2, L3, L4, L5, L6 }
        solve inverse;
    }
}

/// A small deterministic generator of uniform numbers in `[lo, hi)`.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_3rpr_inverse_gives_the_pose_s_joints_and_leg_lengths() {
    let p = Planar3RprParams::default();
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut found = 0;
    for _ in 0..1000 {
        let q = [
            rng.uniform(2.0, 8.0),
            rng.uniform(2.0, 8.0),
            rng.uniform(-3.0, 3.0),
        ];
        let t: Matrix4<f64> = Planar3Rpr::transform(&q, &p);
        let want = Planar3Rpr::actives(&q, &p);
        let sols = Planar3Rpr::inverse(&t, &p);
        let mut hit = false;
        for s in sols.solutions() {
            // every solution reproduces the pose and has the legs of its joints
            assert!(
                max_gap(
                    Planar3Rpr::transform(&s.joints, &p).as_slice(),
                    t.as_slice()
                ) < 1e-9
            );
            assert_eq!(s.active, Planar3Rpr::actives(&s.joints, &p));
            hit |= max_gap(&s.active, &want) < 1e-9 && max_gap(&s.joints[..2], &q[..2]) < 1e-9;
        }
        found += usize::from(hit);
    }
    assert_eq!(found, 1000);
    assert_eq!(Planar3Rpr::ACTIVE, ["r1", "r2", "r3"]);
}

#[test]
fn the_stewart_inverse_is_the_leg_lengths_of_the_pose() {
    let p = Stewart66Params::default();
    let mut rng = Rng(0x0fed_cba9_8765_4321);
    let mut found = 0;
    for _ in 0..1000 {
        let q = [
            rng.uniform(-0.2, 0.2),
            rng.uniform(-0.2, 0.2),
            rng.uniform(0.8, 1.2),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
        ];
        let t = Stewart66::transform(&q, &p);
        let want = Stewart66::actives(&q, &p);
        let sols = Stewart66::inverse(&t, &p);
        let mut hit = false;
        for s in sols.solutions() {
            assert!(max_gap(Stewart66::transform(&s.joints, &p).as_slice(), t.as_slice()) < 1e-9);
            // the legs' lengths depend on the pose alone: every solution has the same
            assert!(
                max_gap(&s.active, &want) < 1e-9,
                "{:?} against {want:?}",
                s.active
            );
            hit |= max_gap(&s.joints, &q) < 1e-9;
        }
        found += usize::from(hit);
    }
    assert_eq!(found, 1000);
}

#[test]
fn the_actives_limits_are_the_mechanism_s() {
    let p = Stewart66Params::default();
    let q = [0.05, -0.1, 1.0, 0.2, -0.1, 0.3];
    let t = Stewart66::transform(&q, &p);
    let legs = Stewart66::actives(&q, &p);
    let mut limits = [(0.0, 10.0); 6];
    limits[2] = (0.0, legs[2] - 0.01); // leg L3 too short for this pose
    let options = InverseOptions {
        limits: Some(limits),
        ..InverseOptions::default()
    };
    let sols = Stewart66::inverse_with(&t, &p, &options);
    assert!(sols.solutions().next().is_none());
    assert!(sols
        .iter()
        .all(|b| matches!(b, InverseBranch::OutOfRange { active: "L3", .. })));
    let mut bent = t;
    bent[(0, 1)] += 0.1;
    assert!(Stewart66::inverse(&bent, &p)
        .iter()
        .all(|b| matches!(b, InverseBranch::NotRigid(_))));
    // the platform's singularity factors are derived: det J_p factored
    assert!(!Stewart66::SINGULARITY_TEXT.is_empty());
}
