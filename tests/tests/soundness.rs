//! Regressions of the soundness and robustness failures found with adversarial input: each
//! decides that the input gets a typed error at the right place or the right answer, and that
//! nothing panics.
#![forbid(unsafe_code)]

use codegen::expand_declaration;

fn chain_with(joint: &str, param: &str) -> String {
    format!(
        "chain Arm {{ convention: distal; columns: theta, d, a, alpha; \
         parameters {{ {param} = 1 }} joints {{ revolute {joint}; }} \
         table {{ {joint}, 0, {param}, 0; }} }}"
    )
}

#[test]
fn names_rust_cannot_use_are_spanned_errors_not_panics() {
    for name in ["self", "Self", "super", "crate", "_"] {
        for (src, what) in [
            (chain_with(name, "l1"), "joint"),
            (chain_with("q1", name), "parameter"),
            (
                format!(
                    "chain {name} {{ convention: distal; columns: theta, d, a, alpha; \
                     joints {{ revolute q1; }} table {{ q1, 0, 1, 0; }} }}"
                ),
                "chain",
            ),
        ] {
            let e = expand_declaration(&src).expect_err(what);
            assert!(
                e.message.contains("reserved in Rust"),
                "{name} as {what}: {e}"
            );
            assert_eq!(&src[e.offset..e.offset + e.len], name, "{what}: {e}");
        }
    }
    // other keywords are fine as raw identifiers
    let code = expand_declaration(&chain_with("fn", "type"))
        .unwrap()
        .to_string();
    assert!(code.contains("r#fn") && code.contains("r#type"));
}

#[test]
fn a_zero_factor_does_not_hide_a_division_by_zero() {
    use codegen::cas::{canonical, equal, CasError, Symbol, SymbolTable};
    let table = SymbolTable::with(&[Symbol::revolute("theta1"), Symbol::constant("h1")]);
    let parse = |s: &str| table.parse(s).unwrap();
    let zero = "(s1^2 + c1^2 - 1)";
    for text in [
        format!("{zero}/{zero}"),
        format!("({zero}^(-1))^(-1)"),
        format!("0 * (1/{zero})"),
        format!("(1/{zero})^0"),
        "h1 * (h1 - h1)/(h1 - h1)".to_string(),
    ] {
        assert_eq!(
            equal(&parse(&text), &parse("0")),
            Err(CasError::DivisionByZero),
            "{text}"
        );
        assert_eq!(
            canonical(&parse(&text)),
            Err(CasError::DivisionByZero),
            "{text}"
        );
    }
    // defined products still fold: 0 times a polynomial, x^0 of a polynomial
    assert!(canonical(&parse("0 * (s1 + h1)")).unwrap().is_zero());
    assert!(canonical(&parse("(s1 + h1)^0")).unwrap().is_one());
    assert!(canonical(&parse("(h1^(-1))^(-1) - h1")).unwrap().is_zero());
}

#[test]
fn a_table_cell_that_divides_by_zero_is_an_error_at_the_cell() {
    let src = "chain Arm { convention: distal; columns: theta, d, a, alpha; \
               parameters { L1 = 1, h1 = 2 } joints { revolute q1; } \
               table { q1, 0, L1*(h1-h1)/(h1-h1), 0; } }";
    let e = expand_declaration(src).unwrap_err();
    assert!(e.message.contains("division by zero"), "{e}");
    assert_eq!(&src[e.offset..e.offset + e.len], "L1*(h1-h1)/(h1-h1)");
}
