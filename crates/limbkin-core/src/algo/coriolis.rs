//! The Coriolis matrix `C(q, q̇)` in Christoffel form, and the Euler–Lagrange torques.
//!
//! With body Jacobians `J_b` and spatial inertias `I_b` in base axes,
//! `M = Σ_b J_bᵀ I_b J_b` and (Echeandia & Wensing 2021, eq. 14)
//! ```text
//! C = Σ_b J_bᵀ (I_b J̇_b + B_b J_b),   B(I, v) = ½ (v×* I − I v× + (I v)×̄),   (f×̄) m = m ×* f
//! ```
//! which gives the Christoffel symbols `C_ij = Σ_k Γ_ijk q̇_k`, so `Ṁ − 2C` is skew-symmetric
//! and `C q̇ = h − g`.
//!
//! On a serial chain the columns of `J_b` are the joint columns `J_j = oX_j S_j` (`j ≤ b`)
//! and those of `J̇_b` are `J̇_j = ov_j × J_j`, so the bodies a pair `(i, j)` sees are the
//! subtree of `k = max(i, j)`, and with the composites `Ic_k = Σ_{b ≥ k} I_b`,
//! `Bc_k = Σ_{b ≥ k} B_b` (WORLD, as Pinocchio's `computeCoriolisMatrix`):
//! ```text
//! for k = n..1:  Ic += I_k;  Bc += B(I_k, ov_k)
//!                C_kj = (Ic J_k)ᵀ J̇_j + (Bcᵀ J_k)ᵀ J_j      for j ≤ k   (row k)
//!                C_ik = J_iᵀ (Ic J̇_k + Bc J_k)               for i < k   (column k)
//! ```
//! In blocks, with the momentum `(f, n) = I v`, `[x]×` the cross-product matrix and
//! `I = [[m E, −[h]×], [[h]×, I_o]]`, the two `m E` blocks cancel and the lower-left block
//! is `[m v + ω × h − f]× = 0`, leaving
//! ```text
//! B(I, v) = [[0, −[f]×], [0, ½ ([ω]× I_o − I_o [ω]× − [v]×[h]× − [h]×[v]× − [n]×)]]
//! ```
//! so `B` reads only the angular part of a twist and `Bc` is a vector and a 3 × 3 block.

use super::crba::crba_unchecked;
use super::jacobian::{column, joint_jacobians, set_column};
use super::rnea::rnea_unchecked;
use crate::error::{check_state, check_vector, Result};
use crate::model::Model;
use crate::spatial::{inertia::OriginInertia, motion::Motion};
use crate::storage::Storage;
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::{Matrix3, Vector3};

/// The two non-zero blocks of `B(I, v)` (module docs): the force `f` of the momentum `I v`
/// (upper right block `−[f]×`) and the lower right block.
fn b_blocks<T: Real>(inertia: &OriginInertia<T>, v: &Motion<T>) -> (Vector3<T>, Matrix3<T>) {
    let momentum = inertia.mul_motion(v);
    let (w, lin, h, io) = (
        &v.angular,
        &v.linear,
        &inertia.first_moment,
        &inertia.rotational,
    );
    // [ω]× I_o, column by column; [ω]× I_o − I_o [ω]× = A + Aᵀ since I_o is symmetric;
    // [v]×[h]× + [h]×[v]× = h vᵀ + v hᵀ − 2 (v·h) E
    let a = Matrix3::from_columns(&[
        w.cross(&io.column(0)),
        w.cross(&io.column(1)),
        w.cross(&io.column(2)),
    ]);
    let vh = lin.dot(h);
    let half: T = nalgebra::convert(0.5);
    let n = &momentum.angular;
    let mut out = Matrix3::zeros();
    for c in 0..3 {
        for r in 0..3 {
            out[(r, c)] = (a[(r, c)] + a[(c, r)] - h[r] * lin[c] - lin[r] * h[c]) * half;
        }
        out[(c, c)] += vh;
    }
    // − ½ [n]×
    out[(1, 0)] -= n.z * half;
    out[(0, 1)] += n.z * half;
    out[(2, 0)] += n.y * half;
    out[(0, 2)] -= n.y * half;
    out[(2, 1)] -= n.x * half;
    out[(1, 2)] += n.x * half;
    (momentum.linear, out)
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
    let (jw, jw_dot) = (&jac.world_jacobian, &jac.world_jacobian_dot);
    let mut ic = OriginInertia::zero();
    // Bc = [[0, −[bc_force]×], [0, bc_angular]]
    let (mut bc_force, mut bc_angular) = (Vector3::zeros(), Matrix3::zeros());
    for k in (0..n).rev() {
        let inertia = model.joints()[k].inertia.at_origin_of(&kin.o_m_i[k + 1]);
        let (f, b) = b_blocks(&inertia, &jac.ov[k + 1]);
        ic += inertia;
        bc_force += f;
        bc_angular += b;
        let (jk, jk_dot) = (column(jw, k), column(jw_dot, k));
        // row k: C_kj = (Ic J_k)ᵀ J̇_j + (Bcᵀ J_k)ᵀ J_j, where Bcᵀ J_k = [0; f × v_k + Bᵀ ω_k]
        let ic_jk = ic.mul_motion(&jk);
        let bt_jk = bc_force.cross(&jk.linear) + bc_angular.tr_mul(&jk.angular);
        for j in 0..=k {
            let (jj, jj_dot) = (column(jw, j), column(jw_dot, j));
            c[(k, j)] = jj_dot.dot(&ic_jk) + jj.angular.dot(&bt_jk);
        }
        // column k: C_ik = J_iᵀ (Ic J̇_k + Bc J_k), where Bc J_k = [−f × ω_k; B ω_k]
        let mut g = ic.mul_motion(&jk_dot);
        g.linear -= bc_force.cross(&jk.angular);
        g.angular += bc_angular * jk.angular;
        for i in 0..k {
            c[(i, k)] = column(jw, i).dot(&g);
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
