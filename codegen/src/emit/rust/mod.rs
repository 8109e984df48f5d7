//! Prints a [`Dag`] as a Rust function: straight-line `let` statements, one `sin_cos` per
//! angle, literals inline, no branches and no allocation. The body is written as tokens
//! (`code::Code`) and the signature around it with `quote`; every path is absolute
//! (`::dh_runtime::...`).

mod body;
mod code;

use body::{Body, Bound, Target};
pub use code::ident;
pub(crate) use code::{string_literal, to_literals};

use super::dag::{Dag, NodeId, Op};
use proc_macro2::{Delimiter, Group, Ident, Literal, TokenStream};
use quote::{format_ident, quote, ToTokens};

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

impl<'a> Function<'a> {
    /// A function of the joints `q: &[f64; joints]` and the parameters `p: &params`.
    pub fn new(
        signature: (usize, &'a Ident),
        name: &'a str,
        doc: &'a str,
        outputs: &'a [NodeId],
        shape: Shape,
    ) -> Function<'a> {
        Function {
            name,
            doc,
            joints: signature.0,
            params: signature.1,
            outputs,
            shape,
        }
    }
}

/// An unsuffixed integer literal (an array length, an index).
pub(crate) fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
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
/// cosines are bound, so the rest of the body is written once for both.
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

/// The statements that bind the angles' sines and cosines (the joints' from `sc` for an
/// `_sc` variant), packed into one `sin_cos_lanes` call, before anything else.
fn prologue(dag: &Dag, order: &[NodeId], sc_given: bool) -> (TokenStream, Bound) {
    let mut body = Body::new(dag, Target::Scalar, order, Bound::default());
    let mut angles: Vec<NodeId> = Vec::new();
    for &n in order {
        if let Op::Sin(x) | Op::Cos(x) = dag.op(n) {
            if matches!(dag.op(*x), Op::Joint(..) | Op::Param(_)) && !angles.contains(x) {
                angles.push(*x);
            }
        }
    }
    if sc_given {
        // joint angles: sine and cosine given
        angles.retain(|&x| {
            let Op::Joint(i, sym) = dag.op(x) else {
                return true;
            };
            body.bind_joint(x, *i, sym.name());
            let names = body.sin_cos_names(x, sym.name());
            body.sin_cos_given(*i, &names);
            false
        });
    }
    if !angles.is_empty() {
        let (mut args, mut sines, mut cosines) = (Vec::new(), Vec::new(), Vec::new());
        for &x in &angles {
            let (Op::Joint(_, sym) | Op::Param(sym)) = dag.op(x) else {
                continue;
            };
            args.extend(body.bind_input(x));
            let [s, c] = body.sin_cos_names(x, sym.name());
            sines.push(s);
            cosines.push(c);
        }
        let code = &mut body.code;
        let list = |code: &mut code::Code, names: &[Ident]| {
            code.open(Delimiter::Bracket);
            for (k, name) in names.iter().enumerate() {
                if k > 0 {
                    code.comma();
                }
                code.ident(name);
            }
            code.close();
        };
        code.word("let").open(Delimiter::Parenthesis);
        list(code, &sines);
        code.comma();
        list(code, &cosines);
        code.close().assign().path("::dh_runtime::sin_cos_lanes");
        code.open(Delimiter::Parenthesis);
        list(code, &args);
        code.close().punct(';');
    }
    body.finish()
}

