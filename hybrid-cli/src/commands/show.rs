//! `hybrid show`: a picture or an animation of the manipulator.

use super::trajectory::motion;
use super::{short, SECTION_5_3};
use crate::stdout::say;
use crate::{input, output, plot, scene};
use article::designs::EQ69_ACTIVE as EQ_69;
use article::trajectory;
use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};
use std::path::{Path, PathBuf};

/// The arguments of `hybrid show`.
#[derive(clap::Args)]
pub struct Args {
    /// The joints theta1=..,theta2=..,theta3=..,theta4=..,theta5=..,L4=.. (rad, cm).
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["active", "trajectory"])]
    pub q: Option<String>,
    /// The actives theta2=..,L2=..,L3=..,L4=..,L5=..,L6=..; the joints are the forward
    /// solution of --branch.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "trajectory")]
    pub active: Option<String>,
    /// The forward branch (1-16, as `fk` numbers them) for --active; by default the
    /// worked example's assembly mode.
    #[arg(long)]
    pub branch: Option<usize>,
    /// Show the trajectory of Section 5.3 (with the defaults of `trajectory`).
    #[arg(long)]
    pub trajectory: bool,
    /// Frames of the animation (evenly spaced samples of the trajectory).
    #[arg(long, default_value_t = 51)]
    pub frames: usize,
    /// Where the picture is seen from.
    #[arg(long, value_enum, default_value_t = scene::View::Iso)]
    pub view: scene::View,
    /// The file to write: .png, .svg or .gif (its folder is created).
    #[arg(long, default_value = "hybrid.png")]
    pub out: PathBuf,
    /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
    #[arg(long)]
    pub params: Option<String>,
}

/// Runs `hybrid show`.
pub fn run(args: Args) -> Result<(), String> {
    let Args {
        q,
        active,
        branch,
        trajectory,
        frames,
        view,
        out,
        params,
    } = args;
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

/// What `show` is asked to draw.
struct ShowRequest<'a> {
    q: Option<&'a str>,
    active: Option<&'a str>,
    branch: Option<usize>,
    trajectory: bool,
    frames: usize,
    view: scene::View,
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

/// Draws what `r` asks into `out` (PNG, SVG or GIF), written whole or not at all.
fn show_command(out: &Path, r: &ShowRequest) -> Result<(), String> {
    scene::extension(out)?;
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
        let scenes: Vec<(scene::Scene, String)> = (0..picks)
            .map(|k| {
                let s = &samples[k * (samples.len() - 1) / (picks - 1).max(1)];
                let caption = format!(
                    "Section 5.3, t = {:.1} s: H at {:+.1} cm along X8",
                    s.time, s.commanded
                );
                (scene::Scene::at(&s.solution.joints, &p), caption)
            })
            .collect();
        // the frames play at the motion's own speed
        let span = samples.last().map_or(0.0, |s| s.time);
        let delay = (1000.0 * span / picks.max(2).saturating_sub(1) as f64).round() as u32;
        scene::animation(&path, &scenes, r.view, delay)?;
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
            "{what}: theta1..5 = {} rad, L4 = {} cm",
            q[..5]
                .iter()
                .map(|&x| short(x, 3))
                .collect::<Vec<_>>()
                .join(" "),
            short(q[5], 2)
        );
        scene::picture(&path, &scene::Scene::at(&q, &p), r.view, &caption)?;
    }
    for f in staging.commit()? {
        say!("wrote {}", f.display());
    }
    Ok(())
}
