//! What every emitter returns, and the items several of them write: the operation-count
//! constants and the inverse kinematics API of a generated type.

use super::dag::{Dag, NodeId};
use super::rust::{lit, string_literal};
use crate::cas::Symbol;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// The items an emitter wrote, the operation count of each function it wrote, and what a
/// later emitter of the same chain takes from it (`R`; nothing for most).
pub struct Emitted<R = ()> {
    /// The items.
    pub tokens: TokenStream,
    /// `(function, operations)`.
    pub ops: Vec<(String, usize)>,
    /// What the emitters after this one reuse.
    pub reuse: R,
}

impl Emitted {
    /// Items and their operation counts, with nothing to reuse.
    pub fn new(tokens: TokenStream, ops: Vec<(String, usize)>) -> Emitted {
        Emitted {
            tokens,
            ops,
            reuse: (),
        }
    }
}

/// What a chain's emitter keeps for the mechanism's and the arm inverse's.
pub struct ChainGraphs {
    /// `transform_lanes` (an item of the chain type's `impl`), for the arm inverse's driver,
    /// which emits it with the inverse.
    pub transform_lanes: TokenStream,
    /// The Jacobian's code graph and its nodes (row-major), kept for a closed-loop
    /// mechanism, whose `J_s` is rows of it ([`super::emit_mechanism_solvers`]).
    pub jacobian: Option<(Dag, Vec<NodeId>)>,
    /// Every function's straight-line program (`transform`, `frames`, the named frames,
    /// `jacobian`, `det_factors`), for a host that runs them without compiling Rust.
    pub programs: Vec<super::program::Program>,
}

/// A chain's emitted code: its items, and the graphs the emitters after it reuse.
pub type ChainCode = Emitted<ChainGraphs>;

/// `pub const NAME_OPS: usize = k;` for each `(name, k)`, documented.
pub(super) fn op_constants(ops: &[(String, usize)]) -> TokenStream {
    ops.iter()
        .map(|(f, k)| {
            let c = format_ident!("{}_OPS", f.to_uppercase());
            let doc = string_literal(&format!("Operations in `{f}`."));
            quote!(#[doc = #doc] pub const #c: usize = #k;)
        })
        .collect()
}

/// Whose inverse the API solves: an arm's (found from its table) or a mechanism's (from its
/// declared steps); they differ in the options' documentation.
#[derive(Clone, Copy)]
pub(super) enum Solver {
    /// A serial arm's closed form, its options the joint limits and a preferred configuration.
    Arm,
    /// A mechanism's declared steps, its options negative lengths and the actives' limits.
    Mechanism,
}

/// The inverse kinematics API of a generated type: `inverse` (with `defaults`) and
/// `inverse_with` over `Self::INVERSE_PLAN`, and the `dh_runtime::InverseKinematics` impl.
pub(super) struct InverseApi<'a> {
    /// The generated type.
    pub name: &'a Ident,
    /// Its parameter struct.
    pub params: &'a Ident,
    /// Joints, actives and branches of the solutions.
    pub sizes: [usize; 3],
    /// The documentation of `inverse`.
    pub doc: &'a str,
    /// The options `inverse` solves with.
    pub defaults: TokenStream,
    /// Whose inverse it is.
    pub solver: Solver,
    /// The joints the caller gives (`solve inverse { free q7; }`): their indices and names.
    pub given: &'a [(usize, String)],
}

