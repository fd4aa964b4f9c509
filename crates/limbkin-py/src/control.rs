//! Control on `limbkin.Robot` (a `#[pymethods]` block beside `methods.rs`): inverting the
//! Jacobian (`joint_velocities`), resolved-rate path following (`follow_path`) and inverse
//! kinematics (`ik`). Thin wrappers over `limbkin_core::control`; batching, checks and GIL
//! release from [`crate::rows`] and [`crate::batch::run_solves`], solver scratch per thread
//! from [`crate::scratch`]. `task` as in `analysis.rs`.

use crate::analysis::{array, parse_count, parse_seed, result, IntArg, TaskArg};
use crate::batch::run_solves;
use crate::convert::{as_float_array, fixed, shape_str, vectors, Input};
use crate::declare::Array;
use crate::errors::{ConvergenceError, IntoPy};
use crate::progress::Progress;
use crate::robot::{reference as reference_of, FrameArg, Robot};
use crate::scratch::{with_ik, with_svd};
use limbkin_core::analysis::task::Task;
use limbkin_core::control::ik::{IkConfig, IkTask};
use limbkin_core::control::inverse::{joint_velocities, InverseMethod, InverseOptions};
use limbkin_core::control::path::{Curve, Path, Profile};
use limbkin_core::control::resolved_rate::{follow_path, path_samples, PathRecord, ResolvedRate};
use limbkin_core::{Workspace, SE3};
use nalgebra::{Matrix3, Unit, Vector3};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Method "adaptive" without `threshold`: damping starts where σ_min falls below
/// ε = 0.05 (m/s, or rad/s, of task velocity per rad/s of joint speed: a twentieth of a
/// typical arm's σ_max).
pub(crate) const ADAPTIVE_THRESHOLD: f64 = 0.05;
/// Method "adaptive" without `damping`: λ_max = 0.05 at σ_min = 0. With λ_max ≥ ε/√2 the
/// joint speed is bounded by |q̇| ≤ |ẋ| / ε = 20 |ẋ| (`adaptive_gain_bound`).
pub(crate) const ADAPTIVE_MAX_DAMPING: f64 = 0.05;
/// `ik` from this many targets splits the solves over rayon's threads (one solve costs
/// tens of µs, so a few rows already pay for the spawn).
const IK_PARALLEL_FROM: usize = 8;
/// A target rotation R must satisfy |RᵀR − I| ≤ this (entrywise) and det R > 0.
const ROTATION_TOLERANCE: f64 = 1e-6;
/// `follow_path` records at most this many samples (the arrays of a longer run would take
/// gigabytes).
const MAX_PATH_SAMPLES: usize = 10_000_000;

fn positive(value: f64, name: &str) -> PyResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PyValueError::new_err(format!(
            "{name}: must be finite and > 0, got {value}"
        )))
    }
}

/// The inverse `method` with its options: "inverse" (J⁻¹; square task Jacobian), "pinv",
/// "dls" (`damping` λ required, positive) or "adaptive" (`threshold` ε and `damping`
/// λ_max, both positive, defaults [`ADAPTIVE_THRESHOLD`], [`ADAPTIVE_MAX_DAMPING`]). An
/// option the method does not use is an error (it would be silently ignored).
pub(crate) fn inverse_method(
    method: &str,
    damping: Option<f64>,
    threshold: Option<f64>,
    task: &Task,
    dof: usize,
) -> PyResult<InverseMethod<f64>> {
    let unused = |name: &str, users: &str| {
        Err(PyValueError::new_err(format!(
            "{name}: only for method {users} (method={method:?})"
        )))
    };
    if threshold.is_some() && method != "adaptive" {
        return unused("threshold", "\"adaptive\"");
    }
    match method {
        "inverse" | "pinv" if damping.is_some() => unused("damping", "\"dls\" or \"adaptive\""),
        "inverse" => {
            let m = task.dim();
            if m != dof {
                return Err(PyValueError::new_err(format!(
                    "method \"inverse\" needs a square task Jacobian: the task has {m} rows and \
                     the robot {dof} joints (use \"pinv\", \"dls\" or \"adaptive\", or a task of {dof} rows)"
                )));
            }
            Ok(InverseMethod::Exact)
        }
        "pinv" => Ok(InverseMethod::Pinv { rcond: None }),
        "dls" => match damping {
            None => Err(PyValueError::new_err(
                "damping: method \"dls\" needs a damping > 0 (λ of q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ)",
            )),
            Some(d) => Ok(InverseMethod::Dls {
                damping: positive(d, "damping")?,
            }),
        },
        "adaptive" => Ok(InverseMethod::Adaptive {
            threshold: positive(threshold.unwrap_or(ADAPTIVE_THRESHOLD), "threshold")?,
            max_damping: positive(damping.unwrap_or(ADAPTIVE_MAX_DAMPING), "damping")?,
        }),
        other => Err(PyValueError::new_err(format!(
            "method: expected \"inverse\", \"pinv\", \"dls\" or \"adaptive\", got {other:?}"
        ))),
    }
}

