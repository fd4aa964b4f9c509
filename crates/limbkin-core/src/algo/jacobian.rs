//! Jacobians of a frame and their time derivatives, in the three Pinocchio references.
//!
//! Column `i` of the WORLD Jacobian is the joint's motion subspace seen from the base:
//! `J_i = oX_i S_i`, i.e. `[p_i × ω_i; ω_i]` with `ω_i = R_i a_i` for a revolute joint and
//! `[R_i a_i; 0]` for a prismatic one. Moving the reference point to the frame origin `o_n`
//! gives the lecture's geometric Jacobian (LOCAL_WORLD_ALIGNED):
//! `J_i = [z_{i-1} × (o_n − o_{i-1}); z_{i-1}]` (revolute), `[z_{i-1}; 0]` (prismatic)
//! (lecture notes, "The linear velocity Jacobian"; Siciliano et al. 2009, eq. 3.30).

use crate::error::{check_state, check_vector, Error, Result};
use crate::model::frame::FrameId;
use crate::model::joint::JointKind;
use crate::model::{Model, Reference};
use crate::spatial::{motion::Motion, rotation::matrix_to_rpy, se3::SE3};
use crate::storage::{JacobianBuf, Storage};
use crate::workspace::{JacobianData, KinematicsData, Workspace};
use crate::Real;
use nalgebra::Vector3;

use super::dh_steps::dh_chain_at;
use super::kinematics::forward_kinematics_unchecked;

/// `|cos(pitch)|` below this makes the roll-pitch-yaw rate map singular.
const RPY_SINGULARITY: f64 = 1e-9;

/// Writes twist `m` as column `i` of a 6 × n matrix.
#[inline]
pub(crate) fn set_column<T: Real, J: JacobianBuf<T>>(j: &mut J, i: usize, m: &Motion<T>) {
    // one bounds check for the column (column-major, 6 entries each)
    let c = &mut j.as_mut_slice()[6 * i..6 * i + 6];
    c[0] = m.linear.x;
    c[1] = m.linear.y;
    c[2] = m.linear.z;
    c[3] = m.angular.x;
    c[4] = m.angular.y;
    c[5] = m.angular.z;
}

/// Column `i` of a 6 × n matrix as a twist.
#[inline]
pub(crate) fn column<T: Real, J: JacobianBuf<T>>(j: &J, i: usize) -> Motion<T> {
    let c = &j.as_slice()[6 * i..6 * i + 6];
    Motion::new(
        Vector3::new(c[0], c[1], c[2]),
        Vector3::new(c[3], c[4], c[5]),
    )
}

/// WORLD columns `oX_i S_i` of joints `1..=upto` from `kin.o_m_i` (after forward kinematics).
#[inline]
pub(crate) fn world_columns<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &KinematicsData<T, S>,
    jac: &mut JacobianData<T, S>,
    upto: usize,
) {
    for (i, joint) in model.joints()[..upto].iter().enumerate() {
        let s = joint.motion_subspace_in(&kin.o_m_i[i + 1]);
        set_column(&mut jac.world_jacobian, i, &s);
    }
}

/// Zeroes columns `from..` of a 6 × n matrix.
#[inline]
fn zero_columns<T: Real, J: JacobianBuf<T>>(j: &mut J, from: usize) {
    let mut v = j.view_mut();
    let n = v.ncols();
    v.columns_mut(from, n - from).fill(T::zero());
}

/// Expresses a WORLD twist `m` (rigidly attached to frame `o_m_f`) in `reference`.
#[inline]
fn express<T: Real>(o_m_f: &SE3<T>, m: &Motion<T>, reference: Reference) -> Motion<T> {
    match reference {
        Reference::World => *m,
        Reference::LocalWorldAligned => {
            Motion::new(m.linear - o_m_f.translation.cross(&m.angular), m.angular)
        }
        Reference::Local => o_m_f.act_inv_motion(m),
    }
}

