//! What a minimum-time deorbit extremal amounts to: its terminal constraint margins
//! against the case's targets, its eclipses, and its control history (epoch, `L`, sail
//! normal in EME2000 and RTN, shadow flag), flown again from the returned costates.

use hifitime::Unit;
use serde::Serialize;

use super::cold::{DeorbitCase, DeorbitSolution};
use super::deorbit::{flight_options, rp_and_grad, Targets};
use super::flight::{fly, Crossing, FlightError};
use super::meoe::{from_rtn, position_and_rtn};
use crate::astro::time::format_iso_utc;
use crate::model::meoe::{to_keplerian, Meoe};

/// Names of the nine scaled shooting residuals ([`super::deorbit`]).
pub const RESIDUAL_NAMES: [&str; 9] = [
    "psi_e_or_nu_e",
    "psi_rp_or_nu_rp",
    "lambda_p",
    "lambda_f",
    "lambda_g",
    "lambda_h",
    "lambda_k",
    "lambda_t_plus_1_over_T",
    "hamiltonian",
];

/// Terminal margins, each ≥ 0 when its constraint holds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Margins {
    /// `r_p,f − r_p,min`, km, of the case's raise bound: `r_p = p/(1 + κe)`, the perigee
    /// for `raise_bound = "perigee"` (κ = 1), `p_f` for `"semi_latus_rectum"` (κ = 0).
    pub rp_km: f64,
    /// `e_max − e_f`.
    pub e: f64,
}

/// Margins of the final MEOE `y` against the case's targets.
pub fn margins(y: &[f64; 6], targets: &Targets) -> Margins {
    let (e, rp, _) = rp_and_grad(y, targets.kappa);
    Margins {
        rp_km: rp - targets.rp_min_km,
        e: targets.e_max - e,
    }
}

/// Eclipse count and hours of a flight from its shadow crossings.
pub fn eclipses(crossings: &[Crossing], lit0: bool, t_f_s: f64) -> (usize, f64) {
    let mut count = usize::from(!lit0);
    let mut entered = if lit0 { None } else { Some(0.0) };
    let mut seconds = 0.0;
    for c in crossings {
        if c.entry {
            count += 1;
            entered = Some(c.t_s);
        } else if let Some(t) = entered.take() {
            seconds += c.t_s - t;
        }
    }
    if let Some(t) = entered {
        seconds += t_f_s - t;
    }
    (count, seconds / 3600.0)
}

/// One row of the control history.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryRow {
    pub epoch: String,
    pub t_days: f64,
    pub l_rad: f64,
    pub p_km: f64,
    pub e: f64,
    pub rp_km: f64,
    pub in_shadow: bool,
    /// Sail normal in RTN (`[0, 0, 0]` in the shadow: no thrust).
    pub n_rtn: [f64; 3],
    pub n_eme2000: [f64; 3],
    /// Osculating inclination, right ascension of the node and argument of perigee in
    /// EME2000, deg (`model::meoe::to_keplerian`'s conventions where they are undefined).
    pub i_deg: f64,
    pub raan_deg: f64,
    pub argp_deg: f64,
}

/// The extremal of `s` flown again with samples every `step_rad` of `L` (and at `L_f`).
///
/// # Errors
/// [`FlightError`] when the re-flight fails.
pub fn history(
    case: &DeorbitCase,
    s: &DeorbitSolution,
    step_rad: f64,
) -> Result<Vec<HistoryRow>, FlightError> {
    let ocp = s.ocp(case);
    let (l0, l_f) = (case.l0_rad, s.unknowns.l_f);
    let fl = fly(
        &ocp,
        l0,
        &case.y0(),
        &s.unknowns.lam0,
        l_f,
        &flight_options(case.rtol),
    )?;
    let n = ((l_f - l0) / step_rad.max(1e-4)).ceil().max(1.0) as usize;
    let mut rows = Vec::with_capacity(n + 1);
    let mut z = vec![0.0; 12];
    for j in 0..=n {
        let l = if j == n {
            l_f
        } else {
            l0 + j as f64 * step_rad
        };
        fl.trajectory.eval(l, &mut z)?;
        let y: [f64; 6] = std::array::from_fn(|i| z[i]);
        let lam: [f64; 6] = std::array::from_fn(|i| z[6 + i]);
        let lit = !case.terms.shadow || ocp.model.shadow_function(&y, l) >= 0.0;
        let n_rtn = ocp.control(l, &y, &lam, lit)?.unwrap_or([0.0; 3]);
        let (_, basis) = position_and_rtn(&y, l);
        let (e, rp, _) = rp_and_grad(&y, 1.0);
        let kep = to_keplerian(&Meoe {
            p_km: y[0],
            f: y[1],
            g: y[2],
            h: y[3],
            k: y[4],
            l_rad: l,
        });
        rows.push(HistoryRow {
            epoch: format_iso_utc(case.epoch + Unit::Second * y[5]),
            t_days: y[5] / 86_400.0,
            l_rad: l,
            p_km: y[0],
            e,
            rp_km: rp,
            in_shadow: !lit,
            n_rtn,
            n_eme2000: from_rtn(&basis, &n_rtn),
            i_deg: kep.i_rad.to_degrees(),
            raan_deg: kep.raan_rad.to_degrees(),
            argp_deg: kep.argp_rad.to_degrees(),
        });
    }
    Ok(rows)
}
