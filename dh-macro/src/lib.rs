//! `dh_chain!`: declare a serial chain once, get verified formulas and fast code.
//!
//! The declaration grammar and the code generation live in `codegen` (the same grammar as the
//! model files of the build step); this crate only takes the tokens in and puts the code out.
//! Every malformed declaration is a compile error pointing at the offending tokens.
//!
//! ```
//! use dh_macro::dh_chain;
//!
//! dh_chain! {
//!     chain Planar2 {
//!         convention: distal;
//!         columns: theta, d, a, alpha;
//!         parameters { l1 = 1.0, l2 = 0.5 }
//!         joints { revolute q1, q2; }
//!         table {
//!             q1, 0, l1, 0;
//!             q2, 0, l2, 0;
//!         }
//!     }
//! }
//!
//! let p = Planar2Params::default();
//! let t = Planar2::transform(&[0.3, -0.2], &p);
//! let x = 1.0 * 0.3f64.cos() + 0.5 * 0.1f64.cos();
//! assert!((t[(0, 3)] - x).abs() < 1e-12);
//! let j = Planar2::jacobian(&[0.3, -0.2], &p);   // [omega; v], 6 x 2
//! assert_eq!(j[(2, 0)], 1.0);
//! // x = l1 c1 + l2 cos(q1 + q2), derived exactly and printed in the article's notation
//! assert!(Planar2::TRANSFORM_TEXT[3].contains("l_1"));
//! assert!(Planar2::TRANSFORM_OPS < 20);
//! ```
//!
//! The generated type carries `transform`, `frames`, `jacobian` and, for a square Jacobian,
//! `det_factors`, each with its operation count in its documentation and as a constant
//! (`TRANSFORM_OPS`, ...), and the formulas as text and LaTeX constants; a closed-loop
//! mechanism adds `forward`, `inverse`, `actives`, `jp` and `js`. The generated code names
//! `::dh_runtime` (which re-exports `nalgebra`) by absolute path, so the calling crate depends
//! on `dh-runtime` and nothing else.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use quote::quote_spanned;

/// Expands a declaration into parameter structs and chain types; see the crate docs.
#[proc_macro]
pub fn dh_chain(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let input = TokenStream::from(input);
    let mut src = String::new();
    let mut spans = Vec::new();
    flatten(&input, &mut src, &mut spans);
    // files the declaration names (a URDF) are read inside the invoking crate's folder, and
    // included as bytes so that editing one rebuilds the crate
    let dir = std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let folder = codegen::model::Folder::new(&dir, &dir);
    let load = |name: &str| folder.read(name);
    match codegen::expand_declaration_with(&src, &load) {
        Ok(mut tokens) => {
            for path in folder.files_read() {
                let path = path.display().to_string();
                tokens.extend(quote::quote!(
                    const _: &[u8] = include_bytes!(#path);
                ));
            }
            tokens.into()
        }
        Err(e) => {
            let span = span_at(&spans, e.offset);
            let message = e.message;
            quote_spanned!(span=> compile_error!(#message);).into()
        }
    }
}

/// Prints the tokens as declaration text, remembering where each token went.
fn flatten(ts: &TokenStream, src: &mut String, spans: &mut Vec<(usize, usize, Span)>) {
    let push = |src: &mut String, spans: &mut Vec<(usize, usize, Span)>, text: &str, span: Span| {
        if !src.is_empty() {
            src.push(' ');
        }
        let start = src.len();
        src.push_str(text);
        spans.push((start, src.len(), span));
    };
    for tt in ts.clone() {
        match tt {
            TokenTree::Group(g) => {
                let (open, close) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Brace => ("{", "}"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::None => ("", ""),
                };
                if !open.is_empty() {
                    push(src, spans, open, g.span_open());
                }
                flatten(&g.stream(), src, spans);
                if !close.is_empty() {
                    push(src, spans, close, g.span_close());
                }
            }
            TokenTree::Ident(i) => push(src, spans, &i.to_string(), i.span()),
            TokenTree::Punct(p) => push(src, spans, &p.as_char().to_string(), p.span()),
            TokenTree::Literal(l) => push(src, spans, &l.to_string(), l.span()),
        }
    }
}

/// The span of the token at (or next after) a byte offset of the flattened text.
fn span_at(spans: &[(usize, usize, Span)], offset: usize) -> Span {
    spans
        .iter()
        .find(|(start, end, _)| offset < *end && offset >= *start)
        .or_else(|| spans.iter().find(|(start, _, _)| *start >= offset))
        .or(spans.last())
        .map_or_else(Span::call_site, |(_, _, s)| *s)
}
