"""The documented Python API of ``limbkin.Robot`` and ``limbkin.ChainBuilder``.

Properties; shapes, ``out=`` arrays, input checks (wrong shape, NaN/inf) of every batched
method, read from the declarations (``limbkin._limbkin.BATCHED_METHODS``, one per method in
crates/limbkin-py/src/methods.rs), so that a new method is tested without editing this file;
batched calls equal to single calls bit for bit (serial and parallel paths),
configurations, pickling and multiprocessing, thread safety, the lecture's arms from
ChainBuilder and DH tables, and the doubtful-inertia warning / strict mode. Values are
checked against closed forms here; ``test_vs_pinocchio.py`` compares with Pinocchio.
"""

from __future__ import annotations

import concurrent.futures
import copy
import inspect
import itertools
import math
import multiprocessing
import pathlib
import pickle
import re
import warnings
import xml.etree.ElementTree as ET
from typing import Any, Callable, Mapping

import limbkin
import numpy as np
import numpy.typing as npt
import pytest
from limbkin import ChainBuilder, Robot
from limbkin.builder import transform

from robots_catalog import BY_ID

Array = npt.NDArray[np.float64]

PANDA = BY_ID["panda"]
PARALLEL_THRESHOLD = 256  # batch.rs: rows from which rayon splits the work

# every batched method: name -> its declaration {"name", "inputs" (q first, each (dof,) or
# (B, dof)), "f_ext", "options" (name -> default), "shape" (per state: int, "dof" or
# "dof+k"; () a number), "out"}
BATCHED: dict[str, dict[str, Any]] = {m["name"]: dict(m) for m in limbkin._limbkin.BATCHED_METHODS}
METHODS = tuple(BATCHED)
WITH_OUT = tuple(name for name, m in BATCHED.items() if m["out"])
# values every keyword option of a declaration is tested with
OPTION_VALUES: dict[str, tuple[Any, ...]] = {
    "frame": ("panda_link4", "panda_leftfinger", None),
    "reference": ("local", "world", "local_world_aligned"),
    "method": ("auto", "aba", "cholesky"),
}
State = Mapping[str, Any]  # per-state input name -> value (one state or a batch)


# ---------------------------------------------------------------------------- helpers


@pytest.fixture(scope="module")
def panda() -> Robot:
    return Robot.from_urdf(str(PANDA.urdf), base=PANDA.base, tip=PANDA.tip)


def item_shape(robot: Robot, method: str) -> tuple[int, ...]:
    """Per-state output shape of ``method``, from its declaration."""
    return tuple(d if isinstance(d, int) else robot.dof + int(d.removeprefix("dof") or 0)
                 for d in BATCHED[method]["shape"])


def compute(robot: Robot, method: str, state: State, /, **kwargs: Any) -> Any:
    """``robot.<method>(q, qd, …, **kwargs)`` with the inputs its declaration names (the
    keywords may include an option named ``method``)."""
    return getattr(robot, method)(*(state[name] for name in BATCHED[method]["inputs"]), **kwargs)


def states(robot: Robot, n: int, seed: int) -> dict[str, Array]:
    """``n`` states: configurations ``q`` within the limits, every other input of the
    declarations (qd, qdd, tau …) uniform in [-2, 2]."""
    q = robot.random_configuration(n, seed=seed)
    rng = np.random.default_rng(seed + 1)
    names = sorted({name for m in BATCHED.values() for name in m["inputs"][1:]})
    return {"q": q, **{name: rng.uniform(-2.0, 2.0, q.shape) for name in names}}


def pick(state: State, index: Any) -> dict[str, Any]:
    """The rows ``index`` (an int or a slice) of every input of ``state``."""
    return {name: value[index] for name, value in state.items()}


def samples(robot: Robot, n: int, seed: int) -> tuple[Array, Array]:
    """``n`` configurations within the limits and ``n`` velocities in [-2, 2]."""
    q = robot.random_configuration(n, seed=seed)
    qd = np.random.default_rng(seed + 1).uniform(-2.0, 2.0, q.shape)
    return q, qd


def single_calls(robot: Robot, method: str, state: State, /, **kwargs: Any) -> Array:
    n = len(state["q"])
    return np.stack([compute(robot, method, pick(state, i), **kwargs) for i in range(n)])


def checked(x: object, shape: tuple[int, ...]) -> Array:
    """``x`` must be a C-contiguous float64 numpy array of exactly ``shape`` (a Python float
    for shape ())."""
    if shape == () and type(x) is float:
        return np.asarray(x)
    assert isinstance(x, np.ndarray), type(x)
    assert x.dtype == np.float64, x.dtype
    assert x.shape == shape, f"shape {x.shape}, expected {shape}"
    assert x.flags.c_contiguous
    return x


def rot(axis: str, angle: float) -> Array:
    """4×4 rotation about a coordinate axis."""
    c, s = math.cos(angle), math.sin(angle)
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Array:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def skew(v: Array) -> Array:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


MIXED_URDF = """<robot name="mixed">
  <link name="base"/> <link name="a"/> <link name="b"/> <link name="c"/>
  <joint name="spin" type="continuous">
    <parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit effort="5" velocity="7"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.25" effort="20" velocity="3"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
</robot>"""

# link "c" breaks the triangle inequality of principal moments (1 + 1 < 5)
DOUBTFUL_URDF = MIXED_URDF.replace(
    '<link name="c"/>',
    '<link name="c"><inertial><mass value="1"/>'
    '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="5"/></inertial></link>',
)


# ------------------------------------------------------------------------- properties


def urdf_limits(path: pathlib.Path, joint_names: list[str]) -> dict[str, Array]:
    """The ``<limit>`` attributes of the named joints, read from the URDF text."""
    joints = {j.get("name"): j for j in ET.parse(path).getroot().findall("joint")}
    limits = [joints[name].find("limit") for name in joint_names]
    assert all(limit is not None for limit in limits)
    return {key: np.array([float(limit.get(key, "nan")) for limit in limits if limit is not None])
            for key in ("lower", "upper", "velocity", "effort")}


def test_panda_properties_match_the_urdf(panda: Robot) -> None:
    names = [f"panda_joint{i}" for i in range(1, 8)]
    limit = urdf_limits(PANDA.urdf, names)
    assert panda.dof == 7
    assert panda.name == "panda"
    assert panda.base_name == "panda_link0"
    assert panda.tip_name == "panda_hand"
    assert panda.joint_names == names
    assert panda.joint_types == ["revolute"] * 7
    links = [f"panda_link{i}" for i in range(9)]
    assert panda.frame_names[:9] == links
    assert {"panda_hand", "panda_leftfinger", "panda_rightfinger", "tool"} <= set(panda.frame_names)
    assert len(set(panda.frame_names)) == len(panda.frame_names)
    np.testing.assert_array_equal(checked(panda.lower_limits, (7,)), limit["lower"])
    np.testing.assert_array_equal(checked(panda.upper_limits, (7,)), limit["upper"])
    np.testing.assert_array_equal(checked(panda.velocity_limits, (7,)), limit["velocity"])
    np.testing.assert_array_equal(checked(panda.effort_limits, (7,)), limit["effort"])
    assert panda.diagnostics == []


