//! The admissible region `S` of seed 002 (Section 2.3, Figs 5–6) and the on-time map inside
//! it: each point a solved two-point boundary-value problem, next to the analytic
//! approximations (39) and (41).
//!
//! `a*` does not depend on `n`, so it is computed once per orbit. Every point is an
//! independent solve, so sweeps run in parallel, shard and resume (see [`crate::sweep`]).
//! Boundary points are warm-started from one pilot solve at the case's `n`, raised to
//! [`PILOT_N_MIN`] = 1.2 when the case's `n` is below it: for `τ ≡ const` the costates
//! scale exactly as `1/n` (min a_pmin) or not at all (max a_pmin), which makes the pilot
//! an excellent start for every `n`. At `n = 1` τ has no effect and the min a_pmin solve
//! returns the `τ ≡ 0` law (its costates are not the `τ ≡ 1` ones that scale), hence the
//! floor.
//!
//! A point whose solve fails (an integrator failure, say) is kept as a row with the
//! error's text, its kind and the work done before it ([`RegionRow::error`]); the sweep
//! goes on. Sizes are bounded: at most [`MAX_POINTS`] values of `n` and a
//! [`MAX_MAP_POINTS`]² on-time map.
//!
//! The on-time map is swept by continuation: one chain per `n`, from the top of
//! `[a*/n, a*]` downward. Each cell is solved from the cold start, and, when that fails,
//! from the costates of the previous converged cell of its chain. Downward is the
//! well-posed direction: as `a_pmin` falls the off-gap at apogee between the two on-arcs
//! closes and vanishes, which shooting can follow, whereas going up a gap would have to be
//! born inside an arc, where the residual does not yet depend on it. Cold first because
//! the linearised cold start is already inside Newton's basin almost everywhere and costs
//! less than a warm start from a neighbour (see `benches/region.rs`). Each cell records
//! which start it converged from.

use crate::analytic;
use crate::case::{Case, ProblemKind};
use crate::error::{kind_of_exit_code, CaseError, Error};

/// The pilot solve's `n` is `max(case n, PILOT_N_MIN)` (see the module doc).
pub const PILOT_N_MIN: f64 = 1.2;
/// Most values of `n` in one region sweep (`--points`): a step of 1e-3 on `[1, 2]`.
pub const MAX_POINTS: usize = 1001;
/// Most grid points per axis of the on-time map (`--map-points`): 101² = 10 201 solves.
pub const MAX_MAP_POINTS: usize = 101;
use crate::propagate::Scaled;
use crate::shoot::{self, Failed, Fallback, Solution, SolveOptions, Status, WarmStart};

/// One `n` of the region boundary.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RegionRow {
    pub n: f64,
    /// Numeric `a_pmin^(min)(n)` (min a_pmin TPBVP), mm/s².
    pub a_pmin_min_mm_s2: f64,
    /// Numeric `a_pmin^(max)(n)` (max a_pmin TPBVP), mm/s².
    pub a_pmin_max_mm_s2: f64,
    /// Eq (41) with the exact `G`, mm/s².
    pub a_pmin_min_eq41_mm_s2: f64,
    /// Eq (39) with the exact `G`, mm/s².
    pub a_pmin_max_eq39_mm_s2: f64,
    pub min_converged: bool,
    pub max_converged: bool,
    pub min_residual_norm: f64,
    pub max_residual_norm: f64,
    /// On-fraction of the optimal law at each boundary (1 and 0 when τ ≡ 1 / τ ≡ 0).
    pub min_on_fraction: f64,
    pub max_on_fraction: f64,
    /// RHS evaluations of both solves, of one that failed with an error too.
    pub rhs_evals: usize,
    /// TPBVP solves attempted for this row.
    pub solves: usize,
    /// `integrator_failure`, `bad_input` or `unexpected` when a solve failed (empty otherwise).
    pub error_kind: Option<String>,
    /// The failed solve's message, prefixed by which (`min a_pmin: …`).
    pub error: Option<String>,
}

