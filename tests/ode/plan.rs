//! The driver's [`Plan`]: prescribed breakpoints (a piecewise-defined system switched at
//! given times) and the keep-only-the-last-step mode, against the hand-written restart
//! loop they replace and against closed forms; event rates at a restart cost no extra
//! evaluation with Adams.

use smartdust::ode::{
    drive, Action, Adams, AnyStepper, Direction, EventSpec, OdeError, OdeSystem, Options, Plan,
    Stepper, Stop, Termination,
};

/// `y' = −k y` with `k` chosen per segment (the prescribed switches of a bang-bang law).
struct Decay {
    k: f64,
}

impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -self.k * y[0];
    }
}

const BREAKS: [f64; 3] = [0.7, 1.9, 2.5];
const RATES: [f64; 4] = [1.0, 3.0, 0.5, 2.0];

fn none<S>(_: &mut S, _: usize, _: f64, _: &mut [f64]) -> Action {
    Action::Continue
}

#[test]
fn regress_plan_breaks_are_bitwise_the_restart_loop() {
    let t_end = 4.0;
    for dop in [false, true] {
        // The loop the shooting flights used before: restart at each switch and advance to
        // the next one exactly.
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-11)).unwrap();
        let mut sys = Decay { k: RATES[0] };
        st.restart(&sys, 0.0, &[1.0]).unwrap();
        for (k, &t) in BREAKS.iter().chain([t_end].iter()).enumerate() {
            if k > 0 {
                sys.k = RATES[k];
                let y = st.y().to_vec();
                let t0 = st.t();
                st.restart(&sys, t0, &y).unwrap();
            }
            assert_eq!(st.advance(&sys, t).unwrap(), Stop::Reached);
        }
        let manual = (st.y()[0], st.stats());
        for keep_dense in [true, false] {
            let mut st = AnyStepper::new(dop, Options::with_tol(1e-11)).unwrap();
            let mut sys = Decay { k: RATES[0] };
            let plan = Plan {
                breaks: &BREAKS,
                keep_dense,
            };
            let tr = drive(
                &mut st,
                &mut sys,
                0.0,
                &[1.0],
                t_end,
                plan,
                none,
                |s, k, _, _| {
                    s.k = RATES[k + 1];
                    Action::Jump
                },
            )
            .unwrap();
            assert_eq!(tr.termination, Termination::Reached);
            assert_eq!(tr.y_final[0], manual.0, "dop853 {dop}, keep {keep_dense}");
            assert_eq!(tr.stats.rhs_evals, manual.1.rhs_evals);
            assert_eq!(tr.stats.accepted_steps, manual.1.accepted_steps);
            assert_eq!(tr.stats.restarts, BREAKS.len());
            if keep_dense {
                assert_eq!(tr.dense.len(), tr.stats.accepted_steps);
                // Read back inside each segment against the closed form.
                let mut y = [0.0];
                for &t in &[0.3, 1.2, 2.2, 3.3] {
                    tr.eval(t, &mut y).unwrap();
                    let mut exact = 1.0_f64;
                    let mut t_prev = 0.0;
                    for (k, &b) in BREAKS.iter().chain([t_end].iter()).enumerate() {
                        let hi = b.min(t);
                        if hi > t_prev {
                            exact *= (-RATES[k] * (hi - t_prev)).exp();
                            t_prev = hi;
                        }
                    }
                    let bound = if dop { 1e-5 } else { 1e-9 };
                    assert!((y[0] - exact).abs() < bound, "t = {t}: {} vs {exact}", y[0]);
                }
            } else {
                assert_eq!(tr.dense.len(), 1, "only the last step is kept");
            }
        }
    }
}

