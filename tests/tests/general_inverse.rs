//! The inverse of six-revolute arms that no closed form decouples: every real solution from
//! the elimination to one polynomial of degree 16.
#![forbid(unsafe_code)]

use dh_runtime::InverseBranch;
use generated::general_6r::{General6r, General6rParams};
use std::f64::consts::PI;
use tests::arm_round_trip::{arm_round_trip, ArmRun};
use tests::round_trip::Rng;

dh_macro::dh_chain! {
    // every length and twist a parameter: each sample below is an arm of its own
    chain Twisted {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a1 = 0.12, a2 = 0.41, a3 = 0.07, a4 = 0.05, a5 = 0.06, a6 = 0.03,
                     d1 = 0.33, d2 = 0.09, d3 = 0.05, d4 = 0.38, d5 = 0.04, d6 = 0.08,
                     t1 = 1.2, t2 = 0.3, t3 = -1.1, t4 = 1.3, t5 = -1.4, t6 = 0.2 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, d1, a1, t1;
            q2, d2, a2, t2;
            q3, d3, a3, t3;
            q4, d4, a4, t4;
            q5, d5, a5, t5;
            q6, d6, a6, t6;
        }
        solve inverse;
    }
}

fn angles(r: &mut Rng) -> [f64; 6] {
    std::array::from_fn(|_| r.range(-PI, PI))
}

fn report(name: &str, run: &ArmRun) {
    eprintln!(
        "{name}: {} samples, {} misses (worst {:.1e}); {} at least 1e-6 from a singular set, {} misses; {:.2} solutions per pose",
        run.samples,
        run.misses,
        run.worst,
        run.filtered,
        run.filtered_misses,
        run.solutions as f64 / run.samples as f64
    );
}

#[test]
fn general_6r_round_trip() {
    let run = arm_round_trip::<General6r>(3, 1000, 1.0, angles, &General6rParams::default());
    report("general 6R", &run);
    assert_eq!(General6r::INVERSE_DEGREE, 16);
    let _ = InverseBranch::<6, 6>::Degenerate { unknown: "" };
}

dh_macro::dh_chain! {
    // a PUMA 560 whose wrist axes do not meet (offsets at joint 5)
    chain Skewed {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318, d5 = 0.05, a5 = 0.04 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, 0,  0,  pi/2;
            q2, 0,  a2, 0;
            q3, d3, a3, -pi/2;
            q4, d4, 0,  pi/2;
            q5, d5, a5, -pi/2;
            q6, 0,  0,  0;
        }
        solve inverse;
    }
}

#[test]
fn skewed_wrist_round_trip() {
    let run = arm_round_trip::<Skewed>(7, 1000, 1.0, angles, &SkewedParams::default());
    report("skewed wrist", &run);
}

/// A random arm of the `Twisted` family: lengths in `[0.02, 0.5]`, twists at least 0.1 from
/// every multiple of `pi / 2` (no two axes parallel or at right angles).
fn random_arm(r: &mut Rng) -> TwistedParams {
    let mut twist = || loop {
        let t = r.range(-PI, PI);
        let off = (t / (PI / 2.0)).round() * (PI / 2.0);
        if (t - off).abs() > 0.1 {
            return t;
        }
    };
    let t: [f64; 6] = std::array::from_fn(|_| twist());
    let mut p = TwistedParams {
        t1: t[0],
        t2: t[1],
        t3: t[2],
        t4: t[3],
        t5: t[4],
        t6: t[5],
        ..TwistedParams::default()
    };
    let mut length = || r.range(0.02, 0.5);
    (p.a1, p.a2, p.a3, p.a4, p.a5, p.a6) =
        (length(), length(), length(), length(), length(), length());
    (p.d1, p.d2, p.d3, p.d4, p.d5, p.d6) =
        (length(), length(), length(), length(), length(), length());
    p
}

