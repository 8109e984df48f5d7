//! `hybrid optimize --shard K/N` and `hybrid merge`: the design search cut into slices that
//! batch schedulers run as independent jobs (a Slurm array, a Kubernetes Indexed Job), each
//! printing a partial result, and the exact reduction of the partials to the optimum the
//! single run finds.
//!
//! The search has two levels (Eq. 100, then Eq. 101 with the lower optimum), so a sharded run
//! is two rounds: the lower shards, `merge` of them, the upper shards with `--lower` naming
//! that merge, and `merge` of those, which prints the design as `optimize` does.

use super::optimize::{print_design, progress_bar, space_json};
use super::print_json;
use article::design::{self, DesignSpace, Grid, Partial, Shard, Stage};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// What a partial result's `format` field says.
const FORMAT: &str = "hybrid optimize shard";

/// The arguments of `hybrid merge`.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The partial results of every shard of one level (JSON files from `optimize --shard`).
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// For the upper level: print JSON (as `optimize --json`) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `K/N` with `K < N`.
fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("--shard {text:?}: expected K/N with 0 <= K < N, such as 0/8");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if count == 0 || index >= count {
        return Err(bad());
    }
    Ok(Shard { index, count })
}

/// The whole search space as JSON, every value exact (what `merge` checks the partials by).
fn full_space_json(s: &DesignSpace) -> Value {
    let mut v = space_json(s);
    if let Some(m) = v.as_object_mut() {
        m.insert("fixed_active".into(), json!(s.fixed_active));
        m.insert("upper_start".into(), json!(s.upper_start));
        m.insert("branch".into(), json!(s.branch));
    }
    v
}

/// [`full_space_json`] read back.
fn space_from_json(v: &Value) -> Result<DesignSpace, String> {
    let grids = |key: &str, names: [&str; 3]| -> Result<[Grid; 3], String> {
        let mut out = [Grid::new(0.0, 0.0, 1); 3];
        for (g, n) in out.iter_mut().zip(names) {
            let a = &v[key][n];
            let (lo, hi, steps) = (a[0].as_f64(), a[1].as_f64(), a[2].as_u64());
            match (lo, hi, steps) {
                (Some(lo), Some(hi), Some(steps)) => *g = Grid::new(lo, hi, steps as usize),
                _ => return Err(format!("space.{key}.{n} is not [lo, hi, steps]")),
            }
        }
        Ok(out)
    };
    let numbers = |key: &str, n: usize| -> Result<Vec<f64>, String> {
        let a = v[key]
            .as_array()
            .filter(|a| a.len() == n)
            .ok_or_else(|| format!("space.{key} is not {n} numbers"))?;
        a.iter()
            .map(|x| {
                x.as_f64()
                    .ok_or_else(|| format!("space.{key} is not {n} numbers"))
            })
            .collect()
    };
    let fixed = numbers("fixed_active", 6)?;
    let start = numbers("upper_start", 3)?;
    Ok(DesignSpace {
        lower_params: grids("lower_params", ["L1", "b2", "b3x"])?,
        upper_params: grids("upper_params", ["b3z", "h1", "h2"])?,
        lower_motion: grids("lower_motion", ["theta2", "L2", "L3"])?,
        upper_motion: grids("upper_motion", ["L4", "L5", "L6"])?,
        fixed_active: std::array::from_fn(|i| fixed[i]),
        upper_start: [start[0], start[1], start[2]],
        branch: v["branch"].as_u64().ok_or("space.branch is not a number")? as usize,
    })
}

/// A partial result as JSON.
fn partial_json(space: &DesignSpace, p: &Partial) -> Value {
    let (stage, lower) = match p.stage {
        Stage::Lower => ("lower", Value::Null),
        Stage::Upper { lower } => ("upper", json!(lower)),
    };
    json!({
        "format": FORMAT,
        "stage": stage,
        "lower_index": lower,
        "shard": [p.shard.index, p.shard.count],
        "best": p.best.map(|(i, w)| json!([i, w])),
        "points": p.points,
        "space": full_space_json(space),
    })
}

