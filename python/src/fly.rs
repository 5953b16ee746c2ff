//! `fly` and the `FlyCase` / `FlyResult` classes: a 3D Earth-orbit case flown by the
//! engine, as `smartdust fly CASE --json` (and `--csv` for the time history).

use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use smartdust::engine::run::TerminalReason;
use smartdust::fly::build::{elements_in_frame, from_eme2000};
use smartdust::fly::case::parse_shadow;
use smartdust::fly::{fly, Flown, FlyCase};
use smartdust::report::fly::{Elements, FlyReport};

use crate::case::{load_any, CaseKind, Loaded};
use crate::errors::{Failure, IntoPyResult};
use crate::interrupt::detached;
use crate::solve::report_dict;

/// A validated 3D Earth-orbit case (``smartdust fly``'s case file: ``epoch``, ``[orbit]``,
/// ``[forces]``, ``[sail]``, ``[shadow]``, ``[control]``, ``[run]``, ``[constants]``).
///
/// Made by :func:`smartdust.load_case` for a file with a top-level ``epoch`` and no
/// ``[thrust]`` table (or with ``kind="fly"``); immutable. Fly it with :func:`smartdust.fly`.
#[pyclass(name = "FlyCase", module = "smartdust", frozen)]
#[derive(Clone)]
pub struct PyFlyCase {
    pub case: FlyCase,
    /// Where it came from (the file path, ``<string>`` or ``<dict>``).
    #[pyo3(get)]
    pub source: String,
}

#[pymethods]
impl PyFlyCase {
    /// ``"fly"`` (a planar :class:`Case` has ``"planar"``).
    #[getter]
    fn kind(&self) -> &'static str {
        CaseKind::Fly.name()
    }
    #[getter]
    fn name(&self) -> &str {
        &self.case.name
    }
    #[getter]
    fn description(&self) -> Option<&str> {
        self.case.description.as_deref()
    }
    /// The epoch, ISO-8601 UTC.
    #[getter]
    fn epoch(&self) -> String {
        self.case.epoch_utc()
    }
    /// The frame of the elements and of the trajectory's vectors: ``eme2000`` or
    /// ``ecliptic_j2000``.
    #[getter]
    fn frame(&self) -> &'static str {
        self.case.frame.name()
    }
    /// Initial osculating elements in :attr:`frame`: ``a_km, e, i_deg, raan_deg, argp_deg,
    /// nu_deg``.
    #[getter]
    fn elements(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &Elements::from(&self.case.elements))
    }
    /// ``run.days``: how long :func:`smartdust.fly` flies unless ``days`` is given.
    #[getter]
    fn days(&self) -> f64 {
        self.case.run.days
    }
    /// ``none``, ``ideal_flat`` or ``spsd``.
    #[getter]
    fn sail(&self) -> &'static str {
        self.case.sail.name()
    }
    /// The shadow model: ``none``, ``conical``, ``conical_penumbra_as_umbra``,
    /// ``cylindrical`` or ``segment``.
    #[getter]
    fn shadow(&self) -> &'static str {
        self.case.shadow.name()
    }
    /// The ``[problem]`` table as written (the minimum-time problems), or None; ``fly``
    /// does not read it.
    #[getter]
    fn problem(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        match &self.case.problem {
            Some(t) => report_dict(py, t),
            None => Ok(py.None()),
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "FlyCase(name={:?}, epoch={:?}, frame={:?}, days={}, sail={:?}, shadow={:?})",
            self.case.name,
            self.case.epoch_utc(),
            self.case.frame.name(),
            self.case.run.days,
            self.case.sail.name(),
            self.case.shadow.name()
        )
    }
}

/// The case `fly` was given: a `FlyCase`, or anything `load_case` reads as one.
fn fly_case(py: Python<'_>, case: &Bound<'_, PyAny>) -> PyResult<FlyCase> {
    if let Ok(c) = case.cast::<PyFlyCase>() {
        return Ok(c.get().case.clone());
    }
    match load_any(py, case, Some(CaseKind::Fly))? {
        Loaded::Fly(c) => Ok(c.case),
        // `load_any` with a kind returns that kind or raises.
        _ => Err(
            Failure::Other("load_case(kind='fly') returned another kind".into())
                .into_pyerr(py, None),
        ),
    }
}

