//! Printers: plain text in the article's notation (`c_1`, `s_2`, `√3`, `L_4^2`), which
//! [`super::parse()`] reads back, and LaTeX.

use super::expr::{Expr, Func, Node};
use super::number::Q;
use super::symbol::{Symbol, SymbolKind};
use num_traits::{One, Signed};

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

/// Plain text, readable by [`super::parse()`].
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

/// The name of a symbol in the article's notation (made once per expansion: every printed
/// formula names its symbols).
pub fn symbol_name(s: &Symbol, latex: bool) -> String {
    let rate = s.kind() == SymbolKind::Rate;
    super::memo::name_text(
        super::memo::NameForm::Notation { latex, rate },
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

/// `c_k`/`s_k` for `theta_k`, the symbol's own subscripted name otherwise.
fn trig_shorthand(arg: &Expr, style: Style) -> Option<String> {
    let Node::Sym(s) = arg.node() else {
        return None;
    };
    let (base, sub) = split_name(s.name());
    if base != "theta" || sub.is_empty() || !sub.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    Some(match style {
        Style::Text => format!("_{sub}"),
        Style::Latex => format!("_{{{sub}}}"),
    })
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
        Node::Add(terms) => wrap(prec >= 1, style, out, |out| {
            // A positive term first: `s_1 c_3 - c_1 c_2 s_3`, not `-c_1 c_2 s_3 + s_1 c_3`.
            let mut order: Vec<(bool, Expr)> = terms.iter().map(split_sign).collect();
            if let Some(j) = order.iter().position(|(neg, _)| !neg) {
                let first = order.remove(j);
                order.insert(0, first);
            }
            for (i, (neg, abs)) in order.into_iter().enumerate() {
                match (i, neg) {
                    (0, true) => out.push('-'),
                    (0, false) => {}
                    (_, true) => out.push_str(" - "),
                    (_, false) => out.push_str(" + "),
                }
                write(&abs, style, 1, out);
            }
        }),
        Node::Mul(_) => {
            let (neg, abs) = split_sign(e);
            // -(a - b) prints as b - a: the minus distributed when that leaves a positive term.
            if let (true, Node::Add(terms)) = (neg, abs.node()) {
                if terms.iter().any(|t| split_sign(t).0) {
                    let negated = Expr::add_all(terms.iter().map(|t| -t));
                    write(&negated, style, prec, out);
                    return;
                }
            }
            wrap((neg && prec >= 1) || prec >= 2, style, out, |out| {
                if neg {
                    out.push('-');
                }
                write_product(&abs, style, out);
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
                Style::Text if *n < 0 => out.push_str(&format!("^({n})")),
                Style::Text => out.push_str(&format!("^{n}")),
                Style::Latex => out.push_str(&format!("^{{{n}}}")),
            }
        }
        Node::Sin(a) | Node::Cos(a) => {
            let letter = if matches!(e.node(), Node::Sin(_)) {
                "s"
            } else {
                "c"
            };
            if let Some(sub) = trig_shorthand(a, style) {
                out.push_str(letter);
                out.push_str(&sub);
            } else {
                let name = if letter == "s" { "sin" } else { "cos" };
                match style {
                    Style::Text => out.push_str(name),
                    Style::Latex => out.push_str(&format!("\\{name}")),
                }
                wrap(true, style, out, |out| write(a, style, 0, out));
            }
        }
        Node::Call(Func::Sqrt, args) if args.len() == 1 => {
            let arg = &args[0];
            match (style, arg.as_num()) {
                (Style::Text, Some(q)) if q.is_integer() && !q.is_negative() => {
                    out.push_str(&format!("√{q}"))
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
                Style::Latex => out.push_str(&format!("\\operatorname{{{}}}", f.name())),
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
        out.push_str(&q.to_string());
    } else {
        let sign = if q.is_negative() { "-" } else { "" };
        out.push_str(&format!(
            "{sign}\\frac{{{}}}{{{}}}",
            q.numer().abs(),
            q.denom()
        ));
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

fn is_radical(e: &Expr) -> bool {
    matches!(e.node(), Node::Call(Func::Sqrt, a) if a.len() == 1 && a[0].as_num().is_some_and(|q| q.is_integer() && q.is_positive()))
}

/// A product with a non-negative coefficient: `3√3/2` grouped as one coefficient, then the
/// other factors.
fn write_product(e: &Expr, style: Style, out: &mut String) {
    let factors: Vec<Expr> = match e.node() {
        Node::Mul(fs) => fs.clone(),
        _ => vec![e.clone()],
    };
    let mut coeff = Q::one();
    let mut radicals = Vec::new();
    let mut rest = Vec::new();
    for f in factors {
        if let Some(q) = f.as_num() {
            coeff *= q;
        } else if is_radical(&f) {
            radicals.push(f);
        } else {
            rest.push(f);
        }
    }
    // the numerator and denominator as text, in machine words for the usual small ones
    let (num, num_is_one, den) = match coeff.small_parts() {
        Some((n, d)) => (n.to_string(), n == 1, (d != 1).then(|| d.to_string())),
        None => {
            let (n, d) = (coeff.numer(), coeff.denom());
            (
                n.to_string(),
                n.is_one(),
                (!d.is_one()).then(|| d.to_string()),
            )
        }
    };
    let has_den = den.is_some();
    let den = den.unwrap_or_default();
    let mut coeff_text = String::new();
    let show_num = !num_is_one || (radicals.is_empty() && (has_den || rest.is_empty()));
    if show_num {
        coeff_text.push_str(&num);
    }
    for r in &radicals {
        let mut s = String::new();
        write(r, style, 2, &mut s);
        coeff_text.push_str(&s);
    }
    let mut written = String::new();
    if has_den {
        match style {
            Style::Text if !rest.is_empty() => written.push_str(&format!("({coeff_text}/{den})")),
            Style::Text => written.push_str(&format!("{coeff_text}/{den}")),
            Style::Latex => written.push_str(&format!("\\frac{{{coeff_text}}}{{{den}}}")),
        }
    } else {
        written.push_str(&coeff_text);
    }
    // An integer coefficient is written against its factor (`3h_1`); elsewhere factors are
    // separated by a space unless a parenthesis already separates them.
    let mut glue_free = radicals.is_empty() && !has_den;
    for f in &rest {
        let mut piece = String::new();
        write(f, style, 1, &mut piece);
        let paren = written.ends_with(')') || piece.starts_with('(') || piece.starts_with("\\left");
        if !(written.is_empty() || glue_free || (paren && style == Style::Text)) {
            written.push(' ');
        }
        written.push_str(&piece);
        glue_free = false;
    }
    out.push_str(&written);
}
