//! The human-limb functions of the core, private (not in `__all__`), wrapped by
//! `limbkin.human`: `_segment_table(source, sex) -> list[dict]` (the anthropometric tables,
//! `limbkin_core::human::segments`, the one copy of their numbers), `_human_arm`,
//! `_human_leg`, `_human_lifting` (the scaled models, `limbkin_core::human::models`) and
//! `_human_constants()` (their ranges of motion, postures and fractions).

use crate::batch::WorkspacePool;
use crate::errors::IntoPy;
use crate::robot::Robot;
use limbkin_core::human::models::{
    self, ArmDof, ArmLengths, LegLengths, LiftingLengths, Side, Subject,
};
use limbkin_core::human::segments::{table, Segment, Sex, Source};
use limbkin_core::{DefaultStorage, Model};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The value named `name` among `choices` (name, value), or a `ValueError` naming the
/// argument and the two names it takes.
fn choice<T: Copy>(argument: &str, name: &str, choices: [(&str, T); 2]) -> PyResult<T> {
    match choices.iter().find(|(n, _)| *n == name) {
        Some((_, value)) => Ok(*value),
        None => Err(PyValueError::new_err(format!(
            "{argument}: expected '{}' or '{}', got '{name}'",
            choices[0].0, choices[1].0
        ))),
    }
}

fn source(name: &str) -> PyResult<Source> {
    choice(
        "source",
        name,
        [("de_leva", Source::DeLeva), ("winter", Source::Winter)],
    )
}

fn sex(name: &str) -> PyResult<Sex> {
    choice("sex", name, [("male", Sex::Male), ("female", Sex::Female)])
}

fn side(name: &str) -> PyResult<Side> {
    choice("side", name, [("right", Side::Right), ("left", Side::Left)])
}

fn dof(name: &str) -> PyResult<ArmDof> {
    choice(
        "dof",
        name,
        [("sagittal", ArmDof::Sagittal), ("full", ArmDof::Full)],
    )
}

/// The subject of a scaled model, its sex and table source named.
fn subject(mass: f64, height: f64, sex: &str, source: &str) -> PyResult<Subject> {
    Ok(Subject {
        mass,
        height,
        sex: self::sex(sex)?,
        source: self::source(source)?,
    })
}

fn row<'py>(py: Python<'py>, s: &Segment) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", s.name)?;
    d.set_item("proximal", s.proximal)?;
    d.set_item("distal", s.distal)?;
    d.set_item("mass_fraction", s.mass_fraction)?;
    d.set_item("com_fraction", s.com_fraction)?;
    d.set_item("com_fraction_distal", s.com_fraction_distal)?;
    d.set_item("radius_sagittal", s.radius_sagittal)?;
    d.set_item("radius_transverse", s.radius_transverse)?;
    d.set_item("radius_longitudinal", s.radius_longitudinal)?;
    d.set_item("radius_com", s.radius_com)?;
    d.set_item("radius_proximal", s.radius_proximal)?;
    d.set_item("radius_distal", s.radius_distal)?;
    d.set_item("length", s.length)?;
    d.set_item("length_fraction", s.length_fraction)?;
    d.set_item("full_body", s.full_body)?;
    Ok(d)
}

/// _segment_table(source, sex) -> list[dict]: the rows of de Leva's (1996) Table 4
/// (`source="de_leva"`, per sex) or Winter's (2009) Table 4.1 (`"winter"`, the same for
/// both sexes), in table order; each dict also carries the table's reference `stature`
/// (m), `body_mass` (kg) and `citation`. Unknown names are a `ValueError` naming the
/// argument.
#[pyfunction(name = "_segment_table")]
#[pyo3(signature = (source = "de_leva", sex = "male"))]
fn segment_table<'py>(
    py: Python<'py>,
    source: &str,
    sex: &str,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let t = table(self::source(source)?, self::sex(sex)?);
    t.segments
        .iter()
        .map(|s| {
            let d = row(py, s)?;
            d.set_item("stature", t.stature)?;
            d.set_item("body_mass", t.body_mass)?;
            d.set_item("citation", t.citation)?;
            Ok(d)
        })
        .collect()
}

/// The measured lengths: a dict of the keys `allowed` to floats (None: no dict).
fn measured(lengths: Option<&Bound<'_, PyDict>>, allowed: &[&str]) -> PyResult<Vec<Option<f64>>> {
    let mut out = vec![None; allowed.len()];
    for (k, v) in lengths.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        let Some(i) = allowed.iter().position(|a| *a == key) else {
            return Err(PyValueError::new_err(format!(
                "lengths: unknown segment '{key}' (this model takes {})",
                allowed.join(", ")
            )));
        };
        out[i] = Some(v.extract().map_err(|_| {
            PyTypeError::new_err(format!("lengths['{key}']: expected a real number"))
        })?);
    }
    Ok(out)
}