/// A partial result read from `path`: its space (as JSON and built) and the partial.
fn read_partial(path: &Path) -> Result<(Value, DesignSpace, Partial), String> {
    let shown = path.display();
    let text = codegen::model::read_regular_file(path, 1 << 20)?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{shown}: not JSON ({e})"))?;
    if v["format"] != FORMAT {
        return Err(format!(
            "{shown}: not a partial result of `hybrid optimize --shard`"
        ));
    }
    let field = |k: &str| format!("{shown}: field `{k}` is missing or malformed");
    let stage = match (v["stage"].as_str(), v["lower_index"].as_u64()) {
        (Some("lower"), None) => Stage::Lower,
        (Some("upper"), Some(l)) => Stage::Upper { lower: l as usize },
        _ => return Err(field("stage")),
    };
    let shard = match (v["shard"][0].as_u64(), v["shard"][1].as_u64()) {
        (Some(i), Some(n)) if i < n => Shard {
            index: i as usize,
            count: n as usize,
        },
        _ => return Err(field("shard")),
    };
    let best = match &v["best"] {
        Value::Null => None,
        b => match (b[0].as_u64(), b[1].as_f64()) {
            (Some(i), Some(w)) => Some((i as usize, w)),
            _ => return Err(field("best")),
        },
    };
    let points = v["points"].as_u64().ok_or_else(|| field("points"))? as usize;
    let space = space_from_json(&v["space"]).map_err(|e| format!("{shown}: {e}"))?;
    let partial = Partial {
        stage,
        shard,
        best,
        points,
    };
    Ok((v["space"].clone(), space, partial))
}

/// `hybrid optimize --shard K/N [--lower FILE]`: the shard's partial result on standard
/// output.
pub fn run_shard(space: &DesignSpace, shard: &str, lower: Option<&Path>) -> Result<(), String> {
    let shard = parse_shard(shard)?;
    let stage = match lower {
        None => Stage::Lower,
        Some(path) => {
            let (v, _, merged) = read_partial(path)?;
            let shown = path.display();
            if v != full_space_json(space) {
                return Err(format!(
                    "--lower {shown}: its search space is not this one (give the shards the \
                     same grid options)"
                ));
            }
            match (merged.stage, merged.shard, merged.best) {
                (Stage::Lower, Shard::WHOLE, Some((i, _))) => Stage::Upper { lower: i },
                (Stage::Lower, Shard::WHOLE, None) => {
                    return Err(format!(
                        "--lower {shown}: the lower level has no grid point"
                    ))
                }
                _ => {
                    return Err(format!(
                        "--lower {shown}: not the merged lower level (`hybrid merge` of the \
                         lower shards)"
                    ))
                }
            }
        }
    };
    let points = design::grid_points(space, stage);
    let mine = points / shard.count + usize::from(shard.index < points % shard.count);
    let bar = progress_bar(mine as u64, "design shard");
    let partial = design::search_shard(space, stage, shard, &|| bar.inc(1));
    bar.finish_and_clear();
    print_json(&partial_json(space, &partial));
    Ok(())
}

/// `hybrid merge`: the lower level's merged partial (JSON, for `--lower`), or the upper
/// level's design, printed as `optimize` prints it.
pub fn merge(args: MergeArgs) -> Result<(), String> {
    let mut parts = Vec::new();
    let mut first: Option<(Value, DesignSpace)> = None;
    for path in &args.parts {
        let (v, space, partial) = read_partial(path)?;
        match &first {
            Some((v0, _)) if *v0 != v => {
                return Err(format!(
                    "{}: its search space differs from {}'s",
                    path.display(),
                    args.parts[0].display()
                ))
            }
            Some(_) => {}
            None => first = Some((v, space)),
        }
        parts.push(partial);
    }
    let (_, space) = first.ok_or("no partial result given")?;
    let merged = design::merge(&parts).map_err(|e| e.to_string())?;
    match merged.stage {
        Stage::Lower => {
            print_json(&partial_json(&space, &merged));
            Ok(())
        }
        Stage::Upper { .. } => {
            let best =
                design::design_of(&space, &merged).ok_or("the upper level has no grid point")?;
            print_design(&space, &best, args.json)
        }
    }
}
