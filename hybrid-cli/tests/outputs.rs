//! The `hybrid` command's files: the paper's figures and trajectory, `show`'s pictures, URDF
//! and MJCF, each written whole or not at all (a folder that cannot be written, a full disk,
//! a blocked name).
#![forbid(unsafe_code)]

mod common;

use common::*;
use dh_runtime::{ForwardBranch, InverseBranch};
use generated::hybrid::{Hybrid, HybridParams};
use std::path::Path;
use std::process::Command;

use article::designs::EQ69_ACTIVE as EQ_69;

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
