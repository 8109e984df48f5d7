//! Factoring in the ring of trigonometric polynomials (`c^2 + s^2 = 1`): the determinants of
//! the model arms split into their singularities, hand-picked cases that need the relation, and
//! random products that factor back into proved irreducibles.
#![forbid(unsafe_code)]

use codegen::cas::{
    canonical, factor, factor_trig, factor_trig_within, print, CasError, Factorization, Poly,
    Symbol, SymbolTable, TRIG_FACTOR_WORK,
};
use codegen::model::{derive_chain, parse_declaration};
use proptest::prelude::*;
use tests::factor_texts;

fn table() -> SymbolTable {
    let mut symbols: Vec<Symbol> = (1..=6)
        .map(|k| Symbol::revolute(&format!("q{k}")))
        .collect();
    for name in ["a1", "a2", "a3", "d1", "d4", "d5", "d6", "b", "r"] {
        symbols.push(Symbol::constant(name));
    }
    SymbolTable::with(&symbols)
}

fn poly(src: &str) -> Poly {
    canonical(&table().parse(src).unwrap()).unwrap()
}

/// The expected factors, each normalized as `factor_trig` normalizes a lone factor.
fn expected(items: &[(&str, u32)]) -> Vec<(String, u32)> {
    let mut v: Vec<(String, u32)> = items
        .iter()
        .map(|(s, e)| {
            let f = factor_trig(&poly(s)).unwrap();
            assert_eq!(f.factors.len(), 1, "{s} is one factor");
            (print::text(&f.factors[0].0.to_expr()), *e)
        })
        .collect();
    v.sort();
    v
}

fn det_factors(model: &str) -> Factorization {
    let decl = parse_declaration(model).unwrap();
    derive_chain(&decl.chains[0]).unwrap().det_factors.unwrap()
}

#[test]
fn the_jaco_determinant_is_irreducible_over_the_field_of_its_radical() {
    // 60 degree twists put sqrt(3) into it: its large factor is proved irreducible over
    // Q(sqrt(3)) by the images of its norm, not only with sqrt(3) as an indeterminate
    let jaco = det_factors(include_str!("../benches/models/jaco.dh"));
    assert!(jaco.proved);
    assert_eq!(jaco.factors.len(), 2, "D_2 and one factor");
    assert!(jaco
        .factors
        .iter()
        .any(|(f, _)| print::text(&f.to_expr()).contains('√')));
}

#[test]
fn the_model_arms_split_into_their_singularities() {
    let elbow = "a3 sin(q3) + d4 cos(q3)";
    let puma = det_factors(include_str!("../../generated/models/puma560.dh"));
    assert!(puma.proved);
    assert_eq!(
        factor_texts(&puma),
        expected(&[
            ("a2", 1),
            (elbow, 1),
            // the shoulder: the wrist centre's distance from the first axis
            ("a2 cos(q2) + a3 cos(q2 + q3) - d4 sin(q2 + q3)", 1),
            ("sin(q5)", 1),
        ])
    );
    let kr5 = det_factors(include_str!("../../generated/models/kr5.dh"));
    assert!(kr5.proved);
    assert_eq!(
        factor_texts(&kr5),
        expected(&[
            ("a2", 1),
            (elbow, 1),
            ("a1 + a2 cos(q2) + a3 cos(q2 - q3) + d4 sin(q2 - q3)", 1),
            ("sin(q5)", 1),
        ])
    );
    for model in [
        include_str!("../../generated/models/ur5.dh"),
        include_str!("../../generated/models/ur3.dh"),
        include_str!("../../generated/models/ur10.dh"),
    ] {
        let ur = det_factors(model);
        assert!(ur.proved);
        assert_eq!(
            factor_texts(&ur),
            expected(&[
                ("a2", 1),
                ("a3", 1),
                // the elbow
                ("sin(q3)", 1),
                // the wrist centre over the first axis
                ("a2 cos(q2) + a3 cos(q2 + q3) + d5 sin(q2 + q3 + q4)", 1),
                ("sin(q5)", 1),
            ])
        );
    }
}

