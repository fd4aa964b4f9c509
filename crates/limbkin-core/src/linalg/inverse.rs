//! Generalised inverses of an `m x n` Jacobian (`m <= 6`), applied to a
//! task-space vector `b ∈ R^m` to give joint-space `x = A^# b ∈ R^n`, all
//! without allocation.
//!
//! # Mathematics
//!
//! With the SVD `A = Σ_i σ_i u_i v_iᵀ` (from [`super::svd::svd`]) every
//! inverse here is a *spectral filter*
//!
//! ```text
//! x = Σ_{i<p} φ(σ_i) (u_iᵀ b) v_i,        A^# = Σ_{i<p} φ(σ_i) v_i u_iᵀ,   p = min(m, n)
//! ```
//!
//! * **Moore–Penrose** ([`pinv_solve`], [`pinv_matrix`]): `φ(σ) = 1/σ` for
//!   `σ > rcond · σ_max`, else `0`.  `x` is the minimum-norm least-squares
//!   solution of `A x ≈ b` (Penrose 1955; Golub & Van Loan §5.5).  The
//!   default `rcond` is `max(m, n) · ε`, matching
//!   [`super::svd::default_rank_tolerance`].
//! * **Damped least squares** ([`dls_solve`], [`dls_matrix`]):
//!   `φ(σ) = σ / (σ² + λ²)`, i.e. `x = argmin ‖A x − b‖² + λ² ‖x‖²
//!   = Aᵀ (A Aᵀ + λ² I)⁻¹ b` (Nakamura & Hanafusa 1986; Wampler 1986).
//! * **Adaptive damping** ([`adaptive_damping`], [`dls_adaptive_solve`]):
//!   `λ² = (1 − (σ_min/ε)²) λ_max²` inside the singular region
//!   `σ_min < ε`, and `λ = 0` outside it (Maciejewski & Klein 1988 proposed
//!   tying the damping to the estimated smallest singular value; this
//!   particular law is the one of Chiaverini, Siciliano & Egeland 1994 and
//!   Chiaverini 1997).
//! * **Weighted pseudo-inverse** ([`weighted_pinv_solve`]): for joint
//!   weights `W = diag(w)`, `w_i > 0`, the minimiser of `xᵀ W x` among the
//!   least-squares solutions of `A x ≈ b` is
//!   `x = W^{-1/2} (A W^{-1/2})⁺ b`, which equals
//!   `W⁻¹ Aᵀ (A W⁻¹ Aᵀ)⁻¹ b` when `A` has full row rank (Whitney 1969;
//!   Ben-Israel & Greville 2003).
//! * **Null-space projection** ([`nullspace_project`]):
//!   `(I − A⁺A) z = Σ_{i ≥ r} v_i v_iᵀ z` with `r` the numerical rank, the
//!   self-motion term of Liégeois (1977).
//! * **Square solve** ([`inverse_solve`]): Gaussian elimination with partial
//!   (row) pivoting, `P A = L U` (Golub & Van Loan §3.4), with a
//!   relative pivot test, see [`lu_pivot_tolerance`].
//!
//! # Sources
//!
//! * R. Penrose, "A generalized inverse for matrices", Proc. Cambridge
//!   Philos. Soc. 51:406–413, 1955.
//! * Y. Nakamura, H. Hanafusa, "Inverse kinematic solutions with singularity
//!   robustness for robot manipulator control", ASME J. Dyn. Syst. Meas.
//!   Control 108:163–171, 1986.
//! * C. W. Wampler, "Manipulator inverse kinematic solutions based on vector
//!   formulations and damped least-squares methods", IEEE Trans. Syst. Man
//!   Cybern. 16(1):93–101, 1986.
//! * A. A. Maciejewski, C. A. Klein, "Numerical filtering for the operation of
//!   robotic manipulators through kinematically singular configurations",
//!   J. Robotic Systems 5(6):527–552, 1988.
//! * S. Chiaverini, B. Siciliano, O. Egeland, "Review of the damped
//!   least-squares inverse kinematics with experiments on an industrial robot
//!   manipulator", IEEE Trans. Control Syst. Technol. 2(2):123–134, 1994.
//! * S. Chiaverini, "Singularity-robust task-priority redundancy resolution
//!   for real-time kinematic control of robot manipulators", IEEE Trans.
//!   Robot. Autom. 13(3):398–410, 1997.
//! * D. E. Whitney, "Resolved motion rate control of manipulators and human
//!   prostheses", IEEE Trans. Man-Mach. Syst. 10(2):47–53, 1969.
//! * A. Ben-Israel, T. N. E. Greville, *Generalized Inverses*, 2nd ed.,
//!   Springer, 2003.
//! * A. Liégeois, "Automatic supervisory control of the configuration and
//!   behavior of multibody mechanisms", IEEE Trans. Syst. Man Cybern.
//!   7(12):868–871, 1977.
//! * G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., 2013.

