//! The run-time steps of the recursions in the links' modified-DH frames
//! ([`crate::model::dh_frames`]): the CRBA ([`super::crba`]) and the RNEA ([`super::rnea`]).
//!
//! Link `k`'s frame is link `k − 1`'s moved by `X_k = Rx(α_k) · Tx(a_k) · Rz(θ_k) · Tz(d_k)`
//! (Craig 2005, §3.4). A motion or a wrench crosses `X_k` in four steps about coordinate
//! axes: a planar rotation by `(c, s)` and a shift along the axis, twice; no 3 × 3 rotation
//! or pose in base axes is formed. Vectors are `[x, y, z]` arrays: motions
//! `[v; ω]` (velocity of the origin, angular velocity) and wrenches `[f; n]` (moment about
//! the origin), as everywhere in limbkin.

use crate::model::dh_frames::{DhLink, RightAngle};
use crate::model::joint::{Joint, JointKind};
use crate::spatial::lanes::{Lanes4, Num};
use crate::spatial::sincos::{sin_cos_group, sin_cos_slice};
use crate::storage::VectorBuf;
use crate::Real;

/// `cos θ_k`, `sin θ_k` and `d_k` of every link at `q` (`θ_k = θ0_k + q_k`, `d_k = d0_k`
/// for a revolute joint; `θ_k = θ0_k`, `d_k = d0_k + q_k` for a prismatic one): the sines
/// and cosines of `q` two joints at a time ([`sin_cos_slice`], read straight from `q` and
/// written straight into `sin`, `cos`), then turned by `θ0_k`:
/// ```text
/// (cos θ, sin θ) = (cos q, sin q), (−sin q, cos q), (sin q, −cos q), (−cos q, −sin q)
///                  for θ0 = 0, π/2, −π/2, π (most arms: no multiplication)
/// (cos θ, sin θ) = (cos q cos θ0 − sin q sin θ0, sin q cos θ0 + cos q sin θ0)  otherwise
/// ```
/// Adding `θ0` to the angles first would write them lane by lane for the kernel to load in
/// pairs, a store-forwarding stall per pair.
pub(crate) fn link_angles<T: Real>(
    joints: &[Joint<T>],
    q: &[T],
    cos: &mut [T],
    sin: &mut [T],
    d: &mut [T],
) {
    let n = joints.len();
    let (q, cos, sin, d) = (&q[..n], &mut cos[..n], &mut sin[..n], &mut d[..n]);
    sin_cos_slice(q, sin, cos);
    for (i, j) in joints.iter().enumerate() {
        let dh = &j.dh;
        let (c, s) = (cos[i], sin[i]);
        (cos[i], sin[i], d[i]) = match j.kind {
            JointKind::Revolute => {
                // (cos, sin) of θ0 + q: (cos q, sin q) turned by θ0
                let (c, s) = turn(dh.offset, (dh.cos_theta0, dh.sin_theta0), (c, s));
                (c, s, dh.d0)
            }
            JointKind::Prismatic => (dh.cos_theta0, dh.sin_theta0, dh.d0 + q[i]),
        };
    }
}

/// [`link_angles`] for the four states `q` of a batch group (state `l`'s joint `k` at
/// `q[l · stride + k]`), into `cos`, `sin`, `d` (one entry per joint): lane by lane the
/// same operations, so the same bits.
#[inline(always)]
pub(crate) fn link_angles_lanes<W: Lanes4>(
    joints: &[Joint<f64>],
    q: &[f64],
    stride: usize,
    cos: &mut [W],
    sin: &mut [W],
    d: &mut [W],
) {
    for (k, joint) in joints.iter().enumerate() {
        let dh = &joint.dh;
        let qk = W::gather(&q[k..], stride);
        (cos[k], sin[k], d[k]) = match joint.kind {
            JointKind::Revolute => {
                let (s, c) = sin_cos_group(&qk.store());
                let (c, s) = turn(
                    dh.offset,
                    (dh.cos_theta0, dh.sin_theta0),
                    (W::load(&c), W::load(&s)),
                );
                (c, s, W::splat(dh.d0))
            }
            JointKind::Prismatic => (
                W::splat(dh.cos_theta0),
                W::splat(dh.sin_theta0),
                W::splat(dh.d0) + qk,
            ),
        };
    }
}

