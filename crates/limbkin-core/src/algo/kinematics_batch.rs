//! Forward kinematics and the Jacobian of one frame for a batch of states, written
//! row-major (numpy's layout): what a batch of `fk`, `jacobian` or `fk_jacobian` calls
//! returns, several states at a time.
//!
//! For one state, the chain of DH poses `F_k = F_{k-1} · Rx(α_k) Tx(a_k) Rz(θ_k) Tz(d_k)`
//! is a sequence of dependent steps: each waits on the one before, and the processor's
//! arithmetic units stay mostly idle ([`frame_jacobian_row_major`] on one state). Here
//! [`GROUP`] states walk the chain together, each number of the one-state code becoming a
//! register of `GROUP` lanes, one lane per state (`spatial::lanes`). Every lane runs the
//! one-state code's operations in its order — the same sines and cosines (the lane kernel
//! of [`sin_cos_slice`](crate::spatial::sincos::sin_cos_slice)), the same column turns, the
//! same sums in the pose's composition, `(o_k − o_n) × z_k` for a revolute joint's linear
//! row — so each state's pose and Jacobian are **bit for bit** those of
//! [`frame_jacobian_row_major`] (and [`frame_placement`]) on that state alone (tested for
//! every frame and reference), whichever lanes it shares.
//!
//! The group path serves the poses, and the lecture's geometric Jacobian
//! `J_k = [z_k × (o_n − o_k); z_k]` (revolute), `[z_k; 0]` (prismatic) —
//! [`Reference::LocalWorldAligned`] — on a model with DH frames, up to
//! [`MAX_GROUP_JOINTS`] joints moving the frame; any other call, and the states left over
//! after the last full group, run the single-state functions state by state.
//!
//! On x86-64 with `std`, the groups run in a copy compiled for AVX2 when the processor has
//! it (detected at run time: four lanes are one register there, two with the SSE2
//! baseline). Rust never fuses `a·b + c` into one rounding, so every copy gives the same
//! bits.

use crate::error::{check_vector, check_workspace, Error, Result};
use crate::model::dh_frames::RightAngle;
use crate::model::frame::FrameId;
use crate::model::joint::{Joint, JointKind};
use crate::model::{Model, Reference};
use crate::spatial::lanes::{run_widest, LaneKernel, Lanes4};
use crate::spatial::se3::SE3;
use crate::storage::Storage;
use crate::workspace::Workspace;

use super::dh_steps::link_angles_lanes;
use super::jacobian::frame_jacobian_row_major;
use super::kinematics::frame_placement;

/// States per group: one AVX2 register of `f64` per number of the scalar code.
pub const GROUP: usize = 4;

/// Joints moving the frame up to which the group path runs: the joints' origins and axes
/// (`6 · GROUP` numbers each) wait on the stack for the frame's origin `o_n`.
pub const MAX_GROUP_JOINTS: usize = 16;

/// A 3-vector of each state of a group.
type Vec3<W> = [W; 3];

#[inline(always)]
fn scale<W: Lanes4>(a: W, v: Vec3<W>) -> Vec3<W> {
    [a * v[0], a * v[1], a * v[2]]
}

#[inline(always)]
fn add3<W: Lanes4>(u: Vec3<W>, v: Vec3<W>) -> Vec3<W> {
    [u[0] + v[0], u[1] + v[1], u[2] + v[2]]
}

/// `c u + s v` and `c v − s u`: the pair of columns `(u, v)` turned by `(c, s)`.
#[inline(always)]
fn turn_columns<W: Lanes4>(c: W, s: W, u: Vec3<W>, v: Vec3<W>) -> (Vec3<W>, Vec3<W>) {
    (
        core::array::from_fn(|i| c * u[i] + s * v[i]),
        core::array::from_fn(|i| c * v[i] - s * u[i]),
    )
}

