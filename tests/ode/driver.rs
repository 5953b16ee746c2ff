//! The trajectory driver (`solve_dense`): dense output against analytic solutions and the
//! steppers' own results, vector `atol`, events that stop, continue or jump, the
//! max-check interval, and the round-off test.

use super::{kepler_exact, ExpSin, Kepler};
use smartdust::ode::{
    solve_dense, solve_dense_with, Action, Adams, AnyStepper, Direction, Dop853, EventSpec,
    OdeError, OdeSystem, Options, Roundoff, Stepper, Stop, Termination,
};
use std::f64::consts::PI;

#[test]
fn analytic_driver_dense_output_kepler_both_steppers() {
    // 3 revolutions of an e = 0.35 orbit; 600 points read back from the trajectory.
    let e = 0.35;
    let y0 = kepler_exact(e, 0.0);
    let t_end = 6.0 * PI;
    for (name, dop, bound) in [("adams", false, 1e-9), ("dop853", true, 2e-5)] {
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-12)).unwrap();
        let tr = solve_dense(&mut st, &Kepler, 0.0, &y0, t_end).unwrap();
        assert_eq!(tr.termination, Termination::Reached);
        assert_eq!(tr.t_final, t_end);
        assert_eq!(tr.dense.len(), tr.stats.accepted_steps);
        let ts: Vec<f64> = (0..=600).map(|j| t_end * j as f64 / 600.0).collect();
        let ys = tr.at(&ts).unwrap();
        let worst = ts
            .iter()
            .zip(&ys)
            .map(|(&t, y)| {
                let ex = kepler_exact(e, t);
                (0..4).map(|c| (y[c] - ex[c]).abs()).fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        println!("{name}: worst dense error {worst:.3e}, {:?}", tr.stats);
        // Adams: INTRP at the method's order; DOP853: cubic Hermite (order 3).
        assert!(worst < bound, "{name}: {worst:e}");
        assert_eq!(ys[600], tr.y_final);
        assert_eq!(ys[0], y0.to_vec());
        assert!(matches!(
            tr.eval(t_end * 1.001, &mut [0.0; 4]),
            Err(OdeError::OutsideSpan { .. })
        ));
    }
}

#[test]
fn regress_driver_without_events_is_bitwise_advance() {
    // With no events the driver takes exactly the steps `advance` takes: the same final
    // state bit for bit, the same counts, and its dense output at every step end equals the
    // state there.
    let e = 0.6;
    let y0 = kepler_exact(e, 0.0);
    let mut a = Adams::new(Options::with_tol(1e-11)).unwrap();
    a.restart(&Kepler, 0.0, &y0).unwrap();
    let mut ends = Vec::new();
    loop {
        let stop = a.step(&Kepler, 20.0).unwrap();
        ends.push((a.t(), a.y().to_vec()));
        if stop == Stop::Reached {
            break;
        }
    }
    let mut b = Adams::new(Options::with_tol(1e-11)).unwrap();
    let tr = solve_dense(&mut b, &Kepler, 0.0, &y0, 20.0).unwrap();
    assert_eq!(tr.y_final, a.y().to_vec());
    assert_eq!(tr.stats, a.stats());
    let mut out = [0.0; 4];
    for (t, y) in &ends {
        tr.eval(*t, &mut out).unwrap();
        assert_eq!(out.to_vec(), *y, "at t = {t}");
    }
}

#[test]
fn analytic_driver_backward_in_time() {
    // y = exp(sin t) from t = 5 back to t = -1.
    let y5 = [5f64.sin().exp()];
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let tr = solve_dense(&mut st, &ExpSin, 5.0, &y5, -1.0).unwrap();
    assert_eq!(tr.t_final, -1.0);
    let mut out = [0.0];
    for j in 0..=60 {
        let t = 5.0 - 0.1 * j as f64;
        tr.eval(t, &mut out).unwrap();
        assert!(
            (out[0] - t.sin().exp()).abs() < 1e-10,
            "t = {t}: {}",
            out[0]
        );
    }
}

