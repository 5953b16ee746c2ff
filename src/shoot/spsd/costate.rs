//! Costate shooting for the SPSD problems: the bang-bang flight of the state–costate
//! system with the switching function as an integrator event ([`fly_bang`]), the
//! [`CostateProblem`] it defines, and [`solve_costate`].

use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use super::super::problem::{solve_problem, ShootingProblem, Shot};
use super::super::variational::{self, Flow};
use super::super::{
    linear, Failed, ShootError, Solution, SolveOptions, SolveStats, SwitchingLawOut, WarmStart,
};
use super::{a_star, pmp_check, terminal_conditions};
use crate::case::{Case, ProblemKind};
use crate::error::{CaseError, Error};
use crate::ocp::pmp::{Control, PmpSystem, DIM};
use crate::ode::{drive, Action, Plan, Stats, Stepper};
use crate::propagate::{Scaled, SwitchingLaw};
use crate::thrust::Spsd;

/// A bang-bang flight of the state–costate system.
#[derive(Debug, Clone)]
pub(crate) struct BangFlight {
    pub(crate) y_f: [f64; DIM],
    pub(crate) tau0: u8,
    pub(crate) switches: Vec<f64>,
}

/// One point of a sampled solution (for plots and tables).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    pub nu_deg: f64,
    pub tau: f64,
    pub a_over_a0: f64,
    pub e_over_e0: f64,
    pub omega_deg: f64,
    pub delta_deg: f64,
    pub omega_minus_delta_deg: f64,
    /// Switching function `S_W` (eq 19); τ = 1 where it exceeds `threshold`
    /// (for max a_pmin, where it is below).
    pub s_w: f64,
    pub threshold: f64,
}

/// Flies the bang-bang state–costate system from `λ(0) = lam0`, switching at the located
/// roots of the switching function. With `samples = Some((grid, out))`, the solution is
/// sampled on the increasing `ν` grid (rad) with dense output.
pub(crate) fn fly_bang(
    mut sys: PmpSystem,
    scaled: &Scaled,
    opts: &SolveOptions,
    lam0: [f64; 4],
    samples: Option<(&[f64], &mut Vec<Sample>)>,
) -> (Result<BangFlight, Error>, Option<Stats>) {
    if sys.a_pmin.is_nan() || sys.a_pmin <= 0.0 || !lam0.iter().all(|l| l.is_finite()) {
        let e = if sys.a_pmin.is_nan() || sys.a_pmin <= 0.0 {
            ShootError::Unphysical {
                what: "a_pmin",
                value: sys.a_pmin,
            }
        } else {
            ShootError::Unphysical {
                what: "initial costate",
                value: lam0.iter().fold(0.0, |m: f64, l| m.max(l.abs())),
            }
        };
        return (Err(e.into()), None);
    }
    let mut y0 = [0.0; DIM];
    y0[..4].copy_from_slice(&scaled.x0());
    y0[4..8].copy_from_slice(&lam0);
    y0[8] = 1.0; // λ_ap(ν0) = 1, eq (20)
    let tau0 = u8::from(sys.switch_indicator(0.0, &y0) > 0.0);
    sys.control = Control::Bang(tau0);
    let mut st = match opts.stepper() {
        Ok(s) => s,
        Err(e) => return (Err(e), None),
    };
    let plan = Plan {
        breaks: &[],
        keep_dense: samples.is_some(),
    };
    // Each located root of the switch indicator flips τ and restarts the stepper there.
    let mut switches = Vec::new();
    let mut chattering = false;
    let out = drive(
        &mut st,
        &mut sys,
        0.0,
        &y0,
        std::f64::consts::TAU,
        plan,
        |sys, _, nu, _| {
            switches.push(nu);
            if switches.len() > opts.max_switches {
                chattering = true;
                return Action::Stop;
            }
            let Control::Bang(tau) = sys.control else {
                unreachable!("a bang-bang flight keeps a bang-bang control")
            };
            sys.control = Control::Bang(1 - tau);
            Action::Jump
        },
        |_, _, _, _| Action::Continue,
    );
    let (tr, stats) = match out {
        Ok(tr) => {
            let stats = tr.stats;
            (tr, stats)
        }
        Err(e) => {
            let stats = st.stats();
            return (Err(e.into()), Some(stats));
        }
    };
    if chattering {
        let e = ShootError::Chattering {
            max: opts.max_switches,
        };
        return (Err(e.into()), Some(stats));
    }
    if let Some((grid, out)) = samples {
        // Read back from the dense output; on a switch the segment before it (τ flips
        // after the root).
        let threshold = if sys.problem == ProblemKind::MinOnTime {
            1.0
        } else {
            0.0
        };
        let mut buf = [0.0; DIM];
        for &nu in grid {
            // A grid end that rounds past 2π reads the final state.
            if let Err(e) = tr.eval(nu.min(tr.t_final), &mut buf) {
                return (Err(e.into()), Some(stats));
            }
            let flips = switches.iter().filter(|&&s| s < nu).count();
            sys.control = Control::Bang(if flips % 2 == 0 { tau0 } else { 1 - tau0 });
            let delta = scaled.om * buf[3];
            out.push(Sample {
                nu_deg: nu.to_degrees(),
                tau: sys.tau(nu, &buf),
                a_over_a0: buf[0],
                e_over_e0: buf[1] / scaled.e0,
                omega_deg: buf[2].to_degrees(),
                delta_deg: delta.to_degrees(),
                omega_minus_delta_deg: (buf[2] - delta).to_degrees(),
                s_w: sys.switching_function(nu, &buf),
                threshold,
            });
        }
    }
    let mut y_f = [0.0; DIM];
    y_f.copy_from_slice(&tr.y_final);
    let flight = BangFlight {
        y_f,
        tau0,
        switches,
    };
    (Ok(flight), Some(stats))
}

