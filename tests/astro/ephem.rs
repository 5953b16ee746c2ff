//! Sun and Moon against Meeus' worked examples and against JPL DE421 (2000–2035).

use nalgebra::Vector3;
use smartdust::astro::ephem::{
    moon_eme2000_km, sun_eme2000_km, sun_moon_eme2000_km, sun_two_body_eme2000_km,
};
use smartdust::astro::frames::mean_obliquity_of_date_rad;
use smartdust::astro::moon::moon_ecliptic_of_date;
use smartdust::astro::sun::sun_ecliptic_of_date;
use smartdust::astro::time::{parse_epoch_utc, tt_centuries_since_j2000, Epoch};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Angle between two vectors, deg (atan2 form, accurate for small angles).
fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b)) / DEG
}

/// An epoch from a Julian ephemeris day (Meeus' JDE is TT; TT and TDB differ by < 2 ms).
fn jde(jd: f64) -> Epoch {
    Epoch::from_jde_tdb(jd)
}

#[test]
fn paper_meeus_example_25a_sun_1992_10_13() {
    // Meeus, Astronomical Algorithms (2nd ed., 1998), Example 25.a: 1992 October 13.0 TD,
    // JDE 2448908.5, T = −0.072183436. Printed: L0 = 201.80720°, M = 278.99397°,
    // e = 0.016711668, C = −1.89732°, ☉ = 199.90988°, R = 0.99766 AU.
    let e = jde(2448908.5);
    let t = tt_centuries_since_j2000(e);
    assert!((t - -0.072183436).abs() < 1e-9, "T = {t}");
    let (lon, r) = sun_ecliptic_of_date(t);
    assert!((lon / DEG - 199.90988).abs() < 1e-5, "☉ = {}", lon / DEG);
    assert!((r - 0.99766).abs() < 5e-6, "R = {r}");
    // Example 25.a goes on to the apparent place α = 13h13m31.4s, δ = −7°47′06″ with its own
    // low-accuracy corrections for aberration and nutation, λ = ☉ − 0.00569° − 0.00478° sin Ω
    // and ε = ε₀ + 0.00256° cos Ω: applied to our geometric ☉ they must give the printed place.
    let omega = (125.04 - 1934.136 * t) * DEG;
    let lam_app = lon / DEG - 0.00569 - 0.00478 * omega.sin();
    let eps = mean_obliquity_of_date_rad(t) / DEG + 0.00256 * omega.cos();
    let (sl, cl) = (lam_app * DEG).sin_cos();
    let alpha = ((eps * DEG).cos() * sl).atan2(cl) / DEG;
    let delta = ((eps * DEG).sin() * sl).asin() / DEG;
    let alpha_printed = (13.0 + 13.0 / 60.0 + 31.4 / 3600.0) * 15.0;
    let delta_printed = -(7.0 + 47.0 / 60.0 + 6.0 / 3600.0);
    assert!(
        (alpha.rem_euclid(360.0) - alpha_printed).abs() < 0.1 * 15.0 / 3600.0,
        "α = {alpha}"
    );
    assert!((delta - delta_printed).abs() < 1.0 / 3600.0, "δ = {delta}");
}

#[test]
fn paper_meeus_example_25b_vsop87_sun_1992_10_13() {
    // Example 25.b computes the same instant from VSOP87 (an independent, arcsecond-class
    // theory): Earth L = 19.907372°, R = 0.99760775 AU, then the FK5 correction −0.09033″,
    // i.e. the geometric Sun ☉ = 199.907347° (mean equinox of date). The low-accuracy series
    // must stay within its stated 0.01° and within the spec's 1e-4 relative distance.
    let (lon, r) = sun_ecliptic_of_date(tt_centuries_since_j2000(jde(2448908.5)));
    println!(
        "Example 25.b: ☉ error {:.5}°, R error {:.2e}",
        lon / DEG - 199.907347,
        r / 0.99760775 - 1.0
    );
    assert!((lon / DEG - 199.907347).abs() < 0.01, "☉ = {}", lon / DEG);
    assert!((r / 0.99760775 - 1.0).abs() < 1e-4, "R = {r}");
}

