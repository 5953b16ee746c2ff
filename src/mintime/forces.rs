//! 001's force model (eqs 3–12) for the minimum-time OCP, generic over
//! [`num_dual::DualNum`]: degree-2 gravity (C20, C22, S22) in the rotating Earth-fixed
//! frame, Sun and Moon in Battin's form, the ideal flat sail with `(AU/r⊙)²`, and the
//! conical shadow with the penumbra counted as umbra (spec misprint 4: the shadow is on
//! the anti-Sun side).
//!
//! The same formulas as the engine's terms ([`crate::force::gravity::Degree2`],
//! [`crate::force::third_body::battin`], [`crate::force::sail::IdealSail`],
//! [`crate::force::shadow`]); `regress_forces_*` in `tests/mintime/` checks them against
//! those at f64. Written again here only because the costates need their derivatives in
//! position *and* time (the epoch enters through Earth rotation and the ephemerides).

use num_dual::DualNum;

use super::meoe::{cross, dot, from_rtn, lift, norm, position_and_rtn, sub, to_rtn, V3d};
use super::sky::Sky;

/// Constants of seed 001, Appendix A (Tables A1, A2).
///
/// `μ⊕` is 398 600.4418 km³/s², not the tabulated 398 600.436233: 001's distance unit
/// DU = 42 164.169637 km = (μ/ω⊕²)^(1/3) holds for the former only (spec misprint 7).
pub mod seed001 {
    pub const MU_EARTH_KM3_S2: f64 = 398_600.441_8;
    pub const R_EARTH_KM: f64 = 6378.1366;
    pub const MU_MOON_KM3_S2: f64 = 4902.800076;
    pub const R_MOON_KM: f64 = 1737.4;
    pub const MU_SUN_KM3_S2: f64 = 132_712_440_040.944;
    pub const R_SUN_KM: f64 = 695_700.0;
    pub const AU_KM: f64 = 149_597_870.7;
    pub const TSI_W_M2: f64 = 1360.8;
    pub const C_KM_S: f64 = 299_792.458;
    pub const SIDEREAL_DAY_S: f64 = 86_164.090_54;
    pub const C20: f64 = -1.082_626_173_852_22e-3;
    pub const C22: f64 = 1.574_615_325_722_92e-6;
    pub const S22: f64 = -9.038_727_891_965_67e-7;

    /// `ω⊕ = 2π / t_sid` (eq A1), rad/s.
    pub fn omega_earth_rad_s() -> f64 {
        std::f64::consts::TAU / SIDEREAL_DAY_S
    }
    /// `r_GEO = (μ⊕/ω⊕²)^(1/3)` (eq A2), km.
    pub fn r_geo_km() -> f64 {
        (MU_EARTH_KM3_S2 / omega_earth_rad_s().powi(2)).cbrt()
    }
    /// Characteristic acceleration `a_c = 2 P⊙ A/m`, `P⊙ = TSI/c` (eq A3), km/s², for
    /// `A/m` in m²/kg.
    pub fn a_c_km_s2(area_to_mass_m2_kg: f64) -> f64 {
        // P⊙ in N/m² = TSI / (c in m/s); a in m/s² → km/s².
        2.0 * TSI_W_M2 / (C_KM_S * 1e3) * area_to_mass_m2_kg * 1e-3
    }
}

/// Which terms of the model are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Terms {
    pub degree2: bool,
    pub sun: bool,
    pub moon: bool,
    /// Earth's conical shadow (penumbra as umbra): thrust off inside.
    pub shadow: bool,
}

/// The force model of one solve.
#[derive(Debug, Clone)]
pub struct GeoModel {
    pub mu_km3_s2: f64,
    pub r_eq_km: f64,
    pub c20: f64,
    pub c22: f64,
    pub s22: f64,
    /// Earth rotation angle at the epoch, rad.
    pub theta0_rad: f64,
    pub omega_earth_rad_s: f64,
    pub mu_sun_km3_s2: f64,
    pub mu_moon_km3_s2: f64,
    pub r_sun_km: f64,
    pub au_km: f64,
    /// Characteristic acceleration at 1 au, km/s².
    pub a_c_km_s2: f64,
    pub terms: Terms,
    /// Scale `σ` of the shadow cone (1: Earth's): the shadow function is `c − σ(a + b)`,
    /// so the eclipses shrink to nothing as `σ → 0` (the homotopy that brings them in,
    /// [`super::averaged_solve`]).
    pub shadow_scale: f64,
    /// Depth `d` of the shadow: the share of the sail's acceleration it takes away (1:
    /// Earth's shadow, the sharp problem). At `d = 0` the boundaries are crossed with no
    /// effect, so walking `d` from 0 to 1 brings the eclipses in at their full size, with
    /// the jump conditions growing with `d` ([`super::averaged_solve`]).
    pub shadow_depth: f64,
    /// Width `ε` (rad of the shadow function) of a smoothed shadow, 0 for the sharp one:
    /// with `ε > 0` the sail's share of sunlight is `1 − d (1 − tanh(S/ε))/2`
    /// ([`GeoModel::smooth_light`]) at every point, no boundary is located and no jump
    /// applied; walking `ε` down to 0 continues a smoothed extremal to the sharp problem
    /// ([`super::averaged_solve`]).
    pub shadow_width: f64,
    pub sky: Sky,
}

