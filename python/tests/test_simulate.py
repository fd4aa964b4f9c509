"""``Robot.simulate`` with every torque option and integrator, against independent integrations;
frame velocities against J(q) q̇ and finite differences of FK.

The independent dynamics are Pinocchio's (``M(q)`` by CRBA, ``h(q, q̇)`` by RNEA) on the
same URDF, solved with numpy: ``q̈ = M⁻¹ (τ + τ_passive − h)``, with limbkin's documented
passive torque ``−b q̇ − f_c sign(q̇) − k (q − q_rest)`` written out here.  Each option is
checked so that a wrong sign or factor fails:

* against a re-implementation of the same scheme (RK4 / semi-implicit Euler) on those
  dynamics, sample by sample (q, q̇, q̈ and the recorded torque), to ~1e-10;
* against ``scipy.integrate.solve_ivp`` (DOP853, tolerance 1e-12): RK4 to its O(dt⁴) error,
  semi-implicit Euler converging at first order;
* by what the controller must achieve: PD settles where ``kp (q_ref − q) = g(q)`` (at
  ``q_ref`` without gravity), computed torque makes every joint error follow
  ``ë + kd ė + kp e = 0`` exactly (closed form by a matrix exponential), a constant torque
  equal to ``gravity_torques(q0)`` holds the arm still.
"""

from __future__ import annotations

from collections.abc import Callable

import limbkin
import numpy as np
import numpy.typing as npt
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

import pin_oracle as po

Array = npt.NDArray[np.float64]
METHODS = ("rk4", "semi_implicit_euler")
REFS = tuple(po.REFERENCES)

# A 4-joint arm with every joint kind, generic axes, offsets and inertias.
URDF = """<robot name="sim4">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.02 -0.01 0.1" rpy="0.1 0.2 0.3"/><mass value="2.0"/>
    <inertia ixx="0.03" iyy="0.025" izz="0.02" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.15 0.01 0.0" rpy="-0.3 0.1 0.0"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.03" izz="0.028" ixy="0.001" ixz="0.0" iyz="-0.002"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.0 0.05 0.03" rpy="0 0 0.5"/><mass value="1.0"/>
    <inertia ixx="0.008" iyy="0.006" izz="0.009" ixy="0.0005" ixz="0.0" iyz="0.0"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.08 0.0 -0.02" rpy="0.2 0 0"/><mass value="0.5"/>
    <inertia ixx="0.02" iyy="0.03" izz="0.035" ixy="0.0" ixz="0.002" iyz="0.0"/></inertial></link>
  <link name="flange"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.2" rpy="0.1 0 0"/><axis xyz="0 2 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 0.4 0"/><axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-0.5" upper="0.5" effort="50" velocity="1"/></joint>
  <joint name="j4" type="continuous"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0.1 0.2" rpy="0 0.3 0"/><axis xyz="-1 0 0"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="l4"/><child link="flange"/>
    <origin xyz="0.1 0 0" rpy="0 0 0.7"/></joint>
</robot>
"""
DOF = 4
Q0 = np.array([0.3, -0.4, 0.1, 0.8])
QD0 = np.array([0.5, -0.2, 0.3, -1.0])


# --- the independent model ----------------------------------------------------------------


