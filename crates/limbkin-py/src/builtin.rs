//! `_builtin(name, **params)` and `_builtin_names()`: the built-in models of the core
//! (`limbkin_core::robots`, the one source of their tables). `limbkin.robots` wraps them
//! in documented, typed functions; these two are private (not in `__all__`).

use crate::batch::WorkspacePool;
use crate::errors::{IntoPy, ModelError};
use crate::robot::Robot;
use limbkin_core::robots;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

/// Every built-in name, in catalogue order.
fn names() -> Vec<&'static str> {
    robots::CATALOGUE.iter().map(|e| e.name).collect()
}

/// A parameter value: an int or a float (not a bool), finite.
fn parameter(model: &str, key: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let kind = || {
        value
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default()
    };
    if value.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{model}: {key}: expected a real number, got bool"
        )));
    }
    let x: f64 = value.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{model}: {key}: expected a real number, got {}",
            kind()
        ))
    })?;
    if !x.is_finite() {
        return Err(PyValueError::new_err(format!(
            "{model}: {key}: expected a finite number, got {x}"
        )));
    }
    Ok(x)
}

/// _builtin(name, **params) -> Robot: a built-in model by name, its parameters (the
/// lecture's symbols, e.g. `l1`) by keyword, the others at their defaults. An unknown
/// name is a `ModelError` listing the built-in names; an unknown parameter a `TypeError`.
#[pyfunction(name = "_builtin")]
#[pyo3(signature = (name, **params))]
fn builtin(name: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<Robot> {
    let unknown = || {
        ModelError::new_err(format!(
            "no built-in model named '{name}' (built-in models: {})",
            names().join(", ")
        ))
    };
    let entry = robots::entry(name).ok_or_else(unknown)?;
    let mut values: Vec<f64> = entry.parameters.iter().map(|p| p.default).collect();
    for (k, v) in params.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        let Some(i) = entry.parameters.iter().position(|p| p.name == key) else {
            let known: Vec<&str> = entry.parameters.iter().map(|p| p.name).collect();
            return Err(PyTypeError::new_err(format!(
                "{name}: unexpected parameter '{key}' (parameters: {})",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )));
        };
        values[i] = parameter(name, &key, &v)?;
    }
    let model = robots::by_name::<f64, limbkin_core::DefaultStorage>(name, &values)
        .ok_or_else(unknown)?
        .py()?;
    // built-in models keep their diagnostics (robot.diagnostics) without warning: the
    // doubtful inertias are the sources' own, documented with each model
    Ok(Robot {
        model,
        pool: WorkspacePool,
    })
}

/// _builtin_names() -> list[str]: the names `_builtin` takes, in catalogue order.
#[pyfunction(name = "_builtin_names")]
fn builtin_names() -> Vec<&'static str> {
    names()
}

/// Adds `_builtin` and `_builtin_names` to the module, outside `__all__`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.setattr("_builtin", wrap_pyfunction!(builtin, m)?)?;
    m.setattr("_builtin_names", wrap_pyfunction!(builtin_names, m)?)?;
    Ok(())
}
