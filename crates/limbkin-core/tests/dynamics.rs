//! Dynamics checked algorithm against algorithm and against closed forms.

use crate::common::{test_models, Rng};
use limbkin_core::algo::aba::{aba, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::{coriolis_matrix, lagrange_torques};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::energy::{kinetic_energy, kinetic_energy_per_body, potential_energy};
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::algo::jacobian::frame_jacobian;
use limbkin_core::algo::rnea::{
    gravity_torques, joint_reaction_wrenches, nonlinear_effects, rnea, static_torques,
};
use limbkin_core::{Force, FrameId, Model, Reference, Workspace};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};

/// Exact algorithms agree to this (absolute, on O(1..100) numbers).
const EXACT: f64 = 1e-10;
const FD_STEP: f64 = 1e-6;
const STATES: usize = 100;

fn dv(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}

fn wrenches(model: &Model<f64>, rng: &mut Rng) -> Vec<ExternalWrench<f64>> {
    let mid = FrameId(
        model
            .frames()
            .iter()
            .position(|f| f.parent == model.dof() / 2 + 1)
            .unwrap(),
    );
    let w = |rng: &mut Rng| Force::from_vector(&Vector6::from_column_slice(&rng.vector(6, 5.0)));
    vec![
        ExternalWrench::new(model.tip(), w(rng), Reference::Local),
        ExternalWrench::new(mid, w(rng), Reference::LocalWorldAligned),
        ExternalWrench::new(model.tip(), w(rng), Reference::World),
    ]
}

#[test]
fn rnea_equals_mass_matrix_times_qdd_plus_nonlinear_effects() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(21);
        for _ in 0..STATES {
            let (q, qd, qdd) = (
                rng.configuration(&model),
                rng.vector(n, 2.0),
                rng.vector(n, 3.0),
            );
            let tau = rnea(&model, &mut ws, &q, &qd, &qdd, &[]).unwrap().clone();
            let m = crba(&model, &mut ws, &q).unwrap().clone();
            let h = nonlinear_effects(&model, &mut ws, &q, &qd).unwrap().clone();
            assert!((&m * dv(&qdd) + &h - &tau).amax() < EXACT, "{name}");
            assert_eq!(m, m.transpose(), "{name}: M exactly symmetric");
            // each column of M is rnea(q, 0, e_i) - rnea(q, 0, 0)
            let g = gravity_torques(&model, &mut ws, &q).unwrap().clone();
            for i in 0..n {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                let col = rnea(&model, &mut ws, &q, &vec![0.0; n], &e, &[]).unwrap() - &g;
                assert!((col - m.column(i)).amax() < EXACT, "{name}: column {i}");
            }
            assert!(
                m.clone().cholesky().is_some(),
                "{name}: M positive definite"
            );
        }
    }
}

#[test]
fn aba_inverts_rnea_with_and_without_external_wrenches() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(22);
        for k in 0..STATES {
            let (q, qd, tau) = (
                rng.configuration(&model),
                rng.vector(n, 2.0),
                rng.vector(n, 20.0),
            );
            let f = if k % 2 == 0 {
                wrenches(&model, &mut rng)
            } else {
                vec![]
            };
            let qdd = aba(&model, &mut ws, &q, &qd, &tau, &f).unwrap().clone();
            let back = rnea(&model, &mut ws, &q, &qd, qdd.as_slice(), &f).unwrap();
            assert!(
                (back - dv(&tau)).amax() < EXACT,
                "{name}: rnea(aba(tau)) != tau"
            );
        }
    }
}

