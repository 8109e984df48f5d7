//! Exact computer algebra and code generation for the kinematics of robot manipulators.
//!
//! The [`cas`] module is an in-tree computer algebra system built for the expressions that
//! kinematics produces: polynomials over the rationals in parameters, joint variables,
//! `cos`/`sin` of joint angles and square roots of integers. Every expression has a
//! canonical form that decides equality exactly.
//!
//! ```
//! use codegen::cas::{Expr, Symbol, canonical};
//!
//! let t = Expr::sym(&Symbol::revolute("theta1"));
//! let one = t.cos().pow(2) + t.sin().pow(2);
//! assert!(canonical(&one).unwrap().is_one());
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod build;
pub mod cas;
pub mod description;
pub mod emit;
pub mod kinematics;
pub mod loaded;
pub mod model;

/// From declaration text to the emitted items of every chain in it (the pipeline shared by
/// `dh_chain!` and the build step).
///
/// Each chain is derived within [`cas::limits::MAX_CHAIN_WORK`] term products (a chain with
/// legs within [`cas::limits::MAX_MECHANISM_WORK`]) and the whole
/// declaration within [`cas::limits::MAX_DECLARATION_WORK`]: a chain that would take longer is
/// refused with an error at its name.
///
/// A call holds no memory of the algebra after it returns: the expressions and the atoms it
/// interned are released (its output is tokens, so nothing refers to them), and a host that
/// expands declarations for ever on one thread (a proc-macro server) stays bounded.
///
/// A URDF file the declaration names is read relative to the current directory; see
/// [`expand_declaration_with`].
pub fn expand_declaration(src: &str) -> Result<proc_macro2::TokenStream, model::DeclError> {
    expand_declaration_with(src, &model::read_relative_to(std::path::Path::new(".")))
}

/// [`expand_declaration`], reading the files the declaration names with `load` (the build
/// step reads them beside the model file, `dh_chain!` in the crate's folder).
pub fn expand_declaration_with(
    src: &str,
    load: model::FileLoader<'_>,
) -> Result<proc_macro2::TokenStream, model::DeclError> {
    let out = cas::released(|| cas::with_expansion_memo(|| expand(src, load)));
    cas::Expr::release_unused();
    out
}

/// From declaration text to every chain's derivation as data: programs, formulas and the
/// determinant's factors ([`loaded::LoadedChain`]), for a host that evaluates them without
/// compiling Rust. The same budgets, errors and memory release as [`expand_declaration_with`].
pub fn load_declaration_with(
    src: &str,
    load: model::FileLoader<'_>,
) -> Result<Vec<loaded::LoadedChain>, model::DeclError> {
    let out = cas::released(|| {
        cas::with_expansion_memo(|| {
            each_chain(src, load, |_, chain| {
                loaded::load_chain(chain).map_err(Failure::Cas)
            })
        })
    });
    cas::Expr::release_unused();
    out
}

/// A declaration error, or a budget spent (reported at the chain that spent it).
enum Failure {
    Decl(model::DeclError),
    Cas(cas::CasError),
}

impl From<cas::CasError> for Failure {
    fn from(e: cas::CasError) -> Failure {
        Failure::Cas(e)
    }
}

fn expand(
    src: &str,
    load: model::FileLoader<'_>,
) -> Result<proc_macro2::TokenStream, model::DeclError> {
    let mut out = proc_macro2::TokenStream::new();
    for tokens in each_chain(src, load, expand_chain)? {
        out.extend(tokens);
    }
    Ok(out)
}

