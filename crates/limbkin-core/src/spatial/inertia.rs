//! Spatial inertia of a rigid body: mass, centre of mass and rotational inertia.

use crate::spatial::{
    force::Force,
    mat3,
    motion::Motion,
    rotation::{rotate_symmetric, skew},
    se3::SE3,
};
use crate::Real;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// The spatial inertia of a rigid body, stored as Pinocchio stores it:
/// mass `m`, centre of mass `c` (in the frame the inertia is expressed in) and the
/// rotational inertia `I_c` about the centre of mass (in that frame's axes).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Inertia<T: Real> {
    /// Mass `m` (kg).
    pub mass: T,
    /// Centre of mass `c` (m).
    pub com: Vector3<T>,
    /// Rotational inertia about the centre of mass `I_c` (kg·m²), symmetric.
    pub rotational: Matrix3<T>,
}

impl<T: Real> Default for Inertia<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real> Inertia<T> {
    /// The inertia of nothing.
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            com: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// From mass, centre of mass and rotational inertia about the centre of mass.
    pub fn new(mass: T, com: Vector3<T>, rotational: Matrix3<T>) -> Self {
        Self {
            mass,
            com,
            rotational,
        }
    }

    /// A point mass `m` at `com`.
    pub fn point_mass(mass: T, com: Vector3<T>) -> Self {
        Self {
            mass,
            com,
            rotational: Matrix3::zeros(),
        }
    }

    /// Momentum `h = I·m`: `f = m (v - c × ω)`, `n = I_c ω + c × f`
    /// (Featherstone 2008, eq. 2.63, in `[linear; angular]` order).
    ///
    /// # Example
    /// ```
    /// use limbkin_core::{Inertia, Motion};
    /// use nalgebra::{Matrix3, Vector3};
    /// let body = Inertia::new(2.0, Vector3::new(1.0, 0.0, 0.0), Matrix3::zeros());
    /// // spinning about z at the origin moves the centre of mass along +y
    /// let h = body.mul_motion(&Motion::new(Vector3::zeros(), Vector3::z()));
    /// assert_eq!(h.linear, Vector3::new(0.0, 2.0, 0.0));
    /// ```
    #[inline]
    pub fn mul_motion(&self, m: &Motion<T>) -> Force<T> {
        let linear = (m.linear - self.com.cross(&m.angular)) * self.mass;
        Force {
            linear,
            angular: mat3::mul_vec(&self.rotational, &m.angular) + self.com.cross(&linear),
        }
    }

    /// The inertia expressed in frame `a` when `self` is expressed in `b` and `a_m_b = aMb`:
    /// `c_a = R c + p`, `I_a = R I_c Rᵀ`.
    #[inline]
    pub fn transformed(&self, a_m_b: &SE3<T>) -> Self {
        let r = &a_m_b.rotation;
        Self {
            mass: self.mass,
            com: a_m_b.transform_point(&self.com),
            rotational: mat3::mul_tr(&mat3::mul(r, &self.rotational), r),
        }
    }

    /// The inertia expressed in `b` when `self` is expressed in `a` (inverse of
    /// [`transformed`](Self::transformed)).
    #[inline]
    pub fn transformed_inv(&self, a_m_b: &SE3<T>) -> Self {
        let r = &a_m_b.rotation;
        Self {
            mass: self.mass,
            com: a_m_b.inverse_transform_point(&self.com),
            rotational: mat3::mul(&mat3::tr_mul(r, &self.rotational), r),
        }
    }

    /// The same inertia expressed in frame `a` (`a_m_b = aMb`, `self` in `b`), by its
    /// moments about `a`'s origin: `c_a = R c + p`, `I_o = R I_c Rᵀ + m [c_a]×ᵀ[c_a]×`.
    #[inline]
    pub(crate) fn at_origin_of(&self, a_m_b: &SE3<T>) -> OriginInertia<T> {
        Self {
            mass: self.mass,
            com: a_m_b.transform_point(&self.com),
            rotational: rotate_symmetric(&a_m_b.rotation, &self.rotational),
        }
        .at_origin()
    }

