//! A minimum-norm Gauss–Newton solver with backtracking line search, on argmin's
//! [`Solver`] framework.
//!
//! Each iteration takes the step `δ = −J⁺ r` with the pseudo-inverse from a truncated SVD
//! (singular values below `rank_rtol · σ_max` dropped), so a rank-deficient shooting
//! Jacobian — the min a_pmin problem has a one- or two-parameter family of costates that
//! give the same trajectory — still gets the smallest correction that fixes the residual.
//! Convergence is judged by the residual norm against our own tolerance, never by argmin's
//! cost-change stop.

use argmin::core::{
    Error as ArgminError, Executor, IterState, Jacobian, Operator, Problem, Solver, State,
    TerminationReason, TerminationStatus, KV,
};
use nalgebra::{DMatrix, DVector};

pub type GnState = IterState<DVector<f64>, (), DMatrix<f64>, (), DVector<f64>, f64>;

/// An operator whose evaluations have a discrete structure (here: the number of control
/// switches). The line search first looks for a decrease that keeps the structure of the
/// current iterate, because a full Gauss–Newton step from a rough guess can delete a thin
/// on-arc, after which the arc cannot come back (the residual no longer depends on it).
pub trait Structured {
    /// Structure of the most recent evaluation.
    fn last_structure(&self) -> usize;
    /// Switches to a more accurate (costlier) Jacobian; false if there is none.
    fn refine_jacobian(&self) -> bool;
    /// Called as each iteration begins, so that an operator counting the work counts
    /// the iterations of a run that argmin aborts with an error too (argmin returns no
    /// state then).
    fn iteration_begins(&self) {}
}

/// Minimum-norm Gauss–Newton with backtracking on `‖r‖`.
#[derive(Debug, Clone)]
pub struct MinNormGaussNewton {
    /// Stop when `‖r‖ ≤ tol`.
    pub tol: f64,
    /// Relative singular-value cut for the numerical rank.
    pub rank_rtol: f64,
    /// Numerical rank of the last Jacobian, counted at [`Self::rank_cut`].
    pub rank: usize,
    /// The relative singular-value cut of the last step taken (the rank is counted at
    /// the cut the step used; `rank_rtol` when no step was taken).
    pub rank_cut: f64,
    /// Singular values of the last Jacobian.
    pub singular_values: Vec<f64>,
    stalled: Option<String>,
}

impl MinNormGaussNewton {
    pub fn new(tol: f64, rank_rtol: f64) -> Self {
        Self {
            tol,
            rank_rtol,
            rank: 0,
            rank_cut: rank_rtol,
            singular_values: Vec::new(),
            stalled: None,
        }
    }

    /// Records the rank (at `rank_rtol`) and singular values of `jac` without a step.
    pub fn record_rank(&mut self, jac: &DMatrix<f64>) {
        let sv = jac.clone().svd(false, false).singular_values;
        let smax = sv.max();
        self.rank = sv.iter().filter(|&&s| s > self.rank_rtol * smax).count();
        self.rank_cut = self.rank_rtol;
        self.singular_values = sv.iter().copied().collect();
    }
}

