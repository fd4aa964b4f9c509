"""The bad-input sweep: every public callable of limbkin called with wrong arguments.

Covered: every public method, property and static constructor of ``limbkin.Robot``, every
method of ``limbkin.ChainBuilder``, ``limbkin.path`` (``Path``, ``line``, ``arc``,
``waypoints`` and Path's properties), the module functions (``rotation_to_rpy`` …),
``limbkin.robots``' factories, ``limbkin.builder.transform`` and the methods of the result
classes. ``TABLE`` says, per public name, how to call it validly and the kind of each
argument; the kind says how to corrupt it (wrong types, shapes, dtypes, NaN / ±inf, empty
and huge batches, bad counts and times, unknown names, bad option strings) and what is
promised then:

- ``TypeError`` for a wrong type (str, None where not allowed, dict, object(), complex,
  bool / object / str / complex arrays), ``ValueError`` for a wrong shape, NaN / inf, a
  value out of range or an unknown option string, ``KeyError`` for an unknown frame or
  joint, a ``limbkin.LimbkinError`` subclass for model problems (``UrdfError``,
  ``ModelError``); a batch too large to allocate may be a ``MemoryError``;
- the message names the argument (the argument's name as a word of the message);
- never a ``pyo3_runtime.PanicException`` (a ``BaseException``), never a crash or a hang.

The cases run in a child interpreter (``python -c``), one line of JSON per case, so that a
segfault or an abort is reported as a failing case (the sweep then resumes after it) rather
than killing pytest; a case that runs longer than ``CASE_TIMEOUT`` is reported as a hang.

``test_every_public_name_is_in_the_table`` enumerates the API (``dir()`` and the stubs
``_limbkin.pyi``), so that a public method added later without a row here fails, and
``test_every_parameter_is_corrupted`` does the same for a new parameter. Observed defects
are ``KNOWN_DEFECTS`` (strict xfails, with the observed behaviour as the reason).
"""

from __future__ import annotations

import ast
import copy
import dataclasses
import functools
import inspect
import json
import os
import pathlib
import re
import selectors
import subprocess
import sys
import tempfile
import time
import warnings
from typing import Any, Callable, Iterable, Optional, Sequence

import numpy as np
import pytest

import limbkin
from limbkin import ChainBuilder, Robot
from limbkin import builder as lbuilder
from limbkin import path as lpath
from limbkin import results as lresults
from limbkin import robots as lrobots

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
PANDA_URDF = "tests/models/panda.urdf"  # relative to ROOT, the cwd of the child
STUBS = HERE.parent / "limbkin" / "_limbkin.pyi"
CASE_TIMEOUT = 20.0  # s, per case in the child
B = 4  # rows of the batched variants
HUGE = 10**12  # rows of a zero-stride broadcast view (50.9 TiB if copied)
MILLION = 10**6  # rows of the large-but-feasible batches (cheap methods only)


# ------------------------------------------------------------------- expectations


@dataclasses.dataclass(frozen=True)
class Raises:
    """The call must raise one of ``types`` (names: builtins or ``limbkin.X``) with a message
    naming one of ``names`` (as a word) and matching ``match`` (re.search), if given."""

    types: tuple[str, ...]
    names: tuple[str, ...] = ()
    match: Optional[str] = None
    unnamed: tuple[str, ...] = ()  # types whose message need not name the argument (MemoryError)


@dataclasses.dataclass(frozen=True)
class Ok:
    """The call must return; ``check(result)`` returns a complaint or None."""

    check: Optional[Callable[[Any], Optional[str]]] = None


def T(*names: str, match: Optional[str] = None) -> Raises:
    return Raises(("TypeError",), names, match)


def V(*names: str, match: Optional[str] = None) -> Raises:
    return Raises(("ValueError",), names, match)


def K(match: str) -> Raises:
    return Raises(("KeyError",), (), match)


def names_of(arg: str, also: Sequence[str] = ()) -> tuple[str, ...]:
    return (arg, *also)


# --------------------------------------------------------------------- the context


class Ctx:
    """What the cases run on (built once in the child)."""

    def __init__(self) -> None:
        self.robots = {
            "panda": Robot.from_urdf(PANDA_URDF, base="panda_link0", tip="panda_hand"),
            "puma": lrobots.puma560(),
        }
        self._cache: dict[str, Any] = {}

    def robot(self, key: str) -> Robot:
        return self.robots[key]

    def trajectory(self) -> lresults.Trajectory:
        if "trajectory" not in self._cache:
            r = self.robots["puma"]
            self._cache["trajectory"] = r.follow_path(**follow_path_valid(r))
        return self._cache["trajectory"]

    def scan(self) -> lresults.ScanResult:
        if "scan" not in self._cache:
            self._cache["scan"] = self.robots["puma"].singularity_scan(samples=50, refine=False)
        return self._cache["scan"]


# ----------------------------------------------------------------- valid inputs

SEEDS = {"q": 1, "qd": 2, "qdd": 3, "tau": 4, "wrench": 5, "direction": 6, "twist": 7, "null_gradient": 8}


def inner_shape(r: Robot, name: str) -> tuple[int, ...]:
    """The per-state shape of the input ``name``."""
    return {"wrench": (6,), "direction": (3,), "twist": (6,)}.get(name, (r.dof,))


def state(r: Robot, name: str, rows: Optional[int] = None) -> np.ndarray:
    """A valid value of the per-state input ``name``: one state (rows None) or a batch."""
    if name in ("q", "q0", "q_ref"):
        return r.random_configuration(rows, seed=SEEDS["q"])
    if name == "direction":
        d = np.array([0.0, 0.0, 1.0])
        return d if rows is None else np.tile(d, (rows, 1))
    shape = inner_shape(r, name) if rows is None else (rows, *inner_shape(r, name))
    scale = 0.01 if name in ("twist", "null_gradient") else 1.0
    return scale * np.random.default_rng(SEEDS.get(name, 9)).uniform(-1.0, 1.0, shape)


# ------------------------------------------------------------------------ kinds
# A kind yields corruptions: (label, mode, value(robot, kwargs) -> new value, expectation);
# mode "single" corrupts the valid single-state call, "batch" the valid batch call.

Corruption = tuple[str, str, Callable[[Any, dict[str, Any]], Any], "Raises | Ok"]


class Kind:
    def corruptions(self, arg: str) -> list[Corruption]:
        raise NotImplementedError


@dataclasses.dataclass
class Real(Kind):
    """A real array argument: ``shape(robot)`` per state; ``batch``: a (B, *shape) batch is
    accepted too; ``first``: it sets the batch size (other inputs must be "like" it);
    ``optional``: None is valid; ``also``: other names the message may use (e.g. "R")."""

    shape: Callable[[Any], tuple[int, ...]]
    batch: bool = True
    first: bool = False
    optional: bool = False
    also: tuple[str, ...] = ()
    nonfinite: bool = True  # NaN / inf entries are errors
    short: int = 1  # "too short" removes this many entries of the last axis

    def corruptions(self, arg: str) -> list[Corruption]:
        n = names_of(arg, self.also)
        S = self.shape

        def good(r: Any, kw: dict[str, Any]) -> np.ndarray:
            return np.zeros(S(r)) + 0.5

        def reshape(f: Callable[[tuple[int, ...]], tuple[int, ...]]) -> Callable[[Any, dict[str, Any]], Any]:
            return lambda r, kw: np.full(f(S(r)), 0.5)

        out: list[Corruption] = [
            ("str", "single", lambda r, kw: "abc", T(*n)),
            ("dict", "single", lambda r, kw: {"a": 1.0}, T(*n)),
            ("object", "single", lambda r, kw: object(), T(*n)),
            ("complex_scalar", "single", lambda r, kw: 1j, T(*n)),
            ("bool_array", "single", lambda r, kw: np.ones(S(r), dtype=bool), T(*n)),
            ("object_array", "single", lambda r, kw: good(r, kw).astype(object), T(*n)),
            ("str_array", "single", lambda r, kw: good(r, kw).astype(str), T(*n)),
            ("complex_array", "single", lambda r, kw: good(r, kw).astype(complex), T(*n)),
            ("ragged_list", "single", lambda r, kw: [good(r, kw).ravel().tolist(), [0.5]],
             Raises(("ValueError", "TypeError"), n)),
            ("too_short", "single", reshape(lambda s: (*s[:-1], s[-1] - self.short)), V(*n)),
            ("too_long", "single", reshape(lambda s: (*s[:-1], s[-1] + 1)), V(*n)),
            ("extra_dims", "single", reshape(lambda s: (2, 3, *s) if self.batch else (2, *s)), V(*n)),
            ("zero_d", "single", lambda r, kw: np.float64(0.5), V(*n)),
            ("empty_flat", "single", lambda r, kw: np.zeros(0), V(*n)),
        ]
        if not self.optional:
            out.append(("None", "single", lambda r, kw: None, T(*n)))
        if self.nonfinite:
            for label, bad in (("nan", np.nan), ("inf", np.inf), ("-inf", -np.inf)):
                def nonfinite(r: Any, kw: dict[str, Any], bad: float = bad) -> np.ndarray:
                    v = np.array(kw[arg] if kw.get(arg) is not None else good(r, kw), dtype=float)
                    v.reshape(-1)[min(2, v.size - 1)] = bad
                    return v
                out.append((label, "single", nonfinite, V(*n, match="NaN|inf|finite")))
        if self.batch:
            if self.nonfinite:
                def nan_row(r: Any, kw: dict[str, Any]) -> np.ndarray:
                    v = np.array(kw[arg] if kw.get(arg) is not None else np.stack([good(r, kw)] * B), dtype=float)
                    v[1].reshape(-1)[0] = np.nan
                    return v
                out.append(("nan_in_batch", "batch", nan_row, V(*n, match="NaN|inf|finite")))
            if not self.first:
                out.append(("batch_mismatch", "batch", lambda r, kw: np.full((B - 1, *S(r)), 0.5), V(*n)))
        return out


def dof(r: Robot) -> tuple[int, ...]:
    return (r.dof,)


def fixed(*shape: int) -> Callable[[Any], tuple[int, ...]]:
    return lambda r: shape


@dataclasses.dataclass
class Frame(Kind):
    """A frame name, or None (the tool frame)."""

    key: str = "KeyError"  # what an unknown name raises
    optional: bool = True
    also: tuple[str, ...] = ()

    def corruptions(self, arg: str) -> list[Corruption]:
        n = names_of(arg, self.also)
        unknown = Raises((self.key,), (), r'"nope"') if self.key != "KeyError" else K(r'^no frame named "nope"')
        out: list[Corruption] = [
            ("int", "single", lambda r, kw: 3, T(*n)),
            ("bytes", "single", lambda r, kw: b"tool", T(*n)),
            ("list", "single", lambda r, kw: ["tool"], T(*n)),
            ("unknown", "single", lambda r, kw: "nope", unknown),
            ("empty_name", "single", lambda r, kw: "", Raises(unknown.types, (), r'""')),
        ]
        if self.key == "KeyError":
            out.append(("joint_name_not_frame", "single", lambda r, kw: r.joint_names[0], K("^no frame named")))
        if not self.optional:
            out.append(("None", "single", lambda r, kw: None, T(*n)))
        return out


