"""The Euler–Lagrange form and the energies on every catalogue robot (limbkin against itself)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import limbkin
from robots_catalog import CATALOG, RobotEntry

N = 200


@pytest.fixture(scope="module", params=CATALOG, ids=str)
def robot(request: pytest.FixtureRequest) -> limbkin.Robot:
    entry: RobotEntry = request.param
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", limbkin.ModelWarning)
        return limbkin.Robot.from_urdf(str(entry.urdf), base=entry.base, tip=entry.tip)


def states(robot: limbkin.Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    q = robot.random_configuration(N, seed=8)
    return q, rng.uniform(-2, 2, q.shape), rng.uniform(-2, 2, q.shape)


def test_lagrange_torques_equal_rnea(robot: limbkin.Robot) -> None:
    q, qd, qdd = states(robot)
    lag = robot.lagrange_torques(q, qd, qdd)
    tau = robot.rnea(q, qd, qdd)
    assert np.abs(tau).max() > 1e-2
    np.testing.assert_allclose(lag, tau, rtol=0, atol=1e-10 * max(1.0, float(np.abs(tau).max())))
    # and from the matrices themselves: M q̈ + C q̇ + g
    m, c, g = robot.mass_matrix(q), robot.coriolis_matrix(q, qd), robot.gravity_torques(q)
    np.testing.assert_allclose(np.einsum("bij,bj->bi", m, qdd) + np.einsum("bij,bj->bi", c, qd) + g, tau,
                               rtol=0, atol=1e-10 * max(1.0, float(np.abs(tau).max())))


def test_kinetic_energy_per_link_sums_to_half_qd_m_qd(robot: limbkin.Robot) -> None:
    q, qd, _ = states(robot)
    per_link = robot.kinetic_energy_per_link(q, qd)
    assert per_link.shape == (N, robot.dof)
    assert np.all(per_link >= -1e-12)
    total = robot.kinetic_energy(q, qd)
    m = robot.mass_matrix(q)
    np.testing.assert_allclose(per_link.sum(axis=1), total, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(0.5 * np.einsum("bi,bij,bj->b", qd, m, qd), total, rtol=1e-12, atol=1e-12)


def test_rk4_energy_error_is_small_and_fourth_order(robot: limbkin.Robot) -> None:
    """Without damping or friction the total energy is conserved: RK4's error is tiny, or
    (for arms with very light gripper links, where the dynamics are stiff) it shrinks
    like dt⁴ when the step is halved."""
    for name in robot.joint_names:
        robot.set_joint_dynamics(name, damping=0.0, friction=0.0)
    q0 = robot.random_configuration(seed=3)
    qd0 = np.random.default_rng(4).uniform(-1, 1, robot.dof)
    scale = max(1.0, float(robot.kinetic_energy(q0, qd0)))

    def drift(dt: float) -> float:
        run = robot.simulate(q0, qd0, 0.2, dt)
        energy = robot.kinetic_energy(run["q"], run["qd"]) + robot.potential_energy(run["q"])
        return float(np.abs(energy - energy[0]).max()) / scale

    coarse, fine = drift(1e-3), drift(5e-4)
    assert fine < 1e-8 or coarse / fine > 12.0, (coarse, fine)