/// Samples a solved law on `n_points` values of `ν` over `[0, 2π]`, including the
/// switching function: the Figs 7–9 of seed 002.
pub fn sample(case: &Case, sol: &Solution, n_points: usize) -> Result<Vec<Sample>, Error> {
    let scaled = Scaled::from_case(case);
    let opts = SolveOptions::from_settings(&case.solver);
    let sys = PmpSystem {
        dynamics: scaled.dynamics,
        problem: sol.problem,
        om: scaled.om,
        n: sol.n,
        a_pmin: sol.a_pmin,
        control: Control::Bang(0),
    };
    let m = n_points.max(2);
    let grid: Vec<f64> = (0..m)
        .map(|j| std::f64::consts::TAU * j as f64 / (m - 1) as f64)
        .collect();
    let mut out = Vec::with_capacity(m);
    let (r, _) = fly_bang(sys, &scaled, &opts, sol.lambda0, Some((&grid, &mut out)));
    r?;
    Ok(out)
}
/// The costate shooting of one SPSD problem: unknowns `λ(0)` (and `a_pmin` for min/max
/// a_pmin), scaled; residuals eq (14) and the transversality conditions of eq (20).
pub(crate) struct CostateProblem<'a> {
    pub(crate) base: PmpSystem,
    pub(crate) scaled: &'a Scaled,
    pub(crate) opts: &'a SolveOptions,
    /// Scale of each unknown: `z = u ⊙ scale`.
    pub(crate) scale: Vec<f64>,
    /// Scale of the costate transversality residual.
    pub(crate) lambda_scale: f64,
}