@dataclasses.dataclass
class Option(Kind):
    """An option string among ``values``."""

    values: tuple[str, ...]
    optional: bool = False

    def corruptions(self, arg: str) -> list[Corruption]:
        out: list[Corruption] = [
            ("bogus", "single", lambda r, kw: "bogus", V(arg, match=r"bogus")),
            ("empty_str", "single", lambda r, kw: "", V(arg)),
            ("upper_case", "single", lambda r, kw: self.values[0].upper(), V(arg)),
            ("int", "single", lambda r, kw: 3, T(arg)),
            ("bytes", "single", lambda r, kw: self.values[0].encode(), T(arg)),
        ]
        if not self.optional:
            out.append(("None", "single", lambda r, kw: None, T(arg)))
        return out


@dataclasses.dataclass
class Task(Kind):
    """A task: "full", "linear", "angular" or row indices; every bad one is a ValueError
    (test_analysis.py / test_control.py promise it, for 3 and None too)."""

    def corruptions(self, arg: str) -> list[Corruption]:
        bad = {"bogus": "bogus", "empty_str": "", "empty_list": [], "index_6": [0, 6], "negative": [-1],
               "float_index": [0.5], "str_index": ["x"], "duplicate": [1, 1], "int": 3, "None": None,
               "bool_index": [True], "dict": {"a": 1}}
        return [(label, "single", constant(v), V(arg)) for label, v in bad.items()]


def constant(v: Any) -> Callable[[Any, dict[str, Any]], Any]:
    return lambda r, kw: v


@dataclasses.dataclass
class IkTask(Kind):
    def corruptions(self, arg: str) -> list[Corruption]:
        return Option(("pose", "position", "orientation")).corruptions(arg)


@dataclasses.dataclass
class Float(Kind):
    """A real number: ``low`` "pos" (> 0), "nonneg" (>= 0) or "any"; ``finite``: ±inf is an
    error; ``optional``: None is valid; ``negative``: the exception a negative value raises."""

    low: str = "pos"
    finite: bool = True
    optional: bool = False
    negative: tuple[str, ...] = ("ValueError",)
    nonfinite: tuple[str, ...] = ("ValueError",)
    also: tuple[str, ...] = ()

    def corruptions(self, arg: str) -> list[Corruption]:
        n = names_of(arg, self.also)
        out: list[Corruption] = [
            ("nan", "single", lambda r, kw: float("nan"), Raises(("ValueError",), n)),
            ("str", "single", lambda r, kw: "1.0", T(*n)),
            ("complex", "single", lambda r, kw: 1j, T(*n)),
            ("object", "single", lambda r, kw: object(), T(*n)),
            ("array_2", "single", lambda r, kw: np.array([1.0, 2.0]), Raises(("TypeError", "ValueError"), n)),
            ("list", "single", lambda r, kw: [1.0], T(*n)),
        ]
        if self.finite:
            out.append(("inf", "single", lambda r, kw: float("inf"), Raises(self.nonfinite, n)))
            out.append(("-inf", "single", lambda r, kw: float("-inf"), Raises(self.nonfinite, n)))
        if self.low in ("pos", "nonneg"):
            out.append(("negative", "single", lambda r, kw: -1.0, Raises(self.negative, n)))
        if self.low == "pos":
            out.append(("zero", "single", lambda r, kw: 0.0, Raises(self.negative, n)))
        if not self.optional:
            out.append(("None", "single", lambda r, kw: None, T(*n)))
        return out


@dataclasses.dataclass
class Int(Kind):
    """An integer count >= ``low``; ``optional``: None is valid."""

    low: int = 0
    optional: bool = False

    def corruptions(self, arg: str) -> list[Corruption]:
        out: list[Corruption] = [
            ("minus_one", "single", lambda r, kw: -1, V(arg)),
            ("minus_five", "single", lambda r, kw: -5, V(arg)),
            ("float", "single", lambda r, kw: 2.5, T(arg)),
            ("str", "single", lambda r, kw: "3", T(arg)),
            ("bool", "single", lambda r, kw: True, T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("too_large", "single", lambda r, kw: 10**30, Raises(("ValueError", "OverflowError", "MemoryError"), (arg,))),
        ]
        if self.low >= 1:
            out.append(("zero", "single", lambda r, kw: 0, V(arg)))
        if not self.optional:
            out.append(("None", "single", lambda r, kw: None, T(arg)))
        return out


@dataclasses.dataclass
class Bool(Kind):
    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("str", "single", lambda r, kw: "yes", T(arg)),
            ("None", "single", lambda r, kw: None, T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("list", "single", lambda r, kw: [True], T(arg)),
        ]


@dataclasses.dataclass
class Name(Kind):
    """A name (str): ``unknown`` is what an unknown one raises (None: no such case)."""

    unknown: Optional[Raises] = None
    optional: bool = False

    def corruptions(self, arg: str) -> list[Corruption]:
        out: list[Corruption] = [
            ("int", "single", lambda r, kw: 3, T(arg)),
            ("bytes", "single", lambda r, kw: b"x", T(arg)),
            ("list", "single", lambda r, kw: ["x"], T(arg)),
        ]
        if not self.optional:
            out.append(("None", "single", lambda r, kw: None, T(arg)))
        if self.unknown is not None:
            out.append(("unknown", "single", lambda r, kw: "nope", self.unknown))
        return out


@dataclasses.dataclass
class Fext(Kind):
    """External wrenches: {frame name: (6,) or (B, 6)}."""

    def corruptions(self, arg: str) -> list[Corruption]:
        def on(value: Callable[[Any], Any]) -> Callable[[Any, dict[str, Any]], Any]:
            return lambda r, kw: {r.tip_name: value(r)}

        return [
            ("list", "single", lambda r, kw: [np.zeros(6)], T(arg)),
            ("str", "single", lambda r, kw: "wrench", T(arg)),
            ("int_key", "single", lambda r, kw: {3: np.zeros(6)}, T(arg)),
            ("unknown_frame", "single", lambda r, kw: {"nope": np.zeros(6)}, K(r'no frame named "nope"')),
            ("value_str", "single", on(lambda r: "abc"), T(arg)),
            ("value_None", "single", on(lambda r: None), T(arg)),
            ("value_complex", "single", on(lambda r: np.zeros(6, dtype=complex)), T(arg)),
            ("value_bool", "single", on(lambda r: np.zeros(6, dtype=bool)), T(arg)),
            ("value_short", "single", on(lambda r: np.zeros(5)), V(arg)),
            ("value_extra_dims", "single", on(lambda r: np.zeros((2, 3, 6))), V(arg)),
            ("value_nan", "single", on(lambda r: np.array([0, 0, np.nan, 0, 0, 0])), V(arg)),
            ("value_inf", "single", on(lambda r: np.array([0, 0, 0, 0, 0, np.inf])), V(arg)),
            ("value_batch_mismatch", "batch", on(lambda r: np.zeros((B - 1, 6))), V(arg)),
            ("value_batch_for_one_state", "single", on(lambda r: np.zeros((2, 6))), V(arg)),
        ]


@dataclasses.dataclass
class Out(Kind):
    """``out``: a float64, C-contiguous, writeable array of exactly the result's shape."""

    def corruptions(self, arg: str) -> list[Corruption]:
        def like(r: Any, kw: dict[str, Any], f: Callable[[np.ndarray], Any]) -> Any:
            return f(np.asarray(kw["__result__"]))

        return [
            ("str", "single", lambda r, kw: "out", T(arg)),
            ("list", "single", lambda r, kw: like(r, kw, lambda a: a.tolist()), T(arg)),
            ("float32", "single", lambda r, kw: like(r, kw, lambda a: a.astype(np.float32)), T(arg)),
            ("int64", "single", lambda r, kw: like(r, kw, lambda a: a.astype(np.int64)), T(arg)),
            ("complex128", "single", lambda r, kw: like(r, kw, lambda a: a.astype(complex)), T(arg)),
            ("wrong_shape", "single", lambda r, kw: like(r, kw, lambda a: np.zeros((*a.shape, 2))), V(arg)),
            ("zero_d", "single", lambda r, kw: np.float64(0.0), Raises(("ValueError", "TypeError"), (arg,))),
            ("read_only", "single", lambda r, kw: like(r, kw, read_only), V(arg)),
            ("strided", "single", lambda r, kw: like(r, kw, strided), V(arg)),
            ("batch_too_short", "batch", lambda r, kw: like(r, kw, lambda a: np.zeros((B - 1, *a.shape[1:]))), V(arg)),
        ]


def read_only(a: np.ndarray) -> np.ndarray:
    b = np.zeros_like(a)
    b.flags.writeable = False
    return b


def strided(a: np.ndarray) -> np.ndarray:
    return np.zeros((*a.shape[:-1], 2 * a.shape[-1]))[..., ::2]


@dataclasses.dataclass
class Seed(Kind):
    """``seed`` of random_configuration: whatever numpy.random.default_rng takes."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("negative", "single", lambda r, kw: -1, V(arg)),
            ("str", "single", lambda r, kw: "x", T(arg)),
            ("float", "single", lambda r, kw: 1.5, T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("complex", "single", lambda r, kw: 1j, T(arg)),
        ]


@dataclasses.dataclass
class Torque(Kind):
    """``torque`` of simulate: None, a number or (dof,) array, f(t, q, qd), "pd" or
    "computed_torque"."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("bogus", "single", lambda r, kw: "bogus", V(arg, match="bogus")),
            ("empty_str", "single", lambda r, kw: "", V(arg)),
            ("upper_case", "single", lambda r, kw: "PD", V(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("dict", "single", lambda r, kw: {}, T(arg)),
            ("complex", "single", lambda r, kw: 1j, T(arg)),
            ("bool_array", "single", lambda r, kw: np.ones(r.dof, dtype=bool), T(arg)),
            ("str_array", "single", lambda r, kw: np.zeros(r.dof).astype(str), T(arg)),
            ("too_short", "single", lambda r, kw: np.zeros(r.dof - 1), V(arg)),
            ("too_long", "single", lambda r, kw: np.zeros(r.dof + 1), V(arg)),
            ("extra_dims", "single", lambda r, kw: np.zeros((2, r.dof)), V(arg)),
            ("nan_array", "single", lambda r, kw: np.full(r.dof, np.nan), V(arg)),
            ("inf_scalar", "single", lambda r, kw: float("inf"), V(arg)),
            ("nan_scalar", "single", lambda r, kw: float("nan"), V(arg)),
            ("callback_str", "single", lambda r, kw: (lambda t, q, qd: "x"), T(arg)),
            ("callback_None", "single", lambda r, kw: (lambda t, q, qd: None), T(arg)),
            ("callback_short", "single", lambda r, kw: (lambda t, q, qd: np.zeros(r.dof - 1)), V(arg)),
            ("callback_nan", "single", lambda r, kw: (lambda t, q, qd: np.full(r.dof, np.nan)), V(arg)),
            ("callback_complex", "single", lambda r, kw: (lambda t, q, qd: np.zeros(r.dof, dtype=complex)), T(arg)),
            ("callback_raises", "single", lambda r, kw: raising_callback, Raises(("test_sweep.Boom",), (), "from the callback")),
            ("callback_arity", "single", lambda r, kw: (lambda: 0), Raises(("TypeError",), (), "positional argument")),
        ]


class Boom(RuntimeError):
    """The user's exception, raised by a torque callback: it must reach the caller as is."""


class BoomBar:
    """A progress bar whose update raises: the error must reach the caller as is."""

    def update(self, n: int) -> None:
        raise Boom("from the bar")

    def close(self) -> None:
        pass


class HalfBar:
    """A progress object without close()."""

    def update(self, n: int) -> None:
        pass


@dataclasses.dataclass
class ProgressArg(Kind):
    """``progress=``: None/True/False or an object with update(n) and close()."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("int", "single", lambda r, kw: 3, T(arg)),
            ("str", "single", lambda r, kw: "yes", T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("no_close", "single", lambda r, kw: HalfBar(), T(arg)),
            ("raising_bar", "single", lambda r, kw: BoomBar(), Raises(("test_sweep.Boom",), (), "from the bar")),
        ]


def raising_callback(t: float, q: Any, qd: Any) -> Any:
    raise Boom("from the callback")


@dataclasses.dataclass
class Gain(Kind):
    """kp / kd of the built-in controllers: a number or a (dof,) array, finite."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("str", "single", lambda r, kw: "x", T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("complex", "single", lambda r, kw: 1j, T(arg)),
            ("bool_array", "single", lambda r, kw: np.ones(r.dof, dtype=bool), T(arg)),
            ("too_short", "single", lambda r, kw: np.ones(r.dof - 1), V(arg)),
            ("extra_dims", "single", lambda r, kw: np.ones((2, r.dof)), V(arg)),
            ("nan", "single", lambda r, kw: float("nan"), V(arg)),
            ("inf", "single", lambda r, kw: float("inf"), V(arg)),
            ("nan_array", "single", lambda r, kw: np.full(r.dof, np.nan), V(arg)),
        ]


@dataclasses.dataclass
class Joints(Kind):
    """``joints`` of singularity_scan: None or a sequence of indices / joint names."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("empty", "single", lambda r, kw: [], V(arg)),
            ("index_out_of_range", "single", lambda r, kw: [0, r.dof], V(arg)),
            ("negative", "single", lambda r, kw: [-1], V(arg)),
            ("str", "single", lambda r, kw: "joint1", V(arg)),
            ("int", "single", lambda r, kw: 3, V(arg)),
            ("float_index", "single", lambda r, kw: [1.5], V(arg)),
            ("bool_index", "single", lambda r, kw: [True], V(arg)),
            ("unknown_name", "single", lambda r, kw: ["nope"], K(r'no joint named "nope"')),
            ("object", "single", lambda r, kw: object(), V(arg)),
        ]


@dataclasses.dataclass
class PathArg(Kind):
    """``path`` of follow_path: a limbkin.path.Path."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("None", "single", lambda r, kw: None, T(arg)),
            ("str", "single", lambda r, kw: "line", T(arg)),
            ("dict", "single", lambda r, kw: {"kind": "line"}, T(arg)),
            ("array", "single", lambda r, kw: np.zeros((2, 3)), T(arg)),
        ]


