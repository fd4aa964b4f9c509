//! One-sided (Hestenes) Jacobi singular value decomposition for `m x n`
//! Jacobians with `m <= 6`, without allocation.
//!
//! # Mathematics
//!
//! For `A ∈ R^{m×n}` we compute `A = U Σ Vᵀ` with `U ∈ R^{m×m}` and
//! `V ∈ R^{n×n}` orthogonal and `Σ = diag(σ_1 ≥ … ≥ σ_p ≥ 0)`,
//! `p = min(m, n)`.
//!
//! **One-sided Jacobi (Hestenes 1958).**  Start from `W = A`, `V = I_n` and
//! apply orthogonal transformations from the right, `W ← W J`, `V ← V J`, so
//! that `W = A V` holds throughout, until the columns of `W` are mutually
//! orthogonal.  For a column pair `(i, j)` let `α = ‖w_i‖²`, `β = ‖w_j‖²`,
//! `γ = w_iᵀ w_j`.  The plane rotation that makes the pair orthogonal is the
//! Jacobi rotation of the 2×2 Gram matrix `[[α, γ], [γ, β]]`:
//!
//! ```text
//! ζ = (β − α) / (2γ),   t = sign(ζ) / (|ζ| + √(1 + ζ²)),
//! c = 1 / √(1 + t²),    s = c t,
//! w_i ← c w_i − s w_j,  w_j ← s w_i + c w_j      (same for v_i, v_j)
//! ```
//!
//! (the smaller root `t`, so `|θ| ≤ π/4`; Rutishauser's formulation as used by
//! Demmel & Veselić 1992; `rotation` evaluates it in one of four
//! algebraically equivalent ways, most without square roots, see its
//! comment).  A sweep visits all pairs once, in round-robin ("circle") order,
//! so that consecutive pairs are disjoint and their rotations can be
//! computed in a batch.  The iteration stops after the first sweep in which
//! no pair needed a rotation, i.e. every pair satisfies
//!
//! ```text
//! |w_iᵀ w_j| ≤ tol · ‖w_i‖ ‖w_j‖,      tol = √m · ε
//! ```
//!
//! or has a negligible column, `min(‖w_i‖, ‖w_j‖) ≤ ε ‖A‖_F`.  The factor
//! `√m` is the rounding level of a length-`m` dot product; it is the default
//! of LAPACK's `xGESVJ` (Drmač & Veselić 2008).  With plain `ε` the test can
//! fail forever because the computed `γ` itself carries an error of that
//! size.  The negligible-column rule is what lets the iteration terminate
//! when `A` is rank deficient: such columns are driven towards zero, and once
//! they are at rounding level their *direction* is noise, so their relative
//! orthogonality is meaningless.  Such a column has norm below
//! `ε ‖A‖_F ≤ √p · ε σ_max`, i.e. below the default rank tolerance of
//! [`rank`].  At most [`MAX_SWEEPS`] sweeps are performed, otherwise
//! [`LinalgError::NotConverged`] is returned (typically 4–7 sweeps
//! including the final check; at most 9 were seen in 3·10⁶ random and
//! adversarial test matrices).
//!
//! **Preconditioning for `n > m`** (redundant arms).  A wide matrix is first
//! reduced by a row-pivoted LQ factorisation, `A Q = P [L 0]`, computed with
//! Householder reflectors applied from the right to `W` and accumulated into
//! `V` (so `W = A V` still holds): the `n − m` trailing columns of `W` become
//! exactly zero and the corresponding columns of `V` are an orthonormal basis
//! of the null space.  Jacobi then only works on the `m` columns of `L`; this
//! is one-sided Jacobi on `Rᵀ` for the pivoted QR factorisation `Aᵀ P = Q R`,
//! the preconditioning of Drmač & Veselić (2008).  In every case at most
//! `p = min(m, n) <= 6` columns take part in the iteration, so it runs on a
//! 6×6 block on the stack; its rotations are accumulated in a 6×6 matrix `J`
//! that is multiplied into `V` at the end (`V ← V J`).
//!
//! At convergence `W = A V` has mutually orthogonal columns, so
//! `σ_k = ‖w_k‖` and `u_k = w_k / σ_k`.  Columns are then sorted by
//! decreasing norm (as de Rijk 1989 suggests, but once, at the end; the
//! columns of `W` and `J` are swapped together).  The columns of `V` whose
//! `σ_k` is zero (and all `n − m` surplus columns when `n > m`) satisfy
//! `A v_k = w_k ≈ 0` and span the null space of `A` (the self-motion
//! directions of a redundant arm).
//!
//! **Completion of `U`.**  When `A` is rank deficient or `m > n`, fewer than
//! `m` columns `u_k = w_k/σ_k` are available (only columns with
//! `σ_k > ε ‖A‖_F` are used, exactly those that were orthogonalised).  The
//! remaining columns are built by classical Gram–Schmidt run twice ("twice is
//! enough", Giraud, Langou & Rozložník 2005) on the standard basis vector
//! `e_p` whose residual `‖(I − U_k U_kᵀ) e_p‖² = 1 − Σ_q u_{pq}²` is largest
//! (it is at least `(m−k)/m`, so the step is well conditioned).  These
//! columns are the task-space directions in which the tip cannot move.
//!
//! **Scaling.**  The working copy is divided by `max |a_ij|` before the
//! iteration (and `σ` multiplied back afterwards), so squared norms can
//! neither overflow nor underflow harmfully for any finite input.
//!
//! # Sources
//!
//! * M. R. Hestenes, "Inversion of matrices by biorthogonalization and related
//!   results", J. SIAM 6(1):51–90, 1958.
//! * P. P. M. de Rijk, "A one-sided Jacobi algorithm for computing the
//!   singular value decomposition on a vector computer", SIAM J. Sci. Stat.
//!   Comput. 10(2):359–371, 1989 (ordering of the columns by norm).
//! * J. Demmel, K. Veselić, "Jacobi's method is more accurate than QR",
//!   SIAM J. Matrix Anal. Appl. 13(4):1204–1245, 1992.
//! * Z. Drmač, K. Veselić, "New fast and accurate Jacobi SVD algorithm I",
//!   SIAM J. Matrix Anal. Appl. 29(4):1322–1342, 2008 (stopping criterion,
//!   QR preconditioning).
//! * R. P. Brent, F. T. Luk, "The solution of singular-value and symmetric
//!   eigenvalue problems on multiprocessor arrays", SIAM J. Sci. Stat.
//!   Comput. 6(1):69–84, 1985 (round-robin ordering).
//! * L. Giraud, J. Langou, M. Rozložník, "The loss of orthogonality in the
//!   Gram–Schmidt orthogonalization process", Comput. Math. Appl.
//!   50:1069–1075, 2005.
//! * G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., 2013,
//!   §5.1 (Householder reflections), §8.6 (Jacobi SVD).

