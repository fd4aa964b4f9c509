//! Time integration of `M(q) q̈ + h(q, q̇) = τ + τ_passive(q, q̇)` (forward dynamics by ABA).

use super::aba::aba_unchecked;
use super::passive::passive_torques;
use crate::control::Controller;
use crate::error::{check_vector, Error, Result};
use crate::model::Model;
use crate::storage::{Storage, VectorBuf};
use crate::workspace::{AbaData, KinematicsData, Workspace};
use crate::Real;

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

pub use crate::control::joint_space::{ComputedTorque, PdController};

/// Integrates from `(q0, qd0)` for `steps` steps of `dt` with the torque from `controller`
/// (any [`Controller`], or a closure `(t, q, qd, tau_out) -> Result<()>`) plus the joints'
/// passive forces (damping, friction, springs), writing every sample into `out`.
/// Allocates nothing (the state and stages live in `ws.sim`).
#[allow(clippy::too_many_arguments)]
pub fn simulate<T: Real, S: Storage, C>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q0: &[T],
    qd0: &[T],
    dt: T,
    steps: usize,
    integrator: Integrator,
    controller: C,
    out: Trajectory<'_, T>,
) -> Result<()>
where
    C: Controller<T, S>,
{
    let plan = Schedule {
        dt,
        steps,
        last_step: T::zero(),
        record_every: 1,
    };
    simulate_scheduled(model, ws, q0, qd0, &plan, integrator, controller, out)
}

/// The steps of a simulation and the samples it keeps: `steps` steps of `dt`, then one
/// step of `last_step` when it is > 0 (a `t_end` that is not a whole number of steps);
/// samples at step 0, every `record_every`-th step, and the last.
#[derive(Clone, Copy, Debug)]
pub struct Schedule<T> {
    /// The step.
    pub dt: T,
    /// Whole steps of `dt`.
    pub steps: usize,
    /// A final, shorter step (0: none).
    pub last_step: T,
    /// Keep every `record_every`-th step's sample (≥ 1), and always the first and last.
    pub record_every: usize,
}

impl<T: Real> Schedule<T> {
    /// All steps, the last one included.
    pub fn total_steps(&self) -> usize {
        self.steps + usize::from(self.last_step > T::zero())
    }

    /// How many samples the schedule keeps (rows of the [`Trajectory`]).
    pub fn samples(&self) -> usize {
        let total = self.total_steps();
        let every = self.record_every.max(1);
        total / every + 1 + usize::from(total % every != 0)
    }
}

/// [`simulate`] on a [`Schedule`]: a short last step, samples decimated by
/// `record_every` (the trajectory holds [`Schedule::samples`] rows); the arithmetic of
/// every step is that of [`simulate`]. Allocates nothing.
#[allow(clippy::too_many_arguments)]
pub fn simulate_scheduled<T: Real, S: Storage, C>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q0: &[T],
    qd0: &[T],
    plan: &Schedule<T>,
    integrator: Integrator,
    mut controller: C,
    out: Trajectory<'_, T>,
) -> Result<()>
where
    C: Controller<T, S>,
{
    let n = model.dof();
    crate::error::check_workspace(model, ws)?;
    check_vector("q0", q0, n)?;
    check_vector("qd0", qd0, n)?;
    if !(plan.dt.is_finite() && plan.dt > T::zero()) {
        return Err(Error::NonFinite {
            argument: "dt",
            index: 0,
        });
    }
    if !(plan.last_step.is_finite() && plan.last_step >= T::zero()) || plan.record_every == 0 {
        return Err(Error::InvalidArgument {
            argument: "schedule",
            requirement: "last_step finite and >= 0, record_every >= 1",
        });
    }
    let samples = plan.samples();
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
    integrate(model, ws, q0, qd0, plan, integrator, &mut controller, out)
}