@dataclasses.dataclass
class FilePath(Kind):
    """A file path (str or os.PathLike): ``missing`` is what a missing file raises."""

    missing: Raises

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("None", "single", lambda r, kw: None, T(arg)),
            ("int", "single", lambda r, kw: 42, T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("list", "single", lambda r, kw: ["x.urdf"], T(arg)),
            ("missing_file", "single", lambda r, kw: "/nonexistent/limbkin/robot.urdf", self.missing),
            ("empty_str", "single", lambda r, kw: "", self.missing),
            ("directory", "single", lambda r, kw: tempfile.gettempdir(), self.missing),
        ]


@dataclasses.dataclass
class Limits(Kind):
    """``limits`` of the URDF readers: {name in URDF_LIMITS: int >= 0}."""

    def corruptions(self, arg: str) -> list[Corruption]:
        return [
            ("str", "single", lambda r, kw: "max_depth", T(arg)),
            ("list", "single", lambda r, kw: [("max_depth", 10)], T(arg)),
            ("unknown_key", "single", lambda r, kw: {"max_dpeth": 10}, Raises(("ValueError", "KeyError"), (arg,), "max_dpeth")),
            ("int_key", "single", lambda r, kw: {3: 10}, T(arg)),
            ("negative", "single", lambda r, kw: {"max_depth": -1}, V(arg, "max_depth")),
            ("float_value", "single", lambda r, kw: {"max_depth": 2.5}, T(arg, "max_depth")),
            ("str_value", "single", lambda r, kw: {"max_depth": "10"}, T(arg, "max_depth")),
            ("None_value", "single", lambda r, kw: {"max_depth": None}, T(arg, "max_depth")),
            ("too_large", "single", lambda r, kw: {"max_depth": 10**30},
             Raises(("ValueError", "OverflowError"), (arg, "max_depth"))),
            ("document_beyond_bytes", "single", lambda r, kw: {"max_bytes": 100},
             Raises(("limbkin.UrdfError",), ("max_bytes",))),
            ("document_beyond_depth", "single", lambda r, kw: {"max_depth": 1},
             Raises(("limbkin.UrdfError",), ("max_depth",))),
        ]


