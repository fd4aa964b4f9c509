//! The two storages run the same algorithm code: heap and fixed-capacity models give
//! bit-identical results on every algorithm, and capacity limits are typed errors.

use crate::common::{panda, puma560, ur5, Rng};
use limbkin_core::algo::aba::{aba, forward_dynamics, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::coriolis_matrix;
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::energy::{kinetic_energy, potential_energy};
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::algo::jacobian::{frame_jacobian, frame_jacobian_time_variation};
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::algo::rnea::{gravity_torques, rnea};
use limbkin_core::storage::{JacobianBuf, MatrixBuf, VectorBuf};
use limbkin_core::{
    ChainBuilder, Error, Fixed, Force, JointKind, Model, Reference, Storage, Workspace, SE3,
};
use nalgebra::Vector3;

/// Every output of every algorithm at one state, flattened.
fn outputs<S: Storage>(model: &Model<f64, S>, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let mut out = Vec::new();
    let f = [ExternalWrench::new(
        model.tip(),
        Force::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.1, 0.2, -0.3)),
        Reference::LocalWorldAligned,
    )];
    out.extend(
        frame_placement(model, &mut ws, q, model.tip())
            .unwrap()
            .to_homogeneous()
            .iter(),
    );
    for r in [
        Reference::Local,
        Reference::World,
        Reference::LocalWorldAligned,
    ] {
        out.extend(
            frame_jacobian(model, &mut ws, q, model.tip(), r)
                .unwrap()
                .view()
                .iter(),
        );
        out.extend(
            frame_jacobian_time_variation(model, &mut ws, q, qd, model.tip(), r)
                .unwrap()
                .view()
                .iter(),
        );
    }
    out.extend(rnea(model, &mut ws, q, qd, qd, &f).unwrap().as_slice());
    out.extend(gravity_torques(model, &mut ws, q).unwrap().as_slice());
    out.extend(crba(model, &mut ws, q).unwrap().view().iter());
    out.extend(minv(model, &mut ws, q).unwrap().view().iter());
    out.extend(minv_cholesky(model, &mut ws, q).unwrap().view().iter());
    out.extend(
        coriolis_matrix(model, &mut ws, q, qd)
            .unwrap()
            .view()
            .iter(),
    );
    out.extend(aba(model, &mut ws, q, qd, qd, &f).unwrap().as_slice());
    out.extend(
        forward_dynamics(model, &mut ws, q, qd, qd, &f)
            .unwrap()
            .as_slice(),
    );
    out.push(kinetic_energy(model, &mut ws, q, qd).unwrap());
    out.push(potential_energy(model, &mut ws, q).unwrap());
    out
}

#[test]
fn heap_and_fixed_storage_agree_bit_for_bit() {
    let mut rng = Rng::new(17);
    for model in [ur5(), panda(), puma560()] {
        let fixed = model.to_storage::<Fixed<8, 24>>().unwrap();
        assert_eq!(fixed, fixed.clone());
        for _ in 0..20 {
            let q = rng.configuration(&model);
            let qd = rng.vector(model.dof(), 2.0);
            let (a, b) = (outputs(&model, &q, &qd), outputs(&fixed, &q, &qd));
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.to_bits(), y.to_bits(), "{} on the heap, {} fixed", x, y);
            }
        }
    }
}

#[test]
fn capacity_limits_are_typed_errors() {
    let chain = |joints: usize| {
        let mut b = ChainBuilder::<f64, Fixed<3, 8>>::default();
        for k in 0..joints {
            b = b.joint(
                &format!("j{k}"),
                JointKind::Revolute,
                SE3::identity(),
                Vector3::z(),
            );
        }
        b.build()
    };
    assert!(chain(3).is_ok());
    match chain(4) {
        Err(Error::Capacity {
            what: "joints",
            capacity: 3,
            needed: 4,
        }) => {}
        other => panic!("expected a joint capacity error, got {other:?}"),
    }
    // frames: base + 7 user frames + tool > 8
    let mut b = ChainBuilder::<f64, Fixed<3, 8>>::default().joint(
        "j",
        JointKind::Revolute,
        SE3::identity(),
        Vector3::z(),
    );
    for k in 0..7 {
        b = b.frame(&format!("f{k}"), SE3::identity());
    }
    assert!(matches!(
        b.build(),
        Err(Error::Capacity { what: "frames", .. })
    ));
    // a model too large for a storage, moved into it
    assert!(matches!(
        panda().to_storage::<Fixed<6, 32>>(),
        Err(Error::Capacity {
            what: "joints",
            capacity: 6,
            needed: 7
        })
    ));
    let msg = panda().to_storage::<Fixed<7, 4>>().unwrap_err().to_string();
    assert!(msg.contains("frames"), "{msg}");
}

#[test]
fn errors_stay_small_and_typed() {
    // every error is plain data (no heap payload but URDF messages): keep it small so
    // that `Result` stays cheap to return from hot loops
    assert!(
        core::mem::size_of::<Error>() <= 128,
        "{}",
        core::mem::size_of::<Error>()
    );
    let e = ur5().frame_id("ee_lnk").unwrap_err();
    assert_eq!(
        e.to_string(),
        "no frame named \"ee_lnk\"; did you mean ee_link?"
    );
}

#[test]
fn a_workspace_for_another_model_is_refused_in_fixed_storage_too() {
    let small = puma560().to_storage::<Fixed<8, 24>>().unwrap();
    let big = panda().to_storage::<Fixed<8, 24>>().unwrap();
    let mut ws = Workspace::new(&small);
    assert!(matches!(
        gravity_torques(&big, &mut ws, &[0.0; 7]),
        Err(Error::DimensionMismatch { .. })
    ));
}
