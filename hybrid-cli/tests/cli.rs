//! The `hybrid` command: every subcommand, its JSON against the library, and bad input.
#![forbid(unsafe_code)]

mod common;

use common::*;

use dh_runtime::nalgebra;
use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};
use serde_json::Value;

use article::designs::EQ69_ACTIVE as EQ_69;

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

/// Shards of both levels, run as separate processes and merged, give the single run's
/// optimum exactly (every field of the JSON equal), whatever the shard counts; bad sets of
/// partials are errors that say what is wrong.
#[test]
fn sharded_search_merges_to_the_single_runs_optimum() {
    let dir = std::env::temp_dir().join(format!("hybrid-shards-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let grid = ["--param-steps", "3", "--motion-steps", "3"];
    let with = |extra: &[&str]| -> Vec<String> {
        grid.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let write = |name: &str, args: &[String]| -> String {
        let mut a = vec!["optimize".to_string()];
        a.extend(args.iter().cloned());
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let path = dir.join(name);
        std::fs::write(&path, ok_stdout(&refs)).unwrap();
        path.to_string_lossy().into_owned()
    };
    let mut single = vec!["optimize".to_string()];
    single.extend(with(&["--json"]));
    let single = ok_json(&single.iter().map(String::as_str).collect::<Vec<_>>());
    let lower: Vec<String> = (0..4)
        .map(|k| {
            write(
                &format!("lower{k}.json"),
                &with(&["--shard", &format!("{k}/4")]),
            )
        })
        .collect();
    let mut merge = vec!["merge".to_string()];
    merge.extend(lower.iter().cloned());
    let refs: Vec<&str> = merge.iter().map(String::as_str).collect();
    let merged_lower = dir.join("lower.json");
    std::fs::write(&merged_lower, ok_stdout(&refs)).unwrap();
    let lower_arg = merged_lower.to_string_lossy().into_owned();
    let upper: Vec<String> = (0..3)
        .map(|k| {
            write(
                &format!("upper{k}.json"),
                &with(&["--shard", &format!("{k}/3"), "--lower", &lower_arg]),
            )
        })
        .collect();
    let mut merge = vec!["merge".to_string(), "--json".to_string()];
    merge.extend(upper.iter().cloned());
    let refs: Vec<&str> = merge.iter().map(String::as_str).collect();
    assert_eq!(ok_json(&refs), single);
    // a missing shard, a repeated one, mixed levels, another grid
    fails_with(&["merge", &lower[0], &lower[1], &lower[2]], "missing");
    fails_with(
        &[
            "merge", &lower[0], &lower[0], &lower[1], &lower[2], &lower[3],
        ],
        "twice",
    );
    fails_with(&["merge", &lower[0], &upper[1]], "belong together");
    let other = write(
        "other.json",
        &[
            "--param-steps".into(),
            "2".into(),
            "--shard".into(),
            "1/4".into(),
        ],
    );
    fails_with(&["merge", &lower[0], &other], "space");
    fails_with(&["optimize", "--shard", "4/4"], "0 <= K < N");
    fails_with(
        &[
            "optimize",
            "--param-steps",
            "3",
            "--motion-steps",
            "3",
            "--shard",
            "1/3",
            "--lower",
            &lower[1],
        ],
        "merged lower level",
    );
    fails_with(
        &["optimize", "--shard", "1/3", "--lower", &lower_arg],
        "search space is not this one",
    );
    let _ = std::fs::remove_dir_all(&dir);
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