@dataclasses.dataclass
class Xml(Kind):
    """``xml`` of from_urdf_string."""

    def corruptions(self, arg: str) -> list[Corruption]:
        U = Raises(("limbkin.UrdfError",), ())
        return [
            ("None", "single", lambda r, kw: None, T(arg)),
            ("int", "single", lambda r, kw: 42, T(arg)),
            ("object", "single", lambda r, kw: object(), T(arg)),
            ("list", "single", lambda r, kw: ["<robot/>"], T(arg)),
            ("empty", "single", lambda r, kw: "", U),
            ("truncated", "single", lambda r, kw: kw[arg][: len(kw[arg]) // 2], U),
            ("not_xml", "single", lambda r, kw: "robot", U),
            ("nul_byte", "single", lambda r, kw: "<robot name=\"\x00\"/>", U),
            ("deep_nesting", "single", lambda r, kw: '<robot name="r">' + "<a>" * 200_000 + "</a>" * 200_000 + "</robot>",
             Raises(("limbkin.UrdfError",), ("max_depth",))),
            ("long_name", "single", lambda r, kw: f'<robot name="{"n" * 5000}"/>',
             Raises(("limbkin.UrdfError",), ("max_name_length",))),
            ("no_joint", "single", lambda r, kw: '<robot name="r"><link name="a"/></robot>',
             Raises(("limbkin.UrdfError", "limbkin.ModelError"), ())),
        ]


@dataclasses.dataclass
class Rows(Kind):
    """``rows`` of from_dh: an iterable of dicts."""

    def corruptions(self, arg: str) -> list[Corruption]:
        n = (arg,)
        return [
            ("None", "single", lambda r, kw: None, T(*n)),
            ("int", "single", lambda r, kw: 5, T(*n)),
            ("str", "single", lambda r, kw: "RR", T(*n)),
            ("list_of_objects", "single", lambda r, kw: [object()], T(*n)),
            ("list_of_None", "single", lambda r, kw: [None], T(*n)),
            ("dict_not_list", "single", lambda r, kw: {"type": "R"}, T(*n)),
            ("nan_value", "single", lambda r, kw: [{"type": "R", "a": float("nan")}], V(*n)),
            ("inf_value", "single", lambda r, kw: [{"type": "R", "d": float("inf")}], V(*n)),
            ("complex_value", "single", lambda r, kw: [{"type": "R", "a": 1j}], T(*n)),
            ("str_value", "single", lambda r, kw: [{"type": "R", "alpha": "0"}], T(*n)),
            ("array_value", "single", lambda r, kw: [{"type": "R", "a": np.zeros(2)}], Raises(("TypeError", "ValueError"), n)),
            ("unknown_key", "single", lambda r, kw: [{"type": "R", "alpah": 0.0}], V(*n, match="alpah")),
            ("bad_type", "single", lambda r, kw: [{"type": "X"}], V(*n)),
            ("empty", "single", lambda r, kw: [], Raises(("limbkin.ModelError",), (), "no movable joint")),
            ("inertia_shape", "single", lambda r, kw: [{"type": "R", "mass": 1.0, "inertia": np.eye(2)}], V(*n, match="inertia")),
            ("inertia_str", "single", lambda r, kw: [{"type": "R", "mass": 1.0, "inertia": "eye"}], T(*n, match="inertia")),
            ("com_nan", "single", lambda r, kw: [{"type": "R", "mass": 1.0, "com": [0, np.nan, 0]}], V(*n, match="com")),
        ]


# ---------------------------------------------------------------------- the table


@dataclasses.dataclass
class Spec:
    """How to call one public name validly (``valid``: robot -> keyword arguments, ``batch``:
    robot, rows -> keyword arguments of a batch call) and the kind of each argument.

    ``call(ctx, robot_key, kwargs)`` performs the call; ``robots``: the robots it runs on
    (None: no robot); ``context``: extra keyword arguments needed to corrupt an argument
    (e.g. ``kp`` only exists with ``torque="pd"``); ``extra``: further cases;
    ``skip``: parameters not corrupted, with the reason; ``empty``/``million``/``huge``:
    the batch variants (empty batch: a result with 0 rows; 10**6 states; a 10**12-row
    zero-stride view)."""

    call: Callable[[Ctx, Optional[str], dict[str, Any]], Any]
    valid: Callable[[Any], dict[str, Any]]
    args: dict[str, Kind]
    batch: Optional[Callable[[Any, int], dict[str, Any]]] = None
    robots: tuple[Optional[str], ...] = ("panda", "puma")
    context: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)
    extra: list[tuple[str, str, Callable[[Any, dict[str, Any]], dict[str, Any]], Raises | Ok]] = dataclasses.field(default_factory=list)
    skip: dict[str, str] = dataclasses.field(default_factory=dict)
    million: bool = False
    huge: bool = True
    only: dict[str, str] = dataclasses.field(default_factory=dict)  # extra case -> the one robot it runs on
    timeouts: dict[str, float] = dataclasses.field(default_factory=dict)  # extra case -> its time limit (s)
    kind: str = "callable"  # "callable", "property" (read-only), "setter"
    signature: Optional[Callable[[], Any]] = None  # the callable whose parameters are checked


@dataclasses.dataclass(frozen=True)
class Lazy:
    """A context value computed from the robot."""

    fn: Callable[[Any], Any]


Q_REF = Lazy(lambda r: state(r, "q"))
STATE = Real(dof, batch=True, first=True)
LIKE_Q = Real(dof, batch=True)
FRAME = Frame()
REFERENCE = Option(("local", "world", "local_world_aligned"))
TASK = Task()
OUT = Out()
FEXT = Fext()


def robot_method(name: str, inputs: Sequence[str], options: Optional[dict[str, Kind]] = None,
                 valid_options: Optional[dict[str, Any]] = None, **kw: Any) -> Spec:
    """A method of Robot taking the per-state ``inputs`` (q first) and keyword ``options``."""
    options = options or {}
    args: dict[str, Kind] = {}
    for i, x in enumerate(inputs):
        args[x] = Real(functools.partial(lambda x, r: inner_shape(r, x), x), batch=kw.pop(f"batch_{x}", True),
                       first=i == 0)
    args.update(options)

    def valid(r: Any) -> dict[str, Any]:
        return {**{x: state(r, x) for x in inputs}, **(valid_options or {})}

    def batch(r: Any, rows: int) -> dict[str, Any]:
        return {**{x: state(r, x, rows) for x in inputs}, **(valid_options or {})}

    def call(ctx: Ctx, key: Optional[str], kwargs: dict[str, Any]) -> Any:
        assert key is not None
        return getattr(ctx.robot(key), name)(**kwargs)

    return Spec(call=call, valid=valid, args=args, batch=kw.pop("batch", batch if inputs else None),
                signature=lambda: getattr(Robot, name), **kw)


def batched(name: str, inputs: Sequence[str], options: Optional[dict[str, Kind]] = None, *, f_ext: bool = False,
            out: bool = True, **kw: Any) -> Spec:
    opts: dict[str, Kind] = {}
    if f_ext:
        opts["f_ext"] = FEXT
        opts["f_ext_reference"] = REFERENCE
        kw.setdefault("context", {})["f_ext_reference"] = {"f_ext": Lazy(lambda r: {r.tip_name: np.ones(6)})}
        kw.setdefault("extra", []).append(
            ("f_ext_reference_bogus_without_f_ext", "single", lambda r, kw: {**kw, "f_ext_reference": "bogus"},
             V("f_ext_reference", match="bogus")))
    opts.update(options or {})
    if out:
        opts["out"] = OUT
    return robot_method(name, inputs, opts, **kw)


def robot_property(name: str, settable: Optional[Kind] = None) -> Spec:
    """A property: read it; assigning (read-only) or deleting it must fail; a settable one
    has its value corrupted (on a copy of the robot: the shared one stays as it is)."""

    def call(ctx: Ctx, key: Optional[str], kwargs: dict[str, Any]) -> Any:
        assert key is not None
        r = ctx.robot(key)
        if "__delete__" in kwargs:
            clone = copy.deepcopy(r)
            delattr(clone, name)
            return clone
        if name not in kwargs:
            return getattr(r, name)
        clone = copy.deepcopy(r)
        setattr(clone, name, kwargs[name])
        return getattr(clone, name)

    extra: list[Any] = [
        ("get", "single", lambda r, kw: {}, Ok()),
        ("delete", "single", lambda r, kw: {"__delete__": True}, Raises(("AttributeError", "TypeError"), ())),
    ]
    if settable is None:
        extra.append(("set", "single", lambda r, kw: {name: getattr(r, name)},
                      Raises(("AttributeError",), (), "not writable|can't set|read-only|has no setter")))
    return Spec(call=call, valid=(lambda r: {name: getattr(r, name)}) if settable else (lambda r: {}),
                args={name: settable} if settable else {}, extra=extra, huge=False,
                kind="property" if settable is None else "setter")


def q_single(r: Any) -> np.ndarray:
    return state(r, "q")


def follow_path_valid(r: Any) -> dict[str, Any]:
    q0 = r.random_configuration(seed=3)
    p = r.fk(q0)[:3, 3]
    return {"q0": q0, "path": lpath.line(p, p + [0.0, 0.0, 0.01], speed=0.1), "dt": 0.02}


def simulate_valid(r: Any) -> dict[str, Any]:
    return {"q0": state(r, "q"), "qd0": np.zeros(r.dof), "t_end": 0.004, "dt": 1e-3}


def ik_valid(r: Any) -> dict[str, Any]:
    return {"target": r.fk(state(r, "q")), "max_iterations": 50, "restarts": 2, "seed": 0}


def ik_batch(r: Any, rows: int) -> dict[str, Any]:
    return {"target": r.fk(state(r, "q", rows)), "max_iterations": 50, "restarts": 2, "seed": 0}


def robot_static(name: str, valid: Callable[[Any], dict[str, Any]], args: dict[str, Kind], **kw: Any) -> Spec:
    def call(ctx: Ctx, key: Optional[str], kwargs: dict[str, Any]) -> Any:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", limbkin.ModelWarning)
            return getattr(Robot, name)(**kwargs)

    return Spec(call=call, valid=valid, args=args, robots=(None,), huge=False,
                signature=lambda: getattr(Robot, name), **kw)


def panda_xml() -> str:
    return (ROOT / PANDA_URDF).read_text()


MATRIX44 = Real(fixed(4, 4), batch=False, optional=True)
DH_ROWS = [{"type": "R", "a": 0.5, "mass": 1.0, "inertia": np.diag([0.1, 0.1, 0.1])},
           {"type": "P", "alpha": 0.3, "lower": 0.0, "upper": 1.0}]

TABLE: dict[str, Spec] = {}

# -- construction: no public constructor
TABLE["Robot"] = Spec(call=lambda ctx, key, kw: Robot(*kw.get("args", ()), **kw.get("kwargs", {})), valid=lambda r: {},
                      args={}, robots=(None,), huge=False, kind="property",
                      extra=[("no_arguments", "single", lambda r, kw: {}, T(match="cannot create|constructor")),
                             ("arguments", "single", lambda r, kw: {"args": (PANDA_URDF,), "kwargs": {"base": "x"}},
                              T(match="cannot create|constructor"))])
TABLE["Robot.from_urdf"] = robot_static(
    "from_urdf", lambda r: {"path": PANDA_URDF, "base": "panda_link0", "tip": "panda_hand"},
    {"path": FilePath(Raises(("limbkin.UrdfError",), (), "cannot read")),
     "base": Name(Raises(("limbkin.UrdfError",), ("base",), '"nope"'), optional=True),
     "tip": Name(Raises(("limbkin.UrdfError",), ("tip",), '"nope"'), optional=True),
     "strict": Bool(), "limits": Limits()})
TABLE["Robot.from_urdf_string"] = robot_static(
    "from_urdf_string", lambda r: {"xml": panda_xml(), "base": "panda_link0", "tip": "panda_hand"},
    {"xml": Xml(), "base": Name(Raises(("limbkin.UrdfError",), ("base",), '"nope"'), optional=True),
     "tip": Name(Raises(("limbkin.UrdfError",), ("tip",), '"nope"'), optional=True), "strict": Bool(),
     "limits": Limits()})
TABLE["Robot.from_dh"] = robot_static(
    "from_dh", lambda r: {"rows": DH_ROWS},
    {"rows": Rows(), "convention": Option(("standard", "modified")), "base": MATRIX44, "tool": MATRIX44,
     "strict": Bool()},
    extra=[("base_improper", "single", lambda r, kw: {**kw, "base": np.diag([1.0, 1.0, -1.0, 1.0])},
            Raises(("limbkin.ModelError",), ("base",))),
           ("tool_last_row", "single", lambda r, kw: {**kw, "tool": 2 * np.eye(4)}, V("tool"))])

# -- description (read-only properties) and the two setters
for _p in ("dof", "name", "base_name", "tip_name", "joint_names", "joint_types", "frame_names", "lower_limits",
           "upper_limits", "velocity_limits", "effort_limits", "diagnostics", "damping", "friction", "armature",
           "total_mass"):
    TABLE[f"Robot.{_p}"] = robot_property(_p)
TABLE["Robot.gravity"] = robot_property("gravity", Real(fixed(3), batch=False))
TABLE["Robot.tool"] = robot_property("tool", Real(fixed(4, 4), batch=False))
TABLE["Robot.tool"].extra += [
    ("improper", "single", lambda r, kw: {"tool": np.diag([1.0, 1.0, -1.0, 1.0])},
     Raises(("limbkin.ModelError",), ("tool",))),
    ("last_row", "single", lambda r, kw: {"tool": 2 * np.eye(4)}, V("tool")),
]

# -- kinematics
TABLE["Robot.fk"] = batched("fk", ["q"], {"frame": FRAME}, million=True)
TABLE["Robot.fk_all"] = batched("fk_all", ["q"])
TABLE["Robot.jacobian"] = batched("jacobian", ["q"], {"frame": FRAME, "reference": REFERENCE})
TABLE["Robot.fk_jacobian"] = batched("fk_jacobian", ["q"], {"frame": FRAME, "reference": REFERENCE}, out=False)
TABLE["Robot.jacobian_dot"] = batched("jacobian_dot", ["q", "qd"], {"frame": FRAME, "reference": REFERENCE})
TABLE["Robot.analytic_jacobian"] = batched("analytic_jacobian", ["q"], {"frame": FRAME})
TABLE["Robot.frame_velocity"] = batched("frame_velocity", ["q", "qd"], {"frame": FRAME, "reference": REFERENCE})
# -- configurations
TABLE["Robot.neutral_configuration"] = robot_method("neutral_configuration", [], huge=False)
TABLE["Robot.random_configuration"] = robot_method(
    "random_configuration", [], {"n": Int(optional=True), "seed": Seed()}, valid_options={"n": 3, "seed": 1}, huge=False,
    extra=[("n_1e12", "single", lambda r, kw: {**kw, "n": HUGE},
            Raises(("ValueError", "MemoryError"), ("n",), unnamed=("MemoryError",)))])
TABLE["Robot.within_limits"] = robot_method("within_limits", ["q"], million=True)
TABLE["Robot.clamp"] = robot_method("clamp", ["q"], million=True)
# -- dynamics
TABLE["Robot.set_joint_dynamics"] = Spec(
    call=lambda ctx, key, kw: copy.deepcopy(ctx.robot(key)).set_joint_dynamics(**kw),  # type: ignore[arg-type]
    valid=lambda r: {"joint": r.joint_names[1], "damping": 0.1},
    args={"joint": Name(K(r'^no joint named "nope"')),
          # a value the joint cannot take is a bad argument of the setter: ValueError
          **{p: Float("nonneg", optional=True, negative=("ValueError",), nonfinite=("ValueError",))
             for p in ("damping", "friction", "armature", "stiffness")},
          "rest_position": Float("any", optional=True, nonfinite=("ValueError",),
                                 also=("rest position",))},
    huge=False, signature=lambda: Robot.set_joint_dynamics,
    extra=[("joint_is_a_link", "single", lambda r, kw: {**kw, "joint": r.frame_names[1]}, K("no joint named"))])
TABLE["Robot.rnea"] = batched("rnea", ["q", "qd", "qdd"], f_ext=True)
TABLE["Robot.gravity_torques"] = batched("gravity_torques", ["q"], million=True)
TABLE["Robot.nonlinear_effects"] = batched("nonlinear_effects", ["q", "qd"])
TABLE["Robot.static_torques"] = batched("static_torques", ["q"], f_ext=True)
TABLE["Robot.mass_matrix"] = batched("mass_matrix", ["q"])
TABLE["Robot.minv"] = batched("minv", ["q"], {"method": Option(("auto", "aba", "cholesky"))})
TABLE["Robot.coriolis_matrix"] = batched("coriolis_matrix", ["q", "qd"])
TABLE["Robot.kinetic_energy_per_link"] = batched("kinetic_energy_per_link", ["q", "qd"])
TABLE["Robot.kinetic_energy"] = batched("kinetic_energy", ["q", "qd"], out=False, million=True)
TABLE["Robot.potential_energy"] = batched("potential_energy", ["q"], out=False, million=True)
TABLE["Robot.lagrange_torques"] = batched("lagrange_torques", ["q", "qd", "qdd"])
TABLE["Robot.aba"] = batched("aba", ["q", "qd", "tau"], f_ext=True)
TABLE["Robot.forward_dynamics"] = batched("forward_dynamics", ["q", "qd", "tau"], f_ext=True)
TABLE["Robot.joint_reaction_wrenches"] = batched("joint_reaction_wrenches", ["q", "qd", "qdd"],
                                                 {"reference": REFERENCE}, f_ext=True)
TABLE["Robot.passive_torques"] = batched("passive_torques", ["q", "qd"])
TABLE["Robot.simulate"] = Spec(
    call=lambda ctx, key, kw: ctx.robot(key).simulate(**kw),  # type: ignore[arg-type]
    valid=simulate_valid,
    args={"q0": Real(dof, batch=False), "qd0": Real(dof, batch=False), "t_end": Float("nonneg"), "dt": Float("pos"),
          "torque": Torque(), "method": Option(("rk4", "semi_implicit_euler")), "kp": Gain(), "kd": Gain(),
          # like kp and kd: a number (every joint) or a (dof,) array (simulate's docstring)
          "q_ref": Gain(), "qd_ref": Gain(),
          "record_every": Int(low=1), "progress": ProgressArg()},
    # small gains: puma's wrist (4e-5 kg m^2) makes kd = 1 unstable at dt = 1 ms
    context={"kp": {"torque": "pd", "kd": 0.001, "q_ref": Q_REF}, "kd": {"torque": "pd", "kp": 0.001, "q_ref": Q_REF},
             "q_ref": {"torque": "pd", "kp": 0.001, "kd": 0.001},
             "qd_ref": {"torque": "pd", "kp": 0.001, "kd": 0.001, "q_ref": Q_REF}},
    huge=False, signature=lambda: Robot.simulate,
    extra=[
        ("too_many_steps", "single", lambda r, kw: {**kw, "t_end": 1e9, "dt": 1e-3}, V("dt", "t_end")),
        ("steps_overflow", "single", lambda r, kw: {**kw, "t_end": 1e300, "dt": 1e-300}, V("dt", "t_end")),
        ("dt_subnormal", "single", lambda r, kw: {**kw, "t_end": 1.0, "dt": 5e-324}, V("dt", "t_end")),
        ("q0_batch", "single", lambda r, kw: {**kw, "q0": state(r, "q", 2), "qd0": np.zeros((2, r.dof))}, V("q0")),
        ("kp_without_controller", "single", lambda r, kw: {**kw, "kp": 1.0}, V("kp")),
        ("pd_without_q_ref_or_gains", "single", lambda r, kw: {**kw, "torque": "pd"}, V("kp", "kd", "q_ref")),
    ])
# -- analysis and statics
TABLE["Robot.singular_values"] = robot_method("singular_values", ["q"], {"frame": FRAME, "reference": REFERENCE,
                                                                          "task": TASK})
TABLE["Robot.manipulability"] = robot_method("manipulability", ["q"], {"frame": FRAME, "reference": REFERENCE,
                                                                        "task": TASK})
TABLE["Robot.singularity"] = robot_method(
    "singularity", ["q"], {"frame": FRAME, "reference": REFERENCE, "task": TASK,
                           "tol": Float("nonneg", optional=True)}, batch_q=False, batch=None, huge=False,
    extra=[("q_batch", "single", lambda r, kw: {**kw, "q": state(r, "q", 2)}, V("q"))])
TABLE["Robot.singularity_scan"] = robot_method(
    "singularity_scan", [], {"samples": Int(), "threshold": Float("pos"), "joints": Joints(), "seed": Int(),
                             "refine": Bool(), "frame": FRAME, "task": TASK, "progress": ProgressArg()},
    valid_options={"samples": 20, "refine": False}, huge=False,
    only={"samples_1e15": "puma"}, timeouts={"samples_1e15": 5.0},
    extra=[("samples_1e15", "single", lambda r, kw: {**kw, "samples": 10**15},
            Raises(("ValueError", "MemoryError"), ("samples",)))])
TABLE["Robot.velocity_ellipsoid"] = robot_method("velocity_ellipsoid", ["q"], {"frame": FRAME, "task": TASK})
TABLE["Robot.force_ellipsoid"] = robot_method("force_ellipsoid", ["q"], {"frame": FRAME, "task": TASK})
TABLE["Robot.wrench_torques"] = robot_method("wrench_torques", ["q", "wrench"],
                                             {"frame": FRAME, "reference": REFERENCE, "gravity": Bool()})
TABLE["Robot.wrench_from_torques"] = batched("wrench_from_torques", ["q", "tau"], {"frame": FRAME,
                                                                                   "reference": REFERENCE})
TABLE["Robot.force_capacity"] = robot_method(
    "force_capacity", ["q", "direction"], {"frame": FRAME, "gravity": Bool()},
    extra=[("direction_zero", "single", lambda r, kw: {**kw, "direction": np.zeros(3)}, V("direction"))])
# -- control
TABLE["Robot.joint_velocities"] = robot_method(
    "joint_velocities", ["q", "twist"],
    {"frame": FRAME, "reference": REFERENCE, "task": TASK, "method": Option(("inverse", "pinv", "dls", "adaptive")),
     "damping": Float("pos", optional=True), "threshold": Float("pos", optional=True),
     "weights": Real(dof, batch=False, optional=True), "null_gradient": Real(dof, batch=True, optional=True)},
    context={"damping": {"method": "dls"}, "threshold": {"method": "adaptive"}},
    extra=[("weights_zero", "single", lambda r, kw: {**kw, "weights": np.zeros(r.dof)}, V("weights")),
           ("dls_without_damping", "single", lambda r, kw: {**kw, "method": "dls"}, V("damping"))])
TABLE["Robot.follow_path"] = Spec(
    call=lambda ctx, key, kw: ctx.robot(key).follow_path(**kw),  # type: ignore[arg-type]
    valid=follow_path_valid,
    args={"q0": Real(dof, batch=False), "path": PathArg(), "dt": Float("pos"),
          "method": Option(("inverse", "pinv", "dls", "adaptive")), "gain": Float("nonneg"), "task": TASK,
          "frame": FRAME, "damping": Float("pos", optional=True), "threshold": Float("pos", optional=True)},
    context={"damping": {"method": "dls"}, "threshold": {"method": "adaptive"}},
    huge=False, signature=lambda: Robot.follow_path,
    extra=[("too_many_samples", "single", lambda r, kw: {**kw, "dt": 1e-12}, V("dt")),
           ("task_full", "single", lambda r, kw: {**kw, "task": "full"}, V("task"))])
TABLE["Robot.ik"] = Spec(
    call=lambda ctx, key, kw: ctx.robot(key).ik(**kw),  # type: ignore[arg-type]
    valid=ik_valid, batch=ik_batch,
    args={"target": Real(fixed(4, 4), batch=True, first=True), "q0": Real(dof, batch=True, optional=True),
          "frame": FRAME, "task": IkTask(), "tol": Float("pos"), "max_iterations": Int(), "restarts": Int(),
          "seed": Int(optional=True), "raise_on_failure": Bool(), "progress": ProgressArg()},
    signature=lambda: Robot.ik,
    extra=[("target_improper", "single", lambda r, kw: {**kw, "target": np.diag([1.0, 1.0, -1.0, 1.0])}, V("target")),
           ("target_last_row", "single", lambda r, kw: {**kw, "target": 2 * np.eye(4)}, V("target")),
           ("position_target_short", "single", lambda r, kw: {**kw, "target": np.zeros(2), "task": "position"},
            V("target")),
           ("unreachable_raises", "single",
            lambda r, kw: {**kw, "target": np.diag([1.0, 1.0, 1.0, 1.0]) + np.eye(4, k=3) * 0 + _far(),
                           "raise_on_failure": True, "restarts": 0, "max_iterations": 5},
            Raises(("limbkin.ConvergenceError",), ("ik",)))])


def _far() -> np.ndarray:
    m = np.zeros((4, 4))
    m[:3, 3] = [50.0, 0.0, 0.0]
    return m


# -- module functions
def module_function(fn: Callable[..., Any], arg: str, kind: Kind, valid: Callable[[], Any], **kw: Any) -> Spec:
    return Spec(call=lambda ctx, key, kwargs: fn(**kwargs), valid=lambda r: {arg: valid()}, args={arg: kind},
                robots=(None,), batch=lambda r, rows: {arg: np.stack([valid()] * rows)}, signature=lambda: fn, **kw)


_ROT = lrobots.puma560().fk(np.full(6, 0.3))[:3, :3]
TABLE["limbkin.rotation_to_rpy"] = module_function(
    limbkin.rotation_to_rpy, "r", Real(fixed(3, 3), batch=True, first=True, also=("R",)), lambda: _ROT.copy())
TABLE["limbkin.rotation_to_quaternion"] = module_function(
    limbkin.rotation_to_quaternion, "r", Real(fixed(3, 3), batch=True, first=True, also=("R",)), lambda: _ROT.copy())
TABLE["limbkin.rpy_to_rotation"] = module_function(
    limbkin.rpy_to_rotation, "rpy", Real(fixed(3), batch=True, first=True), lambda: np.array([0.1, 0.2, 0.3]))
TABLE["limbkin.quaternion_to_rotation"] = module_function(
    limbkin.quaternion_to_rotation, "q", Real(fixed(4), batch=True, first=True), lambda: np.array([1.0, 0.0, 0.0, 0.0]),
    extra=[("zero_quaternion", "single", lambda r, kw: {"q": np.zeros(4)}, V("q"))])
for _name in ("rotation_to_rpy", "rotation_to_quaternion"):  # (a non-rotation is not checked: not promised)
    TABLE[f"limbkin.{_name}"].extra += [("pose_4x4_ok", "single", lambda r, kw: {"r": np.eye(4)}, Ok())]


# -- ChainBuilder: each case builds a 2-joint chain with one argument of one call corrupted


CHAIN_STEPS = ("__init__", "revolute", "prismatic", "body", "frame", "tip", "tool", "gravity", "build")


def chain_valid() -> dict[str, dict[str, Any]]:
    """The valid arguments of each step of the builder chain."""
    return {
        "__init__": {"name": "arm", "base": "world"},
        "revolute": {"name": "j1", "origin": np.eye(4), "axis": (0.0, 0.0, 1.0), "lower": -1.0, "upper": 1.0,
                     "velocity": 2.0, "effort": 10.0, "damping": 0.1, "friction": 0.1, "armature": 0.01,
                     "stiffness": 0.0, "rest_position": 0.0},
        "prismatic": {"name": "j2", "origin": np.eye(4), "axis": (1.0, 0.0, 0.0), "lower": 0.0, "upper": 0.5,
                      "velocity": 1.0, "effort": 50.0, "damping": 0.1, "friction": 0.1, "armature": 0.01,
                      "stiffness": 0.0, "rest_position": 0.0},
        "body": {"name": "slider", "mass": 1.0, "com": (0.0, 0.0, 0.1), "inertia": 0.01 * np.eye(3)},
        "frame": {"name": "flange", "origin": np.eye(4)},
        "tip": {"frame": "flange"},
        "tool": {"tool": np.eye(4)},
        "gravity": {"g": (0.0, 0.0, -9.81)},
        "build": {"strict": False},
    }


def chain_call(step: str) -> Callable[[Ctx, Optional[str], dict[str, Any]], Any]:
    def call(ctx: Ctx, key: Optional[str], kwargs: dict[str, Any]) -> Any:
        steps = chain_valid()
        steps[step] = kwargs
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", limbkin.ModelWarning)
            b = ChainBuilder(**steps["__init__"])
            b = b.revolute(**steps["revolute"]).prismatic(**steps["prismatic"]).body(**steps["body"])
            b = b.frame(**steps["frame"]).tip(**steps["tip"]).tool(**steps["tool"]).gravity(**steps["gravity"])
            return b.build(**steps["build"])

    return call


def joint_args() -> dict[str, Kind]:
    limit = Float("any", optional=True, finite=False)
    passive = Float("nonneg", optional=True, negative=("limbkin.ModelError",),
                    nonfinite=("ValueError", "limbkin.ModelError"))
    return {"name": Name(optional=True), "origin": Real(fixed(4, 4), batch=False, optional=True),
            "axis": Real(fixed(3), batch=False),
            "lower": limit, "upper": limit,
            "velocity": Float("nonneg", optional=True, finite=False, negative=("limbkin.ModelError",)),
            "effort": Float("nonneg", optional=True, finite=False, negative=("limbkin.ModelError",)),
            "damping": passive, "friction": passive, "armature": passive, "stiffness": passive,
            "rest_position": Float("any", optional=True, nonfinite=("ValueError", "limbkin.ModelError"))}


_CHAIN_ARGS: dict[str, dict[str, Kind]] = {
    "__init__": {"name": Name(optional=True), "base": Name(optional=True)},  # None: the default name
    "revolute": joint_args(),
    "prismatic": joint_args(),
    "body": {"name": Name(optional=True), "mass": Float("nonneg", negative=("limbkin.ModelError",)),
             "com": Real(fixed(3), batch=False), "inertia": Real(fixed(3, 3), batch=False, optional=True)},
    "frame": {"name": Name(), "origin": Real(fixed(4, 4), batch=False, optional=True)},
    "tip": {"frame": Frame(key="limbkin.ModelError", also=("tip",))},  # None: the default tip
    "tool": {"tool": Real(fixed(4, 4), batch=False)},
    "gravity": {"g": Real(fixed(3), batch=False, also=("gravity",))},
    "build": {"strict": Bool()},
}
for _step in CHAIN_STEPS:
    _key = "ChainBuilder" if _step == "__init__" else f"ChainBuilder.{_step}"
    TABLE[_key] = Spec(call=chain_call(_step), valid=functools.partial(lambda s, r: chain_valid()[s], _step),
                       args=_CHAIN_ARGS[_step], robots=(None,), huge=False,
                       signature=functools.partial(getattr, ChainBuilder, _step))
TABLE["ChainBuilder.revolute"].extra += [
    ("axis_zero", "single", lambda r, kw: {**kw, "axis": (0.0, 0.0, 0.0)}, Raises(("limbkin.ModelError",), ("axis",))),
    ("lower_above_upper", "single", lambda r, kw: {**kw, "lower": 1.0, "upper": -1.0},
     Raises(("limbkin.ModelError",), ("lower",))),
    ("origin_improper", "single", lambda r, kw: {**kw, "origin": np.diag([1.0, 1.0, -1.0, 1.0])},
     Raises(("limbkin.ModelError",), ("origin", "placement"))),
]
TABLE["ChainBuilder.body"].extra += [
    ("inertia_asymmetric", "single", lambda r, kw: {**kw, "inertia": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]},
     Raises(("limbkin.ModelError",), ("inertia",))),
]
TABLE["ChainBuilder.spec"] = Spec(call=lambda ctx, key, kw: ChainBuilder().revolute("a").spec(**kw),
                                  valid=lambda r: {}, args={}, robots=(None,), huge=False,
                                  signature=lambda: ChainBuilder.spec)


