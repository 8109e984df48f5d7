//! The forward kinematics of platforms held at three points by pairs of legs, found by bare
//! `solve forward;`: the octahedral 3-3 platform (`generated/models/octahedral.dh`, base
//! anchors paired too), a 6-3 platform with six anchors in no special position (also in
//! millimetres with a tool) and a 3-6 platform. Each mode closes the legs, the start is
//! among them, and Newton's method from many starts reaches no mode the solver misses.

use dh_runtime::nalgebra::Matrix4;
use dh_runtime::ForwardBranch;
use generated::octahedral::{Octahedral, OctahedralParams};
use tests::round_trip::{platform_pose as pose, sign_change, Rng};

/// A platform on the virtual chain of its pose (three translations along the base's axes,
/// then three rotations about intersecting axes), the rest of its declaration given.
macro_rules! platform {
    ($name:ident { $($rest:tt)* }) => {
        dh_macro::dh_chain! {
            chain $name {
                convention: distal;
                columns: theta, d, a, alpha;
                parameters { h = 1 }
                joints { prismatic x, y, z; revolute r1, r2, r3; }
                base: roty(pi/2);
                table {
                    0,         x, 0, -pi/2;
                    pi/2,      y, 0, -pi/2;
                    0,         z, 0, 0;
                    r1,        0, 0, -pi/2;
                    r2 + pi/2, 0, 0, pi/2;
                    r3,        0, 0, 0;
                }
                $($rest)*
            }
        }
    };
}

// a 6-3 platform: six base anchors in no special position, the platform's three points
// declared once per leg
platform! {
    SixThree {
        points {
            A1 in base = [1.0, 0.1, 0];
            A2 in base = [0.4, 0.9, 0.05];
            A3 in base = [-0.6, 0.8, 0];
            A4 in base = [-0.9, -0.2, -0.04];
            A5 in base = [-0.3, -1.0, 0];
            A6 in base = [0.6, -0.7, 0.02];
            B1 in end = [0.5, 0.2, 0.01];
            B2 in end = [0.5, 0.2, 0.01];
            B3 in end = [-0.4, 0.3, 0];
            B4 in end = [-0.4, 0.3, 0];
            B5 in end = [0.05, -0.55, -0.02];
            B6 in end = [0.05, -0.55, -0.02];
        }
        legs {
            L1 = B1 - A1; L2 = B2 - A2; L3 = B3 - A3;
            L4 = B4 - A4; L5 = B5 - A5; L6 = B6 - A6;
        }
        active { L1, L2, L3, L4, L5, L6 }
        solve forward;
        solve inverse;
    }
}

// a 3-6 platform: three base points, each joined by two legs to six platform points in
// no special position
platform! {
    ThreeSix {
        points {
            A1 in base = [0.9, 0.2, 0];
            A2 in base = [0.9, 0.2, 0];
            A3 in base = [-0.7, 0.6, 0.03];
            A4 in base = [-0.7, 0.6, 0.03];
            A5 in base = [-0.1, -0.9, 0];
            A6 in base = [-0.1, -0.9, 0];
            B1 in end = [0.5, 0.2, 0];
            B2 in end = [-0.1, 0.55, 0.03];
            B3 in end = [-0.45, 0.3, 0];
            B4 in end = [-0.4, -0.35, -0.02];
            B5 in end = [0.05, -0.6, 0];
            B6 in end = [0.45, -0.25, 0.01];
        }
        legs {
            L1 = B1 - A1; L2 = B2 - A2; L3 = B3 - A3;
            L4 = B4 - A4; L5 = B5 - A5; L6 = B6 - A6;
        }
        active { L1, L2, L3, L4, L5, L6 }
        solve forward;
    }
}

// the same 6-3 platform in millimetres, with a tool frame turned half a turn: the points
// in `end` are in the tool's frame
platform! {
    SixThreeMm {
        tool: rotx(pi) * trans(0, 0, 50);
        points {
            A1 in base = [1000, 100, 0];
            A2 in base = [400, 900, 50];
            A3 in base = [-600, 800, 0];
            A4 in base = [-900, -200, -40];
            A5 in base = [-300, -1000, 0];
            A6 in base = [600, -700, 20];
            B1 in end = [500, 200, 10];
            B2 in end = [500, 200, 10];
            B3 in end = [-400, 300, 0];
            B4 in end = [-400, 300, 0];
            B5 in end = [50, -550, -20];
            B6 in end = [50, -550, -20];
        }
        legs {
            L1 = B1 - A1; L2 = B2 - A2; L3 = B3 - A3;
            L4 = B4 - A4; L5 = B5 - A5; L6 = B6 - A6;
        }
        active { L1, L2, L3, L4, L5, L6 }
        solve forward;
        solve inverse;
    }
}

