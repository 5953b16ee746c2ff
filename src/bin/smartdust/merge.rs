//! `smartdust merge`: join the shard CSVs of a sweep.

use std::path::PathBuf;

use smartdust::error::CaseError;

use crate::common::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// Output CSV.
    #[arg(long)]
    out: PathBuf,
    /// Exit 0 even when indices are missing (a partial merge); by default the merged
    /// CSV is still written but the exit code is 5.
    #[arg(long)]
    allow_missing: bool,
    /// Shard CSVs.
    inputs: Vec<PathBuf>,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let Args {
        out,
        allow_missing,
        inputs,
    } = a;
    if inputs.is_empty() {
        return Err(CaseError::invalid("merge inputs", "give at least one shard CSV").into());
    }
    let r = smartdust::sweep::merge(&inputs, &out)?;
    println!(
        "merged {} files ({} empty) into {}: {} rows, {} duplicates, {} missing indices{}",
        r.files,
        r.empty_files,
        out.display(),
        r.rows,
        r.duplicates,
        r.missing_count,
        if r.missing_count == 0 {
            String::new()
        } else {
            format!(" (first: {:?})", &r.missing[..r.missing.len().min(10)])
        }
    );
    if r.missing_count == 0 || allow_missing {
        Ok(())
    } else {
        Err(Failure::new(
            5,
            format!(
                "merge incomplete: {} indices missing (a shard not run or not finished); {} was written; --allow-missing accepts a partial merge",
                r.missing_count,
                out.display()
            ),
        ))
    }
}
