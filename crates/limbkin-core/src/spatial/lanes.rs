//! Four `f64` lanes in registers, for kernels that run four states of a batch at once
//! ([`kinematics_batch`](crate::algo::kinematics_batch)): each number of a scalar
//! algorithm becomes one [`Lanes4`], each operation one instruction on all four states.
//!
//! Written with explicit intrinsics: given `[f64; 4]` arrays carried from one joint to the
//! next, LLVM's SLP vectorizer mixed the lanes of different numbers and spent most of the
//! kernel's instructions on shuffles (callgrind: 500 instructions per joint for a group of
//! four states, about a hundred of them arithmetic).
//!
//! - [`Sse2`]: two SSE2 registers — the x86-64 baseline, safe to use anywhere on x86-64.
//! - [`Avx`]: one AVX register. Its operations are AVX instructions, so it may only be used
//!   inside a function compiled with `#[target_feature(enable = "avx2")]` that is reached
//!   after the processor's support was checked; the module that uses it does exactly that
//!   (and nothing else names it).
//! - [`Portable`]: plain arrays, for every other target.
//!
//! Every operation is IEEE arithmetic lane by lane (no fused multiply-add), so all three
//! give the same bits as the scalar code.
#![allow(unsafe_code)] // SSE2 (baseline) and AVX (after detection) intrinsics, see above

use crate::Real;
use core::ops::{Add, Mul, Neg, Sub};

/// The arithmetic a recursion written once for one state (`T`) and for four (a
/// [`Lanes4`]) needs: `+ − ×`, negation, and the model's constants (`T`) in every lane.
/// For `T` itself `splat` is the identity, so the one-state code is what it was.
pub(crate) trait Num<T>:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// `x` in every lane.
    fn splat(x: T) -> Self;
}

impl<T: Real> Num<T> for T {
    #[inline(always)]
    fn splat(x: T) -> T {
        x
    }
}

/// One number for each of four states, with the arithmetic of `f64` lane by lane.
pub(crate) trait Lanes4: Num<f64> {
    /// The four lanes from an array.
    fn load(x: &[f64; 4]) -> Self;
    /// The four lanes as an array.
    fn store(self) -> [f64; 4];
    /// Lane `l` from `x[l · stride]`, gathered in registers (filling an array lane by lane
    /// and loading it whole would stall on store forwarding).
    fn gather(x: &[f64], stride: usize) -> Self;
    /// Lane by lane: `then` where `x ≠ 0` (or NaN), else `otherwise`.
    fn where_nonzero(x: Self, then: Self, otherwise: Self) -> Self;
}

/// Four lanes as a plain array (targets without SSE2 or AVX; on x86-64, the tests run it).
#[derive(Clone, Copy)]
#[cfg_attr(
    all(target_arch = "x86_64", target_feature = "sse2", not(test)),
    allow(dead_code)
)]
pub(crate) struct Portable([f64; 4]);

macro_rules! portable_op {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for Portable {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: Self) -> Self {
                Self(core::array::from_fn(|l| self.0[l] $op b.0[l]))
            }
        }
    };
}
portable_op!(Add, add, +);
portable_op!(Sub, sub, -);
portable_op!(Mul, mul, *);

impl Neg for Portable {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(self.0.map(|x| -x))
    }
}

impl Num<f64> for Portable {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x; 4])
    }
}

