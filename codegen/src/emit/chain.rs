//! Rust for a serial chain: the parameter struct, the transform, the frames, the Jacobian and
//! the determinant factors, each built step by step in a [`Dag`] and checked against the
//! derivation, plus the formulas as text and LaTeX constants.

use super::dag::{Dag, NodeId};
use super::items::{op_constants, ChainCode, ChainGraphs};
use super::program::Program;
use super::rust::{
    float_tokens, function, function_and_sc, function_lanes, ident, to_literals, Function, Shape,
};
use crate::cas::{canonical, CasError, Matrix, Poly};
use crate::kinematics::Convention;
use crate::model::{formula, Row, SerialChain};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// A 3x4 affine transform as nodes (the last row is `[0, 0, 0, 1]`).
type Affine = [NodeId; 12];

fn affine(dag: &mut Dag, m: &Matrix) -> Result<Affine, CasError> {
    let mut out = [0; 12];
    for (k, slot) in out.iter_mut().enumerate() {
        *slot = dag.poly(m.get(k / 4, k % 4))?;
    }
    Ok(out)
}

fn affine_mul(dag: &mut Dag, a: &Affine, b: &Affine) -> Affine {
    let mut out = [0; 12];
    for r in 0..3 {
        for c in 0..4 {
            let mut pairs: Vec<(NodeId, NodeId)> =
                (0..3).map(|i| (a[r * 4 + i], b[i * 4 + c])).collect();
            if c == 3 {
                let one = dag.constant(1);
                pairs.push((a[r * 4 + 3], one));
            }
            out[r * 4 + c] = dag.dot(&pairs);
        }
    }
    out
}

/// One D-H row: the rotation by product, the origin moved along the axes it translates on
/// (distal: `b` along the old z, `a` along the new x; proximal: `a` along the old x, `b` along
/// the new z), which reuses the rotation instead of multiplying out the local translation.
fn dh_step(
    dag: &mut Dag,
    prev: &Affine,
    local: &Affine,
    a: NodeId,
    b: NodeId,
    convention: Convention,
) -> Affine {
    let mut out = [0; 12];
    for r in 0..3 {
        for c in 0..3 {
            let pairs: Vec<(NodeId, NodeId)> = (0..3)
                .map(|i| (prev[r * 4 + i], local[i * 4 + c]))
                .collect();
            out[r * 4 + c] = dag.dot(&pairs);
        }
    }
    let (b_axis, a_axis) = match convention {
        Convention::Distal => (column(prev, 2), column(&out, 0)),
        Convention::Proximal => (column(&out, 2), column(prev, 0)),
    };
    let one = dag.constant(1);
    for r in 0..3 {
        out[r * 4 + 3] = dag.dot(&[(prev[r * 4 + 3], one), (b, b_axis[r]), (a, a_axis[r])]);
    }
    out
}

fn column(m: &Affine, c: usize) -> [NodeId; 3] {
    [m[c], m[4 + c], m[8 + c]]
}

fn cross(dag: &mut Dag, a: [NodeId; 3], b: [NodeId; 3]) -> [NodeId; 3] {
    let mut out = [0; 3];
    for (k, slot) in out.iter_mut().enumerate() {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let x = dag.mul(a[i], b[j]);
        let y = dag.mul(a[j], b[i]);
        *slot = dag.sub(x, y);
    }
    out
}

pub(super) fn check(
    dag: &Dag,
    nodes: &[NodeId],
    want: &[Poly],
    what: &str,
) -> Result<(), CasError> {
    for (k, (&n, w)) in nodes.iter().zip(want).enumerate() {
        if dag.value(n) != w {
            return Err(CasError::Unsupported(format!(
                "emitted {what} entry {k} is {} but the derivation gives {}",
                dag.value(n).to_expr(),
                w.to_expr()
            )));
        }
    }
    Ok(())
}

