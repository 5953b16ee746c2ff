//! Averaged dynamics of the minimum-time deorbit (issue 11 item 4, "from an averaged-dynamics
//! solution"): the state and costate rates averaged over one revolution of the true
//! longitude at a fixed slow state, and the averaged two-point boundary-value problem built
//! on them, whose solution is the guess for the full shooting ([`super::deorbit`]).
//!
//! **The average.** At the slow state `ȳ = [p, f, g, h, k, t̄]` and costates `λ̄`, at the
//! longitude `L̄`, the window `L ∈ [L̄ − π, L̄ + π]` is flown with the elements frozen and a
//! Keplerian clock `t(L) = t̄ + (L − L̄)·√(a³/μ)`, `a = p/(1 − e²)` (so Earth rotation keeps
//! its GEO resonance with `L` and the Sun and Moon move as they do along the orbit), and
//! `dȳ/dL̄ = ⟨F⟩`, `dλ̄/dL̄ = ⟨−∂H/∂y⟩ + Σ_b π_b ∂S/∂y / 2π`, with `F` and `−∂H/∂y` those of
//! [`GeoOcp::eval`] (the sail normal maximising `H` pointwise, thrust off where the conical
//! shadow function `S < 0`) and the second sum the costate jumps at the shadow boundaries
//! `b` of the window ([`GeoOcp::jump`]), which the average must carry as the full flight
//! does (they are the boundary terms of `∂⟨H⟩/∂y` when the arc ends move with `y`).
//! `H̄ = λ̄·⟨F⟩`.
//!
//! **Quadrature rule.** The integrand is smooth on each lit and each shadow arc and jumps
//! at the boundaries (thrust on/off), and the window is not periodic in `t` (the Moon moves
//! ≈ 13° in it), so the trapezoidal rule would be second order only. The boundaries are
//! located (the shadow function sampled at [`SHADOW_SAMPLES`] points of the window, each
//! sign change refined by bisection to 1e-14 rad), and so are the sail law's other
//! non-smooth points, where the in-plane sail flips side because the primer turns through
//! the anti-sunlight direction (the force vanishes there but its direction jumps:
//! [`AveragedDynamics::sail_flips`]); each arc between these cuts gets its own
//! [`AveragedDynamics::nodes`]-point Gauss–Legendre rule. Without the flip cuts the rule's
//! error moves with the costates as the flip slides past the nodes, which stalled Newton
//! on the averaged problem (3–5 iterations a raise step instead of 2, 11–15 in `e_max`).
//! With them the rule converges geometrically but not fast (a complex singularity of the
//! sail law lies near the real axis): measured against 64 nodes at an eclipse-season
//! state, `⟨dp/dL⟩` is off by 5e-3 relative with 12 nodes, 3e-5 with 24 (the default),
//! 9e-7 with 32 (`average_quadrature_converges_with_the_shadow_and_flip_cuts`), far below
//! the averaging's own error (≈ 1e-3 on one revolution, the next test there).
//! `tests/mintime/average.rs` measures the rule's error against twice the nodes.
//!
//! **The averaged problem** ([`AveragedShooting`]) has the unknowns and the nine residuals
//! of [`DeorbitShooting`] with the averaged flight in place of the full one: it has no
//! windows in `L_f` (the averaged `H` does not oscillate with the orbital phase), so its
//! continuation in the raise and in `e_max` meets no folds.

use nalgebra::DVector;

use super::deorbit::{flight_error, DeorbitFlown, DeorbitShooting, Unknowns};
use super::flight::FlightError;
use super::generated;
use super::ocp::{GeoOcp, Steering};
use crate::error::Error;
use crate::ode::{solve_dense, Dop853, OdeSystem, Options, Stats};
use crate::shoot::{ShootError, ShootingProblem, Shot, SolveStats};
use crate::steering::SteeringError;
use std::cell::{Cell, RefCell};

/// Samples of the shadow function per window when locating its boundaries (an eclipse at
/// GEO spans ≥ 0.1 rad of `L` when there is one; the spacing is 2π/64 ≈ 0.098 rad, and a
/// grazing eclipse narrower than that is missed, an error of its width squared).
pub const SHADOW_SAMPLES: usize = 64;
/// Default Gauss–Legendre nodes per arc.
pub const DEFAULT_NODES: usize = 24;

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton on `P_n`).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            if n == 1 {
                p0 = 1.0;
                p1 = z;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// The averaged rates at one slow state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AveragedRates {
    /// `⟨F⟩ = dȳ/dL̄`.
    pub f: [f64; 6],
    /// `dλ̄/dL̄` (jumps included).
    pub lam_dot: [f64; 6],
    /// `H̄ = λ̄·⟨F⟩`.
    pub h: f64,
    /// Fraction of the window in sunlight.
    pub lit_fraction: f64,
    /// Shadow boundaries in the window.
    pub boundaries: usize,
    /// Point evaluations of the Pontryagin system used.
    pub evals: usize,
}

