//! The lecture notes' worked examples, exactly (tolerance 1e-12).

use core::f64::consts::{FRAC_PI_2, PI};
use limbkin_core::algo::jacobian::frame_jacobian;
use limbkin_core::algo::kinematics::{forward_kinematics, update_frame_placements};
use limbkin_core::{
    ChainBuilder, DhConvention, DhJoint, JointKind, Model, Reference, Workspace, SE3,
};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2, Vector3};

const EXACT: f64 = 1e-12;

fn lwa(model: &Model<f64>, ws: &mut Workspace<f64>, q: &[f64]) -> nalgebra::Matrix6xX<f64> {
    frame_jacobian(model, ws, q, model.tip(), Reference::LocalWorldAligned)
        .unwrap()
        .clone()
}

/// RP polar arm: x = q2 cos q1, y = q2 sin q1 (slides "Full Manipulator Jacobian").
fn rp_arm() -> Model<f64> {
    ChainBuilder::new()
        .joint("q1", JointKind::Revolute, SE3::identity(), Vector3::z())
        .joint("q2", JointKind::Prismatic, SE3::identity(), Vector3::x())
        .build()
        .unwrap()
}

#[test]
fn rp_polar_arm_jacobian_velocity_inverse_and_singularity() {
    let model = rp_arm();
    let mut ws = Workspace::new(&model);
    for &(q1, q2) in &[(0.0, 0.5), (0.7, 1.3), (-2.0, 0.2)] {
        let j = lwa(&model, &mut ws, &[q1, q2]);
        let (s1, c1) = q1.sin_cos();
        // J = [[-q2 s1, c1], [q2 c1, s1], [1, 0]] in rows (x, y, ω_z)
        let expected = Matrix3x2::new(-q2 * s1, c1, q2 * c1, s1, 1.0, 0.0);
        let got = Matrix3x2::from_fn(|r, c| j[([0, 1, 5][r], c)]);
        assert!((got - expected).amax() < EXACT, "{got} vs {expected}");
        // the remaining rows are zero for a planar arm
        for r in [2, 3, 4] {
            assert!(j.row(r).amax() < EXACT);
        }
        // det of the linear part = -q2
        let jv = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
        assert!((jv.determinant() + q2).abs() < EXACT);
    }
    // at q1 = 0, q2 = 0.5 m, q̇ = (2 rad/s, 1 m/s): (ẋ, ẏ, ω) = (1, 1, 2)
    let j = lwa(&model, &mut ws, &[0.0, 0.5]);
    let qd = Vector2::new(2.0, 1.0);
    let xd = Vector3::new(
        j.row(0).dot(&qd.transpose()),
        j.row(1).dot(&qd.transpose()),
        j.row(5).dot(&qd.transpose()),
    );
    assert!((xd - Vector3::new(1.0, 1.0, 2.0)).amax() < EXACT);
    // inverse: (ẋ, ẏ) = (1, 1) → q̇ = (2, 1)
    let jv = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
    let qd_back = jv.try_inverse().unwrap() * Vector2::new(1.0, 1.0);
    assert!((qd_back - qd).amax() < EXACT);
    // singular at q2 = 0
    let j = lwa(&model, &mut ws, &[0.3, 0.0]);
    let jv = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
    assert_eq!(jv.determinant(), 0.0);
}

fn rrp_arm() -> Model<f64> {
    let rows = [
        DhJoint::revolute(0.0, -FRAC_PI_2, 3.0, 0.0),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhJoint::prismatic(0.0, 0.0, 0.0, 0.0),
    ];
    Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap()
}

