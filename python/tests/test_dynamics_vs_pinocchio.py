"""limbkin's dynamics against Pinocchio on every catalogue robot.

For each chain of ``robots_catalog.CATALOG`` and each algorithm -- RNEA (with and
without external wrenches in the three references), gravity / nonlinear / static
torques, CRBA, M^-1 (ABA-based and Cholesky), the Coriolis matrix, ABA (and
``forward_dynamics`` = ABA + the URDF joints' damping/friction), kinetic and potential
energy, joint reaction wrenches, total mass and the batched forms -- ``N`` random states
(q within the limits, qd and qdd in [-2, 2], tau in [-10, 10], random wrenches) are
compared with Pinocchio on the reduced model of ``pin_oracle.py``.

Errors are RELATIVE: per state, ``max|got - want| / max(1, max|want|)`` must stay
below ``RTOL`` (energies: the same with the scalar).  Shapes and dtypes are asserted
exactly, and the oracle values are checked to be far from anything a wrong sign, a
transposed matrix or a swapped reference frame would give (see ``assert_distinct``).

Pinocchio's universe vs. our base frame
---------------------------------------
limbkin expresses everything in the chain's *base link* frame, with gravity
``robot.gravity`` (default (0, 0, -9.81)) given in that frame.  Pinocchio works in its
universe, in which the base link sits at the constant placement ``oMb``.  Every robot of
the catalogue happens to have ``oMb.rotation == I`` (two have an offset), so a mistake in
the mapping below would go unnoticed; to make the comparisons mean something, the
oracle model used here is a copy whose universe is moved by a random rigid transform
``X`` (every joint and frame attached to the universe is pre-multiplied by ``X``), so
``oMb = X . oMb_urdf`` has a generic rotation.  Then, for the two programs to describe
the same physics:

* Pinocchio's ``model.gravity`` is set to ``R_b @ g_ours`` (our base-frame gravity
  expressed in the universe) for ALL dynamics comparisons;
* wrenches given in the base frame ("world": base axes, moment about the base origin;
  "local_world_aligned": base axes, moment about the frame origin) are mapped with
  ``oMb`` / the base-relative frame rotation before being handed to Pinocchio (which
  wants each joint's wrench in that joint's frame), see ``PinDyn.fext``;
* base-frame outputs (joint reaction wrenches in "world" / "local_world_aligned") are
  mapped back with ``oMb^-1``;
* potential energies differ by a constant: ours is ``V = -sum m g.c`` with ``c`` in the
  base frame, Pinocchio's is ``-sum m (R_b g).(R_b c + p_b) = V - m_tot (R_b g).p_b``
  with ``m_tot`` the mass of the moving bodies (Pinocchio sums joints 1..n only).  The
  test checks that constant explicitly AND compares differences V(q1) - V(q2), which do
  not depend on it.

``test_oracle_universe_move_is_invisible`` checks on Pinocchio alone that this moved,
re-gravitated model gives the same torques, mass matrix and joint wrenches as the
original reduced model with the original gravity.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Callable, Mapping
from typing import Literal

import limbkin
import numpy as np
import numpy.typing as npt
import pinocchio as pin
import pytest

import pin_oracle as po
from robots_catalog import CATALOG, RobotEntry

N = 200  # random states per robot and algorithm
B = 50  # batch size of the batched-vs-single checks
RTOL = 1e-9  # max relative error vs Pinocchio
ROUNDTRIP_TOL = 1e-10  # rnea(q, qd, aba(q, qd, tau)) == tau (relative)
DISTINCT = 1e-6  # a wrong sign / transpose / frame must move the result by this much (relative)
Reference = Literal["local", "world", "local_world_aligned"]
REFS: tuple[Reference, ...] = ("local", "world", "local_world_aligned")
SITES = ("tip", "middle", "tip+middle")

Array = npt.NDArray[np.float64]
Wrenches = dict[str, npt.ArrayLike]  # limbkin's f_ext

#: largest relative error seen per (robot, quantity): filled by ``assert_rel`` for reports
MAX_ERR: dict[tuple[str, str], float] = {}


# --- the oracle: Pinocchio's reduced chain in a moved universe ----------------------------


def random_se3(rng: np.random.Generator) -> pin.SE3:
    """A rigid transform with a generic rotation and an offset of a few decimetres."""
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    rot = pin.Quaternion(*quat).toRotationMatrix()  # (w, x, y, z)
    return pin.SE3(rot, rng.uniform(-0.5, 0.5, 3))


def moved_universe(model: pin.Model, X: pin.SE3) -> pin.Model:
    """Copy of ``model`` with everything attached to the universe placed by ``X``."""
    moved = pin.Model(model)
    for j in range(1, moved.njoints):
        if moved.parents[j] == 0:
            moved.jointPlacements[j] = X * moved.jointPlacements[j]
    for i in range(1, len(moved.frames)):  # frame 0 is the universe itself
        frame = moved.frames[i]
        if frame.parentJoint == 0:
            frame.placement = X * frame.placement
            moved.frames[i] = frame
    return moved


class PinDyn:
    """Pinocchio dynamics of one chain in limbkin's conventions (q index order, base frame)."""

    def __init__(self, chain: po.PinChain, gravity_base: Array, X: pin.SE3) -> None:
        self.chain = chain
        self.model = moved_universe(chain.model, X)
        self.data = self.model.createData()
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        self.oMb = pin.SE3(self.data.oMf[chain.base_fid])  # constant: the base is fixed
        self.set_gravity(gravity_base)
        # our q index -> Pinocchio velocity index (identity for the reduced models, but generic)
        self.cols = np.array([self.model.joints[j].idx_v for j in chain.joint_ids])
        inertias = self.model.inertias
        self.moving_mass = float(sum(inertias[j].mass for j in range(1, self.model.njoints)))

    def set_gravity(self, gravity_base: Array) -> None:
        """Pinocchio's gravity := our base-frame gravity expressed in Pinocchio's universe."""
        g = self.oMb.rotation @ np.asarray(gravity_base, dtype=np.float64)
        self.model.gravity = pin.Motion(g, np.zeros(3))

    # conversions
    def q(self, q: Array) -> Array:
        return self.chain.to_pin_q(q)

    def v(self, x: Array) -> Array:
        out = np.zeros(self.model.nv)
        out[self.cols] = x
        return out

    def vec(self, x: Array) -> Array:
        return np.asarray(x)[self.cols]

    def mat(self, m: Array) -> Array:
        return np.asarray(m)[np.ix_(self.cols, self.cols)]

    def fid(self, name: str) -> int:
        return po.frame_id(self.model, name)

    def b_m_f(self, fid: int) -> pin.SE3:
        """Placement of frame ``fid`` in the base frame (after updateFramePlacements)."""
        return self.oMb.actInv(self.data.oMf[fid])

    def fext(
        self, q: Array, wrenches: Mapping[str, npt.ArrayLike], reference: str
    ) -> pin.StdVec_Force:
        """Pinocchio's per-joint external forces (joint frames) for limbkin's ``f_ext``."""
        pin.framesForwardKinematics(self.model, self.data, self.q(q))
        out = pin.StdVec_Force()
        for _ in range(self.model.njoints):
            out.append(pin.Force.Zero())
        for name, w in wrenches.items():
            fid = self.fid(name)
            frame = self.model.frames[fid]
            force = pin.Force(np.asarray(w, dtype=np.float64))
            if reference == "local":  # frame axes, about the frame origin
                in_joint = frame.placement.act(force)
            elif reference == "local_world_aligned":  # base axes, about the frame origin
                rot = self.b_m_f(fid).rotation
                local = pin.Force(rot.T @ force.linear, rot.T @ force.angular)
                in_joint = frame.placement.act(local)
            elif reference == "world":  # base axes, about the base origin
                in_universe = self.oMb.act(force)
                in_joint = self.data.oMi[frame.parentJoint].actInv(in_universe)
            else:
                raise ValueError(reference)
            out[frame.parentJoint] = out[frame.parentJoint] + in_joint
        return out

    # algorithms, our index order
    def rnea(self, q: Array, qd: Array, qdd: Array, fext: pin.StdVec_Force | None = None) -> Array:
        args = (self.model, self.data, self.q(q), self.v(qd), self.v(qdd))
        tau = pin.rnea(*args) if fext is None else pin.rnea(*args, fext)
        return self.vec(tau)

    def joint_wrenches(self, q: Array, reference: str) -> Array:
        """(dof, 6) ``data.f`` of the chain joints after ``rnea`` at ``q``, limbkin's references."""
        pin.forwardKinematics(self.model, self.data, self.q(q))  # pin.rnea leaves oMi alone
        rows = []
        for j in self.chain.joint_ids:
            f = self.data.f[j]
            if reference == "local":
                rows.append(f.vector)
            else:
                b_m_i = self.oMb.actInv(self.data.oMi[j])
                if reference == "world":
                    rows.append(b_m_i.act(f).vector)
                else:
                    rot = b_m_i.rotation
                    rows.append(np.concatenate([rot @ f.linear, rot @ f.angular]))
        return np.array(rows)

    def gravity(self, q: Array) -> Array:
        return self.vec(pin.computeGeneralizedGravity(self.model, self.data, self.q(q)))

    def nle(self, q: Array, qd: Array) -> Array:
        return self.vec(pin.nonLinearEffects(self.model, self.data, self.q(q), self.v(qd)))

    def static(self, q: Array, fext: pin.StdVec_Force) -> Array:
        return self.vec(pin.computeStaticTorque(self.model, self.data, self.q(q), fext))

    def mass_matrix(self, q: Array) -> Array:
        return self.mat(symmetrized(pin.crba(self.model, self.data, self.q(q))))

    def minv(self, q: Array) -> Array:
        return self.mat(symmetrized(pin.computeMinverse(self.model, self.data, self.q(q))))

    def coriolis(self, q: Array, qd: Array) -> Array:
        return self.mat(pin.computeCoriolisMatrix(self.model, self.data, self.q(q), self.v(qd)))

    def aba(self, q: Array, qd: Array, tau: Array, fext: pin.StdVec_Force | None = None) -> Array:
        args = (self.model, self.data, self.q(q), self.v(qd), self.v(tau))
        return self.vec(pin.aba(*args) if fext is None else pin.aba(*args, fext))

    def kinetic(self, q: Array, qd: Array) -> float:
        return float(pin.computeKineticEnergy(self.model, self.data, self.q(q), self.v(qd)))

    def potential(self, q: Array) -> float:
        return float(pin.computePotentialEnergy(self.model, self.data, self.q(q)))

    def potential_offset(self) -> float:
        """``V_ours - V_pin``: ``m_tot * g_pin . p_base`` (see the module docstring)."""
        return self.moving_mass * float(self.model.gravity.linear @ self.oMb.translation)