/// [`dh_chain`] at `q` for `joints` (the first links of a model): their angles by
/// [`link_angles`] into the DH scratch vectors `(cos, sin, d)` (a workspace's
/// `crba.dh_*`, taken by field so that `visit` may borrow the rest), then the chain.
#[inline(always)]
pub(crate) fn dh_chain_at<T: Real, V: VectorBuf<T>>(
    joints: &[Joint<T>],
    q: &[T],
    (cos, sin, d): (&mut V, &mut V, &mut V),
    visit: impl FnMut(usize, &[[T; 3]; 3], &[T; 3]),
) -> ([[T; 3]; 3], [T; 3]) {
    let n = joints.len();
    let (cos, sin, d) = (
        &mut cos.as_mut_slice()[..n],
        &mut sin.as_mut_slice()[..n],
        &mut d.as_mut_slice()[..n],
    );
    link_angles(joints, &q[..n], cos, sin, d);
    dh_chain(joints, (cos, sin, d), visit)
}

/// The poses of the DH frames in the base frame, `F_k = F_{k-1} · Rx(α_k) Tx(a_k) Rz(θ_k)
/// Tz(d_k)` from `F_0` (the first link's `base_frame`), for `k = 1..=joints.len()`: each
/// step mixes two columns of the rotation and moves the origin along one, `visit(k − 1,
/// R_k, o_k)` sees each, and the last is returned (rotation columns `r[c]`, origin).
#[inline(always)]
pub(crate) fn dh_chain<T: Real>(
    joints: &[Joint<T>],
    (cos, sin, d): (&[T], &[T], &[T]),
    mut visit: impl FnMut(usize, &[[T; 3]; 3], &[T; 3]),
) -> ([[T; 3]; 3], [T; 3]) {
    let base = &joints[0].dh.base_frame;
    let m = &base.rotation;
    let mut r: [[T; 3]; 3] = core::array::from_fn(|c| [m[(0, c)], m[(1, c)], m[(2, c)]]);
    let t = &base.translation;
    let mut p = [t.x, t.y, t.z];
    for (k, joint) in joints.iter().enumerate() {
        let dh = &joint.dh;
        if k > 0 {
            // · Rx(α): (r1, r2) ← (c r1 + s r2, c r2 − s r1), without multiplying for the
            // right angles (c, s exactly 0 or ±1: the same numbers up to the sign of a zero)
            let (c, s, a) = (dh.cos_alpha, dh.sin_alpha, dh.a);
            let (r1, r2) = (r[1], r[2]);
            let neg = |v: [T; 3]| v.map(|x| -x);
            (r[1], r[2]) = match dh.twist {
                RightAngle::Zero => (r1, r2),
                RightAngle::Quarter => (r2, neg(r1)),
                RightAngle::MinusQuarter => (neg(r2), r1),
                RightAngle::Half => (neg(r1), neg(r2)),
                RightAngle::General => (
                    core::array::from_fn(|i| c * r1[i] + s * r2[i]),
                    core::array::from_fn(|i| c * r2[i] - s * r1[i]),
                ),
            };
            // · Tx(a): o += a r0 (nothing to add for a = 0, the common case)
            if a != T::zero() {
                p = core::array::from_fn(|i| p[i] + a * r[0][i]);
            }
        }
        // · Rz(θ): (r0, r1) ← (c r0 + s r1, c r1 − s r0); · Tz(d): o += d r2
        let (c, s) = (cos[k], sin[k]);
        let (r0, r1) = (r[0], r[1]);
        r[0] = core::array::from_fn(|i| c * r0[i] + s * r1[i]);
        r[1] = core::array::from_fn(|i| c * r1[i] - s * r0[i]);
        if d[k] != T::zero() {
            p = core::array::from_fn(|i| p[i] + d[k] * r[2][i]);
        }
        visit(k, &r, &p);
    }
    (r, p)
}

