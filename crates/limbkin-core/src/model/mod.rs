//! The immutable description of a serial chain.

pub mod builder;
pub(crate) mod dh_frames;
pub mod diagnostics;
pub mod frame;
pub mod joint;
pub mod limits;
pub mod name;
mod names;
pub mod validate;

use crate::error::{Error, Problem, Result, Subject};
use crate::storage::{DefaultStorage, List, Storage};
use crate::Real;
use diagnostics::Diagnostic;
use frame::{Frame, FrameId};
use joint::Joint;
use nalgebra::Vector3;
use name::Name;

use crate::spatial::se3::SE3;

/// The frame a Jacobian (or a twist) is expressed in, as in Pinocchio's `ReferenceFrame`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reference {
    /// `LOCAL`: the velocity of the frame's origin and its angular velocity, in the frame's own axes.
    Local,
    /// `WORLD`: the spatial twist of the body at the base origin, in base axes
    /// (linear part: velocity of the body point currently at the base origin).
    World,
    /// `LOCAL_WORLD_ALIGNED`: the velocity of the frame's origin and its angular velocity,
    /// in base axes — the lecture's `J`.
    LocalWorldAligned,
}

/// Passive properties of one joint (see [`Joint`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointDynamics<T: Real> {
    /// Viscous damping.
    pub damping: T,
    /// Coulomb friction.
    pub friction: T,
    /// Armature (rotor inertia).
    pub armature: T,
    /// Spring stiffness.
    pub stiffness: T,
    /// Spring rest position.
    pub rest_position: T,
}

/// A serial chain base → tip: movable joints `1..=dof`, the inertia each carries, named
/// frames, the tool, gravity, and the diagnostics raised while building it.
///
/// Built by [`ChainBuilder`](crate::ChainBuilder), [`Model::from_dh`] or
/// `Model::from_urdf_str` (feature `urdf`); immutable afterwards except for the tool
/// transform, gravity and the passive joint properties, which do not change any buffer size.
///
/// `S` is where the lists live: [`Heap`](crate::storage::Heap) (default with `alloc`) or
/// [`Fixed<N, F>`](crate::Fixed) (no allocator); see [`storage`](crate::storage).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "T: serde::Serialize, S::Joints<Joint<T>>: serde::Serialize, \
                     S::Frames<Frame<T>>: serde::Serialize, S::Frames<Diagnostic>: serde::Serialize",
        deserialize = "T: serde::Deserialize<'de>, S::Joints<Joint<T>>: serde::Deserialize<'de>, \
                       S::Frames<Frame<T>>: serde::Deserialize<'de>, \
                       S::Frames<Diagnostic>: serde::Deserialize<'de>"
    ))
)]
pub struct Model<T: Real, S: Storage = DefaultStorage> {
    pub(crate) name: Name,
    pub(crate) base_name: Name,
    pub(crate) joints: S::Joints<Joint<T>>,
    pub(crate) frames: S::Frames<Frame<T>>,
    pub(crate) tip_link: FrameId,
    pub(crate) tool_frame: FrameId,
    pub(crate) tool: SE3<T>,
    pub(crate) gravity: Vector3<T>,
    pub(crate) diagnostics: S::Frames<Diagnostic>,
    /// Each frame's placement in its parent's DH frame (derived; see `dh_frames`).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(crate) frames_in_dh: dh_frames::FramesInDh<T, S>,
}

impl<T: Real, S: Storage> Model<T, S> {
    /// Number of movable joints (= length of `q`).
    #[inline]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Model name (URDF robot name, or given by the builder).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Name of the base link (the frame everything is expressed in).
    pub fn base_name(&self) -> &str {
        &self.base_name
    }

    /// The movable joints, base → tip.
    pub fn joints(&self) -> &[Joint<T>] {
        &self.joints
    }

    /// All named frames.
    pub fn frames(&self) -> &[Frame<T>] {
        &self.frames
    }

    /// One frame.
    pub fn frame(&self, id: FrameId) -> Result<&Frame<T>> {
        self.frames.get(id.0).ok_or(Error::InvalidFrameId(id.0))
    }

    /// The frame named `name`; the error lists close matches.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::{DhConvention, DhJoint, Model, Error};
    /// let m: Model<f64> = Model::from_dh(&[DhJoint::revolute(1.0, 0.0, 0.0, 0.0)],
    ///     DhConvention::Standard, None, None).unwrap();
    /// assert!(m.frame_id("link1").is_ok());
    /// match m.frame_id("lnk1") {
    ///     Err(Error::UnknownFrame { close, .. }) => assert_eq!(close[0], "link1"),
    ///     _ => unreachable!(),
    /// }
    /// ```
    pub fn frame_id(&self, name: &str) -> Result<FrameId> {
        match self.frames.iter().position(|f| f.name == name) {
            Some(i) => Ok(FrameId(i)),
            None => Err(Error::UnknownFrame {
                name: Name::lossy(name),
                close: names::close_matches(name, self.frames.iter().map(|f| &f.name)),
            }),
        }
    }

