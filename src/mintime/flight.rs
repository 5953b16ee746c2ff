//! One flight of the minimum-time Pontryagin system: state and costates integrated in the
//! true longitude from `L₀` to `L_f`, the shadow boundaries located as integrator events on
//! the dense output (sampled at least every [`MAX_CHECK_RAD`] of `L`, so a short eclipse
//! inside a long step is not lost) and the costates jumped there ([`super::ocp`]).

use std::cell::RefCell;

use super::ocp::GeoOcp;
use crate::ode::{
    solve_dense_with, Action, Adams, Direction, EventSpec, OdeError, OdeSystem, Options, Stats,
    Trajectory,
};
use crate::steering::SteeringError;

/// Largest `L` interval between two samples of the shadow function, rad (an eclipse at
/// GEO spans ≥ 0.1 rad of `L` when it occurs at all).
pub const MAX_CHECK_RAD: f64 = 0.02;

/// A shadow boundary the flight crossed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Crossing {
    pub l_rad: f64,
    /// Seconds after the epoch.
    pub t_s: f64,
    /// `true`: entering the shadow.
    pub entry: bool,
    /// Multiplier `π` of the costate jump.
    pub pi: f64,
    /// Residual of the Hamiltonian condition at the jump (relative).
    pub h_residual: f64,
}

/// The result of [`fly`].
#[derive(Debug, Clone)]
pub struct Flown {
    pub trajectory: Trajectory,
    pub crossings: Vec<Crossing>,
    /// Lit at the start.
    pub lit0: bool,
    /// Lit at the end.
    pub lit_final: bool,
    /// The flight stopped at the shadow entry [`fly_to_entry`] asked for, at
    /// `trajectory.t_final`: it ends lit on the boundary, that entry not crossed.
    pub stopped_at_entry: bool,
    pub stats: Stats,
}

/// Why a flight failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightError {
    #[error(transparent)]
    Ode(#[from] OdeError),
    #[error("sail law: {0}")]
    Steering(#[from] SteeringError),
    #[error("flight leaves the tabulated ephemeris span at t = {t_s:.0} s (ends at {end_s:.0} s)")]
    OutsideSky { t_s: f64, end_s: f64 },
    #[error("flight meets no shadow entry number {entry} before L = {l_max:.6} rad")]
    NoEntry { entry: u32, l_max: f64 },
}

struct Flow<'a> {
    ocp: &'a GeoOcp,
    lit: bool,
    failure: RefCell<Option<FlightError>>,
}

fn split(z: &[f64]) -> ([f64; 6], [f64; 6]) {
    let mut y = [0.0; 6];
    let mut lam = [0.0; 6];
    y.copy_from_slice(&z[..6]);
    lam.copy_from_slice(&z[6..12]);
    (y, lam)
}

impl OdeSystem for Flow<'_> {
    fn dim(&self) -> usize {
        12
    }
    fn rhs(&self, l: f64, z: &[f64], dz: &mut [f64]) {
        let (y, lam) = split(z);
        let end = self.ocp.model.sky.t_end_s();
        if y[5].is_nan() || y[5] > end {
            self.failure
                .borrow_mut()
                .get_or_insert(FlightError::OutsideSky {
                    t_s: y[5],
                    end_s: end,
                });
            dz.iter_mut().for_each(|d| *d = f64::NAN);
            return;
        }
        match self.ocp.eval(l, &y, &lam, self.lit) {
            Ok(e) => {
                dz[..6].copy_from_slice(&e.f);
                dz[6..].copy_from_slice(&e.lam_dot);
            }
            Err(err) => {
                self.failure.borrow_mut().get_or_insert(err.into());
                dz.iter_mut().for_each(|d| *d = f64::NAN);
            }
        }
    }
    fn n_events(&self) -> usize {
        let m = &self.ocp.model;
        usize::from(m.terms.shadow && !m.smoothed() && m.a_c_km_s2 > 0.0)
    }
    fn event(&self, _i: usize, l: f64, z: &[f64]) -> f64 {
        let (y, _) = split(z);
        self.ocp.model.shadow_function(&y, l)
    }
    fn event_max_check(&self, _i: usize) -> f64 {
        MAX_CHECK_RAD
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: false,
        }
    }
}

