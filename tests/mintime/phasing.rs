//! The minimum-time GEO slot rendezvous of seed 001 (eq 59): the cold-start lowering stage
//! and the necessary conditions at its end, on 001's 0° case with a phase tolerance loose
//! enough (6°) that the lowering extremal already holds it; and the catch-up (the
//! phase-free walk at fixed `L_f` and the polish of the true problem) with 4.5°, a short
//! catch-up from the free phase −4.92°.

use smartdust::astro::time::parse_epoch_utc;
use smartdust::mintime::phasing::{a_and_grad, wrap, RESIDUAL_NAMES};
use smartdust::mintime::phasing_cold::{solve_phasing_cold, PhasingCase};
use smartdust::mintime::{seed001, Terms};
use smartdust::shoot::Status;

const ALL: Terms = Terms {
    degree2: true,
    sun: true,
    moon: true,
    shadow: true,
};

/// From `r_GEO + 250 km` on 2018-01-01T00:00:00 UTC (A/m = 12 m²/kg, 001's force model,
/// in-plane sail), `φ₀ = 0`, `φ_tol = 6°`: minimum time to `a_f = r_GEO`,
/// `e_f ≤ 200 km/r_GEO`. Checks convergence, every scaled residual (the transversality
/// conditions `λ(L_f) = −∂G/∂y`, `H(L_f) = ∂G/∂L_f`) below the tolerance, the equality
/// and the active eccentricity bound met, the inactive ones held with zero multipliers,
/// the multipliers' signs (`ν_a > 0`: lowering; `ν_e > 0`), and that the orbit was lowered
/// and the sail fell behind the slot (it was higher, so slower) by less than 6°.
#[test]
fn regress_lowering_with_a_loose_phase_tolerance_converges_from_a_cold_start() {
    let epoch = parse_epoch_utc("epoch", "2018-01-01T00:00:00Z").unwrap();
    let mut case = PhasingCase::seed001(epoch, 12.0, ALL, 0.0);
    case.phi_tol_rad = 6f64.to_radians();
    case.max_days = 10.0;
    case.max_wall_s = 300.0;
    let s = solve_phasing_cold(&case).unwrap();
    for p in &s.path {
        eprintln!("{p:?}");
    }
    eprintln!(
        "t_f {:.6} d, revs {:.6}, phi_f {:.4} deg, |r| {:.2e}, {:?}, nu {:?}, lam0 {:?}, {:?}",
        s.t_f_days(),
        s.revolutions(0.0),
        wrap(s.flown.phi_f).to_degrees(),
        s.residual_norm,
        s.active,
        s.unknowns.nu,
        s.unknowns.lam0,
        s.stats
    );
    assert_eq!(s.status, Status::Converged, "{:?}", s.stop_reason);
    assert!(s.residual_norm <= case.tol, "{}", s.residual_norm);
    for (r, name) in s.residual.iter().zip(RESIDUAL_NAMES) {
        assert!(r.abs() <= case.tol, "{name} = {r}");
    }
    let y = &s.flown.y_f;
    let (a, _) = a_and_grad(y);
    assert!((a - seed001::r_geo_km()).abs() < 1e-6, "a_f {a}");
    let e = y[1].hypot(y[2]);
    assert!(s.active.e && (e - case.e_max).abs() < 1e-9, "e_f {e}");
    assert!(!s.active.i && !s.active.phi);
    assert!(
        s.unknowns.nu[0] > 0.0 && s.unknowns.nu[1] > 0.0,
        "{:?}",
        s.unknowns.nu
    );
    assert!(
        s.unknowns.nu[2].abs() < 1e-12 && s.unknowns.nu[3].abs() < 1e-12,
        "{:?}",
        s.unknowns.nu
    );
    let i = 2.0 * y[3].hypot(y[4]).atan();
    assert!(i < case.i_max_rad && i < 1e-3, "i_f {i}");
    let phi = wrap(s.flown.phi_f);
    assert!(phi < 0.0 && phi > -case.phi_tol_rad, "phi_f {phi}");
    // λ_t(L_f) = −1/T exactly with ν_φ = 0.
    assert!((s.flown.lam_f[5] * 86400.0 + 1.0).abs() < 1e-8);
    // Lowered 250 km with e pinned at 200 km / r_GEO within a few revolutions.
    assert!(s.revolutions(0.0) > 1.0 && s.revolutions(0.0) < 5.0);
    assert!(s.path.iter().any(|p| p.stage == "lowering" && p.converged));
    assert!(s.path.last().unwrap().stage == "free_lf");
}

