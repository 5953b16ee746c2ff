//! Epochs: ISO-8601 UTC in and out, TT and TDB for the ephemerides.
//!
//! Time is a type ([`Epoch`], from hifitime), never a bare float: a case file's UTC
//! string becomes an `Epoch` at the edge ([`parse_epoch_utc`]), the series read TT or TDB
//! centuries from it ([`tt_centuries_since_j2000`], [`tdb_centuries_since_j2000`]), and
//! results print as ISO UTC again ([`format_iso_utc`]). hifitime carries the leap-second
//! table (UTC ↔ TAI), TT = TAI + 32.184 s and TDB − TT (the periodic ≈ 1.7 ms terms).

pub use hifitime::Epoch;
use hifitime::{TimeScale, Unit};

use crate::error::CaseError;

/// Earliest and latest UTC year accepted from a user: UTC with whole leap seconds starts in
/// 1972 (hifitime models 1960–1971 with the old rubber seconds), and past 2200 the
/// ephemeris series and the leap-second table say nothing useful.
pub const YEAR_RANGE_UTC: (i32, i32) = (1960, 2200);

/// Parses an ISO-8601 UTC epoch such as `2018-03-20T16:15:00Z`.
///
/// Accepted: `YYYY-MM-DD`, optionally followed by `T` (or one space) and `HH:MM`,
/// `HH:MM:SS` or `HH:MM:SS.fff…` (up to nanoseconds), optionally followed by `Z` or a
/// numeric offset `±HH:MM` (then converted to UTC). A missing designator means UTC.
/// `SS = 60` (a leap-second instant) is refused: see [`format_iso_utc`].
///
/// The epoch is returned in the TT time scale, so that adding durations and subtracting
/// epochs count SI seconds straight through leap seconds.
///
/// # Errors
/// [`CaseError::Invalid`] naming `field`, the string and what is wrong with it, in one line.
///
/// # Example
/// ```
/// use smartdust::astro::time::{format_iso_utc, parse_epoch_utc};
/// let e = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
/// assert_eq!(format_iso_utc(e), "2018-03-20T16:15:00.000Z");
/// assert!(parse_epoch_utc("epoch", "2018-02-30T00:00:00Z").is_err());
/// ```
pub fn parse_epoch_utc(field: &str, s: &str) -> Result<Epoch, CaseError> {
    let bad = |why: &str| {
        CaseError::invalid(
            field,
            format!("{s:?} is not an ISO-8601 UTC epoch (YYYY-MM-DDTHH:MM:SS[.sss][Z]): {why}"),
        )
    };
    let t = s.trim();
    let (date, rest) = match t.find(['T', 't', ' ']) {
        Some(k) => (&t[..k], &t[k + 1..]),
        None => (t, ""),
    };
    let d: Vec<&str> = date.split('-').collect();
    if d.len() != 3 || d[0].len() != 4 || d[1].len() != 2 || d[2].len() != 2 {
        return Err(bad("the date must read YYYY-MM-DD"));
    }
    let year: i32 = digits(d[0]).ok_or_else(|| bad("the year is not a number"))? as i32;
    let month = digits(d[1]).ok_or_else(|| bad("the month is not a number"))? as u8;
    let day = digits(d[2]).ok_or_else(|| bad("the day is not a number"))? as u8;
    if !(YEAR_RANGE_UTC.0..=YEAR_RANGE_UTC.1).contains(&year) {
        return Err(bad(&format!(
            "year {year} is outside {}..={}",
            YEAR_RANGE_UTC.0, YEAR_RANGE_UTC.1
        )));
    }
    if !(1..=12).contains(&month) {
        return Err(bad(&format!("month {month} is outside 1..=12")));
    }
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let month_days = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    let dim = month_days[usize::from(month) - 1];
    if day < 1 || day > dim {
        return Err(bad(&format!(
            "day {day} is outside 1..={dim} for this month"
        )));
    }

    // Time of day and designator.
    let (clock, offset_min) =
        split_designator(rest).ok_or_else(|| bad("bad UTC designator (use Z or ±HH:MM)"))?;
    let (mut hour, mut minute, mut second, mut nanos) = (0u8, 0u8, 0u8, 0u32);
    if !clock.is_empty() {
        let c: Vec<&str> = clock.split(':').collect();
        if c.len() < 2 || c.len() > 3 || c[0].len() != 2 || c[1].len() != 2 {
            return Err(bad("the time must read HH:MM[:SS[.sss]]"));
        }
        hour = digits(c[0]).ok_or_else(|| bad("the hour is not a number"))? as u8;
        minute = digits(c[1]).ok_or_else(|| bad("the minute is not a number"))? as u8;
        if c.len() == 3 {
            let (whole, frac) = match c[2].split_once('.') {
                Some((w, f)) => (w, f),
                None => (c[2], ""),
            };
            if whole.len() != 2 {
                return Err(bad("the seconds must read SS[.sss]"));
            }
            second = digits(whole).ok_or_else(|| bad("the seconds are not a number"))? as u8;
            if c[2].contains('.') {
                if frac.is_empty() || frac.len() > 9 {
                    return Err(bad("the fraction of a second needs 1 to 9 digits"));
                }
                let f =
                    digits(frac).ok_or_else(|| bad("the fraction of a second is not a number"))?;
                nanos = (f * 10u64.pow(9 - frac.len() as u32)) as u32;
            }
        }
        if hour > 23 {
            return Err(bad(&format!("hour {hour} is outside 0..=23")));
        }
        if minute > 59 {
            return Err(bad(&format!("minute {minute} is outside 0..=59")));
        }
        if second > 60 {
            return Err(bad(&format!("second {second} is outside 0..=60")));
        }
    }
    if second == 60 {
        // hifitime 4.3's TAI → UTC calendar conversion lags by 1 s in the 37 s before each
        // leap second, so a leap-second instant could not be printed back; refuse it.
        return Err(bad(
            "leap-second instants (SS = 60) are not accepted; use 23:59:59.999 or the next second",
        ));
    }
    let epoch = Epoch::maybe_from_gregorian_utc(year, month, day, hour, minute, second, nanos)
        .map_err(|e| bad(&e.to_string()))?;
    // Returned in TT, a uniform scale: `e + d` and `b - a` then count SI seconds across
    // leap seconds (hifitime does epoch arithmetic in the epoch's own scale, and UTC's
    // skips them).
    Ok((epoch - Unit::Minute * offset_min).to_time_scale(TimeScale::TT))
}

