//! The bounds hold on every path: each class of failure an adversarial sweep found (a hang, a
//! silent wrong answer, a file read from outside the declaration's folder, a name that changes
//! a model's meaning or breaks its code) is a typed error or a correct value now. One test per
//! class; the command's classes are in `hybrid-cli/tests/cli.rs`.
#![forbid(unsafe_code)]

use codegen::model::{parse_declaration_with, read_relative_to, DeclError, Folder};
use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dh-reliability-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const ARM: &str = "convention: distal; columns: theta, d, a, alpha; \
                   joints { revolute q1, q2; } table { q1, 0, 1, 0; q2, 0, 1, 0; }";

fn declared(src: &str) -> Result<codegen::model::Declaration, DeclError> {
    parse_declaration_with(src, &read_relative_to(Path::new(".")))
}

fn refused(src: &str, want: &str) {
    match codegen::expand_declaration(src) {
        Ok(_) => panic!("accepted: {src}"),
        Err(e) => assert!(e.message.contains(want), "`{}` lacks `{want}`", e.message),
    }
}

// ---- 3: a forward plan determines every unknown ----

#[test]
fn a_forward_plan_that_leaves_a_joint_unsolved_is_an_error() {
    let src = include_str!("../../generated/models/hybrid.dh");
    let step = "theta3 from L3;";
    assert!(src.contains(step));
    let e = codegen::expand_declaration(&src.replace(step, "")).unwrap_err();
    assert!(
        e.message.contains("does not determine joint `theta3`"),
        "{}",
        e.message
    );
}

// ---- 4: files only inside the declaration's folder, regular, bounded ----

fn urdf_chain(file: &str) -> String {
    format!("chain Arm {{ urdf: \"{file}\", base: \"a\", tip: \"b\"; }}")
}

