//! Exact results of the algebra: identities, exact values, radicals, derivatives,
//! collecting, determinants and the equality decision.
#![forbid(unsafe_code)]

use codegen::cas::{
    canonical, collect, equal, time_derivative, CasError, Expr, Matrix, Poly, Symbol, SymbolTable,
};

fn table() -> SymbolTable {
    SymbolTable::with(&[
        Symbol::revolute("theta1"),
        Symbol::revolute("theta2"),
        Symbol::revolute("theta3"),
        Symbol::revolute("q1"),
        Symbol::prismatic("L4"),
        Symbol::constant("a"),
        Symbol::constant("b"),
        Symbol::constant("x"),
    ])
}

fn eq(a: &str, b: &str) -> Result<bool, CasError> {
    let t = table();
    equal(&t.parse(a).unwrap(), &t.parse(b).unwrap())
}

#[test]
fn pythagorean_identity() {
    assert_eq!(eq("sin(theta1)^2 + cos(theta1)^2", "1"), Ok(true));
    assert_eq!(eq("s1^4 + 2 s1^2 c1^2 + c1^4", "1"), Ok(true));
    assert_eq!(eq("s1^2", "1 - c1^2"), Ok(true));
    assert_eq!(eq("s1^2", "1 + c1^2"), Ok(false));
}

#[test]
fn angle_sums_and_multiples() {
    assert_eq!(eq("sin(theta1 + theta2)", "s1 c2 + c1 s2"), Ok(true));
    assert_eq!(eq("cos(theta1 - theta2)", "c1 c2 + s1 s2"), Ok(true));
    assert_eq!(eq("cos(2 theta1)", "1 - 2 s1^2"), Ok(true));
    assert_eq!(eq("sin(3 theta1)", "3 s1 - 4 s1^3"), Ok(true));
    assert_eq!(eq("cos(-theta3)", "c3"), Ok(true));
    assert_eq!(eq("sin(-theta3)", "-s3"), Ok(true));
    assert_eq!(
        eq(
            "cos(theta1 + theta2 + theta3)",
            "c1 c2 c3 - c1 s2 s3 - s1 c2 s3 - s1 s2 c3"
        ),
        Ok(true)
    );
    assert_eq!(eq("sin(theta1 + theta2)", "s1 c2 - c1 s2"), Ok(false));
}

#[test]
fn exact_values_at_multiples_of_pi() {
    let cases = [
        ("cos(0)", "1"),
        ("sin(pi)", "0"),
        ("cos(pi)", "-1"),
        ("sin(pi/2)", "1"),
        ("cos(pi/2)", "0"),
        ("cos(pi/3)", "1/2"),
        ("sin(pi/3)", "√3/2"),
        ("cos(pi/4)", "√2/2"),
        ("sin(pi/4)", "1/√2"),
        ("cos(pi/6)", "sqrt(3)/2"),
        ("sin(pi/6)", "1/2"),
        ("cos(2 pi/3)", "-1/2"),
        ("sin(5 pi/6)", "1/2"),
        ("cos(7 pi/4)", "√2/2"),
        ("sin(-pi/3)", "-√3/2"),
        ("cos(13 pi/6)", "√3/2"),
        ("sin(q1 - pi/2)", "-cos(q1)"),
        ("cos(q1 + pi)", "-cos(q1)"),
    ];
    for (a, b) in cases {
        assert_eq!(eq(a, b), Ok(true), "{a} = {b}");
    }
    // Every supported multiple agrees with f64.
    for k in -24..=24 {
        for d in [1, 2, 3, 4, 6] {
            let e = (Expr::pi() * Expr::rational(k, d)).cos();
            let exact = canonical(&e).unwrap();
            assert!(!exact.has_opaque(), "cos({k} pi/{d}) is exact");
            let v = exact.eval(&|_| None).unwrap();
            let f = (k as f64 * std::f64::consts::PI / d as f64).cos();
            assert!((v - f).abs() < 1e-13, "cos({k} pi/{d})");
        }
    }
}

#[test]
fn radicals_reduce_to_primes() {
    assert_eq!(eq("√2 √3", "√6"), Ok(true));
    assert_eq!(eq("sqrt(12)", "2 √3"), Ok(true));
    assert_eq!(eq("√3^2", "3"), Ok(true));
    assert_eq!(eq("sqrt(3/4)", "√3/2"), Ok(true));
    assert_eq!(eq("(1 + √2)^2", "3 + 2√2"), Ok(true));
    assert_eq!(eq("√2", "√3"), Ok(false));
    assert!(matches!(
        eq("sqrt(-1)", "0"),
        Err(CasError::SqrtOfNegative(_))
    ));
}