impl CostateProblem<'_> {
    fn with_a(&self) -> bool {
        self.base.problem != ProblemKind::MinOnTime
    }

    pub(crate) fn unpack(&self, u: &DVector<f64>) -> ([f64; 4], f64) {
        let z: Vec<f64> = u.iter().zip(&self.scale).map(|(a, b)| a * b).collect();
        let a = if self.with_a() {
            z[4]
        } else {
            self.base.a_pmin
        };
        ([z[0], z[1], z[2], z[3]], a)
    }

    fn fly(
        &self,
        lam0: [f64; 4],
        a_pmin: f64,
        stats: &mut SolveStats,
    ) -> Result<BangFlight, Error> {
        let mut sys = self.base;
        sys.a_pmin = a_pmin;
        let (result, st) = fly_bang(sys, self.scaled, self.opts, lam0, None);
        if let Some(st) = st {
            stats.add(st);
        }
        result
    }

    fn residual_of(&self, f: &BangFlight) -> DVector<f64> {
        let y = &f.y_f;
        let mut r = terminal_conditions(self.scaled, y, self.lambda_scale);
        if self.with_a() {
            r.push(y[8] + 1.0); // λ_ap(ν_f) = −1, eq (20)
        }
        DVector::from_vec(r)
    }

    /// `∂r/∂y_f` of [`Self::residual_of`] (rows: residuals, columns: `y`).
    fn residual_gradient(&self) -> DMatrix<f64> {
        let rows = if self.with_a() { 5 } else { 4 };
        let mut g = DMatrix::zeros(rows, DIM);
        g[(0, 0)] = 1.0;
        g[(1, 1)] = 1.0;
        g[(2, 2)] = 1.0;
        g[(2, 3)] = -self.scaled.om;
        g[(3, 7)] = 1.0 / self.lambda_scale;
        g[(3, 6)] = self.scaled.om / self.lambda_scale;
        if self.with_a() {
            g[(4, 8)] = 1.0;
        }
        g
    }
}

/// The state–costate system with `τ` prescribed per segment, for the variational
/// equations; parameter `p = [a_pmin]`. Shared by every SPSD shooting problem (the
/// design-orbit solve here and the mission's re-solve from an osculating state).
pub(crate) struct PmpFlow {
    pub(crate) sys: PmpSystem,
    pub(crate) tau0: u8,
    pub(crate) tau: f64,
}

impl Flow for PmpFlow {
    fn dim(&self) -> usize {
        DIM
    }
    fn n_params(&self) -> usize {
        1
    }
    fn set_segment(&mut self, k: usize) {
        let t = if k.is_multiple_of(2) {
            self.tau0
        } else {
            1 - self.tau0
        };
        self.tau = f64::from(t);
        self.sys.control = Control::Fixed(self.tau);
    }
    fn rhs_jacobian(&self, t: f64, y: &[f64], f: &mut [f64], jy: &mut [f64], jp: &mut [f64]) {
        let mut j = [[0.0; DIM]; DIM];
        let mut p = [0.0; DIM];
        self.sys.rhs_jacobian(t, y, self.tau, f, &mut j, &mut p);
        for (i, row) in j.iter().enumerate() {
            jy[i * DIM..(i + 1) * DIM].copy_from_slice(row);
        }
        jp.copy_from_slice(&p);
    }
    fn switch_gradient(&self, _k: usize, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
        let (gy, gp, gt) = self.sys.indicator_gradient(t, y);
        (gy.to_vec(), vec![gp], gt)
    }
}

impl ShootingProblem for CostateProblem<'_> {
    type Flown = BangFlight;

    fn n_unknowns(&self) -> usize {
        self.scale.len()
    }

    fn flight(&self, u: &DVector<f64>, stats: &mut SolveStats) -> Result<Shot<BangFlight>, Error> {
        let (lam0, a) = self.unpack(u);
        let f = self.fly(lam0, a, stats)?;
        Ok(Shot {
            residual: self.residual_of(&f),
            structure: f.switches.len(),
            flown: f,
        })
    }

    /// The variational equations of the 9-state system along the switches of `at`, with
    /// the saltation terms there: one integration of the 9 × (1 + m) augmented system.
    fn variational_jacobian(
        &self,
        u: &DVector<f64>,
        at: &Shot<BangFlight>,
        stats: &mut SolveStats,
    ) -> Option<Result<DMatrix<f64>, Error>> {
        Some((|| {
            let (lam0, a) = self.unpack(u);
            let m = self.scale.len();
            let mut sys = self.base;
            sys.a_pmin = a;
            let mut flow = PmpFlow {
                sys,
                tau0: at.flown.tau0,
                tau: 0.0,
            };
            let mut y0 = [0.0; DIM];
            y0[..4].copy_from_slice(&self.scaled.x0());
            y0[4..8].copy_from_slice(&lam0);
            y0[8] = 1.0;
            // Φ0 = ∂y0/∂u: the costates are the first four unknowns.
            let mut phi0 = vec![0.0; DIM * m];
            for i in 0..4 {
                phi0[(4 + i) * m + i] = self.scale[i];
            }
            // P = ∂a_pmin/∂u.
            let mut dp = vec![0.0; m];
            if self.with_a() {
                dp[4] = self.scale[4];
            }
            let mut st = self.opts.variational_stepper()?;
            let s = variational::integrate(
                &mut flow,
                &mut st,
                0.0,
                &y0,
                &phi0,
                &dp,
                &at.flown.switches,
                std::f64::consts::TAU,
            )?;
            stats.add_variational(s.stats);
            let phi = DMatrix::from_row_slice(DIM, m, &s.phi);
            Ok(self.residual_gradient() * phi)
        })())
    }
}

