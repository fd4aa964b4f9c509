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
//! [`rnea`] and [`nonlinear_effects`] run the same recursion in the links' modified-DH
//! frames that the model finds when it is built (`model::dh_frames`; τ does not depend on
//! the frames bodies are described in): each `X_i` is then two coordinate-axis rotations
//! and two axis shifts (`dh_steps`), `S_i` is `z`, and no pose is formed. Gravity enters
//! as `a_0 = −R_0ᵀ g` in the first link's frame at `q = 0`. With external wrenches (given
//! on frames, so their poses are needed), or when the frames fail their check, the
//! recursion above runs.
//!
//! Gravity alone (`q̇ = q̈ = 0`) needs no recursion on motions: every body has the base's
//! acceleration `-g`, so its wrench in WORLD is its weight at its centre of mass, and the
//! wrench a joint transmits is the weight of everything it carries:
//! ```text
//! F = 0
//! for i = n..1:   c_i = oM_i c_i^local;  F += (m_i (-g), c_i × m_i (-g))   (WORLD)
//!                 f_i = oX_i⁻* F;  τ_i = S_iᵀ f_i                            (joint frame)
//! ```

use super::dh_steps::{link_angles, motion_down, project, rot_x, rot_x_t, wrench_up};
use super::external::{gather_external, ExternalWrench};
use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, check_vector, Result};
use crate::model::joint::JointKind;
use crate::model::{Model, Reference};
use crate::spatial::lanes::{Lanes4, Num};
use crate::spatial::{force::Force, inertia::OriginInertia, motion::Motion};
use crate::storage::{Storage, VectorBuf};
use crate::workspace::{CrbaData, KinematicsData, RneaData, Workspace};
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

/// The links' angles at `q` (`link_angles`, into the DH scratch of `ws`): `(cos, sin, d)`,
/// and the scratch of six numbers per link that the DH recursions keep between passes.
#[allow(clippy::type_complexity)]
fn angles_and_scratch<'w, T: Real, S: Storage>(
    joints: &[crate::model::joint::Joint<T>],
    q: &[T],
    ws: &'w mut CrbaData<T, S>,
) -> (&'w [T], &'w [T], &'w [T], &'w mut [T]) {
    use crate::storage::{JacobianBuf, VectorBuf};
    let (cos, sin, dd) = (
        ws.dh_cos.as_mut_slice(),
        ws.dh_sin.as_mut_slice(),
        ws.dh_d.as_mut_slice(),
    );
    link_angles(joints, q, cos, sin, dd);
    (cos, sin, dd, ws.dh_wrench.as_mut_slice())
}

/// The recursion in the links' DH frames (module docs), on checked inputs, without
/// external wrenches; `qd`/`qdd` of `None` mean zero. Writes `tau` only; the DH scratch of
/// `ws` (angles, and the body wrenches between the passes) is its working space.
fn rnea_dh_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut CrbaData<T, S>,
    tau: &mut [T],
    q: &[T],
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
) {
    let joints = model.joints();
    let (cos, sin, dd, wrenches) = angles_and_scratch(joints, q, ws);
    let g = joints[0].dh.base_frame.rotation.tr_mul(model.gravity());
    rnea_dh_steps(
        joints,
        [g.x, g.y, g.z],
        (cos, sin, dd),
        qd,
        qdd,
        wrenches,
        tau,
    );
}

