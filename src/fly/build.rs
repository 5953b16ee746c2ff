//! A validated [`FlyCase`] turned into the engine's pieces: the [`EngineSystem`] with its
//! force terms, the [`RunSettings`], the integrator [`Options`] and the initial state in
//! EME2000, the engine's integration frame.

use super::case::{CaseFrame, DragAtmosphere, FlyCase, Gravity, Integrator, SailModel};
use super::control::LawContext;
use crate::astro::frames::{earth_rotation_angle_rad, OBLIQUITY_J2000_RAD};
use crate::engine::run::{Averaging, RunSettings};
use crate::engine::system::{EngineSystem, StateForm};
use crate::error::CaseError;
use crate::force::drag::{Atmosphere, Drag, EarthRotation, SpaceWeather};
use crate::force::ephemeris::{Analytic, Tabulated};
use crate::force::gravity::{Degree2, Zonal};
use crate::force::sail::{IdealSail, SpsdThrust};
use crate::force::shadow::{Radii, ShadowModel};
use crate::force::third_body::{Body, ThirdBody};
use crate::force::ForceTerm;
use crate::model::kepler::{self, Keplerian};
use crate::model::vec3::{rot_x, V3};
use crate::ode::Options;

/// Everything a run needs.
pub struct FlySetup {
    pub system: EngineSystem,
    pub settings: RunSettings,
    pub options: Options,
    /// Initial state in EME2000.
    pub r0_km: V3,
    pub v0_km_s: V3,
}

/// A vector of the case frame in EME2000.
pub fn to_eme2000(frame: CaseFrame, v: &V3) -> V3 {
    match frame {
        CaseFrame::Eme2000 => *v,
        CaseFrame::EclipticJ2000 => rot_x(OBLIQUITY_J2000_RAD, v),
    }
}

/// An EME2000 vector in the case frame.
pub fn from_eme2000(frame: CaseFrame, v: &V3) -> V3 {
    match frame {
        CaseFrame::Eme2000 => *v,
        CaseFrame::EclipticJ2000 => rot_x(-OBLIQUITY_J2000_RAD, v),
    }
}

/// Osculating elements in the case frame of an EME2000 state.
pub fn elements_in_frame(case: &FlyCase, r_km: &V3, v_km_s: &V3) -> Keplerian {
    kepler::from_cartesian(
        &from_eme2000(case.frame, r_km),
        &from_eme2000(case.frame, v_km_s),
        case.constants.mu_km3_s2,
    )
}

/// Day of year (1–366) and seconds of the UTC day of an epoch.
fn utc_day(epoch: crate::astro::time::Epoch) -> (i32, f64) {
    let (y, m, d, hh, mm, ss, ns) = epoch.to_gregorian_utc();
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let cum = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    let mut doy = cum[(m as usize).clamp(1, 12) - 1] + d as i32;
    if leap && m > 2 {
        doy += 1;
    }
    let sod = hh as f64 * 3600.0 + mm as f64 * 60.0 + ss as f64 + ns as f64 * 1e-9;
    (doy, sod)
}

