//! Spatial algebra identities, property-tested.

use approx::assert_relative_eq;
use limbkin_core::spatial::rotation::{
    axis_angle_to_matrix, matrix_to_axis_angle, matrix_to_quaternion, matrix_to_rpy,
    quaternion_to_matrix, rpy_to_matrix, skew,
};
use limbkin_core::{Force, Inertia, Motion, SE3};
use nalgebra::{Matrix3, Vector3, Vector6};
use proptest::prelude::*;

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn se3() -> impl Strategy<Value = SE3<f64>> {
    (vec3(3.0), vec3(2.0)).prop_map(|(rpy, p)| SE3::new(rpy_to_matrix(rpy.x, rpy.y, rpy.z), p))
}

fn motion() -> impl Strategy<Value = Motion<f64>> {
    (vec3(2.0), vec3(2.0)).prop_map(|(v, w)| Motion::new(v, w))
}

fn force() -> impl Strategy<Value = Force<f64>> {
    (vec3(2.0), vec3(2.0)).prop_map(|(f, n)| Force::new(f, n))
}

fn inertia() -> impl Strategy<Value = Inertia<f64>> {
    (
        0.1..5.0,
        vec3(0.5),
        vec3(1.0),
        0.01..1.0,
        0.01..1.0,
        0.01..1.0,
    )
        .prop_map(|(m, c, rpy, a, b, d)| {
            let r = rpy_to_matrix(rpy.x, rpy.y, rpy.z);
            // principal moments from a, b, d satisfy the triangle inequality by construction
            let principal = Matrix3::from_diagonal(&Vector3::new(a + b, b + d, a + d));
            Inertia::new(m, c, r * principal * r.transpose())
        })
}

proptest! {
    #[test]
    fn act_then_act_inv_is_identity(m in se3(), v in motion(), f in force()) {
        let back = m.act_inv_motion(&m.act_motion(&v));
        assert_relative_eq!(back.to_vector(), v.to_vector(), epsilon = 1e-12);
        let back = m.act_inv_force(&m.act_force(&f));
        assert_relative_eq!(back.to_vector(), f.to_vector(), epsilon = 1e-12);
    }

    #[test]
    fn act_matches_the_6x6_action_matrix_and_composes(a in se3(), b in se3(), v in motion()) {
        assert_relative_eq!(a.act_motion(&v).to_vector(), a.action_matrix() * v.to_vector(), epsilon = 1e-12);
        let ab = a.compose(&b);
        assert_relative_eq!(ab.act_motion(&v).to_vector(), a.act_motion(&b.act_motion(&v)).to_vector(), epsilon = 1e-12);
        assert_relative_eq!(a.inv_compose(&ab).to_homogeneous(), b.to_homogeneous(), epsilon = 1e-12);
        assert_relative_eq!((a.compose(&a.inverse())).to_homogeneous(), nalgebra::Matrix4::identity(), epsilon = 1e-12);
    }

    #[test]
    fn power_is_invariant_under_change_of_frame(m in se3(), v in motion(), f in force()) {
        assert_relative_eq!(m.act_motion(&v).dot(&m.act_force(&f)), v.dot(&f), epsilon = 1e-11);
    }

    #[test]
    fn cross_product_identities(a in motion(), b in motion(), f in force(), m in se3()) {
        // a × a = 0, antisymmetry, the duality ⟨a × b, f⟩ = -⟨b, a ×* f⟩, and equivariance
        assert_relative_eq!(a.cross_motion(&a).to_vector(), Vector6::zeros(), epsilon = 1e-12);
        assert_relative_eq!(a.cross_motion(&b).to_vector(), -b.cross_motion(&a).to_vector(), epsilon = 1e-12);
        assert_relative_eq!(a.cross_motion(&b).dot(&f), -b.dot(&a.cross_force(&f)), epsilon = 1e-11);
        let lhs = m.act_motion(&a.cross_motion(&b));
        let rhs = m.act_motion(&a).cross_motion(&m.act_motion(&b));
        assert_relative_eq!(lhs.to_vector(), rhs.to_vector(), epsilon = 1e-11);
        let w = Vector3::new(a.linear.x, a.angular.y, b.linear.z);
        assert_relative_eq!(skew(&w) * a.angular, w.cross(&a.angular), epsilon = 1e-14);
    }

    #[test]
    fn inertia_transform_round_trip_and_covariance(i in inertia(), m in se3(), v in motion()) {
        let there = i.transformed(&m);
        let back = there.transformed_inv(&m);
        assert_relative_eq!(back.com, i.com, epsilon = 1e-12);
        assert_relative_eq!(back.rotational, i.rotational, epsilon = 1e-12);
        // momentum transforms as a force: (aX*b)(I_b v_b) = I_a (aXb v_b)
        let lhs = m.act_force(&i.mul_motion(&v));
        let rhs = there.mul_motion(&m.act_motion(&v));
        assert_relative_eq!(lhs.to_vector(), rhs.to_vector(), epsilon = 1e-11);
        assert_relative_eq!(i.matrix() * v.to_vector(), i.mul_motion(&v).to_vector(), epsilon = 1e-12);
        assert_relative_eq!(there.kinetic_energy(&m.act_motion(&v)), i.kinetic_energy(&v), epsilon = 1e-11);
    }

    #[test]
    fn inertia_sum_is_the_sum_of_matrices(a in inertia(), b in inertia(), m in se3()) {
        let b = b.transformed(&m);
        assert_relative_eq!((a + b).matrix(), a.matrix() + b.matrix(), epsilon = 1e-11);
    }

    #[test]
    fn rotation_representations_round_trip(rpy in vec3(1.5), axis in vec3(1.0), angle in 0.01..3.1f64) {
        let r = rpy_to_matrix(rpy.x, rpy.y, rpy.z);
        let (a, b, c) = matrix_to_rpy(&r);
        assert_relative_eq!(rpy_to_matrix(a, b, c), r, epsilon = 1e-12);
        assert_relative_eq!(quaternion_to_matrix(matrix_to_quaternion(&r)), r, epsilon = 1e-12);
        prop_assume!(axis.norm() > 0.1);
        let u = axis.normalize();
        let ra = axis_angle_to_matrix(&u, angle);
        let (u2, angle2) = matrix_to_axis_angle(&ra);
        assert_relative_eq!(angle2, angle, epsilon = 1e-9);
        assert_relative_eq!(u2, u, epsilon = 1e-8);
        assert_relative_eq!(ra.transpose() * ra, Matrix3::identity(), epsilon = 1e-14);
    }
}
