"""The lecture's worked examples, computed by limbkin (``python -m limbkin demo``).

Every number printed comes from the library; the expected values from the slides are
printed beside them and checked, so the demo fails loudly if the library drifts.
"""

from __future__ import annotations

import math
from typing import TextIO

import numpy as np
import numpy.typing as npt

from limbkin import robots
from limbkin.builder import ChainBuilder

ROWS = [0, 1, 5]  # (x, y, rotation about z) rows of a planar arm's 6 × n Jacobian


def _fmt(x: npt.ArrayLike) -> str:
    a = np.array(x, dtype=float, ndmin=1) + 0.0  # + 0.0 turns -0.0 into 0.0
    scalar = np.ndim(x) == 0
    a[np.abs(a) < 1e-13] = 0.0
    if scalar:
        return f"{a[0]:.6g}"
    if a.ndim == 1:
        return "(" + ", ".join(f"{v:.6g}" for v in a) + ")"
    return "[" + "; ".join(" ".join(f"{v:8.4g}" for v in row) for row in a) + "]"


def _check(out: TextIO, what: str, got: npt.ArrayLike, want: npt.ArrayLike, tol: float = 1e-12) -> None:
    ok = bool(np.allclose(got, want, rtol=0, atol=tol))
    out.write(f"    {what}\n        limbkin {_fmt(got)}\n        slides  {_fmt(want)}   {'ok' if ok else 'MISMATCH'}\n")
    if not ok:
        raise AssertionError(f"{what}: {_fmt(got)} != {_fmt(want)}")


def rp_polar(out: TextIO) -> None:
    out.write("\n1. RP polar arm, x = q2 cos q1, y = q2 sin q1 (velocity kinematics, slides 'Full Manipulator Jacobian')\n")
    arm = robots.rp_polar()
    q, qd = np.array([0.0, 0.5]), np.array([2.0, 1.0])
    j = arm.jacobian(q)[ROWS]
    _check(out, "J(q1=0, q2=0.5 m) rows (x, y, w)", j, np.array([[0.0, 1.0], [0.5, 0.0], [1.0, 0.0]]))
    _check(out, "(xdot, ydot, w) for qdot = (2 rad/s, 1 m/s)", j @ qd, np.array([1.0, 1.0, 2.0]))
    jv = j[:2]
    _check(out, "det J_v = -q2", np.linalg.det(jv), -0.5)
    _check(out, "qdot for (xdot, ydot) = (1, 1) m/s", np.linalg.solve(jv, [1.0, 1.0]), np.array([2.0, 1.0]))
    _check(out, "det J_v at q2 = 0: singular, no joint rates give a tangential velocity",
           np.linalg.det(arm.jacobian([0.3, 0.0])[[0, 1]]), 0.0)


def rrp(out: TextIO) -> None:
    out.write("\n2. RRP arm, DH rows (t1, d=3, a=0, alpha=-90 deg), (t2, 0, 0, -90 deg), (d3, 0, 0, 0)\n")
    arm = robots.rrp()
    l3 = 2.0
    q = np.array([0.0, -math.pi / 2, l3])
    c1, s1, c2, s2 = math.cos(q[0]), math.sin(q[0]), math.cos(q[1]), math.sin(q[1])
    _check(out, "T01", arm.fk(q, frame="link1"),
           np.array([[c1, 0, -s1, 0], [s1, 0, c1, 0], [0, -1, 0, 3], [0, 0, 0, 1]]))
    _check(out, "T02", arm.fk(q, frame="link2"),
           np.array([[c1 * c2, s1, -c1 * s2, 0], [s1 * c2, -c1, -s1 * s2, 0], [-s2, 0, -c2, 3], [0, 0, 0, 1]]))
    _check(out, "tip (-L3 c1 s2, -L3 s1 s2, 3 - L3 c2)", arm.fk(q)[:3, 3],
           np.array([-l3 * c1 * s2, -l3 * s1 * s2, 3 - l3 * c2]))
    j = arm.jacobian(q)
    _check(out, "J_v", j[:3], np.array([[l3 * s1 * s2, -l3 * c1 * c2, -c1 * s2],
                                         [-l3 * c1 * s2, -l3 * s1 * c2, -s1 * s2], [0, l3 * s2, -c2]]))
    _check(out, "J_w", j[3:], np.array([[0, -s1, 0], [0, c1, 0], [1, 0, 0]]))
    qd = np.array([2.0, -1.0, 0.0])
    _check(out, "v for qdot = (2, -1, 0)", j[:3] @ qd, np.array([0.0, 4.0, 2.0]))
    _check(out, "w for qdot = (2, -1, 0)", j[3:] @ qd, np.array([0.0, -1.0, 2.0]))
    jv_inv = np.linalg.inv(j[:3])
    _check(out, "J_v^-1", jv_inv, np.array([[0, 0.5, 0], [0, 0, -0.5], [1, 0, 0]]))
    _check(out, "qdot for v = (0, 4, 2)", jv_inv @ [0.0, 4.0, 2.0], qd)


