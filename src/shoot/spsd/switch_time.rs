//! Switch-time shooting for `min_on_time` near the ends of `[a*/n, a*]`.
//!
//! As `a_pmin → a*` the optimal on-arcs shrink to points and the switching function
//! exceeds its threshold by only `∝ d²` (`d` the distance to the end, as a fraction of the
//! interval): at `d = 10⁻³` by 2·10⁻⁷ of the threshold. The costates must then be right to
//! that relative accuracy before a flight even has the arcs, and a finite-difference
//! Jacobian in costate space sees the arcs appear and vanish; the costate shooting of
//! [`super::solve_with`] stalls. The same happens to the off-gaps as `a_pmin → a*/n`.
//!
//! Here the switch angles are unknowns beside the initial costates, with the switching
//! conditions `S_W(ν_i) = 1` as equations (eq 26 at each switch), and each flight switches
//! at the prescribed angles. The residual is then smooth in every unknown and its
//! sensitivity to an arc's width does not vanish with the arc. The structure (`τ(0)` and
//! the number of switches) is taken from a costate-shooting solution further inside the
//! interval, and the solution is continued from there to the target in geometric steps of
//! `d`. The answer is then checked against the maximum principle on a fine grid: `τ = 1`
//! exactly where `S_W > 1`. It is a fallback: used only when the costate shooting fails.

use nalgebra::{DMatrix, DVector};

use super::super::problem::{solve_problem, GaussNewton, JacobianKind, ShootingProblem, Shot};
use super::super::variational::{self, Flow};
use super::super::{
    PmpCheck, ShootError, Solution, SolveOptions, SolveStats, Status, SwitchingLawOut,
};
use super::costate::PmpFlow;
use crate::case::{Case, ProblemKind};
use crate::error::Error;
use crate::ocp::pmp::{Control, PmpSystem, DIM};
use crate::ode::{drive, Action, AnyStepper, Plan, Stepper};
use crate::propagate::{Scaled, SwitchingLaw};
use crate::thrust::Spsd;

/// Distance from an end of `[a*/n, a*]` (fraction of its width) below which a failed
/// costate solve is retried here.
pub const END_ZONE: f64 = 0.02;

/// Distances of the interior anchor solve, tried in order.
const ANCHORS: [f64; 3] = [0.02, 0.05, 0.1];

/// Probe points of `S_W − 1` inside each segment for the maximum-principle check.
const PROBES: usize = 128;

/// Most arcs (or gaps) that may be born during one continuation.
const MAX_BIRTHS: usize = 4;

/// `|S_W − 1|` of the wrong sign below this is rounding next to a switch, not a violation.
const SIGN_TOL: f64 = 1e-9;

/// Where a flight breaks the maximum principle: a run of probes inside one segment at
/// which `S_W − 1` has the wrong sign for that segment's `τ`.
struct Violation {
    /// Segment index (segment `k` runs from switch `k − 1`, or 0, to switch `k`, or 2π).
    segment: usize,
    /// First and last `ν` of the run of wrong-sign probes around the worst one.
    run: (f64, f64),
    /// Whether the run contains the segment's first or last probe.
    at_start: bool,
    at_end: bool,
    /// Spacing of the probes in that segment.
    spacing: f64,
    /// `(ν, S_W − 1)` of the worst probe.
    worst: (f64, f64),
}