def test_joint_types_continuous_revolute_prismatic() -> None:
    r = Robot.from_urdf_string(MIXED_URDF)
    assert (r.name, r.base_name, r.tip_name) == ("mixed", "base", "c")
    assert r.joint_names == ["spin", "elbow", "slide"]
    assert r.joint_types == ["continuous", "revolute", "prismatic"]
    np.testing.assert_array_equal(r.lower_limits, [-np.inf, -1.5, 0.0])
    np.testing.assert_array_equal(r.upper_limits, [np.inf, 1.25, 0.2])
    np.testing.assert_array_equal(r.velocity_limits, [7.0, 3.0, 0.5])
    np.testing.assert_array_equal(r.effort_limits, [5.0, 20.0, 100.0])
    # a DH row without limits is continuous too
    assert limbkin.robots.rrp().joint_types == ["continuous", "continuous", "prismatic"]


def test_property_arrays_are_copies(panda: Robot) -> None:
    for name in ("lower_limits", "upper_limits", "velocity_limits", "effort_limits", "gravity", "tool"):
        a = getattr(panda, name)
        before = a.copy()
        a[...] = 123.0
        np.testing.assert_array_equal(getattr(panda, name), before, err_msg=name)


def test_gravity_get_set_and_validation() -> None:
    r = limbkin.robots.planar_2r()
    np.testing.assert_array_equal(checked(r.gravity, (3,)), [0.0, 0.0, -9.81])
    r.gravity = [0, 9, 0]  # ints convert
    np.testing.assert_array_equal(r.gravity, [0.0, 9.0, 0.0])
    r.gravity = np.array([1.5, -2.5, 3.25], dtype=np.float32)
    np.testing.assert_array_equal(r.gravity, [1.5, -2.5, 3.25])
    bad: list[tuple[Any, type[Exception], str]] = [
        ([0.0, 0.0], ValueError, r"gravity: expected shape \(3,\), got \(2,\)"),
        (np.zeros((1, 3)), ValueError, r"gravity: expected shape \(3,\), got \(1, 3\)"),
        ([0.0, np.nan, 0.0], ValueError, r"gravity: NaN or inf at gravity\[1\]"),
        ([0.0, 0.0, -np.inf], ValueError, r"gravity: NaN or inf at gravity\[2\]"),
        ([1j, 0, 0], TypeError, "gravity: complex"),
        ("down", TypeError, "gravity: expected real numbers"),
    ]
    for value, exc, match in bad:
        with pytest.raises(exc, match=match):
            r.gravity = value
        np.testing.assert_array_equal(r.gravity, [1.5, -2.5, 3.25])  # unchanged


def test_setting_tool_moves_fk_by_exactly_link_times_tool(panda: Robot) -> None:
    r = copy.deepcopy(panda)
    q, _ = samples(r, 50, seed=3)
    link = r.fk(q, frame=r.tip_name)
    np.testing.assert_array_equal(r.tool, np.eye(4))
    np.testing.assert_array_equal(r.fk(q), link)  # identity tool: tool frame = tip link
    tool = transform(xyz=(0.01, -0.02, 0.1034), rpy=(0.3, -0.2, np.pi / 4))
    r.tool = tool
    np.testing.assert_array_equal(checked(r.tool, (4, 4)), tool)
    np.testing.assert_array_equal(r.fk(q, frame=r.tip_name), link)  # the link does not move
    np.testing.assert_allclose(r.fk(q), link @ tool, rtol=0, atol=1e-15)
    assert np.abs(r.fk(q) - link).max() > 0.05
    # the tool point's velocity: v_tool = v_link + w x (p_tool - p_link)
    for i in range(5):
        j_link = r.jacobian(q[i], frame=r.tip_name)
        d = r.fk(q[i])[:3, 3] - link[i, :3, 3]
        expected = np.vstack([j_link[:3] - skew(d) @ j_link[3:], j_link[3:]])
        np.testing.assert_allclose(r.jacobian(q[i]), expected, rtol=0, atol=1e-14)
    r.tool = np.eye(4)
    np.testing.assert_array_equal(r.fk(q), link)


def test_bad_tool_is_rejected_and_leaves_the_tool_unchanged() -> None:
    r = limbkin.robots.planar_2r()
    tool = trans(0.0, 0.0, 0.25)
    r.tool = tool
    cases: list[tuple[Any, type[Exception], str]] = [
        (np.eye(3), ValueError, r"tool: expected shape \(4, 4\), got \(3, 3\)"),
        (np.diag([2.0, 2.0, 2.0, 1.0]), limbkin.ModelError, "tool: the rotation is not a proper rotation"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), limbkin.ModelError, "tool: the rotation is not a proper rotation"),
        (2 * np.eye(4), ValueError, r"tool: the last row .* must be \[0, 0, 0, 1\]"),
        (np.full((4, 4), np.nan), ValueError, r"tool: NaN or inf at tool\[0, 0\]"),
    ]
    for value, exc, match in cases:
        with pytest.raises(exc, match=match):
            r.tool = value
        np.testing.assert_array_equal(r.tool, tool)


def test_repr_tells_dof_joints_base_and_tip(panda: Robot) -> None:
    assert repr(limbkin.robots.planar_2r()) == (
        'Robot(name="planar_2r", dof=2, base="base", tip="link2", joints=["joint1", "joint2"])'
    )
    text = repr(panda)
    for part in ["dof=7", 'base="panda_link0"', 'tip="panda_hand"', *(f'"panda_joint{i}"' for i in range(1, 8))]:
        assert part in text, (part, text)


# ---------------------------------------------------------------- shapes and batching


def test_the_declarations_match_the_signatures() -> None:
    assert {"fk", "jacobian", "rnea", "aba", "mass_matrix", "kinetic_energy"} <= set(METHODS)
    for name, m in BATCHED.items():
        params = list(inspect.signature(getattr(Robot, name)).parameters.values())[1:]
        expected = {**{x: inspect.Parameter.empty for x in m["inputs"]},
                    **({"f_ext": None, "f_ext_reference": "local"} if m["f_ext"] else {}),
                    **m["options"], **({"out": None} if m["out"] else {})}
        assert {p.name: p.default for p in params} == expected, name
        assert list(expected) == [p.name for p in params], name
    # no method with out= outside the declarations
    with_out = {name for name in dir(Robot) if not name.startswith("_") and callable(getattr(Robot, name))
                and "out" in inspect.signature(getattr(Robot, name)).parameters}
    assert with_out == set(WITH_OUT)


@pytest.mark.parametrize("method", METHODS)
def test_shapes_single_and_batched(panda: Robot, method: str) -> None:
    s = states(panda, 5, seed=1)
    item = item_shape(panda, method)
    checked(compute(panda, method, pick(s, 0)), item)
    checked(compute(panda, method, s), (5, *item))
    checked(compute(panda, method, pick(s, slice(0, 1))), (1, *item))
    checked(compute(panda, method, pick(s, slice(0, 0))), (0, *item))


