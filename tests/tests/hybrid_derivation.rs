//! The article's hybrid manipulator derived from `generated/models/hybrid.dh`: leg
//! constraints, J_p, D, J_s and their determinants, against the appendix and Section 6.
#![forbid(unsafe_code)]

use codegen::cas::{canonical, equal, print, Poly};
use codegen::model::{derive_mechanism, parse_declaration, Mechanism};
use tests::{article_table, entry, parse_fixture};

const MODEL: &str = include_str!("../../generated/models/hybrid.dh");

fn mechanism() -> Mechanism {
    let decl = parse_declaration(MODEL).unwrap();
    derive_mechanism(&decl.chains[0]).unwrap()
}

#[test]
fn jp_equals_appendix_a6() {
    let m = mechanism();
    let t = article_table();
    let a6 = parse_fixture(include_str!("../fixtures/paper/a6.txt"), &t).unwrap();
    let mut mismatches = Vec::new();
    for r in 0..6 {
        for c in 0..6 {
            let name = format!("jp{}{}", r + 1, c + 1);
            let derived = m.jp.get(r, c);
            let printed = a6
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, e)| canonical(e).unwrap());
            match printed {
                Some(p) if &p != derived => mismatches.push(format!(
                    "{name}: printed {} derived {}",
                    print::text(&p.to_expr()),
                    print::text(&derived.to_expr())
                )),
                Some(_) => {}
                None => {
                    // Entries the appendix does not list are the structural 0s and 1s of Eq. 74.
                    let structural = if (r, c) == (0, 1) || (r, c) == (3, 5) {
                        Poly::one()
                    } else {
                        Poly::zero()
                    };
                    if derived != &structural
                        && !matches!((r, c), (1, 0..=1) | (2, 0..=2) | (4, 3..=5) | (5, 3..=5))
                    {
                        mismatches.push(format!("{name}: expected {}", structural.to_expr()));
                    }
                }
            }
        }
    }
    assert!(mismatches.is_empty(), "{mismatches:#?}");
    let _ = entry;
}

#[test]
fn d_is_diag_of_the_actives() {
    let m = mechanism();
    let t = article_table();
    let want = ["1", "L2", "L3", "1", "L5", "L6"];
    for (k, w) in want.iter().enumerate() {
        assert_eq!(
            equal(&m.d[k].to_expr(), &t.parse(w).unwrap()),
            Ok(true),
            "D{k}"
        );
    }
}

#[test]
fn determinants_eq_75_82_93() {
    let m = mechanism();
    let t = article_table();
    // Eq. 93: det(J_s) = L4^2 sin(theta2) cos(theta5)
    assert_eq!(
        m.det_js.product(),
        canonical(&t.parse("L4^2 s2 c5").unwrap()).unwrap()
    );
    // Eq. 75: det(J_p) = jp21 jp33 (jp64 jp55 - jp54 jp65), with Eq. 82 for the bracket
    let jp = &m.jp;
    let bracket = jp
        .get(5, 3)
        .mul(jp.get(4, 4))
        .sub(&jp.get(4, 3).mul(jp.get(5, 4)));
    let eq75 = jp.get(1, 0).mul(jp.get(2, 2)).mul(&bracket);
    assert_eq!(m.det_jp.product(), eq75);
    let eq82 = canonical(&t.parse("-(3√3/2) (h1 - h2)^2 L4^2 c5^2 s4").unwrap()).unwrap();
    assert_eq!(bracket, eq82);
    insta::assert_snapshot!(
        "hybrid_determinants",
        format!(
            "det J_p = {}\ndet J_s = {}\ndet D = {}\n",
            print::text(&m.det_jp.to_expr()),
            print::text(&m.det_js.to_expr()),
            print::text(&m.det_d.to_expr())
        )
    );
}

#[test]
fn js_equals_appendix_a8_a9_but_for_two_errata() {
    let m = mechanism();
    let t = article_table();
    let a8 = parse_fixture(include_str!("../fixtures/paper/a8_a9.txt"), &t).unwrap();
    let errata = parse_fixture(include_str!("../fixtures/paper/errata.txt"), &t).unwrap();
    let mut mismatches = Vec::new();
    for r in 0..6 {
        for c in 0..6 {
            let name = format!("js{}{}", r + 1, c + 1);
            let derived = m.js.get(r, c);
            let printed = match a8.iter().find(|(n, _)| *n == name) {
                Some((_, e)) => canonical(e).unwrap(),
                None if (r, c) == (2, 0) => Poly::one(),
                None => Poly::zero(),
            };
            if &printed != derived {
                mismatches.push(name);
            }
        }
    }
    // Exactly the two errata disagree; their corrected forms equal the derivation.
    assert_eq!(mismatches, vec!["js41".to_string(), "js51".to_string()]);
    for (name, row) in [("js41", 3), ("js51", 4)] {
        assert_eq!(
            &canonical(entry(&errata, name)).unwrap(),
            m.js.get(row, 0),
            "{name}"
        );
        // The printed form differs by a term in h2 alone.
        let diff = canonical(entry(&a8, name)).unwrap().sub(m.js.get(row, 0));
        let want = if name == "js41" {
            "(1 - √3)/2 h2 s1 s2"
        } else {
            "(1 + √3)/2 h2 c1 s2"
        };
        assert_eq!(diff, canonical(&t.parse(want).unwrap()).unwrap(), "{name}");
    }
}

