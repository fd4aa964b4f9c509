//! Twists (spatial velocities and accelerations) `[v; ω]`.

use crate::spatial::force::Force;
use crate::Real;
use nalgebra::{Vector3, Vector6};

/// A spatial motion vector `[linear; angular]`: the velocity `v` of the point at
/// the origin of the frame it is expressed in, and the angular velocity `ω`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Motion<T: Real> {
    /// Linear part `v`.
    pub linear: Vector3<T>,
    /// Angular part `ω`.
    pub angular: Vector3<T>,
}

impl<T: Real> Default for Motion<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real> Motion<T> {
    /// The zero twist.
    #[inline]
    pub fn zero() -> Self {
        Self {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    /// From its linear and angular parts.
    #[inline]
    pub fn new(linear: Vector3<T>, angular: Vector3<T>) -> Self {
        Self { linear, angular }
    }

    /// As a 6-vector `[v; ω]`.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::Motion;
    /// use nalgebra::Vector3;
    /// let m = Motion::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0));
    /// assert_eq!(m.to_vector()[3], 4.0); // angular part comes second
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

    /// From a 6-vector `[v; ω]`.
    #[inline]
    pub fn from_vector(v: &Vector6<T>) -> Self {
        Self {
            linear: Vector3::new(v[0], v[1], v[2]),
            angular: Vector3::new(v[3], v[4], v[5]),
        }
    }

    /// Motion cross product `self × m`: `[ω × v_m + v × ω_m; ω × ω_m]`
    /// (Featherstone's `crm(self) m`).
    #[inline]
    pub fn cross_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product `self ×* f`: `[ω × f; ω × n + v × f]`
    /// (Featherstone's `crf(self) f`).
    #[inline]
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Power `⟨m, f⟩ = v·f + ω·n`.
    #[inline]
    pub fn dot(&self, f: &Force<T>) -> T {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// Scales both parts.
    #[inline]
    pub fn scale(&self, s: T) -> Self {
        Self {
            linear: self.linear * s,
            angular: self.angular * s,
        }
    }
}

impl<T: Real> core::ops::Add for Motion<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl<T: Real> core::ops::Sub for Motion<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            linear: self.linear - o.linear,
            angular: self.angular - o.angular,
        }
    }
}

impl<T: Real> core::ops::Neg for Motion<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            linear: -self.linear,
            angular: -self.angular,
        }
    }
}

impl<T: Real> core::ops::AddAssign for Motion<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}