/// The string of ASCII digits as a number, or `None`.
fn digits(s: &str) -> Option<u64> {
    if s.is_empty() || s.len() > 18 || !s.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

/// Splits `HH:MM:SS.sss[Z|±HH:MM]` into the clock part and the offset east of UTC in minutes.
fn split_designator(rest: &str) -> Option<(&str, i64)> {
    if let Some(clock) = rest.strip_suffix(['Z', 'z']) {
        return Some((clock, 0));
    }
    if let Some(k) = rest.rfind(['+', '-']) {
        let (clock, off) = (&rest[..k], &rest[k..]);
        let sign = if off.starts_with('-') { -1 } else { 1 };
        let (h, m) = off[1..].split_once(':')?;
        if h.len() != 2 || m.len() != 2 {
            return None;
        }
        let (h, m) = (digits(h)? as i64, digits(m)? as i64);
        if h > 14 || m > 59 {
            return None;
        }
        return Some((clock, sign * (60 * h + m)));
    }
    Some((rest, 0))
}

/// Formats an epoch as ISO-8601 UTC with milliseconds, e.g. `2018-03-20T16:15:00.000Z`.
///
/// Rounded to the nearest millisecond in UTC. hifitime 4.3's TAI → UTC calendar conversion
/// prints one second early in the 37 s before a leap second (its UTC → TAI direction is
/// right), so the fields are checked by converting them back and, when they come out one
/// second early, taken from one second later. A leap-second instant itself (23:59:60.xxx)
/// prints as 23:59:59.xxx.
pub fn format_iso_utc(e: Epoch) -> String {
    let tai = e.to_time_scale(TimeScale::TAI).round(Unit::Millisecond * 1);
    let fields_at = |x: Epoch| x.to_time_scale(TimeScale::UTC).to_gregorian_utc();
    let back = |f: (i32, u8, u8, u8, u8, u8, u32)| {
        Epoch::maybe_from_gregorian_utc(f.0, f.1, f.2, f.3, f.4, f.5, f.6)
            .map(|b| b.to_time_scale(TimeScale::TAI))
            .ok()
    };
    let mut f = fields_at(tai);
    if back(f).is_some_and(|b| (tai - b).to_seconds() >= 0.5) {
        let g = fields_at(tai + Unit::Second * 1);
        if back(g).is_some_and(|b| (tai - b).to_seconds().abs() < 0.5) {
            f = g;
        }
    }
    let (y, mo, d, h, mi, s, ns) = f;
    format!(
        "{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{:03}Z",
        ns / 1_000_000
    )
}

/// Julian centuries of TT since J2000.0 (2000-01-01T12:00:00 TT): the `T` of the IAU
/// precession, obliquity and Meeus' series.
pub fn tt_centuries_since_j2000(e: Epoch) -> f64 {
    e.to_tt_centuries_j2k()
}

/// Julian centuries of TDB since J2000.0 TDB: the argument of the planetary and lunar
/// theories (within 1.7 ms, i.e. 5e-13 centuries, of [`tt_centuries_since_j2000`]).
pub fn tdb_centuries_since_j2000(e: Epoch) -> f64 {
    e.to_tdb_centuries_since_j2000()
}

/// TT − UTC at `e`, in s: 32.184 s plus the leap seconds TAI − UTC (69.184 s from
/// 2017-01-01 on). hifitime 4.3 already reports the new count in the 37 s before a leap
/// second (see [`format_iso_utc`]).
pub fn tt_minus_utc_s(e: Epoch) -> f64 {
    (e.to_tt_duration() - e.to_utc_duration()).to_seconds()
}

/// Julian date in UTC (used as UT1 ≈ UTC by the Earth rotation angle), split into a whole
/// part at 0h and the fraction of the day, to keep the fraction's precision.
pub fn jd_utc_split(e: Epoch) -> (f64, f64) {
    let utc = e.to_time_scale(TimeScale::UTC);
    let (y, mo, d, _, _, _, _) = utc.to_gregorian_utc();
    let midnight = Epoch::from_gregorian_utc_at_midnight(y, mo, d);
    let frac = (utc - midnight).to_unit(Unit::Day);
    (2_451_544.5 + days_from_2000_01_01(y, mo, d) as f64, frac)
}

/// Days from 2000-01-01 to the given Gregorian date (negative before), by the
/// proleptic-Gregorian day count of the civil calendar (March-based years).
fn days_from_2000_01_01(y: i32, m: u8, d: u8) -> i64 {
    let civil = |y: i32, m: u8, d: u8| -> i64 {
        let y = i64::from(y) - i64::from(m <= 2);
        let era = y.div_euclid(400);
        let yoe = y - era * 400;
        let mp = (i64::from(m) + 9) % 12;
        let doy = (153 * mp + 2) / 5 + i64::from(d) - 1;
        let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
        era * 146_097 + doe
    };
    civil(y, m, d) - civil(2000, 1, 1)
}
