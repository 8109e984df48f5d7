//! T = T1 C_u^l T2 of Tables I and II, built with the algebra, against the appendix (A3-A4).
#![forbid(unsafe_code)]

use article::article::{transforms, Symbols};
use codegen::cas::{canonical, display, equal, print};
use tests::{article_table, entry, parse_fixture};

const A3_A4: &str = include_str!("../fixtures/paper/a3_a4.txt");

#[test]
fn derived_transform_equals_appendix_a3_a4_exactly() {
    let s = Symbols::new();
    let (_, _, t) = transforms(&s).unwrap();
    let printed = parse_fixture(A3_A4, &article_table()).unwrap();
    for r in 0..3 {
        for c in 0..4 {
            let name = format!("t{}{}", r + 1, c + 1);
            let expected = canonical(entry(&printed, &name)).unwrap();
            assert_eq!(
                t.get(r, c),
                &expected,
                "{name}: derived {} but the appendix prints {}",
                t.get(r, c).to_expr(),
                expected.to_expr()
            );
        }
    }
    // The last row is [0, 0, 0, 1].
    for c in 0..3 {
        assert!(t.get(3, c).is_zero());
    }
    assert!(t.get(3, 3).is_one());
}

#[test]
fn orientation_depends_only_on_the_lower_mechanism() {
    let s = Symbols::new();
    let (_, _, t) = transforms(&s).unwrap();
    for r in 0..3 {
        for c in 0..3 {
            for upper in [&s.theta[3], &s.theta[4], &s.l[3]] {
                assert!(
                    !t.get(r, c).involves(upper),
                    "t{}{} involves {upper}",
                    r + 1,
                    c + 1
                );
            }
        }
    }
}

#[test]
fn t2_is_a_pure_translation_eq_57() {
    let s = Symbols::new();
    let (_, t2, _) = transforms(&s).unwrap();
    let table = article_table();
    let expect = [
        "1", "0", "0", "L4 c4 c5", "0", "1", "0", "L4 s4 c5", "0", "0", "1", "L4 s5",
    ];
    for (k, src) in expect.iter().enumerate() {
        let e = table.parse(src).unwrap();
        assert_eq!(
            t2.get(k / 4, k % 4),
            &canonical(&e).unwrap(),
            "entry {k} of T2"
        );
    }
}

#[test]
fn displayed_transform_is_equal_to_the_derivation() {
    let s = Symbols::new();
    let (_, _, t) = transforms(&s).unwrap();
    let mut text = String::new();
    let table = article_table();
    for r in 0..3 {
        for c in 0..4 {
            let d = display(t.get(r, c)).unwrap();
            // The printed text parses back to the same canonical form.
            let back = table.parse(&print::text(&d)).unwrap();
            assert!(equal(&back, &t.get(r, c).to_expr()).unwrap());
            text.push_str(&format!("t{}{} = {}\n", r + 1, c + 1, print::text(&d)));
        }
    }
    insta::assert_snapshot!("article_transform_text", text);
}