impl<O> Solver<O, GnState> for MinNormGaussNewton
where
    O: Operator<Param = DVector<f64>, Output = DVector<f64>>
        + Jacobian<Param = DVector<f64>, Jacobian = DMatrix<f64>>
        + Structured,
{
    fn name(&self) -> &str {
        "minimum-norm Gauss-Newton"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: GnState,
    ) -> Result<(GnState, Option<KV>), ArgminError> {
        let p = state
            .take_param()
            .ok_or_else(|| ArgminError::msg("MinNormGaussNewton needs an initial parameter"))?;
        let r = problem.apply(&p)?;
        let c = r.norm();
        Ok((state.param(p).residuals(r).cost(c), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: GnState,
    ) -> Result<(GnState, Option<KV>), ArgminError> {
        let p = state
            .get_param()
            .ok_or_else(|| ArgminError::msg("param not set"))?
            .clone();
        let r = state
            .get_residuals()
            .ok_or_else(|| ArgminError::msg("residuals not set"))?
            .clone();
        let r_norm = r.norm();
        if let Some(o) = problem.problem.as_ref() {
            o.iteration_begins();
        }
        // Structure of the current iterate (apply is cached for the base point).
        problem.apply(&p)?;
        let structure = |problem: &Problem<O>| problem.problem.as_ref().map(|o| o.last_structure());
        let s0 = structure(problem);
        let mut jac = problem.jacobian(&p)?;
        for attempt in 0..2 {
            let svd = jac.clone().svd(true, true);
            let smax = svd.singular_values.max();
            self.rank = svd
                .singular_values
                .iter()
                .filter(|&&s| s > self.rank_rtol * smax)
                .count();
            self.rank_cut = self.rank_rtol;
            self.singular_values = svd.singular_values.iter().copied().collect();
            // Steps from the numerical rank first; if none decreases ‖r‖, admit smaller
            // singular values (an ill-conditioned but full-rank Jacobian near a change of
            // the switching structure needs them).
            let mut last_rank = usize::MAX;
            for cut_rel in [self.rank_rtol, self.rank_rtol * 1e-3, self.rank_rtol * 1e-6] {
                let cut = cut_rel * smax;
                let rank = svd.singular_values.iter().filter(|&&s| s > cut).count();
                if rank == last_rank {
                    continue;
                }
                last_rank = rank;
                let step = svd.solve(&(-&r), cut).map_err(ArgminError::msg)?;
                // Pass 0 keeps the switching structure; pass 1 accepts any decrease.
                for pass in 0..2 {
                    let mut t = 1.0;
                    for _ in 0..12 {
                        let trial = &p + &step * t;
                        // A failed flight (e.g. chattering) counts as a rejected trial.
                        if let Ok(rt) = problem.apply(&trial) {
                            let c = rt.norm();
                            let same = pass == 1 || structure(problem) == s0;
                            if same && c.is_finite() && c < (1.0 - 1e-4 * t) * r_norm {
                                // The rank reported is the one this step was taken at.
                                self.rank = rank;
                                self.rank_cut = cut_rel;
                                return Ok((state.param(trial).residuals(rt).cost(c), None));
                            }
                        }
                        t *= 0.5;
                    }
                }
            }
            // No decrease: near a tangency of the switching function the forward-difference
            // Jacobian can be too coarse; retry once with the refined one.
            let refined = attempt == 0
                && problem
                    .problem
                    .as_ref()
                    .is_some_and(|o| o.refine_jacobian());
            if !refined {
                break;
            }
            jac = problem.jacobian(&p)?;
        }
        self.stalled = Some(format!(
            "line search failed: no decrease of the residual norm {r_norm:.3e} along the Gauss-Newton direction"
        ));
        let c = r_norm;
        Ok((state.param(p).residuals(r).cost(c), None))
    }

    fn terminate(&mut self, state: &GnState) -> TerminationStatus {
        if state.get_cost() <= self.tol {
            return TerminationStatus::Terminated(TerminationReason::SolverConverged);
        }
        if let Some(why) = &self.stalled {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(why.clone()));
        }
        TerminationStatus::NotTerminated
    }
}

/// What a Gauss–Newton run leaves: the operator (with its counters), the best iterate,
/// the solver (rank, singular values), iterations and why it stopped.
pub struct Run<O> {
    pub op: O,
    pub best: DVector<f64>,
    pub solver: MinNormGaussNewton,
    pub iterations: u64,
    pub termination: Option<TerminationReason>,
}

/// Runs [`MinNormGaussNewton`] on `op` from `u0` through argmin's executor.
pub fn run<O>(
    op: O,
    u0: DVector<f64>,
    tol: f64,
    rank_rtol: f64,
    max_iterations: u64,
) -> Result<Run<O>, crate::error::Error>
where
    O: Operator<Param = DVector<f64>, Output = DVector<f64>>
        + Jacobian<Param = DVector<f64>, Jacobian = DMatrix<f64>>
        + Structured,
{
    use super::ShootError;
    let res = Executor::new(op, MinNormGaussNewton::new(tol, rank_rtol))
        .configure(|s| s.param(u0).max_iters(max_iterations))
        .run()
        .map_err(super::problem::from_argmin)?;
    let termination = res.state.get_termination_reason().cloned();
    let iterations = res.state.get_iter();
    let best = res
        .state
        .get_best_param()
        .or(res.state.get_param())
        .cloned()
        .ok_or_else(|| ShootError::Solver("no parameter after shooting".into()))?;
    let op = res
        .problem
        .problem
        .ok_or_else(|| ShootError::Solver("argmin lost the shooting operator".into()))?;
    Ok(Run {
        op,
        best,
        solver: res.solver,
        iterations,
        termination,
    })
}

/// Converged when `residual_norm ≤ tol` — our test, whatever argmin's stop was; otherwise
/// why not, with the residual norm.
pub fn status(
    residual_norm: f64,
    tol: f64,
    termination: Option<&TerminationReason>,
    iterations: u64,
) -> super::Status {
    if residual_norm <= tol {
        return super::Status::Converged;
    }
    super::Status::NotConverged(match termination {
        Some(TerminationReason::SolverExit(why)) => {
            format!("{why} (residual norm {residual_norm:.3e})")
        }
        Some(TerminationReason::MaxItersReached) => format!(
            "{iterations} iterations without reaching residual norm {tol:.1e} (residual norm {residual_norm:.3e})"
        ),
        other => format!("{other:?} (residual norm {residual_norm:.3e})"),
    })
}

/// Finite-difference Jacobian of `apply` at `u` with relative step `step` (floor 1 on
/// `|u_j|`), forward or central, given `r0 = apply(u)`. Each column costs one flight
/// (two when central); the switches inside the flights are located exactly, so the
/// differences are of smooth functions.
pub fn fd_jacobian(
    apply: impl Fn(&DVector<f64>) -> Result<DVector<f64>, ArgminError>,
    u: &DVector<f64>,
    r0: &DVector<f64>,
    step: f64,
    central: bool,
) -> Result<DMatrix<f64>, ArgminError> {
    let steps: Vec<f64> = u.iter().map(|x| step * x.abs().max(1.0)).collect();
    fd_jacobian_steps(apply, u, r0, &steps, central)
}

/// [`fd_jacobian`] with the absolute step of each unknown given.
pub fn fd_jacobian_steps(
    apply: impl Fn(&DVector<f64>) -> Result<DVector<f64>, ArgminError>,
    u: &DVector<f64>,
    r0: &DVector<f64>,
    steps: &[f64],
    central: bool,
) -> Result<DMatrix<f64>, ArgminError> {
    let mut jac = DMatrix::zeros(r0.len(), u.len());
    for (j, &h) in steps.iter().enumerate().take(u.len()) {
        let mut up = u.clone();
        up[j] += h;
        let rp = apply(&up)?;
        if central {
            let mut um = u.clone();
            um[j] -= h;
            let rm = apply(&um)?;
            jac.set_column(j, &((rp - rm) / (2.0 * h)));
        } else {
            jac.set_column(j, &((rp - r0) / h));
        }
    }
    Ok(jac)
}
