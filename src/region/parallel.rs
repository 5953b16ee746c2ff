//! The parallel region sweep: the boundary TPBVPs at each `n` and the on-time map's
//! continuation chains on [`crate::sweep`] (threads, shards, resumable CSV, progress,
//! cancellation), with one failed point kept as a row rather than ending the sweep.

use super::*;

/// Most worker threads a region sweep accepts (`--threads`).
pub const MAX_THREADS: usize = 256;

/// What a region sweep is asked for (the `region` command's grid options).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub n_min: f64,
    pub n_max: f64,
    /// Number of `n` values of the boundary.
    pub points: usize,
    /// Grid size per axis of the on-time map; `None`: no map.
    pub map_points: Option<usize>,
}

impl Default for SweepSpec {
    /// The command line's defaults: `n ∈ [1, 2]`, 51 points, no on-time map.
    fn default() -> Self {
        Self {
            n_min: 1.0,
            n_max: 2.0,
            points: 51,
            map_points: None,
        }
    }
}

/// A finished (or sharded) region sweep: the rows as [`crate::sweep::run`] returns them.
#[derive(Debug, Clone)]
pub struct RegionSweep {
    /// `a*` in mm/s² (it does not depend on `n`).
    pub a_star_mm_s2: f64,
    /// The `n` of the pilot solves that warm-start every point.
    pub pilot_n: f64,
    pub rows: Vec<(usize, RegionRow)>,
    pub map: Vec<(usize, OnTimeRow)>,
    /// TPBVP solves run, the pilots included.
    pub solves: usize,
    /// Right-hand-side evaluations, the pilots included.
    pub rhs_evals: usize,
    pub wall_ms: f64,
}

/// The first point of a sweep that could not be evaluated, and how many could not.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPointFailure {
    /// Points (boundary rows and map cells) that failed with an error.
    pub count: usize,
    /// `n` of the first.
    pub n: f64,
    /// Its error kind (`integrator_failure`, `bad_input`, …).
    pub kind: String,
    pub error: String,
}

impl SweepPointFailure {
    /// The exit code it calls for: 4 for an integrator failure, 2 for bad input, else 1.
    pub fn exit_code(&self) -> u8 {
        match self.kind.as_str() {
            "integrator_failure" => 4,
            "bad_input" => 2,
            _ => 1,
        }
    }
}

impl std::fmt::Display for SweepPointFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} region point(s) failed ({}), first at n = {}: {}",
            self.count, self.kind, self.n, self.error
        )
    }
}

impl RegionSweep {
    /// Every boundary point and map cell converged (and none failed).
    pub fn all_converged(&self) -> bool {
        self.rows.iter().all(|(_, r)| r.converged()) && self.map.iter().all(|(_, c)| c.converged)
    }

    /// The first boundary row, else map cell, that failed with an error.
    pub fn first_failure(&self) -> Option<SweepPointFailure> {
        let failed: Vec<(f64, &str, &str)> = self
            .rows
            .iter()
            .filter_map(|(_, r)| {
                r.error_kind
                    .as_deref()
                    .zip(r.error.as_deref())
                    .map(|(k, e)| (r.n, k, e))
            })
            .chain(self.map.iter().filter_map(|(_, c)| {
                c.error_kind
                    .as_deref()
                    .zip(c.error.as_deref())
                    .map(|(k, e)| (c.n, k, e))
            }))
            .collect();
        failed.first().map(|&(n, kind, error)| SweepPointFailure {
            count: failed.len(),
            n,
            kind: kind.to_string(),
            error: error.to_string(),
        })
    }
}

/// Why a region sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepFailure {
    /// A bad grid or option, or a pilot solve that failed.
    #[error(transparent)]
    Solve(#[from] Error),
    /// The sweep machinery: shard, CSV/journal files, cancellation.
    #[error(transparent)]
    Sweep(#[from] crate::sweep::SweepError),
}

impl From<CaseError> for SweepFailure {
    fn from(e: CaseError) -> Self {
        SweepFailure::Solve(e.into())
    }
}

impl From<serde_json::Error> for SweepFailure {
    fn from(e: serde_json::Error) -> Self {
        SweepFailure::Solve(Error::Other(format!("could not describe the case: {e}")))
    }
}

/// Whether two output paths name the same file (as given, or once made absolute).
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    let abs = |p: &std::path::Path| {
        let p = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        match (p.parent(), p.file_name()) {
            (Some(d), Some(f)) => d.canonicalize().map(|d| d.join(f)).unwrap_or(p.clone()),
            _ => p,
        }
    };
    a == b || abs(a) == abs(b)
}

