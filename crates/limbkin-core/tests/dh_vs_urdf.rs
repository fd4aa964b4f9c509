//! The same arm from a DH table and from a URDF gives the same poses (1e-12).

use crate::common::{panda, puma560, stanford, Rng};
use core::f64::consts::FRAC_PI_2;
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::parse::urdf::UrdfOptions;
use limbkin_core::spatial::rotation::{matrix_to_rpy, rot_x, rot_z};
use limbkin_core::{DhConvention, DhJoint, JointKind, Model, Workspace, SE3};
use nalgebra::Vector3;

const EXACT: f64 = 1e-12;

fn origin(m: &SE3<f64>) -> String {
    let (r, p, y) = matrix_to_rpy(&m.rotation);
    let t = m.translation;
    format!(
        r#"<origin xyz="{:?} {:?} {:?}" rpy="{r:?} {p:?} {y:?}"/>"#,
        t.x, t.y, t.z
    )
}

/// A URDF written from a standard DH model: per row a fixed joint carrying the previous
/// row's `Tx(a) Rx(α)`, then the movable joint with `Rz(θ) Tz(d)`, so fixed joints are folded.
fn urdf_from_standard_dh(model: &Model<f64>, rows: &[DhJoint<f64>]) -> String {
    let mut s = String::from("<robot name=\"dh\">\n<link name=\"base\"/>\n");
    let mut parent = "base".to_string();
    let mut trailing = SE3::identity();
    for (i, row) in rows.iter().enumerate() {
        let mid = format!("mid{i}");
        let link = format!("link{}", i + 1);
        s += &format!("<link name=\"{mid}\"/><joint name=\"fix{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{mid}\"/>{}</joint>\n", origin(&trailing));
        let head = SE3::from_rotation(rot_z(row.theta))
            .compose(&SE3::from_translation(Vector3::new(0.0, 0.0, row.d)));
        let kind = if row.kind == JointKind::Revolute {
            "continuous"
        } else {
            "prismatic"
        };
        let limit = if row.kind == JointKind::Prismatic {
            "<limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/>"
        } else {
            ""
        };
        s += &format!("<link name=\"{link}\"/><joint name=\"{}\" type=\"{kind}\"><parent link=\"{mid}\"/><child link=\"{link}\"/>{}<axis xyz=\"0 0 1\"/>{limit}</joint>\n",
            model.joints()[i].name, origin(&head));
        trailing = SE3::from_translation(Vector3::new(row.a, 0.0, 0.0))
            .compose(&SE3::from_rotation(rot_x(row.alpha)));
        parent = link;
    }
    let tool = trailing.compose(model.tool());
    s += &format!("<link name=\"flange\"/><joint name=\"tool\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"flange\"/>{}</joint>\n</robot>", origin(&tool));
    s
}

fn assert_same_poses(
    a: &Model<f64>,
    fa: limbkin_core::FrameId,
    b: &Model<f64>,
    fb: limbkin_core::FrameId,
) {
    let (mut wa, mut wb) = (Workspace::new(a), Workspace::new(b));
    let mut rng = Rng::new(3);
    for _ in 0..200 {
        let q = rng.configuration(a);
        let (pa, pb) = (
            frame_placement(a, &mut wa, &q, fa).unwrap(),
            frame_placement(b, &mut wb, &q, fb).unwrap(),
        );
        let err = (pa.to_homogeneous() - pb.to_homogeneous()).amax();
        assert!(err < EXACT, "pose error {err:e}");
    }
}

#[test]
fn generated_urdf_of_standard_dh_arms_matches_their_dh_model() {
    let puma_rows = [
        DhJoint::revolute(0.0, FRAC_PI_2, 0.0, 0.0),
        DhJoint::revolute(0.4318, 0.0, 0.0, 0.0),
        DhJoint::revolute(0.0203, -FRAC_PI_2, 0.15005, 0.0),
        DhJoint::revolute(0.0, FRAC_PI_2, 0.4318, 0.0),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhJoint::revolute(0.0, 0.0, 0.0, 0.0),
    ];
    let stanford_rows = [
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.412, 0.0),
        DhJoint::revolute(0.0, FRAC_PI_2, 0.154, 0.0),
        DhJoint::prismatic(0.0, 0.0, 0.0, 0.0),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhJoint::revolute(0.0, FRAC_PI_2, 0.0, 0.0),
        DhJoint::revolute(0.0, 0.0, 0.263, 0.0),
    ];
    for (dh, rows) in [
        (puma560(), &puma_rows[..]),
        (stanford(), &stanford_rows[..]),
    ] {
        let xml = urdf_from_standard_dh(&dh, rows);
        let opts = UrdfOptions {
            tip: Some("flange".into()),
            ..Default::default()
        };
        let urdf = Model::from_urdf_str(&xml, &opts).unwrap();
        assert_eq!(urdf.dof(), dh.dof());
        assert_same_poses(&dh, dh.tip(), &urdf, urdf.tip());
        // DH frame i is the URDF's intermediate link "mid{i}" (after the fixed joint)
        for i in 1..dh.dof() {
            assert_same_poses(
                &dh,
                dh.frame_id(&format!("link{i}")).unwrap(),
                &urdf,
                urdf.frame_id(&format!("mid{i}")).unwrap(),
            );
        }
    }
}

/// Franka's published modified-DH table against the Panda URDF (tip: the flange, panda_link8).
#[test]
fn panda_modified_dh_matches_panda_urdf() {
    let h = FRAC_PI_2;
    let rows = [
        DhJoint::revolute(0.0, 0.0, 0.333, 0.0),
        DhJoint::revolute(0.0, -h, 0.0, 0.0),
        DhJoint::revolute(0.0, h, 0.316, 0.0),
        DhJoint::revolute(0.0825, h, 0.0, 0.0),
        DhJoint::revolute(-0.0825, -h, 0.384, 0.0),
        DhJoint::revolute(0.0, h, 0.0, 0.0),
        DhJoint::revolute(0.088, h, 0.0, 0.0),
    ];
    let flange = SE3::from_translation(Vector3::new(0.0, 0.0, 0.107));
    let dh = Model::from_dh(&rows, DhConvention::Modified, None, Some(flange)).unwrap();
    let urdf = panda();
    assert_same_poses(&dh, dh.tip(), &urdf, urdf.frame_id("panda_link8").unwrap());
    for i in 1..=7 {
        assert_same_poses(
            &dh,
            dh.frame_id(&format!("link{i}")).unwrap(),
            &urdf,
            urdf.frame_id(&format!("panda_link{i}")).unwrap(),
        );
    }
}