/// Frames before and after each D-H row, the end transform and the tool point, in `dag`.
pub(super) struct Built {
    /// `(before, after, row)` for each D-H row.
    rows: Vec<(Affine, Affine, [crate::cas::Expr; 4])>,
    /// The running transform after each element (row or fixed transform).
    after_element: Vec<Affine>,
    end: Affine,
    point: [NodeId; 3],
}

pub(super) fn build(dag: &mut Dag, chain: &SerialChain) -> Result<Built, CasError> {
    build_upto(dag, chain, usize::MAX)
}

/// A declared fixed transform (base or tool) as nodes, the identity when absent.
fn fixed_affine(dag: &mut Dag, m: &Option<Vec<crate::cas::Expr>>) -> Result<Affine, CasError> {
    match m {
        Some(e) => affine(dag, &Matrix::from_exprs(4, 4, e)?),
        None => affine(dag, &Matrix::identity(4)),
    }
}

/// [`build`] over the first `upto` elements of the table only (then `end` is that prefix).
fn build_upto(dag: &mut Dag, chain: &SerialChain, upto: usize) -> Result<Built, CasError> {
    let mut prefix = Prefix::start(dag, chain)?;
    while prefix.rows_done < upto.min(table_rows(chain)) {
        prefix.push_row(dag, chain)?;
    }
    prefix.finish(dag, chain)
}

/// The rows of the table, each with its transform.
fn table_rows(chain: &SerialChain) -> usize {
    chain.decl.rows.len().min(chain.rows.len())
}

/// The frames of the first rows of the table, to be continued row by row: the graph after
/// `k` rows is the same whether it was built for `k` or on the way to more, so each prefix is
/// built once ([`Prefixes`]) and every graph that needs it continues a copy.
#[derive(Clone)]
struct Prefix {
    rows_done: usize,
    /// The running transform.
    t: Affine,
    rows: Vec<(Affine, Affine, [crate::cas::Expr; 4])>,
    after_element: Vec<Affine>,
}

impl Prefix {
    fn start(dag: &mut Dag, chain: &SerialChain) -> Result<Prefix, CasError> {
        Ok(Prefix {
            rows_done: 0,
            t: fixed_affine(dag, &chain.decl.base)?,
            rows: Vec::new(),
            after_element: Vec::new(),
        })
    }

    /// The next row of the table.
    fn push_row(&mut self, dag: &mut Dag, chain: &SerialChain) -> Result<(), CasError> {
        let decl = &chain.decl;
        let (row, m) = (&decl.rows[self.rows_done], &chain.rows[self.rows_done]);
        match row {
            Row::Dh(r) => {
                let [b, _, a, _] = &r.value;
                let local = affine(dag, m)?;
                let (a, b) = (dag.poly(&canonical(a)?)?, dag.poly(&canonical(b)?)?);
                let next = dh_step(dag, &self.t, &local, a, b, decl.convention);
                self.rows.push((self.t, next, r.value.clone()));
                self.t = next;
            }
            Row::Fixed(_) => {
                let local = affine(dag, m)?;
                self.t = affine_mul(dag, &self.t, &local);
            }
        }
        self.after_element.push(self.t);
        self.rows_done += 1;
        Ok(())
    }

    /// The tool and its point after the rows so far.
    fn finish(self, dag: &mut Dag, chain: &SerialChain) -> Result<Built, CasError> {
        let decl = &chain.decl;
        let tool = fixed_affine(dag, &decl.tool)?;
        let end = affine_mul(dag, &self.t, &tool);
        let point = match &decl.tool_point {
            None => column(&end, 3),
            Some(p) => {
                let mut local = [0; 3];
                for k in 0..3 {
                    local[k] = dag.poly(&canonical(&p[k])?)?;
                }
                let mut out = [0; 3];
                for (r, slot) in out.iter_mut().enumerate() {
                    let one = dag.constant(1);
                    let pairs = [
                        (end[r * 4], local[0]),
                        (end[r * 4 + 1], local[1]),
                        (end[r * 4 + 2], local[2]),
                        (end[r * 4 + 3], one),
                    ];
                    *slot = dag.dot(&pairs);
                }
                out
            }
        };
        Ok(Built {
            rows: self.rows,
            after_element: self.after_element,
            end,
            point,
        })
    }
}