/// `q̈ = FD(q, q̇, τ(t) + τ_passive)` into `aba.qdd`, the controller torque into `tau`.
fn acceleration<T: Real, S: Storage, C: Controller<T, S>>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    aba: &mut AbaData<T, S>,
    passive: &mut [T],
    t: T,
    q: &[T],
    qd: &[T],
    tau: &mut [T],
    controller: &mut C,
) -> Result<()> {
    controller.control(model, t, q, qd, tau)?;
    if let Some(i) = tau.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            argument: "tau",
            index: i,
        });
    }
    passive_torques(model, q, qd, passive)?;
    aba_unchecked(model, kin, aba, q, qd, tau, &[], Some(passive))?;
    if let Some(i) = aba.qdd.as_slice().iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            argument: "qdd (the simulation diverged)",
            index: i,
        });
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn integrate<T: Real, S: Storage, C: Controller<T, S>>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q0: &[T],
    qd0: &[T],
    plan: &Schedule<T>,
    integrator: Integrator,
    controller: &mut C,
    out: Trajectory<'_, T>,
) -> Result<()> {
    let (steps, total, every) = (plan.steps, plan.total_steps(), plan.record_every);
    let mut row = 0;
    let n = model.dof();
    let (kin, aba, sim) = (&mut ws.kin, &mut ws.aba, &mut ws.sim);
    let q = sim.q.as_mut_slice();
    let qd = sim.qd.as_mut_slice();
    let q_stage = sim.q_stage.as_mut_slice();
    let qd_stage = sim.qd_stage.as_mut_slice();
    let acc_q = sim.sum_qd.as_mut_slice();
    let acc_qd = sim.sum_qdd.as_mut_slice();
    let tau = sim.tau.as_mut_slice();
    let passive = sim.passive.as_mut_slice();
    q.copy_from_slice(q0);
    qd.copy_from_slice(qd0);
    let (half, two, sixth): (T, T, T) = (
        nalgebra::convert(0.5),
        nalgebra::convert(2.0),
        nalgebra::convert(1.0 / 6.0),
    );
    let whole = |k: usize| plan.dt * nalgebra::convert::<f64, T>(k as f64);
    for k in 0..=total {
        // t_k = k dt, then the end of the short last step; the step from k is dt or it
        let t = if k <= steps {
            whole(k)
        } else {
            whole(steps) + plan.last_step
        };
        let dt = if k < steps { plan.dt } else { plan.last_step };
        // the sample: state, and the acceleration and torque there
        acceleration(model, kin, aba, passive, t, q, qd, tau, controller)?;
        if k % every == 0 || k == total {
            let r = row * n..(row + 1) * n;
            out.t[row] = t;
            out.q[r.clone()].copy_from_slice(q);
            out.qd[r.clone()].copy_from_slice(qd);
            out.qdd[r.clone()].copy_from_slice(aba.qdd.as_slice());
            out.tau[r].copy_from_slice(tau);
            row += 1;
        }
        if k == total {
            break;
        }
        match integrator {
            Integrator::SemiImplicitEuler => {
                for i in 0..n {
                    qd[i] += dt * aba.qdd[i];
                    q[i] += dt * qd[i];
                }
            }
            Integrator::Rk4 => {
                // stage 1 is the sample's acceleration
                for i in 0..n {
                    acc_q[i] = qd[i];
                    acc_qd[i] = aba.qdd[i];
                }
                for (stage, (frac, weight)) in [(half, two), (half, two), (T::one(), T::one())]
                    .into_iter()
                    .enumerate()
                {
                    // derivative of the previous stage: (qd_stage, qdd) or the sample's for stage 2
                    for i in 0..n {
                        let (dq, dqd) = if stage == 0 {
                            (qd[i], aba.qdd[i])
                        } else {
                            (qd_stage[i], aba.qdd[i])
                        };
                        q_stage[i] = q[i] + frac * dt * dq;
                        qd_stage[i] = qd[i] + frac * dt * dqd;
                    }
                    acceleration(
                        model,
                        kin,
                        aba,
                        passive,
                        t + frac * dt,
                        q_stage,
                        qd_stage,
                        tau,
                        controller,
                    )?;
                    for i in 0..n {
                        acc_q[i] += weight * qd_stage[i];
                        acc_qd[i] += weight * aba.qdd[i];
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
