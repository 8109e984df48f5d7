//! Limbs closed at a point through passive joints (`coincide { T2 = M2; }`), reduced by the
//! algebra to the rods or legs they keep: the article's manipulator with its legs declared as
//! S-P-S and U-P-U limbs gives the same formulas as `generated/models/hybrid.dh`, factor for
//! factor; the Delta with passive universal joints at its elbows gives those of
//! `generated/models/delta.dh` and the same forward modes; and the limbs that cannot close
//! that way are errors at their text.

use codegen::cas::{Factorization, Matrix, Poly};
use codegen::model::{derive_chain, derive_limb_mechanism, derive_mechanism, parse_declaration};
use generated::delta::{Delta, DeltaParams};

const HYBRID: &str = include_str!("../../generated/models/hybrid.dh");
const HYBRID_LIMBS: &str = include_str!("../fixtures/models/hybrid_limbs.dh");
const DELTA: &str = include_str!("../../generated/models/delta.dh");
const PLANAR_3RRR: &str = include_str!("../../generated/models/planar_3rrr.dh");

/// The Delta of `generated/models/delta.dh` with each forearm a limb: the shoulder, a
/// universal joint at the elbow and the forearm's length to the platform, closed there.
fn delta_with_elbows() -> String {
    let mut src = DELTA.to_string();
    for k in 1..=3 {
        src = src.replacen(
            &format!("joints {{ revolute t{k}; }}"),
            &format!("joints {{ revolute t{k}, e{k}, g{k}; }}"),
            1,
        );
        src = src.replacen(
            &format!("table {{ t{k}, 0, la, 0; }}"),
            &format!(
                "table {{ t{k}, 0, la, 0; e{k}, 0, 0, pi/2; g{k}, 0, 0, pi/2; 0, lb, 0, 0; }}"
            ),
            1,
        );
        src = src.replacen(
            &format!("E{k} in arm{k} = [0, 0, 0];"),
            &format!("W{k} in arm{k} = [0, 0, 0];"),
            1,
        );
    }
    src.replacen(
        "rods { f1: P1 - E1 = lb; f2: P2 - E2 = lb; f3: P3 - E3 = lb; }",
        "coincide { W1 = P1; W2 = P2; W3 = P3; }",
        1,
    )
}

fn same_matrix(a: &Matrix, b: &Matrix) -> bool {
    a.rows() == b.rows() && a.cols() == b.cols() && a.entries() == b.entries()
}

/// Equal units and the same factors with the same multiplicities, in any order.
fn same_factors(a: &Factorization, b: &Factorization) -> bool {
    a.unit == b.unit
        && a.factors.len() == b.factors.len()
        && a.factors.iter().all(|f| b.factors.contains(f))
}

#[test]
fn the_hybrid_as_limbs_gives_the_legs_formulas_factor_for_factor() {
    let legs = derive_mechanism(&parse_declaration(HYBRID).unwrap().chains[0]).unwrap();
    let decl = parse_declaration(HYBRID_LIMBS).unwrap();
    let chain = &decl.chains[0];
    // every limb reduced, to the leg its actuated slide is
    assert!(chain.limbs.is_empty());
    assert_eq!(chain.closures.len(), 4, "{:?}", chain.closures);
    assert!(chain.closures[0].contains("leg `L2 = M2 - leg2_u2`"));
    let limbs = derive_mechanism(chain).unwrap();
    assert_eq!(limbs.active, legs.active);
    assert!(same_matrix(&limbs.jp, &legs.jp), "J_p");
    assert!(same_matrix(&limbs.js, &legs.js), "J_s");
    assert_eq!(limbs.d, legs.d, "D");
    for (a, b) in limbs.legs.iter().zip(&legs.legs) {
        assert_eq!(a.constraint, b.constraint, "leg {}", b.length);
    }
    assert!(same_factors(&limbs.det_jp, &legs.det_jp), "det J_p");
    assert!(same_factors(&limbs.det_js, &legs.det_js), "det J_s");
    assert!(same_factors(&limbs.det_d, &legs.det_d), "det D");
    assert!(limbs.det_jp.proved && limbs.det_js.proved);
    let (sa, sb) = (limbs.singularities(), legs.singularities());
    assert_eq!(sa.len(), sb.len());
    assert!(sa.iter().all(|s| sb.contains(s)), "singularity types");
    // the declared forward steps (Section 3) run on the reduced legs alike
    assert_eq!(limbs.forward.len(), 4);
    for (a, b) in limbs.forward.iter().zip(&legs.forward) {
        assert_eq!(a.unknown, b.unknown);
        assert_eq!(a.coefficients, b.coefficients, "step for {}", b.unknown);
    }
    // and the whole expansion succeeds, solvers included
    codegen::expand_declaration(HYBRID_LIMBS).expect("the hybrid as limbs expands");
}

