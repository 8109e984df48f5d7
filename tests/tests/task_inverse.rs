//! Arms of fewer than six joints, solved on the part of the pose they control: chains no
//! model file describes (a SCARA with its quill up, a planar 3R whose task is found, a planar
//! 2R, a positioning arm, a cylindrical arm of two prismatic joints, a five-axis arm), and the
//! model files' SCARA, palletizer and five-axis arm.
#![forbid(unsafe_code)]

use dh_runtime::nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use dh_runtime::{InverseBranch, InverseOptions, PoseTask, TaskRotation};
use generated::five_axis::{FiveAxis, FiveAxisParams};
use generated::palletizer::{Palletizer, PalletizerParams};
use generated::scara::{Scara, ScaraParams};
use std::f64::consts::PI;
use tests::round_trip::Rng;
use tests::task_round_trip::{rows, task_round_trip, TaskRun};

dh_macro::dh_chain! {
    chain ScaraUp {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { h = 0.4, l1 = 0.45, l2 = 0.35 }
        joints { revolute t1, t2; prismatic z3; revolute t4; }
        table {
            t1, h, l1, 0;
            t2, 0, l2, 0;
            0, z3, 0, 0;
            t4, 0.02, 0, 0;
        }
        task { vx, vy, vz, wz }
        solve inverse;
    }

    chain Planar3 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { l1 = 1.0, l2 = 0.8, l3 = 0.3 }
        joints { revolute a, b, c; }
        table {
            a, 0, l1, 0;
            b, 0, l2, 0;
            c, 0, l3, 0;
        }
        solve inverse;
    }

    chain Planar2 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { l1 = 0.7, l2 = 0.5 }
        joints { revolute a, b; }
        table {
            a, 0, l1, 0;
            b, 0, l2, 0;
        }
        task { vx, vy }
        solve inverse;
    }

    chain Elbow3 {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { d1 = 0.33, d2 = 0.12, a2 = 0.5, a3 = 0.45 }
        joints { revolute q1, q2, q3; }
        table {
            q1, d1, 0,  pi/2;
            q2, d2, a2, 0;
            q3, 0,  a3, 0;
        }
        task { position }
        solve inverse;
    }

    chain Cylindrical {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { h = 0.2 }
        joints { revolute yaw; prismatic lift, reach; }
        table {
            yaw, h,     0, 0;
            0,   lift,  0, -pi/2;
            0,   reach, 0, 0;
        }
        task { position }
        solve inverse;
    }

    chain Pointer {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { d1 = 0.352, a1 = 0.07, a2 = 0.36, d4 = 0.38, d6 = 0.065 }
        joints { revolute q1, q2, q3, q4, q5; }
        table {
            q1, d1, a1, -pi/2;
            q2, 0,  a2, 0;
            q3, 0,  0,  -pi/2;
            q4, d4, 0,  pi/2;
            q5, 0,  0,  -pi/2;
            0,  d6, 0,  0;
        }
        task { position + direction }
        solve inverse;
    }
}

const SAMPLES: usize = 1_000;

/// More than this from a singular set of the task (the smallest singular value of its rows of
/// the Jacobian, lengths over the reach), a start must be found.
const FILTER: f64 = 1e-3;

fn angles<const J: usize>(r: &mut Rng) -> [f64; J] {
    std::array::from_fn(|_| r.range(-PI, PI))
}

fn task(position: [bool; 3], rotation: TaskRotation) -> PoseTask {
    PoseTask { position, rotation }
}

/// At most one miss in 1,000 samples away from the singular sets, and at least `per_pose`
/// solutions per pose on average.
fn check(name: &str, run: &TaskRun, per_pose: f64) {
    eprintln!(
        "{name}: {} samples, {} more than {FILTER:e} from a singular set, {} misses there (worst {:.1e}); {:.2} solutions per pose; the task reproduced to {:.1e}, the whole pose to {:.1e}",
        run.samples,
        run.filtered,
        run.misses,
        run.worst,
        run.solutions as f64 / run.samples as f64,
        run.worst_controlled,
        run.worst_pose
    );
    assert!(run.filtered >= run.samples * 9 / 10, "{name}: {run:?}");
    assert!(run.misses * 1000 <= run.filtered, "{name}: {run:?}");
    assert!(
        run.solutions as f64 >= per_pose * run.samples as f64,
        "{name}: {run:?}"
    );
}

