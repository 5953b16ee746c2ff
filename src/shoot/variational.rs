//! Exact shooting Jacobians from the variational equations, with the saltation terms at
//! the switches (or any other event) of a piecewise-smooth flight.
//!
//! A flight `y' = F_k(t, y, p)` on segments `k = 0, 1, …` separated by switches at `t_k`,
//! where `g_k(t, y, p) = 0`, with an optional jump `y⁺ = h_k(y⁻)` there. For unknowns `z`
//! with `y(t₀) = y₀(z)` and parameters `p(z)`, the sensitivity `Φ = ∂y/∂z` obeys
//!
//! `Φ' = ∂F/∂y Φ + ∂F/∂p P` (`P = ∂p/∂z`) on each segment, and at a switch
//! `Φ⁺ = H (Φ⁻ + F⁻ ∂t_k/∂z) − F⁺ ∂t_k/∂z`, `∂t_k/∂z = −(g_y Φ⁻ + g_p P) / (g_t + g_y F⁻)`
//!
//! (`H = ∂h/∂y`, the identity without a jump): the saltation matrix of a transversal
//! crossing. When the switch times are themselves unknowns (switch-time shooting),
//! `∂t_k/∂z` is given ([`Flow::switch_time_derivative`]) instead of following from `g_k`,
//! and the total derivative of the state at each switch, `dy(t_k⁻)/dz = Φ⁻ + F⁻ ∂t_k/∂z`,
//! is returned for residuals evaluated there. The switch times are those of the flight
//! being differentiated; the augmented system is integrated to each of them exactly (the
//! breakpoints of an [`ode::drive`](crate::ode::drive) plan), so no event is located twice.

use std::cell::RefCell;

use super::ShootError;
use crate::error::Error;
use crate::ode::{drive, Action, AnyStepper, OdeSystem, Plan, Stats};

/// Piecewise-smooth dynamics with the derivatives the variational equations need.
pub trait Flow {
    /// State dimension.
    fn dim(&self) -> usize;
    /// Number of parameters `p` the right-hand side depends on.
    fn n_params(&self) -> usize;
    /// Selects segment `k` (after `k` switches).
    fn set_segment(&mut self, k: usize);
    /// `F(t, y)` of the current segment and its Jacobians `∂F/∂y` (row-major, `dim × dim`)
    /// and `∂F/∂p` (row-major, `dim × n_params`).
    fn rhs_jacobian(&self, t: f64, y: &[f64], f: &mut [f64], jy: &mut [f64], jp: &mut [f64]);
    /// The switching function ending segment `k` at `(t, y)`: `(∂g/∂y, ∂g/∂p, ∂g/∂t)`.
    fn switch_gradient(&self, k: usize, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>, f64);
    /// The jump at switch `k`: applies `y⁺ = h(y⁻)` to `y` and returns `∂h/∂y` (row-major),
    /// or `None` for no jump (the state is continuous; only the right-hand side changes).
    fn jump(&self, _k: usize, _t: f64, _y: &mut [f64]) -> Option<Vec<f64>> {
        None
    }
    /// `∂t_k/∂z` (length `m`) when switch `k`'s time is prescribed — an unknown itself, or
    /// a function of the unknowns — rather than a root of the switching function; `None`
    /// (the default) for a switch located by `g_k = 0`, whose `∂t_k/∂z` follows from the
    /// implicit-function theorem.
    fn switch_time_derivative(&self, _k: usize, _m: usize) -> Option<Vec<f64>> {
        None
    }
}

/// The flow's state and sensitivities `[y, Φ]` (`Φ` row-major, `dim × m`) as one system.
struct Augmented<'f, F: Flow> {
    flow: &'f mut F,
    m: usize,
    /// `P = ∂p/∂z`, row-major `n_params × m`.
    dp: &'f [f64],
    scratch: RefCell<(Vec<f64>, Vec<f64>)>,
}

