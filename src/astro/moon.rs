//! The geocentric Moon: Meeus' truncation of ELP-2000/82.
//!
//! Reference: J. Meeus, *Astronomical Algorithms*, 2nd ed. (Willmann-Bell, 1998), ch. 47:
//! fundamental arguments eqs. 47.1–47.6, the additive terms A₁, A₂, A₃, and the periodic
//! terms of Tables 47.A (longitude Σl and distance Σr) and 47.B (latitude Σb), which are
//! the largest terms of Chapront-Touzé & Chapront's ELP-2000/82 theory. Meeus quotes an
//! accuracy of about 10″ in longitude and 4″ in latitude. Positions are referred to the
//! mean ecliptic and equinox of date.

/// Degrees to radians.
const DEG: f64 = std::f64::consts::PI / 180.0;

/// A periodic term of Table 47.A: multipliers of D, M, M′, F, then the coefficient of
/// `sin(arg)` in Σl (10⁻⁶ deg) and of `cos(arg)` in Σr (10⁻³ km).
type LrTerm = (i8, i8, i8, i8, f64, f64);

/// A periodic term of Table 47.B: multipliers of D, M, M′, F, then the coefficient of
/// `sin(arg)` in Σb (10⁻⁶ deg).
type BTerm = (i8, i8, i8, i8, f64);

/// Meeus Table 47.A (periodic terms for the longitude and distance of the Moon).
#[rustfmt::skip]
const TABLE_47A: [LrTerm; 60] = [
    (0, 0, 1, 0, 6288774.0, -20905355.0),
    (2, 0, -1, 0, 1274027.0, -3699111.0),
    (2, 0, 0, 0, 658314.0, -2955968.0),
    (0, 0, 2, 0, 213618.0, -569925.0),
    (0, 1, 0, 0, -185116.0, 48888.0),
    (0, 0, 0, 2, -114332.0, -3149.0),
    (2, 0, -2, 0, 58793.0, 246158.0),
    (2, -1, -1, 0, 57066.0, -152138.0),
    (2, 0, 1, 0, 53322.0, -170733.0),
    (2, -1, 0, 0, 45758.0, -204586.0),
    (0, 1, -1, 0, -40923.0, -129620.0),
    (1, 0, 0, 0, -34720.0, 108743.0),
    (0, 1, 1, 0, -30383.0, 104755.0),
    (2, 0, 0, -2, 15327.0, 10321.0),
    (0, 0, 1, 2, -12528.0, 0.0),
    (0, 0, 1, -2, 10980.0, 79661.0),
    (4, 0, -1, 0, 10675.0, -34782.0),
    (0, 0, 3, 0, 10034.0, -23210.0),
    (4, 0, -2, 0, 8548.0, -21636.0),
    (2, 1, -1, 0, -7888.0, 24208.0),
    (2, 1, 0, 0, -6766.0, 30824.0),
    (1, 0, -1, 0, -5163.0, -8379.0),
    (1, 1, 0, 0, 4987.0, -16675.0),
    (2, -1, 1, 0, 4036.0, -12831.0),
    (2, 0, 2, 0, 3994.0, -10445.0),
    (4, 0, 0, 0, 3861.0, -11650.0),
    (2, 0, -3, 0, 3665.0, 14403.0),
    (0, 1, -2, 0, -2689.0, -7003.0),
    (2, 0, -1, 2, -2602.0, 0.0),
    (2, -1, -2, 0, 2390.0, 10056.0),
    (1, 0, 1, 0, -2348.0, 6322.0),
    (2, -2, 0, 0, 2236.0, -9884.0),
    (0, 1, 2, 0, -2120.0, 5751.0),
    (0, 2, 0, 0, -2069.0, 0.0),
    (2, -2, -1, 0, 2048.0, -4950.0),
    (2, 0, 1, -2, -1773.0, 4130.0),
    (2, 0, 0, 2, -1595.0, 0.0),
    (4, -1, -1, 0, 1215.0, -3958.0),
    (0, 0, 2, 2, -1110.0, 0.0),
    (3, 0, -1, 0, -892.0, 3258.0),
    (2, 1, 1, 0, -810.0, 2616.0),
    (4, -1, -2, 0, 759.0, -1897.0),
    (0, 2, -1, 0, -713.0, -2117.0),
    (2, 2, -1, 0, -700.0, 2354.0),
    (2, 1, -2, 0, 691.0, 0.0),
    (2, -1, 0, -2, 596.0, 0.0),
    (4, 0, 1, 0, 549.0, -1423.0),
    (0, 0, 4, 0, 537.0, -1117.0),
    (4, -1, 0, 0, 520.0, -1571.0),
    (1, 0, -2, 0, -487.0, -1739.0),
    (2, 1, 0, -2, -399.0, 0.0),
    (0, 0, 2, -2, -381.0, -4421.0),
    (1, 1, 1, 0, 351.0, 0.0),
    (3, 0, -2, 0, -340.0, 0.0),
    (4, 0, -3, 0, 330.0, 0.0),
    (2, -1, 2, 0, 327.0, 0.0),
    (0, 2, 1, 0, -323.0, 1165.0),
    (1, 1, -1, 0, 299.0, 0.0),
    (2, 0, 3, 0, 294.0, 0.0),
    (2, 0, -1, -2, 0.0, 8752.0),
];

