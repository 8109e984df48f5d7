//! Rust for the closed-form inverse of a serial arm: one coefficient function per derived
//! step, the plan that hands them to `dh_runtime`'s driver, and `inverse` / `inverse_with`.

use super::dag::Dag;
use super::items::{op_constants, Emitted, InverseApi, Solver};
use super::rust::{function, function_sc_of_first, lit, to_literals, Function, Shape};
use crate::cas::{display, CasError};
use crate::model::{describe_mirror, ArmInverse, ArmStepKind, ArmTask, SerialChain, TaskRotation};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The items of the arm's inverse and the operation count of each step; `transform_lanes`
/// is the chain's ([`super::ChainGraphs::transform_lanes`]), which its driver checks with.
pub fn emit_arm_inverse(
    chain: &SerialChain,
    inv: &ArmInverse,
    transform_lanes: &TokenStream,
) -> Result<Emitted, CasError> {
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let mut inputs = chain.joints.clone();
    inputs.extend(inv.pose.iter().cloned());
    let q = inputs.len();
    let mut items = Vec::new();
    let mut steps = Vec::new();
    let mut ops = Vec::new();
    let mut texts = Vec::new();
    let mut two_roots = 0usize;
    for (k, step) in inv.steps.iter().enumerate() {
        let code = step_code(chain, inv, k, (&inputs, &params))?;
        if matches!(step.kind, ArmStepKind::Trig | ArmStepKind::Quadratic) {
            two_roots += 1;
        }
        items.extend(code.items);
        steps.push(code.plan);
        texts.push(code.text);
        ops.push(code.ops);
    }
    let total: usize = ops.iter().map(|(_, k)| k).sum();
    let op_consts = op_constants(&ops);
    let (nl, ql, sl, tn) = (lit(n), lit(q), lit(steps.len()), lit(texts.len()));
    let branches = 1usize << two_roots;
    let on_task = if inv.task.is_full() {
        String::new()
    } else {
        format!(
            " The chain controls the task `{}` of the pose: the steps read that part, each \
             solution reproduces it, and one whose pose is off elsewhere is unreachable (with \
             how far), or solved with that distance where the options accept it.",
            inv.task.describe()
        )
    };
    let doc = format!(
        "Every branch of the closed-form inverse kinematics for the pose of the end frame (a \
         rigid transform): {branches} branches, each solved, coupled (a singular pose: one \
         consistent solution and how the joints move with the free one), infeasible (out of \
         reach), out of range or not rigid. Branch `k` takes the second root of two-root step \
         `s` where its bit is set (the last such step is bit 0).{on_task}"
    );
    let task = task_tokens(&inv.task);
    // a mechanism's inverse (its pose determines its chain's joints): the chain's, then the
    // actives of each solution; its options are the actives'
    let mechanism = !chain.decl.legs.is_empty() || !chain.decl.rods.is_empty();
    let actives = chain.decl.active.len();
    // a mechanism of limbs: two roots for each active limb joint on each chain branch
    let limb_actives = (chain.decl.active.iter())
        .filter(|a| !chain.joints.contains(&a.value))
        .count();
    let chain_branches = branches;
    let branches = if chain.decl.rods.is_empty() {
        branches
    } else {
        branches << limb_actives
    };
    // declared joint limits (a URDF's) are the inverse's by default
    let defaults = if chain.decl.limits.is_some() && !mechanism {
        quote!(::dh_runtime::InverseOptions {
            limits: Some(Self::JOINT_LIMITS),
            ..::dh_runtime::InverseOptions::default()
        })
    } else {
        quote!(::dh_runtime::InverseOptions::default())
    };
    let given: Vec<(usize, String)> = (chain.decl.free_joints.iter())
        .filter_map(|g| {
            let j = chain.joints.iter().position(|s| *s == g.value)?;
            Some((j, g.value.name().to_string()))
        })
        .collect();
    let (inverse_methods, inverse_trait) = InverseApi {
        name: &name,
        params: &params,
        sizes: [n, if mechanism { actives } else { n }, branches],
        doc: &doc,
        defaults,
        solver: if mechanism {
            Solver::Mechanism
        } else {
            Solver::Arm
        },
        given: &given,
    }
    .tokens();
    let arm_plan = quote! {
        ::dh_runtime::ArmPlan {
            joints: Self::JOINTS,
            revolute: Self::REVOLUTE,
            steps: [#(#steps),*],
            transform_lanes: Self::transform_lanes::<4>,
            task: #task,
        }
    };
    let plan = if !chain.decl.rods.is_empty() {
        let al = lit(actives);
        let joint_of = super::items::joint_of(
            &chain.joints,
            &(chain.decl.active.iter().map(|a| a.value.clone())).collect::<Vec<_>>(),
        );
        let cl = lit(chain_branches);
        quote! {
            /// The derived inverse as data for `dh_runtime`'s driver: the chain's joints from
            /// the pose, then each active limb joint from its rod (two roots each).
            #[allow(clippy::type_complexity)]
            pub const INVERSE_PLAN: &'static ::dh_runtime::LimbInverse<#params, #nl, #ql, #sl, #al, #cl> =
                &::dh_runtime::LimbInverse {
                    arm: #arm_plan,
                    steps: Self::active_steps,
                    joint_of: [#(#joint_of),*],
                    active: Self::ACTIVE,
                };
            /// The chain's branches, each giving `2^k` branches for the `k` active limb joints.
            pub const INVERSE_CHAIN_BRANCHES: usize = #cl;
        }
    } else if mechanism {
        let al = lit(actives);
        quote! {
            /// The derived inverse as data for `dh_runtime`'s driver: the chain's joints from
            /// the pose, then the actives.
            #[allow(clippy::type_complexity)]
            pub const INVERSE_PLAN: &'static ::dh_runtime::FoundInverse<#params, #nl, #ql, #sl, #al> =
                &::dh_runtime::FoundInverse {
                    arm: #arm_plan,
                    actives: Self::actives,
                    active: Self::ACTIVE,
                };
        }
    } else {
        quote! {
            /// The derived inverse as data for `dh_runtime`'s driver.
            #[allow(clippy::type_complexity)]
            pub const INVERSE_PLAN: &'static ::dh_runtime::ArmPlan<#params, #nl, #ql, #sl> =
                &#arm_plan;
        }
    };
    let texts = to_literals(&texts);
    // a full pose's inverse keeps the items it had before tasks
    let task_const = (!inv.task.is_full()).then(|| {
        let described = inv.task.describe();
        quote! {
            /// The part of the pose the inverse controls (`position + yaw`, ...).
            pub const INVERSE_TASK: &'static str = #described;
        }
    });
    let tokens = quote! {
        impl #name {
            /// The derived steps of the inverse, one line each: the joint, the equations, where
            /// they come from.
            pub const INVERSE_TEXT: [&'static str; #tn] = [#(#texts),*];
            #task_const
            /// Operations in all the inverse's step functions together (each runs once per
            /// node of the branch tree).
            pub const INVERSE_OPS: usize = #total;
            #op_consts
            #(#items)*
            #transform_lanes

            #plan

            #inverse_methods
        }

        #inverse_trait
    };
    Ok(Emitted::new(tokens, ops))
}

/// One step of the arm's inverse as code.
struct StepCode {
    /// Its coefficient function and the `_sc` variant.
    items: [TokenStream; 2],
    /// Its entry of the plan (`::dh_runtime::ArmStep::...`).
    plan: TokenStream,
    /// Its line of `INVERSE_TEXT`.
    text: String,
    /// `(function, operations)`.
    ops: (String, usize),
}

/// Step `k` of `inv` as code: its coefficients (of the joints, then the pose `inputs`) as a
/// function, its documentation and its entry of the plan.
fn step_code(
    chain: &SerialChain,
    inv: &ArmInverse,
    k: usize,
    (inputs, params): (&[crate::cas::Symbol], &proc_macro2::Ident),
) -> Result<StepCode, CasError> {
    let step = &inv.steps[k];
    let n = chain.joints.len();
    let q = inputs.len();
    let fname = format!("inverse_step_{}", k + 1);
    let (dag, nodes) = Dag::of_polys(inputs, step.coefficients.iter())?;
    let ops = (fname.clone(), dag.ops(&nodes));
    let joint = step.joint.name();
    let (what, form) = match step.kind {
        ArmStepKind::Trig => ("two roots", format!("a cos {joint} + b sin {joint} + c = 0: [a, b, c]")),
        ArmStepKind::Pair => (
            "one root",
            format!("a1 cos {joint} + b1 sin {joint} + c1 = 0, a2 cos {joint} + b2 sin {joint} + c2 = 0: [a1, b1, c1, a2, b2, c2]"),
        ),
        ArmStepKind::Linear => ("one root", format!("a {joint} + b = 0: [a, b]")),
        ArmStepKind::Quadratic => ("two roots", format!("a {joint}^2 + b {joint} + c = 0: [a, b, c]")),
    };
    let vanishing = match &step.on_poses {
        Some(p) => format!(
            " On the poses the arm reaches, its {} is `{}`: where that vanishes the step leaves `{joint}` free.",
            match step.kind {
                ArmStepKind::Pair => "determinant",
                ArmStepKind::Trig => "`a^2 + b^2`",
                _ => "leading coefficient",
            },
            display(p)?
        ),
        None => String::new(),
    };
    let doc = format!(
        "Step {} of the inverse ({what}): `{form}`, from {}, in the joints before it and the \
         pose (`q` holds the joints, then the rotation row-major, then the translation).{vanishing}",
        k + 1,
        step.sources.join(" and ")
    );
    let mirror = step
        .mirror
        .zip(mirror_partner(inv, k))
        .map(|(m, (partner, cos, sin))| {
            let of = inv.steps[m.of].joint.name().to_string();
            (partner, cos, sin, of, describe_mirror(joint, m.cos, m.sin))
        });
    let (mirrored, doc) = match &mirror {
        Some((_, _, _, of, formula)) => (
            format!(
                "; {joint} = {formula} (of its value at the first root) at the second root of {of}"
            ),
            format!(
                "{doc} At the second root of `{of}`, `{joint}` is `{formula}` of its value at \
                 the first: its equations with that root's signs substituted are its own in \
                 that value, so the driver skips this step there."
            ),
        ),
        None => (String::new(), doc),
    };
    let text = format!(
        "{joint}: {form}, from {}{mirrored}",
        step.sources.join(" and ")
    );
    let f = Function::new((q, params), &fname, &doc, &nodes, Shape::Array(nodes.len()));
    let items = [function(&dag, &f), function_sc_of_first(&dag, &f, n)];
    let j = chain
        .joints
        .iter()
        .position(|s| *s == step.joint)
        .unwrap_or(0);
    let fsc = format_ident!("{}_sc", fname);
    let plan = match step.kind {
        ArmStepKind::Trig => {
            let l = step.length_scaled;
            quote!(::dh_runtime::ArmStep::Trig { joint: #j, coefficients: Self::#fsc, length_scaled: #l })
        }
        ArmStepKind::Pair => {
            let l = step.length_scaled;
            let mirror = match &mirror {
                Some((partner, cos, sin, _, _)) => {
                    quote!(Some(::dh_runtime::Mirror { partner: #partner, cos: #cos, sin: #sin }))
                }
                None => quote!(None),
            };
            quote!(::dh_runtime::ArmStep::Pair { joint: #j, coefficients: Self::#fsc, length_scaled: #l, mirror: #mirror })
        }
        ArmStepKind::Linear => {
            quote!(::dh_runtime::ArmStep::Linear { joint: #j, coefficients: Self::#fsc })
        }
        ArmStepKind::Quadratic => {
            quote!(::dh_runtime::ArmStep::Quadratic { joint: #j, coefficients: Self::#fsc })
        }
    };
    Ok(StepCode {
        items,
        plan,
        text,
        ops,
    })
}

/// A mirrored step's `(partner, cos, sin)` for the runtime's `Mirror`: the partner node
/// differs in the branch bit of the two-root step mirrored.
pub(crate) fn mirror_partner(inv: &ArmInverse, k: usize) -> Option<(usize, f64, f64)> {
    let m = inv.steps.get(k)?.mirror?;
    let between = inv
        .steps
        .get(m.of + 1..k)?
        .iter()
        .filter(|s| matches!(s.kind, ArmStepKind::Trig | ArmStepKind::Quadratic))
        .count();
    Some((1usize << between, f64::from(m.cos), f64::from(m.sin)))
}

/// The runtime's `PoseTask` of a task.
fn task_tokens(task: &ArmTask) -> TokenStream {
    if task.is_full() {
        return quote!(::dh_runtime::PoseTask::FULL);
    }
    let [x, y, z] = task.position;
    let rotation = match task.rotation {
        TaskRotation::Free => quote!(Free),
        TaskRotation::Yaw => quote!(Yaw),
        TaskRotation::Direction => quote!(Direction),
        TaskRotation::Full => quote!(Full),
    };
    quote!(::dh_runtime::PoseTask {
        position: [#x, #y, #z],
        rotation: ::dh_runtime::TaskRotation::#rotation,
    })
}
