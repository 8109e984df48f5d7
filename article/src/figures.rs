//! The data of the article's figures 9-16, computed from the generated functions: singular
//! sets are traced in joint space (where a singularity factor vanishes) and mapped to the
//! actuated joints through the legs; manipulability maps come from the forward solution in
//! the worked example's assembly mode.

use crate::analysis::manipulability_of_actives;
use dh_runtime::{trig_roots, TrigRoots};
use generated::hybrid::{Hybrid, HybridParams};

/// A curve or a point set, with a label.
#[derive(Clone, Debug, PartialEq)]
pub struct Series<const N: usize> {
    /// The legend label.
    pub label: String,
    /// The points.
    pub points: Vec<[f64; N]>,
}

/// `n` values from `lo` to `hi` inclusive.
fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64)
}

/// The index of the type-A factor that involves exactly the joints `with` among the first
/// `upto` joints.
fn factor_with(with: &[usize], upto: usize) -> Option<usize> {
    (0..Hybrid::SINGULARITY_TEXT.len()).find(|&k| {
        Hybrid::SINGULARITY_TYPES[k] == 'A'
            && (0..upto).all(|j| Hybrid::SINGULARITY_JOINTS[k][j] == with.contains(&j))
    })
}

/// The roots in joint `j` of factor `k`, a polynomial of degree one in `cos`, `sin` of that
/// joint (`A cos + B sin + C`, read off at 0, pi/2 and pi), the other joints as in `q`.
fn factor_roots(k: usize, j: usize, q: &[f64; 6], p: &HybridParams) -> TrigRoots {
    let at = |x: f64| {
        let mut q = *q;
        q[j] = x;
        Hybrid::singularity_factors(&q, p)[k]
    };
    let (f0, f1, f2) = (
        at(0.0),
        at(std::f64::consts::FRAC_PI_2),
        at(std::f64::consts::PI),
    );
    let (a, c) = ((f0 - f2) / 2.0, (f0 + f2) / 2.0);
    trig_roots(a, f1 - c, c)
}

/// Point sets labelled `branch 1`, `branch 2`, ...
fn numbered<const N: usize>(branches: Vec<Vec<[f64; N]>>) -> Vec<Series<N>> {
    branches
        .into_iter()
        .enumerate()
        .map(|(b, points)| Series {
            label: format!("branch {}", b + 1),
            points,
        })
        .collect()
}

fn leg_length(q: &[f64; 6], p: &HybridParams, leg: &str) -> f64 {
    let k = Hybrid::LEGS.iter().position(|l| *l == leg).unwrap_or(0);
    Hybrid::leg_squared(q, p)[k].sqrt()
}

/// Fig. 9: the type A case 1 singularity (Eq. 76) in the `theta2`-`L2` plane, two branches.
pub fn fig9(p: &HybridParams, n: usize) -> Vec<Series<2>> {
    let Some(k) = factor_with(&[0, 1], 3) else {
        return Vec::new();
    };
    let mut branches = vec![Vec::new(), Vec::new()];
    for t2 in linspace(-std::f64::consts::PI, std::f64::consts::PI, n) {
        let q = [0.0, t2, 0.0, 0.0, 0.0, 1.0];
        if let TrigRoots::Two(r) = factor_roots(k, 0, &q, p) {
            for (b, t1) in r.iter().enumerate() {
                let mut q = q;
                q[0] = *t1;
                branches[b].push([t2, leg_length(&q, p, "L2")]);
            }
        }
    }
    numbered(branches)
}

/// Fig. 10: the type A case 2 singularity (Eq. 81) in `theta2`-`L2`-`L3` space, four
/// branches (two `theta1` from `L2`, two `theta3` from the factor).
pub fn fig10(p: &HybridParams, n: usize) -> Vec<Series<3>> {
    let Some(k) = factor_with(&[0, 1, 2], 3) else {
        return Vec::new();
    };
    let mut branches = vec![Vec::new(); 4];
    let known_of = |t2: f64, l2: f64| {
        let mut known = [0.0; 10];
        known[1] = t2;
        known[Hybrid::ACTIVE_INDEX[1]] = l2;
        known
    };
    for t2 in linspace(0.1, std::f64::consts::PI - 0.1, n) {
        for l2 in linspace(20.0, 120.0, n) {
            let [a, b, c] = Hybrid::FORWARD_STEPS[0](&known_of(t2, l2), p);
            let TrigRoots::Two(t1s) = trig_roots(a, b, c) else {
                continue;
            };
            for (i, t1) in t1s.iter().enumerate() {
                let q = [*t1, t2, 0.0, 0.0, 0.0, 1.0];
                if let TrigRoots::Two(t3s) = factor_roots(k, 2, &q, p) {
                    for (j, t3) in t3s.iter().enumerate() {
                        let mut q = q;
                        q[2] = *t3;
                        branches[2 * i + j].push([t2, l2, leg_length(&q, p, "L3")]);
                    }
                }
            }
        }
    }
    numbered(branches)
}