#[test]
fn factorizations_that_need_the_relation() {
    let cases: &[(&str, &[(&str, u32)])] = &[
        // cos 2q = (c - s)(c + s)
        (
            "cos(q1)^2 - sin(q1)^2",
            &[("cos(q1) - sin(q1)", 1), ("cos(q1) + sin(q1)", 1)],
        ),
        // s^2 stays a square of one factor, not (1 - c)(1 + c)
        ("sin(q1)^2", &[("sin(q1)", 2)]),
        ("1 - cos(q1)", &[("1 - cos(q1)", 1)]),
        (
            "cos(q1)^2 - 1/4",
            &[("2 cos(q1) - 1", 1), ("2 cos(q1) + 1", 1)],
        ),
        // a sum of angles is irreducible; a product of two splits
        ("cos(q1 + q2)", &[("cos(q1 + q2)", 1)]),
        (
            "cos(q1 + q2) cos(q1 - q2)",
            &[("cos(q1 + q2)", 1), ("cos(q1 - q2)", 1)],
        ),
        (
            "(a2 cos(q1) + a3 sin(q1))^2 (b - cos(q2 + q3)) sin(q2)",
            &[
                ("a2 cos(q1) + a3 sin(q1)", 2),
                ("b - cos(q2 + q3)", 1),
                ("sin(q2)", 1),
            ],
        ),
        // same support, degree three and more in every variable of the half-angle image
        (
            "(b^2 + cos(q1) cos(q2)) (b cos(q2) - cos(q1))",
            &[("b^2 + cos(q1) cos(q2)", 1), ("b cos(q2) - cos(q1)", 1)],
        ),
        (
            "(b^2 + cos(q1) cos(q2)) (b^3 - cos(q1) sin(q2)) (b - 1)",
            &[
                ("b^2 + cos(q1) cos(q2)", 1),
                ("b^3 - cos(q1) sin(q2)", 1),
                ("b - 1", 1),
            ],
        ),
        // the substitution's own content (1 + t^2 divides the images of 1 + t1^2 and 1 + t2^2)
        (
            "(b - sin(q1) sin(q2)) (cos(q1) - cos(q2) - b^2)",
            &[("b - sin(q1) sin(q2)", 1), ("cos(q1) - cos(q2) - b^2", 1)],
        ),
        // over Q(sqrt(3)): the image of sqrt(3) c + s splits into two odd factors, which
        // pair back into it
        (
            "(sqrt(3) cos(q1) + sin(q1)) r",
            &[("sqrt(3) cos(q1) + sin(q1)", 1), ("r", 1)],
        ),
        // c^2 - 3 b^2 splits once sqrt(3) occurs
        (
            "(cos(q1)^2 - 3 b^2) (b + sqrt(3))",
            &[
                ("cos(q1) - sqrt(3) b", 1),
                ("cos(q1) + sqrt(3) b", 1),
                ("b + sqrt(3)", 1),
            ],
        ),
        // the field's unit sqrt(3) between the split factors goes back into one of them
        (
            "(cos(q1) - sqrt(3) b) (sqrt(3) cos(q1) + b)",
            &[("cos(q1) - sqrt(3) b", 1), ("sqrt(3) cos(q1) + b", 1)],
        ),
        // products whose reduced form hides both factors from the free ring (each has the
        // radical): a content over the field, a quadratic, a norm factor quadratic in b
        (
            "(2 sin(q1) - 3 cos(q2) + 2 sqrt(3)) (sqrt(3) b + cos(q1) (sin(q1) - 1)) cos(q1)",
            &[
                ("2 sin(q1) - 3 cos(q2) + 2 sqrt(3)", 1),
                ("sqrt(3) b + cos(q1) sin(q1) - cos(q1)", 1),
                ("cos(q1)", 1),
            ],
        ),
        (
            "(sin(q1) cos(q2) - sqrt(3) b + 1) (b + sqrt(3) cos(q1) + cos(q2))",
            &[
                ("sin(q1) cos(q2) - sqrt(3) b + 1", 1),
                ("b + sqrt(3) cos(q1) + cos(q2)", 1),
            ],
        ),
        (
            "(b^2 + sqrt(3) cos(q2)) (cos(q1)^2 - b - sqrt(3) cos(q2))",
            &[
                ("b^2 + sqrt(3) cos(q2)", 1),
                ("cos(q1)^2 - b - sqrt(3) cos(q2)", 1),
            ],
        ),
        (
            "(sqrt(3) b + cos(q1) cos(q2)) (cos(q1) - b^2 + sqrt(3) cos(q2))",
            &[
                ("sqrt(3) b + cos(q1) cos(q2)", 1),
                ("cos(q1) - b^2 + sqrt(3) cos(q2)", 1),
            ],
        ),
        // two norm factors, neither quadratic: one gcd over the field, one cofactor
        (
            "(2 cos(q1) cos(q2) + sqrt(3)) (3 sqrt(3) cos(q1) - sin(q1) + 2 cos(q2)^2)",
            &[
                ("2 cos(q1) cos(q2) + sqrt(3)", 1),
                ("3 sqrt(3) cos(q1) - sin(q1) + 2 cos(q2)^2", 1),
            ],
        ),
        // a square over the field, its unit sqrt(3) a factor of its own
        (
            "sqrt(3) b^2 + 6 b cos(q2) + 3 sqrt(3) cos(q2)^2",
            &[("b + sqrt(3) cos(q2)", 2), ("sqrt(3)", 1)],
        ),
        // 4 c^2 - 3 is (2 c - sqrt(3))(2 c + sqrt(3)) and also 1 - 4 s^2: the split over the
        // rationals is kept, each factor irreducible over the field too
        (
            "(4 cos(q1)^2 - 3) (sin(q2) + sqrt(3))",
            &[
                ("2 sin(q1) - 1", 1),
                ("2 sin(q1) + 1", 1),
                ("sin(q2) + sqrt(3)", 1),
            ],
        ),
        // two angles: cos(q1)^2 - 3 cos(q2)^2 splits only over the field
        (
            "(cos(q1)^2 - 3 cos(q2)^2) (b - sqrt(3))",
            &[
                ("cos(q1) - sqrt(3) cos(q2)", 1),
                ("cos(q1) + sqrt(3) cos(q2)", 1),
                ("b - sqrt(3)", 1),
            ],
        ),
    ];
    for (input, want) in cases {
        let p = poly(input);
        let f = factor_trig(&p).unwrap();
        assert!(f.proved, "{input}");
        assert_eq!(f.product(), p, "{input}");
        assert_eq!(factor_texts(&f), expected(want), "{input}");
    }
    // the free ring cannot see them
    assert_eq!(
        factor(&poly("cos(q1)^2 - sin(q1)^2"))
            .unwrap()
            .factors
            .len(),
        1
    );
}