#[test]
fn js_first_column_agrees_with_central_differences() {
    // The linear velocity of the end-effector point [h2, 0, 0] of frame 8 per unit theta1-rate,
    // from the generated transform: an independent check of the two errata.
    use generated::article_limb::{ReferenceLimb, ReferenceLimbParams};
    let m = mechanism();
    let p = ReferenceLimbParams::default();
    let h2 = 30.0;
    let q = tests::WORKED_EXAMPLE_Q;
    let point = |q: &[f64; 6]| {
        let t = ReferenceLimb::transform(q, &p);
        [
            t[(0, 0)] * h2 + t[(0, 3)],
            t[(1, 0)] * h2 + t[(1, 3)],
            t[(2, 0)] * h2 + t[(2, 3)],
        ]
    };
    let h = 1e-6;
    let (mut qp, mut qm) = (q, q);
    qp[0] += h;
    qm[0] -= h;
    let (a, b) = (point(&qp), point(&qm));
    let value = |s: &codegen::cas::Symbol| match s.name() {
        "L1" => Some(60.0),
        "h2" => Some(h2),
        "L4" => Some(q[5]),
        n => n
            .strip_prefix("theta")
            .and_then(|k| k.parse::<usize>().ok())
            .map(|k| q[k - 1]),
    };
    for k in 0..3 {
        let fd = (a[k] - b[k]) / (2.0 * h);
        let derived = m.js.get(3 + k, 0).eval(&value).unwrap();
        assert!(
            (fd - derived).abs() < 1e-6,
            "row {}: {fd} vs {derived}",
            4 + k
        );
    }
}

mod generated_code {
    use generated::hybrid::{Hybrid, HybridParams};
    use nalgebra::{Matrix4, Vector3, Vector4};

    /// The squared leg lengths from the generated frames and the points of Eq. 4-7, 21-24.
    fn half_squared_legs(q: &[f64; 6], p: &HybridParams) -> [f64; 4] {
        let f = Hybrid::frames(q, p);
        let (s, c) = (-std::f64::consts::FRAC_PI_3).sin_cos();
        let ry = Matrix4::new(c, 0., s, 0., 0., 1., 0., 0., -s, 0., c, 0., 0., 0., 0., 1.);
        let f4l = f[2];
        let f4u = f4l * ry;
        let end = f[6];
        let at = |m: &Matrix4<f64>, v: [f64; 3]| (m * Vector4::new(v[0], v[1], v[2], 1.0)).xyz();
        let r3 = 3f64.sqrt();
        let (h1, h2) = (p.h1, p.h2);
        let b2 = Vector3::new(p.b2, 0., 0.);
        let b3 = Vector3::new(p.b3x, 0., p.b3z);
        let m2 = at(&f4l, [0., 0., r3 * h1]);
        let m3 = at(&f4l, [1.5 * h1, 0., r3 * h1 / 2.]);
        let m2u = at(&f4u, [1.5 * h1, 0., r3 * h1 / 2.]);
        let m3u = at(&f4u, [1.5 * h1, 0., -r3 * h1 / 2.]);
        let h2p = at(&end, [1.5 * h2, 0., r3 * h2 / 2.]);
        let h3p = at(&end, [1.5 * h2, 0., -r3 * h2 / 2.]);
        [
            (m2 - b2).norm_squared() / 2.,
            (m3 - b3).norm_squared() / 2.,
            (h2p - m2u).norm_squared() / 2.,
            (h3p - m3u).norm_squared() / 2.,
        ]
    }

    #[test]
    fn jp_agrees_with_central_differences_of_the_legs() {
        let p = HybridParams::default();
        let q = tests::WORKED_EXAMPLE_Q;
        let jp = Hybrid::jp(&q, &p);
        let h = 1e-6;
        for j in 0..6 {
            let (mut qp, mut qm) = (q, q);
            qp[j] += h;
            qm[j] -= h;
            let (a, b) = (half_squared_legs(&qp, &p), half_squared_legs(&qm, &p));
            for (k, row) in [1, 2, 4, 5].iter().enumerate() {
                let fd = (a[k] - b[k]) / (2. * h);
                assert!(
                    (jp[(*row, j)] - fd).abs() < 1e-5 * (1. + fd.abs()),
                    "jp{}{}",
                    row + 1,
                    j + 1
                );
            }
        }
        // the dummy rows of theta2 and L4
        assert_eq!(jp[(0, 1)], 1.0);
        assert_eq!(jp[(3, 5)], 1.0);
        assert_eq!(
            Hybrid::d_diagonal(&[1.0, 49.0, 81.0, 60.0, 59.0, 70.0]),
            [1.0, 49.0, 81.0, 1.0, 59.0, 70.0]
        );
    }

