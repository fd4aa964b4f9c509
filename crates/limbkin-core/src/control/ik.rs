//! Inverse kinematics: the joint positions that put a frame at a target position,
//! orientation or pose, by damped least squares with error-scaled damping.
//!
//! With the error `e = [p_d − p; log(R_d Rᵀ)]` (base axes, the orientation part as a
//! rotation vector), the LOCAL_WORLD_ALIGNED Jacobian `J` of the task rows and
//! `E = ½ eᵀ e`, each Levenberg–Marquardt iteration solves
//! ```text
//! (Jᵀ J + λ I) Δq = Jᵀ e,      λ = E + w_n        (Sugihara 2011, "error-damped LM")
//!                              λ = λ₀ E            (Chan & Lawrence 1988)
//! ```
//! and accepts `q + Δq` (kept within the joint limits: an angle past a limit is moved back
//! by whole turns where it fits, else projected onto the limit) when it lowers `E`; otherwise
//! the damping grows tenfold and the step is tried again (Levenberg's rule: after a
//! success it halves, down to 10⁻⁶ of the rule's value, so that the last
//! iterations are Gauss–Newton steps and converge quadratically to 1e-9). An attempt
//! whose `E` does not halve within 4 iterations is stalled (a local minimum, or pressed
//! against a limit) and gives way to a restart; after 10 restarts the window grows to 20
//! iterations, for the rare targets that need slow progress. When an attempt stalls or runs
//! out of iterations, the solver restarts from a random configuration within the limits
//! (seeded, so a solve is reproducible). Both damping rules are those the Robotics
//! Toolbox for Python benchmarks as its fastest numerical IK (Haviland & Corke 2023).

use crate::algo::cholesky::{solve_damped_small, solve_spd_in_place, SMALL_SPD};
use crate::algo::jacobian::frame_jacobian_checked;
use crate::error::{Error, Result};
use crate::model::frame::FrameId;
use crate::model::{Model, Reference};
use crate::rng::SplitMix64;
use crate::spatial::{rotation::log3, se3::SE3};
use crate::storage::{DefaultStorage, JacobianBuf, MatrixBuf, Storage, VectorBuf};
use crate::workspace::Workspace;
use crate::Real;
use nalgebra::Vector6;

/// What the target constrains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkTask {
    /// The frame's origin only (3 rows).
    Position,
    /// The frame's orientation only (3 rows).
    Orientation,
    /// Both (6 rows).
    Pose,
}

/// The damping rule of the Levenberg–Marquardt step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkDamping<T: Real> {
    /// `λ = E + w_n` (Sugihara 2011); `w_n` small (default `1e-3`).
    Sugihara {
        /// The constant term.
        w_n: T,
    },
    /// `λ = λ₀ E` (Chan & Lawrence 1988).
    Chan {
        /// The scale (default `1.0`).
        lambda0: T,
    },
}

/// The damping multiplier of an attempt's first step: the rule's own damping (×[`RAISE`]
/// after a rejection, ÷[`RELAX`] after a success, floor 1e-6).
const INITIAL_BOOST: f64 = 1.0;
/// The damping's growth after a rejected step.
const RAISE: f64 = 10.0;
/// The damping's shrink after an accepted step. 2 rather than Levenberg's 10: the median
/// solve (`ik_report`, random starts, 3,000 targets) takes 21 iterations instead of 25 on
/// the UR5 and 31 instead of 36 on the Panda (3 and 1.5 need more), with the same success.
const RELAX: f64 = 2.0;
/// Iterations over which `E` must at least halve, else the attempt restarts (4: the fewest
/// median iterations on UR5 and Panda among 3–8 with [`RELAX`] = 2, see BENCHMARKS.md).
const STALL_WINDOW: usize = 4;

/// Restarts after which an attempt is given [`PATIENT_STALL_WINDOW`] iterations to halve `E`.
const PATIENT_AFTER: usize = 10;
/// The stall window of the later attempts.
const PATIENT_STALL_WINDOW: usize = 20;

/// Solver options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkConfig<T: Real> {
    /// What the target constrains.
    pub task: IkTask,
    /// Position tolerance (m).
    pub tol_position: T,
    /// Orientation tolerance (rad).
    pub tol_orientation: T,
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Random restarts after the first attempt.
    pub restarts: usize,
    /// Seed of the restarts.
    pub seed: u64,
    /// Damping rule.
    pub damping: IkDamping<T>,
    /// Keep `q` within the position limits after each step: a revolute angle past a limit
    /// moved back by whole turns where it fits (the same pose), else projected onto it.
    pub respect_limits: bool,
}