/// Two uncoupled decays on very different scales: `y1 = 1e6·e^{−t}`, `y2 = 1e−6·e^{−2t}`.
struct TwoScales;
impl OdeSystem for TwoScales {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -y[0];
        dy[1] = -2.0 * y[1];
    }
}

#[test]
fn analytic_vector_atol_per_component() {
    let y0 = [1e6, 1e-6];
    let t_end: f64 = 3.0;
    let exact = [1e6 * (-t_end).exp(), 1e-6 * (-2.0 * t_end).exp()];
    for dop in [false, true] {
        let run = |atol: f64, atol_vec: Option<Vec<f64>>| {
            let opts = Options {
                rtol: 1e-13,
                atol,
                atol_vec,
                ..Options::default()
            };
            let mut st = AnyStepper::new(dop, opts).unwrap();
            solve_dense(&mut st, &TwoScales, 0.0, &y0, t_end).unwrap()
        };
        let rel = |tr: &smartdust::ode::Trajectory, c: usize| {
            ((tr.y_final[c] - exact[c]) / exact[c]).abs()
        };
        // A vector of equal entries is the scalar tolerance, bit for bit.
        let s = run(1e-9, None);
        let v = run(1.0, Some(vec![1e-9, 1e-9]));
        assert_eq!(s.y_final, v.y_final, "dop853 = {dop}");
        assert_eq!(s.stats, v.stats, "dop853 = {dop}");
        // Resolving the 1e-6-sized component needs a tiny atol; a vector atol applies it
        // to that component alone and keeps the large one loose, for less work than the
        // tiny scalar atol.
        let all_tight = run(1e-18, None);
        let mixed = run(1.0, Some(vec![1e-3, 1e-18]));
        println!(
            "dop853 = {dop}: scalar atol 1e-18: y2 rel err {:.2e}, {} evals; \
             atol_vec [1e-3, 1e-18]: y1 rel err {:.2e}, y2 rel err {:.2e}, {} evals",
            rel(&all_tight, 1),
            all_tight.stats.rhs_evals,
            rel(&mixed, 0),
            rel(&mixed, 1),
            mixed.stats.rhs_evals
        );
        assert!(rel(&mixed, 1) < 1e-8);
        assert!(rel(&mixed, 0) < 1e-6);
        assert!(mixed.stats.rhs_evals < all_tight.stats.rhs_evals);
    }
    // Validation names the field.
    let bad = Options {
        atol_vec: Some(vec![1e-9, 0.0]),
        ..Options::default()
    };
    assert!(matches!(
        Adams::new(bad),
        Err(OdeError::BadOption {
            field: "atol_vec[_]",
            ..
        })
    ));
    let short = Options {
        atol_vec: Some(vec![1e-9]),
        ..Options::default()
    };
    for dop in [false, true] {
        let mut st = AnyStepper::new(dop, short.clone()).unwrap();
        let r = solve_dense(&mut st, &TwoScales, 0.0, &y0, 1.0);
        assert!(matches!(
            r,
            Err(OdeError::BadOption {
                field: "atol_vec.len()",
                ..
            })
        ));
    }
}

/// Ball under unit gravity, `(h, v)`; event `g = h`, falling.
struct Ball;
impl OdeSystem for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -1.0;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        y[0]
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Falling,
            terminal: false,
        }
    }
}

/// Bounce times of a ball dropped from height 1 with restitution `c`: the first impact at
/// `√2`, then flights of `2·√2·c^k`.
fn bounce_times(c: f64, n: usize) -> Vec<f64> {
    let mut t = 2f64.sqrt();
    let mut out = vec![t];
    for k in 1..n {
        t += 2.0 * 2f64.sqrt() * c.powi(k as i32);
        out.push(t);
    }
    out
}

