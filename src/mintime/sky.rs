//! The Sun and Moon of a minimum-time solve, tabulated so that their time derivative is
//! analytic: the costate of `t` needs `∂a/∂t` of every term that moves with the epoch.
//!
//! The case's ephemeris ([`crate::force::Ephemeris`], by default the Meeus series of
//! [`crate::force::ephemeris::Analytic`]) is sampled at nodes `t_j = t_start + j·Δ` with
//! its velocity by the five-point central difference (step 600 s, truncation
//! `(ωh)⁴/30 ≈ 2e-13` relative for the Moon); between nodes the position is the cubic
//! Hermite interpolant, evaluated generically in [`num_dual::DualNum`], so `d/dt` of the
//! interpolant is exact. Interpolation error `(ωΔ)⁴/384` relative: `2e-11` for the Moon
//! at `Δ = 1 h` (a few metres), far below the series' own accuracy
//! (`regress_sky_*`/`analytic_sky_*` in `tests/mintime/`).

use num_dual::DualNum;

use super::meoe::V3d;
use crate::force::Ephemeris;

/// Node spacing of the default table, s.
pub const DEFAULT_NODE_S: f64 = 3600.0;
/// Step of the five-point velocity difference, s.
const RATE_STEP_S: f64 = 600.0;

/// Tabulated geocentric Sun and Moon (EME2000, km) with node velocities (km/s).
#[derive(Debug, Clone)]
pub struct Sky {
    pub t_start_s: f64,
    pub node_s: f64,
    sun: Vec<[f64; 6]>,
    moon: Vec<[f64; 6]>,
    /// Name of the sampled ephemeris.
    pub source: &'static str,
}

fn sample(f: &dyn Fn(f64) -> [f64; 3], t: f64) -> [f64; 6] {
    let h = RATE_STEP_S;
    let (m2, m1, p1, p2) = (f(t - 2.0 * h), f(t - h), f(t + h), f(t + 2.0 * h));
    let x = f(t);
    let mut out = [x[0], x[1], x[2], 0.0, 0.0, 0.0];
    for j in 0..3 {
        out[3 + j] = (m2[j] - 8.0 * m1[j] + 8.0 * p1[j] - p2[j]) / (12.0 * h);
    }
    out
}

impl Sky {
    /// Tabulates `eph` over `[t_start_s, t_end_s]` (s after the case epoch) with node
    /// spacing `node_s`, one node of margin on either side.
    pub fn tabulate(eph: &dyn Ephemeris, t_start_s: f64, t_end_s: f64, node_s: f64) -> Self {
        let t0 = t_start_s - node_s;
        let n = ((t_end_s - t0) / node_s).ceil().max(1.0) as usize + 2;
        let sun_f = |t: f64| eph.sun_km(t);
        let moon_f = |t: f64| eph.moon_km(t);
        let sun = (0..n)
            .map(|j| sample(&sun_f, t0 + j as f64 * node_s))
            .collect();
        let moon = (0..n)
            .map(|j| sample(&moon_f, t0 + j as f64 * node_s))
            .collect();
        Sky {
            t_start_s: t0,
            node_s,
            sun,
            moon,
            source: eph.name(),
        }
    }

    /// Last time covered, s.
    pub fn t_end_s(&self) -> f64 {
        self.t_start_s + (self.sun.len() - 1) as f64 * self.node_s
    }

    fn interp<D: DualNum<f64> + Copy>(&self, table: &[[f64; 6]], t: D) -> V3d<D> {
        let last = table.len() - 2;
        let x = (t.re() - self.t_start_s) / self.node_s;
        // Outside the table the end cubic is extrapolated (the flight checks the span).
        let j = if x.is_finite() {
            (x.floor().max(0.0) as usize).min(last)
        } else {
            0
        };
        let h = self.node_s;
        let s = (t - self.t_start_s - j as f64 * h) / h;
        let (a, b) = (&table[j], &table[j + 1]);
        let s2 = s * s;
        let s3 = s2 * s;
        let one = D::one();
        let h00 = s3 * 2.0 - s2 * 3.0 + one;
        let h10 = s3 - s2 * 2.0 + s;
        let h01 = s2 * 3.0 - s3 * 2.0;
        let h11 = s3 - s2;
        let mut out = [D::zero(); 3];
        for (k, o) in out.iter_mut().enumerate() {
            *o = h00 * a[k] + h10 * (a[3 + k] * h) + h01 * b[k] + h11 * (b[3 + k] * h);
        }
        out
    }

    /// Geocentric Sun, km, at `t` s after the epoch.
    pub fn sun<D: DualNum<f64> + Copy>(&self, t: D) -> V3d<D> {
        self.interp(&self.sun, t)
    }

    /// Geocentric Moon, km, at `t` s after the epoch.
    pub fn moon<D: DualNum<f64> + Copy>(&self, t: D) -> V3d<D> {
        self.interp(&self.moon, t)
    }
}
