//! Model specifications coming from Python: DH rows and the custom-chain builder's dict.

use crate::convert::fixed;
use limbkin_core::model::frame::FrameKind;
use limbkin_core::{ChainBuilder, DhJoint, Inertia, JointKind, JointLimits, SE3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyDictMethods};

/// A 4×4 homogeneous transform from any array-like.
pub fn transform(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<SE3<f64>> {
    let d = fixed(obj, name, &[4, 4])?;
    let last_row = [d[12], d[13], d[14], d[15]];
    if last_row != [0.0, 0.0, 0.0, 1.0] {
        return Err(PyValueError::new_err(format!(
            "{name}: the last row of a homogeneous transform must be [0, 0, 0, 1]"
        )));
    }
    Ok(SE3::from_homogeneous(&Matrix4::from_row_slice(&d)))
}

fn vector3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    Ok(Vector3::from_column_slice(&fixed(obj, name, &[3])?))
}

fn matrix3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix3<f64>> {
    Ok(Matrix3::from_row_slice(&fixed(obj, name, &[3, 3])?))
}

/// Reads a mapping, rejecting unknown keys (a typo must not silently become a default).
struct Row<'py> {
    dict: Bound<'py, PyDict>,
    what: String,
}

impl<'py> Row<'py> {
    fn new(obj: &Bound<'py, PyAny>, what: String, allowed: &[&str]) -> PyResult<Self> {
        let dict = obj
            .cast::<PyDict>()
            .map_err(|_| PyTypeError::new_err(format!("{what}: expected a dict")))?
            .clone();
        for key in dict.keys() {
            let k: String = key
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{what}: keys must be strings")))?;
            if !allowed.contains(&k.as_str()) {
                return Err(PyValueError::new_err(format!(
                    "{what}: unknown key {k:?} (allowed: {})",
                    allowed.join(", ")
                )));
            }
        }
        Ok(Self { dict, what })
    }

    fn get(&self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(self.dict.get_item(key)?.filter(|v| !v.is_none()))
    }

    fn f64_or(&self, key: &str, default: f64) -> PyResult<f64> {
        match self.get(key)? {
            None => Ok(default),
            Some(v) => {
                let x: f64 = v.extract().map_err(|_| {
                    PyTypeError::new_err(format!("{}: {key} must be a number", self.what))
                })?;
                if x.is_nan() {
                    return Err(PyValueError::new_err(format!(
                        "{}: {key} is NaN",
                        self.what
                    )));
                }
                Ok(x)
            }
        }
    }

    fn finite_or(&self, key: &str, default: f64) -> PyResult<f64> {
        let x = self.f64_or(key, default)?;
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "{}: {key} must be finite",
                self.what
            )));
        }
        Ok(x)
    }

    fn string(&self, key: &str) -> PyResult<Option<String>> {
        self.get(key)?
            .map(|v| {
                v.extract::<String>().map_err(|_| {
                    PyTypeError::new_err(format!("{}: {key} must be a string", self.what))
                })
            })
            .transpose()
    }

    fn limits(&self) -> PyResult<JointLimits<f64>> {
        let inf = f64::INFINITY;
        Ok(JointLimits {
            lower: self.f64_or("lower", -inf)?,
            upper: self.f64_or("upper", inf)?,
            velocity: self.f64_or("velocity", inf)?,
            effort: self.f64_or("effort", inf)?,
        })
    }

    /// `mass`, `com` (3) and `inertia` (3×3 about the centre of mass), when `mass` is given.
    fn inertia(&self) -> PyResult<Option<Inertia<f64>>> {
        let Some(_) = self.get("mass")? else {
            if self.get("com")?.is_some() || self.get("inertia")?.is_some() {
                return Err(PyValueError::new_err(format!(
                    "{}: com and inertia need a mass",
                    self.what
                )));
            }
            return Ok(None);
        };
        let mass = self.finite_or("mass", 0.0)?;
        let com = self
            .get("com")?
            .map(|c| vector3(&c, &format!("{}: com", self.what)))
            .transpose()?
            .unwrap_or_default();
        let rot = self
            .get("inertia")?
            .map(|i| matrix3(&i, &format!("{}: inertia", self.what)))
            .transpose()?
            .unwrap_or_else(Matrix3::zeros);
        Ok(Some(Inertia::new(mass, com, rot)))
    }
}

fn joint_kind(s: &str, what: &str) -> PyResult<(JointKind, bool)> {
    match s.to_ascii_lowercase().as_str() {
        "r" | "revolute" => Ok((JointKind::Revolute, false)),
        "continuous" => Ok((JointKind::Revolute, true)),
        "p" | "prismatic" => Ok((JointKind::Prismatic, false)),
        _ => Err(PyValueError::new_err(format!(
            "{what}: type must be \"R\" or \"P\" (revolute/prismatic), got {s:?}"
        ))),
    }
}

const DH_KEYS: &[&str] = &[
    "type", "a", "alpha", "d", "theta", "name", "lower", "upper", "velocity", "effort", "mass",
    "com", "inertia",
];

