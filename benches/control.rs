//! Criterion: the Jacobian put to work — singularity analysis (SVD), the inverses, a
//! resolved-rate step and inverse kinematics (UR5, Panda).

use criterion::{criterion_group, criterion_main, Criterion};
use limbkin_benches::{ik_targets, models, state};
use limbkin_core::analysis::singularity::{singularity, JacobianSvd};
use limbkin_core::analysis::task::Task;
use limbkin_core::control::ik::{IkConfig, IkSolver};
use limbkin_core::control::inverse::{joint_velocities, InverseMethod, InverseOptions};
use limbkin_core::control::resolved_rate::{RateTarget, ResolvedRate};
use limbkin_core::{Motion, Reference, Workspace};
use std::hint::black_box;

fn control(c: &mut Criterion) {
    for (name, model) in models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut svd = JacobianSvd::new(&model);
        let q = state(n, 1);
        c.bench_function(&format!("{name}/singularity_svd"), |b| {
            b.iter(|| {
                singularity(
                    &model,
                    &mut ws,
                    &mut svd,
                    black_box(&q),
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &Task::FULL,
                    None,
                )
                .unwrap()
            })
        });
        let twist = [0.1, -0.2, 0.05, 0.0, 0.1, 0.0];
        let mut qd = vec![0.0; n];
        for (label, method) in [
            ("pinv", InverseMethod::Pinv { rcond: None }),
            ("dls", InverseMethod::Dls { damping: 0.05 }),
            (
                "adaptive",
                InverseMethod::Adaptive {
                    threshold: 0.05,
                    max_damping: 0.05,
                },
            ),
        ] {
            c.bench_function(&format!("{name}/joint_velocities_{label}"), |b| {
                b.iter(|| {
                    joint_velocities(
                        &model,
                        &mut ws,
                        &mut svd,
                        black_box(&q),
                        model.tip(),
                        Reference::LocalWorldAligned,
                        &Task::FULL,
                        &twist,
                        &method,
                        InverseOptions::default(),
                        &mut qd,
                    )
                    .unwrap()
                })
            });
        }
        let goal = limbkin_core::algo::kinematics::frame_placement(
            &model,
            &mut ws,
            &state(n, 5),
            model.tip(),
        )
        .unwrap();
        let target = RateTarget::Pose {
            pose: goal,
            twist: Motion::zero(),
        };
        let mut rr = ResolvedRate::new(
            &model,
            InverseMethod::Adaptive {
                threshold: 0.05,
                max_damping: 0.05,
            },
            1.0,
        );
        c.bench_function(&format!("{name}/resolved_rate_step_adaptive"), |b| {
            b.iter(|| {
                rr.step(
                    &model,
                    &mut ws,
                    black_box(&q),
                    model.tip(),
                    &target,
                    &mut qd,
                )
                .unwrap()
            })
        });
        // IK: cycle through reachable targets from random starts (mean time per solve)
        let targets = ik_targets(&model, 1000, 7);
        let mut ik = IkSolver::new(&model, IkConfig::default());
        let mut out = vec![0.0; n];
        let mut k = 0;
        c.bench_function(&format!("{name}/ik_pose_1e-9"), |b| {
            b.iter(|| {
                let (target, start) = &targets[k % targets.len()];
                k += 1;
                ik.solve(&model, target, model.tip(), start, &mut out)
                    .unwrap()
            })
        });
    }
}

criterion_group!(benches, control);
criterion_main!(benches);
