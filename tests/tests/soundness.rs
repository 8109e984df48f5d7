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

const HYBRID: &str = include_str!("../../generated/models/hybrid.dh");

#[test]
fn a_panic_inside_a_budget_does_not_leave_it_spent() {
    use codegen::cas::{limits, CasError};
    for _ in 0..3 {
        let caught = std::panic::catch_unwind(|| {
            let _: Result<(), CasError> = limits::with_work_limit(10, || {
                let _ = limits::with_work_limit(5, || -> Result<(), CasError> {
                    panic!("a host's panic inside the algebra")
                });
                Ok(())
            });
        });
        assert!(caught.is_err());
    }
    // the thread's budget is whole again: the unmodified article model still expands
    expand_declaration(HYBRID).unwrap();
}

#[test]
fn factoring_is_bounded_and_never_partial() {
    use codegen::cas::{canonical, factor, CasError, Symbol, SymbolTable};
    let table = SymbolTable::with(&[Symbol::constant("x"), Symbol::constant("y")]);
    let text: Vec<String> = (1..=28).map(|k| format!("(x^{k} + y^{k})")).collect();
    let p = canonical(&table.parse(&text.join("*")).unwrap());
    match p.and_then(|p| factor(&p).map(|f| (p, f))) {
        // when it completes, the product is exact
        Ok((p, f)) => assert_eq!(f.product(), p),
        Err(e) => assert!(matches!(e, CasError::TooLarge(_)), "{e}"),
    }
}

#[test]
fn the_budget_is_per_chain() {
    let chain = |k: usize| {
        format!(
            "chain Arm{k} {{ convention: distal; columns: theta, d, a, alpha; \
             parameters {{ a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 }} \
             joints {{ revolute q1, q2, q3, q4, q5, q6; }} \
             table {{ q1, 0, 0, pi/2; q2, 0, a2, 0; q3, d3, a3, -pi/2; \
             q4, d4, 0, pi/2; q5, 0, 0, -pi/2; q6, 0, 0, 0; }} }}\n"
        )
    };
    let one = chain(0);
    let before = codegen::cas::limits::work_spent();
    expand_declaration(&one).unwrap();
    let each = codegen::cas::limits::work_spent() - before;
    assert!(each < 100_000, "{each}");
    // enough such chains to need more than one chain's budget together: each gets its own
    let n = (codegen::cas::limits::MAX_CHAIN_WORK / each.max(1) + 2) as usize;
    assert!((n as u64) * each < codegen::cas::limits::MAX_DECLARATION_WORK);
    let many: String = (0..n).map(chain).collect();
    expand_declaration(&many).unwrap();
    // past the declaration's budget, the chain that runs out is named
    let too_many: String = (0..3 * n).map(chain).collect();
    let e = expand_declaration(&too_many).unwrap_err();
    assert!(e.message.contains("split the declaration"), "{e}");
    assert!(e.message.starts_with("chain `Arm"), "{e}");
}

/// The article's model with one piece of text replaced.
fn hybrid_with(from: &str, to: &str) -> String {
    assert!(HYBRID.contains(from), "{from}");
    HYBRID.replacen(from, to, 1)
}

/// The error for `src`, and the text it points at.
fn error_at(src: &str) -> (String, String) {
    let e = expand_declaration(src).unwrap_err();
    (
        e.message.clone(),
        src[e.offset..e.offset + e.len].to_string(),
    )
}

#[test]
fn declarations_that_cannot_mean_what_they_say_are_errors_at_their_text() {
    let cases = [
        // a zero-length leg, and two legs between the same points
        (
            hybrid_with("L2 = M2 - B2;", "L2 = B2 - B2;"),
            "joins point `B2` to itself",
            "B2",
        ),
        (
            hybrid_with("L3 = M3 - B3;", "L3 = B2 - M2;"),
            "joins the same points as leg `L2`",
            "B2",
        ),
        // a repeated active, an active solved for, a joint solved twice
        (
            hybrid_with("active { theta2, L2,", "active { theta2, L2, L2,"),
            "`L2` is named twice in `active`",
            "L2",
        ),
        (
            hybrid_with("theta1 from L2;", "theta2 from L2;"),
            "`theta2` is active",
            "theta2",
        ),
        (
            hybrid_with("theta3 from L3;", "theta1 from L3;"),
            "`theta1` is solved for twice",
            "theta1",
        ),
        (
            hybrid_with("theta1 from orientation;", "theta2 from orientation;"),
            "`theta2` is solved for twice",
            "theta2",
        ),
        // a step whose constraint cannot give its unknown: at the step, not the chain
        (
            hybrid_with("theta1 from L2;", "theta1 from L5;"),
            "forward solution of `Hybrid`",
            "theta1",
        ),
    ];
    for (src, message, at) in cases {
        let (m, text) = error_at(&src);
        assert!(m.contains(message), "{message}: got {m}");
        assert_eq!(text, at, "{message}: {m}");
    }
}

