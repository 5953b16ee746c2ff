//! Integrators checked against analytic solutions: convergence order, Kepler orbit,
//! events, restart, dense output, errors and work counts.

use smartdust::ode::{
    Adams, Direction, Dop853, EventSpec, OdeError, OdeSystem, Options, Stepper, Stop,
};
use std::cell::Cell;
use std::f64::consts::PI;

mod detest;
mod detest_problems;
mod driver;
mod observe;
mod plan;
mod restart;

/// `y' = y cos t`, `y(0) = 1`: `y = exp(sin t)`.
struct ExpSin;
impl OdeSystem for ExpSin {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * t.cos();
    }
}

/// `y' = y`: `y = e^t`.
struct Growth;
impl OdeSystem for Growth {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0];
    }
}

/// Planar two-body problem with `μ = 1`; state `(x, y, vx, vy)`.
struct Kepler;
impl OdeSystem for Kepler {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, s: &[f64], ds: &mut [f64]) {
        let r2 = s[0] * s[0] + s[1] * s[1];
        let r3 = r2 * r2.sqrt();
        ds[0] = s[2];
        ds[1] = s[3];
        ds[2] = -s[0] / r3;
        ds[3] = -s[1] / r3;
    }
}

/// Exact Kepler state at time `t` for `a = 1`, `μ = 1`, periapsis on +x at `t = 0`.
fn kepler_exact(e: f64, t: f64) -> [f64; 4] {
    let m = t.rem_euclid(2.0 * PI);
    let mut ea = if e < 0.8 { m } else { PI };
    for _ in 0..50 {
        let d = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-16 {
            break;
        }
    }
    let b = (1.0 - e * e).sqrt();
    let edot = 1.0 / (1.0 - e * ea.cos());
    [
        ea.cos() - e,
        b * ea.sin(),
        -ea.sin() * edot,
        b * ea.cos() * edot,
    ]
}

fn energy(s: &[f64]) -> f64 {
    0.5 * (s[2] * s[2] + s[3] * s[3]) - 1.0 / (s[0] * s[0] + s[1] * s[1]).sqrt()
}

/// Least-squares slope of `log err` against `log h`.
fn fitted_slope(hs: &[f64], errs: &[f64]) -> f64 {
    let n = hs.len() as f64;
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

#[test]
fn analytic_adams_fixed_order_convergence() {
    // y' = y on [0, 8] at fixed order k and fixed step h (after a start-up ramp from
    // h/1024 that scales with h), four steps a factor √2 apart: the error must fall as
    // h^(k+1). For k ≥ 7 the window between the pre-asymptotic range (h k not small) and
    // round-off is narrow in double precision: the measured order lags k + 1 by 0.3–1.8
    // there (7.69, 8.81, 9.17, 9.74, 10.21, 11.52 for k = 7…12) and is allowed to by up
    // to 2, but it must rise with k at every step.
    let t_end: f64 = 8.0;
    let exact = t_end.exp();
    let mut last = 0.0;
    for k in 1..=12usize {
        // Coarsest step per order: errors between about 1e-4 and 1e-13.
        let h0 = [
            0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.1, 0.1, 0.2, 0.2, 0.3, 0.1,
        ][k - 1];
        let hs: Vec<f64> = (0..4).map(|j| h0 * 0.5f64.sqrt().powi(j)).collect();
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let opts = Options {
                    fixed: Some((h, k)),
                    max_steps: 10_000_000,
                    ..Options::default()
                };
                let mut s = Adams::new(opts).unwrap();
                s.restart(&Growth, 0.0, &[1.0]).unwrap();
                assert_eq!(s.advance(&Growth, t_end).unwrap(), Stop::Reached);
                assert_eq!(s.stats().max_order_used, k);
                (s.y()[0] / exact - 1.0).abs()
            })
            .collect();
        let slope = fitted_slope(&hs, &errs);
        println!(
            "order k = {k}: errors {errs:?}, fitted slope {slope:.3} (expected {})",
            k + 1
        );
        let allowed = if k <= 6 { 0.3 } else { 2.0 };
        assert!(
            (slope - (k + 1) as f64).abs() <= allowed,
            "k = {k}: slope {slope} errors {errs:?}"
        );
        assert!(
            slope > last,
            "k = {k}: measured order {slope} not above {last}"
        );
        last = slope;
    }
}