/// The exact (variational) and the central-difference shooting Jacobian of a case's
/// costate shooting at `λ(0) = lambda0` (and `a_pmin`, L/T², for min/max a_pmin), in the
/// scaled unknowns the solver uses: the cross-check of the two Jacobian paths.
///
/// # Errors
/// As [`solve_costate`]; a flight that cannot be flown.
pub fn jacobians_at(
    case: &Case,
    opts: &SolveOptions,
    lambda0: [f64; 4],
    a_pmin: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), Error> {
    let scaled = Scaled::from_case(case);
    let lambda_scale = lambda0.iter().fold(0.0_f64, |m, l| m.max(l.abs())).max(1.0);
    let mut scale = vec![lambda_scale; 4];
    if case.problem != ProblemKind::MinOnTime {
        scale.push(a_pmin.abs().max(1e-12));
    }
    let pb = CostateProblem {
        base: PmpSystem {
            dynamics: scaled.dynamics,
            problem: case.problem,
            om: scaled.om,
            n: case.thrust.n,
            a_pmin,
            control: Control::Bang(0),
        },
        scaled: &scaled,
        opts,
        scale: scale.clone(),
        lambda_scale,
    };
    let mut u: Vec<f64> = lambda0.iter().map(|l| l / lambda_scale).collect();
    if scale.len() == 5 {
        u.push(1.0);
    }
    let u = DVector::from_vec(u);
    let mut stats = SolveStats::default();
    let base = pb.flight(&u, &mut stats)?;
    let exact = pb
        .variational_jacobian(&u, &base, &mut stats)
        .ok_or(ShootError::Solver("no variational Jacobian".into()))??;
    let steps = pb.fd_steps(&u, 1e-5);
    let fd = super::super::newton::fd_jacobian_steps(
        |v| {
            let mut st = SolveStats::default();
            pb.flight(v, &mut st)
                .map(|s| s.residual)
                .map_err(argmin::core::Error::from)
        },
        &u,
        &base.residual,
        &steps,
        true,
    )
    .map_err(super::super::problem::from_argmin)?;
    Ok((exact, fd))
}
/// `x` with `digits` significant digits in positional notation.
fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let after = (digits - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.after$}")
}

/// The reference sensitivities of the linearised cold start about the constant thrust
/// `a_ref` (L/T²), with the options' integrator and grid.
/// Its integration work is added to `stats`, whether it succeeds or not.
fn reference_sensitivity(
    scaled: &Scaled,
    opts: &SolveOptions,
    a_ref: f64,
    stats: &mut SolveStats,
) -> Result<linear::Sensitivity, Error> {
    let mut st = opts.stepper()?;
    let r = linear::sensitivity(
        &mut st,
        scaled.dynamics,
        scaled.e0,
        scaled.om,
        a_ref,
        opts.n_grid,
    );
    stats.add(st.stats());
    r
}

