//! No algorithm allocates once a model and its workspace exist (counting allocator), in
//! heap storage and in fixed-capacity storage; building a fixed-capacity model and
//! workspace does not allocate either.
#![allow(unsafe_code)] // a global allocator is unsafe by nature

use crate::common::{panda, Rng};
use limbkin_core::algo::aba::{aba, forward_dynamics, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::{coriolis_matrix, lagrange_torques};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::dynamics_batch::{
    gravity_torques_batch, mass_matrix_batch, nonlinear_effects_batch, rnea_batch,
};
use limbkin_core::algo::energy::{kinetic_energy, kinetic_energy_per_body, potential_energy};
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::algo::jacobian::{
    analytic_jacobian, frame_jacobian, frame_jacobian_row_major, frame_jacobian_time_variation,
    frame_velocity, joint_jacobians,
};
use limbkin_core::algo::kinematics::{
    forward_kinematics, forward_kinematics_all_frames, frame_placement, update_frame_placements,
};
use limbkin_core::algo::kinematics_batch::{
    frame_jacobians_row_major, frame_placements, frame_poses_and_jacobians,
};
use limbkin_core::algo::passive::passive_torques;
use limbkin_core::algo::rnea::{
    gravity_torques, joint_reaction_wrenches, nonlinear_effects, rnea, static_torques,
};
use limbkin_core::algo::simulate::{simulate, Integrator, Trajectory};
use limbkin_core::{
    DhConvention, DhJoint, Fixed, Force, Heap, JointKind, Model, Reference, Storage, Workspace,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts allocations made by the current thread while `COUNTING` is set (other test
/// threads do not disturb the count).
struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations_in(f: impl FnOnce()) -> usize {
    ALLOCATIONS.with(|a| a.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn the_counter_sees_allocations() {
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 16]))) >= 1);
}

#[test]
fn no_algorithm_allocates_on_a_seven_joint_model() {
    let model = panda();
    assert_eq!(model.dof(), 7);
    every_algorithm_allocates_nothing::<Heap>(&model);
}

#[test]
fn no_algorithm_allocates_in_fixed_capacity_storage() {
    let model = panda().to_storage::<Fixed<7, 16>>().unwrap();
    every_algorithm_allocates_nothing(&model);
}

