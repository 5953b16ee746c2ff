//! `[control] attitude = "locally_optimal"` (seed 000's laws with drag) wired into `fly`:
//! the spec's block loads, bad input is refused naming the field, the law's normal
//! maximises the engine's own rate of the element, eclipses leave drag-only or coast
//! dynamics, and targets stop the run.

use super::{json, smartdust, write_case};
use smartdust::error::CaseError;
use smartdust::fly::build::build;
use smartdust::fly::control::locally_optimal::primer_with_limits;
use smartdust::fly::FlyCase;
use smartdust::steering::names::PrimerChoice;

/// An ACS3-like dawn-dusk LEO case (000 eq 32 without J2), drag and control edited by
/// the tests.
fn leo(forces: &str, control: &str) -> String {
    format!(
        r#"
name = "LEO law test"
epoch = "2022-07-01T12:00:00Z"
[orbit]
a_km = 7093.1363
e = 0.0
i_deg = 98.2489
raan_deg = 10.5029
argp_deg = 0.0
nu_deg = 0.0
[forces]
gravity = "point_mass"
{forces}
[sail]
model = "ideal_flat"
a_c_mm_s2 = 0.05
[shadow]
model = "conical_penumbra_as_umbra"
[control]
{control}
[run]
days = 1.0
[constants]
preset = "seed000"
"#
    )
}

fn parse(text: &str) -> Result<FlyCase, CaseError> {
    FlyCase::from_toml_str(text, "test")
}

fn refused(text: &str, field: &str) {
    match parse(text).and_then(|c| build(&c, 0.1).map(|_| ())) {
        Ok(_) => panic!("accepted, expected an error naming {field}:\n{text}"),
        Err(e) => {
            let m = e.to_string();
            assert!(!m.contains('\n'), "not one line: {m}");
            assert!(m.contains(field), "{m:?} does not name {field}");
        }
    }
}

/// The spec's Interfaces `[control]` block, with `attitude = "locally_optimal"`.
const SPEC_CONTROL: &str = r#"attitude = "locally_optimal"                # sun_pointing | fixed | locally_optimal | ...
primer = "a"                             # a | e | i | rp, "-a" to decrease, ... (locally_optimal)
drag_regime = "auto"                     # auto (by the ratio R) | srp | aero | full"#;

#[test]
fn regress_spec_control_block_loads_and_builds() {
    for forces in [
        "drag = \"none\"",
        "drag = \"constant\"\ndensity_kg_m3 = 1e-13",
    ] {
        let c = parse(&leo(forces, SPEC_CONTROL)).unwrap();
        assert_eq!(c.control.name(), "locally_optimal");
        assert!(c.control.describe().contains("primer a, drag_regime auto"));
        build(&c, 0.1).unwrap();
    }
    // The example as printed pairs `primer` with sun_pointing: a key of another law.
    let spec_as_printed = SPEC_CONTROL.replace("\"locally_optimal\"", "\"sun_pointing\"");
    refused(&leo("drag = \"none\"", &spec_as_printed), "control.primer");
}

