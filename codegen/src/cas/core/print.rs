//! Printers: plain text in the article's notation (`c_1`, `s_2`, `√3`, `L_4^2`), which
//! [`crate::cas::parse()`] reads back, and LaTeX.

use crate::cas::core::expr::{Expr, Func, Node};
use crate::cas::core::number::Q;
use crate::cas::core::symbol::{Symbol, SymbolKind};
use num_traits::{One, Signed};
use std::fmt;
use std::fmt::Write;

const GREEK: &[(&str, &str)] = &[
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("delta", "δ"),
    ("epsilon", "ε"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("iota", "ι"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("tau", "τ"),
    ("phi", "φ"),
    ("chi", "χ"),
    ("psi", "ψ"),
    ("omega", "ω"),
];

/// The Unicode letter of a Greek letter's name.
pub fn greek_letter(name: &str) -> Option<&'static str> {
    GREEK.iter().find(|(n, _)| *n == name).map(|(_, g)| *g)
}

/// The name of a Greek letter given as Unicode.
pub fn greek_name(letter: char) -> Option<&'static str> {
    GREEK
        .iter()
        .find(|(_, g)| g.starts_with(letter))
        .map(|(n, _)| *n)
}

/// Splits `theta12` into `("theta", "12")` and `b3x` into `("b", "3x")`.
fn split_name(name: &str) -> (&str, &str) {
    let cut = name
        .char_indices()
        .find(|(_, c)| !c.is_ascii_alphabetic())
        .map_or(name.len(), |(i, _)| i);
    let (base, rest) = name.split_at(cut);
    (base, rest.trim_start_matches('_'))
}

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Text,
    Latex,
}

/// Plain text, readable by [`crate::cas::parse()`].
pub fn text(e: &Expr) -> String {
    let mut s = String::new();
    write(e, Style::Text, 0, &mut s);
    s
}

/// LaTeX math-mode source.
pub fn latex(e: &Expr) -> String {
    let mut s = String::new();
    write(e, Style::Latex, 0, &mut s);
    s
}

/// Python source that SymPy's `parse_expr` reads (`cos(theta1)**2 + Rational(1, 2)*a2`),
/// symbols by their declared names; a name that is a Python keyword gets a trailing `_`.
pub fn sympy(e: &Expr) -> String {
    let mut s = String::new();
    write_sympy(e, 0, &mut s);
    s
}

/// A declared name as a SymPy symbol's: Python's keywords cannot name a variable.
pub fn sympy_name(name: &str) -> String {
    const KEYWORDS: &[&str] = &[
        "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class",
        "continue", "def", "del", "elif", "else", "except", "finally", "for", "from", "global",
        "if", "import", "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return",
        "try", "while", "with", "yield",
    ];
    if KEYWORDS.contains(&name) {
        format!("{name}_")
    } else {
        name.to_string()
    }
}

// Precedence levels as in `write`: 0 sum, 1 product, 2 power base.
fn write_sympy(e: &Expr, prec: u8, out: &mut String) {
    let paren = |out: &mut String, on: bool, body: &dyn Fn(&mut String)| {
        if on {
            out.push('(');
        }
        body(out);
        if on {
            out.push(')');
        }
    };
    match e.node() {
        Node::Num(q) if q.is_integer() => paren(out, prec >= 1 && q.is_negative(), &|out| {
            _ = write!(out, "{q}")
        }),
        Node::Num(q) => _ = write!(out, "Rational({}, {})", q.numer(), q.denom()),
        Node::Sym(s) => out.push_str(&sympy_name(s.name())),
        Node::Pi => out.push_str("pi"),
        Node::Add(terms) => paren(out, prec >= 1, &|out| {
            for (i, t) in terms.iter().enumerate() {
                let (neg, abs) = split_sign(t);
                match (i, neg) {
                    (0, true) => out.push('-'),
                    (0, false) => {}
                    (_, true) => out.push_str(" - "),
                    (_, false) => out.push_str(" + "),
                }
                write_sympy(&abs, 1, out);
            }
        }),
        Node::Mul(fs) => paren(out, prec >= 2, &|out| {
            for (i, f) in fs.iter().enumerate() {
                if i > 0 {
                    out.push('*');
                }
                write_sympy(f, 1 + u8::from(i > 0), out);
            }
        }),
        Node::Pow(b, n) => {
            write_sympy(b, 2, out);
            match *n < 0 {
                true => _ = write!(out, "**({n})"),
                false => _ = write!(out, "**{n}"),
            }
        }
        Node::Sin(a) | Node::Cos(a) => {
            out.push_str(if matches!(e.node(), Node::Sin(_)) {
                "sin("
            } else {
                "cos("
            });
            write_sympy(a, 0, out);
            out.push(')');
        }
        Node::Call(f, args) => {
            out.push_str(match f {
                Func::Ln => "log",
                Func::Abs => "Abs",
                f => f.name(),
            });
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_sympy(a, 0, out);
            }
            out.push(')');
        }
    }
}

