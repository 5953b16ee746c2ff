//! The driver with an [`Observer`] (`drive_observed`): run-time breakpoints against the
//! fixed [`Plan`], a stop request, a step flown again with forced points, and a root the
//! observer located itself; with no overruling it is the plain driver bit for bit.

use smartdust::ode::{
    drive, drive_observed, solve_dense_with, Action, Adams, AnyStepper, Direction, EventSpec,
    Observer, OdeSystem, Options, Plan, StepView, Termination, Verdict,
};

/// `y' = −k y` (k switched at breakpoints) with a falling event `y − level` that halves
/// `y` (a jump).
struct Decay {
    k: f64,
    level: f64,
}

impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -self.k * y[0];
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        y[0] - self.level
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Falling,
            terminal: false,
        }
    }
}

fn halve(s: &mut Decay, _: usize, _: f64, y: &mut [f64]) -> Action {
    y[0] *= 0.5;
    s.level *= 0.25;
    Action::Jump
}

/// Breakpoints every `every` (decided at run time), `k` doubled at each; the event halves.
struct Every {
    every: f64,
    next: f64,
    steps: usize,
    stop_after: Option<usize>,
    refly_at_step: Option<usize>,
    inject_at_step: Option<usize>,
    reflown: bool,
}

impl Every {
    fn new(every: f64) -> Self {
        Self {
            every,
            next: every,
            steps: 0,
            stop_after: None,
            refly_at_step: None,
            inject_at_step: None,
            reflown: false,
        }
    }
}

impl Observer<Decay> for Every {
    fn on_event(&mut self, sys: &mut Decay, i: usize, t: f64, y: &mut [f64]) -> Action {
        halve(sys, i, t, y)
    }
    fn next_break(&mut self, _sys: &Decay, _t: f64) -> Option<f64> {
        Some(self.next)
    }
    fn on_break(&mut self, sys: &mut Decay, t: f64, _y: &mut [f64]) -> Action {
        assert_eq!(t, self.next);
        sys.k *= 2.0;
        self.next += self.every;
        Action::Jump
    }
    fn check(&mut self, _sys: &Decay, step: &StepView<'_>) -> Verdict {
        self.steps += 1;
        if self.refly_at_step == Some(self.steps) && !self.reflown {
            self.reflown = true;
            return Verdict::Refly(vec![0.5 * (step.ta + step.upto)]);
        }
        if self.inject_at_step == Some(self.steps) {
            return Verdict::Root {
                index: 0,
                t: 0.5 * (step.ta + step.upto),
            };
        }
        if self.stop_after == Some(self.steps) {
            return Verdict::StopAfter;
        }
        Verdict::Accept
    }
}

fn sys() -> Decay {
    Decay { k: 1.0, level: 0.5 }
}

#[test]
fn regress_observer_without_breaks_is_bitwise_solve_dense_with() {
    struct Plain;
    impl Observer<Decay> for Plain {
        fn on_event(&mut self, s: &mut Decay, i: usize, t: f64, y: &mut [f64]) -> Action {
            halve(s, i, t, y)
        }
    }
    for dop in [false, true] {
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-11)).unwrap();
        let a = solve_dense_with(&mut st, &mut sys(), 0.0, &[1.0], 5.0, halve).unwrap();
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-11)).unwrap();
        let b = drive_observed(&mut st, &mut sys(), 0.0, &[1.0], 5.0, true, &mut Plain).unwrap();
        assert_eq!(a, b, "dop853 {dop}");
        assert!(a.events.len() >= 3, "{}", a.events.len());
    }
}

#[test]
fn regress_observer_run_time_breaks_are_bitwise_the_plan() {
    let breaks = [0.75, 1.5, 2.25, 3.0, 3.75, 4.5];
    for dop in [false, true] {
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-11)).unwrap();
        let plan = Plan {
            breaks: &breaks,
            keep_dense: true,
        };
        let a = drive(
            &mut st,
            &mut sys(),
            0.0,
            &[1.0],
            5.0,
            plan,
            halve,
            |s, _, _, _| {
                s.k *= 2.0;
                Action::Jump
            },
        )
        .unwrap();
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-11)).unwrap();
        let mut obs = Every::new(0.75);
        let b = drive_observed(&mut st, &mut sys(), 0.0, &[1.0], 5.0, true, &mut obs).unwrap();
        assert_eq!(a.y_final, b.y_final, "dop853 {dop}");
        assert_eq!(a.events, b.events);
        assert_eq!(a.stats, b.stats);
        assert_eq!(b.stats.restarts, breaks.len() + b.events.len());
        // Every breakpoint is a step end.
        let ends: Vec<f64> = b.dense.step_ends().collect();
        assert!(breaks.iter().all(|t| ends.contains(t)), "{ends:?}");
    }
}

#[test]
fn analytic_observer_stop_refly_and_injected_root() {
    // Stop after the 5th step: the trajectory ends at that step's end.
    let mut st = Adams::new(Options::with_tol(1e-11)).unwrap();
    let mut obs = Every::new(10.0);
    obs.stop_after = Some(5);
    let tr = drive_observed(&mut st, &mut sys(), 0.0, &[1.0], 5.0, false, &mut obs).unwrap();
    assert_eq!(tr.termination, Termination::Observer { t: tr.t_final });
    assert_eq!(tr.stats.accepted_steps, 5);
    assert!(tr.t_final < 5.0);

    // Re-fly the 3rd step landing on its midpoint: one more restart, the midpoint is a
    // step end, and the solution is still exp(−t) (no break, no event before t = ln 2).
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let mut obs = Every::new(10.0);
    obs.refly_at_step = Some(3);
    let mut s = Decay {
        k: 1.0,
        level: 1e-9,
    };
    let tr = drive_observed(&mut st, &mut s, 0.0, &[1.0], 0.6, true, &mut obs).unwrap();
    assert!(obs.reflown);
    assert_eq!(tr.stats.restarts, 1);
    assert!(
        (tr.y_final[0] - (-0.6f64).exp()).abs() < 1e-11,
        "{}",
        tr.y_final[0]
    );
    assert_eq!(tr.dense.len(), tr.stats.accepted_steps - 1); // the discarded step

    // A root the observer located itself (the 4th step's midpoint) is handled as one.
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let mut obs = Every::new(10.0);
    obs.inject_at_step = Some(4);
    let mut s = Decay {
        k: 1.0,
        level: 1e-9,
    };
    let tr = drive_observed(&mut st, &mut s, 0.0, &[1.0], 0.6, true, &mut obs).unwrap();
    assert_eq!(tr.events.len(), 1);
    let ev = &tr.events[0];
    assert!(ev.jumped() && (ev.y[0] - (-ev.t).exp()).abs() < 1e-11);
    assert_eq!(ev.y_after.as_ref().unwrap()[0], 0.5 * ev.y[0]);
    assert!((tr.y_final[0] - 0.5 * (-0.6f64).exp()).abs() < 1e-11);
}
