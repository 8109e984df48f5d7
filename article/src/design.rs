//! The optimal design of Section 7: the nested max-min of Eq. 99, split as Eq. 100 (lower
//! parameters against the lower motion range) and Eq. 101 (upper parameters against the upper
//! motion range, with the lower optimum).
//!
//! Method: an exhaustive search on grids, in parallel. The article discretizes both levels
//! too; on the grids the result is the exact max-min (no local optimum, no tuning, the same
//! answer on every run), and the inner minimum, a non-smooth function of the parameters, is
//! what a gradient or surrogate method handles worst. A point of the motion range the design
//! cannot reach (no real forward solution in the chosen assembly mode) or where `J_p` is
//! singular counts as `w_m = 0`: the design fails that motion.

use crate::analysis::manipulability_of_actives;
use generated::hybrid::HybridParams;
use rayon::prelude::*;

/// `steps` evenly spaced values from `lo` to `hi` inclusive (`lo` alone when `steps` is 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The smallest value.
    pub lo: f64,
    /// The largest value.
    pub hi: f64,
    /// How many values (the ends included).
    pub steps: usize,
}

impl Grid {
    /// `steps` values from `lo` to `hi`.
    pub fn new(lo: f64, hi: f64, steps: usize) -> Grid {
        Grid { lo, hi, steps }
    }
    /// Value `i`; a grid of one value is the middle of its range (the design a range is
    /// centred on, such as Eq. 68).
    pub fn value(&self, i: usize) -> f64 {
        if self.steps <= 1 {
            0.5 * (self.lo + self.hi)
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.steps - 1) as f64
        }
    }
    /// The number of values.
    pub fn len(&self) -> usize {
        self.steps.max(1)
    }
    /// Whether there is no value.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// The points of a 3-dimensional grid, in order.
fn points(g: &[Grid; 3]) -> impl Iterator<Item = [f64; 3]> + '_ {
    let (n0, n1, n2) = (g[0].len(), g[1].len(), g[2].len());
    (0..n0 * n1 * n2).map(move |i| {
        [
            g[0].value(i / (n1 * n2)),
            g[1].value(i / n2 % n1),
            g[2].value(i % n2),
        ]
    })
}

/// The search: parameter grids, motion ranges and the fixed values of the other level.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignSpace {
    /// `L1, b2, b3x` (Eq. 100).
    pub lower_params: [Grid; 3],
    /// `b3z, h1, h2` (Eq. 101).
    pub upper_params: [Grid; 3],
    /// `theta2, L2, L3` (rad, cm).
    pub lower_motion: [Grid; 3],
    /// `L4, L5, L6` (cm).
    pub upper_motion: [Grid; 3],
    /// The actives of the level not being varied (Eq. 69 by default), `[theta2, L2..L6]`.
    pub fixed_active: [f64; 6],
    /// `b3z, h1, h2` while Eq. 100 is solved (the article's "heuristic" values; Eq. 68).
    pub upper_start: [f64; 3],
    /// The forward branch (assembly mode) the motion is made in.
    pub branch: usize,
}

impl DesignSpace {
    /// ±`spread` around Eq. 68 in `param_steps` values per parameter, each range widened to
    /// take in the article's optimum (Eq. 102, whose `b3x = 20` lies 42% below Eq. 68's), and
    /// motion ranges near Eq. 69 that the Eq. 68 design reaches throughout (`theta2` 1.0-1.3
    /// rad, `L2` 50-56, `L3` 76-86, `L4` 58-66, `L5` 60-66, `L6` 64-70 cm) in `motion_steps`
    /// values.
    pub fn around_the_article(spread: f64, param_steps: usize, motion_steps: usize) -> Self {
        let d = HybridParams::default();
        let e = crate::designs::EQ102;
        // a grid of one value is Eq. 68 itself (the middle of an unwidened range)
        let widen = param_steps > 1;
        let around = |v: f64, article: f64| {
            let (lo, hi) = (v * (1.0 - spread), v * (1.0 + spread));
            match widen {
                true => Grid::new(lo.min(article), hi.max(article), param_steps),
                false => Grid::new(lo, hi, param_steps),
            }
        };
        let a = crate::designs::EQ69_ACTIVE;
        let m = |v: f64, r: f64| Grid::new(v - r, v + r, motion_steps);
        DesignSpace {
            lower_params: [around(d.L1, e.L1), around(d.b2, e.b2), around(d.b3x, e.b3x)],
            upper_params: [around(d.b3z, e.b3z), around(d.h1, e.h1), around(d.h2, e.h2)],
            lower_motion: [m(1.15, 0.15), m(53.0, 3.0), m(81.0, 5.0)],
            upper_motion: [m(62.0, 4.0), m(63.0, 3.0), m(67.0, 3.0)],
            fixed_active: a,
            upper_start: [d.b3z, d.h1, d.h2],
            branch: crate::analysis::worked_example_branch(),
        }
    }