impl<T: Real> Default for IkConfig<T> {
    /// Pose task, 1e-9 m and 1e-9 rad, 100 iterations, 50 restarts, seed 0, Sugihara
    /// damping with `w_n = 1e-3`, within the limits.
    fn default() -> Self {
        Self {
            task: IkTask::Pose,
            tol_position: nalgebra::convert(1e-9),
            tol_orientation: nalgebra::convert(1e-9),
            max_iterations: 100,
            restarts: 50,
            seed: 0,
            damping: IkDamping::Sugihara {
                w_n: nalgebra::convert(1e-3),
            },
            respect_limits: true,
        }
    }
}

/// The outcome of a solve (also returned when it fails).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkReport<T: Real> {
    /// Both residuals are within the tolerances.
    pub converged: bool,
    /// Iterations done over all attempts.
    pub iterations: usize,
    /// Restarts used.
    pub restarts: usize,
    /// `|p_d − p|` at the returned `q` (m).
    pub position_error: T,
    /// `|log(R_d Rᵀ)|` at the returned `q` (rad).
    pub orientation_error: T,
}

/// A reusable IK solver: owns its workspace and its scratch, so a solve allocates nothing
/// (in heap storage, [`IkSolver::new`] allocates once).
#[derive(Clone, Debug)]
pub struct IkSolver<T: Real, S: Storage = DefaultStorage> {
    /// Options.
    pub config: IkConfig<T>,
    ws: Workspace<T, S>,
    /// `Jᵀ J` at the current iterate (its lower triangle): kept, so that a rejected trial
    /// costs a new damping and a solve, not a new Jacobian.
    jtj: S::Matrix<T>,
    /// `Jᵀ e` at the current iterate.
    jte: S::Vector<T>,
    /// `Jᵀ J + λ I`, then its Cholesky factor (above [`SMALL_SPD`] joints; below, on the
    /// stack).
    normal: S::Matrix<T>,
    /// `Jᵀ e`, then the step `Δq`.
    step: S::Vector<T>,
    /// The current iterate.
    q: S::Vector<T>,
    /// The trial iterate.
    trial: S::Vector<T>,
}

impl<T: Real, S: Storage> IkSolver<T, S> {
    /// A solver for `model`.
    pub fn new(model: &Model<T, S>, config: IkConfig<T>) -> Self {
        let n = model.dof();
        let v =
            || S::Vector::<T>::zeros(n).unwrap_or_else(|| S::Vector::<T>::zeros(0).expect("empty"));
        let m =
            || S::Matrix::<T>::zeros(n).unwrap_or_else(|| S::Matrix::<T>::zeros(0).expect("empty"));
        Self {
            config,
            ws: Workspace::new(model),
            jtj: m(),
            jte: v(),
            normal: m(),
            step: v(),
            q: v(),
            trial: v(),
        }
    }

