//! The `[control]` names of a case, parsed into typed choices.
//!
//! `attitude = sun_pointing | fixed | locally_optimal | drag_aware | blended | piecewise`,
//! `primer = a | e | i | rp` with an optional `-` to decrease the element,
//! `drag_regime = auto | srp | aero | full`, `optimum = exact | point`.
//! An unknown name is a [`CaseError::Invalid`] naming the `control.*` field and listing the
//! accepted names.

use std::fmt;
use std::str::FromStr;

use crate::error::CaseError;

/// The attitude law of `[control] attitude`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attitude {
    /// Normal along Sun → spacecraft (002's smart dust, or a feathered-free sail).
    SunPointing,
    /// A fixed normal given in the case.
    Fixed,
    /// McInnes' cone angle on one primer (000 §3.1).
    LocallyOptimal,
    /// 000 §3: SRP-based, aerodynamic or full-dynamics by the ratio `R`.
    DragAware,
    /// 003's AⁿD blended primer (eqs 32–35) fed to McInnes' law.
    Blended,
    /// 003's piecewise alternation between the `a` and `e` primers.
    Piecewise,
}

impl Attitude {
    const NAMES: &'static str =
        "sun_pointing, fixed, locally_optimal, drag_aware, blended, piecewise";
    pub fn name(self) -> &'static str {
        match self {
            Attitude::SunPointing => "sun_pointing",
            Attitude::Fixed => "fixed",
            Attitude::LocallyOptimal => "locally_optimal",
            Attitude::DragAware => "drag_aware",
            Attitude::Blended => "blended",
            Attitude::Piecewise => "piecewise",
        }
    }
}

impl FromStr for Attitude {
    type Err = CaseError;
    fn from_str(s: &str) -> Result<Self, CaseError> {
        Ok(match s {
            "sun_pointing" => Attitude::SunPointing,
            "fixed" => Attitude::Fixed,
            "locally_optimal" => Attitude::LocallyOptimal,
            "drag_aware" => Attitude::DragAware,
            "blended" => Attitude::Blended,
            "piecewise" => Attitude::Piecewise,
            _ => return Err(unknown("control.attitude", s, Attitude::NAMES)),
        })
    }
}

/// The orbital element a primer serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    SemiMajorAxis,
    Eccentricity,
    Inclination,
    PerigeeRadius,
}

impl Element {
    pub fn name(self) -> &'static str {
        match self {
            Element::SemiMajorAxis => "a",
            Element::Eccentricity => "e",
            Element::Inclination => "i",
            Element::PerigeeRadius => "rp",
        }
    }
}

/// `[control] primer`: an element and whether to raise (`"a"`) or lower it (`"-a"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PrimerChoice {
    pub element: Element,
    /// `true` for a leading `-`: the primer is negated to decrease the element.
    pub decrease: bool,
}

impl FromStr for PrimerChoice {
    type Err = CaseError;
    fn from_str(s: &str) -> Result<Self, CaseError> {
        let (decrease, body) = match s.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, s),
        };
        let element = match body {
            "a" => Element::SemiMajorAxis,
            "e" => Element::Eccentricity,
            "i" => Element::Inclination,
            "rp" => Element::PerigeeRadius,
            _ => {
                return Err(unknown(
                    "control.primer",
                    s,
                    "a, e, i, rp, each optionally prefixed by '-'",
                ))
            }
        };
        Ok(PrimerChoice { element, decrease })
    }
}

impl fmt::Display for PrimerChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = if self.decrease { "-" } else { "" };
        write!(f, "{sign}{}", self.element.name())
    }
}

/// `[control] drag_regime`: which optimisation 000 §3 applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DragRegime {
    /// By the ratio `R` (eq 27) against `R_min`, `R_max`; aerodynamic in eclipse.
    Auto,
    /// Always the SRP-based law (§3.1).
    Srp,
    /// Always the aerodynamic law (§3.2).
    Aero,
    /// Always the full dynamics (§3.3).
    Full,
}

impl FromStr for DragRegime {
    type Err = CaseError;
    fn from_str(s: &str) -> Result<Self, CaseError> {
        Ok(match s {
            "auto" => DragRegime::Auto,
            "srp" => DragRegime::Srp,
            "aero" => DragRegime::Aero,
            "full" => DragRegime::Full,
            _ => return Err(unknown("control.drag_regime", s, "auto, srp, aero, full")),
        })
    }
}

/// `[control] optimum`: how the full-dynamics normal is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FullMethod {
    /// [`super::full_optimum`] at every call.
    Exact,
    /// [`super::point`]'s pre-computed table.
    Point,
}

impl FromStr for FullMethod {
    type Err = CaseError;
    fn from_str(s: &str) -> Result<Self, CaseError> {
        Ok(match s {
            "exact" => FullMethod::Exact,
            "point" => FullMethod::Point,
            _ => return Err(unknown("control.optimum", s, "exact, point")),
        })
    }
}

fn unknown(field: &str, got: &str, expected: &str) -> CaseError {
    CaseError::invalid(
        field,
        format!("unknown name \"{got}\": expected one of {expected}"),
    )
}

/// A tolerance or threshold that must be finite and `> 0` (`≥ 0` with `allow_zero`).
///
/// # Errors
/// [`CaseError::OutOfBounds`] naming `field`.
pub fn check_tolerance(field: &str, value: f64, allow_zero: bool) -> Result<f64, CaseError> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(value)
    } else {
        let bound = if allow_zero {
            ">= 0 and finite"
        } else {
            "> 0 and finite"
        };
        Err(CaseError::bounds(field, value, bound))
    }
}