use nalgebra::{DMatrixView, DMatrixViewMut, Matrix6, RealField, Vector6};

use super::svd::{default_rank_tolerance, from_usize, svd_in_place, SvdRef};
use super::LinalgError;

/// Checks `b.len() == m` and `x.len() == n`.
fn check_rhs<T: RealField + Copy>(
    svd: &SvdRef<'_, T>,
    b: &[T],
    x: &[T],
) -> Result<(), LinalgError> {
    if b.len() != svd.nrows() || x.len() != svd.ncols() {
        return Err(LinalgError::DimensionMismatch);
    }
    Ok(())
}

/// `x = Σ_i φ(σ_i) (u_iᵀ b) v_i`; terms with `φ = 0` are skipped.
fn filtered_apply<T: RealField + Copy>(
    svd: &SvdRef<'_, T>,
    b: &[T],
    x: &mut [T],
    phi: impl Fn(T) -> T,
) {
    let (u, sigma, v) = (svd.u(), svd.sigma(), svd.v());
    x.fill(T::zero());
    for i in 0..svd.min_dim() {
        let f = phi(sigma[i]);
        if f == T::zero() {
            continue;
        }
        let mut c = T::zero();
        for (row, &bk) in b.iter().enumerate() {
            c += u[(row, i)] * bk;
        }
        let c = c * f;
        for (xj, &vji) in x.iter_mut().zip(v.column(i).as_slice()) {
            *xj += c * vji;
        }
    }
}

/// `out = Σ_i φ(σ_i) v_i u_iᵀ` (`n x m`).
fn filtered_matrix<T: RealField + Copy>(
    svd: &SvdRef<'_, T>,
    mut out: DMatrixViewMut<'_, T>,
    phi: impl Fn(T) -> T,
) -> Result<(), LinalgError> {
    let (m, n) = (svd.nrows(), svd.ncols());
    if out.shape() != (n, m) {
        return Err(LinalgError::DimensionMismatch);
    }
    let (u, sigma, v) = (svd.u(), svd.sigma(), svd.v());
    out.fill(T::zero());
    for i in 0..svd.min_dim() {
        let f = phi(sigma[i]);
        if f == T::zero() {
            continue;
        }
        let vi = v.column(i);
        let vi = vi.as_slice();
        for c in 0..m {
            let coef = f * u[(c, i)];
            let mut oc = out.column_mut(c);
            for (o, &vj) in oc.as_mut_slice().iter_mut().zip(vi) {
                *o += coef * vj;
            }
        }
    }
    Ok(())
}

/// Absolute cut-off `rcond · σ_max` (default `rcond = max(m, n) · ε`).
fn pinv_threshold<T: RealField + Copy>(
    svd: &SvdRef<'_, T>,
    rcond: Option<T>,
) -> Result<T, LinalgError> {
    let smax = svd.sigma_max();
    match rcond {
        None => Ok(default_rank_tolerance(smax, svd.nrows(), svd.ncols())),
        Some(r) if r >= T::zero() && r.is_finite() => Ok(r * smax),
        Some(_) => Err(LinalgError::InvalidTolerance),
    }
}

