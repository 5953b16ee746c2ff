//! `[run] target_rp_km` with `target_e_max` (`smartdust::fly::targets`): the run ends at
//! the first instant `r_p ≥ target` and `e ≤ e_max` hold together — at the perigee
//! target's own crossing when `e` is below its bound there, later (at an `e` crossing with
//! `r_p` above its target) when it is not.

use smartdust::engine::run::TerminalReason;
use smartdust::fly::{fly, FlyCase};

/// The locally optimal `a` law from GEO at A/m = 30 m²/kg (fast and smooth: the `r_p`
/// primer chatters at `e ≈ 0`, ~1e-4 s steps at this A/m), target r_GEO + 100 km.
fn case(e_max: Option<f64>) -> FlyCase {
    let text = std::fs::read_to_string("cases/geo_lo_rp_vernal.toml").unwrap();
    let mut text = text
        .replace("area_to_mass_m2_kg = 1.0", "area_to_mass_m2_kg = 30.0")
        .replace("days = 400.0", "days = 30.0")
        .replace("primer = \"rp\"", "primer = \"a\"")
        .replace("target_rp_km = 42414.16964", "target_rp_km = 42264.16964");
    let start = text.find("\ntarget_e_max").unwrap() + 1;
    let end = start + text[start..].find('\n').unwrap();
    let line = match e_max {
        Some(e) => format!("target_e_max = {e:e}"),
        None => String::new(),
    };
    text.replace_range(start..end, &line);
    FlyCase::from_toml_str(&text, "targets").unwrap()
}

fn rp_e(f: &smartdust::fly::Flown) -> (f64, f64, f64) {
    let k = f.final_elements();
    (k.a_km * (1.0 - k.e), k.e, f.result.last.t_s / 86_400.0)
}

#[test]
fn regress_joint_rp_and_e_stop_is_the_first_instant_both_hold() {
    let rp_target = 42_264.169_64;
    let alone = fly(&case(None), None, &mut |_| true).unwrap();
    assert_eq!(alone.result.reason, TerminalReason::TargetRp);
    let (rp0, e0, d0) = rp_e(&alone);
    eprintln!("r_p target alone: {d0:.6} d, r_p {rp0:.6} km, e {e0:.6e}");
    assert!((rp0 - rp_target).abs() < 1e-6, "{rp0}");
    // A bound above e at that crossing: the same instant.
    let loose = fly(&case(Some(2.0 * e0)), None, &mut |_| true).unwrap();
    let (rp1, e1, d1) = rp_e(&loose);
    assert!((d1 - d0).abs() < 1e-9, "{d1} vs {d0}");
    assert!((rp1 - rp0).abs() < 1e-6 && (e1 - e0).abs() < 1e-12);
    // A bound below it: later, with both holding at the end (or the duration reached).
    let strict = fly(&case(Some(0.5 * e0)), None, &mut |_| true).unwrap();
    let (rp2, e2, d2) = rp_e(&strict);
    eprintln!(
        "e_max {:.3e}: {d2:.6} d, r_p {rp2:.6} km, e {e2:.6e}, stop {}, {} eclipses",
        0.5 * e0,
        strict.result.reason.name(),
        strict.result.eclipses.len()
    );
    assert!(d2 > d0);
    match strict.result.reason {
        TerminalReason::Duration => assert!((d2 - 30.0).abs() < 1e-9),
        TerminalReason::TargetE | TerminalReason::TargetRp => {
            assert!(
                rp2 >= rp_target - 1e-6 && e2 <= 0.5 * e0 + 1e-12,
                "{rp2} {e2}"
            );
        }
        r => panic!("{r:?}"),
    }
    // Joined segments: the time history is increasing and ends at the stop.
    let s = &strict.result.samples;
    assert!(s.windows(2).all(|w| w[1].t_s > w[0].t_s));
    assert_eq!(s.last().unwrap().t_s, strict.result.last.t_s);
}

#[test]
fn target_e_max_needs_target_rp_and_names_the_field() {
    let text = std::fs::read_to_string("cases/geo_lo_rp_vernal.toml").unwrap();
    let no_rp = text.replace("target_rp_km = 42414.16964", "");
    let e = FlyCase::from_toml_str(&no_rp, "t").unwrap_err().to_string();
    assert!(e.contains("run.target_e_max"), "{e}");
    let bad = text.replace("target_e_max = 0.003", "target_e_max = 1.5");
    let e = FlyCase::from_toml_str(&bad, "t").unwrap_err().to_string();
    assert!(e.contains("run.target_e_max"), "{e}");
}

#[test]
fn a_run_that_ends_at_its_duration_short_of_its_targets_says_so_and_exits_3() {
    // One day of the 001 deorbit by the r_p law: the perigee target is ~90 days away.
    let (code, out, err) = super::smartdust(&[
        "fly",
        "cases/geo_lo_rp_autumnal_no_eclipse.toml",
        "--days",
        "1",
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 3, "{err}");
    let j = super::json(&out);
    assert_eq!(j["status"], "target_not_reached");
    assert_eq!(j["terminal_reason"], "duration");
    assert!(
        err.contains("run.target_rp_km, run.target_e_max: not reached in 1 days"),
        "{err}"
    );
    // A run that reaches its targets is "ok" and exits 0 (A/m 30, `a` primer, 100 km).
    let f = fly(&case(None), None, &mut |_| true).unwrap();
    assert_eq!(f.result.reason, TerminalReason::TargetRp);
    assert!(smartdust::fly::targets::unreached(&case(None), &f).is_none());
}