    /// Index (0-based in `q`) of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownJoint {
                name: Name::lossy(name),
                close: names::close_matches(name, self.joints.iter().map(|j| &j.name)),
            })
    }

    /// The end-effector frame: the tip link composed with the tool transform.
    #[inline]
    pub fn tip(&self) -> FrameId {
        self.tool_frame
    }

    /// The tip link's own frame (without the tool transform).
    pub fn tip_link(&self) -> FrameId {
        self.tip_link
    }

    /// The tool transform (tip link → tool frame).
    pub fn tool(&self) -> &SE3<T> {
        &self.tool
    }

    /// Sets the tool transform; the tool frame becomes `tip link · tool`.
    pub fn set_tool(&mut self, tool: SE3<T>) -> Result<()> {
        validate::rigid(|| Subject::Tool, &tool)?;
        let tip = &self.frames[self.tip_link.0];
        let placement = tip.placement.compose(&tool);
        self.frames[self.tool_frame.0].placement = placement;
        self.tool = tool;
        self.frames_in_dh = dh_frames::FramesInDh::of(&self.joints, &self.frames);
        Ok(())
    }

    /// Finds the links' DH frames (`dh_frames::assign`) and the frames' placements in them.
    pub(crate) fn assign_dh_frames(&mut self) {
        dh_frames::assign(&mut self.joints);
        self.frames_in_dh = dh_frames::FramesInDh::of(&self.joints, &self.frames);
    }

    /// Frame `frame`'s placement in its parent joint's DH frame, `(J_i in F_i) · iMf`
    /// (valid when the model has DH frames).
    #[inline]
    pub(crate) fn frame_in_dh(&self, frame: FrameId) -> &SE3<T> {
        &self.frames_in_dh.0[frame.0]
    }

    /// Whether the links have modified-DH frames (`dh_frames`): the recursions in DH frames
    /// (CRBA, RNEA, FK, the Jacobian) serve the model. The frames are set on every joint or
    /// on none, so the first joint tells.
    #[inline]
    pub(crate) fn has_dh_frames(&self) -> bool {
        let valid = self.joints.first().is_some_and(|j| j.dh.valid);
        debug_assert!(self.joints.iter().all(|j| j.dh.valid == valid));
        valid
    }

    /// Gravity in the base frame (default `(0, 0, -9.81)` m/s²).
    pub fn gravity(&self) -> &Vector3<T> {
        &self.gravity
    }

    /// Sets gravity (base frame, m/s²).
    pub fn set_gravity(&mut self, gravity: Vector3<T>) -> Result<()> {
        validate::gravity(&gravity)?;
        self.gravity = gravity;
        Ok(())
    }

    /// Warnings raised while building the model (doubtful inertias, …).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }

    /// The passive properties of joint `k` (0-based).
    pub fn joint_dynamics(&self, k: usize) -> JointDynamics<T> {
        self.joints[k].passive()
    }

    /// Sets the passive properties of joint `k` (0-based); each must be finite and
    /// (except the rest position) non-negative. Buffer sizes do not change.
    pub fn set_joint_dynamics(&mut self, k: usize, d: JointDynamics<T>) -> Result<()> {
        let dof = self.dof();
        let j = self.joints.get_mut(k).ok_or(Error::DimensionMismatch {
            argument: "joint index",
            expected: dof,
            got: k,
        })?;
        validate::passive(&j.name, &d)?;
        j.damping = d.damping;
        j.friction = d.friction;
        j.armature = d.armature;
        j.stiffness = d.stiffness;
        j.rest_position = d.rest_position;
        Ok(())
    }

    /// Re-checks a model that did not come from the builder (for example deserialized
    /// bytes) with the builder's own rules ([`validate`]): indices in range, rigid
    /// placements, unit axes, valid limits, inertias and passive properties. Re-derives the
    /// cached axis classification.
    pub fn check_consistency(&mut self) -> Result<()> {
        let (dof, nf) = (self.dof(), self.frames.len());
        if dof == 0 {
            return crate::error::invalid(Subject::Chain, Problem::NoMovableJoint);
        }
        if self.tip_link.0 >= nf || self.tool_frame.0 >= nf {
            return crate::error::invalid(Subject::Chain, Problem::TipOutOfRange);
        }
        if self.frames[self.tool_frame.0].parent != self.frames[self.tip_link.0].parent {
            return crate::error::invalid(Subject::Chain, Problem::ToolNotOnTip);
        }
        validate::frames(&self.frames, dof)?;
        validate::rigid(|| Subject::Tool, &self.tool)?;
        validate::unique_joint_names(&self.joints)?;
        for j in self.joints.iter_mut() {
            validate::joint(j, true)?;
            validate::stored_inertia(&j.name, &j.inertia)?;
            j.classify_axis();
        }
        self.assign_dh_frames();
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return crate::error::invalid(Subject::Chain, Problem::NonFiniteGravity);
        }
        Ok(())
    }

    /// Total mass carried by the movable joints.
    pub fn total_mass(&self) -> T {
        self.joints
            .iter()
            .fold(T::zero(), |m, j| m + j.inertia.mass)
    }

    /// The same model in another storage, for example a URDF model loaded on the heap moved
    /// into fixed capacity for a control loop; [`Error::Capacity`] when it does not fit.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::{DhConvention, DhJoint, Fixed, Model};
    /// let rows = [DhJoint::revolute(1.0, 0.0, 0.0, 0.0), DhJoint::revolute(1.0, 0.0, 0.0, 0.0)];
    /// let heap: Model<f64> = Model::from_dh(&rows, DhConvention::Standard, None, None).unwrap();
    /// let fixed = heap.to_storage::<Fixed<6, 8>>().unwrap();
    /// assert_eq!(fixed.frames().len(), heap.frames().len());
    /// assert!(heap.to_storage::<Fixed<1, 8>>().is_err()); // two joints do not fit in one
    /// ```
    pub fn to_storage<S2: Storage>(&self) -> Result<Model<T, S2>> {
        use crate::error::push;
        let mut joints = S2::Joints::<Joint<T>>::empty();
        for j in self.joints.iter() {
            push(&mut joints, j.clone(), "joints")?;
        }
        let mut frames = S2::Frames::<Frame<T>>::empty();
        for f in self.frames.iter() {
            push(&mut frames, f.clone(), "frames")?;
        }
        let mut diagnostics = S2::Frames::<Diagnostic>::empty();
        for d in self.diagnostics.iter() {
            let _ = diagnostics.try_push(d.clone()); // the first ones that fit
        }
        // the joints keep their DH data; the frames' placements in it, made again
        let frames_in_dh = dh_frames::FramesInDh::of(&joints, &frames);
        Ok(Model {
            name: self.name.clone(),
            base_name: self.base_name.clone(),
            joints,
            frames,
            tip_link: self.tip_link,
            tool_frame: self.tool_frame,
            tool: self.tool,
            gravity: self.gravity,
            diagnostics,
            frames_in_dh,
        })
    }

    /// The same model in another scalar type (for example `f32` for a microcontroller).
    pub fn cast<U: Real>(&self) -> Model<U, S> {
        use crate::cast_scalar as c;
        let cast_limits = |l: &limits::JointLimits<T>| limits::JointLimits {
            lower: c(l.lower),
            upper: c(l.upper),
            velocity: c(l.velocity),
            effort: c(l.effort),
        };
        // same lengths and capacities as `self`: the pushes cannot overflow
        let mut joints = S::Joints::<Joint<U>>::empty();
        for j in self.joints.iter() {
            let mut out = Joint::new(
                j.name.clone(),
                j.kind,
                j.axis.map(c),
                j.placement.cast(),
                cast_limits(&j.limits),
            );
            out.inertia = crate::Inertia {
                mass: c(j.inertia.mass),
                com: j.inertia.com.map(c),
                rotational: j.inertia.rotational.map(c),
            };
            out.damping = c(j.damping);
            out.friction = c(j.friction);
            out.armature = c(j.armature);
            out.stiffness = c(j.stiffness);
            out.rest_position = c(j.rest_position);
            let _ = joints.try_push(out);
        }
        let mut frames = S::Frames::<Frame<U>>::empty();
        for f in self.frames.iter() {
            let _ = frames.try_push(Frame {
                name: f.name.clone(),
                parent: f.parent,
                placement: f.placement.cast(),
                kind: f.kind,
            });
        }
        let mut model = Model {
            name: self.name.clone(),
            base_name: self.base_name.clone(),
            joints,
            frames,
            tip_link: self.tip_link,
            tool_frame: self.tool_frame,
            tool: self.tool.cast(),
            gravity: self.gravity.map(c),
            diagnostics: self.diagnostics.clone(),
            frames_in_dh: Default::default(),
        };
        model.assign_dh_frames();
        model
    }
}
