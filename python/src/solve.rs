//! `Case.solve` and the `Solution` class.

use std::collections::BTreeMap;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use smartdust::case::{Case, ThrustKind};
use smartdust::propagate::Scaled;
use smartdust::report::solve::{
    a_c_mm_s2, SolveReport, SolveStatsReport, SteeredSolveReport, STEERED_ALPHA_SAMPLES,
};
use smartdust::shoot::steered::SteeredSolution;
use smartdust::shoot::{self, Solution, SolveOptions, Status};

use crate::convert::json_to_py;
use crate::errors::{Failure, IntoPyResult};
use crate::interrupt::detached;

/// A solved switching law, with everything needed to trust it (status, residuals,
/// Jacobian rank, work counts).
///
/// Attributes are in the units of their names (``_deg``, ``_mm_s2``, ``_days``).
/// Returned by :meth:`Case.solve`; a non-converged one is only ever seen as the
/// ``solution`` attribute of a :class:`smartdust.NotConverged` (or with ``check=False``).
#[pyclass(name = "Solution", module = "smartdust", frozen)]
pub struct PySolution {
    pub case: Case,
    pub opts: SolveOptions,
    pub sol: Solution,
}

/// Solves `case` (its settings overridden by the caller) without the GIL: a
/// [`PySolution`], or a [`PySteeredSolution`] for a steered sail.
pub fn solve(py: Python<'_>, case: Case, check: bool) -> PyResult<Py<PyAny>> {
    let opts = SolveOptions::from_settings(&case.solver);
    if case.model == ThrustKind::SteeredSail {
        let (case, opts, result) = detached(py, move |_| {
            let r = shoot::steered::solve_min_ac(
                &Scaled::from_case(&case),
                &opts,
                STEERED_ALPHA_SAMPLES,
            );
            (case, opts, r)
        })?;
        let sol = result.py_err(py)?;
        let status = sol.status.clone();
        let norm = sol.residual_norm;
        let obj = Py::new(py, PySteeredSolution { case, opts, sol })?.into_any();
        return checked(py, obj, &status, norm, check);
    }
    let (case, opts, result) = detached(py, move |_| {
        let r = shoot::solve_with(&case, &opts);
        (case, opts, r)
    })?;
    let sol = result.py_err(py)?;
    let status = sol.status.clone();
    let norm = sol.residual_norm;
    let obj = Py::new(py, PySolution { case, opts, sol })?.into_any();
    checked(py, obj, &status, norm, check)
}

/// `obj`, or (with `check`) a `NotConverged` carrying it when the solve did not converge:
/// the CLI's exit code 3 with the message it prints.
fn checked(
    py: Python<'_>,
    obj: Py<PyAny>,
    status: &Status,
    residual_norm: f64,
    check: bool,
) -> PyResult<Py<PyAny>> {
    match (status, check) {
        (Status::NotConverged(why), true) => Err(Failure::NotConverged {
            message: format!("solve did not converge: {why}"),
            reason: why.clone(),
            residual_norm,
        }
        .into_pyerr(py, Some(obj))),
        _ => Ok(obj),
    }
}

/// A report as the dict the CLI prints with `--json`.
pub fn report_dict<T: serde::Serialize>(py: Python<'_>, r: &T) -> PyResult<Py<PyAny>> {
    let v = smartdust::report::to_json(r)
        .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
    json_to_py(py, &v)
}

fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

