//! Composite rigid-body algorithm: the joint-space mass matrix `M(q)`.
//!
//! Featherstone 2008, Table 6.2, in the WORLD convention of Pinocchio 3: with the joint
//! Jacobian columns `J_i = oX_i S_i` and the composite inertias accumulated in base axes at
//! the base origin, no wrench has to be carried from joint to joint:
//! ```text
//! for i = 1..n:  J_i = oX_i S_i
//! Ic = 0
//! for i = n..1:  Ic += oX_i* I_i oX_iᵀ          (body i's inertia in WORLD: a sum)
//!                F = Ic J_i
//!                M_ii = J_iᵀ F (+ armature_i);  M_ij = M_ji = J_jᵀ F  for j < i
//! ```
//! (`M_ij = J_jᵀ Ic_i J_i` for `j ≤ i`: `Ic_i` holds every body that joint `i` moves.)
//! Both triangles are filled, so `M` is exactly symmetric.

use super::jacobian::column;
use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, Result};
use crate::model::Model;
use crate::spatial::inertia::OriginInertia;
use crate::storage::Storage;
use crate::workspace::{CrbaData, JacobianData, KinematicsData, Workspace};
use crate::Real;

/// The recursion on checked inputs; fills `kin`, `jac.world_jacobian` and `ws.mass_matrix`.
pub(crate) fn crba_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    jac: &mut JacobianData<T, S>,
    ws: &mut CrbaData<T, S>,
    q: &[T],
) {
    forward_kinematics_unchecked(model, kin, q);
    let n = model.dof();
    super::jacobian::world_columns(model, kin, jac, n);
    let (joints, j, m) = (model.joints(), &jac.world_jacobian, &mut ws.mass_matrix);
    let mut composite = OriginInertia::zero();
    for i in (0..n).rev() {
        let joint = &joints[i];
        composite += joint.inertia.at_origin_of(&kin.o_m_i[i + 1]);
        let ji = column(j, i);
        let f = composite.mul_motion(&ji);
        m[(i, i)] = ji.dot(&f) + joint.armature;
        for k in 0..i {
            let mik = column(j, k).dot(&f);
            m[(i, k)] = mik;
            m[(k, i)] = mik;
        }
    }
}

/// The mass matrix `M(q)` (full and symmetric), so that the kinetic energy is `½ q̇ᵀ M q̇`.
/// Writes `ws.crba.mass_matrix` (and the WORLD joint Jacobian `ws.jac.world_jacobian`) and
/// returns it.
///
/// # Example: a point mass m at distance l from a revolute axis has M = m l²
/// ```
/// use limbkin_core::{ChainBuilder, Inertia, JointKind, SE3, Workspace, algo::crba::crba};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("j", JointKind::Revolute, SE3::identity(), Vector3::z())
///     .body("m", Inertia::point_mass(3.0, Vector3::new(0.5, 0.0, 0.0)))
///     .build().unwrap();
/// let mut ws = Workspace::new(&model);
/// assert!((crba(&model, &mut ws, &[0.3]).unwrap()[(0, 0)] - 0.75).abs() < 1e-15);
/// ```
pub fn crba<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Matrix<T>> {
    check_state(model, ws, q)?;
    crba_unchecked(model, &mut ws.kin, &mut ws.jac, &mut ws.crba, q);
    Ok(&ws.crba.mass_matrix)
}