    /// The same inertia by its moments about the origin of its frame: `h = m c`,
    /// `I_o = I_c + m [c]×ᵀ[c]×` (exactly symmetric).
    #[inline]
    pub(crate) fn at_origin(&self) -> OriginInertia<T> {
        let c = &self.com;
        let h = c * self.mass;
        // m [c]×ᵀ[c]× = m (|c|² E − c cᵀ) = (h·c) E − h cᵀ
        let mut rotational = self.rotational;
        let hc = h.dot(c);
        for col in 0..3 {
            for row in 0..col {
                let x = rotational[(row, col)] - h[row] * c[col];
                rotational[(row, col)] = x;
                rotational[(col, row)] = x;
            }
            rotational[(col, col)] += hc - h[col] * c[col];
        }
        OriginInertia {
            mass: self.mass,
            first_moment: h,
            rotational,
        }
    }

    /// Rotational inertia about the frame origin: `I_c + m [c]×ᵀ [c]×` (parallel axes).
    pub fn rotational_at_origin(&self) -> Matrix3<T> {
        let s = skew(&self.com);
        self.rotational - s * s * self.mass
    }

    /// The 6×6 matrix `[[m E, -m [c]×], [m [c]×, I_c - m [c]×[c]×]]` (exactly symmetric).
    pub fn matrix(&self) -> Matrix6<T> {
        let mut out = Matrix6::zeros();
        self.at_origin().add_to_matrix(&mut out);
        out
    }

    /// Kinetic energy `½ mᵀ I m` of the body moving with twist `m`.
    pub fn kinetic_energy(&self, m: &Motion<T>) -> T {
        m.dot(&self.mul_motion(m)) * nalgebra::convert::<f64, T>(0.5)
    }
}

impl<T: Real> core::ops::Add for Inertia<T> {
    type Output = Self;
    /// The inertia of two bodies rigidly joined, both expressed in the same frame:
    /// `m = m₁ + m₂`, `c = (m₁c₁ + m₂c₂)/m`, `I_c = Σ I_i + m_i [d_i]×ᵀ[d_i]×`, `d_i = c_i - c`.
    fn add(self, o: Self) -> Self {
        let mass = self.mass + o.mass;
        if mass == T::zero() {
            return Self {
                mass,
                com: Vector3::zeros(),
                rotational: self.rotational + o.rotational,
            };
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        let s1 = skew(&(self.com - com));
        let s2 = skew(&(o.com - com));
        let rotational = self.rotational + o.rotational - s1 * s1 * self.mass - s2 * s2 * o.mass;
        Self {
            mass,
            com,
            rotational,
        }
    }
}

impl<T: Real> core::ops::AddAssign for Inertia<T> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

/// A spatial inertia by its moments about the origin of the frame it is expressed in:
/// mass `m`, first moment `h = m c` and rotational inertia about the origin
/// `I_o = I_c + m [c]×ᵀ[c]×` — the blocks of the 6×6 matrix `[[m E, −[h]×], [[h]×, I_o]]`
/// (Featherstone 2008, eq. 2.63). Inertias expressed in one frame add block by block, which
/// makes this the form for composite inertias accumulated in one frame (CRBA in WORLD).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OriginInertia<T: Real> {
    /// Mass `m`.
    pub mass: T,
    /// First moment of mass `h = m c`.
    pub first_moment: Vector3<T>,
    /// Rotational inertia about the frame origin `I_o`, symmetric.
    pub rotational: Matrix3<T>,
}

impl<T: Real> OriginInertia<T> {
    /// The inertia of nothing.
    #[inline]
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// Momentum `I·m`: `f = m v − h × ω`, `n = I_o ω + h × v`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion<T>) -> Force<T> {
        Force {
            linear: m.linear * self.mass - self.first_moment.cross(&m.angular),
            angular: mat3::mul_vec(&self.rotational, &m.angular)
                + self.first_moment.cross(&m.linear),
        }
    }
}

impl<T: Real> OriginInertia<T> {
    /// The same inertia expressed in frame `a` (`a_m_b = aMb = (R, p)`, `self` in `b`), by
    /// its moments about `a`'s origin: with `g = R h`, `h_a = g + m p` and
    /// `I_a = R I_o Rᵀ + (2 p·g + m p·p) E − (g pᵀ + p gᵀ + m p pᵀ)`
    /// (`Σ mᵢ [rᵢ']×ᵀ[rᵢ']×` for `rᵢ' = R rᵢ + p`; no centre of mass needed, so a massless
    /// body with rotational inertia moves too).
    #[inline]
    pub fn transformed(&self, a_m_b: &SE3<T>) -> Self {
        let (p, m) = (&a_m_b.translation, self.mass);
        let g = mat3::mul_vec(&a_m_b.rotation, &self.first_moment);
        let mp = p * m;
        let mut rotational = rotate_symmetric(&a_m_b.rotation, &self.rotational);
        let s = (g + g).dot(p) + mp.dot(p);
        for c in 0..3 {
            for r in 0..c {
                let x = rotational[(r, c)] - (g[r] * p[c] + p[r] * g[c] + mp[r] * p[c]);
                rotational[(r, c)] = x;
                rotational[(c, r)] = x;
            }
            rotational[(c, c)] += s - (g[c] * p[c] + p[c] * g[c] + mp[c] * p[c]);
        }
        Self {
            mass: m,
            first_moment: g + mp,
            rotational,
        }
    }
}

