//! The Coriolis matrix `C(q, q̇)` in Christoffel form, and the Euler–Lagrange torques.
//!
//! With body Jacobians `J_b` and spatial inertias `I_b` in base axes,
//! `M = Σ_b J_bᵀ I_b J_b` and (Echeandia & Wensing 2021, eq. 14)
//! ```text
//! C = Σ_b J_bᵀ (I_b J̇_b + B_b J_b),   B(I, v) = ½ (v×* I − I v× + (I v)×̄),   (f×̄) m = m ×* f
//! ```
//! which gives the Christoffel symbols `C_ij = Σ_k Γ_ijk q̇_k`, so `Ṁ − 2C` is skew-symmetric
//! and `C q̇ = h − g`.

use super::crba::crba_unchecked;
use super::jacobian::joint_jacobians;
use super::rnea::rnea_unchecked;
use crate::error::{check_state, check_vector, Result};
use crate::model::Model;
use crate::spatial::{force::Force, motion::Motion};
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

fn unit<T: Real>(k: usize) -> Vector6<T> {
    let mut e = Vector6::zeros();
    e[k] = T::one();
    e
}

/// `B(I, v)` as a 6×6 matrix, column by column from the operators themselves.
fn b_matrix<T: Real>(i6: &Matrix6<T>, v: &Motion<T>) -> Matrix6<T> {
    let iv = Force::from_vector(&(i6 * v.to_vector()));
    let half: T = nalgebra::convert(0.5);
    let mut b = Matrix6::zeros();
    for k in 0..6 {
        let m = Motion::from_vector(&unit(k));
        let col = v
            .cross_force(&Force::from_vector(&(i6 * m.to_vector())))
            .to_vector()
            - i6 * v.cross_motion(&m).to_vector()
            + m.cross_force(&iv).to_vector();
        b.set_column(k, &(col * half));
    }
    b
}

/// The Coriolis matrix `C(q, q̇)` (Christoffel-consistent; Pinocchio's `computeCoriolisMatrix`).
/// Writes `ws.coriolis` and returns it.
#[doc(alias = "computeCoriolisMatrix")]
pub fn coriolis_matrix<'w, T: Real>(
    model: &Model<T>,
    ws: &'w mut Workspace<T>,
    q: &[T],
    qd: &[T],
) -> Result<&'w DMatrix<T>> {
    let n = model.dof();
    check_vector("qd", qd, n)?;
    joint_jacobians(model, ws, q)?;
    // body velocities in base axes and J̇ columns ov_k × J_k
    let mut ov = Motion::zero();
    for k in 0..n {
        let j = Motion::from_vector(&ws.world_jacobian.column(k).into_owned());
        ov += j.scale(qd[k]);
        ws.ov[k + 1] = ov;
        ws.world_jacobian_dot
            .set_column(k, &ov.cross_motion(&j).to_vector());
    }
    ws.coriolis.fill(T::zero());
    for b in 1..=n {
        let i6 = model.joints()[b - 1]
            .inertia
            .transformed(&ws.o_m_i[b])
            .matrix();
        let bm = b_matrix(&i6, &ws.ov[b]);
        for j in 0..b {
            let g = i6 * ws.world_jacobian_dot.column(j) + bm * ws.world_jacobian.column(j);
            for i in 0..b {
                ws.coriolis[(i, j)] += ws.world_jacobian.column(i).dot(&g);
            }
        }
    }
    Ok(&ws.coriolis)
}

/// The Euler–Lagrange form `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` computed from `M`, `C` and `g`
/// (lecture notes, "Lagrange's Equations"); equals RNEA. Writes `ws.tau` and returns it.
pub fn lagrange_torques<'w, T: Real>(
    model: &Model<T>,
    ws: &'w mut Workspace<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<&'w DVector<T>> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    check_vector("qdd", qdd, n)?;
    coriolis_matrix(model, ws, q, qd)?;
    crba_unchecked(model, ws, q);
    rnea_unchecked(model, ws, q, None, None, &[])?; // ws.tau = g(q)
    for i in 0..n {
        let mut t = ws.tau[i];
        for j in 0..n {
            t += ws.mass_matrix[(i, j)] * qdd[j] + ws.coriolis[(i, j)] * qd[j];
        }
        ws.tmp[i] = t;
    }
    ws.tau.copy_from(&ws.tmp);
    Ok(&ws.tau)
}
