//! `solve --json` (and the solution part of other commands).

use serde::Serialize;

use super::{arcs_deg, TerminalResidual};
use crate::case::{Case, ThrustKind};
use crate::shoot::steered::SteeredSolution;
use crate::shoot::{JacobianKind, PmpCheck, Solution, SolveOptions, SolveStats};

/// Work counts of a shooting solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolveStatsReport {
    pub rhs_evals: usize,
    pub integrations: usize,
    pub iterations: u64,
    pub linear_newton_iterations: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub events_located: usize,
    pub restarts: usize,
    pub wall_ms: f64,
}

impl From<&SolveStats> for SolveStatsReport {
    fn from(s: &SolveStats) -> Self {
        Self {
            rhs_evals: s.rhs_evals,
            integrations: s.integrations,
            iterations: s.iterations,
            linear_newton_iterations: s.linear_newton_iterations,
            accepted_steps: s.accepted_steps,
            rejected_steps: s.rejected_steps,
            events_located: s.events_located,
            restarts: s.restarts,
            wall_ms: s.wall_ms,
        }
    }
}

/// A sail's equivalent smart dust (seed 002 Section 3.3) that was actually solved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EquivalentSpsd {
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub problem: &'static str,
}

/// `smartdust solve --json` for a switching (SPSD or Sun-pointing/panel sail) case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveReport {
    pub status: String,
    pub command: &'static str,
    pub method: String,
    /// How the shooting Jacobian of the answering formulation was obtained.
    pub jacobian: JacobianKind,
    pub case: String,
    pub thrust_model: &'static str,
    /// The case's problem (for a sail, its own, not the equivalent smart dust's).
    pub problem: &'static str,
    pub dynamics: &'static str,
    pub integrator: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub tol_residual: f64,
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub admissible_interval_mm_s2: Option<[f64; 2]>,
    /// Sails only: `a_c` from the equivalent smart dust's `a_pmin`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a_c_mm_s2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub equivalent_spsd: Option<EquivalentSpsd>,
    pub tau0: u8,
    pub switches_deg: Vec<f64>,
    pub on_arcs_deg: Vec<[f64; 2]>,
    pub on_fraction: f64,
    #[serde(rename = "J")]
    pub j: f64,
    pub residual: Vec<f64>,
    pub residual_norm: f64,
    pub terminal_residual: TerminalResidual,
    pub max_abs_omega_minus_delta_deg: f64,
    pub t_f_days: f64,
    pub lambda0: [f64; 4],
    pub jacobian_rank: usize,
    pub jacobian_size: usize,
    pub singular_values: Vec<f64>,
    pub pmp_check: PmpCheckReport,
    pub stats: SolveStatsReport,
}

/// The maximum-principle probe check run on every bang-bang answer (`shoot::PmpCheck`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PmpCheckReport {
    pub passed: bool,
    pub probes_per_segment: usize,
    /// Wrong-sign indicator values below this count as rounding next to a switch.
    pub sign_tol: f64,
    /// The worst wrong-sign probe, if any.
    pub worst_violation: Option<PmpViolation>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PmpViolation {
    pub nu_deg: f64,
    pub indicator: f64,
}

impl From<&PmpCheck> for PmpCheckReport {
    fn from(c: &PmpCheck) -> Self {
        PmpCheckReport {
            passed: c.passed(),
            probes_per_segment: c.probes_per_segment,
            sign_tol: c.sign_tol,
            worst_violation: c
                .worst_violation
                .map(|(nu_deg, indicator)| PmpViolation { nu_deg, indicator }),
        }
    }
}

/// `a_c` of a sail case from its equivalent smart dust's `a_pmin` (`None` for an SPSD).
pub fn a_c_mm_s2(case: &Case, sol: &Solution) -> Option<f64> {
    match case.model {
        ThrustKind::Spsd => None,
        m => Some(sol.a_pmin_mm_s2 / m.a_pmin_per_a_c()),
    }
}

