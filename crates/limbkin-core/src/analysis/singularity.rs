//! Singularity analysis of a task Jacobian `J` (m × n, the task rows of a frame's 6 × n
//! Jacobian), from its singular value decomposition `J = U Σ Vᵀ`:
//! - singular values `σ_1 ≥ … ≥ σ_k` (`k = min(m, n)`), rank with the tolerance
//!   `max(m, n) · ε · σ_max` unless given;
//! - Yoshikawa's manipulability `w = √det(J Jᵀ) = σ_1 ⋯ σ_m` (0 when `n < m`;
//!   Yoshikawa 1985), the condition number `σ_1 / σ_m` (∞ at a singularity);
//! - the directions in which the tip cannot move — the left singular vectors `u_i` with
//!   `σ_i ≤ tol` (and all `u_i`, `i > n`) — and the joint motions that do not move it,
//!   the right singular vectors `v_i`, `i > rank` (lecture: "for each singular
//!   configuration, show in which direction the endpoint cannot have a non-zero velocity");
//! - the velocity ellipsoid `{J q̇ : |q̇| ≤ 1}` (axes `u_i`, radii `σ_i`) and the force
//!   ellipsoid `{f : |Jᵀ f| ≤ 1}` (axes `u_i`, radii `1/σ_i`).

use crate::algo::jacobian::frame_jacobian_unchecked;
use crate::analysis::task::Task;
use crate::error::{check_state, Result};
use crate::linalg::svd::{svd, SvdRef};
use crate::model::frame::FrameId;
use crate::model::{Model, Reference};
use crate::storage::{DefaultStorage, JacobianBuf, MatrixBuf, Storage};
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::{DMatrixView, DMatrixViewMut, Dyn, Matrix6, Vector6, U1};

/// The SVD of a task Jacobian and what it tells; owns its buffers (allocation-free once made).
#[derive(Clone, Debug)]
pub struct JacobianSvd<T: Real, S: Storage = DefaultStorage> {
    /// The task Jacobian in its first `m` rows.
    pub(crate) a: S::Jacobian<T>,
    work: S::Jacobian<T>,
    u: Matrix6<T>,
    sigma: Vector6<T>,
    v: S::Matrix<T>,
    /// LU scratch of the exact inverse.
    pub(crate) lu: S::Matrix<T>,
    m: usize,
    n: usize,
    rank: usize,
    tol: T,
}

/// The numbers of a singularity analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityInfo<T: Real> {
    /// Task dimension `m` and joints `n`.
    pub shape: (usize, usize),
    /// Numerical rank.
    pub rank: usize,
    /// The tolerance the rank used.
    pub tol: T,
    /// Largest singular value.
    pub sigma_max: T,
    /// Smallest task-space singular value `σ_m` (0 when `n < m`).
    pub sigma_min: T,
    /// `√det(J Jᵀ)`.
    pub manipulability: T,
    /// `σ_max / σ_min`; ∞ at a singularity (rank < m).
    pub condition: T,
    /// `rank < m`: some task direction cannot be moved in.
    pub is_singular: bool,
}

/// A view of the first `m` rows of a 6 × n buffer.
pub(crate) fn top_rows<T: Real, J: JacobianBuf<T>>(j: &J, m: usize) -> DMatrixView<'_, T> {
    let data = j.as_slice();
    let n = data.len() / 6;
    DMatrixView::from_slice_with_strides_generic(data, Dyn(m), Dyn(n), U1, Dyn(6))
}

/// A writable view of the first `m` rows of a 6 × n buffer.
pub(crate) fn top_rows_mut<T: Real, J: JacobianBuf<T>>(
    j: &mut J,
    m: usize,
) -> DMatrixViewMut<'_, T> {
    let data = j.as_mut_slice();
    let n = data.len() / 6;
    DMatrixViewMut::from_slice_with_strides_generic(data, Dyn(m), Dyn(n), U1, Dyn(6))
}

