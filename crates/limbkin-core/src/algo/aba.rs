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
//! In `f64` the same three passes run in WORLD (base axes, base origin), as Pinocchio 3
//! does: the articulated inertias and bias forces of a serial chain then add to the
//! parent's without the congruence `X* Ia X*ᵀ`; `f32` keeps the
//! body frames, whose numbers stay small.
//!
//! `M⁻¹`: the ABA-based algorithm of Carpentier (2018), as Pinocchio's `computeMinverse`,
//! in WORLD (base axes, base origin) with `J_i = oX_i S_i`, so that the articulated
//! inertias of a serial chain add without a transform and one 6 × n buffer per pass
//! suffices (`F` forces, `P` accelerations):
//! ```text
//! IA = 0
//! for i = n..1:  IA += oX_i* I_i oX_iᵀ;  U_i = IA J_i;  D_i = J_iᵀ U_i (+ armature)
//!                M⁻¹[i, i] = D_i⁻¹
//!                M⁻¹[i, j] = -D_i⁻¹ J_iᵀ F[:, j]          for j > i
//!                F[:, j] += U_i M⁻¹[i, j]                  for j ≥ i
//!                IA −= U_i U_iᵀ / D_i                      (what joint i's parent carries)
//! for i = 1..n:  M⁻¹[i, j] -= D_i⁻¹ U_iᵀ P[:, j]          for j ≥ i  (i > 1)
//!                P[:, j] += J_i M⁻¹[i, j]                   for j ≥ i
//! M⁻¹[j, i] = M⁻¹[i, j]
//! ```

use super::dh_steps::dh_chain_at;
use super::external::{gather_external, ExternalWrench};
use super::jacobian::{set_column, world_columns};
use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, check_vector, Error, Result};
use crate::model::joint::{Joint, JointKind};
use crate::model::Model;
use crate::spatial::inertia::{mul_matrix6, OriginInertia};
use crate::spatial::sym6::Sym6;
use crate::spatial::{force::Force, motion::Motion, se3::SE3};
use crate::storage::{JacobianBuf, MatrixBuf, Storage, VectorBuf};
use crate::workspace::{AbaData, JacobianData, KinematicsData, MinvData, Workspace};
use crate::Real;
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The error when a joint moves nothing with mass or inertia (and has no armature).
const NO_INERTIA: &str =
    "a joint moves no inertia: the mass matrix is singular (add link inertias or armature)";

/// The articulated backward step at joint `i` (Featherstone 2008, Table 7.1):
/// `U_i = IA_i S_i`, `D_i = S_iᵀ U_i (+ armature)` into `aba.u_force[i]`, `aba.d[i-1]`, and,
/// for `i > 1`, `IA_{i-1} += X_i* Ia X_i*ᵀ` with `Ia = IA_i − U_i U_iᵀ / D_i`, returned. `U_i` is a column
/// of `IA_i` and `D_i` one of its entries for a coordinate axis; the congruence goes by
/// 3×3 blocks ([`SE3::act_symmetric_inertia`]).
#[inline]
pub(crate) fn articulated_step<T: Real, S: Storage>(
    joint: &Joint<T>,
    li_m_i: &SE3<T>,
    aba: &mut AbaData<T, S>,
    i: usize,
) -> Result<Option<Matrix6<T>>> {
    let u = joint.inertia_times_subspace(&aba.ia[i]);
    let d = joint.project_force(&Force::from_vector(&u)) + joint.armature;
    if !d.is_finite() || d <= T::zero() {
        return Err(Error::Singular(NO_INERTIA));
    }
    aba.u_force[i] = Force::from_vector(&u);
    aba.d[i - 1] = d;
    if i == 1 {
        return Ok(None);
    }
    let u_over_d = u / d;
    let mut ia = aba.ia[i];
    for c in 0..6 {
        for r in 0..6 {
            ia[(r, c)] -= u[r] * u_over_d[c];
        }
    }
    aba.ia[i - 1] += li_m_i.act_symmetric_inertia(&ia);
    Ok(Some(ia))
}

