//! The hand-written kernels against the library maths they replace: the lane `sin_cos`
//! against libm, the written-out 3×3 products against nalgebra's.

use limbkin_core::spatial::mat3;
use limbkin_core::spatial::rotation::rpy_to_matrix;
use limbkin_core::spatial::sincos::{sin_cos_lanes, sin_cos_slice};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};

/// Absolute error of the lanes kernel against libm on `x` (both lanes, in both orders).
fn max_error(xs: &[f64]) -> f64 {
    let mut worst: f64 = 0.0;
    for pair in xs.chunks(2) {
        let x = [pair[0], *pair.get(1).unwrap_or(&pair[0])];
        for x in [x, [x[1], x[0]]] {
            let (s, c) = sin_cos_lanes(&x);
            for l in 0..2 {
                worst = worst
                    .max((s[l] - x[l].sin()).abs())
                    .max((c[l] - x[l].cos()).abs());
            }
        }
    }
    worst
}

#[test]
fn sin_cos_matches_libm_on_random_angles() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for scale in [1e-300, 1e-8, 1.0, 4.0, 100.0, 1e4, 131072.0] {
        let xs: Vec<f64> = (0..200_000)
            .map(|_| rng.gen_range(-scale..=scale))
            .collect();
        let e = max_error(&xs);
        assert!(e <= 2.3e-16, "|x| <= {scale}: error {e:e}");
    }
}

#[test]
fn sin_cos_near_multiples_of_half_pi_and_at_the_range_limit() {
    let mut xs = Vec::new();
    for k in -200_000i64..=200_000 {
        if k % 97 != 0 && k.abs() > 8 {
            continue; // every small multiple, then a sample of the large ones
        }
        let x = k as f64 * core::f64::consts::FRAC_PI_2;
        // the nearest doubles around k π/2 and around the quadrant boundaries (k ± ½) π/2
        for y in [
            x,
            x + core::f64::consts::FRAC_PI_4,
            x - core::f64::consts::FRAC_PI_4,
        ] {
            let mut z = y;
            for _ in 0..4 {
                xs.push(z);
                z = f64::from_bits(z.to_bits() + 1);
            }
        }
    }
    for limit in [131072.0f64, -131072.0] {
        let mut z = limit;
        for _ in 0..4 {
            xs.push(z);
            z = f64::from_bits(z.to_bits() + 1); // the first ones above the limit go to libm
        }
    }
    let e = max_error(&xs);
    assert!(e <= 2.3e-16, "error {e:e}");
}

#[test]
fn sin_cos_exact_values_signs_and_non_finite_lanes() {
    let (s, c) = sin_cos_lanes(&[0.0, -0.0]);
    assert_eq!((s[0].to_bits(), c[0]), (0.0f64.to_bits(), 1.0));
    assert_eq!((s[1].to_bits(), c[1]), ((-0.0f64).to_bits(), 1.0));
    // a huge or non-finite lane goes to libm without disturbing the other lane, which
    // keeps the kernel's bits
    let (s5, c5) = sin_cos_lanes(&[0.5, 0.5]);
    for bad in [1e300, -3e17, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        let (s, c) = sin_cos_lanes(&[bad, 0.5]);
        assert_eq!(s[0].to_bits(), bad.sin().to_bits(), "{bad}");
        assert_eq!(c[0].to_bits(), bad.cos().to_bits(), "{bad}");
        assert_eq!(
            (s[1].to_bits(), c[1].to_bits()),
            (s5[0].to_bits(), c5[0].to_bits())
        );
    }
}

#[test]
fn sin_cos_slice_fills_every_entry_for_any_length_and_both_scalars() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for n in 0..=9 {
        let x: Vec<f64> = (0..n).map(|_| rng.gen_range(-4.0..4.0)).collect();
        let (mut s, mut c) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        sin_cos_slice(&x, &mut s, &mut c);
        for k in 0..n {
            assert!((s[k] - x[k].sin()).abs() <= 2.3e-16 && (c[k] - x[k].cos()).abs() <= 2.3e-16);
        }
        let x32: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        let (mut s, mut c) = (vec![f32::NAN; n], vec![f32::NAN; n]);
        sin_cos_slice(&x32, &mut s, &mut c);
        for k in 0..n {
            let (es, ec) = (x32[k] as f64).sin_cos();
            // the f64 result rounded once to f32: within half an f32 ulp
            assert!((s[k] as f64 - es).abs() <= 0.5 * f32::EPSILON as f64);
            assert!((c[k] as f64 - ec).abs() <= 0.5 * f32::EPSILON as f64);
        }
    }
}