/// Writes the poses (row-major 4 × 4, 16 numbers a state) and the Jacobians of `frame` in
/// `reference` (row-major 6 × dof, `6 · dof` numbers a state) of the states `qs` (one after
/// the other, `dof` numbers each) into `poses` and `jacobians`: state `s`'s are exactly
/// those of [`frame_jacobian_row_major`] on `qs[s · dof..]`, computed [`GROUP`] states at
/// a time where the module documentation says. `ws` is scratch (afterwards, its
/// `o_m_f[frame]` is the pose of a state of the batch, not necessarily the last).
///
/// An error for a state (not finite, say) is returned after the states before it are
/// written, as the state-by-state loop would.
///
/// # Example: three states of the lecture's planar 2R arm, `l1 = l2 = 1`
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference};
/// use limbkin_core::algo::kinematics_batch::frame_poses_and_jacobians;
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let qs = [0.0, 0.0, 0.0, 1.5707963267948966, 1.0, -1.0];
/// let (mut poses, mut jacobians) = ([0.0; 48], [0.0; 36]);
/// frame_poses_and_jacobians(&model, &mut ws, &qs, model.tip(), Reference::LocalWorldAligned,
///     &mut poses, &mut jacobians).unwrap();
/// // q = (0, 0): the tip at x = 2; rows vy = (l1 c1 + l2 c12, l2 c12) and ωz = (1, 1)
/// assert_eq!(poses[3], 2.0);
/// assert_eq!((jacobians[2], jacobians[3], jacobians[10], jacobians[11]), (2.0, 1.0, 1.0, 1.0));
/// // q = (0, π/2): the tip at (1, 1)
/// assert!((poses[16 + 3] - 1.0).abs() < 1e-15 && (poses[16 + 7] - 1.0).abs() < 1e-15);
/// // q = (1, −1): the second link points along x again, the tip at (1 + cos 1, sin 1)
/// assert!((poses[32 + 3] - (1.0 + 1f64.cos())).abs() < 1e-15);
/// ```
pub fn frame_poses_and_jacobians<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    frame: FrameId,
    reference: Reference,
    poses: &mut [f64],
    jacobians: &mut [f64],
) -> Result<()> {
    batch(
        model,
        ws,
        qs,
        frame,
        reference,
        Some(poses),
        Some(jacobians),
    )
}

/// The poses of `frame` (row-major 4 × 4, 16 numbers a state) at the states `qs` (one after
/// the other, `dof` numbers each) into `poses`: state `s`'s is exactly
/// [`frame_placement`]'s on `qs[s · dof..]`, [`GROUP`] states at a time on a model with DH
/// frames. Errors as [`frame_poses_and_jacobians`].
///
/// # Example: the lecture's planar 2R arm, `l1 = l2 = 1`
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace};
/// use limbkin_core::algo::kinematics_batch::frame_placements;
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let mut poses = [0.0; 80];
/// frame_placements(&model, &mut ws, &[0.0; 10], model.tip(), &mut poses).unwrap();
/// // five states at q = 0: the tip at x = l1 + l2 = 2 in each
/// assert!(poses.chunks(16).all(|p| p[3] == 2.0 && p[0] == 1.0 && p[15] == 1.0));
/// ```
pub fn frame_placements<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    frame: FrameId,
    poses: &mut [f64],
) -> Result<()> {
    batch(
        model,
        ws,
        qs,
        frame,
        Reference::LocalWorldAligned,
        Some(poses),
        None,
    )
}

