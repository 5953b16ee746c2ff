//! Scalar root finding: Newton (with a derivative), secant, and Illinois (bracketing
//! regula falsi), one set of tolerances and one typed result for all three.
//!
//! Every finder evaluates `f` through a caller's closure that may fail
//! (`FnMut(f64) -> Result<_, E>`); the caller's error is returned unchanged as `Err(E)`, so
//! a flight that fails inside a root search keeps its own error kind. Everything the
//! finder itself decides — converged, stalled, iteration budget spent, no sign change,
//! a zero derivative — is a [`RootStatus`] in the returned [`Root`].
//!
//! **Convergence is judged on `|f|` only**: a [`Root`] is [`RootStatus::Converged`] iff
//! `|f(x)| ≤ f_abs` at the reported `x`. A step (or bracket) that shrinks below the
//! `x`-tolerance stops the iteration, but the result is then
//! [`RootStatus::StepBelowTolerance`] unless `|f|` also met its tolerance — a last iterate
//! is never reported as a root without checking `|f|` there.
//!
//! The reported `x` is the last point evaluated and `f` its value; `iterations` counts
//! updates of `x`, `evals` counts calls of the closure (including the starting points the
//! finder evaluated itself).
//!
//! References: Dahlquist & Björck, *Numerical Methods* (1974), §6.2–6.3 (Newton, secant);
//! Dowell & Jarratt, "A modified regula falsi method for computing the root of an
//! equation", BIT 11 (1971) 168–174 (Illinois).
//!
//! # Example
//! ```
//! use smartdust::numerics::roots::{illinois, RootTolerance};
//! let tol = RootTolerance::new(1e-14, 1e-15, 100).unwrap();
//! let r = illinois(|x: f64| Ok::<_, ()>(x * x - 2.0), 1.0, 2.0, &tol).unwrap();
//! assert!(r.converged());
//! assert!((r.x - 2f64.sqrt()).abs() < 1e-14);
//! ```

use serde::Serialize;
use thiserror::Error;

/// A [`RootTolerance`] setting outside its bound.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("root-finder setting {name} = {value} is out of bounds: must be {bound}")]
pub struct RootSettingError {
    /// The setting.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The bound it violates.
    pub bound: &'static str,
}

/// When a root search stops and when it counts as converged. Validated at construction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootTolerance {
    f_abs: f64,
    x_rel: f64,
    x_abs: f64,
    max_iterations: usize,
}

impl RootTolerance {
    /// Converged when `|f(x)| ≤ f_abs`; stop (converged only if `|f|` also met `f_abs`)
    /// when a step or the bracket is at most `x_rel·|x|`; at most `max_iterations`
    /// updates of `x`.
    ///
    /// # Errors
    /// [`RootSettingError`] unless `f_abs` and `x_rel` are finite and `≥ 0` and
    /// `max_iterations ≥ 1`.
    pub fn new(f_abs: f64, x_rel: f64, max_iterations: usize) -> Result<Self, RootSettingError> {
        let finite_non_negative = |name, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(RootSettingError {
                    name,
                    value,
                    bound: "finite and >= 0",
                })
            }
        };
        finite_non_negative("f_abs", f_abs)?;
        finite_non_negative("x_rel", x_rel)?;
        if max_iterations == 0 {
            return Err(RootSettingError {
                name: "max_iterations",
                value: 0.0,
                bound: ">= 1",
            });
        }
        Ok(Self {
            f_abs,
            x_rel,
            x_abs: 0.0,
            max_iterations,
        })
    }

    /// Adds an absolute floor to the step test: stop when a step is at most
    /// `x_abs + x_rel·|x|` (useful for roots near `x = 0`).
    ///
    /// # Errors
    /// [`RootSettingError`] unless `x_abs` is finite and `≥ 0`.
    pub fn with_x_abs(mut self, x_abs: f64) -> Result<Self, RootSettingError> {
        if !(x_abs.is_finite() && x_abs >= 0.0) {
            return Err(RootSettingError {
                name: "x_abs",
                value: x_abs,
                bound: "finite and >= 0",
            });
        }
        self.x_abs = x_abs;
        Ok(self)
    }

    /// The `|f|` tolerance.
    pub fn f_abs(&self) -> f64 {
        self.f_abs
    }

    /// The relative step tolerance.
    pub fn x_rel(&self) -> f64 {
        self.x_rel
    }

    /// The absolute step tolerance.
    pub fn x_abs(&self) -> f64 {
        self.x_abs
    }

    /// The iteration budget.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    fn f_met(&self, f: f64) -> bool {
        f.abs() <= self.f_abs
    }

    fn step_small(&self, step: f64, x: f64) -> bool {
        step.abs() <= self.x_abs + self.x_rel * x.abs()
    }
}