/// One cell of the on-time map inside `S`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OnTimeRow {
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    /// Position inside `[a*/n, a*]`, 0 at the lower end.
    pub fraction_of_interval: f64,
    pub converged: bool,
    pub on_fraction: f64,
    pub n_arcs: usize,
    /// Switch angles in deg, `;`-separated.
    pub switches_deg: String,
    /// `max_i |s_i + s_(k−1−i) − 360°|`: how far the law is from symmetric about apogee
    /// (the optimum is symmetric in this model; the solver does not assume it).
    pub asymmetry_deg: f64,
    pub residual_norm: f64,
    /// Initial costates `λ_a, λ_e, λ_ω, λ_t` at `ν = 0` (canonical units): the next
    /// cell's warm start, and a resumed sweep's.
    /// (Columns `lambda0_*_canonical`: canonical units, `a0 = μ = 1`.)
    #[serde(rename = "lambda0_a_canonical")]
    pub lambda0_a: f64,
    #[serde(rename = "lambda0_e_canonical")]
    pub lambda0_e: f64,
    #[serde(rename = "lambda0_omega_canonical")]
    pub lambda0_omega: f64,
    #[serde(rename = "lambda0_t_canonical")]
    pub lambda0_t: f64,
    /// How the reported solve was started: `cold`, `warm` (from the costates of the
    /// previous converged cell of its chain), or `warm_after_cold` / `cold_after_warm`
    /// (the first attempt failed and the second was used); `+from_above` or
    /// `+switch_time` when the solve's own fallback answered (see
    /// [`crate::shoot::solve_with`]).
    pub start: String,
    /// RHS evaluations of every attempt at this cell.
    pub rhs_evals: usize,
    /// TPBVP solves attempted for this cell (cold and warm starts).
    pub solves: usize,
    /// `integrator_failure`, `bad_input` or `unexpected` when every attempt failed.
    pub error_kind: Option<String>,
    /// The last failed attempt's message.
    pub error: Option<String>,
}

/// What a region sweep needs that does not change from point to point.
#[derive(Debug, Clone)]
pub struct RegionSetup {
    pub case: Case,
    pub opts: SolveOptions,
    /// `a*` in canonical units (L/T²).
    pub a_star: f64,
    /// Pilot min/max solutions at the case's `n` (warm starts).
    pub pilot_min: WarmStart,
    pub pilot_max: WarmStart,
    pub pilot_n: f64,
    /// Work of the two pilot solves and of the cold start's reference sensitivities
    /// (computed once for the sweep: [`SolveOptions::sensitivity_hint`]).
    pub pilot_rhs_evals: usize,
    pub pilot_solves: usize,
    /// Analytic eq (39) for this orbit, mm/s².
    pub eq39_mm_s2: f64,
    /// Solve every boundary point from the cold start instead of the pilot's costates.
    pub cold: bool,
    /// On-time map: try the continuation warm start before the cold start (default: the
    /// cold start first, the warm start when it fails).
    pub warm_first: bool,
}

fn with_problem(case: &Case, kind: ProblemKind, n: f64) -> Case {
    let mut c = case.clone();
    c.problem = kind;
    c.thrust.n = n;
    if kind != ProblemKind::MinOnTime {
        // The case's a_pmin is a guess for its own n, not for the others: start from
        // the solver's own a*/n or a*.
        c.thrust.a_pmin_mm_s2 = None;
    }
    c
}

fn require_converged(s: &Solution, what: &str) -> Result<(), Error> {
    match &s.status {
        Status::Converged => Ok(()),
        Status::NotConverged(why) => Err(Error::NotConverged(crate::shoot::NotConverged {
            reason: format!("pilot {what} solve: {why}"),
            residual_norm: s.residual_norm,
        })),
    }
}