/// The three passes on checked inputs, in WORLD (base axes, base origin: Pinocchio 3's
/// convention; Featherstone 2008 §7.3 with every quantity in one frame): with `J_i` the
/// joint's WORLD column and `v_i` the body's WORLD velocity, the articulated inertias and
/// bias forces of a serial chain add to the parent's without any transform, and each
/// body's inertia is moved to the base origin once (`oX_i* I_i oX_iᵀ`):
/// ```text
/// for i = 1..n:  v_i = v_{i-1} + J_i q̇_i;  c_i = v_{i-1} × J_i q̇_i   (J̇_i q̇_i, J̇_i = v_i × J_i)
///                IA_i = oI_i;  pA_i = v_i ×* oI_i v_i − f_ext_i
/// for i = n..1:  U_i = IA_i J_i;  D_i = J_iᵀ U_i (+ armature);  u_i = τ_i − J_iᵀ pA_i
///                IA_{i-1} += IA_i − U_i U_iᵀ / D_i
///                pA_{i-1} += pA_i + (IA_i − U_i U_iᵀ / D_i) c_i + U_i u_i / D_i
/// a_0 = −g;  for i = 1..n:  a' = a_{i-1} + c_i;  q̈_i = (u_i − U_iᵀ a') / D_i;  a_i = a' + J_i q̈_i
/// ```
/// `tau_offset`, when given, is added to `tau` (passive joint forces). Fills `kin` (its
/// `v` and `a` in WORLD) and `aba` (`aba.qdd` is the result).
///
/// In a scalar type with less than 10 significant digits (`f32`) the body-frame passes
/// run instead ([`aba_local_unchecked`]): at the base origin, inertias of bodies a
/// metre away lose digits to their lever arms (the firmware arm's accelerations in
/// `f32`: 3.6e-5 relative error against `f64`, above the 2e-5 that its check allows and
/// the body-frame passes keep to).
pub(crate) fn aba_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    aba: &mut AbaData<T, S>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
    tau_offset: Option<&[T]>,
) -> Result<()> {
    if T::default_epsilon() > nalgebra::convert(1e-10) {
        aba_local_unchecked(model, kin, aba, q, qd, tau, f_ext, tau_offset)
    } else {
        aba_world_unchecked(model, kin, aba, q, qd, tau, f_ext, tau_offset)
    }
}

/// What both formulations start from: forward kinematics, and the external wrenches per
/// body in its frame (into `aba.f_ext`); whether there are any.
fn poses_and_external_wrenches<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    aba: &mut AbaData<T, S>,
    q: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<bool> {
    forward_kinematics_unchecked(model, kin, q);
    let external = !f_ext.is_empty();
    if external {
        gather_external(model, kin, f_ext, &mut aba.f_ext)?;
    }
    Ok(external)
}

/// The WORLD passes of [`aba_unchecked`].
fn aba_world_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    aba: &mut AbaData<T, S>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
    tau_offset: Option<&[T]>,
) -> Result<()> {
    let external = poses_and_external_wrenches(model, kin, aba, q, f_ext)?;
    let joints = model.joints();
    let n = model.dof();
    let mut v = Motion::zero();
    kin.v[0] = v;
    for i in 1..=n {
        let joint = &joints[i - 1];
        let o_m_i = &kin.o_m_i[i];
        let j = joint.motion_subspace_in(o_m_i);
        let vj = j.scale(qd[i - 1]);
        aba.c[i] = v.cross_motion(&vj);
        v += vj;
        let inertia = joint.inertia.at_origin_of(o_m_i);
        let mut ia = Matrix6::zeros();
        inertia.add_to_matrix(&mut ia);
        aba.ia[i] = ia;
        let bias = v.cross_force(&inertia.mul_motion(&v));
        aba.pa[i] = if external {
            bias - o_m_i.act_force(&aba.f_ext[i])
        } else {
            bias
        };
        aba.j[i] = j;
        kin.v[i] = v;
    }
    for i in (1..=n).rev() {
        let joint = &joints[i - 1];
        let j = aba.j[i];
        let u_vec = mul_matrix6(&aba.ia[i], &j.to_vector());
        let u_force = Force::from_vector(&u_vec);
        let d = j.dot(&u_force) + joint.armature;
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(NO_INERTIA));
        }
        let tau_i = tau[i - 1] + tau_offset.map_or(T::zero(), |o| o[i - 1]);
        let u = tau_i - j.dot(&aba.pa[i]);
        (aba.u_force[i], aba.d[i - 1], aba.u[i - 1]) = (u_force, d, u);
        if i > 1 {
            let mut ia = aba.ia[i];
            let u_over_d = u_vec / d;
            for c in 0..6 {
                for r in 0..6 {
                    ia[(r, c)] -= u_vec[r] * u_over_d[c];
                }
            }
            let pa =
                aba.pa[i].to_vector() + mul_matrix6(&ia, &aba.c[i].to_vector()) + u_vec * (u / d);
            aba.ia[i - 1] += ia;
            aba.pa[i - 1] += Force::from_vector(&pa);
        }
    }
    let mut a = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    kin.a[0] = a;
    for i in 1..=n {
        a += aba.c[i];
        let qdd = (aba.u[i - 1] - a.dot(&aba.u_force[i])) / aba.d[i - 1];
        aba.qdd[i - 1] = qdd;
        a += aba.j[i].scale(qdd);
        kin.a[i] = a;
    }
    Ok(())
}