/// Integration options of a flight: `rtol` and per-component absolute tolerances scaled to
/// the variables (`p` km, `f…k`, `t` s; costates by `lam_scale`).
pub fn options(rtol: f64, lam_scale: &[f64; 6]) -> Options {
    let y_scale = [1e3, 1e-2, 1e-2, 1e-2, 1e-2, 1e5];
    let mut atol: Vec<f64> = y_scale.iter().map(|s| rtol * s).collect();
    atol.extend(lam_scale.iter().map(|s| rtol * s.abs().max(1e-300)));
    Options {
        rtol,
        atol_vec: Some(atol),
        max_steps: 2_000_000,
        ..Options::with_tol(rtol)
    }
}

/// Flies `(y₀, λ₀)` from `l0` to `l_f`, starting lit or in shadow as the shadow function
/// at the start says.
///
/// # Errors
/// [`FlightError`]: integration failure, a vanished primer, leaving the ephemeris table.
pub fn fly(
    ocp: &GeoOcp,
    l0: f64,
    y0: &[f64; 6],
    lam0: &[f64; 6],
    l_f: f64,
    opts: &Options,
) -> Result<Flown, FlightError> {
    fly_to_entry(ocp, l0, y0, lam0, l_f, None, opts)
}

/// As [`fly`], but with `entry = Some(k)` the flight stops at its `k`-th shadow entry
/// (counted from 1) when it meets it before `l_max`: the final point then lies on the
/// boundary, lit, the entry not crossed ([`Flown::stopped_at_entry`]).
///
/// # Errors
/// As [`fly`].
pub fn fly_to_entry(
    ocp: &GeoOcp,
    l0: f64,
    y0: &[f64; 6],
    lam0: &[f64; 6],
    l_max: f64,
    entry: Option<u32>,
    opts: &Options,
) -> Result<Flown, FlightError> {
    let shadowed = ocp.model.terms.shadow && ocp.model.a_c_km_s2 > 0.0;
    let lit0 = !shadowed || ocp.model.shadow_function(y0, l0) >= 0.0;
    let mut flow = Flow {
        ocp,
        lit: lit0,
        failure: RefCell::new(None),
    };
    let mut z0 = [0.0; 12];
    z0[..6].copy_from_slice(y0);
    z0[6..].copy_from_slice(lam0);
    let mut st = Adams::new(opts.clone())?;
    let mut crossings = Vec::new();
    let mut jump_err: Option<FlightError> = None;
    let mut entries = 0u32;
    let mut stopped = false;
    let out = solve_dense_with(&mut st, &mut flow, l0, &z0, l_max, |sys, _i, l, z| {
        if sys.lit {
            entries += 1;
            if Some(entries) == entry {
                stopped = true;
                return Action::Stop;
            }
        }
        let (y, lam) = split(z);
        match sys.ocp.jump(l, &y, &lam, sys.lit) {
            Ok(j) => {
                crossings.push(Crossing {
                    l_rad: l,
                    t_s: y[5],
                    entry: sys.lit,
                    pi: j.pi,
                    h_residual: j.h_residual,
                });
                z[6..].copy_from_slice(&j.lam_after);
                sys.lit = !sys.lit;
                Action::Jump
            }
            Err(e) => {
                jump_err.get_or_insert(e.into());
                Action::Stop
            }
        }
    });
    if let Some(f) = flow.failure.borrow_mut().take() {
        return Err(f);
    }
    if let Some(e) = jump_err {
        return Err(e);
    }
    let trajectory = out?;
    Ok(Flown {
        stats: trajectory.stats,
        trajectory,
        crossings,
        lit0,
        lit_final: flow.lit,
        stopped_at_entry: stopped,
    })
}