/// The passes of [`rnea_dh_unchecked`] once the links' angles `(cos θ_k, sin θ_k, d_k)` are
/// known, for one state (`A = T`) or four at once (`A` a [`Lanes4`](crate::spatial::lanes::Lanes4)
/// of [`dynamics_batch`](super::dynamics_batch): the same operations lane by lane). `g` is
/// gravity in `F_0`'s axes; `wrenches` (six numbers per link) is scratch.
#[inline(always)]
pub(crate) fn rnea_dh_steps<T: Real, A: BodyWrench<T>>(
    joints: &[crate::model::joint::Joint<T>],
    g: [T; 3],
    (cos, sin, dd): (&[A], &[A], &[A]),
    qd: Option<&[A]>,
    qdd: Option<&[A]>,
    wrenches: &mut [A],
    tau: &mut [A],
) {
    let z = A::splat(T::zero());
    // the base's acceleration −g, in F_0's axes
    let [gx, gy, gz] = [-g[0], -g[1], -g[2]].map(A::splat);
    let (mut v, mut a) = ([z; 6], [gx, gy, gz, z, z, z]);
    for (k, joint) in joints.iter().enumerate() {
        let (dh, angles) = (&joint.dh, (cos[k], sin[k]));
        motion_down(&mut v, dh, angles, dd[k]);
        motion_down(&mut a, dh, angles, dd[k]);
        let (qd_k, qdd_k) = (qd.map_or(z, |x| x[k]), qdd.map_or(z, |x| x[k]));
        // + S q̇, + v × S q̇ (S q̇ × S q̇ = 0: v may include it), + S q̈; S = z
        match joint.kind {
            JointKind::Revolute => {
                v[5] = v[5] + qd_k;
                a[0] = a[0] + qd_k * v[1];
                a[1] = a[1] - qd_k * v[0];
                a[3] = a[3] + qd_k * v[4];
                a[4] = a[4] - qd_k * v[3];
                a[5] = a[5] + qdd_k;
            }
            JointKind::Prismatic => {
                v[2] = v[2] + qd_k;
                a[0] = a[0] + qd_k * v[4];
                a[1] = a[1] - qd_k * v[3];
                a[2] = a[2] + qdd_k;
            }
        }
        let f = A::body_wrench(&dh.body, &v, &a);
        wrenches[6 * k..6 * k + 6].copy_from_slice(&f);
    }
    // the child's wrench, in this link's frame
    let mut carried = [z; 6];
    for k in (0..joints.len()).rev() {
        let joint = &joints[k];
        let mut f: [A; 6] = core::array::from_fn(|c| wrenches[6 * k + c] + carried[c]);
        tau[k] = project(joint.kind, &f) + A::splat(joint.armature) * qdd.map_or(z, |x| x[k]);
        if k > 0 {
            wrench_up(&mut f, &joint.dh, (cos[k], sin[k]), dd[k]);
            carried = f;
        }
    }
}

/// [`gravity_torques`] in the links' DH frames, on checked inputs: `−g` rotated down the
/// chain (with no velocity, an axis shift adds nothing to an acceleration), then from the
/// tip the composite mass `M_k` and first moment `H_k = Σ_{i ≥ k} m_i c_i` of the links
/// each joint carries, in that joint's frame; the wrench joint `k` transmits is
/// `[M_k a_k; H_k × a_k]` (every body has the base's acceleration `a = −g`), so
/// `τ_k = (H_k × a_k)_z` (revolute) or `M_k a_{k,z}` (prismatic). Going up a link, `H`
/// moves as a mass-weighted point: `H ← Rx(α)(Rz(θ)(H + M d ẑ) + M a x̂)`. Writes `tau`;
/// the DH scratch of `ws` holds the angles and the `a_k`.
fn gravity_dh_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut CrbaData<T, S>,
    tau: &mut [T],
    q: &[T],
) {
    let joints = model.joints();
    let (cos, sin, dd, accelerations) = angles_and_scratch(joints, q, ws);
    let g = joints[0].dh.base_frame.rotation.tr_mul(model.gravity());
    gravity_dh_steps(joints, [g.x, g.y, g.z], (cos, sin, dd), accelerations, tau);
}

