//! [`ChainBuilder`]: the one place where a [`Model`] is assembled and validated.
//!
//! The DH and URDF parsers both go through it, so every model obeys the same rules:
//! - errors (results would be meaningless): non-finite numbers, a zero axis,
//!   `lower > upper`, negative limits or mass, duplicate names, a non-rigid transform,
//!   no movable joint;
//! - warnings (common in real vendor URDFs): an inertia that is not positive
//!   semi-definite, breaks the triangle inequality, or is zero with a non-zero mass.
//!   With [`strict`](ChainBuilder::strict) they become errors.

use crate::error::{Error, Result};
use crate::model::diagnostics::{Diagnostic, DiagnosticKind};
use crate::model::frame::{Frame, FrameId, FrameKind};
use crate::model::joint::{Joint, JointKind};
use crate::model::limits::JointLimits;
use crate::model::Model;
use crate::spatial::{inertia::Inertia, se3::SE3};
use crate::Real;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use nalgebra::{Matrix3, Vector3};

/// Largest deviation of `RᵀR` from the identity accepted for a rigid transform; allows
/// rotations that went through `f32` or were printed with ~7 digits.
const RIGID_TOLERANCE: f64 = 1e-6;
/// Relative tolerance of the inertia checks (eigenvalues are computed, not exact).
const INERTIA_TOLERANCE: f64 = 1e-9;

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
pub struct ChainBuilder<T: Real> {
    name: String,
    base_name: String,
    joints: Vec<Joint<T>>,
    frames: Vec<Frame<T>>,
    bodies: Vec<(usize, String, Inertia<T>)>,
    tip: Option<String>,
    tool: SE3<T>,
    gravity: Vector3<T>,
    strict: bool,
    diagnostics: Vec<Diagnostic>,
    misuse: Vec<String>,
}

impl<T: Real> Default for ChainBuilder<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> ChainBuilder<T> {
    /// An empty chain with base frame `"base"` and gravity `(0, 0, -9.81)`.
    pub fn new() -> Self {
        Self {
            name: "chain".into(),
            base_name: "base".into(),
            joints: Vec::new(),
            frames: Vec::new(),
            bodies: Vec::new(),
            tip: None,
            tool: SE3::identity(),
            gravity: Vector3::new(T::zero(), T::zero(), nalgebra::convert(-9.81)),
            strict: false,
            diagnostics: Vec::new(),
            misuse: Vec::new(),
        }
    }

    /// Names the model.
    pub fn name(mut self, name: &str) -> Self {
        self.name = name.into();
        self
    }

    /// Names the base frame (a frame of that name is added at the identity).
    pub fn base_name(mut self, name: &str) -> Self {
        self.base_name = name.into();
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
        if axis.iter().all(|a| a.is_finite()) && axis.norm() == T::zero() {
            self.misuse
                .push(format!("joint {name:?}: the axis is zero"));
            return self;
        }
        let limits = JointLimits::unbounded();
        self.joints
            .push(Joint::new(name.into(), kind, axis, placement, limits));
        self
    }

    /// Sets the limits of the last joint.
    pub fn limits(mut self, limits: JointLimits<T>) -> Self {
        match self.joints.last_mut() {
            Some(j) => j.limits = limits,
            None => self.misuse.push("limits() called before any joint".into()),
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
            None => self
                .misuse
                .push("dynamics() called before any joint".into()),
        }
        self
    }

    /// Sets the armature (rotor inertia) of the last joint.
    pub fn armature(mut self, armature: T) -> Self {
        match self.joints.last_mut() {
            Some(j) => j.armature = armature,
            None => self
                .misuse
                .push("armature() called before any joint".into()),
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
            None => self.misuse.push("spring() called before any joint".into()),
        }
        self
    }

    /// Adds the inertia of body `link` (expressed in the last joint's frame) to the
    /// last joint. Before any joint, the body belongs to the fixed base and is ignored.
    pub fn body(mut self, link: &str, inertia: Inertia<T>) -> Self {
        let parent = self.joints.len();
        self.bodies.push((parent, link.into(), inertia));
        self
    }

    /// Adds the inertia of body `link`, expressed in the frame of joint `parent`
    /// (`0` = base, ignored for dynamics).
    pub fn body_on(mut self, parent: usize, link: &str, inertia: Inertia<T>) -> Self {
        self.bodies.push((parent, link.into(), inertia));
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
        self.frames.push(Frame {
            name: name.into(),
            parent,
            placement,
            kind,
        });
        self
    }

