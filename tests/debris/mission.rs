//! The round trip's requirements (eqs 1–2), its case tables and `smartdust fly` on a
//! `[mission]` case.

use smartdust::debris::requirements::{badhwar_area_m2, delta_rp_badhwar_km};
use smartdust::fly::FlyCase;

use crate::fly::{json, smartdust, write_case};

#[test]
fn paper_delta_rp_243_km_for_the_500_kg_debris() {
    // Table 3: Δr_p 243 km for m_d = 500 kg, C_r = 1 (eq 1 with eq 2's area).
    let d = delta_rp_badhwar_km(1.0, 500.0).unwrap();
    assert!((d - 243.0).abs() < 0.05, "{d}");
    // Table 6: 241 to 246 km over 250–1000 kg (the text's A/m ends are swapped).
    let lo = delta_rp_badhwar_km(1.0, 1000.0).unwrap();
    let hi = delta_rp_badhwar_km(1.0, 250.0).unwrap();
    assert!(
        (lo - 240.8).abs() < 0.05 && (hi - 246.0).abs() < 0.05,
        "{lo} {hi}"
    );
    // Eq 2 itself: m = 37.97 A^1.86.
    let a = badhwar_area_m2(500.0);
    assert!((37.97 * a.powf(1.86) - 500.0).abs() < 1e-9);
}

const MISSION: &str = r#"
name = "mission test"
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
days = 20.0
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

fn err_line(text: &str, name: &str) -> (i32, String) {
    let p = write_case(name, text);
    let (code, _, err) = smartdust(&["fly", p.to_str().unwrap(), "--quiet"]);
    (code, err)
}

