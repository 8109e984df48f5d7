//! A serial chain with a declared inverse solution (no legs: its actives are its joints) gets
//! the same generic inverse as a mechanism.
#![forbid(unsafe_code)]

use dh_macro::dh_chain;

dh_chain! {
    chain Wrist3 {
        convention: distal;
        columns: b, theta, a, alpha;
        parameters { L1 = 60 }
        joints { revolute theta1, theta2, theta3; }
        table {
            0,  theta1, 0, -pi/2;
            L1, theta2, 0, -pi/2;
            0,  theta3, 0, 0;
        }
        solve inverse {
            theta2, theta3 from orientation;
            theta1 from orientation;
        }
    }
}

#[test]
fn a_serial_chain_with_a_declared_inverse_solves_itself() {
    let p = Wrist3Params::default();
    let q = [0.3, 1.1, -0.4];
    let t = Wrist3::transform(&q, &p);
    let sols = Wrist3::inverse(&t, &p);
    let found: Vec<_> = sols.iter().filter_map(|b| b.solved()).collect();
    assert!(
        found
            .iter()
            .any(|s| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)),
        "{sols:?}"
    );
    // every solution reproduces the pose (the position is checked: the steps read the rotation)
    for s in found {
        assert!((Wrist3::transform(s, &p) - t).abs().max() < 1e-9);
    }
}
