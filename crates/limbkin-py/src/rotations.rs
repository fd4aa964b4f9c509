//! Orientation extraction: rotation matrices (or 4×4 poses) ⇄ roll-pitch-yaw and quaternions.

use crate::convert::{as_float_array, batched_shape};
use limbkin_core::spatial::rotation::{
    matrix_to_quaternion, matrix_to_rpy, quaternion_to_matrix, rpy_to_matrix,
};
use nalgebra::Matrix3;
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Reads (3, 3), (4, 4), (B, 3, 3) or (B, 4, 4); returns the batch and the rotations.
fn rotations(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Option<usize>, Vec<Matrix3<f64>>)> {
    let a = as_float_array(obj, name)?;
    let shape = a.shape().to_vec();
    let (batch, k) = match shape.as_slice() {
        [k, k2] if k == k2 && (*k == 3 || *k == 4) => (None, *k),
        [b, k, k2] if k == k2 && (*k == 3 || *k == 4) => (Some(*b), *k),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape (3, 3), (4, 4), (B, 3, 3) or (B, 4, 4), got {shape:?}"
            )))
        }
    };
    let ro = a
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
    let data = ro.as_slice()?;
    if data.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}: NaN or inf in the matrix"
        )));
    }
    let mats = data
        .chunks(k * k)
        .map(|m| Matrix3::from_fn(|r, c| m[r * k + c]))
        .collect();
    Ok((batch, mats))
}

fn vectors_of<const N: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<(Option<usize>, Vec<[f64; N]>)> {
    let input = crate::convert::vectors(obj, name, N)?;
    let rows = input
        .data()
        .chunks(N)
        .map(|c| <[f64; N]>::try_from(c).expect("chunks of N"))
        .collect();
    Ok((input.batch, rows))
}

fn array<'py>(
    py: Python<'py>,
    shape: Vec<usize>,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    numpy::PyArray1::from_vec(py, data).reshape(shape)
}

/// rotation_to_rpy(R) -> (3,) or (B, 3): roll, pitch, yaw with R = Rz(yaw)·Ry(pitch)·Rx(roll)
/// (URDF's convention), pitch in [-pi/2, pi/2]. `R`: (3, 3) or a 4×4 pose, or a batch of them.
#[pyfunction]
pub fn rotation_to_rpy<'py>(
    py: Python<'py>,
    r: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (batch, mats) = rotations(r, "R")?;
    let data = mats.iter().flat_map(|m| {
        let (a, b, c) = matrix_to_rpy(m);
        [a, b, c]
    });
    array(py, batched_shape(batch, &[3]), data.collect())
}

/// rotation_to_quaternion(R) -> (4,) or (B, 4): unit quaternion (w, x, y, z), w >= 0.
#[pyfunction]
pub fn rotation_to_quaternion<'py>(
    py: Python<'py>,
    r: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (batch, mats) = rotations(r, "R")?;
    array(
        py,
        batched_shape(batch, &[4]),
        mats.iter().flat_map(matrix_to_quaternion).collect(),
    )
}

/// rpy_to_rotation(rpy) -> (3, 3) or (B, 3, 3): R = Rz(yaw)·Ry(pitch)·Rx(roll).
#[pyfunction]
pub fn rpy_to_rotation<'py>(
    py: Python<'py>,
    rpy: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (batch, rows) = vectors_of::<3>(rpy, "rpy")?;
    let data = rows
        .iter()
        .flat_map(|[r, p, y]| rpy_to_matrix(*r, *p, *y).transpose().as_slice().to_vec());
    array(py, batched_shape(batch, &[3, 3]), data.collect())
}

/// quaternion_to_rotation(q) -> (3, 3) or (B, 3, 3) from (w, x, y, z) (normalized here).
#[pyfunction]
pub fn quaternion_to_rotation<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (batch, rows) = vectors_of::<4>(q, "q")?;
    if rows.iter().any(|v| v.iter().all(|x| *x == 0.0)) {
        return Err(PyValueError::new_err(
            "q: the zero quaternion is not a rotation",
        ));
    }
    let data = rows
        .iter()
        .flat_map(|v| quaternion_to_matrix(*v).transpose().as_slice().to_vec());
    array(py, batched_shape(batch, &[3, 3]), data.collect())
}
