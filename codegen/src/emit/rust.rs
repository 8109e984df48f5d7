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

fn literal(v: f64) -> TokenStream {
    let lit = Literal::f64_suffixed(v.abs());
    if v.is_sign_negative() && v != 0.0 {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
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
    let order = dag.schedule(f.outputs);
    let ops = dag.ops(f.outputs);
    let mut names: FxHashMap<NodeId, TokenStream> = FxHashMap::default();
    let mut stmts = Vec::new();
    let mut sincos_done: FxHashMap<NodeId, ()> = FxHashMap::default();
    let arg = |names: &FxHashMap<NodeId, TokenStream>, n: NodeId| -> TokenStream {
        match dag.op(n) {
            Op::Const(v) => literal(*v),
            _ => names.get(&n).cloned().unwrap_or_else(|| quote!(f64::NAN)),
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
            let idx = Literal::usize_unsuffixed(*i);
            let name = ident(sym.name());
            stmts.push(quote!(let #name = q[#idx];));
            names.insert(x, quote!(#name));
            let (s_name, c_name) = bind_sin_cos(dag, &order, x, sym.name(), &mut names);
            if s_name.to_string() != "_" {
                stmts.push(quote!(let #s_name = sc[#idx][0];));
            }
            if c_name.to_string() != "_" {
                stmts.push(quote!(let #c_name = sc[#idx][1];));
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
            let name = ident(sym.name());
            stmts.push(match dag.op(x) {
                Op::Joint(i, _) => {
                    let idx = Literal::usize_unsuffixed(*i);
                    quote!(let #name = q[#idx];)
                }
                _ => quote!(let #name = p.#name;),
            });
            names.insert(x, quote!(#name));
            args.push(quote!(#name));
            let (s_name, c_name) = bind_sin_cos(dag, &order, x, sym.name(), &mut names);
            sins.push(s_name);
            coss.push(c_name);
            sincos_done.insert(x, ());
        }
        stmts.push(
            quote!(let ([#(#sins),*], [#(#coss),*]) = ::dh_runtime::sin_cos_lanes([#(#args),*]);),
        );
    }
    for &n in &order {
        match dag.op(n) {
            Op::Const(_) => {}
            Op::Joint(..) | Op::Param(_) if names.contains_key(&n) => {}
            Op::Joint(i, s) => {
                let name = ident(s.name());
                let idx = Literal::usize_unsuffixed(*i);
                stmts.push(quote!(let #name = q[#idx];));
                names.insert(n, quote!(#name));
            }
            Op::Param(s) => {
                let name = ident(s.name());
                stmts.push(quote!(let #name = p.#name;));
                names.insert(n, quote!(#name));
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
                stmts.push(quote!(let (#s_name, #c_name) = ::dh_runtime::sin_cos(#a);));
            }
            op => {
                let name = format_ident!("x{}", n);
                let value = arithmetic(op, &|x| arg(&names, x), call, quote!(f64::NAN));
                stmts.push(quote!(let #name = #value;));
                names.insert(n, quote!(#name));
            }
        }
    }
    let outs: Vec<TokenStream> = f.outputs.iter().map(|&n| arg(&names, n)).collect();
    let joints = Literal::usize_unsuffixed(f.joints);
    let sc_len = Literal::usize_unsuffixed(sc_len.unwrap_or(f.joints));
    let params = f.params;
    let (ret, body) = match &f.shape {
        Shape::Matrix4 => (
            quote!(::dh_runtime::nalgebra::Matrix4<f64>),
            quote!(::dh_runtime::nalgebra::Matrix4::new(#(#outs),*)),
        ),
        Shape::Matrix4Array(k) => {
            let mats: Vec<TokenStream> = outs
                .chunks(16)
                .map(|c| quote!(::dh_runtime::nalgebra::Matrix4::new(#(#c),*)))
                .collect();
            let k = Literal::usize_unsuffixed(*k);
            (
                quote!([::dh_runtime::nalgebra::Matrix4<f64>; #k]),
                quote!([#(#mats),*]),
            )
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (Literal::usize_unsuffixed(*r), Literal::usize_unsuffixed(*c));
            (
                quote!(::dh_runtime::nalgebra::SMatrix<f64, #r, #c>),
                quote!(::dh_runtime::nalgebra::SMatrix::<f64, #r, #c>::from_row_slice(&[#(#outs),*])),
            )
        }
        Shape::Array(k) => {
            let k = Literal::usize_unsuffixed(*k);
            (quote!([f64; #k]), quote!([#(#outs),*]))
        }
        Shape::Points(k) => {
            let points: Vec<TokenStream> = outs.chunks(3).map(|c| quote!([#(#c),*])).collect();
            let k = Literal::usize_unsuffixed(*k);
            (quote!([[f64; 3]; #k]), quote!([#(#points),*]))
        }
    };
    let block = block(stmts, body);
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

/// `{ stmts tail }`, the statements moved in: interpolating them into `quote!` would copy
/// every token of a function body, and a group is passed on by reference.
fn block(stmts: Vec<TokenStream>, tail: TokenStream) -> Group {
    let mut body = TokenStream::new();
    body.extend(stmts);
    body.extend(tail);
    Group::new(Delimiter::Brace, body)
}

/// `NAME_lanes`: [`function_sc`] of a [`Shape::Matrix4`] function over
/// `::dh_runtime::Lanes<L>`, returning the first three rows row-major, so that `L`
/// evaluations run as packed instructions (the arm driver's check of its solutions).
pub fn function_lanes(dag: &Dag, f: &Function) -> TokenStream {
    let order = dag.schedule(f.outputs);
    let lanes = quote!(::dh_runtime::Lanes::<L>);
    let mut names: FxHashMap<NodeId, TokenStream> = FxHashMap::default();
    let mut stmts = Vec::new();
    let mut sincos_done: FxHashMap<NodeId, ()> = FxHashMap::default();
    let arg = |names: &FxHashMap<NodeId, TokenStream>, n: NodeId| -> TokenStream {
        match dag.op(n) {
            Op::Const(v) => {
                let v = literal(*v);
                quote!(#lanes::splat(#v))
            }
            _ => names
                .get(&n)
                .cloned()
                .unwrap_or_else(|| quote!(#lanes::splat(f64::NAN))),
        }
    };
    for &n in &order {
        match dag.op(n) {
            Op::Const(_) => {}
            Op::Joint(i, s) => {
                let (name, idx) = (ident(s.name()), Literal::usize_unsuffixed(*i));
                stmts.push(quote!(let #name = q[#idx];));
                names.insert(n, quote!(#name));
            }
            Op::Param(s) => {
                let name = ident(s.name());
                stmts.push(quote!(let #name = #lanes::splat(p.#name);));
                names.insert(n, quote!(#name));
            }
            Op::Sin(x) | Op::Cos(x) => {
                if sincos_done.insert(*x, ()).is_some() {
                    continue;
                }
                if let Op::Joint(i, sym) = dag.op(*x) {
                    let idx = Literal::usize_unsuffixed(*i);
                    let (s_name, c_name) = bind_sin_cos(dag, &order, *x, sym.name(), &mut names);
                    if s_name.to_string() != "_" {
                        stmts.push(quote!(let #s_name = sc[#idx][0];));
                    }
                    if c_name.to_string() != "_" {
                        stmts.push(quote!(let #c_name = sc[#idx][1];));
                    }
                    continue;
                }
                let base = match dag.op(*x) {
                    Op::Param(s) => s.name().to_string(),
                    _ => format!("x{x}"),
                };
                let (s_name, c_name) = bind_sin_cos(dag, &order, *x, &base, &mut names);
                let a = arg(&names, *x);
                stmts.push(quote!(let (#s_name, #c_name) = #a.sin_cos();));
            }
            op => {
                let name = format_ident!("x{}", n);
                let value = arithmetic(
                    op,
                    &|x| arg(&names, x),
                    lane_call,
                    quote!(#lanes::splat(f64::NAN)),
                );
                stmts.push(quote!(let #name = #value;));
                names.insert(n, quote!(#name));
            }
        }
    }
    let outs: Vec<TokenStream> = f.outputs.iter().take(12).map(|&n| arg(&names, n)).collect();
    let joints = Literal::usize_unsuffixed(f.joints);
    let params = f.params;
    let name = format_ident!("{}_lanes", f.name);
    let block = block(stmts, quote!([#(#outs),*]));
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

fn lane_call(f: Func, args: &[TokenStream]) -> TokenStream {
    let a = &args[0];
    match f {
        Func::Atan2 => {
            let b = &args[1];
            quote!(#a.zip(#b, f64::atan2))
        }
        Func::Sqrt => quote!(#a.map(f64::sqrt)),
        Func::Asin => quote!(#a.map(f64::asin)),
        Func::Acos => quote!(#a.map(f64::acos)),
        Func::Atan => quote!(#a.map(f64::atan)),
        Func::Tan => quote!(#a.map(f64::tan)),
        Func::Abs => quote!(#a.map(f64::abs)),
        Func::Exp => quote!(#a.map(f64::exp)),
        Func::Ln => quote!(#a.map(f64::ln)),
    }
}

/// An arithmetic node's value from its arguments' tokens, a call printed by `call`; `nan`
/// for a node that is none (the scalar and the lane printers share it).
fn arithmetic(
    op: &Op,
    arg: &dyn Fn(NodeId) -> TokenStream,
    call: fn(Func, &[TokenStream]) -> TokenStream,
    nan: TokenStream,
) -> TokenStream {
    match op {
        Op::Add(a, b) => {
            let (a, b) = (arg(*a), arg(*b));
            quote!(#a + #b)
        }
        Op::Sub(a, b) => {
            let (a, b) = (arg(*a), arg(*b));
            quote!(#a - #b)
        }
        Op::Mul(a, b) => {
            let (a, b) = (arg(*a), arg(*b));
            quote!(#a * #b)
        }
        Op::Div(a, b) => {
            let (a, b) = (arg(*a), arg(*b));
            quote!(#a / #b)
        }
        Op::Neg(a) => {
            let a = arg(*a);
            quote!(-#a)
        }
        Op::Call(func, args) => {
            let args: Vec<TokenStream> = args.iter().map(|a| arg(*a)).collect();
            call(*func, &args)
        }
        _ => nan,
    }
}

/// Names the `sin` and `cos` nodes of argument `x` in the schedule (`_` for a missing half).
fn bind_sin_cos(
    dag: &Dag,
    order: &[NodeId],
    x: NodeId,
    base: &str,
    names: &mut FxHashMap<NodeId, TokenStream>,
) -> (TokenStream, TokenStream) {
    let (mut s_name, mut c_name) = (quote!(_), quote!(_));
    for &m in order {
        match dag.op(m) {
            Op::Sin(y) if *y == x => {
                let id = format_ident!("s_{}", base);
                s_name = quote!(#id);
                names.insert(m, s_name.clone());
            }
            Op::Cos(y) if *y == x => {
                let id = format_ident!("c_{}", base);
                c_name = quote!(#id);
                names.insert(m, c_name.clone());
            }
            _ => {}
        }
    }
    (s_name, c_name)
}

fn call(f: Func, args: &[TokenStream]) -> TokenStream {
    let a = &args[0];
    match f {
        Func::Sqrt => quote!(#a.sqrt()),
        Func::Atan2 => {
            let b = &args[1];
            quote!(#a.atan2(#b))
        }
        Func::Asin => quote!(#a.asin()),
        Func::Acos => quote!(#a.acos()),
        Func::Atan => quote!(#a.atan()),
        Func::Tan => quote!(#a.tan()),
        Func::Abs => quote!(#a.abs()),
        Func::Exp => quote!(#a.exp()),
        Func::Ln => quote!(#a.ln()),
    }
}

/// Formats tokens of items as a Rust source file.
pub fn pretty(items: &TokenStream) -> String {
    match syn::parse2::<syn::File>(items.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(_) => items.to_string(),
    }
}
