"""Property tests on random serial models: limbkin against Pinocchio and against itself.

Each example is a random URDF tree of ``random_urdf.robots`` (1-12 movable chain joints of
every kind, fixed joints, non-unit and unaligned axes, joints above the base, side
branches, massless links, random valid inertias) loaded by ``Robot.from_urdf_string`` and
by ``pin.buildModelFromXML``; Pinocchio's model is reduced to the chain by
``pin_oracle.reduced_chain`` (every joint off the chain locked at 0, which is how limbkin
documents it freezes them).  On ``STATES`` random states per model (q, q̇, q̈, τ in
[-1, 1], continuous joints in [-π, π]) the tests check

* against Pinocchio: FK of the tip and of every link, the Jacobian and its time derivative
  in the three references, RNEA, g, M, ABA, M⁻¹ (both methods), C, h, the energies, the
  total mass, forward dynamics with the URDF damping and friction, and the joint metadata;
* internal identities: rnea(aba(τ)) = τ, M's columns from RNEA differences, M⁻¹ M = I,
  C q̇ = h − g, Ṁ = C + Cᵀ (so Ṁ − 2C is skew; Ṁ by finite differences), J and J̇ against
  finite differences of FK and J, g = ∂V/∂q, T = ½ q̇ᵀ M q̇ = Σ per-link energies, the
  Lagrange form = RNEA;
* models whose chain moves no inertia: forward dynamics raises ``SingularError``.

Errors are relative: per state ``max|got − want| / max(1, max|want|)``.  Solutions of
linear systems (ABA, M⁻¹) are compared to ``max(RTOL, SOLVE_RTOL · cond(M))`` (their
forward error bound; draws with ``cond(M) > MAX_COND`` are rejected, fewer than 1 in 100).  Finite-difference identities
use Richardson-extrapolated central differences (error O(h⁴)).

A continuous joint without ``<limit>`` once read as effort and velocity limit 0 in limbkin
(+inf in Pinocchio): ``test_continuous_joint_without_limit_is_unbounded`` keeps it fixed.

Reproducible: ``derandomize=True`` and no example database.  ``LIMBKIN_SOAK=1`` allows up
to 32 joints and runs five times as many models (1000, about ten minutes).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import limbkin
import numpy as np
import numpy.typing as npt
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, assume, given, note, settings
from hypothesis import strategies as st

import pin_oracle as po
import random_urdf as ru

Array = npt.NDArray[np.float64]

SOAK = os.environ.get("LIMBKIN_SOAK", "") == "1"
MAX_DOF = 32 if SOAK else 12
EXAMPLES = 1000 if SOAK else 200
STATES = 100
RTOL = 1e-9  # relative error vs Pinocchio and for exact identities
SOLVE_RTOL = 1e-13  # ABA / M⁻¹: relative error per unit of cond(M)
FD_RTOL = 1e-8  # identities through finite differences
MAX_COND = 1e8  # models whose M is worse conditioned somewhere are not drawn
REFS = tuple(po.REFERENCES)

SETTINGS = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
seeds = st.integers(0, 2**32 - 1)


# --- loading ------------------------------------------------------------------------------


@dataclass
class Loaded:
    spec: ru.RandomRobot
    robot: limbkin.Robot
    chain: po.PinChain


def load(spec: ru.RandomRobot) -> Loaded:
    xml = spec.urdf()
    note(xml)
    note(f"base {spec.base!r}, tip {spec.tip!r}, {spec.dof} joints; " + ", ".join(spec.notes))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # valid random models load without a ModelWarning
        robot = limbkin.Robot.from_urdf_string(xml, base=spec.base, tip=spec.tip)
    chain = po.reduced_chain(pin.buildModelFromXML(xml), spec.base, spec.tip)
    # Pinocchio's gravity: limbkin's base-frame gravity expressed in Pinocchio's universe
    data = chain.model.createData()
    pin.framesForwardKinematics(chain.model, data, pin.neutral(chain.model))
    r_base = data.oMf[chain.base_fid].rotation
    chain.model.gravity = pin.Motion(r_base @ robot.gravity, np.zeros(3))
    return Loaded(spec, robot, chain)


@dataclass
class States:
    Q: Array
    QD: Array
    QDD: Array
    TAU: Array


def draw_states(loaded: Loaded, seed: int, n: int = STATES) -> States:
    rng = np.random.default_rng(seed)
    dof = loaded.robot.dof
    span = np.where(loaded.chain.continuous, np.pi, 1.0)
    Q = rng.uniform(-1.0, 1.0, (n, dof)) * span
    return States(Q, *(rng.uniform(-1.0, 1.0, (n, dof)) for _ in range(3)))


class PinQ:
    """Fast limbkin q -> Pinocchio q (continuous joints as (cos, sin)), batched."""

    def __init__(self, chain: po.PinChain) -> None:
        m = chain.model
        self.nq = m.nq
        idx = [m.joints[j].idx_q for j in chain.joint_ids]
        cont = chain.continuous
        self.plain = np.array([i for i, c in zip(idx, cont) if not c], dtype=int)
        self.plain_cols = np.flatnonzero(~cont)
        self.cos = np.array([i for i, c in zip(idx, cont) if c], dtype=int)
        self.cont_cols = np.flatnonzero(cont)
        # the reduced model's velocity order is limbkin's joint order
        assert [m.joints[j].idx_v for j in chain.joint_ids] == list(range(chain.dof))

    def __call__(self, Q: Array) -> Array:
        out = np.empty((Q.shape[0], self.nq))
        out[:, self.plain] = Q[:, self.plain_cols]
        out[:, self.cos] = np.cos(Q[:, self.cont_cols])
        out[:, self.cos + 1] = np.sin(Q[:, self.cont_cols])
        return out


def symmetrized(upper: Array) -> Array:
    upper = np.triu(np.asarray(upper))
    return upper + upper.T - np.diag(np.diag(upper))


def pinocchio_values(loaded: Loaded, s: States, frames: list[str]) -> dict[str, Array]:
    """Everything Pinocchio computes at the states, limbkin's conventions (base frame)."""
    ch = loaded.chain
    model, data = ch.model, ch.model.createData()
    fids = [po.frame_id(model, f) for f in frames]
    base = ch.base_fid
    out: dict[str, list[object]] = {k: [] for k in (
        "poses", "M", "Minv", "C", "g", "h", "rnea", "aba", "T", "V", "fd"
    ) + tuple(f"J/{r}" for r in REFS) + tuple(f"dJ/{r}" for r in REFS)}
    damping, friction = loaded.robot.damping, loaded.robot.friction
    for q, qd, qdd, tau in zip(PinQ(ch)(s.Q), s.QD, s.QDD, s.TAU):
        pin.computeJointJacobiansTimeVariation(model, data, q, qd)  # also kinematics at q, qd
        pin.updateFramePlacements(model, data)
        out["poses"].append([po.pose_in_base(model, data, base, f) for f in fids])
        for r in REFS:
            dj = po.jacobian_dot_in_base(model, data, base, ch.tip_fid, r)
            out[f"dJ/{r}"].append(np.reshape(dj, (6, ch.dof)))
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for r in REFS:
            jac = po.jacobian_in_base(model, data, base, ch.tip_fid, r)
            out[f"J/{r}"].append(np.reshape(jac, (6, ch.dof)))
        out["M"].append(symmetrized(pin.crba(model, data, q)))
        out["Minv"].append(symmetrized(pin.computeMinverse(model, data, q)))
        out["C"].append(np.array(pin.computeCoriolisMatrix(model, data, q, qd)))
        out["g"].append(np.array(pin.computeGeneralizedGravity(model, data, q)))
        out["h"].append(np.array(pin.nonLinearEffects(model, data, q, qd)))
        out["rnea"].append(np.array(pin.rnea(model, data, q, qd, qdd)))
        out["aba"].append(np.array(pin.aba(model, data, q, qd, tau)))
        passive = -damping * qd - friction * np.sign(qd)
        out["fd"].append(np.array(pin.aba(model, data, q, qd, tau + passive)))
        out["T"].append(float(pin.computeKineticEnergy(model, data, q, qd)))
        out["V"].append(float(pin.computePotentialEnergy(model, data, q)))
    return {k: np.array(v, dtype=np.float64) for k, v in out.items()}


