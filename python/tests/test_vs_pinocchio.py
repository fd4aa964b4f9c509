"""limbkin against Pinocchio on every catalogue robot.

For each robot chain (``robots_catalog.CATALOG``) and each algorithm -- FK of
the tip and of every named frame, Jacobian and Jacobian time derivative in
the three references, and their batched forms -- ``N`` random configurations
within the joint limits are compared with the oracle of ``pin_oracle.py``
(itself checked by ``test_oracle.py``) to an absolute error of ``TOL``.
Shapes and dtypes are asserted exactly, so a transposed or mis-shaped result
fails even where values would happen to agree.
"""

from __future__ import annotations

import warnings

import limbkin
import numpy as np
import numpy.typing as npt
import pytest

import pin_oracle as po
from robots_catalog import CATALOG, RobotEntry

N = 200
TOL = 1e-10
REFS = tuple(po.REFERENCES)  # "local", "world", "local_world_aligned"

Array = npt.NDArray[np.float64]


@pytest.fixture(scope="module", params=CATALOG, ids=str)
def entry(request: pytest.FixtureRequest) -> RobotEntry:
    e: RobotEntry = request.param
    return e


@pytest.fixture(scope="module")
def oracle(entry: RobotEntry) -> po.PinChain:
    return po.pinocchio_chain(entry)


@pytest.fixture(scope="module")
def robot(entry: RobotEntry) -> limbkin.Robot:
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
def samples(entry: RobotEntry, oracle: po.PinChain) -> tuple[Array, Array]:
    """(Q, QD): N configurations within the limits, N velocities in [-2, 2]."""
    Q, _, _ = po.random_q(oracle, N, po.seed_for(entry, "q"))
    QD = np.random.default_rng(po.seed_for(entry, "qd")).uniform(-2.0, 2.0, Q.shape)
    return Q, QD


def checked(x: object, shape: tuple[int, ...]) -> Array:
    """``x`` must be a float64 numpy array of exactly ``shape``."""
    assert isinstance(x, np.ndarray), type(x)
    assert x.dtype == np.float64, x.dtype
    assert x.shape == shape, f"shape {x.shape}, expected {shape}"
    return x


def assert_matches(got: list[Array], want: list[Array], what: str) -> None:
    expected = np.stack(want)
    assert np.abs(expected).max() > 1e-3, f"{what}: degenerate oracle values"
    np.testing.assert_allclose(np.stack(got), expected, rtol=0, atol=TOL, err_msg=what)


def test_chain_metadata(robot: limbkin.Robot, oracle: po.PinChain) -> None:
    assert robot.dof == oracle.dof
    assert list(robot.joint_names) == oracle.joint_names
    frame_names = list(robot.frame_names)
    assert all(isinstance(n, str) for n in frame_names)
    assert set(oracle.link_names) <= set(frame_names), "every link of the chain is a frame"
    lower, upper = oracle.limits  # continuous joints: -inf / +inf
    for got, want in ((robot.lower_limits, lower), (robot.upper_limits, upper)):
        np.testing.assert_allclose(checked(got, (oracle.dof,)), want, rtol=0, atol=1e-12)


def test_fk_tip(robot: limbkin.Robot, oracle: po.PinChain, samples: tuple[Array, Array]) -> None:
    Q, _ = samples
    got = [checked(robot.fk(q, frame=None), (4, 4)) for q in Q]
    assert_matches(got, [oracle.fk(q) for q in Q], "fk(tip)")


def test_fk_frames(robot: limbkin.Robot, oracle: po.PinChain, samples: tuple[Array, Array]) -> None:
    """Every limbkin frame that Pinocchio also knows (at least all chain links)."""
    Q, _ = samples
    names = [n for n in robot.frame_names if oracle.has_frame(n)]
    assert set(oracle.link_names) <= set(names)
    for name in names:
        got = [checked(robot.fk(q, frame=name), (4, 4)) for q in Q]
        assert_matches(got, [oracle.fk(q, name) for q in Q], f"fk({name!r})")


@pytest.mark.parametrize("reference", REFS)
def test_jacobian(
    robot: limbkin.Robot, oracle: po.PinChain, samples: tuple[Array, Array], reference: str
) -> None:
    Q, _ = samples
    got = [checked(robot.jacobian(q, frame=None, reference=reference), (6, oracle.dof)) for q in Q]
    assert_matches(got, [oracle.jacobian(q, reference) for q in Q], f"jacobian({reference})")


@pytest.mark.parametrize("reference", REFS)
def test_jacobian_dot(
    robot: limbkin.Robot, oracle: po.PinChain, samples: tuple[Array, Array], reference: str
) -> None:
    Q, QD = samples
    got = [
        checked(robot.jacobian_dot(q, qd, frame=None, reference=reference), (6, oracle.dof))
        for q, qd in zip(Q, QD)
    ]
    want = [oracle.jacobian_dot(q, qd, reference) for q, qd in zip(Q, QD)]
    assert_matches(got, want, f"jacobian_dot({reference})")


def test_batched_fk(robot: limbkin.Robot, samples: tuple[Array, Array]) -> None:
    Q, _ = samples
    batch = checked(robot.fk(Q, frame=None), (N, 4, 4))
    assert np.array_equal(batch, np.stack([robot.fk(q, frame=None) for q in Q]))


@pytest.mark.parametrize("reference", REFS)
def test_batched_jacobian(
    robot: limbkin.Robot, samples: tuple[Array, Array], reference: str
) -> None:
    Q, _ = samples
    batch = checked(robot.jacobian(Q, frame=None, reference=reference), (N, 6, robot.dof))
    single = [robot.jacobian(q, frame=None, reference=reference) for q in Q]
    assert np.array_equal(batch, np.stack(single))


@pytest.mark.parametrize("reference", REFS)
def test_batched_jacobian_dot(
    robot: limbkin.Robot, samples: tuple[Array, Array], reference: str
) -> None:
    Q, QD = samples
    batch = checked(robot.jacobian_dot(Q, QD, frame=None, reference=reference), (N, 6, robot.dof))
    single = [robot.jacobian_dot(q, qd, frame=None, reference=reference) for q, qd in zip(Q, QD)]
    assert np.array_equal(batch, np.stack(single))
