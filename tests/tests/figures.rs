//! The data behind the article's figures 8-16 (`article::figures`, `article::trajectory`,
//! `article::design`): what each figure claims, decided on its data. The corrected Fig. 12
//! is proved with the algebra (README, Errata).
#![forbid(unsafe_code)]

use article::design::DesignSpace;
use article::designs::{EQ102, EQ69_ACTIVE};
use article::figures::{self, THETA2_RANGE};
use codegen::cas::{canonical, Poly};
use codegen::model::{derive_mechanism, parse_declaration};
use dh_runtime::ForwardBranch;
use generated::hybrid::{Hybrid, HybridParams};
use tests::article_table;

const MODEL: &str = include_str!("../../generated/models/hybrid.dh");

/// `p` with `cos` of the atom of `c` set to 0 and `sin` of it (atom of `s`) to `sign`.
fn at_c5_zero(p: &Poly, c: &Poly, s: &Poly, sign: i64) -> Poly {
    let atom = |x: &Poly| *x.atoms().iter().next().unwrap();
    let without_c = p.coefficients_in(atom(c)).remove(0);
    let by_s = without_c.coefficients_in(atom(s));
    assert!(by_s.len() <= 2, "sin theta5 is reduced to degree 1");
    let zero = Poly::zero();
    by_s[0].add(&by_s.get(1).unwrap_or(&zero).mul(&Poly::int(sign)))
}

#[test]
fn the_c5_singular_set_is_two_curves_derived() {
    let decl = parse_declaration(MODEL).unwrap();
    let m = derive_mechanism(&decl.chains[0]).unwrap();
    let t = article_table();
    let parse = |x: &str| canonical(&t.parse(x).unwrap()).unwrap();
    let (c5, s5) = (parse("c5"), parse("s5"));
    let leg = |name: &str| {
        m.legs
            .iter()
            .find(|l| l.length.name() == name)
            .unwrap_or_else(|| panic!("leg {name}"))
    };
    for sign in [1i64, -1] {
        // |L5|^2 and |L6|^2 with c5 = 0, s5 = ±1: theta4 drops out, each is fixed by L4
        let l5 = at_c5_zero(&leg("L5").squared, &c5, &s5, sign);
        let l6 = at_c5_zero(&leg("L6").squared, &c5, &s5, sign);
        let (minus, plus) = if sign > 0 { ("-", "+") } else { ("+", "-") };
        assert_eq!(
            l5,
            parse(&format!("L4^2 {minus} √3 (h1 - h2) L4 + 3 (h1 - h2)^2")),
            "L5 at s5 = {sign}"
        );
        assert_eq!(
            l6,
            parse(&format!("L4^2 {plus} √3 (h1 - h2) L4 + 3 (h1 - h2)^2")),
            "L6 at s5 = {sign}"
        );
        // the article's Eq. 96 / 97 (f1 s5 + f2 = 0 with f1 = -2√3 L4 (h1 - h2), f2 = L6^2 -
        // L5^2) is one equation; the curves also satisfy Eq. 32's g2 = 0
        let f1 = parse("-2 √3 L4 (h1 - h2)");
        let f2 = l6.sub(&l5);
        assert_eq!(f1.mul(&Poly::int(sign)).add(&f2), Poly::zero());
        let g2 = parse("2 L4^2 + 6 (h1 - h2)^2").sub(&l5).sub(&l6);
        assert_eq!(g2, Poly::zero());
    }
}

#[test]
fn fig12_plots_the_curves_and_the_printed_surfaces_are_not_singular_off_them() {
    let p = HybridParams::default();
    let e = p.h1 - p.h2;
    let curves = figures::fig12(&p, 61);
    assert_eq!(curves.len(), 2);
    for (curve, sign) in curves.iter().zip([1.0, -1.0]) {
        assert_eq!(curve.points.len(), 61);
        for &[l4, l5, l6] in &curve.points {
            let r = 3f64.sqrt() * e * l4;
            let base = l4 * l4 + 3.0 * e * e;
            assert!(
                (l5 * l5 - (base - sign * r)).abs() < 1e-9 * base,
                "{l4} {l5}"
            );
            assert!(
                (l6 * l6 - (base + sign * r)).abs() < 1e-9 * base,
                "{l4} {l6}"
            );
        }
    }
    // on the curve (L4 = 60), the forward solution reaches c5 = 0 with theta4 left free
    let [l4, l5, l6] = curves[0].points[30];
    let mut a = EQ69_ACTIVE;
    a[3..].copy_from_slice(&[l4, l5, l6]);
    let on = Hybrid::forward(&a, &p);
    assert!(
        on.iter()
            .any(|b| matches!(b, ForwardBranch::Degenerate { .. })
                || matches!(b, ForwardBranch::Solved(q) if q[4].cos().abs() < 1e-6)),
        "{on:?}"
    );
    // on Eq. 96 as printed but off the curve (L5 = 50 and L6 from f1 + f2 = 0): no assembly
    // has c5 = 0, so the printed surface is not singular there
    let (l4, l5) = (60.0, 50.0);
    let l6 = (l5 * l5 + 2.0 * 3f64.sqrt() * l4 * e).sqrt();
    a[3..].copy_from_slice(&[l4, l5, l6]);
    for b in Hybrid::forward(&a, &p) {
        if let ForwardBranch::Solved(q) = b {
            assert!(q[4].cos().abs() > 1e-3, "{q:?}");
        }
    }
    let printed = figures::fig12_printed_surfaces(&p, 21);
    assert_eq!(printed.len(), 2);
    assert!(printed.iter().all(|s| !s.points.is_empty()));
}

