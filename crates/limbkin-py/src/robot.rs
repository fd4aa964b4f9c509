//! `limbkin.Robot`: a model, a pool of workspaces, and thin numpy wrappers over the core.
//! Its batched methods (fk, jacobian, rnea, …) are declared in `methods.rs`.

use crate::batch::WorkspacePool;
use crate::convert::{batched_shape, output, vectors, writable};
use crate::errors::{IntoPy, ModelWarning};
use crate::spec;
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::parse::urdf::{UrdfLimits, UrdfOptions};
use limbkin_core::{DhConvention, FrameId, JointKind, Model, Reference};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use std::ffi::CString;
use std::path::PathBuf;

/// A serial chain (robot arm or limb) and everything computed on it.
///
/// Conventions: 6-vectors are `[linear; angular]`; poses are 4×4 homogeneous matrices in
/// the base frame; `reference` is `"local"`, `"world"` or `"local_world_aligned"` as in
/// Pinocchio; continuous joints take one angle.
#[pyclass(module = "limbkin._limbkin", name = "Robot")]
pub struct Robot {
    pub(crate) model: Model<f64>,
    pub(crate) pool: WorkspacePool,
}

/// A reference-frame option, by its exact documented name (`argument` names it in errors).
pub(crate) fn reference_named(argument: &str, s: &str) -> PyResult<Reference> {
    match s {
        "local" => Ok(Reference::Local),
        "world" => Ok(Reference::World),
        "local_world_aligned" => Ok(Reference::LocalWorldAligned),
        _ => Err(PyValueError::new_err(format!(
            "{argument}: expected \"local\", \"world\" or \"local_world_aligned\", got {s:?}"
        ))),
    }
}

/// The `reference=` option.
pub(crate) fn reference(s: &str) -> PyResult<Reference> {
    reference_named("reference", s)
}

/// A `frame` argument: a frame name, or None for the tool frame; anything else is a
/// `TypeError` naming `frame`.
#[derive(Clone, Debug, Default)]
pub(crate) struct FrameArg(pub Option<String>);

impl<'a, 'py> FromPyObject<'a, 'py> for FrameArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_none() {
            return Ok(Self(None));
        }
        obj.extract::<String>().map(|s| Self(Some(s))).map_err(|_| {
            let kind = obj
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default();
            PyTypeError::new_err(format!(
                "frame: expected a frame name (str) or None, got {kind}"
            ))
        })
    }
}

impl Robot {
    /// A robot; each diagnostic becomes a `ModelWarning` pointing `stacklevel` frames up
    /// (1: the Python caller of a constructor implemented here).
    pub(crate) fn new(py: Python<'_>, model: Model<f64>, stacklevel: i32) -> PyResult<Self> {
        let category = py.get_type::<ModelWarning>();
        for d in model.diagnostics() {
            let msg = CString::new(d.to_string()).unwrap_or_default();
            PyErr::warn(py, category.as_any(), &msg, stacklevel)?;
        }
        Ok(Self {
            model,
            pool: WorkspacePool,
        })
    }

    /// `neutral_configuration()`: zeros, moved inside the limits where 0 is outside (to the
    /// middle of a bounded range, or the nearest limit).
    pub(crate) fn neutral(&self) -> Vec<f64> {
        self.model
            .joints()
            .iter()
            .map(|j| {
                let l = &j.limits;
                if l.lower <= 0.0 && 0.0 <= l.upper {
                    0.0
                } else if l.is_bounded() {
                    0.5 * (l.lower + l.upper)
                } else {
                    0.0f64.clamp(l.lower, l.upper)
                }
            })
            .collect()
    }

    /// The frame of a `frame` argument (`KeyError` with close matches if unknown).
    pub(crate) fn frame_of(&self, frame: &Option<FrameArg>) -> PyResult<FrameId> {
        self.frame(frame.as_ref().and_then(|f| f.0.as_deref()))
    }

    pub(crate) fn frame(&self, frame: Option<&str>) -> PyResult<FrameId> {
        match frame {
            None => Ok(self.model.tip()),
            Some(name) => self
                .model
                .frame_id(name)
                .map_err(|e| PyKeyError::new_err(e.to_string())),
        }
    }