/// The round trip with the default options (every solution reaches the whole pose: the
/// branches whose uncontrolled part differs are unreachable) and with `accept_uncontrolled`
/// (every solution reaches the task; those branches are solved too), each with its least
/// number of solutions per pose.
#[allow(clippy::too_many_arguments)]
fn round_trips<M, S, const J: usize>(
    name: &str,
    (seed, count, reach): (u64, usize, f64),
    task: &PoseTask,
    sample: impl Fn(&mut Rng) -> [f64; J],
    p: &M::Params,
    (reaching, accepting): (f64, f64),
    solve: impl Fn(&Matrix4<f64>, &InverseOptions<J>) -> S,
) where
    M: dh_runtime::Chain<J>,
    S: AsRef<[InverseBranch<J, J>]>,
{
    let strict = InverseOptions::default();
    let run =
        task_round_trip::<M, S, J>(seed, count, (reach, FILTER, false), task, &sample, p, |t| {
            solve(t, &strict)
        });
    check(name, &run, reaching);
    let accept = InverseOptions {
        accept_uncontrolled: true,
        ..InverseOptions::default()
    };
    let run =
        task_round_trip::<M, S, J>(seed, count, (reach, FILTER, true), task, &sample, p, |t| {
            solve(t, &accept)
        });
    check(
        &format!("{name}, uncontrolled part accepted"),
        &run,
        accepting,
    );
}

#[test]
fn a_scara_with_its_quill_up_round_trips_on_position_and_yaw() {
    let p = ScaraUpParams::default();
    let sample = |r: &mut Rng| {
        [
            r.range(-PI, PI),
            r.range(-PI, PI),
            r.range(-0.3, 0.3),
            r.range(-PI, PI),
        ]
    };
    let yaw = task([true; 3], TaskRotation::Yaw);
    // both branches keep the tool vertical: the whole pose is reached on both
    round_trips::<ScaraUp, _, 4>(
        "SCARA, quill up",
        (1, SAMPLES, 0.8),
        &yaw,
        sample,
        &p,
        (1.99, 1.99),
        |t, o| ScaraUp::inverse_with(t, &p, o),
    );
    assert_eq!(ScaraUp::INVERSE_TASK, "position + yaw");
    assert_eq!(ScaraUp::INVERSE_PLAN.task, yaw);
    // the determinant of the controlled rows: the lengths and the elbow's sine
    assert_eq!(ScaraUp::DET_ROWS, ["wz", "vx", "vy", "vz"]);
    assert_eq!(ScaraUp::DET_FACTORS_TEXT, ["l_1", "l_2", "sin(t_2)"]);
}

#[test]
fn a_planar_3r_finds_its_task_and_round_trips() {
    let p = Planar3Params::default();
    let planar = task([true, true, false], TaskRotation::Yaw);
    round_trips::<Planar3, _, 3>(
        "planar 3R",
        (2, SAMPLES, 2.1),
        &planar,
        angles,
        &p,
        (1.99, 1.99),
        |t, o| Planar3::inverse_with(t, &p, o),
    );
    assert_eq!(Planar3::INVERSE_TASK, "vx, vy + yaw");
    assert_eq!(Planar3::DET_ROWS, ["wz", "vx", "vy"]);
}

#[test]
fn a_planar_2r_round_trips_on_its_position() {
    let p = Planar2Params::default();
    let xy = task([true, true, false], TaskRotation::Free);
    // the other elbow reaches the point at another yaw, which the 2R does not control
    round_trips::<Planar2, _, 2>(
        "planar 2R",
        (3, SAMPLES, 1.2),
        &xy,
        angles,
        &p,
        (1.0, 1.99),
        |t, o| Planar2::inverse_with(t, &p, o),
    );
    assert_eq!(Planar2::DET_ROWS, ["vx", "vy"]);
    assert_eq!(Planar2::DET_FACTORS_TEXT, ["l_1", "l_2", "sin(b)"]);
}

