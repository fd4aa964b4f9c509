//! Every Jacobian and J̇ against central finite differences of forward kinematics.

use crate::common::{test_models, Rng};
use limbkin_core::algo::jacobian::{
    analytic_jacobian, frame_jacobian, frame_jacobian_time_variation,
};
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::spatial::rotation::matrix_to_rpy;
use limbkin_core::{FrameId, Model, Reference, Workspace, SE3};
use nalgebra::{Matrix3, Matrix6xX, Vector3};

/// Central-difference step: truncation error ~h² and rounding ~ε/h are both ≪ 1e-7.
const FD_STEP: f64 = 1e-6;
/// Agreement required between analytic and finite-difference derivatives.
const FD_TOLERANCE: f64 = 1e-7;
const CONFIGURATIONS: usize = 100;
const REFERENCES: [Reference; 3] = [
    Reference::Local,
    Reference::World,
    Reference::LocalWorldAligned,
];

fn vee(w: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) * 0.5
}

fn pose(model: &Model<f64>, ws: &mut Workspace<f64>, q: &[f64], frame: FrameId) -> SE3<f64> {
    frame_placement(model, ws, q, frame).unwrap()
}

/// The twist produced by the pose derivative `dM` at `M`, in `reference`, from matrices only.
fn twist_from_derivative(
    m: &SE3<f64>,
    dr: &Matrix3<f64>,
    dp: &Vector3<f64>,
    reference: Reference,
) -> [f64; 6] {
    let (lin, ang) = match reference {
        // dM M⁻¹ = [[dR Rᵀ, dp - dR Rᵀ p], [0, 0]]
        Reference::World => {
            let w = dr * m.rotation.transpose();
            (dp - w * m.translation, vee(&w))
        }
        // M⁻¹ dM = [[Rᵀ dR, Rᵀ dp], [0, 0]]
        Reference::Local => (
            m.rotation.transpose() * dp,
            vee(&(m.rotation.transpose() * dr)),
        ),
        Reference::LocalWorldAligned => (*dp, vee(&(dr * m.rotation.transpose()))),
    };
    [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]
}

fn fd_jacobian(
    model: &Model<f64>,
    ws: &mut Workspace<f64>,
    q: &[f64],
    frame: FrameId,
    reference: Reference,
) -> Matrix6xX<f64> {
    let m = pose(model, ws, q, frame);
    let mut out = Matrix6xX::zeros(model.dof());
    for i in 0..model.dof() {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += FD_STEP;
        qm[i] -= FD_STEP;
        let (mp, mm) = (pose(model, ws, &qp, frame), pose(model, ws, &qm, frame));
        let dr = (mp.rotation - mm.rotation) / (2.0 * FD_STEP);
        let dp = (mp.translation - mm.translation) / (2.0 * FD_STEP);
        out.column_mut(i)
            .copy_from_slice(&twist_from_derivative(&m, &dr, &dp, reference));
    }
    out
}

/// Frames to test on a model: the tool frame and a frame in the middle of the chain.
fn frames(model: &Model<f64>) -> Vec<FrameId> {
    let middle = model
        .frames()
        .iter()
        .position(|f| f.parent == model.dof() / 2 && f.parent > 0)
        .map(FrameId);
    [Some(model.tip()), middle].into_iter().flatten().collect()
}

#[test]
fn jacobians_match_finite_differences_of_forward_kinematics() {
    for (name, model) in test_models() {
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(7);
        for _ in 0..CONFIGURATIONS {
            let q = rng.configuration(&model);
            for frame in frames(&model) {
                for reference in REFERENCES {
                    let expected = fd_jacobian(&model, &mut ws, &q, frame, reference);
                    let j = frame_jacobian(&model, &mut ws, &q, frame, reference).unwrap();
                    let err = (j - &expected).amax();
                    assert!(
                        err < FD_TOLERANCE,
                        "{name} {reference:?} frame {frame:?}: error {err:e}"
                    );
                    assert!(j.amax() > 0.1, "{name}: a Jacobian of zeros passes nothing");
                }
            }
        }
    }
}

#[test]
fn jacobian_time_derivatives_match_finite_differences() {
    for (name, model) in test_models() {
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(11);
        for _ in 0..CONFIGURATIONS {
            let q = rng.configuration(&model);
            let qd = rng.vector(model.dof(), 2.0);
            for frame in frames(&model) {
                for reference in REFERENCES {
                    // J̇ = d/dt J(q(t)) = (J(q + h q̇) - J(q - h q̇)) / 2h
                    let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + FD_STEP * b).collect();
                    let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - FD_STEP * b).collect();
                    let jp = frame_jacobian(&model, &mut ws, &qp, frame, reference)
                        .unwrap()
                        .clone();
                    let jm = frame_jacobian(&model, &mut ws, &qm, frame, reference)
                        .unwrap()
                        .clone();
                    let expected = (jp - jm) / (2.0 * FD_STEP);
                    let jd =
                        frame_jacobian_time_variation(&model, &mut ws, &q, &qd, frame, reference)
                            .unwrap();
                    let err = (jd - &expected).amax();
                    assert!(
                        err < FD_TOLERANCE,
                        "{name} {reference:?} frame {frame:?}: J̇ error {err:e}"
                    );
                    // J̇ also leaves the Jacobian itself in the workspace
                    let j_again = ws.jac.jacobian.clone();
                    let j = frame_jacobian(&model, &mut ws, &q, frame, reference).unwrap();
                    assert!((j - j_again).amax() < 1e-15);
                }
            }
        }
    }
}

