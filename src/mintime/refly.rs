//! The independent check of a minimum-time extremal (issue 11 item 6): its control
//! history — the sail normal against time, in EME2000 — re-flown with the Earth-orbit
//! engine's Cartesian state form ([`crate::engine`]: its own force terms, ephemeris table,
//! shadow model and event location, [`crate::fly::build`] from the same case), from the
//! same initial state and epoch to the extremal's `t_f`, and the terminal state compared
//! with the MEOE solution's.
//!
//! **The history.** The extremal is flown again in the true longitude
//! ([`super::flight::fly`]); on each lit arc between the shadow crossings the normal
//! `n̂(t)` (EME2000, from the RTN normal that maximises `H` and the MEOE frame) is sampled
//! every `node_step_rad` of `L` (the arc's ends taken [`ARC_END_INSET_RAD`] inside, on the
//! lit side of the costate jump) and interpolated in time by cubic Hermite pieces with
//! three-point slopes, then normalised. The normal jumps at the shadow boundaries, so each
//! lit arc is interpolated on its own; where the engine's shadow disagrees with the
//! extremal's by a sliver (boundary times differ by the two integrations' errors), the
//! nearest arc end's normal is held. In the shadow the engine's own model switches the
//! sail off.
//!
//! Nothing of the MEOE solution enters the re-flight but `n̂(t)`, `t_f` and the initial
//! state: a wrong frame or time scale of the history shows as a terminal difference far
//! above the tolerance (`tests/mintime/refly.rs`).

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::flight::{fly, FlightError, Flown};
use super::meoe::{from_rtn, position_and_rtn};
use super::ocp::GeoOcp;
use crate::engine::run::{run, RunSettings, TerminalReason};
use crate::engine::system::{EngineSystem, StateForm, Terminal};
use crate::error::{CaseError, Error};
use crate::fly::case::SailModel;
use crate::fly::FlyCase;
use crate::force::attitude::{Attitude, AttitudeLaw};
use crate::force::Environment;
use crate::model::meoe::{self, Meoe};
use crate::model::vec3::{norm, sub, V3};
use crate::ode::{AnyStepper, Options};

/// Default `L` spacing of the history's nodes, rad (≈ 0.11°).
pub const NODE_STEP_RAD: f64 = 0.002;
/// How far inside a lit arc its end nodes are taken, rad of `L` (the dense output at a
/// crossing holds the costates after the jump).
pub const ARC_END_INSET_RAD: f64 = 1e-9;
/// Tolerances the re-flight must meet on a converged extremal (issue 11 item 6).
pub const TOL_P_KM: f64 = 1.0;
pub const TOL_E: f64 = 1e-5;
/// Relative and absolute (km, km/s) tolerances of the Cartesian re-flight.
pub const REFLY_RTOL: f64 = 1e-12;
pub const REFLY_ATOL: f64 = 1e-10;

/// The normal on one lit arc: nodes in time with Hermite slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct LitArc {
    /// Seconds after the epoch, increasing.
    pub t_s: Vec<f64>,
    /// Unit normal, EME2000.
    pub n: Vec<V3>,
    /// `dn/dt` at each node (three-point estimate).
    pub dn: Vec<V3>,
}

/// The sail normal against time of an extremal, piecewise over its lit arcs.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlHistory {
    pub arcs: Vec<LitArc>,
    pub node_step_rad: f64,
}

fn slopes(t: &[f64], n: &[V3]) -> Vec<V3> {
    let m = t.len();
    if m < 2 {
        return vec![[0.0; 3]; m];
    }
    let s: Vec<V3> = (0..m - 1)
        .map(|j| {
            let h = t[j + 1] - t[j];
            std::array::from_fn(|k| (n[j + 1][k] - n[j][k]) / h)
        })
        .collect();
    if m == 2 {
        return vec![s[0], s[0]];
    }
    let h = |j: usize| t[j + 1] - t[j];
    let mut d = Vec::with_capacity(m);
    d.push(std::array::from_fn(|k| {
        ((2.0 * h(0) + h(1)) * s[0][k] - h(0) * s[1][k]) / (h(0) + h(1))
    }));
    for j in 1..m - 1 {
        d.push(std::array::from_fn(|k| {
            (h(j) * s[j - 1][k] + h(j - 1) * s[j][k]) / (h(j - 1) + h(j))
        }));
    }
    let (a, b) = (h(m - 3), h(m - 2));
    d.push(std::array::from_fn(|k| {
        ((2.0 * b + a) * s[m - 2][k] - b * s[m - 3][k]) / (a + b)
    }));
    d
}