/// Every maximum-principle violation among `probe` (as recorded by a flight with
/// prescribed `switches`): the maximal runs of probes of one segment at which `S_W − 1`
/// has the wrong sign by more than [`SIGN_TOL`], in increasing `ν`.
fn violations(probe: &[(f64, u8, f64)], switches: &[f64]) -> Vec<Violation> {
    let wrong = |&(_, tau, g): &(f64, u8, f64)| (tau == 1) != (g > 0.0) && g.abs() > SIGN_TOL;
    let segment_of = |nu: f64| switches.iter().filter(|&&s| s < nu).count();
    let bounds = |k: usize| {
        (
            if k == 0 { 0.0 } else { switches[k - 1] },
            switches.get(k).copied().unwrap_or(std::f64::consts::TAU),
        )
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < probe.len() {
        if !wrong(&probe[i]) {
            i += 1;
            continue;
        }
        let segment = segment_of(probe[i].0);
        let (lo, hi) = bounds(segment);
        let in_seg = |p: &(f64, u8, f64)| p.0 > lo && p.0 < hi;
        let first = i;
        let mut worst = (probe[i].0, probe[i].2);
        while i + 1 < probe.len() && in_seg(&probe[i + 1]) && wrong(&probe[i + 1]) {
            i += 1;
            if probe[i].2.abs() > worst.1.abs() {
                worst = (probe[i].0, probe[i].2);
            }
        }
        let count = probe.iter().filter(|p| in_seg(p)).count().max(1);
        out.push(Violation {
            segment,
            run: (probe[first].0, probe[i].0),
            at_start: first == 0 || !in_seg(&probe[first - 1]),
            at_end: i + 1 == probe.len() || !in_seg(&probe[i + 1]),
            spacing: (hi - lo) / (count + 1) as f64,
            worst,
        });
        i += 1;
    }
    out
}

/// The worst of `vs`, if any.
fn worst(vs: Vec<Violation>) -> Option<Violation> {
    vs.into_iter()
        .max_by(|a, b| a.worst.1.abs().total_cmp(&b.worst.1.abs()))
}

/// The structure with an arc (or gap) born over every violating run of `vs` (see
/// [`Violation::insert`]), applied from the last run to the first so that segment
/// indices stay valid.
fn insert_all(tau0: u8, switches: &[f64], vs: &[Violation]) -> (u8, Vec<f64>) {
    let mut t = tau0;
    let mut sw = switches.to_vec();
    for v in vs.iter().rev() {
        let (t1, s1) = v.insert(t, &sw);
        t = t1;
        sw = s1;
    }
    (t, sw)
}

impl Violation {
    /// The structure with the arc (or gap) born over the violating run: two switches
    /// around it, or one and a flipped `τ(0)` when the run reaches `ν = 0`, or one when it
    /// reaches `2π`. A run that spans a whole interior segment removes that segment.
    fn insert(&self, tau0: u8, switches: &[f64]) -> (u8, Vec<f64>) {
        let k = self.segment;
        let last_segment = k == switches.len();
        let (p, q) = (
            self.run.0 - 0.5 * self.spacing,
            self.run.1 + 0.5 * self.spacing,
        );
        let mut sw = switches.to_vec();
        match (self.at_start && k == 0, self.at_end && last_segment) {
            (true, true) => (1 - tau0, sw), // τ is wrong on the whole revolution
            (true, false) => {
                sw.insert(0, q);
                (1 - tau0, sw)
            }
            (false, true) => {
                sw.push(p);
                (tau0, sw)
            }
            (false, false) if self.at_start && self.at_end => {
                // The whole segment is wrong: merge its neighbours.
                sw.drain(k - 1..=k);
                (tau0, sw)
            }
            (false, false) => {
                sw.insert(k, q);
                sw.insert(k, p);
                (tau0, sw)
            }
        }
    }
}

/// `(ν, τ, S_W − 1)` at the probe points of a flight.
type Probe = Vec<(f64, u8, f64)>;

/// A flight with prescribed switches: the final state–costate vector and the switch
/// indicator `S_W − 1` at each switch.
struct Prescribed {
    y_f: [f64; DIM],
    indicator: Vec<f64>,
}

/// What is fixed during one switch-time solve.
struct Problem<'a> {
    sys: PmpSystem,
    scaled: &'a Scaled,
    opts: &'a SolveOptions,
    tau0: u8,
    lambda_scale: f64,
    /// Number of switch angles among the unknowns.
    n_switches: usize,
}

/// [`ShootError::SwitchOrder`] unless `switches` increase strictly inside `(0, 2π)`.
fn check_order(switches: &[f64]) -> Result<(), ShootError> {
    let mut prev = 0.0;
    for (index, &s) in switches.iter().enumerate() {
        if !(s > prev && s < std::f64::consts::TAU) {
            return Err(ShootError::SwitchOrder { index });
        }
        prev = s;
    }
    Ok(())
}

/// [`PmpFlow`] with the switch times among the unknowns: switch `k` is unknown `4 + k`.
struct Unknown {
    inner: PmpFlow,
}

