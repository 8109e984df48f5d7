//! Rust for the declared inverse solution: one coefficient function per step and the
//! constants that say which joints each step yields (the solver loop lives with the caller,
//! which chooses branches and reports degenerate ones).

use super::dag::Dag;
use super::items::{op_constants, Emitted};
use super::rust::{function, function_and_sc, to_literals, Function, Shape};
use crate::cas::{CasError, Symbol};
use crate::model::{formula, Inverse, InverseStep, SerialChain};
use proc_macro2::Literal;
use quote::{format_ident, quote};

fn texts(lhs: &[crate::cas::Poly], rhs: &[crate::cas::Poly]) -> Result<Vec<[String; 2]>, CasError> {
    lhs.iter()
        .zip(rhs)
        .map(|(l, r)| {
            let (l, r) = (formula("", l)?, formula("", r)?);
            Ok([
                format!("{} = {}", l.text, r.text),
                format!("{} = {}", l.latex, r.latex),
            ])
        })
        .collect()
}

/// The documentation of spherical step `k`: what it reads and the unit vector it makes.
fn spherical_doc(k: usize, s: &crate::model::SphericalStep) -> Result<String, CasError> {
    let read = match (&s.row, &s.frame) {
        (Some(r), _) => format!("row {} of the end rotation", r + 1),
        (_, Some(f)) => format!("the end translation seen from frame `{f}`"),
        _ => String::new(),
    };
    Ok(format!(
        "Step {}: `u = ({})` from `v`, {read}{} (`v = M u` with `M` orthogonal).",
        k + 1,
        s.basis
            .iter()
            .map(|b| formula("", b).map(|f| f.text))
            .collect::<Result<Vec<_>, _>>()?
            .join(", "),
        match &s.radius {
            Some(l) => format!(", to be divided by `{}`", l.name()),
            None => String::new(),
        }
    ))
}

/// The inverse-solution items for `chain` and their operation counts.
pub fn emit_inverse(chain: &SerialChain, inv: &Inverse) -> Result<Emitted, CasError> {
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let n = chain.joints.len();
    let index = |s: &Symbol| {
        chain
            .joints
            .iter()
            .position(|j| j == s)
            .unwrap_or(usize::MAX)
    };
    let mut ops = Vec::new();
    let mut items = Vec::new();
    let mut relations: Vec<[String; 2]> = Vec::new();
    let mut solutions: Vec<[String; 2]> = Vec::new();
    for (k, step) in inv.steps.iter().enumerate() {
        let fname = format!("inverse_step_{}", k + 1);
        let up = fname.to_uppercase();
        let joints_const = format_ident!("{}_JOINTS", up);
        match step {
            InverseStep::Spherical(s) => {
                let (dag, nodes) = Dag::of_polys(&s.inputs, s.unit.iter())?;
                ops.push((fname.clone(), dag.ops(&nodes)));
                let doc = spherical_doc(k, s)?;
                items.push(function(
                    &dag,
                    &Function::new((3, &params), &fname, &doc, &nodes, Shape::Array(3)),
                ));
                let mut js = vec![index(&s.polar), index(&s.azimuth)];
                if let Some(l) = &s.radius {
                    js.push(index(l));
                }
                let jn = Literal::usize_unsuffixed(js.len());
                let lone = format_ident!("{}_LONE_IS_COS", up);
                let lone_is_cos = s.lone_is_cos;
                items.push(quote! {
                    /// The joints this step yields: polar angle, azimuth (and the length).
                    pub const #joints_const: [usize; #jn] = [#(#js),*];
                    /// Whether `u[0]` is the cosine (else the sine) of the polar angle.
                    pub const #lone: bool = #lone_is_cos;
                });
                if let Some(r) = s.row {
                    let row = format_ident!("{}_ROW", up);
                    items.push(quote! {
                        /// The row of the end rotation this step reads.
                        pub const #row: usize = #r;
                    });
                }
                let inputs: Vec<_> = s.inputs.iter().map(crate::cas::Poly::sym).collect();
                relations.extend(texts(&inputs, &s.relation)?);
                // the unit vector times the length, when there is one (`L4 s5 = rz`)
                let lhs: Vec<_> = match &s.radius {
                    Some(l) => s
                        .basis
                        .iter()
                        .map(|b| b.mul(&crate::cas::Poly::sym(l)))
                        .collect(),
                    None => s.basis.to_vec(),
                };
                solutions.extend(texts(&lhs, &s.unit)?);
            }
            InverseStep::Azimuth(a) => {
                let mut known = chain.joints.clone();
                known.extend(inv.rotation.iter().cloned());
                let mut dag = Dag::new(&known);
                let nodes = [dag.poly(&a.cos2)?, dag.poly(&a.sin2)?];
                ops.push((fname.clone(), dag.ops(&nodes)));
                let doc = format!(
                    "Step {}: `[2 cos {j}, 2 sin {j}]` from `q` (the joints, then the end \
                     rotation row-major); the sum over all three columns never vanishes.",
                    k + 1,
                    j = a.joint.name()
                );
                let f = Function::new(
                    (known.len(), &params),
                    &fname,
                    &doc,
                    &nodes,
                    Shape::Array(2),
                );
                items.extend(function_and_sc(&dag, &f));
                let j = index(&a.joint);
                items.push(quote! {
                    /// The joint this step yields.
                    pub const #joints_const: [usize; 1] = [#j];
                });
                let two = crate::cas::Poly::int(2);
                let lhs = [
                    two.mul(&crate::cas::Poly::cos_of(&a.joint)),
                    two.mul(&crate::cas::Poly::sin_of(&a.joint)),
                ];
                solutions.extend(texts(&lhs, &[a.cos2.clone(), a.sin2.clone()])?);
            }
        }
    }
    let (rt, rl): (Vec<_>, Vec<_>) = relations.into_iter().map(|[t, l]| (t, l)).unzip();
    let (st, sl): (Vec<_>, Vec<_>) = solutions.into_iter().map(|[t, l]| (t, l)).unzip();
    let (rn, sn) = (
        Literal::usize_unsuffixed(rt.len()),
        Literal::usize_unsuffixed(st.len()),
    );
    let steps = Literal::usize_unsuffixed(inv.steps.len());
    let qn = Literal::usize_unsuffixed(n + 9);
    let op_consts = op_constants(&ops);
    let rt = to_literals(&rt);
    let rl = to_literals(&rl);
    let st = to_literals(&st);
    let sl = to_literals(&sl);
    let tokens = quote! {
        impl #name {
            /// The number of declared inverse steps.
            pub const INVERSE_STEPS: usize = #steps;
            /// The length of the array an azimuth step reads: the joints, then the rotation.
            pub const INVERSE_KNOWN: usize = #qn;
            /// What the inverse steps compare: the given entries and their derived forms.
            pub const INVERSE_RELATIONS_TEXT: [&'static str; #rn] = [#(#rt),*];
            /// The same in LaTeX.
            pub const INVERSE_RELATIONS_LATEX: [&'static str; #rn] = [#(#rl),*];
            /// What the inverse steps compute, in the given entries.
            pub const INVERSE_TEXT: [&'static str; #sn] = [#(#st),*];
            /// The same in LaTeX.
            pub const INVERSE_LATEX: [&'static str; #sn] = [#(#sl),*];
            #op_consts
            #(#items)*
        }
    };
    Ok(Emitted::new(tokens, ops))
}
