//! Seed 000 §5's parametric runs: circular Sun-synchronous orbits flown for days with a
//! locally optimal law, over initial altitude × characteristic acceleration × LTAN × solar
//! activity, each point a `smartdust fly` of the base case with its orbit, sail and
//! atmosphere replaced (Figs 19–22: Δa and Δi after 10 days).
//!
//! A point's orbit: `a = R⊕ + h0`, `e = 0`, `ω = ν = 0`; the inclination that makes the
//! node follow the mean Sun under J2, `cos i = −2 Ω̇☉ a^{7/2} / (3 J2 R⊕² √μ)` with
//! `Ω̇☉ = 2π / 365.25636 d` (the sidereal year; with it ACS3's 715 km give 98.24897°, the
//! 98.2489° of 000 eq 32; the tropical year gives 98.24929°) and the case's μ, R⊕, J2 — the
//! flight itself has whatever gravity the base case says (000: central only, so the node
//! does not actually precess over the 10 days); the node
//! `Ω = α☉(epoch) + 15°/h · (LTAN − 12 h)`, α☉ the right ascension of the analytic (true)
//! Sun: 2022-07-01T12:00Z and LTAN 06:00 give 10.165°, where 000 eq 32 prints 10.5029°
//! (06:01.4 by this convention; 000 prints neither its epoch's hour nor its convention).
//! The characteristic acceleration changes `a_c` only; the plate's area-to-mass ratio is the
//! base case's (`sail.area_to_mass_m2_kg` if given, else derived from each `a_c` by the
//! build, as for a sail of another loading: 000 varies `a_c` that way). With
//! `drag = "nrlmsise00"` each solar activity sets the epoch and `f107`, `f107a`, `ap`.
//! Every point stops at `run.reentry_altitude_km` (100 km unless the base case sets one:
//! 000 §5.2 stops there).

pub mod report;

use serde::{Deserialize, Serialize};

use crate::astro::ephem::sun_eme2000_km;
use crate::astro::time::parse_epoch_utc;
use crate::error::{CaseError, Error};
use crate::fly::{fly, FlyCase};

/// 000's sidereal year (days): the node rate of a Sun-synchronous orbit.
pub const SIDEREAL_YEAR_DAYS: f64 = 365.25636;

/// 000 §5.2: a run stops below this altitude unless the base case sets another.
pub const DEFAULT_REENTRY_KM: f64 = 100.0;

/// One solar-activity level: the start epoch and the NRLMSISE-00 inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Activity {
    /// Column value (`min`, `max`, …).
    pub name: String,
    /// ISO-8601 UTC start epoch.
    pub epoch: String,
    /// F10.7 and its 81-day average (sfu), daily Ap.
    pub f107: f64,
    pub f107a: f64,
    pub ap: f64,
}

/// The grid of a parametric sweep: the points are the product, activity slowest, then
/// LTAN, then `a_c`, altitude fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub h0_km: Vec<f64>,
    pub a_c_mm_s2: Vec<f64>,
    pub ltan_h: Vec<f64>,
    pub activities: Vec<Activity>,
}

/// One point of the grid (indices into [`Grid`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Point {
    pub h: usize,
    pub a_c: usize,
    pub ltan: usize,
    pub activity: usize,
}

