//! The lecture's resolved-rate examples: the inverses of the RP and RRP arms, and the planar
//! 2R arm driven along A → B → C → D with the exact inverse (joint speeds equal the slide's
//! formulas and blow up at the singularities) and with adaptive damping (bounded).

use crate::common::{panda, planar_2r, ur5, Rng};
use core::f64::consts::{FRAC_PI_2, PI};
use limbkin_core::analysis::{singularity::JacobianSvd, task::Task};
use limbkin_core::control::inverse::{
    adaptive_gain_bound, joint_velocities, InverseMethod, InverseOptions,
};
use limbkin_core::control::path::{Curve, Path, Profile};
use limbkin_core::control::resolved_rate::{
    follow_path, path_samples, PathRecord, RateTarget, ResolvedRate,
};
use limbkin_core::spatial::rotation::axis_angle_to_matrix;
use limbkin_core::{
    ChainBuilder, DhConvention, DhJoint, Error, JointKind, JointLimits, Model, Motion, Reference,
    Workspace, SE3,
};
use nalgebra::{DMatrix, DVector, Vector3};

/// Relative agreement of two numbers that may be large.
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn rp_and_rrp_arm_inverses_from_the_slides() {
    // RP arm along x, joint 2 at 0.5 m: (ẋ, ẏ) = (1, 1) m/s needs q̇ = (2 rad/s, 1 m/s)
    let rp = ChainBuilder::<f64>::new()
        .joint("q1", JointKind::Revolute, SE3::identity(), Vector3::z())
        .joint("q2", JointKind::Prismatic, SE3::identity(), Vector3::x())
        .build()
        .unwrap();
    let (mut ws, mut svd) = (Workspace::new(&rp), JacobianSvd::new(&rp));
    let xy = Task::from_rows(&[0, 1]).unwrap();
    for method in [
        InverseMethod::Exact,
        InverseMethod::Pinv { rcond: None },
        InverseMethod::Adaptive {
            threshold: 0.01,
            max_damping: 0.01,
        },
    ] {
        let mut qd = [0.0; 2];
        joint_velocities(
            &rp,
            &mut ws,
            &mut svd,
            &[0.0, 0.5],
            rp.tip(),
            Reference::LocalWorldAligned,
            &xy,
            &[1.0, 1.0],
            &method,
            InverseOptions::default(),
            &mut qd,
        )
        .unwrap();
        assert!(
            (qd[0] - 2.0).abs() < 1e-12 && (qd[1] - 1.0).abs() < 1e-12,
            "{method:?}: {qd:?}"
        );
    }
    // RRP arm (the slide's configuration): v = (0, 4, 2) needs q̇ = (2, -1, 0)
    let rows = [
        DhJoint::revolute(0.0, -FRAC_PI_2, 3.0, 0.0),
        DhJoint::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhJoint::prismatic(0.0, 0.0, 0.0, 0.0),
    ];
    let rrp: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
    let (mut ws, mut svd) = (Workspace::new(&rrp), JacobianSvd::new(&rrp));
    let mut qd = [0.0; 3];
    joint_velocities(
        &rrp,
        &mut ws,
        &mut svd,
        &[0.0, -FRAC_PI_2, 2.0],
        rrp.tip(),
        Reference::LocalWorldAligned,
        &Task::LINEAR,
        &[0.0, 4.0, 2.0],
        &InverseMethod::Exact,
        InverseOptions::default(),
        &mut qd,
    )
    .unwrap();
    assert!((qd[0] - 2.0).abs() < 1e-12 && (qd[1] + 1.0).abs() < 1e-12 && qd[2].abs() < 1e-12);
}

/// The slide's formulas for the planar 2R arm (l1 = l2 = 1).
fn slide_joint_speeds(q: &[f64], vx: f64, vy: f64) -> (f64, f64) {
    let (l1, l2) = (1.0, 1.0);
    let (c1, s1, c12, s12, s2) = (
        q[0].cos(),
        q[0].sin(),
        (q[0] + q[1]).cos(),
        (q[0] + q[1]).sin(),
        q[1].sin(),
    );
    let qd1 = (l2 * c12 * vx + l2 * s12 * vy) / (l1 * l2 * s2);
    let qd2 = ((-l1 * c1 - l2 * c12) * vx + (-l1 * s1 - l2 * s12) * vy) / (l1 * l2 * s2);
    (qd1, qd2)
}

