//! Symmetric positive definite inverses and solves in place, without allocation: `M⁻¹`
//! from the mass matrix ([`minv_cholesky`]), and the linear solves of the control algorithms.

use super::crba::crba;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::storage::{MatrixBuf, Storage};
use crate::workspace::Workspace;
use crate::Real;

/// `A⁻¹` in place of a symmetric positive definite `n × n` `A`, column-major with column
/// stride `stride` (`A`'s lower triangle is read; the result is full and exactly
/// symmetric). No square root and no allocation: `A = L D Lᵀ` (Golub & Van Loan 2013,
/// Alg. 4.1.2; `L` unit lower triangular), `X = L⁻¹` in place (LAPACK's `dtrti2`, columns
/// right to left: `X_(j+1.., j) = −X_(j+1.., j+1..) L_(j+1.., j)`), then
/// `A⁻¹ = Xᵀ D⁻¹ X`, `(A⁻¹)_ij = Σ_{k ≥ max(i, j)} x_ki x_kj / d_k`: about `n³/2`
/// multiply-adds (about 170 for n = 7) and `n` divisions. Errors if a pivot `d_j` is not
/// positive (`A` not positive definite) or not finite, leaving `a` partly overwritten.
pub(crate) fn spd_inverse_in_place<T: Real>(a: &mut [T], stride: usize, n: usize) -> Result<()> {
    assert!(
        n <= stride && a.len() >= n * stride,
        "spd_inverse_in_place: {n} × {n}"
    );
    // A = L D Lᵀ, right-looking: column j gives the pivot d_j and l_ij = a_ij / d_j (i > j);
    // each column k > j loses l_kj · (a_kj … a_nj). The diagonal keeps 1 / d_j.
    for j in 0..n {
        let (done, rest) = a.split_at_mut((j + 1) * stride);
        let col = &mut done[j * stride..j * stride + n];
        let d = col[j];
        if !d.is_finite() || d <= T::zero() {
            return Err(Error::Singular(
                "the mass matrix is not positive definite (a body without inertia?)",
            ));
        }
        let inv = T::one() / d;
        for (right, k) in rest.chunks_mut(stride).zip(j + 1..n) {
            let lkj = col[k] * inv;
            for (x, &y) in right[k..n].iter_mut().zip(&col[k..n]) {
                *x -= lkj * y;
            }
        }
        col[j] = inv;
        for x in &mut col[j + 1..n] {
            *x *= inv;
        }
    }
    // X = L⁻¹: column j from the columns to its right, already inverted; the k are taken
    // from the bottom up, so that each l_kj is read before row k of column j is written
    for j in (0..n).rev() {
        let (left, right) = a.split_at_mut((j + 1) * stride);
        let col = &mut left[j * stride..j * stride + n];
        for (k, xk) in (j + 1..n).zip(right.chunks(stride)).rev() {
            let lkj = col[k];
            for (x, &y) in col[k + 1..n].iter_mut().zip(&xk[k + 1..n]) {
                *x += lkj * y;
            }
        }
        for x in &mut col[j + 1..n] {
            *x = -*x;
        }
    }
    // A⁻¹ = Xᵀ D⁻¹ X into the upper triangle, column by column with its diagonal last:
    // (j, j) holds 1 / d_j until then, and no later column reads it (they need k > j)
    for j in 0..n {
        for i in 0..=j {
            let (xi, xj) = (
                &a[i * stride..i * stride + n],
                &a[j * stride..j * stride + n],
            );
            // the k = j term (x_jj = 1)
            let mut s = if i == j { xj[j] } else { xi[j] * xj[j] };
            for k in j + 1..n {
                s += xi[k] * xj[k] * a[k * stride + k];
            }
            a[j * stride + i] = s;
        }
    }
    for j in 0..n {
        for i in j + 1..n {
            a[j * stride + i] = a[i * stride + j];
        }
    }
    Ok(())
}

