//! SSE2 kernels for the hottest `f64` products (x86-64 only; every other target and scalar
//! type uses the portable code in [`mat3`](super::mat3)).
//!
//! Composing two poses, `aMc = aMb · bMc`, is one 3×3 product and one matrix–vector
//! product. Written per column — `(A B)_c = A_0 B_0c + A_1 B_1c + A_2 B_2c`, with the
//! columns of `A` split into an `(x, y)` register and a `z` lane — it is 24 multiplies and
//! 16 adds in registers; LLVM's SLP vectorizer, given the same sums entry by entry, spends
//! about twice the instructions on shuffles (UR5 forward kinematics: 77 → 65 ns per call,
//! BENCHMARKS.md "2026-12-14: SIMD kernels"). The sums are those of
//! [`mat3::mul`](super::mat3::mul), in the same order, so the results are bit-identical to
//! the portable path.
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

/// [`SE3::compose`] by the SSE2 kernel when `T` is `f64`; `None` for other scalars.
#[inline(always)]
pub(crate) fn compose<T: Real>(a: &SE3<T>, b: &SE3<T>) -> Option<SE3<T>> {
    let a64 = (a as &dyn Any).downcast_ref::<SE3<f64>>()?;
    let b64 = (b as &dyn Any).downcast_ref::<SE3<f64>>()?;
    let c = compose_f64(a64, b64);
    (&c as &dyn Any).downcast_ref::<SE3<T>>().copied()
}

/// `aMb · bMc` for `f64` (see the module documentation).
#[inline(always)]
fn compose_f64(a: &SE3<f64>, b: &SE3<f64>) -> SE3<f64> {
    let ar = a.rotation.as_slice();
    let br = b.rotation.as_slice();
    let bt = b.translation.as_slice();
    let at = a.translation.as_slice();
    let mut out = SE3::<f64>::identity();
    // SAFETY: SSE2 is enabled (module cfg); every pointer comes from a slice of at least
    // the length read or written (two lanes at `k` need `k + 1 < len`, one lane `k < len`).
    unsafe {
        let col = |k: usize| -> (__m128d, __m128d) {
            (_mm_loadu_pd(ar[k..k + 2].as_ptr()), _mm_load_sd(&ar[k + 2]))
        };
        let ((a0, a0z), (a1, a1z), (a2, a2z)) = (col(0), col(3), col(6));
        // A p for a column p of B (or for b's translation)
        let times = |p: &[f64]| -> (__m128d, __m128d) {
            let (p0, p1, p2) = (_mm_set1_pd(p[0]), _mm_set1_pd(p[1]), _mm_set1_pd(p[2]));
            let xy = _mm_add_pd(
                _mm_add_pd(_mm_mul_pd(a0, p0), _mm_mul_pd(a1, p1)),
                _mm_mul_pd(a2, p2),
            );
            let z = _mm_add_sd(
                _mm_add_sd(_mm_mul_sd(a0z, p0), _mm_mul_sd(a1z, p1)),
                _mm_mul_sd(a2z, p2),
            );
            (xy, z)
        };
        let r = out.rotation.as_mut_slice();
        for c in 0..3 {
            let (xy, z) = times(&br[3 * c..3 * c + 3]);
            _mm_storeu_pd(r[3 * c..3 * c + 2].as_mut_ptr(), xy);
            _mm_store_sd(&mut r[3 * c + 2], z);
        }
        let (xy, z) = times(bt);
        let t = out.translation.as_mut_slice();
        _mm_storeu_pd(
            t[0..2].as_mut_ptr(),
            _mm_add_pd(xy, _mm_loadu_pd(at[0..2].as_ptr())),
        );
        _mm_store_sd(&mut t[2], _mm_add_sd(z, _mm_load_sd(&at[2])));
    }
    out
}
