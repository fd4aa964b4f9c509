//! [`Workspace`]: every buffer an algorithm writes (Pinocchio's `Data`).

use crate::model::frame::FrameId;
use crate::model::Model;
use crate::spatial::{motion::Motion, se3::SE3};
use crate::Real;
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{Dyn, Matrix6xX, U6};

/// Preallocated buffers for one model. Create it once (this allocates), then call the
/// algorithms as often as needed: they never allocate.
///
/// Index `0` of the per-joint buffers is the universe (the base); joint `i` is `1..=dof`.
#[derive(Clone, Debug)]
pub struct Workspace<T: Real> {
    /// `li_m_i[i]`: joint `i`'s frame in joint `i-1`'s frame at the current `q`
    /// (`li_m_i[0]` is the identity).
    #[doc(alias = "liMi")]
    pub li_m_i: Vec<SE3<T>>,
    /// `o_m_i[i]`: joint `i`'s frame in the base frame (`o_m_i[0]` is the identity).
    #[doc(alias = "oMi")]
    pub o_m_i: Vec<SE3<T>>,
    /// `o_m_f[f]`: frame `f` in the base frame, after [`update_frame_placements`](crate::algo::kinematics::update_frame_placements).
    #[doc(alias = "oMf")]
    pub o_m_f: Vec<SE3<T>>,
    /// `ov[i]`: spatial velocity of body `i` in base axes, at the base origin (WORLD).
    pub ov: Vec<Motion<T>>,
    /// Jacobian columns `oX_i S_i` of every joint, in WORLD (6 × dof).
    pub world_jacobian: Matrix6xX<T>,
    /// Their time derivatives `ov_i × (oX_i S_i)` (6 × dof).
    pub world_jacobian_dot: Matrix6xX<T>,
    /// The last frame Jacobian computed (6 × dof), rows `[vx vy vz ωx ωy ωz]`.
    pub jacobian: Matrix6xX<T>,
    /// The last frame Jacobian time derivative computed (6 × dof).
    pub jacobian_dot: Matrix6xX<T>,
}

impl<T: Real> Workspace<T> {
    /// Buffers sized for `model`.
    pub fn new(model: &Model<T>) -> Self {
        let n = model.dof();
        let zeros = || Matrix6xX::<T>::zeros_generic(U6, Dyn(n));
        Self {
            li_m_i: vec![SE3::identity(); n + 1],
            o_m_i: vec![SE3::identity(); n + 1],
            o_m_f: vec![SE3::identity(); model.frames().len()],
            ov: vec![Motion::zero(); n + 1],
            world_jacobian: zeros(),
            world_jacobian_dot: zeros(),
            jacobian: zeros(),
            jacobian_dot: zeros(),
        }
    }

    /// The number of joints this workspace was sized for.
    pub fn dof(&self) -> usize {
        self.o_m_i.len() - 1
    }

    /// Pose of frame `frame` in the base frame from the joint poses of the last
    /// [`forward_kinematics`](crate::algo::kinematics::forward_kinematics): `o_m_i[parent] · iMf`.
    #[inline]
    pub fn frame_placement(&self, model: &Model<T>, frame: FrameId) -> SE3<T> {
        let f = &model.frames()[frame.0];
        self.o_m_i[f.parent].compose(&f.placement)
    }

    /// Pose of the tool frame in the base frame (after forward kinematics).
    #[inline]
    pub fn tip_placement(&self, model: &Model<T>) -> SE3<T> {
        self.frame_placement(model, model.tip())
    }
}
