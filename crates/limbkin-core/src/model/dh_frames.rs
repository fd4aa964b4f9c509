//! Link frames in modified Denavit–Hartenberg form, found at build time for the CRBA.
//!
//! The mass matrix does not depend on the frames the bodies are described in. Every serial
//! chain of revolute and prismatic joints has frames (Craig 2005, §3.4, "modified DH") in
//! which link `k`'s frame `F_k` has `z` along joint `k`'s axis and `x` along the common
//! normal to the next axis, so that
//! ```text
//! F_{k-1} → F_k  =  Rx(α_k) · Tx(a_k) · Rz(θ_k) · Tz(d_k),
//! θ_k = θ0_k + q_k, d_k = d0_k (revolute);   θ_k = θ0_k, d_k = d0_k + q_k (prismatic)
//! ```
//! In those frames every transform of the composite-inertia recursion is two planar
//! rotations and two translations along a coordinate axis, instead of a general 3×3
//! rotation ([`crate::algo::crba`]). The frames are found from the chain at `q = 0`:
//! axis `k` is the line through joint `k`'s origin along its axis; `x_k` is the common
//! normal of axes `k` and `k + 1` (for parallel axes, the normal through joint `k`'s
//! origin; for the last axis, `x_{k-1}` carried over), and `F_k`'s origin is the foot of
//! that normal on axis `k`. The base frame is `F_0` at `q = 0`.
//!
//! The result is checked: the DH transforms must rebuild every frame to 1e-13 of the chain's
//! size — a normal that is not quite perpendicular to both axes (nearly parallel axes,
//! whose feet are found with few digits) would put its error into M — and the offsets must stay within twice the chain's reach (nearly parallel axes put
//! the feet of their common normal far away, where the lever arms would cost precision).
//! Otherwise no joint gets DH data and the CRBA runs in base axes as before.

use crate::model::frame::Frame;
use crate::model::joint::{Joint, JointKind};
use crate::spatial::{inertia::OriginInertia, se3::SE3};
use crate::storage::{List, Storage};
use crate::Real;
use nalgebra::{Matrix3, Vector3};

/// One link's modified-DH parameters and its inertia in its DH frame. Derived data: two
/// joints compare equal whatever their DH data (a model read back from its serialized form
/// gets them again from `check_consistency`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DhLink<T: Real> {
    /// `true` when the whole chain has DH data (set on every joint or on none).
    pub valid: bool,
    /// `cos α_k`, `sin α_k`: the twist about `x_{k-1}` from `z_{k-1}` to `z_k`.
    pub cos_alpha: T,
    pub sin_alpha: T,
    /// Which of the common twists `α_k` is (0, ±π/2, π: then `cos α`, `sin α` are exactly
    /// 0 or ±1), so that the chain of poses can turn its columns without multiplying.
    pub twist: RightAngle,
    /// `a_k`: the length of the common normal `x_{k-1}`.
    pub a: T,
    /// `θ0_k`: the angle about `z_k` from `x_{k-1}` to `x_k` at `q = 0`.
    pub theta0: T,
    /// `cos θ0_k`, `sin θ0_k`.
    pub cos_theta0: T,
    pub sin_theta0: T,
    /// Which right angle `θ0_k` is, if any (then `cos θ0`, `sin θ0` are exactly 0 or ±1),
    /// so that the link angles `θ0 + q` take `sin q`, `cos q` swapped or negated.
    pub offset: RightAngle,
    /// `d0_k`: the offset along `z_k` from `x_{k-1}` to `F_k`'s origin at `q = 0`.
    pub d0: T,
    /// The link's inertia about `F_k`'s origin, in `F_k`'s axes.
    pub body: OriginInertia<T>,
    /// The first link only: `F_0` in the base frame (gravity in `F_0` is `Rᵀ g`; the chain
    /// of poses starts there); identity on the others.
    pub base_frame: SE3<T>,
    /// Joint `k`'s frame in `F_k` (constant: both are fixed to link `k`).
    pub joint_in_dh: SE3<T>,
}