/// Products that earlier went unproved: over `Q(sqrt(2), sqrt(3))` the gcd over the field
/// of a two-variable norm factor (interpolated from univariate images now), over three
/// radicals the degree-32 norm's sixteen or more modular factors (recombined by the lattice
/// now), the degree-48 norm whose 24 modular factors need three of the lattice's columns
/// (its work was counted at hundreds of times its cost, so the second ran out), and over
/// three and four radicals the gcd over the field that turns a norm factor into a factor
/// (Euclid over `K` ran out of budget; modulo primes now). Each comes back proved, as its two
/// irreducible inputs (up to units of the field).
#[test]
fn products_that_need_the_lattice_or_the_gcd_by_values_are_proved() {
    for (a, b) in [
        (
            "3 b^2 + b cos(q1) - sqrt(2) sin(q1)",
            "3 sqrt(2) b + 2 sqrt(3) sin(q1)",
        ),
        (
            "sqrt(3) - 3 b cos(q1)",
            "sqrt(2) b - 2 b^2 - 2 sqrt(3) cos(q1)",
        ),
        ("cos(q1) + 2 sqrt(5)", "2 sqrt(2) sin(q1) - sqrt(15) + 1"),
        (
            "sqrt(2) b - 2 sqrt(5) cos(q1)",
            "2 b cos(q1) + 2 sqrt(3) b - 3 sqrt(10)",
        ),
        (
            "2 - 2 cos(q1)^2 - 3 cos(q1) sin(q1) - 2 sqrt(15)",
            "4 - 2 sqrt(2) sin(q1) - sqrt(5)",
        ),
        // the gcd over the field by Euclid ran out of budget (modulo primes now)
        ("cos(q1) sin(q1) + sqrt(14)", "cos(q1) sin(q1) - 2 sqrt(10)"),
        (
            "sqrt(5) cos(q1) + 2 sqrt(2) sin(q1)",
            "3 sqrt(3) cos(q1) + sqrt(5) + 2 sqrt(7)",
        ),
    ] {
        let p = poly(a).mul(&poly(b));
        let f = factor_trig(&p).unwrap();
        assert_eq!(f.product(), p, "({a}) ({b})");
        assert!(f.proved, "({a}) ({b}) = {}", print::text(&f.to_expr()));
        // a unit of the field (a radical alone) may stand as a factor of its own
        let radicals = poly("sqrt(2) + sqrt(3) + sqrt(5) + sqrt(7)").atoms();
        let proper: Vec<_> = f
            .factors
            .iter()
            .filter(|(h, _)| !h.atoms().is_subset(&radicals))
            .collect();
        assert_eq!(
            proper.len(),
            2,
            "({a}) ({b}) = {}",
            print::text(&f.to_expr())
        );
        for (h, e) in proper {
            assert_eq!(*e, 1);
            assert!(h.atoms().iter().any(|x| !radicals.contains(x)));
        }
    }
}

