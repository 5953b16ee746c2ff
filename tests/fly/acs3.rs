//! The shipped seed-000 ACS3 cases (`cases/acs3_*.toml`) flown by `smartdust fly`: the
//! sign and size of Δa and Δi, and the law counts that say which law flew.
//!
//! Every bound below was chosen from physics, not from a printed run: the drag-free
//! McInnes law raises `a` by `≈ 2 a_c T a^{3/2}/√μ · ⟨cos³α⟩`-order amounts (tens of km in
//! 10 days for 0.05 mm/s²), drag can only take some of that away, and above
//! `1/R* = [2 − σ_N(1 − V_R)]/σ_T = 1.55` no attitude raises `a` at all (000 §4.4.1).

use super::{json, smartdust};

fn fly(case: &str, days: Option<&str>) -> serde_json::Value {
    let mut args = vec!["fly", case, "--json", "--quiet"];
    if let Some(d) = days {
        args.extend(["--days", d]);
    }
    let (code, out, err) = smartdust(&args);
    assert_eq!(code, 0, "{case}: {err}");
    let v = json(&out);
    assert_eq!(v["status"], "ok", "{case}");
    assert_eq!(v["terminal_reason"], "duration", "{case}");
    v
}

fn f(v: &serde_json::Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("no {key}: {v}"))
}

fn count(v: &serde_json::Value, key: &str) -> u64 {
    v["model"]["law_counts"][key]
        .as_u64()
        .unwrap_or_else(|| panic!("no law_counts.{key}: {}", v["model"]))
}

fn case(name: &str) -> String {
    format!("cases/{name}.toml")
}

/// 000 §4.4.1 on one orbit at constant density: at `1/R = 1` the full-dynamics law raises
/// `a` where the SRP-based law (drag ignored in the optimisation) loses it; at 1.50 the
/// full law still gains (barely); at 1.60, past the closed-form limit 1.55, every call finds
/// no gain, the sail goes edge-on and `a` does not move.
#[test]
fn regress_constant_density_runs_show_the_raising_limit() {
    let full = fly(&case("acs3_raise_constant_inv_r_1p00"), None);
    let srp = fly(&case("acs3_raise_constant_inv_r_1p00_srp"), None);
    let near = fly(&case("acs3_raise_constant_inv_r_1p50"), None);
    let past = fly(&case("acs3_raise_constant_inv_r_1p60"), None);
    let da = |v: &serde_json::Value| f(v, "delta_a_km");
    // One orbit of the drag-free law gains ≈ 0.1 km; drag at R = 1 takes most of it.
    assert!(da(&full) > 0.01 && da(&full) < 0.1, "{}", da(&full));
    assert!(da(&srp) < 0.0, "SRP-based law at R = 1: {}", da(&srp));
    assert_eq!(count(&full, "full"), count(&full, "calls"));
    assert_eq!(count(&srp, "srp"), count(&srp, "calls"));
    assert!(da(&near) > 1e-5 && da(&near) < da(&full), "{}", da(&near));
    assert!(count(&near, "no_gain") < count(&near, "calls"));
    assert!(da(&past).abs() < 1e-6, "past the limit: {}", da(&past));
    assert_eq!(count(&past, "no_gain"), count(&past, "calls"));
    assert!(f(&past, "delta_i_deg").abs() < 1e-9);
}

/// Ten drag-free days: the McInnes law on the `a` primer raises `a` by tens of km (and
/// barely touches `i`), on the `i` primer it raises `i` by a tenth of a degree; no eclipses
/// on the dawn-dusk orbit in July, every call the SRP law.
#[test]
fn regress_drag_free_ten_days_raise_a_and_i() {
    let raise = fly(&case("acs3_raise_drag_free"), None);
    let incl = fly(&case("acs3_incl_drag_free"), None);
    assert_eq!(f(&raise, "days_flown"), 10.0);
    let da = f(&raise, "delta_a_km");
    assert!((20.0..45.0).contains(&da), "Δa {da}");
    assert!(f(&raise, "delta_i_deg").abs() < 0.02);
    let di = f(&incl, "delta_i_deg");
    assert!((0.05..0.2).contains(&di), "Δi {di}");
    assert!(f(&incl, "delta_a_km") < 0.0 && f(&incl, "delta_a_km") > -10.0);
    for v in [&raise, &incl] {
        assert_eq!(count(v, "srp"), count(v, "calls"));
        assert_eq!(v["eclipses"]["count"], 0);
    }
}

