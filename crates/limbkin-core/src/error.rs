//! The one error type of limbkin-core.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;

/// `Result` with [`Error`].
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can go wrong, typed so that callers (and the Python layer's
/// exception hierarchy) can tell bad input from a bad model from a numerical failure.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An input vector has the wrong length.
    DimensionMismatch {
        /// Argument name (`"q"`, `"qd"`, …).
        argument: &'static str,
        /// Expected length.
        expected: usize,
        /// Received length.
        got: usize,
    },
    /// An input holds NaN or ±inf.
    NonFinite {
        /// Argument name.
        argument: &'static str,
        /// First offending index.
        index: usize,
    },
    /// No frame of that name; `close` lists similar names.
    UnknownFrame {
        /// The name asked for.
        name: String,
        /// Names that are close to it.
        close: Vec<String>,
    },
    /// No joint of that name; `close` lists similar names.
    UnknownJoint {
        /// The name asked for.
        name: String,
        /// Names that are close to it.
        close: Vec<String>,
    },
    /// A frame id out of range.
    InvalidFrameId(usize),
    /// The model makes results meaningless (non-finite numbers, zero axis,
    /// lower > upper, negative mass, duplicate names, doubtful data in strict mode…).
    InvalidModel(String),
    /// The URDF could not be read or does not describe a usable chain.
    Urdf {
        /// What is wrong.
        message: String,
        /// The element concerned (`link "x"`, `joint "y"`), when known.
        element: Option<String>,
    },
    /// A representation is singular here (for example roll-pitch-yaw at pitch = ±π/2).
    Singular(&'static str),
    /// An iterative algorithm did not converge.
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Final residual norm.
        residual: f64,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::DimensionMismatch {
                argument,
                expected,
                got,
            } => {
                write!(f, "{argument}: expected length {expected}, got {got}")
            }
            Error::NonFinite { argument, index } => {
                write!(f, "{argument}: entry {index} is not finite (NaN or inf)")
            }
            Error::UnknownFrame { name, close } => {
                write!(f, "no frame named {name:?}")?;
                if !close.is_empty() {
                    write!(f, "; did you mean {}?", close.join(", "))?;
                }
                Ok(())
            }
            Error::UnknownJoint { name, close } => {
                write!(f, "no joint named {name:?}")?;
                if !close.is_empty() {
                    write!(f, "; did you mean {}?", close.join(", "))?;
                }
                Ok(())
            }
            Error::InvalidFrameId(id) => write!(f, "frame id {id} is out of range"),
            Error::InvalidModel(msg) => write!(f, "invalid model: {msg}"),
            Error::Urdf {
                message,
                element: Some(e),
            } => write!(f, "URDF error at {e}: {message}"),
            Error::Urdf {
                message,
                element: None,
            } => write!(f, "URDF error: {message}"),
            Error::Singular(what) => write!(f, "singular: {what}"),
            Error::NotConverged {
                iterations,
                residual,
            } => {
                write!(
                    f,
                    "did not converge in {iterations} iterations (residual {residual:e})"
                )
            }
        }
    }
}

impl core::error::Error for Error {}

/// Checks length and finiteness of an input vector.
#[inline]
pub(crate) fn check_vector<T: crate::Real>(
    argument: &'static str,
    x: &[T],
    expected: usize,
) -> Result<()> {
    if x.len() != expected {
        return Err(Error::DimensionMismatch {
            argument,
            expected,
            got: x.len(),
        });
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite { argument, index }),
        None => Ok(()),
    }
}

/// Checks that `ws` was made for `model` and that `q` has the model's length and is finite.
#[inline]
pub(crate) fn check_state<T: crate::Real>(
    model: &crate::Model<T>,
    ws: &crate::Workspace<T>,
    q: &[T],
) -> Result<()> {
    check_workspace(model, ws)?;
    check_vector("q", q, model.dof())
}

/// A workspace made for another model would index out of bounds: refuse it.
#[inline]
pub(crate) fn check_workspace<T: crate::Real>(
    model: &crate::Model<T>,
    ws: &crate::Workspace<T>,
) -> Result<()> {
    if ws.dof() != model.dof() || ws.o_m_f.len() != model.frames().len() {
        return Err(Error::DimensionMismatch {
            argument: "workspace (made for another model)",
            expected: model.dof(),
            got: ws.dof(),
        });
    }
    Ok(())
}
