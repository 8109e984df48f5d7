//! URDF in: chains read from URDF files against the `k` crate's forward kinematics and
//! Jacobian (an independent reader of the same files), the UR5's closed-form inverse from its
//! URDF, and the errors a bad file or declaration gets.
#![forbid(unsafe_code)]

use dh_macro::dh_chain;
use dh_runtime::nalgebra::{Matrix4, SMatrix};
use generated::ur5_urdf::{Ur5Urdf, Ur5UrdfParams};
use std::f64::consts::PI;
use tests::arm_round_trip::arm_round_trip;
use tests::round_trip::Rng;

dh_chain! {
    // a non-axis-aligned axis, a general one, rpy offsets off the multiples of pi/12, a
    // prismatic joint along -x, a continuous joint, fixed joints, a branch off the chain
    chain Skewed {
        urdf: "urdf/skewed.urdf", base: "world", tip: "tip";
    }
}

/// The `k` crate's chain from `base` to `tip` of a URDF file in this crate.
fn k_chain(file: &str, tip: &str) -> k::SerialChain<f64> {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let chain = k::Chain::<f64>::from_urdf_file(&path).unwrap();
    let end = chain.find_link(tip).unwrap();
    k::SerialChain::from_end(end)
}

/// `k`'s end transform and Jacobian (reordered to `[omega; v]`) at `q`.
fn k_at(chain: &k::SerialChain<f64>, q: &[f64]) -> ([f64; 16], Vec<[f64; 6]>) {
    chain.set_joint_positions_unchecked(q);
    chain.update_transforms();
    let t = chain.end_transform().to_homogeneous();
    let j = k::jacobian(chain);
    let columns = (0..q.len())
        .map(|c| std::array::from_fn(|r| j[((r + 3) % 6, c)]))
        .collect();
    (std::array::from_fn(|i| t[(i / 4, i % 4)]), columns)
}

fn agree<const N: usize>(
    t: &Matrix4<f64>,
    j: &SMatrix<f64, 6, N>,
    (kt, kj): &([f64; 16], Vec<[f64; 6]>),
) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..16 {
        worst = worst.max((t[(i / 4, i % 4)] - kt[i]).abs());
    }
    for (c, col) in kj.iter().enumerate() {
        for r in 0..6 {
            worst = worst.max((j[(r, c)] - col[r]).abs());
        }
    }
    worst
}

#[test]
fn a_skewed_urdf_chain_agrees_with_the_k_crate() {
    let chain = k_chain("urdf/skewed.urdf", "tip");
    assert_eq!(chain.dof(), 4);
    assert_eq!(Skewed::JOINTS, ["j1", "j2_slide", "j3", "j4"]);
    assert_eq!(Skewed::REVOLUTE, [true, false, true, true]);
    let p = SkewedParams {};
    let mut rng = Rng(31);
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let q = [
            rng.range(-PI, PI),
            rng.range(-0.5, 1.0),
            rng.range(-PI, PI),
            rng.range(-PI, PI),
        ];
        worst = worst.max(agree(
            &Skewed::transform(&q, &p),
            &Skewed::jacobian(&q, &p),
            &k_at(&chain, &q),
        ));
    }
    // the fixed transforms are exact rational rotations within about 1e-15 of the file's
    assert!(worst < 1e-13, "{worst}");
    // limits come along; the continuous joint is unbounded
    assert_eq!(Skewed::JOINT_LIMITS[0], (-2.0, 2.5));
    assert_eq!(Skewed::JOINT_LIMITS[1], (0.0, 0.5));
    assert_eq!(Skewed::JOINT_LIMITS[2], (f64::NEG_INFINITY, f64::INFINITY));
    assert!(Skewed::URDF_SNAPS.is_empty());
}

