//! [`ChainBuilder`]: the one place where a [`Model`] is assembled and validated.
//!
//! The DH and URDF parsers both go through it, so every model obeys the same rules, the
//! ones of [`validate`]. It builds into any [`Storage`]: the heap, or
//! fixed capacity without an allocator.

use crate::error::{invalid, push, Error, Problem, Result, Subject};
use crate::model::diagnostics::Diagnostic;
use crate::model::frame::{Frame, FrameId, FrameKind};
use crate::model::joint::{Joint, JointKind};
use crate::model::limits::JointLimits;
use crate::model::name::Name;
use crate::model::{validate, Model};
use crate::spatial::{inertia::Inertia, se3::SE3};
use crate::storage::{DefaultStorage, List, Storage};
use crate::Real;
use nalgebra::Vector3;

/// Builds a serial chain joint by joint, base → tip.
///
/// # Example
/// ```
/// use limbkin_core::{ChainBuilder, JointKind, JointLimits, SE3, Inertia};
/// use nalgebra::{Vector3, Matrix3};
/// // the lecture's RP polar arm: a revolute joint about z, then a prismatic joint along x
/// let model = ChainBuilder::<f64>::new()
///     .joint("q1", JointKind::Revolute, SE3::identity(), Vector3::z())
///     .joint("q2", JointKind::Prismatic, SE3::identity(), Vector3::x())
///     .limits(JointLimits::position(0.0, 1.0))
///     .body("slider", Inertia::point_mass(1.0, Vector3::zeros()))
///     .frame("hand", SE3::identity())
///     .build()
///     .unwrap();
/// assert_eq!(model.dof(), 2);
/// assert_eq!(model.diagnostics().len(), 1); // a point mass has zero rotational inertia
/// ```
#[derive(Clone, Debug)]
pub struct ChainBuilder<T: Real, S: Storage = DefaultStorage> {
    name: Name,
    base_name: Name,
    joints: S::Joints<Joint<T>>,
    frames: S::Frames<Frame<T>>,
    bodies: S::Frames<(usize, Name, Inertia<T>)>,
    tip: Option<Name>,
    tool: SE3<T>,
    gravity: Vector3<T>,
    strict: bool,
    diagnostics: S::Frames<Diagnostic>,
    /// The first misuse or capacity overflow, reported by [`build`](Self::build).
    first_error: Option<Error>,
}

impl<T: Real> ChainBuilder<T> {
    /// An empty chain in the default storage, with base frame `"base"` and gravity
    /// `(0, 0, -9.81)`. For another storage: `ChainBuilder::<f32, Fixed<6, 10>>::default()`.
    pub fn new() -> Self {
        Self::default()
    }
}

impl<T: Real, S: Storage> Default for ChainBuilder<T, S> {
    /// An empty chain in storage `S`, with base frame `"base"` and gravity `(0, 0, -9.81)`.
    fn default() -> Self {
        Self {
            name: Name::from_static("chain"),
            base_name: Name::from_static("base"),
            joints: List::empty(),
            frames: List::empty(),
            bodies: List::empty(),
            tip: None,
            tool: SE3::identity(),
            gravity: Vector3::new(T::zero(), T::zero(), nalgebra::convert(-9.81)),
            strict: false,
            diagnostics: List::empty(),
            first_error: None,
        }
    }
}

impl<T: Real, S: Storage> ChainBuilder<T, S> {
    /// Keeps the first error for [`build`](Self::build).
    fn fail(&mut self, e: Error) {
        if self.first_error.is_none() {
            self.first_error = Some(e);
        }
    }

    /// A name, or the error recorded (without `alloc`, a name longer than the inline capacity).
    fn name_of(&mut self, s: &str) -> Name {
        Name::new(s).unwrap_or_else(|e| {
            self.fail(e);
            Name::default()
        })
    }

    /// Names the model.
    pub fn name(mut self, name: &str) -> Self {
        self.name = self.name_of(name);
        self
    }

    /// Names the base frame (a frame of that name is added at the identity).
    pub fn base_name(mut self, name: &str) -> Self {
        self.base_name = self.name_of(name);
        self
    }