struct Run {
    k: usize,
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    x_desired: Vec<f64>,
    x: Vec<f64>,
    error: Vec<f64>,
    sigma_min: Vec<f64>,
    manipulability: Vec<f64>,
    scale: Vec<f64>,
}

impl Run {
    fn new(k: usize, n: usize) -> Self {
        Self {
            k,
            t: vec![0.0; k],
            q: vec![0.0; k * n],
            qd: vec![0.0; k * n],
            x_desired: vec![0.0; 3 * k],
            x: vec![0.0; 3 * k],
            error: vec![0.0; k],
            sigma_min: vec![0.0; k],
            manipulability: vec![0.0; k],
            scale: vec![0.0; k],
        }
    }
    fn record(&mut self) -> PathRecord<'_, f64> {
        PathRecord {
            t: &mut self.t,
            q: &mut self.q,
            qd: &mut self.qd,
            x_desired: &mut self.x_desired,
            x: &mut self.x,
            error: &mut self.error,
            sigma_min: &mut self.sigma_min,
            manipulability: &mut self.manipulability,
            scale: &mut self.scale,
        }
    }
}

/// A → B → C → D at 1 m/s: the waypoints, from the lecture's first sample (q1 = 0.01,
/// q2 = -0.02, tip at (2 cos 0.01, 0), just off the singularity at A) to `d`.
fn lecture_path(eps: f64, d: f64) -> [Vector3<f64>; 4] {
    [
        Vector3::new(2.0 * 0.01f64.cos(), 0.0, 0.0),
        Vector3::new(eps, 0.0, 0.0),
        Vector3::new(0.0, eps, 0.0),
        Vector3::new(0.0, d, 0.0),
    ]
}

#[test]
fn exact_inverse_along_abcd_follows_the_slide_formulas_and_blows_up() {
    let model = planar_2r(1.0, 1.0);
    let mut ws = Workspace::new(&model);
    // at A itself (q2 = 0) the exact inverse does not exist
    let (mut svd, mut qd) = (JacobianSvd::new(&model), [0.0; 2]);
    let xy = Task::from_rows(&[0, 1]).unwrap();
    let at_a = joint_velocities(
        &model,
        &mut ws,
        &mut svd,
        &[0.0, 0.0],
        model.tip(),
        Reference::LocalWorldAligned,
        &xy,
        &[-1.0, 0.0],
        &InverseMethod::Exact,
        InverseOptions::default(),
        &mut qd,
    );
    assert!(matches!(at_a, Err(Error::Singular(_))), "{at_a:?}");

    let eps = 0.05;
    let points = lecture_path(eps, 2.0 * 0.01f64.cos());
    let path = Path::new(Curve::Waypoints(&points), 1.0, Profile::Constant).unwrap();
    let dt = 1e-3;
    let mut rr = ResolvedRate::new(&model, InverseMethod::Exact, 0.0);
    rr.task = Some(xy);
    let k = path_samples(&path, dt).unwrap();
    let mut run = Run::new(k, 2);
    let q0 = [0.01, -0.02];
    // the exact inverse at gain 0 may end at the singularity at D: run to just before it
    let result = follow_path(
        &model,
        &mut ws,
        &mut rr,
        &q0,
        &path,
        dt,
        model.tip(),
        run.record(),
    );
    assert!(result.is_ok(), "{result:?}");
    assert_eq!(run.k, k);
    let (mut max_start, mut max_turn, mut max_end, mut q2_turn) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let t_b = (points[1] - points[0]).norm();
    let t_c = t_b + (points[2] - points[1]).norm();
    for i in 0..k - 1 {
        let (q, qd) = (&run.q[2 * i..2 * i + 2], &run.qd[2 * i..2 * i + 2]);
        let t = run.t[i];
        let v = path.sample(t).velocity;
        let (f1, f2) = slide_joint_speeds(q, v.x, v.y);
        assert!(
            close(qd[0], f1, 1e-9) && close(qd[1], f2, 1e-9),
            "t = {t}: {qd:?} vs ({f1}, {f2})"
        );
        if t < 0.1 {
            max_start = max_start.max(qd[0].abs().max(qd[1].abs()));
        } else if t > t_b - 0.02 && t < t_c + 0.02 {
            if qd[0].abs() > max_turn {
                max_turn = qd[0].abs();
                q2_turn = q[1];
            }
        } else if t > run.t[k - 1] - 0.1 {
            max_end = max_end.max(qd[0].abs().max(qd[1].abs()));
        }
    }
    // large near A and D (1/sin q2 with q2 → 0), large q̇1 while the arm turns round
    // between B and C with the elbow near -180°
    assert!(max_start > 40.0, "{max_start}");
    assert!(max_end > 15.0, "{max_end}");
    assert!(max_turn > 10.0, "{max_turn}");
    assert!(
        (q2_turn + PI).abs() < 5f64.to_radians(),
        "q2 = {}°",
        q2_turn.to_degrees()
    );
    // in the middle of A → B the speeds are moderate
    let mid = (0.9 / dt) as usize;
    assert!(run.qd[2 * mid].abs() < 2.0);
}