# --- comparison helpers -------------------------------------------------------------------


def rel_errors(got: Array, want: Array, scale: Array | None = None) -> Array:
    """Per state (axis 0): max|got - want| / max(1, max|want|) (or / ``scale``)."""
    got, want = np.asarray(got, dtype=np.float64), np.asarray(want, dtype=np.float64)
    assert got.shape == want.shape, (got.shape, want.shape)
    axes = tuple(range(1, want.ndim))
    if scale is None:
        scale = np.maximum(1.0, np.abs(want).max(axis=axes) if axes else np.abs(want))
    diff = np.abs(got - want).max(axis=axes) if axes else np.abs(got - want)
    return np.asarray(diff / scale)


def check(
    what: str, got: Array, want: Array, tol: float | Array = RTOL, scale: Array | None = None
) -> None:
    got, want = np.asarray(got), np.asarray(want)
    assert np.isfinite(want).all(), f"{what}: non-finite reference values"
    assert np.isfinite(got).all(), f"{what}: non-finite limbkin values"
    err = rel_errors(got, want, scale)
    tol_a = np.broadcast_to(np.asarray(tol, dtype=np.float64), err.shape)
    bad = err > tol_a
    note(f"{what}: max relative error {err.max():.2e}")
    if bad.any():
        i = int(np.argmax(err / tol_a))
        raise AssertionError(
            f"{what}: relative error {err[i]:.3e} > {tol_a[i]:.1e} at state {i}; "
            f"{int(bad.sum())}/{len(err)} states fail\n"
            f"got  {np.array2string(got[i], precision=8)}\n"
            f"want {np.array2string(want[i], precision=8)}"
        )


