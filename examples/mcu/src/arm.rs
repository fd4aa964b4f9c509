//! The computation the firmware runs — shared, word for word, with the host reference
//! (`crates/limbkin-core/examples/mcu_reference.rs` includes this file), so the numbers
//! printed on the Cortex-M4 (f32, fixed-capacity storage, no allocator) can be compared
//! with the same code on the host (f64, heap storage).
//!
//! The arm: the PUMA 560 in standard DH with Armstrong, Khatib & Burdick's (1986) link
//! masses, centres of mass and inertias as tabulated by Corke (Robotics Toolbox
//! `mdl_puma560`), built at start-up from `static` tables.

use core::fmt::Write;
use limbkin_core::algo::{
    aba::aba,
    crba::crba,
    jacobian::frame_jacobian,
    kinematics::frame_placement,
    rnea::{gravity_torques, rnea},
};
use limbkin_core::control::ik::{IkConfig, IkSolver};
use limbkin_core::control::inverse::InverseMethod;
use limbkin_core::control::resolved_rate::{RateTarget, ResolvedRate};
use limbkin_core::storage::VectorBuf;
use limbkin_core::{
    DhConvention, DhJoint, Error, Inertia, JointKind, Model, Motion, Real, Reference, Storage,
    Workspace,
};
use nalgebra::{Matrix3, Vector3};

const H: f64 = core::f64::consts::FRAC_PI_2;

/// PUMA 560 standard DH rows `[a, α, d, θ]` (Corke, `mdl_puma560`).
pub static PUMA560_DH: [[f64; 4]; 6] = [
    [0.0, H, 0.0, 0.0],
    [0.4318, 0.0, 0.0, 0.0],
    [0.0203, -H, 0.15005, 0.0],
    [0.0, H, 0.4318, 0.0],
    [0.0, -H, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0],
];
/// Link masses (kg).
pub static PUMA560_MASS: [f64; 6] = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09];
/// Centres of mass in the DH link frames (m).
pub static PUMA560_COM: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [-0.3638, 0.006, 0.2275],
    [-0.0203, -0.0141, 0.070],
    [0.0, 0.019, 0.0],
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 0.032],
];
/// Principal moments about the centres of mass (kg m²).
pub static PUMA560_INERTIA: [[f64; 3]; 6] = [
    [0.0, 0.35, 0.0],
    [0.13, 0.524, 0.539],
    [0.066, 0.086, 0.0125],
    [0.0018, 0.0013, 0.0018],
    [0.0003, 0.0004, 0.0003],
    [0.00015, 0.00015, 0.00004],
];

/// The fixed states the firmware evaluates.
pub static Q: [f64; 6] = [0.1, -0.6, 0.9, 0.3, -0.5, 0.7];
/// Joint velocities.
pub static QD: [f64; 6] = [0.4, -0.3, 0.2, 0.5, -0.1, 0.3];
/// Joint accelerations.
pub static QDD: [f64; 6] = [1.0, 0.5, -0.5, 0.2, 0.3, -0.4];

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The PUMA 560 in scalar `T` and storage `S` (no allocation with [`limbkin_core::Fixed`]).
pub fn puma560<T: Real, S: Storage>() -> Result<Model<T, S>, Error> {
    let rows: [DhJoint<T>; 6] = core::array::from_fn(|k| {
        let [a, alpha, d, theta] = PUMA560_DH[k];
        let [x, y, z] = PUMA560_COM[k];
        let [ixx, iyy, izz] = PUMA560_INERTIA[k];
        DhJoint::from_row(JointKind::Revolute, [c(a), c(alpha), c(d), c(theta)]).with_inertia(
            Inertia::new(
                c(PUMA560_MASS[k]),
                Vector3::new(c(x), c(y), c(z)),
                Matrix3::from_diagonal(&Vector3::new(c(ixx), c(iyy), c(izz))),
            ),
        )
    });
    Model::from_dh_in(&rows, DhConvention::Standard, None, None)
}

fn line<T: Real>(out: &mut impl Write, name: &str, values: impl IntoIterator<Item = T>) {
    let _ = write!(out, "{name}:");
    for v in values {
        let wide: f64 = nalgebra::convert_unchecked(v);
        let _ = write!(out, " {wide:e}");
    }
    let _ = writeln!(out);
}

/// Runs every algorithm at the fixed states and writes one line per result,
/// `name: v1 v2 …`, into `out`.
pub fn run<T: Real, S: Storage>(out: &mut impl Write) -> Result<(), Error> {
    let model: Model<T, S> = puma560()?;
    let mut ws = Workspace::new(&model);
    let (q, qd, qdd): ([T; 6], [T; 6], [T; 6]) = (Q.map(c), QD.map(c), QDD.map(c));
    let tip = frame_placement(&model, &mut ws, &q, model.tip())?;
    line(out, "fk_rotation", tip.rotation.transpose().iter().copied());
    line(out, "fk_translation", tip.translation.iter().copied());
    let j = frame_jacobian(
        &model,
        &mut ws,
        &q,
        model.tip(),
        Reference::LocalWorldAligned,
    )?;
    // row-major
    line(
        out,
        "jacobian_lwa",
        (0..6).flat_map(|r| (0..6).map(move |k| j[(r, k)])),
    );
    line(
        out,
        "gravity",
        gravity_torques(&model, &mut ws, &q)?
            .as_slice()
            .iter()
            .copied(),
    );
    line(
        out,
        "rnea",
        rnea(&model, &mut ws, &q, &qd, &qdd, &[])?
            .as_slice()
            .iter()
            .copied(),
    );
    line(out, "mass_matrix_diagonal", {
        let m = crba(&model, &mut ws, &q)?;
        let d: [T; 6] = core::array::from_fn(|k| m[(k, k)]);
        d
    });
    let tau: [T; 6] = core::array::from_fn(|k| c(0.5 * k as f64));
    line(
        out,
        "aba",
        aba(&model, &mut ws, &q, &qd, &tau, &[])?
            .as_slice()
            .iter()
            .copied(),
    );
    // a resolved-rate step towards a pose 2 cm away, with adaptive damping
    let mut rr = ResolvedRate::new(
        &model,
        InverseMethod::Adaptive {
            threshold: c(0.05),
            max_damping: c(0.05),
        },
        c(1.0),
    );
    let mut goal = tip;
    goal.translation += Vector3::new(c(0.02), c(-0.01), c(0.01));
    let twist = Motion::new(Vector3::new(c(0.1), c(0.0), c(0.0)), Vector3::zeros());
    let mut step = [T::zero(); 6];
    let report = rr.step(
        &model,
        &mut ws,
        &q,
        model.tip(),
        &RateTarget::Pose { pose: goal, twist },
        &mut step,
    )?;
    line(out, "resolved_rate_qd", step);
    line(out, "resolved_rate_scale", [report.scale]);
    // IK back to the fixed configuration's pose from a nearby start
    let config = IkConfig {
        tol_position: c(1e-5),
        tol_orientation: c(1e-4),
        restarts: 5,
        ..IkConfig::default()
    };
    let mut ik = IkSolver::new(&model, config);
    let start: [T; 6] = core::array::from_fn(|k| q[k] + c(0.05));
    let mut q_ik = [T::zero(); 6];
    let r = ik.solve(&model, &tip, model.tip(), &start, &mut q_ik)?;
    let converged: T = if r.converged { T::one() } else { T::zero() };
    line(out, "ik_converged", [converged]);
    Ok(())
}