    /// Appends a movable joint whose frame sits at `placement` in the previous joint's
    /// frame (the base frame for the first joint), moving about/along `axis` (normalized here).
    pub fn joint(
        mut self,
        name: &str,
        kind: JointKind,
        placement: SE3<T>,
        axis: Vector3<T>,
    ) -> Self {
        let name = self.name_of(name);
        if axis.iter().all(|a| a.is_finite()) && axis.norm() == T::zero() {
            self.fail(Error::InvalidModel(crate::error::ModelError::new(
                Subject::Joint(name),
                Problem::ZeroAxis,
            )));
            return self;
        }
        let limits = JointLimits::unbounded();
        let joint = Joint::new(name, kind, axis, placement, limits);
        if let Err(e) = push(&mut self.joints, joint, "joints") {
            self.fail(e);
        }
        self
    }

    /// Records that `method` was called before any joint.
    fn before_any_joint(&mut self, method: &'static str) {
        self.fail(Error::InvalidModel(crate::error::ModelError::new(
            Subject::Chain,
            Problem::CalledBeforeAnyJoint(method),
        )));
    }

    /// Sets the limits of the last joint.
    pub fn limits(mut self, limits: JointLimits<T>) -> Self {
        match self.joints.last_mut() {
            Some(j) => j.limits = limits,
            None => self.before_any_joint("limits()"),
        }
        self
    }

    /// Sets the viscous damping and Coulomb friction of the last joint.
    pub fn dynamics(mut self, damping: T, friction: T) -> Self {
        match self.joints.last_mut() {
            Some(j) => {
                j.damping = damping;
                j.friction = friction;
            }
            None => self.before_any_joint("dynamics()"),
        }
        self
    }

    /// Sets the armature (rotor inertia) of the last joint.
    pub fn armature(mut self, armature: T) -> Self {
        match self.joints.last_mut() {
            Some(j) => j.armature = armature,
            None => self.before_any_joint("armature()"),
        }
        self
    }

    /// Sets a spring on the last joint: passive torque `-stiffness (q - rest_position)`.
    pub fn spring(mut self, stiffness: T, rest_position: T) -> Self {
        match self.joints.last_mut() {
            Some(j) => {
                j.stiffness = stiffness;
                j.rest_position = rest_position;
            }
            None => self.before_any_joint("spring()"),
        }
        self
    }

    /// Adds the inertia of body `link` (expressed in the last joint's frame) to the
    /// last joint. Before any joint, the body belongs to the fixed base and is ignored.
    pub fn body(self, link: &str, inertia: Inertia<T>) -> Self {
        let parent = self.joints.len();
        self.body_on(parent, link, inertia)
    }

    /// Adds the inertia of body `link`, expressed in the frame of joint `parent`
    /// (`0` = base, ignored for dynamics).
    pub fn body_on(mut self, parent: usize, link: &str, inertia: Inertia<T>) -> Self {
        let link = self.name_of(link);
        if let Err(e) = push(&mut self.bodies, (parent, link, inertia), "bodies (frames)") {
            self.fail(e);
        }
        self
    }

    /// Adds a named link frame on the last joint (on the base before any joint).
    pub fn frame(self, name: &str, placement: SE3<T>) -> Self {
        let parent = self.joints.len();
        self.frame_on(name, parent, placement, FrameKind::Link)
    }

    /// Adds a named frame on joint `parent` (`0` = base).
    pub fn frame_on(
        mut self,
        name: &str,
        parent: usize,
        placement: SE3<T>,
        kind: FrameKind,
    ) -> Self {
        let name = self.name_of(name);
        let frame = Frame {
            name,
            parent,
            placement,
            kind,
        };
        if let Err(e) = push(&mut self.frames, frame, "frames") {
            self.fail(e);
        }
        self
    }

    /// Chooses the tip link frame (default: the last frame on the last joint; one named
    /// `"tip_link"` is added when there is none).
    pub fn tip(mut self, frame: &str) -> Self {
        self.tip = Some(self.name_of(frame));
        self
    }

    /// The tool transform, tip link → tool frame (default identity).
    pub fn tool(mut self, tool: SE3<T>) -> Self {
        self.tool = tool;
        self
    }

    /// Gravity in the base frame.
    pub fn gravity(mut self, gravity: Vector3<T>) -> Self {
        self.gravity = gravity;
        self
    }

