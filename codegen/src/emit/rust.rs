//! Prints a [`Dag`] as a Rust function: straight-line `let` statements, one `sin_cos` per
//! angle, literals inline, no branches and no allocation.

use super::dag::{Dag, NodeId, Op};
use crate::cas::Func;
use proc_macro2::{Delimiter, Group, Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use rustc_hash::FxHashMap;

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

/// A literal's source text (`0.5f64`, `(-0.5f64)`).
fn literal(v: f64) -> String {
    let lit = Literal::f64_suffixed(v.abs());
    if v.is_sign_negative() && v != 0.0 {
        format!("(-{lit})")
    } else {
        lit.to_string()
    }
}

/// A symbol's identifier as source text (raw when it is a keyword).
fn ident_text(name: &str) -> String {
    ident(name).to_string()
}

/// `{ body }` from the body's source text, lexed once. A function body is written as text
/// and lexed in one go: building each statement as tokens and splicing them together cost
/// more than the rest of the printing, and a proc-macro host lexes a string in one call where
/// it would take one call per token. Text that does not lex (a printer bug, not an input)
/// becomes a `compile_error!` rather than a panic.
fn block(body: &str) -> Group {
    let tokens = body.parse::<TokenStream>().unwrap_or_else(|e| {
        let msg = format!("internal: the printed function body does not lex: {e}");
        quote!(::core::compile_error!(#msg);)
    });
    Group::new(Delimiter::Brace, tokens)
}

/// The function's tokens.
pub fn function(dag: &Dag, f: &Function) -> TokenStream {
    print_function(dag, f, false, None)
}

/// The `NAME_sc` variant of the function: it also takes `sc[i] = [sin q_i, cos q_i]`, so a
/// caller that has them (a solver that found the angle from its sine and cosine) pays for
/// no `sin_cos`; entries of `sc` for prismatic joints are not read.
pub fn function_sc(dag: &Dag, f: &Function) -> TokenStream {
    print_function(dag, f, true, None)
}

/// [`function_sc`] whose `sc` holds only the first `sc_len` inputs (the angles; the inputs
/// after them are never angles, so their sines and cosines are not passed).
pub fn function_sc_of_first(dag: &Dag, f: &Function, sc_len: usize) -> TokenStream {
    print_function(dag, f, true, Some(sc_len))
}

/// The function and its `_sc` variant.
pub fn function_and_sc(dag: &Dag, f: &Function) -> [TokenStream; 2] {
    [function(dag, f), function_sc(dag, f)]
}

fn print_function(
    dag: &Dag,
    f: &Function,
    trig_inputs: bool,
    sc_len: Option<usize>,
) -> TokenStream {
    use std::fmt::Write;
    let order = dag.schedule(f.outputs);
    let ops = dag.ops(f.outputs);
    let mut names: FxHashMap<NodeId, String> = FxHashMap::default();
    let mut body = String::new();
    let mut sincos_done: FxHashMap<NodeId, ()> = FxHashMap::default();
    let arg = |names: &FxHashMap<NodeId, String>, n: NodeId| -> String {
        match dag.op(n) {
            Op::Const(v) => literal(*v),
            _ => names.get(&n).cloned().unwrap_or_else(|| "f64::NAN".into()),
        }
    };
    // sin_cos of input angles all at once (packed), before anything else.
    let mut lane_args: Vec<NodeId> = Vec::new();
    for &n in &order {
        if let Op::Sin(x) | Op::Cos(x) = dag.op(n) {
            if matches!(dag.op(*x), Op::Joint(..) | Op::Param(_)) && !lane_args.contains(x) {
                lane_args.push(*x);
            }
        }
    }
    if trig_inputs {
        // joint angles: sine and cosine given
        lane_args.retain(|&x| {
            let Op::Joint(i, sym) = dag.op(x) else {
                return true;
            };
            let name = ident_text(sym.name());
            let _ = write!(body, "let {name} = q[{i}];");
            names.insert(x, name);
            let (s_name, c_name) = bind_sin_cos(dag, &order, x, sym.name(), &mut names);
            if s_name != "_" {
                let _ = write!(body, "let {s_name} = sc[{i}][0];");
            }
            if c_name != "_" {
                let _ = write!(body, "let {c_name} = sc[{i}][1];");
            }
            sincos_done.insert(x, ());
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
            names.insert(x, name.clone());
            args.push(name);
            let (s_name, c_name) = bind_sin_cos(dag, &order, x, sym.name(), &mut names);
            sins.push(s_name);
            coss.push(c_name);
            sincos_done.insert(x, ());
        }
        let _ = write!(
            body,
            "let ([{}], [{}]) = ::dh_runtime::sin_cos_lanes([{}]);",
            sins.join(", "),
            coss.join(", "),
            args.join(", ")
        );
    }
    for &n in &order {
        match dag.op(n) {
            Op::Const(_) => {}
            Op::Joint(..) | Op::Param(_) if names.contains_key(&n) => {}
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
                if sincos_done.insert(*x, ()).is_some() {
                    continue;
                }
                let base = match dag.op(*x) {
                    Op::Joint(_, s) | Op::Param(s) => s.name().to_string(),
                    _ => format!("x{x}"),
                };
                let (s_name, c_name) = bind_sin_cos(dag, &order, *x, &base, &mut names);
                let a = arg(&names, *x);
                let _ = write!(
                    body,
                    "let ({s_name}, {c_name}) = ::dh_runtime::sin_cos({a});"
                );
            }
            op => {
                let value = arithmetic(op, &|x| arg(&names, x), call, "f64::NAN");
                let _ = write!(body, "let x{n} = {value};");
                names.insert(n, format!("x{n}"));
            }
        }
    }
    let outs: Vec<String> = f.outputs.iter().map(|&n| arg(&names, n)).collect();
    let joints = Literal::usize_unsuffixed(f.joints);
    let sc_len = Literal::usize_unsuffixed(sc_len.unwrap_or(f.joints));
    let params = f.params;
    let (ret, tail) = match &f.shape {
        Shape::Matrix4 => (
            quote!(::dh_runtime::nalgebra::Matrix4<f64>),
            format!("::dh_runtime::nalgebra::Matrix4::new({})", outs.join(", ")),
        ),
        Shape::Matrix4Array(k) => {
            let mats: Vec<String> = outs
                .chunks(16)
                .map(|c| format!("::dh_runtime::nalgebra::Matrix4::new({})", c.join(", ")))
                .collect();
            let k = Literal::usize_unsuffixed(*k);
            (
                quote!([::dh_runtime::nalgebra::Matrix4<f64>; #k]),
                format!("[{}]", mats.join(", ")),
            )
        }
        Shape::Matrix(r, c) => (
            {
                let (r, c) = (Literal::usize_unsuffixed(*r), Literal::usize_unsuffixed(*c));
                quote!(::dh_runtime::nalgebra::SMatrix<f64, #r, #c>)
            },
            format!(
                "::dh_runtime::nalgebra::SMatrix::<f64, {r}, {c}>::from_row_slice(&[{}])",
                outs.join(", ")
            ),
        ),
        Shape::Array(k) => {
            let k = Literal::usize_unsuffixed(*k);
            (quote!([f64; #k]), format!("[{}]", outs.join(", ")))
        }
        Shape::Points(k) => {
            let points: Vec<String> = outs
                .chunks(3)
                .map(|c| format!("[{}]", c.join(", ")))
                .collect();
            let k = Literal::usize_unsuffixed(*k);
            (quote!([[f64; 3]; #k]), format!("[{}]", points.join(", ")))
        }
    };
    body.push_str(&tail);
    let block = block(&body);
    if trig_inputs {
        let name = format_ident!("{}_sc", f.name);
        let doc = format!(
            "`{}` with the sines and cosines of the joints given: `sc[i] = [sin q_i, cos q_i]`.\n\nOperations: {ops}, no `sin_cos` of a joint.",
            f.name
        );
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
    let mut names: FxHashMap<NodeId, String> = FxHashMap::default();
    let mut body = String::new();
    let mut sincos_done: FxHashMap<NodeId, ()> = FxHashMap::default();
    let nan = format!("{lanes}::splat(f64::NAN)");
    let arg = |names: &FxHashMap<NodeId, String>, n: NodeId| -> String {
        match dag.op(n) {
            Op::Const(v) => format!("{lanes}::splat({})", literal(*v)),
            _ => names.get(&n).cloned().unwrap_or_else(|| nan.clone()),
        }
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
                let value = arithmetic(op, &|x| arg(&names, x), lane_call, &nan);
                let _ = write!(body, "let x{n} = {value};");
                names.insert(n, format!("x{n}"));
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

/// An arithmetic node's value from its arguments' text, a call printed by `call`; `nan` for
/// a node that is none (the scalar and the lane printers share it).
fn arithmetic(
    op: &Op,
    arg: &dyn Fn(NodeId) -> String,
    call: fn(Func, &[String]) -> String,
    nan: &str,
) -> String {
    match op {
        Op::Add(a, b) => format!("{} + {}", arg(*a), arg(*b)),
        Op::Sub(a, b) => format!("{} - {}", arg(*a), arg(*b)),
        Op::Mul(a, b) => format!("{} * {}", arg(*a), arg(*b)),
        Op::Div(a, b) => format!("{} / {}", arg(*a), arg(*b)),
        Op::Neg(a) => format!("-{}", arg(*a)),
        Op::Call(func, args) => {
            let args: Vec<String> = args.iter().map(|a| arg(*a)).collect();
            call(*func, &args)
        }
        _ => nan.to_string(),
    }
}

/// Names the `sin` and `cos` nodes of argument `x` in the schedule (`_` for a missing half).
fn bind_sin_cos(
    dag: &Dag,
    order: &[NodeId],
    x: NodeId,
    base: &str,
    names: &mut FxHashMap<NodeId, String>,
) -> (String, String) {
    let (mut s_name, mut c_name) = ("_".to_string(), "_".to_string());
    for &m in order {
        match dag.op(m) {
            Op::Sin(y) if *y == x => {
                s_name = format_ident!("s_{}", base).to_string();
                names.insert(m, s_name.clone());
            }
            Op::Cos(y) if *y == x => {
                c_name = format_ident!("c_{}", base).to_string();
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