#[test]
fn analytic_jacobian_matches_finite_differences_of_rpy() {
    for (name, model) in test_models() {
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(13);
        let tip = model.tip();
        let mut tested = 0;
        while tested < CONFIGURATIONS {
            let q = rng.configuration(&model);
            let (_, pitch, _) = matrix_to_rpy(&pose(&model, &mut ws, &q, tip).rotation);
            if pitch.cos().abs() < 0.05 {
                continue; // near the representation's singularity FD of the angles is ill-conditioned
            }
            tested += 1;
            let ja = analytic_jacobian(&model, &mut ws, &q, tip).unwrap().clone();
            for i in 0..model.dof() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[i] += FD_STEP;
                qm[i] -= FD_STEP;
                let (mp, mm) = (
                    pose(&model, &mut ws, &qp, tip),
                    pose(&model, &mut ws, &qm, tip),
                );
                let (a, b) = (matrix_to_rpy(&mp.rotation), matrix_to_rpy(&mm.rotation));
                let wrap = |d: f64| {
                    (d + core::f64::consts::PI).rem_euclid(2.0 * core::f64::consts::PI)
                        - core::f64::consts::PI
                };
                let d_angles = [wrap(a.0 - b.0), wrap(a.1 - b.1), wrap(a.2 - b.2)]
                    .map(|d| d / (2.0 * FD_STEP));
                let dp = (mp.translation - mm.translation) / (2.0 * FD_STEP);
                let expected = [dp.x, dp.y, dp.z, d_angles[0], d_angles[1], d_angles[2]];
                for r in 0..6 {
                    let err = (ja[(r, i)] - expected[r]).abs();
                    assert!(
                        err < 1e-6 * (1.0 + expected[r].abs()),
                        "{name}: analytic J[{r},{i}] error {err:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn analytic_jacobian_reports_the_rpy_singularity() {
    use limbkin_core::{ChainBuilder, Error, JointKind};
    // a joint about y turns the tip's pitch: at q = π/2 the rpy rates are singular
    let model = ChainBuilder::<f64>::new()
        .joint("pitch", JointKind::Revolute, SE3::identity(), Vector3::y())
        .build()
        .unwrap();
    let mut ws = Workspace::new(&model);
    assert_eq!(
        analytic_jacobian(
            &model,
            &mut ws,
            &[core::f64::consts::FRAC_PI_2],
            model.tip()
        )
        .unwrap_err(),
        Error::Singular("roll-pitch-yaw rates at pitch = ±90°")
    );
    assert!(analytic_jacobian(&model, &mut ws, &[0.3], model.tip()).is_ok());
}

#[test]
fn frame_velocity_is_the_rate_of_the_pose_along_the_motion() {
    // independent of J: d/dt M(q + t q̇) at t = 0 by central differences of the pose, then
    // the twist of that derivative in each reference (matrices only)
    use limbkin_core::algo::jacobian::frame_velocity;
    for (name, model) in test_models() {
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(13);
        let frames = [model.tip(), FrameId(model.frames().len() / 2)];
        for _ in 0..20 {
            let q = rng.configuration(&model);
            let qd = rng.vector(model.dof(), 2.0);
            let at = |t: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + t * b).collect() };
            for &frame in &frames {
                let m = pose(&model, &mut ws, &q, frame);
                let (plus, minus) = (
                    pose(&model, &mut ws, &at(FD_STEP), frame),
                    pose(&model, &mut ws, &at(-FD_STEP), frame),
                );
                let dr = (plus.rotation - minus.rotation) / (2.0 * FD_STEP);
                let dp = (plus.translation - minus.translation) / (2.0 * FD_STEP);
                for reference in REFERENCES {
                    let want = twist_from_derivative(&m, &dr, &dp, reference);
                    let v = frame_velocity(&model, &mut ws, &q, &qd, frame, reference).unwrap();
                    let got = v.to_vector();
                    for k in 0..6 {
                        assert!(
                            (got[k] - want[k]).abs() < FD_TOLERANCE * 10.0,
                            "{name} {frame:?} {reference:?} row {k}: {} vs {}",
                            got[k],
                            want[k]
                        );
                    }
                }
            }
        }
    }
}
