//! Planar Gauss planetary equations with the true anomaly `ν` as independent variable
//! (seed 002, eqs 1–5), driven by a Sun-pointing thrust (eqs 6–11).
//!
//! State `x = [a, e, ω, t]`, in any consistent units of length `L` and time `T`
//! (`μ` in L³/T², `Ω⊕` in rad/T, thrust magnitude `A` in L/T²). The smartdust solver
//! uses `L = a0`, `T = sqrt(a0³/μ)`, so that `μ = 1` and the design period is `2π`.
//!
//! The functions are generic over [`num_dual::DualNum`] so that tests can differentiate
//! them automatically; for `f64` they compile to plain arithmetic.

use num_dual::DualNum;

/// Which form of the ν-equations is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dynamics {
    /// Eqs (1)–(4) exactly as printed in seed 002: d/dt converted to d/dν with the
    /// Keplerian rate `h/r²` in (1)–(3), and (4) the first-order expansion of `dt/dν`.
    Paper,
    /// The exact planar ν-form: every rate multiplied by `dt/dν = 1/(h/r² − dω/dt)`.
    Exact,
}

impl Dynamics {
    pub fn name(self) -> &'static str {
        match self {
            Dynamics::Paper => "paper",
            Dynamics::Exact => "exact",
        }
    }
}

/// Radial and transverse components `(a_r, a_t)` of a thrust of magnitude `amag` directed
/// along the Sun→spacecraft line, eqs (10)–(11): with `θ = ν + ω − Ω⊕ t`,
/// `a_r = −A cos θ`, `a_t = A sin θ`.
#[inline]
pub fn sun_pointing_components<D: DualNum<f64> + Copy>(
    nu: f64,
    omega: D,
    t: D,
    amag: D,
    omega_sun: f64,
) -> (D, D) {
    let theta = omega - t * omega_sun + nu;
    (-(amag * theta.cos()), amag * theta.sin())
}

/// `d[a, e, ω, t]/dν` for the Sun-pointing thrust of magnitude `amag`, eqs (1)–(4)
/// (`Dynamics::Paper`) or the exact ν-form (`Dynamics::Exact`).
#[inline]
pub fn rates<D: DualNum<f64> + Copy>(
    dynamics: Dynamics,
    nu: f64,
    x: [D; 4],
    amag: D,
    mu: f64,
    omega_sun: f64,
) -> [D; 4] {
    let (ar, at) = sun_pointing_components(nu, x[2], x[3], amag, omega_sun);
    rates_rt(dynamics, nu, x, ar, at, mu)
}

/// `d[a, e, ω, t]/dν` for given radial/transverse acceleration components.
#[inline]
pub fn rates_rt<D: DualNum<f64> + Copy>(
    dynamics: Dynamics,
    nu: f64,
    x: [D; 4],
    ar: D,
    at: D,
    mu: f64,
) -> [D; 4] {
    let [a, e, _omega, _t] = x;
    let (s, c) = nu.sin_cos();
    let one_m_e2 = -(e * e) + 1.0;
    let p = a * one_m_e2; // eq (5)
    let r = p / (e * c + 1.0); // eq (5)
    let r2 = r * r;
    let h = (p * mu).sqrt();
    match dynamics {
        Dynamics::Paper => {
            // eq (1)
            let da = p * r2 * 2.0 / (one_m_e2 * one_m_e2 * mu) * (ar * e * s + at * p / r);
            // eq (2)
            let de = r2 / mu * (ar * s + at * ((r * c + e * r) / p + c));
            // eq (3)
            let dw = r2 / (e * mu) * (-(ar * c) + at * s * (r / p + 1.0));
            // eq (4)
            let dt = r2 / h * (-(r2 / (e * mu) * (ar * c - at * s * (r / p + 1.0))) + 1.0);
            [da, de, dw, dt]
        }
        Dynamics::Exact => {
            // Gauss equations in time (planar), then dt/dν = 1/(h/r² − dω/dt).
            let adot = a * a * 2.0 / h * (ar * e * s + at * p / r);
            let edot = (ar * p * s + at * ((p + r) * c + r * e)) / h;
            let wdot = (-(ar * p * c) + at * (p + r) * s) / (h * e);
            let dtdnu = (h / r2 - wdot).recip();
            [adot * dtdnu, edot * dtdnu, wdot * dtdnu, dtdnu]
        }
    }
}