fn unit(v: &V3) -> V3 {
    let r = norm(v);
    [v[0] / r, v[1] / r, v[2] / r]
}

impl LitArc {
    fn at(&self, t: f64) -> V3 {
        let m = self.t_s.len();
        if m == 1 || t <= self.t_s[0] {
            return self.n[0];
        }
        if t >= self.t_s[m - 1] {
            return self.n[m - 1];
        }
        let j = self.t_s.partition_point(|&x| x <= t).clamp(1, m - 1) - 1;
        let (t0, t1) = (self.t_s[j], self.t_s[j + 1]);
        let h = t1 - t0;
        let s = (t - t0) / h;
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let v: V3 = std::array::from_fn(|k| {
            h00 * self.n[j][k]
                + h10 * h * self.dn[j][k]
                + h01 * self.n[j + 1][k]
                + h11 * h * self.dn[j + 1][k]
        });
        unit(&v)
    }
}

impl ControlHistory {
    /// The history of the extremal `(y₀, λ₀)` flown from `l0` to `l_f` (the flight is
    /// returned too).
    ///
    /// # Errors
    /// [`FlightError`] when the flight or a sail-law evaluation fails.
    pub fn of_extremal(
        ocp: &GeoOcp,
        l0: f64,
        y0: &[f64; 6],
        lam0: &[f64; 6],
        l_f: f64,
        opts: &Options,
        node_step_rad: f64,
    ) -> Result<(ControlHistory, Flown), FlightError> {
        let fl = fly(ocp, l0, y0, lam0, l_f, opts)?;
        let mut bounds = vec![l0];
        bounds.extend(fl.crossings.iter().map(|c| c.l_rad));
        bounds.push(l_f);
        let step = node_step_rad.max(1e-5);
        let mut arcs = Vec::new();
        let mut z = vec![0.0; 12];
        for (j, w) in bounds.windows(2).enumerate() {
            // Lit on even arcs when lit at the start, on odd ones otherwise.
            let lit = (j % 2 == 0) == fl.lit0;
            let (la, lb) = (w[0], w[1]);
            if !lit || lb <= la {
                continue;
            }
            let inset = ARC_END_INSET_RAD.min(0.25 * (lb - la));
            let (a, b) = (la + inset, lb - inset);
            let m = ((b - a) / step).ceil().max(1.0) as usize;
            let mut t_s = Vec::with_capacity(m + 1);
            let mut n = Vec::with_capacity(m + 1);
            for i in 0..=m {
                let l = if i == m {
                    b
                } else {
                    a + (b - a) * i as f64 / m as f64
                };
                fl.trajectory.eval(l, &mut z)?;
                let y: [f64; 6] = std::array::from_fn(|k| z[k]);
                let lam: [f64; 6] = std::array::from_fn(|k| z[6 + k]);
                let Some(n_rtn) = ocp.control(l, &y, &lam, true)? else {
                    continue;
                };
                let (_, basis) = position_and_rtn(&y, l);
                t_s.push(y[5]);
                n.push(unit(&from_rtn(&basis, &n_rtn)));
            }
            if !t_s.is_empty() {
                let dn = slopes(&t_s, &n);
                arcs.push(LitArc { t_s, n, dn });
            }
        }
        Ok((
            ControlHistory {
                arcs,
                node_step_rad: step,
            },
            fl,
        ))
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.arcs.iter().map(|a| a.t_s.len()).sum()
    }

    /// The normal at `t_s` (EME2000): interpolated on the lit arc holding `t_s`, else the
    /// nearest arc end's. `None` without a lit arc.
    pub fn normal(&self, t_s: f64) -> Option<V3> {
        let first = self.arcs.first()?;
        let i = self.arcs.partition_point(|a| a.t_s[0] <= t_s);
        if i == 0 {
            return Some(first.n[0]);
        }
        let arc = &self.arcs[i - 1];
        let end = *arc.t_s.last().unwrap_or(&arc.t_s[0]);
        if t_s <= end {
            return Some(arc.at(t_s));
        }
        match self.arcs.get(i) {
            Some(next) if next.t_s[0] - t_s < t_s - end => Some(next.n[0]),
            _ => Some(*arc.n.last().unwrap_or(&arc.n[0])),
        }
    }
}

/// The history as the engine's attitude law.
#[derive(Debug)]
pub struct HistoryLaw {
    pub history: Arc<ControlHistory>,
}