impl<T: Real> PartialEq for DhLink<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// A link's twist `α` or angle offset `θ0` when it is one of the right angles of most arms'
/// DH tables (for the twist: how `Rx(α)` mixes the columns `(y, z)` of a pose).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum RightAngle {
    /// `0`: `Rx(α)` is the identity.
    #[default]
    Zero,
    /// `π/2`: `(y, z) ← (z, −y)`.
    Quarter,
    /// `−π/2`: `(y, z) ← (−z, y)`.
    MinusQuarter,
    /// `π`: `(y, z) ← (−y, −z)`.
    Half,
    /// Any other angle.
    General,
}

/// `|cos|` or `|sin|` below this (and the other within it of 1) is a right angle, snapped
/// to exact values: the URDF's `π/2` is `π/2` rounded, whose cosine is 6·10⁻¹⁷.
const RIGHT_ANGLE_SNAP: f64 = 1e-14;

/// A DH length `a` or `d0` below this times the chain's size is zero (the feet of a
/// normal found to rounding, 10⁻¹⁷ m on the Panda and the UR5), so that the chain skips it.
const LENGTH_SNAP: f64 = 1e-14;

/// The right-angle class of `(cos, sin)`, and the exact values it snaps them to.
fn classify_right_angle<T: Real>(cos: T, sin: T) -> (RightAngle, T, T) {
    let near = |x: T, v: f64| {
        (x - nalgebra::convert::<f64, T>(v)).abs() <= nalgebra::convert(RIGHT_ANGLE_SNAP)
    };
    let (o, z) = (T::one(), T::zero());
    if near(sin, 0.0) && near(cos, 1.0) {
        (RightAngle::Zero, o, z)
    } else if near(cos, 0.0) && near(sin, 1.0) {
        (RightAngle::Quarter, z, o)
    } else if near(cos, 0.0) && near(sin, -1.0) {
        (RightAngle::MinusQuarter, z, -o)
    } else if near(sin, 0.0) && near(cos, -1.0) {
        (RightAngle::Half, -o, z)
    } else {
        (RightAngle::General, cos, sin)
    }
}

impl<T: Real> Default for DhLink<T> {
    fn default() -> Self {
        Self {
            valid: false,
            cos_alpha: T::one(),
            sin_alpha: T::zero(),
            twist: RightAngle::Zero,
            a: T::zero(),
            theta0: T::zero(),
            cos_theta0: T::one(),
            sin_theta0: T::zero(),
            offset: RightAngle::Zero,
            d0: T::zero(),
            body: OriginInertia::zero(),
            base_frame: SE3::identity(),
            joint_in_dh: SE3::identity(),
        }
    }
}

/// Every frame's placement in its parent joint's DH frame, `(J_i in F_i) · placement` (the
/// frame's own placement for a frame on the base), so that a frame's pose from the DH chain
/// is `F_i` composed with one constant. Derived data, as [`DhLink`]: made with the DH
/// frames, skipped by serde, and two models compare equal whatever it holds.
#[derive(Clone, Debug)]
pub(crate) struct FramesInDh<T: Real, S: Storage>(pub S::Frames<SE3<T>>);

impl<T: Real, S: Storage> PartialEq for FramesInDh<T, S> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<T: Real, S: Storage> Default for FramesInDh<T, S> {
    fn default() -> Self {
        Self(List::empty())
    }
}

impl<T: Real, S: Storage> FramesInDh<T, S> {
    /// The placements of `frames` on `joints` (whose DH data is set, or not: the entries
    /// are read only when it is).
    pub(crate) fn of(joints: &[Joint<T>], frames: &[Frame<T>]) -> Self {
        let mut list = S::Frames::<SE3<T>>::empty();
        for f in frames {
            let p = match f.parent {
                0 => f.placement,
                i => joints[i - 1].dh.joint_in_dh.compose(&f.placement),
            };
            // as many entries as frames, in a list of the same capacity: cannot overflow
            let _ = list.try_push(p);
        }
        Self(list)
    }
}

