//! The `[mission]` and `[sep]` tables of a 3D case (003's debris-removal round trip),
//! validated into a [`DebrisMission`]. Unknown keys are refused; every error names the
//! field and the bound.
//!
//! ```toml
//! [mission]
//! kind = "debris_removal"          # debris_removal | earth_escape (003 App. A.2, no other keys)
//! legs = "both"                    # both (outward then inward) | outward
//! sail_area_m2 = 15000.0           # A: the sail's a_c on each leg is 2 P A / m
//! sailcraft_mass_kg = 500.0        # m_sail, unloaded, propellant included (003 eq 20)
//! debris_mass_kg = 500.0           # m_d, carried on the outward leg
//! debris_cr = 1.0                  # C_r of eq 1 (default 1)
//! # delta_rp_km = 243.0            # default: eq 1 with Badhwar's area (eq 2)
//! weight_multiplier_outward = 0.75 # M_W,o on W_a (003's tuned value, the default)
//! weight_multiplier_inward = 0.0   # M_W,i on W_a (default 0)
//! # target_a_km = 42167.0          # inward target (default: the initial a)
//! target_e = 0.0                   # inward target e (default 0)
//! tolerance_a_km = 1.0             # arrival |a − a_t| (003 §V; default 1)
//! tolerance_e = 5e-4               # arrival |e − e_t| (default 5e-4)
//! control_hold_s = 100.0           # the law's output is held this long (default 100)
//! law = "and"                      # and (AⁿD blend, default) | piecewise (003 §IV.C)
//! outward = "rp"                   # the outward terms (003 prints no outward targets): rp
//!                                  # (the r_p law alone, default for and) | a_only (a raised
//!                                  # until the r_p event, default for piecewise) | a_up_e_down
//!                                  # (a to r_p0 + Δr_p one-sided, e down to target_e)
//! deficit = "towards_target"       # eq 35's reading: towards_target (default) | signed
//! inner_a_km = 0.1                 # piecewise tolerances (003 §V.B.1's, the defaults)
//! outer_a_km = 1.0
//! inner_e = 1e-5
//! outer_e = 1e-4
//! [sep]
//! thrust_mn = 0.5                  # T (003: 0.5–2.5 mN)
//! isp_s = 4000.0                   # required with thrust_mn > 0
//! propellant_kg = 10.0             # part of sailcraft_mass_kg; the thrust stops when used
//! direction = "primer"             # primer (003's derivation, default) | sail_normal
//! ```
//!
//! With `[mission]`, `[sail]` gives the model (`ideal_flat`) and `distance_scaling` but no
//! `a_c_mm_s2` or `area_to_mass_m2_kg`: those follow from the area and the masses.

use serde::Deserialize;

use super::requirements::delta_rp_badhwar_km;
use crate::error::CaseError;
use crate::fly::case::SailTable;
use crate::steering::blending::{DeficitReading, PiecewiseTolerances};
use crate::steering::sep::{Sep, SepDirection};

/// `[mission]` as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionTable {
    pub kind: Option<String>,
    pub legs: Option<String>,
    pub sail_area_m2: Option<f64>,
    pub sailcraft_mass_kg: Option<f64>,
    pub debris_mass_kg: Option<f64>,
    pub debris_cr: Option<f64>,
    pub delta_rp_km: Option<f64>,
    pub weight_multiplier_outward: Option<f64>,
    pub weight_multiplier_inward: Option<f64>,
    pub target_a_km: Option<f64>,
    pub target_e: Option<f64>,
    pub tolerance_a_km: Option<f64>,
    pub tolerance_e: Option<f64>,
    pub control_hold_s: Option<f64>,
    pub law: Option<String>,
    pub outward: Option<String>,
    pub deficit: Option<String>,
    pub inner_a_km: Option<f64>,
    pub outer_a_km: Option<f64>,
    pub inner_e: Option<f64>,
    pub outer_e: Option<f64>,
}

/// `[sep]` as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SepTable {
    pub thrust_mn: Option<f64>,
    pub isp_s: Option<f64>,
    pub propellant_kg: Option<f64>,
    pub direction: Option<String>,
}

/// Which legs are flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legs {
    Both,
    Outward,
}

