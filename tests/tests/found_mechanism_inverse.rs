//! Mechanisms with no declared step whose pose determines their chain's joints: `solve
//! inverse;` finds the chain's inverse as an arm's and gives each solution's actives (the
//! legs' lengths). A planar 3-RPR and a general 6-6 Gough-Stewart platform, each declared on
//! a virtual chain of its platform's pose.

use dh_runtime::nalgebra::Matrix4;
use dh_runtime::{InverseBranch, InverseOptions};

dh_macro::dh_chain! {
    // a planar 3-RPR (Gosselin and Angeles): the platform's pose as x, y (prismatic, along the
    // base's x and y) and its turn phi about z; three legs of actuated length from base
    // anchors to platform anchors
    chain Planar3Rpr {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2x = 10, a3x = 4, a3y = 9, b2x = 5, b3x = 2, b3y = 4 }
        joints { prismatic x, y; revolute phi; }
        base: roty(pi/2);
        table {
            0,    x, 0, -pi/2;
            pi/2, y, 0, -pi/2;
            phi,  0, 0, 0;
        }
        points {
            A1 in base = [0, 0, 0];
            A2 in base = [a2x, 0, 0];
            A3 in base = [a3x, a3y, 0];
            B1 in end = [0, 0, 0];
            B2 in end = [b2x, 0, 0];
            B3 in end = [b3x, b3y, 0];
        }
        legs { r1 = B1 - A1; r2 = B2 - A2; r3 = B3 - A3; }
        active { r1, r2, r3 }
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
