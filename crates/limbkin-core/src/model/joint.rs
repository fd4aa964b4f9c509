//! Joints of a serial chain: the kinds, their placement and their motion.

use crate::model::limits::JointLimits;
use crate::model::name::Name;
use crate::spatial::{
    force::Force, inertia::Inertia, mat3, motion::Motion, rotation::rodrigues, se3::SE3,
};
use crate::Real;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// What a movable joint does. Fixed joints never reach the model: their transforms
/// are folded into the next joint's placement and their links become frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JointKind {
    /// Rotation by `q` (rad) about the unit axis. A "continuous" joint is a revolute
    /// joint with infinite position limits; it takes one angle.
    Revolute,
    /// Translation by `q` (m) along the unit axis.
    Prismatic,
}

/// The axis, sorted once at build time so that `calc` takes a fast path for the
/// (very common) coordinate axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) enum AxisKind {
    X,
    Y,
    Z,
    General,
}

/// A movable joint: `li_m_i(q) = placement · X_J(q)` with `X_J` a rotation about or a
/// translation along `axis`, both expressed in the joint's own frame.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Joint<T: Real> {
    /// Joint name (unique in the model).
    pub name: Name,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint frame.
    pub axis: Vector3<T>,
    /// `li_m_i` at `q = 0`: the joint frame in the previous joint's frame (for the first
    /// joint, in the base frame).
    #[doc(alias = "jointPlacement")]
    pub placement: SE3<T>,
    /// Position, velocity and effort limits.
    pub limits: JointLimits<T>,
    /// Inertia of everything this joint moves rigidly (its link, links fixed to it and
    /// frozen sub-trees), in the joint frame.
    pub inertia: Inertia<T>,
    /// Viscous damping coefficient (N·m·s/rad or N·s/m), from URDF `<dynamics damping>`.
    pub damping: T,
    /// Coulomb friction (N·m or N), from URDF `<dynamics friction>`.
    pub friction: T,
    /// Rotor inertia reflected to the joint (armature), added to `M_ii` (kg·m² or kg).
    pub armature: T,
    /// Joint spring stiffness `k` (N·m/rad or N/m): passive torque `-k (q - rest_position)`.
    pub stiffness: T,
    /// Rest position of the joint spring.
    pub rest_position: T,
    pub(crate) axis_kind: AxisKind,
    /// `±1`: the sign of the coordinate axis for the fast paths.
    pub(crate) axis_sign: T,
    /// The link's DH frame for the CRBA (made with the model; see `model::dh_frames`).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(crate) dh: crate::model::dh_frames::DhLink<T>,
}

impl<T: Real> Joint<T> {
    /// A joint whose axis is normalized here (the caller checks it is non-zero).
    pub(crate) fn new(
        name: Name,
        kind: JointKind,
        axis: Vector3<T>,
        placement: SE3<T>,
        limits: JointLimits<T>,
    ) -> Self {
        // scaled by its largest component first: an axis of components below ~1e-154 would
        // underflow in the norm and come out not unit (found by fuzzing)
        let largest = axis.amax();
        let axis = if largest > T::zero() && largest.is_finite() {
            (axis / largest).normalize()
        } else {
            axis.normalize()
        };
        let (axis_kind, axis_sign) = classify_axis(&axis);
        Self {
            name,
            kind,
            axis,
            placement,
            limits,
            inertia: Inertia::zero(),
            damping: T::zero(),
            friction: T::zero(),
            armature: T::zero(),
            stiffness: T::zero(),
            rest_position: T::zero(),
            axis_kind,
            axis_sign,
            dh: Default::default(),
        }
    }

    /// Re-derives the cached axis classification (after deserialization).
    pub(crate) fn classify_axis(&mut self) {
        let (kind, sign) = classify_axis(&self.axis);
        self.axis_kind = kind;
        self.axis_sign = sign;
    }

    /// The passive properties (damping, friction, armature, spring).
    pub fn passive(&self) -> crate::model::JointDynamics<T> {
        crate::model::JointDynamics {
            damping: self.damping,
            friction: self.friction,
            armature: self.armature,
            stiffness: self.stiffness,
            rest_position: self.rest_position,
        }
    }

