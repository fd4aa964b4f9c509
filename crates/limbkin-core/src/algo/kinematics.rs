//! Forward kinematics: `T_0^N = T_0^1 T_1^2 … T_{N-1}^N` (lecture notes, "Forward kinematic analysis").

use super::dh_steps::dh_chain_at;
use crate::error::{check_state, Result};
use crate::model::frame::FrameId;
use crate::model::Model;
use crate::spatial::se3::SE3;
use crate::spatial::sincos::sin_cos_slice;
use crate::storage::Storage;
use crate::workspace::{CrbaData, KinematicsData, Workspace};
use crate::Real;

/// Fills `ws.kin.li_m_i` and `ws.kin.o_m_i`: `li_m_i = placement_i · X_J(q_i)`,
/// `o_m_i = o_m_{i-1} · li_m_i`. Errors on a wrong length or non-finite `q`.
///
/// # Example
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, algo::kinematics::forward_kinematics};
/// let model: Model<f64> = Model::from_dh(&[DhJoint::revolute(1.0, 0.0, 0.0, 0.0)],
///     DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// forward_kinematics(&model, &mut ws, &[core::f64::consts::FRAC_PI_2]).unwrap();
/// assert!((ws.tip_placement(&model).translation.y - 1.0).abs() < 1e-15);
/// assert!(forward_kinematics(&model, &mut ws, &[f64::NAN]).is_err());
/// ```
#[doc(alias = "forwardKinematics")]
pub fn forward_kinematics<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
) -> Result<()> {
    check_state(model, ws, q)?;
    forward_kinematics_unchecked(model, &mut ws.kin, q);
    Ok(())
}

/// Joints per chunk of `sin_cos` evaluations in [`forward_kinematics_unchecked`].
const CHUNK: usize = 8;

/// [`forward_kinematics`] without the input checks (the caller has checked `q`).
#[inline]
pub(crate) fn forward_kinematics_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    q: &[T],
) -> SE3<T> {
    // sin and cos of a chunk of joints first, then the chunk's products: a call inside
    // the product loop would spill the running pose around it (every vector register is
    // caller-saved) and put that on the joint-to-joint dependency chain (UR5 FK: 117 → 89 ns)
    let mut o_m_i = kin.o_m_i[0];
    let joints = model.joints();
    for (k, (chunk, q)) in joints.chunks(CHUNK).zip(q.chunks(CHUNK)).enumerate() {
        let (mut sin, mut cos) = ([T::zero(); CHUNK], [T::zero(); CHUNK]);
        sin_cos_slice(q, &mut sin, &mut cos);
        for (l, joint) in chunk.iter().enumerate() {
            let i = k * CHUNK + l;
            let li_m_i = joint.joint_placement_sin_cos(q[l], sin[l], cos[l]);
            o_m_i = o_m_i.compose(&li_m_i);
            kin.o_m_i[i + 1] = o_m_i;
            kin.li_m_i[i + 1] = li_m_i;
        }
    }
    o_m_i
}

/// Fills `ws.kin.o_m_f` for every frame from the last forward kinematics.
#[doc(alias = "updateFramePlacements")]
pub fn update_frame_placements<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
) -> Result<()> {
    crate::error::check_workspace(model, ws)?;
    let kin = &mut ws.kin;
    for (f, frame) in model.frames().iter().enumerate() {
        kin.o_m_f[f] = kin.o_m_i[frame.parent].compose(&frame.placement);
    }
    Ok(())
}

/// Forward kinematics, then the pose of one frame in the base frame. With the model's DH
/// frames (`model::dh_frames`, the usual case) the chain runs in those and only
/// `ws.kin.o_m_f[frame]` is written; the joint poses of `ws.kin` are [`forward_kinematics`]'s.
///
/// # Example
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, algo::kinematics::frame_placement};
/// let model: Model<f64> = Model::from_dh(&[DhJoint::revolute(1.0, 0.0, 0.0, 0.0)],
///     DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let tip = frame_placement(&model, &mut ws, &[0.0], model.tip()).unwrap();
/// assert_eq!(tip.translation.x, 1.0);
/// ```
#[doc(alias = "updateFramePlacement")]
pub fn frame_placement<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
) -> Result<SE3<T>> {
    let f = model.frame(frame)?;
    check_state(model, ws, q)?;
    if f.parent > 0 && model.has_dh_frames() {
        // the chain in the links' DH frames (two column mixes and two shifts per joint),
        // then the frame from the last DH frame: F_n · ((J_n in F_n) · placement)
        let pose =
            dh_pose_unchecked(model, &mut ws.crba, q, f.parent).compose(model.frame_in_dh(frame));
        ws.kin.o_m_f[frame.0] = pose;
        return Ok(pose);
    }
    let last = forward_kinematics_unchecked(model, &mut ws.kin, q);
    // the last joint's pose from registers (the tool frame hangs there), not reloaded
    let parent = if f.parent == model.dof() {
        last
    } else {
        ws.kin.o_m_i[f.parent]
    };
    let pose = parent.compose(&f.placement);
    ws.kin.o_m_f[frame.0] = pose;
    Ok(pose)
}

/// `F_upto`, the DH frame of link `upto` (`1..=dof`), in the base frame at checked `q`
/// (`dh_steps::dh_chain`; `ws`: the DH scratch, for the links' angles).
pub(crate) fn dh_pose_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut CrbaData<T, S>,
    q: &[T],
    upto: usize,
) -> SE3<T> {
    let joints = &model.joints()[..upto];
    let scratch = (&mut ws.dh_cos, &mut ws.dh_sin, &mut ws.dh_d);
    let (r, p) = dh_chain_at(joints, q, scratch, |_, _, _| {});
    SE3::new(
        nalgebra::Matrix3::from_fn(|i, c| r[c][i]),
        nalgebra::Vector3::new(p[0], p[1], p[2]),
    )
}

/// Forward kinematics and every frame's pose (`ws.kin.o_m_i`, `ws.kin.o_m_f`).
pub fn forward_kinematics_all_frames<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
) -> Result<()> {
    forward_kinematics(model, ws, q)?;
    update_frame_placements(model, ws)
}