#[test]
fn paper_meeus_example_47a_moon_1992_04_12() {
    // Meeus Example 47.a: 1992 April 12, 0h TD, JDE 2448724.5, T = −0.077221081451.
    // Printed: L′ = 134.290182°, D = 113.842304°, M = 97.643514°, M′ = 5.150833°,
    // F = 219.889721°, E = 1.000194, Σl = −1127527, Σb = −3229126, Σr = −16590875,
    // λ = 133.162655°, β = −3.229126°, Δ = 368409.7 km.
    let t = tt_centuries_since_j2000(jde(2448724.5));
    assert!((t - -0.077221081451).abs() < 1e-11, "T = {t}");
    let m = moon_ecliptic_of_date(t);
    for (got, want, what) in [
        (m.mean_lon_deg, 134.290182, "L′"),
        (m.d_deg, 113.842304, "D"),
        (m.m_deg, 97.643514, "M"),
        (m.m_moon_deg, 5.150833, "M′"),
        (m.f_deg, 219.889721, "F"),
    ] {
        assert!((got - want).abs() < 1e-6, "{what} = {got}, printed {want}");
    }
    assert!((m.e_factor - 1.000194).abs() < 1e-6, "E = {}", m.e_factor);
    // The sums are printed to the unit (1e-6 deg, 1e-3 km): every table row enters them.
    assert!((m.sum_l - -1127527.0).abs() < 1.0, "Σl = {}", m.sum_l);
    assert!((m.sum_b - -3229126.0).abs() < 1.0, "Σb = {}", m.sum_b);
    assert!((m.sum_r - -16590875.0).abs() < 1.0, "Σr = {}", m.sum_r);
    assert!((m.lon_rad / DEG - 133.162655).abs() < 1e-6);
    assert!((m.lat_rad / DEG - -3.229126).abs() < 1e-6);
    assert!((m.distance_km - 368409.7).abs() < 0.05);
}

/// One row of the DE421 reference table: TDB Julian date, Sun and Moon (km, ICRF).
struct Row {
    jd: f64,
    sun: Vector3<f64>,
    moon: Vector3<f64>,
}

/// tests/astro/data/de421_geocentric.csv, written by tools/de421_reference.py.
fn de421() -> Vec<Row> {
    include_str!("data/de421_geocentric.csv")
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            Row {
                jd: v[0],
                sun: Vector3::new(v[1], v[2], v[3]),
                moon: Vector3::new(v[4], v[5], v[6]),
            }
        })
        .collect()
}

/// Max and RMS of the angle (deg) and relative distance errors of `f` against `truth`.
fn errors(
    rows: &[Row],
    f: impl Fn(Epoch) -> Vector3<f64>,
    truth: impl Fn(&Row) -> Vector3<f64>,
) -> [f64; 4] {
    let (mut amax, mut a2, mut dmax, mut d2) = (0.0f64, 0.0, 0.0f64, 0.0);
    for r in rows {
        let got = f(jde(r.jd));
        let want = truth(r);
        let a = angle_deg(&got, &want);
        let d = (got.norm() / want.norm() - 1.0).abs();
        amax = amax.max(a);
        dmax = dmax.max(d);
        a2 += a * a;
        d2 += d * d;
    }
    let n = rows.len() as f64;
    [amax, (a2 / n).sqrt(), dmax, (d2 / n).sqrt()]
}

