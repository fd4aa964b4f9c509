//! The lecture's dynamics examples, and simulation accuracy.

use crate::common::{puma560, Rng};
use limbkin_core::algo::coriolis::{coriolis_matrix, lagrange_torques};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::energy::{kinetic_energy, potential_energy};
use limbkin_core::algo::rnea::{gravity_torques, rnea};
use limbkin_core::algo::simulate::{
    simulate, ComputedTorque, Integrator, PdController, Trajectory,
};
use limbkin_core::{ChainBuilder, Inertia, JointKind, Model, Workspace, SE3};
use nalgebra::{DVector, Matrix2, Matrix3, Vector2, Vector3};

const G: f64 = 9.81;

/// Owned buffers for a simulation of `steps` steps.
struct Run {
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

impl Run {
    fn new(steps: usize, n: usize) -> Self {
        let s = steps + 1;
        Self {
            t: vec![0.0; s],
            q: vec![0.0; s * n],
            qd: vec![0.0; s * n],
            qdd: vec![0.0; s * n],
            tau: vec![0.0; s * n],
        }
    }
    fn out(&mut self) -> Trajectory<'_, f64> {
        Trajectory {
            t: &mut self.t,
            q: &mut self.q,
            qd: &mut self.qd,
            qdd: &mut self.qdd,
            tau: &mut self.tau,
        }
    }
}

fn zero_torque(_: f64, _: &[f64], _: &[f64], tau: &mut [f64]) -> limbkin_core::Result<()> {
    tau.fill(0.0);
    Ok(())
}

/// m ẍ + b ẋ + k x = F(t): a prismatic joint along x with a mass, a damper and a spring.
fn mass_spring_damper(m: f64, b: f64, k: f64) -> Model<f64> {
    ChainBuilder::new()
        .joint("x", JointKind::Prismatic, SE3::identity(), Vector3::x())
        .dynamics(b, 0.0)
        .spring(k, 0.0)
        .body(
            "mass",
            Inertia::new(m, Vector3::zeros(), Matrix3::identity() * 0.01),
        )
        .build()
        .unwrap()
}

#[test]
fn mass_spring_damper_step_response_matches_the_analytic_solution() {
    let (m, k, force): (f64, f64, f64) = (2.0, 50.0, 10.0);
    let wn = (k / m).sqrt();
    let x_ss = force / k;
    for zeta in [0.2f64, 1.0, 2.5] {
        let b = 2.0 * zeta * (k * m).sqrt();
        let model = mass_spring_damper(m, b, k);
        let mut ws = Workspace::new(&model);
        let (dt, steps) = (1e-3, 3000);
        let mut run = Run::new(steps, 1);
        let step_input = |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
            tau[0] = force;
            Ok(())
        };
        simulate(
            &model,
            &mut ws,
            &[0.0],
            &[0.0],
            dt,
            steps,
            Integrator::Rk4,
            step_input,
            run.out(),
        )
        .unwrap();
        for (i, &t) in run.t.iter().enumerate() {
            let x = if zeta < 1.0 {
                let wd = wn * (1.0 - zeta * zeta).sqrt();
                x_ss * (1.0
                    - (-zeta * wn * t).exp()
                        * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()))
            } else if zeta == 1.0 {
                x_ss * (1.0 - (-wn * t).exp() * (1.0 + wn * t))
            } else {
                let s = (zeta * zeta - 1.0).sqrt();
                let (r1, r2) = (-wn * (zeta - s), -wn * (zeta + s));
                x_ss * (1.0 - (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r2 - r1))
            };
            assert!(
                (run.q[i] - x).abs() < 1e-6,
                "zeta {zeta}, t {t}: {} vs {x}",
                run.q[i]
            );
            // the recorded acceleration satisfies m ẍ + b ẋ + k x = F
            assert!((m * run.qdd[i] + b * run.qd[i] + k * run.q[i] - force).abs() < 1e-9);
        }
    }
}

/// A uniform rod, mass m, length l, pivot at one end; θ from the upward vertical (about y).
fn inverted_pendulum(m: f64, l: f64) -> Model<f64> {
    let i_cg = Matrix3::from_diagonal(&Vector3::new(m * l * l / 12.0, m * l * l / 12.0, 0.0));
    ChainBuilder::new()
        .joint("theta", JointKind::Revolute, SE3::identity(), Vector3::y())
        .body(
            "rod",
            Inertia::new(m, Vector3::new(0.0, 0.0, l / 2.0), i_cg),
        )
        .build()
        .unwrap()
}