#[test]
fn analytic_plan_break_jump_and_stop() {
    // A jump y → y + 1 at t = 1 (k = 1 throughout): y(2) = e⁻² + e⁻¹.
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let mut sys = Decay { k: 1.0 };
    let plan = Plan {
        breaks: &[1.0],
        keep_dense: true,
    };
    let tr = drive(
        &mut st,
        &mut sys,
        0.0,
        &[1.0],
        2.0,
        plan,
        none,
        |_, _, _, y| {
            y[0] += 1.0;
            Action::Jump
        },
    )
    .unwrap();
    let exact = (-2.0f64).exp() + (-1.0f64).exp();
    assert!((tr.y_final[0] - exact).abs() < 1e-11, "{}", tr.y_final[0]);
    // At the break the trajectory reads the state after the jump.
    let mut y = [0.0];
    tr.eval(1.0, &mut y).unwrap();
    assert!((y[0] - (1.0 + (-1.0f64).exp())).abs() < 1e-11);
    // A break handler that stops ends the integration there.
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    let plan = Plan {
        breaks: &[0.5, 1.5],
        keep_dense: false,
    };
    let tr = drive(
        &mut st,
        &mut sys,
        0.0,
        &[1.0],
        2.0,
        plan,
        none,
        |_, k, _, _| {
            if k == 1 {
                Action::Stop
            } else {
                Action::Continue
            }
        },
    )
    .unwrap();
    assert_eq!(tr.termination, Termination::Break { index: 1, t: 1.5 });
    assert_eq!(tr.t_final, 1.5);
    assert!((tr.y_final[0] - (-1.5f64).exp()).abs() < 1e-11);
    // Breakpoints out of order or outside the span are refused, naming the field.
    for bad in [[1.5, 0.5], [0.5, 2.5], [-0.1, 0.5], [0.5, f64::NAN]] {
        let plan = Plan {
            breaks: &bad,
            keep_dense: false,
        };
        let e = drive(&mut st, &mut sys, 0.0, &[1.0], 2.0, plan, none, none).unwrap_err();
        assert!(
            matches!(
                e,
                OdeError::BadOption {
                    field: "breaks",
                    ..
                }
            ),
            "{bad:?}: {e:?}"
        );
    }
}

/// `y' = 1` with the event `g = sin(4t)` and its rate, switching direction at each root.
struct Saw {
    s: f64,
}

impl OdeSystem for Saw {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
        dy[0] = self.s;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, t: f64, _y: &[f64]) -> f64 {
        (4.0 * t).sin()
    }
    fn event_rate(&self, _i: usize, t: f64, _y: &[f64], _dy: &[f64]) -> Option<f64> {
        Some(4.0 * (4.0 * t).cos())
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: false,
        }
    }
}

#[test]
fn regress_event_rates_at_a_restart_cost_no_extra_evaluation() {
    // Both steppers keep f(t, y) of each (re)start, which the driver uses for the event
    // rates: the trajectory's count is the stepper's own. (DOP853 did not hand it over
    // before the engine moved onto the driver: one more evaluation per start.)
    for dop in [false, true] {
        let mut st = AnyStepper::new(dop, Options::with_tol(1e-10)).unwrap();
        let before = st.stats().rhs_evals;
        let mut sys = Saw { s: 1.0 };
        let tr = drive(
            &mut st,
            &mut sys,
            0.0,
            &[0.0],
            3.0,
            Plan::default(),
            |s, _, _, _| {
                s.s = -s.s;
                Action::Jump
            },
            none,
        )
        .unwrap();
        // Roots of sin(4t) in (0, 3]: kπ/4, k = 1, 2, 3.
        assert_eq!(tr.events.len(), 3);
        for (k, ev) in tr.events.iter().enumerate() {
            let exact = (k + 1) as f64 * std::f64::consts::FRAC_PI_4;
            assert!((ev.t - exact).abs() < 1e-12, "{} vs {exact}", ev.t);
        }
        let own = st.stats().rhs_evals - before;
        assert_eq!(tr.stats.rhs_evals, own, "dop853 {dop}");
    }
}