/// Fills `ws.world_jacobian` with the WORLD Jacobian columns `oX_i S_i` of every joint
/// (Pinocchio's `computeJointJacobians`).
#[doc(alias = "computeJointJacobians")]
pub fn joint_jacobians<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
) -> Result<()> {
    check_state(model, ws, q)?;
    forward_kinematics_unchecked(model, &mut ws.kin, q);
    world_columns(model, &ws.kin, &mut ws.jac, model.dof());
    Ok(())
}

/// The 6 × dof Jacobian of `frame` in `reference`, rows `[vx vy vz ωx ωy ωz]`; columns
/// of joints that do not move the frame are zero. Writes `ws.jac.jacobian` (and the frame's
/// pose `ws.kin.o_m_f[frame]`, the WORLD columns `ws.jac.world_jacobian`) and returns it.
/// With the model's DH frames (the usual case) the poses come from the chain in those
/// (`z` is the joint axis, the origin on it), and the joint poses of `ws.kin` are not
/// written.
///
/// # Example: the lecture's planar 2R arm, `l1 = l2 = 1`, at `q = (0, 0)`
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference, algo::jacobian::frame_jacobian};
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let j = frame_jacobian(&model, &mut ws, &[0.0, 0.0], model.tip(), Reference::LocalWorldAligned).unwrap();
/// // columns (-l1 s1 - l2 s12, l1 c1 + l2 c12, 1) and (-l2 s12, l2 c12, 1)
/// assert_eq!((j[(1, 0)], j[(1, 1)], j[(5, 0)], j[(5, 1)]), (2.0, 1.0, 1.0, 1.0));
/// ```
#[doc(alias = "getFrameJacobian")]
pub fn frame_jacobian<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
) -> Result<&'w S::Jacobian<T>> {
    model.frame(frame)?;
    check_state(model, ws, q)?;
    frame_jacobian_checked(model, ws, q, frame, reference);
    Ok(&ws.jac.jacobian)
}

/// [`frame_jacobian`] on checked inputs (a valid `frame`, a finite `q` of the model's
/// length): into `ws.jac.jacobian`, and the frame's pose into `ws.kin.o_m_f[frame]`; with
/// the model's DH frames, the joint poses of `ws.kin` are not written.
#[inline(always)]
pub(crate) fn frame_jacobian_checked<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
) {
    let parent = model.frames()[frame.0].parent;
    let o_m_f = columns_and_pose(model, ws, q, frame);
    let jac = &mut ws.jac;
    for i in 0..parent {
        let m = express(&o_m_f, &column(&jac.world_jacobian, i), reference);
        set_column(&mut jac.jacobian, i, &m);
    }
    zero_columns(&mut jac.jacobian, parent);
}

/// The pose of a frame from the DH chain's last link (`R` by columns `r`, origin `p`) and
/// the frame's placement in that link's DH frame ([`Model::frame_in_dh`]): `F_k · (f in F_k)`.
#[inline(always)]
fn pose_from_chain<T: Real>(r: &[[T; 3]; 3], p: &[T; 3], frame_in_dh: &SE3<T>) -> SE3<T> {
    let last = SE3::new(
        nalgebra::Matrix3::from_fn(|i, c| r[c][i]),
        Vector3::new(p[0], p[1], p[2]),
    );
    last.compose(frame_in_dh)
}