#[test]
fn inverted_pendulum_newton_euler_and_lagrange_agree_with_the_slides() {
    let (m, l) = (3.0, 0.8);
    let i0 = m * l * l / 3.0;
    let model = inverted_pendulum(m, l);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(31);
    for _ in 0..50 {
        let (th, thd, thdd) = (
            rng.uniform(-3.0, 3.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-5.0, 5.0),
        );
        // -T_A = I0 θ̈ − m g (l/2) sin θ: the joint torque τ = -T_A
        let expected = i0 * thdd - m * G * (l / 2.0) * th.sin();
        let tau = rnea(&model, &mut ws, &[th], &[thd], &[thdd], &[]).unwrap()[0];
        assert!((tau - expected).abs() < 1e-12);
        // Lagrange: T = ½ I0 θ̇², V = m g (l/2) cos θ
        assert!(
            (kinetic_energy(&model, &mut ws, &[th], &[thd]).unwrap() - 0.5 * i0 * thd * thd).abs()
                < 1e-12
        );
        assert!(
            (potential_energy(&model, &mut ws, &[th]).unwrap() - m * G * (l / 2.0) * th.cos())
                .abs()
                < 1e-12
        );
        assert!(
            (lagrange_torques(&model, &mut ws, &[th], &[thd], &[thdd]).unwrap()[0] - expected)
                .abs()
                < 1e-12
        );
    }
}

#[test]
fn inverted_pendulum_free_fall_matches_a_high_accuracy_solution() {
    let (m, l) = (1.0, 1.0);
    let model = inverted_pendulum(m, l);
    let mut ws = Workspace::new(&model);
    let (dt, steps) = (1e-3, 1000);
    let mut run = Run::new(steps, 1);
    simulate(
        &model,
        &mut ws,
        &[0.1],
        &[0.0],
        dt,
        steps,
        Integrator::Rk4,
        zero_torque,
        run.out(),
    )
    .unwrap();
    // reference: θ̈ = (3 g / 2 l) sin θ by RK4 with a step 100 times smaller, written out here
    let f = |th: f64| 1.5 * G / l * th.sin();
    let (mut th, mut w, h) = (0.1f64, 0.0f64, 1e-5);
    for i in 0..=steps * 100 {
        if i % 100 == 0 {
            let k = i / 100;
            assert!(
                (run.q[k] - th).abs() < 1e-8,
                "t = {}: {} vs {th}",
                run.t[k],
                run.q[k]
            );
        }
        let (k1t, k1w) = (w, f(th));
        let (k2t, k2w) = (w + 0.5 * h * k1w, f(th + 0.5 * h * k1t));
        let (k3t, k3w) = (w + 0.5 * h * k2w, f(th + 0.5 * h * k2t));
        let (k4t, k4w) = (w + h * k3w, f(th + h * k3t));
        th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
        w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
    assert!(run.q[steps] > 1.0, "the pendulum has fallen");
}

#[test]
fn two_link_planar_arm_matches_the_textbook_closed_form() {
    let (m1, m2, l1, lc1, lc2, i1, i2) = (1.5, 0.8, 0.6, 0.3, 0.25, 0.05, 0.02);
    let model = ChainBuilder::new()
        .joint("q1", JointKind::Revolute, SE3::identity(), Vector3::z())
        .body(
            "link1",
            Inertia::new(
                m1,
                Vector3::new(lc1, 0.0, 0.0),
                Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, i1)),
            ),
        )
        .joint(
            "q2",
            JointKind::Revolute,
            SE3::from_translation(Vector3::new(l1, 0.0, 0.0)),
            Vector3::z(),
        )
        .body(
            "link2",
            Inertia::new(
                m2,
                Vector3::new(lc2, 0.0, 0.0),
                Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, i2)),
            ),
        )
        .gravity(Vector3::new(0.0, -G, 0.0))
        .build()
        .unwrap();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(32);
    for _ in 0..50 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let qd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let (c1, c2, c12, s2) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos(), q[1].sin());
        // Spong, Hutchinson & Vidyasagar 2006, eqs. 7.83–7.87
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let h = -m2 * l1 * lc2 * s2;
        let c = Matrix2::new(h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0);
        let g = Vector2::new(
            (m1 * lc1 + m2 * l1) * G * c1 + m2 * lc2 * G * c12,
            m2 * lc2 * G * c12,
        );
        let mm = crba(&model, &mut ws, &q).unwrap().clone();
        assert!(
            (mm - nalgebra::DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22])).amax() < 1e-12
        );
        let cc = coriolis_matrix(&model, &mut ws, &q, &qd).unwrap().clone();
        assert!(
            (cc - nalgebra::DMatrix::from_row_slice(
                2,
                2,
                &[c[(0, 0)], c[(0, 1)], c[(1, 0)], c[(1, 1)]]
            ))
            .amax()
                < 1e-12
        );
        let gg = gravity_torques(&model, &mut ws, &q).unwrap();
        assert!((gg[0] - g[0]).abs() < 1e-12 && (gg[1] - g[1]).abs() < 1e-12);
    }
}

