//! `hybrid singular`: every singularity factor at a configuration, and its type.

use super::print_json;
use crate::stdout::say;
use crate::{batch, input};
use article::analysis::{classify, SingularityKind};
use generated::hybrid::Hybrid;
use serde_json::{json, Value};

/// The arguments of `hybrid singular`.
#[derive(clap::Args)]
pub struct Args {
    /// theta1=..,theta2=..,theta3=..,theta4=..,theta5=..,L4=..
    #[arg(long, allow_hyphen_values = true, required_unless_present = "batch")]
    pub q: Option<String>,
    /// Many configurations, one per line of this file (`-`: standard input): key=value
    /// text, six numbers in the order above, or a JSON object or array; one JSON line each.
    #[arg(long, conflicts_with = "q")]
    pub batch: Option<String>,
    /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
    #[arg(long)]
    pub params: Option<String>,
    /// A factor within this of zero vanishes (in its own units, cm^degree).
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    pub tol: f64,
    /// Print JSON (the fields the README documents) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `hybrid singular`.
pub fn run(args: Args) -> Result<(), String> {
    let Args {
        q,
        batch,
        params,
        tol,
        json,
    } = args;
    match batch {
        Some(source) => batch::each_line(&source, |line| {
            let q = batch::as_key_values(line, &Hybrid::JOINTS)?;
            Ok(singular_report(&q, params.as_deref(), tol)?.json())
        }),
        None => singular(
            q.as_deref().unwrap_or_default(),
            params.as_deref(),
            tol,
            json,
        ),
    }
}

/// What `singular` reports at a configuration.
struct SingularReport {
    r: article::analysis::SingularityReport,
    kind: Option<&'static str>,
    /// `det J_eq` and its condition number, where `J_p` is regular.
    velocity: Option<(f64, f64)>,
    w_m: Option<f64>,
    tol: f64,
}

/// The most sweeps of the SVD behind the condition number (it converges in a few dozen).
const SVD_SWEEPS: usize = 1000;

/// The report at the joints `q` (`key=value` text), factors within `tol` vanishing.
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
    // (the singular values in a bounded number of sweeps: an SVD that does not converge, on
    // entries near the ends of `f64`'s range, is no condition number rather than a hang)
    let velocity = article::analysis::j_eq(&q, &active, &p)
        .ok()
        .filter(|j| j.iter().all(|x| x.is_finite()))
        .map(|j| {
            let condition = j
                .try_svd(false, false, f64::EPSILON, SVD_SWEEPS)
                .map(|svd| {
                    let s = svd.singular_values;
                    let (hi, lo) = (s.max(), s.min());
                    if lo > 0.0 {
                        hi / lo
                    } else {
                        f64::INFINITY
                    }
                });
            (j.determinant(), condition.unwrap_or(f64::NAN))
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
    /// The report as the JSON the README documents.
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
            "det_j_eq": self.velocity.map(|v| v.0),
            "condition_j_eq": self.velocity.map(|v| super::number_json(v.1)),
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