impl AttitudeLaw for HistoryLaw {
    fn name(&self) -> &'static str {
        "control_history"
    }
    fn normal(&self, env: &Environment, s_hat: &V3, _r: &V3, _v: &V3) -> V3 {
        // No lit arc: the sail is never on in the extremal; face the Sun (the engine's
        // shadow or a zero sail makes it irrelevant).
        self.history.normal(env.t_s).unwrap_or(*s_hat)
    }
}

/// What the extremal to re-fly is.
#[derive(Debug, Clone, Copy)]
pub struct Extremal<'a> {
    pub ocp: &'a GeoOcp,
    pub area_to_mass_m2_kg: f64,
    pub l0: f64,
    pub y0: [f64; 6],
    pub lam0: [f64; 6],
    pub l_f: f64,
    /// MEOE flight options (the solve's).
    pub flight: &'a Options,
}

/// The re-flight's terminal state and its differences to the MEOE solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refly {
    pub method: &'static str,
    pub state_form: &'static str,
    pub integrator: &'static str,
    pub rtol: f64,
    pub atol_km: f64,
    pub node_step_rad: f64,
    pub nodes: usize,
    pub lit_arcs: usize,
    pub t_f_days: f64,
    /// Final MEOE of the re-flight `[p km, f, g, h, k, L rad]` at `t_f`.
    pub final_meoe: [f64; 6],
    /// Final MEOE of the solution `[p, f, g, h, k, L]`.
    pub solution_meoe: [f64; 6],
    /// Re-flight minus solution.
    pub dp_km: f64,
    pub de: f64,
    pub drp_km: f64,
    pub di_deg: f64,
    pub dl_rad: f64,
    /// Distance between the two final positions, km.
    pub dposition_km: f64,
    /// `|dp| ≤ 1 km` and `|de| ≤ 1e-5`.
    pub within_tolerance: bool,
    pub tolerance_p_km: f64,
    pub tolerance_e: f64,
    /// The engine's own eclipses.
    pub eclipse_count: usize,
    pub eclipse_hours: f64,
    pub steps: usize,
    pub rhs_evals: usize,
    pub wall_ms: f64,
}

fn e_of(m: &[f64; 6]) -> f64 {
    m[1].hypot(m[2])
}

fn i_deg(m: &[f64; 6]) -> f64 {
    (2.0 * m[3].hypot(m[4]).atan()).to_degrees()
}

/// The fly case `fc` (the solve's) set up for the re-flight of `x`: its sail at the
/// extremal's `A/m`, Cartesian form, no terminal events.
fn engine_case(fc: &FlyCase, am: f64) -> Result<FlyCase, CaseError> {
    let mut c = fc.clone();
    match c.sail {
        SailModel::IdealFlat { .. } => {
            c.sail = SailModel::IdealFlat {
                a_c_mm_s2: c.constants.a_c_mm_s2_of_area_to_mass(am),
            };
            c.area_to_mass_m2_kg = Some(am);
        }
        _ => {
            return Err(CaseError::invalid(
                "sail.model",
                "the re-flight needs model = \"ideal_flat\"",
            ))
        }
    }
    c.run.state_form = StateForm::Cartesian;
    c.run.terminal = Terminal::default();
    c.run.rtol = REFLY_RTOL;
    c.run.atol = REFLY_ATOL;
    Ok(c)
}

/// Re-flies the control history of `x` with the engine built from `fc` and compares the
/// terminal states.
///
/// # Errors
/// [`Error`] when the MEOE flight, the engine's build or its integration fails.
pub fn refly(fc: &FlyCase, x: &Extremal) -> Result<Refly, Error> {
    refly_with(fc, x, |_| {})
}

