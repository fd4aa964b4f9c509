//! No algorithm allocates once a model and its workspace exist (counting allocator), in
//! heap storage and in fixed-capacity storage; building a fixed-capacity model and
//! workspace does not allocate either.
#![allow(unsafe_code)] // a global allocator is unsafe by nature

use crate::common::{panda, Rng};
use limbkin_core::algo::aba::{aba, forward_dynamics, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::{coriolis_matrix, lagrange_torques};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::energy::{kinetic_energy, kinetic_energy_per_body, potential_energy};
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::algo::jacobian::{
    analytic_jacobian, frame_jacobian, frame_jacobian_time_variation, frame_velocity,
    joint_jacobians,
};
use limbkin_core::algo::kinematics::{
    forward_kinematics, forward_kinematics_all_frames, frame_placement, update_frame_placements,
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
    let model = model.clone();
    let mut ws = Workspace::new(&model);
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
    let count = allocations_in(|| {
        for _ in 0..10 {
            forward_kinematics(&model, &mut ws, &q).unwrap();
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
            }
            analytic_jacobian(&model, &mut ws, &q, model.tip()).unwrap();
            let f = [ExternalWrench::new(
                model.tip(),
                Force::new(qd_vec3(&qd), qd_vec3(&q)),
                Reference::LocalWorldAligned,
            )];
            rnea(&model, &mut ws, &q, &qd, &qd, &f).unwrap();
            gravity_torques(&model, &mut ws, &q).unwrap();
            nonlinear_effects(&model, &mut ws, &q, &qd).unwrap();
            static_torques(&model, &mut ws, &q, &f).unwrap();
            joint_reaction_wrenches(&model, &ws, Reference::World, &mut wrenches).unwrap();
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
            // error paths with a fixed message do not allocate either
            assert!(forward_kinematics(&model, &mut ws, &q[..3]).is_err());
        }
    });
    assert_eq!(count, 0, "algorithms allocated {count} times");
}

fn qd_vec3(x: &[f64]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(x[0], x[1], x[2])
}