/// `A⁻¹` of a symmetric positive definite `n × n` `A` into `out`: `A`'s lower triangle is
/// read from `a` (column-major, column stride `stride`; left unchanged), the full, exactly
/// symmetric `A⁻¹` written to `out` (column stride `out_stride`). Up to [`SMALL_SPD`]
/// (the arms) `n` is a constant ([`spd_inverse_fixed`]), so that the loops are unrolled
/// and no index is checked: the slice version spends most of its instructions on loop
/// bounds at these sizes (callgrind, the Panda's `minv_cholesky` after CRBA: about 6,500
/// instructions there, 2,200 here). Beyond, the lower triangle is copied to `out` and
/// inverted there by [`spd_inverse_in_place`]. Errors as that does.
pub(crate) fn spd_inverse<T: Real>(
    a: &[T],
    stride: usize,
    out: &mut [T],
    out_stride: usize,
    n: usize,
) -> Result<()> {
    let fits = |len: usize, stride: usize| n == 0 || (stride >= n && len >= (n - 1) * stride + n);
    assert!(
        fits(a.len(), stride) && fits(out.len(), out_stride),
        "spd_inverse: buffers too small for {n} × {n}"
    );
    match n {
        0 => Ok(()),
        1 => spd_inverse_fixed::<T, 1>(a, stride, out, out_stride),
        2 => spd_inverse_fixed::<T, 2>(a, stride, out, out_stride),
        3 => spd_inverse_fixed::<T, 3>(a, stride, out, out_stride),
        4 => spd_inverse_fixed::<T, 4>(a, stride, out, out_stride),
        5 => spd_inverse_fixed::<T, 5>(a, stride, out, out_stride),
        6 => spd_inverse_fixed::<T, 6>(a, stride, out, out_stride),
        7 => spd_inverse_fixed::<T, 7>(a, stride, out, out_stride),
        8 => spd_inverse_fixed::<T, 8>(a, stride, out, out_stride),
        _ => {
            for c in 0..n {
                out[c * out_stride + c..c * out_stride + n]
                    .copy_from_slice(&a[c * stride + c..c * stride + n]);
            }
            spd_inverse_in_place(out, out_stride, n)
        }
    }
}

/// [`spd_inverse`] for `n = N`, in `N × N` arrays on the stack: `A = L D Lᵀ`, then
/// `A⁻¹` straight from `L` and `D` without forming `L⁻¹` (about `n³/3` multiply-adds).
/// Every inner loop runs over whole columns (length `N`, unrolled and paired into SIMD
/// lanes), with zeros or ignored rows where the triangular loops would stop: LLVM does not
/// unroll the triangular nests, and their bounds and remainders cost more than the
/// arithmetic at these sizes.
fn spd_inverse_fixed<T: Real, const N: usize>(
    a: &[T],
    stride: usize,
    out: &mut [T],
    out_stride: usize,
) -> Result<()> {
    let mut l = [[T::zero(); N]; N]; // l[column][row]
    for (c, lc) in l.iter_mut().enumerate() {
        let column = &a[c * stride..c * stride + N];
        #[allow(clippy::manual_memcpy)] // a memcpy call for 6 or 7 entries
        for r in c..N {
            lc[r] = column[r];
        }
    }
    // A = L D Lᵀ, left-looking: column j of A less Σ_{k < j} l_jk d_k l_k gives d_j on the
    // diagonal and d_j l_ij below it (the rows above collect values that are cleared)
    let (mut d, mut dinv) = ([T::zero(); N], [T::zero(); N]);
    for j in 0..N {
        let mut c = l[j];
        for k in 0..j {
            let w = l[k][j] * d[k];
            for (x, &y) in c.iter_mut().zip(&l[k]) {
                *x -= w * y;
            }
        }
        let dj = c[j];
        if !dj.is_finite() || dj <= T::zero() {
            return Err(Error::Singular(
                "the mass matrix is not positive definite (a body without inertia?)",
            ));
        }
        let inv = T::one() / dj;
        (d[j], dinv[j]) = (dj, inv);
        // l_ij below the diagonal, 0 on and above it
        for (i, x) in c.iter_mut().enumerate() {
            *x = if i > j { *x * inv } else { T::zero() };
        }
        l[j] = c;
    }
    // Z = A⁻¹ from Z L = L⁻ᵀ D⁻¹, upper triangular with diagonal D⁻¹ (Takahashi et al.
    // 1973), columns right to left: z_ij = −Σ_{k > j} z_ik l_kj (i > j) as whole columns,
    // the columns k > j being complete on rows > j; z_jj = 1/d_j − Σ_{k > j} z_kj l_kj;
    // then row j by symmetry. Rows above j of each new column are overwritten by that.
    let mut z = [[T::zero(); N]; N]; // z[column][row]
    for j in (0..N).rev() {
        let lj = l[j];
        let mut c = [T::zero(); N];
        for k in j + 1..N {
            let w = lj[k];
            for (x, &y) in c.iter_mut().zip(&z[k]) {
                *x -= w * y;
            }
        }
        let mut zjj = dinv[j];
        for k in j + 1..N {
            zjj -= c[k] * lj[k];
        }
        c[j] = zjj;
        for k in j + 1..N {
            z[k][j] = c[k];
        }
        z[j] = c;
    }
    for (column, zc) in out.chunks_mut(out_stride).zip(&z) {
        column[..N].copy_from_slice(zc);
    }
    Ok(())
}

