"""The Jacobian put to work, analysis and statics: singular values, manipulability,
singularity reports and scans, ellipsoids, τ = Jᵀ w and its inverse, force capacity.

Checked against numpy on Pinocchio's own Jacobian (UR5 and Panda from example-robot-data),
against the lecture's planar 2R arm in closed form, and force capacity against a linear
program solved here (scipy.optimize.linprog). Bad input: every new method, every argument.
"""

from __future__ import annotations

import math
import re
import warnings
from typing import Any, Callable

import limbkin
import numpy as np
import numpy.typing as npt
import pinocchio as pin
import pytest
from limbkin import ChainBuilder, Robot
from scipy.optimize import linprog

import pin_oracle as po
from robots_catalog import BY_ID

Array = npt.NDArray[np.float64]

PARALLEL_THRESHOLD = 256  # batch.rs: rows from which rayon splits the work
TASKS: dict[str, list[int]] = {"full": [0, 1, 2, 3, 4, 5], "linear": [0, 1, 2], "angular": [3, 4, 5],
                               "planar": [0, 1, 5], "xz": [2, 0]}
# the limbkin spelling of each task above
TASK_ARG: dict[str, Any] = {"full": "full", "linear": "linear", "angular": "angular",
                            "planar": [0, 1, 5], "xz": (2, 0)}
# singular values agree with numpy's LAPACK SVD of the same matrix to a few ulps of σ_max
SVD_TOL = 1e-13


# ---------------------------------------------------------------------------- helpers


