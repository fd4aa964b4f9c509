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
use super::jacobian::{column, joint_jacobians, set_column};
use super::rnea::rnea_unchecked;
use crate::error::{check_state, check_vector, Result};
use crate::model::Model;
use crate::spatial::{force::Force, motion::Motion};
use crate::storage::{JacobianBuf, MatrixBuf, Storage};
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::{Matrix6, Vector6};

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
/// Writes `ws.coriolis.coriolis` (and the WORLD Jacobians and their derivatives in
/// `ws.jac`) and returns it.
#[doc(alias = "computeCoriolisMatrix")]
pub fn coriolis_matrix<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
) -> Result<&'w S::Matrix<T>> {
    let n = model.dof();
    check_vector("qd", qd, n)?;
    joint_jacobians(model, ws, q)?;
    let (jac, kin) = (&mut ws.jac, &ws.kin);
    // body velocities in base axes and J̇ columns ov_k × J_k
    let mut ov = Motion::zero();
    for k in 0..n {
        let j = column(&jac.world_jacobian, k);
        ov += j.scale(qd[k]);
        jac.ov[k + 1] = ov;
        set_column(&mut jac.world_jacobian_dot, k, &ov.cross_motion(&j));
    }
    let c = &mut ws.coriolis.coriolis;
    c.view_mut().fill(T::zero());
    let (jw, jw_dot) = (jac.world_jacobian.view(), jac.world_jacobian_dot.view());
    for b in 1..=n {
        let i6 = model.joints()[b - 1]
            .inertia
            .transformed(&kin.o_m_i[b])
            .matrix();
        let bm = b_matrix(&i6, &jac.ov[b]);
        for j in 0..b {
            let g = i6 * jw_dot.column(j) + bm * jw.column(j);
            for i in 0..b {
                c[(i, j)] += jw.column(i).dot(&g);
            }
        }
    }
    Ok(&ws.coriolis.coriolis)
}

/// The Euler–Lagrange form `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` computed from `M`, `C` and `g`
/// (lecture notes, "Lagrange's Equations"); equals RNEA. Writes `ws.rnea.tau` and returns it.
pub fn lagrange_torques<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<&'w S::Vector<T>> {
    let n = model.dof();
    check_state(model, ws, q)?;
    check_vector("qd", qd, n)?;
    check_vector("qdd", qdd, n)?;
    coriolis_matrix(model, ws, q, qd)?;
    crba_unchecked(model, &mut ws.kin, &mut ws.jac, &mut ws.crba, q);
    rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, q, None, None, &[])?; // τ = g(q)
    let (m, c, tau) = (
        &ws.crba.mass_matrix,
        &ws.coriolis.coriolis,
        &mut ws.rnea.tau,
    );
    for i in 0..n {
        let mut t = tau[i];
        for j in 0..n {
            t += m[(i, j)] * qdd[j] + c[(i, j)] * qd[j];
        }
        tau[i] = t;
    }
    Ok(&ws.rnea.tau)
}
