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

/// Value `i` of `n` from `lo` to `hi` inclusive.
fn grid_value(lo: f64, hi: f64, n: usize, i: usize) -> f64 {
    lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64
}

/// `n` values from `lo` to `hi` inclusive.
fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| grid_value(lo, hi, n, i))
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

/// The range of `theta2` of Fig. 9 and 10 (rad): one range, so the curve of Fig. 9 is a
/// section of Fig. 10's surfaces; the ends stop short of `s2 = 0` (type B).
pub const THETA2_RANGE: (f64, f64) = (0.05, std::f64::consts::PI - 0.05);

/// Fig. 9: the type A case 1 singularity (Eq. 76) in the `theta2`-`L2` plane, two branches.
pub fn fig9(p: &HybridParams, n: usize) -> Vec<Series<2>> {
    let Some(k) = factor_with(&[0, 1], 3) else {
        return Vec::new();
    };
    let mut branches = vec![Vec::new(), Vec::new()];
    for t2 in linspace(THETA2_RANGE.0, THETA2_RANGE.1, n) {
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
    for t2 in linspace(THETA2_RANGE.0, THETA2_RANGE.1, n) {
        for l2 in linspace(20.0, 120.0, n) {
            let [a, b, c, ..] = Hybrid::FORWARD_STEPS[0](&known_of(t2, l2), p);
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

/// The branches of a figure as one point set: Fig. 10's overall surface.
pub fn overall<const N: usize>(branches: &[Series<N>], label: &str) -> Series<N> {
    Series {
        label: label.to_string(),
        points: branches.iter().flat_map(|s| s.points.clone()).collect(),
    }
}

/// Upper legs `(L4, L5, L6)` at `theta4`, `theta5`, `L4`.
fn upper_legs(t4: f64, t5: f64, l4: f64, p: &HybridParams) -> [f64; 3] {
    let q = [0.0, 1.0, 0.0, t4, t5, l4];
    [l4, leg_length(&q, p, "L5"), leg_length(&q, p, "L6")]
}

/// Fig. 11: the type A case 3 singularity `s4 = 0` (Eq. 85) in `L4`-`L5`-`L6` space: one
/// surface, traced from both `theta4 = 0` and `theta4 = pi`.
pub fn fig11(p: &HybridParams, n: usize) -> Vec<Series<3>> {
    let points = [0.0, std::f64::consts::PI]
        .iter()
        .flat_map(|&t4| {
            let half = std::f64::consts::FRAC_PI_2;
            linspace(-half, half, n).flat_map(move |t5| {
                linspace(30.0, 90.0, n).map(move |l4| upper_legs(t4, t5, l4, p))
            })
        })
        .collect();
    vec![Series {
        label: "s4 = 0 (theta4 = 0 and pi)".into(),
        points,
    }]
}

/// Fig. 12, corrected: the singular set `c5 = 0` in `L4`-`L5`-`L6` space, the image of
/// `theta5 = ±pi/2` through the legs. There `theta4` drops out of both upper legs, so for each
/// `L4` one `(L5, L6)` per sign: two curves, not the surfaces of Eq. 96-97 (README, Errata).
pub fn fig12(p: &HybridParams, n: usize) -> Vec<Series<3>> {
    [1.0f64, -1.0]
        .iter()
        .map(|&sign| Series {
            label: format!("theta5 = {}pi/2", if sign > 0.0 { "" } else { "-" }),
            points: linspace(30.0, 90.0, n)
                .map(|l4| upper_legs(0.0, sign * std::f64::consts::FRAC_PI_2, l4, p))
                .collect(),
        })
        .collect()
}

/// The surfaces of Eq. 96-97 as printed (the step for `theta5`, Eq. 31, with
/// `sin theta5 = ±1`; `L6` solved for each `(L4, L5)`): they contain Fig. 12's curves, but off
/// them Eq. 32 has no root with `c5 = 0`, so they are not singular there.
pub fn fig12_printed_surfaces(p: &HybridParams, n: usize) -> Vec<Series<3>> {
    let step = Hybrid::FORWARD_UNKNOWNS
        .iter()
        .position(|&u| u == 4)
        .unwrap_or(2);
    let residual = |sign: f64, l4: f64, l5: f64, l6: f64| {
        let mut known = [0.0; 10];
        known[5] = l4;
        known[Hybrid::ACTIVE_INDEX[4]] = l5;
        known[Hybrid::ACTIVE_INDEX[5]] = l6;
        let [_, b, c, ..] = Hybrid::FORWARD_STEPS[step](&known, p);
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
                label: format!("Eq. {} as printed", if sign > 0.0 { 96 } else { 97 }),
                points,
            }
        })
        .collect()
}

/// A manipulability map: `w_m` (SI) on a grid over two actives for each of three values of
/// a third.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// The names of the swept actives and of the one held at each panel's value.
    pub axes: [&'static str; 3],
    /// The ranges of the two swept actives.
    pub ranges: [(f64, f64); 2],
    /// Grid points per swept active.
    pub n: usize,
    /// The panels, one per held value.
    pub panels: Vec<Panel>,
}

/// One panel of a [`Map`].
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The value of the held active.
    pub held: f64,
    /// `w_m` at grid point `(i, j)` (`i` along the first swept active) at `i * n + j`; `None`
    /// where the design does not reach.
    pub w: Vec<Option<f64>>,
}

/// Where a panel's `w_m` is largest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// The swept actives there.
    pub at: [f64; 2],
    /// `w_m` there.
    pub w: f64,
    /// Whether a grid neighbour is out of reach: the peak is then on the reach boundary, a
    /// type A singularity, where `det J_p -> 0` makes `w_m` grow without bound.
    pub on_reach_boundary: bool,
}

