//! With only the Sun-pointing SPSD thrust, in the ecliptic, with 002's idealised Sun
//! (fixed distance, uniform motion, parallax neglected), the 3D engine flies the same
//! revolution as the planar exact ν-form of seed 002.

use super::*;
use smartdust::case::Units;
use smartdust::constants::{OMEGA_SUN_RAD_S, R_EARTH_KM};
use smartdust::force::ephemeris::UniformCircular;
use smartdust::force::sail::SpsdThrust;
use smartdust::model::kepler::{self, Keplerian};
use smartdust::model::vec3::rot_x;
use smartdust::model::Dynamics;
use smartdust::ode::Adams;
use smartdust::propagate::{fly as fly_planar, Scaled, SwitchingLaw};
use smartdust::thrust::Spsd;

#[test]
fn analytic_engine_reproduces_the_planar_exact_nu_form_revolution_of_seed_002() {
    let a0 = 17.0 * R_EARTH_KM;
    let e0 = 12.0 / 34.0;
    let a_mm_s2 = 0.0794 * 1.8;
    let units = Units::new(a0, MU);
    let scaled = Scaled {
        dynamics: Dynamics::Exact,
        e0,
        om: units.rate_from_rad_s(OMEGA_SUN_RAD_S),
        units,
        day_s: 86400.0,
    };
    let spsd = Spsd {
        n: 1.8,
        a_pmin: units.accel_from_mm_s2(0.0794),
    };
    // ECS on for the whole revolution.
    let law = SwitchingLaw::from_degrees(1, &[]).unwrap();
    let mut adams = Adams::new(Options::with_tol(1e-13)).unwrap();
    let planar = fly_planar(&mut adams, &scaled, spsd, &law).unwrap();
    let t_f_s = planar.x_f[3] * units.t_s;

    let eps = 23.439291f64.to_radians();
    let eph = UniformCircular {
        sun_distance_km: 1.495978707e8,
        sun_rate_rad_s: OMEGA_SUN_RAD_S,
        sun_lon0_rad: 0.0,
        moon_distance_km: UniformCircular::MOON_DISTANCE_KM,
        moon_rate_rad_s: UniformCircular::MOON_RATE_RAD_S,
        moon_lon0_rad: 0.0,
        obliquity_rad: eps,
    };
    let thrust = SpsdThrust {
        a_km_s2: a_mm_s2 * 1e-6,
        distance_scaling: false,
        au_km: 1.495978707e8,
        parallel_rays: true,
    };
    // Perigee on the Sun line (ω = 0, ν = 0), orbit in the ecliptic.
    let k0 = Keplerian {
        a_km: a0,
        e: e0,
        i_rad: 0.0,
        raan_rad: 0.0,
        argp_rad: 0.0,
        nu_rad: 0.0,
    };
    let (r_ecl, v_ecl) = kepler::to_cartesian(&k0, MU);
    let (r0, v0) = (rot_x(eps, &r_ecl), rot_x(eps, &v_ecl));
    for form in [
        StateForm::Cartesian,
        StateForm::MeoeTime,
        StateForm::MeoeLongitude,
    ] {
        let mut sys = system(
            form,
            vec![Box::new(thrust)],
            Box::new(eph),
            Attitude::SunPointing,
            ShadowModel::None,
        );
        sys.parallel_rays = true;
        let res = fly(&mut sys, &r0, &v0, t_f_s / 86400.0, 1e-13, false);
        let (r1, v1) = (rot_x(-eps, &res.last.r_km), rot_x(-eps, &res.last.v_km_s));
        let k1 = kepler::from_cartesian(&r1, &v1, MU);
        let mut w = k1.argp_rad;
        if w > std::f64::consts::PI {
            w -= std::f64::consts::TAU;
        }
        let mut nu = k1.nu_rad;
        if nu > std::f64::consts::PI {
            nu -= std::f64::consts::TAU;
        }
        let da = k1.a_km / a0 - planar.x_f[0];
        let de = k1.e - planar.x_f[1];
        let dw = w - planar.x_f[2];
        println!(
            "{}: Δ(a/a0) {da:.2e}, Δe {de:.2e}, Δω {dw:.2e} rad, ν_f {nu:.2e} rad (planar t_f {:.6} d, ω_f {:.6}°)",
            form.name(),
            t_f_s / 86400.0,
            planar.x_f[2].to_degrees()
        );
        assert!(da.abs() < 1e-9 && de.abs() < 1e-9 && dw.abs() < 1e-9 && (nu - 0.0).abs() < 1e-8);
        assert!(k1.i_rad < 1e-12);
    }
}
