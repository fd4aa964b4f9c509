//! Criterion benchmarks of the batch kernels (UR5, Panda, a 7-joint DH arm; `f64`, the one
//! scalar type they take): a call on 1,000 states, reported per state (`Throughput`), beside
//! the same states through the single-state function in a loop.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use limbkin_benches::{models, state};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::dynamics_batch::{
    gravity_torques_batch, mass_matrix_batch, nonlinear_effects_batch, rnea_batch,
};
use limbkin_core::algo::jacobian::frame_jacobian_row_major;
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::algo::kinematics_batch::{
    frame_jacobians_row_major, frame_placements, frame_poses_and_jacobians,
};
use limbkin_core::algo::rnea::{gravity_torques, rnea};
use limbkin_core::{Model, Reference, Workspace};
use std::hint::black_box;

/// States per batch call.
const STATES: usize = 1000;

fn batches(c: &mut Criterion) {
    for (name, model) in models() {
        batch_in(c, name, &model);
    }
}

fn batch_in(c: &mut Criterion, name: &str, model: &Model<f64>) {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let states = |seed: u64| -> Vec<f64> {
        (0..STATES as u64)
            .flat_map(|k| state(n, seed * 1_000_003 + k))
            .collect()
    };
    let (qs, qds, qdds) = (states(1), states(2), states(3));
    let (tip, lwa) = (model.tip(), Reference::LocalWorldAligned);
    let (mut poses, mut jacs) = (vec![0.0; 16 * STATES], vec![0.0; 6 * n * STATES]);
    let (mut taus, mut ms) = (vec![0.0; n * STATES], vec![0.0; n * n * STATES]);
    let mut group = c.benchmark_group(format!("{name}/batch"));
    group.throughput(Throughput::Elements(STATES as u64));
    group.bench_function("frame_poses_and_jacobians", |b| {
        b.iter(|| {
            frame_poses_and_jacobians(
                model,
                &mut ws,
                black_box(&qs),
                tip,
                lwa,
                &mut poses,
                &mut jacs,
            )
            .unwrap();
        })
    });
    group.bench_function("frame_poses_and_jacobians_one_by_one", |b| {
        b.iter(|| {
            for (q, jac) in black_box(&qs)
                .chunks_exact(n)
                .zip(jacs.chunks_exact_mut(6 * n))
            {
                black_box(frame_jacobian_row_major(model, &mut ws, q, tip, lwa, jac).unwrap());
            }
        })
    });
    group.bench_function("frame_placements", |b| {
        b.iter(|| frame_placements(model, &mut ws, black_box(&qs), tip, &mut poses).unwrap())
    });
    group.bench_function("frame_placements_one_by_one", |b| {
        b.iter(|| {
            for q in black_box(&qs).chunks_exact(n) {
                black_box(frame_placement(model, &mut ws, q, tip).unwrap());
            }
        })
    });
    group.bench_function("frame_jacobians_row_major", |b| {
        b.iter(|| {
            frame_jacobians_row_major(model, &mut ws, black_box(&qs), tip, lwa, &mut jacs).unwrap()
        })
    });
    group.bench_function("rnea_batch", |b| {
        b.iter(|| rnea_batch(model, &mut ws, black_box(&qs), &qds, &qdds, &mut taus).unwrap())
    });
    group.bench_function("rnea_one_by_one", |b| {
        b.iter(|| {
            let rows = black_box(&qs).chunks_exact(n).zip(qds.chunks_exact(n));
            for ((q, qd), qdd) in rows.zip(qdds.chunks_exact(n)) {
                black_box(rnea(model, &mut ws, q, qd, qdd, &[]).unwrap());
            }
        })
    });
    group.bench_function("nonlinear_effects_batch", |b| {
        b.iter(|| nonlinear_effects_batch(model, &mut ws, black_box(&qs), &qds, &mut taus).unwrap())
    });
    group.bench_function("gravity_torques_batch", |b| {
        b.iter(|| gravity_torques_batch(model, &mut ws, black_box(&qs), &mut taus).unwrap())
    });
    group.bench_function("gravity_torques_one_by_one", |b| {
        b.iter(|| {
            for q in black_box(&qs).chunks_exact(n) {
                black_box(gravity_torques(model, &mut ws, q).unwrap());
            }
        })
    });
    group.bench_function("mass_matrix_batch", |b| {
        b.iter(|| mass_matrix_batch(model, &mut ws, black_box(&qs), &mut ms).unwrap())
    });
    group.bench_function("crba_one_by_one", |b| {
        b.iter(|| {
            for q in black_box(&qs).chunks_exact(n) {
                black_box(crba(model, &mut ws, q).unwrap());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, batches);
criterion_main!(benches);
