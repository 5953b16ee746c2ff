//! `propagate`, `analytic`, `design` and `region`: the other commands of the CLI, each
//! returning an object whose `to_dict()` is the command's `--json` and whose attributes
//! hold the same numbers (sweeps as NumPy arrays).

use std::path::PathBuf;
use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use smartdust::analytic::{self, AnalyticCase, AnalyticReport};
use smartdust::case::Constants;
use smartdust::design::{self, DesignQuery};
use smartdust::propagate::{self, SwitchingLaw};
use smartdust::region::{self, SweepSpec};
use smartdust::report::analytic::AnalyticJson;
use smartdust::report::design::DesignReport;
use smartdust::report::propagate::PropagateReport;
use smartdust::report::region::RegionReport;
use smartdust::sweep::{Shard, SweepOptions};

use crate::case::PyCase;
use crate::errors::{Failure, IntoPyResult};
use crate::interrupt::detached;
use crate::solve::report_dict;

/// `v` (row-major) as a 2-D array of `shape`.
fn grid2<'py, T: numpy::Element>(
    py: Python<'py>,
    shape: (usize, usize),
    v: Vec<T>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let a = Array2::from_shape_vec(shape, v)
        .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// An optional number as Python prints it.
fn py_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "None".to_string(), |x| x.to_string())
}

fn arr<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

// ---------------------------------------------------------------------------------------
// propagate
// ---------------------------------------------------------------------------------------

/// One revolution flown along a given switching law (no optimisation).
#[pyclass(name = "Flight", module = "smartdust", frozen)]
pub struct PyFlight {
    report: PropagateReport,
}

/// Flies a given switching law for one revolution, as ``smartdust propagate``: the
/// terminal residuals of eq (14), ``max |ω − δ|`` and the work.
///
/// ``switches_deg``: switch angles ν in deg, strictly increasing in (0, 360); ``tau0``:
/// the ECS state at ν = 0 (0 off, 1 on); ``integrator``: ``"adams"`` / ``"dop853"``
/// (default: the case's). Raises :class:`BadInput` naming ``--switches-deg[i]``,
/// ``--tau0`` or ``thrust.model`` (a steered sail has no switching law).
#[pyfunction]
#[pyo3(name = "propagate", signature = (case, switches_deg, *, tau0 = 0, integrator = None))]
pub fn py_propagate(
    py: Python<'_>,
    case: &PyCase,
    switches_deg: Vec<f64>,
    tau0: u8,
    integrator: Option<String>,
) -> PyResult<PyFlight> {
    let case = case.with_solver(py, integrator, None, None, None)?;
    let law = SwitchingLaw::from_degrees(tau0, &switches_deg).py_err(py)?;
    let kind = case.solver.integrator;
    let out = detached(py, |_| {
        let start = Instant::now();
        propagate::fly_case(&case, &law, kind).map(|(a, f)| (a, f, start.elapsed()))
    })?;
    let (a_pmin_mm_s2, flight, wall) = out.py_err(py)?;
    let wall_ms = wall.as_secs_f64() * 1e3;
    Ok(PyFlight {
        report: PropagateReport::new(&case, kind, a_pmin_mm_s2, &law, &flight, wall_ms),
    })
}

#[pymethods]
impl PyFlight {
    #[getter]
    fn switches_deg(&self) -> Vec<f64> {
        self.report.switches_deg.clone()
    }
    #[getter]
    fn on_arcs_deg(&self) -> Vec<[f64; 2]> {
        self.report.on_arcs_deg.clone()
    }
    #[getter]
    fn on_fraction(&self) -> f64 {
        self.report.on_fraction
    }
    /// ``a_over_a0_minus_1``, ``e_minus_e0``, ``omega_minus_omega_sun_t_deg`` (eq 14).
    #[getter]
    fn terminal_residual(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.terminal_residual)
    }
    /// Norm of the terminal residual with ω in rad.
    #[getter]
    fn residual_norm(&self) -> f64 {
        self.report.residual_norm
    }
    #[getter]
    fn max_abs_omega_minus_delta_deg(&self) -> f64 {
        self.report.max_abs_omega_minus_delta_deg
    }
    #[getter]
    fn max_abs_omega_minus_delta_at_nu_deg(&self) -> f64 {
        self.report.max_abs_omega_minus_delta_at_nu_deg
    }
    #[getter]
    fn t_f_days(&self) -> f64 {
        self.report.t_f_days
    }
    /// ``a_km``, ``e``, ``omega_deg``, ``t_days`` at ν = 360°.
    #[getter]
    fn final_state(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.final_state)
    }
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.stats)
    }
    /// The dict ``smartdust propagate --json`` prints.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report)
    }
    fn __repr__(&self) -> String {
        format!(
            "Flight(case={:?}, switches_deg={:?}, residual_norm={:e}, max_abs_omega_minus_delta_deg={})",
            self.report.case,
            self.report.switches_deg,
            self.report.residual_norm,
            self.report.max_abs_omega_minus_delta_deg
        )
    }
}

