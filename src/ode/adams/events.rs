//! Dense output on the last step (S&G INTRP) and event detection on it: sampling, the
//! cubic-Hermite extremum check, root location and the event log.

use super::Adams;
use crate::ode::dense::adams_intrp;
use crate::ode::events::{
    crossing, extremum_candidates, locate_root, mask_width, order_samples, EVENT_SUBINTERVALS,
};
use crate::ode::{EventHit, OdeSystem};

impl Adams {
    /// Dense output on the last step (S&G INTRP) into `out`.
    pub(super) fn intrp(&self, t: f64, out: &mut [f64]) {
        adams_intrp(
            self.dim,
            self.t_base,
            &self.y_base,
            &self.psi,
            &self.phi,
            self.kold + 1,
            t,
            out,
        );
    }

    /// Event detection on the step just accepted, `[t_prev, t_base]`: the event functions
    /// are sampled at `EVENT_SUBINTERVALS − 1` interior points of the interpolant and at the
    /// end; every bracketed root is located on the interpolant and roots are handled in `t`
    /// order. Non-terminal roots go to the log; the first terminal root is returned with the
    /// stepper positioned there.
    pub(super) fn handle_events<S: OdeSystem>(&mut self, sys: &S) -> Option<EventHit> {
        let n_ev = self.g_prev.len();
        if n_ev == 0 {
            return None;
        }
        let (t0, t1) = (self.t_prev, self.t_base);
        let hstep = t1 - t0;
        let mask = self.mask_t.take().map(|tm| (tm, mask_width(tm, hstep)));
        let mut sample = std::mem::take(&mut self.y_scratch);
        let mut y_root = std::mem::take(&mut self.y_root);
        let mut ta = t0;
        let mut found = None;
        self.flag_extrema(sys, &mut sample);
        let n_samples = self.sample_t.len();
        'sub: for s in 0..n_samples {
            let tb = self.sample_t[s];
            if s + 1 == n_samples {
                sample.copy_from_slice(&self.y_base);
            } else {
                self.intrp(tb, &mut sample);
            }
            for i in 0..n_ev {
                self.g_next[i] = sys.event(i, tb, &sample);
            }
            self.hits.clear();
            for i in 0..n_ev {
                let (ga, gb) = (self.g_prev[i], self.g_next[i]);
                if !crossing(sys.event_spec(i).direction, ga, gb) {
                    continue;
                }
                let this = &*self;
                let g_on_interpolant = |t: f64| {
                    this.intrp(t, &mut y_root);
                    Ok::<f64, std::convert::Infallible>(sys.event(i, t, &y_root))
                };
                let Ok(tr) = locate_root(g_on_interpolant, ta, ga, tb, gb);
                if let Some((tm, width)) = mask {
                    if (tr - tm).abs() <= width {
                        continue;
                    }
                }
                self.hits.push((tr, i));
            }
            let forward = hstep >= 0.0;
            self.hits.sort_by(|a, b| {
                if forward {
                    a.0.total_cmp(&b.0)
                } else {
                    b.0.total_cmp(&a.0)
                }
            });
            for n in 0..self.hits.len() {
                let (tr, i) = self.hits[n];
                self.stats.events_located += 1;
                if tr == t1 {
                    y_root.copy_from_slice(&self.y_base);
                } else {
                    self.intrp(tr, &mut y_root);
                }
                let hit = EventHit {
                    index: i,
                    t: tr,
                    y: y_root.clone(),
                };
                if sys.event_spec(i).terminal {
                    self.t_cur = tr;
                    self.y_cur.copy_from_slice(&y_root);
                    self.needs_restart = true;
                    found = Some(hit);
                    break 'sub;
                }
                self.log.push(hit);
            }
            std::mem::swap(&mut self.g_prev, &mut self.g_next);
            ta = tb;
        }
        self.y_scratch = sample;
        self.y_root = y_root;
        found
    }

    /// Fills `sample_t` with the sub-interval ends of the last step, plus the interior
    /// extrema of event functions whose cubic Hermite model (values and rates at both step
    /// ends) says they may touch or cross zero between two samples of equal sign. Also
    /// advances `gr_prev` to the step end.
    pub(super) fn flag_extrema<S: OdeSystem>(&mut self, sys: &S, buf: &mut [f64]) {
        let (t0, t1) = (self.t_prev, self.t_base);
        let h = t1 - t0;
        self.sample_t.clear();
        for s in 1..=EVENT_SUBINTERVALS {
            self.sample_t.push(if s == EVENT_SUBINTERVALS {
                t1
            } else {
                t0 + h * (s as f64 / EVENT_SUBINTERVALS as f64)
            });
        }
        for i in 0..self.g_prev.len() {
            let gr1 = sys
                .event_rate(i, t1, &self.y_base, &self.yp)
                .unwrap_or(f64::NAN);
            let (g0, m0) = (self.g_prev[i], self.gr_prev[i] * h);
            self.gr_prev[i] = gr1;
            if !(m0.is_finite() && gr1.is_finite()) {
                continue;
            }
            let g1 = sys.event(i, t1, &self.y_base);
            let m1 = gr1 * h;
            for sx in extremum_candidates(g0, m0, g1, m1).into_iter().flatten() {
                let te = t0 + sx * h;
                self.intrp(te, buf);
                let ge = sys.event(i, te, buf);
                if ge * g0 <= 0.0 || ge * g1 <= 0.0 {
                    self.sample_t.push(te);
                }
            }
        }
        order_samples(&mut self.sample_t, h >= 0.0);
    }
}
