//! Checkpoints of the deorbit's averaged route, so that a long solve loses nothing when
//! it is interrupted, and warm re-solves from a converged extremal.
//!
//! With [`DeorbitCase::checkpoint`] set, [`super::averaged_solve::solve_deorbit_averaged`]
//! writes the file (JSON, replaced atomically: written beside it, then renamed) after the
//! averaged continuation reaches the targets at the starting A/m, after every step of the
//! A/m walk, and once the full shooting has converged. Started again with the same file,
//! the solve picks up where the file says:
//! - [`Stage::Averaged`]: the averaged extremal is re-solved at its A/m (a check that the
//!   file fits the case, one or two Gauss–Newton iterations) and the A/m walk carries on
//!   from there, with the secant and step factor it had;
//! - [`Stage::Full`]: the full problem is solved once from the converged unknowns (the
//!   warm re-solve of issue 11 item 8).
//!
//! The file records the case's model and targets ([`CaseKey`]); a file written for
//! another case is refused with the first field that differs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::averaged_am::AmWalk;
use super::cold::{DeorbitCase, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use crate::error::CaseError;
use crate::shoot::SolveStats;

/// The `format` field of every checkpoint this version writes and reads.
pub const FORMAT: &str = "smartdust-deorbit-checkpoint-1";

/// How far the solve that wrote the file had got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// An averaged extremal at the case's targets, A/m [`Checkpoint::area_to_mass_m2_kg`]
    /// (the A/m walk not finished).
    Averaged,
    /// The full problem converged at the case's A/m.
    Full,
}

/// The fields of a [`DeorbitCase`] a checkpoint is only valid for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseKey {
    pub epoch: String,
    pub area_to_mass_m2_kg: f64,
    pub start_area_to_mass_m2_kg: f64,
    pub terms: String,
    pub steering: String,
    pub l0_rad: f64,
    pub targets: Targets,
    pub rtol: f64,
    pub max_days: f64,
}

impl CaseKey {
    pub fn of(case: &DeorbitCase) -> Self {
        CaseKey {
            epoch: case.epoch.to_string(),
            area_to_mass_m2_kg: case.area_to_mass_m2_kg,
            start_area_to_mass_m2_kg: case.start_area_to_mass_m2_kg,
            terms: format!("{:?}", case.terms),
            steering: format!("{:?}", case.steering),
            l0_rad: case.l0_rad,
            targets: case.targets,
            rtol: case.rtol,
            max_days: case.max_days,
        }
    }

    /// The first field in which `self` (the file's) and `other` (the case's) differ, with
    /// both values.
    fn first_difference(&self, other: &CaseKey) -> Option<(&'static str, String, String)> {
        let fields: [(&'static str, String, String); 9] = [
            ("epoch", self.epoch.clone(), other.epoch.clone()),
            (
                "area_to_mass_m2_kg",
                self.area_to_mass_m2_kg.to_string(),
                other.area_to_mass_m2_kg.to_string(),
            ),
            (
                "start_area_to_mass_m2_kg",
                self.start_area_to_mass_m2_kg.to_string(),
                other.start_area_to_mass_m2_kg.to_string(),
            ),
            ("forces/shadow", self.terms.clone(), other.terms.clone()),
            ("steering", self.steering.clone(), other.steering.clone()),
            ("l0_rad", self.l0_rad.to_string(), other.l0_rad.to_string()),
            (
                "targets",
                format!("{:?}", self.targets),
                format!("{:?}", other.targets),
            ),
            ("rtol", self.rtol.to_string(), other.rtol.to_string()),
            (
                "max_days",
                self.max_days.to_string(),
                other.max_days.to_string(),
            ),
        ];
        fields.into_iter().find(|(_, a, b)| a != b)
    }
}

/// One checkpoint file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format: String,
    pub case: CaseKey,
    pub stage: Stage,
    pub area_to_mass_m2_kg: f64,
    /// The targets the extremal is at and the active set.
    pub targets: Targets,
    pub active: ActiveSet,
    pub unknowns: Unknowns,
    pub walk: AmWalk,
    /// The path so far and its work counts (wall time: of the runs before).
    pub path: Vec<PathStep>,
    pub stats: SolveStats,
}

impl Checkpoint {
    /// Writes `self` to `path` atomically (a temporary file beside it, then a rename).
    ///
    /// # Errors
    /// [`CaseError`] when the file cannot be written.
    pub fn save(&self, path: &Path) -> Result<(), CaseError> {
        let bad = |why: String| CaseError::invalid(format!("checkpoint {}", path.display()), why);
        let text = serde_json::to_string_pretty(self).map_err(|e| bad(e.to_string()))?;
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".part");
        std::fs::write(&tmp, text).map_err(|e| bad(format!("cannot write: {e}")))?;
        std::fs::rename(&tmp, path).map_err(|e| bad(format!("cannot replace: {e}")))
    }

    /// Reads the checkpoint at `path` for `case`: `Ok(None)` when there is no file yet.
    ///
    /// # Errors
    /// [`CaseError`] when the file cannot be read or parsed, has another format, or was
    /// written for another case (the first field that differs is named).
    pub fn load(path: &Path, case: &DeorbitCase) -> Result<Option<Checkpoint>, CaseError> {
        match Self::read(path)? {
            Some(c) => c.fits(path, case).map(|()| Some(c)),
            None => Ok(None),
        }
    }

    /// Reads the checkpoint at `path` without checking its case: `Ok(None)` when there is
    /// no file yet.
    ///
    /// # Errors
    /// [`CaseError`] when the file cannot be read or parsed, or has another format.
    pub fn read(path: &Path) -> Result<Option<Checkpoint>, CaseError> {
        let bad = |why: String| CaseError::invalid(format!("checkpoint {}", path.display()), why);
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(bad(format!("cannot read: {e}"))),
        };
        let c: Checkpoint = serde_json::from_str(&text)
            .map_err(|e| bad(format!("not a deorbit checkpoint: {e}")))?;
        if c.format != FORMAT {
            return Err(bad(format!(
                "format {:?}, this version reads {FORMAT:?}",
                c.format
            )));
        }
        Ok(Some(c))
    }

    /// Whether `self` (read from `path`) was written for `case`.
    ///
    /// # Errors
    /// [`CaseError`] naming the first field that differs, or an A/m outside the case's
    /// range.
    pub fn fits(&self, path: &Path, case: &DeorbitCase) -> Result<(), CaseError> {
        let bad = |why: String| CaseError::invalid(format!("checkpoint {}", path.display()), why);
        let c = self;
        if let Some((field, file, here)) = c.case.first_difference(&CaseKey::of(case)) {
            return Err(bad(format!(
                "written for {field} = {file}, this case has {here}"
            )));
        }
        let am_ok = c.area_to_mass_m2_kg.is_finite()
            && c.area_to_mass_m2_kg >= case.area_to_mass_m2_kg
            && c.area_to_mass_m2_kg <= c.case.start_area_to_mass_m2_kg.max(case.area_to_mass_m2_kg);
        if !am_ok {
            return Err(bad(format!(
                "area_to_mass_m2_kg = {} outside [{}, {}]",
                c.area_to_mass_m2_kg, case.area_to_mass_m2_kg, case.start_area_to_mass_m2_kg
            )));
        }
        Ok(())
    }
}
