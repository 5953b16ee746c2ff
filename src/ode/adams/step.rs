//! One step of the PECE scheme: error weights, the round-off test, the first step size,
//! the coefficients, predict / estimate / reject / correct, and the order and step-size
//! selection (S&G ch. 10, STEP blocks 0–4).

use super::{
    Adams, Estimate, EPS, FIXED_STARTUP_DOUBLINGS, FIXED_STEP_GROWTH, LAST_STEP_STRETCH,
    LOCAL_TOL_FRACTION, NC,
};
use crate::ode::{OdeError, OdeSystem, Roundoff, RoundoffLimit};

/// `|γ*_i|` for `i = 0..NC`: `γ*_0 = 1`, `Σ_{j=0..i} γ*_j/(i+1−j) = 0` (S&G eq. 5.9).
pub(super) fn adams_moulton_error_constants() -> [f64; NC] {
    let mut gs = [0.0; NC];
    gs[0] = 1.0;
    for i in 1..NC {
        let s: f64 = (0..i).map(|j| gs[j] / (i + 1 - j) as f64).sum();
        gs[i] = -s;
    }
    gs.map(f64::abs)
}

/// Weighted max norm `max_l |term(l)|` (the terms are already divided by the weights).
fn wnorm(dim: usize, mut term: impl FnMut(usize) -> f64) -> f64 {
    (0..dim).map(|l| term(l).abs()).fold(0.0, f64::max)
}

impl Adams {
    /// Error weights `(atol_l + rtol·|y_n|)·LOCAL_TOL_FRACTION` of the next step (times
    /// the factor of [`Roundoff::Raise`], if it fired).
    pub(super) fn set_weights(&mut self) {
        let rtol = self.opts.rtol;
        match &self.opts.atol_vec {
            None => {
                let atol = self.opts.atol;
                for (w, y) in self.wt.iter_mut().zip(&self.y_base) {
                    *w = (atol + rtol * y.abs()) * LOCAL_TOL_FRACTION;
                }
            }
            Some(av) => {
                for ((w, y), a) in self.wt.iter_mut().zip(&self.y_base).zip(av) {
                    *w = (a + rtol * y.abs()) * LOCAL_TOL_FRACTION;
                }
            }
        }
        if self.tol_scale != 1.0 {
            let f = self.tol_scale;
            self.wt.iter_mut().for_each(|w| *w *= f);
        }
    }

    /// STEP block 0's round-off test on the current weights: `2u·‖y_n/w‖₂ > 1/2` means
    /// the tolerance is below what double precision can deliver at `y_n`. Records it and
    /// applies the [`Roundoff`] policy.
    pub(super) fn check_roundoff(&mut self) -> Result<(), OdeError> {
        const U: f64 = 0.5 * EPS;
        let sum: f64 = self
            .y_base
            .iter()
            .zip(&self.wt)
            .map(|(y, w)| (y / w) * (y / w))
            .sum();
        let round = 2.0 * U * sum.sqrt();
        if round <= 0.5 {
            return Ok(());
        }
        let factor = 2.0 * round * (1.0 + 4.0 * U);
        let total = factor * self.tol_scale;
        let rtol_min = self.opts.rtol * total;
        let rec = self.roundoff.get_or_insert(RoundoffLimit {
            t_first: self.t_base,
            count: 0,
            factor: total,
            rtol_min,
        });
        rec.count += 1;
        if total > rec.factor {
            rec.factor = total;
            rec.rtol_min = rtol_min;
        }
        match self.opts.roundoff {
            Roundoff::Report => Ok(()),
            Roundoff::Raise => {
                self.tol_scale = total;
                self.set_weights();
                Ok(())
            }
            Roundoff::Fail => Err(OdeError::ToleranceBelowRoundoff {
                t: self.t_base,
                rtol: self.opts.rtol,
                rtol_min,
            }),
        }
    }

    /// First step size after a restart (S&G STEP block 0, or `h_init`, or the fixed step
    /// divided by `2^FIXED_STARTUP_DOUBLINGS`).
    pub(super) fn initial_step(&self, t_end: f64) -> f64 {
        let span = (t_end - self.t_base).abs();
        let absh = if let Some((h, _)) = self.opts.fixed {
            h * 2f64.powi(-FIXED_STARTUP_DOUBLINGS)
        } else if let Some(h0) = self.opts.h_init {
            h0
        } else {
            let dim = self.dim;
            let sum = wnorm(dim, |l| self.phi[l] / self.wt[l]);
            let mut absh = span.min(self.opts.h_max);
            if 16.0 * sum * absh * absh > 1.0 {
                absh = 0.25 / sum.sqrt();
            }
            absh
        };
        absh.min(self.opts.h_max)
            .max(4.0 * EPS * self.t_base.abs())
            .max(f64::MIN_POSITIVE)
    }

