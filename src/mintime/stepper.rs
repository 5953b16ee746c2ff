//! Step control of the deorbit's parameter walks ([`super::cold`], [`super::averaged_cold`]).

/// Step control of the parameter walks: steps of `step0` towards the target, the last one
/// cut to land on it; a failed step is halved, and a step that succeeded without a halving
/// grows by 1.5 (up to `step0`).
pub struct Stepper {
    step0: f64,
    step: f64,
    halvings: usize,
}

impl Stepper {
    pub(super) fn new(step0: f64) -> Self {
        Stepper {
            step0,
            step: step0,
            halvings: 0,
        }
    }

    /// The next parameter value from `at` towards `to`.
    pub(super) fn next(&self, at: f64, to: f64) -> f64 {
        if (to - at).abs() <= self.step.abs() * 1.0000001 {
            to
        } else {
            at + self.step
        }
    }

    /// A step converged.
    pub(super) fn accept(&mut self) {
        if self.halvings == 0 {
            self.step = (self.step * 1.5).clamp(-self.step0.abs(), self.step0.abs());
        }
        self.halvings = 0;
    }

    /// A step failed: halves it; returns the halvings since the last success.
    pub(super) fn halve(&mut self) -> usize {
        self.halvings += 1;
        self.step *= 0.5;
        self.halvings
    }

    /// Starts again (after a branch jump) with `fraction` of the first step.
    pub(super) fn restart(&mut self, fraction: f64) {
        self.step = fraction * self.step0;
        self.halvings = 0;
    }
}