/// The region `S` of `case` and, with [`SweepSpec::map_points`], the on-time map inside
/// it: the boundary TPBVPs at each `n` (in parallel, warm-started from the pilot solves
/// of [`RegionSetup::new`]) and the map's continuation chains (one per `n`, downward in
/// `a_pmin`). `boundary` and `map` say how each sweep runs (threads, shard, resumable CSV,
/// progress bar, cancellation); their `description` is set here from the case and the
/// grid, so that a resumed CSV written for another sweep is refused. A point whose solves
/// fail outright is a row carrying its error ([`RegionSweep::first_failure`]), not an error.
///
/// # Errors
/// [`SweepFailure::Solve`] for a bad grid, `threads` outside `[1, MAX_THREADS]` or one CSV
/// given for both tables (naming the flag) or a failed pilot solve; [`SweepFailure::Sweep`]
/// for shard, file or cancellation errors.
pub fn sweep(
    case: &Case,
    spec: &SweepSpec,
    boundary: &crate::sweep::SweepOptions,
    map: &crate::sweep::SweepOptions,
) -> Result<RegionSweep, SweepFailure> {
    use crate::sweep;
    let ns = n_grid(spec.n_min, spec.n_max, spec.points)?;
    let cells = match spec.map_points {
        Some(m) => on_time_grid(spec.n_min, spec.n_max, m)?,
        None => Vec::new(),
    };
    for o in [boundary, map] {
        if let Some(t) = o.threads {
            if !(1..=MAX_THREADS).contains(&t) {
                return Err(CaseError::bounds(
                    "--threads",
                    t as f64,
                    format!("in [1, {MAX_THREADS}]"),
                )
                .into());
            }
        }
    }
    if let (Some(c), Some(m), Some(_)) = (&boundary.out_csv, &map.out_csv, spec.map_points) {
        if same_file(c, m) {
            return Err(CaseError::invalid(
                "--map-csv",
                format!(
                    "{} is also the --csv file: the two tables need two files",
                    m.display()
                ),
            )
            .into());
        }
    }
    let start = std::time::Instant::now();
    let setup = RegionSetup::new(case)?;
    // Everything that defines the sweep besides its points: a resumed CSV or journal
    // written for another case, dynamics or n range is refused, not reused.
    let case_json = serde_json::to_string(case)?;
    let described = |o: &sweep::SweepOptions, what: String| sweep::SweepOptions {
        description: format!("{what}; case {case_json}"),
        ..o.clone()
    };
    let boundary = described(
        boundary,
        format!(
            "region boundary: n_min {}, n_max {}, points {}",
            spec.n_min, spec.n_max, spec.points
        ),
    );
    let rows = sweep::run(&ns, &boundary, |_, &n| {
        setup
            .boundary_row(n)
            .unwrap_or_else(|e| RegionRow::from_error(n, &e))
    })?;
    let map_rows = match spec.map_points {
        Some(m) => {
            let map = described(
                map,
                format!(
                    "on-time map: n_min {}, n_max {}, map_points {m}",
                    spec.n_min, spec.n_max
                ),
            );
            sweep::run_chains(&cells, m, &map, |_, &(n, f), prev| {
                setup
                    .on_time_cell(n, f, prev)
                    .unwrap_or_else(|e| OnTimeRow::from_error(n, f, &e))
            })?
        }
        None => Vec::new(),
    };
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let units = Scaled::from_case(case).units;
    Ok(RegionSweep {
        a_star_mm_s2: units.accel_to_mm_s2(setup.a_star),
        pilot_n: setup.pilot_n,
        solves: setup.pilot_solves
            + rows.iter().map(|(_, r)| r.solves).sum::<usize>()
            + map_rows.iter().map(|(_, c)| c.solves).sum::<usize>(),
        rhs_evals: setup.pilot_rhs_evals
            + rows.iter().map(|(_, r)| r.rhs_evals).sum::<usize>()
            + map_rows.iter().map(|(_, r)| r.rhs_evals).sum::<usize>(),
        rows,
        map: map_rows,
        wall_ms,
    })
}