impl Map {
    /// The value of the first (`axis` 0) or second swept active at grid index `i`.
    pub fn value(&self, axis: usize, i: usize) -> f64 {
        let (lo, hi) = self.ranges[axis];
        grid_value(lo, hi, self.n, i)
    }

    /// The reachable points of panel `k` as `[x, y, w_m]`.
    pub fn points(&self, k: usize) -> impl Iterator<Item = [f64; 3]> + '_ {
        let n = self.n;
        self.panels[k]
            .w
            .iter()
            .enumerate()
            .filter_map(move |(ij, w)| w.map(|w| [self.value(0, ij / n), self.value(1, ij % n), w]))
    }

    /// The largest `w_m` of panel `k`, if any point is reachable.
    pub fn peak(&self, k: usize) -> Option<Peak> {
        let n = self.n;
        let w = &self.panels[k].w;
        let (ij, best) = w
            .iter()
            .enumerate()
            .filter_map(|(ij, w)| w.map(|w| (ij, w)))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        let (i, j) = (ij / n, ij % n);
        let unreachable = |di: isize, dj: isize| {
            let (a, b) = (i as isize + di, j as isize + dj);
            (0..n as isize).contains(&a)
                && (0..n as isize).contains(&b)
                && w[a as usize * n + b as usize].is_none()
        };
        Some(Peak {
            at: [self.value(0, i), self.value(1, j)],
            w: best,
            on_reach_boundary: (-1..=1)
                .flat_map(|di| (-1..=1).map(move |dj| (di, dj)))
                .any(|(di, dj)| unreachable(di, dj)),
        })
    }

    /// The smallest and largest `w_m` over every panel.
    pub fn w_range(&self) -> Option<(f64, f64)> {
        let all = self.panels.iter().flat_map(|p| p.w.iter().flatten());
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
            (a.min(w), b.max(w))
        });
        (lo <= hi).then_some((lo, hi))
    }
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
    let mut map = Map {
        axes: [
            Hybrid::ACTIVE[idx[0]],
            Hybrid::ACTIVE[idx[1]],
            Hybrid::ACTIVE[idx[2]],
        ],
        ranges,
        n,
        panels: Vec::new(),
    };
    map.panels = held
        .iter()
        .map(|&h| {
            let w = (0..n * n)
                .map(|ij| {
                    let mut a = base;
                    a[idx[2]] = h;
                    a[idx[0]] = map.value(0, ij / n);
                    a[idx[1]] = map.value(1, ij % n);
                    manipulability_of_actives(&a, p, branch).ok()
                })
                .collect();
            Panel { held: h, w }
        })
        .collect();
    map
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
