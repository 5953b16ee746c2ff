//! Non-spherical Earth gravity: zonal J2 (and J3), and 001's degree-2 field with the
//! tesseral C22, S22 in the Earth-fixed frame.

use super::{Environment, ForceTerm};
use crate::model::vec3::{rot_z, V3};

/// Zonal harmonics J2 and J3 (unnormalised; `J_n = −C_n0`).
///
/// Gradient of `U = −(μ/r) Σ J_n (R/r)^n P_n(z/r)` (Vallado, 4th ed., eqs 8-27 and the J3
/// companion): with `ζ = z/r`,
/// `a_J2 = −(3/2) J2 μ R²/r⁵ [x(1 − 5ζ²), y(1 − 5ζ²), z(3 − 5ζ²)]`,
/// `a_J3 = −(5/2) J3 μ R³/r⁷ [x(3z − 7z³/r²), y(3z − 7z³/r²), 6z² − 7z⁴/r² − 3r²/5]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zonal {
    pub mu_km3_s2: f64,
    pub r_eq_km: f64,
    pub j2: f64,
    pub j3: f64,
}

impl Zonal {
    /// J2 (and J3) acceleration in km/s² at `r` (Earth-centred, the pole along z).
    #[inline]
    pub fn accel(&self, r: &V3) -> V3 {
        let [x, y, z] = *r;
        let r2 = x * x + y * y + z * z;
        let rn = r2.sqrt();
        let z2 = z * z / r2;
        let k2 = -1.5 * self.j2 * self.mu_km3_s2 * self.r_eq_km * self.r_eq_km / (r2 * r2 * rn);
        let mut a = [
            k2 * x * (1.0 - 5.0 * z2),
            k2 * y * (1.0 - 5.0 * z2),
            k2 * z * (3.0 - 5.0 * z2),
        ];
        if self.j3 != 0.0 {
            let k3 = -2.5 * self.j3 * self.mu_km3_s2 * self.r_eq_km.powi(3) / (r2 * r2 * r2 * rn);
            let c = 3.0 * z - 7.0 * z * z * z / r2;
            a[0] += k3 * x * c;
            a[1] += k3 * y * c;
            a[2] += k3 * (6.0 * z * z - 7.0 * z * z * z * z / r2 - 0.6 * r2);
        }
        a
    }
}

impl ForceTerm for Zonal {
    fn name(&self) -> &'static str {
        if self.j3 != 0.0 {
            "j2_j3"
        } else {
            "j2"
        }
    }
    fn acceleration_km_s2(&self, _env: &Environment, r: &V3, _v: &V3) -> V3 {
        self.accel(r)
    }
}

/// 001's degree-2 field (eqs 3–5): `U = μR²/r³ [C20 (3ζ² − 1)/2 + 3 (C22 (x̄² − ȳ²) + 2 S22
/// x̄ȳ)/r²]` in Earth-fixed coordinates `x̄, ȳ, z̄` — the same field as 001's principal-axis
/// form with `Γ22 = √(C22² + S22²)` at longitude `½ atan2(S22, C22)`. The Earth-fixed frame
/// turns by `θ(t) = θ₀ + ω⊕ t` about z (Earth rotation angle at the epoch plus the sidereal
/// rate; polar motion and precession are neglected, as in 001).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Degree2 {
    pub mu_km3_s2: f64,
    pub r_eq_km: f64,
    /// Unnormalised `C20` (negative, `= −J2`).
    pub c20: f64,
    pub c22: f64,
    pub s22: f64,
    /// Earth rotation angle at the epoch, rad.
    pub theta0_rad: f64,
    /// Earth's rotation rate, rad/s.
    pub omega_earth_rad_s: f64,
}

impl Degree2 {
    /// Acceleration in km/s², inertial, at `r` and `t_s` seconds after the epoch.
    pub fn accel(&self, t_s: f64, r: &V3) -> V3 {
        let theta = self.theta0_rad + self.omega_earth_rad_s * t_s;
        let rb = rot_z(-theta, r);
        let zonal = Zonal {
            mu_km3_s2: self.mu_km3_s2,
            r_eq_km: self.r_eq_km,
            j2: -self.c20,
            j3: 0.0,
        };
        let mut a = zonal.accel(&rb);
        let [x, y, z] = rb;
        let r2 = x * x + y * y + z * z;
        let r5 = r2 * r2 * r2.sqrt();
        let k = 3.0 * self.mu_km3_s2 * self.r_eq_km * self.r_eq_km;
        let big_a = self.c22 * (x * x - y * y) + 2.0 * self.s22 * x * y;
        a[0] += k * ((2.0 * self.c22 * x + 2.0 * self.s22 * y) / r5 - 5.0 * big_a * x / (r5 * r2));
        a[1] += k * ((-2.0 * self.c22 * y + 2.0 * self.s22 * x) / r5 - 5.0 * big_a * y / (r5 * r2));
        a[2] += k * (-5.0 * big_a * z / (r5 * r2));
        rot_z(theta, &a)
    }

    /// The potential (km²/s², without the central `μ/r`), for gradient checks.
    pub fn potential(&self, t_s: f64, r: &V3) -> f64 {
        let theta = self.theta0_rad + self.omega_earth_rad_s * t_s;
        let [x, y, z] = rot_z(-theta, r);
        let r2 = x * x + y * y + z * z;
        let rn = r2.sqrt();
        let k = self.mu_km3_s2 * self.r_eq_km * self.r_eq_km / (r2 * rn);
        k * (0.5 * self.c20 * (3.0 * z * z / r2 - 1.0)
            + 3.0 * (self.c22 * (x * x - y * y) + 2.0 * self.s22 * x * y) / r2)
    }
}

impl ForceTerm for Degree2 {
    fn name(&self) -> &'static str {
        "degree2"
    }
    fn acceleration_km_s2(&self, env: &Environment, r: &V3, _v: &V3) -> V3 {
        self.accel(env.t_s, r)
    }
}

/// Earth's mean motion about the Sun, rad/s: one sidereal year of 365.256 363 d (IERS),
/// the node rate a Sun-synchronous orbit matches.
pub const SIDEREAL_YEAR_RATE_RAD_S: f64 = std::f64::consts::TAU / (365.256_363 * 86_400.0);

/// Secular nodal rate of J2 (rad/s): `Ω̇ = −(3/2) n J2 (R/p)² cos i` (Vallado eq 9-41).
pub fn j2_nodal_rate_rad_s(a_km: f64, e: f64, i_rad: f64, mu: f64, r_eq_km: f64, j2: f64) -> f64 {
    let n = (mu / (a_km * a_km * a_km)).sqrt();
    let p = a_km * (1.0 - e * e);
    -1.5 * n * j2 * (r_eq_km / p).powi(2) * i_rad.cos()
}

/// Sun-synchronous inclination (rad): the `i` whose J2 nodal rate equals `node_rate_rad_s`,
/// or `None` when no inclination reaches it (`|cos i| > 1`).
pub fn sun_synchronous_inclination_rad(
    a_km: f64,
    e: f64,
    mu: f64,
    r_eq_km: f64,
    j2: f64,
    node_rate_rad_s: f64,
) -> Option<f64> {
    let unit_rate = j2_nodal_rate_rad_s(a_km, e, 0.0, mu, r_eq_km, j2);
    let c = node_rate_rad_s / unit_rate;
    (c.abs() <= 1.0).then(|| c.acos())
}
