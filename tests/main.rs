//! The one integration-test binary; each module checks one part against an independent
//! reference (analytic solutions, automatic differentiation, the seed papers).

mod ode;