def load(name: str) -> tuple[Robot, po.PinChain]:
    entry = BY_ID[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = Robot.from_urdf(str(entry.urdf), base=entry.base, tip=entry.tip)
    return robot, po.pinocchio_chain(entry)


@pytest.fixture(scope="module", params=["ur5", "panda"])
def arm(request: pytest.FixtureRequest) -> tuple[Robot, po.PinChain]:
    return load(request.param)


@pytest.fixture(scope="module")
def panda() -> tuple[Robot, po.PinChain]:
    return load("panda")


def random_q(robot: Robot, n: int, seed: int) -> Array:
    return robot.random_configuration(n, seed=seed)


def raises(exc: type[BaseException], match: str, fn: Callable[[], Any]) -> str:
    """``fn()`` must raise exactly ``exc`` (not a subclass, never a Rust panic) with a message
    matching the regular expression ``match``; returns the message."""
    try:
        fn()
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as e:
        if type(e).__name__ == "PanicException":
            pytest.fail(f"a Rust panic escaped: {e}")
        assert type(e) is exc, f"expected {exc.__name__}, got {type(e).__name__}: {e}"
        message = str(e.args[0]) if isinstance(e, KeyError) else str(e)
        assert re.search(match, message), f"message {message!r} does not match {match!r}"
        return message
    pytest.fail(f"no exception raised, expected {exc.__name__}")


def planar_jacobian(q1: float, q2: float, l1: float = 1.0, l2: float = 1.0) -> Array:
    """The lecture's (x, y) Jacobian of the planar 2R arm."""
    s1, c1, s12, c12 = math.sin(q1), math.cos(q1), math.sin(q1 + q2), math.cos(q1 + q2)
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


# ------------------------------------------------------- singular values, manipulability


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("reference", ["local_world_aligned", "local", "world"])
def test_singular_values_and_manipulability_match_numpy_on_pinocchios_jacobian(
        arm: tuple[Robot, po.PinChain], task: str, reference: str) -> None:
    robot, chain = arm
    q, _, _ = po.random_q(chain, 40, seed=11)
    rows = TASKS[task]
    k = min(len(rows), robot.dof)
    sigma = robot.singular_values(q, reference=reference, task=TASK_ARG[task])
    w = robot.manipulability(q, reference=reference, task=TASK_ARG[task])
    assert sigma.shape == (40, k) and sigma.dtype == np.float64
    assert isinstance(w, np.ndarray) and w.shape == (40,)
    for i in range(40):
        j = chain.jacobian(q[i], reference)[rows]
        expected = np.linalg.svd(j, compute_uv=False)
        np.testing.assert_allclose(sigma[i], expected, rtol=0, atol=SVD_TOL * max(1.0, expected[0]))
        assert np.all(np.diff(sigma[i]) <= 0)  # descending
        jjt = np.linalg.det(j @ j.T)
        np.testing.assert_allclose(w[i], math.sqrt(max(jjt, 0.0)), rtol=1e-10, atol=1e-14)
        # single calls: a float and a (k,) array, the same bits as the batch rows
        one = robot.manipulability(q[i], reference=reference, task=TASK_ARG[task])
        assert type(one) is float and one == w[i]
        assert np.array_equal(robot.singular_values(q[i], reference=reference, task=TASK_ARG[task]), sigma[i])


def test_manipulability_is_zero_when_the_task_has_more_rows_than_joints() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    assert arm.manipulability([0.3, 1.0]) == 0.0  # 6 rows, 2 joints
    assert arm.manipulability([0.3, 1.0], task=[0, 1]) == pytest.approx(abs(math.sin(1.0)), rel=1e-14)
    assert arm.singular_values([0.3, 1.0]).shape == (2,)
    # task rows as any sequence of ints: a list, a tuple, a numpy array
    for rows in ([0, 1], (0, 1), np.array([0, 1]), range(2)):
        assert arm.manipulability([0.3, 1.0], task=rows) == arm.manipulability([0.3, 1.0], task=[0, 1])
    # the order of the rows permutes the Jacobian's rows: the same singular values
    np.testing.assert_array_equal(arm.singular_values([0.3, 1.0], task=[1, 0]),
                                  arm.singular_values([0.3, 1.0], task=[0, 1]))


@pytest.mark.parametrize("rows", [1, 7, PARALLEL_THRESHOLD, 1001])
def test_batched_analysis_equals_single_calls_bit_for_bit(panda: tuple[Robot, po.PinChain], rows: int) -> None:
    robot, _ = panda
    q = random_q(robot, rows, seed=rows)
    for task in ("full", "linear", [0, 1, 5]):
        sigma = robot.singular_values(q, frame="panda_link6", task=task)
        w = robot.manipulability(q, frame="panda_link6", task=task)
        radii, axes = robot.velocity_ellipsoid(q, task=task)
        for i in range(rows):
            assert np.array_equal(robot.singular_values(q[i], frame="panda_link6", task=task), sigma[i])
            assert robot.manipulability(q[i], frame="panda_link6", task=task) == w[i]
            r, a = robot.velocity_ellipsoid(q[i], task=task)
            assert np.array_equal(r, radii[i]) and np.array_equal(a, axes[i])


# ---------------------------------------------------------------------- singularity


def test_singularity_of_the_stretched_planar_arm_cannot_move_along_it() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    for q1 in (0.0, 0.4, -2.0):
        r = arm.singularity([q1, 0.0], task=[0, 1])
        assert isinstance(r, limbkin.SingularityReport)
        assert r.is_singular is True and r.rank == 1 and r.condition == math.inf
        assert r.manipulability == pytest.approx(0.0, abs=1e-15) and r.sigma_min < 1e-15
        np.testing.assert_allclose(r.singular_values, [math.sqrt(5.0), 0.0], rtol=0, atol=1e-15)
        # the lost direction is radial: ±(cos q1, sin q1); a unit vector
        assert r.lost_directions.shape == (2, 1)
        u = r.lost_directions[:, 0]
        np.testing.assert_allclose(u * np.sign(u @ [math.cos(q1), math.sin(q1)]),
                                   [math.cos(q1), math.sin(q1)], rtol=0, atol=1e-14)
        # the joint motion that does not move the tip: ±(1, -2)/√5 (J = [[-2s1, -s1], [2c1, c1]])
        assert r.null_motions.shape == (2, 1)
        v = r.null_motions[:, 0]
        np.testing.assert_allclose(v * np.sign(v[0]), np.array([1.0, -2.0]) / math.sqrt(5.0), rtol=0, atol=1e-14)
        np.testing.assert_allclose(planar_jacobian(q1, 0.0) @ v, [0.0, 0.0], rtol=0, atol=1e-15)
        assert r.tol == pytest.approx(2 * np.finfo(float).eps * math.sqrt(5.0), rel=1e-12)


def test_singularity_of_the_folded_planar_arm_moves_joint_1_for_nothing() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    q1 = 0.7
    r = arm.singularity([q1, math.pi], task=[0, 1])
    assert r.is_singular and r.rank == 1
    # folded: the tip sits on the base axis, joint 1 alone does not move it
    v = r.null_motions[:, 0]
    np.testing.assert_allclose(np.abs(v), [1.0, 0.0], rtol=0, atol=1e-14)
    u = r.lost_directions[:, 0]
    np.testing.assert_allclose(np.abs(u), [abs(math.cos(q1)), abs(math.sin(q1))], rtol=0, atol=1e-14)


def test_singularity_away_from_singular_configurations() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    q1, q2 = 0.3, 1.2
    r = arm.singularity([q1, q2], task=[0, 1])
    j = planar_jacobian(q1, q2)
    sigma = np.linalg.svd(j, compute_uv=False)
    assert not r.is_singular and r.rank == 2
    np.testing.assert_allclose(r.singular_values, sigma, rtol=0, atol=1e-15)
    assert r.sigma_min == pytest.approx(sigma[1], rel=1e-14)
    assert r.condition == pytest.approx(sigma[0] / sigma[1], rel=1e-14)
    assert r.manipulability == pytest.approx(abs(math.sin(q2)), rel=1e-14)  # |det J| = l1 l2 |s2|
    assert r.lost_directions.shape == (2, 0) and r.null_motions.shape == (2, 0)
    # a stated tolerance above σ_min makes the rank 1
    loose = arm.singularity([q1, q2], task=[0, 1], tol=sigma[1] * 1.01)
    assert loose.rank == 1 and loose.is_singular and loose.tol == sigma[1] * 1.01
    # the full 6-row task of a 2-joint arm: 4 directions the tip can never move in
    full = arm.singularity([q1, q2])
    assert full.rank == 2 and full.is_singular and full.sigma_min == 0.0 and full.manipulability == 0.0
    assert full.lost_directions.shape == (6, 4)
    np.testing.assert_allclose(full.lost_directions.T @ full.lost_directions, np.eye(4), rtol=0, atol=1e-14)
    np.testing.assert_allclose(arm.jacobian([q1, q2]).T @ full.lost_directions, 0.0, rtol=0, atol=1e-14)


def test_singularity_of_real_arms_against_pinocchio(arm: tuple[Robot, po.PinChain]) -> None:
    robot, chain = arm
    q, _, _ = po.random_q(chain, 20, seed=5)
    for qi in q:
        j = chain.jacobian(qi, "local_world_aligned")
        r = robot.singularity(qi)
        u_np, s_np, vt_np = np.linalg.svd(j)
        np.testing.assert_allclose(r.singular_values, s_np, rtol=0, atol=SVD_TOL * s_np[0])
        assert r.rank == 6 and not r.is_singular
        assert r.condition == pytest.approx(s_np[0] / s_np[-1], rel=1e-9)
        # the redundant Panda has one self-motion: the null space of Pinocchio's J
        assert r.null_motions.shape == (robot.dof, robot.dof - 6)
        if robot.dof == 7:
            np.testing.assert_allclose(j @ r.null_motions, 0.0, rtol=0, atol=1e-13)
            np.testing.assert_allclose(abs(r.null_motions[:, 0] @ vt_np[-1]), 1.0, rtol=0, atol=1e-10)
    # UR5 with the wrist straight (q5 = 0): the first and last wrist axes line up
    if robot.dof == 6:
        q = np.array([0.3, -1.0, 1.2, 0.4, 0.0, 0.5])
        r = robot.singularity(q)
        assert r.is_singular and r.rank == 5 and r.condition == math.inf
        j = chain.jacobian(q, "local_world_aligned")
        np.testing.assert_allclose(r.lost_directions[:, 0] @ j, 0.0, rtol=0, atol=1e-13)
        np.testing.assert_allclose(j @ r.null_motions[:, 0], 0.0, rtol=0, atol=1e-13)


# --------------------------------------------------------------------- singularity scan


def test_scan_finds_q2_k_pi_on_the_planar_arm() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    for joints in ([1], ["joint2"], None):
        scan = arm.singularity_scan(samples=2000, threshold=1e-6, joints=joints, seed=1, task=[0, 1])
        assert isinstance(scan, limbkin.ScanResult)
        assert scan.q.shape == (len(scan), 2) and scan.sigma_min.shape == (len(scan),)
        assert len(scan) >= 2
        assert np.all(np.diff(scan.sigma_min) >= 0)  # sorted
        assert np.all(scan.sigma_min < 1e-6)
        np.testing.assert_allclose(np.sin(scan.q[:, 1]), 0.0, rtol=0, atol=1e-6)
        cos = np.cos(scan.q[:, 1])
        assert (cos > 0).any() and (cos < 0).any(), "stretched (q2 = 0) and folded (q2 = ±π)"
        if joints is not None:  # joint 1 stays at the neutral configuration
            np.testing.assert_array_equal(scan.q[:, 0], 0.0)
    # reproducible, and another seed samples elsewhere
    a = arm.singularity_scan(samples=500, threshold=1e-6, task=[0, 1], seed=3)
    b = arm.singularity_scan(samples=500, threshold=1e-6, task=[0, 1], seed=3)
    c = arm.singularity_scan(samples=500, threshold=1e-6, task=[0, 1], seed=4)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.sigma_min, b.sigma_min)
    assert not np.array_equal(a.q, c.q)