/// The engine and its propellant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SepSpec {
    pub sep: Sep,
    pub thrust_mn: f64,
    pub propellant_kg: f64,
}

/// What a `[mission]` table asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Mission {
    /// 003's round trip.
    DebrisRemoval(DebrisMission),
    /// 003 Appendix A.2's Macdonald (2005) Earth escape: the case's sail flown with
    /// [`super::escape::EscapeBlend`] until `C3 ≥ 0`.
    EarthEscape,
}

/// The steering law of a round trip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MissionLaw {
    /// The AⁿD blend (003 §IV.B).
    And,
    /// The piecewise a/e alternation (003 §IV.C) with its tolerances.
    Piecewise(PiecewiseTolerances),
}

/// The outward leg's blended terms: 003 prints the inward targets (Table 1) but not the
/// outward ones, and says (§V.B.1) that the `r_p` law alone gives the same outward leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutwardTerms {
    /// `a` raised (one-sided, to `r_p0 + Δr_p`, `M_W,o`) and `e` lowered to the target `e`
    /// (multiplier 1): the reading of the previous sessions.
    AUpEDown,
    /// `a` alone (no `e` term, no `a` target): raised until the `r_p` event. Piecewise:
    /// the `a` phase never ends on this leg.
    AOnly,
    /// The locally optimal `r_p` law alone (003 §V.B.1's "Anal. comp.": identical to the
    /// AⁿD outward leg of Fig. 10). The default for the blend.
    #[default]
    Rp,
}

impl OutwardTerms {
    pub fn name(self) -> &'static str {
        match self {
            OutwardTerms::AUpEDown => "a_up_e_down",
            OutwardTerms::AOnly => "a_only",
            OutwardTerms::Rp => "rp",
        }
    }
}

/// A validated 003 round trip.
#[derive(Debug, Clone, PartialEq)]
pub struct DebrisMission {
    pub legs: Legs,
    pub sail_area_m2: f64,
    pub sailcraft_mass_kg: f64,
    pub debris_mass_kg: f64,
    pub debris_cr: f64,
    pub delta_rp_km: f64,
    /// `given` or `eq1_badhwar`.
    pub delta_rp_source: &'static str,
    pub multiplier_outward: f64,
    pub multiplier_inward: f64,
    /// Inward-leg targets and the arrival box.
    pub target_a_km: f64,
    pub target_e: f64,
    pub tolerance_a_km: f64,
    pub tolerance_e: f64,
    /// Zero-order hold of the law's output, s ([`crate::engine::system::EngineSystem::control_hold_s`]).
    pub control_hold_s: f64,
    pub law: MissionLaw,
    pub outward: OutwardTerms,
    pub deficit: DeficitReading,
    pub sep: Option<SepSpec>,
}

impl DebrisMission {
    /// Mass at the start of the outward leg (kg).
    pub fn outward_mass_kg(&self) -> f64 {
        self.sailcraft_mass_kg + self.debris_mass_kg
    }
}

/// Default control hold, s. 003 flies RK4 at 50 s with the law evaluated at every stage;
/// the held law is what a flight computer would fly. The eccentricity law near `e = 0`
/// turns faster than any step can follow, so the hold matters at the percent level: the
/// tuning case's round trip is 104.3 d at 300 s, 113.1 d at 100 s, 114.0 d at 60 s
/// (README, "Seed 003").
pub const DEFAULT_HOLD_S: f64 = 100.0;

