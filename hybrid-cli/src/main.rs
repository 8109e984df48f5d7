//! `hybrid`: the article's manipulator from the command line. `hybrid paper` reproduces the
//! article (tables, singularities, figures, trajectory, optimal design); the other commands
//! serve scripting, with `--json` output whose field names are a stable interface.
#![forbid(unsafe_code)]

mod batch;
mod input;
mod output;
mod plot;
mod show;
mod stdout;

use stdout::say;

use article::analysis::{classify, SingularityKind};
use article::design::{self, DesignSpace};
use article::designs::{EQ102 as EQ_102, EQ69_ACTIVE as EQ_69, EQ72_ROWS as EQ_72};
use article::figures;
use clap::{Parser, Subcommand, ValueEnum};
use dh_runtime::{
    CoupledSolution, ForwardBranch, ForwardSolutions, InverseBranch, InverseOptions, Poses,
};
use generated::hybrid::{Hybrid, HybridParams};

/// The forward solutions with their poses.
type Fk = (ForwardSolutions<6, 16>, Poses<16>);
/// The inverse solutions.
type InverseSolutions = dh_runtime::InverseSolutions<6, 6, 16>;
use article::trajectory::{self, Motion};
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The trajectory of Section 5.3 by default: distance from M (cm), speed (cm/s), samples per
/// second (`trajectory`, `show --trajectory` and `paper`).
const SECTION_5_3: (f64, f64, f64) = (50.0, 10.0, 10.0);