def test_scan_without_refinement_keeps_only_samples_below_the_threshold() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    raw = arm.singularity_scan(samples=3000, threshold=0.05, joints=[1], task=[0, 1], refine=False, seed=2)
    refined = arm.singularity_scan(samples=3000, threshold=0.05, joints=[1], task=[0, 1], seed=2)
    assert len(raw) > 0 and np.all(raw.sigma_min < 0.05)
    # unrefined hits sit near q2 = kπ but not on it; refined ones on it
    assert raw.sigma_min.max() > 1e-3
    assert refined.sigma_min.max() < 1e-9
    assert arm.singularity_scan(samples=0, task=[0, 1]).q.shape == (0, 2)


def test_scan_finds_the_wrist_singularity_of_puma_560_and_stanford() -> None:
    for robot in (limbkin.robots.puma560(), limbkin.robots.stanford()):
        scan = robot.singularity_scan(samples=2000, threshold=1e-5, seed=7)
        assert len(scan) > 0 and np.all(scan.sigma_min < 1e-5)
        assert np.all(np.diff(scan.sigma_min) >= 0)
        wrist = np.abs(np.sin(scan.q[:, 4])) < 1e-6  # θ5 = 0: axes 4 and 6 line up
        assert wrist.any(), scan.q
        # every hit is singular: its σ_min is that of the Jacobian there
        for q, s in zip(scan.q[:5], scan.sigma_min[:5]):
            assert robot.singular_values(q)[-1] == pytest.approx(s, abs=1e-15)


