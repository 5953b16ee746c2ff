//! `propagate --json`: one revolution of a given switching law.

use serde::Serialize;

use super::{arcs_deg, TerminalResidual};
use crate::case::{Case, IntegratorKind};
use crate::propagate::{Flight, SwitchingLaw};

/// Final state of the flight in users' units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinalState {
    pub a_km: f64,
    pub e: f64,
    pub omega_deg: f64,
    pub t_days: f64,
}

/// Work counts of one flight (no optimisation: `iterations` is 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightStatsReport {
    pub rhs_evals: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub events_located: usize,
    pub restarts: usize,
    pub max_order_used: usize,
    pub iterations: u64,
    pub wall_ms: f64,
}

/// `smartdust propagate --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PropagateReport {
    pub status: &'static str,
    pub command: &'static str,
    pub case: String,
    pub dynamics: &'static str,
    pub integrator: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub tau0: u8,
    pub switches_deg: Vec<f64>,
    pub on_arcs_deg: Vec<[f64; 2]>,
    pub on_fraction: f64,
    pub terminal_residual: TerminalResidual,
    pub residual_norm: f64,
    pub max_abs_omega_minus_delta_deg: f64,
    pub max_abs_omega_minus_delta_at_nu_deg: f64,
    pub t_f_days: f64,
    pub final_state: FinalState,
    pub stats: FlightStatsReport,
}

impl PropagateReport {
    pub fn new(
        case: &Case,
        kind: IntegratorKind,
        a_pmin_mm_s2: f64,
        law: &SwitchingLaw,
        f: &Flight,
        wall_ms: f64,
    ) -> Self {
        Self {
            status: "propagated",
            command: "propagate",
            case: case.name.clone(),
            dynamics: case.dynamics.name(),
            integrator: kind.name(),
            rtol: case.solver.rtol,
            atol: case.solver.atol,
            n: case.thrust.n,
            a_pmin_mm_s2,
            tau0: law.tau0,
            switches_deg: law.switches_rad.iter().map(|s| s.to_degrees()).collect(),
            on_arcs_deg: arcs_deg(law),
            on_fraction: law.on_fraction(),
            terminal_residual: f.terminal_residual.into(),
            residual_norm: f.residual_norm,
            max_abs_omega_minus_delta_deg: f.max_abs_omega_minus_delta_deg,
            max_abs_omega_minus_delta_at_nu_deg: f.max_at_nu_deg,
            t_f_days: f.t_f_days,
            final_state: FinalState {
                a_km: f.x_f[0] * case.orbit.a0_km,
                e: f.x_f[1],
                omega_deg: f.x_f[2].to_degrees(),
                t_days: f.t_f_days,
            },
            stats: FlightStatsReport {
                rhs_evals: f.stats.rhs_evals,
                accepted_steps: f.stats.accepted_steps,
                rejected_steps: f.stats.rejected_steps,
                events_located: f.stats.events_located,
                restarts: f.stats.restarts,
                max_order_used: f.stats.max_order_used,
                iterations: 0,
                wall_ms,
            },
        }
    }
}