#[test]
fn analytic_driver_jump_map_bouncing_ball() {
    // Each impact maps v → −c·v (a state jump) and restarts the stepper; the root just
    // handled (h = 0 after the jump) must never trigger again.
    let c = 0.8;
    let t_end = 12.0;
    let expect: Vec<f64> = bounce_times(c, 40)
        .into_iter()
        .filter(|&t| t < t_end)
        .collect();
    for dop in [false, true] {
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-12)).unwrap();
        let mut sys = Ball;
        let tr = solve_dense_with(&mut st, &mut sys, 0.0, &[1.0, 0.0], t_end, |_, _, _, y| {
            y[1] *= -c;
            Action::Jump
        })
        .unwrap();
        let got: Vec<f64> = tr.events.iter().map(|e| e.t).collect();
        assert_eq!(got.len(), expect.len(), "dop853 = {dop}: {got:?}");
        for (g, e) in got.iter().zip(&expect) {
            assert!((g - e).abs() < 1e-9, "dop853 = {dop}: {g} vs {e}");
        }
        assert!(tr.events.iter().all(|e| e.jumped()));
        assert_eq!(tr.stats.restarts, expect.len());
        assert_eq!(tr.stats.events_located, expect.len());
        let last = tr.events.last().unwrap();
        let after = last.y_after.as_ref().unwrap();
        assert_eq!(after[1], -c * last.y[1]);
        // At a jump the trajectory gives the state after it.
        let mut out = [0.0; 2];
        tr.eval(last.t, &mut out).unwrap();
        assert_eq!(out.to_vec(), *after);
        // Energy after the last bounce: v² = 2·c^(2n) at h = 0, conserved in flight.
        let n = expect.len() as i32;
        let en = 0.5 * tr.y_final[1].powi(2) + tr.y_final[0];
        assert!((en - c.powi(2 * n)).abs() < 1e-9, "dop853 = {dop}: {en}");
        println!("dop853 = {dop}: {} bounces, {:?}", got.len(), tr.stats);
    }
}

/// `y' = s·1` with the sign `s` a control mode switched by events at `y = 1` (rising) and
/// `y = 0` (falling): a sawtooth with switches at t = 1, 2, 3, …
struct Thermostat {
    heating: bool,
}
impl OdeSystem for Thermostat {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = if self.heating { 1.0 } else { -1.0 };
    }
    fn n_events(&self) -> usize {
        2
    }
    fn event(&self, i: usize, _t: f64, y: &[f64]) -> f64 {
        if i == 0 {
            y[0] - 1.0
        } else {
            y[0]
        }
    }
    fn event_spec(&self, i: usize) -> EventSpec {
        EventSpec {
            direction: if i == 0 {
                Direction::Rising
            } else {
                Direction::Falling
            },
            terminal: false,
        }
    }
}

#[test]
fn analytic_driver_mode_switch_and_stop() {
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let mut sys = Thermostat { heating: true };
    let tr = solve_dense_with(&mut st, &mut sys, 0.0, &[0.0], 10.5, |s, i, t, _| {
        if t > 7.5 {
            return Action::Stop;
        }
        s.heating = i == 1;
        Action::Jump
    })
    .unwrap();
    let times: Vec<f64> = tr.events.iter().map(|e| e.t).collect();
    println!("switches {times:?}, {:?}", tr.stats);
    assert_eq!(times.len(), 8);
    for (k, t) in times.iter().enumerate() {
        assert!((t - (k + 1) as f64).abs() < 1e-12, "{t}");
    }
    assert_eq!(
        tr.termination,
        Termination::Event {
            index: 1,
            t: times[7]
        }
    );
    assert_eq!(tr.t_final, times[7]);
    assert!(tr.y_final[0].abs() < 1e-12);
    let mut out = [0.0];
    tr.eval(2.5, &mut out).unwrap();
    assert!((out[0] - 0.5).abs() < 1e-12);
    assert!(tr.eval(8.5, &mut out).is_err());
    assert_eq!(tr.stats.restarts, 7);
}

