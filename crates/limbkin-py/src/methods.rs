//! Every batched method of `limbkin.Robot`, one declaration each: the docstring, the
//! per-state inputs of `q`'s shape, `f_ext`, the keyword options, the per-state output
//! shape and the core call (grammar: `declare.rs`). Checks, batching (GIL released, rayon),
//! `out=`, errors and the table `_limbkin.BATCHED_METHODS` come from the macro.
//!
//! Adding a method: a declaration here and its entry in `python/limbkin/_limbkin.pyi`
//! (`python -m mypy.stubtest limbkin` fails without it); `python/tests/test_api.py` reads
//! the table and tests shapes, batches, `out=`, NaN and wrong shapes by itself.
//!
//! `f_ext`: dict frame name → wrench `[fx, fy, fz, nx, ny, nz]` (shape (6,) or (B, 6)), the
//! wrench the environment applies, given in `f_ext_reference` ("local": frame axes,
//! "local_world_aligned": base axes, both about the frame origin; "world": base axes about
//! the base origin).

use crate::analysis::wrench_from_torques;
use crate::declare::{batched_methods, Symmetric};
use crate::dynamics::{reaction_wrenches, MinvMethod};
use limbkin_core::algo::aba::{aba, forward_dynamics, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::{coriolis_matrix, lagrange_torques};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::dynamics_batch::{
    gravity_torques_batch, mass_matrix_batch, nonlinear_effects_batch, rnea_batch,
};
use limbkin_core::algo::energy::{kinetic_energy, kinetic_energy_per_body, potential_energy};
use limbkin_core::algo::jacobian::{
    analytic_jacobian, frame_jacobian_row_major, frame_jacobian_time_variation, frame_velocity,
};
use limbkin_core::algo::kinematics::{forward_kinematics, frame_placement};
use limbkin_core::algo::kinematics_batch::{frame_jacobians_row_major, frame_placements};
use limbkin_core::algo::passive::passive_torques;
use limbkin_core::algo::rnea::{gravity_torques, nonlinear_effects, rnea, static_torques};
use limbkin_core::{FrameId, Reference};

batched_methods! {
    // ------------------------------------------------------------------ kinematics

    /// fk(q, frame=None, out=None) -> (4, 4) or (B, 4, 4)
    ///
    /// Pose of `frame` (default: the tool frame) in the base frame. `q`: (dof,) or (B, dof).
    fn fk(q; frame: FrameId = None) -> [4, 4] = |m, ws| frame_placement(m, ws, q, frame),
        rows |m, ws, out| frame_placements(m, ws, q, frame, out);

    /// fk_all(q, out=None) -> (dof+1, 4, 4) or (B, dof+1, 4, 4)
    ///
    /// Poses of the base (index 0) and of every joint frame 1..dof in the base frame.
    fn fk_all(q) -> [dof + 1, 4, 4]
        = |m, ws| forward_kinematics(m, ws, q).map(|()| &ws.kin.o_m_i[..]);

    /// jacobian(q, frame=None, reference="local_world_aligned", out=None) -> (6, dof) or (B, 6, dof)
    ///
    /// Rows `[vx, vy, vz, wx, wy, wz]`. "local_world_aligned": velocity of the frame origin
    /// and angular velocity in base axes (the lecture's J); "local": the same in the frame's
    /// axes; "world": spatial twist at the base origin (Pinocchio's WORLD).
    fn jacobian(q; frame: FrameId = None, reference: Reference = "local_world_aligned") -> [6, dof]
        = |m, ws, out| frame_jacobian_row_major(m, ws, q, frame, reference, out).map(|_| ()),
        rows |m, ws, out| frame_jacobians_row_major(m, ws, q, frame, reference, out);

    /// jacobian_dot(q, qd, frame=None, reference="local_world_aligned", out=None) -> (6, dof) or (B, 6, dof)
    ///
    /// Time derivative dJ/dt of `jacobian` along the velocity `qd` (same shape as `q`).
    fn jacobian_dot(q, qd; frame: FrameId = None, reference: Reference = "local_world_aligned")
        -> [6, dof]
        = |m, ws| frame_jacobian_time_variation(m, ws, q, qd, frame, reference);

    /// frame_velocity(q, qd, frame=None, reference="local_world_aligned", out=None) -> (6,) or (B, 6)
    ///
    /// The twist `[v; ω]` of `frame` moving with `qd`: `J(q) q̇` in `reference`.
    fn frame_velocity(q, qd; frame: FrameId = None, reference: Reference = "local_world_aligned")
        -> [6]
        = |m, ws| frame_velocity(m, ws, q, qd, frame, reference);

    /// analytic_jacobian(q, frame=None, out=None) -> (6, dof) or (B, 6, dof)
    ///
    /// Rows: position rates (base axes) and roll-pitch-yaw rates, R = Rz(yaw)·Ry(pitch)·Rx(roll).
    /// Raises `SingularError` where cos(pitch) = 0.
    fn analytic_jacobian(q; frame: FrameId = None) -> [6, dof]
        = |m, ws| analytic_jacobian(m, ws, q, frame);

    // -------------------------------------------------------------------- dynamics

    /// rnea(q, qd, qdd, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + g(q) − Σ Jᵀ f_ext (recursive Newton–Euler).
    fn rnea(q, qd, qdd; f_ext) -> [dof] = |m, ws| rnea(m, ws, q, qd, qdd, f_ext),
        rows |m, ws, out| rnea_batch(m, ws, q, qd, qdd, out);

    /// gravity_torques(q, out=None) -> (dof,) or (B, dof): g(q), the torques holding the arm still.
    fn gravity_torques(q) -> [dof] = |m, ws| gravity_torques(m, ws, q),
        rows |m, ws, out| gravity_torques_batch(m, ws, q, out);

    /// nonlinear_effects(q, qd, out=None) -> (dof,) or (B, dof): h = C(q, q̇) q̇ + g(q).
    fn nonlinear_effects(q, qd) -> [dof] = |m, ws| nonlinear_effects(m, ws, q, qd),
        rows |m, ws, out| nonlinear_effects_batch(m, ws, q, qd, out);

    /// static_torques(q, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// τ = g(q) − Σ Jᵀ f_ext: the torques holding the arm still against gravity and the wrenches.
    fn static_torques(q; f_ext) -> [dof] = |m, ws| static_torques(m, ws, q, f_ext);

    /// mass_matrix(q, out=None) -> (dof, dof) or (B, dof, dof): M(q) by CRBA, full and symmetric.
    fn mass_matrix(q) -> [dof, dof] = |m, ws| crba(m, ws, q).map(Symmetric),
        rows |m, ws, out| mass_matrix_batch(m, ws, q, out);

    /// minv(q, method="auto", out=None) -> (dof, dof) or (B, dof, dof): M(q)⁻¹, full and symmetric.
    ///
    /// `method`: "aba" (the ABA-based algorithm, no factorization), "cholesky" (CRBA, then
    /// M = L D Lᵀ inverted in place) or "auto": "cholesky" up to 8 joints, where it is the
    /// faster, "aba" beyond. All three agree to rounding.
    fn minv(q; method: MinvMethod = "auto") -> [dof, dof] = |m, ws| match method {
        MinvMethod::Aba => minv(m, ws, q),
        MinvMethod::Cholesky => minv_cholesky(m, ws, q),
    }
    .map(Symmetric);

    /// coriolis_matrix(q, qd, out=None) -> (dof, dof) or (B, dof, dof)
    ///
    /// C(q, q̇) in Christoffel form: C q̇ = h − g and Ṁ − 2C is skew-symmetric.
    fn coriolis_matrix(q, qd) -> [dof, dof] = |m, ws| coriolis_matrix(m, ws, q, qd);

    /// kinetic_energy_per_link(q, qd, out=None) -> (dof,) or (B, dof)
    ///
    /// Entry k: ½ m v_cg² + ½ ω·I_cg ω of the body moved by joint k+1 (its link and
    /// everything rigidly attached to it); the entries sum to `kinetic_energy`.
    fn kinetic_energy_per_link(q, qd) -> [dof]
        = |m, ws, out| kinetic_energy_per_body(m, ws, q, qd, out).map(|_total| ());

    /// kinetic_energy(q, qd) -> float or (B,): T = ½ q̇ᵀ M(q) q̇ = Σ ½ m v_cg² + ½ ω·I_cg ω.
    fn kinetic_energy(q, qd) -> float = |m, ws| kinetic_energy(m, ws, q, qd);

    /// potential_energy(q) -> float or (B,): V = −Σ m g·c (= Σ m g z for gravity along −z).
    fn potential_energy(q) -> float = |m, ws| potential_energy(m, ws, q);

    /// lagrange_torques(q, qd, qdd, out=None) -> (dof,) or (B, dof): M q̈ + C q̇ + g from M, C, g.
    fn lagrange_torques(q, qd, qdd) -> [dof] = |m, ws| lagrange_torques(m, ws, q, qd, qdd);

    /// aba(q, qd, tau, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// Forward dynamics q̈ = M⁻¹ (τ − h + Σ Jᵀ f_ext) by the articulated-body algorithm
    /// (rigid bodies and armature, as Pinocchio's aba; `forward_dynamics` adds the joints'
    /// damping, friction and springs).
    fn aba(q, qd, tau; f_ext) -> [dof] = |m, ws| aba(m, ws, q, qd, tau, f_ext);

    /// forward_dynamics(q, qd, tau, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// `aba` plus the joints' passive forces (damping, Coulomb friction, springs) when the
    /// model has them: q̈ = M⁻¹ (τ + τ_passive − h + Σ Jᵀ f_ext). Equals `aba` otherwise.
    fn forward_dynamics(q, qd, tau; f_ext) -> [dof]
        = |m, ws| forward_dynamics(m, ws, q, qd, tau, f_ext);

    /// joint_reaction_wrenches(q, qd, qdd, f_ext=None, f_ext_reference="local", reference="local", out=None)
    /// -> (dof, 6) or (B, dof, 6)
    ///
    /// Row k: the wrench `[f; n]` joint k+1 transmits from its parent body to its child body
    /// (joint reaction force and moment). `reference`: "local" (joint frame, about its
    /// origin; Pinocchio's data.f), "local_world_aligned" (base axes, about the joint
    /// origin) or "world" (base axes, about the base origin).
    fn joint_reaction_wrenches(q, qd, qdd; f_ext, reference: Reference = "local") -> [dof, 6]
        = |m, ws, out| reaction_wrenches(m, ws, q, qd, qdd, f_ext, reference, out);

    /// passive_torques(q, qd, out=None) -> (dof,) or (B, dof)
    ///
    /// −b q̇ − f_c sign(q̇) − k (q − q_rest): the joints' damping, Coulomb friction and springs.
    fn passive_torques(q, qd) -> [dof] = |m, _, out| passive_torques(m, q, qd, out);

    // --------------------------------------------------------------------- statics

    /// wrench_from_torques(q, tau, frame=None, reference="local_world_aligned", out=None) -> (6,) or (B, 6)
    ///
    /// The wrench w = (Jᵀ)⁺ τ `[f; n]` that the joint torques `tau` make `frame` exert on the
    /// environment (in `reference`, as for `wrench_torques`): the least-squares solution of
    /// Jᵀ w = τ of minimum norm (SVD; directions the joints cannot push in get 0). The
    /// inverse of `wrench_torques` where J has full row rank.
    fn wrench_from_torques(q, tau; frame: FrameId = None, reference: Reference = "local_world_aligned")
        -> [6]
        = |m, ws, out| wrench_from_torques(m, ws, q, tau, frame, reference, out);
}