#[test]
fn equality_outside_the_class_is_reported_not_guessed() {
    // Equal canonical forms prove equality even with opaque atoms.
    assert_eq!(eq("atan2(a, b) + x", "x + atan2(a, b)"), Ok(true));
    // Different opaque atoms cannot be told apart: an error, not `false`.
    assert!(matches!(
        eq("sqrt(x^2)", "x"),
        Err(CasError::Undecidable(_))
    ));
    assert!(matches!(
        eq("cos(pi/5)", "(1 + √5)/4"),
        Err(CasError::Undecidable(_))
    ));
    // Unsupported multiples of pi are still one atom per angle.
    assert_eq!(eq("cos(-6 pi/5)", "cos(4 pi/5)"), Ok(true));
    assert_eq!(eq("sin(pi/5 + 2 pi)", "sin(pi/5)"), Ok(true));
    assert!(matches!(
        eq("1/(a + b)", "0"),
        Err(CasError::Undecidable(_))
    ));
    assert!(matches!(
        eq("1/(a - a)", "0"),
        Err(CasError::DivisionByZero)
    ));
}

#[test]
fn partial_and_time_derivatives() {
    let t = table();
    let th1 = t.get("theta1").unwrap().clone();
    let l4 = t.get("L4").unwrap().clone();
    let p = canonical(&t.parse("L4^2 s1 c1 + a L4").unwrap()).unwrap();
    let d = p.diff(&th1).unwrap();
    assert_eq!(
        d,
        canonical(&t.parse("L4^2 (c1^2 - s1^2)").unwrap()).unwrap()
    );
    let dl = p.diff(&l4).unwrap();
    assert_eq!(dl, canonical(&t.parse("2 L4 s1 c1 + a").unwrap()).unwrap());
    // d/dt with theta1 and L4 varying: the chain rule with the rate symbols.
    let dt = time_derivative(&p, &[th1.clone(), l4.clone()]).unwrap();
    let th1_dot = Poly::sym(&th1.rate());
    let l4_dot = Poly::sym(&l4.rate());
    assert_eq!(dt, d.mul(&th1_dot).add(&dl.mul(&l4_dot)));
    // Parameters do not vary: a constant-only polynomial has a zero time derivative.
    let c = canonical(&t.parse("a^2 + 3 b").unwrap()).unwrap();
    assert!(time_derivative(&c, &[th1.clone(), l4]).unwrap().is_zero());
    // The derivative of an opaque atom is not in the class.
    let o = canonical(&t.parse("atan2(s1, c1)").unwrap()).unwrap();
    assert!(matches!(o.diff(&th1), Err(CasError::Unsupported(_))));
}

#[test]
fn collecting_a_constraint() {
    let t = table();
    let th1 = t.get("theta1").unwrap().clone();
    let p = canonical(&t.parse("(a c2 + 2) c1 - b s1 s2 + a^2 - x").unwrap()).unwrap();
    let got = collect(&p, &[Poly::cos_of(&th1), Poly::sin_of(&th1), Poly::one()]).unwrap();
    let want = ["a c2 + 2", "-b s2", "a^2 - x"];
    for (k, w) in want.iter().enumerate() {
        assert_eq!(
            got.coefficients[k],
            canonical(&t.parse(w).unwrap()).unwrap()
        );
    }
    assert_eq!(got.recombine(), p);
    // A term that fits none of the monomials is an error, not dropped.
    let q = canonical(&t.parse("c1^2 + s1").unwrap()).unwrap();
    assert!(matches!(
        collect(&q, &[Poly::cos_of(&th1), Poly::sin_of(&th1), Poly::one()]),
        Err(CasError::NotCollectable(_))
    ));
}

fn matrix(rows: usize, cols: usize, entries: &[&str]) -> Matrix {
    let t = table();
    let exprs: Vec<Expr> = entries.iter().map(|s| t.parse(s).unwrap()).collect();
    Matrix::from_exprs(rows, cols, &exprs).unwrap()
}