impl Flow for Unknown {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn n_params(&self) -> usize {
        self.inner.n_params()
    }
    fn set_segment(&mut self, k: usize) {
        self.inner.set_segment(k);
    }
    fn rhs_jacobian(&self, t: f64, y: &[f64], f: &mut [f64], jy: &mut [f64], jp: &mut [f64]) {
        self.inner.rhs_jacobian(t, y, f, jy, jp);
    }
    fn switch_gradient(&self, k: usize, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
        self.inner.switch_gradient(k, t, y)
    }
    fn switch_time_derivative(&self, k: usize, m: usize) -> Option<Vec<f64>> {
        let mut e = vec![0.0; m];
        e[4 + k] = 1.0;
        Some(e)
    }
}

/// The shortest segment between consecutive switches (0 and 2π included), at most 1 rad.
fn shortest_segment(switches: &[f64]) -> f64 {
    let mut prev = 0.0;
    let mut m: f64 = 1.0;
    for &s in switches.iter().chain([std::f64::consts::TAU].iter()) {
        m = m.min(s - prev);
        prev = s;
    }
    m.max(f64::EPSILON)
}

impl Problem<'_> {
    fn y0(&self, lam0: &[f64; 4]) -> [f64; DIM] {
        let mut y0 = [0.0; DIM];
        y0[..4].copy_from_slice(&self.scaled.x0());
        y0[4..8].copy_from_slice(lam0);
        y0[8] = 1.0;
        y0
    }

    /// Flies with `τ` flipping at `switches` (strictly increasing inside `(0, 2π)`).
    /// With `probe`, also records `(ν, τ, S_W − 1)` at `per_segment` interior points of
    /// every segment.
    fn fly(
        &self,
        lam0: &[f64; 4],
        switches: &[f64],
        stats: &mut SolveStats,
        probe: Option<(usize, &mut Probe)>,
    ) -> Result<Prescribed, Error> {
        check_order(switches)?;
        let mut st = self.opts.stepper()?;
        let r = self.fly_with(&mut st, lam0, switches, probe);
        // The stepper's counts, of a flight that stopped with an error too.
        stats.add(st.stats());
        r
    }

    fn fly_with(
        &self,
        st: &mut AnyStepper,
        lam0: &[f64; 4],
        switches: &[f64],
        probe: Option<(usize, &mut Probe)>,
    ) -> Result<Prescribed, Error> {
        let tau_end = std::f64::consts::TAU;
        let mut sys = self.sys;
        sys.control = Control::Fixed(f64::from(self.tau0));
        let plan = Plan {
            breaks: switches,
            keep_dense: probe.is_some(),
        };
        // At each prescribed switch: the indicator there, then τ flips and the stepper
        // restarts.
        let mut indicator = Vec::with_capacity(switches.len());
        let tr = drive(
            st,
            &mut sys,
            0.0,
            &self.y0(lam0),
            tau_end,
            plan,
            |_, _, _, _| Action::Continue,
            |sys, _, nu, y| {
                indicator.push(sys.switch_indicator(nu, y));
                let Control::Fixed(tau) = sys.control else {
                    unreachable!("a prescribed-switch flight keeps a fixed control")
                };
                sys.control = Control::Fixed(1.0 - tau);
                Action::Jump
            },
        )?;
        if let Some((m, out)) = probe {
            // `m` interior points of every segment, read back from the dense output.
            let mut buf = [0.0; DIM];
            let mut tau = self.tau0;
            let mut start = 0.0;
            for &target in switches.iter().chain([tau_end].iter()) {
                for j in 1..=m {
                    let nu = start + (target - start) * j as f64 / (m + 1) as f64;
                    tr.eval(nu, &mut buf)?;
                    out.push((nu, tau, sys.switch_indicator(nu, &buf)));
                }
                tau = 1 - tau;
                start = target;
            }
        }
        let mut y_f = [0.0; DIM];
        y_f.copy_from_slice(&tr.y_final);
        Ok(Prescribed { y_f, indicator })
    }

    /// `∂/∂y_f` of the four terminal conditions (rows) of [`Self::residual`].
    fn terminal_gradient(&self) -> DMatrix<f64> {
        let mut g = DMatrix::zeros(4, DIM);
        g[(0, 0)] = 1.0;
        g[(1, 1)] = 1.0;
        g[(2, 2)] = 1.0;
        g[(2, 3)] = -self.scaled.om;
        g[(3, 7)] = 1.0 / self.lambda_scale;
        g[(3, 6)] = self.scaled.om / self.lambda_scale;
        g
    }

    fn residual(&self, p: &Prescribed) -> DVector<f64> {
        let mut r = super::terminal_conditions(self.scaled, &p.y_f, self.lambda_scale);
        r.extend_from_slice(&p.indicator);
        DVector::from_vec(r)
    }

    fn unpack(&self, u: &DVector<f64>) -> ([f64; 4], Vec<f64>) {
        let l = self.lambda_scale;
        (
            [u[0] * l, u[1] * l, u[2] * l, u[3] * l],
            u.iter().skip(4).copied().collect(),
        )
    }

    fn pack(&self, lam0: &[f64; 4], switches: &[f64]) -> DVector<f64> {
        let l = self.lambda_scale;
        DVector::from_iterator(
            4 + switches.len(),
            lam0.iter().map(|x| x / l).chain(switches.iter().copied()),
        )
    }
}

