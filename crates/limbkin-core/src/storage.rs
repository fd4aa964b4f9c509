//! Where a [`Model`](crate::Model) and a [`Workspace`](crate::Workspace) keep their data,
//! chosen by their storage parameter `S`:
//! - [`Heap`] (feature `alloc`, the default): `Vec`, `DVector`, `DMatrix`, sized at run time
//!   without a limit — URDF models, the Python module;
//! - [`Fixed<N, F>`]: fixed-capacity arrays for up to `N` joints and `F` frames, built without
//!   any allocator — firmware, `static` arms, hard real-time loops.
//!
//! The algorithms are written once: they read lists as slices and matrices through
//! `Index<(row, col)>` and nalgebra views, whatever the storage.
//!
//! ```
//! use limbkin_core::{DhConvention, DhJoint, Fixed, Model, Workspace, algo::rnea::gravity_torques};
//! // the planar 2R arm in a model and a workspace that never touch an allocator
//! let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
//! let model = Model::<f32, Fixed<6, 10>>::from_dh_in(&rows, DhConvention::Standard, None, None).unwrap();
//! let mut ws = Workspace::new(&model);
//! assert_eq!(gravity_torques(&model, &mut ws, &[0.0, 0.0]).unwrap().len(), 2);
//! // more joints than the capacity is a typed error, not a panic
//! let seven: [DhJoint<f32>; 7] = core::array::from_fn(|_| DhJoint::revolute(1.0, 0.0, 0.0, 0.0));
//! assert!(Model::<f32, Fixed<6, 10>>::from_dh_in(&seven, DhConvention::Standard, None, None).is_err());
//! ```

use crate::Real;
use core::fmt::Debug;
use core::ops::{Deref, DerefMut, Index, IndexMut};
use nalgebra::{DMatrixView, DMatrixViewMut, Dyn, MatrixView, MatrixViewMut, SMatrix, U1, U6};

/// What a storage can hold: plain values with a neutral element to fill unused slots.
pub trait Element: Clone + Debug + PartialEq + Default {}
impl<E: Clone + Debug + PartialEq + Default> Element for E {}

/// The 6 × dof view every Jacobian buffer gives, whatever its storage.
pub type JacobianView<'a, T> = MatrixView<'a, T, U6, Dyn, U1, U6>;
/// The mutable 6 × dof view.
pub type JacobianViewMut<'a, T> = MatrixViewMut<'a, T, U6, Dyn, U1, U6>;

/// A growable list: `Vec<E>` on the heap, [`FixedList<E, C>`] in fixed capacity.
pub trait List<E>: Deref<Target = [E]> + DerefMut + Clone + Debug + PartialEq {
    /// Largest length this list can have (`usize::MAX` on the heap).
    const CAPACITY: usize;
    /// An empty list.
    fn empty() -> Self;
    /// Appends `e`, or gives it back when the list is full.
    fn try_push(&mut self, e: E) -> core::result::Result<(), E>;
    /// `len` copies of `e`, or `None` above the capacity.
    fn filled(len: usize, e: E) -> Option<Self>
    where
        E: Clone,
    {
        if len > Self::CAPACITY {
            return None;
        }
        let mut l = Self::empty();
        for _ in 0..len {
            l.try_push(e.clone()).ok()?;
        }
        Some(l)
    }
}

/// A length-`dof` vector of scalars (`DVector` on the heap).
pub trait VectorBuf<T: Real>:
    Index<usize, Output = T> + IndexMut<usize> + Clone + Debug + PartialEq
{
    /// `n` zeros, or `None` above the capacity.
    fn zeros(n: usize) -> Option<Self>;
    /// The entries.
    fn as_slice(&self) -> &[T];
    /// The entries, writable.
    fn as_mut_slice(&mut self) -> &mut [T];
}

