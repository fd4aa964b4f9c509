"""The lecture's worked examples, computed by limbkin (``python -m limbkin demo``).

Every number printed comes from the library; the expected values from the slides are
printed beside them and checked, so the demo fails loudly if the library drifts.
"""

from __future__ import annotations

import math
from typing import TextIO

import numpy as np
import numpy.typing as npt

from limbkin import path, robots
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


def _slide_speeds(q: npt.NDArray[np.float64], vx: float, vy: float) -> npt.NDArray[np.float64]:
    """The slide's joint speeds of the planar 2R arm (l1 = l2 = 1) for a tip velocity."""
    c1, s1, c12, s12, s2 = math.cos(q[0]), math.sin(q[0]), math.cos(q[0] + q[1]), math.sin(q[0] + q[1]), math.sin(q[1])
    return np.array([(c12 * vx + s12 * vy) / s2, -((c1 + c12) * vx + (s1 + s12) * vy) / s2])


def jacobian_at_work(out: TextIO) -> None:
    out.write("\n5. The Jacobian put to work: inverses, singularities, statics, resolved-rate control\n")
    rp = robots.rp_polar()
    _check(out, "RP arm at q = (0, 0.5 m): qdot for (xdot, ydot) = (1, 1) m/s  [joint_velocities, inverse]",
           rp.joint_velocities([0.0, 0.5], [1.0, 1.0], task=[0, 1], method="inverse"), np.array([2.0, 1.0]))
    _check(out, "RRP arm at q = (0, -90 deg, 2): qdot for v = (0, 4, 2)  [joint_velocities, inverse]",
           robots.rrp().joint_velocities([0.0, -math.pi / 2, 2.0], [0.0, 4.0, 2.0], task="linear", method="inverse"),
           np.array([2.0, -1.0, 0.0]))
    arm = robots.planar_2r(1.0, 1.0)
    q1 = 0.4
    rep = arm.singularity([q1, 0.0], task=[0, 1])
    _check(out, "2R arm stretched (q2 = 0, points A and D): rank, manipulability", [rep.rank, rep.manipulability],
           [1.0, 0.0])
    lost = rep.lost_directions[:, 0] * np.sign(rep.lost_directions[0, 0])
    _check(out, "   the direction the tip cannot move in: along the arm, (c1, s1)", lost,
           np.array([math.cos(q1), math.sin(q1)]))
    rep = arm.singularity([q1, math.pi], task=[0, 1])
    null = rep.null_motions[:, 0] * np.sign(rep.null_motions[0, 0])
    _check(out, "2R arm folded (q2 = pi, point B): joint 1 alone moves nothing", null, np.array([1.0, 0.0]), tol=1e-9)
    scan = arm.singularity_scan(samples=2000, threshold=1e-8, joints=[1], task=[0, 1], seed=1)
    _check(out, "singularity scan over q2 finds |q2| = 0 and pi", sorted({round(abs(float(q[1])), 6) for q in scan.q}),
           [0.0, round(math.pi, 6)], tol=1e-6)
    q = np.array([0.3, 0.9])
    c12 = math.cos(q.sum())
    _check(out, "pressing 1 N along -y: tau = J^T f  [wrench_torques]", arm.wrench_torques(q, [0, -1, 0, 0, 0, 0]),
           np.array([-(math.cos(q[0]) + c12), -c12]))

    out.write("    the path A (2, 0) -> B (eps, 0) -> C (0, eps) -> D (0, 2) at 1 m/s, eps = 0.05, dt = 1 ms,\n"
              "    from the lecture's first sample q = (0.01, -0.02) rad:\n")
    eps = 0.05
    a, b, c = (2 * math.cos(0.01), 0.0), (eps, 0.0), (0.0, eps)
    d_exact, dt = (0.0, 2 * math.cos(0.01)), 1e-3  # the exact inverse stops just before D
    exact = arm.follow_path([0.01, -0.02], path.waypoints([a, b, c, d_exact], speed=1.0), dt, method="inverse",
                            gain=0.0, task=[0, 1])
    # the tip velocity of each segment, at 1 m/s
    corners = np.array([a, b, c, d_exact])
    lengths = np.linalg.norm(np.diff(corners, axis=0), axis=1)
    ends = np.cumsum(lengths)
    worst = 0.0
    for t, qk, qdk in zip(exact.t[:-1], exact.q[:-1], exact.qd[:-1]):
        seg = min(int(np.searchsorted(ends, t, side="right")), 2)
        v = (corners[seg + 1] - corners[seg]) / lengths[seg]
        worst = max(worst, float(np.max(np.abs(qdk - _slide_speeds(qk, v[0], v[1])) / (1 + np.abs(qdk)))))
    _check(out, "   exact inverse: qdot = the slide's formulas at every sample (largest relative deviation)",
           worst, 0.0, tol=1e-9)
    eps_damping = 0.05
    adaptive = arm.follow_path([0.01, -0.02], path.waypoints([a, b, c, (0.0, 2.0)], speed=1.0), dt,
                               method="adaptive", threshold=eps_damping, damping=eps_damping, gain=10.0, task=[0, 1])
    out.write("      segment      exact max|qdot|   adaptive max|qdot|   adaptive max tracking error\n")
    for name, lo, hi in [("near A", 0.0, 0.1), ("A -> B", 0.1, 1.9), ("B -> C", 1.9, 2.1),
                         ("C -> D", 2.1, 3.85), ("near D", 3.85, 4.1)]:
        e = (exact.t >= lo) & (exact.t < hi)
        m = (adaptive.t >= lo) & (adaptive.t < hi)
        out.write(f"      {name:9s} {np.abs(exact.qd[e]).max():14.2f} rad/s {np.abs(adaptive.qd[m]).max():14.2f} rad/s"
                  f" {1000 * adaptive.error[m].max():18.2f} mm\n")
    turn = (exact.t > 1.9) & (exact.t < 2.1)
    _check(out, "   q2 where q1dot peaks, turning round between B and C (deg; the slides: almost -180)",
           math.degrees(exact.q[turn][np.argmax(np.abs(exact.qd[turn, 0])), 1]), -180.0, tol=5.0)
    bound = 1.0 / eps_damping
    cmd = np.linalg.norm(np.gradient(adaptive.x_desired[:, :2], dt, axis=0), axis=1) + 10.0 * adaptive.error
    _check(out, f"   adaptive damping (eps = lambda_max = {eps_damping}): |qdot| <= |xdot_cmd| / eps everywhere",
           bool(np.all(np.linalg.norm(adaptive.qd, axis=1) <= bound * cmd * (1 + 1e-9) + 1e-12)), True)


def run(out: TextIO) -> None:
    out.write("limbkin demo: the lecture's worked examples, computed by the library\n")
    rp_polar(out)
    rrp(out)
    planar_2r(out)
    dynamics(out)
    jacobian_at_work(out)
    out.write("\nall worked examples agree with the slides\n")
