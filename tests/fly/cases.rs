//! The shipped seed cases flown for a short time, the JSON keys of the spec's contract and
//! the CSV header's units.

use super::{json, smartdust, write_case, BASE};

const ELEMENT_KEYS: [&str; 6] = ["a_km", "e", "i_deg", "raan_deg", "argp_deg", "nu_deg"];

fn fly_json(case: &str, days: &str) -> serde_json::Value {
    let (code, out, err) = smartdust(&["fly", case, "--days", days, "--json", "--quiet"]);
    assert_eq!(code, 0, "{case}: {err}");
    json(&out)
}

#[test]
fn regress_fly_json_has_the_spec_keys() {
    let p = write_case("keys.toml", BASE);
    let v = fly_json(p.to_str().unwrap(), "0.5");
    for k in [
        "status",
        "terminal_reason",
        "initial_elements",
        "final_elements",
        "delta_a_km",
        "delta_e",
        "delta_i_deg",
        "delta_raan_deg",
        "eclipses",
        "stats",
        "model",
    ] {
        assert!(!v[k].is_null(), "missing {k}: {v}");
    }
    for k in ELEMENT_KEYS {
        assert!(v["initial_elements"][k].is_number(), "{k}");
        assert!(v["final_elements"][k].is_number(), "{k}");
    }
    for k in ["count", "total_hours", "longest_minutes", "list"] {
        assert!(!v["eclipses"][k].is_null(), "eclipses.{k}");
    }
    for k in ["rhs_evals", "steps", "wall_ms"] {
        assert!(v["stats"][k].is_number(), "stats.{k}");
    }
    assert_eq!(v["status"], "ok");
    assert_eq!(v["terminal_reason"], "duration");
    assert_eq!(v["model"]["integrator"], "adams");
    assert_eq!(v["model"]["state_form"], "cartesian");
    assert!(v["stats"]["rhs_evals"].as_u64().unwrap() > 10);
}

#[test]
fn regress_fly_csv_header_has_units_and_one_row_per_sample() {
    let p = write_case("csv.toml", BASE);
    let csv = p.with_extension("csv");
    let (code, out, err) = smartdust(&[
        "fly",
        p.to_str().unwrap(),
        "--days",
        "0.25",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for c in [
        "epoch_utc",
        "t_days",
        "a_km",
        "e",
        "i_deg",
        "raan_deg",
        "argp_deg",
        "nu_deg",
        "eclipse",
    ] {
        assert!(header.contains(&c), "{c} not in {header:?}");
    }
    for term in ["j2", "sun", "moon", "sail"] {
        let c = format!("accel_{term}_km_s2");
        assert!(header.contains(&c.as_str()), "{c} not in {header:?}");
    }
    let rows = text.lines().count() - 1;
    assert_eq!(
        rows as u64,
        json(&out)["stats"]["samples"].as_u64().unwrap()
    );
    // 6 h at the default 60 min sampling: the start, 6 samples (the last is the end).
    assert_eq!(rows, 7);
}

#[test]
fn regress_every_shipped_seed_case_flies() {
    for (case, days) in [
        ("cases/seed000_acs3.toml", "0.1"),
        ("cases/seed001_geo_vernal.toml", "1"),
        ("cases/seed003_geo.toml", "1"),
        ("cases/seed002_spsd1.toml", "1"),
    ] {
        let v = fly_json(case, days);
        assert_eq!(v["terminal_reason"], "duration", "{case}");
        let a0 = v["initial_elements"]["a_km"].as_f64().unwrap();
        let a1 = v["final_elements"]["a_km"].as_f64().unwrap();
        assert!(
            a1.is_finite() && (a1 - a0).abs() < 0.05 * a0,
            "{case}: {a0} → {a1}"
        );
    }
}

#[test]
fn regress_seed001_equinox_geo_is_eclipsed_daily() {
    // At the equinox GEO crosses the shadow once a day for about 70 minutes (the closed
    // form 2 asin(R⊕/r)/n gives 69.4 min for the cylinder; the cone with the penumbra as
    // umbra is longer).
    let v = fly_json("cases/seed001_geo_vernal.toml", "2");
    let n = v["eclipses"]["count"].as_u64().unwrap();
    assert_eq!(n, 2, "{v}");
    let longest = v["eclipses"]["longest_minutes"].as_f64().unwrap();
    assert!((69.0..75.0).contains(&longest), "{longest}");
    let list = v["eclipses"]["list"].as_array().unwrap();
    assert!(list[0]["entry"].as_str().unwrap().starts_with("2018-03-2"));
}