class PinDynamics:
    """q̈ = M⁻¹ (τ + τ_passive − h) from Pinocchio's CRBA and RNEA (continuous: cos/sin)."""

    def __init__(self, robot: limbkin.Robot) -> None:
        self.chain = po.reduced_chain(pin.buildModelFromXML(URDF), "base", "flange")
        self.model = self.chain.model
        self.data = self.model.createData()
        self.model.gravity = pin.Motion(np.asarray(robot.gravity), np.zeros(3))  # base = root
        self.damping = np.zeros(DOF)
        self.friction = np.zeros(DOF)
        self.stiffness = np.zeros(DOF)
        self.rest = np.zeros(DOF)

    def set_gravity(self, g: npt.ArrayLike) -> None:
        self.model.gravity = pin.Motion(np.asarray(g, dtype=np.float64), np.zeros(3))

    def passive(self, q: Array, qd: Array) -> Array:
        return -self.damping * qd - self.friction * np.sign(qd) - self.stiffness * (q - self.rest)

    def M(self, q: Array) -> Array:
        upper = np.triu(pin.crba(self.model, self.data, self.chain.to_pin_q(q)))
        return upper + upper.T - np.diag(np.diag(upper))

    def h(self, q: Array, qd: Array) -> Array:
        return np.array(pin.rnea(self.model, self.data, self.chain.to_pin_q(q), qd, np.zeros(DOF)))

    def g(self, q: Array) -> Array:
        return self.h(q, np.zeros(DOF))

    def qdd(self, q: Array, qd: Array, tau: Array) -> Array:
        rhs = tau + self.passive(q, qd) - self.h(q, qd)
        return np.linalg.solve(self.M(q), rhs)


Torque = Callable[[float, Array, Array], Array]


def integrate(
    dyn: PinDynamics, torque: Torque, q0: Array, qd0: Array, dt: float, steps: int, method: str
) -> dict[str, Array]:
    """The scheme of ``simulate`` re-implemented on the independent dynamics."""
    q, qd = q0.astype(float).copy(), qd0.astype(float).copy()
    out: dict[str, list[Array]] = {"q": [], "qd": [], "qdd": [], "tau": []}

    def acc(t: float, q: Array, qd: Array) -> tuple[Array, Array]:
        tau = np.asarray(torque(t, q, qd), dtype=np.float64)
        return dyn.qdd(q, qd, tau), tau

    for k in range(steps + 1):
        t = k * dt
        a, tau = acc(t, q, qd)
        for key, v in (("q", q), ("qd", qd), ("qdd", a), ("tau", tau)):
            out[key].append(v.copy())
        if k == steps:
            break
        if method == "semi_implicit_euler":
            qd = qd + dt * a
            q = q + dt * qd
        else:
            k1q, k1v = qd, a
            k2q, k2v = qd + 0.5 * dt * k1v, acc(t + 0.5 * dt, q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v)[0]
            k3q, k3v = qd + 0.5 * dt * k2v, acc(t + 0.5 * dt, q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v)[0]
            k4q, k4v = qd + dt * k3v, acc(t + dt, q + dt * k3q, qd + dt * k3v)[0]
            q = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            qd = qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    result = {k: np.array(v) for k, v in out.items()}
    result["t"] = dt * np.arange(steps + 1)
    return result


def exact(dyn: PinDynamics, torque: Torque, q0: Array, qd0: Array, t: Array) -> tuple[Array, Array]:
    """solve_ivp (DOP853, 1e-12) of the independent dynamics at the times ``t``."""

    def rhs(time: float, x: Array) -> Array:
        q, qd = x[:DOF], x[DOF:]
        return np.concatenate([qd, dyn.qdd(q, qd, np.asarray(torque(time, q, qd), dtype=np.float64))])

    sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([q0, qd0]), method="DOP853",
                    t_eval=t, rtol=1e-12, atol=1e-12)
    assert sol.success, sol.message
    return sol.y[:DOF].T, sol.y[DOF:].T


def assert_close(got: Array, want: Array, tol: float, what: str) -> None:
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape, (what, got.shape, want.shape)
    err = np.abs(got - want).max() / max(1.0, np.abs(want).max())
    assert err <= tol, f"{what}: relative error {err:.3e} > {tol:g}"


def assert_same_run(run: dict[str, Array], ref: dict[str, Array], tol: float = 1e-10) -> None:
    np.testing.assert_allclose(run["t"], ref["t"], rtol=0, atol=1e-15)
    for key in ("q", "qd", "qdd", "tau"):
        assert_close(run[key], ref[key], tol, key)


