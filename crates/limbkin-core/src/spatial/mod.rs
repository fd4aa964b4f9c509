//! Spatial algebra: rigid transforms, twists, wrenches, spatial inertias and rotations.
//!
//! Every 6-vector is ordered `[linear; angular]` (Pinocchio's order, not Featherstone's).

pub mod force;
pub mod inertia;
pub(crate) mod lanes;
pub mod mat3;
pub mod motion;
pub mod rotation;
pub mod se3;
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
pub(crate) mod simd;
pub mod sincos;
pub(crate) mod sym6;