/// [`refly`] with the history changed by `edit` before it is flown (for sensitivity
/// studies: a history shifted in time or turned into another frame must fail the check).
///
/// # Errors
/// As [`refly`].
pub fn refly_with(
    fc: &FlyCase,
    x: &Extremal,
    edit: impl FnOnce(&mut ControlHistory),
) -> Result<Refly, Error> {
    let started = Instant::now();
    let (mut history, fl) =
        ControlHistory::of_extremal(x.ocp, x.l0, &x.y0, &x.lam0, x.l_f, x.flight, NODE_STEP_RAD)
            .map_err(super::deorbit::flight_error)?;
    edit(&mut history);
    let zf = &fl.trajectory.y_final;
    let solution: [f64; 6] = [zf[0], zf[1], zf[2], zf[3], zf[4], x.l_f];
    let t_f = zf[5];
    let days = t_f / 86_400.0;
    let mut case = engine_case(fc, x.area_to_mass_m2_kg)?;
    if !x.ocp.model.terms.shadow {
        // An extremal of the problem without the shadow (an eclipse case stopped before
        // its shadow walk) is flown without it.
        case.shadow = crate::force::shadow::ShadowModel::None;
    }
    let setup = crate::fly::build::build(&case, days)?;
    let old = setup.system;
    let history = Arc::new(history);
    let mut sys = EngineSystem::new(
        StateForm::Cartesian,
        old.mu_km3_s2,
        old.r_earth_km,
        old.terms,
        old.ephemeris,
        Attitude::Law(Arc::new(HistoryLaw {
            history: history.clone(),
        })),
        old.parallel_rays,
        old.shadow,
        old.radii,
        Terminal::default(),
        t_f,
    );
    let mu = sys.mu_km3_s2;
    let (r0, v0) = meoe::to_cartesian(
        &Meoe::from_slice(&[x.y0[0], x.y0[1], x.y0[2], x.y0[3], x.y0[4], x.l0]),
        mu,
    );
    let settings = RunSettings {
        duration_s: t_f,
        sample_every: t_f.max(1.0),
        averaging: None,
        shadow_max_check_s: setup.settings.shadow_max_check_s,
    };
    let opts = Options {
        rtol: REFLY_RTOL,
        atol: REFLY_ATOL,
        max_steps: setup.options.max_steps.max(10_000_000),
        ..Options::default()
    };
    let mut stepper = AnyStepper::new(false, opts)?;
    let res = run(&mut stepper, &mut sys, &r0, &v0, &settings, &mut |_| {})?;
    if res.reason != TerminalReason::Duration || (res.last.t_s - t_f).abs() > 1e-6 * t_f.max(1.0) {
        return Err(CaseError::invalid(
            "refly",
            format!(
                "the re-flight stopped at t = {} s ({}), not t_f = {t_f} s",
                res.last.t_s,
                res.reason.name()
            ),
        )
        .into());
    }
    let m = meoe::from_cartesian(&res.last.r_km, &res.last.v_km_s, mu, x.l_f).to_array();
    let (rs, _) = position_and_rtn(&solution, x.l_f);
    let hours: f64 = res
        .eclipses
        .iter()
        .map(|e| e.exit_s.unwrap_or(t_f) - e.entry_s)
        .fold(0.0, |a, b| a + b)
        / 3600.0;
    let rp = |m: &[f64; 6]| m[0] / (1.0 + e_of(m));
    let dp = m[0] - solution[0];
    let de = e_of(&m) - e_of(&solution);
    Ok(Refly {
        method: "control history n(t) (EME2000, cubic Hermite per lit arc) flown by the engine",
        state_form: StateForm::Cartesian.name(),
        integrator: "adams",
        rtol: REFLY_RTOL,
        atol_km: REFLY_ATOL,
        node_step_rad: history.node_step_rad,
        nodes: history.nodes(),
        lit_arcs: history.arcs.len(),
        t_f_days: days,
        final_meoe: m,
        solution_meoe: solution,
        dp_km: dp,
        de,
        drp_km: rp(&m) - rp(&solution),
        di_deg: i_deg(&m) - i_deg(&solution),
        dl_rad: m[5] - solution[5],
        dposition_km: norm(&sub(&res.last.r_km, &rs)),
        within_tolerance: dp.abs() <= TOL_P_KM && de.abs() <= TOL_E,
        tolerance_p_km: TOL_P_KM,
        tolerance_e: TOL_E,
        eclipse_count: res.eclipses.len(),
        eclipse_hours: hours,
        steps: res.steps,
        rhs_evals: res.stats.rhs_evals,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// The re-flight of a deorbit extremal with its terminal constraint margins.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeorbitRefly {
    #[serde(flatten)]
    pub refly: Refly,
    /// Margins the re-flight reaches against the case's targets (≥ 0: met).
    pub constraint_margins: super::summary::Margins,
    /// Re-flight's margins minus the solution's.
    pub margin_differences: super::summary::Margins,
}

/// [`refly`] of the deorbit extremal `s` of `case` (built from `fc`).
///
/// # Errors
/// As [`refly`].
pub fn refly_deorbit(
    fc: &FlyCase,
    case: &super::cold::DeorbitCase,
    s: &super::cold::DeorbitSolution,
) -> Result<DeorbitRefly, Error> {
    refly_deorbit_with(fc, case, s, |_| {})
}

/// [`refly_deorbit`] with the history changed by `edit` ([`refly_with`]).
///
/// # Errors
/// As [`refly`].
pub fn refly_deorbit_with(
    fc: &FlyCase,
    case: &super::cold::DeorbitCase,
    s: &super::cold::DeorbitSolution,
    edit: impl FnOnce(&mut ControlHistory),
) -> Result<DeorbitRefly, Error> {
    use super::summary::{margins, Margins};
    let ocp = s.ocp(case);
    let opts = super::deorbit::flight_options(case.rtol);
    let r = refly_with(
        fc,
        &Extremal {
            ocp: &ocp,
            area_to_mass_m2_kg: s.area_to_mass_m2_kg,
            l0: case.l0_rad,
            y0: case.y0(),
            lam0: s.unknowns.lam0,
            l_f: s.unknowns.l_f,
            flight: &opts,
        },
        edit,
    )?;
    let mine = margins(&r.final_meoe, &case.targets);
    let theirs = margins(&r.solution_meoe, &case.targets);
    Ok(DeorbitRefly {
        constraint_margins: mine,
        margin_differences: Margins {
            rp_km: mine.rp_km - theirs.rp_km,
            e: mine.e - theirs.e,
        },
        refly: r,
    })
}

/// Terminal margins of a rendezvous (001 eq 59d–g), each ≥ 0 when its constraint holds
/// (`a_km` is an equality: 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhasingMargins {
    /// `a_f − a*`, km.
    pub a_km: f64,
    /// `e_max − e_f`.
    pub e: f64,
    /// `i_max − i_f`, deg.
    pub i_deg: f64,
    /// `φ_tol − |φ_f|`, deg (`φ` wrapped as the spec corrects 001 eq 60).
    pub phi_deg: f64,
}

/// The re-flight of a rendezvous extremal with the margins it reaches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhasingRefly {
    #[serde(flatten)]
    pub refly: Refly,
    /// Margins the re-flight reaches against the case's targets.
    pub constraint_margins: PhasingMargins,
    /// Re-flight's margins minus the solution's.
    pub margin_differences: PhasingMargins,
}

