//! Rigid transforms `aMb = (R, p)`: the pose of frame `b` in frame `a`.

use crate::spatial::{
    force::Force,
    mat3,
    motion::Motion,
    rotation::{rotate_symmetric, skew},
};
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

    /// The 4×4 homogeneous matrix `[[R, p], [0, 1]]` written row-major (C order, numpy's
    /// layout) into `out[..16]`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let m = limbkin_core::SE3::from_translation(Vector3::new(1.0, 2.0, 3.0));
    /// let mut h = [0.0; 16];
    /// m.write_row_major(&mut h);
    /// assert_eq!(h, [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 1.0, 3.0, 0.0, 0.0, 0.0, 1.0]);
    /// ```
    #[inline(always)]
    pub fn write_row_major(&self, out: &mut [T]) {
        let out = &mut out[..16];
        for r in 0..3 {
            for c in 0..3 {
                out[4 * r + c] = self.rotation[(r, c)];
            }
            out[4 * r + 3] = self.translation[r];
        }
        out[12..16].copy_from_slice(&[T::zero(), T::zero(), T::zero(), T::one()]);
    }

    /// Composition `aMc = aMb * bMc`.
    #[inline]
    pub fn compose(&self, other: &Self) -> Self {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        if let Some(c) = crate::spatial::simd::compose(self, other) {
            return c;
        }
        Self {
            rotation: mat3::mul(&self.rotation, &other.rotation),
            translation: mat3::mul_vec(&self.rotation, &other.translation) + self.translation,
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
            translation: -mat3::mul_vec(&rt, &self.translation),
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
        let r = &self.rotation;
        Self {
            rotation: mat3::tr_mul(r, &other.rotation),
            translation: mat3::tr_mul_vec(r, &(other.translation - self.translation)),
        }
    }

    /// Maps a point given in `b` to `a`: `R x + p`.
    #[inline]
    pub fn transform_point(&self, x: &Vector3<T>) -> Vector3<T> {
        mat3::mul_vec(&self.rotation, x) + self.translation
    }

    /// Maps a point given in `a` to `b`: `Rᵀ (x - p)`.
    #[inline]
    pub fn inverse_transform_point(&self, x: &Vector3<T>) -> Vector3<T> {
        mat3::tr_mul_vec(&self.rotation, &(x - self.translation))
    }

    /// Twist action `aXb · m_b`: `ω_a = R ω_b`, `v_a = R v_b + p × ω_a`.
    ///
    /// (Featherstone 2008, eq. 2.24, in `[linear; angular]` order.)
    #[inline]
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let angular = mat3::mul_vec(&self.rotation, &m.angular);
        Motion {
            linear: mat3::mul_vec(&self.rotation, &m.linear) + self.translation.cross(&angular),
            angular,
        }
    }

    /// Inverse twist action `bXa · m_a`: `ω_b = Rᵀ ω_a`, `v_b = Rᵀ (v_a - p × ω_a)`.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            linear: mat3::tr_mul_vec(
                &self.rotation,
                &(m.linear - self.translation.cross(&m.angular)),
            ),
            angular: mat3::tr_mul_vec(&self.rotation, &m.angular),
        }
    }

    /// Wrench action `aX*b · f_b`: `f_a = R f_b`, `n_a = R n_b + p × f_a`.
    #[inline]
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let linear = mat3::mul_vec(&self.rotation, &f.linear);
        Force {
            linear,
            angular: mat3::mul_vec(&self.rotation, &f.angular) + self.translation.cross(&linear),
        }
    }

    /// Inverse wrench action: `f_b = Rᵀ f_a`, `n_b = Rᵀ (n_a - p × f_a)`.
    #[inline]
    pub fn act_inv_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            linear: mat3::tr_mul_vec(&self.rotation, &f.linear),
            angular: mat3::tr_mul_vec(
                &self.rotation,
                &(f.angular - self.translation.cross(&f.linear)),
            ),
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

    /// The congruence `X* I Xᵀ*` of a symmetric 6×6 (articulated) inertia `I` given in `b`,
    /// which expresses it in `a` — by blocks instead of two 6×6 products. With
    /// `I = [[A, B], [Bᵀ, C]]`, `A' = R A Rᵀ`, `B' = R B Rᵀ`, `C' = R C Rᵀ` and `P = [p]×`:
    /// ```text
    /// X* I X*ᵀ = [[A', B' − A'P], [(B' − A'P)ᵀ, C' + P B' + (P B')ᵀ − P A' P]]
    /// ```
    /// (`X* = [[R, 0], [P R, R]]`, the [`force_action_matrix`](Self::force_action_matrix)).
    /// The result is exactly symmetric.
    #[inline]
    pub(crate) fn act_symmetric_inertia(&self, i6: &Matrix6<T>) -> Matrix6<T> {
        let r = &self.rotation;
        // (element copies: a view's `into_owned` goes through a generic iterator)
        let block = |r0: usize, c0: usize| Matrix3::from_fn(|r, c| i6[(r0 + r, c0 + c)]);
        let (a, b, c) = (block(0, 0), block(0, 3), block(3, 3));
        let a1 = rotate_symmetric(r, &a);
        let b1 = mat3::mul_tr(&mat3::mul(r, &b), r);
        let c1 = rotate_symmetric(r, &c);
        let p = skew(&self.translation);
        let upper_right = b1 - mat3::mul(&a1, &p);
        let pb = mat3::mul(&p, &b1);
        let pap = mat3::mul(&mat3::mul(&p, &a1), &p);
        let mut out = Matrix6::zeros();
        for col in 0..3 {
            for row in 0..3 {
                out[(row, col)] = a1[(row, col)];
                out[(row, 3 + col)] = upper_right[(row, col)];
                out[(3 + col, row)] = upper_right[(row, col)];
            }
            for row in 0..=col {
                let x = c1[(row, col)] + pb[(row, col)] + pb[(col, row)] - pap[(row, col)];
                out[(3 + row, 3 + col)] = x;
                out[(3 + col, 3 + row)] = x;
            }
        }
        out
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