/// The graph after each number of rows of the table, each prefix built once: the transform's
/// splits, the frames, the named frames and the Jacobian each continue a copy.
struct Prefixes(Vec<(Dag, Prefix)>);

impl Prefixes {
    fn new(chain: &SerialChain) -> Result<Prefixes, CasError> {
        let mut dag = Dag::new(&chain.joints);
        let mut prefix = Prefix::start(&mut dag, chain)?;
        let mut out = Vec::new();
        while prefix.rows_done < table_rows(chain) {
            out.push((dag.clone(), prefix.clone()));
            prefix.push_row(&mut dag, chain)?;
        }
        out.push((dag, prefix));
        Ok(Prefixes(out))
    }

    /// The graph and frames [`build_upto`] makes in a new graph.
    fn built_upto(&self, chain: &SerialChain, upto: usize) -> Result<(Dag, Built), CasError> {
        let (dag, prefix) = &self.0[upto.min(self.0.len() - 1)];
        let mut dag = dag.clone();
        let built = prefix.clone().finish(&mut dag, chain)?;
        Ok((dag, built))
    }
}

/// The local transform of every element of the table, tool included, as nodes.
fn locals(dag: &mut Dag, chain: &SerialChain) -> Result<Vec<Affine>, CasError> {
    let decl = &chain.decl;
    let mut out = Vec::new();
    for m in &chain.rows {
        out.push(affine(dag, m)?);
    }
    if let Some(tool) = &decl.tool {
        out.push(affine(dag, &Matrix::from_exprs(4, 4, tool)?)?);
    }
    Ok(out)
}

/// The end transform as `prefix * suffix`: elements `0..k` multiplied left to right (origins
/// moved along the frame axes), the rest right to left. Every split `k` is tried; the one
/// with the shortest critical path wins among those within 10% of the fewest operations.
fn fastest_transform(
    chain: &SerialChain,
    prefixes: &Prefixes,
) -> Result<(Dag, Vec<NodeId>), CasError> {
    let elements = chain.decl.rows.len() + usize::from(chain.decl.tool.is_some());
    let mut candidates = Vec::new();
    for k in (0..=elements).rev() {
        let (mut dag, built) = prefixes.built_upto(chain, k)?;
        let out = if k == elements {
            with_last_row(&mut dag, &built.end)
        } else {
            let local = locals(&mut dag, chain)?;
            let mut suffix = local[elements - 1];
            for m in local[k..elements - 1].iter().rev() {
                suffix = affine_mul(&mut dag, m, &suffix);
            }
            let prefix = match k {
                0 => fixed_affine(&mut dag, &chain.decl.base)?,
                _ => built.after_element[k - 1],
            };
            let end = affine_mul(&mut dag, &prefix, &suffix);
            with_last_row(&mut dag, &end)
        };
        candidates.push((dag.ops(&out), dag.depth(&out), dag, out));
    }
    let fewest = candidates.iter().map(|c| c.0).min().unwrap_or(0);
    candidates
        .into_iter()
        .filter(|c| c.0 * 10 <= fewest * 11)
        .min_by_key(|c| (c.1, c.0))
        .map(|(_, _, dag, out)| (dag, out))
        .ok_or_else(|| CasError::Unsupported("a chain without elements".into()))
}

fn with_last_row(dag: &mut Dag, m: &Affine) -> Vec<NodeId> {
    let (zero, one) = (dag.constant(0), dag.constant(1));
    let mut v = m.to_vec();
    v.extend([zero, zero, zero, one]);
    v
}

