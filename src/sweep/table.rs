//! Sweep CSVs: reading, atomic writing, and rows flattened to records.

use std::fs::{self, File};
use std::io;
use std::path::Path;

use csv::StringRecord;
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{io_err, SweepError};

/// One record of a CSV or a journal: its global index, the other fields and the line.
pub(super) struct Row {
    pub(super) index: usize,
    pub(super) values: StringRecord,
    pub(super) line: u64,
}

/// A CSV with a leading `index` column, split into the other columns and the rows.
pub(super) struct Table {
    pub(super) columns: StringRecord,
    pub(super) rows: Vec<Row>,
}

/// The largest sweep CSV or journal read, in bytes (256 MiB: some million rows). A larger
/// file (or `/dev/zero`) is refused with [`SweepError::TooLarge`] rather than read
/// without bound.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// A reader that fails once more than [`MAX_FILE_BYTES`] have been read (also for files
/// whose metadata reports no length, such as devices).
pub(super) struct Capped<R> {
    inner: R,
    read: u64,
}

impl<R: io::Read> io::Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        if self.read > MAX_FILE_BYTES {
            return Err(io::Error::new(
                io::ErrorKind::FileTooLarge,
                "file too large",
            ));
        }
        Ok(n)
    }
}

/// Opens `path` for reading if it is a regular file of at most [`MAX_FILE_BYTES`];
/// `None` if it does not exist.
pub(super) fn open_capped(path: &Path) -> Result<Option<Capped<File>>, SweepError> {
    let meta = match fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io_err(path)(e)),
    };
    if !meta.is_file() {
        return Err(SweepError::NotRegularFile {
            path: path.to_path_buf(),
            kind: file_kind(&meta.file_type()),
        });
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(SweepError::TooLarge {
            path: path.to_path_buf(),
            bytes: meta.len(),
            max_bytes: MAX_FILE_BYTES,
        });
    }
    let file = File::open(path).map_err(io_err(path))?;
    Ok(Some(Capped {
        inner: file,
        read: 0,
    }))
}

/// Maps a read error past the cap to [`SweepError::TooLarge`].
pub(super) fn capped_err(path: &Path, e: io::Error) -> SweepError {
    if e.kind() == io::ErrorKind::FileTooLarge {
        SweepError::TooLarge {
            path: path.to_path_buf(),
            bytes: MAX_FILE_BYTES + 1,
            max_bytes: MAX_FILE_BYTES,
        }
    } else {
        io_err(path)(e)
    }
}

fn file_kind(t: &fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_block_device() || t.is_char_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Refuses to replace anything at `path` but a regular file: the atomic rename would turn
/// a device, FIFO or symbolic link into a regular file.
pub(super) fn check_replaceable(path: &Path) -> Result<(), SweepError> {
    match fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => Err(SweepError::NotRegularFile {
            path: path.to_path_buf(),
            kind: file_kind(&m.file_type()),
        }),
        Ok(_) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_err(path)(e)),
    }
}

/// Reads a sweep CSV; `None` if the file does not exist. An empty file has no columns.
pub(super) fn read_table(path: &Path) -> Result<Option<Table>, SweepError> {
    let Some(file) = open_capped(path)? else {
        return Ok(None);
    };
    let csv_err = |line| {
        move |source: csv::Error| match source.kind() {
            csv::ErrorKind::Io(e) if e.kind() == io::ErrorKind::FileTooLarge => {
                SweepError::TooLarge {
                    path: path.to_path_buf(),
                    bytes: MAX_FILE_BYTES + 1,
                    max_bytes: MAX_FILE_BYTES,
                }
            }
            _ => SweepError::Csv {
                path: path.to_path_buf(),
                line,
                source,
            },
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
pub(super) fn write_table(
    path: &Path,
    columns: &StringRecord,
    rows: &[(usize, StringRecord)],
) -> Result<(), SweepError> {
    check_replaceable(path)?;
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
pub(super) fn flatten<R: Serialize>(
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

pub(super) fn deserialize<R: DeserializeOwned>(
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

pub(super) fn join(r: &StringRecord) -> String {
    r.iter().collect::<Vec<_>>().join(",")
}
