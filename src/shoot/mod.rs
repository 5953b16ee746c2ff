//! Indirect shooting: the only module that uses argmin.
//!
//! - [`problem`]: the abstraction. A [`ShootingProblem`] maps scaled unknowns to scaled
//!   residuals by one flight and may supply the exact Jacobian from the variational
//!   equations ([`variational`], with the saltation terms at the switches);
//!   [`solve_problem`] drives it by the minimum-norm Gauss–Newton method
//!   ([`newton::MinNormGaussNewton`]) and returns a [`Solved`]; [`continuation`] walks a
//!   family of problems (smoothing, parameter homotopy) warm-starting each from the last.
//! - [`spsd`]: the SPSD problems of seed 002 (eqs 13–26): `a*` and the interval
//!   `[a*/n, a*]` of eq (23), the costate shooting with the switching function as an
//!   integrator event, and the fallbacks ([`spsd::switch_time`], continuation from a
//!   larger `a_pmin`) that [`solve_with`] tries in order.
//! - [`linear`]: a cold start with no prescribed structure, from the dual of the
//!   linearised problem.
//! - [`steered`]: the attitude-steered sail's `min_a_c`.
//! - [`error`]: [`ShootError`] (a step could not be carried out) and [`NotConverged`].

pub mod continuation;
pub mod error;
pub mod linear;
pub mod newton;
pub mod problem;
pub mod spsd;
pub mod steered;
pub mod variational;

pub use error::{NotConverged, ShootError};
pub use problem::solve_problem;
pub use problem::{GaussNewton, JacobianKind, JacobianRank, ShootingProblem, Shot, Solved};
pub use spsd::{a_star, sample, solve_accounted, solve_with, switch_time, Admissible, Sample};

use crate::case::{Case, IntegratorKind, ProblemKind, SolverSettings};
use crate::error::{CaseError, Error};
use crate::model::Dynamics;
use crate::ode::{AnyStepper, Options, Stats};
use crate::propagate::{self, Flight, SwitchingLaw};

/// How a solve is carried out.
#[derive(Debug, Clone)]
pub struct SolveOptions {
    pub integrator: IntegratorKind,
    pub ode: Options,
    /// Converged when the scaled residual norm is at most this.
    pub tol_residual: f64,
    pub max_iterations: u64,
    /// Relative singular-value cut for the numerical rank.
    pub rank_rtol: f64,
    /// Grid points of the linearised cold start.
    pub n_grid: usize,
    /// Forward-difference step on the scaled unknowns.
    pub fd_step: f64,
    /// How the shooting Jacobian is obtained (exact by default; finite differences are
    /// the cross-check).
    pub jacobian: JacobianKind,
    /// How the steered sail's shooting Jacobian is obtained: forward differences by
    /// default, because its exact Jacobian (variational equations with `dα/dy` from a
    /// num-dual Hessian of `H`) costs more than the five extra flights (see the README
    /// "## Method").
    pub steered_jacobian: JacobianKind,
    /// How the switch-time fallback's Jacobian is obtained: forward differences by
    /// default. Its exact Jacobian (variational equations with the switch times as
    /// unknowns) takes half the RHS evaluations where both converge, but its
    /// continuation fails near `a*/n` at 1e-5 of the interval where the differences
    /// succeed (see the README "## Method").
    pub switch_time_jacobian: JacobianKind,
    /// Integration tolerance (`rtol = atol`) of the variational equations, at least the
    /// case's own. The Jacobian only steers the Gauss–Newton steps — every residual and
    /// the convergence test come from flights at the case's tolerance — and a relative
    /// error `ε` in it adds a term `ε·‖r‖` to the next residual: at `1e-9` Newton keeps
    /// its quadratic convergence to the residual tolerance.
    pub variational_tol: f64,
    /// Cap on the number of switches in one revolution (chattering guard).
    pub max_switches: usize,
    /// Start the shooting from these costates (continuation) instead of the cold start.
    pub warm_start: Option<WarmStart>,
    /// `a*` in L/T² if already known for this orbit (it does not depend on `n`).
    pub a_star_hint: Option<f64>,
    /// The linearised cold start's reference sensitivities, if already computed for this
    /// orbit, dynamics and integrator settings ([`spsd::cold_start_sensitivity`]). They
    /// depend on `a*` alone (not on `n`, `a_pmin` or the problem), so a sweep computes them
    /// once. A cold start uses them only when their `a_ref` is this solve's `a*` and their
    /// grid has `n_grid` points; otherwise it computes its own.
    pub sensitivity_hint: Option<std::sync::Arc<linear::Sensitivity>>,
}