#[test]
fn adaptive_damping_keeps_abcd_speeds_bounded_and_tracks() {
    let model = planar_2r(1.0, 1.0);
    let mut ws = Workspace::new(&model);
    let (threshold, max_damping) = (0.1, 0.1);
    let bound = adaptive_gain_bound(threshold, max_damping);
    assert_eq!(bound, 10.0);
    let points = lecture_path(0.05, 2.0);
    let path = Path::new(Curve::Waypoints(&points), 1.0, Profile::Constant).unwrap();
    let dt = 1e-3;
    let gain = 10.0;
    let mut rr = ResolvedRate::new(
        &model,
        InverseMethod::Adaptive {
            threshold,
            max_damping,
        },
        gain,
    );
    rr.task = Some(Task::from_rows(&[0, 1]).unwrap());
    let k = path_samples(&path, dt).unwrap();
    let mut run = Run::new(k, 2);
    follow_path(
        &model,
        &mut ws,
        &mut rr,
        &[0.01, -0.02],
        &path,
        dt,
        model.tip(),
        run.record(),
    )
    .unwrap();
    let mut worst_ratio = 0.0f64;
    let (mut max_error_straight, mut max_error) = (0.0f64, 0.0f64);
    for i in 0..k {
        let qd = DVector::from_column_slice(&run.qd[2 * i..2 * i + 2]);
        let s = path.sample(run.t[i]);
        let e = Vector3::new(
            s.position.x - run.x[3 * i],
            s.position.y - run.x[3 * i + 1],
            0.0,
        );
        let cmd = (s.velocity + e * gain).norm();
        if cmd > 0.0 {
            worst_ratio = worst_ratio.max(qd.norm() / cmd);
        }
        let t = run.t[i];
        if (0.5..1.8).contains(&t) || (2.8..3.8).contains(&t) {
            max_error_straight = max_error_straight.max(run.error[i]);
        }
        max_error = max_error.max(run.error[i]);
        assert_eq!(run.scale[i], 1.0); // no limits on this arm
    }
    // |q̇| ≤ B |ẋ_cmd| at every step, with B = 1/ε = 10
    assert!(worst_ratio <= bound * (1.0 + 1e-12), "{worst_ratio}");
    // away from the singular regions the tip tracks the path closely; near them damping
    // trades tracking for bounded speeds: 2.3 cm at the start, 12 cm while turning round
    // between B and C, recovered by the feedback (K = 10) within ~0.7 s
    assert!(max_error_straight < 1e-3, "{max_error_straight}");
    assert!(max_error < 0.15, "{max_error}");
    assert!(run.error[k - 1] < 0.05, "{}", run.error[k - 1]);
    // the fastest joint speed stays below 15 rad/s (the exact inverse needs > 40 at the start)
    let fastest = run.qd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(fastest < 15.0, "{fastest}");
}