/// Which method produced a [`Root`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootMethod {
    /// Newton's method with the caller's derivative.
    Newton,
    /// The secant method.
    Secant,
    /// Illinois-modified regula falsi on a sign-changing bracket.
    Illinois,
}

/// Why a root search stopped. Only [`RootStatus::Converged`] means `|f(x)| ≤ f_abs`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootStatus {
    /// `|f(x)| ≤ f_abs` at the reported `x`.
    Converged,
    /// The step (or bracket) fell below the `x` tolerance with `|f| > f_abs`: `f` may be
    /// discontinuous there, or `f_abs` is below what `f` can resolve.
    StepBelowTolerance,
    /// `max_iterations` updates without meeting `f_abs`.
    MaxIterations,
    /// A zero or non-finite derivative (Newton) or secant slope (`f(x₁) = f(x₀)`).
    ZeroSlope,
    /// `f` or the next iterate was not finite.
    NonFinite,
    /// The Illinois start points do not bracket a sign change.
    NotBracketed,
}

/// The outcome of a root search: the last iterate, its residual, why it stopped and the
/// work it took.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Root {
    /// The method used.
    pub method: RootMethod,
    /// The last point evaluated.
    pub x: f64,
    /// `f(x)` there.
    pub f: f64,
    /// Why the search stopped.
    pub status: RootStatus,
    /// Updates of `x`.
    pub iterations: usize,
    /// Calls of `f` (starting points included when the finder evaluated them).
    pub evals: usize,
    /// Illinois only: the final sign-changing bracket `[lo, hi]`.
    pub bracket: Option<[f64; 2]>,
    /// The `|f|` tolerance it was judged against.
    pub f_abs: f64,
}

/// A root search that did not meet its `|f|` tolerance, with the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("{method:?} root search stopped ({status:?}) at x = {x} with |f| = {f_norm:e} > {f_abs:e} after {iterations} iterations")]
pub struct RootNotConverged {
    /// The method used.
    pub method: RootMethod,
    /// Why it stopped.
    pub status: RootStatus,
    /// The last iterate.
    pub x: f64,
    /// `|f|` there.
    pub f_norm: f64,
    /// The tolerance.
    pub f_abs: f64,
    /// Updates of `x`.
    pub iterations: usize,
}

impl Root {
    /// Whether `|f(x)| ≤ f_abs`.
    pub fn converged(&self) -> bool {
        self.status == RootStatus::Converged
    }

    /// The root if converged, otherwise a [`RootNotConverged`] carrying the numbers.
    ///
    /// # Errors
    /// [`RootNotConverged`] for every status but [`RootStatus::Converged`].
    pub fn into_converged(self) -> Result<Root, RootNotConverged> {
        if self.converged() {
            Ok(self)
        } else {
            Err(RootNotConverged {
                method: self.method,
                status: self.status,
                x: self.x,
                f_norm: self.f.abs(),
                f_abs: self.f_abs,
                iterations: self.iterations,
            })
        }
    }
}

/// A running search: the last point, its value and the counters.
struct Run {
    method: RootMethod,
    tol: RootTolerance,
    x: f64,
    f: f64,
    iterations: usize,
    evals: usize,
}

impl Run {
    fn finish(&self, status: RootStatus, bracket: Option<[f64; 2]>) -> Root {
        // Never call a point converged whose residual was not checked.
        let status = if status == RootStatus::Converged && !self.tol.f_met(self.f) {
            RootStatus::StepBelowTolerance
        } else {
            status
        };
        Root {
            method: self.method,
            x: self.x,
            f: self.f,
            status,
            iterations: self.iterations,
            evals: self.evals,
            bracket,
            f_abs: self.tol.f_abs,
        }
    }