#[test]
fn regress_bad_control_input_names_the_field_and_bound() {
    let lo = |extra: &str| {
        leo(
            "drag = \"none\"",
            &format!("attitude = \"locally_optimal\"\n{extra}"),
        )
    };
    let cases = [
        (
            leo("drag = \"none\"", "attitude = \"optimal\""),
            "control.attitude",
        ),
        (lo(""), "control.primer"),
        (lo("primer = \"raan\""), "control.primer"),
        (lo("primer = \"--a\""), "control.primer"),
        (
            lo("primer = \"a\"\ndrag_regime = \"SRP\""),
            "control.drag_regime",
        ),
        (lo("primer = \"a\"\noptimum = \"grid\""), "control.optimum"),
        (lo("primer = \"a\"\ncone_deg = 30.0"), "control.cone_deg"),
        (
            leo(
                "drag = \"none\"",
                "attitude = \"fixed\"\ncone_deg = 30.0\nprimer = \"a\"",
            ),
            "control.primer",
        ),
        (lo("primer = \"a\"\nr_min = -1.0"), "control.r_min"),
        (
            lo("primer = \"a\"\nr_min = 2.0\nr_max = 1.0"),
            "control.r_max",
        ),
        (
            lo("primer = \"a\"\npoint_angle_step_deg = 1.0"),
            "control.point_angle_step_deg",
        ),
        (
            lo("primer = \"a\"\noptimum = \"point\"\npoint_angle_step_deg = -1.0"),
            "control.point_angle_step_deg",
        ),
        (
            lo("primer = \"a\"\noptimum = \"point\"\npoint_ratio_step = 1.0"),
            "control.point_ratio_step",
        ),
        (lo("primer = \"e\"\noptimum = \"point\""), "control.optimum"),
        (lo("primer = \"a\"\ntarget_e = 0.1"), "control.target_e"),
        (
            lo("primer = \"a\"\ntarget_a_km = -7000.0"),
            "control.target_a_km",
        ),
        (lo("primer = \"e\"\ntarget_e = 1.5"), "control.target_e"),
        (
            leo(
                "drag = \"none\"",
                "attitude = \"locally_optimal\"\nprimer = \"a\"",
            )
            .replace(
                "model = \"ideal_flat\"\na_c_mm_s2 = 0.05",
                "model = \"none\"",
            ),
            "sail.model",
        ),
    ];
    for (text, field) in cases {
        refused(&text, field);
    }
    // The CLI: exit 2 and one line naming the field.
    let p = write_case("bad_primer.toml", &lo("primer = \"x\""));
    let (code, out, err) = smartdust(&["fly", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("control.primer"), "{err}");
}

#[test]
fn regress_target_met_at_start_exits_0_with_zero_duration_and_says_so() {
    let text = leo(
        "drag = \"none\"",
        "attitude = \"locally_optimal\"\nprimer = \"a\"\ntarget_a_km = 7000.0",
    );
    let p = write_case("target_met.toml", &text);
    let (code, out, err) = smartdust(&["fly", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let j = json(&out);
    assert_eq!(j["days_flown"].as_f64(), Some(0.0));
    assert_eq!(j["terminal_reason"], "target_a");
    assert_eq!(j["stats"]["rhs_evals"].as_u64(), Some(0));
    assert!(j["note"].as_str().unwrap().contains("already met"), "{out}");
    let (code, out, _) = smartdust(&["fly", p.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(out.contains("target already met at the start"), "{out}");
    // Lowering a towards 7000 km is not met: the run flies until the target.
    let lower = text
        .replace("primer = \"a\"", "primer = \"-a\"")
        .replace("7000.0", "7090.0");
    let flown = smartdust::fly::fly(&parse(&lower).unwrap(), None, &mut |_| true).unwrap();
    assert_eq!(flown.result.reason.name(), "target_a");
    assert!(flown.result.last.t_s > 0.0);
    assert!((flown.final_elements().a_km - 7090.0).abs() < 1e-6);
}

/// A small deterministic generator (xorshift64*), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn unit(&mut self) -> [f64; 3] {
        let z = 2.0 * self.next() - 1.0;
        let p = std::f64::consts::TAU * self.next();
        let s = (1.0 - z * z).sqrt();
        [s * p.cos(), s * p.sin(), z]
    }
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// For random states on LEO orbits, `λ·a` of the engine's own force terms at the law's
/// normal is at least its value at every one of 400 random sunlit normals: the law feeds
/// the optimiser the engine's density, velocity, `A/m` and `a_c`. Exact for the drag-free
/// McInnes law and the full-dynamics optimum (both are global maxima over the sunlit
/// hemisphere); the slack is rounding of the accelerations (1e-12 of the largest).
#[test]
fn analytic_law_normal_maximises_the_engines_rate_over_random_normals() {
    let setups = [
        ("drag = \"none\"", "primer = \"a\""),
        ("drag = \"none\"", "primer = \"i\""),
        ("drag = \"none\"", "primer = \"-e\""),
        (
            "drag = \"constant\"\ndensity_kg_m3 = 3e-14",
            "primer = \"a\"\ndrag_regime = \"full\"",
        ),
        (
            "drag = \"constant\"\ndensity_kg_m3 = 1e-13",
            "primer = \"i\"\ndrag_regime = \"full\"",
        ),
        (
            "drag = \"constant\"\ndensity_kg_m3 = 1e-12",
            "primer = \"-a\"\ndrag_regime = \"full\"",
        ),
        (
            "drag = \"constant\"\ndensity_kg_m3 = 3e-13",
            "primer = \"rp\"\ndrag_regime = \"full\"",
        ),
    ];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for (forces, control) in setups {
        let text = leo(
            forces,
            &format!("attitude = \"locally_optimal\"\n{control}"),
        )
        .replace("e = 0.0\n", "e = 0.01\n");
        let case = parse(&text).unwrap();
        let setup = build(&case, 1.0).unwrap();
        let sys = &setup.system;
        let choice: PrimerChoice = case_primer(control).parse().unwrap();
        for _ in 0..25 {
            let t = 86_400.0 * rng.next();
            // A point on a random orbit of radius 6800–7400 km, speed near circular.
            let r_hat = rng.unit();
            let rn = 6800.0 + 600.0 * rng.next();
            let r = [rn * r_hat[0], rn * r_hat[1], rn * r_hat[2]];
            let mut w = rng.unit();
            let k = dot(&w, &r_hat);
            w = [
                w[0] - k * r_hat[0],
                w[1] - k * r_hat[1],
                w[2] - k * r_hat[2],
            ];
            let wn = dot(&w, &w).sqrt();
            let vc = (case.constants.mu_km3_s2 / rn).sqrt() * (0.98 + 0.04 * rng.next());
            let v = [vc * w[0] / wn, vc * w[1] / wn, vc * w[2] / wn];
            let s = smartdust::engine::system::Snapshot {
                t_s: t,
                r_km: r,
                v_km_s: v,
                mass_kg: None,
            };
            let mut env = sys.environment(&s);
            if env.shadow_factor == 0.0 {
                continue;
            }
            if choice.element == smartdust::steering::names::Element::Inclination {
                // Within the antinode band the law blends its two sides by design.
                let h = cross(&r, &v);
                let node = [-h[1], h[0], 0.0];
                let cos_u = dot(&r, &node) / (dot(&node, &node).sqrt() * rn);
                if cos_u.abs() < smartdust::fly::control::locally_optimal::INCLINATION_BAND {
                    continue;
                }
            }
            let (lambda, _) =
                primer_with_limits(&choice, &r, &v, case.constants.mu_km3_s2).unwrap();
            let law = dot(&sys.perturbation(&env, &s), &lambda);
            let sun = sys.ephemeris.sun_km(t);
            let sl = [r[0] - sun[0], r[1] - sun[1], r[2] - sun[2]];
            let sn = dot(&sl, &sl).sqrt();
            let s_hat = [sl[0] / sn, sl[1] / sn, sl[2] / sn];
            let mut largest = law.abs();
            let mut best_random = f64::NEG_INFINITY;
            for _ in 0..400 {
                let mut n = rng.unit();
                if dot(&n, &s_hat) < 0.0 {
                    n = [-n[0], -n[1], -n[2]];
                }
                env.normal = n;
                let a = sys.perturbation(&env, &s);
                let j = dot(&a, &lambda);
                largest = largest.max(dot(&a, &a).sqrt() * dot(&lambda, &lambda).sqrt());
                best_random = best_random.max(j);
            }
            assert!(
                law >= best_random - 1e-12 * largest,
                "{forces} / {control}: law {law:e} < random {best_random:e}"
            );
        }
    }
}

fn case_primer(control: &str) -> &str {
    control
        .split('"')
        .nth(1)
        .expect("a primer in the control lines")
}

/// In eclipse the sail gives nothing: drag-free the perturbation is zero (coast), with
/// drag `auto` picks the aerodynamic law and the perturbation is the drag term's alone.
#[test]
fn analytic_eclipse_leaves_coast_or_drag_only_dynamics() {
    for forces in [
        "drag = \"none\"",
        "drag = \"constant\"\ndensity_kg_m3 = 1e-13",
    ] {
        let text = leo(forces, "attitude = \"locally_optimal\"\nprimer = \"a\"")
            .replace("raan_deg = 10.5029", "raan_deg = 100.5029");
        let case = parse(&text).unwrap();
        let mut setup = build(&case, 1.0).unwrap();
        // Noon–midnight orbit: the anti-Sun point of the orbit is in the shadow.
        let sun = setup.system.ephemeris.sun_km(0.0);
        let sn = dot(&sun, &sun).sqrt();
        let rn = 7093.1363;
        let r = [-rn * sun[0] / sn, -rn * sun[1] / sn, -rn * sun[2] / sn];
        let h = [0.0, 0.0, 1.0];
        let mut v = [h[1] * r[2] - h[2] * r[1], h[2] * r[0] - h[0] * r[2], 0.0];
        let vn = dot(&v, &v).sqrt();
        let vc = (case.constants.mu_km3_s2 / rn).sqrt();
        v = [vc * v[0] / vn, vc * v[1] / vn, 0.0];
        setup.system.inside = [true, true];
        let s = smartdust::engine::system::Snapshot {
            t_s: 0.0,
            r_km: r,
            v_km_s: v,
            mass_kg: None,
        };
        let before = setup.system.attitude.counts();
        let env = setup.system.environment(&s);
        assert_eq!(env.shadow_factor, 0.0);
        let after = setup.system.attitude.counts();
        let total = setup.system.perturbation(&env, &s);
        let mut drag_only = [0.0; 3];
        for t in &setup.system.terms {
            let a = t.acceleration_km_s2(&env, &r, &v);
            if t.name() == "sail" {
                assert_eq!(a, [0.0; 3]);
            } else {
                drag_only = a;
            }
        }
        assert_eq!(total, drag_only);
        let count = |c: &[(&str, u64)], k: &str| c.iter().find(|e| e.0 == k).map_or(0, |e| e.1);
        if forces.contains("none") {
            assert_eq!(total, [0.0; 3], "coast");
        } else {
            assert!(dot(&total, &total) > 0.0);
            assert_eq!(count(&after, "aero"), count(&before, "aero") + 1);
        }
    }
}

/// Flown drag-free through eclipses, the osculating semi-major axis of a point-mass orbit
/// stays constant over every eclipse (coast) and grows in sunlight.
#[test]
fn analytic_drag_free_law_coasts_through_eclipses() {
    let text = leo(
        "drag = \"none\"",
        "attitude = \"locally_optimal\"\nprimer = \"a\"",
    )
    .replace("raan_deg = 10.5029", "raan_deg = 100.5029")
    .replace(
        "[run]\ndays = 1.0",
        "[run]\ndays = 0.3\nsample_minutes = 1.0\nrtol = 1e-11",
    );
    let case = parse(&text).unwrap();
    let flown = smartdust::fly::fly(&case, None, &mut |_| true).unwrap();
    let r = &flown.result;
    assert!(r.eclipses.len() >= 2);
    let mu = case.constants.mu_km3_s2;
    let a = |s: &smartdust::engine::run::Sample| {
        let rn = dot(&s.r_km, &s.r_km).sqrt();
        1.0 / (2.0 / rn - dot(&s.v_km_s, &s.v_km_s) / mu)
    };
    let mut in_shadow = Vec::new();
    for e in &r.eclipses {
        let Some(exit) = e.exit_s else { continue };
        let inside: Vec<f64> = r
            .samples
            .iter()
            .filter(|s| s.t_s > e.entry_s + 1.0 && s.t_s < exit - 1.0)
            .map(a)
            .collect();
        let spread = inside.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - inside.iter().cloned().fold(f64::INFINITY, f64::min);
        // rtol 1e-11 on a 7000 km orbit: metres at most.
        assert!(
            inside.len() > 10 && spread < 1e-3,
            "a moved {spread} km in eclipse"
        );
        in_shadow.push(spread);
    }
    assert!(!in_shadow.is_empty());
    assert!(flown.final_elements().a_km > flown.initial.a_km + 0.1);
}

/// Issue 10 item 8 through the CLI: negative tolerances of the run and of the law's R band,
/// an unknown primer and an unknown law: exit 2, one line on stderr naming the field.
#[test]
fn regress_negative_tolerances_and_unknown_names_exit_2_naming_the_field() {
    let base = leo(
        "drag = \"constant\"\ndensity_kg_m3 = 1e-13",
        "attitude = \"locally_optimal\"\nprimer = \"a\"",
    );
    let cases = [
        (
            base.replace("[run]\ndays = 1.0", "[run]\ndays = 1.0\nrtol = -1e-10"),
            "run.rtol",
        ),
        (
            base.replace("[run]\ndays = 1.0", "[run]\ndays = 1.0\natol = -1e-13"),
            "run.atol",
        ),
        (
            base.replace("primer = \"a\"", "primer = \"a\"\nr_max = -55.0"),
            "control.r_max",
        ),
        (
            base.replace("primer = \"a\"", "primer = \"a\"\nr_min = 0.0"),
            "control.r_min",
        ),
        (
            base.replace("primer = \"a\"", "primer = \"w\""),
            "control.primer",
        ),
        (
            base.replace("\"locally_optimal\"", "\"locally_optimum\""),
            "control.attitude",
        ),
    ];
    for (k, (text, field)) in cases.iter().enumerate() {
        let p = write_case(&format!("bad_tol_{k}.toml"), text);
        let (code, out, err) = smartdust(&["fly", p.to_str().unwrap()]);
        assert_eq!(code, 2, "{field}: {out}{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(field), "{err:?} does not name {field}");
    }
}

/// The antinode blend of the `i` law: the current side's normal at the band's edges, a
/// continuous path in between (no step larger than the blend's own slope allows), and a
/// refusal only for opposite normals.
#[test]
fn analytic_antinode_blend_is_continuous_and_matches_the_sides_at_the_edges() {
    use smartdust::fly::control::locally_optimal::blend_normals;
    let a = [0.6, 0.8, 0.0];
    let b = [0.0, 0.6, -0.8];
    let close = |p: &[f64; 3], q: &[f64; 3]| (0..3).all(|k| (p[k] - q[k]).abs() < 1e-15);
    assert!(close(&blend_normals(1.0, &a, &b).unwrap(), &a));
    assert!(close(&blend_normals(3.0, &a, &b).unwrap(), &a));
    assert!(close(&blend_normals(-1.0, &a, &b).unwrap(), &b));
    let mut prev = blend_normals(-1.0, &a, &b).unwrap();
    let n = 2000;
    for k in 1..=n {
        let x = -1.0 + 2.0 * k as f64 / n as f64;
        let m = blend_normals(x, &a, &b).unwrap();
        assert!((dot(&m, &m) - 1.0).abs() < 1e-14);
        // |dn/dx| ≤ (3/4)|a − b| / |blend| ≤ 0.75·1.414/0.707 = 1.5.
        let step =
            ((m[0] - prev[0]).powi(2) + (m[1] - prev[1]).powi(2) + (m[2] - prev[2]).powi(2)).sqrt();
        assert!(step <= 1.5 * 2.0 / n as f64 + 1e-12, "x {x}: {step}");
        prev = m;
    }
    assert!(blend_normals(0.0, &a, &[-0.6, -0.8, 0.0]).is_none());
}