/// A `dof × dof` matrix (`DMatrix` on the heap).
pub trait MatrixBuf<T: Real>:
    Index<(usize, usize), Output = T> + IndexMut<(usize, usize)> + Clone + Debug + PartialEq
{
    /// An `n × n` zero matrix, or `None` above the capacity.
    fn zeros(n: usize) -> Option<Self>;
    /// The matrix as a view.
    fn view(&self) -> DMatrixView<'_, T>;
    /// The matrix as a writable view.
    fn view_mut(&mut self) -> DMatrixViewMut<'_, T>;
    /// The column-major data and its leading dimension (column stride).
    fn raw(&self) -> (&[T], usize);
    /// [`raw`](Self::raw), writable (entry `(r, c)` at `c · stride + r`).
    fn raw_mut(&mut self) -> (&mut [T], usize);
}

/// A `6 × dof` matrix (`Matrix6xX` on the heap): Jacobians, motion subspaces in base axes.
pub trait JacobianBuf<T: Real>:
    Index<(usize, usize), Output = T> + IndexMut<(usize, usize)> + Clone + Debug + PartialEq
{
    /// A `6 × n` zero matrix, or `None` above the capacity.
    fn zeros(n: usize) -> Option<Self>;
    /// The matrix as a view.
    fn view(&self) -> JacobianView<'_, T>;
    /// The matrix as a writable view.
    fn view_mut(&mut self) -> JacobianViewMut<'_, T>;
    /// The `6 n` entries, column-major.
    fn as_slice(&self) -> &[T];
    /// The `6 n` entries, column-major, writable.
    fn as_mut_slice(&mut self) -> &mut [T];
}

/// The family of buffer types a model and its workspace use.
pub trait Storage: Copy + Clone + Debug + PartialEq + Default + 'static {
    /// Per-joint lists (capacity ≥ dof).
    type Joints<E: Element>: List<E>;
    /// Per-body lists with the universe at index 0 (capacity ≥ dof + 1).
    type Bodies<E: Element>: List<E>;
    /// Per-frame lists (named frames, diagnostics).
    type Frames<E: Element>: List<E>;
    /// Joint-space vectors.
    type Vector<T: Real>: VectorBuf<T>;
    /// Joint-space square matrices.
    type Matrix<T: Real>: MatrixBuf<T>;
    /// 6 × dof matrices.
    type Jacobian<T: Real>: JacobianBuf<T>;
    /// Largest number of joints (`usize::MAX` on the heap).
    const MAX_JOINTS: usize;
}

/// The storage models and workspaces use when none is named: [`Heap`] with the `alloc`
/// feature, [`Fixed<16, 48>`] without it.
#[cfg(feature = "alloc")]
pub type DefaultStorage = Heap;
/// The storage models and workspaces use when none is named: [`Heap`] with the `alloc`
/// feature, [`Fixed<16, 48>`] without it.
#[cfg(not(feature = "alloc"))]
pub type DefaultStorage = Fixed<16, 48>;

// ---------------------------------------------------------------------------------------
// fixed capacity

/// A list of at most `C` items in an inline array (no allocation).
#[derive(Clone, Debug)]
pub struct FixedList<E, const C: usize> {
    len: usize,
    items: [E; C],
}

impl<E: PartialEq, const C: usize> PartialEq for FixedList<E, C> {
    fn eq(&self, other: &Self) -> bool {
        self.deref() == other.deref()
    }
}

impl<E: Default, const C: usize> Default for FixedList<E, C> {
    fn default() -> Self {
        Self {
            len: 0,
            items: core::array::from_fn(|_| E::default()),
        }
    }
}

impl<E, const C: usize> Deref for FixedList<E, C> {
    type Target = [E];
    #[inline]
    fn deref(&self) -> &[E] {
        &self.items[..self.len]
    }
}

impl<E, const C: usize> DerefMut for FixedList<E, C> {
    #[inline]
    fn deref_mut(&mut self) -> &mut [E] {
        &mut self.items[..self.len]
    }
}

impl<E: Element, const C: usize> List<E> for FixedList<E, C> {
    const CAPACITY: usize = C;
    fn empty() -> Self {
        Self::default()
    }
    fn try_push(&mut self, e: E) -> core::result::Result<(), E> {
        match self.items.get_mut(self.len) {
            Some(slot) => {
                *slot = e;
                self.len += 1;
                Ok(())
            }
            None => Err(e),
        }
    }
}

