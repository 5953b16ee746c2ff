//! The case schema: every alternative accepted, every bad value refused with one line
//! that names the field.

use super::{add, edit, json, smartdust, write_case, BASE};
use smartdust::error::CaseError;
use smartdust::fly::FlyCase;

fn parse(text: &str) -> Result<FlyCase, CaseError> {
    FlyCase::from_toml_str(text, "test")
}

fn refused(text: &str, field: &str) {
    match parse(text) {
        Ok(_) => panic!("accepted, expected an error naming {field}:\n{text}"),
        Err(e) => {
            let m = e.to_string();
            assert!(!m.contains('\n'), "not one line: {m}");
            assert!(m.contains(field), "{m:?} does not name {field}");
        }
    }
}

#[test]
fn regress_base_case_and_alternatives_are_accepted() {
    let c = parse(BASE).unwrap();
    assert_eq!(c.constants.preset, "seed001");
    assert!(c.sun && c.moon);
    // rp + ra
    let t = edit("a_km", "rp_km = 7000.0\nra_km = 9000.0").replace("e = 0.0\n", "");
    let c = parse(&t).unwrap();
    assert!((c.elements.a_km - 8000.0).abs() < 1e-12);
    assert!((c.elements.e - 0.125).abs() < 1e-15);
    // altitude, sso, ltan
    let t = edit("a_km", "altitude_km = 715.0")
        .replace("i_deg = 0.0", "sso = true")
        .replace("raan_deg = 0.0", "ltan_hours = 6.0")
        .replace("preset = \"seed001\"", "preset = \"seed000\"");
    let c = parse(&t).unwrap();
    assert!((c.elements.a_km - 7093.1363).abs() < 1e-9);
    // 000's SSO inclination at 715 km (spec: 98.2489° from the printed constants).
    assert!((c.elements.i_rad.to_degrees() - 98.2489).abs() < 5e-4);
    // area-to-mass instead of a_c: a_c = 2 (TSI/c) A/m.
    let t = edit("a_c_mm_s2", "area_to_mass_m2_kg = 1.0");
    let c = parse(&t).unwrap();
    match c.sail {
        smartdust::fly::case::SailModel::IdealFlat { a_c_mm_s2 } => {
            assert!((a_c_mm_s2 - 2.0 * 1360.8 / 299_792_458.0 * 1e3).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    // ecliptic frame, fixed attitude, J3, constants override.
    let t = edit("frame", "frame = \"ecliptic_j2000\"")
        .replace(
            "attitude = \"sun_pointing\"",
            "attitude = \"fixed\"\ncone_deg = 35.26\nclock_deg = 90.0\nframe = \"rtn\"",
        )
        .replace("gravity = \"j2\"", "gravity = \"j2\"\nj3 = true")
        .replace("preset = \"seed001\"", "preset = \"seed003\"\nj2 = 1.08e-3");
    let c = parse(&t).unwrap();
    assert_eq!(c.constants.j2, 1.08e-3);
    assert_eq!(c.constants.c20, -1.08e-3);
    assert_eq!(c.gravity.name(), "j2_j3");
}

#[test]
fn regress_every_bad_value_names_its_field() {
    refused(&edit("epoch", "epoch = \"2018-02-30T00:00:00Z\""), "epoch");
    refused(&edit("epoch", "epoch = \"yesterday\""), "epoch");
    refused(&edit("frame", "frame = \"icrf\""), "orbit.frame");
    refused(
        &edit("model = \"conical\"", "model = \"umbra\""),
        "shadow.model",
    );
    refused(&edit("a_c_mm_s2", "a_c_mm_s2 = 0.0"), "sail.a_c_mm_s2");
    refused(&edit("a_c_mm_s2", "a_c_mm_s2 = -0.05"), "sail.a_c_mm_s2");
    refused(
        &edit("a_c_mm_s2", "area_to_mass_m2_kg = -1.0"),
        "sail.area_to_mass_m2_kg",
    );
    refused(&edit("a_km", "a_km = 6000.0"), "orbit.a_km");
    refused(
        &edit("a_km", "rp_km = 6300.0\nra_km = 9000.0").replace("e = 0.0\n", ""),
        "orbit.rp_km",
    );
    refused(&edit("a_km", "altitude_km = -100.0"), "orbit.altitude_km");
    refused(&edit("e = 0.0", "e = 1.5"), "orbit.e");
    refused(&edit("i_deg", "i_deg = 190.0"), "orbit.i_deg");
    refused(
        &edit(
            "drag",
            "drag = \"nrlmsise00\"\nf107 = -5.0\nf107a = 150.0\nap = 4.0",
        ),
        "forces.f107",
    );
    refused(
        &edit("drag", "drag = \"nrlmsise00\"\nf107 = 150.0\nf107a = 150.0"),
        "forces.ap",
    );
    refused(&edit("drag", "drag = \"constant\""), "forces.density_kg_m3");
    refused(&edit("drag", "drag = \"jacchia\""), "forces.drag");
    refused(&edit("gravity", "gravity = \"egm2008\""), "forces.gravity");
    refused(
        &edit("third_bodies", "third_bodies = [\"mars\"]"),
        "forces.third_bodies[0]",
    );
    refused(
        &edit("third_bodies", "third_bodies = [\"sun\", \"sun\"]"),
        "forces.third_bodies[1]",
    );
    refused(
        &edit("attitude", "attitude = \"tumbling\""),
        "control.attitude",
    );
    refused(
        &edit("attitude", "attitude = \"fixed\""),
        "control.cone_deg",
    );
    refused(&add("control", "cone_deg = 10.0"), "control.cone_deg");
    refused(
        &edit("state_form", "state_form = \"kepler\""),
        "run.state_form",
    );
    refused(&edit("days", "days = 0.0"), "run.days");
    refused(&edit("preset", "preset = \"seed004\""), "constants.preset");
    refused(&add("constants", "mu_km3_s2 = -1.0"), "constants.mu_km3_s2");
    refused(&add("orbit", "ltan_hours = 6.0"), "orbit.ltan_hours");
    refused(&add("run", "target_e = 1.2"), "run.target_e");
}

#[test]
fn regress_unknown_keys_are_refused() {
    for (section, key) in [
        ("orbit", "semi_major_axis = 7000.0"),
        ("forces", "solar_wind = true"),
        ("sail", "reflectivity = 0.9"),
        ("shadow", "penumbra = false"),
        ("control", "law = \"x\""),
        ("run", "step_s = 10.0"),
        ("constants", "g0 = 9.8"),
    ] {
        let e = parse(&add(section, key))
            .err()
            .unwrap_or_else(|| panic!("{key} accepted"));
        let name = key.split(' ').next().unwrap();
        assert!(e.to_string().contains(name), "{e}");
    }
    assert!(parse(&format!("colour = \"red\"\n{BASE}")).is_err());
}

#[test]
fn regress_cli_bad_input_exits_2_with_one_line_and_json_error() {
    let p = write_case(
        "bad_shadow.toml",
        &edit("model = \"conical\"", "model = \"umbra\""),
    );
    let (code, out, err) = smartdust(&["fly", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("shadow.model"), "{err}");
    let v = json(&out);
    assert_eq!(v["kind"], "bad_input");
    assert_eq!(v["field"], "shadow.model");
    let p = write_case("ok.toml", BASE);
    let (code, _, err) = smartdust(&["fly", p.to_str().unwrap(), "--days", "-1", "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--days"), "{err}");
}
