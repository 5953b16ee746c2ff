//! Ephemerides the engine can be handed (see [`super::Ephemeris`]).

use hifitime::Duration;

use super::Ephemeris;
use crate::astro::ephem::{moon_eme2000_km, SunEphemeris};
use crate::astro::time::Epoch;
use crate::model::vec3::{rot_x, V3};

/// Seed 002's idealised Sun: fixed distance, moving uniformly in the ecliptic at
/// `Ω⊕` from ecliptic longitude `lon0_rad` at `t = 0`; the Moon on a circular orbit in the
/// ecliptic at its mean distance and mean sidereal rate. Positions are returned in EME2000
/// (the ecliptic turned by the obliquity `obliquity_rad` about x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformCircular {
    pub sun_distance_km: f64,
    pub sun_rate_rad_s: f64,
    pub sun_lon0_rad: f64,
    pub moon_distance_km: f64,
    pub moon_rate_rad_s: f64,
    pub moon_lon0_rad: f64,
    pub obliquity_rad: f64,
}

impl UniformCircular {
    /// Mean Earth–Moon distance, km (Meeus, *Astronomical Algorithms*, ch. 47: 385 000.56 km).
    pub const MOON_DISTANCE_KM: f64 = 385_000.56;
    /// Moon's mean sidereal rate, rad/s (sidereal month 27.321 661 d).
    pub const MOON_RATE_RAD_S: f64 = std::f64::consts::TAU / (27.321_661 * 86_400.0);

    fn at(&self, d: f64, lon: f64) -> V3 {
        let (s, c) = lon.sin_cos();
        rot_x(self.obliquity_rad, &[d * c, d * s, 0.0])
    }
}

impl Ephemeris for UniformCircular {
    fn sun_km(&self, t_s: f64) -> V3 {
        self.at(
            self.sun_distance_km,
            self.sun_lon0_rad + self.sun_rate_rad_s * t_s,
        )
    }
    fn moon_km(&self, t_s: f64) -> V3 {
        self.at(
            self.moon_distance_km,
            self.moon_lon0_rad + self.moon_rate_rad_s * t_s,
        )
    }
    fn name(&self) -> &'static str {
        "uniform_circular"
    }
}

/// The real sky: the analytic geocentric Sun and Moon of [`crate::astro::ephem`] (Meeus
/// ch. 25 and 47, precessed to EME2000) at `epoch + t_s`, with `t_s` counted in SI seconds
/// (TT) from the case epoch.
///
/// Every call evaluates the series (a few µs for the Moon); a run that needs many calls per
/// day can tabulate them instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Analytic {
    /// The case epoch (`t_s = 0`).
    pub epoch: Epoch,
    /// Which Sun: Meeus' ellipse of date (default) or 003's fixed two-body ellipse.
    pub sun: SunEphemeris,
}

impl Analytic {
    /// The default ephemerides (Meeus Sun and Moon) from `epoch`.
    pub fn new(epoch: Epoch) -> Self {
        Analytic {
            epoch,
            sun: SunEphemeris::Analytic,
        }
    }

    fn at(&self, t_s: f64) -> Epoch {
        self.epoch + Duration::from_seconds(t_s)
    }
}

fn to_v3(v: nalgebra::Vector3<f64>) -> V3 {
    [v.x, v.y, v.z]
}

impl Ephemeris for Analytic {
    fn sun_km(&self, t_s: f64) -> V3 {
        to_v3(self.sun.sun_eme2000_km(self.at(t_s)))
    }
    fn moon_km(&self, t_s: f64) -> V3 {
        to_v3(moon_eme2000_km(self.at(t_s)))
    }
    fn name(&self) -> &'static str {
        match self.sun {
            SunEphemeris::Analytic => "analytic",
            SunEphemeris::TwoBody => "analytic_two_body_sun",
        }
    }
}

/// Chebyshev nodes (and coefficients) per segment of [`Tabulated`]: degree 13.
const CHEB_NODES: usize = 14;

/// One segment's Chebyshev coefficients of the three coordinates.
#[derive(Debug, Clone, Copy)]
struct Segment {
    c: [[f64; CHEB_NODES]; 3],
}