    /// The parameters of `p` at an end of their search range (`L1, b2, b3x, b3z, h1, h2`
    /// order): an optimum there may lie outside the box.
    pub fn on_edges(&self, p: &HybridParams) -> Vec<&'static str> {
        let values = [p.L1, p.b2, p.b3x, p.b3z, p.h1, p.h2];
        let grids = self.lower_params.iter().chain(&self.upper_params);
        ["L1", "b2", "b3x", "b3z", "h1", "h2"]
            .into_iter()
            .zip(grids.zip(values))
            .filter(|(_, (g, v))| {
                g.len() > 1 && {
                    let tol = 1e-9 * (1.0 + g.hi.abs());
                    (v - g.lo).abs() <= tol || (v - g.hi).abs() <= tol
                }
            })
            .map(|(name, _)| name)
            .collect()
    }

    /// Evaluations of `w_m` one run of [`optimize`] makes.
    pub fn evaluations(&self) -> u64 {
        let n = |g: &[Grid; 3]| g.iter().map(|x| x.len() as u64).product::<u64>();
        n(&self.lower_params) * n(&self.lower_motion)
            + n(&self.upper_params) * n(&self.upper_motion)
    }
}

/// The minimum of `w_m` (SI) over `motion`, the actives `slots` (indices into
/// `[theta2, L2, ..., L6]`) swept and the others at `space.fixed_active`.
fn min_over(space: &DesignSpace, p: &HybridParams, motion: &[Grid; 3], slots: [usize; 3]) -> f64 {
    points(motion)
        .map(|x| {
            let mut a = space.fixed_active;
            for (slot, v) in slots.iter().zip(x) {
                a[*slot] = v;
            }
            manipulability_of_actives(&a, p, space.branch).unwrap_or(0.0)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The minimum of `w_m` (SI) over the lower motion range.
pub fn min_over_lower(space: &DesignSpace, p: &HybridParams) -> f64 {
    min_over(space, p, &space.lower_motion, [0, 1, 2])
}

/// The minimum of `w_m` (SI) over the upper motion range.
pub fn min_over_upper(space: &DesignSpace, p: &HybridParams) -> f64 {
    min_over(space, p, &space.upper_motion, [3, 4, 5])
}

/// The best design found and its figures of merit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    /// The design.
    pub params: HybridParams,
    /// The minimum of `w_m` over the lower motion range (Eq. 100's objective).
    pub min_lower: f64,
    /// The minimum of `w_m` over the upper motion range (Eq. 101's objective).
    pub min_upper: f64,
}

/// Evaluates a given design on the same ranges.
pub fn evaluate(space: &DesignSpace, p: &HybridParams) -> Design {
    Design {
        params: *p,
        min_lower: min_over_lower(space, p),
        min_upper: min_over_upper(space, p),
    }
}

/// A level of the search: Eq. 100 over the lower parameters, or Eq. 101 over the upper ones
/// with the lower optimum (its grid point) fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Eq. 100: `L1, b2, b3x` against the lower motion range.
    Lower,
    /// Eq. 101: `b3z, h1, h2` against the upper motion range, with the lower grid point
    /// `lower` (an index into the lower parameter grid).
    Upper {
        /// The lower optimum's index in the lower parameter grid.
        lower: usize,
    },
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stage::Lower => write!(f, "the lower level"),
            Stage::Upper { lower } => {
                write!(
                    f,
                    "the upper level (the lower optimum at grid point {lower})"
                )
            }
        }
    }
}

/// A deterministic slice of a level's grid: the points `i` with `i % count == index`, so that
/// every shard gets points from everywhere in the grid (where the design fails the motion the
/// evaluation is cheaper) and `count` shards together cover it once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// How many shards the grid is cut into.
    pub count: usize,
}

impl Shard {
    /// The whole grid as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };
}

/// A shard's result: the best point of its slice (ties go to the earlier point) and its
/// score, or `None` for a slice with no point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Partial {
    /// The level searched.
    pub stage: Stage,
    /// The slice searched.
    pub shard: Shard,
    /// `(grid index, min w_m)` of the best point.
    pub best: Option<(usize, f64)>,
    /// How many grid points the slice holds.
    pub points: usize,
}

/// Why partial results do not merge into a level's optimum.
#[derive(Clone, Debug, PartialEq)]
pub enum MergeError {
    /// No partial result was given.
    Empty,
    /// Two results are of different levels, or of different shard counts.
    Mixed(String),
    /// A shard appears twice.
    Repeated(usize),
    /// Shards are missing (their indices).
    Missing(Vec<usize>),
}

impl std::fmt::Display for MergeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MergeError::Empty => write!(f, "no partial result to merge"),
            MergeError::Mixed(m) => write!(f, "the partial results do not belong together: {m}"),
            MergeError::Repeated(k) => write!(f, "shard {k} is given twice"),
            MergeError::Missing(k) => write!(f, "shards {k:?} are missing"),
        }
    }
}

impl std::error::Error for MergeError {}