fn kepler_run<T: Stepper>(s: &mut T, e: f64, revs: f64) -> (f64, f64) {
    let r0 = 1.0 - e;
    let v0 = ((1.0 + e) / (1.0 - e)).sqrt();
    let y0 = [r0, 0.0, 0.0, v0];
    s.restart(&Kepler, 0.0, &y0).unwrap();
    let t_end = 2.0 * PI * revs;
    assert_eq!(s.advance(&Kepler, t_end).unwrap(), Stop::Reached);
    assert_eq!(s.t(), t_end);
    let ex = kepler_exact(e, t_end);
    let y = s.y();
    let dr = ((y[0] - ex[0]).powi(2) + (y[1] - ex[1]).powi(2)).sqrt();
    let rel_pos = dr / (ex[0] * ex[0] + ex[1] * ex[1]).sqrt();
    let rel_en = ((energy(y) - energy(&y0)) / energy(&y0)).abs();
    (rel_pos, rel_en)
}

#[test]
fn analytic_kepler_adams_and_dop853_work() {
    let mut a = Adams::new(Options::with_tol(1e-12)).unwrap();
    let (pos_a, en_a) = kepler_run(&mut a, 0.35, 10.0);
    let mut d = Dop853::new(Options::with_tol(1e-12)).unwrap();
    let (pos_d, en_d) = kepler_run(&mut d, 0.35, 10.0);
    let (sa, sd) = (a.stats(), d.stats());
    println!("Adams : rel pos {pos_a:.3e}, rel energy {en_a:.3e}, {sa:?}");
    println!("DOP853: rel pos {pos_d:.3e}, rel energy {en_d:.3e}, {sd:?}");
    assert!(pos_a <= 1e-9 && en_a <= 1e-9);
    // DOP853 at the same tolerance is less accurate on this problem (measured 2.9e-9 in
    // position, 3.7e-11 in energy); its energy still meets 1e-9.
    assert!(pos_d <= 1e-8 && en_d <= 1e-9);
    assert!(sa.max_order_used >= 10);
    // Two evaluations per Adams step against twelve per DOP853 step (measured ratio 0.65,
    // with Adams also ~10x more accurate).
    assert!(
        (sa.rhs_evals as f64) < 0.8 * sd.rhs_evals as f64,
        "Adams {} vs DOP853 {} rhs evaluations",
        sa.rhs_evals,
        sd.rhs_evals
    );
}

/// `y' = cos t` with `y(t0) = sin t0`: `y = sin t`; event `g = y` (roots at `nπ`).
struct SineEvents {
    spec: EventSpec,
}
impl OdeSystem for SineEvents {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = t.cos();
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        y[0]
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        self.spec
    }
}

fn log_times<T: Stepper>(s: &T) -> Vec<f64> {
    s.event_log().iter().map(|h| h.t).collect()
}

fn assert_roots(found: &[f64], exact: &[f64]) {
    assert_eq!(
        found.len(),
        exact.len(),
        "found {found:?}, expected {exact:?}"
    );
    for (f, e) in found.iter().zip(exact) {
        assert!(
            (f - e).abs() <= 1e-12 * e.abs(),
            "root {f} vs {e}: {:e}",
            (f - e) / e
        );
    }
}