#[test]
fn a_positioning_arm_has_four_solutions() {
    let p = Elbow3Params::default();
    let position = task([true; 3], TaskRotation::Free);
    round_trips::<Elbow3, _, 3>(
        "positioning arm",
        (4, SAMPLES, 1.0),
        &position,
        angles,
        &p,
        (1.0, 3.5),
        |t, o| Elbow3::inverse_with(t, &p, o),
    );
    assert_eq!(
        Elbow3::inverse(&Elbow3::transform(&[0.1, 0.2, 0.3], &p), &p)
            .branches()
            .len(),
        4
    );
}

#[test]
fn a_cylindrical_arm_of_two_prismatic_joints_round_trips() {
    let p = CylindricalParams::default();
    let sample = |r: &mut Rng| [r.range(-PI, PI), r.range(-0.5, 0.5), r.range(0.1, 0.9)];
    let position = task([true; 3], TaskRotation::Free);
    round_trips::<Cylindrical, _, 3>(
        "cylindrical arm",
        (5, SAMPLES, 1.0),
        &position,
        sample,
        &p,
        (0.99, 0.99),
        |t, o| Cylindrical::inverse_with(t, &p, o),
    );
}

#[test]
fn a_five_axis_arm_round_trips_on_position_and_direction() {
    let p = PointerParams::default();
    let direction = task([true; 3], TaskRotation::Direction);
    // of the eight, the wrist flips turn the tool about its axis, which the arm does not control
    round_trips::<Pointer, _, 5>(
        "five-axis arm",
        (6, SAMPLES, 0.9),
        &direction,
        angles,
        &p,
        (1.0, 4.0),
        |t, o| Pointer::inverse_with(t, &p, o),
    );
    assert_eq!(Pointer::INVERSE_TASK, "position + direction");
    assert_eq!(Pointer::DET_ROWS, ["wx_end", "wy_end", "vx", "vy", "vz"]);
}

#[test]
fn the_model_files_round_trip() {
    let yaw = task([true; 3], TaskRotation::Yaw);
    let sample = |r: &mut Rng| {
        [
            r.range(-PI, PI),
            r.range(-PI, PI),
            r.range(0.0, 0.3),
            r.range(-PI, PI),
        ]
    };
    let p = ScaraParams::default();
    round_trips::<Scara, _, 4>(
        "SCARA (scara.dh)",
        (7, 10_000, 0.6),
        &yaw,
        sample,
        &p,
        (1.99, 1.99),
        |t, o| Scara::inverse_with(t, &p, o),
    );
    let p = PalletizerParams::default();
    round_trips::<Palletizer, _, 4>(
        "palletizer (palletizer.dh)",
        (8, 10_000, 2.5),
        &yaw,
        angles,
        &p,
        (3.0, 3.0),
        |t, o| Palletizer::inverse_with(t, &p, o),
    );
    let direction = task([true; 3], TaskRotation::Direction);
    let p = FiveAxisParams::default();
    round_trips::<FiveAxis, _, 5>(
        "five-axis arm (five_axis.dh)",
        (9, 10_000, 0.9),
        &direction,
        angles,
        &p,
        (0.999, 4.0),
        |t, o| FiveAxis::inverse_with(t, &p, o),
    );
}

/// `t` with its rotation followed by `r` (a turn in the end frame) or preceded by it.
fn turned(t: &Matrix4<f64>, r: Matrix3<f64>, in_end_frame: bool) -> Matrix4<f64> {
    let mut out = *t;
    let rot: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let turned = if in_end_frame { rot * r } else { r * rot };
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&turned);
    out
}

fn about(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&dh_runtime::nalgebra::Unit::new_normalize(axis), angle).matrix()
}

