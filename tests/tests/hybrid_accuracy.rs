//! The article's manipulator's solvers without filtering: over 100,000 random designs and
//! configurations anywhere in the joint ranges, every forward and inverse solution gives back
//! its actives to 1e-12, the inverse finds every start, and the forward solution finds every
//! start the actives determine to 1e-9 (each miss is within what rounding of the actives
//! allows there). Then the cases that were wrong before: a tangent rounded past itself, a
//! double root's angle against its own sine and cosine, an equation `c = 0` with `c != 0`,
//! overflow, and `theta4` near `c5 = 0`.
#![forbid(unsafe_code)]

use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, PI};
use tests::accuracy::{closure, joint_error, rounding_bound, sample, unfiltered};
use tests::round_trip::Rng;

/// The forward error: the distance of `q` to the nearest solution.
fn nearest(fk: &dh_runtime::ForwardSolutions<6, 16>, q: &[f64; 6]) -> f64 {
    fk.solutions()
        .map(|(_, x)| joint_error(x, q))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn unfiltered_fk_and_ik_on_100000_samples() {
    let m = unfiltered(0xACC0_2026, 100_000);
    println!("{m:#?}");
    assert!(m.fk_worst_closure <= 1e-12, "{m:?}");
    assert!(m.ik_worst_closure <= 1e-12, "{m:?}");
    assert_eq!(m.ik_misses, 0, "{m:?}");
    // every forward miss is where rounding of the actives alone moves the joints by more
    // than 1e-9 (near c5 = 0, where det J_p vanishes as c5^2), none where it cannot
    assert_eq!(m.fk_unexplained, 0, "{m:?}");
    assert_eq!(m.well_posed_misses, 0, "{m:?}");
    assert!(m.well_posed >= 99_000, "{m:?}");
    assert!(m.fk_misses <= 100, "{m:?}");
}

/// At `s4 = 0` the `theta4` step is a tangent (a double root at 0) that rounding puts on
/// either side: the branch is kept when its joints give the actives back.
#[test]
fn a_tangent_rounded_past_itself_is_solved() {
    let mut rng = Rng(7);
    for s in 0..4000 {
        let (p, mut q) = sample(&mut rng);
        q[3] = 0.0;
        q[4] = q[4].clamp(-1.4, 1.4);
        let active = Hybrid::actives(&q, &p);
        let fk = Hybrid::forward(&active, &p);
        let best = nearest(&fk, &q);
        // a double root is determined to about sqrt(eps) times the scale
        assert!(best <= 1e-5, "sample {s}: {q:?} {p:?}: {best:e} {fk:?}");
        for (_, x) in fk.solutions() {
            assert!(closure(x, &active, &p) <= 1e-12, "sample {s}");
        }
    }
}

/// Past the tangent by more than rounding, the slack does not invent a solution: the branch
/// is infeasible at the tangent step.
#[test]
fn a_tangent_slack_does_not_invent_solutions() {
    let p = HybridParams::default();
    // the theta5 tangent (c5 = 0) of Eq. 69's lower actives with L4 = 60, L5 = 59
    for l6 in [74.5617929578, 74.56179296, 74.5618, 75.0] {
        let fk = Hybrid::forward(&[FRAC_PI_3, 49.0, 81.0, 60.0, 59.0, l6], &p);
        for (_, x) in fk.solutions() {
            assert!(
                closure(x, &[FRAC_PI_3, 49.0, 81.0, 60.0, 59.0, l6], &p) <= 1e-12,
                "L6 = {l6}: {x:?}"
            );
        }
    }
}

/// Where the roots of a step meet (Eq. 76, type A case 1), each returned angle is the one
/// its sine and cosine give, so the joints close the legs as the solver's own values do.
#[test]
fn double_roots_close_their_legs() {
    let p = HybridParams::default();
    for t2 in [0.3, 0.9, FRAC_PI_3, 1.4, 2.2] {
        let t1 = (p.L1 / (3f64.sqrt() * p.h1 * f64::sin(t2))).atan();
        for t3 in [-2.0, -0.5, 0.4, 1.7] {
            let q = [t1, t2, t3, 0.9, 0.5, 55.0];
            let active = Hybrid::actives(&q, &p);
            let fk = Hybrid::forward(&active, &p);
            assert!(fk.solutions().count() > 0, "{q:?}");
            for (_, x) in fk.solutions() {
                assert!(closure(x, &active, &p) <= 1e-12, "{q:?}: {x:?}");
            }
        }
    }
}

/// `0 cos x + 0 sin x + c = 0` with `c` far from zero has no root: infeasible, not a free
/// unknown. This is Eq. 69 with the `theta5` step exactly tangent (`c5 = 0` exactly), where
/// the `theta4` step's `a`, `b` vanish and its `c` is about -1240.
#[test]
fn a_false_equation_is_infeasible_not_degenerate() {
    let p = HybridParams::default();
    let fk = Hybrid::forward(&[FRAC_PI_3, 49.0, 81.0, 60.0, 59.0, 74.5617929578055], &p);
    for b in fk {
        assert!(
            matches!(b, ForwardBranch::Infeasible { .. }),
            "{b:?} (no assembly exists here)"
        );
    }
}

/// Actives whose squares overflow (`L2 = 1e160`) or that are not numbers are reported as
/// such, never as singular or degenerate, and huge but finite coefficients keep their roots.
#[test]
fn overflow_is_reported_as_not_finite() {
    let p = HybridParams::default();
    for bad in [1e160, f64::INFINITY, f64::NAN] {
        let fk = Hybrid::forward(&[1.0, bad, 81.0, 60.0, 59.0, 70.0], &p);
        for b in fk {
            assert!(matches!(b, ForwardBranch::NotFinite { .. }), "{bad}: {b:?}");
        }
    }
    for scale in [1e-200, 1e-160, 1e160, 1e200] {
        let roots = dh_runtime::trig_roots(2.0 * scale, scale, -scale);
        assert_eq!(roots, dh_runtime::trig_roots(2.0, 1.0, -1.0), "{scale}");
    }
    assert_eq!(
        dh_runtime::trig_roots(0.0, 0.0, 1e-300),
        dh_runtime::TrigRoots::Degenerate
    );
    assert_eq!(
        dh_runtime::trig_roots(1e-300, 0.0, 1.0),
        dh_runtime::TrigRoots::Infeasible
    );
}

/// Near `c5 = 0` the actives fix `theta4` and `theta5` only as well as `det J_p` (which
/// vanishes as `c5^2`) allows: the forward error grows as `1/c5^2` (about `1e-14 / c5^2`
/// rad: 1e-8 at `c5 = 1e-3`), within four times the first-order rounding bound down to `c5`
/// of 1e-4 and within `2e-14 / c5^2` closer, where the first order no longer holds; the legs
/// close to 1e-12 throughout.
#[test]
fn theta4_near_c5_zero_is_as_accurate_as_rounding_allows() {
    let p = HybridParams::default();
    let mut rng = Rng(11);
    for distance in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let c5 = distance * rng.range(0.5, 1.0);
            let q = [
                rng.range(-PI, PI),
                rng.range(0.3, 2.8),
                rng.range(-PI, PI),
                rng.range(0.3, 2.8),
                FRAC_PI_2 - c5,
                rng.range(30.0, 100.0),
            ];
            let active = Hybrid::actives(&q, &p);
            let fk = Hybrid::forward(&active, &p);
            let best = nearest(&fk, &q);
            let allowed = if distance >= 1e-4 {
                4.0 * rounding_bound(&q, &p).max(1e-15)
            } else {
                2e-14 / (c5 * c5)
            };
            assert!(best <= allowed, "c5 {c5:e}: {q:?}: {best:e} > {allowed:e}");
            for (_, x) in fk.solutions() {
                assert!(closure(x, &active, &p) <= 1e-12, "{q:?}");
            }
            worst = worst.max(best);
        }
        println!("c5 about {distance:e}: worst forward error {worst:.2e}");
    }
}

