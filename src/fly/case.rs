//! The 3D case file of `smartdust fly` (spec EARTH_ORBIT.md, "Interfaces"): serde tables
//! with unknown keys refused, and their validation into a [`FlyCase`] with one-line
//! errors that name the field and the bound.
//!
//! Sections: top level (`name`, `epoch`), `[orbit]`, `[forces]`, `[sail]`, `[shadow]`,
//! `[control]` ([`super::control`]), `[run]`, `[constants]` ([`super::presets`]), and
//! `[problem]`, reserved for the minimum-time solve (kept as a raw table; `fly` does not
//! read it).

use std::path::Path;

use serde::Deserialize;

use super::control::{Control, ControlTable};
use super::presets::{Constants, ConstantsTable};
use super::validate::{
    bad, validate_drag, validate_orbit, validate_run, validate_sail, validate_shadow,
};
pub use super::validate::{ltan_raan_deg, parse_shadow};
use crate::astro::ephem::SunEphemeris;
use crate::astro::time::{format_iso_utc, parse_epoch_utc, Epoch};
use crate::engine::system::{StateForm, Terminal};
use crate::error::CaseError;
use crate::force::plate::FreeMolecular;
use crate::force::shadow::ShadowModel;
use crate::model::kepler::Keplerian;

/// The case file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlyCaseFile {
    pub name: String,
    pub description: Option<String>,
    pub epoch: String,
    pub orbit: OrbitTable,
    #[serde(default)]
    pub forces: ForcesTable,
    #[serde(default)]
    pub sail: SailTable,
    #[serde(default)]
    pub shadow: ShadowTable,
    #[serde(default)]
    pub control: ControlTable,
    #[serde(default)]
    pub run: RunTable,
    #[serde(default)]
    pub constants: ConstantsTable,
    /// Reserved for the minimum-time problem (issue 11); not read by `fly`.
    pub problem: Option<toml::Table>,
    /// 003's debris-removal round trip ([`crate::debris::case`]).
    pub mission: Option<crate::debris::case::MissionTable>,
    /// 003's SEP engine (with `[mission]`).
    pub sep: Option<crate::debris::case::SepTable>,
}

/// `[orbit]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitTable {
    pub frame: Option<String>,
    pub a_km: Option<f64>,
    pub e: Option<f64>,
    pub rp_km: Option<f64>,
    pub ra_km: Option<f64>,
    pub altitude_km: Option<f64>,
    pub i_deg: Option<f64>,
    pub sso: Option<bool>,
    pub raan_deg: Option<f64>,
    pub ltan_hours: Option<f64>,
    pub argp_deg: Option<f64>,
    pub nu_deg: Option<f64>,
}

/// `[forces]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcesTable {
    pub gravity: Option<String>,
    pub j3: Option<bool>,
    pub third_bodies: Option<Vec<String>>,
    pub ephemeris: Option<String>,
    pub drag: Option<String>,
    pub density_kg_m3: Option<f64>,
    pub f107: Option<f64>,
    pub f107a: Option<f64>,
    pub ap: Option<f64>,
    pub orbit_averaged_density: Option<bool>,
    pub segments_per_orbit: Option<usize>,
    pub nodes_per_segment: Option<usize>,
    pub sigma_n: Option<f64>,
    pub sigma_t: Option<f64>,
    pub v_r: Option<f64>,
    pub corotating_atmosphere: Option<bool>,
}

/// `[sail]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SailTable {
    pub model: Option<String>,
    pub a_c_mm_s2: Option<f64>,
    pub area_to_mass_m2_kg: Option<f64>,
    pub distance_scaling: Option<bool>,
    pub parallel_rays: Option<bool>,
    /// SPSD (002): minimum thrust at 1 au with the ECS off, mm/s².
    pub a_pmin_mm_s2: Option<f64>,
    /// SPSD: on/off thrust ratio `n ≥ 1`.
    pub n: Option<f64>,
    /// SPSD: the electrochromic state flown (`false`: off, `a_pmin`; `true`: on, `n·a_pmin`).
    pub ecs_on: Option<bool>,
}

/// `[shadow]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShadowTable {
    pub model: Option<String>,
    /// Largest interval at which the shadow functions are checked, minutes.
    pub max_check_minutes: Option<f64>,
}

