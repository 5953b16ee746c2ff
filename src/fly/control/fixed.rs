//! `attitude = "sun_pointing"` (no keys) and `attitude = "fixed"`: cone and clock angles
//! held in a named frame (000 eq 1).
//!
//! ```toml
//! [control]
//! attitude = "fixed"
//! cone_deg = 35.26        # cone angle α from the frame's x axis, [0, 90]
//! clock_deg = 90.0        # clock angle δ, [-360, 360] (default 0)
//! frame = "sunlight"      # sunlight (default) | rtn | velocity
//! ```

use super::{Control, ControlTable};
use crate::error::CaseError;
use crate::force::attitude::AttitudeFrame;

/// Keys of `attitude = "sun_pointing"` besides `attitude`.
pub const SUN_POINTING_KEYS: &[&str] = &[];

/// Keys of `attitude = "fixed"` besides `attitude`.
pub const KEYS: &[&str] = &["cone_deg", "clock_deg", "frame"];

/// Validates the keys of `attitude = "fixed"`.
///
/// # Errors
/// [`CaseError`] naming `control.cone_deg` (missing or outside [0, 90]),
/// `control.clock_deg` or `control.frame`.
pub fn validate(t: &ControlTable) -> Result<Control, CaseError> {
    let cone_deg = t.cone_deg.ok_or_else(|| {
        CaseError::invalid("control.cone_deg", "required with attitude = \"fixed\"")
    })?;
    if !(0.0..=90.0).contains(&cone_deg) {
        return Err(CaseError::bounds(
            "control.cone_deg",
            cone_deg,
            "in [0, 90]",
        ));
    }
    let clock_deg = t.clock_deg.unwrap_or(0.0);
    if !(clock_deg.is_finite() && clock_deg.abs() <= 360.0) {
        return Err(CaseError::bounds(
            "control.clock_deg",
            clock_deg,
            "in [-360, 360]",
        ));
    }
    let frame = match t.frame.as_deref().unwrap_or("sunlight") {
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