impl ShootingProblem for Problem<'_> {
    type Flown = ();

    fn n_unknowns(&self) -> usize {
        4 + self.n_switches
    }

    fn flight(&self, u: &DVector<f64>, stats: &mut SolveStats) -> Result<Shot<()>, Error> {
        let (lam0, sw) = self.unpack(u);
        let p = self.fly(&lam0, &sw, stats, None)?;
        Ok(Shot {
            residual: self.residual(&p),
            structure: 0, // the structure is prescribed
            flown: (),
        })
    }

    /// The variational equations of the 9-state system with `τ` flipping at the
    /// prescribed switches: one integration of the 9 × (1 + m) augmented system. The
    /// switch times are unknowns, so `∂s_k/∂u` is the unit vector of `s_k` and the
    /// saltation `(F⁻ − F⁺) ∂s_k/∂u` carries the terminal conditions' dependence on them;
    /// the switching conditions `g(s_k, y(s_k))` differentiate as
    /// `g_ν e_k + g_y dy(s_k⁻)/du`.
    fn variational_jacobian(
        &self,
        u: &DVector<f64>,
        _at: &Shot<()>,
        stats: &mut SolveStats,
    ) -> Option<Result<DMatrix<f64>, Error>> {
        Some((|| {
            let (lam0, switches) = self.unpack(u);
            check_order(&switches)?;
            let m = self.n_unknowns();
            let mut flow = Unknown {
                inner: PmpFlow {
                    sys: self.sys,
                    tau0: self.tau0,
                    tau: 0.0,
                },
            };
            // Φ0 = ∂y0/∂u: the costates are the first four unknowns, scaled.
            let mut phi0 = vec![0.0; DIM * m];
            for i in 0..4 {
                phi0[(4 + i) * m + i] = self.lambda_scale;
            }
            let dp = vec![0.0; m]; // a_pmin is fixed
            let mut st = self.opts.variational_stepper()?;
            let r = variational::integrate(
                &mut flow,
                &mut st,
                0.0,
                &self.y0(&lam0),
                &phi0,
                &dp,
                &switches,
                std::f64::consts::TAU,
            );
            stats.add_variational(st.stats());
            let s = r?;
            let phi = DMatrix::from_row_slice(DIM, m, &s.phi);
            let mut jac = DMatrix::zeros(m, m);
            let term = self.terminal_gradient() * phi;
            jac.rows_mut(0, 4).copy_from(&term);
            for (k, (y_k, dy_k)) in s.at_switches.iter().enumerate() {
                let (gy, _, gt) = self.sys.indicator_gradient(switches[k], y_k);
                for j in 0..m {
                    jac[(4 + k, j)] = (0..DIM).map(|i| gy[i] * dy_k[i * m + j]).sum::<f64>();
                }
                jac[(4 + k, 4 + k)] += gt;
            }
            Ok(jac)
        })())
    }

    /// Steps on the switches stay a small part of the thinnest segment, however thin, so
    /// that a difference never makes two switches cross.
    fn fd_steps(&self, u: &DVector<f64>, rel: f64) -> Vec<f64> {
        let (_, sw) = self.unpack(u);
        let thin = 1e-3 * shortest_segment(&sw);
        u.iter()
            .enumerate()
            .map(|(j, x)| {
                let h = rel * x.abs().max(1.0);
                if j < 4 {
                    h
                } else {
                    h.min(thin)
                }
            })
            .collect()
    }
}

