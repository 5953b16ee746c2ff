//! 003 Appendix A.2: Macdonald's Earth-escape weights and blend, and the piecewise a/e
//! law's phases on hand-made states.

use smartdust::debris::escape::{macdonald_weights, EscapeBlend};
use smartdust::debris::piecewise::PiecewiseLaw;
use smartdust::force::attitude::AttitudeLaw;
use smartdust::force::Environment;
use smartdust::model::vec3::{dot, norm, V3};
use smartdust::steering::blending::{Piecewise, PiecewiseTolerances};
use smartdust::steering::names::Element;
use smartdust::steering::primers::gradient;
use smartdust::steering::sep::SepDirection;

use crate::engine::MU;

fn unit(v: &V3) -> V3 {
    let n = norm(v);
    [v[0] / n, v[1] / n, v[2] / n]
}

#[test]
fn analytic_macdonald_weights_cross_at_9613_km_and_dominate_as_the_text_says() {
    // W_a = W_rp where 1.1 W_f = ln 2500 (r_p in metres): r_p = 9612.77 km.
    let cross = ((2500f64).ln() / 1.1 + 2.5) * 1e3;
    assert!((cross - 9612.77).abs() < 0.01, "{cross}");
    let (wa, wrp) = macdonald_weights(cross);
    assert!((wa / wrp - 1.0).abs() < 1e-12);
    // By hand at r_p = 5000 km: W_f = 2.5, W_a = e^0.25, W_rp = 2500 e^-2.5.
    let (wa, wrp) = macdonald_weights(5000.0);
    assert!((wa - 0.25f64.exp()).abs() < 1e-15 && (wrp - 2500.0 * (-2.5f64).exp()).abs() < 1e-12);
    // "W_rp completely dominant below 7500 km, W_a above 15000 km".
    let (wa, wrp) = macdonald_weights(7500.0);
    assert!(wrp > 8.0 * wa, "{wa} {wrp}");
    let (wa, wrp) = macdonald_weights(15000.0);
    assert!(wa > 300.0 * wrp, "{wa} {wrp}");
    // At GEO the r_p law is absent in practice.
    let (wa, wrp) = macdonald_weights(42164.0);
    assert!(wrp / wa < 1e-13);
}

#[test]
fn fd_escape_blend_is_the_weighted_sum_of_unit_primers() {
    // An elliptic orbit (a 20000 km, e 0.5: r_p 10000 km, near the crossing) at ν = 60°.
    let (a, e, nu): (f64, f64, f64) = (20000.0, 0.5, 60f64.to_radians());
    let p = a * (1.0 - e * e);
    let rn = p / (1.0 + e * nu.cos());
    let r = [rn * nu.cos(), rn * nu.sin(), 0.0];
    let k = (MU / p).sqrt();
    let v = [-k * nu.sin(), k * (e + nu.cos()), 0.0];
    let law = EscapeBlend { mu_km3_s2: MU };
    let (d, wa, wrp) = law.direction(&r, &v).unwrap();
    let (wa0, wrp0) = macdonald_weights(a * (1.0 - e));
    assert!((wa - wa0).abs() < 1e-12 * wa0 && (wrp - wrp0).abs() < 1e-9 * wrp0);
    // The p/(1+e) form of the r_p primer equals the crate's (1−e)λ_a − aλ_e on a bound orbit.
    let la = unit(&gradient(Element::SemiMajorAxis, &r, &v, MU).unwrap());
    let lrp = unit(&gradient(Element::PerigeeRadius, &r, &v, MU).unwrap());
    let want = unit(&[
        wa * la[0] + wrp * lrp[0],
        wa * la[1] + wrp * lrp[1],
        wa * la[2] + wrp * lrp[2],
    ]);
    for i in 0..3 {
        assert!((d[i] - want[i]).abs() < 1e-12, "{d:?} vs {want:?}");
    }
    // Circular: the r_p primer does not exist; the blend is the a law, v̂.
    let (r0, v0) = ([42164.0, 0.0, 0.0], [0.0, (MU / 42164.0f64).sqrt(), 0.0]);
    let (d0, _, w0) = law.direction(&r0, &v0).unwrap();
    assert_eq!((d0, w0), ([0.0, 1.0, 0.0], 0.0));
}

fn env() -> Environment {
    Environment {
        t_s: 0.0,
        sun_km: [-1.496e8, 0.0, 0.0],
        moon_km: [0.0, 384_400.0, 0.0],
        shadow_factor: 1.0,
        normal: [1.0, 0.0, 0.0],
        density_override_kg_m3: None,
        mass_ratio: 1.0,
        sep_accel_km_s2: 0.0,
        thrust_dir: None,
    }
}

#[test]
fn regress_piecewise_law_steers_a_then_e_then_feathers() {
    // Perigee of an e = 1e-3 orbit on +x, moving +y; sunlight along +x.
    let s_hat = [1.0, 0.0, 0.0];
    let state = |a: f64, e: f64| {
        let rp = a * (1.0 - e);
        ([rp, 0.0, 0.0], [0.0, (MU * (1.0 + e) / rp).sqrt(), 0.0])
    };
    let tol = PiecewiseTolerances::SEED003;
    let (a0, e0) = (42400.0, 1e-3);
    let ctl = Piecewise::new(tol, 42167.0, 0.0, a0, e0).unwrap();
    let law = PiecewiseLaw::new(ctl, MU, SepDirection::Primer);
    // a above its target: the primer is −λ_a (−ŷ), the SEP along it.
    let (r, v) = state(a0, e0);
    let (n, t) = law.steer(&env(), &s_hat, &r, &v);
    let t0 = t.unwrap();
    assert!(
        t0[0].abs() < 1e-15 && (t0[1] + 1.0).abs() < 1e-15 && t0[2].abs() < 1e-15,
        "{t0:?}"
    );
    assert!(n[1] < 0.0 && dot(&n, &s_hat) > 0.0);
    assert_eq!(law.controller().phase, Some(Element::SemiMajorAxis));
    // a within the inner tolerance, e not: the e phase, lowering e (λ_e at perigee is +ŷ,
    // so −ŷ again); one switch.
    let (r, v) = state(42167.05, e0);
    let (_, t) = law.steer(&env(), &s_hat, &r, &v);
    assert_eq!(law.controller().phase, Some(Element::Eccentricity));
    assert_eq!(law.controller().switches, 1);
    let t = t.unwrap();
    assert!(t[1] < -0.999_999, "{t:?}");
    // Both within the outer tolerances once e is inside its inner one: done, feathered.
    let (r, v) = state(42167.5, 5e-6);
    let (n, t) = law.steer(&env(), &s_hat, &r, &v);
    assert_eq!(t, None);
    assert!(dot(&n, &s_hat).abs() < 1e-15);
    assert_eq!(law.controller().phase, None);
    assert_eq!(law.counts(), vec![("piecewise_switches", 2)]);
}
