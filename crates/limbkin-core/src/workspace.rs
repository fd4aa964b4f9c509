//! [`Workspace`]: every buffer an algorithm writes (Pinocchio's `Data`), grouped by the
//! algorithm that owns it. Each field means one thing and is documented with its frame;
//! algorithms that need another group's result (ABA needs the poses) read it, and no
//! algorithm borrows another's scratch.
//!
//! Index `0` of the per-body lists is the universe (the base); joint `i` is `1..=dof`.

use crate::model::frame::FrameId;
use crate::model::Model;
use crate::spatial::{force::Force, motion::Motion, se3::SE3};
use crate::storage::{DefaultStorage, Element, JacobianBuf, List, MatrixBuf, Storage, VectorBuf};
use crate::Real;
use nalgebra::Matrix6;

/// `len` copies of `e`. A workspace is sized from a model of the same storage, so this
/// always fits; should it not, the lists stay empty and every algorithm refuses the
/// workspace with a typed error (no panic).
fn list<E: Element, L: List<E>>(len: usize, e: E) -> L {
    L::filled(len, e).unwrap_or_else(L::empty)
}

fn vector<T: Real, V: VectorBuf<T>>(n: usize) -> V {
    V::zeros(n).unwrap_or_else(|| V::zeros(0).expect("a zero-length vector always fits"))
}

fn matrix<T: Real, M: MatrixBuf<T>>(n: usize) -> M {
    M::zeros(n).unwrap_or_else(|| M::zeros(0).expect("a 0 × 0 matrix always fits"))
}

fn jacobian<T: Real, J: JacobianBuf<T>>(n: usize) -> J {
    J::zeros(n).unwrap_or_else(|| J::zeros(0).expect("a 6 × 0 matrix always fits"))
}

/// Poses and body motion: forward kinematics, and the body velocities and accelerations
/// of the last recursion that computed them (RNEA, ABA, energies).
#[derive(Clone, Debug)]
pub struct KinematicsData<T: Real, S: Storage> {
    /// `li_m_i[i]`: joint `i`'s frame in joint `i-1`'s frame at the current `q`
    /// (`li_m_i[0]` is the identity).
    #[doc(alias = "liMi")]
    pub li_m_i: S::Bodies<SE3<T>>,
    /// `o_m_i[i]`: joint `i`'s frame in the base frame (`o_m_i[0]` is the identity).
    #[doc(alias = "oMi")]
    pub o_m_i: S::Bodies<SE3<T>>,
    /// `o_m_f[f]`: frame `f` in the base frame, after
    /// [`update_frame_placements`](crate::algo::kinematics::update_frame_placements).
    #[doc(alias = "oMf")]
    pub o_m_f: S::Frames<SE3<T>>,
    /// `v[i]`: spatial velocity of body `i` in its own frame (LOCAL).
    pub v: S::Bodies<Motion<T>>,
    /// `a[i]`: spatial acceleration of body `i` in its own frame; `a[0] = -gravity`
    /// (Featherstone's trick: gravity as an acceleration of the base).
    pub a: S::Bodies<Motion<T>>,
}

/// Jacobians (WORLD joint columns, frame Jacobians) and their time derivatives.
#[derive(Clone, Debug)]
pub struct JacobianData<T: Real, S: Storage> {
    /// Jacobian columns `oX_i S_i` of every joint, in WORLD (6 × dof).
    pub world_jacobian: S::Jacobian<T>,
    /// Their time derivatives `ov_i × (oX_i S_i)` (6 × dof).
    pub world_jacobian_dot: S::Jacobian<T>,
    /// `ov[i]`: spatial velocity of body `i` in base axes, at the base origin (WORLD).
    pub ov: S::Bodies<Motion<T>>,
    /// The last frame Jacobian computed (6 × dof), rows `[vx vy vz ωx ωy ωz]`.
    pub jacobian: S::Jacobian<T>,
    /// The last frame Jacobian time derivative computed (6 × dof).
    pub jacobian_dot: S::Jacobian<T>,
}

/// Recursive Newton–Euler: wrenches and torques.
#[derive(Clone, Debug)]
pub struct RneaData<T: Real, S: Storage> {
    /// `f[i]`: after RNEA, the wrench joint `i` transmits from body `i-1` to body `i`,
    /// in frame `i` at its origin (Pinocchio's `data.f`); `f[0]`: wrench on the base.
    pub f: S::Bodies<Force<T>>,
    /// External wrenches per body in the body's frame, as RNEA applies them.
    pub f_ext: S::Bodies<Force<T>>,
    /// Joint torques from the last RNEA / gravity / static / Lagrange computation.
    pub tau: S::Vector<T>,
}

