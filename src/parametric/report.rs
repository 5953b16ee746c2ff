//! What a parametric sweep shows: per curve (activity, LTAN, `a_c`) the lowest altitude
//! above which the element still grows (000 §5.1: "the minimum altitude for which orbit
//! raising is still possible"), and the JSON summary.

use serde::Serialize;

use super::Row;

/// The lowest initial altitude from which the swept element grows in the run, on one curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Threshold {
    pub activity: String,
    pub ltan_h: f64,
    pub a_c_mm_s2: f64,
    /// Highest grid altitude where the element did not grow by more than the floor
    /// ([`grows`]; or the run re-entered or failed); `None`: it grew at every altitude.
    pub below_km: Option<f64>,
    /// The next grid altitude, from which it grew at every altitude above; `None`: it grew
    /// at none (or not at the top of the grid).
    pub above_km: Option<f64>,
    /// Zero of the change, linear between the two (when both ran the whole duration);
    /// else the bracket's upper end. The change is not linear there (≈ 0 up to a knee,
    /// then growing), so the bracket is the result and this only a pointer into it.
    pub estimate_km: Option<f64>,
}

/// The smallest change that counts as growth: 1 m of `a`, 1e-5° of `i`. Below 1/R* the
/// locally optimal sail goes edge-on and the plate model has no drag there, so a run where
/// raising is impossible ends with Δa ≈ 0 (±1e-7 km of integration error), not < 0.
pub const GAIN_FLOOR_KM: f64 = 1e-3;
pub const GAIN_FLOOR_DEG: f64 = 1e-5;

/// Whether a row's element grew by more than the floor over the whole run.
pub fn grows(row: &Row, inclination: bool) -> bool {
    let floor = if inclination {
        GAIN_FLOOR_DEG
    } else {
        GAIN_FLOOR_KM
    };
    row.completed() && change(row, inclination) > floor
}

/// Change of the swept element in a row: Δa (km) for `a`, Δi (deg) for `i`.
pub fn change(row: &Row, inclination: bool) -> f64 {
    if inclination {
        row.delta_i_deg
    } else {
        row.delta_a_km
    }
}

/// The thresholds of every curve (curves in the rows' order of first appearance).
pub fn thresholds(rows: &[&Row], inclination: bool) -> Vec<Threshold> {
    let mut keys: Vec<(String, u64, u64)> = Vec::new();
    for r in rows {
        let k = (
            r.activity.clone(),
            r.ltan_h.to_bits(),
            r.a_c_mm_s2.to_bits(),
        );
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(activity, ltan, a_c)| {
            let mut curve: Vec<&Row> = rows
                .iter()
                .copied()
                .filter(|r| {
                    r.activity == activity
                        && r.ltan_h.to_bits() == ltan
                        && r.a_c_mm_s2.to_bits() == a_c
                })
                .collect();
            curve.sort_by(|a, b| a.h0_km.total_cmp(&b.h0_km));
            let last_bad = curve.iter().rposition(|r| !grows(r, inclination));
            let (below, above) = match last_bad {
                None => (None, curve.first().copied()),
                Some(k) => (Some(curve[k]), curve.get(k + 1).copied()),
            };
            let estimate_km = match (below, above) {
                (Some(b), Some(a)) if b.completed() => {
                    let (yb, ya) = (change(b, inclination), change(a, inclination));
                    Some(b.h0_km + (a.h0_km - b.h0_km) * (-yb) / (ya - yb))
                }
                (_, Some(a)) if below.is_some() => Some(a.h0_km),
                _ => None,
            };
            Threshold {
                activity,
                ltan_h: f64::from_bits(ltan),
                a_c_mm_s2: f64::from_bits(a_c),
                below_km: below.map(|r| r.h0_km),
                above_km: above.map(|r| r.h0_km),
                estimate_km,
            }
        })
        .collect()
}

/// Work and outcome counts over the rows.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Totals {
    pub points: usize,
    pub ok: usize,
    pub failed: usize,
    pub reentered: usize,
    pub rhs_evals: u64,
    pub law_calls: u64,
    pub law_point_fallbacks: u64,
    /// Sum of the points' integration wall times (ms; the sweep's own wall time is less
    /// with several threads).
    pub integration_ms: f64,
}

pub fn totals(rows: &[&Row]) -> Totals {
    let mut t = Totals {
        points: rows.len(),
        ..Totals::default()
    };
    for r in rows {
        if r.ok() {
            t.ok += 1;
        } else {
            t.failed += 1;
        }
        if r.terminal_reason == "reentry" {
            t.reentered += 1;
        }
        t.rhs_evals += r.rhs_evals;
        t.law_calls += r.law_calls;
        t.law_point_fallbacks += r.law_point_fallbacks;
        t.integration_ms += r.wall_ms;
    }
    t
}
