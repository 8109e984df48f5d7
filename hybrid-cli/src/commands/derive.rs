//! `hybrid derive`: the derived formulas as text, LaTeX or the generated Rust.

use crate::stdout::say;
use clap::ValueEnum;
use generated::hybrid::Hybrid;

/// How `derive` writes a formula.
#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    Text,
    Latex,
    Rust,
}

/// The arguments of `hybrid derive`.
#[derive(clap::Args)]
pub struct Args {
    /// text (the article's notation), latex, or rust (the generated functions).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Any of T, Jp, Js, det_Jp, det_Js, constraints, fk, ik, singularities (all if none).
    pub names: Vec<String>,
}

/// Runs `hybrid derive`.
pub fn run(args: Args) -> Result<(), String> {
    derive(args.format, &args.names)
}

/// The formulas `derive` knows, by name.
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
