//! Forward kinematics by tracking (`forward_near`): a path followed in each assembly mode,
//! quadratic convergence, the stop at a type A singularity, and every result closing the
//! legs.

use article::designs::EQ69_ACTIVE as EQ_69;
use dh_runtime::{ForwardBranch, NearError, NearOptions};
use generated::hybrid::{Hybrid, HybridParams};
use generated::upper::{UpperMechanism, UpperMechanismParams};

fn gap(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn closes(q: &[f64; 6], target: &[f64; 6], p: &HybridParams) -> f64 {
    let a = Hybrid::actives(q, p);
    a.iter()
        .zip(target)
        .map(|(x, t)| (x - t).abs() / (1.0 + t.abs()))
        .fold(0.0, f64::max)
}

/// Each of the worked example's 16 modes followed along a path of 200 samples (the actives
/// moving by up to 0.6 cm and 0.02 rad): every sample converges in a few iterations, closes
/// the legs to 1e-12 and is the closed form's solution of the same branch.
#[test]
fn a_path_is_followed_in_every_assembly_mode() {
    let p = HybridParams::default();
    let start = Hybrid::forward(&EQ_69, &p);
    let mut worst_iterations = 0;
    for k in 0..16 {
        let ForwardBranch::Solved(mut q) = start.branches()[k] else {
            panic!("branch {k}")
        };
        for step in 1..=200 {
            let t = step as f64 / 200.0;
            let mut a = EQ_69;
            a[0] += 0.02 * t;
            a[1] += 0.6 * t;
            a[4] -= 0.4 * t;
            let near = Hybrid::forward_near(&a, &q, &p).expect("converges");
            worst_iterations = worst_iterations.max(near.iterations);
            assert!(closes(&near.joints, &a, &p) < 1e-12);
            let ForwardBranch::Solved(want) = Hybrid::forward(&a, &p).branches()[k] else {
                panic!("branch {k} at sample {step}")
            };
            assert!(
                gap(&near.joints, &want) < 1e-9,
                "branch {k} sample {step}: {:?} against {:?}",
                near.joints,
                want
            );
            q = near.joints;
        }
    }
    assert!(worst_iterations <= 4, "{worst_iterations} iterations");
}

/// The residual after two iterations is of the order of the square of the residual after
/// one (Newton's quadratic convergence), and a small step converges in at most three.
#[test]
fn convergence_is_quadratic() {
    let p = HybridParams::default();
    let ForwardBranch::Solved(q) = Hybrid::forward(&EQ_69, &p).branches()[0] else {
        panic!()
    };
    let mut a = EQ_69;
    a[2] += 0.5;
    a[5] -= 0.5;
    let residual_after = |n: usize| -> f64 {
        let options = NearOptions {
            max_iterations: n,
            ..NearOptions::default()
        };
        match Hybrid::forward_near_with(&a, &q, &p, &options) {
            Err(NearError::MaxIterations { residual }) => residual,
            Ok(s) => s.residual,
            Err(e) => panic!("{e}"),
        }
    };
    let (r1, r2) = (residual_after(1), residual_after(2));
    assert!(r1 < 1e-3 && r2 <= 10.0 * r1 * r1, "{r1:e} then {r2:e}");
    let mut b = EQ_69;
    b[1] += 1e-3;
    let s = Hybrid::forward_near(&b, &q, &p).unwrap();
    assert!(s.iterations <= 3 && s.residual <= 1e-12, "{s:?}");
}

/// At `s_4 = 0` (a type A factor) `J_p` is singular: tracking stops there and says so, and a
/// non-finite target is refused.
#[test]
fn a_type_a_singularity_stops_the_tracking() {
    let p = HybridParams::default();
    assert_eq!(Hybrid::SINGULARITY_TEXT[6], "s_4");
    assert_eq!(Hybrid::SINGULARITY_TYPES[6], 'A');
    let ForwardBranch::Solved(mut q) = Hybrid::forward(&EQ_69, &p).branches()[0] else {
        panic!()
    };
    q[3] = 0.0;
    let mut a = Hybrid::actives(&q, &p);
    a[3] += 1e-6;
    match Hybrid::forward_near(&a, &q, &p) {
        Err(NearError::NearSingular {
            iteration: 0,
            ratio,
        }) => assert!(ratio < 1e-10),
        other => panic!("{other:?}"),
    }
    let mut bad = EQ_69;
    bad[1] = f64::NAN;
    assert_eq!(
        Hybrid::forward_near(&bad, &q, &p),
        Err(NearError::NotFinite)
    );
}

/// From 2,000 random guesses anywhere in the joint ranges, each result is a configuration
/// that closes the legs (or an error): never a wrong answer.
#[test]
fn every_result_closes_the_legs() {
    let p = HybridParams::default();
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut ok, mut refused) = (0, 0);
    for _ in 0..2000 {
        let mut guess = [0.0; 6];
        for g in guess.iter_mut().take(5) {
            *g = (next() - 0.5) * 2.0 * std::f64::consts::PI;
        }
        guess[5] = 40.0 + 40.0 * next();
        match Hybrid::forward_near(&EQ_69, &guess, &p) {
            Ok(s) => {
                assert!(closes(&s.joints, &EQ_69, &p) <= 1e-12);
                ok += 1;
            }
            Err(_) => refused += 1,
        }
    }
    assert!(ok > 0 && refused > 0, "{ok} converged, {refused} refused");
}

/// The upper mechanism alone (three joints, three actives) gets the same method.
#[test]
fn the_upper_mechanism_is_tracked_too() {
    let p = UpperMechanismParams::default();
    let q = [0.3, 1.2, 60.0];
    let a = UpperMechanism::actives(&q, &p);
    let mut target = a;
    target[1] += 0.3;
    let s = UpperMechanism::forward_near(&target, &q, &p).unwrap();
    let back = UpperMechanism::actives(&s.joints, &p);
    assert!(back.iter().zip(&target).all(|(x, t)| (x - t).abs() < 1e-10));
}
