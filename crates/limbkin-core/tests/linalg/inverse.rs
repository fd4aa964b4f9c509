use super::common::*;
use limbkin_core::linalg::{
    adaptive_damping, dls_adaptive_solve, dls_matrix, dls_solve, inverse_solve, nullspace_project,
    pinv_matrix, pinv_solve, rank, weighted_pinv_solve, LinalgError,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rand::Rng;

fn pinv_of(o: &Out<f64>, rcond: Option<f64>) -> (DMatrix<f64>, usize) {
    let mut p = DMatrix::zeros(o.n, o.m);
    let r = pinv_matrix(o.svd_ref(), rcond, p.as_view_mut()).unwrap();
    (p, r)
}

fn check_penrose(label: &str, a: &DMatrix<f64>, p: &DMatrix<f64>, tol: f64) {
    let na = a.amax().max(1e-300);
    let np = p.amax().max(1e-300);
    let e1 = (a * p * a - a).amax() / na;
    let e2 = (p * a * p - p).amax() / np;
    let ap = a * p;
    let pa = p * a;
    let e3 = (&ap - ap.transpose()).amax();
    let e4 = (&pa - pa.transpose()).amax();
    assert!(
        e1 <= tol && e2 <= tol * (1.0 + np * na) && e3 <= tol && e4 <= tol,
        "{label}: Penrose errors {e1:e} {e2:e} {e3:e} {e4:e}"
    );
}

#[test]
fn penrose_conditions_random_suite() {
    let mut rng = rng(11);
    for m in 1..=6 {
        for n in 1..=12 {
            for (label, a) in suite(&mut rng, m, n) {
                let o = run_svd(&a).unwrap();
                let (p, r) = pinv_of(&o, None);
                assert_eq!(r, rank(&o.s, m, n, None).0);
                // tolerance scaled with the conditioning of the kept part
                let kappa = if r > 0 { o.s[0] / o.s[r - 1] } else { 1.0 };
                check_penrose(&label, &a, &p, 1e-13 * kappa.max(1.0));
                // pinv_solve agrees with the matrix form
                let b: Vec<f64> = (0..m).map(|_| rng.gen_range(-1.0..1.0)).collect();
                let mut x = vec![0.0; n];
                assert_eq!(pinv_solve(o.svd_ref(), &b, None, &mut x).unwrap(), r);
                let xr = &p * dvec(&b);
                assert!(
                    (dvec(&x) - &xr).amax() <= 1e-13 * (1.0 + xr.amax()),
                    "{label}: solve vs matrix"
                );
            }
        }
    }
}

#[test]
fn pinv_minimum_norm_least_squares() {
    let mut rng = rng(12);
    // overdetermined full column rank: normal equations
    let a = rand_mat(&mut rng, 6, 3);
    let b: Vec<f64> = (0..6).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let o = run_svd(&a).unwrap();
    let mut x = vec![0.0; 3];
    pinv_solve(o.svd_ref(), &b, None, &mut x).unwrap();
    let ne = (a.transpose() * &a)
        .lu()
        .solve(&(a.transpose() * dvec(&b)))
        .unwrap();
    assert!((dvec(&x) - ne).amax() < 1e-12);
    // underdetermined full row rank: minimum norm x = Aᵀ(AAᵀ)⁻¹b
    let a = rand_mat(&mut rng, 4, 9);
    let b: Vec<f64> = (0..4).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let o = run_svd(&a).unwrap();
    let mut x = vec![0.0; 9];
    pinv_solve(o.svd_ref(), &b, None, &mut x).unwrap();
    let mn = a.transpose() * (&a * a.transpose()).lu().solve(&dvec(&b)).unwrap();
    assert!((dvec(&x) - mn).amax() < 1e-12);
    // rcond: cut the smallest singular value of a diag matrix
    let d = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 1e-3, 1e-9]));
    let o = run_svd(&d).unwrap();
    let mut x = vec![0.0f64; 3];
    assert_eq!(
        pinv_solve(o.svd_ref(), &[1.0, 1.0, 1.0], Some(1e-6), &mut x).unwrap(),
        2
    );
    assert_eq!(x, vec![1.0, 1e3, 0.0]);
    assert_eq!(
        pinv_solve(o.svd_ref(), &[1.0, 1.0, 1.0], None, &mut x).unwrap(),
        3
    );
    assert!((x[2] - 1e9).abs() < 1e-3);
    assert_eq!(
        pinv_solve(o.svd_ref(), &[1.0; 3], Some(-1.0), &mut x),
        Err(LinalgError::InvalidTolerance)
    );
    assert_eq!(
        pinv_solve(o.svd_ref(), &[1.0; 3], Some(f64::NAN), &mut x),
        Err(LinalgError::InvalidTolerance)
    );
    assert_eq!(
        pinv_solve(o.svd_ref(), &[1.0; 2], None, &mut x),
        Err(LinalgError::DimensionMismatch)
    );
    let mut short = vec![0.0; 2];
    assert_eq!(
        pinv_solve(o.svd_ref(), &[1.0; 3], None, &mut short),
        Err(LinalgError::DimensionMismatch)
    );
    let mut bad = DMatrix::zeros(3, 2);
    assert_eq!(
        pinv_matrix(o.svd_ref(), None, bad.as_view_mut()),
        Err(LinalgError::DimensionMismatch)
    );
}