/// Arms no file describes: 20 random geometries, 100 random configurations each.
#[test]
fn random_arms_round_trip() {
    let mut r = Rng(11);
    let mut total = ArmRun::default();
    for arm in 0..20 {
        let p = random_arm(&mut r);
        let run = arm_round_trip::<Twisted>(100 + arm, 100, 1.0, angles, &p);
        total.samples += run.samples;
        total.misses += run.misses;
        total.filtered += run.filtered;
        total.filtered_misses += run.filtered_misses;
        total.solutions += run.solutions;
        total.worst = total.worst.max(run.worst);
    }
    report("20 random arms", &total);
    assert_eq!(total.filtered_misses, 0);
}

/// Newton's method on the pose from `q`: the configuration it converges to (to 1e-12), if any.
fn newton(
    mut q: [f64; 6],
    t: &dh_runtime::nalgebra::Matrix4<f64>,
    p: &TwistedParams,
) -> Option<[f64; 6]> {
    use dh_runtime::nalgebra::Vector6;
    for _ in 0..60 {
        let f = Twisted::transform(&q, p);
        let r = t.fixed_view::<3, 3>(0, 0) * f.fixed_view::<3, 3>(0, 0).transpose();
        let e = Vector6::new(
            0.5 * (r[(2, 1)] - r[(1, 2)]),
            0.5 * (r[(0, 2)] - r[(2, 0)]),
            0.5 * (r[(1, 0)] - r[(0, 1)]),
            t[(0, 3)] - f[(0, 3)],
            t[(1, 3)] - f[(1, 3)],
            t[(2, 3)] - f[(2, 3)],
        );
        if (f - t).abs().max() < 1e-12 {
            return Some(q.map(|x| (x + PI).rem_euclid(2.0 * PI) - PI));
        }
        let dq = Twisted::jacobian(&q, p).lu().solve(&e)?;
        // a step of at most half a radian keeps the iteration from leaping across the space
        let scale = (0.5 / dq.amax()).min(1.0);
        for k in 0..6 {
            q[k] += scale * dq[k];
        }
    }
    None
}

/// Completeness: Newton's method from 100 random starts per pose reaches no configuration
/// the solver misses, over 10 random arms and 20 poses each; the solver finds at least as
/// many.
#[test]
fn newton_finds_no_solution_the_elimination_misses() {
    let mut r = Rng(23);
    let (mut newton_found, mut solver_found) = (0, 0);
    for _ in 0..10 {
        let p = random_arm(&mut r);
        for _ in 0..20 {
            let q = angles(&mut r);
            let t = Twisted::transform(&q, &p);
            let ik = Twisted::inverse(&t, &p);
            let solutions: Vec<[f64; 6]> = ik.solutions().map(|s| s.joints).collect();
            let mut distinct: Vec<[f64; 6]> = Vec::new();
            for _ in 0..100 {
                if let Some(found) = newton(angles(&mut r), &t, &p) {
                    let same = |a: &[f64; 6]| {
                        tests::arm_round_trip::distance(&Twisted::REVOLUTE, a, &found) < 1e-6
                    };
                    if !distinct.iter().any(same) {
                        assert!(
                            solutions.iter().any(same),
                            "Newton found {found:?}, the solver {solutions:?} ({:?})",
                            ik.as_ref()
                        );
                        distinct.push(found);
                    }
                }
            }
            newton_found += distinct.len();
            solver_found += solutions.len();
        }
    }
    eprintln!("200 poses: Newton reached {newton_found} distinct solutions, the elimination found {solver_found}");
    assert!(newton_found <= solver_found);
}

/// An offset wrist in the manner of the FANUC CRX (2 and 3 parallel, 4 and 5 offset): the
/// elimination's determinant vanishes identically in each of its six readings, which the
/// build step finds and says, rather than emitting a solver that finds nothing.
#[test]
fn an_offset_wrist_is_refused_with_the_reason() {
    let src = "chain OffsetWrist {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2 = 0.54, a4 = 0.15, d4 = 0.54, d6 = 0.16 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, 0,  0,  pi/2;
            q2, 0,  a2, 0;
            q3, 0,  0,  pi/2;
            q4, d4, a4, -pi/2;
            q5, 0,  0,  pi/2;
            q6, d6, 0,  0;
        }
        solve inverse;
    }";
    let err = codegen::expand_declaration(src).unwrap_err();
    assert!(
        err.message.contains("does not decouple") && err.message.contains("vanishes identically"),
        "{}",
        err.message
    );
}

