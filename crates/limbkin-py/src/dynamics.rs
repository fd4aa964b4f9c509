//! Dynamics of `limbkin.Robot` that are not batched methods (a second `#[pymethods]`
//! block): the joints' passive properties and the total mass; and the pieces the batched
//! dynamics methods of `methods.rs` call (`minv`'s `method`, the reaction wrenches).

use crate::declare::ParseOption;
use crate::robot::Robot;
use limbkin_core::algo::cholesky::UNROLLED_DOF;
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::algo::rnea::joint_reaction_wrenches;
use limbkin_core::{Force, Model, Reference, Workspace};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `minv`'s `method`: "aba" (the ABA-based algorithm, no factorization), "cholesky" (CRBA,
/// then `M = L D Lᵀ` inverted in place) or "auto" (the default: "cholesky" up to
/// [`UNROLLED_DOF`] joints, where it is the faster, "aba" beyond).
#[derive(Clone, Copy)]
pub(crate) enum MinvMethod {
    Aba,
    Cholesky,
}

impl ParseOption<&str> for MinvMethod {
    fn parse(robot: &Robot, value: &str) -> PyResult<Self> {
        match value {
            "aba" => Ok(Self::Aba),
            "cholesky" => Ok(Self::Cholesky),
            "auto" if robot.model.dof() <= UNROLLED_DOF => Ok(Self::Cholesky),
            "auto" => Ok(Self::Aba),
            other => Err(PyValueError::new_err(format!(
                "method: expected \"auto\", \"aba\" or \"cholesky\", got {other:?}"
            ))),
        }
    }
}

/// The wrench `[f; n]` each joint transmits from its parent body to its child body, in
/// `reference`, after RNEA at (q, qd, qdd, f_ext): `out` row k (of shape (dof, 6)) is joint k+1's.
pub(crate) fn reaction_wrenches(
    m: &Model<f64>,
    ws: &mut Workspace<f64>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    f_ext: &[ExternalWrench<f64>],
    reference: Reference,
    out: &mut [f64],
) -> limbkin_core::Result<()> {
    let n = m.dof();
    // the model's dof is small (≤ a few dozen): a stack buffer, no allocation
    let mut buf = [Force::zero(); 64];
    let chunk = &mut buf[..n.min(64)];
    if n > 64 {
        return Err(limbkin_core::Error::InvalidModel(
            limbkin_core::ModelError::new(
                limbkin_core::Subject::Chain,
                limbkin_core::Problem::Other("joint_reaction_wrenches supports up to 64 joints"),
            ),
        ));
    }
    joint_reaction_wrenches(m, ws, q, qd, qdd, f_ext, reference, chunk)?;
    for (k, f) in chunk.iter().enumerate() {
        out[6 * k..6 * k + 6].copy_from_slice(f.to_vector().as_slice());
    }
    Ok(())
}

#[pymethods]
impl Robot {
    /// Viscous damping per joint, shape (dof,).
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.damping))
    }

    /// Coulomb friction per joint, shape (dof,).
    #[getter]
    fn friction<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.friction))
    }

    /// Armature (rotor inertia) per joint, shape (dof,).
    #[getter]
    fn armature<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.armature))
    }

    /// Total mass carried by the movable joints (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// set_joint_dynamics(joint, damping=None, friction=None, armature=None, stiffness=None, rest_position=None)
    ///
    /// Sets the passive properties of one joint (by name).
    #[pyo3(signature = (joint, damping=None, friction=None, armature=None, stiffness=None, rest_position=None))]
    fn set_joint_dynamics(
        &mut self,
        joint: &str,
        damping: Option<f64>,
        friction: Option<f64>,
        armature: Option<f64>,
        stiffness: Option<f64>,
        rest_position: Option<f64>,
    ) -> PyResult<()> {
        let k = self
            .model
            .joint_index(joint)
            .map_err(|e| pyo3::exceptions::PyKeyError::new_err(e.to_string()))?;
        let mut props = self.model.joint_dynamics(k);
        for (slot, v) in [
            (&mut props.damping, damping),
            (&mut props.friction, friction),
            (&mut props.armature, armature),
            (&mut props.stiffness, stiffness),
            (&mut props.rest_position, rest_position),
        ] {
            if let Some(v) = v {
                *slot = v;
            }
        }
        // a value the model rejects is a bad argument here: ValueError, as from ChainBuilder
        self.model
            .set_joint_dynamics(k, props)
            .map_err(|e| match e {
                limbkin_core::Error::InvalidModel(m) => {
                    pyo3::exceptions::PyValueError::new_err(m.to_string())
                }
                other => crate::errors::to_py_err(other),
            })
    }
}
