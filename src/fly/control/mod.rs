//! `[control]`: how the sail is pointed, from the case table to an
//! [`Attitude`](crate::force::attitude::Attitude).
//!
//! This folder is the extension point for steering laws, one file per law family:
//! [`fixed`] (`sun_pointing`, `fixed`), [`locally_optimal`] (000's locally optimal laws
//! with drag). A new law
//! 1. adds its keys to [`ControlTable`] and lists them in its own `KEYS` constant,
//! 2. adds a variant to [`Control`] and its name to [`ATTITUDES`],
//! 3. adds one arm in [`ControlTable::validate`] (its file's `validate`, after
//!    [`ControlTable::refuse_foreign_keys`] with its `KEYS`), one in [`Control::attitude`]
//!    (which may return [`Attitude::Law`] with any
//!    [`AttitudeLaw`](crate::force::attitude::AttitudeLaw)) and one in [`Control::name`] /
//!    [`Control::describe`].
//!
//! Nothing else of the case parser changes. A key of another law is refused naming the
//! key and the law it belongs to.
//!
//! ```toml
//! [control]
//! attitude = "fixed"      # sun_pointing (default) | fixed | locally_optimal
//! cone_deg = 35.26        # fixed only: cone angle α from the frame's x axis, [0, 90]
//! clock_deg = 90.0        # fixed only: clock angle δ, 000 eq (1)
//! frame = "sunlight"      # fixed only: sunlight | rtn | velocity
//! ```
//!
//! ```toml
//! [control]
//! attitude = "locally_optimal"
//! primer = "a"            # a | e | i | rp, "-a" etc. to decrease
//! drag_regime = "auto"    # auto (000 eq 27's ratio R) | srp | aero | full
//! optimum = "exact"       # full-dynamics normal: exact | point
//! ```
//! (all keys in [`locally_optimal`]).

pub mod fixed;
pub mod locally_optimal;

use serde::Deserialize;

use super::case::{CaseFrame, DragSpec, SailModel};
use super::presets::Constants;
use crate::error::CaseError;
use crate::force::attitude::{Attitude, AttitudeFrame};
use crate::force::drag::Drag;

pub use locally_optimal::{LocallyOptimal, LocallyOptimalLaw, Target};

/// The `[control]` table as written (every law's keys; each law refuses the others').
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlTable {
    pub attitude: Option<String>,
    // fixed
    pub cone_deg: Option<f64>,
    pub clock_deg: Option<f64>,
    pub frame: Option<String>,
    // locally_optimal
    pub primer: Option<String>,
    pub drag_regime: Option<String>,
    pub optimum: Option<String>,
    pub r_min: Option<f64>,
    pub r_max: Option<f64>,
    pub point_angle_step_deg: Option<f64>,
    pub point_ratio_step: Option<f64>,
    pub target_a_km: Option<f64>,
    pub target_e: Option<f64>,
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
    /// 000's locally optimal law on one primer, with its drag-aware regime choice.
    LocallyOptimal(LocallyOptimal),
}

/// What a law may need from the rest of the case when it is built.
#[derive(Debug, Clone)]
pub struct LawContext<'a> {
    pub constants: &'a Constants,
    /// The sail of the case (a law that steers an ideal flat sail needs its `a_c`).
    pub sail: &'a SailModel,
    /// `(AU/r⊙)^k` exponent of the sail's SRP (0 or 2).
    pub distance_exponent: i32,
    /// The drag term as the engine flies it (density, plate, area-to-mass, co-rotation),
    /// `None` when drag is off.
    pub drag: Option<&'a Drag>,
    /// The case's drag section (for reports).
    pub drag_spec: Option<&'a DragSpec>,
    /// The frame of the case's elements (the `i` primer's pole is its z axis).
    pub frame: CaseFrame,
}

/// The attitudes `[control] attitude` accepts.
pub const ATTITUDES: &str = "sun_pointing | fixed | locally_optimal";

