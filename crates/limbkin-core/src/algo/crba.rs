//! Composite rigid-body algorithm: the joint-space mass matrix `M(q)`.
//!
//! Featherstone 2008, Table 6.2, in body frames:
//! ```text
//! Ic_i = I_i
//! for i = n..1:  F = Ic_i S_i;  M_ii = S_iᵀ F (+ armature_i)
//!                for j = i-1..1 (towards the base):  F = X_{j+1} F;  M_ij = M_ji = S_jᵀ F
//!                Ic_{i-1} += X_i Ic_i
//! ```
//! Both triangles are filled, so `M` is exactly symmetric.

use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, Result};
use crate::model::Model;
use crate::storage::Storage;
use crate::workspace::{CrbaData, KinematicsData, Workspace};
use crate::Real;

/// The recursion on checked inputs; fills `kin` and `ws.mass_matrix`.
pub(crate) fn crba_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    ws: &mut CrbaData<T, S>,
    q: &[T],
) {
    forward_kinematics_unchecked(model, kin, q);
    let n = model.dof();
    let joints = model.joints();
    for i in 1..=n {
        ws.ycrb[i] = joints[i - 1].inertia;
    }
    for i in (1..=n).rev() {
        let mut f = ws.ycrb[i].mul_motion(&joints[i - 1].motion_subspace());
        ws.mass_matrix[(i - 1, i - 1)] =
            joints[i - 1].motion_subspace().dot(&f) + joints[i - 1].armature;
        for j in (1..i).rev() {
            f = kin.li_m_i[j + 1].act_force(&f);
            let m = joints[j - 1].motion_subspace().dot(&f);
            ws.mass_matrix[(i - 1, j - 1)] = m;
            ws.mass_matrix[(j - 1, i - 1)] = m;
        }
        if i > 1 {
            let carried = ws.ycrb[i].transformed(&kin.li_m_i[i]);
            ws.ycrb[i - 1] += carried;
        }
    }
}

/// The mass matrix `M(q)` (full and symmetric), so that the kinetic energy is `½ q̇ᵀ M q̇`.
/// Writes `ws.crba.mass_matrix` and returns it.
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
    crba_unchecked(model, &mut ws.kin, &mut ws.crba, q);
    Ok(&ws.crba.mass_matrix)
}
