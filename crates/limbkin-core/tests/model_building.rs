//! Model validation, URDF structure handling, diagnostics and inertia folding.

use crate::common::{panda, PANDA_URDF};
use limbkin_core::parse::urdf::UrdfOptions;
use limbkin_core::{
    ChainBuilder, DiagnosticKind, Error, Inertia, JointKind, JointLimits, Model, SE3,
};
use nalgebra::{Matrix3, Vector3};

fn urdf(body: &str) -> String {
    format!("<robot name=\"t\">{body}</robot>")
}

const TWO_LINKS: &str = r#"<link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;

fn from(xml: &str) -> limbkin_core::Result<Model<f64>> {
    Model::from_urdf_str(xml, &UrdfOptions::default())
}

#[test]
fn malformed_and_inconsistent_urdfs_give_typed_errors() {
    let cases = [
        ("<robot", "malformed XML"),
        ("<robot name=\"t\">\n<link name=\"a\">\n</robot>", "at 3:1"),
        ("<sdf/>", "expected <robot>"),
        (
            &urdf(r#"<link name="a"/><link name="a"/>"#) as &str,
            "duplicate link name",
        ),
        (
            &urdf(
                r#"<link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="zz"/><limit upper="1" velocity="1"/></joint>"#,
            ),
            "does not exist",
        ),
        (
            &urdf(r#"<link name="a"/><link name="b"/><link name="c"/>"#),
            "several root links",
        ),
        (&urdf(&TWO_LINKS.replace("0 0 1", "0 0 0")), "axis is zero"),
        (
            &urdf(&TWO_LINKS.replace("revolute", "floating")),
            "not supported",
        ),
        (
            &urdf(&TWO_LINKS.replace("lower=\"-1\"", "lower=\"2\"")),
            "lower limit is above",
        ),
        (
            &urdf(
                r#"<link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>"#,
            ),
            "no movable joint",
        ),
    ];
    for (xml, needle) in cases {
        let err = from(xml).unwrap_err();
        assert!(
            matches!(err, Error::Urdf { .. } | Error::InvalidModel(_)),
            "{err:?}"
        );
        assert!(err.to_string().contains(needle), "{needle:?} not in {err}");
    }
    // structure errors name the element and its line
    let xml = "<robot name=\"t\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"continuous\">\n<parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/></joint></robot>";
    let err = from(xml).unwrap_err().to_string();
    assert!(err.contains("joint \"j\" (line 4)"), "{err}");
    // geometry is not read: a texture without filename (seen in iCub's URDF) is fine
    let textured = urdf(&TWO_LINKS.replace("<link name=\"b\"/>", "<link name=\"b\"><visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"m\"><texture/></material></visual></link>"));
    assert_eq!(from(&textured).unwrap().dof(), 1);
    let nan = urdf(&TWO_LINKS.replace("<axis", "<origin xyz=\"NaN 0 0\"/><axis"));
    assert!(from(&nan).is_err());
}

#[test]
fn chain_selection_by_base_and_tip() {
    // the Panda has three leaves (hand fingers): the error lists them
    let err = Model::from_urdf_str(PANDA_URDF, &UrdfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("panda_leftfinger") && err.contains("panda_rightfinger"),
        "{err}"
    );
    let m = panda();
    assert_eq!(m.dof(), 7);
    assert_eq!(m.joints()[0].name, "panda_joint1");
    assert_eq!(m.base_name(), "panda_link0");
    // every link is a frame, fingers included
    for l in [
        "panda_link0",
        "panda_link8",
        "panda_hand",
        "panda_leftfinger",
    ] {
        assert!(m.frame_id(l).is_ok(), "{l}");
    }
    // a tip that is not below the base
    let opts = UrdfOptions {
        base: Some("panda_link5".into()),
        tip: Some("panda_link2".into()),
        ..Default::default()
    };
    assert!(Model::from_urdf_str(PANDA_URDF, &opts)
        .unwrap_err()
        .to_string()
        .contains("not below"));
    // a sub-chain: base in the middle of the arm
    let opts = UrdfOptions {
        base: Some("panda_link3".into()),
        tip: Some("panda_leftfinger".into()),
        ..Default::default()
    };
    let sub = Model::from_urdf_str(PANDA_URDF, &opts).unwrap();
    assert_eq!(sub.dof(), 5); // joints 4..7 and the left finger
    assert_eq!(sub.joints()[4].kind, JointKind::Prismatic);
}

#[test]
fn off_chain_links_fold_their_inertia_into_the_carrying_joint() {
    let m = panda();
    let masses = [
        4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522,
    ];
    for (j, m_link) in m.joints()[..6].iter().zip(masses) {
        assert!((j.inertia.mass - m_link).abs() < 1e-12);
    }
    // joint 7 carries link7, the hand and both fingers (frozen at 0)
    let j7 = &m.joints()[6].inertia;
    assert!((j7.mass - (0.735522 + 0.73 + 0.015 * 2.0)).abs() < 1e-12);
    // its centre of mass is the mass-weighted mean of the parts, placed through the frames
    let part = |name: &str, mass: f64, com: [f64; 3]| {
        let f = &m.frames()[m.frame_id(name).unwrap().0];
        assert_eq!(f.parent, 7);
        f.placement.transform_point(&Vector3::from(com)) * mass
    };
    let weighted = part("panda_link7", 0.735522, [0.010517, -0.004252, 0.061597])
        + part("panda_hand", 0.73, [0.0, 0.0015244, 0.0275912])
        + part("panda_leftfinger", 0.015, [0.0, 0.0145, 0.022])
        + part("panda_rightfinger", 0.015, [0.0, -0.0145, 0.022]);
    assert!((j7.com - weighted / j7.mass).amax() < 1e-12);
}

#[test]
fn doubtful_inertias_warn_and_strict_mode_rejects_them() {
    let bad = |ixx: f64, iyy: f64, izz: f64| {
        urdf(&format!(
            r#"<link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link>
            <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/></joint>"#
        ))
    };
    for (xml, kind) in [
        (
            bad(-1.0, 1.0, 1.0),
            DiagnosticKind::InertiaNotPositiveSemidefinite,
        ),
        (
            bad(0.1, 0.1, 1.0),
            DiagnosticKind::InertiaTriangleInequality,
        ),
        (bad(0.0, 0.0, 0.0), DiagnosticKind::ZeroInertiaWithMass),
    ] {
        let m = from(&xml).unwrap();
        assert_eq!(m.diagnostics().len(), 1);
        assert_eq!(m.diagnostics()[0].kind, kind);
        assert_eq!(m.diagnostics()[0].link, "b");
        let strict = UrdfOptions {
            strict: true,
            ..Default::default()
        };
        let err = Model::from_urdf_str(&xml, &strict).unwrap_err();
        assert!(err.to_string().contains("\"b\""), "{err}");
    }
    assert!(from(&bad(1.0, 1.0, 1.0)).unwrap().diagnostics().is_empty());
    let negative = bad(1.0, 1.0, 1.0).replace("mass value=\"1\"", "mass value=\"-1\"");
    assert!(from(&negative)
        .unwrap_err()
        .to_string()
        .contains("negative mass"));
}

#[test]
fn builder_rejects_meaningless_models() {
    let j = |b: ChainBuilder<f64>| b.joint("a", JointKind::Revolute, SE3::identity(), Vector3::z());
    assert!(ChainBuilder::<f64>::new().build().is_err());
    assert!(j(ChainBuilder::new())
        .joint("a", JointKind::Revolute, SE3::identity(), Vector3::x())
        .build()
        .is_err());
    assert!(ChainBuilder::<f64>::new()
        .joint("z", JointKind::Revolute, SE3::identity(), Vector3::zeros())
        .build()
        .is_err());
    assert!(j(ChainBuilder::new())
        .limits(JointLimits::position(1.0, -1.0))
        .build()
        .is_err());
    let skewed = SE3::new(
        Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        Vector3::zeros(),
    );
    assert!(ChainBuilder::<f64>::new()
        .joint("a", JointKind::Revolute, skewed, Vector3::z())
        .build()
        .is_err());
    let nan_body = Inertia::new(f64::NAN, Vector3::zeros(), Matrix3::identity());
    assert!(j(ChainBuilder::new()).body("b", nan_body).build().is_err());
    assert!(j(ChainBuilder::new())
        .frame("a_frame", SE3::identity())
        .frame("a_frame", SE3::identity())
        .build()
        .is_err());
    let mut m = j(ChainBuilder::new()).build().unwrap();
    assert!(m.set_gravity(Vector3::new(0.0, f64::NAN, 0.0)).is_err());
    assert!(m.set_tool(skewed).is_err());
}

/// A tool (turned and offset) moves the tip's pose by exactly that transform, in forward
/// kinematics and in the pose the row-major Jacobian returns (both from the DH chain, whose
/// frame placements `set_tool` must update), on the heap and in fixed storage, and in `f32`.
#[test]
fn tool_transform_moves_the_tip() {
    use limbkin_core::algo::{jacobian::frame_jacobian_row_major, kinematics::frame_placement};
    use limbkin_core::spatial::rotation::rpy_to_matrix;
    use limbkin_core::{Fixed, Reference, Workspace};
    let mut m = panda();
    let q = [0.1, -0.3, 0.2, -1.5, 0.3, 1.2, -0.4];
    let mut ws = Workspace::new(&m);
    let before = frame_placement(&m, &mut ws, &q, m.tip()).unwrap();
    let tool = SE3::new(
        rpy_to_matrix(0.3, -0.2, 1.1),
        Vector3::new(0.02, -0.01, 0.1),
    );
    m.set_tool(tool).unwrap();
    let expected = before.compose(&tool);
    let close = |p: &SE3<f64>, tol: f64| {
        (p.rotation - expected.rotation).amax() < tol
            && (p.translation - expected.translation).amax() < tol
    };
    let after = frame_placement(&m, &mut ws, &q, m.tip()).unwrap();
    assert!(close(&after, 1e-15), "{after:?} vs {expected:?}");
    let mut jac = [0.0; 42];
    let lwa = Reference::LocalWorldAligned;
    let pose = *frame_jacobian_row_major(&m, &mut ws, &q, m.tip(), lwa, &mut jac).unwrap();
    assert!(close(&pose, 1e-15), "{pose:?} vs {expected:?}");
    let fixed = m.to_storage::<Fixed<8, 16>>().unwrap();
    let mut ws_fixed = Workspace::new(&fixed);
    let in_fixed = frame_placement(&fixed, &mut ws_fixed, &q, fixed.tip()).unwrap();
    assert!(close(&in_fixed, 1e-15), "{in_fixed:?} vs {expected:?}");
    let single = m.cast::<f32>();
    let mut ws_f32 = Workspace::new(&single);
    let q32 = q.map(|x| x as f32);
    let in_f32 = frame_placement(&single, &mut ws_f32, &q32, single.tip()).unwrap();
    assert!(close(&in_f32.cast(), 2e-6), "{in_f32:?} vs {expected:?}");
}

#[test]
fn urdf_structure_errors_name_the_element_and_line() {
    let missing_child = "<robot name=\"t\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\">\n<parent link=\"a\"/>\n</joint>\n</robot>";
    let err = from(missing_child).unwrap_err().to_string();
    assert!(
        err.contains("joint \"j\" (line 3)") && err.contains("<child"),
        "{err}"
    );
    let short_xyz = urdf(&TWO_LINKS.replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 1\"/>"));
    let err = from(&short_xyz).unwrap_err().to_string();
    assert!(
        err.contains("needs 3 number(s)") && err.contains("joint \"j\""),
        "{err}"
    );
}

#[test]
fn a_user_frame_cannot_shadow_the_base_frame() {
    let err = ChainBuilder::<f64>::new()
        .frame("base", SE3::from_translation(Vector3::x()))
        .joint("a", JointKind::Revolute, SE3::identity(), Vector3::z())
        .build()
        .unwrap_err();
    assert!(
        err.to_string().contains("duplicate frame name \"base\""),
        "{err}"
    );
}

#[test]
fn dh_base_must_be_rigid_and_is_named_in_the_error() {
    use limbkin_core::{DhConvention, DhJoint};
    let skewed = SE3::new(
        Matrix3::new(2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        Vector3::zeros(),
    );
    let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
    let err = Model::from_dh(&rows, DhConvention::Standard, Some(skewed), None).unwrap_err();
    assert!(err.to_string().contains("base:"), "{err}");
}

#[test]
fn consistency_check_rejects_corrupted_models_and_accepts_good_ones() {
    use limbkin_core::Problem;
    let mut good = panda();
    assert!(good.check_consistency().is_ok());
    assert_eq!(good, panda());
    assert!(matches!(
        good.joint_index("nope"),
        Err(Error::UnknownJoint { .. })
    ));
    // a model that did not come from the builder: its serialized form, corrupted one field
    // at a time, deserializes (serde does not validate) and must then fail the check
    let value = serde_json::to_value(panda()).expect("serialize");
    let untouched: Model<f64> = serde_json::from_value(value.clone()).expect("deserialize");
    assert_eq!(untouched, panda());
    type Corruption = fn(&mut serde_json::Value);
    type Expected = fn(&Problem) -> bool;
    let cases: [(&str, Corruption, Expected); 9] = [
        (
            "axis not unit",
            |v| v["joints"][2]["axis"] = serde_json::json!([0.0, 0.0, 2.0]),
            |p| matches!(p, Problem::AxisNotUnit),
        ),
        (
            "axis zero",
            |v| v["joints"][0]["axis"] = serde_json::json!([0.0, 0.0, 0.0]),
            |p| matches!(p, Problem::ZeroAxis | Problem::AxisNotUnit),
        ),
        (
            "lower above upper",
            |v| v["joints"][1]["limits"]["lower"] = serde_json::json!(5.0),
            |p| matches!(p, Problem::LowerAboveUpper),
        ),
        (
            "negative mass",
            |v| v["joints"][3]["inertia"]["mass"] = serde_json::json!(-1.0),
            |p| matches!(p, Problem::NegativeMass | Problem::InvalidInertia),
        ),
        (
            "frame parent past the last joint",
            |v| v["frames"][3]["parent"] = serde_json::json!(99),
            |p| matches!(p, Problem::ParentMissing { parent: 99, .. }),
        ),
        (
            "duplicate joint name",
            |v| v["joints"][4]["name"] = v["joints"][1]["name"].clone(),
            |p| matches!(p, Problem::DuplicateName),
        ),
        (
            "tip frame out of range",
            |v| v["tip_link"] = serde_json::json!(100_000),
            |p| matches!(p, Problem::TipOutOfRange),
        ),
        (
            "placement not a rotation",
            |v| v["joints"][2]["placement"]["rotation"][0] = serde_json::json!(3.0),
            |p| matches!(p, Problem::NotARotation),
        ),
        (
            "negative damping",
            |v| v["joints"][0]["damping"] = serde_json::json!(-0.5),
            |p| matches!(p, Problem::NegativeOrNonFinite(_)),
        ),
    ];
    for (what, corrupt, expected) in cases {
        let mut v = value.clone();
        corrupt(&mut v);
        assert_ne!(v, value, "{what}: the corruption must change the model");
        let mut model: Model<f64> = match serde_json::from_value(v) {
            Ok(m) => m,
            Err(e) => {
                panic!("{what}: serde refused it ({e}); the test must reach check_consistency")
            }
        };
        match model.check_consistency() {
            Err(Error::InvalidModel(e)) => assert!(expected(&e.problem), "{what}: {e}"),
            other => panic!("{what}: expected an invalid-model error, got {other:?}"),
        }
    }
}

#[test]
fn a_workspace_of_another_model_is_an_error_not_a_panic() {
    use limbkin_core::algo::{
        aba::aba, jacobian::frame_jacobian, kinematics::update_frame_placements, rnea::rnea,
    };
    let (small, big) = (crate::common::puma560(), panda());
    let mut ws = limbkin_core::Workspace::new(&small);
    let q = [0.0; 7];
    assert!(matches!(
        rnea(&big, &mut ws, &q, &q, &q, &[]),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(aba(&big, &mut ws, &q, &q, &q, &[]).is_err());
    assert!(frame_jacobian(&big, &mut ws, &q, big.tip(), limbkin_core::Reference::World).is_err());
    assert!(update_frame_placements(&big, &mut ws).is_err());
}

mod mutated_urdfs {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]
        /// Edited vendor-like URDF text loads or fails with an error: it never panics, and a
        /// model that loads passes its own consistency check.
        #[test]
        fn edited_urdfs_never_panic(start in 0usize..PANDA_URDF.len(), len in 0usize..80, kind in 0u8..3, byte in prop::sample::select(b"<>/\"= 0123456789.-eNaix".to_vec()), tip in prop::sample::select(vec!["panda_hand", "panda_link3", "panda_leftfinger", "nope"])) {
            let mut text = PANDA_URDF.as_bytes().to_vec();
            let end = (start + len).min(text.len());
            match kind {
                0 => { text.drain(start..end); }
                1 => { let piece = text[start..end].to_vec(); text.splice(start..start, piece); }
                _ => { for b in &mut text[start..end] { *b = byte; } }
            }
            let Ok(xml) = String::from_utf8(text) else { return Ok(()); };
            let opts = UrdfOptions { base: Some("panda_link0".into()), tip: Some(tip.into()), ..Default::default() };
            if let Ok(mut model) = Model::from_urdf_str(&xml, &opts) {
                prop_assert!(model.check_consistency().is_ok());
                let mut ws = limbkin_core::Workspace::new(&model);
                let q = vec![0.1; model.dof()];
                prop_assert!(limbkin_core::algo::kinematics::forward_kinematics(&model, &mut ws, &q).is_ok());
            }
        }
    }
}

#[test]
fn finite_inputs_the_builder_would_overflow_are_rejected_or_normalized() {
    // found by fuzzing (fuzz/regressions/dh_builder/f1–f3): each input valid alone, the
    // model built from them failed its own check_consistency
    let z = Vector3::z();
    // F3: an axis of components below ~1e-154 (its squared norm underflows)
    let mut m = ChainBuilder::<f64>::new()
        .joint(
            "j",
            JointKind::Revolute,
            SE3::identity(),
            Vector3::new(3e-160, 0.0, 4e-160),
        )
        .build()
        .expect("a tiny axis is a direction");
    assert!((m.joints()[0].axis - Vector3::new(0.6, 0.0, 0.8)).norm() < 1e-15);
    assert!(m.check_consistency().is_ok());
    // F2: tip placement · tool overflows
    let far = SE3::new(Matrix3::identity(), Vector3::new(1e308, 0.0, 0.0));
    let err = ChainBuilder::<f64>::new()
        .joint("j", JointKind::Revolute, SE3::identity(), z)
        .frame("tip", far)
        .tool(far)
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("tool"), "{err}");
    // F1: two bodies whose summed mass overflows
    let heavy = Inertia::new(1e308, Vector3::zeros(), Matrix3::identity());
    let err = ChainBuilder::<f64>::new()
        .joint("j", JointKind::Revolute, SE3::identity(), z)
        .body("a", heavy)
        .body("b", heavy)
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("joint \"j\""), "{err}");
}