fn sine_log(dir: Direction, t0: f64, t1: f64) -> Vec<f64> {
    let sys = SineEvents {
        spec: EventSpec {
            direction: dir,
            terminal: false,
        },
    };
    let mut s = Adams::new(Options::with_tol(1e-12)).unwrap();
    s.restart(&sys, t0, &[t0.sin()]).unwrap();
    assert_eq!(s.advance(&sys, t1).unwrap(), Stop::Reached);
    assert_eq!(s.stats().events_located, s.event_log().len());
    log_times(&s)
}

#[test]
fn analytic_adams_event_directions() {
    let (t0, t1) = (0.5, 10.0);
    assert_roots(
        &sine_log(Direction::Either, t0, t1),
        &[PI, 2.0 * PI, 3.0 * PI],
    );
    assert_roots(&sine_log(Direction::Rising, t0, t1), &[2.0 * PI]);
    assert_roots(&sine_log(Direction::Falling, t0, t1), &[PI, 3.0 * PI]);
}

#[test]
fn analytic_adams_events_backward() {
    assert_roots(
        &sine_log(Direction::Either, 10.0, 0.5),
        &[3.0 * PI, 2.0 * PI, PI],
    );
    // Backward in t a rising crossing of g(t) is a falling one in the direction of travel:
    // `Rising` means g goes from negative to positive as the integration proceeds.
    assert_roots(&sine_log(Direction::Rising, 10.0, 0.5), &[3.0 * PI, PI]);
}

/// `y' = 1`, event `g = (y − 0.4)(y − 0.6)`: two roots inside one step.
struct TwoClose;
impl OdeSystem for TwoClose {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = 1.0;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        (y[0] - 0.4) * (y[0] - 0.6)
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: false,
        }
    }
}

#[test]
fn analytic_adams_two_roots_in_one_step() {
    let opts = Options {
        h_init: Some(1.0),
        ..Options::with_tol(1e-10)
    };
    let mut s = Adams::new(opts).unwrap();
    s.restart(&TwoClose, 0.0, &[0.0]).unwrap();
    assert_eq!(s.advance(&TwoClose, 1.0).unwrap(), Stop::Reached);
    assert_eq!(s.stats().accepted_steps, 1);
    assert_roots(&log_times(&s), &[0.4, 0.6]);
}

#[test]
fn analytic_adams_terminal_event_no_retrigger() {
    let sys = SineEvents {
        spec: EventSpec {
            direction: Direction::Falling,
            terminal: true,
        },
    };
    let mut s = Adams::new(Options::with_tol(1e-12)).unwrap();
    s.restart(&sys, 0.5, &[0.5f64.sin()]).unwrap();
    let Stop::Event(hit) = s.advance(&sys, 12.0).unwrap() else {
        panic!("no event")
    };
    assert_roots(&[hit.t], &[PI]);
    assert_eq!((s.t(), s.y()[0]), (hit.t, hit.y[0]));
    assert!(hit.y[0].abs() < 1e-12);
    // Continuing without an explicit restart restarts at the root and finds the next one.
    let Stop::Event(next) = s.advance(&sys, 12.0).unwrap() else {
        panic!("no second event")
    };
    assert_roots(&[next.t], &[3.0 * PI]);
    assert_eq!(s.stats().restarts, 1);
    assert_eq!(s.stats().events_located, 2);
    // An explicit restart a hair before the root (g still slightly positive) must not
    // report the root just handled either.
    let t_before = next.t * (1.0 - 2.0 * f64::EPSILON);
    s.restart(&sys, t_before, &[t_before.sin()]).unwrap();
    assert_eq!(s.order(), 1);
    assert_eq!(s.advance(&sys, 12.0).unwrap(), Stop::Reached);
    assert_eq!(s.stats().restarts, 2);
}

/// Forced oscillator `y'' = −y + F` with `F = 0` before `t_j` and `F = 1` after; the mode
/// flag is flipped by the driving loop at a terminal event `g = t − t_j`.
struct Jump {
    t_j: f64,
    forced: Cell<bool>,
}
impl OdeSystem for Jump {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -y[0] + if self.forced.get() { 1.0 } else { 0.0 };
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, t: f64, _y: &[f64]) -> f64 {
        t - self.t_j
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Rising,
            terminal: true,
        }
    }
}