/// Moore–Penrose solve `x = A⁺ b` from an SVD of the `m x n` matrix `A`.
///
/// Singular values `σ_i <= rcond · σ_max` are treated as zero; `rcond =
/// None` means `max(m, n) · ε`.  (`rcond = Some(0)` inverts every nonzero
/// singular value, including rounding noise, and can overflow.)  `b` has length `m`, `x` length `n`.
/// Returns the number of singular values used (the effective rank).
/// Errors: [`LinalgError::DimensionMismatch`],
/// [`LinalgError::InvalidTolerance`] (negative or non-finite `rcond`).
pub fn pinv_solve<T: RealField + Copy>(
    svd: SvdRef<'_, T>,
    b: &[T],
    rcond: Option<T>,
    x: &mut [T],
) -> Result<usize, LinalgError> {
    check_rhs(&svd, b, x)?;
    let thr = pinv_threshold(&svd, rcond)?;
    filtered_apply(
        &svd,
        b,
        x,
        |s| if s > thr { T::one() / s } else { T::zero() },
    );
    Ok(svd
        .sigma()
        .iter()
        .take(svd.min_dim())
        .filter(|&&s| s > thr)
        .count())
}

/// Writes the full Moore–Penrose pseudo-inverse `A⁺ = Σ_{σ_i > rcond σ_max}
/// v_i u_iᵀ / σ_i` into `out` (`n x m`).  Same cut-off rule and return value
/// as [`pinv_solve`].
pub fn pinv_matrix<T: RealField + Copy>(
    svd: SvdRef<'_, T>,
    rcond: Option<T>,
    out: DMatrixViewMut<'_, T>,
) -> Result<usize, LinalgError> {
    let thr = pinv_threshold(&svd, rcond)?;
    filtered_matrix(
        &svd,
        out,
        |s| if s > thr { T::one() / s } else { T::zero() },
    )?;
    Ok(svd
        .sigma()
        .iter()
        .take(svd.min_dim())
        .filter(|&&s| s > thr)
        .count())
}

/// Checks a damping factor `λ > 0`, finite.
fn check_lambda<T: RealField + Copy>(lambda: T) -> Result<(), LinalgError> {
    if lambda > T::zero() && lambda.is_finite() {
        Ok(())
    } else {
        Err(LinalgError::InvalidDamping)
    }
}

/// Damped least-squares solve with fixed damping `λ > 0`:
/// `x = Σ_i σ_i / (σ_i² + λ²) (u_iᵀ b) v_i = Aᵀ (A Aᵀ + λ² I)⁻¹ b`.
///
/// Errors: [`LinalgError::InvalidDamping`] if `λ` is not positive and
/// finite, [`LinalgError::DimensionMismatch`].
pub fn dls_solve<T: RealField + Copy>(
    svd: SvdRef<'_, T>,
    b: &[T],
    lambda: T,
    x: &mut [T],
) -> Result<(), LinalgError> {
    check_lambda(lambda)?;
    check_rhs(&svd, b, x)?;
    let l2 = lambda * lambda;
    filtered_apply(&svd, b, x, |s| s / (s * s + l2));
    Ok(())
}

/// Writes the damped least-squares inverse
/// `A^#_λ = Σ_i σ_i / (σ_i² + λ²) v_i u_iᵀ = Aᵀ (A Aᵀ + λ² I)⁻¹` into `out`
/// (`n x m`).  Errors as [`dls_solve`].
pub fn dls_matrix<T: RealField + Copy>(
    svd: SvdRef<'_, T>,
    lambda: T,
    out: DMatrixViewMut<'_, T>,
) -> Result<(), LinalgError> {
    check_lambda(lambda)?;
    let l2 = lambda * lambda;
    filtered_matrix(&svd, out, |s| s / (s * s + l2))
}

/// Adaptive damping factor (Maciejewski & Klein 1988; Chiaverini et al. 1994,
/// Chiaverini 1997):
///
/// ```text
/// λ² = (1 − (σ_min / ε)²) · λ_max²   if σ_min < ε,
/// λ² = 0                             otherwise,
/// ```
///
/// returning `λ` (not `λ²`).  `ε` is the width of the singular region and
/// `λ_max` the damping at the singularity (its absolute value is used).  The
/// result is continuous in `σ_min` and lies in `[0, |λ_max|]`.  For
/// `ε <= 0` the singular region is empty and `0` is returned.
pub fn adaptive_damping<T: RealField + Copy>(sigma_min: T, epsilon: T, lambda_max: T) -> T {
    if sigma_min < epsilon {
        let r = sigma_min / epsilon;
        (T::one() - r * r).max(T::zero()).sqrt() * lambda_max.abs()
    } else {
        T::zero()
    }
}