def planar_2r(out: TextIO) -> None:
    out.write("\n3. Planar 2R limb, G(q) = (l1 c1 + l2 c12, l1 s1 + l2 s12, q1 + q2)\n")
    l1, l2 = 1.0, 1.0
    arm = robots.planar_2r(l1, l2)
    q = np.array([0.4, 0.9])
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q.sum()), math.sin(q.sum())
    t = arm.fk(q)
    _check(out, "G(q) at q = (0.4, 0.9)", np.array([t[0, 3], t[1, 3], math.atan2(t[1, 0], t[0, 0])]),
           np.array([l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, q.sum()]))
    j = arm.jacobian(q)[ROWS]
    _check(out, "J(q)", j, np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12], [1, 1]]))
    _check(out, "det J_v = l1 l2 s2", np.linalg.det(j[:2]), l1 * l2 * math.sin(q[1]))
    j0 = arm.jacobian([q[0], 0.0])[ROWS][:2]
    _check(out, "columns at q2 = 0: (-2 s1, 2 c1), (-s1, c1)", j0.T, np.array([[-2 * s1, 2 * c1], [-s1, c1]]))
    _check(out, "first column at q2 = pi (singular)", arm.jacobian([q[0], math.pi])[ROWS][:2, 0], np.zeros(2))
    out.write("    det J_v along a path A -> B -> C -> D (q2 from 1.5 to -1.5 rad):\n")
    for q2 in np.linspace(1.5, -1.5, 7):
        d = np.linalg.det(arm.jacobian([0.3, q2])[[0, 1]])
        flag = "  <- singular (arm stretched)" if abs(d) < 1e-12 else ""
        out.write(f"      q2 = {q2:+.2f}   det = {d:+.4f}{flag}\n")
    f = np.array([0.0, -1.0])
    tau = j[:2].T @ f
    _check(out, "statics: tau = J^T f for a 1 N force along -y", tau,
           np.array([-(l1 * c1 + l2 * c12), -l2 * c12]))
    # static_torques(q, f_ext) = g(q) - J^T f_ext with f_ext the wrench the environment applies;
    # the limb pushing with f means the environment pushes back with -f (no link masses: g = 0)
    held = arm.static_torques(q, f_ext={"tool": [0, 1, 0, 0, 0, 0]}, f_ext_reference="local_world_aligned")
    _check(out, "same from static_torques with the environment's reaction (0, +1 N)", held, tau)