use nalgebra::{DMatrixView, DMatrixViewMut, Matrix6, RealField, Vector6};

use super::LinalgError;

/// Maximum number of task rows `m` supported (a spatial twist has 6).
pub const MAX_ROWS: usize = 6;

/// Maximum number of Jacobi sweeps before [`LinalgError::NotConverged`].
pub const MAX_SWEEPS: usize = 60;

/// Diagnostics returned by [`svd`] / [`svd_in_place`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SvdInfo {
    /// Number of sweeps performed, including the final sweep that found
    /// every pair orthogonal (0 for the zero matrix, 1 for `n = 1`).
    pub sweeps: usize,
    /// Total number of plane rotations applied.
    pub rotations: usize,
}

/// Converts a small `usize` to the scalar type (exact for the sizes used
/// here).
#[inline]
pub(crate) fn from_usize<T: RealField + Copy>(k: usize) -> T {
    nalgebra::convert::<f64, T>(k as f64)
}

/// Jacobi rotation `(c, s)` annihilating `γ` in the Gram matrix
/// `[[α, γ], [γ, β]]`: `t = s/c` is the root of smaller magnitude of
/// `t² + 2ζt − 1 = 0`, `ζ = (β − α)/(2γ)`.  With `d = β − α`, `g = 2γ`,
/// `u = 1/(2ζ) = γ/d`, four algebraically equivalent evaluations are used,
/// chosen for speed and range (`big_zeta = 1/√ε`, `series_zeta = 1000`):
///
/// * `|ζ| > 1/√ε`: `c = 1`, `s = t = u` (exact to working precision, since
///   `√(1 + ζ²)` rounds to `|ζ|` and `1 + t²` to 1);
/// * `|ζ| > 1000` (`|u| < 1/2000`): the series `t = u − u³ + 2u⁵ − …`,
///   `c = 1 − t²/2 + 3t⁴/8 − …` truncated after the terms shown (relative
///   error below `5u⁶ < 1e-19`, under `ε` of `f64`);
/// * `max(|d|, |g|) ≥ ε`: `r = √(d² + g²)`, `q = √(2r(r + |d|))`,
///   `c = (r + |d|)/q`, `s = sign(d) g / q` (`d² + g²` neither overflows nor
///   underflows for the scaled data);
/// * otherwise the textbook `t = sign(ζ)/(|ζ| + √(1 + ζ²))`,
///   `c = 1/√(1 + t²)`, `s = c t`.
///
/// The first two cases are the common ones in the final sweeps and need no
/// square root.
#[inline]
fn rotation<T: RealField + Copy>(
    alpha: T,
    beta: T,
    gamma: T,
    big_zeta: T,
    series_zeta: T,
) -> (T, T) {
    let one = T::one();
    let d = beta - alpha;
    let g = gamma + gamma;
    let ad = d.abs();
    let ag = g.abs();
    if ad > ag * big_zeta {
        return (one, gamma / d);
    }
    if ad > ag * series_zeta {
        let u = gamma / d;
        let u2 = u * u;
        let t = u * (one - u2 + (u2 + u2) * u2);
        let t2 = t * t;
        let half = nalgebra::convert::<f64, T>(0.5);
        let three_eighths = nalgebra::convert::<f64, T>(0.375);
        let c = one - t2 * (half - three_eighths * t2);
        return (c, c * t);
    }
    if ad.max(ag) >= T::default_epsilon() {
        let sgn = if d >= T::zero() { one } else { -one };
        let r = (d * d + g * g).sqrt();
        let rd = r + ad;
        let inv_q = one / ((r + r) * rd).sqrt();
        (rd * inv_q, sgn * g * inv_q)
    } else {
        let zeta = d / g;
        let sz = if zeta >= T::zero() { one } else { -one };
        let t = sz / (zeta.abs() + (one + zeta * zeta).sqrt());
        let c = one / (one + t * t).sqrt();
        (c, c * t)
    }
}

