//! `mission` and the `MissionCase` / `MissionResult` classes: smart-dust guidance flown in
//! the Earth-orbit engine, re-solved at every perigee, as `smartdust mission CASE --json`.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use serde_json::Value;

use smartdust::error::{CaseError, Error};
use smartdust::mission::{self, MissionCase, MissionReport, MissionSettings, Overrides};

use crate::case::{load_any, CaseKind, Loaded};
use crate::convert::json_to_py;
use crate::errors::{Failure, IntoPyResult};
use crate::interrupt::detached;
use crate::solve::report_dict;

/// A validated mission case (``smartdust mission``'s case file: ``epoch``, ``[orbit]``
/// with ``rp_re`` / ``ra_re``, ``[thrust]``, ``[sky]``, ``[perturbations]``, ``[run]``).
///
/// Made by :func:`smartdust.load_case` for a file with a top-level ``epoch`` and a
/// ``[thrust]`` table (or with ``kind="mission"``); immutable. Run it with
/// :func:`smartdust.mission`.
#[pyclass(name = "MissionCase", module = "smartdust", frozen)]
#[derive(Clone)]
pub struct PyMissionCase {
    pub case: MissionCase,
    /// Where it came from (the file path, ``<string>`` or ``<dict>``).
    #[pyo3(get)]
    pub source: String,
}

#[pymethods]
impl PyMissionCase {
    /// ``"mission"``.
    #[getter]
    fn kind(&self) -> &'static str {
        CaseKind::Mission.name()
    }
    #[getter]
    fn name(&self) -> &str {
        &self.case.name
    }
    /// The epoch as given, ISO-8601 UTC.
    #[getter]
    fn epoch(&self) -> &str {
        &self.case.epoch_utc
    }
    /// ``run.days``: how long :func:`smartdust.mission` runs unless ``days`` is given.
    #[getter]
    fn days(&self) -> f64 {
        self.case.days
    }
    /// The validated case as a dict (``rp_re``, ``ra_re``, ``n``, ``a_pmin_mm_s2``,
    /// ``sky``, ``perturbations``, ``days``, ``engine_tol`` …).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.case)
    }
    fn __repr__(&self) -> String {
        let c = &self.case;
        format!(
            "MissionCase(name={:?}, epoch={:?}, rp_re={}, ra_re={}, n={}, a_pmin_mm_s2={}, days={})",
            c.name, c.epoch_utc, c.rp_re, c.ra_re, c.n, c.a_pmin_mm_s2, c.days
        )
    }
}

/// The case `mission` was given: a `MissionCase`, or anything `load_case` reads as one.
fn mission_case(py: Python<'_>, case: &Bound<'_, PyAny>) -> PyResult<MissionCase> {
    if let Ok(c) = case.cast::<PyMissionCase>() {
        return Ok(c.get().case.clone());
    }
    match load_any(py, case, Some(CaseKind::Mission))? {
        Loaded::Mission(c) => Ok(c.case),
        _ => Err(
            Failure::Other("load_case(kind='mission') returned another kind".into())
                .into_pyerr(py, None),
        ),
    }
}

/// ``aim_off`` as the CLI's ``--aim-off`` text: a string as it is, a sequence of strings
/// joined by commas (so ``["a", "a"]`` is refused as ``"a,a"`` is).
fn aim_off_list(x: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = x.cast::<PyString>() {
        return s.extract();
    }
    let parts: Vec<String> = x
        .try_iter()
        .and_then(|it| it.map(|p| p?.extract::<String>()).collect())
        .map_err(|_| {
            Failure::from(CaseError::invalid(
                "--aim-off",
                "give a comma-separated string or a list of a, e, apse",
            ))
            .into_pyerr(x.py(), None)
        })?;
    Ok(parts.join(","))
}