impl InverseApi<'_> {
    /// The methods (`inverse`, `inverse_with`), for the type's `impl` block, and the trait
    /// impl, after it.
    pub(super) fn tokens(&self) -> (TokenStream, TokenStream) {
        let InverseApi {
            name,
            params,
            sizes: [n, a, b],
            doc,
            defaults,
            solver,
            given,
        } = self;
        if !given.is_empty() {
            return (self.given_methods(), TokenStream::new());
        }
        let (nl, al, bl): (Literal, Literal, Literal) = (lit(*n), lit(*a), lit(*b));
        let doc = string_literal(doc);
        let with = match solver {
            Solver::Arm => quote! {
                /// [`Self::inverse`] with joint limits, a preferred configuration (the free
                /// joint's value at a singular pose, and the turn of each angle) and tolerances.
            },
            Solver::Mechanism => quote! {
                /// [`Self::inverse`] with negative lengths, limits of the actives and tolerances.
            },
        };
        let methods = quote! {
            #[doc = #doc]
            pub fn inverse(
                pose: &::dh_runtime::nalgebra::Matrix4<f64>,
                p: &#params,
            ) -> ::dh_runtime::InverseSolutions<#nl, #al, #bl> {
                Self::INVERSE_PLAN.solve(pose, p, &#defaults)
            }

            #with
            pub fn inverse_with(
                pose: &::dh_runtime::nalgebra::Matrix4<f64>,
                p: &#params,
                options: &::dh_runtime::InverseOptions<#al>,
            ) -> ::dh_runtime::InverseSolutions<#nl, #al, #bl> {
                Self::INVERSE_PLAN.solve(pose, p, options)
            }
        };
        let trait_impl = quote! {
            impl ::dh_runtime::InverseKinematics<#nl, #al> for #name {
                type Solutions = ::dh_runtime::InverseSolutions<#nl, #al, #bl>;
                fn inverse(pose: &::dh_runtime::nalgebra::Matrix4<f64>, p: &#params) -> Self::Solutions {
                    #name::inverse(pose, p)
                }
            }
        };
        (methods, trait_impl)
    }

    /// `inverse(pose, given, p)` and `inverse_with(pose, given, p, options)` for an arm whose
    /// caller gives some joints, with `GIVEN_JOINTS` naming them. No `InverseKinematics`
    /// impl: its `inverse` takes the pose alone.
    fn given_methods(&self) -> TokenStream {
        let InverseApi {
            params,
            sizes: [n, a, b],
            doc,
            defaults,
            given,
            ..
        } = self;
        let (nl, al, bl): (Literal, Literal, Literal) = (lit(*n), lit(*a), lit(*b));
        let gl = lit(given.len());
        let names = given.iter().map(|(_, name)| name.as_str());
        let pairs = given.iter().enumerate().map(|(k, (j, _))| {
            let (k, j) = (lit(k), lit(*j));
            quote!((#j, given[#k]))
        });
        let pairs = quote!([#(#pairs),*]);
        let listed = given
            .iter()
            .map(|(_, name)| format!("`{name}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let doc = string_literal(&format!(
            "{doc} `given` holds the values of {listed} (`Self::GIVEN_JOINTS`), which every \
             solution keeps; the steps solve for the other joints."
        ));
        quote! {
            /// The joints whose values the caller gives to the inverse, in the order of its
            /// `given` argument.
            pub const GIVEN_JOINTS: [&'static str; #gl] = [#(#names),*];

            #[doc = #doc]
            pub fn inverse(
                pose: &::dh_runtime::nalgebra::Matrix4<f64>,
                given: &[f64; #gl],
                p: &#params,
            ) -> ::dh_runtime::InverseSolutions<#nl, #al, #bl> {
                Self::INVERSE_PLAN.solve_given(pose, &#pairs, p, &#defaults)
            }

            /// [`Self::inverse`] with joint limits, a preferred configuration (the free
            /// joint's value at a singular pose, and the turn of each angle) and tolerances.
            pub fn inverse_with(
                pose: &::dh_runtime::nalgebra::Matrix4<f64>,
                given: &[f64; #gl],
                p: &#params,
                options: &::dh_runtime::InverseOptions<#al>,
            ) -> ::dh_runtime::InverseSolutions<#nl, #al, #bl> {
                Self::INVERSE_PLAN.solve_given(pose, &#pairs, p, options)
            }
        }
    }
}

/// `forward` (with the default options) and `forward_with` over `Self::FORWARD_PLAN`, whose
/// `solve` both drivers share, and the `dh_runtime::ForwardKinematics` impl after the type's
/// `impl` block: `(methods, trait impl)`. `[n, a, b]`: joints, actives, branches; `with`
/// is `forward_with`'s doc comment as tokens. The trait impl is empty for a type that is no
/// `dh_runtime::Mechanism` (a mechanism of limbs: its actives do not follow from its joints).
pub(super) fn forward_api(
    (name, params): (&Ident, &Ident),
    [n, a, b]: [usize; 3],
    (doc, with): (&str, TokenStream),
) -> (TokenStream, TokenStream) {
    let (nl, al, bl): (Literal, Literal, Literal) = (lit(n), lit(a), lit(b));
    let doc = string_literal(doc);
    let methods = quote! {
        #[doc = #doc]
        pub fn forward(active: &[f64; #al], p: &#params) -> ::dh_runtime::ForwardSolutions<#nl, #bl> {
            Self::FORWARD_PLAN.solve(active, p, &::dh_runtime::ForwardOptions::default())
        }

        #with
        pub fn forward_with(
            active: &[f64; #al],
            p: &#params,
            options: &::dh_runtime::ForwardOptions<#nl>,
        ) -> ::dh_runtime::ForwardSolutions<#nl, #bl> {
            Self::FORWARD_PLAN.solve(active, p, options)
        }
    };
    let trait_impl = quote! {
        impl ::dh_runtime::ForwardKinematics<#nl, #al> for #name {
            type Solutions = ::dh_runtime::ForwardSolutions<#nl, #bl>;
            fn forward(active: &[f64; #al], p: &#params) -> Self::Solutions {
                #name::forward(active, p)
            }
        }
    };
    (methods, trait_impl)
}

/// The chain joint each active is (`Some(index)`), or `None` for a leg's length, as the
/// entries of a `JOINT_OF` array.
pub(super) fn joint_of(joints: &[Symbol], active: &[Symbol]) -> Vec<TokenStream> {
    (active.iter())
        .map(|a| match joints.iter().position(|j| j == a) {
            Some(k) => quote!(Some(#k)),
            None => quote!(None),
        })
        .collect()
}
