//! Statics through the Jacobian (lecture: "τ = Jᵀ f"; virtual work, Craig 2005 §5.9):
//! - the joint torques that make `frame` exert the wrench `w = [f; n]` on the
//!   environment: `τ = Jᵀ w` (`+ g(q)` to hold the arm's own weight as well);
//! - the wrench a set of torques produces: `w = (Jᵀ)⁺ τ` (least squares, minimum norm);
//! - **force capacity**: the largest force magnitude `α` along a unit direction `d` with
//!   every `|τ_i| ≤ τ_max,i`, where `τ(α) = α J_vᵀ d (+ g)`: each joint bounds `α` to an
//!   interval, `α_max` is the end of their intersection (closed form over the box of
//!   torque limits).

use crate::algo::jacobian::frame_jacobian_unchecked;
use crate::algo::rnea::rnea_unchecked;
use crate::analysis::singularity::{check_svd, JacobianSvd};
use crate::analysis::task::Task;
use crate::error::{check_state, check_vector, Error, Result};
use crate::model::frame::FrameId;
use crate::model::{Model, Reference};
use crate::spatial::force::Force;
use crate::storage::Storage;
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::Vector3;

/// `τ = Jᵀ w (+ g(q))` into `tau`: the joint torques with which `frame` exerts `wrench`
/// (given in `reference`: LOCAL or LOCAL_WORLD_ALIGNED, moment about the frame origin;
/// WORLD, moment about the base origin) on the environment, holding gravity too when
/// `gravity`.
///
/// # Example: the lecture's planar 2R arm pressing 1 N along −y
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Force, Model, Reference, Workspace};
/// use limbkin_core::analysis::statics::wrench_torques;
/// use nalgebra::Vector3;
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let (q1, q2) = (0.3_f64, 0.9_f64);
/// let press = Force::new(Vector3::new(0.0, -1.0, 0.0), Vector3::zeros());
/// let mut tau = [0.0; 2];
/// wrench_torques(&model, &mut ws, &[q1, q2], model.tip(), Reference::LocalWorldAligned,
///     &press, false, &mut tau).unwrap();
/// // τ = Jᵀ f: τ1 = −(l1 c1 + l2 c12), τ2 = −l2 c12
/// assert!((tau[0] + q1.cos() + (q1 + q2).cos()).abs() < 1e-12);
/// assert!((tau[1] + (q1 + q2).cos()).abs() < 1e-12);
/// ```
pub fn wrench_torques<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
    wrench: &Force<T>,
    gravity: bool,
    tau: &mut [T],
) -> Result<()> {
    let n = model.dof();
    model.frame(frame)?;
    check_state(model, ws, q)?;
    check_out(tau, n)?;
    if !wrench
        .linear
        .iter()
        .chain(wrench.angular.iter())
        .all(|x| x.is_finite())
    {
        return Err(Error::NonFinite {
            argument: "wrench",
            index: 0,
        });
    }
    if gravity {
        rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, q, None, None, &[])?;
    }
    frame_jacobian_unchecked(model, &mut ws.kin, &mut ws.jac, q, frame, reference);
    let j = &ws.jac.jacobian;
    let w = [
        wrench.linear.x,
        wrench.linear.y,
        wrench.linear.z,
        wrench.angular.x,
        wrench.angular.y,
        wrench.angular.z,
    ];
    for (k, t) in tau.iter_mut().enumerate() {
        let mut s = if gravity { ws.rnea.tau[k] } else { T::zero() };
        for (r, wr) in w.iter().enumerate() {
            s += j[(r, k)] * *wr;
        }
        *t = s;
    }
    Ok(())
}

/// The wrench `w = (Jᵀ)⁺ τ` (in `reference`, over the `task` rows, into `wrench[..m]`) that
/// the joint torques `tau` make `frame` exert: the least-squares solution of `Jᵀ w = τ`
/// of minimum norm, `w = Σ_{σ_i > tol} (v_iᵀ τ / σ_i) u_i`.
pub fn wrench_from_torques<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    svd: &mut JacobianSvd<T, S>,
    q: &[T],
    frame: FrameId,
    reference: Reference,
    task: &Task,
    tau: &[T],
    wrench: &mut [T],
) -> Result<()> {
    let n = model.dof();
    model.frame(frame)?;
    check_state(model, ws, q)?;
    check_svd(model, svd)?;
    check_vector("tau", tau, n)?;
    let m = task.dim();
    check_out(wrench, m)?;
    frame_jacobian_unchecked(model, &mut ws.kin, &mut ws.jac, q, frame, reference);
    svd.compute(&ws.jac.jacobian, task, None)?;
    let (u, v, sigma) = (svd.u(), svd.v(), svd.singular_values());
    wrench.fill(T::zero());
    for i in 0..svd.rank() {
        let mut d = T::zero();
        for k in 0..n {
            d += v[(k, i)] * tau[k];
        }
        let c = d / sigma[i];
        for (r, w) in wrench.iter_mut().enumerate() {
            *w += c * u[(r, i)];
        }
    }
    Ok(())
}

