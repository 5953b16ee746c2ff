//! Named constant sets, one per seed, and the `[constants]` table that picks one and
//! overrides single values.
//!
//! Every value carries its unit in its name and its source in [`Preset::constants`]. A
//! case without `[constants]` uses `seed002` (the crate's WGS-84 defaults).

use serde::Deserialize;

use crate::astro::ephem::{AU_KM, EARTH_MOON_MASS_RATIO, MU_EARTH_MOON_KM3_S2, MU_SUN_KM3_S2};
use crate::error::CaseError;

/// Speed of light in vacuum, km/s (SI definition, exact).
pub const SPEED_OF_LIGHT_KM_S: f64 = 299_792.458;

/// IAU 2015 Resolution B3 nominal total solar irradiance, W/m².
pub const TSI_NOMINAL_W_M2: f64 = 1361.0;

pub use crate::constants::{J2_EGM96, R_MOON_KM, R_SUN_NOMINAL_KM};

/// EGM96 J3 (unnormalised, `−C30`) (Lemoine et al. 1998).
pub const J3_EGM96: f64 = -2.532_656_485_33e-6;

/// EGM96 unnormalised C22 and S22: the normalised 2.43914352398e-6 and −1.40016683654e-6
/// (Lemoine et al. 1998) times √(5/12), the values 001 Table A2 prints.
pub const C22_EGM96: f64 = 1.574_615_325_722_92e-6;
pub const S22_EGM96: f64 = -9.038_727_891_965_67e-7;

/// Earth's rotation rate, rad/s (IERS Conventions 2010, §1.2: 7.292115 × 10⁻⁵).
pub const OMEGA_EARTH_IERS_RAD_S: f64 = 7.292_115e-5;

/// The physical constants of a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Constants {
    /// The preset they started from.
    pub preset: &'static str,
    pub mu_km3_s2: f64,
    pub r_earth_km: f64,
    pub j2: f64,
    pub j3: f64,
    /// Unnormalised degree-2 coefficients of 001 eq (4).
    pub c20: f64,
    pub c22: f64,
    pub s22: f64,
    /// Earth's rotation rate, rad/s.
    pub omega_earth_rad_s: f64,
    /// Total solar irradiance at 1 au, W/m² (`P⊙ = TSI / c`).
    pub solar_constant_w_m2: f64,
    pub au_km: f64,
    pub mu_sun_km3_s2: f64,
    pub mu_moon_km3_s2: f64,
    pub r_sun_km: f64,
    pub r_moon_km: f64,
}

impl Constants {
    /// Solar radiation pressure at 1 au, N/m² (`TSI / c`).
    pub fn solar_pressure_n_m2(&self) -> f64 {
        self.solar_constant_w_m2 / (SPEED_OF_LIGHT_KM_S * 1e3)
    }

    /// Characteristic acceleration (mm/s²) of an ideal flat sail of area-to-mass ratio
    /// `am` (m²/kg): `a_c = 2 P⊙ A/m`.
    pub fn a_c_mm_s2_of_area_to_mass(&self, am_m2_kg: f64) -> f64 {
        2.0 * self.solar_pressure_n_m2() * am_m2_kg * 1e3
    }

    /// The inverse of [`Constants::a_c_mm_s2_of_area_to_mass`].
    pub fn area_to_mass_of_a_c(&self, a_c_mm_s2: f64) -> f64 {
        a_c_mm_s2 * 1e-3 / (2.0 * self.solar_pressure_n_m2())
    }
}

/// The seeds' constant sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    Seed000,
    Seed001,
    Seed002,
    Seed003,
}

impl Preset {
    pub const NAMES: &'static str = "seed000 | seed001 | seed002 | seed003";

