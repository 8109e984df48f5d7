//! The README's Guarantees that no other test file holds on its own: the special angles the
//! inverse never divides by, `theta = pi`, `T2 = 0`, every branch returned, the trajectory's
//! typed errors, and no `unsafe`, `unwrap` or `expect` on a library path.
#![forbid(unsafe_code)]

use article::trajectory::{follow, reachable_mid_platform, Motion, TrajectoryError};
use dh_runtime::{ForwardBranch, InverseBranch, InverseOptions};
use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::{FRAC_PI_2, PI};
use tests::angle_close;

fn same_joints(a: &[f64; 6], b: &[f64; 6], tol: f64) -> bool {
    (0..5).all(|k| angle_close(a[k], b[k], tol)) && (a[5] - b[5]).abs() <= tol
}

/// "Nothing divides by `s3`, `s4`, `a1` (Eq. 45, 49-51, 64)": at `theta3 = 0, pi`,
/// `theta4 = 0, pi` and `a1 = c3^2 + c2^2 s3^2 = 0` the inverse is finite, reproduces the pose
/// and finds the start.
#[test]
fn the_inverse_does_not_divide_by_s3_s4_or_a1() {
    let p = HybridParams::default();
    let cases = [
        [0.3, 1.0, 0.0, 0.4, 0.5, 55.0],
        [0.3, 1.0, PI, 0.4, 0.5, 55.0],
        [0.3, 1.0, 0.7, 0.0, 0.5, 55.0],
        [0.3, 1.0, 0.7, PI, 0.5, 55.0],
        [0.3, FRAC_PI_2, FRAC_PI_2, 0.4, 0.5, 55.0],
        [-0.8, -FRAC_PI_2, -FRAC_PI_2, 1.2, -0.6, 70.0],
    ];
    for q in cases {
        let t = Hybrid::transform(&q, &p);
        let sols = Hybrid::inverse_with(&t, &p, &InverseOptions::default());
        assert_eq!(sols.branches().len(), 4, "every branch is returned");
        let mut found = false;
        for s in sols.solutions() {
            assert!(
                s.joints.iter().chain(&s.active).all(|x| x.is_finite()),
                "{q:?}"
            );
            assert!(
                (Hybrid::transform(&s.joints, &p) - t).abs().max() < 1e-9,
                "{q:?}"
            );
            found |= same_joints(&s.joints, &q, 1e-9);
        }
        assert!(found, "{q:?}: {:?}", sols.branches());
    }
}

/// "`theta = pi` where a half-angle substitution would divide by zero": the forward solution
/// at `theta1 = theta3 = theta5 = pi` finds the start.
#[test]
fn the_forward_solution_holds_at_theta_equal_pi() {
    let p = HybridParams::default();
    for q in [
        [PI, 1.0, PI, 1.0, PI, 60.0],
        [PI, 1.0, 0.5, -1.0, PI, 60.0],
        [0.2, 1.0, PI, 1.0, 0.3, 60.0],
    ] {
        let a = Hybrid::actives(&q, &p);
        let fk = Hybrid::forward(&a, &p);
        assert_eq!(fk.iter().count(), 16, "every branch is returned");
        let found = fk.iter().any(|b| match b {
            ForwardBranch::Solved(s) => same_joints(s, &q, 1e-9),
            _ => false,
        });
        assert!(found, "{q:?}: {fk:?}");
    }
}

/// "`T2 = 0` frees the upper legs' direction": with `L4 = 0` platform H sits on frame `4_u`,
/// the pose does not fix `theta4`, `theta5`, and the upper branches say so instead of
/// returning NaN.
#[test]
fn t2_zero_leaves_the_upper_direction_free() {
    let p = HybridParams::default();
    let q = [0.3, 1.0, 0.7, 0.4, 0.5, 0.0];
    let t = Hybrid::transform(&q, &p);
    let sols = Hybrid::inverse_with(&t, &p, &InverseOptions::default());
    assert_eq!(sols.branches().len(), 4);
    const UPPER: [&str; 3] = ["theta4", "theta5", "L4"];
    let free = sols
        .iter()
        .filter(|b| match b {
            InverseBranch::Degenerate { unknown } => UPPER.contains(unknown),
            InverseBranch::Coupled(c) => UPPER.contains(&c.free),
            _ => false,
        })
        .count();
    assert!(free >= 2, "{:?}", sols.branches());
    for s in sols.solutions() {
        assert!(s.joints.iter().all(|x| x.is_finite()));
    }
}

