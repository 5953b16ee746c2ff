//! Modified equinoctial elements `(p, f, g, h, k, L)` (Walker, Ireland & Owens 1985; Betts,
//! *Practical Methods for Optimal Control*, §6.3) and their Gauss variational equations,
//! with time or the true longitude `L` as independent variable.
//!
//! The rates are those of `spec/EARTH_ORBIT.md` ("State forms"), which correct the
//! misprints of 001 (eqs 15, 16, 20) and 003 (eqs 5, 9): with `w = 1 + f cos L + g sin L`,
//! `s² = 1 + h² + k²`, `q = √(p/μ)` and the RTN components `(Δ_r, Δ_t, Δ_n)` of the
//! perturbing acceleration,
//!
//! - `ṗ = 2 (p/w) q Δ_t`
//! - `ḟ = q [Δ_r sin L + ((w+1) cos L + f) Δ_t / w − (h sin L − k cos L) g Δ_n / w]`
//! - `ġ = q [−Δ_r cos L + ((w+1) sin L + g) Δ_t / w + (h sin L − k cos L) f Δ_n / w]`
//! - `ḣ = q s² Δ_n cos L / (2w)`, `k̇ = q s² Δ_n sin L / (2w)`
//! - `L̇ = √(μ p) (w/p)² + q (h sin L − k cos L) Δ_n / w`
//!
//! The set is non-singular for every posigrade orbit (`i < π`); `i = π` is its one singular
//! point (no retrograde factor is used).

use super::kepler::{wrap_tau, Keplerian};
use super::vec3::{cross, dot, norm, scale, V3};

/// Modified equinoctial elements (`p` in km, `L` in rad).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Meoe {
    pub p_km: f64,
    pub f: f64,
    pub g: f64,
    pub h: f64,
    pub k: f64,
    pub l_rad: f64,
}

impl Meoe {
    pub fn to_array(&self) -> [f64; 6] {
        [self.p_km, self.f, self.g, self.h, self.k, self.l_rad]
    }
    pub fn from_slice(y: &[f64]) -> Self {
        Self {
            p_km: y[0],
            f: y[1],
            g: y[2],
            h: y[3],
            k: y[4],
            l_rad: y[5],
        }
    }

    /// Unit vectors `f̂, ĝ, ŵ` of the equinoctial frame (Betts eq 6.34): `r = r (cos L f̂ +
    /// sin L ĝ)`.
    pub fn frame(&self) -> [V3; 3] {
        let (h, k) = (self.h, self.k);
        let s2 = 1.0 + h * h + k * k;
        let alpha2 = h * h - k * k;
        let fh = [(1.0 + alpha2) / s2, 2.0 * h * k / s2, -2.0 * k / s2];
        let gh = [2.0 * h * k / s2, (1.0 - alpha2) / s2, 2.0 * h / s2];
        let wh = [2.0 * k / s2, -2.0 * h / s2, (1.0 - h * h - k * k) / s2];
        [fh, gh, wh]
    }
}

/// Keplerian → MEOE (001 eq 13, 003 eqs 3–8 with `g = e sin(ω + Ω)`).
pub fn from_keplerian(kep: &Keplerian) -> Meoe {
    let lon_p = kep.argp_rad + kep.raan_rad;
    let t = (0.5 * kep.i_rad).tan();
    Meoe {
        p_km: kep.p_km(),
        f: kep.e * lon_p.cos(),
        g: kep.e * lon_p.sin(),
        h: t * kep.raan_rad.cos(),
        k: t * kep.raan_rad.sin(),
        l_rad: kep.raan_rad + kep.argp_rad + kep.nu_rad,
    }
}

/// MEOE → Keplerian, with the singular-case conventions of [`super::kepler`] (the
/// element that is undefined is set to 0 and its angle is carried by the next one).
pub fn to_keplerian(m: &Meoe) -> Keplerian {
    use super::kepler::{E_CIRCULAR, I_EQUATORIAL};
    let e = m.f.hypot(m.g);
    let tan_half_i = m.h.hypot(m.k);
    let i = 2.0 * tan_half_i.atan();
    let raan = if i < I_EQUATORIAL {
        0.0
    } else {
        wrap_tau(m.k.atan2(m.h))
    };
    let lon_p = if e < E_CIRCULAR { raan } else { m.g.atan2(m.f) };
    Keplerian {
        a_km: m.p_km / (1.0 - e * e),
        e,
        i_rad: i,
        raan_rad: raan,
        argp_rad: wrap_tau(lon_p - raan),
        nu_rad: wrap_tau(m.l_rad - lon_p),
    }
}

