use super::common::*;
use limbkin_core::linalg::{rank, svd, svd_in_place, LinalgError};
use nalgebra::{DMatrix, Matrix6, Vector6};
use proptest::prelude::*;

const TOL: f64 = 1e-12;

#[test]
fn random_suite_matches_nalgebra() {
    let mut rng = rng(1);
    let mut max_sweeps = 0;
    let mut count = 0;
    for m in 1..=6 {
        for n in 1..=12 {
            for (label, a) in suite(&mut rng, m, n) {
                let o = run_svd(&a).unwrap_or_else(|e| panic!("{label} {m}x{n}: {e}"));
                check_svd(&label, &a, &o, TOL);
                if let Some(k) = label.strip_prefix("rank") {
                    let k: usize = k.parse().unwrap();
                    assert_eq!(rank(&o.s, m, n, None).0, k, "{label} {m}x{n}: rank");
                } else if label.starts_with("random") {
                    assert_eq!(rank(&o.s, m, n, None).0, m.min(n), "{label}: rank");
                }
                max_sweeps = max_sweeps.max(o.info.sweeps);
                count += 1;
            }
        }
    }
    println!("{count} matrices, max sweeps {max_sweeps}");
    assert!(max_sweeps <= 15);
}

#[test]
fn zero_matrix() {
    for m in 1..=6 {
        for n in 1..=12 {
            let a = DMatrix::<f64>::zeros(m, n);
            let o = run_svd(&a).unwrap();
            assert!(o.s.iter().all(|&s| s == 0.0));
            assert_eq!(o.u, Matrix6::identity());
            assert_eq!(o.v, DMatrix::identity(n, n));
            assert_eq!(rank(&o.s, m, n, None), (0, 0.0));
            assert_eq!(o.info.sweeps, 0);
        }
    }
}

#[test]
fn single_column_and_single_row() {
    let mut rng = rng(2);
    for m in 1..=6 {
        let a = rand_mat(&mut rng, m, 1);
        let o = run_svd(&a).unwrap();
        check_svd("n=1", &a, &o, TOL);
        assert!((o.s[0] - a.norm()).abs() <= 1e-15 * a.norm());
        assert_eq!(o.info.sweeps, 1);
    }
    for n in 1..=12 {
        let a = rand_mat(&mut rng, 1, n);
        let o = run_svd(&a).unwrap();
        check_svd("m=1", &a, &o, TOL);
        assert!((o.s[0] - a.norm()).abs() <= 1e-14 * a.norm());
    }
}

#[test]
fn duplicate_singular_values() {
    let mut rng = rng(3);
    for &(m, n) in &[(3, 3), (6, 6), (6, 7), (4, 9), (6, 3), (2, 12)] {
        let q1 = rand_mat(&mut rng, m, m).qr().q();
        let q2 = rand_mat(&mut rng, n, n).qr().q();
        let p = m.min(n);
        // pattern 2,2,2,1,1,0...
        let mut s = DMatrix::zeros(m, n);
        for i in 0..p {
            s[(i, i)] = [2.0, 2.0, 2.0, 1.0, 1.0, 0.0][i];
        }
        let a = &q1 * s * q2.transpose();
        let o = run_svd(&a).unwrap();
        check_svd("dup", &a, &o, TOL);
        // the identity, and a matrix with equal orthogonal columns
        let e = DMatrix::<f64>::identity(m, n) * 3.0;
        let o = run_svd(&e).unwrap();
        check_svd("identity", &e, &o, TOL);
        assert!(o.s.iter().take(p).all(|&x| x == 3.0));
    }
    // equal, parallel columns (rank 1)
    let a = DMatrix::from_fn(4, 5, |i, _| (i + 1) as f64);
    let o = run_svd(&a).unwrap();
    check_svd("parallel", &a, &o, TOL);
    assert_eq!(rank(&o.s, 4, 5, None).0, 1);
}

#[test]
fn extreme_scaling() {
    let mut rng = rng(4);
    for &f in &[1e-150, 1e-300, 1e150, 1e300] {
        let a = rand_mat(&mut rng, 5, 8) * f;
        let o = run_svd(&a).unwrap();
        check_svd("scaled", &a, &o, TOL);
    }
}

