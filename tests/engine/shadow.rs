//! Shadow events: closed-form GEO eclipse durations for every model, and the location of
//! entries and exits against the root of the event function on the exact Kepler orbit.

use super::*;
use smartdust::force::shadow::{self, visible_fraction};
use smartdust::model::kepler;

const D_SUN: f64 = 1.495978707e8;

/// Half-angle θ (rad, from the anti-Sun axis) at which a circular orbit of radius `r` in
/// the Sun's plane meets the boundary of `model`'s shadow (`umbra` for the conical umbra).
fn boundary_angle(model: ShadowModel, umbra: bool, r: f64) -> f64 {
    let rad = radii();
    let (rs, re) = (rad.sun_km, rad.earth_km);
    // Radius of the shadow at axial distance x behind the Earth.
    let radius = |x: f64| -> f64 {
        match model {
            ShadowModel::Cylindrical => re,
            ShadowModel::Segment => (D_SUN + x) * (re / D_SUN).asin().tan(),
            _ if umbra => {
                let apex = D_SUN * re / (rs - re);
                (apex - x) * ((rs - re) / D_SUN).asin().tan()
            }
            _ => {
                let apex = D_SUN * re / (rs + re);
                (apex + x) * ((rs + re) / D_SUN).asin().tan()
            }
        }
    };
    // sin θ = R_sh(x)/r with x = r cos θ: the closed form 2·asin(R_sh/r)/n at the
    // self-consistent R_sh.
    let mut th = (re / r).asin();
    for _ in 0..60 {
        th = (radius(r * th.cos()) / r).asin();
    }
    th
}

#[test]
fn analytic_longest_geo_eclipse_matches_closed_form_for_every_model() {
    let r = 42164.1696;
    let n = kepler::mean_motion(r, MU);
    // Sun fixed along +x in the orbit plane: every revolution has the longest eclipse.
    for (model, umbra_too) in [
        (ShadowModel::Cylindrical, false),
        (ShadowModel::ConicalPenumbraAsUmbra, false),
        (ShadowModel::Conical, true),
        (ShadowModel::Segment, false),
    ] {
        let mut sys = system(
            StateForm::Cartesian,
            vec![],
            Box::new(Fixed {
                sun: [D_SUN, 0.0, 0.0],
                moon: [0.0, 0.0, 4e5],
            }),
            Attitude::SunPointing,
            model,
        );
        let v = (MU / r).sqrt();
        let res = fly(&mut sys, &[r, 0.0, 0.0], &[0.0, v, 0.0], 3.0, 1e-12, false);
        let theory = 2.0 * boundary_angle(model, false, r) / n;
        assert!(res.eclipses.len() >= 2);
        for e in &res.eclipses {
            let dur = e.exit_s.unwrap() - e.entry_s;
            println!(
                "{}: {:.6} s vs closed form {:.6} s",
                model.name(),
                dur,
                theory
            );
            assert!(
                (dur - theory).abs() < 1e-3,
                "{} {dur} {theory}",
                model.name()
            );
        }
        if umbra_too {
            let th_u = boundary_angle(model, true, r);
            let th_p = boundary_angle(model, false, r);
            println!(
                "conical: umbra {:.3} s, penumbra {:.3} s",
                2.0 * th_u / n,
                (th_p - th_u) / n
            );
            assert!(sys.radii.sun_km > 0.0 && th_u < th_p);
        }
    }
}

#[test]
fn analytic_entry_exit_located_within_a_millisecond_of_the_exact_root() {
    // Inclined circular orbit under point-mass gravity: the exact position is Kepler's,
    // so the event function's root can be bracketed independently of the integrator.
    let r = 42164.1696;
    let n = kepler::mean_motion(r, MU);
    let inc: f64 = 0.15;
    let sun = [D_SUN * 0.99, D_SUN * 0.1, 0.02 * D_SUN];
    let pos = |t: f64| {
        let (s, c) = (n * t).sin_cos();
        [r * c, r * s * inc.cos(), r * s * inc.sin()]
    };
    for model in [
        ShadowModel::Conical,
        ShadowModel::Cylindrical,
        ShadowModel::Segment,
    ] {
        for dop in [false, true] {
            let mut sys = system(
                StateForm::MeoeTime,
                vec![],
                Box::new(Fixed {
                    sun,
                    moon: [0.0, 0.0, 4e5],
                }),
                Attitude::SunPointing,
                model,
            );
            let v = (MU / r).sqrt();
            let v0 = [0.0, v * inc.cos(), v * inc.sin()];
            let res = fly(&mut sys, &pos(0.0), &v0, 2.0, 1e-12, dop);
            assert!(res.eclipses.len() >= 2, "{}", model.name());
            let g = |t: f64| shadow::function(model, 0, &pos(t), &sun, &[0.0, 0.0, 4e5], &radii());
            let mut worst = 0.0f64;
            for e in &res.eclipses {
                for t in [e.entry_s, e.exit_s.unwrap()] {
                    // Bisection on the exact orbit in [t − 10 s, t + 10 s].
                    let (mut a, mut b) = (t - 10.0, t + 10.0);
                    assert!(g(a) * g(b) < 0.0);
                    for _ in 0..80 {
                        let m = 0.5 * (a + b);
                        if g(a) * g(m) <= 0.0 {
                            b = m;
                        } else {
                            a = m;
                        }
                    }
                    worst = worst.max((0.5 * (a + b) - t).abs());
                }
            }
            println!(
                "{} ({}): worst entry/exit error {:.2e} s",
                model.name(),
                if dop { "DOP853" } else { "Adams" },
                worst
            );
            assert!(worst < 1e-3);
        }
    }
}

#[test]
fn analytic_visible_fraction_limits() {
    let (a, b) = (0.0046, 0.15);
    assert_eq!(visible_fraction(a, b, a + b + 1e-9), 1.0);
    assert_eq!(visible_fraction(a, b, b - a - 1e-9), 0.0);
    // Half-way in angle across the penumbra of a small disk behind a large one: about half.
    let f = visible_fraction(a, b, b);
    assert!((f - 0.5).abs() < 0.02, "{f}");
    // Annular: the fraction left is 1 − (b/a)².
    assert!((visible_fraction(0.01, 0.005, 0.001) - 0.75).abs() < 1e-15);
}