fn jump_exact(t_j: f64, t: f64) -> [f64; 2] {
    // y = cos t before t_j; after: y = 1 + A cos(t − t_j) + B sin(t − t_j).
    let (a, b) = (t_j.cos() - 1.0, -t_j.sin());
    let s = t - t_j;
    [1.0 + a * s.cos() + b * s.sin(), -a * s.sin() + b * s.cos()]
}

#[test]
fn analytic_adams_restart_at_discontinuity() {
    let t_j = 2.3;
    let t_end = 9.0;
    let sys = Jump {
        t_j,
        forced: Cell::new(false),
    };
    let mut s = Adams::new(Options::with_tol(1e-12)).unwrap();
    s.restart(&sys, 0.0, &[1.0, 0.0]).unwrap();
    let Stop::Event(hit) = s.advance(&sys, t_end).unwrap() else {
        panic!("jump not detected")
    };
    assert!((hit.t - t_j).abs() <= 4.0 * f64::EPSILON * t_j);
    assert!(s.order() > 4, "order before the jump {}", s.order());
    sys.forced.set(true);
    s.restart(&sys, hit.t, &hit.y).unwrap();
    assert_eq!(s.order(), 1);
    assert_eq!(s.stats().restarts, 1);
    assert_eq!(s.advance(&sys, t_end).unwrap(), Stop::Reached);

    // A fresh integrator started at the jump agrees to the integration error: no history
    // survives but the step size planned before the restart, which sizes the Runge–Kutta
    // step that rebuilds the table (the fresh one climbs from order 1 instead).
    let mut fresh = Adams::new(Options::with_tol(1e-12)).unwrap();
    fresh.restart(&sys, hit.t, &hit.y).unwrap();
    assert_eq!(fresh.advance(&sys, t_end).unwrap(), Stop::Reached);
    let ex = jump_exact(t_j, t_end);
    for ((a, b), e) in s.y().iter().zip(fresh.y()).zip(&ex) {
        println!("restarted {:.2e}, fresh {:.2e} from exact", a - e, b - e);
        assert!((a - e).abs() <= 1e-10, "{a} vs exact {e}");
        assert!((b - e).abs() <= 1e-10, "{b} vs exact {e}");
    }
}

#[test]
fn analytic_adams_dense_output_inside_step() {
    let e = 0.35;
    let y0 = kepler_exact(e, 0.0);
    let mut s = Adams::new(Options::with_tol(1e-12)).unwrap();
    s.restart(&Kepler, 0.0, &y0).unwrap();
    let mut worst = 0.0f64;
    let mut out = [0.0; 4];
    while s.t() < 7.0 {
        s.step(&Kepler, 7.0).unwrap();
        if s.t() < 1.0 {
            continue;
        }
        let (a, b) = (s.t_prev(), s.t());
        for j in 1..10 {
            let t = a + (b - a) * j as f64 / 10.0;
            s.interpolate(t, &mut out);
            let ex = kepler_exact(e, t);
            for c in 0..4 {
                worst = worst.max((out[c] - ex[c]).abs());
            }
        }
    }
    println!("dense output: worst error {worst:.3e}");
    assert!(worst < 1e-10, "dense output error {worst:e}");
}

/// `y' = sqrt(1 − t)`: NaN past `t = 1`.
struct SqrtRhs;
impl OdeSystem for SqrtRhs {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = (1.0 - t).sqrt();
    }
}

/// `y' = y²`, `y(0) = 1`: blows up at `t = 1`.
struct BlowUp;
impl OdeSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0];
    }
}

