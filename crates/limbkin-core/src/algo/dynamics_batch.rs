//! Inverse dynamics, nonlinear effects, gravity torques and the mass matrix for a batch of
//! states, four states at a time: what a batch of [`rnea`], [`nonlinear_effects`],
//! [`gravity_torques`] or [`crba`] calls returns, bit for bit.
//!
//! The recursions in the links' DH frames ([`rnea`](super::rnea)'s and
//! [`crba`](super::crba)'s module documentation) are written once for any arithmetic type
//! (`rnea_dh_steps`, `gravity_dh_steps`, `crba_dh_steps`);
//! here they run with each number a register of four lanes, one lane per state, as the
//! kinematics batch does ([`kinematics_batch`](super::kinematics_batch)): the link angles
//! by the same lane kernel, every other operation that of the one-state code in its order,
//! so each state's result is that of the single call on that state alone. On a model
//! without DH frames, with more than [`MAX_GROUP_JOINTS`] joints, and for the states after
//! the last full group, the single calls run state by state.

use crate::error::{check_vector, check_workspace, Error, Result};
use crate::model::joint::Joint;
use crate::model::Model;
use crate::spatial::lanes::{run_widest, LaneKernel, Lanes4};
use crate::storage::{MatrixBuf, Storage, VectorBuf};
use crate::workspace::Workspace;

use super::crba::{crba, crba_dh_steps};
use super::dh_steps::link_angles_lanes;
use super::kinematics_batch::{GROUP, MAX_GROUP_JOINTS};
use super::rnea::{gravity_dh_steps, gravity_torques, nonlinear_effects, rnea, rnea_dh_steps};

/// `τ = ID(q, q̇, q̈)` of the states `qs`, `qds`, `qdds` (each the states one after the
/// other, `dof` numbers each) into `taus`: state `s`'s is exactly
/// [`rnea`]`(model, ws, q_s, q̇_s, q̈_s, &[])`'s, four states at a time where the module
/// documentation says. `ws` is scratch. An error for a state (not finite, say) is returned
/// after the states before it are written, as the state-by-state loop would.
///
/// # Example: five states of the lecture's planar 2R arm at rest
/// ```
/// use limbkin_core::{robots, Model, Workspace};
/// use limbkin_core::algo::dynamics_batch::rnea_batch;
/// let model: Model<f64> = robots::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut ws = Workspace::new(&model);
/// let qs = [0.0, 0.0, 0.5, -0.5, 1.0, 1.0, -2.0, 0.3, 3.0, 0.0];
/// let mut taus = [1.0; 10];
/// rnea_batch(&model, &mut ws, &qs, &[0.0; 10], &[0.0; 10], &mut taus).unwrap();
/// let tau = limbkin_core::algo::rnea::rnea(&model, &mut ws, &qs[8..], &[0.0; 2],
///     &[0.0; 2], &[]).unwrap();
/// assert_eq!(&taus[8..], tau.as_slice());
/// ```
pub fn rnea_batch<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    qds: &[f64],
    qdds: &[f64],
    taus: &mut [f64],
) -> Result<()> {
    batch(model, ws, Quantity::Rnea { qds, qdds }, qs, taus)
}

/// `h(q, q̇) = C(q, q̇) q̇ + g(q)` of the states `qs`, `qds` into `taus`: state `s`'s is
/// exactly [`nonlinear_effects`]'s (errors as [`rnea_batch`]).
///
/// # Example
/// ```
/// use limbkin_core::{robots, Model, Workspace};
/// use limbkin_core::algo::{dynamics_batch::nonlinear_effects_batch, rnea::nonlinear_effects};
/// let model: Model<f64> = robots::panda().unwrap();
/// let mut ws = Workspace::new(&model);
/// let qs: Vec<f64> = (0..35).map(|k| (k as f64 * 0.37).sin()).collect(); // five states
/// let mut taus = vec![0.0; 35];
/// nonlinear_effects_batch(&model, &mut ws, &qs, &qs, &mut taus).unwrap();
/// let h = nonlinear_effects(&model, &mut ws, &qs[28..], &qs[28..]).unwrap();
/// assert_eq!(&taus[28..], h.as_slice());
/// ```
pub fn nonlinear_effects_batch<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    qds: &[f64],
    taus: &mut [f64],
) -> Result<()> {
    batch(model, ws, Quantity::Nonlinear { qds }, qs, taus)
}

