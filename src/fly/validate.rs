//! Validation of the `smartdust fly` case tables ([`super::case`]) section by section:
//! each function checks one table and returns its typed part, or a one-line
//! [`CaseError`] naming the field and the bound.

use super::case::{
    CaseFrame, DragAtmosphere, DragSpec, ForcesTable, Gravity, Integrator, OrbitTable, RunSpec,
    RunTable, SailModel, SailTable, ShadowTable,
};
use super::presets::Constants;
use crate::astro::time::Epoch;
use crate::engine::system::{StateForm, Terminal};
use crate::error::CaseError;
use crate::force::gravity::{sun_synchronous_inclination_rad, SIDEREAL_YEAR_RATE_RAD_S};
use crate::force::plate::FreeMolecular;
use crate::force::shadow::ShadowModel;
use crate::model::kepler::Keplerian;

pub(super) fn bad(field: &str, what: impl Into<String>) -> CaseError {
    CaseError::invalid(field, what)
}

pub(super) fn finite(field: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CaseError::bounds(field, v, "finite"))
    }
}

pub(super) fn positive(field: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CaseError::bounds(field, v, "> 0 and finite"))
    }
}

pub(super) fn angle(field: &str, v: Option<f64>) -> Result<f64, CaseError> {
    let x = finite(field, v.unwrap_or(0.0))?;
    if x.abs() > 360.0 {
        return Err(CaseError::bounds(field, x, "in [-360, 360]"));
    }
    Ok(x)
}

pub(super) fn validate_drag(f: &ForcesTable) -> Result<Option<DragSpec>, CaseError> {
    let name = f.drag.as_deref().unwrap_or("none");
    let unused = |key: &str, given: bool, with: &str| -> Result<(), CaseError> {
        if given {
            Err(bad(
                &format!("forces.{key}"),
                format!("is used only with drag = {with} (drag is {name:?})"),
            ))
        } else {
            Ok(())
        }
    };
    if name != "constant" {
        unused("density_kg_m3", f.density_kg_m3.is_some(), "\"constant\"")?;
    }
    if name != "nrlmsise00" {
        unused(
            "f107",
            f.f107.is_some() || f.f107a.is_some() || f.ap.is_some(),
            "\"nrlmsise00\"",
        )?;
    }
    let atmosphere = match name {
        "none" => {
            for (k, g) in [
                ("orbit_averaged_density", f.orbit_averaged_density.is_some()),
                ("sigma_n", f.sigma_n.is_some()),
                ("sigma_t", f.sigma_t.is_some()),
                ("v_r", f.v_r.is_some()),
                ("corotating_atmosphere", f.corotating_atmosphere.is_some()),
            ] {
                unused(k, g, "constant | exponential | nrlmsise00")?;
            }
            return Ok(None);
        }
        "constant" => {
            let rho = f
                .density_kg_m3
                .ok_or_else(|| bad("forces.density_kg_m3", "required with drag = \"constant\""))?;
            DragAtmosphere::Constant {
                density_kg_m3: positive("forces.density_kg_m3", rho)?,
            }
        }
        "exponential" => DragAtmosphere::Exponential,
        "nrlmsise00" => {
            let get = |key: &str, v: Option<f64>| -> Result<f64, CaseError> {
                let field = format!("forces.{key}");
                let x = v.ok_or_else(|| bad(&field, "required with drag = \"nrlmsise00\""))?;
                if !(x.is_finite() && x >= 0.0) {
                    return Err(CaseError::bounds(field, x, ">= 0 and finite"));
                }
                Ok(x)
            };
            DragAtmosphere::Nrlmsise00 {
                f107: get("f107", f.f107)?,
                f107a: get("f107a", f.f107a)?,
                ap: get("ap", f.ap)?,
            }
        }
        other => {
            return Err(bad(
                "forces.drag",
                format!(
                    "unknown drag {other:?}: must be none | constant | exponential | nrlmsise00"
                ),
            ))
        }
    };
    let d = FreeMolecular::SEED000;
    let plate = FreeMolecular::new(
        f.sigma_n.unwrap_or(d.sigma_n),
        f.sigma_t.unwrap_or(d.sigma_t),
        f.v_r.unwrap_or(d.v_r),
    )
    .map_err(|e| match e {
        CaseError::OutOfBounds {
            field,
            value,
            bound,
        } => CaseError::OutOfBounds {
            field: format!("forces.{field}"),
            value,
            bound,
        },
        other => other,
    })?;
    let averaging = if f.orbit_averaged_density.unwrap_or(false) {
        let need = |key: &str, v: Option<usize>| -> Result<usize, CaseError> {
            let field = format!("forces.{key}");
            let n = v.ok_or_else(|| bad(&field, "required with orbit_averaged_density = true"))?;
            if n == 0 || n > 100_000 {
                return Err(CaseError::bounds(field, n as f64, "in 1..=100000"));
            }
            Ok(n)
        };
        let spo = need("segments_per_orbit", f.segments_per_orbit)?;
        let nps = need("nodes_per_segment", f.nodes_per_segment)?;
        if nps < 2 {
            return Err(CaseError::bounds(
                "forces.nodes_per_segment",
                nps as f64,
                ">= 2 (the segment's two ends)",
            ));
        }
        Some((spo, nps))
    } else {
        for (k, g) in [
            ("segments_per_orbit", f.segments_per_orbit.is_some()),
            ("nodes_per_segment", f.nodes_per_segment.is_some()),
        ] {
            if g {
                return Err(bad(
                    &format!("forces.{k}"),
                    "is used only with orbit_averaged_density = true",
                ));
            }
        }
        None
    };
    Ok(Some(DragSpec {
        atmosphere,
        plate,
        corotating: f.corotating_atmosphere.unwrap_or(false),
        averaging,
    }))
}

