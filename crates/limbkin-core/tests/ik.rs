//! Inverse kinematics on real arms: success rate, results checked by forward kinematics
//! and limits, every option, failures reported, reproducible seeds.

use crate::common::{panda, ur5, Rng};
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::control::ik::{IkConfig, IkDamping, IkSolver, IkTask};
use limbkin_core::spatial::rotation::log3;
use limbkin_core::{Model, Workspace, SE3};
use nalgebra::Vector3;

fn within_limits(model: &Model<f64>, q: &[f64]) -> bool {
    q.iter()
        .zip(model.joints())
        .all(|(x, j)| *x >= j.limits.lower && *x <= j.limits.upper)
}

fn errors(model: &Model<f64>, q: &[f64], target: &SE3<f64>) -> (f64, f64) {
    let mut ws = Workspace::new(model);
    let pose = frame_placement(model, &mut ws, q, model.tip()).unwrap();
    (
        (pose.translation - target.translation).norm(),
        log3(&(target.rotation * pose.rotation.transpose())).norm(),
    )
}

#[test]
fn ik_reaches_random_reachable_poses_on_ur5_and_panda() {
    for (model, targets) in [(ur5(), 200), (panda(), 200)] {
        let mut rng = Rng::new(21);
        let mut ws = Workspace::new(&model);
        let mut ik = IkSolver::new(
            &model,
            IkConfig {
                seed: 5,
                ..IkConfig::default()
            },
        );
        let mut q = vec![0.0; model.dof()];
        let mut ok = 0;
        for _ in 0..targets {
            let goal = rng.configuration(&model);
            let target = frame_placement(&model, &mut ws, &goal, model.tip()).unwrap();
            let start = rng.configuration(&model);
            let report = ik
                .solve(&model, &target, model.tip(), &start, &mut q)
                .unwrap();
            assert!(
                within_limits(&model, &q),
                "the returned q lies within the limits"
            );
            let (ep, eo) = errors(&model, &q, &target);
            assert!(
                (ep - report.position_error).abs() < 1e-12
                    && (eo - report.orientation_error).abs() < 1e-12
            );
            if report.converged {
                ok += 1;
                assert!(ep <= 1e-9 && eo <= 1e-9, "{ep} {eo}");
            }
        }
        assert!(
            ok as f64 >= 0.995 * targets as f64,
            "{}: {ok}/{targets}",
            model.name()
        );
    }
}

#[test]
fn ik_options_position_orientation_chan_and_no_limits() {
    let model = ur5();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(8);
    let goal = rng.configuration(&model);
    let target = frame_placement(&model, &mut ws, &goal, model.tip()).unwrap();
    let mut q = vec![0.0; 6];
    let start = vec![0.1; 6];
    for (task, damping, respect_limits) in [
        (IkTask::Position, IkDamping::Sugihara { w_n: 1e-3 }, true),
        (IkTask::Orientation, IkDamping::Sugihara { w_n: 1e-3 }, true),
        (IkTask::Pose, IkDamping::Chan { lambda0: 1.0 }, true),
        (IkTask::Pose, IkDamping::Sugihara { w_n: 0.0 }, false),
    ] {
        let config = IkConfig {
            task,
            damping,
            respect_limits,
            ..IkConfig::default()
        };
        let mut ik = IkSolver::new(&model, config);
        let report = ik
            .solve(&model, &target, model.tip(), &start, &mut q)
            .unwrap();
        assert!(report.converged, "{task:?} {damping:?}");
        let (ep, eo) = errors(&model, &q, &target);
        match task {
            IkTask::Position => assert!(ep < 1e-9 && eo > 1e-6, "orientation left free"),
            IkTask::Orientation => assert!(eo < 1e-9 && ep > 1e-6, "position left free"),
            IkTask::Pose => assert!(ep < 1e-9 && eo < 1e-9),
        }
    }
}

#[test]
fn ik_failures_are_reported_and_seeds_reproduce() {
    let model = panda();
    let mut q = vec![0.0; 7];
    let far = SE3::from_translation(Vector3::new(3.0, 0.0, 0.5)); // out of reach
    let config = IkConfig {
        restarts: 3,
        max_iterations: 50,
        ..IkConfig::default()
    };
    let mut ik = IkSolver::new(&model, config);
    let report = ik
        .solve(&model, &far, model.tip(), &[0.0; 7], &mut q)
        .unwrap();
    assert!(!report.converged && report.restarts == 3 && report.position_error > 1.0);
    assert!(report.iterations > 0 && report.iterations <= 4 * 50);
    assert!(within_limits(&model, &q));
    // the same seed gives the same bits
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(1);
    let target = frame_placement(&model, &mut ws, &rng.configuration(&model), model.tip()).unwrap();
    let start = rng.configuration(&model);
    let (mut a, mut b) = (vec![0.0; 7], vec![0.0; 7]);
    let mut ik1 = IkSolver::new(
        &model,
        IkConfig {
            seed: 99,
            ..IkConfig::default()
        },
    );
    let mut ik2 = IkSolver::new(
        &model,
        IkConfig {
            seed: 99,
            ..IkConfig::default()
        },
    );
    ik1.solve(&model, &target, model.tip(), &start, &mut a)
        .unwrap();
    ik2.solve(&model, &far, model.tip(), &start, &mut b)
        .unwrap(); // a solver is reusable
    ik2.solve(&model, &target, model.tip(), &start, &mut b)
        .unwrap();
    assert_eq!(
        a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    // bad options
    for bad in [
        IkConfig {
            tol_position: 0.0,
            ..IkConfig::default()
        },
        IkConfig {
            damping: IkDamping::Chan { lambda0: -1.0 },
            ..IkConfig::default()
        },
        IkConfig {
            damping: IkDamping::Sugihara { w_n: f64::NAN },
            ..IkConfig::default()
        },
    ] {
        let mut ik = IkSolver::new(&model, bad);
        assert!(ik
            .solve(&model, &target, model.tip(), &start, &mut b)
            .is_err());
    }
    assert!(ik1
        .solve(&model, &target, model.tip(), &start[..3], &mut b)
        .is_err());
}
