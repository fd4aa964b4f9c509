//! Rotation helpers: skew matrices, roll-pitch-yaw (ZYX), quaternions, axis-angle.

use crate::Real;
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

/// The skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
///
/// # Example
/// ```
/// use limbkin_core::spatial::rotation::skew;
/// use nalgebra::Vector3;
/// let (a, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(skew(&a) * b, a.cross(&b));
/// ```
#[inline]
pub fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

/// `R S Rᵀ` for a symmetric `S`: the upper triangle from `A = R S`, then mirrored, so the
/// result is exactly symmetric.
#[inline]
pub(crate) fn rotate_symmetric<T: Real>(r: &Matrix3<T>, s: &Matrix3<T>) -> Matrix3<T> {
    use crate::spatial::mat3;
    // (R S) Rᵀ whole (a vector kernel on x86-64), then the upper triangle mirrored
    let mut out = mat3::mul_tr(&mat3::mul(r, s), r);
    for col in 0..3 {
        for row in 0..col {
            out[(col, row)] = out[(row, col)];
        }
    }
    out
}

/// The rotation about `x` by `angle`.
pub fn rot_x<T: Real>(angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(o, z, z, z, c, -s, z, s, c)
}

/// The rotation about `y` by `angle`.
pub fn rot_y<T: Real>(angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, z, s, z, o, z, -s, z, c)
}

/// The rotation about `z` by `angle`.
pub fn rot_z<T: Real>(angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, -s, z, s, c, z, z, z, o)
}

/// Roll-pitch-yaw to a rotation matrix, URDF's convention:
/// `R = Rz(yaw) · Ry(pitch) · Rx(roll)` (fixed axes x, y, z; equivalently ZYX Euler angles).
///
/// # Example
/// ```
/// use limbkin_core::spatial::rotation::{rpy_to_matrix, matrix_to_rpy};
/// let r = rpy_to_matrix(0.1f64, -0.4, 2.0);
/// let (roll, pitch, yaw) = matrix_to_rpy(&r);
/// assert!((roll - 0.1).abs() < 1e-14 && (pitch + 0.4).abs() < 1e-14 && (yaw - 2.0).abs() < 1e-14);
/// ```
pub fn rpy_to_matrix<T: Real>(roll: T, pitch: T, yaw: T) -> Matrix3<T> {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// A rotation matrix to roll-pitch-yaw `(roll, pitch, yaw)` with pitch in `[-π/2, π/2]`
/// (inverse of [`rpy_to_matrix`]; at `|pitch| = π/2` roll is set to 0 and yaw absorbs it).
pub fn matrix_to_rpy<T: Real>(r: &Matrix3<T>) -> (T, T, T) {
    let pitch = (-r[(2, 0)]).atan2((r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)]).sqrt());
    let cp = pitch.cos();
    let eps: T = nalgebra::convert(1e-12);
    if cp.abs() > eps {
        let roll = r[(2, 1)].atan2(r[(2, 2)]);
        let yaw = r[(1, 0)].atan2(r[(0, 0)]);
        (roll, pitch, yaw)
    } else {
        // gimbal lock: only yaw - sign(pitch) * roll is defined
        let yaw = (-r[(0, 1)]).atan2(r[(1, 1)]);
        (T::zero(), pitch, yaw)
    }
}

/// The matrix `E(rpy)` mapping roll-pitch-yaw rates to the angular velocity in the
/// fixed (parent) axes: `ω = E ṙpy`, columns `[cy cp, sy cp, -sp]`, `[-sy, cy, 0]`, `[0, 0, 1]`.
pub fn rpy_rate_matrix<T: Real>(_roll: T, pitch: T, yaw: T) -> Matrix3<T> {
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(cy * cp, -sy, z, sy * cp, cy, z, -sp, z, o)
}