/// The linearised cold start's reference sensitivities of `case`'s orbit about the
/// constant thrust `a_star` (L/T², the `a*` of [`super::a_star`]), for
/// [`SolveOptions::sensitivity_hint`]: every cold start of a sweep over `n` and `a_pmin`
/// on this orbit with these options computes exactly these. Their work is in
/// [`linear::Sensitivity::stats`].
///
/// # Errors
/// A `steered_sail` case (no switching law); integration failures.
pub fn cold_start_sensitivity(
    case: &Case,
    opts: &SolveOptions,
    a_star: f64,
) -> Result<linear::Sensitivity, Error> {
    let case = case
        .spsd_equivalent()
        .ok_or_else(|| CaseError::invalid("thrust.model", "a steered_sail has no switching law"))?;
    reference_sensitivity(
        &Scaled::from_case(&case),
        opts,
        a_star,
        &mut SolveStats::default(),
    )
}

/// Costate shooting alone (see [`solve_with`]): the solution with its work, or the error
/// that stopped it with the work done before it.
pub(crate) fn solve_costate(case: &Case, opts: &SolveOptions) -> Result<Solution, Failed> {
    let start = Instant::now();
    let mut stats = SolveStats::default();
    match costate_attempt(case, opts, &mut stats) {
        Ok(mut s) => {
            stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
            s.stats = stats;
            Ok(s)
        }
        Err(e) => Err(Failed::after(e, &stats, start)),
    }
}