/// The passes of [`gravity_dh_unchecked`] once the links' angles are known, for one state
/// or four at once (as [`rnea_dh_steps`]); `accelerations` (six numbers per link) is scratch.
#[inline(always)]
pub(crate) fn gravity_dh_steps<T: Real, A: Num<T>>(
    joints: &[crate::model::joint::Joint<T>],
    g: [T; 3],
    (cos, sin, dd): (&[A], &[A], &[A]),
    accelerations: &mut [A],
    tau: &mut [A],
) {
    let [mut ax, mut ay, mut az] = [-g[0], -g[1], -g[2]].map(A::splat);
    for (k, joint) in joints.iter().enumerate() {
        // Rx(α)ᵀ, then Rz(θ)ᵀ
        (ay, az) = rot_x_t(&joint.dh, (ay, az));
        let (ct, st) = (cos[k], sin[k]);
        (ax, ay) = (ct * ax + st * ay, ct * ay - st * ax);
        accelerations[6 * k..6 * k + 3].copy_from_slice(&[ax, ay, az]);
    }
    // the composite mass is the model's; the first moment turns with the links
    let z = T::zero();
    let (mut mass, [mut hx, mut hy, mut hz]) = (z, [A::splat(z); 3]);
    for k in (0..joints.len()).rev() {
        let joint = &joints[k];
        let body = &joint.dh.body;
        mass += body.mass;
        (hx, hy, hz) = (
            hx + A::splat(body.first_moment.x),
            hy + A::splat(body.first_moment.y),
            hz + A::splat(body.first_moment.z),
        );
        let a = &accelerations[6 * k..6 * k + 3];
        tau[k] = match joint.kind {
            JointKind::Revolute => hx * a[1] - hy * a[0],
            JointKind::Prismatic => A::splat(mass) * a[2],
        };
        if k > 0 {
            // into link k − 1's frame: Tz(d), Rz(θ), Tx(a), Rx(α), as `wrench_up`
            let dh = &joint.dh;
            let (ct, st) = (cos[k], sin[k]);
            hz = hz + A::splat(mass) * dd[k];
            (hx, hy) = (ct * hx - st * hy, st * hx + ct * hy);
            hx = hx + A::splat(mass * dh.a);
            (hy, hz) = rot_x(dh, (hy, hz));
        }
    }
}

/// `I a + v ×* (I v)` for a body of mass `m`, first moment `h` and rotational inertia `I_o`
/// about the frame origin: `I m = [m v − h × ω; I_o ω + h × v]` for `m = [v; ω]`, and
/// `v ×* [p; L] = [ω × p; ω × L + v × p]`: the body term of the RNEA, for one state (`T`)
/// or four ([`Lanes4`]).
///
/// Two codings of the same sums in the same order (the batch tests check they give the
/// same bits): one state keeps the closures, the code LLVM schedules best (rewritten without
/// them, single-call RNEA ran 1.09–1.10 × slower, A/B on the three arms, with fewer
/// instructions); four states use none, as a closure that is not inlined into the AVX2 copy
/// of the batch kernel passes its lanes through memory, and a closure cannot be forced
/// inline (with them, the batch ran 5 × slower than single calls).
pub(crate) trait BodyWrench<T: Real>: Num<T> {
    /// `I a + v ×* (I v)` for `body`.
    fn body_wrench(body: &OriginInertia<T>, v: &[Self; 6], a: &[Self; 6]) -> [Self; 6];
}

impl<T: Real> BodyWrench<T> for T {
    #[inline(always)]
    fn body_wrench(body: &OriginInertia<T>, v: &[T; 6], a: &[T; 6]) -> [T; 6] {
        let mass = body.mass;
        let (h, r) = (&body.first_moment, &body.rotational);
        let cross = |x: [T; 3], y: [T; 3]| {
            [
                x[1] * y[2] - x[2] * y[1],
                x[2] * y[0] - x[0] * y[2],
                x[0] * y[1] - x[1] * y[0],
            ]
        };
        let h = [h.x, h.y, h.z];
        let times = |m: &[T; 6]| -> ([T; 3], [T; 3]) {
            let (lin, ang) = ([m[0], m[1], m[2]], [m[3], m[4], m[5]]);
            let (hw, hv) = (cross(h, ang), cross(h, lin));
            let p = [
                mass * lin[0] - hw[0],
                mass * lin[1] - hw[1],
                mass * lin[2] - hw[2],
            ];
            let l: [T; 3] = core::array::from_fn(|i| {
                r[(i, 0)] * ang[0] + r[(i, 1)] * ang[1] + r[(i, 2)] * ang[2] + hv[i]
            });
            (p, l)
        };
        let (ia_f, ia_n) = times(a);
        let (p, l) = times(v);
        let (lin, ang) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
        let (wp, wl, vp) = (cross(ang, p), cross(ang, l), cross(lin, p));
        [
            ia_f[0] + wp[0],
            ia_f[1] + wp[1],
            ia_f[2] + wp[2],
            ia_n[0] + wl[0] + vp[0],
            ia_n[1] + wl[1] + vp[1],
            ia_n[2] + wl[2] + vp[2],
        ]
    }
}