#[test]
fn regress_mission_bad_input_names_the_field() {
    let cases = [
        (
            "sail_area_m2 = 15000.0",
            "sail_area_m2 = -1.0",
            "mission.sail_area_m2",
        ),
        (
            "kind = \"debris_removal\"",
            "kind = \"asteroid\"",
            "mission.kind",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nweight = 1.0",
            "weight",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\n[sep]\nthrust_mn = 0.5\npropellant_kg = 5.0",
            "sep.isp_s",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\n[sep]\nthrust_mn = 0.5\nisp_s = 4000.0",
            "sep.propellant_kg",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nweight_multiplier_outward = -0.5",
            "mission.weight_multiplier_outward",
        ),
        (
            "distance_scaling = true",
            "distance_scaling = true\na_c_mm_s2 = 0.1",
            "sail.a_c_mm_s2",
        ),
    ];
    for (k, (from, to, field)) in cases.iter().enumerate() {
        let text = MISSION.replace(from, to);
        assert_ne!(text, MISSION);
        let (code, err) = err_line(&text, &format!("bad_{k}.toml"));
        assert_eq!(code, 2, "{to}: {err}");
        assert!(err.contains(field), "{to}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    // SEP without a mission: refused, naming the table.
    let plain = MISSION.split("[mission]").next().unwrap().replace(
        "distance_scaling = true",
        "distance_scaling = true\na_c_mm_s2 = 0.1",
    ) + "[sep]\nthrust_mn = 0.5\nisp_s = 4000.0\n";
    let e = FlyCase::from_toml_str(&plain, "t").unwrap_err();
    assert!(e.to_string().starts_with("sep"), "{e}");
}

#[test]
fn regress_outward_leg_ends_at_the_perigee_target_and_the_release_doubles_a_c() {
    let p = write_case("trip.toml", MISSION);
    let (code, out, err) = smartdust(&["fly", p.to_str().unwrap(), "--json", "--quiet"]);
    // 20 days: the outward leg (13 days) ends, the inward one does not: exit 3.
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("did not complete"), "{err}");
    let v = json(&out);
    assert_eq!(v["status"], "incomplete");
    assert_eq!(v["mission"]["complete"], false);
    assert!(v["mission"]["round_trip_days"].is_null());
    let legs = v["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 2);
    let (o, i) = (&legs[0], &legs[1]);
    assert_eq!(o["leg"], "outward");
    assert_eq!(o["terminal_reason"], "target_rp");
    assert_eq!(o["reached"], true);
    let drp = v["mission"]["delta_rp_km"].as_f64().unwrap();
    let rise = o["rp_end_km"].as_f64().unwrap() - o["rp_start_km"].as_f64().unwrap();
    // The event is located to the integrator's tolerance: far below a metre.
    assert!((rise - drp).abs() < 1e-3, "rise {rise} vs {drp}");
    let od = o["days"].as_f64().unwrap();
    assert!(od > 5.0 && od < 20.0, "{od}");
    assert_eq!(i["leg"], "inward");
    assert_eq!(i["terminal_reason"], "duration");
    assert_eq!(i["reached"], false);
    assert_eq!(o["mass_start_kg"], 1000.0);
    assert_eq!(i["mass_start_kg"], 500.0);
    // a_c = 2 P A/m: the release of half the mass doubles it (0.1368 → 0.2736 mm/s²).
    let (ao, ai) = (
        o["a_c_mm_s2"].as_f64().unwrap(),
        i["a_c_mm_s2"].as_f64().unwrap(),
    );
    assert!((ai - 2.0 * ao).abs() < 1e-15 && (ao - 2.0 * 4.56e-6 * 15.0 * 1e3).abs() < 1e-12);
    // The whole-trip keys of the spec are there, times from the mission epoch.
    assert!((v["days_flown"].as_f64().unwrap() - 20.0).abs() < 1e-9);
    assert_eq!(v["terminal_reason"], "duration");
    assert!(v["stats"]["rhs_evals"].as_u64().unwrap() > 1000);
}

#[test]
fn regress_law_and_escape_tables_bad_input_names_the_field() {
    let cases = [
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nlaw = \"bang_bang\"",
            "mission.law",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\ninner_a_km = 0.5",
            "mission.inner_a_km",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nlaw = \"piecewise\"\ninner_e = 1e-3\nouter_e = 1e-4",
            "mission.outer_e",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nlaw = \"piecewise\"\ninner_a_km = -0.1",
            "mission.inner_a_km",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\ntolerance_e = -5e-4",
            "mission.tolerance_e",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\noutward = \"e_up\"",
            "mission.outward",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\ndeficit = \"absolute\"",
            "mission.deficit",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nlaw = \"piecewise\"\noutward = \"rp\"",
            "mission.outward",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\ncontrol_hold_s = 0.0",
            "mission.control_hold_s",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\n[sep]\nthrust_mn = 0.5\nisp_s = -4000.0\npropellant_kg = 5.0",
            "sep.isp_s",
        ),
        (
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\n[sep]\nthrust_mn = 0.5\nisp_s = 4000.0\npropellant_kg = 600.0",
            "sep.propellant_kg",
        ),
    ];
    for (k, (from, to, field)) in cases.iter().enumerate() {
        let text = MISSION.replace(from, to);
        assert_ne!(text, MISSION);
        let (code, err) = err_line(&text, &format!("bad_law_{k}.toml"));
        assert_eq!(code, 2, "{to}: {err}");
        assert!(err.contains(field), "{to}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    // An escape check takes its sail from [sail]; the round trip's keys are refused.
    let esc = MISSION
        .replace("kind = \"debris_removal\"", "kind = \"earth_escape\"")
        .replace(
            "distance_scaling = true",
            "distance_scaling = true\na_c_mm_s2 = 1.0",
        );
    let (code, err) = err_line(&esc, "bad_escape.toml");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("mission.sail_area_m2"), "{err}");
}

#[test]
fn regress_piecewise_mission_flies_and_reports_its_law() {
    // Two days of the piecewise outward leg: still in the a phase (exit 3, incomplete),
    // and the report says which law flew.
    let text = MISSION
        .replace(
            "debris_mass_kg = 500.0",
            "debris_mass_kg = 500.0\nlaw = \"piecewise\"",
        )
        .replace("days = 20.0", "days = 2.0");
    let p = write_case("trip_piecewise.toml", &text);
    let (code, out, err) = smartdust(&["fly", p.to_str().unwrap(), "--json", "--quiet"]);
    assert_eq!(code, 3, "{err}");
    let v = json(&out);
    assert!(
        v["model"]["attitude"]
            .as_str()
            .unwrap()
            .starts_with("piecewise"),
        "{}",
        v["model"]
    );
    let legs = v["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 1);
    assert_eq!(legs[0]["terminal_reason"], "duration");
    // The a law raised a (and r_p) in two days.
    assert!(
        legs[0]["rp_end_km"].as_f64().unwrap() > legs[0]["rp_start_km"].as_f64().unwrap() + 10.0
    );
}

/// The outward leg of a reading, 20 days at most: (days, a − a0 km, e) at the release.
fn outward_of(reading: &str, name: &str) -> (f64, f64, f64) {
    let text = MISSION.replace(
        "debris_mass_kg = 500.0",
        &format!("debris_mass_kg = 500.0\n{reading}"),
    );
    let text = text.replace(
        "kind = \"debris_removal\"",
        "kind = \"debris_removal\"\nlegs = \"outward\"",
    );
    let p = write_case(name, &text);
    let (code, out, err) = smartdust(&["fly", p.to_str().unwrap(), "--json", "--quiet"]);
    assert_eq!(code, 0, "{reading}: {err}");
    let v = json(&out);
    let o = &v["legs"][0];
    assert_eq!(o["terminal_reason"], "target_rp", "{reading}");
    let a = o["final_elements"]["a_km"].as_f64().unwrap();
    let e = o["final_elements"]["e"].as_f64().unwrap();
    assert_eq!(
        v["mission"]["outward_terms"],
        reading.split('"').nth(1).unwrap_or("rp")
    );
    (o["days"].as_f64().unwrap(), a - 42167.0, e)
}

#[test]
fn regress_outward_readings_end_where_003_says_or_not() {
    // 003 (Fig. 10, Table 5): the AⁿD outward leg, identical to the r_p law's (§V.B.1),
    // ends quickly with a large a and e (Table 5: Δa ≈ 3 Δr_p, a e ≈ Δa − Δr_p). The
    // default (r_p law) does; the previous reading (e lowered) ends near-circular.
    let (d, da, e) = outward_of("", "out_rp.toml");
    assert!(d > 5.0 && d < 10.0, "rp: {d} d");
    assert!(da > 2.5 * 243.0 && e > 8e-3, "rp: Δa {da}, e {e}");
    // r_p = a(1 − e) at the release is the target (the event): Δa − a e = Δr_p.
    assert!((da - (42167.0 + da) * e - 243.0).abs() < 0.01, "{da} {e}");
    let (d, da, e) = outward_of("outward = \"a_up_e_down\"", "out_down.toml");
    assert!(
        d > 10.0 && da < 1.5 * 243.0 && e < 2e-3,
        "a_up_e_down: {d} d, Δa {da}, e {e}"
    );
    // a alone pumps e more than the r_p law.
    let (_, da_a, e_a) = outward_of("outward = \"a_only\"", "out_a.toml");
    assert!(
        da_a > 1.5 * 690.0 && e_a > 2e-2,
        "a_only: Δa {da_a}, e {e_a}"
    );
}
