//! Criterion: the same algorithms on heap storage and on fixed-capacity storage
//! (`Fixed<8, 24>`, no allocator), same models and states, one run — the fixed path must be
//! at least as fast.

use criterion::{criterion_group, criterion_main, Criterion};
use limbkin_benches::{models, state};
use limbkin_core::algo::aba::{aba, minv};
use limbkin_core::algo::coriolis::coriolis_matrix;
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::jacobian::{frame_jacobian, frame_jacobian_time_variation};
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::algo::rnea::{gravity_torques, rnea};
use limbkin_core::{Fixed, Heap, Model, Reference, Storage, Workspace};
use std::hint::black_box;

fn algorithms<S: Storage>(c: &mut Criterion, name: &str, storage: &str, model: &Model<f64, S>) {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let (q, qd, qdd) = (state(n, 1), state(n, 2), state(n, 3));
    let id = |algo: &str| format!("{name}/{algo}/{storage}");
    c.bench_function(&id("tip_placement"), |b| {
        b.iter(|| frame_placement(model, &mut ws, black_box(&q), model.tip()).unwrap())
    });
    c.bench_function(&id("tip_jacobian_lwa"), |b| {
        b.iter(|| {
            frame_jacobian(
                model,
                &mut ws,
                black_box(&q),
                model.tip(),
                Reference::LocalWorldAligned,
            )
            .unwrap();
        })
    });
    c.bench_function(&id("tip_jacobian_dot_lwa"), |b| {
        b.iter(|| {
            frame_jacobian_time_variation(
                model,
                &mut ws,
                black_box(&q),
                &qd,
                model.tip(),
                Reference::LocalWorldAligned,
            )
            .unwrap();
        })
    });
    c.bench_function(&id("rnea"), |b| {
        b.iter(|| {
            rnea(model, &mut ws, black_box(&q), &qd, &qdd, &[]).unwrap();
        })
    });
    c.bench_function(&id("gravity"), |b| {
        b.iter(|| {
            gravity_torques(model, &mut ws, black_box(&q)).unwrap();
        })
    });
    c.bench_function(&id("crba"), |b| {
        b.iter(|| {
            crba(model, &mut ws, black_box(&q)).unwrap();
        })
    });
    c.bench_function(&id("aba"), |b| {
        b.iter(|| {
            aba(model, &mut ws, black_box(&q), &qd, &qdd, &[]).unwrap();
        })
    });
    c.bench_function(&id("minv"), |b| {
        b.iter(|| {
            minv(model, &mut ws, black_box(&q)).unwrap();
        })
    });
    c.bench_function(&id("coriolis"), |b| {
        b.iter(|| {
            coriolis_matrix(model, &mut ws, black_box(&q), &qd).unwrap();
        })
    });
}

fn storage(c: &mut Criterion) {
    for (name, model) in models() {
        algorithms::<Heap>(c, name, "heap", &model);
        let fixed = model.to_storage::<Fixed<8, 24>>().expect("fits");
        algorithms(c, name, "fixed", &fixed);
    }
}

criterion_group!(benches, storage);
criterion_main!(benches);
