//! `limbkin._limbkin`: the compiled Python module. Thin wrappers over `limbkin-core`;
//! the Python package `limbkin` re-exports everything from here.

mod analysis;
mod batch;
mod builtin;
mod control;
mod convert;
mod declare;
mod dynamics;
mod errors;
mod human;
mod kinematics;
mod methods;
mod progress;
mod result_memory;
mod robot;
mod rotations;
mod rows;
mod scratch;
mod simulate;
mod spec;

use pyo3::prelude::*;

/// Kinematics and dynamics of serial limbs (compiled core of the `limbkin` package).
#[pymodule]
fn _limbkin(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<robot::Robot>()?;
    // not in __all__: the declarations of the batched methods, for the tests
    m.setattr(
        "BATCHED_METHODS",
        declare::table(m.py(), methods::BATCHED_METHODS)?,
    )?;
    let limits = pyo3::types::PyDict::new(m.py());
    for (name, value) in robot::urdf_limits_table(&Default::default()) {
        limits.set_item(name, value)?;
    }
    m.add("URDF_LIMITS", limits)?;
    m.add_function(wrap_pyfunction!(rotations::rotation_to_rpy, m)?)?;
    m.add_function(wrap_pyfunction!(rotations::rotation_to_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(rotations::rpy_to_rotation, m)?)?;
    m.add_function(wrap_pyfunction!(rotations::quaternion_to_rotation, m)?)?;
    // not in __all__: this thread's pool of result memory, for the tests
    m.setattr(
        "_result_memory",
        wrap_pyfunction!(result_memory::_result_memory, m)?,
    )?;
    builtin::register(m)?;
    human::register(m)?;
    errors::register(m)?;
    Ok(())
}