/// The Jacobians of `frame` in `reference` (row-major 6 × dof, `6 · dof` numbers a state)
/// at the states `qs` into `jacobians`: state `s`'s exactly [`frame_jacobian_row_major`]'s,
/// [`GROUP`] states at a time where the module documentation says. Errors as
/// [`frame_poses_and_jacobians`].
///
/// # Example: the lecture's planar 2R arm, `l1 = l2 = 1`, at `q = (0, 0)` and `(0, π/2)`
/// ```
/// use limbkin_core::{DhConvention, DhJoint, Model, Workspace, Reference};
/// use limbkin_core::algo::kinematics_batch::frame_jacobians_row_major;
/// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
/// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
/// let mut ws = Workspace::new(&model);
/// let mut j = [0.0; 24];
/// let qs = [0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2];
/// frame_jacobians_row_major(&model, &mut ws, &qs, model.tip(), Reference::LocalWorldAligned,
///     &mut j).unwrap();
/// // vx = (−l1 s1 − l2 s12, −l2 s12): 0 at q = 0, −1 at (0, π/2)
/// assert_eq!((j[0], j[1]), (0.0, 0.0));
/// assert!((j[12] + 1.0).abs() < 1e-15 && (j[13] + 1.0).abs() < 1e-15);
/// ```
pub fn frame_jacobians_row_major<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    frame: FrameId,
    reference: Reference,
    jacobians: &mut [f64],
) -> Result<()> {
    batch(model, ws, qs, frame, reference, None, Some(jacobians))
}

/// The three batch functions: the outputs asked for (`None`: not wanted).
fn batch<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    frame: FrameId,
    reference: Reference,
    mut poses: Option<&mut [f64]>,
    mut jacobians: Option<&mut [f64]>,
) -> Result<()> {
    let f = model.frame(frame)?;
    check_workspace(model, ws)?;
    let n = model.dof();
    let len = |o: &Option<&mut [f64]>| o.as_ref().map(|o| o.len());
    // the states `qs` holds (a model without joints: as many as the outputs have room for)
    let states = qs
        .len()
        .checked_div(n)
        .unwrap_or_else(|| len(&poses).map_or(0, |l| l / 16));
    for (argument, got, per_state) in [
        ("qs", Some(qs.len()), n),
        ("poses", len(&poses), 16),
        ("jacobians", len(&jacobians), 6 * n),
    ] {
        match got {
            Some(got) if got != states * per_state => {
                return Err(Error::DimensionMismatch {
                    argument,
                    expected: states * per_state,
                    got,
                })
            }
            _ => {}
        }
    }
    let parent = f.parent;
    let grouped = parent > 0
        && parent <= MAX_GROUP_JOINTS
        && model.has_dh_frames()
        && (jacobians.is_none() || reference == Reference::LocalWorldAligned);
    let full = if grouped { states / GROUP * GROUP } else { 0 };
    let mut s = 0;
    if full > 0 {
        let joints = &model.joints()[..parent];
        let frame_in_dh = model.frame_in_dh(frame);
        while s < full {
            let q = &qs[n * s..n * (s + GROUP)];
            if q.chunks_exact(n).any(|q| check_vector("q", q, n).is_err()) {
                break; // the state-by-state loop below writes the states before the bad one
            }
            run_widest(Group {
                joints,
                frame_in_dh,
                n,
                q,
                poses: poses
                    .as_deref_mut()
                    .map(|p| &mut p[16 * s..16 * (s + GROUP)]),
                jacobians: jacobians
                    .as_deref_mut()
                    .map(|j| &mut j[6 * n * s..6 * n * (s + GROUP)]),
            });
            s += GROUP;
        }
    }
    for s in s..states {
        let q = &qs[n * s..n * (s + 1)];
        let pose = match jacobians.as_deref_mut() {
            Some(j) => {
                let j = &mut j[6 * n * s..6 * n * (s + 1)];
                *frame_jacobian_row_major(model, ws, q, frame, reference, j)?
            }
            None => frame_placement(model, ws, q, frame)?,
        };
        if let Some(p) = poses.as_deref_mut() {
            pose.write_row_major(&mut p[16 * s..16 * (s + 1)]);
        }
    }
    Ok(())
}

/// One group's work: [`GROUP`] finite states `q` (`n` numbers each) of a frame fixed to the
/// last of `joints` (placed `frame_in_dh` in its DH frame), and where their rows go.
struct Group<'a> {
    joints: &'a [Joint<f64>],
    frame_in_dh: &'a SE3<f64>,
    n: usize,
    q: &'a [f64],
    poses: Option<&'a mut [f64]>,
    jacobians: Option<&'a mut [f64]>,
}

