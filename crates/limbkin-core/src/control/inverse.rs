//! Inverting the Jacobian: the joint velocities `q̇` that give a task velocity `ẋ`
//! (lecture: "inverting the Jacobian", `q̇ = J⁻¹ ẋ`), and what to do where `J⁻¹` does not
//! exist.
//!
//! With the SVD `J = Σ σ_i u_i v_iᵀ`, every method is a filter on the singular values,
//! `q̇ = Σ φ(σ_i) (u_iᵀ ẋ) v_i`:
//! - [`InverseMethod::Exact`]: `J⁻¹` (square, full rank; LU with partial pivoting);
//! - [`InverseMethod::Pinv`]: Moore–Penrose, `φ = 1/σ` for `σ > rcond · σ_max`, else 0;
//! - [`InverseMethod::Dls`]: damped least squares `q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ`,
//!   `φ = σ / (σ² + λ²)` (Nakamura & Hanafusa 1986; Wampler 1986);
//! - [`InverseMethod::Adaptive`]: DLS with `λ² = (1 − (σ_min/ε)²) λ_max²` when
//!   `σ_min < ε`, else 0 — exact away from singularities, damped near them
//!   (Maciejewski & Klein 1988; Chiaverini 1997). Then `|q̇| ≤ B |ẋ|` with
//!   `B = 1/ε` if `λ_max ≥ ε/√2`, else `B = 1 / (2 λ_max √(1 − λ_max²/ε²))`
//!   ([`adaptive_gain_bound`]).
//!
//! Options: joint weights `w` (minimize `Σ w_i q̇_i²`: the method runs on `J W^{-1/2}` and
//! `q̇ = W^{-1/2} q̇'`), and a secondary joint velocity `z` projected into the null space,
//! `q̇ += (I − J⁺ J) z` (weighted: `W^{-1/2} (I − J'⁺ J') W^{1/2} z`), for example a
//! joint-limit-avoidance or manipulability gradient (Liégeois 1977).

use crate::algo::jacobian::frame_jacobian_unchecked;
use crate::analysis::singularity::{check_svd, top_rows, top_rows_mut, JacobianSvd};
use crate::analysis::task::Task;
use crate::error::{check_state, check_vector, Error, Result};
use crate::linalg::inverse::{adaptive_damping, dls_solve, inverse_solve, pinv_solve};
use crate::model::frame::FrameId;
use crate::model::{Model, Reference};
use crate::storage::{MatrixBuf, Storage};
use crate::workspace::Workspace;
use crate::Real;

/// How to invert `J`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InverseMethod<T: Real> {
    /// `J⁻¹` (square, full rank; [`Error::Singular`] otherwise).
    Exact,
    /// Moore–Penrose pseudo-inverse; singular values below `rcond · σ_max` count as zero
    /// (default `rcond`: `max(m, n) · ε`).
    Pinv {
        /// Relative cut-off.
        rcond: Option<T>,
    },
    /// Damped least squares with a fixed damping `λ > 0`.
    Dls {
        /// `λ`.
        damping: T,
    },
    /// Damping that is zero for `σ_min ≥ ε` and grows to `λ_max` at `σ_min = 0`.
    Adaptive {
        /// `ε > 0`, where damping starts.
        threshold: T,
        /// `λ_max > 0`.
        max_damping: T,
    },
}

/// Weights and a secondary objective for [`joint_velocities`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InverseOptions<'a, T> {
    /// Joint weights `w_i > 0` (minimize `Σ w_i q̇_i²`).
    pub weights: Option<&'a [T]>,
    /// A joint velocity projected into the null space of `J`.
    pub null_velocity: Option<&'a [T]>,
}

/// What an inversion did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseReport<T: Real> {
    /// The damping `λ` used (0 for exact and pseudo-inverse).
    pub damping: T,
    /// Singular values used as non-zero.
    pub rank: usize,
    /// Smallest task-space singular value of the (weighted) Jacobian.
    pub sigma_min: T,
    /// `√det(J Jᵀ)` of the (weighted) Jacobian.
    pub manipulability: T,
}

