//! The article's manipulator as the build step compiled it (`generated::hybrid`): forward and
//! inverse kinematics with every branch and its status, `J_eq`, `w_m` and the singularity
//! classification (the `article` crate), over batches.

use crate::arrays::{filled, finite_rows, to_array};
use article::analysis;
use dh_runtime::nalgebra::Matrix4;
use dh_runtime::{ForwardBranch, InverseBranch, NearError};
use generated::hybrid::{Hybrid, HybridParams};
use numpy::ndarray::{Ix1, Ix2, Ix3};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// What each status code of `hybrid_forward` means.
const FORWARD_STATUS: [&str; 5] = [
    "solved",
    "infeasible",
    "degenerate",
    "not_finite",
    "out_of_range",
];
/// The status code of an inverse branch (its index in [`INVERSE_STATUS`]), for the
/// article's manipulator and for a loaded arm alike.
pub fn inverse_status<const J: usize, const A: usize>(b: &InverseBranch<J, A>) -> u8 {
    match b {
        InverseBranch::Solved(_) => 0,
        InverseBranch::Coupled(_) => 1,
        InverseBranch::Degenerate { .. } => 2,
        InverseBranch::OutOfRange { .. } => 3,
        InverseBranch::Unreachable { .. } => 4,
        InverseBranch::Infeasible { .. } => 5,
        InverseBranch::NotRigid(_) => 6,
    }
}

/// What each status code of `hybrid_inverse` and of a loaded arm's inverse means.
pub const INVERSE_STATUS: [&str; 8] = [
    "solved",
    "coupled",
    "degenerate",
    "out_of_range",
    "unreachable",
    "infeasible",
    "not_rigid",
    "absent",
];
/// The status of a slot past the branches the inverse returned for a pose (its declared
/// steps give four for the article's manipulator).
pub const ABSENT: u8 = 7;

/// The parameters from `[L1, b2, b3x, b3z, h1, h2]` (cm), each finite and positive.
fn params(p: &PyReadonlyArray1<'_, f64>) -> PyResult<HybridParams> {
    let v = p
        .as_slice()
        .map_err(|_| PyValueError::new_err("params must be a C-contiguous array"))?;
    let [l1, b2, b3x, b3z, h1, h2] = <[f64; 6]>::try_from(v).map_err(|_| {
        PyValueError::new_err(format!(
            "params must hold the 6 values {:?}, got {}",
            Hybrid::PARAMETERS,
            v.len()
        ))
    })?;
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "parameter `{}` is {}, not a finite number",
            Hybrid::PARAMETERS[k],
            v[k]
        )));
    }
    Ok(HybridParams {
        L1: l1,
        b2,
        b3x,
        b3z,
        h1,
        h2,
    })
}

/// Row `i` of a slice of rows of six.
fn six(v: &[f64], i: usize) -> [f64; 6] {
    let mut out = [0.0; 6];
    out.copy_from_slice(&v[6 * i..6 * i + 6]);
    out
}

/// An array of `T` of `D` dimensions, returned to Python.
type Out<'py, T, D> = Bound<'py, numpy::PyArray<T, D>>;
type Branches<'py> = (Out<'py, f64, Ix3>, Out<'py, u8, Ix2>);
/// Joints, actives and status codes of every inverse branch.
type InverseBranches<'py> = (Out<'py, f64, Ix3>, Out<'py, f64, Ix3>, Out<'py, u8, Ix2>);
/// Types, factor values and vanishing factors of each configuration.
type Classes<'py> = (Out<'py, u8, Ix1>, Out<'py, f64, Ix2>, Out<'py, bool, Ix2>);
/// Joints, status codes and iterations of tracked solutions.
type Tracked<'py> = (Out<'py, f64, Ix2>, Out<'py, u8, Ix1>, Out<'py, u32, Ix1>);

/// Every forward branch of each row of actives `[theta2, L2..L6]` (N, 6): the joints `(N, 16,
/// 6)`, NaN where a branch has no solution, and each branch's status code `(N, 16)`.
#[pyfunction]
fn hybrid_forward<'py>(
    py: Python<'py>,
    actives: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<Branches<'py>> {
    let p = self::params(&params)?;
    let a = finite_rows(&actives, 6, "actives")?;
    let rows = a.len() / 6;
    let mut joints = filled(rows * 16 * 6, f64::NAN)?;
    let mut status = filled(rows * 16, 0u8)?;
    let (joints, status) = py.detach(move || {
        for i in 0..rows {
            let solutions = Hybrid::forward(&six(a, i), &p);
            for (b, branch) in solutions.iter().enumerate() {
                let code = match branch {
                    ForwardBranch::Solved(q) => {
                        joints[(i * 16 + b) * 6..(i * 16 + b + 1) * 6].copy_from_slice(q);
                        0
                    }
                    ForwardBranch::Infeasible { .. } => 1,
                    ForwardBranch::Degenerate { .. } => 2,
                    ForwardBranch::NotFinite { .. } => 3,
                    ForwardBranch::OutOfRange { .. } => 4,
                };
                status[i * 16 + b] = code;
            }
        }
        (joints, status)
    });
    Ok((
        to_array(py, joints, [rows, 16, 6])?,
        to_array(py, status, [rows, 16])?,
    ))
}