impl LaneKernel for Group<'_> {
    #[inline(always)]
    fn run<W: Lanes4>(self) {
        group::<W>(self);
    }
}

/// The poses and LOCAL_WORLD_ALIGNED Jacobians of one [`Group`]:
/// [`frame_jacobian_row_major`]'s DH path, one lane per state.
#[inline(always)]
fn group<W: Lanes4>(work: Group<'_>) {
    let Group {
        joints,
        frame_in_dh,
        n,
        q,
        poses,
        jacobians,
    } = work;
    let parent = joints.len();
    debug_assert!(parent <= MAX_GROUP_JOINTS && parent <= n);
    // F_0 in the base frame, then F_k = F_{k-1} · Rx(α_k) Tx(a_k) Rz(θ_k) Tz(d_k)
    let base = &joints[0].dh.base_frame;
    let m = &base.rotation;
    let mut r: [Vec3<W>; 3] = core::array::from_fn(|c| {
        [
            W::splat(m[(0, c)]),
            W::splat(m[(1, c)]),
            W::splat(m[(2, c)]),
        ]
    });
    let t = &base.translation;
    let mut p: Vec3<W> = [W::splat(t.x), W::splat(t.y), W::splat(t.z)];
    // each joint's origin o_k and axis z_k, until o_n is known
    let mut origins = [[W::splat(0.0); 3]; MAX_GROUP_JOINTS];
    let mut axes = [[W::splat(0.0); 3]; MAX_GROUP_JOINTS];
    let zeros = [W::splat(0.0); MAX_GROUP_JOINTS];
    let (mut cos, mut sin, mut d) = (zeros, zeros, zeros);
    link_angles_lanes(joints, q, n, &mut cos, &mut sin, &mut d);
    for (k, joint) in joints.iter().enumerate() {
        let dh = &joint.dh;
        if k > 0 {
            // · Rx(α), then · Tx(a)
            let (r1, r2) = (r[1], r[2]);
            (r[1], r[2]) = match dh.twist {
                RightAngle::Zero => (r1, r2),
                RightAngle::Quarter => (r2, r1.map(|x| -x)),
                RightAngle::MinusQuarter => (r2.map(|x| -x), r1),
                RightAngle::Half => (r1.map(|x| -x), r2.map(|x| -x)),
                RightAngle::General => {
                    turn_columns(W::splat(dh.cos_alpha), W::splat(dh.sin_alpha), r1, r2)
                }
            };
            if dh.a != 0.0 {
                p = add3(p, scale(W::splat(dh.a), r[0]));
            }
        }
        // · Rz(θ), then · Tz(d)
        (r[0], r[1]) = turn_columns(cos[k], sin[k], r[0], r[1]);
        match joint.kind {
            JointKind::Revolute => {
                if dh.d0 != 0.0 {
                    p = add3(p, scale(d[k], r[2]));
                }
            }
            JointKind::Prismatic => {
                let moved = add3(p, scale(d[k], r[2]));
                p = core::array::from_fn(|i| W::where_nonzero(d[k], moved[i], p[i]));
            }
        }
        (origins[k], axes[k]) = (p, r[2]);
    }
    // the frame's origin o_n: F_n · (f in F_n), the sums of SE3::compose
    let bt = &frame_in_dh.translation;
    let (tx, ty, tz) = (W::splat(bt.x), W::splat(bt.y), W::splat(bt.z));
    let o_n: Vec3<W> = core::array::from_fn(|i| r[0][i] * tx + r[1][i] * ty + r[2][i] * tz + p[i]);
    if let Some(poses) = poses {
        let b = &frame_in_dh.rotation;
        let rotation: [[[f64; GROUP]; 3]; 3] = core::array::from_fn(|c| {
            let (b0, b1, b2) = (
                W::splat(b[(0, c)]),
                W::splat(b[(1, c)]),
                W::splat(b[(2, c)]),
            );
            core::array::from_fn(|i| (r[0][i] * b0 + r[1][i] * b1 + r[2][i] * b2).store())
        });
        let o_n = o_n.map(|x| x.store());
        for l in 0..GROUP {
            let pose = &mut poses[16 * l..16 * (l + 1)];
            for i in 0..3 {
                for c in 0..3 {
                    pose[4 * i + c] = rotation[c][i][l];
                }
                pose[4 * i + 3] = o_n[i][l];
            }
            pose[12..16].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
        }
    }
    let Some(jacobians) = jacobians else {
        return;
    };
    // the rows: [(o_k − o_n) × z_k; z_k] (revolute), [z_k; 0] (prismatic), 0 past the frame
    for (k, joint) in joints.iter().enumerate() {
        let z = axes[k];
        let (v, w) = match joint.kind {
            JointKind::Revolute => {
                let a: Vec3<W> = core::array::from_fn(|i| origins[k][i] - o_n[i]);
                let v = [
                    a[1] * z[2] - a[2] * z[1],
                    a[2] * z[0] - a[0] * z[2],
                    a[0] * z[1] - a[1] * z[0],
                ];
                (v, z)
            }
            JointKind::Prismatic => (z, [W::splat(0.0); 3]),
        };
        let (v, w) = (v.map(|x| x.store()), w.map(|x| x.store()));
        for l in 0..GROUP {
            let rows = &mut jacobians[6 * n * l..6 * n * (l + 1)];
            for i in 0..3 {
                rows[i * n + k] = v[i][l];
                rows[(3 + i) * n + k] = w[i][l];
            }
        }
    }
    for l in 0..GROUP {
        let rows = &mut jacobians[6 * n * l..6 * n * (l + 1)];
        for row in rows.chunks_exact_mut(n) {
            row[parent..].fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::{chain, models_with_random_chains};
    use crate::rng::SplitMix64;
    use crate::spatial::lanes;

    const REFERENCES: [Reference; 3] = [
        Reference::LocalWorldAligned,
        Reference::World,
        Reference::Local,
    ];

    /// The models: every built-in arm, a chain with every right-angle class of `θ0`, 40
    /// random chains of 1–9 joints, and one of 17 (past [`MAX_GROUP_JOINTS`]: state by state).
    fn models() -> std::vec::Vec<Model<f64>> {
        let mut rng = SplitMix64::new(21);
        let (mut models, _) = models_with_random_chains(&mut rng, 40);
        models.push(chain(&mut rng, 17));
        models
    }

    /// `states` random states in [−3, 3], with a huge angle (libm's lane) in some.
    fn states(model: &Model<f64>, states: usize, seed: u64) -> std::vec::Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        let n = model.dof();
        (0..states * n)
            .map(|k| {
                if k % 11 == 5 {
                    3.0e5 + k as f64
                } else {
                    rng.uniform(-3.0, 3.0)
                }
            })
            .collect()
    }

    /// State by state: [`frame_jacobian_row_major`] and the pose, row-major.
    fn one_by_one(
        model: &Model<f64>,
        qs: &[f64],
        frame: FrameId,
        reference: Reference,
    ) -> (std::vec::Vec<f64>, std::vec::Vec<f64>) {
        let n = model.dof();
        let mut ws = Workspace::new(model);
        let count = qs.len() / n;
        let (mut poses, mut jacs) = (vec![0.0; 16 * count], vec![0.0; 6 * n * count]);
        for s in 0..count {
            let jac = &mut jacs[6 * n * s..6 * n * (s + 1)];
            let q = &qs[n * s..n * (s + 1)];
            let m = frame_jacobian_row_major(model, &mut ws, q, frame, reference, jac).unwrap();
            m.write_row_major(&mut poses[16 * s..16 * (s + 1)]);
        }
        (poses, jacs)
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// Every model, frame, reference and batch size 0–9 (full groups and every remainder):
    /// the bits of the state-by-state loop. The group path must have run for most cases.
    #[test]
    fn a_batch_gives_the_bits_of_one_state_at_a_time() {
        let mut grouped = 0;
        for (m, model) in models().iter().enumerate() {
            let n = model.dof();
            let mut ws = Workspace::new(model);
            for (f, frame) in model.frames().iter().enumerate() {
                for reference in REFERENCES {
                    let count = (m + f) % 10;
                    let qs = states(model, count, (m * 100 + f) as u64);
                    let (poses, jacs) = one_by_one(model, &qs, FrameId(f), reference);
                    let (mut p, mut j) =
                        (vec![f64::NAN; 16 * count], vec![f64::NAN; 6 * n * count]);
                    frame_poses_and_jacobians(
                        model,
                        &mut ws,
                        &qs,
                        FrameId(f),
                        reference,
                        &mut p,
                        &mut j,
                    )
                    .unwrap();
                    assert!(
                        same_bits(&p, &poses),
                        "{} frame {f} {reference:?}: poses",
                        model.name()
                    );
                    assert!(
                        same_bits(&j, &jacs),
                        "{} frame {f} {reference:?}: Jacobians",
                        model.name()
                    );
                    // one output at a time: the same bits, and frame_placement's poses
                    let (mut p1, mut j1) =
                        (vec![f64::NAN; 16 * count], vec![f64::NAN; 6 * n * count]);
                    frame_placements(model, &mut ws, &qs, FrameId(f), &mut p1).unwrap();
                    frame_jacobians_row_major(model, &mut ws, &qs, FrameId(f), reference, &mut j1)
                        .unwrap();
                    assert!(
                        same_bits(&p1, &poses) && same_bits(&j1, &jacs),
                        "{}",
                        model.name()
                    );
                    let mut ws1 = Workspace::new(model);
                    for (k, q) in qs.chunks_exact(n.max(1)).enumerate() {
                        let m = frame_placement(model, &mut ws1, q, FrameId(f)).unwrap();
                        let mut want = [0.0; 16];
                        m.write_row_major(&mut want);
                        assert!(
                            same_bits(&p1[16 * k..16 * k + 16], &want),
                            "{}",
                            model.name()
                        );
                    }
                    let takes_groups = frame.parent > 0
                        && frame.parent <= MAX_GROUP_JOINTS
                        && model.has_dh_frames()
                        && reference == Reference::LocalWorldAligned;
                    grouped += usize::from(takes_groups && count >= GROUP);
                }
            }
        }
        assert!(grouped > 40, "the group path ran for only {grouped} cases");
    }

    /// Each register width on its own (portable arrays, SSE2, AVX when the processor has
    /// it): the same bits, including prismatic joints whose `d` is exactly zero in some lanes.
    #[test]
    fn every_register_width_gives_the_same_bits() {
        let mut models = models();
        models.retain(|m| m.has_dh_frames() && m.dof() <= MAX_GROUP_JOINTS);
        assert!(models.len() > 10);
        for (m, model) in models.iter().enumerate() {
            let n = model.dof();
            let tip = model.tip();
            let parent = model.frames()[tip.0].parent;
            let mut qs = states(model, GROUP, m as u64);
            for (k, joint) in model.joints().iter().enumerate() {
                if joint.kind == JointKind::Prismatic {
                    qs[k] = -joint.dh.d0; // d = d0 + q = 0 in lane 0
                }
            }
            let (poses, jacs) = one_by_one(model, &qs, tip, Reference::LocalWorldAligned);
            let joints = &model.joints()[..parent];
            let frame_in_dh = model.frame_in_dh(tip);
            let run = |kernel: &dyn Fn(Group<'_>)| {
                // both outputs, then each alone
                for (want_p, want_j) in [(true, true), (true, false), (false, true)] {
                    let (mut p, mut j) =
                        (vec![f64::NAN; 16 * GROUP], vec![f64::NAN; 6 * n * GROUP]);
                    kernel(Group {
                        joints,
                        frame_in_dh,
                        n,
                        q: &qs,
                        poses: want_p.then_some(&mut p[..]),
                        jacobians: want_j.then_some(&mut j[..]),
                    });
                    let p_ok = if want_p {
                        same_bits(&p, &poses)
                    } else {
                        p.iter().all(|x| x.is_nan())
                    };
                    let j_ok = if want_j {
                        same_bits(&j, &jacs)
                    } else {
                        j.iter().all(|x| x.is_nan())
                    };
                    assert!(p_ok && j_ok, "{} {want_p} {want_j}", model.name());
                }
            };
            run(&|g| group::<lanes::Portable>(g));
            #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
            run(&|g| group::<lanes::Sse2>(g));
            #[cfg(all(feature = "std", target_arch = "x86_64", target_feature = "sse2"))]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 detected on the line above.
                #[allow(unsafe_code)]
                run(&|g| unsafe { lanes::run_avx2(g) });
            }
        }
    }

    /// A non-finite state: the error names it, the states before it are written (as the
    /// state-by-state loop would), the ones after it are not.
    #[test]
    fn a_bad_state_stops_the_batch_after_the_states_before_it() {
        let model: Model<f64> = crate::robots::panda().unwrap();
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let lwa = Reference::LocalWorldAligned;
        for bad in [0, 3, 5, 9] {
            let mut qs = states(&model, 10, 1);
            qs[bad * n + 2] = f64::NAN;
            let (mut p, mut j) = (vec![7.0; 160], vec![7.0; 60 * n]);
            let err =
                frame_poses_and_jacobians(&model, &mut ws, &qs, model.tip(), lwa, &mut p, &mut j)
                    .unwrap_err();
            assert_eq!(
                err,
                Error::NonFinite {
                    argument: "q",
                    index: 2
                }
            );
            let (poses, jacs) = one_by_one(&model, &qs[..bad * n], model.tip(), lwa);
            assert!(same_bits(&p[..16 * bad], &poses) && same_bits(&j[..6 * n * bad], &jacs));
            assert!(
                p[16 * bad..]
                    .iter()
                    .chain(&j[6 * n * bad..])
                    .all(|&x| x == 7.0),
                "bad {bad}"
            );
        }
    }

    /// Wrong lengths, an unknown frame and another model's workspace are refused, and
    /// nothing is written.
    #[test]
    fn wrong_shapes_frames_and_workspaces_are_refused() {
        let model: Model<f64> = crate::robots::ur5().unwrap();
        let other: Model<f64> = crate::robots::panda().unwrap();
        let n = model.dof();
        let lwa = Reference::LocalWorldAligned;
        let qs = states(&model, 4, 2);
        let mut ws = Workspace::new(&model);
        let (mut p, mut j) = (vec![7.0; 64], vec![7.0; 24 * n]);
        let mismatch =
            |argument: &'static str, expected: usize, got: usize| Error::DimensionMismatch {
                argument,
                expected,
                got,
            };
        let call = |ws: &mut Workspace<f64>, qs: &[f64], p: &mut [f64], j: &mut [f64]| {
            frame_poses_and_jacobians(&model, ws, qs, model.tip(), lwa, p, j).unwrap_err()
        };
        assert_eq!(
            call(&mut ws, &qs[..4 * n - 1], &mut p, &mut j),
            mismatch("qs", 3 * n, 4 * n - 1)
        );
        assert_eq!(
            call(&mut ws, &qs, &mut p[..63], &mut j),
            mismatch("poses", 64, 63)
        );
        assert_eq!(
            call(&mut ws, &qs, &mut p, &mut j[1..]),
            mismatch("jacobians", 24 * n, 24 * n - 1)
        );
        let mut wrong = Workspace::new(&other);
        let err =
            frame_poses_and_jacobians(&model, &mut wrong, &qs, model.tip(), lwa, &mut p, &mut j);
        assert!(matches!(err, Err(Error::DimensionMismatch { .. })));
        let err =
            frame_poses_and_jacobians(&model, &mut ws, &qs, FrameId(999), lwa, &mut p, &mut j);
        assert!(err.is_err());
        assert!(p.iter().chain(&j).all(|&x| x == 7.0));
    }
}