impl RegionSetup {
    /// Solves the pilot problems at the case's `n` and evaluates eq (39).
    pub fn new(case: &Case) -> Result<Self, Error> {
        Self::with_options(case, SolveOptions::from_settings(&case.solver), true)
    }

    /// [`Self::new`] with the solve options given; with `share_sensitivity = false` every
    /// cold start computes its own reference sensitivities (as before they were shared:
    /// for comparison).
    pub fn with_options(
        case: &Case,
        opts: SolveOptions,
        share_sensitivity: bool,
    ) -> Result<Self, Error> {
        let n = case.thrust.n.max(PILOT_N_MIN);
        let pmin = shoot::solve_with(&with_problem(case, ProblemKind::MinAPmin, n), &opts)?;
        require_converged(&pmin, "min a_pmin")?;
        let mut o = opts.clone();
        o.a_star_hint = Some(pmin.a_star);
        // Every cold start of the sweep linearises about the same constant thrust a*:
        // its reference sensitivities are computed once here, not at every point.
        let mut sens_rhs_evals = 0;
        if share_sensitivity {
            let sens = shoot::spsd::cold_start_sensitivity(case, &o, pmin.a_star)?;
            sens_rhs_evals = sens.stats.rhs_evals;
            o.sensitivity_hint = Some(std::sync::Arc::new(sens));
        }
        let pmax = shoot::solve_with(&with_problem(case, ProblemKind::MaxAPmin, n), &o)?;
        require_converged(&pmax, "max a_pmin")?;
        let eq39 = analytic::a_pmin_max_eq39(
            case.orbit.a0_km,
            case.orbit.e0,
            case.constants.mu_km3_s2,
            case.constants.omega_sun_rad_s(),
        )
        .map_err(|e| Error::Other(e.to_string()))?;
        Ok(Self {
            case: case.clone(),
            a_star: pmin.a_star,
            pilot_min: pmin.warm_start(),
            pilot_max: pmax.warm_start(),
            pilot_n: n,
            pilot_rhs_evals: pmin.stats.rhs_evals + sens_rhs_evals + pmax.stats.rhs_evals,
            pilot_solves: 2,
            opts: o,
            eq39_mm_s2: eq39,
            cold: false,
            warm_first: false,
        })
    }

    fn units(&self) -> crate::case::Units {
        Scaled::from_case(&self.case).units
    }

    /// `[a*/n, a*]` in mm/s².
    pub fn interval_mm_s2(&self, n: f64) -> [f64; 2] {
        let u = self.units();
        [
            u.accel_to_mm_s2(self.a_star / n),
            u.accel_to_mm_s2(self.a_star),
        ]
    }

    /// Solves both boundary problems at `n`.
    pub fn boundary_row(&self, n: f64) -> Result<RegionRow, Error> {
        check_n(n)?;
        let mut o = self.opts.clone();
        o.a_star_hint = Some(self.a_star);
        let scale = self.pilot_n / n;
        o.warm_start = (!self.cold).then_some(WarmStart {
            lambda0: self.pilot_min.lambda0.map(|l| l * scale),
            a_pmin: self.a_star / n,
        });
        let smin = shoot::solve_accounted(&with_problem(&self.case, ProblemKind::MinAPmin, n), &o);
        o.warm_start = (!self.cold).then_some(self.pilot_max);
        let smax = shoot::solve_accounted(&with_problem(&self.case, ProblemKind::MaxAPmin, n), &o);
        let mut row = RegionRow::failed(n);
        row.a_pmin_min_eq41_mm_s2 = self.eq39_mm_s2 / n;
        row.a_pmin_max_eq39_mm_s2 = self.eq39_mm_s2;
        row.solves = 2;
        let mut errors = Vec::new();
        match &smin {
            Ok(s) => {
                row.a_pmin_min_mm_s2 = s.a_pmin_mm_s2;
                row.min_converged = s.status == Status::Converged;
                row.min_residual_norm = s.residual_norm;
                row.min_on_fraction = s.law.law().on_fraction();
                row.rhs_evals += s.stats.rhs_evals;
            }
            Err(f) => {
                row.rhs_evals += f.stats.rhs_evals;
                errors.push(("min a_pmin", &f.error));
            }
        }
        match &smax {
            Ok(s) => {
                row.a_pmin_max_mm_s2 = s.a_pmin_mm_s2;
                row.max_converged = s.status == Status::Converged;
                row.max_residual_norm = s.residual_norm;
                row.max_on_fraction = s.law.law().on_fraction();
                row.rhs_evals += s.stats.rhs_evals;
            }
            Err(f) => {
                row.rhs_evals += f.stats.rhs_evals;
                errors.push(("max a_pmin", &f.error));
            }
        }
        if let Some((_, first)) = errors.first() {
            row.error_kind = Some(kind_of_exit_code(first.exit_code()).to_string());
            row.error = Some(
                errors
                    .iter()
                    .map(|(which, e)| format!("{which}: {e}"))
                    .collect::<Vec<_>>()
                    .join("; "),
            );
        }
        Ok(row)
    }

