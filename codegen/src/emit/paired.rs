//! Rust for the forward kinematics of a platform held at three points by pairs of legs: its
//! geometry as a straight-line function of the parameters, the plan `dh_runtime`'s
//! `PairedForward` driver runs, and `forward` / `forward_with`.

use super::dag::Dag;
use super::items::forward_api;
use super::rust::{function, lit, string_literal, Function, Shape};
use crate::cas::{CasError, Poly};
use crate::model::{Mechanism, PairedLegs, PAIRED_DEGREE};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The items of a paired platform's forward kinematics, with the op count of its geometry.
pub fn paired_forward(
    m: &Mechanism,
    legs: &PairedLegs,
    ops: &mut Vec<(String, usize)>,
) -> Result<TokenStream, CasError> {
    let chain = &m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let (nl, bl) = (lit(n), lit(PAIRED_DEGREE));
    let outputs: Vec<&Poly> = (legs.anchors.iter().flatten().flatten())
        .chain(legs.platform.iter().flatten())
        .collect();
    let (dag, nodes) = Dag::of_polys(&[], outputs)?;
    ops.push(("forward_geometry_points".into(), dag.ops(&nodes)));
    let geometry = function(
        &dag,
        &Function::new(
            (0, &params),
            "forward_geometry_points",
            "Each of the three points' two anchors, then the three points, from the \
             parameters: platform points and their base anchors, or (`FORWARD_PLAN.inverted`) \
             base points and their platform anchors.",
            &nodes,
            Shape::Points(9),
        ),
    );
    let pairs = legs.pairs.map(|[i, j]| quote!([#i, #j]));
    let inverted = legs.inverted;
    let (held, body) = match inverted {
        false => ("the platform held at three points", "the platform's"),
        true => (
            "the base holding the platform at three of its points",
            "the base's",
        ),
    };
    let described: Vec<String> = (0..3)
        .map(|k| {
            let [i, j] = legs.pairs[k];
            format!(
                "`{}` by `{}` and `{}`",
                legs.names[k],
                m.active[i].name(),
                m.active[j].name()
            )
        })
        .collect();
    let text = string_literal(&format!(
        "{held} ({}): each on the circle where its two legs' spheres meet, {body} side \
         lengths three equations biquadratic in the circles' half-angle tangents, and their two \
         resultants a polynomial of degree {PAIRED_DEGREE} in the first tangent; the points \
         give the pose and the pose the joints",
        described.join(", ")
    ));
    let doc = format!(
        "Every assembly mode for the legs' lengths: {PAIRED_DEGREE} branches, the solved \
         first, each polished by Newton's method and closing the legs to \
         `ForwardOptions::closure`; then one per missing mode, infeasible (a pair of complex \
         roots) or degenerate (two modes meeting at a type A singularity)."
    );
    let (methods, trait_impl) = forward_api(
        (&name, &params),
        [n, m.active.len(), PAIRED_DEGREE],
        (
            &doc,
            quote! {
                /// [`Self::forward`] with the closure tolerance and joint limits.
            },
        ),
    );
    Ok(quote! {
        impl #name {
            /// How the forward kinematics was eliminated.
            pub const FORWARD_ELIMINATION: &'static str = #text;
            /// The degree of the eliminated univariate: the most assembly modes.
            pub const FORWARD_DEGREE: usize = #bl;
            #geometry

            /// The anchors and the platform's points as the driver reads them.
            fn forward_geometry(p: &#params) -> ::dh_runtime::PairedGeometry {
                let g = Self::forward_geometry_points(&[], p);
                (
                    [[g[0], g[1]], [g[2], g[3]], [g[4], g[5]]],
                    [g[6], g[7], g[8]],
                )
            }

            /// The joints of the chain at a pose: the first solution of its inverse.
            fn forward_joints_at(
                pose: &::dh_runtime::nalgebra::Matrix4<f64>,
                p: &#params,
            ) -> Option<[f64; #nl]> {
                Self::inverse(pose, p).solutions().next().map(|s| s.joints)
            }

            /// The forward kinematics as data for `dh_runtime`'s driver.
            pub const FORWARD_PLAN: &'static ::dh_runtime::PairedForward<#params, #nl> =
                &::dh_runtime::PairedForward {
                    joints: Self::JOINTS,
                    pairs: [#(#pairs),*],
                    inverted: #inverted,
                    geometry: Self::forward_geometry,
                    joints_at: Self::forward_joints_at,
                    polish: Self::forward_near,
                    closes: ::dh_runtime::eliminated::actives_close::<Self, #nl>,
                };

            #methods
        }

        #trait_impl
    })
}
