//! The minimum-time GEO OCP of seed 001 (issue 11) checked by machine: the generated MEOE
//! partials against num-dual of the hand-written rates (`ad_*`), the assembled costate
//! right-hand side against num-dual of the whole Hamiltonian and against central
//! differences of the maximised Hamiltonian (`ad_*`, `fd_*`: the envelope theorem), the
//! force terms against the engine's (`regress_*`), the tabulated sky against the series
//! (`analytic_sky_*`), and the shadow jump conditions against the adjoint identity
//! `λ·δy = const` across an eclipse (`fd_jump_*`).

#![allow(clippy::needless_range_loop)]

mod average;
mod cli;
mod depth_arc;
mod entry_end;
mod phasing;
mod refly;
mod smooth;

use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use smartdust::astro::time::parse_epoch_utc;
use smartdust::force::ephemeris::Analytic;
use smartdust::force::Ephemeris;
use smartdust::mintime::flight::{fly, options};
use smartdust::mintime::meoe::{position_and_rtn, rates_longitude};
use smartdust::mintime::{generated, seed001, GeoModel, GeoOcp, Steering, Terms};

const ALL: Terms = Terms {
    degree2: true,
    sun: true,
    moon: true,
    shadow: true,
};

fn model(area_to_mass: f64, terms: Terms) -> GeoModel {
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    GeoModel::seed001(epoch, area_to_mass, terms, 40.0 * 86400.0)
}

fn ocp(steering: Steering) -> GeoOcp {
    GeoOcp {
        model: model(20.0, ALL),
        steering,
    }
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.max(1e-300)
}

/// A state near GEO: p within ±500 km, e ≤ 0.01, i ≤ 3°, t within 30 days.
fn state() -> impl Strategy<Value = ([f64; 6], f64, [f64; 6])> {
    (
        (
            -500.0..500.0f64,
            -0.01..0.01f64,
            -0.01..0.01f64,
            -0.03..0.03f64,
            -0.03..0.03f64,
            0.0..2.6e6f64,
        ),
        0.0..std::f64::consts::TAU,
        (
            -1.0..1.0f64,
            -1e3..1e3f64,
            -1e3..1e3f64,
            -1e3..1e3f64,
            -1e3..1e3f64,
            -1.5..-0.5f64,
        ),
    )
        .prop_map(|((dp, f, g, h, k, t), l, (a, b, c, d, e, lt))| {
            let y = [seed001::r_geo_km() + dp, f, g, h, k, t];
            // Costate magnitudes of a days-scale cost in s: λ_t ~ −1, λ_p ~ s/km.
            let lam = [a * 1e2, b * 1e4, c * 1e4, d * 1e4, e * 1e4, lt];
            (y, l, lam)
        })
}

fn ham_fixed<D: DualNum<f64> + Copy>(
    o: &GeoOcp,
    y: &[D; 6],
    l: D,
    lam: &[f64; 6],
    n: Option<&[f64; 3]>,
) -> D {
    let d = o.model.perturbation(y, l, n);
    let f = rates_longitude(y, l, &d, o.model.mu_km3_s2);
    (0..6).fold(D::zero(), |acc, j| acc + f[j] * lam[j])
}