/// Meeus Table 47.B (periodic terms for the latitude of the Moon).
#[rustfmt::skip]
const TABLE_47B: [BTerm; 60] = [
    (0, 0, 0, 1, 5128122.0),
    (0, 0, 1, 1, 280602.0),
    (0, 0, 1, -1, 277693.0),
    (2, 0, 0, -1, 173237.0),
    (2, 0, -1, 1, 55413.0),
    (2, 0, -1, -1, 46271.0),
    (2, 0, 0, 1, 32573.0),
    (0, 0, 2, 1, 17198.0),
    (2, 0, 1, -1, 9266.0),
    (0, 0, 2, -1, 8822.0),
    (2, -1, 0, -1, 8216.0),
    (2, 0, -2, -1, 4324.0),
    (2, 0, 1, 1, 4200.0),
    (2, 1, 0, -1, -3359.0),
    (2, -1, -1, 1, 2463.0),
    (2, -1, 0, 1, 2211.0),
    (2, -1, -1, -1, 2065.0),
    (0, 1, -1, -1, -1870.0),
    (4, 0, -1, -1, 1828.0),
    (0, 1, 0, 1, -1794.0),
    (0, 0, 0, 3, -1749.0),
    (0, 1, -1, 1, -1565.0),
    (1, 0, 0, 1, -1491.0),
    (0, 1, 1, 1, -1475.0),
    (0, 1, 1, -1, -1410.0),
    (0, 1, 0, -1, -1344.0),
    (1, 0, 0, -1, -1335.0),
    (0, 0, 3, 1, 1107.0),
    (4, 0, 0, -1, 1021.0),
    (4, 0, -1, 1, 833.0),
    (0, 0, 1, -3, 777.0),
    (4, 0, -2, 1, 671.0),
    (2, 0, 0, -3, 607.0),
    (2, 0, 2, -1, 596.0),
    (2, -1, 1, -1, 491.0),
    (2, 0, -2, 1, -451.0),
    (0, 0, 3, -1, 439.0),
    (2, 0, 2, 1, 422.0),
    (2, 0, -3, -1, 421.0),
    (2, 1, -1, 1, -366.0),
    (2, 1, 0, 1, -351.0),
    (4, 0, 0, 1, 331.0),
    (2, -1, 1, 1, 315.0),
    (2, -2, 0, -1, 302.0),
    (0, 0, 1, 3, -283.0),
    (2, 1, 1, -1, -229.0),
    (1, 1, 0, -1, 223.0),
    (1, 1, 0, 1, 223.0),
    (0, 1, -2, -1, -220.0),
    (2, 1, -1, -1, -220.0),
    (1, 0, 1, 1, -185.0),
    (2, -1, -2, -1, 181.0),
    (0, 1, 2, 1, -177.0),
    (4, 0, -2, -1, 176.0),
    (4, -1, -1, -1, 166.0),
    (1, 0, 1, -1, -164.0),
    (4, 0, 1, -1, 132.0),
    (1, 0, -1, -1, -119.0),
    (4, -1, 0, -1, 115.0),
    (2, -2, 0, 1, 107.0),
];

/// The Moon's geocentric ecliptic coordinates of date with the intermediate sums, so a
/// test can check them against Meeus' worked example term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoonOfDate {
    /// Mean longitude L′, deg in [0, 360).
    pub mean_lon_deg: f64,
    /// Mean elongation D, deg in [0, 360).
    pub d_deg: f64,
    /// Sun's mean anomaly M, deg in [0, 360).
    pub m_deg: f64,
    /// Moon's mean anomaly M′, deg in [0, 360).
    pub m_moon_deg: f64,
    /// Argument of latitude F, deg in [0, 360).
    pub f_deg: f64,
    /// Eccentricity factor E (eq. 47.6).
    pub e_factor: f64,
    /// Σl, 10⁻⁶ deg.
    pub sum_l: f64,
    /// Σb, 10⁻⁶ deg.
    pub sum_b: f64,
    /// Σr, 10⁻³ km.
    pub sum_r: f64,
    /// Ecliptic longitude λ = L′ + Σl, rad in [0, 2π), mean equinox of date.
    pub lon_rad: f64,
    /// Ecliptic latitude β = Σb, rad.
    pub lat_rad: f64,
    /// Distance between the centres of Earth and Moon Δ = 385000.56 + Σr, km.
    pub distance_km: f64,
}