/// `[run]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunTable {
    pub days: Option<f64>,
    pub state_form: Option<String>,
    pub integrator: Option<String>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub max_steps: Option<usize>,
    pub sample_minutes: Option<f64>,
    pub target_a_km: Option<f64>,
    pub target_e: Option<f64>,
    /// Stop when the osculating perigee radius `a(1 − e)` reaches this (km).
    pub target_rp_km: Option<f64>,
    /// With `target_rp_km`: stop only when `r_p ≥ target_rp_km` and `e ≤ target_e_max`
    /// ([`super::targets`]).
    pub target_e_max: Option<f64>,
    pub reentry_altitude_km: Option<f64>,
    pub escape: Option<bool>,
}

/// Inertial frame of the case's elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseFrame {
    Eme2000,
    EclipticJ2000,
}

impl CaseFrame {
    pub fn name(self) -> &'static str {
        match self {
            CaseFrame::Eme2000 => "eme2000",
            CaseFrame::EclipticJ2000 => "ecliptic_j2000",
        }
    }
}

/// Non-spherical gravity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gravity {
    PointMass,
    /// J2, and J3 when `j3`.
    Zonal {
        j3: bool,
    },
    /// 001's C20, C22, S22.
    Degree2,
}

impl Gravity {
    pub fn name(self) -> &'static str {
        match self {
            Gravity::PointMass => "point_mass",
            Gravity::Zonal { j3: false } => "j2",
            Gravity::Zonal { j3: true } => "j2_j3",
            Gravity::Degree2 => "degree2",
        }
    }
}

/// The atmosphere of a drag term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DragAtmosphere {
    Constant { density_kg_m3: f64 },
    Exponential,
    Nrlmsise00 { f107: f64, f107a: f64, ap: f64 },
}

/// Drag on the sail plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragSpec {
    pub atmosphere: DragAtmosphere,
    pub plate: FreeMolecular,
    pub corotating: bool,
    /// 000's orbit-averaged density: (segments per orbit, nodes per segment).
    pub averaging: Option<(usize, usize)>,
}

impl DragSpec {
    pub fn name(&self) -> &'static str {
        match self.atmosphere {
            DragAtmosphere::Constant { .. } => "constant",
            DragAtmosphere::Exponential => "exponential",
            DragAtmosphere::Nrlmsise00 { .. } => "nrlmsise00",
        }
    }
}

/// Solar radiation pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SailModel {
    None,
    /// Ideal flat sail with characteristic acceleration `a_c` at 1 au.
    IdealFlat {
        a_c_mm_s2: f64,
    },
    /// 002's Sun-pointing smart dust at a fixed ECS state: thrust magnitude at 1 au.
    Spsd {
        thrust_mm_s2: f64,
    },
}

impl SailModel {
    pub fn name(&self) -> &'static str {
        match self {
            SailModel::None => "none",
            SailModel::IdealFlat { .. } => "ideal_flat",
            SailModel::Spsd { .. } => "spsd",
        }
    }
}

/// Which integrator flies the case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    Adams,
    Dop853,
}

impl Integrator {
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Adams => "adams",
            Integrator::Dop853 => "dop853",
        }
    }
    pub fn parse(field: &str, s: &str) -> Result<Self, CaseError> {
        match s {
            "adams" => Ok(Integrator::Adams),
            "dop853" => Ok(Integrator::Dop853),
            other => Err(CaseError::invalid(
                field,
                format!("unknown integrator {other:?}: must be adams | dop853"),
            )),
        }
    }
}

/// How the run is driven.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub days: f64,
    pub state_form: StateForm,
    pub integrator: Integrator,
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    /// Time-history sampling interval, minutes.
    pub sample_minutes: f64,
    pub terminal: Terminal,
    /// `[run] target_e_max`: the run ends at the first instant `r_p ≥ target_rp_km` and
    /// `e ≤` this ([`super::targets`]).
    pub target_e_max: Option<f64>,
}

/// A validated 3D case.
#[derive(Debug, Clone)]
pub struct FlyCase {
    pub name: String,
    pub description: Option<String>,
    pub epoch: Epoch,
    pub constants: Constants,
    pub frame: CaseFrame,
    /// Initial osculating elements in `frame`.
    pub elements: Keplerian,
    pub gravity: Gravity,
    pub sun: bool,
    pub moon: bool,
    pub ephemeris: SunEphemeris,
    pub drag: Option<DragSpec>,
    pub sail: SailModel,
    /// Area-to-mass ratio of the plate (m²/kg): given, or from `a_c` and the solar constant.
    pub area_to_mass_m2_kg: Option<f64>,
    pub distance_scaling: bool,
    pub parallel_rays: bool,
    pub shadow: ShadowModel,
    pub max_check_s: f64,
    pub control: Control,
    pub run: RunSpec,
    pub problem: Option<toml::Table>,
    /// 003's round trip, flown leg by leg ([`crate::debris::mission`]), or its
    /// Earth-escape check.
    pub mission: Option<crate::debris::Mission>,
}

