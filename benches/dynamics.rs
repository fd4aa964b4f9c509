//! Criterion benchmarks: RNEA, gravity, CRBA, ABA and M⁻¹ (UR5, Panda).

use criterion::{criterion_group, criterion_main, Criterion};
use limbkin_benches::{models, state};
use limbkin_core::algo::aba::{aba, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::coriolis_matrix;
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::rnea::{gravity_torques, rnea};
use limbkin_core::Workspace;
use std::hint::black_box;

fn dynamics(c: &mut Criterion) {
    for (name, model) in models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let (q, qd, qdd) = (state(n, 1), state(n, 2), state(n, 3));
        c.bench_function(&format!("{name}/rnea"), |b| {
            b.iter(|| {
                rnea(&model, &mut ws, black_box(&q), &qd, &qdd, &[]).unwrap();
            })
        });
        c.bench_function(&format!("{name}/gravity_torques"), |b| {
            b.iter(|| {
                gravity_torques(&model, &mut ws, black_box(&q)).unwrap();
            })
        });
        c.bench_function(&format!("{name}/crba"), |b| {
            b.iter(|| {
                crba(&model, &mut ws, black_box(&q)).unwrap();
            })
        });
        c.bench_function(&format!("{name}/aba"), |b| {
            b.iter(|| {
                aba(&model, &mut ws, black_box(&q), &qd, &qdd, &[]).unwrap();
            })
        });
        c.bench_function(&format!("{name}/minv_aba"), |b| {
            b.iter(|| {
                minv(&model, &mut ws, black_box(&q)).unwrap();
            })
        });
        c.bench_function(&format!("{name}/minv_cholesky"), |b| {
            b.iter(|| {
                minv_cholesky(&model, &mut ws, black_box(&q)).unwrap();
            })
        });
        c.bench_function(&format!("{name}/coriolis_matrix"), |b| {
            b.iter(|| {
                coriolis_matrix(&model, &mut ws, black_box(&q), &qd).unwrap();
            })
        });
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