/// Rotation matrix to a unit quaternion `(w, x, y, z)` with `w ≥ 0`.
///
/// # Example
/// ```
/// use limbkin_core::spatial::rotation::{matrix_to_quaternion, rot_z};
/// let q = matrix_to_quaternion(&rot_z(core::f64::consts::FRAC_PI_2));
/// let h = core::f64::consts::FRAC_1_SQRT_2;
/// assert!((q[0] - h).abs() < 1e-15 && (q[3] - h).abs() < 1e-15);
/// ```
pub fn matrix_to_quaternion<T: Real>(r: &Matrix3<T>) -> [T; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    if w < T::zero() {
        [-w, -x, -y, -z]
    } else {
        [w, x, y, z]
    }
}

/// Unit quaternion `(w, x, y, z)` (normalized here) to a rotation matrix.
pub fn quaternion_to_matrix<T: Real>(q: [T; 4]) -> Matrix3<T> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
        .to_rotation_matrix()
        .into_inner()
}

/// Rodrigues' formula: the rotation by `angle` about the unit `axis`,
/// `R = E + sin θ [a]× + (1 - cos θ) [a]×²`.
pub fn axis_angle_to_matrix<T: Real>(axis: &Vector3<T>, angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    rodrigues(axis, s, c)
}

/// Rodrigues' formula from precomputed `sin θ`, `cos θ` (one `sin_cos` per joint).
#[inline]
pub fn rodrigues<T: Real>(a: &Vector3<T>, s: T, c: T) -> Matrix3<T> {
    let t = T::one() - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Matrix3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// A rotation matrix to axis-angle `(axis, angle)` with `angle ∈ [0, π]`
/// (axis `x` for the identity).
pub fn matrix_to_axis_angle<T: Real>(r: &Matrix3<T>) -> (Vector3<T>, T) {
    let rot = Rotation3::from_matrix_unchecked(*r);
    match rot.axis_angle() {
        Some((axis, angle)) => (axis.into_inner(), angle),
        None => (Vector3::x(), T::zero()),
    }
}

/// The rotation vector `log(R) = θ a` (axis `a` times angle `θ ∈ [0, π]`), accurate near
/// `θ = 0` (series) and near `θ = π` (from the symmetric part of `R`), as the orientation
/// error of inverse kinematics and resolved-rate control needs
/// (Murray, Li & Sastry 1994, §2.2.2).
///
/// # Example
/// ```
/// use limbkin_core::spatial::rotation::{log3, axis_angle_to_matrix};
/// use nalgebra::Vector3;
/// let r = axis_angle_to_matrix(&Vector3::z(), 3.0);
/// assert!((log3(&r) - Vector3::new(0.0, 0.0, 3.0)).norm() < 1e-14);
/// ```
pub fn log3<T: Real>(r: &Matrix3<T>) -> Vector3<T> {
    let (one, two) = (T::one(), T::one() + T::one());
    // w = 2 sin θ a
    let w = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = w.norm() / two;
    let c = ((r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - one) / two).clamp(-one, one);
    let theta = s.atan2(c);
    let small: T = nalgebra::convert(1e-4);
    if theta < small {
        // θ / (2 sin θ) = ½ (1 + θ²/6 + …)
        return w * ((one + theta * theta / nalgebra::convert(6.0)) / two);
    }
    if c > nalgebra::convert(-0.5) {
        return w * (theta / (two * s));
    }
    // near π: (R + Rᵀ)/2 − cos θ I = (1 − cos θ) a aᵀ
    let b = (r + r.transpose()) / two - Matrix3::identity() * c;
    let k = if b[(0, 0)] >= b[(1, 1)] && b[(0, 0)] >= b[(2, 2)] {
        0
    } else if b[(1, 1)] >= b[(2, 2)] {
        1
    } else {
        2
    };
    let mut a: Vector3<T> = b.column(k) / (b[(k, k)] * (one - c)).sqrt();
    if a.dot(&w) < T::zero() {
        a = -a;
    }
    a.normalize() * theta
}
