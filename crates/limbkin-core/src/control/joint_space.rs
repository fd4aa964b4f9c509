//! Joint-space controllers: PD and computed torque (Spong et al. 2006, §8.3 and §8.4).

use super::Controller;
use crate::error::{check_vector, Result};
use crate::model::Model;
use crate::storage::{DefaultStorage, Storage, VectorBuf};
use crate::workspace::Workspace;
use crate::Real;

/// A PD controller towards a fixed set point: `τ = Kp (q_ref − q) + Kd (q̇_ref − q̇)`.
#[derive(Clone, Debug)]
pub struct PdController<T: Real, S: Storage = DefaultStorage> {
    /// Proportional gains.
    pub kp: S::Vector<T>,
    /// Derivative gains.
    pub kd: S::Vector<T>,
    /// Set point.
    pub q_ref: S::Vector<T>,
    /// Velocity set point.
    pub qd_ref: S::Vector<T>,
}

impl<T: Real, S: Storage> PdController<T, S> {
    /// Writes the torque for state `(q, q̇)`.
    pub fn torque(&self, q: &[T], qd: &[T], tau: &mut [T]) {
        for k in 0..tau.len() {
            tau[k] = self.kp[k] * (self.q_ref[k] - q[k]) + self.kd[k] * (self.qd_ref[k] - qd[k]);
        }
    }
}

impl<T: Real, S: Storage> Controller<T, S> for PdController<T, S> {
    fn control(
        &mut self,
        model: &Model<T, S>,
        _t: T,
        q: &[T],
        qd: &[T],
        tau: &mut [T],
    ) -> Result<()> {
        check_vector("q", q, model.dof())?;
        check_vector("qd", qd, model.dof())?;
        self.torque(q, qd, tau);
        Ok(())
    }
}

/// Computed-torque control: `τ = M(q) (q̈_ref + Kp e + Kd ė) + h(q, q̇)` with
/// `e = q_ref − q` (exact linearization: each joint error obeys `ë + Kd ė + Kp e = 0`).
/// Owns its workspace and its commanded acceleration, so that it can run inside
/// [`simulate`](crate::algo::simulate::simulate) without allocating.
#[derive(Clone, Debug)]
pub struct ComputedTorque<T: Real, S: Storage = DefaultStorage> {
    /// The PD part (gains and set point).
    pub pd: PdController<T, S>,
    /// Feed-forward acceleration.
    pub qdd_ref: S::Vector<T>,
    /// `q̈_cmd = q̈_ref + Kp e + Kd ė`, the acceleration RNEA is asked for.
    qdd_cmd: S::Vector<T>,
    ws: Workspace<T, S>,
}

impl<T: Real, S: Storage> ComputedTorque<T, S> {
    /// A controller for `model` (on the heap, allocates its workspace once).
    pub fn new(model: &Model<T, S>, pd: PdController<T, S>, qdd_ref: S::Vector<T>) -> Self {
        let qdd_cmd = qdd_ref.clone();
        Self {
            pd,
            qdd_ref,
            qdd_cmd,
            ws: Workspace::new(model),
        }
    }

    /// Writes the torque for state `(q, q̇)`.
    pub fn torque(&mut self, model: &Model<T, S>, q: &[T], qd: &[T], tau: &mut [T]) -> Result<()> {
        let n = model.dof();
        check_vector("q", q, n)?;
        check_vector("qd", qd, n)?;
        let cmd = self.qdd_cmd.as_mut_slice();
        for k in 0..n {
            cmd[k] = self.qdd_ref[k]
                + self.pd.kp[k] * (self.pd.q_ref[k] - q[k])
                + self.pd.kd[k] * (self.pd.qd_ref[k] - qd[k]);
        }
        let t = crate::algo::rnea::rnea(model, &mut self.ws, q, qd, self.qdd_cmd.as_slice(), &[])?;
        tau.copy_from_slice(t.as_slice());
        Ok(())
    }
}

impl<T: Real, S: Storage> Controller<T, S> for ComputedTorque<T, S> {
    fn control(
        &mut self,
        model: &Model<T, S>,
        _t: T,
        q: &[T],
        qd: &[T],
        tau: &mut [T],
    ) -> Result<()> {
        self.torque(model, q, qd, tau)
    }
}
