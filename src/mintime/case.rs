//! A minimum-time case file: a 3D case of `smartdust fly` ([`crate::fly::case`]) whose
//! `[problem]` table names the minimum-time problem (issue 11). The model sections are
//! validated by the fly loader and then checked against what the minimum-time OCP models
//! (001's force model, [`super::forces`]); `[problem]` is read here, unknown keys refused.
//!
//! ```toml
//! [problem]
//! kind = "min_time_deorbit"        # 001 eq 43
//! e_max = 0.003                    # e_f ≤ e_max (the disk f² + g² ≤ e_max²)
//! rp_raise_km = 250.0              # r_p,f ≥ r_GEO + rp_raise_km
//! raise_bound = "perigee"          # perigee: r_p,f = p_f/(1 + e_f) (001 eq 43e, eq 47)
//!                                  # | semi_latus_rectum: p_f (001 eq 48, the bound 001
//!                                  # gave GPOPS-II)
//! steering = "in_plane"            # in_plane (001 eqs 51–52) | unrestricted
//! start_area_to_mass_m2_kg = 30.0  # the homotopy's first A/m (default: the sail's)
//! first_stage = "revolutions"      # revolutions (walk L_f) | raise (walk δ, jump folds)
//!                                  # | averaged (the averaged BVP, then the full one)
//! eclipse_route = "auto"           # auto | depth | smoothed | scale: how the averaged
//!                                  # route brings the eclipses in (super::route)
//! max_wall_s = 3600.0              # wall-time budget of the continuation
//! rtol = 1e-11                     # integration tolerance of every flight
//! tol_residual = 1e-8              # scaled shooting residual
//! max_days = 150.0                 # longest transfer (ephemeris table span)
//! ```

use serde::Deserialize;

use super::cold::{DeorbitCase, FirstStage};
use super::deorbit::Targets;
use super::forces::{seed001, Terms};
use super::ocp::Steering;
use super::route::EclipseRoute;
use crate::error::CaseError;
use crate::fly::case::{CaseFrame, FlyCase, Gravity, SailModel};
use crate::force::shadow::ShadowModel;
use crate::model::meoe::from_keplerian;

/// `[problem]` of a minimum-time deorbit case.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DeorbitTable {
    kind: String,
    e_max: Option<f64>,
    rp_raise_km: Option<f64>,
    raise_bound: Option<String>,
    steering: Option<String>,
    start_area_to_mass_m2_kg: Option<f64>,
    max_wall_s: Option<f64>,
    rtol: Option<f64>,
    tol_residual: Option<f64>,
    max_days: Option<f64>,
    first_stage: Option<String>,
    eclipse_route: Option<String>,
}

/// The `[problem] kind` of a case, when it is a minimum-time one.
pub fn min_time_kind(fc: &FlyCase) -> Option<String> {
    let kind = fc.problem.as_ref()?.get("kind")?.as_str()?;
    kind.starts_with("min_time").then(|| kind.to_string())
}

fn in_range(field: &str, v: f64, lo: f64, hi: f64, bound: &str) -> Result<f64, CaseError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(CaseError::bounds(field, v, bound))
    }
}

/// `problem.steering`: `in_plane` (001 eqs 51–52, the default) or `unrestricted`.
fn steering_of(s: Option<&str>) -> Result<Steering, CaseError> {
    match s.unwrap_or("in_plane") {
        "in_plane" => Ok(Steering::InPlane),
        "unrestricted" => Ok(Steering::Unrestricted),
        s => Err(CaseError::invalid(
            "problem.steering",
            format!("{s:?}: must be in_plane or unrestricted"),
        )),
    }
}

/// The budget and tolerances every minimum-time `[problem]` takes.
struct Budget {
    max_wall_s: f64,
    rtol: f64,
    tol: f64,
    max_days: f64,
}