type SailParts = (SailModel, Option<f64>, bool, bool);

pub(super) fn validate_sail(
    s: &SailTable,
    c: &Constants,
    drag: bool,
) -> Result<SailParts, CaseError> {
    let name = s.model.as_deref().unwrap_or("none");
    if let Some(x) = s.a_c_mm_s2 {
        positive("sail.a_c_mm_s2", x)?;
    }
    if let Some(x) = s.area_to_mass_m2_kg {
        positive("sail.area_to_mass_m2_kg", x)?;
    }
    if s.a_c_mm_s2.is_some() && s.area_to_mass_m2_kg.is_some() {
        return Err(bad(
            "sail.area_to_mass_m2_kg",
            "give a_c_mm_s2 or area_to_mass_m2_kg, not both (the other follows from the solar constant)",
        ));
    }
    let spsd_keys = [
        ("a_pmin_mm_s2", s.a_pmin_mm_s2.is_some()),
        ("n", s.n.is_some()),
        ("ecs_on", s.ecs_on.is_some()),
    ];
    let area_to_mass = s
        .area_to_mass_m2_kg
        .or_else(|| s.a_c_mm_s2.map(|a| c.area_to_mass_of_a_c(a)));
    let model = match name {
        "none" => {
            if s.a_c_mm_s2.is_some() {
                return Err(bad(
                    "sail.a_c_mm_s2",
                    "is used only with model = \"ideal_flat\" (a plate for drag alone takes area_to_mass_m2_kg)",
                ));
            }
            SailModel::None
        }
        "ideal_flat" => {
            let a_c_mm_s2 = match (s.a_c_mm_s2, s.area_to_mass_m2_kg) {
                (Some(a), _) => a,
                (None, Some(am)) => c.a_c_mm_s2_of_area_to_mass(am),
                (None, None) => {
                    return Err(bad(
                        "sail.a_c_mm_s2",
                        "required with model = \"ideal_flat\" (or area_to_mass_m2_kg)",
                    ))
                }
            };
            SailModel::IdealFlat { a_c_mm_s2 }
        }
        "spsd" => {
            if s.a_c_mm_s2.is_some() {
                return Err(bad(
                    "sail.a_c_mm_s2",
                    "is not used with model = \"spsd\" (give a_pmin_mm_s2, n, ecs_on)",
                ));
            }
            let a = s
                .a_pmin_mm_s2
                .ok_or_else(|| bad("sail.a_pmin_mm_s2", "required with model = \"spsd\""))?;
            let a = positive("sail.a_pmin_mm_s2", a)?;
            let n = s.n.unwrap_or(1.0);
            if !(n.is_finite() && n >= 1.0) {
                return Err(CaseError::bounds("sail.n", n, ">= 1 and finite"));
            }
            let on = s.ecs_on.unwrap_or(false);
            SailModel::Spsd {
                thrust_mm_s2: if on { n * a } else { a },
            }
        }
        other => {
            return Err(bad(
                "sail.model",
                format!("unknown sail model {other:?}: must be none | ideal_flat | spsd"),
            ))
        }
    };
    if name != "spsd" {
        if let Some((k, _)) = spsd_keys.iter().find(|(_, g)| *g) {
            return Err(bad(
                &format!("sail.{k}"),
                format!("is used only with model = \"spsd\" (model is {name:?})"),
            ));
        }
    }
    if drag && area_to_mass.is_none() {
        return Err(bad(
            "sail.area_to_mass_m2_kg",
            "drag needs the plate's area-to-mass ratio: give sail.area_to_mass_m2_kg or sail.a_c_mm_s2",
        ));
    }
    Ok((
        model,
        area_to_mass,
        s.distance_scaling.unwrap_or(false),
        s.parallel_rays.unwrap_or(false),
    ))
}