/// A factor of degree one in some variable with no content over the field is irreducible
/// there, however many radicals: over five, both products come back proved at once (they went
/// through norms of degree 32 in two variables before, and ran out of budget).
#[test]
fn a_linear_factor_over_five_radicals_is_proved_without_its_norm() {
    for (a, b) in [
        (
            "2 sqrt(14) + 2 sqrt(33)",
            "2 sqrt(7) b + 3 sqrt(3) sin(q1) + sqrt(10)",
        ),
        ("-2 sqrt(2) b - sqrt(3) cos(q1) - sqrt(55)", "3 sqrt(21)"),
    ] {
        let p = poly(a).mul(&poly(b));
        let f = factor_trig(&p).unwrap();
        assert_eq!(f.product(), p, "({a}) ({b})");
        assert!(f.proved, "({a}) ({b}) = {}", print::text(&f.to_expr()));
        let radicals = poly("sqrt(2) + sqrt(3) + sqrt(5) + sqrt(7) + sqrt(11)").atoms();
        let proper = f
            .factors
            .iter()
            .filter(|(h, _)| !h.atoms().is_subset(&radicals))
            .count();
        assert_eq!(proper, 1, "({a}) ({b}) = {}", print::text(&f.to_expr()));
    }
}

#[test]
fn past_its_budget_the_free_factorization_comes_back_marked_unproved() {
    let p = poly("(a3 sin(q3) + d4 cos(q3)) (a2 cos(q2) + a3 cos(q2 + q3) - d4 sin(q2 + q3)) b");
    let full = factor_trig_within(&p, TRIG_FACTOR_WORK).unwrap();
    assert!(full.proved);
    assert_eq!(full.factors.len(), 3);
    let short = factor_trig_within(&p, 100).unwrap();
    assert!(!short.proved);
    assert_eq!(short.product(), p);
    assert_eq!(short.factors, factor(&p).unwrap().factors);
    assert_eq!(short.factors.len(), 2, "b and one merged factor");
}

#[test]
fn high_degrees_and_many_angles_still_multiply_back() {
    // degree 60 in one angle (120 in its half-angle tangent), and 70 angles (past the 64 the
    // pairing handles): each comes back as a checked factorization
    let high = poly("(cos(q1)^30 - 1/3) (sin(q2) + 2) (cos(q1)^30 + b)");
    let f = factor_trig(&high).unwrap();
    assert_eq!(f.product(), high);
    let table = SymbolTable::with(
        &(0..70)
            .map(|k| Symbol::revolute(&format!("x{k}")))
            .chain([Symbol::constant("b")])
            .collect::<Vec<_>>(),
    );
    let sum = (0..70)
        .map(|k| format!("cos(x{k})"))
        .collect::<Vec<_>>()
        .join(" + ");
    let many = canonical(&table.parse(&format!("b ({sum})")).unwrap()).unwrap();
    let f = factor_trig(&many).unwrap();
    assert_eq!(f.product(), many);
    assert!(
        !f.proved,
        "70 angles are past the pairing, so the free factorization comes back"
    );
    assert_eq!(f.factors.len(), 2);
}