@pytest.fixture
def robot() -> limbkin.Robot:
    r = limbkin.Robot.from_urdf_string(URDF, base="base", tip="flange")
    assert r.dof == DOF and r.joint_types == ["revolute", "revolute", "prismatic", "continuous"]
    return r


@pytest.fixture
def dyn(robot: limbkin.Robot) -> PinDynamics:
    return PinDynamics(robot)


def set_passive(robot: limbkin.Robot, dyn: PinDynamics, damping: Array, stiffness: Array | None = None,
                rest: Array | None = None, friction: Array | None = None) -> None:
    stiffness = np.zeros(DOF) if stiffness is None else stiffness
    rest = np.zeros(DOF) if rest is None else rest
    friction = np.zeros(DOF) if friction is None else friction
    for k, name in enumerate(robot.joint_names):
        robot.set_joint_dynamics(name, damping=float(damping[k]), friction=float(friction[k]),
                                 stiffness=float(stiffness[k]), rest_position=float(rest[k]))
    dyn.damping, dyn.stiffness, dyn.rest, dyn.friction = damping, stiffness, rest, friction


def test_independent_model_matches_limbkin(robot: limbkin.Robot, dyn: PinDynamics) -> None:
    """Sanity: the two programs read the same arm (else nothing below means anything)."""
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, qd = rng.uniform(-1, 1, DOF), rng.uniform(-1, 1, DOF)
        assert_close(robot.mass_matrix(q), dyn.M(q), 1e-12, "M")
        assert_close(robot.nonlinear_effects(q, qd), dyn.h(q, qd), 1e-12, "h")
    set_passive(robot, dyn, np.array([0.3, 0.2, 0.5, 0.1]), np.array([1.0, 0.0, 4.0, 0.5]),
                np.array([0.1, 0.0, -0.2, 0.3]), np.array([0.05, 0.1, 0.0, 0.02]))
    q, qd = rng.uniform(-1, 1, DOF), rng.uniform(-1, 1, DOF)
    assert_close(robot.passive_torques(q, qd), dyn.passive(q, qd), 1e-15, "passive")


# --- each torque option against the re-implemented scheme and solve_ivp --------------------


@pytest.mark.parametrize("method", METHODS)
def test_zero_torque_with_passive_forces(robot: limbkin.Robot, dyn: PinDynamics, method: str) -> None:
    set_passive(robot, dyn, np.array([0.3, 0.2, 0.5, 0.1]), np.array([1.0, 0.0, 4.0, 0.5]),
                np.array([0.1, 0.0, -0.2, 0.3]))
    dt, steps = 1e-3, 500
    zero: Torque = lambda t, q, qd: np.zeros(DOF)  # noqa: E731
    ref = integrate(dyn, zero, Q0, QD0, dt, steps, method)
    for torque in (None, 0.0, np.zeros(DOF)):
        run = robot.simulate(Q0, QD0, steps * dt, dt, torque=torque, method=method)
        assert set(run) == {"t", "q", "qd", "qdd", "tau"}
        assert run["q"].shape == (steps + 1, DOF) and run["t"].shape == (steps + 1,)
        assert_same_run(run, ref)
        np.testing.assert_array_equal(run["tau"], 0.0)
    assert np.abs(run["q"][-1] - Q0).max() > 0.05  # it did move


def test_rk4_matches_solve_ivp(robot: limbkin.Robot, dyn: PinDynamics) -> None:
    set_passive(robot, dyn, np.array([0.3, 0.2, 0.5, 0.1]))
    tau_c = np.array([1.0, -2.0, 3.0, 0.2])
    const: Torque = lambda t, q, qd: tau_c  # noqa: E731
    errors = []
    for dt in (1e-3, 5e-4):
        run = robot.simulate(Q0, QD0, 1.0, dt, torque=tau_c)
        q, qd = exact(dyn, const, Q0, QD0, run["t"])
        errors.append(np.abs(run["q"] - q).max() + np.abs(run["qd"] - qd).max())
    assert_close(run["q"], q, 1e-9, "q")
    assert_close(run["qd"], qd, 1e-9, "qd")
    assert errors[0] / errors[1] > 12.0, errors  # fourth order: 16