    /// Parses `f_ext` (a dict frame name → wrench `[fx fy fz nx ny nz]`, shape (6,) or (B, 6)).
    pub(crate) fn wrenches(
        &self,
        f_ext: Option<&Bound<'_, PyAny>>,
        reference_name: &str,
    ) -> PyResult<Option<Wrenches>> {
        let r = reference_named("f_ext_reference", reference_name)?;
        let Some(f_ext) = f_ext.filter(|f| !f.is_none()) else {
            return Ok(None);
        };
        let dict = f_ext.cast::<pyo3::types::PyDict>().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(
                "f_ext: expected a dict {frame name: wrench (6,) or (B, 6)}",
            )
        })?;
        let mut items = Vec::new();
        for (k, v) in dict.iter() {
            let name: String = k.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err("f_ext: keys must be frame names")
            })?;
            let frame = self.frame(Some(&name))?;
            let w = vectors(&v, "f_ext wrench", 6)?;
            items.push((frame, w.data().to_vec(), w.batch));
        }
        Ok(Some(Wrenches {
            items,
            reference: r,
        }))
    }
}

/// External wrenches given per frame, single or batched.
pub(crate) struct Wrenches {
    items: Vec<(FrameId, Vec<f64>, Option<usize>)>,
    reference: Reference,
}

impl Wrenches {
    pub(crate) fn len(&self) -> usize {
        self.items.len()
    }

    /// All rows' wrenches, row-major (built once, so no row allocates).
    pub(crate) fn rows(&self, batch: Option<usize>) -> PyResult<Vec<ExternalWrench<f64>>> {
        let rows = batch.unwrap_or(1);
        let mut out = Vec::with_capacity(rows * self.items.len());
        for i in 0..rows {
            for (frame, data, b) in &self.items {
                let at = match (b, batch) {
                    (None, _) => 0,
                    (Some(nb), Some(nq)) if *nb == nq => 6 * i,
                    (Some(nb), _) => {
                        return Err(PyValueError::new_err(format!(
                            "f_ext wrench: a batch of {nb} wrenches needs q of shape ({nb}, dof)"
                        )))
                    }
                };
                let v = nalgebra::Vector6::from_column_slice(&data[at..at + 6]);
                out.push(ExternalWrench::new(
                    *frame,
                    limbkin_core::Force::from_vector(&v),
                    self.reference,
                ));
            }
        }
        Ok(out)
    }
}