/// The averaging operator on an OCP.
#[derive(Debug, Clone)]
pub struct AveragedDynamics<'a> {
    pub ocp: &'a GeoOcp,
    /// Gauss–Legendre nodes per arc.
    pub nodes: usize,
    gl: (Vec<f64>, Vec<f64>),
}

impl<'a> AveragedDynamics<'a> {
    pub fn new(ocp: &'a GeoOcp, nodes: usize) -> Self {
        AveragedDynamics {
            ocp,
            nodes,
            gl: gauss_legendre(nodes.max(1)),
        }
    }

    /// Seconds per radian of the Keplerian clock at `y`.
    pub fn clock_rate(&self, y: &[f64; 6]) -> f64 {
        let e2 = y[1] * y[1] + y[2] * y[2];
        let a = y[0] / (1.0 - e2);
        (a * a * a / self.ocp.model.mu_km3_s2).sqrt()
    }

    /// The frozen state at longitude `l` of the window centred on `lbar`.
    fn at(&self, lbar: f64, y: &[f64; 6], rate: f64, l: f64) -> [f64; 6] {
        let mut z = *y;
        z[5] = y[5] + (l - lbar) * rate;
        z
    }

    /// Roots of `g` in `[lbar − π, lbar + π]` where `keep` holds, ascending: `g` sampled at
    /// [`SHADOW_SAMPLES`] points, each sign change refined by Illinois regula falsi.
    fn roots(&self, lbar: f64, g: &dyn Fn(f64) -> f64, keep: &dyn Fn(f64) -> bool) -> Vec<f64> {
        let lo = lbar - std::f64::consts::PI;
        let dl = std::f64::consts::TAU / SHADOW_SAMPLES as f64;
        let mut out = Vec::new();
        let mut a = lo;
        let mut sa = g(a);
        for j in 1..=SHADOW_SAMPLES {
            let b = lo + j as f64 * dl;
            let sb = g(b);
            if (sa < 0.0) != (sb < 0.0) {
                // Illinois regula falsi: the bracket kept, stopped when the iterate
                // moves by less than 1e-14 rad.
                let (mut x0, mut x1, mut s0, mut s1) = (a, b, sa, sb);
                let mut side = 0i8;
                let mut x = 0.5 * (a + b);
                let mut last = f64::NAN;
                for _ in 0..200 {
                    x = x1 - s1 * (x1 - x0) / (s1 - s0);
                    if !(x > x0 && x < x1) {
                        x = 0.5 * (x0 + x1);
                    }
                    if (x - last).abs() <= 1e-14 {
                        break;
                    }
                    last = x;
                    let sm = g(x);
                    if sm == 0.0 {
                        break;
                    }
                    if (sm < 0.0) == (s0 < 0.0) {
                        x0 = x;
                        s0 = sm;
                        if side == -1 {
                            s1 *= 0.5;
                        }
                        side = -1;
                    } else {
                        x1 = x;
                        s1 = sm;
                        if side == 1 {
                            s0 *= 0.5;
                        }
                        side = 1;
                    }
                }
                if keep(x) {
                    out.push(x);
                }
            }
            a = b;
            sa = sb;
        }
        out
    }

    /// Shadow boundaries in `[lbar − π, lbar + π]`, ascending.
    pub fn boundaries(&self, lbar: f64, y: &[f64; 6]) -> Vec<f64> {
        let m = &self.ocp.model;
        if !m.terms.shadow || m.a_c_km_s2 == 0.0 {
            return Vec::new();
        }
        let rate = self.clock_rate(y);
        let s = |l: f64| m.shadow_function(&self.at(lbar, y, rate, l), l);
        self.roots(lbar, &s, &|_| true)
    }