/// The design a grid point of `stage` stands for.
fn design_at(space: &DesignSpace, stage: Stage, i: usize) -> HybridParams {
    let lower = |x: [f64; 3]| HybridParams {
        L1: x[0],
        b2: x[1],
        b3x: x[2],
        b3z: space.upper_start[0],
        h1: space.upper_start[1],
        h2: space.upper_start[2],
    };
    match stage {
        Stage::Lower => lower(point(&space.lower_params, i)),
        Stage::Upper { lower: l } => {
            let x = point(&space.upper_params, i);
            HybridParams {
                b3z: x[0],
                h1: x[1],
                h2: x[2],
                ..lower(point(&space.lower_params, l))
            }
        }
    }
}

/// Point `i` of a 3-dimensional grid (the order of [`points`]).
fn point(g: &[Grid; 3], i: usize) -> [f64; 3] {
    let (n1, n2) = (g[1].len(), g[2].len());
    [
        g[0].value(i / (n1 * n2)),
        g[1].value(i / n2 % n1),
        g[2].value(i % n2),
    ]
}

/// The number of points of a level's grid.
pub fn grid_points(space: &DesignSpace, stage: Stage) -> usize {
    let g = match stage {
        Stage::Lower => &space.lower_params,
        Stage::Upper { .. } => &space.upper_params,
    };
    g.iter().map(Grid::len).product()
}

/// The best point of `shard` of a level, in parallel over the points (`tick` is called
/// after each). Each point's score is the same computation whichever shard holds it, so
/// merging the shards of a grid ([`merge`]) gives what one shard of the whole grid gives.
pub fn search_shard(
    space: &DesignSpace,
    stage: Stage,
    shard: Shard,
    tick: &(dyn Fn() + Sync),
) -> Partial {
    let count = shard.count.max(1);
    let mine: Vec<usize> = (0..grid_points(space, stage))
        .filter(|i| i % count == shard.index)
        .collect();
    let score = |p: &HybridParams| match stage {
        Stage::Lower => min_over_lower(space, p),
        Stage::Upper { .. } => min_over_upper(space, p),
    };
    let scores: Vec<(usize, f64)> = mine
        .par_iter()
        .map(|&i| {
            let w = score(&design_at(space, stage, i));
            tick();
            (i, w)
        })
        .collect();
    Partial {
        stage,
        shard,
        best: first_best(scores),
        points: mine.len(),
    }
}

/// The best of `(index, score)` pairs in index order: the highest score, ties to the
/// earlier (so the result does not depend on threads or shards); `None` when no score is
/// above minus infinity (NaN included).
fn first_best(scores: impl IntoIterator<Item = (usize, f64)>) -> Option<(usize, f64)> {
    scores.into_iter().fold(None, |b, s| {
        let beats = s.1 > b.map_or(f64::NEG_INFINITY, |b: (usize, f64)| b.1);
        if beats {
            Some(s)
        } else {
            b
        }
    })
}

/// The optimum of a level from the results of all its shards: each shard `0..count` exactly
/// once, all of one level.
pub fn merge(parts: &[Partial]) -> Result<Partial, MergeError> {
    let first = parts.first().ok_or(MergeError::Empty)?;
    let count = first.shard.count;
    let mut seen = vec![false; count];
    for p in parts {
        if p.stage != first.stage || p.shard.count != count {
            return Err(MergeError::Mixed(format!(
                "{} in {} shards against {} in {}",
                first.stage, count, p.stage, p.shard.count
            )));
        }
        match seen.get_mut(p.shard.index) {
            Some(s) if *s => return Err(MergeError::Repeated(p.shard.index)),
            Some(s) => *s = true,
            None => {
                return Err(MergeError::Mixed(format!(
                    "shard {} of {count}",
                    p.shard.index
                )))
            }
        }
    }
    let missing: Vec<usize> = (0..count).filter(|&k| !seen[k]).collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing(missing));
    }
    let mut bests: Vec<(usize, f64)> = parts.iter().filter_map(|p| p.best).collect();
    bests.sort_by_key(|b| b.0);
    Ok(Partial {
        stage: first.stage,
        shard: Shard::WHOLE,
        best: first_best(bests),
        points: parts.iter().map(|p| p.points).sum(),
    })
}

/// The design and figures of merit of the upper level's optimum (`upper`, merged).
pub fn design_of(space: &DesignSpace, upper: &Partial) -> Option<Design> {
    let (i, _) = upper.best?;
    Some(evaluate(space, &design_at(space, upper.stage, i)))
}

/// Eq. 100 then Eq. 101, each an exhaustive parallel max-min on the grids; `progress` is
/// called with the fraction done. The same as [`search_shard`] of each level's whole grid.
pub fn optimize(space: &DesignSpace, progress: &(dyn Fn(f64) + Sync)) -> Design {
    let total =
        (grid_points(space, Stage::Lower) + grid_points(space, Stage::Upper { lower: 0 })) as f64;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(n as f64 / total);
    };
    let lower = search_shard(space, Stage::Lower, Shard::WHOLE, &tick);
    let stage = Stage::Upper {
        lower: lower.best.map_or(0, |b| b.0),
    };
    let upper = search_shard(space, stage, Shard::WHOLE, &tick);
    design_of(space, &upper).unwrap_or_else(|| evaluate(space, &design_at(space, stage, 0)))
}