/// The Jacobian column contributions of each cell: twists about or along the frame axes.
pub(super) fn jacobian_nodes(
    dag: &mut Dag,
    chain: &SerialChain,
    built: &Built,
) -> Result<Vec<NodeId>, CasError> {
    let n = chain.joints.len();
    let mut cols: Vec<[NodeId; 6]> = Vec::with_capacity(n);
    for q in &chain.joints {
        let zero = dag.constant(0);
        let mut w = [zero; 3];
        let mut v = [zero; 3];
        for (before, after, cells) in &built.rows {
            for (slot, cell) in cells.iter().enumerate() {
                let k = canonical(cell)?.diff(q)?;
                if k.is_zero() {
                    continue;
                }
                let k = dag.poly(&k)?;
                // slot: 0 = b, 1 = theta, 2 = a, 3 = alpha
                let (frame, axis, rotational) = match (chain.convention, slot) {
                    (Convention::Distal, 0) => (before, 2, false),
                    (Convention::Distal, 1) => (before, 2, true),
                    (Convention::Distal, 2) => (after, 0, false),
                    (Convention::Distal, _) => (after, 0, true),
                    (Convention::Proximal, 0) => (after, 2, false),
                    (Convention::Proximal, 1) => (after, 2, true),
                    (Convention::Proximal, 2) => (before, 0, false),
                    (Convention::Proximal, _) => (before, 0, true),
                };
                let u = column(frame, axis);
                let o = column(frame, 3);
                let dir = if rotational {
                    let mut r = [0; 3];
                    for i in 0..3 {
                        r[i] = dag.sub(built.point[i], o[i]);
                    }
                    for i in 0..3 {
                        let ki = dag.mul(k, u[i]);
                        w[i] = dag.add(w[i], ki);
                    }
                    cross(dag, u, r)
                } else {
                    u
                };
                for i in 0..3 {
                    let ki = dag.mul(k, dir[i]);
                    v[i] = dag.add(v[i], ki);
                }
            }
        }
        cols.push([w[0], w[1], w[2], v[0], v[1], v[2]]);
    }
    let mut out = Vec::with_capacity(6 * n);
    for r in 0..6 {
        for c in cols.iter() {
            out.push(c[r]);
        }
    }
    Ok(out)
}