/// `g(q)` of the states `qs` into `taus`: state `s`'s is exactly [`gravity_torques`]'s
/// (errors as [`rnea_batch`]).
///
/// # Example
/// ```
/// use limbkin_core::{robots, Model, Workspace};
/// use limbkin_core::algo::{dynamics_batch::gravity_torques_batch, rnea::gravity_torques};
/// let model: Model<f64> = robots::ur5().unwrap();
/// let mut ws = Workspace::new(&model);
/// let qs: Vec<f64> = (0..30).map(|k| (k as f64 * 0.7).cos()).collect(); // five states
/// let mut taus = vec![0.0; 30];
/// gravity_torques_batch(&model, &mut ws, &qs, &mut taus).unwrap();
/// assert_eq!(&taus[..6], gravity_torques(&model, &mut ws, &qs[..6]).unwrap().as_slice());
/// ```
pub fn gravity_torques_batch<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    taus: &mut [f64],
) -> Result<()> {
    batch(model, ws, Quantity::Gravity, qs, taus)
}

/// The mass matrices `M(q)` of the states `qs` into `mass_matrices` (`dof × dof` numbers a
/// state, row-major; `M` is symmetric, both triangles written): state `s`'s is exactly
/// [`crba`]'s (errors as [`rnea_batch`]).
///
/// # Example
/// ```
/// use limbkin_core::{robots, Model, Workspace};
/// use limbkin_core::algo::{crba::crba, dynamics_batch::mass_matrix_batch};
/// let model: Model<f64> = robots::panda().unwrap();
/// let mut ws = Workspace::new(&model);
/// let qs: Vec<f64> = (0..35).map(|k| (k as f64 * 0.37).sin()).collect(); // five states
/// let mut ms = vec![0.0; 5 * 49];
/// mass_matrix_batch(&model, &mut ws, &qs, &mut ms).unwrap();
/// let m = crba(&model, &mut ws, &qs[7..14]).unwrap();
/// assert!((0..7).all(|r| (0..7).all(|c| ms[49 + 7 * r + c] == m[(r, c)])));
/// ```
pub fn mass_matrix_batch<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    qs: &[f64],
    mass_matrices: &mut [f64],
) -> Result<()> {
    batch(model, ws, Quantity::MassMatrix, qs, mass_matrices)
}

/// What a batch computes, with the inputs beyond `q` it takes (the states one after the
/// other).
#[derive(Clone, Copy)]
enum Quantity<'a> {
    Rnea {
        qds: &'a [f64],
        qdds: &'a [f64],
    },
    Nonlinear {
        qds: &'a [f64],
    },
    Gravity,
    /// `M(q)`, `dof²` numbers a state (the others: `dof` torques).
    MassMatrix,
}

impl<'a> Quantity<'a> {
    /// Which recursion the group kernel runs.
    fn kernel(self) -> Kernel {
        match self {
            Quantity::Rnea { .. } | Quantity::Nonlinear { .. } => Kernel::Rnea,
            Quantity::Gravity => Kernel::Gravity,
            Quantity::MassMatrix => Kernel::Crba,
        }
    }

    /// The inputs beyond `q`, with their names: `(q̇, q̈)`.
    fn inputs(self) -> [Option<(&'static str, &'a [f64])>; 2] {
        match self {
            Quantity::Rnea { qds, qdds } => [Some(("qd", qds)), Some(("qdd", qdds))],
            Quantity::Nonlinear { qds } => [Some(("qd", qds)), None],
            Quantity::Gravity | Quantity::MassMatrix => [None, None],
        }
    }

    /// Output numbers per state for `n` joints.
    fn width(self, n: usize) -> usize {
        match self {
            Quantity::MassMatrix => n * n,
            _ => n,
        }
    }

    /// The single call on state `s` (`n` numbers a state), into `tau` (its output row).
    fn single<S: Storage>(
        self,
        model: &Model<f64, S>,
        ws: &mut Workspace<f64, S>,
        q: &[f64],
        (s, n): (usize, usize),
        tau: &mut [f64],
    ) -> Result<()> {
        let state = |x: &'a [f64]| &x[n * s..n * (s + 1)];
        let torques = match self {
            Quantity::Rnea { qds, qdds } => rnea(model, ws, q, state(qds), state(qdds), &[])?,
            Quantity::Nonlinear { qds } => nonlinear_effects(model, ws, q, state(qds))?,
            Quantity::Gravity => gravity_torques(model, ws, q)?,
            Quantity::MassMatrix => {
                // M(r, c) at c · ld + r in the workspace, row-major out
                let (m, ld) = crba(model, ws, q)?.raw();
                for (r, row) in tau.chunks_exact_mut(n).enumerate() {
                    for (c, x) in row.iter_mut().enumerate() {
                        *x = m[c * ld + r];
                    }
                }
                return Ok(());
            }
        };
        tau.copy_from_slice(torques.as_slice());
        Ok(())
    }
}

