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

/// The benchmarked models.
pub fn models() -> Vec<(&'static str, Model<f64>)> {
    vec![("ur5", ur5()), ("panda", panda())]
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
