//! `smartdust sweep003`: the seasonal and escape sweeps through the CLI (CSV columns with
//! units, exit codes, bad input naming the flag).

use crate::fly::{json, smartdust, write_case};

const TRIP: &str = r#"
name = "sweep test"
epoch = "2000-06-21T00:00:00Z"
[orbit]
a_km = 42167.0
i_deg = 0.0
[forces]
gravity = "j2"
third_bodies = ["sun", "moon"]
ephemeris = "two_body_sun"
[sail]
model = "ideal_flat"
distance_scaling = true
[shadow]
model = "segment"
[run]
days = 3.0
state_form = "meoe_time"
rtol = 1e-9
[mission]
kind = "debris_removal"
sail_area_m2 = 15000.0
sailcraft_mass_kg = 500.0
debris_mass_kg = 500.0
[constants]
preset = "seed003"
"#;

const ESCAPE: &str = r#"
name = "escape test"
epoch = "2000-06-21T00:00:00Z"
[orbit]
a_km = 42167.0
i_deg = 0.0
[forces]
gravity = "point_mass"
ephemeris = "two_body_sun"
[sail]
model = "ideal_flat"
a_c_mm_s2 = 1.0
[shadow]
model = "none"
[run]
days = 400.0
state_form = "meoe_time"
rtol = 1e-9
integrator = "dop853"
[mission]
kind = "earth_escape"
[constants]
preset = "seed003"
"#;