/// A motion `[v; ω]` in link `k − 1`'s frame, expressed in link `k`'s: through `Rx(α)ᵀ`,
/// the shift `Tx(a)` (`v += ω × a x̂`), `Rz(θ)ᵀ` and the shift `Tz(d)` (`v += ω × d ẑ`).
#[inline(always)]
pub(crate) fn motion_down<T: Real, A: Num<T>>(
    m: &mut [A; 6],
    dh: &DhLink<T>,
    (ct, st): (A, A),
    d: A,
) {
    let [vx, vy, vz, wx, wy, wz] = *m;
    // Rx(α)ᵀ (multiplied out even for the right angles: a branch per step cost more in the
    // CRBA's and RNEA's loops than the products, A/B 1.05–1.07 on the 7-joint arms)
    let (c, s) = (A::splat(dh.cos_alpha), A::splat(dh.sin_alpha));
    let (vy, vz) = (c * vy + s * vz, c * vz - s * vy);
    let (wy, wz) = (c * wy + s * wz, c * wz - s * wy);
    // Tx(a): ω × a x̂ = a (0, ω_z, −ω_y)
    let a = A::splat(dh.a);
    let (vy, vz) = (vy + a * wz, vz - a * wy);
    // Rz(θ)ᵀ
    let (vx, vy) = (ct * vx + st * vy, ct * vy - st * vx);
    let (wx, wy) = (ct * wx + st * wy, ct * wy - st * wx);
    // Tz(d): ω × d ẑ = d (ω_y, −ω_x, 0)
    let (vx, vy) = (vx + d * wy, vy - d * wx);
    *m = [vx, vy, vz, wx, wy, wz];
}

/// A wrench `[f; n]` (moment about the frame origin) carried from link `k`'s DH frame to
/// link `k − 1`'s: `n += t × f` for the shifts, `(f, n) ← (R f, R n)` for the rotations
/// (the transpose of [`motion_down`]: power `fᵀ m` is the same in both frames).
#[inline(always)]
pub(crate) fn wrench_up<T: Real, A: Num<T>>(
    w: &mut [A; 6],
    dh: &DhLink<T>,
    (ct, st): (A, A),
    d: A,
) {
    let [fx, fy, fz, nx, ny, nz] = *w;
    // Tz(d): t × f = d (−f_y, f_x, 0)
    let (nx, ny) = (nx - d * fy, ny + d * fx);
    // Rz(θ)
    let (fx, fy) = (ct * fx - st * fy, st * fx + ct * fy);
    let (nx, ny) = (ct * nx - st * ny, st * nx + ct * ny);
    // Tx(a): t × f = a (0, −f_z, f_y)
    let a = A::splat(dh.a);
    let (ny, nz) = (ny - a * fz, nz + a * fy);
    // Rx(α) (multiplied out: see `motion_down`)
    let (c, s) = (A::splat(dh.cos_alpha), A::splat(dh.sin_alpha));
    let (fy, fz) = (c * fy - s * fz, s * fy + c * fz);
    let (ny, nz) = (c * ny - s * nz, s * ny + c * nz);
    *w = [fx, fy, fz, nx, ny, nz];
}