def dynamics(out: TextIO) -> None:
    out.write("\n4. Dynamics\n")
    m, k, force = 2.0, 50.0, 10.0
    wn = math.sqrt(k / m)
    for zeta, label in ((0.2, "under-damped"), (1.0, "critically damped"), (2.5, "over-damped")):
        b = 2 * zeta * math.sqrt(k * m)
        msd = (ChainBuilder("mass_spring_damper").prismatic("x", axis=(1, 0, 0), damping=b, stiffness=k)
               .body("mass", mass=m, inertia=np.eye(3) * 0.01).build())
        run = msd.simulate([0.0], [0.0], 1.0, 1e-3, torque=force)  # step input F = 10 N
        t = run["t"]
        if zeta < 1:
            wd = wn * math.sqrt(1 - zeta ** 2)
            exact = force / k * (1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta ** 2) * np.sin(wd * t)))
        elif zeta == 1:
            exact = force / k * (1 - np.exp(-wn * t) * (1 + wn * t))
        else:
            s = math.sqrt(zeta ** 2 - 1)
            r1, r2 = -wn * (zeta - s), -wn * (zeta + s)
            exact = force / k * (1 - (r2 * np.exp(r1 * t) - r1 * np.exp(r2 * t)) / (r2 - r1))
        err = float(np.abs(run["q"][:, 0] - exact).max())
        _check(out, f"mass-spring-damper m x'' + b x' + k x = F, {label} (zeta = {zeta}): x(t) at t = 0.25, 0.5, 1 s "
               f"(max error over the run {err:.1e} m)", run["q"][[250, 500, 1000], 0], exact[[250, 500, 1000]], 1e-6)

    mass, length, g = 3.0, 0.8, 9.81
    i0 = mass * length ** 2 / 3
    rod = (ChainBuilder("inverted_pendulum").revolute("theta", axis=(0, 1, 0))
           .body("rod", mass=mass, com=(0, 0, length / 2), inertia=np.diag([mass * length ** 2 / 12] * 2 + [0.0])).build())
    th, thd, thdd = 0.3, 0.5, -1.2
    _check(out, "inverted pendulum -T_A = I0 thdd - m g (l/2) sin th (Newton-Euler)", rod.rnea([th], [thd], [thdd])[0],
           i0 * thdd - mass * g * length / 2 * math.sin(th))
    _check(out, "same by Lagrange (T = I0 thd^2 / 2, V = m g l/2 cos th)", rod.lagrange_torques([th], [thd], [thdd])[0],
           i0 * thdd - mass * g * length / 2 * math.sin(th))
    _check(out, "T and V", np.array([rod.kinetic_energy([th], [thd]), rod.potential_energy([th])]),
           np.array([0.5 * i0 * thd ** 2, mass * g * length / 2 * math.cos(th)]))
    fall = rod.simulate([0.1], [0.0], 0.5, 1e-3)
    out.write(f"    free fall from 0.1 rad: theta(0.5 s) = {fall['q'][-1, 0]:.6f} rad\n")

    m1, m2, l1, lc1, lc2, i1, i2 = 1.5, 0.8, 0.6, 0.3, 0.25, 0.05, 0.02
    arm = (ChainBuilder("two_link").revolute("q1").body("link1", mass=m1, com=(lc1, 0, 0), inertia=np.diag([0.001, i1, i1]))
           .revolute("q2", origin=np.array([[1, 0, 0, l1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]))
           .body("link2", mass=m2, com=(lc2, 0, 0), inertia=np.diag([0.001, i2, i2])).gravity((0, -g, 0)).build())
    q, qd = np.array([0.4, 0.9]), np.array([0.7, -1.1])
    c1, c2, c12, s2 = math.cos(q[0]), math.cos(q[1]), math.cos(q.sum()), math.sin(q[1])
    m11 = m1 * lc1 ** 2 + m2 * (l1 ** 2 + lc2 ** 2 + 2 * l1 * lc2 * c2) + i1 + i2
    m12 = m2 * (lc2 ** 2 + l1 * lc2 * c2) + i2
    h = -m2 * l1 * lc2 * s2
    _check(out, "two-link planar arm M(q) (closed form)", arm.mass_matrix(q), np.array([[m11, m12], [m12, m2 * lc2 ** 2 + i2]]))
    _check(out, "two-link planar arm C(q, qd)", arm.coriolis_matrix(q, qd),
           np.array([[h * qd[1], h * qd.sum()], [-h * qd[0], 0.0]]))
    _check(out, "two-link planar arm g(q)", arm.gravity_torques(q),
           np.array([(m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12, m2 * lc2 * g * c12]))


def run(out: TextIO) -> None:
    out.write("limbkin demo: the lecture's worked examples, computed by the library\n")
    rp_polar(out)
    rrp(out)
    planar_2r(out)
    dynamics(out)
    out.write("\nall worked examples agree with the slides\n")