/// The four batch functions.
fn batch<S: Storage>(
    model: &Model<f64, S>,
    ws: &mut Workspace<f64, S>,
    quantity: Quantity<'_>,
    qs: &[f64],
    out: &mut [f64],
) -> Result<()> {
    check_workspace(model, ws)?;
    let n = model.dof();
    let states = qs.len().checked_div(n).unwrap_or(0);
    let inputs = quantity.inputs();
    let width = quantity.width(n);
    let output = match quantity {
        Quantity::MassMatrix => "mass_matrices",
        _ => "taus",
    };
    let lengths = [("qs", qs.len(), n), (output, out.len(), width)]
        .into_iter()
        .chain(inputs.iter().flatten().map(|&(name, x)| (name, x.len(), n)));
    for (argument, got, per_state) in lengths {
        if got != states * per_state {
            return Err(Error::DimensionMismatch {
                argument,
                expected: states * per_state,
                got,
            });
        }
    }
    let grouped = model.has_dh_frames() && n <= MAX_GROUP_JOINTS;
    let full = if grouped { states / GROUP * GROUP } else { 0 };
    let g = model
        .joints()
        .first()
        .map(|j| j.dh.base_frame.rotation.tr_mul(model.gravity()));
    let mut s = 0;
    while s < full {
        let span = n * s..n * (s + GROUP);
        let finite = |x: &[f64]| x.chunks_exact(n).all(|x| check_vector("q", x, n).is_ok());
        if !finite(&qs[span.clone()])
            || !inputs
                .iter()
                .flatten()
                .all(|(_, x)| finite(&x[span.clone()]))
        {
            break; // the state-by-state loop below writes the states before the bad one
        }
        let [qd, qdd] = inputs.map(|x| x.map(|(_, x)| &x[span.clone()]));
        run_widest(Group {
            joints: model.joints(),
            g: g.map_or([0.0; 3], |g| [g.x, g.y, g.z]),
            n,
            q: &qs[span.clone()],
            qd,
            qdd,
            which: quantity.kernel(),
            taus: &mut out[width * s..width * (s + GROUP)],
        });
        s += GROUP;
    }
    for s in s..states {
        let q = &qs[n * s..n * (s + 1)];
        quantity.single(model, ws, q, (s, n), &mut out[width * s..width * (s + 1)])?;
    }
    Ok(())
}

/// One group's work: the torques or mass matrices of [`GROUP`] finite states (`n` numbers
/// each) into `taus`.
struct Group<'a> {
    joints: &'a [Joint<f64>],
    /// Gravity in `F_0`'s axes.
    g: [f64; 3],
    n: usize,
    q: &'a [f64],
    qd: Option<&'a [f64]>,
    qdd: Option<&'a [f64]>,
    which: Kernel,
    /// The output rows: `n` numbers a state, `n²` for the mass matrix.
    taus: &'a mut [f64],
}

/// The recursion of a group, as the single call chooses it.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Kernel {
    /// [`rnea_dh_steps`] (`q̈ = 0` for the nonlinear effects).
    Rnea,
    /// [`gravity_dh_steps`], as [`gravity_torques`] runs.
    Gravity,
    /// [`crba_dh_steps`].
    Crba,
}