/// Every inverse branch of each pose `(N, 4, 4)` given as `(N, 16)` row-major: the joints and
/// the actives `(N, 16, 6)` each, NaN where a branch has no solution, and the status codes
/// `(N, 16)`. A pose that is not a rigid transform is an error naming it.
#[pyfunction]
fn hybrid_inverse<'py>(
    py: Python<'py>,
    poses: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<InverseBranches<'py>> {
    let p = self::params(&params)?;
    let m = finite_rows(&poses, 16, "poses")?;
    let rows = m.len() / 16;
    let mut joints = filled(rows * 16 * 6, f64::NAN)?;
    let mut actives = filled(rows * 16 * 6, f64::NAN)?;
    let mut status = filled(rows * 16, ABSENT)?;
    let out = py.detach(move || {
        for i in 0..rows {
            let pose = Matrix4::from_row_slice(&m[16 * i..16 * i + 16]);
            let solutions = Hybrid::inverse(&pose, &p);
            for (b, branch) in solutions.iter().enumerate() {
                let at = (i * 16 + b) * 6;
                if let Some(s) = branch.solution() {
                    joints[at..at + 6].copy_from_slice(&s.joints);
                    actives[at..at + 6].copy_from_slice(&s.active);
                }
                if let InverseBranch::NotRigid(defect) = branch {
                    return Err(format!("poses[{i}] is not a rigid transform: {defect:?}"));
                }
                status[i * 16 + b] = inverse_status(branch);
            }
        }
        Ok((joints, actives, status))
    });
    let (joints, actives, status) = out.map_err(PyValueError::new_err)?;
    Ok((
        to_array(py, joints, [rows, 16, 6])?,
        to_array(py, actives, [rows, 16, 6])?,
        to_array(py, status, [rows, 16])?,
    ))
}

/// The end pose `(N, 4, 4)` of each row of joints `[theta1..theta5, L4]` `(N, 6)`.
#[pyfunction]
fn hybrid_transform<'py>(
    py: Python<'py>,
    joints: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<Out<'py, f64, Ix3>> {
    let p = self::params(&params)?;
    let q = finite_rows(&joints, 6, "joints")?;
    let rows = q.len() / 6;
    let out = py.detach(|| {
        let mut out = Vec::with_capacity(rows * 16);
        for i in 0..rows {
            let t = Hybrid::transform(&six(q, i), &p);
            for r in 0..4 {
                out.extend((0..4).map(|c| t[(r, c)]));
            }
        }
        out
    });
    to_array(py, out, [rows, 4, 4])
}

/// What each status code of `hybrid_forward_near` means.
const NEAR_STATUS: [&str; 5] = [
    "converged",
    "near_singular",
    "not_converging",
    "max_iterations",
    "not_finite",
];

/// The configuration with each row of actives in the assembly mode of the same row of
/// guesses (Newton's method, `Hybrid::forward_near`): joints `(N, 6)` (NaN where it did not
/// converge), status codes `(N,)` (`NEAR_STATUS`) and the iterations taken `(N,)`.
#[pyfunction]
fn hybrid_forward_near<'py>(
    py: Python<'py>,
    actives: PyReadonlyArray2<'py, f64>,
    guesses: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<Tracked<'py>> {
    let p = self::params(&params)?;
    let (g, a, rows) = configurations(&guesses, &actives)?;
    let mut joints = filled(rows * 6, f64::NAN)?;
    let mut status = filled(rows, 0u8)?;
    let mut iterations = filled(rows, 0u32)?;
    let (joints, status, iterations) = py.detach(move || {
        for i in 0..rows {
            match Hybrid::forward_near(&six(a, i), &six(g, i), &p) {
                Ok(s) => {
                    joints[6 * i..6 * i + 6].copy_from_slice(&s.joints);
                    iterations[i] = s.iterations as u32;
                }
                Err(e) => {
                    status[i] = match e {
                        NearError::NearSingular { .. } => 1,
                        NearError::NotConverging { .. } => 2,
                        NearError::MaxIterations { .. } => 3,
                        NearError::NotFinite => 4,
                    }
                }
            }
        }
        (joints, status, iterations)
    });
    Ok((
        to_array(py, joints, [rows, 6])?,
        to_array(py, status, rows)?,
        to_array(py, iterations, rows)?,
    ))
}

/// The checked rows of joints and actives, one pair per configuration.
fn configurations<'a>(
    q: &'a PyReadonlyArray2<'_, f64>,
    a: &'a PyReadonlyArray2<'_, f64>,
) -> PyResult<(&'a [f64], &'a [f64], usize)> {
    let (q, a) = (finite_rows(q, 6, "joints")?, finite_rows(a, 6, "actives")?);
    if q.len() != a.len() {
        return Err(PyValueError::new_err(format!(
            "{} rows of joints against {} rows of actives",
            q.len() / 6,
            a.len() / 6
        )));
    }
    Ok((q, a, q.len() / 6))
}

