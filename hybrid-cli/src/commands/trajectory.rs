//! `hybrid trajectory`: the translation of Section 5.3, by IK at every sample, verified by FK.

use crate::stdout::say;
use crate::{input, output, plot};
use article::designs::EQ72_ROWS as EQ_72;
use article::figures;
use article::trajectory::{self, Motion};
use generated::hybrid::HybridParams;
use std::path::{Path, PathBuf};

/// The arguments of `hybrid trajectory`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder for trajectory.csv and Fig. 8.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Perpendicular distance of the plane of motion from platform M, cm.
    #[arg(long, default_value_t = super::SECTION_5_3.0, allow_hyphen_values = true)]
    pub distance: f64,
    /// Speed along the path, cm/s.
    #[arg(long, default_value_t = super::SECTION_5_3.1, allow_hyphen_values = true)]
    pub speed: f64,
    /// Samples per second.
    #[arg(long, default_value_t = super::SECTION_5_3.2, allow_hyphen_values = true)]
    pub rate: f64,
    /// Active ranges, e.g. L2=30:80; a sample outside is reported with its time.
    #[arg(long)]
    pub limits: Option<String>,
}

/// Runs `hybrid trajectory`.
pub fn run(args: Args) -> Result<(), String> {
    let Args {
        out,
        distance,
        speed,
        rate,
        limits,
    } = args;
    trajectory_command(&out, distance, speed, rate, limits.as_deref()).map(|_| ())
}

/// The motion of Section 5.3 at `distance` from the mid-platform pose of Eq. 72.
pub(crate) fn motion(
    distance: f64,
    speed: f64,
    rate: f64,
    p: &HybridParams,
) -> Result<Motion, String> {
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

/// Computes, verifies and writes the trajectory (CSV and Fig. 8) into `out`, all or nothing.
pub(crate) fn trajectory_command(
    out: &Path,
    distance: f64,
    speed: f64,
    rate: f64,
    limits: Option<&str>,
) -> Result<Vec<PathBuf>, String> {
    let mut staging = output::Staging::new(out)?;
    stage_trajectory(&mut staging, distance, speed, rate, limits)?;
    let files = staging.commit()?;
    for f in &files {
        say!("  wrote {}", f.display());
    }
    Ok(files)
}

/// Computes and verifies the trajectory, and stages its CSV and Fig. 8 in `staging` (written
/// with the rest of what `staging` holds, or not at all).
pub(crate) fn stage_trajectory(
    staging: &mut output::Staging,
    distance: f64,
    speed: f64,
    rate: f64,
    limits: Option<&str>,
) -> Result<(), String> {
    let limits = input::limits(limits)?;
    if !distance.is_finite() {
        return Err("--distance must be finite".into());
    }
    let p = HybridParams::default();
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
    Ok(())
}