/// A unit vector perpendicular to `z` (unit).
fn any_perpendicular<T: Real>(z: &Vector3<T>) -> Vector3<T> {
    let e = if z.x.abs() < nalgebra::convert(0.9) {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let p = e - z * z.dot(&e);
    p / p.norm()
}

/// The pose of a frame with origin `p` and axes `x`, `z × x`, `z`.
fn frame<T: Real>(p: Vector3<T>, x: Vector3<T>, z: Vector3<T>) -> SE3<T> {
    SE3::new(Matrix3::from_columns(&[x, z.cross(&x), z]), p)
}

/// Finds the DH frames of `joints` and stores them (or marks every joint invalid).
pub(crate) fn assign<T: Real>(joints: &mut [Joint<T>]) {
    let ok = compute(joints).is_some();
    if !ok {
        for j in joints.iter_mut() {
            j.dh = DhLink::default();
        }
    }
}

/// The computation of [`assign`]; `None` when the frames fail their check.
fn compute<T: Real>(joints: &mut [Joint<T>]) -> Option<()> {
    let n = joints.len();
    if n == 0 {
        return None;
    }
    let c = |x: f64| -> T { nalgebra::convert(x) };
    // the chain's size: the largest joint offset (at least 1, so that tolerances are sane)
    let scale = joints
        .iter()
        .fold(T::one(), |s, j| s.max(j.placement.translation.norm()));
    // the chain's reach: no DH offset of a well-posed chain goes beyond it (nearly parallel
    // axes put the feet of their common normal far away, and the lever arms then cost
    // digits in M: the random-model tests found M⁻¹M − I at 450 ε · cond M that way)
    let reach = joints
        .iter()
        .fold(T::zero(), |s, j| s + j.placement.translation.norm());
    // joint frames at q = 0, one step ahead of the frame being made
    let axis_line = |pose: &SE3<T>, j: &Joint<T>| -> (Vector3<T>, Vector3<T>) {
        let z = pose.rotation * j.axis;
        (pose.translation, z / z.norm())
    };
    let mut pose = joints[0].placement;
    let mut line = axis_line(&pose, &joints[0]);
    let mut prev: Option<(SE3<T>, Vector3<T>)> = None; // F_{k-1} and its x axis
    let tiny = c(1e-9);
    for k in 0..n {
        let (o, z) = line;
        let joint_pose = pose;
        // the next axis, if any
        let next = (k + 1 < n).then(|| {
            let p = joint_pose.compose(&joints[k + 1].placement);
            (p, axis_line(&p, &joints[k + 1]))
        });
        let (origin, x) = match next {
            Some((_, (o2, z2))) => {
                let w = z.cross(&z2);
                let (b, r) = (z.dot(&z2), o - o2);
                let denom = T::one() - b * b;
                if w.norm() > c(1e-6) {
                    // skew or intersecting: the feet of the common normal
                    let s = (b * z2.dot(&r) - z.dot(&r)) / denom;
                    let foot = o + z * s;
                    let t = (z2.dot(&r) - b * z.dot(&r)) / denom;
                    let foot2 = o2 + z2 * t;
                    // the normal's direction from the axes themselves (perpendicular to
                    // both to rounding), pointing from this axis to the next
                    let gap = foot2 - foot;
                    let x = w / w.norm();
                    let x = if gap.dot(&x) < T::zero() { -x } else { x };
                    (foot, x)
                } else {
                    // parallel: the normal through this joint's origin
                    let d = o2 - o;
                    let perp = d - z * z.dot(&d);
                    let x = if perp.norm() > tiny * scale {
                        perp / perp.norm()
                    } else {
                        match &prev {
                            Some((_, px)) if (px - z * z.dot(px)).norm() > c(1e-3) => {
                                let p = px - z * z.dot(px);
                                p / p.norm()
                            }
                            _ => any_perpendicular(&z),
                        }
                    };
                    (o, x)
                }
            }
            None => {
                // the last axis: carry x_{k-1} over (perpendicular to z_k by construction)
                let x = match &prev {
                    Some((_, px)) if (px - z * z.dot(px)).norm() > c(1e-3) => {
                        let p = px - z * z.dot(px);
                        p / p.norm()
                    }
                    _ => any_perpendicular(&z),
                };
                (o, x)
            }
        };
        let f_k = frame(origin, x, z);
        let mut dh = DhLink {
            valid: true,
            ..DhLink::default()
        };
        if k == 0 {
            // F_0 is F_1 at q = 0 (θ0_1 = d0_1 = 0, no twist or offset before it)
            dh.base_frame = f_k;
        }
        if let Some((f_prev, x_prev)) = &prev {
            let z_prev = f_prev.rotation.column(2).into_owned();
            (dh.twist, dh.cos_alpha, dh.sin_alpha) =
                classify_right_angle(z_prev.dot(&z), z_prev.cross(&z).dot(x_prev));
            let step = origin - f_prev.translation;
            let snap = |x: T| {
                if x.abs() <= c(LENGTH_SNAP) * scale {
                    T::zero()
                } else {
                    x
                }
            };
            dh.a = snap(step.dot(x_prev));
            dh.d0 = snap(step.dot(&z));
            dh.theta0 = (x_prev.cross(&x).dot(&z)).atan2(x_prev.dot(&x));
            let (sin0, cos0) = dh.theta0.sin_cos();
            (dh.offset, dh.cos_theta0, dh.sin_theta0) = classify_right_angle(cos0, sin0);
            // the DH transform, with the snapped values the recursions use, must rebuild F_k
            // from F_{k-1}
            let rebuilt = f_prev.compose(&dh_transform(&dh, (dh.cos_theta0, dh.sin_theta0), dh.d0));
            let err = (rebuilt.rotation - f_k.rotation).amax()
                + (rebuilt.translation - f_k.translation).amax() / scale;
            let far = dh.a.abs().max(dh.d0.abs()) > c(2.0) * reach + c(1e-9) * scale;
            if err.partial_cmp(&c(1e-13)) != Some(core::cmp::Ordering::Less) || far {
                return None;
            }
        }
        // the link's inertia in F_k: C = J_k⁻¹ F_k is F_k in the joint frame
        let c_k = joint_pose.inv_compose(&f_k);
        dh.body = joints[k].inertia.transformed_inv(&c_k).at_origin();
        dh.joint_in_dh = f_k.inv_compose(&joint_pose);
        joints[k].dh = dh;
        prev = Some((f_k, x));
        if let Some((p, l)) = next {
            pose = p;
            line = l;
        }
    }
    // prismatic joints slide along z: nothing else to check; the kinds are known
    debug_assert!(joints
        .iter()
        .all(|j| matches!(j.kind, JointKind::Revolute | JointKind::Prismatic)));
    Some(())
}

/// `Rx(α) · Tx(a) · Rz(θ) · Tz(d)` as a pose, from `(cos θ, sin θ)` (for the build-time
/// check).
fn dh_transform<T: Real>(dh: &DhLink<T>, (ct, st): (T, T), d: T) -> SE3<T> {
    let (ca, sa) = (dh.cos_alpha, dh.sin_alpha);
    let (z, o) = (T::zero(), T::one());
    let rx = Matrix3::new(o, z, z, z, ca, -sa, z, sa, ca);
    let rz = Matrix3::new(ct, -st, z, st, ct, z, z, z, o);
    SE3::new(rx * rz, Vector3::new(dh.a, -sa * d, ca * d))
}