/// Sums of up to three integer multiples of products of two of `atoms`.
fn sums_of_pairs(atoms: fn() -> Vec<Poly>) -> impl Strategy<Value = Poly> {
    let n = atoms().len();
    prop::collection::vec((-3i64..=3, 0..n, 0..n), 1..4).prop_map(move |terms| {
        let a = atoms();
        terms.iter().fold(Poly::zero(), |acc, (c, i, j)| {
            acc.add(&Poly::int(*c).mul(&a[*i]).mul(&a[*j]))
        })
    })
}

/// A random trigonometric polynomial of degree at most two in each of two angles.
fn small_trig() -> impl Strategy<Value = Poly> {
    sums_of_pairs(|| {
        vec![
            Poly::one(),
            Poly::cos_of(&Symbol::revolute("q1")),
            Poly::sin_of(&Symbol::revolute("q1")),
            Poly::cos_of(&Symbol::revolute("q2")),
            Poly::sin_of(&Symbol::revolute("q2")),
            Poly::sym(&Symbol::constant("b")),
        ]
    })
}

/// The same with `sqrt(3)` among the coefficients.
fn radical_trig() -> impl Strategy<Value = Poly> {
    sums_of_pairs(|| {
        vec![
            Poly::one(),
            poly("sqrt(3)"),
            Poly::cos_of(&Symbol::revolute("q1")),
            Poly::sin_of(&Symbol::revolute("q1")),
            Poly::cos_of(&Symbol::revolute("q2")),
            Poly::sym(&Symbol::constant("b")),
        ]
    })
}

/// The same with `sqrt(2)` and `sqrt(3)` among the coefficients.
fn two_radical_trig() -> impl Strategy<Value = Poly> {
    sums_of_pairs(|| {
        vec![
            Poly::one(),
            poly("sqrt(2)"),
            poly("sqrt(3)"),
            Poly::cos_of(&Symbol::revolute("q1")),
            Poly::sin_of(&Symbol::revolute("q1")),
            Poly::sym(&Symbol::constant("b")),
        ]
    })
}

/// A random trigonometric polynomial of degree up to three in each of three angles and two
/// parameters.
fn wide_trig() -> impl Strategy<Value = Poly> {
    let atoms = || {
        let mut v: Vec<Poly> = vec![
            Poly::one(),
            Poly::sym(&Symbol::constant("b")),
            Poly::sym(&Symbol::constant("r")),
        ];
        for q in ["q1", "q2", "q3"] {
            v.push(Poly::cos_of(&Symbol::revolute(q)));
            v.push(Poly::sin_of(&Symbol::revolute(q)));
        }
        v
    };
    prop::collection::vec((-3i64..=3, 0usize..9, 0usize..9, 0usize..9), 1..5).prop_map(
        move |terms| {
            let a = atoms();
            terms.iter().fold(Poly::zero(), |acc, (c, i, j, k)| {
                acc.add(&Poly::int(*c).mul(&a[*i]).mul(&a[*j]).mul(&a[*k]))
            })
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, max_shrink_time: 20_000, ..ProptestConfig::default() })]

    /// A product of random factors factors back to itself, into factors proved irreducible:
    /// each factored again is itself alone.
    #[test]
    fn random_products_factor_into_irreducibles(f in small_trig(), g in small_trig(), k in 1u32..=2) {
        let p = f.pow(k).unwrap().mul(&g);
        let fac = factor_trig(&p).unwrap();
        prop_assert_eq!(fac.product(), p.clone());
        prop_assert!(fac.proved, "{} = {}", print::text(&p.to_expr()), print::text(&fac.to_expr()));
        for (h, _) in &fac.factors {
            let again = factor_trig(h).unwrap();
            prop_assert_eq!(again.factors.len(), 1);
            prop_assert_eq!(&again.factors[0].0, h);
            prop_assert_eq!(again.factors[0].1, 1);
        }
    }


    /// Over `Q(sqrt(3))` too: the product comes back, and a result marked proved has factors
    /// that do not split again (some products of factors with two angles each need a gcd over
    /// the field past its budget and come back not proved).
    #[test]
    fn products_over_the_radical_factor_into_irreducibles(f in radical_trig(), g in radical_trig()) {
        stays_whole_over_its_field(&f.mul(&g))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, max_shrink_time: 20_000, ..ProptestConfig::default() })]

    /// Over `Q(sqrt(2), sqrt(3))`: the product comes back, and in a result marked proved no
    /// factor splits again over the field of the radicals in the product (each is factored
    /// beside a linear factor for each of them, which brings it in).
    #[test]
    fn products_over_two_radicals_factor_into_irreducibles(f in two_radical_trig(), g in two_radical_trig()) {
        stays_whole_over_its_field(&f.mul(&g))?;
    }
}