#[test]
fn determinant_uses_the_block_structure() {
    // A permuted block-triangular matrix: blocks {a}, {[c1, -s1],[s1, c1]} and {x}.
    let m = matrix(
        4,
        4,
        &[
            "0", "c1", "-s1", "0", //
            "a", "b", "x", "7", //
            "0", "s1", "c1", "0", //
            "0", "a b", "0", "x",
        ],
    );
    let bs = m.block_structure().unwrap().unwrap();
    let mut sizes: Vec<usize> = bs.blocks.iter().map(|(r, _)| r.len()).collect();
    sizes.sort();
    assert_eq!(sizes, vec![1, 1, 2]);
    let det = m.det().unwrap();
    // Independent check: plain cofactor expansion of the same matrix.
    assert_eq!(det, cofactor_det(&m));
    // c1^2 + s1^2 reduces to 1 inside the 2x2 block: det = -a x (up to the permutation sign).
    let t = table();
    assert_eq!(det, canonical(&t.parse("-a x").unwrap()).unwrap());
    let f = m.det_factors().unwrap();
    assert_eq!(f.product(), det);
    assert_eq!(f.factors.len(), 2);
    // A structurally singular matrix has determinant zero.
    let z = matrix(2, 2, &["a", "b", "0", "0"]);
    assert!(z.block_structure().unwrap().is_none());
    assert!(z.det().unwrap().is_zero());
    // Non-square input is a shape error.
    assert!(matches!(
        matrix(1, 2, &["a", "b"]).det(),
        Err(CasError::Shape(_))
    ));
}

fn cofactor_det(m: &Matrix) -> Poly {
    let n = m.rows();
    if n == 1 {
        return m.get(0, 0).clone();
    }
    let mut acc = Poly::zero();
    for c in 0..n {
        let minor = Matrix::from_fn(n - 1, n - 1, |r, k| {
            m.get(r + 1, if k < c { k } else { k + 1 }).clone()
        });
        let t = m.get(0, c).mul(&cofactor_det(&minor));
        acc = if c % 2 == 0 { acc.add(&t) } else { acc.sub(&t) };
    }
    acc
}

#[test]
fn matrix_operations() {
    let a = matrix(2, 3, &["1", "a", "0", "b", "0", "x"]);
    let b = matrix(3, 2, &["c1", "0", "s1", "1", "0", "a"]);
    let ab = a.mul(&b).unwrap();
    assert_eq!(ab, matrix(2, 2, &["c1 + a s1", "a", "b c1", "a x"]));
    assert_eq!(a.transpose().transpose(), a);
    assert_eq!(a.transpose().get(2, 1), a.get(1, 2));
    assert_eq!(
        a.block(0, 1, 2, 2).unwrap(),
        matrix(2, 2, &["a", "0", "0", "x"])
    );
    assert!(matches!(a.block(1, 1, 2, 2), Err(CasError::Shape(_))));
    assert!(matches!(a.mul(&a), Err(CasError::Shape(_))));
}

#[test]
fn resource_limits_are_errors() {
    let t = table();
    let sum = |prefix: &str| {
        Expr::add_all((0..4000).map(|i| Expr::sym(&Symbol::constant(&format!("{prefix}{i}")))))
    };
    let big = sum("u") * sum("v");
    assert!(matches!(canonical(&big), Err(CasError::TooLarge(_))));
    let deep = t.parse("(a + b + x + L4 + c1 + c2 + c3 + q1)^64").unwrap();
    assert!(matches!(canonical(&deep), Err(CasError::TooLarge(_))));
    assert!(t.parse("a^100000").is_err());
    assert!(matches!(
        canonical(&t.parse("sqrt(1000000000000000000000)").unwrap()),
        Err(CasError::TooLarge(_))
    ));
}

#[test]
fn parse_errors_give_position_and_expectation() {
    let t = table();
    let cases = [
        (
            "a + ",
            1,
            5,
            "expected a number, a name or `(`, found the end of the input",
        ),
        ("a + foo", 1, 5, "unknown symbol `foo`"),
        ("(a + b", 1, 7, "expected `)`, found the end of the input"),
        ("a ^ b", 1, 5, "expected an integer exponent, found `b`"),
        ("frob(a)", 1, 1, "unknown function `frob`"),
        ("atan2(a)", 1, 1, "`atan2` takes 2 arguments, found 1"),
        ("a +\n  b $", 2, 5, "unexpected character `$`"),
        ("a / 0", 1, 5, "division by zero"),
        ("a ^ 1000", 1, 5, "the exponent exceeds the limit of 64"),
        ("1.2.3", 1, 4, "a number has two decimal points"),
        (
            "a b)",
            1,
            4,
            "expected an operator or the end of the input, found `)`",
        ),
    ];
    for (src, line, column, message) in cases {
        let err = t.parse(src).unwrap_err();
        assert_eq!((err.line, err.column), (line, column), "{src:?}: {err}");
        assert!(err.message.starts_with(message), "{src:?}: {}", err.message);
    }
    let deep = format!("{}a{}", "(".repeat(500), ")".repeat(500));
    assert!(t.parse(&deep).unwrap_err().message.contains("nests deeper"));
}