    /// Where the in-plane sail flips side in the window: the in-plane primer turns through
    /// the anti-sunlight direction (its cross product with the sunlight changes sign while
    /// their dot product is negative). The force vanishes there, but its direction jumps,
    /// a kink the quadrature must not straddle. None for [`Steering::Unrestricted`] (a 3D
    /// primer meets the anti-sunlight direction only at isolated states).
    pub fn sail_flips(&self, lbar: f64, y: &[f64; 6], lam: &[f64; 6]) -> Vec<f64> {
        if self.ocp.steering != Steering::InPlane || self.ocp.model.a_c_km_s2 == 0.0 {
            return Vec::new();
        }
        let rate = self.clock_rate(y);
        let mu = self.ocp.model.mu_km3_s2;
        let geom = |l: f64| {
            let z = self.at(lbar, y, rate, l);
            let s = self.ocp.sunlight_rtn(l, &z);
            let d0 = self.ocp.model.perturbation(&z, l, None);
            let p = generated::dh_dd(l, &z, &d0, lam, mu);
            (s[0] * p[1] - s[1] * p[0], s[0] * p[0] + s[1] * p[1])
        };
        self.roots(lbar, &|l| geom(l).0, &|l| geom(l).1 < 0.0)
    }

    /// The averaged rates at `(L̄, ȳ, λ̄)` (see the module docs).
    ///
    /// # Errors
    /// [`SteeringError`] from the sail law at a node.
    pub fn rates(
        &self,
        lbar: f64,
        y: &[f64; 6],
        lam: &[f64; 6],
    ) -> Result<AveragedRates, SteeringError> {
        let pi = std::f64::consts::PI;
        let rate = self.clock_rate(y);
        let bounds = self.boundaries(lbar, y);
        let mut cuts = vec![lbar - pi];
        cuts.extend(bounds.iter().copied());
        cuts.extend(self.sail_flips(lbar, y, lam));
        cuts.push(lbar + pi);
        cuts.sort_by(f64::total_cmp);
        let m = &self.ocp.model;
        let mut f = [0.0; 6];
        let mut ld = [0.0; 6];
        let mut lit_len = 0.0;
        let mut evals = 0;
        let (xs, ws) = &self.gl;
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b <= a {
                continue;
            }
            let mid = 0.5 * (a + b);
            let lit = !(m.terms.shadow && m.a_c_km_s2 > 0.0)
                || m.shadow_function(&self.at(lbar, y, rate, mid), mid) >= 0.0;
            if lit {
                lit_len += b - a;
            }
            let half = 0.5 * (b - a);
            for (x, wt) in xs.iter().zip(ws) {
                let l = mid + half * x;
                let e = self.ocp.eval(l, &self.at(lbar, y, rate, l), lam, lit)?;
                evals += 1;
                for j in 0..6 {
                    f[j] += wt * half * e.f[j];
                    ld[j] += wt * half * e.lam_dot[j];
                }
            }
        }
        for &lb in &bounds {
            let z = self.at(lbar, y, rate, lb);
            // Which side is lit before the boundary (in increasing L).
            let before = m.shadow_function(&self.at(lbar, y, rate, lb - 1e-7), lb - 1e-7) >= 0.0;
            let j = self.ocp.jump(lb, &z, lam, before)?;
            evals += 2 * j.passes + 2;
            for k in 0..6 {
                ld[k] += j.lam_after[k] - lam[k];
            }
        }
        let tau = std::f64::consts::TAU;
        let f = f.map(|v| v / tau);
        let lam_dot = ld.map(|v| v / tau);
        Ok(AveragedRates {
            h: (0..6).map(|j| lam[j] * f[j]).sum(),
            f,
            lam_dot,
            lit_fraction: lit_len / tau,
            boundaries: bounds.len(),
            evals,
        })
    }
}

struct AvgFlow<'a> {
    avg: &'a AveragedDynamics<'a>,
    failure: RefCell<Option<SteeringError>>,
    evals: Cell<usize>,
}

impl OdeSystem for AvgFlow<'_> {
    fn dim(&self) -> usize {
        12
    }
    fn rhs(&self, l: f64, z: &[f64], dz: &mut [f64]) {
        let y: [f64; 6] = std::array::from_fn(|j| z[j]);
        let lam: [f64; 6] = std::array::from_fn(|j| z[6 + j]);
        match self.avg.rates(l, &y, &lam) {
            Ok(r) => {
                self.evals.set(self.evals.get() + r.evals);
                dz[..6].copy_from_slice(&r.f);
                dz[6..].copy_from_slice(&r.lam_dot);
            }
            Err(e) => {
                self.failure.borrow_mut().get_or_insert(e);
                dz.iter_mut().for_each(|d| *d = f64::NAN);
            }
        }
    }
}

