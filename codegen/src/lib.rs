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
pub mod emit;
pub mod kinematics;
pub mod model;

/// From declaration text to the emitted items of every chain in it (the pipeline shared by
/// `dh_chain!` and the build step).
///
/// The whole expansion runs within [`cas::limits::MAX_DECLARATION_WORK`] term products: a
/// declaration that would take longer is refused with an error at the chain's name.
pub fn expand_declaration(src: &str) -> Result<proc_macro2::TokenStream, model::DeclError> {
    let mut failed_at = None;
    let out = cas::limits::with_work_limit(cas::limits::MAX_DECLARATION_WORK, || {
        expand(src).map_err(|e| {
            failed_at = Some(e);
            cas::CasError::Unsupported(String::new())
        })
    });
    cas::Expr::release_unused();
    match (out, failed_at) {
        (Ok(t), _) => Ok(t),
        // over budget: name the first chain
        (Err(cas::CasError::TooLarge(m)), _) => {
            let at = model::parse_declaration(src).ok().and_then(|d| {
                d.chains
                    .first()
                    .map(|c| (c.name.offset, c.name.value.clone()))
            });
            let (offset, name) = at.unwrap_or((0, String::new()));
            let (line, column) = cas::position(src, offset);
            Err(model::DeclError {
                offset,
                len: name.len().max(1),
                line,
                column,
                message: format!("chain `{name}`: {m}; simplify the declaration"),
            })
        }
        (Err(_), Some(e)) => Err(e),
        (Err(e), None) => Err(model::DeclError {
            offset: 0,
            len: 1,
            line: 1,
            column: 1,
            message: e.to_string(),
        }),
    }
}

fn expand(src: &str) -> Result<proc_macro2::TokenStream, model::DeclError> {
    let decl = model::parse_declaration(src)?;
    let mut out = proc_macro2::TokenStream::new();
    for chain in &decl.chains {
        let derive_error = |e: cas::CasError| {
            let (line, column) = cas::position(src, chain.name.offset);
            model::DeclError {
                offset: chain.name.offset,
                len: chain.name.value.len(),
                line,
                column,
                message: format!("chain `{}`: {e}", chain.name.value),
            }
        };
        let derived = model::derive_chain(chain).map_err(derive_error)?;
        let code = emit::emit_chain(&derived).map_err(derive_error)?;
        out.extend(code.tokens);
        let mechanism = if chain.legs.is_empty() {
            None
        } else {
            let m = model::derive_mechanism(chain).map_err(derive_error)?;
            out.extend(emit::emit_mechanism(&m).map_err(derive_error)?.0);
            out.extend(emit::emit_mechanism_solvers(&m).map_err(derive_error)?.0);
            Some(m)
        };
        if !chain.inverse.is_empty() {
            let inverse = model::derive_inverse(chain).map_err(|(offset, e)| {
                let (line, column) = cas::position(src, offset);
                model::DeclError {
                    offset,
                    len: 1,
                    line,
                    column,
                    message: format!("inverse solution of `{}`: {e}", chain.name.value),
                }
            })?;
            out.extend(
                emit::emit_inverse(&derived, &inverse)
                    .map_err(derive_error)?
                    .0,
            );
            out.extend(
                emit::emit_inverse_solver(&derived, &inverse, mechanism.as_ref())
                    .map_err(derive_error)?,
            );
        }
    }
    Ok(out)
}