    /// Solves min on-time at `n` and `a_pmin = a*/n + frac·(a* − a*/n)`. `previous` are
    /// the cells before this one in its continuation chain (same `n`, nearest last); the
    /// nearest converged one's costates are the warm start. By default the cold start is
    /// tried first and the warm start only when it fails; with
    /// [`RegionSetup::warm_first`] the other way round. When both fail, the attempt with
    /// the smaller residual is reported (not converged).
    pub fn on_time_cell(
        &self,
        n: f64,
        frac: f64,
        previous: &[&OnTimeRow],
    ) -> Result<OnTimeRow, Error> {
        let guess = previous
            .iter()
            .rev()
            .find(|p| p.converged && p.n == n && p.lambda0().iter().all(|l| l.is_finite()))
            .map(|p| p.lambda0());
        self.on_time_cell_from(n, frac, guess)
    }

    /// [`Self::on_time_cell`] with the warm start `guess` (initial costates, canonical
    /// units) given directly; cold start alone when `guess` is `None`.
    pub fn on_time_cell_from(
        &self,
        n: f64,
        frac: f64,
        guess: Option<[f64; 4]>,
    ) -> Result<OnTimeRow, Error> {
        check_n(n)?;
        let [lo, hi] = self.interval_mm_s2(n);
        let a = lo + frac * (hi - lo);
        let mut c = with_problem(&self.case, ProblemKind::MinOnTime, n);
        c.thrust.a_pmin_mm_s2 = Some(a);
        let base = {
            let mut o = self.opts.clone();
            o.a_star_hint = Some(self.a_star);
            o
        };
        let attempt = |warm: Option<[f64; 4]>| {
            let mut o = base.clone();
            o.warm_start = warm.map(|lambda0| WarmStart {
                lambda0,
                // Unused: min_on_time takes a_pmin from the case.
                a_pmin: self.units().accel_from_mm_s2(a),
            });
            shoot::solve_accounted(&c, &o)
        };
        let converged =
            |r: &Result<Solution, Failed>| matches!(r, Ok(s) if s.status == Status::Converged);
        // The work of a solve that failed with an error counts too.
        let evals = |r: &Result<Solution, Failed>| match r {
            Ok(s) => s.stats.rhs_evals,
            Err(f) => f.stats.rhs_evals,
        };
        let order: &[(Option<[f64; 4]>, &str)] = match (guess, self.warm_first) {
            (None, _) => &[(None, "cold")],
            (Some(g), false) => &[(None, "cold"), (Some(g), "warm_after_cold")],
            (Some(g), true) => &[(Some(g), "warm"), (None, "cold_after_warm")],
        };
        let mut rhs_evals = 0;
        let mut solves = 0;
        let mut best: Option<(Result<Solution, Failed>, &str)> = None;
        for &(warm, label) in order {
            let r = attempt(warm);
            solves += 1;
            rhs_evals += evals(&r);
            let done = converged(&r);
            let better = match (&best, &r) {
                (None, _) => true,
                (Some((Err(_), _)), Ok(_)) => true,
                (Some((Ok(b), _)), Ok(s)) => s.residual_norm < b.residual_norm,
                _ => false,
            };
            if done || better {
                best = Some((r, label));
            }
            if done {
                break;
            }
        }
        let (s, start) = match best {
            Some((Ok(s), label)) => {
                // Say also which fallback inside the solve answered, if one did.
                let how = match s.fallback {
                    Some(Fallback::SwitchTime) => "+switch_time",
                    Some(Fallback::FromAbove) => "+from_above",
                    None => "",
                };
                let label = format!("{label}{how}");
                (s, label)
            }
            Some((Err(e), _)) => {
                // Every attempt failed outright: keep the error, its kind and the work.
                let mut row = OnTimeRow::failed(n, frac);
                row.a_pmin_mm_s2 = a;
                row.rhs_evals = rhs_evals;
                row.solves = solves;
                row.error_kind = Some(kind_of_exit_code(e.error.exit_code()).to_string());
                row.error = Some(e.error.to_string());
                return Ok(row);
            }
            None => return Err(Error::Other("no on-time solve attempted".into())),
        };
        let law = s.law.law();
        let sw = &law.switches_rad;
        // Symmetry about apogee (ν = π), which the solver does not assume: a check.
        let asymmetry = (0..sw.len())
            .map(|i| (sw[i] + sw[sw.len() - 1 - i] - std::f64::consts::TAU).abs())
            .fold(0.0_f64, f64::max);
        Ok(OnTimeRow {
            n,
            a_pmin_mm_s2: a,
            fraction_of_interval: frac,
            converged: s.status == Status::Converged,
            on_fraction: law.on_fraction(),
            n_arcs: law.on_arcs().len(),
            switches_deg: sw
                .iter()
                .map(|x| format!("{:.9}", x.to_degrees()))
                .collect::<Vec<_>>()
                .join(";"),
            asymmetry_deg: asymmetry.to_degrees(),
            residual_norm: s.residual_norm,
            lambda0_a: s.lambda0[0],
            lambda0_e: s.lambda0[1],
            lambda0_omega: s.lambda0[2],
            lambda0_t: s.lambda0[3],
            start,
            rhs_evals,
            solves,
            error_kind: None,
            error: None,
        })
    }
}