/// Meeus ch. 47 at `t` TT centuries since J2000 (his T of the JDE).
///
/// Fundamental arguments (deg): L′ (47.1), D (47.2), M (47.3), M′ (47.4), F (47.5), each a
/// quartic in T; A₁ = 119.75 + 131.849 T, A₂ = 53.09 + 479264.290 T,
/// A₃ = 313.45 + 481266.484 T; E = 1 − 0.002516 T − 0.0000074 T² (47.6) multiplies each
/// term once per unit of |multiplier of M|. Additive terms:
/// Σl += 3958 sin A₁ + 1962 sin(L′ − F) + 318 sin A₂;
/// Σb += −2235 sin L′ + 382 sin A₃ + 175 sin(A₁ − F) + 175 sin(A₁ + F)
///  + 127 sin(L′ − M′) − 115 sin(L′ + M′).
pub fn moon_ecliptic_of_date(t: f64) -> MoonOfDate {
    series(t, &TABLE_47A, &TABLE_47B, true)
}

/// Number of leading terms of each table in [`moon_ecliptic_of_date_coarse`].
pub const COARSE_TERMS: usize = 12;

/// The Moon from the first [`COARSE_TERMS`] terms of Tables 47.A and 47.B only (no
/// additive terms): ≈ 0.1° and 1000 km. Enough where only 1/82 of the Moon's position
/// matters — the Earth's offset from the Earth–Moon barycentre in the Sun's position.
pub fn moon_ecliptic_of_date_coarse(t: f64) -> MoonOfDate {
    series(
        t,
        &TABLE_47A[..COARSE_TERMS],
        &TABLE_47B[..COARSE_TERMS],
        false,
    )
}

/// Meeus ch. 47 with the given leading parts of the tables.
fn series(t: f64, table_a: &[LrTerm], table_b: &[BTerm], additive: bool) -> MoonOfDate {
    let quartic =
        |c: [f64; 5]| (c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])))).rem_euclid(360.0);
    let lp = quartic([
        218.3164477,
        481267.88123421,
        -0.0015786,
        1.0 / 538841.0,
        -1.0 / 65194000.0,
    ]);
    let d = quartic([
        297.8501921,
        445267.1114034,
        -0.0018819,
        1.0 / 545868.0,
        -1.0 / 113065000.0,
    ]);
    let m = quartic([
        357.5291092,
        35999.0502909,
        -0.0001536,
        1.0 / 24490000.0,
        0.0,
    ]);
    let mp = quartic([
        134.9633964,
        477198.8675055,
        0.0087414,
        1.0 / 69699.0,
        -1.0 / 14712000.0,
    ]);
    let f = quartic([
        93.2720950,
        483202.0175233,
        -0.0036539,
        -1.0 / 3526000.0,
        1.0 / 863310000.0,
    ]);
    let a1 = (119.75 + 131.849 * t) * DEG;
    let a2 = (53.09 + 479264.290 * t) * DEG;
    let a3 = (313.45 + 481266.484 * t) * DEG;
    let e = 1.0 - t * (0.002516 + t * 0.0000074);
    let ecc = |k: i8| match k.abs() {
        0 => 1.0,
        1 => e,
        _ => e * e,
    };
    let (dr, mr, mpr, fr, lpr) = (d * DEG, m * DEG, mp * DEG, f * DEG, lp * DEG);
    let arg = |kd: i8, km: i8, kmp: i8, kf: i8| {
        f64::from(kd) * dr + f64::from(km) * mr + f64::from(kmp) * mpr + f64::from(kf) * fr
    };
    let (mut sum_l, mut sum_r, mut sum_b) = (0.0, 0.0, 0.0);
    for &(kd, km, kmp, kf, cl, cr) in table_a {
        let (s, c) = arg(kd, km, kmp, kf).sin_cos();
        sum_l += cl * ecc(km) * s;
        sum_r += cr * ecc(km) * c;
    }
    for &(kd, km, kmp, kf, cb) in table_b {
        sum_b += cb * ecc(km) * arg(kd, km, kmp, kf).sin();
    }
    if additive {
        sum_l += 3958.0 * a1.sin() + 1962.0 * (lpr - fr).sin() + 318.0 * a2.sin();
        sum_b += -2235.0 * lpr.sin()
            + 382.0 * a3.sin()
            + 175.0 * (a1 - fr).sin()
            + 175.0 * (a1 + fr).sin()
            + 127.0 * (lpr - mpr).sin()
            - 115.0 * (lpr + mpr).sin();
    }
    MoonOfDate {
        mean_lon_deg: lp,
        d_deg: d,
        m_deg: m,
        m_moon_deg: mp,
        f_deg: f,
        e_factor: e,
        sum_l,
        sum_b,
        sum_r,
        lon_rad: ((lp + sum_l * 1e-6) * DEG).rem_euclid(std::f64::consts::TAU),
        lat_rad: sum_b * 1e-6 * DEG,
        distance_km: 385_000.56 + sum_r * 1e-3,
    }
}