/// A column of at most six entries (rows beyond `m` are zero).
type Col<T> = [T; MAX_ROWS];
/// A column-major 6x6 block, `b[col][row]`.
type Block<T> = [Col<T>; MAX_ROWS];

/// `(‖x‖², ‖y‖², xᵀy)` in one pass over fixed-length columns, with two
/// partial sums per quantity (shorter dependency chains; 2-wide SIMD).
#[inline(always)]
fn gram<T: RealField + Copy>(x: &Col<T>, y: &Col<T>) -> (T, T, T) {
    let z = T::zero();
    let (mut a0, mut a1, mut b0, mut b1, mut g0, mut g1) = (z, z, z, z, z, z);
    for k in 0..MAX_ROWS / 2 {
        let (x0, x1, y0, y1) = (x[2 * k], x[2 * k + 1], y[2 * k], y[2 * k + 1]);
        a0 += x0 * x0;
        a1 += x1 * x1;
        b0 += y0 * y0;
        b1 += y1 * y1;
        g0 += x0 * y0;
        g1 += x1 * y1;
    }
    (a0 + a1, b0 + b1, g0 + g1)
}

/// Sum of squares of a fixed-length column.
#[inline(always)]
fn col_norm2<T: RealField + Copy>(x: &Col<T>) -> T {
    let (mut a0, mut a1) = (T::zero(), T::zero());
    for k in 0..MAX_ROWS / 2 {
        a0 += x[2 * k] * x[2 * k];
        a1 += x[2 * k + 1] * x[2 * k + 1];
    }
    a0 + a1
}

/// Applies the plane rotation `[x y] ← [x y] [[c, s], [−s, c]]`.
#[inline(always)]
fn rotate<T: RealField + Copy>(x: &mut Col<T>, y: &mut Col<T>, c: T, s: T) {
    for (xi, yi) in x.iter_mut().zip(y.iter_mut()) {
        let a = *xi;
        let b = *yi;
        *xi = c * a - s * b;
        *yi = s * a + c * b;
    }
}

/// Copies `src` (at most six entries) into the head of `dst`, inline (a
/// runtime-length `copy_from_slice` becomes a `memcpy` call, which costs more
/// than the copy at this size).
#[inline(always)]
fn load_col<T: Copy>(dst: &mut Col<T>, src: &[T]) {
    for (i, d) in dst.iter_mut().enumerate() {
        if i < src.len() {
            *d = src[i];
        }
    }
}

/// Copies the head of `src` into `dst` (at most six entries), inline.
#[inline(always)]
fn store_col<T: Copy>(dst: &mut [T], src: &Col<T>) {
    for (i, &x) in src.iter().enumerate() {
        if i < dst.len() {
            dst[i] = x;
        }
    }
}

/// Two distinct columns `i < j` of a block, mutably.
#[inline(always)]
fn pair_mut<T>(b: &mut Block<T>, i: usize, j: usize) -> (&mut Col<T>, &mut Col<T>) {
    let (lo, hi) = b.split_at_mut(j);
    (&mut lo[i], &mut hi[0])
}

/// Number of disjoint pairs whose rotations are computed before being
/// applied.
const BATCH: usize = 3;

/// Circle method: keep `slots[0]`, rotate `slots[1..nn]` by one place.
/// Round `r` pairs `slots[k]` with `slots[nn − 1 − k]`, `k < nn/2`.
#[inline(always)]
fn next_round(slots: &mut [usize; MAX_ROWS], nn: usize) {
    let last = slots[nn - 1];
    for i in (2..nn).rev() {
        slots[i] = slots[i - 1];
    }
    slots[1] = last;
}

/// Parameters of the stopping rule, see the module documentation.
struct Thresholds<T> {
    /// Squared norm below which a column is negligible (`ε² ‖A‖_F²`).
    small2: T,
    /// Squared orthogonality tolerance (`m ε²`).
    tol2: T,
    /// `1/√ε`, see [`rotation`].
    big_zeta: T,
    /// `1000`, see [`rotation`].
    series_zeta: T,
}

/// Cyclic one-sided Jacobi on the first `nc` columns of `w` (at most 6x6,
/// zero padded), accumulating the rotations into `j` (`w ← w J`,
/// `j ← j J`).
#[inline(never)]
fn jacobi<T: RealField + Copy>(
    w: &mut Block<T>,
    j: &mut Block<T>,
    nc: usize,
    th: &Thresholds<T>,
) -> Result<SvdInfo, LinalgError> {
    // Slots of the round-robin tournament (a dummy column when nc is odd).
    let nn = nc + (nc & 1);
    let mut info = SvdInfo::default();
    loop {
        if info.sweeps == MAX_SWEEPS {
            return Err(LinalgError::NotConverged {
                sweeps: info.sweeps,
            });
        }
        info.sweeps += 1;
        let mut rotated = false;
        // Round-robin ("circle method") ordering: each of the nn − 1 rounds
        // pairs every column with exactly one other, so the pairs of a round
        // are disjoint.  Their rotations commute, which lets us evaluate the
        // rotation parameters of several pairs before applying any of them
        // (independent dependency chains, good instruction-level
        // parallelism).  A sweep visits all nc(nc−1)/2 pairs.
        // slots[0] stays fixed, slots[1..nn] rotate by one place per round.
        let mut slots = [0usize, 1, 2, 3, 4, 5];
        for _round in 0..nn.saturating_sub(1) {
            let mut k = 0;
            while k < nn / 2 {
                let mut batch = [(0usize, 0usize, T::zero(), T::zero()); BATCH];
                let mut nb = 0;
                while nb < BATCH && k < nn / 2 {
                    let (p, q) = (slots[k], slots[nn - 1 - k]);
                    k += 1;
                    if p >= nc || q >= nc {
                        continue;
                    }
                    let (ci, cj) = if p < q { (p, q) } else { (q, p) };
                    let (alpha, beta, gamma) = gram(&w[ci], &w[cj]);
                    if alpha <= th.small2 || beta <= th.small2 {
                        continue;
                    }
                    if gamma * gamma <= th.tol2 * alpha * beta {
                        continue;
                    }
                    let (c, s) = rotation(alpha, beta, gamma, th.big_zeta, th.series_zeta);
                    batch[nb] = (ci, cj, c, s);
                    nb += 1;
                }
                for &(ci, cj, c, s) in &batch[..nb] {
                    let (x, y) = pair_mut(w, ci, cj);
                    rotate(x, y, c, s);
                    let (x, y) = pair_mut(j, ci, cj);
                    rotate(x, y, c, s);
                }
                if nb > 0 {
                    rotated = true;
                    info.rotations += nb;
                }
            }
            next_round(&mut slots, nn);
        }
        if !rotated {
            return Ok(info);
        }
    }
}