/// A shadow model by name; `field` names the key or flag in errors.
pub fn parse_shadow(field: &str, name: &str) -> Result<ShadowModel, CaseError> {
    Ok(match name {
        "none" => ShadowModel::None,
        "conical" => ShadowModel::Conical,
        "conical_penumbra_as_umbra" => ShadowModel::ConicalPenumbraAsUmbra,
        "cylindrical" => ShadowModel::Cylindrical,
        "segment" => ShadowModel::Segment,
        other => return Err(bad(
            field,
            format!(
                "unknown shadow model {other:?}: must be none | conical | conical_penumbra_as_umbra | cylindrical | segment"
            ),
        )),
    })
}

pub(super) fn validate_shadow(s: &ShadowTable) -> Result<(ShadowModel, f64), CaseError> {
    let model = parse_shadow("shadow.model", s.model.as_deref().unwrap_or("none"))?;
    let minutes = s.max_check_minutes.unwrap_or(10.0);
    if !(minutes.is_finite() && minutes > 0.0 && minutes <= 1440.0) {
        return Err(CaseError::bounds(
            "shadow.max_check_minutes",
            minutes,
            "in (0, 1440]",
        ));
    }
    Ok((model, minutes * 60.0))
}

pub(super) fn validate_orbit(
    o: &OrbitTable,
    c: &Constants,
    epoch: Epoch,
    gravity: Gravity,
) -> Result<(CaseFrame, Keplerian), CaseError> {
    let frame = match o.frame.as_deref().unwrap_or("eme2000") {
        "eme2000" => CaseFrame::Eme2000,
        "ecliptic_j2000" => CaseFrame::EclipticJ2000,
        other => {
            return Err(bad(
                "orbit.frame",
                format!("unknown frame {other:?}: must be eme2000 | ecliptic_j2000"),
            ))
        }
    };
    let re = c.r_earth_km;
    let (a, e, size_field, size_value) = match (o.a_km, o.rp_km, o.ra_km, o.altitude_km) {
        (Some(a), None, None, None) => {
            let a = positive("orbit.a_km", a)?;
            let e = finite("orbit.e", o.e.unwrap_or(0.0))?;
            if !(0.0..1.0).contains(&e) {
                return Err(CaseError::bounds("orbit.e", e, "in [0, 1)"));
            }
            (a, e, "orbit.a_km", a)
        }
        (None, Some(rp), Some(ra), None) => {
            let rp = positive("orbit.rp_km", rp)?;
            let ra = positive("orbit.ra_km", ra)?;
            if ra < rp {
                return Err(CaseError::bounds(
                    "orbit.ra_km",
                    ra,
                    format!(">= orbit.rp_km = {rp}"),
                ));
            }
            if o.e.is_some() {
                return Err(bad(
                    "orbit.e",
                    "follows from rp_km and ra_km: do not give it",
                ));
            }
            (0.5 * (rp + ra), (ra - rp) / (ra + rp), "orbit.rp_km", rp)
        }
        (None, None, None, Some(h)) => {
            let h = finite("orbit.altitude_km", h)?;
            if o.e.is_some_and(|e| e != 0.0) {
                return Err(bad(
                    "orbit.e",
                    "altitude_km gives a circular orbit: e must be 0 or absent",
                ));
            }
            (re + h, 0.0, "orbit.altitude_km", h)
        }
        (None, Some(_), None, None) | (None, None, Some(_), None) => {
            return Err(bad("orbit.rp_km", "rp_km and ra_km go together"))
        }
        _ => {
            return Err(bad(
                "orbit.a_km",
                "give exactly one of a_km (with e), rp_km + ra_km, or altitude_km",
            ))
        }
    };
    let rp = a * (1.0 - e);
    if rp <= re {
        return Err(CaseError::bounds(
            size_field,
            size_value,
            format!(
                "such that the perigee radius (now {rp:.3} km) exceeds R⊕ = {re} km: the perigee is below the surface"
            ),
        ));
    }
    let i_deg = match (o.i_deg, o.sso) {
        (Some(i), None | Some(false)) => {
            let i = finite("orbit.i_deg", i)?;
            if !(0.0..=180.0).contains(&i) {
                return Err(CaseError::bounds("orbit.i_deg", i, "in [0, 180]"));
            }
            i
        }
        (None, Some(true)) => {
            if frame != CaseFrame::Eme2000 {
                return Err(bad("orbit.sso", "needs frame = \"eme2000\" (the equator)"));
            }
            let _ = gravity;
            sun_synchronous_inclination_rad(a, e, c.mu_km3_s2, re, c.j2, SIDEREAL_YEAR_RATE_RAD_S)
                .ok_or_else(|| {
                    CaseError::bounds(
                        size_field,
                        size_value,
                        "low enough for a Sun-synchronous inclination to exist (sso = true)",
                    )
                })?
                .to_degrees()
        }
        (Some(_), Some(true)) => {
            return Err(bad("orbit.sso", "give i_deg or sso = true, not both"))
        }
        (None, _) => return Err(bad("orbit.i_deg", "required (or sso = true)")),
    };
    let raan_deg = match (o.raan_deg, o.ltan_hours) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "orbit.ltan_hours",
                "give raan_deg or ltan_hours, not both",
            ))
        }
        (Some(r), None) => angle("orbit.raan_deg", Some(r))?,
        (None, Some(h)) => {
            if !(h.is_finite() && (0.0..24.0).contains(&h)) {
                return Err(CaseError::bounds("orbit.ltan_hours", h, "in [0, 24)"));
            }
            if frame != CaseFrame::Eme2000 {
                return Err(bad(
                    "orbit.ltan_hours",
                    "needs frame = \"eme2000\" (it is measured from the Sun's right ascension)",
                ));
            }
            ltan_raan_deg(epoch, h)
        }
        (None, None) => 0.0,
    };
    let deg = std::f64::consts::PI / 180.0;
    let elements = Keplerian {
        a_km: a,
        e,
        i_rad: i_deg * deg,
        raan_rad: crate::model::kepler::wrap_tau(raan_deg * deg),
        argp_rad: crate::model::kepler::wrap_tau(angle("orbit.argp_deg", o.argp_deg)? * deg),
        nu_rad: crate::model::kepler::wrap_tau(angle("orbit.nu_deg", o.nu_deg)? * deg),
    };
    Ok((frame, elements))
}