def cond(M: Array) -> Array:
    return np.asarray(np.linalg.cond(M))


def conditioned(loaded: Loaded, s: States) -> Array:
    """cond(M) per state (Pinocchio's CRBA); rejects the rare ill-conditioned draw."""
    data = loaded.chain.model.createData()
    M = np.array([symmetrized(pin.crba(loaded.chain.model, data, q)) for q in PinQ(loaded.chain)(s.Q)])
    c = cond(M)
    note(f"cond(M) up to {c.max():.2e}")
    assume(bool(np.all(c < MAX_COND)))
    return c


# --- limbkin against Pinocchio ------------------------------------------------------------


def test_generator_covers_everything() -> None:
    """The strategy does draw each feature the property tests claim to cover."""
    seen: set[str] = set()

    @settings(SETTINGS, max_examples=EXAMPLES)
    @given(ru.robots(max_dof=MAX_DOF))
    def collect(spec: ru.RandomRobot) -> None:
        for j in spec.chain_joints:
            seen.add("chain/" + j.kind)
            assert j.axis is not None
            n = float(np.linalg.norm(j.axis))
            nonzero = int(np.count_nonzero(j.axis))
            seen.add("axis/non-unit" if abs(n - 1) > 1e-9 else "axis/unit")
            seen.add("axis/unaligned" if nonzero > 1 else "axis/aligned")
            if nonzero == 1 and min(j.axis) < 0:
                seen.add("axis/negative")
            if j.dynamics is not None:
                seen.add("dynamics")
        kinds = {spec.joint(n).kind for n in spec.off_chain_movable}
        seen.update("off-chain/" + k for k in kinds)
        path = spec.path_links()
        if any(j.kind == "fixed" and j.child in path for j in spec.joints):
            seen.add("chain/fixed")
        if spec.base != spec.root:
            seen.add("above-base")
        if any(j.parent in path and j.child not in path for j in spec.joints):
            seen.add("side-branch")
        if any(j.parent == spec.tip for j in spec.joints):
            seen.add("below-tip")
        if any(lk.mass == 0.0 for lk in spec.links if lk.name in path[1:]):
            seen.add("massless-chain-link")
        seen.add(f"dof/{min(spec.dof, 12)}")

    collect()
    want = {f"chain/{k}" for k in ru.KINDS} | {f"off-chain/{k}" for k in ru.MOVABLE}
    want |= {"axis/non-unit", "axis/unit", "axis/unaligned", "axis/aligned", "axis/negative"}
    want |= {"dynamics", "above-base", "side-branch", "below-tip", "massless-chain-link"}
    want |= {"dof/1", "dof/12"}
    assert want <= seen, want - seen


