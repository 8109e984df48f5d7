//! The command's bounds: numbers outside the computed range, a matrix far from a rotation,
//! batches that stream and keep their good lines, `paper` writing all or nothing, help on a
//! full disk, values that start with a minus sign. Each a clear error or a correct result.
#![forbid(unsafe_code)]

mod common;

use common::*;
use std::process::{Command, Stdio};

const Q: &str = "theta1=0.1,theta2=0.2,theta3=0.3,theta4=0.4,theta5=0.5,L4=60";

#[test]
fn numbers_outside_the_computed_range_are_errors_not_hangs() {
    let range = "outside the range the kinematics is computed in";
    for q in [
        Q.replace("L4=60", "L4=1e-310"),
        Q.replace("L4=60", "L4=1e160"),
        Q.replace("theta3=0.3", "theta3=3e119"),
    ] {
        fails_with(&["singular", "--q", &q], range);
    }
    fails_with(&["singular", "--q", Q, "--params", "L1=1e160"], range);
    fails_with(
        &["fk", "--active", &ACTIVE.replace("L2=49", "L2=1e200")],
        range,
    );
    let far = "1,0,0,1e308,0,1,0,0,0,0,1,0";
    fails_with(&["ik", "--pose", far], range);
    // within the range: a value, not a hang (and an angle of 1e18 rad keeps its fraction)
    let v = ok_json(&[
        "singular",
        "--q",
        &Q.replace("theta3=0.3", "theta3=1e18"),
        "--json",
    ]);
    let legs = v["legs"].as_object().unwrap();
    assert!(
        legs.values().all(|l| l.as_f64().is_some_and(|l| l < 1e3)),
        "{legs:?}"
    );
    // and in a batch the line with the bad value fails alone
    let input = format!("{Q}\n{}\n{Q}\n", Q.replace("L4=60", "L4=1e-310"));
    let out = run_with_input(&["singular", "--batch", "-"], &input);
    let lines: Vec<&str> = std::str::from_utf8(&out.stdout).unwrap().lines().collect();
    assert_eq!(lines.len(), 3, "{lines:?}");
    assert!(lines[1].contains(range) && !lines[0].contains("error"));
}

#[test]
fn an_infinite_condition_number_is_not_undefined() {
    // theta2 = 0: J_eq is defined (J_p regular) but singular (type B): condition infinite
    let v = ok_json(&[
        "singular",
        "--q",
        &Q.replace("theta2=0.2", "theta2=0"),
        "--json",
    ]);
    let c = &v["condition_j_eq"];
    assert!(
        c == "Infinity" || c.as_f64().is_some_and(|c| c > 1e12),
        "{c}"
    );
}

#[test]
fn orthonormalize_refuses_what_is_not_near_a_rotation() {
    let near = "not near a rotation";
    for pose in [
        "0,0,0,10,0,0,0,20,0,0,0,30",
        "1,1,1,10,0,0,0,20,0,0,0,30",
        "1e90,0,0,10,0,1,0,20,0,0,1,30",
    ] {
        fails_with(&["ik", "--pose", pose, "--orthonormalize"], near);
    }
    // printed to four digits it is replaced, and the note says by how much
    let out = run(&[
        "ik",
        "--pose",
        "0.7071,-0.7071,0,10,0.7071,0.7071,0,20,0,0,1,70",
        "--orthonormalize",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("moved by up to") && !err.contains("NaN"),
        "{err}"
    );
}

#[test]
fn a_batch_streams_and_keeps_every_good_line() {
    // a line that is no UTF-8 between good ones: the good ones answered, that one an error
    let mut input = format!("{ACTIVE}\n").into_bytes();
    input.extend_from_slice(b"theta2=\xff\xfe\n");
    input.extend_from_slice(format!("{ACTIVE}\n").as_bytes());
    let mut child = Command::new(env!("CARGO_BIN_EXE_hybrid"))
        .args(["fk", "--batch", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    use std::io::{BufRead, BufReader, Write};
    // streaming: the first answer comes before the input ends
    stdin.write_all(format!("{ACTIVE}\n").as_bytes()).unwrap();
    stdin.flush().unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    out.read_line(&mut first).unwrap();
    assert!(first.contains("joint_solutions"), "{first}");
    stdin.write_all(&input).unwrap();
    drop(stdin);
    let rest: Vec<String> = out.lines().map(Result::unwrap).collect();
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert_eq!(rest.len(), 3, "{rest:?}");
    assert!(rest[0].contains("joint_solutions") && rest[2].contains("joint_solutions"));
    assert!(
        rest[1].contains("\"line\":3") && rest[1].contains("not UTF-8"),
        "{}",
        rest[1]
    );
}

#[test]
fn paper_writes_all_or_nothing() {
    let dir = scratch("paper-blocked");
    // a folder where the trajectory's CSV goes: nothing at all is written
    std::fs::create_dir_all(dir.join("trajectory.csv").join("inside")).unwrap();
    let out = run(&["paper", "--out", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("nothing was written"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "{left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn help_on_a_full_disk_is_a_failure() {
    let Ok(full) = std::fs::File::create("/dev/full") else {
        return;
    };
    for args in [&["--help"][..], &["fk", "--help"][..], &["--version"][..]] {
        let out = Command::new(env!("CARGO_BIN_EXE_hybrid"))
            .args(args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("writing standard output"));
    }
    // help to a reader: as before
    let out = run(&["--help"]);
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("Usage"));
}

#[test]
fn values_that_start_with_a_minus_sign_are_values() {
    let dir = scratch("minus");
    for d in ["-.5", "-1e-300", "-0.5"] {
        let out = run(&[
            "trajectory",
            "--out",
            dir.to_str().unwrap(),
            "--distance",
            d,
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("unexpected argument"), "{d}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn show_prints_a_large_length_briefly() {
    let dir = scratch("show-large");
    let path = dir.join("big.svg");
    let q = Q.replace("L4=60", "L4=1e90");
    let out = run(&["show", "--q", &q, "--out", path.to_str().unwrap()]);
    if out.status.success() {
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.contains("L4 = 1.00e90 cm"),
            "{}",
            &svg[..svg.len().min(400)]
        );
        assert!(!svg.contains("0000000000"));
    } else {
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