/// The most joints for which [`minv_cholesky`] runs its unrolled kernels
/// (`spd_inverse`), and is faster than the ABA-based [`minv`](super::aba::minv):
/// 0.67, 0.78 and 0.88 of its time on the UR5, the Panda arm and the xArm7
/// (`benches/ab_rust.py`, BENCHMARKS.md). Python's `minv(method="auto")` follows it.
pub const UNROLLED_DOF: usize = SMALL_SPD;

/// `M(q)⁻¹` from the mass matrix: [`crba`], then `M = L D Lᵀ` and
/// `M⁻¹ = L⁻ᵀ D⁻¹ L⁻¹` (`spd_inverse`: unrolled up to [`UNROLLED_DOF`] joints). For the 6–7 joints of an arm
/// this is fewer operations than the ABA-based [`minv`](super::aba::minv)'s O(n²)
/// recursion over 6 × 6 articulated inertias; for long chains its O(n³) loses. Full and
/// exactly symmetric. Writes `ws.minv.minv` and `ws.crba.mass_matrix` (`M`); errors where
/// `M` is not positive definite (a joint that moves no mass or inertia).
///
/// # Example: one revolute joint moving a point mass m at distance l: M⁻¹ = 1 / (m l²)
/// ```
/// use limbkin_core::{ChainBuilder, Inertia, JointKind, SE3, Workspace, algo::cholesky::minv_cholesky};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("j", JointKind::Revolute, SE3::identity(), Vector3::z())
///     .body("m", Inertia::point_mass(2.0, Vector3::new(0.5, 0.0, 0.0)))
///     .build().unwrap();
/// let mut ws = Workspace::new(&model);
/// assert!((minv_cholesky(&model, &mut ws, &[0.3]).unwrap()[(0, 0)] - 2.0).abs() < 1e-15);
/// ```
#[doc(alias = "computeMinverse")]
pub fn minv_cholesky<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Matrix<T>> {
    crba(model, ws, q)?;
    let n = model.dof();
    let (m, m_stride) = ws.crba.mass_matrix.raw();
    let (minv, stride) = ws.minv.minv.raw_mut();
    spd_inverse(m, m_stride, minv, stride, n)?;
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

    /// The lower triangle of `A = B Bᵀ + shift · I` for a random `n × n` `B`, column-major
    /// with column stride `stride` and NaN above the diagonal (which must not be read), and
    /// `A` itself as a function of `(i, j)`.
    fn random_spd(
        rng: &mut SplitMix64,
        n: usize,
        stride: usize,
        shift: f64,
    ) -> (Vec<f64>, impl Fn(usize, usize) -> f64) {
        let bm: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let a = move |i: usize, j: usize| -> f64 {
            (0..n).map(|k| bm[i * n + k] * bm[j * n + k]).sum::<f64>()
                + if i == j { shift } else { 0.0 }
        };
        let mut stored = vec![f64::NAN; stride * n];
        for j in 0..n {
            for i in j..n {
                stored[j * stride + i] = a(i, j);
            }
        }
        (stored, a)
    }

    /// `A⁻¹ A = I` for `A = B Bᵀ + ½ I` of sizes 1 to 11 (the arm sizes and beyond),
    /// stored with a column stride larger than `n` and NaN above the diagonal (which must
    /// not be read); the result is exactly symmetric.
    #[test]
    fn inverts_spd_matrices_from_the_lower_triangle() {
        let mut rng = SplitMix64::new(11);
        for n in 1..=11 {
            let stride = n + 3;
            let (mut stored, a) = random_spd(&mut rng, n, stride, 0.5);
            spd_inverse_in_place(&mut stored, stride, n).unwrap();
            let inv = |i: usize, j: usize| stored[j * stride + i];
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(inv(i, j).to_bits(), inv(j, i).to_bits(), "n = {n}");
                    let e: f64 = (0..n).map(|k| inv(i, k) * a(k, j)).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((e - want).abs() < 1e-11, "n = {n}, ({i}, {j}): {e}");
                }
            }
        }
        // a diagonal matrix: the reciprocals, exactly
        let mut d = [4.0, 0.0, f64::NAN, 0.5];
        spd_inverse_in_place(&mut d, 2, 2).unwrap();
        assert_eq!(d, [0.25, 0.0, 0.0, 2.0]);
    }

    /// `spd_inverse` (the unrolled kernels up to `SMALL_SPD`, the slice version beyond)
    /// agrees with the slice version (checked above) to rounding, reads only the lower
    /// triangle and leaves its input alone.
    #[test]
    fn the_unrolled_inverse_agrees_with_the_general_one() {
        let mut rng = SplitMix64::new(13);
        for n in 1..=SMALL_SPD + 2 {
            let stride = n + 1;
            let (a, _) = random_spd(&mut rng, n, stride, 0.5);
            let kept = a.clone();
            let mut general = a.clone();
            spd_inverse_in_place(&mut general, stride, n).unwrap();
            let out_stride = n + 2;
            let mut small = vec![f64::NAN; out_stride * n];
            spd_inverse(&a, stride, &mut small, out_stride, n).unwrap();
            assert!(a.iter().zip(&kept).all(|(p, q)| p.to_bits() == q.to_bits()));
            for j in 0..n {
                for i in 0..n {
                    let (g, s) = (general[j * stride + i], small[j * out_stride + i]);
                    assert!(
                        (g - s).abs() < 1e-12 * g.abs().max(1.0),
                        "n = {n}, ({i}, {j})"
                    );
                    assert_eq!(s.to_bits(), small[i * out_stride + j].to_bits());
                }
            }
        }
        let mut out = [0.0; 4];
        assert!(spd_inverse(&[1.0, 2.0, f64::NAN, 1.0], 2, &mut out, 2, 2).is_err());
        assert!(spd_inverse(&[f64::NAN], 1, &mut out, 1, 1).is_err());
        assert!(spd_inverse(&[-1.0], 1, &mut out, 1, 1).is_err());
    }

    #[test]
    fn the_inverse_rejects_a_matrix_that_is_not_positive_definite() {
        // [[1, 2], [2, 1]] has eigenvalues 3 and −1: the second pivot is 1 − 4 = −3
        assert!(matches!(
            spd_inverse_in_place(&mut [1.0, 2.0, f64::NAN, 1.0], 2, 2),
            Err(Error::Singular(_))
        ));
        assert!(spd_inverse_in_place(&mut [0.0], 1, 1).is_err());
        assert!(spd_inverse_in_place(&mut [f64::NAN], 1, 1).is_err());
        assert!(spd_inverse_in_place(&mut [f64::INFINITY], 1, 1).is_err());
        // positive semidefinite [[1, 1], [1, 1]]: the second pivot is exactly 0
        assert!(spd_inverse_in_place(&mut [1.0, 1.0, f64::NAN, 1.0], 2, 2).is_err());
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
