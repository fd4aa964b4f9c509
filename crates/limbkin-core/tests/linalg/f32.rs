//! Single precision: the same code instantiated with `f32` agrees with the
//! `f64` results to ~1e-5 (relative to ‖A‖ or to the solution size).

use super::common::*;
use limbkin_core::linalg::{
    dls_solve, inverse_solve, nullspace_project, pinv_solve, rank, weighted_pinv_solve,
};
use nalgebra::DMatrix;
use rand::Rng;

fn to32(a: &DMatrix<f64>) -> DMatrix<f32> {
    a.map(|x| x as f32)
}

#[test]
fn f32_svd_agrees_with_f64() {
    let mut rng = rng(21);
    for m in 1..=6 {
        for n in 1..=12 {
            for (label, a) in suite(&mut rng, m, n) {
                let a32 = to32(&a);
                // compare against the f64 SVD of the *rounded* matrix
                let a64 = a32.map(|x| x as f64);
                let o64 = run_svd(&a64).unwrap();
                let o32 = run_svd(&a32).unwrap_or_else(|e| panic!("{label} {m}x{n}: {e}"));
                let smax = o64.s[0];
                for i in 0..m.min(n) {
                    let d = (o32.s[i] as f64 - o64.s[i]).abs();
                    assert!(
                        d <= 1e-5 * smax,
                        "{label} {m}x{n}: sigma[{i}] {} vs {}",
                        o32.s[i],
                        o64.s[i]
                    );
                }
                let u = o32.u_mm();
                assert!(
                    (u.transpose() * &u - DMatrix::identity(m, m)).amax() < 1e-5,
                    "{label}: U"
                );
                assert!(
                    (o32.v.transpose() * &o32.v - DMatrix::identity(n, n)).amax() < 1e-5,
                    "{label}: V"
                );
                let rec = &u * o32.sigma_mn() * o32.v.transpose();
                assert!(
                    (&rec - &a32).amax() <= 1e-5 * smax as f32,
                    "{label}: A = U S V^T"
                );
                // solves on the well-conditioned matrices
                if label.starts_with("random") {
                    let b: Vec<f64> = (0..m).map(|_| rng.gen_range(-1.0..1.0)).collect();
                    let b32: Vec<f32> = b.iter().map(|&x| x as f32).collect();
                    let mut x64 = vec![0.0f64; n];
                    let mut x32 = vec![0.0f32; n];
                    dls_solve(o64.svd_ref(), &b, 0.1, &mut x64).unwrap();
                    dls_solve(o32.svd_ref(), &b32, 0.1, &mut x32).unwrap();
                    let scale = x64.iter().fold(1.0f64, |a, &x| a.max(x.abs()));
                    for (p, q) in x32.iter().zip(&x64) {
                        assert!((*p as f64 - q).abs() <= 2e-5 * scale, "{label}: dls f32");
                    }
                    let kappa = o64.s[0] / o64.s[m.min(n) - 1];
                    if kappa < 100.0 {
                        pinv_solve(o64.svd_ref(), &b, None, &mut x64).unwrap();
                        pinv_solve(o32.svd_ref(), &b32, None, &mut x32).unwrap();
                        let scale = x64.iter().fold(1.0f64, |a, &x| a.max(x.abs()));
                        for (p, q) in x32.iter().zip(&x64) {
                            assert!(
                                (*p as f64 - q).abs() <= 1e-5 * kappa * scale,
                                "{label}: pinv f32"
                            );
                        }
                    }
                    let (r, _) = rank(&o32.s, m, n, None);
                    let z: Vec<f32> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
                    let mut pz = vec![0.0f32; n];
                    nullspace_project(o32.svd_ref(), r, &z, &mut pz).unwrap();
                    let apz = &a32 * nalgebra::DVector::from_column_slice(&pz);
                    assert!(apz.amax() < 1e-5, "{label}: A P z in f32");
                }
            }
        }
    }
}

#[test]
fn f32_planar_2r_singularity() {
    for k in 0..12 {
        let q1 = -3.0f32 + 0.5 * k as f32;
        let (s1, c1) = q1.sin_cos();
        let j = DMatrix::from_row_slice(2, 2, &[-2.0 * s1, -s1, 2.0 * c1, c1]);
        let o = run_svd(&j).unwrap();
        assert!(o.s[1] <= 1e-6 * o.s[0]);
        assert_eq!(rank(&o.s, 2, 2, None).0, 1);
        let dot = o.u[(0, 1)] * c1 + o.u[(1, 1)] * s1;
        assert!((dot.abs() - 1.0).abs() < 1e-6);
    }
}

#[test]
fn f32_weighted_and_lu() {
    let mut rng = rng(22);
    let a = rand_mat(&mut rng, 4, 7);
    let w: Vec<f64> = (0..7).map(|_| rng.gen_range(0.5..4.0)).collect();
    let b: Vec<f64> = (0..4).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let a32 = to32(&a);
    let (w32, b32): (Vec<f32>, Vec<f32>) = (
        w.iter().map(|&x| x as f32).collect(),
        b.iter().map(|&x| x as f32).collect(),
    );
    let mut x64 = vec![0.0; 7];
    let mut x32 = vec![0.0f32; 7];
    weighted_pinv_solve(
        a.as_view(),
        &w,
        &b,
        None,
        DMatrix::zeros(4, 7).as_view_mut(),
        DMatrix::zeros(7, 7).as_view_mut(),
        &mut x64,
    )
    .unwrap();
    weighted_pinv_solve(
        a32.as_view(),
        &w32,
        &b32,
        None,
        DMatrix::zeros(4, 7).as_view_mut(),
        DMatrix::zeros(7, 7).as_view_mut(),
        &mut x32,
    )
    .unwrap();
    let scale = x64.iter().fold(1.0f64, |a, &x| a.max(x.abs()));
    for (p, q) in x32.iter().zip(&x64) {
        assert!((*p as f64 - q).abs() <= 1e-4 * scale);
    }
    let s = rand_mat(&mut rng, 6, 6) + DMatrix::identity(6, 6) * 2.0;
    let bs: Vec<f64> = (0..6).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let mut y64 = vec![0.0; 6];
    let mut y32 = vec![0.0f32; 6];
    inverse_solve(
        s.as_view(),
        &bs,
        DMatrix::zeros(6, 6).as_view_mut(),
        &mut y64,
    )
    .unwrap();
    let bs32: Vec<f32> = bs.iter().map(|&x| x as f32).collect();
    inverse_solve(
        to32(&s).as_view(),
        &bs32,
        DMatrix::zeros(6, 6).as_view_mut(),
        &mut y32,
    )
    .unwrap();
    let scale = y64.iter().fold(1.0f64, |a, &x| a.max(x.abs()));
    for (p, q) in y32.iter().zip(&y64) {
        assert!((*p as f64 - q).abs() <= 1e-4 * scale);
    }
}
