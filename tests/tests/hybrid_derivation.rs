//! The article's hybrid manipulator derived from `generated/models/hybrid.dh`: leg
//! constraints, J_p, D, J_s and their determinants, against the appendix and Section 6.

use codegen::cas::{canonical, equal, print, Poly};
use codegen::model::{derive_mechanism, parse_declaration, Mechanism};
use tests::{article_table, entry, parse_fixture};

const MODEL: &str = include_str!("../../generated/models/hybrid.dh");

fn mechanism() -> Mechanism {
    let decl = parse_declaration(MODEL).unwrap();
    derive_mechanism(&decl.chains[0]).unwrap()
}

#[test]
fn jp_equals_appendix_a6() {
    let m = mechanism();
    let t = article_table();
    let a6 = parse_fixture(include_str!("../fixtures/paper/a6.txt"), &t).unwrap();
    let mut mismatches = Vec::new();
    for r in 0..6 {
        for c in 0..6 {
            let name = format!("jp{}{}", r + 1, c + 1);
            let derived = m.jp.get(r, c);
            let printed = a6.iter().find(|(n, _)| *n == name).map(|(_, e)| canonical(e).unwrap());
            match printed {
                Some(p) if &p != derived => mismatches.push(format!(
                    "{name}: printed {} derived {}",
                    print::text(&p.to_expr()),
                    print::text(&derived.to_expr())
                )),
                Some(_) => {}
                None => {
                    // Entries the appendix does not list are the structural 0s and 1s of Eq. 74.
                    let structural = if (r, c) == (0, 1) || (r, c) == (3, 5) { Poly::one() } else { Poly::zero() };
                    if derived != &structural && !matches!((r, c), (1, 0..=1) | (2, 0..=2) | (4, 3..=5) | (5, 3..=5)) {
                        mismatches.push(format!("{name}: expected {}", structural.to_expr()));
                    }
                }
            }
        }
    }
    assert!(mismatches.is_empty(), "{mismatches:#?}");
    let _ = entry;
}

#[test]
fn d_is_diag_of_the_actives() {
    let m = mechanism();
    let t = article_table();
    let want = ["1", "L2", "L3", "1", "L5", "L6"];
    for (k, w) in want.iter().enumerate() {
        assert_eq!(equal(&m.d[k].to_expr(), &t.parse(w).unwrap()), Ok(true), "D{k}");
    }
}

#[test]
fn determinants_eq_75_82_93() {
    let m = mechanism();
    let t = article_table();
    // Eq. 93: det(J_s) = L4^2 sin(theta2) cos(theta5)
    assert_eq!(m.det_js.product(), canonical(&t.parse("L4^2 s2 c5").unwrap()).unwrap());
    // Eq. 75: det(J_p) = jp21 jp33 (jp64 jp55 - jp54 jp65), with Eq. 82 for the bracket
    let jp = &m.jp;
    let bracket = jp.get(5, 3).mul(jp.get(4, 4)).sub(&jp.get(4, 3).mul(jp.get(5, 4)));
    let eq75 = jp.get(1, 0).mul(jp.get(2, 2)).mul(&bracket);
    assert_eq!(m.det_jp.product(), eq75);
    let eq82 = canonical(&t.parse("-(3√3/2) (h1 - h2)^2 L4^2 c5^2 s4").unwrap()).unwrap();
    assert_eq!(bracket, eq82);
    insta::assert_snapshot!(
        "hybrid_determinants",
        format!(
            "det J_p = {}\ndet J_s = {}\ndet D = {}\n",
            print::text(&m.det_jp.to_expr()),
            print::text(&m.det_js.to_expr()),
            print::text(&m.det_d.to_expr())
        )
    );
}
