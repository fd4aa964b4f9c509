//! `M⁻¹` through an in-place Cholesky factorization of `M` (the cross-check of the
//! ABA-based [`minv`](super::aba::minv)); no allocation.

use super::crba::crba_unchecked;
use crate::error::{check_state, Error, Result};
use crate::model::Model;
use crate::storage::{MatrixBuf, Storage};
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::DMatrixViewMut;

/// `A = L Lᵀ` in place (lower triangle); errors if `A` is not positive definite.
fn cholesky_in_place<T: Real>(a: &mut DMatrixViewMut<'_, T>) -> Result<()> {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d <= T::zero() {
            return Err(Error::Singular(
                "the mass matrix is not positive definite (a body without inertia?)",
            ));
        }
        let l = d.sqrt();
        a[(j, j)] = l;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / l;
        }
    }
    Ok(())
}

/// `L⁻¹` in place (lower triangle), columns in increasing order.
fn invert_lower_in_place<T: Real>(l: &mut DMatrixViewMut<'_, T>) {
    let n = l.nrows();
    for j in 0..n {
        l[(j, j)] = T::one() / l[(j, j)];
        for i in j + 1..n {
            let mut s = T::zero();
            for k in j..i {
                s += l[(i, k)] * l[(k, j)];
            }
            l[(i, j)] = -s / l[(i, i)];
        }
    }
}

/// `M(q)⁻¹ = L⁻ᵀ L⁻¹` from CRBA and Cholesky. Writes `ws.minv.minv` (and
/// `ws.crba.mass_matrix`).
pub fn minv_cholesky<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Matrix<T>> {
    check_state(model, ws, q)?;
    crba_unchecked(model, &mut ws.kin, &mut ws.jac, &mut ws.crba, q);
    let n = model.dof();
    let mut minv = ws.minv.minv.view_mut();
    minv.copy_from(&ws.crba.mass_matrix.view());
    cholesky_in_place(&mut minv)?;
    invert_lower_in_place(&mut minv);
    // (L⁻ᵀ L⁻¹)_ij = Σ_{k ≥ j} Linv_ki Linv_kj for i ≤ j, into the upper triangle;
    // column by column with the diagonal last, so no entry is read after it is overwritten
    for j in 0..n {
        for i in 0..=j {
            let mut s = T::zero();
            for k in j..n {
                s += minv[(k, i)] * minv[(k, j)];
            }
            minv[(i, j)] = s;
        }
    }
    for j in 0..n {
        for i in j + 1..n {
            minv[(i, j)] = minv[(j, i)];
        }
    }
    Ok(&ws.minv.minv)
}

/// Solves `A x = b` for a symmetric positive definite `A` in place: `A` becomes its
/// Cholesky factor `L`, `b` becomes `x` (forward then backward substitution). No allocation.
pub(crate) fn solve_spd_in_place<T: Real>(
    a: &mut DMatrixViewMut<'_, T>,
    b: &mut [T],
) -> Result<()> {
    cholesky_in_place(a)?;
    let n = a.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[(i, k)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[(k, i)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    Ok(())
}
