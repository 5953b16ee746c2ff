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

use std::collections::BTreeMap;
use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;

use csv::StringRecord;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The journal format written in every journal header; a journal with another is refused.
const JOURNAL_FORMAT: &str = "smartdust-sweep-journal/1";

/// One shard `i/N` of a sweep: the points whose global index `k` has `k % N == i`.
///
/// Round-robin (rather than contiguous blocks) so that shards get similar work when the
/// cost of a point varies smoothly along the grid. Parse it from the command line with
/// [`FromStr`] (`"0/4"`); the errors name `--shard` and the bound.
///
/// ```
/// use smartdust::sweep::Shard;
///
/// let s: Shard = "1/3".parse()?;
/// assert_eq!((0..8).filter(|&k| s.owns(k)).collect::<Vec<_>>(), [1, 4, 7]);
/// assert_eq!(s.to_string(), "1/3");
/// let e = "3/3".parse::<Shard>().unwrap_err().to_string();
/// assert!(e.contains("--shard") && e.contains("< N = 3"));
/// # Ok::<(), smartdust::sweep::SweepError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    /// This shard's number, `0 ≤ index < count`.
    pub index: usize,
    /// How many shards the sweep is split into, `count ≥ 1`.
    pub count: usize,
}

impl Shard {
    /// The shard `index/count`, validated.
    ///
    /// # Errors
    /// [`SweepError::BadShard`] when `count == 0` or `index ≥ count`.
    pub fn new(index: usize, count: usize) -> Result<Self, SweepError> {
        Shard { index, count }.validated(&format!("{index}/{count}"))
    }

    fn validated(self, input: &str) -> Result<Self, SweepError> {
        let problem = if self.count == 0 {
            ShardProblem::ZeroCount
        } else if self.index >= self.count {
            ShardProblem::IndexTooLarge {
                index: self.index,
                count: self.count,
            }
        } else {
            return Ok(self);
        };
        Err(SweepError::BadShard {
            input: input.to_string(),
            problem,
        })
    }

    /// Whether this shard evaluates the point with global index `point_index`:
    /// `point_index % count == index`. Deterministic, so independent processes agree.
    /// An invalid shard (`count == 0`) owns nothing.
    pub fn owns(&self, point_index: usize) -> bool {
        self.count > 0 && point_index % self.count == self.index
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = SweepError;

    /// Parses `"i/N"` (surrounding whitespace allowed) with `0 ≤ i < N`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let syntax = || SweepError::BadShard {
            input: s.to_string(),
            problem: ShardProblem::Syntax,
        };
        let (i, n) = s.trim().split_once('/').ok_or_else(syntax)?;
        let index = i.trim().parse::<usize>().map_err(|_| syntax())?;
        let count = n.trim().parse::<usize>().map_err(|_| syntax())?;
        Shard { index, count }.validated(s)
    }
}

/// What is wrong with a shard specification (see [`SweepError::BadShard`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardProblem {
    /// Not of the form `i/N` with non-negative integers.
    Syntax,
    /// `N = 0`.
    ZeroCount,
    /// `i ≥ N` (shards are numbered from 0).
    IndexTooLarge { index: usize, count: usize },
}

impl fmt::Display for ShardProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShardProblem::Syntax => {
                write!(f, "expected \"i/N\" with integers 0 ≤ i < N, e.g. \"0/4\"")
            }
            ShardProblem::ZeroCount => write!(f, "shard count N = 0: must be ≥ 1"),
            ShardProblem::IndexTooLarge { index, count } => write!(
                f,
                "shard index i = {index} is out of bounds: must be < N = {count} (shards count from 0)"
            ),
        }
    }
}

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

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeReport {
    /// Input files read (including empty ones).
    pub files: usize,
    /// Input files that were empty (a shard that owned no points) and were skipped.
    pub empty_files: usize,
    /// Distinct rows written.
    pub rows: usize,
    /// Rows dropped because an identical row with the same index was already read.
    pub duplicates: usize,
    /// Indices below the largest one written that no input had: a missing shard or an
    /// unfinished run. (Points past the largest index cannot be detected.)
    pub missing: Vec<usize>,
}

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
    /// [`merge`] was given no inputs.
    #[error("merge needs at least one input CSV")]
    NoInputs,
    /// [`SweepOptions::cancel`] was raised: `done` of `total` owned points were finished
    /// (and journalled, with `out_csv`).
    #[error("sweep cancelled after {done} of {total} points")]
    Cancelled { done: usize, total: usize },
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
    };
    // Resume: rows of an earlier complete CSV, then of the journal.
    let mut done: BTreeMap<usize, R> = BTreeMap::new();
    let mut expected: Option<(StringRecord, PathBuf)> = None;
    let mut journal = None;
    if let Some(out) = &opts.out_csv {
        if let Some(table) = read_table(out)? {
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
                        expected: join(&cols),
                        found: join(c),
                    })
                }
                Some(_) => {}
                None => columns = Some((cols, out.clone())),
            }
            table.push((*k, values));
        }
        let columns = columns.map(|(c, _)| c).unwrap_or_default();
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