    /// The status after evaluating `f` at `x` following a step of length `step`, or
    /// `None` to continue.
    fn judge(&self, step: f64) -> Option<RootStatus> {
        if !(self.x.is_finite() && self.f.is_finite()) {
            Some(RootStatus::NonFinite)
        } else if self.tol.f_met(self.f) {
            Some(RootStatus::Converged)
        } else if self.tol.step_small(step, self.x) {
            Some(RootStatus::StepBelowTolerance)
        } else if self.iterations >= self.tol.max_iterations {
            Some(RootStatus::MaxIterations)
        } else {
            None
        }
    }
}

/// Newton's method `x ← x − f(x)/f'(x)` from `x0`; `f` returns `(f(x), f'(x))`.
///
/// Quadratic convergence near a simple root. Stops with [`RootStatus::ZeroSlope`] on a
/// zero or non-finite derivative. See the [module docs](self) for the stopping rules.
///
/// # Errors
/// The first error `f` returns, unchanged.
///
/// # Example
/// ```
/// use smartdust::numerics::roots::{newton, RootTolerance};
/// let tol = RootTolerance::new(1e-15, 0.0, 50).unwrap();
/// let r = newton(|x: f64| Ok::<_, ()>((x.cos() - x, -x.sin() - 1.0)), 1.0, &tol).unwrap();
/// assert!(r.converged() && (r.x - 0.739_085_133_215_160_6).abs() < 1e-15);
/// ```
pub fn newton<E, F>(f: F, x0: f64, tol: &RootTolerance) -> Result<Root, E>
where
    F: FnMut(f64) -> Result<(f64, f64), E>,
{
    newton_in(f, x0, f64::NEG_INFINITY, f64::INFINITY, tol)
}

/// [`newton`] with every iterate clamped to `[lo, hi]` (a root on the boundary is found
/// when the steps push against it; a clamped step of zero length stops the search with
/// [`RootStatus::StepBelowTolerance`] unless `|f|` is met there).
///
/// # Errors
/// The first error `f` returns, unchanged.
pub fn newton_in<E, F>(mut f: F, x0: f64, lo: f64, hi: f64, tol: &RootTolerance) -> Result<Root, E>
where
    F: FnMut(f64) -> Result<(f64, f64), E>,
{
    let x0 = x0.clamp(lo.min(hi), hi.max(lo));
    let (f0, mut df) = f(x0)?;
    let mut run = Run {
        method: RootMethod::Newton,
        tol: *tol,
        x: x0,
        f: f0,
        iterations: 0,
        evals: 1,
    };
    if !(x0.is_finite() && f0.is_finite()) {
        return Ok(run.finish(RootStatus::NonFinite, None));
    }
    if tol.f_met(f0) {
        return Ok(run.finish(RootStatus::Converged, None));
    }
    loop {
        if !(df.is_finite() && df != 0.0) {
            return Ok(run.finish(RootStatus::ZeroSlope, None));
        }
        let next = (run.x - run.f / df).clamp(lo.min(hi), hi.max(lo));
        let step = next - run.x;
        let (fx, dfx) = f(next)?;
        run.evals += 1;
        run.iterations += 1;
        (run.x, run.f, df) = (next, fx, dfx);
        if let Some(status) = run.judge(step) {
            return Ok(run.finish(status, None));
        }
    }
}

/// The secant method from `x0` and `x1` (both evaluated here).
///
/// Superlinear (order ≈ 1.618) near a simple root; no bracket is kept, so it may leave
/// the region of the start points. See [`secant_from`] when `f(x0)` is already known.
///
/// # Errors
/// The first error `f` returns, unchanged.
///
/// # Example
/// ```
/// use smartdust::numerics::roots::{secant, RootTolerance};
/// let tol = RootTolerance::new(1e-14, 0.0, 50).unwrap();
/// let r = secant(|x: f64| Ok::<_, ()>(x.exp() - 2.0), 0.0, 1.0, &tol).unwrap();
/// assert!(r.converged() && (r.x - 2f64.ln()).abs() < 1e-14);
/// ```
pub fn secant<E, F>(mut f: F, x0: f64, x1: f64, tol: &RootTolerance) -> Result<Root, E>
where
    F: FnMut(f64) -> Result<f64, E>,
{
    let f0 = f(x0)?;
    let mut root = secant_from(f, (x0, f0), x1, tol)?;
    root.evals += 1;
    Ok(root)
}