    /// The motion subspace `S` in the joint frame: `[0; a]` (revolute) or `[a; 0]` (prismatic).
    #[doc(alias = "S")]
    #[inline]
    pub fn motion_subspace(&self) -> Motion<T> {
        match self.kind {
            JointKind::Revolute => Motion::new(Vector3::zeros(), self.axis),
            JointKind::Prismatic => Motion::new(self.axis, Vector3::zeros()),
        }
    }

    /// The axis in the frame `o_m_i` maps joint coordinates to: `R a`, a column pick for a
    /// coordinate axis.
    #[inline]
    fn axis_in(&self, o_m_i: &SE3<T>) -> Vector3<T> {
        let r = &o_m_i.rotation;
        match self.axis_kind {
            AxisKind::X => r.column(0) * self.axis_sign,
            AxisKind::Y => r.column(1) * self.axis_sign,
            AxisKind::Z => r.column(2) * self.axis_sign,
            AxisKind::General => mat3::mul_vec(r, &self.axis),
        }
    }

    /// The motion subspace seen from another frame, `oX_i S_i` when `o_m_i = oMi`:
    /// `[p × R a; R a]` (revolute) or `[R a; 0]` (prismatic) — the joint's column of the
    /// WORLD Jacobian.
    #[inline]
    pub(crate) fn motion_subspace_in(&self, o_m_i: &SE3<T>) -> Motion<T> {
        let a = self.axis_in(o_m_i);
        match self.kind {
            JointKind::Revolute => Motion::new(o_m_i.translation.cross(&a), a),
            JointKind::Prismatic => Motion::new(a, Vector3::zeros()),
        }
    }

    /// `S_iᵀ f`: the joint torque (or force) of a wrench in the joint frame — one entry of
    /// `f` for a coordinate axis.
    #[inline]
    pub(crate) fn project_force(&self, f: &Force<T>) -> T {
        let v = match self.kind {
            JointKind::Revolute => &f.angular,
            JointKind::Prismatic => &f.linear,
        };
        match self.axis_kind {
            AxisKind::X => v.x * self.axis_sign,
            AxisKind::Y => v.y * self.axis_sign,
            AxisKind::Z => v.z * self.axis_sign,
            AxisKind::General => v.dot(&self.axis),
        }
    }

    /// `m + S_i x`: one entry of `m` changes for a coordinate axis.
    #[inline]
    pub(crate) fn add_subspace(&self, m: &mut Motion<T>, x: T) {
        let v = match self.kind {
            JointKind::Revolute => &mut m.angular,
            JointKind::Prismatic => &mut m.linear,
        };
        let x = x * self.axis_sign;
        match self.axis_kind {
            AxisKind::X => v.x += x,
            AxisKind::Y => v.y += x,
            AxisKind::Z => v.z += x,
            AxisKind::General => *v += self.axis * x,
        }
    }

    /// The motion cross product `m × (S_i x)`: `[v × a x + 0; ω × a x]` (revolute,
    /// `S = [0; a]`: `[v × a x; ω × a x]`; prismatic, `S = [a; 0]`: `[ω × a x; 0]`), where a
    /// cross product with a coordinate axis is a permutation of entries.
    #[inline]
    pub(crate) fn cross_subspace(&self, m: &Motion<T>, x: T) -> Motion<T> {
        let x = x * self.axis_sign;
        let cross_axis = |u: &Vector3<T>| -> Vector3<T> {
            match self.axis_kind {
                AxisKind::X => Vector3::new(T::zero(), u.z * x, -u.y * x),
                AxisKind::Y => Vector3::new(-u.z * x, T::zero(), u.x * x),
                AxisKind::Z => Vector3::new(u.y * x, -u.x * x, T::zero()),
                AxisKind::General => u.cross(&self.axis) * x,
            }
        };
        match self.kind {
            JointKind::Revolute => Motion::new(cross_axis(&m.linear), cross_axis(&m.angular)),
            JointKind::Prismatic => Motion::new(cross_axis(&m.angular), Vector3::zeros()),
        }
    }