/// Computes the SVD `A = U Σ Vᵀ` of an `m x n` matrix (`1 <= m <= 6`,
/// `n >= 1`) by one-sided Jacobi, without allocation.
///
/// * `a`: the `m x n` input (not modified);
/// * `work`: `m x n` scratch, overwritten (contents unspecified on return);
/// * `u`: on success the top-left `m x m` block is orthogonal.  Column `k`
///   is `A v_k / σ_k` when `σ_k > ε ‖A‖_F`; the remaining columns (and all
///   `k >= n`) complete an orthonormal basis of `R^m` by Gram–Schmidt.  The
///   columns `k >= rank` span the task directions in which the tip cannot
///   move (`u_kᵀ A ≈ 0`).  The rest of `u` is set to the identity, so the
///   whole 6×6 matrix is orthogonal;
/// * `sigma`: the `p = min(m, n)` singular values in descending order in
///   `sigma[0..p]`, zeros in the remaining entries;
/// * `v`: `n x n`, orthogonal; column `k` pairs with `sigma[k]` for `k < p`,
///   and the columns of zero (and surplus, `k >= m`) singular values span
///   the null space of `A`.
///
/// See the [module documentation](self) for the algorithm and its stopping
/// rule.  Errors: [`LinalgError::InvalidDimensions`] (`m = 0`, `n = 0` or
/// `m > 6`), [`LinalgError::DimensionMismatch`] (`work` not `m x n`, `v` not
/// `n x n`), [`LinalgError::NonFinite`], [`LinalgError::NotConverged`]; on
/// error the contents of the outputs are unspecified.
///
/// ```
/// use nalgebra::{DMatrixView, DMatrixViewMut, Matrix6, Vector6};
/// // planar 2R arm (l1 = l2 = 1) at q1 = 0, q2 = 0: fully stretched
/// let a = [0.0, 2.0, 0.0, 1.0]; // column-major [[-s1-s12, -s12], [c1+c12, c12]]
/// let (mut w, mut v) = ([0.0; 4], [0.0; 4]);
/// let (mut u, mut s) = (Matrix6::zeros(), Vector6::zeros());
/// limbkin_core::linalg::svd(
///     DMatrixView::from_slice(&a, 2, 2),
///     DMatrixViewMut::from_slice(&mut w, 2, 2),
///     &mut u,
///     &mut s,
///     DMatrixViewMut::from_slice(&mut v, 2, 2),
/// )
/// .unwrap();
/// assert!((s[0] - 5f64.sqrt()).abs() < 1e-15 && s[1] < 1e-15);
/// assert_eq!(limbkin_core::linalg::rank(&s, 2, 2, None).0, 1);
/// // the lost task direction is radial, ±(c1, s1) = ±(1, 0)
/// assert!((u[(0, 1)].abs() - 1.0).abs() < 1e-15);
/// ```
pub fn svd<T: RealField + Copy>(
    a: DMatrixView<'_, T>,
    mut work: DMatrixViewMut<'_, T>,
    u: &mut Matrix6<T>,
    sigma: &mut Vector6<T>,
    v: DMatrixViewMut<'_, T>,
) -> Result<SvdInfo, LinalgError> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 || m > MAX_ROWS {
        return Err(LinalgError::InvalidDimensions);
    }
    if work.shape() != (m, n) {
        return Err(LinalgError::DimensionMismatch);
    }
    if v.shape() != (n, n) {
        return Err(LinalgError::DimensionMismatch);
    }
    // Copy, finiteness check and max |a_ij| in one pass.
    let mut amax = T::zero();
    for c in 0..n {
        let src = a.column(c);
        let mut dst = work.column_mut(c);
        for (d, &x) in dst.as_mut_slice().iter_mut().zip(src.as_slice()) {
            *d = x;
            amax = scan(amax, x)?;
        }
    }
    svd_core(work, u, sigma, v, amax)
}