#[test]
fn rk4_conserves_energy_on_a_six_joint_arm() {
    let model = puma560();
    assert_eq!(model.dof(), 6);
    assert!(model
        .joints()
        .iter()
        .all(|j| j.damping == 0.0 && j.friction == 0.0 && j.stiffness == 0.0));
    let mut ws = Workspace::new(&model);
    let (q0, qd0) = (
        [0.1, -0.5, 0.4, 0.2, -0.3, 0.6],
        [0.8, -0.5, 1.0, 1.5, -1.0, 2.0],
    );
    let (dt, steps) = (1e-3, 10_000);
    let mut run = Run::new(steps, 6);
    simulate(
        &model,
        &mut ws,
        &q0,
        &qd0,
        dt,
        steps,
        Integrator::Rk4,
        zero_torque,
        run.out(),
    )
    .unwrap();
    let energy = |ws: &mut Workspace<f64>, k: usize| {
        let (q, qd) = (&run.q[6 * k..6 * k + 6], &run.qd[6 * k..6 * k + 6]);
        kinetic_energy(&model, ws, q, qd).unwrap() + potential_energy(&model, ws, q).unwrap()
    };
    let e_kin0 = kinetic_energy(&model, &mut ws, &q0, &qd0).unwrap();
    let e0 = energy(&mut ws, 0);
    let drift = (0..=steps)
        .step_by(100)
        .map(|k| (energy(&mut ws, k) - e0).abs())
        .fold(0.0, f64::max);
    assert!(
        drift / e_kin0 < 1e-7,
        "relative energy drift {:e}",
        drift / e_kin0
    );
    assert!((run.t[steps] - 10.0).abs() < 1e-9);
}

/// Free response of m ẍ + b ẋ + k x = 0 from x(0) = x0, ẋ(0) = 0 (underdamped).
fn free_response(m: f64, b: f64, k: f64, x0: f64, t: f64) -> (f64, f64) {
    let (sigma, wd) = (b / (2.0 * m), (k / m - (b / (2.0 * m)).powi(2)).sqrt());
    let e = (-sigma * t).exp();
    let x = x0 * e * ((wd * t).cos() + sigma / wd * (wd * t).sin());
    let v = -x0 * e * (sigma * sigma / wd + wd) * (wd * t).sin();
    (x, v)
}

#[test]
fn damping_dissipates_and_semi_implicit_euler_runs() {
    let (m, b, k, x0) = (1.0, 0.5, 20.0, 0.3);
    let model = mass_spring_damper(m, b, k);
    let mut ws = Workspace::new(&model);
    let run_with = |ws: &mut Workspace<f64>, integrator, dt: f64, steps: usize| {
        let mut run = Run::new(steps, 1);
        simulate(
            &model,
            ws,
            &[x0],
            &[0.0],
            dt,
            steps,
            integrator,
            zero_torque,
            run.out(),
        )
        .unwrap();
        run
    };
    // semi-implicit Euler is first order: its error against the analytic solution halves
    // with the step (a wrong sign or factor of the damper or spring would not converge)
    let error = |run: &Run, steps: usize| {
        (0..=steps)
            .map(|i| (run.q[i] - free_response(m, b, k, x0, run.t[i]).0).abs())
            .fold(0.0, f64::max)
    };
    let coarse = run_with(&mut ws, Integrator::SemiImplicitEuler, 2e-3, 2500);
    let fine = run_with(&mut ws, Integrator::SemiImplicitEuler, 1e-3, 5000);
    let (e_coarse, e_fine) = (error(&coarse, 2500), error(&fine, 5000));
    assert!(e_fine < 5e-3 * x0, "semi-implicit Euler error {e_fine:e}");
    let order = (e_coarse / e_fine).log2();
    assert!(
        (order - 1.0).abs() < 0.2,
        "observed order {order} ({e_coarse:e} → {e_fine:e})"
    );
    // RK4 follows the analytic solution closely, positions and velocities
    let rk4 = run_with(&mut ws, Integrator::Rk4, 1e-3, 5000);
    for i in (0..=5000).step_by(50) {
        let (x, v) = free_response(m, b, k, x0, rk4.t[i]);
        assert!(
            (rk4.q[i] - x).abs() < 1e-9 && (rk4.qd[i] - v).abs() < 1e-8,
            "t = {}",
            rk4.t[i]
        );
    }
    // the energy lost equals the work of the damper, ∫ b ẋ² dt (trapezoid on RK4 samples)
    let energy = |r: &Run, i: usize| 0.5 * m * r.qd[i] * r.qd[i] + 0.5 * k * r.q[i] * r.q[i];
    let dissipated: f64 = (0..5000)
        .map(|i| 0.5e-3 * b * (rk4.qd[i].powi(2) + rk4.qd[i + 1].powi(2)))
        .sum();
    let lost = energy(&rk4, 0) - energy(&rk4, 5000);
    assert!(
        lost > 0.9 * energy(&rk4, 0),
        "5 s at ζ = 0.056 removes most energy"
    );
    assert!(
        (lost - dissipated).abs() < 1e-6 * energy(&rk4, 0),
        "{lost} vs {dissipated}"
    );
}

