//! `dh_kinematics._native`: models loaded at run time through the same derivation as the
//! build step, their straight-line programs run over NumPy batches (`interpreter`), and the
//! article's manipulator as the build step compiled it (`hybrid`). The Python package
//! (`python/dh_kinematics`) wraps this module with shapes, parameter names and documentation.
// one `unsafe` call: the interpreter's AVX2 build, after checking the processor has AVX2
#![deny(unsafe_code)]

mod arm;
mod arrays;
mod design;
mod general;
mod hybrid;
mod interpreter;

use arrays::{filled, finite_rows, to_array};
use codegen::loaded::LoadedChain;
use codegen::model::{self, DeclError};
use numpy::ndarray::{Ix2, Ix3};
use numpy::{PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyError, PyOSError, PyValueError};
use pyo3::prelude::*;
use std::path::Path;

create_exception!(
    _native,
    DeclarationError,
    PyValueError,
    "A declaration that does not parse or derive. `line` and `column` (1-based) and `offset` \
     (a byte offset) place the text it names; `reason` is what is wrong there."
);

/// A [`DeclError`] as a Python exception, its message prefixed by the source and the place.
fn declaration_error(py: Python<'_>, source: &str, e: &DeclError) -> PyErr {
    let err = DeclarationError::new_err(format!("{source}:{}:{}: {}", e.line, e.column, e.message));
    let value = err.value(py);
    for (key, v) in [("line", e.line), ("column", e.column), ("offset", e.offset)] {
        if let Err(e) = value.setattr(key, v) {
            return e;
        }
    }
    if let Err(e) = value.setattr("reason", e.message.as_str()) {
        return e;
    }
    err
}

/// One serial chain of a loaded declaration.
#[pyclass(frozen, name = "Chain", module = "dh_kinematics._native")]
struct Chain {
    inner: LoadedChain,
}

impl Chain {
    /// The parameter values, each finite.
    fn params<'a>(&self, params: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
        let p = params
            .as_slice()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        if let Some(k) = p.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "parameter `{}` is {}, not a finite number",
                self.inner.parameters.get(k).map_or("?", |x| x.0.as_str()),
                p[k]
            )));
        }
        Ok(p)
    }
}

/// An array of `T` of `D` dimensions, returned to Python.
type Out<'py, T, D> = Bound<'py, numpy::PyArray<T, D>>;
/// Joints, status codes and deviations of every inverse branch.
type Branches<'py> = (Out<'py, f64, Ix3>, Out<'py, u8, Ix2>, Out<'py, f64, Ix2>);