fn positive(field: &str, v: Option<f64>) -> Result<f64, CaseError> {
    let x = v.ok_or_else(|| CaseError::invalid(field, "required in [mission]"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(CaseError::bounds(field, x, "> 0 and finite"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(CaseError::bounds(field, v, ">= 0 and finite"))
    }
}

/// The `[sail]` table a mission flies: its `a_c` follows from the outward mass.
///
/// # Errors
/// `sail.*` when the table already gives an acceleration or an area-to-mass ratio.
pub fn sail_table(
    sail: &SailTable,
    mission: Option<&MissionTable>,
) -> Result<SailTable, CaseError> {
    let Some(m) = mission.filter(|m| m.kind.as_deref() != Some("earth_escape")) else {
        return Ok(sail.clone());
    };
    for (field, given) in [
        ("sail.a_c_mm_s2", sail.a_c_mm_s2.is_some()),
        ("sail.area_to_mass_m2_kg", sail.area_to_mass_m2_kg.is_some()),
    ] {
        if given {
            return Err(CaseError::invalid(
                field,
                "not used with [mission]: the sail follows from mission.sail_area_m2 and the masses",
            ));
        }
    }
    let area = positive("mission.sail_area_m2", m.sail_area_m2)?;
    let ms = positive("mission.sailcraft_mass_kg", m.sailcraft_mass_kg)?;
    let md = non_negative("mission.debris_mass_kg", m.debris_mass_kg.unwrap_or(0.0))?;
    Ok(SailTable {
        model: Some(sail.model.clone().unwrap_or_else(|| "ideal_flat".into())),
        area_to_mass_m2_kg: Some(area / (ms + md)),
        ..sail.clone()
    })
}

/// Validates `[mission]` and `[sep]`; `a0_km` is the initial semi-major axis (the default
/// inward target).
///
/// # Errors
/// [`CaseError`] naming the `mission.*` or `sep.*` field and its bound; `sep.isp_s` when a
/// thrust is given without it; `sep` without `[mission]`.
pub fn validate(
    mission: Option<&MissionTable>,
    sep: Option<&SepTable>,
    sail_model: &str,
    a0_km: f64,
) -> Result<Option<Mission>, CaseError> {
    let Some(m) = mission else {
        if sep.is_some() {
            return Err(CaseError::invalid(
                "sep",
                "SEP is flown only in a [mission] (which gives the spacecraft mass)",
            ));
        }
        return Ok(None);
    };
    match m.kind.as_deref() {
        Some("debris_removal") => {}
        Some("earth_escape") => return validate_escape(m, sep, sail_model).map(Some),
        Some(other) => {
            return Err(CaseError::invalid(
                "mission.kind",
                format!("unknown kind {other:?}: must be debris_removal | earth_escape"),
            ))
        }
        None => {
            return Err(CaseError::invalid(
                "mission.kind",
                "required: debris_removal | earth_escape",
            ))
        }
    }
    if sail_model != "ideal_flat" {
        return Err(CaseError::invalid(
            "sail.model",
            format!("a debris-removal mission flies an ideal flat sail (model is {sail_model:?})"),
        ));
    }
    let legs = match m.legs.as_deref().unwrap_or("both") {
        "both" => Legs::Both,
        "outward" => Legs::Outward,
        other => {
            return Err(CaseError::invalid(
                "mission.legs",
                format!("unknown legs {other:?}: must be both | outward"),
            ))
        }
    };
    let sail_area_m2 = positive("mission.sail_area_m2", m.sail_area_m2)?;
    let sailcraft_mass_kg = positive("mission.sailcraft_mass_kg", m.sailcraft_mass_kg)?;
    let debris_mass_kg = positive("mission.debris_mass_kg", m.debris_mass_kg)?;
    let debris_cr = non_negative("mission.debris_cr", m.debris_cr.unwrap_or(1.0))?;
    let (delta_rp_km, delta_rp_source) = match m.delta_rp_km {
        Some(d) => (positive("mission.delta_rp_km", Some(d))?, "given"),
        None => (
            delta_rp_badhwar_km(debris_cr, debris_mass_kg)?,
            "eq1_badhwar",
        ),
    };
    let multiplier_outward = non_negative(
        "mission.weight_multiplier_outward",
        m.weight_multiplier_outward.unwrap_or(0.75),
    )?;
    let multiplier_inward = non_negative(
        "mission.weight_multiplier_inward",
        m.weight_multiplier_inward.unwrap_or(0.0),
    )?;
    let target_a_km = positive("mission.target_a_km", Some(m.target_a_km.unwrap_or(a0_km)))?;
    let target_e = m.target_e.unwrap_or(0.0);
    if !(0.0..1.0).contains(&target_e) {
        return Err(CaseError::bounds("mission.target_e", target_e, "in [0, 1)"));
    }
    let tolerance_a_km = positive(
        "mission.tolerance_a_km",
        Some(m.tolerance_a_km.unwrap_or(1.0)),
    )?;
    let tolerance_e = positive("mission.tolerance_e", Some(m.tolerance_e.unwrap_or(5e-4)))?;
    let control_hold_s = positive(
        "mission.control_hold_s",
        Some(m.control_hold_s.unwrap_or(DEFAULT_HOLD_S)),
    )?;
    if control_hold_s > 86_400.0 {
        return Err(CaseError::bounds(
            "mission.control_hold_s",
            control_hold_s,
            "<= 86400 (a day)",
        ));
    }
    let law = validate_law(m)?;
    // Default: the r_p law for the blend (003 §V.B.1: the AⁿD outward leg is the r_p
    // law's), the open a phase for piecewise (its a/e alternation needs an a target,
    // which 003 does not print; open, the a phase runs until the r_p event).
    let default_outward = if law == MissionLaw::And {
        "rp"
    } else {
        "a_only"
    };
    let outward = match m.outward.as_deref().unwrap_or(default_outward) {
        "a_up_e_down" => OutwardTerms::AUpEDown,
        "a_only" => OutwardTerms::AOnly,
        "rp" => OutwardTerms::Rp,
        other => {
            return Err(CaseError::invalid(
                "mission.outward",
                format!("unknown outward terms {other:?}: must be a_up_e_down | a_only | rp"),
            ))
        }
    };
    let deficit = match m.deficit.as_deref().unwrap_or("towards_target") {
        "towards_target" => DeficitReading::TowardsTarget,
        "signed" => DeficitReading::Signed,
        other => {
            return Err(CaseError::invalid(
                "mission.deficit",
                format!("unknown deficit reading {other:?}: must be towards_target | signed"),
            ))
        }
    };
    if law != MissionLaw::And && outward == OutwardTerms::Rp {
        return Err(CaseError::invalid(
            "mission.outward",
            "rp: only with mission.law = \"and\" (piecewise steers a and e: a_only | a_up_e_down)",
        ));
    }
    let sep = match sep {
        None => None,
        Some(s) => {
            let direction = match s.direction.as_deref().unwrap_or("primer") {
                "primer" => SepDirection::Primer,
                "sail_normal" => SepDirection::SailNormal,
                other => {
                    return Err(CaseError::invalid(
                        "sep.direction",
                        format!("unknown direction {other:?}: must be primer | sail_normal"),
                    ))
                }
            };
            let thrust_mn = s
                .thrust_mn
                .ok_or_else(|| CaseError::invalid("sep.thrust_mn", "required in [sep]"))?;
            let engine = Sep::new(thrust_mn, s.isp_s, direction)?;
            let propellant_kg = match s.propellant_kg {
                Some(p) => p,
                None if thrust_mn > 0.0 => {
                    return Err(CaseError::invalid(
                        "sep.propellant_kg",
                        format!(
                        "required with thrust_mn = {thrust_mn} (the thrust stops when it is used)"
                    ),
                    ))
                }
                None => 0.0,
            };
            if !(propellant_kg.is_finite()
                && propellant_kg >= 0.0
                && propellant_kg < sailcraft_mass_kg)
            {
                return Err(CaseError::bounds(
                    "sep.propellant_kg",
                    propellant_kg,
                    format!("in [0, {sailcraft_mass_kg}) (mission.sailcraft_mass_kg)"),
                ));
            }
            Some(SepSpec {
                sep: engine,
                thrust_mn,
                propellant_kg,
            })
        }
    };
    Ok(Some(Mission::DebrisRemoval(DebrisMission {
        legs,
        sail_area_m2,
        sailcraft_mass_kg,
        debris_mass_kg,
        debris_cr,
        delta_rp_km,
        delta_rp_source,
        multiplier_outward,
        multiplier_inward,
        target_a_km,
        target_e,
        tolerance_a_km,
        tolerance_e,
        control_hold_s,
        law,
        outward,
        deficit,
        sep,
    })))
}

/// `kind = "earth_escape"`: the sail comes from `[sail]`; no other `[mission]` key and no
/// `[sep]` applies.
fn validate_escape(
    m: &MissionTable,
    sep: Option<&SepTable>,
    sail_model: &str,
) -> Result<Mission, CaseError> {
    if sail_model != "ideal_flat" {
        return Err(CaseError::invalid(
            "sail.model",
            format!("the Earth-escape check flies an ideal flat sail (model is {sail_model:?})"),
        ));
    }
    if sep.is_some() {
        return Err(CaseError::invalid(
            "sep",
            "not used with mission.kind = \"earth_escape\"",
        ));
    }
    let given = [
        ("mission.legs", m.legs.is_some()),
        ("mission.sail_area_m2", m.sail_area_m2.is_some()),
        ("mission.sailcraft_mass_kg", m.sailcraft_mass_kg.is_some()),
        ("mission.debris_mass_kg", m.debris_mass_kg.is_some()),
        ("mission.debris_cr", m.debris_cr.is_some()),
        ("mission.delta_rp_km", m.delta_rp_km.is_some()),
        (
            "mission.weight_multiplier_outward",
            m.weight_multiplier_outward.is_some(),
        ),
        (
            "mission.weight_multiplier_inward",
            m.weight_multiplier_inward.is_some(),
        ),
        ("mission.target_a_km", m.target_a_km.is_some()),
        ("mission.target_e", m.target_e.is_some()),
        ("mission.tolerance_a_km", m.tolerance_a_km.is_some()),
        ("mission.tolerance_e", m.tolerance_e.is_some()),
        ("mission.control_hold_s", m.control_hold_s.is_some()),
        ("mission.law", m.law.is_some()),
        ("mission.outward", m.outward.is_some()),
        ("mission.deficit", m.deficit.is_some()),
        ("mission.inner_a_km", m.inner_a_km.is_some()),
        ("mission.outer_a_km", m.outer_a_km.is_some()),
        ("mission.inner_e", m.inner_e.is_some()),
        ("mission.outer_e", m.outer_e.is_some()),
    ];
    if let Some((field, _)) = given.iter().find(|(_, g)| *g) {
        return Err(CaseError::invalid(
            *field,
            "not used with mission.kind = \"earth_escape\" (the sail is [sail]'s)",
        ));
    }
    Ok(Mission::EarthEscape)
}

/// `mission.law` and, for `piecewise`, its tolerances (each `> 0`, outer ≥ inner).
fn validate_law(m: &MissionTable) -> Result<MissionLaw, CaseError> {
    let tol_keys = [
        ("mission.inner_a_km", m.inner_a_km),
        ("mission.outer_a_km", m.outer_a_km),
        ("mission.inner_e", m.inner_e),
        ("mission.outer_e", m.outer_e),
    ];
    match m.law.as_deref().unwrap_or("and") {
        "and" => {
            if let Some((field, _)) = tol_keys.iter().find(|(_, v)| v.is_some()) {
                return Err(CaseError::invalid(
                    *field,
                    "a piecewise tolerance: only with mission.law = \"piecewise\"",
                ));
            }
            Ok(MissionLaw::And)
        }
        "piecewise" => {
            let d = PiecewiseTolerances::SEED003;
            let t = PiecewiseTolerances {
                inner_a_km: positive(
                    "mission.inner_a_km",
                    Some(m.inner_a_km.unwrap_or(d.inner_a_km)),
                )?,
                outer_a_km: positive(
                    "mission.outer_a_km",
                    Some(m.outer_a_km.unwrap_or(d.outer_a_km)),
                )?,
                inner_e: positive("mission.inner_e", Some(m.inner_e.unwrap_or(d.inner_e)))?,
                outer_e: positive("mission.outer_e", Some(m.outer_e.unwrap_or(d.outer_e)))?,
            };
            for (field, outer, inner) in [
                ("mission.outer_a_km", t.outer_a_km, t.inner_a_km),
                ("mission.outer_e", t.outer_e, t.inner_e),
            ] {
                if outer < inner {
                    return Err(CaseError::bounds(
                        field,
                        outer,
                        format!(">= {inner} (the inner tolerance)"),
                    ));
                }
            }
            Ok(MissionLaw::Piecewise(t))
        }
        other => Err(CaseError::invalid(
            "mission.law",
            format!("unknown law {other:?}: must be and | piecewise"),
        )),
    }
}