impl<T: Real, const C: usize> VectorBuf<T> for FixedList<T, C> {
    fn zeros(n: usize) -> Option<Self> {
        (n <= C).then(|| Self {
            len: n,
            items: [T::zero(); C],
        })
    }
    #[inline]
    fn as_slice(&self) -> &[T] {
        self
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [T] {
        self
    }
}

impl<E, const C: usize> Index<usize> for FixedList<E, C> {
    type Output = E;
    #[inline]
    fn index(&self, i: usize) -> &E {
        &self.deref()[i]
    }
}

impl<E, const C: usize> IndexMut<usize> for FixedList<E, C> {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut E {
        &mut self.deref_mut()[i]
    }
}

/// An `n × n` matrix (`n ≤ N`) in an inline `N × N` array, column-major with leading
/// dimension `N`.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedMatrix<T: Real, const N: usize> {
    n: usize,
    data: SMatrix<T, N, N>,
}

impl<T: Real, const N: usize> Index<(usize, usize)> for FixedMatrix<T, N> {
    type Output = T;
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &T {
        debug_assert!(i < self.n && j < self.n);
        &self.data[(i, j)]
    }
}

impl<T: Real, const N: usize> IndexMut<(usize, usize)> for FixedMatrix<T, N> {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut T {
        debug_assert!(i < self.n && j < self.n);
        &mut self.data[(i, j)]
    }
}

impl<T: Real, const N: usize> MatrixBuf<T> for FixedMatrix<T, N> {
    fn zeros(n: usize) -> Option<Self> {
        (n <= N).then(|| Self {
            n,
            data: SMatrix::zeros(),
        })
    }
    fn view(&self) -> DMatrixView<'_, T> {
        DMatrixView::from_slice_with_strides_generic(
            self.data.as_slice(),
            Dyn(self.n),
            Dyn(self.n),
            U1,
            Dyn(N),
        )
    }
    fn view_mut(&mut self) -> DMatrixViewMut<'_, T> {
        DMatrixViewMut::from_slice_with_strides_generic(
            self.data.as_mut_slice(),
            Dyn(self.n),
            Dyn(self.n),
            U1,
            Dyn(N),
        )
    }
    fn raw(&self) -> (&[T], usize) {
        (self.data.as_slice(), N)
    }
    fn raw_mut(&mut self) -> (&mut [T], usize) {
        (self.data.as_mut_slice(), N)
    }
}

/// A `6 × n` matrix (`n ≤ N`) in an inline `6 × N` array.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedJacobian<T: Real, const N: usize> {
    n: usize,
    data: SMatrix<T, 6, N>,
}

impl<T: Real, const N: usize> Index<(usize, usize)> for FixedJacobian<T, N> {
    type Output = T;
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &T {
        debug_assert!(j < self.n);
        &self.data[(i, j)]
    }
}

impl<T: Real, const N: usize> IndexMut<(usize, usize)> for FixedJacobian<T, N> {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut T {
        debug_assert!(j < self.n);
        &mut self.data[(i, j)]
    }
}

impl<T: Real, const N: usize> JacobianBuf<T> for FixedJacobian<T, N> {
    fn zeros(n: usize) -> Option<Self> {
        (n <= N).then(|| Self {
            n,
            data: SMatrix::zeros(),
        })
    }
    #[inline]
    fn view(&self) -> JacobianView<'_, T> {
        self.data.columns(0, self.n)
    }
    #[inline]
    fn view_mut(&mut self) -> JacobianViewMut<'_, T> {
        self.data.columns_mut(0, self.n)
    }
    #[inline]
    fn as_slice(&self) -> &[T] {
        &self.data.as_slice()[..6 * self.n]
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [T] {
        &mut self.data.as_mut_slice()[..6 * self.n]
    }
}

/// Fixed capacity: up to `N` joints and `F` frames, all inline; no allocator needed.
/// Implemented for `N` in `1..=32` and any `F`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Fixed<const N: usize, const F: usize>;

