//! Test models and a small deterministic random generator.

use core::f64::consts::{FRAC_PI_2, PI};
use limbkin_core::parse::urdf::UrdfOptions;
use limbkin_core::{DhConvention, DhJoint, Inertia, JointLimits, Model};
use nalgebra::{Matrix3, Vector3};

pub const UR5_URDF: &str = include_str!("../../../tests/models/ur5.urdf");
pub const PANDA_URDF: &str = include_str!("../../../tests/models/panda.urdf");

/// SplitMix64: reproducible random numbers without a dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A configuration within the limits (unbounded joints in [-π, π]).
    pub fn configuration(&mut self, model: &Model<f64>) -> Vec<f64> {
        model
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = if j.limits.is_bounded() {
                    (j.limits.lower, j.limits.upper)
                } else {
                    (-PI, PI)
                };
                self.uniform(lo, hi)
            })
            .collect()
    }
    pub fn vector(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-scale, scale)).collect()
    }
}

pub fn ur5() -> Model<f64> {
    let opts = UrdfOptions {
        tip: Some("ee_link".into()),
        ..Default::default()
    };
    Model::from_urdf_str(UR5_URDF, &opts).unwrap()
}

pub fn panda() -> Model<f64> {
    let opts = UrdfOptions {
        base: Some("panda_link0".into()),
        tip: Some("panda_hand".into()),
        ..Default::default()
    };
    Model::from_urdf_str(PANDA_URDF, &opts).unwrap()
}

fn rod(mass: f64, com: [f64; 3], diag: [f64; 3]) -> Inertia<f64> {
    Inertia::new(
        mass,
        Vector3::from(com),
        Matrix3::from_diagonal(&Vector3::from(diag)),
    )
}

/// Rows with plausible, asymmetric link inertias (for dynamics on kinematic-only tables).
fn with_made_up_inertias<const N: usize>(rows: [DhJoint<f64>; N]) -> [DhJoint<f64>; N] {
    let mut i = 0;
    rows.map(|r| {
        i += 1;
        let k = i as f64;
        let rpy = limbkin_core::spatial::rotation::rpy_to_matrix(0.3 * k, -0.2 * k, 0.1 * k);
        let principal =
            Matrix3::from_diagonal(&Vector3::new(0.02 + 0.01 * k, 0.03, 0.025 + 0.005 * k));
        r.with_inertia(Inertia::new(
            2.0 / k,
            Vector3::new(0.01 * k, -0.02, 0.05),
            rpy * principal * rpy.transpose(),
        ))
    })
}

/// PUMA 560, standard DH (Corke, Robotics Toolbox `mdl_puma560`), with its link inertias.
pub fn puma560() -> Model<f64> {
    let lim = |lo: f64, hi: f64| JointLimits::position(lo.to_radians(), hi.to_radians());
    let rows = [
        DhJoint::revolute(0.0, FRAC_PI_2, 0.0, 0.0)
            .with_limits(lim(-160.0, 160.0))
            .with_inertia(rod(0.0, [0.0; 3], [0.0, 0.35, 0.0])),
        DhJoint::revolute(0.4318, 0.0, 0.0, 0.0)
            .with_limits(lim(-45.0, 225.0))
            .with_inertia(rod(17.4, [-0.3638, 0.006, 0.2275], [0.13, 0.524, 0.539])),
        DhJoint::revolute(0.0203, -FRAC_PI_2, 0.15005, 0.0)
            .with_limits(lim(-225.0, 45.0))
            .with_inertia(rod(4.8, [-0.0203, -0.0141, 0.070], [0.066, 0.086, 0.0125])),
        DhJoint::revolute(0.0, FRAC_PI_2, 0.4318, 0.0)
            .with_limits(lim(-110.0, 170.0))
            .with_inertia(rod(0.82, [0.0, 0.019, 0.0], [0.0018, 0.0013, 0.0018])),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0)
            .with_limits(lim(-100.0, 100.0))
            .with_inertia(rod(0.34, [0.0; 3], [0.0003, 0.0004, 0.0003])),
        DhJoint::revolute(0.0, 0.0, 0.0, 0.0)
            .with_limits(lim(-266.0, 266.0))
            .with_inertia(rod(0.09, [0.0, 0.0, 0.032], [0.00015, 0.00015, 0.00004])),
    ];
    Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap()
}

/// The Stanford arm (RRPRRR), standard DH (Spong et al. 2006, Table 3.4), `d3` the prismatic joint.
pub fn stanford() -> Model<f64> {
    let rows = [
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.412, 0.0),
        DhJoint::revolute(0.0, FRAC_PI_2, 0.154, 0.0),
        DhJoint::prismatic(0.0, 0.0, 0.0, 0.0).with_limits(JointLimits::position(0.2, 1.0)),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhJoint::revolute(0.0, FRAC_PI_2, 0.0, 0.0),
        DhJoint::revolute(0.0, 0.0, 0.263, 0.0),
    ];
    let rows = with_made_up_inertias(rows);
    let tool = limbkin_core::SE3::new(
        limbkin_core::spatial::rotation::rpy_to_matrix(0.1, 0.2, 0.3),
        Vector3::new(0.01, 0.02, 0.05),
    );
    Model::from_dh(&rows, DhConvention::Standard, None, Some(tool)).unwrap()
}

/// A modified-DH model with prismatic joints and a base transform (gantry + wrist).
pub fn gantry() -> Model<f64> {
    let rows = with_made_up_inertias([
        DhJoint::prismatic(0.0, 0.0, 0.3, 0.0).with_limits(JointLimits::position(0.0, 1.0)),
        DhJoint::revolute(0.1, -FRAC_PI_2, 0.0, 0.2),
        DhJoint::prismatic(0.2, FRAC_PI_2, 0.1, -0.4).with_limits(JointLimits::position(-0.5, 0.5)),
        DhJoint::revolute(0.05, FRAC_PI_2, 0.15, 0.0),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
    ]);
    let base = limbkin_core::SE3::new(
        limbkin_core::spatial::rotation::rpy_to_matrix(0.3, -0.2, 1.0),
        Vector3::new(0.5, -0.2, 0.1),
    );
    Model::from_dh(&rows, DhConvention::Modified, Some(base), None).unwrap()
}

/// All models the finite-difference tests run on.
pub fn test_models() -> Vec<(&'static str, Model<f64>)> {
    vec![
        ("ur5", ur5()),
        ("panda", panda()),
        ("puma560", puma560()),
        ("stanford", stanford()),
        ("gantry", gantry()),
    ]
}

/// The lecture's planar 2R arm (standard DH, links `l1`, `l2` along x, joints about z).
pub fn planar_2r(l1: f64, l2: f64) -> Model<f64> {
    let rows = [
        DhJoint::revolute(l1, 0.0, 0.0, 0.0),
        DhJoint::revolute(l2, 0.0, 0.0, 0.0),
    ];
    Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap()
}