@pytest.mark.parametrize("rows", [2, 7, PARALLEL_THRESHOLD - 1, PARALLEL_THRESHOLD, 1000, 1001])
@pytest.mark.parametrize("method", METHODS)
def test_batched_equals_single_calls_bit_for_bit(panda: Robot, method: str, rows: int) -> None:
    s = states(panda, rows, seed=rows)
    batched = compute(panda, method, s)
    assert np.array_equal(batched, single_calls(panda, method, s))
    assert np.abs(batched).max() > 1e-3  # not trivially zero on the panda


@pytest.mark.parametrize("method", [name for name, m in BATCHED.items() if m["options"]])
def test_batched_equals_single_for_every_option(panda: Robot, method: str) -> None:
    s = states(panda, 600, seed=11)
    names = list(BATCHED[method]["options"])
    for values in itertools.product(*(OPTION_VALUES[name] for name in names)):
        options = dict(zip(names, values))
        batched = compute(panda, method, s, **options)
        assert np.array_equal(batched, single_calls(panda, method, s, **options)), options
        assert np.array_equal(compute(panda, method, pick(s, slice(0, 1)), **options), batched[:1]), options


@pytest.mark.parametrize("method", [name for name, m in BATCHED.items() if m["f_ext"]])
def test_batched_wrenches_equal_single_calls(panda: Robot, method: str) -> None:
    s = states(panda, 300, seed=13)
    w = np.random.default_rng(14).uniform(-3.0, 3.0, (300, 6))
    without = compute(panda, method, s)
    for reference in OPTION_VALUES["reference"]:
        batched = compute(panda, method, s, f_ext={"panda_link5": w, "panda_hand": w[0]}, f_ext_reference=reference)
        single = np.stack([compute(panda, method, pick(s, i), f_ext={"panda_link5": w[i], "panda_hand": w[0]},
                                   f_ext_reference=reference) for i in range(300)])
        assert np.array_equal(batched, single), reference
        assert np.abs(batched - without).max() > 1e-3, reference  # the wrenches count


@pytest.mark.parametrize("method", METHODS)
def test_every_input_is_checked_and_named(panda: Robot, method: str) -> None:
    batch = states(panda, 4, seed=7)
    one = pick(batch, 0)

    def raises(exc: type[Exception], message: str, state: State, name: str, value: Any) -> None:
        """``method`` on ``state`` with input ``name`` replaced by ``value`` raises exactly that."""
        with pytest.raises(exc, match="^" + re.escape(message) + "$"):
            compute(panda, method, {**state, name: value})

    for k, name in enumerate(BATCHED[method]["inputs"]):
        for shape in [(6,), (0,), (), (4, 6), (2, 4, 7)]:
            raises(ValueError, f"{name}: expected shape (7,) or (B, 7), got {shape}", one, name, np.zeros(shape))
        nan = one[name].copy()
        nan[2] = np.nan
        raises(ValueError, f"{name}: NaN or inf at {name}[2]", one, name, nan)
        inf = batch[name].copy()
        inf[1, 3] = -np.inf
        raises(ValueError, f"{name}: NaN or inf at {name}[1, 3]", batch, name, inf)
        raises(TypeError, f"{name}: complex values are not supported", one, name, one[name].astype(complex))
        raises(TypeError, f"{name}: expected real numbers, got an array of dtype <U1", one, name, ["0"] * 7)
        if k > 0:  # the other inputs must have q's shape
            raises(ValueError, f"{name}: expected shape (4, 7) like q, got (3, 7)", batch, name, batch[name][:3])
            raises(ValueError, f"{name}: expected shape (7,) like q, got (1, 7)", one, name, batch[name][:1])


def test_fk_of_100000_panda_configurations(panda: Robot) -> None:
    n = 100_000
    q = panda.random_configuration(n, seed=2024)
    poses = checked(panda.fk(q), (n, 4, 4))
    rows = np.random.default_rng(7).choice(n, size=300, replace=False)
    assert np.array_equal(poses[rows], np.stack([panda.fk(q[i]) for i in rows]))
    # chunks of every size class (one row, serial, parallel) cover the batch exactly
    sizes = [1, 255, 256, 1000, 4093, 17]
    chunks, start, k = [], 0, 0
    while start < n:
        stop = min(n, start + sizes[k % len(sizes)])
        chunks.append(panda.fk(q[start:stop]))
        start, k = stop, k + 1
    assert np.array_equal(np.concatenate(chunks), poses)
    out = np.full((n, 4, 4), np.nan)
    assert panda.fk(q, out=out) is out
    assert np.array_equal(out, poses)
    np.testing.assert_array_equal(poses[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (n, 4)))
    # fk_all's joint frames are the URDF child links (joint frame = child link frame); fk
    # runs the chain in the links' DH frames and fk_all in the joint frames, so they agree
    # to rounding, not bit for bit
    all_poses = panda.fk_all(q[:300])
    np.testing.assert_array_equal(all_poses[:, 0], np.broadcast_to(np.eye(4), (300, 4, 4)))
    for i in range(1, 8):
        link = panda.fk(q[:300], frame=f"panda_link{i}")
        assert np.abs(all_poses[:, i] - link).max() < 1e-14, i
        np.testing.assert_array_equal(link[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (300, 4)))


# ---------------------------------------------------------------------------- out=


@pytest.mark.parametrize("method", WITH_OUT)
def test_out_is_written_in_place_and_returned(panda: Robot, method: str) -> None:
    s = states(panda, 300, seed=5)
    item = item_shape(panda, method)
    for index, shape in [(0, item), (slice(0, 3), (3, *item)), (slice(None), (300, *item))]:
        out = np.full(shape, np.nan)
        result = compute(panda, method, pick(s, index), out=out)
        assert result is out
        assert np.array_equal(out, compute(panda, method, pick(s, index)))


def unaligned(shape: tuple[int, ...]) -> Array:
    """A C-contiguous float64 array of ``shape`` at an odd byte offset (not aligned), 7.0."""
    n = int(np.prod(shape))
    a = np.frombuffer(bytearray(8 * n + 1), dtype=np.float64, offset=1, count=n).reshape(shape)
    a[...] = 7.0
    assert not a.flags.aligned and a.flags.c_contiguous
    return a