/// Joins the CSVs of a sharded sweep (or of any runs of one sweep) into `out`.
///
/// Every non-empty input must have the same header, starting with `index`. Rows are
/// written sorted by index; a row whose index was already read must be identical to the
/// first one (field by field) and is then dropped, else it is a conflict. Empty inputs (a
/// shard that owned no points) are skipped. `out` is written atomically, and may be one of
/// the inputs. When the inputs are the shard CSVs of one sweep, the output is
/// byte-identical to the CSV of the unsharded sweep.
///
/// # Errors
/// [`SweepError::NoInputs`]; [`SweepError::HeaderMismatch`] naming the first file whose
/// header differs from the first non-empty one's; [`SweepError::Conflict`] naming the
/// index and both files; [`SweepError::BadIndex`], [`SweepError::Csv`] and
/// [`SweepError::Io`] naming the file.
///
/// See the [module docs](self) for an example.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeReport, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::NoInputs);
    }
    let mut header: Option<(StringRecord, &Path)> = None;
    let mut rows: BTreeMap<usize, (StringRecord, &Path)> = BTreeMap::new();
    let mut report = MergeReport {
        files: inputs.len(),
        empty_files: 0,
        rows: 0,
        duplicates: 0,
        missing: Vec::new(),
    };
    for file in inputs {
        let table = read_table(file)?.ok_or_else(|| SweepError::Io {
            path: file.clone(),
            source: io::Error::new(io::ErrorKind::NotFound, "no such file"),
        })?;
        if table.columns.is_empty() && table.rows.is_empty() {
            report.empty_files += 1;
            continue;
        }
        match &header {
            Some((h, _)) if *h != table.columns => {
                return Err(SweepError::HeaderMismatch {
                    file: file.clone(),
                    expected: format!("index,{}", join(h)),
                    found: format!("index,{}", join(&table.columns)),
                })
            }
            Some(_) => {}
            None => header = Some((table.columns.clone(), file)),
        }
        for row in table.rows {
            match rows.get(&row.index) {
                Some((first, _)) if *first == row.values => report.duplicates += 1,
                Some((_, first_file)) => {
                    return Err(SweepError::Conflict {
                        index: row.index,
                        first: first_file.to_path_buf(),
                        second: file.clone(),
                    })
                }
                None => {
                    rows.insert(row.index, (row.values, file));
                }
            }
        }
    }
    let last = rows.keys().next_back().copied();
    report.missing = (0..last.unwrap_or(0))
        .filter(|k| !rows.contains_key(k))
        .collect();
    report.rows = rows.len();
    let columns = header.map(|(h, _)| h).unwrap_or_default();
    let table: Vec<(usize, StringRecord)> = rows.into_iter().map(|(k, (v, _))| (k, v)).collect();
    write_table(out, &columns, &table)?;
    Ok(report)
}

/// What a journal must match: the point count and the shard.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Fingerprint {
    points: usize,
    shard: Option<String>,
    /// Links per chain ([`run_chains`]); 1 for independent points.
    chain_len: usize,
}

impl fmt::Display for Fingerprint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.shard {
            Some(s) => write!(f, "{} points, shard {s}", self.points)?,
            None => write!(f, "{} points, unsharded", self.points)?,
        }
        if self.chain_len != 1 {
            write!(f, ", chains of {}", self.chain_len)?;
        }
        Ok(())
    }
}

#[derive(Serialize, Deserialize)]
struct JournalHeader {
    format: String,
    points: usize,
    shard: Option<String>,
    /// Absent (and not written) for independent points, so their journals stay as before.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    chain_len: usize,
    columns: Vec<String>,
}

fn one() -> usize {
    1
}

fn is_one(k: &usize) -> bool {
    *k == 1
}

#[derive(Serialize, Deserialize)]
struct JournalRow {
    index: usize,
    values: Vec<String>,
}

/// One record of a CSV or a journal: its global index, the other fields and the line.
struct Row {
    index: usize,
    values: StringRecord,
    line: u64,
}

struct Journal {
    columns: StringRecord,
    rows: Vec<Row>,
}

