//! The user crate's mechanisms round-trip through their generated solvers with no code beyond
//! the declarations: forward, inverse, actives and `solved()`.
#![forbid(unsafe_code)]

use dh_example::{Slider, SliderParams, Wrist, WristParams};
use dh_runtime::{ForwardKinematics, InverseKinematics};

fn close<const J: usize>(a: &[f64; J], b: &[f64; J]) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).rem_euclid(2.0 * std::f64::consts::PI);
        d.min(2.0 * std::f64::consts::PI - d) < 1e-8 || (x - y).abs() < 1e-8 * (1.0 + x.abs())
    })
}

/// FK, IK and FK again at each configuration, through the traits only.
fn round_trip<M, const J: usize, const A: usize>(p: &M::Params, qs: &[[f64; J]])
where
    M: ForwardKinematics<J, A> + InverseKinematics<J, A>,
{
    for q in qs {
        let active = M::actives(q, p);
        let fk = M::forward(&active, p);
        assert!(
            fk.as_ref()
                .iter()
                .filter_map(|b| b.solved())
                .any(|s| close(s, q)),
            "FK {q:?}"
        );
        let pose = M::transform(q, p);
        let ik = M::inverse(&pose, p);
        let back: Vec<_> = ik.as_ref().iter().filter_map(|b| b.solved()).collect();
        assert!(back.iter().any(|s| close(s, q)), "IK {q:?}");
        for s in back {
            let again = M::forward(&M::actives(s, p), p);
            assert!(again
                .as_ref()
                .iter()
                .filter_map(|b| b.solved())
                .any(|x| close(x, s)));
        }
    }
}

#[test]
fn wrist_from_the_build_step() {
    let qs: Vec<[f64; 3]> = (0..200)
        .map(|k| {
            let t = k as f64;
            [
                (0.37 * t).sin() * 3.0,
                0.3 + 2.5 * (0.5 + 0.5 * (0.11 * t).cos()),
                (0.23 * t).cos() * 3.0,
            ]
        })
        .collect();
    round_trip::<Wrist, 3, 3>(&WristParams::default(), &qs);
}

#[test]
fn slider_from_the_macro() {
    let qs: Vec<[f64; 3]> = (0..200)
        .map(|k| {
            let t = k as f64;
            [
                0.3 + 2.5 * (0.5 + 0.5 * (0.13 * t).sin()),
                (0.29 * t).cos() * 1.3,
                20.0 + (0.7 * t).sin() * 10.0,
            ]
        })
        .collect();
    round_trip::<Slider, 3, 3>(&SliderParams::default(), &qs);
    assert_eq!(Slider::TASK, ["vx", "vy", "vz"]);
}

#[test]
fn the_example_program_runs() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dh-example"))
        .output()
        .expect("the example binary runs");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("wrist actives") && text.contains("forward solutions"),
        "{text}"
    );
    assert!(!text.contains("Degenerate"), "{text}");
}