def test_scan_results_lie_within_the_joint_limits() -> None:
    robot = limbkin.robots.stanford()
    scan = robot.singularity_scan(samples=2000, threshold=1e-5, seed=7)
    assert robot.within_limits(scan.q).all()


# ---------------------------------------------------------------------------- ellipsoids


def test_velocity_and_force_ellipsoids_of_the_planar_arm() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    q1, q2 = 0.3, 1.2
    j = planar_jacobian(q1, q2)
    radii, axes = arm.velocity_ellipsoid([q1, q2], task=[0, 1])
    assert radii.shape == (2,) and axes.shape == (2, 2)
    np.testing.assert_allclose(radii, np.linalg.svd(j, compute_uv=False), rtol=0, atol=1e-15)
    np.testing.assert_allclose(axes.T @ axes, np.eye(2), rtol=0, atol=1e-15)
    # J Jᵀ = U Σ² Uᵀ: the ellipsoid {J q̇ : |q̇| ≤ 1} has semi-axes σ_i u_i
    np.testing.assert_allclose(axes @ np.diag(radii**2) @ axes.T, j @ j.T, rtol=0, atol=1e-14)
    f_radii, f_axes = arm.force_ellipsoid([q1, q2], task=[0, 1])
    np.testing.assert_allclose(f_radii, 1.0 / radii, rtol=1e-15)
    np.testing.assert_array_equal(f_axes, axes)
    # at the stretched singularity the tip takes any radial force: a force radius of 1/σ_2
    # with σ_2 at rounding level (the core inverts σ as computed, without the rank tolerance)
    f_radii, f_axes = arm.force_ellipsoid([q1, 0.0], task=[0, 1])
    assert f_radii[1] > 1e14
    np.testing.assert_allclose(np.abs(f_axes[:, 1]), [math.cos(q1), math.sin(q1)], rtol=0, atol=1e-14)
    # the default task is the linear velocity (3 rows, one beyond the arm's 2 joints)
    radii, axes = arm.velocity_ellipsoid([q1, q2])
    assert radii.shape == (3,) and axes.shape == (3, 3) and radii[2] == 0.0
    radii, axes = arm.velocity_ellipsoid(np.array([[q1, q2]] * 4), task=[0, 1])
    assert radii.shape == (4, 2) and axes.shape == (4, 2, 2)


