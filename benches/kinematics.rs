//! Criterion benchmarks: forward kinematics, the tip Jacobian (also row-major) and J̇ (UR5, Panda, a 7-joint
//! DH arm), f64 and f32.

use criterion::{criterion_group, criterion_main, Criterion};
use limbkin_benches::{models, state_in};
use limbkin_core::algo::jacobian::{
    frame_jacobian, frame_jacobian_row_major, frame_jacobian_time_variation,
};
use limbkin_core::algo::kinematics::{forward_kinematics, frame_placement};
use limbkin_core::{Model, Real, Reference, Workspace};
use std::hint::black_box;

fn kinematics(c: &mut Criterion) {
    for (name, model) in models() {
        kinematics_in(c, name, &model);
        kinematics_in(c, &format!("{name}/f32"), &model.cast::<f32>());
    }
}

fn kinematics_in<T: Real>(c: &mut Criterion, name: &str, model: &Model<T>) {
    {
        let model = model.clone();
        let mut ws = Workspace::new(&model);
        let (q, qd): (Vec<T>, Vec<T>) = (state_in(model.dof(), 1), state_in(model.dof(), 2));
        c.bench_function(&format!("{name}/forward_kinematics"), |b| {
            b.iter(|| forward_kinematics(&model, &mut ws, black_box(&q)).unwrap())
        });
        c.bench_function(&format!("{name}/tip_placement"), |b| {
            b.iter(|| frame_placement(&model, &mut ws, black_box(&q), model.tip()).unwrap())
        });
        for (label, r) in [
            ("local", Reference::Local),
            ("world", Reference::World),
            ("lwa", Reference::LocalWorldAligned),
        ] {
            c.bench_function(&format!("{name}/tip_jacobian_{label}"), |b| {
                b.iter(|| {
                    frame_jacobian(&model, &mut ws, black_box(&q), model.tip(), r).unwrap();
                })
            });
        }
        // the row-major rows straight from the DH chain (what Python's jacobian returns)
        let mut rows = vec![T::zero(); 6 * model.dof()];
        c.bench_function(&format!("{name}/tip_jacobian_lwa_row_major"), |b| {
            b.iter(|| {
                frame_jacobian_row_major(
                    &model,
                    &mut ws,
                    black_box(&q),
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &mut rows,
                )
                .unwrap();
            })
        });
        c.bench_function(&format!("{name}/tip_jacobian_dot_lwa"), |b| {
            b.iter(|| {
                frame_jacobian_time_variation(
                    &model,
                    &mut ws,
                    black_box(&q),
                    &qd,
                    model.tip(),
                    Reference::LocalWorldAligned,
                )
                .unwrap();
            })
        });
    }
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