fn gap(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

/// Round trips from `n` poses: every mode closing the legs to 1e-12 relative, and the
/// start's pose among the modes to 1e-9 where `J_p`'s smallest singular value `sigma` is at
/// least 1e-3 (nearer a type A singularity the legs fix the pose only to about their rounding
/// over `sigma`), to 1e-6 everywhere. The count of starts nearer, and the real modes.
fn round_trips<const N: usize>(
    n: usize,
    seed: u64,
    transform: impl Fn(&[f64; 6]) -> Matrix4<f64>,
    actives: impl Fn(&[f64; 6]) -> [f64; 6],
    forward: impl Fn(&[f64; 6]) -> [ForwardBranch<6>; N],
    sigma: impl Fn(&[f64; 6]) -> f64,
) -> (usize, usize) {
    let mut rng = Rng(seed);
    let (mut near, mut modes) = (0, 0);
    for _ in 0..n {
        let q = pose(&mut rng);
        let want = transform(&q);
        let legs = actives(&q);
        let mut nearest = f64::INFINITY;
        for b in forward(&legs) {
            let Some(mode) = b.solved() else { continue };
            modes += 1;
            let back = actives(mode);
            for (x, y) in back.iter().zip(&legs) {
                assert!(
                    (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
                    "{back:?} {legs:?}"
                );
            }
            nearest = nearest.min(gap(&transform(mode), &want));
        }
        let s = sigma(&q);
        near += usize::from(s < 1e-3);
        let tolerance = if s < 1e-3 { 1e-6 } else { 1e-9 };
        assert!(
            nearest < tolerance,
            "start {q:?} (sigma {s}) missed by {nearest}"
        );
    }
    (near, modes)
}

#[test]
fn the_octahedral_platform_finds_every_start_and_each_mode_closes_the_legs() {
    let p = OctahedralParams::default();
    assert_eq!(Octahedral::FORWARD_DEGREE, 16);
    let (near, modes) = round_trips(
        1000,
        0x5eed_0001,
        |q| Octahedral::transform(q, &p),
        |q| Octahedral::actives(q, &p),
        |a| *Octahedral::forward(a, &p).branches(),
        |q| Octahedral::jp(q, &p).singular_values().min(),
    );
    println!(
        "octahedral: {near} starts near a singular set, {:.2} modes per actuation",
        modes as f64 / 1000.0
    );
    // coplanar anchors: each mode has its mirror through the base plane
    assert_eq!(modes % 2, 0);
}

#[test]
fn the_six_three_platform_finds_every_start_and_each_mode_closes_the_legs() {
    let p = SixThreeParams::default();
    let (near, modes) = round_trips(
        1000,
        0x5eed_0002,
        |q| SixThree::transform(q, &p),
        |q| SixThree::actives(q, &p),
        |a| *SixThree::forward(a, &p).branches(),
        |q| SixThree::jp(q, &p).singular_values().min(),
    );
    println!(
        "6-3: {near} starts near a singular set, {:.2} modes per actuation",
        modes as f64 / 1000.0
    );
}

/// Newton's method from `starts` random guesses on each of `n` actuations: every mode it
/// reaches is one the solver returned (the solver's count is complete). The actuations where
/// it reached every mode the solver has, and the Newton solves that converged.
fn newton_reaches_no_other_mode(
    (n, starts, seed): (usize, usize, u64),
    transform: impl Fn(&[f64; 6]) -> Matrix4<f64>,
    actives: impl Fn(&[f64; 6]) -> [f64; 6],
    modes_of: impl Fn(&[f64; 6]) -> Vec<[f64; 6]>,
    near: impl Fn(&[f64; 6], &[f64; 6]) -> Option<[f64; 6]>,
) -> (usize, usize) {
    let mut rng = Rng(seed);
    let (mut all, mut reached) = (0, 0);
    for _ in 0..n {
        let legs = actives(&pose(&mut rng));
        let modes: Vec<Matrix4<f64>> = modes_of(&legs).iter().map(&transform).collect();
        let mut seen = vec![false; modes.len()];
        for _ in 0..starts {
            let guess = [
                rng.range(-1.5, 1.5),
                rng.range(-1.5, 1.5),
                rng.range(-1.5, 1.5),
                rng.range(-3.0, 3.0),
                rng.range(-1.5, 1.5),
                rng.range(-3.0, 3.0),
            ];
            let Some(q) = near(&legs, &guess) else {
                continue;
            };
            reached += 1;
            let t = transform(&q);
            let Some(k) = modes.iter().position(|m| gap(m, &t) < 1e-7) else {
                panic!("Newton reached a mode the solver misses: {q:?} for {legs:?}");
            };
            seen[k] = true;
        }
        all += usize::from(seen.iter().all(|s| *s));
    }
    (all, reached)
}

#[test]
fn newton_from_many_starts_reaches_no_mode_the_solvers_miss() {
    let p = SixThreeParams::default();
    let (all, reached) = newton_reaches_no_other_mode(
        (1000, 40, 0x5eed_0003),
        |q| SixThree::transform(q, &p),
        |q| SixThree::actives(q, &p),
        |a| {
            SixThree::forward(a, &p)
                .solutions()
                .map(|(_, q)| *q)
                .collect()
        },
        |a, g| SixThree::forward_near(a, g, &p).ok().map(|s| s.joints),
    );
    println!("6-3: Newton reached every mode at {all} of 1000 actuations ({reached} solves)");
    assert!(reached > 5_000, "{reached}");
    let p = OctahedralParams::default();
    let (all, reached) = newton_reaches_no_other_mode(
        (1000, 40, 0x5eed_0004),
        |q| Octahedral::transform(q, &p),
        |q| Octahedral::actives(q, &p),
        |a| {
            Octahedral::forward(a, &p)
                .solutions()
                .map(|(_, q)| *q)
                .collect()
        },
        |a, g| Octahedral::forward_near(a, g, &p).ok().map(|s| s.joints),
    );
    println!(
        "octahedral: Newton reached every mode at {all} of 1000 actuations ({reached} solves)"
    );
    assert!(reached > 5_000, "{reached}");
}

#[test]
fn platforms_outside_the_class_get_the_reason() {
    let octahedral = include_str!("../../generated/models/octahedral.dh");
    // both legs to B1 from A1's place (a second name for it): its circle is no circle
    let one_anchor = octahedral
        .replace(
            "A1 in base = [1, 0, 0];",
            "A1 in base = [1, 0, 0];\n A0 in base = [1, 0, 0];",
        )
        .replace("L2 = B1 - A2;", "L2 = B1 - A0;");
    let Err(e) = codegen::expand_declaration(&one_anchor) else {
        panic!("two legs from one anchor to one point expanded");
    };
    assert!(
        e.message
            .contains("the two legs to `B1` start at one anchor"),
        "{}",
        e.message
    );
    // four points on each body: paired on neither side
    let six = octahedral
        .replace(
            "B3 in end = [-0.2, -0.45, 0];",
            "B3 in end = [-0.2, -0.45, 0];\n B4 in end = [0.1, 0.1, 0];\n A4 in base = [0, 1, 0];",
        )
        .replace("L6 = B3 - A1;", "L6 = B4 - A4;");
    let Err(e) = codegen::expand_declaration(&six) else {
        panic!("a platform paired on neither side expanded");
    };
    assert!(
        e.message.contains("the legs meet the platform at 4 points"),
        "{}",
        e.message
    );
    assert!(
        e.message.contains("not a platform held at three points"),
        "{}",
        e.message
    );
}

#[test]
fn lengths_no_platform_takes_are_typed_branches() {
    let p = OctahedralParams::default();
    let legs = Octahedral::actives(&[0.0, 0.0, 0.8, 0.1, 0.0, 0.0], &p);
    let mut bad = legs;
    bad[2] = f64::NAN;
    assert!(Octahedral::forward(&bad, &p)
        .iter()
        .all(|b| matches!(b, ForwardBranch::NotFinite { .. })));
    // a negative length, two spheres that do not meet, lengths too large to square
    for (k, v) in [(0, -0.5), (1, 10.0), (3, 1e200)] {
        let mut far = legs;
        far[k] = v;
        let s = Octahedral::forward(&far, &p);
        assert!(
            s.iter()
                .all(|b| matches!(b, ForwardBranch::Infeasible { .. })),
            "{k} {v}: {:?}",
            s.iter().next()
        );
    }
    // all legs at a tenth: the platform's sides do not fit between the circles
    let short = legs.map(|l| l * 0.1);
    assert!(Octahedral::forward(&short, &p).solutions().next().is_none());
}

#[test]
fn millimetres_and_a_tool_change_nothing_but_the_units() {
    let p = SixThreeMmParams::default();
    let mut rng = Rng(0x5eed_0005);
    for _ in 0..200 {
        let q = pose(&mut rng);
        let q = [
            q[0] * 1000.0,
            q[1] * 1000.0,
            q[2] * 1000.0,
            q[3],
            q[4],
            q[5],
        ];
        let want = SixThreeMm::transform(&q, &p);
        let legs = SixThreeMm::actives(&q, &p);
        let modes = SixThreeMm::forward(&legs, &p);
        let nearest = (modes.solutions())
            .map(|(_, m)| {
                let t = SixThreeMm::transform(m, &p);
                (0..3)
                    .map(|r| (t[(r, 3)] - want[(r, 3)]).abs() / 1000.0)
                    .chain(
                        (0..3)
                            .flat_map(|r| (0..3).map(move |c| (r, c)))
                            .map(|(r, c)| (t[(r, c)] - want[(r, c)]).abs()),
                    )
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        let sigma = SixThreeMm::jp(&q, &p).singular_values().min() / 1000.0;
        let tolerance = if sigma < 1e-3 { 1e-6 } else { 1e-9 };
        assert!(nearest < tolerance, "{q:?}: {nearest} (sigma {sigma})");
    }
}

#[test]
fn a_platform_held_by_three_base_points_is_solved_from_its_side() {
    assert!(ThreeSix::FORWARD_ELIMINATION.starts_with("the base holding the platform"));
    assert!(ThreeSix::FORWARD_PLAN.inverted && !SixThree::FORWARD_PLAN.inverted);
    let p = ThreeSixParams::default();
    let (near, modes) = round_trips(
        1000,
        0x5eed_0006,
        |q| ThreeSix::transform(q, &p),
        |q| ThreeSix::actives(q, &p),
        |a| *ThreeSix::forward(a, &p).branches(),
        |q| ThreeSix::jp(q, &p).singular_values().min(),
    );
    println!(
        "3-6: {near} starts near a singular set, {:.2} modes per actuation",
        modes as f64 / 1000.0
    );
    let (all, reached) = newton_reaches_no_other_mode(
        (300, 40, 0x5eed_0007),
        |q| ThreeSix::transform(q, &p),
        |q| ThreeSix::actives(q, &p),
        |a| {
            ThreeSix::forward(a, &p)
                .solutions()
                .map(|(_, q)| *q)
                .collect()
        },
        |a, g| ThreeSix::forward_near(a, g, &p).ok().map(|s| s.joints),
    );
    println!("3-6: Newton reached every mode at {all} of 300 actuations ({reached} solves)");
    assert!(reached > 1_000, "{reached}");
}

/// Near a type A singularity of the octahedral platform (two modes meeting), at distances
/// from 1e-2 to 1e-8 along the platform's height: no NaN, every solved mode closing the legs,
/// and down to 1e-6 the start's pose found to 1e-5 or the meeting reported as a degenerate
/// branch. The accuracy at each distance is printed.
#[test]
fn near_a_type_a_singularity_the_platform_s_branches_stay_typed() {
    let p = OctahedralParams::default();
    let mut rng = Rng(0x5eed_0008);
    let mut reported: Vec<(f64, f64)> = Vec::new();
    let mut crossings = 0;
    for _ in 0..2000 {
        if crossings == 10 {
            break;
        }
        let q0 = pose(&mut rng);
        let at = |z: f64| [q0[0], q0[1], z, q0[3], q0[4], q0[5]];
        let det = |z: f64| Octahedral::det_jp(&at(z), &p);
        // a sign change of det J_p along the height, bisected to the singular height
        let Some(a) = sign_change(det, 0.2, 0.05, 40) else {
            continue;
        };
        crossings += 1;
        for e in 2..=8 {
            let d = 10f64.powi(-e);
            let q = at(a + d);
            let want = Octahedral::transform(&q, &p);
            let legs = Octahedral::actives(&q, &p);
            let sols = Octahedral::forward(&legs, &p);
            let mut nearest = f64::INFINITY;
            for s in sols.iter().filter_map(|b| b.solved()) {
                assert!(s.iter().all(|x| x.is_finite()));
                let back = Octahedral::actives(s, &p);
                for (x, y) in back.iter().zip(&legs) {
                    assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "d = {d:e}: {s:?}");
                }
                nearest = nearest.min(gap(&Octahedral::transform(s, &p), &want));
            }
            let meeting = sols
                .iter()
                .any(|b| matches!(b, ForwardBranch::Degenerate { .. }));
            assert!(
                nearest < 1e-5 || meeting || e > 6,
                "d = {d:e}: nearest mode {nearest:e} from the start"
            );
            reported.push((d, nearest));
        }
    }
    assert_eq!(crossings, 10);
    for e in 2..=8 {
        let d = 10f64.powi(-e);
        let worst = (reported.iter())
            .filter(|(x, _)| *x == d)
            .map(|(_, n)| *n)
            .fold(0.0f64, f64::max);
        println!("octahedral at {d:e} from a type A singularity: the start within {worst:e}");
    }
}
