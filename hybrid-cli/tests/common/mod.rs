//! What the tests of the `hybrid` command share: running it, reading its JSON, scratch
//! folders, and reading the files it writes.
#![allow(dead_code)] // each test file uses some of these

use dh_runtime::nalgebra;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The actives of Eq. 69, as `--active` takes them.
pub const ACTIVE: &str = "theta2=1.0471975511965976,L2=49,L3=81,L4=60,L5=59,L6=70";

pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybrid"))
        .args(args)
        .output()
        .expect("the hybrid binary runs")
}

pub fn ok_json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// The standard output of a run that succeeds.
pub fn ok_stdout(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// Fails with a message containing `want` and a non-zero exit.
pub fn fails_with(args: &[&str], want: &str) {
    let out = run(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(want), "{args:?}: `{err}` lacks `{want}`");
}

pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hybrid-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

pub fn pose_arg(t: &nalgebra::Matrix4<f64>) -> String {
    (0..12)
        .map(|k| format!("{:?}", t[(k / 4, k % 4)]))
        .collect::<Vec<_>>()
        .join(",")
}

pub fn is_png(p: &Path) -> bool {
    std::fs::read(p).is_ok_and(|b| b.starts_with(b"\x89PNG\r\n\x1a\n") && b.len() > 1000)
}

pub fn is_svg(p: &Path) -> bool {
    std::fs::read_to_string(p).is_ok_and(|s| s.contains("<svg") && s.trim_end().ends_with("</svg>"))
}

/// Runs with `input` on standard input.
pub fn run_with_input(args: &[&str], input: &str) -> Output {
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

/// The page position of each labelled point in an SVG that `show` wrote.
pub fn labels(svg: &str) -> Vec<(String, f64, f64)> {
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