/// Default [`SolveOptions::variational_tol`].
pub const VARIATIONAL_TOL: f64 = 1e-9;

/// Initial costates and `a_pmin` (L/T²) from a neighbouring solution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WarmStart {
    pub lambda0: [f64; 4],
    pub a_pmin: f64,
}

impl SolveOptions {
    pub fn from_settings(s: &SolverSettings) -> Self {
        Self {
            integrator: s.integrator,
            ode: propagate::ode_options(s),
            tol_residual: 1e-10,
            max_iterations: s.max_iterations,
            rank_rtol: 1e-7,
            n_grid: 721,
            fd_step: 1e-7,
            jacobian: JacobianKind::Variational,
            steered_jacobian: JacobianKind::Forward,
            switch_time_jacobian: JacobianKind::Forward,
            variational_tol: VARIATIONAL_TOL,
            max_switches: 40,
            warm_start: None,
            a_star_hint: None,
            sensitivity_hint: None,
        }
    }
    /// Checks every option, naming the field and its bound (the options are public, so a
    /// library caller can set any value).
    ///
    /// # Errors
    /// [`CaseError::OutOfBounds`] for the first option out of bounds.
    pub fn validate(&self) -> Result<(), CaseError> {
        let positive = |field: &str, v: f64, hi: f64| {
            if v.is_finite() && v > 0.0 && v < hi {
                Ok(())
            } else {
                Err(CaseError::bounds(field, v, format!("> 0 and < {hi}")))
            }
        };
        self.ode
            .validate()
            .map_err(|e| CaseError::invalid("solver options", e.to_string()))?;
        positive("tol_residual", self.tol_residual, 1.0)?;
        positive("rank_rtol", self.rank_rtol, 1.0)?;
        positive("fd_step", self.fd_step, 1.0)?;
        positive("variational_tol", self.variational_tol, 1e-3)?;
        if !(1..=100_000).contains(&self.max_iterations) {
            return Err(CaseError::bounds(
                "max_iterations",
                self.max_iterations as f64,
                "in [1, 100000]",
            ));
        }
        if !(3..=1_000_000).contains(&self.n_grid) {
            return Err(CaseError::bounds(
                "n_grid",
                self.n_grid as f64,
                "in [3, 1000000] (grid points of the linearised cold start)",
            ));
        }
        if !(1..=10_000).contains(&self.max_switches) {
            return Err(CaseError::bounds(
                "max_switches",
                self.max_switches as f64,
                "in [1, 10000]",
            ));
        }
        if let Some(a) = self.a_star_hint {
            positive("a_star_hint", a, f64::INFINITY)?;
        }
        if let Some(w) = &self.warm_start {
            if !w.lambda0.iter().all(|l| l.is_finite()) {
                return Err(CaseError::invalid("warm_start.lambda0", "must be finite"));
            }
            positive("warm_start.a_pmin", w.a_pmin, f64::INFINITY)?;
        }
        Ok(())
    }

    /// The Gauss–Newton settings of the costate shooting.
    fn gauss_newton(&self) -> GaussNewton {
        GaussNewton {
            tol: self.tol_residual,
            rank_rtol: self.rank_rtol,
            max_iterations: self.max_iterations,
            jacobian: self.jacobian,
            fd_step: self.fd_step,
        }
    }