#[pymethods]
impl PySolution {
    /// ``"converged"`` or ``"not converged: <why>"``.
    #[getter]
    fn status(&self) -> String {
        self.sol.status.label()
    }
    /// True when the shooting residual met the tolerance (1e-10).
    #[getter]
    fn converged(&self) -> bool {
        self.sol.status == Status::Converged
    }
    /// How the answer was obtained (formulation, start, fallbacks), for people.
    #[getter]
    fn method(&self) -> &str {
        &self.sol.method
    }
    /// ``min_on_time``, ``min_a_pmin``, ``max_a_pmin`` (``min_a_c`` cases are solved as
    /// their equivalent smart dust's ``min_a_pmin``).
    #[getter]
    fn problem(&self) -> &'static str {
        self.sol.problem.name()
    }
    /// ``paper`` or ``exact``.
    #[getter]
    fn dynamics(&self) -> &'static str {
        self.sol.dynamics.name()
    }
    /// ``adams`` or ``dop853``.
    #[getter]
    fn integrator(&self) -> &'static str {
        self.opts.integrator.name()
    }
    #[getter]
    fn rtol(&self) -> f64 {
        self.opts.ode.rtol
    }
    #[getter]
    fn atol(&self) -> f64 {
        self.opts.ode.atol
    }
    /// Residual norm below which a solve counts as converged.
    #[getter]
    fn tol_residual(&self) -> f64 {
        self.opts.tol_residual
    }
    /// ``n = a_pmax / a_pmin``.
    #[getter]
    fn n(&self) -> f64 {
        self.sol.n
    }
    /// ``a_pmin`` in mm/s² (the optimum for min/max a_pmin).
    #[getter]
    fn a_pmin_mm_s2(&self) -> f64 {
        self.sol.a_pmin_mm_s2
    }
    /// ``a_c`` in mm/s² of a sail case (from its equivalent smart dust), else None.
    #[getter]
    fn a_c_mm_s2(&self) -> Option<f64> {
        a_c_mm_s2(&self.case, &self.sol)
    }
    /// ``[a*/n, a*]`` in mm/s² (eq 23), when it was computed.
    #[getter]
    fn admissible_interval_mm_s2(&self) -> Option<[f64; 2]> {
        self.sol.admissible_mm_s2
    }
    /// ECS state at ν = 0: 0 (off) or 1 (on).
    #[getter]
    fn tau0(&self) -> u8 {
        self.sol.law.tau0
    }
    /// Switch angles ν in deg, increasing in (0, 360).
    #[getter]
    fn switches_deg(&self) -> Vec<f64> {
        deg(&self.sol.law.switches_rad)
    }
    /// ECS-on arcs ``[start, end)`` in deg.
    #[getter]
    fn on_arcs_deg(&self) -> Vec<[f64; 2]> {
        self.sol
            .law
            .law()
            .on_arcs()
            .iter()
            .map(|(a, b)| [a.to_degrees(), b.to_degrees()])
            .collect()
    }
    /// Fraction of the revolution (in ν) with the ECS on.
    #[getter]
    fn on_fraction(&self) -> f64 {
        self.sol.law.law().on_fraction()
    }
    /// Performance index: ``−a_pmin`` (mm/s²) or ``−∫τ dν`` (rad).
    #[getter(J)]
    fn j(&self) -> f64 {
        self.sol.j
    }
    /// Scaled shooting residual (eqs 14, 20).
    #[getter]
    fn residual(&self) -> Vec<f64> {
        self.sol.residual.clone()
    }
    #[getter]
    fn residual_norm(&self) -> f64 {
        self.sol.residual_norm
    }
    /// Terminal residuals of the law flown again: ``a_over_a0_minus_1``, ``e_minus_e0``,
    /// ``omega_minus_omega_sun_t_deg``.
    #[getter]
    fn terminal_residual(&self) -> BTreeMap<&'static str, f64> {
        let r = self.sol.flight.terminal_residual;
        BTreeMap::from([
            ("a_over_a0_minus_1", r[0]),
            ("e_minus_e0", r[1]),
            ("omega_minus_omega_sun_t_deg", r[2]),
        ])
    }
    /// ``max |ω − δ|`` over the revolution, deg.
    #[getter]
    fn max_abs_omega_minus_delta_deg(&self) -> f64 {
        self.sol.flight.max_abs_omega_minus_delta_deg
    }
    /// Flight time of one revolution, days.
    #[getter]
    fn t_f_days(&self) -> f64 {
        self.sol.flight.t_f_days
    }
    /// Initial costates ``[λ_a, λ_e, λ_ω, λ_t]`` at ν = 0, canonical units (a0 = μ = 1).
    #[getter]
    fn lambda0(&self) -> [f64; 4] {
        self.sol.lambda0
    }
    /// Numerical rank of the shooting Jacobian at the last iteration.
    #[getter]
    fn jacobian_rank(&self) -> usize {
        self.sol.jacobian_rank
    }
    #[getter]
    fn jacobian_size(&self) -> usize {
        self.sol.jacobian_size
    }
    #[getter]
    fn singular_values(&self) -> Vec<f64> {
        self.sol.singular_values.clone()
    }
    /// The dict ``smartdust solve --json`` prints for the same case and options (same
    /// keys, same numbers; only ``stats.wall_ms`` differs from run to run).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &SolveReport::new(&self.case, &self.opts, &self.sol))
    }
    /// Work counts: ``rhs_evals``, ``integrations``, ``iterations``,
    /// ``linear_newton_iterations``, ``accepted_steps``, ``rejected_steps``,
    /// ``events_located``, ``restarts``, ``wall_ms``.
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &SolveStatsReport::from(&self.sol.stats))
    }

    /// The solved law sampled at ``samples`` values of ν evenly spaced on [0°, 360°]
    /// (both ends included), from the state–costate system flown again with dense output.
    ///
    /// Returns a dict of 1-D float64 NumPy arrays, each of length ``samples``:
    ///
    /// - ``nu_deg``: true anomaly ν, deg;
    /// - ``t_days``: time since ν = 0, days (``δ / Ω⊕``);
    /// - ``a_km``, ``a_over_a0``: semimajor axis, km and over its initial value;
    /// - ``e``, ``e_over_e0``: eccentricity, and over its initial value;
    /// - ``omega_deg``: argument of perigee ω, deg;
    /// - ``delta_deg``: Sun direction δ = Ω⊕ t, deg;
    /// - ``omega_minus_delta_deg``: ω − δ, deg;
    /// - ``tau``: ECS state τ (0 off, 1 on);
    /// - ``S_W``: switching function (eq 19), dimensionless;
    /// - ``S_W_threshold``: τ = 1 where ``S_W`` exceeds it (below it for max a_pmin).
    #[pyo3(signature = (samples = 1441))]
    fn trajectory<'py>(&self, py: Python<'py>, samples: usize) -> PyResult<Bound<'py, PyDict>> {
        if samples < 2 {
            return Err(Failure::from(smartdust::error::CaseError::bounds(
                "samples",
                samples as f64,
                ">= 2",
            ))
            .into_pyerr(py, None));
        }
        let pts = detached(py, |_| shoot::sample(&self.case, &self.sol, samples))?.py_err(py)?;
        let col = |f: &dyn Fn(&shoot::Sample) -> f64| pts.iter().map(f).collect::<Vec<f64>>();
        let a0 = self.case.orbit.a0_km;
        let e0 = self.case.orbit.e0;
        let om_deg_day = self.case.constants.omega_sun_deg_day;
        let d = PyDict::new(py);
        let columns: [(&str, Vec<f64>); 12] = [
            ("nu_deg", col(&|p| p.nu_deg)),
            ("t_days", col(&|p| p.delta_deg / om_deg_day)),
            ("a_km", col(&|p| p.a_over_a0 * a0)),
            ("a_over_a0", col(&|p| p.a_over_a0)),
            ("e", col(&|p| p.e_over_e0 * e0)),
            ("e_over_e0", col(&|p| p.e_over_e0)),
            ("omega_deg", col(&|p| p.omega_deg)),
            ("delta_deg", col(&|p| p.delta_deg)),
            ("omega_minus_delta_deg", col(&|p| p.omega_minus_delta_deg)),
            ("tau", col(&|p| p.tau)),
            ("S_W", col(&|p| p.s_w)),
            ("S_W_threshold", col(&|p| p.threshold)),
        ];
        for (k, v) in columns {
            d.set_item(k, PyArray1::from_vec(py, v))?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Solution(case={:?}, problem={:?}, status={:?}, a_pmin_mm_s2={}, switches_deg={:?}, residual_norm={:e})",
            self.case.name,
            self.sol.problem.name(),
            self.sol.status.label(),
            self.sol.a_pmin_mm_s2,
            deg(&self.sol.law.switches_rad),
            self.sol.residual_norm
        )
    }
}

