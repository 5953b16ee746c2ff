//! Keplerian ↔ Cartesian ↔ MEOE, and the three state forms against each other.

use super::*;
use smartdust::force::attitude::AttitudeFrame;
use smartdust::force::drag::{Atmosphere, Drag, EarthRotation, PlateAero};
use smartdust::force::ephemeris::UniformCircular;
use smartdust::force::gravity::{Degree2, Zonal};
use smartdust::force::sail::IdealSail;
use smartdust::force::third_body::{Body, ThirdBody};
use smartdust::model::kepler::{self, Keplerian};
use smartdust::model::meoe;
use smartdust::model::vec3::{cross, dot, norm, sub};

fn rel(a: &V3, b: &V3) -> f64 {
    norm(&sub(a, b)) / norm(b)
}

#[test]
fn analytic_kepler_cartesian_roundtrip_with_singular_cases() {
    let cases = [
        (7000.0, 0.01, 0.9, 1.0, 2.0, 3.0),
        (42164.0, 0.0, 0.1, 1.0, 0.0, 4.0), // circular
        (42164.0, 0.2, 0.0, 0.0, 1.0, 5.0), // equatorial
        (42164.0, 0.0, 0.0, 0.0, 0.0, 6.0), // circular equatorial
        (26000.0, 0.7, 2.0, 5.0, 4.0, 0.3), // retrograde
        (
            7093.1363,
            0.0,
            98.2489f64.to_radians(),
            10.5029f64.to_radians(),
            0.0,
            0.0,
        ),
    ];
    for (a, e, i, raan, argp, nu) in cases {
        let k = Keplerian {
            a_km: a,
            e,
            i_rad: i,
            raan_rad: raan,
            argp_rad: argp,
            nu_rad: nu,
        };
        let (r, v) = kepler::to_cartesian(&k, MU);
        let k2 = kepler::from_cartesian(&r, &v, MU);
        let (r2, v2) = kepler::to_cartesian(&k2, MU);
        assert!(
            rel(&r2, &r) < 1e-12 && rel(&v2, &v) < 1e-12,
            "{k:?} -> {k2:?}"
        );
        assert!((k2.a_km - a).abs() < 1e-8 * a);
        if e > 0.0 && i > 0.0 {
            assert!((k2.raan_rad - raan).abs() < 1e-10 && (k2.argp_rad - argp).abs() < 1e-9);
        }
        if e == 0.0 {
            assert_eq!(k2.argp_rad, 0.0);
        }
        if i == 0.0 {
            assert_eq!(k2.raan_rad, 0.0);
        }
        // Through MEOE.
        let m = meoe::from_cartesian(&r, &v, MU, 0.0);
        let (r3, v3) = meoe::to_cartesian(&m, MU);
        assert!(rel(&r3, &r) < 1e-12 && rel(&v3, &v) < 1e-12, "{m:?}");
        if i < 3.0 {
            let (r4, _) = kepler::to_cartesian(&meoe::to_keplerian(&meoe::from_keplerian(&k)), MU);
            assert!(rel(&r4, &r) < 1e-12);
        }
    }
}

fn geo() -> (V3, V3) {
    kepler::to_cartesian(
        &Keplerian {
            a_km: 42164.1696,
            e: 0.001,
            i_rad: 0.05,
            raan_rad: 0.3,
            argp_rad: 0.2,
            nu_rad: 0.1,
        },
        MU,
    )
}

fn leo() -> (V3, V3) {
    kepler::to_cartesian(
        &Keplerian {
            a_km: 7093.1363,
            e: 0.001,
            i_rad: 98.2489f64.to_radians(),
            raan_rad: 10.5029f64.to_radians(),
            argp_rad: 0.0,
            nu_rad: 0.0,
        },
        MU,
    )
}

#[test]
fn analytic_unforced_meoe_changes_only_l_and_two_body_invariants() {
    let (r0, v0) = geo();
    let eph = || {
        Box::new(Fixed {
            sun: [1.5e8, 0.0, 0.0],
            moon: [4e5, 0.0, 0.0],
        })
    };
    let mut m = system(
        StateForm::MeoeTime,
        vec![],
        eph(),
        Attitude::SunPointing,
        ShadowModel::None,
    );
    let res = fly(&mut m, &r0, &v0, 10.0, 1e-12, false);
    let m0 = meoe::from_cartesian(&r0, &v0, MU, 0.0);
    let m1 = meoe::from_cartesian(&res.last.r_km, &res.last.v_km_s, MU, m0.l_rad);
    for (x0, x1) in m0.to_array()[..5].iter().zip(&m1.to_array()[..5]) {
        assert!(
            (x0 - x1).abs() <= 1e-12 * x0.abs().max(1e-3),
            "{x0} -> {x1}"
        );
    }
    let mut c = system(
        StateForm::Cartesian,
        vec![],
        eph(),
        Attitude::SunPointing,
        ShadowModel::None,
    );
    let res = fly(&mut c, &r0, &v0, 10.0, 1e-12, false);
    let e0 = smartdust::engine::run::energy(&res.initial, MU);
    let e1 = smartdust::engine::run::energy(&res.last, MU);
    let h0 = cross(&r0, &v0);
    let h1 = cross(&res.last.r_km, &res.last.v_km_s);
    println!(
        "energy drift {:e}, h drift {:e}",
        (e1 / e0 - 1.0).abs(),
        rel(&h1, &h0)
    );
    assert!((e1 / e0 - 1.0).abs() < 1e-10);
    assert!(rel(&h1, &h0) < 1e-10);
    // And both agree with Kepler's solution.
    let k0 = kepler::from_cartesian(&r0, &v0, MU);
    let n = kepler::mean_motion(k0.a_km, MU);
    let m_end = kepler::mean_from_true(k0.e, k0.nu_rad) + n * 10.0 * 86400.0;
    let k1 = Keplerian {
        nu_rad: kepler::true_from_mean(k0.e, m_end),
        ..k0
    };
    let (rk, _) = kepler::to_cartesian(&k1, MU);
    println!(
        "Cartesian vs Kepler after 10 d: {:e}",
        rel(&res.last.r_km, &rk)
    );
    assert!(rel(&res.last.r_km, &rk) < 1e-9);
    let _ = dot(&r0, &v0);
}

