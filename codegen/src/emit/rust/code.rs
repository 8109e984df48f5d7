//! The token writer every printed function body goes through: tokens pushed in order, with
//! each punctuation mark joined to the next exactly where the written form has no space
//! between them (`::`, `::<`, `>::`), so a body's tokens print as its source text would.
//! Identifiers, literals and string literals are made here too, never by lexing text.

use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, Span, TokenStream, TokenTree};

/// Tokens being written: the sequence of the innermost open group last.
#[derive(Default)]
pub(crate) struct Code {
    /// The open groups' tokens, outermost first; the last is being written.
    open: Vec<(Delimiter, Vec<TokenTree>)>,
    tokens: Vec<TokenTree>,
    /// Whether the written form has a space before the next token.
    space: bool,
}

impl Code {
    /// An empty writer.
    pub(crate) fn new() -> Code {
        Code::default()
    }

    /// Pushes a token; a punctuation mark right after another (no space between) joins it.
    fn push(&mut self, t: TokenTree) {
        if let (TokenTree::Punct(_), false) = (&t, self.space) {
            if let Some(TokenTree::Punct(last)) = self.tokens.last_mut() {
                if last.spacing() == Spacing::Alone {
                    let mut joined = Punct::new(last.as_char(), Spacing::Joint);
                    joined.set_span(last.span());
                    *last = joined;
                }
            }
        }
        self.tokens.push(t);
        self.space = false;
    }

    /// A space before the next token.
    pub(crate) fn space(&mut self) -> &mut Self {
        self.space = true;
        self
    }

    /// An identifier made already.
    pub(crate) fn ident(&mut self, id: &Ident) -> &mut Self {
        self.push(TokenTree::Ident(id.clone()));
        self
    }

    /// An identifier that is one as written (no keyword, valid characters): the printer's
    /// own names (`let`, `x12`, `s_q1`, `sin_cos`).
    pub(crate) fn word(&mut self, s: &str) -> &mut Self {
        self.push(TokenTree::Ident(Ident::new(s, Span::call_site())));
        self
    }

    /// `x<n>`, a computed value's name.
    pub(crate) fn value(&mut self, n: usize) -> &mut Self {
        let mut name = String::with_capacity(8);
        name.push('x');
        push_decimal(&mut name, n);
        self.word(&name)
    }

    /// One punctuation mark.
    pub(crate) fn punct(&mut self, c: char) -> &mut Self {
        self.push(TokenTree::Punct(Punct::new(c, Spacing::Alone)));
        self
    }

    /// A path of plain segments, with a leading `::` when it starts with one
    /// (`::dh_runtime::sin_cos`, `f64::NAN`).
    pub(crate) fn path(&mut self, path: &str) -> &mut Self {
        let rest = match path.strip_prefix("::") {
            Some(rest) => {
                self.punct(':').punct(':');
                rest
            }
            None => path,
        };
        for (k, segment) in rest.split("::").enumerate() {
            if k > 0 {
                self.punct(':').punct(':');
            }
            self.word(segment);
        }
        self
    }

    /// `, ` between the items of a list.
    pub(crate) fn comma(&mut self) -> &mut Self {
        self.punct(',').space()
    }

    /// ` = `, the binding of a `let`.
    pub(crate) fn assign(&mut self) -> &mut Self {
        self.space().punct('=').space()
    }

    /// ` op `, a binary operator.
    pub(crate) fn binary(&mut self, op: char) -> &mut Self {
        self.space().punct(op).space()
    }

    /// A literal.
    pub(crate) fn literal(&mut self, l: Literal) -> &mut Self {
        self.push(TokenTree::Literal(l));
        self
    }

    /// An unsuffixed integer (an index, a length).
    pub(crate) fn index(&mut self, n: usize) -> &mut Self {
        self.literal(Literal::usize_unsuffixed(n))
    }

    /// A constant as written: `0.5f64`, `(-0.5f64)`, `f64::NAN`, `f64::INFINITY` or
    /// `(-f64::INFINITY)` (a literal past the range of `f64` would panic).
    pub(crate) fn constant(&mut self, v: f64) -> &mut Self {
        let negative = v.is_sign_negative() && v != 0.0;
        if v.is_nan() {
            return self.path("f64::NAN");
        }
        if negative {
            self.open(Delimiter::Parenthesis).punct('-');
        }
        if v.is_finite() {
            self.literal(Literal::f64_suffixed(v.abs()));
        } else {
            self.path("f64::INFINITY");
        }
        if negative {
            self.close();
        }
        self
    }

    /// Tokens written elsewhere, in order.
    pub(crate) fn extend(&mut self, tokens: TokenStream) -> &mut Self {
        for t in tokens {
            self.push(t);
        }
        self
    }

    /// Opens a group; its tokens follow until [`Code::close`].
    pub(crate) fn open(&mut self, delimiter: Delimiter) -> &mut Self {
        let outer = std::mem::take(&mut self.tokens);
        self.open.push((delimiter, outer));
        self.space = false;
        self
    }

    /// Closes the innermost open group.
    pub(crate) fn close(&mut self) -> &mut Self {
        if let Some((delimiter, outer)) = self.open.pop() {
            let inner = std::mem::replace(&mut self.tokens, outer);
            let group = Group::new(delimiter, inner.into_iter().collect());
            self.space = false;
            self.push(TokenTree::Group(group));
        }
        self
    }

    /// The tokens written (any group left open closed).
    pub(crate) fn finish(mut self) -> TokenStream {
        while !self.open.is_empty() {
            self.close();
        }
        self.tokens.into_iter().collect()
    }
}

