//! The admissible region `S` of seed 002 (Section 2.3, Figs 5–6) and the on-time map inside
//! it: each point a solved two-point boundary-value problem, next to the analytic
//! approximations (39) and (41).
//!
//! `a*` does not depend on `n`, so it is computed once per orbit. Every point is an
//! independent solve, so sweeps run in parallel, shard and resume (see [`crate::sweep`]).
//! Boundary points are warm-started from one pilot solve at the case's `n`: for
//! `τ ≡ const` the costates scale exactly as `1/n` (min a_pmin) or not at all (max a_pmin),
//! which makes the pilot an excellent start for every `n`. On-time-map cells start cold:
//! each finds its own switching structure.

use crate::analytic;
use crate::case::{Case, ProblemKind};
use crate::error::{CaseError, Error};
use crate::propagate::Scaled;
use crate::shoot::{self, Solution, SolveOptions, Status, WarmStart};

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
    pub rhs_evals: usize,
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
    pub residual_norm: f64,
    pub rhs_evals: usize,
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
    /// Analytic eq (39) for this orbit, mm/s².
    pub eq39_mm_s2: f64,
    /// Solve every boundary point from the cold start instead of the pilot's costates.
    pub cold: bool,
}

fn with_problem(case: &Case, kind: ProblemKind, n: f64) -> Case {
    let mut c = case.clone();
    c.problem = kind;
    c.thrust.n = n;
    c
}

fn require_converged(s: &Solution, what: &str) -> Result<(), Error> {
    match &s.status {
        Status::Converged => Ok(()),
        Status::NotConverged(why) => Err(Error::Other(format!("pilot {what} solve: {why}"))),
    }
}

impl RegionSetup {
    /// Solves the pilot problems at the case's `n` and evaluates eq (39).
    pub fn new(case: &Case) -> Result<Self, Error> {
        let opts = SolveOptions::from_settings(&case.solver);
        let n = case.thrust.n.max(1.2);
        let pmin = shoot::solve_with(&with_problem(case, ProblemKind::MinAPmin, n), &opts)?;
        require_converged(&pmin, "min a_pmin")?;
        let mut o = opts.clone();
        o.a_star_hint = Some(pmin.a_star);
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
            opts,
            eq39_mm_s2: eq39,
            cold: false,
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
        let smin = shoot::solve_with(&with_problem(&self.case, ProblemKind::MinAPmin, n), &o)?;
        o.warm_start = (!self.cold).then_some(self.pilot_max);
        let smax = shoot::solve_with(&with_problem(&self.case, ProblemKind::MaxAPmin, n), &o)?;
        Ok(RegionRow {
            n,
            a_pmin_min_mm_s2: smin.a_pmin_mm_s2,
            a_pmin_max_mm_s2: smax.a_pmin_mm_s2,
            a_pmin_min_eq41_mm_s2: self.eq39_mm_s2 / n,
            a_pmin_max_eq39_mm_s2: self.eq39_mm_s2,
            min_converged: smin.status == Status::Converged,
            max_converged: smax.status == Status::Converged,
            min_residual_norm: smin.residual_norm,
            max_residual_norm: smax.residual_norm,
            min_on_fraction: smin.law.law().on_fraction(),
            max_on_fraction: smax.law.law().on_fraction(),
            rhs_evals: smin.stats.rhs_evals + smax.stats.rhs_evals,
        })
    }

    /// Solves min on-time at `n` and `a_pmin = a*/n + frac·(a* − a*/n)` from a cold start.
    pub fn on_time_cell(&self, n: f64, frac: f64) -> Result<OnTimeRow, Error> {
        check_n(n)?;
        let [lo, hi] = self.interval_mm_s2(n);
        let a = lo + frac * (hi - lo);
        let mut c = with_problem(&self.case, ProblemKind::MinOnTime, n);
        c.thrust.a_pmin_mm_s2 = Some(a);
        let mut o = self.opts.clone();
        o.a_star_hint = Some(self.a_star);
        let s = shoot::solve_with(&c, &o)?;
        let law = s.law.law();
        Ok(OnTimeRow {
            n,
            a_pmin_mm_s2: a,
            fraction_of_interval: frac,
            converged: s.status == Status::Converged,
            on_fraction: law.on_fraction(),
            n_arcs: law.on_arcs().len(),
            switches_deg: law
                .switches_rad
                .iter()
                .map(|x| format!("{:.9}", x.to_degrees()))
                .collect::<Vec<_>>()
                .join(";"),
            residual_norm: s.residual_norm,
            rhs_evals: s.stats.rhs_evals,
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

/// The on-time map grid: `(n, fraction)` cells with `n` on `[max(n_min, 1.05), n_max]`
/// (at `n = 1` the interval collapses) and fractions `0.025 … 0.975` of `[a*/n, a*]`.
pub fn on_time_grid(n_min: f64, n_max: f64, points: usize) -> Result<Vec<(f64, f64)>, CaseError> {
    if points < 2 {
        return Err(CaseError::bounds("--map-points", points as f64, ">= 2"));
    }
    let ns = n_grid(n_min.max(1.05), n_max.max(1.05), points)?;
    let mut cells = Vec::with_capacity(points * points);
    for &n in &ns {
        for j in 0..points {
            cells.push((n, 0.025 + 0.95 * j as f64 / (points - 1) as f64));
        }
    }
    Ok(cells)
}

impl RegionRow {
    /// A row for an `n` whose solves failed outright (integration error).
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
        }
    }
}

impl OnTimeRow {
    /// A cell whose solve failed outright (integration error).
    pub fn failed(n: f64, frac: f64) -> Self {
        Self {
            n,
            a_pmin_mm_s2: f64::NAN,
            fraction_of_interval: frac,
            converged: false,
            on_fraction: f64::NAN,
            n_arcs: 0,
            switches_deg: String::new(),
            residual_norm: f64::NAN,
            rhs_evals: 0,
        }
    }
}
