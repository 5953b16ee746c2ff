//! Case files: a TOML description of one smart dust on one design orbit, loaded and
//! validated into a [`Case`]. Every number's unit is in its key name.
//!
//! ```toml
//! name = "SPSD1"
//! [orbit]            # exactly one pair: rp_re+ra_re, a0_re+e0, or a0_km+e0
//! rp_re = 11.0
//! ra_re = 23.0
//! [thrust]
//! model = "spsd"
//! n = 1.8
//! a_pmin_mm_s2 = 0.0794
//! [problem]
//! kind = "min_on_time"   # min_a_pmin | max_a_pmin | min_on_time
//! [model]
//! dynamics = "paper"     # paper | exact
//! [constants]            # optional overrides
//! r_earth_km = 6378.137
//! [solver]               # optional
//! rtol = 1e-12
//! atol = 1e-12
//! integrator = "adams"   # adams | dop853
//! max_iterations = 40    # Gauss–Newton iterations per shooting solve, in [1, 1000]
//! ```
//!
//! Unknown keys are errors; every validation error names the field and the bound.

use std::path::Path;

use serde::Deserialize;

use crate::constants;
use crate::error::{CaseError, Shown};
use crate::model::Dynamics;
pub use crate::ocp::ProblemKind;
pub use crate::units::Units;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: Option<String>,
    description: Option<String>,
    orbit: RawOrbit,
    thrust: RawThrust,
    problem: Option<RawProblem>,
    model: Option<RawModel>,
    constants: Option<RawConstants>,
    solver: Option<RawSolver>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOrbit {
    rp_re: Option<f64>,
    ra_re: Option<f64>,
    a0_re: Option<f64>,
    a0_km: Option<f64>,
    e0: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawThrust {
    model: String,
    n: Option<f64>,
    a_pmin_mm_s2: Option<f64>,
    a_c_mm_s2: Option<f64>,
    panel_fraction: Option<f64>,
    rho_sail: Option<f64>,
    rho_panel_on: Option<f64>,
    rho_panel_off: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProblem {
    kind: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    dynamics: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstants {
    r_earth_km: Option<f64>,
    mu_km3_s2: Option<f64>,
    omega_sun_deg_day: Option<f64>,
    day_s: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    rtol: Option<f64>,
    atol: Option<f64>,
    integrator: Option<String>,
    max_iterations: Option<i64>,
}

/// How a case names its problem (`[problem] kind`).
fn parse_problem(s: &str) -> Result<ProblemKind, CaseError> {
    match s {
        "min_a_pmin" => Ok(ProblemKind::MinAPmin),
        "max_a_pmin" => Ok(ProblemKind::MaxAPmin),
        "min_on_time" => Ok(ProblemKind::MinOnTime),
        "min_a_c" => Ok(ProblemKind::MinAC),
        other => Err(CaseError::invalid(
            "problem.kind",
            format!(
                "unknown value {other:?}: must be one of min_a_pmin, max_a_pmin, min_on_time, min_a_c"
            ),
        )),
    }
}

/// Which integrator flies the trajectories.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Our variable-order Adams–Bashforth–Moulton (default).
    Adams,
    /// ode_solvers' DOP853, as a cross-check.
    Dop853,
}

impl IntegratorKind {
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Adams => "adams",
            IntegratorKind::Dop853 => "dop853",
        }
    }
    /// Parses `adams` or `dop853`; `field` names where the value came from.
    pub fn parse(s: &str, field: &str) -> Result<Self, CaseError> {
        match s {
            "adams" => Ok(IntegratorKind::Adams),
            "dop853" => Ok(IntegratorKind::Dop853),
            other => Err(CaseError::invalid(
                field,
                format!("unknown value {other:?}: must be adams or dop853"),
            )),
        }
    }
}

/// Physical constants of a case.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Constants {
    pub r_earth_km: f64,
    pub mu_km3_s2: f64,
    pub omega_sun_deg_day: f64,
    pub day_s: f64,
}