/// Builds the engine for `case`, flying `days` (the case's unless overridden).
pub fn build(case: &FlyCase, days: f64) -> Result<FlySetup, CaseError> {
    let c = &case.constants;
    let theta0 = earth_rotation_angle_rad(case.epoch);
    let earth = EarthRotation {
        r_eq_km: c.r_earth_km,
        theta0_rad: theta0,
        omega_earth_rad_s: c.omega_earth_rad_s,
    };
    let mut terms: Vec<Box<dyn ForceTerm>> = Vec::new();
    match case.gravity {
        Gravity::PointMass => {}
        Gravity::Zonal { j3 } => terms.push(Box::new(Zonal {
            mu_km3_s2: c.mu_km3_s2,
            r_eq_km: c.r_earth_km,
            j2: c.j2,
            j3: if j3 { c.j3 } else { 0.0 },
        })),
        Gravity::Degree2 => terms.push(Box::new(Degree2 {
            mu_km3_s2: c.mu_km3_s2,
            r_eq_km: c.r_earth_km,
            c20: c.c20,
            c22: c.c22,
            s22: c.s22,
            theta0_rad: theta0,
            omega_earth_rad_s: c.omega_earth_rad_s,
        })),
    }
    if case.sun {
        terms.push(Box::new(ThirdBody {
            body: Body::Sun,
            mu_km3_s2: c.mu_sun_km3_s2,
        }));
    }
    if case.moon {
        terms.push(Box::new(ThirdBody {
            body: Body::Moon,
            mu_km3_s2: c.mu_moon_km3_s2,
        }));
    }
    match case.sail {
        SailModel::None => {}
        SailModel::IdealFlat { a_c_mm_s2 } => terms.push(Box::new(IdealSail {
            a_c_km_s2: a_c_mm_s2 * 1e-6,
            distance_exponent: if case.distance_scaling { 2 } else { 0 },
            au_km: c.au_km,
            parallel_rays: case.parallel_rays,
        })),
        SailModel::Spsd { thrust_mm_s2 } => terms.push(Box::new(SpsdThrust {
            a_km_s2: thrust_mm_s2 * 1e-6,
            distance_scaling: case.distance_scaling,
            au_km: c.au_km,
            parallel_rays: case.parallel_rays,
        })),
    }
    let mut averaging = None;
    let mut law_drag = None;
    if let Some(d) = &case.drag {
        let am = case.area_to_mass_m2_kg.ok_or_else(|| {
            CaseError::invalid(
                "sail.area_to_mass_m2_kg",
                "drag needs the plate's area-to-mass ratio",
            )
        })?;
        let atmosphere = match d.atmosphere {
            DragAtmosphere::Constant { density_kg_m3 } => Atmosphere::Constant { density_kg_m3 },
            DragAtmosphere::Exponential => Atmosphere::Exponential,
            DragAtmosphere::Nrlmsise00 { f107, f107a, ap } => {
                let (doy, sod) = utc_day(case.epoch);
                Atmosphere::Nrlmsise00 {
                    weather: SpaceWeather { f107, f107a, ap },
                    day_of_year0: doy,
                    seconds_of_day0: sod,
                }
            }
        };
        let drag = Drag::new(d.plate, am, atmosphere, earth, d.corotating);
        if let Some((spo, nps)) = d.averaging {
            averaging = Some(Averaging {
                drag: drag.clone(),
                segments_per_orbit: spo,
                nodes_per_segment: nps,
            });
        }
        law_drag = Some(drag.clone());
        terms.push(Box::new(drag));
    }
    let attitude = case.control.attitude(&LawContext {
        constants: c,
        sail: &case.sail,
        distance_exponent: if case.distance_scaling { 2 } else { 0 },
        drag: law_drag.as_ref(),
        drag_spec: case.drag.as_ref(),
        frame: case.frame,
    })?;
    let form = case.run.state_form;
    let mut terminal = case.run.terminal;
    if let Some(t) = case.control.target() {
        let (slot, run_key) = match t.element {
            crate::steering::names::Element::Eccentricity => {
                (&mut terminal.target_e, "run.target_e")
            }
            _ => (&mut terminal.target_a_km, "run.target_a_km"),
        };
        if slot.is_some() {
            return Err(CaseError::invalid(
                format!("control.{}", t.key()),
                format!("{run_key} is set too: give the target once"),
            ));
        }
        *slot = Some(t.value);
    }
    let system = EngineSystem::new(
        form,
        c.mu_km3_s2,
        c.r_earth_km,
        terms,
        // The series tabulated over the run (a day's margin each side for event searches).
        Box::new(Tabulated::new(
            Analytic {
                epoch: case.epoch,
                sun: case.ephemeris,
            },
            -86_400.0,
            days * 86_400.0 + 86_400.0,
        )),
        attitude,
        case.parallel_rays,
        case.shadow,
        Radii {
            earth_km: c.r_earth_km,
            sun_km: c.r_sun_km,
            moon_km: c.r_moon_km,
        },
        terminal,
        0.0,
    );
    let (r, v) = kepler::to_cartesian(&case.elements, c.mu_km3_s2);
    let r0 = to_eme2000(case.frame, &r);
    let v0 = to_eme2000(case.frame, &v);
    // The fastest rate of L (at perigee), to turn time intervals into L intervals.
    let e = case.elements.e.min(0.99);
    let n = kepler::mean_motion(case.elements.a_km, c.mu_km3_s2);
    let l_rate_max = n * (1.0 + e).powi(2) / (1.0 - e * e).powf(1.5);
    let sample_s = case.run.sample_minutes * 60.0;
    let longitude = form == StateForm::MeoeLongitude;
    let dop = case.run.integrator == Integrator::Dop853;
    let shadowed = case.shadow != ShadowModel::None;
    let settings = RunSettings {
        duration_s: days * 86_400.0,
        // In the L form samples are spaced in L at the mean rate.
        sample_every: if longitude { sample_s * n } else { sample_s },
        averaging,
        shadow_max_check_s: if dop { f64::INFINITY } else { case.max_check_s },
    };
    let h_max = if dop && shadowed {
        if longitude {
            case.max_check_s * l_rate_max
        } else {
            case.max_check_s
        }
    } else {
        f64::INFINITY
    };
    let options = Options {
        rtol: case.run.rtol,
        atol: case.run.atol,
        max_steps: case.run.max_steps,
        h_max,
        ..Options::default()
    };
    Ok(FlySetup {
        system,
        settings,
        options,
        r0_km: r0,
        v0_km_s: v0,
    })
}
