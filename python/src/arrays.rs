//! NumPy arrays in and out: the shape and finiteness checks every call makes, and flat
//! results reshaped without a copy.

use numpy::ndarray::IntoDimension;
use numpy::{Element, PyArray, PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;

/// The rows of `a` (C-contiguous, `cols` columns, every value finite) as one slice; an
/// error names the first row and column that is wrong.
pub fn finite_rows<'a>(
    a: &'a PyReadonlyArray2<'_, f64>,
    cols: usize,
    what: &str,
) -> PyResult<&'a [f64]> {
    let shape = a.shape();
    if shape[1] != cols {
        return Err(PyValueError::new_err(format!(
            "{what} must have shape (N, {cols}), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    let v = a
        .as_slice()
        .map_err(|_| PyValueError::new_err(format!("{what} must be a C-contiguous array")))?;
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}[{}, {}] is {}, not a finite number",
            k / cols.max(1),
            k % cols.max(1),
            v[k]
        )));
    }
    Ok(v)
}

/// `len` copies of `value`, or a `MemoryError` where the memory cannot be had (a batch larger
/// than the machine's memory is an exception, never an abort of the interpreter).
pub fn filled<T: Clone>(len: usize, value: T) -> PyResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        PyMemoryError::new_err(format!(
            "{len} result values do not fit in memory; pass a smaller batch"
        ))
    })?;
    v.resize(len, value);
    Ok(v)
}

/// `v` as an array of shape `dims` (its length must be their product).
pub fn to_array<'py, T: Element, D: IntoDimension>(
    py: Python<'py>,
    v: Vec<T>,
    dims: D,
) -> PyResult<Bound<'py, PyArray<T, D::Dim>>> {
    PyArray1::from_vec(py, v).reshape(dims)
}