/// `per_chain` of every chain of the declaration `src`, each within its budget and all within
/// the declaration's, a failure reported at the chain's name (or at its text, for an error
/// the chain's derivation places).
fn each_chain<T>(
    src: &str,
    load: model::FileLoader<'_>,
    per_chain: impl Fn(&str, &model::ChainDecl) -> Result<T, Failure>,
) -> Result<Vec<T>, model::DeclError> {
    let at_start = |e: cas::CasError| model::DeclError {
        offset: 0,
        len: 1,
        line: 1,
        column: 1,
        message: e.to_string(),
    };
    let decl = match cas::limits::with_work_limit(cas::limits::MAX_DECLARATION_WORK, || {
        model::parse_declaration_with(src, load).map_err(Failure::Decl)
    }) {
        Ok(d) => d,
        Err(Failure::Decl(e)) => return Err(e),
        Err(Failure::Cas(e)) => return Err(at_start(e)),
    };
    let mut out = Vec::with_capacity(decl.chains.len());
    let mut total = 0u64;
    for chain in &decl.chains {
        let at_chain = |message: String| {
            let (line, column) = cas::position(src, chain.name.offset);
            model::DeclError {
                offset: chain.name.offset,
                len: chain.name.value.len().max(1),
                line,
                column,
                message: format!("chain `{}`: {message}", chain.name.value),
            }
        };
        let left = cas::limits::MAX_DECLARATION_WORK.saturating_sub(total);
        let before = cas::limits::work_spent();
        let own = match chain.legs.is_empty() && chain.rods.is_empty() {
            true => cas::limits::MAX_CHAIN_WORK,
            false => cas::limits::MAX_MECHANISM_WORK,
        };
        let limit = own.min(left);
        let code = cas::limits::with_work_limit(limit, || per_chain(src, chain));
        total = total.saturating_add(cas::limits::work_spent().saturating_sub(before));
        match code {
            Ok(t) => out.push(t),
            Err(Failure::Decl(e)) => return Err(e),
            Err(Failure::Cas(cas::CasError::TooLarge(m))) if limit < own => {
                return Err(at_chain(format!(
                    "{m}; the chains before it spent the declaration's budget of {} term \
                     products, so split the declaration",
                    cas::limits::MAX_DECLARATION_WORK
                )))
            }
            Err(Failure::Cas(cas::CasError::TooLarge(m))) => {
                return Err(at_chain(format!("{m}; simplify the declaration")))
            }
            Err(Failure::Cas(e)) => return Err(at_chain(e.to_string())),
        }
    }
    Ok(out)
}