#[test]
fn pinv_dls_and_weighted_inverses_match_their_closed_forms_on_real_arms() {
    let mut rng = Rng::new(3);
    for model in [ur5(), panda()] {
        let n = model.dof();
        let (mut ws, mut svd) = (Workspace::new(&model), JacobianSvd::new(&model));
        for _ in 0..20 {
            let q = rng.configuration(&model);
            let xdot = rng.vector(6, 1.0);
            let j = DMatrix::from_column_slice(
                6,
                n,
                limbkin_core::algo::jacobian::frame_jacobian(
                    &model,
                    &mut ws,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                )
                .unwrap()
                .as_slice(),
            );
            let x = DVector::from_column_slice(&xdot);
            let solve = |method,
                         options: InverseOptions<'_, f64>,
                         ws: &mut Workspace<f64>,
                         svd: &mut JacobianSvd<f64>| {
                let mut qd = vec![0.0; n];
                joint_velocities(
                    &model,
                    ws,
                    svd,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &Task::FULL,
                    &xdot,
                    &method,
                    options,
                    &mut qd,
                )
                .unwrap();
                DVector::from_vec(qd)
            };
            // pinv: J⁺ = Jᵀ (J Jᵀ)⁻¹ for full row rank
            let pinv = solve(
                InverseMethod::Pinv { rcond: None },
                InverseOptions::default(),
                &mut ws,
                &mut svd,
            );
            let jjt = &j * j.transpose();
            let expected = j.transpose() * jjt.clone().try_inverse().unwrap() * &x;
            assert!(
                (&pinv - &expected).amax() < 1e-8 * (1.0 + expected.amax()),
                "pinv"
            );
            // DLS: Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ
            let l = 0.05;
            let dls = solve(
                InverseMethod::Dls { damping: l },
                InverseOptions::default(),
                &mut ws,
                &mut svd,
            );
            let expected = j.transpose()
                * (jjt.clone() + DMatrix::identity(6, 6) * l * l)
                    .try_inverse()
                    .unwrap()
                * &x;
            assert!(
                (&dls - &expected).amax() < 1e-9 * (1.0 + expected.amax()),
                "dls"
            );
            // adaptive far from singular: the pseudo-inverse
            let adaptive = solve(
                InverseMethod::Adaptive {
                    threshold: 1e-6,
                    max_damping: 0.1,
                },
                InverseOptions::default(),
                &mut ws,
                &mut svd,
            );
            assert!((&adaptive - &pinv).amax() < 1e-9 * (1.0 + pinv.amax()));
            // weighted: W⁻¹ Jᵀ (J W⁻¹ Jᵀ)⁻¹ ẋ
            let w: Vec<f64> = (0..n).map(|k| 0.5 + k as f64).collect();
            let winv =
                DMatrix::from_diagonal(&DVector::from_iterator(n, w.iter().map(|x| 1.0 / x)));
            let weighted = solve(
                InverseMethod::Pinv { rcond: None },
                InverseOptions {
                    weights: Some(&w),
                    null_velocity: None,
                },
                &mut ws,
                &mut svd,
            );
            let expected =
                &winv * j.transpose() * (&j * &winv * j.transpose()).try_inverse().unwrap() * &x;
            assert!(
                (&weighted - &expected).amax() < 1e-8 * (1.0 + expected.amax()),
                "weighted"
            );
            // null space: J (q̇ − J⁺ẋ) = 0, and the added term is (I − J⁺J) z
            let z: Vec<f64> = rng.vector(n, 1.0);
            let with_null = solve(
                InverseMethod::Pinv { rcond: None },
                InverseOptions {
                    weights: None,
                    null_velocity: Some(&z),
                },
                &mut ws,
                &mut svd,
            );
            let jpinv = j.transpose() * jjt.try_inverse().unwrap();
            let projector = DMatrix::identity(n, n) - &jpinv * &j;
            let expected = &pinv + &projector * DVector::from_column_slice(&z);
            assert!((&with_null - &expected).amax() < 1e-8, "null space");
            assert!((&j * (&with_null - &pinv)).amax() < 1e-9);
            if n == 6 {
                assert!(projector.amax() < 1e-9); // a 6-joint arm has no null space
            }
        }
    }
}

