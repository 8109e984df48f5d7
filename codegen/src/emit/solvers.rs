//! The solvers every mechanism gets from its declaration: `forward`, `inverse`, `actives` and
//! `js` as calls into `dh_runtime`'s drivers with the generated step functions as data, and
//! the `dh_runtime` traits, so that no code is written by hand per mechanism.

use super::chain::{build, check, jacobian_nodes};
use super::dag::{Dag, NodeId};
use super::items::{forward_api, joint_of, Emitted, InverseApi, Solver};
use super::rust::{function, lit, to_literals, Function, Shape};
use crate::cas::{CasError, Poly, Symbol};
use crate::model::{Inverse, InverseStep, Mechanism, SerialChain, TWIST_ROWS};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The joints a polynomial involves, as flags over `joints`.
fn involved(p: &[Poly], joints: &[Symbol]) -> Vec<bool> {
    joints
        .iter()
        .map(|j| p.iter().any(|e| e.involves(j)))
        .collect()
}

/// The branch bits each forward step's result depends on: the steps it reads, and theirs.
fn read_masks(m: &Mechanism) -> Vec<usize> {
    let mut masks: Vec<usize> = Vec::with_capacity(m.forward.len());
    for step in &m.forward {
        let mut mask = 0;
        for (t, earlier) in m.forward.iter().enumerate().take(masks.len()) {
            if step
                .coefficients
                .iter()
                .any(|c| c.involves(&earlier.unknown))
            {
                mask |= (1 << t) | masks[t];
            }
        }
        masks.push(mask);
    }
    masks
}

/// The branch bits that fix the given joints: the steps solving them and what those read.
fn joint_mask(m: &Mechanism, masks: &[usize], joints: &[bool]) -> usize {
    let names = &m.chain.joints;
    m.forward
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            names
                .iter()
                .zip(joints)
                .any(|(j, &on)| on && *j == s.unknown)
        })
        .fold(0, |acc, (s, _)| acc | (1 << s) | masks[s])
}

