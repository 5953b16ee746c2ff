//! `smartdust fly` and its 3D case schema: bad inputs refused naming the field (exit 2),
//! unknown keys refused, the JSON and CSV contract, and every shipped seed case flown.

mod acs3;
mod cases;
mod events;
mod laws;
mod parametric;
mod point_orbit;
mod schema;
mod targets;

use std::process::Command;

pub fn smartdust(args: &[&str]) -> (i32, String, String) {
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

pub fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s.trim()).unwrap_or_else(|e| panic!("not one JSON object ({e}): {s}"))
}

/// A GEO case with every section, to be edited line by line by the tests.
pub const BASE: &str = r#"
name = "GEO coast"
epoch = "2018-01-01T00:00:00Z"
[orbit]
frame = "eme2000"
a_km = 42164.1696
e = 0.0
i_deg = 0.0
raan_deg = 0.0
argp_deg = 0.0
nu_deg = 0.0
[forces]
gravity = "j2"
third_bodies = ["sun", "moon"]
drag = "none"
[sail]
model = "ideal_flat"
a_c_mm_s2 = 0.05
distance_scaling = true
[shadow]
model = "conical"
[control]
attitude = "sun_pointing"
[run]
days = 1.0
state_form = "cartesian"
[constants]
preset = "seed001"
"#;

/// `BASE` with its first line `key = ...` (or the exact line `key` when it holds an `=`)
/// replaced by `line`.
pub fn edit(key: &str, line: &str) -> String {
    let mut found = false;
    let out: Vec<String> = BASE
        .lines()
        .map(|l| {
            let hit = if key.contains('=') {
                l == key
            } else {
                l.starts_with(&format!("{key} ="))
            };
            if hit && !found {
                found = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no key {key} in BASE");
    out.join("\n")
}

/// `BASE` with `line` added at the end of `[section]`.
pub fn add(section: &str, line: &str) -> String {
    BASE.replace(&format!("[{section}]\n"), &format!("[{section}]\n{line}\n"))
}

pub fn write_case(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("smartdust-fly-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
