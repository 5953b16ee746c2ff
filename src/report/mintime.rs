//! `smartdust solve --json` on a `min_time_deorbit` case (spec "Interfaces"): `t_f_days`,
//! `revolutions`, `eclipse_count`, `eclipse_hours`, `final_elements`, `constraint_margins`
//! (≥ 0 when met, against the case's targets, not the homotopy's), the terminal residuals
//! of the sharp problem's necessary conditions, the multipliers and initial costates (to
//! restart from), the homotopy path and the work.

use serde::Serialize;

use super::fly::Elements;
use super::solve::SolveStatsReport;
use crate::mintime::cold::{DeorbitCase, DeorbitSolution, PathStep};
use crate::mintime::deorbit::{ActiveSet, Targets, Unknowns};
use crate::mintime::summary::{eclipses, margins, Margins, RESIDUAL_NAMES};
use crate::model::meoe::{to_keplerian, Meoe};
use crate::shoot::Status;

/// `smartdust solve --json` for a `min_time_deorbit` case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeorbitReport {
    pub status: &'static str,
    pub command: &'static str,
    pub case: String,
    pub problem: &'static str,
    pub method: &'static str,
    pub shadow_treatment: &'static str,
    pub steering: &'static str,
    pub terms: [(&'static str, bool); 4],
    pub area_to_mass_m2_kg: f64,
    /// `A/m` the returned extremal was solved at (the case's when converged).
    pub solved_area_to_mass_m2_kg: f64,
    pub rtol: f64,
    pub tol_residual: f64,
    pub t_f_days: f64,
    pub revolutions: f64,
    pub eclipse_count: usize,
    pub eclipse_hours: f64,
    pub final_elements: Elements,
    pub final_meoe: [f64; 6],
    pub constraint_margins: Margins,
    /// Targets of the case.
    pub targets: Targets,
    /// Targets the returned extremal satisfies (the case's when converged).
    pub solved_targets: Targets,
    pub active: ActiveSet,
    pub residual: Vec<(&'static str, f64)>,
    pub residual_norm: f64,
    /// Largest relative residual of the Hamiltonian's continuity at a shadow crossing.
    pub max_jump_h_residual: f64,
    pub unknowns: Unknowns,
    pub stop_reason: Option<String>,
    pub path: Vec<PathStep>,
    pub stats: SolveStatsReport,
}

impl DeorbitReport {
    pub fn new(name: &str, case: &DeorbitCase, s: &DeorbitSolution) -> Self {
        let l0 = case.l0_rad;
        let (count, hours) = eclipses(&s.flown.crossings, s.flown.lit0, s.flown.y_f[5]);
        let y = &s.flown.y_f;
        let kep = to_keplerian(&Meoe {
            p_km: y[0],
            f: y[1],
            g: y[2],
            h: y[3],
            k: y[4],
            l_rad: s.flown.l_f,
        });
        let t = s.terms;
        DeorbitReport {
            status: match s.status {
                Status::Converged => "converged",
                Status::NotConverged(_) => "not_converged",
            },
            command: "solve",
            case: name.to_string(),
            problem: "min_time_deorbit",
            method: "indirect: Pontryagin extremals by shooting (Gauss-Newton, forward-difference Jacobian), cold-start homotopy in the perigee raise, A/m, e_max and kappa with branch jumps at folds",
            shadow_treatment: "sharp conical shadow (penumbra as umbra); costate jumps with Bryson-Ho conditions at the located boundaries",
            steering: case.steering.name(),
            terms: [
                ("degree2", t.degree2),
                ("sun", t.sun),
                ("moon", t.moon),
                ("shadow", t.shadow),
            ],
            area_to_mass_m2_kg: case.area_to_mass_m2_kg,
            solved_area_to_mass_m2_kg: s.area_to_mass_m2_kg,
            rtol: case.rtol,
            tol_residual: case.tol,
            t_f_days: s.t_f_days(),
            revolutions: s.revolutions(l0),
            eclipse_count: count,
            eclipse_hours: hours,
            final_elements: Elements::from(&kep),
            final_meoe: *y,
            constraint_margins: margins(y, &case.targets),
            targets: case.targets,
            solved_targets: s.targets,
            active: s.active,
            residual: RESIDUAL_NAMES
                .iter()
                .zip(s.residual.iter())
                .map(|(n, v)| (*n, *v))
                .collect(),
            residual_norm: s.residual_norm,
            max_jump_h_residual: s
                .flown
                .crossings
                .iter()
                .map(|c| c.h_residual)
                .fold(0.0, f64::max),
            unknowns: s.unknowns,
            stop_reason: s.stop_reason.clone(),
            path: s.path.clone(),
            stats: SolveStatsReport::from(&s.stats),
        }
    }

    pub fn converged(&self) -> bool {
        self.status == "converged"
    }
}