/// A declaration with its declared solvers replaced by bare `solve forward; solve inverse;`.
fn with_found_solvers(src: &str) -> String {
    let start = src.find("    solve forward {").unwrap();
    let end = src.find("    tool_point").unwrap();
    format!(
        "{}    solve forward;\n    solve inverse;\n{}",
        &src[..start],
        &src[end..]
    )
}

#[test]
fn the_hybrid_as_limbs_gets_the_same_found_forward_steps() {
    let legs = with_found_solvers(HYBRID);
    let limbs = with_found_solvers(HYBRID_LIMBS);
    let derive = |src: &str| derive_mechanism(&parse_declaration(src).unwrap().chains[0]).unwrap();
    let (a, b) = (derive(&limbs), derive(&legs));
    // Section 3's steps found, not declared, alike through the reduced limbs
    assert_eq!(a.forward.len(), 4);
    for (x, y) in a.forward.iter().zip(&b.forward) {
        assert_eq!((&x.unknown, &x.source), (&y.unknown, &y.source));
        assert_eq!(x.coefficients, y.coefficients, "step for {}", y.unknown);
    }
    codegen::expand_declaration(&limbs).expect("found solvers expand");
}

#[test]
fn the_delta_with_passive_elbows_gives_the_rods_formulas() {
    let rods_decl = parse_declaration(DELTA).unwrap();
    let rods = derive_limb_mechanism(derive_chain(&rods_decl.chains[0]).unwrap()).unwrap();
    let src = delta_with_elbows();
    let decl = parse_declaration(&src).unwrap();
    let chain = &decl.chains[0];
    assert_eq!(chain.limbs.len(), 3, "each limb keeps its shoulder");
    assert!(chain.limbs.iter().all(|l| l.joints.len() == 1));
    assert_eq!(chain.rods.len(), 3);
    assert!(chain.closures[0].contains("rod `arm1_rod: P1 - arm1_e1 = lb`"));
    let elbows = derive_limb_mechanism(derive_chain(chain).unwrap()).unwrap();
    assert!(same_matrix(&elbows.jp, &rods.jp), "J_p");
    assert_eq!(elbows.d, rods.d, "D");
    let constraints = |m: &codegen::model::LimbMechanism| -> Vec<Poly> {
        m.rods.iter().map(|r| r.constraint.clone()).collect()
    };
    assert_eq!(constraints(&elbows), constraints(&rods));
    let (da, db) = (
        elbows.det_jp.as_ref().unwrap(),
        rods.det_jp.as_ref().unwrap(),
    );
    assert!(same_factors(da, db), "det J_p");
    assert!(same_factors(&elbows.det_d, &rods.det_d), "det D");
    let degree = |m: &codegen::model::LimbMechanism| m.elimination.as_ref().map(|e| e.degree());
    assert_eq!(degree(&elbows), Some(2));
    assert_eq!(degree(&elbows), degree(&rods));
}

/// The planar 3-RRR of `generated/models/planar_3rrr.dh` with each distal link a limb: the
/// actuated joint, a passive elbow and a passive joint at the platform, closed there.
fn planar_with_elbows() -> String {
    let mut src = PLANAR_3RRR.to_string();
    for k in 1..=3 {
        src = src.replacen(
            &format!("joints {{ revolute t{k}; }}"),
            &format!("joints {{ revolute t{k}, e{k}, w{k}; }}"),
            1,
        );
        src = src.replacen(
            &format!("table {{ t{k}, 0, l1, 0; }}"),
            &format!("table {{ t{k}, 0, l1, 0; e{k}, 0, l2, 0; w{k}, 0, 0, 0; }}"),
            1,
        );
        src = src.replacen(
            &format!("E{k} in arm{k} = [0, 0, 0];"),
            &format!("W{k} in arm{k} = [0, 0, 0];"),
            1,
        );
    }
    src.replacen(
        "rods { f1: B1 - E1 = l2; f2: B2 - E2 = l2; f3: B3 - E3 = l2; }",
        "coincide { W1 = B1; W2 = B2; W3 = B3; }",
        1,
    )
}

