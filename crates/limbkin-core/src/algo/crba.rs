//! Composite rigid-body algorithm: the joint-space mass matrix `M(q)`.
//!
//! Featherstone 2008, Table 6.2, in the WORLD convention of Pinocchio 3: with the joint
//! Jacobian columns `J_i = oX_i S_i` and the composite inertias accumulated in base axes at
//! the base origin, no wrench has to be carried from joint to joint:
//! ```text
//! for i = 1..n:  J_i = oX_i S_i
//! Ic = 0
//! for i = n..1:  Ic += oX_i* I_i oX_iᵀ          (body i's inertia in WORLD: a sum)
//!                F = Ic J_i
//!                M_ii = J_iᵀ F (+ armature_i);  M_ij = M_ji = J_jᵀ F  for j < i
//! ```
//! (`M_ij = J_jᵀ Ic_i J_i` for `j ≤ i`: `Ic_i` holds every body that joint `i` moves.)
//! Both triangles are filled, so `M` is exactly symmetric.
//!
//! [`crba`] itself runs the same recursion in body coordinates, in the links' modified-DH
//! frames that the model finds when it is built (`model::dh_frames`; M does not depend on
//! the frames bodies are described in):
//! ```text
//! Ic = I_n
//! for k = n..1:  F_k = Ic S_k;  M_kk = S_kᵀ F_k (+ armature_k)
//!                Ic = I_{k-1} + X_k* Ic X_kᵀ      (X_k = Rx(α) Tx(a) Rz(θ) Tz(d): four axis steps)
//! for j = n-1..1, for c > j:  F_c ← X_{j+1}* F_c;  M_jc = M_cj = S_jᵀ F_c
//! ```
//! A model whose frames fail their check (nearly parallel axes) uses the recursion above.

use super::dh_steps::{link_angles, project, wrench_up};
use super::jacobian::column;
use super::kinematics::forward_kinematics_unchecked;
use crate::error::{check_state, Result};
use crate::model::dh_frames::DhLink;
use crate::model::joint::JointKind;
use crate::model::Model;
use crate::spatial::inertia::OriginInertia;
use crate::spatial::lanes::Num;
use crate::storage::Storage;
use crate::workspace::{CrbaData, JacobianData, KinematicsData, Workspace};
use crate::Real;

/// The recursion on checked inputs; fills `kin`, `jac.world_jacobian` and `ws.mass_matrix`.
pub(crate) fn crba_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &mut KinematicsData<T, S>,
    jac: &mut JacobianData<T, S>,
    ws: &mut CrbaData<T, S>,
    q: &[T],
) {
    forward_kinematics_unchecked(model, kin, q);
    let n = model.dof();
    super::jacobian::world_columns(model, kin, jac, n);
    let (joints, j, m) = (model.joints(), &jac.world_jacobian, &mut ws.mass_matrix);
    let mut composite = OriginInertia::zero();
    for i in (0..n).rev() {
        let joint = &joints[i];
        composite += joint.inertia.at_origin_of(&kin.o_m_i[i + 1]);
        let ji = column(j, i);
        let f = composite.mul_motion(&ji);
        m[(i, i)] = ji.dot(&f) + joint.armature;
        for k in 0..i {
            let mik = column(j, k).dot(&f);
            m[(i, k)] = mik;
            m[(k, i)] = mik;
        }
    }
}

/// The mass matrix `M(q)` (full and symmetric), so that the kinetic energy is `½ q̇ᵀ M q̇`.
/// Writes `ws.crba.mass_matrix` and returns it (with the model's DH frames, the usual case,
/// it forms no pose: `ws.kin` and the Jacobians are left as they were).
///
/// # Example: a point mass m at distance l from a revolute axis has M = m l²
/// ```
/// use limbkin_core::{ChainBuilder, Inertia, JointKind, SE3, Workspace, algo::crba::crba};
/// use nalgebra::Vector3;
/// let model = ChainBuilder::<f64>::new()
///     .joint("j", JointKind::Revolute, SE3::identity(), Vector3::z())
///     .body("m", Inertia::point_mass(3.0, Vector3::new(0.5, 0.0, 0.0)))
///     .build().unwrap();
/// let mut ws = Workspace::new(&model);
/// assert!((crba(&model, &mut ws, &[0.3]).unwrap()[(0, 0)] - 0.75).abs() < 1e-15);
/// ```
pub fn crba<'w, T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &'w mut Workspace<T, S>,
    q: &[T],
) -> Result<&'w S::Matrix<T>> {
    check_state(model, ws, q)?;
    if model.has_dh_frames() {
        crba_dh_unchecked(model, &mut ws.crba, q);
    } else {
        crba_unchecked(model, &mut ws.kin, &mut ws.jac, &mut ws.crba, q);
    }
    Ok(&ws.crba.mass_matrix)
}