@pytest.mark.parametrize("method", WITH_OUT)
def test_bad_out_raises_and_is_left_untouched(panda: Robot, method: str) -> None:
    s = states(panda, 3, seed=6)
    item = item_shape(panda, method)
    shape = (3, *item)
    fortran = np.full(shape, 7.0, order="F")
    read_only = np.full(shape, 7.0)
    read_only.flags.writeable = False
    cases: list[tuple[Any, type[Exception], str]] = [
        (unaligned(shape), ValueError, "out: expected an aligned array"),
        (np.full(item, 7.0), ValueError, rf"out: expected shape {re.escape(str(shape))}, got {re.escape(str(item))}"),
        (np.full((4, *item), 7.0), ValueError, r"out: expected shape \(3, .*got \(4, "),
        (np.full(shape, 7.0, dtype=np.float32), TypeError, "out: expected a float64 numpy array"),
        (np.full(shape, 7, dtype=np.int64), TypeError, "out: expected a float64 numpy array"),
        (np.full(shape, 7.0).tolist(), TypeError, "out: expected a float64 numpy array"),
        (np.full((3, *item[:-1], 2 * item[-1]), 7.0)[..., ::2], ValueError, "out: expected a C-contiguous array"),
        (fortran, ValueError, "out: expected a C-contiguous array"),
        (read_only, ValueError, "out: cannot write the array"),
    ]
    for out, exc, match in cases:
        with pytest.raises(exc, match=match):
            compute(panda, method, s, out=out)
        if isinstance(out, np.ndarray):
            assert (out == 7.0).all()


@pytest.mark.parametrize("method", WITH_OUT)
def test_bad_out_of_a_single_state_raises_and_is_left_untouched(panda: Robot, method: str) -> None:
    """A single state takes a fast path (untracked borrows); a bad ``out`` must still be
    rejected by the general checks, never written."""
    s = pick(states(panda, 1, seed=7), 0)
    item = item_shape(panda, method)
    read_only = np.full(item, 7.0)
    read_only.flags.writeable = False
    fortran_or_strided = (np.full(item, 7.0, order="F") if len(item) > 1
                          else np.full((2 * item[0],), 7.0)[::2])
    cases: list[tuple[Any, type[Exception], str]] = [
        (read_only, ValueError, "out: cannot write the array"),
        (unaligned(item), ValueError, "out: expected an aligned array"),
        (fortran_or_strided, ValueError, "out: expected a C-contiguous array"),
        (np.full(item, 7.0, dtype=np.float32), TypeError, "out: expected a float64 numpy array"),
        (np.full((1, *item), 7.0), ValueError, "out: expected shape"),
    ]
    for out, exc, match in cases:
        with pytest.raises(exc, match=match):
            compute(panda, method, s, out=out)
        assert (out == 7.0).all()


@pytest.mark.parametrize("method", [m for m in WITH_OUT if BATCHED[m]["shape"] == ("dof",)])
def test_out_sharing_memory_with_an_input_is_rejected(panda: Robot, method: str) -> None:
    """``out`` that is (or overlaps) an input would be read while written: an error, the
    input unchanged — for a single state (fast path) and for a batch."""
    for s in (pick(states(panda, 1, seed=8), 0), states(panda, 4, seed=8)):
        for name in BATCHED[method]["inputs"]:
            inputs = {k: v.copy() for k, v in s.items()}
            before = inputs[name].copy()
            with pytest.raises(ValueError, match="out: cannot write the array"):
                compute(panda, method, inputs, out=inputs[name])
            assert np.array_equal(inputs[name], before)


@pytest.mark.parametrize("method", METHODS)
def test_single_state_fast_path_equals_the_general_path(panda: Robot, method: str) -> None:
    """Contiguous float64 (fast path), a list, a strided view and float32 (general path)
    give the same numbers."""
    s = pick(states(panda, 1, seed=9), 0)
    fast = compute(panda, method, s)
    as_list = compute(panda, method, {k: v.tolist() for k, v in s.items()})
    strided = compute(panda, method, {k: np.repeat(v, 2)[::2] for k, v in s.items()})
    assert np.array_equal(fast, as_list) and np.array_equal(fast, strided)
    odd = {k: unaligned(v.shape) for k, v in s.items()}
    for k, v in s.items():
        odd[k][...] = v
    assert np.array_equal(fast, compute(panda, method, odd))  # not aligned: the general path
    as_f32 = compute(panda, method, {k: v.astype(np.float32) for k, v in s.items()})
    again = compute(panda, method, {k: v.astype(np.float32).astype(np.float64) for k, v in s.items()})
    assert np.array_equal(as_f32, again)


@pytest.mark.parametrize("method", METHODS)
def test_single_state_results_are_ordinary_arrays_freed_with_them(panda: Robot, method: str) -> None:
    """A single state's result is a fresh C-contiguous, aligned, writeable float64 array that
    owns its memory (no ``base``; not shared with any other result or input), and that
    memory goes back with the array: of 2,000 results kept, every block is handed back when
    they are dropped (the pool's count, ``result_memory.rs``), and nothing else stays
    allocated (tracemalloc traces the array objects)."""
    import tracemalloc

    pool = limbkin._limbkin._result_memory  # this thread's (blocks out, blocks kept, bytes kept)
    s = pick(states(panda, 1, seed=12), 0)
    a, b = compute(panda, method, s), compute(panda, method, s)
    if item_shape(panda, method) == ():
        return  # a Python float
    for x in (a, b):
        assert x.flags.c_contiguous and x.flags.aligned and x.flags.writeable
        assert x.flags.owndata and x.base is None
        assert x.ctypes.data % 16 == 0
    assert not np.shares_memory(a, b) and not any(np.shares_memory(a, v) for v in s.values())
    want = a.copy()
    b[...] = 0.0  # writing one result changes no other
    assert np.array_equal(a, want)
    # positional calls (no argument tuple, whose free list would keep 2,000 of them)
    f, args = getattr(panda, method), [s[name] for name in BATCHED[method]["inputs"]]
    call = {1: lambda: f(args[0]), 2: lambda: f(args[0], args[1]),
            3: lambda: f(args[0], args[1], args[2])}[len(args)]  # fmt: skip
    call()  # warm: any one-time allocation happens here
    out_before = pool()[0]
    tracemalloc.start()
    try:
        before = tracemalloc.take_snapshot()
        kept = [call() for _ in range(2000)]
        held = pool()[0] - out_before
        assert all(np.array_equal(x, want) for x in kept)
        del kept
        stats = tracemalloc.take_snapshot().compare_to(before, "traceback")
        after = sum(st.size for st in stats)
    finally:
        tracemalloc.stop()
    assert held == 2000, held  # each result's data is a block of the pool while kept ...
    assert pool()[0] == out_before  # ... and handed back with it
    assert after < 4096, [(st.size, st.traceback.format()) for st in stats[:3]]


# -------------------------------------------------------------------- configurations


def test_random_configuration_shape_limits_and_seed() -> None:
    r = limbkin.robots.rrp()  # two continuous joints and a prismatic one in [0, 5]
    checked(r.random_configuration(), (3,))
    q = checked(r.random_configuration(20_000, seed=1), (20_000, 3))
    checked(r.random_configuration(0), (0, 3))
    assert r.within_limits(q).all()
    assert np.all(np.abs(q[:, :2]) <= np.pi)
    assert q[:, :2].min() < -3.1 and q[:, :2].max() > 3.1  # spread over [-pi, pi]
    assert q[:, 2].min() < 0.01 and q[:, 2].max() > 4.99
    assert np.array_equal(r.random_configuration(5, seed=42), r.random_configuration(5, seed=42))
    assert not np.array_equal(r.random_configuration(5, seed=42), r.random_configuration(5, seed=43))
    assert not np.array_equal(r.random_configuration(5), r.random_configuration(5))
    # seed is anything numpy.random.default_rng takes, including a Generator
    assert np.array_equal(r.random_configuration(5, seed=np.random.default_rng(42)),
                          r.random_configuration(5, seed=42))


