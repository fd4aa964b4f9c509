//! The pose and the Jacobian of a frame for [`LANES`] **states at once**, for batches: the
//! chain in the links' modified-DH frames ([`crate::model::dh_frames`]) run with every
//! quantity held as `[state 0, …, state 3]`. On x86-64 each step is two SSE2 operations
//! for four states, in two independent chains: one state's chain is a dependent sequence
//! of products, which leaves the processor idle between them. Measured (criterion, one
//! run): 171 ns per UR5 state against 188 ns for [`frame_jacobian`], 231 against 273 ns on
//! the Panda (two states at once gave no gain: the same latency-bound chain, in fewer
//! instructions).
//!
//! Per joint `k` (as [`frame_jacobian`]'s DH path, Craig 2005 §3.4):
//! ```text
//! F_k = F_{k-1} · Rx(α_k) Tx(a_k) Rz(θ_k) Tz(d_k),      J_k = [o_k × z_k; z_k]  (revolute)
//!                                                       J_k = [z_k; 0]          (prismatic)
//! ```
//! then the frame's pose `F_n · (J_n in F_n) · placement` and the columns expressed in the
//! reference, per state. Every operation is the single-state code's, in the same order,
//! and `sin`/`cos` go through the same lane kernel element by element, so the results are
//! **bit for bit** those of [`frame_jacobian`] and [`frame_placement`](super::kinematics::frame_placement)
//! (tested below, on random chains and on every reference). The outputs are row-major
//! (C order), as a batch array of shape `(B, 4, 4)` and `(B, 6, n)` holds them.

use super::jacobian::express;
use crate::error::{check_vector, Error, Result};
use crate::model::frame::FrameId;
use crate::model::joint::JointKind;
use crate::model::{Model, Reference};
use crate::spatial::{motion::Motion, se3::SE3};
use crate::storage::Storage;
use crate::Real;
use nalgebra::{Matrix3, Vector3};

#[cfg(doc)]
use super::jacobian::frame_jacobian;

/// Values, one per state.
type Pair<T> = [T; LANES];

/// States per kernel call: two SSE2 registers per quantity, two independent chains that
/// fill each other's latency (the chain of one state is a dependent sequence of products).
pub const LANES: usize = 4;

/// `[f(0), f(1), …]`.
#[inline(always)]
fn pair<T>(f: impl Fn(usize) -> T) -> Pair<T> {
    core::array::from_fn(f)
}

/// `(sin x, cos x)` of every entry, each exactly as [`sin_cos_slice`] computes it for one
/// entry (the lanes kernel on x86-64 and AArch64, `T::sin_cos` elsewhere).
///
/// [`sin_cos_slice`]: crate::spatial::sincos::sin_cos_slice
#[inline(always)]
fn sin_cos_pair<T: Real>(x: Pair<T>) -> (Pair<T>, Pair<T>) {
    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    {
        use crate::spatial::sincos::{sin_cos_lanes, LANES as SINCOS};
        let (mut s, mut c) = ([T::zero(); LANES], [T::zero(); LANES]);
        for k in (0..LANES).step_by(SINCOS) {
            let (sk, ck) = sin_cos_lanes(&core::array::from_fn(|l| {
                nalgebra::convert_unchecked(x[k + l])
            }));
            for l in 0..SINCOS {
                (s[k + l], c[k + l]) = (nalgebra::convert(sk[l]), nalgebra::convert(ck[l]));
            }
        }
        (s, c)
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        let sc: [(T, T); LANES] = core::array::from_fn(|l| x[l].sin_cos());
        (pair(|l| sc[l].0), pair(|l| sc[l].1))
    }
}

/// Whether every angle of the states is one the `sin`/`cos` lanes kernel reduces itself: a
/// pair of angles with one beyond that range would take libm for both, while the
/// single-state code pairs each angle with another joint's; such states take the
/// single-state path.
#[inline(always)]
fn in_lane_range<T: Real>(q: [&[T]; LANES]) -> bool {
    let limit: T = nalgebra::convert(crate::spatial::sincos::REDUCE_LIMIT);
    q.iter().all(|q| q.iter().all(|x| x.abs() <= limit))
}

