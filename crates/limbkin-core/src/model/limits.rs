//! Joint limits.

use crate::Real;

/// Position, velocity and effort limits of one joint. Unbounded entries are ±∞
/// (a continuous joint has `lower = -∞`, `upper = +∞`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointLimits<T: Real> {
    /// Lowest position (rad or m).
    pub lower: T,
    /// Highest position (rad or m).
    pub upper: T,
    /// Largest speed magnitude (rad/s or m/s).
    pub velocity: T,
    /// Largest effort magnitude (N·m or N).
    pub effort: T,
}

impl<T: Real> JointLimits<T> {
    /// No limits at all.
    ///
    /// # Example
    /// ```
    /// let l = limbkin_core::JointLimits::<f64>::unbounded();
    /// assert!(l.lower.is_infinite() && l.upper > 0.0);
    /// ```
    pub fn unbounded() -> Self {
        let inf = infinity::<T>();
        Self {
            lower: -inf,
            upper: inf,
            velocity: inf,
            effort: inf,
        }
    }

    /// Position limits only.
    pub fn position(lower: T, upper: T) -> Self {
        Self {
            lower,
            upper,
            ..Self::unbounded()
        }
    }

    /// True when both position limits are finite.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }
}

/// `+∞` in any scalar type.
pub(crate) fn infinity<T: Real>() -> T {
    T::one() / T::zero()
}