/// "The library returns typed errors: ... `TrajectoryError`".
#[test]
fn the_trajectory_errors_are_typed_and_say_when() {
    let p = HybridParams::default();
    let m = reachable_mid_platform(&article::designs::eq72(), &p).unwrap();
    let motion = |distance: f64, speed: f64, rate: f64| Motion {
        mid_platform: m,
        distance,
        legs: vec![-50.0, 100.0],
        speed,
        rate,
    };
    for (speed, rate) in [(0.0, 10.0), (10.0, f64::NAN), (-1.0, 10.0), (1e-9, 1e9)] {
        assert_eq!(
            follow(&motion(50.0, speed, rate), &p, None).err(),
            Some(TrajectoryError::BadTiming),
            "{speed} {rate}"
        );
    }
    // H on the mid-platform (distance 0, so `T2 = 0` at the start): no regular inverse there
    match follow(&motion(0.0, 10.0, 10.0), &p, None) {
        Err(
            e @ (TrajectoryError::Inverse { time, .. } | TrajectoryError::MidPlatform { time }),
        ) => {
            assert_eq!(time, 0.0);
            assert!(e.to_string().starts_with("at t = 0.000 s"), "{e}");
        }
        Err(e) => panic!("{e}"),
        Ok(samples) => panic!("{} samples", samples.len()),
    }
}

/// The library crates' sources outside their tests and doc examples.
fn library_sources() -> Vec<(String, String)> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let mut out = Vec::new();
    let mut dirs: Vec<std::path::PathBuf> = [
        "codegen/src",
        "runtime/src",
        "article/src",
        "dh-macro/src",
        "hybrid-cli/src",
        "generated/src",
        "python/src",
    ]
    .iter()
    .map(|d| std::path::Path::new(root).join(d))
    .collect();
    while let Some(d) = dirs.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                // unit tests sit at the end of a file, behind `#[cfg(test)]`
                let code = text.split("#[cfg(test)]").next().unwrap_or("").to_string();
                out.push((path.display().to_string(), code));
            }
        }
    }
    out
}

/// "No unsafe code in any crate (`#![forbid(unsafe_code)]`), and no `unwrap` or `expect` on a
/// library path a user reaches." One exception, named here: the Python package's interpreter
/// calls its AVX2 build after checking the processor has AVX2 (`#![deny(unsafe_code)]` in
/// that crate, allowed at that call only).
#[test]
fn no_unsafe_and_no_unwrap_on_a_library_path() {
    let sources = library_sources();
    assert!(sources.len() > 40, "{} files", sources.len());
    let mut found = Vec::new();
    for (path, code) in &sources {
        let root = path.ends_with("/lib.rs") || path.ends_with("/main.rs");
        if root && (path.contains("/src/lib.rs") || path.contains("/src/main.rs")) {
            let crate_root = !path.contains("/src/bin/");
            let python = path.contains("/python/src/");
            let denied = if python {
                "#![deny(unsafe_code)]"
            } else {
                "#![forbid(unsafe_code)]"
            };
            if crate_root && !code.contains(denied) {
                found.push(format!("{path}: no #![forbid(unsafe_code)]"));
            }
        }
        for (n, line) in code.lines().enumerate() {
            let line = line.trim_start();
            // doc comments hold examples, which may unwrap
            if line.starts_with("//") {
                continue;
            }
            let dispatch = path.ends_with("python/src/interpreter.rs")
                && line.starts_with("unsafe { run_avx2(program, joints, params, out) };");
            if line.contains(".unwrap()")
                || line.contains(".expect(\"")
                || (line.contains("unsafe {") && !dispatch)
            {
                found.push(format!("{path}:{}: {line}", n + 1));
            }
        }
    }
    assert!(found.is_empty(), "{found:#?}");
}