impl<F: Flow> OdeSystem for Augmented<'_, F> {
    fn dim(&self) -> usize {
        self.flow.dim() * (1 + self.m)
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (d, m, np) = (self.flow.dim(), self.m, self.flow.n_params());
        let mut sc = self.scratch.borrow_mut();
        let (jy, jp) = &mut *sc;
        let (ys, phi) = y.split_at(d);
        let (dys, dphi) = dy.split_at_mut(d);
        self.flow.rhs_jacobian(t, ys, dys, jy, jp);
        if m == 0 {
            return;
        }
        // Φ' = J_y Φ + J_p P, row by row; exact zeros of the Jacobians are skipped (the
        // sums keep the order of k, so the result is the same either way).
        let phi = &phi[..d * m];
        for (i, (row, jy_i)) in dphi.chunks_exact_mut(m).zip(jy.chunks_exact(d)).enumerate() {
            let jp_i = &jp[i * np..(i + 1) * np];
            row.fill(0.0);
            for (&a, phi_k) in jy_i.iter().zip(phi.chunks_exact(m)) {
                if a != 0.0 {
                    for (r, p) in row.iter_mut().zip(phi_k) {
                        *r += a * p;
                    }
                }
            }
            for (&a, dp_q) in jp_i.iter().zip(self.dp.chunks_exact(m)) {
                if a != 0.0 {
                    for (r, p) in row.iter_mut().zip(dp_q) {
                        *r += a * p;
                    }
                }
            }
        }
    }
}

/// The end of a variational flight: `y(t_end)`, `Φ(t_end)` (row-major `dim × m`) and the
/// integration work.
#[derive(Debug, Clone)]
pub struct Sensitivities {
    pub y: Vec<f64>,
    pub phi: Vec<f64>,
    /// At each switch `k`: the state there, `y(t_k⁻)`, and its total derivative
    /// `dy(t_k⁻)/dz = Φ⁻ + F⁻ ∂t_k/∂z` (row-major `dim × m`).
    pub at_switches: Vec<(Vec<f64>, Vec<f64>)>,
    pub stats: Stats,
}

/// Integrates `flow` and its sensitivities from `(t0, y0, Φ0)` over the segments ended by
/// `switches` (increasing, inside `(t0, t_end)`) to `t_end`, applying the saltation at
/// each switch. `phi0` is `dim × m`, `dp` is `n_params × m` (both row-major).
///
/// # Errors
/// [`Error::Ode`] if an integration fails; [`ShootError::Singular`] if a switch is not
/// transversal (`g_t + g_y F⁻ = 0`); [`ShootError::Shape`] on inconsistent sizes.
#[allow(clippy::too_many_arguments)]
pub fn integrate<F: Flow>(
    flow: &mut F,
    stepper: &mut AnyStepper,
    t0: f64,
    y0: &[f64],
    phi0: &[f64],
    dp: &[f64],
    switches: &[f64],
    t_end: f64,
) -> Result<Sensitivities, Error> {
    let (d, np) = (flow.dim(), flow.n_params());
    if y0.len() != d || !phi0.len().is_multiple_of(d) || dp.len() != np * (phi0.len() / d) {
        return Err(ShootError::Shape {
            what: "variational start",
            expected: d,
            found: y0.len(),
        }
        .into());
    }
    let m = phi0.len() / d;
    let mut w = Vec::with_capacity(d * (1 + m));
    w.extend_from_slice(y0);
    w.extend_from_slice(phi0);
    let (mut f_minus, mut f_plus) = (vec![0.0; d], vec![0.0; d]);
    let (mut jy, mut jp) = (vec![0.0; d * d], vec![0.0; d * np]);
    let mut at_switches = Vec::with_capacity(switches.len());
    let mut failure: Option<Error> = None;
    flow.set_segment(0);
    let mut sys = Augmented {
        flow,
        m,
        dp,
        scratch: RefCell::new((vec![0.0; d * d], vec![0.0; d * np])),
    };
    // The augmented system lands on each switch exactly (a breakpoint of the plan), where
    // the saltation is applied and the next segment starts.
    let plan = Plan {
        breaks: switches,
        keep_dense: false,
    };
    let out = drive(
        stepper,
        &mut sys,
        t0,
        &w,
        t_end,
        plan,
        |_, _, _, _| Action::Continue,
        |sys, k, t, w| match saltation(
            &mut *sys.flow,
            k,
            t,
            w,
            (m, dp),
            (&mut f_minus, &mut f_plus),
            (&mut jy, &mut jp),
        ) {
            Ok(at) => {
                at_switches.push(at);
                Action::Jump
            }
            Err(e) => {
                failure = Some(e);
                Action::Stop
            }
        },
    );
    if let Some(e) = failure {
        return Err(e);
    }
    let tr = out?;
    let mut w = tr.y_final;
    let phi = w.split_off(d);
    let stats = tr.stats;
    Ok(Sensitivities {
        y: w,
        phi,
        at_switches,
        stats,
    })
}