/// A derivation's error at the text it is about (the name under `offset`), or at the chain
/// where that is the chain's name or the error is a budget's; `what` names the derivation.
fn spanned(
    src: &str,
    chain: &model::ChainDecl,
    offset: usize,
    e: cas::CasError,
    what: &str,
) -> Failure {
    match e {
        cas::CasError::TooLarge(_) => Failure::Cas(e),
        e if offset == chain.name.offset => Failure::Cas(e),
        e => {
            let (line, column) = cas::position(src, offset);
            let len = src[offset..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(1)
                .max(1);
            Failure::Decl(model::DeclError {
                offset,
                len,
                line,
                column,
                message: format!("{what} of `{}`: {e}", chain.name.value),
            })
        }
    }
}

/// One chain: derived, emitted, with its mechanism and its inverse solution.
/// Where a chain's arm inverse stopped: its search, or writing the code of the one it found.
enum ArmInverseFailure {
    Search(cas::CasError),
    Code(cas::CasError),
}

/// The general elimination of an arm whose closed-form search failed with `failed`, emitted.
fn general_inverse(
    derived: &model::SerialChain,
    failed: cas::CasError,
    share: impl Fn() -> u64,
) -> Result<emit::Emitted, ArmInverseFailure> {
    let g = cas::limits::with_work_limit(share(), || model::general_after(derived, failed))
        .map_err(ArmInverseFailure::Search)?;
    cas::limits::with_work_limit(share(), || emit::emit_general_inverse(derived, &g))
        .map_err(ArmInverseFailure::Code)
}

fn expand_chain(src: &str, chain: &model::ChainDecl) -> Result<proc_macro2::TokenStream, Failure> {
    let mut out = proc_macro2::TokenStream::new();
    let derived = model::derive_chain(chain)?;
    let code = emit::emit_chain(&derived)?;
    out.extend(code.tokens);
    if !chain.rods.is_empty() {
        let m = model::derive_limb_mechanism(derived.clone())
            .map_err(|(offset, e)| spanned(src, chain, offset, e, "mechanism"))?;
        out.extend(emit::emit_limb_mechanism(&m)?.tokens);
    }
    let mechanism = if chain.legs.is_empty() {
        None
    } else {
        let m = model::derive_mechanism_spanned(derived.clone())
            .map_err(|(offset, e)| spanned(src, chain, offset, e, "forward solution"))?;
        out.extend(emit::emit_mechanism(&m)?.tokens);
        out.extend(emit::emit_mechanism_solvers(&m, code.reuse.jacobian.as_ref())?.tokens);
        Some(m)
    };
    // a six-joint arm, or one of fewer joints that declares its task
    let arm = chain.legs.is_empty()
        && chain.inverse.is_empty()
        && (chain.joints.len() == 6 || chain.task.is_some());
    // a paired platform's forward kinematics reads the chain's joints off the poses it finds
    let paired = mechanism.as_ref().is_some_and(|m| m.paired.is_some());
    if arm || chain.inverse_requested || paired {
        let mut derived = derived.clone();
        derived.decl.inverse_requested |= paired;
        // a six-joint arm gets its closed-form inverse where the table decouples; where it
        // does not, the reason is a documented constant rather than an error, unless the
        // declaration asks for the inverse (`solve inverse;`)
        // at most half of what the chain has left, so that a search that runs out leaves the
        // chain its emission
        let share = || model::limits::MAX_ARM_INVERSE_WORK.min(cas::limits::remaining() / 2);
        let work = share();
        let search = cas::limits::with_work_limit(work, || model::derive_arm_inverse(&derived));
        // an inverse found can still be too large to write out (its coefficients displayed,
        // its code checked): that too leaves the chain its emission, within the same share
        let emitted = match search {
            // a six-revolute arm the closed forms do not reach
            // (or one whose search ran out): the general elimination
            Err(e @ (cas::CasError::Unsupported(_) | cas::CasError::TooLarge(_))) if !paired => {
                general_inverse(&derived, e, share)
            }
            search => search
                .map_err(ArmInverseFailure::Search)
                .and_then(|inverse| {
                    cas::limits::with_work_limit(share(), || {
                        emit::emit_arm_inverse(&derived, &inverse, &code.reuse.transform_lanes)
                    })
                    .map_err(ArmInverseFailure::Code)
                }),
        };
        match emitted {
            Ok(emitted) => out.extend(emitted.tokens),
            Err(ArmInverseFailure::Search(e) | ArmInverseFailure::Code(e))
                if chain.inverse_requested || paired =>
            {
                return Err(Failure::Cas(e))
            }
            // a failed check of the written code is an error whether or not it was asked for
            Err(ArmInverseFailure::Code(e)) if !matches!(e, cas::CasError::TooLarge(_)) => {
                return Err(Failure::Cas(e))
            }
            Err(failure) => {
                let name = quote::format_ident!("{}", chain.name.value);
                let why = match failure {
                    ArmInverseFailure::Search(cas::CasError::TooLarge(m)) => format!(
                        "The search for a closed-form inverse was stopped: {m} (`{work}` term \
                         products for the search)"
                    ),
                    ArmInverseFailure::Code(cas::CasError::TooLarge(m)) => format!(
                        "The closed-form inverse was found, but writing its code was stopped: \
                         {m}"
                    ),
                    ArmInverseFailure::Search(e) | ArmInverseFailure::Code(e) => {
                        format!("The table has no closed-form inverse here: {e}.")
                    }
                };
                out.extend(quote::quote! {
                    impl #name {
                        #[doc = #why]
                        pub const INVERSE_UNAVAILABLE: &'static str = #why;
                    }
                });
            }
        }
    }
    if !chain.inverse.is_empty() {
        let inverse = model::derive_inverse(chain).map_err(|(offset, e)| match e {
            cas::CasError::TooLarge(_) => Failure::Cas(e),
            e => {
                let (line, column) = cas::position(src, offset);
                Failure::Decl(model::DeclError {
                    offset,
                    len: 1,
                    line,
                    column,
                    message: format!("inverse solution of `{}`: {e}", chain.name.value),
                })
            }
        })?;
        out.extend(emit::emit_inverse(&derived, &inverse)?.tokens);
        out.extend(emit::emit_inverse_solver(&derived, &inverse, mechanism.as_ref())?.tokens);
    }
    Ok(out)
}
