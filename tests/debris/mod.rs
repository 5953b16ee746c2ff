//! Seed 003: the engine's mass state and SEP (eqs 18–20), the AⁿD law as an engine
//! attitude, the debris-removal round trip and its case tables.

mod escape;
mod law;
mod mission;
mod sep;
mod sweep;
