//! The independent Cartesian re-flight of a minimum-time extremal (issue 11 item 6):
//! converged extremals of the regress problems (A/m = 30 m²/kg, free `e`, `p`-raise to
//! 250 km, a fraction of a revolution) re-flown by the engine from their control history
//! must land within 1 km in `p` and 1e-5 in `e` of the MEOE solution, with and without
//! eclipses — and, on these half-day transfers, within 1e-5 km and 1e-8, which the same
//! history shifted by TT − UTC (69.184 s) or turned by the obliquity (ecliptic instead of
//! EME2000) breaks by orders of magnitude.

use smartdust::fly::FlyCase;
use smartdust::mintime::case::deorbit_case;
use smartdust::mintime::cold::{solve_deorbit_cold, DeorbitCase, DeorbitSolution, FirstStage};
use smartdust::mintime::refly::{refly_deorbit, refly_deorbit_with, DeorbitRefly, TOL_E, TOL_P_KM};
use smartdust::model::vec3::rot_x;
use smartdust::shoot::Status;

/// TT − UTC in 2018, s.
const TT_MINUS_UTC_S: f64 = 69.184;

fn solved(file: &str) -> (FlyCase, DeorbitCase, DeorbitSolution) {
    let text = std::fs::read_to_string(file).unwrap();
    let text = text.replace("area_to_mass_m2_kg = 1.0", "area_to_mass_m2_kg = 30.0");
    let fc = FlyCase::from_toml_str(&text, file).unwrap();
    let mut case = deorbit_case(&fc).unwrap();
    case.first_stage = FirstStage::Raise;
    case.max_days = 10.0;
    case.targets.e_max = 1.0;
    case.targets.kappa = 0.0;
    let s = solve_deorbit_cold(&case).unwrap();
    assert_eq!(s.status, Status::Converged, "{:?}", s.path.last());
    (fc, case, s)
}

fn show(label: &str, r: &DeorbitRefly) {
    let f = &r.refly;
    eprintln!(
        "{label}: t_f {:.6} d, dp {:+.3e} km, de {:+.3e}, drp {:+.3e} km, di {:+.2e} deg, dL {:+.2e} rad, |dr| {:.3e} km, margins rp {:+.6} km e {:+.6e}, eclipses {} ({:.4} h), nodes {}, steps {}, rhs {}, {:.0} ms",
        f.t_f_days,
        f.dp_km,
        f.de,
        f.drp_km,
        f.di_deg,
        f.dl_rad,
        f.dposition_km,
        r.constraint_margins.rp_km,
        r.constraint_margins.e,
        f.eclipse_count,
        f.eclipse_hours,
        f.nodes,
        f.steps,
        f.rhs_evals,
        f.wall_ms
    );
}

fn check(file: &str, eclipses: bool) {
    let (fc, case, s) = solved(file);
    let r = refly_deorbit(&fc, &case, &s).unwrap();
    show(file, &r);
    let f = &r.refly;
    assert!(f.within_tolerance);
    assert!(f.dp_km.abs() <= TOL_P_KM && f.de.abs() <= TOL_E, "{f:?}");
    // On this half-day transfer the two integrations agree far inside the tolerance
    // (measured: |dp| ≤ 2.2e-9 km, |de| ≤ 2e-10, |dr| ≤ 5.1e-6 km): these bounds, not
    // the 1 km of an 89-day transfer, are what a wrong frame or time scale must break.
    assert!(f.dp_km.abs() < 1e-5 && f.de.abs() < 1e-8, "{f:?}");
    assert!(f.dposition_km < 1e-3, "{f:?}");
    assert!(r.margin_differences.rp_km.abs() < 1e-4);
    // The regress problem's constraint is `p_f ≥ r_GEO + 250 km` (κ = 0, active): the
    // re-flight meets it too, to its difference.
    assert!(
        f.final_meoe[0] - case.targets.rp_min_km > -1e-2,
        "{:?}",
        f.final_meoe
    );
    let (count, _) =
        smartdust::mintime::summary::eclipses(&s.flown.crossings, s.flown.lit0, s.flown.y_f[5]);
    assert_eq!(
        f.eclipse_count, count,
        "the engine's shadow and the extremal's"
    );
    assert_eq!(count > 0, eclipses, "{count} eclipses");
    // A wrong time scale of the history (TT read as UTC) or a wrong frame (ecliptic read
    // as EME2000) fails the check.
    let shifted = refly_deorbit_with(&fc, &case, &s, |h| {
        for a in &mut h.arcs {
            a.t_s.iter_mut().for_each(|t| *t += TT_MINUS_UTC_S);
        }
    })
    .unwrap();
    show("  history shifted by TT - UTC", &shifted);
    assert!(
        shifted.refly.dposition_km > 0.1 && shifted.refly.dp_km.abs() > 1e-4,
        "{:?}",
        shifted.refly
    );
    let turned = refly_deorbit_with(&fc, &case, &s, |h| {
        let eps = smartdust::astro::frames::OBLIQUITY_J2000_RAD;
        for a in &mut h.arcs {
            a.n.iter_mut().for_each(|n| *n = rot_x(eps, n));
            a.dn.iter_mut().for_each(|n| *n = rot_x(eps, n));
        }
    })
    .unwrap();
    show("  history in the ecliptic frame", &turned);
    assert!(!turned.refly.within_tolerance, "{:?}", turned.refly);
    assert!(turned.refly.dposition_km > 10.0, "{:?}", turned.refly);
}

#[test]
fn regress_refly_holds_with_eclipses() {
    check("cases/geo_deorbit_vernal.toml", true);
}

#[test]
fn regress_refly_holds_without_eclipses() {
    check("cases/geo_deorbit_vernal_no_eclipse.toml", false);
}

/// `smartdust solve --json` carries the re-flight under `refly` (spec "Interfaces"), with
/// the same margins as the solution's to the tolerance, also for an extremal short of the
/// targets (exit 3); the text output has its block.
#[test]
fn regress_cli_solve_reports_the_refly() {
    use std::process::Command;
    let run = |json: bool| {
        let mut args = vec![
            "solve",
            "cases/geo_deorbit_vernal.toml",
            "--max-wall-s",
            "1",
        ];
        if json {
            args.push("--json");
        }
        Command::new(env!("CARGO_BIN_EXE_smartdust"))
            .args(&args)
            .output()
            .expect("run smartdust")
    };
    let out = run(true);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(3), "{stdout}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).expect("one JSON object");
    let r = &v["refly"];
    for key in ["rp_km", "e"] {
        let mine = r["constraint_margins"][key].as_f64().unwrap();
        let theirs = v["constraint_margins"][key].as_f64().unwrap();
        let tol = if key == "e" { TOL_E } else { TOL_P_KM };
        assert!((mine - theirs).abs() <= tol, "{key}: {mine} vs {theirs}");
    }
    assert_eq!(r["state_form"], "cartesian");
    assert_eq!(r["within_tolerance"], true);
    assert!(r["dp_km"].as_f64().unwrap().abs() <= TOL_P_KM);
    assert_eq!(r["eclipse_count"], v["eclipse_count"]);
    let text = run(false);
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert_eq!(text.status.code(), Some(3));
    assert!(stdout.contains("re-flight    : holds"), "{stdout}");
}
