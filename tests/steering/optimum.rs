//! The full-dynamics optimum against brute force, the aerodynamic law against the optimum
//! without SRP, and 000's closed forms (ψ_max, eq 27, the orbit-raising limit).

use std::f64::consts::{FRAC_PI_2, PI};

use smartdust::force::plate::{aero_per_q, srp_flat, FreeMolecular};
use smartdust::steering::drag_aware::{
    acceleration_ratio, aero_optimal_normal, orbit_raising_limit_inverse_ratio, psi, psi_max,
    select_regime, RatioBounds, Regime,
};
use smartdust::steering::full_optimum::FullProblem;

use super::{angle, cross, dot, norm, Rng};

/// `λ̂·a` recomputed from the plate functions (independent of the solver's scalar form).
fn objective(
    fm: &FreeMolecular,
    s: &[f64; 3],
    v: &[f64; 3],
    l: &[f64; 3],
    a: f64,
    q: f64,
    n: &[f64; 3],
) -> f64 {
    let srp = srp_flat(a, s, n);
    let aero = aero_per_q(fm, n, v);
    dot(l, &srp) + q * dot(l, &aero)
}

/// Brute force on a (cone, clock) grid about ŝ, then a 100× finer grid about the best.
fn brute(
    fm: &FreeMolecular,
    s: &[f64; 3],
    v: &[f64; 3],
    l: &[f64; 3],
    a: f64,
    q: f64,
) -> ([f64; 3], f64) {
    let e1 = {
        let t = if s[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let c = cross(s, &t);
        let n = norm(&c);
        [c[0] / n, c[1] / n, c[2] / n]
    };
    let e2 = cross(s, &e1);
    let at = |al: f64, de: f64| {
        let (sa, ca) = al.sin_cos();
        let (sd, cd) = de.sin_cos();
        [
            ca * s[0] + sa * (cd * e1[0] + sd * e2[0]),
            ca * s[1] + sa * (cd * e1[1] + sd * e2[1]),
            ca * s[2] + sa * (cd * e1[2] + sd * e2[2]),
        ]
    };
    let (na, nd) = (450, 1800);
    let mut best = (0.0, 0.0, f64::NEG_INFINITY);
    for i in 0..=na {
        let al = FRAC_PI_2 * i as f64 / na as f64;
        for j in 0..nd {
            let de = 2.0 * PI * j as f64 / nd as f64;
            let val = objective(fm, s, v, l, a, q, &at(al, de));
            if val > best.2 {
                best = (al, de, val);
            }
        }
    }
    let (da, dd) = (FRAC_PI_2 / na as f64, 2.0 * PI / nd as f64);
    let (a0, d0) = (best.0, best.1);
    for i in -100..=100 {
        let al = (a0 + da * i as f64 / 100.0).clamp(0.0, FRAC_PI_2);
        for j in -100..=100 {
            let de = d0 + dd * j as f64 / 100.0;
            let val = objective(fm, s, v, l, a, q, &at(al, de));
            if val > best.2 {
                best = (al, de, val);
            }
        }
    }
    (at(best.0, best.1), best.2)
}

#[test]
fn analytic_full_optimum_matches_brute_force() {
    let fm = FreeMolecular::SEED000;
    let mut rng = Rng::new(77);
    let mut max_angle = 0.0f64;
    let mut ties = 0;
    let mut lower_peaks = 0;
    for case in 0..40 {
        let s = rng.unit();
        let v = rng.unit();
        let l = rng.unit();
        let ratio = 10f64.powf(rng.range(-1.5, 1.8));
        let q = 1.0;
        let a = ratio * fm.c_d_face_on();
        let p = FullProblem::new(&s, &v, &l, a, q, fm).unwrap();
        let sol = p.solve();
        let n = sol.best.n_hat;
        assert!((norm(&n) - 1.0).abs() < 1e-14 && dot(&n, &s) >= -1e-15);
        let exact = objective(&fm, &s, &v, &l, a, q, &n);
        assert!((exact - sol.best.value).abs() < 1e-12 * (1.0 + exact.abs()));
        let (nb, vb) = brute(&fm, &s, &v, &l, a, q);
        // Never beaten by the brute force (beyond rounding).
        assert!(
            exact >= vb - 1e-12 * (1.0 + vb.abs()),
            "case {case}: {exact} < {vb}"
        );
        // Same normal unless the brute force found a distinct optimum of (nearly) the same
        // value: n̂ and −n̂ have the same aerodynamics, so near the terminator two normals
        // far apart can tie.
        let ang = angle(&n, &nb);
        if ang > 1e-2 && exact - vb < 1e-6 * (1.0 + exact.abs()) {
            ties += 1;
            continue;
        }
        // A far brute-force normal of strictly lower value: its coarse grid picked a
        // neighbouring, lower peak (the exact solution is better, which is what counts).
        if ang >= 2e-3 && exact - vb > 1e-9 * (1.0 + exact.abs()) {
            lower_peaks += 1;
            continue;
        }
        max_angle = max_angle.max(ang);
        assert!(
            ang < 2e-3,
            "case {case}: {:.4}° apart (R = {ratio})",
            ang.to_degrees()
        );
    }
    eprintln!(
        "full optimum vs brute force (0.002° final grid): max angle {:.2e}°, {ties} near-ties, \
         {lower_peaks} brute-force results on a lower peak",
        max_angle.to_degrees()
    );
}

#[test]
fn analytic_aero_law_equals_full_optimum_without_srp() {
    // With a_SRP = 0 the full dynamics is 000 §3.2's problem; the two methods must agree on
    // the objective (the normal is unique only up to the aerodynamic symmetry n̂ ↔ −n̂).
    let fm = FreeMolecular::SEED000;
    let (_, pmax) = psi_max(&fm);
    let mut rng = Rng::new(3);
    for _ in 0..300 {
        let s = rng.unit();
        let v = rng.unit();
        let l = rng.unit();
        let r = rng.unit();
        let aero = aero_optimal_normal(&fm, pmax, &v, &l, &r, &s).unwrap();
        assert!(dot(&aero.n_hat, &s) >= 0.0);
        let full = FullProblem::new(&s, &v, &l, 0.0, 1.0, fm).unwrap().solve();
        let j = objective(&fm, &s, &v, &l, 0.0, 1.0, &aero.n_hat);
        assert!(
            (j - full.best.value).abs() < 1e-12,
            "{j} vs {}",
            full.best.value
        );
        if aero.edge_on {
            assert!(dot(&aero.n_hat, &v).abs() < 1e-12 && j.abs() < 1e-12);
        }
    }
}

#[test]
fn analytic_psi_max_and_ratio() {
    let fm = FreeMolecular::SEED000;
    let (z, p) = psi_max(&fm);
    // ψ_max is the maximum of ψ(ζ) (eq 20) on a 1e-5 rad grid.
    let brute = (0..157_080)
        .map(|k| psi(&fm, k as f64 * 1e-5))
        .fold(0.0, f64::max);
    assert!((p - brute).abs() < 1e-10 && p >= brute);
    assert!(z > 0.0 && z < FRAC_PI_2);
    eprintln!(
        "psi_max = {:.6}° at zeta = {:.6}°",
        p.to_degrees(),
        z.to_degrees()
    );
    // Eq 27 as printed: R = (S/c) (2/(ρ v²)) / [2 − σ_N (1 − V_R)], with a_c = 2S/(cσ).
    let (s_w, c) = (1367.0, 299_792_458.0);
    let (rho, v, am) = (3e-13, 7.5, 20.0);
    let a_c_km_s2 = 2.0 * s_w / c * am * 1e-3;
    let r = acceleration_ratio(&fm, a_c_km_s2, rho, v, am);
    let printed = s_w / c * 2.0 / (rho * (v * 1e3).powi(2)) / (2.0 - 0.8 * (1.0 - 0.05));
    assert!((r - printed).abs() < 1e-12 * printed);
    let b = RatioBounds::SEMI_MAJOR_AXIS;
    assert_eq!(select_regime(100.0, &b, true), Regime::Srp);
    assert_eq!(select_regime(1.0, &b, true), Regime::Full);
    assert_eq!(select_regime(0.1, &b, true), Regime::Aero);
    assert_eq!(select_regime(100.0, &b, false), Regime::Aero);
    assert!(RatioBounds::new(2.0, 1.0)
        .unwrap_err()
        .to_string()
        .starts_with("control.r_max"));
}

#[test]
fn analytic_orbit_raising_impossible_above_inverse_ratio_1_55() {
    // Closed form 1/R* = [2 − σ_N(1 − V_R)]/σ_T = 1.55 (000 §4.4.1 reads 1.54 off its grid);
    // the exact optimum for λ̂ = v̂ is positive somewhere below it and never above it.
    let fm = FreeMolecular::SEED000;
    let inv = orbit_raising_limit_inverse_ratio(&fm);
    assert!((inv - 1.55).abs() < 1e-14, "{inv}");
    let v = [1.0, 0.0, 0.0];
    let best_over_geometry = |inv_r: f64| {
        let a = fm.c_d_face_on() / inv_r;
        (0..=180)
            .map(|k| {
                let eta = PI * k as f64 / 180.0; // Sun direction at η from the flow
                let s = [eta.cos(), eta.sin(), 0.0];
                FullProblem::new(&s, &v, &v, a, 1.0, fm)
                    .unwrap()
                    .solve()
                    .best
                    .value
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(best_over_geometry(inv * 0.95) > 0.0);
    assert!(best_over_geometry(inv * 1.01) <= 1e-15);
    assert!(best_over_geometry(inv * 1.5) <= 1e-15);
}
