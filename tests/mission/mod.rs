//! The guidance loop: in seed 002's idealised sky with no perturbation it must repeat the
//! design-orbit law of the planar solve (an independent path: `shoot::solve` on the exact
//! case); a resumed run continues bit for bit; the CLI's JSON carries the spec's keys and
//! bad input exits 2.

use std::process::Command;

use smartdust::case::Case;
use smartdust::mission::{self, Checkpoint, MissionCase, MissionSettings, Perturbations};

const CASE: &str = r#"
name = "test"
epoch = "2026-03-20T00:00:00Z"
[orbit]
rp_re = 11.0
ra_re = 23.0
[thrust]
n = 1.8
a_pmin_mm_s2 = 0.0794
[sky]
ephemeris = "ideal"
[perturbations]
shadow = false
j2 = false
sun = false
moon = false
distance_scaling = false
[run]
days = 9.0
"#;

fn smartdust(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(args)
        .output()
        .expect("the smartdust binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn design_on_fraction() -> f64 {
    let text = std::fs::read_to_string("cases/spsd1_exact.toml").unwrap();
    let case = Case::from_toml_str(&text, "spsd1_exact").unwrap();
    smartdust::shoot::solve(&case)
        .unwrap()
        .law
        .law()
        .on_fraction()
}

#[test]
fn analytic_ideal_sky_without_perturbations_repeats_the_seed_002_law() {
    let case = MissionCase::from_toml_str(CASE, "test").unwrap();
    let settings = MissionSettings::new(case);
    let rep = mission::run(&settings, &[], &mut |_| Ok(())).unwrap();
    let on = design_on_fraction();
    println!(
        "{} revolutions, max apse error {:e} deg, on-fractions {:?} vs design {on}",
        rep.revolutions,
        rep.max_apse_error_deg,
        rep.per_revolution
            .iter()
            .map(|r| r.on_fraction)
            .collect::<Vec<_>>()
    );
    assert_eq!(rep.revolutions, 3);
    assert_eq!(rep.failed_revolutions, 0);
    assert!(rep.max_apse_error_deg < 1e-6, "{}", rep.max_apse_error_deg);
    for r in &rep.per_revolution {
        assert_eq!(r.status, "converged");
        assert!(
            (r.on_fraction - on).abs() < 1e-6,
            "{} vs {on}",
            r.on_fraction
        );
        assert!((r.e - 12.0 / 34.0).abs() < 1e-9);
        assert!(r.eclipse_minutes == 0.0 && r.i_ecliptic_deg < 1e-9);
        // Revolution length: seed 002's t_f = 4.212 d.
        assert!(
            (r.duration_days - 4.2121).abs() < 1e-3,
            "{}",
            r.duration_days
        );
    }
}

#[test]
fn regress_resumed_run_continues_bit_for_bit() {
    let mut case = MissionCase::from_toml_str(CASE, "test").unwrap();
    case.sky = mission::Sky::Real;
    let mut s = MissionSettings::new(case);
    s.perturbations = Perturbations {
        shadow: true,
        ..Perturbations::NONE
    };
    s.days = 5.0;
    let mut cps: Vec<Checkpoint> = Vec::new();
    mission::run(&s, &[], &mut |c| {
        cps.push(c.clone());
        Ok(())
    })
    .unwrap();
    assert_eq!(cps.len(), 2);
    // Through the journal's text form, as the CLI stores it.
    let stored: Vec<Checkpoint> = cps
        .iter()
        .map(|c| serde_json::from_str(&serde_json::to_string(c).unwrap()).unwrap())
        .collect();
    s.days = 9.0;
    let resumed = mission::run(&s, &stored, &mut |_| Ok(())).unwrap();
    let straight = mission::run(&s, &[], &mut |_| Ok(())).unwrap();
    assert_eq!(resumed.resumed_revolutions, 2);
    assert_eq!(resumed.revolutions, 3);
    for (a, b) in resumed.per_revolution.iter().zip(&straight.per_revolution) {
        assert_eq!(a.apse_error_end_deg, b.apse_error_end_deg);
        assert_eq!(a.a_km, b.a_km);
        assert_eq!(a.switches_deg, b.switches_deg);
    }
    assert_eq!(resumed.final_e, straight.final_e);
    // The shadow is crossed near apogee on every revolution.
    assert!(straight
        .per_revolution
        .iter()
        .all(|r| r.eclipse_minutes > 60.0));
}

#[test]
fn regress_mission_json_has_the_spec_keys() {
    let dir = std::env::temp_dir().join(format!("sd_mission_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("ideal.toml");
    std::fs::write(&case, CASE).unwrap();
    let (code, out, err) = smartdust(&[
        "mission",
        case.to_str().unwrap(),
        "--days",
        "5",
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "revolutions",
        "max_apse_error_deg",
        "mean_on_fraction",
        "failed_revolutions",
        "eclipse_hours",
        "per_revolution",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let rows = v["per_revolution"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for k in [
        "perigee_epoch",
        "apse_error_deg",
        "a_km",
        "e",
        "i_ecliptic_deg",
        "on_fraction",
        "eclipse_minutes",
        "status",
    ] {
        assert!(rows[0].get(k).is_some(), "missing per_revolution.{k}");
    }
    assert_eq!(rows[0]["perigee_epoch"], "2026-03-20T00:00:00.000Z");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn regress_mission_bad_input_exits_2_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("sd_mission_bad_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (CASE.replace("n = 1.8", "n = 2.5"), "thrust.n"),
        (
            CASE.replace("rp_re = 11.0", "rp_re = 11.0\nperigee = 1"),
            "perigee",
        ),
        (
            CASE.replace("a_pmin_mm_s2 = 0.0794", "a_pmin_mm_s2 = -1"),
            "thrust.a_pmin_mm_s2",
        ),
        (CASE.replace("2026-03-20T00:00:00Z", "2026-13-20"), "epoch"),
        (CASE.replace("\"ideal\"", "\"fake\""), "sky.ephemeris"),
    ];
    for (i, (text, field)) in cases.iter().enumerate() {
        let p = dir.join(format!("bad{i}.toml"));
        std::fs::write(&p, text).unwrap();
        let (code, _, err) = smartdust(&["mission", p.to_str().unwrap(), "--quiet"]);
        assert_eq!(code, 2, "{field}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(field), "{field} not named in {err}");
    }
    let good = dir.join("good.toml");
    std::fs::write(&good, CASE).unwrap();
    for (flag, value) in [
        ("--days", "-1"),
        ("--perturbations", "wind"),
        ("--model-passes", "9"),
        ("--aim-off", "apse"),
    ] {
        let (code, _, err) =
            smartdust(&["mission", good.to_str().unwrap(), flag, value, "--quiet"]);
        assert_eq!(code, 2, "{flag}: {err}");
        assert!(err.contains(flag), "{flag} not named in {err}");
    }
    for list in ["wind", "apse,apse", ""] {
        let (code, _, err) = smartdust(&[
            "mission",
            good.to_str().unwrap(),
            "--model-passes",
            "1",
            "--aim-off",
            list,
            "--quiet",
        ]);
        assert_eq!(code, 2, "--aim-off {list:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("--aim-off"), "--aim-off not named in {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Moon moves the apse line by up to ~0.6° in one revolution, which the model-blind
/// re-solve cannot see. One full-model prediction per revolution with only the apse line
/// aimed off (`--model-passes 1 --aim-off apse`) must take that out: over the first 17
/// days of the real sky with the Moon alone, the blind loop ends a revolution 0.64° off
/// the Sun line and the aimed-off one 0.15° (measured when this test was written).
#[test]
fn regress_aiming_off_the_apse_line_takes_out_the_moons_miss() {
    let end_errors = |extra: &[&str]| -> Vec<f64> {
        let mut args = vec![
            "mission",
            "cases/spsd1_real_sky.toml",
            "--days",
            "17",
            "--perturbations",
            "moon",
            "--json",
        ];
        args.extend_from_slice(extra);
        let (code, out, err) = smartdust(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["failed_revolutions"], 0);
        v["per_revolution"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["apse_error_end_deg"].as_f64().unwrap().abs())
            .collect()
    };
    let worst = |e: &[f64]| e.iter().cloned().fold(0.0, f64::max);
    let blind = end_errors(&[]);
    let aimed = end_errors(&["--model-passes", "1", "--aim-off", "apse"]);
    assert_eq!(blind.len(), 5);
    assert_eq!(aimed.len(), 5);
    assert!(worst(&blind) > 0.5, "blind loop: {blind:?}");
    assert!(worst(&aimed) < 0.25, "aimed-off loop: {aimed:?}");
}
