//! The shooting abstraction: what is solved ([`ShootingProblem`]), how
//! ([`solve_problem`]: minimum-norm Gauss–Newton on argmin with an exact or a
//! finite-difference Jacobian), and what came out ([`Solved`]).
//!
//! A problem maps scaled unknowns `u` to scaled residuals `r(u)` by one flight. It may
//! supply the exact Jacobian `∂r/∂u` from the variational equations
//! ([`super::variational`], with the saltation terms at the switches its flight makes);
//! finite differences are always available and stay the cross-check.

use std::cell::{Cell, RefCell};

use argmin::core::{Error as ArgminError, Jacobian, Operator};
use nalgebra::{DMatrix, DVector};

use super::newton;
use super::{ShootError, SolveStats, Status};
use crate::error::Error;

/// What one flight from a set of unknowns gives.
#[derive(Debug, Clone)]
pub struct Shot<F> {
    /// Scaled residuals.
    pub residual: DVector<f64>,
    /// Discrete structure of the flight (the number of control switches): the line search
    /// keeps it where it can.
    pub structure: usize,
    /// The flight itself, for the problem's own use (switches, final state).
    pub flown: F,
}

/// How the shooting Jacobian is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JacobianKind {
    /// The variational equations along the flight, with saltation at the switches: one
    /// integration of the augmented system per Jacobian. Problems without them fall back
    /// to [`JacobianKind::Forward`].
    Variational,
    /// Forward differences: one flight per unknown.
    Forward,
    /// Central differences: two flights per unknown.
    Central,
}

/// An unknowns-to-residuals map by one flight.
///
/// Implementations: the SPSD costate shooting ([`super::spsd`]), switch-time shooting
/// ([`super::switch_time`]) and the steered sail ([`super::steered`]).
pub trait ShootingProblem {
    /// What a flight leaves besides the residuals.
    type Flown: Clone;
    /// Number of (scaled) unknowns.
    fn n_unknowns(&self) -> usize;
    /// One flight from `u`; its integration work is added to `stats`.
    fn flight(&self, u: &DVector<f64>, stats: &mut SolveStats) -> Result<Shot<Self::Flown>, Error>;
    /// `∂r/∂u` at `u` by the variational equations, given the flight `at` from `u`
    /// (its switches fix where the saltation terms apply). `None`: the problem has no
    /// exact Jacobian and finite differences are used.
    fn variational_jacobian(
        &self,
        _u: &DVector<f64>,
        _at: &Shot<Self::Flown>,
        _stats: &mut SolveStats,
    ) -> Option<Result<DMatrix<f64>, Error>> {
        None
    }
    /// Absolute finite-difference step on each unknown for the relative step `rel`
    /// (default `rel · max(|u_j|, 1)`).
    fn fd_steps(&self, u: &DVector<f64>, rel: f64) -> Vec<f64> {
        u.iter().map(|x| rel * x.abs().max(1.0)).collect()
    }
}

/// How [`solve_problem`] iterates.
#[derive(Debug, Clone, Copy)]
pub struct GaussNewton {
    /// Converged when `‖r‖ ≤ tol`.
    pub tol: f64,
    /// Relative singular-value cut for the numerical rank.
    pub rank_rtol: f64,
    pub max_iterations: u64,
    pub jacobian: JacobianKind,
    /// Relative finite-difference step.
    pub fd_step: f64,
}

/// Numerical rank of the last Jacobian, at the singular-value cut its step used.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct JacobianRank {
    pub rank: usize,
    /// Unknowns (columns).
    pub size: usize,
    pub singular_values: Vec<f64>,
    /// Relative cut `σ > cut · σ_max` at which `rank` is counted.
    pub cut: f64,
}

/// What [`solve_problem`] found: the best iterate, its flight and residual, why the
/// iteration stopped and the work it took.
#[derive(Debug, Clone)]
pub struct Solved<F> {
    pub unknowns: DVector<f64>,
    pub shot: Shot<F>,
    pub residual_norm: f64,
    pub status: Status,
    pub rank: JacobianRank,
    pub iterations: u64,
}

/// The last unknowns flown and their flight.
type Cached<F> = (DVector<f64>, Shot<F>);

/// The argmin operator around a [`ShootingProblem`]: caches the last flight (so the
/// Jacobian and the final report do not fly it again), counts the work and switches
/// Jacobians on request.
pub(crate) struct Op<'p, P: ShootingProblem> {
    problem: &'p P,
    fd_step: f64,
    kind: Cell<JacobianKind>,
    /// Outside the operator, so that the work survives an argmin failure.
    stats: &'p RefCell<SolveStats>,
    last: RefCell<Option<Cached<P::Flown>>>,
    last_structure: Cell<usize>,
    jacobians: Cell<usize>,
}

impl<'p, P: ShootingProblem> Op<'p, P> {
    pub(crate) fn new(
        problem: &'p P,
        kind: JacobianKind,
        fd_step: f64,
        stats: &'p RefCell<SolveStats>,
    ) -> Self {
        Self {
            problem,
            fd_step,
            kind: Cell::new(kind),
            stats,
            last: RefCell::new(None),
            last_structure: Cell::new(0),
            jacobians: Cell::new(0),
        }
    }