impl GeoModel {
    /// Degree-2 field (001 eqs 3–5) at inertial `r`, time `t`: the Earth-fixed frame turned
    /// by `θ = θ₀ + ω⊕ t` about z.
    pub fn degree2<D: DualNum<f64> + Copy>(&self, t: D, r: &V3d<D>) -> V3d<D> {
        let th = t * self.omega_earth_rad_s + self.theta0_rad;
        let (s, c) = (th.sin(), th.cos());
        let x = c * r[0] + s * r[1];
        let y = c * r[1] - s * r[0];
        let z = r[2];
        let r2 = x * x + y * y + z * z;
        let rn = r2.sqrt();
        let r5 = r2 * r2 * rn;
        let z2 = z * z / r2;
        let mu_r2 = self.mu_km3_s2 * self.r_eq_km * self.r_eq_km;
        let k2 = r5.recip() * (1.5 * self.c20 * mu_r2);
        let one = D::one();
        let k = 3.0 * mu_r2;
        let big_a = (x * x - y * y) * self.c22 + x * y * (2.0 * self.s22);
        let r7 = r5 * r2;
        let ab = [
            k2 * x * (one - z2 * 5.0)
                + ((x * self.c22 + y * self.s22) * 2.0 / r5 - big_a * x * 5.0 / r7) * k,
            k2 * y * (one - z2 * 5.0)
                + ((x * self.s22 - y * self.c22) * 2.0 / r5 - big_a * y * 5.0 / r7) * k,
            k2 * z * (D::from(3.0) - z2 * 5.0) - big_a * z * 5.0 / r7 * k,
        ];
        [c * ab[0] - s * ab[1], s * ab[0] + c * ab[1], ab[2]]
    }

    /// Everything but the sail at inertial `r` (km), time `t` (s): km/s².
    pub fn natural<D: DualNum<f64> + Copy>(&self, t: D, r: &V3d<D>) -> V3d<D> {
        let mut a = if self.terms.degree2 {
            self.degree2(t, r)
        } else {
            [D::zero(); 3]
        };
        if self.terms.sun {
            let b = battin(self.mu_sun_km3_s2, r, &self.sky.sun(t));
            a = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        }
        if self.terms.moon {
            let b = battin(self.mu_moon_km3_s2, r, &self.sky.moon(t));
            a = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        }
        a
    }

    /// Sunlight direction `ŝ` (Sun → sail, unit) and distance (km).
    pub fn sunlight<D: DualNum<f64> + Copy>(&self, t: D, r: &V3d<D>) -> (V3d<D>, D) {
        let s = sub(r, &self.sky.sun(t));
        let d = norm(&s);
        ([s[0] / d, s[1] / d, s[2] / d], d)
    }

    /// Ideal flat sail `a_c (AU/d)² cos²α n̂`, `cos α = n̂·ŝ` (spec "Forces"), the other
    /// face's force for `n̂·ŝ < 0` (always away from the Sun).
    pub fn sail<D: DualNum<f64> + Copy>(&self, t: D, r: &V3d<D>, n: &V3d<D>) -> V3d<D> {
        let (s_hat, d) = self.sunlight(t, r);
        let c = dot(n, &s_hat);
        let sign = if c.re() < 0.0 { -1.0 } else { 1.0 };
        let m = (d.recip() * self.au_km).powi(2) * c * c * (self.a_c_km_s2 * sign);
        [n[0] * m, n[1] * m, n[2] * m]
    }

    /// RTN perturbation `Δ = Cᵀ a` at `y = [p, f, g, h, k, t]`, longitude `l`, with the sail
    /// at the RTN normal `n_rtn` (held fixed: the envelope theorem, see [`super::ocp`]) or
    /// off (`None`: shadow, or no sail).
    pub fn perturbation<D: DualNum<f64> + Copy>(
        &self,
        y: &[D],
        l: D,
        n_rtn: Option<&[f64; 3]>,
    ) -> V3d<D> {
        self.perturbation_dimmed(y, l, n_rtn, D::one())
    }

    /// [`GeoModel::perturbation`] with the sail's acceleration times `light` (the share
    /// of sunlight left: `1 − d` in the shadow, [`GeoModel::shadow_depth`], or the
    /// smoothed share, [`GeoModel::smooth_light`], whose gradient then enters the
    /// costates through `∂Δ/∂y`).
    pub fn perturbation_dimmed<D: DualNum<f64> + Copy>(
        &self,
        y: &[D],
        l: D,
        n_rtn: Option<&[f64; 3]>,
        light: D,
    ) -> V3d<D> {
        let (r, basis) = position_and_rtn(y, l);
        let t = y[5];
        let mut a = self.natural(t, &r);
        if let Some(n) = n_rtn {
            let ni = from_rtn(&basis, &lift(n));
            let s = self.sail(t, &r, &ni);
            a = [
                a[0] + s[0] * light,
                a[1] + s[1] * light,
                a[2] + s[2] * light,
            ];
        }
        to_rtn(&basis, &a)
    }

