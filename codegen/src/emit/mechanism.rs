//! Rust for a closed-loop mechanism declared on a chain: `J_p`, the diagonal of `D`, and the
//! singularity factors with their types, next to the chain's own items (`jacobian` is `J_s`).

use super::dag::{Dag, NodeId};
use super::items::{op_constants, Emitted};
use super::program::Program;
use super::rust::{function, function_and_sc, lit, string_literal, to_literals, Function, Shape};
use crate::cas::{CasError, Expr, Func, Poly, Symbol, SymbolKind};
use crate::model::{formula, Mechanism};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// The forward steps' coefficient functions and their formulas.
struct StepItems {
    fns: Vec<TokenStream>,
    names: Vec<proc_macro2::Ident>,
    names_sc: Vec<proc_macro2::Ident>,
    text: Vec<String>,
    latex: Vec<String>,
}

/// The coefficient functions of `a cos x + b sin x + c = 0` of each forward step, over the
/// known values (joints, then leg lengths), with their formulas.
fn forward_step_items(
    m: &Mechanism,
    known: &[crate::cas::Symbol],
    params: &proc_macro2::Ident,
    ops: &mut Recorded,
) -> Result<StepItems, CasError> {
    let mut step_fns = Vec::new();
    let mut step_names = Vec::new();
    let mut step_names_sc = Vec::new();
    let mut step_text = Vec::new();
    let mut step_latex = Vec::new();
    for (k, step) in m.forward.iter().enumerate() {
        let (mut dag, mut nodes) = Dag::of_polys(known, step.coefficients.iter())?;
        for p in step.coefficients.iter().take(3) {
            let e = noise(p, known)?;
            nodes.push(dag.expr(&e)?);
        }
        let fname = format!("forward_step_{}", k + 1);
        ops.record(&fname, &dag, &nodes)?;
        let doc = format!(
            "`[a, b, c, na, nb, nc]` of `a cos {x} + b sin {x} + c = 0`, step {} of the forward \
             solution (`q` holds the values of `KNOWN`; only the actives and earlier unknowns \
             are read), with `na`, `nb`, `nc` the sizes their rounding is judged by: the sum of \
             their terms' sizes and of each angle's size times their derivative in it, so that \
             `a` and `b` within `16 eps` of them vanish (a singular configuration the inputs \
             round to, as `theta = pi/2` rounds `cos theta` to `6e-17`).",
            k + 1,
            x = step.unknown.name()
        );
        let f = Function::new((known.len(), params), &fname, &doc, &nodes, Shape::Array(6));
        step_fns.extend(function_and_sc(&dag, &f));
        step_names.push(format_ident!("{}", fname));
        step_names_sc.push(format_ident!("{}_sc", fname));
        for (c, p) in ["a", "b", "c"].iter().zip(&step.coefficients) {
            let f = formula("c", p)?;
            step_text.push(format!("{}: {c} = {}", step.unknown.name(), f.text));
            step_latex.push(format!("{}: {c} = {}", step.unknown.name(), f.latex));
        }
    }
    Ok(StepItems {
        fns: step_fns,
        names: step_names,
        names_sc: step_names_sc,
        text: step_text,
        latex: step_latex,
    })
}

/// The size the rounding of `p` (over the known values) is judged by: `sum |term|` plus, for
/// each angle `x` it involves, `|x| |dp/dx|`: an angle rounded by one unit in its last place
/// moves `p` by about `eps` times that, which at a zero of `cos x` (`x = pi/2` in `f64`) is
/// the whole of the value.
fn noise(p: &Poly, known: &[Symbol]) -> Result<Expr, CasError> {
    let abs = |e: Expr| Expr::call(Func::Abs, vec![e]);
    let mut sum = Vec::new();
    for (m, q) in p.terms() {
        let mut factors = vec![Expr::num(q.abs())];
        for &(a, e) in m.factors() {
            factors.push(abs(a.to_expr()).pow(i64::from(e)));
        }
        sum.push(Expr::mul_all(factors));
    }
    for x in known
        .iter()
        .filter(|x| x.kind() == SymbolKind::Revolute && p.involves(x))
    {
        let d = p.diff(x)?;
        if !d.is_zero() {
            sum.push(abs(Expr::sym(x)) * abs(d.to_expr()));
        }
    }
    Ok(Expr::add_all(sum))
}