    /// Turns warnings about doubtful inertias into errors.
    pub fn strict(mut self, strict: bool) -> Self {
        self.strict = strict;
        self
    }

    /// Records a diagnostic raised by a parser (kept in the model).
    pub fn diagnostic(mut self, d: Diagnostic) -> Self {
        // without room, extra diagnostics are dropped (fixed capacity; the first ones stay)
        let _ = self.diagnostics.try_push(d);
        self
    }

    /// Validates and assembles the model.
    pub fn build(mut self) -> Result<Model<T, S>> {
        if let Some(e) = self.first_error.take() {
            return Err(e);
        }
        if self.joints.is_empty() {
            return invalid(Subject::Chain, Problem::NoMovableJoint);
        }
        let dof = self.joints.len();
        validate::unique_joint_names(&self.joints)?;
        for j in self.joints.iter() {
            validate::joint(j, false)?;
        }
        // the base frame, then the user's frames, a tip link if none is on the last
        // joint, and the tool frame
        let mut frames = S::Frames::<Frame<T>>::empty();
        push(
            &mut frames,
            Frame {
                name: self.base_name.clone(),
                parent: 0,
                placement: SE3::identity(),
                kind: FrameKind::Link,
            },
            "frames",
        )?;
        for f in self.frames.iter() {
            push(&mut frames, f.clone(), "frames")?;
        }
        if self.tip.is_none() && !frames.iter().any(|f| f.parent == dof) {
            let tip = Frame {
                name: Name::from_static("tip_link"),
                parent: dof,
                placement: SE3::identity(),
                kind: FrameKind::Link,
            };
            push(&mut frames, tip, "frames")?;
        }
        validate::frames(&frames, dof)?;
        let tip_link = match &self.tip {
            Some(name) => match frames.iter().position(|f| &f.name == name) {
                Some(i) => FrameId(i),
                None => return invalid(Subject::TipFrame(name.clone()), Problem::Missing),
            },
            None => FrameId(frames.iter().rposition(|f| f.parent == dof).unwrap_or(0)),
        };
        validate::rigid(|| Subject::Tool, &self.tool)?;
        let tool_name = ["tool", "tool_frame", "limbkin_tool"]
            .into_iter()
            .find(|n| !frames.iter().any(|f| f.name == *n))
            .unwrap_or("limbkin_tool_frame");
        let tip = &frames[tip_link.0];
        let tool_frame = Frame {
            name: Name::from_static(tool_name),
            parent: tip.parent,
            placement: tip.placement.compose(&self.tool),
            kind: FrameKind::Tool,
        };
        // each rigid, their product may still overflow (found by fuzzing)
        validate::rigid(|| Subject::Tool, &tool_frame.placement)?;
        push(&mut frames, tool_frame, "frames")?;
        let tool_frame = FrameId(frames.len() - 1);

        // bodies: validate, warn, sum into the joint that carries them; a body on the base
        // (parent 0) moves with nothing, so its doubtful inertia is not worth a warning
        let mut diagnostics = core::mem::replace(&mut self.diagnostics, List::empty());
        for (parent, link, inertia) in self.bodies.iter() {
            validate::inertia(link, inertia, |d| {
                if *parent > 0 {
                    let _ = diagnostics.try_push(d);
                }
            })?;
            if *parent > dof {
                return invalid(Subject::Body(link.clone()), Problem::JointMissing(*parent));
            }
            if *parent > 0 {
                let sym = (inertia.rotational + inertia.rotational.transpose())
                    * nalgebra::convert::<f64, T>(0.5);
                let j = &mut self.joints[*parent - 1];
                j.inertia += Inertia::new(inertia.mass, inertia.com, sym);
            }
        }
        // each body valid, their sum (or its symmetrization) may still overflow (fuzzing)
        for j in self.joints.iter() {
            validate::stored_inertia(&j.name, &j.inertia)?;
        }
        if self.strict {
            validate::strict(&diagnostics)?;
        }
        validate::gravity(&self.gravity)?;
        let mut model = Model {
            name: self.name,
            base_name: self.base_name,
            joints: self.joints,
            frames,
            tip_link,
            tool_frame,
            tool: self.tool,
            gravity: self.gravity,
            diagnostics,
            frames_in_dh: Default::default(),
        };
        model.assign_dh_frames();
        Ok(model)
    }
}
