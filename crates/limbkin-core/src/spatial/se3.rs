//! Rigid transforms `aMb = (R, p)`: the pose of frame `b` in frame `a`.

use crate::spatial::{force::Force, motion::Motion};
use crate::Real;
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3};

/// A rigid transform `aMb`: `x_a = R x_b + p`.
///
/// Stored as a rotation matrix and a translation (as Pinocchio's `SE3`), so that
/// composition and the actions on twists and wrenches are a few 3×3 products.
#[doc(alias = "aMb")]
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SE3<T: Real> {
    /// Rotation `R` (columns: the axes of `b` expressed in `a`).
    pub rotation: Matrix3<T>,
    /// Translation `p`: the origin of `b` expressed in `a`.
    pub translation: Vector3<T>,
}

impl<T: Real> Default for SE3<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> SE3<T> {
    /// The identity transform.
    ///
    /// # Example
    /// ```
    /// let m = limbkin_core::SE3::<f64>::identity();
    /// assert_eq!(m.translation.norm(), 0.0);
    /// ```
    #[inline]
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A transform from its rotation and translation.
    #[inline]
    pub fn new(rotation: Matrix3<T>, translation: Vector3<T>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pure translation.
    #[inline]
    pub fn from_translation(translation: Vector3<T>) -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation,
        }
    }

    /// A pure rotation.
    #[inline]
    pub fn from_rotation(rotation: Matrix3<T>) -> Self {
        Self {
            rotation,
            translation: Vector3::zeros(),
        }
    }

    /// From a 4×4 homogeneous matrix (its last row is ignored).
    pub fn from_homogeneous(m: &Matrix4<T>) -> Self {
        Self {
            rotation: m.fixed_view::<3, 3>(0, 0).into_owned(),
            translation: m.fixed_view::<3, 1>(0, 3).into_owned(),
        }
    }

    /// The 4×4 homogeneous matrix `[[R, p], [0, 1]]`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let m = limbkin_core::SE3::from_translation(Vector3::new(1.0, 2.0, 3.0));
    /// assert_eq!(m.to_homogeneous()[(1, 3)], 2.0);
    /// ```
    pub fn to_homogeneous(&self) -> Matrix4<T> {
        let mut h = Matrix4::identity();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        h.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        h
    }

    /// Composition `aMc = aMb * bMc`.
    #[inline]
    pub fn compose(&self, other: &Self) -> Self {
        Self {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// Inverse `bMa = (Rᵀ, -Rᵀ p)`.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::{SE3, spatial::rotation::rpy_to_matrix};
    /// use nalgebra::Vector3;
    /// let m = SE3::new(rpy_to_matrix(0.1, 0.2, 0.3), Vector3::new(1.0, 2.0, 3.0));
    /// let id = m.compose(&m.inverse());
    /// assert!((id.to_homogeneous() - nalgebra::Matrix4::identity()).norm() < 1e-15);
    /// ```
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Inverts in place.
    #[inline]
    pub fn inverse_mut(&mut self) {
        *self = self.inverse();
    }

    /// Relative transform `bMc = aMb⁻¹ * aMc` without forming the inverse.
    #[inline]
    pub fn inv_compose(&self, other: &Self) -> Self {
        let rt = self.rotation.transpose();
        Self {
            rotation: rt * other.rotation,
            translation: rt * (other.translation - self.translation),
        }
    }

    /// Maps a point given in `b` to `a`: `R x + p`.
    #[inline]
    pub fn transform_point(&self, x: &Vector3<T>) -> Vector3<T> {
        self.rotation * x + self.translation
    }

    /// Maps a point given in `a` to `b`: `Rᵀ (x - p)`.
    #[inline]
    pub fn inverse_transform_point(&self, x: &Vector3<T>) -> Vector3<T> {
        self.rotation.tr_mul(&(x - self.translation))
    }

    /// Twist action `aXb · m_b`: `ω_a = R ω_b`, `v_a = R v_b + p × ω_a`.
    ///
    /// (Featherstone 2008, eq. 2.24, in `[linear; angular]` order.)
    #[inline]
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let angular = self.rotation * m.angular;
        Motion {
            linear: self.rotation * m.linear + self.translation.cross(&angular),
            angular,
        }
    }

    /// Inverse twist action `bXa · m_a`: `ω_b = Rᵀ ω_a`, `v_b = Rᵀ (v_a - p × ω_a)`.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            linear: self
                .rotation
                .tr_mul(&(m.linear - self.translation.cross(&m.angular))),
            angular: self.rotation.tr_mul(&m.angular),
        }
    }

    /// Wrench action `aX*b · f_b`: `f_a = R f_b`, `n_a = R n_b + p × f_a`.
    #[inline]
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let linear = self.rotation * f.linear;
        Force {
            linear,
            angular: self.rotation * f.angular + self.translation.cross(&linear),
        }
    }

    /// Inverse wrench action: `f_b = Rᵀ f_a`, `n_b = Rᵀ (n_a - p × f_a)`.
    #[inline]
    pub fn act_inv_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            linear: self.rotation.tr_mul(&f.linear),
            angular: self
                .rotation
                .tr_mul(&(f.angular - self.translation.cross(&f.linear))),
        }
    }

    /// The 6×6 twist transform `[[R, [p]× R], [0, R]]` (for tests and users; the
    /// algorithms use [`act_motion`](Self::act_motion)).
    pub fn action_matrix(&self) -> Matrix6<T> {
        let mut x = Matrix6::zeros();
        let px_r = crate::spatial::rotation::skew(&self.translation) * self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&px_r);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x
    }

    /// The 6×6 wrench transform `[[R, 0], [[p]× R, R]]` (the inverse transpose of
    /// [`action_matrix`](Self::action_matrix)); moves articulated inertias: `I_a = X* I_b X*ᵀ`.
    pub fn force_action_matrix(&self) -> Matrix6<T> {
        let mut x = Matrix6::zeros();
        let px_r = crate::spatial::rotation::skew(&self.translation) * self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&px_r);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x
    }

    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation
            .iter()
            .chain(self.translation.iter())
            .all(|x| x.is_finite())
    }

    /// Converts the scalar type (for example `f64` → `f32`).
    pub fn cast<U: Real>(&self) -> SE3<U> {
        SE3 {
            rotation: self.rotation.map(crate::cast_scalar),
            translation: self.translation.map(crate::cast_scalar),
        }
    }
}

impl<T: Real> core::ops::Mul for SE3<T> {
    type Output = SE3<T>;
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(&rhs)
    }
}