// ---------------------------------------------------------------------------------------
// analytic
// ---------------------------------------------------------------------------------------

/// Seed 002 Section 3 for one orbit: ``G(e0)`` closed form, quadrature and fit (36), eqs
/// (39), (41) and the scientific-phase time (43)–(45).
#[pyclass(name = "Analytic", module = "smartdust", frozen)]
pub struct PyAnalytic {
    report: AnalyticReport,
}

/// The analytic results of seed 002 Section 3, as ``smartdust analytic`` (radii in R⊕).
#[pyfunction]
#[pyo3(name = "analytic", signature = (*, rp_re = 11.0, ra_re = 23.0, n = 1.8, r_star_re = 15.0))]
pub fn py_analytic(
    py: Python<'_>,
    rp_re: f64,
    ra_re: f64,
    n: f64,
    r_star_re: f64,
) -> PyResult<PyAnalytic> {
    let case = AnalyticCase {
        rp_re,
        ra_re,
        n,
        r_star_re,
        ..AnalyticCase::default()
    };
    case.validate().py_err(py)?;
    let rep = detached(py, |_| analytic::report(&Constants::default(), &case))?.map_err(|e| {
        Failure::BadInput {
            message: e.to_string(),
            field: None,
        }
        .into_pyerr(py, None)
    })?;
    Ok(PyAnalytic { report: rep })
}