/// The three passes of [`aba_unchecked`] in body frames (Featherstone 2008, Table 7.1, as
/// the module documentation writes them): each articulated inertia is carried to the
/// parent's frame by a congruence. Fills `kin` (`v`, `a` in body frames) and `aba`.
fn aba_local_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    aba: &mut AbaData<T, S>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
    tau_offset: Option<&[T]>,
) -> Result<()> {
    let external = poses_and_external_wrenches(model, kin, aba, q, f_ext)?;
    let joints = model.joints();
    let n = model.dof();
    // v (and a in the last pass) stay in locals along the chain, as in RNEA
    let mut v = Motion::zero();
    kin.v[0] = v;
    for i in 1..=n {
        let joint = &joints[i - 1];
        v = kin.li_m_i[i].act_inv_motion(&v);
        joint.add_subspace(&mut v, qd[i - 1]);
        aba.c[i] = joint.cross_subspace(&v, qd[i - 1]);
        aba.ia[i] = joint.inertia.matrix();
        let bias = v.cross_force(&joint.inertia.mul_motion(&v));
        aba.pa[i] = if external { bias - aba.f_ext[i] } else { bias };
        kin.v[i] = v;
    }
    for i in (1..=n).rev() {
        let joint = &joints[i - 1];
        let ia = articulated_step(joint, &kin.li_m_i[i], aba, i)?;
        let (d, u_vec) = (aba.d[i - 1], aba.u_force[i].to_vector());
        let tau_i = tau[i - 1] + tau_offset.map_or(T::zero(), |o| o[i - 1]);
        let u = tau_i - joint.project_force(&aba.pa[i]);
        aba.u[i - 1] = u;
        if let Some(ia) = ia {
            let pa =
                aba.pa[i].to_vector() + mul_matrix6(&ia, &aba.c[i].to_vector()) + u_vec * (u / d);
            let pa_parent = kin.li_m_i[i].act_force(&Force::from_vector(&pa));
            aba.pa[i - 1] += pa_parent;
        }
    }
    let mut a = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    kin.a[0] = a;
    for i in 1..=n {
        a = kin.li_m_i[i].act_inv_motion(&a) + aba.c[i];
        let qdd = (aba.u[i - 1] - a.dot(&aba.u_force[i])) / aba.d[i - 1];
        aba.qdd[i - 1] = qdd;
        joints[i - 1].add_subspace(&mut a, qdd);
        kin.a[i] = a;
    }
    Ok(())
}

/// Forward dynamics by the articulated-body algorithm: the accelerations `q̈` produced by
/// the joint torques `tau` and the external wrenches (rigid bodies plus armature, as
/// Pinocchio's `aba`; joint damping, friction and springs are added by
/// [`forward_dynamics`]). Writes `ws.aba.qdd` and returns it.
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
pub fn aba<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<&'w S::Vector<T>> {
    check_forward_inputs(model, ws, q, qd, tau)?;
    aba_unchecked(model, &mut ws.kin, &mut ws.aba, q, qd, tau, f_ext, None)?;
    Ok(&ws.aba.qdd)
}

