//! The Chebyshev-tabulated ephemeris against the series it tabulates.

use smartdust::astro::time::parse_epoch_utc;
use smartdust::force::ephemeris::{Analytic, Tabulated};
use smartdust::force::Ephemeris;
use smartdust::model::vec3::{norm, sub};

#[test]
fn analytic_tabulated_ephemeris_matches_the_series() {
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let series = Analytic::new(epoch);
    let days = 400.0;
    let tab = Tabulated::new(Analytic::new(epoch), -86_400.0, days * 86_400.0);
    let (mut sun_err, mut moon_err) = (0.0f64, 0.0f64);
    // Irregular times (not on the nodes), including segment ends.
    let mut t = -86_400.0;
    let mut k = 0u32;
    while t < days * 86_400.0 {
        sun_err = sun_err.max(norm(&sub(&tab.sun_km(t), &series.sun_km(t))));
        moon_err = moon_err.max(norm(&sub(&tab.moon_km(t), &series.moon_km(t))));
        k += 1;
        t += 3_271.3 + (k % 7) as f64 * 911.7;
    }
    for edge in [0.0, 2.0 * 86_400.0, 16.0 * 86_400.0, 32.0 * 86_400.0 - 1e-6] {
        sun_err = sun_err.max(norm(&sub(&tab.sun_km(edge), &series.sun_km(edge))));
        moon_err = moon_err.max(norm(&sub(&tab.moon_km(edge), &series.moon_km(edge))));
    }
    assert!(moon_err < 1e-3, "Moon: {moon_err} km");
    assert!(sun_err < 1e-2, "Sun: {sun_err} km");
    // Outside the table: the series itself.
    let far = 500.0 * 86_400.0;
    assert_eq!(tab.moon_km(far), series.moon_km(far));
    eprintln!("tabulated vs series over {days} d: Sun {sun_err:.3e} km, Moon {moon_err:.3e} km");
}