#[test]
fn bad_inverse_parameters_are_errors() {
    let model = ur5();
    let (mut ws, mut svd) = (Workspace::new(&model), JacobianSvd::new(&model));
    let q = [0.1, -0.5, 0.8, 0.2, 0.3, 0.4];
    let mut qd = [0.0; 6];
    for method in [
        InverseMethod::Dls { damping: 0.0 },
        InverseMethod::Dls { damping: -1.0 },
        InverseMethod::Adaptive {
            threshold: 0.0,
            max_damping: 0.1,
        },
        InverseMethod::Adaptive {
            threshold: 0.1,
            max_damping: 0.0,
        },
        InverseMethod::Pinv { rcond: Some(-1.0) },
    ] {
        let r = joint_velocities(
            &model,
            &mut ws,
            &mut svd,
            &q,
            model.tip(),
            Reference::LocalWorldAligned,
            &Task::FULL,
            &[0.0; 6],
            &method,
            InverseOptions::default(),
            &mut qd,
        );
        assert!(
            matches!(r, Err(Error::InvalidArgument { .. })),
            "{method:?}: {r:?}"
        );
    }
    let r = joint_velocities(
        &model,
        &mut ws,
        &mut svd,
        &q,
        model.tip(),
        Reference::LocalWorldAligned,
        &Task::LINEAR,
        &[0.0; 3],
        &InverseMethod::Exact,
        InverseOptions::default(),
        &mut qd,
    );
    assert!(
        matches!(r, Err(Error::Singular(_))),
        "3 task rows, 6 joints: no exact inverse"
    );
    let w = [1.0, 1.0, 0.0, 1.0, 1.0, 1.0];
    let r = joint_velocities(
        &model,
        &mut ws,
        &mut svd,
        &q,
        model.tip(),
        Reference::LocalWorldAligned,
        &Task::FULL,
        &[0.0; 6],
        &InverseMethod::Pinv { rcond: None },
        InverseOptions {
            weights: Some(&w),
            null_velocity: None,
        },
        &mut qd,
    );
    assert!(matches!(
        r,
        Err(Error::InvalidArgument {
            argument: "weights",
            ..
        })
    ));
    let r = joint_velocities(
        &model,
        &mut ws,
        &mut svd,
        &q,
        model.tip(),
        Reference::LocalWorldAligned,
        &Task::FULL,
        &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0],
        &InverseMethod::Exact,
        InverseOptions::default(),
        &mut qd,
    );
    assert!(matches!(
        r,
        Err(Error::NonFinite {
            argument: "twist",
            index: 1
        })
    ));
}

#[test]
fn limits_scale_the_step_uniformly_and_report_it() {
    // a 2R arm with a 0.5 rad/s limit on joint 1 and a position limit close ahead on joint 2
    let model = ChainBuilder::<f64>::new()
        .joint("a", JointKind::Revolute, SE3::identity(), Vector3::z())
        .limits(JointLimits {
            velocity: 0.5,
            ..JointLimits::unbounded()
        })
        .joint(
            "b",
            JointKind::Revolute,
            SE3::from_translation(Vector3::new(1.0, 0.0, 0.0)),
            Vector3::z(),
        )
        .limits(JointLimits::position(-2.0, 1.0005))
        .frame("tip", SE3::from_translation(Vector3::new(1.0, 0.0, 0.0)))
        .build()
        .unwrap();
    let mut ws = Workspace::new(&model);
    let tip = model.frame_id("tip").unwrap();
    let q = [0.3, 1.0];
    let mut rr = ResolvedRate::new(&model, InverseMethod::Exact, 0.0);
    rr.task = Some(Task::from_rows(&[0, 1]).unwrap());
    let pose = limbkin_core::algo::kinematics::frame_placement(&model, &mut ws, &q, tip).unwrap();
    let target = RateTarget::Position {
        position: pose.translation,
        velocity: Vector3::new(-1.0, 2.0, 0.0),
    };
    rr.velocity_limits = false;
    let mut free = [0.0; 2];
    let r = rr
        .step(&model, &mut ws, &q, tip, &target, &mut free)
        .unwrap();
    assert_eq!(r.scale, 1.0);
    rr.velocity_limits = true;
    let mut limited = [0.0; 2];
    let r = rr
        .step(&model, &mut ws, &q, tip, &target, &mut limited)
        .unwrap();
    assert!(r.scale < 1.0);
    assert!(
        (limited[0].abs() - 0.5).abs() < 1e-12,
        "joint 1 at its speed limit: {limited:?}"
    );
    assert!(
        (limited[1] - free[1] * r.scale).abs() < 1e-12,
        "same direction"
    );
    // position limit 0.0005 rad ahead of joint 2 within one step of 0.01 s
    rr.position_limit_step = Some(0.01);
    let mut held = [0.0; 2];
    let r2 = rr
        .step(&model, &mut ws, &q, tip, &target, &mut held)
        .unwrap();
    if free[1] > 0.0 {
        assert!(q[1] + 0.01 * held[1] <= 1.0005 + 1e-12);
        assert!(r2.scale < r.scale);
    }
}

