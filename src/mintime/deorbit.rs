//! The minimum-time deorbit of seed 001 (eq 43) as a shooting problem: from GEO to
//! `e_f ≤ e_max` (the true disk `f² + g² ≤ e_max²`, not 001's box of eq 49) and
//! `r_p,f = p_f/(1 + e_f) ≥ r_p,min` (eq 43e), final true longitude free.
//!
//! **Necessary conditions at `L_f`** (maximum principle, cost `φ = t_f/T`, `T` = 1 day;
//! constraints `ψ_e = (f² + g²)/e_max² − 1 ≤ 0`, `ψ_r = (r_p,min − r_p)/R ≤ 0`,
//! `R` = 250 km): `λ = −∂φ/∂y − ν_e ∂ψ_e/∂y − ν_r ∂ψ_r/∂y` (so `λ_h = λ_k = 0`,
//! `λ_t = −1/T`), `H(L_f) = 0` (free `L_f`; nothing at the end depends on `L`), and
//! for each constraint either active (`ψ = 0`, `ν ≥ 0`) or inactive (`ν = 0`, `ψ < 0`):
//! which one is the [`ActiveSet`], and [`DeorbitSolution::margins`] and the multipliers'
//! signs check it.
//!
//! Unknowns (scaled): `λ(L₀)·σ` with `σ = [R, e_*, e_*, i_*, i_*, T]` (km, 0.003,
//! 0.003, 1e-3, 1e-3, 1 day), the revolutions `(L_f − L₀)/2π`, `ν_e`, `ν_r`. Residuals:
//! the nine conditions above, costate rows multiplied by `σ` and `H` by `2π`.

use nalgebra::DVector;

use super::flight::{fly_to_entry, options, Crossing, FlightError, Flown};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::ode::Options;
use crate::shoot::{ShootError, ShootingProblem, Shot, SolveStats};

/// Cost scale `T`: the cost is `t_f` in days.
pub const COST_SCALE_S: f64 = 86_400.0;
/// Scale `R` of the perigee constraint, km.
pub const RP_SCALE_KM: f64 = 250.0;
/// Costate scales `σ` (the state change each costate is measured against).
pub const SIGMA: [f64; 6] = [RP_SCALE_KM, 3e-3, 3e-3, 1e-3, 1e-3, COST_SCALE_S];

/// Which terminal inequality constraints are treated as active, and where the final
/// point lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ActiveSet {
    pub e: bool,
    pub rp: bool,
    /// `Some(k)`: the transfer ends on its `k`-th shadow entry `S(y_f, L_f) = 0`, with a
    /// multiplier `μ` ([`DeorbitFlown::entry_mu`]), the row `H(L_f) = 0` replaced by
    /// `L_f = L_entry`; `None`: free `L_f`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub entry: Option<u32>,
}

impl ActiveSet {
    /// Both constraints active, free `L_f`.
    pub const BOTH: Self = Self {
        e: true,
        rp: true,
        entry: None,
    };
}

/// How far past the unknown `L_f` a flight that ends at a shadow entry looks for it, rad
/// (a revolution: the entry is fixed by its number, the reach only bounds the search).
pub const ENTRY_REACH_RAD: f64 = std::f64::consts::TAU;

/// Terminal targets of the deorbit (001 eq 43d–e).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Targets {
    pub e_max: f64,
    pub rp_min_km: f64,
    /// Homotopy weight `κ` of `e` in `r_p = p/(1 + κ e)`: 1 is 001's perigee (eq 43e),
    /// 0 the semi-latus rectum (eq 48), smooth where `r_p` is not (at `e = 0`).
    pub kappa: f64,
}

/// The shooting problem of one deorbit solve.
#[derive(Debug, Clone)]
pub struct DeorbitShooting<'a> {
    pub ocp: &'a GeoOcp,
    pub l0: f64,
    pub y0: [f64; 6],
    pub targets: Targets,
    pub active: ActiveSet,
    pub ode: Options,
}

/// What one flight of the problem leaves.
#[derive(Debug, Clone)]
pub struct DeorbitFlown {
    /// Where the flight ended: the unknown `L_f`, or the shadow entry it stopped at.
    pub l_f: f64,
    pub y_f: [f64; 6],
    pub lam_f: [f64; 6],
    /// `H(L_f)` on the side the flight ends (lit when it stopped at an entry).
    pub h_f: f64,
    /// With [`ActiveSet::entry`]: the multiplier `μ` of the final point's shadow
    /// boundary `S(y_f, L_f) = 0` (`λ_f` above is then `λ(L_f⁻) + μ ∂S/∂y`).
    pub entry_mu: Option<f64>,
    pub crossings: Vec<Crossing>,
    pub lit0: bool,
}