impl SolveReport {
    pub fn new(case: &Case, opts: &SolveOptions, sol: &Solution) -> Self {
        let law = sol.law.law();
        let a_c = a_c_mm_s2(case, sol);
        Self {
            status: sol.status.label(),
            command: "solve",
            method: sol.method.clone(),
            jacobian: sol.jacobian,
            case: case.name.clone(),
            thrust_model: case.model.name(),
            problem: case.problem.name(),
            dynamics: sol.dynamics.name(),
            integrator: opts.integrator.name(),
            rtol: opts.ode.rtol,
            atol: opts.ode.atol,
            tol_residual: opts.tol_residual,
            n: sol.n,
            a_pmin_mm_s2: sol.a_pmin_mm_s2,
            admissible_interval_mm_s2: sol.admissible_mm_s2,
            a_c_mm_s2: a_c,
            equivalent_spsd: a_c.map(|_| EquivalentSpsd {
                n: sol.n,
                a_pmin_mm_s2: sol.a_pmin_mm_s2,
                problem: sol.problem.name(),
            }),
            tau0: law.tau0,
            switches_deg: law.switches_rad.iter().map(|s| s.to_degrees()).collect(),
            on_arcs_deg: arcs_deg(&law),
            on_fraction: law.on_fraction(),
            j: sol.j,
            residual: sol.residual.clone(),
            residual_norm: sol.residual_norm,
            terminal_residual: sol.flight.terminal_residual.into(),
            max_abs_omega_minus_delta_deg: sol.flight.max_abs_omega_minus_delta_deg,
            t_f_days: sol.flight.t_f_days,
            lambda0: sol.lambda0,
            jacobian_rank: sol.jacobian_rank,
            jacobian_size: sol.jacobian_size,
            singular_values: sol.singular_values.clone(),
            pmp_check: (&sol.pmp_check).into(),
            stats: (&sol.stats).into(),
        }
    }
}

/// Work counts of the steered-sail solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteeredStatsReport {
    pub rhs_evals: usize,
    pub integrations: usize,
    pub iterations: u64,
    pub linear_newton_iterations: usize,
    pub wall_ms: f64,
}

/// Samples of `α(ν)` in a steered-sail solve report (every 5° of ν, both ends).
pub const STEERED_ALPHA_SAMPLES: usize = 73;

/// `smartdust solve --json` for a `steered_sail` case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteeredSolveReport {
    pub status: String,
    pub command: &'static str,
    /// Formulation, start and Jacobian, for people.
    pub method: String,
    /// How the shooting Jacobian was obtained (`variational`: exact, with
    /// `dα/dy = −H_αα⁻¹ H_αy`; `forward` / `central`: finite differences).
    pub jacobian: JacobianKind,
    pub case: String,
    pub thrust_model: &'static str,
    pub problem: &'static str,
    pub dynamics: &'static str,
    pub integrator: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub tol_residual: f64,
    pub a_c_mm_s2: f64,
    pub a_c_sun_pointing_mm_s2: f64,
    pub a_c_ratio_to_sun_pointing: f64,
    /// `[ν, α]` pairs in degrees.
    pub alpha_deg: Vec<[f64; 2]>,
    pub residual: Vec<f64>,
    pub residual_norm: f64,
    pub max_abs_omega_minus_delta_deg: f64,
    pub t_f_days: f64,
    pub lambda0: [f64; 4],
    pub jacobian_rank: usize,
    pub singular_values: Vec<f64>,
    pub stats: SteeredStatsReport,
}

impl SteeredSolveReport {
    pub fn new(case: &Case, opts: &SolveOptions, s: &SteeredSolution) -> Self {
        Self {
            status: s.status.label(),
            command: "solve",
            method: s.method.clone(),
            jacobian: s.jacobian,
            case: case.name.clone(),
            thrust_model: case.model.name(),
            problem: case.problem.name(),
            dynamics: s.dynamics.name(),
            integrator: opts.integrator.name(),
            rtol: opts.ode.rtol,
            atol: opts.ode.atol,
            tol_residual: opts.tol_residual,
            a_c_mm_s2: s.a_c_mm_s2,
            a_c_sun_pointing_mm_s2: s.a_c_sun_pointing_mm_s2,
            a_c_ratio_to_sun_pointing: s.a_c_mm_s2 / s.a_c_sun_pointing_mm_s2,
            alpha_deg: s.samples.iter().map(|p| [p.nu_deg, p.alpha_deg]).collect(),
            residual: s.residual.clone(),
            residual_norm: s.residual_norm,
            max_abs_omega_minus_delta_deg: s.max_abs_omega_minus_delta_deg,
            t_f_days: s.t_f_days,
            lambda0: s.lambda0,
            jacobian_rank: s.jacobian_rank,
            singular_values: s.singular_values.clone(),
            stats: SteeredStatsReport {
                rhs_evals: s.stats.rhs_evals,
                integrations: s.stats.integrations,
                iterations: s.stats.iterations,
                linear_newton_iterations: s.stats.linear_newton_iterations,
                wall_ms: s.stats.wall_ms,
            },
        }
    }
}