/// `φ₀ = 0`, `φ_tol = 4.5°`: the lowering extremal ends at `Φ_free = −4.92°`, outside the
/// window, so the catch-up runs: `L_f` walked in the phase-free problem at fixed `L_f`
/// (every step `ν_φ = 0`, the phase reached recorded), the goal `−4.5°` bracketed and the
/// true problem polished there. Checks convergence with every scaled residual below the
/// tolerance, the phase on its boundary from behind, `ν_φ > 0`, `λ_t = −1/T − ν_φ ω⊕/φ_tol`,
/// `t_f` above the free-phase `t_f`, and that the polish lands where the walk said (the
/// phase-free extremal at the goal, costates rescaled, is the true problem's solution up
/// to the node's tiny part): same `L_f` and `t_f`; and the history re-flown in Cartesian
/// form (issue 11 item 6) meets the constraints as the solution does.
#[test]
fn regress_short_catch_up_walks_the_phase_free_family_and_polishes_the_true_problem() {
    use smartdust::fly::FlyCase;
    use smartdust::mintime::case::phasing_case;
    use smartdust::mintime::refly::refly_phasing;
    let fc = FlyCase::from_path(std::path::Path::new("cases/geo_phasing_0.toml")).unwrap();
    let mut case = phasing_case(&fc).unwrap();
    case.phi_tol_rad = 4.5f64.to_radians();
    case.max_days = 10.0;
    case.max_wall_s = 300.0;
    let s = solve_phasing_cold(&case).unwrap();
    for p in &s.path {
        eprintln!("{p:?}");
    }
    eprintln!(
        "t_f {:.6} d, revs {:.6}, phi_f {:.6} deg, |r| {:.2e}, {:?}, nu {:?}, {:?}",
        s.t_f_days(),
        s.revolutions(0.0),
        wrap(s.flown.phi_f).to_degrees(),
        s.residual_norm,
        s.active,
        s.unknowns.nu,
        s.stats
    );
    assert_eq!(s.status, Status::Converged, "{:?}", s.stop_reason);
    for (r, name) in s.residual.iter().zip(RESIDUAL_NAMES) {
        assert!(r.abs() <= case.tol, "{name} = {r}");
    }
    assert!(s.active.phi && s.active.e && !s.active.i, "{:?}", s.active);
    let nu_phi = s.unknowns.nu[3];
    assert!(nu_phi > 1e-6, "nu_phi {nu_phi}");
    // On the boundary, approached from behind.
    let phi = wrap(s.flown.phi_f);
    assert!((phi + case.phi_tol_rad).abs() < 1e-9, "phi_f {phi}");
    assert!((s.phi_free_rad + case.phi_tol_rad) < -1e-3);
    let (a, _) = a_and_grad(&s.flown.y_f);
    assert!((a - seed001::r_geo_km()).abs() < 1e-6, "a_f {a}");
    // λ_t = −1/T + ν_φ s ∂Φ/∂t/φ_tol with s = −1, ∂Φ/∂t = −ω⊕.
    let omega = case.ocp().model.omega_earth_rad_s;
    let lam_t = -1.0 / 86400.0 - nu_phi * omega / case.phi_tol_rad;
    assert!((s.flown.lam_f[5] - lam_t).abs() < 1e-8 / 86400.0);
    let free = s.path.iter().find(|p| p.stage == "free_lf").unwrap();
    assert!(
        s.t_f_days() > free.t_f_days + 0.05,
        "{} {}",
        s.t_f_days(),
        free.t_f_days
    );
    let walk: Vec<_> = s.path.iter().filter(|p| p.stage == "catch_up").collect();
    assert!(walk.len() >= 3);
    for p in walk.iter().filter(|p| p.converged) {
        assert!(
            p.nu[3].abs() < 1e-12 && p.residual_norm <= case.tol,
            "{p:?}"
        );
    }
    let last = walk.last().unwrap();
    let goal = -case.phi_tol_rad.to_degrees();
    assert!(
        last.converged && (last.target - goal).abs() < 1e-4,
        "{last:?}"
    );
    let polish = s.path.last().unwrap();
    assert!(polish.stage == "polish" && polish.converged);
    assert!((polish.revolutions - last.revolutions).abs() < 1e-4);
    assert!((polish.t_f_days - last.t_f_days).abs() < 1e-4);
    // The history re-flown in Cartesian form by the engine reaches the same margins.
    let r = refly_phasing(&fc, &case, &s).unwrap();
    eprintln!("{r:?}");
    assert!(
        r.refly.within_tolerance && r.refly.dp_km.abs() < 1e-3,
        "{r:?}"
    );
    let d = r.margin_differences;
    assert!(
        d.a_km.abs() < 1e-3 && d.e.abs() < 1e-8 && d.phi_deg.abs() < 1e-5,
        "{d:?}"
    );
    assert!(r.constraint_margins.e > -1e-8 && r.constraint_margins.phi_deg > -1e-5);
}

/// The four shipped cases load as 001 eq 59 (Table 3's φ₀, r_GEO + 250 km, A/m 12 m²/kg,
/// 2018-01-01), and a bad `[problem]` field is one line naming it, exit 2.
#[test]
fn regress_shipped_phasing_cases_load_and_bad_input_exits_2() {
    use smartdust::fly::FlyCase;
    use smartdust::mintime::case::phasing_case;
    for phi in [0.0, 90.0, 180.0, 270.0] {
        let file = format!("cases/geo_phasing_{phi}.toml");
        let fc = FlyCase::from_path(std::path::Path::new(&file)).unwrap();
        let c = phasing_case(&fc).unwrap();
        assert!((c.phi0_rad.to_degrees() - phi).abs() < 1e-12);
        assert!(
            (c.r0_km - seed001::r_geo_km() - 250.0).abs() < 1e-5,
            "{}",
            c.r0_km
        );
        assert!((c.e_max * seed001::r_geo_km() - 200.0).abs() < 1e-9);
        assert!((c.phi_tol_rad.to_degrees() - 1.0).abs() < 1e-12);
        assert!((c.i_max_rad.to_degrees() - 15.0).abs() < 1e-12);
        assert_eq!(c.area_to_mass_m2_kg, 12.0);
        assert_eq!(c.l0_rad, 0.0);
    }
    let text = std::fs::read_to_string("cases/geo_phasing_90.toml")
        .unwrap()
        .replace("phi0_deg = 90.0", "phi0_deg = 400.0");
    let dir = std::env::temp_dir().join(format!("smartdust_phasing_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(["solve", bad.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("problem.phi0_deg") && err.trim().lines().count() == 1,
        "{err}"
    );
}
