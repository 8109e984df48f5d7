//! Rust for a mechanism's eliminated forward kinematics: the univariate's coefficients and
//! the back-substitution as straight-line functions, the plan `dh_runtime`'s driver walks,
//! and `forward` / `forward_with` with the `ForwardKinematics` impl.

use super::dag::Dag;
use super::items::{forward_api, joint_of};
use super::rust::{function, lit, string_literal, Function, Shape};
use crate::cas::{display, CasError, Poly, Symbol};
use crate::model::{Elimination, SerialChain};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// What the eliminated forward kinematics is written for: a mechanism of legs or of limbs.
pub struct EliminationSite<'a> {
    /// The reference chain, whose joints the forward kinematics gives.
    pub chain: &'a SerialChain,
    /// The actives, in order.
    pub active: &'a [Symbol],
    /// What the univariate is in besides the parameters: the actives, or a mechanism of limbs'
    /// rods' coefficients with the path of the function that gives them from the actives.
    pub inputs: (&'a [Symbol], Option<TokenStream>),
    /// The plan's closure test (a path to a function of `(q, active, p, closure)`).
    pub closes: TokenStream,
    /// Whether the type implements `dh_runtime::Mechanism`, so `ForwardKinematics` too.
    pub mechanism_trait: bool,
}

/// The items of the eliminated forward kinematics, with the op counts of its two functions.
pub fn eliminated_forward(
    m: &EliminationSite,
    e: &Elimination,
    ops: &mut Vec<(String, usize)>,
) -> Result<TokenStream, CasError> {
    let chain = m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let degree = e.degree();
    let (nl, cl, bl) = (lit(n), lit(degree + 1), lit(degree));
    let al = lit(m.active.len());
    let variable = (chain.joints.iter())
        .position(|j| *j == e.variable)
        .unwrap_or(0);
    let is_tangent = e.tangent.is_some();
    // the univariate over the actives
    let (inputs, to_inputs) = (m.inputs.0, &m.inputs.1);
    let (dag, nodes) = Dag::of_polys(inputs, e.univariate.iter())?;
    ops.push(("forward_univariate".into(), dag.ops(&nodes)));
    let x = e.variable.name();
    let tangent = e.in_symbol().name();
    let of = if is_tangent {
        format!("`{tangent} = tan({x} / 2)`")
    } else {
        format!("`{x}`")
    };
    let dropped = dropped_text(e)?;
    let from = match to_inputs {
        None => "the actives (`q` holds them in the order of `ACTIVE`)".to_string(),
        Some(_) => format!(
            "the rods' coefficients (`q` holds {}, from `forward_coefficients`)",
            (inputs.iter().map(|s| format!("`{}`", s.name())))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let univariate_doc = format!(
        "The coefficients (`{tangent}^0` first) of the univariate of degree {degree} in \
         {of} whose real roots are the assembly modes, from {from}: eliminated at build time; \
         {dropped}."
    );
    let raw_name = if to_inputs.is_some() {
        "forward_univariate_in_coefficients"
    } else {
        "forward_univariate"
    };
    let univariate = function(
        &dag,
        &Function::new(
            (inputs.len(), &params),
            raw_name,
            &univariate_doc,
            &nodes,
            Shape::Array(degree + 1),
        ),
    );
    let il = lit(inputs.len());
    let (univariate, plan_inputs, plan_univariate) = match to_inputs {
        None => (
            univariate,
            quote!(::dh_runtime::eliminated::actives_as_inputs::<#params, #nl>),
            quote!(Self::forward_univariate),
        ),
        Some(f) => (
            quote! {
                #univariate
                /// The univariate's coefficients from the actives, through the rods'.
                pub fn forward_univariate(active: &[f64; #al], p: &#params) -> [f64; #cl] {
                    Self::forward_univariate_in_coefficients(&#f(active, p), p)
                }
            },
            f.clone(),
            quote!(Self::forward_univariate_in_coefficients),
        ),
    };
    let back = back_substitution(m, e, &params, ops)?;
    let joint_of = joint_of(&chain.joints, m.active);
    // the actives that are legs' lengths: neither a chain joint nor an angle
    let lengths = (m.active.iter())
        .map(|a| !chain.joints.contains(a) && a.kind() != crate::cas::SymbolKind::Revolute);
    let text = string_literal(&format!(
        "{x} from the real roots of a polynomial of degree {degree} in {} (eliminated: the \
         legs less their multiples of one are linear in the lengths, which Cramer's rule gives \
         as N/D, and the remaining leg times D^2 is the polynomial; {dropped}); {} = N/D",
        if is_tangent {
            format!("{tangent} = tan({x}/2)")
        } else {
            x.to_string()
        },
        e.numerators
            .iter()
            .map(|(s, _)| s.name())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let forward_doc = format!(
        "Every assembly mode for the actives: {degree} branches, the solved first (in \
         increasing order of {of}), each polished by Newton's method and closing the \
         legs to `ForwardOptions::closure`; then one per missing mode, infeasible (a pair of \
         complex roots) or degenerate (two modes meeting at a type A singularity)."
    );
    let (forward_methods, forward_trait) = forward_api(
        (&name, &params),
        [n, m.active.len(), degree],
        (
            &forward_doc,
            quote! {
                /// [`Self::forward`] with the closure tolerance and joint limits.
            },
        ),
    );
    let closes = &m.closes;
    let forward_trait = if m.mechanism_trait {
        forward_trait
    } else {
        TokenStream::new()
    };
    Ok(quote! {
        impl #name {
            /// How the forward kinematics was eliminated.
            pub const FORWARD_ELIMINATION: &'static str = #text;
            /// The degree of the eliminated univariate: the most assembly modes.
            pub const FORWARD_DEGREE: usize = #bl;
            #univariate
            #back

            /// The eliminated forward kinematics as data for `dh_runtime`'s driver.
            #[allow(clippy::type_complexity)]
            pub const FORWARD_PLAN: &'static ::dh_runtime::EliminatedForward<#params, #nl, #cl, #il> =
                &::dh_runtime::EliminatedForward {
                    joints: Self::JOINTS,
                    variable: #variable,
                    tangent: #is_tangent,
                    inputs: #plan_inputs,
                    univariate: #plan_univariate,
                    back: Self::forward_back_at,
                    joint_of: [#(#joint_of),*],
                    lengths: [#(#lengths),*],
                    polish: Self::forward_near,
                    closes: #closes,
                };

            /// [`Self::forward_back_substitution`] at a tangent and the univariate's inputs.
            fn forward_back_at(t: f64, inputs: &[f64; #il], p: &#params) -> [f64; #nl] {
                let mut q = [0.0; #il + 1];
                q[0] = t;
                q[1..].copy_from_slice(inputs);
                Self::forward_back_substitution(&q, p)
            }

            #forward_methods
        }

        #forward_trait
    })
}

/// `forward_back_substitution`: at `[root, actives...]`, each other unknown's numerator at its
/// joint's place and the common denominator at the variable's.
fn back_substitution(
    m: &EliminationSite,
    e: &Elimination,
    params: &proc_macro2::Ident,
    ops: &mut Vec<(String, usize)>,
) -> Result<TokenStream, CasError> {
    let chain = m.chain;
    let n = chain.joints.len();
    let x = e.variable.name();
    let tangent = e.in_symbol().name();
    let mut inputs = vec![e.in_symbol().clone()];
    inputs.extend(m.inputs.0.iter().cloned());
    let outputs: Vec<Poly> = (chain.joints.iter())
        .map(|j| {
            if *j == e.variable {
                e.denominator.clone()
            } else {
                (e.numerators.iter())
                    .find(|(s, _)| s == j)
                    .map_or_else(Poly::zero, |(_, p)| p.clone())
            }
        })
        .collect();
    let (back_dag, back_nodes) = Dag::of_polys(&inputs, outputs.iter())?;
    ops.push((
        "forward_back_substitution".into(),
        back_dag.ops(&back_nodes),
    ));
    let back_doc = format!(
        "At `q = [{tangent}, {}...]`: each unknown length's numerator `N({tangent})` at \
         its joint's place and their common denominator `D({tangent})` at `{x}`'s (zero at \
         the actives that are joints).",
        if m.inputs.1.is_some() {
            "the rods' coefficients"
        } else {
            "actives"
        }
    );
    let back = function(
        &back_dag,
        &Function::new(
            (inputs.len(), params),
            "forward_back_substitution",
            &back_doc,
            &back_nodes,
            Shape::Array(n),
        ),
    );
    Ok(back)
}

/// What the elimination dropped, for the documentation.
fn dropped_text(e: &Elimination) -> Result<String, CasError> {
    Ok(if e.dropped.is_one() {
        "no factor free of the actives divides it".to_string()
    } else {
        format!(
            "the factor `{}`, free of the actives, was dropped from it (degree {} before)",
            display(&e.dropped)?,
            e.degree_before
        )
    })
}