/// The pose of `frame` (row-major 4 × 4 into `poses[s][..16]`) and its Jacobian in
/// `reference` (row-major 6 × n into `jacobians[s][..6 n]`) for the [`LANES`] states
/// `q[s]`, bit for bit as [`frame_jacobian`] gives them, 10–15 % faster per state on
/// x86-64 (see the module documentation). No workspace and no allocation.
///
/// Returns `Ok(false)`, writing nothing, where the lanes path does not apply: a model
/// without DH frames (a branch or an unaligned joint), a frame on the base, or an angle
/// beyond `2¹⁷` rad; the caller then calls [`frame_jacobian`] per state. Errors: an unknown
/// frame, a `q` of the wrong length or not finite, outputs too short.
///
/// # Example: the lecture's planar 2R arm, four states
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Reference, Workspace};
/// use limbkin_core::algo::jacobian::frame_jacobian;
/// use limbkin_core::algo::jacobian_lanes::{frame_jacobian_lanes, LANES};
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let q: [[f64; 2]; LANES] = [[0.0, 0.0], [0.3, -1.2], [1.0, 2.0], [-0.5, 0.1]];
/// let (mut poses, mut jacobians) = ([[0.0; 16]; LANES], [[0.0; 12]; LANES]);
/// let done = frame_jacobian_lanes(&model, q.each_ref().map(|q| q.as_slice()), model.tip(),
///     Reference::LocalWorldAligned, poses.each_mut().map(|p| p.as_mut_slice()),
///     jacobians.each_mut().map(|j| j.as_mut_slice())).unwrap();
/// assert!(done);
/// // at q = 0 the tip is at x = 2 and the first column (row-major: entries 0, 2, 4, ...)
/// // is (0, l1 + l2, 0, 0, 0, 1)
/// assert_eq!((poses[0][3], jacobians[0][2], jacobians[0][10]), (2.0, 2.0, 1.0));
/// // each state, bit for bit the single-state Jacobian
/// let mut ws = Workspace::new(&model);
/// for (q, jl) in q.iter().zip(&jacobians) {
///     let j = frame_jacobian(&model, &mut ws, q, model.tip(), Reference::LocalWorldAligned).unwrap();
///     assert!((0..6).all(|r| (0..2).all(|c| jl[2 * r + c].to_bits() == j[(r, c)].to_bits())));
/// }
/// ```
pub fn frame_jacobian_lanes<T: Real, S: Storage>(
    model: &Model<T, S>,
    q: [&[T]; LANES],
    frame: FrameId,
    reference: Reference,
    poses: [&mut [T]; LANES],
    jacobians: [&mut [T]; LANES],
) -> Result<bool> {
    let f = model.frame(frame)?;
    let n = model.dof();
    for x in q {
        check_vector("q", x, n)?;
    }
    for (argument, len, expected) in [
        ("poses", poses[0].len().min(poses[1].len()), 16),
        (
            "jacobians",
            jacobians[0].len().min(jacobians[1].len()),
            6 * n,
        ),
    ] {
        if len < expected {
            return Err(Error::DimensionMismatch {
                argument,
                expected,
                got: len,
            });
        }
    }
    let parent = f.parent;
    if parent == 0 || !model.has_dh_frames() || !in_lane_range(q) {
        return Ok(false);
    }
    let joints = &model.joints()[..parent];
    let jac = jacobians.map(|j| &mut j[..6 * n]);

    // F_0, the same for both states
    let base = &joints[0].dh.base_frame;
    let m = &base.rotation;
    let mut r: [[Pair<T>; 3]; 3] =
        core::array::from_fn(|c| core::array::from_fn(|i| [m[(i, c)]; LANES]));
    let t = &base.translation;
    let mut p: [Pair<T>; 3] = [[t.x; LANES], [t.y; LANES], [t.z; LANES]];
    for (k, joint) in joints.iter().enumerate() {
        let dh = &joint.dh;
        if k > 0 {
            // · Rx(α): (r1, r2) ← (c r1 + s r2, c r2 − s r1); · Tx(a): o += a r0
            let (c, s, a) = (dh.cos_alpha, dh.sin_alpha, dh.a);
            let (r1, r2) = (r[1], r[2]);
            r[1] = core::array::from_fn(|i| pair(|l| c * r1[i][l] + s * r2[i][l]));
            r[2] = core::array::from_fn(|i| pair(|l| c * r2[i][l] - s * r1[i][l]));
            p = core::array::from_fn(|i| pair(|l| p[i][l] + a * r[0][i][l]));
        }
        // θ_k and d_k of both states, as `link_angles` turns them by θ0
        let (c0, s0) = (dh.cos_theta0, dh.sin_theta0);
        let (sq, cq) = sin_cos_pair(pair(|l| q[l][k]));
        let (c, s, d): (Pair<T>, Pair<T>, Pair<T>) = match joint.kind {
            JointKind::Revolute => (
                pair(|l| cq[l] * c0 - sq[l] * s0),
                pair(|l| sq[l] * c0 + cq[l] * s0),
                [dh.d0; LANES],
            ),
            JointKind::Prismatic => ([c0; LANES], [s0; LANES], pair(|l| dh.d0 + q[l][k])),
        };
        // · Rz(θ): (r0, r1) ← (c r0 + s r1, c r1 − s r0); · Tz(d): o += d r2
        let (r0, r1) = (r[0], r[1]);
        r[0] = core::array::from_fn(|i| pair(|l| c[l] * r0[i][l] + s[l] * r1[i][l]));
        r[1] = core::array::from_fn(|i| pair(|l| c[l] * r1[i][l] - s[l] * r0[i][l]));
        p = core::array::from_fn(|i| pair(|l| p[i][l] + d[l] * r[2][i][l]));
        // the WORLD column of joint k, into column k of each Jacobian (row-major)
        let z = r[2];
        let column: [Pair<T>; 6] = match joint.kind {
            // o × z, as nalgebra's cross product: (o_y z_z − o_z z_y, o_z z_x − o_x z_z, o_x z_y − o_y z_x)
            JointKind::Revolute => [
                pair(|l| p[1][l] * z[2][l] - p[2][l] * z[1][l]),
                pair(|l| p[2][l] * z[0][l] - p[0][l] * z[2][l]),
                pair(|l| p[0][l] * z[1][l] - p[1][l] * z[0][l]),
                z[0],
                z[1],
                z[2],
            ],
            JointKind::Prismatic => [
                z[0],
                z[1],
                z[2],
                [T::zero(); LANES],
                [T::zero(); LANES],
                [T::zero(); LANES],
            ],
        };
        for (row, v) in column.iter().enumerate() {
            for l in 0..LANES {
                jac[l][row * n + k] = v[l];
            }
        }
    }
    // the frame's pose and the columns in the reference, per state
    let to_frame = joints[parent - 1].dh.joint_in_dh.compose(&f.placement);
    for (l, (pose, jac)) in poses.into_iter().zip(jac).enumerate() {
        let last = SE3::new(
            Matrix3::from_fn(|i, c| r[c][i][l]),
            Vector3::new(p[0][l], p[1][l], p[2][l]),
        );
        let o_m_f = last.compose(&to_frame);
        if reference != Reference::World {
            for k in 0..parent {
                let world = Motion::new(
                    Vector3::new(jac[k], jac[n + k], jac[2 * n + k]),
                    Vector3::new(jac[3 * n + k], jac[4 * n + k], jac[5 * n + k]),
                );
                let m = express(&o_m_f, &world, reference);
                let v = [
                    m.linear.x,
                    m.linear.y,
                    m.linear.z,
                    m.angular.x,
                    m.angular.y,
                    m.angular.z,
                ];
                for (row, x) in v.into_iter().enumerate() {
                    jac[row * n + k] = x;
                }
            }
        }
        for row in 0..6 {
            jac[row * n + parent..(row + 1) * n].fill(T::zero());
        }
        for i in 0..3 {
            for c in 0..3 {
                pose[4 * i + c] = o_m_f.rotation[(i, c)];
            }
            pose[4 * i + 3] = o_m_f.translation[i];
        }
        pose[12..15].fill(T::zero());
        pose[15] = T::one();
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::models_with_random_chains;
    use crate::algo::jacobian::frame_jacobian;
    use crate::rng::SplitMix64;
    use crate::workspace::Workspace;
    use crate::{DhConvention, DhJoint};

    /// Every state against `frame_jacobian`, bit for bit, in every reference, for every
    /// frame of the built-in arms and random chains (revolute and prismatic joints, random
    /// DH offsets).
    #[test]
    fn states_at_once_are_bit_for_bit_the_single_state_jacobians() {
        let mut rng = SplitMix64::new(11);
        let mut checked = 0;
        for model in models_with_random_chains(&mut rng, 40).0 {
            let n = model.dof();
            let mut ws = Workspace::new(&model);
            for _ in 0..5 {
                let q: [Vec<f64>; LANES] =
                    core::array::from_fn(|_| (0..n).map(|_| rng.uniform(-4.0, 4.0)).collect());
                for (id, frame) in model.frames().iter().enumerate() {
                    let frame_id = FrameId(id);
                    for reference in [
                        Reference::World,
                        Reference::LocalWorldAligned,
                        Reference::Local,
                    ] {
                        let mut poses: [Vec<f64>; LANES] =
                            core::array::from_fn(|_| vec![f64::NAN; 16]);
                        let mut jacobians: [Vec<f64>; LANES] =
                            core::array::from_fn(|_| vec![f64::NAN; 6 * n]);
                        let done = frame_jacobian_lanes(
                            &model,
                            q.each_ref().map(|q| q.as_slice()),
                            frame_id,
                            reference,
                            poses.each_mut().map(|p| p.as_mut_slice()),
                            jacobians.each_mut().map(|j| j.as_mut_slice()),
                        )
                        .unwrap();
                        assert_eq!(
                            done,
                            frame.parent > 0 && model.has_dh_frames(),
                            "frame {id}"
                        );
                        if !done {
                            let untouched =
                                poses.iter().chain(&jacobians).flatten().all(|x| x.is_nan());
                            assert!(untouched, "nothing written");
                            continue;
                        }
                        for (s, (pose, jac)) in poses.iter().zip(&jacobians).enumerate() {
                            let single =
                                frame_jacobian(&model, &mut ws, &q[s], frame_id, reference)
                                    .unwrap()
                                    .clone();
                            let single = single.as_slice();
                            let o_m_f = ws.kin.o_m_f[id];
                            for r in 0..6 {
                                for c in 0..n {
                                    assert_eq!(
                                        jac[r * n + c].to_bits(),
                                        single[6 * c + r].to_bits(),
                                        "{reference:?}, frame {id}, state {s}, entry ({r}, {c})"
                                    );
                                }
                            }
                            for i in 0..3 {
                                for c in 0..3 {
                                    assert_eq!(
                                        pose[4 * i + c].to_bits(),
                                        o_m_f.rotation[(i, c)].to_bits()
                                    );
                                }
                                assert_eq!(
                                    pose[4 * i + 3].to_bits(),
                                    o_m_f.translation[i].to_bits()
                                );
                            }
                            assert_eq!(&pose[12..], &[0.0, 0.0, 0.0, 1.0]);
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert!(checked > 2000, "{checked} poses and Jacobians compared");
    }

    #[test]
    fn declines_what_it_cannot_do_bit_for_bit_and_rejects_bad_input() {
        let rows = [
            DhJoint::revolute(1.0, 0.0, 0.0, 0.0),
            DhJoint::revolute(1.0, 0.0, 0.0, 0.0),
        ];
        let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
        assert!(model.has_dh_frames());
        let (mut poses, mut jacobians) = ([[0.0; 16]; LANES], [[0.0; 12]; LANES]);
        let mut run = |q0: &[f64], frame: FrameId, j_len: usize| {
            let mut q: [&[f64]; LANES] = [&[0.3, 0.4]; LANES];
            q[LANES - 1] = q0;
            frame_jacobian_lanes(
                &model,
                q,
                frame,
                Reference::LocalWorldAligned,
                poses.each_mut().map(|p| p.as_mut_slice()),
                jacobians.each_mut().map(|j| &mut j[..j_len]),
            )
        };
        let tip = model.tip();
        assert!(run(&[0.1, 0.2], tip, 12).unwrap());
        // an angle the sin/cos lanes do not reduce themselves: the single-state path
        assert!(!run(&[0.1, 2e5], tip, 12).unwrap());
        assert!(run(&[0.1, 1e5], tip, 12).unwrap());
        // a frame on the base
        assert!(!run(&[0.1, 0.2], FrameId(0), 12).unwrap());
        assert!(matches!(
            run(&[0.1, f64::NAN], tip, 12),
            Err(Error::NonFinite { argument: "q", .. })
        ));
        assert!(matches!(
            run(&[0.1], tip, 12),
            Err(Error::DimensionMismatch { argument: "q", .. })
        ));
        assert!(matches!(
            run(&[0.1, 0.2], tip, 11),
            Err(Error::DimensionMismatch {
                argument: "jacobians",
                ..
            })
        ));
        assert!(run(&[0.1, 0.2], FrameId(99), 12).is_err());
    }
}