/// A `limbkin.path.Path`, read into what the core's [`Path`] borrows.
struct PathSpec {
    kind: String,
    points: Vec<Vector3<f64>>,
    speed: f64,
    profile: Profile<f64>,
    arc: Option<(Vector3<f64>, f64, Vector3<f64>)>,
}

impl PathSpec {
    fn read(path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let py = path.py();
        let class = py.import("limbkin.path")?.getattr("Path")?;
        if !path.is_instance(&class)? {
            return Err(PyTypeError::new_err(
                "path: expected a limbkin.path.Path (made by limbkin.path.line, arc or waypoints)",
            ));
        }
        let vector = |name: &str| -> PyResult<Vector3<f64>> {
            Ok(Vector3::from_column_slice(&fixed(
                &path.getattr(name)?,
                &format!("path.{name}"),
                &[3],
            )?))
        };
        let kind: String = path.getattr("kind")?.extract()?;
        let points = as_float_array(&path.getattr("points")?, "path.points")?;
        let (n, data) = match points.shape() {
            [n, 3] => (*n, points.try_readonly()?.as_slice()?.to_vec()),
            other => {
                return Err(PyValueError::new_err(format!(
                    "path.points: expected shape (N, 3), got {}",
                    shape_str(other)
                )))
            }
        };
        let points = (0..n)
            .map(|i| Vector3::from_column_slice(&data[3 * i..3 * i + 3]))
            .collect();
        let profile = match path.getattr("profile")?.extract::<String>()?.as_str() {
            "constant" => Profile::Constant,
            "trapezoidal" => Profile::Trapezoidal {
                acceleration: path.getattr("acceleration")?.extract()?,
            },
            other => {
                return Err(PyValueError::new_err(format!(
                    "path.profile: expected \"constant\" or \"trapezoidal\", got {other:?}"
                )))
            }
        };
        let arc = if kind == "arc" {
            Some((
                vector("center")?,
                path.getattr("angle")?.extract()?,
                vector("normal")?,
            ))
        } else {
            None
        };
        Ok(Self {
            kind,
            points,
            speed: path.getattr("speed")?.extract()?,
            profile,
            arc,
        })
    }

    /// The core's path (which checks it again).
    fn path(&self) -> PyResult<Path<'_, f64>> {
        let need = |count: usize| -> PyResult<()> {
            if self.points.len() == count {
                Ok(())
            } else {
                Err(PyValueError::new_err(format!(
                    "path.points: a {} has {count} point(s), got {}",
                    self.kind,
                    self.points.len()
                )))
            }
        };
        let curve = match (self.kind.as_str(), self.arc) {
            ("line", _) => {
                need(2)?;
                Curve::Line {
                    start: self.points[0],
                    end: self.points[1],
                }
            }
            ("arc", Some((center, angle, normal))) => {
                need(1)?;
                Curve::Arc {
                    center,
                    start: self.points[0],
                    angle,
                    normal: Unit::new_normalize(normal),
                }
            }
            ("waypoints", _) => Curve::Waypoints(&self.points),
            (other, _) => {
                return Err(PyValueError::new_err(format!(
                    "path.kind: expected \"line\", \"arc\" or \"waypoints\", got {other:?}"
                )))
            }
        };
        Path::new(curve, self.speed, self.profile).py()
    }
}

