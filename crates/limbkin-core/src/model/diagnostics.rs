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
        }
    }
}

/// One warning, naming the link it concerns; its `Display` is the readable sentence
/// (`link "x": zero rotational inertia with non-zero mass`).
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostic {
    /// What is doubtful.
    pub kind: DiagnosticKind,
    /// The link (or body) concerned.
    pub link: Name,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "link {:?}: {}", self.link, self.kind.description())
    }
}