    #[test]
    fn eq_93_numerically_and_op_counts() {
        let p = HybridParams::default();
        let q = [0.3, 1.1, -0.4, 0.8, 0.2, 55.0];
        let det = Hybrid::jacobian(&q, &p).determinant();
        let eq93 = q[5] * q[5] * q[1].sin() * q[4].cos();
        assert!((det - eq93).abs() < 1e-9 * eq93.abs());
        // Emitted operation counts (wrenfold's Rust for the same matrices: 113, 195, 354).
        assert_eq!(Hybrid::TRANSFORM_OPS, 74);
        assert_eq!(Hybrid::JP_OPS, 85);
        assert_eq!(Hybrid::JACOBIAN_OPS, 156);
        assert_eq!(Hybrid::TOOL_POINT, "end_effector");
    }

    #[test]
    fn singularity_types() {
        let kind = |text: &str| {
            Hybrid::SINGULARITY_TEXT
                .iter()
                .position(|t| *t == text)
                .map(|k| Hybrid::SINGULARITY_TYPES[k])
        };
        // Type A (det J_p): Eq. 76 (case 1), Eq. 82 (s4, h1 - h2); type B (det J_s): s2;
        // c5 and L4 divide both determinants.
        assert_eq!(kind("L_1 c_1 - √3 h_1 s_1 s_2"), Some('A'));
        assert_eq!(kind("s_4"), Some('A'));
        assert_eq!(kind("h_1 - h_2"), Some('A'));
        assert_eq!(kind("s_2"), Some('B'));
        assert_eq!(kind("c_5"), Some('C'));
        assert_eq!(kind("L_4"), Some('C'));
        assert!(!Hybrid::SINGULARITY_TEXT.contains(&"√3"));
        // each factor named by what is in it, all proved irreducible
        const { assert!(Hybrid::SINGULARITY_PROVED) };
        let involve = |text: &str| {
            Hybrid::SINGULARITY_TEXT
                .iter()
                .position(|t| *t == text)
                .map(|k| Hybrid::SINGULARITY_INVOLVE[k])
        };
        assert_eq!(
            involve("L_1 c_1 - √3 h_1 s_1 s_2"),
            Some("joints theta1, theta2; parameters L1, h1")
        );
        assert_eq!(involve("h_1 - h_2"), Some("parameters h1, h2"));
        assert_eq!(involve("c_5"), Some("joints theta5"));
        // At theta4 = 0 the s4 factor vanishes.
        let f = Hybrid::singularity_factors(
            &[0.3, 1.1, -0.4, 0.0, 0.2, 55.0],
            &HybridParams::default(),
        );
        let k = Hybrid::SINGULARITY_TEXT
            .iter()
            .position(|t| *t == "s_4")
            .unwrap();
        assert_eq!(f[k], 0.0);
    }
}

#[test]
fn derived_formulas_of_the_manipulator() {
    use generated::hybrid::Hybrid;
    let m = mechanism();
    let t = article_table();
    let mut text = String::new();
    for (k, f) in Hybrid::CONSTRAINTS_TEXT.iter().enumerate() {
        // each printed constraint parses back to the derivation
        assert_eq!(
            canonical(&t.parse(f).unwrap()).unwrap(),
            m.legs[k].constraint,
            "{f}"
        );
        text.push_str(&format!("|{}|^2 - {0}^2 = {f}\n", Hybrid::LEGS[k]));
    }
    for (k, f) in Hybrid::JP_TEXT.iter().enumerate() {
        assert_eq!(
            &canonical(&t.parse(f).unwrap()).unwrap(),
            m.jp.get(k / 6, k % 6),
            "{f}"
        );
        text.push_str(&format!("jp{}{} = {f}\n", k / 6 + 1, k % 6 + 1));
    }
    for (k, f) in Hybrid::JACOBIAN_TEXT.iter().enumerate() {
        assert_eq!(
            &canonical(&t.parse(f).unwrap()).unwrap(),
            m.js.get(k / 6, k % 6),
            "{f}"
        );
        text.push_str(&format!("js{}{} = {f}\n", k / 6 + 1, k % 6 + 1));
    }
    for f in Hybrid::FORWARD_TEXT {
        text.push_str(&format!("{f}\n"));
    }
    for (f, kind) in Hybrid::SINGULARITY_TEXT
        .iter()
        .zip(Hybrid::SINGULARITY_TYPES)
    {
        text.push_str(&format!("type {kind}: {f} = 0\n"));
    }
    insta::assert_snapshot!("hybrid_formulas", text);
}