/// The name of a symbol in the article's notation (made once per expansion: every printed
/// formula names its symbols).
pub fn symbol_name(s: &Symbol, latex: bool) -> std::rc::Rc<str> {
    let rate = s.kind() == SymbolKind::Rate;
    crate::cas::core::memo::name_text(
        crate::cas::core::memo::NameForm::Notation { latex, rate },
        s.name(),
        || notation(s, latex),
    )
}

/// [`symbol_name`], made.
fn notation(s: &Symbol, latex: bool) -> String {
    let (name, dot) = match s.name().strip_suffix("_dot") {
        Some(base) if s.kind() == SymbolKind::Rate => (base, true),
        _ => (s.name(), false),
    };
    let (base, sub) = split_name(name);
    if latex {
        let base = match greek_letter(base) {
            Some(_) => format!("\\{base}"),
            None => base.to_string(),
        };
        let base = if dot {
            format!("\\dot{{{base}}}")
        } else {
            base
        };
        if sub.is_empty() {
            base
        } else {
            format!("{base}_{{{sub}}}")
        }
    } else {
        let base = greek_letter(base).map_or(base.to_string(), str::to_string);
        let mut out = if sub.is_empty() {
            base
        } else {
            format!("{base}_{sub}")
        };
        if dot {
            out.push_str("_dot");
        }
        out
    }
}

/// The subscript `k` of `c_k`/`s_k` for `theta_k`; `None` for any other argument.
fn trig_shorthand(arg: &Expr) -> Option<&str> {
    let Node::Sym(s) = arg.node() else {
        return None;
    };
    let (base, sub) = split_name(s.name());
    (base == "theta" && !sub.is_empty() && sub.chars().all(|c| c.is_ascii_digit())).then_some(sub)
}

