//! Analysis: what the Jacobian says about an arm at a configuration — singular values,
//! manipulability, lost directions, ellipsoids and force capacity.

pub mod scan;
pub mod singularity;
pub mod statics;
pub mod task;