impl DeorbitFlown {
    /// Whether the flight ends lit (it starts lit and crossed an even number of
    /// boundaries, or in shadow and an odd number).
    pub fn ends_lit(&self) -> bool {
        self.lit0 ^ (self.crossings.len() % 2 == 1)
    }

    /// Shadow entries the flight crossed (not counting one it stopped at).
    pub fn entries(&self) -> u32 {
        self.crossings.iter().filter(|c| c.entry).count() as u32
    }

    /// For a flight that ended at a shadow entry: whether its multiplier has the sign
    /// of a binding `S ≥ 0` (end lit or on the boundary), `μ ≤ 0` to `tol`: the lit
    /// transfer would go on into the shadow if it could. `None` for a free final point.
    pub fn corner_holds(&self, tol: f64) -> Option<bool> {
        self.entry_mu.map(|mu| mu <= tol)
    }

    /// When the flight ends inside an eclipse: final longitudes just past that eclipse's
    /// exit (its length taken from the eclipse before it, stretched by 1.1 and 1.5), the
    /// guesses for the branch that ends lit beyond it, then just before its entry (0.05
    /// and 0.2 of that length), for the branch that ends lit before it. A walk whose final
    /// point slides to the exit from inside (the shadow-depth walk,
    /// [`super::averaged_solve`]) stalls there: `H(L_f) = 0` changes form across the
    /// boundary; one whose final point sits deeper in an eclipse as the shadow darkens
    /// (2018 winter, eq 43e) stalls with a singular Jacobian, the sail having almost no
    /// say over the final point. Empty when the flight ends lit or has no earlier eclipse
    /// to measure.
    pub fn beside_final_eclipse(&self) -> Vec<f64> {
        let n = self.crossings.len();
        if self.ends_lit() || n < 3 || !self.crossings[n - 1].entry {
            return Vec::new();
        }
        let (entry, exit) = (&self.crossings[n - 3], &self.crossings[n - 2]);
        if !entry.entry || exit.entry {
            return Vec::new();
        }
        let length = exit.l_rad - entry.l_rad;
        let last_entry = self.crossings[n - 1].l_rad;
        let past = [1.1, 1.5].map(|k| last_entry + k * length);
        let before = [0.05, 0.2].map(|k| last_entry - k * length);
        past.into_iter()
            .filter(|l| *l > self.l_f)
            .chain(before.into_iter().filter(|l| *l > exit.l_rad))
            .collect()
    }
}

/// Unscaled unknowns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Unknowns {
    pub lam0: [f64; 6],
    pub l_f: f64,
    pub nu_e: f64,
    pub nu_rp: f64,
}

/// `e = √(f² + g²)`, `r_p = p/(1 + κe)` and its gradient in `(p, f, g)`.
pub fn rp_and_grad(y: &[f64; 6], kappa: f64) -> (f64, f64, [f64; 3]) {
    let e = y[1].hypot(y[2]);
    let rp = y[0] / (1.0 + kappa * e);
    let de = if e > 0.0 {
        [y[1] / e, y[2] / e]
    } else {
        [0.0, 0.0]
    };
    let drp_de = -kappa * y[0] / (1.0 + kappa * e).powi(2);
    (
        e,
        rp,
        [1.0 / (1.0 + kappa * e), drp_de * de[0], drp_de * de[1]],
    )
}