/// Damped least-squares solve with the damping of [`adaptive_damping`]
/// evaluated at `σ_min = σ_p`, `p = min(m, n)`.  Outside the singular region
/// (`λ = 0`) this is the undamped pseudo-inverse (zero singular values are
/// then skipped, not inverted).  Returns the damping `λ` used.
///
/// Errors: [`LinalgError::InvalidDamping`] unless `epsilon > 0` and
/// `lambda_max >= 0` (both finite); [`LinalgError::DimensionMismatch`].
pub fn dls_adaptive_solve<T: RealField + Copy>(
    svd: SvdRef<'_, T>,
    b: &[T],
    epsilon: T,
    lambda_max: T,
    x: &mut [T],
) -> Result<T, LinalgError> {
    if !(epsilon > T::zero()
        && epsilon.is_finite()
        && lambda_max >= T::zero()
        && lambda_max.is_finite())
    {
        return Err(LinalgError::InvalidDamping);
    }
    check_rhs(&svd, b, x)?;
    let lambda = adaptive_damping(svd.sigma_min(), epsilon, lambda_max);
    let l2 = lambda * lambda;
    filtered_apply(&svd, b, x, |s| {
        let d = s * s + l2;
        if d > T::zero() {
            s / d
        } else {
            T::zero()
        }
    });
    Ok(lambda)
}

/// Weighted minimum-norm solve: among the least-squares solutions of
/// `A x ≈ b` returns the one minimising `Σ_i w_i x_i²`,
/// `x = W^{-1/2} (A W^{-1/2})⁺ b`, `W = diag(weights)`.
///
/// Computes the SVD of `A W^{-1/2}` internally, so it needs the same scratch
/// as [`super::svd::svd`]: `work` (`m x n`) and `v` (`n x n`), both
/// overwritten (on return `v` holds the right singular vectors of
/// `A W^{-1/2}`).  `rcond` is applied to the singular values of
/// `A W^{-1/2}` as in [`pinv_solve`].  Returns the effective rank.
///
/// Errors: [`LinalgError::InvalidWeight`] (a weight not positive and finite),
/// shape errors, and those of [`super::svd::svd`].
#[allow(clippy::too_many_arguments)]
pub fn weighted_pinv_solve<T: RealField + Copy>(
    a: DMatrixView<'_, T>,
    weights: &[T],
    b: &[T],
    rcond: Option<T>,
    mut work: DMatrixViewMut<'_, T>,
    mut v: DMatrixViewMut<'_, T>,
    x: &mut [T],
) -> Result<usize, LinalgError> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 || m > super::svd::MAX_ROWS {
        return Err(LinalgError::InvalidDimensions);
    }
    if work.shape() != (m, n) || weights.len() != n || b.len() != m || x.len() != n {
        return Err(LinalgError::DimensionMismatch);
    }
    for &wi in weights {
        if !(wi > T::zero() && wi.is_finite()) {
            return Err(LinalgError::InvalidWeight);
        }
    }
    for (j, &wj) in weights.iter().enumerate() {
        let s = T::one() / wj.sqrt();
        let src = a.column(j);
        let mut dst = work.column_mut(j);
        for (d, &sv) in dst.as_mut_slice().iter_mut().zip(src.as_slice()) {
            *d = sv * s;
        }
    }
    let mut u = Matrix6::<T>::zeros();
    let mut sigma = Vector6::<T>::zeros();
    svd_in_place(work, &mut u, &mut sigma, v.as_view_mut())?;
    let r = pinv_solve(SvdRef::new(m, &u, &sigma, v.as_view())?, b, rcond, x)?;
    for (xj, &wj) in x.iter_mut().zip(weights) {
        *xj /= wj.sqrt();
    }
    Ok(r)
}