    /// STEP block 1: `ψ, α, β, σ` and the integration coefficients `g` for order `k`, step `h`.
    pub(super) fn coefficients(&mut self) {
        let (k, h) = (self.k, self.h);
        if h != self.hold {
            self.ns = 0;
        }
        if self.ns <= self.kold {
            self.ns += 1;
        }
        let ns = self.ns;
        if k < ns {
            return; // constant step: the coefficients of orders ≤ k are unchanged.
        }
        self.beta[ns] = 1.0;
        self.alpha[ns] = 1.0 / ns as f64;
        let mut temp1 = h * ns as f64;
        self.sig[ns + 1] = 1.0;
        for i in ns + 1..=k {
            let temp2 = self.psi[i - 1];
            self.psi[i - 1] = temp1;
            self.beta[i] = self.beta[i - 1] * self.psi[i - 1] / temp2;
            temp1 = temp2 + h;
            self.alpha[i] = h / temp1;
            self.sig[i + 1] = i as f64 * self.alpha[i] * self.sig[i];
        }
        self.psi[k] = temp1;

        // Integration coefficients g_i (S&G eq. 5.20): v holds the "diagonal" of the
        // triangular array, w the working column.
        if ns <= 1 {
            for iq in 1..=k {
                self.v[iq] = 1.0 / (iq * (iq + 1)) as f64;
                self.w[iq] = self.v[iq];
            }
        } else {
            if k > self.kold {
                self.v[k] = 1.0 / (k * (k + 1)) as f64;
                for j in 1..ns.saturating_sub(1) {
                    let i = k - j;
                    self.v[i] -= self.alpha[j + 1] * self.v[i + 1];
                }
            }
            let temp5 = self.alpha[ns];
            for iq in 1..=k + 1 - ns {
                self.v[iq] -= temp5 * self.v[iq + 1];
                self.w[iq] = self.v[iq];
            }
            self.g[ns + 1] = self.w[1];
        }
        for i in ns + 2..=k + 1 {
            let temp6 = self.alpha[i - 1];
            for iq in 1..=k + 2 - i {
                self.w[iq] -= temp6 * self.w[iq + 1];
            }
            self.g[i] = self.w[1];
        }
    }

    /// STEP block 2, first half: `φ → φ*`, predicted differences and `p`.
    pub(super) fn predict(&mut self) {
        let (k, dim, h) = (self.k, self.dim, self.h);
        for i in self.ns + 1..=k {
            let b = self.beta[i];
            let c = self.col(i);
            self.phi[c].iter_mut().for_each(|v| *v *= b);
        }
        let (c1, c2) = (self.col(k + 1), self.col(k + 2));
        self.phi.copy_within(c1.clone(), c2.start);
        self.phi[c1].iter_mut().for_each(|v| *v = 0.0);
        self.p.iter_mut().for_each(|v| *v = 0.0);
        for i in (1..=k).rev() {
            let gi = self.g[i];
            let (lo, hi) = self.phi.split_at_mut(i * dim);
            let phi_i = &mut lo[(i - 1) * dim..];
            let phi_ip1 = &hi[..dim];
            for l in 0..dim {
                self.p[l] += gi * phi_i[l];
                phi_i[l] += phi_ip1[l];
            }
        }
        for l in 0..dim {
            let tau = h * self.p[l] - self.comp_corr[l];
            self.p[l] = self.y_base[l] + tau;
            self.comp_pred[l] = (self.p[l] - self.y_base[l]) - tau;
        }
    }