#[test]
fn regress_adams_errors() {
    let mut s = Adams::new(Options::with_tol(1e-10)).unwrap();
    s.restart(&SqrtRhs, 0.0, &[0.0]).unwrap();
    let err = s.advance(&SqrtRhs, 2.0).unwrap_err();
    // Every step failure carries where and with which step size.
    assert!(
        matches!(err, OdeError::NonFinite { t, h } if t > 1.0 && h > 0.0 && h.is_finite()),
        "{err:?}"
    );

    let opts = Options {
        max_steps: 10,
        ..Options::with_tol(1e-12)
    };
    let mut s = Adams::new(opts).unwrap();
    s.restart(&Kepler, 0.0, &kepler_exact(0.35, 0.0)).unwrap();
    let err = s.advance(&Kepler, 10.0).unwrap_err();
    assert!(
        matches!(err, OdeError::MaxSteps { max_steps: 10, h, .. } if h > 0.0 && h.is_finite()),
        "{err:?}"
    );
    assert!(err.to_string().contains("h = "), "{err}");

    let mut s = Adams::new(Options::with_tol(1e-10)).unwrap();
    s.restart(&BlowUp, 0.0, &[1.0]).unwrap();
    let err = s.advance(&BlowUp, 2.0).unwrap_err();
    println!("blow-up: {err:?}");
    assert!(
        matches!(err, OdeError::StepTooSmall { t, .. } if (t - 1.0).abs() < 1e-3)
            || matches!(err, OdeError::NonFinite { t, .. } if (t - 1.0).abs() < 1e-3),
        "{err:?}"
    );

    let bad = |o: Options| match Adams::new(o) {
        Err(OdeError::BadOption { field, .. }) => field,
        other => panic!("accepted: {other:?}"),
    };
    assert_eq!(bad(Options::with_tol(-1.0)), "rtol");
    assert_eq!(
        bad(Options {
            atol: f64::NAN,
            ..Options::default()
        }),
        "atol"
    );
    assert_eq!(
        bad(Options {
            max_order: 13,
            ..Options::default()
        }),
        "max_order"
    );
    assert_eq!(
        bad(Options {
            h_max: 0.0,
            ..Options::default()
        }),
        "h_max"
    );
    assert_eq!(
        bad(Options {
            fixed: Some((0.1, 0)),
            ..Options::default()
        }),
        "fixed.1 (order)"
    );
    assert_eq!(
        bad(Options {
            h_init: Some(-1.0),
            ..Options::default()
        }),
        "h_init"
    );
}

#[test]
fn analytic_dop853_cos_endpoint() {
    // y' = cos t depends on t only: catches the stage-12 bug of ode_solvers 0.6.2.
    let sys = SineEvents {
        spec: EventSpec {
            direction: Direction::Either,
            terminal: false,
        },
    };
    for t_end in [1.0, 10.0, 37.5, -20.0] {
        let mut d = Dop853::new(Options::with_tol(1e-12)).unwrap();
        d.restart(&sys, 0.0, &[0.0]).unwrap();
        assert_eq!(d.advance(&sys, t_end).unwrap(), Stop::Reached);
        assert_eq!(d.t(), t_end);
        let err = (d.y()[0] - f64::sin(t_end)).abs();
        assert!(err < 1e-11, "t_end = {t_end}: error {err:e}");
    }
}