fn check_n(n: f64) -> Result<(), CaseError> {
    if n.is_finite() && (1.0..=2.0).contains(&n) {
        Ok(())
    } else {
        Err(CaseError::bounds("n", n, "in [1, 2]"))
    }
}

/// `points` values of `n` evenly spaced on `[n_min, n_max]`, validated.
pub fn n_grid(n_min: f64, n_max: f64, points: usize) -> Result<Vec<f64>, CaseError> {
    check_n(n_min).map_err(|_| CaseError::bounds("--n-min", n_min, "in [1, 2]"))?;
    check_n(n_max).map_err(|_| CaseError::bounds("--n-max", n_max, "in [1, 2]"))?;
    if n_max < n_min {
        return Err(CaseError::bounds(
            "--n-max",
            n_max,
            format!(">= --n-min = {n_min}"),
        ));
    }
    if points > MAX_POINTS {
        return Err(CaseError::bounds(
            "--points",
            points as f64,
            format!("<= {MAX_POINTS}"),
        ));
    }
    if points == 0 || (points == 1 && n_max > n_min) {
        return Err(CaseError::bounds(
            "--points",
            points as f64,
            ">= 2 (or 1 with --n-min = --n-max)",
        ));
    }
    Ok((0..points)
        .map(|i| {
            if points == 1 {
                n_min
            } else {
                n_min + (n_max - n_min) * i as f64 / (points - 1) as f64
            }
        })
        .collect())
}

