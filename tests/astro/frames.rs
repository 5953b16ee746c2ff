//! Frame rotations: round trips, the obliquity, precession (Meeus 21.b), ERA and GMST
//! (SOFA test values), RTN and seed 000's local frames.

use nalgebra::{Matrix3, Vector3};
use smartdust::astro::frames::{
    earth_rotation_angle_rad, ecliptic_j2000_to_eme2000, eme2000_to_earth_fixed,
    eme2000_to_ecliptic_j2000, gmst_rad, optimisation_frame, precession_eme2000_to_mean_of_date,
    rtn_basis, sunlight_frame, velocity_frame, OBLIQUITY_J2000_RAD,
};
use smartdust::astro::time::Epoch;

const DEG: f64 = std::f64::consts::PI / 180.0;
const ARCSEC: f64 = DEG / 3600.0;

fn is_rotation(m: &Matrix3<f64>) -> bool {
    (m.transpose() * m - Matrix3::identity()).norm() < 1e-14
        && (m.determinant() - 1.0).abs() < 1e-14
}

#[test]
fn analytic_obliquity_j2000() {
    // IAU 1976: ε₀ = 23°26′21.448″ = 23.4392911°; the spec's 23.439291°.
    assert!((OBLIQUITY_J2000_RAD / DEG - (23.0 + 26.0 / 60.0 + 21.448 / 3600.0)).abs() < 1e-12);
    assert!((OBLIQUITY_J2000_RAD / DEG - 23.439291).abs() < 1e-6);
    // The ecliptic pole lies at declination 90° − ε₀ on the −y side (RA 18h).
    let pole = ecliptic_j2000_to_eme2000(&Vector3::z());
    assert!((pole.z.acos() - OBLIQUITY_J2000_RAD).abs() < 1e-15);
    assert!(pole.y < 0.0 && pole.x.abs() < 1e-16);
    // The equinox is common to both frames.
    assert!((ecliptic_j2000_to_eme2000(&Vector3::x()) - Vector3::x()).norm() < 1e-16);
}

#[test]
fn analytic_ecliptic_eme2000_round_trip() {
    for v in [
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(-4e8, 1e8, -2.5e7),
        Vector3::new(0.0, 1.0, 0.0),
    ] {
        let back = eme2000_to_ecliptic_j2000(&ecliptic_j2000_to_eme2000(&v));
        assert!((back - v).norm() <= 1e-15 * v.norm());
        assert!((ecliptic_j2000_to_eme2000(&v).norm() - v.norm()).abs() <= 1e-15 * v.norm());
    }
}

#[test]
fn paper_meeus_example_21b_precession() {
    // Meeus, Astronomical Algorithms (2nd ed.), Example 21.b: θ Persei, J2000 mean place with
    // proper motion to the target date α₀ = 2h44m12.975s, δ₀ = +49°13′39.90″, precessed to
    // 2028 November 13.19 TD (JDE 2462088.69): α = 2h46m11.331s, δ = +49°20′54.54″.
    let a0 = (2.0 + 44.0 / 60.0 + 12.975 / 3600.0) * 15.0 * DEG;
    let d0 = (49.0 + 13.0 / 60.0 + 39.90 / 3600.0) * DEG;
    let v = Vector3::new(d0.cos() * a0.cos(), d0.cos() * a0.sin(), d0.sin());
    let p = precession_eme2000_to_mean_of_date(Epoch::from_jde_tdb(2462088.69));
    assert!(is_rotation(&p));
    let w = p * v;
    let a = w.y.atan2(w.x);
    let d = w.z.asin();
    let a_printed = (2.0 + 46.0 / 60.0 + 11.331 / 3600.0) * 15.0 * DEG;
    let d_printed = (49.0 + 20.0 / 60.0 + 54.54 / 3600.0) * DEG;
    // Printed to 0.001 s of RA (0.01″ at this declination) and 0.01″.
    assert!(
        ((a - a_printed) * d.cos()).abs() < 0.015 * ARCSEC,
        "Δα cos δ = {}″",
        (a - a_printed) * d.cos() / ARCSEC
    );
    assert!(
        (d - d_printed).abs() < 0.01 * ARCSEC,
        "Δδ = {}″",
        (d - d_printed) / ARCSEC
    );
    // At J2000 the precession is the identity.
    let p0 = precession_eme2000_to_mean_of_date(Epoch::from_jde_tdb(2451545.0));
    assert!((p0 - Matrix3::identity()).norm() < 1e-12);
}

