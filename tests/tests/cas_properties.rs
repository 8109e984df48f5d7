//! Property tests of the algebra on random expressions: the canonical form evaluates like the
//! original, identities give equal canonical forms, and printed text parses back.
#![forbid(unsafe_code)]

use codegen::cas::{canonical, equal, print, Expr, Symbol, SymbolTable};
use proptest::prelude::*;

fn symbols() -> Vec<Symbol> {
    vec![
        Symbol::constant("x"),
        Symbol::prismatic("L4"),
        Symbol::revolute("theta1"),
        Symbol::revolute("theta2"),
        Symbol::revolute("q3"),
    ]
}

fn table() -> SymbolTable {
    SymbolTable::with(&symbols())
}

/// `k1 theta1 + k2 theta2 + k3 q3 + r pi` with small integers and supported or unsupported
/// multiples of pi.
fn angle() -> impl Strategy<Value = Expr> {
    angle_with(vec![1, 2, 3, 4, 6, 5])
}

/// Angles whose sums and doubles keep the multiple of pi exact (denominators dividing 6).
fn exact_angle() -> impl Strategy<Value = Expr> {
    angle_with(vec![1, 2, 3, 6])
}

fn angle_with(denominators: Vec<i64>) -> impl Strategy<Value = Expr> {
    (
        -2i64..=2,
        -2i64..=2,
        -1i64..=1,
        -12i64..=12,
        prop::sample::select(denominators),
    )
        .prop_map(|(k1, k2, k3, n, d)| {
            let s = symbols();
            Expr::int(k1) * Expr::sym(&s[2])
                + Expr::int(k2) * Expr::sym(&s[3])
                + Expr::int(k3) * Expr::sym(&s[4])
                + Expr::rational(n, d) * Expr::pi()
        })
}

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        (-5i64..=5).prop_map(Expr::int),
        (-5i64..=5, 1i64..=4).prop_map(|(n, d)| Expr::rational(n, d)),
        (0usize..5).prop_map(|i| Expr::sym(&symbols()[i])),
        prop::sample::select(vec![2i64, 3, 6, 12]).prop_map(Expr::sqrt_int),
        angle().prop_map(|a| a.sin()),
        angle().prop_map(|a| a.cos()),
    ]
}

fn expr() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(3, 16, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::add_all),
            prop::collection::vec(inner.clone(), 2..3).prop_map(Expr::mul_all),
            (inner.clone(), 0i64..=2).prop_map(|(e, n)| e.pow(n)),
            inner.clone().prop_map(|e| -e),
            (inner.clone(), prop::sample::select(vec![2i64, -3, 5]))
                .prop_map(|(e, d)| { e.checked_div(&Expr::int(d)).unwrap_or(e) }),
            inner
                .clone()
                .prop_map(|e| e.checked_div(&Expr::sqrt_int(3)).unwrap_or(e)),
            (inner.clone(), angle()).prop_map(|(e, a)| e * a.sin()),
        ]
    })
}

fn point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, 5)
}

fn env(values: &[f64]) -> impl Fn(&Symbol) -> Option<f64> + '_ {
    move |s: &Symbol| symbols().iter().position(|x| x == s).map(|i| values[i])
}

proptest! {
    // Shrinking re-canonicalizes large expressions; bound its time so a failure reports fast.
    #![proptest_config(ProptestConfig { cases: 128, max_shrink_time: 20_000, ..ProptestConfig::default() })]

    #[test]
    fn canonical_form_evaluates_like_the_expression(e in expr(), p in point()) {
        let c = canonical(&e).unwrap();
        let direct = e.eval(&env(&p)).unwrap();
        let via = c.eval(&env(&p)).unwrap();
        prop_assert!((direct - via).abs() <= 1e-9 * (1.0 + direct.abs()),
            "{e}: {direct} vs {via}");
    }

    #[test]
    fn printed_text_parses_back_to_an_equal_expression(e in expr()) {
        let text = print::text(&e);
        let back = table().parse(&text).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        prop_assert_eq!(canonical(&back).unwrap(), canonical(&e).unwrap(), "{}", text);
    }

    #[test]
    fn displayed_form_is_equal_and_parses_back(e in expr()) {
        let c = canonical(&e).unwrap();
        let d = codegen::cas::display(&c).unwrap();
        prop_assert_eq!(canonical(&d).unwrap(), c.clone());
        let back = table().parse(&print::text(&d)).unwrap();
        prop_assert_eq!(canonical(&back).unwrap(), c);
    }

    #[test]
    fn angle_sum_identities(a in exact_angle(), b in exact_angle()) {
        let sum = (&a + &b).sin();
        let expanded = a.sin() * b.cos() + a.cos() * b.sin();
        prop_assert_eq!(equal(&sum, &expanded), Ok(true));
        let diff = (&a - &b).cos();
        let expanded = a.cos() * b.cos() + a.sin() * b.sin();
        prop_assert_eq!(equal(&diff, &expanded), Ok(true));
        let double = (Expr::int(2) * &a).cos();
        let expanded = Expr::one() - Expr::int(2) * a.sin().pow(2);
        prop_assert_eq!(equal(&double, &expanded), Ok(true));
        prop_assert_eq!(equal(&(a.sin().pow(2) + a.cos().pow(2)), &Expr::one()), Ok(true));
    }

    #[test]
    fn ring_identities(x in expr(), y in expr(), z in expr()) {
        // Keep the products within the algebra's size limits.
        let small = |e: &Expr| canonical(e).map(|p| p.len() <= 40).unwrap_or(false);
        prop_assume!(small(&x) && small(&y) && small(&z));
        prop_assert_eq!(equal(&(&x * &y), &(&y * &x)), Ok(true));
        prop_assert_eq!(equal(&(&x * &(&y + &z)), &(&x * &y + &x * &z)), Ok(true));
        let square = (&x + &y).pow(2);
        let expanded = x.pow(2) + Expr::int(2) * &x * &y + y.pow(2);
        prop_assert_eq!(equal(&square, &expanded), Ok(true));
        prop_assert_eq!(equal(&(&x - &x), &Expr::zero()), Ok(true));
    }

    #[test]
    fn unequal_expressions_are_told_apart(x in expr()) {
        // x + 1 differs from x, and the decision says so whenever x has no opaque atom.
        let shifted = &x + &Expr::one();
        if !canonical(&x).unwrap().has_opaque() {
            prop_assert_eq!(equal(&shifted, &x), Ok(false));
        }
    }
}
