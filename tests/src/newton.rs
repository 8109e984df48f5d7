//! A Newton-Raphson inverse of any generated chain: the iterative baseline the closed forms
//! are measured against (one solution, from a start near it).

use dh_runtime::nalgebra::{Matrix4, Vector3, Vector6};
use dh_runtime::Chain;

/// Iterates `J dq = e` (the twist error of the end frame) from `start` until the pose error
/// is below `1e-12` or 50 steps; the joints reached and the steps taken.
pub fn newton<M: Chain<6>>(t: &Matrix4<f64>, start: [f64; 6], p: &M::Params) -> ([f64; 6], usize) {
    let mut q = start;
    for step in 0..50 {
        let c = M::transform(&q, p);
        let mut w = Vector3::zeros();
        for k in 0..3 {
            let a = Vector3::new(c[(0, k)], c[(1, k)], c[(2, k)]);
            let b = Vector3::new(t[(0, k)], t[(1, k)], t[(2, k)]);
            w += a.cross(&b) * 0.5;
        }
        let v = Vector3::new(
            t[(0, 3)] - c[(0, 3)],
            t[(1, 3)] - c[(1, 3)],
            t[(2, 3)] - c[(2, 3)],
        );
        let e = Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z);
        if e.amax() < 1e-12 {
            return (q, step);
        }
        let Some(dq) = M::jacobian(&q, p).lu().solve(&e) else {
            return (q, step);
        };
        for k in 0..6 {
            q[k] += dq[k];
        }
    }
    (q, 50)
}