/// Flies a 3D Earth-orbit case with the engine, as ``smartdust fly CASE --json``.
///
/// ``case``: a :class:`FlyCase`, or a path, TOML text or dict read as one
/// (``load_case(case, kind="fly")``). ``days`` overrides ``run.days`` (bound
/// ``(0, 36525]``, named ``--days`` as on the command line); ``shadow`` overrides
/// ``shadow.model`` (``none``, ``conical``, ``conical_penumbra_as_umbra``,
/// ``cylindrical``, ``segment``; named ``--shadow``).
///
/// Returns a :class:`FlyResult` whose ``to_dict()`` is the CLI's JSON (wall time aside)
/// and whose ``trajectory()`` holds the ``--csv`` columns as NumPy arrays.
///
/// The GIL is released while flying. Ctrl-C stops the run at its next step and raises
/// ``KeyboardInterrupt`` (the CLI exits 130 and reports what was flown; here the partial
/// flight is dropped). Raises :class:`BadInput` for a bad case or override,
/// :class:`IntegratorFailure` when the integration breaks down. A case with seed 003's
/// ``[mission]`` table raises :class:`BadInput` naming ``mission``: its round trip is flown
/// by ``smartdust fly`` only, not yet by the binding.
#[pyfunction]
#[pyo3(name = "fly", signature = (case, *, days = None, shadow = None))]
pub fn py_fly(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    days: Option<f64>,
    shadow: Option<String>,
) -> PyResult<PyFlyResult> {
    let mut case = fly_case(py, case)?;
    if case.mission.is_some() {
        // `fly` below would propagate the orbit without the round trip's legs: refuse
        // rather than return a flight that is not what the case describes.
        let refused: Result<(), _> = Err(smartdust::error::CaseError::invalid(
            "mission",
            "seed 003's [mission] round trips are flown by `smartdust fly` only; the Python binding does not fly them yet",
        ));
        refused.py_err(py)?;
    }
    if let Some(s) = &shadow {
        case.shadow = parse_shadow("--shadow", s).py_err(py)?;
    }
    let flown = detached(py, |cancel| fly(&case, days, &mut |_| !cancel.is_set()))?;
    let flown = flown.py_err(py)?;
    if flown.result.reason == TerminalReason::Interrupted {
        // Only a raised cancel flag stops the run, and `detached` then raised already.
        return Err(Failure::Other("the flight was interrupted".into()).into_pyerr(py, None));
    }
    let report = FlyReport::new(&case, &flown);
    Ok(PyFlyResult {
        case,
        flown,
        report,
    })
}

/// A flown 3D case: the scalars of ``smartdust fly --json`` as attributes, the time
/// history as NumPy arrays (:meth:`trajectory`).
#[pyclass(name = "FlyResult", module = "smartdust", frozen)]
pub struct PyFlyResult {
    case: FlyCase,
    flown: Flown,
    report: FlyReport,
}

/// `v` (row-major, 3 per row) as an `(n, 3)` array.
fn rows3<'py>(py: Python<'py>, v: Vec<[f64; 3]>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len();
    let a = Array2::from_shape_vec((n, 3), v.into_iter().flatten().collect())
        .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
    Ok(PyArray2::from_owned_array(py, a))
}