/// Composite rigid-body algorithm.
#[derive(Clone, Debug)]
pub struct CrbaData<T: Real, S: Storage> {
    /// Mass matrix `M(q)` (full, symmetric).
    pub mass_matrix: S::Matrix<T>,
    /// `cos θ_k`, `sin θ_k` and `d_k` of the links' DH transforms (the CRBA and the RNEA
    /// in DH frames).
    pub dh_cos: S::Vector<T>,
    /// See `dh_cos`.
    pub dh_sin: S::Vector<T>,
    /// See `dh_cos`.
    pub dh_d: S::Vector<T>,
    /// The columns `Ic_k S_k`, carried from link to link (the CRBA in DH frames); the
    /// bodies' wrenches between the two passes of the RNEA in DH frames.
    pub dh_wrench: S::Jacobian<T>,
    /// The links' DH frames `F_k` in the base frame (`M⁻¹` in DH frames).
    pub dh_pose: S::Joints<SE3<T>>,
}

/// Articulated-body algorithm, in WORLD (base axes, base origin; see `algo::aba`); in body
/// frames for `f32` (whose digits the lever arms of WORLD would cost), with `S_i` for
/// `J_i`.
#[derive(Clone, Debug)]
pub struct AbaData<T: Real, S: Storage> {
    /// Velocity-product accelerations `c_i = v_{i-1} × J_i q̇_i`, WORLD.
    pub c: S::Bodies<Motion<T>>,
    /// Articulated-body inertias `IA_i`, WORLD (at the base origin).
    pub ia: S::Bodies<Matrix6<T>>,
    /// Articulated bias forces `pA_i`, WORLD.
    pub pa: S::Bodies<Force<T>>,
    /// `U_i = IA_i J_i`, WORLD.
    pub u_force: S::Bodies<Force<T>>,
    /// The joints' WORLD columns `J_i = oX_i S_i`.
    pub j: S::Bodies<Motion<T>>,
    /// `D_i = J_iᵀ U_i` (+ armature), per joint.
    pub d: S::Vector<T>,
    /// `u_i = τ_i − J_iᵀ pA_i`, per joint.
    pub u: S::Vector<T>,
    /// Joint accelerations `q̈` of the last forward dynamics.
    pub qdd: S::Vector<T>,
    /// External wrenches per body in the body's frame, as ABA applies them.
    pub f_ext: S::Bodies<Force<T>>,
}

/// `M(q)⁻¹` by the articulated-body method.
#[derive(Clone, Debug)]
pub struct MinvData<T: Real, S: Storage> {
    /// `M(q)⁻¹` (full, symmetric).
    pub minv: S::Matrix<T>,
    /// `U_i` in base axes (6 × dof).
    pub u_world: S::Jacobian<T>,
    /// Forces propagated towards the base, in base axes (6 × dof, backward pass).
    pub f_cols: S::Jacobian<T>,
    /// Accelerations propagated to the tip, in base axes (6 × dof, forward pass).
    pub p_cols: S::Jacobian<T>,
}

/// The Coriolis matrix.
#[derive(Clone, Debug)]
pub struct CoriolisData<T: Real, S: Storage> {
    /// Coriolis matrix `C(q, q̇)` (Christoffel-consistent).
    pub coriolis: S::Matrix<T>,
}

/// The integrator's state and stages ([`simulate`](crate::algo::simulate::simulate)).
#[derive(Clone, Debug)]
pub struct IntegratorData<T: Real, S: Storage> {
    /// Position at the current step.
    pub q: S::Vector<T>,
    /// Velocity at the current step.
    pub qd: S::Vector<T>,
    /// Position at the current Runge–Kutta stage.
    pub q_stage: S::Vector<T>,
    /// Velocity at the current Runge–Kutta stage.
    pub qd_stage: S::Vector<T>,
    /// Weighted sum of the stages' `q̇` (RK4).
    pub sum_qd: S::Vector<T>,
    /// Weighted sum of the stages' `q̈` (RK4).
    pub sum_qdd: S::Vector<T>,
    /// The controller's torque at the current stage.
    pub tau: S::Vector<T>,
    /// The passive joint torques at the current stage.
    pub passive: S::Vector<T>,
}

/// Preallocated buffers for one model, grouped by the algorithm that owns them. Create
/// it once (on the heap this allocates; in [`Fixed`](crate::Fixed) storage it does not),
/// then call the algorithms as often as needed: they never allocate.
#[derive(Clone, Debug)]
pub struct Workspace<T: Real, S: Storage = DefaultStorage> {
    /// Poses and body motion.
    pub kin: KinematicsData<T, S>,
    /// Jacobians.
    pub jac: JacobianData<T, S>,
    /// Inverse dynamics.
    pub rnea: RneaData<T, S>,
    /// Mass matrix.
    pub crba: CrbaData<T, S>,
    /// Forward dynamics.
    pub aba: AbaData<T, S>,
    /// Passive joint torques `τ_passive(q, q̇)` of the last
    /// [`forward_dynamics`](crate::algo::aba::forward_dynamics).
    pub passive: S::Vector<T>,
    /// Inverse mass matrix.
    pub minv: MinvData<T, S>,
    /// Coriolis matrix.
    pub coriolis: CoriolisData<T, S>,
    /// Time integration.
    pub sim: IntegratorData<T, S>,
}