def test_semi_implicit_euler_converges_at_first_order(robot: limbkin.Robot, dyn: PinDynamics) -> None:
    set_passive(robot, dyn, np.array([0.3, 0.2, 0.5, 0.1]))
    zero: Torque = lambda t, q, qd: np.zeros(DOF)  # noqa: E731
    q_end, qd_end = exact(dyn, zero, Q0, QD0, np.array([0.0, 0.5]))
    errors = []
    for dt in (2e-3, 1e-3, 5e-4):
        run = robot.simulate(Q0, QD0, 0.5, dt, method="semi_implicit_euler")
        errors.append(np.abs(run["q"][-1] - q_end[-1]).max() + np.abs(run["qd"][-1] - qd_end[-1]).max())
    assert errors[-1] < 5e-2
    for coarse, fine in zip(errors, errors[1:]):
        assert 1.7 < coarse / fine < 2.3, errors


@pytest.mark.parametrize("method", METHODS)
def test_constant_torque(robot: limbkin.Robot, dyn: PinDynamics, method: str) -> None:
    set_passive(robot, dyn, np.array([0.1, 0.4, 0.2, 0.3]))
    dt, steps = 1e-3, 400
    tau_c = np.array([2.0, -5.0, 8.0, 0.3])
    run = robot.simulate(Q0, QD0, steps * dt, dt, torque=tau_c, method=method)
    assert_same_run(run, integrate(dyn, lambda t, q, qd: tau_c, Q0, QD0, dt, steps, method))
    np.testing.assert_array_equal(run["tau"], np.broadcast_to(tau_c, run["tau"].shape))
    # a number is the same torque on every joint
    run = robot.simulate(Q0, QD0, steps * dt, dt, torque=1.5, method=method)
    ones = np.full(DOF, 1.5)
    assert_same_run(run, integrate(dyn, lambda t, q, qd: ones, Q0, QD0, dt, steps, method))


@pytest.mark.parametrize("method", METHODS)
def test_gravity_torque_holds_the_arm_still(robot: limbkin.Robot, dyn: PinDynamics, method: str) -> None:
    g0 = robot.gravity_torques(Q0)
    assert_close(g0, dyn.g(Q0), 1e-12, "g(q0)")
    assert np.abs(g0).max() > 1.0
    run = robot.simulate(Q0, np.zeros(DOF), 0.5, 1e-3, torque=g0, method=method)
    np.testing.assert_allclose(run["q"], np.broadcast_to(Q0, run["q"].shape), rtol=0, atol=1e-12)
    np.testing.assert_allclose(run["qd"], 0.0, rtol=0, atol=1e-11)
    np.testing.assert_allclose(run["qdd"], 0.0, rtol=0, atol=1e-11)
    # and the opposite sign does not
    run = robot.simulate(Q0, np.zeros(DOF), 0.5, 1e-3, torque=-g0, method=method)
    assert np.abs(run["q"][-1] - Q0).max() > 0.1


