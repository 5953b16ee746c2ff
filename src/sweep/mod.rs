//! Parallel, resumable, shardable parameter sweeps.
//!
//! This module knows nothing of sails: it evaluates an expensive function `f(index, &point)`
//! (an optimal-control solve, typically 10–50 ms) on a deterministic list of points and
//! collects one flat serde row per point. Four capabilities, all optional:
//!
//! - **Parallel**: points are evaluated on rayon's global pool, or on a local pool of
//!   [`SweepOptions::threads`] threads. Results come back in point order whatever the
//!   scheduling.
//! - **Sharded**: with [`SweepOptions::shard`] = `i/N` only the points whose global index
//!   `k` has `k % N == i` are evaluated, so `N` independent processes (a Slurm job array,
//!   GNU parallel) split one sweep without talking to each other. [`merge`] joins their CSVs.
//! - **Resumable**: with [`SweepOptions::out_csv`] every finished row is appended to a
//!   journal `<out_csv>.journal` at once; a rerun after an interruption loads it and
//!   evaluates only the missing points.
//! - **Progress**: an indicatif bar on stderr ([`SweepOptions::progress`]).
//! - **Continuation**: [`run_chains`] evaluates the points as chains, in order within a
//!   chain, handing each point the row of the one before it (to warm-start from); chains
//!   run in parallel, shards own whole chains and a resumed chain continues from its last
//!   journalled row.
//!
//! This is the one module besides `plot.rs`, `case.rs` and `bin/` that touches files: a
//! resumable sweep cannot avoid it. Files are only ever written at the paths the caller
//! names (plus the journal and a temporary file next to them).
//!
//! # Files
//!
//! **CSV** (`out_csv`, and [`merge`]'s input and output): a header line, then one record
//! per point. The first column is `index`, the point's global index in `points` (not its
//! position within the shard); the other columns are the row type's serde field names,
//! which should carry units (`dv_m_s`, `a_pmin_mm_s2`). Floats are written in shortest
//! round-trip form, so reading a CSV back reproduces every `f64` bit for bit (including
//! `NaN` and `inf`). The CSV is written atomically (a temporary file in the same directory,
//! synced, then renamed), so a reader never sees half a file. A shard that owns no points
//! writes an empty file, which [`merge`] skips.
//!
//! **Journal** (`<out_csv>.journal`): JSON lines. The first line is a header,
//! `{"format":"smartdust-sweep-journal/1","points":12,"shard":"0/3","columns":["n","dv_m_s"]}`;
//! each following line is one row, `{"index":5,"values":["1.8","NaN"]}`, its values being
//! the CSV fields as strings (so the journal is as exact as the CSV, `NaN` included, which
//! JSON numbers are not). Each line is written with a single `write` and a flush, under a
//! lock, so lines never interleave and an interrupted process loses at most the rows in
//! flight. The journal is not `fsync`ed per row: it survives the process being killed,
//! not the machine losing power. It is removed once the CSV is in place.
//!
//! # Resume rules
//!
//! On start, with `out_csv`:
//!
//! 1. An existing `<out_csv>` (a complete earlier run) is loaded. It carries no
//!    fingerprint, so every row in it must be one this run owns (index `< points.len()`
//!    and owned by the shard); a row that is not means the file belongs to another sweep,
//!    and the run stops with [`SweepError::Foreign`] rather than overwrite it.
//! 2. An existing journal is loaded. Its header's fingerprint (the point count and the
//!    shard) must equal this run's, else [`SweepError::JournalMismatch`]: the points
//!    changed, and silently mixing rows of two grids would be wrong. Delete the journal to
//!    start over.
//! 3. A journal row for an index this run does not own is ignored (it is not part of this
//!    shard's output).
//! 4. A final journal line without its newline is the row that was in flight when the
//!    process died: it is ignored, and cut from the file before new rows are appended. Any
//!    other line that does not parse is corruption and an error naming the line.
//! 5. Where an index is in both the CSV and the journal, the journal's row is used.
//! 6. The row type must not have changed: loaded rows are deserialized by column name, and
//!    the columns of every row written must equal those of the files resumed from, else
//!    [`SweepError::HeaderMismatch`].
//!
//! Loaded points are not re-evaluated; the final CSV is byte-identical to that of an
//! uninterrupted run.
//!
//! # Example
//!
//! Three shards of a 12-point sweep, merged:
//!
//! ```
//! use serde::{Deserialize, Serialize};
//! use smartdust::sweep::{self, SweepOptions};
//!
//! #[derive(Serialize, Deserialize)]
//! struct Row {
//!     n: f64,
//!     cost_m_s: f64,
//! }
//!
//! let points: Vec<f64> = (0..12).map(|k| 1.0 + 0.1 * k as f64).collect();
//! let dir = std::env::temp_dir().join(format!("smartdust-sweep-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let mut parts = Vec::new();
//! for i in 0..3 {
//!     let out = dir.join(format!("part{i}.csv"));
//!     let opts = SweepOptions {
//!         shard: Some(format!("{i}/3").parse()?),
//!         out_csv: Some(out.clone()),
//!         ..SweepOptions::default()
//!     };
//!     let rows = sweep::run(&points, &opts, |_, &n| Row { n, cost_m_s: 2.0 * n })?;
//!     assert_eq!(rows.iter().map(|(k, _)| *k).collect::<Vec<_>>(), [i, i + 3, i + 6, i + 9]);
//!     parts.push(out);
//! }
//! let report = sweep::merge(&parts, &dir.join("all.csv"))?;
//! assert_eq!((report.rows, report.missing.len()), (12, 0));
//! let csv = std::fs::read_to_string(dir.join("all.csv"))?;
//! assert!(csv.starts_with("index,n,cost_m_s\n0,1.0,2.0\n1,1.1,2.2\n"));
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod journal;
mod merge;
mod shard;
mod table;