/// Forward dynamics of the real joints: [`aba`] with the joints' passive forces (viscous
/// damping, Coulomb friction, springs; see [`passive_torques`](super::passive::passive_torques))
/// added to `tau`: `q̈ = M⁻¹ (τ + τ_passive(q, q̇) − h + Σ Jᵀ f_ext)`. Equals [`aba`] when
/// the model has no passive forces. Writes `ws.passive` and `ws.aba.qdd` and returns `q̈`.
pub fn forward_dynamics<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    tau: &[T],
    f_ext: &[ExternalWrench<T>],
) -> Result<&'w S::Vector<T>> {
    check_forward_inputs(model, ws, q, qd, tau)?;
    super::passive::passive_torques(model, q, qd, ws.passive.as_mut_slice())?;
    let passive = ws.passive.as_slice();
    aba_unchecked(
        model,
        &mut ws.kin,
        &mut ws.aba,
        q,
        qd,
        tau,
        f_ext,
        Some(passive),
    )?;
    Ok(&ws.aba.qdd)
}

/// The input checks of [`aba`] and [`forward_dynamics`].
fn check_forward_inputs<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &Workspace<T, S>,
    q: &[T],
    qd: &[T],
    tau: &[T],
) -> Result<()> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    check_vector("tau", tau, n)
}

/// `M(q)⁻¹` by the ABA-based algorithm (no CRBA, no factorization): full and symmetric.
/// Writes `ws.minv.minv` (and `D_i` in `ws.aba.d`, the WORLD Jacobian in `ws.jac`) and
/// returns it.
///
/// The articulated inertias are accumulated in WORLD (base axes, base origin), as
/// Pinocchio 3 does: there `U_i = IA_i J_i`, `D_i = J_iᵀ U_i`, and a child's `IA − U Uᵀ / D`
/// is added to its parent's without any transform. With the model's DH frames, the poses
/// come from their chain (`ws.crba.dh_pose`; each link's inertia is kept about its DH
/// frame's origin) and the joint poses of `ws.kin` are not written; otherwise from forward
/// kinematics.
#[doc(alias = "computeMinverse")]
pub fn minv<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Matrix<T>> {
    check_state(model, ws, q)?;
    minv_checked(model, ws, q, model.has_dh_frames())?;
    Ok(&ws.minv.minv)
}

/// [`minv`] on a checked `q`, with the poses from the DH chain (`dh`, which the model
/// must have) or from forward kinematics.
fn minv_checked<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    dh: bool,
) -> Result<()> {
    let n = model.dof();
    let joints = model.joints();
    if dh {
        let crba = &mut ws.crba;
        let scratch = (&mut crba.dh_cos, &mut crba.dh_sin, &mut crba.dh_d);
        let (poses, world) = (&mut crba.dh_pose, &mut ws.jac.world_jacobian);
        dh_chain_at(joints, q, scratch, |k, r, o| {
            let z = Vector3::new(r[2][0], r[2][1], r[2][2]);
            let o = Vector3::new(o[0], o[1], o[2]);
            let column = match joints[k].kind {
                JointKind::Revolute => Motion::new(o.cross(&z), z),
                JointKind::Prismatic => Motion::new(z, Vector3::zeros()),
            };
            set_column(world, k, &column);
            poses[k] = SE3::new(Matrix3::from_fn(|i, c| r[c][i]), o);
        });
        let poses = &ws.crba.dh_pose;
        minv_passes(model, &ws.jac, &mut ws.aba, &mut ws.minv, |k| {
            joints[k].dh.body.transformed(&poses[k])
        })
    } else {
        forward_kinematics_unchecked(model, &mut ws.kin, q);
        world_columns(model, &ws.kin, &mut ws.jac, n);
        let poses = &ws.kin.o_m_i;
        minv_passes(model, &ws.jac, &mut ws.aba, &mut ws.minv, |k| {
            joints[k].inertia.at_origin_of(&poses[k + 1])
        })
    }
}

