//! Every rule a model obeys, in one place. The builder, the passive-property setter and
//! the consistency check of deserialized models all call these functions.
//!
//! - errors (results would be meaningless): non-finite numbers, a zero axis,
//!   `lower > upper`, negative limits, passive properties or mass, duplicate names, a
//!   non-rigid transform, no movable joint, indices out of range;
//! - warnings ([`Diagnostic`]s; common in real vendor URDFs): an inertia that is not
//!   positive semi-definite, breaks the triangle inequality, or is zero with a non-zero
//!   mass. In strict mode they become errors.

use crate::error::{invalid, Error, Problem, Result, Subject};
use crate::model::diagnostics::{Diagnostic, DiagnosticKind};
use crate::model::frame::Frame;
use crate::model::joint::Joint;
use crate::model::limits::JointLimits;
use crate::model::name::Name;
use crate::model::JointDynamics;
use crate::spatial::{inertia::Inertia, se3::SE3};
use crate::Real;
use nalgebra::{Matrix3, Vector3};

/// Largest deviation of `RᵀR` from the identity accepted for a rigid transform; allows
/// rotations that went through `f32` or were printed with ~7 digits.
pub(crate) const RIGID_TOLERANCE: f64 = 1e-6;
/// Relative tolerance of the inertia checks (eigenvalues are computed, not exact).
const INERTIA_TOLERANCE: f64 = 1e-9;
/// Largest deviation of a stored joint axis from unit length (deserialized models).
const UNIT_AXIS_TOLERANCE: f64 = 1e-9;

/// Rejects non-finite or non-rigid transforms.
pub(crate) fn rigid<T: Real>(subject: impl FnOnce() -> Subject, m: &SE3<T>) -> Result<()> {
    if !m.is_finite() {
        return invalid(subject(), Problem::NonFiniteTransform);
    }
    let tol: T = nalgebra::convert(RIGID_TOLERANCE);
    let err = (m.rotation.transpose() * m.rotation - Matrix3::identity()).amax();
    if err > tol || m.rotation.determinant() <= T::zero() {
        return invalid(subject(), Problem::NotARotation);
    }
    Ok(())
}

/// Position, velocity and effort limits.
pub(crate) fn limits<T: Real>(name: &Name, l: &JointLimits<T>) -> Result<()> {
    let bad = |p| invalid(Subject::Joint(name.clone()), p);
    #[allow(clippy::eq_op)] // x != x is the generic NaN test
    let nan = |x: T| x != x;
    if nan(l.lower) || nan(l.upper) || nan(l.velocity) || nan(l.effort) {
        return bad(Problem::LimitNaN);
    }
    if l.lower > l.upper {
        return bad(Problem::LowerAboveUpper);
    }
    if l.lower == l.upper && !l.lower.is_finite() {
        return bad(Problem::SameInfiniteLimits);
    }
    if l.velocity < T::zero() || l.effort < T::zero() {
        return bad(Problem::NegativeLimit);
    }
    Ok(())
}

/// Damping, friction, armature, stiffness finite and `≥ 0`; the rest position finite.
pub(crate) fn passive<T: Real>(name: &Name, d: &JointDynamics<T>) -> Result<()> {
    for (what, v) in [
        ("damping", d.damping),
        ("friction", d.friction),
        ("armature", d.armature),
        ("stiffness", d.stiffness),
    ] {
        if !v.is_finite() || v < T::zero() {
            return invalid(
                Subject::Joint(name.clone()),
                Problem::NegativeOrNonFinite(what),
            );
        }
    }
    if !d.rest_position.is_finite() {
        return invalid(Subject::Joint(name.clone()), Problem::NonFiniteRestPosition);
    }
    Ok(())
}

/// The axis as given to the builder: finite and non-zero.
pub(crate) fn axis<T: Real>(name: &Name, axis: &Vector3<T>) -> Result<()> {
    if !axis.iter().all(|a| a.is_finite()) {
        return invalid(Subject::Joint(name.clone()), Problem::NonFiniteAxis);
    }
    if axis.norm() == T::zero() {
        return invalid(Subject::Joint(name.clone()), Problem::ZeroAxis);
    }
    Ok(())
}

/// One joint: placement, axis (unit length when `stored`, i.e. not normalized by the
/// builder), limits and passive properties.
pub(crate) fn joint<T: Real>(j: &Joint<T>, stored: bool) -> Result<()> {
    rigid(|| Subject::JointPlacement(j.name.clone()), &j.placement)?;
    axis(&j.name, &j.axis)?;
    if stored {
        let tol: T = nalgebra::convert(UNIT_AXIS_TOLERANCE);
        if (j.axis.norm() - T::one()).abs() > tol {
            return invalid(Subject::Joint(j.name.clone()), Problem::AxisNotUnit);
        }
    }
    limits(&j.name, &j.limits)?;
    passive(&j.name, &j.passive())
}

/// No two joints share a name.
pub(crate) fn unique_joint_names<T: Real>(joints: &[Joint<T>]) -> Result<()> {
    match first_repeated(joints, |j| j.name.as_str()) {
        Some(i) => invalid(
            Subject::Joint(joints[i].name.clone()),
            Problem::DuplicateName,
        ),
        None => Ok(()),
    }
}