#[test]
fn zero_matrix_inverses_are_zero() {
    let a = DMatrix::<f64>::zeros(3, 5);
    let o = run_svd(&a).unwrap();
    let (p, r) = pinv_of(&o, None);
    assert_eq!(r, 0);
    assert!(p.iter().all(|&x| x == 0.0));
    let mut x = vec![1.0; 5];
    pinv_solve(o.svd_ref(), &[1.0, 2.0, 3.0], None, &mut x).unwrap();
    assert!(x.iter().all(|&x| x == 0.0));
    dls_solve(o.svd_ref(), &[1.0, 2.0, 3.0], 0.1, &mut x).unwrap();
    assert!(x.iter().all(|&x| x == 0.0));
    // null space is everything
    let z = [1.0, -2.0, 3.0, 0.5, 0.25];
    nullspace_project(o.svd_ref(), 0, &z, &mut x).unwrap();
    assert!(x.iter().zip(&z).all(|(a, b)| (a - b).abs() < 1e-15));
}

fn dls_closed_form(a: &DMatrix<f64>, b: &[f64], lambda: f64) -> DVector<f64> {
    let m = a.nrows();
    let g = a * a.transpose() + DMatrix::identity(m, m) * (lambda * lambda);
    a.transpose() * g.cholesky().unwrap().solve(&dvec(b))
}

#[test]
fn dls_matches_closed_form() {
    let mut rng = rng(13);
    for m in 1..=6 {
        for n in 1..=12 {
            for (label, a) in suite(&mut rng, m, n) {
                let o = run_svd(&a).unwrap();
                let b: Vec<f64> = (0..m).map(|_| rng.gen_range(-1.0..1.0)).collect();
                for &lambda in &[1e-3, 0.05, 0.5, 3.0] {
                    let mut x = vec![0.0; n];
                    dls_solve(o.svd_ref(), &b, lambda, &mut x).unwrap();
                    let xr = dls_closed_form(&a, &b, lambda);
                    // error bound ~ eps * cond(AAᵀ + λ²I)
                    let cond = (o.s[0] * o.s[0] + lambda * lambda) / (lambda * lambda);
                    let tol = 1e-15 * cond * (1.0 + xr.amax());
                    assert!(
                        (dvec(&x) - &xr).amax() <= tol.max(1e-13),
                        "{label} {m}x{n} λ={lambda}"
                    );
                    let mut dm = DMatrix::zeros(n, m);
                    dls_matrix(o.svd_ref(), lambda, dm.as_view_mut()).unwrap();
                    assert!((&dm * dvec(&b) - dvec(&x)).amax() <= 1e-13 * (1.0 + xr.amax()));
                }
            }
        }
    }
    let a = rand_mat(&mut rng, 3, 4);
    let o = run_svd(&a).unwrap();
    let mut x = vec![0.0; 4];
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            dls_solve(o.svd_ref(), &[1.0; 3], bad, &mut x),
            Err(LinalgError::InvalidDamping)
        );
        let mut dm = DMatrix::zeros(4, 3);
        assert_eq!(
            dls_matrix(o.svd_ref(), bad, dm.as_view_mut()),
            Err(LinalgError::InvalidDamping)
        );
    }
}

