//! The inverse question: on which orbits can a given smart dust fly the mission?
//!
//! With the perigee radius fixed (seed 002 Section 3.3: `r_p = 11 R⊕`), the SPSD
//! `(n, a_pmin)` is admissible on the orbit with apogee `r_a` when
//! `a*(r_a)/n ≤ a_pmin ≤ a*(r_a)` (eq 23), where `a*(r_a)` is the optimum of the
//! max a_pmin TPBVP on that orbit. `a*` grows with `r_a`, so the admissible apogees form
//! an interval `[r_a,min, r_a,max]`: `a*(r_a,min) = a_pmin` and `a*(r_a,max) = n·a_pmin`.
//! Each end is found by bracketing on a scan and refining with the Illinois method
//! ([`crate::numerics::roots::illinois_from`]) on solved TPBVPs, accepted only when
//! `|a* − target| ≤ F_TOL_REL · target`, and reported with the scientific-phase time `Δt_sp` of eqs (43)–(45).

use crate::analytic;
use std::cell::Cell;

use crate::case::bounds::{ACCEL_MM_S2_MAX, RADIUS_RE_MAX};
use crate::case::{Case, Orbit, ProblemKind};
use crate::error::{kind_of_exit_code, CaseError, Error, Shown};
use crate::numerics::roots::{illinois_from, RootTolerance};
use crate::shoot::{self, SolveOptions, Status};

/// Beyond this apogee (lunar distance, ≈ 60.3 R⊕) lunisolar gravity is no longer
/// negligible against the smart dust's thrust and the model of seed 002 stops being
/// credible (the paper neglects it, Section 2).
pub const LUNAR_DISTANCE_RE: f64 = 60.3;

/// What the user asks.
#[derive(Debug, Clone)]
pub struct DesignQuery {
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub rp_re: f64,
    /// Searched apogee range, R⊕.
    pub ra_re_range: [f64; 2],
    /// Scientific phase starts at `r > r*`, R⊕.
    pub r_star_re: f64,
}

/// One end of the admissible apogee interval.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DesignEnd {
    /// Apogee radius in R⊕, or `None` when the end is not inside the searched range.
    pub ra_re: Option<f64>,
    /// Why there is no value, when there is none.
    pub reason: Option<String>,
    /// `a*` (mm/s²) at the end: equals `a_pmin` (lower end) or `n·a_pmin` (upper end).
    pub a_star_mm_s2: Option<f64>,
    /// `Δt_sp` at the end, days.
    pub delta_t_sp_days: Option<f64>,
    /// TPBVP solves used to locate it (the scan's included).
    pub solves: usize,
    /// `integrator_failure` or `not_converged` when the end is missing because a
    /// computation failed (not merely because it lies outside the range).
    pub error_kind: Option<&'static str>,
}

/// The answer.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Design {
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub rp_re: f64,
    pub ra_re_range: [f64; 2],
    pub r_star_re: f64,
    pub lower: DesignEnd,
    pub upper: DesignEnd,
    /// `(r_a, a*)` samples of the scan, R⊕ and mm/s².
    pub scan: Vec<[f64; 2]>,
    /// Every TPBVP solve attempted (scan and both refinements, failed ones included).
    pub solves: usize,
}

impl Design {
    /// The exit code the failure of an end calls for: 4 for an integrator failure, 3 for
    /// a refinement that did not converge, `None` when both ends are answered.
    pub fn failure_exit_code(&self) -> Option<u8> {
        let kinds = [self.lower.error_kind, self.upper.error_kind];
        if kinds.contains(&Some("integrator_failure")) {
            Some(4)
        } else if kinds.iter().any(Option::is_some) {
            Some(3)
        } else {
            None
        }
    }

    /// Why the first failed end failed (see [`Design::failure_exit_code`]).
    pub fn failure_reason(&self) -> Option<String> {
        [&self.lower, &self.upper]
            .iter()
            .find(|e| e.error_kind.is_some())
            .map(|e| e.reason.clone().unwrap_or_default())
    }
}