#[pymethods]
impl Robot {
    /// Robot.from_urdf(path, base=None, tip=None, strict=False, limits=None)
    ///
    /// The chain `base → tip` of a URDF file (defaults: the root link, and the single leaf).
    /// Gravity is the URDF root's −z (9.81 m/s²) expressed in the base frame, the links
    /// above the base at rest (joints at 0). Doubtful inertias of links the chain carries,
    /// and revolute or prismatic joints without `<limit>` (loaded as unlimited), warn with
    /// `ModelWarning`; `strict=True` makes them `ModelError` / `UrdfError`. `limits`: a dict
    /// overriding some of `limbkin.URDF_LIMITS` (max_bytes, max_depth, max_nodes,
    /// max_name_length, max_attribute_length); a document beyond one is a `UrdfError`
    /// naming it.
    #[staticmethod]
    #[pyo3(signature = (path, base=None, tip=None, strict=false, limits=None))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        base: Option<String>,
        tip: Option<String>,
        strict: bool,
        limits: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let options = urdf_options(base, tip, strict, limits)?;
        let model = py.detach(|| Model::from_urdf_file(&path, &options)).py()?;
        Self::new(py, model, 1)
    }

    /// Robot.from_urdf_string(xml, base=None, tip=None, strict=False, limits=None): as
    /// `from_urdf`, from text.
    #[staticmethod]
    #[pyo3(signature = (xml, base=None, tip=None, strict=false, limits=None))]
    fn from_urdf_string(
        py: Python<'_>,
        xml: &str,
        base: Option<String>,
        tip: Option<String>,
        strict: bool,
        limits: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let options = urdf_options(base, tip, strict, limits)?;
        let model = py.detach(|| Model::from_urdf_str(xml, &options)).py()?;
        Self::new(py, model, 1)
    }

    /// Robot.from_dh(rows, convention="standard", base=None, tool=None, strict=False)
    ///
    /// `rows`: dicts with `type` ("R" or "P"), `a`, `alpha`, `d`, `theta` and optional
    /// `name`, `lower`, `upper`, `velocity`, `effort`, `mass`, `com`, `inertia` (3×3 about
    /// the centre of mass, DH frame i axes). The joint variable adds to `theta` (R) or `d` (P).
    /// `convention`: "standard" (Rz(θ)·Tz(d)·Tx(a)·Rx(α)) or "modified" (Craig:
    /// Rx(α)·Tx(a)·Rz(θ)·Tz(d)). `base`, `tool`: 4×4 transforms. `strict=True` turns
    /// doubtful inertias (a `ModelWarning` otherwise) into `ModelError`.
    #[staticmethod]
    #[pyo3(signature = (rows, convention="standard", base=None, tool=None, strict=false))]
    fn from_dh(
        py: Python<'_>,
        rows: &Bound<'_, PyAny>,
        convention: &str,
        base: Option<&Bound<'_, PyAny>>,
        tool: Option<&Bound<'_, PyAny>>,
        strict: bool,
    ) -> PyResult<Self> {
        let convention = match convention {
            "standard" => DhConvention::Standard,
            "modified" => DhConvention::Modified,
            other => {
                return Err(PyValueError::new_err(format!(
                    "convention: expected \"standard\" or \"modified\", got {other:?}"
                )))
            }
        };
        let rows = spec::dh_rows(rows)?;
        let base = base.map(|b| spec::transform(b, "base")).transpose()?;
        let tool = tool.map(|t| spec::transform(t, "tool")).transpose()?;
        let model = Model::from_dh(&rows, convention, base, tool).py()?;
        if let (true, Some(d)) = (strict, model.diagnostics().first()) {
            return Err(crate::errors::ModelError::new_err(format!(
                "invalid model: strict mode: {}",
                d
            )));
        }
        Self::new(py, model, 1)
    }

    /// Builds a robot from the specification dict of `limbkin.ChainBuilder` (use that class).
    #[staticmethod]
    #[pyo3(signature = (spec, strict=false))]
    fn _from_chain(py: Python<'_>, spec: &Bound<'_, PyAny>, strict: bool) -> PyResult<Self> {
        Self::new(py, spec::chain(spec)?.strict(strict).build().py()?, 2)
    }

    /// Rebuilds a robot from `__reduce__`'s state (exact round trip).
    #[staticmethod]
    fn _from_state(state: &[u8]) -> PyResult<Self> {
        let invalid = |e: String| PyValueError::new_err(format!("invalid Robot state: {e}"));
        let (mut model, rest): (Model<f64>, &[u8]) =
            postcard::take_from_bytes(state).map_err(|e| invalid(e.to_string()))?;
        if !rest.is_empty() {
            return Err(invalid(format!("{} trailing bytes", rest.len())));
        }
        model
            .check_consistency()
            .map_err(|e| invalid(e.to_string()))?;
        Ok(Self {
            model,
            pool: WorkspacePool,
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let bytes = postcard::to_allocvec(&slf.borrow().model)
            .map_err(|e| PyValueError::new_err(format!("cannot serialize the robot: {e}")))?;
        let ctor = slf.get_type().getattr("_from_state")?;
        let args = PyTuple::new(py, [PyBytes::new(py, &bytes)])?;
        PyTuple::new(py, [ctor, args.into_any()])
    }

    fn __eq__(&self, other: PyRef<'_, Robot>) -> bool {
        self.model == other.model
    }

    fn __repr__(&self) -> String {
        let names: Vec<&str> = self
            .model
            .joints()
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        let tip = &self.model.frames()[self.model.tip_link().0].name;
        format!(
            "Robot(name={:?}, dof={}, base={:?}, tip={:?}, joints={:?})",
            self.model.name(),
            self.model.dof(),
            self.model.base_name(),
            tip,
            names
        )
    }

    /// Number of joint variables (length of `q`).
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Model name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().into()
    }

    /// Name of the base link: every pose and WORLD quantity is expressed in it.
    #[getter]
    fn base_name(&self) -> String {
        self.model.base_name().into()
    }

    /// Name of the tip link (the tool frame is the tip link composed with `tool`).
    #[getter]
    fn tip_name(&self) -> String {
        self.model.frames()[self.model.tip_link().0]
            .name
            .to_string()
    }

    /// Names of the joints, base → tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .joints()
            .iter()
            .map(|j| j.name.to_string())
            .collect()
    }

    /// "revolute", "continuous" (revolute without position limits) or "prismatic", per joint.
    #[getter]
    fn joint_types(&self) -> Vec<&'static str> {
        self.model
            .joints()
            .iter()
            .map(|j| match j.kind {
                JointKind::Prismatic => "prismatic",
                JointKind::Revolute
                    if !j.limits.lower.is_finite() && !j.limits.upper.is_finite() =>
                {
                    "continuous"
                }
                JointKind::Revolute => "revolute",
            })
            .collect()
    }

    /// Names of every frame (links, the base, the tool frame, user frames).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model
            .frames()
            .iter()
            .map(|f| f.name.to_string())
            .collect()
    }

    /// Lower position limits, shape (dof,) (-inf where unbounded).
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.limits.lower))
    }

    /// Upper position limits, shape (dof,) (+inf where unbounded).
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.limits.upper))
    }

    /// Velocity limits, shape (dof,).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.limits.velocity))
    }

    /// Effort limits, shape (dof,).
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.limits.effort))
    }

    /// Gravity in the base frame, shape (3,), default (0, 0, -9.81) m/s².
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.model.gravity().as_slice())
    }

    #[setter(gravity)]
    fn set_gravity(&mut self, g: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = crate::convert::fixed(g, "gravity", &[3])?;
        self.model.set_gravity(Vector3::from_column_slice(&v)).py()
    }

    /// Tool transform (tip link → tool frame), shape (4, 4).
    #[getter]
    fn tool<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut out = [0.0; 16];
        crate::declare::write_pose(self.model.tool(), &mut out);
        PyArray1::from_slice(py, &out).reshape([4, 4])
    }

    #[setter(tool)]
    fn set_tool(&mut self, t: &Bound<'_, PyAny>) -> PyResult<()> {
        self.model.set_tool(spec::transform(t, "tool")?).py()
    }

    /// Warnings raised while loading (doubtful inertias …), as sentences.
    #[getter]
    fn diagnostics(&self) -> Vec<String> {
        self.model
            .diagnostics()
            .iter()
            .map(|d| d.to_string())
            .collect()
    }

    /// neutral_configuration() -> (dof,): zeros, moved inside the limits where 0 is outside
    /// (to the middle of a bounded range, or the nearest limit).
    fn neutral_configuration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.neutral())
    }

    /// random_configuration(n=None, seed=None) -> (dof,) or (n, dof)
    ///
    /// Uniform within the position limits (unbounded joints in [-pi, pi]; a joint bounded
    /// on one side only in a 2 pi wide range from that limit); `seed` as
    /// numpy.random.default_rng.
    #[pyo3(signature = (n=None, seed=None))]
    fn random_configuration<'py>(
        &self,
        py: Python<'py>,
        n: Option<&Bound<'py, PyAny>>,
        seed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = match n.filter(|n| !n.is_none()) {
            None => None,
            Some(v) => {
                // ints and numpy integers (anything with __index__), not bools
                let integer =
                    !v.is_instance_of::<pyo3::types::PyBool>() && v.hasattr("__index__")?;
                if !integer {
                    return Err(PyTypeError::new_err(
                        "n: expected an integer number of configurations",
                    ));
                }
                let count: i128 = v.call_method0("__index__")?.extract().unwrap_or(i128::MAX);
                if count < 0 {
                    return Err(PyValueError::new_err(format!(
                        "n: expected a number of configurations >= 0, got {count}"
                    )));
                }
                match usize::try_from(count).ok().filter(|&c| c <= 1 << 40) {
                    Some(c) => Some(c),
                    None => {
                        return Err(PyValueError::new_err(format!(
                            "n: {v} configurations are too many (at most 2**40)"
                        )))
                    }
                }
            }
        };
        let pi = std::f64::consts::PI;
        // unbounded sides: [-pi, pi] when both are open, else a 2 pi wide range from the finite one
        let (lo, hi): (Vec<f64>, Vec<f64>) = self
            .model
            .joints()
            .iter()
            .map(
                |j| match (j.limits.lower.is_finite(), j.limits.upper.is_finite()) {
                    (true, true) => (j.limits.lower, j.limits.upper),
                    (true, false) => (j.limits.lower, j.limits.lower + 2.0 * pi),
                    (false, true) => (j.limits.upper - 2.0 * pi, j.limits.upper),
                    (false, false) => (-pi, pi),
                },
            )
            .unzip();
        let rng = py
            .import("numpy")?
            .getattr("random")?
            .call_method1("default_rng", (seed,))
            .map_err(|e| {
                let text = e.value(py).to_string();
                let named = format!("seed: as numpy.random.default_rng takes ({text})");
                if e.is_instance_of::<PyValueError>(py) {
                    PyValueError::new_err(named)
                } else {
                    PyTypeError::new_err(named)
                }
            })?;
        let (lo, hi) = (PyArray1::from_vec(py, lo), PyArray1::from_vec(py, hi));
        let size = match n {
            Some(n) => PyTuple::new(py, [n, self.model.dof()])?.into_any(),
            None => PyTuple::new(py, [self.model.dof()])?.into_any(),
        };
        rng.call_method1("uniform", (lo, hi, size))
    }

    /// within_limits(q) -> bool, or (B,) bool array: lower <= q <= upper for every joint.
    fn within_limits<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.model.dof();
        let q = vectors(q, "q", dof)?;
        let ok: Vec<bool> = q
            .data()
            .chunks(dof.max(1))
            .map(|row| {
                row.iter()
                    .zip(self.model.joints())
                    .all(|(x, j)| j.limits.lower <= *x && *x <= j.limits.upper)
            })
            .collect();
        Ok(match q.batch {
            None => pyo3::types::PyBool::new(py, ok[0]).to_owned().into_any(),
            Some(_) => PyArray1::from_vec(py, ok).into_any(),
        })
    }

    /// clamp(q) -> same shape as q: each joint clipped into its position limits.
    fn clamp<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let dof = self.model.dof();
        let q = vectors(q, "q", dof)?;
        let out = output(py, None, &batched_shape(q.batch, &[dof]))?;
        {
            let mut w = writable(&out)?;
            for (o, (x, i)) in w
                .as_slice_mut()?
                .iter_mut()
                .zip(q.data().iter().zip((0..dof).cycle()))
            {
                let l = &self.model.joints()[i].limits;
                *o = x.clamp(l.lower, l.upper);
            }
        }
        Ok(out)
    }
}