    /// `I S_i` for a 6×6 inertia `I` in the joint frame: one column of `I` (signed) for a
    /// coordinate axis.
    #[inline]
    pub(crate) fn inertia_times_subspace(&self, i6: &Matrix6<T>) -> Vector6<T> {
        let offset = match self.kind {
            JointKind::Revolute => 3,
            JointKind::Prismatic => 0,
        };
        let k = offset
            + match self.axis_kind {
                AxisKind::X => 0,
                AxisKind::Y => 1,
                AxisKind::Z => 2,
                AxisKind::General => return i6 * self.motion_subspace().to_vector(),
            };
        Vector6::from_fn(|r, _| i6[(r, k)] * self.axis_sign)
    }

    /// `li_m_i(q) = placement · X_J(q)`, with one `sin_cos` for a revolute joint.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::{ChainBuilder, JointKind, SE3};
    /// use nalgebra::Vector3;
    /// let model = ChainBuilder::<f64>::new()
    ///     .joint("j1", JointKind::Revolute, SE3::identity(), Vector3::z())
    ///     .build().unwrap();
    /// let m = model.joints()[0].joint_placement(core::f64::consts::FRAC_PI_2);
    /// assert!((m.rotation[(1, 0)] - 1.0).abs() < 1e-15); // x axis turned onto y
    /// ```
    #[inline]
    pub fn joint_placement(&self, q: T) -> SE3<T> {
        let (s, c) = q.sin_cos();
        self.joint_placement_sin_cos(q, s, c)
    }

    /// [`joint_placement`](Self::joint_placement) with `(sin q, cos q)` given (forward
    /// kinematics computes them for several joints first).
    #[inline]
    pub(crate) fn joint_placement_sin_cos(&self, q: T, s: T, c: T) -> SE3<T> {
        let p = &self.placement;
        match self.kind {
            JointKind::Revolute => {
                let s = s * self.axis_sign;
                let r = &p.rotation;
                // entry by entry: nalgebra's column expressions cost ~10 % of UR5 FK
                let rotation = match self.axis_kind {
                    // R · Rx(q): columns (r0, c r1 + s r2, -s r1 + c r2)
                    AxisKind::X => Matrix3::from_fn(|row, col| match col {
                        0 => r[(row, 0)],
                        1 => r[(row, 1)] * c + r[(row, 2)] * s,
                        _ => r[(row, 2)] * c - r[(row, 1)] * s,
                    }),
                    // R · Ry(q): columns (c r0 - s r2, r1, s r0 + c r2)
                    AxisKind::Y => Matrix3::from_fn(|row, col| match col {
                        0 => r[(row, 0)] * c - r[(row, 2)] * s,
                        1 => r[(row, 1)],
                        _ => r[(row, 0)] * s + r[(row, 2)] * c,
                    }),
                    // R · Rz(q): columns (c r0 + s r1, -s r0 + c r1, r2)
                    AxisKind::Z => Matrix3::from_fn(|row, col| match col {
                        0 => r[(row, 0)] * c + r[(row, 1)] * s,
                        1 => r[(row, 1)] * c - r[(row, 0)] * s,
                        _ => r[(row, 2)],
                    }),
                    AxisKind::General => mat3::mul(r, &rodrigues(&self.axis, s, c)),
                };
                SE3 {
                    rotation,
                    translation: p.translation,
                }
            }
            JointKind::Prismatic => SE3 {
                rotation: p.rotation,
                translation: p.translation + mat3::mul_vec(&p.rotation, &(self.axis * q)),
            },
        }
    }
}

impl<T: Real> Default for Joint<T> {
    /// A revolute joint about `z` at the identity, unlimited, without inertia (the filler
    /// of unused fixed-capacity slots).
    fn default() -> Self {
        Self::new(
            Name::default(),
            JointKind::Revolute,
            Vector3::z(),
            SE3::identity(),
            JointLimits::unbounded(),
        )
    }
}

fn classify_axis<T: Real>(a: &Vector3<T>) -> (AxisKind, T) {
    let (z, o) = (T::zero(), T::one());
    let sign = |v: T| if v > z { o } else { -o };
    if a.y == z && a.z == z && a.x.abs() == o {
        (AxisKind::X, sign(a.x))
    } else if a.x == z && a.z == z && a.y.abs() == o {
        (AxisKind::Y, sign(a.y))
    } else if a.x == z && a.y == z && a.z.abs() == o {
        (AxisKind::Z, sign(a.z))
    } else {
        (AxisKind::General, o)
    }
}