/// `target` of `ik`: the poses (the translation alone counts for a position task, the
/// rotation alone for an orientation task), and the batch.
fn ik_targets(target: &Bound<'_, PyAny>, task: IkTask) -> PyResult<(Option<usize>, Vec<SE3<f64>>)> {
    let arr = as_float_array(target, "target")?;
    let shape = arr.shape().to_vec();
    let expected = match task {
        IkTask::Position => "(3,), (B, 3), (4, 4) or (B, 4, 4)",
        IkTask::Orientation => "(4, 4), (B, 4, 4), (3, 3) or (B, 3, 3)",
        IkTask::Pose => "(4, 4) or (B, 4, 4)",
    };
    let (batch, item): (Option<usize>, &[usize]) = match (task, &shape[..]) {
        (IkTask::Position, [3]) => (None, &[3]),
        (IkTask::Position, [b, 3]) => (Some(*b), &[3]),
        (_, [4, 4]) => (None, &[4, 4]),
        (_, [b, 4, 4]) => (Some(*b), &[4, 4]),
        (IkTask::Orientation, [3, 3]) => (None, &[3, 3]),
        (IkTask::Orientation, [b, 3, 3]) => (Some(*b), &[3, 3]),
        _ => {
            return Err(PyValueError::new_err(format!(
                "target: expected shape {expected} for task={:?}, got {}",
                task_name(task),
                shape_str(&shape)
            )))
        }
    };
    let readonly = arr.try_readonly()?;
    let data = readonly.as_slice()?;
    if let Some(i) = data.iter().position(|x| !x.is_finite()) {
        // the multi-index of entry i
        let mut index = Vec::with_capacity(shape.len());
        let mut rest = i;
        for d in shape.iter().rev() {
            index.push(rest % d);
            rest /= d;
        }
        index.reverse();
        let at = index
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(", ");
        return Err(PyValueError::new_err(format!(
            "target: NaN or inf at target[{at}]"
        )));
    }
    let size: usize = item.iter().product();
    let mut poses = Vec::with_capacity(batch.unwrap_or(1));
    for (k, m) in data.chunks_exact(size.max(1)).enumerate() {
        let which = if batch.is_some() {
            format!("target[{k}]")
        } else {
            "target".to_string()
        };
        let pose = match item {
            [3] => SE3::from_translation(Vector3::new(m[0], m[1], m[2])),
            [3, 3] => SE3::from_rotation(Matrix3::from_row_slice(m)),
            _ => {
                if m[12..16] != [0.0, 0.0, 0.0, 1.0] {
                    return Err(PyValueError::new_err(format!(
                        "{which}: the last row of a homogeneous transform must be [0, 0, 0, 1]"
                    )));
                }
                SE3::new(
                    Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]),
                    Vector3::new(m[3], m[7], m[11]),
                )
            }
        };
        if task != IkTask::Position {
            let r = &pose.rotation;
            let off = (r.transpose() * r - Matrix3::identity()).abs().max();
            if off > ROTATION_TOLERANCE || r.determinant() <= 0.0 {
                return Err(PyValueError::new_err(format!(
                    "{which}: the rotation is not a proper rotation matrix (RᵀR ≠ I or det R ≤ 0)"
                )));
            }
        }
        poses.push(pose);
    }
    Ok((batch, poses))
}

fn task_name(task: IkTask) -> &'static str {
    match task {
        IkTask::Position => "position",
        IkTask::Orientation => "orientation",
        IkTask::Pose => "pose",
    }
}

