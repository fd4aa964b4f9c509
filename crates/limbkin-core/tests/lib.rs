//! The one integration-test crate of limbkin-core (nalgebra's layout): modules below.

mod common;

mod analysis;
mod builtin_models;

mod conventions;
mod dh_vs_urdf;
mod dynamics;
mod finite_differences;
mod firmware_arm;
mod ik;
mod kernels;
mod lecture_dynamics;
mod linalg;
mod model_building;
mod no_alloc;
mod random_models;
mod resolved_rate;
mod scalar_f32;
mod spatial_identities;
mod storage;
mod urdf_loading;
mod worked_examples;