def symmetrized(upper: Array) -> Array:
    """Full matrix from Pinocchio's upper triangle (M = triu + triu.T - diag)."""
    upper = np.triu(np.asarray(upper))
    return upper + upper.T - np.diag(np.diag(upper))


# --- fixtures -------------------------------------------------------------------------------


@pytest.fixture(scope="module", params=CATALOG, ids=str)
def entry(request: pytest.FixtureRequest) -> RobotEntry:
    e: RobotEntry = request.param
    return e


@pytest.fixture(scope="module")
def oracle(entry: RobotEntry) -> po.PinChain:
    return po.pinocchio_chain(entry)


def load_robot(entry: RobotEntry) -> limbkin.Robot:
    # vendor URDFs may carry doubtful inertias: they load, with a ModelWarning naming the link
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", limbkin.ModelWarning)
        r = limbkin.Robot.from_urdf(str(entry.urdf), base=entry.base, tip=entry.tip)
    for w in caught:
        assert issubclass(w.category, limbkin.ModelWarning), w
        assert 'link "' in str(w.message), w
    assert len(caught) == len(r.diagnostics)
    return r


@pytest.fixture(scope="module")
def robot(entry: RobotEntry) -> limbkin.Robot:
    r = load_robot(entry)
    np.testing.assert_array_equal(r.gravity, [0.0, 0.0, -9.81])
    return r