#[pymethods]
impl Robot {
    /// joint_velocities(q, twist, frame=None, reference="local_world_aligned", task="full", method="pinv", damping=None, threshold=None, weights=None, null_gradient=None) -> (dof,) or (B, dof)
    ///
    /// The joint velocities q̇ that give `frame` the task velocity `twist` (m,) or (B, m):
    /// the `task` rows (as in `singular_values`) of `[v; ω]` in `reference`; `q` and `twist`
    /// are batched together (a single one is used for every row). With J = U Σ Vᵀ, `method`:
    ///
    /// - "inverse": q̇ = J⁻¹ ẋ (square task Jacobian; `SingularError` at a singularity);
    /// - "pinv": Moore–Penrose q̇ = J⁺ ẋ (σ below max(m, dof) · ε · σ_max count as 0);
    /// - "dls": damped least squares q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ, λ = `damping` > 0 (required);
    /// - "adaptive": DLS with λ² = (1 − (σ_min/ε)²) λ_max² where σ_min < ε, else 0
    ///   (Maciejewski & Klein 1988, Chiaverini 1997): exact away from singularities, bounded
    ///   near them, |q̇| ≤ |ẋ|/ε when λ_max ≥ ε/√2. ε = `threshold` (default 0.05),
    ///   λ_max = `damping` (default 0.05).
    ///
    /// `weights` (dof,), > 0: minimize Σ w_i q̇_i² instead of |q̇|² (the weighted
    /// pseudo-inverse W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹ for "pinv"). `null_gradient` z (dof,) or (B, dof): a
    /// joint velocity (e.g. a gain times the gradient of a secondary objective) added
    /// through the null-space projector, q̇ += (I − J⁺J) z (weighted: I − J_W⁺J), so it does
    /// not move the task (Liégeois 1977).
    ///
    /// The lecture's RP arm (x = q2 cos q1, y = q2 sin q1) at q1 = 0, q2 = 0.5 m: the tip
    /// velocity (ẋ, ẏ) = (1, 1) m/s needs q̇ = (2 rad/s, 1 m/s).
    ///
    /// >>> import limbkin
    /// >>> arm = limbkin.robots.rp_polar()
    /// >>> arm.joint_velocities([0.0, 0.5], [1.0, 1.0], task=[0, 1], method="inverse")
    /// array([2., 1.])
    /// >>> arm.joint_velocities([[0.0, 0.5], [0.0, 1.0]], [1.0, 1.0], task=[0, 1])   # a batch
    /// array([[2., 1.],
    ///        [1., 1.]])
    #[pyo3(
        signature = (q, twist, frame=None, reference="local_world_aligned", task=TaskArg::FULL,
                     method="pinv", damping=None, threshold=None, weights=None, null_gradient=None),
        text_signature = "($self, q, twist, frame=None, reference=\"local_world_aligned\", task=\"full\", \
                          method=\"pinv\", damping=None, threshold=None, weights=None, null_gradient=None)"
    )]
    fn joint_velocities<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        twist: &Bound<'py, PyAny>,
        frame: Option<FrameArg>,
        reference: &str,
        task: TaskArg,
        method: &str,
        damping: Option<f64>,
        threshold: Option<f64>,
        weights: Option<&Bound<'py, PyAny>>,
        null_gradient: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Array<'py>> {
        let (frame, reference, task) = (self.frame_of(&frame)?, reference_of(reference)?, task.0);
        let dof = self.model.dof();
        let method = inverse_method(method, damping, threshold, &task, dof)?;
        let weights = match weights.filter(|w| !w.is_none()) {
            None => None,
            Some(w) => {
                let w = fixed(w, "weights", &[dof])?;
                if w.iter().any(|x| *x <= 0.0) {
                    return Err(PyValueError::new_err("weights: must all be > 0"));
                }
                Some(w)
            }
        };
        let extras = [
            (Some(twist), "twist", task.dim(), true),
            (null_gradient, "null_gradient", dof, false),
        ];
        self.rows_with(py, q, extras, &[dof], |model, ws, q, [twist, z], out| {
            let options = InverseOptions {
                weights: weights.as_deref(),
                null_velocity: (!z.is_empty()).then_some(z),
            };
            with_svd(model, |svd| {
                joint_velocities(
                    model, ws, svd, q, frame, reference, &task, twist, &method, options, out,
                )
                .map(|_report| ())
            })
        })
    }

    /// follow_path(q0, path, dt, method="adaptive", gain=1.0, task="linear", frame=None, damping=None, threshold=None) -> Trajectory
    ///
    /// Resolved-rate control along a Cartesian path (lecture: "pseudo-inverse resolved-rate
    /// control"): from `q0` (dof,), every `dt` seconds q̇ = J⁺(ẋ_d + K (x_d − x)) with the
    /// `path`'s desired position x_d and velocity ẋ_d (`limbkin.path.line`, `arc`,
    /// `waypoints`), K = `gain` (1/s, ≥ 0), J⁺ the inverse `method` (and `damping`,
    /// `threshold`) of `joint_velocities`, then q ← q + dt q̇. `task`: position rows only
    /// ("linear", or [0, 1] for an arm in the x-y plane). q̇ is scaled uniformly (never
    /// clipped) to stay within the joints' velocity limits and, one step ahead, their
    /// position limits; the factor is recorded as `scale`. Samples at t = 0, dt, … up to
    /// the path's duration (K = ⌈duration/dt⌉ + 1), at rest at the end afterwards. An
    /// inversion that fails (the exact inverse at a singularity: `SingularError`) stops the
    /// run. GIL released. Returns a `limbkin.Trajectory`.
    #[pyo3(
        signature = (q0, path, dt, method="adaptive", gain=1.0, task=TaskArg::LINEAR, frame=None,
                     damping=None, threshold=None),
        text_signature = "($self, q0, path, dt, method=\"adaptive\", gain=1.0, task=\"linear\", frame=None, \
                          damping=None, threshold=None)"
    )]
    fn follow_path<'py>(
        &self,
        py: Python<'py>,
        q0: &Bound<'py, PyAny>,
        path: &Bound<'py, PyAny>,
        dt: f64,
        method: &str,
        gain: f64,
        task: TaskArg,
        frame: Option<FrameArg>,
        damping: Option<f64>,
        threshold: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let frame = self.frame_of(&frame)?;
        let task = task.0;
        if !task.is_linear_only() {
            return Err(PyValueError::new_err(
                "task: follow_path drives the frame's position: rows among 0, 1, 2 (\"linear\", \
                 or [0, 1] for an arm in the x-y plane)",
            ));
        }
        let dof = self.model.dof();
        let method = inverse_method(method, damping, threshold, &task, dof)?;
        if !(gain.is_finite() && gain >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "gain: must be finite and >= 0, got {gain}"
            )));
        }
        let dt = positive(dt, "dt")?;
        let q0 = vectors(q0, "q0", dof)?;
        if let Some(b) = q0.batch {
            return Err(PyValueError::new_err(format!(
                "q0: expected shape ({dof},), got ({b}, {dof})"
            )));
        }
        let spec = PathSpec::read(path)?;
        let path = spec.path()?;
        // checked before `path_samples`, whose count overflows for a huge duration / dt
        let steps = (path.duration() / dt).ceil();
        if steps.is_nan() || steps >= MAX_PATH_SAMPLES as f64 {
            return Err(PyValueError::new_err(format!(
                "dt: {dt} s over the path's {} s makes {steps:.0} samples; at most {MAX_PATH_SAMPLES}",
                path.duration()
            )));
        }
        let k = path_samples(&path, dt).py()?;
        let mut rr = ResolvedRate::new(&self.model, method, gain);
        rr.task = Some(task);
        rr.position_limit_step = Some(dt);
        let (mut t, mut q, mut qd) = (vec![0.0; k], vec![0.0; k * dof], vec![0.0; k * dof]);
        let (mut x_desired, mut x) = (vec![0.0; 3 * k], vec![0.0; 3 * k]);
        let (mut error, mut sigma_min) = (vec![0.0; k], vec![0.0; k]);
        let (mut manipulability, mut scale) = (vec![0.0; k], vec![0.0; k]);
        let (model, q0) = (&self.model, q0.data());
        py.detach(|| {
            let mut ws = Workspace::new(model);
            let record = PathRecord {
                t: &mut t,
                q: &mut q,
                qd: &mut qd,
                x_desired: &mut x_desired,
                x: &mut x,
                error: &mut error,
                sigma_min: &mut sigma_min,
                manipulability: &mut manipulability,
                scale: &mut scale,
            };
            follow_path(model, &mut ws, &mut rr, q0, &path, dt, frame, record)
        })
        .py()?;
        let fields = PyDict::new(py);
        for (name, data, item) in [
            ("t", t, &[][..]),
            ("q", q, &[dof][..]),
            ("qd", qd, &[dof][..]),
            ("x_desired", x_desired, &[3][..]),
            ("x", x, &[3][..]),
            ("error", error, &[][..]),
            ("sigma_min", sigma_min, &[][..]),
            ("manipulability", manipulability, &[][..]),
            ("scale", scale, &[][..]),
        ] {
            fields.set_item(name, array(py, data, &[&[k][..], item].concat())?)?;
        }
        result(py, "Trajectory", &fields)
    }

    /// ik(target, q0=None, frame=None, task="pose", tol=1e-9, max_iterations=100, restarts=50, seed=None, raise_on_failure=False, progress=None) -> IkResult
    ///
    /// Inverse kinematics: joint positions within the limits that put `frame` (default: the
    /// tool frame) at `target`, by Levenberg–Marquardt with error-scaled damping (Sugihara
    /// 2011) and random restarts. `task`: "pose" (`target` a 4×4 pose), "position" (a
    /// 3-vector, or a 4×4 whose translation counts) or "orientation" (a 4×4 or 3×3 whose
    /// rotation counts); a batch (B, 4, 4) / (B, 3) / (B, 3, 3) solves each target (GIL
    /// released, in parallel). Converged when |p_target − p| ≤ `tol` (m) and
    /// |log(R_target Rᵀ)| ≤ `tol` (rad), as the task asks; at most `max_iterations` per
    /// attempt, then up to `restarts` restarts from random configurations within the limits.
    /// Each step stays within the limits: an angle past a limit comes back by whole turns
    /// where it fits (the same pose), else it is clamped onto the limit.
    /// `q0`: the first attempt's start, (dof,) or (B, dof) (brought into the limits so); None:
    /// the midpoint of each joint's limits (0 for a joint without limits). `seed`: the
    /// restarts' seed (None: 0); target i of a batch uses `seed + i`, so a batch gives
    /// bit for bit the results of single solves with those seeds. Returns a
    /// `limbkin.IkResult` (also for targets not reached); `progress=True` shows a bar of the
    /// targets solved on a terminal (or give an object with `update(n)`/`close()`, e.g. a
    /// tqdm bar); `raise_on_failure=True` raises
    /// `ConvergenceError` (naming how many targets failed; the result in its `result`).
    ///
    /// The lecture's planar 2R arm reaching (1, 1): the elbow at ±90°.
    ///
    /// >>> import limbkin
    /// >>> arm = limbkin.robots.planar_2r(1.0, 1.0)
    /// >>> result = arm.ik([1.0, 1.0, 0.0], task="position")
    /// >>> result.success, round(abs(float(result.q[1])), 7)  # the tolerance is 1e-9 m
    /// (True, 1.5707963)
    /// >>> targets = arm.fk(arm.random_configuration(100, seed=1))[:, :3, 3]
    /// >>> batch = arm.ik(targets, task="position", seed=7)   # target i seeded with 7 + i
    /// >>> bool(batch.success.all()), batch.q.shape
    /// (True, (100, 2))
    #[pyo3(
        signature = (target, q0=None, frame=None, task="pose", tol=1e-9,
                     max_iterations=IntArg(100), restarts=IntArg(50), seed=None,
                     raise_on_failure=false, progress=None),
        text_signature = "($self, target, q0=None, frame=None, task=\"pose\", tol=1e-09, \
                          max_iterations=100, restarts=50, seed=None, raise_on_failure=False, \
                          progress=None)"
    )]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        frame: Option<FrameArg>,
        task: &str,
        tol: f64,
        max_iterations: IntArg,
        restarts: IntArg,
        seed: Option<IntArg>,
        raise_on_failure: bool,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let frame = self.frame_of(&frame)?;
        let ik_task = match task {
            "pose" => IkTask::Pose,
            "position" => IkTask::Position,
            "orientation" => IkTask::Orientation,
            other => {
                return Err(PyValueError::new_err(format!(
                    "task: expected \"pose\", \"position\" or \"orientation\", got {other:?}"
                )))
            }
        };
        let tol = positive(tol, "tol")?;
        let config = IkConfig {
            task: ik_task,
            tol_position: tol,
            tol_orientation: tol,
            max_iterations: parse_count(max_iterations.0, "max_iterations")?,
            restarts: parse_count(restarts.0, "restarts")?,
            seed: seed.map_or(Ok(0), |s| parse_seed(s.0, "seed"))?,
            ..IkConfig::default()
        };
        let (target_batch, targets) = ik_targets(target, ik_task)?;
        let dof = self.model.dof();
        let q0: Option<Input<'_>> = q0
            .filter(|q| !q.is_none())
            .map(|q| vectors(q, "q0", dof))
            .transpose()?;
        let batch = match (target_batch, q0.as_ref().and_then(|q| q.batch)) {
            (Some(b), Some(own)) if b != own => {
                return Err(PyValueError::new_err(format!(
                    "q0: expected shape ({dof},) or ({b}, {dof}) like target, got ({own}, {dof})"
                )))
            }
            (b, own) => b.or(own),
        };
        let midpoint: Vec<f64> = self
            .model
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = limbkin_core::rng::joint_range(j);
                0.5 * (lo + hi)
            })
            .collect();
        let starts: &[f64] = q0.as_ref().map_or(&midpoint[..], |q| q.data());
        let starts_batched = q0.as_ref().is_some_and(|q| q.batch.is_some());
        let rows = batch.unwrap_or(1);
        let stride = dof + 5;
        let mut out = vec![0.0; rows * stride];
        let model = &self.model;
        let progress = Progress::new(py, progress, rows, "ik", "targets")?;
        run_solves(
            py,
            &mut out,
            stride,
            IK_PARALLEL_FROM,
            &progress,
            |i, row| {
                let target = &targets[if target_batch.is_some() { i } else { 0 }];
                let start = if starts_batched {
                    &starts[i * dof..(i + 1) * dof]
                } else {
                    starts
                };
                let config = IkConfig {
                    seed: config.seed.wrapping_add(i as u64),
                    ..config
                };
                let (q_out, rest) = row.split_at_mut(dof);
                let report = with_ik(model, config, |solver| {
                    solver.solve(model, target, frame, start, q_out)
                })?;
                rest.copy_from_slice(&[
                    if report.converged { 1.0 } else { 0.0 },
                    report.iterations as f64,
                    report.restarts as f64,
                    report.position_error,
                    report.orientation_error,
                ]);
                Ok(())
            },
        )?;
        let column =
            |k: usize| -> Vec<f64> { out.chunks_exact(stride).map(|r| r[dof + k]).collect() };
        let success: Vec<bool> = column(0).iter().map(|s| *s == 1.0).collect();
        let counts = |k: usize| -> Vec<i64> { column(k).iter().map(|x| *x as i64).collect() };
        let q: Vec<f64> = out
            .chunks_exact(stride)
            .flat_map(|r| r[..dof].to_vec())
            .collect();
        let failures = success.iter().filter(|s| !**s).count();
        let fields = PyDict::new(py);
        match batch {
            Some(b) => {
                fields.set_item("q", array(py, q, &[b, dof])?)?;
                fields.set_item("success", PyArray1::from_vec(py, success))?;
                fields.set_item("iterations", PyArray1::from_vec(py, counts(1)))?;
                fields.set_item("restarts", PyArray1::from_vec(py, counts(2)))?;
                fields.set_item("position_error", PyArray1::from_vec(py, column(3)))?;
                fields.set_item("orientation_error", PyArray1::from_vec(py, column(4)))?;
            }
            None => {
                fields.set_item("q", array(py, q, &[dof])?)?;
                fields.set_item("success", success[0])?;
                fields.set_item("iterations", counts(1)[0])?;
                fields.set_item("restarts", counts(2)[0])?;
                fields.set_item("position_error", column(3)[0])?;
                fields.set_item("orientation_error", column(4)[0])?;
            }
        }
        let report = result(py, "IkResult", &fields)?;
        if raise_on_failure && failures > 0 {
            let message = match batch {
                Some(b) => format!(
                    "ik: {failures} of {b} targets not reached within tol={tol:e} \
                     (max_iterations={}, restarts={}; the result is the exception's `result`)",
                    config.max_iterations, config.restarts
                ),
                None => format!(
                    "ik: 1 of 1 target not reached within tol={tol:e} after {} restarts \
                     (position error {:.3e} m, orientation error {:.3e} rad; the result is the \
                     exception's `result`)",
                    config.restarts,
                    column(3)[0],
                    column(4)[0]
                ),
            };
            let err = ConvergenceError::new_err(message);
            err.value(py).setattr("result", report)?;
            return Err(err);
        }
        Ok(report)
    }
}
