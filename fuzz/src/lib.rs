//! Shared pieces of the limbkin-core fuzz targets: awkward numbers ([`Num`]), a fuzzed
//! state ([`State`]) and [`exercise`], which runs every public algorithm once on a model
//! and checks the contract: `Ok` or a typed `Err`, never a panic, a model that passes its
//! own `check_consistency`, and — when every input is finite and moderate — no NaN/inf in
//! what an `Ok` returns.

use arbitrary::{Arbitrary, Result as AResult, Unstructured};
use limbkin_core::algo::{
    aba, cholesky, coriolis, crba, energy,
    external::ExternalWrench,
    jacobian, kinematics, passive, rnea,
    simulate::{simulate, Integrator, Trajectory},
};
use limbkin_core::analysis::{scan, singularity, statics, task::Task};
use limbkin_core::control::{ik, inverse, resolved_rate};
use limbkin_core::{Error, Force, FrameId, Model, Reference, Workspace, SE3};
use nalgebra::Vector3;

/// Inputs at most this large (and 0 or at least 1/`MODERATE`) are "moderate": on them
/// every algorithm's `Ok` output must be finite.
pub const MODERATE: f64 = 1e6;

/// A number chosen to hurt: NaN, ±inf, ±1e300, `f64::MAX`, subnormals, ±0, raw bit
/// patterns, or (most often) a moderate value `k / 256`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl<'a> Arbitrary<'a> for Num {
    fn arbitrary(u: &mut Unstructured<'a>) -> AResult<Self> {
        let tag: u8 = u.arbitrary()?;
        let x = match tag {
            0 => 0.0,
            1 => -0.0,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => 1e300,
            6 => -1e300,
            7 => f64::MAX,
            8 => f64::MIN_POSITIVE / 3.0, // subnormal
            9 => 5e-324,                  // smallest subnormal
            10 => 1e-300,
            11 => f64::EPSILON,
            12 => core::f64::consts::FRAC_PI_2,
            13..=31 => f64::from_bits(u.arbitrary()?),
            _ => f64::from(u.arbitrary::<i16>()?) / 256.0,
        };
        Ok(Num(x))
    }
}

/// `x` is 0 or has a magnitude in `[1/MODERATE, MODERATE]`.
pub fn moderate(x: f64) -> bool {
    x == 0.0 || (x.abs() <= MODERATE && x.abs() >= 1.0 / MODERATE)
}

/// All of `xs` are [`moderate`].
pub fn all_moderate<'a>(xs: impl IntoIterator<Item = &'a Num>) -> bool {
    xs.into_iter().all(|n| moderate(n.0))
}

/// A fuzzed state and the choices the algorithms take besides it.
#[derive(Arbitrary, Debug)]
pub struct State {
    q: Vec<Num>,
    qd: Vec<Num>,
    qdd: Vec<Num>,
    tau: Vec<Num>,
    /// `0xff`: pass the vectors with their own (probably wrong) length.
    exact_length: u8,
    /// A frame index, modulo the number of frames plus one (the extra one is invalid).
    frame: u8,
    reference: u8,
    wrench: [Num; 6],
    /// Bit mask of the task rows (0: an invalid, empty task).
    task_rows: u8,
    ik_iterations: u8,
    ik_restarts: u8,
    ik_seed: u64,
    method: u8,
    method_param: [Num; 2],
    dt: Num,
    steps: u8,
}

impl State {
    fn fit(&self, v: &[Num], n: usize) -> Vec<f64> {
        if self.exact_length == 0xff {
            return v.iter().map(|x| x.0).collect();
        }
        (0..n)
            .map(|i| if v.is_empty() { 0.0 } else { v[i % v.len()].0 })
            .collect()
    }

    /// Every number of the state is [`moderate`].
    pub fn moderate(&self) -> bool {
        [&self.q, &self.qd, &self.qdd, &self.tau]
            .into_iter()
            .all(|v| all_moderate(v.iter()))
            && all_moderate(&self.wrench)
            && all_moderate(&self.method_param)
            && moderate(self.dt.0)
    }
}

/// Checks that an `Ok` output is finite when the inputs were moderate.
struct Oracle {
    strict: bool,
}