macro_rules! fixed_capacities {
    ($($n:literal => $bodies:literal),* $(,)?) => {$(
        impl<const F: usize> Storage for Fixed<$n, F> {
            type Joints<E: Element> = FixedList<E, $n>;
            type Bodies<E: Element> = FixedList<E, $bodies>;
            type Frames<E: Element> = FixedList<E, F>;
            type Vector<T: Real> = FixedList<T, $n>;
            type Matrix<T: Real> = FixedMatrix<T, $n>;
            type Jacobian<T: Real> = FixedJacobian<T, $n>;
            const MAX_JOINTS: usize = $n;
        }
    )*};
}

fixed_capacities!(
    1 => 2, 2 => 3, 3 => 4, 4 => 5, 5 => 6, 6 => 7, 7 => 8, 8 => 9, 9 => 10, 10 => 11,
    11 => 12, 12 => 13, 13 => 14, 14 => 15, 15 => 16, 16 => 17, 17 => 18, 18 => 19,
    19 => 20, 20 => 21, 21 => 22, 22 => 23, 23 => 24, 24 => 25, 25 => 26, 26 => 27,
    27 => 28, 28 => 29, 29 => 30, 30 => 31, 31 => 32, 32 => 33,
);

// ---------------------------------------------------------------------------------------
// heap

#[cfg(feature = "alloc")]
mod heap {
    use super::*;
    use alloc::vec::Vec;
    use nalgebra::{DMatrix, DVector, Matrix6xX};

    /// Heap storage (feature `alloc`): any number of joints and frames.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
    pub struct Heap;

    impl Storage for Heap {
        type Joints<E: Element> = Vec<E>;
        type Bodies<E: Element> = Vec<E>;
        type Frames<E: Element> = Vec<E>;
        type Vector<T: Real> = DVector<T>;
        type Matrix<T: Real> = DMatrix<T>;
        type Jacobian<T: Real> = Matrix6xX<T>;
        const MAX_JOINTS: usize = usize::MAX;
    }

    impl<E: Element> List<E> for Vec<E> {
        const CAPACITY: usize = usize::MAX;
        fn empty() -> Self {
            Vec::new()
        }
        fn try_push(&mut self, e: E) -> core::result::Result<(), E> {
            self.push(e);
            Ok(())
        }
        fn filled(len: usize, e: E) -> Option<Self> {
            Some(alloc::vec![e; len])
        }
    }

    impl<T: Real> VectorBuf<T> for DVector<T> {
        fn zeros(n: usize) -> Option<Self> {
            Some(DVector::zeros(n))
        }
        #[inline]
        fn as_slice(&self) -> &[T] {
            nalgebra::Matrix::as_slice(self)
        }
        #[inline]
        fn as_mut_slice(&mut self) -> &mut [T] {
            nalgebra::Matrix::as_mut_slice(self)
        }
    }

    impl<T: Real> MatrixBuf<T> for DMatrix<T> {
        fn zeros(n: usize) -> Option<Self> {
            Some(DMatrix::zeros(n, n))
        }
        fn view(&self) -> DMatrixView<'_, T> {
            self.as_view()
        }
        fn view_mut(&mut self) -> DMatrixViewMut<'_, T> {
            self.as_view_mut()
        }
        fn raw(&self) -> (&[T], usize) {
            (nalgebra::Matrix::as_slice(self), self.nrows())
        }
        fn raw_mut(&mut self) -> (&mut [T], usize) {
            let rows = self.nrows();
            (nalgebra::Matrix::as_mut_slice(self), rows)
        }
    }

    impl<T: Real> JacobianBuf<T> for Matrix6xX<T> {
        fn zeros(n: usize) -> Option<Self> {
            Some(Matrix6xX::zeros(n))
        }
        #[inline]
        fn view(&self) -> JacobianView<'_, T> {
            self.columns(0, self.ncols())
        }
        #[inline]
        fn view_mut(&mut self) -> JacobianViewMut<'_, T> {
            let n = self.ncols();
            self.columns_mut(0, n)
        }
        #[inline]
        fn as_slice(&self) -> &[T] {
            nalgebra::Matrix::as_slice(self)
        }
        #[inline]
        fn as_mut_slice(&mut self) -> &mut [T] {
            nalgebra::Matrix::as_mut_slice(self)
        }
    }
}

#[cfg(feature = "alloc")]
pub use heap::Heap;