/// `(c x − s y, s x + c y)`: the pair `(x, y)` turned by an angle of right-angle class
/// `class` whose cosine and sine are `(c, s)` — a swap and sign changes for the right
/// angles (their `(c, s)` are exactly 0 and ±1, so the products would give the same
/// numbers, up to the sign of a zero).
#[inline(always)]
pub(crate) fn turn<T: Real, A: Num<T>>(
    class: RightAngle,
    (c, s): (T, T),
    (x, y): (A, A),
) -> (A, A) {
    let (c, s) = (A::splat(c), A::splat(s));
    match class {
        RightAngle::Zero => (x, y),
        RightAngle::Quarter => (-y, x),
        RightAngle::MinusQuarter => (y, -x),
        RightAngle::Half => (-x, -y),
        RightAngle::General => (c * x - s * y, s * x + c * y),
    }
}

/// `Rx(α)` on the `(y, z)` components of a vector ([`turn`] by the twist).
#[inline(always)]
pub(crate) fn rot_x<T: Real, A: Num<T>>(dh: &DhLink<T>, yz: (A, A)) -> (A, A) {
    turn(dh.twist, (dh.cos_alpha, dh.sin_alpha), yz)
}

/// `Rx(α)ᵀ = Rx(−α)` on the `(y, z)` components: `(c y + s z, c z − s y)`.
#[inline(always)]
pub(crate) fn rot_x_t<T: Real, A: Num<T>>(dh: &DhLink<T>, yz: (A, A)) -> (A, A) {
    let reversed = match dh.twist {
        RightAngle::Quarter => RightAngle::MinusQuarter,
        RightAngle::MinusQuarter => RightAngle::Quarter,
        class => class,
    };
    turn(reversed, (dh.cos_alpha, -dh.sin_alpha), yz)
}