/// `J_eq = J_s J_p^-1 D` (Eq. 98) of each configuration, `(N, 6, 6)`, and whether it exists
/// (`(N,)`; `False` where `J_p` is singular, a type A singularity, and the matrix is NaN).
#[pyfunction]
fn hybrid_j_eq<'py>(
    py: Python<'py>,
    joints: PyReadonlyArray2<'py, f64>,
    actives: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<(Out<'py, f64, Ix3>, Out<'py, bool, Ix1>)> {
    let p = self::params(&params)?;
    let (q, a, rows) = configurations(&joints, &actives)?;
    let mut out = filled(rows * 36, f64::NAN)?;
    let mut valid = filled(rows, false)?;
    let (out, valid) = py.detach(move || {
        for i in 0..rows {
            if let Ok(j) = analysis::j_eq(&six(q, i), &six(a, i), &p) {
                for r in 0..6 {
                    for c in 0..6 {
                        out[i * 36 + r * 6 + c] = j[(r, c)];
                    }
                }
                valid[i] = true;
            }
        }
        (out, valid)
    });
    Ok((to_array(py, out, [rows, 6, 6])?, to_array(py, valid, rows)?))
}

/// `w_m = |det J_eq|` of each configuration in metres, seconds and radians (footnote 14),
/// `(N,)`, NaN where `J_p` is singular, and whether it exists `(N,)`.
#[pyfunction]
fn hybrid_w_m<'py>(
    py: Python<'py>,
    joints: PyReadonlyArray2<'py, f64>,
    actives: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
) -> PyResult<(Out<'py, f64, Ix1>, Out<'py, bool, Ix1>)> {
    let p = self::params(&params)?;
    let (q, a, rows) = configurations(&joints, &actives)?;
    let (w, valid): (Vec<f64>, Vec<bool>) = py.detach(|| {
        (0..rows)
            .map(
                |i| match analysis::manipulability_si(&six(q, i), &six(a, i), &p) {
                    Ok(w) => (w, true),
                    Err(_) => (f64::NAN, false),
                },
            )
            .unzip()
    });
    Ok((to_array(py, w, rows)?, to_array(py, valid, rows)?))
}

/// The singularity type of each configuration (`(N,)`: 0 none, 1 A, 2 B, 3 C), the value of
/// each factor of `SINGULARITY_TEXT` `(N, 9)` and whether it vanishes within `tolerance`
/// `(N, 9)`.
#[pyfunction]
fn hybrid_classify<'py>(
    py: Python<'py>,
    joints: PyReadonlyArray2<'py, f64>,
    actives: PyReadonlyArray2<'py, f64>,
    params: PyReadonlyArray1<'py, f64>,
    tolerance: f64,
) -> PyResult<Classes<'py>> {
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "tolerance {tolerance} must be a finite number at least 0"
        )));
    }
    let p = self::params(&params)?;
    let (q, a, rows) = configurations(&joints, &actives)?;
    let (mut kinds, mut factors, mut vanishing) = (
        filled(rows, 0u8)?,
        filled(rows * 9, 0.0)?,
        filled(rows * 9, false)?,
    );
    let (kinds, factors, vanishing) = py.detach(move || {
        for i in 0..rows {
            let r = analysis::classify(&six(q, i), &six(a, i), &p, tolerance);
            kinds[i] = match r.kind {
                None => 0,
                Some(analysis::SingularityKind::A) => 1,
                Some(analysis::SingularityKind::B) => 2,
                Some(analysis::SingularityKind::C) => 3,
            };
            factors[i * 9..i * 9 + 9].copy_from_slice(&r.factors);
            vanishing[i * 9..i * 9 + 9].copy_from_slice(&r.vanishing);
        }
        (kinds, factors, vanishing)
    });
    Ok((
        to_array(py, kinds, rows)?,
        to_array(py, factors, [rows, 9])?,
        to_array(py, vanishing, [rows, 9])?,
    ))
}

/// The functions and the constants that name their rows, columns and codes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let d = HybridParams::default();
    m.add("HYBRID_PARAMETERS", Hybrid::PARAMETERS.to_vec())?;
    m.add(
        "HYBRID_DEFAULTS",
        vec![d.L1, d.b2, d.b3x, d.b3z, d.h1, d.h2],
    )?;
    m.add("HYBRID_JOINTS", Hybrid::JOINTS.to_vec())?;
    m.add("HYBRID_ACTIVE", Hybrid::ACTIVE.to_vec())?;
    m.add("HYBRID_SINGULARITY_TEXT", Hybrid::SINGULARITY_TEXT.to_vec())?;
    m.add(
        "HYBRID_SINGULARITY_TYPES",
        Hybrid::SINGULARITY_TYPES.map(String::from).to_vec(),
    )?;
    m.add("FORWARD_STATUS", FORWARD_STATUS.to_vec())?;
    m.add("INVERSE_STATUS", INVERSE_STATUS.to_vec())?;
    m.add("NEAR_STATUS", NEAR_STATUS.to_vec())?;
    m.add_function(wrap_pyfunction!(hybrid_forward_near, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_transform, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_forward, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_j_eq, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_w_m, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_classify, m)?)?;
    Ok(())
}
