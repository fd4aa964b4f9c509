//! Shared set-up for limbkin's criterion benchmarks: the models and random states.

use limbkin_core::parse::urdf::UrdfOptions;
use limbkin_core::Model;

/// UR5 (tip `ee_link`) from the project's URDF.
pub fn ur5() -> Model<f64> {
    let opts = UrdfOptions {
        tip: Some("ee_link".into()),
        ..Default::default()
    };
    Model::from_urdf_str(include_str!("../../tests/models/ur5.urdf"), &opts).expect("ur5.urdf")
}

/// Panda arm (tip `panda_hand`) from the project's URDF.
pub fn panda() -> Model<f64> {
    let opts = UrdfOptions {
        base: Some("panda_link0".into()),
        tip: Some("panda_hand".into()),
        ..Default::default()
    };
    Model::from_urdf_str(include_str!("../../tests/models/panda.urdf"), &opts).expect("panda.urdf")
}

/// A 7-joint arm from a standard DH table: the KUKA LBR iiwa 14's kinematics
/// (d = 0.36, 0, 0.42, 0, 0.4, 0, 0.126 m; α = ∓π/2), link masses close to the published
/// ones (4, 4, 3, 2.7, 1.7, 1.8, 0.3 kg) with uniform-cylinder-like inertias — for timing
/// a 7-joint DH model, not for its physics.
pub fn dh7() -> Model<f64> {
    use core::f64::consts::FRAC_PI_2 as H;
    use limbkin_core::{DhConvention, DhJoint, Inertia};
    use nalgebra::{Matrix3, Vector3};
    let d = [0.36, 0.0, 0.42, 0.0, 0.4, 0.0, 0.126];
    let alpha = [-H, H, H, -H, -H, H, 0.0];
    let mass = [4.0, 4.0, 3.0, 2.7, 1.7, 1.8, 0.3];
    let rows: Vec<DhJoint<f64>> = (0..7)
        .map(|k| {
            let m = mass[k];
            let inertia = Inertia::new(
                m,
                Vector3::new(0.0, 0.02 * (k as f64 - 3.0), 0.05),
                Matrix3::from_diagonal(&Vector3::new(0.02 * m, 0.018 * m, 0.008 * m)),
            );
            DhJoint::revolute(0.0, alpha[k], d[k], 0.0).with_inertia(inertia)
        })
        .collect();
    Model::from_dh(&rows, DhConvention::Standard, None, None).expect("a valid DH table")
}

/// The benchmarked models.
pub fn models() -> Vec<(&'static str, Model<f64>)> {
    vec![("ur5", ur5()), ("panda", panda()), ("dh7", dh7())]
}

/// [`state`] in another scalar type.
pub fn state_in<T: limbkin_core::Real>(n: usize, seed: u64) -> Vec<T> {
    state(n, seed).into_iter().map(nalgebra::convert).collect()
}

/// A deterministic pseudo-random state in [-1, 1] per joint (SplitMix64).
pub fn state(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

/// `count` reachable IK targets (FK of random configurations within the limits) with
/// random starts within the limits.
pub fn ik_targets(
    model: &Model<f64>,
    count: usize,
    seed: u64,
) -> Vec<(limbkin_core::SE3<f64>, Vec<f64>)> {
    let mut rng = limbkin_core::rng::SplitMix64::new(seed);
    let mut ws = limbkin_core::Workspace::new(model);
    (0..count)
        .map(|_| {
            let goal: Vec<f64> = model
                .joints()
                .iter()
                .map(|j| rng.joint_position(j))
                .collect();
            let start: Vec<f64> = model
                .joints()
                .iter()
                .map(|j| rng.joint_position(j))
                .collect();
            let pose =
                limbkin_core::algo::kinematics::frame_placement(model, &mut ws, &goal, model.tip())
                    .expect("in range");
            (pose, start)
        })
        .collect()
}