/// The first item (in order) whose name an earlier item has. Up to [`SCAN_UP_TO`] items
/// (every fixed-capacity model) the plain pairwise scan, which allocates nothing; beyond,
/// with `alloc`, a sort, O(n log n) (a URDF may have 10⁴ frames).
fn first_repeated<X>(items: &[X], name: impl Fn(&X) -> &str) -> Option<usize> {
    let scan = |items: &[X]| {
        (0..items.len()).find(|&i| items[..i].iter().any(|o| name(o) == name(&items[i])))
    };
    if items.len() <= SCAN_UP_TO {
        return scan(items);
    }
    #[cfg(feature = "alloc")]
    {
        let mut order: alloc::vec::Vec<usize> = (0..items.len()).collect();
        order.sort_unstable_by(|&a, &b| name(&items[a]).cmp(name(&items[b])).then(a.cmp(&b)));
        order
            .windows(2)
            .filter(|w| name(&items[w[0]]) == name(&items[w[1]]))
            .map(|w| w[1])
            .min()
    }
    #[cfg(not(feature = "alloc"))]
    scan(items)
}

/// Up to this many names, duplicates are found by the pairwise scan (≤ 32,640 comparisons).
const SCAN_UP_TO: usize = 256;

/// Frames: unique names, parents in `0..=dof`, rigid placements.
pub(crate) fn frames<T: Real>(frames: &[Frame<T>], dof: usize) -> Result<()> {
    if let Some(i) = first_repeated(frames, |f| f.name.as_str()) {
        return invalid(
            Subject::Frame(frames[i].name.clone()),
            Problem::DuplicateName,
        );
    }
    for f in frames.iter() {
        if f.parent > dof {
            return invalid(
                Subject::Frame(f.name.clone()),
                Problem::ParentMissing {
                    parent: f.parent,
                    dof,
                },
            );
        }
        rigid(|| Subject::FramePlacement(f.name.clone()), &f.placement)?;
    }
    Ok(())
}

/// Gravity finite.
pub(crate) fn gravity<T: Real>(g: &Vector3<T>) -> Result<()> {
    match g.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            argument: "gravity",
            index,
        }),
        None => Ok(()),
    }
}

/// The inertia of a body: errors for meaningless data, `warn` for doubtful data.
pub(crate) fn inertia<T: Real>(
    link: &Name,
    i: &Inertia<T>,
    mut warn: impl FnMut(Diagnostic),
) -> Result<()> {
    let bad = |p| invalid(Subject::Link(link.clone()), p);
    let finite = i.mass.is_finite()
        && i.com.iter().all(|x| x.is_finite())
        && i.rotational.iter().all(|x| x.is_finite());
    if !finite {
        return bad(Problem::NonFiniteInertia);
    }
    if i.mass < T::zero() {
        return bad(Problem::NegativeMass);
    }
    let scale = i.rotational.amax();
    let tol = nalgebra::convert::<f64, T>(INERTIA_TOLERANCE) * scale;
    if (i.rotational - i.rotational.transpose()).amax() > tol {
        return bad(Problem::AsymmetricInertia);
    }
    let mut doubt = |kind| {
        warn(Diagnostic {
            kind,
            link: link.clone(),
        })
    };
    if scale == T::zero() {
        if i.mass > T::zero() {
            doubt(DiagnosticKind::ZeroInertiaWithMass);
        }
        return Ok(());
    }
    let eig = i.rotational.symmetric_eigenvalues();
    let (l0, l1, l2) = sort3(eig[0], eig[1], eig[2]);
    if l0 < -tol {
        doubt(DiagnosticKind::InertiaNotPositiveSemidefinite);
    } else if l0 + l1 < l2 - tol {
        doubt(DiagnosticKind::InertiaTriangleInequality);
    }
    Ok(())
}

/// The inertia stored on a joint (deserialized models): finite, non-negative mass.
pub(crate) fn stored_inertia<T: Real>(name: &Name, i: &Inertia<T>) -> Result<()> {
    let finite = i
        .com
        .iter()
        .chain(i.rotational.iter())
        .all(|x| x.is_finite());
    if !finite || !i.mass.is_finite() || i.mass < T::zero() {
        return invalid(Subject::Joint(name.clone()), Problem::InvalidInertia);
    }
    Ok(())
}

/// In strict mode, the first diagnostic becomes an error.
pub(crate) fn strict(diagnostics: &[Diagnostic]) -> Result<()> {
    match diagnostics.first() {
        Some(d) if d.kind.concerns_joint() => {
            invalid(Subject::Joint(d.link.clone()), Problem::Strict(d.kind))
        }
        Some(d) => invalid(Subject::Link(d.link.clone()), Problem::Strict(d.kind)),
        None => Ok(()),
    }
}

fn sort3<T: Real>(a: T, b: T, c: T) -> (T, T, T) {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    let (b, c) = if b <= c { (b, c) } else { (c, b) };
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    (a, b, c)
}
