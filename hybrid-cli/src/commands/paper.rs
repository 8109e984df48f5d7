//! `hybrid paper`: the article reproduced, tables, determinants, errata and every figure.

use super::fk::print_forward;
use super::ik::print_inverse;
use super::optimize::{optimize, progress_bar};
use super::trajectory::stage_trajectory;
use super::SECTION_5_3;
use crate::stdout::say;
use crate::{output, plot};
use article::designs::{EQ102 as EQ_102, EQ69_ACTIVE as EQ_69};
use article::figures;
use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};
use std::path::{Path, PathBuf};

/// The arguments of `hybrid paper`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder for the figures and the trajectory CSV.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// Runs `hybrid paper`.
pub fn run(args: Args) -> Result<(), String> {
    paper(&args.out)
}

fn paper(out: &Path) -> Result<(), String> {
    // the output folder first: a folder that cannot be written fails before the work
    let mut staging = output::Staging::new(out)?;
    say!("Results go to {}/", out.display());
    let p = HybridParams::default();
    kinematics(&p)?;
    determinants_and_errata();
    // the design optimization, for Fig. 15 and 16
    let best = optimize(0.3, 11, 15, [None, None, None], false)?;
    say!();

    plot::init_font()?;
    let mut figure = Figures {
        staging: &mut staging,
        bar: progress_bar(10, "figures"),
    };
    singularity_figures(&mut figure, &p)?;
    manipulability_figures(&mut figure, &p, &best.params)?;
    figure.bar.finish_and_clear();
    // the trajectory's CSV and Fig. 8 with the rest: everything is written, or nothing
    let (distance, speed, rate) = SECTION_5_3;
    let before = staging.len();
    stage_trajectory(&mut staging, distance, speed, rate, None)?;
    let all = staging.commit()?;
    for f in &all[before.min(all.len())..] {
        say!("  wrote {}", f.display());
    }
    say!("Figures:");
    for f in all
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e != "csv"))
    {
        say!("  {}", f.display());
    }
    Ok(())
}

/// Table III, Eq. 70, Table IV and Eq. 71: the worked example forward and back.
fn kinematics(p: &HybridParams) -> Result<(), String> {
    say!("Forward kinematics for Eq. 69 (Table III):");
    let fk = Hybrid::forward_with_poses(&EQ_69, p);
    print_forward(&fk);
    let branch = article::analysis::worked_example_branch();
    let ForwardBranch::Solved(q4) = fk.0[branch] else {
        return Err("the worked example has no forward solution".into());
    };
    let t = Hybrid::transform(&q4, p);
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
    let ik = Hybrid::inverse(&t, p)
        .into_result()
        .map_err(|e| e.to_string())?;
    print_inverse(&ik);
    if let Some(s) = ik.solutions().find(|s| (s.joints[2] - q4[2]).abs() > 1.0) {
        let t2 = Hybrid::frame_f4u(&s.joints, p)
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
    Ok(())
}

/// The factored determinants, the singularity conditions and the errata the derivation finds.
fn determinants_and_errata() {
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
}

/// The figures being written: each as PNG and SVG into the staging folder, counted on the
/// progress bar.
struct Figures<'a> {
    staging: &'a mut output::Staging,
    bar: indicatif::ProgressBar,
}

impl Figures<'_> {
    fn draw(&mut self, name: &str, fig: plot::Figure) -> Result<(), String> {
        let stem = self.staging.path(&format!("{name}.png"));
        self.staging.path(&format!("{name}.svg"));
        plot::both(&stem, &fig)?;
        self.bar.inc(1);
        Ok(())
    }
}

/// Fig. 9 to 12: the singular sets of types A and B.
fn singularity_figures(figure: &mut Figures, p: &HybridParams) -> Result<(), String> {
    let n = 121;
    let f9 = figures::fig9(p, 721);
    figure.draw(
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
    let f10 = figures::fig10(p, n);
    let f10_all = figures::overall(&f10, "all four branches");
    figure.draw(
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
    let f11 = figures::fig11(p, n);
    figure.draw(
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
    let f12 = figures::fig12(p, n);
    let f12_printed = figures::fig12_printed_surfaces(p, 61);
    let mut layers: Vec<plot::Layer<3>> = f12_printed.iter().map(plot::Layer::context).collect();
    layers.extend(f12.iter().enumerate().map(|(k, s)| plot::Layer::line(s, k)));
    figure.draw(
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
    Ok(())
}

/// Fig. 13 to 16: the manipulability maps of the nominal design, the article's optimum and
/// the design found, on one colour scale per level.
fn manipulability_figures(
    figure: &mut Figures,
    p: &HybridParams,
    best: &HybridParams,
) -> Result<(), String> {
    // the nominal design, the article's optimum and the one found, each over both levels
    let designs = [
        ("", "Eq. 68 design", *p, [13, 14]),
        (
            "_eq102",
            "the article's optimum (Eq. 102)",
            EQ_102,
            [15, 16],
        ),
        ("_found", "the design found by `optimize`", *best, [15, 16]),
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
        figure.draw(
            name,
            plot::Figure::Maps {
                title,
                map,
                units,
                scale: if upper { upper_scale } else { lower_scale },
            },
        )?;
    }
    Ok(())
}