impl ControlTable {
    /// Every key with whether it is given, in the table's order (for the foreign-key check).
    fn given(&self) -> [(&'static str, bool); 13] {
        [
            ("attitude", self.attitude.is_some()),
            ("cone_deg", self.cone_deg.is_some()),
            ("clock_deg", self.clock_deg.is_some()),
            ("frame", self.frame.is_some()),
            ("primer", self.primer.is_some()),
            ("drag_regime", self.drag_regime.is_some()),
            ("optimum", self.optimum.is_some()),
            ("r_min", self.r_min.is_some()),
            ("r_max", self.r_max.is_some()),
            ("point_angle_step_deg", self.point_angle_step_deg.is_some()),
            ("point_ratio_step", self.point_ratio_step.is_some()),
            ("target_a_km", self.target_a_km.is_some()),
            ("target_e", self.target_e.is_some()),
        ]
    }

    /// Refuses any given key that is not `attitude` and not in `allowed`, naming the key
    /// and the attitude in force.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming `control.<key>`.
    pub fn refuse_foreign_keys(&self, attitude: &str, allowed: &[&str]) -> Result<(), CaseError> {
        for (key, given) in self.given() {
            if given && key != "attitude" && !allowed.contains(&key) {
                let owner = owner_of(key);
                return Err(CaseError::invalid(
                    format!("control.{key}"),
                    format!("is used only with attitude = \"{owner}\" (attitude is {attitude:?})"),
                ));
            }
        }
        Ok(())
    }

    /// Checks the table: known attitude, its keys present and in bounds, no key of another
    /// attitude.
    pub fn validate(&self) -> Result<Control, CaseError> {
        let name = self.attitude.as_deref().unwrap_or("sun_pointing");
        match name {
            "sun_pointing" => {
                self.refuse_foreign_keys(name, fixed::SUN_POINTING_KEYS)?;
                Ok(Control::SunPointing)
            }
            "fixed" => {
                self.refuse_foreign_keys(name, fixed::KEYS)?;
                fixed::validate(self)
            }
            "locally_optimal" => {
                self.refuse_foreign_keys(name, locally_optimal::KEYS)?;
                Ok(Control::LocallyOptimal(locally_optimal::validate(self)?))
            }
            other => Err(CaseError::invalid(
                "control.attitude",
                format!("unknown attitude {other:?}: must be one of {ATTITUDES}"),
            )),
        }
    }
}

/// The attitude whose key `key` is.
fn owner_of(key: &str) -> &'static str {
    if fixed::KEYS.contains(&key) {
        "fixed"
    } else {
        "locally_optimal"
    }
}

impl Control {
    /// The engine's attitude for this control.
    ///
    /// # Errors
    /// [`CaseError`] when the law cannot be built for this case (a law that needs an ideal
    /// flat sail on a case without one, a POINT table that cannot be built).
    pub fn attitude(&self, ctx: &LawContext<'_>) -> Result<Attitude, CaseError> {
        Ok(match self {
            Control::SunPointing => Attitude::SunPointing,
            Control::Fixed {
                cone_deg,
                clock_deg,
                frame,
            } => Attitude::Fixed {
                cone_rad: cone_deg.to_radians(),
                clock_rad: clock_deg.to_radians(),
                frame: *frame,
            },
            Control::LocallyOptimal(l) => {
                Attitude::Law(std::sync::Arc::new(LocallyOptimalLaw::new(l, ctx)?))
            }
        })
    }

    /// The control's name as the case spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Control::SunPointing => "sun_pointing",
            Control::Fixed { .. } => "fixed",
            Control::LocallyOptimal(_) => "locally_optimal",
        }
    }

    /// The name with the choices that define the law (for reports; `sun_pointing` and
    /// `fixed` report their bare names, as before the laws existed).
    pub fn describe(&self) -> String {
        match self {
            Control::LocallyOptimal(l) => l.describe(),
            other => other.name().into(),
        }
    }

    /// The target of the control, if it has one (the run stops when it is reached).
    pub fn target(&self) -> Option<Target> {
        match self {
            Control::LocallyOptimal(l) => l.target,
            _ => None,
        }
    }
}