impl Oracle {
    fn finite<'a>(&self, what: &str, xs: impl IntoIterator<Item = &'a f64>) {
        if !self.strict {
            return;
        }
        if let Some(x) = xs.into_iter().find(|x| !x.is_finite()) {
            panic!("{what} returned Ok with a non-finite value ({x}) for finite, moderate input");
        }
    }

    /// An `Err` must be printable; an `Ok` is handed on.
    fn ok<T>(&self, r: limbkin_core::Result<T>) -> Option<T> {
        match r {
            Ok(x) => Some(x),
            Err(e) => {
                let _ = e.to_string();
                None
            }
        }
    }
}

/// Findings tolerated while they were open, so that the fuzzer could look for anything
/// else. F1 (summed body inertias overflowing into a joint's), F2 (tip placement · tool
/// overflowing) and F3 (an axis below ~1e-154 normalized into a non-unit one) are fixed in
/// the builder, so none is tolerated now; their reproducers stay in `fuzz/regressions/`.
pub fn known_finding(_e: &Error) -> Option<&'static str> {
    None
}

/// Runs every algorithm of limbkin-core once on `model` at the state `s`. `inputs_moderate`:
/// the numbers the model was built from were all [`moderate`] (then, with a moderate state
/// too, `Ok` outputs must be finite).
pub fn exercise(model: &Model<f64>, s: &State, inputs_moderate: bool) {
    let o = Oracle {
        strict: inputs_moderate && s.moderate(),
    };
    // a model as built obeys the rules its own re-check applies to deserialized models
    if let Err(e) = model.clone().check_consistency() {
        // known findings are tolerated (only for non-moderate inputs) so that the fuzzer
        // can look for anything else
        if inputs_moderate || known_finding(&e).is_none() {
            panic!("a built model fails check_consistency: {e}");
        }
    }
    let n = model.dof();
    let (q, qd, qdd, tau) = (
        s.fit(&s.q, n),
        s.fit(&s.qd, n),
        s.fit(&s.qdd, n),
        s.fit(&s.tau, n),
    );
    let frame = FrameId(usize::from(s.frame) % (model.frames().len() + 1));
    let reference = [
        Reference::Local,
        Reference::World,
        Reference::LocalWorldAligned,
    ][usize::from(s.reference % 3)];
    let w = s.wrench.map(|x| x.0);
    let wrench = Force::new(
        Vector3::new(w[0], w[1], w[2]),
        Vector3::new(w[3], w[4], w[5]),
    );
    let f_ext = [ExternalWrench::new(frame, wrench, reference)];
    let rows: Vec<usize> = (0..8).filter(|r| s.task_rows & (1 << r) != 0).collect();
    let task = o.ok(Task::from_rows(&rows));
    let mut ws = Workspace::new(model);

    // kinematics and Jacobians
    if o.ok(kinematics::forward_kinematics(model, &mut ws, &q))
        .is_some()
    {
        let _ = o.ok(kinematics::update_frame_placements(model, &mut ws));
    }
    let _ = o.ok(kinematics::forward_kinematics_all_frames(
        model, &mut ws, &q,
    ));
    if let Some(m) = o.ok(kinematics::frame_placement(model, &mut ws, &q, frame)) {
        o.finite("frame_placement", m.to_homogeneous().iter());
    }
    let _ = o.ok(jacobian::joint_jacobians(model, &mut ws, &q));
    if let Some(j) = o.ok(jacobian::frame_jacobian(
        model, &mut ws, &q, frame, reference,
    )) {
        o.finite("frame_jacobian", j.iter());
    }
    let jd = jacobian::frame_jacobian_time_variation(model, &mut ws, &q, &qd, frame, reference);
    if let Some(j) = o.ok(jd) {
        o.finite("frame_jacobian_time_variation", j.iter());
    }
    if let Some(j) = o.ok(jacobian::analytic_jacobian(model, &mut ws, &q, frame)) {
        o.finite("analytic_jacobian", j.iter());
    }
    if let Some(v) = o.ok(jacobian::frame_velocity(
        model, &mut ws, &q, &qd, frame, reference,
    )) {
        o.finite("frame_velocity", v.to_vector().iter());
    }

    // dynamics
    if let Some(t) = o.ok(rnea::rnea(model, &mut ws, &q, &qd, &qdd, &f_ext)) {
        o.finite("rnea", t.iter());
        let mut out = vec![Force::zero(); n];
        if o.ok(rnea::joint_reaction_wrenches(
            model, &mut ws, &q, &qd, &qdd, &f_ext, reference, &mut out,
        ))
        .is_some()
        {
            o.finite(
                "joint_reaction_wrenches",
                out.iter().flat_map(|f| [&f.linear, &f.angular]).flatten(),
            );
        }
    }
    if let Some(t) = o.ok(rnea::gravity_torques(model, &mut ws, &q)) {
        o.finite("gravity_torques", t.iter());
    }
    if let Some(t) = o.ok(rnea::nonlinear_effects(model, &mut ws, &q, &qd)) {
        o.finite("nonlinear_effects", t.iter());
    }
    if let Some(t) = o.ok(rnea::static_torques(model, &mut ws, &q, &f_ext)) {
        o.finite("static_torques", t.iter());
    }
    if let Some(m) = o.ok(crba::crba(model, &mut ws, &q)) {
        o.finite("crba", m.iter());
    }
    if let Some(a) = o.ok(aba::aba(model, &mut ws, &q, &qd, &tau, &f_ext)) {
        o.finite("aba", a.iter());
    }
    if let Some(a) = o.ok(aba::forward_dynamics(model, &mut ws, &q, &qd, &tau, &[])) {
        o.finite("forward_dynamics", a.iter());
    }
    if let Some(m) = o.ok(aba::minv(model, &mut ws, &q)) {
        o.finite("minv", m.iter());
    }
    if let Some(m) = o.ok(cholesky::minv_cholesky(model, &mut ws, &q)) {
        o.finite("minv_cholesky", m.iter());
    }
    if let Some(c) = o.ok(coriolis::coriolis_matrix(model, &mut ws, &q, &qd)) {
        o.finite("coriolis_matrix", c.iter());
    }
    if let Some(t) = o.ok(coriolis::lagrange_torques(model, &mut ws, &q, &qd, &qdd)) {
        o.finite("lagrange_torques", t.iter());
    }
    if let Some(e) = o.ok(energy::kinetic_energy(model, &mut ws, &q, &qd)) {
        o.finite("kinetic_energy", [&e]);
    }
    let mut per_body = vec![0.0; n];
    if let Some(e) = o.ok(energy::kinetic_energy_per_body(
        model,
        &mut ws,
        &q,
        &qd,
        &mut per_body,
    )) {
        o.finite("kinetic_energy_per_body", per_body.iter().chain([&e]));
    }
    if let Some(e) = o.ok(energy::potential_energy(model, &mut ws, &q)) {
        o.finite("potential_energy", [&e]);
    }
    let mut out = vec![0.0; n];
    if o.ok(passive::passive_torques(model, &q, &qd, &mut out))
        .is_some()
    {
        o.finite("passive_torques", out.iter());
    }
    let steps = usize::from(s.steps % 4);
    let (k, zero) = (
        (steps + 1) * n,
        |_t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]| {
            tau.fill(0.0);
            Ok(())
        },
    );
    let (mut t, mut tq, mut tqd, mut tqdd, mut ttau) = (
        vec![0.0; steps + 1],
        vec![0.0; k],
        vec![0.0; k],
        vec![0.0; k],
        vec![0.0; k],
    );
    let integrator = if s.steps & 0x80 == 0 {
        Integrator::Rk4
    } else {
        Integrator::SemiImplicitEuler
    };
    let traj = Trajectory {
        t: &mut t,
        q: &mut tq,
        qd: &mut tqd,
        qdd: &mut tqdd,
        tau: &mut ttau,
    };
    if o.ok(simulate(
        model, &mut ws, &q, &qd, s.dt.0, steps, integrator, zero, traj,
    ))
    .is_some()
    {
        o.finite("simulate", tq.iter().chain(&tqd).chain(&tqdd));
    }

    // analysis
    let mut svd = singularity::JacobianSvd::new(model);
    if let Some(task) = &task {
        let tol = (s.method & 0x40 != 0).then_some(s.method_param[0].0);
        let info =
            singularity::singularity(model, &mut ws, &mut svd, &q, frame, reference, task, tol);
        if let Some(i) = o.ok(info) {
            o.finite(
                "singularity",
                [&i.sigma_max, &i.sigma_min, &i.manipulability],
            );
        }
        let mut w = vec![0.0; task.dim()];
        let r = statics::wrench_from_torques(
            model, &mut ws, &mut svd, &q, frame, reference, task, &tau, &mut w,
        );
        if o.ok(r).is_some() {
            o.finite("wrench_from_torques", w.iter());
        }
    }
    let mut out = vec![0.0; n];
    let gravity = s.method & 1 != 0;
    let r = statics::wrench_torques(
        model, &mut ws, &q, frame, reference, &wrench, gravity, &mut out,
    );
    if o.ok(r).is_some() {
        o.finite("wrench_torques", out.iter());
    }
    let direction = Vector3::new(w[0], w[1], w[2]);
    let _ = o.ok(statics::force_capacity(
        model, &mut ws, &q, frame, &direction, gravity,
    ));
    if let Some(task) = task {
        // refining costs ~60 gradient steps of n + 1 SVDs each, more than everything else
        // together: few samples, and refined only on a rare input pattern
        let samples = usize::from(s.steps % 4);
        let config = scan::ScanConfig {
            samples,
            threshold: s.method_param[1].0,
            joints: None,
            seed: s.ik_seed,
            refine: s.method & 0x22 == 0x22 && s.ik_restarts == 0xa5,
            dedup_tol: s.method_param[0].0.abs(),
            frame,
            reference,
            task,
        };
        let mut scanner = scan::SingularityScanner::new(model);
        let (mut out_q, mut out_sigma) = (vec![0.0; 2 * n], vec![0.0; 2]);
        let _ = o.ok(scan::singularity_scan(
            model,
            &mut ws,
            &mut scanner,
            &q,
            &config,
            &mut out_q,
            &mut out_sigma,
        ));
    }

    // control
    let [p0, p1] = s.method_param.map(|x| x.0);
    let method = match s.method % 4 {
        0 => inverse::InverseMethod::Exact,
        1 => inverse::InverseMethod::Pinv {
            rcond: (s.method & 4 != 0).then_some(p0),
        },
        2 => inverse::InverseMethod::Dls { damping: p0 },
        _ => inverse::InverseMethod::Adaptive {
            threshold: p0,
            max_damping: p1,
        },
    };
    if let Some(task) = &task {
        let xdot: Vec<f64> = (0..task.dim()).map(|i| w[i]).collect();
        let mut out = vec![0.0; n];
        let options = inverse::InverseOptions::default();
        let r = inverse::joint_velocities(
            model, &mut ws, &mut svd, &q, frame, reference, task, &xdot, &method, options, &mut out,
        );
        if o.ok(r).is_some() {
            o.finite("joint_velocities", out.iter());
        }
    }
    let mut rr = resolved_rate::ResolvedRate::new(model, method, s.method_param[1].0);
    let target = if s.method & 8 == 0 {
        resolved_rate::RateTarget::Position {
            position: direction,
            velocity: Vector3::new(w[3], w[4], w[5]),
        }
    } else {
        resolved_rate::RateTarget::Pose {
            pose: SE3::from_translation(direction),
            twist: limbkin_core::Motion::from_vector(&nalgebra::Vector6::from(w)),
        }
    };
    let mut out = vec![0.0; n];
    if o.ok(rr.step(model, &mut ws, &q, frame, &target, &mut out))
        .is_some()
    {
        o.finite("resolved_rate step", out.iter());
    }
    let config = ik::IkConfig {
        task: [
            ik::IkTask::Position,
            ik::IkTask::Orientation,
            ik::IkTask::Pose,
        ][usize::from(s.method >> 4) % 3],
        max_iterations: usize::from(s.ik_iterations % 16),
        restarts: usize::from(s.ik_restarts % 3),
        seed: s.ik_seed,
        respect_limits: s.method & 0x80 != 0,
        ..ik::IkConfig::default()
    };
    let mut solver = ik::IkSolver::new(model, config);
    let mut q_out = vec![0.0; n];
    let target = SE3::from_translation(direction);
    if let Some(r) = o.ok(solver.solve(model, &target, frame, &q, &mut q_out)) {
        o.finite(
            "ik solve",
            q_out
                .iter()
                .chain([&r.position_error, &r.orientation_error]),
        );
    }
}