#[test]
fn rrp_arm_transforms_tip_and_jacobian() {
    let model = rrp_arm();
    let mut ws = Workspace::new(&model);
    let l3 = 2.0;
    for &(t1, t2) in &[(0.0, -FRAC_PI_2), (0.4, 1.1), (-1.3, 2.5)] {
        let q = [t1, t2, l3];
        forward_kinematics(&model, &mut ws, &q).unwrap();
        update_frame_placements(&model, &mut ws).unwrap();
        let (s1, c1) = t1.sin_cos();
        let (s2, c2) = t2.sin_cos();
        // T01 and T02 as on the slides
        let t01 = nalgebra::Matrix4::new(
            c1, 0.0, -s1, 0.0, s1, 0.0, c1, 0.0, 0.0, -1.0, 0.0, 3.0, 0.0, 0.0, 0.0, 1.0,
        );
        let t02 = nalgebra::Matrix4::new(
            c1 * c2,
            s1,
            -c1 * s2,
            0.0,
            s1 * c2,
            -c1,
            -s1 * s2,
            0.0,
            -s2,
            0.0,
            -c2,
            3.0,
            0.0,
            0.0,
            0.0,
            1.0,
        );
        let frame = |name: &str| ws.kin.o_m_f[model.frame_id(name).unwrap().0].to_homogeneous();
        assert!((frame("link1") - t01).amax() < EXACT);
        assert!((frame("link2") - t02).amax() < EXACT);
        // tip origin (-L3 c1 s2, -L3 s1 s2, 3 - L3 c2)
        let p = ws.tip_placement(&model).translation;
        assert!((p - Vector3::new(-l3 * c1 * s2, -l3 * s1 * s2, 3.0 - l3 * c2)).amax() < EXACT);
        let j = lwa(&model, &mut ws, &q);
        let jv = Matrix3::new(
            l3 * s1 * s2,
            -l3 * c1 * c2,
            -c1 * s2,
            -l3 * c1 * s2,
            -l3 * s1 * c2,
            -s1 * s2,
            0.0,
            l3 * s2,
            -c2,
        );
        let jw = Matrix3::new(0.0, -s1, 0.0, 0.0, c1, 0.0, 1.0, 0.0, 0.0);
        assert!((j.fixed_view::<3, 3>(0, 0) - jv).amax() < EXACT);
        assert!((j.fixed_view::<3, 3>(3, 0) - jw).amax() < EXACT);
    }
    // θ1 = 0, θ2 = -90°, L3 = 2 m, q̇ = (2, -1, 0): v = (0, 4, 2), ω = (0, -1, 2)
    let j = lwa(&model, &mut ws, &[0.0, -FRAC_PI_2, l3]);
    let qd = Vector3::new(2.0, -1.0, 0.0);
    let v = j.fixed_view::<3, 3>(0, 0) * qd;
    let w = j.fixed_view::<3, 3>(3, 0) * qd;
    assert!((v - Vector3::new(0.0, 4.0, 2.0)).amax() < EXACT);
    assert!((w - Vector3::new(0.0, -1.0, 2.0)).amax() < EXACT);
    // v = (0, 4, 2) → q̇ = (2, -1, 0) with J_v⁻¹ = [[0, 0.5, 0], [0, 0, -0.5], [1, 0, 0]]
    let jv_inv = j
        .fixed_view::<3, 3>(0, 0)
        .into_owned()
        .try_inverse()
        .unwrap();
    assert!((jv_inv - Matrix3::new(0.0, 0.5, 0.0, 0.0, 0.0, -0.5, 1.0, 0.0, 0.0)).amax() < EXACT);
    assert!((jv_inv * Vector3::new(0.0, 4.0, 2.0) - qd).amax() < EXACT);
}

fn planar_2r(l1: f64, l2: f64) -> Model<f64> {
    let rows = [
        DhJoint::revolute(l1, 0.0, 0.0, 0.0),
        DhJoint::revolute(l2, 0.0, 0.0, 0.0),
    ];
    Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap()
}

#[test]
fn planar_2r_geometric_model_jacobian_and_singularities() {
    let (l1, l2) = (0.7, 0.45);
    let model = planar_2r(l1, l2);
    let mut ws = Workspace::new(&model);
    for &(q1, q2) in &[(0.3, 0.9), (-1.2, 2.0), (2.5, -0.4)] {
        forward_kinematics(&model, &mut ws, &[q1, q2]).unwrap();
        let tip = ws.tip_placement(&model);
        let (s1, c1) = q1.sin_cos();
        let (s12, c12) = (q1 + q2).sin_cos();
        // G(q) = (l1 c1 + l2 c12, l1 s1 + l2 s12, q1 + q2)
        assert!(
            (tip.translation - Vector3::new(l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0.0)).amax()
                < EXACT
        );
        let alpha = tip.rotation[(1, 0)].atan2(tip.rotation[(0, 0)]);
        assert!((alpha - (q1 + q2 + PI).rem_euclid(2.0 * PI) + PI).abs() < EXACT);
        let j = lwa(&model, &mut ws, &[q1, q2]);
        let expected = Matrix3x2::new(
            -l1 * s1 - l2 * s12,
            -l2 * s12,
            l1 * c1 + l2 * c12,
            l2 * c12,
            1.0,
            1.0,
        );
        let got = Matrix3x2::from_fn(|r, c| j[([0, 1, 5][r], c)]);
        assert!((got - expected).amax() < EXACT);
        let jv = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
        assert!((jv.determinant() - l1 * l2 * q2.sin()).abs() < EXACT);
    }
    // l1 = l2 = 1 at q2 = 0: columns (-2 s1, 2 c1) and (-s1, c1); at q2 = π the first is zero
    let model = planar_2r(1.0, 1.0);
    let mut ws = Workspace::new(&model);
    let q1: f64 = 0.8;
    let (s1, c1) = q1.sin_cos();
    let j = lwa(&model, &mut ws, &[q1, 0.0]);
    assert!(
        (Vector2::new(j[(0, 0)], j[(1, 0)]) - Vector2::new(-2.0 * s1, 2.0 * c1)).amax() < EXACT
    );
    assert!((Vector2::new(j[(0, 1)], j[(1, 1)]) - Vector2::new(-s1, c1)).amax() < EXACT);
    assert!((j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)]).abs() < EXACT); // det = 0
    let j = lwa(&model, &mut ws, &[q1, PI]);
    assert!(Vector2::new(j[(0, 0)], j[(1, 0)]).amax() < EXACT);
}