struct LoadedJournal {
    /// `None` when there was no journal, or nothing in it but an unterminated line.
    contents: Option<Journal>,
    /// Length in bytes of the complete lines; the file is cut to it before appending.
    valid_len: u64,
}

fn journal_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".journal");
    PathBuf::from(p)
}

fn load_journal(path: &Path, fingerprint: &Fingerprint) -> Result<LoadedJournal, SweepError> {
    let bytes = match fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Ok(LoadedJournal {
                contents: None,
                valid_len: 0,
            })
        }
        Err(e) => return Err(io_err(path)(e)),
    };
    // Complete lines only: an unterminated tail is the row that was in flight.
    let valid_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    let mut lines = bytes[..valid_len]
        .split(|&b| b == b'\n')
        .enumerate()
        .map(|(n, l)| (n as u64 + 1, l))
        .filter(|(_, l)| !l.is_empty());
    let json_err = |line| {
        move |source| SweepError::Json {
            path: path.to_path_buf(),
            line,
            source,
        }
    };
    let Some((n, first)) = lines.next() else {
        return Ok(LoadedJournal {
            contents: None,
            valid_len: valid_len as u64,
        });
    };
    let header: JournalHeader = serde_json::from_slice(first).map_err(json_err(n))?;
    let found = Fingerprint {
        points: header.points,
        shard: header.shard,
        chain_len: header.chain_len,
    };
    if header.format != JOURNAL_FORMAT || found != *fingerprint {
        return Err(SweepError::JournalMismatch {
            path: path.to_path_buf(),
            journal: if header.format == JOURNAL_FORMAT {
                found.to_string()
            } else {
                format!("format {:?}", header.format)
            },
            sweep: fingerprint.to_string(),
        });
    }
    let columns = StringRecord::from(header.columns);
    let mut rows = Vec::new();
    for (n, line) in lines {
        let row: JournalRow = serde_json::from_slice(line).map_err(json_err(n))?;
        if row.values.len() != columns.len() {
            return Err(SweepError::Journal {
                path: path.to_path_buf(),
                line: n,
                what: format!(
                    "{} values for the header's {} columns",
                    row.values.len(),
                    columns.len()
                ),
            });
        }
        rows.push(Row {
            index: row.index,
            values: StringRecord::from(row.values),
            line: n,
        });
    }
    Ok(LoadedJournal {
        contents: Some(Journal { columns, rows }),
        valid_len: valid_len as u64,
    })
}

/// The append side of the journal, shared by the workers behind a mutex.
struct JournalWriter {
    path: PathBuf,
    file: File,
    header_written: bool,
    fingerprint: Fingerprint,
    /// The columns every row must have, and the file they came from.
    columns: Option<(StringRecord, PathBuf)>,
}

impl JournalWriter {
    fn open(
        path: PathBuf,
        valid_len: u64,
        header_written: bool,
        fingerprint: Fingerprint,
        columns: Option<(StringRecord, PathBuf)>,
    ) -> Result<Self, SweepError> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(io_err(&path))?;
        // Cut an unterminated last line so that the next row starts on a line of its own.
        if file.metadata().map_err(io_err(&path))?.len() != valid_len {
            file.set_len(valid_len).map_err(io_err(&path))?;
        }
        Ok(JournalWriter {
            path,
            file,
            header_written,
            fingerprint,
            columns,
        })
    }

    /// Appends one row (preceded by the header if it is the first) in a single write.
    fn append(
        &mut self,
        index: usize,
        columns: &StringRecord,
        values: &StringRecord,
    ) -> Result<(), SweepError> {
        match &self.columns {
            Some((c, file)) if c != columns => {
                return Err(SweepError::HeaderMismatch {
                    file: file.clone(),
                    expected: join(columns),
                    found: join(c),
                })
            }
            Some(_) => {}
            None => self.columns = Some((columns.clone(), self.path.clone())),
        }
        let row_err = |e: serde_json::Error| SweepError::Row {
            index,
            what: e.to_string(),
        };
        let mut text = String::new();
        if !self.header_written {
            let header = JournalHeader {
                format: JOURNAL_FORMAT.to_string(),
                points: self.fingerprint.points,
                shard: self.fingerprint.shard.clone(),
                chain_len: self.fingerprint.chain_len,
                columns: columns.iter().map(str::to_string).collect(),
            };
            text += &serde_json::to_string(&header).map_err(row_err)?;
            text.push('\n');
        }
        let row = JournalRow {
            index,
            values: values.iter().map(str::to_string).collect(),
        };
        text += &serde_json::to_string(&row).map_err(row_err)?;
        text.push('\n');
        self.file
            .write_all(text.as_bytes())
            .and_then(|()| self.file.flush())
            .map_err(io_err(&self.path))?;
        self.header_written = true;
        Ok(())
    }
}