/// A composite inertia about a link frame's origin, in its axes, by its ten numbers:
/// mass `m`, first moment `h = m c` and the symmetric `I_o` (`OriginInertia`, unpacked);
/// of one state (`A = T`) or four (`A` a [`Lanes4`](crate::spatial::lanes::Lanes4)).
#[derive(Clone, Copy)]
struct Composite<A> {
    m: A,
    h: [A; 3],
    /// `[xx, yy, zz, xy, xz, yz]`
    i: [A; 6],
}

impl<A: Copy> Composite<A> {
    fn of<T: Real>(o: &OriginInertia<T>) -> Self
    where
        A: Num<T>,
    {
        let r = &o.rotational;
        let s = A::splat;
        Self {
            m: s(o.mass),
            h: [
                s(o.first_moment.x),
                s(o.first_moment.y),
                s(o.first_moment.z),
            ],
            i: [
                s(r[(0, 0)]),
                s(r[(1, 1)]),
                s(r[(2, 2)]),
                s(r[(0, 1)]),
                s(r[(0, 2)]),
                s(r[(1, 2)]),
            ],
        }
    }

    fn add<T: Real>(&mut self, o: &Self)
    where
        A: Num<T>,
    {
        self.m = self.m + o.m;
        for k in 0..3 {
            self.h[k] = self.h[k] + o.h[k];
        }
        for k in 0..6 {
            self.i[k] = self.i[k] + o.i[k];
        }
    }

    /// Expressed in link `k − 1`'s DH frame instead of link `k`'s: through `Tz(d)`,
    /// `Rz(θ)`, `Tx(a)` and `Rx(α)` in turn (origin shifts by the parallel-axis rule
    /// `I' = I + m(|t|²E − t tᵀ) + 2(t·h)E − t hᵀ − h tᵀ`, `h' = h + m t`; rotations
    /// `I' = R I Rᵀ`, `h' = R h` about a coordinate axis).
    fn up<T: Real>(&mut self, dh: &DhLink<T>, (ct, st): (A, A), d: A)
    where
        A: Num<T>,
    {
        // A shift along an axis and a rotation about the same axis commute, so each pair
        // is one step about that axis: Rz(θ) · Tz(d) (in-plane axes x, y), then
        // Rx(α) · Tx(a) (in-plane axes y, z)
        let m = self.m;
        let [hx, hy, hz] = self.h;
        let [xx, yy, zz, xy, xz, yz] = self.i;
        let ([xx, yy, xy], [xz, yz], [hx, hy, hz]) =
            axis_step::<T, A>(m, [xx, yy, xy], [xz, yz], [hx, hy, hz], (ct, st), d);
        let ([yy, zz, yz], [xy, xz], [hy, hz, hx]) = axis_step::<T, A>(
            m,
            [yy, zz, yz],
            [xy, xz],
            [hy, hz, hx],
            (A::splat(dh.cos_alpha), A::splat(dh.sin_alpha)),
            A::splat(dh.a),
        );
        self.h = [hx, hy, hz];
        self.i = [xx, yy, zz, xy, xz, yz];
    }
}

/// One step of a composite inertia about a coordinate axis `w` with in-plane axes `u`, `v`:
/// the rotation by `(c, s)` about `w`, then the shift `t` along `w` (they commute). Takes
/// and returns the in-plane block `[uu, vv, uv]`, the column `[uw, vw]` and `[h_u, h_v, h_w]`.
#[inline(always)]
fn axis_step<T: Real, A: Num<T>>(
    m: A,
    [uu, vv, uv]: [A; 3],
    [uw, vw]: [A; 2],
    [hu, hv, hw]: [A; 3],
    (c, s): (A, A),
    t: A,
) -> ([A; 3], [A; 2], [A; 3]) {
    let two = A::splat(T::one() + T::one());
    let (cc, ss, cs) = (c * c, s * s, c * s);
    // the shift's I += m t² + 2 t h_w on the in-plane diagonal (h_w: the rotation keeps it)
    let shift = m * t * t + two * t * hw;
    let (hu, hv) = (c * hu - s * hv, s * hu + c * hv);
    let block = [
        cc * uu - two * cs * uv + ss * vv + shift,
        ss * uu + two * cs * uv + cc * vv + shift,
        cs * (uu - vv) + (cc - ss) * uv,
    ];
    let column = [c * uw - s * vw - t * hu, s * uw + c * vw - t * hv];
    (block, column, [hu, hv, hw + m * t])
}