#[test]
fn analytic_dop853_events_and_restart() {
    assert_roots_dop(Direction::Either, 0.5, 10.0, &[PI, 2.0 * PI, 3.0 * PI]);
    assert_roots_dop(Direction::Rising, 0.5, 10.0, &[2.0 * PI]);
    assert_roots_dop(Direction::Falling, 0.5, 10.0, &[PI, 3.0 * PI]);
    assert_roots_dop(Direction::Either, 10.0, 0.5, &[3.0 * PI, 2.0 * PI, PI]);

    let opts = Options {
        h_init: Some(1.0),
        ..Options::with_tol(1e-10)
    };
    let mut d = Dop853::new(opts).unwrap();
    d.restart(&TwoClose, 0.0, &[0.0]).unwrap();
    assert_eq!(d.advance(&TwoClose, 1.0).unwrap(), Stop::Reached);
    assert_eq!(d.stats().accepted_steps, 1);
    assert_roots(&log_times(&d), &[0.4, 0.6]);

    // Terminal event, mode switch and restart, against the analytic solution.
    let t_j = 2.3;
    let sys = Jump {
        t_j,
        forced: Cell::new(false),
    };
    let mut d = Dop853::new(Options::with_tol(1e-12)).unwrap();
    d.restart(&sys, 0.0, &[1.0, 0.0]).unwrap();
    let Stop::Event(hit) = d.advance(&sys, 9.0).unwrap() else {
        panic!("jump not detected")
    };
    assert!((hit.t - t_j).abs() <= 4.0 * f64::EPSILON * t_j);
    sys.forced.set(true);
    d.restart(&sys, hit.t, &hit.y).unwrap();
    assert_eq!(d.advance(&sys, 9.0).unwrap(), Stop::Reached);
    let ex = jump_exact(t_j, 9.0);
    for (a, e) in d.y().iter().zip(&ex) {
        assert!((a - e).abs() <= 1e-10, "{a} vs exact {e}");
    }
    assert_eq!(d.stats().restarts, 1);
}

fn assert_roots_dop(dir: Direction, t0: f64, t1: f64, exact: &[f64]) {
    let sys = SineEvents {
        spec: EventSpec {
            direction: dir,
            terminal: false,
        },
    };
    let mut d = Dop853::new(Options::with_tol(1e-12)).unwrap();
    d.restart(&sys, t0, &[t0.sin()]).unwrap();
    assert_eq!(d.advance(&sys, t1).unwrap(), Stop::Reached);
    assert_roots(&log_times(&d), exact);
}

#[test]
fn analytic_adams_vs_dop853_nonautonomous() {
    // y' = y cos t: y = exp(sin t).
    let t_end = 25.0;
    let mut a = Adams::new(Options::with_tol(1e-12)).unwrap();
    a.restart(&ExpSin, 0.0, &[1.0]).unwrap();
    a.advance(&ExpSin, t_end).unwrap();
    let mut d = Dop853::new(Options::with_tol(1e-12)).unwrap();
    d.restart(&ExpSin, 0.0, &[1.0]).unwrap();
    d.advance(&ExpSin, t_end).unwrap();
    let exact = t_end.sin().exp();
    let (ea, ed) = (a.y()[0] - exact, d.y()[0] - exact);
    println!("y cos t: Adams error {ea:.3e}, DOP853 error {ed:.3e}");
    assert!(ea.abs() < 1e-10 && ed.abs() < 1e-10 && (a.y()[0] - d.y()[0]).abs() < 1e-10);
}

#[test]
fn regress_dop853_errors() {
    let mut d = Dop853::new(Options::with_tol(1e-10)).unwrap();
    d.restart(&SqrtRhs, 0.0, &[0.0]).unwrap();
    let err = d.advance(&SqrtRhs, 2.0).unwrap_err();
    assert!(
        matches!(err, OdeError::NonFinite { t, .. } if t > 1.0),
        "{err:?}"
    );
    let opts = Options {
        max_steps: 10,
        ..Options::with_tol(1e-12)
    };
    let mut d = Dop853::new(opts).unwrap();
    d.restart(&Kepler, 0.0, &kepler_exact(0.35, 0.0)).unwrap();
    let err = d.advance(&Kepler, 10.0).unwrap_err();
    assert!(
        matches!(err, OdeError::MaxSteps { max_steps: 10, .. }),
        "{err:?}"
    );
    assert!(matches!(
        Dop853::new(Options::with_tol(0.0)),
        Err(OdeError::BadOption { field: "rtol", .. })
    ));
}