/// The maximum-principle check of a bang-bang law with switches `switches` from
/// `λ(0) = lam0` (see [`PmpCheck`]).
pub(crate) fn check_law(
    sys: PmpSystem,
    scaled: &Scaled,
    opts: &SolveOptions,
    tau0: u8,
    lam0: &[f64; 4],
    switches: &[f64],
    stats: &mut SolveStats,
) -> Result<PmpCheck, Error> {
    let pb = Problem {
        sys,
        scaled,
        opts,
        tau0,
        lambda_scale: 1.0,
        n_switches: switches.len(),
    };
    let mut probe = Vec::new();
    pb.fly(lam0, switches, stats, Some((PROBES, &mut probe)))?;
    Ok(PmpCheck {
        probes_per_segment: PROBES,
        sign_tol: SIGN_TOL,
        worst_violation: worst(violations(&probe, switches))
            .map(|v| (v.worst.0.to_degrees(), v.worst.1)),
    })
}

/// One converged point of the continuation.
#[derive(Clone)]
struct Point {
    d: f64,
    tau0: u8,
    lam0: [f64; 4],
    switches: Vec<f64>,
}

/// `(d, side)`: the distance of `a` from the nearer end of `[lo, hi]` as a fraction of its
/// width, and whether that end is `a*` (`true`) or `a*/n`.
fn distance(a: f64, lo: f64, hi: f64) -> (f64, bool) {
    let f = (a - lo) / (hi - lo);
    if f > 0.5 {
        (1.0 - f, true)
    } else {
        (f, false)
    }
}

/// Retries a failed `min_on_time` costate solve `failed` of `case` by switch-time
/// shooting, when `a_pmin` lies within [`END_ZONE`] of an end of the interval. `None` when
/// it does not, or when no interior anchor converges. The returned solution's status says
/// whether the switch-time solve converged and passed the maximum-principle check.
pub(crate) fn solve_near_end(
    case: &Case,
    opts: &SolveOptions,
    failed: &Solution,
    work: &mut SolveStats,
) -> Result<Option<Solution>, Error> {
    let mut stats = SolveStats::default();
    let r = near_end(case, opts, failed, &mut stats);
    work.absorb(&stats);
    r
}