/// The secant method from a known point `(x0, f(x0))` and a second start `x1`
/// (evaluated here). Only `x1` counts as an evaluation.
///
/// # Errors
/// The first error `f` returns, unchanged.
pub fn secant_from<E, F>(
    mut f: F,
    (x0, f0): (f64, f64),
    x1: f64,
    tol: &RootTolerance,
) -> Result<Root, E>
where
    F: FnMut(f64) -> Result<f64, E>,
{
    let f1 = f(x1)?;
    let mut run = Run {
        method: RootMethod::Secant,
        tol: *tol,
        x: x1,
        f: f1,
        iterations: 0,
        evals: 1,
    };
    if !(x0.is_finite() && f0.is_finite() && x1.is_finite() && f1.is_finite()) {
        return Ok(run.finish(RootStatus::NonFinite, None));
    }
    if tol.f_met(f1) {
        return Ok(run.finish(RootStatus::Converged, None));
    }
    let (mut xp, mut fp) = (x0, f0);
    loop {
        if fp == run.f {
            return Ok(run.finish(RootStatus::ZeroSlope, None));
        }
        let next = run.x - run.f * (run.x - xp) / (run.f - fp);
        if !next.is_finite() {
            return Ok(run.finish(RootStatus::NonFinite, None));
        }
        let step = next - run.x;
        let fx = f(next)?;
        run.evals += 1;
        run.iterations += 1;
        (xp, fp) = (run.x, run.f);
        (run.x, run.f) = (next, fx);
        if let Some(status) = run.judge(step) {
            return Ok(run.finish(status, None));
        }
    }
}

/// Illinois (modified regula falsi) on the bracket `[a, b]` (both ends evaluated here).
///
/// Keeps a sign-changing bracket, so it cannot leave `[a, b]`; halving the retained end's
/// value whenever the same end is kept twice gives superlinear convergence (order ≈ 1.44)
/// instead of regula falsi's linear stall. A start without a sign change
/// (`f(a)·f(b) > 0`) stops at once with [`RootStatus::NotBracketed`].
///
/// # Errors
/// The first error `f` returns, unchanged.
pub fn illinois<E, F>(mut f: F, a: f64, b: f64, tol: &RootTolerance) -> Result<Root, E>
where
    F: FnMut(f64) -> Result<f64, E>,
{
    let fa = f(a)?;
    let fb = f(b)?;
    let mut root = illinois_from(f, (a, fa), (b, fb), tol)?;
    root.evals += 2;
    Ok(root)
}

