//! The optimal-control problem: Hamiltonian `H = λ·f` (seed 002, eqs 16–17), costate
//! equations (eq 18) and switching function (eq 19).
//!
//! [`generated`] is written by `tools/derive_costates.py` (sympy) and checked against
//! num-dual automatic differentiation and central differences in `tests/costates/`.

pub mod generated;
pub mod pmp;
pub mod problem;
pub mod steered_generated;

pub use problem::ProblemKind;
