//! The immutable description of a serial chain.

pub mod builder;
pub mod diagnostics;
pub mod frame;
pub mod joint;
pub mod limits;
mod names;

use crate::error::{Error, Result};
use crate::Real;
use alloc::string::String;
use alloc::vec::Vec;
use diagnostics::Diagnostic;
use frame::{Frame, FrameId};
use joint::Joint;
use nalgebra::Vector3;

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
#[derive(Clone, Copy, Debug, PartialEq)]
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
/// transform and gravity, which do not change any buffer size.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Model<T: Real> {
    pub(crate) name: String,
    pub(crate) base_name: String,
    pub(crate) joints: Vec<Joint<T>>,
    pub(crate) frames: Vec<Frame<T>>,
    pub(crate) tip_link: FrameId,
    pub(crate) tool_frame: FrameId,
    pub(crate) tool: SE3<T>,
    pub(crate) gravity: Vector3<T>,
    pub(crate) diagnostics: Vec<Diagnostic>,
}

impl<T: Real> Model<T> {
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
                name: name.into(),
                close: names::close_matches(name, self.frames.iter().map(|f| f.name.as_str())),
            }),
        }
    }

    /// Index (0-based in `q`) of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownJoint {
                name: name.into(),
                close: names::close_matches(name, self.joints.iter().map(|j| j.name.as_str())),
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
        builder::check_rigid("tool", &tool)?;
        let tip = &self.frames[self.tip_link.0];
        let placement = tip.placement.compose(&tool);
        self.frames[self.tool_frame.0].placement = placement;
        self.tool = tool;
        Ok(())
    }

    /// Gravity in the base frame (default `(0, 0, -9.81)` m/s²).
    pub fn gravity(&self) -> &Vector3<T> {
        &self.gravity
    }

    /// Sets gravity (base frame, m/s²).
    pub fn set_gravity(&mut self, gravity: Vector3<T>) -> Result<()> {
        if let Some(index) = gravity.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                argument: "gravity",
                index,
            });
        }
        self.gravity = gravity;
        Ok(())
    }

    /// Warnings raised while building the model (doubtful inertias, …).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }

    /// The passive properties of joint `k` (0-based).
    pub fn joint_dynamics(&self, k: usize) -> JointDynamics<T> {
        let j = &self.joints[k];
        JointDynamics {
            damping: j.damping,
            friction: j.friction,
            armature: j.armature,
            stiffness: j.stiffness,
            rest_position: j.rest_position,
        }
    }

    /// Sets the passive properties of joint `k` (0-based); each must be finite and
    /// (except the rest position) non-negative. Buffer sizes do not change.
    pub fn set_joint_dynamics(&mut self, k: usize, d: JointDynamics<T>) -> Result<()> {
        let name = match self.joints.get(k) {
            Some(j) => j.name.clone(),
            None => {
                return Err(Error::DimensionMismatch {
                    argument: "joint index",
                    expected: self.dof(),
                    got: k,
                })
            }
        };
        for (what, v) in [
            ("damping", d.damping),
            ("friction", d.friction),
            ("armature", d.armature),
            ("stiffness", d.stiffness),
        ] {
            if !v.is_finite() || v < T::zero() {
                return Err(Error::InvalidModel(alloc::format!(
                    "joint {name:?}: {what} must be finite and >= 0"
                )));
            }
        }
        if !d.rest_position.is_finite() {
            return Err(Error::InvalidModel(alloc::format!(
                "joint {name:?}: rest position must be finite"
            )));
        }
        let j = &mut self.joints[k];
        j.damping = d.damping;
        j.friction = d.friction;
        j.armature = d.armature;
        j.stiffness = d.stiffness;
        j.rest_position = d.rest_position;
        Ok(())
    }

    /// Re-checks a model that did not come from the builder (for example deserialized
    /// bytes): indices in range, rigid placements, unit axes, valid limits and passive
    /// properties. Re-derives the cached axis classification.
    pub fn check_consistency(&mut self) -> Result<()> {
        let bad = |m: alloc::string::String| Err(Error::InvalidModel(m));
        let (dof, nf) = (self.dof(), self.frames.len());
        if dof == 0 {
            return bad("the chain has no movable joint".into());
        }
        if self.tip_link.0 >= nf || self.tool_frame.0 >= nf {
            return bad("the tip or tool frame index is out of range".into());
        }
        if self.frames[self.tool_frame.0].parent != self.frames[self.tip_link.0].parent {
            return bad("the tool frame is not on the tip link's joint".into());
        }
        for f in &self.frames {
            if f.parent > dof {
                return bad(alloc::format!(
                    "frame {:?}: parent joint {} does not exist",
                    f.name,
                    f.parent
                ));
            }
            builder::check_rigid(&alloc::format!("frame {:?}", f.name), &f.placement)?;
        }
        builder::check_rigid("tool", &self.tool)?;
        for k in 0..dof {
            let j = &self.joints[k];
            builder::check_rigid(
                &alloc::format!("joint {:?} placement", j.name),
                &j.placement,
            )?;
            let norm = j.axis.norm();
            let tol: T = nalgebra::convert(1e-9);
            if !norm.is_finite() || (norm - T::one()).abs() > tol {
                return bad(alloc::format!(
                    "joint {:?}: the axis is not a unit vector",
                    j.name
                ));
            }
            let i = &j.inertia;
            let finite = i
                .com
                .iter()
                .chain(i.rotational.iter())
                .all(|x| x.is_finite());
            if !finite || !i.mass.is_finite() || i.mass < T::zero() {
                return bad(alloc::format!("joint {:?}: invalid inertia", j.name));
            }
            builder::check_limits(&j.name, &j.limits)?;
            let fresh = Joint::new(j.name.clone(), j.kind, j.axis, j.placement, j.limits);
            let d = self.joint_dynamics(k);
            self.set_joint_dynamics(k, d)?;
            self.joints[k].axis_kind = fresh.axis_kind;
            self.joints[k].axis_sign = fresh.axis_sign;
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return bad("gravity is not finite".into());
        }
        Ok(())
    }

    /// Total mass carried by the movable joints.
    pub fn total_mass(&self) -> T {
        self.joints
            .iter()
            .fold(T::zero(), |m, j| m + j.inertia.mass)
    }

    /// The same model in another scalar type (for example `f32` for a microcontroller).
    pub fn cast<U: Real>(&self) -> Model<U> {
        use crate::cast_scalar as c;
        let cast_limits = |l: &limits::JointLimits<T>| limits::JointLimits {
            lower: c(l.lower),
            upper: c(l.upper),
            velocity: c(l.velocity),
            effort: c(l.effort),
        };
        Model {
            name: self.name.clone(),
            base_name: self.base_name.clone(),
            joints: self
                .joints
                .iter()
                .map(|j| {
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
                    out
                })
                .collect(),
            frames: self
                .frames
                .iter()
                .map(|f| Frame {
                    name: f.name.clone(),
                    parent: f.parent,
                    placement: f.placement.cast(),
                    kind: f.kind,
                })
                .collect(),
            tip_link: self.tip_link,
            tool_frame: self.tool_frame,
            tool: self.tool.cast(),
            gravity: self.gravity.map(c),
            diagnostics: self.diagnostics.clone(),
        }
    }
}
