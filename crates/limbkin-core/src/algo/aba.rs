//! Articulated-body algorithm: forward dynamics `q̈ = FD(q, q̇, τ, f_ext)`, and `M(q)⁻¹`.
//!
//! ABA: Featherstone 2008, Table 7.1 (spatial_v2 `FDab.m`), in body frames:
//! ```text
//! for i = 1..n:  v_i = X_i⁻¹ v_{i-1} + S_i q̇_i;  c_i = v_i × S_i q̇_i
//!                IA_i = I_i;  pA_i = v_i ×* I_i v_i - f_ext_i
//! for i = n..1:  U_i = IA_i S_i;  D_i = S_iᵀ U_i (+ armature);  u_i = τ_i - S_iᵀ pA_i
//!                Ia = IA_i - U_i U_iᵀ / D_i;  pa = pA_i + Ia c_i + U_i u_i / D_i
//!                IA_{i-1} += X_i* Ia X_i*ᵀ;  pA_{i-1} += X_i* pa
//! a_0 = -g
//! for i = 1..n:  a' = X_i⁻¹ a_{i-1} + c_i;  q̈_i = (u_i - U_iᵀ a') / D_i;  a_i = a' + S_i q̈_i
//! ```
//! `M⁻¹`: the ABA-based algorithm of Carpentier (2018) as in Pinocchio's
//! `computeMinverse`, with forces and accelerations kept in base axes so that a serial chain
//! needs one 6 × n buffer for each pass.

use super::external::{gather_external, ExternalWrench};
use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, check_vector, Error, Result};

/// The error when a joint moves nothing with mass or inertia (and has no armature).
const NO_INERTIA: &str =
    "a joint moves no inertia: the mass matrix is singular (add link inertias or armature)";
use crate::model::Model;
use crate::spatial::{force::Force, motion::Motion};
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::{DMatrix, DVector};

/// The three passes; `tau_offset`, when given, is added to `tau` (passive joint forces).
pub(crate) fn aba_unchecked<T: Real>(
    model: &Model<T>,
    ws: &mut Workspace<T>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
    tau_offset: Option<&DVector<T>>,
) -> Result<()> {
    forward_kinematics_unchecked(model, ws, q);
    gather_external(model, ws, f_ext)?;
    let joints = model.joints();
    let n = model.dof();
    ws.v[0] = Motion::zero();
    for i in 1..=n {
        let joint = &joints[i - 1];
        let vj = joint.motion_subspace().scale(qd[i - 1]);
        let v = ws.li_m_i[i].act_inv_motion(&ws.v[i - 1]) + vj;
        ws.c[i] = v.cross_motion(&vj);
        ws.ia[i] = joint.inertia.matrix();
        ws.pa[i] = v.cross_force(&joint.inertia.mul_motion(&v)) - ws.f_ext[i];
        ws.v[i] = v;
    }
    for i in (1..=n).rev() {
        let joint = &joints[i - 1];
        let s = joint.motion_subspace().to_vector();
        let u_vec = ws.ia[i] * s;
        let u_force = Force::from_vector(&u_vec);
        let d = s.dot(&u_vec) + joint.armature;
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(NO_INERTIA));
        }
        let tau_i = tau[i - 1] + tau_offset.map_or(T::zero(), |o| o[i - 1]);
        let u = tau_i - joint.motion_subspace().dot(&ws.pa[i]);
        ws.u_force[i] = u_force;
        ws.d[i - 1] = d;
        ws.u[i - 1] = u;
        if i > 1 {
            let ia = ws.ia[i] - u_vec * u_vec.transpose() / d;
            let pa = ws.pa[i].to_vector() + ia * ws.c[i].to_vector() + u_vec * (u / d);
            let x = ws.li_m_i[i].force_action_matrix();
            ws.ia[i - 1] += x * ia * x.transpose();
            let pa_parent = ws.li_m_i[i].act_force(&Force::from_vector(&pa));
            ws.pa[i - 1] += pa_parent;
        }
    }
    ws.a[0] = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for i in 1..=n {
        let a = ws.li_m_i[i].act_inv_motion(&ws.a[i - 1]) + ws.c[i];
        let qdd = (ws.u[i - 1] - a.dot(&ws.u_force[i])) / ws.d[i - 1];
        ws.qdd[i - 1] = qdd;
        ws.a[i] = a + joints[i - 1].motion_subspace().scale(qdd);
    }
    Ok(())
}

/// Forward dynamics by the articulated-body algorithm: the accelerations `q̈` produced by
/// the joint torques `tau` and the external wrenches (rigid bodies plus armature, as
/// Pinocchio's `aba`; joint damping, friction and springs are added by
/// [`forward_dynamics`]). Writes `ws.qdd` and returns it.
///
/// # Example: inverse of RNEA
/// ```
/// use limbkin_core::{ChainBuilder, Inertia, JointKind, SE3, Workspace};
/// use limbkin_core::algo::{aba::aba, rnea::rnea};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("a", JointKind::Revolute, SE3::identity(), Vector3::y())
///     .body("l1", Inertia::point_mass(1.0, Vector3::new(0.5, 0.0, 0.0)))
///     .joint("b", JointKind::Revolute, SE3::from_translation(Vector3::new(1.0, 0.0, 0.0)), Vector3::y())
///     .body("l2", Inertia::point_mass(1.0, Vector3::new(0.5, 0.0, 0.0)))
///     .build().unwrap();
/// let mut ws = Workspace::new(&model);
/// let (q, qd, tau) = ([0.3, -0.7], [1.0, 2.0], [0.5, -0.2]);
/// let qdd = aba(&model, &mut ws, &q, &qd, &tau, &[]).unwrap().clone();
/// let back = rnea(&model, &mut ws, &q, &qd, qdd.as_slice(), &[]).unwrap();
/// assert!((back[0] - 0.5).abs() < 1e-12 && (back[1] + 0.2).abs() < 1e-12);
/// ```
#[doc(alias = "FDab")]
pub fn aba<'w, T: Real>(
    model: &Model<T>,
    ws: &'w mut Workspace<T>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<&'w DVector<T>> {
    checked_forward(model, ws, q, qd, tau, f_ext, false)
}