pub use merge::{merge, MergeReport, MISSING_LISTED};
pub use shard::{Shard, ShardProblem};
pub use table::MAX_FILE_BYTES;

use journal::{
    check_definition, journal_path, load_journal, write_definition, Fingerprint, JournalWriter,
};
use table::{deserialize, flatten, join, read_table, write_table};

use std::collections::BTreeMap;
use std::fs::{self};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use csv::StringRecord;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;
use thiserror::Error;

/// How to run a sweep. `SweepOptions::default()` evaluates every point on rayon's global
/// pool, writes no files and shows no progress bar.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SweepOptions {
    /// Evaluate only this shard's points (see [`Shard::owns`]); `None`: all points.
    pub shard: Option<Shard>,
    /// Write the rows to this CSV, journalled and resumable (see the [module docs](self)).
    pub out_csv: Option<PathBuf>,
    /// Draw a progress bar on stderr.
    pub progress: bool,
    /// What defines the sweep besides its points, shard and chains — for `region`, the
    /// case (orbit, constants, dynamics, tolerances) and the `n` range. Recorded in the
    /// journal header and, once the CSV is complete, in `<out_csv>.sweep`; a rerun with
    /// another description refuses to resume ([`SweepError::DefinitionMismatch`],
    /// [`SweepError::JournalMismatch`]) instead of returning the other sweep's rows.
    /// Empty: no description (resuming then trusts the point count and shard only).
    pub description: String,
    /// Evaluate on a local pool of this many threads; `None`: rayon's global pool
    /// (`RAYON_NUM_THREADS` or one per core); `Some(0)`: a local pool of rayon's default size.
    pub threads: Option<usize>,
    /// Stop early when this flag is raised (a Python binding raises it on Ctrl-C).
    pub cancel: Option<Cancel>,
}

/// A flag that stops a running sweep: each worker checks it before every point, so a
/// sweep stops within one point's time per thread. The points finished before are
/// journalled as usual (with `out_csv`, a rerun resumes from them) and [`run_chains`]
/// returns [`SweepError::Cancelled`]. Clones share the flag.
#[derive(Debug, Clone, Default)]
pub struct Cancel(std::sync::Arc<std::sync::atomic::AtomicBool>);

