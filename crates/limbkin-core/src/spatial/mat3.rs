//! 3×3 products written out entry by entry.
//!
//! nalgebra's `Matrix3 * Matrix3` and `Matrix3 * Vector3` go through its generic `gemm` /
//! `gemv` loops; for these sizes that is about twice the instructions of the sums written
//! out (measured on forward kinematics: 95 ns against 75 ns per UR5 call, BENCHMARKS.md
//! "2026-12-14: the 3×3 products written out"). Every hot product in `spatial` and `algo`
//! goes through these; on x86-64 the `f64` ones run as SSE2 kernels (`spatial/simd.rs`,
//! the same sums in the same order). Each is the plain definition, `(AB)_rc = Σ_k A_rk B_kc`, summed in
//! the order `k = 0, 1, 2`, so results equal nalgebra's to rounding.

use crate::Real;
use nalgebra::{Matrix3, Vector3};

/// `A B`.
///
/// # Example
/// ```
/// use limbkin_core::spatial::{mat3::mul, rotation::rpy_to_matrix};
/// let (a, b) = (rpy_to_matrix(0.1, 0.2, 0.3), rpy_to_matrix(-0.4, 0.5, 0.6));
/// assert!((mul(&a, &b) - a * b).amax() < 1e-15);
/// ```
#[inline(always)]
pub fn mul<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    if let Some(m) = super::simd::mul(a, b) {
        return m;
    }
    Matrix3::from_fn(|r, c| a[(r, 0)] * b[(0, c)] + a[(r, 1)] * b[(1, c)] + a[(r, 2)] * b[(2, c)])
}

/// `Aᵀ B`.
#[inline(always)]
pub fn tr_mul<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_fn(|r, c| a[(0, r)] * b[(0, c)] + a[(1, r)] * b[(1, c)] + a[(2, r)] * b[(2, c)])
}

/// `A Bᵀ`.
#[inline(always)]
pub fn mul_tr<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    if let Some(m) = super::simd::mul_tr(a, b) {
        return m;
    }
    Matrix3::from_fn(|r, c| a[(r, 0)] * b[(c, 0)] + a[(r, 1)] * b[(c, 1)] + a[(r, 2)] * b[(c, 2)])
}

/// `A v`.
///
/// # Example
/// ```
/// use limbkin_core::spatial::{mat3::{mul_vec, tr_mul_vec}, rotation::rpy_to_matrix};
/// use nalgebra::Vector3;
/// let (a, v) = (rpy_to_matrix(0.1, 0.2, 0.3), Vector3::new(1.0, -2.0, 0.5));
/// assert!((mul_vec(&a, &v) - a * v).amax() < 1e-15);
/// assert!((tr_mul_vec(&a, &v) - a.transpose() * v).amax() < 1e-15);
/// ```
#[inline(always)]
pub fn mul_vec<T: Real>(a: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    if let Some(m) = super::simd::mul_vec(a, v) {
        return m;
    }
    Vector3::new(
        a[(0, 0)] * v.x + a[(0, 1)] * v.y + a[(0, 2)] * v.z,
        a[(1, 0)] * v.x + a[(1, 1)] * v.y + a[(1, 2)] * v.z,
        a[(2, 0)] * v.x + a[(2, 1)] * v.y + a[(2, 2)] * v.z,
    )
}

/// `Aᵀ v`.
#[inline(always)]
pub fn tr_mul_vec<T: Real>(a: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a[(0, 0)] * v.x + a[(1, 0)] * v.y + a[(2, 0)] * v.z,
        a[(0, 1)] * v.x + a[(1, 1)] * v.y + a[(2, 1)] * v.z,
        a[(0, 2)] * v.x + a[(1, 2)] * v.y + a[(2, 2)] * v.z,
    )
}