#[test]
fn regress_seasonal_sweep_rows_csv_and_exit_3_when_incomplete() {
    let p = write_case("sweep_trip.toml", TRIP);
    let csv = p.with_file_name("sweep_trip.csv");
    let _ = std::fs::remove_file(&csv);
    let (code, out, err) = smartdust(&[
        "sweep003",
        p.to_str().unwrap(),
        "--from",
        "2000-06-21T00:00:00Z",
        "--to",
        "2000-07-01T00:00:00Z",
        "--step-days",
        "10",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    // 3 days: no round trip completes (the outward leg alone takes ~13 days).
    assert_eq!(code, 3, "{err}");
    let v = json(&out);
    assert_eq!(v["kind"], "seasonal");
    assert_eq!(v["points"], 2);
    assert_eq!(v["incomplete"], 2);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows[0]["start_epoch_utc"], "2000-06-21T00:00:00.000Z");
    assert_eq!(rows[1]["start_epoch_utc"], "2000-07-01T00:00:00.000Z");
    assert!((rows[1]["start_day_of_year_days"].as_f64().unwrap() - 182.0).abs() < 1e-9);
    assert_eq!(rows[0]["complete"], false);
    assert_eq!(rows[0]["terminal_reason"], "duration");
    assert!(rows[0]["max_delta_a_km"].as_f64().unwrap() > 1.0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("index,start_epoch_utc,sail_area_m2,sep,start_day_of_year_days,outward_days,inward_days,round_trip_days,complete"), "{header}");
    assert_eq!(text.lines().count(), 3);
}

#[test]
fn regress_escape_sweep_times_fall_with_a_c() {
    let p = write_case("sweep_escape.toml", ESCAPE);
    let (code, out, err) = smartdust(&[
        "sweep003",
        p.to_str().unwrap(),
        "--a-c-mm-s2",
        "5,10",
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let rows = v["rows"].as_array().unwrap();
    let t: Vec<f64> = rows
        .iter()
        .map(|r| r["escape_days"].as_f64().unwrap())
        .collect();
    assert!(rows
        .iter()
        .all(|r| r["escaped"] == true && r["terminal_reason"] == "escape"));
    // Roughly inverse in a_c, as an energy argument gives.
    assert!(t[0] > 1.5 * t[1] && t[0] < 3.0 * t[1], "{t:?}");
}

#[test]
fn regress_sweep003_bad_input_names_the_flag() {
    let trip = write_case("sweep_bad.toml", TRIP);
    let esc = write_case("sweep_bad_esc.toml", ESCAPE);
    let (t, e) = (trip.to_str().unwrap(), esc.to_str().unwrap());
    let cases: [(&[&str], &str); 8] = [
        (
            &[
                "sweep003",
                t,
                "--epochs",
                "2000-01-01T00:00:00Z",
                "--sail-area-m2",
                "0",
            ],
            "--sail-area-m2",
        ),
        (
            &[
                "sweep003",
                t,
                "--epochs",
                "2000-01-01T00:00:00Z",
                "--sep",
                "primer",
            ],
            "--sep",
        ),
        (
            &[
                "sweep003",
                t,
                "--epochs",
                "2000-01-01T00:00:00Z",
                "--sep",
                "both",
            ],
            "--sep",
        ),
        (
            &[
                "sweep003",
                t,
                "--from",
                "2000-01-01T00:00:00Z",
                "--to",
                "2000-02-01T00:00:00Z",
                "--step-days",
                "-1",
            ],
            "--step-days",
        ),
        (&["sweep003", t, "--from", "2000-01-01T00:00:00Z"], "--to"),
        (&["sweep003", t, "--a-c-mm-s2", "1"], "--a-c-mm-s2"),
        (&["sweep003", e, "--a-c-mm-s2", "-1"], "--a-c-mm-s2"),
        (
            &["sweep003", e, "--epochs", "2000-01-01T00:00:00Z"],
            "--epochs",
        ),
    ];
    for (args, flag) in cases {
        let (code, _, err) = smartdust(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

const TRIP_SEP: &str = r#"
[sep]
thrust_mn = 0.5
isp_s = 4000.0
propellant_kg = 20.0
"#;

#[test]
fn regress_area_sweep_grid_pairs_sep_variants_and_means_per_area() {
    let p = write_case("sweep_area.toml", &format!("{TRIP}{TRIP_SEP}"));
    let (code, out, err) = smartdust(&[
        "sweep003",
        p.to_str().unwrap(),
        "--epochs",
        "2000-06-21T00:00:00Z",
        "--sail-area-m2",
        "7500,15000",
        "--sep",
        "off,sail_normal",
        "--days",
        "0.5",
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 3, "{err}");
    let v = json(&out);
    let rows = v["rows"].as_array().unwrap();
    let got: Vec<(f64, &str)> = rows
        .iter()
        .map(|r| {
            (
                r["sail_area_m2"].as_f64().unwrap(),
                r["sep"].as_str().unwrap(),
            )
        })
        .collect();
    // SEP variants fastest: an interrupted sweep holds matched pairs.
    assert_eq!(
        got,
        [
            (7500.0, "none"),
            (7500.0, "sail_normal"),
            (15000.0, "none"),
            (15000.0, "sail_normal")
        ]
    );
    // Twice the area, twice a_c: the half-day's largest Δa nearly doubles (the
    // osculating a's own J2 and lunisolar swing does not scale: 15.1 → 27.4 km).
    let da = |k: usize| rows[k]["max_delta_a_km"].as_f64().unwrap();
    assert!(
        da(2) / da(0) > 1.6 && da(2) / da(0) < 2.1,
        "{} {}",
        da(0),
        da(2)
    );
    // SEP burns propellant, the sail alone none.
    assert_eq!(rows[0]["propellant_used_kg"].as_f64().unwrap(), 0.0);
    assert!(rows[1]["propellant_used_kg"].as_f64().unwrap() > 0.0);
    let means = v["area_means"].as_array().unwrap();
    assert_eq!(means.len(), 4);
    assert_eq!(means[0]["complete"], 0);
    assert_eq!(means[0]["points"], 1);
}

#[test]
fn area_means_average_complete_trips_only() {
    use smartdust::debris::sweep::{area_means, SeasonalRow};
    let row = |sep: &str, area: f64, days: f64, complete: bool| SeasonalRow {
        start_epoch_utc: String::new(),
        sail_area_m2: area,
        sep: sep.into(),
        start_day_of_year_days: 0.0,
        outward_days: 10.0,
        inward_days: days - 10.0,
        round_trip_days: if complete { days } else { f64::NAN },
        complete,
        terminal_reason: String::new(),
        max_delta_a_km: 0.0,
        max_delta_e: 0.0,
        propellant_used_kg: 0.0,
        eclipse_count: 0,
        eclipse_hours: 0.0,
        rhs_evals: 0,
        wall_ms: 0.0,
        error: String::new(),
    };
    let rows: Vec<(usize, SeasonalRow)> = [
        row("none", 7500.0, 400.0, true),
        row("primer", 7500.0, 300.0, true),
        row("none", 7500.0, 500.0, true),
        row("primer", 7500.0, 999.0, false),
        row("none", 15000.0, 350.0, true),
    ]
    .into_iter()
    .enumerate()
    .collect();
    let m = area_means(&rows);
    assert_eq!(m.len(), 3);
    assert_eq!((m[0].sep.as_str(), m[0].sail_area_m2), ("none", 7500.0));
    assert_eq!(m[0].mean_round_trip_days, 450.0);
    assert_eq!((m[0].complete, m[0].points), (2, 2));
    assert_eq!(m[1].sep, "primer");
    assert_eq!(m[1].mean_round_trip_days, 300.0);
    assert_eq!((m[1].complete, m[1].points), (1, 2));
    assert_eq!(m[2].mean_round_trip_days, 350.0);
}
