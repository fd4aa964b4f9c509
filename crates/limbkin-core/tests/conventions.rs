//! The conventions stated in the crate docs, each pinned by a test.

use limbkin_core::algo::jacobian::frame_jacobian;
use limbkin_core::{ChainBuilder, JointKind, Motion, Reference, Workspace, SE3};
use nalgebra::Vector3;

/// One revolute joint about z, tip 1 m along x: the three references differ as documented.
#[test]
fn six_vectors_are_linear_then_angular_and_references_match_pinocchio() {
    let model = ChainBuilder::<f64>::new()
        .joint(
            "j",
            JointKind::Revolute,
            SE3::from_translation(Vector3::new(0.0, 0.0, 0.5)),
            Vector3::z(),
        )
        .frame("hand", SE3::from_translation(Vector3::x()))
        .build()
        .unwrap();
    let mut ws = Workspace::new(&model);
    let q = [core::f64::consts::FRAC_PI_2]; // the hand sits at (0, 1, 0.5), its x axis along base y
    let lwa = frame_jacobian(
        &model,
        &mut ws,
        &q,
        model.tip(),
        Reference::LocalWorldAligned,
    )
    .unwrap()
    .clone();
    // velocity of the hand origin in base axes: ω × r = z × (0, 1, 0) = (-1, 0, 0)
    assert_eq!(
        Motion::from_vector(&lwa.column(0).into_owned())
            .linear
            .map(|x| x.round()),
        Vector3::new(-1.0, 0.0, 0.0)
    );
    assert!((lwa[(5, 0)] - 1.0).abs() < 1e-15); // angular part in rows 3..6
    let local = frame_jacobian(&model, &mut ws, &q, model.tip(), Reference::Local)
        .unwrap()
        .clone();
    // the same velocity in hand axes: hand y axis is base -x
    assert!((local[(1, 0)] - 1.0).abs() < 1e-15 && local[(0, 0)].abs() < 1e-15);
    let world = frame_jacobian(&model, &mut ws, &q, model.tip(), Reference::World)
        .unwrap()
        .clone();
    // WORLD: velocity of the body point at the base origin (on the axis): zero
    assert!(world.fixed_view::<3, 1>(0, 0).amax() < 1e-15);
}

#[test]
fn continuous_joints_take_one_angle_and_joint_zero_is_the_base() {
    let xml = r#"<robot name="c"><link name="a"/><link name="b"/>
      <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"#;
    let model = limbkin_core::Model::from_urdf_str(xml, &Default::default()).unwrap();
    assert_eq!(model.dof(), 1);
    let ws = Workspace::new(&model);
    assert_eq!(ws.kin.o_m_i.len(), 2); // universe + one joint
    assert_eq!(model.frames()[0].name, "a");
    assert_eq!(model.frames()[0].parent, 0);
}