#[test]
fn analytic_sun_against_de421_2000_2035() {
    let rows = de421();
    assert_eq!(rows.len(), 800);
    let [amax, arms, dmax, drms] = errors(&rows, sun_eme2000_km, |r| r.sun);
    println!("Sun vs DE421: direction max {amax:.5}° rms {arms:.5}°, distance max {dmax:.2e} rms {drms:.2e}");
    // Spec targets: direction ≤ 0.01°, distance ≤ 1e-4 relative.
    assert!(amax <= 0.01, "Sun direction error {amax}°");
    assert!(dmax <= 1e-4, "Sun distance error {dmax}");
    // The README's measured figures (0.0079°, 4.9e-5), with 10 % headroom.
    assert!(
        amax <= 0.0087 && dmax <= 5.5e-5,
        "README figures out of date: {amax}°, {dmax}"
    );
}

#[test]
fn analytic_moon_against_de421_2000_2035() {
    let rows = de421();
    let [amax, arms, dmax, drms] = errors(&rows, moon_eme2000_km, |r| r.moon);
    println!("Moon vs DE421: direction max {amax:.5}° rms {arms:.5}°, distance max {dmax:.2e} rms {drms:.2e}");
    // Spec targets: direction ≤ 0.05°, distance ≤ 1e-3 relative.
    assert!(amax <= 0.05, "Moon direction error {amax}°");
    assert!(dmax <= 1e-3, "Moon distance error {dmax}");
    // The README's measured figures (0.0043°, 2.8e-5), with 10 % headroom.
    assert!(
        amax <= 0.0048 && dmax <= 3.1e-5,
        "README figures out of date: {amax}°, {dmax}"
    );
}

#[test]
fn regress_two_body_sun_against_de421() {
    let rows = de421();
    let [amax, arms, dmax, drms] = errors(&rows, sun_two_body_eme2000_km, |r| r.sun);
    println!("two-body Sun vs DE421: direction max {amax:.4}° rms {arms:.4}°, distance max {dmax:.2e} rms {drms:.2e}");
    // Seed 003's fixed ellipse misses the 0.01° target (perihelion and equinox frozen at
    // J2000, no barycentre term): measured 0.0255° and 9.6e-5, pinned with 10 % headroom.
    assert!(
        amax > 0.01 && amax <= 0.028,
        "two-body Sun direction error {amax}°"
    );
    assert!(dmax <= 1.05e-4, "two-body Sun distance error {dmax}");
}

#[test]
fn analytic_sun_moon_together_equals_separate() {
    for jd in [2451545.0, 2458198.177, 2464000.3] {
        let e = jde(jd);
        let (s, m) = sun_moon_eme2000_km(e);
        // The Sun's barycentre offset uses the coarse Moon alone: < 0.01″ · 1 AU ≈ 7 km.
        assert!(
            (s - sun_eme2000_km(e)).norm() < 10.0,
            "{}",
            (s - sun_eme2000_km(e)).norm()
        );
        assert!((m - moon_eme2000_km(e)).norm() < 1e-9);
    }
}

/// The engine's `Analytic` ephemeris is the series at `epoch + t_s`: one day later by the
/// engine's clock is one day later by the calendar (a wrong time unit or scale would move
/// the Moon by ~13° a day).
#[test]
fn analytic_engine_ephemeris_is_the_series_at_epoch_plus_t() {
    use smartdust::force::ephemeris::Analytic;
    use smartdust::force::Ephemeris;
    let e0 = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let eph = Analytic::new(e0);
    for k in [0.0, 0.37, 1.0, 29.5, 365.25] {
        let t_s = k * 86_400.0;
        let later = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap()
            + hifitime::Duration::from_days(k);
        let (s, m) = (sun_eme2000_km(later), moon_eme2000_km(later));
        let (s_e, m_e) = (eph.sun_km(t_s), eph.moon_km(t_s));
        for j in 0..3 {
            assert!(
                (s_e[j] - s[j]).abs() < 1e-3,
                "sun day {k}: {s_e:?} vs {s:?}"
            );
            assert!(
                (m_e[j] - m[j]).abs() < 1e-6,
                "moon day {k}: {m_e:?} vs {m:?}"
            );
        }
    }
    assert_eq!(eph.name(), "analytic");
}