// Precedence levels: 0 sum, 1 product, 2 power base.
fn write(e: &Expr, style: Style, prec: u8, out: &mut String) {
    match e.node() {
        Node::Num(q) => {
            let needs_paren = (prec >= 1 && q.is_negative()) || (prec >= 2 && !q.is_integer());
            wrap(needs_paren, style, out, |out| write_rational(q, style, out));
        }
        Node::Sym(s) => out.push_str(&symbol_name(s, style == Style::Latex)),
        Node::Pi => out.push_str(if style == Style::Latex { "\\pi" } else { "π" }),
        Node::Add(terms) => wrap(prec >= 1, style, out, |out| write_sum(terms, style, out)),
        Node::Mul(fs) => {
            let neg = is_negative(e);
            // -(a - b) prints as b - a: the minus distributed when that leaves a positive term.
            if let (true, [_, sum]) = (
                neg && fs[0].as_num().is_some_and(|q| *q == -Q::one()),
                &fs[..],
            ) {
                if let Node::Add(terms) = sum.node() {
                    if terms.iter().any(is_negative) {
                        let negated = Expr::add_all(terms.iter().map(|t| -t));
                        write(&negated, style, prec, out);
                        return;
                    }
                }
            }
            wrap((neg && prec >= 1) || prec >= 2, style, out, |out| {
                if neg {
                    out.push('-');
                }
                write_product(fs, neg, style, out);
            });
        }
        Node::Pow(b, n) => {
            // a power of a power (kept where folding would drop `b != 0`) needs its brackets,
            // and so does a root: `√2^2` reads as `√(2^2)`
            let nested = matches!(b.node(), Node::Pow(..) | Node::Call(Func::Sqrt, _));
            if nested {
                wrap(true, style, out, |out| write(b, style, 0, out));
            } else {
                write(b, style, 2, out);
            }
            match style {
                Style::Text if *n < 0 => _ = write!(out, "^({n})"),
                Style::Text => _ = write!(out, "^{n}"),
                Style::Latex => _ = write!(out, "^{{{n}}}"),
            }
        }
        Node::Sin(a) => write_trig("s", a, style, out),
        Node::Cos(a) => write_trig("c", a, style, out),
        Node::Call(Func::Sqrt, args) if args.len() == 1 => {
            let arg = &args[0];
            match (style, arg.as_num()) {
                (Style::Text, Some(q)) if q.is_integer() && !q.is_negative() => {
                    _ = write!(out, "√{q}")
                }
                (Style::Text, _) => {
                    out.push('√');
                    wrap(true, style, out, |out| write(arg, style, 0, out));
                }
                (Style::Latex, _) => {
                    out.push_str("\\sqrt{");
                    write(arg, style, 0, out);
                    out.push('}');
                }
            }
        }
        Node::Call(f, args) => {
            match style {
                Style::Text => out.push_str(f.name()),
                Style::Latex => _ = write!(out, "\\operatorname{{{}}}", f.name()),
            }
            wrap(true, style, out, |out| {
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    write(a, style, 0, out);
                }
            });
        }
    }
}

/// A sum, a positive term first: `s_1 c_3 - c_1 c_2 s_3`, not `-c_1 c_2 s_3 + s_1 c_3`.
fn write_sum(terms: &[Expr], style: Style, out: &mut String) {
    let first = terms.iter().position(|t| !is_negative(t)).unwrap_or(0);
    let Some(head) = terms.get(first) else {
        return;
    };
    let rest = terms.iter().enumerate().filter(|&(i, _)| i != first);
    for (i, t) in std::iter::once((first, head)).chain(rest) {
        let neg = is_negative(t);
        match (i == first, neg) {
            (true, true) => out.push('-'),
            (true, false) => {}
            (false, true) => out.push_str(" - "),
            (false, false) => out.push_str(" + "),
        }
        match (neg, t.node()) {
            (true, Node::Num(q)) => write_rational(&-q, style, out),
            (true, Node::Mul(fs)) => write_product(fs, true, style, out),
            _ => write(t, style, 1, out),
        }
    }
}

/// `s_1` / `c_1` for a joint angle `theta1`, else `sin(a)` / `cos(a)` (`letter` is `s` or
/// `c`).
fn write_trig(letter: &str, a: &Expr, style: Style, out: &mut String) {
    if let Some(sub) = trig_shorthand(a) {
        out.push_str(letter);
        match style {
            Style::Text => _ = write!(out, "_{sub}"),
            Style::Latex => _ = write!(out, "_{{{sub}}}"),
        }
    } else {
        let name = if letter == "s" { "sin" } else { "cos" };
        if style == Style::Latex {
            out.push('\\');
        }
        out.push_str(name);
        wrap(true, style, out, |out| write(a, style, 0, out));
    }
}

fn wrap(paren: bool, style: Style, out: &mut String, body: impl FnOnce(&mut String)) {
    if paren {
        out.push_str(if style == Style::Latex {
            "\\left("
        } else {
            "("
        });
    }
    body(out);
    if paren {
        out.push_str(if style == Style::Latex {
            "\\right)"
        } else {
            ")"
        });
    }
}