#[test]
fn planar_2r_singularity_lost_direction() {
    // l1 = l2 = 1; J = [[-s1 - s12, -s12], [c1 + c12, c12]]
    for k in 0..24 {
        let q1 = -3.0 + 0.27 * k as f64;
        let q2 = 0.0f64;
        let (s1, c1) = q1.sin_cos();
        let (s12, c12) = (q1 + q2).sin_cos();
        let j = DMatrix::from_row_slice(2, 2, &[-s1 - s12, -s12, c1 + c12, c12]);
        let o = run_svd(&j).unwrap();
        check_svd("2R", &j, &o, TOL);
        assert!(o.s[1] <= 1e-15 * o.s[0], "sigma_min = {:e}", o.s[1]);
        assert!((o.s[0] - 5f64.sqrt()).abs() < 1e-14);
        assert_eq!(rank(&o.s, 2, 2, None).0, 1);
        // lost task direction = radial = ±(c1, s1)
        let lost = [o.u[(0, 1)], o.u[(1, 1)]];
        let dot = lost[0] * c1 + lost[1] * s1;
        assert!(
            (dot.abs() - 1.0).abs() < 1e-14,
            "lost {lost:?} vs ({c1}, {s1})"
        );
        // null-space joint motion: ±(1, -2)/√5 (elbow moves, tip stays)
        let nv = [o.v[(0, 1)], o.v[(1, 1)]];
        let d = (nv[0] - 2.0 * nv[1]) / 5f64.sqrt();
        assert!((d.abs() - 1.0).abs() < 1e-14, "null {nv:?}");
    }
}

#[test]
fn in_place_equals_copying_and_strided_views() {
    let mut rng = rng(5);
    let a = rand_mat(&mut rng, 6, 7);
    let o = run_svd(&a).unwrap();
    // views with a column stride larger than the number of rows
    let mut wbig = DMatrix::<f64>::zeros(8, 7);
    let mut vbig = DMatrix::<f64>::zeros(9, 7);
    let mut w = wbig.rows_mut(0, 6);
    w.copy_from(&a);
    let mut u = Matrix6::zeros();
    let mut s = Vector6::zeros();
    let info = svd_in_place(w, &mut u, &mut s, vbig.rows_mut(0, 7)).unwrap();
    assert_eq!(info, o.info);
    assert_eq!(s, o.s);
    assert_eq!(u, o.u);
    let v = vbig.rows(0, 7);
    assert_eq!(v.clone_owned(), o.v);
}

#[test]
fn errors() {
    let a = DMatrix::<f64>::zeros(7, 3);
    assert_eq!(run_svd(&a).err(), Some(LinalgError::InvalidDimensions));
    let a = DMatrix::<f64>::zeros(0, 3);
    assert_eq!(run_svd(&a).err(), Some(LinalgError::InvalidDimensions));
    let a = DMatrix::<f64>::zeros(3, 0);
    assert_eq!(run_svd(&a).err(), Some(LinalgError::InvalidDimensions));
    let mut a = DMatrix::<f64>::zeros(3, 4);
    a[(1, 2)] = f64::NAN;
    assert_eq!(run_svd(&a).err(), Some(LinalgError::NonFinite));
    a[(1, 2)] = f64::INFINITY;
    assert_eq!(run_svd(&a).err(), Some(LinalgError::NonFinite));
    let a = DMatrix::<f64>::zeros(3, 4);
    let mut w = DMatrix::zeros(3, 5);
    let mut v = DMatrix::zeros(4, 4);
    let (mut u, mut s) = (Matrix6::zeros(), Vector6::zeros());
    assert_eq!(
        svd(
            a.as_view(),
            w.as_view_mut(),
            &mut u,
            &mut s,
            v.as_view_mut()
        ),
        Err(LinalgError::DimensionMismatch)
    );
    let mut w = DMatrix::zeros(3, 4);
    let mut v = DMatrix::zeros(4, 3);
    assert_eq!(
        svd(
            a.as_view(),
            w.as_view_mut(),
            &mut u,
            &mut s,
            v.as_view_mut()
        ),
        Err(LinalgError::DimensionMismatch)
    );
}

#[test]
fn rank_tolerance() {
    let s = Vector6::new(2.0, 1.0, 1e-15, 0.0, 0.0, 0.0);
    let (r, tol) = rank(&s, 3, 7, None);
    assert_eq!(r, 2);
    assert_eq!(tol, 7.0 * f64::EPSILON * 2.0);
    assert_eq!(rank(&s, 3, 7, Some(1.5)), (1, 1.5));
    assert_eq!(rank(&s, 3, 7, Some(0.0)), (3, 0.0));
    // only the first min(m, n) entries are read
    assert_eq!(rank(&s, 2, 7, Some(0.0)).0, 2);
}