/// `constraints` (over the known values) and `leg_squared` (over the joints) with its `_sc`
/// variant.
fn leg_items(
    m: &Mechanism,
    known: &[crate::cas::Symbol],
    params: &proc_macro2::Ident,
    ops: &mut Recorded,
) -> Result<(TokenStream, [TokenStream; 2]), CasError> {
    let chain = &m.chain;
    let n = chain.joints.len();
    // The leg constraints themselves, over the same known values.
    let (dag, nodes) = Dag::of_polys(known, m.legs.iter().map(|l| &l.constraint))?;
    ops.record("constraints", &dag, &nodes)?;
    let constraints_fn = function(
        &dag,
        &Function::new(
            (known.len(), params),
            "constraints",
            "The leg constraints `|leg|^2 - length^2` (zero on a consistent configuration), \
              with `q` the values of `KNOWN`.",
            &nodes,
            Shape::Array(nodes.len()),
        ),
    );
    // The squared leg lengths from the chain's joints alone (the inverse solution's last step).
    let (dag, nodes) = Dag::of_polys(&chain.joints, m.legs.iter().map(|l| &l.squared))?;
    ops.record("leg_squared", &dag, &nodes)?;
    let f = Function::new(
        (n, params),
        "leg_squared",
        "The squared length `|leg|^2` of every leg (in the order of `LEGS`) from the \
              chain's joints.",
        &nodes,
        Shape::Array(nodes.len()),
    );
    let leg_squared_fn = function_and_sc(&dag, &f);
    Ok((constraints_fn, leg_squared_fn))
}

/// `points`: every declared point in the base frame from the chain's joints (for drawing the
/// mechanism), with its `_sc` variant.
fn point_items(
    m: &Mechanism,
    params: &proc_macro2::Ident,
    ops: &mut Recorded,
) -> Result<[TokenStream; 2], CasError> {
    let (dag, nodes) = Dag::of_polys(
        &m.chain.joints,
        m.points.iter().flat_map(|p| p.position.iter()),
    )?;
    ops.record("points", &dag, &nodes)?;
    let f = Function::new(
        (m.chain.joints.len(), params),
        "points",
        "Every declared point (in the order of `POINTS`) in the base frame, from the \
              chain's joints: with the frames, what a picture of the mechanism needs.",
        &nodes,
        Shape::Points(m.points.len()),
    );
    Ok(function_and_sc(&dag, &f))
}