/// Entry by entry, the slice function gives the lane kernel's bits for every length, with
/// huge and non-finite entries (libm's lanes) mixed in: an angle's bits do not depend on
/// the angle it shares a register with (a huge neighbour sends only itself to libm).
#[test]
fn sin_cos_slice_gives_the_lane_kernels_bits_for_any_length() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(19);
    for n in 0..=13 {
        for trial in 0..200 {
            let x: Vec<f64> = (0..n)
                .map(|k| match (trial + k) % 23 {
                    0 => 1e300,
                    1 => f64::NAN,
                    2 => -131072.5,
                    _ => rng.gen_range(-10.0..10.0),
                })
                .collect();
            let (mut s, mut c) = (vec![f64::NAN; n], vec![f64::NAN; n]);
            sin_cos_slice(&x, &mut s, &mut c);
            for k in 0..n {
                let (ls, lc) = sin_cos_lanes(&[x[k], 0.5]);
                assert_eq!(s[k].to_bits(), ls[0].to_bits(), "n {n}, x[{k}] = {}", x[k]);
                assert_eq!(c[k].to_bits(), lc[0].to_bits(), "n {n}, x[{k}] = {}", x[k]);
            }
        }
    }
}

#[test]
fn written_out_3x3_products_equal_nalgebra() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for _ in 0..1000 {
        let a = rpy_to_matrix(rng.gen(), rng.gen(), rng.gen()) * rng.gen_range(-3.0..3.0);
        let b = Matrix3::<f64>::from_fn(|_, _| rng.gen_range(-2.0..2.0));
        let v = Vector3::<f64>::from_fn(|_, _| rng.gen_range(-2.0..2.0));
        assert!((mat3::mul(&a, &b) - a * b).amax() <= 1e-15);
        assert!((mat3::tr_mul(&a, &b) - a.transpose() * b).amax() <= 1e-15);
        assert!((mat3::mul_tr(&a, &b) - a * b.transpose()).amax() <= 1e-15);
        assert!((mat3::mul_vec(&a, &v) - a * v).amax() <= 1e-15);
        assert!((mat3::tr_mul_vec(&a, &v) - a.transpose() * v).amax() <= 1e-15);
    }
}

/// `(A B)_rc = (A_r0 B_0c + A_r1 B_1c) + A_r2 B_2c`: the order every kernel sums in.
fn sum3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn products_are_bit_identical_to_the_scalar_sums_they_replace() {
    // the SSE2 kernels (x86-64) and the portable code must give the same bits: results do
    // not depend on the machine's SIMD
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    for _ in 0..2000 {
        let a = Matrix3::<f64>::from_fn(|_, _| rng.gen_range(-3.0..3.0));
        let b = Matrix3::<f64>::from_fn(|_, _| rng.gen_range(-3.0..3.0));
        let v = Vector3::<f64>::from_fn(|_, _| rng.gen_range(-3.0..3.0));
        let row = |m: &Matrix3<f64>, r: usize| [m[(r, 0)], m[(r, 1)], m[(r, 2)]];
        let col = |m: &Matrix3<f64>, c: usize| [m[(0, c)], m[(1, c)], m[(2, c)]];
        let ab = mat3::mul(&a, &b);
        let abt = mat3::mul_tr(&a, &b);
        let av = mat3::mul_vec(&a, &v);
        for r in 0..3 {
            assert_eq!(av[r].to_bits(), sum3(row(&a, r), [v.x, v.y, v.z]).to_bits());
            for c in 0..3 {
                assert_eq!(ab[(r, c)].to_bits(), sum3(row(&a, r), col(&b, c)).to_bits());
                assert_eq!(
                    abt[(r, c)].to_bits(),
                    sum3(row(&a, r), row(&b, c)).to_bits()
                );
            }
        }
        let (pa, pb) = (Vector3::from_fn(|_, _| rng.gen_range(-2.0..2.0)), v);
        let (ma, mb) = (limbkin_core::SE3::new(a, pa), limbkin_core::SE3::new(b, pb));
        let m = ma.compose(&mb);
        for r in 0..3 {
            let t = sum3(row(&a, r), [pb.x, pb.y, pb.z]) + pa[r];
            assert_eq!(m.translation[r].to_bits(), t.to_bits());
            for c in 0..3 {
                assert_eq!(m.rotation[(r, c)].to_bits(), ab[(r, c)].to_bits());
            }
        }
    }
}

#[test]
fn f32_products_take_the_portable_path_and_agree() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(9);
    for _ in 0..200 {
        let a = Matrix3::<f32>::from_fn(|_, _| rng.gen_range(-3.0..3.0));
        let b = Matrix3::<f32>::from_fn(|_, _| rng.gen_range(-3.0..3.0));
        assert!((mat3::mul(&a, &b) - a * b).amax() <= 1e-5);
        assert!((mat3::mul_tr(&a, &b) - a * b.transpose()).amax() <= 1e-5);
    }
}