@SETTINGS
@given(spec=ru.robots(max_dof=MAX_DOF), seed=seeds)
def test_random_model_against_pinocchio(spec: ru.RandomRobot, seed: int) -> None:
    loaded = load(spec)
    robot, chain = loaded.robot, loaded.chain
    dof = robot.dof
    # metadata
    assert dof == chain.dof == spec.dof
    assert robot.joint_names == chain.joint_names == list(spec.chain)
    assert robot.base_name == spec.base and robot.tip_name == spec.tip
    kinds = [j.kind for j in spec.chain_joints]
    assert robot.joint_types == kinds
    lower, upper = chain.limits
    np.testing.assert_array_equal(robot.lower_limits, lower)
    np.testing.assert_array_equal(robot.upper_limits, upper)
    for j, lo, hi in zip(spec.chain_joints, robot.lower_limits, robot.upper_limits):
        if j.kind == "continuous":
            assert lo == -np.inf and hi == np.inf
        else:
            assert j.limit is not None and (lo, hi) == j.limit[:2]
    # effort and velocity limits: as written, or unbounded without a <limit> element
    has = np.array([j.limit is not None for j in spec.chain_joints])
    assert (robot.effort_limits[~has] == np.inf).all() and (robot.velocity_limits[~has] == np.inf).all()
    lim = np.array([j.limit for j in spec.chain_joints if j.limit is not None]).reshape(-1, 4)
    np.testing.assert_array_equal(robot.effort_limits[has], lim[:, 2])
    np.testing.assert_array_equal(robot.velocity_limits[has], lim[:, 3])
    np.testing.assert_array_equal(robot.effort_limits[has], chain.model.effortLimit[has])
    np.testing.assert_array_equal(robot.velocity_limits[has], chain.model.velocityLimit[has])
    dyn = [j.dynamics or (0.0, 0.0) for j in spec.chain_joints]
    np.testing.assert_array_equal(robot.damping, [d[0] for d in dyn])
    np.testing.assert_array_equal(robot.friction, [d[1] for d in dyn])
    moving = sum(chain.model.inertias[j].mass for j in chain.joint_ids)
    assert abs(robot.total_mass - moving) <= 1e-12 * max(1.0, moving)

    s = draw_states(loaded, seed)
    c = conditioned(loaded, s)
    frames = [lk.name for lk in spec.links if lk.name in robot.frame_names or lk.name == spec.base]
    assert {lk.name for lk in spec.links} - {spec.base} <= set(robot.frame_names)
    want = pinocchio_values(loaded, s, frames)
    Q, QD, QDD, TAU = s.Q, s.QD, s.QDD, s.TAU

    check("fk(tip)", robot.fk(Q), want["poses"][:, frames.index(spec.tip)])
    for k, name in enumerate(frames):
        check(f"fk({name})", robot.fk(Q, frame=name), want["poses"][:, k])
    for r in REFS:
        check(f"jacobian({r})", robot.jacobian(Q, reference=r), want[f"J/{r}"])
        check(f"jacobian_dot({r})", robot.jacobian_dot(Q, QD, reference=r), want[f"dJ/{r}"])
    check("rnea", robot.rnea(Q, QD, QDD), want["rnea"])
    check("gravity_torques", robot.gravity_torques(Q), want["g"])
    check("nonlinear_effects", robot.nonlinear_effects(Q, QD), want["h"])
    check("mass_matrix", robot.mass_matrix(Q), want["M"])
    check("coriolis_matrix", robot.coriolis_matrix(Q, QD), want["C"])
    check("kinetic_energy", robot.kinetic_energy(Q, QD), want["T"])
    # potential energies differ by a constant (Pinocchio's universe vs our base frame)
    dV = robot.potential_energy(Q) - robot.potential_energy(Q[:1])
    check("potential_energy differences", dV, want["V"] - want["V"][0])
    solve_tol = np.maximum(RTOL, SOLVE_RTOL * c)
    check("aba", robot.aba(Q, QD, TAU), want["aba"], solve_tol)
    check("forward_dynamics", robot.forward_dynamics(Q, QD, TAU), want["fd"], solve_tol)
    for method in ("auto", "aba", "cholesky"):
        check(f"minv({method})", robot.minv(Q, method=method), want["Minv"], solve_tol)
    # the default "auto": the unrolled Cholesky kernels up to 8 joints, ABA beyond (1–12 here)
    np.testing.assert_array_equal(robot.minv(Q), robot.minv(Q, method="cholesky" if robot.dof <= 8 else "aba"))


