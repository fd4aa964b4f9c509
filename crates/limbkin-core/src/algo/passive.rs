//! Passive joint forces: viscous damping, Coulomb friction and joint springs.

use crate::error::{check_vector, Result};
use crate::model::Model;
use crate::storage::Storage;
use crate::Real;

/// `τ_passive,k = -b_k q̇_k - f_k sign(q̇_k) - k_k (q_k - q_rest,k)` into `out` (the torque
/// the joint's own damper, friction and spring apply; zero Coulomb force at rest).
///
/// # Example
/// ```
/// use limbkin_core::{ChainBuilder, JointKind, SE3, algo::passive::passive_torques};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("x", JointKind::Prismatic, SE3::identity(), Vector3::x())
///     .dynamics(0.5, 0.1).spring(10.0, 0.2)
///     .build().unwrap();
/// let mut tau = [0.0];
/// passive_torques(&model, &[0.3], &[2.0], &mut tau).unwrap();
/// assert!((tau[0] - (-0.5 * 2.0 - 0.1 - 10.0 * 0.1)).abs() < 1e-12);
/// ```
pub fn passive_torques<T: Real, S: Storage>(
    model: &Model<T, S>,
    q: &[T],
    qd: &[T],
    out: &mut [T],
) -> Result<()> {
    let n = model.dof();
    check_vector("q", q, n)?;
    check_vector("qd", qd, n)?;
    if out.len() != n {
        return Err(crate::Error::DimensionMismatch {
            argument: "out",
            expected: n,
            got: out.len(),
        });
    }
    for (k, j) in model.joints().iter().enumerate() {
        let sign = if qd[k] > T::zero() {
            T::one()
        } else if qd[k] < T::zero() {
            -T::one()
        } else {
            T::zero()
        };
        out[k] = -j.damping * qd[k] - j.friction * sign - j.stiffness * (q[k] - j.rest_position);
    }
    Ok(())
}

/// True when some joint has damping, friction or a spring.
pub fn has_passive<T: Real, S: Storage>(model: &Model<T, S>) -> bool {
    model
        .joints()
        .iter()
        .any(|j| j.damping != T::zero() || j.friction != T::zero() || j.stiffness != T::zero())
}