#[pymethods]
impl Chain {
    /// The chain's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }
    /// The joint variables, in the order of a joint row.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.inner.joints.clone()
    }
    /// Whether each joint is revolute (else prismatic).
    #[getter]
    fn revolute(&self) -> Vec<bool> {
        self.inner.revolute.clone()
    }
    /// `(name, declared default or None)` of each parameter, in the order `evaluate` reads.
    #[getter]
    fn parameters(&self) -> Vec<(String, Option<f64>)> {
        self.inner.parameters.clone()
    }
    /// Whether the declaration closes loops with legs or rods.
    #[getter]
    fn closed_loop(&self) -> bool {
        self.inner.closed_loop
    }
    /// `(name, outputs, operations)` of every function.
    fn functions(&self) -> Vec<(String, usize, usize)> {
        self.inner
            .all_programs()
            .map(|p| (p.name.clone(), p.outputs.len(), p.ops))
            .collect()
    }
    /// `(name, text, latex, sympy)` of every formula: `T11..T34`, `J11..J6n`, `det_J`.
    fn formulas(&self) -> Vec<(String, String, String, String)> {
        self.inner
            .formulas
            .iter()
            .map(|f| {
                (
                    f.name.clone(),
                    f.text.clone(),
                    f.latex.clone(),
                    f.sympy.clone(),
                )
            })
            .collect()
    }
    /// The SymPy names of the joints then the parameters (a Python keyword gets a `_`).
    fn sympy_names(&self) -> Vec<String> {
        codegen::loaded::sympy_names(&self.inner)
    }
    /// `None`, or `(unit, factors, rows, proved)` with each factor `(text, latex, sympy,
    /// multiplicity, involve)`.
    #[allow(clippy::type_complexity)]
    fn determinant(
        &self,
    ) -> Option<(
        f64,
        Vec<(String, String, String, u32, String)>,
        Vec<String>,
        bool,
    )> {
        self.inner.determinant.as_ref().map(|d| {
            let factors = d
                .factors
                .iter()
                .map(|f| {
                    (
                        f.forms.text.clone(),
                        f.forms.latex.clone(),
                        f.forms.sympy.clone(),
                        f.multiplicity,
                        f.involve.clone(),
                    )
                })
                .collect();
            let rows = d.rows.iter().map(|r| r.to_string()).collect();
            (d.unit, factors, rows, d.proved)
        })
    }
    /// `None`, or a closed-loop declaration's mechanism: `(active, is_leg, legs, points,
    /// task_rows, singularities)` with each singularity `(text, latex, sympy, type, involve)`.
    #[allow(clippy::type_complexity)]
    fn mechanism(
        &self,
    ) -> Option<(
        Vec<String>,
        Vec<bool>,
        Vec<String>,
        Vec<String>,
        Vec<usize>,
        Vec<(String, String, String, char, String)>,
    )> {
        self.inner.mechanism.as_ref().map(|m| {
            let singularities = m
                .singularities
                .iter()
                .map(|s| {
                    (
                        s.forms.text.clone(),
                        s.forms.latex.clone(),
                        s.forms.sympy.clone(),
                        s.kind,
                        s.involve.clone(),
                    )
                })
                .collect();
            (
                m.active.clone(),
                m.is_leg.clone(),
                m.legs.clone(),
                m.points.clone(),
                m.task_rows.clone(),
                singularities,
            )
        })
    }
    /// `(branches, task)` of the arm's closed-form inverse (`task` as `position + yaw`, ...),
    /// or `(None, why there is none)`.
    fn inverse_info(&self) -> (Option<usize>, String) {
        match &self.inner.inverse {
            Ok(i) => (Some(i.branches), i.task.describe()),
            Err(why) => (None, why.clone()),
        }
    }
    /// The joints whose values the caller gives to the inverse (`solve inverse { free q7; }`),
    /// in the order of `inverse`'s `given` columns.
    #[getter]
    fn given_joints(&self) -> Vec<String> {
        let given = self.inner.inverse.as_ref().map(|i| i.given.clone());
        (given.unwrap_or_default().iter())
            .filter_map(|&j| self.inner.joints.get(j).cloned())
            .collect()
    }
    /// Every branch of the closed-form inverse of each pose (`(N, 16)`, row-major 4x4):
    /// joints `(N, branches, joints)` (NaN where unsolved), status codes `(N, branches)`
    /// (`INVERSE_STATUS`) and deviations `(N, branches)`. The declared joint limits (a
    /// URDF's) apply unless `limits` is false. An arm whose caller gives joints
    /// (`solve inverse { free q7; }`, `given_joints`) takes their values in `given`, `(N, G)`.
    #[pyo3(signature = (poses, params, accept_uncontrolled=false, limits=true, given=None))]
    fn inverse<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray2<'py, f64>,
        params: PyReadonlyArray1<'py, f64>,
        accept_uncontrolled: bool,
        limits: bool,
        given: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Branches<'py>> {
        let inv = self.inner.inverse.as_ref().map_err(|why| {
            PyValueError::new_err(format!("`{}` has no inverse: {why}", self.inner.name))
        })?;
        let m = finite_rows(&poses, 16, "poses")?;
        let g = inv.given.len();
        let given = match (&given, g) {
            (None, 0) => &[][..],
            (Some(values), g) if g > 0 => finite_rows(values, g, "given")?,
            (None, g) => {
                return Err(PyValueError::new_err(format!(
                    "`{}`'s inverse takes the values of its {g} given joints (`given`, shape \
                     (N, {g}))",
                    self.inner.name
                )))
            }
            (Some(_), _) => {
                return Err(PyValueError::new_err(format!(
                    "`{}` has no given joints: its inverse takes the pose alone",
                    self.inner.name
                )))
            }
        };
        let batch = arm::Batch { poses: m, given };
        let p = self.params(&params)?;
        let options = arm::Options {
            accept_uncontrolled,
            limits: self.inner.limits.clone().filter(|_| limits),
        };
        let solved = py
            .detach(|| arm::solve(&self.inner, inv, &batch, p.to_vec(), &options))
            .map_err(PyValueError::new_err)?;
        let (rows, b, n) = (m.len() / 16, inv.branches, self.inner.joints.len());
        Ok((
            to_array(py, solved.joints, [rows, b, n])?,
            to_array(py, solved.status, [rows, b])?,
            to_array(py, solved.deviation, [rows, b])?,
        ))
    }
    /// The function `function` on every row of `joints` (shape `(N, joints)`, float64,
    /// C-contiguous, finite) with the parameters `params` (in the order of `parameters`):
    /// an array `(N, outputs)`. The interpreter runs without the GIL.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        function: &str,
        joints: PyReadonlyArray2<'py, f64>,
        params: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let program = self.inner.program(function).ok_or_else(|| {
            let names: Vec<&str> = self
                .inner
                .programs
                .iter()
                .map(|p| p.name.as_str())
                .collect();
            PyKeyError::new_err(format!(
                "`{}` has no function `{function}`; it has {}",
                self.inner.name,
                names.join(", ")
            ))
        })?;
        let q = finite_rows(&joints, program.joints, "joints")?;
        let p = params
            .as_slice()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        if let Some(k) = p.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "parameter `{}` is {}, not a finite number",
                self.inner.parameters.get(k).map_or("?", |x| x.0.as_str()),
                p[k]
            )));
        }
        let rows = q.len() / program.joints.max(1);
        let width = program.outputs.len();
        let expected = self.inner.parameters.len();
        let mut out = filled(rows * width, 0.0)?;
        py.detach(|| interpreter::evaluate(program, q, p, expected, &mut out))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        to_array(py, out, [rows, width])
    }
}