# ------------------------------------------------------------------------------ statics


def test_the_lectures_planar_arm_pressing_1_newton_along_minus_y() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    press = [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]
    q = arm.random_configuration(50, seed=3)
    c1, c12 = np.cos(q[:, 0]), np.cos(q[:, 0] + q[:, 1])
    tau = arm.wrench_torques(q, press)
    assert tau.shape == (50, 2)
    np.testing.assert_allclose(tau, np.stack([-(c1 + c12), -c12], axis=1), rtol=0, atol=1e-15)
    one = arm.wrench_torques(q[0], press)
    assert one.shape == (2,) and np.array_equal(one, tau[0])
    # with gravity the arm also holds its own weight
    heavy = limbkin.Robot.from_dh([{"type": "R", "a": 1.0, "mass": 1.0, "inertia": np.eye(3) * 0.1},
                                   {"type": "R", "a": 1.0, "mass": 1.0, "inertia": np.eye(3) * 0.1}])
    heavy.gravity = [0.0, -9.81, 0.0]
    np.testing.assert_allclose(heavy.wrench_torques(q, press, gravity=True),
                               tau + heavy.gravity_torques(q), rtol=0, atol=1e-13)


@pytest.mark.parametrize("reference", ["local_world_aligned", "local", "world"])
def test_wrench_torques_are_jacobian_transpose_times_the_wrench(arm: tuple[Robot, po.PinChain], reference: str) -> None:
    robot, chain = arm
    q, _, _ = po.random_q(chain, 30, seed=21)
    w = np.random.default_rng(22).uniform(-5.0, 5.0, (30, 6))
    tau = robot.wrench_torques(q, w, reference=reference)
    for i in range(30):
        np.testing.assert_allclose(tau[i], chain.jacobian(q[i], reference).T @ w[i], rtol=0, atol=1e-12)
    # the same as holding still against the opposite wrench applied by the environment
    for i in range(5):
        frame = robot.frame_names[-1]
        held = robot.static_torques(q[i], f_ext={frame: -w[i]}, f_ext_reference=reference)
        np.testing.assert_allclose(robot.wrench_torques(q[i], w[i], reference=reference, gravity=True), held,
                                   rtol=0, atol=1e-10)
    # one wrench for a batch of configurations, a batch of wrenches for one configuration
    assert np.array_equal(robot.wrench_torques(q, w[0], reference=reference)[3],
                          robot.wrench_torques(q[3], w[0], reference=reference))
    assert np.array_equal(robot.wrench_torques(q[0], w, reference=reference)[3],
                          robot.wrench_torques(q[0], w[3], reference=reference))