/// `y' = 0` with the event `g(t) = |t − 37| − 0.5`, negative only on (36.5, 37.5): a short
/// "eclipse" far inside one long step.
struct Pulse {
    max_check: f64,
}
impl OdeSystem for Pulse {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = 0.0;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, t: f64, _y: &[f64]) -> f64 {
        (t - 37.0).abs() - 0.5
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: false,
        }
    }
    fn event_max_check(&self, _i: usize) -> f64 {
        self.max_check
    }
}

#[test]
fn analytic_max_check_interval_finds_short_pulse() {
    for dop in [false, true] {
        let run = |max_check: f64| {
            let mut st = AnyStepper::new(dop, Options::with_tol(1e-10)).unwrap();
            solve_dense(&mut st, &Pulse { max_check }, 0.0, &[1.0], 1000.0).unwrap()
        };
        // Without a max-check interval the pulse falls between the samples of the few
        // long steps and is lost ...
        let blind = run(f64::INFINITY);
        assert!(blind.events.is_empty(), "{:?}", blind.events);
        assert!(blind.stats.accepted_steps < 30);
        // ... with 0.9 (shorter than the pulse) both edges are found, to round-off.
        let seen = run(0.9);
        let t: Vec<f64> = seen.events.iter().map(|e| e.t).collect();
        println!("dop853 = {dop}: edges {t:?}, {:?}", seen.stats);
        assert_eq!(t.len(), 2);
        assert!((t[0] - 36.5).abs() < 1e-12 && (t[1] - 37.5).abs() < 1e-12);
        assert_eq!(seen.stats.accepted_steps, blind.stats.accepted_steps);
    }
    let mut st = Adams::new(Options::default()).unwrap();
    assert!(matches!(
        solve_dense(&mut st, &Pulse { max_check: 0.0 }, 0.0, &[1.0], 1.0),
        Err(OdeError::BadOption {
            field: "event_max_check",
            ..
        })
    ));
}

#[test]
fn regress_driver_work_counts_snapshot() {
    // Pinned work of two standard runs, so that any change in cost shows here.
    // Kepler e = 0.35, 10 revolutions, rtol = atol = 1e-12, Adams:
    let y0 = kepler_exact(0.35, 0.0);
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let tr = solve_dense(&mut st, &Kepler, 0.0, &y0, 20.0 * PI).unwrap();
    println!("kepler: {:?}", tr.stats);
    let s = tr.stats;
    assert_eq!(
        (
            s.rhs_evals,
            s.accepted_steps,
            s.rejected_steps,
            s.events_located,
            s.restarts,
            s.max_order_used
        ),
        KEPLER_SNAPSHOT
    );
    // The bouncing ball (c = 0.8, t ≤ 12), Adams at 1e-12: 13 jumps, 13 restarts.
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let tr = solve_dense_with(&mut st, &mut Ball, 0.0, &[1.0, 0.0], 12.0, |_, _, _, y| {
        y[1] *= -0.8;
        Action::Jump
    })
    .unwrap();
    println!("ball: {:?}", tr.stats);
    let s = tr.stats;
    assert_eq!(
        (
            s.rhs_evals,
            s.accepted_steps,
            s.rejected_steps,
            s.events_located,
            s.restarts,
            s.max_order_used
        ),
        BALL_SNAPSHOT
    );
}

#[test]
fn regress_driver_dop853_computes_no_step_past_a_jump() {
    // DOP853 integrates ahead of the driver; with the event hidden from it, every step it
    // computed past a bounce used to be thrown away at the restart (up to the 32-step cap).
    // It now ends its run at the sign change, so every accepted step is a piece of the
    // trajectory: accepted steps = dense pieces.
    let mut st = Dop853::new(Options::with_tol(1e-10)).unwrap();
    let tr = solve_dense_with(&mut st, &mut Ball, 0.0, &[1.0, 0.0], 12.0, |_, _, _, y| {
        y[1] *= -0.8;
        Action::Jump
    })
    .unwrap();
    println!("ball dop853: {:?}, {} pieces", tr.stats, tr.dense.len());
    assert_eq!((tr.events.len(), tr.stats.restarts), (13, 13));
    assert_eq!(tr.stats.accepted_steps, tr.dense.len());
    for (k, (ev, t)) in tr.events.iter().zip(bounce_times(0.8, 13)).enumerate() {
        assert!((ev.t - t).abs() < 1e-8, "bounce {k}: {} vs {t}", ev.t);
    }
}