CONTINUOUS_NO_LIMIT = """<robot name="c">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
  <joint name="t" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="1 0 0"/></joint>
</robot>
"""


def test_continuous_joint_without_limit_is_unbounded() -> None:
    """Found by this file: a joint without <limit> read urdf-rs's zeros (effort and velocity
    0, so force_capacity said 0 N); now unbounded, as in Pinocchio."""
    robot = limbkin.Robot.from_urdf_string(CONTINUOUS_NO_LIMIT)
    model = pin.buildModelFromXML(CONTINUOUS_NO_LIMIT)
    np.testing.assert_array_equal(model.effortLimit, [np.inf])
    np.testing.assert_array_equal(model.velocityLimit, [np.inf])
    assert robot.force_capacity([0.0], [0.0, 1.0, 0.0], gravity=False) > 0.0
    np.testing.assert_array_equal(robot.effort_limits, model.effortLimit)
    np.testing.assert_array_equal(robot.velocity_limits, model.velocityLimit)


# --- limbkin against itself ---------------------------------------------------------------


def richardson(f: Callable[[float], Array], h: float) -> Array:
    """d/dε f(ε) at 0 by central differences, Richardson-extrapolated (error O(h⁴))."""
    d1 = (f(h) - f(-h)) / (2 * h)
    d2 = (f(h / 2) - f(-h / 2)) / h
    return (4 * d2 - d1) / 3


def twist_from_poses(T: Array, dT: Array) -> Array:
    """[ṗ; ω] (base axes) from a pose T and its derivative dT (batched)."""
    R = T[..., :3, :3]
    w_hat = dT[..., :3, :3] @ np.swapaxes(R, -1, -2)
    w = np.stack([w_hat[..., 2, 1], w_hat[..., 0, 2], w_hat[..., 1, 0]], axis=-1)
    return np.concatenate([dT[..., :3, 3], w], axis=-1)


def to_reference(T: Array, lwa: Array, reference: str) -> Array:
    """A frame twist (local_world_aligned, (..., 6)) in ``reference``."""
    R, p = T[..., :3, :3], T[..., :3, 3]
    v, w = lwa[..., :3], lwa[..., 3:]
    if reference == "local_world_aligned":
        return lwa
    if reference == "local":
        Rt = np.swapaxes(R, -1, -2)
        return np.concatenate([(Rt @ v[..., None])[..., 0], (Rt @ w[..., None])[..., 0]], -1)
    assert reference == "world"  # velocity of the point at the base origin
    return np.concatenate([v + np.cross(p, w), w], axis=-1)


