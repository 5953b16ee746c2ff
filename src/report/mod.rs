//! What each command prints with `--json`, as `Serialize` types built from library
//! results. The CLI prints [`to_json`] of these; a binding (Python) calls the same
//! builders and gets the same dictionary.
//!
//! Keys are printed sorted (a `serde_json::Value` object), as the CLI always has.

pub mod analytic;
pub mod design;
pub mod ephem;
pub mod failure;
pub mod fly;
pub mod mintime;
pub mod propagate;
pub mod region;
pub mod solve;

pub use failure::ErrorReport;

/// A report as a JSON value with its keys sorted: the exact object the CLI prints.
///
/// # Errors
/// `serde_json`'s error if a report cannot be represented (a map with non-string keys,
/// which no report has).
pub fn to_json<T: serde::Serialize>(report: &T) -> Result<serde_json::Value, serde_json::Error> {
    serde_json::to_value(report)
}

/// Switch angles of a law as `[start, end)` on-arcs in degrees.
pub fn arcs_deg(law: &crate::propagate::SwitchingLaw) -> Vec<[f64; 2]> {
    law.on_arcs()
        .iter()
        .map(|(a, b)| [a.to_degrees(), b.to_degrees()])
        .collect()
}

/// The terminal residuals of eq (14) as printed: `a/a0 − 1`, `e − e0`, `ω − Ω⊕ t_f` (deg).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TerminalResidual {
    pub a_over_a0_minus_1: f64,
    pub e_minus_e0: f64,
    pub omega_minus_omega_sun_t_deg: f64,
}

impl From<[f64; 3]> for TerminalResidual {
    fn from(r: [f64; 3]) -> Self {
        Self {
            a_over_a0_minus_1: r[0],
            e_minus_e0: r[1],
            omega_minus_omega_sun_t_deg: r[2],
        }
    }
}