impl<T: Real, S: Storage> JacobianSvd<T, S> {
    /// Buffers for `model`'s Jacobians.
    pub fn new(model: &Model<T, S>) -> Self {
        let n = model.dof();
        let jac = || {
            S::Jacobian::<T>::zeros(n).unwrap_or_else(|| S::Jacobian::<T>::zeros(0).expect("empty"))
        };
        let square =
            || S::Matrix::<T>::zeros(n).unwrap_or_else(|| S::Matrix::<T>::zeros(0).expect("empty"));
        Self {
            a: jac(),
            work: jac(),
            u: Matrix6::identity(),
            sigma: Vector6::zeros(),
            v: square(),
            lu: square(),
            m: 0,
            n,
            rank: 0,
            tol: T::zero(),
        }
    }

    /// The SVD of the `task` rows of `j` (6 × n), rank with tolerance `tol`
    /// (default `max(m, n) · ε · σ_max`).
    pub fn compute<J: JacobianBuf<T>>(&mut self, j: &J, task: &Task, tol: Option<T>) -> Result<()> {
        task.select(j, &mut self.a);
        self.factor(task.dim(), tol)
    }

    /// The SVD of the first `m` rows already in `self.a`.
    pub(crate) fn factor(&mut self, m: usize, tol: Option<T>) -> Result<()> {
        if let Some(t) = tol {
            if !(t.is_finite() && t >= T::zero()) {
                return Err(crate::Error::InvalidArgument {
                    argument: "tol",
                    requirement: "must be finite and >= 0",
                });
            }
        }
        self.m = m;
        let a = top_rows(&self.a, m);
        let work = top_rows_mut(&mut self.work, m);
        svd(a, work, &mut self.u, &mut self.sigma, self.v.view_mut())?;
        let (rank, tol) = crate::linalg::svd::rank(&self.sigma, m, self.n, tol);
        self.rank = rank;
        self.tol = tol;
        Ok(())
    }

    /// The factorization, for the solvers of [`crate::linalg::inverse`].
    pub fn svd_ref(&self) -> Result<SvdRef<'_, T>> {
        Ok(SvdRef::new(self.m, &self.u, &self.sigma, self.v.view())?)
    }

    /// `(m, n)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.m, self.n)
    }

    /// `σ_1 ≥ … ≥ σ_k`, `k = min(m, n)`.
    pub fn singular_values(&self) -> &[T] {
        &self.sigma.as_slice()[..self.m.min(self.n)]
    }

    /// Numerical rank.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The rank tolerance used.
    pub fn tol(&self) -> T {
        self.tol
    }

    /// `U` (m × m, top-left block of a 6 × 6): the task-space principal directions.
    pub fn u(&self) -> nalgebra::MatrixView<'_, T, Dyn, Dyn, U1, nalgebra::U6> {
        self.u.view((0, 0), (self.m, self.m))
    }

    /// `V` (n × n): the joint-space principal directions.
    pub fn v(&self) -> DMatrixView<'_, T> {
        self.v.view()
    }

    /// The directions the tip cannot move in: columns `rank..m` of `U`.
    pub fn lost_directions(&self) -> nalgebra::MatrixView<'_, T, Dyn, Dyn, U1, nalgebra::U6> {
        self.u.view((0, self.rank), (self.m, self.m - self.rank))
    }

    /// The joint motions that do not move the tip: columns `rank..n` of `V`.
    pub fn null_motions(&self) -> DMatrixView<'_, T> {
        let (data, ld) = self.v.raw();
        let (n, r) = (self.n, self.rank);
        DMatrixView::from_slice_with_strides_generic(
            &data[r * ld..],
            Dyn(n),
            Dyn(n - r),
            U1,
            Dyn(ld),
        )
    }

    /// The summary numbers.
    pub fn info(&self) -> SingularityInfo<T> {
        let (m, n) = (self.m, self.n);
        let k = m.min(n);
        let sigma_max = if k > 0 { self.sigma[0] } else { T::zero() };
        let sigma_min = if n < m || k == 0 {
            T::zero()
        } else {
            self.sigma[m - 1]
        };
        let manipulability = if n < m {
            T::zero()
        } else {
            self.sigma.iter().take(m).fold(T::one(), |p, s| p * *s)
        };
        let condition = if self.rank == m && sigma_min > T::zero() {
            sigma_max / sigma_min
        } else {
            T::one() / T::zero()
        };
        SingularityInfo {
            shape: (m, n),
            rank: self.rank,
            tol: self.tol,
            sigma_max,
            sigma_min,
            manipulability,
            condition,
            is_singular: self.rank < m,
        }
    }

    /// Radii of the velocity ellipsoid `{J q̇ : |q̇| ≤ 1}` along the columns of [`u`](Self::u):
    /// `σ_i` (0 for the directions beyond `n`), into `out[..m]`.
    pub fn velocity_radii(&self, out: &mut [T]) {
        for (i, o) in out.iter_mut().enumerate().take(self.m) {
            *o = if i < self.n { self.sigma[i] } else { T::zero() };
        }
    }

    /// Radii of the force ellipsoid `{f : |Jᵀ f| ≤ 1}` along the columns of [`u`](Self::u):
    /// `1/σ_i`, and ∞ for the directions beyond the rank (`σ_i ≤ tol`: the structure holds
    /// the force alone), into `out[..m]`.
    pub fn force_radii(&self, out: &mut [T]) {
        self.velocity_radii(out);
        for (i, o) in out.iter_mut().enumerate().take(self.m) {
            *o = if i < self.rank {
                T::one() / *o
            } else {
                T::one() / T::zero()
            };
        }
    }
}

