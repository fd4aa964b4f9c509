//! `limbkin._limbkin`: the compiled Python module. Thin wrappers over `limbkin-core`;
//! the Python package `limbkin` re-exports everything from here.

mod batch;
mod convert;
mod dynamics;
mod errors;
mod robot;
mod simulate;
mod spec;

use pyo3::prelude::*;

/// Kinematics and dynamics of serial limbs (compiled core of the `limbkin` package).
#[pymodule]
fn _limbkin(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<robot::Robot>()?;
    errors::register(m)?;
    Ok(())
}