#[test]
fn minv_by_aba_equals_minv_by_cholesky_and_inverts_m() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(23);
        for _ in 0..STATES {
            let q = rng.configuration(&model);
            let a = minv(&model, &mut ws, &q).unwrap().clone();
            let c = minv_cholesky(&model, &mut ws, &q).unwrap().clone();
            let m = crba(&model, &mut ws, &q).unwrap().clone();
            let scale = a.amax().max(1.0);
            assert!(
                (&a - &c).amax() < 1e-9 * scale,
                "{name}: {:e}",
                (&a - &c).amax()
            );
            assert!((&m * &a - DMatrix::identity(n, n)).amax() < 1e-9, "{name}");
            assert_eq!(a, a.transpose());
        }
    }
}

fn fd_mass_matrix_derivative(
    model: &Model<f64>,
    ws: &mut Workspace<f64>,
    q: &[f64],
    k: usize,
) -> DMatrix<f64> {
    let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
    qp[k] += FD_STEP;
    qm[k] -= FD_STEP;
    let mp = crba(model, ws, &qp).unwrap().clone();
    let mm = crba(model, ws, &qm).unwrap().clone();
    (mp - mm) / (2.0 * FD_STEP)
}

#[test]
fn coriolis_matrix_is_the_christoffel_form() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(24);
        for _ in 0..20 {
            let (q, qd) = (rng.configuration(&model), rng.vector(n, 2.0));
            let c = coriolis_matrix(&model, &mut ws, &q, &qd).unwrap().clone();
            // C q̇ = h - g
            let h = nonlinear_effects(&model, &mut ws, &q, &qd).unwrap().clone();
            let g = gravity_torques(&model, &mut ws, &q).unwrap().clone();
            assert!(
                (&c * dv(&qd) - (h - g)).amax() < EXACT,
                "{name}: C qd != h - g"
            );
            // Christoffel symbols from finite differences of M: C_ij = Σ_k ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk) q̇_k
            let dm: Vec<DMatrix<f64>> = (0..n)
                .map(|k| fd_mass_matrix_derivative(&model, &mut ws, &q, k))
                .collect();
            let mut christoffel = DMatrix::zeros(n, n);
            let mut m_dot = DMatrix::zeros(n, n);
            for k in 0..n {
                m_dot += &dm[k] * qd[k];
                for i in 0..n {
                    for j in 0..n {
                        christoffel[(i, j)] +=
                            0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k];
                    }
                }
            }
            assert!(
                (&c - &christoffel).amax() < 1e-6,
                "{name}: not Christoffel: {:e}",
                (&c - &christoffel).amax()
            );
            // Ṁ - 2C is skew-symmetric
            let s = &m_dot - &c * 2.0;
            assert!(
                (&s + s.transpose()).amax() < 1e-6,
                "{name}: Ṁ - 2C not skew"
            );
        }
    }
}

#[test]
fn euler_lagrange_form_equals_rnea() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(25);
        for _ in 0..STATES {
            let (q, qd, qdd) = (
                rng.configuration(&model),
                rng.vector(n, 2.0),
                rng.vector(n, 3.0),
            );
            let lag = lagrange_torques(&model, &mut ws, &q, &qd, &qdd)
                .unwrap()
                .clone();
            let tau = rnea(&model, &mut ws, &q, &qd, &qdd, &[]).unwrap();
            assert!((lag - tau).amax() < EXACT, "{name}");
        }
    }
}

