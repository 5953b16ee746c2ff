//! The mission case file: the smart dust, the design orbit, the epoch, the sky and which
//! perturbations fly (TOML, units in key names, unknown keys refused).
//!
//! ```toml
//! name = "SPSD1 in the real sky"
//! epoch = "2026-03-20T00:00:00Z"     # ISO-8601 UTC; the perigee points at the Sun then
//! [orbit]
//! rp_re = 11.0                       # perigee and apogee radii, Earth radii
//! ra_re = 23.0
//! [thrust]
//! n = 1.8                            # a_pmax / a_pmin, in [1, 2]
//! a_pmin_mm_s2 = 0.0794              # at 1 au
//! [sky]
//! ephemeris = "real"                 # real (Meeus Sun and Moon) | ideal (seed 002's Sun)
//! [perturbations]                    # each term switchable; all default to true
//! shadow = true                      # conical umbra + penumbra: thrust × visible fraction
//! j2 = true                          # Earth's J2 about the EME2000 pole (23.44° to the orbit)
//! sun = true                         # Sun third body
//! moon = true                        # Moon third body
//! distance_scaling = true            # thrust × (AU / r⊙)²
//! [run]
//! days = 365.0
//! engine_tol = 1e-11                 # relative tolerance of the engine flight
//! ```

use serde::Deserialize;

use crate::astro::time::{parse_epoch_utc, Epoch};
use crate::case::one_line_toml_error;
use crate::constants::R_EARTH_KM;
use crate::error::CaseError;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMission {
    name: String,
    description: Option<String>,
    epoch: String,
    orbit: RawOrbit,
    thrust: RawThrust,
    sky: Option<RawSky>,
    perturbations: Option<RawPerturbations>,
    run: Option<RawRun>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOrbit {
    rp_re: f64,
    ra_re: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawThrust {
    n: f64,
    a_pmin_mm_s2: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSky {
    ephemeris: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPerturbations {
    shadow: Option<bool>,
    j2: Option<bool>,
    sun: Option<bool>,
    moon: Option<bool>,
    distance_scaling: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRun {
    days: Option<f64>,
    engine_tol: Option<f64>,
}

/// Which Sun and Moon the mission flies under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sky {
    /// Meeus' Sun and Moon at the case epoch ([`crate::force::ephemeris::Analytic`]); the
    /// sunlight direction with its parallax.
    Real,
    /// Seed 002's idealised Sun: 1 au, uniform at Ω⊕ = 0.9856 deg/day in the ecliptic,
    /// parallax neglected; the Moon on a circular ecliptic orbit
    /// ([`crate::force::ephemeris::UniformCircular`]).
    Ideal,
}

impl Sky {
    pub fn name(self) -> &'static str {
        match self {
            Sky::Real => "real",
            Sky::Ideal => "ideal",
        }
    }
}

/// The perturbations flown, each switchable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Perturbations {
    /// Conical shadow: thrust times the visible fraction of the solar disk.
    pub shadow: bool,
    /// J2 about Earth's pole (EME2000 z), 23.44° from the ecliptic pole.
    pub j2: bool,
    /// Sun third body.
    pub sun: bool,
    /// Moon third body.
    pub moon: bool,
    /// Thrust scaled by `(AU / r⊙)²`.
    pub distance_scaling: bool,
}

impl Perturbations {
    pub const NONE: Perturbations = Perturbations {
        shadow: false,
        j2: false,
        sun: false,
        moon: false,
        distance_scaling: false,
    };
    pub const ALL: Perturbations = Perturbations {
        shadow: true,
        j2: true,
        sun: true,
        moon: true,
        distance_scaling: true,
    };
    /// The names of every switch, in order.
    pub const NAMES: [&'static str; 5] = ["shadow", "j2", "sun", "moon", "distance_scaling"];

    /// `none`, `all`, or a comma-separated list of [`Perturbations::NAMES`] (those on).
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming `field` and the unknown name.
    pub fn parse_list(field: &str, s: &str) -> Result<Self, CaseError> {
        match s.trim() {
            "none" => return Ok(Self::NONE),
            "all" => return Ok(Self::ALL),
            _ => {}
        }
        let mut p = Self::NONE;
        for name in s.split(',').map(str::trim) {
            match name {
                "shadow" => p.shadow = true,
                "j2" => p.j2 = true,
                "sun" => p.sun = true,
                "moon" => p.moon = true,
                "distance_scaling" => p.distance_scaling = true,
                other => {
                    return Err(CaseError::invalid(
                        field,
                        format!(
                            "unknown perturbation {other:?}: must be none, all, or a comma-separated list of {}",
                            Self::NAMES.join(", ")
                        ),
                    ))
                }
            }
        }
        Ok(p)
    }

    /// The switches that are on, comma-separated (`none` if none).
    pub fn label(&self) -> String {
        let on: Vec<&str> = Self::NAMES
            .iter()
            .zip([
                self.shadow,
                self.j2,
                self.sun,
                self.moon,
                self.distance_scaling,
            ])
            .filter(|(_, b)| *b)
            .map(|(n, _)| *n)
            .collect();
        if on.is_empty() {
            "none".into()
        } else {
            on.join(",")
        }
    }
}

/// A validated mission case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MissionCase {
    pub name: String,
    /// The epoch string as given (ISO-8601 UTC).
    pub epoch_utc: String,
    #[serde(skip)]
    pub epoch: Epoch,
    pub rp_re: f64,
    pub ra_re: f64,
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub sky: Sky,
    pub perturbations: Perturbations,
    pub days: f64,
    pub engine_tol: f64,
}

/// Bounds of the mission case keys.
pub mod bounds {
    /// Perigee radius, Earth radii: above the surface, below the Moon.
    pub const RP_RE: [f64; 2] = [1.05, 60.0];
    /// Apogee radius, Earth radii.
    pub const RA_RE_MAX: f64 = 60.0;
    /// `n` of eq (9).
    pub const N: [f64; 2] = [1.0, 2.0];
    /// `a_pmin`, mm/s².
    pub const A_PMIN_MM_S2: [f64; 2] = [1e-6, 10.0];
    /// Days flown.
    pub const DAYS: [f64; 2] = [1e-3, 3660.0];
    /// Engine tolerance.
    pub const ENGINE_TOL: [f64; 2] = [1e-14, 1e-6];
}

fn in_range(field: &str, v: f64, [lo, hi]: [f64; 2]) -> Result<f64, CaseError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(CaseError::bounds(
            field,
            v,
            format!(
                "in [{}, {}]",
                crate::error::Shown(lo),
                crate::error::Shown(hi)
            ),
        ))
    }
}

