//! DOP853's own event search on its last step: event functions sampled on the step's
//! Hermite interpolant, exact re-integration where a sign changes, roots located there.

use super::Dop853;
use crate::ode::events::{crossing, locate_root, mask_width, EVENT_SUBINTERVALS};
use crate::ode::{Direction, EventHit, OdeError, OdeSystem};

impl Dop853 {
    /// Events on the last step (see the type docs); returns the first terminal root.
    pub(super) fn handle_events<S: OdeSystem>(
        &mut self,
        sys: &S,
    ) -> Result<Option<EventHit>, OdeError> {
        let n_ev = self.g_prev.len();
        if n_ev == 0 {
            return Ok(None);
        }
        let ns = EVENT_SUBINTERVALS;
        let hstep = self.t_base - self.t_prev;
        let mask = self.mask_t.take().map(|tm| (tm, mask_width(tm, hstep)));
        let mut y = std::mem::take(&mut self.scratch);
        // Samples: exact at the ends, Hermite inside.
        for s in 0..=ns {
            let t = self.sample_time(s);
            match s {
                0 => {
                    self.g_samples[..n_ev].copy_from_slice(&self.g_prev);
                    continue;
                }
                _ if s == ns => y.copy_from_slice(&self.y_base),
                _ => self.hermite(t, &mut y),
            }
            for i in 0..n_ev {
                self.g_samples[s * n_ev + i] = sys.event(i, t, &y);
            }
        }
        let any_change = (0..n_ev).any(|i| {
            (0..ns).any(|s| {
                crossing(
                    Direction::Either,
                    self.g_samples[s * n_ev + i],
                    self.g_samples[(s + 1) * n_ev + i],
                )
            })
        });
        let mut found = None;
        if any_change {
            // Exact interior samples.
            for s in 1..ns {
                let t = self.sample_time(s);
                if let Err(e) = self.reintegrate(sys, t, &mut y) {
                    self.scratch = y;
                    return Err(e);
                }
                for i in 0..n_ev {
                    self.g_samples[s * n_ev + i] = sys.event(i, t, &y);
                }
            }
            'sub: for s in 0..ns {
                let (ta, tb) = (self.sample_time(s), self.sample_time(s + 1));
                self.hits.clear();
                for i in 0..n_ev {
                    let (ga, gb) = (
                        self.g_samples[s * n_ev + i],
                        self.g_samples[(s + 1) * n_ev + i],
                    );
                    if !crossing(sys.event_spec(i).direction, ga, gb) {
                        continue;
                    }
                    let mut yr = std::mem::take(&mut y);
                    let r = locate_root(
                        |t| {
                            self.reintegrate(sys, t, &mut yr)?;
                            Ok(sys.event(i, t, &yr))
                        },
                        ta,
                        ga,
                        tb,
                        gb,
                    );
                    y = yr;
                    let tr = match r {
                        Ok(tr) => tr,
                        Err(e) => {
                            self.scratch = y;
                            return Err(e);
                        }
                    };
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
                for k in 0..self.hits.len() {
                    let (tr, i) = self.hits[k];
                    self.stats.events_located += 1;
                    if let Err(e) = self.reintegrate(sys, tr, &mut y) {
                        self.scratch = y;
                        return Err(e);
                    }
                    let hit = EventHit {
                        index: i,
                        t: tr,
                        y: y.clone(),
                    };
                    if sys.event_spec(i).terminal {
                        self.t_cur = tr;
                        self.y_cur.copy_from_slice(&y);
                        self.needs_restart = true;
                        found = Some(hit);
                        break 'sub;
                    }
                    self.log.push(hit);
                }
            }
        }
        self.g_prev
            .copy_from_slice(&self.g_samples[ns * n_ev..(ns + 1) * n_ev]);
        self.scratch = y;
        Ok(found)
    }
}