/// The bound `B` with `|q̇| ≤ B |ẋ|` for [`InverseMethod::Adaptive`]: the largest value of
/// `σ / (σ² + λ(σ)²)` over `σ ≥ 0`.
///
/// # Example
/// ```
/// use limbkin_core::control::inverse::adaptive_gain_bound;
/// assert_eq!(adaptive_gain_bound(0.1, 0.1), 10.0); // λ_max ≥ ε/√2: B = 1/ε
/// ```
pub fn adaptive_gain_bound<T: Real>(threshold: T, max_damping: T) -> T {
    let two = T::one() + T::one();
    if max_damping * max_damping * two >= threshold * threshold {
        T::one() / threshold
    } else {
        let r = max_damping / threshold;
        T::one() / (two * max_damping * (T::one() - r * r).sqrt())
    }
}

/// Checks a method's parameters (damping ≤ 0 where it must be positive is an error).
pub(crate) fn check_method<T: Real>(method: &InverseMethod<T>) -> Result<()> {
    let positive = |x: T| x.is_finite() && x > T::zero();
    let bad = |argument, requirement| {
        Err(Error::InvalidArgument {
            argument,
            requirement,
        })
    };
    match *method {
        InverseMethod::Exact => Ok(()),
        InverseMethod::Pinv { rcond } => match rcond {
            Some(r) if !(r.is_finite() && r >= T::zero()) => {
                bad("rcond", "must be finite and >= 0")
            }
            _ => Ok(()),
        },
        InverseMethod::Dls { damping } if !positive(damping) => {
            bad("damping", "must be finite and > 0 for method \"dls\"")
        }
        InverseMethod::Adaptive {
            threshold,
            max_damping,
        } => {
            if !positive(threshold) {
                bad(
                    "threshold",
                    "must be finite and > 0 for method \"adaptive\"",
                )
            } else if !positive(max_damping) {
                bad("damping", "must be finite and > 0 for method \"adaptive\"")
            } else {
                Ok(())
            }
        }
        _ => Ok(()),
    }
}

/// `q̇` for the task velocity `xdot` (length `m`, the task rows of `[v; ω]`) of `frame`
/// at `q`, the Jacobian in `reference`, into `qd`. Allocation-free; `svd` holds the
/// factorization afterwards.
///
/// # Example: the lecture's RP arm pointing along x with joint 2 at 0.5 m: `(ẋ, ẏ) = (1, 1)` needs `q̇ = (2, 1)`
/// ```
/// use limbkin_core::{ChainBuilder, JointKind, Reference, SE3, Workspace};
/// use limbkin_core::analysis::{singularity::JacobianSvd, task::Task};
/// use limbkin_core::control::inverse::{joint_velocities, InverseMethod, InverseOptions};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("theta", JointKind::Revolute, SE3::identity(), Vector3::z())
///     .joint("r", JointKind::Prismatic, SE3::identity(), Vector3::x())
///     .build().unwrap();
/// let (mut ws, mut svd) = (Workspace::new(&model), JacobianSvd::new(&model));
/// let xy = Task::from_rows(&[0, 1]).unwrap();
/// let mut qd = [0.0; 2];
/// joint_velocities(&model, &mut ws, &mut svd, &[0.0, 0.5], model.tip(), Reference::LocalWorldAligned,
///     &xy, &[1.0, 1.0], &InverseMethod::Exact, InverseOptions::default(), &mut qd).unwrap();
/// assert!((qd[0] - 2.0).abs() < 1e-12 && (qd[1] - 1.0).abs() < 1e-12);
/// ```
pub fn joint_velocities<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    svd: &mut JacobianSvd<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
    task: &Task,
    xdot: &[T],
    method: &InverseMethod<T>,
    options: InverseOptions<'_, T>,
    qd: &mut [T],
) -> Result<InverseReport<T>> {
    let n = model.dof();
    model.frame(frame)?;
    check_state(model, ws, q)?;
    check_svd(model, svd)?;
    check_vector("twist", xdot, task.dim())?;
    if qd.len() != n {
        return Err(Error::DimensionMismatch {
            argument: "qd",
            expected: n,
            got: qd.len(),
        });
    }
    check_method(method)?;
    if let Some(w) = options.weights {
        check_vector("weights", w, n)?;
        if w.iter().any(|x| *x <= T::zero()) {
            return Err(Error::InvalidArgument {
                argument: "weights",
                requirement: "must all be > 0",
            });
        }
    }
    if let Some(z) = options.null_velocity {
        check_vector("null_gradient", z, n)?;
    }
    frame_jacobian_unchecked(model, &mut ws.kin, &mut ws.jac, q, frame, reference);
    task.select(&ws.jac.jacobian, &mut svd.a);
    solve_task(svd, task.dim(), xdot, method, options, qd)
}