#[pymethods]
impl PyAnalytic {
    #[getter]
    fn a0_re(&self) -> f64 {
        self.report.a0_re
    }
    #[getter]
    fn e0(&self) -> f64 {
        self.report.e0
    }
    /// ``G(e0) = 3π / (1 − e0²)^{3/2}``.
    #[getter]
    fn g_exact(&self) -> f64 {
        self.report.g_exact
    }
    #[getter]
    fn g_quadrature(&self) -> f64 {
        self.report.g_quadrature
    }
    /// The paper's fit (36).
    #[getter]
    fn g_fit(&self) -> f64 {
        self.report.g_fit
    }
    /// Largest ``|fit − G|`` on [0, 0.9].
    #[getter]
    fn g_fit_max_abs_error(&self) -> f64 {
        self.report.g_fit_max_abs_error
    }
    /// Eq (39) with the exact ``G``, mm/s².
    #[getter]
    fn a_pmin_max_eq39_mm_s2(&self) -> f64 {
        self.report.a_pmin_max_eq39_mm_s2
    }
    /// Eq (41) with the exact ``G``, mm/s².
    #[getter]
    fn a_pmin_min_eq41_mm_s2(&self) -> f64 {
        self.report.a_pmin_min_eq41_mm_s2
    }
    /// Scientific-phase time ``Δt_sp`` (eq 43), days.
    #[getter]
    fn delta_t_sp_days(&self) -> f64 {
        self.report.delta_t_sp_days
    }
    /// The ``G(e0)`` table as 1-D arrays: ``e0``, ``g_exact``, ``g_quadrature``,
    /// ``g_fit``, ``f_capital`` (NaN where undefined), ``fit_error``, ``fit_rel_error``.
    #[getter]
    fn g_table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.report.g_table;
        let d = PyDict::new(py);
        d.set_item("e0", arr(py, t.iter().map(|r| r.e0).collect()))?;
        d.set_item("g_exact", arr(py, t.iter().map(|r| r.g_exact).collect()))?;
        d.set_item(
            "g_quadrature",
            arr(py, t.iter().map(|r| r.g_quadrature).collect()),
        )?;
        d.set_item("g_fit", arr(py, t.iter().map(|r| r.g_fit).collect()))?;
        d.set_item(
            "f_capital",
            arr(
                py,
                t.iter().map(|r| r.f_capital.unwrap_or(f64::NAN)).collect(),
            ),
        )?;
        d.set_item(
            "fit_error",
            arr(py, t.iter().map(|r| r.fit_error).collect()),
        )?;
        d.set_item(
            "fit_rel_error",
            arr(py, t.iter().map(|r| r.fit_rel_error).collect()),
        )?;
        Ok(d)
    }
    /// Eqs (39), (41) and ``Δt_sp`` against the apogee radius, 1-D arrays: ``ra_re``,
    /// ``a0_re``, ``e0``, ``a_pmin_max_eq39_mm_s2``, ``a_pmin_min_eq41_mm_s2``,
    /// ``delta_t_sp_days``, ``period_days``.
    #[getter]
    fn ra_sweep<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.report.ra_sweep;
        let d = PyDict::new(py);
        d.set_item("ra_re", arr(py, t.iter().map(|r| r.ra_re).collect()))?;
        d.set_item("a0_re", arr(py, t.iter().map(|r| r.a0_re).collect()))?;
        d.set_item("e0", arr(py, t.iter().map(|r| r.e0).collect()))?;
        d.set_item(
            "a_pmin_max_eq39_mm_s2",
            arr(py, t.iter().map(|r| r.a_pmin_max_eq39_mm_s2).collect()),
        )?;
        d.set_item(
            "a_pmin_min_eq41_mm_s2",
            arr(py, t.iter().map(|r| r.a_pmin_min_eq41_mm_s2).collect()),
        )?;
        d.set_item(
            "delta_t_sp_days",
            arr(py, t.iter().map(|r| r.delta_t_sp_days).collect()),
        )?;
        d.set_item(
            "period_days",
            arr(py, t.iter().map(|r| r.period_days).collect()),
        )?;
        Ok(d)
    }
    /// The dict ``smartdust analytic --json`` prints.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &AnalyticJson::new(&self.report))
    }
    fn __repr__(&self) -> String {
        format!(
            "Analytic(a0_re={}, e0={}, a_pmin_max_eq39_mm_s2={}, delta_t_sp_days={})",
            self.report.a0_re,
            self.report.e0,
            self.report.a_pmin_max_eq39_mm_s2,
            self.report.delta_t_sp_days
        )
    }
}

// ---------------------------------------------------------------------------------------
// design
// ---------------------------------------------------------------------------------------

/// The apogee radii on which a given smart dust is admissible.
#[pyclass(name = "Design", module = "smartdust", frozen)]
pub struct PyDesign {
    report: DesignReport,
}

