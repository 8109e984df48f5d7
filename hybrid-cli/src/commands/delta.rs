//! `hybrid delta`: the Delta robot of `generated/models/delta.dh` (a mechanism declared as
//! limbs and rods), every forward mode of its shoulder angles, for scripts that check it
//! against another tool (MuJoCo in `scripts/mujoco_check.py`).

use super::print_json;
use crate::stdout::say;
use dh_runtime::ForwardBranch;
use generated::delta::{Delta, DeltaParams};
use serde_json::json;

/// The arguments of `hybrid delta`.
#[derive(clap::Args)]
pub struct Args {
    /// t1=..,t2=..,t3=.. (rad): the three shoulders.
    #[arg(long, allow_hyphen_values = true)]
    pub active: String,
    /// Print JSON (`modes`: the platform positions `[x, y, z]` in mm; `branches`: each
    /// branch's state) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `hybrid delta`.
pub fn run(args: Args) -> Result<(), String> {
    let active = crate::input::all_keys("--active", &args.active, &Delta::ACTIVE)?;
    let p = DeltaParams::default();
    let sols = Delta::forward(&active, &p);
    let modes: Vec<[f64; 3]> = sols.solutions().map(|(_, q)| *q).collect();
    let states: Vec<&str> = (sols.iter())
        .map(|b| match b {
            ForwardBranch::Solved(_) => "solved",
            ForwardBranch::Infeasible { .. } => "infeasible",
            ForwardBranch::Degenerate { .. } => "degenerate",
            _ => "other",
        })
        .collect();
    if args.json {
        print_json(&json!({"active": active, "modes": modes, "branches": states}));
    } else {
        for (k, q) in modes.iter().enumerate() {
            say!(
                "mode {}: x = {:.9} mm, y = {:.9} mm, z = {:.9} mm",
                k + 1,
                q[0],
                q[1],
                q[2]
            );
        }
        if modes.is_empty() {
            say!("no assembly mode: the forearms cannot reach a common point ({states:?})");
        }
    }
    Ok(())
}