#[test]
fn a_position_out_of_reach_is_infeasible_on_every_branch_with_its_distance() {
    let p = ScaraUpParams::default();
    let mut t = ScaraUp::transform(&[0.3, 0.4, 0.1, 0.2], &p);
    t[(0, 3)] = 0.7;
    t[(1, 3)] = 0.7;
    let ik = ScaraUp::inverse(&t, &p);
    assert_eq!(ik.solutions().count(), 0);
    // each branch reaches at most the stretched arm's circle, of radius l1 + l2 = 0.8: the
    // point at radius 0.7 sqrt(2) is past it by that much less 0.8 along the radius, whose
    // largest coordinate is that times 1/sqrt(2)
    let past = (0.7 * 2f64.sqrt() - 0.8) / 2f64.sqrt();
    for b in ik.iter() {
        let InverseBranch::Infeasible {
            unknown: "t2",
            distance,
        } = b
        else {
            panic!("{:?}", ik.branches());
        };
        assert!((distance - past).abs() < 1e-12, "{distance} against {past}");
    }
    // with the pose check off, the distance is not measured
    let unchecked = InverseOptions {
        pose_tolerance: f64::INFINITY,
        ..InverseOptions::default()
    };
    let ik = ScaraUp::inverse_with(&t, &p, &unchecked);
    assert!(ik
        .iter()
        .all(|b| matches!(b, InverseBranch::Infeasible { distance, .. } if distance.is_nan())));
}

/// A tilt the SCARA cannot make: the pose is unreachable on every branch, by about the tilt;
/// accepted, the solutions reproduce the position and the yaw, and say how far off the rest
/// is.
#[test]
fn a_tilted_pose_is_unreachable_unless_accepted() {
    let p = ScaraUpParams::default();
    let q = [0.3, 0.9, 0.1, -0.4];
    let reached = ScaraUp::transform(&q, &p);
    for (axis, in_end_frame) in [(Vector3::x(), true), (Vector3::y(), false)] {
        let t = turned(&reached, about(axis, 0.01), in_end_frame);
        let ik = ScaraUp::inverse(&t, &p);
        for b in ik.iter() {
            let InverseBranch::Unreachable { deviation } = b else {
                panic!("{b:?}");
            };
            assert!((0.004..0.02).contains(deviation), "{deviation}");
        }
        let accept = InverseOptions {
            accept_uncontrolled: true,
            ..InverseOptions::default()
        };
        let ik = ScaraUp::inverse_with(&t, &p, &accept)
            .into_result()
            .unwrap();
        assert_eq!(ik.solutions().count(), 2);
        let yaw = task([true; 3], TaskRotation::Yaw);
        for s in ik.solutions() {
            let again = ScaraUp::transform(&s.joints, &p);
            assert!(yaw.controlled_deviation(&rows(&t), &rows(&again)) < 1e-12);
            assert!((0.004..0.02).contains(&s.deviation), "{s:?}");
        }
        // a turn about the end frame's x axis leaves its x axis: the start is a solution
        if in_end_frame {
            let found = ik
                .solutions()
                .any(|s| tests::arm_round_trip::distance(&ScaraUp::REVOLUTE, &s.joints, &q) < 1e-9);
            assert!(found, "{:?}", ik.branches());
        }
    }
}

/// The roll a five-axis arm does not control: off by it, the pose is unreachable; accepted,
/// the start is among the solutions.
#[test]
fn a_five_axis_arm_reports_the_roll_it_does_not_control() {
    let p = PointerParams::default();
    let q = [0.3, -0.6, 0.4, 0.8, 1.0];
    let t = turned(&Pointer::transform(&q, &p), about(Vector3::z(), 0.05), true);
    let ik = Pointer::inverse(&t, &p);
    assert!(ik
        .iter()
        .all(|b| matches!(b, InverseBranch::Unreachable { deviation } if *deviation > 0.02)));
    let accept = InverseOptions {
        accept_uncontrolled: true,
        ..InverseOptions::default()
    };
    let ik = Pointer::inverse_with(&t, &p, &accept);
    let start = ik
        .solutions()
        .find(|s| tests::arm_round_trip::distance(&Pointer::REVOLUTE, &s.joints, &q) < 1e-9)
        .unwrap_or_else(|| panic!("{:?}", ik.branches()));
    assert!(
        start.deviation > 0.02 && start.deviation < 0.06,
        "{start:?}"
    );
}