impl Grid {
    /// Checks the grid's values: altitudes in [100, 40000] km, `a_c` in (0, 10] mm/s²,
    /// LTAN in [0, 24) h, activities with a parseable epoch and F10.7, F10.7A in
    /// [0, 1000] sfu, Ap in [0, 400]; at most 100 000 points.
    ///
    /// # Errors
    /// [`CaseError`] naming the option and the bound.
    pub fn validate(&self) -> Result<(), CaseError> {
        let check = |field: &str, v: &[f64], lo: f64, hi: f64, bound: &str| {
            if v.is_empty() {
                return Err(CaseError::invalid(field, "needs at least one value"));
            }
            for &x in v {
                if !(x.is_finite() && x >= lo && x <= hi) {
                    return Err(CaseError::bounds(field, x, bound));
                }
            }
            Ok(())
        };
        check("--h-km", &self.h0_km, 100.0, 40_000.0, "in [100, 40000] km")?;
        check(
            "--a-c-mm-s2",
            &self.a_c_mm_s2,
            1e-9,
            10.0,
            "in (0, 10] mm/s²",
        )?;
        check("--ltan-h", &self.ltan_h, 0.0, 24.0 - 1e-9, "in [0, 24) h")?;
        if self.activities.is_empty() {
            return Err(CaseError::invalid("--activity", "needs at least one level"));
        }
        for a in &self.activities {
            parse_epoch_utc(&format!("--{}-epoch", a.name), &a.epoch)?;
            for (k, v, hi) in [
                ("f107", a.f107, 1000.0),
                ("f107a", a.f107a, 1000.0),
                ("ap", a.ap, 400.0),
            ] {
                if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                    return Err(CaseError::bounds(
                        format!("--{}-{k}", a.name),
                        v,
                        format!("in [0, {hi}]"),
                    ));
                }
            }
        }
        if self.len() > 100_000 {
            return Err(CaseError::bounds(
                "grid",
                self.len() as f64,
                "at most 100000 points",
            ));
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.h0_km.len() * self.a_c_mm_s2.len() * self.ltan_h.len() * self.activities.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points in sweep order.
    pub fn points(&self) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.len());
        for activity in 0..self.activities.len() {
            for ltan in 0..self.ltan_h.len() {
                for a_c in 0..self.a_c_mm_s2.len() {
                    for h in 0..self.h0_km.len() {
                        out.push(Point {
                            h,
                            a_c,
                            ltan,
                            activity,
                        });
                    }
                }
            }
        }
        out
    }
}

/// Parses `start:stop:step` (inclusive of `stop` within 1e-9 of a step) or a comma list.
///
/// # Errors
/// [`CaseError`] naming `field` for a malformed list, a non-positive step or more than
/// 10 000 values.
pub fn parse_values(field: &str, s: &str) -> Result<Vec<f64>, CaseError> {
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| CaseError::invalid(field, format!("{t:?} is not a number")))
    };
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [a, b, c] => {
            let (a, b, c) = (num(a)?, num(b)?, num(c)?);
            if c <= 0.0 || b < a {
                return Err(CaseError::invalid(
                    field,
                    format!("{s:?}: start:stop:step needs step > 0 and stop ≥ start"),
                ));
            }
            let n = ((b - a) / c + 1e-9).floor() as usize + 1;
            if n > 10_000 {
                return Err(CaseError::bounds(field, n as f64, "at most 10000 values"));
            }
            Ok((0..n).map(|k| a + c * k as f64).collect())
        }
        [_] => s.split(',').map(num).collect(),
        _ => Err(CaseError::invalid(
            field,
            format!("{s:?}: give start:stop:step or a comma list"),
        )),
    }
}

/// Sun-synchronous inclination (deg) of a circular orbit of radius `a_km`.
///
/// # Errors
/// [`CaseError`] naming `--h-km` where no inclination is Sun-synchronous (`|cos i| > 1`,
/// above ≈ 5970 km altitude).
pub fn sun_synchronous_inclination_deg(
    a_km: f64,
    mu: f64,
    r_earth: f64,
    j2: f64,
) -> Result<f64, CaseError> {
    let rate = std::f64::consts::TAU / (SIDEREAL_YEAR_DAYS * 86_400.0);
    let c = -2.0 * rate * a_km.powf(3.5) / (3.0 * j2 * r_earth * r_earth * mu.sqrt());
    if !(-1.0..=1.0).contains(&c) {
        return Err(CaseError::bounds(
            "--h-km",
            a_km - r_earth,
            "low enough for a Sun-synchronous circular orbit (cos i ≥ −1)",
        ));
    }
    Ok(c.acos().to_degrees())
}

/// Right ascension of the ascending node (deg, [0, 360)) for `ltan_h` at `epoch`.
///
/// # Errors
/// [`CaseError`] for a bad epoch.
pub fn raan_for_ltan_deg(epoch: &str, ltan_h: f64) -> Result<f64, CaseError> {
    let e = parse_epoch_utc("epoch", epoch)?;
    let s = sun_eme2000_km(e);
    let alpha = s.y.atan2(s.x).to_degrees();
    Ok((alpha + 15.0 * (ltan_h - 12.0)).rem_euclid(360.0))
}