#[derive(Parser)]
#[command(
    name = "hybrid",
    version,
    about = "The 6-DOF hybrid manipulator of Modak and Krishna (Robotica, 2023), derived"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the article: Tables III and IV, Eq. 70 and 71, determinants, singularity
    /// conditions, errata, and every figure as PNG and SVG.
    Paper {
        /// Folder for the figures and the trajectory CSV.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Forward kinematics: every joint-space solution and the distinct poses.
    Fk {
        /// theta2=..,L2=..,L3=..,L4=..,L5=..,L6=.. (rad, cm)
        #[arg(long, required_unless_present = "batch")]
        active: Option<String>,
        /// Many actives, one per line of this file (`-`: standard input): key=value text,
        /// six numbers in the order above, or a JSON object or array; one JSON line each.
        #[arg(long, conflicts_with = "active")]
        batch: Option<String>,
        /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
        #[arg(long)]
        params: Option<String>,
        /// Print JSON (the fields the README documents) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Inverse kinematics of the pose of platform H.
    Ik {
        /// r11,r12,r13,px,r21,r22,r23,py,r31,r32,r33,pz
        #[arg(long, allow_hyphen_values = true, required_unless_present = "batch")]
        pose: Option<String>,
        /// Many poses, one per line of this file (`-`: standard input): 12 numbers as for
        /// --pose or a JSON array of them; one JSON line each.
        #[arg(long, conflicts_with = "pose")]
        batch: Option<String>,
        /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
        #[arg(long)]
        params: Option<String>,
        /// Also the solutions with negative limb lengths.
        #[arg(long)]
        negative_lengths: bool,
        /// Active ranges, e.g. L2=30:80,L3=40:100
        #[arg(long)]
        limits: Option<String>,
        /// Accept a rotation whose `R^T R` is off the identity by up to this (a pose printed
        /// to a few digits); the default is 1e-6.
        #[arg(long, default_value_t = dh_runtime::RIGID_TOLERANCE, allow_negative_numbers = true)]
        rigid_tolerance: f64,
        /// Replace the rotation by the nearest rotation matrix (and say how far it moved)
        /// before solving, for a pose printed to a few digits.
        #[arg(long)]
        orthonormalize: bool,
        /// Print JSON (the fields the README documents) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The derived formulas.
    Derive {
        /// text (the article's notation), latex, or rust (the generated functions).
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Any of T, Jp, Js, det_Jp, det_Js, constraints, fk, ik, singularities (all if none).
        names: Vec<String>,
    },
    /// Every singularity factor at a configuration, and its type.
    Singular {
        /// theta1=..,theta2=..,theta3=..,theta4=..,theta5=..,L4=..
        #[arg(long, allow_hyphen_values = true, required_unless_present = "batch")]
        q: Option<String>,
        /// Many configurations, one per line of this file (`-`: standard input): key=value
        /// text, six numbers in the order above, or a JSON object or array; one JSON line each.
        #[arg(long, conflicts_with = "q")]
        batch: Option<String>,
        /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
        #[arg(long)]
        params: Option<String>,
        /// A factor within this of zero vanishes (in its own units, cm^degree).
        #[arg(long, default_value_t = 1e-9, allow_negative_numbers = true)]
        tol: f64,
        /// Print JSON (the fields the README documents) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The translation of Section 5.3, by IK at every sample, verified by FK.
    Trajectory {
        /// Folder for trajectory.csv and Fig. 8.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Perpendicular distance of the plane of motion from platform M, cm.
        #[arg(long, default_value_t = SECTION_5_3.0, allow_negative_numbers = true)]
        distance: f64,
        /// Speed along the path, cm/s.
        #[arg(long, default_value_t = SECTION_5_3.1, allow_negative_numbers = true)]
        speed: f64,
        /// Samples per second.
        #[arg(long, default_value_t = SECTION_5_3.2, allow_negative_numbers = true)]
        rate: f64,
        /// Active ranges, e.g. L2=30:80; a sample outside is reported with its time.
        #[arg(long)]
        limits: Option<String>,
    },
    /// Any model file's serial chain as URDF (for ROS, MoveIt, Pinocchio, PyBullet), on
    /// standard output or into a file; parameters take their declared defaults.
    Urdf {
        /// The model file (`.dh`; a URDF file it names is read beside it).
        model: std::path::PathBuf,
        /// The chain to write, where the file declares several (the first by default).
        #[arg(long)]
        chain: Option<String>,
        /// Write here instead of standard output (the folder is created).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
    /// Any model file's chain as MJCF (MuJoCo), closed loops as `connect` equalities, legs
    /// as ball + slide joints, actives with position actuators.
    Mjcf {
        /// The model file (`.dh`; a URDF file it names is read beside it); the article's
        /// manipulator when none is given.
        model: Option<std::path::PathBuf>,
        /// The chain to write, where the file declares several (the first by default).
        #[arg(long)]
        chain: Option<String>,
        /// Write here instead of standard output (the folder is created).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
    /// A picture of the manipulator (links, legs, platforms, D-H frames) in a configuration,
    /// as PNG, SVG or GIF; with --trajectory, Section 5.3's motion as an animated GIF or, into
    /// a PNG or SVG, a strip of six frames. Without --q or --active: the worked example.
    Show {
        /// The joints theta1=..,theta2=..,theta3=..,theta4=..,theta5=..,L4=.. (rad, cm).
        #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["active", "trajectory"])]
        q: Option<String>,
        /// The actives theta2=..,L2=..,L3=..,L4=..,L5=..,L6=..; the joints are the forward
        /// solution of --branch.
        #[arg(long, allow_hyphen_values = true, conflicts_with = "trajectory")]
        active: Option<String>,
        /// The forward branch (1-16, as `fk` numbers them) for --active; by default the
        /// worked example's assembly mode.
        #[arg(long)]
        branch: Option<usize>,
        /// Show the trajectory of Section 5.3 (with the defaults of `trajectory`).
        #[arg(long)]
        trajectory: bool,
        /// Frames of the animation (evenly spaced samples of the trajectory).
        #[arg(long, default_value_t = 51)]
        frames: usize,
        /// Where the picture is seen from.
        #[arg(long, value_enum, default_value_t = show::View::Iso)]
        view: show::View,
        /// The file to write: .png, .svg or .gif (its folder is created).
        #[arg(long, default_value = "hybrid.png")]
        out: PathBuf,
        /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
        #[arg(long)]
        params: Option<String>,
    },
    /// The optimal design of Section 7 (Eq. 99-101), beside the article's Eq. 102.
    Optimize {
        /// Parameters range over ±spread around Eq. 68.
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
        spread: f64,
        /// Grid values per parameter.
        #[arg(long, default_value_t = 11)]
        param_steps: usize,
        /// Explicit parameter ranges instead of ±spread, e.g. L1=40:70,h2=20:35 (cm).
        #[arg(long)]
        param_ranges: Option<String>,
        /// Grid values per active joint of the motion range.
        #[arg(long, default_value_t = 15)]
        motion_steps: usize,
        /// The lower motion range, theta2=lo:hi,L2=lo:hi,L3=lo:hi (defaults in the README).
        #[arg(long)]
        lower_motion: Option<String>,
        /// The upper motion range, L4=lo:hi,L5=lo:hi,L6=lo:hi.
        #[arg(long)]
        upper_motion: Option<String>,
        /// Print JSON (the fields the README documents) instead of text.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Latex,
    Rust,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Paper { out } => paper(&out),
        Command::Fk {
            active,
            batch,
            params,
            json,
        } => match batch {
            Some(source) => each_line(&source, |line| {
                let active = batch::as_key_values(line, &Hybrid::ACTIVE)?;
                let a = input::all_keys("--active", &active, &Hybrid::ACTIVE)?;
                let p = input::params(params.as_deref())?;
                Ok(fk_json(&Hybrid::forward_with_poses(&a, &p)))
            }),
            None => fk(
                active.as_deref().unwrap_or_default(),
                params.as_deref(),
                json,
            ),
        },
        Command::Ik {
            pose,
            batch,
            params,
            negative_lengths,
            limits,
            rigid_tolerance,
            orthonormalize,
            json,
        } => {
            let request = IkRequest {
                pose: pose.as_deref().unwrap_or_default(),
                params: params.as_deref(),
                negative_lengths,
                limits: limits.as_deref(),
                rigid_tolerance,
                orthonormalize,
                json,
            };
            match batch {
                Some(source) => each_line(&source, |line| {
                    let pose = batch::as_pose(line)?;
                    let one = IkRequest {
                        pose: &pose,
                        ..request
                    };
                    Ok(ik_json(&solve_ik(&one)?))
                }),
                None => ik(&request),
            }
        }
        Command::Derive { format, names } => derive(format, &names),
        Command::Singular {
            q,
            batch,
            params,
            tol,
            json,
        } => match batch {
            Some(source) => each_line(&source, |line| {
                let q = batch::as_key_values(line, &Hybrid::JOINTS)?;
                Ok(singular_report(&q, params.as_deref(), tol)?.json())
            }),
            None => singular(
                q.as_deref().unwrap_or_default(),
                params.as_deref(),
                tol,
                json,
            ),
        },
        Command::Trajectory {
            out,
            distance,
            speed,
            rate,
            limits,
        } => trajectory_command(&out, distance, speed, rate, limits.as_deref()).map(|_| ()),
        Command::Urdf { model, chain, out } => export(
            Some(&model),
            chain.as_deref(),
            out.as_deref(),
            codegen::emit::urdf::chain_urdf,
        ),
        Command::Mjcf { model, chain, out } => {
            export(model.as_deref(), chain.as_deref(), out.as_deref(), |d| {
                codegen::emit::mjcf::chain_mjcf(d, 100.0, 1e3)
            })
        }
        Command::Show {
            q,
            active,
            branch,
            trajectory,
            frames,
            view,
            out,
            params,
        } => {
            let request = ShowRequest {
                q: q.as_deref(),
                active: active.as_deref(),
                branch,
                trajectory,
                frames,
                view,
                params: params.as_deref(),
            };
            show_command(&out, &request)
        }
        Command::Optimize {
            spread,
            param_steps,
            param_ranges,
            motion_steps,
            lower_motion,
            upper_motion,
            json,
        } => {
            let ranges = [
                param_ranges.as_deref(),
                lower_motion.as_deref(),
                upper_motion.as_deref(),
            ];
            optimize(spread, param_steps, motion_steps, ranges, json).map(|_| ())
        }
    };
    match result.and_then(|()| stdout::finish()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // stderr may be gone too: nothing more to say then
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn print_json(v: &Value) {
    say!("{}", serde_json::to_string_pretty(v).unwrap_or_default());
}

fn params_json(p: &HybridParams) -> Value {
    json!({"L1": p.L1, "b2": p.b2, "b3x": p.b3x, "b3z": p.b3z, "h1": p.h1, "h2": p.h2})
}

/// A pose as position, roll-pitch-yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`, rad) and unit
/// quaternion `[w, x, y, z]`.
fn pose_parts(t: &dh_runtime::nalgebra::Matrix4<f64>) -> ([f64; 3], [f64; 3], [f64; 4]) {
    use dh_runtime::nalgebra::{Matrix3, Rotation3, UnitQuaternion};
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let rotation = Rotation3::from_matrix_unchecked(r);
    let (roll, pitch, yaw) = rotation.euler_angles();
    let q = UnitQuaternion::from_rotation_matrix(&rotation);
    (
        [t[(0, 3)], t[(1, 3)], t[(2, 3)]],
        [roll, pitch, yaw],
        [q.w, q.i, q.j, q.k],
    )
}

fn rows(t: &dh_runtime::nalgebra::Matrix4<f64>) -> Value {
    json!((0..4)
        .map(|r| (0..4).map(|c| t[(r, c)]).collect::<Vec<f64>>())
        .collect::<Vec<_>>())
}

// ---- fk ----

fn fk_json(fk: &Fk) -> Value {
    let mut solutions = Vec::new();
    let mut failed = Vec::new();
    for (k, b) in fk.0.iter().enumerate() {
        match b {
            ForwardBranch::Solved(q) => solutions.push(json!({
                "branch": k,
                "theta1": q[0], "theta3": q[2], "theta4": q[3], "theta5": q[4],
                "pose": fk.1.pose_of[k],
            })),
            ForwardBranch::Infeasible { unknown } => failed.push(json!({
                "branch": k, "reason": "infeasible", "unknown": unknown})),
            ForwardBranch::Degenerate { unknown } => failed.push(json!({
                "branch": k, "reason": "degenerate", "unknown": unknown})),
            ForwardBranch::NotFinite { unknown } => failed.push(json!({
                "branch": k, "reason": "not finite", "unknown": unknown})),
            ForwardBranch::OutOfRange { unknown, value } => failed.push(json!({
                "branch": k, "reason": "out of range", "unknown": unknown, "value": value})),
        }
    }
    let poses: Vec<Value> =
        fk.1.distinct()
            .iter()
            .map(|t| {
                let (position, rpy, quaternion) = pose_parts(t);
                json!({"T": rows(t), "position": position, "rpy": rpy, "quaternion": quaternion})
            })
            .collect();
    json!({"joint_solutions": solutions, "failed_branches": failed, "poses": poses})
}

fn fk(active: &str, params: Option<&str>, as_json: bool) -> Result<(), String> {
    let a = input::all_keys("--active", active, &Hybrid::ACTIVE)?;
    let p = input::params(params)?;
    let fk = Hybrid::forward_with_poses(&a, &p);
    if as_json {
        print_json(&fk_json(&fk));
    } else {
        print_forward(&fk);
    }
    Ok(())
}

fn print_forward(fk: &Fk) {
    say!(
        "  {:>2}  {:>8} {:>8} {:>8} {:>8}   pose",
        "i",
        "theta1",
        "theta3",
        "theta4",
        "theta5"
    );
    for (k, b) in fk.0.iter().enumerate() {
        match b {
            ForwardBranch::Solved(q) => say!(
                "  {:>2}  {:>8.4} {:>8.4} {:>8.4} {:>8.4}   {}",
                k + 1,
                q[0],
                q[2],
                q[3],
                q[4],
                fk.1.pose_of[k].map_or(0, |i| i + 1)
            ),
            ForwardBranch::Infeasible { unknown } => {
                say!("  {:>2}  no real solution for {unknown}", k + 1)
            }
            ForwardBranch::Degenerate { unknown } => say!(
                "  {:>2}  {unknown} is not determined (degenerate step)",
                k + 1
            ),
            ForwardBranch::NotFinite { unknown } => say!(
                "  {:>2}  {unknown}: the step overflows (an input beyond about 1e150)",
                k + 1
            ),
            ForwardBranch::OutOfRange { unknown, value } => say!(
                "  {:>2}  {unknown} = {value:.4} is outside its limits",
                k + 1
            ),
        }
    }
    say!("  {} distinct poses", fk.1.count);
    for (k, t) in fk.1.distinct().iter().enumerate() {
        let (p, rpy, q) = pose_parts(t);
        say!(
            "  pose {}: position ({:.4}, {:.4}, {:.4}) cm, roll-pitch-yaw ({:.4}, {:.4}, {:.4}) rad, quaternion ({:.4}, {:.4}, {:.4}, {:.4})",
            k + 1,
            p[0], p[1], p[2], rpy[0], rpy[1], rpy[2], q[0], q[1], q[2], q[3]
        );
    }
}

// ---- ik ----

fn ik_json(s: &InverseSolutions) -> Value {
    let mut solutions = Vec::new();
    let mut rejected = Vec::new();
    for (k, b) in s.iter().enumerate() {
        match b {
            InverseBranch::Solved(x)
            | InverseBranch::Coupled(CoupledSolution { solution: x, .. }) => {
                let [t1, t2, t3, t4, t5, l4] = x.joints;
                let [_, l2, l3, _, l5, l6] = x.active;
                let free = match b {
                    InverseBranch::Coupled(c) => Value::from(c.free),
                    _ => Value::Null,
                };
                solutions.push(json!({
                    "theta1": t1, "theta2": t2, "theta3": t3, "L2": l2, "L3": l3,
                    "theta4": t4, "theta5": t5, "L4": l4, "L5": l5, "L6": l6,
                    "configuration": x.configuration, "free": free,
                }));
            }
            InverseBranch::Degenerate { unknown } => rejected.push(json!({
                "branch": k, "reason": "degenerate", "unknown": unknown})),
            InverseBranch::OutOfRange { active, value } => rejected.push(json!({
                "branch": k, "reason": "out of range", "active": active, "value": value})),
            InverseBranch::Unreachable { deviation } => rejected.push(json!({
                "branch": k, "reason": "unreachable", "deviation": deviation})),
            InverseBranch::NotRigid(d) => rejected.push(json!({
                "branch": k, "reason": "not rigid", "defect": d.to_string()})),
            InverseBranch::Infeasible { unknown } => rejected.push(json!({
                "branch": k, "reason": "infeasible", "unknown": unknown})),
        }
    }
    json!({"solutions": solutions, "rejected_branches": rejected, "configurations": s.configurations()})
}

/// What `hybrid ik` was asked.
#[derive(Clone, Copy)]
struct IkRequest<'a> {
    pose: &'a str,
    params: Option<&'a str>,
    negative_lengths: bool,
    limits: Option<&'a str>,
    rigid_tolerance: f64,
    orthonormalize: bool,
    json: bool,
}

/// The nearest rotation matrix to `t`'s rotation (`U V^T` of its singular value
/// decomposition), and how far the entries moved; a reflection is refused.
fn orthonormalized(
    t: &dh_runtime::nalgebra::Matrix4<f64>,
) -> Result<(dh_runtime::nalgebra::Matrix4<f64>, f64), String> {
    use dh_runtime::nalgebra::Matrix3;
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let svd = r.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err("the rotation has no singular value decomposition (a non-finite entry)".into());
    };
    let nearest = u * v_t;
    if nearest.determinant() < 0.0 {
        return Err("the rotation is a reflection (determinant -1): no rotation is near it".into());
    }
    let moved = (nearest - r).abs().max();
    let mut out = *t;
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&nearest);
    Ok((out, moved))
}

/// The inverse kinematics of a request.
fn solve_ik(req: &IkRequest) -> Result<InverseSolutions, String> {
    let mut t = input::pose(req.pose)?;
    let p = input::params(req.params)?;
    if !(req.rigid_tolerance.is_finite() && req.rigid_tolerance >= 0.0) {
        return Err(format!(
            "--rigid-tolerance: {} is not a non-negative number",
            req.rigid_tolerance
        ));
    }
    if req.orthonormalize {
        let (nearest, moved) = orthonormalized(&t)?;
        t = nearest;
        let _ = writeln!(
            std::io::stderr(),
            "note: the rotation was replaced by the nearest rotation matrix (entries moved by up to {moved:.1e})"
        );
    }
    let options = InverseOptions {
        negative_lengths: req.negative_lengths,
        limits: input::limits(req.limits)?,
        rigid_tolerance: req.rigid_tolerance,
        ..InverseOptions::default()
    };
    Hybrid::inverse_with(&t, &p, &options)
        .into_result()
        .map_err(|e| match e {
            dh_runtime::InverseError::NotRigid(_) => format!(
                "{e}; a pose printed to a few digits is accepted with --orthonormalize or a \
                 larger --rigid-tolerance"
            ),
            e => e.to_string(),
        })
}

fn ik(req: &IkRequest) -> Result<(), String> {
    let s = solve_ik(req)?;
    if req.json {
        print_json(&ik_json(&s));
    } else {
        print_inverse(&s);
    }
    Ok(())
}

/// Runs `one` on every line of the batch `source`, printing one compact JSON line per input
/// (`{"line": n, "error": ...}` for one that fails); fails when any line did.
fn each_line(source: &str, one: impl Fn(&str) -> Result<Value, String>) -> Result<(), String> {
    let lines = batch::lines(source)?;
    let mut failed = 0;
    for (n, line) in &lines {
        let v = one(line).unwrap_or_else(|e| {
            failed += 1;
            json!({"line": n, "error": e})
        });
        say!("{}", serde_json::to_string(&v).unwrap_or_default());
    }
    if failed > 0 {
        return Err(format!(
            "{failed} of {} batch lines failed (see their `error`)",
            lines.len()
        ));
    }
    Ok(())
}

fn print_inverse(s: &InverseSolutions) {
    say!(
        "  {:>2}  {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}  config",
        "i",
        "theta1",
        "theta2",
        "theta3",
        "L2",
        "L3",
        "theta4",
        "theta5",
        "L4",
        "L5",
        "L6"
    );
    for (k, b) in s.iter().enumerate() {
        match b {
            InverseBranch::Solved(x)
            | InverseBranch::Coupled(CoupledSolution { solution: x, .. }) => {
                let [t1, t2, t3, t4, t5, l4] = x.joints;
                let [_, l2, l3, _, l5, l6] = x.active;
                let free = match b {
                    InverseBranch::Coupled(c) => format!("  ({} free: any value)", c.free),
                    _ => String::new(),
                };
                say!(
                    "  {:>2}  {t1:>8.4} {t2:>8.4} {t3:>8.4} {l2:>8.3} {l3:>8.3} {t4:>8.4} {t5:>8.4} {l4:>8.3} {l5:>8.3} {l6:>8.3}  {}{free}",
                    k + 1,
                    x.configuration + 1
                );
            }
            InverseBranch::Degenerate { unknown } => {
                say!("  {:>2}  {unknown} is not determined by the pose", k + 1)
            }
            InverseBranch::OutOfRange { active, value } => {
                say!(
                    "  {:>2}  needs {active} = {value:.4}, outside its limits",
                    k + 1
                )
            }
            InverseBranch::Unreachable { deviation } => {
                say!(
                    "  {:>2}  cannot reach the pose (off by {deviation:.3e})",
                    k + 1
                )
            }
            InverseBranch::NotRigid(d) => say!("  {:>2}  the pose is not rigid: {d}", k + 1),
            InverseBranch::Infeasible { unknown } => {
                say!("  {:>2}  no real {unknown}: out of reach", k + 1)
            }
        }
    }
    say!("  {} distinct configurations", s.configurations());
}

// ---- derive ----

const NAMES: [&str; 9] = [
    "T",
    "Jp",
    "Js",
    "det_Jp",
    "det_Js",
    "constraints",
    "fk",
    "ik",
    "singularities",
];

/// The source of a generated function, with its doc comment.
fn rust_source(name: &str) -> String {
    const SOURCE: &str = generated::sources::HYBRID;
    let head = format!("pub fn {name}(");
    let lines: Vec<&str> = SOURCE.lines().collect();
    let Some(start) = lines.iter().position(|l| l.trim_start().starts_with(&head)) else {
        return String::new();
    };
    let indent = lines[start].len() - lines[start].trim_start().len();
    // its attributes and documentation: `///` lines, `#[...]`, and a `/** ... */` block whole
    let mut first = start;
    while first > 0 {
        let l = lines[first - 1].trim_start();
        if l.starts_with("///") || l.starts_with("#[") {
            first -= 1;
        } else if l.ends_with("*/") {
            let opening = (0..first)
                .rev()
                .find(|&k| lines[k].trim_start().starts_with("/*"));
            match opening {
                Some(k) => first = k,
                None => break,
            }
        } else {
            break;
        }
    }
    let close = format!("{}}}", " ".repeat(indent));
    let end = (start..lines.len())
        .find(|&i| lines[i] == close)
        .unwrap_or(lines.len() - 1);
    lines[first..=end].join("\n")
}

/// `hybrid urdf MODEL` / `hybrid mjcf MODEL`: the chain written by `write`.
fn export(
    model: Option<&std::path::Path>,
    chain: Option<&str>,
    out: Option<&std::path::Path>,
    write: impl Fn(&codegen::model::ChainDecl) -> Result<String, String>,
) -> Result<(), String> {
    // the article's manipulator, as the build step compiled it, when no file is named
    const HYBRID: &str = include_str!("../../generated/models/hybrid.dh");
    let (src, model) = match model {
        Some(m) => (
            std::fs::read_to_string(m).map_err(|e| format!("{}: {e}", m.display()))?,
            m,
        ),
        None => (HYBRID.to_string(), std::path::Path::new("hybrid.dh")),
    };
    let dir = model.parent().unwrap_or(std::path::Path::new("."));
    let load = codegen::model::read_relative_to(dir);
    let decl = codegen::model::parse_declaration_with(&src, &load)
        .map_err(|e| format!("{}:{}:{}: {}", model.display(), e.line, e.column, e.message))?;
    let names: Vec<&str> = decl.chains.iter().map(|c| c.name.value.as_str()).collect();
    let chosen = match chain {
        None => decl.chains.first(),
        Some(n) => decl.chains.iter().find(|c| c.name.value == n),
    }
    .ok_or_else(|| {
        format!(
            "{} declares no chain `{}`; its chains are {}",
            model.display(),
            chain.unwrap_or(""),
            names.join(", ")
        )
    })?;
    let text = write(chosen).map_err(|e| format!("chain `{}`: {e}", chosen.name.value))?;
    match out {
        None => {
            say!("{}", text.trim_end());
            Ok(())
        }
        Some(path) => {
            if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent)
                    .map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
        }
    }
}

fn derive(format: Format, names: &[String]) -> Result<(), String> {
    for n in names {
        if !NAMES.contains(&n.as_str()) {
            return Err(format!(
                "unknown formula `{n}`; the names are {}",
                NAMES.join(", ")
            ));
        }
    }
    let chosen: Vec<&str> = if names.is_empty() {
        NAMES.to_vec()
    } else {
        names.iter().map(String::as_str).collect()
    };
    let latex = matches!(format, Format::Latex);
    let pick = |t: &'static [&'static str], l: &'static [&'static str]| if latex { l } else { t };
    for name in chosen {
        if let Format::Rust = format {
            // Rust: a comment for the name, the functions in an `impl` block as generated
            say!("// {name}");
            let fns: Vec<String> = match name {
                "T" => vec!["transform".into()],
                "Jp" => vec!["jp".into()],
                "Js" => vec!["jacobian".into()],
                "det_Jp" => vec!["det_jp".into()],
                "det_Js" => vec!["det_js".into()],
                "singularities" => vec!["singularity_factors".into()],
                "constraints" => vec!["constraints".into()],
                "fk" => (1..=Hybrid::FORWARD_STEPS.len())
                    .map(|k| format!("forward_step_{k}"))
                    .collect(),
                _ => (1..=Hybrid::INVERSE_STEPS)
                    .map(|k| format!("inverse_step_{k}"))
                    .collect(),
            };
            say!("impl Hybrid {{");
            for f in fns {
                say!("{}\n", rust_source(&f));
            }
            say!("}}\n");
            continue;
        }
        say!("# {name}");
        match name {
            "T" => {
                for (k, f) in pick(&Hybrid::TRANSFORM_TEXT, &Hybrid::TRANSFORM_LATEX)
                    .iter()
                    .enumerate()
                {
                    say!("t{}{} = {f}", k / 4 + 1, k % 4 + 1);
                }
            }
            "Jp" => {
                for (k, f) in pick(&Hybrid::JP_TEXT, &Hybrid::JP_LATEX).iter().enumerate() {
                    say!("jp{}{} = {f}", k / 6 + 1, k % 6 + 1);
                }
            }
            "Js" => {
                for (k, f) in pick(&Hybrid::JACOBIAN_TEXT, &Hybrid::JACOBIAN_LATEX)
                    .iter()
                    .enumerate()
                {
                    say!("js{}{} = {f}", k / 6 + 1, k % 6 + 1);
                }
            }
            "det_Jp" => say!(
                "det J_p = {}",
                if latex {
                    Hybrid::DET_JP_LATEX
                } else {
                    Hybrid::DET_JP_TEXT
                }
            ),
            "det_Js" => say!(
                "det J_s = {}",
                if latex {
                    Hybrid::DET_JS_LATEX
                } else {
                    Hybrid::DET_JS_TEXT
                }
            ),
            "constraints" => {
                for (l, f) in Hybrid::LEGS.iter().zip(Hybrid::CONSTRAINTS_TEXT) {
                    say!("|{l}|^2 - {l}^2 = {f}");
                }
            }
            "fk" => {
                for f in pick(&Hybrid::FORWARD_TEXT, &Hybrid::FORWARD_LATEX) {
                    say!("{f}");
                }
            }
            "ik" => {
                for f in pick(
                    &Hybrid::INVERSE_RELATIONS_TEXT,
                    &Hybrid::INVERSE_RELATIONS_LATEX,
                )
                .iter()
                .chain(pick(&Hybrid::INVERSE_TEXT, &Hybrid::INVERSE_LATEX))
                {
                    say!("{f}");
                }
            }
            _ => {
                for (f, kind) in pick(&Hybrid::SINGULARITY_TEXT, &Hybrid::SINGULARITY_LATEX)
                    .iter()
                    .zip(Hybrid::SINGULARITY_TYPES)
                {
                    say!("type {kind}: {f} = 0");
                }
            }
        }
        say!();
    }
    Ok(())
}

// ---- singular ----

/// What `singular` reports at a configuration.
struct SingularReport {
    r: article::analysis::SingularityReport,
    kind: Option<&'static str>,
    /// `det J_eq` and its condition number, where `J_p` is regular.
    velocity: Option<(f64, f64)>,
    w_m: Option<f64>,
    tol: f64,
}

fn singular_report(q: &str, params: Option<&str>, tol: f64) -> Result<SingularReport, String> {
    if !(tol >= 0.0 && tol.is_finite()) {
        return Err(format!("--tol: {tol} is not a non-negative number"));
    }
    let q = input::all_keys("--q", q, &Hybrid::JOINTS)?;
    let p = input::params(params)?;
    let active = Hybrid::actives(&q, &p);
    let r = classify(&q, &active, &p, tol);
    let kind = r.kind.map(|k| match k {
        SingularityKind::A => "A",
        SingularityKind::B => "B",
        SingularityKind::C => "C",
    });
    // the velocity transmission: undefined where J_p is singular (type A)
    let velocity = article::analysis::j_eq(&q, &active, &p).ok().map(|j| {
        let s = j.svd(false, false).singular_values;
        let (hi, lo) = (s.max(), s.min());
        (
            j.determinant(),
            if lo > 0.0 { hi / lo } else { f64::INFINITY },
        )
    });
    let w_m = article::analysis::manipulability_si(&q, &active, &p).ok();
    Ok(SingularReport {
        r,
        kind,
        velocity,
        w_m,
        tol,
    })
}

impl SingularReport {
    fn json(&self) -> Value {
        let r = &self.r;
        let factors: Vec<Value> = (0..r.factors.len())
            .map(|k| {
                json!({"factor": Hybrid::SINGULARITY_TEXT[k], "type": Hybrid::SINGULARITY_TYPES[k].to_string(),
                       "value": r.factors[k], "vanishing": r.vanishing[k],
                       "involves": Hybrid::SINGULARITY_INVOLVE[k]})
            })
            .collect();
        let legs: serde_json::Map<String, Value> = Hybrid::LEGS
            .iter()
            .zip(r.legs)
            .map(|(l, v)| (l.to_string(), json!(v)))
            .collect();
        json!({"factors": factors, "legs": legs, "type": self.kind, "tolerance": self.tol,
            "det_j_eq": self.velocity.map(|v| v.0), "condition_j_eq": self.velocity.map(|v| v.1),
            "w_m_si": self.w_m})
    }
}

fn singular(q: &str, params: Option<&str>, tol: f64, as_json: bool) -> Result<(), String> {
    let report = singular_report(q, params, tol)?;
    if as_json {
        print_json(&report.json());
        return Ok(());
    }
    let r = &report.r;
    for k in 0..r.factors.len() {
        say!(
            "  type {}: {:<60} = {:>14.6e}  ({}){}",
            Hybrid::SINGULARITY_TYPES[k],
            Hybrid::SINGULARITY_TEXT[k],
            r.factors[k],
            Hybrid::SINGULARITY_INVOLVE[k],
            if r.vanishing[k] { "   vanishes" } else { "" }
        );
    }
    for (l, v) in Hybrid::LEGS.iter().zip(r.legs) {
        say!("  leg {l} = {v:.6}");
    }
    match report.velocity {
        Some((det, condition)) => {
            say!("  det J_eq = {det:.6e} (cm, rad), condition number of J_eq {condition:.4e}");
            say!(
                "  w_m = {:.6e} (m, s, rad; Eq. 98)",
                report.w_m.unwrap_or(f64::NAN)
            );
        }
        None => say!("  J_eq is undefined here: J_p is singular (type A)"),
    }
    match report.kind {
        Some(k) => say!("  singular: type {k}"),
        None => say!("  regular (no factor within {tol:e})"),
    }
    Ok(())
}

// ---- trajectory ----

fn motion(distance: f64, speed: f64, rate: f64, p: &HybridParams) -> Result<Motion, String> {
    let printed = dh_runtime::nalgebra::Matrix4::from_row_slice(&EQ_72);
    let mid_platform = trajectory::reachable_mid_platform(&printed, p)
        .ok_or("the mid-platform pose of Eq. 72 is not reachable with this design")?;
    Ok(Motion {
        mid_platform,
        distance,
        legs: vec![-50.0, 100.0],
        speed,
        rate,
    })
}

/// Computes, verifies and writes the trajectory (CSV and Fig. 8) into `out`.
fn trajectory_command(
    out: &Path,
    distance: f64,
    speed: f64,
    rate: f64,
    limits: Option<&str>,
) -> Result<Vec<PathBuf>, String> {
    let limits = input::limits(limits)?;
    if !distance.is_finite() {
        return Err("--distance must be finite".into());
    }
    let p = HybridParams::default();
    let mut staging = output::Staging::new(out)?;
    let samples = trajectory::follow(&motion(distance, speed, rate, &p)?, &p, limits)
        .map_err(|e| e.to_string())?;
    staging.write("trajectory.csv", trajectory::csv(&samples).as_bytes())?;
    plot::init_font()?;
    let stem = staging.path("fig08_trajectory.png");
    staging.path("fig08_trajectory.svg");
    // each axis of frame 8: commanded (wide) under measured (dashed), so both stay visible
    let axis = |k: usize, measured: bool| figures::Series {
        label: format!(
            "{} {}",
            ["X8", "Y8", "Z8"][k],
            if measured {
                "measured (FK of the IK solution)"
            } else {
                "commanded"
            }
        ),
        points: samples
            .iter()
            .map(|s| {
                let p = if measured {
                    s.measured_position
                } else {
                    s.commanded_position
                };
                [s.time, p[k]]
            })
            .collect(),
    };
    let series: Vec<(figures::Series<2>, usize, bool)> = (0..3)
        .flat_map(|k| [(axis(k, false), k, false), (axis(k, true), k, true)])
        .collect();
    let layers = series
        .iter()
        .map(|(s, k, measured)| plot::Layer {
            series: s,
            color: Some(*k),
            line: true,
            dashed: *measured,
        })
        .collect();
    plot::both(
        &stem,
        &plot::Figure::Lines {
            title: "Fig. 8: position of H on the axes of frame 8 (cm), commanded and measured",
            axes: ["t (s)", "position of H (cm)"],
            layers,
        },
    )?;
    let worst = samples.iter().map(|s| s.pose_error).fold(0.0, f64::max);
    let track = samples
        .iter()
        .map(|s| (s.measured - s.commanded).abs())
        .fold(0.0, f64::max);
    say!(
        "Trajectory (Section 5.3): {} samples over {:.1} s; FK of every IK solution reproduces the pose to {worst:.1e}, the displacement to {track:.1e} cm.",
        samples.len(),
        samples.last().map_or(0.0, |s| s.time)
    );
    for s in samples.iter().filter(|s| s.outside.is_some()) {
        if let Some((name, v)) = s.outside {
            say!(
                "  t = {:.3} s: {name} = {v:.4} is outside its limits",
                s.time
            );
        }
    }
    let files = staging.commit()?;
    for f in &files {
        say!("  wrote {}", f.display());
    }
    Ok(files)
}

// ---- optimize ----

/// The most evaluations `optimize` runs (about half an hour on two cores).
const MAX_EVALUATIONS: u64 = 100_000_000_000;

/// Seconds as a rough duration for a person.
fn duration_text(seconds: f64) -> String {
    match seconds {
        s if s < 90.0 => format!("{s:.0} s"),
        s if s < 5400.0 => format!("{:.0} minutes", s / 60.0),
        s if s < 172_800.0 => format!("{:.0} hours", s / 3600.0),
        s => format!("{:.0} days", s / 86_400.0),
    }
}

fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg:>24} [{bar:40}] {percent:>3}% (about {eta} left)",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