    /// STEP block 2, second half: error estimates at orders `k−2, k−1, k` (with `yp` the
    /// derivative at the prediction).
    pub(super) fn estimate(&self) -> Estimate {
        let (k, dim) = (self.k, self.dim);
        let absh = self.h.abs();
        let (mut erkm2, mut erkm1, mut erk) = (0.0f64, 0.0f64, 0.0f64);
        let phi1 = &self.phi[self.col(1)];
        for (l, (&yp, &ph1)) in self.yp.iter().zip(phi1).enumerate() {
            let inv = 1.0 / self.wt[l];
            let d = yp - ph1;
            if k >= 3 {
                erkm2 = erkm2.max(((self.phi[(k - 2) * dim + l] + d) * inv).abs());
            }
            if k >= 2 {
                erkm1 = erkm1.max(((self.phi[(k - 1) * dim + l] + d) * inv).abs());
            }
            erk = erk.max((d * inv).abs());
        }
        if k >= 3 {
            erkm2 *= absh * self.sig[k - 1] * self.gamma_star[k - 2];
        }
        if k >= 2 {
            erkm1 *= absh * self.sig[k] * self.gamma_star[k - 1];
        }
        let temp5 = absh * erk;
        let err = temp5 * (self.g[k] - self.g[k + 1]);
        let erk = temp5 * self.sig[k + 1] * self.gamma_star[k];
        let mut knew = k;
        if k >= 3 {
            if erkm1.max(erkm2) <= erk {
                knew = k - 1;
            }
        } else if k == 2 && erkm1 <= 0.5 * erk {
            knew = 1;
        }
        Estimate {
            err,
            erk,
            erkm1,
            knew,
        }
    }

    /// STEP block 3: undo the prediction, shrink the step, lower the order after
    /// repeated failures.
    pub(super) fn reject(&mut self, est: &Estimate, fails: usize) -> Result<(), OdeError> {
        let (k, dim) = (self.k, self.dim);
        self.phase1 = false;
        for i in 1..=k {
            let inv = 1.0 / self.beta[i];
            let (lo, hi) = self.phi.split_at_mut(i * dim);
            let phi_i = &mut lo[(i - 1) * dim..];
            for (a, b) in phi_i.iter_mut().zip(&hi[..dim]) {
                *a = inv * (*a - *b);
            }
        }
        // φ_{k+1} was saved in column k+2 by the prediction.
        let (c1, c2) = (self.col(k + 1), self.col(k + 2));
        self.phi.copy_within(c2, c1.start);
        for i in 2..=k {
            self.psi[i - 1] = self.psi[i] - self.h;
        }
        let mut factor = 0.5;
        let mut knew = est.knew;
        if fails >= 3 {
            knew = 1;
            if fails > 3 && 0.5 < 0.25 * est.erk {
                factor = (0.5 / est.erk).sqrt();
            }
        }
        self.h *= factor;
        self.k = knew;
        self.ns = 0;
        if self.h.is_nan() || self.h == 0.0 || self.h.abs() < 4.0 * EPS * self.t_base.abs() {
            return Err(OdeError::StepTooSmall {
                t: self.t_base,
                h: self.h,
            });
        }
        Ok(())
    }