/// The attitude-steered ideal sail's least ``a_c`` (``min_a_c``) with its cone-angle law
/// ``α(ν)``: what :meth:`Case.solve` returns for a ``steered_sail`` case.
#[pyclass(name = "SteeredSolution", module = "smartdust", frozen)]
pub struct PySteeredSolution {
    pub case: Case,
    pub opts: SolveOptions,
    pub sol: SteeredSolution,
}

#[pymethods]
impl PySteeredSolution {
    /// ``"converged"`` or ``"not converged: <why>"``.
    #[getter]
    fn status(&self) -> String {
        self.sol.status.label()
    }
    #[getter]
    fn converged(&self) -> bool {
        self.sol.status == Status::Converged
    }
    #[getter]
    fn problem(&self) -> &'static str {
        self.case.problem.name()
    }
    #[getter]
    fn dynamics(&self) -> &'static str {
        self.sol.dynamics.name()
    }
    /// Least characteristic acceleration, mm/s².
    #[getter]
    fn a_c_mm_s2(&self) -> f64 {
        self.sol.a_c_mm_s2
    }
    /// The Sun-pointing sail's ``a*`` on the same orbit, mm/s².
    #[getter]
    fn a_c_sun_pointing_mm_s2(&self) -> f64 {
        self.sol.a_c_sun_pointing_mm_s2
    }
    #[getter]
    fn residual_norm(&self) -> f64 {
        self.sol.residual_norm
    }
    #[getter]
    fn max_abs_omega_minus_delta_deg(&self) -> f64 {
        self.sol.max_abs_omega_minus_delta_deg
    }
    #[getter]
    fn t_f_days(&self) -> f64 {
        self.sol.t_f_days
    }
    #[getter]
    fn lambda0(&self) -> [f64; 4] {
        self.sol.lambda0
    }
    #[getter]
    fn jacobian_rank(&self) -> usize {
        self.sol.jacobian_rank
    }
    /// The cone angle on 73 values of ν (every 5°): ``{"nu_deg": ..., "alpha_deg": ...}``,
    /// 1-D float64 arrays, deg.
    #[getter]
    fn alpha<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let s = &self.sol.samples;
        d.set_item(
            "nu_deg",
            PyArray1::from_vec(py, s.iter().map(|p| p.nu_deg).collect()),
        )?;
        d.set_item(
            "alpha_deg",
            PyArray1::from_vec(py, s.iter().map(|p| p.alpha_deg).collect()),
        )?;
        Ok(d)
    }
    /// The dict ``smartdust solve --json`` prints for the same case.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(
            py,
            &SteeredSolveReport::new(&self.case, &self.opts, &self.sol),
        )
    }
    fn __repr__(&self) -> String {
        format!(
            "SteeredSolution(case={:?}, status={:?}, a_c_mm_s2={}, residual_norm={:e})",
            self.case.name,
            self.sol.status.label(),
            self.sol.a_c_mm_s2,
            self.sol.residual_norm
        )
    }
}