/// The factoring of `p` comes back to `p`, and where it is marked proved no factor splits
/// again over the field of the radicals in `p` (each is factored beside a linear factor for
/// each of them, which brings that field in even where the factor lacks a radical).
fn stays_whole_over_its_field(p: &Poly) -> Result<(), TestCaseError> {
    let fac = factor_trig(p).unwrap();
    prop_assert_eq!(fac.product(), p.clone());
    if !fac.proved {
        return Ok(());
    }
    // the field is that of the radicals in `p`: a linear factor for each brings it in
    let radicals = poly("sqrt(2) + sqrt(3)");
    let present: Vec<&str> = ["sqrt(2)", "sqrt(3)"]
        .into_iter()
        .filter(|r| poly(r).atoms().is_subset(&p.atoms()))
        .collect();
    let probe = present
        .iter()
        .fold(Poly::one(), |acc, r| acc.mul(&poly(&format!("r + {r}"))));
    for (h, _) in &fac.factors {
        // a unit of the field (`√2`) stands as a factor of its own
        let unit = h.atoms().iter().all(|a| radicals.atoms().contains(a));
        if !unit {
            let again = factor_trig(&h.mul(&probe)).unwrap();
            prop_assert_eq!(
                again.factors.len(),
                1 + present.len(),
                "{}",
                print::text(&h.to_expr())
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, max_shrink_time: 20_000, ..ProptestConfig::default() })]

    /// Larger products, some past the factoring budget: the product comes back (or, where
    /// even the free-ring factoring is past its budget, `TooLarge`), and a result marked
    /// proved has factors that do not split again.
    #[test]
    fn larger_products_factor_back(f in wide_trig(), g in wide_trig(), k in 1u32..=2) {
        let p = f.pow(k).unwrap().mul(&g);
        let fac = match factor_trig(&p) {
            Ok(fac) => fac,
            Err(e) => {
                prop_assert!(matches!(e, CasError::TooLarge(_)), "{e}");
                return Ok(());
            }
        };
        prop_assert_eq!(fac.product(), p.clone());
        if fac.proved {
            for (h, _) in &fac.factors {
                prop_assert_eq!(factor_trig(h).unwrap().factors.len(), 1);
            }
        }
    }
}