#[test]
fn the_planar_3rrr_with_passive_joints_gives_the_rods_formulas() {
    let rods_decl = parse_declaration(PLANAR_3RRR).unwrap();
    let rods = derive_limb_mechanism(derive_chain(&rods_decl.chains[0]).unwrap()).unwrap();
    let src = planar_with_elbows();
    let decl = parse_declaration(&src).unwrap();
    let chain = &decl.chains[0];
    // one passive axis at each elbow: the closure holds the distance because every point
    // keeps to the plane the elbow turns in
    assert!(
        chain.closures[0].contains("rod `arm1_rod: B1 - arm1_e1 = l2`"),
        "{:?}",
        chain.closures
    );
    let elbows = derive_limb_mechanism(derive_chain(chain).unwrap()).unwrap();
    assert!(same_matrix(&elbows.jp, &rods.jp), "J_p");
    assert_eq!(elbows.d, rods.d, "D");
    let (da, db) = (
        elbows.det_jp.as_ref().unwrap(),
        rods.det_jp.as_ref().unwrap(),
    );
    assert!(same_factors(da, db), "det J_p");
    let degree = |m: &codegen::model::LimbMechanism| m.elimination.as_ref().map(|e| e.degree());
    assert_eq!(degree(&elbows), Some(6));
    // lifted out of the plane, one axis no longer closes it
    let lifted = src.replacen("B1 in end = [0, 0, 0];", "B1 in end = [0, 0, 1];", 1);
    let e = codegen::expand_declaration(&lifted).unwrap_err();
    assert!(e.message.contains("about one axis only"), "{}", e.message);
    assert_eq!(&lifted[e.offset..e.offset + e.len], "arm1");
}

dh_macro::dh_chain! {
    chain DeltaElbows {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { rb = 200, re = 50, la = 300, lb = 800 }
        joints { prismatic x, y, z; }
        base: roty(pi/2);
        table {
            0,    x, 0, -pi/2;
            pi/2, y, 0, -pi/2;
            pi,   z, 0, 0;
        }
        limb arm1 {
            joints { revolute t1, e1, g1; }
            base: trans(rb, 0, 0) * rotx(-pi/2);
            table { t1, 0, la, 0; e1, 0, 0, pi/2; g1, 0, 0, pi/2; 0, lb, 0, 0; }
        }
        limb arm2 {
            joints { revolute t2, e2, g2; }
            base: rotz(2*pi/3) * trans(rb, 0, 0) * rotx(-pi/2);
            table { t2, 0, la, 0; e2, 0, 0, pi/2; g2, 0, 0, pi/2; 0, lb, 0, 0; }
        }
        limb arm3 {
            joints { revolute t3, e3, g3; }
            base: rotz(-2*pi/3) * trans(rb, 0, 0) * rotx(-pi/2);
            table { t3, 0, la, 0; e3, 0, 0, pi/2; g3, 0, 0, pi/2; 0, lb, 0, 0; }
        }
        points {
            W1 in arm1 = [0, 0, 0];
            W2 in arm2 = [0, 0, 0];
            W3 in arm3 = [0, 0, 0];
            P1 in end = [re, 0, 0];
            P2 in end = [-re/2, sqrt(3)*re/2, 0];
            P3 in end = [-re/2, -sqrt(3)*re/2, 0];
        }
        coincide { W1 = P1; W2 = P2; W3 = P3; }
        active { t1, t2, t3 }
        solve forward;
        solve inverse;
    }
}

#[test]
fn the_compiled_delta_with_elbows_finds_the_rods_delta_modes() {
    assert_eq!(DeltaElbows::RODS, ["arm1_rod", "arm2_rod", "arm3_rod"]);
    assert_eq!(DeltaElbows::CLOSURES.len(), 3);
    let (p, q) = (DeltaParams::default(), DeltaElbowsParams::default());
    let modes = tests::delta_reference::same_modes(
        |t| Delta::forward(t, &p).solutions().map(|(_, s)| *s).collect(),
        |t| {
            DeltaElbows::forward(t, &q)
                .solutions()
                .map(|(_, s)| *s)
                .collect()
        },
        1e-9 * p.lb,
        0xc105_ed00_0001,
    );
    assert!(modes > 1_000, "{modes} modes: the samples mostly reach");
}

