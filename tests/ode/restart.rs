//! The high-order restart of [`Adams`]: after a restart of an integration that was already
//! stepping, the history is rebuilt from one DOP853 step (src/ode/adams/start.rs).

use super::{jump_exact, Jump};
use smartdust::ode::{Adams, OdeSystem, Options, Stepper, Stop};

/// `y' = 1 + 2t − 3t² + t⁶`: `y = t + t² − t³ + t⁷/7` from `y(0) = 0`. A right-hand side
/// that depends on `t` only, of degree 6: DOP853's continuous extension (order 7) and the
/// rebuilt Adams table integrate it exactly, so any wrong node `c_s` (ode_solvers 0.6.2
/// has `c_12 = 0`) or weight shows as an error far above rounding.
struct Poly6;
impl OdeSystem for Poly6 {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = 1.0 + 2.0 * t - 3.0 * t * t + t.powi(6);
    }
}

fn poly6_exact(t: f64) -> f64 {
    t + t * t - t.powi(3) + t.powi(7) / 7.0
}

#[test]
fn analytic_adams_rk_restart_exact_for_a_degree_6_rhs() {
    let mut s = Adams::new(Options::with_tol(1e-10)).unwrap();
    s.restart(&Poly6, 0.0, &[0.0]).unwrap();
    assert_eq!(s.advance(&Poly6, 0.5).unwrap(), Stop::Reached);
    // Restart from the exact state: the first step is the Runge–Kutta start.
    let t0 = 0.5;
    s.restart(&Poly6, t0, &[poly6_exact(t0)]).unwrap();
    assert_eq!(s.order(), 1, "the history is cleared by a restart");
    let before = s.stats();
    assert_eq!(s.step(&Poly6, 3.0).unwrap(), Stop::Step);
    let t1 = s.t();
    assert!(t1 > t0 + 0.05, "the start step covers {:e}", t1 - t0);
    // 11 new stages per attempt; once accepted, stage 13, the 3 stages of the continuous
    // extension and the 7 inner nodes of the rebuilt table (9 nodes).
    let used = s.stats().rhs_evals - before.rhs_evals;
    let rejected = s.stats().rejected_steps - before.rejected_steps;
    assert_eq!(used, 11 * (1 + rejected) + 1 + 3 + 7, "{rejected} rejected");
    assert!(rejected <= 2, "{rejected} rejected attempts");
    assert!(
        s.order() >= 8,
        "the restart continues at order {}",
        s.order()
    );
    // Exact up to rounding (|y| ≤ 1, a few dozen operations): at the end and inside.
    let tol = 64.0 * f64::EPSILON;
    assert!(
        (s.y()[0] - poly6_exact(t1)).abs() <= tol,
        "{:e}",
        s.y()[0] - poly6_exact(t1)
    );
    let mut y = [0.0];
    for j in 0..=8 {
        let t = t0 + (t1 - t0) * j as f64 / 8.0;
        s.interpolate(t, &mut y);
        let e = (y[0] - poly6_exact(t)).abs();
        assert!(e <= tol, "dense output at t = {t}: error {e:e}");
    }
    // And the Adams steps that follow from the rebuilt table stay exact.
    assert_eq!(s.advance(&Poly6, 1.5).unwrap(), Stop::Reached);
    let e = (s.y()[0] - poly6_exact(1.5)).abs();
    assert!(e <= 1e3 * f64::EPSILON, "after the restart: error {e:e}");
}

/// Flies the forced oscillator through its switch at `t_j` (terminal event, mode flip,
/// restart) to `t_end` at tolerance `tol`; returns the final error against the exact
/// solution, the accepted steps and the evaluations after the restart.
fn jump_run(tol: f64, t_j: f64, t_end: f64) -> (f64, usize, usize) {
    let sys = Jump {
        t_j,
        forced: std::cell::Cell::new(false),
    };
    let mut s = Adams::new(Options::with_tol(tol)).unwrap();
    s.restart(&sys, 0.0, &[1.0, 0.0]).unwrap();
    let Stop::Event(hit) = s.advance(&sys, t_end).unwrap() else {
        panic!("switch not detected")
    };
    sys.forced.set(true);
    s.restart(&sys, hit.t, &hit.y).unwrap();
    let before = s.stats().rhs_evals;
    assert_eq!(s.advance(&sys, t_end).unwrap(), Stop::Reached);
    let ex = jump_exact(t_j, t_end);
    let err = (0..2).map(|c| (s.y()[c] - ex[c]).abs()).fold(0.0, f64::max);
    (err, s.stats().accepted_steps, s.stats().rhs_evals - before)
}

#[test]
fn analytic_adams_rk_restart_error_follows_the_tolerance() {
    // Error model: every accepted step is held to a local error of tol/32 in the weight
    // atol + rtol·|y| (|y| ≤ 2.5 here), and these errors at most add up; the switch is
    // located to rounding. The global error is then at most steps · 3.5 · tol / 32.
    for tol in [1e-8, 1e-10, 1e-12] {
        let (err, steps, _) = jump_run(tol, 2.3, 9.0);
        let bound = steps as f64 * 3.5 * tol / 32.0;
        println!("tol {tol:e}: error {err:.2e}, {steps} steps, bound {bound:.2e}");
        assert!(err <= bound, "tol {tol:e}: error {err:e} above {bound:e}");
    }
}

#[test]
fn regress_adams_rk_restart_cheaper_than_the_ramp() {
    // The same interval after the switch, restarted (Runge–Kutta start) and by a fresh
    // integrator from the same state (S&G's ramp from order 1).
    let (t_j, t_end) = (2.3, 9.0);
    let (_, _, restarted) = jump_run(1e-12, t_j, t_end);
    let sys = Jump {
        t_j,
        forced: std::cell::Cell::new(true),
    };
    let y_j = jump_exact(t_j, t_j);
    let mut fresh = Adams::new(Options::with_tol(1e-12)).unwrap();
    fresh.restart(&sys, t_j, &y_j).unwrap();
    assert_eq!(fresh.advance(&sys, t_end).unwrap(), Stop::Reached);
    let ramp = fresh.stats().rhs_evals;
    println!("after the switch: {restarted} evaluations restarted, {ramp} fresh");
    assert!(restarted < ramp, "{restarted} vs {ramp}");
}
