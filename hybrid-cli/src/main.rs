//! `hybrid`: the article's manipulator from the command line. `hybrid paper` reproduces the
//! article (tables, singularities, figures, trajectory, optimal design); the other commands
//! serve scripting, with `--json` output whose field names are a stable interface.
#![forbid(unsafe_code)]

mod batch;
mod commands;
mod input;
mod output;
mod plot;
mod scene;
mod stdout;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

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
    Paper(commands::paper::Args),
    /// Forward kinematics: every joint-space solution and the distinct poses.
    Fk(commands::fk::Args),
    /// Inverse kinematics of the pose of platform H.
    Ik(commands::ik::Args),
    /// The derived formulas.
    Derive(commands::derive::Args),
    /// Every singularity factor at a configuration, and its type.
    Singular(commands::singular::Args),
    /// The translation of Section 5.3, by IK at every sample, verified by FK.
    Trajectory(commands::trajectory::Args),
    /// The Delta robot of `generated/models/delta.dh` (limbs and rods): every forward mode of
    /// its shoulder angles.
    Delta(commands::delta::Args),
    /// Any model file's serial chain as URDF (for ROS, MoveIt, Pinocchio, PyBullet), on
    /// standard output or into a file; parameters take their declared defaults.
    Urdf(commands::export::UrdfArgs),
    /// Any model file's chain as MJCF (MuJoCo), closed loops as `connect` equalities, legs
    /// as ball + slide joints, actives with position actuators.
    Mjcf(commands::export::MjcfArgs),
    /// A picture of the manipulator (links, legs, platforms, D-H frames) in a configuration,
    /// as PNG, SVG or GIF; with --trajectory, Section 5.3's motion as an animated GIF or, into
    /// a PNG or SVG, a strip of six frames. Without --q or --active: the worked example.
    Show(commands::show::Args),
    /// The optimal design of Section 7 (Eq. 99-101), beside the article's Eq. 102.
    Optimize(commands::optimize::Args),
    /// Merge the partial results of `optimize --shard` (every shard of one level, once): the
    /// lower level's optimum for `optimize --shard --lower`, or the upper level's design.
    Merge(commands::shards::MergeArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    let result = match cli.command {
        Command::Paper(args) => commands::paper::run(args),
        Command::Fk(args) => commands::fk::run(args),
        Command::Ik(args) => commands::ik::run(args),
        Command::Derive(args) => commands::derive::run(args),
        Command::Singular(args) => commands::singular::run(args),
        Command::Trajectory(args) => commands::trajectory::run(args),
        Command::Delta(args) => commands::delta::run(args),
        Command::Urdf(args) => commands::export::urdf(args),
        Command::Mjcf(args) => commands::export::mjcf(args),
        Command::Show(args) => commands::show::run(args),
        Command::Optimize(args) => commands::optimize::run(args),
        Command::Merge(args) => commands::shards::merge(args),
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

/// What clap says instead of running a command (help, version, a usage error), written
/// through the same standard output as the commands: a help that cannot be written (a full
/// disk) is a failure, not a success.
fn clap_exit(e: &clap::Error) -> ExitCode {
    let text = e.render().to_string();
    if e.use_stderr() {
        let _ = write!(std::io::stderr(), "{text}");
        return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
    }
    stdout::say!("{}", text.trim_end());
    match stdout::finish() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            let _ = writeln!(std::io::stderr(), "error: {err}");
            ExitCode::FAILURE
        }
    }
}