#[test]
fn energies_and_power_balance() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(26);
        for _ in 0..STATES {
            let (q, qd, tau) = (
                rng.configuration(&model),
                rng.vector(n, 2.0),
                rng.vector(n, 10.0),
            );
            let m = crba(&model, &mut ws, &q).unwrap().clone();
            let t = kinetic_energy(&model, &mut ws, &q, &qd).unwrap();
            assert!(
                (t - 0.5 * dv(&qd).dot(&(&m * dv(&qd)))).abs() < EXACT,
                "{name}: T != ½ q̇ᵀMq̇"
            );
            let mut per_body = vec![0.0; n];
            let total = kinetic_energy_per_body(&model, &mut ws, &q, &qd, &mut per_body).unwrap();
            assert!((total - t).abs() < EXACT && (per_body.iter().sum::<f64>() - t).abs() < EXACT);
            // d(T + V)/dt = q̇ᵀ τ along the motion q̈ = FD(q, q̇, τ)
            let qdd = aba(&model, &mut ws, &q, &qd, &tau, &[]).unwrap().clone();
            let mut energy_at = |s: f64| {
                let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
                let qds: Vec<f64> = qd.iter().zip(qdd.iter()).map(|(a, b)| a + s * b).collect();
                kinetic_energy(&model, &mut ws, &qs, &qds).unwrap()
                    + potential_energy(&model, &mut ws, &qs).unwrap()
            };
            let de_dt = (energy_at(FD_STEP) - energy_at(-FD_STEP)) / (2.0 * FD_STEP);
            let power = dv(&qd).dot(&dv(&tau));
            assert!(
                (de_dt - power).abs() < 1e-6 * (1.0 + power.abs()),
                "{name}: dE/dt {de_dt} vs q̇ᵀτ {power}"
            );
        }
    }
}

#[test]
fn static_torques_are_gravity_minus_jacobian_transpose_wrench() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(27);
        for _ in 0..STATES {
            let q = rng.configuration(&model);
            let f = wrenches(&model, &mut rng);
            let mut expected = gravity_torques(&model, &mut ws, &q).unwrap().clone();
            for w in &f {
                // a wrench given in a reference works through the Jacobian in that reference
                let j = frame_jacobian(&model, &mut ws, &q, w.frame, w.reference).unwrap();
                expected -= j.transpose() * w.wrench.to_vector();
            }
            let tau = static_torques(&model, &mut ws, &q, &f).unwrap();
            assert!((tau - &expected).amax() < EXACT, "{name}");
            // and RNEA shifts by the same amount at any state
            let (qd, qdd) = (rng.vector(n, 1.0), rng.vector(n, 1.0));
            let free = rnea(&model, &mut ws, &q, &qd, &qdd, &[]).unwrap().clone();
            let loaded = rnea(&model, &mut ws, &q, &qd, &qdd, &f).unwrap();
            let g = gravity_torques(&model, &mut Workspace::new(&model), &q)
                .unwrap()
                .clone();
            assert!((loaded - free - (&expected - g)).amax() < EXACT);
        }
    }
}

#[test]
fn joint_reaction_wrenches_hold_the_weight_of_the_subtree() {
    for (name, model) in test_models() {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(28);
        let g = *model.gravity();
        for _ in 0..20 {
            let q = rng.configuration(&model);
            let zero = vec![0.0; n];
            let mut lwa = vec![Force::zero(); n];
            let lwa_ref = Reference::LocalWorldAligned;
            joint_reaction_wrenches(&model, &mut ws, &q, &zero, &zero, &[], lwa_ref, &mut lwa)
                .unwrap();
            let mut world = vec![Force::zero(); n];
            let world_ref = Reference::World;
            joint_reaction_wrenches(
                &model,
                &mut ws,
                &q,
                &zero,
                &zero,
                &[],
                world_ref,
                &mut world,
            )
            .unwrap();
            for i in 1..=n {
                // at rest the parent carries the subtree's weight: f = -m g, n = Σ m_j (c_j - p_i) × (-g)
                let p_i = ws.kin.o_m_i[i].translation;
                let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
                for j in i..=n {
                    let body = &model.joints()[j - 1].inertia;
                    let c = ws.kin.o_m_i[j].transform_point(&body.com);
                    force -= g * body.mass;
                    moment += (c - p_i).cross(&(-g * body.mass));
                }
                assert!(
                    (lwa[i - 1].linear - force).amax() < EXACT,
                    "{name}: joint {i} force"
                );
                assert!(
                    (lwa[i - 1].angular - moment).amax() < EXACT,
                    "{name}: joint {i} moment"
                );
                let shifted = world[i - 1].angular - p_i.cross(&world[i - 1].linear);
                assert!(
                    (shifted - moment).amax() < EXACT,
                    "{name}: WORLD vs LWA moment"
                );
            }
        }
    }
}

