//! # limbkin-core
//!
//! Kinematics and dynamics of serial limbs (robot arms, human limbs), following
//! Pinocchio's split of an immutable [`Model`] and a preallocated [`Workspace`]:
//! algorithms are free functions such as
//! [`forward_kinematics`](algo::kinematics::forward_kinematics)`(&model, &mut ws, q)`.
//!
//! ## Conventions (stated once, tested in `tests/conventions.rs`)
//! - 6-vectors (twists, wrenches, Jacobian rows) are ordered `[linear; angular]`.
//! - `aMb` is the pose of frame `b` in frame `a` (`o_m_i`: joint `i` in the base frame `o`).
//! - Joint `0` is the universe (the base link); movable joints are numbered `1..=dof`.
//! - Jacobian references [`Reference::Local`], [`Reference::World`],
//!   [`Reference::LocalWorldAligned`] mean exactly what Pinocchio's `LOCAL`, `WORLD` and
//!   `LOCAL_WORLD_ALIGNED` mean, with "world" being the chain's base frame.
//! - Continuous joints are revolute joints without position limits; they take one angle.
//!
//! ## Allocation
//! Building a [`Model`] and a [`Workspace`] allocates (through `alloc`); once both
//! exist, no algorithm allocates. `tests/no_alloc.rs` checks it with a counting allocator.
//!
//! ## Example
//! ```
//! use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference};
//! use limbkin_core::algo::{kinematics::forward_kinematics, jacobian::frame_jacobian};
//! // planar 2R arm, l1 = l2 = 1
//! let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
//! let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
//! let mut ws = Workspace::new(&model);
//! forward_kinematics(&model, &mut ws, &[0.0, 0.0]).unwrap();
//! let tip = ws.tip_placement(&model);
//! assert!((tip.translation.x - 2.0).abs() < 1e-12);
//! let j = frame_jacobian(&model, &mut ws, &[0.0, 0.0], model.tip(), Reference::LocalWorldAligned).unwrap();
//! assert!((j[(1, 0)] - 2.0).abs() < 1e-12); // dy/dq1 = l1 + l2
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

extern crate alloc;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("limbkin-core needs either the `std` or the `libm` feature for its maths");

pub mod algo;
pub mod error;
pub mod model;
pub mod parse;
pub mod spatial;
pub mod workspace;

pub use error::{Error, Result};
pub use model::{
    builder::ChainBuilder,
    diagnostics::{Diagnostic, DiagnosticKind},
    frame::{Frame, FrameId},
    joint::{Joint, JointKind},
    limits::JointLimits,
    Model, Reference,
};
pub use parse::dh::{DhConvention, DhJoint};
pub use spatial::{force::Force, inertia::Inertia, motion::Motion, se3::SE3};
pub use workspace::Workspace;

/// The scalar types the algorithms run on: `f64` (default) or `f32`.
pub trait Real: nalgebra::RealField + Copy {}
impl<T: nalgebra::RealField + Copy> Real for T {}

/// Converts between scalar types through `f64` (`f64 → f32` rounds).
#[inline]
pub fn cast_scalar<T: Real, U: Real>(x: T) -> U {
    let wide: f64 = nalgebra::convert_unchecked(x);
    nalgebra::convert(wide)
}