/// One step of the `max |x|` scan that also rejects non-finite values.
#[inline(always)]
fn scan<T: RealField + Copy>(amax: T, x: T) -> Result<T, LinalgError> {
    if !x.is_finite() {
        return Err(LinalgError::NonFinite);
    }
    let ax = x.abs();
    Ok(if ax > amax { ax } else { amax })
}

/// Same as [`svd`], but the matrix `A` is passed in `work` itself (saving a
/// copy when the caller can assemble the Jacobian directly into the scratch
/// buffer).  `work` is overwritten; its contents on return are unspecified.
pub fn svd_in_place<T: RealField + Copy>(
    w: DMatrixViewMut<'_, T>,
    u: &mut Matrix6<T>,
    sigma: &mut Vector6<T>,
    v: DMatrixViewMut<'_, T>,
) -> Result<SvdInfo, LinalgError> {
    let (m, n) = w.shape();
    if m == 0 || n == 0 || m > MAX_ROWS {
        return Err(LinalgError::InvalidDimensions);
    }
    if v.shape() != (n, n) {
        return Err(LinalgError::DimensionMismatch);
    }

    let mut amax = T::zero();
    for c in 0..n {
        for &x in w.column(c).as_slice() {
            amax = scan(amax, x)?;
        }
    }
    svd_core(w, u, sigma, v, amax)
}

/// Shared body of [`svd`] and [`svd_in_place`]: `w` holds `A` (finite,
/// checked), `amax = max |a_ij|`, shapes validated.
fn svd_core<T: RealField + Copy>(
    mut w: DMatrixViewMut<'_, T>,
    u: &mut Matrix6<T>,
    sigma: &mut Vector6<T>,
    mut v: DMatrixViewMut<'_, T>,
    amax: T,
) -> Result<SvdInfo, LinalgError> {
    let (m, n) = w.shape();
    for c in 0..n {
        let mut col = v.column_mut(c);
        let col = col.as_mut_slice();
        col.fill(T::zero());
        col[c] = T::one();
    }
    *u = Matrix6::identity();
    *sigma = Vector6::zeros();
    if amax == T::zero() {
        // Zero matrix: U = I, Σ = 0, V = I is an exact SVD.
        return Ok(SvdInfo::default());
    }
    // Scale by 1/amax (by division if the reciprocal overflows).
    let inv = T::one() / amax;
    let use_inv = inv.is_finite();
    let mut rows2 = [T::zero(); MAX_ROWS];
    for c in 0..n {
        let mut col = w.column_mut(c);
        for (x, r2) in col.as_mut_slice().iter_mut().zip(rows2.iter_mut()) {
            if use_inv {
                *x *= inv;
            } else {
                *x /= amax;
            }
            *r2 += *x * *x;
        }
    }
    let fro2 = rows2.iter().fold(T::zero(), |acc, &x| acc + x);

    let eps = T::default_epsilon();
    let th = Thresholds {
        small2: eps * eps * fro2,
        tol2: from_usize::<T>(m) * eps * eps,
        big_zeta: T::one() / eps.sqrt(),
        series_zeta: nalgebra::convert::<f64, T>(1000.0),
    };

    // For n > m, compress to m nonzero columns by a row-pivoted LQ
    // factorisation (V ← Q); afterwards at most p = min(m, n) <= 6 columns
    // are active and the iteration runs on a 6x6 stack block.
    let p = m.min(n);
    if n > m {
        lq_precondition(&mut w, &mut v, th.small2);
    }
    let mut wl: Block<T> = [[T::zero(); MAX_ROWS]; MAX_ROWS];
    for (c, col) in wl.iter_mut().enumerate().take(p) {
        load_col(col, w.column(c).as_slice());
    }
    let mut jl: Block<T> = [[T::zero(); MAX_ROWS]; MAX_ROWS];
    for (c, col) in jl.iter_mut().enumerate() {
        col[c] = T::one();
    }

    let info = jacobi(&mut wl, &mut jl, p, &th)?;

    // Sort by decreasing column norm (selection sort on ≤ 6 columns).
    let mut norms = [T::zero(); MAX_ROWS];
    for c in 0..p {
        norms[c] = col_norm2(&wl[c]);
    }
    for k in 0..p {
        let mut best = k;
        for c in (k + 1)..p {
            if norms[c] > norms[best] {
                best = c;
            }
        }
        if best != k {
            wl.swap(k, best);
            jl.swap(k, best);
            norms.swap(k, best);
        }
        sigma[k] = norms[k].sqrt();
    }

    // V[:, 0..p] ← V[:, 0..p] · J.
    apply_block(&mut v, &jl, p);

    // U columns from the orthogonalised W (only non-negligible ones).
    let mut r = 0;
    while r < p && norms[r] > th.small2 {
        let inv = T::one() / sigma[r];
        for row in 0..m {
            u[(row, r)] = wl[r][row] * inv;
        }
        r += 1;
    }
    complete_basis(u, m, r);

    for s in sigma.iter_mut().take(p) {
        *s *= amax;
    }
    Ok(info)
}