/// Runs a smart-dust mission, as ``smartdust mission CASE --json``: every revolution
/// re-solved at its perigee and flown in the engine with the chosen perturbations.
///
/// ``case``: a :class:`MissionCase`, or a path, TOML text or dict read as one.
/// ``days`` (revolutions start until then; bound ``[0.001, 3660]``, named ``--days``),
/// ``perturbations`` (``"none"``, ``"all"`` or a comma-separated list of ``shadow``,
/// ``j2``, ``sun``, ``moon``, ``distance_scaling``), ``open_loop``, ``model_passes``
/// (0 to 3) and ``aim_off`` (the parts of the predicted miss a correction pass aims off:
/// ``"a,e,apse"`` as on the command line, or a list such as ``["apse"]``; default all
/// three; needs ``model_passes >= 1``) are the CLI's options of the same names, validated
/// by the same code (:class:`BadInput` names ``--days``, ``--aim-off`` …).
///
/// Returns a :class:`MissionResult`. When some revolution had no converged re-solve the
/// CLI exits 3: here :class:`NotConverged` is raised with the same message and the result
/// as its ``solution``, unless ``check=False``. The GIL is released; Ctrl-C stops the run
/// after the revolution in flight and raises ``KeyboardInterrupt``.
#[pyfunction]
#[pyo3(name = "mission", signature = (case, *, days = None, perturbations = None, open_loop = false, model_passes = 0, aim_off = None, check = true))]
#[allow(clippy::too_many_arguments)]
pub fn py_mission(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    days: Option<f64>,
    perturbations: Option<String>,
    open_loop: bool,
    model_passes: usize,
    aim_off: Option<&Bound<'_, PyAny>>,
    check: bool,
) -> PyResult<Py<PyAny>> {
    let case = mission_case(py, case)?;
    let aim_off = aim_off.map(aim_off_list).transpose()?;
    let settings = MissionSettings::new(case)
        .with_overrides(&Overrides {
            days,
            perturbations: perturbations.as_deref(),
            open_loop,
            model_passes,
            aim_off: aim_off.as_deref(),
        })
        .py_err(py)?;
    let report = detached(py, |cancel| {
        mission::run(&settings, &[], &mut |_| {
            if cancel.is_set() {
                Err(Error::Other("interrupted".into()))
            } else {
                Ok(())
            }
        })
    })?
    .py_err(py)?;
    let failed = report.failed_revolutions;
    let revolutions = report.revolutions;
    let result = Py::new(py, PyMissionResult { report })?.into_any();
    if check && failed > 0 {
        let message = format!(
            "{failed} of {revolutions} revolutions had no converged re-solve (the loop flew the previous law on them)"
        );
        return Err(Failure::NotConverged {
            reason: message.clone(),
            message,
            residual_norm: f64::NAN,
        }
        .into_pyerr(py, Some(result)));
    }
    Ok(result)
}

/// A mission run: the summary of ``smartdust mission --json`` as attributes, and every
/// revolution as NumPy columns (:meth:`revolutions`).
#[pyclass(name = "MissionResult", module = "smartdust", frozen)]
pub struct PyMissionResult {
    report: MissionReport,
}

/// A column of JSON values as NumPy when it is numeric (integers → int64; floats, with
/// `null` as NaN → float64), else as a list.
fn column(py: Python<'_>, values: &[&Value]) -> PyResult<Py<PyAny>> {
    if values.iter().all(|v| v.is_u64() || v.is_i64()) {
        let v: Vec<i64> = values.iter().filter_map(|v| v.as_i64()).collect();
        if v.len() == values.len() {
            return Ok(PyArray1::from_vec(py, v).into_any().unbind());
        }
    }
    if values.iter().all(|v| v.is_number() || v.is_null()) && values.iter().any(|v| v.is_f64()) {
        let v: Vec<f64> = values
            .iter()
            .map(|v| v.as_f64().unwrap_or(f64::NAN))
            .collect();
        return Ok(PyArray1::from_vec(py, v).into_any().unbind());
    }
    let items = values
        .iter()
        .map(|v| json_to_py(py, v))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(PyList::new(py, items)?.into_any().unbind())
}

