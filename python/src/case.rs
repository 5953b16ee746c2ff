//! `load_case` and the `Case` class: a validated case file, as the CLI reads it.

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use smartdust::case::Case;

use crate::convert::{json_to_py, py_to_toml};
use crate::errors::{Failure, IntoPyResult};

/// A validated case: orbit, thrust model, problem, dynamics, constants, solver settings.
///
/// Made by :func:`smartdust.load_case`; immutable. ``solve()`` solves its problem.
#[pyclass(name = "Case", module = "smartdust", frozen)]
#[derive(Clone)]
pub struct PyCase {
    pub case: Case,
    /// Where it came from (the file path, ``<string>`` or ``<dict>``).
    #[pyo3(get)]
    pub source: String,
}

/// Reads and validates a case: a path (``str`` or ``os.PathLike``) to a TOML case file,
/// TOML text, or a dict with the same tables.
///
/// A ``str`` is read as TOML text when it contains a newline or ``=``, else as a path.
/// Validation is the command line's: unknown keys, missing fields and out-of-bound values
/// raise :class:`smartdust.BadInput` with the CLI's one-line message naming the field and
/// the bound (``thrust.n = 2.5 is out of bounds: must be in [1, 2]``).
#[pyfunction]
pub fn load_case(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<PyCase> {
    if let Ok(d) = source.cast::<PyDict>() {
        let table = py_to_toml(d.as_any(), "")?;
        let text = toml::to_string(&table).map_err(|e| {
            Failure::BadInput {
                message: format!("case dict: {e}"),
                field: None,
            }
            .into_pyerr(py, None)
        })?;
        let case = Case::from_toml_str(&text, "<dict>").py_err(py)?;
        return Ok(PyCase {
            case,
            source: "<dict>".into(),
        });
    }
    if let Ok(s) = source.cast::<PyString>() {
        let s: String = s.extract()?;
        let s = s.as_str();
        if s.contains('\n') || s.contains('=') {
            let case = Case::from_toml_str(s, "<string>").py_err(py)?;
            return Ok(PyCase {
                case,
                source: "<string>".into(),
            });
        }
    }
    let path: PathBuf = source
        .extract()
        .map_err(|_| PyTypeError::new_err("load_case takes a path, TOML text or a dict"))?;
    let case = Case::from_path(&path).py_err(py)?;
    Ok(PyCase {
        case,
        source: path.display().to_string(),
    })
}

impl PyCase {
    /// This case with `[solver]` keys overridden (validated as in a case file).
    pub fn with_solver(
        &self,
        py: Python<'_>,
        integrator: Option<String>,
        rtol: Option<f64>,
        atol: Option<f64>,
        max_iterations: Option<i64>,
    ) -> PyResult<Case> {
        let mut case = self.case.clone();
        case.solver = case
            .solver
            .overridden(rtol, atol, integrator, max_iterations)
            .py_err(py)?;
        Ok(case)
    }
}

#[pymethods]
impl PyCase {
    /// The case's ``name`` (the source when it has none).
    #[getter]
    fn name(&self) -> &str {
        &self.case.name
    }
    /// ``min_on_time``, ``min_a_pmin``, ``max_a_pmin`` or ``min_a_c``.
    #[getter]
    fn problem(&self) -> &'static str {
        self.case.problem.name()
    }
    /// ``spsd``, ``sun_pointing_sail``, ``panel_sail`` or ``steered_sail``.
    #[getter]
    fn thrust_model(&self) -> &'static str {
        self.case.model.name()
    }
    /// ``paper`` or ``exact``.
    #[getter]
    fn dynamics(&self) -> &'static str {
        self.case.dynamics.name()
    }
    /// ``n = a_pmax / a_pmin`` of the (equivalent) smart dust.
    #[getter]
    fn n(&self) -> f64 {
        self.case.thrust.n
    }
    /// ``a_pmin`` of the (equivalent) smart dust in mm/s², or None (a min/max a_pmin case
    /// without a first guess).
    #[getter]
    fn a_pmin_mm_s2(&self) -> Option<f64> {
        self.case.thrust.a_pmin_mm_s2
    }
    /// Semimajor axis of the design orbit, km.
    #[getter]
    fn a0_km(&self) -> f64 {
        self.case.orbit.a0_km
    }
    /// Eccentricity of the design orbit.
    #[getter]
    fn e0(&self) -> f64 {
        self.case.orbit.e0
    }
    /// Solves the case's optimal-control problem from a cold start, as ``smartdust solve``:
    /// a :class:`Solution` (a :class:`SteeredSolution` for a ``steered_sail`` case).
    ///
    /// ``integrator`` (``"adams"`` or ``"dop853"``), ``rtol``, ``atol`` and
    /// ``max_iterations`` override the case's ``[solver]`` table and are validated like it
    /// (errors name ``solver.rtol`` and the bound). The GIL is released while solving;
    /// Ctrl-C is honoured when the solve returns (one solve takes 10 ms to 1 s).
    ///
    /// Raises :class:`smartdust.NotConverged` (with the unconverged solution as its
    /// ``solution``) unless ``check=False``; :class:`smartdust.BadInput` for a case the
    /// solver refuses (an ``a_pmin`` outside ``[a*/n, a*]`` names the interval);
    /// :class:`smartdust.IntegratorFailure` when the integration breaks down.
    #[pyo3(signature = (*, integrator = None, rtol = None, atol = None, max_iterations = None, check = true))]
    fn solve(
        &self,
        py: Python<'_>,
        integrator: Option<String>,
        rtol: Option<f64>,
        atol: Option<f64>,
        max_iterations: Option<i64>,
        check: bool,
    ) -> PyResult<Py<PyAny>> {
        let case = self.with_solver(py, integrator, rtol, atol, max_iterations)?;
        crate::solve::solve(py, case, check)
    }

    /// The validated case as a dict (every number in the units of its key).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let v = serde_json::to_value(&self.case)
            .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
        json_to_py(py, &v)
    }
    fn __repr__(&self) -> String {
        format!(
            "Case(name={:?}, problem={:?}, thrust_model={:?}, n={}, a_pmin_mm_s2={}, dynamics={:?})",
            self.case.name,
            self.case.problem.name(),
            self.case.model.name(),
            self.case.thrust.n,
            self.case
                .thrust
                .a_pmin_mm_s2
                .map_or("None".to_string(), |a| a.to_string()),
            self.case.dynamics.name()
        )
    }
}