    /// Chooses the tip link frame (default: the last frame on the last joint; one named
    /// `"tip_link"` is added when there is none).
    pub fn tip(mut self, frame: &str) -> Self {
        self.tip = Some(frame.into());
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
        self.diagnostics.push(d);
        self
    }

    /// Validates and assembles the model.
    pub fn build(mut self) -> Result<Model<T>> {
        if let Some(m) = self.misuse.first() {
            return Err(Error::InvalidModel(m.clone()));
        }
        if self.joints.is_empty() {
            return Err(Error::InvalidModel("the chain has no movable joint".into()));
        }
        let dof = self.joints.len();
        for (i, j) in self.joints.iter().enumerate() {
            if self.joints[..i].iter().any(|o| o.name == j.name) {
                return Err(Error::InvalidModel(format!(
                    "duplicate joint name {:?}",
                    j.name
                )));
            }
            check_rigid(&format!("joint {:?} placement", j.name), &j.placement)?;
            if !j.axis.iter().all(|a| a.is_finite()) {
                return Err(Error::InvalidModel(format!(
                    "joint {:?}: non-finite axis",
                    j.name
                )));
            }
            check_limits(&j.name, &j.limits)?;
            if !j.rest_position.is_finite() {
                return Err(Error::InvalidModel(format!(
                    "joint {:?}: rest position must be finite",
                    j.name
                )));
            }
            for (what, v) in [
                ("damping", j.damping),
                ("friction", j.friction),
                ("armature", j.armature),
                ("stiffness", j.stiffness),
            ] {
                if !v.is_finite() || v < T::zero() {
                    return Err(Error::InvalidModel(format!(
                        "joint {:?}: {what} must be finite and >= 0",
                        j.name
                    )));
                }
            }
        }
        // the base frame, then the user's frames
        let mut frames = Vec::with_capacity(self.frames.len() + 2);
        frames.push(Frame {
            name: self.base_name.clone(),
            parent: 0,
            placement: SE3::identity(),
            kind: FrameKind::Link,
        });
        frames.append(&mut self.frames);
        if self.tip.is_none() && !frames.iter().any(|f| f.parent == dof) {
            frames.push(Frame {
                name: "tip_link".into(),
                parent: dof,
                placement: SE3::identity(),
                kind: FrameKind::Link,
            });
        }
        for (i, f) in frames.iter().enumerate() {
            if frames[..i].iter().any(|o| o.name == f.name) {
                return Err(Error::InvalidModel(format!(
                    "duplicate frame name {:?}",
                    f.name
                )));
            }
            if f.parent > dof {
                return Err(Error::InvalidModel(format!(
                    "frame {:?}: parent joint {} does not exist (dof = {dof})",
                    f.name, f.parent
                )));
            }
            check_rigid(&format!("frame {:?} placement", f.name), &f.placement)?;
        }
        let tip_link = match &self.tip {
            Some(name) => match frames.iter().position(|f| &f.name == name) {
                Some(i) => FrameId(i),
                None => {
                    return Err(Error::InvalidModel(format!(
                        "tip frame {name:?} does not exist"
                    )))
                }
            },
            None => FrameId(frames.iter().rposition(|f| f.parent == dof).unwrap_or(0)),
        };
        check_rigid("tool", &self.tool)?;
        let tool_name = ["tool", "tool_frame", "limbkin_tool"]
            .into_iter()
            .find(|n| !frames.iter().any(|f| f.name == *n))
            .unwrap_or("limbkin_tool_frame")
            .to_string();
        let tip = &frames[tip_link.0];
        let tool_frame = Frame {
            name: tool_name,
            parent: tip.parent,
            placement: tip.placement.compose(&self.tool),
            kind: FrameKind::Tool,
        };
        frames.push(tool_frame);
        let tool_frame = FrameId(frames.len() - 1);

        // bodies: validate, warn, sum into the joint that carries them
        let mut diagnostics = core::mem::take(&mut self.diagnostics);
        for (parent, link, inertia) in &self.bodies {
            check_inertia(link, inertia, &mut diagnostics)?;
            if *parent > dof {
                return Err(Error::InvalidModel(format!(
                    "body {link:?}: joint {parent} does not exist"
                )));
            }
            if *parent > 0 {
                let sym = (inertia.rotational + inertia.rotational.transpose())
                    * nalgebra::convert::<f64, T>(0.5);
                let j = &mut self.joints[*parent - 1];
                j.inertia += Inertia::new(inertia.mass, inertia.com, sym);
            }
        }
        if self.strict {
            if let Some(d) = diagnostics.first() {
                return Err(Error::InvalidModel(format!("strict mode: {}", d.message)));
            }
        }
        if let Some(index) = self.gravity.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                argument: "gravity",
                index,
            });
        }
        Ok(Model {
            name: self.name,
            base_name: self.base_name,
            joints: self.joints,
            frames,
            tip_link,
            tool_frame,
            tool: self.tool,
            gravity: self.gravity,
            diagnostics,
        })
    }
}