/// RAAN (deg, [0, 360)) of the local time of the ascending node `ltan_hours` at `epoch`:
/// `Ω = α⊙ + 15°/h · (LTAN − 12 h)`, α⊙ the Sun's right ascension (EME2000).
pub fn ltan_raan_deg(epoch: Epoch, ltan_hours: f64) -> f64 {
    let s = crate::astro::ephem::sun_eme2000_km(epoch);
    let ra = s.y.atan2(s.x).to_degrees();
    (ra + 15.0 * (ltan_hours - 12.0)).rem_euclid(360.0)
}

pub(super) fn validate_run(r: &RunTable, c: &Constants) -> Result<RunSpec, CaseError> {
    let days = r.days.unwrap_or(1.0);
    if !(days.is_finite() && days > 0.0 && days <= 36_525.0) {
        return Err(CaseError::bounds("run.days", days, "in (0, 36525]"));
    }
    let state_form = match r.state_form.as_deref().unwrap_or("cartesian") {
        "cartesian" => StateForm::Cartesian,
        "meoe_time" => StateForm::MeoeTime,
        "meoe_longitude" => StateForm::MeoeLongitude,
        other => {
            return Err(bad(
                "run.state_form",
                format!(
                    "unknown state form {other:?}: must be cartesian | meoe_time | meoe_longitude"
                ),
            ))
        }
    };
    let integrator =
        Integrator::parse("run.integrator", r.integrator.as_deref().unwrap_or("adams"))?;
    let rtol = r.rtol.unwrap_or(1e-10);
    if !(rtol.is_finite() && (1e-15..=1e-3).contains(&rtol)) {
        return Err(CaseError::bounds("run.rtol", rtol, "in [1e-15, 1e-3]"));
    }
    let atol = r.atol.unwrap_or(rtol * 1e-3);
    if !(atol.is_finite() && atol > 0.0 && atol <= 1.0) {
        return Err(CaseError::bounds("run.atol", atol, "in (0, 1]"));
    }
    let max_steps = r.max_steps.unwrap_or(50_000_000);
    if max_steps == 0 {
        return Err(CaseError::bounds("run.max_steps", 0.0, ">= 1"));
    }
    let sample_minutes = r.sample_minutes.unwrap_or(60.0);
    if !(sample_minutes.is_finite() && sample_minutes > 0.0) {
        return Err(CaseError::bounds(
            "run.sample_minutes",
            sample_minutes,
            "> 0 and finite",
        ));
    }
    if let Some(a) = r.target_a_km {
        if !(a.is_finite() && a > c.r_earth_km) {
            return Err(CaseError::bounds(
                "run.target_a_km",
                a,
                format!("> R⊕ = {} km", c.r_earth_km),
            ));
        }
    }
    if let Some(e) = r.target_e {
        if !(0.0..1.0).contains(&e) {
            return Err(CaseError::bounds("run.target_e", e, "in [0, 1)"));
        }
    }
    if let Some(rp) = r.target_rp_km {
        if !(rp.is_finite() && rp > c.r_earth_km) {
            return Err(CaseError::bounds(
                "run.target_rp_km",
                rp,
                format!("> R⊕ = {} km", c.r_earth_km),
            ));
        }
    }
    if let Some(e) = r.target_e_max {
        if !(e > 0.0 && e < 1.0) {
            return Err(CaseError::bounds("run.target_e_max", e, "in (0, 1)"));
        }
        if r.target_rp_km.is_none() || r.target_e.is_some() {
            return Err(CaseError::invalid(
                "run.target_e_max",
                "needs run.target_rp_km and no run.target_e (the run stops when r_p ≥ target_rp_km and e ≤ target_e_max)",
            ));
        }
    }
    let reentry = r.reentry_altitude_km.unwrap_or(100.0);
    if !(reentry.is_finite() && reentry >= 0.0) {
        return Err(CaseError::bounds(
            "run.reentry_altitude_km",
            reentry,
            ">= 0 and finite",
        ));
    }
    Ok(RunSpec {
        days,
        state_form,
        integrator,
        rtol,
        atol,
        max_steps,
        sample_minutes,
        terminal: Terminal {
            reentry_altitude_km: Some(reentry),
            escape: r.escape.unwrap_or(true),
            target_a_km: r.target_a_km,
            target_e: r.target_e,
            target_rp_km: r.target_rp_km,
            ..Terminal::default()
        },
        target_e_max: r.target_e_max,
    })
}