/// The saltation at switch `k` (at `t`) of the augmented state `w = [y, Φ]`: returns
/// `(y(t_k⁻), dy(t_k⁻)/dz)` and leaves `w` at `[h(y), Φ⁺]`, with the flow on segment
/// `k + 1`.
#[allow(clippy::type_complexity)] // scratch pairs, kept by the caller across switches
fn saltation<F: Flow>(
    flow: &mut F,
    k: usize,
    t: f64,
    w: &mut [f64],
    (m, dp): (usize, &[f64]),
    (f_minus, f_plus): (&mut [f64], &mut [f64]),
    (jy, jp): (&mut [f64], &mut [f64]),
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let (d, np) = (flow.dim(), flow.n_params());
    let (ys, phi) = w.split_at_mut(d);
    flow.rhs_jacobian(t, ys, f_minus, jy, jp);
    let dtdz: Vec<f64> = match flow.switch_time_derivative(k, m) {
        Some(v) if v.len() == m => v,
        Some(v) => {
            return Err(ShootError::Shape {
                what: "switch-time derivative",
                expected: m,
                found: v.len(),
            }
            .into())
        }
        None => {
            let (gy, gp, gt) = flow.switch_gradient(k, t, ys);
            let rate = gt
                + gy.iter()
                    .zip(f_minus.iter())
                    .map(|(a, b)| a * b)
                    .sum::<f64>();
            if !(rate.is_finite() && rate != 0.0) {
                return Err(ShootError::Singular {
                    what: "saltation at a tangential switch",
                }
                .into());
            }
            // ∂t_k/∂z = −(g_y Φ⁻ + g_p P) / rate.
            (0..m)
                .map(|j| {
                    let a: f64 = (0..d).map(|i| gy[i] * phi[i * m + j]).sum();
                    let b: f64 = (0..np).map(|q| gp[q] * dp[q * m + j]).sum();
                    -(a + b) / rate
                })
                .collect()
        }
    };
    // Φ⁻ + F⁻ ∂t/∂z: the total derivative of y(t_k⁻).
    for i in 0..d {
        for j in 0..m {
            phi[i * m + j] += f_minus[i] * dtdz[j];
        }
    }
    let at = (ys.to_vec(), phi.to_vec());
    flow.set_segment(k + 1);
    let h = flow.jump(k, t, ys);
    flow.rhs_jacobian(t, ys, f_plus, jy, jp);
    // Φ⁺ = H (Φ⁻ + F⁻ ∂t/∂z) − F⁺ ∂t/∂z.
    if let Some(h) = h {
        let old = phi.to_vec();
        for i in 0..d {
            for j in 0..m {
                phi[i * m + j] = (0..d).map(|k| h[i * d + k] * old[k * m + j]).sum();
            }
        }
    }
    for i in 0..d {
        for j in 0..m {
            phi[i * m + j] -= f_plus[i] * dtdz[j];
        }
    }
    Ok(at)
}
