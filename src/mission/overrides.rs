//! The command line's run options (`--days`, `--perturbations`, `--open-loop`,
//! `--model-passes`, `--aim-off`) applied to [`MissionSettings`], validated in one place so
//! `smartdust mission` and the Python binding refuse the same input with the same message.

use super::case::{bounds, Perturbations};
use super::guidance::MissionSettings;
use crate::error::CaseError;

/// `smartdust mission`'s options over a case; `None` / `false` / `0` leave the case's
/// settings (and [`MissionSettings::new`]'s defaults) as they are.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Overrides<'a> {
    /// `--days`: revolutions start until then (in [`bounds::DAYS`]).
    pub days: Option<f64>,
    /// `--perturbations`: `none`, `all` or a comma-separated list
    /// ([`Perturbations::parse_list`]).
    pub perturbations: Option<&'a str>,
    /// `--open-loop`: fly the first revolution's law unchanged.
    pub open_loop: bool,
    /// `--model-passes`: full-model correction passes per revolution, in `[0, 3]`.
    pub model_passes: usize,
    /// `--aim-off`: the parts of the predicted miss a correction pass aims off, a
    /// comma-separated list of `a`, `e`, `apse` (each once); needs `model_passes ≥ 1`.
    pub aim_off: Option<&'a str>,
}

impl MissionSettings {
    /// The settings with `o` applied.
    ///
    /// # Errors
    /// [`CaseError`] naming the option (`--days`, `--perturbations`, `--model-passes`,
    /// `--aim-off`) and its bound, the unknown name, or (`--aim-off` without
    /// `--model-passes`) what it needs.
    pub fn with_overrides(mut self, o: &Overrides<'_>) -> Result<Self, CaseError> {
        if let Some(d) = o.days {
            let [lo, hi] = bounds::DAYS;
            if !(d.is_finite() && (lo..=hi).contains(&d)) {
                return Err(CaseError::bounds("--days", d, format!("in [{lo}, {hi}]")));
            }
            self.days = d;
        }
        if let Some(p) = o.perturbations {
            self.perturbations = Perturbations::parse_list("--perturbations", p)?;
        }
        self.open_loop = o.open_loop;
        if o.model_passes > 3 {
            return Err(CaseError::bounds(
                "--model-passes",
                o.model_passes as f64,
                "in [0, 3]",
            ));
        }
        self.model_passes = o.model_passes;
        if let Some(list) = o.aim_off {
            if o.model_passes == 0 {
                return Err(CaseError::invalid("--aim-off", "needs --model-passes ≥ 1"));
            }
            self.aim_off = parse_aim_off(list)?;
        }
        Ok(self)
    }
}

/// `--aim-off a,e,apse`: which parts of the predicted miss `[a, e, apse line]` a
/// correction pass aims off.
///
/// # Errors
/// [`CaseError`] on `--aim-off` for an unknown element or one given twice.
pub fn parse_aim_off(list: &str) -> Result<[bool; 3], CaseError> {
    let mut mask = [false; 3];
    for part in list.split(',') {
        let i = match part.trim() {
            "a" => 0,
            "e" => 1,
            "apse" => 2,
            other => {
                return Err(CaseError::invalid(
                    "--aim-off",
                    format!("unknown element {other:?}: a comma-separated list of a, e, apse"),
                ))
            }
        };
        if mask[i] {
            return Err(CaseError::invalid(
                "--aim-off",
                format!("{:?} given twice", part.trim()),
            ));
        }
        mask[i] = true;
    }
    Ok(mask)
}