def test_panda_random_configurations_are_within_limits(panda: Robot) -> None:
    q = panda.random_configuration(5000, seed=9)
    assert np.all((panda.lower_limits <= q) & (q <= panda.upper_limits))
    span = panda.upper_limits - panda.lower_limits
    assert np.all(q.max(axis=0) - q.min(axis=0) > 0.98 * span)


def test_random_configuration_with_half_bounded_joints() -> None:
    # limits on one side only, beyond +-pi: a revolute joint q <= -4, a rail q >= 5 m
    r = ChainBuilder().revolute("a", upper=-4.0).prismatic("b", lower=5.0).build()
    assert r.joint_types == ["revolute", "prismatic"]
    q = r.random_configuration(1000, seed=0)
    assert np.isfinite(q).all()
    assert r.within_limits(q).all()
    assert np.ptp(q, axis=0).min() > 0.1  # random, not pinned to the limit


def test_neutral_configuration(panda: Robot) -> None:
    lo, hi = panda.lower_limits, panda.upper_limits
    expected = np.zeros(7)
    expected[3] = 0.5 * (lo[3] + hi[3])  # joint 4's range [-3.0718, -0.0698] excludes 0
    np.testing.assert_array_equal(checked(panda.neutral_configuration(), (7,)), expected)
    assert panda.within_limits(panda.neutral_configuration()) is True
    np.testing.assert_array_equal(limbkin.robots.rrp().neutral_configuration(), np.zeros(3))
    half = ChainBuilder().revolute("a", upper=-4.0).prismatic("b", lower=5.0).build()
    np.testing.assert_array_equal(half.neutral_configuration(), [-4.0, 5.0])


def test_within_limits_single_and_batched(panda: Robot) -> None:
    lo, hi = panda.lower_limits, panda.upper_limits
    assert panda.within_limits(lo) is True  # bounds are inclusive
    assert panda.within_limits(hi) is True
    assert panda.within_limits(np.zeros(7)) is False  # joint 4 excludes 0
    outside = panda.neutral_configuration()
    outside[5] = hi[5] + 1e-9
    assert panda.within_limits(outside) is False
    q = np.random.default_rng(4).uniform(lo - 0.3, hi + 0.3, (500, 7))
    ok = panda.within_limits(q)
    assert isinstance(ok, np.ndarray) and ok.dtype == np.bool_ and ok.shape == (500,)
    np.testing.assert_array_equal(ok, np.all((lo <= q) & (q <= hi), axis=1))
    assert 0 < ok.sum() < 500
    assert panda.within_limits(q[:0]).shape == (0,)


def test_clamp(panda: Robot) -> None:
    lo, hi = panda.lower_limits, panda.upper_limits
    q = np.random.default_rng(8).uniform(lo - 1.0, hi + 1.0, (400, 7))
    clamped = checked(panda.clamp(q), (400, 7))
    np.testing.assert_array_equal(clamped, np.clip(q, lo, hi))
    assert panda.within_limits(clamped).all()
    np.testing.assert_array_equal(checked(panda.clamp(q[0]), (7,)), np.clip(q[0], lo, hi))
    inside = panda.random_configuration(seed=1)
    np.testing.assert_array_equal(panda.clamp(inside), inside)
    rrp = limbkin.robots.rrp()  # continuous joints are not clipped
    np.testing.assert_array_equal(rrp.clamp([10.0, -20.0, 7.0]), [10.0, -20.0, 5.0])


# ------------------------------------------------------------ pickling and processes


