//! Shards `i/N`: which points of a sweep one process evaluates.

use std::fmt;
use std::str::FromStr;

use super::SweepError;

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

    pub(super) fn validated(self, input: &str) -> Result<Self, SweepError> {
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