fn str_array(items: &[String]) -> TokenStream {
    let items = to_literals(items);
    quote!([#(#items),*])
}

/// The functions emitted so far and their operation counts.
#[derive(Default)]
struct Items {
    fns: Vec<TokenStream>,
    ops: Vec<(String, usize)>,
    transform_lanes: TokenStream,
    /// The chain's parameter names, which the programs read by position.
    parameters: Vec<String>,
    programs: Vec<Program>,
}

impl Items {
    /// No item yet, for `chain`'s functions (whose programs read its parameters).
    fn for_chain(chain: &SerialChain) -> Items {
        Items {
            parameters: chain
                .parameters
                .iter()
                .map(|p| p.symbol.name().to_string())
                .collect(),
            ..Items::default()
        }
    }

    /// Checks `nodes` against the derivation `want`, counts their operations and prints the
    /// function (with its `_sc` variant when `sc`).
    fn checked(
        &mut self,
        dag: &Dag,
        nodes: &[NodeId],
        want: &[Poly],
        what: &str,
        f: Function,
        sc: bool,
    ) -> Result<(), CasError> {
        check(dag, nodes, want, what)?;
        self.ops.push((f.name.to_string(), dag.ops(nodes)));
        self.programs
            .push(Program::compile(f.name, dag, nodes, &self.parameters)?);
        if sc {
            self.fns.extend(function_and_sc(dag, &f));
        } else {
            self.fns.push(function(dag, &f));
        }
        Ok(())
    }
}

/// `transform`: the association with the shortest critical path among those within 10% of
/// the fewest operations.
fn transform_items(
    chain: &SerialChain,
    prefixes: &Prefixes,
    params: &Ident,
    items: &mut Items,
) -> Result<(), CasError> {
    let (dag, t) = fastest_transform(chain, prefixes)?;
    let f = Function::new(
        (chain.joints.len(), params),
        "transform",
        "The end transform `base * A1 * ... * An * tool` from the joints.",
        &t,
        Shape::Matrix4,
    );
    items.transform_lanes = function_lanes(&dag, &f);
    items.checked(&dag, &t, chain.transform.entries(), "transform", f, true)
}

/// `frames`, and for each named frame its transform and the transform from it to the end.
fn frame_items(
    chain: &SerialChain,
    prefixes: &Prefixes,
    params: &Ident,
    items: &mut Items,
) -> Result<(), CasError> {
    let n = chain.joints.len();
    let (mut dag, built) = prefixes.built_upto(chain, usize::MAX)?;
    let mut frames = Vec::new();
    for (_, after, _) in &built.rows {
        frames.extend(with_last_row(&mut dag, after));
    }
    let want: Vec<Poly> = chain
        .frames
        .iter()
        .flat_map(|m| m.entries().to_vec())
        .collect();
    let f = Function::new(
        (n, params),
        "frames",
        "The transform of every D-H frame in the base frame, `base * A1 * ... * Ai`, from \
              the joints `q`.",
        &frames,
        Shape::Matrix4Array(chain.frames.len()),
    );
    items.checked(&dag, &frames, &want, "frames", f, false)?;
    for (frame, k) in &chain.decl.frames {
        named_frame_items(chain, prefixes, params, &frame.value, *k, items)?;
    }
    Ok(())
}

/// `frame_NAME` (the named frame after the first `k` elements) and `frame_NAME_to_end`.
fn named_frame_items(
    chain: &SerialChain,
    prefixes: &Prefixes,
    params: &Ident,
    frame: &str,
    k: usize,
    items: &mut Items,
) -> Result<(), CasError> {
    let n = chain.joints.len();
    let lower = frame.to_lowercase();
    let (mut dag, built) = prefixes.built_upto(chain, k)?;
    let m = match k {
        0 => fixed_affine(&mut dag, &chain.decl.base)?,
        _ => built.after_element[k - 1],
    };
    let nodes = with_last_row(&mut dag, &m);
    let want = crate::model::frame_transform(chain, k)?;
    // the joints of the rows before the frame, which its transform reads
    let before = chain.decl.rows[..k]
        .iter()
        .filter_map(|r| match r {
            Row::Dh(r) => Some(r),
            Row::Fixed(_) => None,
        })
        .flat_map(|r| r.value.iter().cloned())
        .collect::<Vec<_>>();
    let count = chain
        .joints
        .iter()
        .rposition(|j| before.iter().any(|e| e.symbols().contains(j)))
        .map_or(0, |i| i + 1);
    let cname = format_ident!("FRAME_{}_JOINTS", frame.to_uppercase());
    let cdoc = format!("`frame_{lower}` reads the first this many joints only.");
    items
        .fns
        .push(quote!(#[doc = #cdoc] pub const #cname: usize = #count;));
    let fname = format!("frame_{lower}");
    let doc = format!(
        "The transform of frame `{frame}` (declared in the table) in the base frame, from the \
         joints `q`."
    );
    let f = Function::new((n, params), &fname, &doc, &nodes, Shape::Matrix4);
    items.checked(&dag, &nodes, want.entries(), frame, f, true)?;

    let mut dag = Dag::new(&chain.joints);
    let local = locals(&mut dag, chain)?;
    let mut m = affine(&mut dag, &Matrix::identity(4))?;
    for l in local[k..].iter().rev() {
        m = affine_mul(&mut dag, l, &m);
    }
    let nodes = with_last_row(&mut dag, &m);
    let want = crate::model::frame_to_end(chain, k)?;
    let fname = format!("frame_{lower}_to_end");
    let doc = format!(
        "The end transform seen from frame `{frame}`, from the joints `q`: `transform = \
         frame_{lower}() * frame_{lower}_to_end()`."
    );
    let f = Function::new((n, params), &fname, &doc, &nodes, Shape::Matrix4);
    items.checked(&dag, &nodes, want.entries(), frame, f, true)
}

/// `jacobian`: the twist of the tool point, column by column.
fn jacobian_items(
    chain: &SerialChain,
    prefixes: &Prefixes,
    params: &Ident,
    items: &mut Items,
) -> Result<(Dag, Vec<NodeId>), CasError> {
    let n = chain.joints.len();
    let (mut dag, built) = prefixes.built_upto(chain, usize::MAX)?;
    let j = jacobian_nodes(&mut dag, chain, &built)?;
    let f = Function::new(
        (n, params),
        "jacobian",
        "The geometric Jacobian `[omega; v]` of the tool point in the base frame, from \
              the joints `q` (columns in the order of `JOINTS`).",
        &j,
        Shape::Matrix(6, n),
    );
    items.checked(&dag, &j, chain.jacobian.entries(), "Jacobian", f, false)?;
    Ok((dag, j))
}

/// `det_factors` and the constants of a square Jacobian's determinant (none otherwise).
fn det_items(
    chain: &SerialChain,
    params: &Ident,
    items: &mut Items,
) -> Result<TokenStream, CasError> {
    let Some(f) = &chain.det_factors else {
        return Ok(TokenStream::new());
    };
    let (dag, nodes) = Dag::of_polys(&chain.joints, f.factors.iter().map(|(p, _)| p))?;
    let want: Vec<Poly> = f.factors.iter().map(|(p, _)| p.clone()).collect();
    let func = Function::new(
        (chain.joints.len(), params),
        "det_factors",
        "The value of each factor of `det(J)`, from the joints `q` (see \
              `DET_FACTORS_TEXT`); `det(J) = DET_UNIT * product(factor^multiplicity)`.",
        &nodes,
        Shape::Array(nodes.len()),
    );
    items.checked(&dag, &nodes, &want, "det_factors", func, false)?;
    let texts: Vec<String> = f
        .factors
        .iter()
        .map(|(p, _)| formula("f", p).map(|x| x.text))
        .collect::<Result<_, _>>()?;
    let latex: Vec<String> = f
        .factors
        .iter()
        .map(|(p, _)| formula("f", p).map(|x| x.latex))
        .collect::<Result<_, _>>()?;
    let mult: Vec<u32> = f.factors.iter().map(|(_, e)| *e).collect();
    let k = Literal::usize_unsuffixed(mult.len());
    let unit = float_tokens(crate::cas::number::to_f64(&f.unit));
    let (ta, la) = (str_array(&texts), str_array(&latex));
    let rows: Vec<&str> = chain
        .det_rows
        .iter()
        .map(|&r| crate::model::DET_ROW_NAMES[r])
        .collect();
    let rn = Literal::usize_unsuffixed(rows.len());
    let involves: Vec<String> = f.factors.iter().map(|(p, _)| involved(p)).collect();
    let involves = str_array(&involves);
    let proved = f.proved;
    let rows = to_literals(&rows);
    Ok(quote! {
        /// What each factor depends on, so what its vanishing constrains: the joints and the
        /// parameters in it.
        pub const DET_FACTORS_INVOLVE: [&'static str; #k] = #involves;
        /// Whether every factor is proved irreducible in the ring of trigonometric polynomials
        /// (`false`: past the factoring budget, some factor may split further).
        pub const DET_FACTORS_PROVED: bool = #proved;
        /// The rows of the Jacobian `det(J)` is taken over (for a chain of fewer than six
        /// joints, its task's, or those that do not vanish identically; `wx_end`, `wy_end`:
        /// the end frame's angular velocity about its own axes, a direction task's).
        pub const DET_ROWS: [&'static str; #rn] = [#(#rows),*];
        /// The constant factor of `det(J)`.
        pub const DET_UNIT: f64 = #unit;
        /// The factors of `det(J)` in the article's notation.
        pub const DET_FACTORS_TEXT: [&'static str; #k] = #ta;
        /// The factors of `det(J)` in LaTeX.
        pub const DET_FACTORS_LATEX: [&'static str; #k] = #la;
        /// The multiplicity of each factor.
        pub const DET_MULTIPLICITIES: [u32; #k] = [#(#mult),*];
    })
}

/// `joints q2, q3; parameters a2, d4`: the symbols of a factor by kind.
pub(crate) fn involved(p: &Poly) -> String {
    let symbols = p.to_expr().symbols();
    let names = |joint: bool| -> Vec<String> {
        let mut v: Vec<String> = symbols
            .iter()
            .filter(|s| s.is_joint() == joint)
            .map(|s| s.name().to_string())
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let (joints, params) = (names(true), names(false));
    let mut parts = Vec::new();
    if !joints.is_empty() {
        parts.push(format!("joints {}", joints.join(", ")));
    }
    if !params.is_empty() {
        parts.push(format!("parameters {}", params.join(", ")));
    }
    parts.join("; ")
}

/// Emits the items for `chain`: `<Name>Params`, `<Name>` with its functions and constants.
pub fn emit_chain(chain: &SerialChain) -> Result<ChainCode, CasError> {
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let mut items = Items::for_chain(chain);
    let prefixes = Prefixes::new(chain)?;
    transform_items(chain, &prefixes, &params, &mut items)?;
    frame_items(chain, &prefixes, &params, &mut items)?;
    let jacobian = jacobian_items(chain, &prefixes, &params, &mut items)?;
    // a closed-loop mechanism's `J_s` takes rows of it; a serial chain's is done with
    let jacobian = (!chain.decl.legs.is_empty()).then_some(jacobian);
    drop(prefixes); // the copies of the graphs end here, before the formulas
    let det_consts = det_items(chain, &params, &mut items)?;
    let Items {
        fns,
        ops,
        transform_lanes,
        programs,
        ..
    } = items;

    let formulas = chain.formulas()?;
    let pick = |prefix: &str, latex: bool| -> Vec<String> {
        formulas
            .iter()
            .filter(|f| f.name.starts_with(prefix))
            .map(|f| {
                if latex {
                    f.latex.clone()
                } else {
                    f.text.clone()
                }
            })
            .collect()
    };
    let (tt, tl) = (str_array(&pick("T", false)), str_array(&pick("T", true)));
    let (jt, jl) = (str_array(&pick("J", false)), str_array(&pick("J", true)));
    let jn = Literal::usize_unsuffixed(6 * n);
    let joint_names: Vec<String> = chain.joints.iter().map(|s| s.name().to_string()).collect();
    let param_names: Vec<String> = chain
        .parameters
        .iter()
        .map(|p| p.symbol.name().to_string())
        .collect();
    let fields: Vec<_> = param_names.iter().map(|p| ident(p)).collect();
    let field_docs: Vec<String> = chain
        .parameters
        .iter()
        .map(|p| match p.default {
            Some(v) => format!("`{}` (declared default {v}).", p.symbol.name()),
            None => format!("`{}` (no declared default).", p.symbol.name()),
        })
        .collect();
    let nj = Literal::usize_unsuffixed(n);
    let revolute: Vec<bool> = chain
        .joints
        .iter()
        .map(|j| j.kind() == crate::cas::SymbolKind::Revolute)
        .collect();
    let np = Literal::usize_unsuffixed(param_names.len());
    let defaults: Option<Vec<f64>> = chain.parameters.iter().map(|p| p.default).collect();
    let default_impl = match defaults {
        Some(values) => {
            let values = values.iter().map(|&v| float_tokens(v));
            quote! {
                impl Default for #params {
                    /// The values given in the declaration.
                    fn default() -> Self {
                        #params { #(#fields: #values),* }
                    }
                }
            }
        }
        None => TokenStream::new(),
    };
    let op_consts = op_constants(&ops);
    let point_name = chain
        .decl
        .tool_point_name
        .clone()
        .unwrap_or_else(|| "origin".into());
    let struct_doc = format!(
        "The serial chain `{}` ({} joints), generated from its declaration.",
        chain.name, n
    );
    let params_doc = format!(
        "The design parameters of `{}`, supplied at run time.",
        chain.name
    );
    let det_fn = if chain.det_factors.is_some() {
        quote! {
            let f = Self::det_factors(q, p);
            let mut d = Self::DET_UNIT;
            let mut i = 0;
            while i < f.len() {
                d *= f[i].powi(Self::DET_MULTIPLICITIES[i] as i32);
                i += 1;
            }
            Some(d)
        }
    } else {
        quote!(None)
    };
    let chain_name = &chain.name;
    let origin = super::origins::origin_items(chain);
    let tokens = quote! {
        #[doc = #params_doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(non_snake_case)]
        pub struct #params {
            #(#[doc = #field_docs] pub #fields: f64,)*
        }
        #default_impl

        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct #name;

        impl #name {
            /// Whether each joint is revolute (else prismatic).
            pub const REVOLUTE: [bool; #nj] = [#(#revolute),*];
            /// Joint variables, in the order of the joint array `q`.
            pub const JOINTS: [&'static str; #nj] = [#(#joint_names),*];
            /// The point whose velocity the Jacobian gives (`origin` of the end frame when the
            /// declaration names none).
            pub const TOOL_POINT: &'static str = #point_name;
            /// Parameter names, as fields of the parameter struct.
            pub const PARAMETERS: [&'static str; #np] = [#(#param_names),*];
            /// Entries of the end transform (3x4, row-major) in the article's notation.
            pub const TRANSFORM_TEXT: [&'static str; 12] = #tt;
            /// Entries of the end transform in LaTeX.
            pub const TRANSFORM_LATEX: [&'static str; 12] = #tl;
            /// Entries of the Jacobian (row-major) in the article's notation.
            pub const JACOBIAN_TEXT: [&'static str; #jn] = #jt;
            /// Entries of the Jacobian in LaTeX.
            pub const JACOBIAN_LATEX: [&'static str; #jn] = #jl;
            #det_consts
            #origin
            #op_consts
            #(#fns)*

            /// Yoshikawa's manipulability of the tool point from the joints `q`:
            /// `sqrt(det(J J^T))` for six joints or more (`|det J|` for six), `sqrt(det(J^T
            /// J))` for fewer; branch-free, zero on the singular set. For a redundant arm it
            /// stands in for the factored determinant, which has one per 6x6 minor.
            #[inline]
            pub fn manipulability(q: &[f64; #nj], p: &#params) -> f64 {
                ::dh_runtime::manipulability(&Self::jacobian(q, p))
            }
        }

        impl ::dh_runtime::Chain<#nj> for #name {
            type Params = #params;
            const NAME: &'static str = #chain_name;
            const JOINTS: [&'static str; #nj] = #name::JOINTS;
            const REVOLUTE: [bool; #nj] = #name::REVOLUTE;
            const PARAMETERS: &'static [&'static str] = &#name::PARAMETERS;
            fn transform(q: &[f64; #nj], p: &#params) -> ::dh_runtime::nalgebra::Matrix4<f64> {
                #name::transform(q, p)
            }
            fn jacobian(q: &[f64; #nj], p: &#params) -> ::dh_runtime::nalgebra::SMatrix<f64, 6, #nj> {
                #name::jacobian(q, p)
            }
            #[allow(unused_variables)]
            fn jacobian_det(q: &[f64; #nj], p: &#params) -> Option<f64> {
                #det_fn
            }
        }
    };
    Ok(ChainCode {
        tokens,
        ops,
        reuse: ChainGraphs {
            transform_lanes,
            jacobian,
            programs,
        },
    })
}
