//! Independent check model: planar two-body motion in inertial Cartesian coordinates with
//! the same Sun-pointing thrust, integrated in time.
//!
//! Canonical units (`μ = 1`). The Sun is at angle `δ = Ω⊕ t` from the reference direction,
//! so the Sun→spacecraft unit vector is `−(cos δ, sin δ)` (seed 002, eqs 6–8, with the
//! spacecraft–Earth distance neglected against 1 au, as the paper does).
//! This model shares no equation with the Gauss ν-forms: comparing them tells which ν-form
//! is the faithful one.

/// Osculating elements `(a, e, ω, ν)` of a planar state `[x, y, vx, vy]`, `μ = 1`.
/// `ω` and `ν` in rad; `ν ∈ (−π, π]`.
pub fn elements(s: &[f64]) -> (f64, f64, f64, f64) {
    let (x, y, vx, vy) = (s[0], s[1], s[2], s[3]);
    let r = x.hypot(y);
    let v2 = vx * vx + vy * vy;
    let rv = x * vx + y * vy;
    let a = 1.0 / (2.0 / r - v2);
    // Eccentricity vector e = (v² − 1/r) r − (r·v) v.
    let ex = (v2 - 1.0 / r) * x - rv * vx;
    let ey = (v2 - 1.0 / r) * y - rv * vy;
    let e = ex.hypot(ey);
    let omega = ey.atan2(ex);
    let h = x * vy - y * vx;
    let nu = (h.signum() * (ex * y - ey * x)).atan2(ex * x + ey * y);
    (a, e, omega, nu)
}

/// Planar state `[x, y, vx, vy]` at perigee of an orbit with `a`, `e`, `ω = 0`, `μ = 1`.
pub fn perigee_state(a: f64, e: f64) -> [f64; 4] {
    let rp = a * (1.0 - e);
    [rp, 0.0, 0.0, ((1.0 + e) / rp).sqrt()]
}

/// `d[x, y, vx, vy]/dt` with Sun-pointing thrust of magnitude `amag`.
#[inline]
pub fn rates(t: f64, s: &[f64], amag: f64, omega_sun: f64) -> [f64; 4] {
    let (x, y) = (s[0], s[1]);
    let r2 = x * x + y * y;
    let r3 = r2 * r2.sqrt();
    let (sd, cd) = (omega_sun * t).sin_cos();
    [s[2], s[3], -x / r3 - amag * cd, -y / r3 - amag * sd]
}
