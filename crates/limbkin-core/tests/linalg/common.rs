//! Shared helpers for the integration tests (std allowed here).
#![allow(dead_code)]

use limbkin_core::linalg::{svd, LinalgError, SvdInfo, SvdRef};
use nalgebra::{DMatrix, DVector, Matrix6, RealField, Vector6};
use rand::{rngs::StdRng, Rng, SeedableRng};

/// Owned result of `linalg::svd` for tests.
pub struct Out<T: RealField + Copy> {
    pub m: usize,
    pub n: usize,
    pub u: Matrix6<T>,
    pub s: Vector6<T>,
    pub v: DMatrix<T>,
    pub info: SvdInfo,
}

impl<T: RealField + Copy> Out<T> {
    pub fn svd_ref(&self) -> SvdRef<'_, T> {
        SvdRef::new(self.m, &self.u, &self.s, self.v.as_view()).unwrap()
    }
    /// Top-left m x m block of U.
    pub fn u_mm(&self) -> DMatrix<T> {
        DMatrix::from_fn(self.m, self.m, |i, j| self.u[(i, j)])
    }
    /// m x n Σ.
    pub fn sigma_mn(&self) -> DMatrix<T> {
        DMatrix::from_fn(
            self.m,
            self.n,
            |i, j| if i == j { self.s[i] } else { T::zero() },
        )
    }
}

pub fn run_svd<T: RealField + Copy>(a: &DMatrix<T>) -> Result<Out<T>, LinalgError> {
    let (m, n) = a.shape();
    let mut work = DMatrix::<T>::zeros(m, n);
    let mut v = DMatrix::<T>::zeros(n, n);
    let mut u = Matrix6::<T>::zeros();
    let mut s = Vector6::<T>::zeros();
    let info = svd(
        a.as_view(),
        work.as_view_mut(),
        &mut u,
        &mut s,
        v.as_view_mut(),
    )?;
    Ok(Out {
        m,
        n,
        u,
        s,
        v,
        info,
    })
}

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

pub fn rand_mat(rng: &mut StdRng, m: usize, n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(m, n, |_, _| rng.gen_range(-1.0..1.0))
}

/// Rank-k matrix as a product of thin random factors.
pub fn rank_def(rng: &mut StdRng, m: usize, n: usize, k: usize) -> DMatrix<f64> {
    rand_mat(rng, m, k) * rand_mat(rng, k, n)
}

/// Max abs entry.
pub fn amax<T: RealField + Copy>(a: &DMatrix<T>) -> T {
    a.iter().fold(T::zero(), |acc, &x| acc.max(x.abs()))
}

/// The test matrices of the random suite for one shape: (label, matrix).
pub fn suite(rng: &mut StdRng, m: usize, n: usize) -> Vec<(String, DMatrix<f64>)> {
    let mut out = Vec::new();
    for t in 0..4 {
        out.push((format!("random#{t}"), rand_mat(rng, m, n)));
    }
    let p = m.min(n);
    for k in 1..p {
        out.push((format!("rank{k}"), rank_def(rng, m, n, k)));
    }
    let mut zc = rand_mat(rng, m, n);
    let c = rng.gen_range(0..n);
    zc.column_mut(c).fill(0.0);
    out.push((format!("zero col {c}"), zc));
    let mut zr = rand_mat(rng, m, n);
    let r = rng.gen_range(0..m);
    zr.row_mut(r).fill(0.0);
    out.push((format!("zero row {r}"), zr));
    // badly scaled columns (a Jacobian mixing metres and tiny lever arms)
    let mut sc = rand_mat(rng, m, n);
    for j in 0..n {
        let f = 10f64.powi(-(j as i32 % 4) * 2);
        sc.column_mut(j).scale_mut(f);
    }
    out.push(("graded".to_string(), sc));
    out
}

/// Checks every SVD property against nalgebra; `tol` is relative to ‖A‖.
pub fn check_svd(label: &str, a: &DMatrix<f64>, o: &Out<f64>, tol: f64) {
    let (m, n) = a.shape();
    let p = m.min(n);
    let reference = a.clone().svd(false, false);
    let mut sref: Vec<f64> = reference.singular_values.iter().copied().collect();
    sref.sort_by(|x, y| y.partial_cmp(x).unwrap());
    let smax = sref[0];
    let scale = smax.max(f64::MIN_POSITIVE);
    // singular values: descending, agree with nalgebra normwise, and
    // relatively for the well-separated ones
    for (i, &sr) in sref.iter().enumerate().take(p) {
        if i + 1 < p {
            assert!(o.s[i] >= o.s[i + 1], "{label}: not descending {:?}", o.s);
        }
        let d = (o.s[i] - sr).abs();
        assert!(
            d <= tol * scale,
            "{label} {m}x{n}: sigma[{i}] {} vs {sr} (d={d:e})",
            o.s[i]
        );
        if sr > 1e-3 * smax {
            assert!(
                d <= tol * sr,
                "{label}: relative sigma[{i}] {} vs {sr}",
                o.s[i]
            );
        }
    }
    for i in p..6 {
        assert_eq!(o.s[i], 0.0, "{label}: sigma beyond p");
    }
    let u = o.u_mm();
    let e_u = (u.transpose() * &u - DMatrix::identity(m, m)).amax();
    assert!(e_u <= tol, "{label} {m}x{n}: U not orthogonal ({e_u:e})");
    let e_v = (o.v.transpose() * &o.v - DMatrix::identity(n, n)).amax();
    assert!(e_v <= tol, "{label} {m}x{n}: V not orthogonal ({e_v:e})");
    // the whole 6x6 U is orthogonal too (identity outside the m x m block)
    let e_u6 = (o.u.transpose() * o.u - Matrix6::identity()).amax();
    assert!(e_u6 <= tol, "{label}: full 6x6 U not orthogonal");
    let rec = &u * o.sigma_mn() * o.v.transpose();
    let e_a = (&rec - a).amax();
    assert!(
        e_a <= tol * scale,
        "{label} {m}x{n}: A != U S V^T ({e_a:e})"
    );
    // null space: columns beyond the numerical rank
    let (r, _) = limbkin_core::linalg::rank(&o.s, m, n, None);
    for k in r..n {
        let av = a * o.v.column(k);
        assert!(
            av.amax() <= tol * scale,
            "{label}: A v_{k} = {:e}",
            av.amax()
        );
    }
    // lost task directions: u_k^T A = 0 for k >= r
    for k in r..m {
        let ua = u.column(k).transpose() * a;
        assert!(
            ua.amax() <= tol * scale,
            "{label}: u_{k}^T A = {:e}",
            ua.amax()
        );
    }
}

pub fn dvec(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}