#[test]
fn the_ur5_from_its_urdf_is_the_ur5_and_solves_itself() {
    let chain = k_chain("../generated/models/ur5.urdf", "ee_link");
    let p = Ur5UrdfParams {};
    let mut rng = Rng(32);
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let q: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
        // k reads 1.570796 as it is; the chain snapped it to pi/2, 3.3e-7 away
        worst = worst.max(agree(
            &Ur5Urdf::transform(&q, &p),
            &Ur5Urdf::jacobian(&q, &p),
            &k_at(&chain, &q),
        ));
    }
    assert!(worst < 2e-6, "{worst}");
    assert_eq!(Ur5Urdf::URDF_SNAPS.len(), 3);
    assert!(Ur5Urdf::URDF_SNAPS[0].contains("`shoulder_lift_joint` origin pitch: 1.570796 -> pi/2"));
    // its inverse is found from the file alone, and round-trips within the URDF's limits
    assert!(Ur5Urdf::INVERSE_TEXT.len() == 6);
    let run = arm_round_trip::<Ur5Urdf>(
        33,
        20_000,
        1.0,
        |r| std::array::from_fn(|_| r.range(-PI, PI)),
        &p,
    );
    assert_eq!(run.filtered_misses, 0, "{run:?}");
    assert!(run.solutions as f64 >= 7.0 * run.samples as f64, "{run:?}");
    // the elbow's limit is +-pi: a solution outside it comes back out of range, not wrapped
    let q = [0.3, -1.0, 1.2, 0.4, 0.9, -0.5];
    let ik = Ur5Urdf::inverse(&Ur5Urdf::transform(&q, &p), &p);
    let elbow = Ur5Urdf::JOINT_LIMITS[2];
    assert!(ik
        .solutions()
        .all(|s| (elbow.0..=elbow.1).contains(&s.joints[2])));
}

/// Expands a declaration whose files are the given texts.
fn expand(decl: &str, files: &[(&str, &str)]) -> Result<String, codegen::model::DeclError> {
    let load = |name: &str| {
        files
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| t.to_string())
            .ok_or_else(|| format!("{name}: no such file"))
    };
    codegen::expand_declaration_with(decl, &load).map(|t| t.to_string())
}

const TWO_LINKS: &str = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="f" type="floating"><parent link="b"/><child link="c"/></joint></robot>"#;

