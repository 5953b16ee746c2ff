//! The append-only JSON-lines journal that makes a sweep resumable.

use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use csv::StringRecord;
use serde::{Deserialize, Serialize};

use super::table::{capped_err, check_replaceable, join, open_capped, Row};
use super::{io_err, SweepError};

/// The journal format written in every journal header; a journal with another is refused.
pub(super) const JOURNAL_FORMAT: &str = "smartdust-sweep-journal/1";

/// What a journal must match: the point count and the shard.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Fingerprint {
    pub(super) points: usize,
    pub(super) shard: Option<String>,
    /// Links per chain ([`run_chains`]); 1 for independent points.
    pub(super) chain_len: usize,
    /// The caller's description of what defines the sweep ([`SweepOptions::description`]).
    pub(super) description: String,
}

impl Fingerprint {
    /// A short stable digest of the description (FNV-1a, 64 bit), for messages.
    pub(super) fn digest(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self.description.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }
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
        if !self.description.is_empty() {
            write!(f, ", definition {}", self.digest())?;
        }
        Ok(())
    }
}

#[derive(Serialize, Deserialize)]
pub(super) struct JournalHeader {
    pub(super) format: String,
    pub(super) points: usize,
    pub(super) shard: Option<String>,
    /// Absent (and not written) for independent points, so their journals stay as before.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub(super) chain_len: usize,
    /// [`Fingerprint::description`]; absent for a sweep without one.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub(super) sweep: String,
    pub(super) columns: Vec<String>,
}

pub(super) fn one() -> usize {
    1
}

pub(super) fn is_one(k: &usize) -> bool {
    *k == 1
}

#[derive(Serialize, Deserialize)]
pub(super) struct JournalRow {
    pub(super) index: usize,
    pub(super) values: Vec<String>,
}

pub(super) struct Journal {
    pub(super) columns: StringRecord,
    pub(super) rows: Vec<Row>,
}

pub(super) struct LoadedJournal {
    /// `None` when there was no journal, or nothing in it but an unterminated line.
    pub(super) contents: Option<Journal>,
    /// Length in bytes of the complete lines; the file is cut to it before appending.
    pub(super) valid_len: u64,
}

pub(super) fn journal_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".journal");
    PathBuf::from(p)
}

pub(super) fn load_journal(
    path: &Path,
    fingerprint: &Fingerprint,
) -> Result<LoadedJournal, SweepError> {
    let Some(mut file) = open_capped(path)? else {
        return Ok(LoadedJournal {
            contents: None,
            valid_len: 0,
        });
    };
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes)
        .map_err(|e| capped_err(path, e))?;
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
        description: header.sweep,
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
pub(super) struct JournalWriter {
    pub(super) path: PathBuf,
    pub(super) file: File,
    pub(super) header_written: bool,
    pub(super) fingerprint: Fingerprint,
    /// The columns every row must have, and the file they came from.
    pub(super) columns: Option<(StringRecord, PathBuf)>,
}

impl JournalWriter {
    pub(super) fn open(
        path: PathBuf,
        valid_len: u64,
        header_written: bool,
        fingerprint: Fingerprint,
        columns: Option<(StringRecord, PathBuf)>,
    ) -> Result<Self, SweepError> {
        check_replaceable(&path)?;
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
    pub(super) fn append(
        &mut self,
        index: usize,
        columns: &StringRecord,
        values: &StringRecord,
    ) -> Result<(), SweepError> {
        match &self.columns {
            Some((c, file)) if c != columns => {
                return Err(SweepError::HeaderMismatch {
                    file: file.clone(),
                    expected: join(c),
                    found: join(columns),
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
                sweep: self.fingerprint.description.clone(),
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

/// The definition file `<out_csv>.sweep` written beside a finished CSV of a sweep with a
/// description, so that a rerun can tell whether the CSV belongs to it.
pub(super) fn definition_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".sweep");
    PathBuf::from(p)
}

#[derive(Serialize, Deserialize)]
struct DefinitionFile {
    format: String,
    sweep: String,
}

/// Checks that the finished CSV `out` was written by the sweep `fingerprint` describes:
/// its definition file must hold the same description (no file: no description).
pub(super) fn check_definition(out: &Path, fingerprint: &Fingerprint) -> Result<(), SweepError> {
    let path = definition_path(out);
    let found = match open_capped(&path)? {
        None => String::new(),
        Some(mut file) => {
            let mut bytes = Vec::new();
            file.read_to_end(&mut bytes)
                .map_err(|e| capped_err(&path, e))?;
            let d: DefinitionFile =
                serde_json::from_slice(&bytes).map_err(|source| SweepError::Json {
                    path: path.clone(),
                    line: 1,
                    source,
                })?;
            d.sweep
        }
    };
    if found != fingerprint.description {
        let digest = |d: &str| {
            Fingerprint {
                description: d.to_string(),
                ..fingerprint.clone()
            }
            .digest()
        };
        let none = |d: &str| {
            if d.is_empty() {
                "none".to_string()
            } else {
                digest(d)
            }
        };
        return Err(SweepError::DefinitionMismatch {
            path: out.to_path_buf(),
            found: none(&found),
            expected: none(&fingerprint.description),
        });
    }
    Ok(())
}

/// Writes (or, without a description, removes) the definition file of `out`.
pub(super) fn write_definition(out: &Path, fingerprint: &Fingerprint) -> Result<(), SweepError> {
    let path = definition_path(out);
    if fingerprint.description.is_empty() {
        return match fs::remove_file(&path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => Err(io_err(&path)(e)),
            _ => Ok(()),
        };
    }
    check_replaceable(&path)?;
    let text = serde_json::to_string(&DefinitionFile {
        format: JOURNAL_FORMAT.to_string(),
        sweep: fingerprint.description.clone(),
    })
    .map_err(|e| SweepError::Row {
        index: 0,
        what: e.to_string(),
    })?;
    fs::write(&path, text + "\n").map_err(io_err(&path))
}