fn dual_dir(y: &[f64; 6], l: f64, j: usize) -> ([Dual64; 6], Dual64) {
    let yd: [Dual64; 6] =
        std::array::from_fn(|i| Dual64::new(y[i], if i == j { 1.0 } else { 0.0 }));
    (yd, Dual64::new(l, if j == 6 { 1.0 } else { 0.0 }))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn ad_generated_meoe_partials_match_the_handwritten_rates((y, l, lam) in state(), d in (-1e-9..1e-9f64, -1e-9..1e-9f64, -1e-9..1e-9f64)) {
        let mu = seed001::MU_EARTH_KM3_S2;
        let dv = [d.0, d.1, d.2];
        let f = generated::rates(l, &y, &dv, mu);
        let fh = rates_longitude(&y, l, &dv, mu);
        for j in 0..6 {
            prop_assert!(rel(f[j], fh[j], fh[j].abs()) < 1e-12, "rates[{j}] {} vs {}", f[j], fh[j]);
        }
        let h = |yd: &[Dual64; 6], ld: Dual64, dd: &[Dual64; 3]| {
            let f = rates_longitude(yd, ld, dd, mu);
            (0..6).fold(Dual64::from(0.0), |a, j| a + f[j] * lam[j])
        };
        let hy = generated::dh_dy(l, &y, &dv, &lam, mu);
        let hl = generated::dh_dl(l, &y, &dv, &lam, mu);
        let hd = generated::dh_dd(l, &y, &dv, &lam, mu);
        let dd0: [Dual64; 3] = std::array::from_fn(|i| Dual64::from(dv[i]));
        let scale = lam.iter().map(|x| x.abs()).fold(0.0, f64::max) * 1e-5;
        for j in 0..7 {
            let (yd, ld) = dual_dir(&y, l, j);
            let ad = h(&yd, ld, &dd0).eps;
            let gen = if j < 6 { hy[j] } else { hl };
            let sc = if j == 0 { scale / 1e3 } else { scale };
            prop_assert!(rel(gen, ad, ad.abs().max(sc)) < 1e-10, "dH/dy[{j}] {gen} vs AD {ad}");
        }
        let yd0: [Dual64; 6] = std::array::from_fn(|i| Dual64::from(y[i]));
        for j in 0..3 {
            let dd: [Dual64; 3] = std::array::from_fn(|i| Dual64::new(dv[i], if i == j { 1.0 } else { 0.0 }));
            let ad = h(&yd0, Dual64::from(l), &dd).eps;
            prop_assert!(rel(hd[j], ad, ad.abs().max(1.0)) < 1e-10, "dH/dd[{j}] {} vs AD {ad}", hd[j]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn ad_costate_rhs_is_minus_the_gradient_of_the_whole_hamiltonian((y, l, lam) in state(), plane in any::<bool>(), lit in any::<bool>()) {
        let o = ocp(if plane { Steering::InPlane } else { Steering::Unrestricted });
        let e = o.eval(l, &y, &lam, lit).unwrap();
        let scale = e.lam_dot.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for j in 0..6 {
            let (yd, ld) = dual_dir(&y, l, j);
            let ad = -ham_fixed(&o, &yd, ld, &lam, e.n_rtn.as_ref()).eps;
            let sc = if j == 0 { scale * 1e-4 } else { scale * 1e-9 };
            prop_assert!(rel(e.lam_dot[j], ad, ad.abs().max(sc)) < 1e-9, "λ'[{j}] {} vs AD {ad}", e.lam_dot[j]);
        }
    }

    #[test]
    fn fd_costate_rhs_matches_central_differences_of_the_maximised_hamiltonian((y, l, lam) in state(), plane in any::<bool>()) {
        // The sail law is re-optimised at every perturbed state: this checks the envelope
        // theorem (the normal held fixed in λ') as well as the derivatives.
        let o = ocp(if plane { Steering::InPlane } else { Steering::Unrestricted });
        let e = o.eval(l, &y, &lam, true).unwrap();
        let steps = [1e-3, 1e-5, 1e-5, 1e-5, 1e-5, 1.0];
        // H is a sum of terms λ_j·f_j far larger than H itself (2.3e4 against 9.2e3 in a
        // case proptest found); its rounding over a step is of order ε·Σ|λ_j f_j|, so the
        // steps in the MEOE angles are 1e-5 (1e-7 left a rounding error of 1.3e-4 in λ'[3]).
        for (j, (fd, rounding)) in minus_dh_dy_by_differences(&o, l, &y, &lam, &steps).into_iter().enumerate() {
            // Tolerance 1e-5 relative plus the rounding of H over the step; the exact
            // check of the chain rule is the AD test above.
            prop_assert!((e.lam_dot[j] - fd).abs() <= 1e-5 * fd.abs() + rounding,
                "λ'[{j}] {} vs FD {fd} (H {})", e.lam_dot[j], e.h);
        }
    }
}

/// `−∂H/∂y_j` of the maximised `H` (the sail law re-optimised at every perturbed state) by
/// Richardson-extrapolated central differences with `steps[j]`, each with the rounding
/// of `H` over its step, `64 ε Σ|λ_j f_j| / h`.
fn minus_dh_dy_by_differences(
    o: &GeoOcp,
    l: f64,
    y: &[f64; 6],
    lam: &[f64; 6],
    steps: &[f64; 6],
) -> [(f64, f64); 6] {
    let e = o.eval(l, y, lam, true).unwrap();
    let terms: f64 = (0..6).map(|j| (lam[j] * e.f[j]).abs()).sum();
    std::array::from_fn(|j| {
        let h = |s: f64| {
            let mut yp = *y;
            yp[j] += s;
            o.eval(l, &yp, lam, true).unwrap().h
        };
        let hs = steps[j];
        let d1 = (h(hs) - h(-hs)) / (2.0 * hs);
        let d2 = (h(2.0 * hs) - h(-2.0 * hs)) / (4.0 * hs);
        (-(4.0 * d1 - d2) / 3.0, 64.0 * f64::EPSILON * terms / hs)
    })
}

#[test]
fn regress_forces_match_the_engine_terms() {
    use smartdust::force::gravity::Degree2;
    use smartdust::force::shadow::{function, Radii, ShadowModel};
    use smartdust::force::third_body::battin;
    let m = model(1.0, ALL);
    let d2 = Degree2 {
        mu_km3_s2: m.mu_km3_s2,
        r_eq_km: m.r_eq_km,
        c20: m.c20,
        c22: m.c22,
        s22: m.s22,
        theta0_rad: m.theta0_rad,
        omega_earth_rad_s: m.omega_earth_rad_s,
    };
    let radii = Radii {
        earth_km: m.r_eq_km,
        sun_km: m.r_sun_km,
        moon_km: seed001::R_MOON_KM,
    };
    for (i, l) in [0.3, 1.9, 3.1, 4.4, 6.0].iter().enumerate() {
        let y = [
            42164.0 + 100.0 * i as f64,
            0.002,
            -0.001,
            0.01,
            -0.02,
            1e5 * i as f64,
        ];
        let (r, _) = position_and_rtn(&y, *l);
        let t = y[5];
        let a = m.degree2(t, &r);
        let b = d2.accel(t, &r);
        for j in 0..3 {
            assert!(
                (a[j] - b[j]).abs() < 1e-13 * 1e-8 + 1e-12 * b[j].abs(),
                "degree2 {a:?} vs {b:?}"
            );
        }
        let sun = m.sky.sun(t);
        let (p, q) = (
            smartdust::mintime::forces::battin(m.mu_sun_km3_s2, &r, &sun),
            battin(m.mu_sun_km3_s2, &r, &sun),
        );
        for j in 0..3 {
            assert!(
                (p[j] - q[j]).abs() <= 1e-12 * q[j].abs() + 1e-25,
                "battin {p:?} vs {q:?}"
            );
        }
        let moon = m.sky.moon(t);
        let s0 = m.shadow_function(&y, *l);
        let s1 = function(
            ShadowModel::ConicalPenumbraAsUmbra,
            0,
            &r,
            &sun,
            &moon,
            &radii,
        );
        assert!((s0 - s1).abs() < 1e-12, "shadow {s0} vs {s1}");
    }
}

#[test]
fn analytic_sky_table_matches_the_series_and_its_rate() {
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let eph = Analytic::new(epoch);
    let m = model(1.0, ALL);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..200 {
        // Mid-node points are the worst case of the interpolant.
        let t = (k as f64 + 0.5) * 3600.0 * 4.3;
        let (s, mo) = (m.sky.sun(t), m.sky.moon(t));
        let (s0, m0) = (eph.sun_km(t), eph.moon_km(t));
        let ds = (0..3).map(|j| (s[j] - s0[j]).powi(2)).sum::<f64>().sqrt();
        let dm = (0..3).map(|j| (mo[j] - m0[j]).powi(2)).sum::<f64>().sqrt();
        // Rate of the interpolant (num-dual) against a central difference of the series.
        let md = m.sky.moon(Dual64::new(t, 1.0));
        let (mp, mm) = (eph.moon_km(t + 30.0), eph.moon_km(t - 30.0));
        let dv = (0..3)
            .map(|j| (md[j].eps - (mp[j] - mm[j]) / 60.0).powi(2))
            .sum::<f64>()
            .sqrt();
        worst = (worst.0.max(ds), worst.1.max(dm), worst.2.max(dv));
    }
    // Sun within 1 m, Moon within 10 m, Moon velocity within 1e-7 km/s (of ~1 km/s).
    assert!(
        worst.0 < 1e-3 && worst.1 < 1e-2 && worst.2 < 1e-7,
        "{worst:?}"
    );
}

/// The adjoint identity: along an extremal, `λ(L)·δy(L)` is constant for any first-order
/// variation `δy` of the start (the control's own variation contributes `∂H/∂n̂·δn̂ = 0`
/// where the law maximises `H`). Across a shadow boundary it holds only with the right
/// jump `λ⁺ = λ⁻ + π ∂S/∂y`: this flies through two eclipses and compares
/// `λ(L₀)·δy₀` with `λ(L_f)·δy(L_f)` by central differences.
#[test]
fn fd_jump_conditions_keep_the_adjoint_identity_across_eclipses() {
    adjoint_identity_across_eclipses(&GeoOcp {
        model: model(5.0, ALL),
        steering: Steering::InPlane,
    });
}

/// The shadow-depth homotopy (`GeoModel::shadow_depth`, the eclipse cases' route): at
/// depth 0 the boundaries are crossed with no jump and the flight is the one without the
/// shadow; part-way, the jump conditions still keep the adjoint identity.
#[test]
fn fd_shadow_depth_zero_is_the_lit_flight_and_half_keeps_the_identity() {
    let mut faint = model(5.0, ALL);
    faint.shadow_depth = 0.0;
    let faint = GeoOcp {
        model: faint,
        steering: Steering::InPlane,
    };
    let lit = GeoOcp {
        model: model(
            5.0,
            Terms {
                shadow: false,
                ..ALL
            },
        ),
        steering: Steering::InPlane,
    };
    let y0 = [seed001::r_geo_km(), 0.0, 0.0, 0.0, 0.0, 0.0];
    let lam0 = [30.0, 2e3, -1e3, 10.0, -5.0, -1.0];
    let opts = options(1e-12, &[1e2, 1e4, 1e4, 1e4, 1e4, 1.0]);
    let lf = 2.0 * std::f64::consts::TAU;
    let a = fly(&faint, 0.0, &y0, &lam0, lf, &opts).unwrap();
    let b = fly(&lit, 0.0, &y0, &lam0, lf, &opts).unwrap();
    assert!(a.crossings.len() >= 2, "{:?}", a.crossings);
    assert!(b.crossings.is_empty());
    for c in &a.crossings {
        assert!(c.pi.abs() < 1e-12, "{c:?}");
    }
    let (za, zb) = (&a.trajectory.y_final, &b.trajectory.y_final);
    for j in 0..12 {
        assert!(
            (za[j] - zb[j]).abs() <= 1e-8 * zb[j].abs().max(1.0),
            "component {j}: depth 0 {} vs no shadow {}",
            za[j],
            zb[j]
        );
    }
    let mut half = model(5.0, ALL);
    half.shadow_depth = 0.5;
    let half = GeoOcp {
        model: half,
        steering: Steering::InPlane,
    };
    let h = fly(&half, 0.0, &y0, &lam0, lf, &opts).unwrap();
    let pi_half = h.crossings[0].pi;
    let full = fly(
        &GeoOcp {
            model: model(5.0, ALL),
            steering: Steering::InPlane,
        },
        0.0,
        &y0,
        &lam0,
        lf,
        &opts,
    )
    .unwrap();
    // The first jump is where the two flights part: half the thrust step gives half the
    // multiplier, to the sail's small share of the boundary's rate `Ṡ`.
    assert!(
        (pi_half - 0.5 * full.crossings[0].pi).abs() <= 1e-4 * full.crossings[0].pi.abs(),
        "{pi_half} vs {}",
        full.crossings[0].pi
    );
    adjoint_identity_across_eclipses(&half);
}

fn adjoint_identity_across_eclipses(o: &GeoOcp) {
    adjoint_identity(o, 2);
}

/// `λ(L₀)·δy(L₀) = λ(L_f)·δy(L_f)` over two revolutions of the 2018 vernal season by
/// central differences of the final state in each initial state component, the flight
/// crossing at least `min_crossings` located shadow boundaries.
fn adjoint_identity(o: &GeoOcp, min_crossings: usize) {
    let y0 = [seed001::r_geo_km(), 0.0, 0.0, 0.0, 0.0, 0.0];
    let lam0 = [30.0, 2e3, -1e3, 10.0, -5.0, -1.0];
    let lam_scale = [1e2, 1e4, 1e4, 1e4, 1e4, 1.0];
    let opts = options(1e-12, &lam_scale);
    // 2018-03-20 is in the eclipse season: one eclipse per revolution near local midnight.
    let l0 = 0.0;
    let lf = 2.0 * std::f64::consts::TAU;
    let base = fly(o, l0, &y0, &lam0, lf, &opts).unwrap();
    assert!(
        base.crossings.len() >= min_crossings,
        "{:?}",
        base.crossings
    );
    for c in &base.crossings {
        assert!(c.h_residual < 1e-12, "{c:?}");
    }
    let zf = &base.trajectory.y_final;
    // Steps from the rounding of the final state: one ulp of p_f (7e-12 km at GEO) times
    // |λ_p| (~30) over a central difference of width 2s is 1e-4 at s = 1e-6 — the whole
    // tolerance 1e-5·|λ0_3| — so any change in the integrator's rounding pattern (a
    // different restart after each eclipse) failed the check at 2–9 ulps. At s = 1e-4
    // that floor is 1e-6, and the truncation error s²·∂³(λ·y)/6 stays far below it.
    let steps = [1e-2, 1e-4, 1e-4, 1e-4, 1e-4, 1.0];
    for j in 0..6 {
        let end = |s: f64| {
            let mut y = y0;
            y[j] += s;
            fly(o, l0, &y, &lam0, lf, &opts).unwrap().trajectory.y_final
        };
        let (p, m) = (end(steps[j]), end(-steps[j]));
        let lhs = lam0[j];
        let rhs: f64 = (0..6)
            .map(|i| zf[6 + i] * (p[i] - m[i]) / (2.0 * steps[j]))
            .sum();
        assert!(
            (lhs - rhs).abs() <= 1e-5 * lhs.abs().max(1.0),
            "component {j}: λ0 {lhs} vs λf·δy {rhs}"
        );
    }
}

/// The first stage of the cold start, converged: minimum time from GEO to
/// `p_f ≥ r_GEO + 250 km` (001 eq 48; `e_f` free, `κ = 0`) for A/m = 30 m²/kg in the full
/// model with eclipses, from "raise p" costates at a 2 km raise walked up to 250 km.
/// Checks convergence, the constraint, the multiplier's sign, `λ_t(L_f) = −1/T` and
/// `H(L_f) = 0` (in the residual), and every costate jump.
#[test]
fn regress_p_raise_converges_from_a_cold_start() {
    use smartdust::mintime::cold::{solve_deorbit_cold, DeorbitCase, FirstStage};
    use smartdust::shoot::Status;
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let mut case = DeorbitCase::seed001(epoch, 30.0, ALL, 0.0);
    case.first_stage = FirstStage::Raise;
    case.max_days = 10.0;
    case.targets.e_max = 1.0;
    case.targets.kappa = 0.0;
    let s = solve_deorbit_cold(&case).unwrap();
    for p in &s.path {
        eprintln!("{p:?}");
    }
    eprintln!(
        "t_f {:.6} d, revs {:.6}, |r| {:.2e}, unknowns {:?}, crossings {:?}, stats {:?}",
        s.t_f_days(),
        s.revolutions(0.0),
        s.residual_norm,
        s.unknowns,
        s.flown.crossings,
        s.stats
    );
    assert_eq!(s.status, Status::Converged, "{:?}", s.path.last());
    assert!(s.residual_norm <= case.tol, "{}", s.residual_norm);
    assert!(
        s.flown.y_f[0] >= case.targets.rp_min_km - 1e-6,
        "p_f {}",
        s.flown.y_f[0]
    );
    assert!(
        s.unknowns.nu_rp > 0.0 && s.unknowns.nu_e.abs() <= 1e-12,
        "{:?}",
        s.unknowns
    );
    assert!(
        (s.flown.lam_f[5] * 86400.0 + 1.0).abs() < 1e-8,
        "{:?}",
        s.flown.lam_f
    );
    assert!(s.flown.h_f.abs() < 1e-8, "H(L_f) {}", s.flown.h_f);
    // A fraction of a revolution at this A/m, and not instantaneous.
    assert!(s.t_f_days() > 0.1 && s.t_f_days() < 2.0, "{}", s.t_f_days());
    for c in &s.flown.crossings {
        assert!(c.h_residual < 1e-10, "{c:?}");
    }
}

/// The free-eccentricity perigee raise at A/m = 1 m²/kg without eclipses, walked from a
/// 2 km raise to 20 km: its branch of extremals folds near 9.2 km (0.6 revolutions, the
/// Jacobian's condition number through 1e7 while the steps halve) and the walk jumps to
/// the neighbouring branch that ends about a revolution after the start; the next fold
/// (near 18.8 km, 1.6 revolutions) is passed the same way. Checks that each fold is
/// detected, that the first is bridged by a walk in `L_f` (`bridge_fold`), that the jumps converge, and the necessary conditions at the end (in the
/// residual, and `λ_t(L_f) = −1/T`, `H(L_f) = 0`, `ν_r > 0`).
#[test]
fn regress_raise_fold_is_crossed_by_a_branch_jump() {
    use smartdust::mintime::cold::{solve_deorbit_cold, DeorbitCase, FirstStage};
    use smartdust::mintime::parameter_walk::FOLD_CONDITION;
    use smartdust::shoot::Status;
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let terms = Terms {
        shadow: false,
        ..ALL
    };
    let mut case = DeorbitCase::seed001(epoch, 1.0, terms, 0.0);
    case.first_stage = FirstStage::Raise;
    case.max_days = 5.0;
    case.targets.e_max = 1.0;
    case.targets.kappa = 0.0;
    case.targets.rp_min_km = seed001::r_geo_km() + 20.0;
    let s = solve_deorbit_cold(&case).unwrap();
    for p in &s.path {
        eprintln!("{p:?}");
    }
    assert_eq!(s.status, Status::Converged, "{:?}", s.path.last());
    assert!(s.residual_norm <= case.tol, "{}", s.residual_norm);
    let jump = s
        .path
        .iter()
        .position(|p| p.branch_jump_revs > 0.0 && p.converged)
        .expect("a converged branch jump");
    assert!(
        s.path[..jump]
            .iter()
            .any(|p| p.converged && p.jacobian_condition > FOLD_CONDITION),
        "no fold before the jump"
    );
    // Before the first jump: under 0.6 revolutions on the raise walk; two jumps to the end.
    assert!(s.path[..jump]
        .iter()
        .filter(|p| p.converged && p.parameter == "delta_rp_km")
        .all(|p| p.revolutions < 0.6));
    // The first fold has no learned jump to try: it is bridged in L_f, through the
    // mirror branch (a negative raise: p lowered as fast as possible) to the next branch,
    // which ends about one revolution after the start.
    let bridge: Vec<_> = s.path[..jump]
        .iter()
        .filter(|p| p.converged && p.parameter == "bridge_revolutions")
        .collect();
    assert!(bridge.iter().any(|p| p.p_raise_km < 0.0), "{bridge:?}");
    assert!(bridge.iter().any(|p| p.p_raise_km > 9.0), "{bridge:?}");
    assert!(
        s.path[jump].revolutions > 0.9 && s.path[jump].revolutions < 1.2,
        "{:?}",
        s.path[jump]
    );
    let jumps = s
        .path
        .iter()
        .filter(|p| p.branch_jump_revs > 0.0 && p.converged)
        .count();
    assert!(jumps >= 2, "{jumps} jumps");
    assert!(s.revolutions(0.0) > 2.0, "{}", s.revolutions(0.0));
    assert!(s.flown.y_f[0] >= case.targets.rp_min_km - 1e-6);
    assert!(s.unknowns.nu_rp > 0.0);
    assert!((s.flown.lam_f[5] * 86400.0 + 1.0).abs() < 1e-8);
    assert!(s.flown.h_f.abs() < 1e-8, "H(L_f) {}", s.flown.h_f);
}

/// The same free-eccentricity raise to 20 km at A/m = 1 m²/kg without eclipses as
/// `regress_raise_fold_is_crossed_by_a_branch_jump`, walked in `L_f` instead of the raise:
/// the folds of that walk are passed without a single branch jump, and the two paths end
/// on the same extremal (t_f, L_f and the costates agree).
#[test]
fn regress_revolution_walk_passes_the_folds_and_meets_the_raise_walk() {
    use smartdust::mintime::cold::{solve_deorbit_cold, DeorbitCase, FirstStage};
    use smartdust::shoot::Status;
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let terms = Terms {
        shadow: false,
        ..ALL
    };
    let mut case = DeorbitCase::seed001(epoch, 1.0, terms, 0.0);
    case.max_days = 5.0;
    case.targets.e_max = 1.0;
    case.targets.kappa = 0.0;
    case.targets.rp_min_km = seed001::r_geo_km() + 20.0;
    let mut by_raise = case.clone();
    by_raise.first_stage = FirstStage::Raise;
    case.first_stage = FirstStage::Revolutions;
    let s = solve_deorbit_cold(&case).unwrap();
    for p in &s.path {
        eprintln!("{p:?}");
    }
    assert_eq!(s.status, Status::Converged, "{:?}", s.path.last());
    assert!(s.residual_norm <= case.tol, "{}", s.residual_norm);
    assert!(s.path.iter().all(|p| p.branch_jump_revs == 0.0));
    assert!(s.path.iter().any(|p| p.parameter == "revolutions"));
    // The raise falls somewhere along the walk: it went through a fold of δ(L_f).
    let raises: Vec<f64> = s
        .path
        .iter()
        .filter(|p| p.converged && p.parameter == "revolutions")
        .map(|p| p.p_raise_km)
        .collect();
    assert!(raises.windows(2).any(|w| w[1] < w[0]), "{raises:?}");
    assert!(s.unknowns.nu_rp > 0.0);
    let r = solve_deorbit_cold(&by_raise).unwrap();
    assert_eq!(r.status, Status::Converged);
    eprintln!(
        "revolutions walk: t_f {:.9} d, L_f {:.9}; raise walk: t_f {:.9} d, L_f {:.9}",
        s.t_f_days(),
        s.flown.l_f,
        r.t_f_days(),
        r.flown.l_f
    );
    assert!(
        (s.t_f_days() - r.t_f_days()).abs() < 1e-6,
        "{} vs {}",
        s.t_f_days(),
        r.t_f_days()
    );
    assert!((s.flown.l_f - r.flown.l_f).abs() < 1e-6);
    for j in 0..6 {
        let (a, b) = (s.unknowns.lam0[j], r.unknowns.lam0[j]);
        assert!(
            (a - b).abs() <= 1e-5 * a.abs().max(b.abs()).max(1e-8),
            "λ0[{j}] {a} vs {b}"
        );
    }
}