/// The errors of a task that does not fit the chain, each at its text.
#[test]
fn a_task_that_does_not_fit_is_an_error_at_it() {
    let chain = |task: &str| {
        format!(
            "chain Arm {{ convention: distal; columns: theta, d, a, alpha; \
             joints {{ revolute q1, q2; }} table {{ q1, 0, 1, 0; q2, 0, 1, 0; }} {task} solve inverse; }}"
        )
    };
    // (task, message, the text the error is at: its last occurrence in the declaration)
    let cases = [
        (
            "task { position }",
            "the task controls 3 degrees of freedom and the chain has 2 joints",
            "position",
        ),
        (
            "task { wx, vx }",
            "a serial chain's task controls the yaw (`wz`)",
            "wx",
        ),
        (
            "task { direction, wz }",
            "`direction` (the end frame's z axis) is part of the rotation",
            "direction",
        ),
        ("task { vx, vx }", "`vx` is named twice in the task", "vx"),
        (
            "task { sideways }",
            "unknown task component `sideways`",
            "sideways",
        ),
        ("", "declare the part of the pose it controls", "Arm"),
    ];
    for (task, want, at) in cases {
        let src = chain(task);
        let err = codegen::expand_declaration(&src).unwrap_err();
        assert!(err.message.contains(want), "{task}: {err}");
        assert_eq!(Some(err.offset), src.rfind(at), "{task}: {err}");
    }
    // the yaw of an arm whose end frame's z axis tilts is refused
    let tilted = "chain Tilted { convention: distal; columns: theta, d, a, alpha; \
                  joints { revolute q1, q2; prismatic d3; revolute q4; } \
                  table { q1, 0, 1, 0; q2, 0, 1, pi/2; 0, d3, 0, 0; q4, 0, 0, 0; } \
                  task { position + yaw } solve inverse; }";
    let err = codegen::expand_declaration(tilted).unwrap_err();
    assert!(
        err.message
            .contains("a yaw task needs the end frame's z axis"),
        "{err}"
    );
}

/// At and next to the SCARA's singular sets (the arm stretched, `t2 = 0`, or folded,
/// `t2 = pi`), the start is among the solutions and every solution reaches the pose.
#[test]
fn at_and_near_the_singular_sets_the_start_is_found() {
    let p = ScaraUpParams::default();
    for t2 in [0.0, 1e-12, 1e-6, -1e-9, PI, PI - 1e-9, -PI + 1e-6] {
        let q = [0.4, t2, 0.1, -1.2];
        let t = ScaraUp::transform(&q, &p);
        let ik = ScaraUp::inverse(&t, &p);
        let mut nearest = f64::INFINITY;
        for s in ik.solutions() {
            let off = (ScaraUp::transform(&s.joints, &p) - t).abs().max();
            assert!(off < 1e-9, "t2 = {t2}: {s:?} off by {off:e}");
            nearest = nearest.min(tests::arm_round_trip::distance(
                &ScaraUp::REVOLUTE,
                &s.joints,
                &q,
            ));
        }
        assert!(
            nearest < 1e-5,
            "t2 = {t2}: nearest {nearest:e}, {:?}",
            ik.branches()
        );
    }
}

/// A pose with NaN is not rigid on every branch; one whose x axis is along z has no yaw,
/// and its branches are infeasible at the yaw's joint even where the uncontrolled part is
/// accepted (never a NaN solution or distance).
#[test]
fn a_pose_without_a_yaw_is_infeasible_and_nan_is_not_rigid() {
    let p = ScaraUpParams::default();
    let mut t = ScaraUp::transform(&[0.3, 0.9, 0.1, -0.4], &p);
    let mut broken = t;
    broken[(0, 3)] = f64::NAN;
    let ik = ScaraUp::inverse(&broken, &p);
    assert!(
        ik.iter().all(|b| matches!(b, InverseBranch::NotRigid(_))),
        "{:?}",
        ik.branches()
    );
    // x along z, y along y, z along -x
    let x_up = Matrix3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0);
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(&x_up);
    let accept = InverseOptions {
        accept_uncontrolled: true,
        ..InverseOptions::default()
    };
    for options in [InverseOptions::default(), accept] {
        let ik = ScaraUp::inverse_with(&t, &p, &options);
        for b in ik.iter() {
            match b {
                InverseBranch::Infeasible { unknown: "t4", .. } => {}
                InverseBranch::Unreachable { deviation } if deviation.is_finite() => {}
                other => panic!("{other:?}"),
            }
        }
    }
}