fn shape_and_data() -> impl Strategy<Value = DMatrix<f64>> {
    (1usize..=6, 1usize..=12).prop_flat_map(|(m, n)| {
        (
            prop::collection::vec(-1.0f64..1.0, m * n),
            0usize..=m.min(n),
        )
            .prop_map(move |(d, k)| {
                let mut a = DMatrix::from_vec(m, n, d);
                // k = 0: keep full; else truncate to rank k via the factors trick
                if k > 0 && k < m.min(n) {
                    let left = a.columns(0, k).clone_owned();
                    let right = DMatrix::from_fn(k, n, |i, j| ((i * 7 + j * 3) as f64).sin());
                    a = left * right;
                }
                a
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn prop_svd_invariants(a in shape_and_data()) {
        let o = run_svd(&a).unwrap();
        check_svd("prop", &a, &o, TOL);
    }
}

/// Randomized stress run (a long one in release):
/// `STRESS_N=3000000 cargo test --release -p limbkin-core --test limbkin_core_tests stress`
/// (`STRESS_N` sets the number of matrices, default 3000).
#[test]
fn stress() {
    use rand::Rng;
    let total: usize = std::env::var("STRESS_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3_000); // STRESS_N=3000000 for the long run (all converged, ≤ 9 sweeps)
    let mut rng = rng(99);
    let mut max_sweeps = 0;
    for it in 0..total {
        let m = rng.gen_range(1..=6);
        let n = rng.gen_range(1..=12);
        let p = m.min(n);
        let mut a = match rng.gen_range(0..6) {
            0 => rand_mat(&mut rng, m, n),
            1 => {
                let k = rng.gen_range(1..=p);
                rank_def(&mut rng, m, n, k)
            }
            2 => {
                // integer entries, often exactly singular / repeated columns
                DMatrix::from_fn(m, n, |_, _| rng.gen_range(-2i32..=2) as f64)
            }
            3 => {
                // duplicated columns
                let nb = 1 + rng.gen_range(0..n);
                let base = rand_mat(&mut rng, m, nb);
                DMatrix::from_fn(m, n, |i, j| base[(i, j % base.ncols())])
            }
            4 => {
                // wildly graded rows and columns
                let mut a = rand_mat(&mut rng, m, n);
                for j in 0..n {
                    let f = 10f64.powi(rng.gen_range(-8..=8));
                    a.column_mut(j).scale_mut(f);
                }
                for i in 0..m {
                    let f = 10f64.powi(rng.gen_range(-4..=4));
                    a.row_mut(i).scale_mut(f);
                }
                a
            }
            _ => {
                // nearly rank deficient: tiny perturbation of a low-rank matrix
                let k = rng.gen_range(1..=p);
                rank_def(&mut rng, m, n, k) + rand_mat(&mut rng, m, n) * 1e-10
            }
        };
        if rng.gen_bool(0.05) {
            let c = rng.gen_range(0..n);
            a.column_mut(c).fill(0.0);
        }
        let o = run_svd(&a).unwrap_or_else(|e| panic!("#{it} {m}x{n}: {e}\n{a}"));
        max_sweeps = max_sweeps.max(o.info.sweeps);
        // reconstruction, orthogonality, null space (nalgebra-independent)
        let scale = a.amax().max(1e-300);
        let u = o.u_mm();
        assert!(
            (u.transpose() * &u - DMatrix::identity(m, m)).amax() < 1e-13,
            "#{it}: U\n{a}"
        );
        assert!(
            (o.v.transpose() * &o.v - DMatrix::identity(n, n)).amax() < 1e-13,
            "#{it}: V\n{a}"
        );
        let rec = &u * o.sigma_mn() * o.v.transpose();
        assert!(
            (&rec - &a).amax() <= 1e-13 * scale * (m * n) as f64,
            "#{it}: A = U S V^T\n{a}"
        );
        let (r, _) = rank(&o.s, m, n, None);
        for k in r..n {
            assert!(
                (&a * o.v.column(k)).amax() <= 1e-13 * scale * (m * n) as f64,
                "#{it}: null space\n{a}"
            );
        }
        // single precision: converges, orthogonal factors, reconstruction
        let a32 = a.map(|x| x as f32);
        let o32 = run_svd(&a32).unwrap_or_else(|e| panic!("#{it} f32 {m}x{n}: {e}\n{a}"));
        max_sweeps = max_sweeps.max(o32.info.sweeps);
        let u32m = o32.u_mm();
        assert!(
            (u32m.transpose() * &u32m - DMatrix::identity(m, m)).amax() < 1e-5,
            "#{it}: U f32\n{a}"
        );
        assert!(
            (o32.v.transpose() * &o32.v - DMatrix::identity(n, n)).amax() < 1e-5,
            "#{it}: V f32\n{a}"
        );
        let rec32 = &u32m * o32.sigma_mn() * o32.v.transpose();
        assert!(
            (&rec32 - &a32).amax() <= 1e-5 * a32.amax().max(1e-30),
            "#{it}: f32 A = U S V^T\n{a}"
        );
        // singular values vs nalgebra's values-only SVD, normwise
        let mut sref: Vec<f64> = a
            .clone()
            .svd(false, false)
            .singular_values
            .iter()
            .copied()
            .collect();
        sref.sort_by(|x, y| y.partial_cmp(x).unwrap());
        for i in 0..p {
            assert!(
                (o.s[i] - sref[i]).abs() <= 1e-12 * sref[0].max(1e-300),
                "#{it}: sigma[{i}] {} vs {}\n{a}",
                o.s[i],
                sref[i]
            );
        }
    }
    println!("{total} matrices, max sweeps {max_sweeps}");
}