/// The Jacobian of `frame` at `q` in `reference`, its `task` rows factorized into `svd`,
/// and the summary numbers.
///
/// # Example: the planar 2R arm is singular when stretched (q2 = 0)
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference};
/// use limbkin_core::analysis::{singularity::{singularity, JacobianSvd}, task::Task};
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let (mut ws, mut svd) = (Workspace::new(&model), JacobianSvd::new(&model));
/// let xy = Task::from_rows(&[0, 1]).unwrap();
/// let info = singularity(&model, &mut ws, &mut svd, &[0.4, 0.0], model.tip(),
///     Reference::LocalWorldAligned, &xy, None).unwrap();
/// assert!(info.is_singular && info.manipulability.abs() < 1e-12);
/// // the tip cannot move along the arm, direction ±(cos q1, sin q1)
/// let lost = svd.lost_directions();
/// assert!((lost[(0, 0)].abs() - 0.4f64.cos()).abs() < 1e-12);
/// // away from it, w = |det J| = l1 l2 |sin q2|
/// let info = singularity(&model, &mut ws, &mut svd, &[0.4, 1.0], model.tip(),
///     Reference::LocalWorldAligned, &xy, None).unwrap();
/// assert!((info.manipulability - 1.0f64.sin()).abs() < 1e-12);
/// ```
pub fn singularity<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    svd: &mut JacobianSvd<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
    task: &Task,
    tol: Option<T>,
) -> Result<SingularityInfo<T>> {
    model.frame(frame)?;
    check_state(model, ws, q)?;
    check_svd(model, svd)?;
    frame_jacobian_unchecked(model, &mut ws.kin, &mut ws.jac, q, frame, reference);
    svd.compute(&ws.jac.jacobian, task, tol)?;
    Ok(svd.info())
}

/// An SVD scratch made for another model would index out of bounds: refuse it.
pub(crate) fn check_svd<T: Real, S: Storage>(
    model: &Model<T, S>,
    svd: &JacobianSvd<T, S>,
) -> Result<()> {
    if svd.n != model.dof() {
        return Err(crate::Error::DimensionMismatch {
            argument: "solver scratch (made for another model)",
            expected: model.dof(),
            got: svd.n,
        });
    }
    Ok(())
}
