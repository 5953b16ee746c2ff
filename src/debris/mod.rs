//! Seed 003 (de Veld 2022): GEO debris removal with a solar sail, optionally with SEP —
//! the mission logic on top of the engine and the steering laws.
//!
//! * [`requirements`]: the perigee rise Δr_p of eq 1 with Badhwar's mass–area relation
//!   (eq 2);
//! * [`law`]: the AⁿD blended law (eqs 29–35, [`crate::steering::blending`]) as an engine
//!   attitude, with the SEP thrust along the blended primer (§IV.D);
//! * [`case`]: the `[mission]` and `[sep]` tables of a case;
//! * [`mission`]: the round trip — outward leg to `r_p0 + Δr_p`, debris release, inward
//!   leg back into 003's arrival box (`|a − a_t| < 1 km`, `|e − e_t| < 5e-4`);
//! * [`piecewise`]: 003 §IV.C's piecewise a/e alternation, the round trip's other law;
//! * [`escape`]: Appendix A.2's Macdonald (2005) Earth-escape blend, flown by
//!   `kind = "earth_escape"`;
//! * [`sweep`]: the start-date (seasonal) and `a_c` (escape) sweeps on
//!   [`crate::sweep`];
//! * [`report`]: the legs in `smartdust fly`'s JSON.
//!
//! The SEP's mass flow (eqs 18–20) is the engine's optional mass state
//! ([`crate::engine::system::MassModel`]).

pub mod case;
pub mod escape;
pub mod law;
pub mod mission;
pub mod piecewise;
pub mod report;
pub mod requirements;
pub mod sweep;

pub use case::{DebrisMission, Mission};
pub use mission::{fly_mission, MissionFlown};
