//! The allocation-free SVD and Jacobian inverses (`limbkin_core::linalg`) against
//! nalgebra's SVD and LU and the Moore–Penrose conditions (written with the module in a
//! scratch crate, moved here with it).

mod common;
mod f32;
mod inverse;
mod svd;
