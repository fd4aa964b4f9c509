//! The algorithms: free functions of `(&Model, &mut Workspace, inputs)`.

pub mod jacobian;
pub mod kinematics;
