//! Joining the CSVs of a sharded sweep.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};

use csv::StringRecord;

use super::table::{join, read_table, write_table};
use super::SweepError;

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
    /// The first (at most [`MISSING_LISTED`]) indices below the largest one written that
    /// no input had: a missing shard or an unfinished run. (Points past the largest index
    /// cannot be detected.)
    pub missing: Vec<usize>,
    /// How many indices are missing in all (the list above is cut at [`MISSING_LISTED`],
    /// so a stray index like 99999999999 costs no memory).
    pub missing_count: usize,
}

/// At most this many missing indices are listed in [`MergeReport::missing`].
pub const MISSING_LISTED: usize = 1000;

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
        missing_count: 0,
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
    if let Some(&last) = rows.keys().next_back() {
        // Every key is distinct and <= last, so `last + 1 − rows` indices are missing.
        report.missing_count = last - (rows.len() - 1);
        report.missing = (0..last)
            .filter(|k| !rows.contains_key(k))
            .take(MISSING_LISTED)
            .collect();
    }
    report.rows = rows.len();
    let columns = header.map(|(h, _)| h).unwrap_or_default();
    let table: Vec<(usize, StringRecord)> = rows.into_iter().map(|(k, (v, _))| (k, v)).collect();
    write_table(out, &columns, &table)?;
    Ok(report)
}
