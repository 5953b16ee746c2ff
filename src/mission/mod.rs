//! The flagship in the real sky: a guided smart dust flown for a year in the Earth-orbit
//! engine.
//!
//! Seed 002 solves one revolution of an idealised model. Here a Sun-pointing smart dust
//! flies the full model of [`crate::engine`] — 3D, in EME2000, the orbit in the ecliptic
//! (so Earth's equator and J2 are tilted by 23.44° to it), the real Sun (Meeus) with the
//! thrust scaled by `(AU/r⊙)²`, the conical shadow (thrust off in the umbra, partial in
//! the penumbra), Sun and Moon as third bodies — each term switchable
//! ([`Perturbations`]). At every perigee the guidance re-solves seed 002's `min_on_time`
//! switching law from the osculating state it has ([`resolve`]: the `exact` ν-form, the
//! real Sun's direction, rate and distance at that epoch, terminal conditions that
//! restore `a0`, `e0` and put the perigee on the Sun line at the next perigee), then flies
//! that law, as a clock schedule of ECS switches, one revolution in the full model
//! ([`guidance`]). `open_loop` flies the first revolution's schedule again and again
//! instead, for contrast.
//!
//! Angles are those of seed 002: the apse-line error is the ecliptic longitude of the
//! perigee minus the Sun's (the design has the perigee on the dayside, towards the Sun, and
//! the apogee in the geomagnetic tail, towards the anti-Sun direction).
//!
//! - [`case`]: the mission case file (TOML) and its validation;
//! - [`sky`]: Sun longitude, rate and distance; the osculating ecliptic orbit;
//! - [`resolve`]: the perigee re-solve as a [`crate::shoot::ShootingProblem`];
//! - [`guidance`]: the loop, its per-revolution rows, checkpoints and the year's summary.

pub mod case;
mod flight;
pub mod guidance;
pub mod overrides;
pub mod resolve;
pub mod sky;

pub use case::{MissionCase, Perturbations, Sky};
pub use flight::Schedule;
pub use guidance::{run, Checkpoint, FailurePolicy, MissionReport, MissionSettings, RevolutionRow};
pub use overrides::Overrides;
pub use resolve::{resolve, Law, ResolveOptions, Resolved, Revolution};
