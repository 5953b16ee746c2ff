//! The AⁿD law as an engine attitude: weights on a hand-computed state, one-sided goals,
//! and coast dynamics in shadow.

use std::sync::Arc;

use smartdust::debris::law::{BlendedLaw, Goal};
use smartdust::engine::system::StateForm;
use smartdust::force::attitude::Attitude;
use smartdust::force::sail::IdealSail;
use smartdust::force::shadow::ShadowModel;
use smartdust::force::{Environment, ForceTerm};
use smartdust::model::vec3::V3;
use smartdust::steering::blending::DeficitReading;
use smartdust::steering::names::Element;
use smartdust::steering::sep::SepDirection;

use crate::engine::{fly, system, Fixed, MU};

const AU: f64 = 149_597_870.7;
const SUN: V3 = [-AU, 0.0, 0.0];

fn env() -> Environment {
    Environment {
        t_s: 0.0,
        sun_km: SUN,
        moon_km: [0.0, 384_400.0, 0.0],
        shadow_factor: 1.0,
        normal: [1.0, 0.0, 0.0],
        density_override_kg_m3: None,
        mass_ratio: 1.0,
        sep_accel_km_s2: 0.0,
        thrust_dir: None,
    }
}

fn law(goals: Vec<Goal>, a_c: f64) -> BlendedLaw {
    BlendedLaw {
        goals,
        mu_km3_s2: MU,
        a_c_km_s2: a_c,
        distance_exponent: 0,
        au_km: AU,
        parallel_rays: false,
        sep_direction: SepDirection::Primer,
        reading: DeficitReading::TowardsTarget,
    }
}

fn goal(element: Element, target: f64, multiplier: f64) -> Goal {
    Goal {
        element,
        target,
        multiplier,
        one_sided: false,
        start_above: false,
    }
}

/// Perigee of an e = 0.01 orbit on +x, moving along +y, the Sun on −x: sunlight along +x,
/// both primers along ±y (⟂ sunlight).
fn perigee() -> (f64, f64, V3, V3) {
    let (a, e) = (42164.0, 0.01);
    let rp = a * (1.0 - e);
    let vp = (MU * (1.0 + e) / rp).sqrt();
    (a, rp, [rp, 0.0, 0.0], [0.0, vp, 0.0])
}

#[test]
fn analytic_and_weights_of_the_law_at_perigee() {
    let (a, rp, r, v) = perigee();
    let vp = v[1];
    let a_c = 1e-7;
    let l = law(
        vec![
            goal(Element::SemiMajorAxis, a + 100.0, 0.75),
            goal(Element::Eccentricity, 0.0, 1.0),
        ],
        a_c,
    );
    let s_hat = [1.0, 0.0, 0.0];
    let d = l.decide(&env(), &s_hat, &r, &v).unwrap();
    // Both primers ⟂ sunlight: α* = atan(1/√2), cos²α* = 2/3, sin α* = 1/√3 (McInnes).
    let (c2, sa) = (2.0 / 3.0, (1.0f64 / 3.0).sqrt());
    // λ_a = 2a²v/μ ŷ; λ_e = 2 r_p v_p/μ ŷ at perigee (ê = x̂); a is raised (+ŷ), e lowered
    // (−ŷ): each term's own normal gives rate = |λ| a_c cos²α* sin α* towards its target.
    let rate_a = 2.0 * a * a * vp / MU * a_c * c2 * sa;
    let rate_e = 2.0 * rp * vp / MU * a_c * c2 * sa;
    let (t_a, t_e) = (100.0 / rate_a, 0.01 / rate_e);
    let b = &d.blend;
    assert!(
        (b.time_to_target[0] - t_a).abs() < 1e-9 * t_a,
        "{:?}",
        b.time_to_target
    );
    assert!((b.time_to_target[1] - t_e).abs() < 1e-9 * t_e);
    assert_eq!(b.accessibility, vec![1.0, 1.0]);
    let m = t_a.max(t_e);
    let (w_a, w_e) = (0.75 * (1.0 + t_a / m), 1.0 + t_e / m);
    assert!((b.weights[0] - w_a).abs() < 1e-12 && (b.weights[1] - w_e).abs() < 1e-12);
    // λ̂_b ∝ (W_a − W_e) ŷ: e's deficit dominates, the blend lowers e.
    assert!(w_e > w_a);
    let lb = b.direction.unwrap();
    assert!(lb[0].abs() < 1e-15 && (lb[1] + 1.0).abs() < 1e-15);
    assert!((d.normal[0] - c2.sqrt()).abs() < 1e-15 && (d.normal[1] + sa).abs() < 1e-15);
    assert!((d.cone_rad - (0.5f64).sqrt().atan()).abs() < 1e-15);
    assert_eq!(d.thrust_dir, Some(lb));
}