/// Forward dynamics of the real joints: [`aba`] with the joints' passive forces (viscous
/// damping, Coulomb friction, springs; see [`passive_torques`](super::passive::passive_torques))
/// added to `tau`: `q̈ = M⁻¹ (τ + τ_passive(q, q̇) − h + Σ Jᵀ f_ext)`. Equals [`aba`] when
/// the model has no passive forces. Writes `ws.qdd` and returns it.
pub fn forward_dynamics<'w, T: Real>(
    model: &Model<T>,
    ws: &'w mut Workspace<T>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<&'w DVector<T>> {
    checked_forward(model, ws, q, qd, tau, f_ext, true)
}

/// [`aba`] and [`forward_dynamics`]: input checks, then ABA with or without the passive forces.
fn checked_forward<'w, T: Real>(
    model: &Model<T>,
    ws: &'w mut Workspace<T>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
    with_passive: bool,
) -> Result<&'w DVector<T>> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    check_vector("tau", tau, n)?;
    if !with_passive {
        aba_unchecked(model, ws, q, qd, tau, f_ext, None)?;
        return Ok(&ws.qdd);
    }
    let mut passive = core::mem::replace(&mut ws.tmp2, DVector::zeros(0));
    let result = super::passive::passive_torques(model, q, qd, passive.as_mut_slice())
        .and_then(|_| aba_unchecked(model, ws, q, qd, tau, f_ext, Some(&passive)));
    ws.tmp2 = passive;
    result?;
    Ok(&ws.qdd)
}

/// `M(q)⁻¹` by the ABA-based algorithm (no CRBA, no factorization): full and symmetric.
/// Writes `ws.minv` and returns it.
#[doc(alias = "computeMinverse")]
pub fn minv<'w, T: Real>(
    model: &Model<T>,
    ws: &'w mut Workspace<T>,
    q: &[T],
) -> Result<&'w DMatrix<T>> {
    let n = model.dof();
    check_state(model, ws, q)?;
    forward_kinematics_unchecked(model, ws, q);
    let joints = model.joints();
    ws.f_cols.fill(T::zero());
    ws.p_cols.fill(T::zero());
    ws.minv.fill(T::zero());
    for i in 1..=n {
        ws.ia[i] = joints[i - 1].inertia.matrix();
        let s = ws.o_m_i[i]
            .act_motion(&joints[i - 1].motion_subspace())
            .to_vector();
        ws.world_jacobian.set_column(i - 1, &s);
    }
    for i in (1..=n).rev() {
        let k = i - 1;
        let s = joints[k].motion_subspace().to_vector();
        let u_vec = ws.ia[i] * s;
        let d = s.dot(&u_vec) + joints[k].armature;
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(NO_INERTIA));
        }
        let d_inv = T::one() / d;
        ws.d[k] = d_inv;
        let u_world = ws.o_m_i[i]
            .act_force(&Force::from_vector(&u_vec))
            .to_vector();
        ws.u_world.set_column(k, &u_world);
        ws.minv[(k, k)] = d_inv;
        // M⁻¹[k, children] = -D⁻¹ J_kᵀ F[:, children]
        for j in i..n {
            let mut acc = T::zero();
            for r in 0..6 {
                acc += ws.world_jacobian[(r, k)] * ws.f_cols[(r, j)];
            }
            ws.minv[(k, j)] = -d_inv * acc;
        }
        // F[:, k..] += U_k M⁻¹[k, k..]
        for j in k..n {
            let m = ws.minv[(k, j)];
            for r in 0..6 {
                ws.f_cols[(r, j)] += u_world[r] * m;
            }
        }
        if i > 1 {
            let ia = ws.ia[i] - u_vec * u_vec.transpose() * d_inv;
            let x = ws.li_m_i[i].force_action_matrix();
            ws.ia[i - 1] += x * ia * x.transpose();
        }
    }
    for i in 1..=n {
        let k = i - 1;
        if i > 1 {
            // M⁻¹[k, k..] -= D⁻¹ U_kᵀ P[:, k..]
            for j in k..n {
                let mut acc = T::zero();
                for r in 0..6 {
                    acc += ws.u_world[(r, k)] * ws.p_cols[(r, j)];
                }
                ws.minv[(k, j)] -= ws.d[k] * acc;
            }
        }
        // P[:, k..] += J_k M⁻¹[k, k..]
        for j in k..n {
            let m = ws.minv[(k, j)];
            for r in 0..6 {
                ws.p_cols[(r, j)] += ws.world_jacobian[(r, k)] * m;
            }
        }
    }
    for k in 0..n {
        for j in 0..k {
            ws.minv[(k, j)] = ws.minv[(j, k)];
        }
    }
    Ok(&ws.minv)
}