fn write_rational(q: &Q, style: Style, out: &mut String) {
    if q.is_integer() || style == Style::Text {
        let _ = write!(out, "{q}");
    } else {
        let sign = if q.is_negative() { "-" } else { "" };
        let _ = write!(out, "{sign}\\frac{{{}}}{{{}}}", q.numer().abs(), q.denom());
    }
}

/// `(true, -e)` when `e` prints with a leading minus (a negative number or coefficient).
pub(crate) fn split_sign(e: &Expr) -> (bool, Expr) {
    match e.node() {
        Node::Num(q) if q.is_negative() => (true, Expr::num(-q)),
        Node::Mul(fs) => match fs[0].as_num() {
            Some(q) if q.is_negative() => {
                let mut v = fs.clone();
                v[0] = Expr::num(-q);
                (true, Expr::mul_all(v))
            }
            _ => (false, e.clone()),
        },
        _ => (false, e.clone()),
    }
}

/// Whether `e` prints with a leading minus: [`split_sign`] without building `-e`.
fn is_negative(e: &Expr) -> bool {
    match e.node() {
        Node::Num(q) => q.is_negative(),
        Node::Mul(fs) => fs[0].as_num().is_some_and(Q::is_negative),
        _ => false,
    }
}

fn is_radical(e: &Expr) -> bool {
    matches!(e.node(), Node::Call(Func::Sqrt, a) if a.len() == 1 && a[0].as_num().is_some_and(|q| q.is_integer() && q.is_positive()))
}

/// A product's factors, its coefficient (the numeric factors' product) negated when `negate`
/// so that it is not negative: `3√3/2` grouped as one coefficient, then the other factors.
/// Written in place: the formulas print thousands of products.
fn write_product(factors: &[Expr], negate: bool, style: Style, out: &mut String) {
    let mut coeff = Q::one();
    for q in factors.iter().filter_map(Expr::as_num) {
        coeff *= q;
    }
    if negate {
        coeff = -coeff;
    }
    let radicals = || factors.iter().filter(|f| is_radical(f));
    let rest = || {
        factors
            .iter()
            .filter(|f| f.as_num().is_none() && !is_radical(f))
    };
    let (has_radicals, has_rest) = (radicals().next().is_some(), rest().next().is_some());
    let (num_is_one, has_den) = match coeff.small_parts() {
        Some((n, d)) => (n == 1, d != 1),
        None => (coeff.numer().is_one(), !coeff.denom().is_one()),
    };
    let write_part = |out: &mut String, numerator: bool| {
        let _ = match (coeff.small_parts(), numerator) {
            (Some((n, _)), true) => write!(out, "{n}"),
            (Some((_, d)), false) => write!(out, "{d}"),
            (None, true) => write!(out, "{}", coeff.numer()),
            (None, false) => write!(out, "{}", coeff.denom()),
        };
    };
    let start = out.len();
    if has_den {
        match style {
            Style::Text if has_rest => out.push('('),
            Style::Text => {}
            Style::Latex => out.push_str("\\frac{"),
        }
    }
    if !num_is_one || (!has_radicals && (has_den || !has_rest)) {
        write_part(out, true);
    }
    for r in radicals() {
        write(r, style, 2, out);
    }
    if has_den {
        match style {
            Style::Text => {
                out.push('/');
                write_part(out, false);
                if has_rest {
                    out.push(')');
                }
            }
            Style::Latex => {
                out.push_str("}{");
                write_part(out, false);
                out.push('}');
            }
        }
    }
    // An integer coefficient is written against its factor (`3h_1`); elsewhere factors are
    // separated by a space unless a parenthesis already separates them.
    let mut glue_free = !has_radicals && !has_den;
    for f in rest() {
        let at = out.len();
        let after_paren = out[start..].ends_with(')');
        write(f, style, 1, out);
        let piece = &out[at..];
        let paren = after_paren || piece.starts_with('(') || piece.starts_with("\\left");
        if !(at == start || glue_free || (paren && style == Style::Text)) {
            out.insert(at, ' ');
        }
        glue_free = false;
    }
}

/// An expression's plain text ([`text`]).
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&text(self))
    }
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&text(self))
    }
}
