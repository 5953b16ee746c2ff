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
    Error as ArgminError, IterState, Jacobian, Operator, Problem, Solver, State, TerminationReason,
    TerminationStatus, KV,
};
use nalgebra::{DMatrix, DVector};

pub type GnState = IterState<DVector<f64>, (), DMatrix<f64>, (), DVector<f64>, f64>;

/// Minimum-norm Gauss–Newton with backtracking on `‖r‖`.
#[derive(Debug, Clone)]
pub struct MinNormGaussNewton {
    /// Stop when `‖r‖ ≤ tol`.
    pub tol: f64,
    /// Relative singular-value cut for the numerical rank.
    pub rank_rtol: f64,
    /// Numerical rank of the last Jacobian.
    pub rank: usize,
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
            singular_values: Vec::new(),
            stalled: None,
        }
    }
}

impl<O> Solver<O, GnState> for MinNormGaussNewton
where
    O: Operator<Param = DVector<f64>, Output = DVector<f64>>
        + Jacobian<Param = DVector<f64>, Jacobian = DMatrix<f64>>,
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
        let jac = problem.jacobian(&p)?;
        let svd = jac.svd(true, true);
        let smax = svd.singular_values.max();
        let cut = self.rank_rtol * smax;
        self.rank = svd.singular_values.iter().filter(|&&s| s > cut).count();
        self.singular_values = svd.singular_values.iter().copied().collect();
        let step = svd.solve(&(-&r), cut).map_err(ArgminError::msg)?;
        let mut t = 1.0;
        for _ in 0..12 {
            let trial = &p + &step * t;
            // A failed flight (e.g. chattering) counts as a rejected trial.
            if let Ok(rt) = problem.apply(&trial) {
                let c = rt.norm();
                if c.is_finite() && c < (1.0 - 1e-4 * t) * r_norm {
                    return Ok((state.param(trial).residuals(rt).cost(c), None));
                }
            }
            t *= 0.5;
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