/// [`solve_costate`] counting its work into `stats` as it goes (so that an error keeps it).
fn costate_attempt(
    case: &Case,
    opts: &SolveOptions,
    stats: &mut SolveStats,
) -> Result<Solution, Error> {
    let case = &case.spsd_equivalent().ok_or_else(|| {
        CaseError::invalid(
            "thrust.model",
            "a steered_sail has no switching law: only problem = \"min_a_c\" is solved for it (by `smartdust solve`)",
        )
    })?;
    let scaled = Scaled::from_case(case);
    let units = scaled.units;
    let n = case.thrust.n;
    let kind = case.problem;
    let a_star_v = match opts.a_star_hint {
        Some(a) => a,
        None => a_star(&scaled, opts, stats)?.a_star,
    };
    let interval = [
        units.accel_to_mm_s2(a_star_v / n),
        units.accel_to_mm_s2(a_star_v),
    ];
    let a_case = case.thrust.a_pmin_mm_s2.map(|a| units.accel_from_mm_s2(a));
    let (a_fixed, a_ref) = match kind {
        ProblemKind::MinOnTime => {
            let a = a_case.ok_or_else(|| {
                CaseError::invalid("thrust.a_pmin_mm_s2", "missing: required for min_on_time")
            })?;
            // The value as given (not round-tripped through canonical units).
            let mm = case.thrust.a_pmin_mm_s2.unwrap_or(f64::NAN);
            if !(interval[0]..=interval[1]).contains(&mm) {
                return Err(CaseError::bounds(
                    "thrust.a_pmin_mm_s2",
                    mm,
                    format!(
                        "inside the admissible interval [a*/n, a*] = [{}, {}] mm/s² of eq (23) for n = {n} on this orbit",
                        significant(interval[0], 9),
                        significant(interval[1], 9)
                    ),
                )
                .into());
            }
            (a, a_star_v)
        }
        ProblemKind::MinAPmin | ProblemKind::MinAC => (a_star_v / n, a_star_v),
        ProblemKind::MaxAPmin => (a_star_v, a_star_v),
    };
    let mut cold_note = String::new();
    let guess = match opts.warm_start {
        Some(w) => WarmStart {
            lambda0: w.lambda0,
            a_pmin: if kind == ProblemKind::MinOnTime {
                a_fixed
            } else {
                w.a_pmin
            },
        },
        None => {
            // Cold start: linearise about the constant thrust a* (which meets ψ₃ already).
            // The reference sensitivities are the same for every n and a_pmin of an
            // orbit: a sweep hands them in.
            let computed;
            let sens = match opts.sensitivity_hint.as_deref() {
                Some(s) if s.a_ref == a_ref && s.nu.len() == opts.n_grid => s,
                _ => {
                    computed = reference_sensitivity(&scaled, opts, a_ref, stats)?;
                    &computed
                }
            };
            let g = linear::solve_linear(sens, kind, n, a_fixed)?;
            stats.linear_newton_iterations += g.newton_iterations;
            if !g.converged() {
                // Not fatal (the exact shooting corrects it), but said.
                cold_note = format!(
                    " (the linearised conditions were left at residual {:.3e}{})",
                    g.residual,
                    if g.line_search_failures > 0 {
                        format!(", {} failed line searches", g.line_search_failures)
                    } else {
                        String::new()
                    }
                );
            }
            WarmStart {
                lambda0: g.lambda0,
                // For min/max a_pmin the case's value, if it gives one, is the first guess
                // of the unknown (the linearised start's own is a*/n or a*).
                a_pmin: match (kind, a_case) {
                    (ProblemKind::MinAPmin | ProblemKind::MaxAPmin, Some(a)) => a,
                    _ => g.a_pmin,
                },
            }
        }
    };
    let lambda_scale = guess
        .lambda0
        .iter()
        .fold(0.0_f64, |m, l| m.max(l.abs()))
        .max(1.0);
    let mut scale = vec![lambda_scale; 4];
    let with_a = kind != ProblemKind::MinOnTime;
    if with_a {
        scale.push(guess.a_pmin.abs().max(1e-12));
    }
    let problem = CostateProblem {
        base: PmpSystem {
            dynamics: scaled.dynamics,
            problem: kind,
            om: scaled.om,
            n,
            a_pmin: a_fixed,
            control: Control::Bang(0),
        },
        scaled: &scaled,
        opts,
        scale: scale.clone(),
        lambda_scale,
    };
    let mut u0: Vec<f64> = guess.lambda0.iter().map(|l| l / lambda_scale).collect();
    if with_a {
        u0.push(1.0);
    }
    let solved = solve_problem(&problem, DVector::from_vec(u0), &opts.gauss_newton(), stats)?;
    let (lam0, a_pmin) = problem.unpack(&solved.unknowns);
    let bang = solved.shot.flown;
    let residual = solved.shot.residual;
    let residual_norm = solved.residual_norm;
    let law = SwitchingLaw {
        tau0: bang.tau0,
        switches_rad: bang.switches.clone(),
    };
    // The maximum principle on probes between the switches, and the law flown again with
    // the state alone (max|ω − δ|, t_f, and the terminal conditions it really meets).
    let mut sys = problem.base;
    sys.a_pmin = a_pmin;
    let check = pmp_check(sys, &scaled, opts, bang.tau0, &lam0, &bang.switches, stats)?;
    let flight = super::reflight(&scaled, opts, Spsd { n, a_pmin }, &law, stats)?;
    let status = super::judge(solved.status, &flight, &check, opts);
    let a_mm = units.accel_to_mm_s2(a_pmin);
    let j = match kind {
        ProblemKind::MinOnTime => 0.0 - law.on_fraction() * std::f64::consts::TAU,
        _ => -a_mm,
    };
    Ok(Solution {
        status,
        problem: kind,
        dynamics: scaled.dynamics,
        n,
        a_pmin,
        a_pmin_mm_s2: a_mm,
        lambda0: lam0,
        law: SwitchingLawOut {
            tau0: bang.tau0,
            switches_rad: bang.switches,
        },
        j,
        residual: residual.iter().copied().collect(),
        residual_norm,
        jacobian_rank: solved.rank.rank,
        jacobian_size: solved.rank.size,
        singular_values: solved.rank.singular_values,
        flight,
        pmp_check: check,
        admissible_mm_s2: Some(interval),
        a_star: a_star_v,
        fallback: None,
        jacobian: opts.jacobian,
        method: format!(
            "costate shooting from the {} start{cold_note}",
            if opts.warm_start.is_some() {
                "warm"
            } else {
                "linearised cold"
            }
        ),
        stats: *stats,
    })
}