/// [`frame_jacobian`] written into `out` row-major (C order: entry `(r, c)` at
/// `r · dof + c`, numpy's layout; `out` has `6 · dof` entries), returning the frame's pose
/// (also in `ws.kin.o_m_f[frame]`).
///
/// With the model's DH frames and [`Reference::LocalWorldAligned`] — the lecture's
/// `J_k = [z_k × (o_n − o_k); z_k]` (revolute), `[z_k; 0]` (prismatic) — the rows come
/// straight from the DH chain with no 6 × dof matrix in between: the chain writes each
/// joint's `o_k` and `z_k` (origin and axis of its DH frame, in base axes) into its column,
/// and once the frame's origin `o_n` is known a second pass turns the linear part into
/// `(o_k − o_n) × z_k`. Otherwise it is [`frame_jacobian`], transposed into `out`. The two
/// agree to rounding (`(o_k − o_n) × z_k` against `o_k × z_k − o_n × z_k`).
///
/// # Example: the lecture's planar 2R arm, `l1 = l2 = 1`, at `q = (0, 0)`
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference};
/// use limbkin_core::algo::jacobian::frame_jacobian_row_major;
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let mut j = [0.0; 12];
/// let pose = frame_jacobian_row_major(&model, &mut ws, &[0.0, 0.0], model.tip(),
///     Reference::LocalWorldAligned, &mut j).unwrap();
/// assert_eq!(pose.translation.x, 2.0);
/// // rows vy = (l1 c1 + l2 c12, l2 c12) and ωz = (1, 1)
/// assert_eq!((j[2], j[3], j[10], j[11]), (2.0, 1.0, 1.0, 1.0));
/// ```
pub fn frame_jacobian_row_major<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
    out: &mut [T],
) -> Result<&'w SE3<T>> {
    let f = model.frame(frame)?;
    check_state(model, ws, q)?;
    let n = model.dof();
    if out.len() != 6 * n {
        return Err(Error::DimensionMismatch {
            argument: "out",
            expected: 6 * n,
            got: out.len(),
        });
    }
    let parent = f.parent;
    if parent == 0 || !model.has_dh_frames() || reference != Reference::LocalWorldAligned {
        frame_jacobian_checked(model, ws, q, frame, reference);
        let j = ws.jac.jacobian.as_slice();
        for (c, column) in j[..6 * n].chunks_exact(6).enumerate() {
            for (r, &x) in column.iter().enumerate() {
                out[r * n + c] = x;
            }
        }
        return Ok(&ws.kin.o_m_f[frame.0]);
    }
    let joints = &model.joints()[..parent];
    let (rows, rest) = out.split_at_mut(3 * n);
    let (vx, rows) = rows.split_at_mut(n);
    let (vy, vz) = rows.split_at_mut(n);
    let (wx, rest) = rest.split_at_mut(n);
    let (wy, wz) = rest.split_at_mut(n);
    let crba = &mut ws.crba;
    let scratch = (&mut crba.dh_cos, &mut crba.dh_sin, &mut crba.dh_d);
    let (r, p) = dh_chain_at(joints, q, scratch, |k, r, o| {
        (vx[k], vy[k], vz[k]) = (o[0], o[1], o[2]);
        (wx[k], wy[k], wz[k]) = (r[2][0], r[2][1], r[2][2]);
    });
    let pose = pose_from_chain(&r, &p, model.frame_in_dh(frame));
    let o_n = pose.translation;
    for (k, joint) in joints.iter().enumerate() {
        let z = Vector3::new(wx[k], wy[k], wz[k]);
        let v = match joint.kind {
            JointKind::Revolute => (Vector3::new(vx[k], vy[k], vz[k]) - o_n).cross(&z),
            JointKind::Prismatic => {
                (wx[k], wy[k], wz[k]) = (T::zero(), T::zero(), T::zero());
                z
            }
        };
        (vx[k], vy[k], vz[k]) = (v.x, v.y, v.z);
    }
    for row in [vx, vy, vz, wx, wy, wz] {
        row[parent..].fill(T::zero());
    }
    ws.kin.o_m_f[frame.0] = pose;
    Ok(&ws.kin.o_m_f[frame.0])
}