#[test]
fn a_bad_file_or_declaration_is_an_error_at_the_file_name() {
    let decl =
        |tip: &str| format!("chain R {{\n    urdf: \"r.urdf\", base: \"a\", tip: \"{tip}\";\n}}");
    let ok = expand(&decl("b"), &[("r.urdf", TWO_LINKS)]).unwrap();
    assert!(ok.contains("JOINT_LIMITS"));
    let cases = [
        (
            decl("b"),
            vec![],
            "cannot read the URDF file: r.urdf: no such file",
        ),
        (
            decl("b"),
            vec![("r.urdf", "<robot")],
            "the URDF does not read",
        ),
        (
            decl("zz"),
            vec![("r.urdf", TWO_LINKS)],
            "the tip link `zz` is not in the URDF (its links include a, b, c)",
        ),
        (
            decl("c"),
            vec![("r.urdf", TWO_LINKS)],
            "joint `f` is Floating",
        ),
        (
            "chain R {\n    urdf: \"r.urdf\", base: \"b\", tip: \"a\";\n}".to_string(),
            vec![("r.urdf", TWO_LINKS)],
            "the tip link `a` is not below the base link `b`",
        ),
        (
            "chain R {\n    urdf: \"r.urdf\", base: \"a\", tip: \"b\";\n    table { }\n}"
                .to_string(),
            vec![("r.urdf", TWO_LINKS)],
            "unknown entry `table` of a URDF chain",
        ),
        (
            "chain R {\n    urdf: \"r.urdf\", base: \"a\", tip: \"b\";\n    snap: 2;\n}"
                .to_string(),
            vec![("r.urdf", TWO_LINKS)],
            "expected a tolerance in radians below 0.1",
        ),
        (
            "chain R {\n    urdf: \"r.urdf, base: \"a\";\n}".to_string(),
            vec![],
            "a string without its closing",
        ),
    ];
    for (text, files, want) in cases {
        let e = expand(&text, &files).unwrap_err();
        assert!(e.message.contains(want), "{}: {}", want, e.message);
        // at the file's name (line 2) or the entry it is about, never at the start
        assert!(e.line >= 2, "{}: line {}", e.message, e.line);
    }
    // a joint chain longer than a chain may be is refused with the counts
    let mut long = String::from(r#"<robot name="r"><link name="l0"/>"#);
    for k in 1..=13 {
        long.push_str(&format!(
            r#"<link name="l{k}"/><joint name="q{k}" type="continuous"><parent link="l{}"/><child link="l{k}"/><axis xyz="0 0 1"/></joint>"#,
            k - 1
        ));
    }
    long.push_str("</robot>");
    let e = expand(
        "chain R {\n    urdf: \"r.urdf\", base: \"l0\", tip: \"l13\";\n}",
        &[("r.urdf", &long)],
    )
    .unwrap_err();
    assert!(e.message.contains("13 joints"), "{}", e.message);
}

/// The `k` crate's end transform of a URDF text (written to a file for it to read).
fn k_of_text(text: &str, tag: &str) -> k::SerialChain<f64> {
    let dir = std::env::temp_dir().join(format!("urdf-out-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("robot.urdf");
    std::fs::write(&path, text).unwrap();
    let chain = k::Chain::<f64>::from_urdf_file(&path).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    k::SerialChain::from_end(chain.find_link("tool").unwrap())
}

fn declared(src: &str) -> codegen::model::ChainDecl {
    codegen::model::parse_declaration(src)
        .unwrap()
        .chains
        .remove(0)
}

#[test]
fn any_serial_declaration_is_written_as_urdf_that_others_read_as_the_same_arm() {
    use generated::offset_arm::{OffsetArm, OffsetArmParams};
    use generated::puma560::{Puma560, Puma560Params};
    use generated::stanford::{Stanford, StanfordParams};
    let mut rng = Rng(34);
    let mut worst = 0.0f64;
    // distal rows, a prismatic joint with a tool point, constant angles and a tilted tool
    let puma = codegen::description::urdf::chain_urdf(&declared(include_str!(
        "../../generated/models/puma560.dh"
    )))
    .unwrap();
    let stanford = codegen::description::urdf::chain_urdf(&declared(include_str!(
        "../../generated/models/stanford.dh"
    )))
    .unwrap();
    let offset = codegen::description::urdf::chain_urdf(&declared(include_str!(
        "../../generated/models/offset_arm.dh"
    )))
    .unwrap();
    let (kp, ks, ko) = (
        k_of_text(&puma, "p"),
        k_of_text(&stanford, "s"),
        k_of_text(&offset, "o"),
    );
    for _ in 0..500 {
        let q: [f64; 6] = std::array::from_fn(|_| rng.range(-PI, PI));
        let gap = |t: &Matrix4<f64>, chain: &k::SerialChain<f64>, q: &[f64]| {
            let (kt, _) = k_at(chain, q);
            (0..16).fold(0.0f64, |m, i| m.max((t[(i / 4, i % 4)] - kt[i]).abs()))
        };
        worst = worst.max(gap(
            &Puma560::transform(&q, &Puma560Params::default()),
            &kp,
            &q,
        ));
        worst = worst.max(gap(
            &OffsetArm::transform(&q, &OffsetArmParams::default()),
            &ko,
            &q,
        ));
        let mut qs = q;
        qs[2] = rng.range(0.3, 1.2);
        worst = worst.max(gap(
            &Stanford::transform(&qs, &StanfordParams::default()),
            &ks,
            &qs,
        ));
    }
    assert!(worst < 1e-13, "{worst}");
    // the PUMA's URDF read back by this crate is an arm whose inverse is found again
    let back = expand(
        "chain Back {\n    urdf: \"puma.urdf\", base: \"base\", tip: \"tool\";\n    snap: 0.000000001;\n    solve inverse;\n}",
        &[("puma.urdf", &puma)],
    )
    .unwrap();
    assert!(back.contains("INVERSE_PLAN"));
    // what URDF cannot say is an error saying so
    let coupled = "chain C { convention: distal; columns: theta, d, a, alpha; joints { revolute q1, q2; } table { q1, 0, 1, 0; 2*q1 + q2, 0, 1, 0; } }";
    let e = codegen::description::urdf::chain_urdf(&declared(coupled)).unwrap_err();
    assert!(e.contains("joint `q1` enters its cell as"), "{e}");
    let twice = "chain T { convention: distal; columns: theta, d, a, alpha; joints { revolute q1; } table { q1, 0, 1, 0; -q1, 0, 1, 0; } }";
    let e = codegen::description::urdf::chain_urdf(&declared(twice)).unwrap_err();
    assert!(e.contains("joint `q1` moves two rows"), "{e}");
    let unset = "chain U { convention: distal; columns: theta, d, a, alpha; parameters { l } joints { revolute q1; } table { q1, 0, l, 0; } }";
    let e = codegen::description::urdf::chain_urdf(&declared(unset)).unwrap_err();
    assert!(e.contains("give it a default"), "{e}");
    let hybrid = declared(include_str!("../../generated/models/hybrid.dh"));
    let e = codegen::description::urdf::chain_urdf(&hybrid).unwrap_err();
    assert!(e.contains("closed-loop mechanism"), "{e}");
}

#[test]
fn a_closed_loop_declaration_is_written_as_mjcf_with_its_loops_and_couplings() {
    let lower = declared(include_str!("../../generated/models/lower.dh"));
    let xml = codegen::description::mjcf::chain_mjcf(&lower, 100.0, 1e3).unwrap();
    // the chain's three hinges, a ball and a slide per leg, each loop closed at its point
    assert_eq!(xml.matches("type=\"hinge\"").count(), 3);
    assert_eq!(xml.matches("type=\"ball\"").count(), 2);
    assert_eq!(xml.matches("type=\"slide\"").count(), 2);
    assert!(xml.contains("<connect site1=\"L2_tip\" site2=\"M2\"/>"));
    assert!(xml.contains("<connect site1=\"L3_tip\" site2=\"M3\"/>"));
    for a in ["theta2", "L2", "L3"] {
        assert!(
            xml.contains(&format!("<position name=\"{a}\" joint=\"{a}\"")),
            "{a}"
        );
    }
    // the whole manipulator: the UPU limb's -theta5 and -theta4 rows are hinges held to the
    // first ones, L4 slides along x, four legs, six actuators
    let hybrid = declared(include_str!("../../generated/models/hybrid.dh"));
    let xml = codegen::description::mjcf::chain_mjcf(&hybrid, 100.0, 1e3).unwrap();
    assert_eq!(xml.matches("polycoef=\"0 1 0 0 0\"").count(), 2);
    assert!(xml.contains("<joint name=\"theta5_7\" type=\"hinge\" axis=\"0 0 -1\"/>"));
    assert!(xml.contains("<joint name=\"L4\" type=\"slide\" axis=\"1 0 0\"/>"));
    assert_eq!(xml.matches("<connect ").count(), 4);
    assert_eq!(xml.matches("<position ").count(), 6);
    // the sites sit where the derivation puts the points: M2 at sqrt(3) h1 in frame 4_l
    assert!(xml.contains("<site name=\"M2\" pos=\"0 0 69.28203230275508\"/>"));
    let unset = "chain U { convention: distal; columns: theta, d, a, alpha; parameters { l } joints { revolute q1; } table { q1, 0, l, 0; } }";
    assert!(
        codegen::description::mjcf::chain_mjcf(&declared(unset), 1.0, 1.0)
            .unwrap_err()
            .contains("give it a default")
    );
}

dh_chain! {
    // the Delta of `generated/models/delta.dh` with its three arms read from one URDF file
    // (a tree: base, shoulders, elbows), the forearms closed by rods as there
    chain DeltaUrdf {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { re = 50, lb = 800 }
        joints { prismatic x, y, z; }
        base: roty(pi/2);
        table {
            0,    x, 0, -pi/2;
            pi/2, y, 0, -pi/2;
            pi,   z, 0, 0;
        }
        limb arm1 { urdf: "urdf/delta_arms.urdf", base: "base", tip: "elbow1"; snap: 0.00001; }
        limb arm2 { urdf: "urdf/delta_arms.urdf", base: "base", tip: "elbow2"; snap: 0.00001; }
        limb arm3 { urdf: "urdf/delta_arms.urdf", base: "base", tip: "elbow3"; snap: 0.00001; }
        points {
            E1 in arm1 = [0, 0, 0];
            E2 in arm2 = [0, 0, 0];
            E3 in arm3 = [0, 0, 0];
            P1 in end = [re, 0, 0];
            P2 in end = [-re/2, sqrt(3)*re/2, 0];
            P3 in end = [-re/2, -sqrt(3)*re/2, 0];
        }
        rods { f1: P1 - E1 = lb; f2: P2 - E2 = lb; f3: P3 - E3 = lb; }
        active { t1, t2, t3 }
        solve forward;
        solve inverse;
    }
}

#[test]
fn limbs_read_from_a_urdf_give_the_declared_deltas_modes() {
    use generated::delta::{Delta, DeltaParams};
    assert_eq!(DeltaUrdf::ACTIVE, ["t1", "t2", "t3"]);
    assert_eq!(DeltaUrdf::FORWARD_DEGREE, 2);
    assert!(
        DeltaUrdf::LIMB_SOURCES[1]
            .starts_with("limb `arm2`: urdf/delta_arms.urdf from `base` to `elbow2`, joints `t2`"),
        "{}",
        DeltaUrdf::LIMB_SOURCES[1]
    );
    assert!(DeltaUrdf::LIMB_SOURCES[1].contains("snapped"));
    let (p, q) = (DeltaParams::default(), DeltaUrdfParams::default());
    // the file's coordinates are decimals of 100 sqrt(3): equal to 1e-13 of the size
    let modes = tests::delta_reference::same_modes(
        |t| Delta::forward(t, &p).solutions().map(|(_, s)| *s).collect(),
        |t| {
            DeltaUrdf::forward(t, &q)
                .solutions()
                .map(|(_, s)| *s)
                .collect()
        },
        1e-9 * p.lb,
        0x0d1e_a000_0003,
    );
    // and the inverse finds each start
    let mut rng = Rng(0x0d1e_a000_0004);
    for k in 0..1_000 {
        let t = [0; 3].map(|_| rng.range(-0.6, 1.3));
        if let Some(s) = Delta::forward(&t, &p).solutions().next().map(|(_, s)| *s) {
            let pose = <Delta as dh_runtime::Chain<3>>::transform(&s, &p);
            let ik = DeltaUrdf::inverse(&pose, &q);
            assert!(
                ik.solutions()
                    .any(|s| (0..3).all(|i| (s.active[i] - t[i]).abs() < 1e-9)),
                "sample {k}: the start is not among the inverse's solutions"
            );
        }
    }
    assert!(modes > 1_000, "{modes} modes: the samples mostly reach");
}

#[test]
fn a_limb_urdf_mistake_is_an_error_at_the_file() {
    let delta = |limb: &str| {
        format!(
            "chain D {{ convention: distal; columns: theta, d, a, alpha; parameters {{ lb = 800 }}
             joints {{ prismatic x, y, z; }} base: roty(pi/2);
             table {{ 0, x, 0, -pi/2; pi/2, y, 0, -pi/2; pi, z, 0, 0; }}
             {limb}
             points {{ E1 in arm1 = [0, 0, 0]; P in end = [0, 0, 0]; }}
             rods {{ f1: P - E1 = lb; }} active {{ t1, x, y }} }}"
        )
    };
    let file = include_str!("../urdf/delta_arms.urdf");
    let cases = [
        // a tip the file does not have
        (
            r#"limb arm1 { urdf: "arms.urdf", base: "base", tip: "hand"; }"#,
            "hand",
        ),
        // a file the loader cannot read
        (
            r#"limb arm1 { urdf: "missing.urdf", base: "base", tip: "elbow1"; }"#,
            "cannot read",
        ),
        // a table beside the file's
        (
            r#"limb arm1 { urdf: "arms.urdf", base: "base", tip: "elbow1"; table { 0, 0, 1, 0; } }"#,
            "both a `table` and a URDF",
        ),
        // the file's joint named as a chain's
        (
            r#"limb arm1 { urdf: "arms.urdf", base: "base", tip: "elbow1"; } limb arm2 { urdf: "arms.urdf", base: "base", tip: "elbow1"; }"#,
            "declared twice",
        ),
        // `snap` without a file
        (
            r#"limb arm1 { joints { revolute t1; } table { t1, 0, 1, 0; } snap: 0.001; }"#,
            "applies to a limb read from a URDF",
        ),
    ];
    for (limb, says) in cases {
        let src = delta(limb);
        let e = expand(&src, &[("arms.urdf", file)]).unwrap_err();
        assert!(e.message.contains(says), "{limb}: {}", e.message);
        let under = &src[e.offset..e.offset + e.len];
        assert!(
            under.contains("urdf") || under == "snap" || under.starts_with('"'),
            "{limb}: the error is under `{under}`"
        );
    }
}