/// The CRBA in the links' DH frames (`model::dh_frames`), Featherstone 2008, Table 6.2 in
/// body coordinates: for `k = n..1`, `F = Ic_k S_k`, `M_kk = S_kᵀ F`, then `F` carried to
/// each ancestor `j`, `M_jk = S_jᵀ F`; `Ic_{k-1} = I_{k-1} + X_k* Ic_k X_kᵀ`. Every
/// transform is two coordinate-axis rotations and two axis shifts; no pose in base axes is
/// formed. Fills `ws.mass_matrix` only.
pub(crate) fn crba_dh_unchecked<T: Real, S: Storage>(
    model: &Model<T, S>,
    ws: &mut CrbaData<T, S>,
    q: &[T],
) {
    use crate::storage::{JacobianBuf, MatrixBuf, VectorBuf};
    let joints = model.joints();
    link_angles(
        joints,
        q,
        ws.dh_cos.as_mut_slice(),
        ws.dh_sin.as_mut_slice(),
        ws.dh_d.as_mut_slice(),
    );
    let angles = (
        ws.dh_cos.as_slice(),
        ws.dh_sin.as_slice(),
        ws.dh_d.as_slice(),
    );
    let wrenches = ws.dh_wrench.as_mut_slice();
    // M through its storage: entry (r, c) at c · ld + r (one slice check per write)
    let (m, ld) = ws.mass_matrix.raw_mut();
    crba_dh_steps(joints, angles, wrenches, (m, ld));
}

/// The passes of [`crba_dh_unchecked`] once the links' angles `(cos θ_k, sin θ_k, d_k)` are
/// known, for one state (`A = T`) or four at once (`A` a
/// [`Lanes4`](crate::spatial::lanes::Lanes4) of [`dynamics_batch`](super::dynamics_batch):
/// the same operations lane by lane). `M(r, c)` goes to `m[c · ld + r]`, both triangles;
/// `wrenches` (six numbers per link) is scratch.
#[inline(always)]
pub(crate) fn crba_dh_steps<T: Real, A: Num<T>>(
    joints: &[crate::model::joint::Joint<T>],
    (cos, sin, dd): (&[A], &[A], &[A]),
    wrenches: &mut [A],
    (m, ld): (&mut [A], usize),
) {
    let n = joints.len();
    let z = A::splat(T::zero());
    // the composite chain: F_k = Ic_k S_k and M_kk, for k = n..1 (the serial part)
    let mut ic = Composite::<A>::of(&joints[n - 1].dh.body);
    for k in (0..n).rev() {
        let joint = &joints[k];
        let [hx, hy, _] = ic.h;
        let w = match joint.kind {
            JointKind::Revolute => [-hy, hx, z, ic.i[4], ic.i[5], ic.i[2]],
            JointKind::Prismatic => [z, z, ic.m, hy, -hx, z],
        };
        m[k * ld + k] = project(joint.kind, &w) + A::splat(joint.armature);
        wrenches[6 * k..6 * k + 6].copy_from_slice(&w);
        if k > 0 {
            ic.up(&joint.dh, (cos[k], sin[k]), dd[k]);
            ic.add::<T>(&Composite::of(&joints[k - 1].dh.body));
        }
    }
    // the columns carried one link down at a time, all columns of a level through the same
    // transform (independent of each other): M_jc = S_jᵀ F_c in link j's frame (kept by
    // column; by component, six rows of n, it was 7 % slower)
    for j in (0..n.saturating_sub(1)).rev() {
        let (dh, ct, st, d) = (&joints[j + 1].dh, cos[j + 1], sin[j + 1], dd[j + 1]);
        let kind = joints[j].kind;
        for c in j + 1..n {
            let w: &mut [A; 6] = (&mut wrenches[6 * c..6 * c + 6])
                .try_into()
                .expect("six entries");
            wrench_up(w, dh, (ct, st), d);
            let mjc = project(kind, w);
            m[c * ld + j] = mjc;
            m[j * ld + c] = mjc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::dh_steps::tests::models_with_random_chains;
    use crate::rng::SplitMix64;

    /// The DH-frame CRBA against the base-axes CRBA (an independent formulation: poses in
    /// base axes, composite inertias at the base origin, `M_ij = J_jᵀ Ic_i J_i`).
    #[test]
    fn dh_frames_give_the_mass_matrix_of_the_base_axes_algorithm() {
        let mut rng = SplitMix64::new(7);
        let (models, built_in) = models_with_random_chains(&mut rng, 300);
        let mut with_dh = 0;
        for (index, model) in models.iter().enumerate() {
            let mut ws = Workspace::new(model);
            let dh = model.joints().iter().all(|j| j.dh.valid);
            with_dh += usize::from(dh);
            assert!(dh || index >= built_in, "{}: no DH frames", model.name());
            for _ in 0..5 {
                let q: alloc::vec::Vec<f64> =
                    (0..model.dof()).map(|_| rng.uniform(-3.0, 3.0)).collect();
                let fast = crba(model, &mut ws, &q).unwrap().clone();
                crba_unchecked(model, &mut ws.kin, &mut ws.jac, &mut ws.crba, &q);
                let reference = &ws.crba.mass_matrix;
                let err = (&fast - reference).amax() / (1.0 + reference.amax());
                assert!(
                    err <= 1e-12,
                    "{} ({} joints): {err:e}",
                    model.name(),
                    model.dof()
                );
            }
        }
        assert!(
            with_dh >= models.len() * 9 / 10,
            "{with_dh} of {} with DH frames",
            models.len()
        );
    }
}
