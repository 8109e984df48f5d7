//! Failure modes a control loop or a design sweep relies on: solutions at and around the
//! singular sets of Section 6 are finite and correct or reported as singular, bad numbers are
//! typed errors, oversized declarations are refused, and random chains of both conventions go
//! through the whole pipeline.
#![forbid(unsafe_code)]

use codegen::model::{derive_chain, parse_declaration};
use dh_runtime::nalgebra::Matrix4;
use generated::hybrid::{Hybrid, HybridParams};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use tests::angle_diff;
use tests::solvers::{actives_of, forward, ForwardBranch};
use tests::solvers::{inverse, InverseError, InverseOptions};

/// FK and IK at `q`: every reported solution is finite and consistent, the start is found
/// (to `tol`: a double root at a singular set is only determined to about `sqrt(eps)`), or
/// the branch is reported degenerate or infeasible.
fn check_at(q: [f64; 6], tol: f64) {
    let p = HybridParams::default();
    let active = actives_of(&q, &p);
    let mut found = false;
    let mut degenerate = false;
    for b in forward(&active, &p) {
        match b {
            ForwardBranch::Solved(s) => {
                assert!(s.iter().all(|x| x.is_finite()), "{q:?}: {s:?}");
                let mut known = [0.0; 10];
                known[..6].copy_from_slice(&s);
                for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(&active) {
                    known[*i] = *a;
                }
                for c in Hybrid::constraints(&known, &p) {
                    assert!(c.abs() < 1e-6 * 1e4, "{q:?}: residual {c}");
                }
                found |=
                    (0..6).all(|k| angle_diff(s[k], q[k]) <= tol || (s[k] - q[k]).abs() <= tol);
            }
            ForwardBranch::Degenerate { .. } => degenerate = true,
            ForwardBranch::Infeasible { .. }
            | ForwardBranch::OutOfRange { .. }
            | ForwardBranch::NotFinite { .. } => {}
        }
    }
    assert!(
        found || degenerate,
        "FK misses {q:?} without reporting a degenerate step"
    );
    let t = Hybrid::transform(&q, &p);
    match inverse(&t, &p, &InverseOptions::default()) {
        Ok(sols) => {
            for s in sols.solutions() {
                assert!(
                    s.joints.iter().chain(&s.active).all(|x| x.is_finite()),
                    "{q:?}"
                );
                let back = Hybrid::transform(&s.joints, &p);
                assert!(
                    (back - t).abs().max() < 1e-6,
                    "{q:?}: IK pose off by {}",
                    (back - t).abs().max()
                );
            }
        }
        Err(InverseError::Singular { .. }) => {}
        Err(e) => panic!("{q:?}: {e}"),
    }
}

/// A generic configuration, and the singular sets of Section 6 and the half-angle
/// degeneracies (`theta = pi`, where `tan(theta/2)` is infinite) through it.
#[test]
fn at_and_around_every_singular_set() {
    let p = HybridParams::default();
    let base = [0.4, 1.1, -0.6, 0.9, 0.5, 55.0];
    let mut sets: Vec<(&str, [f64; 6])> = Vec::new();
    let with = |k: usize, v: f64| {
        let mut q = base;
        q[k] = v;
        q
    };
    sets.push(("s4 = 0 (Eq. 82)", with(3, 0.0)));
    sets.push(("theta4 = pi", with(3, PI)));
    sets.push(("c5 = 0 (Eq. 95)", with(4, FRAC_PI_2)));
    sets.push(("s2 = 0 (Eq. 94)", with(1, 0.0)));
    sets.push(("theta1 = pi (half angle)", with(0, PI)));
    sets.push(("theta3 = pi (half angle)", with(2, PI)));
    sets.push(("theta5 = pi (half angle)", with(4, PI - 1e-3)));
    // Eq. 76: L1 c1 = √3 h1 s1 s2
    sets.push((
        "Eq. 76",
        with(0, (p.L1 / (3f64.sqrt() * p.h1 * base[1].sin())).atan()),
    ));
    // Eq. 81: the case 2 factor is A c3 + B s3 in theta3
    let k = Hybrid::SINGULARITY_TEXT
        .iter()
        .position(|t| t.contains("b_3z s_2 s_3"))
        .unwrap();
    let f = |t3: f64| Hybrid::singularity_factors(&with(2, t3), &p)[k];
    let (a, b) = (f(0.0), f(FRAC_PI_2));
    sets.push(("Eq. 81", with(2, (-a).atan2(b))));
    for (name, q) in sets {
        for delta in [0.0, 1e-10, -1e-8, 1e-6, -1e-4, 1e-2] {
            let mut q = q;
            let k = (0..5).find(|&k| q[k] != base[k]).unwrap_or(0);
            q[k] += delta;
            // Near a singular set the actives determine the passive joints poorly (a double
            // root, or a coefficient that vanishes there): near c5 = 0, where det J_p vanishes
            // as c5^2, the forward error grows like 1e-14 / c5^2 (`tests/hybrid_accuracy.rs`),
            // elsewhere about as 1e-9 / distance, while the residuals (checked in `check_at`)
            // stay at rounding.
            let tol = if delta == 0.0 {
                1e-2
            } else {
                (2e-9 / delta.abs()).clamp(1e-7, 1e-2)
            };
            std::panic::catch_unwind(|| check_at(q, tol))
                .unwrap_or_else(|_| panic!("{name}, offset {delta}"));
        }
    }
}