/// The WORLD columns of the joints that move `frame` (into `ws.jac.world_jacobian`) and
/// the frame's pose (also into `ws.kin.o_m_f[frame]`), on checked inputs. With the model's
/// DH frames, from the chain in those: joint `k`'s column is `[o_k × z_k; z_k]` (revolute)
/// or `[z_k; 0]` (prismatic) from `F_k`'s origin and `z` axis, the joint poses of `ws.kin`
/// are not written; otherwise from forward kinematics.
#[inline(always)]
fn columns_and_pose<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
) -> SE3<T> {
    let f = &model.frames()[frame.0];
    let parent = f.parent;
    let o_m_f = if parent > 0 && model.has_dh_frames() {
        let joints = &model.joints()[..parent];
        let crba = &mut ws.crba;
        let scratch = (&mut crba.dh_cos, &mut crba.dh_sin, &mut crba.dh_d);
        let world = &mut ws.jac.world_jacobian;
        let (r, p) = dh_chain_at(joints, q, scratch, |k, r, o| {
            let z = Vector3::new(r[2][0], r[2][1], r[2][2]);
            let s = match joints[k].kind {
                JointKind::Revolute => Motion::new(Vector3::new(o[0], o[1], o[2]).cross(&z), z),
                JointKind::Prismatic => Motion::new(z, Vector3::zeros()),
            };
            set_column(world, k, &s);
        });
        pose_from_chain(&r, &p, model.frame_in_dh(frame))
    } else {
        forward_kinematics_unchecked(model, &mut ws.kin, q);
        world_columns(model, &ws.kin, &mut ws.jac, parent);
        ws.kin.o_m_i[parent].compose(&f.placement)
    };
    ws.kin.o_m_f[frame.0] = o_m_f;
    o_m_f
}

/// [`frame_jacobian`] on checked inputs, into `jac.jacobian` (and `kin.o_m_f[frame]`).
pub(crate) fn frame_jacobian_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    jac: &mut JacobianData<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
) {
    let f = &model.frames()[frame.0];
    let parent = f.parent;
    forward_kinematics_unchecked(model, kin, q);
    world_columns(model, kin, jac, parent);
    let o_m_f = kin.o_m_i[parent].compose(&f.placement);
    kin.o_m_f[frame.0] = o_m_f;
    for i in 0..parent {
        let m = express(&o_m_f, &column(&jac.world_jacobian, i), reference);
        set_column(&mut jac.jacobian, i, &m);
    }
    zero_columns(&mut jac.jacobian, parent);
}

/// The time derivative `J̇(q, q̇)` of [`frame_jacobian`] in the same `reference`.
/// Writes `ws.jac.jacobian_dot` (and `ws.jac.jacobian`, `ws.jac.ov`) and returns `J̇`.
///
/// WORLD: `J̇_i = ov_i × J_i` with `ov_i = Σ_{k≤i} J_k q̇_k` (Pinocchio's
/// `computeJointJacobiansTimeVariation`). LOCAL_WORLD_ALIGNED: `J = X(−o_n) J_world`, so
/// `J̇_lin = J̇w_lin − ȯ_n × Jw_ang − o_n × J̇w_ang`. LOCAL: `J = fXo J_world`, so
/// `J̇_i = fXo ((ov_i − ov_f) × J_i)`.
///
/// # Example
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference};
/// use limbkin_core::algo::jacobian::frame_jacobian_time_variation;
/// let model: Model<f64> = Model::from_dh(&[DhJoint::revolute(1.0, 0.0, 0.0, 0.0)],
///     DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// // d/dt (-sin q, cos q) = -(cos q, sin q) q̇
/// let jd = frame_jacobian_time_variation(&model, &mut ws, &[0.0], &[2.0], model.tip(),
///     Reference::LocalWorldAligned).unwrap();
/// assert!((jd[(0, 0)] + 2.0).abs() < 1e-15 && jd[(1, 0)].abs() < 1e-15);
/// ```
#[doc(alias = "getFrameJacobianTimeVariation")]
pub fn frame_jacobian_time_variation<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    frame: FrameId,
    reference: Reference,
) -> Result<&'w S::Jacobian<T>> {
    let parent = model.frame(frame)?.parent;
    check_state(model, ws, q)?;
    check_vector("qd", qd, model.dof())?;
    let o_m_f = columns_and_pose(model, ws, q, frame);
    let jac = &mut ws.jac;
    let mut ov = Motion::zero();
    for i in 0..parent {
        let j = column(&jac.world_jacobian, i);
        ov += j.scale(qd[i]);
        jac.ov[i + 1] = ov;
        set_column(&mut jac.world_jacobian_dot, i, &ov.cross_motion(&j));
    }
    let ov_f = jac.ov[parent];
    let p_f = o_m_f.translation;
    let p_f_dot = ov_f.linear + ov_f.angular.cross(&p_f);
    for i in 0..parent {
        let j = column(&jac.world_jacobian, i);
        let jd = column(&jac.world_jacobian_dot, i);
        let (jm, jdm) = match reference {
            Reference::World => (j, jd),
            Reference::LocalWorldAligned => (
                express(&o_m_f, &j, reference),
                Motion::new(
                    jd.linear - p_f_dot.cross(&j.angular) - p_f.cross(&jd.angular),
                    jd.angular,
                ),
            ),
            Reference::Local => (
                o_m_f.act_inv_motion(&j),
                o_m_f.act_inv_motion(&(jac.ov[i + 1] - ov_f).cross_motion(&j)),
            ),
        };
        set_column(&mut jac.jacobian, i, &jm);
        set_column(&mut jac.jacobian_dot, i, &jdm);
    }
    zero_columns(&mut jac.jacobian, parent);
    zero_columns(&mut jac.jacobian_dot, parent);
    Ok(&ws.jac.jacobian_dot)
}

