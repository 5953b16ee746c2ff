//! Force terms against theory and against independent forms of the same quantity.

use super::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use smartdust::force::drag::{exponential_density_kg_m3, exponential_layers, PlateAero};
use smartdust::force::gravity::{
    j2_nodal_rate_rad_s, sun_synchronous_inclination_rad, Degree2, Zonal, SIDEREAL_YEAR_RATE_RAD_S,
};
use smartdust::force::third_body::{battin, direct};
use smartdust::model::kepler::{self, Keplerian};
use smartdust::model::vec3::{norm, sub};

fn runner() -> TestRunner {
    TestRunner::new_with_rng(
        Config::with_cases(200),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[9; 32]),
    )
}

#[test]
fn analytic_third_body_battin_equals_direct_difference() {
    let worst = std::cell::Cell::new([0.0f64; 2]);
    runner()
        .run(
            &(
                6600.0..450_000.0f64,
                -1.0..1.0f64,
                0.0..std::f64::consts::TAU,
                -1.0..1.0f64,
                0.0..std::f64::consts::TAU,
                0usize..2,
            ),
            |(r, cz, lon, dz, dlon, body)| {
                let d = if body == 0 { 1.496e8 } else { 3.84e5 };
                if body == 1 && (r - d).abs() < 5e4 {
                    return Ok(());
                }
                let sz = (1.0 - cz * cz).sqrt();
                let rv = [r * sz * lon.cos(), r * sz * lon.sin(), r * cz];
                let sd = (1.0 - dz * dz).sqrt();
                let dv = [d * sd * dlon.cos(), d * sd * dlon.sin(), d * dz];
                let mu = if body == 0 { 1.327e11 } else { 4902.8 };
                let a = battin(mu, &rv, &dv);
                let b = direct(mu, &rv, &dv);
                let e = norm(&sub(&a, &b)) / norm(&b);
                let mut w = worst.get();
                w[body] = w[body].max(e);
                worst.set(w);
                // The direct difference itself loses digits as d/r grows: eps·(d/r)².
                let bound = 1e-14 * (1.0 + (d / r).powi(2)).min(1e6);
                prop_assert!(e < bound.max(1e-12), "{e:e} at r = {r}, body {body}");
                Ok(())
            },
        )
        .unwrap();
    let w = worst.get();
    println!(
        "worst relative difference: Sun {:.2e}, Moon {:.2e}",
        w[0], w[1]
    );
}

#[test]
fn fd_degree2_acceleration_is_the_gradient_of_its_potential() {
    let f = Degree2 {
        mu_km3_s2: MU,
        r_eq_km: RE,
        c20: -1.08262617385222e-3,
        c22: 1.57461532572292e-6,
        s22: -9.03872789196567e-7,
        theta0_rad: 1.1,
        omega_earth_rad_s: 7.292115e-5,
    };
    for (r, t) in [
        ([42164.0, 100.0, 50.0], 0.0),
        ([3000.0, -6000.0, 2500.0], 5000.0),
    ] {
        let a = f.accel(t, &r);
        for k in 0..3 {
            let h = 1e-2;
            let mut rp = r;
            let mut rm = r;
            rp[k] += h;
            rm[k] -= h;
            let g = (f.potential(t, &rp) - f.potential(t, &rm)) / (2.0 * h);
            assert!(
                (g - a[k]).abs() < 1e-7 * norm(&a),
                "{k}: {g:e} vs {:e}",
                a[k]
            );
        }
    }
    // With C22 = S22 = 0 it is the J2 term.
    let z = Zonal {
        mu_km3_s2: MU,
        r_eq_km: RE,
        j2: 1.08262617385222e-3,
        j3: 0.0,
    };
    let d0 = Degree2 {
        c22: 0.0,
        s22: 0.0,
        ..f
    };
    let r = [5000.0, 3000.0, 4000.0];
    assert!(norm(&sub(&d0.accel(10.0, &r), &z.accel(&r))) < 1e-15 * norm(&z.accel(&r)) + 1e-22);
}

#[test]
fn analytic_j2_secular_nodal_rate_matches_theory() {
    let j2 = 1.08262617385222e-3;
    let k0 = Keplerian {
        a_km: 7200.0,
        e: 0.001,
        i_rad: 50f64.to_radians(),
        raan_rad: 0.0,
        argp_rad: 0.0,
        nu_rad: 0.0,
    };
    let (r0, v0) = kepler::to_cartesian(&k0, MU);
    let zonal = Zonal {
        mu_km3_s2: MU,
        r_eq_km: RE,
        j2,
        j3: 0.0,
    };
    let mut sys = system(
        StateForm::Cartesian,
        vec![Box::new(zonal)],
        Box::new(Fixed {
            sun: [1.5e8, 0.0, 0.0],
            moon: [4e5, 0.0, 0.0],
        }),
        Attitude::SunPointing,
        ShadowModel::None,
    );
    // Sample the node once per revolution at equal argument of latitude (ascending
    // node crossings are where the short-period terms repeat).
    let days = 10.0;
    let res = fly(&mut sys, &r0, &v0, days, 1e-12, false);
    let k1 = kepler::from_cartesian(&res.last.r_km, &res.last.v_km_s, MU);
    let mut draan = k1.raan_rad - k0.raan_rad;
    if draan > std::f64::consts::PI {
        draan -= std::f64::consts::TAU;
    }
    let theory = j2_nodal_rate_rad_s(k0.a_km, k0.e, k0.i_rad, MU, RE, j2) * days * 86400.0;
    let err = (draan - theory).abs() / theory.abs();
    println!(
        "ΔΩ over 10 d: {:.6}° vs theory {:.6}° ({err:.2e} relative)",
        draan.to_degrees(),
        theory.to_degrees()
    );
    // Short-period J2 terms in the osculating Ω at the end and the mean-vs-osculating
    // semi-major axis make the comparison good to O(J2) of the total, not better.
    assert!(err < 5e-3);
}