/// Loads every chain of the declaration `text`; files it names (a URDF) are read inside
/// `folder` (the current directory when `None`). `source` names the text in errors.
#[pyfunction]
#[pyo3(signature = (text, folder=None, source="<declaration>"))]
fn load(py: Python<'_>, text: &str, folder: Option<&str>, source: &str) -> PyResult<Vec<Chain>> {
    let dir = Path::new(folder.unwrap_or("."));
    let loader = model::read_relative_to(dir);
    let chains = py
        .detach(|| codegen::load_declaration_with(text, &loader))
        .map_err(|e| declaration_error(py, source, &e))?;
    Ok(chains.into_iter().map(|inner| Chain { inner }).collect())
}

/// Reads a model file (at most `codegen::model::MAX_FILE` bytes) and loads it, the files it
/// names read beside it.
#[pyfunction]
fn load_file(py: Python<'_>, path: &str) -> PyResult<Vec<Chain>> {
    let text =
        model::read_regular_file(Path::new(path), model::MAX_FILE).map_err(PyOSError::new_err)?;
    let folder = Path::new(path)
        .parent()
        .map(|d| d.to_string_lossy().into_owned())
        .filter(|d| !d.is_empty());
    load(py, &text, folder.as_deref(), path)
}

/// Loads the chain of a URDF file from link `base` to link `tip`, named `name`.
#[pyfunction]
#[pyo3(signature = (path, base, tip, name="Urdf"))]
fn load_urdf(py: Python<'_>, path: &str, base: &str, tip: &str, name: &str) -> PyResult<Chain> {
    let identifier = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        return Err(PyValueError::new_err(format!(
            "name {name:?}: a chain's name is one identifier (letters, digits, `_`)"
        )));
    }
    for (what, v) in [("base", base), ("tip", tip)] {
        if v.is_empty() || v.chars().any(|c| c == '"' || c == '\\' || c.is_control()) {
            return Err(PyValueError::new_err(format!(
                "{what} link {v:?}: a link name must be non-empty, without quotes, backslashes or \
                 control characters"
            )));
        }
    }
    let text =
        format!("chain {name} {{ urdf: \"robot.urdf\", base: \"{base}\", tip: \"{tip}\"; }}");
    let file = path.to_string();
    let loader = move |_: &str| model::read_regular_file(Path::new(&file), model::MAX_FILE);
    let mut chains = py
        .detach(|| codegen::load_declaration_with(&text, &loader))
        .map_err(|e| {
            let e = DeclError {
                message: e.message.replace("robot.urdf", path),
                ..e
            };
            declaration_error(py, path, &e)
        })?;
    chains
        .pop()
        .map(|inner| Chain { inner })
        .ok_or_else(|| PyValueError::new_err(format!("{path}: no chain was loaded")))
}

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DeclarationError", m.py().get_type::<DeclarationError>())?;
    m.add_class::<Chain>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(load_file, m)?)?;
    m.add_function(wrap_pyfunction!(load_urdf, m)?)?;
    hybrid::register(m)?;
    design::register(m)?;
    Ok(())
}