/// The analytic Jacobian of `frame`: rows `[ẋ ẏ ż ṙoll ṗitch ẏaw]` per joint rate, the
/// position rows from LOCAL_WORLD_ALIGNED and the angle rows `E(rpy)⁻¹ J_ω` with
/// `R = Rz(yaw) Ry(pitch) Rx(roll)`. Errors with [`Error::Singular`] where
/// `cos(pitch) = 0` (the representation, not the arm, is singular there).
pub fn analytic_jacobian<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
) -> Result<&'w S::Jacobian<T>> {
    frame_jacobian(model, ws, q, frame, Reference::LocalWorldAligned)?;
    let (_, pitch, yaw) = matrix_to_rpy(&ws.kin.o_m_f[frame.0].rotation);
    let (sp, cp) = pitch.sin_cos();
    if cp.abs() < nalgebra::convert(RPY_SINGULARITY) {
        return Err(Error::Singular("roll-pitch-yaw rates at pitch = ±90°"));
    }
    let (sy, cy) = yaw.sin_cos();
    for mut c in ws.jac.jacobian.view_mut().column_iter_mut() {
        let (wx, wy, wz) = (c[3], c[4], c[5]);
        let roll_rate = (cy * wx + sy * wy) / cp;
        c[3] = roll_rate;
        c[4] = cy * wy - sy * wx;
        c[5] = wz + sp * roll_rate;
    }
    Ok(&ws.jac.jacobian)
}

