//! The design search of Section 7 (`article::design`) for Python: the whole search in this
//! process, or one shard of a level at a time, so that a distributed engine (Ray, Dask) can
//! farm the shards out and merge them exactly (`dh_kinematics.optimize`).

use article::design::{self, DesignSpace, Partial, Shard, Stage};
use generated::hybrid::Hybrid;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The search space around Eq. 68, with the checks `hybrid optimize` makes.
fn space(spread: f64, param_steps: usize, motion_steps: usize) -> PyResult<DesignSpace> {
    if !(spread > 0.0 && spread < 1.0) {
        return Err(PyValueError::new_err(format!(
            "spread {spread} must lie strictly between 0 and 1"
        )));
    }
    if !(1..=200).contains(&param_steps) || !(1..=200).contains(&motion_steps) {
        return Err(PyValueError::new_err(
            "param_steps and motion_steps must be between 1 and 200",
        ));
    }
    Ok(DesignSpace::around_the_article(
        spread,
        param_steps,
        motion_steps,
    ))
}

fn stage(lower: Option<usize>) -> Stage {
    match lower {
        None => Stage::Lower,
        Some(lower) => Stage::Upper { lower },
    }
}

/// A design as `{"params": {...}, "min_lower": w, "min_upper": w}` (the fields of `hybrid
/// optimize --json`'s `best`).
fn design_dict<'py>(py: Python<'py>, d: &design::Design) -> PyResult<Bound<'py, PyDict>> {
    let params = PyDict::new(py);
    let p = d.params;
    for (name, v) in Hybrid::PARAMETERS
        .iter()
        .zip([p.L1, p.b2, p.b3x, p.b3z, p.h1, p.h2])
    {
        params.set_item(name, v)?;
    }
    let out = PyDict::new(py);
    out.set_item("params", params)?;
    out.set_item("min_lower", d.min_lower)?;
    out.set_item("min_upper", d.min_upper)?;
    Ok(out)
}

/// The whole search in this process (both levels, on every core).
#[pyfunction]
fn design_optimize(
    py: Python<'_>,
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
) -> PyResult<Bound<'_, PyDict>> {
    let s = space(spread, param_steps, motion_steps)?;
    let best = py.detach(|| design::optimize(&s, &|_| {}));
    design_dict(py, &best)
}

/// The number of grid points of a level (`lower`: the lower optimum's grid index, for the
/// upper level).
#[pyfunction]
#[pyo3(signature = (spread, param_steps, motion_steps, lower=None))]
fn design_points(
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
    lower: Option<usize>,
) -> PyResult<usize> {
    Ok(design::grid_points(
        &space(spread, param_steps, motion_steps)?,
        stage(lower),
    ))
}

/// Shard `index` of `count` of a level: `(best, points)` with `best` `(grid index, min w_m)`
/// or `None`.
#[pyfunction]
#[pyo3(signature = (spread, param_steps, motion_steps, index, count, lower=None))]
fn design_shard(
    py: Python<'_>,
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
    index: usize,
    count: usize,
    lower: Option<usize>,
) -> PyResult<(Option<(usize, f64)>, usize)> {
    if count == 0 || index >= count {
        return Err(PyValueError::new_err(format!(
            "shard {index} of {count}: expected 0 <= index < count"
        )));
    }
    let s = space(spread, param_steps, motion_steps)?;
    let p = py.detach(|| design::search_shard(&s, stage(lower), Shard { index, count }, &|| {}));
    Ok((p.best, p.points))
}

/// `(index, count, best, points)` of a shard, as `design_shard` and Python pass it.
type ShardResult = (usize, usize, Option<(usize, f64)>, usize);

/// The optimum of a level from `(index, count, best, points)` of each of its shards.
#[pyfunction]
#[pyo3(signature = (parts, lower=None))]
fn design_merge(parts: Vec<ShardResult>, lower: Option<usize>) -> PyResult<Option<(usize, f64)>> {
    let parts: Vec<Partial> = parts
        .into_iter()
        .map(|(index, count, best, points)| Partial {
            stage: stage(lower),
            shard: Shard { index, count },
            best,
            points,
        })
        .collect();
    design::merge(&parts)
        .map(|m| m.best)
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The design of the upper level's grid point `upper` with the lower optimum `lower`, and
/// its figures of merit.
#[pyfunction]
fn design_result(
    py: Python<'_>,
    spread: f64,
    param_steps: usize,
    motion_steps: usize,
    lower: usize,
    upper: usize,
) -> PyResult<Bound<'_, PyDict>> {
    let s = space(spread, param_steps, motion_steps)?;
    let partial = Partial {
        stage: Stage::Upper { lower },
        shard: Shard::WHOLE,
        best: Some((upper, 0.0)),
        points: 1,
    };
    let d = py
        .detach(|| design::design_of(&s, &partial))
        .ok_or_else(|| PyValueError::new_err("no design"))?;
    design_dict(py, &d)
}

/// The functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(design_optimize, m)?)?;
    m.add_function(wrap_pyfunction!(design_points, m)?)?;
    m.add_function(wrap_pyfunction!(design_shard, m)?)?;
    m.add_function(wrap_pyfunction!(design_merge, m)?)?;
    m.add_function(wrap_pyfunction!(design_result, m)?)?;
    Ok(())
}