/// [`illinois`] on a bracket whose end values are already known (e.g. from a scan);
/// only new points count as evaluations. The search starts from `b` as the last iterate.
///
/// # Errors
/// The first error `f` returns, unchanged.
///
/// # Example
/// ```
/// use smartdust::numerics::roots::{illinois_from, RootTolerance};
/// let tol = RootTolerance::new(1e-13, 1e-15, 100).unwrap();
/// let f = |x: f64| x.powi(3) - x - 1.0; // real root 1.324717957244746 (plastic number)
/// let r = illinois_from(|x| Ok::<_, ()>(f(x)), (1.0, f(1.0)), (2.0, f(2.0)), &tol).unwrap();
/// assert!(r.converged() && (r.x - 1.324_717_957_244_746).abs() < 1e-13);
/// ```
pub fn illinois_from<E, F>(
    mut f: F,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    tol: &RootTolerance,
) -> Result<Root, E>
where
    F: FnMut(f64) -> Result<f64, E>,
{
    let mut run = Run {
        method: RootMethod::Illinois,
        tol: *tol,
        x: b,
        f: fb,
        iterations: 0,
        evals: 0,
    };
    let bracket = |p: f64, q: f64| Some([p.min(q), p.max(q)]);
    if !(a.is_finite() && fa.is_finite() && b.is_finite() && fb.is_finite()) {
        return Ok(run.finish(RootStatus::NonFinite, None));
    }
    if tol.f_met(fb) {
        return Ok(run.finish(RootStatus::Converged, bracket(a, b)));
    }
    if tol.f_met(fa) {
        (run.x, run.f) = (a, fa);
        return Ok(run.finish(RootStatus::Converged, bracket(a, b)));
    }
    if fa.signum() == fb.signum() {
        return Ok(run.finish(RootStatus::NotBracketed, bracket(a, b)));
    }
    // (x0, f0): the retained end; (run.x, run.f): the last iterate; they bracket the root.
    let (mut x0, mut f0) = (a, fa);
    loop {
        if tol.step_small(run.x - x0, run.x) {
            return Ok(run.finish(RootStatus::StepBelowTolerance, bracket(x0, run.x)));
        }
        if run.iterations >= tol.max_iterations {
            return Ok(run.finish(RootStatus::MaxIterations, bracket(x0, run.x)));
        }
        let next = run.x - run.f * (run.x - x0) / (run.f - f0);
        // Rounding can put the false-position point on or outside the bracket; fall back
        // to the midpoint, which stays inside.
        let (lo, hi) = (x0.min(run.x), x0.max(run.x));
        let next = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        let fx = f(next)?;
        run.evals += 1;
        run.iterations += 1;
        if !fx.is_finite() {
            (run.x, run.f) = (next, fx);
            return Ok(run.finish(RootStatus::NonFinite, bracket(x0, next)));
        }
        if fx.signum() != run.f.signum() {
            // The root is between the last iterate and the new point.
            (x0, f0) = (run.x, run.f);
        } else {
            // The same end is retained again: halve its value (the Illinois step).
            f0 *= 0.5;
        }
        (run.x, run.f) = (next, fx);
        if tol.f_met(fx) {
            return Ok(run.finish(RootStatus::Converged, bracket(x0, next)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tol(f_abs: f64, x_rel: f64, n: usize) -> RootTolerance {
        RootTolerance::new(f_abs, x_rel, n).unwrap()
    }

    #[test]
    fn analytic_newton_sqrt2_quadratic_convergence() {
        let r = newton(
            |x: f64| Ok::<_, ()>((x * x - 2.0, 2.0 * x)),
            1.0,
            &tol(1e-15, 0.0, 50),
        )
        .unwrap();
        assert!(r.converged());
        assert!((r.x - std::f64::consts::SQRT_2).abs() <= 2.0 * f64::EPSILON);
        // Quadratic: 1 → 1.5 → 1.4167 → 1.41421569 → 1.41421356237469 → exact.
        assert!(r.iterations <= 6, "{r:?}");
        assert_eq!(r.evals, r.iterations + 1);
    }

    #[test]
    fn analytic_secant_and_illinois_cube_root() {
        let f = |x: f64| Ok::<_, ()>(x * x * x - 10.0);
        let want = 10f64.cbrt();
        let s = secant(f, 2.0, 3.0, &tol(1e-12, 0.0, 50)).unwrap();
        assert!(s.converged() && (s.x - want).abs() < 1e-13, "{s:?}");
        assert_eq!(s.evals, s.iterations + 2);
        let i = illinois(f, 0.0, 5.0, &tol(1e-12, 0.0, 100)).unwrap();
        assert!(i.converged() && (i.x - want).abs() < 1e-13, "{i:?}");
        let [lo, hi] = i.bracket.unwrap();
        assert!(lo <= want && want <= hi);
        assert_eq!(i.evals, i.iterations + 2);
    }

    #[test]
    fn illinois_beats_regula_falsi_stall() {
        // Convex f: plain regula falsi keeps one end forever and converges linearly;
        // Illinois needs few iterations. Root of x^10 - 1/2 on [0, 1] is 2^(-1/10).
        let f = |x: f64| Ok::<_, ()>(x.powi(10) - 0.5);
        let r = illinois(f, 0.0, 1.0, &tol(1e-15, 0.0, 100)).unwrap();
        assert!(r.converged(), "{r:?}");
        assert!((r.x - 0.5f64.powf(0.1)).abs() < 1e-14);
        assert!(r.iterations < 40, "{r:?}");
    }

    #[test]
    fn step_below_tolerance_is_not_a_root() {
        // A sign change without a root: f jumps at 1. The bracket shrinks onto 1 but |f|
        // stays near 1, so the result must not be called converged.
        let f = |x: f64| Ok::<_, ()>(if x < 1.0 { -1.0 } else { 1.0 });
        let r = illinois(f, 0.0, 3.0, &tol(1e-12, 1e-12, 500)).unwrap();
        assert_eq!(r.status, RootStatus::StepBelowTolerance, "{r:?}");
        assert!(!r.converged());
        assert!((r.x - 1.0).abs() < 1e-11);
        let e = r.into_converged().unwrap_err();
        assert_eq!(e.f_norm, 1.0);
    }

    #[test]
    fn max_iterations_and_no_bracket_are_flagged() {
        // x^2 + 1 has no real root: Newton wanders, secant too; both must say so.
        let n = newton(
            |x: f64| Ok::<_, ()>((x * x + 1.0, 2.0 * x)),
            0.5,
            &tol(1e-12, 0.0, 30),
        )
        .unwrap();
        assert!(!n.converged());
        assert!(matches!(
            n.status,
            RootStatus::MaxIterations | RootStatus::ZeroSlope | RootStatus::NonFinite
        ));
        assert!(n.into_converged().is_err());
        let b = illinois(
            |x: f64| Ok::<_, ()>(x * x + 1.0),
            -1.0,
            2.0,
            &tol(1e-12, 0.0, 30),
        )
        .unwrap();
        assert_eq!(b.status, RootStatus::NotBracketed);
        assert_eq!((b.iterations, b.evals), (0, 2));
    }

    #[test]
    fn zero_derivative_is_flagged() {
        let r = newton(
            |x: f64| Ok::<_, ()>((x * x - 1.0, 2.0 * x)),
            0.0,
            &tol(1e-12, 0.0, 30),
        )
        .unwrap();
        assert_eq!(r.status, RootStatus::ZeroSlope);
        let s = secant(|_x: f64| Ok::<_, ()>(3.0), 0.0, 1.0, &tol(1e-12, 0.0, 30)).unwrap();
        assert_eq!(s.status, RootStatus::ZeroSlope);
    }

    #[test]
    fn caller_error_is_passed_through() {
        #[derive(Debug, PartialEq)]
        struct Boom(f64);
        let f = |x: f64| if x > 1.5 { Err(Boom(x)) } else { Ok(x - 1.7) };
        let e = secant(f, 0.0, 1.0, &tol(1e-12, 0.0, 30)).unwrap_err();
        assert!(e.0 > 1.5);
    }

    #[test]
    fn newton_in_clamps_to_bounds() {
        // Root of atan(x) at 0; from x0 = 2 plain Newton diverges (|x0| > 1.39), the
        // bounded one clamps to [-1, 1] and converges.
        let f = |x: f64| Ok::<_, ()>((x.atan(), 1.0 / (1.0 + x * x)));
        let free = newton(f, 2.0, &tol(1e-14, 0.0, 20)).unwrap();
        assert!(!free.converged(), "{free:?}");
        let r = newton_in(f, 2.0, -1.0, 1.0, &tol(1e-14, 0.0, 20)).unwrap();
        assert!(r.converged() && r.x.abs() < 1e-14, "{r:?}");
    }

    #[test]
    fn settings_are_validated() {
        assert_eq!(
            RootTolerance::new(f64::NAN, 0.0, 5).unwrap_err().name,
            "f_abs"
        );
        assert_eq!(RootTolerance::new(1e-9, -1.0, 5).unwrap_err().name, "x_rel");
        assert_eq!(
            RootTolerance::new(1e-9, 0.0, 0).unwrap_err().name,
            "max_iterations"
        );
        assert_eq!(
            tol(1e-9, 0.0, 5)
                .with_x_abs(f64::INFINITY)
                .unwrap_err()
                .name,
            "x_abs"
        );
    }
}
