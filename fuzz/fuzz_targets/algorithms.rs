//! `algorithms`: fixed, valid models (a PUMA-560-like 6R from DH with link inertias, a
//! Stanford-like RRPRRR with a tool transform, and Panda and UR5 loaded once from
//! `tests/models/*.urdf`) × fuzzed states q, q̇, q̈, τ, wrenches and options (NaN, ±inf,
//! 1e300, subnormals, wrong lengths, invalid frame ids). Every algorithm runs once
//! ([`limbkin_fuzz::exercise`]) and must return `Ok` or a typed `Err`, never panic or hang;
//! on a moderate state its `Ok` outputs must be finite. A workspace made for another model
//! must be refused with an error.
#![no_main]

use arbitrary::Arbitrary;
use core::f64::consts::FRAC_PI_2;
use libfuzzer_sys::fuzz_target;
use limbkin_core::algo::{aba::aba, crba::crba, rnea::rnea};
use limbkin_core::{
    parse::urdf::UrdfOptions, DhConvention, DhJoint, Inertia, Model, Workspace, SE3,
};
use limbkin_fuzz::{exercise, State};
use nalgebra::{Matrix3, Vector3};
use std::sync::LazyLock;

/// A rod-like body: mass, centre of mass, principal moments.
fn body(m: f64, c: [f64; 3], i: [f64; 3]) -> Inertia<f64> {
    Inertia::new(
        m,
        Vector3::from(c),
        Matrix3::from_diagonal(&Vector3::from(i)),
    )
}

static MODELS: LazyLock<Vec<Model<f64>>> = LazyLock::new(|| {
    let r = DhJoint::revolute;
    let puma = [
        r(0.0, FRAC_PI_2, 0.0, 0.0).with_inertia(body(1.0, [0.0; 3], [0.0, 0.35, 0.0])),
        r(0.4318, 0.0, 0.0, 0.0).with_inertia(body(17.4, [-0.36, 0.006, 0.23], [0.13, 0.52, 0.54])),
        r(0.0203, -FRAC_PI_2, 0.15, 0.0).with_inertia(body(
            4.8,
            [-0.02, -0.014, 0.07],
            [0.066, 0.086, 0.0125],
        )),
        r(0.0, FRAC_PI_2, 0.4318, 0.0).with_inertia(body(
            0.82,
            [0.0, 0.019, 0.0],
            [0.0018, 0.0013, 0.0018],
        )),
        r(0.0, -FRAC_PI_2, 0.0, 0.0).with_inertia(body(0.34, [0.0; 3], [0.0003, 0.0004, 0.0003])),
        r(0.0, 0.0, 0.0, 0.0).with_inertia(body(
            0.09,
            [0.0, 0.0, 0.032],
            [0.00015, 0.00015, 0.00004],
        )),
    ];
    let stanford = [
        r(0.0, -FRAC_PI_2, 0.412, 0.0).with_inertia(body(
            9.3,
            [0.0, 0.0, -0.1],
            [0.28, 0.25, 0.07],
        )),
        r(0.0, FRAC_PI_2, 0.154, 0.0).with_inertia(body(5.0, [0.0, -0.1, 0.0], [0.1, 0.05, 0.1])),
        DhJoint::prismatic(0.0, 0.0, 0.0, 0.0).with_inertia(body(
            4.3,
            [0.0, 0.0, -0.3],
            [2.5, 2.5, 0.02],
        )),
        r(0.0, -FRAC_PI_2, 0.0, 0.0).with_inertia(body(1.1, [0.0; 3], [0.002, 0.002, 0.001])),
        r(0.0, FRAC_PI_2, 0.0, 0.0).with_inertia(body(0.6, [0.0; 3], [0.001, 0.001, 0.0005])),
        r(0.0, 0.0, 0.263, 0.0).with_inertia(body(0.5, [0.0, 0.0, 0.05], [0.0005, 0.0005, 0.0003])),
    ];
    let tool = SE3::from_translation(Vector3::new(0.01, 0.02, 0.05));
    let urdf = |xml: &str, tip: &str| {
        let options = UrdfOptions {
            tip: Some(tip.into()),
            ..UrdfOptions::default()
        };
        Model::from_urdf_str(xml, &options).expect("loads")
    };
    vec![
        Model::from_dh(&puma, DhConvention::Standard, None, None).expect("PUMA"),
        Model::from_dh(&stanford, DhConvention::Standard, None, Some(tool)).expect("Stanford"),
        urdf(include_str!("../../tests/models/panda.urdf"), "panda_hand"),
        urdf(include_str!("../../tests/models/ur5.urdf"), "ee_link"),
    ]
});

#[derive(Arbitrary, Debug)]
struct Input {
    model: u8,
    /// Also call a few algorithms with a workspace made for the next model (when its buffer
    /// sizes differ: same-shaped workspaces are interchangeable).
    foreign_workspace: bool,
    state: State,
}

fuzz_target!(|input: Input| {
    let models = &*MODELS;
    let k = usize::from(input.model) % models.len();
    let model = &models[k];
    exercise(model, &input.state, true);
    let other = &models[(k + 1) % models.len()];
    let same_shape = other.dof() == model.dof() && other.frames().len() == model.frames().len();
    if input.foreign_workspace && !same_shape {
        let mut ws = Workspace::new(other);
        let zeros = vec![0.0; model.dof()];
        assert!(rnea(model, &mut ws, &zeros, &zeros, &zeros, &[]).is_err());
        assert!(aba(model, &mut ws, &zeros, &zeros, &zeros, &[]).is_err());
        assert!(crba(model, &mut ws, &zeros).is_err());
    }
});