# -- limbkin.path

POINT = Real(fixed(3), batch=False, short=2)  # (2,) is a point (x, y, 0)


def path_call(fn: Callable[..., Any]) -> Callable[[Ctx, Optional[str], dict[str, Any]], Any]:
    return lambda ctx, key, kw: fn(**kw)


PROFILE = Option(("constant", "trapezoidal"))
TABLE["path.line"] = Spec(
    call=path_call(lpath.line), valid=lambda r: {"start": (0.0, 0.0, 0.0), "end": (1.0, 0.0, 0.0), "speed": 1.0},
    args={"start": POINT, "end": POINT, "speed": Float("pos"), "profile": PROFILE,
          "acceleration": Float("pos", optional=True)},
    context={"acceleration": {"profile": "trapezoidal"}}, robots=(None,), huge=False, signature=lambda: lpath.line,
    extra=[("trapezoidal_without_acceleration", "single", lambda r, kw: {**kw, "profile": "trapezoidal"},
            V("acceleration")),
           ("acceleration_without_trapezoidal", "single", lambda r, kw: {**kw, "acceleration": 1.0},
            V("acceleration"))])
TABLE["path.arc"] = Spec(
    call=path_call(lpath.arc),
    valid=lambda r: {"center": (0.0, 0.0, 0.0), "start": (1.0, 0.0, 0.0), "angle": 1.0, "speed": 1.0},
    args={"center": POINT, "start": POINT, "angle": Float("any"), "speed": Float("pos"), "normal": POINT,
          "profile": PROFILE, "acceleration": Float("pos", optional=True)},
    context={"acceleration": {"profile": "trapezoidal"}}, robots=(None,), huge=False, signature=lambda: lpath.arc,
    extra=[("normal_zero", "single", lambda r, kw: {**kw, "normal": (0.0, 0.0, 0.0)}, V("normal")),
           ("start_at_center", "single", lambda r, kw: {**kw, "start": (0.0, 0.0, 0.0)}, V("start")),
           ("start_off_plane", "single", lambda r, kw: {**kw, "start": (1.0, 0.0, 1.0)}, V("start"))])
