//! The one integration-test binary; each module checks one part against an independent
//! reference (analytic solutions, automatic differentiation, the seed papers).

mod analytic;
mod astro;
mod case;
mod cli;
mod costates;
mod debris;
mod direct;
mod dynamics;
mod engine;
mod fly;
mod mintime;
mod mission;
mod ode;
mod plots;
mod property;
mod sails;
mod solve;
mod steered;
mod steering;
mod sweep;