/// The on-time map grid: `points` chains of `points` cells (one chain per `n`, fractions
/// descending, for [`crate::sweep::run_chains`]), `(n, fraction)` cells with `n` on `[max(n_min, 1.05), n_max]`
/// (at `n = 1` the interval collapses) and fractions `0.025 … 0.975` of `[a*/n, a*]`.
pub fn on_time_grid(n_min: f64, n_max: f64, points: usize) -> Result<Vec<(f64, f64)>, CaseError> {
    if !(2..=MAX_MAP_POINTS).contains(&points) {
        return Err(CaseError::bounds(
            "--map-points",
            points as f64,
            format!("in [2, {MAX_MAP_POINTS}]"),
        ));
    }
    let ns = n_grid(n_min.max(1.05), n_max.max(1.05), points)?;
    let mut cells = Vec::with_capacity(points * points);
    for &n in &ns {
        for j in 0..points {
            cells.push((n, 0.975 - 0.95 * j as f64 / (points - 1) as f64));
        }
    }
    Ok(cells)
}

impl RegionRow {
    /// A row for an `n` with nothing solved yet (no values, no work, no error).
    pub fn failed(n: f64) -> Self {
        Self {
            n,
            a_pmin_min_mm_s2: f64::NAN,
            a_pmin_max_mm_s2: f64::NAN,
            a_pmin_min_eq41_mm_s2: f64::NAN,
            a_pmin_max_eq39_mm_s2: f64::NAN,
            min_converged: false,
            max_converged: false,
            min_residual_norm: f64::NAN,
            max_residual_norm: f64::NAN,
            min_on_fraction: f64::NAN,
            max_on_fraction: f64::NAN,
            rhs_evals: 0,
            solves: 0,
            error_kind: None,
            error: None,
        }
    }
}

impl RegionRow {
    /// A row for an `n` that could not be evaluated at all, keeping the error and its kind.
    pub fn from_error(n: f64, e: &Error) -> Self {
        Self {
            error_kind: Some(kind_of_exit_code(e.exit_code()).to_string()),
            error: Some(e.to_string()),
            ..Self::failed(n)
        }
    }

    /// Both boundary solves converged and none failed.
    pub fn converged(&self) -> bool {
        self.min_converged && self.max_converged && self.error.is_none()
    }
}

impl OnTimeRow {
    /// A cell that could not be evaluated at all, keeping the error and its kind.
    pub fn from_error(n: f64, frac: f64, e: &Error) -> Self {
        Self {
            error_kind: Some(kind_of_exit_code(e.exit_code()).to_string()),
            error: Some(e.to_string()),
            ..Self::failed(n, frac)
        }
    }

    /// A cell with nothing solved yet (no values, no work, no error).
    pub fn failed(n: f64, frac: f64) -> Self {
        Self {
            n,
            a_pmin_mm_s2: f64::NAN,
            fraction_of_interval: frac,
            converged: false,
            on_fraction: f64::NAN,
            n_arcs: 0,
            switches_deg: String::new(),
            asymmetry_deg: f64::NAN,
            residual_norm: f64::NAN,
            lambda0_a: f64::NAN,
            lambda0_e: f64::NAN,
            lambda0_omega: f64::NAN,
            lambda0_t: f64::NAN,
            start: String::new(),
            rhs_evals: 0,
            solves: 0,
            error_kind: None,
            error: None,
        }
    }

    /// The initial costates `[λ_a, λ_e, λ_ω, λ_t]`.
    pub fn lambda0(&self) -> [f64; 4] {
        [
            self.lambda0_a,
            self.lambda0_e,
            self.lambda0_omega,
            self.lambda0_t,
        ]
    }
}

mod parallel;
pub use parallel::{sweep, RegionSweep, SweepFailure, SweepPointFailure, SweepSpec, MAX_THREADS};
