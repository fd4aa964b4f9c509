//! [`SplitMix64`]: a tiny, seedable, reproducible random generator (Steele, Lea & Flood
//! 2014) for IK restarts and singularity scans; the same seed gives the same numbers on
//! every platform and with every storage.

use crate::model::joint::Joint;
use crate::Real;

/// SplitMix64 state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform<T: Real>(&mut self, lo: T, hi: T) -> T {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * nalgebra::convert::<f64, T>(unit)
    }

    /// A joint position within the joint's limits; `[-π, π]` where a limit is infinite.
    pub fn joint_position<T: Real>(&mut self, joint: &Joint<T>) -> T {
        let (lo, hi) = joint_range(joint);
        self.uniform(lo, hi)
    }
}

/// The sampling range of a joint: its limits, with `±π` for infinite ones (`±1 m`
/// for prismatic joints).
pub fn joint_range<T: Real>(joint: &Joint<T>) -> (T, T) {
    let wide = match joint.kind {
        crate::JointKind::Revolute => T::pi(),
        crate::JointKind::Prismatic => T::one(),
    };
    let (lo, hi) = (joint.limits.lower, joint.limits.upper);
    let two = T::one() + T::one();
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) => (lo, hi),
        (true, false) => (lo, lo + two * wide),
        (false, true) => (hi - two * wide, hi),
        (false, false) => (-wide, wide),
    }
}