/// Margins of the final MEOE `m = [p, f, g, h, k, L]` at `t_f` (s) of a rendezvous.
pub fn phasing_margins(
    ocp: &GeoOcp,
    case: &super::phasing_cold::PhasingCase,
    lambda_geo_rad: f64,
    m: &[f64; 6],
    t_f: f64,
) -> PhasingMargins {
    use super::phasing::{a_and_grad, phase, wrap};
    let y = [m[0], m[1], m[2], m[3], m[4], t_f];
    let (phi, _) = phase(ocp, lambda_geo_rad, &y, m[5]);
    PhasingMargins {
        a_km: a_and_grad(&y).0 - case.a_km,
        e: case.e_max - e_of(m),
        i_deg: case.i_max_rad.to_degrees() - i_deg(m),
        phi_deg: (case.phi_tol_rad - wrap(phi).abs()).to_degrees(),
    }
}

/// [`refly`] of the rendezvous extremal `s` of `case` (built from `fc`): the phase of the
/// re-flight is taken at its own final true longitude and the common `t_f`.
///
/// # Errors
/// As [`refly`].
pub fn refly_phasing(
    fc: &FlyCase,
    case: &super::phasing_cold::PhasingCase,
    s: &super::phasing_cold::PhasingSolution,
) -> Result<PhasingRefly, Error> {
    let ocp = case.ocp();
    let opts = super::deorbit::flight_options(case.rtol);
    let r = refly(
        fc,
        &Extremal {
            ocp: &ocp,
            area_to_mass_m2_kg: case.area_to_mass_m2_kg,
            l0: case.l0_rad,
            y0: case.y0(),
            lam0: s.unknowns.lam0,
            l_f: s.unknowns.l_f,
            flight: &opts,
        },
    )?;
    let t_f = r.t_f_days * 86_400.0;
    let mine = phasing_margins(&ocp, case, s.lambda_geo_rad, &r.final_meoe, t_f);
    let theirs = phasing_margins(&ocp, case, s.lambda_geo_rad, &r.solution_meoe, t_f);
    Ok(PhasingRefly {
        constraint_margins: mine,
        margin_differences: PhasingMargins {
            a_km: mine.a_km - theirs.a_km,
            e: mine.e - theirs.e,
            i_deg: mine.i_deg - theirs.i_deg,
            phi_deg: mine.phi_deg - theirs.phi_deg,
        },
        refly: r,
    })
}