impl DesignQuery {
    /// A query searching `ra_re_range`, by default from `1.05 r_p` to lunar distance.
    /// Without a range, `r_p` must leave room for that default search (`--rp-re` named).
    pub fn new(
        n: f64,
        a_pmin_mm_s2: f64,
        rp_re: f64,
        ra_re_range: Option<[f64; 2]>,
        r_star_re: f64,
    ) -> Result<Self, CaseError> {
        let ra_re_range = match ra_re_range {
            Some(r) => r,
            None if rp_re.is_finite() && rp_re * 1.05 >= LUNAR_DISTANCE_RE => {
                return Err(CaseError::bounds(
                    "--rp-re",
                    rp_re,
                    format!(
                        "< {:.4} for the default search 1.05·r_p to lunar distance ({LUNAR_DISTANCE_RE} R⊕); give --ra-re-range LO,HI to search elsewhere",
                        LUNAR_DISTANCE_RE / 1.05
                    ),
                ))
            }
            None => [rp_re * 1.05, LUNAR_DISTANCE_RE],
        };
        Ok(Self {
            n,
            a_pmin_mm_s2,
            rp_re,
            ra_re_range,
            r_star_re,
        })
    }
}

/// The case that supplies constants, dynamics and tolerances when the user gives none:
/// the defaults of a case file (paper dynamics, rtol = atol = 1e-12, Adams).
pub fn default_base_case() -> Result<Case, CaseError> {
    Case::from_toml_str(
        "[orbit]\nrp_re = 11.0\nra_re = 23.0\n[thrust]\nmodel = \"spsd\"\nn = 1.8\n[problem]\nkind = \"max_a_pmin\"\n",
        "built-in defaults",
    )
}

/// Illinois stops when `|a*(r_a) − target| ≤ F_TOL_REL_EARLY · target`; the end is
/// accepted when `|a*(r_a) − target| ≤ F_TOL_REL · target` (a* is a TPBVP optimum,
/// computed to about 1e-11 – 1e-10 relative: the search may stop on a bracket narrower than
/// 1e-9 r_a with |f| at that noise level).
const F_TOL_REL_EARLY: f64 = 1e-12;
/// See [`F_TOL_REL_EARLY`].
pub const F_TOL_REL: f64 = 1e-9;
/// Illinois iterations per end.
pub const MAX_ILLINOIS_ITERATIONS: usize = 60;

/// Validates a query, naming the flag and the bound.
pub fn validate(q: &DesignQuery) -> Result<(), CaseError> {
    let fin = |f: &str, v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(CaseError::bounds(f, v, "a finite number"))
        }
    };
    fin("--n", q.n)?;
    if !(1.0..=2.0).contains(&q.n) {
        return Err(CaseError::bounds("--n", q.n, "in [1, 2]"));
    }
    fin("--a-pmin-mm-s2", q.a_pmin_mm_s2)?;
    if !(q.a_pmin_mm_s2 > 0.0 && q.a_pmin_mm_s2 <= ACCEL_MM_S2_MAX) {
        return Err(CaseError::bounds(
            "--a-pmin-mm-s2",
            q.a_pmin_mm_s2,
            format!("> 0 and <= {}", Shown(ACCEL_MM_S2_MAX)),
        ));
    }
    fin("--rp-re", q.rp_re)?;
    if q.rp_re <= 1.0 {
        return Err(CaseError::bounds(
            "--rp-re",
            q.rp_re,
            "> 1 (above the Earth's surface)",
        ));
    }
    let [lo, hi] = q.ra_re_range;
    if q.rp_re > RADIUS_RE_MAX {
        return Err(CaseError::bounds(
            "--rp-re",
            q.rp_re,
            format!("> 1 and <= {}", Shown(RADIUS_RE_MAX)),
        ));
    }
    fin("--ra-re-range", lo)?;
    fin("--ra-re-range", hi)?;
    if lo <= q.rp_re * 1.0001 {
        return Err(CaseError::bounds(
            "--ra-re-range (low end)",
            lo,
            format!("> --rp-re = {} (e0 must be > 0)", Shown(q.rp_re)),
        ));
    }
    if hi <= lo {
        return Err(CaseError::bounds(
            "--ra-re-range (high end)",
            hi,
            format!("> low end {}", Shown(lo)),
        ));
    }
    if hi > RADIUS_RE_MAX {
        return Err(CaseError::bounds(
            "--ra-re-range (high end)",
            hi,
            format!("<= {} R⊕", Shown(RADIUS_RE_MAX)),
        ));
    }
    fin("--r-star-re", q.r_star_re)?;
    if !(q.r_star_re > 0.0 && q.r_star_re <= RADIUS_RE_MAX) {
        return Err(CaseError::bounds(
            "--r-star-re",
            q.r_star_re,
            format!("> 0 and <= {}", Shown(RADIUS_RE_MAX)),
        ));
    }
    Ok(())
}