impl Segment {
    /// Fits `f` on `[t0, t0 + span]` at the Chebyshev nodes (interpolation, so the error is
    /// within a factor of a few of the best polynomial's).
    fn fit(f: &dyn Fn(f64) -> V3, t0: f64, span: f64) -> Segment {
        let n = CHEB_NODES;
        let mut vals = [[0.0; 3]; CHEB_NODES];
        for (k, v) in vals.iter_mut().enumerate() {
            let x = (std::f64::consts::PI * (k as f64 + 0.5) / n as f64).cos();
            *v = f(t0 + 0.5 * span * (x + 1.0));
        }
        let mut c = [[0.0; CHEB_NODES]; 3];
        for (axis, ca) in c.iter_mut().enumerate() {
            for (j, cj) in ca.iter_mut().enumerate() {
                let mut s = 0.0;
                for (k, v) in vals.iter().enumerate() {
                    s += v[axis]
                        * (std::f64::consts::PI * j as f64 * (k as f64 + 0.5) / n as f64).cos();
                }
                *cj = 2.0 * s / n as f64;
            }
        }
        Segment { c }
    }

    /// Clenshaw's recurrence at `x ∈ [−1, 1]`.
    #[inline]
    fn eval(&self, x: f64) -> V3 {
        let mut out = [0.0; 3];
        for (axis, o) in out.iter_mut().enumerate() {
            let c = &self.c[axis];
            let (mut b1, mut b2) = (0.0, 0.0);
            for &cj in c.iter().skip(1).rev() {
                let b0 = 2.0 * x * b1 - b2 + cj;
                b2 = b1;
                b1 = b0;
            }
            *o = x * b1 - b2 + 0.5 * c[0];
        }
        out
    }
}

/// One body's table: segments of `span_s` from `t0_s`, each fitted the first time it is
/// asked for (thread-safe), so a run pays for the days it flies only.
#[derive(Debug)]
struct Table {
    t0_s: f64,
    span_s: f64,
    segments: Vec<std::sync::OnceLock<Segment>>,
}

impl Table {
    fn new(t0_s: f64, t1_s: f64, span_s: f64) -> Table {
        let n = (((t1_s - t0_s) / span_s).ceil().max(0.0) as usize) + 1;
        Table {
            t0_s,
            span_s,
            segments: (0..n).map(|_| std::sync::OnceLock::new()).collect(),
        }
    }

    #[inline]
    fn at(&self, t_s: f64, f: &dyn Fn(f64) -> V3) -> V3 {
        let u = (t_s - self.t0_s) / self.span_s;
        // NaN and times before the table go to the series too.
        if u.is_nan() || u < 0.0 || u >= self.segments.len() as f64 {
            return f(t_s);
        }
        let k = u as usize;
        let a = self.t0_s + k as f64 * self.span_s;
        let seg = self.segments[k].get_or_init(|| Segment::fit(f, a, self.span_s));
        seg.eval(2.0 * (u - k as f64) - 1.0)
    }
}

/// Any ephemeris tabulated as Chebyshev polynomials of degree 13 per segment (2 days for
/// the Moon, 16 days for the Sun) over `[t0_s, t1_s]`, evaluated by Clenshaw's recurrence;
/// outside the span it asks the series. The Meeus Moon costs a few µs a call and an
/// engine run asks it several times per step; the table costs 14 series calls per
/// segment and ~0.1 µs per look-up. Deviation from the series (tested,
/// `analytic_tabulated_ephemeris_matches_the_series`, 400 days from 2018-03-20): at most
/// 3e-7 km for the Moon and 2.8e-3 km for the Sun (2e-11 au), bounds 1e-3 and 1e-2 km,
/// far inside the series' own error against DE421.
#[derive(Debug)]
pub struct Tabulated<E: Ephemeris> {
    pub inner: E,
    sun: Table,
    moon: Table,
}

impl<E: Ephemeris> Tabulated<E> {
    /// Segment length of the Moon's table, s.
    pub const MOON_SPAN_S: f64 = 2.0 * 86_400.0;
    /// Segment length of the Sun's table, s.
    pub const SUN_SPAN_S: f64 = 16.0 * 86_400.0;

    /// Tables of `inner` over `[t0_s, t1_s]` (s after the epoch).
    pub fn new(inner: E, t0_s: f64, t1_s: f64) -> Self {
        Tabulated {
            inner,
            sun: Table::new(t0_s, t1_s, Self::SUN_SPAN_S),
            moon: Table::new(t0_s, t1_s, Self::MOON_SPAN_S),
        }
    }
}

impl<E: Ephemeris> Ephemeris for Tabulated<E> {
    fn sun_km(&self, t_s: f64) -> V3 {
        self.sun.at(t_s, &|t| self.inner.sun_km(t))
    }
    fn moon_km(&self, t_s: f64) -> V3 {
        self.moon.at(t_s, &|t| self.inner.moon_km(t))
    }
    fn name(&self) -> &'static str {
        "tabulated"
    }
}
