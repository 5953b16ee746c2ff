//! The mass state: Tsiolkovsky on a circular orbit, the propellant event, and the state
//! unchanged without a mass model.

use std::sync::Arc;

use smartdust::engine::run::{run, RunSettings};
use smartdust::engine::system::{MassModel, StateForm};
use smartdust::force::attitude::{Attitude, AttitudeLaw};
use smartdust::force::shadow::ShadowModel;
use smartdust::force::Environment;
use smartdust::model::vec3::{dot, norm, unit, V3};
use smartdust::ode::{Adams, OdeSystem, Options};
use smartdust::steering::sep::{Sep, SepDirection, G0_M_S2};

use crate::engine::{system, Fixed, MU};

/// Sail face-on, engine along the velocity.
#[derive(Debug)]
struct AlongVelocity;

impl AttitudeLaw for AlongVelocity {
    fn name(&self) -> &'static str {
        "along_velocity"
    }
    fn normal(&self, _env: &Environment, s_hat: &V3, _r: &V3, _v: &V3) -> V3 {
        *s_hat
    }
    fn steer(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> (V3, Option<V3>) {
        (self.normal(env, s_hat, r, v), Some(unit(v)))
    }
}

fn geo() -> (V3, V3) {
    let a: f64 = 42164.0;
    ([a, 0.0, 0.0], [0.0, (MU / a).sqrt(), 0.0])
}

fn far_sun() -> Box<Fixed> {
    Box::new(Fixed {
        sun: [-1.496e8, 0.0, 0.0],
        moon: [0.0, 3.844e5, 0.0],
    })
}

fn settings(days: f64) -> RunSettings {
    RunSettings {
        duration_s: days * 86_400.0,
        sample_every: 3600.0,
        averaging: None,
        shadow_max_check_s: 600.0,
    }
}

fn a_of(r: &V3, v: &V3) -> f64 {
    1.0 / (2.0 / norm(r) - dot(v, v) / MU)
}

#[test]
fn analytic_sep_tsiolkovsky_on_a_circular_orbit() {
    // Tangential thrust T/m on a circular orbit: da/dt = 2 a^{3/2} μ^{-1/2} T/m, so
    // d(a^{-1/2})/dt = −μ^{-1/2} T/m, and with ṁ = −T/(I_sp g0) (eq 19) the integral of
    // T/m is I_sp g0 ln(m0/m): a^{-1/2} = a0^{-1/2} − μ^{-1/2} I_sp g0 ln(m0/m).
    // Error model: the thrust excites e ≈ (T/m)/(n v) = 4.5e-6, which moves the
    // osculating v off √(μ/a) by O(e): |Δa| error ≲ 2 e Δa = 2e-5 km on Δa = 2.4 km.
    let (m0, thrust_mn, isp) = (1000.0, 1.0, 4000.0);
    for form in [StateForm::Cartesian, StateForm::MeoeTime] {
        let mut sys = system(
            form,
            vec![],
            far_sun(),
            Attitude::Law(Arc::new(AlongVelocity)),
            ShadowModel::None,
        );
        sys.add_mass(MassModel {
            reference_kg: m0,
            initial_kg: m0,
            dry_kg: 900.0,
            sep: Some(Sep::new(thrust_mn, Some(isp), SepDirection::Primer).unwrap()),
        });
        assert_eq!(sys.dim(), 7);
        let (r0, v0) = geo();
        let mut st = Adams::new(Options {
            rtol: 1e-11,
            atol: 1e-12,
            ..Options::default()
        })
        .unwrap();
        let res = run(&mut st, &mut sys, &r0, &v0, &settings(1.0), &mut |_| {}).unwrap();
        let m = res.last.mass_kg.unwrap();
        let t = res.last.t_s;
        // Eq 19 is linear in time while thrusting: exact to round-off.
        let mdot = -thrust_mn * 1e-3 / (isp * G0_M_S2);
        assert!(((m - m0) - mdot * t).abs() < 1e-9, "{form:?}: {m}");
        let a0 = a_of(&r0, &v0);
        let a = a_of(&res.last.r_km, &res.last.v_km_s);
        let c = isp * G0_M_S2 * 1e-3; // km/s
        let inv = a0.powf(-0.5) - c * (m0 / m).ln() / MU.sqrt();
        let a_pred = inv.powi(-2);
        assert!(a - a0 > 2.3, "{form:?}: Δa = {}", a - a0);
        assert!(
            (a - a_pred).abs() < 2e-4,
            "{form:?}: a {a}, predicted {a_pred}"
        );
        assert_eq!(res.propellant_out_s, None);
    }
}

#[test]
fn analytic_propellant_event_switches_the_thrust_off() {
    // 1 mN at I_sp 100 s burns 1.0197e-6 kg/s: 0.05 kg lasts 49033 s. After that the
    // orbit is Keplerian (no other force): a stays where it was.
    let (m0, thrust_mn, isp, prop) = (100.0, 1.0, 100.0, 0.05);
    let mut sys = system(
        StateForm::MeoeTime,
        vec![],
        far_sun(),
        Attitude::Law(Arc::new(AlongVelocity)),
        ShadowModel::None,
    );
    sys.add_mass(MassModel {
        reference_kg: m0,
        initial_kg: m0,
        dry_kg: m0 - prop,
        sep: Some(Sep::new(thrust_mn, Some(isp), SepDirection::Primer).unwrap()),
    });
    let (r0, v0) = geo();
    let mut st = Adams::new(Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Options::default()
    })
    .unwrap();
    let res = run(&mut st, &mut sys, &r0, &v0, &settings(1.0), &mut |_| {}).unwrap();
    let t_star = prop / (thrust_mn * 1e-3 / (isp * G0_M_S2));
    let t_out = res.propellant_out_s.expect("the propellant event");
    // Located on the interpolant of a linear function: to the event tolerance.
    assert!((t_out - t_star).abs() < 1e-3, "{t_out} vs {t_star}");
    let m_end = res.last.mass_kg.unwrap();
    assert!((m_end - (m0 - prop)).abs() < 1e-9, "{m_end}");
    assert!(!sys.thrust_on);
    // After the burn: a constant along the samples (two-body motion, relative 1e-9).
    let after: Vec<f64> = res
        .samples
        .iter()
        .filter(|s| s.t_s > t_out + 1.0)
        .map(|s| a_of(&s.r_km, &s.v_km_s))
        .collect();
    assert!(after.len() > 5);
    let a_end = a_of(&res.last.r_km, &res.last.v_km_s);
    for a in &after {
        assert!((a - a_end).abs() < 1e-9 * a_end, "{a} vs {a_end}");
    }
    assert!(a_end > a_of(&r0, &v0) + 10.0);
}

#[test]
fn regress_no_mass_model_keeps_six_states_and_unit_ratio() {
    let sys = system(
        StateForm::MeoeTime,
        vec![],
        far_sun(),
        Attitude::SunPointing,
        ShadowModel::None,
    );
    assert_eq!(sys.dim(), 6);
    let (r0, v0) = geo();
    let (_, y) = sys.initial(0.0, &r0, &v0);
    assert_eq!(y.len(), 6);
    let s = sys.snapshot(0.0, &y);
    assert_eq!(s.mass_kg, None);
    let env = sys.environment(&s);
    assert_eq!(env.mass_ratio, 1.0);
    assert_eq!(env.sep_accel_km_s2, 0.0);
    assert_eq!(env.thrust_dir, None);
}