/// Every force term on (degree-2 field with J3 added, Sun, Moon, sail in a fixed RTN
/// attitude, drag with the exponential atmosphere), conical shadow, moving Sun and Moon.
fn all_forces(form: StateForm) -> EngineSystem {
    let eph = UniformCircular {
        sun_distance_km: 1.496e8,
        sun_rate_rad_s: 1.99e-7,
        sun_lon0_rad: 0.4,
        moon_distance_km: UniformCircular::MOON_DISTANCE_KM,
        moon_rate_rad_s: UniformCircular::MOON_RATE_RAD_S,
        moon_lon0_rad: 1.0,
        obliquity_rad: 23.439291f64.to_radians(),
    };
    let earth = EarthRotation {
        r_eq_km: RE,
        theta0_rad: 0.7,
        omega_earth_rad_s: 7.292115e-5,
    };
    let terms: Vec<Box<dyn ForceTerm>> = vec![
        Box::new(Degree2 {
            mu_km3_s2: MU,
            r_eq_km: RE,
            c20: -1.08262617385222e-3,
            c22: 1.57461532572292e-6,
            s22: -9.03872789196567e-7,
            theta0_rad: 0.7,
            omega_earth_rad_s: 7.292115e-5,
        }),
        Box::new(Zonal {
            mu_km3_s2: MU,
            r_eq_km: RE,
            j2: 0.0,
            j3: -2.5327e-6,
        }),
        Box::new(ThirdBody {
            body: Body::Sun,
            mu_km3_s2: 1.32712440018e11,
        }),
        Box::new(ThirdBody {
            body: Body::Moon,
            mu_km3_s2: 4902.800076,
        }),
        Box::new(IdealSail {
            a_c_km_s2: 0.05e-6,
            distance_exponent: 2,
            au_km: 149_597_870.7,
            parallel_rays: false,
        }),
        Box::new(Drag::new(
            PlateAero {
                sigma_n: 0.8,
                sigma_t: 0.8,
                v_r: 0.05,
            },
            0.01,
            Atmosphere::Exponential,
            earth,
            true,
        )),
    ];
    system(
        form,
        terms,
        Box::new(eph),
        Attitude::Fixed {
            cone_rad: 0.6,
            clock_rad: 1.2,
            frame: AttitudeFrame::Sunlight,
        },
        ShadowModel::Conical,
    )
}

fn compare_forms(r0: &V3, v0: &V3, days: f64, label: &str) {
    let c = fly(
        &mut all_forces(StateForm::Cartesian),
        r0,
        v0,
        days,
        1e-13,
        false,
    );
    let mt = fly(
        &mut all_forces(StateForm::MeoeTime),
        r0,
        v0,
        days,
        1e-13,
        false,
    );
    let ml = fly(
        &mut all_forces(StateForm::MeoeLongitude),
        r0,
        v0,
        days,
        1e-13,
        false,
    );
    let d = fly(
        &mut all_forces(StateForm::Cartesian),
        r0,
        v0,
        days,
        1e-13,
        true,
    );
    let e_t = rel(&mt.last.r_km, &c.last.r_km);
    let e_l = rel(&ml.last.r_km, &c.last.r_km);
    let e_d = rel(&d.last.r_km, &c.last.r_km);
    println!(
        "{label}: MEOE(t) {e_t:.2e}, MEOE(L) {e_l:.2e} (t_end {:.6} s), DOP853 {e_d:.2e}; eclipses {} / {} / {}; rhs {} / {} / {} / dop {}",
        ml.last.t_s,
        c.eclipses.len(),
        mt.eclipses.len(),
        ml.eclipses.len(),
        c.stats.rhs_evals,
        mt.stats.rhs_evals,
        ml.stats.rhs_evals,
        d.stats.rhs_evals
    );
    println!(
        "reflown {} {} {} {}; eclipses {:?} vs {:?}",
        c.reflown_steps,
        mt.reflown_steps,
        ml.reflown_steps,
        d.reflown_steps,
        c.eclipses,
        d.eclipses
    );
    assert!((ml.last.t_s - c.last.t_s).abs() < 1e-6);
    assert!(e_t < 1e-9 && e_l < 1e-9 && e_d < 1e-9);
    assert_eq!(c.eclipses.len(), mt.eclipses.len());
    assert_eq!(c.eclipses.len(), ml.eclipses.len());
}

#[test]
fn analytic_meoe_matches_cartesian_geo_ten_revolutions_every_force() {
    let (r0, v0) = geo();
    compare_forms(&r0, &v0, 10.0 * 0.99727, "GEO");
}

#[test]
fn analytic_meoe_matches_cartesian_leo_ten_revolutions_every_force() {
    let (r0, v0) = leo();
    let period = std::f64::consts::TAU / kepler::mean_motion(7093.1363, MU);
    compare_forms(&r0, &v0, 10.0 * period / 86400.0, "LEO");
}