    /// Solves for `frame` reaching `target` (a pose in the base frame; for
    /// [`IkTask::Position`] only its translation counts, for [`IkTask::Orientation`] only
    /// its rotation), starting from `q0`, writing the best `q` found into `q_out`. A solve
    /// that does not converge still returns its report (and the best `q`).
    ///
    /// # Example: a planar 2R arm reaching (1, 1)
    /// ```
    /// use limbkin_core::{DhConvention, DhJoint, Model, SE3};
    /// use limbkin_core::control::ik::{IkConfig, IkSolver, IkTask};
    /// use nalgebra::Vector3;
    /// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
    /// let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
    /// let config = IkConfig { task: IkTask::Position, ..IkConfig::default() };
    /// let mut ik = IkSolver::new(&model, config);
    /// let mut q = [0.0; 2];
    /// let target = SE3::from_translation(Vector3::new(1.0, 1.0, 0.0));
    /// let report = ik.solve(&model, &target, model.tip(), &[0.3, 0.5], &mut q).unwrap();
    /// assert!(report.converged && report.position_error < 1e-9);
    /// // (1, 1) is reached with the elbow at ±90°
    /// assert!((q[1].abs() - core::f64::consts::FRAC_PI_2).abs() < 1e-8);
    /// ```
    pub fn solve(
        &mut self,
        model: &Model<T, S>,
        target: &SE3<T>,
        frame: FrameId,
        q0: &[T],
        q_out: &mut [T],
    ) -> Result<IkReport<T>> {
        let n = model.dof();
        model.frame(frame)?;
        crate::error::check_state(model, &self.ws, q0)?;
        if q_out.len() != n {
            return Err(Error::DimensionMismatch {
                argument: "q_out",
                expected: n,
                got: q_out.len(),
            });
        }
        if !target.is_finite() {
            return Err(Error::NonFinite {
                argument: "target",
                index: 0,
            });
        }
        let c = self.config;
        let positive = |x: T| x.is_finite() && x > T::zero();
        if !positive(c.tol_position) || !positive(c.tol_orientation) {
            return Err(Error::InvalidArgument {
                argument: "tol",
                requirement: "must be finite and > 0",
            });
        }
        let damping_ok = match c.damping {
            IkDamping::Sugihara { w_n } => w_n.is_finite() && w_n >= T::zero(),
            IkDamping::Chan { lambda0 } => positive(lambda0),
        };
        if !damping_ok {
            return Err(Error::InvalidArgument {
                argument: "damping",
                requirement: "w_n must be finite and >= 0, lambda0 finite and > 0",
            });
        }
        let mut rng = SplitMix64::new(c.seed);
        self.q.as_mut_slice().copy_from_slice(q0);
        if c.respect_limits {
            wrap_into_limits(model, self.q.as_mut_slice());
        }
        let mut best = IkReport {
            converged: false,
            iterations: 0,
            restarts: 0,
            position_error: T::max_value().unwrap_or_else(T::one),
            orientation_error: T::max_value().unwrap_or_else(T::one),
        };
        let mut best_cost = T::max_value().unwrap_or_else(T::one);
        let mut iterations = 0;
        for attempt in 0..=c.restarts {
            if attempt > 0 {
                for (k, joint) in model.joints().iter().enumerate() {
                    self.q[k] = rng.joint_position(joint);
                }
            }
            // the first attempts give up early on a stall; later ones (hard targets) are
            // allowed to converge slowly
            let window = if attempt < PATIENT_AFTER {
                STALL_WINDOW
            } else {
                PATIENT_STALL_WINDOW
            };
            let (report, cost) = self.attempt(model, target, frame, &mut iterations, window)?;
            if cost < best_cost {
                best_cost = cost;
                best = report;
                q_out.copy_from_slice(self.q.as_slice());
            }
            best.restarts = attempt;
            if report.converged {
                break;
            }
        }
        best.iterations = iterations;
        Ok(best)
    }