@pytest.fixture(scope="module")
def pdyn(entry: RobotEntry, oracle: po.PinChain, robot: limbkin.Robot) -> PinDyn:
    X = random_se3(np.random.default_rng(po.seed_for(entry, "universe")))
    p = PinDyn(oracle, robot.gravity, X)
    assert np.abs(p.oMb.rotation - np.eye(3)).max() > 0.1, "the moved universe must be rotated"
    # limbkin's joint models carry no armature; Pinocchio's URDF models neither
    assert np.array_equal(robot.armature, np.zeros(robot.dof))
    assert np.array_equal(p.model.armature, np.zeros(p.model.nv))
    return p


class States:
    """``N`` random states of one robot (limbkin parametrisation)."""

    def __init__(self, entry: RobotEntry, oracle: po.PinChain) -> None:
        def rng(salt: str) -> np.random.Generator:
            return np.random.default_rng(po.seed_for(entry, "dyn/" + salt))

        self.Q, _, _ = po.random_q(oracle, N, po.seed_for(entry, "dyn/q"))
        self.Q2, _, _ = po.random_q(oracle, N, po.seed_for(entry, "dyn/q2"))
        shape = self.Q.shape
        self.QD = rng("qd").uniform(-2.0, 2.0, shape)
        self.QDD = rng("qdd").uniform(-2.0, 2.0, shape)
        self.TAU = rng("tau").uniform(-10.0, 10.0, shape)
        # one random wrench per state and site: forces in [-20, 20] N, moments in [-5, 5] N m
        lim = np.array([20.0, 20.0, 20.0, 5.0, 5.0, 5.0])
        self.W = {s: rng("w/" + s).uniform(-lim, lim, (N, 6)) for s in ("tip", "middle")}


@pytest.fixture(scope="module")
def states(entry: RobotEntry, oracle: po.PinChain) -> States:
    return States(entry, oracle)