/// Rejects non-finite or non-rigid transforms.
pub(crate) fn check_rigid<T: Real>(what: &str, m: &SE3<T>) -> Result<()> {
    if !m.is_finite() {
        return Err(Error::InvalidModel(format!("{what}: non-finite entries")));
    }
    let tol: T = nalgebra::convert(RIGID_TOLERANCE);
    let err = (m.rotation.transpose() * m.rotation - Matrix3::identity()).amax();
    if err > tol || m.rotation.determinant() <= T::zero() {
        return Err(Error::InvalidModel(format!(
            "{what}: the rotation is not a proper rotation matrix"
        )));
    }
    Ok(())
}

pub(crate) fn check_limits<T: Real>(name: &str, l: &JointLimits<T>) -> Result<()> {
    let bad = |what: &str| Err(Error::InvalidModel(format!("joint {name:?}: {what}")));
    #[allow(clippy::eq_op)] // x != x is the generic NaN test
    let nan = |x: T| x != x;
    if nan(l.lower) || nan(l.upper) || nan(l.velocity) || nan(l.effort) {
        return bad("a limit is NaN");
    }
    if l.lower > l.upper {
        return bad("lower limit is above the upper limit");
    }
    if l.lower == l.upper && !l.lower.is_finite() {
        return bad("both position limits are the same infinity");
    }
    if l.velocity < T::zero() || l.effort < T::zero() {
        return bad("velocity and effort limits must be >= 0");
    }
    Ok(())
}

/// Errors for meaningless inertias, diagnostics for doubtful ones.
fn check_inertia<T: Real>(link: &str, i: &Inertia<T>, out: &mut Vec<Diagnostic>) -> Result<()> {
    let finite = i.mass.is_finite()
        && i.com.iter().all(|x| x.is_finite())
        && i.rotational.iter().all(|x| x.is_finite());
    if !finite {
        return Err(Error::InvalidModel(format!(
            "link {link:?}: non-finite inertial data"
        )));
    }
    if i.mass < T::zero() {
        return Err(Error::InvalidModel(format!("link {link:?}: negative mass")));
    }
    let scale = i.rotational.amax();
    let tol = nalgebra::convert::<f64, T>(INERTIA_TOLERANCE) * scale;
    if (i.rotational - i.rotational.transpose()).amax() > tol {
        return Err(Error::InvalidModel(format!(
            "link {link:?}: rotational inertia is not symmetric"
        )));
    }
    let mut warn = |kind, message: String| {
        out.push(Diagnostic {
            kind,
            link: link.into(),
            message,
        });
    };
    if scale == T::zero() {
        if i.mass > T::zero() {
            warn(
                DiagnosticKind::ZeroInertiaWithMass,
                format!("link {link:?}: zero rotational inertia with non-zero mass"),
            );
        }
        return Ok(());
    }
    let eig = i.rotational.symmetric_eigenvalues();
    let (l0, l1, l2) = sort3(eig[0], eig[1], eig[2]);
    if l0 < -tol {
        warn(
            DiagnosticKind::InertiaNotPositiveSemidefinite,
            format!("link {link:?}: rotational inertia is not positive semi-definite"),
        );
    } else if l0 + l1 < l2 - tol {
        warn(
            DiagnosticKind::InertiaTriangleInequality,
            format!("link {link:?}: principal moments break the triangle inequality"),
        );
    }
    Ok(())
}

fn sort3<T: Real>(a: T, b: T, c: T) -> (T, T, T) {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    let (b, c) = if b <= c { (b, c) } else { (c, b) };
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    (a, b, c)
}
