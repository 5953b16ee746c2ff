//! `smartdust parametric` (000 §5's sweep): the Sun-synchronous orbit geometry against
//! 000 eq 32, the threshold finder on hand-made rows, and a small sweep through the CLI
//! (CSV units, resume, bad input).

use smartdust::parametric::report::thresholds;
use smartdust::parametric::{
    parse_values, raan_for_ltan_deg, sun_synchronous_inclination_deg, Row,
};

use super::smartdust;

#[test]
fn analytic_acs3_orbit_is_000_eq_32() {
    // 715 km, seed000 constants: 000 eq 32 prints i0 = 98.2489°, Ω0 = 10.5029° (LTAN 06:00).
    let i = sun_synchronous_inclination_deg(7093.1363, 398600.4415, 6378.1363, 1.082626925639e-3)
        .unwrap();
    assert!((i - 98.2489).abs() < 2e-4, "{i}");
    let raan = raan_for_ltan_deg("2022-07-01T12:00:00Z", 6.0).unwrap();
    // The true Sun's right ascension gives 10.165°; 000's 10.5029° is 06:01.4 by this
    // convention (000 prints neither its epoch's hour nor its LTAN convention).
    assert!((raan - 10.5029).abs() < 0.5, "{raan}");
    // Noon LTAN puts the node under the Sun; six hours later in the day, 90° further east.
    let noon = raan_for_ltan_deg("2022-07-01T12:00:00Z", 12.0).unwrap();
    assert!(((noon - raan).rem_euclid(360.0) - 90.0).abs() < 1e-9);
    // Too high for a Sun-synchronous circle (cos i < −1 above ≈ 5970 km).
    assert!(
        sun_synchronous_inclination_deg(6378.1363 + 7000.0, 398600.4415, 6378.1363, 1.08e-3)
            .is_err()
    );
    assert_eq!(parse_values("h", "300:1000:50").unwrap().len(), 15);
    assert_eq!(parse_values("h", "0.01:0.1:0.01").unwrap().len(), 10);
    assert_eq!(parse_values("h", "6,12").unwrap(), [6.0, 12.0]);
    for bad in ["1:0:1", "0:1:0", "a,b", "1:2", "1:2:3:4"] {
        let e = parse_values("--h-km", bad).unwrap_err().to_string();
        assert!(e.contains("--h-km"), "{e}");
    }
}

fn row(h: f64, da: f64, reason: &str) -> Row {
    Row {
        h0_km: h,
        a_c_mm_s2: 0.05,
        ltan_h: 6.0,
        activity: "min".into(),
        epoch_utc: String::new(),
        f107_sfu: 70.0,
        f107a_sfu: 70.0,
        ap: 4.0,
        i0_deg: 97.0,
        raan0_deg: 0.0,
        status: "ok".into(),
        terminal_reason: reason.into(),
        days_flown: 10.0,
        delta_a_km: da,
        delta_e: 0.0,
        delta_i_deg: 0.0,
        rhs_evals: 0,
        steps: 0,
        wall_ms: 0.0,
        law_calls: 0,
        law_srp: 0,
        law_aero: 0,
        law_full: 0,
        law_point_fallbacks: 0,
        law_no_gain: 0,
        error: String::new(),
    }
}

#[test]
fn analytic_threshold_is_the_zero_between_the_last_loss_and_the_first_gain() {
    let rows = [
        row(300.0, -300.0, "reentry"),
        row(400.0, -10.0, "duration"),
        row(500.0, 30.0, "duration"),
        row(600.0, 40.0, "duration"),
    ];
    let refs: Vec<&Row> = rows.iter().collect();
    let t = &thresholds(&refs, false)[0];
    assert_eq!((t.below_km, t.above_km), (Some(400.0), Some(500.0)));
    assert!((t.estimate_km.unwrap() - 425.0).abs() < 1e-12);
    // A re-entry just below the first gain: the bracket's top is the estimate.
    let rows = [row(400.0, -300.0, "reentry"), row(500.0, 30.0, "duration")];
    let refs: Vec<&Row> = rows.iter().collect();
    assert_eq!(thresholds(&refs, false)[0].estimate_km, Some(500.0));
    // Gains everywhere: no threshold inside the grid.
    let rows = [row(400.0, 1.0, "duration"), row(500.0, 3.0, "duration")];
    let refs: Vec<&Row> = rows.iter().collect();
    let t = &thresholds(&refs, false)[0];
    assert_eq!((t.below_km, t.estimate_km), (None, None));
}

