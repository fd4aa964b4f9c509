//! Criterion benchmarks: RNEA, gravity, CRBA, ABA, M⁻¹ and Coriolis (UR5, Panda, a 7-joint
//! DH arm), f64 and f32.

use criterion::{criterion_group, criterion_main, Criterion};
use limbkin_benches::{models, state_in};
use limbkin_core::algo::aba::{aba, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::coriolis_matrix;
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::rnea::{gravity_torques, rnea};
use limbkin_core::{Model, Real, Workspace};
use std::hint::black_box;

fn dynamics(c: &mut Criterion) {
    for (name, model) in models() {
        dynamics_in(c, name, &model);
        dynamics_in(c, &format!("{name}/f32"), &model.cast::<f32>());
    }
}

fn dynamics_in<T: Real>(c: &mut Criterion, name: &str, model: &Model<T>) {
    {
        let model = model.clone();
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let (q, qd, qdd): (Vec<T>, Vec<T>, Vec<T>) =
            (state_in(n, 1), state_in(n, 2), state_in(n, 3));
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
