//! Warnings about physically doubtful but common data (many vendor URDFs have them).

use crate::model::name::Name;
use core::fmt;

/// Kinds of doubtful data that load with a warning (an error in strict mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DiagnosticKind {
    /// The rotational inertia has a negative eigenvalue.
    #[default]
    InertiaNotPositiveSemidefinite,
    /// The principal moments break the triangle inequality `I1 + I2 ≥ I3`.
    InertiaTriangleInequality,
    /// Zero rotational inertia with a non-zero mass.
    ZeroInertiaWithMass,
    /// A revolute or prismatic joint without `<limit>` (the URDF spec requires one),
    /// loaded as unlimited. Concerns a joint, not a link.
    JointWithoutLimit,
}

impl DiagnosticKind {
    /// The doubt, in words.
    pub fn description(&self) -> &'static str {
        match self {
            DiagnosticKind::InertiaNotPositiveSemidefinite => {
                "rotational inertia is not positive semi-definite"
            }
            DiagnosticKind::InertiaTriangleInequality => {
                "principal moments break the triangle inequality"
            }
            DiagnosticKind::ZeroInertiaWithMass => "zero rotational inertia with non-zero mass",
            DiagnosticKind::JointWithoutLimit => {
                "no <limit> (the URDF spec requires one for revolute and prismatic joints); \
                 loaded as unlimited"
            }
        }
    }

    /// Whether the diagnostic names a joint (else a link).
    pub fn concerns_joint(&self) -> bool {
        matches!(self, DiagnosticKind::JointWithoutLimit)
    }
}

/// One warning, naming the link it concerns; its `Display` is the readable sentence
/// (`link "x": zero rotational inertia with non-zero mass`).
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostic {
    /// What is doubtful.
    pub kind: DiagnosticKind,
    /// The link (or body, or joint: [`DiagnosticKind::concerns_joint`]) concerned.
    pub link: Name,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = if self.kind.concerns_joint() {
            "joint"
        } else {
            "link"
        };
        write!(f, "{what} {:?}: {}", self.link, self.kind.description())
    }
}