#[test]
fn adaptive_damping_law() {
    let (eps, lmax) = (0.1f64, 0.05f64);
    assert_eq!(adaptive_damping(0.0, eps, lmax), lmax);
    assert_eq!(adaptive_damping(eps, eps, lmax), 0.0);
    assert_eq!(adaptive_damping(2.0 * eps, eps, lmax), 0.0);
    let l = adaptive_damping(0.05, eps, lmax);
    assert!((l * l - (1.0 - 0.25) * lmax * lmax).abs() < 1e-18);
    // monotone non-increasing and continuous at ε
    let mut prev = f64::INFINITY;
    for k in 0..=200 {
        let s = k as f64 * eps / 100.0;
        let l = adaptive_damping(s, eps, lmax);
        assert!(l <= prev && (0.0..=lmax).contains(&l));
        prev = l;
    }
    assert!(adaptive_damping(eps * (1.0 - 1e-12), eps, lmax) < 1e-7);
    assert_eq!(adaptive_damping(0.0, 0.0, lmax), 0.0);
    assert_eq!(adaptive_damping(0.0, eps, -lmax), lmax);
}

#[test]
fn dls_adaptive_solve_uses_the_law() {
    let mut rng = rng(14);
    // near-singular 2R arm: q2 small
    for &q2 in &[0.0, 1e-4, 0.01, 0.3, 1.5] {
        let q1: f64 = 0.4;
        let (s1, c1) = q1.sin_cos();
        let (s12, c12) = (q1 + q2).sin_cos();
        let j = DMatrix::from_row_slice(2, 2, &[-s1 - s12, -s12, c1 + c12, c12]);
        let o = run_svd(&j).unwrap();
        let b = [0.3, -0.2];
        let mut x = vec![0.0; 2];
        let lam = dls_adaptive_solve(o.svd_ref(), &b, 0.1, 0.05, &mut x).unwrap();
        assert_eq!(lam, adaptive_damping(o.s[1], 0.1, 0.05));
        let xr = if lam > 0.0 {
            dls_closed_form(&j, &b, lam)
        } else {
            j.clone().lu().solve(&dvec(&b)).unwrap()
        };
        assert!((dvec(&x) - xr).amax() < 1e-10, "q2={q2}");
        assert!(x.iter().all(|v| v.is_finite()));
        if q2 == 0.0 {
            assert!((lam - 0.05).abs() < 1e-12);
        }
    }
    // exactly singular with λ_max = 0: zero singular values are skipped
    let a = rank_def(&mut rng, 3, 5, 2);
    let o = run_svd(&a).unwrap();
    let mut x = vec![0.0; 5];
    let lam = dls_adaptive_solve(o.svd_ref(), &[1.0, 0.0, 0.0], 1e-3, 0.0, &mut x).unwrap();
    assert_eq!(lam, 0.0);
    assert!(x.iter().all(|v| v.is_finite()));
    for (e, l) in [
        (0.0, 0.1),
        (-1.0, 0.1),
        (0.1, -0.1),
        (f64::NAN, 0.1),
        (0.1, f64::INFINITY),
    ] {
        assert_eq!(
            dls_adaptive_solve(o.svd_ref(), &[1.0; 3], e, l, &mut x),
            Err(LinalgError::InvalidDamping)
        );
    }
}

fn wsolve(
    a: &DMatrix<f64>,
    w: &[f64],
    b: &[f64],
    rcond: Option<f64>,
) -> Result<(Vec<f64>, usize), LinalgError> {
    let (m, n) = a.shape();
    let mut work = DMatrix::zeros(m, n);
    let mut v = DMatrix::zeros(n, n);
    let mut x = vec![0.0; n];
    let r = weighted_pinv_solve(
        a.as_view(),
        w,
        b,
        rcond,
        work.as_view_mut(),
        v.as_view_mut(),
        &mut x,
    )?;
    Ok((x, r))
}