def test_wrench_from_torques_inverts_wrench_torques(arm: tuple[Robot, po.PinChain]) -> None:
    robot, chain = arm
    q, _, _ = po.random_q(chain, 30, seed=23)
    w = np.random.default_rng(24).uniform(-5.0, 5.0, (30, 6))
    for reference in ("local_world_aligned", "local", "world"):
        tau = robot.wrench_torques(q, w, reference=reference)
        back = robot.wrench_from_torques(q, tau, reference=reference)
        assert back.shape == (30, 6)
        for i in range(30):
            j = chain.jacobian(q[i], reference)
            np.testing.assert_allclose(back[i], np.linalg.pinv(j.T) @ tau[i], rtol=0, atol=1e-9)
            np.testing.assert_allclose(back[i], w[i], rtol=0, atol=1e-8 * np.linalg.cond(j))


def test_wrench_from_torques_of_the_planar_arm_is_the_least_squares_wrench() -> None:
    arm = limbkin.robots.planar_2r(1.0, 1.0)
    q = [0.3, 1.2]
    tau = np.array([0.7, -0.4])
    w = arm.wrench_from_torques(q, tau)
    j = arm.jacobian(q)  # 6 × 2: the wrench of minimum norm with Jᵀ w = τ
    np.testing.assert_allclose(j.T @ w, tau, rtol=0, atol=1e-14)
    np.testing.assert_allclose(w, np.linalg.pinv(j.T) @ tau, rtol=0, atol=1e-14)


def lp_force_capacity(a: Array, g: Array, effort: Array) -> float:
    """max α ≥ 0 subject to |α a + g| ≤ effort (scipy's HiGHS): inf if unbounded, 0 if infeasible."""
    res = linprog(c=[-1.0], A_ub=np.concatenate([a, -a])[:, None], b_ub=np.concatenate([effort - g, effort + g]),
                  bounds=[(0.0, None)], method="highs")
    if res.status == 3:
        return math.inf
    if res.status == 2:
        return 0.0
    assert res.status == 0, res.message
    return float(res.x[0])


