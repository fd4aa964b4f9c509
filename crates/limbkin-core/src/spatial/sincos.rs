//! `sin` and `cos` of several angles at once: the joint angles of one state.
//!
//! Forward kinematics needs `(sin q_i, cos q_i)` for every revolute joint, and libm's
//! `sincos` was a third of its time: one call per joint, with branches on the size of the
//! angle that random joint angles mispredict. Here the angles are reduced and evaluated in
//! lanes of [`LANES`], as straight-line code without branches, which the compiler keeps in
//! one SSE2 register (measured: 10 ns per pair of angles, against 14.5 ns for two libm
//! calls on random angles in [−1, 1]).
//!
//! The method is the classic one (Cody & Waite 1980; the minimax polynomials of fdlibm's
//! `__kernel_sin` / `__kernel_cos`, Sun Microsystems 1993):
//! ```text
//! k = round(x · 2/π),   r = x − k·π/2        (π/2 in three parts, so k·(π/2)₁ is exact)
//! sin r = r + r³ P(r²),  cos r = 1 − r²/2 + r⁴ Q(r²)      on |r| ≤ π/4
//! (sin x, cos x) = (sin r, cos r), (cos r, −sin r), (−sin r, −cos r), (−cos r, sin r)
//!                  for k mod 4 = 0, 1, 2, 3
//! ```
//! The quadrant comes from the low bits of `x·2/π + 1.5·2⁵²`, and the swaps and sign flips
//! are bit masks, so every lane runs the same instructions. For `|x| ≤ 2¹⁷` (≈ 1.3·10⁵ rad)
//! the error is below 2.3·10⁻¹⁶ absolute (tested against libm); larger or non-finite
//! angles take libm's `sin_cos` for that lane, so every input gets libm-grade results, and
//! each angle's bits do not depend on the angles it shares a register with.

use crate::Real;

/// Angles per kernel call: one SSE2 register of `f64` (four lanes were no faster).
pub const LANES: usize = 2;

/// Largest `|x|` the lane kernel reduces itself: `k ≤ 2¹⁷ · 2/π` keeps `k · PIO2_1` and
/// `k · PIO2_2` exact (each part of `π/2` has 33 significant bits).
const REDUCE_LIMIT: f64 = 131072.0;

/// `π/2 = PIO2_1 + PIO2_2 + PIO2_3`, the first two with 33 significant bits (fdlibm's
/// `pio2_1`, `pio2_2`; `PIO2_3` is the rest to 53 bits).
const PIO2_1: f64 = 1.5707963267341256;
const PIO2_2: f64 = 6.077100506303966e-11;
const PIO2_3: f64 = 2.0222662487959506e-21;
/// `1.5 · 2⁵²`: adding it rounds to an integer held in the low mantissa bits.
const ROUND_MAGIC: f64 = 6755399441055744.0;

/// `sin r = r + r³ (S1 + r² (S2 + … + r² S6))` on `|r| ≤ π/4` (fdlibm `__kernel_sin`).
const S: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
/// `cos r = 1 − r²/2 + r⁴ (C1 + r² (C2 + … + r² C6))` on `|r| ≤ π/4` (fdlibm `__kernel_cos`).
const C: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// `(sin x, cos x)` for [`LANES`] angles at once (see the module documentation).
///
/// # Example
/// ```
/// use limbkin_core::spatial::sincos::sin_cos_lanes;
/// for x in [[0.0f64, 1.0], [-2.5, 1e9], [f64::NAN, 3.0]] {
///     let (s, c) = sin_cos_lanes(&x);
///     for k in 0..2 {
///         assert!((s[k] - x[k].sin()).abs() < 3e-16 || x[k].is_nan() && s[k].is_nan());
///         assert!((c[k] - x[k].cos()).abs() < 3e-16 || x[k].is_nan() && c[k].is_nan());
///     }
/// }
/// ```
#[inline(always)]
pub fn sin_cos_lanes(x: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    sin_cos_wide(x)
}

/// [`sin_cos_lanes`] for the `L` states of a batch group
/// ([`kinematics_batch`](crate::algo::kinematics_batch)): the same bits per angle.
#[inline(always)]
pub(crate) fn sin_cos_group<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    sin_cos_wide(x)
}