fn robot(model: limbkin_core::Result<Model<f64, DefaultStorage>>) -> PyResult<Robot> {
    // like the built-in models: the diagnostics stay on robot.diagnostics (the load is a
    // point mass on purpose) without a warning
    Ok(Robot {
        model: model.py()?,
        pool: WorkspacePool,
    })
}

/// _human_arm(side, dof, mass, height, sex, source, lengths, load) -> Robot
#[pyfunction(name = "_human_arm")]
#[pyo3(signature = (side, dof, mass, height, sex, source, lengths, load))]
#[allow(clippy::too_many_arguments)]
fn human_arm(
    side: &str,
    dof: &str,
    mass: f64,
    height: f64,
    sex: &str,
    source: &str,
    lengths: Option<&Bound<'_, PyDict>>,
    load: f64,
) -> PyResult<Robot> {
    let subject = subject(mass, height, sex, source)?;
    let l = measured(lengths, &["upper_arm", "forearm", "hand"])?;
    let lengths = ArmLengths {
        upper_arm: l[0],
        forearm: l[1],
        hand: l[2],
    };
    robot(models::arm(
        &subject,
        self::side(side)?,
        self::dof(dof)?,
        &lengths,
        load,
    ))
}

/// _human_leg(side, mass, height, sex, source, lengths, load) -> Robot
#[pyfunction(name = "_human_leg")]
#[pyo3(signature = (side, mass, height, sex, source, lengths, load))]
fn human_leg(
    side: &str,
    mass: f64,
    height: f64,
    sex: &str,
    source: &str,
    lengths: Option<&Bound<'_, PyDict>>,
    load: f64,
) -> PyResult<Robot> {
    let subject = subject(mass, height, sex, source)?;
    let l = measured(lengths, &["thigh", "shank", "foot", "ankle_height"])?;
    let lengths = LegLengths {
        thigh: l[0],
        shank: l[1],
        foot: l[2],
        ankle_height: l[3],
    };
    robot(models::leg(&subject, self::side(side)?, &lengths, load))
}

/// _human_lifting(mass, height, sex, lengths, load) -> Robot
#[pyfunction(name = "_human_lifting")]
#[pyo3(signature = (mass, height, sex, lengths, load))]
fn human_lifting(
    mass: f64,
    height: f64,
    sex: &str,
    lengths: Option<&Bound<'_, PyDict>>,
    load: f64,
) -> PyResult<Robot> {
    let keys = [
        "ankle_height",
        "shank",
        "thigh",
        "pelvis",
        "trunk",
        "upper_arm",
        "forearm",
        "hand",
    ];
    let l = measured(lengths, &keys)?;
    let lengths = LiftingLengths {
        ankle_height: l[0],
        shank: l[1],
        thigh: l[2],
        pelvis: l[3],
        trunk: l[4],
        upper_arm: l[5],
        forearm: l[6],
        hand: l[7],
    };
    robot(models::lifting(
        mass,
        height,
        self::sex(sex)?,
        &lengths,
        load,
    ))
}

/// _human_constants() -> dict: RANGES_OF_MOTION (joint -> (lower°, upper°)),
/// LIFTING_JOINTS, LIFTING_POSTURES (name -> degrees), ANKLE_HEIGHT_FRACTION,
/// WINTER_FOOT_LENGTH_FRACTION.
#[pyfunction(name = "_human_constants")]
fn human_constants(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let ranges = PyDict::new(py);
    for (name, lo, hi) in models::RANGES_OF_MOTION.iter() {
        ranges.set_item(*name, (*lo, *hi))?;
    }
    d.set_item("RANGES_OF_MOTION", ranges)?;
    d.set_item("LIFTING_JOINTS", models::LIFTING_JOINTS.to_vec())?;
    let postures = PyDict::new(py);
    for (name, angles) in models::LIFTING_POSTURES.iter() {
        postures.set_item(*name, angles.to_vec())?;
    }
    d.set_item("LIFTING_POSTURES", postures)?;
    d.set_item("ANKLE_HEIGHT_FRACTION", models::ANKLE_HEIGHT_FRACTION)?;
    d.set_item(
        "WINTER_FOOT_LENGTH_FRACTION",
        models::WINTER_FOOT_LENGTH_FRACTION,
    )?;
    Ok(d)
}

/// Adds the human-limb functions to the module, outside `__all__`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.setattr("_segment_table", wrap_pyfunction!(segment_table, m)?)?;
    m.setattr("_human_arm", wrap_pyfunction!(human_arm, m)?)?;
    m.setattr("_human_leg", wrap_pyfunction!(human_leg, m)?)?;
    m.setattr("_human_lifting", wrap_pyfunction!(human_lifting, m)?)?;
    m.setattr("_human_constants", wrap_pyfunction!(human_constants, m)?)?;
    Ok(())
}