impl<T: Real> OriginInertia<T> {
    /// Adds the 6×6 matrix `[[m E, −[h]×], [[h]×, I_o]]` to `m`.
    #[inline]
    pub fn add_to_matrix(&self, m: &mut Matrix6<T>) {
        let h = &self.first_moment;
        for k in 0..3 {
            m[(k, k)] += self.mass;
        }
        // −[h]× upper right, [h]× lower left
        m[(1, 3)] -= h.z;
        m[(2, 3)] += h.y;
        m[(0, 4)] += h.z;
        m[(2, 4)] -= h.x;
        m[(0, 5)] -= h.y;
        m[(1, 5)] += h.x;
        m[(4, 0)] += h.z;
        m[(5, 0)] -= h.y;
        m[(3, 1)] -= h.z;
        m[(5, 1)] += h.x;
        m[(3, 2)] += h.y;
        m[(4, 2)] -= h.x;
        for c in 0..3 {
            for r in 0..3 {
                m[(3 + r, 3 + c)] += self.rotational[(r, c)];
            }
        }
    }
}

impl<T: Real> core::ops::AddAssign for OriginInertia<T> {
    /// Two bodies rigidly joined, both expressed in the same frame.
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.rotational += o.rotational;
    }
}

/// `m v` for a 6×6 matrix, as explicit sums: nalgebra's generic product (gemv) measured
/// markedly slower at this size.
#[inline]
pub(crate) fn mul_matrix6<T: Real>(m: &Matrix6<T>, v: &Vector6<T>) -> Vector6<T> {
    Vector6::from_fn(|r, _| (0..6).fold(T::zero(), |acc, c| acc + m[(r, c)] * v[c]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use nalgebra::{Rotation3, Unit};

    fn random_pose(rng: &mut SplitMix64) -> SE3<f64> {
        let mut v = || {
            Vector3::new(
                rng.uniform(-2.0, 2.0),
                rng.uniform(-2.0, 2.0),
                rng.uniform(-2.0, 2.0),
            )
        };
        let axis = Unit::new_normalize(v());
        let angle = v().x * 1.5;
        SE3::new(Rotation3::from_axis_angle(&axis, angle).into_inner(), v())
    }

    /// Moving an inertia given about its frame's origin equals moving it by its centre of
    /// mass (the two forms of the parallel-axis theorem), and two moves compose; a massless
    /// body keeps its rotational inertia, turned.
    #[test]
    fn transformed_origin_inertia_matches_the_centre_of_mass_form() {
        let mut rng = SplitMix64::new(5);
        for _ in 0..200 {
            let mass = rng.uniform(0.0, 5.0);
            let com = Vector3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            );
            let a = Matrix3::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let inertia = Inertia::new(mass, com, a * a.transpose() + Matrix3::identity() * 0.1);
            let (x, y) = (random_pose(&mut rng), random_pose(&mut rng));
            let want = inertia.at_origin_of(&x);
            let got = inertia.at_origin().transformed(&x);
            let close = |p: &OriginInertia<f64>, q: &OriginInertia<f64>| {
                (p.mass - q.mass).abs() < 1e-12
                    && (p.first_moment - q.first_moment).amax() < 1e-12
                    && (p.rotational - q.rotational).amax() < 1e-11
                    && p.rotational == p.rotational.transpose()
            };
            assert!(close(&got, &want), "{got:?} vs {want:?}");
            let twice = inertia.at_origin().transformed(&y).transformed(&x);
            assert!(close(&twice, &inertia.at_origin_of(&x.compose(&y))));
        }
        let spinner = OriginInertia {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)),
        };
        let x = random_pose(&mut rng);
        let moved = spinner.transformed(&x);
        let want = x.rotation * spinner.rotational * x.rotation.transpose();
        assert!(moved.mass == 0.0 && moved.first_moment == Vector3::zeros());
        assert!((moved.rotational - want).amax() < 1e-14);
    }
}
