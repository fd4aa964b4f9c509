//! Recursive Newton–Euler inverse dynamics, τ = ID(q, q̇, q̈, f_ext).
//!
//! Featherstone 2008, Table 5.1 (spatial_v2 `ID.m`), in body frames:
//! ```text
//! a_0 = -g
//! for i = 1..n:   X_i = li_m_i(q_i)
//!                 v_i = X_i⁻¹ v_{i-1} + S_i q̇_i
//!                 a_i = X_i⁻¹ a_{i-1} + S_i q̈_i + v_i × S_i q̇_i
//!                 f_i = I_i a_i + v_i ×* I_i v_i - f_ext_i
//! for i = n..1:   τ_i = S_iᵀ f_i (+ armature_i q̈_i)
//!                 f_{i-1} += X_i f_i
//! ```
//! Newton's and Euler's laws per body (lecture notes, "Newton's Second Law of Motion").
//!
//! Gravity alone (`q̇ = q̈ = 0`) needs no recursion on motions: every body has the base's
//! acceleration `-g`, so its wrench in WORLD is its weight at its centre of mass, and the
//! wrench a joint transmits is the weight of everything it carries:
//! ```text
//! F = 0
//! for i = n..1:   c_i = oM_i c_i^local;  F += (m_i (-g), c_i × m_i (-g))   (WORLD)
//!                 f_i = oX_i⁻* F;  τ_i = S_iᵀ f_i                            (joint frame)
//! ```

use super::external::{gather_external, ExternalWrench};
use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, check_vector, Result};
use crate::model::{Model, Reference};
use crate::spatial::{force::Force, motion::Motion};
use crate::storage::Storage;
use crate::workspace::{KinematicsData, RneaData, Workspace};
use crate::Real;

/// The recursion; `qd`/`qdd` of `None` mean zero (skips work). Fills `kin.v`, `kin.a`,
/// `rnea.f`, `rnea.tau`.
pub(crate) fn rnea_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    ws: &mut RneaData<T, S>,
    q: &[T],
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
    f_ext: &[ExternalWrench<T>],
) -> Result<()> {
    forward_kinematics_unchecked(model, kin, q);
    let external = !f_ext.is_empty();
    if external {
        gather_external(model, kin, f_ext, &mut ws.f_ext)?;
    }
    // v, a and the carried wrench stay in locals from joint to joint: the loop-carried
    // chain then runs in registers, not through stores and loads of the workspace
    let mut v = Motion::zero();
    let mut a = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    kin.v[0] = v;
    kin.a[0] = a;
    for (k, joint) in model.joints().iter().enumerate() {
        let i = k + 1;
        let x = &kin.li_m_i[i];
        v = x.act_inv_motion(&v);
        a = x.act_inv_motion(&a);
        if let Some(qd) = qd {
            joint.add_subspace(&mut v, qd[k]);
            a += joint.cross_subspace(&v, qd[k]);
        }
        if let Some(qdd) = qdd {
            joint.add_subspace(&mut a, qdd[k]);
        }
        let inertia = &joint.inertia;
        let mut f = inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
        if external {
            f = f - ws.f_ext[i];
        }
        ws.f[i] = f;
        kin.v[i] = v;
        kin.a[i] = a;
    }
    let mut carried = Force::zero(); // the child's wrench, in this joint's frame
    for (k, joint) in model.joints().iter().enumerate().rev() {
        let i = k + 1;
        let f = ws.f[i] + carried;
        let mut tau = joint.project_force(&f);
        if let Some(qdd) = qdd {
            tau += joint.armature * qdd[k];
        }
        ws.tau[k] = tau;
        ws.f[i] = f;
        carried = kin.li_m_i[i].act_force(&f);
    }
    ws.f[0] = carried;
    Ok(())
}

/// [`gravity_torques`] on checked inputs: the weights of the subtrees (module docs). Fills
/// `kin` (poses), `rnea.f` and `rnea.tau` as [`rnea_unchecked`] does with `q̇ = q̈ = 0`.
fn gravity_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    ws: &mut RneaData<T, S>,
    q: &[T],
) {
    forward_kinematics_unchecked(model, kin, q);
    let g = *model.gravity();
    let mut carried = Force::zero(); // WORLD, moment about the base origin
    for (k, joint) in model.joints().iter().enumerate().rev() {
        let i = k + 1;
        let o_m_i = &kin.o_m_i[i];
        let weight = g * -joint.inertia.mass;
        carried.linear += weight;
        carried.angular += o_m_i.transform_point(&joint.inertia.com).cross(&weight);
        let f = o_m_i.act_inv_force(&carried);
        ws.tau[k] = joint.project_force(&f);
        ws.f[i] = f;
    }
    ws.f[0] = carried;
}

/// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) - Σ Jᵀ f_ext` (plus armature · q̈).
/// Writes `ws.rnea.tau` and returns it; `ws.rnea.f` then holds the joint reaction wrenches.
///
/// # Example: a point mass on a 1 m horizontal arm needs m·g·l to hold
/// ```
/// use limbkin_core::{ChainBuilder, Inertia, JointKind, SE3, Workspace, algo::rnea::rnea};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("shoulder", JointKind::Revolute, SE3::identity(), Vector3::y())
///     .body("hand", Inertia::point_mass(2.0, Vector3::new(1.0, 0.0, 0.0)))
///     .build().unwrap();
/// let mut ws = Workspace::new(&model);
/// let tau = rnea(&model, &mut ws, &[0.0], &[0.0], &[0.0], &[]).unwrap();
/// // gravity's moment about +y is r × F = x × (-m g z) = +m g l y: holding it takes -m g l
/// assert!((tau[0] + 2.0 * 9.81).abs() < 1e-12);
/// ```
#[doc(alias = "ID")]
pub fn rnea<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<&'w S::Vector<T>> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    check_vector("qdd", qdd, n)?;
    rnea_unchecked(
        model,
        &mut ws.kin,
        &mut ws.rnea,
        q,
        Some(qd),
        Some(qdd),
        f_ext,
    )?;
    Ok(&ws.rnea.tau)
}

/// Generalized gravity `g(q) = ID(q, 0, 0)` (Pinocchio's `computeGeneralizedGravity`).
#[doc(alias = "computeGeneralizedGravity")]
pub fn gravity_torques<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Vector<T>> {
    check_state(model, ws, q)?;
    gravity_unchecked(model, &mut ws.kin, &mut ws.rnea, q);
    Ok(&ws.rnea.tau)
}

/// Nonlinear effects `h(q, q̇) = C(q, q̇) q̇ + g(q) = ID(q, q̇, 0)` (Pinocchio's `nonLinearEffects`).
#[doc(alias = "nonLinearEffects")]
pub fn nonlinear_effects<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
) -> Result<&'w S::Vector<T>> {
    check_state(model, ws, q)?;
    check_vector("qd", qd, model.dof())?;
    rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, q, Some(qd), None, &[])?;
    Ok(&ws.rnea.tau)
}

/// Static torques `τ = g(q) - Σ J_fᵀ f_ext`: what holds the arm still against gravity and
/// the external wrenches (Pinocchio's `computeStaticTorque`; lecture: τ = Jᵀ f).
#[doc(alias = "computeStaticTorque")]
pub fn static_torques<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<&'w S::Vector<T>> {
    check_state(model, ws, q)?;
    rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, q, None, None, f_ext)?;
    Ok(&ws.rnea.tau)
}

/// The wrench each joint transmits from its parent body to its child body (joint reaction
/// force and moment, what biomechanics calls joint reaction forces), after [`rnea`] (or
/// any function of this file), written to `out[k]` for joint `k + 1`:
/// - [`Reference::Local`]: in the joint frame, moment about the joint origin (`data.f`);
/// - [`Reference::LocalWorldAligned`]: base axes, moment about the joint origin;
/// - [`Reference::World`]: base axes, moment about the base origin.
pub fn joint_reaction_wrenches<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &Workspace<T, S>,
    reference: Reference,
    out: &mut [Force<T>],
) -> Result<()> {
    if out.len() != model.dof() {
        return Err(crate::Error::DimensionMismatch {
            argument: "out",
            expected: model.dof(),
            got: out.len(),
        });
    }
    for (k, o) in out.iter_mut().enumerate() {
        let (f, m) = (&ws.rnea.f[k + 1], &ws.kin.o_m_i[k + 1]);
        *o = match reference {
            Reference::Local => *f,
            Reference::LocalWorldAligned => Force::new(
                crate::spatial::mat3::mul_vec(&m.rotation, &f.linear),
                crate::spatial::mat3::mul_vec(&m.rotation, &f.angular),
            ),
            Reference::World => m.act_force(f),
        };
    }
    Ok(())
}
