//! Flat-plate SRP and free-molecular aerodynamics (000 eqs 4, 8–14, 22–23).

use std::f64::consts::FRAC_PI_2;

use smartdust::force::plate::{
    aero_flat, aero_per_q, dynamic_acceleration_km_s2, lift_direction, srp_flat, srp_scale,
    FreeMolecular,
};

use super::{dot, norm, Rng};

#[test]
fn fd_drag_and_lift_coefficient_derivatives() {
    // Eqs 22–23 against fourth-order central differences of eqs 13–14.
    for fm in [
        FreeMolecular::SEED000,
        FreeMolecular::new(1.0, 0.3, 0.1).unwrap(),
        FreeMolecular::new(0.2, 0.9, 0.0).unwrap(),
    ] {
        let h = 1e-3;
        for i in 1..200 {
            let z = FRAC_PI_2 * i as f64 / 200.0;
            let cd = |z: f64| fm.c_d(z.cos());
            let cl = |z: f64| fm.c_l(z);
            let d4 = |f: &dyn Fn(f64) -> f64| {
                (f(z - 2.0 * h) - 8.0 * f(z - h) + 8.0 * f(z + h) - f(z + 2.0 * h)) / (12.0 * h)
            };
            assert!((fm.c_d_prime(z) - d4(&cd)).abs() < 1e-10, "C_D' at {z}");
            assert!((fm.c_l_prime(z) - d4(&cl)).abs() < 1e-10, "C_L' at {z}");
        }
    }
}

#[test]
fn analytic_plate_coefficients_limits() {
    let fm = FreeMolecular::SEED000;
    // Face-on: C_D(0) = 2[2 − σ_N(1 − V_R)], no lift; edge-on: nothing.
    assert!((fm.c_d(1.0) - 2.0 * (2.0 - 0.8 * 0.95)).abs() < 1e-15);
    assert!((fm.c_d_face_on() - fm.c_d(1.0)).abs() < 1e-15);
    assert_eq!(fm.c_l(0.0), 0.0);
    assert_eq!(fm.c_d(0.0), 0.0);
    assert!(fm.c_l(FRAC_PI_2).abs() < 1e-16);
    assert!(FreeMolecular::new(1.2, 0.5, 0.05).is_err());
    assert!(FreeMolecular::new(0.5, -0.1, 0.05).is_err());
    assert!(FreeMolecular::new(0.5, 0.5, 1.0).is_err());
}

#[test]
fn analytic_aero_acceleration_geometry() {
    // The vector form equals q (C_D D̂ + C_L L̂) with eq 4's L̂; n̂ and −n̂ give the same
    // acceleration; n̂·L̂ ≤ 0 for n̂·v̂ ≥ 0; everything lies in the plane of v̂ and n̂.
    let fm = FreeMolecular::SEED000;
    let mut rng = Rng::new(5);
    for _ in 0..1000 {
        let n = rng.unit();
        let v_hat = rng.unit();
        let speed = rng.range(6.0, 8.0);
        let v = [speed * v_hat[0], speed * v_hat[1], speed * v_hat[2]];
        let rho = 10f64.powf(rng.range(-14.0, -10.0));
        let am = rng.range(1.0, 30.0);
        let a = aero_flat(&fm, &n, &v, rho, am);
        let q = dynamic_acceleration_km_s2(rho, speed, am);
        let c = dot(&n, &v_hat);
        let zeta = c.abs().acos();
        let l = lift_direction(&n, &v_hat).unwrap();
        let expect: Vec<f64> = (0..3)
            .map(|k| q * (-fm.c_d(c.abs()) * v_hat[k] + fm.c_l(zeta) * l[k]))
            .collect();
        for k in 0..3 {
            assert!((a[k] - expect[k]).abs() < 1e-12 * q, "{a:?} vs {expect:?}");
        }
        let minus = aero_flat(&fm, &[-n[0], -n[1], -n[2]], &v, rho, am);
        for k in 0..3 {
            assert!((a[k] - minus[k]).abs() < 1e-15 * q);
        }
        if c >= 0.0 {
            assert!(dot(&n, &l) <= 1e-15);
        }
        // Drag never accelerates along the flow.
        assert!(dot(&a, &v_hat) <= 0.0);
        let per_q = aero_per_q(&fm, &n, &v_hat);
        assert!((norm(&per_q) * q - norm(&a)).abs() < 1e-12 * q);
    }
    // q in km/s²: ½ · 1e-12 kg/m³ · (7500 m/s)² · 10 m²/kg = 2.8125e-4 m/s².
    assert!((dynamic_acceleration_km_s2(1e-12, 7.5, 10.0) - 2.8125e-7).abs() < 1e-20);
}

#[test]
fn analytic_srp_flat_plate() {
    let s = [0.0, 1.0, 0.0];
    let mut rng = Rng::new(9);
    for _ in 0..100 {
        let n = rng.unit();
        let a = srp_flat(2.0, &s, &n);
        let c = dot(&n, &s);
        // Magnitude a cos²α, along ±n̂ so that it points away from the Sun.
        assert!((norm(&a) - 2.0 * c * c).abs() < 1e-15);
        assert!(dot(&a, &s) >= 0.0);
    }
    assert!((srp_scale(1.0, 2.0, 2) - 0.25).abs() < 1e-16);
    assert_eq!(srp_scale(1.0, 2.0, 0), 1.0);
}