TABLE["path.waypoints"] = Spec(
    call=path_call(lpath.waypoints), valid=lambda r: {"points": np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0]]),
                                                      "speed": 1.0},
    args={"points": Real(fixed(3, 3), batch=False, short=2), "speed": Float("pos"), "profile": PROFILE,
          "acceleration": Float("pos", optional=True)},
    context={"acceleration": {"profile": "trapezoidal"}}, robots=(None,), huge=False,
    signature=lambda: lpath.waypoints,
    extra=[("one_point", "single", lambda r, kw: {**kw, "points": [[0.0, 0.0, 0.0]]}, V("points"))])
TABLE["path.Path"] = Spec(
    call=path_call(lpath.Path), valid=lambda r: {"kind": "line", "points": np.array([[0.0, 0, 0], [1, 0, 0]]),
                                                 "speed": 1.0},
    args={"kind": Option(("line", "arc", "waypoints")), "points": Real(fixed(2, 3), batch=False, short=2),
          "speed": Float("pos"), "profile": PROFILE, "acceleration": Float("pos", optional=True),
          "center": Real(fixed(3), batch=False, optional=True, short=2),
          "angle": Float("any", optional=True), "normal": Real(fixed(3), batch=False, optional=True, short=2)},
    context={"acceleration": {"profile": "trapezoidal"},
             **{x: {"kind": "arc", "points": np.array([[1.0, 0, 0]]), "center": (0.0, 0.0, 0.0), "angle": 1.0,
                    "normal": (0.0, 0.0, 1.0)} for x in ("center", "angle", "normal")}},
    robots=(None,), huge=False, signature=lambda: lpath.Path,
    extra=[("arc_field_on_a_line", "single", lambda r, kw: {**kw, "angle": 1.0}, V("angle"))])


