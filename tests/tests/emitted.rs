//! Snapshots of what the generator writes for the article's limbs: the Rust (reviewable with
//! `cargo insta review`) and the formulas. The assertions beside them decide.
#![forbid(unsafe_code)]

use codegen::cas::equal;
use codegen::emit::{emit_chain, rust};
use codegen::model::{derive_chain, parse_declaration};
use generated::article_limb::ReferenceLimb;
use tests::article_table;

const MODEL: &str = include_str!("../../generated/models/article_limb.dh");

#[test]
fn emitted_rust_for_the_article_limbs() {
    let decl = parse_declaration(MODEL).unwrap();
    let mut ops = Vec::new();
    for c in &decl.chains {
        let chain = derive_chain(c).unwrap();
        let code = emit_chain(&chain).unwrap();
        ops.push((chain.name.clone(), code.ops.clone()));
        insta::assert_snapshot!(
            format!("emitted_{}", chain.name),
            rust::pretty(&code.tokens)
        );
    }
    // Deterministic operation counts of the emitted functions.
    let transform = |name: &str| {
        ops.iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, o)| o.iter().find(|(f, _)| f == "transform"))
            .map(|(_, k)| *k)
    };
    assert_eq!(
        transform("ReferenceLimb"),
        Some(ReferenceLimb::TRANSFORM_OPS)
    );
    assert_eq!(transform("Upper"), Some(6));
    // The emitted code has no branches and no allocation.
    let text: String = rust::pretty(&codegen::expand_declaration(MODEL).unwrap())
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let bodies = function_bodies(&text);
    assert!(bodies.len() >= 9, "found {} function bodies", bodies.len());
    for banned in [
        " if ", "match ", "Vec", "Box", "loop", "while ", "for ", "unwrap",
    ] {
        assert!(
            bodies.iter().all(|b| !b.contains(banned)),
            "emitted code contains `{banned}`"
        );
    }
}

/// The text between the braces of every kinematics function (`pub fn`; the private
/// `sin_cos_lanes` primitive has a constant-count loop that the compiler unrolls).
fn function_bodies(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (start, _) in text.match_indices("pub fn ") {
        let Some(open) = text[start..].find('{').map(|k| start + k) else {
            continue;
        };
        let mut depth = 0;
        for (k, ch) in text[open..].char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        out.push(text[open..open + k].to_string());
                        break;
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[test]
fn formulas_of_the_reference_limb() {
    let table = article_table();
    let chain = derive_chain(&parse_declaration(MODEL).unwrap().chains[2]).unwrap();
    let mut text = String::new();
    for (k, f) in ReferenceLimb::TRANSFORM_TEXT.iter().enumerate() {
        // Each printed formula parses back to the derivation.
        let back = table.parse(f).unwrap();
        assert_eq!(
            equal(&back, &chain.transform.get(k / 4, k % 4).to_expr()),
            Ok(true)
        );
        text.push_str(&format!("T{}{} = {f}\n", k / 4 + 1, k % 4 + 1));
    }
    for (k, f) in ReferenceLimb::JACOBIAN_TEXT.iter().enumerate() {
        let back = table.parse(f).unwrap();
        assert_eq!(
            equal(&back, &chain.jacobian.get(k / 6, k % 6).to_expr()),
            Ok(true)
        );
        text.push_str(&format!("J{}{} = {f}\n", k / 6 + 1, k % 6 + 1));
    }
    text.push_str(&format!(
        "det J = {}\n",
        ReferenceLimb::DET_FACTORS_TEXT.join(" * ")
    ));
    insta::assert_snapshot!("reference_limb_formulas", text);
    insta::assert_snapshot!(
        "reference_limb_formulas_latex",
        ReferenceLimb::TRANSFORM_LATEX.join("\n")
    );
}

#[test]
fn build_step_errors_name_the_line_and_column() {
    let bad = "// a model\nchain Bad {\n    convention: distal;\n    columns: theta, d, a, alpha;\n    joints { revolute q1; }\n    table {\n        q1, 0, 1, 0, 5;\n    }\n}\n";
    let e = codegen::expand_declaration(bad).unwrap_err();
    assert_eq!((e.line, e.column), (7, 9));
    assert_eq!(e.message, "this row has 5 cells; a D-H row has 4");
    let e = codegen::expand_declaration("chain A {\n  convention: distal;\n  columns: b, theta, a, alpha;\n  joints { revolute t; }\n  table { 0, t, x, 0; }\n}").unwrap_err();
    assert_eq!((e.line, e.column), (5, 17));
    assert!(e.message.starts_with("unknown symbol `x`"));
}