#[test]
fn paper_sso_inclinations_of_000_from_its_printed_constants() {
    let mu = 398600.4415;
    let re = 6378.1363;
    let j2 = 1.082626925639e-3;
    for (h, printed) in [
        (714.9999, 98.2489),
        (530.0, 97.5158),
        (580.0, 97.7090),
        (750.0, 98.3933),
    ] {
        let a = if h > 714.0 && h < 716.0 {
            7093.1363
        } else {
            re + h
        };
        let i = sun_synchronous_inclination_rad(a, 0.0, mu, re, j2, SIDEREAL_YEAR_RATE_RAD_S)
            .unwrap()
            .to_degrees();
        println!("h = {h} km: {i:.6}° (printed {printed}°)");
        assert!((i - printed).abs() < 1e-4, "{i} vs {printed}");
    }
}

#[test]
fn fd_drag_through_the_engine_matches_eq_12_and_specular_limit() {
    // The drag term is the laws' plate model (000 eqs 12–14); here: its derivatives by
    // central differences, the specular limit, and the direction convention of eq (4).
    let p = PlateAero {
        sigma_n: 0.8,
        sigma_t: 0.8,
        v_r: 0.05,
    };
    for zeta in [0.1f64, 0.4, 0.9, 1.3] {
        let h = 1e-5;
        let fd_d = (p.c_d((zeta + h).cos()) - p.c_d((zeta - h).cos())) / (2.0 * h);
        let fd_l = (p.c_l(zeta + h) - p.c_l(zeta - h)) / (2.0 * h);
        assert!((fd_d - p.c_d_prime(zeta)).abs() < 1e-8, "{zeta}: {fd_d}");
        assert!((fd_l - p.c_l_prime(zeta)).abs() < 1e-8, "{zeta}: {fd_l}");
    }
    let s = PlateAero {
        sigma_n: 0.0,
        sigma_t: 0.0,
        v_r: 0.05,
    };
    assert!((s.c_d(0.6f64.cos()) - 4.0 * 0.6f64.cos().powi(3)).abs() < 1e-14);
    assert!((s.c_l(0.6) - 4.0 * 0.6f64.cos().powi(2) * 0.6f64.sin()).abs() < 1e-14);
    // Eq 12 through the engine's drag term: drag along −v̂, lift on the side of −n̂_⊥.
    let n = [0.6f64.cos(), 0.6f64.sin(), 0.0];
    let a = smartdust::force::plate::aero_flat(&p, &n, &[7.5, 0.0, 0.0], 1e-12, 10.0);
    let q = 0.5 * 1e-12 * 7500.0 * 7500.0 * 10.0 * 1e-3;
    assert!((a[0] + q * p.c_d(0.6f64.cos())).abs() < 1e-12 * q);
    assert!((a[1] + q * p.c_l(0.6)).abs() < 1e-12 * q);
}

#[test]
fn analytic_exponential_atmosphere_is_continuous_across_its_layers() {
    let layers = exponential_layers();
    for w in layers.windows(2) {
        let below = w[0].1 * (-(w[1].0 - w[0].0) / w[0].2).exp();
        let rel = (below / w[1].1 - 1.0).abs();
        assert!(
            rel < 0.02,
            "layer at {} km: {below:e} vs {:e}",
            w[1].0,
            w[1].1
        );
    }
    assert!((exponential_density_kg_m3(400.0) - 3.725e-12).abs() < 1e-20);
}

#[test]
fn regress_nrlmsise00_reference_case_through_the_crate() {
    // The model's published case (day 172, 29000 s UT, 400 km, 60° N, 70° W, F10.7 150,
    // Ap 4): total mass density 2.400e-12 kg/m³ (gtd7d).
    let m = nrlmsise00::Model::new();
    let out = m.gtd7d::<f64>(&nrlmsise00::Input::consistent(
        172,
        29000.0,
        400.0,
        60.0,
        -70.0,
        150.0,
        150.0,
        nrlmsise00::MagneticActivity::Daily { ap: 4.0 },
    ));
    assert!((out.total_mass - 2.400e-12).abs() < 0.001e-12);
}
