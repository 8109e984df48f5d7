//! Where a chain came from, as constants: the joints' ranges a declaration gives, a URDF
//! chain's file and snapped angles, each limb read from a URDF file, and what each limb closed
//! at a point was reduced to.

use super::rust::{float_tokens, string_literal};
use crate::model::SerialChain;
use proc_macro2::TokenStream;
use quote::quote;

/// `f64` bounds as Rust: infinities by name.
fn bound(x: f64) -> TokenStream {
    if x.is_finite() {
        quote!(#x)
    } else {
        float_tokens(x)
    }
}

/// `JOINT_LIMITS` where the declaration gives ranges, a URDF chain's origin and snaps, and
/// what each limb closed at a point became.
pub(super) fn origin_items(chain: &SerialChain) -> TokenStream {
    let mut out = TokenStream::new();
    if let Some(limits) = &chain.decl.limits {
        let n = limits.len();
        let pairs = limits.iter().map(|&(lo, hi)| {
            let (lo, hi) = (bound(lo), bound(hi));
            quote!((#lo, #hi))
        });
        out.extend(quote! {
            /// Each joint's range `(lower, upper)`, as declared (a URDF's `limit`; a continuous
            /// joint is unbounded); the inverse kinematics keeps to them by default.
            #[allow(clippy::approx_constant)]
            pub const JOINT_LIMITS: [(f64, f64); #n] = [#(#pairs),*];
        });
    }
    if let Some(u) = &chain.decl.urdf {
        let doc = format!(
            "Where the chain comes from: the URDF file `{}`, from link `{}` to link `{}`.",
            u.file, u.links.0, u.links.1
        );
        let doc = string_literal(&doc);
        let source = format!("{} {} {}", u.file, u.links.0, u.links.1);
        let n = u.snaps.len();
        let snaps = &u.snaps;
        out.extend(quote! {
            #[doc = #doc]
            pub const URDF_SOURCE: &'static str = #source;
            /// The angles the declaration's `snap` brought to multiples of `pi/12`, one line
            /// each: which, from what, by how much.
            pub const URDF_SNAPS: [&'static str; #n] = [#(#snaps),*];
        });
    }
    let limbs: Vec<String> = (chain.decl.limbs.iter())
        .filter_map(|l| {
            let (u, _) = l.urdf.as_ref()?;
            let joints: Vec<String> = (l.joints.iter())
                .map(|j| format!("`{}`", j.symbol.name()))
                .collect();
            let snapped = match u.snaps.len() {
                0 => String::new(),
                _ => format!("; snapped: {}", u.snaps.join("; ")),
            };
            Some(format!(
                "limb `{}`: {} from `{}` to `{}`, joints {} (the file's ranges are not \
                 bounds of the mechanism's solvers){snapped}",
                l.name.value,
                u.file,
                u.links.0,
                u.links.1,
                joints.join(", ")
            ))
        })
        .collect();
    if !limbs.is_empty() {
        let n = limbs.len();
        out.extend(quote! {
            /// Each limb read from a URDF file: the file, its links and joints, and the
            /// angles snapped, one line each.
            pub const LIMB_SOURCES: [&'static str; #n] = [#(#limbs),*];
        });
    }
    let closures = &chain.decl.closures;
    if !closures.is_empty() {
        let n = closures.len();
        out.extend(quote! {
            /// Each limb closed at a point through passive joints, and the rod or leg it
            /// was reduced to (its passive angles are not solved for), one line each.
            pub const CLOSURES: [&'static str; #n] = [#(#closures),*];
        });
    }
    out
}