#[test]
fn weighted_pinv_matches_closed_form() {
    let mut rng = rng(15);
    for m in 1..=6 {
        for n in m..=12 {
            for _ in 0..5 {
                let a = rand_mat(&mut rng, m, n);
                let w: Vec<f64> = (0..n).map(|_| rng.gen_range(0.1..10.0)).collect();
                let b: Vec<f64> = (0..m).map(|_| rng.gen_range(-1.0..1.0)).collect();
                let (x, r) = wsolve(&a, &w, &b, None).unwrap();
                assert_eq!(r, m);
                let winv =
                    DMatrix::from_diagonal(&DVector::from_iterator(n, w.iter().map(|x| 1.0 / x)));
                let g = &a * &winv * a.transpose();
                let xr = &winv * a.transpose() * g.lu().solve(&dvec(&b)).unwrap();
                assert!(
                    (dvec(&x) - &xr).amax() < 1e-10 * (1.0 + xr.amax()),
                    "{m}x{n}"
                );
                // it solves A x = b and has a smaller weighted norm than the plain pinv solution
                assert!((&a * dvec(&x) - dvec(&b)).amax() < 1e-11);
                let o = run_svd(&a).unwrap();
                let mut xp = vec![0.0; n];
                pinv_solve(o.svd_ref(), &b, None, &mut xp).unwrap();
                let wn = |x: &[f64]| x.iter().zip(&w).map(|(x, w)| w * x * x).sum::<f64>();
                assert!(wn(&x) <= wn(&xp) * (1.0 + 1e-12));
            }
        }
    }
    // unit weights = plain pinv, also for rank-deficient A
    let a = rank_def(&mut rng, 5, 8, 3);
    let b: Vec<f64> = (0..5).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let (x, r) = wsolve(&a, &[1.0; 8], &b, None).unwrap();
    assert_eq!(r, 3);
    let o = run_svd(&a).unwrap();
    let mut xp = vec![0.0; 8];
    pinv_solve(o.svd_ref(), &b, None, &mut xp).unwrap();
    assert!((dvec(&x) - dvec(&xp)).amax() < 1e-12);
    // errors
    let a = rand_mat(&mut rng, 2, 3);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            wsolve(&a, &[1.0, bad, 1.0], &[1.0, 1.0], None).err(),
            Some(LinalgError::InvalidWeight)
        );
    }
    assert_eq!(
        wsolve(&a, &[1.0, 1.0], &[1.0, 1.0], None).err(),
        Some(LinalgError::DimensionMismatch)
    );
}

#[test]
fn nullspace_projection_properties() {
    let mut rng = rng(16);
    for m in 1..=6 {
        for n in 1..=12 {
            for (label, a) in suite(&mut rng, m, n) {
                let o = run_svd(&a).unwrap();
                let (r, _) = rank(&o.s, m, n, None);
                let z: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
                let mut pz = vec![0.0; n];
                nullspace_project(o.svd_ref(), r, &z, &mut pz).unwrap();
                let scale = a.amax().max(1e-300);
                assert!(
                    (&a * dvec(&pz)).amax() <= 1e-12 * scale * dvec(&z).amax().max(1.0),
                    "{label}: A P z"
                );
                let mut ppz = vec![0.0; n];
                nullspace_project(o.svd_ref(), r, &pz, &mut ppz).unwrap();
                assert!(
                    (dvec(&ppz) - dvec(&pz)).amax() < 1e-13,
                    "{label}: idempotent"
                );
                // equals (I − A⁺A) z (the explicit reference loses ε·κ)
                let (p, _) = pinv_of(&o, None);
                let kappa = if r > 0 { o.s[0] / o.s[r - 1] } else { 1.0 };
                let reference = (DMatrix::identity(n, n) - &p * &a) * dvec(&z);
                assert!(
                    (dvec(&pz) - reference).amax() < 1e-14 * kappa.max(100.0),
                    "{label}: I - A+A"
                );
            }
        }
    }
    let a = rand_mat(&mut rng, 3, 5);
    let o = run_svd(&a).unwrap();
    let mut out = vec![0.0; 5];
    assert_eq!(
        nullspace_project(o.svd_ref(), 4, &[0.0; 5], &mut out),
        Err(LinalgError::InvalidRank)
    );
    assert_eq!(
        nullspace_project(o.svd_ref(), 3, &[0.0; 4], &mut out),
        Err(LinalgError::DimensionMismatch)
    );
}

fn lu_solve(a: &DMatrix<f64>, b: &[f64]) -> Result<Vec<f64>, LinalgError> {
    let n = a.nrows();
    let mut lu = DMatrix::zeros(n, a.ncols());
    let mut x = vec![0.0; n];
    inverse_solve(a.as_view(), b, lu.as_view_mut(), &mut x)?;
    Ok(x)
}