#[test]
fn paper_sofa_earth_rotation_angle_and_gmst() {
    // IAU SOFA test suite (t_sofa_c.c): iauEra00(2400000.5, 54388.0) = 0.4022837240028158102
    // rad; iauGmst06(2400000.5, 53736.0, 2400000.5, 53736.0) = 1.754174971870091203 rad
    // (UT1 = TT there; here UT1 ≈ UTC and TT = UTC + 65.184 s in 2006, which moves the
    // polynomial part by 65 s · 4612″/century ≈ 1e-10 rad).
    let era = earth_rotation_angle_rad(Epoch::from_mjd_utc(54388.0));
    assert!((era - 0.402_283_724_002_815_8).abs() < 1e-12, "ERA = {era}");
    let gmst = gmst_rad(Epoch::from_mjd_utc(53736.0));
    assert!((gmst - 1.754_174_971_870_091).abs() < 1e-9, "GMST = {gmst}");
    // The Earth turns once per sidereal day, 86164.0905 s of UT1.
    let e0 = Epoch::from_mjd_utc(58000.25);
    let e1 = e0 + hifitime::Unit::Second * 86164.0905;
    let d = (earth_rotation_angle_rad(e1) - earth_rotation_angle_rad(e0) + 1.0)
        .rem_euclid(std::f64::consts::TAU)
        - 1.0;
    assert!(d.abs() < 1e-6, "{d}");
}

#[test]
fn analytic_earth_fixed_rotation() {
    let e = Epoch::from_mjd_utc(54388.0);
    let m = eme2000_to_earth_fixed(e);
    assert!(is_rotation(&m));
    // The EME2000 direction at hour angle ERA is the Greenwich meridian (x of Earth-fixed).
    let era = earth_rotation_angle_rad(e);
    let g = m * Vector3::new(era.cos(), era.sin(), 0.0);
    assert!((g - Vector3::x()).norm() < 1e-15);
    assert!((m * Vector3::z() - Vector3::z()).norm() < 1e-16);
}

#[test]
fn analytic_rtn_basis() {
    let r = Vector3::new(7000.0, 100.0, -300.0);
    let v = Vector3::new(-0.2, 7.4, 1.1);
    let m = rtn_basis(&r, &v);
    assert!(is_rotation(&m));
    assert!((m.column(0) - r.normalize()).norm() < 1e-15);
    assert!((m.column(2) - r.cross(&v).normalize()).norm() < 1e-15);
    // The transverse axis is along the velocity's part normal to r.
    let vt = v - r.normalize() * r.normalize().dot(&v);
    assert!((m.column(1) - vt.normalize()).norm() < 1e-15);
    // Rectilinear motion still gives a rotation.
    assert!(is_rotation(&rtn_basis(&r, &(r * 2.0))));
}

#[test]
fn analytic_seed000_local_frames() {
    let s = Vector3::new(-0.9, 0.3, 0.2); // Sun → sail
    let ms = sunlight_frame(&s);
    assert!(is_rotation(&ms));
    assert!((ms.column(0) - s.normalize()).norm() < 1e-15);
    assert!((ms.column(1) - Vector3::z().cross(&s).normalize()).norm() < 1e-15);
    // Eq. (1) at δ = 0: the normal tilts from ŝ towards ẑ_S, which has a positive ẑ_I part.
    assert!(ms.column(2).z > 0.0);
    assert!(is_rotation(&sunlight_frame(&Vector3::z())));

    let r = Vector3::new(7000.0, 0.0, 0.0);
    let v = Vector3::new(0.0, 6.0, 4.0);
    let mv = velocity_frame(&r, &v);
    assert!(is_rotation(&mv));
    assert!((mv.column(0) - v.normalize()).norm() < 1e-15);
    assert!((mv.column(2) - r.cross(&v).normalize()).norm() < 1e-15);

    let mo = optimisation_frame(&v, &s);
    assert!(is_rotation(&mo));
    assert!((mo.column(0) + v.normalize()).norm() < 1e-15);
    // η of eq. (5) lies in the x–y plane: ŝ = cos η x̂_O + sin η ŷ_O with sin η ≥ 0.
    let sh = s.normalize();
    let eta = mo.column(0).dot(&sh).acos();
    let rebuilt = mo.column(0) * eta.cos() + mo.column(1) * eta.sin();
    assert!((rebuilt - sh).norm() < 1e-14);
    assert!(is_rotation(&optimisation_frame(&v, &(-v))));
}