fn optimize(
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
    ranges: [Option<&str>; 3],
    as_json: bool,
) -> Result<design::Design, String> {
    if !(spread > 0.0 && spread < 1.0) {
        return Err(format!(
            "--spread: {spread} must lie strictly between 0 and 1"
        ));
    }
    if param_steps == 0 || motion_steps == 0 || param_steps > 200 || motion_steps > 200 {
        return Err("--param-steps and --motion-steps must be between 1 and 200".into());
    }
    let mut space = DesignSpace::around_the_article(spread, param_steps, motion_steps);
    if let Some(text) = ranges[0] {
        let r = input::ranges("--param-ranges", text, &Hybrid::PARAMETERS)?;
        // PARAMETERS is L1, b2, b3x (Eq. 100), b3z, h1, h2 (Eq. 101)
        let grids = space
            .lower_params
            .iter_mut()
            .chain(space.upper_params.iter_mut());
        for (g, r) in grids.zip(r) {
            if let Some((lo, hi)) = r {
                if lo <= 0.0 {
                    return Err(format!("--param-ranges: {lo} is not a positive length"));
                }
                *g = design::Grid::new(lo, hi, param_steps);
            }
        }
    }
    let (lower_keys, upper_keys) = (["theta2", "L2", "L3"], ["L4", "L5", "L6"]);
    for (text, keys, grids, what) in [
        (
            ranges[1],
            &lower_keys,
            &mut space.lower_motion,
            "--lower-motion",
        ),
        (
            ranges[2],
            &upper_keys,
            &mut space.upper_motion,
            "--upper-motion",
        ),
    ] {
        if let Some(text) = text {
            for (g, r) in grids.iter_mut().zip(input::ranges(what, text, keys)?) {
                if let Some((lo, hi)) = r {
                    *g = design::Grid::new(lo, hi, motion_steps);
                }
            }
        }
    }
    // about 50 million evaluations a second on two cores (README, Measured)
    let evaluations = space.evaluations();
    let estimate = duration_text(evaluations as f64 / 5e7);
    if evaluations > MAX_EVALUATIONS {
        return Err(format!(
            "{evaluations} evaluations of w_m would take about {estimate}; this command runs at \
             most {MAX_EVALUATIONS} (lower --param-steps or --motion-steps)"
        ));
    }
    if evaluations > 1_000_000_000 {
        let _ = writeln!(
            std::io::stderr(),
            "{evaluations} evaluations of w_m: about {estimate}"
        );
    }
    let bar = progress_bar(1000, "optimal design");
    let best = design::optimize(&space, &|f| bar.set_position((f * 1000.0) as u64));
    bar.finish_and_clear();
    if !(best.min_lower > 0.0 && best.min_upper > 0.0) {
        return Err(
            "no design on the grids reaches the whole motion range (the best has min w_m = 0): \
             narrow --lower-motion or --upper-motion, or widen the parameter ranges"
                .into(),
        );
    }
    let article = design::evaluate(&space, &EQ_102);
    let nominal = design::evaluate(&space, &HybridParams::default());
    if as_json {
        let row = |d: &design::Design| json!({"params": params_json(&d.params), "min_lower": d.min_lower, "min_upper": d.min_upper});
        print_json(
            &json!({"best": row(&best), "eq_102": row(&article), "eq_68": row(&nominal),
                           "evaluations": space.evaluations(), "space": space_json(&space),
                           "best_on_edges": space.on_edges(&best.params)}),
        );
    } else {
        say!(
            "Optimal design (Eq. 100-101), exhaustive max-min on the grids: {} evaluations of w_m.",
            space.evaluations()
        );
        say!(
            "  {:<12} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}   min w_m lower   min w_m upper",
            "design",
            "L1",
            "b2",
            "b3x",
            "b3z",
            "h1",
            "h2"
        );
        for (name, d) in [
            ("found", &best),
            ("Eq. 102", &article),
            ("Eq. 68", &nominal),
        ] {
            let p = d.params;
            say!(
                "  {name:<12} {:>7.2} {:>7.2} {:>7.2} {:>7.2} {:>7.2} {:>7.2}   {:>13.4e}   {:>13.4e}",
                p.L1, p.b2, p.b3x, p.b3z, p.h1, p.h2, d.min_lower, d.min_upper
            );
        }
        say!("  (w_m in m, s, rad; a motion point the design cannot reach counts as 0)");
        let edges = space.on_edges(&best.params);
        if !edges.is_empty() {
            say!(
                "  warning: {} of the found design lie on the search box's edge; the optimum may \
                 lie outside (widen --param-ranges or --spread)",
                edges.join(", ")
            );
        }
    }
    Ok(best)
}