/// The determinants as factor lists: the singularity factors in both notations, the joints
/// each involves, their multiplicities in `det J_p` and `det J_s`, the constants and the types.
pub(super) fn determinant_items(
    joints: &[Symbol],
    [det_jp, det_js, det_d]: [&crate::cas::Factorization; 3],
    sing: &[crate::model::Singularity],
) -> Result<TokenStream, CasError> {
    let n = joints.len();
    let multiplicity = |f: &crate::cas::Factorization, x: &crate::cas::Poly| {
        f.factors
            .iter()
            .find(|(g, _)| g == x)
            .map_or(0u32, |(_, m)| *m)
    };
    let constant = |f: &crate::cas::Factorization| -> Result<f64, CasError> {
        let mut c = crate::cas::number::to_f64(&f.unit);
        for (g, m) in &f.factors {
            if !sing.iter().any(|s| &s.factor == g) {
                if !g.atoms().iter().all(|a| {
                    matches!(
                        *a.atom(),
                        crate::cas::Atom::Radical(_) | crate::cas::Atom::Pi
                    )
                }) {
                    return Err(CasError::Unsupported(format!(
                        "a determinant factor is neither constant nor listed: {}",
                        g.to_expr()
                    )));
                }
                c *= g.eval(&|_| None)?.powi(*m as i32);
            }
        }
        Ok(c)
    };
    let sing_joints: Vec<TokenStream> = sing
        .iter()
        .map(|s| {
            let row = joints.iter().map(|j| s.factor.involves(j));
            quote!([#(#row),*])
        })
        .collect();
    let mult_jp: Vec<u32> = sing
        .iter()
        .map(|s| multiplicity(det_jp, &s.factor))
        .collect();
    let mult_js: Vec<u32> = sing
        .iter()
        .map(|s| multiplicity(det_js, &s.factor))
        .collect();
    let (const_jp, const_js) = (constant(det_jp)?, constant(det_js)?);
    let texts: Vec<String> = sing
        .iter()
        .map(|s| formula("f", &s.factor).map(|f| f.text))
        .collect::<Result<_, _>>()?;
    let latex: Vec<String> = sing
        .iter()
        .map(|s| formula("f", &s.factor).map(|f| f.latex))
        .collect::<Result<_, _>>()?;
    // a determinant as its factored product, in both notations
    let product = |f: &crate::cas::Factorization, latex: bool| -> Result<String, CasError> {
        let mut parts = Vec::new();
        let unit = crate::cas::Poly::constant(f.unit.clone());
        if !unit.is_one() {
            let u = formula("u", &unit)?;
            parts.push(if latex { u.latex } else { u.text });
        }
        for (g, e) in &f.factors {
            let t = formula("f", g)?;
            let t = if latex { t.latex } else { t.text };
            let t = if g.len() > 1 { format!("({t})") } else { t };
            parts.push(match (*e, latex) {
                (1, _) => t,
                (e, false) => format!("{t}^{e}"),
                (e, true) => format!("{{{t}}}^{{{e}}}"),
            });
        }
        Ok(if parts.is_empty() {
            "1".into()
        } else {
            parts.join(" ")
        })
    };
    // an unfactored determinant (no factors, not proved) is said to be so
    let (djp_t, djp_l) = if det_jp.factors.is_empty() && !det_jp.proved {
        let note = "not factored: past its share of the budget; evaluated from J_p";
        (note.to_string(), format!("\\text{{{note}}}"))
    } else {
        (product(det_jp, false)?, product(det_jp, true)?)
    };
    let (djs_t, djs_l) = (product(det_js, false)?, product(det_js, true)?);
    let kinds: Vec<char> = sing.iter().map(|s| s.kind).collect();
    let k = Literal::usize_unsuffixed(sing.len());
    let involves: Vec<String> = sing
        .iter()
        .map(|s| super::chain::involved(&s.factor))
        .collect();
    let proved = det_jp.proved && det_js.proved && det_d.proved;
    let involves = to_literals(&involves);
    let djp_t = string_literal(&djp_t);
    let djp_l = string_literal(&djp_l);
    let djs_t = string_literal(&djs_t);
    let djs_l = string_literal(&djs_l);
    let latex = to_literals(&latex);
    let texts = to_literals(&texts);
    Ok(quote! {
        /// What each singularity factor depends on, so what its vanishing constrains: the
        /// joints and the parameters in it.
        pub const SINGULARITY_INVOLVE: [&'static str; #k] = [#(#involves),*];
        /// Whether every factor of `det J_p`, `det J_s` and `det D` is proved irreducible in
        /// the ring of trigonometric polynomials (`false`: past the factoring budget, a factor
        /// may split further).
        pub const SINGULARITY_PROVED: bool = #proved;
        /// `det J_p`, factored, in the article's notation.
        pub const DET_JP_TEXT: &'static str = #djp_t;
        /// `det J_p`, factored, in LaTeX.
        pub const DET_JP_LATEX: &'static str = #djp_l;
        /// `det J_s`, factored, in the article's notation.
        pub const DET_JS_TEXT: &'static str = #djs_t;
        /// `det J_s`, factored, in LaTeX.
        pub const DET_JS_LATEX: &'static str = #djs_l;
        /// The singularity factors in LaTeX.
        pub const SINGULARITY_LATEX: [&'static str; #k] = [#(#latex),*];
        /// The singularity factors in the article's notation.
        pub const SINGULARITY_TEXT: [&'static str; #k] = [#(#texts),*];
        /// Whether each singularity factor involves each joint.
        pub const SINGULARITY_JOINTS: [[bool; #n]; #k] = [#(#sing_joints),*];
        /// The multiplicity of each singularity factor in `det J_p`.
        pub const DET_JP_MULTIPLICITIES: [u32; #k] = [#(#mult_jp),*];
        /// The multiplicity of each singularity factor in `det J_s`.
        pub const DET_JS_MULTIPLICITIES: [u32; #k] = [#(#mult_js),*];
        /// `det J_p = DET_JP_CONSTANT * prod(factor^multiplicity)`.
        pub const DET_JP_CONSTANT: f64 = #const_jp;
        /// `det J_s = DET_JS_CONSTANT * prod(factor^multiplicity)`.
        pub const DET_JS_CONSTANT: f64 = #const_js;
        /// `A` (gain, `det J_p`), `B` (loss, `det J_s` or `det D`), `C` (both).
        pub const SINGULARITY_TYPES: [char; #k] = [#(#kinds),*];
    })
}

/// The operation count and the program of each function written.
struct Recorded {
    ops: Vec<(String, usize)>,
    programs: Vec<Program>,
    /// The chain's parameter names, which the programs read by position.
    parameters: Vec<String>,
}

impl Recorded {
    fn record(&mut self, name: &str, dag: &Dag, nodes: &[NodeId]) -> Result<(), CasError> {
        self.ops.push((name.to_string(), dag.ops(nodes)));
        self.programs
            .push(Program::compile(name, dag, nodes, &self.parameters)?);
        Ok(())
    }
}

/// The extra items for a mechanism, their operation counts and their programs (`jp`,
/// `singularity_factors`, `constraints`, `leg_squared`, `points`, the forward steps).
pub fn emit_mechanism(m: &Mechanism) -> Result<Emitted<Vec<Program>>, CasError> {
    let chain = &m.chain;
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let mut ops = Recorded {
        ops: Vec::new(),
        programs: Vec::new(),
        parameters: chain
            .parameters
            .iter()
            .map(|p| p.symbol.name().to_string())
            .collect(),
    };

    let (jp_fn, sing_fn, sing) = jp_and_singularity_fns(m, &params, &mut ops)?;
    let mut known: Vec<crate::cas::Symbol> = chain.joints.clone();
    known.extend(m.legs.iter().map(|l| l.length.clone()));
    let kn = Literal::usize_unsuffixed(known.len());
    let steps = forward_step_items(m, &known, &params, &mut ops)?;
    let (step_fns, step_names, step_names_sc) = (&steps.fns, &steps.names, &steps.names_sc);
    let (step_text, step_latex) = (&steps.text, &steps.latex);
    let (constraints_fn, leg_squared_fn) = leg_items(m, &known, &params, &mut ops)?;
    let points_fn = point_items(m, &params, &mut ops)?;
    let point_names: Vec<&str> = m.points.iter().map(|p| p.name.as_str()).collect();
    let point_frames: Vec<&str> = m.points.iter().map(|p| p.frame.as_str()).collect();
    let pn = Literal::usize_unsuffixed(point_names.len());
    let tables = IndexTables::new(m, &known);
    let IndexTables {
        leg_ends,
        leg_joints,
        known_names,
        unknown_index,
        active_index,
        reads,
    } = &tables;
    let stn = Literal::usize_unsuffixed(step_text.len());

    let det_consts = determinant_items(&chain.joints, [&m.det_jp, &m.det_js, &m.det_d], &sing)?;
    let texts = FormulaTexts::new(m)?;
    let FormulaTexts {
        jp_text,
        jp_latex,
        active,
        legs,
        constraints,
        is_leg,
    } = &texts;
    let (jn, an, ln) = (lit(jp_text.len()), lit(active.len()), lit(legs.len()));
    let sn = lit(m.forward.len());
    let op_consts = op_constants(&ops.ops);
    let constraints = to_literals(constraints);
    let jp_text = to_literals(jp_text);
    let jp_latex = to_literals(jp_latex);
    let step_latex = to_literals(step_latex);
    let step_text = to_literals(step_text);
    let tokens = quote! {
        impl #name {
            /// The active joints, in the order of the rows of `jp` and of `D`.
            pub const ACTIVE: [&'static str; #an] = [#(#active),*];
            /// The legs' lengths.
            pub const LEGS: [&'static str; #ln] = [#(#legs),*];
            /// The leg constraints `|leg|^2 - length^2 = 0`, in the article's notation.
            pub const CONSTRAINTS_TEXT: [&'static str; #ln] = [#(#constraints),*];
            /// Entries of `J_p` (row-major) in the article's notation.
            pub const JP_TEXT: [&'static str; #jn] = [#(#jp_text),*];
            /// Entries of `J_p` in LaTeX.
            pub const JP_LATEX: [&'static str; #jn] = [#(#jp_latex),*];
            #det_consts
            #op_consts
            #jp_fn
            #(#sing_fn)*
            /// The values a forward step reads: the chain's joints, then the leg lengths.
            pub const KNOWN: [&'static str; #kn] = [#(#known_names),*];
            /// The index in `KNOWN` of each active joint.
            pub const ACTIVE_INDEX: [usize; #an] = [#(#active_index),*];
            /// The index in `KNOWN` of the unknown each forward step solves for.
            pub const FORWARD_UNKNOWNS: [usize; #sn] = [#(#unknown_index),*];
            /// `FORWARD_READS[s][t]`: whether step `s` reads the unknown of step `t`.
            pub const FORWARD_READS: [[bool; #sn]; #sn] = [#(#reads),*];
            /// The coefficient formulas of the forward steps in LaTeX.
            pub const FORWARD_LATEX: [&'static str; #stn] = [#(#step_latex),*];
            /// The coefficient formulas of the forward steps.
            pub const FORWARD_TEXT: [&'static str; #stn] = [#(#step_text),*];
            /// The forward steps in order (see `FORWARD_UNKNOWNS`).
            #[allow(clippy::type_complexity)]
            pub const FORWARD_STEPS: [fn(&[f64; #kn], &#params) -> [f64; 6]; #sn] = [#(Self::#step_names),*];
            /// The same with the sines and cosines of the known values given.
            #[allow(clippy::type_complexity)]
            pub const FORWARD_STEPS_SC: [fn(&[f64; #kn], &[[f64; 2]; #kn], &#params) -> [f64; 6]; #sn] = [#(Self::#step_names_sc),*];
            #(#step_fns)*
            #constraints_fn
            #(#leg_squared_fn)*
            /// Whether each leg's length depends on each joint (rows in the order of `LEGS`).
            pub const LEG_JOINTS: [[bool; #n]; #ln] = [#(#leg_joints),*];
            /// The declared points, in the order `points` returns them.
            pub const POINTS: [&'static str; #pn] = [#(#point_names),*];
            /// The frame each point is declared in (`base`, `end` or a frame of the table).
            pub const POINT_FRAMES: [&'static str; #pn] = [#(#point_frames),*];
            /// The points each leg joins, `[from, to]` as indices into `POINTS` (order of `LEGS`).
            pub const LEG_ENDS: [[usize; 2]; #ln] = [#(#leg_ends),*];
            #(#points_fn)*

            /// The diagonal of `D` from the actives (in the order of `ACTIVE`): 1 for an active
            /// chain joint, the leg length for a leg.
            #[inline]
            pub fn d_diagonal(active: &[f64; #an]) -> [f64; #an] {
                const IS_LEG: [bool; #an] = [#(#is_leg),*];
                let mut d = [1.0; #an];
                let mut i = 0;
                while i < #an {
                    d[i] = if IS_LEG[i] { active[i] } else { 1.0 };
                    i += 1;
                }
                d
            }
        }
    };
    Ok(Emitted {
        tokens,
        ops: ops.ops,
        reuse: ops.programs,
    })
}

/// `jp` and `singularity_factors` (with its `_sc` variant), and the singularities they
/// evaluate (every factor but the leg lengths').
fn jp_and_singularity_fns(
    m: &Mechanism,
    params: &proc_macro2::Ident,
    ops: &mut Recorded,
) -> Result<
    (
        TokenStream,
        [TokenStream; 2],
        Vec<crate::model::Singularity>,
    ),
    CasError,
> {
    let chain = &m.chain;
    let n = chain.joints.len();
    let rows = m.active.len();
    let mut dag = Dag::new(&chain.joints);
    let jp = dag.matrix(&m.jp)?;
    ops.record("jp", &dag, &jp)?;
    let jp_fn = function(
        &dag,
        &Function::new(
            (n, params),
            "jp",
            "`J_p` from the joints `q`: `D dTheta/dt = J_p dq/dt`, rows in the order of \
                  `ACTIVE`, columns in the order of `JOINTS`.",
            &jp,
            Shape::Matrix(rows, n),
        ),
    );

    // Factors in the joint variables and parameters; those of `det D` are leg lengths.
    let sing = m.joint_singularities();
    let (dag, nodes) = Dag::of_polys(&chain.joints, sing.iter().map(|s| &s.factor))?;
    ops.record("singularity_factors", &dag, &nodes)?;
    let sing_f = Function::new(
        (n, params),
        "singularity_factors",
        "The value of every singularity factor, from the joints `q` (see \
              `SINGULARITY_TEXT` and `SINGULARITY_TYPES`); a configuration is singular where \
              one vanishes. The factors of `det D`, the leg lengths, are in `LEGS`.",
        &nodes,
        Shape::Array(nodes.len()),
    );
    let sing_fn = function_and_sc(&dag, &sing_f);

    Ok((jp_fn, sing_fn, sing))
}

/// The index tables of a mechanism's items: the legs' ends and joints, the forward steps'
/// unknowns and reads, the actives in the known values.
struct IndexTables {
    leg_ends: Vec<TokenStream>,
    leg_joints: Vec<TokenStream>,
    known_names: Vec<String>,
    unknown_index: Vec<usize>,
    active_index: Vec<usize>,
    reads: Vec<TokenStream>,
}

impl IndexTables {
    fn new(m: &Mechanism, known: &[crate::cas::Symbol]) -> IndexTables {
        let chain = &m.chain;
        let leg_ends: Vec<TokenStream> = m
            .leg_ends
            .iter()
            .map(|[a, b]| {
                let (a, b) = (Literal::usize_unsuffixed(*a), Literal::usize_unsuffixed(*b));
                quote!([#a, #b])
            })
            .collect();
        let leg_joints: Vec<TokenStream> = m
            .legs
            .iter()
            .map(|l| {
                let row = chain.joints.iter().map(|j| l.squared.involves(j));
                quote!([#(#row),*])
            })
            .collect();
        let known_names: Vec<String> = known.iter().map(|s| s.name().to_string()).collect();
        let unknown_index: Vec<usize> = m
            .forward
            .iter()
            .map(|s| known.iter().position(|k| *k == s.unknown).unwrap_or(0))
            .collect();
        let active_index: Vec<usize> = m
            .active
            .iter()
            .map(|a| known.iter().position(|k| k == a).unwrap_or(0))
            .collect();
        // which earlier unknowns each forward step reads: branches that differ only in the
        // others share the step's result
        let reads: Vec<TokenStream> = m
            .forward
            .iter()
            .map(|step| {
                let row = m
                    .forward
                    .iter()
                    .map(|t| step.coefficients.iter().any(|c| c.involves(&t.unknown)));
                quote!([#(#row),*])
            })
            .collect();
        IndexTables {
            leg_ends,
            leg_joints,
            known_names,
            unknown_index,
            active_index,
            reads,
        }
    }
}

/// The formulas and names of a mechanism's constants: `J_p` as text and LaTeX, the actives,
/// the legs and their constraints.
struct FormulaTexts {
    jp_text: Vec<String>,
    jp_latex: Vec<String>,
    active: Vec<String>,
    legs: Vec<String>,
    constraints: Vec<String>,
    is_leg: Vec<bool>,
}

impl FormulaTexts {
    fn new(m: &Mechanism) -> Result<FormulaTexts, CasError> {
        let jp_text: Vec<String> =
            m.jp.entries()
                .iter()
                .map(|p| formula("jp", p).map(|f| f.text))
                .collect::<Result<_, _>>()?;
        let jp_latex: Vec<String> =
            m.jp.entries()
                .iter()
                .map(|p| formula("jp", p).map(|f| f.latex))
                .collect::<Result<_, _>>()?;
        let active: Vec<String> = m.active.iter().map(|s| s.name().to_string()).collect();
        let legs: Vec<String> = m.legs.iter().map(|l| l.length.name().to_string()).collect();
        let constraints: Vec<String> = m
            .legs
            .iter()
            .map(|l| formula("c", &l.constraint).map(|f| f.text))
            .collect::<Result<_, _>>()?;
        let is_leg: Vec<bool> = m
            .active
            .iter()
            .map(|a| m.legs.iter().any(|l| &l.length == a))
            .collect();
        Ok(FormulaTexts {
            jp_text,
            jp_latex,
            active,
            legs,
            constraints,
            is_leg,
        })
    }
}