/// The two passes of [`minv`] (the module documentation), from the WORLD Jacobian
/// `jac.world_jacobian` and each link's inertia about the base origin in base axes,
/// `world_inertia(k)` (`oX_k* I_k oX_kᵀ`).
fn minv_passes<T: Real, S: Storage>(
    model: &Model<T, S>,
    jac: &JacobianData<T, S>,
    aba: &mut AbaData<T, S>,
    out: &mut MinvData<T, S>,
    world_inertia: impl Fn(usize) -> OriginInertia<T>,
) -> Result<()> {
    let n = model.dof();
    let joints = model.joints();
    // every buffer through its storage: 6-entry columns of the 6 × n ones, and M⁻¹'s entry
    // (r, c) at c · ld + r (index arithmetic was a third of the instructions through the
    // matrices' (r, c) indexing)
    let j = &jac.world_jacobian.as_slice()[..6 * n];
    let f = &mut out.f_cols.as_mut_slice()[..6 * n];
    let p = &mut out.p_cols.as_mut_slice()[..6 * n];
    let uw = &mut out.u_world.as_mut_slice()[..6 * n];
    let (m, ld) = out.minv.raw_mut();
    let six = |x: &[T]| -> [T; 6] { core::array::from_fn(|r| x[r]) };
    let dot = |a: &[T; 6], b: &[T]| {
        (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) + (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])
    };
    // the articulated inertia of the subtree of joint i, WORLD (symmetric: its upper
    // triangle)
    let mut ia = Sym6::zero();
    for k in (0..n).rev() {
        let joint = &joints[k];
        ia.add_inertia(&world_inertia(k));
        let jk = six(&j[6 * k..]);
        let u = ia.mul(&jk);
        let d = dot(&jk, &u) + joint.armature;
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(NO_INERTIA));
        }
        aba.d[k] = d;
        let d_inv = T::one() / d;
        uw[6 * k..6 * k + 6].copy_from_slice(&u);
        m[k * ld + k] = d_inv;
        let u_over_d = u.map(|x| x * d_inv);
        let (fk, after) = f[6 * k..].split_at_mut(6);
        fk.copy_from_slice(&u_over_d);
        // for the joints c after k: M⁻¹[k, c] = -D⁻¹ J_kᵀ F[:, c], then F[:, c] += U_k M⁻¹[k, c]
        for (c, fc) in (k + 1..n).zip(after.chunks_exact_mut(6)) {
            let mkc = -d_inv * dot(&jk, fc);
            m[c * ld + k] = mkc;
            for (x, &ur) in fc.iter_mut().zip(&u) {
                *x += ur * mkc;
            }
        }
        // IA_{i-1} = I_{i-1} + IA_i − U_i U_iᵀ / D_i
        ia.sub_outer(&u, &u_over_d);
    }
    for k in 0..n {
        let jk = six(&j[6 * k..]);
        let uk = six(&uw[6 * k..]);
        let d_inv = T::one() / aba.d[k];
        // M⁻¹[k, c] -= D⁻¹ U_kᵀ P[:, c] (k > 0), then P[:, c] += J_k M⁻¹[k, c], for c ≥ k
        // (every column of P is first written at k = 0)
        for (c, pc) in (k..n).zip(p[6 * k..].chunks_exact_mut(6)) {
            let mut mkc = m[c * ld + k];
            if k > 0 {
                mkc -= d_inv * dot(&uk, pc);
                m[c * ld + k] = mkc;
                for (x, &jr) in pc.iter_mut().zip(&jk) {
                    *x += jr * mkc;
                }
            } else {
                for (x, &jr) in pc.iter_mut().zip(&jk) {
                    *x = jr * mkc;
                }
            }
        }
    }
    // the lower triangle from the upper
    for c in 0..n {
        for r in c + 1..n {
            m[c * ld + r] = m[r * ld + c];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::models_with_random_chains;
    use crate::model::frame::FrameId;
    use crate::model::Reference;
    use crate::rng::SplitMix64;
    use crate::workspace::Workspace;
    use nalgebra::Vector3;

    /// The WORLD passes against the body-frame passes (two formulations of Featherstone's
    /// ABA) in f64, with external wrenches in every reference and passive torques, on the
    /// built-in arms and random chains.
    #[test]
    fn world_and_body_frame_passes_agree() {
        let mut rng = SplitMix64::new(23);
        let (models, _) = models_with_random_chains(&mut rng, 40);
        let mut compared = 0;
        for model in &models {
            let n = model.dof();
            let mut ws = Workspace::new(model);
            for trial in 0..4 {
                let mut v = |scale: f64| -> Vec<f64> {
                    (0..n).map(|_| rng.uniform(-scale, scale)).collect()
                };
                let (q, qd, tau, offset) = (v(3.0), v(2.0), v(5.0), v(1.0));
                let frames = model.frames().len();
                let f_ext: Vec<ExternalWrench<f64>> = (0..trial)
                    .map(|k| {
                        let reference = [
                            Reference::Local,
                            Reference::World,
                            Reference::LocalWorldAligned,
                        ][k % 3];
                        let w = Force::new(
                            Vector3::new(
                                rng.uniform(-3.0, 3.0),
                                rng.uniform(-3.0, 3.0),
                                rng.uniform(-3.0, 3.0),
                            ),
                            Vector3::new(
                                rng.uniform(-1.0, 1.0),
                                rng.uniform(-1.0, 1.0),
                                rng.uniform(-1.0, 1.0),
                            ),
                        );
                        ExternalWrench::new(FrameId((k * 7 + 1) % frames), w, reference)
                    })
                    .collect();
                let offset = (trial % 2 == 1).then_some(offset.as_slice());
                let mut run = |world: bool| -> Result<Vec<f64>> {
                    let (kin, aba) = (&mut ws.kin, &mut ws.aba);
                    if world {
                        aba_world_unchecked(model, kin, aba, &q, &qd, &tau, &f_ext, offset)?;
                    } else {
                        aba_local_unchecked(model, kin, aba, &q, &qd, &tau, &f_ext, offset)?;
                    }
                    Ok(ws.aba.qdd.as_slice().to_vec())
                };
                let (world, local) = (run(true), run(false));
                // a model with a joint that moves no inertia is refused by both
                let (Ok(world), Ok(local)) = (&world, &local) else {
                    assert_eq!(world.is_err(), local.is_err(), "{world:?} vs {local:?}");
                    continue;
                };
                let scale = local.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                for (a, b) in world.iter().zip(local.iter()) {
                    assert!((a - b).abs() <= 1e-10 * scale, "{a} vs {b} (scale {scale})");
                }
                compared += 1;
            }
        }
        assert!(compared >= 150, "{compared} states compared");
    }

    /// `M⁻¹` with the poses of the DH chain against `M⁻¹` with those of forward
    /// kinematics, on the built-in arms and random chains (every one of which has DH
    /// frames: the test fails if none had).
    #[test]
    fn minv_from_dh_frames_equals_minv_from_forward_kinematics() {
        let mut rng = SplitMix64::new(31);
        let (models, _) = models_with_random_chains(&mut rng, 40);
        let mut compared = 0;
        for model in models.iter().filter(|m| m.has_dh_frames()) {
            let n = model.dof();
            let mut ws = Workspace::new(model);
            for _ in 0..4 {
                let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
                let mut run =
                    |dh: bool| minv_checked(model, &mut ws, &q, dh).map(|()| ws.minv.minv.clone());
                let (dh, fk) = (run(true), run(false));
                let (Ok(dh), Ok(fk)) = (&dh, &fk) else {
                    assert_eq!(dh.is_err(), fk.is_err(), "{dh:?} vs {fk:?}");
                    continue;
                };
                let scale = fk.amax().max(1.0);
                assert!((dh - fk).amax() <= 1e-10 * scale, "{dh} vs {fk}");
                compared += 1;
            }
        }
        assert!(compared >= 150, "{compared} states compared");
    }
}