#[test]
fn long_inputs_get_a_result_or_a_typed_error() {
    use codegen::cas::{canonical, Symbol, SymbolTable};
    let table = SymbolTable::with(&[Symbol::constant("x"), Symbol::constant("y")]);
    // 30,000 factors (60 KB): parsed in linear time, one monomial
    let product = vec!["x"; 30_000].join("*");
    let p = canonical(&table.parse(&product).unwrap()).unwrap();
    assert_eq!(p.len(), 1);
    assert_eq!(p.terms()[0].0.total_degree(), 30_000);
    // 300 hundred-digit literals multiplied, and a sum of 300 reciprocals of them: the folded
    // number would have tens of thousands of digits, which is refused where it is written
    let n = |k: usize| format!("{}{:03}", "7".repeat(97), k);
    let big_product: Vec<String> = (0..300).map(n).collect();
    let err = table.parse(&big_product.join("*")).unwrap_err();
    assert!(err.message.contains("bits"), "{err:?}");
    let big_sum: Vec<String> = (0..300).map(|k| format!("1/{}", n(k))).collect();
    let err = table.parse(&big_sum.join(" + ")).unwrap_err();
    assert!(err.message.contains("bits"), "{err:?}");
    // a megabyte of additions
    let sum = vec!["x + y"; 170_000].join(" + ");
    assert!(sum.len() > 1 << 20);
    match table.parse(&sum) {
        Ok(e) => assert!(canonical(&e).is_ok()),
        Err(e) => assert!(!e.message.is_empty()),
    }
}

#[test]
fn a_long_lived_host_holds_no_atoms_between_expansions() {
    use codegen::cas::{atom_count, canonical, Symbol, SymbolTable};
    // a value the host keeps across the expansions keeps its meaning
    let table = SymbolTable::with(&[Symbol::constant("kept")]);
    let kept = canonical(&table.parse("kept^2 + 1").unwrap()).unwrap();
    let before = atom_count();
    for k in 0..300 {
        // distinct names each time: every expansion interns new atoms
        let src = chain_with(&format!("q{k}"), &format!("p{k}"));
        expand_declaration(&src).unwrap();
        // and a failing one too
        let bad = src.replace(&format!("p{k}, 0;"), &format!("p{k} * unknown{k}, 0;"));
        assert!(expand_declaration(&bad).is_err());
    }
    assert_eq!(atom_count(), before);
    assert_eq!(codegen::cas::print::text(&kept.to_expr()), "kept^2 + 1");
    assert_eq!(
        kept,
        canonical(&table.parse("1 + kept kept").unwrap()).unwrap()
    );
}