#[test]
fn building_a_fixed_capacity_model_and_workspace_does_not_allocate() {
    // the PUMA 560 (Corke's standard DH) as a static table
    static PUMA560: [[f64; 4]; 6] = [
        [0.0, core::f64::consts::FRAC_PI_2, 0.0, 0.0],
        [0.4318, 0.0, 0.0, 0.0],
        [0.0203, -core::f64::consts::FRAC_PI_2, 0.15005, 0.0],
        [0.0, core::f64::consts::FRAC_PI_2, 0.4318, 0.0],
        [0.0, -core::f64::consts::FRAC_PI_2, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
    ];
    let count = allocations_in(|| {
        let rows: [DhJoint<f64>; 6] =
            core::array::from_fn(|k| DhJoint::from_row(JointKind::Revolute, PUMA560[k]));
        let model =
            Model::<f64, Fixed<6, 10>>::from_dh_in(&rows, DhConvention::Standard, None, None)
                .unwrap();
        let mut ws = Workspace::new(&model);
        limbkin_core::algo::rnea::gravity_torques(&model, &mut ws, &[0.1; 6]).unwrap();
        // unknown names and capacity errors are reported without allocating too
        assert!(model.frame_id("lnk3").is_err());
        let seven: [DhJoint<f64>; 7] =
            core::array::from_fn(|k| DhJoint::from_row(JointKind::Revolute, PUMA560[k % 6]));
        assert!(
            Model::<f64, Fixed<6, 10>>::from_dh_in(&seven, DhConvention::Standard, None, None)
                .is_err()
        );
    });
    assert_eq!(count, 0, "building allocated {count} times");
}

fn every_algorithm_allocates_nothing<S: Storage>(model: &Model<f64, S>) {
    use limbkin_core::analysis::scan::{singularity_scan, ScanConfig, SingularityScanner};
    use limbkin_core::analysis::singularity::{singularity, JacobianSvd};
    use limbkin_core::analysis::statics::{force_capacity, wrench_from_torques, wrench_torques};
    use limbkin_core::analysis::task::Task;
    use limbkin_core::control::ik::{IkConfig, IkSolver};
    use limbkin_core::control::inverse::{joint_velocities, InverseMethod, InverseOptions};
    use limbkin_core::control::path::{Curve, Path, Profile};
    use limbkin_core::control::resolved_rate::{
        follow_path, path_samples, PathRecord, RateTarget, ResolvedRate,
    };
    use nalgebra::Vector3;
    let model = model.clone();
    let mut ws = Workspace::new(&model);
    // the solvers own their scratch: made before counting
    let mut svd = JacobianSvd::new(&model);
    let mut rr = ResolvedRate::new(
        &model,
        InverseMethod::Adaptive {
            threshold: 0.05,
            max_damping: 0.05,
        },
        1.0,
    );
    let mut ik = IkSolver::new(
        &model,
        IkConfig {
            restarts: 2,
            ..IkConfig::default()
        },
    );
    let mut scanner = SingularityScanner::new(&model);
    let points = [
        Vector3::new(0.3, 0.1, 0.5),
        Vector3::new(0.3, -0.1, 0.5),
        Vector3::new(0.4, -0.1, 0.4),
    ];
    let path = Path::new(
        Curve::Waypoints(&points),
        0.5,
        Profile::Trapezoidal { acceleration: 2.0 },
    )
    .unwrap();
    let samples = path_samples(&path, 0.01).unwrap();
    let mut rec: Vec<Vec<f64>> = [1, 7, 7, 3, 3, 1, 1, 1, 1]
        .iter()
        .map(|w| vec![0.0; w * samples])
        .collect();
    let (mut scan_q, mut scan_sigma) = (vec![0.0; 7 * 4], vec![0.0; 4]);
    let (mut qd7, mut q_ik, mut wrench6) = ([0.0; 7], [0.0; 7], [0.0; 6]);
    let mut rng = Rng::new(5);
    let (q, qd) = (rng.configuration(&panda()), rng.vector(7, 1.0));
    let frame = model.frame_id("panda_link4").unwrap();
    const STEPS: usize = 20;
    let (mut wrenches, mut per_body) = (vec![Force::zero(); 7], vec![0.0; 7]);
    let (mut t, mut tq, mut tqd, mut tqdd, mut ttau) = (
        vec![0.0; STEPS + 1],
        vec![0.0; 7 * (STEPS + 1)],
        vec![0.0; 7 * (STEPS + 1)],
        vec![0.0; 7 * (STEPS + 1)],
        vec![0.0; 7 * (STEPS + 1)],
    );
    // nine states: two groups of four for the batch kernel and one state by itself
    let qs: Vec<f64> = (0..9)
        .flat_map(|k| q.iter().map(move |x| x * (1.0 - 0.1 * k as f64)))
        .collect();
    let (mut batch_poses, mut batch_jacs, mut rows) =
        (vec![0.0; 16 * 9], vec![0.0; 42 * 9], [0.0; 42]);
    let (mut batch_taus, mut batch_mass) = (vec![0.0; 7 * 9], vec![0.0; 49 * 9]);
    let count = allocations_in(|| {
        for _ in 0..10 {
            forward_kinematics(&model, &mut ws, &q).unwrap();
            rnea_batch(&model, &mut ws, &qs, &qs, &qs, &mut batch_taus).unwrap();
            nonlinear_effects_batch(&model, &mut ws, &qs, &qs, &mut batch_taus).unwrap();
            gravity_torques_batch(&model, &mut ws, &qs, &mut batch_taus).unwrap();
            mass_matrix_batch(&model, &mut ws, &qs, &mut batch_mass).unwrap();
            update_frame_placements(&model, &mut ws).unwrap();
            forward_kinematics_all_frames(&model, &mut ws, &q).unwrap();
            frame_placement(&model, &mut ws, &q, frame).unwrap();
            joint_jacobians(&model, &mut ws, &q).unwrap();
            for r in [
                Reference::Local,
                Reference::World,
                Reference::LocalWorldAligned,
            ] {
                frame_jacobian(&model, &mut ws, &q, model.tip(), r).unwrap();
                frame_jacobian(&model, &mut ws, &q, frame, r).unwrap();
                frame_jacobian_time_variation(&model, &mut ws, &q, &qd, model.tip(), r).unwrap();
                frame_velocity(&model, &mut ws, &q, &qd, frame, r).unwrap();
                frame_jacobian_row_major(&model, &mut ws, &q, model.tip(), r, &mut rows).unwrap();
                frame_poses_and_jacobians(
                    &model,
                    &mut ws,
                    &qs,
                    model.tip(),
                    r,
                    &mut batch_poses,
                    &mut batch_jacs,
                )
                .unwrap();
                frame_jacobians_row_major(&model, &mut ws, &qs, model.tip(), r, &mut batch_jacs)
                    .unwrap();
            }
            frame_placements(&model, &mut ws, &qs, frame, &mut batch_poses).unwrap();
            analytic_jacobian(&model, &mut ws, &q, model.tip()).unwrap();
            let f = [ExternalWrench::new(
                model.tip(),
                Force::new(qd_vec3(&qd), qd_vec3(&q)),
                Reference::LocalWorldAligned,
            )];
            rnea(&model, &mut ws, &q, &qd, &qd, &f).unwrap();
            rnea(&model, &mut ws, &q, &qd, &qd, &[]).unwrap();
            gravity_torques(&model, &mut ws, &q).unwrap();
            nonlinear_effects(&model, &mut ws, &q, &qd).unwrap();
            static_torques(&model, &mut ws, &q, &f).unwrap();
            joint_reaction_wrenches(
                &model,
                &mut ws,
                &q,
                &qd,
                &qd,
                &f,
                Reference::World,
                &mut wrenches,
            )
            .unwrap();
            crba(&model, &mut ws, &q).unwrap();
            minv(&model, &mut ws, &q).unwrap();
            minv_cholesky(&model, &mut ws, &q).unwrap();
            coriolis_matrix(&model, &mut ws, &q, &qd).unwrap();
            lagrange_torques(&model, &mut ws, &q, &qd, &qd).unwrap();
            aba(&model, &mut ws, &q, &qd, &qd, &f).unwrap();
            forward_dynamics(&model, &mut ws, &q, &qd, &qd, &f).unwrap();
            kinetic_energy(&model, &mut ws, &q, &qd).unwrap();
            kinetic_energy_per_body(&model, &mut ws, &q, &qd, &mut per_body).unwrap();
            potential_energy(&model, &mut ws, &q).unwrap();
            passive_torques(&model, &q, &qd, &mut per_body).unwrap();
            let out = Trajectory {
                t: &mut t,
                q: &mut tq,
                qd: &mut tqd,
                qdd: &mut tqdd,
                tau: &mut ttau,
            };
            let zero = |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
                tau.fill(0.0);
                Ok(())
            };
            simulate(
                &model,
                &mut ws,
                &q,
                &qd,
                1e-3,
                STEPS,
                Integrator::Rk4,
                zero,
                out,
            )
            .unwrap();
            // the Jacobian put to work
            for task in [
                Task::FULL,
                Task::LINEAR,
                Task::from_rows(&[0, 1, 5]).unwrap(),
            ] {
                singularity(
                    &model,
                    &mut ws,
                    &mut svd,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &task,
                    None,
                )
                .unwrap();
            }
            for method in [
                InverseMethod::Pinv { rcond: None },
                InverseMethod::Dls { damping: 0.1 },
                InverseMethod::Adaptive {
                    threshold: 0.1,
                    max_damping: 0.1,
                },
            ] {
                let options = InverseOptions {
                    weights: Some(&[1.0, 2.0, 1.0, 2.0, 1.0, 2.0, 1.0]),
                    null_velocity: Some(&qd),
                };
                joint_velocities(
                    &model,
                    &mut ws,
                    &mut svd,
                    &q,
                    model.tip(),
                    Reference::LocalWorldAligned,
                    &Task::FULL,
                    &[0.1, 0.0, 0.2, 0.0, 0.1, 0.0],
                    &method,
                    options,
                    &mut qd7,
                )
                .unwrap();
            }
            let target = RateTarget::Position {
                position: Vector3::new(0.3, 0.1, 0.5),
                velocity: Vector3::new(0.0, 0.1, 0.0),
            };
            rr.step(&model, &mut ws, &q, model.tip(), &target, &mut qd7)
                .unwrap();
            let [t, rq, rqd, xd, x, e, smin, man, scale] = &mut rec[..] else {
                unreachable!()
            };
            let record = PathRecord {
                t,
                q: rq,
                qd: rqd,
                x_desired: xd,
                x,
                error: e,
                sigma_min: smin,
                manipulability: man,
                scale,
            };
            follow_path(
                &model,
                &mut ws,
                &mut rr,
                &q,
                &path,
                0.01,
                model.tip(),
                record,
            )
            .unwrap();
            let goal =
                limbkin_core::algo::kinematics::frame_placement(&model, &mut ws, &qd, model.tip())
                    .unwrap();
            ik.solve(&model, &goal, model.tip(), &q, &mut q_ik).unwrap();
            let config = ScanConfig {
                samples: 50,
                threshold: 1e-3,
                joints: None,
                seed: 3,
                refine: true,
                dedup_tol: 1e-3,
                frame: model.tip(),
                reference: Reference::LocalWorldAligned,
                task: Task::FULL,
            };
            singularity_scan(
                &model,
                &mut ws,
                &mut scanner,
                &q,
                &config,
                &mut scan_q,
                &mut scan_sigma,
            )
            .unwrap();
            let w = Force::new(Vector3::new(1.0, 2.0, 3.0), Vector3::zeros());
            wrench_torques(
                &model,
                &mut ws,
                &q,
                model.tip(),
                Reference::Local,
                &w,
                true,
                &mut per_body,
            )
            .unwrap();
            wrench_from_torques(
                &model,
                &mut ws,
                &mut svd,
                &q,
                model.tip(),
                Reference::LocalWorldAligned,
                &Task::FULL,
                &qd,
                &mut wrench6,
            )
            .unwrap();
            force_capacity(&model, &mut ws, &q, model.tip(), &Vector3::z(), true).unwrap();
            // error paths with a fixed message do not allocate either
            assert!(forward_kinematics(&model, &mut ws, &q[..3]).is_err());
        }
    });
    assert_eq!(count, 0, "algorithms allocated {count} times");
}

fn qd_vec3(x: &[f64]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(x[0], x[1], x[2])
}