#[test]
fn limbs_that_cannot_close_at_a_point_are_errors_at_their_text() {
    let delta = delta_with_elbows();
    let err = |from: &str, to: &str| tests::mistake(&delta, from, to);
    let cases: [(&str, &str, &str, &str); 9] = [
        // a passive joint whose limb nothing closes
        ("W1 = P1; ", "", "neither active nor closed", "e1"),
        // two fixed points held together
        (
            "W1 = P1;",
            "W1 = P1; P2 = P3;",
            "neither `P2` nor `P3`",
            "P2",
        ),
        // a limb closed twice
        ("W1 = P1;", "W1 = P1; W1 = P2;", "closed twice", "W1"),
        // an unknown point
        ("W1 = P1;", "W1 = P9;", "unknown point `P9`", "P9"),
        // the elbow's axes do not meet: an offset between them
        (
            "e1, 0, 0, pi/2; g1",
            "e1, 0, 10, pi/2; g1",
            "do not meet at one point",
            "arm1",
        ),
        // one passive axis: the point turns on a circle, not a sphere
        (
            "e1, 0, 0, pi/2; g1",
            "e1, 0, 0, 0; g1",
            "about one axis only",
            "arm1",
        ),
        // a point on the limb after its passive joints
        (
            "W1 in arm1 = [0, 0, 0];",
            "W1 in arm1 = [0, 0, 0]; Q1 in arm1 = [0, 0, 1];",
            "after its passive joints",
            "Q1",
        ),
        // the closing point off the forearm's axis: its distance from the elbow is not a
        // polynomial in the parameters
        (
            "W1 in arm1 = [0, 0, 0];",
            "W1 in arm1 = [re, 0, 0];",
            "not a polynomial",
            "arm1",
        ),
        // a point before the passive joints cannot close the limb
        ("t1, 0, la, 0; e1", "t1, 0, la, 0; frame A1; e1", "", ""),
    ];
    for (from, to, says, under) in &cases[..8] {
        let (message, text) = err(from, to);
        assert!(message.contains(says), "{to}: {message}");
        assert_eq!(&text, under, "{to}: {message}");
    }
    // with the elbow's frame named before the forearm, a point there cannot close the limb
    let (from, to, _, _) = cases[8];
    let src =
        delta
            .replacen(from, to, 1)
            .replacen("W1 in arm1 = [0, 0, 0];", "W1 in A1 = [0, 0, 0];", 1);
    let e = codegen::expand_declaration(&src).unwrap_err();
    assert!(e.message.contains("sits before"), "{}", e.message);
    assert_eq!(&src[e.offset..e.offset + e.len], "W1");
    // the closing point at the centre itself: the passive joints turn nothing it holds
    let (message, text) = err("g1, 0, 0, pi/2; 0, lb, 0, 0;", "g1, 0, 0, pi/2;");
    assert!(message.contains("sits at the centre"), "{message}");
    assert_eq!(text, "W1");
    // a passive slide
    let slide = delta
        .replacen(
            "revolute t1, e1, g1; }",
            "revolute t1, e1, g1; prismatic s1; }",
            1,
        )
        .replacen("0, lb, 0, 0; }", "0, s1, 0, 0; }", 1);
    let e = codegen::expand_declaration(&slide).unwrap_err();
    assert!(e.message.contains("passive slide"), "{}", e.message);
    assert_eq!(&slide[e.offset..e.offset + e.len], "s1");
    // a generated name a point already has: the centre's gets a `_`
    let taken = delta.replacen(
        "P1 in end = [re, 0, 0];",
        "P1 in end = [re, 0, 0]; arm1_e1 in end = [0, 0, 0];",
        1,
    );
    let decl = parse_declaration(&taken).unwrap();
    assert!(
        decl.chains[0].closures[0].contains("arm1_e1_"),
        "{:?}",
        decl.chains[0].closures
    );
    // past the size limit: thirteen coincidences
    let many: String = (0..13).map(|_| "W1 = P1; ").collect();
    let (message, text) = err("coincide { ", &format!("coincide {{ {many}"));
    assert!(message.contains("more than 12 coincidences"), "{message}");
    assert_eq!(text, "W1");
    // a closed S-P-S limb (a leg) beside the rods: not one mechanism yet, at the limb
    let spsleg = delta
        .replacen(
            "    points {",
            "    limb leg9 { joints { revolute u9, v9; prismatic L9; } table { u9, 0, 0, pi/2; \
         v9, 0, 0, pi/2; 0, L9, 0, 0; } }\n    points { T9 in leg9 = [0, 0, 0];",
            1,
        )
        .replacen("W3 = P3;", "W3 = P3; T9 = P3;", 1)
        .replacen("active { t1, t2, t3 }", "active { t1, t2, t3, L9 }", 1);
    let e = codegen::expand_declaration(&spsleg).unwrap_err();
    assert!(
        e.message.contains("not derived in one mechanism yet"),
        "{}",
        e.message
    );
    assert_eq!(&spsleg[e.offset..e.offset + e.len], "leg9");
    // an actuated slide after an actuated shoulder: a leg from a moving point
    let slide = delta
        .replacen(
            "revolute t1, e1, g1; }",
            "revolute t1, e1, g1; prismatic s1; }",
            1,
        )
        .replacen("0, lb, 0, 0; }", "0, s1, 0, 0; }", 1)
        .replacen("active { t1, t2, t3 }", "active { t1, t2, t3, s1 }", 1);
    let e = codegen::expand_declaration(&slide).unwrap_err();
    assert!(e.message.contains("actuated length"), "{}", e.message);
    assert_eq!(&slide[e.offset..e.offset + e.len], "arm1");
}