impl Lanes4 for Portable {
    #[inline(always)]
    fn load(x: &[f64; 4]) -> Self {
        Self(*x)
    }
    #[inline(always)]
    fn store(self) -> [f64; 4] {
        self.0
    }
    #[inline(always)]
    fn gather(x: &[f64], stride: usize) -> Self {
        Self(core::array::from_fn(|l| x[l * stride]))
    }
    #[inline(always)]
    fn where_nonzero(x: Self, then: Self, otherwise: Self) -> Self {
        Self(core::array::from_fn(|l| {
            if x.0[l] != 0.0 {
                then.0[l]
            } else {
                otherwise.0[l]
            }
        }))
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
pub(crate) use x86::{Avx, Sse2};

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod x86 {
    use super::{Lanes4, Num};
    use core::arch::x86_64::*;
    use core::ops::{Add, Mul, Neg, Sub};

    /// Four lanes in two SSE2 registers (lanes 0–1, 2–3).
    #[derive(Clone, Copy)]
    pub(crate) struct Sse2([__m128d; 2]);

    macro_rules! sse2_op {
        ($trait:ident, $f:ident, $intrinsic:ident) => {
            impl $trait for Sse2 {
                type Output = Self;
                #[inline(always)]
                fn $f(self, b: Self) -> Self {
                    // SAFETY: SSE2 is part of the x86-64 baseline (module cfg).
                    unsafe { Self([$intrinsic(self.0[0], b.0[0]), $intrinsic(self.0[1], b.0[1])]) }
                }
            }
        };
    }
    sse2_op!(Add, add, _mm_add_pd);
    sse2_op!(Sub, sub, _mm_sub_pd);
    sse2_op!(Mul, mul, _mm_mul_pd);

    impl Neg for Sse2 {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            // SAFETY: SSE2 baseline; flipping the sign bit is what `-x` does
            unsafe {
                let sign = _mm_set1_pd(-0.0);
                Self([_mm_xor_pd(self.0[0], sign), _mm_xor_pd(self.0[1], sign)])
            }
        }
    }

    impl Num<f64> for Sse2 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: SSE2 baseline.
            unsafe { Self([_mm_set1_pd(x); 2]) }
        }
    }

    impl Lanes4 for Sse2 {
        #[inline(always)]
        fn load(x: &[f64; 4]) -> Self {
            // SAFETY: SSE2 baseline; both pointers are into `x` with two entries after them.
            unsafe { Self([_mm_loadu_pd(x.as_ptr()), _mm_loadu_pd(x[2..].as_ptr())]) }
        }
        #[inline(always)]
        fn store(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: SSE2 baseline; both pointers are into `out` with two entries after them.
            unsafe {
                _mm_storeu_pd(out.as_mut_ptr(), self.0[0]);
                _mm_storeu_pd(out[2..].as_mut_ptr(), self.0[1]);
            }
            out
        }
        #[inline(always)]
        fn gather(x: &[f64], stride: usize) -> Self {
            let (a, b, c, d) = (x[0], x[stride], x[2 * stride], x[3 * stride]);
            // SAFETY: SSE2 baseline.
            unsafe { Self([_mm_set_pd(b, a), _mm_set_pd(d, c)]) }
        }
        #[inline(always)]
        fn where_nonzero(x: Self, then: Self, otherwise: Self) -> Self {
            // SAFETY: SSE2 baseline. cmpneq is true for x ≠ 0 and for NaN, as `x != 0.0`.
            unsafe {
                let pick = |k: usize| {
                    let mask = _mm_cmpneq_pd(x.0[k], _mm_setzero_pd());
                    _mm_or_pd(
                        _mm_and_pd(mask, then.0[k]),
                        _mm_andnot_pd(mask, otherwise.0[k]),
                    )
                };
                Self([pick(0), pick(1)])
            }
        }
    }

    /// Four lanes in one AVX register. **Only for code compiled with AVX2 enabled after the
    /// processor's support was checked** (see the module documentation).
    #[derive(Clone, Copy)]
    pub(crate) struct Avx(__m256d);

    macro_rules! avx_op {
        ($trait:ident, $f:ident, $intrinsic:ident) => {
            impl $trait for Avx {
                type Output = Self;
                #[inline(always)]
                fn $f(self, b: Self) -> Self {
                    // SAFETY: `Avx` is used only where AVX2 is enabled and detected.
                    unsafe { Self($intrinsic(self.0, b.0)) }
                }
            }
        };
    }
    avx_op!(Add, add, _mm256_add_pd);
    avx_op!(Sub, sub, _mm256_sub_pd);
    avx_op!(Mul, mul, _mm256_mul_pd);

    impl Neg for Avx {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            // SAFETY: as above; flipping the sign bit is what `-x` does
            unsafe { Self(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))) }
        }
    }

    impl Num<f64> for Avx {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: as above.
            unsafe { Self(_mm256_set1_pd(x)) }
        }
    }

    impl Lanes4 for Avx {
        #[inline(always)]
        fn load(x: &[f64; 4]) -> Self {
            // SAFETY: as above; the pointer is into `x`, four entries long.
            unsafe { Self(_mm256_loadu_pd(x.as_ptr())) }
        }
        #[inline(always)]
        fn store(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: as above; the pointer is into `out`, four entries long.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn gather(x: &[f64], stride: usize) -> Self {
            let (a, b, c, d) = (x[0], x[stride], x[2 * stride], x[3 * stride]);
            // SAFETY: as above.
            unsafe { Self(_mm256_set_pd(d, c, b, a)) }
        }
        #[inline(always)]
        fn where_nonzero(x: Self, then: Self, otherwise: Self) -> Self {
            // SAFETY: as above. NEQ_UQ is true for x ≠ 0 and for NaN, as `x != 0.0`.
            unsafe {
                let mask = _mm256_cmp_pd::<_CMP_NEQ_UQ>(x.0, _mm256_setzero_pd());
                Self(_mm256_blendv_pd(otherwise.0, then.0, mask))
            }
        }
    }
}

/// Work for four states that runs in any [`Lanes4`]: a batch kernel's group.
pub(crate) trait LaneKernel {
    /// Does the work in lanes of type `W`.
    fn run<W: Lanes4>(self);
}

/// Runs `kernel` in the widest registers the processor has: AVX (on x86-64 with `std`,
/// when the processor has AVX2: a cached load and a branch), else SSE2 on x86-64, plain
/// arrays elsewhere. The same bits in every case (module documentation).
#[inline]
pub(crate) fn run_widest<K: LaneKernel>(kernel: K) {
    #[cfg(all(feature = "std", target_arch = "x86_64", target_feature = "sse2"))]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2 (checked on the line above), the one requirement
        // of `run_avx2`.
        unsafe { run_avx2(kernel) };
        return;
    }
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    kernel.run::<Sse2>();
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    kernel.run::<Portable>();
}

/// `kernel` in AVX registers, compiled for AVX2 (the same operations as the other widths:
/// only the register width differs). The one place [`Avx`] is used.
///
/// # Safety
/// The processor must have AVX2.
#[cfg(all(feature = "std", target_arch = "x86_64", target_feature = "sse2"))]
#[target_feature(enable = "avx2")]
pub(crate) unsafe fn run_avx2<K: LaneKernel>(kernel: K) {
    kernel.run::<Avx>();
}