fn space_json(s: &DesignSpace) -> Value {
    let grids = |names: [&str; 3], g: &[design::Grid; 3]| -> Value {
        names
            .iter()
            .zip(g)
            .map(|(n, g)| (n.to_string(), json!([g.lo, g.hi, g.steps])))
            .collect::<serde_json::Map<String, Value>>()
            .into()
    };
    json!({
        "lower_params": grids(["L1", "b2", "b3x"], &s.lower_params),
        "upper_params": grids(["b3z", "h1", "h2"], &s.upper_params),
        "lower_motion": grids(["theta2", "L2", "L3"], &s.lower_motion),
        "upper_motion": grids(["L4", "L5", "L6"], &s.upper_motion),
    })
}

// ---- show ----

/// What `show` is asked to draw.
struct ShowRequest<'a> {
    q: Option<&'a str>,
    active: Option<&'a str>,
    branch: Option<usize>,
    trajectory: bool,
    frames: usize,
    view: show::View,
    params: Option<&'a str>,
}

/// The joints of the forward branch `branch` (1-based) at the actives, or the first solved one
/// named in the error.
fn joints_of_actives(
    a: &[f64; 6],
    p: &HybridParams,
    branch: Option<usize>,
) -> Result<[f64; 6], String> {
    let fk = Hybrid::forward(a, p);
    let n = fk.iter().count();
    let k = match branch {
        Some(b) if (1..=n).contains(&b) => b - 1,
        Some(b) => return Err(format!("--branch {b}: the branches are 1 to {n}")),
        None => article::analysis::worked_example_branch(),
    };
    match fk[k] {
        ForwardBranch::Solved(q) => Ok(q),
        other => {
            let solved: Vec<String> = (0..n)
                .filter(|&i| matches!(fk[i], ForwardBranch::Solved(_)))
                .map(|i| (i + 1).to_string())
                .collect();
            Err(format!(
                "branch {} has no assembly at these actives ({other:?}); {}",
                k + 1,
                if solved.is_empty() {
                    "no branch has one".to_string()
                } else {
                    format!("choose --branch {}", solved.join(", "))
                }
            ))
        }
    }
}