@pytest.mark.parametrize("gravity", [False, True])
def test_force_capacity_of_the_panda_against_a_linear_program(panda: tuple[Robot, po.PinChain], gravity: bool) -> None:
    robot, chain = panda
    q, _, _ = po.random_q(chain, 60, seed=31)
    d = np.random.default_rng(32).normal(size=(60, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    capacity = robot.force_capacity(q, d, gravity=gravity)
    assert capacity.shape == (60,)
    effort = robot.effort_limits
    np.testing.assert_array_equal(effort, [87, 87, 87, 87, 12, 12, 12])
    data = chain.model.createData()
    for i in range(60):
        jv = chain.jacobian(q[i], "local_world_aligned")[:3]
        g = np.array(pin.computeGeneralizedGravity(chain.model, data, chain.to_pin_q(q[i]))) if gravity else np.zeros(7)
        expected = lp_force_capacity(jv.T @ d[i], g, effort)
        assert capacity[i] == pytest.approx(expected, rel=1e-9), i
        assert capacity[i] > 0.0
        # at the capacity some joint is at its limit, and every joint within it
        tau = capacity[i] * jv.T @ d[i] + g
        assert np.all(np.abs(tau) <= effort * (1 + 1e-9)) and np.isclose(np.abs(tau) / effort, 1.0).any()
        one = robot.force_capacity(q[i], d[i], gravity=gravity)
        assert type(one) is float and one == capacity[i]
    # the direction is normalized: any length gives the same force
    np.testing.assert_allclose(robot.force_capacity(q, 3.0 * d, gravity=gravity), capacity, rtol=1e-14)
    # gravity helps in one direction and hinders in the other: the default includes it
    assert np.array_equal(robot.force_capacity(q, d), robot.force_capacity(q, d, gravity=True))


def test_force_capacity_infinite_along_the_structure_and_zero_when_gravity_is_too_much() -> None:
    one = (ChainBuilder().revolute("j", axis=(0, 0, 1), effort=10.0)
           .frame("hand", origin=np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])).build())
    assert one.force_capacity([0.0], [0.0, 1.0, 0.0], frame="hand") == pytest.approx(10.0, rel=1e-15)
    assert one.force_capacity([0.0], [0.0, -1.0, 0.0], frame="hand") == pytest.approx(10.0, rel=1e-15)
    assert one.force_capacity([0.0], [1.0, 0.0, 0.0], frame="hand") == math.inf  # along the arm
    np.testing.assert_allclose(one.force_capacity([0.0], [[0, 1, 0], [1, 1, 0]], frame="hand"),
                               [10.0, 10.0 * math.sqrt(2.0)], rtol=1e-14)
    # a 2 kg mass 1 m out on a horizontal arm needs 19.62 N·m; the motor has 10
    weak = (ChainBuilder().revolute("j", axis=(0, 1, 0), effort=10.0)
            .body("mass", mass=2.0, com=(1.0, 0.0, 0.0), inertia=np.eye(3) * 0.01)
            .frame("hand", origin=np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])).build())
    assert weak.force_capacity([0.0], [0.0, 0.0, 1.0], frame="hand", gravity=True) == 0.0
    assert weak.force_capacity([0.0], [0.0, 0.0, 1.0], frame="hand", gravity=False) == pytest.approx(10.0)


# ---------------------------------------------------------------------------- bad input


@pytest.fixture(scope="module")
def bad_robot() -> Robot:
    return limbkin.robots.ur5()


Q6 = np.array([0.3, -1.0, 1.2, 0.4, 0.7, 0.5])

# every new analysis entry point, called with its required arguments
ANALYSIS_CALLS: dict[str, Callable[..., Any]] = {
    "singular_values": lambda r, q, **kw: r.singular_values(q, **kw),
    "manipulability": lambda r, q, **kw: r.manipulability(q, **kw),
    "singularity": lambda r, q, **kw: r.singularity(q, **kw),
    "velocity_ellipsoid": lambda r, q, **kw: r.velocity_ellipsoid(q, **kw),
    "force_ellipsoid": lambda r, q, **kw: r.force_ellipsoid(q, **kw),
    "wrench_torques": lambda r, q, **kw: r.wrench_torques(q, np.ones(6), **kw),
    "wrench_from_torques": lambda r, q, **kw: r.wrench_from_torques(q, np.ones(6), **kw),
    "force_capacity": lambda r, q, **kw: r.force_capacity(q, [0.0, 0.0, 1.0], **kw),
}
WITH_TASK = ("singular_values", "manipulability", "singularity", "velocity_ellipsoid", "force_ellipsoid")
WITH_REFERENCE = ("singular_values", "manipulability", "singularity", "wrench_torques", "wrench_from_torques")


@pytest.mark.parametrize("method", ANALYSIS_CALLS)
def test_bad_q_frame_and_options_of_every_analysis_method(bad_robot: Robot, method: str) -> None:
    call = ANALYSIS_CALLS[method]
    r = bad_robot
    for shape in [(5,), (0,), (), (2, 5), (2, 3, 6)]:
        raises(ValueError, re.escape("q: expected shape (6,) or (B, 6), got "), lambda: call(r, np.zeros(shape)))
    nan = Q6.copy()
    nan[3] = np.nan
    raises(ValueError, re.escape("q: NaN or inf at q[3]"), lambda: call(r, nan))
    raises(TypeError, "q: complex", lambda: call(r, Q6.astype(complex)))
    raises(KeyError, 'no frame named "wrist_9_link"', lambda: call(r, Q6, frame="wrist_9_link"))
    if method in WITH_TASK:
        for task in ["planar", [], [0, 0], [6], [-1], [0.5], 3, None, [True], "x" * 2, [0, 1, 2, 3, 4, 5, 0]]:
            raises(ValueError, r"^task: expected \"full\", \"linear\", \"angular\" or a sequence", lambda: call(r, Q6, task=task))
    if method in WITH_REFERENCE:
        raises(ValueError, "^reference: expected", lambda: call(r, Q6, reference="base"))