/// `(rhs_evals, accepted, rejected, events, restarts, max_order)`, measured with this
/// build and pinned.
const KEPLER_SNAPSHOT: (usize, usize, usize, usize, usize, usize) = (4636, 2313, 9, 0, 0, 12);
// Was (688, 337, 0, 13, 13, 4): the 13 restarts after the bounces now rebuild their
// history from one DOP853 step (order 8) instead of climbing from order 1.
const BALL_SNAPSHOT: (usize, usize, usize, usize, usize, usize) = (363, 39, 1, 13, 13, 8);

#[test]
fn analytic_roundoff_test_at_rtol_1e_14() {
    // Ten revolutions of a Kepler orbit: rtol = atol = 1e-14 asks for a local accuracy
    // (1e-14/32) below double precision. STEP block 0 sees it.
    let y0 = kepler_exact(0.35, 0.0);
    let t_end = 20.0 * PI;
    let opts = |tol: f64, roundoff: Roundoff| Options {
        rtol: tol,
        atol: tol,
        roundoff,
        ..Options::default()
    };
    let mut st = Adams::new(opts(1e-14, Roundoff::Fail)).unwrap();
    let err = solve_dense(&mut st, &Kepler, 0.0, &y0, t_end).unwrap_err();
    println!("Fail  : {err}");
    let OdeError::ToleranceBelowRoundoff { t, rtol, rtol_min } = err else {
        panic!("{err:?}")
    };
    assert_eq!((t, rtol), (0.0, 1e-14));
    assert!(rtol_min > 1e-14 && rtol_min < 1e-12, "{rtol_min:e}");

    let mut st = Adams::new(opts(1e-14, Roundoff::Report)).unwrap();
    let rep = solve_dense(&mut st, &Kepler, 0.0, &y0, t_end).unwrap();
    let lim = rep.roundoff.expect("round-off not reported");
    println!("Report: {lim:?}, {:?}", rep.stats);
    assert!(lim.count > 0 && lim.rtol_min > 1e-14);

    let mut st = Adams::new(opts(1e-14, Roundoff::Raise)).unwrap();
    let raised = solve_dense(&mut st, &Kepler, 0.0, &y0, t_end).unwrap();
    let lim_r = raised.roundoff.expect("round-off not reported");
    println!("Raise : {lim_r:?}, {:?}", raised.stats);
    assert!(raised.stats.rhs_evals < rep.stats.rhs_evals);
    let ex = kepler_exact(0.35, t_end);
    let err_r = (0..4)
        .map(|c| (raised.y_final[c] - ex[c]).abs())
        .fold(0.0, f64::max);
    println!("Raise : final error {err_r:.2e}");
    assert!(err_r < 1e-9);

    // rtol = 1e-12 (what the SPSD solver uses) is not affected, under any policy.
    for policy in [Roundoff::Report, Roundoff::Raise, Roundoff::Fail] {
        let mut st = Adams::new(opts(1e-12, policy)).unwrap();
        let tr = solve_dense(&mut st, &Kepler, 0.0, &y0, t_end).unwrap();
        assert_eq!(tr.roundoff, None);
        let mut plain = Adams::new(Options::with_tol(1e-12)).unwrap();
        plain.restart(&Kepler, 0.0, &y0).unwrap();
        plain.advance(&Kepler, t_end).unwrap();
        assert_eq!(tr.y_final, plain.y().to_vec());
    }
    // DOP853 ignores the policy.
    let mut d = Dop853::new(opts(1e-14, Roundoff::Fail)).unwrap();
    assert!(solve_dense(&mut d, &Kepler, 0.0, &y0, 1.0).is_ok());
}
