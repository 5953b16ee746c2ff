//! Aerodynamic drag and lift on a flat plate in hyperthermal free-molecular flow (000 §2.2.2,
//! eqs 12–14, after Storch), with three atmospheres.
//!
//! `a = ½ ρ v² (A/m) (C_D D̂ + C_L L̂)` (eq 12) with `cos ζ = n̂·v̂`,
//! `C_D = 2 [σ_T + σ_N V_R |cos ζ| + (2 − σ_N − σ_T) cos²ζ] |cos ζ|` (eq 13),
//! `C_L = 2 [σ_N V_R + (2 − σ_N − σ_T) |cos ζ|] |cos ζ| sin ζ` (eq 14),
//! `D̂ = −v̂` and `L̂ = −sign(cos ζ) n̂_⊥/|n̂_⊥|`, `n̂_⊥ = n̂ − (n̂·v̂) v̂` (eq 4). `v` is the
//! inertial velocity as 000 uses it, or the velocity relative to an atmosphere co-rotating
//! with the Earth.

use super::{Environment, ForceTerm};
use crate::model::vec3::{cross, sub, V3};

/// Flat-plate accommodation model of 000 eqs (13)–(14): the laws' [`super::plate`] one.
pub use super::plate::FreeMolecular as PlateAero;

/// One layer of the exponential model: base altitude (km), density there (kg/m³), scale
/// height (km).
type Layer = (f64, f64, f64);

/// Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., Table 8-4 (from the
/// CIRA-72 tables), 0–1000 km; above 1000 km the last layer is continued.
const EXPONENTIAL_LAYERS: [Layer; 28] = [
    (0.0, 1.225, 7.249),
    (25.0, 3.899e-2, 6.349),
    (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554),
    (50.0, 1.057e-3, 8.382),
    (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549),
    (80.0, 1.905e-5, 5.799),
    (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877),
    (110.0, 9.661e-8, 7.263),
    (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636),
    (140.0, 3.845e-9, 16.149),
    (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740),
    (200.0, 2.789e-10, 37.105),
    (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628),
    (350.0, 9.518e-12, 53.298),
    (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828),
    (500.0, 6.967e-13, 63.822),
    (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667),
    (800.0, 1.170e-14, 124.64),
    (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
];

/// Density (kg/m³) of the exponential model at geodetic altitude `h_km` (0 below 0 km is
/// never asked: the engine stops at re-entry).
pub fn exponential_density_kg_m3(h_km: f64) -> f64 {
    let idx = EXPONENTIAL_LAYERS
        .iter()
        .rposition(|l| l.0 <= h_km)
        .unwrap_or(0);
    let (h0, rho0, hs) = EXPONENTIAL_LAYERS[idx];
    rho0 * (-(h_km - h0) / hs).exp()
}

/// The layers of the exponential model, for tests and reports.
pub fn exponential_layers() -> &'static [Layer] {
    &EXPONENTIAL_LAYERS
}

/// WGS-84 flattening, used for geodetic altitude and latitude.
pub const WGS84_FLATTENING: f64 = 1.0 / 298.257223563;

/// Geodetic latitude (rad) and altitude (km) of an Earth-fixed position on the ellipsoid
/// of equatorial radius `r_eq_km` and flattening `f` (Bowring's iteration, 4 rounds: far
/// below a metre).
pub fn geodetic(r_ecef: &V3, r_eq_km: f64, f: f64) -> (f64, f64) {
    let e2 = f * (2.0 - f);
    let p = r_ecef[0].hypot(r_ecef[1]);
    let z = r_ecef[2];
    let mut lat = z.atan2(p * (1.0 - e2));
    let mut h = 0.0;
    for _ in 0..4 {
        let s = lat.sin();
        let n = r_eq_km / (1.0 - e2 * s * s).sqrt();
        h = if lat.cos().abs() > 1e-9 {
            p / lat.cos() - n
        } else {
            z.abs() - n * (1.0 - e2)
        };
        lat = z.atan2(p * (1.0 - e2 * n / (n + h)));
    }
    (lat, h)
}

/// Space-weather inputs of NRLMSISE-00.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceWeather {
    /// Previous day's F10.7 (sfu).
    pub f107: f64,
    /// 81-day centred average F10.7 (sfu).
    pub f107a: f64,
    /// Daily Ap.
    pub ap: f64,
}

/// Atmosphere density models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    Constant {
        density_kg_m3: f64,
    },
    /// [`exponential_density_kg_m3`] at the geodetic altitude.
    Exponential,
    /// NRLMSISE-00 (the `nrlmsise00` crate, `gtd7d` total mass density including anomalous
    /// oxygen) at geodetic latitude, longitude and altitude.
    Nrlmsise00 {
        weather: SpaceWeather,
        /// Day of year (1–366) and seconds of the UTC day at the case epoch.
        day_of_year0: i32,
        seconds_of_day0: f64,
    },
}

