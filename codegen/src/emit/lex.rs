//! Lexing the printed function bodies into tokens.
//!
//! Inside a compiler, `TokenStream::from_str` hands the text to rustc's lexer in one call.
//! Outside one (the build step, the command, the benchmarks) `proc-macro2` lexes it itself,
//! with a general lexer that tries every kind of token at every token and took a tenth of an
//! expansion. The printer writes only identifiers, numbers, punctuation and brackets, so
//! [`printed`] reads those directly; on anything else (a string, a comment, a raw
//! identifier, a character outside ASCII) it gives up and the general lexer reads the text,
//! so the tokens are always the general lexer's.

extern crate proc_macro;

use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, Span, TokenStream, TokenTree};
use quote::quote;
use rustc_hash::FxHashMap;

/// Source text as tokens; text that does not lex (a printer bug, not an input) becomes a
/// `compile_error!` rather than a panic.
pub(super) fn lex(text: &str) -> TokenStream {
    #[cfg(test)]
    tests::SEEN.with(|seen| seen.borrow_mut().push(text.to_owned()));
    if !proc_macro::is_available() {
        if let Some(tokens) = printed(text) {
            return tokens;
        }
    }
    text.parse::<TokenStream>().unwrap_or_else(|e| {
        let msg = format!("internal: the printed function body does not lex: {e}");
        quote!(::core::compile_error!(#msg);)
    })
}

/// The characters `proc-macro2` reads as punctuation; one followed at once by another is
/// `Joint`.
fn is_punct(b: u8) -> bool {
    matches!(
        b,
        b'~' | b'!'
            | b'@'
            | b'#'
            | b'$'
            | b'%'
            | b'^'
            | b'&'
            | b'*'
            | b'-'
            | b'='
            | b'+'
            | b'|'
            | b';'
            | b':'
            | b','
            | b'<'
            | b'.'
            | b'>'
            | b'/'
            | b'?'
            | b'\''
    )
}

fn is_ident_continue(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The tokens of `text` when it holds only ASCII identifiers, decimal numbers (with or
/// without a fraction and a suffix), punctuation other than `#`, `'` and comments, and
/// balanced brackets; `None` otherwise.
fn printed(text: &str) -> Option<TokenStream> {
    let bytes = text.as_bytes();
    if text.contains("//") || text.contains("/*") {
        return None;
    }
    // the general lexer's literal for each distinct number (a handful per body)
    let mut literals: FxHashMap<&str, Literal> = FxHashMap::default();
    // the tokens read so far, those of every open group after those of the groups around it
    let mut tokens: Vec<TokenTree> = Vec::with_capacity(text.len() / 4);
    let mut open: Vec<(Delimiter, usize)> = Vec::new();
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        let start = i;
        i += 1;
        match b {
            b' ' | b'\n' | b'\t' | b'\r' => {}
            b'(' | b'[' | b'{' => {
                let delimiter = match b {
                    b'(' => Delimiter::Parenthesis,
                    b'[' => Delimiter::Bracket,
                    _ => Delimiter::Brace,
                };
                open.push((delimiter, tokens.len()));
            }
            b')' | b']' | b'}' => {
                let (delimiter, first) = open.pop()?;
                let closes = match delimiter {
                    Delimiter::Parenthesis => b')',
                    Delimiter::Bracket => b']',
                    _ => b'}',
                };
                if b != closes {
                    return None;
                }
                let group = Group::new(delimiter, tokens.drain(first..).collect());
                tokens.push(TokenTree::Group(group));
            }
            b'#' | b'\'' | b'"' => return None,
            _ if is_punct(b) => {
                let spacing = match bytes.get(i) {
                    Some(&next) if is_punct(next) => Spacing::Joint,
                    _ => Spacing::Alone,
                };
                tokens.push(TokenTree::Punct(Punct::new(char::from(b), spacing)));
            }
            b'0'..=b'9' => {
                while bytes.get(i).is_some_and(u8::is_ascii_digit) {
                    i += 1;
                }
                if bytes.get(i) == Some(&b'.') {
                    // a fraction; `1.` alone, `1..` and `1.x` are left to the general lexer
                    if !bytes.get(i + 1).is_some_and(u8::is_ascii_digit) {
                        return None;
                    }
                    i += 1;
                    while bytes.get(i).is_some_and(u8::is_ascii_digit) {
                        i += 1;
                    }
                }
                // a suffix, but not an exponent; and nothing that could continue the number
                if matches!(bytes.get(i), Some(b'e' | b'E')) {
                    return None;
                }
                while bytes.get(i).is_some_and(|&c| is_ident_continue(c)) {
                    i += 1;
                }
                if bytes.get(i) == Some(&b'.') {
                    return None;
                }
                let number = &text[start..i];
                let literal = match literals.get(number) {
                    Some(known) => known.clone(),
                    None => {
                        let read: Literal = number.parse().ok()?;
                        literals.insert(number, read.clone());
                        read
                    }
                };
                tokens.push(TokenTree::Literal(literal));
            }
            _ if b.is_ascii_alphabetic() || b == b'_' => {
                while bytes.get(i).is_some_and(|&c| is_ident_continue(c)) {
                    i += 1;
                }
                let name = &text[start..i];
                tokens.push(TokenTree::Ident(Ident::new(name, Span::call_site())));
            }
            _ => return None,
        }
    }
    open.is_empty().then(|| tokens.into_iter().collect())
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use std::cell::RefCell;

    thread_local! {
        /// Every text lexed on this thread, for comparing the two lexers on real bodies.
        pub(super) static SEEN: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
    }

    fn general(text: &str) -> Option<String> {
        text.parse::<TokenStream>().ok().map(|t| t.to_string())
    }

    #[test]
    fn printed_bodies_lex_as_the_general_lexer_reads_them() {
        let models = [
            include_str!("../../../generated/models/puma560.dh"),
            include_str!("../../../generated/models/hybrid.dh"),
            include_str!("../../../generated/models/offset_arm.dh"),
        ];
        SEEN.with(|seen| seen.borrow_mut().clear());
        for model in models {
            crate::expand_declaration(model).expect("the model expands");
        }
        let seen = SEEN.with(|seen| seen.take());
        assert!(seen.len() > 50, "only {} bodies lexed", seen.len());
        for text in &seen {
            let fast = printed(text).unwrap_or_else(|| panic!("not read directly: {text}"));
            assert_eq!(Some(fast.to_string()), general(text), "{text}");
        }
    }

    #[test]
    fn anything_else_is_left_to_the_general_lexer() {
        for text in [
            "let r#type = 1;",
            "let s = \"text\";",
            "let c = 'x';",
            "a // comment",
            "a /* comment */ b",
            "let x = 1e5;",
            "let x = 2.5E-3f64;",
            "let x = 1.;",
            "let x = 1..2;",
            "let x = 1.max(2);",
            "let θ = 1;",
            "(]",
            "(",
            ")",
        ] {
            assert!(printed(text).is_none(), "{text}");
            // and lexing it still gives the general lexer's tokens, or the compile error
            let lexed = lex(text).to_string();
            match general(text) {
                Some(tokens) => assert_eq!(lexed, tokens, "{text}"),
                None => assert!(lexed.contains("compile_error"), "{text}"),
            }
        }
    }

    #[test]
    fn the_shapes_it_reads_match_the_general_lexer() {
        for text in [
            "",
            "let _ = x.0.1;",
            "let ([s_q1], [c_q1, _]) = ::dh_runtime::sin_cos_lanes([q1]);",
            "let x = (-0.5f64) * q[3] + 60f64 - 0x1f + 1_000usize;",
            "a+=b;c->d;e=>f;g::<h>::i;j&&k||!l;m<=n>=o!=p",
            "{ [ ( ) ] }",
            "x\t\r\n  y",
        ] {
            let fast = printed(text).unwrap_or_else(|| panic!("not read directly: {text}"));
            assert_eq!(Some(fast.to_string()), general(text), "{text}");
        }
        // deep nesting is a loop, not a recursion
        let deep = format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000));
        assert!(printed(&deep).is_some());
    }
}