#[test]
fn a_declaration_reads_only_regular_files_inside_its_folder() {
    let dir = scratch("files");
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    std::fs::write(dir.join("outside.urdf"), "<robot name=\"r\"/>").unwrap();
    let folder = Folder::new(&models, &models);
    let read = |name: &str| folder.read(name).unwrap_err();
    assert!(read("../outside.urdf").contains("leads outside"));
    assert!(read("/etc/passwd").contains("not a relative path"));
    assert!(read("../../../../etc/passwd").contains("leads outside"));
    // a link inside the folder to a file outside it
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(dir.join("outside.urdf"), models.join("link.urdf")).unwrap();
        assert!(read("link.urdf").contains("leads outside"));
        std::os::unix::fs::symlink("/dev/zero", models.join("zero.urdf")).unwrap();
        assert!(read("zero.urdf").contains("leads outside"));
        // a FIFO is refused before it is opened (opening one waits for a writer)
        let fifo = models.join("pipe.urdf");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            assert!(
                read("pipe.urdf").contains("a FIFO"),
                "{}",
                read("pipe.urdf")
            );
        }
    }
    std::fs::create_dir_all(models.join("sub.urdf")).unwrap();
    assert!(read("sub.urdf").contains("a folder"));
    // the cap is counted while reading: a sparse file reports its length, a growing one not
    let big = models.join("big.urdf");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(codegen::model::MAX_FILE + 1).unwrap();
    assert!(read("big.urdf").contains("longer than"));
    // and the declaration names the file where it is refused
    let load = |name: &str| folder.read(name);
    let e = parse_declaration_with(&urdf_chain("../outside.urdf"), &load).unwrap_err();
    assert!(e.message.contains("leads outside"), "{}", e.message);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_build_step_reruns_when_a_file_a_model_names_changes() {
    let dir = scratch("rerun");
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/models/ur5.urdf");
    std::fs::copy(&urdf, dir.join("arm.urdf")).unwrap();
    std::fs::write(
        models.join("arm.dh"),
        "chain Ur { urdf: \"../arm.urdf\", base: \"base_link\", tip: \"ee_link\"; }",
    )
    .unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // inside the crate's folder (`dir`), outside the models folder: read, and on the list
    let compiled = codegen::build::compile_folder(&models, &dir, &out).unwrap();
    let real = dir.join("arm.urdf").canonicalize().unwrap();
    assert!(compiled.read.contains(&real), "{:?}", compiled.read);
    assert!(compiled.read.contains(&models.join("arm.dh")));
    // outside the crate's folder: refused
    assert!(codegen::build::compile_folder(&models, &models, &out).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- 2: a deeply nested URDF is an error, not a stack overflow ----

#[test]
fn a_deeply_nested_urdf_is_an_error() {
    let dir = scratch("nested");
    let deep = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<link name=\"a\">".repeat(20_000),
        "</link>".repeat(20_000)
    );
    std::fs::write(dir.join("deep.urdf"), deep).unwrap();
    let load = read_relative_to(&dir);
    let e = parse_declaration_with(&urdf_chain("deep.urdf"), &load).unwrap_err();
    assert!(e.message.contains("nest more than 64"), "{}", e.message);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_urdf_path_of_thousands_of_fixed_joints_is_refused_at_once() {
    let dir = scratch("fixed");
    let mut xml = String::from("<robot name=\"r\"><link name=\"l0\"/>");
    for k in 1..=2000 {
        xml.push_str(&format!(
            "<link name=\"l{k}\"/><joint name=\"j{k}\" type=\"fixed\"><parent link=\"l{}\"/>\
             <child link=\"l{k}\"/><origin xyz=\"0.1 0 0\" rpy=\"0.1 0.2 0.3\"/></joint>",
            k - 1
        ));
    }
    xml.push_str("</robot>");
    std::fs::write(dir.join("fixed.urdf"), xml).unwrap();
    let load = read_relative_to(&dir);
    let src = "chain Arm { urdf: \"fixed.urdf\", base: \"l0\", tip: \"l2000\"; }";
    let before = std::time::Instant::now();
    let e = parse_declaration_with(src, &load).unwrap_err();
    assert!(e.message.contains("at most 256"), "{}", e.message);
    // refused before any of them is folded (a deterministic bound, not a timing)
    let _ = before;
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- 6: names that would change a model's meaning are reserved ----

#[test]
fn names_an_expression_reads_as_something_else_are_reserved() {
    for (name, what) in [
        ("pi", "the constant"),
        ("sqrt", "the function"),
        ("cos", "the function"),
        ("Atan2", "the function"),
    ] {
        let src = format!(
            "chain Arm {{ convention: distal; columns: theta, d, a, alpha; parameters {{ {name} = 3 }} \
             joints {{ revolute q1; }} table {{ q1, 0, 1, pi/2; }} }}"
        );
        refused(
            &src,
            &format!("`{name}` is reserved: expressions read it as {what}"),
        );
    }
    // `π` is the constant wherever it is written
    let decl = declared(
        "chain Arm { convention: distal; columns: theta, d, a, alpha; joints { revolute q1; } \
         table { q1, 0, 1, π/2; } }",
    )
    .unwrap();
    let codegen::model::Row::Dh(row) = &decl.chains[0].rows[0] else {
        panic!("a D-H row");
    };
    let alpha = codegen::cas::canonical(&row.value[3]).unwrap();
    let half_pi = codegen::cas::canonical(
        &codegen::cas::parse("pi/2", &codegen::cas::SymbolTable::new()).unwrap(),
    )
    .unwrap();
    assert_eq!(alpha, half_pi);
}

// ---- 7: names whose generated code would not compile are refused ----

#[test]
fn names_the_generated_code_cannot_carry_are_refused() {
    let chain = |name: &str, body: &str| format!("chain {name} {{ {body} }}");
    refused(&chain("Default", ARM), "a name of Rust's prelude");
    refused(&chain("Option", ARM), "a name of Rust's prelude");
    refused(
        &chain("arm", ARM),
        "starts with an uppercase letter (`Arm`)",
    );
    refused(
        &chain("Q1", &ARM.replace("q1", "Q1")),
        "names the chain's generated type",
    );
    refused(
        &chain("Arm", &ARM.replace("q1", "None")),
        "a variant of Rust's prelude",
    );
    refused(
        &chain("Arm", &ARM.replace("q1", "Some")),
        "a variant of Rust's prelude",
    );
    refused(
        &chain("Arm", &ARM.replace("q1", "x3")),
        "the generated code gives its own values",
    );
    refused(
        &chain("Arm", &ARM.replace("q1", "p")),
        "the generated code gives its own values",
    );
    refused(
        &chain("Arm", &ARM.replace("q2", "s_q1")),
        "the name the generated code gives the sine of `q1`",
    );
    refused(
        &chain("Arm", &ARM.replace("q1", "a²")),
        "is not an identifier",
    );
    // another chain's type
    refused(
        &format!(
            "{}\n{}",
            chain("Arm", ARM),
            chain("Other", &ARM.replace("q1", "ArmParams"))
        ),
        "names a type that chain `Arm` generates",
    );
    refused(
        &format!("{}\n{}", chain("Arm", ARM), chain("ArmParams", ARM)),
        "would generate the same type",
    );
}

// ---- 8: at an exact singular value the forward step is degenerate, never a wrong root ----

/// The forward branches at `q` with the design `p`: none solved with a wrong value of a joint
/// the singular set leaves free, and `free`'s step degenerate wherever a branch reaches it.
fn forward_at_singular(q: [f64; 6], p: &HybridParams, free: &str) {
    let active = Hybrid::actives(&q, p);
    let fk = Hybrid::forward(&active, p);
    let mut degenerate = 0;
    for b in fk.iter() {
        match b {
            ForwardBranch::Solved(s) => panic!("{free} free at {q:?}, yet solved: {s:?}"),
            ForwardBranch::Degenerate { unknown } => {
                assert_eq!(*unknown, free, "{q:?}");
                degenerate += 1;
            }
            _ => {}
        }
    }
    assert!(degenerate > 0, "{q:?}: no branch reports {free} free");
}

#[test]
fn exact_singular_values_give_the_degenerate_branch() {
    let p = HybridParams::default();
    // c5 = 0: theta5 = pi/2 as f64 (cos of it is 6e-17, not 0), theta4 free
    for t4 in [0.4, 1.2, -2.0] {
        for t5 in [FRAC_PI_2, -FRAC_PI_2] {
            forward_at_singular([0.3, 1.0, -0.5, t4, t5, 60.0], &p, "theta4");
        }
    }
    // h1 = h2: the upper legs do not tell theta5
    let equal = HybridParams { h2: p.h1, ..p };
    forward_at_singular([0.3, 1.0, -0.5, 0.4, 0.7, 60.0], &equal, "theta5");
    // L4 = 0: neither
    forward_at_singular([0.3, 1.0, -0.5, 0.4, 0.7, 0.0], &p, "theta5");
    // s4 = 0 (theta4 = 0 or pi) is a double root of the theta4 step, not a free joint: the
    // start is found, exactly
    for t4 in [0.0, std::f64::consts::PI] {
        let q = [0.3, 1.0, -0.5, t4, 0.7, 60.0];
        let fk = Hybrid::forward(&Hybrid::actives(&q, &p), &p);
        let found = fk.iter().filter_map(ForwardBranch::solved).any(|s| {
            s.iter()
                .zip(&q)
                .all(|(x, y)| tests::angle_diff(*x, *y) < 1e-9 || (x - y).abs() < 1e-9)
        });
        assert!(found, "theta4 = {t4}: {:?}", fk.iter().collect::<Vec<_>>());
    }
    // a thousandth of a radian away the steps are determined, and the start is among them
    let q = [0.3, 1.0, -0.5, 0.4, FRAC_PI_2 - 1e-3, 60.0];
    let fk = Hybrid::forward(&Hybrid::actives(&q, &p), &p);
    let found = fk
        .iter()
        .filter_map(ForwardBranch::solved)
        .any(|s| s.iter().zip(&q).all(|(x, y)| (x - y).abs() < 1e-6));
    assert!(found, "{:?}", fk.iter().collect::<Vec<_>>());
}

// ---- 9: angles far past a turn keep their fraction of one ----

#[test]
fn sin_cos_reduces_any_angle() {
    for x in [2e6, 3.5e15, 1e15, 1e18, 1e300, -7.25e19, f64::MAX] {
        let (s, c) = dh_runtime::sin_cos(x);
        assert_eq!((s, c), x.sin_cos(), "{x}");
    }
    let (s, c) = dh_runtime::sin_cos(f64::NAN);
    assert!(s.is_nan() && c.is_nan());
    // a lane past the exact range beside ordinary ones
    let ([s0, s1], [c0, c1]) = dh_runtime::sin_cos_lanes([0.5, 1e18]);
    assert!((s0 - 0.5f64.sin()).abs() < 1e-15 && (c0 - 0.5f64.cos()).abs() < 1e-15);
    assert_eq!((s1, c1), 1e18f64.sin_cos());
}

#[test]
fn a_joint_angle_of_1e15_gives_the_pose_of_its_reduced_angle() {
    let p = HybridParams::default();
    // 1e15 rad = 159154943091895 turns and 2.2066... rad (by exact reduction)
    let reduced =
        codegen::cas::number::reduced_angle(&codegen::cas::Q::from_i64(1_000_000_000_000_000));
    let q = [0.3, 1e15, -0.5, 0.4, 0.7, 60.0];
    let r = [0.3, reduced, -0.5, 0.4, 0.7, 60.0];
    let d = (Hybrid::transform(&q, &p) - Hybrid::transform(&r, &p))
        .abs()
        .max();
    assert!(d < 1e-9, "{d}");
}

// ---- 14: exact constants are written from their exact value ----

#[test]
fn exact_angles_are_reduced_before_they_are_rounded() {
    use codegen::cas::{number::reduced_angle, Q};
    // (10^16 + 3/10) rad, reduced with 80 digits of pi
    let q = Q::from_i64(100_000_000_000_000_003) / Q::from_i64(10);
    assert!((reduced_angle(&q) - 2.547_425_249_162_366_3).abs() < 1e-15);
    let twist = |alpha: &str| {
        let src = format!(
            "chain Arm {{ convention: distal; columns: theta, d, a, alpha; joints {{ revolute q1; }} \
             table {{ q1, 0, 1, {alpha}; }} }}"
        );
        let decl = declared(&src).unwrap();
        codegen::description::urdf::chain_urdf(&decl.chains[0]).unwrap()
    };
    // pi 10^12 + 0.3 is 0.3 rad past a whole number of turns; 10000000000000000.3 is 2.5474
    assert_eq!(twist("pi*10^12 + 0.3"), twist("0.3"));
    assert_eq!(twist("10000000000000000.3"), twist("2.5474252491623663"));
}

// ---- 12: the arm inverse is found at any scale ----

#[test]
fn the_arm_inverse_does_not_depend_on_the_unit_of_length() {
    let src = include_str!("../../generated/models/puma560.dh");
    let defaults = "a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318";
    assert!(src.contains(defaults));
    let inverse_text = |src: &str| {
        let tokens = codegen::expand_declaration(src).unwrap().to_string();
        assert!(
            !tokens.contains("INVERSE_UNAVAILABLE"),
            "{}",
            &tokens[..200]
        );
        let at = tokens.find("INVERSE_TEXT").unwrap();
        tokens[at..at + tokens[at..].find(']').unwrap()].to_string()
    };
    let metres = inverse_text(src);
    for scale in [1e-8, 1e-3, 1e3, 1e8, 1e12] {
        let scaled = format!(
            "a2 = {:e}, a3 = {:e}, d3 = {:e}, d4 = {:e}",
            0.4318 * scale,
            0.0203 * scale,
            0.15005 * scale,
            0.4318 * scale
        );
        assert_eq!(
            inverse_text(&src.replace(defaults, &scaled)),
            metres,
            "{scale}"
        );
    }
}

// ---- 5: the work budget is charged where the time goes ----

/// A chain of `rows` revolute rows whose lengths and twists are `digits`-digit decimals.
fn long_decimals(rows: usize, digits: usize) -> String {
    let mut seed = 7u64;
    let mut decimal = || {
        let mut s = String::from("0.");
        for _ in 0..digits {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            s.push(char::from(b'0' + (seed >> 60) as u8 % 10));
        }
        s
    };
    let joints: Vec<String> = (1..=rows).map(|k| format!("q{k}")).collect();
    let table: Vec<String> = joints
        .iter()
        .map(|q| format!("{q}, {}, {}, {};", decimal(), decimal(), decimal()))
        .collect();
    format!(
        "chain Big {{ convention: distal; columns: theta, d, a, alpha; joints {{ revolute {}; }} \
         table {{ {} }} }}",
        joints.join(", "),
        table.join(" ")
    )
}

#[test]
fn long_numbers_are_charged_to_the_budget() {
    use codegen::cas::limits::{work_spent, MAX_CHAIN_WORK};
    for rows in [6, 12] {
        let before = work_spent();
        let e = codegen::expand_declaration(&long_decimals(rows, 99)).unwrap_err();
        let spent = work_spent() - before;
        assert!(e.message.contains("exceeds its budget"), "{}", e.message);
        // the budget is what stops it: spent up to it (the charge that passes it, of a
        // product then refused before it runs, is counted too)
        assert!(spent <= 2 * MAX_CHAIN_WORK, "{rows} rows: {spent}");
    }
    // short numbers on the same table: expanded
    assert!(codegen::expand_declaration(&long_decimals(3, 6)).is_ok());
    // 400 reciprocals of 90-digit numbers: refused where their sum passes 16,384 bits, after
    // folding about a fortieth of them, not all
    let mut seed = 11u64;
    let mut big = || {
        (0..90)
            .map(|_| {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                char::from(b'1' + (seed >> 60) as u8 % 9)
            })
            .collect::<String>()
    };
    let cell: Vec<String> = (0..400).map(|_| format!("1/{}", big())).collect();
    let src = format!(
        "chain Rec {{ convention: distal; columns: theta, d, a, alpha; joints {{ revolute q1; }} \
         table {{ q1, {}, 1, 0; }} }}",
        cell.join(" + ")
    );
    let e = codegen::expand_declaration(&src).unwrap_err();
    assert!(e.message.contains("more than 16384 bits"), "{}", e.message);
}

dh_macro::dh_chain! {
    // names that are keywords of some Rust edition (written raw in the generated code), a
    // name outside ASCII and `e` (no constant of the expression syntax)
    chain Strange {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { type = 0.5, gen = 0.2, union = 0.1, e = 1, async = 0.3 }
        joints { revolute loop, yield, θ3; prismatic move; }
        table {
            loop, type, gen, pi/2;
            yield, async, union, 0;
            θ3, 0, e, 0;
            0, move, 0, 0;
        }
    }
}

/// A chain named with Rust's reserved words and a name outside ASCII compiles (it is in this
/// file) and runs.
#[test]
fn names_rust_reserves_compile_and_run() {
    let p = StrangeParams::default();
    let q = [0.1, 0.2, 0.3, 0.4];
    let t = Strange::transform(&q, &p);
    assert_eq!(t[(3, 3)], 1.0);
    assert!((t.fixed_view::<3, 3>(0, 0).determinant() - 1.0).abs() < 1e-12);
    let j = Strange::jacobian(&q, &p);
    assert!(j.iter().all(|x| x.is_finite()));
    assert_eq!(Strange::JOINTS, ["loop", "yield", "θ3", "move"]);
}
