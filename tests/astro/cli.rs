//! `smartdust ephem` as scripts drive it: the JSON keys of the spec's "Interfaces", the
//! frames, and one-line errors naming the flag with exit 2.

use std::process::Command;

use nalgebra::Vector3;
use smartdust::astro::ephem::{moon_eme2000_km, sun_eme2000_km, sun_two_body_eme2000_km};
use smartdust::astro::frames::eme2000_to_ecliptic_j2000;
use smartdust::astro::time::parse_epoch_utc;

fn smartdust(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(args)
        .output()
        .expect("run smartdust");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn vec3(v: &serde_json::Value) -> Vector3<f64> {
    let a: Vec<f64> = v
        .as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    assert_eq!(a.len(), 3);
    Vector3::new(a[0], a[1], a[2])
}

#[test]
fn analytic_ephem_json_rows_equal_the_library() {
    let epochs = ["2018-03-20T16:15:00Z", "2000-06-21T00:00:00Z"];
    let (code, out, err) = smartdust(&[
        "ephem", "--epoch", epochs[0], "--epoch", epochs[1], "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).expect("one JSON object");
    assert_eq!(v["frame"], "eme2000");
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    for (row, s) in rows.iter().zip(epochs) {
        let e = parse_epoch_utc("e", s).unwrap();
        assert_eq!(
            row["epoch"].as_str().unwrap(),
            smartdust::astro::time::format_iso_utc(e)
        );
        assert!((vec3(&row["sun_km"]) - sun_eme2000_km(e)).norm() < 1e-3);
        assert!((vec3(&row["moon_km"]) - moon_eme2000_km(e)).norm() < 1e-6);
    }
    assert_eq!(rows[0]["epoch"], "2018-03-20T16:15:00.000Z");
    assert!(v["model"]["sun"].as_str().unwrap().contains("Meeus"));
}

#[test]
fn analytic_ephem_ecliptic_frame_and_two_body_sun() {
    let s = "2022-07-01T00:00:00Z";
    let e = parse_epoch_utc("e", s).unwrap();
    let (code, out, err) = smartdust(&[
        "ephem",
        "--epoch",
        s,
        "--frame",
        "ecliptic_j2000",
        "--sun",
        "two_body",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["frame"], "ecliptic_j2000");
    let sun = vec3(&v["rows"][0]["sun_km"]);
    assert!((sun - eme2000_to_ecliptic_j2000(&sun_two_body_eme2000_km(e))).norm() < 1e-3);
    // The two-body Sun stays in the J2000 ecliptic.
    assert!(sun.z.abs() < 1e-6 * sun.norm());
    let moon = vec3(&v["rows"][0]["moon_km"]);
    assert!((moon - eme2000_to_ecliptic_j2000(&moon_eme2000_km(e))).norm() < 1e-6);
}

#[test]
fn analytic_ephem_table_without_json() {
    let (code, out, err) = smartdust(&["ephem", "--epoch", "2018-03-20T16:15:00Z"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("frame eme2000"), "{out}");
    assert!(
        out.lines()
            .any(|l| l.starts_with("2018-03-20T16:15:00.000Z")),
        "{out}"
    );
}

#[test]
fn analytic_ephem_bad_input_exits_2_naming_the_flag() {
    for (args, flag) in [
        (vec!["ephem", "--epoch", "2018-02-30T00:00:00Z"], "--epoch"),
        (vec!["ephem", "--epoch", "yesterday", "--json"], "--epoch"),
        (
            vec![
                "ephem",
                "--epoch",
                "2018-03-20T00:00:00Z",
                "--frame",
                "icrf",
            ],
            "--frame",
        ),
        (vec!["ephem"], "--epoch"),
    ] {
        let (code, _out, err) = smartdust(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}