#[test]
fn regress_small_sweep_through_the_cli() {
    let dir = std::env::temp_dir().join(format!("smartdust-parametric-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("sweep.csv");
    let png = dir.join("sweep.png");
    let args = [
        "parametric",
        "cases/acs3_raise_exponential.toml",
        "--h-km",
        "350,800",
        "--a-c-mm-s2",
        "0.05",
        "--ltan-h",
        "6",
        "--activity",
        "min",
        "--days",
        "0.3",
        "--csv",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--quiet",
        "--json",
    ];
    let (code, out, err) = smartdust(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["points"], 2);
    assert_eq!(v["element"], "a");
    let rows = v["rows"].as_array().unwrap();
    let da: Vec<f64> = rows
        .iter()
        .map(|r| r["delta_a_km"].as_f64().unwrap())
        .collect();
    // Exponential atmosphere at 350 km: drag wins; at 800 km the sail raises a.
    assert!(da[0] < 0.0 && da[1] > 0.0, "{da:?}");
    let t = &v["thresholds"][0];
    assert_eq!(t["below_km"], 350.0);
    assert_eq!(t["above_km"], 800.0);
    let header = std::fs::read_to_string(&csv).unwrap();
    let cols: Vec<&str> = header.lines().next().unwrap().split(',').collect();
    for c in [
        "index",
        "h0_km",
        "a_c_mm_s2",
        "ltan_h",
        "i0_deg",
        "delta_a_km",
        "delta_i_deg",
        "days_flown",
    ] {
        assert!(cols.contains(&c), "{c} not in {cols:?}");
    }
    assert!(png.exists() && dir.join("sweep_delta_a_overlay.png").exists());
    // Resumed from the complete CSV: same rows, nothing flown again.
    let (code, again, err) = smartdust(&args);
    assert_eq!(code, 0, "{err}");
    let w: serde_json::Value = serde_json::from_str(again.trim()).unwrap();
    assert_eq!(w["rows"], v["rows"]);
    // Bad input: one line naming the option, exit 2.
    for (flag, value, field) in [
        ("--h-km", "50", "--h-km"),
        ("--a-c-mm-s2", "-0.01", "--a-c-mm-s2"),
        ("--activity", "medium", "--activity"),
        ("--ltan-h", "25", "--ltan-h"),
    ] {
        let mut bad: Vec<&str> = args[..2].to_vec();
        bad.extend([flag, value, "--quiet"]);
        let (code, out, err) = smartdust(&bad);
        assert_eq!(code, 2, "{flag} {value}: {out}{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(field), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A point of 000 §5's inclination sweep that failed before the averaging's collapse rule
/// (a_c = 0.1 mm/s², 350 km, LTAN 06:00, solar minimum): in the last minutes of the
/// re-entry the mean density along the osculating arc (which dives below 50 km) was held
/// at ≈ 108 km, the sail stopped and the run ended with "non-finite derivative" (exit 4).
/// With the local density once the osculating perigee is below 100 km it re-enters in a
/// quarter of a day on ≈ 11 000 right-hand sides.
#[test]
fn regress_inclination_point_reenters_once_the_averaging_stops_at_collapse() {
    let (code, out, err) = smartdust(&[
        "parametric",
        "cases/acs3_incl_nrlmsise00.toml",
        "--h-km",
        "350",
        "--a-c-mm-s2",
        "0.1",
        "--ltan-h",
        "6",
        "--activity",
        "min",
        "--threads",
        "1",
        "--quiet",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    let row = &v["rows"][0];
    assert_eq!(row["status"], "ok", "{row}");
    assert_eq!(row["terminal_reason"], "reentry", "{row}");
    let days = row["days_flown"].as_f64().unwrap();
    assert!(days > 0.1 && days < 0.5, "{days}");
    let rhs = row["rhs_evals"].as_u64().unwrap();
    assert!(rhs < 100_000, "{rhs} right-hand sides");
}
