//! Time integration of `M(q) q̈ + h(q, q̇) = τ + τ_passive(q, q̇)` (forward dynamics by ABA).

use super::aba::aba_unchecked;
use super::passive::passive_torques;
use crate::error::{check_vector, Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::DVector;

pub(crate) const SIMULATION_BUFFERS: usize = 9;

/// The integration scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta on `(q, q̇)`.
    Rk4,
    /// Symplectic (semi-implicit) Euler: `q̇ += h q̈(q, q̇)`, then `q += h q̇`.
    SemiImplicitEuler,
}

/// Where a simulation writes its samples; `steps + 1` samples, row-major `(steps + 1) × dof`
/// for `q`, `qd`, `qdd`, `tau` (the controller's torque, without the passive part).
pub struct Trajectory<'a, T> {
    /// Times `t_k = k dt`.
    pub t: &'a mut [T],
    /// Positions.
    pub q: &'a mut [T],
    /// Velocities.
    pub qd: &'a mut [T],
    /// Accelerations at each sample.
    pub qdd: &'a mut [T],
    /// Controller torques at each sample.
    pub tau: &'a mut [T],
}

/// A PD controller towards a fixed set point: `τ = Kp (q_ref − q) + Kd (q̇_ref − q̇)`.
#[derive(Clone, Debug)]
pub struct PdController<T: Real> {
    /// Proportional gains.
    pub kp: DVector<T>,
    /// Derivative gains.
    pub kd: DVector<T>,
    /// Set point.
    pub q_ref: DVector<T>,
    /// Velocity set point.
    pub qd_ref: DVector<T>,
}

impl<T: Real> PdController<T> {
    /// Writes the torque for state `(q, q̇)`.
    pub fn torque(&self, q: &[T], qd: &[T], tau: &mut [T]) {
        for k in 0..tau.len() {
            tau[k] = self.kp[k] * (self.q_ref[k] - q[k]) + self.kd[k] * (self.qd_ref[k] - qd[k]);
        }
    }
}

/// Computed-torque control: `τ = M(q) (q̈_ref + Kp e + Kd ė) + h(q, q̇)` with
/// `e = q_ref − q` (exact linearization: each joint error obeys `ë + Kd ė + Kp e = 0`).
/// Owns its workspace so that it can run inside [`simulate`].
#[derive(Clone, Debug)]
pub struct ComputedTorque<T: Real> {
    /// The PD part (gains and set point).
    pub pd: PdController<T>,
    /// Feed-forward acceleration.
    pub qdd_ref: DVector<T>,
    ws: Workspace<T>,
}

impl<T: Real> ComputedTorque<T> {
    /// A controller for `model` (allocates its workspace once).
    pub fn new(model: &Model<T>, pd: PdController<T>, qdd_ref: DVector<T>) -> Self {
        Self {
            pd,
            qdd_ref,
            ws: Workspace::new(model),
        }
    }

    /// Writes the torque for state `(q, q̇)`.
    pub fn torque(&mut self, model: &Model<T>, q: &[T], qd: &[T], tau: &mut [T]) -> Result<()> {
        let n = model.dof();
        for k in 0..n {
            self.ws.tmp2[k] = self.qdd_ref[k]
                + self.pd.kp[k] * (self.pd.q_ref[k] - q[k])
                + self.pd.kd[k] * (self.pd.qd_ref[k] - qd[k]);
        }
        let ws = &mut self.ws;
        let qdd_cmd = core::mem::replace(&mut ws.tmp2, DVector::zeros(0));
        let result = super::rnea::rnea(model, ws, q, qd, qdd_cmd.as_slice(), &[]).map(|t| {
            tau.copy_from_slice(t.as_slice());
        });
        ws.tmp2 = qdd_cmd;
        result
    }
}

/// Integrates from `(q0, qd0)` for `steps` steps of `dt` with the torque from
/// `controller(t, q, qd, tau_out)` plus the joints' passive forces (damping, friction,
/// springs), writing every sample into `out`. Allocates nothing.
pub fn simulate<T: Real, C>(
    model: &Model<T>,
    ws: &mut Workspace<T>,
    q0: &[T],
    qd0: &[T],
    dt: T,
    steps: usize,
    integrator: Integrator,
    mut controller: C,
    out: Trajectory<'_, T>,
) -> Result<()>
where
    C: FnMut(T, &[T], &[T], &mut [T]) -> Result<()>,
{
    let n = model.dof();
    crate::error::check_workspace(model, ws)?;
    check_vector("q0", q0, n)?;
    check_vector("qd0", qd0, n)?;
    if !(dt.is_finite() && dt > T::zero()) {
        return Err(Error::NonFinite {
            argument: "dt",
            index: 0,
        });
    }
    let samples = steps + 1;
    for (name, len, want) in [
        ("t", out.t.len(), samples),
        ("q", out.q.len(), samples * n),
        ("qd", out.qd.len(), samples * n),
        ("qdd", out.qdd.len(), samples * n),
        ("tau", out.tau.len(), samples * n),
    ] {
        if len != want {
            return Err(Error::DimensionMismatch {
                argument: name,
                expected: want,
                got: len,
            });
        }
    }
    let mut b = core::mem::take(&mut ws.sim);
    let result = integrate(
        model,
        ws,
        &mut b,
        q0,
        qd0,
        dt,
        steps,
        integrator,
        &mut controller,
        out,
    );
    ws.sim = b;
    result
}