/// DH rows from a sequence of dicts.
pub fn dh_rows(rows: &Bound<'_, PyAny>) -> PyResult<Vec<DhJoint<f64>>> {
    let mut out = Vec::new();
    let items = rows
        .try_iter()
        .ok()
        .filter(|_| !rows.is_instance_of::<pyo3::types::PyString>())
        .ok_or_else(|| {
            let kind = rows
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default();
            pyo3::exceptions::PyTypeError::new_err(format!(
                "rows: expected a sequence of dicts (one per DH row), got {kind}"
            ))
        })?;
    for (i, row) in items.enumerate() {
        let row = Row::new(&row?, format!("rows[{i}]"), DH_KEYS)?;
        let kind = row.string("type")?.ok_or_else(|| {
            PyValueError::new_err(format!("rows[{i}]: missing key \"type\" (\"R\" or \"P\")"))
        })?;
        let (kind, _) = joint_kind(&kind, &row.what)?;
        let (a, alpha, d, theta) = (
            row.finite_or("a", 0.0)?,
            row.finite_or("alpha", 0.0)?,
            row.finite_or("d", 0.0)?,
            row.finite_or("theta", 0.0)?,
        );
        let mut j = match kind {
            JointKind::Revolute => DhJoint::revolute(a, alpha, d, theta),
            JointKind::Prismatic => DhJoint::prismatic(a, alpha, d, theta),
        };
        j.name = row.string("name")?.map(limbkin_core::Name::from);
        j.limits = row.limits()?;
        j.inertia = row.inertia()?;
        out.push(j);
    }
    Ok(out)
}

const CHAIN_KEYS: &[&str] = &[
    "name", "base", "gravity", "tool", "tip", "joints", "bodies", "frames",
];
const JOINT_KEYS: &[&str] = &[
    "name",
    "type",
    "origin",
    "axis",
    "lower",
    "upper",
    "velocity",
    "effort",
    "damping",
    "friction",
    "armature",
    "stiffness",
    "rest_position",
];
const BODY_KEYS: &[&str] = &["joint", "name", "mass", "com", "inertia"];
const FRAME_KEYS: &[&str] = &["joint", "name", "origin"];

fn parent_index(row: &Row<'_>) -> PyResult<usize> {
    match row.get("joint")? {
        None => Err(PyValueError::new_err(format!(
            "{}: missing key \"joint\"",
            row.what
        ))),
        Some(v) => v.extract::<usize>().map_err(|_| {
            PyTypeError::new_err(format!("{}: joint must be an index >= 0", row.what))
        }),
    }
}

/// A custom chain from the Python `ChainBuilder`'s specification dict.
pub fn chain(spec: &Bound<'_, PyAny>) -> PyResult<ChainBuilder<f64>> {
    let top = Row::new(spec, "chain".into(), CHAIN_KEYS)?;
    let mut b = ChainBuilder::new();
    if let Some(n) = top.string("name")? {
        b = b.name(&n);
    }
    if let Some(n) = top.string("base")? {
        b = b.base_name(&n);
    }
    if let Some(g) = top.get("gravity")? {
        b = b.gravity(vector3(&g, "gravity")?);
    }
    if let Some(t) = top.get("tool")? {
        b = b.tool(transform(&t, "tool")?);
    }
    if let Some(t) = top.string("tip")? {
        b = b.tip(&t);
    }
    let list = |key: &str| -> PyResult<Vec<Bound<'_, PyAny>>> {
        match top.get(key)? {
            None => Ok(Vec::new()),
            Some(v) => v.try_iter()?.collect(),
        }
    };
    for (i, j) in list("joints")?.iter().enumerate() {
        let row = Row::new(j, format!("joints[{i}]"), JOINT_KEYS)?;
        let name = row
            .string("name")?
            .unwrap_or_else(|| format!("joint{}", i + 1));
        let (kind, continuous) = joint_kind(
            &row.string("type")?.unwrap_or_else(|| "revolute".into()),
            &row.what,
        )?;
        let origin = row
            .get("origin")?
            .map(|o| transform(&o, &format!("{}: origin", row.what)))
            .transpose()?
            .unwrap_or_default();
        let axis = row
            .get("axis")?
            .map(|a| vector3(&a, &format!("{}: axis", row.what)))
            .transpose()?
            .unwrap_or_else(Vector3::z);
        let mut limits = row.limits()?;
        if continuous {
            limits.lower = f64::NEG_INFINITY;
            limits.upper = f64::INFINITY;
        }
        b = b
            .joint(&name, kind, origin, axis)
            .limits(limits)
            .dynamics(
                row.finite_or("damping", 0.0)?,
                row.finite_or("friction", 0.0)?,
            )
            .armature(row.finite_or("armature", 0.0)?)
            .spring(
                row.finite_or("stiffness", 0.0)?,
                row.finite_or("rest_position", 0.0)?,
            );
    }
    for (i, body) in list("bodies")?.iter().enumerate() {
        let row = Row::new(body, format!("bodies[{i}]"), BODY_KEYS)?;
        let parent = parent_index(&row)?;
        let name = row.string("name")?.unwrap_or_else(|| format!("body{i}"));
        let inertia = row.inertia()?.unwrap_or_default();
        b = b.body_on(parent, &name, inertia);
    }
    for (i, frame) in list("frames")?.iter().enumerate() {
        let row = Row::new(frame, format!("frames[{i}]"), FRAME_KEYS)?;
        let parent = parent_index(&row)?;
        let name = row
            .string("name")?
            .ok_or_else(|| PyValueError::new_err(format!("frames[{i}]: missing key \"name\"")))?;
        let origin = row
            .get("origin")?
            .map(|o| transform(&o, &format!("{}: origin", row.what)))
            .transpose()?
            .unwrap_or_default();
        b = b.frame_on(&name, parent, origin, FrameKind::User);
    }
    Ok(b)
}