/// The rest of the body, after the prologue bound `bound`: one statement per node, then the
/// value returned.
fn statements(dag: &Dag, order: &[NodeId], f: &Function, bound: Bound) -> TokenStream {
    let mut body = Body::new(dag, Target::Scalar, order, bound);
    if order.len() <= LARGE_BODY {
        for &n in order {
            body.statement(n);
        }
    } else {
        for chunk in order.chunks(BLOCK) {
            body.block(chunk);
        }
    }
    let outs = f.outputs;
    let matrix4 = |body: &mut Body, outs: &[NodeId]| {
        body.code.path("::dh_runtime::nalgebra::Matrix4::new");
        body.code.open(Delimiter::Parenthesis);
        body.list(outs);
        body.code.close();
    };
    match &f.shape {
        Shape::Matrix4 => matrix4(&mut body, outs),
        Shape::Matrix4Array(_) => {
            body.code.open(Delimiter::Bracket);
            for (k, chunk) in outs.chunks(16).enumerate() {
                if k > 0 {
                    body.code.comma();
                }
                matrix4(&mut body, chunk);
            }
            body.code.close();
        }
        Shape::Matrix(r, c) => {
            let code = &mut body.code;
            code.path("::dh_runtime::nalgebra::SMatrix");
            code.punct(':')
                .punct(':')
                .punct('<')
                .word("f64")
                .comma()
                .index(*r);
            code.comma().index(*c).punct('>').path("::from_row_slice");
            code.open(Delimiter::Parenthesis).punct('&');
            body.array(outs);
            body.code.close();
        }
        Shape::Array(_) => body.array(outs),
        Shape::Points(_) => {
            body.code.open(Delimiter::Bracket);
            for (k, point) in outs.chunks(3).enumerate() {
                if k > 0 {
                    body.code.comma();
                }
                body.array(point);
            }
            body.code.close();
        }
    }
    body.finish().0
}

/// The most statements a body writes one after another; a longer one is written in blocks
/// of [`BLOCK`] (the compiler nests a scope per `let`, and overflows its stack on a body of a
/// few thousand).
const LARGE_BODY: usize = 2000;

/// The statements of one block of a large body.
const BLOCK: usize = 256;

/// The function in each variant. The statements after the prologue are the same in every
/// variant (the prologues bind the same names), so they are written once.
fn print_functions<const N: usize>(
    dag: &Dag,
    f: &Function,
    variants: [Variant; N],
) -> [TokenStream; N] {
    let order = dag.schedule(f.outputs);
    let ops = dag.ops(f.outputs);
    let mut bound = None;
    let prologues = variants.map(|v| {
        let (tokens, b) = prologue(dag, &order, matches!(v, Variant::Sc(_)));
        debug_assert!(bound.as_ref().is_none_or(|first| *first == b));
        bound.get_or_insert(b);
        tokens
    });
    let mut rest = Some(statements(dag, &order, f, bound.unwrap_or_default()));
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

/// The return type of a function of `shape`.
fn return_type(shape: &Shape) -> TokenStream {
    match shape {
        Shape::Matrix4 => quote!(::dh_runtime::nalgebra::Matrix4<f64>),
        Shape::Matrix4Array(k) => {
            let k = lit(*k);
            quote!([::dh_runtime::nalgebra::Matrix4<f64>; #k])
        }
        Shape::Matrix(r, c) => {
            let (r, c) = (lit(*r), lit(*c));
            quote!(::dh_runtime::nalgebra::SMatrix<f64, #r, #c>)
        }
        Shape::Array(k) => {
            let k = lit(*k);
            quote!([f64; #k])
        }
        Shape::Points(k) => {
            let k = lit(*k);
            quote!([[f64; 3]; #k])
        }
    }
}

/// The function's signature, docs and attributes around its body.
fn signature(f: &Function, variant: Variant, ops: usize, block: Group) -> TokenStream {
    let joints = lit(f.joints);
    let params = f.params;
    let ret = return_type(&f.shape);
    if let Variant::Sc(sc_len) = variant {
        let sc_len = lit(sc_len.unwrap_or(f.joints));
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
    let order = dag.schedule(f.outputs);
    let mut body = Body::new(dag, Target::Lanes, &order, Bound::default());
    for &n in &order {
        body.statement(n);
    }
    let first_rows: Vec<NodeId> = f.outputs.iter().take(12).copied().collect();
    body.array(&first_rows);
    let block = Group::new(Delimiter::Brace, body.finish().0);
    let joints = lit(f.joints);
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

/// Formats tokens of items as a Rust source file.
pub fn pretty(items: &TokenStream) -> String {
    match syn::parse2::<syn::File>(items.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(_) => items.to_string(),
    }
}