#[test]
fn forward_dynamics_adds_the_passive_joint_forces() {
    use limbkin_core::algo::aba::forward_dynamics;
    use limbkin_core::algo::passive::passive_torques;
    let model = crate::common::ur5(); // the URDF gives damping 0.1 on the first three joints
    assert_eq!(model.joints()[0].damping, 0.1);
    assert_eq!(model.joints()[5].damping, 0.0);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(29);
    for _ in 0..20 {
        let (q, qd, tau) = (
            rng.configuration(&model),
            rng.vector(6, 2.0),
            rng.vector(6, 10.0),
        );
        let mut passive = vec![0.0; 6];
        passive_torques(&model, &q, &qd, &mut passive).unwrap();
        assert!((passive[0] + 0.1 * qd[0]).abs() < 1e-15);
        let total: Vec<f64> = tau.iter().zip(&passive).map(|(a, b)| a + b).collect();
        let expected = aba(&model, &mut ws, &q, &qd, &total, &[]).unwrap().clone();
        let got = forward_dynamics(&model, &mut ws, &q, &qd, &tau, &[]).unwrap();
        assert!((got - expected).amax() < EXACT);
    }
}

/// A 40-joint chain (more than the 32 the design must support), mixed joint kinds and axes.
fn long_chain() -> Model<f64> {
    use limbkin_core::spatial::rotation::rpy_to_matrix;
    use limbkin_core::{ChainBuilder, Inertia, JointKind, SE3};
    let mut rng = Rng::new(40);
    let mut b = ChainBuilder::new();
    for k in 0..40 {
        let placement = SE3::new(
            rpy_to_matrix(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            ),
            Vector3::new(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.1),
        );
        let axis = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let kind = if k % 5 == 3 {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let inertia = Inertia::new(
            0.5,
            Vector3::new(0.02, 0.0, 0.05),
            nalgebra::Matrix3::from_diagonal(&Vector3::new(0.01, 0.012, 0.008)),
        );
        b = b
            .joint(&format!("j{k}"), kind, placement, axis)
            .body(&format!("l{k}"), inertia);
    }
    b.build().unwrap()
}

#[test]
fn a_forty_joint_chain_works_end_to_end() {
    let model = long_chain();
    assert_eq!(model.dof(), 40);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(41);
    let (q, qd, tau) = (
        rng.vector(40, 1.0),
        rng.vector(40, 1.0),
        rng.vector(40, 1.0),
    );
    let qdd = aba(&model, &mut ws, &q, &qd, &tau, &[]).unwrap().clone();
    let back = rnea(&model, &mut ws, &q, &qd, qdd.as_slice(), &[]).unwrap();
    assert!((back - dv(&tau)).amax() < 1e-8);
    let a = minv(&model, &mut ws, &q).unwrap().clone();
    let m = crba(&model, &mut ws, &q).unwrap().clone();
    assert!((&m * &a - DMatrix::identity(40, 40)).amax() < 1e-8);
    // the tip Jacobian against finite differences of the tip position
    let j = frame_jacobian(
        &model,
        &mut ws,
        &q,
        model.tip(),
        Reference::LocalWorldAligned,
    )
    .unwrap()
    .clone();
    for i in 0..40 {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[i] += FD_STEP;
        qm[i] -= FD_STEP;
        let pp = limbkin_core::algo::kinematics::frame_placement(&model, &mut ws, &qp, model.tip())
            .unwrap()
            .translation;
        let pm = limbkin_core::algo::kinematics::frame_placement(&model, &mut ws, &qm, model.tip())
            .unwrap()
            .translation;
        let fd = (pp - pm) / (2.0 * FD_STEP);
        assert!((fd - j.fixed_view::<3, 1>(0, i)).amax() < 1e-7);
    }
}
