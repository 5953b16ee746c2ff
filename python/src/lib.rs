//! `smartdust._smartdust`: the Python extension module behind the `smartdust` package.
//!
//! A thin binding of the `smartdust` crate (the single source of truth): every number is
//! computed by the crate's library functions, exactly as the command line computes it.
//! Heavy work runs with the GIL released ([`interrupt::detached`]).

mod case;
mod commands;
mod convert;
mod ephem;
mod errors;
mod fly;
mod interrupt;
mod mission;
mod solve;

use pyo3::prelude::*;

#[pymodule]
fn _smartdust(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<case::PyCase>()?;
    m.add_class::<solve::PySolution>()?;
    m.add_class::<solve::PySteeredSolution>()?;
    m.add_class::<commands::PyFlight>()?;
    m.add_class::<commands::PyAnalytic>()?;
    m.add_class::<commands::PyDesign>()?;
    m.add_class::<commands::PyRegion>()?;
    m.add_class::<fly::PyFlyCase>()?;
    m.add_class::<fly::PyFlyResult>()?;
    m.add_class::<mission::PyMissionCase>()?;
    m.add_class::<mission::PyMissionResult>()?;
    m.add_class::<ephem::PyEphemeris>()?;
    m.add_function(wrap_pyfunction!(case::load_case, m)?)?;
    m.add_function(wrap_pyfunction!(fly::py_fly, m)?)?;
    m.add_function(wrap_pyfunction!(mission::py_mission, m)?)?;
    m.add_function(wrap_pyfunction!(ephem::py_ephem, m)?)?;
    m.add_function(wrap_pyfunction!(commands::py_propagate, m)?)?;
    m.add_function(wrap_pyfunction!(commands::py_analytic, m)?)?;
    m.add_function(wrap_pyfunction!(commands::py_design, m)?)?;
    m.add_function(wrap_pyfunction!(commands::py_region, m)?)?;
    Ok(())
}
