//! Prints a [`Dag`] as a Rust function: straight-line `let` statements, one `sin_cos` per
//! angle, literals inline, no branches and no allocation.

use super::dag::{Dag, NodeId, Op};
use super::lex::lex;
use crate::cas::Func;
use proc_macro2::{Delimiter, Group, Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote, ToTokens};
use rustc_hash::{FxHashMap, FxHashSet};

/// How a function returns its outputs (row-major).
#[derive(Clone, Debug)]
pub enum Shape {
    /// `nalgebra::Matrix4<f64>` from 16 outputs.
    Matrix4,
    /// `[nalgebra::Matrix4<f64>; n]` from `16 n` outputs.
    Matrix4Array(usize),
    /// `nalgebra::SMatrix<f64, rows, cols>`.
    Matrix(usize, usize),
    /// `[f64; n]`.
    Array(usize),
    /// `[[f64; 3]; n]` from `3 n` outputs (points in space).
    Points(usize),
}

/// A function to print.
pub struct Function<'a> {
    /// The function's name.
    pub name: &'a str,
    /// Its documentation (the op count is appended).
    pub doc: &'a str,
    /// The length of its joint array `q`.
    pub joints: usize,
    /// The parameter struct it takes.
    pub params: &'a Ident,
    /// The nodes it returns.
    pub outputs: &'a [NodeId],
    /// How it returns them.
    pub shape: Shape,
}

/// A valid identifier for a symbol name (raw when it is a keyword).
pub fn ident(name: &str) -> Ident {
    if let Ok(id) = syn::parse_str::<Ident>(name) {
        return id;
    }
    // keywords as raw identifiers; the few that cannot be raw (`self`, `crate`, ...) are
    // refused by the declaration parser, and get a suffix here rather than a panic
    if matches!(name, "self" | "Self" | "super" | "crate" | "_")
        || syn::parse_str::<Ident>(&format!("r#{name}")).is_err()
    {
        return format_ident!("{}_", name.replace(|c: char| !c.is_alphanumeric(), "_"));
    }
    Ident::new_raw(name, Span::call_site())
}

/// An unsuffixed integer literal (an array length, an index).
pub(crate) fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// A string literal with the same text as `Literal::string(s)`. That escapes every character
/// through `char::escape_debug` (a Unicode table lookup each), which made the formula and doc
/// strings cost as much as lexing the function bodies; printable ASCII needs only `\\`, `"`
/// and the line breaks escaped, so such text is quoted here and read back as one literal.
pub(crate) fn string_literal(s: &str) -> Literal {
    let plain = |b: &u8| (0x20..0x7f).contains(b) && *b != b'\\' && *b != b'"';
    let mut quoted = String::with_capacity(s.len() + 2 + s.len() / 8);
    quoted.push('"');
    let mut rest = s;
    while let Some(k) = rest.bytes().position(|b| !plain(&b)) {
        quoted.push_str(&rest[..k]);
        quoted.push_str(match rest.as_bytes()[k] {
            b'\\' => "\\\\",
            b'"' => "\\\"",
            b'\n' => "\\n",
            _ => return Literal::string(s),
        });
        rest = &rest[k + 1..];
    }
    quoted.push_str(rest);
    quoted.push('"');
    quoted.parse().unwrap_or_else(|_| Literal::string(s))
}

/// [`string_literal`] of each item, for an array of strings.
pub(crate) fn to_literals(items: &[impl AsRef<str>]) -> Vec<Literal> {
    items.iter().map(|s| string_literal(s.as_ref())).collect()
}

/// A constant's source text (`0.5f64`, `(-0.5f64)`), written into `out`: the text
/// `Literal::f64_suffixed` gives, without making the literal. A value past `f64`'s range (an
/// exact constant too large for it) is `f64::INFINITY`, which the literal would refuse.
fn write_literal(out: &mut String, v: f64) {
    use std::fmt::Write;
    let _ = match (v.is_finite(), v.is_sign_negative() && v != 0.0) {
        (true, false) => write!(out, "{}f64", v.abs()),
        (true, true) => write!(out, "(-{}f64)", -v),
        (false, _) if v.is_nan() => write!(out, "f64::NAN"),
        (false, false) => write!(out, "f64::INFINITY"),
        (false, true) => write!(out, "(-f64::INFINITY)"),
    };
}