/// The inversion on the task Jacobian already in `svd.a` (first `m` rows).
pub(crate) fn solve_task<T: Real, S: Storage>(
    svd: &mut JacobianSvd<T, S>,
    m: usize,
    xdot: &[T],
    method: &InverseMethod<T>,
    options: InverseOptions<'_, T>,
    qd: &mut [T],
) -> Result<InverseReport<T>> {
    let n = qd.len();
    // weights: run on J W^{-1/2}
    if let Some(w) = options.weights {
        let mut a = top_rows_mut(&mut svd.a, m);
        for c in 0..n {
            let s = T::one() / w[c].sqrt();
            for r in 0..m {
                a[(r, c)] *= s;
            }
        }
    }
    let mut damping = T::zero();
    if let InverseMethod::Exact = method {
        if m != n {
            return Err(Error::Singular(
                "the exact inverse needs a square task Jacobian (as many task rows as joints)",
            ));
        }
        inverse_solve(top_rows(&svd.a, m), xdot, svd.lu.view_mut(), qd)?;
        svd.factor(m, None)?;
    } else {
        svd.factor(m, None)?;
        let info = svd.info();
        match *method {
            InverseMethod::Pinv { rcond } => {
                pinv_solve(svd.svd_ref()?, xdot, rcond, qd)?;
            }
            InverseMethod::Dls { damping: l } => {
                damping = l;
                dls_solve(svd.svd_ref()?, xdot, l, qd)?;
            }
            InverseMethod::Adaptive {
                threshold,
                max_damping,
            } => {
                damping = adaptive_damping(info.sigma_min, threshold, max_damping);
                if damping > T::zero() {
                    dls_solve(svd.svd_ref()?, xdot, damping, qd)?;
                } else {
                    pinv_solve(svd.svd_ref()?, xdot, None, qd)?;
                }
            }
            InverseMethod::Exact => unreachable!("handled above"),
        }
    }
    // the null-space term (I − J⁺J) z = Σ_{i ≥ rank} v_i v_iᵀ z, in the weighted coordinates
    if let Some(z) = options.null_velocity {
        let sqrt_w = |k: usize| options.weights.map_or(T::one(), |w| w[k].sqrt());
        let v = svd.v();
        for i in svd.rank()..n {
            let mut d = T::zero();
            for k in 0..n {
                d += v[(k, i)] * z[k] * sqrt_w(k);
            }
            for k in 0..n {
                qd[k] += d * v[(k, i)];
            }
        }
    }
    if let Some(w) = options.weights {
        for k in 0..n {
            qd[k] /= w[k].sqrt();
        }
    }
    let info = svd.info();
    Ok(InverseReport {
        damping,
        rank: svd.rank(),
        sigma_min: info.sigma_min,
        manipulability: info.manipulability,
    })
}