impl FlyCase {
    /// Reads and validates a case file.
    pub fn from_path(path: &Path) -> Result<FlyCase, CaseError> {
        let (label, text) = crate::case::read_case_text(path)?;
        Self::from_toml_str(&text, &label)
    }

    /// Parses and validates case text; `label` names it in errors.
    pub fn from_toml_str(text: &str, label: &str) -> Result<FlyCase, CaseError> {
        let raw: FlyCaseFile = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: label.to_string(),
            what: one_line(&e),
        })?;
        raw.validate()
    }

    /// The epoch as ISO-8601 UTC.
    pub fn epoch_utc(&self) -> String {
        format_iso_utc(self.epoch)
    }
}

/// A toml error in one line: its message and, when known, the line and column.
fn one_line(e: &toml::de::Error) -> String {
    let msg = e.message().replace('\n', " ");
    msg.trim().to_string()
}

impl FlyCaseFile {
    /// Validates every table.
    pub fn validate(self) -> Result<FlyCase, CaseError> {
        if self.name.trim().is_empty() {
            return Err(bad("name", "must not be empty"));
        }
        let epoch = parse_epoch_utc("epoch", &self.epoch)?;
        let constants = self.constants.resolve()?;
        let forces = &self.forces;
        let gravity = match forces.gravity.as_deref().unwrap_or("point_mass") {
            "point_mass" => Gravity::PointMass,
            "j2" => Gravity::Zonal {
                j3: forces.j3.unwrap_or(false),
            },
            "degree2" => Gravity::Degree2,
            other => {
                return Err(bad(
                    "forces.gravity",
                    format!("unknown gravity {other:?}: must be point_mass | j2 | degree2"),
                ))
            }
        };
        if forces.j3 == Some(true) && !matches!(gravity, Gravity::Zonal { .. }) {
            return Err(bad(
                "forces.j3",
                format!(
                    "is used only with gravity = \"j2\" (gravity is {:?})",
                    gravity.name()
                ),
            ));
        }
        let (mut sun, mut moon) = (false, false);
        for (k, b) in forces.third_bodies.iter().flatten().enumerate() {
            let slot = match b.as_str() {
                "sun" => &mut sun,
                "moon" => &mut moon,
                other => {
                    return Err(bad(
                        &format!("forces.third_bodies[{k}]"),
                        format!("unknown body {other:?}: must be \"sun\" or \"moon\""),
                    ))
                }
            };
            if *slot {
                return Err(bad(
                    &format!("forces.third_bodies[{k}]"),
                    format!("{b:?} is listed twice"),
                ));
            }
            *slot = true;
        }
        let ephemeris = match forces.ephemeris.as_deref().unwrap_or("analytic") {
            "analytic" => SunEphemeris::Analytic,
            "two_body_sun" => SunEphemeris::TwoBody,
            other => {
                return Err(bad(
                    "forces.ephemeris",
                    format!("unknown ephemeris {other:?}: must be analytic | two_body_sun"),
                ))
            }
        };
        let drag = validate_drag(forces)?;
        let sail_table = crate::debris::case::sail_table(&self.sail, self.mission.as_ref())?;
        let (sail, area_to_mass, distance_scaling, parallel_rays) =
            validate_sail(&sail_table, &constants, drag.is_some())?;
        let (shadow, max_check_s) = validate_shadow(&self.shadow)?;
        let control = self.control.validate()?;
        let (frame, elements) = validate_orbit(&self.orbit, &constants, epoch, gravity)?;
        let run = validate_run(&self.run, &constants)?;
        let mission = crate::debris::case::validate(
            self.mission.as_ref(),
            self.sep.as_ref(),
            sail.name(),
            elements.a_km,
        )?;
        Ok(FlyCase {
            name: self.name,
            description: self.description,
            epoch,
            constants,
            frame,
            elements,
            gravity,
            sun,
            moon,
            ephemeris,
            drag,
            sail,
            area_to_mass_m2_kg: area_to_mass,
            distance_scaling,
            parallel_rays,
            shadow,
            max_check_s,
            control,
            run,
            problem: self.problem,
            mission,
        })
    }
}