/// `V[:, 0..p] ← V[:, 0..p] · J[0..p, 0..p]`, six rows at a time.
fn apply_block<T: RealField + Copy>(v: &mut DMatrixViewMut<'_, T>, j: &Block<T>, p: usize) {
    let n = v.nrows();
    let mut i0 = 0;
    while i0 < n {
        let len = (n - i0).min(MAX_ROWS);
        let mut t: Block<T> = [[T::zero(); MAX_ROWS]; MAX_ROWS];
        for (c, tc) in t.iter_mut().enumerate().take(p) {
            load_col(tc, &v.column(c).as_slice()[i0..i0 + len]);
        }
        for (c2, jc) in j.iter().enumerate().take(p) {
            let mut out = [T::zero(); MAX_ROWS];
            for (tc, &f) in t.iter().zip(jc.iter()).take(p) {
                for (o, &x) in out.iter_mut().zip(tc.iter()) {
                    *o += x * f;
                }
            }
            store_col(&mut v.column_mut(c2).as_mut_slice()[i0..i0 + len], &out);
        }
        i0 += len;
    }
}

/// Row-pivoted LQ preconditioning for `n >= m` (Drmač & Veselić 2008).
///
/// Applies Householder reflectors `H_0 … H_{m−1}` from the right,
/// `W ← W H_k`, `V ← V H_k` (so `W = A V` is preserved), where `H_k`
/// annihilates the entries `k+1..n` of the not yet processed row of `W`
/// whose trailing part `W[i, k..n]` has the largest norm.  Afterwards
/// `W = P L [I_m 0]`-shaped: columns `m..n` are exactly zero and the
/// leading `m x m` block is lower triangular up to the row permutation `P`.
/// One-sided Jacobi on these columns is Jacobi on `Rᵀ` for the pivoted QR
/// `Aᵀ P = Q R`, which converges in markedly fewer sweeps than Jacobi on `A`;
/// the last `n − m` columns of `V` are then an orthonormal null-space basis.
#[inline(never)]
fn lq_precondition<T: RealField + Copy>(
    w: &mut DMatrixViewMut<'_, T>,
    v: &mut DMatrixViewMut<'_, T>,
    small2: T,
) {
    let (m, n) = w.shape();
    let mut done = [false; MAX_ROWS];
    for k in 0..m {
        // Pivot row: the remaining row with the largest trailing norm.
        let mut rn = [T::zero(); MAX_ROWS];
        for j in k..n {
            let col = w.column(j);
            for (a, &x) in rn.iter_mut().zip(col.as_slice()) {
                *a += x * x;
            }
        }
        let mut r = 0;
        let mut xnorm2 = -T::one();
        for i in 0..m {
            if !done[i] && rn[i] > xnorm2 {
                xnorm2 = rn[i];
                r = i;
            }
        }
        done[r] = true;
        if k + 1 >= n || xnorm2 <= small2 {
            // Nothing (or only entries below ε‖A‖_F, which the SVD may
            // drop, see the module docs) to annihilate in this row; this
            // also keeps τ below overflow.
            continue;
        }
        let x0 = w[(r, k)];
        let xnorm = xnorm2.sqrt();
        let beta = if x0 >= T::zero() { -xnorm } else { xnorm };
        // v = (x0 − β, x_{k+1}, …, x_{n−1}) (stored in row r of W until W is
        // updated), H = I − τ v vᵀ, τ = 2/‖v‖² = 1/(‖x‖(‖x‖ + |x0|)).
        let v0 = x0 - beta;
        let tau = T::one() / (xnorm * (xnorm + x0.abs()));
        let vk = |w: &DMatrixViewMut<'_, T>, j: usize| if j == k { v0 } else { w[(r, j)] };

        if k == 0 {
            // V = I on entry, so V H = H: column j is e_j − τ v_j v.  Put v
            // in column 0 first (contiguous), then build the others from it.
            {
                let mut c0 = v.column_mut(0);
                let c0 = c0.as_mut_slice();
                for (i, x) in c0.iter_mut().enumerate() {
                    *x = vk(w, i);
                }
            }
            for j in 1..n {
                let (c0, mut cj) = v.columns_range_pair_mut(0, j);
                let f = tau * c0[j];
                for (x, &vi) in cj.as_mut_slice().iter_mut().zip(c0.as_slice()) {
                    *x = -f * vi;
                }
                cj[j] += T::one();
            }
            let mut c0 = v.column_mut(0);
            let f = tau * v0;
            for x in c0.as_mut_slice().iter_mut() {
                *x = -f * *x;
            }
            c0[0] += T::one();
        } else {
            // V ← V H on columns k..n, in blocks of up to 6 rows.
            let mut i0 = 0;
            while i0 < n {
                let len = (n - i0).min(MAX_ROWS);
                let mut acc = [T::zero(); MAX_ROWS];
                for j in k..n {
                    let vj = vk(w, j);
                    let col = v.column(j);
                    for (a, &x) in acc.iter_mut().zip(&col.as_slice()[i0..i0 + len]) {
                        *a += x * vj;
                    }
                }
                for j in k..n {
                    let f = tau * vk(w, j);
                    let mut col = v.column_mut(j);
                    for (x, &a) in col.as_mut_slice()[i0..i0 + len].iter_mut().zip(acc.iter()) {
                        *x -= f * a;
                    }
                }
                i0 += len;
            }
        }

        // W ← W H.  Rows processed earlier are exactly zero in columns k..n,
        // so the update leaves them unchanged; the pivot row becomes
        // (β, 0, …, 0) exactly.
        let mut acc = [T::zero(); MAX_ROWS];
        for j in k..n {
            let vj = vk(w, j);
            let col = w.column(j);
            for (a, &x) in acc.iter_mut().zip(col.as_slice()) {
                *a += x * vj;
            }
        }
        for j in k..n {
            let f = tau * vk(w, j);
            let mut col = w.column_mut(j);
            let col = col.as_mut_slice();
            for (x, &a) in col.iter_mut().zip(acc.iter()) {
                *x -= f * a;
            }
            col[r] = if j == k { beta } else { T::zero() };
        }
    }
}

