//! The factorizer on polynomials with known factors, and Eq. 82 from the article's J_p.
#![forbid(unsafe_code)]

use codegen::cas::{canonical, factor, gcd, number, print, Poly, Symbol, SymbolTable};
use proptest::prelude::*;
use tests::{article_table, entry, factor_texts, parse_fixture};

const A6: &str = include_str!("../fixtures/paper/a6.txt");

fn poly(t: &SymbolTable, s: &str) -> Poly {
    canonical(&t.parse(s).unwrap()).unwrap()
}

fn sorted(items: &[(&str, u32)]) -> Vec<(String, u32)> {
    let mut v: Vec<(String, u32)> = items.iter().map(|(s, e)| (s.to_string(), *e)).collect();
    v.sort();
    v
}

#[test]
fn repeated_factors_come_back() {
    let t = article_table();
    let p = poly(&t, "(h1 - h2)^2 L4^2 c5^2 s4");
    let f = factor(&p).unwrap();
    assert_eq!(f.product(), p);
    assert_eq!(f.unit, number::int(1));
    assert_eq!(
        factor_texts(&f),
        sorted(&[("h_1 - h_2", 2), ("L_4", 2), ("c_5", 2), ("s_4", 1)])
    );
}

#[test]
fn content_and_square_free_parts() {
    let t = article_table();
    // numeric content 6, monomial content h1 L4, square-free parts (b2 + b3x)^3 (L1 - h2)
    let p = poly(&t, "-6 h1 L4 (b2 + b3x)^3 (L1 - h2)");
    let f = factor(&p).unwrap();
    assert_eq!(f.product(), p);
    assert_eq!(f.unit, number::int(-6));
    assert!(f.contains(&poly(&t, "b2 + b3x")));
    assert!(f.contains(&poly(&t, "L1 - h2")));
    assert_eq!(
        f.factors
            .iter()
            .find(|(g, _)| *g == poly(&t, "b2 + b3x"))
            .map(|x| x.1),
        Some(3)
    );
    // Zero and constants.
    assert_eq!(factor(&Poly::zero()).unwrap().unit, number::int(0));
    assert!(factor(&Poly::int(-4)).unwrap().factors.is_empty());
}

#[test]
fn multivariate_gcd() {
    let t = article_table();
    let g = gcd(
        &poly(&t, "(h1 - h2)^2 (L1 + b2) c5"),
        &poly(&t, "(h1 - h2) (L1 + b2)^3 s4"),
    )
    .unwrap();
    assert_eq!(g, poly(&t, "(h1 - h2) (L1 + b2)"));
    assert!(gcd(&poly(&t, "h1 + 1"), &poly(&t, "h1 - 1"))
        .unwrap()
        .is_one());
    let g = gcd(&poly(&t, "b2^2 - h1^2"), &poly(&t, "b2^2 + 2 b2 h1 + h1^2")).unwrap();
    assert_eq!(g, poly(&t, "b2 + h1"));
}

#[test]
fn eq_82_from_the_printed_jp_entries() {
    let t = article_table();
    let jp = parse_fixture(A6, &t).unwrap();
    let e = entry(&jp, "jp64") * entry(&jp, "jp55") - entry(&jp, "jp54") * entry(&jp, "jp65");
    let p = canonical(&e).unwrap();
    let expected = poly(&t, "-(3√3/2) (h1 - h2)^2 L4^2 cos(theta5)^2 sin(theta4)");
    assert_eq!(p, expected);
    let f = factor(&p).unwrap();
    assert_eq!(f.product(), p);
    assert_eq!(f.unit, number::ratio(-3, 2));
    assert_eq!(
        factor_texts(&f),
        sorted(&[
            ("√3", 1),
            ("h_1 - h_2", 2),
            ("L_4", 2),
            ("c_5", 2),
            ("s_4", 1)
        ])
    );
    insta::assert_snapshot!("eq_82_factored", print::text(&f.to_expr()));
}

fn atoms() -> Vec<Poly> {
    ["h1", "h2", "L4", "b2"]
        .iter()
        .map(|n| Poly::sym(&Symbol::constant(n)))
        .chain([Poly::cos_of(&Symbol::revolute("theta1"))])
        .collect()
}

/// A random polynomial of low degree in the atoms above.
fn small_poly() -> impl Strategy<Value = Poly> {
    prop::collection::vec((-3i64..=3, prop::collection::vec(0u32..=2, 5)), 1..4).prop_map(|terms| {
        let a = atoms();
        terms.iter().fold(Poly::zero(), |acc, (c, exps)| {
            let mut t = Poly::int(*c);
            for (k, e) in exps.iter().enumerate() {
                for _ in 0..*e {
                    t = t.mul(&a[k]);
                }
            }
            acc.add(&t)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, max_shrink_time: 20_000, ..ProptestConfig::default() })]

    /// Products of random factors, some repeated, factor back to a product equal to the input
    /// in which every factor of the input divides.
    #[test]
    fn random_products_factor_back(f in small_poly(), g in small_poly(), k in 1u32..=2) {
        let p = f.pow(k).unwrap().mul(&g);
        let fac = factor(&p).unwrap();
        prop_assert_eq!(fac.product(), p.clone());
        if !f.is_constant() && !p.is_zero() {
            // f^k divides p, so gcd(p, f^k) is f^k up to a constant.
            let fk = f.pow(k).unwrap();
            let g = gcd(&p, &fk).unwrap();
            prop_assert!(fk.div_exact(&g).is_some_and(|q| q.is_constant()));
        }
    }
}

/// A product a random search found (`f^2 g`, 18 terms in five atoms) whose square-free
/// decomposition ran past the factoring budget: the gcd with a derivative swelled in the
/// remainder sequences and the heuristic gcd's numbers grew past its limit. The modular gcd
/// finds it.
#[test]
fn a_random_square_whose_gcd_swelled_factors() {
    let t = article_table();
    let f = poly(&t, "-3 h1^2 h2^2 L4^2 - h1^2 h2^2 b2 c1 - 3 L4 b2^2 c1");
    let g = poly(&t, "-1 + 3 h1^2 c1^2 - 3 h2^2 L4^2 b2^2 c1");
    let p = f.pow(2).unwrap().mul(&g);
    let fac = factor(&p).unwrap();
    assert_eq!(fac.product(), p);
    let exponents: Vec<u32> = fac.factors.iter().map(|(_, e)| *e).collect();
    assert_eq!(fac.factors.len(), 2, "{:?}", fac.factors);
    assert!(exponents.contains(&2) && exponents.contains(&1));
    let squared = &fac.factors.iter().find(|(_, e)| *e == 2).unwrap().0;
    assert!(f.div_exact(squared).is_some_and(|q| q.is_constant()));
}

/// A product a random search found (`f^2 g`, 27 terms in five atoms) that once ran past the
/// factoring budget.
#[test]
fn a_random_product_that_ran_past_the_budget_factors() {
    let t = article_table();
    let f = poly(&t, "3 h1^2 h2 L4 c1 - 2 h1^2 L4^2 b2^2 c1 + 2 h2^2 L4^2 b2");
    let g = poly(
        &t,
        "-3 h1 h2^2 L4 b2^2 c1^2 - 2 h1 h2^2 b2^2 c1 + 3 h1^2 h2 L4^2 b2^2",
    );
    let p = f.pow(2).unwrap().mul(&g);
    let fac = factor(&p).unwrap();
    assert_eq!(fac.product(), p);
    let fk = f.pow(2).unwrap();
    let d = gcd(&p, &fk).unwrap();
    assert!(fk.div_exact(&d).is_some_and(|q| q.is_constant()));
}