@SETTINGS
@given(spec=ru.robots(max_dof=MAX_DOF), seed=seeds)
def test_random_model_identities(spec: ru.RandomRobot, seed: int) -> None:
    loaded = load(spec)
    robot = loaded.robot
    dof, n = robot.dof, STATES
    s = draw_states(loaded, seed)
    c = conditioned(loaded, s)
    Q, QD, QDD, TAU = s.Q, s.QD, s.QDD, s.TAU
    M = robot.mass_matrix(Q)
    Mnorm = np.abs(M).max(axis=(1, 2))
    h, g = robot.nonlinear_effects(Q, QD), robot.gravity_torques(Q)

    # the batches (four states at a time where the model has DH frames) are bit for bit
    # the single calls; 101 states: full groups and a remainder
    Qf, QDf, QDDf = (np.concatenate([x, x[:1]]) for x in (Q, QD, QDD))
    for name, batch_call, single_call in (
        ("rnea", lambda: robot.rnea(Qf, QDf, QDDf), lambda i: robot.rnea(Qf[i], QDf[i], QDDf[i])),
        ("nonlinear_effects", lambda: robot.nonlinear_effects(Qf, QDf), lambda i: robot.nonlinear_effects(Qf[i], QDf[i])),
        ("gravity_torques", lambda: robot.gravity_torques(Qf), lambda i: robot.gravity_torques(Qf[i])),
        ("mass_matrix", lambda: robot.mass_matrix(Qf), lambda i: robot.mass_matrix(Qf[i])),
    ):
        np.testing.assert_array_equal(batch_call(), np.stack([single_call(i) for i in range(len(Qf))]),
                                      err_msg=f"{name}: batch against single calls")
    # rnea(q, qd, aba(q, qd, tau)) == tau
    qdd = robot.aba(Q, QD, TAU)
    scale = np.maximum.reduce([np.ones(n), np.abs(TAU).max(1), np.abs(h).max(1),
                               Mnorm * np.abs(qdd).max(1)])
    check("rnea(aba(tau))", robot.rnea(Q, QD, qdd), TAU, scale=scale)
    # M's columns from RNEA differences: rnea(q, 0, e_i) - rnea(q, 0, 0)
    E = np.eye(dof)
    Qr = np.repeat(Q, dof, axis=0)
    cols = robot.rnea(Qr, np.zeros_like(Qr), np.tile(E, (n, 1))).reshape(n, dof, dof)
    M_rnea = np.swapaxes(cols - g[:, None, :], 1, 2)
    check("M from rnea columns", M_rnea, M,
          scale=np.maximum(1.0, np.maximum(Mnorm, np.abs(g).max(1))))
    np.testing.assert_array_equal(M, np.swapaxes(M, 1, 2))
    assert np.all(np.linalg.eigvalsh(M)[:, 0] > 0), "M is not positive definite"
    # M⁻¹ M = I
    I = np.broadcast_to(np.eye(dof), M.shape)
    for method in ("auto", "aba", "cholesky"):
        Minv = robot.minv(Q, method=method)
        np.testing.assert_array_equal(Minv, np.swapaxes(Minv, 1, 2), err_msg=f"minv({method}) not symmetric")
        check(f"minv({method}) @ M", Minv @ M, I, np.maximum(RTOL, SOLVE_RTOL * c))
    # Euler-Lagrange form
    C = robot.coriolis_matrix(Q, QD)
    check("C qd = h - g", np.einsum("bij,bj->bi", C, QD), h - g, scale=np.maximum(1.0, np.abs(h).max(1)))
    tau = robot.rnea(Q, QD, QDD)
    check("lagrange_torques = rnea", robot.lagrange_torques(Q, QD, QDD), tau)
    check("M qdd + C qd + g = rnea",
          np.einsum("bij,bj->bi", M, QDD) + np.einsum("bij,bj->bi", C, QD) + g, tau)
    # Ṁ = C + Cᵀ (Ṁ − 2C skew), Ṁ along qd
    Mdot = richardson(lambda e: robot.mass_matrix(Q + e * QD), 1e-3)
    check("Mdot = C + C^T", Mdot, C + np.swapaxes(C, 1, 2), FD_RTOL)
    N = Mdot - 2 * C
    check("Mdot - 2C skew", N + np.swapaxes(N, 1, 2), np.zeros_like(N), FD_RTOL,
          scale=np.maximum(1.0, np.abs(C).max(axis=(1, 2))))
    # energies
    T = robot.kinetic_energy(Q, QD)
    check("T = qd M qd / 2", T, 0.5 * np.einsum("bi,bij,bj->b", QD, M, QD))
    check("sum of per-link energies", robot.kinetic_energy_per_link(Q, QD).sum(axis=1), T)
    assert np.all(robot.kinetic_energy_per_link(Q, QD) >= -1e-14)
    dV = np.stack([richardson(lambda e, i=i: robot.potential_energy(Q + e * E[i]), 1e-3)
                   for i in range(dof)], axis=1)
    check("g = dV/dq", dV, g, FD_RTOL)
    # Jacobian against finite differences of FK, column by column, in each reference
    Tq = robot.fk(Q)
    Qc = np.repeat(Q, dof, axis=0)
    Ec = np.tile(E, (n, 1))
    dT = richardson(lambda e: robot.fk(Qc + e * Ec), 1e-3).reshape(n, dof, 4, 4)
    lwa_cols = twist_from_poses(np.repeat(Tq[:, None], dof, axis=1), dT)  # (n, dof, 6)
    for r in REFS:
        fd = np.swapaxes(to_reference(Tq[:, None], lwa_cols, r), 1, 2)
        check(f"jacobian({r}) = d fk / dq", robot.jacobian(Q, reference=r), fd, FD_RTOL)
        # J qd is the frame velocity of fk(q + t qd)
        dTv = richardson(lambda e: robot.fk(Q + e * QD), 1e-3)
        v = to_reference(Tq, twist_from_poses(Tq, dTv), r)
        check(f"jacobian({r}) qd = fk velocity", np.einsum("bij,bj->bi", robot.jacobian(Q, reference=r), QD),
              v, FD_RTOL)
        dJ = richardson(lambda e: robot.jacobian(Q + e * QD, reference=r), 1e-3)
        check(f"jacobian_dot({r}) = dJ/dt", robot.jacobian_dot(Q, QD, reference=r), dJ, FD_RTOL)
        # the fused batch (four states at a time where it can) is bit for bit the two calls,
        # for every frame; 101 states: full groups and a remainder
        Qf = np.concatenate([Q, Q[:1]])
        for frame in robot.frame_names:
            pose, jac = robot.fk_jacobian(Qf, frame=frame, reference=r)
            np.testing.assert_array_equal(pose, robot.fk(Qf, frame=frame), err_msg=f"fk_jacobian pose {frame} {r}")
            np.testing.assert_array_equal(jac, robot.jacobian(Qf, frame=frame, reference=r),
                                          err_msg=f"fk_jacobian Jacobian {frame} {r}")