/// MEOE → position (km) and velocity (km/s): `r = r (cos L f̂ + sin L ĝ)`,
/// `v = √(μ/p) [−(g + sin L) f̂ + (f + cos L) ĝ]`.
pub fn to_cartesian(m: &Meoe, mu: f64) -> (V3, V3) {
    let [fh, gh, _] = m.frame();
    let (sl, cl) = m.l_rad.sin_cos();
    let w = 1.0 + m.f * cl + m.g * sl;
    let r = m.p_km / w;
    let sq = (mu / m.p_km).sqrt();
    let mut rr = [0.0; 3];
    let mut vv = [0.0; 3];
    for j in 0..3 {
        rr[j] = r * (cl * fh[j] + sl * gh[j]);
        vv[j] = sq * (-(m.g + sl) * fh[j] + (m.f + cl) * gh[j]);
    }
    (rr, vv)
}

/// Position and velocity → MEOE. `L` is unwrapped to lie within π of `l_near` (pass the
/// previous value to keep `L` continuous along a trajectory, or 0).
pub fn from_cartesian(r: &V3, v: &V3, mu: f64, l_near: f64) -> Meoe {
    let hv = cross(r, v);
    let hn = norm(&hv);
    let wh = scale(1.0 / hn, &hv);
    let denom = 1.0 + wh[2];
    let h = -wh[1] / denom;
    let k = wh[0] / denom;
    let rn = norm(r);
    // e = v × h / μ − r̂
    let vxh = cross(v, &hv);
    let ev = [
        vxh[0] / mu - r[0] / rn,
        vxh[1] / mu - r[1] / rn,
        vxh[2] / mu - r[2] / rn,
    ];
    let partial = Meoe {
        p_km: hn * hn / mu,
        f: 0.0,
        g: 0.0,
        h,
        k,
        l_rad: 0.0,
    };
    let [fh, gh, _] = partial.frame();
    let l = dot(r, &gh).atan2(dot(r, &fh));
    let l = l + std::f64::consts::TAU * ((l_near - l) / std::f64::consts::TAU).round();
    Meoe {
        f: dot(&ev, &fh),
        g: dot(&ev, &gh),
        l_rad: l,
        ..partial
    }
}

/// `d(p, f, g, h, k, L)/dt` for RTN perturbation `d_rtn = (Δ_r, Δ_t, Δ_n)` (km/s²).
#[inline]
pub fn rates_time(m: &[f64; 6], d_rtn: &V3, mu: f64) -> [f64; 6] {
    let [p, f, g, h, k, l] = *m;
    let [dr, dt, dn] = *d_rtn;
    let (sl, cl) = l.sin_cos();
    let w = 1.0 + f * cl + g * sl;
    let s2 = 1.0 + h * h + k * k;
    let q = (p / mu).sqrt();
    let hk = h * sl - k * cl;
    let wp = w / p;
    [
        2.0 * p / w * q * dt,
        q * (dr * sl + ((w + 1.0) * cl + f) * dt / w - hk * g * dn / w),
        q * (-dr * cl + ((w + 1.0) * sl + g) * dt / w + hk * f * dn / w),
        q * s2 * dn * cl / (2.0 * w),
        q * s2 * dn * sl / (2.0 * w),
        (mu * p).sqrt() * wp * wp + q * hk * dn / w,
    ]
}

/// `d(p, f, g, h, k, t)/dL`: every rate of [`rates_time`] divided by `L̇`, and `dt/dL = 1/L̇`
/// (001 integrates in `L` with `t` as a state).
#[inline]
pub fn rates_longitude(m: &[f64; 6], d_rtn: &V3, mu: f64) -> [f64; 6] {
    let r = rates_time(m, d_rtn, mu);
    let dt_dl = 1.0 / r[5];
    [
        r[0] * dt_dl,
        r[1] * dt_dl,
        r[2] * dt_dl,
        r[3] * dt_dl,
        r[4] * dt_dl,
        dt_dl,
    ]
}