#[pymethods]
impl PyMissionResult {
    /// The case name.
    #[getter]
    fn name(&self) -> &str {
        &self.report.name
    }
    /// Start epoch, ISO-8601 UTC.
    #[getter]
    fn epoch(&self) -> &str {
        &self.report.epoch
    }
    /// ``real`` (Meeus' Sun and Moon at the epoch) or ``ideal`` (seed 002's Sun at
    /// 1 au moving uniformly in the ecliptic, the Moon on a circular orbit).
    #[getter]
    fn sky(&self) -> &str {
        &self.report.sky
    }
    /// The perturbations flown, as the CLI prints them (``none`` or a list of
    /// ``shadow``, ``j2``, ``sun``, ``moon``, ``distance_scaling``).
    #[getter]
    fn perturbations(&self) -> &str {
        &self.report.perturbations
    }
    /// True: the design law flown every revolution, no re-solve.
    #[getter]
    fn open_loop(&self) -> bool {
        self.report.open_loop
    }
    /// Full-model correction passes per revolution (0 to 3).
    #[getter]
    fn model_passes(&self) -> usize {
        self.report.model_passes
    }
    /// The re-solves' planar dynamics (``exact``).
    #[getter]
    fn dynamics(&self) -> &str {
        &self.report.dynamics
    }
    /// Revolutions start until this many days after the epoch.
    #[getter]
    fn days(&self) -> f64 {
        self.report.days
    }
    /// The smart dust's ``thrust.n`` (dimensionless).
    #[getter]
    fn n(&self) -> f64 {
        self.report.n
    }
    /// The smart dust's ``thrust.a_pmin_mm_s2``, mm/s².
    #[getter]
    fn a_pmin_mm_s2(&self) -> f64 {
        self.report.a_pmin_mm_s2
    }
    /// Revolutions flown (perigee to perigee).
    #[getter]
    fn revolutions(&self) -> usize {
        self.report.revolutions
    }
    /// Revolutions taken from a checkpoint journal (0 from Python, which
    /// keeps none).
    #[getter]
    fn resumed_revolutions(&self) -> usize {
        self.report.resumed_revolutions
    }
    /// Largest ``|apse error|`` at the perigees, deg, the last one included (apse
    /// error: the perigee's ecliptic longitude minus the Sun's, wrapped into (−180, 180]).
    #[getter]
    fn max_apse_error_deg(&self) -> f64 {
        self.report.max_apse_error_deg
    }
    /// Largest ``|apse error|`` on the 30-min samples inside the revolutions,
    /// deg.
    #[getter]
    fn max_apse_error_in_revolution_deg(&self) -> f64 {
        self.report.max_apse_error_in_revolution_deg
    }
    /// Mean of the per-revolution on-fraction in true anomaly (seed 002 eq 24).
    #[getter]
    fn mean_on_fraction(&self) -> f64 {
        self.report.mean_on_fraction
    }
    /// Mean of the per-revolution on-fraction in time.
    #[getter]
    fn mean_on_time_fraction(&self) -> f64 {
        self.report.mean_on_time_fraction
    }
    /// Revolutions whose re-solve did not converge (the loop flew the previous
    /// law on them; > 0 raises :class:`NotConverged` unless ``check=False``).
    #[getter]
    fn failed_revolutions(&self) -> usize {
        self.report.failed_revolutions
    }
    /// Hours in the Earth's shadow over the run.
    #[getter]
    fn eclipse_hours(&self) -> f64 {
        self.report.eclipse_hours
    }
    /// Final osculating semi-major axis, km.
    #[getter]
    fn final_a_km(&self) -> f64 {
        self.report.final_a_km
    }
    /// Final osculating eccentricity.
    #[getter]
    fn final_e(&self) -> f64 {
        self.report.final_e
    }
    /// Final inclination to the ecliptic of J2000, deg.
    #[getter]
    fn final_i_ecliptic_deg(&self) -> f64 {
        self.report.final_i_ecliptic_deg
    }
    /// Apse error of the final state, deg.
    #[getter]
    fn final_apse_error_deg(&self) -> f64 {
        self.report.final_apse_error_deg
    }
    /// Residual tolerance of the perigee re-solves.
    #[getter]
    fn resolve_tol(&self) -> f64 {
        self.report.resolve_tol
    }
    /// Relative tolerance of the engine's integrator.
    #[getter]
    fn engine_tol(&self) -> f64 {
        self.report.engine_tol
    }
    /// Right-hand-side evaluations of the engine (flights and model passes).
    #[getter]
    fn engine_rhs_evals(&self) -> usize {
        self.report.engine_rhs_evals
    }
    /// Right-hand-side evaluations of the re-solves.
    #[getter]
    fn solve_rhs_evals(&self) -> usize {
        self.report.solve_rhs_evals
    }
    /// Wall time of the run, ms.
    #[getter]
    fn wall_ms(&self) -> f64 {
        self.report.wall_ms
    }
    /// The dict ``smartdust mission --json`` prints.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report)
    }

    /// Every revolution (the JSON's ``per_revolution`` rows, the ``--csv`` columns) as
    /// columns of the same names and units: numeric keys as NumPy arrays of length
    /// ``revolutions`` (int64 for counts, float64 otherwise, NaN where the JSON has
    /// null), the others (``perigee_epoch``, ``status``, ``law_flown``,
    /// ``switches_deg`` …) as lists.
    fn per_revolution<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let v = smartdust::report::to_json(&self.report.per_revolution)
            .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
        let rows: Vec<&serde_json::Map<String, Value>> = v
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_object).collect())
            .unwrap_or_default();
        let d = PyDict::new(py);
        if let Some(first) = rows.first() {
            for key in first.keys() {
                let col: Vec<&Value> = rows
                    .iter()
                    .map(|r| r.get(key).unwrap_or(&Value::Null))
                    .collect();
                d.set_item(key, column(py, &col)?)?;
            }
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let r = &self.report;
        format!(
            "MissionResult(name={:?}, days={}, revolutions={}, max_apse_error_deg={}, failed_revolutions={})",
            r.name, r.days, r.revolutions, r.max_apse_error_deg, r.failed_revolutions
        )
    }
}