impl<T: Real, S: Storage> KinematicsData<T, S> {
    fn new(model: &Model<T, S>) -> Self {
        let b = model.dof() + 1;
        Self {
            li_m_i: list(b, SE3::identity()),
            o_m_i: list(b, SE3::identity()),
            o_m_f: list(model.frames().len(), SE3::identity()),
            v: list(b, Motion::zero()),
            a: list(b, Motion::zero()),
        }
    }
}

impl<T: Real, S: Storage> Workspace<T, S> {
    /// Buffers sized for `model`.
    pub fn new(model: &Model<T, S>) -> Self {
        let n = model.dof();
        let b = n + 1;
        Self {
            kin: KinematicsData::new(model),
            jac: JacobianData {
                world_jacobian: jacobian(n),
                world_jacobian_dot: jacobian(n),
                ov: list(b, Motion::zero()),
                jacobian: jacobian(n),
                jacobian_dot: jacobian(n),
            },
            rnea: RneaData {
                f: list(b, Force::zero()),
                f_ext: list(b, Force::zero()),
                tau: vector(n),
            },
            crba: CrbaData {
                mass_matrix: matrix(n),
                dh_cos: vector(n),
                dh_sin: vector(n),
                dh_d: vector(n),
                dh_wrench: jacobian(n),
                dh_pose: list(n, SE3::identity()),
            },
            aba: AbaData {
                c: list(b, Motion::zero()),
                ia: list(b, Matrix6::zeros()),
                pa: list(b, Force::zero()),
                u_force: list(b, Force::zero()),
                j: list(b, Motion::zero()),
                d: vector(n),
                u: vector(n),
                qdd: vector(n),
                f_ext: list(b, Force::zero()),
            },
            passive: vector(n),
            minv: MinvData {
                minv: matrix(n),
                u_world: jacobian(n),
                f_cols: jacobian(n),
                p_cols: jacobian(n),
            },
            coriolis: CoriolisData {
                coriolis: matrix(n),
            },
            sim: IntegratorData {
                q: vector(n),
                qd: vector(n),
                q_stage: vector(n),
                qd_stage: vector(n),
                sum_qd: vector(n),
                sum_qdd: vector(n),
                tau: vector(n),
                passive: vector(n),
            },
        }
    }

    /// The number of joints this workspace was sized for.
    pub fn dof(&self) -> usize {
        self.kin.o_m_i.len().saturating_sub(1)
    }

    /// Pose of frame `frame` in the base frame from the joint poses of the last
    /// [`forward_kinematics`](crate::algo::kinematics::forward_kinematics): `o_m_i[parent] · iMf`.
    #[inline]
    pub fn frame_placement(&self, model: &Model<T, S>, frame: FrameId) -> SE3<T> {
        let f = &model.frames()[frame.0];
        self.kin.o_m_i[f.parent].compose(&f.placement)
    }

    /// Pose of the tool frame in the base frame (after forward kinematics).
    #[inline]
    pub fn tip_placement(&self, model: &Model<T, S>) -> SE3<T> {
        self.frame_placement(model, model.tip())
    }
}

/// The size in bytes of a workspace for `model`: the struct itself plus, on the heap, the
/// buffers its lists and matrices point to (for reporting memory use).
pub fn workspace_bytes<T: Real, S: Storage>(model: &Model<T, S>) -> usize {
    use core::mem::size_of;
    let heap = if S::MAX_JOINTS == usize::MAX {
        let (n, b, f) = (model.dof(), model.dof() + 1, model.frames().len());
        // per body: 2 poses, 4 motions (v, a, ov, c), 5 forces (f, f_ext ×2, pA, U)
        // and an articulated inertia; per frame: a pose;
        // 16 joint vectors, 3 n × n matrices, 8 6 × n matrices
        b * (2 * size_of::<SE3<T>>()
            + 4 * size_of::<Motion<T>>()
            + 5 * size_of::<Force<T>>()
            + size_of::<Matrix6<T>>())
            + f * size_of::<SE3<T>>()
            + size_of::<T>() * (16 * n + 3 * n * n + 8 * 6 * n)
    } else {
        0
    };
    size_of::<Workspace<T, S>>() + heap
}