impl<W: Lanes4> BodyWrench<f64> for W {
    #[inline(always)]
    fn body_wrench(body: &OriginInertia<f64>, v: &[W; 6], a: &[W; 6]) -> [W; 6] {
        let mass = W::splat(body.mass);
        let h = &body.first_moment;
        let h = [W::splat(h.x), W::splat(h.y), W::splat(h.z)];
        let (ia_f, ia_n) = inertia_times(mass, h, &body.rotational, a);
        let (p, l) = inertia_times(mass, h, &body.rotational, v);
        let (lin, ang) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
        let (wp, wl, vp) = (cross(ang, p), cross(ang, l), cross(lin, p));
        [
            ia_f[0] + wp[0],
            ia_f[1] + wp[1],
            ia_f[2] + wp[2],
            ia_n[0] + wl[0] + vp[0],
            ia_n[1] + wl[1] + vp[1],
            ia_n[2] + wl[2] + vp[2],
        ]
    }
}

/// `I m = [m v − h × ω; I_o ω + h × v]` for a motion `m = [v; ω]` (four states).
#[inline(always)]
fn inertia_times<W: Lanes4>(
    mass: W,
    h: [W; 3],
    r: &nalgebra::Matrix3<f64>,
    m: &[W; 6],
) -> ([W; 3], [W; 3]) {
    let (lin, ang) = ([m[0], m[1], m[2]], [m[3], m[4], m[5]]);
    let (hw, hv) = (cross(h, ang), cross(h, lin));
    let p = [
        mass * lin[0] - hw[0],
        mass * lin[1] - hw[1],
        mass * lin[2] - hw[2],
    ];
    let l = [
        W::splat(r[(0, 0)]) * ang[0]
            + W::splat(r[(0, 1)]) * ang[1]
            + W::splat(r[(0, 2)]) * ang[2]
            + hv[0],
        W::splat(r[(1, 0)]) * ang[0]
            + W::splat(r[(1, 1)]) * ang[1]
            + W::splat(r[(1, 2)]) * ang[2]
            + hv[1],
        W::splat(r[(2, 0)]) * ang[0]
            + W::splat(r[(2, 1)]) * ang[1]
            + W::splat(r[(2, 2)]) * ang[2]
            + hv[2],
    ];
    (p, l)
}

/// `x × y` (four states).
#[inline(always)]
fn cross<W: Lanes4>(x: [W; 3], y: [W; 3]) -> [W; 3] {
    [
        x[1] * y[2] - x[2] * y[1],
        x[2] * y[0] - x[0] * y[2],
        x[0] * y[1] - x[1] * y[0],
    ]
}

/// Whether [`rnea_dh_unchecked`] serves the call: the model has DH frames and no external
/// wrench is given.
fn dh_serves<T: Real, S: Storage>(model: &Model<T, S>, f_ext: &[ExternalWrench<T>]) -> bool {
    f_ext.is_empty() && model.has_dh_frames()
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
/// Writes `ws.rnea.tau` and returns it (the wrenches each joint transmits:
/// [`joint_reaction_wrenches`]).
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
    if dh_serves(model, f_ext) {
        let tau = ws.rnea.tau.as_mut_slice();
        rnea_dh_unchecked(model, &mut ws.crba, tau, q, Some(qd), Some(qdd));
    } else {
        rnea_unchecked(
            model,
            &mut ws.kin,
            &mut ws.rnea,
            q,
            Some(qd),
            Some(qdd),
            f_ext,
        )?;
    }
    Ok(&ws.rnea.tau)
}