/// Upper legs `(L4, L5, L6)` at `theta4`, `theta5`, `L4`.
fn upper_legs(t4: f64, t5: f64, l4: f64, p: &HybridParams) -> [f64; 3] {
    let q = [0.0, 1.0, 0.0, t4, t5, l4];
    [l4, leg_length(&q, p, "L5"), leg_length(&q, p, "L6")]
}

/// Fig. 11: the type A case 3 singularity `s4 = 0` (Eq. 85) in `L4`-`L5`-`L6` space.
pub fn fig11(p: &HybridParams, n: usize) -> Vec<Series<3>> {
    [0.0, std::f64::consts::PI]
        .iter()
        .map(|&t4| Series {
            label: format!("theta4 = {t4:.4}"),
            points: linspace(-1.5, 1.5, n)
                .flat_map(|t5| linspace(30.0, 90.0, n).map(move |l4| upper_legs(t4, t5, l4, p)))
                .collect(),
        })
        .collect()
}

/// Fig. 12: the singularity `c5 = 0` (Eq. 96, 97), where the step for `theta5` (Eq. 31,
/// `a cos + b sin + c`) holds with `sin theta5 = ±1`: `L6` solved for each `(L4, L5)`.
pub fn fig12(p: &HybridParams, n: usize) -> Vec<Series<3>> {
    let step = Hybrid::FORWARD_UNKNOWNS
        .iter()
        .position(|&u| u == 4)
        .unwrap_or(2);
    let residual = |sign: f64, l4: f64, l5: f64, l6: f64| {
        let mut known = [0.0; 10];
        known[5] = l4;
        known[Hybrid::ACTIVE_INDEX[4]] = l5;
        known[Hybrid::ACTIVE_INDEX[5]] = l6;
        let [_, b, c] = Hybrid::FORWARD_STEPS[step](&known, p);
        sign * b + c
    };
    [1.0, -1.0]
        .iter()
        .map(|&sign| {
            let mut points = Vec::new();
            for l4 in linspace(30.0, 90.0, n) {
                for l5 in linspace(30.0, 100.0, n) {
                    // bisection for L6 in (0, 200]: the residual grows with L6
                    let (mut lo, mut hi) = (1e-6, 200.0);
                    let (rlo, rhi) = (residual(sign, l4, l5, lo), residual(sign, l4, l5, hi));
                    if rlo.signum() == rhi.signum() {
                        continue;
                    }
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if residual(sign, l4, l5, mid).signum() == rlo.signum() {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    points.push([l4, l5, 0.5 * (lo + hi)]);
                }
            }
            Series {
                label: format!("sin theta5 = {sign}"),
                points,
            }
        })
        .collect()
}

/// A manipulability map: `w_m` (SI) over two actives for each of three values of a third.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// The names of the swept actives and of the one held at each panel's value.
    pub axes: [&'static str; 3],
    /// For each panel: the held value and `[x, y, w_m]` (unreachable points left out).
    pub panels: Vec<(f64, Vec<[f64; 3]>)>,
}

fn sweep(
    p: &HybridParams,
    base: [f64; 6],
    idx: [usize; 3],
    held: [f64; 3],
    ranges: [(f64, f64); 2],
    n: usize,
) -> Map {
    let branch = crate::analysis::worked_example_branch();
    let panels = held
        .iter()
        .map(|&h| {
            let mut pts = Vec::new();
            for x in linspace(ranges[0].0, ranges[0].1, n) {
                for y in linspace(ranges[1].0, ranges[1].1, n) {
                    let mut a = base;
                    a[idx[2]] = h;
                    a[idx[0]] = x;
                    a[idx[1]] = y;
                    if let Ok(w) = manipulability_of_actives(&a, p, branch) {
                        pts.push([x, y, w]);
                    }
                }
            }
            (h, pts)
        })
        .collect();
    Map {
        axes: [
            Hybrid::ACTIVE[idx[0]],
            Hybrid::ACTIVE[idx[1]],
            Hybrid::ACTIVE[idx[2]],
        ],
        panels,
    }
}

use crate::designs::EQ69_ACTIVE as EQ_69;

/// Fig. 13 (Fig. 15 for another design): `w_m` over `L2`, `L3` for three `theta2`, the upper
/// actives of Eq. 69.
pub fn lower_map(p: &HybridParams, n: usize) -> Map {
    let t = std::f64::consts::FRAC_PI_3;
    sweep(
        p,
        EQ_69,
        [1, 2, 0],
        [t - 0.2, t, t + 0.2],
        [(30.0, 70.0), (60.0, 100.0)],
        n,
    )
}

/// Fig. 14 (Fig. 16): `w_m` over `L5`, `L6` for three `L4`, the lower actives of Eq. 69.
pub fn upper_map(p: &HybridParams, n: usize) -> Map {
    sweep(
        p,
        EQ_69,
        [4, 5, 3],
        [50.0, 60.0, 70.0],
        [(40.0, 80.0), (50.0, 90.0)],
        n,
    )
}