impl MissionCase {
    /// Reads and validates a mission case file (at most
    /// [`MAX_CASE_FILE_BYTES`](crate::case::MAX_CASE_FILE_BYTES), UTF-8), as
    /// `smartdust mission` and the Python binding read it.
    ///
    /// # Errors
    /// [`CaseError::Io`] naming the path when it cannot be read, else as
    /// [`MissionCase::from_toml_str`].
    pub fn from_path(path: &std::path::Path) -> Result<Self, CaseError> {
        let (label, text) = crate::case::read_case_text(path)?;
        Self::from_toml_str(&text, &label)
    }

    /// Parses and validates mission case text; `label` names the source in errors.
    ///
    /// # Errors
    /// [`CaseError::Parse`] (one line, with the line number) for malformed TOML or an
    /// unknown key; [`CaseError::OutOfBounds`] / [`CaseError::Invalid`] naming the field
    /// and its bound.
    pub fn from_toml_str(text: &str, label: &str) -> Result<Self, CaseError> {
        let raw: RawMission = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: label.to_string(),
            what: one_line_toml_error(text, &e),
        })?;
        let _ = raw.description;
        let epoch = parse_epoch_utc("epoch", &raw.epoch)?;
        let rp = in_range("orbit.rp_re", raw.orbit.rp_re, bounds::RP_RE)?;
        let ra = in_range(
            "orbit.ra_re",
            raw.orbit.ra_re,
            [rp.next_up(), bounds::RA_RE_MAX],
        )
        .map_err(|_| {
            CaseError::bounds(
                "orbit.ra_re",
                raw.orbit.ra_re,
                format!(
                    "> orbit.rp_re = {rp} and <= {} (e0 in (0, 1))",
                    bounds::RA_RE_MAX
                ),
            )
        })?;
        let n = in_range("thrust.n", raw.thrust.n, bounds::N)?;
        let a = in_range(
            "thrust.a_pmin_mm_s2",
            raw.thrust.a_pmin_mm_s2,
            bounds::A_PMIN_MM_S2,
        )?;
        let sky = match raw.sky.as_ref().map(|s| s.ephemeris.as_str()) {
            None | Some("real") => Sky::Real,
            Some("ideal") => Sky::Ideal,
            Some(other) => {
                return Err(CaseError::invalid(
                    "sky.ephemeris",
                    format!("unknown value {other:?}: must be real or ideal"),
                ))
            }
        };
        let p = raw.perturbations.unwrap_or(RawPerturbations {
            shadow: None,
            j2: None,
            sun: None,
            moon: None,
            distance_scaling: None,
        });
        let perturbations = Perturbations {
            shadow: p.shadow.unwrap_or(true),
            j2: p.j2.unwrap_or(true),
            sun: p.sun.unwrap_or(true),
            moon: p.moon.unwrap_or(true),
            distance_scaling: p.distance_scaling.unwrap_or(true),
        };
        let run = raw.run.unwrap_or(RawRun {
            days: None,
            engine_tol: None,
        });
        let days = in_range("run.days", run.days.unwrap_or(365.0), bounds::DAYS)?;
        let engine_tol = in_range(
            "run.engine_tol",
            run.engine_tol.unwrap_or(1e-11),
            bounds::ENGINE_TOL,
        )?;
        Ok(Self {
            name: crate::case::escape_controls(&raw.name),
            epoch_utc: raw.epoch.trim().to_string(),
            epoch,
            rp_re: rp,
            ra_re: ra,
            n,
            a_pmin_mm_s2: a,
            sky,
            perturbations,
            days,
            engine_tol,
        })
    }

    /// Design semimajor axis (km) and eccentricity, with R⊕ = 6378.137 km.
    pub fn design(&self) -> (f64, f64) {
        (
            0.5 * (self.rp_re + self.ra_re) * R_EARTH_KM,
            (self.ra_re - self.rp_re) / (self.ra_re + self.rp_re),
        )
    }
}
