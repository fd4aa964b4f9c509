//! `Robot.fk_jacobian`: the pose and the Jacobian of a frame from one kinematics pass
//! (the Jacobian needs the frame's pose anyway), for batches that want both; a batch runs
//! four states at a time (`limbkin_core::algo::kinematics_batch`).

use crate::batch::run2;
use crate::convert::{batched_shape, uninit_output, vectors};
use crate::declare::{Array, ParseOption};
use crate::robot::Robot;
use limbkin_core::algo::kinematics_batch::frame_poses_and_jacobians;
use limbkin_core::FrameId;
use numpy::PyArrayMethods;
use pyo3::prelude::*;

#[pymethods]
impl Robot {
    /// fk_jacobian(q, frame=None, reference="local_world_aligned") -> ((4, 4), (6, dof)) or ((B, 4, 4), (B, 6, dof))
    ///
    /// `(fk(q, frame), jacobian(q, frame, reference))` from one forward-kinematics pass:
    /// bit for bit the two separate calls, at about the cost of `jacobian` alone.
    #[pyo3(signature = (q, frame=None, reference="local_world_aligned"))]
    fn fk_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
        reference: &str,
    ) -> PyResult<(Array<'py>, Array<'py>)> {
        let frame = FrameId::parse(self, frame)?;
        let reference = crate::robot::reference(reference)?;
        let dof = self.model.dof();
        let q = vectors(q, "q", dof)?;
        let poses = uninit_output(py, &batched_shape(q.batch, &[4, 4]));
        let jacobians = uninit_output(py, &batched_shape(q.batch, &[6, dof]));
        {
            let mut p = poses.try_readwrite()?;
            let mut j = jacobians.try_readwrite()?;
            let qs = q.data();
            run2(
                py,
                &self.model,
                &self.pool,
                q.rows(),
                (p.as_slice_mut()?, 16),
                (j.as_slice_mut()?, 6 * dof),
                |model, ws, first, poses, jacs| {
                    let q = &qs[first * dof..(first + poses.len() / 16) * dof];
                    frame_poses_and_jacobians(model, ws, q, frame, reference, poses, jacs)
                },
            )?;
        }
        Ok((poses, jacobians))
    }
}
