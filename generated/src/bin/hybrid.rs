//! `hybrid`: the article's manipulator from the command line.
#![forbid(unsafe_code)]

use codegen::cas::{display, print};
use generated::article::{transforms, Symbols};
use generated::article_limb::ReferenceLimb;
use generated::hybrid::{Hybrid, HybridParams};
use generated::solve::{forward_with_poses, ForwardBranch};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None | Some("paper") => match paper() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Some(other) => {
            eprintln!("error: unknown command `{other}`; the commands are: paper");
            ExitCode::from(2)
        }
    }
}

fn paper() -> Result<(), codegen::cas::CasError> {
    let s = Symbols::new();
    let (_, _, t) = transforms(&s)?;
    println!("T = T1 C_u^l T2 (Eq. 2, A3-A4), derived from Tables I and II:");
    for r in 0..3 {
        for c in 0..4 {
            let e = display(t.get(r, c))?;
            println!("  t{}{} = {}", r + 1, c + 1, print::text(&e));
        }
    }
    println!(
        "Generated code (models/article_limb.dh): transform {} operations, Jacobian {} operations.",
        ReferenceLimb::TRANSFORM_OPS,
        ReferenceLimb::JACOBIAN_OPS
    );
    println!();
    println!("Singularity conditions of models/hybrid.dh (Section 6), one per factor:");
    for (text, kind) in Hybrid::SINGULARITY_TEXT
        .iter()
        .zip(Hybrid::SINGULARITY_TYPES)
    {
        println!("  type {kind}: {text} = 0");
    }
    println!(
        "  type B: a zero leg length, one of {}",
        Hybrid::LEGS.join(", ")
    );
    println!(
        "Emitted: J_p {} operations, J_s {} operations.",
        Hybrid::JP_OPS,
        Hybrid::JACOBIAN_OPS
    );
    println!();
    println!(
        "Forward kinematics for Eq. 69 (Table III): theta1, theta3, theta4, theta5 (rad), pose"
    );
    let active = [std::f64::consts::FRAC_PI_3, 49.0, 81.0, 60.0, 59.0, 70.0];
    let fk = forward_with_poses(&active, &HybridParams::default());
    for (k, b) in fk.branches.iter().enumerate() {
        match b {
            ForwardBranch::Solved(q) => println!(
                "  {:>2}  {:>8.4} {:>8.4} {:>8.4} {:>8.4}   pose {}",
                k + 1,
                q[0],
                q[2],
                q[3],
                q[4],
                fk.pose_of[k].map_or(0, |i| i + 1)
            ),
            ForwardBranch::Infeasible { unknown } | ForwardBranch::Degenerate { unknown } => {
                println!(
                    "  {:>2}  no real solution for {}",
                    k + 1,
                    Hybrid::KNOWN[*unknown]
                )
            }
        }
    }
    println!("  {} distinct poses", fk.pose_count);
    Ok(())
}