impl Default for Constants {
    fn default() -> Self {
        Self {
            r_earth_km: constants::R_EARTH_KM,
            mu_km3_s2: constants::MU_EARTH_KM3_S2,
            omega_sun_deg_day: constants::OMEGA_SUN_DEG_DAY,
            day_s: constants::DAY_S,
        }
    }
}

impl Constants {
    /// Ω⊕ in rad/s.
    pub fn omega_sun_rad_s(&self) -> f64 {
        self.omega_sun_deg_day.to_radians() / self.day_s
    }
}

/// The design orbit, eq (12): semimajor axis and eccentricity.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Orbit {
    pub a0_km: f64,
    pub e0: f64,
}

/// Which thrust model a case flies ([`crate::thrust`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrustKind {
    /// Electrochromic Sun-pointing smart dust (seed 002).
    Spsd,
    /// Ideal Sun-pointing sail: the SPSD with `n = 1`.
    SunPointingSail,
    /// Sun-pointing sail with electrochromic panels (Fig. 14): the SPSD with `n` from optics.
    PanelSail(crate::thrust::PanelSail),
    /// Attitude-steered ideal sail, continuous cone angle.
    SteeredSail,
}

impl ThrustKind {
    pub fn name(&self) -> &'static str {
        match self {
            ThrustKind::Spsd => "spsd",
            ThrustKind::SunPointingSail => "sun_pointing_sail",
            ThrustKind::PanelSail(_) => "panel_sail",
            ThrustKind::SteeredSail => "steered_sail",
        }
    }
    /// The thrust model behind this kind with characteristic acceleration `a_c` (for
    /// `spsd`, `a_c` is `a_pmin` and `n` must be given).
    pub fn model(&self, a_c: f64, n: f64) -> Box<dyn crate::thrust::ThrustModel> {
        use crate::thrust::{Spsd, SteeredSail, SunPointingSail};
        match self {
            ThrustKind::Spsd => Box::new(Spsd { n, a_pmin: a_c }),
            ThrustKind::SunPointingSail => Box::new(SunPointingSail { a_c }),
            ThrustKind::PanelSail(p) => Box::new(crate::thrust::PanelSail { a_c, ..*p }),
            ThrustKind::SteeredSail => Box::new(SteeredSail { a_c }),
        }
    }

    /// `a_pmin / a_c` of the equivalent smart dust (1 for the ideal sails), from the
    /// model's [`crate::thrust::ThrustModel::bang_bang`].
    pub fn a_pmin_per_a_c(&self) -> f64 {
        self.model(1.0, 1.0).bang_bang().a_pmin
    }
}

/// A sail's equivalent smart dust (seed 002, Section 3.3), through its thrust model's
/// [`crate::thrust::ThrustModel::bang_bang`]; `a_c` in mm/s² (absent for `min_a_c`).
fn equivalent_spsd(kind: &ThrustKind, a_c: Option<f64>) -> SpsdThrust {
    let spsd = kind.model(a_c.unwrap_or(1.0), 1.0).bang_bang();
    SpsdThrust {
        n: spsd.n,
        a_pmin_mm_s2: a_c.map(|_| spsd.a_pmin),
    }
}

/// The electrochromic Sun-pointing smart dust, eq (9) — for the sail models, their
/// equivalent smart dust.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpsdThrust {
    /// `n = a_pmax / a_pmin ∈ [1, 2]`.
    pub n: f64,
    /// Minimum acceleration (ECS off) in mm/s²; for min/max a_pmin only a first guess.
    pub a_pmin_mm_s2: Option<f64>,
}

/// Integrator settings of a case.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SolverSettings {
    pub rtol: f64,
    pub atol: f64,
    pub integrator: IntegratorKind,
    /// Gauss–Newton iterations allowed per shooting solve.
    pub max_iterations: u64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-12,
            integrator: IntegratorKind::Adams,
            max_iterations: 40,
        }
    }
}

