//! The minimum-time GEO slot rendezvous of seed 001 (eq 59): the cold-start lowering stage
//! and the necessary conditions at its end, on 001's 0° case with a phase tolerance loose
//! enough (6°) that the lowering extremal already holds it.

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