impl Cancel {
    /// Raises the flag.
    pub fn set(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    pub fn is_set(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Two handles are equal when they share one flag.
impl PartialEq for Cancel {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Eq for Cancel {}

/// Everything that can go wrong in a sweep or a merge. Each variant names the file (and
/// line, where there is one) so that the user knows what to fix or delete.
#[derive(Debug, Error)]
pub enum SweepError {
    /// A bad `--shard` value.
    #[error("--shard {input:?}: {problem}")]
    BadShard {
        input: String,
        problem: ShardProblem,
    },
    /// A file could not be read, written, renamed or removed.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// A CSV file (or a journal row's values) could not be parsed or deserialized.
    #[error("{} line {line}: {source}", path.display())]
    Csv {
        path: PathBuf,
        line: u64,
        #[source]
        source: csv::Error,
    },
    /// A journal line is not valid JSON of the expected shape.
    #[error("{} line {line}: {source}", path.display())]
    Json {
        path: PathBuf,
        line: u64,
        #[source]
        source: serde_json::Error,
    },
    /// A journal line parses but is inconsistent (wrong number of values, missing header).
    #[error("{} line {line}: {what}", path.display())]
    Journal {
        path: PathBuf,
        line: u64,
        what: String,
    },
    /// The journal was written by a sweep with other points or another shard.
    #[error(
        "journal {} was written for {journal} but this sweep has {sweep}: the points changed; \
         delete the journal to start over",
        path.display()
    )]
    JournalMismatch {
        path: PathBuf,
        journal: String,
        sweep: String,
    },
    /// A CSV's (or the row type's) columns differ from those expected.
    #[error("{}: columns {found:?} differ from {expected:?}", file.display())]
    HeaderMismatch {
        file: PathBuf,
        expected: String,
        found: String,
    },
    /// An existing output CSV holds a row this sweep does not own: it belongs to another sweep.
    #[error(
        "{} line {line}: index {index} is not among this sweep's points ({sweep}); the file \
         belongs to another sweep: move it away or choose another output",
        file.display()
    )]
    Foreign {
        file: PathBuf,
        line: u64,
        index: usize,
        sweep: String,
    },
    /// A CSV's `index` field is not a non-negative integer.
    #[error("{} line {line}: index {value:?} is not a non-negative integer", file.display())]
    BadIndex {
        file: PathBuf,
        line: u64,
        value: String,
    },
    /// Two merge inputs hold different rows for the same index.
    #[error(
        "index {index}: {} and {} hold different rows",
        first.display(),
        second.display()
    )]
    Conflict {
        index: usize,
        first: PathBuf,
        second: PathBuf,
    },
    /// A row that cannot be written as one flat CSV record (not a struct of scalars).
    #[error("point {index}: the row is not a flat struct of scalars: {what}")]
    Row { index: usize, what: String },
    /// The local thread pool could not be built.
    #[error("cannot build a pool of {threads} threads: {source}")]
    ThreadPool {
        threads: usize,
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// [`run_chains`] was given `chain_len = 0`.
    #[error("a sweep's chain length must be >= 1")]
    ChainLength,
    /// A file to read is larger than [`MAX_FILE_BYTES`] (or has no end, like a device).
    #[error("{}: {bytes} bytes exceed the limit of {max_bytes} bytes for a sweep file", path.display())]
    TooLarge {
        path: PathBuf,
        bytes: u64,
        max_bytes: u64,
    },
    /// A path to read or replace is a FIFO, device, socket, directory or symbolic link.
    #[error("{} is {kind}, not a regular file: refusing to read or replace it", path.display())]
    NotRegularFile { path: PathBuf, kind: &'static str },
    /// The output CSV, its journal or its definition file was written by a sweep with
    /// another definition (case, dynamics, range: [`SweepOptions::description`]).
    #[error(
        "{} was written by another sweep (definition {found}, this sweep's is {expected}): the case, dynamics or range changed; move or delete it to start over",
        path.display()
    )]
    DefinitionMismatch {
        path: PathBuf,
        found: String,
        expected: String,
    },
    /// [`merge`] was given no inputs.
    #[error("merge needs at least one input CSV")]
    NoInputs,
    /// [`SweepOptions::cancel`] was raised: `done` of `total` owned points were finished
    /// (and journalled, with `out_csv`).
    #[error("sweep cancelled after {done} of {total} points")]
    Cancelled { done: usize, total: usize },
}

