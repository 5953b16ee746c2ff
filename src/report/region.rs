//! `region --json`: the boundary rows, the on-time map and the sweep's work.

use serde::Serialize;

use crate::case::Case;
use crate::region::{OnTimeRow, RegionRow};

/// A sweep row with its point index.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Indexed<R> {
    pub index: usize,
    #[serde(flatten)]
    pub row: R,
}

/// Work of the whole sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepStatsReport {
    /// TPBVP solves run.
    pub solves: usize,
    pub rhs_evals: usize,
    pub wall_ms: f64,
}

/// `smartdust region --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionReport {
    pub status: String,
    pub command: &'static str,
    pub case: String,
    pub dynamics: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub a_star_mm_s2: f64,
    /// `n` of the pilot solves that warm-start the boundary ([`crate::region::PILOT_N_MIN`]).
    pub pilot_n: f64,
    /// `i/N` when only one shard was evaluated.
    pub shard: Option<String>,
    pub rows: Vec<Indexed<RegionRow>>,
    pub on_time_map: Vec<Indexed<OnTimeRow>>,
    pub stats: SweepStatsReport,
}

impl RegionReport {
    /// The report of a finished sweep; `shard` as the user gave it (`"i/N"`).
    pub fn from_sweep(case: &Case, s: &crate::region::RegionSweep, shard: Option<String>) -> Self {
        Self::new(
            case,
            s.a_star_mm_s2,
            s.pilot_n,
            shard,
            &s.rows,
            &s.map,
            SweepStatsReport {
                solves: s.solves,
                rhs_evals: s.rhs_evals,
                wall_ms: s.wall_ms,
            },
        )
    }

    /// `rows` and `map` as the sweep returned them (`(index, row)`); `stats` the work.
    pub fn new(
        case: &Case,
        a_star_mm_s2: f64,
        pilot_n: f64,
        shard: Option<String>,
        rows: &[(usize, RegionRow)],
        map: &[(usize, OnTimeRow)],
        stats: SweepStatsReport,
    ) -> Self {
        let all_converged =
            rows.iter().all(|(_, r)| r.converged()) && map.iter().all(|(_, c)| c.converged);
        let failed = rows.iter().filter(|(_, r)| r.error.is_some()).count()
            + map.iter().filter(|(_, c)| c.error.is_some()).count();
        Self {
            status: if failed > 0 {
                format!("failed: {failed} point(s) with an error (see error_kind, error)")
            } else if all_converged {
                "converged".into()
            } else {
                "not converged: see rows".into()
            },
            command: "region",
            case: case.name.clone(),
            dynamics: case.dynamics.name(),
            rtol: case.solver.rtol,
            atol: case.solver.atol,
            a_star_mm_s2,
            pilot_n,
            shard,
            rows: rows
                .iter()
                .map(|(i, r)| Indexed {
                    index: *i,
                    row: r.clone(),
                })
                .collect(),
            on_time_map: map
                .iter()
                .map(|(i, r)| Indexed {
                    index: *i,
                    row: r.clone(),
                })
                .collect(),
            stats,
        }
    }
}
