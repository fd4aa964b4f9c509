//! Wrenches (spatial forces) `[f; n]`.

use crate::Real;
use nalgebra::{Vector3, Vector6};

/// A spatial force `[linear; angular]`: the force `f` and the moment `n` about the
/// origin of the frame it is expressed in.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Force<T: Real> {
    /// Force `f`.
    pub linear: Vector3<T>,
    /// Moment `n` about the frame origin.
    pub angular: Vector3<T>,
}

impl<T: Real> Default for Force<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real> Force<T> {
    /// The zero wrench.
    #[inline]
    pub fn zero() -> Self {
        Self {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    /// From force and moment.
    #[inline]
    pub fn new(linear: Vector3<T>, angular: Vector3<T>) -> Self {
        Self { linear, angular }
    }

    /// As a 6-vector `[f; n]`.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::Force;
    /// use nalgebra::Vector3;
    /// let f = Force::new(Vector3::new(0.0, 0.0, -9.81), Vector3::zeros());
    /// assert_eq!(f.to_vector()[2], -9.81);
    /// ```
    #[inline]
    pub fn to_vector(&self) -> Vector6<T> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// From a 6-vector `[f; n]`.
    #[inline]
    pub fn from_vector(v: &Vector6<T>) -> Self {
        Self {
            linear: Vector3::new(v[0], v[1], v[2]),
            angular: Vector3::new(v[3], v[4], v[5]),
        }
    }
}

impl<T: Real> core::ops::Add for Force<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl<T: Real> core::ops::Sub for Force<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            linear: self.linear - o.linear,
            angular: self.angular - o.angular,
        }
    }
}

impl<T: Real> core::ops::AddAssign for Force<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl<T: Real> core::ops::Neg for Force<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            linear: -self.linear,
            angular: -self.angular,
        }
    }
}