#[test]
fn pd_and_computed_torque_controllers_reach_the_set_point() {
    let model = puma560();
    let n = 6;
    let q_ref = DVector::from_column_slice(&[0.3, -0.2, 0.5, 0.1, 0.2, -0.4]);
    let pd = PdController {
        kp: DVector::from_element(n, 100.0),
        kd: DVector::from_element(n, 20.0),
        q_ref: q_ref.clone(),
        qd_ref: DVector::zeros(n),
    };
    let mut ws = Workspace::new(&model);
    let steps = 3000;

    // computed torque: q̈ = kp e + kd ė exactly, so e(t) follows the closed-loop ODE
    // ë + 20 ė + 100 e = 0 (critically damped, ω = 10): e(t) = e0 (1 + 10 t) e^(−10 t)
    let mut ct = ComputedTorque::new(&model, pd.clone(), DVector::zeros(n));
    let mut run = Run::new(steps, n);
    let controller = |_: f64, q: &[f64], qd: &[f64], tau: &mut [f64]| ct.torque(&model, q, qd, tau);
    simulate(
        &model,
        &mut ws,
        &[0.0; 6],
        &[0.0; 6],
        1e-3,
        steps,
        Integrator::Rk4,
        controller,
        run.out(),
    )
    .unwrap();
    for k in [100, 500, 1000, 3000] {
        let t = run.t[k];
        for i in 0..n {
            let e = (q_ref[i] - 0.0) * (1.0 + 10.0 * t) * (-10.0 * t).exp();
            let got = q_ref[i] - run.q[k * n + i];
            assert!(
                (got - e).abs() < 1e-8,
                "CT joint {i} at t = {t}: e = {got}, want {e}"
            );
        }
    }
    // the recorded torques are the controller's
    let mut check = ComputedTorque::new(&model, pd.clone(), DVector::zeros(n));
    let mut tau = [0.0; 6];
    check
        .torque(&model, &run.q[n..2 * n], &run.qd[n..2 * n], &mut tau)
        .unwrap();
    assert_eq!(&tau[..], &run.tau[n..2 * n]);

    // PD without gravity compensation: settles where kp (q_ref − q) = g(q), q̇ = 0 (a wrong
    // sign of kp or kd would diverge or settle elsewhere). Gains scaled by M's diagonal at
    // q_ref (ω ≈ 10 rad/s per joint): the same 100 / 20 on the PUMA's light wrist would be
    // far too stiff for 1 ms steps.
    let m_ref = crba(&model, &mut ws, q_ref.as_slice()).unwrap().diagonal();
    let pd_controller = PdController {
        kp: m_ref.map(|m| 100.0 * m),
        kd: m_ref.map(|m| 20.0 * m),
        ..pd.clone()
    };
    let kp = pd_controller.kp.clone();
    let mut pd_run = Run::new(6_000, n);
    let control = |_: f64, q: &[f64], qd: &[f64], tau: &mut [f64]| {
        pd_controller.torque(q, qd, tau);
        Ok(())
    };
    simulate(
        &model,
        &mut ws,
        &[0.0; 6],
        &[0.0; 6],
        1e-3,
        6_000,
        Integrator::Rk4,
        control,
        pd_run.out(),
    )
    .unwrap();
    let q_end = &pd_run.q[6_000 * n..];
    let qd_end = &pd_run.qd[6_000 * n..];
    let g = gravity_torques(&model, &mut ws, q_end).unwrap().clone();
    for i in 0..n {
        let spring = kp[i] * (q_ref[i] - q_end[i]);
        assert!(
            (spring - g[i]).abs() < 1e-6,
            "joint {i}: kp e = {spring}, g = {}",
            g[i]
        );
        assert!(
            qd_end[i].abs() < 1e-6,
            "joint {i} still moving: {}",
            qd_end[i]
        );
    }
    // and the steady-state error is real (gravity pulls joints 2 and 3 off the set point)
    assert!((q_end[1] - q_ref[1]).abs() > 1e-3, "{q_end:?}");
}
