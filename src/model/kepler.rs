//! Classical Keplerian elements and their conversion to and from an inertial Cartesian state.
//!
//! Angles in rad, lengths in km, `μ` in km³/s² (any consistent units work). Singular cases
//! (Vallado, *Fundamentals of Astrodynamics*, 4th ed., §2.5, algorithms 9–10):
//!
//! - circular (`e < E_CIRCULAR`): `ω = 0` and `ν` is the argument of latitude `u`;
//! - equatorial (`i < I_EQUATORIAL` or `π − i < I_EQUATORIAL`): `Ω = 0` and `ω` is the
//!   longitude of perigee `ϖ` measured from the x axis;
//! - circular and equatorial: `Ω = ω = 0` and `ν` is the true longitude.
//!
//! With these conventions [`to_cartesian`] ∘ [`from_cartesian`] is the identity on the state.

use super::vec3::{cross, dot, norm, V3};
use std::f64::consts::TAU;

/// Below this eccentricity the orbit is treated as circular.
pub const E_CIRCULAR: f64 = 1e-11;
/// Below this inclination (rad), or this close to π, the orbit is treated as equatorial.
pub const I_EQUATORIAL: f64 = 1e-11;

/// Osculating Keplerian elements.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Keplerian {
    pub a_km: f64,
    pub e: f64,
    pub i_rad: f64,
    pub raan_rad: f64,
    pub argp_rad: f64,
    pub nu_rad: f64,
}

/// Wraps an angle into `[0, 2π)`.
#[inline]
pub fn wrap_tau(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y >= TAU {
        0.0
    } else {
        y
    }
}

impl Keplerian {
    /// Semi-latus rectum `p = a (1 − e²)` in km.
    pub fn p_km(&self) -> f64 {
        self.a_km * (1.0 - self.e * self.e)
    }
    /// Perigee radius `a (1 − e)` in km.
    pub fn rp_km(&self) -> f64 {
        self.a_km * (1.0 - self.e)
    }
    /// Apogee radius `a (1 + e)` in km.
    pub fn ra_km(&self) -> f64 {
        self.a_km * (1.0 + self.e)
    }
    /// Argument of latitude `u = ω + ν` in `[0, 2π)`.
    pub fn u_rad(&self) -> f64 {
        wrap_tau(self.argp_rad + self.nu_rad)
    }
}

/// Position (km) and velocity (km/s) of the elements, perifocal to inertial through
/// `R_z(Ω) R_x(i) R_z(ω)`.
pub fn to_cartesian(k: &Keplerian, mu: f64) -> (V3, V3) {
    let p = k.p_km();
    let (sn, cn) = k.nu_rad.sin_cos();
    let r = p / (1.0 + k.e * cn);
    let sq = (mu / p).sqrt();
    let (so, co) = k.raan_rad.sin_cos();
    let (si, ci) = k.i_rad.sin_cos();
    let (sw, cw) = k.argp_rad.sin_cos();
    // Columns of the perifocal-to-inertial rotation: P̂ (to perigee) and Q̂.
    let pv = [co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si];
    let qv = [-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si];
    let (xp, yp) = (r * cn, r * sn);
    let (vxp, vyp) = (-sq * sn, sq * (k.e + cn));
    let mut rr = [0.0; 3];
    let mut vv = [0.0; 3];
    for j in 0..3 {
        rr[j] = xp * pv[j] + yp * qv[j];
        vv[j] = vxp * pv[j] + vyp * qv[j];
    }
    (rr, vv)
}

/// Keplerian elements of an inertial state, with the singular cases of the module doc.
/// Angles in `[0, 2π)`. Hyperbolic states give `a < 0`, `e > 1`.
pub fn from_cartesian(r: &V3, v: &V3, mu: f64) -> Keplerian {
    let rn = norm(r);
    let v2 = dot(v, v);
    let h = cross(r, v);
    let hn = norm(&h);
    let rv = dot(r, v);
    // e = ((v² − μ/r) r − (r·v) v) / μ
    let ev = [
        ((v2 - mu / rn) * r[0] - rv * v[0]) / mu,
        ((v2 - mu / rn) * r[1] - rv * v[1]) / mu,
        ((v2 - mu / rn) * r[2] - rv * v[2]) / mu,
    ];
    let e = norm(&ev);
    let a = 1.0 / (2.0 / rn - v2 / mu);
    let i = (h[0].hypot(h[1])).atan2(h[2]);
    // Node vector n = ẑ × h.
    let nv = [-h[1], h[0], 0.0];
    let equatorial = i < I_EQUATORIAL || std::f64::consts::PI - i < I_EQUATORIAL;
    let circular = e < E_CIRCULAR;
    // Signed angle from `from` to `to` about the orbit normal ĥ.
    let angle_about_h = |from: &V3, to: &V3| -> f64 {
        let c = cross(from, to);
        wrap_tau((dot(&c, &h) / hn).atan2(dot(from, to)))
    };
    let (raan, argp, nu) = match (equatorial, circular) {
        (false, false) => {
            let raan = wrap_tau(nv[1].atan2(nv[0]));
            (raan, angle_about_h(&nv, &ev), angle_about_h(&ev, r))
        }
        (false, true) => {
            let raan = wrap_tau(nv[1].atan2(nv[0]));
            (raan, 0.0, angle_about_h(&nv, r))
        }
        (true, false) => (
            0.0,
            angle_about_h(&[1.0, 0.0, 0.0], &ev),
            angle_about_h(&ev, r),
        ),
        (true, true) => (0.0, 0.0, angle_about_h(&[1.0, 0.0, 0.0], r)),
    };
    Keplerian {
        a_km: a,
        e,
        i_rad: i,
        raan_rad: raan,
        argp_rad: argp,
        nu_rad: nu,
    }
}

/// Mean motion `n = √(μ/a³)` in rad/s.
pub fn mean_motion(a_km: f64, mu: f64) -> f64 {
    (mu / (a_km * a_km * a_km)).sqrt()
}

/// Mean anomaly (rad) of an elliptic orbit at true anomaly `nu`.
pub fn mean_from_true(e: f64, nu: f64) -> f64 {
    let ecc = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (0.5 * nu).tan()).atan();
    wrap_tau(ecc - e * ecc.sin())
}

/// True anomaly (rad) of an elliptic orbit at mean anomaly `m` (Newton on Kepler's equation).
pub fn true_from_mean(e: f64, m: f64) -> f64 {
    let m = wrap_tau(m);
    let mut ecc = if e < 0.8 { m } else { std::f64::consts::PI };
    for _ in 0..50 {
        let d = (ecc - e * ecc.sin() - m) / (1.0 - e * ecc.cos());
        ecc -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    wrap_tau(2.0 * (((1.0 + e) / (1.0 - e)).sqrt() * (0.5 * ecc).tan()).atan())
}
