//! Epoch parsing and formatting, leap seconds, TT and TDB.

use smartdust::astro::time::{
    format_iso_utc, parse_epoch_utc, tdb_centuries_since_j2000, tt_centuries_since_j2000,
    tt_minus_utc_s,
};

#[test]
fn analytic_iso_round_trip() {
    for (s, printed) in [
        ("2018-03-20T16:15:00Z", "2018-03-20T16:15:00.000Z"),
        ("2022-07-01T00:00:00.125Z", "2022-07-01T00:00:00.125Z"),
        ("2000-06-21", "2000-06-21T00:00:00.000Z"),
        ("2000-06-21 01:02", "2000-06-21T01:02:00.000Z"),
        ("2018-03-20T18:15:00+02:00", "2018-03-20T16:15:00.000Z"),
        ("2018-03-20T14:15:00-02:00", "2018-03-20T16:15:00.000Z"),
        // The 37 s before a leap second, where hifitime's own TAI → UTC printing lags.
        ("2016-12-31T23:59:59Z", "2016-12-31T23:59:59.000Z"),
        ("2016-12-31T23:59:30.500Z", "2016-12-31T23:59:30.500Z"),
        ("2017-01-01T00:00:00Z", "2017-01-01T00:00:00.000Z"),
        ("2024-02-29T12:00:00.0004Z", "2024-02-29T12:00:00.000Z"),
    ] {
        let e = parse_epoch_utc("epoch", s).unwrap_or_else(|err| panic!("{s}: {err}"));
        assert_eq!(format_iso_utc(e), printed, "{s}");
    }
}

#[test]
fn analytic_bad_epochs_name_the_field() {
    for s in [
        "",
        "2018-3-20T00:00:00Z",
        "2018-13-01T00:00:00Z",
        "2018-02-29T00:00:00Z",
        "2018-01-01T24:00:00Z",
        "2018-01-01T00:60:00Z",
        "2016-12-31T23:59:60Z", // leap-second instants are refused
        "2018-01-01T00:00:00.Z",
        "2018-01-01T00:00:00 TDB",
        "2018-01-01T00:00:00+25:00",
        "1850-01-01T00:00:00Z",
        "tomorrow",
    ] {
        let err = parse_epoch_utc("orbit.epoch", s).expect_err(s).to_string();
        assert!(err.starts_with("orbit.epoch: "), "{s}: {err}");
        assert!(!err.contains('\n'), "{err}");
    }
}

#[test]
fn analytic_leap_seconds_tt_minus_utc() {
    // TT − UTC = 32.184 s + (TAI − UTC); TAI − UTC went from 36 s to 37 s at the leap second
    // at the end of 2016 (IERS Bulletin C 52), and has not changed since.
    let before = parse_epoch_utc("e", "2016-12-31T23:00:00Z").unwrap();
    let after = parse_epoch_utc("e", "2017-01-01T00:00:00Z").unwrap();
    assert!(
        (tt_minus_utc_s(before) - 68.184).abs() < 1e-9,
        "{}",
        tt_minus_utc_s(before)
    );
    assert!(
        (tt_minus_utc_s(after) - 69.184).abs() < 1e-9,
        "{}",
        tt_minus_utc_s(after)
    );
    let e2017 = parse_epoch_utc("e", "2017-06-01T00:00:00Z").unwrap();
    assert!((tt_minus_utc_s(e2017) - 69.184).abs() < 1e-9);
    // 2000: TAI − UTC = 32 s (since 1999-01-01).
    let e2000 = parse_epoch_utc("e", "2000-01-01T12:00:00Z").unwrap();
    assert!((tt_minus_utc_s(e2000) - 64.184).abs() < 1e-9);
    // The last hour of 2016 lasted 3601 SI seconds.
    assert!(((after - before).to_seconds() - 3601.0).abs() < 1e-9);
    let s59 = parse_epoch_utc("e", "2016-12-31T23:59:59Z").unwrap();
    assert!(((after - s59).to_seconds() - 2.0).abs() < 1e-9);
}

#[test]
fn analytic_tt_and_tdb_centuries() {
    // J2000.0 is 2000-01-01T12:00:00 TT = 11:58:55.816 UTC.
    let j2000 = parse_epoch_utc("e", "2000-01-01T11:58:55.816Z").unwrap();
    assert!(tt_centuries_since_j2000(j2000).abs() < 1e-15);
    // TDB − TT is periodic with amplitude 1.657 ms (Fairhead & Bretagnon): < 2e-3 s, i.e.
    // < 6.4e-13 centuries.
    for s in [
        "2000-01-01T00:00:00Z",
        "2018-03-20T16:15:00Z",
        "2035-12-31T00:00:00Z",
    ] {
        let e = parse_epoch_utc("e", s).unwrap();
        let d = (tdb_centuries_since_j2000(e) - tt_centuries_since_j2000(e)) * 36525.0 * 86400.0;
        assert!(d.abs() < 2e-3, "{s}: TDB − TT = {d} s");
    }
    // One Julian century is 36525 days of TT.
    let a = parse_epoch_utc("e", "2010-01-01T00:00:00Z").unwrap();
    let b = parse_epoch_utc("e", "2010-01-02T00:00:00Z").unwrap();
    let dt = (tt_centuries_since_j2000(b) - tt_centuries_since_j2000(a)) * 36525.0;
    assert!((dt - 1.0).abs() < 1e-12);
}
