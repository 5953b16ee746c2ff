//! Minimum-time GEO sail transfers with eclipses, solved indirectly (seed 001, Kelly &
//! Bevilacqua; issue 11).
//!
//! Layers, each tested on its own (`tests/mintime/`):
//! - [`meoe`]: MEOE geometry and rates in the true longitude, generic over num-dual;
//! - [`generated`]: the sympy-derived MEOE part of the Hamiltonian's partials
//!   (`tools/derive_geo_costates.py`);
//! - [`sky`]: the Sun and Moon tabulated with an analytic time derivative;
//! - [`forces`]: 001's force model (degree-2 gravity, Sun, Moon, ideal sail, conical
//!   shadow), generic over num-dual;
//! - [`ocp`]: the sail law maximising `H`, the state–costate right-hand side and the
//!   costate jumps at the shadow boundaries;
//! - [`refly`]: the independent Cartesian re-flight of an extremal's control history.

pub mod arc;
pub mod average;
pub mod averaged_am;
pub mod averaged_cold;
pub mod averaged_solve;
pub mod averaged_walk;
pub mod case;
pub mod checkpoint;
pub mod cold;
pub mod deorbit;
pub mod depth_arc;
pub mod descent;
pub mod entry_end;
pub mod flight;
pub mod forces;
#[rustfmt::skip]
#[allow(clippy::all)]
pub mod generated;
pub mod longitude_walk;
pub mod meoe;
pub mod ocp;
pub mod parameter_walk;
pub mod phasing;
pub mod phasing_cold;
pub mod refly;
pub mod route;
pub mod sky;
pub mod stepper;
pub mod summary;

pub use forces::{seed001, GeoModel, Terms};
pub use ocp::{Eval, GeoOcp, Jump, Steering};
pub use sky::Sky;