/// [`solve_near_end`], counting its work into `stats` as it is done.
fn near_end(
    case: &Case,
    opts: &SolveOptions,
    failed: &Solution,
    stats: &mut SolveStats,
) -> Result<Option<Solution>, Error> {
    if case.problem != ProblemKind::MinOnTime {
        return Ok(None);
    }
    let scaled = Scaled::from_case(case);
    let units = scaled.units;
    let n = case.thrust.n;
    let (lo, hi) = (failed.a_star / n, failed.a_star);
    let a = failed.a_pmin;
    let (d_target, top) = distance(a, lo, hi);
    if d_target.is_nan() || d_target >= END_ZONE || hi <= lo {
        return Ok(None);
    }
    let start = std::time::Instant::now();
    let at = |d: f64| {
        if top {
            hi - d * (hi - lo)
        } else {
            lo + d * (hi - lo)
        }
    };
    let mut base = opts.clone();
    base.a_star_hint = Some(failed.a_star);
    base.warm_start = None;

    // An interior anchor by costate shooting: it fixes the switching structure.
    let mut anchor = None;
    for d in ANCHORS {
        let mut c = case.clone();
        c.thrust.a_pmin_mm_s2 = Some(units.accel_to_mm_s2(at(d)));
        let s = match super::solve_costate(&c, &base) {
            Ok(s) => s,
            Err(f) => {
                // An anchor that cannot be flown: its work counts, the next is tried.
                stats.absorb(&f.stats);
                continue;
            }
        };
        stats.absorb(&s.stats);
        if s.status == Status::Converged && !s.law.switches_rad.is_empty() {
            anchor = Some((d, s));
            break;
        }
    }
    let Some((d_anchor, anchor)) = anchor else {
        return Ok(None);
    };
    let lambda_scale = anchor
        .lambda0
        .iter()
        .fold(0.0_f64, |m, l| m.max(l.abs()))
        .max(1.0);
    let problem_at = |a_pmin: f64, tau0: u8, n_switches: usize| Problem {
        sys: PmpSystem {
            dynamics: scaled.dynamics,
            problem: ProblemKind::MinOnTime,
            om: scaled.om,
            n,
            a_pmin,
            control: Control::Fixed(0.0),
        },
        scaled: &scaled,
        opts,
        tau0,
        lambda_scale,
        n_switches,
    };

    // Continuation in d toward the target, predicting by the secant through the last two
    // points of the current structure. Every converged point is checked against the
    // maximum principle; where S_W − 1 has the wrong sign inside a segment, an arc (or
    // gap) is born there: its two switches are inserted and the point solved again.
    let mut path = vec![Point {
        d: d_anchor,
        tau0: anchor.law.tau0,
        lam0: anchor.lambda0,
        switches: anchor.law.switches_rad.clone(),
    }];
    let mut last_solver = None;
    let mut ratio: f64 = 0.1;
    let mut pending: Option<Point> = None;
    let mut births = 0;
    let mut steps = 0;
    let mut failure: Option<String> = None;
    for _ in 0..80 {
        // `path` always holds a point (the anchor, or the last birth's).
        let Some(here) = path.last().cloned() else {
            break;
        };
        let guess = match pending.take() {
            Some(p) => p,
            None if here.d <= d_target => break,
            None => {
                let d = (here.d * ratio).max(d_target);
                match path.len() {
                    1 => Point { d, ..here.clone() },
                    k => {
                        let prev = &path[k - 2];
                        let w = (d - here.d) / (here.d - prev.d);
                        Point {
                            d,
                            tau0: here.tau0,
                            lam0: std::array::from_fn(|i| {
                                here.lam0[i] + w * (here.lam0[i] - prev.lam0[i])
                            }),
                            switches: here
                                .switches
                                .iter()
                                .zip(&prev.switches)
                                .map(|(h, p)| h + w * (h - p))
                                .collect(),
                        }
                    }
                }
            }
        };
        let rebirth = guess.switches.len() != here.switches.len() || guess.tau0 != here.tau0;
        let pb = problem_at(at(guess.d), guess.tau0, guess.switches.len());
        let u0 = pb.pack(&guess.lam0, &guess.switches);
        // Past the tolerance where that is cheap: a thin arc's position is weakly determined
        // (S_W' at its switches ∝ its width), and every digit of the residual pins it.
        // A guess whose switches cross (an arc predicted to vanish) cannot even be flown:
        // that is a failed step like any other.
        let gn = GaussNewton {
            tol: 1e-3 * opts.tol_residual,
            rank_rtol: opts.rank_rtol,
            max_iterations: 12,
            jacobian: opts.switch_time_jacobian,
            fd_step: opts.fd_step,
        };
        let run = solve_problem(&pb, u0, &gn, stats).ok();
        steps += 1;
        let run = run.filter(|r| r.residual_norm <= opts.tol_residual);
        let probed = run.and_then(|run| {
            let (lam0, switches) = pb.unpack(&run.unknowns);
            let mut probe = Vec::new();
            let flown = pb.fly(&lam0, &switches, stats, Some((PROBES, &mut probe)));
            flown.ok().map(|_| (run.rank, lam0, switches, probe))
        });
        let Some((solver, lam0, switches, probe)) = probed else {
            // A shorter step from the last good point (a failed birth too: closer to
            // where the new arc appears it is thinner and its guess better); give up when
            // the steps get too short to make progress.
            ratio = ratio.sqrt();
            if ratio > 0.95 {
                failure = Some(if rebirth {
                    format!(
                        "no structure with {} switches converged near {:.3e} of the interval",
                        guess.switches.len(),
                        guess.d
                    )
                } else {
                    format!("steps too short at {:.3e} of the interval", here.d)
                });
                break;
            }
            continue;
        };
        let found = violations(&probe, &switches);
        if found.is_empty() {
            let point = Point {
                d: guess.d,
                tau0: guess.tau0,
                lam0,
                switches,
            };
            if rebirth {
                births += 1;
                path = vec![point];
            } else {
                path.push(point);
                ratio = (ratio * 0.5).max(0.1);
            }
            last_solver = Some(solver);
        } else if births < MAX_BIRTHS {
            let (tau0, switches) = insert_all(guess.tau0, &switches, &found);
            pending = Some(Point {
                d: guess.d,
                tau0,
                lam0,
                switches,
            });
        } else if let Some(v) = worst(found) {
            failure = Some(format!(
                "S_W − 1 = {:.3e} at ν = {:.6} deg has the wrong sign after {births} arc births",
                v.worst.1,
                v.worst.0.to_degrees()
            ));
            break;
        }
    }
    let Some(last) = path.last().cloned() else {
        return Ok(None);
    };
    let reached = last.d <= d_target && failure.is_none();
    let (tau0, lam0, switches) = (last.tau0, last.lam0, last.switches);
    let pb = problem_at(a, tau0, switches.len());
    let mut probe = Vec::new();
    let flown = pb.fly(&lam0, &switches, stats, Some((PROBES, &mut probe)));
    let residual = match &flown {
        Ok(p) => pb.residual(p),
        Err(_) => DVector::from_element(4 + switches.len(), f64::NAN),
    };
    let residual_norm = residual.norm();
    let status = if let Some(why) = failure.filter(|_| !reached) {
        Status::NotConverged(format!(
            "switch-time continuation from {d_anchor} of the interval stopped at {:.3e}, short of the target {d_target:.3e}: {why} (costate shooting had failed: {})",
            last.d,
            failed.status.label()
        ))
    } else if residual_norm.is_nan() || residual_norm > opts.tol_residual {
        Status::NotConverged(format!(
            "switch-time shooting: residual norm {residual_norm:.3e} above {:.1e}",
            opts.tol_residual
        ))
    } else {
        Status::Converged
    };
    let check = PmpCheck {
        probes_per_segment: PROBES,
        sign_tol: SIGN_TOL,
        worst_violation: worst(violations(&probe, &switches))
            .map(|v| (v.worst.0.to_degrees(), v.worst.1)),
    };
    let law = SwitchingLaw {
        tau0,
        switches_rad: switches.clone(),
    };
    let flight = super::reflight(&scaled, opts, Spsd { n, a_pmin: a }, &law, stats)?;
    let status = super::judge(status, &flight, &check, opts);
    let mut own = *stats;
    own.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let on = law.on_fraction();
    Ok(Some(Solution {
        status,
        problem: ProblemKind::MinOnTime,
        dynamics: scaled.dynamics,
        n,
        a_pmin: a,
        a_pmin_mm_s2: units.accel_to_mm_s2(a),
        lambda0: lam0,
        law: SwitchingLawOut {
            tau0,
            switches_rad: switches,
        },
        j: -on * std::f64::consts::TAU,
        residual: residual.iter().copied().collect(),
        residual_norm,
        pmp_check: check,
        jacobian_rank: last_solver.as_ref().map_or(0, |s| s.rank),
        jacobian_size: 4 + law.switches_rad.len(),
        singular_values: last_solver.map_or_else(Vec::new, |s| s.singular_values),
        flight,
        admissible_mm_s2: failed.admissible_mm_s2,
        a_star: failed.a_star,
        fallback: Some(super::Fallback::SwitchTime),
        jacobian: opts.switch_time_jacobian,
        method: format!(
            "switch-time shooting with the S_W = 1 conditions ({} Jacobian), continued in {steps} solves ({births} arc births) from {d_anchor} to {d_target:.3e} of the interval from {} (the costate shooting failed: {})",
            match opts.switch_time_jacobian {
                JacobianKind::Variational => "exact variational",
                JacobianKind::Forward => "forward-difference",
                JacobianKind::Central => "central-difference",
            },
            if top { "a*" } else { "a*/n" },
            failed.status.label()
        ),
        stats: own,
    }))
}

#[cfg(test)]
#[path = "switch_time_tests.rs"]
mod tests;
