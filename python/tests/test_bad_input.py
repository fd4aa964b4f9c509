"""The bad-input catalogue: every wrong argument raises the documented exception type with
a message naming what is wrong; no Rust panic (``pyo3_runtime.PanicException``, a
``BaseException``) ever escapes. Also: the array-likes that must be accepted (ints,
float32, strided, reversed, Fortran-order, lists) give exactly the float64 results.
"""

from __future__ import annotations

import pathlib
import re
from typing import Any, Callable

import limbkin
import numpy as np
import numpy.typing as npt
import pytest
from limbkin import ChainBuilder, Robot

from robots_catalog import BY_ID

Array = npt.NDArray[np.float64]
PANDA = BY_ID["panda"]


# ---------------------------------------------------------------------------- helpers


def call(fn: Callable[[], Any]) -> Any:
    """``fn()``, failing the test (instead of passing a BaseException on) if Rust panicked."""
    try:
        return fn()
    except BaseException as e:
        if type(e).__name__ == "PanicException":
            pytest.fail(f"a Rust panic escaped: {e}")
        raise


def raises(exc: type[BaseException], match: str, fn: Callable[[], Any]) -> str:
    """``fn()`` must raise exactly ``exc`` (not a subclass, not a panic) with a message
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


def exactly(message: str) -> str:
    """A regular expression matching exactly ``message``."""
    return "^" + re.escape(message) + "$"


@pytest.fixture(scope="module")
def panda() -> Robot:
    return Robot.from_urdf(str(PANDA.urdf), base=PANDA.base, tip=PANDA.tip)


# every entry point that takes q (jacobian_dot gets qd = q: q is checked first)
Q_CALLS: dict[str, Callable[[Robot, Any], Any]] = {
    "fk": lambda r, q: r.fk(q),
    "fk_all": lambda r, q: r.fk_all(q),
    "jacobian": lambda r, q: r.jacobian(q),
    "jacobian_dot": lambda r, q: r.jacobian_dot(q, q),
    "analytic_jacobian": lambda r, q: r.analytic_jacobian(q),
    "within_limits": lambda r, q: r.within_limits(q),
    "clamp": lambda r, q: r.clamp(q),
}
FRAME_CALLS: dict[str, Callable[[Robot, Array, str], Any]] = {
    "fk": lambda r, q, f: r.fk(q, frame=f),
    "jacobian": lambda r, q, f: r.jacobian(q, frame=f),
    "jacobian_dot": lambda r, q, f: r.jacobian_dot(q, q, frame=f),
    "analytic_jacobian": lambda r, q, f: r.analytic_jacobian(q, frame=f),
}

URDF = """<robot name="r">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>"""


def line_of(xml: str, text: str) -> int:
    """1-based line of the first occurrence of ``text``."""
    return xml[: xml.index(text)].count("\n") + 1


J2_LINE = line_of(URDF, 'name="j2"')  # 10


def edited(old: str, new: str, xml: str = URDF) -> str:
    assert xml.count(old) == 1, old
    return xml.replace(old, new)


# ----------------------------------------------------------------------- q and qd


@pytest.mark.parametrize("method", Q_CALLS)
@pytest.mark.parametrize("shape", [(6,), (8,), (0,), (), (7, 1), (5, 6), (2, 3, 7), (1, 1, 7)], ids=str)
def test_wrong_q_shape_names_expected_and_received(panda: Robot, method: str, shape: tuple[int, ...]) -> None:
    got = f"({shape[0]},)" if len(shape) == 1 else "(" + ", ".join(map(str, shape)) + ")"
    raises(ValueError, exactly(f"q: expected shape (7,) or (B, 7), got {got}"),
           lambda: Q_CALLS[method](panda, np.zeros(shape)))


@pytest.mark.parametrize(("q_shape", "qd_shape", "message"), [
    ((7,), (1, 7), "qd: expected shape (7,) like q, got (1, 7)"),
    ((3, 7), (2, 7), "qd: expected shape (3, 7) like q, got (2, 7)"),
    ((3, 7), (7,), "qd: expected shape (3, 7) like q, got (7,)"),
    ((7,), (6,), "qd: expected shape (7,) or (B, 7), got (6,)"),
    ((2, 7), (2, 7, 1), "qd: expected shape (7,) or (B, 7), got (2, 7, 1)"),
])
def test_qd_shape_must_match_q(panda: Robot, q_shape: tuple[int, ...], qd_shape: tuple[int, ...],
                               message: str) -> None:
    raises(ValueError, exactly(message), lambda: panda.jacobian_dot(np.zeros(q_shape), np.zeros(qd_shape)))


@pytest.mark.parametrize("method", Q_CALLS)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_q_is_a_value_error_with_the_index(panda: Robot, method: str, bad: float) -> None:
    q = np.zeros(7)
    q[2] = bad
    raises(ValueError, exactly("q: NaN or inf at q[2]"), lambda: Q_CALLS[method](panda, q))
    batch = np.zeros((4, 7))
    batch[1, 3] = bad
    raises(ValueError, exactly("q: NaN or inf at q[1, 3]"), lambda: Q_CALLS[method](panda, batch))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_qd_is_a_value_error_with_the_index(panda: Robot, bad: float) -> None:
    qd = np.zeros(7)
    qd[0] = bad
    raises(ValueError, exactly("qd: NaN or inf at qd[0]"), lambda: panda.jacobian_dot(np.zeros(7), qd))
    batch = np.zeros((3, 7))
    batch[2, 6] = bad
    raises(ValueError, exactly("qd: NaN or inf at qd[2, 6]"), lambda: panda.jacobian_dot(np.zeros((3, 7)), batch))


@pytest.mark.parametrize("method", Q_CALLS)
def test_complex_q_is_a_type_error(panda: Robot, method: str) -> None:
    for q in (np.zeros(7, dtype=complex), np.zeros((3, 7), dtype=np.complex64), [1j] * 7):
        raises(TypeError, exactly("q: complex values are not supported"), lambda: Q_CALLS[method](panda, q))
    raises(TypeError, exactly("qd: complex values are not supported"),
           lambda: panda.jacobian_dot(np.zeros(7), np.zeros(7, dtype=complex)))


NOT_NUMBERS: list[tuple[Any, str]] = [
    (np.zeros(7, dtype=object), "object"),
    ([None] * 7, "object"),
    (None, "object"),
    ({"q": 1.0}, "object"),
    (["0"] * 7, "<U1"),
    ("0123456", "<U7"),
    (b"0123456", "|S7"),
    (np.zeros(7, dtype="datetime64[s]"), "datetime64[s]"),
]


@pytest.mark.parametrize("method", Q_CALLS)
@pytest.mark.parametrize(("q", "dtype"), NOT_NUMBERS, ids=[d for _, d in NOT_NUMBERS])
def test_object_and_string_q_is_a_type_error(panda: Robot, method: str, q: Any, dtype: str) -> None:
    raises(TypeError, exactly(f"q: expected real numbers, got an array of dtype {dtype}"),
           lambda: Q_CALLS[method](panda, q))


def test_string_qd_is_a_type_error(panda: Robot) -> None:
    raises(TypeError, exactly("qd: expected real numbers, got an array of dtype <U1"),
           lambda: panda.jacobian_dot(np.zeros(7), ["0"] * 7))


# ------------------------------------------------------------ frames and references


@pytest.mark.parametrize("method", FRAME_CALLS)
def test_unknown_frame_is_a_key_error_listing_close_matches(panda: Robot, method: str) -> None:
    q = panda.neutral_configuration()
    message = raises(KeyError, r'^no frame named "panda_lnk7"; did you mean ',
                     lambda: FRAME_CALLS[method](panda, q, "panda_lnk7"))
    suggestions = message.split("did you mean ")[1].rstrip("?").split(", ")
    assert suggestions[0] == "panda_link7"
    assert 1 <= len(suggestions) <= 3 and set(suggestions) <= set(panda.frame_names)
    raises(KeyError, exactly('no frame named "zzzz"'), lambda: FRAME_CALLS[method](panda, q, "zzzz"))
    # batched calls report it too (before any work is done)
    raises(KeyError, "panda_hnd", lambda: FRAME_CALLS[method](panda, np.zeros((300, 7)), "panda_hnd"))


@pytest.mark.parametrize("reference", ["globl", "", "base", "local world aligned"])
def test_bad_reference_is_a_value_error(panda: Robot, reference: Any) -> None:
    message = exactly(f'reference: expected "local", "world" or "local_world_aligned", got "{reference}"')
    q = np.zeros(7)
    raises(ValueError, message, lambda: panda.jacobian(q, reference=reference))
    raises(ValueError, message, lambda: panda.jacobian_dot(q, q, reference=reference))


# ---------------------------------------------------- array-likes that must be accepted


def variants(q: Array) -> dict[str, Any]:
    """The same values as the C-contiguous float64 batch ``q`` (B, n) in other layouts."""
    wide = np.zeros((q.shape[0], 2 * q.shape[1]))
    wide[:, ::2] = q
    tall = np.zeros((2 * q.shape[0], q.shape[1]))
    tall[::2] = q
    read_only = q.copy()
    read_only.flags.writeable = False
    # float64 at an odd byte offset: C-contiguous but not aligned (numpy's flags.aligned
    # False); it once reached a Rust panic ("inputs are made C-contiguous: AsSliceError")
    unaligned = np.frombuffer(bytearray(q.nbytes + 1), dtype=np.float64, offset=1,
                              count=q.size).reshape(q.shape)
    unaligned[...] = q
    assert not unaligned.flags.aligned and unaligned.flags.c_contiguous
    return {
        "fortran": np.asfortranarray(q),
        "strided_columns": wide[:, ::2],
        "strided_rows": tall[::2],
        "reversed_rows": q[::-1].copy()[::-1],
        "reversed_columns": q[:, ::-1].copy()[:, ::-1],
        "list": q.tolist(),
        "tuple": tuple(map(tuple, q.tolist())),
        "big_endian": q.astype(">f8"),
        "read_only": read_only,
        "unaligned": unaligned,
    }


@pytest.fixture(scope="module")
def batch(panda: Robot) -> tuple[Array, Array]:
    q = panda.random_configuration(300, seed=17)  # >= 256 rows: the parallel path
    qd = np.random.default_rng(18).uniform(-2.0, 2.0, q.shape)
    return q, qd


@pytest.mark.parametrize("name", list(variants(np.zeros((2, 7)))))
def test_layouts_give_exactly_the_float64_results(panda: Robot, batch: tuple[Array, Array], name: str) -> None:
    q, qd = batch
    vq, vqd = variants(q)[name], variants(qd)[name]
    assert np.array_equal(np.asarray(vq, dtype=np.float64), q)
    assert np.array_equal(call(lambda: panda.fk(vq)), panda.fk(q))
    assert np.array_equal(call(lambda: panda.fk_all(vq)), panda.fk_all(q))
    assert np.array_equal(call(lambda: panda.jacobian(vq, frame="panda_link5")),
                          panda.jacobian(q, frame="panda_link5"))
    assert np.array_equal(call(lambda: panda.jacobian_dot(vq, vqd)), panda.jacobian_dot(q, qd))
    assert np.array_equal(call(lambda: panda.analytic_jacobian(vq)), panda.analytic_jacobian(q))
    assert np.array_equal(call(lambda: panda.within_limits(vq)), panda.within_limits(q))
    assert np.array_equal(call(lambda: panda.clamp(vq)), panda.clamp(q))
    assert np.array_equal(call(lambda: panda.fk(vq[0])), panda.fk(q[0]))  # one row of the layout


def test_reversed_input_gives_reversed_results(panda: Robot, batch: tuple[Array, Array]) -> None:
    q, qd = batch
    assert not q[::-1].flags.c_contiguous
    assert np.array_equal(call(lambda: panda.fk(q[::-1])), panda.fk(q)[::-1])
    assert np.array_equal(call(lambda: panda.jacobian_dot(q[::-1], qd[::-1])), panda.jacobian_dot(q, qd)[::-1])
    # reversing the joints of one vector is a different configuration, computed as such
    rev = q[0][::-1]
    assert np.array_equal(call(lambda: panda.fk(rev)), panda.fk(np.ascontiguousarray(rev)))
    assert np.array_equal(call(lambda: panda.clamp(q[:, ::-1])), panda.clamp(np.ascontiguousarray(q[:, ::-1])))


def test_ints_and_float32_convert_once_to_float64(panda: Robot, batch: tuple[Array, Array]) -> None:
    q, qd = batch
    ints = np.array([[0, 1, -1, -2, 1, 2, 0], [1, 0, 2, -1, -2, 1, 1]])
    for dtype in (np.int64, np.int32, np.int16):
        qi = ints.astype(dtype)
        assert np.array_equal(call(lambda: panda.fk(qi)), panda.fk(ints.astype(np.float64)))
    assert np.array_equal(call(lambda: panda.fk([0, 1, -1, -2, 1, 2, 0])), panda.fk(ints[0].astype(float)))
    q32, qd32 = q.astype(np.float32), qd.astype(np.float32)
    assert np.array_equal(call(lambda: panda.fk(q32)), panda.fk(q32.astype(np.float64)))
    assert np.array_equal(call(lambda: panda.jacobian_dot(q32, qd32)),
                          panda.jacobian_dot(q32.astype(np.float64), qd32.astype(np.float64)))
    assert np.array_equal(call(lambda: panda.jacobian(q32[0])), panda.jacobian(q32[0].astype(np.float64)))


# --------------------------------------------------------------------------- URDF


def test_malformed_xml_is_a_urdf_error_with_the_line() -> None:
    xml = edited('<link name="l1"/>', '<link name="l1"></lnk>')
    message = raises(limbkin.UrdfError, "malformed XML", lambda: Robot.from_urdf_string(xml))
    line = line_of(xml, "</lnk>")
    assert re.search(rf"(line {line}\b|\b{line}:\d+)", message), message
    assert issubclass(limbkin.UrdfError, limbkin.LimbkinError)
    assert issubclass(limbkin.LimbkinError, Exception)


def test_malformed_urdf_element_names_the_joint_and_its_line() -> None:
    xml = edited('<parent link="l1"/><child link="l2"/>', '<parent link="l1"/>')
    message = raises(limbkin.UrdfError, "child", lambda: Robot.from_urdf_string(xml))
    assert 'joint "j2"' in message and f"line {J2_LINE}" in message, message


@pytest.mark.parametrize(("xml", "kwargs", "match"), [
    (edited('<child link="l2"/>', '<child link="l9"/>'), {},
     exactly(f'URDF error at joint "j2" (line {J2_LINE}): child link "l9" does not exist')),
    (edited('<parent link="l1"/>', '<parent link="l0"/>'), {},
     exactly(f'URDF error at joint "j2" (line {J2_LINE}): parent link "l0" does not exist')),
    (edited('<parent link="l1"/>', '<parent link="base"/>'), {},
     exactly('URDF error: several leaf links below "base"; choose a tip among: l1, l2')),
    (URDF, {"base": "bse"}, exactly('URDF error: base link "bse" does not exist (links: base, l1, l2)')),
    (URDF, {"tip": "l3"}, exactly('URDF error: tip link "l3" does not exist (links: base, l1, l2)')),
    (URDF, {"base": "l2", "tip": "l1"}, exactly('URDF error: tip link "l1" is not below base link "l2"')),
    (edited('type="revolute">\n    <parent link="l1"/>', 'type="floating">\n    <parent link="l1"/>'), {},
     rf'at joint "j2" \(line {J2_LINE}\): joint type Floating is not supported on a serial chain'),
    (edited('<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>'), {},
     rf'at joint "j2" \(line {J2_LINE}\): the joint axis is zero'),
    (edited('<link name="l2"/>', '<link name="l1"/>'), {}, r'at link "l1".*duplicate link name'),
    (edited('<parent link="l1"/><child link="l2"/>', '<parent link="l1"/><child link="l1"/>'), {},
     'is the child of two joints|several root links'),
    ("", {}, "malformed XML"),
    ("<robo/>", {}, exactly("URDF error: the root element is <robo>, expected <robot> (line 1)")),
])
def test_urdf_without_a_usable_chain_is_a_urdf_error(xml: str, kwargs: dict[str, Any], match: str) -> None:
    raises(limbkin.UrdfError, match, lambda: Robot.from_urdf_string(xml, **kwargs))


def test_invalid_urdf_values_are_model_errors_with_the_line() -> None:
    xml = edited('<limit lower="-1" upper="1" effort="10" velocity="2"/>\n  </joint>\n</robot>',
                 '<limit lower="1" upper="-1" effort="10" velocity="2"/>\n  </joint>\n</robot>')
    message = f'invalid model: joint "j2": lower limit is above the upper limit (line {J2_LINE})'
    raises(limbkin.ModelError, exactly(message), lambda: Robot.from_urdf_string(xml))
    heavy = edited('<link name="l2"/>', '<link name="l2"><inertial><mass value="-1"/>'
                   '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>')
    raises(limbkin.ModelError, exactly('invalid model: link "l2": negative mass (line 4)'),
           lambda: Robot.from_urdf_string(heavy))


def test_several_leaves_of_a_real_robot_are_listed(panda: Robot) -> None:
    raises(limbkin.UrdfError, r'choose a tip among: panda_hand_tcp, panda_leftfinger, panda_rightfinger$',
           lambda: Robot.from_urdf(str(PANDA.urdf)))


def test_nonexistent_urdf_path_is_a_urdf_error(tmp_path: pathlib.Path) -> None:
    missing = tmp_path / "nowhere" / "robot.urdf"
    for path in (str(missing), missing):
        raises(limbkin.UrdfError, "cannot read " + re.escape(str(missing)), lambda: Robot.from_urdf(path))
    raises(limbkin.UrdfError, "cannot read " + re.escape(str(tmp_path)), lambda: Robot.from_urdf(tmp_path))
    raises(TypeError, "", lambda: Robot.from_urdf(42))  # type: ignore[arg-type]


# ------------------------------------------------------------------------ DH rows


R = {"type": "R", "a": 1.0}
P = pytest.param
IMPROPER = "the rotation is not a proper rotation matrix"


@pytest.mark.parametrize(("rows", "kwargs", "exc", "match"), [
    P([R, {"type": "R", "alpah": 0.5}], {}, ValueError,
      r'^rows\[1\]: unknown key "alpah" \(allowed: type, a, alpha, d,', id="unknown key"),
    P([{"a": 1.0}], {}, ValueError, exactly('rows[0]: missing key "type" ("R" or "P")'), id="missing type"),
    P([{"type": "X"}], {}, ValueError,
      exactly('rows[0]: type must be "R" or "P" (revolute/prismatic), got "X"'), id="bad type"),
    P([{"type": 1}], {}, TypeError, exactly("rows[0]: type must be a string"), id="type not a string"),
    P([R], {"convention": "denavit"}, ValueError,
      exactly('convention: expected "standard" or "modified", got "denavit"'), id="bad convention"),
    P([{"type": "R", "d": float("nan")}], {}, ValueError, exactly("rows[0]: d is NaN"), id="NaN d"),
    P([R, {"type": "P", "theta": float("inf")}], {}, ValueError, exactly("rows[1]: theta must be finite"),
      id="inf theta"),
    P([{"type": "R", "lower": float("nan")}], {}, ValueError, exactly("rows[0]: lower is NaN"), id="NaN lower"),
    P([{"type": "R", "a": "1.0"}], {}, TypeError, exactly("rows[0]: a must be a number"), id="string value"),
    P([R, [("type", "R")]], {}, TypeError, exactly("rows[1]: expected a dict"), id="row not a dict"),
    P([{"type": "R", 3: 1.0}], {}, TypeError, exactly("rows[0]: keys must be strings"), id="non-string key"),
    P([{"type": "R", "com": [0, 0, 0]}], {}, ValueError, exactly("rows[0]: com and inertia need a mass"),
      id="com without mass"),
    P([{"type": "R", "mass": 1.0, "inertia": np.eye(3)[:2]}], {}, ValueError,
      exactly("rows[0]: inertia: expected shape (3, 3), got (2, 3)"), id="inertia shape"),
    P([{"type": "R", "mass": -1.0}], {}, limbkin.ModelError, exactly('invalid model: link "link1": negative mass'),
      id="negative mass"),
    P([{"type": "R", "lower": 1.0, "upper": 0.0}], {}, limbkin.ModelError,
      exactly('invalid model: joint "joint1": lower limit is above the upper limit'), id="lower above upper"),
    P([{"type": "R", "velocity": -1.0}], {}, limbkin.ModelError, "velocity and effort limits must be >= 0",
      id="negative velocity"),
    P([{"type": "R", "name": "j"}, {"type": "R", "name": "j"}], {}, limbkin.ModelError,
      exactly('invalid model: duplicate joint name "j"'), id="duplicate names"),
    P([], {}, limbkin.ModelError, exactly("invalid model: the chain has no movable joint"), id="no rows"),
    # the error must name the argument the user passed, not an internal joint placement
    P([R], {"base": np.diag([2.0, 2.0, 2.0, 1.0])}, limbkin.ModelError, exactly(f"invalid model: base: {IMPROPER}"),
      id="non-rigid base"),
    P([R], {"base": 2 * np.eye(4)}, ValueError,
      exactly("base: the last row of a homogeneous transform must be [0, 0, 0, 1]"), id="base last row"),
    P([R], {"base": np.eye(4)[:3]}, ValueError, exactly("base: expected shape (4, 4), got (3, 4)"), id="base shape"),
    P([R], {"tool": np.eye(3)}, ValueError, exactly("tool: expected shape (4, 4), got (3, 3)"), id="tool shape"),
    P([R], {"tool": np.eye(4).ravel()}, ValueError, exactly("tool: expected shape (4, 4), got (16,)"),
      id="flat tool"),
    P([R], {"tool": np.diag([1.0, -1.0, 1.0, 1.0])}, limbkin.ModelError, exactly(f"invalid model: tool: {IMPROPER}"),
      id="improper tool"),
    P([R], {"tool": np.full((4, 4), np.inf)}, ValueError, exactly("tool: NaN or inf at tool[0, 0]"), id="inf tool"),
])
def test_bad_dh_rows(rows: Any, kwargs: dict[str, Any], exc: type[Exception], match: str) -> None:
    raises(exc, match, lambda: Robot.from_dh(rows, **kwargs))


def test_dh_rows_must_be_iterable() -> None:
    raises(TypeError, r"^rows: expected a sequence of dicts \(one per DH row\), got int$", lambda: Robot.from_dh(5))  # type: ignore[arg-type]


# --------------------------------------------------------------------- ChainBuilder


def chain() -> ChainBuilder:
    return ChainBuilder().revolute("a")


@pytest.mark.parametrize(("make", "exc", "match"), [
    P(lambda: chain().body("b", mass=-1.0), limbkin.ModelError, exactly('invalid model: link "b": negative mass'),
      id="negative mass"),
    P(lambda: chain().body("b", mass=float("nan")), ValueError, exactly("bodies[0]: mass is NaN"), id="NaN mass"),
    P(lambda: chain().body("b", mass=1.0, inertia=[[1, 2, 0], [0, 1, 0], [0, 0, 1]]), limbkin.ModelError,
      exactly('invalid model: link "b": rotational inertia is not symmetric'), id="asymmetric inertia"),
    P(lambda: ChainBuilder().revolute("a", axis=(0, 0, 0)), limbkin.ModelError,
      exactly('invalid model: joint "a": the axis is zero'), id="zero axis"),
    P(lambda: ChainBuilder().revolute("a", axis=(0, np.nan, 1)), ValueError,
      exactly("joints[0]: axis: NaN or inf at joints[0]: axis[1]"), id="NaN axis"),
    P(lambda: chain().prismatic("a"), limbkin.ModelError, exactly('invalid model: duplicate joint name "a"'),
      id="duplicate joint"),
    P(lambda: ChainBuilder(), limbkin.ModelError, exactly("invalid model: the chain has no movable joint"),
      id="no joint"),
    P(lambda: chain().tip("nope"), limbkin.ModelError, exactly('invalid model: tip frame "nope" does not exist'),
      id="unknown tip"),
    P(lambda: ChainBuilder().revolute("a", lower=1.0, upper=0.0), limbkin.ModelError,
      exactly('invalid model: joint "a": lower limit is above the upper limit'), id="lower above upper"),
    P(lambda: ChainBuilder().revolute("a", origin=np.diag([1.0, 1.0, 3.0, 1.0])), limbkin.ModelError,
      exactly(f'invalid model: joint "a" placement: {IMPROPER}'), id="non-rigid origin"),
    P(lambda: chain().frame("f").frame("f"), limbkin.ModelError, exactly('invalid model: duplicate frame name "f"'),
      id="duplicate frame"),
    # a user frame must not silently replace the base frame everything is expressed in
    P(lambda: chain().frame("base", origin=np.eye(4)), limbkin.ModelError,
      exactly('invalid model: duplicate frame name "base"'), id="frame named like the base"),
    P(lambda: chain().gravity([0.0, 0.0, np.nan]), ValueError, exactly("gravity: NaN or inf at gravity[2]"),
      id="NaN gravity"),
    P(lambda: ChainBuilder().revolute("a", damping=-1.0), limbkin.ModelError,
      exactly('invalid model: joint "a": damping must be finite and >= 0'), id="negative damping"),
])
def test_bad_chain_builder_input(make: Callable[[], ChainBuilder], exc: type[Exception], match: str) -> None:
    raises(exc, match, lambda: make().build())


def test_bad_chain_spec_dict() -> None:
    spec = ChainBuilder().revolute("a").spec()
    raises(ValueError, r'^chain: unknown key "gravty"', lambda: Robot._from_chain({**spec, "gravty": [0, 0, 1]}))
    raises(TypeError, exactly("chain: expected a dict"), lambda: Robot._from_chain([]))  # type: ignore[arg-type]
    body = {"joint": -1, "name": "b", "mass": 1.0}
    raises(TypeError, exactly("bodies[0]: joint must be an index >= 0"),
           lambda: Robot._from_chain({**spec, "bodies": [body]}))
    raises(limbkin.ModelError, exactly('invalid model: body "b": joint 5 does not exist'),
           lambda: Robot._from_chain({**spec, "bodies": [{**body, "joint": 5}]}))


# ------------------------------------------------------- construction and pickling


def test_robot_has_no_public_constructor() -> None:
    raises(TypeError, "cannot create", lambda: Robot())


def test_invalid_pickle_state_is_a_value_error() -> None:
    state = limbkin.robots.rrp().__reduce__()[1][0]
    for bad in (b"", b"garbage", state[: len(state) // 2]):
        raises(ValueError, "^invalid Robot state", lambda: Robot._from_state(bad))
    raises(TypeError, "", lambda: Robot._from_state("not bytes"))  # type: ignore[arg-type]


def test_inconsistent_pickle_state_is_rejected_not_a_panic() -> None:
    # postcard encodes the tool frame as: name ("\x04tool"), parent joint (varint 3), ...
    state = limbkin.robots.rrp().__reduce__()[1][0]
    assert state.count(b"\x04tool\x03") == 1
    bad = state.replace(b"\x04tool\x03", b"\x04tool\x09")  # parent joint 9 of a 3-joint chain
    raises(ValueError, "^invalid Robot state", lambda: Robot._from_state(bad).fk(np.zeros(3)))