    /// The flight from `u`, from the cache when it is the last one flown.
    pub(crate) fn shot(&self, u: &DVector<f64>) -> Result<Shot<P::Flown>, Error> {
        if let Some((lu, s)) = self.last.borrow().as_ref() {
            if lu == u {
                self.last_structure.set(s.structure);
                return Ok(s.clone());
            }
        }
        let s = self.problem.flight(u, &mut self.stats.borrow_mut())?;
        if s.residual.iter().any(|x| !x.is_finite()) {
            return Err(ShootError::Unphysical {
                what: "residual",
                value: s.residual.norm(),
            }
            .into());
        }
        self.last_structure.set(s.structure);
        *self.last.borrow_mut() = Some((u.clone(), s.clone()));
        Ok(s)
    }

    /// The Jacobian of the current kind at `u`.
    pub(crate) fn jacobian_at(&self, u: &DVector<f64>) -> Result<DMatrix<f64>, Error> {
        let base = self.shot(u)?;
        self.jacobians.set(self.jacobians.get() + 1);
        self.stats.borrow_mut().jacobians += 1;
        if self.kind.get() == JacobianKind::Variational {
            let mut stats = self.stats.borrow_mut();
            if let Some(j) = self.problem.variational_jacobian(u, &base, &mut stats) {
                return j;
            }
        }
        // Perturbed flights must not replace the cached base point.
        let cached = self.last.borrow().clone();
        let steps = self.problem.fd_steps(u, self.fd_step);
        let central = self.kind.get() == JacobianKind::Central;
        let apply = |v: &DVector<f64>| {
            let mut st = self.stats.borrow_mut();
            self.problem
                .flight(v, &mut st)
                .map(|s| s.residual)
                .map_err(ArgminError::from)
        };
        let j = newton::fd_jacobian_steps(apply, u, &base.residual, &steps, central);
        *self.last.borrow_mut() = cached;
        j.map_err(from_argmin)
    }
}

impl<P: ShootingProblem> newton::Structured for Op<'_, P> {
    fn last_structure(&self) -> usize {
        self.last_structure.get()
    }
    fn iteration_begins(&self) {
        self.stats.borrow_mut().iterations += 1;
    }
    /// Forward differences (or the exact Jacobian) → central differences, once.
    fn refine_jacobian(&self) -> bool {
        if self.kind.get() == JacobianKind::Central {
            return false;
        }
        self.kind.set(JacobianKind::Central);
        true
    }
}

impl<P: ShootingProblem> Operator for Op<'_, P> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;
    fn apply(&self, u: &DVector<f64>) -> Result<DVector<f64>, ArgminError> {
        Ok(self.shot(u)?.residual)
    }
}

impl<P: ShootingProblem> Jacobian for Op<'_, P> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;
    fn jacobian(&self, u: &DVector<f64>) -> Result<DMatrix<f64>, ArgminError> {
        Ok(self.jacobian_at(u)?)
    }
}

/// Our error back from argmin's: a typed error that went through argmin keeps its type.
pub(crate) fn from_argmin(e: ArgminError) -> Error {
    match e.downcast::<Error>() {
        Ok(e) => e,
        Err(e) => ShootError::Solver(e.to_string()).into(),
    }
}

/// Solves `r(u) = 0` for `problem` from `u0` by minimum-norm Gauss–Newton
/// ([`newton::MinNormGaussNewton`]). Converged when the residual of the best iterate,
/// flown again (or taken from the cache), is at most `gn.tol`.
///
/// A start that already meets the tolerance takes no step; its Jacobian is still
/// evaluated once so that the rank reported is the rank at the answer.
///
/// All work (integrations, RHS evaluations, Jacobians, iterations) is added to `work`,
/// also when the solve fails.
///
/// # Errors
/// [`Error::Shoot`] / [`Error::Ode`] when the start itself cannot be flown; failures of
/// trial points inside the line search only reject the trial.
pub fn solve_problem<P: ShootingProblem>(
    problem: &P,
    u0: DVector<f64>,
    gn: &GaussNewton,
    work: &mut SolveStats,
) -> Result<Solved<P::Flown>, Error> {
    let stats = RefCell::new(SolveStats::default());
    let out = run_problem(problem, u0, gn, &stats);
    work.absorb(&stats.borrow());
    out
}

fn run_problem<P: ShootingProblem>(
    problem: &P,
    u0: DVector<f64>,
    gn: &GaussNewton,
    stats: &RefCell<SolveStats>,
) -> Result<Solved<P::Flown>, Error> {
    if u0.len() != problem.n_unknowns() {
        return Err(ShootError::Shape {
            what: "unknowns",
            expected: problem.n_unknowns(),
            found: u0.len(),
        }
        .into());
    }
    let op = Op::new(problem, gn.jacobian, gn.fd_step, stats);
    // The start must fly: otherwise there is nothing to iterate from.
    op.shot(&u0)?;
    let run = newton::run(op, u0, gn.tol, gn.rank_rtol, gn.max_iterations)?;
    let op = run.op;
    let shot = op.shot(&run.best)?;
    let residual_norm = shot.residual.norm();
    let mut solver = run.solver;
    if op.jacobians.get() == 0 {
        // Converged at the start: the rank at the answer, from one Jacobian.
        let j = op.jacobian_at(&run.best)?;
        solver.record_rank(&j);
    }
    let status = newton::status(
        residual_norm,
        gn.tol,
        run.termination.as_ref(),
        run.iterations,
    );
    // The iterations are counted as they begin (`Structured::iteration_begins`).
    Ok(Solved {
        rank: JacobianRank {
            rank: solver.rank,
            size: problem.n_unknowns(),
            singular_values: solver.singular_values.clone(),
            cut: solver.rank_cut,
        },
        unknowns: run.best,
        shot,
        residual_norm,
        status,
        iterations: run.iterations,
    })
}
