//! Rust for a mechanism declared as limbs: its rods' constraints, `J_p`, the diagonal of
//! `D`, the singularity factors with their types (every function of the configuration: the
//! chain's joints, then the active limb joints), each active limb joint's step for the
//! inverse, Newton's method on the rods (`forward_near`) and the eliminated forward
//! kinematics. Its actives do not follow from the chain's joints alone (a Delta's shoulder has
//! two angles per position), so the type implements no `dh_runtime::Mechanism`.

use super::dag::Dag;
use super::eliminated::{eliminated_forward, EliminationSite};
use super::items::{joint_of, op_constants, Emitted};
use super::mechanism::determinant_items;
use super::rust::{function, lit, to_literals, Function, Shape};
use crate::cas::{CasError, Poly};
use crate::model::{formula, LimbMechanism};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The items of a mechanism of limbs.
pub fn emit_limb_mechanism(m: &LimbMechanism) -> Result<Emitted, CasError> {
    let chain = &m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let (n, a, k) = (chain.joints.len(), m.active.len(), m.configuration.len());
    let (al, kl, rl) = (lit(a), lit(k), lit(m.rods.len()));
    let mut ops = Vec::new();
    let c = &m.configuration;
    let sing = m.singularities();
    let functions = limb_functions(m, &sing, &params, &mut ops)?;
    let constraints: Vec<&Poly> = m.rods.iter().map(|r| &r.constraint).collect();
    let unfactored = crate::cas::Factorization {
        unit: crate::cas::Q::from(1),
        factors: Vec::new(),
        proved: false,
    };
    let factored = m.det_jp.is_some();
    let det_jp = m.det_jp.as_ref().unwrap_or(&unfactored);
    let det_consts = determinant_items(c, [det_jp, &m.det_js, &m.det_d], &sing)?;
    let det_jp_body = if factored {
        quote! {
            let f = Self::singularity_factors(c, p);
            (f.iter().zip(Self::DET_JP_MULTIPLICITIES))
                .fold(Self::DET_JP_CONSTANT, |d, (x, m)| d * x.powi(m as i32))
        }
    } else {
        quote!(Self::jp(c, p).determinant())
    };
    let texts = |ps: &[&Poly], tag: &str, latex: bool| -> Result<Vec<String>, CasError> {
        (ps.iter())
            .map(|p| formula(tag, p).map(|f| if latex { f.latex } else { f.text }))
            .collect()
    };
    let jp_entries: Vec<&Poly> = m.jp.entries().iter().collect();
    let jp_text = to_literals(&texts(&jp_entries, "jp", false)?);
    let jp_latex = to_literals(&texts(&jp_entries, "jp", true)?);
    let d_text = to_literals(&texts(&m.d.iter().collect::<Vec<_>>(), "d", false)?);
    let constraints_text = to_literals(&texts(&constraints, "c", false)?);
    let names = |v: Vec<String>| to_literals(&v);
    let active = names(m.active.iter().map(|s| s.name().to_string()).collect());
    let rods = names(m.rods.iter().map(|r| r.name.clone()).collect());
    let configuration = names(c.iter().map(|s| s.name().to_string()).collect());
    let points = names(m.points.iter().map(|p| p.name.clone()).collect());
    let frames = names(m.points.iter().map(|p| p.frame.clone()).collect());
    let pl = lit(m.points.len());
    let ends = m.rods.iter().map(|r| {
        let [f, t] = r.ends;
        quote!([#f, #t])
    });
    let carrier = m.carrier.iter().map(|c| match c {
        Some(k) => quote!(Some(#k)),
        None => quote!(None),
    });
    let joint_of = joint_of(&chain.joints, &m.active);
    let jn = lit(jp_text.len());
    let coefficients: Vec<crate::cas::Symbol> =
        m.coefficients.iter().map(|(s, _)| s.clone()).collect();
    let coefficients_fn = if m.elimination.is_some() {
        coefficient_items(m, &coefficients, &params, &mut ops)?
    } else {
        TokenStream::new()
    };
    let forward = match &m.elimination {
        Some(e) => eliminated_forward(
            &EliminationSite {
                chain,
                active: &m.active,
                inputs: (&coefficients, Some(quote!(Self::forward_coefficients))),
                closes: quote!(Self::closes_in_coefficients),
                mechanism_trait: false,
            },
            e,
            &mut ops,
        )?,
        None => TokenStream::new(),
    };
    let op_consts = op_constants(&ops);
    let helpers = runtime_helpers(&params, [n, a, k], factored, det_jp_body);
    let tokens = quote! {
        impl #name {
            /// The actives, in the order of the rows of `jp` and of `D`.
            pub const ACTIVE: [&'static str; #al] = [#(#active),*];
            /// The rods, fixed distances between two points.
            pub const RODS: [&'static str; #rl] = [#(#rods),*];
            /// The configuration every function of both joint sets reads: the chain's joints,
            /// then the active limb joints.
            pub const CONFIGURATION: [&'static str; #kl] = [#(#configuration),*];
            /// The rod that carries each active (`None`: an active chain joint).
            pub const CARRIER: [Option<usize>; #al] = [#(#carrier),*];
            /// The chain joint each active is (`None`: a limb joint).
            pub const JOINT_OF: [Option<usize>; #al] = [#(#joint_of),*];
            /// The points each rod joins, `[from, to]` as indices into `POINTS`.
            pub const ROD_ENDS: [[usize; 2]; #rl] = [#(#ends),*];
            /// The declared points, in the order `points` returns them.
            pub const POINTS: [&'static str; #pl] = [#(#points),*];
            /// The frame each point is declared in (of the chain, or a limb's).
            pub const POINT_FRAMES: [&'static str; #pl] = [#(#frames),*];
            /// The rods' constraints `|to - from|^2 - length^2 = 0`.
            pub const CONSTRAINTS_TEXT: [&'static str; #rl] = [#(#constraints_text),*];
            /// Entries of `J_p` (row-major).
            pub const JP_TEXT: [&'static str; #jn] = [#(#jp_text),*];
            /// Entries of `J_p` in LaTeX.
            pub const JP_LATEX: [&'static str; #jn] = [#(#jp_latex),*];
            /// The diagonal of `D`.
            pub const D_TEXT: [&'static str; #al] = [#(#d_text),*];
            #det_consts
            #op_consts
            #functions
            #coefficients_fn

            #helpers
        }
        #forward
    };
    Ok(Emitted::new(tokens, ops))
}

/// The functions of the configuration, of the chain's joints (`active_steps`, `js`) and of
/// the parameters (`rod_lengths`), each with its operation count.
fn limb_functions(
    m: &LimbMechanism,
    sing: &[crate::model::Singularity],
    params: &proc_macro2::Ident,
    ops: &mut Vec<(String, usize)>,
) -> Result<TokenStream, CasError> {
    let chain = &m.chain;
    let (n, a, k) = (chain.joints.len(), m.active.len(), m.configuration.len());
    let c = &m.configuration;
    let of_c = |what: &str, doc: &str, polys: &[&Poly], shape: Shape, ops: &mut Vec<_>| {
        let (dag, nodes) = Dag::of_polys(c, polys.iter().copied())?;
        ops.push((what.to_string(), dag.ops(&nodes)));
        Ok::<_, CasError>(function(
            &dag,
            &Function::new((k, params), what, doc, &nodes, shape),
        ))
    };
    let constraints: Vec<&Poly> = m.rods.iter().map(|r| &r.constraint).collect();
    let constraints_fn = of_c(
        "constraints",
        "The rods' constraints `|to - from|^2 - length^2` (zero on a consistent \
         configuration), in the order of `RODS`, from the configuration `q` (the values of \
         `CONFIGURATION`).",
        &constraints,
        Shape::Array(m.rods.len()),
        ops,
    )?;
    let jp_fn = of_c(
        "jp",
        "`J_p` from the configuration: `D dTheta/dt = J_p dq/dt`, rows in the order of \
         `ACTIVE` (a rod's: the derivative of half its constraint; an active chain joint's: a \
         unit row), columns in the order of `JOINTS`.",
        &m.jp.entries().iter().collect::<Vec<_>>(),
        Shape::Matrix(a, n),
        ops,
    )?;
    let d_fn = of_c(
        "d_diagonal",
        "The diagonal of `D` from the configuration, in the order of `ACTIVE`: minus the \
         derivative of half the carrying rod's constraint in its active (1 for an active \
         chain joint).",
        &m.d.iter().collect::<Vec<_>>(),
        Shape::Array(a),
        ops,
    )?;
    let sing_fn = of_c(
        "singularity_factors",
        "The value of every singularity factor from the configuration (see \
         `SINGULARITY_TEXT` and `SINGULARITY_TYPES`); a configuration is singular where one \
         vanishes.",
        &sing.iter().map(|s| &s.factor).collect::<Vec<_>>(),
        Shape::Array(sing.len()),
        ops,
    )?;
    let points_fn = of_c(
        "points",
        "Every declared point (in the order of `POINTS`) in the base frame, from the \
         configuration: what a picture of the mechanism needs.",
        &m.points
            .iter()
            .flat_map(|p| p.position.iter())
            .collect::<Vec<_>>(),
        Shape::Points(m.points.len()),
        ops,
    )?;
    let lengths_fn = of_c(
        "rod_lengths",
        "Each rod's length, in the order of `RODS` (from the parameters alone).",
        &m.rods.iter().map(|r| &r.length).collect::<Vec<_>>(),
        Shape::Array(m.rods.len()),
        ops,
    )?;
    let zero = [Poly::zero(), Poly::zero(), Poly::zero()];
    let steps: Vec<&Poly> = (m.steps.iter())
        .flat_map(|s| s.as_ref().unwrap_or(&zero).iter())
        .collect();
    let (dag, nodes) = Dag::of_polys(&chain.joints, steps.iter().copied())?;
    ops.push(("active_steps".into(), dag.ops(&nodes)));
    let steps_fn = function(
        &dag,
        &Function::new(
            (n, params),
            "active_steps",
            "For each active limb joint `x` (order of `ACTIVE`), `[a, b, c]` of its rod's \
             constraint `a cos x + b sin x + c = 0` from the chain's joints: the inverse's \
             last step (zeros for an active chain joint).",
            &nodes,
            Shape::Points(a),
        ),
    );
    let js_fn = {
        let (dag, nodes) = Dag::of_polys(&chain.joints, m.js.entries().iter())?;
        ops.push(("js".into(), dag.ops(&nodes)));
        function(
            &dag,
            &Function::new(
                (n, params),
                "js",
                "`J_s` from the chain's joints: the task rows of the end body's twist at the \
                 tool point, columns in the order of `JOINTS`.",
                &nodes,
                Shape::Matrix(m.task_rows.len(), n),
            ),
        )
    };
    Ok(quote! {
        #constraints_fn
        #jp_fn
        #d_fn
        #sing_fn
        #points_fn
        #lengths_fn
        #steps_fn
        #js_fn
    })
}

/// `forward_coefficients` (the rods' coefficients from the actives), `generic_constraints`
/// (the rods' constraints in the chain's joints and the coefficients) and
/// `closes_in_coefficients`, the
/// eliminated forward solution's closure test.
fn coefficient_items(
    m: &LimbMechanism,
    coefficients: &[crate::cas::Symbol],
    params: &proc_macro2::Ident,
    ops: &mut Vec<(String, usize)>,
) -> Result<TokenStream, CasError> {
    let chain = &m.chain;
    let (n, a) = (chain.joints.len(), m.active.len());
    let (nl, al) = (lit(n), lit(a));
    let (dag, nodes) = Dag::of_polys(&m.active, m.coefficients.iter().map(|(_, v)| v))?;
    ops.push(("forward_coefficients".into(), dag.ops(&nodes)));
    let doc = format!(
        "The rods' coefficients {} (of their constraints in the unknown joints, those that \
         move with the actives) from the actives `q`: what the eliminated univariate is in.",
        (coefficients.iter().map(|s| format!("`{}`", s.name())))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let shape = Shape::Array(coefficients.len());
    let coefficients_fn = function(
        &dag,
        &Function::new((a, params), "forward_coefficients", &doc, &nodes, shape),
    );
    let mut inputs = chain.joints.clone();
    inputs.extend(coefficients.iter().cloned());
    let (dag, nodes) = Dag::of_polys(&inputs, m.generic.iter())?;
    ops.push(("generic_constraints".into(), dag.ops(&nodes)));
    let constraints_fn = function(
        &dag,
        &Function::new(
            (inputs.len(), params),
            "generic_constraints",
            "The rods' constraints from the chain's joints and the rods' coefficients (`q` \
             holds `JOINTS`, then the values of `forward_coefficients`): the forward \
             solution's closure test, without the actives' sines and cosines again.",
            &nodes,
            Shape::Array(nodes.len()),
        ),
    );
    let (il, vl) = (lit(coefficients.len()), lit(inputs.len()));
    Ok(quote! {
        #coefficients_fn
        #constraints_fn

        /// Whether the rods close at the chain's joints `q` to `closure` (each rod's length,
        /// relative), with the rods' coefficients of the actives given.
        pub fn closes_in_coefficients(
            q: &[f64; #nl],
            active: &[f64; #al],
            coefficients: &[f64; #il],
            p: &#params,
            closure: f64,
        ) -> bool {
            let mut v = [0.0; #vl];
            v[..#nl].copy_from_slice(q);
            v[#nl..].copy_from_slice(coefficients);
            let c = Self::generic_constraints(&v, p);
            let scales = Self::loop_scales(p);
            (0..#al).all(|k| match (Self::CARRIER[k], Self::JOINT_OF[k]) {
                (Some(rod), _) => (0.5 * c[rod]).abs() <= closure * scales[k],
                (None, Some(j)) => (q[j] - active[k]).abs() <= closure * (1.0 + active[k].abs()),
                (None, None) => true,
            })
        }
    })
}

/// The functions over the configuration that are the same for every mechanism of limbs (its
/// assembly from the chain's joints and the actives, the determinants, the rods' residuals
/// for Newton's method, `closes` and `forward_near`): `[n, a, k]` chain joints, actives and
/// configuration values; `det_jp_body` evaluates `det J_p`, from its factors where
/// `factored`.
fn runtime_helpers(
    params: &proc_macro2::Ident,
    [n, a, k]: [usize; 3],
    factored: bool,
    det_jp_body: TokenStream,
) -> TokenStream {
    let (nl, al, kl) = (lit(n), lit(a), lit(k));
    quote! {
            /// The configuration of the chain's joints `q` and the actives.
            pub fn configuration(q: &[f64; #nl], active: &[f64; #al]) -> [f64; #kl] {
                let mut c = [0.0; #kl];
                c[..#nl].copy_from_slice(q);
                let mut k = #nl;
                for (a, joint) in active.iter().zip(Self::JOINT_OF) {
                    if joint.is_none() {
                        c[k] = *a;
                        k += 1;
                    }
                }
                c
            }

            /// Whether `det J_p` is factored (its factors among the singularity factors, of
            /// type `A`); where not, `det_jp` evaluates it from `J_p`.
            pub const DET_JP_FACTORED: bool = #factored;

            /// `det J_p` from the configuration: `DET_JP_CONSTANT` times the singularity
            /// factors to their multiplicities where it is factored, else from `J_p`.
            pub fn det_jp(c: &[f64; #kl], p: &#params) -> f64 {
                #det_jp_body
            }

            /// `det J_s` from the configuration, as `DET_JS_CONSTANT` times the singularity
            /// factors to their multiplicities.
            pub fn det_js(c: &[f64; #kl], p: &#params) -> f64 {
                let f = Self::singularity_factors(c, p);
                (f.iter().zip(Self::DET_JS_MULTIPLICITIES))
                    .fold(Self::DET_JS_CONSTANT, |d, (x, m)| d * x.powi(m as i32))
            }

            /// `det D` from the configuration: the product of its diagonal.
            pub fn det_d(c: &[f64; #kl], p: &#params) -> f64 {
                Self::d_diagonal(c, p).iter().product()
            }

            /// Each row's residual at the chain's joints `q` and the actives: half its rod's
            /// constraint, or `q_j - active` for an active chain joint.
            pub fn loop_residuals(q: &[f64; #nl], active: &[f64; #al], p: &#params) -> [f64; #al] {
                let r = Self::constraints(&Self::configuration(q, active), p);
                let mut out = [0.0; #al];
                for (k, o) in out.iter_mut().enumerate() {
                    *o = match (Self::CARRIER[k], Self::JOINT_OF[k]) {
                        (Some(rod), _) => 0.5 * r[rod],
                        (None, Some(j)) => q[j] - active[k],
                        (None, None) => 0.0,
                    };
                }
                out
            }

            fn loop_jp(
                q: &[f64; #nl],
                active: &[f64; #al],
                p: &#params,
            ) -> ::dh_runtime::nalgebra::SMatrix<f64, #al, #nl> {
                Self::jp(&Self::configuration(q, active), p)
            }

            fn loop_scales(p: &#params) -> [f64; #al] {
                let l = Self::rod_lengths(&[0.0; #kl], p);
                Self::CARRIER.map(|c| c.map_or(1.0, |k| l[k].abs() * (1.0 + l[k].abs())))
            }

            /// The rods for Newton's method (`forward_near`, the forward solution's polish).
            #[allow(clippy::type_complexity)]
            pub const NEAR_LOOPS: &'static ::dh_runtime::RodLoops<#params, #nl> =
                &::dh_runtime::RodLoops {
                    residuals: Self::loop_residuals,
                    jp: Self::loop_jp,
                    scales: Self::loop_scales,
                };

            /// Whether the rods close at the chain's joints `q` and the actives to `closure`
            /// (each rod's length, relative).
            pub fn closes(q: &[f64; #nl], active: &[f64; #al], p: &#params, closure: f64) -> bool {
                Self::NEAR_LOOPS.closes(q, active, p, closure)
            }

            /// The configuration with actives `active` nearest `guess`, by Newton's method on
            /// the rods with `J_p` (one solve per iteration): the guess's assembly mode, or
            /// why not (near a type A singularity it stops rather than jump to another mode).
            pub fn forward_near(
                active: &[f64; #al],
                guess: &[f64; #nl],
                p: &#params,
            ) -> Result<::dh_runtime::NearSolution<#nl>, ::dh_runtime::NearError> {
                Self::NEAR_LOOPS.near(active, guess, p, &::dh_runtime::NearOptions::default())
            }

            /// [`Self::forward_near`] with the tolerance, iterations and singular ratio given.
            pub fn forward_near_with(
                active: &[f64; #al],
                guess: &[f64; #nl],
                p: &#params,
                options: &::dh_runtime::NearOptions,
            ) -> Result<::dh_runtime::NearSolution<#nl>, ::dh_runtime::NearError> {
                Self::NEAR_LOOPS.near(active, guess, p, options)
            }
    }
}