/// A validated case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Case {
    pub name: String,
    pub orbit: Orbit,
    /// The thrust model named in the case.
    pub model: ThrustKind,
    /// The (equivalent) smart dust the solver flies.
    pub thrust: SpsdThrust,
    pub problem: ProblemKind,
    pub dynamics: Dynamics,
    pub constants: Constants,
    pub solver: SolverSettings,
}

fn finite(field: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CaseError::bounds(field, v, "a finite number"))
    }
}

fn positive(field: &str, v: f64) -> Result<f64, CaseError> {
    if finite(field, v)? > 0.0 {
        Ok(v)
    } else {
        Err(CaseError::bounds(field, v, "> 0"))
    }
}

impl Case {
    /// Reads and validates a case file.
    ///
    /// At most [`MAX_CASE_FILE_BYTES`] are read (a case is a few hundred bytes; this stops
    /// `/dev/zero` or a mistyped data file from being read without end).
    pub fn from_path(path: &Path) -> Result<Case, CaseError> {
        let (label, text) = read_case_text(path)?;
        Self::from_toml_str(&text, &label)
    }

    /// Parses and validates case text; `label` names the source in errors.
    pub fn from_toml_str(text: &str, label: &str) -> Result<Case, CaseError> {
        let raw: RawCase = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: label.to_string(),
            what: one_line_toml_error(text, &e),
        })?;
        let _ = raw.description;
        let constants = validate_constants(raw.constants)?;
        let orbit = validate_orbit(&raw.orbit, &constants)?;
        let (model, thrust) = validate_thrust(&raw.thrust)?;
        // No default: which problem is solved must be said, not guessed.
        let problem = match raw.problem {
            Some(p) => parse_problem(&p.kind)?,
            None => {
                return Err(CaseError::invalid(
                    "problem.kind",
                    "missing: add a [problem] section with kind = min_a_pmin, max_a_pmin, min_on_time or min_a_c",
                ))
            }
        };
        check_problem_for_model(&model, problem)?;
        let dynamics = match raw.model.as_ref().map(|m| m.dynamics.as_str()) {
            None | Some("paper") => Dynamics::Paper,
            Some("exact") => Dynamics::Exact,
            Some(other) => {
                return Err(CaseError::invalid(
                    "model.dynamics",
                    format!("unknown value {other:?}: must be paper or exact"),
                ))
            }
        };
        let solver = validate_solver(raw.solver)?;
        if problem == ProblemKind::MinOnTime && thrust.a_pmin_mm_s2.is_none() {
            return Err(CaseError::invalid(
                acceleration_field(&model),
                "missing: required for problem.kind = min_on_time",
            ));
        }
        Ok(Case {
            // Shown on terminals and in figure titles: no raw control characters.
            name: escape_controls(raw.name.as_deref().unwrap_or(label)),
            orbit,
            model,
            thrust,
            problem,
            dynamics,
            constants,
            solver,
        })
    }

    /// Units in which the solver integrates: `L = a0`, `T = sqrt(a0³/μ)` (so `μ = 1`).
    pub fn units(&self) -> Units {
        Units::new(self.orbit.a0_km, self.constants.mu_km3_s2)
    }

    /// `a_pmin` in mm/s², or an error naming the field when the case omits it.
    /// The field is named as the case's model spells it (`a_c_mm_s2` for sails).
    pub fn a_pmin_mm_s2(&self) -> Result<f64, CaseError> {
        self.thrust.a_pmin_mm_s2.ok_or_else(|| {
            CaseError::invalid(
                acceleration_field(&self.model),
                "missing: required for this command",
            )
        })
    }
}

/// The largest case file [`Case::from_path`] reads, in bytes (1 MiB).
pub const MAX_CASE_FILE_BYTES: u64 = 1 << 20;

