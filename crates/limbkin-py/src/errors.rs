//! The Python exception hierarchy and the one mapping from `limbkin_core::Error`.
//!
//! ```text
//! LimbkinError(Exception)
//! ├── UrdfError        the URDF cannot be read or holds no usable chain
//! ├── ModelError       the model is invalid (validation, strict mode)
//! ├── SingularError    a representation or matrix is singular here
//! ├── ConvergenceError an iterative solver did not converge
//! └── SimulationError  a simulation diverged (a state became non-finite)
//! ModelWarning(UserWarning)   doubtful but common model data
//! ```
//! Bad arguments raise the builtins users expect: `ValueError` (shape, NaN/inf, bad
//! option or parameter, e.g. a damping <= 0), `TypeError` (complex, object, string
//! arrays), `KeyError` (unknown frame or joint).

use limbkin_core::Error;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

create_exception!(
    limbkin,
    LimbkinError,
    PyException,
    "Base class of every limbkin error."
);
create_exception!(
    limbkin,
    UrdfError,
    LimbkinError,
    "The URDF cannot be read or holds no usable chain."
);
create_exception!(limbkin, ModelError, LimbkinError, "The model is invalid.");
create_exception!(
    limbkin,
    SingularError,
    LimbkinError,
    "A representation or matrix is singular here."
);
create_exception!(
    limbkin,
    ConvergenceError,
    LimbkinError,
    "An iterative solver did not converge."
);
create_exception!(
    limbkin,
    SimulationError,
    LimbkinError,
    "A simulation diverged: a state, acceleration or torque became non-finite."
);
create_exception!(
    limbkin,
    ModelWarning,
    PyUserWarning,
    "Doubtful but common model data (loaded anyway)."
);

/// The one mapping from the Rust error enum to Python exceptions.
pub fn to_py_err(e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::DimensionMismatch { .. }
        | Error::NonFinite { .. }
        | Error::InvalidArgument { .. } => PyValueError::new_err(msg),
        Error::UnknownFrame { .. } | Error::UnknownJoint { .. } | Error::InvalidFrameId(_) => {
            PyKeyError::new_err(msg)
        }
        Error::InvalidModel(_) => ModelError::new_err(msg),
        Error::Urdf { .. } => UrdfError::new_err(msg),
        Error::Singular(_) => SingularError::new_err(msg),
        Error::NotConverged { .. } => ConvergenceError::new_err(msg),
        _ => LimbkinError::new_err(msg),
    }
}

/// `Result<T, Error>` → `PyResult<T>`.
pub trait IntoPy<T> {
    /// Maps the error with [`to_py_err`].
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py_err)
    }
}

/// Registers the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LimbkinError", py.get_type::<LimbkinError>())?;
    m.add("UrdfError", py.get_type::<UrdfError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SingularError", py.get_type::<SingularError>())?;
    m.add("ConvergenceError", py.get_type::<ConvergenceError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("ModelWarning", py.get_type::<ModelWarning>())?;
    Ok(())
}