/// A constant as tokens (`0.5f64`, `-0.5f64`), `f64::INFINITY` or `f64::NAN` outside the
/// range, where `Literal::f64_suffixed` would panic.
pub(crate) fn float_tokens(v: f64) -> TokenStream {
    match (v.is_finite(), v.is_sign_negative() && v != 0.0) {
        (true, false) => Literal::f64_suffixed(v.abs()).into_token_stream(),
        (true, true) => {
            let lit = Literal::f64_suffixed(-v);
            quote!(-#lit)
        }
        (false, _) if v.is_nan() => quote!(f64::NAN),
        (false, false) => quote!(f64::INFINITY),
        (false, true) => quote!(f64::NEG_INFINITY),
    }
}

/// A symbol's identifier as source text (raw when it is a keyword), made once per expansion:
/// every function prints its joints and parameters.
fn ident_text(name: &str) -> String {
    use crate::cas::memo::{name_text, NameForm};
    name_text(NameForm::Identifier, name, || ident(name).to_string()).to_string()
}

/// `{ body }` from the body's source text, lexed once. A function body is written as text
/// and lexed in one go: building each statement as tokens and splicing them together cost
/// more than the rest of the printing, and a proc-macro host lexes a string in one call where
/// it would take one call per token.
fn block(body: &str) -> Group {
    Group::new(Delimiter::Brace, lex(body))
}

/// The function's tokens.
pub fn function(dag: &Dag, f: &Function) -> TokenStream {
    let [plain] = print_functions(dag, f, [Variant::Plain]);
    plain
}

/// The `NAME_sc` variant of the function: it also takes `sc[i] = [sin q_i, cos q_i]`, so a
/// caller that has them (a solver that found the angle from its sine and cosine) pays for
/// no `sin_cos`; entries of `sc` for prismatic joints are not read.
pub fn function_sc(dag: &Dag, f: &Function) -> TokenStream {
    let [sc] = print_functions(dag, f, [Variant::Sc(None)]);
    sc
}

/// [`function_sc`] whose `sc` holds only the first `sc_len` inputs (the angles; the inputs
/// after them are never angles, so their sines and cosines are not passed).
pub fn function_sc_of_first(dag: &Dag, f: &Function, sc_len: usize) -> TokenStream {
    let [sc] = print_functions(dag, f, [Variant::Sc(Some(sc_len))]);
    sc
}

/// The function and its `_sc` variant: the two differ only in how the joints' sines and
/// cosines are bound, so the rest of the body is printed and lexed once.
pub fn function_and_sc(dag: &Dag, f: &Function) -> [TokenStream; 2] {
    print_functions(dag, f, [Variant::Plain, Variant::Sc(None)])
}

/// How a printed function gets its joints' sines and cosines.
#[derive(Clone, Copy)]
enum Variant {
    /// One packed `sin_cos` of the angles.
    Plain,
    /// Given in `sc` (of the first `n` inputs when `Some(n)`).
    Sc(Option<usize>),
}

/// The names a body has bound so far: each node's, and the angles whose sine and cosine are.
#[derive(Default, PartialEq)]
struct Bound {
    names: Names,
    sin_cos: FxHashSet<NodeId>,
}

/// The name each bound node has: a declared name or a sine's or cosine's as text, a computed
/// value's `x<n>` written where it is read (most nodes are computed values, and their names
/// are not worth a string each).
#[derive(Default, PartialEq)]
struct Names(FxHashMap<NodeId, Option<String>>);

impl Names {
    fn insert(&mut self, n: NodeId, name: String) {
        self.0.insert(n, Some(name));
    }

    /// Binds a computed value to `x<n>`.
    fn insert_value(&mut self, n: NodeId) {
        self.0.insert(n, None);
    }

    fn contains(&self, n: NodeId) -> bool {
        self.0.contains_key(&n)
    }

    /// Writes `n`'s name, or `missing` where it is not bound.
    fn write(&self, out: &mut String, n: NodeId, missing: &str) {
        match self.0.get(&n) {
            Some(Some(name)) => out.push_str(name),
            Some(None) => {
                out.push('x');
                push_decimal(out, n);
            }
            None => out.push_str(missing),
        }
    }
}

/// `n` in decimal, without the formatting machinery (a body reads thousands of `x<n>`).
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

/// The statements that bind the angles' sines and cosines (the joints' from `sc` for an
/// `_sc` variant), packed into one `sin_cos_lanes` call, before anything else.
fn prologue(dag: &Dag, order: &[NodeId], sc_given: bool, bound: &mut Bound) -> String {
    use std::fmt::Write;
    let mut body = String::new();
    let mut lane_args: Vec<NodeId> = Vec::new();
    for &n in order {
        if let Op::Sin(x) | Op::Cos(x) = dag.op(n) {
            if matches!(dag.op(*x), Op::Joint(..) | Op::Param(_)) && !lane_args.contains(x) {
                lane_args.push(*x);
            }
        }
    }
    if sc_given {
        // joint angles: sine and cosine given
        lane_args.retain(|&x| {
            let Op::Joint(i, sym) = dag.op(x) else {
                return true;
            };
            let name = ident_text(sym.name());
            let _ = write!(body, "let {name} = q[{i}];");
            bound.names.insert(x, name);
            let (s_name, c_name) = bind_sin_cos(dag, order, x, sym.name(), &mut bound.names);
            if s_name != "_" {
                let _ = write!(body, "let {s_name} = sc[{i}][0];");
            }
            if c_name != "_" {
                let _ = write!(body, "let {c_name} = sc[{i}][1];");
            }
            bound.sin_cos.insert(x);
            false
        });
    }
    if !lane_args.is_empty() {
        let (mut args, mut sins, mut coss) = (Vec::new(), Vec::new(), Vec::new());
        for &x in &lane_args {
            let (Op::Joint(_, sym) | Op::Param(sym)) = dag.op(x) else {
                continue;
            };
            let name = ident_text(sym.name());
            let _ = match dag.op(x) {
                Op::Joint(i, _) => write!(body, "let {name} = q[{i}];"),
                _ => write!(body, "let {name} = p.{name};"),
            };
            bound.names.insert(x, name.clone());
            args.push(name);
            let (s_name, c_name) = bind_sin_cos(dag, order, x, sym.name(), &mut bound.names);
            sins.push(s_name);
            coss.push(c_name);
            bound.sin_cos.insert(x);
        }
        let _ = write!(
            body,
            "let ([{}], [{}]) = ::dh_runtime::sin_cos_lanes([{}]);",
            sins.join(", "),
            coss.join(", "),
            args.join(", ")
        );
    }
    body
}

/// The rest of the body, after the prologue bound `bound`: one statement per node, then the
/// value returned.
fn statements(dag: &Dag, order: &[NodeId], f: &Function, mut bound: Bound) -> String {
    use std::fmt::Write;
    let mut body = String::new();
    let write_arg = |names: &Names, out: &mut String, n: NodeId| match dag.op(n) {
        Op::Const(v) => write_literal(out, *v),
        _ => names.write(out, n, "f64::NAN"),
    };
    let names = &mut bound.names;
    for &n in order {
        match dag.op(n) {
            Op::Const(_) => {}
            Op::Joint(..) | Op::Param(_) if names.contains(n) => {}
            Op::Joint(i, s) => {
                let name = ident_text(s.name());
                let _ = write!(body, "let {name} = q[{i}];");
                names.insert(n, name);
            }
            Op::Param(s) => {
                let name = ident_text(s.name());
                let _ = write!(body, "let {name} = p.{name};");
                names.insert(n, name);
            }
            Op::Sin(x) | Op::Cos(x) => {
                if !bound.sin_cos.insert(*x) {
                    continue;
                }
                let base = match dag.op(*x) {
                    Op::Joint(_, s) | Op::Param(s) => s.name().to_string(),
                    _ => format!("x{x}"),
                };
                let (s_name, c_name) = bind_sin_cos(dag, order, *x, &base, names);
                let _ = write!(body, "let ({s_name}, {c_name}) = ::dh_runtime::sin_cos(");
                write_arg(names, &mut body, *x);
                body.push_str(");");
            }
            op => {
                body.push_str("let x");
                push_decimal(&mut body, n);
                body.push_str(" = ");
                arithmetic(
                    op,
                    &mut body,
                    &|out, x| write_arg(names, out, x),
                    call,
                    "f64::NAN",
                );
                body.push(';');
                names.insert_value(n);
            }
        }
    }
    let outs: Vec<String> = f
        .outputs
        .iter()
        .map(|&n| {
            let mut out = String::new();
            write_arg(names, &mut out, n);
            out
        })
        .collect();
    let value = match &f.shape {
        Shape::Matrix4 => format!("::dh_runtime::nalgebra::Matrix4::new({})", outs.join(", ")),
        Shape::Matrix4Array(_) => {
            let mats: Vec<String> = outs
                .chunks(16)
                .map(|c| format!("::dh_runtime::nalgebra::Matrix4::new({})", c.join(", ")))
                .collect();
            format!("[{}]", mats.join(", "))
        }
        Shape::Matrix(r, c) => format!(
            "::dh_runtime::nalgebra::SMatrix::<f64, {r}, {c}>::from_row_slice(&[{}])",
            outs.join(", ")
        ),
        Shape::Array(_) => format!("[{}]", outs.join(", ")),
        Shape::Points(_) => {
            let points: Vec<String> = outs
                .chunks(3)
                .map(|c| format!("[{}]", c.join(", ")))
                .collect();
            format!("[{}]", points.join(", "))
        }
    };
    body.push_str(&value);
    body
}

/// The function in each variant. The statements after the prologue are the same in every
/// variant (the prologues bind the same names), so they are printed and lexed once.
fn print_functions<const N: usize>(
    dag: &Dag,
    f: &Function,
    variants: [Variant; N],
) -> [TokenStream; N] {
    let order = dag.schedule(f.outputs);
    let ops = dag.ops(f.outputs);
    let mut bound = None;
    let prologues = variants.map(|v| {
        let mut b = Bound::default();
        let text = prologue(dag, &order, matches!(v, Variant::Sc(_)), &mut b);
        debug_assert!(bound.as_ref().is_none_or(|first| *first == b));
        bound.get_or_insert(b);
        lex(&text)
    });
    let mut rest = Some(lex(&statements(dag, &order, f, bound.unwrap_or_default())));
    let mut prologues = prologues.into_iter().enumerate();
    variants.map(|v| {
        let (k, mut body) = prologues.next().unwrap_or_default();
        // the last variant takes the statements, the others a copy
        let statements = if k + 1 == N {
            rest.take()
        } else {
            rest.clone()
        };
        body.extend(statements.unwrap_or_default());
        signature(f, v, ops, Group::new(Delimiter::Brace, body))
    })
}

/// The function's signature, docs and attributes around its body.
fn signature(f: &Function, variant: Variant, ops: usize, block: Group) -> TokenStream {
    let joints = Literal::usize_unsuffixed(f.joints);
    let params = f.params;
    let ret = match &f.shape {
        Shape::Matrix4 => quote!(::dh_runtime::nalgebra::Matrix4<f64>),
        Shape::Matrix4Array(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!([::dh_runtime::nalgebra::Matrix4<f64>; #k])
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (Literal::usize_unsuffixed(*r), Literal::usize_unsuffixed(*c));
            quote!(::dh_runtime::nalgebra::SMatrix<f64, #r, #c>)
        }
        Shape::Array(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!([f64; #k])
        }
        Shape::Points(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!([[f64; 3]; #k])
        }
    };
    if let Variant::Sc(sc_len) = variant {
        let sc_len = Literal::usize_unsuffixed(sc_len.unwrap_or(f.joints));
        let name = format_ident!("{}_sc", f.name);
        let doc = format!(
            "`{}` with the sines and cosines of the joints given: `sc[i] = [sin q_i, cos q_i]`.\n\nOperations: {ops}, no `sin_cos` of a joint.",
            f.name
        );
        let doc = string_literal(&doc);
        return quote! {
            #[doc = #doc]
            #[inline(always)]
            #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
            pub fn #name(q: &[f64; #joints], sc: &[[f64; 2]; #sc_len], p: &#params) -> #ret #block
        };
    }
    let name = format_ident!("{}", f.name);
    let doc = format!(
        "{}\n\nOperations: {ops} (each +, -, *, /, negation and call; one `sin_cos` per angle).",
        f.doc
    );
    let doc = string_literal(&doc);
    quote! {
        #[doc = #doc]
        #[inline]
        #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
        pub fn #name(q: &[f64; #joints], p: &#params) -> #ret #block
    }
}

/// `NAME_lanes`: [`function_sc`] of a [`Shape::Matrix4`] function over
/// `::dh_runtime::Lanes<L>`, returning the first three rows row-major, so that `L`
/// evaluations run as packed instructions (the arm driver's check of its solutions).
pub fn function_lanes(dag: &Dag, f: &Function) -> TokenStream {
    use std::fmt::Write;
    let order = dag.schedule(f.outputs);
    let lanes = "::dh_runtime::Lanes::<L>";
    let mut names = Names::default();
    let mut body = String::new();
    let mut sincos_done: FxHashMap<NodeId, ()> = FxHashMap::default();
    let nan = format!("{lanes}::splat(f64::NAN)");
    let write_arg = |names: &Names, out: &mut String, n: NodeId| match dag.op(n) {
        Op::Const(v) => {
            let _ = write!(out, "{lanes}::splat(");
            write_literal(out, *v);
            out.push(')');
        }
        _ => names.write(out, n, &nan),
    };
    let arg = |names: &Names, n: NodeId| -> String {
        let mut out = String::new();
        write_arg(names, &mut out, n);
        out
    };
    for &n in &order {
        match dag.op(n) {
            Op::Const(_) => {}
            Op::Joint(i, s) => {
                let name = ident_text(s.name());
                let _ = write!(body, "let {name} = q[{i}];");
                names.insert(n, name);
            }
            Op::Param(s) => {
                let name = ident_text(s.name());
                let _ = write!(body, "let {name} = {lanes}::splat(p.{name});");
                names.insert(n, name);
            }
            Op::Sin(x) | Op::Cos(x) => {
                if sincos_done.insert(*x, ()).is_some() {
                    continue;
                }
                if let Op::Joint(i, sym) = dag.op(*x) {
                    let (s_name, c_name) = bind_sin_cos(dag, &order, *x, sym.name(), &mut names);
                    if s_name != "_" {
                        let _ = write!(body, "let {s_name} = sc[{i}][0];");
                    }
                    if c_name != "_" {
                        let _ = write!(body, "let {c_name} = sc[{i}][1];");
                    }
                    continue;
                }
                let base = match dag.op(*x) {
                    Op::Param(s) => s.name().to_string(),
                    _ => format!("x{x}"),
                };
                let (s_name, c_name) = bind_sin_cos(dag, &order, *x, &base, &mut names);
                let a = arg(&names, *x);
                let _ = write!(body, "let ({s_name}, {c_name}) = {a}.sin_cos();");
            }
            op => {
                let _ = write!(body, "let x{n} = ");
                arithmetic(
                    op,
                    &mut body,
                    &|out, x| write_arg(&names, out, x),
                    lane_call,
                    &nan,
                );
                body.push(';');
                names.insert_value(n);
            }
        }
    }
    let outs: Vec<String> = f.outputs.iter().take(12).map(|&n| arg(&names, n)).collect();
    let _ = write!(body, "[{}]", outs.join(", "));
    let block = block(&body);
    let joints = Literal::usize_unsuffixed(f.joints);
    let params = f.params;
    let name = format_ident!("{}_lanes", f.name);
    let doc = format!(
        "`{}_sc` of `L` configurations at once, one per lane: the first three rows, row-major.",
        f.name
    );
    let doc = string_literal(&doc);
    quote! {
        #[doc = #doc]
        #[inline(always)]
        #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
        pub fn #name<const L: usize>(
            q: &[::dh_runtime::Lanes<L>; #joints],
            sc: &[[::dh_runtime::Lanes<L>; 2]; #joints],
            p: &#params,
        ) -> [::dh_runtime::Lanes<L>; 12] #block
    }
}

/// A call over lanes: each function is `f64`'s method of the same name, lane by lane.
fn lane_call(f: Func, args: &[String]) -> String {
    let (a, name) = (&args[0], f.name());
    match f {
        Func::Atan2 => format!("{a}.zip({}, f64::{name})", args[1]),
        _ => format!("{a}.map(f64::{name})"),
    }
}

/// Writes an arithmetic node's value from its arguments (each written by `arg`), a call
/// printed by `call`; `nan` for a node that is none (the scalar and the lane printers share
/// it).
fn arithmetic(
    op: &Op,
    out: &mut String,
    arg: &dyn Fn(&mut String, NodeId),
    call: fn(Func, &[String]) -> String,
    nan: &str,
) {
    let mut binary = |a: NodeId, sign: &str, b: NodeId| {
        arg(out, a);
        out.push_str(sign);
        arg(out, b);
    };
    match op {
        Op::Add(a, b) => binary(*a, " + ", *b),
        Op::Sub(a, b) => binary(*a, " - ", *b),
        Op::Mul(a, b) => binary(*a, " * ", *b),
        Op::Div(a, b) => binary(*a, " / ", *b),
        Op::Neg(a) => {
            out.push('-');
            arg(out, *a);
        }
        Op::Call(func, args) => {
            let args: Vec<String> = args
                .iter()
                .map(|&a| {
                    let mut text = String::new();
                    arg(&mut text, a);
                    text
                })
                .collect();
            out.push_str(&call(*func, &args));
        }
        _ => out.push_str(nan),
    }
}

/// Names the `sin` and `cos` nodes of argument `x` in the schedule (`_` for a missing half).
fn bind_sin_cos(
    dag: &Dag,
    order: &[NodeId],
    x: NodeId,
    base: &str,
    names: &mut Names,
) -> (String, String) {
    // `base` is a declared name or `x<n>`: with the prefix, an identifier and no keyword
    let (mut s_name, mut c_name) = ("_".to_string(), "_".to_string());
    for &m in order {
        match dag.op(m) {
            Op::Sin(y) if *y == x => {
                s_name = format!("s_{base}");
                names.insert(m, s_name.clone());
            }
            Op::Cos(y) if *y == x => {
                c_name = format!("c_{base}");
                names.insert(m, c_name.clone());
            }
            _ => {}
        }
    }
    (s_name, c_name)
}

/// A call: each function is `f64`'s method of the same name (`atan2` taking the second
/// argument).
fn call(f: Func, args: &[String]) -> String {
    format!("{}.{}({})", args[0], f.name(), args[1..].join(", "))
}

/// Formats tokens of items as a Rust source file.
pub fn pretty(items: &TokenStream) -> String {
    match syn::parse2::<syn::File>(items.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(_) => items.to_string(),
    }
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

    #[test]
    fn string_literals_read_as_the_escaped_ones() {
        let cases = [
            "",
            "c_1 c_2 - s_1 s_2",
            "-\\left(c_{1} + \\frac{a}{b}\\right)",
            "say \"q\" and 'q'",
            "two\n\nparagraphs\n",
            "\\",
            "\"",
            "tab\there",
            "carriage\rreturn",
            "nul\0 and \u{7f}",
            "θ₁ = atan2(y, x) · √2",
            "\u{301}combining first",
            "ends with a backslash \\",
        ];
        for s in cases {
            assert_eq!(
                string_literal(s).to_string(),
                Literal::string(s).to_string(),
                "{s:?}"
            );
        }
        // every printable ASCII character and the line break, each alone and in a run
        let all: String = (0x20u8..0x7f).map(char::from).chain(['\n']).collect();
        for c in all.chars() {
            let s = c.to_string();
            assert_eq!(
                string_literal(&s).to_string(),
                Literal::string(&s).to_string()
            );
        }
        assert_eq!(
            string_literal(&all).to_string(),
            Literal::string(&all).to_string()
        );
    }

    #[test]
    fn constants_print_as_their_literals() {
        let text = |v: f64| {
            let mut out = String::new();
            write_literal(&mut out, v);
            out
        };
        for v in [
            0.0,
            -0.0,
            1.0,
            60.0,
            0.5,
            1e-300,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(text(v), Literal::f64_suffixed(v.abs()).to_string(), "{v}");
            if v != 0.0 {
                assert_eq!(text(-v), format!("(-{})", Literal::f64_suffixed(v)), "{v}");
            }
        }
        // outside the range: constants of `f64`, not literals (which would panic)
        assert_eq!(text(f64::INFINITY), "f64::INFINITY");
        assert_eq!(text(f64::NEG_INFINITY), "(-f64::INFINITY)");
        assert_eq!(text(f64::NAN), "f64::NAN");
    }
}
