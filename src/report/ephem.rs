//! `ephem --json`: geocentric Sun and Moon at the given epochs, in one inertial frame.

use serde::Serialize;

use crate::astro::ephem::{moon_eme2000_km, SunEphemeris};
use crate::astro::frames::eme2000_to_ecliptic_j2000;
use crate::astro::time::{format_iso_utc, Epoch};

/// The inertial frame the ephemeris is printed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EphemFrame {
    /// Mean equator and equinox of J2000.
    Eme2000,
    /// Ecliptic and equinox of J2000 (obliquity 84381.448″).
    EclipticJ2000,
}

impl EphemFrame {
    /// The frame's name as case files and `--frame` spell it.
    pub fn name(self) -> &'static str {
        match self {
            EphemFrame::Eme2000 => "eme2000",
            EphemFrame::EclipticJ2000 => "ecliptic_j2000",
        }
    }
}

/// One epoch's positions (km, geocentric, geometric).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EphemRow {
    /// ISO-8601 UTC.
    pub epoch: String,
    pub sun_km: [f64; 3],
    pub moon_km: [f64; 3],
    /// |sun_km| / AU.
    pub sun_distance_au: f64,
    /// |moon_km|.
    pub moon_distance_km: f64,
}

/// How the positions were obtained: the series, the frame rotations and their measured
/// accuracy (README, "Ephemerides and time").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EphemModel {
    pub sun: &'static str,
    pub moon: &'static str,
    pub frame_of_date_to_j2000: &'static str,
    pub positions: &'static str,
}

/// `smartdust ephem --json`: `{"frame", "rows": [{"epoch", "sun_km", "moon_km"}]}` (spec,
/// "Interfaces"), plus `status`, `command` and `model`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EphemReport {
    pub status: &'static str,
    pub command: &'static str,
    pub frame: &'static str,
    pub model: EphemModel,
    pub rows: Vec<EphemRow>,
}

impl EphemReport {
    /// Evaluates the ephemerides at each epoch in `frame`.
    pub fn new(epochs: &[Epoch], frame: EphemFrame, sun: SunEphemeris) -> Self {
        let rows = epochs
            .iter()
            .map(|&e| {
                let (mut s, mut m) = (sun.sun_eme2000_km(e), moon_eme2000_km(e));
                if frame == EphemFrame::EclipticJ2000 {
                    s = eme2000_to_ecliptic_j2000(&s);
                    m = eme2000_to_ecliptic_j2000(&m);
                }
                EphemRow {
                    epoch: format_iso_utc(e),
                    sun_km: [s.x, s.y, s.z],
                    moon_km: [m.x, m.y, m.z],
                    sun_distance_au: s.norm() / crate::astro::ephem::AU_KM,
                    moon_distance_km: m.norm(),
                }
            })
            .collect();
        let sun_name = match sun {
            SunEphemeris::Analytic => {
                "Meeus (1998) ch. 25 low-accuracy solar coordinates (mean elements of date)"
            }
            SunEphemeris::TwoBody => {
                "two-body ellipse fixed at J2000 (seed 003 style; not the default)"
            }
        };
        EphemReport {
            status: "computed",
            command: "ephem",
            frame: frame.name(),
            model: EphemModel {
                sun: sun_name,
                moon: "Meeus (1998) ch. 47, ELP-2000/82 truncated (Tables 47.A/47.B)",
                frame_of_date_to_j2000: "mean obliquity of date and IAU 1976 precession (no nutation)",
                positions: "geocentric, geometric (no light time or aberration), TT = UTC + leap seconds + 32.184 s",
            },
            rows,
        }
    }
}