#[pymethods]
impl PyFlyResult {
    /// ``ok`` (an interrupted flight raises ``KeyboardInterrupt`` instead).
    #[getter]
    fn status(&self) -> &'static str {
        self.report.status
    }
    #[getter]
    fn name(&self) -> &str {
        &self.report.name
    }
    /// Start epoch, ISO-8601 UTC.
    #[getter]
    fn epoch(&self) -> &str {
        &self.report.epoch
    }
    /// Epoch of the last state, ISO-8601 UTC.
    #[getter]
    fn end_epoch(&self) -> &str {
        &self.report.end_epoch
    }
    #[getter]
    fn days_requested(&self) -> f64 {
        self.report.days_requested
    }
    #[getter]
    fn days_flown(&self) -> f64 {
        self.report.days_flown
    }
    /// Why the run stopped: ``duration``, ``reentry``, ``escape``, ``target_a``,
    /// ``target_e``.
    #[getter]
    fn terminal_reason(&self) -> &'static str {
        self.report.terminal_reason
    }
    /// The frame of the elements and of ``r_vec_km`` / ``v_vec_km_s``.
    #[getter]
    fn frame(&self) -> &'static str {
        self.report.model.frame
    }
    /// Osculating elements at the epoch in :attr:`frame`: ``a_km, e, i_deg, raan_deg,
    /// argp_deg, nu_deg``.
    #[getter]
    fn initial_elements(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.initial_elements)
    }
    /// Osculating elements of the last state, same keys.
    #[getter]
    fn final_elements(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.final_elements)
    }
    #[getter]
    fn delta_a_km(&self) -> f64 {
        self.report.delta_a_km
    }
    #[getter]
    fn delta_e(&self) -> f64 {
        self.report.delta_e
    }
    #[getter]
    fn delta_i_deg(&self) -> f64 {
        self.report.delta_i_deg
    }
    /// Wrapped into (−180, 180].
    #[getter]
    fn delta_raan_deg(&self) -> f64 {
        self.report.delta_raan_deg
    }
    /// ``count``, ``total_hours``, ``longest_minutes`` and ``list`` of ``{entry, exit,
    /// minutes, started_inside}`` (ISO UTC; ``exit`` None when the run ended in shadow).
    #[getter]
    fn eclipses(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.eclipses)
    }
    /// Work counts: ``rhs_evals``, ``steps``, ``rejected_steps``, ``restarts``,
    /// ``events_located``, ``reflown_steps``, ``samples``, ``wall_ms``.
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.stats)
    }
    /// How it was obtained: frames, integrator and tolerances, force terms, sail, shadow,
    /// attitude, constants.
    #[getter]
    fn model(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.model)
    }
    /// The dict ``smartdust fly --json`` prints.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report)
    }

    /// The time history, one entry per sample (``run.sample_minutes`` apart, the ends
    /// included): the columns of ``smartdust fly --csv`` with the same names and units, at
    /// full precision, as NumPy arrays of length ``stats["samples"]``:
    ///
    /// - ``epoch_utc``: ISO-8601 UTC strings (``str`` array);
    /// - ``t_days``: time since the epoch, days;
    /// - ``a_km``, ``e``, ``i_deg``, ``raan_deg``, ``argp_deg``, ``nu_deg``: osculating
    ///   elements in :attr:`frame`;
    /// - ``r_km``: distance from the Earth's centre, km;
    /// - ``eclipse``: bool, in shadow (the CSV's 0/1);
    /// - ``shadow_factor``: visible fraction of the solar disc, 0 to 1;
    /// - ``accel_<term>_km_s2``: acceleration magnitude of each force term
    ///   (``model["terms"]``), km/s²;
    ///
    /// and, not in the CSV, the state in :attr:`frame` as ``(n, 3)`` arrays: ``r_vec_km``
    /// (km) and ``v_vec_km_s`` (km/s).
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let samples = &self.flown.result.samples;
        let n = samples.len();
        let mut epochs = Vec::with_capacity(n);
        let mut cols: [Vec<f64>; 9] = Default::default();
        let mut eclipse = Vec::with_capacity(n);
        let mut r_vec = Vec::with_capacity(n);
        let mut v_vec = Vec::with_capacity(n);
        let terms = &self.flown.term_names;
        let mut accel: Vec<Vec<f64>> = vec![Vec::with_capacity(n); terms.len()];
        for s in samples {
            let el = Elements::from(&elements_in_frame(&self.case, &s.r_km, &s.v_km_s));
            epochs.push(smartdust::astro::time::format_iso_utc(
                self.case.epoch + hifitime::Duration::from_seconds(s.t_s),
            ));
            let row = [
                s.t_s / 86_400.0,
                el.a_km,
                el.e,
                el.i_deg,
                el.raan_deg,
                el.argp_deg,
                el.nu_deg,
                smartdust::model::vec3::norm(&s.r_km),
                s.shadow_factor,
            ];
            for (c, x) in cols.iter_mut().zip(row) {
                c.push(x);
            }
            eclipse.push(s.eclipsed);
            r_vec.push(from_eme2000(self.case.frame, &s.r_km));
            v_vec.push(from_eme2000(self.case.frame, &s.v_km_s));
            for (c, a) in accel.iter_mut().zip(&s.accel_km_s2) {
                c.push(*a);
            }
        }
        let d = PyDict::new(py);
        let np = py.import("numpy")?;
        d.set_item("epoch_utc", np.call_method1("array", (epochs,))?)?;
        let names = [
            "t_days", "a_km", "e", "i_deg", "raan_deg", "argp_deg", "nu_deg", "r_km",
        ];
        let [t, a, e, i, raan, argp, nu, r, shadow] = cols;
        for (k, v) in names.iter().zip([t, a, e, i, raan, argp, nu, r]) {
            d.set_item(*k, PyArray1::from_vec(py, v))?;
        }
        d.set_item("eclipse", PyArray1::from_vec(py, eclipse))?;
        d.set_item("shadow_factor", PyArray1::from_vec(py, shadow))?;
        for (name, v) in terms.iter().zip(accel) {
            d.set_item(format!("accel_{name}_km_s2"), PyArray1::from_vec(py, v))?;
        }
        d.set_item("r_vec_km", rows3(py, r_vec)?)?;
        d.set_item("v_vec_km_s", rows3(py, v_vec)?)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let r = &self.report;
        format!(
            "FlyResult(name={:?}, days_flown={}, terminal_reason={:?}, delta_a_km={}, delta_i_deg={}, eclipses={})",
            r.name, r.days_flown, r.terminal_reason, r.delta_a_km, r.delta_i_deg, r.eclipses.count
        )
    }
}