def path_property(name: str) -> Spec:
    def call(ctx: Ctx, key: Optional[str], kw: dict[str, Any]) -> Any:
        p = lpath.line((0.0, 0.0), (1.0, 0.0), speed=1.0)
        if "value" in kw:
            setattr(p, name, kw["value"])
        return getattr(p, name)

    return Spec(call=call, valid=lambda r: {}, args={}, robots=(None,), huge=False, kind="property",
                extra=[("get", "single", lambda r, kw: {}, Ok()),
                       ("set", "single", lambda r, kw: {"value": 1.0}, Raises(("AttributeError",), ()))])


TABLE["path.Path.length"] = path_property("length")
TABLE["path.Path.duration"] = path_property("duration")


# -- limbkin.robots factories and limbkin.builder.transform
def factory(fn: Callable[..., Any], args: dict[str, Kind], valid: dict[str, Any]) -> Spec:
    return Spec(call=lambda ctx, key, kw: fn(**kw), valid=lambda r: dict(valid), args=args, robots=(None,),
                huge=False, signature=lambda: fn)


LENGTH = Float("any")
MASS = Float("nonneg")
TABLE["robots.planar_2r"] = factory(lrobots.planar_2r, {"l1": LENGTH, "l2": LENGTH, "m1": MASS, "m2": MASS},
                                    {"l1": 1.0, "l2": 0.5, "m1": 1.0, "m2": 0.5})
TABLE["robots.planar_3r"] = factory(lrobots.planar_3r, {"l1": LENGTH, "l2": LENGTH, "l3": LENGTH, "m1": MASS,
                                                        "m2": MASS, "m3": MASS},
                                    {"l1": 1.0, "l2": 0.5, "l3": 0.25, "m1": 1.0, "m2": 0.5, "m3": 0.25})
TABLE["robots.nao_throwing_arm"] = factory(lrobots.nao_throwing_arm, {"l1": LENGTH, "l2": LENGTH, "m1": MASS, "m2": MASS},
                                           {"l1": 0.105, "l2": 0.1137, "m1": 0.15777, "m2": 0.32777})
TABLE["robots.rrp"] = factory(lrobots.rrp, {"d1": LENGTH}, {"d1": 3.0})
for _f in ("rp_polar", "stanford", "puma260", "nao_left_arm", "nao_right_arm", "puma560", "ur5", "ur10", "panda",
           "iiwa14"):
    TABLE[f"robots.{_f}"] = factory(getattr(lrobots, _f), {}, {})
TABLE["robots.get"] = factory(lrobots.get, {"name": Name(unknown=Raises(("limbkin.ModelError",),
                                                                        match="no built-in model named 'nope'"))},
                              {"name": "ur5"})
TABLE["builder.transform"] = factory(lbuilder.transform, {"xyz": POINT, "rpy": POINT},
                                     {"xyz": (0.1, 0.2, 0.3), "rpy": (0.0, 0.1, 0.2)})


# -- result classes
TABLE["results.Trajectory.header"] = Spec(call=lambda ctx, key, kw: ctx.trajectory().header(**kw),
                                          valid=lambda r: {}, args={}, robots=(None,), huge=False,
                                          signature=lambda: lresults.Trajectory.header)
CSV = os.path.join(tempfile.gettempdir(), f"limbkin-sweep-{os.getpid()}.csv")  # removed by child_main
TABLE["results.Trajectory.to_csv"] = Spec(
    call=lambda ctx, key, kw: ctx.trajectory().to_csv(**kw),
    valid=lambda r: {"path": CSV}, robots=(None,), huge=False,
    args={"path": FilePath(Raises(("OSError",), ()))},
    signature=lambda: lresults.Trajectory.to_csv)

# the dataclasses are frozen: assigning a field is an AttributeError (FrozenInstanceError)
for _cls in ("Trajectory", "ScanResult", "SingularityReport", "IkResult"):
    def _frozen(ctx: Ctx, key: Optional[str], kw: dict[str, Any], cls: str = _cls) -> Any:
        r = ctx.robots["puma"]
        obj = {"Trajectory": ctx.trajectory, "ScanResult": ctx.scan,
               "SingularityReport": lambda: r.singularity(np.zeros(6)),
               "IkResult": lambda: r.ik(r.fk(np.full(6, 0.2)), restarts=1)}[cls]()
        if "field" in kw:
            setattr(obj, kw["field"], None)
        return len(obj) if hasattr(obj, "__len__") else obj

    TABLE[f"results.{_cls}"] = Spec(
        call=_frozen, valid=lambda r: {}, args={}, robots=(None,), huge=False, kind="property",
        extra=[("get", "single", lambda r, kw: {}, Ok()),
               ("assign_field", "single", constant({"field": dataclasses.fields(getattr(lresults, _cls))[0].name}),
                Raises(("AttributeError",), ()))])


# ----------------------------------------------------------------------- the cases


@dataclasses.dataclass
class Case:
    id: str
    target: str
    arg: Optional[str]
    robot: Optional[str]
    mode: str  # "single" or "batch"
    build: Callable[[Any, dict[str, Any]], dict[str, Any]]  # robot, valid kwargs -> kwargs
    expect: Raises | Ok
    timeout: float = CASE_TIMEOUT


def empty_result(rows: int) -> Callable[[Any], Optional[str]]:
    def check(result: Any) -> Optional[str]:
        parts = result if isinstance(result, tuple) else (result,)
        if isinstance(result, limbkin.IkResult):
            parts = (result.q,)
        for part in parts:
            shape = np.shape(part)
            if not shape or shape[0] != rows:
                return f"result of shape {shape}, expected {rows} rows"
        return None

    return check


def make_cases() -> list[Case]:
    cases: list[Case] = []
    for target, spec in TABLE.items():
        for rk in spec.robots:
            prefix = f"{target}[{rk}]" if rk else target
            for arg, kind in spec.args.items():
                for label, mode, value, expect in kind.corruptions(arg):
                    if mode == "batch" and spec.batch is None:
                        continue

                    def build(r: Any, kw: dict[str, Any], arg: str = arg, value: Any = value,
                              ctx_kw: dict[str, Any] = spec.context.get(arg, {})) -> dict[str, Any]:
                        kw = {**kw, **{k: (v.fn(r) if isinstance(v, Lazy) else v) for k, v in ctx_kw.items()}}
                        kw[arg] = value(r, kw)
                        kw.pop("__result__", None)
                        return kw

                    cases.append(Case(f"{prefix}/{arg}/{label}", target, arg, rk, mode, build, expect))
            for label, mode, build_extra, expect in spec.extra:
                if label in spec.only and spec.only[label] != rk:
                    continue
                cases.append(Case(f"{prefix}/{label}", target, None, rk, mode, build_extra, expect,
                                  spec.timeouts.get(label, CASE_TIMEOUT)))
            if spec.kind != "callable":
                continue
            cases.append(Case(f"{prefix}/unexpected_keyword", target, None, rk, "single",
                              lambda r, kw: {**kw, "bogus_keyword": 1},
                              T("bogus_keyword") if spec.args else T(match="bogus_keyword|takes no keyword arguments")))
            if spec.batch is not None:
                first = next(iter(spec.args))
                cases.append(Case(f"{prefix}/empty_batch", target, None, rk, "empty", lambda r, kw: kw,
                                  Ok(empty_result(0))))
                if spec.million and rk == "panda":
                    cases.append(Case(f"{prefix}/batch_1e6_broadcast", target, None, rk, "million",
                                      lambda r, kw: kw, Ok(empty_result(MILLION))))
                if spec.huge:
                    cases.append(Case(f"{prefix}/{first}/batch_1e12_broadcast", target, first, rk, "huge",
                                      lambda r, kw: kw, Raises(("MemoryError", "ValueError"), ())))
    ids = [c.id for c in cases]
    assert len(ids) == len(set(ids)), [i for i in ids if ids.count(i) > 1]
    return cases


CASES = make_cases()
BY_ID = {c.id: c for c in CASES}


# ------------------------------------------------------------ running (in the child)


def resolve(name: str) -> type[BaseException]:
    if name.startswith("limbkin."):
        return getattr(limbkin, name.split(".", 1)[1])
    if name.startswith("test_sweep."):
        return globals()[name.split(".", 1)[1]]
    import builtins
    return getattr(builtins, name)


def describe(e: BaseException) -> str:
    message = str(e.args[0]) if isinstance(e, KeyError) and e.args else str(e)
    return f"{type(e).__module__}.{type(e).__qualname__}: {message[:300]}"