    /// Parses a preset name; `field` names the key in errors.
    pub fn parse(field: &str, s: &str) -> Result<Self, CaseError> {
        match s {
            "seed000" => Ok(Preset::Seed000),
            "seed001" => Ok(Preset::Seed001),
            "seed002" => Ok(Preset::Seed002),
            "seed003" => Ok(Preset::Seed003),
            other => Err(CaseError::invalid(
                field,
                format!("unknown preset {other:?}: must be one of {}", Self::NAMES),
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Preset::Seed000 => "seed000",
            Preset::Seed001 => "seed001",
            Preset::Seed002 => "seed002",
            Preset::Seed003 => "seed003",
        }
    }

    /// The preset's values. Where a seed prints a constant, it is used as printed (with its
    /// misprints corrected, spec "Misprints"); the others are the crate's defaults, named.
    ///
    /// - `seed000` (§4): μ 398600.4415, R⊕ 6378.1363, J2 1.082626925639e-3, S⊕ 1367 W/m².
    /// - `seed001` (Appendix A): R⊕ 6378.1366, μ 398600.436233, R☾ 1737.4, μ☾ 4902.800076,
    ///   R⊙ 695700, μ⊙ 132712440040.944, AU 149597870.7, TSI 1360.8, c 299792.458 km/s,
    ///   ω⊕ = 2π / 86164.09054 s, C20 −1.08262617385222e-3, C22 1.57461532572292e-6,
    ///   S22 −9.03872789196567e-7 (J2 = −C20).
    /// - `seed002`: WGS-84 R⊕ 6378.137, μ 398600.4418 ([`crate::constants`]); EGM96 J2, J3,
    ///   C22, S22; IAU 2015 TSI 1361 and R⊙; DE421 μ⊙ and μ☾.
    /// - `seed003` (Table 2): μ 398600.441, μ⊙ 1.32712440018e11 (the table's 10²¹ is a
    ///   misprint), μ☾ 4904.8695, R⊕ 6378.1363, R☾ 1737.4; P⊙ = 4.56e-6 N/m² (§III.A), so
    ///   TSI = P⊙·c; J2 is not printed: EGM96's.
    pub fn constants(self) -> Constants {
        let base = Constants {
            preset: self.name(),
            mu_km3_s2: crate::constants::MU_EARTH_KM3_S2,
            r_earth_km: crate::constants::R_EARTH_KM,
            j2: J2_EGM96,
            j3: J3_EGM96,
            c20: -J2_EGM96,
            c22: C22_EGM96,
            s22: S22_EGM96,
            omega_earth_rad_s: OMEGA_EARTH_IERS_RAD_S,
            solar_constant_w_m2: TSI_NOMINAL_W_M2,
            au_km: AU_KM,
            mu_sun_km3_s2: MU_SUN_KM3_S2,
            mu_moon_km3_s2: MU_EARTH_MOON_KM3_S2 / (1.0 + EARTH_MOON_MASS_RATIO),
            r_sun_km: R_SUN_NOMINAL_KM,
            r_moon_km: R_MOON_KM,
        };
        match self {
            Preset::Seed002 => base,
            Preset::Seed000 => Constants {
                mu_km3_s2: 398_600.441_5,
                r_earth_km: 6378.1363,
                j2: 1.082_626_925_639e-3,
                c20: -1.082_626_925_639e-3,
                solar_constant_w_m2: 1367.0,
                ..base
            },
            Preset::Seed001 => Constants {
                mu_km3_s2: 398_600.436_233,
                r_earth_km: 6378.1366,
                j2: 1.082_626_173_852_22e-3,
                j3: 0.0,
                c20: -1.082_626_173_852_22e-3,
                c22: 1.574_615_325_722_92e-6,
                s22: -9.038_727_891_965_67e-7,
                omega_earth_rad_s: std::f64::consts::TAU / 86_164.090_54,
                solar_constant_w_m2: 1360.8,
                au_km: 149_597_870.7,
                mu_sun_km3_s2: 132_712_440_040.944,
                mu_moon_km3_s2: 4902.800076,
                r_sun_km: 695_700.0,
                r_moon_km: 1737.4,
                ..base
            },
            Preset::Seed003 => Constants {
                mu_km3_s2: 398_600.441,
                r_earth_km: 6378.1363,
                mu_sun_km3_s2: 1.327_124_400_18e11,
                mu_moon_km3_s2: 4904.8695,
                r_moon_km: 1737.4,
                solar_constant_w_m2: 4.56e-6 * SPEED_OF_LIGHT_KM_S * 1e3,
                ..base
            },
        }
    }
}

/// `[constants]`: a preset and per-key overrides.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantsTable {
    pub preset: Option<String>,
    pub mu_km3_s2: Option<f64>,
    pub r_earth_km: Option<f64>,
    pub j2: Option<f64>,
    pub j3: Option<f64>,
    pub c20: Option<f64>,
    pub c22: Option<f64>,
    pub s22: Option<f64>,
    pub omega_earth_rad_s: Option<f64>,
    pub solar_constant_w_m2: Option<f64>,
    pub au_km: Option<f64>,
    pub mu_sun_km3_s2: Option<f64>,
    pub mu_moon_km3_s2: Option<f64>,
    pub r_sun_km: Option<f64>,
    pub r_moon_km: Option<f64>,
}

impl ConstantsTable {
    /// The preset's constants with the overrides applied, each checked.
    pub fn resolve(&self) -> Result<Constants, CaseError> {
        let preset = match &self.preset {
            Some(s) => Preset::parse("constants.preset", s)?,
            None => Preset::Seed002,
        };
        let mut c = preset.constants();
        let positive = |field: &str, v: Option<f64>, into: &mut f64| -> Result<(), CaseError> {
            if let Some(x) = v {
                if !(x.is_finite() && x > 0.0) {
                    return Err(CaseError::bounds(
                        format!("constants.{field}"),
                        x,
                        "> 0 and finite",
                    ));
                }
                *into = x;
            }
            Ok(())
        };
        positive("mu_km3_s2", self.mu_km3_s2, &mut c.mu_km3_s2)?;
        positive("r_earth_km", self.r_earth_km, &mut c.r_earth_km)?;
        positive(
            "omega_earth_rad_s",
            self.omega_earth_rad_s,
            &mut c.omega_earth_rad_s,
        )?;
        positive(
            "solar_constant_w_m2",
            self.solar_constant_w_m2,
            &mut c.solar_constant_w_m2,
        )?;
        positive("au_km", self.au_km, &mut c.au_km)?;
        positive("mu_sun_km3_s2", self.mu_sun_km3_s2, &mut c.mu_sun_km3_s2)?;
        positive("mu_moon_km3_s2", self.mu_moon_km3_s2, &mut c.mu_moon_km3_s2)?;
        positive("r_sun_km", self.r_sun_km, &mut c.r_sun_km)?;
        positive("r_moon_km", self.r_moon_km, &mut c.r_moon_km)?;
        let finite = |field: &str, v: Option<f64>, into: &mut f64| -> Result<(), CaseError> {
            if let Some(x) = v {
                if !x.is_finite() || x.abs() > 1e-2 {
                    return Err(CaseError::bounds(
                        format!("constants.{field}"),
                        x,
                        "finite with |value| <= 1e-2 (an unnormalised harmonic)",
                    ));
                }
                *into = x;
            }
            Ok(())
        };
        // J2 and C20 are one coefficient: setting either sets both.
        if let (Some(j2), Some(c20)) = (self.j2, self.c20) {
            if j2 != -c20 {
                return Err(CaseError::invalid(
                    "constants.c20",
                    format!("{c20} contradicts constants.j2 = {j2} (C20 = −J2): give one"),
                ));
            }
        }
        finite("j2", self.j2, &mut c.j2)?;
        finite("c20", self.c20, &mut c.c20)?;
        if self.j2.is_some() {
            c.c20 = -c.j2;
        } else if self.c20.is_some() {
            c.j2 = -c.c20;
        }
        finite("j3", self.j3, &mut c.j3)?;
        finite("c22", self.c22, &mut c.c22)?;
        finite("s22", self.s22, &mut c.s22)?;
        Ok(c)
    }
}