    /// Shadow event function `c − σ(a + b)` (`σ` = [`GeoModel::shadow_scale`]; conical, penumbra as umbra; Montenbruck & Gill
    /// §3.4.2, [`crate::force::shadow`]): negative when any part of the solar disk is
    /// hidden by the Earth. `a`, `b`: apparent radii of Sun and Earth, `c`: their
    /// separation, seen from the sail.
    pub fn shadow_function<D: DualNum<f64> + Copy>(&self, y: &[D], l: D) -> D {
        let (r, _) = position_and_rtn(y, l);
        let sun = self.sky.sun(y[5]);
        let to_sun = sub(&sun, &r);
        let ds = norm(&to_sun);
        let dr = norm(&r);
        let a = (ds.recip() * self.r_sun_km).asin();
        let b = (dr.recip() * self.r_eq_km).asin();
        let m = [-r[0], -r[1], -r[2]];
        let c = norm(&cross(&m, &to_sun)).atan2(dot(&m, &to_sun));
        c - (a + b) * self.shadow_scale
    }

    /// Whether the shadow is on and smoothed ([`GeoModel::shadow_width`] `> 0`).
    pub fn smoothed(&self) -> bool {
        self.terms.shadow && self.shadow_width > 0.0
    }

    /// The smoothed share of sunlight `1 − d (1 − tanh(S/ε))/2` at `(y, L)`
    /// ([`GeoModel::shadow_width`] `ε`, [`GeoModel::shadow_depth`] `d`, `S` the shadow
    /// function): 1 deep in sunlight, `1 − d` deep in the shadow, `1 − d/2` on the
    /// boundary. Only meaningful when [`GeoModel::smoothed`].
    pub fn smooth_light<D: DualNum<f64> + Copy>(&self, y: &[D], l: D) -> D {
        let s = self.shadow_function(y, l) / self.shadow_width;
        // Past |S/ε| = 40, tanh is ±1 to the last bit (and num-dual's tanh of a dual
        // overflows near 355: cosh² past f64's range).
        let th = if s.re().abs() > 40.0 {
            D::from(s.re().signum())
        } else {
            s.tanh()
        };
        D::one() - (D::one() - th) * (0.5 * self.shadow_depth)
    }
}

/// Battin's third-body form (001 eqs 7–9, attractive sign; see
/// [`crate::force::third_body`]).
pub fn battin<D: DualNum<f64> + Copy>(mu: f64, r: &V3d<D>, d: &V3d<D>) -> V3d<D> {
    let rd = sub(r, d);
    let rho = norm(&rd);
    let dn = norm(d);
    let d3 = dn * dn * dn;
    let q = (dot(r, d) * 2.0 - dot(r, r)) * (dn * dn + dn * rho + rho * rho)
        / (d3 * rho * rho * rho * (dn + rho));
    let mut out = [D::zero(); 3];
    for (j, o) in out.iter_mut().enumerate() {
        *o = -(q * rd[j] + r[j] / d3) * mu;
    }
    out
}

impl GeoModel {
    /// 001's model at `epoch` for a sail of `area_to_mass_m2_kg` (0: no sail), the Sun and
    /// Moon of [`crate::force::ephemeris::Analytic`] tabulated over `[0, span_s]` s, Earth
    /// rotation angle at the epoch from [`crate::astro::frames::earth_rotation_angle_rad`].
    pub fn seed001(
        epoch: crate::astro::time::Epoch,
        area_to_mass_m2_kg: f64,
        terms: Terms,
        span_s: f64,
    ) -> GeoModel {
        use seed001 as c;
        let eph = crate::force::ephemeris::Analytic::new(epoch);
        GeoModel {
            mu_km3_s2: c::MU_EARTH_KM3_S2,
            r_eq_km: c::R_EARTH_KM,
            c20: c::C20,
            c22: c::C22,
            s22: c::S22,
            theta0_rad: crate::astro::frames::earth_rotation_angle_rad(epoch),
            omega_earth_rad_s: c::omega_earth_rad_s(),
            mu_sun_km3_s2: c::MU_SUN_KM3_S2,
            mu_moon_km3_s2: c::MU_MOON_KM3_S2,
            r_sun_km: c::R_SUN_KM,
            au_km: c::AU_KM,
            a_c_km_s2: c::a_c_km_s2(area_to_mass_m2_kg),
            terms,
            shadow_scale: 1.0,
            shadow_depth: 1.0,
            shadow_width: 0.0,
            sky: Sky::tabulate(&eph, 0.0, span_s, super::sky::DEFAULT_NODE_S),
        }
    }
}