    /// One attempt from `self.q`; returns its report and final cost `E`.
    fn attempt(
        &mut self,
        model: &Model<T, S>,
        target: &SE3<T>,
        frame: FrameId,
        iterations: &mut usize,
        stall_window: usize,
    ) -> Result<(IkReport<T>, T)> {
        let c = self.config;
        let n = model.dof();
        let half: T = nalgebra::convert(0.5);
        let (raise, relax): (T, T) = (nalgebra::convert(RAISE), nalgebra::convert(RELAX));
        let (rows_from, rows_to) = match c.task {
            IkTask::Position => (0, 3),
            IkTask::Orientation => (3, 6),
            IkTask::Pose => (0, 6),
        };
        let mut e = task_error(model, &mut self.ws, target, frame, self.q.as_slice());
        let mut cost = half * e.rows(rows_from, rows_to - rows_from).norm_squared();
        // the first step trusts the linearization as the rule says; rejections raise it
        let mut boost: T = nalgebra::convert(INITIAL_BOOST);
        // ws.jac.jacobian holds J at self.q, whose Jᵀ J and Jᵀ e are not yet formed
        let mut new_iterate = true;
        let mut cost_checkpoint = cost;
        for it in 0..c.max_iterations {
            if self.converged(&e) {
                break;
            }
            // stalled: less than a halving of E over STALL_WINDOW iterations means a local
            // minimum or a joint limit; better to restart than to crawl
            if it > 0 && it % stall_window == 0 {
                if cost > cost_checkpoint * half {
                    break;
                }
                cost_checkpoint = cost;
            }
            *iterations += 1;
            if new_iterate {
                // Jᵀ J and Jᵀ e over the task rows (J is in ws.jac.jacobian from `task_error`)
                let j = &self.ws.jac.jacobian.as_slice()[..6 * n];
                let (jtj, stride) = self.jtj.raw_mut();
                let jte = &mut self.jte.as_mut_slice()[..n];
                match c.task {
                    IkTask::Position => normal_equations::<T, 0, 3>(j, &e, jtj, stride, jte),
                    IkTask::Orientation => normal_equations::<T, 3, 3>(j, &e, jtj, stride, jte),
                    IkTask::Pose => normal_equations::<T, 0, 6>(j, &e, jtj, stride, jte),
                }
                new_iterate = false;
            }
            let lambda = boost
                * match c.damping {
                    IkDamping::Sugihara { w_n } => cost + w_n,
                    IkDamping::Chan { lambda0 } => lambda0 * cost,
                };
            // (Jᵀ J + λ I) Δq = Jᵀ e
            let (jtj, jtj_stride) = self.jtj.raw();
            let g = &mut self.step.as_mut_slice()[..n];
            g.copy_from_slice(&self.jte.as_slice()[..n]);
            let solved = if n <= SMALL_SPD {
                solve_damped_small(jtj, jtj_stride, lambda, g)
            } else {
                let (normal, stride) = self.normal.raw_mut();
                for a in 0..n {
                    normal[a * stride + a..a * stride + n]
                        .copy_from_slice(&jtj[a * jtj_stride + a..a * jtj_stride + n]);
                    normal[a * stride + a] += lambda;
                }
                solve_spd_in_place(normal, stride, g)
            };
            if solved.is_err() {
                boost *= raise;
                continue;
            }
            for k in 0..n {
                self.trial[k] = self.q[k] + self.step[k];
            }
            if c.respect_limits {
                wrap_into_limits(model, self.trial.as_mut_slice());
            }
            // the trial's error and Jacobian (kept if the trial is accepted)
            let e_trial = task_error(model, &mut self.ws, target, frame, self.trial.as_slice());
            let cost_trial = half * e_trial.rows(rows_from, rows_to - rows_from).norm_squared();
            if cost_trial < cost {
                core::mem::swap(&mut self.q, &mut self.trial);
                e = e_trial;
                cost = cost_trial;
                // Levenberg's rule: trust the model more after a success (down to a
                // millionth of the rule's damping, so that the last iterations are
                // Gauss–Newton and converge quadratically)
                let floor: T = nalgebra::convert(1e-6);
                boost = (boost / relax).max(floor);
                new_iterate = true;
            } else {
                boost *= raise;
                let huge: T = nalgebra::convert(1e12);
                if boost > huge {
                    break; // stalled: a local minimum or a limit; restart
                }
            }
        }
        let report = IkReport {
            converged: self.converged(&e),
            iterations: 0,
            restarts: 0,
            position_error: e.fixed_rows::<3>(0).norm(),
            orientation_error: e.fixed_rows::<3>(3).norm(),
        };
        Ok((report, cost))
    }

    fn converged(&self, e: &Vector6<T>) -> bool {
        let (p, o) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        match self.config.task {
            IkTask::Position => p <= self.config.tol_position,
            IkTask::Orientation => o <= self.config.tol_orientation,
            IkTask::Pose => p <= self.config.tol_position && o <= self.config.tol_orientation,
        }
    }
}

