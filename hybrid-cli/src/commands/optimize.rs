//! `hybrid optimize`: the optimal design of Section 7 (Eq. 99-101), beside Eq. 102.

use super::{params_json, print_json};
use crate::input;
use crate::stdout::say;
use article::design::{self, DesignSpace};
use article::designs::EQ102 as EQ_102;
use generated::hybrid::{Hybrid, HybridParams};
use serde_json::{json, Value};
use std::io::Write;

/// The arguments of `hybrid optimize`.
#[derive(clap::Args)]
pub struct Args {
    /// Parameters range over ±spread around Eq. 68.
    #[arg(long, default_value_t = 0.3, allow_hyphen_values = true)]
    pub spread: f64,
    /// Grid values per parameter.
    #[arg(long, default_value_t = 11)]
    pub param_steps: usize,
    /// Explicit parameter ranges instead of ±spread, e.g. L1=40:70,h2=20:35 (cm).
    #[arg(long)]
    pub param_ranges: Option<String>,
    /// Grid values per active joint of the motion range.
    #[arg(long, default_value_t = 15)]
    pub motion_steps: usize,
    /// The lower motion range, theta2=lo:hi,L2=lo:hi,L3=lo:hi (defaults in the README).
    #[arg(long)]
    pub lower_motion: Option<String>,
    /// The upper motion range, L4=lo:hi,L5=lo:hi,L6=lo:hi.
    #[arg(long)]
    pub upper_motion: Option<String>,
    /// Print JSON (the fields the README documents) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Search only shard K of N (from 0) of one level's grid and print it as a partial result
    /// (JSON) for `hybrid merge`: the lower level, or with --lower the upper one.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The lower level's merged result (`hybrid merge` of the lower shards): the shard then
    /// searches the upper level with the lower optimum.
    #[arg(long, value_name = "FILE", requires = "shard")]
    pub lower: Option<std::path::PathBuf>,
}

/// Runs `hybrid optimize`.
pub fn run(args: Args) -> Result<(), String> {
    let ranges = [
        args.param_ranges.as_deref(),
        args.lower_motion.as_deref(),
        args.upper_motion.as_deref(),
    ];
    if let Some(shard) = &args.shard {
        let space = design_space(args.spread, args.param_steps, args.motion_steps, ranges)?;
        return super::shards::run_shard(&space, shard, args.lower.as_deref());
    }
    optimize(
        args.spread,
        args.param_steps,
        args.motion_steps,
        ranges,
        args.json,
    )
    .map(|_| ())
}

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

/// A progress bar of `len` steps on standard error, labelled `what`.
pub(crate) fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg:>24} [{bar:40}] {percent:>3}% (about {eta} left)",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

/// The exhaustive max-min design search on the grids, printed beside Eq. 102 and Eq. 68.
pub(crate) fn optimize(
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
    ranges: [Option<&str>; 3],
    as_json: bool,
) -> Result<design::Design, String> {
    let space = design_space(spread, param_steps, motion_steps, ranges)?;
    // about 50 million evaluations a second on two cores (README, Measured)
    let evaluations = space.evaluations();
    let estimate = duration_text(evaluations as f64 / 5e7);
    if evaluations > MAX_EVALUATIONS {
        return Err(format!(
            "{evaluations} evaluations of w_m would take about {estimate}; this command runs at \
             most {MAX_EVALUATIONS} (lower --param-steps or --motion-steps, or run it in shards \
             with --shard)"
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
    print_design(&space, &best, as_json)?;
    Ok(best)
}

/// The search's grids from the command's options.
pub(crate) fn design_space(
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
    ranges: [Option<&str>; 3],
) -> Result<DesignSpace, String> {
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
    Ok(space)
}

/// The found design beside Eq. 102 and Eq. 68 on the same grids, as text or JSON; an error
/// when no design reaches the whole motion range.
pub(crate) fn print_design(
    space: &DesignSpace,
    best: &design::Design,
    as_json: bool,
) -> Result<(), String> {
    if !(best.min_lower > 0.0 && best.min_upper > 0.0) {
        return Err(
            "no design on the grids reaches the whole motion range (the best has min w_m = 0): \
             narrow --lower-motion or --upper-motion, or widen the parameter ranges"
                .into(),
        );
    }
    let article = design::evaluate(space, &EQ_102);
    let nominal = design::evaluate(space, &HybridParams::default());
    if as_json {
        let row = |d: &design::Design| json!({"params": params_json(&d.params), "min_lower": d.min_lower, "min_upper": d.min_upper});
        print_json(
            &json!({"best": row(best), "eq_102": row(&article), "eq_68": row(&nominal),
                           "evaluations": space.evaluations(), "space": space_json(space),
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
        for (name, d) in [("found", best), ("Eq. 102", &article), ("Eq. 68", &nominal)] {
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
    Ok(())
}

/// The grids of the design space as JSON.
pub(crate) fn space_json(s: &DesignSpace) -> Value {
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