/// Completes the orthonormal columns `u[.., 0..r]` (first `m` rows) to an
/// orthonormal basis of `R^m` by classical Gram–Schmidt applied twice
/// (CGS2) to the best standard basis vector.
fn complete_basis<T: RealField + Copy>(u: &mut Matrix6<T>, m: usize, r: usize) {
    if r >= m {
        return;
    }
    // Work on a column-major copy; rows >= m of columns < m are zero, so
    // fixed-length loops over all six rows are exact.
    let mut b: Block<T> = [[T::zero(); MAX_ROWS]; MAX_ROWS];
    for (c, col) in b.iter_mut().enumerate().take(m) {
        for (row, x) in col.iter_mut().enumerate() {
            *x = u[(row, c)];
        }
    }
    for k in r..m {
        // Pick e_p with the largest residual 1 − Σ_q u_pq², p < m.
        let mut rowsum = [T::zero(); MAX_ROWS];
        for col in &b[..k] {
            for (s, &x) in rowsum.iter_mut().zip(col.iter()) {
                *s += x * x;
            }
        }
        let mut best_p = 0;
        for pr in 1..m {
            if rowsum[pr] < rowsum[best_p] {
                best_p = pr;
            }
        }
        // First pass: the coefficients u_qᵀ e_p are just u[p, q].
        let mut cand = [T::zero(); MAX_ROWS];
        cand[best_p] = T::one();
        for col in &b[..k] {
            let d = col[best_p];
            for (x, &y) in cand.iter_mut().zip(col.iter()) {
                *x -= d * y;
            }
        }
        // Second pass (classical: all coefficients from the same vector).
        let mut coef = [T::zero(); MAX_ROWS];
        for (cf, col) in coef.iter_mut().zip(&b[..k]) {
            let mut d = T::zero();
            for (&x, &y) in cand.iter().zip(col.iter()) {
                d += x * y;
            }
            *cf = d;
        }
        for (&cf, col) in coef.iter().zip(&b[..k]) {
            for (x, &y) in cand.iter_mut().zip(col.iter()) {
                *x -= cf * y;
            }
        }
        let inv = T::one() / col_norm2(&cand).sqrt();
        for (x, &y) in b[k].iter_mut().zip(cand.iter()) {
            *x = y * inv;
        }
    }
    for (c, col) in b.iter().enumerate().take(m).skip(r) {
        for row in 0..m {
            u[(row, c)] = col[row];
        }
    }
}

/// Default rank tolerance `max(m, n) · ε · σ_max` (the convention of
/// MATLAB's `rank` and NumPy's `matrix_rank`), `ε` being the machine epsilon
/// of `T`.
pub fn default_rank_tolerance<T: RealField + Copy>(sigma_max: T, m: usize, n: usize) -> T {
    from_usize::<T>(m.max(n)) * T::default_epsilon() * sigma_max
}

/// Numerical rank of an `m x n` matrix from its singular values
/// `sigma[0..min(m, n)]` (as written by [`svd`]).
///
/// The rank is the number of singular values strictly greater than the
/// tolerance; `tol = None` uses [`default_rank_tolerance`],
/// `max(m, n) · ε · σ_max`.  Returns `(rank, tolerance used)`.  Only the
/// first `min(m, n, 6)` entries of `sigma` are read.
pub fn rank<T: RealField + Copy>(
    sigma: &Vector6<T>,
    m: usize,
    n: usize,
    tol: Option<T>,
) -> (usize, T) {
    let p = m.min(n).min(MAX_ROWS);
    let mut smax = T::zero();
    for &s in sigma.iter().take(p) {
        smax = smax.max(s);
    }
    let tol = tol.unwrap_or_else(|| default_rank_tolerance(smax, m, n));
    let r = sigma.iter().take(p).filter(|&&s| s > tol).count();
    (r, tol)
}

/// Borrowed, validated view of an SVD `A = U Σ Vᵀ` as produced by [`svd`],
/// consumed by the solvers in [`super::inverse`].
#[derive(Debug, Clone, Copy)]
pub struct SvdRef<'a, T: RealField + Copy> {
    m: usize,
    u: &'a Matrix6<T>,
    sigma: &'a Vector6<T>,
    v: DMatrixView<'a, T>,
}

impl<'a, T: RealField + Copy> SvdRef<'a, T> {
    /// Bundles the outputs of [`svd`] for an `m x n` matrix (`n` is taken from
    /// `v`, which must be square).  Errors with
    /// [`LinalgError::InvalidDimensions`] if `m` is 0 or exceeds 6, or `v` is
    /// empty or not square.
    pub fn new(
        m: usize,
        u: &'a Matrix6<T>,
        sigma: &'a Vector6<T>,
        v: DMatrixView<'a, T>,
    ) -> Result<Self, LinalgError> {
        let (nr, nc) = v.shape();
        if m == 0 || m > MAX_ROWS || nr == 0 || nr != nc {
            return Err(LinalgError::InvalidDimensions);
        }
        Ok(Self { m, u, sigma, v })
    }

    /// Number of rows `m` of `A`.
    pub fn nrows(&self) -> usize {
        self.m
    }

    /// Number of columns `n` of `A`.
    pub fn ncols(&self) -> usize {
        self.v.nrows()
    }