def assert_same_robot(a: Robot, b: Robot) -> None:
    assert a == b
    for name in ("dof", "name", "base_name", "tip_name", "joint_names", "joint_types", "frame_names",
                 "diagnostics"):
        assert getattr(a, name) == getattr(b, name), name
    for name in ("lower_limits", "upper_limits", "velocity_limits", "effort_limits", "gravity", "tool"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    s = states(a, 300, seed=12)
    for method in METHODS:
        assert np.array_equal(compute(a, method, s), compute(b, method, s)), method


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_pickle_round_trip_is_exact(panda: Robot, protocol: int) -> None:
    clone = pickle.loads(pickle.dumps(panda, protocol=protocol))
    assert clone is not panda
    assert_same_robot(clone, panda)


def test_copy_and_deepcopy(panda: Robot) -> None:
    assert_same_robot(copy.copy(panda), panda)
    assert_same_robot(copy.deepcopy(panda), panda)


def test_gravity_and_tool_changes_survive_pickling(panda: Robot) -> None:
    r = copy.deepcopy(panda)
    r.gravity = [0.1, -0.2, -1.62]
    r.tool = transform(xyz=(0.0, 0.0, 0.1034), rpy=(0.0, 0.0, -np.pi / 4))
    assert r != panda
    clone = pickle.loads(pickle.dumps(r))
    assert_same_robot(clone, r)
    assert clone != panda
    np.testing.assert_array_equal(clone.gravity, [0.1, -0.2, -1.62])


def test_diagnostics_survive_pickling_without_warning_again() -> None:
    with pytest.warns(limbkin.ModelWarning):
        r = Robot.from_urdf_string(DOUBTFUL_URDF)
    clone = pickle.loads(pickle.dumps(r))  # filterwarnings=error: a second warning would raise
    assert clone.diagnostics == r.diagnostics and len(r.diagnostics) == 1


def test_equality() -> None:
    a, b = limbkin.robots.planar_2r(1.0, 1.0), limbkin.robots.planar_2r(1.0, 1.0)
    assert a == b and not (a != b)
    assert a != limbkin.robots.planar_2r(1.0, 1.0 + 1e-15)
    assert a != "robot" and not (a == None)  # noqa: E711
    with pytest.raises(TypeError):
        hash(a)


START_METHODS = [m for m in ("spawn", "fork") if m in multiprocessing.get_all_start_methods()]


@pytest.mark.parametrize("method", START_METHODS)
def test_multiprocessing_pool_gives_the_same_numbers(panda: Robot, method: str) -> None:
    q = panda.random_configuration(1200, seed=21)
    expected = panda.fk(q)  # this process has used the parallel (rayon) path
    chunks = [q[i:i + 300] for i in range(0, 1200, 300)]  # >= 256 rows: parallel in the workers
    ctx = multiprocessing.get_context(method)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # Python >= 3.12: fork with threads
        with ctx.Pool(2) as pool:
            singles = pool.map_async(panda.fk, list(q[:40])).get(timeout=30)
            batched = pool.map_async(panda.fk, chunks).get(timeout=30)
            robots = pool.map_async(copy.copy, [panda, panda]).get(timeout=30)
    assert np.array_equal(np.stack(singles), expected[:40])
    assert np.array_equal(np.concatenate(batched), expected)
    for r in robots:
        assert r == panda


def test_one_robot_from_8_threads_gives_the_serial_answers(panda: Robot) -> None:
    s = states(panda, 2000, seed=31)
    serial = {m: compute(panda, m, s) for m in METHODS}

    def task(k: int) -> tuple[str, slice, Array]:
        method = METHODS[k % len(METHODS)]
        kind = k % 3
        if kind == 0:  # a big batch: GIL released, rayon
            index = slice(0, 2000) if k % 2 else slice(100, 1500)
            return method, index, compute(panda, method, pick(s, index))
        if kind == 1:  # a small batch: GIL released, one thread
            index = slice(k, k + 100)
            return method, index, compute(panda, method, pick(s, index))
        index = slice(k, k + 30)  # single calls: pooled workspaces
        return method, index, np.stack([compute(panda, method, pick(s, i)) for i in range(k, k + 30)])

    with concurrent.futures.ThreadPoolExecutor(max_workers=8) as ex:
        results = list(ex.map(task, range(96)))
    for method, index, got in results:
        assert np.array_equal(got, serial[method][index]), (method, index)


# ------------------------------------------------------------------------- dynamics

def test_energies_are_floats_for_one_state_and_arrays_for_a_batch(panda: Robot) -> None:
    q, qd = samples(panda, 300, seed=43)
    t, v = panda.kinetic_energy(q, qd), panda.potential_energy(q)
    checked(t, (300,))
    checked(v, (300,))
    t0, v0 = panda.kinetic_energy(q[0], qd[0]), panda.potential_energy(q[0])
    assert type(t0) is float and type(v0) is float
    assert np.array_equal(t, [panda.kinetic_energy(q[i], qd[i]) for i in range(300)])
    assert np.array_equal(v, [panda.potential_energy(q[i]) for i in range(300)])
    np.testing.assert_allclose(t, 0.5 * np.einsum("bi,bij,bj->b", qd, panda.mass_matrix(q), qd), rtol=1e-12)
    assert (t > 0).all()


def test_passive_joint_properties() -> None:
    r = (ChainBuilder().revolute("a", damping=0.5, friction=0.1, armature=0.2, stiffness=3.0, rest_position=0.4)
         .body("b", mass=2.0, inertia=0.1 * np.eye(3)).prismatic("c").body("d", mass=1.5, inertia=0.01 * np.eye(3))
         .build())
    np.testing.assert_array_equal(checked(r.damping, (2,)), [0.5, 0.0])
    np.testing.assert_array_equal(checked(r.friction, (2,)), [0.1, 0.0])
    np.testing.assert_array_equal(checked(r.armature, (2,)), [0.2, 0.0])
    assert r.total_mass == 3.5
    # -b qd - f_c sign(qd) - k (q - q_rest)
    np.testing.assert_allclose(r.passive_torques([1.0, 0.0], [2.0, -1.0]), [-0.5 * 2 - 0.1 - 3.0 * 0.6, 0.0],
                               rtol=0, atol=1e-15)
    r.set_joint_dynamics("c", damping=1.0, friction=0.25)
    np.testing.assert_array_equal(r.damping, [0.5, 1.0])
    np.testing.assert_array_equal(r.friction, [0.1, 0.25])
    np.testing.assert_array_equal(r.armature, [0.2, 0.0])  # untouched
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(r)).damping, [0.5, 1.0])
    with pytest.raises(ValueError, match='joint "a": damping must be finite and >= 0'):
        r.set_joint_dynamics("a", damping=-1.0)
    np.testing.assert_array_equal(r.damping, [0.5, 1.0])
    with pytest.raises(KeyError, match='no joint named "x"'):  # a joint, not a frame
        r.set_joint_dynamics("x", damping=1.0)


# ------------------------------------------------------------------- model building


def test_chain_builder_rp_polar_arm() -> None:
    rp = (ChainBuilder("rp_polar").revolute("q1", axis=(0, 0, 1))
          .prismatic("q2", axis=(1, 0, 0), lower=0.0, upper=2.0).build())
    assert (rp.name, rp.dof, rp.joint_names) == ("rp_polar", 2, ["q1", "q2"])
    assert rp.joint_types == ["continuous", "prismatic"]
    assert rp.frame_names == ["base", "tip_link", "tool"]
    assert (rp.base_name, rp.tip_name) == ("base", "tip_link")
    q = rp.random_configuration(50, seed=2)
    q1, q2 = q[:, 0], q[:, 1]
    c, s, z, o = np.cos(q1), np.sin(q1), np.zeros(50), np.ones(50)
    expected_fk = np.stack([np.stack([c, -s, z, q2 * c], 1), np.stack([s, c, z, q2 * s], 1),
                            np.stack([z, z, o, z], 1), np.stack([z, z, z, o], 1)], 1)
    np.testing.assert_allclose(rp.fk(q), expected_fk, rtol=0, atol=1e-15)
    # lecture: J = [[-q2 s1, c1], [q2 c1, s1]] for (x, y); w = (0, 0, qd1)
    expected_j = np.zeros((50, 6, 2))
    expected_j[:, 0] = np.stack([-q2 * s, c], 1)
    expected_j[:, 1] = np.stack([q2 * c, s], 1)
    expected_j[:, 5, 0] = 1.0
    np.testing.assert_allclose(rp.jacobian(q), expected_j, rtol=0, atol=1e-15)
    np.testing.assert_allclose(limbkin.robots.rp_polar().fk(q), expected_fk, rtol=0, atol=1e-15)