fn show_command(out: &Path, r: &ShowRequest) -> Result<(), String> {
    show::extension(out)?;
    let p = input::params(r.params)?;
    let name = out
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| format!("--out {}: not a file name", out.display()))?
        .to_string();
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    plot::init_font()?;
    let mut staging = output::Staging::new(&dir)?;
    let path = staging.path(&name);
    if r.trajectory {
        if r.frames == 0 || r.frames > 1000 {
            return Err("--frames must be between 1 and 1000".into());
        }
        let (distance, speed, rate) = SECTION_5_3;
        let samples = trajectory::follow(&motion(distance, speed, rate, &p)?, &p, None)
            .map_err(|e| e.to_string())?;
        let picks = r.frames.min(samples.len());
        let scenes: Vec<(show::Scene, String)> = (0..picks)
            .map(|k| {
                let s = &samples[k * (samples.len() - 1) / (picks - 1).max(1)];
                let caption = format!(
                    "Section 5.3, t = {:.1} s: H at {:+.1} cm along X8",
                    s.time, s.commanded
                );
                (show::Scene::at(&s.solution.joints, &p), caption)
            })
            .collect();
        // the frames play at the motion's own speed
        let span = samples.last().map_or(0.0, |s| s.time);
        let delay = (1000.0 * span / picks.max(2).saturating_sub(1) as f64).round() as u32;
        show::animation(&path, &scenes, r.view, delay)?;
    } else {
        let (q, what) = match (r.q, r.active) {
            (Some(text), _) => (
                input::all_keys("--q", text, &Hybrid::JOINTS)?,
                "joints".to_string(),
            ),
            (None, Some(text)) => {
                let a = input::all_keys("--active", text, &Hybrid::ACTIVE)?;
                (joints_of_actives(&a, &p, r.branch)?, "actives".to_string())
            }
            (None, None) => (
                joints_of_actives(&EQ_69, &p, r.branch)?,
                "the worked example (Eq. 69)".to_string(),
            ),
        };
        if q.iter().any(|x| !x.is_finite()) {
            return Err("the joints must be finite".into());
        }
        let caption = format!(
            "{what}: theta1..5 = {:.3} {:.3} {:.3} {:.3} {:.3} rad, L4 = {:.2} cm",
            q[0], q[1], q[2], q[3], q[4], q[5]
        );
        show::picture(&path, &show::Scene::at(&q, &p), r.view, &caption)?;
    }
    for f in staging.commit()? {
        say!("wrote {}", f.display());
    }
    Ok(())
}