/// The apogee interval ``[r_a,min, r_a,max]`` (R⊕) where the smart dust ``(n, a_pmin)``
/// is admissible on orbits of perigee ``rp_re``, as ``smartdust design``: each end by
/// root finding on solved TPBVPs. ``ra_re_range`` (default ``1.05 rp_re`` to lunar
/// distance) bounds the search; ``case`` supplies constants, dynamics and tolerances
/// (its orbit is ignored; default: a case file's defaults).
///
/// An end that lies outside the range is ``None`` with its reason; an end whose
/// computation failed raises :class:`NotConverged` (its ``solution`` is the Design) or
/// :class:`IntegratorFailure`, as the command's exit codes 3 and 4, unless ``check=False``.
#[pyfunction]
#[pyo3(name = "design", signature = (*, n, a_pmin_mm_s2, rp_re, ra_re_range = None, r_star_re = 15.0, case = None, check = true))]
#[allow(clippy::too_many_arguments)]
pub fn py_design(
    py: Python<'_>,
    n: f64,
    a_pmin_mm_s2: f64,
    rp_re: f64,
    ra_re_range: Option<[f64; 2]>,
    r_star_re: f64,
    case: Option<&PyCase>,
    check: bool,
) -> PyResult<Py<PyAny>> {
    let base = match case {
        Some(c) => c.case.clone(),
        None => design::default_base_case().py_err(py)?,
    };
    let q = DesignQuery::new(n, a_pmin_mm_s2, rp_re, ra_re_range, r_star_re).py_err(py)?;
    design::validate(&q).py_err(py)?;
    let out = detached(py, |_| {
        let start = Instant::now();
        design::design(&base, &q).map(|d| (d, start.elapsed()))
    })?;
    let (d, wall) = out.py_err(py)?;
    let code = d.failure_exit_code();
    let why = d.failure_reason().unwrap_or_default();
    let report = DesignReport::new(base.dynamics.name(), &d, wall.as_secs_f64() * 1e3);
    let obj = Py::new(py, PyDesign { report })?.into_any();
    let message = format!("design incomplete: {why}");
    match (code, check) {
        (Some(4), true) => Err(Failure::Integrator(message).into_pyerr(py, None)),
        (Some(_), true) => Err(Failure::NotConverged {
            message,
            reason: why,
            residual_norm: f64::NAN,
        }
        .into_pyerr(py, Some(obj))),
        _ => Ok(obj),
    }
}

#[pymethods]
impl PyDesign {
    /// Lowest admissible apogee radius (R⊕), or None (see ``ra_re_min_reason``).
    #[getter]
    fn ra_re_min(&self) -> Option<f64> {
        self.report.ra_re_min
    }
    #[getter]
    fn ra_re_min_reason(&self) -> Option<String> {
        self.report.ra_re_min_reason.clone()
    }
    /// Highest admissible apogee radius (R⊕), or None (see ``ra_re_max_reason``).
    #[getter]
    fn ra_re_max(&self) -> Option<f64> {
        self.report.ra_re_max
    }
    #[getter]
    fn ra_re_max_reason(&self) -> Option<String> {
        self.report.ra_re_max_reason.clone()
    }
    /// ``Δt_sp`` (days) at the lower / upper end, None where the end is.
    #[getter]
    fn delta_t_sp_days_at_min(&self) -> Option<f64> {
        self.report.delta_t_sp_days_at_min
    }
    #[getter]
    fn delta_t_sp_days_at_max(&self) -> Option<f64> {
        self.report.delta_t_sp_days_at_max
    }
    /// The scan ``a*(r_a)``: ``{"ra_re": ..., "a_star_mm_s2": ...}``, 1-D arrays.
    #[getter]
    fn scan<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.report.scan_ra_re_a_star_mm_s2;
        let d = PyDict::new(py);
        d.set_item("ra_re", arr(py, s.iter().map(|p| p[0]).collect()))?;
        d.set_item("a_star_mm_s2", arr(py, s.iter().map(|p| p[1]).collect()))?;
        Ok(d)
    }
    /// The dict ``smartdust design --json`` prints.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report)
    }
    fn __repr__(&self) -> String {
        format!(
            "Design(n={}, a_pmin_mm_s2={}, rp_re={}, ra_re_min={}, ra_re_max={})",
            self.report.n,
            self.report.a_pmin_mm_s2,
            self.report.rp_re,
            py_opt(self.report.ra_re_min),
            py_opt(self.report.ra_re_max)
        )
    }
}

// ---------------------------------------------------------------------------------------
// region
// ---------------------------------------------------------------------------------------

/// The admissible region S (boundary rows) and, if asked, the on-time map inside it.
#[pyclass(name = "Region", module = "smartdust", frozen)]
pub struct PyRegion {
    report: RegionReport,
    map_points: usize,
}