/// Generalized gravity `g(q) = ID(q, 0, 0)` (Pinocchio's `computeGeneralizedGravity`): the
/// weights of the subtrees (module docs), in the links' DH frames when the model has them.
#[doc(alias = "computeGeneralizedGravity")]
pub fn gravity_torques<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Vector<T>> {
    check_state(model, ws, q)?;
    if model.has_dh_frames() {
        gravity_dh_unchecked(model, &mut ws.crba, ws.rnea.tau.as_mut_slice(), q);
    } else {
        gravity_unchecked(model, &mut ws.kin, &mut ws.rnea, q);
    }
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
    if dh_serves(model, &[]) {
        let tau = ws.rnea.tau.as_mut_slice();
        rnea_dh_unchecked(model, &mut ws.crba, tau, q, Some(qd), None);
    } else {
        rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, q, Some(qd), None, &[])?;
    }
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
/// force and moment, what biomechanics calls joint reaction forces) in the motion
/// `(q, q̇, q̈)` under `f_ext`, by the RNEA in joint frames (`ws.rnea.f`, with the poses in
/// `ws.kin`; `ws.rnea.tau` gets τ), written to `out[k]` for joint `k + 1`:
/// - [`Reference::Local`]: in the joint frame, moment about the joint origin (`data.f`);
/// - [`Reference::LocalWorldAligned`]: base axes, moment about the joint origin;
/// - [`Reference::World`]: base axes, moment about the base origin.
#[allow(clippy::too_many_arguments)]
pub fn joint_reaction_wrenches<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    f_ext: &[ExternalWrench<T>],
    reference: Reference,
    out: &mut [Force<T>],
) -> Result<()> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    check_vector("qdd", qdd, n)?;
    if out.len() != n {
        return Err(crate::Error::DimensionMismatch {
            argument: "out",
            expected: model.dof(),
            got: out.len(),
        });
    }
    rnea_unchecked(
        model,
        &mut ws.kin,
        &mut ws.rnea,
        q,
        Some(qd),
        Some(qdd),
        f_ext,
    )?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::models_with_random_chains;
    use crate::rng::SplitMix64;

    /// The DH-frame RNEA against the joint-frame RNEA (an independent formulation: general
    /// joint placements and axes, poses from forward kinematics), with and without q̇ and
    /// q̈, under a gravity that is not along an axis, with armature.
    #[test]
    fn dh_frames_give_the_torques_of_the_joint_frame_recursion() {
        let mut rng = SplitMix64::new(11);
        let (mut models, built_in) = models_with_random_chains(&mut rng, 300);
        let mut with_dh = 0;
        for (index, model) in models.iter_mut().enumerate() {
            model
                .set_gravity(nalgebra::Vector3::new(1.5, -2.0, -9.0))
                .unwrap();
            for k in 0..model.dof() {
                let d = crate::model::JointDynamics {
                    armature: 0.01 * (k + 1) as f64,
                    ..Default::default()
                };
                model.set_joint_dynamics(k, d).unwrap();
            }
            let model = &*model;
            let n = model.dof();
            let mut ws = Workspace::new(model);
            let dh = dh_serves(model, &[]);
            with_dh += usize::from(dh);
            assert!(dh || index >= built_in, "{}: no DH frames", model.name());
            for _ in 0..5 {
                let mut draw =
                    || -> alloc::vec::Vec<f64> { (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect() };
                let (q, qd, qdd) = (draw(), draw(), draw());
                let zero = alloc::vec![0.0; n];
                for (v, a) in [(&qd, &qdd), (&qd, &zero), (&zero, &qdd), (&zero, &zero)] {
                    let fast = rnea(model, &mut ws, &q, v, a, &[]).unwrap().clone();
                    let h = nonlinear_effects(model, &mut ws, &q, v).unwrap().clone();
                    rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, &q, Some(v), Some(a), &[])
                        .unwrap();
                    let reference = ws.rnea.tau.clone();
                    let err = (&fast - &reference).amax() / (1.0 + reference.amax());
                    assert!(err <= 1e-12, "{} ({n} joints): {err:e}", model.name());
                    rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, &q, Some(v), None, &[])
                        .unwrap();
                    let err = (&h - &ws.rnea.tau).amax() / (1.0 + ws.rnea.tau.amax());
                    assert!(err <= 1e-12, "{} h ({n} joints): {err:e}", model.name());
                }
                // g(q) by the subtrees' weights in the DH frames, against the same in WORLD
                let g = gravity_torques(model, &mut ws, &q).unwrap().clone();
                gravity_unchecked(model, &mut ws.kin, &mut ws.rnea, &q);
                let err = (&g - &ws.rnea.tau).amax() / (1.0 + ws.rnea.tau.amax());
                assert!(err <= 1e-12, "{} g ({n} joints): {err:e}", model.name());
            }
        }
        assert!(
            with_dh >= models.len() * 9 / 10,
            "{with_dh} of {}",
            models.len()
        );
    }
}