/// `n` in decimal, without the formatting machinery (a body names thousands of `x<n>`).
fn push_decimal(out: &mut String, mut n: usize) {
    let mut digits = [0u8; 20];
    let mut start = digits.len();
    loop {
        start -= 1;
        digits[start] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    for &d in &digits[start..] {
        out.push(char::from(d));
    }
}

/// The words Rust takes as keywords in an identifier's place (the strict and reserved
/// keywords of every edition to 2024, with `gen`, and `_`): a name among them is written raw
/// (`r#type`), which every edition reads as the name.
const KEYWORDS: [&str; 53] = [
    "_", "abstract", "as", "async", "await", "become", "box", "break", "const", "continue",
    "crate", "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "Self", "self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield", "gen",
];

/// The keywords of [`KEYWORDS`] that cannot be raw either.
const NOT_RAW: [&str; 5] = ["self", "Self", "super", "crate", "_"];

/// Whether `name` is an identifier as written: a letter or `_`, then letters, digits and `_`
/// (Unicode's identifier classes).
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c == '_' || unicode_ident::is_xid_start(c))
        && chars.all(unicode_ident::is_xid_continue)
}

/// A valid identifier for a symbol name: raw when it is a keyword (`r#type`); one that
/// cannot be an identifier even raw (`self`, a character outside the identifier classes) is
/// spelled with `_` for each such character and a trailing `_`, never a panic. The
/// declaration parser refuses such names first.
pub fn ident(name: &str) -> Ident {
    if is_identifier(name) && !KEYWORDS.contains(&name) {
        return Ident::new(name, Span::call_site());
    }
    if is_identifier(name) && !NOT_RAW.contains(&name) {
        return Ident::new_raw(name, Span::call_site());
    }
    let mut spelled: String = name
        .chars()
        .map(|c| {
            if unicode_ident::is_xid_continue(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !spelled.starts_with(|c: char| c == '_' || unicode_ident::is_xid_start(c)) {
        spelled.insert(0, '_');
    }
    spelled.push('_');
    Ident::new(&spelled, Span::call_site())
}

/// A string literal (a doc comment, a formula).
pub(crate) fn string_literal(s: &str) -> Literal {
    Literal::string(s)
}

/// [`string_literal`] of each item, for an array of strings.
pub(crate) fn to_literals(items: &[impl AsRef<str>]) -> Vec<Literal> {
    items.iter().map(|s| string_literal(s.as_ref())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_written_as_format_writes_them() {
        for n in [0, 1, 9, 10, 99, 100, 12_345, u32::MAX as usize, usize::MAX] {
            let mut out = String::from("x");
            push_decimal(&mut out, n);
            assert_eq!(out, format!("x{n}"));
        }
    }

    /// The tokens written print as the general lexer reads the same text.
    fn same_as_lexed(code: Code, text: &str) {
        let lexed: TokenStream = text.parse().unwrap();
        assert_eq!(code.finish().to_string(), lexed.to_string(), "{text}");
    }

    #[test]
    fn marks_join_where_the_text_has_no_space() {
        let mut c = Code::new();
        c.word("let")
            .word("x1")
            .assign()
            .path("::dh_runtime::Lanes");
        c.punct(':').punct(':').punct('<').word("L").punct('>');
        c.path("::splat")
            .open(Delimiter::Parenthesis)
            .constant(-0.5)
            .close();
        c.punct(';').path("::dh_runtime::x");
        same_as_lexed(
            c,
            "let x1 = ::dh_runtime::Lanes::<L>::splat((-0.5f64));::dh_runtime::x",
        );
        let mut c = Code::new();
        c.word("a")
            .binary('-')
            .punct('-')
            .word("b")
            .comma()
            .path("f64::NAN");
        same_as_lexed(c, "a - -b, f64::NAN");
    }

    #[test]
    fn constants_print_as_their_literals() {
        let text = |v: f64| {
            let mut c = Code::new();
            c.constant(v);
            c.finish().to_string()
        };
        for v in [
            0.0,
            1.0,
            60.0,
            0.5,
            1e-300,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(text(v), Literal::f64_suffixed(v).to_string(), "{v}");
            if v != 0.0 {
                let lexed: TokenStream =
                    format!("(-{})", Literal::f64_suffixed(v)).parse().unwrap();
                assert_eq!(text(-v), lexed.to_string(), "{v}");
            }
        }
        assert_eq!(text(-0.0), "0f64");
        assert_eq!(text(f64::INFINITY), "f64 :: INFINITY");
        assert_eq!(text(f64::NEG_INFINITY), "(- f64 :: INFINITY)");
        assert_eq!(text(f64::NAN), "f64 :: NAN");
    }

    #[test]
    fn names_become_identifiers_raw_or_spelled() {
        assert_eq!(ident("q1").to_string(), "q1");
        assert_eq!(ident("type").to_string(), "r#type");
        assert_eq!(ident("yield").to_string(), "r#yield");
        assert_eq!(ident("θ1").to_string(), "θ1");
        assert_eq!(ident("self").to_string(), "self_");
        assert_eq!(ident("_").to_string(), "__");
        assert_eq!(ident("a²").to_string(), "a__");
        assert_eq!(ident("1a").to_string(), "_1a_");
        assert_eq!(ident("gen").to_string(), "r#gen");
        // as syn reads them: a keyword is refused as a plain identifier (`gen` is one from
        // Rust 2024, which syn 2 does not know)
        for k in KEYWORDS.iter().filter(|k| **k != "gen") {
            assert!(syn::parse_str::<syn::Ident>(k).is_err(), "{k}");
        }
        assert!(syn::parse_str::<syn::Ident>("union").is_ok());
    }
}
