//! `[control]`: how the sail is pointed, from the case table to an
//! [`Attitude`](crate::force::attitude::Attitude).
//!
//! This file is the extension point for steering laws: a new law adds its keys to
//! [`ControlTable`], a variant to [`Control`], one arm in [`ControlTable::validate`] and one
//! in [`Control::attitude`] (which may return [`Attitude::Law`] with any
//! [`AttitudeLaw`](crate::force::attitude::AttitudeLaw)). Nothing else of the case parser
//! changes.
//!
//! ```toml
//! [control]
//! attitude = "fixed"      # sun_pointing (default) | fixed
//! cone_deg = 35.26        # fixed only: cone angle α from the frame's x axis, [0, 90]
//! clock_deg = 90.0        # fixed only: clock angle δ, 000 eq (1)
//! frame = "sunlight"      # fixed only: sunlight | rtn | velocity
//! ```

use serde::Deserialize;

use super::presets::Constants;
use crate::error::CaseError;
use crate::force::attitude::{Attitude, AttitudeFrame};

/// The `[control]` table as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlTable {
    pub attitude: Option<String>,
    pub cone_deg: Option<f64>,
    pub clock_deg: Option<f64>,
    pub frame: Option<String>,
}

/// A validated control.
#[derive(Debug, Clone, PartialEq)]
pub enum Control {
    /// Face-on to the Sun (cone angle 0).
    SunPointing,
    /// Fixed cone and clock angles in a named frame (000 eq 1).
    Fixed {
        cone_deg: f64,
        clock_deg: f64,
        frame: AttitudeFrame,
    },
}

/// What a law may need from the rest of the case when it is built.
#[derive(Debug, Clone)]
pub struct LawContext<'a> {
    pub constants: &'a Constants,
}

const ATTITUDES: &str = "sun_pointing | fixed";

impl ControlTable {
    /// Checks the table: known attitude, its keys present and in bounds, no key of another
    /// attitude.
    pub fn validate(&self) -> Result<Control, CaseError> {
        let name = self.attitude.as_deref().unwrap_or("sun_pointing");
        let only_fixed = |key: &str, given: bool| -> Result<(), CaseError> {
            if given {
                Err(CaseError::invalid(
                    format!("control.{key}"),
                    format!("is used only with attitude = \"fixed\" (attitude is {name:?})"),
                ))
            } else {
                Ok(())
            }
        };
        match name {
            "sun_pointing" => {
                only_fixed("cone_deg", self.cone_deg.is_some())?;
                only_fixed("clock_deg", self.clock_deg.is_some())?;
                only_fixed("frame", self.frame.is_some())?;
                Ok(Control::SunPointing)
            }
            "fixed" => {
                let cone_deg = self.cone_deg.ok_or_else(|| {
                    CaseError::invalid("control.cone_deg", "required with attitude = \"fixed\"")
                })?;
                if !(0.0..=90.0).contains(&cone_deg) {
                    return Err(CaseError::bounds(
                        "control.cone_deg",
                        cone_deg,
                        "in [0, 90]",
                    ));
                }
                let clock_deg = self.clock_deg.unwrap_or(0.0);
                if !(clock_deg.is_finite() && clock_deg.abs() <= 360.0) {
                    return Err(CaseError::bounds(
                        "control.clock_deg",
                        clock_deg,
                        "in [-360, 360]",
                    ));
                }
                let frame = match self.frame.as_deref().unwrap_or("sunlight") {
                    "sunlight" => AttitudeFrame::Sunlight,
                    "rtn" => AttitudeFrame::Rtn,
                    "velocity" => AttitudeFrame::Velocity,
                    other => {
                        return Err(CaseError::invalid(
                            "control.frame",
                            format!("unknown frame {other:?}: must be sunlight | rtn | velocity"),
                        ))
                    }
                };
                Ok(Control::Fixed {
                    cone_deg,
                    clock_deg,
                    frame,
                })
            }
            other => Err(CaseError::invalid(
                "control.attitude",
                format!("unknown attitude {other:?}: must be one of {ATTITUDES}"),
            )),
        }
    }
}

impl Control {
    /// The engine's attitude for this control.
    pub fn attitude(&self, _ctx: &LawContext<'_>) -> Result<Attitude, CaseError> {
        Ok(match *self {
            Control::SunPointing => Attitude::SunPointing,
            Control::Fixed {
                cone_deg,
                clock_deg,
                frame,
            } => Attitude::Fixed {
                cone_rad: cone_deg.to_radians(),
                clock_rad: clock_deg.to_radians(),
                frame,
            },
        })
    }

    /// The control's name as the case spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Control::SunPointing => "sun_pointing",
            Control::Fixed { .. } => "fixed",
        }
    }
}