#[test]
fn non_finite_input_is_a_typed_result() {
    let p = HybridParams::default();
    let mut active = [1.0, 49.0, 81.0, 60.0, 59.0, 70.0];
    active[2] = f64::NAN;
    for b in forward(&active, &p) {
        assert!(!matches!(b, ForwardBranch::Solved(_)), "{b:?}");
    }
    active[2] = f64::INFINITY;
    for b in forward(&active, &p) {
        assert!(!matches!(b, ForwardBranch::Solved(_)), "{b:?}");
    }
    let mut t = Matrix4::identity();
    t[(0, 3)] = f64::INFINITY;
    assert!(matches!(
        inverse(&t, &p, &InverseOptions::default()),
        Err(InverseError::NotRigid(_))
    ));
    // lengths of zero: type B, reported by the legs, never a NaN
    let r = article::analysis::classify(&[0.0; 6], &[0.0; 6], &p, 1e-9);
    assert!(r.factors.iter().all(|f| f.is_finite()));
}

#[test]
fn oversized_declarations_are_refused_with_a_clear_error() {
    use codegen::model::limits;
    let row = "q, 0, 1, 0;";
    let rows: String = (0..limits::MAX_ROWS + 1)
        .map(|k| row.replace('q', &format!("q{}", k % limits::MAX_JOINTS)))
        .collect();
    let joints: Vec<String> = (0..limits::MAX_JOINTS).map(|k| format!("q{k}")).collect();
    let src = format!(
        "chain Deep {{ convention: distal; columns: theta, d, a, alpha; joints {{ revolute {}; }} table {{ {rows} }} }}",
        joints.join(", ")
    );
    let e = codegen::expand_declaration(&src).unwrap_err();
    assert!(e.message.contains("at most 24"), "{}", e.message);
    let many: Vec<String> = (0..=limits::MAX_JOINTS).map(|k| format!("q{k}")).collect();
    let src = format!(
        "chain Wide {{ convention: distal; columns: theta, d, a, alpha; joints {{ revolute {}; }} table {{ q0, 0, 1, 0; }} }}",
        many.join(", ")
    );
    let e = codegen::expand_declaration(&src).unwrap_err();
    assert!(e.message.contains("more than 12 joints"), "{}", e.message);
    // a huge power is refused by the algebra's limits, at its place in the text
    let src = "chain Pow { convention: distal; columns: theta, d, a, alpha; joints { revolute q1; } table { q1, 0, q1^100000, 0; } }";
    let e = codegen::expand_declaration(src).unwrap_err();
    assert!(
        e.message.contains("exceeds the limit of 64"),
        "{}",
        e.message
    );
    assert_eq!(e.line, 1);
    let huge = "x".repeat(limits::MAX_SOURCE + 1);
    let e = codegen::expand_declaration(&huge).unwrap_err();
    assert!(e.message.contains("bytes long"), "{}", e.message);
}

/// An exact constant past the range of `f64` (here `10^420`) is emitted as
/// `f64::INFINITY`: the literal it used to be made into panicked.
#[test]
fn a_constant_past_the_float_range_expands_without_a_panic() {
    let src = "chain Big { convention: distal; columns: theta, d, a, alpha; joints { revolute q1, q2; } table { q1, 10^60*10^60*10^60*10^60*10^60*10^60*10^60, 0, pi/2; q2, 0, 1, 0; } }";
    let tokens = codegen::expand_declaration(src).expect("the chain expands");
    let text = tokens.to_string();
    assert!(text.contains("f64 :: INFINITY"), "{text}");
    // a planar arm whose determinant's numeric factor is past the range as well
    let big = "10^60*10^60*10^60*10^60*10^60*10^60*10^60";
    let src = format!(
        "chain Planar {{ convention: distal; columns: theta, d, a, alpha; joints {{ revolute q1, q2, q3; }} table {{ q1, 0, {big}, 0; q2, 0, {big}, 0; q3, 0, 1, 0; }} }}"
    );
    let text = codegen::expand_declaration(&src)
        .expect("the planar chain expands")
        .to_string();
    assert!(text.contains("DET_UNIT : f64 = f64 :: INFINITY"), "{text}");
}