#[test]
fn a_split_over_two_radicals_at_once() {
    let texts = |f: &codegen::cas::Factorization| -> Vec<String> {
        f.factors
            .iter()
            .map(|(g, e)| format!("{}^{e}", print::text(&g.to_expr())))
            .collect()
    };
    let cases: [(&str, &[&str]); 2] = [
        // cos(q1)^2 - 2 b^2 splits over Q(sqrt(2), sqrt(3)): the norm over both radicals
        // factored, each factor a gcd over the field of degree 4
        (
            "(cos(q1)^2 - 2 b^2) (b + sqrt(2)) (b + sqrt(3))",
            &[
                "b + √2^1",
                "√2 b + cos(q_1)^1",
                "√2 b - cos(q_1)^1",
                "b + √3^1",
            ],
        ),
        // a factor with both radicals in its factors: (b - sqrt(3))^2 - 2, free of sqrt(2)
        (
            "(b - sqrt(2) - sqrt(3)) (b + sqrt(2) - sqrt(3)) (cos(q1) + sqrt(2))",
            &["b + √2 - √3^1", "cos(q_1) + √2^1", "√2 - b + √3^1"],
        ),
    ];
    for (src, want) in cases {
        let p = poly(src);
        let f = factor_trig(&p).unwrap();
        assert_eq!(f.product(), p);
        assert!(f.proved, "{:?}", texts(&f));
        assert_eq!(texts(&f), want);
    }
    // with one radical the rational factor is proved irreducible over its field
    let one = poly("(cos(q1)^2 - 2 b^2) (b + sqrt(3))");
    assert!(factor_trig(&one).unwrap().proved);
}

/// Products over `Q(sqrt(2), sqrt(3))` whose norm (degree 16 in `tan(q1/2)`) has factor
/// coefficients past the prime `2^61 - 1`: its factors modulo the prime are lifted to a power
/// of it before they are recombined, so the product splits into its two factors, proved
/// (before, both came back whole with `proved` unset).
#[test]
fn norms_with_coefficients_past_the_prime_split() {
    let cases: [(&str, &[&str]); 3] = [
        (
            "(2 sqrt(2) cos(q1) + 5 sqrt(3)) (-3 sqrt(3) cos(q1) - 2)",
            &["2√2√3 cos(q_1) + 15", "9cos(q_1) + 2√3"],
        ),
        (
            "(cos(q1)^2 - 2 sqrt(3)) (3 - sqrt(3) sin(q1) - sqrt(2) sqrt(3))",
            &["√3 sin(q_1) + √2√3 - 3", "cos(q_1)^2 - 2√3"],
        ),
        (
            "(-cos(q1)^2 - sqrt(2) sqrt(3)) (sqrt(2) - 3 sqrt(3) cos(q1))",
            &["3√3 cos(q_1) - √2", "cos(q_1)^2 + √2√3"],
        ),
    ];
    for (src, want) in cases {
        let p = poly(src);
        let f = factor_trig(&p).unwrap();
        assert_eq!(f.product(), p, "{src}");
        let texts: Vec<String> = f
            .factors
            .iter()
            .map(|(g, _)| print::text(&g.to_expr()))
            .collect();
        assert!(f.proved, "{src}: {texts:?}");
        assert_eq!(texts, *want, "{src}");
    }
}

/// The Swinnerton-Dyer polynomial of `sqrt(2), sqrt(3), sqrt(5), sqrt(7), sqrt(11)` (degree
/// 32, irreducible, with sixteen factors or more modulo every prime and coefficients past
/// `2^61 - 1`) is the worst case of recombination by sub-products (ruling them out by their
/// constant terms kept it at about 80,000 units; dividing by each took the whole budget). With
/// more than ten modular factors it now goes to the lattice, which brings it back whole within the
/// same small share of the budget.
#[test]
fn recombining_lifted_factors_stays_cheap_on_a_swinnerton_dyer_polynomial() {
    let roots = ["sqrt(2)", "sqrt(3)", "sqrt(5)", "sqrt(7)", "sqrt(11)"];
    let factors: Vec<String> = (0..1u32 << roots.len())
        .map(|signs| {
            let terms: String = roots
                .iter()
                .enumerate()
                .map(|(i, r)| format!(" {} {r}", if signs >> i & 1 == 1 { '+' } else { '-' }))
                .collect();
            format!("(b{terms})")
        })
        .collect();
    let p = poly(&factors.join(" "));
    assert_eq!(p.degree(*p.atoms().iter().next().unwrap()), 32);
    let before = codegen::cas::limits::work_spent();
    let f = factor_trig(&p).unwrap();
    let spent = codegen::cas::limits::work_spent() - before;
    assert_eq!(f.product(), p);
    assert_eq!(f.factors.len(), 1);
    assert!(spent < 200_000, "{spent}");
}