/// `q̈ = FD(q, q̇, τ(t) + τ_passive)` into `qdd`, the controller torque into `tau`.
fn acceleration<T: Real, C>(
    model: &Model<T>,
    ws: &mut Workspace<T>,
    passive: &mut DVector<T>,
    t: T,
    q: &[T],
    qd: &[T],
    tau: &mut [T],
    controller: &mut C,
) -> Result<()>
where
    C: FnMut(T, &[T], &[T], &mut [T]) -> Result<()>,
{
    controller(t, q, qd, tau)?;
    if let Some(i) = tau.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            argument: "tau",
            index: i,
        });
    }
    passive_torques(model, q, qd, passive.as_mut_slice())?;
    aba_unchecked(model, ws, q, qd, tau, &[], Some(passive))?;
    if let Some(i) = ws.qdd.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            argument: "qdd (the simulation diverged)",
            index: i,
        });
    }
    Ok(())
}

fn integrate<T: Real, C>(
    model: &Model<T>,
    ws: &mut Workspace<T>,
    b: &mut [DVector<T>],
    q0: &[T],
    qd0: &[T],
    dt: T,
    steps: usize,
    integrator: Integrator,
    controller: &mut C,
    out: Trajectory<'_, T>,
) -> Result<()>
where
    C: FnMut(T, &[T], &[T], &mut [T]) -> Result<()>,
{
    let n = model.dof();
    let [q, qd, q_stage, qd_stage, acc_q, acc_qd, tau, passive, _] = b else {
        unreachable!("the workspace holds SIMULATION_BUFFERS buffers")
    };
    q.copy_from_slice(q0);
    qd.copy_from_slice(qd0);
    let (half, two, sixth): (T, T, T) = (
        nalgebra::convert(0.5),
        nalgebra::convert(2.0),
        nalgebra::convert(1.0 / 6.0),
    );
    for k in 0..=steps {
        let t = dt * nalgebra::convert::<f64, T>(k as f64);
        // the sample: state, and the acceleration and torque there
        acceleration(
            model,
            ws,
            passive,
            t,
            q.as_slice(),
            qd.as_slice(),
            tau.as_mut_slice(),
            controller,
        )?;
        out.t[k] = t;
        out.q[k * n..(k + 1) * n].copy_from_slice(q.as_slice());
        out.qd[k * n..(k + 1) * n].copy_from_slice(qd.as_slice());
        out.qdd[k * n..(k + 1) * n].copy_from_slice(ws.qdd.as_slice());
        out.tau[k * n..(k + 1) * n].copy_from_slice(tau.as_slice());
        if k == steps {
            break;
        }
        match integrator {
            Integrator::SemiImplicitEuler => {
                for i in 0..n {
                    qd[i] += dt * ws.qdd[i];
                    q[i] += dt * qd[i];
                }
            }
            Integrator::Rk4 => {
                // stage 1 is the sample's acceleration
                for i in 0..n {
                    acc_q[i] = qd[i];
                    acc_qd[i] = ws.qdd[i];
                }
                for (stage, (frac, weight)) in [(half, two), (half, two), (T::one(), T::one())]
                    .into_iter()
                    .enumerate()
                {
                    // derivative of the previous stage: (qd_stage, qdd) or the sample's for stage 2
                    for i in 0..n {
                        let (dq, dqd) = if stage == 0 {
                            (qd[i], ws.qdd[i])
                        } else {
                            (qd_stage[i], ws.qdd[i])
                        };
                        q_stage[i] = q[i] + frac * dt * dq;
                        qd_stage[i] = qd[i] + frac * dt * dqd;
                    }
                    acceleration(
                        model,
                        ws,
                        passive,
                        t + frac * dt,
                        q_stage.as_slice(),
                        qd_stage.as_slice(),
                        tau.as_mut_slice(),
                        controller,
                    )?;
                    for i in 0..n {
                        acc_q[i] += weight * qd_stage[i];
                        acc_qd[i] += weight * ws.qdd[i];
                    }
                }
                for i in 0..n {
                    q[i] += sixth * dt * acc_q[i];
                    qd[i] += sixth * dt * acc_qd[i];
                }
            }
        }
    }
    Ok(())
}