/// The error `[p_d − p; log(R_d Rᵀ)]` of `frame` at `q` (base axes), and its
/// LOCAL_WORLD_ALIGNED Jacobian into `ws.jac.jacobian` (in the model's DH frames when it
/// has them).
pub(crate) fn task_error<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut Workspace<T, S>,
    target: &SE3<T>,
    frame: FrameId,
    q: &[T],
) -> Vector6<T> {
    frame_jacobian_checked(model, ws, q, frame, Reference::LocalWorldAligned);
    let pose = ws.kin.o_m_f[frame.0];
    let dp = target.translation - pose.translation;
    let dr = log3(&(target.rotation * pose.rotation.transpose()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// The lower triangle of `Jᵀ J` (column-major, column stride `stride`) and `Jᵀ e`
/// (into `g`, `n = g.len()`) over the `R` task rows from `FROM` of the column-major
/// `6 × n` Jacobian `j`: each entry a dot product of two columns.
#[inline(always)]
fn normal_equations<T: Real, const FROM: usize, const R: usize>(
    j: &[T],
    e: &Vector6<T>,
    normal: &mut [T],
    stride: usize,
    g: &mut [T],
) {
    let n = g.len();
    let columns = || j[..6 * n].chunks_exact(6);
    let dot = |x: &[T], y: &[T]| {
        let mut s = x[FROM] * y[FROM];
        for r in FROM + 1..FROM + R {
            s += x[r] * y[r];
        }
        s
    };
    let e = e.as_slice();
    for (a, ca) in columns().enumerate() {
        g[a] = dot(ca, e);
        let column = &mut normal[a * stride..a * stride + n];
        column[a] = dot(ca, ca);
        for (x, cb) in column[a + 1..].iter_mut().zip(columns().skip(a + 1)) {
            *x = dot(ca, cb);
        }
    }
}

/// Moves each revolute angle that left its limits by whole turns back inside them where
/// it fits, then projects what is still outside onto the limits. A turn changes no pose,
/// so a step across a limit keeps the pose it aimed at instead of stopping at the limit:
/// on the UR5 (±2π, the elbow ±π) the median solve from a random start took 12 iterations
/// instead of 21 and 0.46 restarts on average instead of 2.0; on the Panda (ranges of
/// 3.0–5.8 rad, where an angle past 2.8973 rad fits back at −2.8973 + (θ − 3.386)) 24
/// instead of 31 iterations (`ik_report`, 3,000 targets).
pub(crate) fn wrap_into_limits<T: Real, S: Storage>(model: &Model<T, S>, q: &mut [T]) {
    let turn: T = nalgebra::convert(core::f64::consts::TAU);
    for (k, joint) in model.joints().iter().enumerate() {
        let l = &joint.limits;
        if joint.kind != crate::model::joint::JointKind::Revolute {
            continue;
        }
        // the fewest whole turns that bring q to the near side of the limit it passed
        // (computed, not looped: an angle of 1e20 rad would take forever, or never move)
        let wrapped = if q[k] > l.upper {
            q[k] - ((q[k] - l.upper) / turn).ceil() * turn
        } else if q[k] < l.lower {
            q[k] + ((l.lower - q[k]) / turn).ceil() * turn
        } else {
            continue;
        };
        if wrapped >= l.lower && wrapped <= l.upper {
            q[k] = wrapped;
        }
    }
    clamp_to_limits(model, q);
}

/// Projects `q` into the joints' position limits.
pub(crate) fn clamp_to_limits<T: Real, S: Storage>(model: &Model<T, S>, q: &mut [T]) {
    for (k, joint) in model.joints().iter().enumerate() {
        let l = &joint.limits;
        if q[k] < l.lower {
            q[k] = l.lower;
        } else if q[k] > l.upper {
            q[k] = l.upper;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DhConvention, DhJoint, JointLimits};
    use core::f64::consts::TAU;

    #[test]
    fn angles_past_a_limit_come_back_by_whole_turns_where_they_fit() {
        let rows = [
            DhJoint::revolute(1.0, 0.0, 0.0, 0.0).with_limits(JointLimits::position(-2.9, 2.9)),
            DhJoint::revolute(1.0, 0.0, 0.0, 0.0).with_limits(JointLimits::position(-TAU, TAU)),
            DhJoint::prismatic(0.0, 0.0, 0.0, 0.0).with_limits(JointLimits::position(0.0, 0.5)),
        ];
        let model: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
        let check = |q: [f64; 3], expected: [f64; 3]| {
            let mut w = q;
            wrap_into_limits(&model, &mut w);
            for k in 0..3 {
                assert!(
                    (w[k] - expected[k]).abs() < 1e-12,
                    "{q:?} -> {w:?}, expected {expected:?}"
                );
            }
        };
        // 3.5 − 2π = −2.78 fits in ±2.9; 14 − 2·2π = 1.43 fits in ±2π; 0.7 m is clamped
        check([3.5, 14.0, 0.7], [3.5 - TAU, 14.0 - 2.0 * TAU, 0.5]);
        // 3.0 − 2π = −3.28 does not fit: the limit; −7 + 2π = −0.72 fits in ±2π; −0.1 m clamped
        check([3.0, -7.0, -0.1], [2.9, -7.0 + TAU, 0.0]);
        // inside the limits: unchanged
        check([0.3, -6.0, 0.2], [0.3, -6.0, 0.2]);
        // far outside: computed in one step (a loop of turns would take 10^19 of them at
        // 1e20 rad, or never move, 2π being below the angle's rounding), and within the
        // limits, a whole number of turns away (or on a limit)
        let limits = [(-2.9, 2.9), (-TAU, TAU)];
        for x in [12_345.678, -1e6, 1e6, 1e20, -1e20] {
            let mut w = [x, x, 0.0];
            wrap_into_limits(&model, &mut w);
            for (k, (lo, hi)) in limits.into_iter().enumerate() {
                assert!(lo <= w[k] && w[k] <= hi, "{x} -> {}", w[k]);
                let turns = (x - w[k]) / TAU;
                let whole = (turns - turns.round()).abs() < 1e-6 || x.abs() > 1e15;
                assert!(whole || w[k] == lo || w[k] == hi, "{x} -> {}", w[k]);
            }
        }
    }
}
