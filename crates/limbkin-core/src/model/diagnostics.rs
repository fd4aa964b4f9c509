//! Warnings about physically doubtful but common data (many vendor URDFs have them).

use alloc::string::String;

/// Kinds of doubtful data that load with a warning (an error in strict mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DiagnosticKind {
    /// The rotational inertia has a negative eigenvalue.
    InertiaNotPositiveSemidefinite,
    /// The principal moments break the triangle inequality `I1 + I2 ≥ I3`.
    InertiaTriangleInequality,
    /// Zero rotational inertia with a non-zero mass.
    ZeroInertiaWithMass,
}

/// One warning, naming the link it concerns.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostic {
    /// What is doubtful.
    pub kind: DiagnosticKind,
    /// The link (or body) concerned.
    pub link: String,
    /// A readable sentence.
    pub message: String,
}