def summary(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    return f"{type(value).__name__} {repr(value)[:80]}"


def kwargs_for(case: Case, spec: Spec, r: Any, ctx: Ctx) -> dict[str, Any]:
    batched = {k for k, kind in spec.args.items() if isinstance(kind, Real) and kind.batch}
    if case.mode == "single":
        kw = spec.valid(r)
    elif case.mode == "batch":
        assert spec.batch is not None
        kw = spec.batch(r, B)
    elif case.mode == "empty":
        assert spec.batch is not None
        kw = {k: (np.asarray(v)[:0] if k in batched and isinstance(v, np.ndarray) else v)
              for k, v in spec.batch(r, 1).items()}
    else:  # million / huge: zero-stride views of one state
        assert spec.batch is not None
        rows = MILLION if case.mode == "million" else HUGE
        kw = {k: (np.broadcast_to(v[0], (rows, *v.shape[1:])) if k in batched and isinstance(v, np.ndarray) else v)
              for k, v in spec.batch(r, 1).items()}
    if case.arg is not None and isinstance(spec.args.get(case.arg), Out):
        kw["__result__"] = spec.call(ctx, case.robot, {**kw, **spec.context.get(case.arg, {})})
    return kw


def run_case(case: Case, ctx: Ctx) -> dict[str, Any]:
    spec = TABLE[case.target]
    t0 = time.perf_counter()
    try:
        r = ctx.robot(case.robot) if case.robot else None
        kw = case.build(r, kwargs_for(case, spec, r, ctx))
    except BaseException as e:  # the test's own set-up
        return {"verdict": f"set-up failed: {describe(e)}", "observed": "", "seconds": 0.0}
    value: Any = None
    error: Optional[BaseException] = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            value = spec.call(ctx, case.robot, kw)
        except BaseException as e:
            if isinstance(e, (KeyboardInterrupt, SystemExit)):
                raise
            error = e
    seconds = time.perf_counter() - t0
    observed = describe(error) if error is not None else f"returned {summary(value)}"
    verdict = judge(case.expect, error, value, observed)
    return {"verdict": verdict, "observed": observed, "seconds": round(seconds, 4)}


def judge(expect: Raises | Ok, error: Optional[BaseException], value: Any, observed: str) -> str:
    if error is not None and type(error).__name__ == "PanicException":
        return f"a Rust panic escaped: {observed}"
    if error is not None and not isinstance(error, Exception):
        return f"a BaseException that is not an Exception: {observed}"
    if isinstance(expect, Ok):
        if error is not None:
            return f"expected success, got {observed}"
        complaint = expect.check(value) if expect.check else None
        return complaint or "pass"
    if error is None:
        return f"expected {' or '.join(expect.types)}, {observed}"
    types = tuple(resolve(t) for t in expect.types)
    if not isinstance(error, types):
        return f"expected {' or '.join(expect.types)}, got {observed}"
    message = str(error.args[0]) if isinstance(error, KeyError) and error.args else str(error)
    # pyo3 names an argument whose conversion failed in an exception note (PEP 678:
    # "while processing 'reference'", shown in every traceback): that names it too
    named = message + "\n" + "\n".join(getattr(error, "__notes__", ()))
    if expect.names and not isinstance(error, tuple(resolve(t) for t in expect.unnamed)) and not any(re.search(rf"(?<!\w){re.escape(n)}(?!\w)", named)
                                for n in expect.names):
        return f"the message does not name {' or '.join(expect.names)}: {observed}"
    if expect.match and not re.search(expect.match, message):
        return f"the message does not match {expect.match!r}: {observed}"
    return "pass"


def child_main() -> None:
    """Runs the case ids read from stdin (JSON), writing "S <id>" before and "R <json>"
    after each."""
    ids = json.loads(sys.stdin.read())
    ctx = Ctx()
    out = sys.stdout
    try:
        for case_id in ids:
            out.write("S " + case_id + "\n")
            out.flush()
            result = run_case(BY_ID[case_id], ctx)
            out.write("R " + json.dumps(result) + "\n")
            out.flush()
    finally:
        if os.path.exists(CSV):
            os.remove(CSV)


CHILD = f"import sys; sys.path.insert(0, {str(HERE)!r}); import test_sweep; test_sweep.child_main()"


# ----------------------------------------------------------- running (in pytest)


def run_in_children(ids: list[str]) -> dict[str, dict[str, Any]]:
    """Every case's result; a child that dies or hangs is reported on the case it was running,
    and a new child goes on with the next case."""
    results: dict[str, dict[str, Any]] = {}
    pending = list(ids)
    while pending:
        with tempfile.TemporaryFile("w+") as err:  # the child's stderr
            child = subprocess.Popen([sys.executable, "-c", CHILD], cwd=ROOT, stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=err)
            assert child.stdin is not None and child.stdout is not None
            child.stdin.write(json.dumps(pending).encode())
            child.stdin.close()
            fd = child.stdout.fileno()
            sel = selectors.DefaultSelector()
            sel.register(fd, selectors.EVENT_READ)
            current: Optional[str] = None
            deadline = time.monotonic() + 120.0  # start-up
            hung = False
            buffer = b""
            eof = False
            while not eof:
                if not sel.select(timeout=max(0.0, deadline - time.monotonic())):
                    hung = True
                    break
                chunk = os.read(fd, 1 << 16)
                eof = not chunk
                buffer += chunk
                *lines, buffer = buffer.split(b"\n")
                for raw in lines:
                    tag, _, rest = raw.decode().partition(" ")
                    if tag == "S":
                        current = rest
                        deadline = time.monotonic() + BY_ID[rest].timeout
                    elif tag == "R" and current is not None:
                        results[current] = json.loads(rest)
                        current = None
            if hung:
                child.kill()
            rc = child.wait()
            err.seek(0)
            tail = err.read()[-1500:]
            sel.close()
            child.stdout.close()
        done = set(results)
        if current is not None:
            what = f"hung (no result after {BY_ID[current].timeout} s)" if hung else f"the interpreter died (exit code {rc})"
            results[current] = {"verdict": f"{what}; stderr: {tail}", "observed": what, "seconds": 0.0}
            done.add(current)
        elif hung or rc != 0 or any(i not in done for i in pending):
            for i in pending:
                results.setdefault(i, {"verdict": f"the child failed (exit code {rc}): {tail}", "observed": "",
                                       "seconds": 0.0})
            break
        pending = [i for i in pending if i not in done]
    return results


@pytest.fixture(scope="module")
def sweep() -> dict[str, dict[str, Any]]:
    return run_in_children([c.id for c in CASES])


# --------------------------------------------------------------- known defects
# case id (regular expression, fullmatch; the first match counts) -> the observed behaviour;
# strict xfails (an entry that starts to pass fails the run: remove it then)

_R = r"Robot\.\w+\[\w+\]"  # a method on either robot
_OPTIONS = r"(reference|f_ext_reference|method|convention|xml|joint)"
KNOWN_DEFECTS: dict[str, str] = {
    # case-id pattern -> the observed wrong behaviour (a strict xfail until fixed). The
    # sweep's first run found 973 cases in 35 patterns (a Rust panic on None, an unbounded
    # scan, unnamed conversion errors, bools taken as counts, silent conversions in the
    # Python layers …); all are fixed, each by the code it names.
}


def known(case_id: str) -> Optional[str]:
    for pattern, reason in KNOWN_DEFECTS.items():
        if re.fullmatch(pattern, case_id):
            return reason
    return None


def params() -> list[Any]:
    out = []
    for c in CASES:
        reason = known(c.id)
        marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
        out.append(pytest.param(c.id, id=c.id, marks=marks))
    return out


@pytest.mark.parametrize("case_id", params())
def test_case(sweep: dict[str, dict[str, Any]], case_id: str) -> None:
    result = sweep[case_id]
    if result["verdict"] != "pass":  # no traceback: pytest would parse this file for each of them
        pytest.fail(f"{case_id}: {result['verdict']}", pytrace=False)


def test_every_known_defect_matches_a_case() -> None:
    for pattern in KNOWN_DEFECTS:
        assert any(re.fullmatch(pattern, c.id) for c in CASES), f"stale KNOWN_DEFECTS entry {pattern!r}"


# ------------------------------------------------------------------ completeness


def stub_names() -> tuple[set[str], set[str]]:
    """The public members of class Robot and the public functions of the module, per the stubs."""
    tree = ast.parse(STUBS.read_text())
    robot: set[str] = set()
    functions: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            functions.add(node.name)
        if isinstance(node, ast.ClassDef) and node.name == "Robot":
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                    robot.add(item.name)
    return robot, functions


def public_members(cls: type) -> set[str]:
    """Public methods and properties of a class (not the dataclass fields' defaults)."""
    fields = {f.name for f in dataclasses.fields(cls)} if dataclasses.is_dataclass(cls) else set()
    out = set()
    for name in dir(cls):
        if name.startswith("_") or name in fields:
            continue
        attr = inspect.getattr_static(cls, name)
        if callable(attr) or isinstance(attr, (property, staticmethod, classmethod)) or type(attr).__name__ in (
                "getset_descriptor", "method_descriptor", "builtin_function_or_method"):
            out.add(name)
    return out


def public_api() -> set[str]:
    names = {"Robot"} | {f"Robot.{n}" for n in dir(Robot) if not n.startswith("_")}
    stub_robot, stub_functions = stub_names()
    names |= {f"Robot.{n}" for n in stub_robot}
    names |= {f"limbkin.{n}" for n in stub_functions}
    for n in limbkin.__all__:
        obj = getattr(limbkin, n)
        if inspect.isbuiltin(obj) or inspect.isfunction(obj):
            names.add(f"limbkin.{n}")
    names.add("ChainBuilder")
    names |= {f"ChainBuilder.{n}" for n in public_members(ChainBuilder)}
    for n in lpath.__all__:
        names.add(f"path.{n}")
    names |= {f"path.Path.{n}" for n in public_members(lpath.Path)}
    for mod, label in ((lrobots, "robots"), (lbuilder, "builder")):
        names |= {f"{label}.{n}" for n, f in vars(mod).items()
                  if inspect.isfunction(f) and f.__module__ == mod.__name__ and not n.startswith("_")}
    for n in lresults.__all__:
        cls = getattr(lresults, n)
        names.add(f"results.{n}")
        names |= {f"results.{n}.{m}" for m in public_members(cls)}
    return names


# what limbkin.__all__ exports besides callables swept above, and why it is not swept
NOT_SWEPT = {
    "__version__": "a string", "URDF_LIMITS": "a read-only mapping", "path": "a module (swept as path.*)",
    "robots": "a module (swept as robots.*)",
    "human": "a module (bad inputs tested in test_human_models.py, test_human_loads.py, test_niosh.py)", "LimbkinError": "an exception class", "UrdfError": "an exception class",
    "ModelError": "an exception class", "SingularError": "an exception class",
    "ConvergenceError": "an exception class", "SimulationError": "an exception class",
    "ModelWarning": "a warning class",
}


def test_every_public_name_is_in_the_table() -> None:
    api = public_api()
    missing = sorted(api - set(TABLE))
    assert not missing, f"public names without a row in TABLE (add how to call them and their arguments): {missing}"
    stale = sorted(set(TABLE) - api)
    assert not stale, f"rows of TABLE for names that are not public: {stale}"
    for n in limbkin.__all__:
        assert (n in NOT_SWEPT or f"limbkin.{n}" in TABLE or n in TABLE or f"results.{n}" in TABLE), n
    assert not set(NOT_SWEPT) - set(limbkin.__all__)


def test_the_stubs_and_the_module_agree() -> None:
    stub_robot, stub_functions = stub_names()
    runtime = {n for n in dir(Robot) if not n.startswith("_")}
    assert stub_robot == runtime, (sorted(stub_robot - runtime), sorted(runtime - stub_robot))
    exported = {n for n in limbkin._limbkin.__all__ if inspect.isbuiltin(getattr(limbkin._limbkin, n))}
    assert stub_functions == exported


def test_every_parameter_is_corrupted() -> None:
    """Every parameter of every swept callable has a kind in the table (or is skipped with a
    reason), and the table names no parameter that does not exist."""
    for target, spec in TABLE.items():
        if spec.signature is None:
            continue
        params = [p for p in inspect.signature(spec.signature()).parameters.values()
                  if p.name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
        names = {p.name for p in params}
        covered = set(spec.args) | set(spec.skip)
        assert names == covered, f"{target}: parameters {sorted(names - covered)} not corrupted, " \
                                 f"{sorted(covered - names)} in the table but not parameters"


def test_the_table_agrees_with_the_batched_declarations() -> None:
    for m in limbkin._limbkin.BATCHED_METHODS:
        spec = TABLE[f"Robot.{m['name']}"]
        inputs = [a for a, k in spec.args.items() if isinstance(k, Real)]
        assert inputs == list(m["inputs"]), m["name"]
        assert ("out" in spec.args) == m["out"], m["name"]
        assert ("f_ext" in spec.args) == m["f_ext"], m["name"]
        assert spec.batch is not None


def test_the_sweep_size() -> None:
    assert len(CASES) > 1500
    assert len(TABLE) >= 90