/// Reads a case file's text for every case loader (planar, 3D fly, mission): at most
/// [`MAX_CASE_FILE_BYTES`] (a case is a few hundred bytes; this stops `/dev/zero` or a
/// mistyped data file from being read without end), UTF-8 only. Returns the path as
/// errors name it (control characters escaped) and the text.
pub fn read_case_text(path: &Path) -> Result<(String, String), CaseError> {
    use std::io::Read;
    let label = escape_controls(&path.display().to_string());
    let io = |what: String| CaseError::Io {
        path: label.clone(),
        what,
    };
    let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let mut bytes = Vec::new();
    file.take(MAX_CASE_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_CASE_FILE_BYTES {
        return Err(io(format!(
            "larger than {MAX_CASE_FILE_BYTES} bytes, not a case file"
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        io(format!(
            "not UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ))
    })?;
    Ok((label, text))
}

/// Bounds on the physical inputs of a case: wide enough for any planet-centred orbit,
/// narrow enough that `a0³/μ`, the canonical units and Ω⊕ stay finite and nonzero.
pub mod bounds {
    /// Body radius (`constants.r_earth_km`), km.
    pub const R_EARTH_KM: [f64; 2] = [1.0, 1e6];
    /// Gravitational parameter (`constants.mu_km3_s2`), km³/s².
    pub const MU_KM3_S2: [f64; 2] = [1.0, 1e12];
    /// Length of a day (`constants.day_s`), s.
    pub const DAY_S: [f64; 2] = [1.0, 1e8];
    /// Radii given in body radii (`orbit.rp_re`, `orbit.ra_re`, `orbit.a0_re`).
    pub const RADIUS_RE_MAX: f64 = 1e4;
    /// Semimajor axis in km (`orbit.a0_km`, and any orbit after conversion).
    pub const A0_KM_MAX: f64 = 1e9;
    /// Accelerations (`thrust.a_pmin_mm_s2`, `thrust.a_c_mm_s2`), mm/s².
    pub const ACCEL_MM_S2_MAX: f64 = 1e6;
}

/// The key holding the acceleration of a case's thrust model (`a_c_mm_s2` for sails).
fn acceleration_field(model: &ThrustKind) -> &'static str {
    match model {
        ThrustKind::Spsd => "thrust.a_pmin_mm_s2",
        _ => "thrust.a_c_mm_s2",
    }
}

/// `s` with every control character replaced by its escape (`\u{1b}`), so a case name
/// cannot move the cursor or recolour a terminal.
pub fn escape_controls(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn in_range(field: &str, v: f64, [lo, hi]: [f64; 2]) -> Result<f64, CaseError> {
    if finite(field, v)? >= lo && v <= hi {
        Ok(v)
    } else {
        Err(CaseError::bounds(
            field,
            v,
            format!("in [{}, {}]", Shown(lo), Shown(hi)),
        ))
    }
}

fn radius_re(field: &str, v: f64) -> Result<f64, CaseError> {
    positive(field, v)?;
    if v > bounds::RADIUS_RE_MAX {
        return Err(CaseError::bounds(
            field,
            v,
            format!("> 0 and <= {}", Shown(bounds::RADIUS_RE_MAX)),
        ));
    }
    Ok(v)
}

fn validate_constants(raw: Option<RawConstants>) -> Result<Constants, CaseError> {
    let mut c = Constants::default();
    if let Some(r) = raw {
        if let Some(v) = r.r_earth_km {
            c.r_earth_km = in_range("constants.r_earth_km", v, bounds::R_EARTH_KM)?;
        }
        if let Some(v) = r.mu_km3_s2 {
            c.mu_km3_s2 = in_range("constants.mu_km3_s2", v, bounds::MU_KM3_S2)?;
        }
        if let Some(v) = r.omega_sun_deg_day {
            c.omega_sun_deg_day = finite("constants.omega_sun_deg_day", v)?;
            if !(v > 0.0 && v < 360.0) {
                return Err(CaseError::bounds(
                    "constants.omega_sun_deg_day",
                    v,
                    "in (0, 360)",
                ));
            }
        }
        if let Some(v) = r.day_s {
            c.day_s = in_range("constants.day_s", v, bounds::DAY_S)?;
        }
    }
    Ok(c)
}

fn validate_orbit(o: &RawOrbit, c: &Constants) -> Result<Orbit, CaseError> {
    let pairs = [
        o.rp_re.is_some() || o.ra_re.is_some(),
        o.a0_re.is_some(),
        o.a0_km.is_some(),
    ];
    let n_pairs = pairs.iter().filter(|&&b| b).count();
    if n_pairs != 1 {
        return Err(CaseError::invalid(
            "orbit",
            "give exactly one pair: rp_re+ra_re, a0_re+e0, or a0_km+e0",
        ));
    }
    // The key the orbit's size came from, named when the orbit is too large.
    let size_field = if pairs[0] {
        "orbit.ra_re"
    } else if pairs[1] {
        "orbit.a0_re"
    } else {
        "orbit.a0_km"
    };
    let orbit = if pairs[0] {
        if o.e0.is_some() {
            return Err(CaseError::invalid(
                "orbit.e0",
                "not allowed with rp_re+ra_re (exactly one orbit pair)",
            ));
        }
        let rp = radius_re(
            "orbit.rp_re",
            o.rp_re
                .ok_or_else(|| CaseError::invalid("orbit.rp_re", "missing: needed with ra_re"))?,
        )?;
        let ra = radius_re(
            "orbit.ra_re",
            o.ra_re
                .ok_or_else(|| CaseError::invalid("orbit.ra_re", "missing: needed with rp_re"))?,
        )?;
        if ra <= rp {
            return Err(CaseError::bounds(
                "orbit.ra_re",
                ra,
                format!("> orbit.rp_re = {} (e0 must lie in (0, 1))", Shown(rp)),
            ));
        }
        Orbit {
            a0_km: 0.5 * (rp + ra) * c.r_earth_km,
            e0: (ra - rp) / (ra + rp),
        }
    } else {
        let a0_km = if let Some(a) = o.a0_re {
            radius_re("orbit.a0_re", a)? * c.r_earth_km
        } else {
            positive("orbit.a0_km", o.a0_km.unwrap_or(f64::NAN))?
        };
        let e0 = finite(
            "orbit.e0",
            o.e0.ok_or_else(|| CaseError::invalid("orbit.e0", "missing: needed with a0"))?,
        )?;
        if !(e0 > 0.0 && e0 < 1.0) {
            return Err(CaseError::bounds("orbit.e0", e0, "in (0, 1)"));
        }
        Orbit { a0_km, e0 }
    };
    if orbit.a0_km > bounds::A0_KM_MAX {
        return Err(CaseError::bounds(
            size_field,
            [o.ra_re, o.a0_re, o.a0_km]
                .into_iter()
                .flatten()
                .next()
                .unwrap_or(orbit.a0_km),
            if size_field == "orbit.a0_km" {
                format!("<= {} km", Shown(bounds::A0_KM_MAX))
            } else {
                format!(
                    "such that a0 <= {} km (a0 = {} km with constants.r_earth_km = {})",
                    Shown(bounds::A0_KM_MAX),
                    Shown(orbit.a0_km),
                    Shown(c.r_earth_km)
                )
            },
        ));
    }
    let rp_km = orbit.a0_km * (1.0 - orbit.e0);
    if rp_km <= c.r_earth_km {
        return Err(CaseError::bounds(
            "orbit perigee radius (km)",
            rp_km,
            format!("> R⊕ = {} km", Shown(c.r_earth_km)),
        ));
    }
    Ok(orbit)
}

fn not_allowed(field: &str, v: Option<f64>, model: &str) -> Result<(), CaseError> {
    match v {
        Some(_) => Err(CaseError::invalid(
            field,
            format!("not used by thrust.model = {model}: remove it"),
        )),
        None => Ok(()),
    }
}

/// An optional acceleration in mm/s²: `> 0` and at most [`bounds::ACCEL_MM_S2_MAX`].
fn optional_positive(field: &str, v: Option<f64>) -> Result<Option<f64>, CaseError> {
    v.map(|a| {
        positive(field, a)?;
        if a > bounds::ACCEL_MM_S2_MAX {
            return Err(CaseError::bounds(
                field,
                a,
                format!("> 0 and <= {}", Shown(bounds::ACCEL_MM_S2_MAX)),
            ));
        }
        Ok(a)
    })
    .transpose()
}

fn validate_thrust(t: &RawThrust) -> Result<(ThrustKind, SpsdThrust), CaseError> {
    let optics = [
        ("thrust.panel_fraction", t.panel_fraction),
        ("thrust.rho_sail", t.rho_sail),
        ("thrust.rho_panel_on", t.rho_panel_on),
        ("thrust.rho_panel_off", t.rho_panel_off),
    ];
    match t.model.as_str() {
        "spsd" => {
            not_allowed("thrust.a_c_mm_s2", t.a_c_mm_s2, "spsd")?;
            for (f, v) in optics {
                not_allowed(f, v, "spsd")?;
            }
            let n = finite(
                "thrust.n",
                t.n.ok_or_else(|| CaseError::invalid("thrust.n", "missing: required for model spsd"))?,
            )?;
            if !(1.0..=2.0).contains(&n) {
                return Err(CaseError::bounds("thrust.n", n, "in [1, 2]"));
            }
            let a_pmin_mm_s2 = optional_positive("thrust.a_pmin_mm_s2", t.a_pmin_mm_s2)?;
            Ok((ThrustKind::Spsd, SpsdThrust { n, a_pmin_mm_s2 }))
        }
        "sun_pointing_sail" | "steered_sail" => {
            let m = t.model.as_str();
            not_allowed("thrust.n", t.n, m)?;
            not_allowed("thrust.a_pmin_mm_s2", t.a_pmin_mm_s2, m)?;
            for (f, v) in optics {
                not_allowed(f, v, m)?;
            }
            let a_c = optional_positive("thrust.a_c_mm_s2", t.a_c_mm_s2)?;
            let kind = if m == "steered_sail" {
                ThrustKind::SteeredSail
            } else {
                ThrustKind::SunPointingSail
            };
            Ok((kind, equivalent_spsd(&kind, a_c)))
        }
        "panel_sail" => {
            not_allowed("thrust.n", t.n, "panel_sail")?;
            not_allowed("thrust.a_pmin_mm_s2", t.a_pmin_mm_s2, "panel_sail")?;
            let need = |f: &str, v: Option<f64>| {
                v.ok_or_else(|| CaseError::invalid(f, "missing: required for model panel_sail"))
            };
            let a_c = optional_positive("thrust.a_c_mm_s2", t.a_c_mm_s2)?;
            let p = crate::thrust::PanelSail {
                a_c: a_c.unwrap_or(f64::NAN),
                panel_fraction: need("thrust.panel_fraction", t.panel_fraction)?,
                rho_sail: need("thrust.rho_sail", t.rho_sail)?,
                rho_panel_on: need("thrust.rho_panel_on", t.rho_panel_on)?,
                rho_panel_off: need("thrust.rho_panel_off", t.rho_panel_off)?,
            };
            p.validate()?;
            let kind = ThrustKind::PanelSail(p);
            Ok((kind, equivalent_spsd(&kind, a_c)))
        }
        other => Err(CaseError::invalid(
            "thrust.model",
            format!("unknown value {other:?}: must be spsd, sun_pointing_sail, panel_sail or steered_sail"),
        )),
    }
}

fn check_problem_for_model(model: &ThrustKind, problem: ProblemKind) -> Result<(), CaseError> {
    let ok = match model {
        ThrustKind::Spsd => problem != ProblemKind::MinAC,
        ThrustKind::SunPointingSail | ThrustKind::SteeredSail => problem == ProblemKind::MinAC,
        ThrustKind::PanelSail(_) => matches!(problem, ProblemKind::MinAC | ProblemKind::MinOnTime),
    };
    if ok {
        Ok(())
    } else {
        let allowed = match model {
            ThrustKind::Spsd => "min_a_pmin, max_a_pmin or min_on_time",
            ThrustKind::SunPointingSail | ThrustKind::SteeredSail => "min_a_c",
            ThrustKind::PanelSail(_) => "min_a_c or min_on_time",
        };
        Err(CaseError::invalid(
            "problem.kind",
            format!(
                "{} is not defined for thrust.model = {}: must be {allowed}",
                problem.name(),
                model.name()
            ),
        ))
    }
}

impl Case {
    /// The smart-dust problem that answers this case (seed 002 Section 3.3): a
    /// Sun-pointing sail's `min_a_c` is the SPSD `max_a_pmin` with `n = 1` (τ irrelevant);
    /// a panel sail's `min_a_c` is the SPSD `min_a_pmin` with its `n` (all panels on),
    /// scaled by `a_c = a_pmin / factor_off`; its `min_on_time` is the SPSD one. `None` for
    /// the steered sail, which has its own solver.
    pub fn spsd_equivalent(&self) -> Option<Case> {
        let mut c = self.clone();
        c.problem = match (&self.model, self.problem) {
            (ThrustKind::Spsd, p) => p,
            (ThrustKind::SunPointingSail, _) => ProblemKind::MaxAPmin,
            (ThrustKind::PanelSail(_), ProblemKind::MinAC) => ProblemKind::MinAPmin,
            (ThrustKind::PanelSail(_), p) => p,
            (ThrustKind::SteeredSail, _) => return None,
        };
        c.model = ThrustKind::Spsd;
        Some(c)
    }
}

fn validate_solver(raw: Option<RawSolver>) -> Result<SolverSettings, CaseError> {
    match raw {
        Some(r) => apply_solver(SolverSettings::default(), r),
        None => Ok(SolverSettings::default()),
    }
}

/// `base` with the keys present in a `[solver]` table replaced, each validated.
fn apply_solver(base: SolverSettings, r: RawSolver) -> Result<SolverSettings, CaseError> {
    let mut s = base;
    for (field, v, slot) in [
        ("solver.rtol", r.rtol, &mut s.rtol),
        ("solver.atol", r.atol, &mut s.atol),
    ] {
        if let Some(v) = v {
            let v = finite(field, v)?;
            if !(1e-14..=1e-3).contains(&v) {
                return Err(CaseError::bounds(field, v, "in [1e-14, 1e-3]"));
            }
            *slot = v;
        }
    }
    if let Some(i) = r.integrator {
        s.integrator = IntegratorKind::parse(&i, "solver.integrator")?;
    }
    if let Some(k) = r.max_iterations {
        if !(1..=1000).contains(&k) {
            return Err(CaseError::bounds(
                "solver.max_iterations",
                k as f64,
                "an integer in [1, 1000]",
            ));
        }
        s.max_iterations = k as u64;
    }
    Ok(s)
}

impl SolverSettings {
    /// These settings with some `[solver]` keys replaced, validated as in a case file
    /// (errors name `solver.rtol`, … and the bound): for callers that override a case's
    /// tolerances without editing it (the Python binding's `Case.solve(rtol=...)`).
    pub fn overridden(
        &self,
        rtol: Option<f64>,
        atol: Option<f64>,
        integrator: Option<String>,
        max_iterations: Option<i64>,
    ) -> Result<SolverSettings, CaseError> {
        apply_solver(
            *self,
            RawSolver {
                rtol,
                atol,
                integrator,
                max_iterations,
            },
        )
    }
}

/// Folds a toml error (several lines with a source snippet) into one line with its line
/// number.
pub(crate) fn one_line_toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {msg}")
        }
        None => msg,
    }
}
