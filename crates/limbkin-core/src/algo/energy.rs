//! Kinetic and potential energy (lecture notes, "Kinetic Energy of a Rigid Body",
//! "Gravitational Potential Energy").

use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, check_vector, Error, Result};
use crate::model::Model;
use crate::spatial::motion::Motion;
use crate::storage::Storage;
use crate::workspace::Workspace;
use crate::Real;

/// Kinetic energy `T = Σ_i ½ v_iᵀ I_i v_i = ½ q̇ᵀ M(q) q̇` (Pinocchio's `computeKineticEnergy`).
/// Fills `ws.kin.v`.
#[doc(alias = "computeKineticEnergy")]
pub fn kinetic_energy<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
) -> Result<T> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    let kin = &mut ws.kin;
    forward_kinematics_unchecked(model, kin, q);
    let mut total = T::zero();
    kin.v[0] = Motion::zero();
    for (k, joint) in model.joints().iter().enumerate() {
        let v = kin.li_m_i[k + 1].act_inv_motion(&kin.v[k]) + joint.motion_subspace().scale(qd[k]);
        kin.v[k + 1] = v;
        total += joint.inertia.kinetic_energy(&v);
    }
    Ok(total)
}

/// Kinetic energy of each body as on the slides, `½ m v_cg² + ½ ω·I_cg ω`, into `out[k]`
/// for the body of joint `k + 1`; returns the total.
pub fn kinetic_energy_per_body<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    out: &mut [T],
) -> Result<T> {
    if out.len() != model.dof() {
        return Err(Error::DimensionMismatch {
            argument: "out",
            expected: model.dof(),
            got: out.len(),
        });
    }
    kinetic_energy(model, ws, q, qd)?;
    let half: T = nalgebra::convert(0.5);
    let mut total = T::zero();
    for (k, joint) in model.joints().iter().enumerate() {
        let (v, body) = (&ws.kin.v[k + 1], &joint.inertia);
        let v_cg = v.linear + v.angular.cross(&body.com);
        let e = half * body.mass * v_cg.norm_squared()
            + half * v.angular.dot(&(body.rotational * v.angular));
        out[k] = e;
        total += e;
    }
    Ok(total)
}

/// Potential energy under gravity `V = -Σ_i m_i g · c_i` (= Σ m g z for g = -g z)
/// (Pinocchio's `computePotentialEnergy`).
#[doc(alias = "computePotentialEnergy")]
pub fn potential_energy<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
) -> Result<T> {
    check_state(model, ws, q)?;
    forward_kinematics_unchecked(model, &mut ws.kin, q);
    let g = model.gravity();
    let mut v = T::zero();
    for (k, joint) in model.joints().iter().enumerate() {
        let c = ws.kin.o_m_i[k + 1].transform_point(&joint.inertia.com);
        v -= joint.inertia.mass * g.dot(&c);
    }
    Ok(v)
}
