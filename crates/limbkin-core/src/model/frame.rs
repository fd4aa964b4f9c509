//! Named frames rigidly attached to a joint (or to the base).

use crate::model::name::Name;
use crate::spatial::se3::SE3;
use crate::Real;

/// Index of a frame in [`Model::frames`](crate::Model::frames).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FrameId(pub usize);

/// What a frame stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FrameKind {
    /// A link of the URDF or a DH link frame.
    #[default]
    Link,
    /// The tool (end-effector) frame: the tip link composed with the tool transform.
    Tool,
    /// A frame the user added.
    User,
}

/// A frame `f` rigidly attached to joint `parent`: `o_m_f = o_m_i[parent] · placement`.
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Frame<T: Real> {
    /// Unique name.
    pub name: Name,
    /// The joint (`1..=dof`) carrying the frame, or `0` for the base.
    pub parent: usize,
    /// Pose of the frame in the parent joint's frame (`iMf`).
    #[doc(alias = "iMf")]
    pub placement: SE3<T>,
    /// What the frame stands for.
    pub kind: FrameKind,
}
