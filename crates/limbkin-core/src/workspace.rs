//! [`Workspace`]: every buffer an algorithm writes (Pinocchio's `Data`).

use crate::model::frame::FrameId;
use crate::model::Model;
use crate::spatial::{force::Force, inertia::Inertia, motion::Motion, se3::SE3};
use crate::Real;
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Dyn, Matrix6, Matrix6xX, U6};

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

    /// `v[i]`: spatial velocity of body `i` in its own frame (LOCAL).
    pub v: Vec<Motion<T>>,
    /// `a[i]`: spatial acceleration of body `i` in its own frame; `a[0] = -gravity`
    /// (Featherstone's trick: gravity as an acceleration of the base).
    pub a: Vec<Motion<T>>,
    /// `f[i]`: after RNEA, the wrench joint `i` transmits from body `i-1` to body `i`,
    /// in frame `i` at its origin (Pinocchio's `data.f`); `f[0]`: wrench on the base.
    pub f: Vec<Force<T>>,
    /// External wrenches per body in the body's frame (scratch for the algorithms).
    pub f_ext: Vec<Force<T>>,
    /// Joint torques from the last RNEA / gravity / static computation.
    pub tau: DVector<T>,
    /// Joint accelerations from the last forward dynamics.
    pub qdd: DVector<T>,
    /// Mass matrix `M(q)` (full, symmetric) from CRBA.
    pub mass_matrix: DMatrix<T>,
    /// `M(q)⁻¹` (full, symmetric).
    pub minv: DMatrix<T>,
    /// Coriolis matrix `C(q, q̇)` (Christoffel-consistent).
    pub coriolis: DMatrix<T>,
    /// Composite rigid-body inertias (CRBA), body frames.
    pub ycrb: Vec<Inertia<T>>,
    /// Articulated-body inertias (ABA), body frames.
    pub ia: Vec<Matrix6<T>>,
    /// Articulated bias forces (ABA), body frames.
    pub pa: Vec<Force<T>>,
    /// `U_i = IA_i S_i` (ABA), body frames.
    pub u_force: Vec<Force<T>>,
    /// `D_i = S_iᵀ U_i` (+ armature).
    pub d: DVector<T>,
    /// `u_i = τ_i - S_iᵀ pA_i`.
    pub u: DVector<T>,
    /// Velocity-product accelerations `c_i = v_i × S_i q̇_i` (ABA).
    pub c: Vec<Motion<T>>,
    /// Scratch (6 × dof): `U_i` in base axes (M⁻¹).
    pub(crate) u_world: Matrix6xX<T>,
    /// Scratch (6 × dof): forces propagated towards the base (M⁻¹ backward pass).
    pub(crate) f_cols: Matrix6xX<T>,
    /// Scratch (6 × dof): accelerations propagated to the tip (M⁻¹ forward pass).
    pub(crate) p_cols: Matrix6xX<T>,
    /// Scratch (dof): a second torque vector.
    pub(crate) tmp: DVector<T>,
    /// Scratch (dof): a third torque vector.
    pub(crate) tmp2: DVector<T>,
    /// Integrator state and stage buffers (simulation).
    pub(crate) sim: Vec<DVector<T>>,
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
            v: vec![Motion::zero(); n + 1],
            a: vec![Motion::zero(); n + 1],
            f: vec![Force::zero(); n + 1],
            f_ext: vec![Force::zero(); n + 1],
            tau: DVector::zeros(n),
            qdd: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            minv: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            ycrb: vec![Inertia::zero(); n + 1],
            ia: vec![Matrix6::zeros(); n + 1],
            pa: vec![Force::zero(); n + 1],
            u_force: vec![Force::zero(); n + 1],
            d: DVector::zeros(n),
            u: DVector::zeros(n),
            c: vec![Motion::zero(); n + 1],
            u_world: zeros(),
            f_cols: zeros(),
            p_cols: zeros(),
            tmp: DVector::zeros(n),
            tmp2: DVector::zeros(n),
            sim: vec![DVector::zeros(n); crate::algo::simulate::SIMULATION_BUFFERS],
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