fn budget_of(
    max_wall_s: Option<f64>,
    rtol: Option<f64>,
    tol_residual: Option<f64>,
    max_days: Option<f64>,
) -> Result<Budget, CaseError> {
    Ok(Budget {
        max_wall_s: in_range(
            "problem.max_wall_s",
            max_wall_s.unwrap_or(3600.0),
            1.0,
            1e6,
            "in [1, 1e6] s",
        )?,
        rtol: in_range(
            "problem.rtol",
            rtol.unwrap_or(1e-11),
            1e-13,
            1e-6,
            "in [1e-13, 1e-6]",
        )?,
        tol: in_range(
            "problem.tol_residual",
            tol_residual.unwrap_or(1e-8),
            1e-12,
            1e-3,
            "in [1e-12, 1e-3]",
        )?,
        max_days: in_range(
            "problem.max_days",
            max_days.unwrap_or(150.0),
            1.0,
            400.0,
            "in [1, 400] days",
        )?,
    })
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

/// Checks that the fly case's model is the one the minimum-time OCP implements and returns
/// its force terms.
fn terms_of(fc: &FlyCase) -> Result<Terms, CaseError> {
    let c = &fc.constants;
    let seed = [
        ("mu_km3_s2", c.mu_km3_s2, seed001::MU_EARTH_KM3_S2),
        ("r_earth_km", c.r_earth_km, seed001::R_EARTH_KM),
        ("c20", c.c20, seed001::C20),
        ("c22", c.c22, seed001::C22),
        ("s22", c.s22, seed001::S22),
        (
            "solar_constant_w_m2",
            c.solar_constant_w_m2,
            seed001::TSI_W_M2,
        ),
        ("au_km", c.au_km, seed001::AU_KM),
        ("mu_sun_km3_s2", c.mu_sun_km3_s2, seed001::MU_SUN_KM3_S2),
        ("mu_moon_km3_s2", c.mu_moon_km3_s2, seed001::MU_MOON_KM3_S2),
        ("r_sun_km", c.r_sun_km, seed001::R_SUN_KM),
    ];
    for (key, v, want) in seed {
        if !same(v, want) {
            return Err(CaseError::invalid(
                format!("constants.{key}"),
                format!(
                    "{v} differs from seed 001's {want}: the minimum-time model uses 001's Appendix A constants (preset = \"seed001\", no overrides)"
                ),
            ));
        }
    }
    if !same(c.omega_earth_rad_s, seed001::omega_earth_rad_s()) {
        return Err(CaseError::invalid(
            "constants.omega_earth_rad_s",
            "the minimum-time model uses seed 001's sidereal day",
        ));
    }
    let degree2 = match fc.gravity {
        Gravity::Degree2 => true,
        Gravity::PointMass => false,
        Gravity::Zonal { .. } => {
            return Err(CaseError::invalid(
                "forces.gravity",
                "the minimum-time model has point_mass or degree2 (001 eq 4), not j2",
            ))
        }
    };
    if fc.drag.is_some() {
        return Err(CaseError::invalid(
            "forces.drag",
            "must be \"none\" for a minimum-time GEO case",
        ));
    }
    if fc.frame != CaseFrame::Eme2000 {
        return Err(CaseError::invalid(
            "orbit.frame",
            "must be \"eme2000\" for a minimum-time case",
        ));
    }
    if !matches!(fc.sail, SailModel::IdealFlat { .. }) || !fc.distance_scaling || fc.parallel_rays {
        return Err(CaseError::invalid(
            "sail.model",
            "a minimum-time case needs model = \"ideal_flat\" with distance_scaling = true (001 eq 10)",
        ));
    }
    let shadow = match fc.shadow {
        ShadowModel::None => false,
        ShadowModel::ConicalPenumbraAsUmbra => true,
        _ => return Err(CaseError::invalid(
            "shadow.model",
            "the minimum-time model has \"none\" or \"conical_penumbra_as_umbra\" (001 eqs 33–35)",
        )),
    };
    Ok(Terms {
        degree2,
        sun: fc.sun,
        moon: fc.moon,
        shadow,
    })
}

/// The deorbit problem of a fly case whose `[problem] kind = "min_time_deorbit"`: from
/// 001's initial state `[r_GEO, 0, 0, 0, 0, t = 0]` (the `[orbit]` must be GEO within
/// 1 km, circular and equatorial; its true longitude is `L₀`).
///
/// # Errors
/// [`CaseError`] naming the field and the bound.
pub fn deorbit_case(fc: &FlyCase) -> Result<DeorbitCase, CaseError> {
    let raw = fc
        .problem
        .clone()
        .ok_or_else(|| CaseError::invalid("problem", "missing"))?;
    let t: DeorbitTable = raw.try_into().map_err(|e: toml::de::Error| {
        CaseError::invalid("problem", e.message().replace('\n', " "))
    })?;
    if t.kind != "min_time_deorbit" {
        return Err(CaseError::invalid(
            "problem.kind",
            format!("{:?}: only \"min_time_deorbit\" is solved so far", t.kind),
        ));
    }
    let terms = terms_of(fc)?;
    let am = fc
        .area_to_mass_m2_kg
        .ok_or_else(|| CaseError::invalid("sail.area_to_mass_m2_kg", "missing"))?;
    let am = in_range("sail.area_to_mass_m2_kg", am, 0.05, 200.0, "in [0.05, 200]")?;
    let k = &fc.elements;
    let m = from_keplerian(k);
    if (k.a_km - seed001::r_geo_km()).abs() > 1.0 || k.e > 1e-6 || k.i_rad.abs() > 1e-6 {
        return Err(CaseError::invalid(
            "orbit",
            format!(
                "the deorbit starts from GEO: a_km = {:.5} (±1 km), e = 0, i_deg = 0",
                seed001::r_geo_km()
            ),
        ));
    }
    let steering = steering_of(t.steering.as_deref())?;
    let e_max = in_range(
        "problem.e_max",
        t.e_max.unwrap_or(0.003),
        1e-5,
        0.1,
        "in [1e-5, 0.1]",
    )?;
    let raise = in_range(
        "problem.rp_raise_km",
        t.rp_raise_km.unwrap_or(250.0),
        2.0,
        2000.0,
        "in [2, 2000] km",
    )?;
    // `kappa` in `r_p = p/(1 + κe)`: 1 bounds the perigee, 0 the semi-latus rectum.
    let kappa = match t.raise_bound.as_deref().unwrap_or("perigee") {
        "perigee" => 1.0,
        "semi_latus_rectum" => 0.0,
        s => {
            return Err(CaseError::invalid(
                "problem.raise_bound",
                format!("{s:?}: must be perigee or semi_latus_rectum"),
            ))
        }
    };
    let mut case = DeorbitCase::seed001(fc.epoch, am, terms, m.l_rad);
    case.steering = steering;
    case.targets = Targets {
        e_max,
        rp_min_km: seed001::r_geo_km() + raise,
        kappa,
    };
    case.start_area_to_mass_m2_kg = in_range(
        "problem.start_area_to_mass_m2_kg",
        t.start_area_to_mass_m2_kg.unwrap_or(am),
        am,
        200.0,
        "in [sail.area_to_mass_m2_kg, 200]",
    )?;
    case.first_stage = match t.first_stage.as_deref().unwrap_or("revolutions") {
        "revolutions" => FirstStage::Revolutions,
        "raise" => FirstStage::Raise,
        "averaged" => FirstStage::Averaged,
        s => {
            return Err(CaseError::invalid(
                "problem.first_stage",
                format!("{s:?}: must be revolutions, raise or averaged"),
            ))
        }
    };
    let route = t.eclipse_route.as_deref().unwrap_or("auto");
    case.eclipse_route = EclipseRoute::parse(route).ok_or_else(|| {
        CaseError::invalid(
            "problem.eclipse_route",
            format!("{route:?}: must be auto, depth, smoothed or scale"),
        )
    })?;
    let b = budget_of(t.max_wall_s, t.rtol, t.tol_residual, t.max_days)?;
    (case.max_wall_s, case.rtol, case.tol, case.max_days) =
        (b.max_wall_s, b.rtol, b.tol, b.max_days);
    Ok(case)
}

/// `[problem]` of a minimum-time rendezvous case (001 eq 59):
///
/// ```toml
/// [problem]
/// kind = "min_time_phasing"
/// phi0_deg = 90.0        # initial phase φ₀ (sail minus slot, Earth-fixed longitude)
/// e_max_km = 200.0       # e_f ≤ e_max_km / r_GEO
/// i_max_deg = 15.0       # i_f ≤ i_max_deg
/// phi_tol_deg = 1.0      # |φ_f| ≤ phi_tol_deg
/// steering = "in_plane"
/// max_wall_s = 3600.0
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhasingTable {
    kind: String,
    phi0_deg: f64,
    e_max_km: Option<f64>,
    i_max_deg: Option<f64>,
    phi_tol_deg: Option<f64>,
    steering: Option<String>,
    max_wall_s: Option<f64>,
    rtol: Option<f64>,
    tol_residual: Option<f64>,
    max_days: Option<f64>,
}

/// The rendezvous problem of a fly case whose `[problem] kind = "min_time_phasing"`: from
/// the circular equatorial `[orbit]` (`a_km` is `r₀`, within [r_GEO + 10, r_GEO + 2000]
/// km; its true longitude is `L₀`) to `a_f = r_GEO` with the slot at `φ(t₀) = φ₀`.
///
/// # Errors
/// [`CaseError`] naming the field and the bound.
pub fn phasing_case(fc: &FlyCase) -> Result<super::phasing_cold::PhasingCase, CaseError> {
    let raw = fc
        .problem
        .clone()
        .ok_or_else(|| CaseError::invalid("problem", "missing"))?;
    let t: PhasingTable = raw.try_into().map_err(|e: toml::de::Error| {
        CaseError::invalid("problem", e.message().replace('\n', " "))
    })?;
    if t.kind != "min_time_phasing" {
        return Err(CaseError::invalid(
            "problem.kind",
            format!("{:?}: expected \"min_time_phasing\"", t.kind),
        ));
    }
    let terms = terms_of(fc)?;
    let am = fc
        .area_to_mass_m2_kg
        .ok_or_else(|| CaseError::invalid("sail.area_to_mass_m2_kg", "missing"))?;
    let am = in_range("sail.area_to_mass_m2_kg", am, 0.05, 200.0, "in [0.05, 200]")?;
    let r_geo = seed001::r_geo_km();
    let k = &fc.elements;
    if k.e > 1e-6 || k.i_rad.abs() > 1e-6 {
        return Err(CaseError::invalid(
            "orbit",
            "the rendezvous starts from a circular equatorial orbit: e = 0, i_deg = 0",
        ));
    }
    let r0 = in_range(
        "orbit.a_km",
        k.a_km,
        r_geo + 10.0,
        r_geo + 2000.0,
        &format!(
            "in [{:.3}, {:.3}] km (r_GEO + 10 … 2000 km)",
            r_geo + 10.0,
            r_geo + 2000.0
        ),
    )?;
    let phi0 = in_range("problem.phi0_deg", t.phi0_deg, 0.0, 360.0, "in [0, 360)")?;
    if phi0 >= 360.0 {
        return Err(CaseError::bounds("problem.phi0_deg", phi0, "in [0, 360)"));
    }
    let mut case =
        super::phasing_cold::PhasingCase::seed001(fc.epoch, am, terms, phi0.to_radians());
    case.l0_rad = from_keplerian(k).l_rad;
    case.r0_km = r0;
    case.steering = steering_of(t.steering.as_deref())?;
    case.e_max = in_range(
        "problem.e_max_km",
        t.e_max_km.unwrap_or(200.0),
        1.0,
        2000.0,
        "in [1, 2000] km",
    )? / r_geo;
    case.i_max_rad = in_range(
        "problem.i_max_deg",
        t.i_max_deg.unwrap_or(15.0),
        0.1,
        90.0,
        "in [0.1, 90]",
    )?
    .to_radians();
    case.phi_tol_rad = in_range(
        "problem.phi_tol_deg",
        t.phi_tol_deg.unwrap_or(1.0),
        1e-3,
        90.0,
        "in [0.001, 90]",
    )?
    .to_radians();
    let b = budget_of(t.max_wall_s, t.rtol, t.tol_residual, t.max_days)?;
    (case.max_wall_s, case.rtol, case.tol, case.max_days) =
        (b.max_wall_s, b.rtol, b.tol, b.max_days);
    Ok(case)
}
