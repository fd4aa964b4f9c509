//! SSE2 kernels for the hottest `f64` products (x86-64 only; every other target and scalar
//! type uses the portable code in [`mat3`](super::mat3)): `A B`, `A Bᵀ`, `A v` and the
//! composition of poses.
//!
//! Composing two poses, `aMc = aMb · bMc`, is one 3×3 product and one matrix–vector
//! product. Written per column — `(A B)_c = A_0 B_0c + A_1 B_1c + A_2 B_2c`, with the
//! columns of `A` split into an `(x, y)` register and a `z` lane — it is 24 multiplies and
//! 16 adds in registers; LLVM's SLP vectorizer, given the same sums entry by entry, spends
//! about twice the instructions on shuffles (UR5 forward kinematics: 77 → 65 ns per call in
//! a stand-alone loop). The sums are those of [`mat3`](super::mat3), in the same order, so
//! the results are bit-identical to the portable path (tested in `tests/kernels.rs`).
//!
//! SSE2 is part of the x86-64 baseline: every x86-64 processor has it, so these kernels
//! need no run-time detection (the module is compiled only where
//! `target_feature = "sse2"` holds).
#![allow(unsafe_code)] // SSE2 intrinsics: baseline on x86-64, see the SAFETY notes

use super::se3::SE3;
use crate::Real;
use core::any::Any;
use core::arch::x86_64::{
    __m128d, _mm_add_pd, _mm_add_sd, _mm_load_sd, _mm_loadu_pd, _mm_mul_pd, _mm_mul_sd,
    _mm_set1_pd, _mm_store_sd, _mm_storeu_pd,
};
use nalgebra::{Matrix3, Vector3};

/// `x` as a `U` when `T` and `U` are the same type (`f64`); the check is a constant after
/// monomorphization.
#[inline(always)]
fn same<T: 'static, U: 'static>(x: &T) -> Option<&U> {
    (x as &dyn Any).downcast_ref::<U>()
}

/// The columns of a 3×3 `f64` matrix in registers, each as an `(x, y)` pair and a `z` lane.
#[derive(Clone, Copy)]
struct Columns([(__m128d, __m128d); 3]);

impl Columns {
    /// From the 9 column-major entries of a `Matrix3`.
    #[inline(always)]
    fn load(m: &Matrix3<f64>) -> Self {
        let m = m.as_slice();
        // SAFETY: SSE2 is enabled (module cfg); each pointer is from a sub-slice of `m`
        // (9 entries) at least as long as what is read.
        let col =
            |k: usize| unsafe { (_mm_loadu_pd(m[k..k + 2].as_ptr()), _mm_load_sd(&m[k + 2])) };
        Self([col(0), col(3), col(6)])
    }

    /// `M p = M_0 p_0 + M_1 p_1 + M_2 p_2` (summed in this order, as `mat3`).
    #[inline(always)]
    fn times(&self, p0: f64, p1: f64, p2: f64) -> (__m128d, __m128d) {
        let [(a0, a0z), (a1, a1z), (a2, a2z)] = self.0;
        // SAFETY: register arithmetic; SSE2 is enabled (module cfg).
        unsafe {
            let (p0, p1, p2) = (_mm_set1_pd(p0), _mm_set1_pd(p1), _mm_set1_pd(p2));
            let xy = _mm_add_pd(
                _mm_add_pd(_mm_mul_pd(a0, p0), _mm_mul_pd(a1, p1)),
                _mm_mul_pd(a2, p2),
            );
            let z = _mm_add_sd(
                _mm_add_sd(_mm_mul_sd(a0z, p0), _mm_mul_sd(a1z, p1)),
                _mm_mul_sd(a2z, p2),
            );
            (xy, z)
        }
    }
}

/// Writes a column `(xy, z)` at entries `k..k + 3` of `out`.
#[inline(always)]
fn store(out: &mut [f64], k: usize, (xy, z): (__m128d, __m128d)) {
    // SAFETY: SSE2 is enabled; the pointers are from sub-slices of the lengths written.
    unsafe {
        _mm_storeu_pd(out[k..k + 2].as_mut_ptr(), xy);
        _mm_store_sd(&mut out[k + 2], z);
    }
}