impl SweepError {
    /// The CLI exit code: 2 for input that does not fit the sweep (a bad shard, files of
    /// another sweep), 5 for files that could not be read, written or merged.
    pub fn exit_code(&self) -> u8 {
        match self {
            SweepError::BadShard { .. }
            | SweepError::JournalMismatch { .. }
            | SweepError::DefinitionMismatch { .. }
            | SweepError::Foreign { .. } => 2,
            _ => 5,
        }
    }
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Evaluates `f(index, &points[index])` on every point this shard owns, in parallel, and
/// returns the rows as `(global index, row)` in ascending index order (deterministic
/// whatever the thread scheduling).
///
/// Without [`SweepOptions::out_csv`] nothing touches the disk. With it, rows are journalled
/// as they finish, earlier rows are resumed (not re-evaluated) and the CSV is written
/// atomically at the end, as described in the [module docs](self). Rows must be flat serde
/// structs (fields `f64`, integers, `String`, `bool`, `Option` of those); their field names
/// become the CSV columns.
///
/// A panic in `f` propagates to the caller after the rows already finished are journalled;
/// rerunning resumes from them.
///
/// # Errors
/// [`SweepError::BadShard`] for an invalid [`Shard`] built by hand; file and format errors
/// (see [`SweepError`]) when resuming from or writing `out_csv`; [`SweepError::ThreadPool`].
///
/// # Example
/// ```
/// use serde::{Deserialize, Serialize};
/// use smartdust::sweep::{run, SweepOptions};
///
/// #[derive(Serialize, Deserialize)]
/// struct Row { n: f64, square: f64 }
///
/// let grid = [1.0, 1.5, 2.0];
/// let opts = SweepOptions { threads: Some(2), ..SweepOptions::default() };
/// let rows = run(&grid, &opts, |_, &n| Row { n, square: n * n })?;
/// assert_eq!(rows.iter().map(|(k, r)| (*k, r.square)).collect::<Vec<_>>(),
///            [(0, 1.0), (1, 2.25), (2, 4.0)]);
/// # Ok::<(), smartdust::sweep::SweepError>(())
/// ```
pub fn run<P, R, F>(points: &[P], opts: &SweepOptions, f: F) -> Result<Vec<(usize, R)>, SweepError>
where
    P: Sync,
    R: Serialize + DeserializeOwned + Send + Sync,
    F: Fn(usize, &P) -> R + Sync,
{
    run_chains(points, 1, opts, |k, p, _: &[&R]| f(k, p))
}

/// Like [`run`], for continuation: the points form consecutive chains of `chain_len`
/// (point `k` is link `k % chain_len` of chain `k / chain_len`), the links of a chain are
/// evaluated in order and `f(index, &point, previous)` receives the rows of the links
/// before it in its chain, in order (empty for a chain's first link), to warm-start or
/// extrapolate from. Chains run in parallel.
///
/// Sharding and resuming keep chains whole: a shard `i/N` owns chain `c` when
/// `c % N == i` (all its links), the journal header records `chain_len`, and a resumed
/// chain continues after its last journalled link, the journalled rows being passed in
/// `previous`.
/// Rows round-trip bit for bit through the journal, so a resumed chain computes exactly
/// what an uninterrupted run would have, provided `f` is deterministic in its arguments.
///
/// `chain_len = 1` is [`run`]. A `points.len()` that is not a multiple of `chain_len`
/// leaves a shorter last chain.
///
/// # Errors
/// As [`run`], and [`SweepError::ChainLength`] for `chain_len = 0`.
///
/// # Example
/// ```
/// use serde::{Deserialize, Serialize};
/// use smartdust::sweep::{run_chains, SweepOptions};
///
/// #[derive(Serialize, Deserialize)]
/// struct Row { x: f64, sum: f64 }
///
/// // Two chains of three: each row adds its x to the previous row's sum.
/// let xs = [1.0, 2.0, 3.0, 10.0, 20.0, 30.0];
/// let rows = run_chains(&xs, 3, &SweepOptions::default(), |_, &x, prev: &[&Row]| Row {
///     x,
///     sum: prev.last().map_or(0.0, |p| p.sum) + x,
/// })?;
/// assert_eq!(rows.iter().map(|(_, r)| r.sum).collect::<Vec<_>>(), [1.0, 3.0, 6.0, 10.0, 30.0, 60.0]);
/// # Ok::<(), smartdust::sweep::SweepError>(())
/// ```
pub fn run_chains<P, R, F>(
    points: &[P],
    chain_len: usize,
    opts: &SweepOptions,
    f: F,
) -> Result<Vec<(usize, R)>, SweepError>
where
    P: Sync,
    R: Serialize + DeserializeOwned + Send + Sync,
    F: Fn(usize, &P, &[&R]) -> R + Sync,
{
    if chain_len == 0 {
        return Err(SweepError::ChainLength);
    }
    let shard = match opts.shard {
        Some(s) => Some(s.validated(&s.to_string())?),
        None => None,
    };
    let owns = |k: usize| k < points.len() && shard.is_none_or(|s| s.owns(k / chain_len));
    let owned: Vec<usize> = (0..points.len()).filter(|&k| owns(k)).collect();
    let fingerprint = Fingerprint {
        points: points.len(),
        shard: shard.map(|s| s.to_string()),
        chain_len,
        description: opts.description.clone(),
    };
    // Resume: rows of an earlier complete CSV, then of the journal.
    let mut done: BTreeMap<usize, R> = BTreeMap::new();
    let mut expected: Option<(StringRecord, PathBuf)> = None;
    let mut journal = None;
    if let Some(out) = &opts.out_csv {
        let table = read_table(out)?;
        if table.is_some() {
            check_definition(out, &fingerprint)?;
        }
        if let Some(table) = table {
            if !table.columns.is_empty() {
                expected = Some((table.columns.clone(), out.clone()));
            }
            for row in table.rows {
                if !owns(row.index) {
                    return Err(SweepError::Foreign {
                        file: out.clone(),
                        line: row.line,
                        index: row.index,
                        sweep: fingerprint.to_string(),
                    });
                }
                let r = deserialize(&row.values, &table.columns, out, row.line)?;
                done.insert(row.index, r);
            }
        }
        let path = journal_path(out);
        let loaded = load_journal(&path, &fingerprint)?;
        if let Some(j) = &loaded.contents {
            match &expected {
                Some((cols, _)) if *cols != j.columns => {
                    return Err(SweepError::HeaderMismatch {
                        file: path.clone(),
                        expected: join(cols),
                        found: join(&j.columns),
                    });
                }
                _ => expected = Some((j.columns.clone(), path.clone())),
            }
            for row in &j.rows {
                if owns(row.index) {
                    let r = deserialize(&row.values, &j.columns, &path, row.line)?;
                    done.insert(row.index, r);
                }
            }
        }
        journal = Some(Mutex::new(JournalWriter::open(
            path,
            loaded.valid_len,
            loaded.contents.is_some(),
            fingerprint.clone(),
            expected.clone(),
        )?));
    }

    // The links still to evaluate, grouped by chain (each chain's in ascending order).
    let mut chains: Vec<Vec<usize>> = Vec::new();
    for &k in owned.iter().filter(|k| !done.contains_key(k)) {
        match chains.last_mut() {
            Some(c) if c[0] / chain_len == k / chain_len => c.push(k),
            _ => chains.push(vec![k]),
        }
    }
    let bar = progress_bar(opts.progress, owned.len(), done.len());

    let done_ref = &done;
    let evaluate = || -> Result<Vec<Vec<(usize, R)>>, SweepError> {
        chains
            .par_iter()
            .map(|chain| {
                let mut out: Vec<(usize, R)> = Vec::with_capacity(chain.len());
                for &k in chain {
                    if opts.cancel.as_ref().is_some_and(Cancel::is_set) {
                        break;
                    }
                    let first = k - k % chain_len;
                    let prev: Vec<&R> = (first..k)
                        .filter_map(|j| match out.iter().find(|(i, _)| *i == j) {
                            Some((_, r)) => Some(r),
                            None => done_ref.get(&j),
                        })
                        .collect();
                    let r = f(k, &points[k], &prev);
                    if let Some(j) = &journal {
                        let (columns, values) = flatten(k, &r)?;
                        // A poisoned lock means another row's writer panicked mid-write; the
                        // file is still append-only and consistent up to its last newline.
                        let mut j = j.lock().unwrap_or_else(|p| p.into_inner());
                        j.append(k, &columns, &values)?;
                    }
                    bar.inc(1);
                    out.push((k, r));
                }
                Ok(out)
            })
            .collect()
    };
    let fresh = match opts.threads {
        None => evaluate(),
        Some(threads) => rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|source| SweepError::ThreadPool { threads, source })?
            .install(evaluate),
    };
    let fresh = match fresh {
        Ok(rows) => rows,
        Err(e) => {
            bar.abandon();
            return Err(e);
        }
    };
    let fresh_count: usize = fresh.iter().map(Vec::len).sum();
    if opts.cancel.as_ref().is_some_and(Cancel::is_set) && done.len() + fresh_count < owned.len() {
        bar.abandon();
        return Err(SweepError::Cancelled {
            done: done.len() + fresh_count,
            total: owned.len(),
        });
    }
    bar.finish();
    done.extend(fresh.into_iter().flatten());
    let rows: Vec<(usize, R)> = done.into_iter().collect();

    if let Some(out) = &opts.out_csv {
        let mut table: Vec<(usize, StringRecord)> = Vec::with_capacity(rows.len());
        let mut columns = expected;
        for (k, r) in &rows {
            let (cols, values) = flatten(*k, r)?;
            match &columns {
                Some((c, file)) if *c != cols => {
                    return Err(SweepError::HeaderMismatch {
                        file: file.clone(),
                        expected: join(c),
                        found: join(&cols),
                    })
                }
                Some(_) => {}
                None => columns = Some((cols, out.clone())),
            }
            table.push((*k, values));
        }
        let columns = columns.map(|(c, _)| c).unwrap_or_default();
        write_definition(out, &fingerprint)?;
        write_table(out, &columns, &table)?;
        let path = journal_path(out);
        drop(journal);
        match fs::remove_file(&path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(io_err(&path)(e)),
            _ => {}
        }
    }
    Ok(rows)
}

fn progress_bar(show: bool, len: usize, done: usize) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} points, eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_position(done as u64);
    bar
}