#[test]
fn fig9_and_fig10_share_the_theta2_range_and_fig10_has_its_overall_surface() {
    let p = HybridParams::default();
    let span = |xs: Vec<f64>| {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let f9 = figures::fig9(&p, 361);
    let f10 = figures::fig10(&p, 61);
    let (lo9, hi9) = span(
        f9.iter()
            .flat_map(|s| s.points.iter().map(|q| q[0]))
            .collect(),
    );
    let (lo10, hi10) = span(
        f10.iter()
            .flat_map(|s| s.points.iter().map(|q| q[0]))
            .collect(),
    );
    for (lo, hi) in [(lo9, hi9), (lo10, hi10)] {
        assert!(lo >= THETA2_RANGE.0 && hi <= THETA2_RANGE.1, "{lo} {hi}");
    }
    assert!(
        (lo9 - lo10).abs() < 0.1 && (hi9 - hi10).abs() < 0.1,
        "{lo9}-{hi9} vs {lo10}-{hi10}"
    );
    assert_eq!(f10.len(), 4);
    let all = figures::overall(&f10, "all");
    assert_eq!(
        all.points.len(),
        f10.iter().map(|s| s.points.len()).sum::<usize>()
    );
}

#[test]
fn fig11_is_one_surface_on_s4_zero() {
    let p = HybridParams::default();
    let f11 = figures::fig11(&p, 31);
    assert_eq!(f11.len(), 1, "one surface, one legend entry");
    // every point is the legs of a configuration with s4 = 0, so Eq. 85 holds there:
    // (f2 / f1)^2 + (g2 / g1)^2 = 1
    let e = p.h1 - p.h2;
    for &[l4, l5, l6] in &f11[0].points {
        let f = (l6 * l6 - l5 * l5) / (-2.0 * 3f64.sqrt() * l4 * e);
        let g = (2.0 * l4 * l4 - l5 * l5 - l6 * l6 + 6.0 * e * e) / (-6.0 * l4 * e);
        assert!((f * f + g * g - 1.0).abs() < 1e-9, "{l4} {l5} {l6}");
    }
}

#[test]
fn the_maps_peaks_lie_on_the_reach_boundary() {
    let p = HybridParams::default();
    for map in [figures::upper_map(&p, 31), figures::upper_map(&EQ102, 31)] {
        for k in 0..map.panels.len() {
            let peak = map.peak(k).expect("a reachable point");
            assert!(peak.on_reach_boundary, "{k}: {peak:?}");
            let (lo, hi) = map.w_range().unwrap();
            assert!(lo > 0.0 && (lo..=hi).contains(&peak.w));
        }
        // the grid has holes: the design does not reach every point
        assert!(map
            .panels
            .iter()
            .any(|panel| panel.w.iter().any(Option::is_none)));
        assert_eq!(
            map.points(0).count(),
            map.panels[0].w.iter().flatten().count()
        );
    }
}

#[test]
fn the_default_search_box_holds_eq_102_and_edges_are_reported() {
    let space = DesignSpace::around_the_article(0.3, 11, 3);
    let grids: Vec<_> = space
        .lower_params
        .iter()
        .chain(&space.upper_params)
        .collect();
    let e = [EQ102.L1, EQ102.b2, EQ102.b3x, EQ102.b3z, EQ102.h1, EQ102.h2];
    for (g, v) in grids.iter().zip(e) {
        assert!(g.lo <= v && v <= g.hi, "{v} outside {}..{}", g.lo, g.hi);
    }
    // b3x = 20 is the widened range's lower end
    assert!(space.on_edges(&EQ102).contains(&"b3x"));
    assert!(space.on_edges(&HybridParams::default()).is_empty());
    // one step: Eq. 68 itself, not widened
    let one = DesignSpace::around_the_article(0.3, 1, 3);
    assert!((one.lower_params[2].value(0) - HybridParams::default().b3x).abs() < 1e-12);
}

#[test]
fn fig8_measures_every_axis_of_the_motion() {
    let p = HybridParams::default();
    let motion = article::trajectory::Motion {
        mid_platform: article::trajectory::reachable_mid_platform(&article::designs::eq72(), &p)
            .unwrap(),
        distance: 50.0,
        legs: vec![-50.0, 100.0],
        speed: 10.0,
        rate: 10.0,
    };
    let samples = article::trajectory::follow(&motion, &p, None).unwrap();
    assert_eq!(samples.len(), 151);
    for s in &samples {
        assert_eq!(s.commanded_position, [s.commanded, 50.0, 0.0]);
        for k in 0..3 {
            assert!((s.measured_position[k] - s.commanded_position[k]).abs() < 1e-9);
        }
        assert_eq!(s.measured_position[0], s.measured);
    }
}
