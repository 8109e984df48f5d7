//! `hybrid ik`: every solution for a pose of platform H.

use super::print_json;
use crate::stdout::say;
use crate::{batch, input};
use dh_runtime::{CoupledSolution, InverseBranch, InverseOptions};
use generated::hybrid::Hybrid;
use serde_json::{json, Value};
use std::io::Write;

/// The inverse solutions.
pub(crate) type InverseSolutions = dh_runtime::InverseSolutions<6, 6, 16>;

/// The arguments of `hybrid ik`.
#[derive(clap::Args)]
pub struct Args {
    /// r11,r12,r13,px,r21,r22,r23,py,r31,r32,r33,pz
    #[arg(long, allow_hyphen_values = true, required_unless_present = "batch")]
    pub pose: Option<String>,
    /// Many poses, one per line of this file (`-`: standard input): 12 numbers as for
    /// --pose or a JSON array of them; one JSON line each.
    #[arg(long, conflicts_with = "pose")]
    pub batch: Option<String>,
    /// Any of L1, b2, b3x, b3z, h1, h2 (cm); the rest from Eq. 68.
    #[arg(long)]
    pub params: Option<String>,
    /// Also the solutions with negative limb lengths.
    #[arg(long)]
    pub negative_lengths: bool,
    /// Active ranges, e.g. L2=30:80,L3=40:100
    #[arg(long)]
    pub limits: Option<String>,
    /// Accept a rotation whose `R^T R` is off the identity by up to this (a pose printed
    /// to a few digits); the default is 1e-6.
    #[arg(long, default_value_t = dh_runtime::RIGID_TOLERANCE, allow_hyphen_values = true)]
    pub rigid_tolerance: f64,
    /// Replace the rotation by the nearest rotation matrix (and say how far it moved)
    /// before solving, for a pose printed to a few digits.
    #[arg(long)]
    pub orthonormalize: bool,
    /// Print JSON (the fields the README documents) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `hybrid ik`.
pub fn run(args: Args) -> Result<(), String> {
    let Args {
        pose,
        batch,
        params,
        negative_lengths,
        limits,
        rigid_tolerance,
        orthonormalize,
        json,
    } = args;
    let request = IkRequest {
        pose: pose.as_deref().unwrap_or_default(),
        params: params.as_deref(),
        negative_lengths,
        limits: limits.as_deref(),
        rigid_tolerance,
        orthonormalize,
        json,
    };
    match batch {
        Some(source) => batch::each_line(&source, |line| {
            let pose = batch::as_pose(line)?;
            let one = IkRequest {
                pose: &pose,
                ..request
            };
            Ok(ik_json(&solve_ik(&one)?))
        }),
        None => ik(&request),
    }
}

/// The inverse solutions as the JSON the README documents.
fn ik_json(s: &InverseSolutions) -> Value {
    let mut solutions = Vec::new();
    let mut rejected = Vec::new();
    for (k, b) in s.iter().enumerate() {
        match b {
            InverseBranch::Solved(x)
            | InverseBranch::Coupled(CoupledSolution { solution: x, .. }) => {
                let [t1, t2, t3, t4, t5, l4] = x.joints;
                let [_, l2, l3, _, l5, l6] = x.active;
                let free = match b {
                    InverseBranch::Coupled(c) => Value::from(c.free),
                    _ => Value::Null,
                };
                solutions.push(json!({
                    "theta1": t1, "theta2": t2, "theta3": t3, "L2": l2, "L3": l3,
                    "theta4": t4, "theta5": t5, "L4": l4, "L5": l5, "L6": l6,
                    "configuration": x.configuration, "free": free,
                }));
            }
            InverseBranch::Degenerate { unknown } => rejected.push(json!({
                "branch": k, "reason": "degenerate", "unknown": unknown})),
            InverseBranch::OutOfRange { active, value } => rejected.push(json!({
                "branch": k, "reason": "out of range", "active": active, "value": value})),
            InverseBranch::Unreachable { deviation } => rejected.push(json!({
                "branch": k, "reason": "unreachable", "deviation": deviation})),
            InverseBranch::NotRigid(d) => rejected.push(json!({
                "branch": k, "reason": "not rigid", "defect": d.to_string()})),
            InverseBranch::Infeasible { unknown, .. } => rejected.push(json!({
                "branch": k, "reason": "infeasible", "unknown": unknown})),
        }
    }
    json!({"solutions": solutions, "rejected_branches": rejected, "configurations": s.configurations()})
}

/// What `hybrid ik` was asked.
#[derive(Clone, Copy)]
struct IkRequest<'a> {
    pose: &'a str,
    params: Option<&'a str>,
    negative_lengths: bool,
    limits: Option<&'a str>,
    rigid_tolerance: f64,
    orthonormalize: bool,
    json: bool,
}

/// How far from 1 a singular value of a rotation `--orthonormalize` replaces may be: a
/// matrix that far from orthogonal is not a rotation printed to a few digits.
const NEAR_ROTATION: f64 = 0.1;