/// Null-space projection `out = (I − A⁺A) z = Σ_{i ≥ rank} v_i (v_iᵀ z)`.
///
/// `rank` is the numerical rank (e.g. from [`super::svd::rank`]); the
/// columns `v_rank, …, v_{n−1}` of the SVD's `V` span the null space.
/// `z` and `out` have length `n`.  The result satisfies `A out ≈ 0` and the
/// map is an orthogonal projector (idempotent, symmetric).
///
/// Errors: [`LinalgError::InvalidRank`] if `rank > min(m, n)`,
/// [`LinalgError::DimensionMismatch`].
pub fn nullspace_project<T: RealField + Copy>(
    svd: SvdRef<'_, T>,
    rank: usize,
    z: &[T],
    out: &mut [T],
) -> Result<(), LinalgError> {
    let n = svd.ncols();
    if z.len() != n || out.len() != n {
        return Err(LinalgError::DimensionMismatch);
    }
    if rank > svd.min_dim() {
        return Err(LinalgError::InvalidRank);
    }
    let v = svd.v();
    out.fill(T::zero());
    for i in rank..n {
        let vi = v.column(i);
        let vi = vi.as_slice();
        let mut c = T::zero();
        for (&a, &b) in vi.iter().zip(z) {
            c += a * b;
        }
        for (o, &a) in out.iter_mut().zip(vi) {
            *o += c * a;
        }
    }
    Ok(())
}

/// Pivot tolerance of [`inverse_solve`]: `n · ε · ‖A‖_∞`, where `‖A‖_∞` is
/// the maximum absolute row sum.  A pivot whose magnitude is `<=` this value
/// makes the matrix numerically singular.
pub fn lu_pivot_tolerance<T: RealField + Copy>(a_norm_inf: T, n: usize) -> T {
    from_usize::<T>(n) * T::default_epsilon() * a_norm_inf
}

/// Solves `A x = b` for square `A` (`n x n`) by LU factorisation with
/// partial pivoting on a copy of `A` in `lu` (`n x n` scratch, overwritten
/// with the factors of the row-permuted matrix).  `b` and `x` have length
/// `n`.
///
/// Errors: [`LinalgError::Singular`] if a pivot satisfies
/// `|u_kk| <= n · ε · ‖A‖_∞` (see [`lu_pivot_tolerance`]; this includes the
/// zero matrix), [`LinalgError::InvalidDimensions`] (empty or non-square
/// `A`), [`LinalgError::DimensionMismatch`], [`LinalgError::NonFinite`].
pub fn inverse_solve<T: RealField + Copy>(
    a: DMatrixView<'_, T>,
    b: &[T],
    mut lu: DMatrixViewMut<'_, T>,
    x: &mut [T],
) -> Result<(), LinalgError> {
    let (n, nc) = a.shape();
    if n == 0 || n != nc {
        return Err(LinalgError::InvalidDimensions);
    }
    if lu.shape() != (n, n) || b.len() != n || x.len() != n {
        return Err(LinalgError::DimensionMismatch);
    }
    let mut norm_inf = T::zero();
    for i in 0..n {
        let mut s = T::zero();
        for j in 0..n {
            let aij = a[(i, j)];
            if !aij.is_finite() {
                return Err(LinalgError::NonFinite);
            }
            s += aij.abs();
        }
        norm_inf = norm_inf.max(s);
    }
    let tol = lu_pivot_tolerance(norm_inf, n);
    lu.copy_from(&a);
    x.copy_from_slice(b);

    for k in 0..n {
        let mut p = k;
        let mut pmax = lu[(k, k)].abs();
        for i in (k + 1)..n {
            let aik = lu[(i, k)].abs();
            if aik > pmax {
                p = i;
                pmax = aik;
            }
        }
        if pmax <= tol {
            return Err(LinalgError::Singular);
        }
        if p != k {
            lu.swap_rows(k, p);
            x.swap(k, p);
        }
        let inv = T::one() / lu[(k, k)];
        for i in (k + 1)..n {
            lu[(i, k)] *= inv;
        }
        for j in (k + 1)..n {
            let ukj = lu[(k, j)];
            if ukj != T::zero() {
                for i in (k + 1)..n {
                    let lik = lu[(i, k)];
                    lu[(i, j)] -= lik * ukj;
                }
            }
        }
        let xk = x[k];
        for i in (k + 1)..n {
            x[i] -= lu[(i, k)] * xk;
        }
    }
    for k in (0..n).rev() {
        let mut s = x[k];
        for j in (k + 1)..n {
            s -= lu[(k, j)] * x[j];
        }
        x[k] = s / lu[(k, k)];
    }
    Ok(())
}