/// A CSV with a leading `index` column, split into the other columns and the rows.
struct Table {
    columns: StringRecord,
    rows: Vec<Row>,
}

/// Reads a sweep CSV; `None` if the file does not exist. An empty file has no columns.
fn read_table(path: &Path) -> Result<Option<Table>, SweepError> {
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io_err(path)(e)),
    };
    let csv_err = |line| {
        move |source| SweepError::Csv {
            path: path.to_path_buf(),
            line,
            source,
        }
    };
    let mut rdr = csv::Reader::from_reader(io::BufReader::new(file));
    let header = rdr.headers().map_err(csv_err(1))?.clone();
    if header.is_empty() {
        return Ok(Some(Table {
            columns: StringRecord::new(),
            rows: Vec::new(),
        }));
    }
    if header.get(0) != Some("index") {
        return Err(SweepError::HeaderMismatch {
            file: path.to_path_buf(),
            expected: "index,…".to_string(),
            found: join(&header),
        });
    }
    let columns: StringRecord = header.iter().skip(1).collect();
    let mut rows = Vec::new();
    let mut record = StringRecord::new();
    loop {
        let line = rdr.position().line();
        if !rdr.read_record(&mut record).map_err(csv_err(line))? {
            break;
        }
        let line = record.position().map_or(line, |p| p.line());
        let field = record.get(0).unwrap_or("");
        let index = field.parse::<usize>().map_err(|_| SweepError::BadIndex {
            file: path.to_path_buf(),
            line,
            value: field.to_string(),
        })?;
        rows.push(Row {
            index,
            values: record.iter().skip(1).collect(),
            line,
        });
    }
    Ok(Some(Table { columns, rows }))
}

/// Writes `index` + `columns`, then one record per row, to `path` atomically: a temporary
/// file in the same directory, synced, then renamed over `path`. No columns and no rows:
/// an empty file.
fn write_table(
    path: &Path,
    columns: &StringRecord,
    rows: &[(usize, StringRecord)],
) -> Result<(), SweepError> {
    let name = path.file_name().ok_or_else(|| SweepError::Io {
        path: path.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidInput, "not a file path"),
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp-{}", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let write = || -> Result<(), SweepError> {
        let file = File::create(&tmp).map_err(io_err(&tmp))?;
        let mut w = csv::Writer::from_writer(file);
        let csv_err = |source| SweepError::Csv {
            path: tmp.clone(),
            line: 0,
            source,
        };
        if !columns.is_empty() || !rows.is_empty() {
            w.write_record(std::iter::once("index").chain(columns.iter()))
                .map_err(csv_err)?;
        }
        for (k, values) in rows {
            let k = k.to_string();
            w.write_record(std::iter::once(k.as_str()).chain(values.iter()))
                .map_err(csv_err)?;
        }
        let file = w.into_inner().map_err(|e| SweepError::Io {
            path: tmp.clone(),
            source: io::Error::other(e.to_string()),
        })?;
        file.sync_all().map_err(io_err(&tmp))?;
        fs::rename(&tmp, path).map_err(io_err(path))
    };
    let result = write();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// A row as CSV: its column names and its fields, exactly as the CSV writer prints them.
fn flatten<R: Serialize>(
    index: usize,
    row: &R,
) -> Result<(StringRecord, StringRecord), SweepError> {
    let row_err = |what: String| SweepError::Row { index, what };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(row).map_err(|e| row_err(e.to_string()))?;
    let bytes = w.into_inner().map_err(|e| row_err(e.to_string()))?;
    let mut rdr = csv::Reader::from_reader(bytes.as_slice());
    let columns = rdr.headers().map_err(|e| row_err(e.to_string()))?.clone();
    let mut values = StringRecord::new();
    match rdr.read_record(&mut values) {
        Ok(true) if values.len() == columns.len() => Ok((columns, values)),
        Ok(_) => Err(row_err(
            "it has no named fields (use a struct, not a scalar or tuple)".to_string(),
        )),
        Err(e) => Err(row_err(e.to_string())),
    }
}

fn deserialize<R: DeserializeOwned>(
    values: &StringRecord,
    columns: &StringRecord,
    path: &Path,
    line: u64,
) -> Result<R, SweepError> {
    values
        .deserialize(Some(columns))
        .map_err(|source| SweepError::Csv {
            path: path.to_path_buf(),
            line,
            source,
        })
}

fn join(r: &StringRecord) -> String {
    r.iter().collect::<Vec<_>>().join(",")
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
