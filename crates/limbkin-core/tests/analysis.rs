//! Singularity analysis, the singularity scan, statics and force capacity, checked against
//! nalgebra's SVD, closed forms from the lecture, RNEA, and a brute-force feasibility test.

use crate::common::{panda, planar_2r, puma560, stanford, ur5, Rng};
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::algo::jacobian::frame_jacobian;
use limbkin_core::algo::kinematics::forward_kinematics;
use limbkin_core::algo::rnea::static_torques;
use limbkin_core::analysis::scan::{singularity_scan, ScanConfig, SingularityScanner};
use limbkin_core::analysis::singularity::{singularity, JacobianSvd};
use limbkin_core::analysis::statics::{force_capacity, wrench_from_torques, wrench_torques};
use limbkin_core::analysis::task::Task;
use limbkin_core::{Force, Model, Reference, Workspace};
use nalgebra::{DMatrix, Vector3};

fn jacobian(model: &Model<f64>, ws: &mut Workspace<f64>, q: &[f64], r: Reference) -> DMatrix<f64> {
    let j = frame_jacobian(model, ws, q, model.tip(), r).unwrap();
    DMatrix::from_column_slice(6, model.dof(), j.as_slice())
}

#[test]
fn singular_values_rank_manipulability_and_ellipsoids_agree_with_nalgebra() {
    let mut rng = Rng::new(11);
    for model in [ur5(), panda(), puma560()] {
        let (mut ws, mut svd) = (Workspace::new(&model), JacobianSvd::new(&model));
        for _ in 0..30 {
            let q = rng.configuration(&model);
            for task in [
                Task::FULL,
                Task::LINEAR,
                Task::ANGULAR,
                Task::from_rows(&[0, 2, 4]).unwrap(),
            ] {
                let info = singularity(
                    &model,
                    &mut ws,
                    &mut svd,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &task,
                    None,
                )
                .unwrap();
                let full = jacobian(&model, &mut ws, &q, Reference::LocalWorldAligned);
                let rows: Vec<usize> = task.rows().iter().map(|&r| r as usize).collect();
                let j = full.select_rows(rows.iter());
                let reference = j.clone().svd(false, false).singular_values;
                let ours = svd.singular_values();
                for (a, b) in ours.iter().zip(reference.iter()) {
                    assert!((a - b).abs() < 1e-12 * (1.0 + b), "{a} vs {b}");
                }
                let jjt = &j * j.transpose();
                assert!((info.manipulability - jjt.determinant().max(0.0).sqrt()).abs() < 1e-10);
                assert_eq!(
                    info.rank,
                    task.dim(),
                    "generic configurations have full rank"
                );
                assert!(
                    (info.condition - ours[0] / ours[task.dim() - 1]).abs() < 1e-9 * info.condition
                );
                // the velocity ellipsoid: J Jᵀ = U Σ² Uᵀ
                let m = task.dim();
                let mut radii = [0.0; 6];
                svd.velocity_radii(&mut radii);
                let u = svd.u().into_owned();
                let sigma2 = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                    m,
                    radii[..m].iter().map(|r| r * r),
                ));
                let rebuilt = &u * sigma2 * u.transpose();
                assert!((rebuilt - &jjt).amax() < 1e-10);
                let mut force = [0.0; 6];
                svd.force_radii(&mut force);
                for i in 0..m {
                    assert!((force[i] * radii[i] - 1.0).abs() < 1e-12);
                }
                // null motions do not move the task (Panda: one; UR5, PUMA: none)
                let v = svd.null_motions().into_owned();
                assert_eq!(v.ncols(), model.dof() - info.rank);
                assert!((&j * &v).amax() < 1e-10);
            }
            // an overridden tolerance above σ_min lowers the rank
            let info = singularity(
                &model,
                &mut ws,
                &mut svd,
                &q,
                model.tip(),
                Reference::LocalWorldAligned,
                &Task::FULL,
                None,
            )
            .unwrap();
            let tol = (svd.singular_values()[4] + svd.singular_values()[5]) / 2.0;
            let coarse = singularity(
                &model,
                &mut ws,
                &mut svd,
                &q,
                model.tip(),
                Reference::LocalWorldAligned,
                &Task::FULL,
                Some(tol),
            )
            .unwrap();
            assert_eq!((info.rank, coarse.rank, coarse.tol), (6, 5, tol));
            assert!(coarse.is_singular && !info.is_singular);
            assert_eq!(svd.lost_directions().ncols(), 1);
        }
    }
}