/// The nearest rotation matrix to `t`'s rotation (`U V^T` of its singular value
/// decomposition), and how far the entries moved; a reflection, and a matrix whose singular
/// values are not all within [`NEAR_ROTATION`] of 1, are refused.
fn orthonormalized(
    t: &dh_runtime::nalgebra::Matrix4<f64>,
) -> Result<(dh_runtime::nalgebra::Matrix4<f64>, f64), String> {
    use dh_runtime::nalgebra::Matrix3;
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let svd = r
        .try_svd(true, true, f64::EPSILON, 1000)
        .filter(|svd| svd.singular_values.iter().all(|s| s.is_finite()));
    let Some(svd) = svd else {
        return Err("the rotation has no singular value decomposition".into());
    };
    if let Some(s) = svd
        .singular_values
        .iter()
        .find(|s| (*s - 1.0).abs() > NEAR_ROTATION)
    {
        return Err(format!(
            "the rotation is not near a rotation: a singular value is {s:.3e}, where a rotation's \
             are 1 (--orthonormalize replaces a matrix whose singular values are within \
             {NEAR_ROTATION} of 1)"
        ));
    }
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err("the rotation has no singular value decomposition".into());
    };
    let nearest = u * v_t;
    if nearest.determinant() < 0.0 {
        return Err("the rotation is a reflection (determinant -1): no rotation is near it".into());
    }
    let moved = (nearest - r).abs().max();
    let mut out = *t;
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&nearest);
    Ok((out, moved))
}

/// The inverse kinematics of a request.
fn solve_ik(req: &IkRequest) -> Result<InverseSolutions, String> {
    let mut t = input::pose(req.pose)?;
    let p = input::params(req.params)?;
    if !(req.rigid_tolerance.is_finite() && req.rigid_tolerance >= 0.0) {
        return Err(format!(
            "--rigid-tolerance: {} is not a non-negative number",
            req.rigid_tolerance
        ));
    }
    if req.orthonormalize {
        let (nearest, moved) = orthonormalized(&t)?;
        t = nearest;
        let _ = writeln!(
            std::io::stderr(),
            "note: the rotation was replaced by the nearest rotation matrix (entries moved by up to {moved:.1e})"
        );
    }
    let options = InverseOptions {
        negative_lengths: req.negative_lengths,
        limits: input::limits(req.limits)?,
        rigid_tolerance: req.rigid_tolerance,
        ..InverseOptions::default()
    };
    Hybrid::inverse_with(&t, &p, &options)
        .into_result()
        .map_err(|e| match e {
            dh_runtime::InverseError::NotRigid(_) => format!(
                "{e}; a pose printed to a few digits is accepted with --orthonormalize or a \
                 larger --rigid-tolerance"
            ),
            e => e.to_string(),
        })
}

fn ik(req: &IkRequest) -> Result<(), String> {
    let s = solve_ik(req)?;
    if req.json {
        print_json(&ik_json(&s));
    } else {
        print_inverse(&s);
    }
    Ok(())
}

/// The inverse solutions as a table.
pub(crate) fn print_inverse(s: &InverseSolutions) {
    say!(
        "  {:>2}  {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}  config",
        "i",
        "theta1",
        "theta2",
        "theta3",
        "L2",
        "L3",
        "theta4",
        "theta5",
        "L4",
        "L5",
        "L6"
    );
    for (k, b) in s.iter().enumerate() {
        match b {
            InverseBranch::Solved(x)
            | InverseBranch::Coupled(CoupledSolution { solution: x, .. }) => {
                let [t1, t2, t3, t4, t5, l4] = x.joints;
                let [_, l2, l3, _, l5, l6] = x.active;
                let free = match b {
                    InverseBranch::Coupled(c) => format!("  ({} free: any value)", c.free),
                    _ => String::new(),
                };
                say!(
                    "  {:>2}  {t1:>8.4} {t2:>8.4} {t3:>8.4} {l2:>8.3} {l3:>8.3} {t4:>8.4} {t5:>8.4} {l4:>8.3} {l5:>8.3} {l6:>8.3}  {}{free}",
                    k + 1,
                    x.configuration + 1
                );
            }
            InverseBranch::Degenerate { unknown } => {
                say!("  {:>2}  {unknown} is not determined by the pose", k + 1)
            }
            InverseBranch::OutOfRange { active, value } => {
                say!(
                    "  {:>2}  needs {active} = {value:.4}, outside its limits",
                    k + 1
                )
            }
            InverseBranch::Unreachable { deviation } => {
                say!(
                    "  {:>2}  cannot reach the pose (off by {deviation:.3e})",
                    k + 1
                )
            }
            InverseBranch::NotRigid(d) => say!("  {:>2}  the pose is not rigid: {d}", k + 1),
            InverseBranch::Infeasible { unknown, .. } => {
                say!("  {:>2}  no real {unknown}: out of reach", k + 1)
            }
        }
    }
    say!("  {} distinct configurations", s.configurations());
}