/// The twist of `frame` in `reference`: `J(q) q̇`.
pub fn frame_velocity<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    frame: FrameId,
    reference: Reference,
) -> Result<Motion<T>> {
    check_vector("qd", qd, model.dof())?;
    let j = frame_jacobian(model, ws, q, frame, reference)?;
    let mut m = Motion::zero();
    for (i, qdi) in qd.iter().enumerate() {
        m += column(j, i).scale(*qdi);
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::models_with_random_chains;
    use crate::algo::kinematics::{forward_kinematics, frame_placement};
    use crate::rng::SplitMix64;

    /// The poses and Jacobians from the chain in DH frames against forward kinematics in
    /// the joint frames (general placements and axes: an independent formulation), for
    /// every frame of the built-in arms and of 300 random chains, in every reference; and
    /// J̇'s Jacobian is the Jacobian's, bit for bit.
    #[test]
    fn dh_frames_give_the_poses_and_jacobians_of_forward_kinematics() {
        let mut rng = SplitMix64::new(5);
        let (models, built_in) = models_with_random_chains(&mut rng, 300);
        let mut with_dh = 0;
        for (index, model) in models.iter().enumerate() {
            let n = model.dof();
            let mut ws = Workspace::new(model);
            let dh = model.joints().iter().all(|j| j.dh.valid);
            with_dh += usize::from(dh);
            assert!(dh || index >= built_in, "{}: no DH frames", model.name());
            for _ in 0..5 {
                let q: alloc::vec::Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
                let qd: alloc::vec::Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
                for f in 0..model.frames().len() {
                    let frame = FrameId(f);
                    let pose = frame_placement(model, &mut ws, &q, frame).unwrap();
                    forward_kinematics(model, &mut ws, &q).unwrap();
                    let want = ws.frame_placement(model, frame);
                    let err = (pose.rotation - want.rotation).amax()
                        + (pose.translation - want.translation).amax();
                    assert!(err <= 1e-12, "{} frame {f}: pose {err:e}", model.name());
                    for reference in [
                        Reference::Local,
                        Reference::LocalWorldAligned,
                        Reference::World,
                    ] {
                        let j = frame_jacobian(model, &mut ws, &q, frame, reference)
                            .unwrap()
                            .clone();
                        assert_eq!(ws.kin.o_m_f[f], pose, "{} frame {f}", model.name());
                        // row-major, straight from the chain for LWA: to rounding, and the
                        // pose bit for bit
                        let mut rows = alloc::vec![f64::NAN; 6 * n];
                        let p = *frame_jacobian_row_major(
                            model, &mut ws, &q, frame, reference, &mut rows,
                        )
                        .unwrap();
                        assert_eq!(p, pose, "{} frame {f}", model.name());
                        for r in 0..6 {
                            for c in 0..n {
                                let (got, want) = (rows[r * n + c], j[(r, c)]);
                                let exact = reference != Reference::LocalWorldAligned;
                                assert!(
                                    if exact {
                                        got == want
                                    } else {
                                        (got - want).abs() <= 1e-12
                                    },
                                    "{} frame {f} {reference:?} ({r}, {c}): {got} vs {want}",
                                    model.name()
                                );
                            }
                        }
                        frame_jacobian_unchecked(
                            model,
                            &mut ws.kin,
                            &mut ws.jac,
                            &q,
                            frame,
                            reference,
                        );
                        let err = (&j - &ws.jac.jacobian).amax();
                        assert!(
                            err <= 1e-12,
                            "{} frame {f} {reference:?}: {err:e}",
                            model.name()
                        );
                        frame_jacobian_time_variation(model, &mut ws, &q, &qd, frame, reference)
                            .unwrap();
                        assert_eq!(ws.jac.jacobian, j, "{} frame {f}", model.name());
                    }
                }
            }
        }
        assert!(
            with_dh >= models.len() * 9 / 10,
            "{with_dh} of {}",
            models.len()
        );
    }

    /// The row-major output's length is checked, and a frame on the base has a zero
    /// Jacobian.
    #[test]
    fn row_major_output_length_and_base_frame() {
        let model = crate::robots::by_name::<f64, crate::Heap>("ur5", &[])
            .expect("built in")
            .expect("a model");
        let mut ws = Workspace::new(&model);
        let q = [0.3; 6];
        let mut short = [0.0; 35];
        let err = frame_jacobian_row_major(
            &model,
            &mut ws,
            &q,
            model.tip(),
            Reference::LocalWorldAligned,
            &mut short,
        )
        .unwrap_err();
        assert!(matches!(
            err,
            Error::DimensionMismatch {
                argument: "out",
                expected: 36,
                got: 35
            }
        ));
        let base = FrameId(0);
        assert_eq!(model.frames()[0].parent, 0);
        let mut rows = [f64::NAN; 36];
        frame_jacobian_row_major(
            &model,
            &mut ws,
            &q,
            base,
            Reference::LocalWorldAligned,
            &mut rows,
        )
        .unwrap();
        assert!(rows.iter().all(|&x| x == 0.0));
    }
}