# --- singular models ----------------------------------------------------------------------


@settings(SETTINGS, max_examples=max(20, EXAMPLES // 5))
@given(spec=ru.massless_robots(max_dof=min(MAX_DOF, 8)), seed=seeds)
def test_chain_moving_no_inertia_is_singular(spec: ru.RandomRobot, seed: int) -> None:
    """Every link carried by a chain joint is massless: M = 0."""
    loaded = load(spec)
    robot = loaded.robot
    s = draw_states(loaded, seed, 10)
    np.testing.assert_array_equal(robot.mass_matrix(s.Q), 0.0)
    for q, qd, tau in zip(s.Q, s.QD, s.TAU):
        with pytest.raises(limbkin.SingularError):
            robot.aba(q, qd, tau)
        with pytest.raises(limbkin.SingularError):
            robot.forward_dynamics(q, qd, tau)
        for method in ("auto", "aba", "cholesky"):
            with pytest.raises(limbkin.SingularError):
                robot.minv(q, method=method)
    with pytest.raises(limbkin.SingularError):  # batched
        robot.aba(s.Q, s.QD, s.TAU)
    with pytest.raises(limbkin.SingularError):
        robot.simulate(s.Q[0], s.QD[0], 0.01, 1e-3)
    # the inverse problems stay well defined: nothing moves, no torque
    np.testing.assert_array_equal(robot.rnea(s.Q, s.QD, s.QDD), 0.0)
    np.testing.assert_array_equal(robot.gravity_torques(s.Q), 0.0)


@settings(SETTINGS, max_examples=max(20, EXAMPLES // 5))
@given(spec=ru.massless_robots(max_dof=min(MAX_DOF, 8), only_last=True), seed=seeds)
def test_last_joint_moving_no_inertia_is_singular(spec: ru.RandomRobot, seed: int) -> None:
    """Only the links carried by the last chain joint are massless: M is singular."""
    loaded = load(spec)
    robot = loaded.robot
    s = draw_states(loaded, seed, 10)
    for q, qd, tau in zip(s.Q, s.QD, s.TAU):
        with pytest.raises(limbkin.SingularError):
            robot.aba(q, qd, tau)
        for method in ("auto", "aba", "cholesky"):
            with pytest.raises(limbkin.SingularError):
                robot.minv(q, method=method)
    with pytest.raises(limbkin.SingularError):
        robot.simulate(s.Q[0], s.QD[0], 0.01, 1e-3, method="semi_implicit_euler")