/// The result of [`force_capacity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceCapacity<T: Real> {
    /// The largest force magnitude along the direction (N; ∞ when the structure takes it
    /// without any joint torque, 0 when the arm cannot even hold `g`).
    pub force: T,
    /// The joint (0-based) whose effort limit stops it, if any.
    pub limiting_joint: Option<usize>,
    /// False when gravity alone exceeds some effort limit (then `force` is 0).
    pub feasible: bool,
}

/// The largest force `α` that `frame`'s origin can exert along the unit `direction` (base
/// axes) with every `|τ_i| ≤ effort_i`, where `τ = α J_vᵀ d (+ g(q))`.
///
/// # Example: a 1 m arm with a 10 N·m motor pushes 10 N perpendicular to itself
/// ```
/// use limbkin_core::{ChainBuilder, JointKind, JointLimits, SE3, Workspace};
/// use limbkin_core::analysis::statics::force_capacity;
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("j", JointKind::Revolute, SE3::identity(), Vector3::z())
///     .limits(JointLimits { effort: 10.0, ..JointLimits::unbounded() })
///     .frame("hand", SE3::from_translation(Vector3::new(1.0, 0.0, 0.0)))
///     .build().unwrap();
/// let mut ws = Workspace::new(&model);
/// let hand = model.frame_id("hand").unwrap();
/// let c = force_capacity(&model, &mut ws, &[0.0], hand, &Vector3::y(), false).unwrap();
/// assert!((c.force - 10.0).abs() < 1e-12 && c.limiting_joint == Some(0));
/// // along the arm the structure takes any force
/// assert!(force_capacity(&model, &mut ws, &[0.0], hand, &Vector3::x(), false).unwrap().force.is_infinite());
/// ```
pub fn force_capacity<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    q: &[T],
    frame: FrameId,
    direction: &Vector3<T>,
    gravity: bool,
) -> Result<ForceCapacity<T>> {
    model.frame(frame)?;
    check_state(model, ws, q)?;
    let norm = direction.norm();
    if !(norm.is_finite() && norm > T::zero()) {
        return Err(Error::InvalidArgument {
            argument: "direction",
            requirement: "must be a finite, non-zero vector",
        });
    }
    let d = direction / norm;
    if gravity {
        rnea_unchecked(model, &mut ws.kin, &mut ws.rnea, q, None, None, &[])?;
    }
    frame_jacobian_unchecked(
        model,
        &mut ws.kin,
        &mut ws.jac,
        q,
        frame,
        Reference::LocalWorldAligned,
    );
    let j = &ws.jac.jacobian;
    let inf = T::one() / T::zero();
    // feasible α: [lo, hi] ∩ [0, ∞)
    let (mut lo, mut hi, mut limiting) = (T::zero(), inf, None);
    // a direction the joints do not feel: below this |a_i| relative to |J_v| counts as 0
    let mut scale = T::zero();
    for k in 0..model.dof() {
        for r in 0..3 {
            scale = scale.max(j[(r, k)].abs());
        }
    }
    let negligible = scale * T::default_epsilon() * nalgebra::convert(16.0);
    for (k, joint) in model.joints().iter().enumerate() {
        let a = j[(0, k)] * d.x + j[(1, k)] * d.y + j[(2, k)] * d.z;
        let g = if gravity { ws.rnea.tau[k] } else { T::zero() };
        let e = joint.limits.effort;
        if !e.is_finite() {
            continue;
        }
        if a.abs() <= negligible {
            if g.abs() > e {
                return Ok(ForceCapacity {
                    force: T::zero(),
                    limiting_joint: Some(k),
                    feasible: false,
                });
            }
            continue;
        }
        // −e ≤ α a + g ≤ e
        let (b1, b2) = ((-e - g) / a, (e - g) / a);
        let (l, h) = if b1 < b2 { (b1, b2) } else { (b2, b1) };
        if l > lo {
            lo = l;
        }
        if h < hi {
            hi = h;
            limiting = Some(k);
        }
    }
    if hi < lo {
        return Ok(ForceCapacity {
            force: T::zero(),
            limiting_joint: limiting,
            feasible: false,
        });
    }
    Ok(ForceCapacity {
        force: hi,
        limiting_joint: limiting,
        feasible: true,
    })
}

fn check_out<T>(out: &[T], n: usize) -> Result<()> {
    if out.len() != n {
        return Err(Error::DimensionMismatch {
            argument: "out",
            expected: n,
            got: out.len(),
        });
    }
    Ok(())
}