def test_chain_builder_with_bodies_frames_tool_and_gravity() -> None:
    t1, t2 = trans(z=0.5), trans(x=0.4)
    camera, flange = transform(xyz=(0.1, 0.0, 0.05), rpy=(0.0, 0.0, np.pi / 2)), trans(x=0.3)
    tool = transform(xyz=(0.0, 0.0, 0.1), rpy=(0.1, 0.0, 0.0))
    builder = (ChainBuilder("arm", base="world")
               .frame("mount", origin=trans(z=0.25))
               .revolute("j1", origin=t1, axis=(0, 0, 1), lower=-2.0, upper=2.0, velocity=3.0, effort=40.0,
                         damping=0.1, friction=0.2)
               .body("link1", mass=2.0, com=(0.1, 0.0, 0.0), inertia=np.diag([0.01, 0.02, 0.02]))
               .revolute("j2", origin=t2, axis=(0, 2, 0), lower=-1.0, upper=1.0)
               .body("link2", mass=1.0, com=(0.2, 0.0, 0.0), inertia=np.diag([0.005, 0.01, 0.01]))
               .frame("camera", origin=camera)
               .frame("flange", origin=flange)
               .tool(tool)
               .gravity((0.0, 0.0, -1.62)))
    assert set(builder.spec()) == {"name", "base", "joints", "bodies", "frames", "tool", "gravity"}
    r = builder.build()
    assert (r.name, r.base_name, r.tip_name) == ("arm", "world", "flange")
    assert r.frame_names == ["world", "mount", "camera", "flange", "tool"]
    assert r.diagnostics == []
    np.testing.assert_array_equal(r.gravity, [0.0, 0.0, -1.62])
    np.testing.assert_array_equal(r.tool, tool)
    np.testing.assert_array_equal(r.velocity_limits, [3.0, np.inf])
    np.testing.assert_array_equal(r.effort_limits, [40.0, np.inf])
    for q1, q2 in [(0.3, -0.7), (-1.9, 0.95), (0.0, 0.0)]:
        j1, j2 = t1 @ rot("z", q1), t1 @ rot("z", q1) @ t2 @ rot("y", q2)
        np.testing.assert_allclose(r.fk([q1, q2], frame="mount"), trans(z=0.25), atol=1e-15)
        np.testing.assert_allclose(r.fk_all([q1, q2]), [np.eye(4), j1, j2], rtol=0, atol=1e-15)
        np.testing.assert_allclose(r.fk([q1, q2], frame="camera"), j2 @ camera, rtol=0, atol=1e-15)
        np.testing.assert_allclose(r.fk([q1, q2]), j2 @ flange @ tool, rtol=0, atol=1e-15)
    assert builder.tip("camera").build().tip_name == "camera"


def test_chain_builder_strict_and_doubtful_inertia_warning() -> None:
    def build(strict: bool) -> Robot:
        return ChainBuilder().revolute("j").body("slider", mass=1.0).build(strict=strict)

    with pytest.warns(limbkin.ModelWarning, match='link "slider": zero rotational inertia') as rec:
        r = build(strict=False)
    assert len(rec) == 1 and rec[0].filename == __file__  # points at the caller's line
    assert r.diagnostics == [str(rec[0].message)]
    with pytest.raises(limbkin.ModelError, match='strict mode: link "slider": zero rotational inertia'):
        build(strict=True)


def test_urdf_doubtful_inertia_warns_or_fails_in_strict_mode() -> None:
    with pytest.warns(limbkin.ModelWarning, match='link "c": principal moments break the triangle') as rec:
        r = Robot.from_urdf_string(DOUBTFUL_URDF)
    assert len(rec) == 1
    assert r.diagnostics == [str(rec[0].message)]
    with pytest.raises(limbkin.ModelError, match='strict mode: link "c": principal moments') as exc:
        Robot.from_urdf_string(DOUBTFUL_URDF, strict=True)
    assert isinstance(exc.value, limbkin.LimbkinError)


@pytest.mark.parametrize("make", [
    lambda: Robot.from_urdf_string(DOUBTFUL_URDF),
    lambda: Robot.from_dh([{"type": "R", "a": 1.0, "mass": 2.0}]),
], ids=["from_urdf_string", "from_dh"])
def test_model_warning_points_at_the_callers_line(make: Callable[[], Robot]) -> None:
    with pytest.warns(limbkin.ModelWarning) as rec:
        make()
    assert len(rec) == 1
    assert (rec[0].filename, rec[0].lineno) == (__file__, make.__code__.co_firstlineno)


def test_from_dh_standard_and_modified_planar_2r() -> None:
    l1, l2 = 1.0, 0.7
    standard = Robot.from_dh([{"type": "R", "a": l1}, {"type": "R", "a": l2}])
    modified = Robot.from_dh([{"type": "R"}, {"type": "R", "a": l1}], convention="modified", tool=trans(x=l2))
    q = standard.random_configuration(200, seed=5)
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    tip = np.stack([l1 * np.cos(q1) + l2 * np.cos(q12), l1 * np.sin(q1) + l2 * np.sin(q12), 0 * q1], 1)
    np.testing.assert_allclose(standard.fk(q)[:, :3, 3], tip, rtol=0, atol=1e-15)
    np.testing.assert_allclose(modified.fk(q)[:, :3, 3], tip, rtol=0, atol=1e-15)
    np.testing.assert_allclose(standard.fk(q)[:, :3, :3], modified.fk(q)[:, :3, :3], rtol=0, atol=1e-15)
    # the elbow: standard DH frame 1 sits at the end of link 1
    elbow = np.stack([l1 * np.cos(q1), l1 * np.sin(q1), 0 * q1], 1)
    np.testing.assert_allclose(standard.fk(q, frame="link1")[:, :3, 3], elbow, rtol=0, atol=1e-15)
    assert standard.frame_names == ["base", "link0", "link1", "link2", "tool"]


def test_from_dh_standard_equals_modified_on_a_6r_arm() -> None:
    # UR5-like standard rows; Craig's rows shift (a, alpha) down by one, the last pair becomes the tool
    h = np.pi / 2
    std = [dict(d=0.089159, alpha=h), dict(a=-0.425, theta=0.2), dict(a=-0.39225),
           dict(d=0.10915, alpha=h), dict(d=0.09465, alpha=-h), dict(d=0.0823, a=0.05, alpha=0.3)]
    standard = Robot.from_dh([{"type": "R", **row} for row in std])
    mod = [{"type": "R", "d": row.get("d", 0.0), "theta": row.get("theta", 0.0),
            "a": prev.get("a", 0.0), "alpha": prev.get("alpha", 0.0)} for prev, row in zip([{}] + std, std)]
    modified = Robot.from_dh(mod, convention="modified", tool=trans(x=0.05) @ rot("x", 0.3))
    q = standard.random_configuration(300, seed=6)
    np.testing.assert_allclose(modified.fk(q), standard.fk(q), rtol=0, atol=1e-14)
    assert np.abs(modified.fk(q, frame="link6") - standard.fk(q, frame="link6")).max() > 0.01


def test_from_dh_lecture_rrp_arm() -> None:
    h = np.pi / 2
    rows = [{"type": "R", "d": 3.0, "a": 0.0, "alpha": -h}, {"type": "R", "d": 0.0, "a": 0.0, "alpha": -h},
            {"type": "P", "d": 0.0, "a": 0.0, "alpha": 0.0}]
    r = Robot.from_dh(rows)
    q = np.random.default_rng(3).uniform([-np.pi, -np.pi, 0.0], [np.pi, np.pi, 5.0], (200, 3))
    c1, s1, c2, s2, l3 = np.cos(q[:, 0]), np.sin(q[:, 0]), np.cos(q[:, 1]), np.sin(q[:, 1]), q[:, 2]
    tip = np.stack([-l3 * c1 * s2, -l3 * s1 * s2, 3.0 - l3 * c2], 1)
    np.testing.assert_allclose(r.fk(q)[:, :3, 3], tip, rtol=0, atol=1e-14)
    np.testing.assert_allclose(limbkin.robots.rrp().fk(q)[:, :3, 3], tip, rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.fk([0.0, -h, 2.0])[:3, 3], [2.0, 0.0, 3.0], rtol=0, atol=1e-15)


