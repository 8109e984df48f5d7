//! The `hybrid` command: every subcommand, its JSON against the library, and bad input.
#![forbid(unsafe_code)]

use dh_runtime::nalgebra;
use dh_runtime::{ForwardBranch, InverseBranch};
use generated::hybrid::{Hybrid, HybridParams};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use article::designs::EQ69_ACTIVE as EQ_69;
const ACTIVE: &str = "theta2=1.0471975511965976,L2=49,L3=81,L4=60,L5=59,L6=70";

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybrid"))
        .args(args)
        .output()
        .expect("the hybrid binary runs")
}

fn ok_json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// Fails with a message containing `want` and a non-zero exit.
fn fails_with(args: &[&str], want: &str) {
    let out = run(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(want), "{args:?}: `{err}` lacks `{want}`");
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hybrid-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn pose_arg(t: &nalgebra::Matrix4<f64>) -> String {
    (0..12)
        .map(|k| format!("{:?}", t[(k / 4, k % 4)]))
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn fk_json_agrees_with_the_library() {
    let v = ok_json(&["fk", "--active", ACTIVE, "--json"]);
    let (lib, lib_poses) = Hybrid::forward_with_poses(&EQ_69, &HybridParams::default());
    let sols = v["joint_solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 16);
    for s in sols {
        let k = s["branch"].as_u64().unwrap() as usize;
        let ForwardBranch::Solved(q) = lib[k] else {
            panic!("branch {k}")
        };
        for (name, i) in [("theta1", 0), ("theta3", 2), ("theta4", 3), ("theta5", 4)] {
            assert!((s[name].as_f64().unwrap() - q[i]).abs() < 1e-12, "{name}");
        }
        assert_eq!(s["pose"].as_u64().map(|x| x as usize), lib_poses.pose_of[k]);
    }
    let poses = v["poses"].as_array().unwrap();
    assert_eq!(poses.len(), lib_poses.count);
    assert_eq!(poses.len(), 8);
    for (p, t) in poses.iter().zip(&lib_poses.poses) {
        for r in 0..4 {
            for c in 0..4 {
                assert!((p["T"][r][c].as_f64().unwrap() - t[(r, c)]).abs() < 1e-12);
            }
        }
    }
    // parameters change the answer the same way in both
    let v = ok_json(&["fk", "--active", ACTIVE, "--params", "h2=28", "--json"]);
    let p = HybridParams {
        h2: 28.0,
        ..HybridParams::default()
    };
    let (_, lib_poses) = Hybrid::forward_with_poses(&EQ_69, &p);
    assert_eq!(v["poses"].as_array().unwrap().len(), lib_poses.count);
}

#[test]
fn ik_json_agrees_with_the_library() {
    let p = HybridParams::default();
    let q = [-2.7628, EQ_69[0], -2.7336, 1.3481, 2.3901, 60.0];
    let t = Hybrid::transform(&q, &p);
    let v = ok_json(&["ik", "--pose", &pose_arg(&t), "--json"]);
    let lib = Hybrid::inverse(&t, &p).into_result().unwrap();
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 4);
    for (s, l) in sols.iter().zip(lib.solutions()) {
        let names = ["theta1", "theta2", "theta3", "theta4", "theta5", "L4"];
        for (name, x) in names.iter().zip(l.joints) {
            assert!((s[name].as_f64().unwrap() - x).abs() < 1e-12, "{name}");
        }
        for (name, x) in ["L2", "L3", "L5", "L6"]
            .iter()
            .zip([1, 2, 4, 5].map(|i| l.active[i]))
        {
            assert!((s[name].as_f64().unwrap() - x).abs() < 1e-12, "{name}");
        }
        assert_eq!(
            s["configuration"].as_u64().unwrap() as usize,
            l.configuration
        );
    }
    assert_eq!(v["configurations"].as_u64(), Some(2));
    let v = ok_json(&[
        "ik",
        "--pose",
        &pose_arg(&t),
        "--negative-lengths",
        "--json",
    ]);
    assert_eq!(v["solutions"].as_array().unwrap().len(), 16);
}

#[test]
fn singular_reports_factors_and_types() {
    let v = ok_json(&[
        "singular",
        "--q",
        "theta1=-2.7628,theta2=1.0472,theta3=-2.7336,theta4=1.3481,theta5=2.3901,L4=60",
        "--json",
    ]);
    assert!(v["type"].is_null());
    assert_eq!(
        v["factors"].as_array().unwrap().len(),
        Hybrid::SINGULARITY_TEXT.len()
    );
    let v = ok_json(&[
        "singular",
        "--q",
        "theta1=-2.7628,theta2=1.0472,theta3=-2.7336,theta4=0,theta5=2.3901,L4=60",
        "--json",
    ]);
    assert_eq!(v["type"], "A");
    let s4 = v["factors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["factor"] == "s_4")
        .unwrap();
    assert_eq!(s4["vanishing"], true);
    assert_eq!(s4["involves"], "joints theta4");
    let v = ok_json(&[
        "singular",
        "--q",
        "theta1=0.3,theta2=1.0,theta3=0.2,theta4=0.5,theta5=1.5707963267948966,L4=60",
        "--json",
    ]);
    assert_eq!(v["type"], "C");
}

#[test]
fn derive_prints_each_format() {
    let text = run(&["derive", "det_Js", "Js"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains(&format!("det J_s = {}", Hybrid::DET_JS_TEXT)));
    assert!(text.contains(&format!("js63 = {}", Hybrid::JACOBIAN_TEXT[32])));
    let latex = run(&["derive", "--format", "latex", "T"]);
    let latex = String::from_utf8_lossy(&latex.stdout);
    assert!(latex.contains(Hybrid::TRANSFORM_LATEX[3]));
    let rust = run(&["derive", "--format", "rust", "Jp", "ik"]);
    let rust = String::from_utf8_lossy(&rust.stdout);
    assert!(rust.contains("pub fn jp("));
    assert!(rust.contains("pub fn inverse_step_1("));
    assert!(rust.trim_end().ends_with('}'));
    fails_with(&["derive", "Jq"], "unknown formula `Jq`");
}

#[test]
fn bad_input_is_a_clear_error() {
    fails_with(
        &["fk", "--active", "theta2=abc,L2=49,L3=81,L4=60,L5=59,L6=70"],
        "`abc` is not a number",
    );
    fails_with(
        &["fk", "--active", "theta2=1,L2=49,L3=81,L4=60,L5=59"],
        "missing L6",
    );
    fails_with(
        &["fk", "--active", &format!("{ACTIVE},L7=3")],
        "unknown key `L7`",
    );
    fails_with(
        &["fk", "--active", ACTIVE, "--params", "h3=1"],
        "unknown key `h3`",
    );
    fails_with(&["fk", "--active", "theta2=1,theta2=2"], "given twice");
    // a pose whose rotation is scaled
    fails_with(
        &["ik", "--pose", "2,0,0,10,0,2,0,10,0,0,2,10"],
        "not a rigid transform",
    );
    fails_with(&["ik", "--pose", "1,0,0"], "expected 12 numbers");
    // a pose out of reach of the limbs' strokes
    let t = Hybrid::transform(
        &[-2.7628, EQ_69[0], -2.7336, 1.3481, 2.3901, 60.0],
        &HybridParams::default(),
    );
    fails_with(
        &["ik", "--pose", &pose_arg(&t), "--limits", "L3=0:50"],
        "out of reach: limb L3",
    );
    fails_with(&["singular", "--q", "theta1=1"], "missing");
    fails_with(&["optimize", "--spread", "2"], "--spread");
}

#[test]
fn unwritable_output_folder_writes_nothing() {
    let dir = scratch("unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let out = file.join("figures");
    fails_with(
        &["trajectory", "--out", out.to_str().unwrap()],
        "cannot create the output folder",
    );
    // a trajectory that fails on the way (the platform through M's origin) writes no file
    let out = dir.join("partial");
    fails_with(
        &[
            "trajectory",
            "--out",
            out.to_str().unwrap(),
            "--distance",
            "0",
        ],
        "at t =",
    );
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

fn is_png(p: &Path) -> bool {
    std::fs::read(p).is_ok_and(|b| b.starts_with(b"\x89PNG\r\n\x1a\n") && b.len() > 1000)
}

fn is_svg(p: &Path) -> bool {
    std::fs::read_to_string(p).is_ok_and(|s| s.contains("<svg") && s.trim_end().ends_with("</svg>"))
}

#[test]
fn trajectory_writes_csv_and_figure_8() {
    let dir = scratch("trajectory");
    let out = run(&[
        "trajectory",
        "--out",
        dir.to_str().unwrap(),
        "--rate",
        "4",
        "--limits",
        "L4=0:65",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    // L4 = |(x, 50, 0)| exceeds 65 where |x| > 41.5: those samples are reported with their time
    assert!(
        stdout.contains("L4 = ") && stdout.contains("outside its limits"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 61); // 150 cm at 10 cm/s, 4 samples/s, both ends
    for r in &rows {
        let v: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(
            (v[1] - v[2]).abs() < 1e-6,
            "commanded {} measured {}",
            v[1],
            v[2]
        );
    }
    assert!(is_png(&dir.join("fig08_trajectory.png")));
    assert!(is_svg(&dir.join("fig08_trajectory.svg")));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn optimize_json_agrees_with_the_library() {
    let v = ok_json(&[
        "optimize",
        "--param-steps",
        "3",
        "--motion-steps",
        "3",
        "--json",
    ]);
    let space = article::design::DesignSpace::around_the_article(0.3, 3, 3);
    let best = article::design::optimize(&space, &|_| {});
    assert!(
        (v["best"]["min_lower"].as_f64().unwrap() - best.min_lower).abs() <= 1e-9 * best.min_lower
    );
    assert!((v["best"]["params"]["L1"].as_f64().unwrap() - best.params.L1).abs() < 1e-12);
    assert_eq!(v["evaluations"].as_u64(), Some(space.evaluations()));
    assert!(v["eq_102"]["min_upper"].is_number());
}

/// `hybrid paper` in release mode (built by this test if needed): the printed tables agree
/// with the library and every figure it names is a valid PNG or SVG.
#[test]
fn paper_prints_the_tables_and_writes_every_figure() {
    // the README's main job as a user runs it: a release build through cargo
    let dir = scratch("paper");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = Command::new(env!("CARGO"))
        .current_dir(&root)
        .args([
            "run",
            "--release",
            "--quiet",
            "--bin",
            "hybrid",
            "--",
            "paper",
            "--out",
        ])
        .arg(&dir)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    // Table III as the library computes it, row by row
    let (lib, lib_poses) = Hybrid::forward_with_poses(&EQ_69, &HybridParams::default());
    for (k, b) in lib.iter().enumerate() {
        let ForwardBranch::Solved(q) = b else {
            panic!()
        };
        let row = format!(
            "  {:>2}  {:>8.4} {:>8.4} {:>8.4} {:>8.4}   {}",
            k + 1,
            q[0],
            q[2],
            q[3],
            q[4],
            lib_poses.pose_of[k].unwrap() + 1
        );
        assert!(stdout.contains(&row), "missing {row}");
    }
    // Table IV likewise
    let t = Hybrid::transform(
        &match lib[article::analysis::worked_example_branch()] {
            ForwardBranch::Solved(q) => q,
            _ => panic!(),
        },
        &HybridParams::default(),
    );
    let ik = Hybrid::inverse(&t, &HybridParams::default())
        .into_result()
        .unwrap();
    for b in ik.iter() {
        let InverseBranch::Solved(s) = b else {
            panic!()
        };
        assert!(stdout.contains(&format!("{:>8.3} {:>8.3}", s.active[1], s.active[2])));
    }
    assert!(stdout.contains(Hybrid::DET_JS_TEXT));
    // every figure named exists and is a valid PNG or SVG
    let named: Vec<&str> = stdout
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with('/') && (l.ends_with(".png") || l.ends_with(".svg")))
        .collect();
    assert_eq!(named.len(), 22, "{named:?}");
    for f in named {
        let p = Path::new(f);
        assert!(
            if f.ends_with(".png") {
                is_png(p)
            } else {
                is_svg(p)
            },
            "{f}"
        );
    }
    // no staging folder is left behind
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with('.')));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_full_disk_is_an_error_and_a_closed_pipe_is_not() {
    use std::process::Stdio;
    // stdout on a full disk: a message and status 1, no panic
    if let Ok(full) = std::fs::File::create("/dev/full") {
        for args in [&["fk", "--active", ACTIVE][..], &["derive"][..]] {
            let out = Command::new(env!("CARGO_BIN_EXE_hybrid"))
                .args(args)
                .stdout(full.try_clone().unwrap())
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
            assert!(err.contains("writing standard output"), "{err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    // a reader that has gone (`| head -1`, `| (exit 0)`): status 0, no panic; the read end is
    // closed before the command writes, so every write meets the closed pipe
    for args in [&["derive"][..], &["fk", "--active", ACTIVE][..]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_hybrid"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn negative_numbers_are_values_not_flags() {
    let dir = scratch("negative-distance");
    let out = run(&[
        "trajectory",
        "--out",
        dir.to_str().unwrap(),
        "--distance",
        "-50",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("fig08_trajectory.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
    fails_with(
        &[
            "singular",
            "--q",
            "theta1=0,theta2=1,theta3=0,theta4=0.2,theta5=0.1,L4=60",
            "--tol",
            "-1",
        ],
        "--tol: -1 is not a non-negative number",
    );
    fails_with(
        &["trajectory", "--speed", "-5"],
        "speed and rate must be positive",
    );
    fails_with(
        &["optimize", "--spread", "-0.2"],
        "--spread: -0.2 must lie strictly between 0 and 1",
    );
}

#[test]
fn derive_in_rust_is_rust() {
    let out = run(&["derive", "--format", "rust"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let file = syn::parse_file(&text).unwrap_or_else(|e| panic!("not Rust: {e}"));
    // one `impl Hybrid` per name, each with the functions of its formula
    let functions = |name: &str| -> Vec<String> {
        let out = run(&["derive", "--format", "rust", name]);
        let file = syn::parse_file(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
        file.items
            .iter()
            .flat_map(|item| match item {
                syn::Item::Impl(i) => i
                    .items
                    .iter()
                    .filter_map(|f| match f {
                        syn::ImplItem::Fn(f) => Some(f.sig.ident.to_string()),
                        _ => None,
                    })
                    .collect(),
                _ => Vec::new(),
            })
            .collect()
    };
    assert_eq!(file.items.len(), 9);
    assert_eq!(functions("det_Jp"), ["det_jp"]);
    assert_eq!(functions("det_Js"), ["det_js"]);
    assert_eq!(functions("singularities"), ["singularity_factors"]);
    assert_eq!(functions("T"), ["transform"]);
}

#[test]
fn a_blocked_result_name_writes_nothing_and_keeps_the_old_files() {
    let dir = scratch("blocked");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("fig08_trajectory.svg").join("inside")).unwrap();
    std::fs::write(dir.join("trajectory.csv"), "old").unwrap();
    let out = run(&["trajectory", "--out", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("fig08_trajectory.svg") && err.contains("nothing was written"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("trajectory.csv")).unwrap(),
        "old"
    );
    assert!(!dir.join("fig08_trajectory.png").exists());
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_output_folder_that_cannot_be_written_fails_before_the_work() {
    let out = run(&["paper", "--out", "/proc/hybrid-nope"]);
    assert!(!out.status.success());
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot create the output folder"));
}

#[test]
fn a_pose_printed_to_four_digits_is_solved_when_asked() {
    // Eq. 70 as the article prints it: the rotation to 4 digits, the translation to 3
    let p = HybridParams::default();
    let q = [-2.7628, EQ_69[0], -2.7336, 1.3481, 2.3901, 60.0];
    let t = Hybrid::transform(&q, &p);
    let printed: Vec<String> = (0..3)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .map(|(r, c)| {
            if c < 3 {
                format!("{:.4}", t[(r, c)])
            } else {
                format!("{:.3}", t[(r, c)])
            }
        })
        .collect();
    let pose = printed.join(",");
    fails_with(&["ik", "--pose", &pose], "--orthonormalize");
    for extra in [
        &["--orthonormalize"][..],
        &["--rigid-tolerance", "1e-3"][..],
    ] {
        let mut args = vec!["ik", "--pose", &pose, "--json"];
        args.extend_from_slice(extra);
        let out = run(&args);
        assert!(
            out.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["solutions"].as_array().unwrap().len(), 4, "{extra:?}");
    }
    let out = run(&["ik", "--pose", &pose, "--orthonormalize"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("nearest rotation matrix"));
    fails_with(
        &["ik", "--pose", &pose, "--rigid-tolerance", "-1"],
        "--rigid-tolerance",
    );
    fails_with(
        &[
            "ik",
            "--pose",
            "-1,0,0,10,0,1,0,10,0,0,1,10",
            "--orthonormalize",
        ],
        "reflection",
    );
}

#[test]
fn the_design_search_says_what_it_cannot_do() {
    // weeks of work is refused with the estimate, before any of it
    fails_with(
        &["optimize", "--param-steps", "200", "--motion-steps", "200"],
        "evaluations of w_m would take about",
    );
    // one grid value is the middle of its range: Eq. 68 itself
    let v = ok_json(&[
        "optimize",
        "--param-steps",
        "1",
        "--motion-steps",
        "3",
        "--json",
    ]);
    let d = HybridParams::default();
    for (k, want) in [
        ("L1", d.L1),
        ("b2", d.b2),
        ("b3x", d.b3x),
        ("b3z", d.b3z),
        ("h1", d.h1),
        ("h2", d.h2),
    ] {
        assert!(
            (v["best"]["params"][k].as_f64().unwrap() - want).abs() < 1e-12,
            "{k}"
        );
    }
    // a motion range no design reaches is an error, not a design with w_m = 0
    fails_with(
        &[
            "optimize",
            "--param-steps",
            "3",
            "--motion-steps",
            "3",
            "--upper-motion",
            "L4=1:2,L5=1:2,L6=1:2",
        ],
        "no design on the grids reaches the whole motion range",
    );
}

#[test]
fn fk_poses_come_as_position_roll_pitch_yaw_and_quaternion() {
    use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
    let v = ok_json(&["fk", "--active", ACTIVE, "--json"]);
    let poses = v["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 8);
    for pose in poses {
        let t: Vec<Vec<f64>> = serde_json::from_value(pose["T"].clone()).unwrap();
        let num = |k: &str, i: usize| pose[k][i].as_f64().unwrap();
        for (i, row) in t.iter().take(3).enumerate() {
            assert_eq!(num("position", i), row[3]);
        }
        let from_rpy = Rotation3::from_euler_angles(num("rpy", 0), num("rpy", 1), num("rpy", 2));
        let q = UnitQuaternion::from_quaternion(Quaternion::new(
            num("quaternion", 0),
            num("quaternion", 1),
            num("quaternion", 2),
            num("quaternion", 3),
        ));
        let from_q = q.to_rotation_matrix();
        for r in 0..3 {
            for c in 0..3 {
                assert!((from_rpy[(r, c)] - t[r][c]).abs() < 1e-12);
                assert!((from_q[(r, c)] - t[r][c]).abs() < 1e-12);
            }
        }
    }
    let text = String::from_utf8(run(&["fk", "--active", ACTIVE]).stdout).unwrap();
    assert_eq!(text.matches("  pose ").count(), 8);
    assert!(text.contains("roll-pitch-yaw") && text.contains("quaternion"));
}

#[test]
fn singular_reports_the_velocity_transmission() {
    let p = HybridParams::default();
    let q = [-2.7628, EQ_69[0], -2.7336, 1.3481, 2.3901, 60.0];
    let arg = |q: &[f64; 6]| {
        format!(
            "theta1={:?},theta2={:?},theta3={:?},theta4={:?},theta5={:?},L4={:?}",
            q[0], q[1], q[2], q[3], q[4], q[5]
        )
    };
    let v = ok_json(&["singular", "--q", &arg(&q), "--json"]);
    let active = Hybrid::actives(&q, &p);
    let j = article::analysis::j_eq(&q, &active, &p).unwrap();
    let w_m = article::analysis::manipulability_si(&q, &active, &p).unwrap();
    assert!(
        (v["det_j_eq"].as_f64().unwrap() - j.determinant()).abs() <= 1e-12 * j.determinant().abs()
    );
    assert!((v["w_m_si"].as_f64().unwrap() - w_m).abs() <= 1e-12 * w_m);
    let s = j.svd(false, false).singular_values;
    let condition = v["condition_j_eq"].as_f64().unwrap();
    assert!((condition - s.max() / s.min()).abs() <= 1e-9 * condition && condition > 1.0);
    // at s4 = 0 (type A) J_eq does not exist
    let mut a = q;
    a[3] = 0.0;
    let v = ok_json(&["singular", "--q", &arg(&a), "--json"]);
    assert!(v["det_j_eq"].is_null() && v["w_m_si"].is_null());
    assert_eq!(v["type"], "A");
}

/// Runs with `input` on standard input.
fn run_with_input(args: &[&str], input: &str) -> Output {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_hybrid"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn batch_input_gives_one_json_line_per_input() {
    let one = ok_json(&["fk", "--active", ACTIVE, "--json"]);
    // ACTIVE in each form a line may take
    let input = format!(
        "{ACTIVE}\n# a comment, then a blank line\n\n1.0471975511965976,49,81,60,59,70\n\
         {{\"theta2\":1.0471975511965976,\"L2\":49,\"L3\":81,\"L4\":60,\"L5\":59,\"L6\":70}}\n\
         [1.0471975511965976,49,81,60,59,70]\n1,2,3\n"
    );
    let dir = scratch("batch");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("actives.txt");
    std::fs::write(&file, &input).unwrap();
    for out in [
        run(&["fk", "--batch", file.to_str().unwrap()]),
        run_with_input(&["fk", "--batch", "-"], &input),
    ] {
        assert_eq!(out.status.code(), Some(1), "one line is bad");
        let lines: Vec<Value> = String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), 5);
        for v in &lines[..4] {
            assert_eq!(v, &one);
        }
        assert_eq!(lines[4]["line"], 7);
        assert!(lines[4]["error"]
            .as_str()
            .unwrap()
            .contains("expected 6 values"));
        assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 5 batch lines failed"));
    }
    let _ = std::fs::remove_dir_all(&dir);
    // poses and configurations from standard input
    let p = HybridParams::default();
    let q = [-2.7628, EQ_69[0], -2.7336, 1.3481, 2.3901, 60.0];
    let t = Hybrid::transform(&q, &p);
    let out = run_with_input(&["ik", "--batch", "-"], &format!("{}\n", pose_arg(&t)));
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v, ok_json(&["ik", "--pose", &pose_arg(&t), "--json"]));
    let out = run_with_input(
        &["singular", "--batch", "-"],
        "0,1,0,0.2,0.1,60\n0,1,0,0,0.1,60\n",
    );
    assert!(out.status.success());
    let kinds: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap()["type"].clone())
        .collect();
    assert_eq!(kinds, [Value::Null, Value::from("A")]);
    fails_with(
        &["fk", "--batch", "/nonexistent/actives"],
        "--batch /nonexistent/actives",
    );
}

#[test]
fn urdf_and_mjcf_write_any_model_and_urdf_refuses_a_closed_loop() {
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/models");
    let out = run(&["urdf", &format!("{models}/puma560.dh")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("<robot name=\"Puma560\">"));
    assert_eq!(text.matches("type=\"continuous\"").count(), 6);
    // into a file in a folder that does not exist yet; the UR5 from its URDF keeps its limits
    let dir = std::env::temp_dir().join(format!("hybrid-urdf-{}", std::process::id()));
    let file = dir.join("deep/ur5.urdf");
    let out = run(&[
        "urdf",
        &format!("{models}/ur5_urdf.dh"),
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(&file).unwrap();
    assert_eq!(written.matches("type=\"revolute\"").count(), 6);
    assert!(written.contains("lower=\"-3.14159265\""));
    let _ = std::fs::remove_dir_all(&dir);
    // what cannot be written says why, with status 1
    let out = run(&["urdf", &format!("{models}/hybrid.dh")]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("URDF describes trees"));
    // the article's manipulator as MJCF by default, the same as from its model file
    let default = run(&["mjcf"]);
    let named = run(&["mjcf", &format!("{models}/hybrid.dh")]);
    assert!(default.status.success() && named.status.success());
    assert_eq!(default.stdout, named.stdout);
    assert!(String::from_utf8_lossy(&default.stdout).contains("<mujoco model=\"Hybrid\">"));
    let out = run(&["urdf", &format!("{models}/puma560.dh"), "--chain", "Nope"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("its chains are Puma560"));
}

/// At `c5 = 0` the pose fixes the actives; `ik` reports them and says `theta4` is free.
#[test]
fn ik_at_c5_zero_reports_the_actives_and_the_free_joint() {
    let p = HybridParams::default();
    let q = [0.4, 1.1, -0.6, 0.9, std::f64::consts::FRAC_PI_2, 55.0];
    let t = Hybrid::transform(&q, &p);
    let active = Hybrid::actives(&q, &p);
    let v = ok_json(&["ik", "--pose", &pose_arg(&t), "--json"]);
    let sols = v["solutions"].as_array().unwrap();
    let start = sols
        .iter()
        .find(|s| (s["L5"].as_f64().unwrap() - active[4]).abs() < 1e-9)
        .expect("the start's actives");
    assert_eq!(start["free"], "theta4");
    for (name, k) in [("L2", 1), ("L3", 2), ("L5", 4), ("L6", 5)] {
        assert!(
            (start[name].as_f64().unwrap() - active[k]).abs() < 1e-9,
            "{name}"
        );
    }
    let out = run(&["ik", "--pose", &pose_arg(&t)]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("theta4 free: any value"));
}

/// The page position of each labelled point in an SVG that `show` wrote.
fn labels(svg: &str) -> Vec<(String, f64, f64)> {
    let mut out = Vec::new();
    for part in svg.split("<text ").skip(1) {
        let attr = |name: &str| -> Option<f64> {
            let start = part.find(&format!("{name}=\""))? + name.len() + 2;
            part[start..].split('"').next()?.parse().ok()
        };
        let text = part
            .split('>')
            .nth(1)
            .and_then(|t| t.split('<').next())
            .map(str::trim)
            .unwrap_or("");
        if let (Some(x), Some(y)) = (attr("x"), attr("y")) {
            out.push((text.to_string(), x, y));
        }
    }
    out
}

#[test]
fn show_draws_a_configuration_from_each_view_and_the_trajectory() {
    let dir = scratch("show");
    let p = HybridParams::default();
    let at = |view: &str| -> Vec<(String, f64, f64)> {
        let out = dir.join(format!("{view}.svg"));
        let o = run(&["show", "--view", view, "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        labels(&std::fs::read_to_string(&out).unwrap())
    };
    let find = |l: &[(String, f64, f64)], name: &str| {
        l.iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, x, y)| (*x, *y))
            .unwrap_or_else(|| panic!("{name} is labelled"))
    };
    // B2 = (b2, 0, 0) and B3 = (b3x, 0, b3z): level from the front, apart from above, and
    // with equal scales on the page (to the pixel)
    let front = at("front");
    let (b2, b3) = (find(&front, "B2"), find(&front, "B3"));
    assert!((b2.1 - b3.1).abs() < 1.0, "{b2:?} {b3:?}");
    let top = at("top");
    let (b2, b3) = (find(&top, "B2"), find(&top, "B3"));
    let ratio = (b2.0 - b3.0).abs() / (b2.1 - b3.1).abs();
    let want = (p.b2 - p.b3x).abs() / p.b3z;
    assert!((ratio - want).abs() < 0.05, "{ratio} vs {want}");
    for name in Hybrid::POINTS {
        find(&front, name);
    }
    // PNG, and from actives with a chosen branch; a branch without an assembly is refused
    let png = dir.join("a.png");
    let o = run(&[
        "show",
        "--active",
        ACTIVE,
        "--branch",
        "3",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(is_png(&png));
    let far = "theta2=1.0471975511965976,L2=200,L3=81,L4=60,L5=59,L6=70";
    fails_with(
        &["show", "--active", far, "--out", png.to_str().unwrap()],
        "no assembly",
    );
    fails_with(
        &["show", "--branch", "17", "--out", png.to_str().unwrap()],
        "1 to 16",
    );
    fails_with(
        &["show", "--out", dir.join("a.jpg").to_str().unwrap()],
        ".png, .svg or .gif",
    );
    let q = "theta1=0.1,theta2=1,theta3=0.2,theta4=0.3,theta5=0.4,L4=60";
    let o = run(&[
        "show",
        "--q",
        q,
        "--view",
        "side",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    // the trajectory: a GIF of the frames asked for, or a strip of six
    let gif = dir.join("t.gif");
    let o = run(&[
        "show",
        "--trajectory",
        "--frames",
        "12",
        "--out",
        gif.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&gif).unwrap();
    assert!(bytes.starts_with(b"GIF89a"));
    // one graphic control extension per frame
    let frames = bytes
        .windows(3)
        .filter(|w| w == &[0x21, 0xF9, 0x04])
        .count();
    assert!((12..=13).contains(&frames), "{frames}");
    let strip = dir.join("strip.svg");
    let o = run(&["show", "--trajectory", "--out", strip.to_str().unwrap()]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&strip).unwrap();
    assert_eq!(text.matches("Section 5.3, t =").count(), 6);
    fails_with(
        &[
            "show",
            "--trajectory",
            "--frames",
            "0",
            "--out",
            gif.to_str().unwrap(),
        ],
        "--frames",
    );
}