#[test]
fn rust_keywords_name_closed_limbs_and_their_joints() {
    let src = delta_with_elbows()
        .replace("arm1", "fn")
        .replace("e1", "type")
        .replace("W1", "loop");
    let tokens = codegen::expand_declaration(&src).expect("keywords as names");
    let text = tokens.to_string();
    assert!(text.contains("fn_rod"), "the rod is named after the limb");
    assert!(text.contains("fn_type"), "the centre after its first joint");
}

/// A tripod whose chain has a tool: its legs declared with their platform ends in `end`
/// (placed after the tool), or as U-P limbs from `end` (which a limb takes before the tool).
const TOOLED_LEGS: &str = "chain Tri {
    convention: distal; columns: theta, d, a, alpha;
    parameters { r = 3, e = 1 }
    joints { prismatic x, y, z; }
    base: roty(pi/2);
    table { 0, x, 0, -pi/2; pi/2, y, 0, -pi/2; pi, z, 0, 0; }
    tool: trans(0, 0, 10) * rotx(pi/2);
    points {
        A1 in base = [r, 0, 0]; A2 in base = [0, r, 0]; A3 in base = [-r, 0, 0];
        E1 in end = [e, -10, 0]; E2 in end = [0, -10, 0]; E3 in end = [-e, -10, 0];
    }
    legs { l1 = E1 - A1; l2 = E2 - A2; l3 = E3 - A3; }
    active { l1, l2, l3 }
}";

#[test]
fn a_limb_from_the_end_frame_starts_before_the_tool() {
    let mut limbs = TOOLED_LEGS.replace(
        "E1 in end = [e, -10, 0]; E2 in end = [0, -10, 0]; E3 in end = [-e, -10, 0];",
        "T1 in leg1 = [0, 0, 0]; T2 in leg2 = [0, 0, 0]; T3 in leg3 = [0, 0, 0];",
    );
    let mut limb_decls = String::new();
    for (k, x) in [(1, "e"), (2, "0"), (3, "-e")] {
        limb_decls += &format!(
            "limb leg{k} from end {{ joints {{ revolute u{k}, v{k}; prismatic l{k}; }} \
             base: trans({x}, 0, 0); table {{ u{k}, 0, 0, pi/2; v{k}, 0, 0, pi/2; 0, l{k}, 0, 0; }} }}\n"
        );
    }
    limbs = limbs
        .replace(
            "    legs {",
            &format!("{limb_decls}    coincide {{ T1 = A1; T2 = A2; T3 = A3; }}\n    legs {{"),
        )
        .replace(
            "    legs { l1 = E1 - A1; l2 = E2 - A2; l3 = E3 - A3; }\n",
            "",
        );
    let derive = |src: &str| derive_mechanism(&parse_declaration(src).unwrap().chains[0]).unwrap();
    let (a, b) = (derive(&limbs), derive(TOOLED_LEGS));
    assert!(same_matrix(&a.jp, &b.jp), "J_p");
    for (x, y) in a.legs.iter().zip(&b.legs) {
        assert_eq!(x.constraint, y.constraint, "leg {}", y.length);
    }
    assert!(same_factors(&a.det_jp, &b.det_jp), "det J_p");
}