/// `js`, `actives`, `det_jp`, `det_js`, the forward solver and the `Mechanism` and
/// `ForwardKinematics` impls. `jacobian` is the chain's Jacobian graph and nodes
/// ([`super::ChainGraphs::jacobian`]) when the chain's code was emitted already; without it the
/// graph is built again (the same graph, so the same code).
pub fn emit_mechanism_solvers(
    m: &Mechanism,
    jacobian: Option<&(Dag, Vec<NodeId>)>,
) -> Result<Emitted, CasError> {
    let chain = &m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let a = m.active.len();
    let (nl, al) = (lit(n), lit(a));
    let mut ops = Vec::new();

    // J_s: the task rows of the structured Jacobian
    let built_here;
    let (dag, all) = match jacobian {
        Some((dag, nodes)) => (dag, nodes),
        None => {
            let mut dag = Dag::new(&chain.joints);
            let built = build(&mut dag, chain)?;
            let nodes = jacobian_nodes(&mut dag, chain, &built)?;
            built_here = (dag, nodes);
            (&built_here.0, &built_here.1)
        }
    };
    let rows = m.task_rows.len();
    let js: Vec<_> = m
        .task_rows
        .iter()
        .flat_map(|&r| all[r * n..(r + 1) * n].to_vec())
        .collect();
    check(dag, &js, m.js.entries(), "J_s")?;
    ops.push(("js".to_string(), dag.ops(&js)));
    let task: Vec<&str> = m.task_rows.iter().map(|&r| TWIST_ROWS[r]).collect();
    let js_doc = format!(
        "`J_s` from the joints: the rows `{}` of the twist `[omega; v]` of the end body at the \
         tool point (the task space), columns in the order of `JOINTS`.",
        task.join(", ")
    );
    let js_fn = function(
        dag,
        &Function::new((n, &params), "js", &js_doc, &js, Shape::Matrix(rows, n)),
    );

    let mut known: Vec<Symbol> = chain.joints.clone();
    known.extend(m.legs.iter().map(|l| l.length.clone()));
    let kn = lit(known.len());
    let active_index: Vec<usize> = m
        .active
        .iter()
        .map(|s| known.iter().position(|k| k == s).unwrap_or(0))
        .collect();
    let is_angle: Vec<bool> = known
        .iter()
        .map(|s| s.kind() == crate::cas::SymbolKind::Revolute)
        .collect();

    let forward = if let Some(e) = m.elimination.as_ref().filter(|_| m.forward.is_empty()) {
        super::eliminated::eliminated_forward(
            &super::eliminated::EliminationSite {
                chain,
                active: &m.active,
                inputs: (&m.active, None),
                closes: quote!(::dh_runtime::eliminated::actives_close::<Self, #nl>),
                mechanism_trait: true,
            },
            e,
            &mut ops,
        )?
    } else if let Some(legs) = m.paired.as_ref().filter(|_| m.forward.is_empty()) {
        super::paired::paired_forward(m, legs, &mut ops)?
    } else if m.forward.is_empty() {
        TokenStream::new()
    } else {
        forward_solver(m, &known, &active_index, &is_angle)?
    };
    let rows_l = lit(rows);
    let task = to_literals(&task);
    // tracking needs a square `J_p`: as many actives as joints
    let near = near_items(m);
    let tokens = quote! {
        impl #name {
            /// The rows of the end body's twist `[wx, wy, wz, vx, vy, vz]` that `js` keeps.
            pub const TASK: [&'static str; #rows_l] = [#(#task),*];
            #js_fn

            /// The actives (in the order of `ACTIVE`) of a joint vector: its active joints and
            /// the (positive) lengths of its legs. Every forward solution for these actives
            /// closes the legs; one of them is `q`.
            pub fn actives(q: &[f64; #nl], p: &#params) -> [f64; #al] {
                const INDEX: [usize; #al] = [#(#active_index),*];
                let legs = Self::leg_squared(q, p);
                let mut known = [0.0; #kn];
                let mut i = 0;
                while i < #kn {
                    known[i] = if i < #nl { q[i] } else { legs[i - #nl].sqrt() };
                    i += 1;
                }
                let mut out = [0.0; #al];
                let mut k = 0;
                while k < #al {
                    out[k] = known[INDEX[k]];
                    k += 1;
                }
                out
            }

            /// `det J_p` from the joints, as `DET_JP_CONSTANT` times the singularity factors
            /// to their multiplicities.
            pub fn det_jp(q: &[f64; #nl], p: &#params) -> f64 {
                let f = Self::singularity_factors(q, p);
                let mut d = Self::DET_JP_CONSTANT;
                let mut i = 0;
                while i < f.len() {
                    d *= f[i].powi(Self::DET_JP_MULTIPLICITIES[i] as i32);
                    i += 1;
                }
                d
            }

            /// `det J_s` from the joints, as `DET_JS_CONSTANT` times the singularity factors
            /// to their multiplicities.
            pub fn det_js(q: &[f64; #nl], p: &#params) -> f64 {
                let f = Self::singularity_factors(q, p);
                let mut d = Self::DET_JS_CONSTANT;
                let mut i = 0;
                while i < f.len() {
                    d *= f[i].powi(Self::DET_JS_MULTIPLICITIES[i] as i32);
                    i += 1;
                }
                d
            }
        }

        impl ::dh_runtime::Mechanism<#nl, #al> for #name {
            const ACTIVE: [&'static str; #al] = #name::ACTIVE;
            fn actives(q: &[f64; #nl], p: &#params) -> [f64; #al] {
                #name::actives(q, p)
            }
            fn jp(q: &[f64; #nl], p: &#params) -> ::dh_runtime::nalgebra::SMatrix<f64, #al, #nl> {
                #name::jp(q, p)
            }
            fn d_diagonal(active: &[f64; #al]) -> [f64; #al] {
                #name::d_diagonal(active)
            }
            fn js(q: &[f64; #nl], p: &#params) -> ::dh_runtime::nalgebra::SMatrix<f64, #al, #nl> {
                #name::js(q, p)
            }
            fn det_jp(q: &[f64; #nl], p: &#params) -> f64 {
                #name::det_jp(q, p)
            }
            fn det_js(q: &[f64; #nl], p: &#params) -> f64 {
                #name::det_js(q, p)
            }
        }
        #forward
        #near
    };
    Ok(Emitted::new(tokens, ops))
}

/// `forward_near` and `forward_near_with` for a mechanism with as many actives as joints
/// (tracking needs a square `J_p`).
fn near_items(m: &Mechanism) -> Option<TokenStream> {
    let chain = &m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let (nl, al) = (lit(chain.joints.len()), lit(m.active.len()));
    let joint_of = joint_of(&m.chain.joints, &m.active);
    (m.active.len() == chain.joints.len()).then(|| {
        quote! {
            impl #name {
                /// The configuration with actives `active` in the assembly mode of `guess` (a
                /// control loop's previous sample), by Newton's method on the actives: one
                /// `J_p` solve an iteration, quadratic convergence; an error near a type A
                /// singularity, where the modes meet, or where the residual fails to shrink,
                /// never a solution of another mode reached by a long step.
                pub fn forward_near(
                    active: &[f64; #al],
                    guess: &[f64; #nl],
                    p: &#params,
                ) -> Result<::dh_runtime::NearSolution<#nl>, ::dh_runtime::NearError> {
                    Self::forward_near_with(active, guess, p, &::dh_runtime::NearOptions::default())
                }

                /// [`Self::forward_near`] with its tolerance, iterations and singular ratio.
                pub fn forward_near_with(
                    active: &[f64; #al],
                    guess: &[f64; #nl],
                    p: &#params,
                    options: &::dh_runtime::NearOptions,
                ) -> Result<::dh_runtime::NearSolution<#nl>, ::dh_runtime::NearError> {
                    // the chain joint each active is (`None`: a leg)
                    const JOINT_OF: [Option<usize>; #al] = [#(#joint_of),*];
                    ::dh_runtime::forward_near::<Self, #nl>(active, guess, p, &JOINT_OF, options)
                }
            }
        }
    })
}

/// The forward plan and the calls into the driver.
fn forward_solver(
    m: &Mechanism,
    known: &[Symbol],
    active_index: &[usize],
    is_angle: &[bool],
) -> Result<TokenStream, CasError> {
    let chain = &m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let (nl, al, kn) = (lit(n), lit(m.active.len()), lit(known.len()));
    let s = m.forward.len();
    if s >= 16 {
        return Err(CasError::TooLarge(format!(
            "{s} forward steps make 2^{s} branches; at most 15 steps are supported"
        )));
    }
    let (sl, bl) = (lit(s), lit(1usize << s));
    let placements: Vec<TokenStream> = active_index
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let angle = is_angle.get(i).copied().unwrap_or(false);
            let (k, i) = (lit(k), lit(i));
            if angle {
                quote!(known[#i] = active[#k]; let (s, c) = ::dh_runtime::sin_cos(active[#k]); sc[#i] = [s, c];)
            } else {
                quote!(known[#i] = active[#k];)
            }
        })
        .collect();
    let masks = read_masks(m);
    let unknowns: Vec<usize> = m
        .forward
        .iter()
        .map(|st| known.iter().position(|k| *k == st.unknown).unwrap_or(0))
        .collect();
    let steps: Vec<_> = (1..=s)
        .map(|k| format_ident!("forward_step_{}_sc", k))
        .collect();
    // poses: split at the last named frame inside the table, when there is one
    let rows = chain.decl.rows.len();
    let split = chain
        .decl
        .frames
        .iter()
        .filter(|(_, k)| *k > 0 && *k < rows)
        .max_by_key(|(_, k)| *k);
    let pose = match split {
        Some((frame, k)) => {
            let lower = frame.value.to_lowercase();
            let prefix = format_ident!("frame_{}_sc", lower);
            let suffix = format_ident!("frame_{}_to_end_sc", lower);
            let before = crate::model::frame_transform(chain, *k)?;
            let after = crate::model::frame_to_end(chain, *k)?;
            let pm = joint_mask(m, &masks, &involved(before.entries(), &chain.joints));
            let sm = joint_mask(m, &masks, &involved(after.entries(), &chain.joints));
            quote!(::dh_runtime::PoseMap::Split {
                prefix: Self::#prefix,
                suffix: Self::#suffix,
                prefix_mask: #pm,
                suffix_mask: #sm,
            })
        }
        None => quote!(::dh_runtime::PoseMap::Whole(Self::transform_sc)),
    };
    let doc_forward = format!(
        "Every branch of the forward kinematics for the actives (in the order of `ACTIVE`): \
         the {s} {} steps, two roots each, make {} branches; branch `k` takes the second \
         root at step `s` where bit `s` of `k` is set. Each branch is solved or says why not \
         (infeasible, degenerate, out of range).",
        if chain.decl.forward.is_empty() {
            "found"
        } else {
            "declared"
        },
        1usize << s
    );
    let (forward_methods, forward_trait) = forward_api(
        (&name, &params),
        [n, m.active.len(), 1usize << s],
        (
            &doc_forward,
            quote! {
                /// [`Self::forward`] with tolerances and joint limits.
            },
        ),
    );
    // steps the algebra found (`solve forward;`) say which constraints they combine
    let found_text = chain.decl.forward.is_empty().then(|| {
        let texts: Vec<String> = (m.forward.iter())
            .map(|st| format!("{} from {}", st.unknown.name(), st.source))
            .collect();
        let texts = to_literals(&texts);
        quote! {
            /// The forward steps the algebra found, in order: each unknown from a leg
            /// constraint, or the sum or difference of two.
            pub const FORWARD_SOURCES: [&'static str; #sl] = [#(#texts),*];
        }
    });
    Ok(quote! {
        impl #name {
            #found_text

            /// The known values (the joints, then the legs) and their `[sin, cos]` before the
            /// first forward step: the actives in their places, the sine and cosine of each
            /// active angle.
            #[inline(always)]
            #[allow(unused_mut, clippy::all)]
            pub fn forward_start(active: &[f64; #al]) -> ([f64; #kn], [[f64; 2]; #kn]) {
                let mut known = [0.0; #kn];
                let mut sc = [[0.0, 1.0]; #kn];
                #(#placements)*
                (known, sc)
            }

            /// The declared forward solution as data for `dh_runtime`'s driver.
            #[allow(clippy::type_complexity)]
            pub const FORWARD_PLAN: &'static ::dh_runtime::ForwardPlan<#params, #nl, #kn, #sl, #al> =
                &::dh_runtime::ForwardPlan {
                    known: Self::KNOWN,
                    start: Self::forward_start,
                    unknowns: [#(#unknowns),*],
                    read_masks: [#(#masks),*],
                    steps: [#(Self::#steps),*],
                    pose: #pose,
                    actives: Self::actives,
                };

            #forward_methods

            /// [`Self::forward`] and the end pose of every solved branch, grouped into the
            /// distinct poses.
            pub fn forward_with_poses(
                active: &[f64; #al],
                p: &#params,
            ) -> (::dh_runtime::ForwardSolutions<#nl, #bl>, ::dh_runtime::Poses<#bl>) {
                Self::FORWARD_PLAN.solve_with_poses(active, p, &::dh_runtime::ForwardOptions::default())
            }

            /// Branch `k` of [`Self::forward`] alone: the joints and their `[sin, cos]`.
            #[inline]
            pub fn forward_branch(
                active: &[f64; #al],
                p: &#params,
                k: usize,
            ) -> Result<([f64; #nl], [[f64; 2]; #nl]), ::dh_runtime::ForwardBranch<#nl>> {
                Self::FORWARD_PLAN.branch::<true>(active, p, k)
            }

            /// [`Self::forward_branch`] without the angles (left NaN): only their sines and
            /// cosines, all that the `_sc` functions read.
            #[inline]
            pub fn forward_branch_sin_cos(
                active: &[f64; #al],
                p: &#params,
                k: usize,
            ) -> Result<([f64; #nl], [[f64; 2]; #nl]), ::dh_runtime::ForwardBranch<#nl>> {
                Self::FORWARD_PLAN.branch::<false>(active, p, k)
            }
        }

        #forward_trait
    })
}

/// The inverse plan and the calls into the driver.
pub fn emit_inverse_solver(
    chain: &SerialChain,
    inv: &Inverse,
    mechanism: Option<&Mechanism>,
) -> Result<Emitted, CasError> {
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let index = |s: &Symbol| chain.joints.iter().position(|j| j == s).unwrap_or(0);
    let mut steps = Vec::new();
    let (mut spherical, mut lengths) = (0usize, 0usize);
    let (mut has_row, mut has_azimuth, mut has_translation) = (false, false, false);
    let mut radii = Vec::new();
    for (k, step) in inv.steps.iter().enumerate() {
        let f = format_ident!("inverse_step_{}", k + 1);
        steps.push(match step {
            InverseStep::Spherical(s) => {
                spherical += 1;
                let (polar, azimuth, lone) = (index(&s.polar), index(&s.azimuth), s.lone_is_cos);
                match (&s.row, &s.frame, &s.radius) {
                    (Some(row), _, _) => {
                        has_row = true;
                        quote!(::dh_runtime::InverseStep::Row {
                            row: #row, unit: Self::#f, polar: #polar, azimuth: #azimuth, lone_is_cos: #lone,
                        })
                    }
                    (None, Some(frame), Some(radius)) => {
                        has_translation = true;
                        lengths += 1;
                        radii.push(radius.clone());
                        let radius = index(radius);
                        let frame = if frame == "base" {
                            quote!(None)
                        } else {
                            let fsc = format_ident!("frame_{}_sc", frame.to_lowercase());
                            quote!(Some(Self::#fsc))
                        };
                        quote!(::dh_runtime::InverseStep::Translation {
                            frame: #frame, unit: Self::#f, polar: #polar, azimuth: #azimuth,
                            radius: #radius, lone_is_cos: #lone,
                        })
                    }
                    _ => {
                        return Err(CasError::Unsupported(format!(
                            "inverse step {} reads neither a rotation row nor a translation",
                            k + 1
                        )))
                    }
                }
            }
            InverseStep::Azimuth(a) => {
                has_azimuth = true;
                let j = index(&a.joint);
                let fsc = format_ident!("inverse_step_{}_sc", k + 1);
                quote!(::dh_runtime::InverseStep::Azimuth { joint: #j, cos_sin: Self::#fsc })
            }
        });
    }
    // a mechanism's legs and actives are its emitted constants; a serial chain's actives are
    // its joints
    let (legs_fn, leg_joints, nlegs, active_index, active_names, a) = match mechanism {
        Some(m) => (
            quote!(Self::leg_squared_sc),
            quote!(Self::LEG_JOINTS),
            m.legs.len(),
            quote!(Self::ACTIVE_INDEX),
            quote!(Self::ACTIVE),
            m.active.len(),
        ),
        None => {
            let index = 0..n;
            (
                quote!(|_, _, _| []),
                quote!([]),
                0,
                quote!([#(#index),*]),
                quote!(Self::JOINTS),
                n,
            )
        }
    };
    let other_legs = mechanism.is_some_and(|m| {
        m.legs
            .iter()
            .any(|l| !radii.iter().any(|r| l.squared.involves(r)))
    });
    let most = spherical + lengths + usize::from(other_legs);
    if most >= 16 {
        return Err(CasError::TooLarge(format!(
            "the inverse solution has 2^{most} branches; at most 2^15 are supported"
        )));
    }
    let rotation_done = has_row && has_azimuth;
    let check = if rotation_done && has_translation {
        quote!(None)
    } else {
        let (r, t) = (!rotation_done, !has_translation);
        quote!(Some(::dh_runtime::PoseCheck { transform: Self::transform_sc, rotation: #r, translation: #t }))
    };
    let (nl, ql, sl, ll, al) = (lit(n), lit(n + 9), lit(steps.len()), lit(nlegs), lit(a));
    let doc = format!(
        "Every branch of the inverse kinematics for the pose of the end frame (a rigid \
         transform): {} branches, each solved or why not (degenerate, out of range, unreachable, \
         not rigid). Branch `k` takes the second sign of the spherical angles of step `s` where \
         its bit is set (the last spherical step is bit 0).",
        1usize << spherical
    );
    let (inverse_methods, inverse_trait) = InverseApi {
        name: &name,
        params: &params,
        sizes: [n, a, 1usize << most],
        doc: &doc,
        defaults: quote!(::dh_runtime::InverseOptions::default()),
        solver: Solver::Mechanism,
        given: &[],
    }
    .tokens();
    let tokens = quote! {
        impl #name {
            /// The declared inverse solution as data for `dh_runtime`'s driver.
            #[allow(clippy::type_complexity)]
            pub const INVERSE_PLAN: &'static ::dh_runtime::InversePlan<#params, #nl, #ql, #sl, #ll, #al> =
                &::dh_runtime::InversePlan {
                    joints: Self::JOINTS,
                    active: #active_names,
                    steps: [#(#steps),*],
                    leg_squared: #legs_fn,
                    leg_joints: #leg_joints,
                    active_index: #active_index,
                    check: #check,
                };

            #inverse_methods
        }

        #inverse_trait
    };
    Ok(Emitted::new(tokens, Vec::new()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mechanism's `J_s` and solvers are the same code whether they take the Jacobian's
    /// graph from the chain's emitted code or build it again.
    #[test]
    fn solvers_from_the_chains_graph_are_those_built_anew() {
        let src = include_str!("../../../generated/models/hybrid.dh");
        let load = crate::model::read_relative_to(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated/models"
        )));
        let decl = crate::model::parse_declaration_with(src, &load).unwrap();
        let chain = crate::model::derive_chain(&decl.chains[0]).unwrap();
        let code = super::super::emit_chain(&chain).unwrap();
        assert!(code.reuse.jacobian.is_some());
        let m = crate::model::derive_mechanism_spanned(chain).unwrap();
        let shared = emit_mechanism_solvers(&m, code.reuse.jacobian.as_ref()).unwrap();
        let anew = emit_mechanism_solvers(&m, None).unwrap();
        assert_eq!(shared.tokens.to_string(), anew.tokens.to_string());
        assert_eq!(shared.ops, anew.ops);
    }
}
