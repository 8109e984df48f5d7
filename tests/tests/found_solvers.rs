//! The article's manipulator declared with bare `solve forward; solve inverse;`: the forward
//! steps found by the algebra (Section 3 without its step list: 16 branches) and the inverse
//! found on its chain as an arm's, against the declared solvers of `generated/models/hybrid.dh`
//! on the same parameters, and round trips on other dimensions that no file here describes.

use dh_runtime::nalgebra::Matrix4;
use generated::hybrid::{Hybrid, HybridParams};
use tests::round_trip::Rng;

dh_macro::dh_chain! {
    chain HybridFound {
        convention: distal;
        columns: b, theta, a, alpha;
        parameters { L1 = 60, b2 = 40*sqrt(3), b3x = 20*sqrt(3), b3z = 60, h1 = 40, h2 = 30 }
        joints { revolute theta1, theta2, theta3, theta4, theta5; prismatic L4; }
        table {
            0,  theta1, 0, -pi/2;
            L1, theta2, 0, -pi/2;
            0,  theta3, 0, 0;
            frame F4l;
            fixed: roty(-pi/3);
            frame F4u;
            0, theta4,  0,  pi/2;
            0, theta5,  L4, 0;
            0, -theta5, 0,  -pi/2;
            0, -theta4, 0,  0;
        }
        points {
            B2 in base = [b2, 0, 0];                       // Eq. 4
            B3 in base = [b3x, 0, b3z];                    // Eq. 5
            M2 in F4l = [0, 0, sqrt(3)*h1];                // Eq. 6
            M3 in F4l = [3*h1/2, 0, sqrt(3)*h1/2];         // Eq. 7
            M2u in F4u = [3*h1/2, 0, sqrt(3)*h1/2];        // Eq. 21 (M2 seen from frame 4_u)
            M3u in F4u = [3*h1/2, 0, -sqrt(3)*h1/2];       // Eq. 22
            H2 in end = [3*h2/2, 0, sqrt(3)*h2/2];         // Eq. 23
            H3 in end = [3*h2/2, 0, -sqrt(3)*h2/2];        // Eq. 24
        }
        legs {
            L2 = M2 - B2;      // Eq. 10
            L3 = M3 - B3;      // Eq. 11
            L5 = H2 - M2u;     // Eq. 27
            L6 = H3 - M3u;     // Eq. 28
        }
        active { theta2, L2, L3, L4, L5, L6 }
        solve forward;
        solve inverse;
        tool_point end_effector: [h2, 0, 0];
    }
}

/// The largest joint difference, angles on the circle (the last joint is a length).
fn gap(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (0..6).fold(0.0f64, |m, k| {
        m.max(if k == 5 {
            (a[k] - b[k]).abs()
        } else {
            tests::angle_diff(a[k], b[k])
        })
    })
}

fn sample(r: &mut Rng) -> [f64; 6] {
    [
        r.range(-0.4, 0.4),
        r.range(0.6, 1.6),
        r.range(-0.4, 0.4),
        r.range(-0.4, 0.4),
        r.range(-0.4, 0.4),
        r.range(40.0, 80.0),
    ]
}

#[test]
fn the_forward_steps_are_found_with_the_article_s_sixteen_branches() {
    assert_eq!(
        HybridFound::FORWARD_SOURCES,
        [
            "theta1 from L2",
            "theta3 from L3",
            "theta5 from L6 - L5",
            "theta4 from L5"
        ]
    );
    let p = HybridParams::default();
    let pf = HybridFoundParams::default();
    let mut rng = Rng(0xf0_0001);
    for k in 0..1000 {
        let q = sample(&mut rng);
        let active = Hybrid::actives(&q, &p);
        let declared: Vec<[f64; 6]> = Hybrid::forward(&active, &p)
            .solutions()
            .map(|(_, s)| *s)
            .collect();
        let found: Vec<[f64; 6]> = HybridFound::forward(&active, &pf)
            .solutions()
            .map(|(_, s)| *s)
            .collect();
        assert_eq!(HybridFound::forward(&active, &pf).branches().len(), 16);
        // the same modes, as sets
        for s in &found {
            assert!(
                declared.iter().any(|d| gap(d, s) < 1e-9),
                "sample {k}: {s:?} not declared's"
            );
        }
        for d in &declared {
            assert!(
                found.iter().any(|s| gap(d, s) < 1e-9),
                "sample {k}: {d:?} not found"
            );
        }
        assert!(
            found.iter().any(|s| gap(s, &q) < 1e-9),
            "sample {k}: the start is missing"
        );
    }
}

#[test]
fn the_found_inverse_has_every_solution_of_the_declared_one() {
    let p = HybridParams::default();
    let pf = HybridFoundParams::default();
    let mut rng = Rng(0xf0_0002);
    for k in 0..1000 {
        let q = sample(&mut rng);
        let t: Matrix4<f64> = Hybrid::transform(&q, &p);
        let declared: Vec<[f64; 6]> = Hybrid::inverse(&t, &p)
            .solutions()
            .map(|s| s.joints)
            .collect();
        let found: Vec<[f64; 6]> = HybridFound::inverse(&t, &pf)
            .solutions()
            .map(|s| s.joints)
            .collect();
        for d in &declared {
            assert!(
                found.iter().any(|s| gap(d, s) < 1e-9),
                "sample {k}: {d:?} not found in {found:?}"
            );
        }
        for s in &found {
            assert!((HybridFound::transform(s, &pf) - t).abs().max() < 1e-9 * 100.0);
        }
        assert!(
            found.iter().any(|s| gap(s, &q) < 1e-9),
            "sample {k}: the start is missing"
        );
    }
}

#[test]
fn a_variant_round_trips_through_its_found_solvers() {
    // other dimensions than the article's: a manipulator no file here describes
    let p = HybridFoundParams {
        L1: 55.0,
        b2: 70.0,
        b3x: 30.0,
        b3z: 58.0,
        h1: 37.0,
        h2: 26.0,
    };
    let mut rng = Rng(0xf0_0003);
    let (mut tried, mut missed) = (0, 0);
    for k in 0..1000 {
        let q = sample(&mut rng);
        let active = HybridFound::actives(&q, &p);
        let modes = HybridFound::forward(&active, &p);
        let mut hit = false;
        for (_, s) in modes.solutions() {
            // every mode closes the legs to 1e-12, and its pose comes back through the inverse
            let back = HybridFound::actives(s, &p);
            assert!(
                back.iter()
                    .zip(&active)
                    .all(|(b, a)| (b - a).abs() <= 1e-12 * (1.0 + a.abs()) * 10.0),
                "sample {k}: {s:?} does not close"
            );
            let t = HybridFound::transform(s, &p);
            let inv = HybridFound::inverse(&t, &p);
            assert!(
                inv.solutions().any(|i| gap(&i.joints, s) < 1e-8),
                "sample {k}: mode {s:?} not through the inverse"
            );
            hit |= gap(s, &q) < 1e-9;
        }
        // the distance from a type A singularity: det J_p relative to its size at the start
        if HybridFound::det_jp(&q, &p).abs() > 1e-6 {
            tried += 1;
            missed += usize::from(!hit);
        }
    }
    eprintln!("{tried} far from a type A singularity, {missed} missed");
    assert!(tried >= 900 && missed <= 1, "{missed} of {tried}");
}
