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

/// Solves `A x = b` for a symmetric positive definite `n × n` `A` (`n = b.len()`) in place:
/// `a` holds `A` column-major with column stride `stride` (only its lower triangle is read)
/// and becomes its Cholesky factor `L` (`A = L Lᵀ`, right-looking: each column is scaled,
/// then subtracted from the columns to its right), `b` becomes `x` (`L y = b` column by
/// column, then `Lᵀ x = y` row by row). Every loop runs over contiguous column slices.
/// No allocation; errors if `A` is not positive definite.
pub(crate) fn solve_spd_in_place<T: Real>(a: &mut [T], stride: usize, b: &mut [T]) -> Result<()> {
    let n = b.len();
    for j in 0..n {
        let (done, rest) = a.split_at_mut((j + 1) * stride);
        let col = &mut done[j * stride..j * stride + n];
        let d = col[j];
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(
                "the normal matrix is not positive definite",
            ));
        }
        let l = d.sqrt();
        col[j] = l;
        let inv = T::one() / l;
        for x in &mut col[j + 1..] {
            *x *= inv;
        }
        // A_kk.. -= L_kj · L_(k..)j for the columns k > j
        for (k, right) in rest.chunks_mut(stride).take(n - j - 1).enumerate() {
            let k = j + 1 + k;
            let lkj = col[k];
            for (x, &y) in right[k..n].iter_mut().zip(&col[k..]) {
                *x -= lkj * y;
            }
        }
        // forward substitution, column j
        b[j] /= l;
        let bj = b[j];
        for (x, &y) in b[j + 1..].iter_mut().zip(&col[j + 1..]) {
            *x -= y * bj;
        }
    }
    for i in (0..n).rev() {
        let col = &a[i * stride..i * stride + n];
        let mut s = b[i];
        for (&x, &y) in b[i + 1..].iter().zip(&col[i + 1..]) {
            s -= x * y;
        }
        b[i] = s / col[i];
    }
    Ok(())
}

/// The largest `n` that [`solve_damped_small`] takes: its factor lives on the stack.
pub(crate) const SMALL_SPD: usize = 8;

/// Solves `(A + λ I) x = b` in place of `b` for a symmetric positive definite `A + λ I` of
/// size `n = b.len() ≤` [`SMALL_SPD`], `A`'s lower triangle read from `a` (column-major,
/// column stride `stride`; left unchanged): the same right-looking factorization and
/// substitutions as [`solve_spd_in_place`], in an `8 × 8` array on the stack, so that
/// no index is checked and no column is copied through `memcpy` (the damped
/// least-squares step of IK solves one such system per iteration, `n` = 6 or 7).
pub(crate) fn solve_damped_small<T: Real>(
    a: &[T],
    stride: usize,
    lambda: T,
    b: &mut [T],
) -> Result<()> {
    let n = b.len();
    assert!(n <= SMALL_SPD, "solve_damped_small: n = {n} > {SMALL_SPD}");
    let n = n.min(SMALL_SPD);
    let mut l = [[T::zero(); SMALL_SPD]; SMALL_SPD]; // l[column][row]
    for c in 0..n {
        let column = &a[c * stride..c * stride + n];
        // element by element: a `copy_from_slice` of 6 or 7 entries is a call to memcpy
        #[allow(clippy::manual_memcpy)]
        for r in c..n {
            l[c][r] = column[r];
        }
        l[c][c] += lambda;
    }
    let mut x = [T::zero(); SMALL_SPD];
    x[..n].copy_from_slice(b);
    for j in 0..n {
        let d = l[j][j];
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(
                "the normal matrix is not positive definite",
            ));
        }
        let lj = d.sqrt();
        let inv = T::one() / lj;
        let mut cj = l[j];
        cj[j] = lj;
        for i in j + 1..n {
            cj[i] *= inv;
        }
        l[j] = cj;
        for k in j + 1..n {
            let lkj = cj[k];
            for i in k..n {
                l[k][i] -= lkj * cj[i];
            }
        }
        x[j] *= inv;
        let xj = x[j];
        for i in j + 1..n {
            x[i] -= cj[i] * xj;
        }
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[i][k] * x[k];
        }
        x[i] = s / l[i][i];
    }
    b.copy_from_slice(&x[..n]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// `A = B Bᵀ + I` for a random `B`, stored with a column stride larger than `n` and
    /// garbage above the diagonal (which must not be read): `A x` reproduces `b`.
    #[test]
    fn solves_spd_systems_from_the_lower_triangle() {
        let mut rng = SplitMix64::new(3);
        for n in 1..=9 {
            let stride = n + 2;
            let bm: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let a = |i: usize, j: usize| -> f64 {
                (0..n).map(|k| bm[i * n + k] * bm[j * n + k]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 }
            };
            let mut stored = vec![f64::NAN; stride * n];
            for j in 0..n {
                for i in j..n {
                    stored[j * stride + i] = a(i, j);
                }
            }
            let b: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let mut x = b.clone();
            solve_spd_in_place(&mut stored, stride, &mut x).unwrap();
            for i in 0..n {
                let ax: f64 = (0..n).map(|j| a(i, j) * x[j]).sum();
                assert!(
                    (ax - b[i]).abs() < 1e-12,
                    "n = {n}, row {i}: {ax} vs {}",
                    b[i]
                );
            }
        }
    }

    /// The stack version agrees with the slice version (which the test above checks), with
    /// and without a damping term, and leaves its input alone.
    #[test]
    fn the_small_damped_solve_agrees_with_the_general_one() {
        let mut rng = SplitMix64::new(5);
        for n in 1..=SMALL_SPD {
            for lambda in [0.0, 0.3] {
                let stride = n + 1;
                let mut a = vec![f64::NAN; stride * n];
                let bm: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                for j in 0..n {
                    for i in j..n {
                        a[j * stride + i] =
                            (0..n).map(|k| bm[i * n + k] * bm[j * n + k]).sum::<f64>()
                                + if i == j { 0.5 } else { 0.0 };
                    }
                }
                let b: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let mut damped = a.clone();
                for j in 0..n {
                    damped[j * stride + j] += lambda;
                }
                let (mut x, mut y) = (b.clone(), b.clone());
                solve_spd_in_place(&mut damped, stride, &mut x).unwrap();
                let kept = a.clone();
                solve_damped_small(&a, stride, lambda, &mut y).unwrap();
                assert!(a.iter().zip(&kept).all(|(p, q)| p.to_bits() == q.to_bits()));
                for i in 0..n {
                    assert!((x[i] - y[i]).abs() < 1e-12, "n = {n}, λ = {lambda}");
                }
            }
        }
        let not_pd = [1.0, 2.0, f64::NAN, 1.0];
        assert!(solve_damped_small(&not_pd, 2, 0.0, &mut [1.0, 1.0]).is_err());
        // the damping makes it positive definite: eigenvalues 3 + 2 and −1 + 2
        assert!(solve_damped_small(&not_pd, 2, 2.0, &mut [1.0, 1.0]).is_ok());
    }

    #[test]
    fn rejects_a_matrix_that_is_not_positive_definite() {
        // [[1, 2], [2, 1]] has eigenvalues 3 and −1
        let mut a = [1.0, 2.0, f64::NAN, 1.0];
        let mut b = [1.0, 1.0];
        assert!(matches!(
            solve_spd_in_place(&mut a, 2, &mut b),
            Err(Error::Singular(_))
        ));
        let mut nan = [f64::NAN];
        assert!(solve_spd_in_place(&mut nan, 1, &mut [1.0]).is_err());
    }
}