def test_bad_inputs_of_the_analysis_methods_with_own_widths(bad_robot: Robot) -> None:
    r = bad_robot
    q = r.random_configuration(4, seed=1)
    for shape in [(5,), (7,), (4, 5), (3, 6), (2, 4, 6)]:
        raises(ValueError, r"^wrench: expected shape \(6,\) or \((B|4), 6\)", lambda: r.wrench_torques(q, np.zeros(shape)))
    raises(ValueError, re.escape("wrench: NaN or inf at wrench[2]"),
           lambda: r.wrench_torques(Q6, [0, 0, np.inf, 0, 0, 0]))
    raises(ValueError, re.escape("wrench: expected shape (6,) or (4, 6) like q, got (3, 6)"),
           lambda: r.wrench_torques(q, np.zeros((3, 6))))
    raises(ValueError, re.escape("tau: expected shape (6,) or (B, 6), got (5,)"), lambda: r.wrench_from_torques(Q6, np.zeros(5)))
    raises(ValueError, re.escape("tau: expected shape (4, 6) like q, got (6,)"), lambda: r.wrench_from_torques(q, np.zeros(6)))
    for shape in [(2,), (4,), (4, 2), (3, 3)]:
        raises(ValueError, r"^direction: expected shape \(3,\) or \((B|4), 3\)", lambda: r.force_capacity(q, np.zeros(shape)))
    raises(ValueError, "^direction: must be a finite, non-zero vector", lambda: r.force_capacity(Q6, [0.0, 0.0, 0.0]))
    raises(ValueError, re.escape("direction: NaN or inf at direction[1]"), lambda: r.force_capacity(Q6, [0.0, np.nan, 1.0]))
    raises(ValueError, r"^q: singularity takes one configuration", lambda: r.singularity(q))
    for tol in (-1.0, np.nan, np.inf):
        raises(ValueError, "^tol: must be finite and >= 0", lambda: r.singularity(Q6, tol=tol))


def test_bad_scan_options(bad_robot: Robot) -> None:
    r = bad_robot
    raises(ValueError, "^samples: must be an int >= 0, got -1", lambda: r.singularity_scan(samples=-1))
    raises(ValueError, "^seed: must be an int >= 0, got -5", lambda: r.singularity_scan(samples=10, seed=-5))
    for threshold in (0.0, -1e-3, np.nan, np.inf):
        raises(ValueError, "^threshold: must be finite and > 0", lambda: r.singularity_scan(samples=10, threshold=threshold))
    raises(ValueError, "^joints: index 6 is out of range for a robot with 6 joints",
           lambda: r.singularity_scan(samples=10, joints=[0, 6]))
    raises(ValueError, "^joints: index -1 is out of range", lambda: r.singularity_scan(samples=10, joints=[-1]))
    raises(ValueError, "^joints: expected at least one joint", lambda: r.singularity_scan(samples=10, joints=[]))
    for joints in ("joint1", 3, [1.5], [True]):
        raises(ValueError, "^joints: expected None or a sequence", lambda: r.singularity_scan(samples=10, joints=joints))
    raises(KeyError, 'no joint named "elbow"', lambda: r.singularity_scan(samples=10, joints=["elbow"]))
    raises(KeyError, "no frame named", lambda: r.singularity_scan(samples=10, frame="nope"))
    raises(ValueError, "^task: expected", lambda: r.singularity_scan(samples=10, task="rows"))