#[test]
fn article_notation_is_accepted() {
    let same = [
        ("θ_1 + theta_2", "theta1 + theta2"),
        ("c_1 s_2", "cos(theta1) sin(theta2)"),
        ("3√3/2 a", "3 * sqrt(3) * a / 2"),
        ("L4^2 − 0.5", "L4 * L4 - 1/2"),
        ("2(a + b)", "2a + 2b"),
        ("π/2", "pi / 2"),
        ("a·b", "a b"),
        ("1e-3 x", "x/1000"),
    ];
    for (a, b) in same {
        assert_eq!(eq(a, b), Ok(true), "{a} = {b}");
    }
}

#[test]
fn latex_and_text_printers() {
    use codegen::cas::{display, print};
    let t = table();
    let p = canonical(&t.parse("-(3√3/2) (a - b)^2 L4^2 c2^2 s1").unwrap()).unwrap();
    let d = display(&p).unwrap();
    assert_eq!(canonical(&d).unwrap(), p);
    assert_eq!(print::text(&d), "-(3√3/2)(a - b)^2 L_4^2 s_1 c_2^2");
    assert_eq!(
        print::latex(&d),
        "-\\frac{3\\sqrt{3}}{2} \\left(a - b\\right)^{2} L_{4}^{2} s_{1} c_{2}^{2}"
    );
    let r = Expr::sym(&Symbol::revolute("theta2").rate());
    assert_eq!(print::latex(&r), "\\dot{\\theta}_{2}");
    assert_eq!(
        print::text(&t.parse("cos(theta1 + theta2)").unwrap()),
        "cos(θ_1 + θ_2)"
    );
}

#[test]
fn unused_interned_nodes_are_released() {
    use codegen::cas::{Expr, Symbol};
    Expr::release_unused();
    let before = Expr::interned_count();
    {
        let x = Expr::sym(&Symbol::constant("release_probe"));
        let _big = (0..50).fold(x.clone(), |acc, k| acc * (x.clone() + Expr::int(k)));
        assert!(Expr::interned_count() > before + 50);
    }
    Expr::release_unused();
    assert!(
        Expr::interned_count() <= before,
        "{} > {before}",
        Expr::interned_count()
    );
}

#[test]
fn a_computation_past_its_work_budget_is_refused() {
    use codegen::cas::{canonical, limits, CasError, Expr, Symbol};
    // (x1 + ... + x16)^6 has 54,264 terms: far more work than one expression may take
    let sum = (1..=16).fold(Expr::zero(), |acc, k| {
        acc + Expr::sym(&Symbol::constant(&format!("x{k}")))
    });
    match canonical(&sum.pow(6)) {
        Err(CasError::TooLarge(m)) => assert!(m.contains("budget"), "{m}"),
        other => panic!("expected TooLarge, got {:?}", other.map(|p| p.len())),
    }
    // the same computation within a budget that suffices succeeds, and the budget nests
    let small = (1..=3).fold(Expr::zero(), |acc, k| {
        acc + Expr::sym(&Symbol::constant(&format!("y{k}")))
    });
    let p = limits::with_work_limit(1_000, || canonical(&small.pow(3))).unwrap();
    assert_eq!(p.len(), 10);
    assert!(matches!(
        limits::with_work_limit(5, || canonical(&small.pow(3))),
        Err(CasError::TooLarge(_))
    ));
}

/// A product of more term products than the sorted path takes (2^16) merges in a map as it
/// goes; it equals the sum of two products small enough to be sorted, term for term, with the
/// sines reduced alike.
#[test]
fn a_large_product_merges_as_the_small_ones_do() {
    let sum = |prefix: &str, n: usize| {
        (0..n).fold(Poly::zero(), |acc, k| {
            let s = Symbol::revolute(&format!("{prefix}{k}"));
            // sin^2 terms, so that the reduction s^2 -> 1 - c^2 runs in both paths
            acc.add(&Poly::sin_of(&s).mul(&Poly::sin_of(&s)))
                .add(&Poly::sym(&Symbol::constant(&format!("{prefix}c{k}"))))
        })
    };
    let p = sum("u", 150); // 300 terms
    let (q1, q2) = (sum("v", 60), sum("w", 60)); // 120 terms each
    let q = q1.add(&q2);
    assert!(p.len() * q.len() > 1 << 16 && p.len() * q1.len() < 1 << 16);
    let whole = p.mul(&q);
    let parts = p.mul(&q1).add(&p.mul(&q2));
    assert_eq!(whole, parts);
    assert!(whole.terms().windows(2).all(|w| w[0].0 < w[1].0));
}
