//! Either stepper behind one concrete type, chosen at run time.

use super::{
    Adams, DenseOutput, Dop853, EventHit, OdeError, OdeSystem, Options, RoundoffLimit, Stats,
    Stepper, Stop,
};

/// [`Adams`] or [`Dop853`], dispatched by `match` (the [`Stepper`] trait is generic, so it
/// is not object safe).
#[allow(clippy::large_enum_variant)] // one per flight, on the stack; boxing buys nothing
pub enum AnyStepper {
    Adams(Adams),
    Dop853(Dop853),
}

impl AnyStepper {
    /// A new Adams stepper (`dop853 = false`) or DOP853 stepper.
    pub fn new(dop853: bool, opts: Options) -> Result<Self, OdeError> {
        Ok(if dop853 {
            AnyStepper::Dop853(Dop853::new(opts)?)
        } else {
            AnyStepper::Adams(Adams::new(opts)?)
        })
    }
}

macro_rules! dispatch {
    ($s:expr, $st:ident => $body:expr) => {
        match $s {
            AnyStepper::Adams($st) => $body,
            AnyStepper::Dop853($st) => $body,
        }
    };
}

impl Stepper for AnyStepper {
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64]) -> Result<(), OdeError> {
        dispatch!(self, st => st.restart(sys, t, y))
    }
    fn step<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError> {
        dispatch!(self, st => st.step(sys, t_end))
    }
    fn advance<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError> {
        dispatch!(self, st => st.advance(sys, t_end))
    }
    fn t(&self) -> f64 {
        dispatch!(self, st => st.t())
    }
    fn y(&self) -> &[f64] {
        dispatch!(self, st => st.y())
    }
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        dispatch!(self, st => st.interpolate(t, out))
    }
    fn t_prev(&self) -> f64 {
        dispatch!(self, st => st.t_prev())
    }
    fn event_log(&self) -> &[EventHit] {
        dispatch!(self, st => st.event_log())
    }
    fn clear_event_log(&mut self) {
        dispatch!(self, st => st.clear_event_log())
    }
    fn stats(&self) -> Stats {
        dispatch!(self, st => st.stats())
    }
    fn push_dense(&self, out: &mut DenseOutput) {
        dispatch!(self, st => st.push_dense(out))
    }
    fn state_in_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), OdeError> {
        dispatch!(self, st => st.state_in_step(sys, t, out))
    }
    fn limit_lookahead(&mut self, steps: Option<usize>) {
        dispatch!(self, st => st.limit_lookahead(steps))
    }
    fn roundoff_limit(&self) -> Option<RoundoffLimit> {
        dispatch!(self, st => st.roundoff_limit())
    }
    fn start_derivative(&self) -> Option<&[f64]> {
        dispatch!(self, st => st.start_derivative())
    }
}