// ---- paper ----

fn paper(out: &Path) -> Result<(), String> {
    // the output folder first: a folder that cannot be written fails before the work
    let mut staging = output::Staging::new(out)?;
    say!("Results go to {}/", out.display());
    let p = HybridParams::default();
    say!("Forward kinematics for Eq. 69 (Table III):");
    let fk = Hybrid::forward_with_poses(&EQ_69, &p);
    print_forward(&fk);
    let branch = article::analysis::worked_example_branch();
    let ForwardBranch::Solved(q4) = fk.0[branch] else {
        return Err("the worked example has no forward solution".into());
    };
    let t = Hybrid::transform(&q4, &p);
    say!("\nEq. 70, the pose of Table III's 4th solution:");
    for r in 0..4 {
        say!(
            "  [{:>9.4} {:>9.4} {:>9.4} {:>9.3}]",
            t[(r, 0)],
            t[(r, 1)],
            t[(r, 2)],
            t[(r, 3)]
        );
    }
    say!("\nInverse kinematics of that pose (Table IV):");
    let ik = Hybrid::inverse(&t, &p)
        .into_result()
        .map_err(|e| e.to_string())?;
    print_inverse(&ik);
    if let Some(s) = ik.solutions().find(|s| (s.joints[2] - q4[2]).abs() > 1.0) {
        let t2 = Hybrid::frame_f4u(&s.joints, &p)
            .try_inverse()
            .unwrap_or_default()
            * t;
        say!(
            "\nEq. 71, T2 = (T1 C)^-1 T for the other lower configuration: translation [{:.3}, {:.3}, {:.3}]",
            t2[(0, 3)],
            t2[(1, 3)],
            t2[(2, 3)]
        );
    }
    say!("\nDeterminants (Section 6), factored:");
    say!("  det J_p = {}", Hybrid::DET_JP_TEXT);
    say!("  det J_s = {}", Hybrid::DET_JS_TEXT);
    say!("  det D   = {}", Hybrid::LEGS.join(" "));
    say!("Singularity conditions, one per factor:");
    for (text, kind) in Hybrid::SINGULARITY_TEXT
        .iter()
        .zip(Hybrid::SINGULARITY_TYPES)
    {
        say!("  type {kind}: {text} = 0");
    }
    say!(
        "  type B: a zero leg length, one of {}",
        Hybrid::LEGS.join(", ")
    );
    say!("\nErrata (README, section Errata, has the printed forms):");
    say!("  A8 j_s41 = {}", Hybrid::JACOBIAN_TEXT[18]);
    say!("  A8 j_s51 = {}", Hybrid::JACOBIAN_TEXT[24]);
    say!(
        "  Eq. 16 q3, the c3 coefficient of Eq. 15 (the `a` of the theta3 step): {}",
        Hybrid::FORWARD_TEXT[3].trim_start_matches("theta3: ")
    );
    say!();

    // the design optimization, for Fig. 15 and 16
    let best = optimize(0.3, 11, 15, [None, None, None], false)?;
    say!();

    plot::init_font()?;
    let n = 121;
    let bar = progress_bar(10, "figures");
    let mut figure = |name: &str, fig: plot::Figure| -> Result<(), String> {
        let stem = staging.path(&format!("{name}.png"));
        staging.path(&format!("{name}.svg"));
        plot::both(&stem, &fig)?;
        bar.inc(1);
        Ok(())
    };
    let f9 = figures::fig9(&p, 721);
    figure(
        "fig09_singularity_case1",
        plot::Figure::Lines {
            title: "Fig. 9: type A case 1 singularity curve (theta2-L2)",
            axes: ["theta2 (rad)", "L2 (cm)"],
            layers: f9
                .iter()
                .enumerate()
                .map(|(k, s)| plot::Layer::points(s, k))
                .collect(),
        },
    )?;
    let f10 = figures::fig10(&p, n);
    let f10_all = figures::overall(&f10, "all four branches");
    figure(
        "fig10_singularity_case2",
        plot::Figure::Points3d {
            title: "Fig. 10: type A case 2 singularity surface (theta2-L2-L3)",
            axes: ["theta2 (rad)", "L2 (cm)", "L3 (cm)"],
            panels: vec![
                plot::Panel3d {
                    caption: "the four branches",
                    layers: f10
                        .iter()
                        .enumerate()
                        .map(|(k, s)| plot::Layer::points(s, k))
                        .collect(),
                },
                plot::Panel3d {
                    caption: "the overall surface",
                    layers: vec![plot::Layer::points(&f10_all, 0)],
                },
            ],
            note: "theta2 over the same range as Fig. 9",
        },
    )?;
    let f11 = figures::fig11(&p, n);
    figure(
        "fig11_singularity_s4",
        plot::Figure::Points3d {
            title: "Fig. 11: singularity surface s4 = 0, Eq. 85 (L4-L5-L6)",
            axes: ["L4 (cm)", "L5 (cm)", "L6 (cm)"],
            panels: vec![plot::Panel3d {
                caption: "one surface",
                layers: f11.iter().map(|s| plot::Layer::points(s, 0)).collect(),
            }],
            note: "",
        },
    )?;
    let f12 = figures::fig12(&p, n);
    let f12_printed = figures::fig12_printed_surfaces(&p, 61);
    let mut layers: Vec<plot::Layer<3>> = f12_printed.iter().map(plot::Layer::context).collect();
    layers.extend(f12.iter().enumerate().map(|(k, s)| plot::Layer::line(s, k)));
    figure(
        "fig12_singularity_c5",
        plot::Figure::Points3d {
            title: "Fig. 12 (corrected): the singular set c5 = 0 is two curves (L4-L5-L6)",
            axes: ["L4 (cm)", "L5 (cm)", "L6 (cm)"],
            panels: vec![plot::Panel3d {
                caption: "L5^2, L6^2 = L4^2 -+ sqrt(3)(h1 - h2) L4 + 3 (h1 - h2)^2",
                layers,
            }],
            note: "grey: Eq. 96-97 as printed; off the curves Eq. 32 has no root with c5 = 0 (README, Errata)",
        },
    )?;
    // the nominal design, the article's optimum and the one found, each over both levels
    let designs = [
        ("", "Eq. 68 design", p, [13, 14]),
        (
            "_eq102",
            "the article's optimum (Eq. 102)",
            EQ_102,
            [15, 16],
        ),
        (
            "_found",
            "the design found by `optimize`",
            best.params,
            [15, 16],
        ),
    ];
    let mut maps = Vec::new();
    for (suffix, what, params, [lower, upper]) in &designs {
        maps.push((
            format!("fig{lower}_manipulability_lower{suffix}"),
            format!("Fig. {lower}: w_m over the lower actives, {what}"),
            figures::lower_map(params, 61),
        ));
        maps.push((
            format!("fig{upper}_manipulability_upper{suffix}"),
            format!("Fig. {upper}: w_m over the upper actives, {what}"),
            figures::upper_map(params, 61),
        ));
    }
    // one colour scale for all lower maps and one for all upper maps, so 15-16 compare with 13-14
    let scale = |upper: bool| {
        let ranges = maps
            .iter()
            .filter(|(name, _, _)| name.contains("upper") == upper)
            .filter_map(|(_, _, m)| m.w_range());
        let (lo, hi) = ranges.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (lo, hi)| {
            (a.min(lo), b.max(hi))
        });
        if lo <= hi && lo > 0.0 {
            (lo.log10(), hi.log10())
        } else {
            (0.0, 1.0)
        }
    };
    let (lower_scale, upper_scale) = (scale(false), scale(true));
    for (name, title, map) in &maps {
        let upper = name.contains("upper");
        let units = if upper {
            ["cm", "cm", "cm"]
        } else {
            ["cm", "cm", "rad"]
        };
        figure(
            name,
            plot::Figure::Maps {
                title,
                map,
                units,
                scale: if upper { upper_scale } else { lower_scale },
            },
        )?;
    }
    bar.finish_and_clear();
    let files = staging.commit()?;
    // the trajectory writes its own CSV and Fig. 8
    let mut all = files;
    let (distance, speed, rate) = SECTION_5_3;
    all.extend(trajectory_command(out, distance, speed, rate, None)?);
    say!("Figures:");
    for f in all
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e != "csv"))
    {
        say!("  {}", f.display());
    }
    Ok(())
}
