//! Criterion: the Jacobian put to work — singularity analysis (SVD), the inverses, a
//! resolved-rate step and inverse kinematics (UR5, Panda, a 7-joint DH arm), f64 and f32
//! (IK to 1e-9 in f64, 1e-4 in f32).

use criterion::{criterion_group, criterion_main, Criterion};
use limbkin_benches::{ik_targets, models, state_in};
use limbkin_core::analysis::singularity::{singularity, JacobianSvd};
use limbkin_core::analysis::task::Task;
use limbkin_core::control::ik::{IkConfig, IkSolver};
use limbkin_core::control::inverse::{joint_velocities, InverseMethod, InverseOptions};
use limbkin_core::control::resolved_rate::{RateTarget, ResolvedRate};
use limbkin_core::{Model, Motion, Real, Reference, Workspace};
use std::hint::black_box;

fn control(c: &mut Criterion) {
    for (name, model) in models() {
        let targets = ik_targets(&model, 1000, 7);
        control_in(c, name, &model, &targets, 1e-9);
        let targets32: Vec<_> = targets
            .iter()
            .map(|(t, s)| {
                (
                    t.cast::<f32>(),
                    s.iter().map(|x| *x as f32).collect::<Vec<f32>>(),
                )
            })
            .collect();
        control_in(
            c,
            &format!("{name}/f32"),
            &model.cast::<f32>(),
            &targets32,
            1e-4,
        );
    }
}

fn control_in<T: Real>(
    c: &mut Criterion,
    name: &str,
    model: &Model<T>,
    targets: &[(limbkin_core::SE3<T>, Vec<T>)],
    tol: f64,
) {
    {
        let model = model.clone();
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut svd = JacobianSvd::new(&model);
        let q: Vec<T> = state_in(n, 1);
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
        let twist: Vec<T> = [0.1, -0.2, 0.05, 0.0, 0.1, 0.0]
            .iter()
            .map(|x| nalgebra::convert(*x))
            .collect();
        let mut qd = vec![T::zero(); n];
        let c05: T = nalgebra::convert(0.05);
        for (label, method) in [
            ("pinv", InverseMethod::Pinv { rcond: None }),
            ("dls", InverseMethod::Dls { damping: c05 }),
            (
                "adaptive",
                InverseMethod::Adaptive {
                    threshold: c05,
                    max_damping: c05,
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
            &state_in::<T>(n, 5),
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
                threshold: c05,
                max_damping: c05,
            },
            T::one(),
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
        let config = IkConfig {
            tol_position: nalgebra::convert(tol),
            tol_orientation: nalgebra::convert(tol),
            ..IkConfig::default()
        };
        let mut ik = IkSolver::new(&model, config);
        let mut out = vec![T::zero(); n];
        let mut k = 0;
        c.bench_function(&format!("{name}/ik_pose_{tol:e}"), |b| {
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