/// `a*` (mm/s²) on the orbit `r_p × r_a` from the max a_pmin TPBVP.
fn a_star_mm_s2(base: &Case, rp_re: f64, ra_re: f64, n: f64) -> Result<f64, Error> {
    let mut c = base.clone();
    let re = c.constants.r_earth_km;
    c.orbit = Orbit {
        a0_km: 0.5 * (rp_re + ra_re) * re,
        e0: (ra_re - rp_re) / (ra_re + rp_re),
    };
    c.problem = ProblemKind::MaxAPmin;
    c.thrust.n = n;
    let s = shoot::solve_with(&c, &SolveOptions::from_settings(&c.solver))?;
    match s.status {
        Status::Converged => Ok(s.a_pmin_mm_s2),
        Status::NotConverged(why) => Err(Error::NotConverged(crate::shoot::NotConverged {
            reason: format!("max a_pmin TPBVP at r_a = {ra_re} R⊕ did not converge: {why}"),
            residual_norm: s.residual_norm,
        })),
    }
}

/// Solves the design question. `base` supplies constants, dynamics and tolerances.
pub fn design(base: &Case, q: &DesignQuery) -> Result<Design, Error> {
    validate(q)?;
    let [lo, hi] = q.ra_re_range;
    // Every solve attempted, failed ones included.
    let solves = Cell::new(0_usize);
    let a_star_mm_s2 = |base: &Case, rp_re: f64, ra_re: f64, n: f64| {
        solves.set(solves.get() + 1);
        a_star_mm_s2(base, rp_re, ra_re, n)
    };
    let solves_now = || solves.get();
    let n_scan = 9;
    let mut scan = Vec::with_capacity(n_scan);
    // Where the scan had to stop: a TPBVP that did not converge (far out, typically).
    let mut stopped: Option<(String, u8)> = None;
    for i in 0..n_scan {
        // Geometric spacing: a* varies fastest near r_p.
        let ra = lo * (hi / lo).powf(i as f64 / (n_scan - 1) as f64);
        match a_star_mm_s2(base, q.rp_re, ra, q.n) {
            Ok(a) => scan.push([ra, a]),
            Err(e) => {
                stopped = Some((e.to_string(), e.exit_code()));
                break;
            }
        }
    }
    if scan.is_empty() {
        return Err(Error::Other(format!(
            "no apogee of the searched range could be solved: {}",
            stopped.map(|s| s.0).unwrap_or_default()
        )));
    }
    let scanned_to = scan.last().map_or(lo, |p| p[0]);
    // The scan's integrator failure is a failure; a TPBVP that stops converging far out
    // only ends the search (the model is not credible there anyway).
    let failure_kind = |code: u8| (code == 4).then_some(kind_of_exit_code(code));
    let null_end = |reason: String, solves: usize, error_kind: Option<&'static str>| DesignEnd {
        ra_re: None,
        reason: Some(reason),
        a_star_mm_s2: None,
        delta_t_sp_days: None,
        solves,
        error_kind,
    };
    let re = base.constants.r_earth_km;
    let mu = base.constants.mu_km3_s2;
    let dtsp =
        |ra: f64| analytic::delta_t_sp_days(q.rp_re * re, ra * re, q.r_star_re * re, mu).ok();
    let find = |target: f64, which: &str| -> Result<DesignEnd, Error> {
        let mut solves = scan.len();
        // First bracket where a* − target changes sign.
        let k = scan
            .windows(2)
            .position(|w| (w[0][1] - target) * (w[1][1] - target) <= 0.0);
        let Some(k) = k else {
            let mut kind = None;
            let reason = if scan[0][1] > target {
                format!(
                    "a* > {target:.6} mm/s² already at r_a = {lo} R⊕: the {which} end lies below the searched range"
                )
            } else if let Some((why, code)) = &stopped {
                kind = failure_kind(*code);
                let moon = if scanned_to >= LUNAR_DISTANCE_RE {
                    format!(" (past lunar distance, {LUNAR_DISTANCE_RE} R⊕, the model is not credible anyway)")
                } else {
                    String::new()
                };
                format!(
                    "a* < {target:.6} mm/s² up to r_a = {scanned_to:.3} R⊕, beyond which the search stopped{moon}: {why}"
                )
            } else if hi >= LUNAR_DISTANCE_RE {
                format!(
                    "a* < {target:.6} mm/s² up to r_a = {hi} R⊕, beyond lunar distance ({LUNAR_DISTANCE_RE} R⊕) where the model (no lunisolar gravity) is not credible"
                )
            } else {
                format!(
                    "a* < {target:.6} mm/s² up to r_a = {hi} R⊕: the {which} end lies above the searched range"
                )
            };
            return Ok(null_end(reason, solves, kind));
        };
        // Illinois on f(r_a) = a*(r_a) − target (crate::numerics), stopping early at
        // F_TOL_REL_EARLY and accepted at F_TOL_REL.
        let tol = RootTolerance::new(F_TOL_REL_EARLY * target, 1e-9, MAX_ILLINOIS_ITERATIONS)
            .map_err(|e| Error::Other(e.to_string()))?;
        let before = solves_now();
        let found = illinois_from(
            |x| match a_star_mm_s2(base, q.rp_re, x, q.n) {
                Ok(a) => Ok(a - target),
                Err(e) => Err((x, e)),
            },
            (scan[k][0], scan[k][1] - target),
            (scan[k + 1][0], scan[k + 1][1] - target),
            &tol,
        );
        solves += solves_now() - before;
        let root = match found {
            Ok(r) => r,
            Err((x, e)) => {
                let why = format!("refining the {which} end near r_a = {x:.3} R⊕: {e}");
                let kind = kind_of_exit_code(e.exit_code().max(3));
                return Ok(null_end(why, solves, Some(kind)));
            }
        };
        let (x1, f1) = (root.x, root.f);
        if f1.is_nan() || f1.abs() > F_TOL_REL * target {
            let why = format!(
                "the {which} end did not converge: |a* − {}| = {} mm/s² at r_a = {x1:.6} R⊕ after {} Illinois iterations ({:?}; tolerance {} mm/s²)",
                Shown(target),
                Shown(f1.abs()),
                root.iterations,
                root.status,
                Shown(F_TOL_REL * target)
            );
            return Ok(null_end(why, solves, Some("not_converged")));
        }
        let beyond_moon = x1 > LUNAR_DISTANCE_RE;
        Ok(DesignEnd {
            ra_re: if beyond_moon { None } else { Some(x1) },
            reason: beyond_moon.then(|| {
                format!(
                    "the root r_a = {x1:.3} R⊕ lies beyond lunar distance ({LUNAR_DISTANCE_RE} R⊕), where the model is not credible"
                )
            }),
            a_star_mm_s2: Some(f1 + target),
            delta_t_sp_days: dtsp(x1),
            solves,
            error_kind: None,
        })
    };
    let lower = find(q.a_pmin_mm_s2, "lower")?;
    let upper = find(q.n * q.a_pmin_mm_s2, "upper")?;
    Ok(Design {
        n: q.n,
        a_pmin_mm_s2: q.a_pmin_mm_s2,
        rp_re: q.rp_re,
        ra_re_range: q.ra_re_range,
        r_star_re: q.r_star_re,
        lower,
        upper,
        scan,
        solves: solves.get(),
    })
}