impl DeorbitShooting<'_> {
    pub fn scale_unknowns(&self, x: &Unknowns) -> DVector<f64> {
        let mut u: Vec<f64> = (0..6).map(|j| x.lam0[j] * SIGMA[j]).collect();
        u.push((x.l_f - self.l0) / std::f64::consts::TAU);
        u.push(x.nu_e);
        u.push(x.nu_rp);
        DVector::from_vec(u)
    }

    pub fn unscale(&self, u: &DVector<f64>) -> Unknowns {
        Unknowns {
            lam0: std::array::from_fn(|j| u[j] / SIGMA[j]),
            l_f: self.l0 + u[6] * std::f64::consts::TAU,
            nu_e: u[7],
            nu_rp: u[8],
        }
    }

    /// Flies the unknowns `x`.
    ///
    /// # Errors
    /// [`FlightError`].
    pub fn fly_unknowns(&self, x: &Unknowns) -> Result<(Flown, DeorbitFlown), FlightError> {
        let entry = self.active.entry;
        let l_max = x.l_f + entry.map_or(0.0, |_| ENTRY_REACH_RAD);
        let fl = fly_to_entry(
            self.ocp, self.l0, &self.y0, &x.lam0, l_max, entry, &self.ode,
        )?;
        if let Some(entry) = entry.filter(|_| !fl.stopped_at_entry) {
            return Err(FlightError::NoEntry { entry, l_max });
        }
        let l_end = fl.trajectory.t_final;
        let z = &fl.trajectory.y_final;
        let y_f: [f64; 6] = std::array::from_fn(|j| z[j]);
        let mut lam_f: [f64; 6] = std::array::from_fn(|j| z[6 + j]);
        let h_f = self.ocp.eval(l_end, &y_f, &lam_f, fl.lit_final)?.h;
        // Ending on the boundary S = 0: λ(L_f⁻) = −∂G/∂y − μ ∂S/∂y and H(L_f⁻) = μ ∂S/∂L
        // (the explicit partial), so μ from the second and λ_f shifted by it.
        let entry_mu = fl.stopped_at_entry.then(|| {
            let (_, gs) = self.ocp.shadow_with_gradient(l_end, &y_f);
            let mu = h_f / gs[6];
            lam_f = std::array::from_fn(|j| lam_f[j] + mu * gs[j]);
            mu
        });
        let d = DeorbitFlown {
            l_f: l_end,
            y_f,
            lam_f,
            h_f,
            entry_mu,
            crossings: fl.crossings.clone(),
            lit0: fl.lit0,
        };
        Ok((fl, d))
    }

    /// The nine scaled residuals of the module docs.
    pub fn residual(&self, x: &Unknowns, d: &DeorbitFlown) -> DVector<f64> {
        let y = &d.y_f;
        let (_, rp, drp) = rp_and_grad(y, self.targets.kappa);
        let em2 = self.targets.e_max * self.targets.e_max;
        let psi_e = (y[1] * y[1] + y[2] * y[2]) / em2 - 1.0;
        let dpsi_e = [0.0, 2.0 * y[1] / em2, 2.0 * y[2] / em2];
        let psi_r = (self.targets.rp_min_km - rp) / RP_SCALE_KM;
        let mut r = Vec::with_capacity(9);
        r.push(if self.active.e { psi_e } else { x.nu_e });
        r.push(if self.active.rp { psi_r } else { x.nu_rp });
        for j in 0..3 {
            let g = x.nu_e * dpsi_e[j] - x.nu_rp * drp[j] / RP_SCALE_KM;
            r.push((d.lam_f[j] + g) * SIGMA[j]);
        }
        r.push(d.lam_f[3] * SIGMA[3]);
        r.push(d.lam_f[4] * SIGMA[4]);
        r.push((d.lam_f[5] + 1.0 / COST_SCALE_S) * SIGMA[5]);
        r.push(match self.active.entry {
            None => d.h_f * std::f64::consts::TAU,
            Some(_) => x.l_f - d.l_f,
        });
        DVector::from_vec(r)
    }
}

pub(crate) fn flight_error(e: FlightError) -> Error {
    match e {
        FlightError::Ode(o) => Error::Ode(o),
        FlightError::Steering(_) => ShootError::Unphysical {
            what: "sail primer (zero or no in-plane sunlight)",
            value: 0.0,
        }
        .into(),
        FlightError::OutsideSky { t_s, .. } => ShootError::Unphysical {
            what: "flight time beyond the tabulated ephemeris, s",
            value: t_s,
        }
        .into(),
        FlightError::NoEntry { l_max, .. } => ShootError::Unphysical {
            what: "true longitude searched for the final shadow entry without meeting it, rad",
            value: l_max,
        }
        .into(),
    }
}

impl ShootingProblem for DeorbitShooting<'_> {
    type Flown = DeorbitFlown;
    fn n_unknowns(&self) -> usize {
        9
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<DeorbitFlown>, Error> {
        let x = self.unscale(u);
        if x.l_f.is_nan() || x.l_f <= self.l0 || x.lam0.iter().any(|v| !v.is_finite()) {
            return Err(ShootError::Unphysical {
                what: "final true longitude minus initial, rad",
                value: x.l_f - self.l0,
            }
            .into());
        }
        let (fl, d) = self.fly_unknowns(&x).map_err(flight_error)?;
        stats.add(fl.stats);
        Ok(Shot {
            residual: self.residual(&x, &d),
            structure: d.crossings.len(),
            flown: d,
        })
    }
    fn fd_steps(&self, u: &DVector<f64>, rel: f64) -> Vec<f64> {
        u.iter().map(|x| rel * x.abs().max(1.0)).collect()
    }
}

/// Default flight options of a deorbit solve at relative tolerance `rtol`.
pub fn flight_options(rtol: f64) -> Options {
    options(rtol, &SIGMA.map(|s| 1.0 / s))
}