    /// STEP block 4, first half: correct, evaluate, update the differences. `p` becomes the
    /// new state and `yp` its derivative.
    pub(super) fn correct_and_evaluate<S: OdeSystem>(
        &mut self,
        sys: &S,
        t_new: f64,
    ) -> Result<(), OdeError> {
        let (k, dim) = (self.k, self.dim);
        let temp1 = self.h * self.g[k + 1];
        for l in 0..dim {
            let rho = temp1 * (self.yp[l] - self.phi[l]) - self.comp_pred[l];
            let y = self.p[l] + rho;
            self.comp_corr[l] = (y - self.p[l]) - rho;
            self.p[l] = y;
        }
        sys.rhs(t_new, &self.p, &mut self.yp);
        self.stats.rhs_evals += 1;
        if !self.yp.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite {
                t: t_new,
                h: self.h,
            });
        }
        let (kp1, kp2) = ((k) * dim, (k + 1) * dim);
        for l in 0..dim {
            self.phi[kp1 + l] = self.yp[l] - self.phi[l];
            self.phi[kp2 + l] = self.phi[kp1 + l] - self.phi[kp2 + l];
        }
        for i in 1..=k {
            let base = (i - 1) * dim;
            for l in 0..dim {
                self.phi[base + l] += self.phi[kp1 + l];
            }
        }
        Ok(())
    }

    /// STEP block 4, second half: order and step size for the next step.
    pub(super) fn select_order_and_step(&mut self, est: &Estimate) {
        let k = self.k;
        let absh = self.h.abs();
        if let Some((h_fixed, k_fixed)) = self.opts.fixed {
            if k < k_fixed {
                self.k = k + 1;
            }
            self.h = self.h.signum() * (FIXED_STEP_GROWTH * absh).min(h_fixed);
            return;
        }
        let dim = self.dim;
        let mut erk = est.erk;
        if est.knew + 1 == k || k == self.k_max {
            self.phase1 = false;
        }
        enum Choice {
            Raise,
            Lower,
            Keep,
        }
        let mut erkp1 = 0.0;
        let choice = if self.phase1 {
            Choice::Raise
        } else if est.knew + 1 == k {
            Choice::Lower
        } else if k + 1 > self.ns {
            Choice::Keep
        } else {
            erkp1 = absh
                * self.gamma_star[k + 1]
                * wnorm(dim, |l| self.phi[(k + 1) * dim + l] / self.wt[l]);
            if k == 1 {
                if erkp1 < 0.5 * erk && k < self.k_max {
                    Choice::Raise
                } else {
                    Choice::Keep
                }
            } else if est.erkm1 <= erk.min(erkp1) {
                Choice::Lower
            } else if erkp1 >= erk || k == self.k_max {
                Choice::Keep
            } else {
                Choice::Raise
            }
        };
        match choice {
            Choice::Raise => {
                self.k = k + 1;
                erk = erkp1;
            }
            Choice::Lower => {
                self.k = k - 1;
                erk = est.erkm1;
            }
            Choice::Keep => {}
        }
        let k = self.k;
        let mut hnew = 2.0 * self.h;
        if !self.phase1 && 0.5 < erk * 2f64.powi(k as i32 + 1) {
            hnew = self.h;
            if 0.5 < erk {
                let r = (0.5 / erk).powf(1.0 / (k + 1) as f64);
                hnew =
                    self.h.signum() * (absh * r.clamp(0.5, 0.9)).max(4.0 * EPS * self.t_base.abs());
            }
        }
        self.h = hnew;
    }

    /// One accepted step toward `t_end` (with as many rejected attempts as needed).
    /// Returns whether the step landed on `t_end`.
    pub(super) fn accepted_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t_end: f64,
    ) -> Result<bool, OdeError> {
        let dir = if t_end > self.t_base { 1.0 } else { -1.0 };
        if self.h_unset {
            self.set_weights();
            self.h = dir * self.initial_step(t_end);
            self.h_unset = false;
        }
        self.set_weights();
        if self.opts.fixed.is_none() {
            self.check_roundoff()?;
        }
        if self.rk.pending {
            return self.rk_start_step(sys, t_end);
        }
        let stretch = if self.opts.fixed.is_some() {
            1.0
        } else {
            LAST_STEP_STRETCH
        };
        let mut fails = 0;
        loop {
            self.attempts += 1;
            if self.attempts > self.opts.max_steps {
                return Err(OdeError::MaxSteps {
                    t: self.t_base,
                    h: self.h,
                    max_steps: self.opts.max_steps,
                });
            }
            let planned = self.h.abs().min(self.opts.h_max);
            let remaining = (t_end - self.t_base).abs();
            let last = remaining <= planned * stretch;
            self.h = if last {
                t_end - self.t_base
            } else {
                dir * planned
            };
            let t_new = if last { t_end } else { self.t_base + self.h };

            self.coefficients();
            self.predict();
            sys.rhs(t_new, &self.p, &mut self.yp);
            self.stats.rhs_evals += 1;
            if !self.yp.iter().all(|v| v.is_finite()) {
                return Err(OdeError::NonFinite {
                    t: t_new,
                    h: self.h,
                });
            }
            let est = self.estimate();
            if self.opts.fixed.is_none() && (est.err.is_nan() || est.err > 1.0) {
                fails += 1;
                self.stats.rejected_steps += 1;
                self.reject(&est, fails)?;
                continue;
            }

            // Accepted.
            self.kold = self.k;
            self.hold = self.h;
            self.correct_and_evaluate(sys, t_new)?;
            self.t_prev = self.t_base;
            self.t_base = t_new;
            std::mem::swap(&mut self.y_base, &mut self.p);
            self.t_cur = t_new;
            self.y_cur.copy_from_slice(&self.y_base);
            self.stats.accepted_steps += 1;
            self.stats.max_order_used = self.stats.max_order_used.max(self.kold);
            self.select_order_and_step(&est);
            if last && self.opts.fixed.is_none() {
                // Resume after a shortened last step with the step size planned before it.
                self.h = dir * self.h.abs().max(planned);
            }
            return Ok(last);
        }
    }
}