/// `S_kᵀ w`: the moment about `z` (revolute) or the force along `z` (prismatic).
#[inline(always)]
pub(crate) fn project<A: Copy>(kind: JointKind, w: &[A; 6]) -> A {
    match kind {
        JointKind::Revolute => w[5],
        JointKind::Prismatic => w[2],
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::Model;
    use crate::rng::SplitMix64;
    use crate::spatial::{inertia::Inertia, rotation::rpy_to_matrix, se3::SE3};
    use crate::ChainBuilder;
    use nalgebra::{Matrix3, Vector3};

    /// A random chain: revolute and prismatic joints, coordinate and general axes, random
    /// placements, some pairs of axes parallel or intersecting.
    pub(crate) fn chain(rng: &mut SplitMix64, n: usize) -> Model<f64> {
        let mut u = |lo: f64, hi: f64| rng.uniform(lo, hi);
        let mut b = ChainBuilder::<f64>::new().name("random");
        for i in 0..n {
            let kind = if u(0.0, 1.0) < 0.8 {
                JointKind::Revolute
            } else {
                JointKind::Prismatic
            };
            let axis = match (u(0.0, 4.0)) as u32 {
                0 => Vector3::x(),
                1 => -Vector3::y(),
                2 => Vector3::z(),
                _ => Vector3::new(u(-1.0, 1.0), u(-1.0, 1.0), u(0.1, 1.0)),
            };
            let rotation = match (u(0.0, 3.0)) as u32 {
                0 => Matrix3::identity(), // axes parallel to the previous one's
                _ => rpy_to_matrix(u(-3.0, 3.0), u(-1.5, 1.5), u(-3.0, 3.0)),
            };
            let offset = if u(0.0, 1.0) < 0.2 {
                Vector3::zeros() // intersecting axes
            } else {
                Vector3::new(u(-0.3, 0.3), u(-0.3, 0.3), u(-0.3, 0.3))
            };
            b = b.joint(
                &alloc::format!("j{i}"),
                kind,
                SE3::new(rotation, offset),
                axis,
            );
            let c = Vector3::new(u(-0.2, 0.2), u(-0.2, 0.2), u(-0.2, 0.2));
            let d = Matrix3::from_diagonal(&Vector3::new(u(0.01, 0.1), u(0.01, 0.1), u(0.01, 0.1)));
            let r = rpy_to_matrix(u(-3.0, 3.0), u(-1.5, 1.5), u(-3.0, 3.0));
            b = b.body(
                &alloc::format!("l{i}"),
                Inertia::new(u(0.5, 3.0), c, r * d * r.transpose()),
            );
        }
        b.build().expect("a valid chain")
    }

    /// Six parallel revolute axes whose common normals turn by `θ0 = π/2, −π/2, π, 0`
    /// (joint origins stepping along `+x, +y, +x, −x, +y`) and a prismatic joint: every
    /// right-angle class of `θ0`.
    pub(crate) fn right_angle_offsets() -> Model<f64> {
        let mut b = ChainBuilder::<f64>::new().name("right_angle_offsets");
        let steps = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 0.5],
        ];
        for (i, t) in steps.iter().enumerate() {
            let kind = if i == 6 {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            let placement = SE3::new(Matrix3::identity(), Vector3::new(t[0], t[1], t[2]));
            b = b.joint(&alloc::format!("j{i}"), kind, placement, Vector3::z());
            let inertia = Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04));
            b = b.body(
                &alloc::format!("l{i}"),
                Inertia::new(1.0 + i as f64, Vector3::new(0.1, -0.05, 0.02), inertia),
            );
        }
        b.build().expect("a valid chain")
    }

    /// The built-in arms and [`right_angle_offsets`], then `count` random chains of 1 to 9
    /// joints; and how many are built in (or made by hand).
    pub(crate) fn models_with_random_chains(
        rng: &mut SplitMix64,
        count: usize,
    ) -> (alloc::vec::Vec<Model<f64>>, usize) {
        let mut models: alloc::vec::Vec<Model<f64>> = crate::robots::CATALOGUE
            .iter()
            .filter_map(|e| crate::robots::by_name::<f64, crate::Heap>(e.name, &[]))
            .map(|m| m.expect("a built-in model"))
            .collect();
        models.push(right_angle_offsets());
        let built_in = models.len();
        for k in 0..count {
            models.push(chain(rng, 1 + k % 9));
        }
        (models, built_in)
    }

    /// Whether `(cos, sin)` holds the exact values of right-angle class `class` (for a
    /// general angle: neither is within 10⁻¹⁴ of 0).
    fn snapped_exactly(class: RightAngle, (c, s): (f64, f64)) -> bool {
        match class {
            RightAngle::Zero => (c, s) == (1.0, 0.0),
            RightAngle::Quarter => (c, s) == (0.0, 1.0),
            RightAngle::MinusQuarter => (c, s) == (0.0, -1.0),
            RightAngle::Half => (c, s) == (-1.0, 0.0),
            RightAngle::General => c.abs() > 1e-14 && s.abs() > 1e-14,
        }
    }

    /// The right-angle twists of the built-in arms' DH tables are recognized (so the chain's
    /// multiplication-free branches run in the DH-against-joint-frame comparisons of
    /// `algo::jacobian`), snapped to exact `cos α`, `sin α`; random chains' twists are general.
    #[test]
    fn right_angle_twists_are_recognized_and_exact() {
        let mut rng = SplitMix64::new(2);
        let (models, built_in) = models_with_random_chains(&mut rng, 30);
        let mut seen = alloc::vec::Vec::new();
        for model in &models[..built_in] {
            for j in &model.joints()[1..] {
                let (c, s) = (j.dh.cos_alpha, j.dh.sin_alpha);
                assert!(
                    snapped_exactly(j.dh.twist, (c, s)),
                    "{}: {:?} with ({c}, {s})",
                    model.name(),
                    j.dh.twist
                );
                seen.push(j.dh.twist);
            }
        }
        for t in [
            RightAngle::Zero,
            RightAngle::Quarter,
            RightAngle::MinusQuarter,
        ] {
            assert!(seen.contains(&t), "no built-in arm has a {t:?} twist");
        }
        let general = models[built_in..]
            .iter()
            .flat_map(|m| m.joints()[1..].iter())
            .filter(|j| j.dh.twist == RightAngle::General)
            .count();
        assert!(
            general > 50,
            "{general} general twists in the random chains"
        );
    }

    /// `link_angles` gives `cos`, `sin` of `θ0 + q` and `d0 (+ q)` (against libm on the
    /// summed angle) on every model, and every right-angle class of `θ0` is recognized
    /// (snapped to exact `cos θ0`, `sin θ0`) and so taken through its own branch.
    #[test]
    fn link_angles_are_those_of_theta0_plus_q() {
        let mut rng = SplitMix64::new(4);
        let (models, built_in) = models_with_random_chains(&mut rng, 30);
        let mut seen = alloc::vec::Vec::new();
        for (m, model) in models.iter().enumerate() {
            let joints = model.joints();
            let n = joints.len();
            for j in joints {
                let (c, s) = (j.dh.cos_theta0, j.dh.sin_theta0);
                assert!(
                    snapped_exactly(j.dh.offset, (c, s)),
                    "{}: {:?} with ({c}, {s})",
                    model.name(),
                    j.dh.offset
                );
                if m < built_in && j.kind == JointKind::Revolute {
                    seen.push(j.dh.offset);
                }
            }
            for _ in 0..20 {
                let q: alloc::vec::Vec<f64> = (0..n).map(|_| rng.uniform(-4.0, 4.0)).collect();
                let (mut c, mut s, mut d) = ([0.0; 9], [0.0; 9], [0.0; 9]);
                link_angles(joints, &q, &mut c, &mut s, &mut d);
                for (i, j) in joints.iter().enumerate() {
                    let (theta, dk) = match j.kind {
                        JointKind::Revolute => (j.dh.theta0 + q[i], j.dh.d0),
                        JointKind::Prismatic => (j.dh.theta0, j.dh.d0 + q[i]),
                    };
                    let what = || alloc::format!("{} joint {i} at {}", model.name(), q[i]);
                    assert!((c[i] - theta.cos()).abs() < 1e-15, "cos: {}", what());
                    assert!((s[i] - theta.sin()).abs() < 1e-15, "sin: {}", what());
                    assert_eq!(d[i], dk, "d: {}", what());
                }
            }
        }
        for t in [
            RightAngle::Zero,
            RightAngle::Quarter,
            RightAngle::MinusQuarter,
            RightAngle::Half,
        ] {
            assert!(seen.contains(&t), "no built-in model has a {t:?} offset");
        }
        let general = models[built_in..]
            .iter()
            .flat_map(|m| m.joints().iter())
            .filter(|j| j.dh.offset == RightAngle::General)
            .count();
        assert!(
            general > 50,
            "{general} general offsets in the random chains"
        );
    }

    /// `wrench_up` is the transpose of `motion_down`: the power `wᵀ m` of a wrench on a
    /// motion is the same in both frames, for random links, angles, motions and wrenches.
    #[test]
    fn wrench_up_is_the_dual_of_motion_down() {
        let mut rng = SplitMix64::new(3);
        for _ in 0..1000 {
            let mut u = || rng.uniform(-2.0, 2.0);
            let alpha: f64 = u();
            let theta: f64 = u();
            let dh = DhLink {
                valid: true,
                cos_alpha: alpha.cos(),
                sin_alpha: alpha.sin(),
                a: u(),
                ..DhLink::default()
            };
            let d = u();
            let m_prev: [f64; 6] = core::array::from_fn(|_| u());
            let w_here: [f64; 6] = core::array::from_fn(|_| u());
            let (mut m, mut w) = (m_prev, w_here);
            motion_down(&mut m, &dh, (theta.cos(), theta.sin()), d);
            wrench_up(&mut w, &dh, (theta.cos(), theta.sin()), d);
            let power =
                |a: &[f64; 6], b: &[f64; 6]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            let (here, prev) = (power(&w_here, &m), power(&w, &m_prev));
            assert!(
                (here - prev).abs() < 1e-12 * (1.0 + here.abs()),
                "{here} vs {prev}"
            );
        }
    }
}
