//! Model sources: Denavit–Hartenberg tables (no_std) and URDF (feature `urdf`).

pub mod dh;
#[cfg(feature = "urdf")]
pub mod urdf;