/// One averaged flight.
#[derive(Debug, Clone)]
pub struct AveragedFlown {
    pub y_f: [f64; 6],
    pub lam_f: [f64; 6],
    pub h_f: f64,
    pub stats: Stats,
    /// Point evaluations of the full Pontryagin system inside the averages.
    pub point_evals: usize,
}

/// Integration options of an averaged flight (DOP853, `rtol`, absolute tolerances scaled
/// as the full flight's).
pub fn averaged_options(rtol: f64) -> Options {
    let full = super::deorbit::flight_options(rtol);
    Options {
        max_steps: 100_000,
        ..full
    }
}

impl AveragedDynamics<'_> {
    /// Flies the averaged system from `(l0, y0, λ0)` to `l_f`.
    ///
    /// # Errors
    /// [`FlightError`].
    pub fn fly(
        &self,
        l0: f64,
        y0: &[f64; 6],
        lam0: &[f64; 6],
        l_f: f64,
        opts: &Options,
    ) -> Result<AveragedFlown, FlightError> {
        let flow = AvgFlow {
            avg: self,
            failure: RefCell::new(None),
            evals: Cell::new(0),
        };
        let end = self.ocp.model.sky.t_end_s();
        let mut z0 = [0.0; 12];
        z0[..6].copy_from_slice(y0);
        z0[6..].copy_from_slice(lam0);
        let mut st = Dop853::new(opts.clone())?;
        let out = solve_dense(&mut st, &flow, l0, &z0, l_f);
        if let Some(e) = flow.failure.borrow_mut().take() {
            return Err(e.into());
        }
        let tr = out?;
        let z = &tr.y_final;
        let y_f: [f64; 6] = std::array::from_fn(|j| z[j]);
        let lam_f: [f64; 6] = std::array::from_fn(|j| z[6 + j]);
        if y_f[5].is_nan() || y_f[5] > end {
            return Err(FlightError::OutsideSky {
                t_s: y_f[5],
                end_s: end,
            });
        }
        let r = self.rates(l_f, &y_f, &lam_f)?;
        Ok(AveragedFlown {
            y_f,
            lam_f,
            h_f: r.h,
            stats: tr.stats,
            point_evals: flow.evals.get() + r.evals,
        })
    }
}

/// The averaged two-point problem: [`DeorbitShooting`]'s unknowns and residuals, flown with
/// the averaged dynamics.
#[derive(Debug, Clone)]
pub struct AveragedShooting<'a> {
    pub base: DeorbitShooting<'a>,
    pub avg: AveragedDynamics<'a>,
    pub ode: Options,
}

impl AveragedShooting<'_> {
    /// The averaged flight of the unknowns `x`, as the full problem's [`DeorbitFlown`]
    /// (no crossings: the boundaries are inside the averages).
    ///
    /// # Errors
    /// [`FlightError`].
    pub fn fly_unknowns(&self, x: &Unknowns) -> Result<(AveragedFlown, DeorbitFlown), FlightError> {
        let b = &self.base;
        let fl = self.avg.fly(b.l0, &b.y0, &x.lam0, x.l_f, &self.ode)?;
        let d = DeorbitFlown {
            l_f: x.l_f,
            y_f: fl.y_f,
            lam_f: fl.lam_f,
            h_f: fl.h_f,
            entry_mu: None,
            crossings: Vec::new(),
            lit0: true,
        };
        Ok((fl, d))
    }
}

impl ShootingProblem for AveragedShooting<'_> {
    type Flown = DeorbitFlown;
    fn n_unknowns(&self) -> usize {
        9
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<DeorbitFlown>, Error> {
        let x = self.base.unscale(u);
        if x.l_f.is_nan() || x.l_f <= self.base.l0 || x.lam0.iter().any(|v| !v.is_finite()) {
            return Err(ShootError::Unphysical {
                what: "final true longitude minus initial, rad",
                value: x.l_f - self.base.l0,
            }
            .into());
        }
        let (fl, d) = self.fly_unknowns(&x).map_err(flight_error)?;
        stats.rhs_evals += fl.point_evals;
        stats.integrations += 1;
        stats.accepted_steps += fl.stats.accepted_steps;
        stats.rejected_steps += fl.stats.rejected_steps;
        Ok(Shot {
            residual: self.base.residual(&x, &d),
            structure: 0,
            flown: d,
        })
    }
}