/// One CSV row (units in the column names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub h0_km: f64,
    pub a_c_mm_s2: f64,
    pub ltan_h: f64,
    pub activity: String,
    pub epoch_utc: String,
    pub f107_sfu: f64,
    pub f107a_sfu: f64,
    pub ap: f64,
    pub i0_deg: f64,
    pub raan0_deg: f64,
    /// `ok`, or `failed` (integrator failure or bad point, see `error`).
    pub status: String,
    pub terminal_reason: String,
    pub days_flown: f64,
    pub delta_a_km: f64,
    pub delta_e: f64,
    pub delta_i_deg: f64,
    pub rhs_evals: u64,
    pub steps: u64,
    pub wall_ms: f64,
    pub law_calls: u64,
    pub law_srp: u64,
    pub law_aero: u64,
    pub law_full: u64,
    pub law_point_fallbacks: u64,
    pub law_no_gain: u64,
    pub error: String,
}

impl Row {
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
    /// Flown the whole duration (not re-entered).
    pub fn completed(&self) -> bool {
        self.ok() && self.terminal_reason == "duration"
    }
}

/// The base case and what every point shares.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The base case as a TOML table (each point edits a copy).
    pub base: toml::Table,
    /// The base case, validated (its constants and drag model).
    pub case: FlyCase,
    pub grid: Grid,
    pub days: f64,
}