#[test]
fn planar_2r_singularities_as_on_the_slides() {
    let model = planar_2r(1.0, 1.0);
    let (mut ws, mut svd) = (Workspace::new(&model), JacobianSvd::new(&model));
    let xy = Task::from_rows(&[0, 1]).unwrap();
    let xya = Task::from_rows(&[0, 1, 5]).unwrap();
    let mut rng = Rng::new(2);
    for _ in 0..20 {
        let q1 = rng.uniform(-3.0, 3.0);
        // q2 = 0 (A, D): stretched; no velocity along the arm, direction ±(c1, s1)
        let info = singularity(
            &model,
            &mut ws,
            &mut svd,
            &[q1, 0.0],
            model.tip(),
            Reference::LocalWorldAligned,
            &xy,
            None,
        )
        .unwrap();
        assert!(
            info.is_singular
                && info.rank == 1
                && info.sigma_min.abs() < 1e-12
                && info.condition.is_infinite()
        );
        let lost = svd.lost_directions();
        assert!(
            (lost[(0, 0)] * q1.sin() - lost[(1, 0)] * q1.cos()).abs() < 1e-12,
            "radial"
        );
        // q2 = π (B): folded; joint 1 moves nothing, the null motion is joint 1 alone
        singularity(
            &model,
            &mut ws,
            &mut svd,
            &[q1, std::f64::consts::PI],
            model.tip(),
            Reference::LocalWorldAligned,
            &xy,
            None,
        )
        .unwrap();
        let null = svd.null_motions();
        assert_eq!(null.ncols(), 1);
        assert!((null[(0, 0)].abs() - 1.0).abs() < 1e-9 && null[(1, 0)].abs() < 1e-9);
        // elsewhere w = |det J| = l1 l2 |s2|, and with the α row the task is square
        let q2 = rng.uniform(0.1, 3.0);
        let info = singularity(
            &model,
            &mut ws,
            &mut svd,
            &[q1, q2],
            model.tip(),
            Reference::LocalWorldAligned,
            &xy,
            None,
        )
        .unwrap();
        assert!((info.manipulability - q2.sin().abs()).abs() < 1e-12);
        let info3 = singularity(
            &model,
            &mut ws,
            &mut svd,
            &[q1, q2],
            model.tip(),
            Reference::LocalWorldAligned,
            &xya,
            None,
        )
        .unwrap();
        assert_eq!(info3.shape, (3, 2));
        assert!(
            info3.is_singular && info3.manipulability == 0.0,
            "3 task rows, 2 joints"
        );
    }
}

fn scan(
    model: &Model<f64>,
    task: Task,
    joints: Option<&[usize]>,
    samples: usize,
    threshold: f64,
) -> Vec<(Vec<f64>, f64)> {
    let n = model.dof();
    let (mut ws, mut scanner) = (Workspace::new(model), SingularityScanner::new(model));
    let config = ScanConfig {
        samples,
        threshold,
        joints,
        seed: 7,
        refine: true,
        dedup_tol: 1e-3,
        frame: model.tip(),
        reference: Reference::LocalWorldAligned,
        task,
    };
    let (mut q, mut sigma) = (vec![0.0; 64 * n], vec![0.0; 64]);
    let base = vec![0.3; n];
    let found = singularity_scan(
        model,
        &mut ws,
        &mut scanner,
        &base,
        &config,
        &mut q,
        &mut sigma,
    )
    .unwrap();
    for w in sigma[..found].windows(2) {
        assert!(w[0] <= w[1], "sorted by σ_min");
    }
    (0..found)
        .map(|k| (q[k * n..(k + 1) * n].to_vec(), sigma[k]))
        .collect()
}

#[test]
fn the_scan_finds_the_planar_arm_singularities() {
    let hits = scan(
        &planar_2r(1.0, 1.0),
        Task::from_rows(&[0, 1]).unwrap(),
        None,
        2000,
        1e-6,
    );
    assert!(!hits.is_empty());
    let (mut stretched, mut folded) = (false, false);
    for (q, s) in &hits {
        assert!(*s < 1e-6 && q[1].sin().abs() < 1e-6, "q2 = kπ: {q:?}");
        stretched |= q[1].cos() > 0.0;
        folded |= q[1].cos() < 0.0;
    }
    assert!(stretched && folded, "q2 = 0 and q2 = ±π");
}

#[test]
fn the_scan_finds_the_puma_wrist_and_elbow_singularities() {
    let model = puma560();
    let hits = scan(&model, Task::FULL, None, 3000, 1e-5);
    let mut ws = Workspace::new(&model);
    // the elbow: the distance shoulder (frame link1) → wrist centre (frame link4) depends
    // on θ3 only; the arm is stretched or folded where it is stationary in θ3
    let (l1, l4) = (
        model.frame_id("link1").unwrap(),
        model.frame_id("link4").unwrap(),
    );
    let mut reach = |q: &[f64]| {
        forward_kinematics(&model, &mut ws, q).unwrap();
        (ws.frame_placement(&model, l4).translation - ws.frame_placement(&model, l1).translation)
            .norm()
    };
    let (mut wrist, mut elbow) = (0, 0);
    for (q, _) in &hits {
        if q[4].sin().abs() < 1e-6 {
            wrist += 1;
        }
        let h = 1e-6;
        let (mut up, mut down) = (q.clone(), q.clone());
        up[2] += h;
        down[2] -= h;
        if ((reach(&up) - reach(&down)) / (2.0 * h)).abs() < 1e-6 {
            elbow += 1;
        }
    }
    assert!(wrist > 0, "θ5 = 0 found: {hits:?}");
    assert!(elbow > 0, "the stretched elbow found: {hits:?}");
}