    /// A stepper for the variational equations: the case's tolerances, loosened to
    /// [`SolveOptions::variational_tol`] if that is looser.
    fn variational_stepper(&self) -> Result<AnyStepper, Error> {
        let mut o = self.ode.clone();
        o.rtol = o.rtol.max(self.variational_tol);
        o.atol = o.atol.max(self.variational_tol);
        Ok(AnyStepper::new(
            self.integrator == IntegratorKind::Dop853,
            o,
        )?)
    }

    fn stepper(&self) -> Result<AnyStepper, Error> {
        Ok(AnyStepper::new(
            self.integrator == IntegratorKind::Dop853,
            self.ode.clone(),
        )?)
    }
}

/// Work counts of a solve.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct SolveStats {
    pub rhs_evals: usize,
    /// Trajectory integrations (each one revolution).
    pub integrations: usize,
    pub iterations: u64,
    pub linear_newton_iterations: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub events_located: usize,
    pub restarts: usize,
    /// Of `rhs_evals`, the evaluations of a variational (augmented) system: each also
    /// computes the Jacobian of the right-hand side and its product with the sensitivity
    /// matrix, so it costs more than a plain evaluation.
    pub variational_rhs_evals: usize,
    /// Shooting Jacobians evaluated (exact or by differences).
    pub jacobians: usize,
    pub wall_ms: f64,
}

impl SolveStats {
    /// Adds every count of another solve phase or attempt, its iterations and wall time
    /// included (work done by an attempt that failed is still work done).
    pub fn absorb(&mut self, o: &SolveStats) {
        self.rhs_evals += o.rhs_evals;
        self.integrations += o.integrations;
        self.iterations += o.iterations;
        self.linear_newton_iterations += o.linear_newton_iterations;
        self.accepted_steps += o.accepted_steps;
        self.rejected_steps += o.rejected_steps;
        self.events_located += o.events_located;
        self.restarts += o.restarts;
        self.variational_rhs_evals += o.variational_rhs_evals;
        self.jacobians += o.jacobians;
        self.wall_ms += o.wall_ms;
    }

    /// Adds the counts of one variational integration.
    pub fn add_variational(&mut self, s: Stats) {
        self.add(s);
        self.variational_rhs_evals += s.rhs_evals;
    }

    /// Adds the counts of one integration (a flight, a probe, a re-flight).
    pub fn add(&mut self, s: Stats) {
        self.rhs_evals += s.rhs_evals;
        self.accepted_steps += s.accepted_steps;
        self.rejected_steps += s.rejected_steps;
        self.events_located += s.events_located;
        self.restarts += s.restarts;
        self.integrations += 1;
    }
}

/// A solve that ended with an error, with every count of the work done before the error
/// (the attempts that ran, the flights that stopped with an integrator error included)
/// and the wall time up to it. [`solve_accounted`] returns it; it converts into the
/// plain [`Error`] (dropping the counts) for callers that only need the error.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{error}")]
pub struct Failed {
    pub error: Error,
    /// Boxed to keep the `Result` small.
    pub stats: Box<SolveStats>,
}

impl From<Failed> for Error {
    fn from(f: Failed) -> Self {
        f.error
    }
}

impl Failed {
    /// `error` with the work in `stats`, its wall time set to the time since `start`.
    pub(crate) fn after(error: Error, stats: &SolveStats, start: std::time::Instant) -> Self {
        let mut stats = Box::new(*stats);
        stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
        Self { error, stats }
    }
}

/// Outcome of a solve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Converged,
    NotConverged(String),
}

impl Status {
    pub fn label(&self) -> String {
        match self {
            Status::Converged => "converged".into(),
            Status::NotConverged(why) => format!("not converged: {why}"),
        }
    }
}

