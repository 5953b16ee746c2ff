//! Which optimal-control problem is solved. A property of the problem, not of the case
//! file that names it ([`crate::case`] parses `[problem] kind` into it).

/// The optimal-control problem a case asks for (seed 002, Sections 2.2–2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// Eqs (13)–(20): the smallest `a_pmin` that achieves the precession.
    MinAPmin,
    /// Eq (22): the largest `a_pmin` (H minimised).
    MaxAPmin,
    /// Eqs (24)–(26): `a_pmin` fixed, least ECS on-time.
    MinOnTime,
    /// Sails: the least characteristic acceleration `a_c` that achieves the precession.
    MinAC,
}

impl ProblemKind {
    pub fn name(self) -> &'static str {
        match self {
            ProblemKind::MinAPmin => "min_a_pmin",
            ProblemKind::MaxAPmin => "max_a_pmin",
            ProblemKind::MinOnTime => "min_on_time",
            ProblemKind::MinAC => "min_a_c",
        }
    }
}