#[test]
fn the_scan_finds_the_stanford_wrist_singularity() {
    let hits = scan(&stanford(), Task::FULL, None, 2000, 1e-5);
    assert!(
        hits.iter().any(|(q, _)| q[4].sin().abs() < 1e-6),
        "θ5 = 0: {hits:?}"
    );
}

#[test]
fn wrench_torques_are_static_torques_of_the_opposite_wrench() {
    let mut rng = Rng::new(4);
    for model in [ur5(), panda(), puma560()] {
        let mut ws = Workspace::new(&model);
        for _ in 0..10 {
            let q = rng.configuration(&model);
            let w = Force::new(
                Vector3::from_vec(rng.vector(3, 5.0)),
                Vector3::from_vec(rng.vector(3, 1.0)),
            );
            for r in [
                Reference::Local,
                Reference::LocalWorldAligned,
                Reference::World,
            ] {
                for gravity in [false, true] {
                    let mut tau = vec![0.0; model.dof()];
                    wrench_torques(&model, &mut ws, &q, model.tip(), r, &w, gravity, &mut tau)
                        .unwrap();
                    // the environment pushes back with −w; static_torques = g − Jᵀ f_ext
                    let f_ext = [ExternalWrench::new(model.tip(), -w, r)];
                    let mut expected = static_torques(&model, &mut ws, &q, &f_ext).unwrap().clone();
                    if !gravity {
                        expected -=
                            limbkin_core::algo::rnea::gravity_torques(&model, &mut ws, &q).unwrap();
                    }
                    for k in 0..model.dof() {
                        assert!((tau[k] - expected[k]).abs() < 1e-10, "{r:?} {gravity}");
                    }
                }
            }
            // w = (Jᵀ)⁺ τ recovers the wrench of a 6-joint arm
            if model.dof() == 6 {
                let mut tau = vec![0.0; 6];
                wrench_torques(
                    &model,
                    &mut ws,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &w,
                    false,
                    &mut tau,
                )
                .unwrap();
                let mut svd = JacobianSvd::new(&model);
                let mut back = [0.0; 6];
                wrench_from_torques(
                    &model,
                    &mut ws,
                    &mut svd,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &Task::FULL,
                    &tau,
                    &mut back,
                )
                .unwrap();
                let want = [
                    w.linear.x,
                    w.linear.y,
                    w.linear.z,
                    w.angular.x,
                    w.angular.y,
                    w.angular.z,
                ];
                for k in 0..6 {
                    assert!((back[k] - want[k]).abs() < 1e-8 * (1.0 + want[k].abs()));
                }
            }
        }
    }
}

#[test]
fn force_capacity_is_the_edge_of_the_feasible_torque_box() {
    let mut rng = Rng::new(9);
    for model in [ur5(), panda()] {
        let mut ws = Workspace::new(&model);
        let n = model.dof();
        for _ in 0..20 {
            let q = rng.configuration(&model);
            let d = Vector3::from_vec(rng.vector(3, 1.0)).normalize();
            for gravity in [false, true] {
                let cap = force_capacity(&model, &mut ws, &q, model.tip(), &d, gravity).unwrap();
                // an independent check: the torques at α (τ = Jᵀ α d (+ g)) are within every
                // effort limit just below the capacity, and some limit is broken just above it
                let within = |alpha: f64, ws: &mut Workspace<f64>| {
                    let mut tau = vec![0.0; n];
                    let w = Force::new(d * alpha, Vector3::zeros());
                    wrench_torques(
                        &model,
                        ws,
                        &q,
                        model.tip(),
                        Reference::LocalWorldAligned,
                        &w,
                        gravity,
                        &mut tau,
                    )
                    .unwrap();
                    tau.iter()
                        .zip(model.joints())
                        .all(|(t, j)| t.abs() <= j.limits.effort * (1.0 + 1e-12))
                };
                if !cap.feasible {
                    assert!(!within(0.0, &mut ws));
                    continue;
                }
                assert!(cap.force.is_finite() && cap.force > 0.0);
                assert!(
                    within(cap.force * (1.0 - 1e-9), &mut ws),
                    "below the capacity"
                );
                assert!(
                    !within(cap.force * (1.0 + 1e-6), &mut ws),
                    "above the capacity"
                );
                let k = cap.limiting_joint.unwrap();
                let mut tau = vec![0.0; n];
                wrench_torques(
                    &model,
                    &mut ws,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &Force::new(d * cap.force, Vector3::zeros()),
                    gravity,
                    &mut tau,
                )
                .unwrap();
                assert!(
                    (tau[k].abs() - model.joints()[k].limits.effort).abs()
                        < 1e-9 * model.joints()[k].limits.effort
                );
            }
        }
    }
}