/// The names and defaults of the URDF input limits (`limbkin.URDF_LIMITS`).
pub(crate) fn urdf_limits_table(limits: &UrdfLimits) -> [(&'static str, u64); 5] {
    [
        ("max_bytes", limits.max_bytes as u64),
        ("max_depth", limits.max_depth as u64),
        ("max_nodes", u64::from(limits.max_nodes)),
        ("max_name_length", limits.max_name_length as u64),
        ("max_attribute_length", limits.max_attribute_length as u64),
    ]
}

/// `UrdfOptions` from the keyword arguments; `limits` keys checked by name.
fn urdf_options(
    base: Option<String>,
    tip: Option<String>,
    strict: bool,
    limits: Option<&Bound<'_, PyDict>>,
) -> PyResult<UrdfOptions> {
    let mut l = UrdfLimits::default();
    for (key, value) in limits.into_iter().flat_map(|d| d.iter()) {
        let key: String = key
            .extract()
            .map_err(|_| PyTypeError::new_err("limits: keys must be strings"))?;
        let known = urdf_limits_table(&l).map(|(name, _)| name);
        if !known.contains(&key.as_str()) {
            return Err(PyKeyError::new_err(format!(
                "limits: unknown limit '{key}'; known: {}",
                known.join(", ")
            )));
        }
        if value.is_instance_of::<pyo3::types::PyBool>()
            || !value.is_instance_of::<pyo3::types::PyInt>()
        {
            return Err(PyTypeError::new_err(format!(
                "limits['{key}']: expected a non-negative integer"
            )));
        }
        let n: u64 = value.extract().map_err(|_| {
            PyValueError::new_err(format!(
                "limits['{key}']: expected a non-negative integer below 2**64, got {value}"
            ))
        })?;
        let too_big = || PyValueError::new_err(format!("limits['{key}']: {n} is too large"));
        match key.as_str() {
            "max_bytes" => l.max_bytes = usize::try_from(n).map_err(|_| too_big())?,
            "max_depth" => l.max_depth = usize::try_from(n).map_err(|_| too_big())?,
            "max_nodes" => l.max_nodes = u32::try_from(n).map_err(|_| too_big())?,
            "max_name_length" => l.max_name_length = usize::try_from(n).map_err(|_| too_big())?,
            _ => l.max_attribute_length = usize::try_from(n).map_err(|_| too_big())?,
        }
    }
    Ok(UrdfOptions {
        base,
        tip,
        strict,
        limits: l,
    })
}
