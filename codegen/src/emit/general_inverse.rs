//! Rust for the inverse of a general six-revolute arm ([`crate::model::GeneralInverse`]):
//! the pose vectors, the fourteen equations' coefficients on both sides and the last
//! joint's axis as straight-line functions, the plan that hands them to `dh_runtime`'s
//! `GeneralPlan`, and `inverse` / `inverse_with`.

use super::dag::Dag;
use super::items::{op_constants, Emitted, InverseApi, Solver};
use super::rust::{function, lit, to_literals, Function, Shape};
use crate::cas::{CasError, Poly, Symbol};
use crate::model::{geometric_jacobian, GeneralInverse, SerialChain, GENERAL_EQUATIONS};
use quote::{format_ident, quote};

/// The degree of the univariate: the determinant's in the half-angle tangent.
pub const GENERAL_DEGREE: usize = 16;

/// The items of the general arm's inverse.
pub fn emit_general_inverse(chain: &SerialChain, g: &GeneralInverse) -> Result<Emitted, CasError> {
    let name = format_ident!("{}", chain.name);
    let params = format_ident!("{}Params", chain.name);
    let mut items = Vec::new();
    let mut ops = Vec::new();
    let mut add = |fname: &str, doc: &str, inputs: &[Symbol], polys: &[Poly]| {
        let (dag, nodes) = Dag::of_polys(inputs, polys.iter())?;
        ops.push((fname.to_string(), dag.ops(&nodes)));
        let f = Function::new(
            (inputs.len(), &params),
            fname,
            doc,
            &nodes,
            Shape::Array(nodes.len()),
        );
        items.push(function(&dag, &f));
        Ok::<(), CasError>(())
    };
    let joint = |k: usize| chain.joints[g.roles[k]].name().to_string();
    let [u, a, b, r1, r2, e] = std::array::from_fn(joint);
    add(
        "inverse_general_vectors",
        "The six numbers through which the pose enters the right side of the fourteen \
         equations (a point and a direction of the last joint's axis, seen from the pose), \
         from the pose (rotation row-major, then translation).",
        &g.pose,
        &g.vectors,
    )?;
    add(
        "inverse_general_lhs",
        &format!(
            "The left side of the fourteen equations, 14 x 27: the coefficient of `(1, cos \
             {u}, sin {u})_i (1, cos {a}, sin {a})_j (1, cos {b}, sin {b})_k` at `9 i + 3 j + \
             k` of each equation, from the parameters (`q`, the pose vectors, is not read)."
        ),
        &g.vector_symbols,
        &g.lhs,
    )?;
    add(
        "inverse_general_rhs",
        &format!(
            "The right side of the fourteen equations, 14 x 9: the coefficient of `(1, cos \
             {r1}, sin {r1})_i (1, cos {r2}, sin {r2})_j` at `3 i + j` of each, from the pose \
             vectors `q` (`inverse_general_vectors`)."
        ),
        &g.vector_symbols,
        &g.rhs,
    )?;
    add(
        "inverse_general_axis",
        &format!(
            "The direction of `{e}`'s axis in the {} frame, which the driver turns it about \
             (`q`, the joints, is not read).",
            if g.from_tool { "base" } else { "end" }
        ),
        &chain.joints,
        &g.axis,
    )?;
    let jacobian = origin_jacobian(chain, &params, (&mut items, &mut ops))?;
    let total: usize = ops.iter().map(|(_, k)| k).sum();
    let op_consts = op_constants(&ops);
    let [ju, ja, jb, jr1, jr2, je] = g.roles.map(lit);
    let from_tool = g.from_tool;
    let (texts, elimination) = texts(chain, g);
    let tn = lit(texts.len());
    let texts = to_literals(&texts);
    let defaults = if chain.decl.limits.is_some() {
        quote!(::dh_runtime::InverseOptions {
            limits: Some(Self::JOINT_LIMITS),
            ..::dh_runtime::InverseOptions::default()
        })
    } else {
        quote!(::dh_runtime::InverseOptions::default())
    };
    let branches = GENERAL_DEGREE;
    let doc = format!(
        "Every real solution of the inverse kinematics for the pose of the end frame (a rigid \
         transform), by elimination to one polynomial of degree {branches} in `tan({u}/2)`: \
         {branches} branches, one per root. A real root whose configuration reproduces the \
         pose is solved; one that does not (a complex pair that rounding made real) is \
         infeasible with how far it missed; a second root at the same configuration (a double \
         root, where two solutions meet) is degenerate; the complex roots are infeasible at an \
         infinite distance. Not rigid: every branch says so."
    );
    let (inverse_methods, inverse_trait) = InverseApi {
        name: &name,
        params: &params,
        sizes: [6, 6, branches],
        doc: &doc,
        defaults,
        solver: Solver::Arm,
        given: &[],
    }
    .tokens();
    let bl = lit(branches);
    let tokens = quote! {
        impl #name {
            /// The derived steps of the inverse, one line each.
            pub const INVERSE_TEXT: [&'static str; #tn] = [#(#texts),*];
            /// How the inverse eliminates to one variable.
            pub const INVERSE_ELIMINATION: &'static str = #elimination;
            /// The degree of the univariate polynomial the inverse solves: its branches.
            pub const INVERSE_DEGREE: usize = #bl;
            /// Operations in all the inverse's coefficient functions together (each runs
            /// once per pose).
            pub const INVERSE_OPS: usize = #total;
            #op_consts
            #(#items)*

            /// The derived elimination as data for `dh_runtime`'s driver.
            pub const INVERSE_PLAN: &'static ::dh_runtime::GeneralPlan<#params> =
                &::dh_runtime::GeneralPlan {
                    joints: Self::JOINTS,
                    roles: [#ju, #ja, #jb, #jr1, #jr2, #je],
                    from_tool: #from_tool,
                    vectors: Self::inverse_general_vectors,
                    lhs: Self::inverse_general_lhs,
                    rhs: Self::inverse_general_rhs,
                    axis: Self::inverse_general_axis,
                    transform: Self::transform,
                    jacobian: #jacobian,
                };

            #inverse_methods
        }

        #inverse_trait
    };
    Ok(Emitted::new(tokens, ops))
}

/// The Jacobian Newton's method moves the end frame's origin with: the chain's where its tool
/// point is that origin, else the origin's own (written into `items`).
fn origin_jacobian(
    chain: &SerialChain,
    params: &proc_macro2::Ident,
    (items, ops): (
        &mut Vec<proc_macro2::TokenStream>,
        &mut Vec<(String, usize)>,
    ),
) -> Result<proc_macro2::TokenStream, CasError> {
    let origin: [Poly; 3] = std::array::from_fn(|r| chain.transform.get(r, 3).clone());
    if chain.tool_point == origin {
        return Ok(quote!(Self::jacobian));
    }
    let j = geometric_jacobian(&chain.transform, &origin, &chain.joints)?;
    let (dag, nodes) = Dag::of_polys(&chain.joints, j.entries().iter())?;
    ops.push(("inverse_general_jacobian".to_string(), dag.ops(&nodes)));
    let f = Function::new(
        (chain.joints.len(), params),
        "inverse_general_jacobian",
        "The geometric Jacobian `[omega; v]` of the end frame's origin, for the general \
         inverse's Newton steps.",
        &nodes,
        Shape::Matrix(6, chain.joints.len()),
    );
    items.push(function(&dag, &f));
    Ok(quote!(Self::inverse_general_jacobian))
}

/// `INVERSE_TEXT`'s lines and `INVERSE_ELIMINATION`.
fn texts(chain: &SerialChain, g: &GeneralInverse) -> ([String; 4], String) {
    let joint = |k: usize| chain.joints[g.roles[k]].name().to_string();
    let [u, a, b, r1, r2, e] = std::array::from_fn(joint);
    let split = &g.split;
    let lines = [
        format!(
            "{u}: the real roots of det M({u}) = 0, a trigonometric polynomial of degree 8 \
             ({GENERAL_DEGREE} in tan({u}/2)); M is 12 x 12, the six of the {GENERAL_EQUATIONS} \
             equations of {split} (at a point and the direction of {e}'s axis) free \
             of {r1} and {r2}, and their products with tan({a}/2)"
        ),
        format!("{a}, {b}: the null vector of M({u}), the monomials of tan({a}/2) and tan({b}/2)"),
        format!("{r1}, {r2}: the {GENERAL_EQUATIONS} equations, linear in their sines and cosines"),
        format!("{e}: the turn about its axis that takes the chain at {e} = 0 to the pose"),
    ];
    let elimination = format!(
        "the {GENERAL_EQUATIONS} equations of {split} (Raghavan and Roth), {r1} and {r2} \
         eliminated by a QR, {a} and {b} by a 12 x 12 determinant: degree {GENERAL_DEGREE} in \
         tan({u}/2)"
    );
    (lines, elimination)
}