/// `A B` for `f64` (the sums of [`mat3::mul`](super::mat3::mul), bit for bit).
#[inline(always)]
fn mul_f64(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let (cols, b) = (Columns::load(a), b.as_slice());
    let mut out = Matrix3::zeros();
    let o = out.as_mut_slice();
    for c in 0..3 {
        store(o, 3 * c, cols.times(b[3 * c], b[3 * c + 1], b[3 * c + 2]));
    }
    out
}

/// `A Bᵀ` for `f64`: column `c` is `A` times row `c` of `B`.
#[inline(always)]
fn mul_tr_f64(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let cols = Columns::load(a);
    let mut out = Matrix3::zeros();
    let o = out.as_mut_slice();
    for c in 0..3 {
        store(o, 3 * c, cols.times(b[(c, 0)], b[(c, 1)], b[(c, 2)]));
    }
    out
}

/// [`mat3::mul`](super::mat3::mul) by the SSE2 kernel when `T` is `f64`.
#[inline(always)]
pub(crate) fn mul<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Option<Matrix3<T>> {
    same::<Matrix3<f64>, Matrix3<T>>(&mul_f64(same(a)?, same(b)?)).copied()
}

/// [`mat3::mul_tr`](super::mat3::mul_tr) by the SSE2 kernel when `T` is `f64`.
#[inline(always)]
pub(crate) fn mul_tr<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Option<Matrix3<T>> {
    same::<Matrix3<f64>, Matrix3<T>>(&mul_tr_f64(same(a)?, same(b)?)).copied()
}

/// [`mat3::mul_vec`](super::mat3::mul_vec) by the SSE2 kernel when `T` is `f64`.
#[inline(always)]
pub(crate) fn mul_vec<T: Real>(a: &Matrix3<T>, v: &Vector3<T>) -> Option<Vector3<T>> {
    let (a, v) = (same::<_, Matrix3<f64>>(a)?, same::<_, Vector3<f64>>(v)?);
    let mut out = Vector3::zeros();
    store(out.as_mut_slice(), 0, Columns::load(a).times(v.x, v.y, v.z));
    same::<Vector3<f64>, Vector3<T>>(&out).copied()
}

/// [`SE3::compose`] by the SSE2 kernel when `T` is `f64`; `None` for other scalars.
#[inline(always)]
pub(crate) fn compose<T: Real>(a: &SE3<T>, b: &SE3<T>) -> Option<SE3<T>> {
    let c = compose_f64(same(a)?, same(b)?);
    same::<SE3<f64>, SE3<T>>(&c).copied()
}

/// `aMb · bMc` for `f64`: `(R_a R_b, R_a p_b + p_a)` with the rotation's columns loaded once.
#[inline(always)]
fn compose_f64(a: &SE3<f64>, b: &SE3<f64>) -> SE3<f64> {
    let cols = Columns::load(&a.rotation);
    let (br, bt, at) = (b.rotation.as_slice(), &b.translation, &a.translation);
    let mut out = SE3::<f64>::identity();
    let r = out.rotation.as_mut_slice();
    for c in 0..3 {
        store(
            r,
            3 * c,
            cols.times(br[3 * c], br[3 * c + 1], br[3 * c + 2]),
        );
    }
    let (xy, z) = cols.times(bt.x, bt.y, bt.z);
    // SAFETY: SSE2 is enabled; the pointers are from sub-slices of the lengths used.
    let (xy, z) = unsafe {
        let t = at.as_slice();
        (
            _mm_add_pd(xy, _mm_loadu_pd(t[0..2].as_ptr())),
            _mm_add_sd(z, _mm_load_sd(&t[2])),
        )
    };
    store(out.translation.as_mut_slice(), 0, (xy, z));
    out
}