/// One numeric D-H matrix.
fn dh(distal: bool, b: f64, theta: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (ct, st, ca, sa) = (theta.cos(), theta.sin(), alpha.cos(), alpha.sin());
    if distal {
        Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            a * ct,
            st,
            ct * ca,
            -ct * sa,
            a * st,
            0.,
            sa,
            ca,
            b,
            0.,
            0.,
            0.,
            1.,
        )
    } else {
        Matrix4::new(
            ct,
            -st,
            0.,
            a,
            st * ca,
            ct * ca,
            -sa,
            -b * sa,
            st * sa,
            ct * sa,
            ca,
            b * ca,
            0.,
            0.,
            0.,
            1.,
        )
    }
}

/// A row: joint kind (revolute in theta or prismatic in d), offsets, a and alpha.
#[derive(Clone, Debug)]
struct RowSpec {
    revolute: bool,
    offset_sixths: i32,
    d: i32,
    a: i32,
    alpha_sixths: i32,
}

fn row_spec() -> impl Strategy<Value = RowSpec> {
    (any::<bool>(), -6i32..6, -3i32..4, -3i32..4, -6i32..6).prop_map(
        |(revolute, offset_sixths, d, a, alpha_sixths)| RowSpec {
            revolute,
            offset_sixths,
            d,
            a,
            alpha_sixths,
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, max_shrink_time: 20_000, ..ProptestConfig::default() })]

    /// Random chains of 1-4 rows through parsing, derivation and emission (which checks the
    /// emitted code against the derivation exactly), then the derived transform against the
    /// product of numeric D-H matrices.
    #[test]
    fn random_chains_through_the_pipeline(
        distal in any::<bool>(),
        rows in proptest::collection::vec(row_spec(), 1..5),
        q in proptest::collection::vec(-3.0f64..3.0, 4),
    ) {
        let mut table = String::new();
        let (mut rev, mut pri) = (Vec::new(), Vec::new());
        for (k, r) in rows.iter().enumerate() {
            let j = format!("q{}", k + 1);
            let off = format!("{}*pi/6", r.offset_sixths);
            let (theta, d) = if r.revolute {
                rev.push(j.clone());
                (format!("{j} + {off}"), format!("{}", r.d))
            } else {
                pri.push(j.clone());
                (off.clone(), format!("{j} + {}", r.d))
            };
            table.push_str(&format!("{theta}, {d}, {}, {}*pi/6;\n", r.a, r.alpha_sixths));
        }
        let mut joints = String::new();
        if !rev.is_empty() {
            joints.push_str(&format!("revolute {}; ", rev.join(", ")));
        }
        if !pri.is_empty() {
            joints.push_str(&format!("prismatic {}; ", pri.join(", ")));
        }
        let src = format!(
            "chain R {{ convention: {}; columns: theta, d, a, alpha; joints {{ {joints} }} table {{ {table} }} }}",
            if distal { "distal" } else { "proximal" }
        );
        let decl = parse_declaration(&src).unwrap();
        let chain = derive_chain(&decl.chains[0]).unwrap();
        codegen::emit::emit_chain(&chain).unwrap();
        let value = |s: &codegen::cas::Symbol| {
            chain.joints.iter().position(|j| j == s).map(|k| q[k])
        };
        let derived: Vec<f64> = chain.transform.eval(&value).unwrap();
        let mut numeric = Matrix4::<f64>::identity();
        let sixth = PI / 6.0;
        for (k, r) in rows.iter().enumerate() {
            let off = r.offset_sixths as f64 * sixth;
            let qk = chain.joints.iter().position(|j| j.name() == format!("q{}", k + 1)).map(|i| q[i]).unwrap();
            let (theta, d) = if r.revolute { (qk + off, r.d as f64) } else { (off, qk + r.d as f64) };
            numeric *= dh(distal, d, theta, r.a as f64, r.alpha_sixths as f64 * sixth);
        }
        for (i, d) in derived.iter().enumerate() {
            let (r, c) = (i / 4, i % 4);
            prop_assert!((d - numeric[(r, c)]).abs() < 1e-9 * (1.0 + numeric.abs().max()),
                "{src}\nentry ({r},{c}): {} vs {}", d, numeric[(r, c)]);
        }
    }
}