/// At `c5 = 0` the pose fixes the six actives and every joint but `theta4` (the upper
/// mechanism's azimuth at its pole): the inverse reports them, with `theta4` free.
#[test]
fn ik_at_c5_zero_reports_the_actives_with_theta4_free() {
    let p = HybridParams::default();
    for q in [
        [0.4, 1.1, -0.6, 0.9, FRAC_PI_2, 55.0],
        [-1.2, 2.0, 0.7, -2.1, -FRAC_PI_2, 80.0],
        [2.5, -0.8, 1.9, 0.3, FRAC_PI_2, 35.0],
    ] {
        let t = Hybrid::transform(&q, &p);
        let active = Hybrid::actives(&q, &p);
        let ik = Hybrid::inverse(&t, &p);
        let coupled: Vec<_> = ik.coupled().collect();
        assert!(!coupled.is_empty(), "{q:?}: {:?}", ik.as_ref());
        let start = coupled.iter().find(|c| {
            (0..6)
                .all(|k| (c.solution.active[k] - active[k]).abs() <= 1e-9 * (1.0 + active[k].abs()))
        });
        let start =
            start.unwrap_or_else(|| panic!("{q:?}: the start's actives are not among {coupled:?}"));
        assert_eq!(start.free, "theta4");
        // theta4 alone moves with itself; the free value reproduces the pose
        assert_eq!(start.moves, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0], "{q:?}");
        // every branch, coupled or not (the mirrored lower assembly is not at the pole),
        // reproduces the pose and closes its legs
        for s in ik.solutions() {
            let back = Hybrid::transform(&s.joints, &p);
            assert!(
                (back - t).abs().max() <= 1e-9 * (1.0 + t.abs().max()),
                "{q:?}"
            );
            assert!(closure(&s.joints, &s.active, &p) <= 1e-12);
        }
    }
}