    /// `p = min(m, n)`, the number of singular values.
    pub fn min_dim(&self) -> usize {
        self.m.min(self.v.nrows())
    }

    /// The left factor (top-left `m x m` block meaningful).
    pub fn u(&self) -> &'a Matrix6<T> {
        self.u
    }

    /// The singular values (first `min(m, n)` entries, descending).
    pub fn sigma(&self) -> &'a Vector6<T> {
        self.sigma
    }

    /// The `n x n` right factor.
    pub fn v(&self) -> DMatrixView<'a, T> {
        self.v
    }

    /// Largest singular value `σ_1` (0 for the zero matrix).
    pub fn sigma_max(&self) -> T {
        self.sigma[0]
    }

    /// Smallest of the `min(m, n)` singular values.
    pub fn sigma_min(&self) -> T {
        self.sigma[self.min_dim() - 1]
    }

    /// Numerical rank, see [`rank`].
    pub fn rank(&self, tol: Option<T>) -> (usize, T) {
        rank(self.sigma, self.m, self.ncols(), tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_robin_visits_every_pair_once() {
        for nc in 1..=MAX_ROWS {
            let nn = nc + (nc & 1);
            let mut seen = [[0u32; MAX_ROWS]; MAX_ROWS];
            let mut slots = [0usize, 1, 2, 3, 4, 5];
            for _ in 0..nn.saturating_sub(1) {
                let mut used = [false; MAX_ROWS];
                for k in 0..nn / 2 {
                    let (p, q) = (slots[k], slots[nn - 1 - k]);
                    assert!(!used[p] && !used[q], "pairs of a round must be disjoint");
                    used[p] = true;
                    used[q] = true;
                    if p < nc && q < nc {
                        seen[p.min(q)][p.max(q)] += 1;
                    }
                }
                next_round(&mut slots, nn);
            }
            for (i, row) in seen.iter().enumerate().take(nc) {
                for (j, &count) in row.iter().enumerate().take(nc).skip(i + 1) {
                    assert_eq!(count, 1, "nc = {nc}: pair ({i}, {j})");
                }
            }
        }
    }

    /// Reference rotation by the textbook formula.
    fn textbook(alpha: f64, beta: f64, gamma: f64) -> (f64, f64) {
        let zeta = (beta - alpha) / (2.0 * gamma);
        let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
        let c = 1.0 / (1.0 + t * t).sqrt();
        (c, c * t)
    }

    #[test]
    fn rotation_branches_agree_with_textbook() {
        let eps = f64::EPSILON;
        let big = 1.0 / eps.sqrt();
        let mut branch_hits = [0usize; 4];
        for &alpha in &[1.0f64, 0.5, 2.0, 1e-3, 1e-12] {
            for &beta in &[1.0f64, 0.25, 3.0, 1e-3, 1e-12] {
                for &rel in &[0.9f64, 0.3, 1e-2, 1e-4, 1e-7, 1e-9, 1e-13] {
                    for &sg in &[1.0f64, -1.0] {
                        let gamma = sg * rel * (alpha * beta).sqrt();
                        let (ad, ag) = ((beta - alpha).abs(), (2.0 * gamma).abs());
                        let b = if ad > ag * big {
                            0
                        } else if ad > ag * 1000.0 {
                            1
                        } else if ad.max(ag) >= eps {
                            2
                        } else {
                            3
                        };
                        branch_hits[b] += 1;
                        let (c, s) = rotation(alpha, beta, gamma, big, 1000.0);
                        let (c0, s0) = textbook(alpha, beta, gamma);
                        // (for α = β both t = ±1 are valid roots)
                        assert!(
                            alpha == beta
                                || ((c - c0).abs() <= 4.0 * eps
                                    && (s - s0).abs() <= 4.0 * eps * (1.0 + s0.abs())),
                            "branch {b}: ({c}, {s}) vs ({c0}, {s0}) for {alpha} {beta} {gamma}"
                        );
                        assert!((c * c + s * s - 1.0).abs() <= 4.0 * eps);
                        // the rotated off-diagonal entry vanishes to rounding
                        let g2 = c * s * (alpha - beta) + (c * c - s * s) * gamma;
                        assert!(
                            g2.abs() <= 8.0 * eps * (alpha.max(beta) + gamma.abs()),
                            "branch {b}: γ' = {g2:e}"
                        );
                    }
                }
            }
        }
        // the tiny-|g| branch 3 needs both |β − α| and |2γ| below ε
        let (c, s) = rotation(1e-17, 1e-17, 1e-18, big, 1000.0);
        let (c0, s0) = textbook(1e-17, 1e-17, 1e-18);
        assert!((c - c0).abs() < 4.0 * eps && (s - s0).abs() < 4.0 * eps);
        branch_hits[3] += 1;
        assert!(branch_hits.iter().all(|&h| h > 0), "{branch_hits:?}");
    }

    #[test]
    fn rotation_f32_small_values() {
        // squares of values near ε³ underflow in f32; the textbook branch
        // must still give an orthogonal rotation
        let eps = f32::EPSILON;
        let big = 1.0 / eps.sqrt();
        let (c, s) = rotation(1e-20f32, 1.2e-20, 5e-21, big, 1000.0);
        assert!(c.is_finite() && s.is_finite());
        assert!((c * c + s * s - 1.0).abs() < 4.0 * eps);
    }
}