#[test]
fn closed_loop_pose_steps_converge_exponentially() {
    let model = ur5();
    let mut ws = Workspace::new(&model);
    let q_goal = [0.3, -1.2, 1.4, -0.6, 0.9, 0.2];
    let goal =
        limbkin_core::algo::kinematics::frame_placement(&model, &mut ws, &q_goal, model.tip())
            .unwrap();
    let mut q = vec![0.35, -1.1, 1.3, -0.5, 1.0, 0.3];
    let gain = 5.0;
    let dt = 1e-3;
    let mut rr = ResolvedRate::new(&model, InverseMethod::Pinv { rcond: None }, gain);
    let target = RateTarget::Pose {
        pose: goal,
        twist: Motion::zero(),
    };
    let mut errors = Vec::new();
    let mut qd = [0.0; 6];
    for _ in 0..1000 {
        let r = rr
            .step(&model, &mut ws, &q, model.tip(), &target, &mut qd)
            .unwrap();
        errors.push(r.error);
        for k in 0..6 {
            q[k] += dt * qd[k];
        }
    }
    // e(t) ≈ e0 exp(-K t): after 1 s at K = 5, about e^-5 of the start
    let ratio = errors[999] / errors[0];
    assert!(
        ratio < 2.0 * (-5.0f64).exp() && ratio > 0.5 * (-5.0f64).exp(),
        "{ratio}"
    );
}

#[test]
fn arc_and_trapezoidal_paths() {
    let center = Vector3::new(0.5, 0.0, 0.0);
    let start = Vector3::new(1.0, 0.0, 0.0);
    let arc = Path::new(
        Curve::Arc {
            center,
            start,
            angle: FRAC_PI_2,
            normal: Vector3::z_axis(),
        },
        0.5,
        Profile::Trapezoidal { acceleration: 2.0 },
    )
    .unwrap();
    let l = 0.5 * FRAC_PI_2;
    assert!((arc.length() - l).abs() < 1e-15);
    // t = L/v + v/a
    assert!((arc.duration() - (l / 0.5 + 0.5 / 2.0)).abs() < 1e-15);
    let end = arc.sample(arc.duration());
    assert!(
        (end.position - Vector3::new(0.5, 0.5, 0.0)).norm() < 1e-12 && end.velocity.norm() == 0.0
    );
    // the velocity is the derivative of the position, and tangent to the circle
    for t in [0.05, 0.3, 0.7, arc.duration() - 0.05] {
        let h = 1e-6;
        let fd = (arc.sample(t + h).position - arc.sample(t - h).position) / (2.0 * h);
        assert!((fd - arc.sample(t).velocity).norm() < 1e-6);
        let s = arc.sample(t);
        assert!(((s.position - center).norm() - 0.5).abs() < 1e-12);
        assert!((s.position - center).dot(&s.velocity).abs() < 1e-12);
    }
    // a turn the other way
    let back = Path::new(
        Curve::Arc {
            center,
            start,
            angle: -FRAC_PI_2,
            normal: Vector3::z_axis(),
        },
        1.0,
        Profile::Constant,
    )
    .unwrap();
    assert!((back.sample(back.duration()).position - Vector3::new(0.5, -0.5, 0.0)).norm() < 1e-12);
    // a short trapezoid is a triangle
    let tri = Path::new(
        Curve::Line {
            start: Vector3::<f64>::zeros(),
            end: Vector3::x(),
        },
        10.0,
        Profile::Trapezoidal { acceleration: 1.0 },
    )
    .unwrap();
    assert!((tri.duration() - 2.0).abs() < 1e-15);
    assert!((tri.sample(1.0).velocity.x - 1.0).abs() < 1e-15);
    // bad paths
    assert!(Path::line(Vector3::zeros(), Vector3::x(), 0.0).is_err());
    assert!(Path::new(
        Curve::Waypoints(&[Vector3::zeros()]),
        1.0,
        Profile::Constant
    )
    .is_err());
    assert!(Path::new(
        Curve::Arc {
            center,
            start: center,
            angle: 1.0,
            normal: Vector3::z_axis()
        },
        1.0,
        Profile::Constant
    )
    .is_err());
    let _ = axis_angle_to_matrix(&Vector3::z(), 0.0);
}