@pytest.fixture(scope="module")
def sites(entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn) -> dict[str, str]:
    """Link frames that carry the external wrenches: the tip link and a middle moving link."""
    moving = [
        link
        for link in pdyn.chain.link_names
        if pdyn.model.frames[pdyn.fid(link)].parentJoint != 0
    ]
    middle = moving[(len(moving) - 1) // 2]
    assert entry.tip in moving and middle != entry.tip
    assert {entry.tip, middle} <= set(robot.frame_names)
    return {"tip": entry.tip, "middle": middle}


def wrenches_at(site: str, sites: dict[str, str], states: States, i: int) -> Wrenches:
    """limbkin's ``f_ext`` dict of state ``i`` for ``site`` ("tip", "middle", "tip+middle")."""
    return {sites[s]: states.W[s][i] for s in site.split("+")}


# --- comparison helpers ---------------------------------------------------------------------


def checked(x: object, shape: tuple[int, ...]) -> Array:
    """``x`` must be a float64 numpy array of exactly ``shape``."""
    assert isinstance(x, np.ndarray), type(x)
    assert x.dtype == np.float64, x.dtype
    assert x.shape == shape, f"shape {x.shape}, expected {shape}"
    return x


def rel_errors(got: Array, want: Array) -> Array:
    """Per state (axis 0): max|got - want| / max(1, max|want|)."""
    got, want = np.asarray(got, dtype=np.float64), np.asarray(want, dtype=np.float64)
    assert got.shape == want.shape, (got.shape, want.shape)
    axes = tuple(range(1, want.ndim))
    scale = np.maximum(1.0, np.abs(want).max(axis=axes)) if axes else np.maximum(1.0, np.abs(want))
    diff = np.abs(got - want).max(axis=axes) if axes else np.abs(got - want)
    return np.asarray(diff / scale)


def assert_rel(
    got: list[Array] | Array, want: list[Array] | Array, what: str, key: str, tol: float = RTOL
) -> None:
    got_a, want_a = np.asarray(got, dtype=np.float64), np.asarray(want, dtype=np.float64)
    assert np.isfinite(want_a).all(), f"{what}: non-finite oracle values"
    assert np.abs(want_a).max() > 1e-3, f"{what}: degenerate oracle values (all ~0)"
    err = rel_errors(got_a, want_a)
    worst = int(np.argmax(err))
    MAX_ERR[(key, what)] = max(MAX_ERR.get((key, what), 0.0), float(err[worst]))
    assert err[worst] <= tol, (
        f"{what}: max relative error {err[worst]:.3e} > {tol:g} at state {worst}; "
        f"{int((err > tol).sum())}/{len(err)} states fail\n"
        f"got  {np.array2string(got_a[worst], precision=6)}\n"
        f"want {np.array2string(want_a[worst], precision=6)}"
    )


def assert_distinct(want: Array, wrong: Array, what: str) -> None:
    """The oracle tells ``want`` from a plausible mistake ``wrong`` (sign, transpose, frame)."""
    err = rel_errors(wrong, want)
    assert err.max() > DISTINCT, f"{what}: the oracle cannot tell this mistake apart"


def stacked(f: Callable[[int], Array]) -> Array:
    return np.stack([np.asarray(f(i)) for i in range(N)])


# --- oracle self-checks (Pinocchio only) ----------------------------------------------------


def test_oracle_universe_move_is_invisible(
    oracle: po.PinChain, pdyn: PinDyn, states: States, sites: dict[str, str]
) -> None:
    """The moved universe + rotated gravity is the same physics as the original model."""
    model = pin.Model(oracle.model)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    r_native = data.oMf[oracle.base_fid].rotation  # the identity for today's catalogue
    model.gravity = pin.Motion(r_native @ np.array([0.0, 0.0, -9.81]), np.zeros(3))
    tip = sites["tip"]
    q_ref = states.Q2[0]
    V0_ref = pin.computePotentialEnergy(model, data, oracle.to_pin_q(q_ref))
    for i in range(20):
        q, qd, qdd = states.Q[i], states.QD[i], states.QDD[i]
        w = states.W["tip"][i]
        # the same physical wrench, given in frame axes: Pinocchio's own convention
        fid = po.frame_id(model, tip)
        fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            fext.append(pin.Force.Zero())
        fext[model.frames[fid].parentJoint] = model.frames[fid].placement.act(pin.Force(w))
        args = (model, data, oracle.to_pin_q(q), pdyn.v(qd), pdyn.v(qdd))
        tau0 = pdyn.vec(pin.rnea(*args, fext))
        f0 = np.array([data.f[j].vector for j in oracle.joint_ids])
        tau1 = pdyn.rnea(q, qd, qdd, pdyn.fext(q, {tip: w}, "local"))
        f1 = pdyn.joint_wrenches(q, "local")
        np.testing.assert_allclose(tau1, tau0, rtol=0, atol=1e-10 * max(1, np.abs(tau0).max()))
        np.testing.assert_allclose(f1, f0, rtol=0, atol=1e-10 * max(1, np.abs(f0).max()))
        M0 = symmetrized(pin.crba(model, data, oracle.to_pin_q(q)))
        np.testing.assert_allclose(pdyn.mass_matrix(q), pdyn.mat(M0), rtol=0, atol=1e-12)
        dV0 = pin.computePotentialEnergy(model, data, oracle.to_pin_q(q)) - V0_ref
        dV1 = pdyn.potential(q) - pdyn.potential(q_ref)
        assert abs(dV1 - dV0) <= 1e-10 * max(1.0, abs(dV0))
        # the three references of one physical wrench agree once mapped
        pin.framesForwardKinematics(pdyn.model, pdyn.data, pdyn.q(q))
        b_m_f = pdyn.b_m_f(pdyn.fid(tip))
        w_lwa = np.concatenate([b_m_f.rotation @ w[:3], b_m_f.rotation @ w[3:]])
        w_world = b_m_f.act(pin.Force(w)).vector
        for ref, wr in (("local_world_aligned", w_lwa), ("world", w_world)):
            tau_r = pdyn.rnea(q, qd, qdd, pdyn.fext(q, {tip: wr}, ref))
            np.testing.assert_allclose(tau_r, tau1, rtol=0, atol=1e-10 * max(1, np.abs(tau1).max()))


def test_oracle_external_wrench_is_jacobian_transpose(
    oracle: po.PinChain, pdyn: PinDyn, states: States, sites: dict[str, str]
) -> None:
    """rnea(f_ext) = rnea - J^T w, with the frame Jacobian of the same reference."""
    for site in ("tip", "middle"):
        name = sites[site]
        for ref in REFS:
            for i in range(10):
                q, qd, qdd, w = states.Q[i], states.QD[i], states.QDD[i], states.W[site][i]
                jac = oracle.jacobian(q, ref, name)  # base-frame expressed, chain order
                want = pdyn.rnea(q, qd, qdd) - jac.T @ w
                got = pdyn.rnea(q, qd, qdd, pdyn.fext(q, {name: w}, ref))
                atol = 1e-9 * max(1, np.abs(want).max())
                np.testing.assert_allclose(got, want, rtol=0, atol=atol)


# --- inverse dynamics -----------------------------------------------------------------------


def test_rnea(entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States) -> None:
    n = robot.dof
    S = states
    got = stacked(lambda i: checked(robot.rnea(S.Q[i], S.QD[i], S.QDD[i]), (n,)))
    want = stacked(lambda i: pdyn.rnea(S.Q[i], S.QD[i], S.QDD[i]))
    assert_distinct(want, -want, "rnea sign")
    assert_rel(got, want, "rnea", entry.id)


@pytest.mark.parametrize("reference", REFS)
@pytest.mark.parametrize("site", SITES)
def test_rnea_f_ext(
    entry: RobotEntry,
    robot: limbkin.Robot,
    pdyn: PinDyn,
    states: States,
    sites: dict[str, str],
    site: str,
    reference: Reference,
) -> None:
    n, S = robot.dof, states

    def ours(i: int) -> Array:
        f_ext = wrenches_at(site, sites, S, i)
        return checked(
            robot.rnea(S.Q[i], S.QD[i], S.QDD[i], f_ext=f_ext, f_ext_reference=reference), (n,)
        )

    def theirs(i: int, ref: Reference = reference, sign: float = 1.0) -> Array:
        f_ext = {k: sign * np.asarray(v) for k, v in wrenches_at(site, sites, S, i).items()}
        return pdyn.rnea(S.Q[i], S.QD[i], S.QDD[i], pdyn.fext(S.Q[i], f_ext, ref))

    want = stacked(theirs)
    no_wrench = stacked(lambda i: pdyn.rnea(S.Q[i], S.QD[i], S.QDD[i]))
    assert_distinct(want, no_wrench, "f_ext ignored")
    assert_distinct(want, stacked(lambda i: theirs(i, sign=-1.0)), "f_ext sign")
    # a swapped reference must show -- checked where the tip carries a wrench: a middle link
    # on the first joint's axis can be blind to it (double pendulum: link1 rotates about x
    # around its own origin, so its "local" and "local_world_aligned" Jacobians coincide)
    if "tip" in site:
        for other in REFS:
            if other != reference:
                assert_distinct(want, stacked(lambda i: theirs(i, other)), f"f_ext in {other}")
    assert_rel(stacked(ours), want, f"rnea f_ext {site} {reference}", entry.id)


def test_rnea_f_ext_batched(
    robot: limbkin.Robot, states: States, sites: dict[str, str]
) -> None:
    """(B, 6) wrenches with a (B, dof) batch equal the single calls."""
    S = states
    f_ext: Wrenches = {sites["tip"]: S.W["tip"][:B], sites["middle"]: S.W["middle"][:B]}
    for ref in REFS:
        batch = checked(
            robot.rnea(S.Q[:B], S.QD[:B], S.QDD[:B], f_ext=f_ext, f_ext_reference=ref),
            (B, robot.dof),
        )
        single = [
            robot.rnea(
                S.Q[i], S.QD[i], S.QDD[i], f_ext=wrenches_at("tip+middle", sites, S, i),
                f_ext_reference=ref,
            )
            for i in range(B)
        ]
        assert np.array_equal(batch, np.stack(single)), ref


def test_gravity_torques(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    S = states
    got = stacked(lambda i: checked(robot.gravity_torques(S.Q[i]), (robot.dof,)))
    want = stacked(lambda i: pdyn.gravity(S.Q[i]))
    assert_distinct(want, -want, "gravity sign")
    assert_rel(got, want, "gravity_torques", entry.id)
    # and the batched call, and g = rnea(q, 0, 0)
    assert np.array_equal(checked(robot.gravity_torques(S.Q), (N, robot.dof)), got)
    zero = np.zeros_like(S.Q)
    assert_rel(robot.rnea(S.Q, zero, zero), want, "rnea(q, 0, 0)", entry.id)


def test_nonlinear_effects(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    S = states
    got = stacked(lambda i: checked(robot.nonlinear_effects(S.Q[i], S.QD[i]), (robot.dof,)))
    want = stacked(lambda i: pdyn.nle(S.Q[i], S.QD[i]))
    gravity = stacked(lambda i: pdyn.gravity(S.Q[i]))
    assert_distinct(want, gravity, "nonlinear effects without the velocity terms")
    assert_distinct(want, 2 * gravity - want, "velocity terms with the wrong sign")
    assert_rel(got, want, "nonlinear_effects", entry.id)


@pytest.mark.parametrize("reference", REFS)
def test_static_torques(
    entry: RobotEntry,
    robot: limbkin.Robot,
    pdyn: PinDyn,
    states: States,
    sites: dict[str, str],
    reference: Reference,
) -> None:
    S, n = states, robot.dof
    site = "tip+middle"
    got = stacked(
        lambda i: checked(
            robot.static_torques(
                S.Q[i], f_ext=wrenches_at(site, sites, S, i), f_ext_reference=reference
            ),
            (n,),
        )
    )
    want = stacked(
        lambda i: pdyn.static(S.Q[i], pdyn.fext(S.Q[i], wrenches_at(site, sites, S, i), reference))
    )
    gravity = stacked(lambda i: pdyn.gravity(S.Q[i]))
    assert_distinct(want, gravity, "static torques without the wrenches")
    assert_distinct(want, 2 * gravity - want, "static torques, wrench sign")
    assert_rel(got, want, f"static_torques {reference}", entry.id)
    # without wrenches: the gravity torques
    no_wrench = stacked(lambda i: checked(robot.static_torques(S.Q[i]), (n,)))
    assert_rel(no_wrench, gravity, "static_torques no f_ext", entry.id)


# --- joint-space inertia and Coriolis -------------------------------------------------------


def test_mass_matrix(entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States) -> None:
    S, n = states, robot.dof
    got = stacked(lambda i: checked(robot.mass_matrix(S.Q[i]), (n, n)))
    want = stacked(lambda i: pdyn.mass_matrix(S.Q[i]))
    upper_only = np.triu(want)
    assert_distinct(want, upper_only, "upper triangle only")  # n >= 2: off-diagonal terms
    assert np.array_equal(got, np.swapaxes(got, 1, 2)), "M must be exactly symmetric"
    assert np.linalg.eigvalsh(got).min() > 0, "M must be positive definite"
    assert_rel(got, want, "mass_matrix", entry.id)


@pytest.mark.parametrize("method", ("auto", "aba", "cholesky"))
def test_minv(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States,
    method: Literal["auto", "aba", "cholesky"],
) -> None:
    S, n = states, robot.dof
    got = stacked(lambda i: checked(robot.minv(S.Q[i], method=method), (n, n)))
    want = stacked(lambda i: pdyn.minv(S.Q[i]))
    assert np.array_equal(got, np.swapaxes(got, 1, 2)), "M^-1 must be exactly symmetric"
    assert_distinct(want, stacked(lambda i: pdyn.mass_matrix(S.Q[i])), "M instead of M^-1")
    assert_rel(got, want, f"minv {method}", entry.id)
    eye = np.broadcast_to(np.eye(n), want.shape)
    M = stacked(lambda i: robot.mass_matrix(S.Q[i]))
    assert_rel(got @ M, eye, f"minv {method} @ M", entry.id)
    batch = checked(robot.minv(S.Q[:B], method=method), (B, n, n))
    assert np.array_equal(batch, got[:B])


def test_coriolis_matrix(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    S, n = states, robot.dof
    got = stacked(lambda i: checked(robot.coriolis_matrix(S.Q[i], S.QD[i]), (n, n)))
    want = stacked(lambda i: pdyn.coriolis(S.Q[i], S.QD[i]))
    assert_distinct(want, np.swapaxes(want, 1, 2), "C transposed")
    assert_distinct(want, -want, "C sign")
    assert_rel(got, want, "coriolis_matrix", entry.id)
    # C qd = h - g (both from Pinocchio)
    h_minus_g = stacked(lambda i: pdyn.nle(S.Q[i], S.QD[i]) - pdyn.gravity(S.Q[i]))
    assert_rel(np.einsum("bij,bj->bi", got, S.QD), h_minus_g, "C qd = h - g", entry.id)


# --- forward dynamics -----------------------------------------------------------------------


def test_aba(entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States) -> None:
    S, n = states, robot.dof
    got = stacked(lambda i: checked(robot.aba(S.Q[i], S.QD[i], S.TAU[i]), (n,)))
    want = stacked(lambda i: pdyn.aba(S.Q[i], S.QD[i], S.TAU[i]))
    assert_distinct(want, stacked(lambda i: pdyn.aba(S.Q[i], S.QD[i], -S.TAU[i])), "tau sign")
    assert_rel(got, want, "aba", entry.id)
    # inverse of inverse dynamics
    back = stacked(lambda i: robot.rnea(S.Q[i], S.QD[i], got[i]))
    assert_rel(back, S.TAU, "rnea(aba(tau)) == tau", entry.id, tol=ROUNDTRIP_TOL)


def test_forward_dynamics(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    """``forward_dynamics`` = ``aba`` plus the URDF joints' damping and Coulomb friction.

    (Since 2cbd187; it was a plain alias of ``aba`` before.)  Pinocchio's ``aba`` is rigid,
    so the oracle adds ``tau_passive = -damping qd - friction sign(qd)`` from Pinocchio's
    own URDF reading (``model.damping`` / ``model.friction``; URDF has no springs).
    """
    S, n = states, robot.dof
    got = stacked(lambda i: checked(robot.forward_dynamics(S.Q[i], S.QD[i], S.TAU[i]), (n,)))
    damping, friction = pdyn.vec(pdyn.model.damping), pdyn.vec(pdyn.model.friction)
    passive = -damping * S.QD - friction * np.sign(S.QD)
    ours_passive = checked(robot.passive_torques(S.Q, S.QD), (N, n))
    want = stacked(lambda i: pdyn.aba(S.Q[i], S.QD[i], S.TAU[i] + passive[i]))
    assert_rel(got, want, "forward_dynamics", entry.id)
    rigid = stacked(lambda i: robot.aba(S.Q[i], S.QD[i], S.TAU[i]))
    if damping.any() or friction.any():
        assert_rel(ours_passive, passive, "passive_torques", entry.id)
        assert_distinct(want, rigid, "passive forces ignored")
    else:  # no passive forces (ur5, kinova, g1, solo12, anymal): exactly aba
        assert not ours_passive.any()
        assert np.array_equal(got, rigid)


@pytest.mark.parametrize("reference", REFS)
def test_aba_f_ext(
    entry: RobotEntry,
    robot: limbkin.Robot,
    pdyn: PinDyn,
    states: States,
    sites: dict[str, str],
    reference: Reference,
) -> None:
    S, n, site = states, robot.dof, "tip+middle"
    got = stacked(
        lambda i: checked(
            robot.aba(
                S.Q[i], S.QD[i], S.TAU[i],
                f_ext=wrenches_at(site, sites, S, i), f_ext_reference=reference,
            ),
            (n,),
        )
    )
    want = stacked(
        lambda i: pdyn.aba(
            S.Q[i], S.QD[i], S.TAU[i], pdyn.fext(S.Q[i], wrenches_at(site, sites, S, i), reference)
        )
    )
    assert_distinct(want, stacked(lambda i: pdyn.aba(S.Q[i], S.QD[i], S.TAU[i])), "f_ext ignored")
    assert_rel(got, want, f"aba f_ext {reference}", entry.id)


# --- energies -------------------------------------------------------------------------------


def test_kinetic_energy(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    S = states
    got = np.array([robot.kinetic_energy(S.Q[i], S.QD[i]) for i in range(N)])
    assert all(isinstance(robot.kinetic_energy(S.Q[i], S.QD[i]), float) for i in range(3))
    want = np.array([pdyn.kinetic(S.Q[i], S.QD[i]) for i in range(N)])
    assert (want > 0).all()
    assert_rel(got, want, "kinetic_energy", entry.id)
    batch = checked(robot.kinetic_energy(S.Q, S.QD), (N,))
    assert np.array_equal(batch, got)
    # T = 1/2 qd^T M qd, with our own M
    M = robot.mass_matrix(S.Q)
    assert_rel(0.5 * np.einsum("bi,bij,bj->b", S.QD, M, S.QD), want, "1/2 qd M qd", entry.id)


def test_potential_energy(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    """Differences V(q1) - V(q2) (frame independent) and the explicit constant offset."""
    S = states
    V1 = np.array([robot.potential_energy(q) for q in S.Q])
    V2 = checked(robot.potential_energy(S.Q2), (N,))
    assert isinstance(robot.potential_energy(S.Q[0]), float)
    P1 = np.array([pdyn.potential(q) for q in S.Q])
    P2 = np.array([pdyn.potential(q) for q in S.Q2])
    dV = P1 - P2
    assert_distinct(dV, -dV, "potential sign")
    assert_rel(V1 - V2, dV, "potential_energy differences", entry.id)
    offset = pdyn.potential_offset()
    assert abs(offset) > 1e-3, "the moved universe must shift Pinocchio's potential"
    assert_rel(V1, P1 + offset, "potential_energy (offset removed)", entry.id)


# --- joint reaction wrenches ----------------------------------------------------------------


@pytest.mark.parametrize("reference", REFS)
def test_joint_reaction_wrenches(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States, reference: Reference
) -> None:
    S, n = states, robot.dof
    got = stacked(
        lambda i: checked(
            robot.joint_reaction_wrenches(S.Q[i], S.QD[i], S.QDD[i], reference=reference), (n, 6)
        )
    )

    def theirs(i: int, ref: Reference = reference) -> Array:
        pdyn.rnea(S.Q[i], S.QD[i], S.QDD[i])
        return pdyn.joint_wrenches(S.Q[i], ref)

    want = stacked(theirs)
    assert_distinct(want, -want, "reaction sign")
    assert_distinct(want, np.concatenate([want[..., 3:], want[..., :3]], axis=-1), "[n; f] order")
    for other in REFS:
        if other != reference:
            assert_distinct(want, stacked(lambda i: theirs(i, other)), f"wrenches in {other}")
    assert_rel(got, want, f"joint_reaction_wrenches {reference}", entry.id)


@pytest.mark.parametrize("reference", REFS)
def test_joint_reaction_wrenches_f_ext(
    entry: RobotEntry,
    robot: limbkin.Robot,
    pdyn: PinDyn,
    states: States,
    sites: dict[str, str],
    reference: Reference,
) -> None:
    """Wrenches given in ``reference``, joint wrenches returned in "local"."""
    S, n, site = states, robot.dof, "tip+middle"
    got = stacked(
        lambda i: checked(
            robot.joint_reaction_wrenches(
                S.Q[i], S.QD[i], S.QDD[i],
                f_ext=wrenches_at(site, sites, S, i), f_ext_reference=reference,
            ),
            (n, 6),
        )
    )

    def theirs(i: int) -> Array:
        fext = pdyn.fext(S.Q[i], wrenches_at(site, sites, S, i), reference)
        pdyn.rnea(S.Q[i], S.QD[i], S.QDD[i], fext)
        return pdyn.joint_wrenches(S.Q[i], "local")

    want = stacked(theirs)
    assert_rel(got, want, f"joint_reaction_wrenches f_ext {reference}", entry.id)


# --- model data -----------------------------------------------------------------------------


def test_total_mass(robot: limbkin.Robot, pdyn: PinDyn) -> None:
    """Mass folded onto the moving bodies (off-chain sub-trees and fixed links included)."""
    assert pdyn.moving_mass > 0
    assert abs(robot.total_mass - pdyn.moving_mass) <= 1e-12 * pdyn.moving_mass


# --- batched == single ----------------------------------------------------------------------


def test_batched_rnea(robot: limbkin.Robot, states: States) -> None:
    S = states
    batch = checked(robot.rnea(S.Q[:B], S.QD[:B], S.QDD[:B]), (B, robot.dof))
    single = np.stack([robot.rnea(S.Q[i], S.QD[i], S.QDD[i]) for i in range(B)])
    assert np.array_equal(batch, single)


def test_batched_aba(robot: limbkin.Robot, states: States) -> None:
    S = states
    batch = checked(robot.aba(S.Q[:B], S.QD[:B], S.TAU[:B]), (B, robot.dof))
    single = np.stack([robot.aba(S.Q[i], S.QD[i], S.TAU[i]) for i in range(B)])
    assert np.array_equal(batch, single)
    batch = checked(robot.forward_dynamics(S.Q[:B], S.QD[:B], S.TAU[:B]), (B, robot.dof))
    single = np.stack([robot.forward_dynamics(S.Q[i], S.QD[i], S.TAU[i]) for i in range(B)])
    assert np.array_equal(batch, single)


def test_batched_mass_matrix(robot: limbkin.Robot, states: States) -> None:
    S, n = states, robot.dof
    batch = checked(robot.mass_matrix(S.Q[:B]), (B, n, n))
    single = np.stack([robot.mass_matrix(S.Q[i]) for i in range(B)])
    assert np.array_equal(batch, single)


def test_batched_others(robot: limbkin.Robot, states: States) -> None:
    S, n = states, robot.dof
    for name, args, shape in (
        ("nonlinear_effects", (S.Q, S.QD), (n,)),
        ("coriolis_matrix", (S.Q, S.QD), (n, n)),
        ("joint_reaction_wrenches", (S.Q, S.QD, S.QDD), (n, 6)),
    ):
        fn = getattr(robot, name)
        batch = checked(fn(*(a[:B] for a in args)), (B, *shape))
        single = np.stack([fn(*(a[i] for a in args)) for i in range(B)])
        assert np.array_equal(batch, single), name


# --- a tilted gravity -----------------------------------------------------------------------


def test_tilted_gravity(
    entry: RobotEntry, robot: limbkin.Robot, pdyn: PinDyn, states: States
) -> None:
    """A non-default ``robot.gravity`` (base frame) is Pinocchio's ``R_b g`` (universe)."""
    g = np.random.default_rng(po.seed_for(entry, "dyn/gravity")).normal(size=3)
    g *= 9.81 / np.linalg.norm(g)
    tilted = copy.deepcopy(robot)
    tilted.gravity = g
    np.testing.assert_array_equal(tilted.gravity, g)
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, -9.81])  # a copy, really
    S = states
    try:
        default = stacked(lambda i: pdyn.gravity(S.Q[i]))
        pdyn.set_gravity(g)
        want = stacked(lambda i: pdyn.gravity(S.Q[i]))
        assert_distinct(want, default, "gravity direction ignored")
        assert_rel(tilted.gravity_torques(S.Q), want, "gravity_torques (tilted g)", entry.id)
        assert_rel(
            tilted.rnea(S.Q, S.QD, S.QDD),
            stacked(lambda i: pdyn.rnea(S.Q[i], S.QD[i], S.QDD[i])),
            "rnea (tilted g)",
            entry.id,
        )
        assert_rel(
            tilted.aba(S.Q, S.QD, S.TAU),
            stacked(lambda i: pdyn.aba(S.Q[i], S.QD[i], S.TAU[i])),
            "aba (tilted g)",
            entry.id,
        )
        dV = np.array([pdyn.potential(a) - pdyn.potential(b) for a, b in zip(S.Q, S.Q2)])
        assert_rel(
            tilted.potential_energy(S.Q) - tilted.potential_energy(S.Q2),
            dV,
            "potential differences (tilted g)",
            entry.id,
        )
        assert_rel(
            tilted.potential_energy(S.Q),
            np.array([pdyn.potential(q) for q in S.Q]) + pdyn.potential_offset(),
            "potential (tilted g, offset removed)",
            entry.id,
        )
    finally:
        pdyn.set_gravity(robot.gravity)