#[test]
fn analytic_one_sided_goal_keeps_its_direction_past_the_target() {
    let (a, _, r, v) = perigee();
    let s_hat = [1.0, 0.0, 0.0];
    // a 100 km above its target, e lowered with M_e = 0.25 (both primers along ±ŷ, both
    // accessibilities 1). Two-sided: a is lowered too (−ŷ), the blend is −ŷ.
    let e_goal = goal(Element::Eccentricity, 0.0, 0.25);
    let two = law(
        vec![goal(Element::SemiMajorAxis, a - 100.0, 1.0), e_goal],
        1e-7,
    );
    let d = two.decide(&env(), &s_hat, &r, &v).unwrap();
    assert!((d.blend.direction.unwrap()[1] + 1.0).abs() < 1e-15);
    // One-sided raise: a counts as met (t = 0, S_def = 0, W_a = M·S_acc = 1) and keeps
    // raising (+ŷ); e has the only deficit (S_def = 1, W_e = 0.25·2 = 0.5): the blend is
    // (1 − 0.5) ŷ / 1.5, i.e. +ŷ.
    let one = law(
        vec![
            Goal {
                one_sided: true,
                ..goal(Element::SemiMajorAxis, a - 100.0, 1.0)
            },
            e_goal,
        ],
        1e-7,
    );
    let d = one.decide(&env(), &s_hat, &r, &v).unwrap();
    assert_eq!(d.blend.time_to_target[0], 0.0);
    assert_eq!(d.blend.weights, vec![1.0, 0.5]);
    assert!((d.blend.direction.unwrap()[1] - 1.0).abs() < 1e-15);
    // Every target met (the one-sided goal alone): nothing to steer for, sail feathered
    // (n̂ ⟂ ŝ), SEP off.
    let met = law(
        vec![Goal {
            one_sided: true,
            ..goal(Element::SemiMajorAxis, a - 100.0, 1.0)
        }],
        1e-7,
    );
    let d = met.decide(&env(), &s_hat, &r, &v).unwrap();
    assert_eq!(d.blend.direction, None);
    assert_eq!(d.thrust_dir, None);
    assert!(d.normal[0].abs() < 1e-15);
}

#[test]
fn regress_law_in_shadow_gives_coast_dynamics() {
    // GEO on the anti-Sun side (+x, Sun on −x, cylindrical shadow): 25 minutes inside the
    // umbra (the crossing lasts ~69 min). The sail's acceleration is exactly zero there,
    // so the flight with sail and law is the flight without a sail, to the last bit.
    let a: f64 = 42164.0;
    let (r0, v0) = ([a, 0.0, 0.0], [0.0, (MU / a).sqrt(), 0.0]);
    let eph = || {
        Box::new(Fixed {
            sun: SUN,
            moon: [0.0, 384_400.0, 0.0],
        })
    };
    let sail: Box<dyn ForceTerm> = Box::new(IdealSail {
        a_c_km_s2: 2e-7,
        distance_exponent: 2,
        au_km: AU,
        parallel_rays: false,
    });
    let blended = law(
        vec![
            goal(Element::SemiMajorAxis, a + 300.0, 0.75),
            goal(Element::Eccentricity, 0.0, 1.0),
        ],
        2e-7,
    );
    let mut with = system(
        StateForm::MeoeTime,
        vec![sail],
        eph(),
        Attitude::Law(Arc::new(blended)),
        ShadowModel::Cylindrical,
    );
    let mut coast = system(
        StateForm::MeoeTime,
        vec![],
        eph(),
        Attitude::SunPointing,
        ShadowModel::Cylindrical,
    );
    let days = 25.0 / 1440.0;
    let rw = fly(&mut with, &r0, &v0, days, 1e-11, false);
    let rc = fly(&mut coast, &r0, &v0, days, 1e-11, false);
    assert_eq!(rw.eclipses.len(), 1);
    assert!(rw.eclipses[0].started_inside && rw.eclipses[0].exit_s.is_none());
    assert_eq!(rw.last.r_km, rc.last.r_km);
    assert_eq!(rw.last.v_km_s, rc.last.v_km_s);
    // Out of the shadow the same law does move the orbit.
    let mut lit = system(
        StateForm::MeoeTime,
        vec![Box::new(IdealSail {
            a_c_km_s2: 2e-7,
            distance_exponent: 2,
            au_km: AU,
            parallel_rays: false,
        })],
        eph(),
        Attitude::Law(Arc::new(law(
            vec![goal(Element::SemiMajorAxis, a + 300.0, 1.0)],
            2e-7,
        ))),
        ShadowModel::Cylindrical,
    );
    let (r1, v1) = ([-a, 0.0, 0.0], [0.0, -(MU / a).sqrt(), 0.0]);
    let rl = fly(&mut lit, &r1, &v1, days, 1e-11, false);
    let a_end = 1.0
        / (2.0 / smartdust::model::vec3::norm(&rl.last.r_km)
            - smartdust::model::vec3::dot(&rl.last.v_km_s, &rl.last.v_km_s) / MU);
    assert!(a_end - a > 0.1, "a rose by {}", a_end - a);
}
