//! Symmetric 6 × 6 matrices by their upper triangle: the articulated inertias of `M⁻¹`'s
//! backward pass, where every update (`IA += oI`, `IA −= U Uᵀ / D`) keeps the symmetry,
//! so 21 entries are updated instead of 36 and `IA` stays exactly symmetric.

use crate::spatial::inertia::OriginInertia;
use crate::Real;

/// Index of entry `(r, c)`, `r ≤ c`, in the row-by-row upper triangle.
const fn at(r: usize, c: usize) -> usize {
    let (r, c) = if r <= c { (r, c) } else { (c, r) };
    r * 6 - r * (r.saturating_sub(1)) / 2 - r + c
}

/// A symmetric 6 × 6 matrix: the upper triangle, row by row
/// (`(0,0) … (0,5), (1,1) … (1,5), …, (5,5)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sym6<T: Real>(pub [T; 21]);

impl<T: Real> Sym6<T> {
    #[inline]
    pub fn zero() -> Self {
        Self([T::zero(); 21])
    }

    /// Entry `(r, c)` (either order).
    #[inline(always)]
    pub fn get(&self, r: usize, c: usize) -> T {
        self.0[at(r, c)]
    }

    /// `self += [[m E, −[h]×], [[h]×, I_o]]` (an inertia about the frame's origin,
    /// Featherstone 2008 eq. 2.63).
    #[inline]
    pub fn add_inertia(&mut self, i: &OriginInertia<T>) {
        let s = &mut self.0;
        let h = &i.first_moment;
        for k in 0..3 {
            s[at(k, k)] += i.mass;
        }
        // the upper right block −[h]× = [[0, h_z, −h_y], [−h_z, 0, h_x], [h_y, −h_x, 0]]
        s[at(0, 4)] += h.z;
        s[at(0, 5)] -= h.y;
        s[at(1, 3)] -= h.z;
        s[at(1, 5)] += h.x;
        s[at(2, 3)] += h.y;
        s[at(2, 4)] -= h.x;
        for r in 0..3 {
            for c in r..3 {
                s[at(3 + r, 3 + c)] += i.rotational[(r, c)];
            }
        }
    }

    /// `self · v`.
    #[inline]
    pub fn mul(&self, v: &[T; 6]) -> [T; 6] {
        core::array::from_fn(|r| {
            (self.get(r, 0) * v[0] + self.get(r, 1) * v[1] + self.get(r, 2) * v[2])
                + (self.get(r, 3) * v[3] + self.get(r, 4) * v[4] + self.get(r, 5) * v[5])
        })
    }

    /// `self −= u wᵀ` for `w = s u` (a scaled outer product, symmetric): entry `(r, c)`
    /// loses `u_r w_c`.
    #[inline]
    pub fn sub_outer(&mut self, u: &[T; 6], w: &[T; 6]) {
        for r in 0..6 {
            for c in r..6 {
                self.0[at(r, c)] -= u[r] * w[c];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

    #[test]
    fn the_indices_cover_the_upper_triangle_once() {
        let mut seen = [0; 21];
        for r in 0..6 {
            for c in r..6 {
                seen[at(r, c)] += 1;
                assert_eq!(at(r, c), at(c, r));
            }
        }
        assert_eq!(seen, [1; 21]);
    }

    /// Every operation against the same on a full 6 × 6 matrix.
    #[test]
    fn operations_match_the_full_matrix() {
        let mut rng = SplitMix64::new(8);
        let mut u = || -> f64 { rng.uniform(-2.0, 2.0) };
        let (mut sym, mut full) = (Sym6::<f64>::zero(), Matrix6::<f64>::zeros());
        for _ in 0..5 {
            let a = Matrix3::from_fn(|_, _| u());
            let inertia = OriginInertia {
                mass: u().abs(),
                first_moment: Vector3::new(u(), u(), u()),
                rotational: a * a.transpose(),
            };
            sym.add_inertia(&inertia);
            inertia.add_to_matrix(&mut full);
            let v: [f64; 6] = core::array::from_fn(|_| u());
            let want = full * Vector6::from_column_slice(&v);
            let got = sym.mul(&v);
            for r in 0..6 {
                assert!((got[r] - want[r]).abs() < 1e-12, "{got:?} vs {want}");
                for c in 0..6 {
                    assert!((sym.get(r, c) - full[(r, c)]).abs() < 1e-12);
                }
            }
            let s = u();
            let w = v.map(|x| x * s);
            sym.sub_outer(&v, &w);
            full -= Vector6::from_column_slice(&v) * Vector6::from_column_slice(&w).transpose();
            // the full matrix drifts from symmetry by rounding; the packed one cannot
            for r in 0..6 {
                for c in 0..6 {
                    assert!((sym.get(r, c) - full[(r, c)]).abs() < 1e-12);
                }
            }
        }
    }
}
