//! `hybrid fk`: every joint-space solution of the actives and the distinct poses.

use super::{pose_parts, print_json, rows};
use crate::stdout::say;
use crate::{batch, input};
use dh_runtime::{ForwardBranch, ForwardSolutions, Poses};
use generated::hybrid::Hybrid;
use serde_json::{json, Value};

/// The forward solutions with their poses.
pub(crate) type Fk = (ForwardSolutions<6, 16>, Poses<16>);

/// The arguments of `hybrid fk`.
#[derive(clap::Args)]
pub struct Args {
    /// theta2=..,L2=..,L3=..,L4=..,L5=..,L6=.. (rad, cm)
    #[arg(long, required_unless_present = "batch")]
    pub active: Option<String>,
    /// Many actives, one per line of this file (`-`: standard input): key=value text,
    /// six numbers in the order above, or a JSON object or array; one JSON line each.
    #[arg(long, conflicts_with = "active")]
    pub batch: Option<String>,
    /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
    #[arg(long)]
    pub params: Option<String>,
    /// Print JSON (the fields the README documents) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `hybrid fk`.
pub fn run(args: Args) -> Result<(), String> {
    let Args {
        active,
        batch,
        params,
        json,
    } = args;
    match batch {
        Some(source) => batch::each_line(&source, |line| {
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
    }
}

/// The forward solutions as the JSON the README documents.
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

/// The forward solutions as a table, then the distinct poses.
pub(crate) fn print_forward(fk: &Fk) {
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
