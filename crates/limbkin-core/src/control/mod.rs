//! Control: what to command the joints.
//!
//! - [`joint_space`]: PD and computed-torque controllers for the simulator;
//!
//! Every controller implements [`Controller`], so [`simulate`](crate::algo::simulate::simulate)
//! runs any of them (or a closure) the same way. Controllers own their scratch (a
//! computed-torque controller owns a workspace), so running one allocates nothing.

pub mod ik;
pub mod inverse;
pub mod joint_space;
pub mod path;
pub mod resolved_rate;

use crate::error::Result;
use crate::model::Model;
use crate::storage::Storage;
use crate::Real;

/// A torque law `τ = controller(t, q, q̇)`.
pub trait Controller<T: Real, S: Storage> {
    /// Writes the joint torques for time `t` and state `(q, q̇)` into `tau`.
    fn control(
        &mut self,
        model: &Model<T, S>,
        t: T,
        q: &[T],
        qd: &[T],
        tau: &mut [T],
    ) -> Result<()>;
}

/// Any closure `(t, q, q̇, τ_out) -> Result<()>` is a controller.
impl<T: Real, S: Storage, F> Controller<T, S> for F
where
    F: FnMut(T, &[T], &[T], &mut [T]) -> Result<()>,
{
    fn control(
        &mut self,
        _model: &Model<T, S>,
        t: T,
        q: &[T],
        qd: &[T],
        tau: &mut [T],
    ) -> Result<()> {
        self(t, q, qd, tau)
    }
}

pub use joint_space::{ComputedTorque, PdController};