/// Each number of the README's Limits paragraph, at and just past it.
#[test]
fn the_limits_the_readme_states_hold() {
    use codegen::cas::{canonical, CasError, Matrix, Poly, Symbol, SymbolTable};
    let table = SymbolTable::with(&[
        Symbol::revolute("theta1"),
        Symbol::constant("a"),
        Symbol::constant("b"),
    ]);
    let canon = |s: &str| table.parse(s).map(|e| canonical(&e)).map_err(|e| e.message);
    // refused: by the parser (an error at the text) or by canonicalization (`TooLarge`)
    let too_large = |r: Result<Result<Poly, CasError>, String>| {
        matches!(r, Ok(Err(CasError::TooLarge(_))) | Err(_))
    };
    // exponents up to 64
    assert!(matches!(canon("a^64"), Ok(Ok(_))));
    assert!(too_large(canon("a^65")));
    // angle multiples up to 64 inside sin and cos are expanded; past that the cosine stays an
    // opaque atom (outside the class where equality is decided)
    assert!(matches!(canon("cos(64 theta1)"), Ok(Ok(p)) if !p.has_opaque()));
    assert!(matches!(canon("cos(65 theta1)"), Ok(Ok(p)) if p.has_opaque()));
    // number literals of at most 100 digits
    assert!(matches!(canon(&"7".repeat(100)), Ok(Ok(_))));
    assert!(canon(&"7".repeat(101)).is_err());
    // powers of numbers up to 16,384 bits
    assert!(matches!(canon("2^64"), Ok(Ok(_))));
    assert!(too_large(canon(&format!("{}^64", "9".repeat(90)))));
    // parser nesting of 200 levels
    assert!(canon(&format!("{}a{}", "(".repeat(150), ")".repeat(150))).is_ok());
    assert!(canon(&format!("{}a{}", "(".repeat(250), ")".repeat(250))).is_err());
    // radicands up to 10^12
    assert!(matches!(canon("sqrt(999999999989)"), Ok(Ok(_))));
    assert!(too_large(canon("sqrt(1000000000039)")));
    // determinant blocks up to 16x16: a dense 17x17 block is refused
    let dense = |n: usize| {
        Matrix::from_fn(n, n, |r, c| {
            Poly::sym(&Symbol::constant(&format!("m{r}_{c}")))
        })
    };
    assert!(matches!(
        dense(17).det_factors(),
        Err(CasError::TooLarge(_))
    ));
    assert!(dense(3).det_factors().is_ok());
}

/// Direct use of the algebra in a long-lived host: `equal` and `display` release the atoms
/// they make, `released` releases what its closure made, and a value that escapes a release
/// never takes the meaning of the atom that reuses its slot.
#[test]
fn direct_use_of_the_algebra_stays_bounded_and_released_atoms_keep_no_meaning() {
    use codegen::cas::{atom_count, canonical, display, equal, print, released};
    use codegen::cas::{Symbol, SymbolTable};
    let parse = |s: &str| {
        // every name a constant: the names below are made up as they go
        let names = s
            .split(|c: char| !c.is_ascii_alphanumeric() && c != '_')
            .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic()))
            .filter(|w| !["sin", "cos", "sqrt"].contains(w))
            .map(Symbol::constant)
            .collect::<Vec<_>>();
        SymbolTable::with(&names).parse(s).unwrap()
    };
    let kept = canonical(&parse("kept_a * sin(kept_b)^2")).unwrap();
    let before = atom_count();
    for k in 0..20_000 {
        // distinct names and opaque atoms every time
        let a = parse(&format!("(x{k} + sqrt(y{k}))^2"));
        let b = parse(&format!("x{k}^2 + 2 x{k} sqrt(y{k}) + sqrt(y{k})^2"));
        assert_eq!(equal(&a, &b), Ok(true));
        let p = released(|| print::text(&display(&canonical(&a).unwrap()).unwrap()));
        assert!(p.contains(&format!("x_{k}")), "{p}");
    }
    assert_eq!(atom_count(), before, "no atom is kept");
    // the values made before keep their meaning
    assert_eq!(
        kept,
        canonical(&parse("kept_a (1 - cos(kept_b)^2)")).unwrap()
    );
    // a value that escapes `released` reads as released and aliases nothing
    let escaped = released(|| canonical(&parse("escaped + sin(gone)")).unwrap());
    assert_eq!(atom_count(), before);
    let fresh = canonical(&parse("other + sin(taken)")).unwrap();
    assert!(
        atom_count() > before,
        "the new atoms take the released slots"
    );
    assert_ne!(escaped, fresh);
    assert_ne!(escaped, canonical(&parse("escaped + sin(gone)")).unwrap());
    let text = print::text(&escaped.to_expr());
    assert!(text.contains("released_atom"), "{text}");
    // its square is not reduced by the live sine's rule (`s^2 -> 1 - c^2` of another atom)
    let sq = escaped.mul(&escaped);
    assert!(!print::text(&sq.to_expr()).contains("taken"));
}