/// A solved (or failed) switching law with everything a user needs to trust it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Solution {
    pub status: Status,
    pub problem: ProblemKind,
    pub dynamics: Dynamics,
    pub n: f64,
    /// `a_pmin` in L/T² (the optimum for min/max a_pmin).
    pub a_pmin: f64,
    pub a_pmin_mm_s2: f64,
    /// Initial costates `[λ_a, λ_e, λ_ω, λ_t]` at `ν = 0` (canonical units).
    pub lambda0: [f64; 4],
    pub law: SwitchingLawOut,
    /// Performance index: `−a_pmin` (mm/s²) or `J_ac = −∫τ dν` (rad).
    pub j: f64,
    /// Scaled shooting residual (eq 14, eq 20).
    pub residual: Vec<f64>,
    pub residual_norm: f64,
    /// Numerical rank of the shooting Jacobian at the last iteration, and its size.
    pub jacobian_rank: usize,
    pub jacobian_size: usize,
    pub singular_values: Vec<f64>,
    /// The law flown again with the state equations alone.
    pub flight: Flight,
    /// The law checked against the maximum principle between its switches.
    pub pmp_check: PmpCheck,
    /// `[a*/n, a*]` in mm/s² (eq 23) when it was computed.
    pub admissible_mm_s2: Option<[f64; 2]>,
    /// `a*` in L/T² for this orbit.
    pub a_star: f64,
    /// How the solution was obtained (formulation, start, fallbacks used), for people.
    pub method: String,
    /// How the shooting Jacobian of the formulation that answered was obtained.
    pub jacobian: JacobianKind,
    /// The fallback of [`solve_with`] that answered, if the first attempt did not.
    pub fallback: Option<Fallback>,
    pub stats: SolveStats,
}

/// The maximum-principle check of a bang-bang law: flown with its switches prescribed,
/// the switch indicator (`S_W − 1` for min on-time, `±S_W` for min/max a_pmin) is probed
/// at `probes_per_segment` interior points of every segment; `τ = 1` must hold exactly
/// where it is positive.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PmpCheck {
    pub probes_per_segment: usize,
    /// Wrong-sign values below this are rounding next to a switch.
    pub sign_tol: f64,
    /// The worst wrong-sign probe `(ν in deg, indicator)`, if any.
    pub worst_violation: Option<(f64, f64)>,
}

impl PmpCheck {
    pub fn passed(&self) -> bool {
        self.worst_violation.is_none()
    }
}

/// The fallbacks of [`solve_with`] for a `min_on_time` solve whose first attempt failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Fallback {
    /// Continued from a slightly larger `a_pmin` ([`solve_with`]).
    FromAbove,
    /// Switch-time shooting near an end of the interval ([`switch_time`]).
    SwitchTime,
}

/// The switching law in the units users read.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SwitchingLawOut {
    pub tau0: u8,
    pub switches_rad: Vec<f64>,
}

impl Solution {
    /// Costates and `a_pmin` to warm-start a neighbouring solve.
    pub fn warm_start(&self) -> WarmStart {
        WarmStart {
            lambda0: self.lambda0,
            a_pmin: self.a_pmin,
        }
    }

    /// The solution if it converged, else [`NotConverged`] with its reason and residual.
    pub fn converged(self) -> Result<Self, NotConverged> {
        match &self.status {
            Status::Converged => Ok(self),
            Status::NotConverged(why) => Err(NotConverged {
                reason: why.clone(),
                residual_norm: self.residual_norm,
            }),
        }
    }
}

impl SwitchingLawOut {
    pub fn law(&self) -> SwitchingLaw {
        SwitchingLaw {
            tau0: self.tau0,
            switches_rad: self.switches_rad.clone(),
        }
    }
}

/// Solves the case's optimal-control problem.
pub fn solve(case: &Case) -> Result<Solution, Error> {
    solve_with(case, &SolveOptions::from_settings(&case.solver))
}