/// The admissible ``(n, a_pmin)`` region of the case's orbit, as ``smartdust region``:
/// at ``points`` values of ``n`` on ``[n_min, n_max]`` the numeric ``a_pmin^(min)(n)`` and
/// ``a_pmin^(max)(n)`` from TPBVPs beside eqs (41)/(39); with ``on_time_map=True`` also
/// ``min_on_time`` on a ``map_points × map_points`` grid inside S.
///
/// Runs in parallel in Rust (``threads``, default all cores) with the GIL released.
/// ``shard="i/N"`` (or ``(i, N)``) evaluates only that shard's points (whole chains of the
/// map); ``csv`` / ``map_csv`` journal every finished point and resume an interrupted
/// sweep, exactly as the CLI. Ctrl-C stops the sweep within one point per thread (the
/// finished points stay journalled) and raises ``KeyboardInterrupt``.
///
/// Raises :class:`NotConverged` (its ``solution`` is the Region) when a point did not
/// converge, unless ``check=False``; :class:`BadInput` for a bad grid or shard;
/// :class:`OutputError` for CSV/journal problems.
#[pyfunction]
#[pyo3(name = "region", signature = (case, *, n_min = 1.0, n_max = 2.0, points = 51, on_time_map = false,
    map_points = 21, shard = None, threads = None, csv = None, map_csv = None,
    progress = false, check = true))]
#[allow(clippy::too_many_arguments)]
pub fn py_region(
    py: Python<'_>,
    case: &PyCase,
    n_min: f64,
    n_max: f64,
    points: usize,
    on_time_map: bool,
    map_points: usize,
    shard: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
    csv: Option<PathBuf>,
    map_csv: Option<PathBuf>,
    progress: bool,
    check: bool,
) -> PyResult<Py<PyAny>> {
    let shard_text: Option<String> = match shard {
        None => None,
        Some(s) => Some(match s.extract::<(i64, i64)>() {
            Ok((i, n)) => format!("{i}/{n}"),
            Err(_) => s.extract::<String>()?,
        }),
    };
    let parsed: Option<Shard> = match &shard_text {
        Some(s) => Some(s.parse().py_err(py)?),
        None => None,
    };
    let spec = SweepSpec {
        n_min,
        n_max,
        points,
        map_points: on_time_map.then_some(map_points),
    };
    let case = case.case.clone();
    let result = detached(py, |cancel| {
        let opts = |out: &Option<PathBuf>| SweepOptions {
            shard: parsed,
            out_csv: out.clone(),
            progress,
            threads,
            cancel: Some(cancel.clone()),
            ..SweepOptions::default()
        };
        region::sweep(&case, &spec, &opts(&csv), &opts(&map_csv))
    })?;
    let s = result.py_err(py)?;
    let report = RegionReport::from_sweep(&case, &s, shard_text);
    let converged = s.all_converged();
    let failure = s.first_failure();
    let obj = Py::new(py, PyRegion { report, map_points })?.into_any();
    // As the command's exit code: a point that failed outright first (4, 2 or 1 by its
    // kind), then any point that did not converge (3).
    if let (Some(f), true) = (failure, check) {
        let message = f.to_string();
        return Err(match f.exit_code() {
            4 => Failure::Integrator(message),
            2 => Failure::BadInput {
                message,
                field: None,
            },
            _ => Failure::Other(message),
        }
        .into_pyerr(py, None));
    }
    if check && !converged {
        return Err(Failure::NotConverged {
            message: "some region points did not converge (see converged = false rows)".into(),
            reason: "some region points did not converge".into(),
            residual_norm: f64::NAN,
        }
        .into_pyerr(py, Some(obj)));
    }
    Ok(obj)
}