#[test]
fn regress_adams_order_cap_and_h_max() {
    let opts = Options {
        max_order: 5,
        ..Options::with_tol(1e-12)
    };
    let mut s = Adams::new(opts).unwrap();
    s.restart(&Kepler, 0.0, &kepler_exact(0.35, 0.0)).unwrap();
    s.advance(&Kepler, 5.0).unwrap();
    assert_eq!(s.stats().max_order_used, 5);

    let opts = Options {
        h_max: 0.01,
        ..Options::with_tol(1e-6)
    };
    let mut s = Adams::new(opts).unwrap();
    s.restart(&Growth, 0.0, &[1.0]).unwrap();
    s.advance(&Growth, 1.0).unwrap();
    assert!(s.stats().accepted_steps >= 100);
    assert!((s.y()[0] - 1f64.exp()).abs() < 1e-6);
}

/// `y' = 1` with the event `g = (t − c)² − d²`: two roots `c ± d` far closer together than
/// any sampling of one (huge) step. With its rate `dg/dt = 2 (t − c)` supplied, the Hermite
/// model of `g` over the step flags the interior minimum and both roots are found.
struct CloseRoots {
    with_rate: bool,
    /// [`OdeSystem::event_subintervals`] (the default 4 when `None`).
    subintervals: Option<usize>,
}

impl OdeSystem for CloseRoots {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = 1.0;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        (y[0] - 0.3).powi(2) - 1e-6
    }
    fn event_rate(&self, _i: usize, _t: f64, y: &[f64], dy: &[f64]) -> Option<f64> {
        self.with_rate.then(|| 2.0 * (y[0] - 0.3) * dy[0])
    }
    fn event_subintervals(&self) -> usize {
        self.subintervals.unwrap_or(4)
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: false,
        }
    }
}

#[test]
fn analytic_adams_event_rate_finds_roots_closer_than_the_sampling() {
    let run = |with_rate: bool| {
        let sys = CloseRoots {
            with_rate,
            subintervals: None,
        };
        let mut a = Adams::new(Options::with_tol(1e-10)).unwrap();
        a.restart(&sys, 0.0, &[0.0]).unwrap();
        assert_eq!(a.advance(&sys, 1.0).unwrap(), Stop::Reached);
        log_times(&a)
    };
    // Without the rate the pair (0.299, 0.301) hides inside one sample interval.
    assert!(run(false).is_empty(), "{:?}", run(false));
    let found = run(true);
    assert_roots(&found, &[0.3 - 1e-3, 0.3 + 1e-3]);
}

/// With the event sampled at the step ends only (`event_subintervals() == 1`, as the
/// switching function of the SPSD shooting is), the Hermite check on the rates still
/// separates the close pair, through both the stepper and the trajectory driver; without
/// the rate the pair is missed, as with four sub-intervals.
#[test]
fn analytic_step_end_sampling_with_rates_finds_the_close_pair() {
    let run = |with_rate: bool| {
        let sys = CloseRoots {
            with_rate,
            subintervals: Some(1),
        };
        let mut a = Adams::new(Options::with_tol(1e-10)).unwrap();
        a.restart(&sys, 0.0, &[0.0]).unwrap();
        assert_eq!(a.advance(&sys, 1.0).unwrap(), Stop::Reached);
        log_times(&a)
    };
    assert!(run(false).is_empty(), "{:?}", run(false));
    assert_roots(&run(true), &[0.3 - 1e-3, 0.3 + 1e-3]);
    let mut sys = CloseRoots {
        with_rate: true,
        subintervals: Some(1),
    };
    let mut st = Adams::new(Options::with_tol(1e-10)).unwrap();
    let tr = smartdust::ode::solve_dense_with(&mut st, &mut sys, 0.0, &[0.0], 1.0, |_, _, _, _| {
        smartdust::ode::Action::Continue
    })
    .unwrap();
    let t: Vec<f64> = tr.events.iter().map(|e| e.t).collect();
    assert_roots(&t, &[0.3 - 1e-3, 0.3 + 1e-3]);
}