/// With each atmosphere (one day, to keep the test short): drag takes some of the
/// drag-free gain in `a` but not all of it at 715 km; the full-dynamics law is used (the
/// exponential runs with the exact optimum, NRLMSISE-00 with POINT, no lookup outside its
/// table); the inclination law still raises `i`.
#[test]
fn regress_acs3_with_each_atmosphere_one_day() {
    let free_a = f(&fly(&case("acs3_raise_drag_free"), Some("1")), "delta_a_km");
    let free_i = f(&fly(&case("acs3_incl_drag_free"), Some("1")), "delta_i_deg");
    for atm in ["exponential", "nrlmsise00"] {
        let raise = fly(&case(&format!("acs3_raise_{atm}")), Some("1"));
        let da = f(&raise, "delta_a_km");
        assert!(
            da > 0.3 * free_a && da < free_a,
            "{atm}: Δa {da} vs drag-free {free_a}"
        );
        assert!(count(&raise, "full") > count(&raise, "calls") / 2, "{atm}");
        let incl = fly(&case(&format!("acs3_incl_{atm}")), Some("1"));
        let di = f(&incl, "delta_i_deg");
        assert!(
            di > 0.5 * free_i && di < 1.5 * free_i,
            "{atm}: Δi {di} vs {free_i}"
        );
        for v in [&raise, &incl] {
            assert_eq!(count(v, "undefined"), 0, "{atm}");
            assert_eq!(count(v, "point_fallbacks"), 0, "{atm}");
            if atm == "nrlmsise00" {
                assert!(count(v, "point_lookups") > 0);
            } else {
                assert_eq!(count(v, "point_lookups"), 0);
            }
        }
    }
}

/// The orbit-averaged density's collapse rule (`engine::run::segment_density`): 000's mean
/// along the osculating orbit while the perigee is above the re-entry altitude, the local
/// density (`None`) once it is below or the orbit is not elliptic. The collapsed state is
/// the end of a re-entry (120 km altitude, flight-path angle −3°): its osculating arc
/// ahead dives far below 100 km, so the mean of 000's rule would be orders of magnitude
/// above the density where the sail is.
#[test]
fn analytic_averaging_falls_back_to_local_density_once_the_orbit_has_collapsed() {
    use smartdust::engine::run::{segment_density, Averaging};
    use smartdust::force::drag::{
        exponential_density_kg_m3, Atmosphere, Drag, EarthRotation, PlateAero,
    };
    use smartdust::model::kepler::{self, Keplerian};
    const MU: f64 = 398600.4415;
    const RE: f64 = 6378.1363;
    let av = Averaging {
        drag: Drag::new(
            PlateAero {
                sigma_n: 0.8,
                sigma_t: 0.8,
                v_r: 0.05,
            },
            11.0,
            Atmosphere::Exponential,
            EarthRotation {
                r_eq_km: RE,
                theta0_rad: 0.0,
                omega_earth_rad_s: 7.292115e-5,
            },
            true,
        ),
        segments_per_orbit: 25,
        nodes_per_segment: 4,
    };
    // Equatorial, so the geodetic altitude is the radius less R⊕ (WGS84's flattening does
    // not enter).
    let circ = Keplerian {
        a_km: RE + 400.0,
        e: 0.0,
        i_rad: 0.0,
        raan_rad: 0.0,
        argp_rad: 0.0,
        nu_rad: 0.0,
    };
    let (r, v) = kepler::to_cartesian(&circ, MU);
    let (rho, dt) = segment_density(&av, MU, RE, 100.0, 0.0, &r, &v);
    let period = std::f64::consts::TAU * ((RE + 400.0).powi(3) / MU).sqrt();
    assert!((dt - period / 25.0).abs() < 1e-9 * period, "{dt}");
    let local = exponential_density_kg_m3(400.0);
    let rho = rho.expect("a 400 km circle is averaged");
    assert!((rho / local - 1.0).abs() < 1e-6, "{rho} vs {local}");

    // 120 km, 7.8 km/s, 3° below the horizon: perigee far below 100 km.
    let rc = [RE + 120.0, 0.0, 0.0];
    let gamma = -3f64.to_radians();
    let vc = [7.8 * gamma.sin(), 7.8 * gamma.cos(), 0.0];
    let k = kepler::from_cartesian(&rc, &vc, MU);
    let perigee_alt = k.a_km * (1.0 - k.e) - RE;
    assert!(k.e < 1.0 && perigee_alt < 0.0, "{k:?}");
    let (rho_c, dt_c) = segment_density(&av, MU, RE, 100.0, 0.0, &rc, &vc);
    assert_eq!(rho_c, None, "collapsed orbit must use the local density");
    assert!(
        dt_c.is_finite() && dt_c > 0.0,
        "the rule is tested again a segment later"
    );
    // The same state with the re-entry altitude below its perigee is averaged, and that
    // mean is what the rule avoids: far denser than the air at 120 km.
    let (rho_old, _) = segment_density(&av, MU, RE, perigee_alt - 1.0, 0.0, &rc, &vc);
    let rho_old = rho_old.expect("perigee above the floor is averaged");
    assert!(
        rho_old > 100.0 * exponential_density_kg_m3(120.0),
        "{rho_old}"
    );

    // Not an ellipse: escape speed at 400 km; local density for the rest of the run.
    let ve = (2.0 * MU / (RE + 400.0)).sqrt() * 1.01;
    let (rho_h, dt_h) = segment_density(&av, MU, RE, 100.0, 0.0, &r, &[0.0, ve, 0.0]);
    assert_eq!((rho_h, dt_h), (None, f64::INFINITY));
}