impl Atmosphere {
    pub fn name(&self) -> &'static str {
        match self {
            Atmosphere::Constant { .. } => "constant",
            Atmosphere::Exponential => "exponential",
            Atmosphere::Nrlmsise00 { .. } => "nrlmsise00",
        }
    }
}

/// Earth shape and rotation needed by the atmosphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthRotation {
    pub r_eq_km: f64,
    pub theta0_rad: f64,
    pub omega_earth_rad_s: f64,
}

/// Drag and lift on the sail plate.
#[derive(Debug, Clone)]
pub struct Drag {
    pub plate: PlateAero,
    pub area_to_mass_m2_kg: f64,
    pub atmosphere: Atmosphere,
    pub earth: EarthRotation,
    /// Velocity relative to an atmosphere co-rotating with the Earth instead of inertial.
    pub corotating: bool,
    model: Option<std::sync::Arc<nrlmsise00::Model>>,
}

impl Drag {
    pub fn new(
        plate: PlateAero,
        area_to_mass_m2_kg: f64,
        atmosphere: Atmosphere,
        earth: EarthRotation,
        corotating: bool,
    ) -> Self {
        let model = matches!(atmosphere, Atmosphere::Nrlmsise00 { .. })
            .then(|| std::sync::Arc::new(nrlmsise00::Model::new()));
        Self {
            plate,
            area_to_mass_m2_kg,
            atmosphere,
            earth,
            corotating,
            model,
        }
    }

    /// Density (kg/m³) at inertial position `r` and `t_s` after the epoch.
    pub fn density_kg_m3(&self, t_s: f64, r: &V3) -> f64 {
        match self.atmosphere {
            Atmosphere::Constant { density_kg_m3 } => density_kg_m3,
            Atmosphere::Exponential => {
                let (_, h) = self.geodetic(t_s, r);
                exponential_density_kg_m3(h.max(0.0))
            }
            Atmosphere::Nrlmsise00 {
                weather,
                day_of_year0,
                seconds_of_day0,
            } => {
                let theta = self.earth.theta0_rad + self.earth.omega_earth_rad_s * t_s;
                let rb = crate::model::vec3::rot_z(-theta, r);
                let (lat, h) = geodetic(&rb, self.earth.r_eq_km, WGS84_FLATTENING);
                let lon_deg = rb[1].atan2(rb[0]).to_degrees();
                let sod = seconds_of_day0 + t_s;
                let days = (sod / 86400.0).floor();
                let mut doy = day_of_year0 + days as i32;
                // Day-of-year wraps after 365 (the model's annual terms are periodic).
                doy = (doy - 1).rem_euclid(365) + 1;
                let input = nrlmsise00::Input::consistent(
                    doy,
                    sod - days * 86400.0,
                    h.max(0.0),
                    lat.to_degrees(),
                    lon_deg,
                    weather.f107a,
                    weather.f107,
                    nrlmsise00::MagneticActivity::Daily { ap: weather.ap },
                );
                match &self.model {
                    Some(m) => m.gtd7d::<f64>(&input).total_mass,
                    None => nrlmsise00::Model::new().gtd7d::<f64>(&input).total_mass,
                }
            }
        }
    }

    fn geodetic(&self, t_s: f64, r: &V3) -> (f64, f64) {
        let theta = self.earth.theta0_rad + self.earth.omega_earth_rad_s * t_s;
        let rb = crate::model::vec3::rot_z(-theta, r);
        geodetic(&rb, self.earth.r_eq_km, WGS84_FLATTENING)
    }

    /// Velocity the plate meets the air with (km/s).
    pub fn relative_velocity(&self, r: &V3, v: &V3) -> V3 {
        if self.corotating {
            sub(v, &cross(&[0.0, 0.0, self.earth.omega_earth_rad_s], r))
        } else {
            *v
        }
    }
}

impl ForceTerm for Drag {
    fn name(&self) -> &'static str {
        "drag"
    }
    fn acceleration_km_s2(&self, env: &Environment, r: &V3, v: &V3) -> V3 {
        let rho = env
            .density_override_kg_m3
            .unwrap_or_else(|| self.density_kg_m3(env.t_s, r));
        let vrel = self.relative_velocity(r, v);
        super::plate::aero_flat(
            &self.plate,
            &env.normal,
            &vrel,
            rho,
            self.area_to_mass_m2_kg,
        )
    }
}