#[pymethods]
impl PyRegion {
    /// ``a*`` in mm/s² (eq 21; independent of ``n``).
    #[getter]
    fn a_star_mm_s2(&self) -> f64 {
        self.report.a_star_mm_s2
    }
    /// ``"converged"`` or ``"not converged: see rows"``.
    #[getter]
    fn status(&self) -> &str {
        &self.report.status
    }
    /// The boundary as 1-D arrays, one entry per ``n`` evaluated (a shard's only):
    /// ``index`` (the point's index in the full grid), ``n``, ``a_pmin_min_mm_s2``,
    /// ``a_pmin_max_mm_s2``, ``a_pmin_min_eq41_mm_s2``, ``a_pmin_max_eq39_mm_s2`` (mm/s²),
    /// ``min_converged``, ``max_converged`` (bool), ``min_residual_norm``,
    /// ``max_residual_norm``, ``min_on_fraction``, ``max_on_fraction``.
    #[getter]
    fn boundary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = &self.report.rows;
        let d = PyDict::new(py);
        d.set_item(
            "index",
            PyArray1::from_vec(py, rows.iter().map(|r| r.index as i64).collect()),
        )?;
        let f = |g: &dyn Fn(&region::RegionRow) -> f64| {
            arr(py, rows.iter().map(|r| g(&r.row)).collect())
        };
        d.set_item("n", f(&|r| r.n))?;
        d.set_item("a_pmin_min_mm_s2", f(&|r| r.a_pmin_min_mm_s2))?;
        d.set_item("a_pmin_max_mm_s2", f(&|r| r.a_pmin_max_mm_s2))?;
        d.set_item("a_pmin_min_eq41_mm_s2", f(&|r| r.a_pmin_min_eq41_mm_s2))?;
        d.set_item("a_pmin_max_eq39_mm_s2", f(&|r| r.a_pmin_max_eq39_mm_s2))?;
        d.set_item(
            "min_converged",
            PyArray1::from_vec(py, rows.iter().map(|r| r.row.min_converged).collect()),
        )?;
        d.set_item(
            "max_converged",
            PyArray1::from_vec(py, rows.iter().map(|r| r.row.max_converged).collect()),
        )?;
        d.set_item("min_residual_norm", f(&|r| r.min_residual_norm))?;
        d.set_item("max_residual_norm", f(&|r| r.max_residual_norm))?;
        d.set_item("min_on_fraction", f(&|r| r.min_on_fraction))?;
        d.set_item("max_on_fraction", f(&|r| r.max_on_fraction))?;
        Ok(d)
    }
    /// The on-time map as 2-D arrays of shape ``(chains, map_points)``: row ``i`` is one
    /// ``n`` (ascending; a shard holds only its chains), column ``j`` the position in
    /// ``[a*/n, a*]`` from the top (fraction 0.975) down (0.025). Keys: ``index``, ``n``,
    /// ``a_pmin_mm_s2`` (mm/s²), ``fraction_of_interval``, ``on_fraction``,
    /// ``asymmetry_deg``, ``residual_norm`` (float), ``n_arcs`` (int), ``converged``
    /// (bool). None when the sweep had no map.
    #[getter]
    fn on_time_map<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let cells = &self.report.on_time_map;
        let m = self.map_points;
        if cells.is_empty() || m == 0 || !cells.len().is_multiple_of(m) {
            return Ok(None);
        }
        let shape = (cells.len() / m, m);
        let d = PyDict::new(py);
        let col = |g: &dyn Fn(&region::OnTimeRow) -> f64| {
            grid2(py, shape, cells.iter().map(|c| g(&c.row)).collect())
        };
        d.set_item(
            "index",
            grid2(py, shape, cells.iter().map(|c| c.index as i64).collect())?,
        )?;
        d.set_item("n", col(&|c| c.n)?)?;
        d.set_item("a_pmin_mm_s2", col(&|c| c.a_pmin_mm_s2)?)?;
        d.set_item("fraction_of_interval", col(&|c| c.fraction_of_interval)?)?;
        d.set_item("on_fraction", col(&|c| c.on_fraction)?)?;
        d.set_item("asymmetry_deg", col(&|c| c.asymmetry_deg)?)?;
        d.set_item("residual_norm", col(&|c| c.residual_norm)?)?;
        d.set_item(
            "n_arcs",
            grid2(
                py,
                shape,
                cells.iter().map(|c| c.row.n_arcs as i64).collect(),
            )?,
        )?;
        d.set_item(
            "converged",
            grid2(py, shape, cells.iter().map(|c| c.row.converged).collect())?,
        )?;
        Ok(Some(d))
    }
    /// The dict ``smartdust region --json`` prints (rows and map cells as lists of dicts).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report)
    }
    fn __repr__(&self) -> String {
        format!(
            "Region(case={:?}, status={:?}, points={}, map_cells={}, shard={:?})",
            self.report.case,
            self.report.status,
            self.report.rows.len(),
            self.report.on_time_map.len(),
            self.report.shard
        )
    }
}