def test_from_dh_base_and_tool_transforms() -> None:
    rows = [{"type": "R", "a": 1.0, "name": "shoulder", "lower": -1.0, "upper": 2.0, "velocity": 4.0,
             "effort": 9.0}, {"type": "P", "alpha": 0.5, "theta": 0.25}]
    base, tool = transform(xyz=(0.5, 0.0, 1.0), rpy=(0.0, 0.0, 0.3)), trans(z=0.12)
    plain, mounted = Robot.from_dh(rows), Robot.from_dh(rows, base=base, tool=tool)
    assert mounted.joint_names == ["shoulder", "joint2"]
    np.testing.assert_array_equal(mounted.lower_limits, [-1.0, -np.inf])
    np.testing.assert_array_equal(mounted.velocity_limits, [4.0, np.inf])
    np.testing.assert_array_equal(mounted.effort_limits, [9.0, np.inf])
    q = np.array([[0.3, 0.2], [-0.9, 1.5]])
    np.testing.assert_allclose(mounted.fk(q), base @ plain.fk(q) @ tool, rtol=0, atol=1e-15)
    np.testing.assert_allclose(mounted.fk(q, frame="link0"), np.broadcast_to(base, (2, 4, 4)), atol=1e-15)
    np.testing.assert_array_equal(mounted.fk(q[0], frame="base"), np.eye(4))


def test_static_constructors_take_keyword_arguments() -> None:
    # the stubs' parameter names (stubtest cannot see static methods' signatures)
    path = pathlib.Path(PANDA.urdf)
    a = Robot.from_urdf(path=path, base=PANDA.base, tip=PANDA.tip, strict=True)
    b = Robot.from_urdf_string(xml=path.read_text(), base=PANDA.base, tip=PANDA.tip, strict=True)
    assert a == b
    c = Robot.from_dh(rows=[{"type": "R", "a": 1.0}], convention="modified", base=np.eye(4), tool=np.eye(4))
    d = Robot._from_chain(spec=ChainBuilder("x").revolute("j").spec(), strict=False)
    reducer, (state,) = d.__reduce__()
    assert reducer(state) == d == Robot._from_state(state=state)
    assert c.dof == d.dof == 1


def test_jacobian_references_on_the_planar_2r() -> None:
    l1, l2 = 1.0, 0.7
    r = limbkin.robots.planar_2r(l1, l2)
    q1, q2 = 0.4, -1.1
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    lwa = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12],
                    [0, 0], [0, 0], [0, 0], [1, 1]])
    np.testing.assert_allclose(r.jacobian([q1, q2]), lwa, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.jacobian([q1, q2], reference="local_world_aligned"), lwa, rtol=0, atol=1e-15)
    rt = r.fk([q1, q2])[:3, :3].T
    local = np.vstack([rt @ lwa[:3], rt @ lwa[3:]])
    np.testing.assert_allclose(r.jacobian([q1, q2], reference="local"), local, rtol=0, atol=1e-15)
    world = lwa.copy()  # twist at the base origin: joint 1 passes through it
    world[:2] = [[0.0, l1 * s1], [0.0, -l1 * c1]]
    np.testing.assert_allclose(r.jacobian([q1, q2], reference="world"), world, rtol=0, atol=1e-15)


def test_jacobian_dot_and_analytic_jacobian_against_finite_differences() -> None:
    r = limbkin.robots.ur5()
    q = np.array([0.3, -1.1, 0.8, 0.4, -0.6, 1.2])
    qd = np.array([0.5, -0.3, 0.9, -1.2, 0.7, 0.2])
    h = 1e-6
    for ref in ("local", "world", "local_world_aligned"):
        fd = (r.jacobian(q + h * qd, reference=ref) - r.jacobian(q - h * qd, reference=ref)) / (2 * h)
        np.testing.assert_allclose(r.jacobian_dot(q, qd, reference=ref), fd, rtol=0, atol=1e-8, err_msg=ref)

    def pose(x: Array) -> Array:  # position and roll-pitch-yaw, R = Rz(y) Ry(p) Rx(r)
        t = r.fk(x)
        rpy = [np.arctan2(t[2, 1], t[2, 2]), -np.arcsin(t[2, 0]), np.arctan2(t[1, 0], t[0, 0])]
        return np.concatenate([t[:3, 3], rpy])

    fd = np.stack([(pose(q + h * e) - pose(q - h * e)) / (2 * h) for e in np.eye(6)], axis=1)
    np.testing.assert_allclose(r.analytic_jacobian(q), fd, rtol=0, atol=1e-8)
    with pytest.raises(limbkin.SingularError, match="pitch"):
        limbkin.robots.rrp().analytic_jacobian([0.0, np.pi / 2, 1.0])


def test_from_dh_strict_rejects_doubtful_inertia() -> None:
    # principal moments (0.1, 0.1, 1.0) break the triangle inequality
    rows = [{"type": "R", "a": 1.0, "mass": 1.0, "inertia": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 1.0]]}]
    with pytest.raises(limbkin.ModelError, match='link "link1"'):
        limbkin.Robot.from_dh(rows, strict=True)
    with pytest.warns(limbkin.ModelWarning, match='link "link1"'):
        limbkin.Robot.from_dh(rows)


# ------------------------------------------------------------------- fused kinematics


@pytest.mark.parametrize("reference", OPTION_VALUES["reference"])
@pytest.mark.parametrize("frame", OPTION_VALUES["frame"])
def test_fk_jacobian_is_bit_for_bit_the_two_calls(panda: Robot, frame: Any, reference: str) -> None:
    q = panda.random_configuration(601, seed=11)  # above the parallel threshold, odd
    huge = q.copy()
    huge[6, 3] = 3e5  # beyond the sin/cos kernel's own angle reduction (libm for that pair)
    for qs in (q[0], q[:5], q, huge):
        pose, jac = panda.fk_jacobian(qs, frame=frame, reference=reference)
        assert np.array_equal(pose, panda.fk(qs, frame=frame))
        assert np.array_equal(jac, panda.jacobian(qs, frame=frame, reference=reference))
        assert pose.flags.c_contiguous and jac.flags.c_contiguous


def test_fk_jacobian_rejects_what_the_single_calls_reject(panda: Robot) -> None:
    q = np.zeros(panda.dof)
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\) or \(B, 7\), got \(6,\)"):
        panda.fk_jacobian(np.zeros(6))
    with pytest.raises(ValueError, match="q: NaN or inf at q\\[1, 2\\]"):
        panda.fk_jacobian(np.where(np.arange(14).reshape(2, 7) == 9, np.nan, 0.0))
    with pytest.raises(KeyError, match="nope"):
        panda.fk_jacobian(q, frame="nope")
    with pytest.raises(ValueError, match="reference: expected"):
        panda.fk_jacobian(q, reference="lwa")
    pose, jac = panda.fk_jacobian(np.zeros((0, 7)))
    assert pose.shape == (0, 4, 4) and jac.shape == (0, 6, 7)