impl LaneKernel for Group<'_> {
    #[inline(always)]
    fn run<W: Lanes4>(self) {
        let n = self.n;
        let joints = &self.joints[..n];
        let zeros = [W::splat(0.0); MAX_GROUP_JOINTS];
        let (mut cos, mut sin, mut d) = (zeros, zeros, zeros);
        link_angles_lanes(joints, self.q, n, &mut cos, &mut sin, &mut d);
        let angles = (&cos[..n], &sin[..n], &d[..n]);
        let mut tau = zeros;
        let mut scratch = [W::splat(0.0); 6 * MAX_GROUP_JOINTS];
        let scratch = &mut scratch[..6 * n];
        if self.which == Kernel::Crba {
            let mut m = [W::splat(0.0); MAX_GROUP_JOINTS * MAX_GROUP_JOINTS];
            crba_dh_steps(joints, angles, scratch, (&mut m[..n * n], n));
            // M(r, c) at c n + r (symmetric): state l's row r, column c
            for (k, x) in m[..n * n].iter().enumerate() {
                let (c, r) = (k / n, k % n);
                for (l, x) in x.store().into_iter().enumerate() {
                    self.taus[l * n * n + r * n + c] = x;
                }
            }
            return;
        }
        if self.which == Kernel::Gravity {
            gravity_dh_steps(joints, self.g, angles, scratch, &mut tau[..n]);
        } else {
            let gather = |x: &[f64]| {
                let mut lanes = zeros;
                for (k, lane) in lanes[..n].iter_mut().enumerate() {
                    *lane = W::gather(&x[k..], n);
                }
                lanes
            };
            let (qd, qdd) = (self.qd.map(gather), self.qdd.map(gather));
            let (qd, qdd) = (qd.as_ref().map(|x| &x[..n]), qdd.as_ref().map(|x| &x[..n]));
            rnea_dh_steps(joints, self.g, angles, qd, qdd, scratch, &mut tau[..n]);
        }
        for (k, t) in tau[..n].iter().enumerate() {
            for (l, x) in t.store().into_iter().enumerate() {
                self.taus[l * n + k] = x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::{chain, models_with_random_chains};
    use crate::rng::SplitMix64;
    use crate::spatial::lanes;

    /// Every built-in arm, 40 random chains of 1–9 joints, one of 17 (state by state).
    fn models() -> std::vec::Vec<Model<f64>> {
        let mut rng = SplitMix64::new(33);
        let (mut models, _) = models_with_random_chains(&mut rng, 40);
        models.push(chain(&mut rng, 17));
        models
    }

    fn states(n: usize, count: usize, seed: u64, r: f64) -> std::vec::Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        (0..n * count)
            .map(|k| {
                if k % 13 == 7 {
                    2.0e5 + k as f64
                } else {
                    rng.uniform(-r, r)
                }
            })
            .collect()
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// Each batch function against its single call on every state, batch sizes 0–9, with
    /// armatures: bit for bit (the mass matrices in both triangles).
    #[test]
    fn a_batch_gives_the_bits_of_the_single_calls() {
        let mut grouped = 0;
        for (m, mut model) in models().into_iter().enumerate() {
            if m % 3 == 0 {
                for k in 0..model.dof() {
                    let mut d = model.joint_dynamics(k);
                    d.armature = 0.1 * (k + 1) as f64;
                    model.set_joint_dynamics(k, d).unwrap();
                }
            }
            let n = model.dof();
            let mut ws = Workspace::new(&model);
            let count = m % 10;
            let (q, qd, qdd) = (
                states(n, count, 3 * m as u64, 3.0),
                states(n, count, 1, 2.0),
                states(n, count, 2, 5.0),
            );
            let mut want = [
                vec![0.0; n * count],
                vec![0.0; n * count],
                vec![0.0; n * count],
            ];
            let mut want_m = vec![0.0; n * n * count];
            for s in 0..count {
                let x = |v: &[f64]| v[n * s..n * (s + 1)].to_vec();
                let rows = n * s..n * (s + 1);
                want[0][rows.clone()].copy_from_slice(
                    rnea(&model, &mut ws, &x(&q), &x(&qd), &x(&qdd), &[])
                        .unwrap()
                        .as_slice(),
                );
                want[1][rows.clone()].copy_from_slice(
                    nonlinear_effects(&model, &mut ws, &x(&q), &x(&qd))
                        .unwrap()
                        .as_slice(),
                );
                want[2][rows]
                    .copy_from_slice(gravity_torques(&model, &mut ws, &x(&q)).unwrap().as_slice());
                let mm = crba(&model, &mut ws, &x(&q)).unwrap();
                for r in 0..n {
                    for c in 0..n {
                        want_m[n * n * s + n * r + c] = mm[(r, c)];
                    }
                }
            }
            let mut got_m = vec![f64::NAN; n * n * count];
            mass_matrix_batch(&model, &mut ws, &q, &mut got_m).unwrap();
            assert!(
                same_bits(&got_m, &want_m),
                "{}: mass matrices",
                model.name()
            );
            let mut got = [
                vec![f64::NAN; n * count],
                vec![f64::NAN; n * count],
                vec![f64::NAN; n * count],
            ];
            rnea_batch(&model, &mut ws, &q, &qd, &qdd, &mut got[0]).unwrap();
            nonlinear_effects_batch(&model, &mut ws, &q, &qd, &mut got[1]).unwrap();
            gravity_torques_batch(&model, &mut ws, &q, &mut got[2]).unwrap();
            for (which, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    same_bits(g, w),
                    "{} ({which}): {g:?} vs {w:?}",
                    model.name()
                );
            }
            grouped +=
                usize::from(model.has_dh_frames() && n <= MAX_GROUP_JOINTS && count >= GROUP);
        }
        assert!(grouped > 20, "the group path ran for only {grouped} models");
    }

    /// Each register width on its own gives the same bits, for each of the four kernels.
    #[test]
    fn every_register_width_gives_the_same_bits() {
        let model: Model<f64> = crate::robots::panda().unwrap();
        let n = model.dof();
        let (q, qd, qdd) = (
            states(n, GROUP, 5, 3.0),
            states(n, GROUP, 6, 2.0),
            states(n, GROUP, 7, 5.0),
        );
        let g = model.joints()[0]
            .dh
            .base_frame
            .rotation
            .tr_mul(model.gravity());
        let cases = [
            Quantity::Rnea {
                qds: &qd,
                qdds: &qdd,
            },
            Quantity::Nonlinear { qds: &qd },
            Quantity::Gravity,
            Quantity::MassMatrix,
        ];
        for torques in cases {
            let [qd, qdd] = torques.inputs().map(|x| x.map(|(_, x)| x));
            let which = torques.kernel();
            let width = torques.width(n);
            let mut want = vec![f64::NAN; width * GROUP];
            batch(&model, &mut Workspace::new(&model), torques, &q, &mut want).unwrap();
            let run = |kernel: &dyn Fn(Group<'_>)| {
                let mut taus = vec![f64::NAN; width * GROUP];
                kernel(Group {
                    joints: model.joints(),
                    g: [g.x, g.y, g.z],
                    n,
                    q: &q,
                    qd,
                    qdd,
                    which,
                    taus: &mut taus,
                });
                assert!(same_bits(&taus, &want), "{which:?} {}", qdd.is_some());
            };
            run(&|k| k.run::<lanes::Portable>());
            #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
            run(&|k| k.run::<lanes::Sse2>());
            #[cfg(all(feature = "std", target_arch = "x86_64", target_feature = "sse2"))]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 detected on the line above.
                #[allow(unsafe_code)]
                run(&|k| unsafe { lanes::run_avx2(k) });
            }
        }
    }

    /// A non-finite input stops the batch after the states before it, with the single
    /// call's error; wrong lengths are refused before anything is written.
    #[test]
    fn bad_inputs_are_refused_in_order() {
        let model: Model<f64> = crate::robots::ur5().unwrap();
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        for (bad_state, which) in [(0, 0), (5, 1), (6, 2), (9, 1)] {
            let mut x = [
                states(n, 10, 1, 1.0),
                states(n, 10, 2, 1.0),
                states(n, 10, 3, 1.0),
            ];
            x[which][bad_state * n + 1] = f64::INFINITY;
            let mut taus = vec![7.0; 10 * n];
            let err = rnea_batch(&model, &mut ws, &x[0], &x[1], &x[2], &mut taus).unwrap_err();
            let argument = ["q", "qd", "qdd"][which];
            assert_eq!(err, Error::NonFinite { argument, index: 1 });
            for s in 0..bad_state {
                let r = n * s..n * (s + 1);
                let want = rnea(
                    &model,
                    &mut ws,
                    &x[0][r.clone()],
                    &x[1][r.clone()],
                    &x[2][r.clone()],
                    &[],
                )
                .unwrap();
                assert!(same_bits(&taus[r], want.as_slice()));
            }
            assert!(taus[n * bad_state..].iter().all(|&t| t == 7.0));
        }
        let q = states(n, 4, 1, 1.0);
        let mut taus = vec![7.0; 4 * n];
        let err = rnea_batch(&model, &mut ws, &q, &q[1..], &q, &mut taus).unwrap_err();
        assert_eq!(
            err,
            Error::DimensionMismatch {
                argument: "qd",
                expected: 4 * n,
                got: 4 * n - 1
            }
        );
        let mut ms = vec![7.0; 4 * n * n];
        let err = mass_matrix_batch(&model, &mut ws, &q, &mut ms[1..]).unwrap_err();
        let (expected, got) = (4 * n * n, 4 * n * n - 1);
        assert_eq!(
            err,
            Error::DimensionMismatch {
                argument: "mass_matrices",
                expected,
                got
            }
        );
        assert!(ms.iter().all(|&m| m == 7.0));
        let err = gravity_torques_batch(&model, &mut ws, &q, &mut taus[1..]).unwrap_err();
        assert_eq!(
            err,
            Error::DimensionMismatch {
                argument: "taus",
                expected: 4 * n,
                got: 4 * n - 1
            }
        );
        let mut other = Workspace::new(&crate::robots::panda::<f64, crate::Heap>().unwrap());
        assert!(gravity_torques_batch(&model, &mut other, &q, &mut taus).is_err());
        assert!(taus.iter().all(|&t| t == 7.0));
    }
}