impl Sweep {
    /// Reads the base case text and checks the grid; `days` as `fly --days`.
    ///
    /// # Errors
    /// [`CaseError`] for a bad case (naming its field), grid or duration; a base case
    /// without `attitude = "locally_optimal"` or without an ideal flat sail.
    pub fn new(text: &str, label: &str, grid: Grid, days: Option<f64>) -> Result<Self, CaseError> {
        let case = FlyCase::from_toml_str(text, label)?;
        if case.control.name() != "locally_optimal" {
            return Err(CaseError::invalid(
                "control.attitude",
                "the parametric sweep flies a locally optimal law: needs attitude = \"locally_optimal\"",
            ));
        }
        if !matches!(case.sail, crate::fly::case::SailModel::IdealFlat { .. }) {
            return Err(CaseError::invalid(
                "sail.model",
                "needs model = \"ideal_flat\" (a_c is swept)",
            ));
        }
        let base: toml::Table = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: label.to_string(),
            what: e.to_string().lines().next().unwrap_or("").to_string(),
        })?;
        grid.validate()?;
        let days = days.unwrap_or(case.run.days);
        if !(days.is_finite() && days > 0.0 && days <= 366.0) {
            return Err(CaseError::bounds("--days", days, "in (0, 366]"));
        }
        for &h in &grid.h0_km {
            let a = case.constants.r_earth_km + h;
            sun_synchronous_inclination_deg(
                a,
                case.constants.mu_km3_s2,
                case.constants.r_earth_km,
                case.constants.j2,
            )?;
        }
        Ok(Sweep {
            base,
            case,
            grid,
            days,
        })
    }

    /// The case of one point, as TOML text.
    ///
    /// # Errors
    /// [`CaseError`] when the point's orbit has no Sun-synchronous inclination.
    pub fn point_case(&self, p: &Point) -> Result<(String, f64, f64), CaseError> {
        use toml::Value;
        let g = &self.grid;
        let k = &self.case.constants;
        let act = &g.activities[p.activity];
        let a_km = k.r_earth_km + g.h0_km[p.h];
        let i_deg = sun_synchronous_inclination_deg(a_km, k.mu_km3_s2, k.r_earth_km, k.j2)?;
        let raan = raan_for_ltan_deg(&act.epoch, g.ltan_h[p.ltan])?;
        let mut t = self.base.clone();
        t.insert("epoch".into(), Value::String(act.epoch.clone()));
        let sub = |t: &toml::Table, name: &str| -> toml::Table {
            t.get(name)
                .and_then(Value::as_table)
                .cloned()
                .unwrap_or_default()
        };
        let mut orbit = toml::Table::new();
        orbit.insert("frame".into(), Value::String("eme2000".into()));
        for (key, v) in [
            ("a_km", a_km),
            ("e", 0.0),
            ("i_deg", i_deg),
            ("raan_deg", raan),
            ("argp_deg", 0.0),
            ("nu_deg", 0.0),
        ] {
            orbit.insert(key.into(), Value::Float(v));
        }
        t.insert("orbit".into(), Value::Table(orbit));
        let mut sail = sub(&t, "sail");
        sail.insert("a_c_mm_s2".into(), Value::Float(g.a_c_mm_s2[p.a_c]));
        t.insert("sail".into(), Value::Table(sail));
        let mut forces = sub(&t, "forces");
        if forces.get("drag").and_then(Value::as_str) == Some("nrlmsise00") {
            forces.insert("f107".into(), Value::Float(act.f107));
            forces.insert("f107a".into(), Value::Float(act.f107a));
            forces.insert("ap".into(), Value::Float(act.ap));
        }
        t.insert("forces".into(), Value::Table(forces));
        let mut run = sub(&t, "run");
        run.insert("days".into(), Value::Float(self.days));
        run.entry("reentry_altitude_km")
            .or_insert(Value::Float(DEFAULT_REENTRY_KM));
        t.insert("run".into(), Value::Table(run));
        let text = toml::to_string(&t).map_err(|e| CaseError::invalid("case", e.to_string()))?;
        Ok((text, i_deg, raan))
    }

    /// Flies one point. Never fails: a bad point or an integrator failure is a row with
    /// `status = "failed"` and the message.
    pub fn evaluate(&self, p: &Point) -> Row {
        let g = &self.grid;
        let act = &g.activities[p.activity];
        let mut row = Row {
            h0_km: g.h0_km[p.h],
            a_c_mm_s2: g.a_c_mm_s2[p.a_c],
            ltan_h: g.ltan_h[p.ltan],
            activity: act.name.clone(),
            epoch_utc: act.epoch.clone(),
            f107_sfu: act.f107,
            f107a_sfu: act.f107a,
            ap: act.ap,
            i0_deg: f64::NAN,
            raan0_deg: f64::NAN,
            status: "failed".into(),
            terminal_reason: String::new(),
            days_flown: 0.0,
            delta_a_km: f64::NAN,
            delta_e: f64::NAN,
            delta_i_deg: f64::NAN,
            rhs_evals: 0,
            steps: 0,
            wall_ms: 0.0,
            law_calls: 0,
            law_srp: 0,
            law_aero: 0,
            law_full: 0,
            law_point_fallbacks: 0,
            law_no_gain: 0,
            error: String::new(),
        };
        let flown = self.point_case(p).and_then(|(text, i, raan)| {
            row.i0_deg = i;
            row.raan0_deg = raan;
            FlyCase::from_toml_str(&text, "sweep point")
        });
        let result = match flown {
            Ok(case) => fly(&case, None, &mut |_| true),
            Err(e) => Err(Error::from(e)),
        };
        match result {
            Ok(f) => {
                let law = |k: &str| f.law_counts.iter().find(|c| c.0 == k).map_or(0, |c| c.1);
                row.status = "ok".into();
                row.terminal_reason = f.result.reason.name().into();
                row.days_flown = f.result.last.t_s / 86_400.0;
                row.delta_a_km = f.last.a_km - f.initial.a_km;
                row.delta_e = f.last.e - f.initial.e;
                row.delta_i_deg = (f.last.i_rad - f.initial.i_rad).to_degrees();
                row.rhs_evals = f.result.stats.rhs_evals as u64;
                row.steps = f.result.steps as u64;
                row.wall_ms = f.result.wall_ms;
                row.law_calls = law("calls");
                row.law_srp = law("srp");
                row.law_aero = law("aero");
                row.law_full = law("full");
                row.law_point_fallbacks = law("point_fallbacks");
                row.law_no_gain = law("no_gain");
            }
            Err(e) => row.error = e.to_string(),
        }
        row
    }

    /// What defines the sweep for the journal: base case, grid and duration.
    pub fn description(&self) -> String {
        format!(
            "parametric sweep v1; days {}; grid {:?}; base {}",
            self.days,
            self.grid,
            toml::to_string(&self.base).unwrap_or_default()
        )
    }
}