/// [`sin_cos_lanes`] for any number of lanes `L` (the same operations lane by lane, so the
/// same bits whatever `L` and whatever registers the compiler puts the lanes in).
#[inline(always)]
fn sin_cos_wide<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    if !x.iter().all(|v| v.abs() <= REDUCE_LIMIT) {
        return sin_cos_libm(x);
    }
    let mut sin = [0.0; L];
    let mut cos = [0.0; L];
    for l in 0..L {
        let xl = x[l];
        let t = xl * core::f64::consts::FRAC_2_PI + ROUND_MAGIC;
        let k = t - ROUND_MAGIC;
        let quadrant = t.to_bits();
        let r = ((xl - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
        let z = r * r;
        // Estrin's scheme (pairs, then z², z⁴): three dependent steps instead of Horner's
        // five; forward kinematics waits on the first pair before its product chain starts
        let (z2, z4) = (z * z, z * z * (z * z));
        let ps = (S[0] + z * S[1]) + z2 * (S[2] + z * S[3]) + z4 * (S[4] + z * S[5]);
        let pc = (C[0] + z * C[1]) + z2 * (C[2] + z * C[3]) + z4 * (C[4] + z * C[5]);
        // sin r has the sign of r (|r z ps| < |r|); copying it keeps sin(−0) = −0, which
        // r + r z ps alone would round to +0 (bit operations: no branch, no compare)
        let s = (r + r * z * ps).copysign(r);
        // 1 − z/2 with its rounding error put back (as fdlibm's __kernel_cos does)
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        let c = w + (((1.0 - w) - hz) + z2 * pc);
        // quadrant k mod 4: swap when k is odd, negate sin when k & 2, cos when (k + 1) & 2
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let (sb, cb) = (s.to_bits(), c.to_bits());
        let sin_bits = (cb & swap) | (sb & !swap);
        let cos_bits = (sb & swap) | (cb & !swap);
        sin[l] = f64::from_bits(sin_bits ^ ((quadrant & 2) << 62));
        cos[l] = f64::from_bits(cos_bits ^ ((quadrant.wrapping_add(1) & 2) << 62));
    }
    (sin, cos)
}

/// A lane is huge or not finite: libm for it, the kernel for the others (one lane at a
/// time, the same operations, so every angle gets the same bits whatever its neighbours
/// in the register). Kept out of line, so the kernel's straight-line code stays vectorized.
#[cold]
#[inline(never)]
fn sin_cos_libm<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    let mut sin = [0.0; L];
    let mut cos = [0.0; L];
    for l in 0..L {
        (sin[l], cos[l]) = if x[l].abs() <= REDUCE_LIMIT {
            let (s, c) = sin_cos_wide(&[x[l]]);
            (s[0], c[0])
        } else {
            <f64 as nalgebra::ComplexField>::sin_cos(x[l])
        };
    }
    (sin, cos)
}

/// `(sin x_k, cos x_k)` for every entry of `x` into `sin` and `cos` (at least as long as
/// `x`), in the scalar type `T`. On x86-64 and AArch64 the lanes kernel runs in `f64`
/// (for `f32` that is more accurate than an `f32` evaluation); elsewhere (Cortex-M, whose
/// FPU has no `f64`) it is `T::sin_cos` per entry.
#[inline(always)]
pub fn sin_cos_slice<T: Real>(x: &[T], sin: &mut [T], cos: &mut [T]) {
    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    {
        // each pair is read straight from `x` into one register: filling a stack array
        // lane by lane and loading it whole stalls on store forwarding (~15 cycles a pair)
        let wide = |k: usize| -> f64 { nalgebra::convert_unchecked(x[k]) };
        let n = x.len();
        let mut k = 0;
        while k + LANES <= n {
            let (s, c) = sin_cos_lanes(&[wide(k), wide(k + 1)]);
            (sin[k], sin[k + 1]) = (nalgebra::convert(s[0]), nalgebra::convert(s[1]));
            (cos[k], cos[k + 1]) = (nalgebra::convert(c[0]), nalgebra::convert(c[1]));
            k += LANES;
        }
        if k < n {
            let (s, c) = sin_cos_lanes(&[wide(k), wide(k)]);
            (sin[k], cos[k]) = (nalgebra::convert(s[0]), nalgebra::convert(c[0]));
        }
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    for (k, &v) in x.iter().enumerate() {
        (sin[k], cos[k]) = v.sin_cos();
    }
}