/// Near a singular set of the general arm (a sign change of `det J` along a line in joint
/// space, ten lines), at distances 1e-2 to 1e-8: no NaN in any branch, every solution
/// reproducing the pose, and the start found to the accuracy printed (asserted: to 1e-6 at
/// 1e-3 and beyond).
#[test]
fn near_a_singular_set() {
    let p = General6rParams::default();
    let mut r = Rng(41);
    let mut worst = [0.0f64; 7];
    let mut crossings = 0;
    while crossings < 10 {
        let q0 = angles(&mut r);
        let v: [f64; 6] = std::array::from_fn(|_| r.range(-1.0, 1.0));
        let at = |s: f64| -> [f64; 6] { std::array::from_fn(|k| q0[k] + s * v[k]) };
        let det = |s: f64| General6r::det_factors(&at(s), &p).iter().product::<f64>();
        let Some(s) = tests::round_trip::sign_change(det, 0.0, 0.05, 20) else {
            continue;
        };
        crossings += 1;
        for (k, d) in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
            .into_iter()
            .enumerate()
        {
            let q = at(s - d);
            let t = General6r::transform(&q, &p);
            let ik = General6r::inverse(&t, &p);
            let mut nearest = f64::INFINITY;
            for b in ik.iter() {
                match b {
                    InverseBranch::Solved(s) => {
                        assert!(s.joints.iter().all(|x| x.is_finite()), "{b:?}");
                        let e = (General6r::transform(&s.joints, &p) - t).abs().max();
                        assert!(e <= 1e-9 * (1.0 + t.fixed_view::<3, 1>(0, 3).amax()), "{e}");
                        nearest = nearest.min(tests::arm_round_trip::distance(
                            &General6r::REVOLUTE,
                            &s.joints,
                            &q,
                        ));
                    }
                    InverseBranch::Infeasible { distance, .. } => assert!(!distance.is_nan()),
                    InverseBranch::Degenerate { .. } => {}
                    other => panic!("{other:?}"),
                }
            }
            worst[k] = worst[k].max(nearest);
        }
    }
    let shown: Vec<String> = worst.iter().map(|w| format!("{w:.1e}")).collect();
    eprintln!(
        "near a singular set, distance 1e-2 .. 1e-8: start found to {}",
        shown.join(", ")
    );
    assert!(worst[..2].iter().all(|w| *w < 1e-6), "{worst:?}");
}

/// A matrix that is no rigid transform is not rigid on every branch; a pose out of reach has
/// no solution, every branch infeasible; NaN is not rigid. No panic anywhere.
#[test]
fn bad_poses_get_typed_branches() {
    let p = General6rParams::default();
    let mut t = General6r::transform(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], &p);
    t[(0, 0)] += 0.1;
    let ik = General6r::inverse(&t, &p);
    assert!(ik.iter().all(|b| matches!(b, InverseBranch::NotRigid(_))));
    let mut far = General6r::transform(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], &p);
    far[(0, 3)] = 100.0;
    let ik = General6r::inverse(&far, &p);
    assert_eq!(ik.solutions().count(), 0);
    assert!(ik
        .iter()
        .all(|b| matches!(b, InverseBranch::Infeasible { distance, .. } if !distance.is_nan())));
    // lengths past any arm's reach, and near overflow
    for x in [1e150, 1e300, f64::MAX] {
        let mut huge = far;
        huge[(2, 3)] = x;
        let ik = General6r::inverse(&huge, &p);
        assert_eq!(ik.solutions().count(), 0);
        assert!(ik.iter().all(|b| match b {
            InverseBranch::Infeasible { distance, .. } => !distance.is_nan(),
            InverseBranch::NotRigid(_) => true,
            _ => false,
        }));
    }
    let mut nan = far;
    nan[(1, 3)] = f64::NAN;
    assert!(General6r::inverse(&nan, &p)
        .iter()
        .all(|b| matches!(b, InverseBranch::NotRigid(_))));
    // the solutions' layout: sixteen branches
    assert_eq!(ik.branches().len(), 16);
}
