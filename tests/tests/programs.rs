//! The straight-line programs a declaration loads as data (`codegen::load_declaration_with`,
//! run by the Python package): their register discipline, which the interpreter relies on.

use codegen::emit::program::{Instr, Program};
use std::collections::HashMap;

fn reads(i: &Instr) -> Vec<u32> {
    match *i {
        Instr::Joint { .. } | Instr::Param { .. } | Instr::Const { .. } => vec![],
        Instr::SinCos { x, .. } | Instr::Neg { a: x, .. } | Instr::Unary { a: x, .. } => vec![x],
        Instr::Add { a, b, .. }
        | Instr::Sub { a, b, .. }
        | Instr::Mul { a, b, .. }
        | Instr::Div { a, b, .. }
        | Instr::Atan2 { a, b, .. } => vec![a, b],
    }
}

fn writes(i: &Instr) -> Vec<u32> {
    match *i {
        Instr::SinCos { sin, cos, .. } => sin.into_iter().chain(cos).collect(),
        Instr::Joint { dst, .. }
        | Instr::Param { dst, .. }
        | Instr::Const { dst, .. }
        | Instr::Add { dst, .. }
        | Instr::Sub { dst, .. }
        | Instr::Mul { dst, .. }
        | Instr::Div { dst, .. }
        | Instr::Neg { dst, .. }
        | Instr::Unary { dst, .. }
        | Instr::Atan2 { dst, .. } => vec![dst],
    }
}

/// Every register read was written before; no instruction writes what it reads; a constant's
/// or parameter's register is written by that instruction only (the interpreter writes those
/// once for a whole batch); outputs are registers written; the op count is the emitter's.
fn check(p: &Program, emitted_ops: Option<usize>) {
    let mut written = vec![false; p.registers];
    let mut invariant: HashMap<u32, usize> = HashMap::new();
    for (k, i) in p.instrs.iter().enumerate() {
        for r in reads(i) {
            assert!(
                written[r as usize],
                "`{}` {k}: reads {r} before it is written",
                p.name
            );
            assert!(
                !writes(i).contains(&r),
                "`{}` {k}: writes {r}, which it reads",
                p.name
            );
        }
        for w in writes(i) {
            assert!((w as usize) < p.registers);
            if let Some(first) = invariant.get(&w) {
                panic!(
                    "`{}` {k}: overwrites constant register {w} (of {first})",
                    p.name
                );
            }
            written[w as usize] = true;
            if matches!(i, Instr::Param { .. } | Instr::Const { .. }) {
                invariant.insert(w, k);
            }
        }
    }
    for r in &p.outputs {
        assert!(
            written[*r as usize],
            "`{}`: output {r} never written",
            p.name
        );
    }
    if let Some(ops) = emitted_ops {
        assert_eq!(p.ops, ops, "`{}`", p.name);
    }
}

#[test]
fn every_models_programs_keep_the_register_discipline() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/models");
    let loader = codegen::model::read_relative_to(&dir);
    let mut seen = 0;
    for name in [
        "puma560.dh",
        "scara.dh",
        "stanford.dh",
        "ur5_urdf.dh",
        "hybrid.dh",
    ] {
        let text = std::fs::read_to_string(dir.join(name)).expect("model file");
        let chains = codegen::load_declaration_with(&text, &loader).expect(name);
        for chain in &chains {
            assert!(chain.program("transform").is_some() && chain.program("jacobian").is_some());
            for p in &chain.programs {
                check(p, None);
                assert_eq!(p.joints, chain.joints.len());
                seen += 1;
            }
        }
    }
    assert!(seen >= 15, "{seen} programs");
}

#[test]
fn the_pumas_programs_count_what_the_generated_code_counts() {
    use generated::puma560::Puma560;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/models");
    let text = std::fs::read_to_string(dir.join("puma560.dh")).expect("model file");
    let chains =
        codegen::load_declaration_with(&text, &codegen::model::read_relative_to(&dir)).unwrap();
    let puma = &chains[0];
    for (name, ops) in [
        ("transform", Puma560::TRANSFORM_OPS),
        ("jacobian", Puma560::JACOBIAN_OPS),
        ("det_factors", Puma560::DET_FACTORS_OPS),
    ] {
        check(puma.program(name).unwrap(), Some(ops));
    }
    // the determinant's factors in three forms, and what each involves
    let det = puma.determinant.as_ref().unwrap();
    assert!(det.factors.iter().any(|f| f.forms.sympy == "sin(q5)"));
    assert!(det.factors.iter().all(|f| !f.involve.is_empty()));
    assert_eq!(puma.formulas.len(), 12 + 36 + 1);
}

#[test]
fn a_declaration_error_is_placed() {
    let e = codegen::load_declaration_with("chain A {\n  convention: sideways;\n}", &|_| {
        Err("no files".into())
    })
    .unwrap_err();
    assert_eq!(e.line, 2);
}
