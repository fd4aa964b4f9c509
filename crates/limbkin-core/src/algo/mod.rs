//! The algorithms: free functions of `(&Model, &mut Workspace, inputs)`.

pub mod aba;
pub mod cholesky;
pub mod coriolis;
pub mod crba;
pub(crate) mod dh_steps;
pub mod dynamics_batch;
pub mod energy;
pub mod external;
pub mod jacobian;
pub mod kinematics;
pub mod kinematics_batch;
pub mod passive;
pub mod rnea;
pub mod simulate;