@pytest.mark.parametrize("method", METHODS)
def test_callable_torque(robot: limbkin.Robot, dyn: PinDynamics, method: str) -> None:
    set_passive(robot, dyn, np.array([0.2, 0.1, 0.3, 0.05]))
    amp, omega = np.array([3.0, -2.0, 5.0, 0.4]), np.array([2.0, 5.0, 3.0, 7.0])

    def policy(t: float, q: Array, qd: Array) -> Array:
        return amp * np.sin(omega * t) - np.array([4.0, 3.0, 20.0, 1.0]) * (q - 0.2) - 0.5 * qd

    calls: list[float] = []

    def recorded(t: float, q: Array, qd: Array) -> Array:
        assert isinstance(t, float)
        assert isinstance(q, np.ndarray) and q.shape == (DOF,) and q.dtype == np.float64
        assert isinstance(qd, np.ndarray) and qd.shape == (DOF,) and qd.dtype == np.float64
        calls.append(t)
        return policy(t, q, qd)

    dt, steps = 1e-3, 400
    run = robot.simulate(Q0, QD0, steps * dt, dt, torque=recorded, method=method)
    assert_same_run(run, integrate(dyn, policy, Q0, QD0, dt, steps, method))
    for k in (0, 1, steps // 2, steps):
        np.testing.assert_allclose(run["tau"][k], policy(run["t"][k], run["q"][k], run["qd"][k]),
                                   rtol=0, atol=1e-14)
    # the callable is evaluated at the samples (and RK4's stages: t + dt/2 twice, t + dt)
    stages = {"rk4": 4, "semi_implicit_euler": 1}[method]
    assert len(calls) == stages * steps + 1
    want = np.arange(steps + 1) * dt
    if method == "rk4":
        want = np.concatenate([want, *(np.arange(steps) * dt + f * dt for f in (0.5, 0.5, 1.0))])
    np.testing.assert_allclose(np.sort(calls), np.sort(want), rtol=0, atol=1e-12)
    if method == "rk4":
        q, qd = exact(dyn, policy, Q0, QD0, run["t"])
        assert_close(run["q"], q, 1e-9, "q vs solve_ivp")
        assert_close(run["qd"], qd, 1e-8, "qd vs solve_ivp")


def test_callable_torque_errors(robot: limbkin.Robot) -> None:
    class Boom(RuntimeError):
        pass

    def raising(t: float, q: Array, qd: Array) -> Array:
        if t > 0.01:
            raise Boom("from the callback")
        return np.zeros(DOF)

    with pytest.raises(Boom, match="from the callback"):
        robot.simulate(Q0, QD0, 0.1, 1e-3, torque=raising)
    with pytest.raises((ValueError, TypeError)):
        robot.simulate(Q0, QD0, 0.1, 1e-3, torque=lambda t, q, qd: np.zeros(DOF + 1))
    with pytest.raises(ValueError):
        robot.simulate(Q0, QD0, 0.1, 1e-3, method="euler_forward")
    with pytest.raises(ValueError):
        robot.simulate(Q0, QD0, 0.1, 1e-3, torque="pd", kp=1.0, kd=1.0)  # no q_ref
    with pytest.raises(ValueError):
        robot.simulate(Q0, QD0, 0.1, 1e-3, torque="pd", q_ref=Q0)  # no gains
    with pytest.raises(ValueError):
        robot.simulate(Q0, QD0, 0.1, 1e-3, torque="bang_bang")


# --- the built-in controllers ---------------------------------------------------------------

KP = np.array([60.0, 80.0, 400.0, 10.0])
KD = np.array([12.0, 15.0, 40.0, 2.0])
Q_REF = np.array([-0.5, 0.6, 0.2, -1.2])


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("qd_ref", [None, np.array([0.1, -0.2, 0.05, 0.3])])
def test_pd_matches_independent_integration(
    robot: limbkin.Robot, dyn: PinDynamics, method: str, qd_ref: Array | None
) -> None:
    set_passive(robot, dyn, np.array([0.1, 0.2, 0.3, 0.05]))
    qdr = np.zeros(DOF) if qd_ref is None else qd_ref

    def pd(t: float, q: Array, qd: Array) -> Array:
        return KP * (Q_REF - q) + KD * (qdr - qd)

    dt, steps = 1e-3, 400
    run = robot.simulate(Q0, QD0, steps * dt, dt, torque="pd", method=method, kp=KP, kd=KD,
                         q_ref=Q_REF, qd_ref=qd_ref)
    assert_same_run(run, integrate(dyn, pd, Q0, QD0, dt, steps, method))
    # scalar gains are per-joint constants
    run = robot.simulate(Q0, QD0, steps * dt, dt, torque="pd", method=method, kp=50.0, kd=5.0,
                         q_ref=Q_REF, qd_ref=qd_ref)
    ref = integrate(dyn, lambda t, q, qd: 50.0 * (Q_REF - q) + 5.0 * (qdr - qd), Q0, QD0, dt,
                    steps, method)
    assert_same_run(run, ref)


@pytest.mark.parametrize("method", METHODS)
def test_pd_settles_at_the_set_point(robot: limbkin.Robot, dyn: PinDynamics, method: str) -> None:
    # without gravity: at q_ref
    robot.gravity = np.zeros(3)
    run = robot.simulate(Q0, QD0, 15.0, 1e-3, torque="pd", method=method, kp=KP, kd=KD, q_ref=Q_REF)
    np.testing.assert_allclose(run["q"][-1], Q_REF, rtol=0, atol=1e-6)
    np.testing.assert_allclose(run["qd"][-1], 0.0, rtol=0, atol=1e-6)
    # with gravity: where the spring balances it, kp (q_ref - q) = g(q), short of q_ref
    robot.gravity = np.array([0.0, 0.0, -9.81])
    run = robot.simulate(Q0, QD0, 15.0, 1e-3, torque="pd", method=method, kp=KP, kd=KD, q_ref=Q_REF)
    q_end = run["q"][-1]
    np.testing.assert_allclose(run["qd"][-1], 0.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(KP * (Q_REF - q_end), dyn.g(q_end), rtol=0, atol=1e-5)
    assert np.abs(q_end - Q_REF).max() > 1e-3  # gravity is felt
    np.testing.assert_allclose(run["tau"][-1], dyn.g(q_end), rtol=0, atol=1e-5)


def error_dynamics(e0: Array, ed0: Array, kp: Array, kd: Array, f: Array, t: Array) -> tuple[Array, Array]:
    """Exact solution per joint of  ë + kd ė + kp e = f  (constant f), at times ``t``."""
    dt = t[1] - t[0]
    assert np.allclose(np.diff(t), dt, rtol=0, atol=1e-12)
    e, ed = np.empty((len(t), DOF)), np.empty((len(t), DOF))
    for i in range(DOF):
        A = np.array([[0.0, 1.0, 0.0], [-kp[i], -kd[i], f[i]], [0.0, 0.0, 0.0]])
        step = expm(A * dt)  # the exact flow over one sample interval
        x = np.array([e0[i], ed0[i], 1.0])
        for k in range(len(t)):
            e[k, i], ed[k, i] = x[0], x[1]
            x = step @ x
    return e, ed


@pytest.mark.parametrize("qd_ref", [None, np.array([0.1, -0.2, 0.05, 0.3])])
def test_computed_torque_linearizes_exactly(
    robot: limbkin.Robot, dyn: PinDynamics, qd_ref: Array | None
) -> None:
    """q̈ = kp (q_ref − q) + kd (q̇_ref − q̇) whatever the arm: with x = q − q_ref,
    ẍ + kd ẋ + kp x = kd q̇_ref, solved in closed form; RK4 follows it to its O(dt⁴) error."""
    qdr = np.zeros(DOF) if qd_ref is None else qd_ref
    run = robot.simulate(Q0, QD0, 2.0, 1e-3, torque="computed_torque", kp=KP, kd=KD, q_ref=Q_REF,
                         qd_ref=qd_ref)
    x, xd = error_dynamics(Q0 - Q_REF, QD0, KP, KD, KD * qdr, run["t"])
    assert_close(run["q"], Q_REF + x, 1e-9, "q")
    assert_close(run["qd"], xd, 1e-8, "qd")
    assert_close(run["qdd"], KP * (Q_REF - run["q"]) + KD * (qdr - run["qd"]), 1e-10, "qdd")
    for k in (0, 500, 2000):
        q, qd = run["q"][k], run["qd"][k]
        want = dyn.M(q) @ (KP * (Q_REF - q) + KD * (qdr - qd)) + dyn.h(q, qd)
        assert_close(run["tau"][k], want, 1e-11, f"tau[{k}]")


@pytest.mark.parametrize("method", METHODS)
def test_computed_torque_matches_independent_integration(
    robot: limbkin.Robot, dyn: PinDynamics, method: str
) -> None:
    """With damping the passive torque is not compensated: the same scheme on Pinocchio's
    dynamics with τ = M (kp e + kd ė) + h."""
    set_passive(robot, dyn, np.array([0.5, 0.4, 1.0, 0.2]))

    def ct(t: float, q: Array, qd: Array) -> Array:
        return dyn.M(q) @ (KP * (Q_REF - q) + KD * (0.0 - qd)) + dyn.h(q, qd)

    dt, steps = 1e-3, 300
    run = robot.simulate(Q0, QD0, steps * dt, dt, torque="computed_torque", method=method, kp=KP,
                         kd=KD, q_ref=Q_REF)
    assert_same_run(run, integrate(dyn, ct, Q0, QD0, dt, steps, method))


# --- frame velocities ------------------------------------------------------------------------


def fd_twist(robot: limbkin.Robot, q: Array, qd: Array, frame: str, reference: str) -> Array:
    """The frame's twist along q(t) = q + t qd from central differences of fk (Richardson)."""

    def d(h: float) -> Array:
        return (robot.fk(q + h * qd, frame=frame) - robot.fk(q - h * qd, frame=frame)) / (2 * h)

    dT = (4 * d(5e-4) - d(1e-3)) / 3
    T = robot.fk(q, frame=frame)
    R, p = T[:3, :3], T[:3, 3]
    w_hat = dT[:3, :3] @ R.T
    v, w = dT[:3, 3], np.array([w_hat[2, 1], w_hat[0, 2], w_hat[1, 0]])
    if reference == "local":
        return np.concatenate([R.T @ v, R.T @ w])
    if reference == "world":
        return np.concatenate([v + np.cross(p, w), w])
    return np.concatenate([v, w])


@pytest.mark.parametrize("reference", REFS)
def test_jacobian_times_qd_is_the_frame_velocity(robot: limbkin.Robot, reference: str) -> None:
    rng = np.random.default_rng(11)
    frames = [f for f in robot.frame_names if f != "base"] + [None]
    for _ in range(10):
        q, qd = rng.uniform(-1, 1, DOF), rng.uniform(-1, 1, DOF)
        for frame in frames:
            name = robot.tip_name if frame is None else frame
            J = robot.jacobian(q, frame=frame, reference=reference)
            want = fd_twist(robot, q, qd, name if frame is not None else "tool", reference)
            assert_close(J @ qd, want, 1e-9, f"J qd ({name}, {reference})")


@pytest.mark.parametrize("reference", REFS)
def test_frame_velocity(robot: limbkin.Robot, reference: str) -> None:
    frame_velocity = robot.frame_velocity
    rng = np.random.default_rng(12)
    Q, QD = rng.uniform(-1, 1, (20, DOF)), rng.uniform(-1, 1, (20, DOF))
    for frame in [f for f in robot.frame_names if f != "base"] + [None]:
        got = frame_velocity(Q, QD, frame=frame, reference=reference)
        J = robot.jacobian(Q, frame=frame, reference=reference)
        assert_close(got, np.einsum("bij,bj->bi", J, QD), 1e-12, f"{frame}: J qd")
        name = "tool" if frame is None else frame
        for q, qd, v in zip(Q[:3], QD[:3], got[:3]):
            assert_close(v, fd_twist(robot, q, qd, name, reference), 1e-9, f"{frame}: fd")