#[test]
fn inverse_solve_matches_nalgebra_lu() {
    let mut rng = rng(17);
    for n in 1..=6 {
        for _ in 0..50 {
            let a = rand_mat(&mut rng, n, n);
            let b: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let x = lu_solve(&a, &b).unwrap();
            let xr = a.clone().lu().solve(&dvec(&b)).unwrap();
            let cond = {
                let s = a.clone().singular_values();
                s.max() / s.min()
            };
            assert!(
                (dvec(&x) - &xr).amax() <= 1e-15 * cond * (1.0 + xr.amax()) * 10.0,
                "n={n} cond={cond:e}"
            );
            assert!((&a * dvec(&x) - dvec(&b)).amax() <= 1e-13 * (1.0 + xr.amax()));
        }
    }
    // larger n works too (no hard limit)
    let a = rand_mat(&mut rng, 10, 10) + DMatrix::identity(10, 10) * 5.0;
    let b: Vec<f64> = (0..10).map(|k| k as f64).collect();
    let x = lu_solve(&a, &b).unwrap();
    assert!((&a * dvec(&x) - dvec(&b)).amax() < 1e-12);
}

#[test]
fn inverse_solve_singular_and_errors() {
    let mut rng = rng(18);
    assert_eq!(
        lu_solve(&DMatrix::zeros(3, 3), &[1.0; 3]).err(),
        Some(LinalgError::Singular)
    );
    let s = rank_def(&mut rng, 5, 5, 4);
    assert_eq!(lu_solve(&s, &[1.0; 5]).err(), Some(LinalgError::Singular));
    // the 2R arm at q2 = 0
    let q1: f64 = 0.7;
    let (s1, c1) = q1.sin_cos();
    let j = DMatrix::from_row_slice(2, 2, &[-2.0 * s1, -s1, 2.0 * c1, c1]);
    assert_eq!(lu_solve(&j, &[1.0, 0.0]).err(), Some(LinalgError::Singular));
    // exactly representable singular matrix
    let e = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 1.0, 0.0, 1.0]);
    assert_eq!(lu_solve(&e, &[1.0; 3]).err(), Some(LinalgError::Singular));
    assert_eq!(
        lu_solve(&DMatrix::zeros(2, 3), &[1.0; 2]).err(),
        Some(LinalgError::InvalidDimensions)
    );
    assert_eq!(
        lu_solve(&DMatrix::zeros(0, 0), &[]).err(),
        Some(LinalgError::InvalidDimensions)
    );
    let mut nan = DMatrix::identity(2, 2);
    nan[(0, 1)] = f64::NAN;
    assert_eq!(
        lu_solve(&nan, &[1.0; 2]).err(),
        Some(LinalgError::NonFinite)
    );
    assert_eq!(
        lu_solve(&DMatrix::identity(2, 2), &[1.0; 3]).err(),
        Some(LinalgError::DimensionMismatch)
    );
    // a permutation matrix needs pivoting
    let p = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0]);
    assert_eq!(lu_solve(&p, &[1.0, 2.0, 3.0]).unwrap(), vec![3.0, 1.0, 2.0]);
}

fn shape_and_data() -> impl Strategy<Value = DMatrix<f64>> {
    (1usize..=6, 1usize..=12).prop_flat_map(|(m, n)| {
        prop::collection::vec(-2.0f64..2.0, m * n).prop_map(move |d| DMatrix::from_vec(m, n, d))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn prop_penrose_and_projection(a in shape_and_data(), seed in any::<u64>()) {
        let (m, n) = a.shape();
        let o = run_svd(&a).unwrap();
        let (p, r) = pinv_of(&o, None);
        let kappa = if r > 0 { o.s[0] / o.s[r - 1] } else { 1.0 };
        check_penrose("prop", &a, &p, 1e-13 * kappa.max(1.0));
        let mut rng = super::common::rng(seed);
        let z: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let mut pz = vec![0.0; n];
        nullspace_project(o.svd_ref(), r, &z, &mut pz).unwrap();
        prop_assert!((&a * dvec(&pz)).amax() <= 1e-12 * a.amax().max(1.0));
        let b: Vec<f64> = (0..m).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let mut x = vec![0.0; n];
        dls_solve(o.svd_ref(), &b, 0.1, &mut x).unwrap();
        let xr = dls_closed_form(&a, &b, 0.1);
        prop_assert!((dvec(&x) - xr).amax() < 1e-11);
    }
}
