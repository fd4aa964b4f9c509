"""Cartesian paths for :meth:`limbkin.Robot.follow_path`: straight lines, circular arcs and
polylines through waypoints, traversed at constant speed or with a trapezoidal speed
profile (accelerate, cruise, decelerate to rest).

A path is a curve ``x(s)`` parametrized by arc length ``s`` in ``[0, L]`` and a profile
``s(t)``; the desired tip position and velocity at time ``t`` are ``x(s(t))`` and
``x'(s(t)) s'(t)`` (computed in Rust, ``limbkin_core::control::path``). Points are in the
base frame (m); a 2-vector ``(x, y)`` is the point ``(x, y, 0)``.

>>> from limbkin import path
>>> ab = path.line((2.0, 0.0), (0.0, 0.0), speed=1.0)   # the lecture's A -> B at 1 m/s
>>> ab.length, ab.duration
(2.0, 2.0)
>>> path.line((0, 0, 0), (1, 0, 0), speed=1.0, profile="trapezoidal", acceleration=2.0).duration
1.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from limbkin._args import real_array, real_number

__all__ = ["Path", "line", "arc", "waypoints"]

if TYPE_CHECKING:  # annotations only (stubtest takes runtime Literal aliases for functions)
    from typing_extensions import TypeAlias

    _Profile: TypeAlias = Literal["constant", "trapezoidal"]
    _Kind: TypeAlias = Literal["line", "arc", "waypoints"]
    _Array: TypeAlias = npt.NDArray[np.float64]
    _Point: TypeAlias = Union[Sequence[float], npt.NDArray[np.floating]]

_PROFILES = ("constant", "trapezoidal")
_KINDS = ("line", "arc", "waypoints")
# an arc's start must lie in the plane through the centre normal to `normal`: the
# out-of-plane part may be this fraction of the radius (the core's test, control/path.rs)
_ARC_PLANE_TOLERANCE = 1e-9


def _points(value: npt.ArrayLike, name: str) -> _Array:
    """(N, 2) or (N, 3) finite points as a new (N, 3) float64 array (z = 0 for 2-vectors)."""
    a = np.array(real_array(value, name, finite=False), ndmin=2)
    if a.ndim != 2 or a.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected points of 2 or 3 coordinates, got shape {np.shape(value)}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name}: NaN or inf")
    if a.shape[1] == 2:
        a = np.hstack([a, np.zeros((len(a), 1))])
    return a


def _point(value: npt.ArrayLike, name: str) -> _Array:
    """One finite point, (2,) or (3,), as a (3,) float64 array."""
    value = real_array(value, name, finite=False)
    if np.ndim(value) != 1:
        raise ValueError(f"{name}: expected a point of 2 or 3 coordinates, got shape {np.shape(value)}")
    return _points(value, name)[0]


def _positive(value: float, name: str) -> float:
    x = real_number(value, name, finite=False)
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name}: must be finite and > 0, got {value!r}")
    return x


@dataclass(frozen=True, eq=False)
class Path:
    """A curve traversed at ``speed`` with a profile; made by :func:`line`, :func:`arc` or
    :func:`waypoints` (which check their arguments; so does the constructor).

    ``points``: (N, 3): the start and end of a line, the start of an arc, a polyline's
    waypoints. An arc also has ``center`` (3,), ``angle`` (rad, right hand about ``normal``)
    and ``normal`` (3,, unit). ``profile``: ``"constant"`` (``s' = speed`` from start to end)
    or ``"trapezoidal"`` (``acceleration`` > 0; a triangle when the path is too short to
    reach ``speed``). After ``duration`` the tip is to rest at the end.
    """

    kind: _Kind
    points: _Array
    speed: float
    profile: _Profile = "constant"
    acceleration: Optional[float] = None
    center: Optional[_Array] = None
    angle: Optional[float] = None
    normal: Optional[_Array] = None

    def __post_init__(self) -> None:
        if not isinstance(self.kind, str):
            raise TypeError(f"kind: expected 'line', 'arc' or 'waypoints', got {type(self.kind).__name__}")
        if self.kind not in _KINDS:
            raise ValueError(f"kind: expected 'line', 'arc' or 'waypoints', got {self.kind!r}")
        points = _points(self.points, "points")
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "speed", _positive(self.speed, "speed"))
        if not isinstance(self.profile, str):
            raise TypeError(f"profile: expected 'constant' or 'trapezoidal', got {type(self.profile).__name__}")
        if self.profile not in _PROFILES:
            raise ValueError(f"profile: expected 'constant' or 'trapezoidal', got {self.profile!r}")
        if self.profile == "trapezoidal":
            if self.acceleration is None:
                raise ValueError("acceleration: the trapezoidal profile needs an acceleration > 0")
            object.__setattr__(self, "acceleration", _positive(self.acceleration, "acceleration"))
        elif self.acceleration is not None:
            raise ValueError("acceleration: only for profile='trapezoidal'")
        arc_fields = (self.center, self.angle, self.normal)
        if self.kind != "arc":
            if any(f is not None for f in arc_fields):
                raise ValueError("center, angle, normal: only for an arc")
            need = 2
            if self.kind == "line" and len(points) != need:
                raise ValueError(f"points: a line has a start and an end point, got {len(points)} points")
            if self.kind == "waypoints" and len(points) < need:
                raise ValueError(f"points: waypoints need at least two points, got {len(points)}")
            return
        if len(points) != 1:
            raise ValueError(f"points: an arc has one start point, got {len(points)} points")
        if self.center is None or self.angle is None or self.normal is None:
            raise ValueError("center, angle, normal: an arc needs all three")
        center = _point(self.center, "center")
        angle = real_number(self.angle, "angle", finite=False)
        if not math.isfinite(angle):
            raise ValueError(f"angle: must be finite, got {self.angle!r}")
        normal = _point(self.normal, "normal")
        norm = float(np.linalg.norm(normal))
        if norm == 0.0:
            raise ValueError("normal: must be a non-zero vector")
        normal = normal / norm
        r = points[0] - center
        radial = r - normal * float(normal @ r)
        if float(np.linalg.norm(radial)) == 0.0 or (
            float(np.linalg.norm(r - radial)) > _ARC_PLANE_TOLERANCE * float(np.linalg.norm(radial))
        ):
            raise ValueError("start: must lie off the centre, in the plane through the centre normal to `normal`")
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "angle", angle)
        object.__setattr__(self, "normal", normal)

    @property
    def length(self) -> float:
        """Arc length L (m)."""
        if self.kind == "arc":
            assert self.center is not None and self.angle is not None
            return float(np.linalg.norm(self.points[0] - self.center)) * abs(self.angle)
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())

    @property
    def duration(self) -> float:
        """The time to traverse the path (s): ``L / speed``, or with the trapezoidal profile
        ``L / speed + speed / acceleration`` (``2 sqrt(L / acceleration)`` for a triangle)."""
        length, v = self.length, self.speed
        if self.profile == "constant":
            return length / v
        assert self.acceleration is not None
        a = self.acceleration
        return 2.0 * math.sqrt(length / a) if v * v / a >= length else length / v + v / a


def line(start: _Point, end: _Point, speed: float, profile: _Profile = "constant",
         acceleration: Optional[float] = None) -> Path:
    """A straight line from ``start`` to ``end`` (2- or 3-vectors, base frame) at ``speed`` (m/s)."""
    return Path("line", np.stack([_point(start, "start"), _point(end, "end")]), speed, profile, acceleration)


def arc(center: _Point, start: _Point, angle: float, speed: float, normal: _Point = (0.0, 0.0, 1.0),
        profile: _Profile = "constant", acceleration: Optional[float] = None) -> Path:
    """A circular arc about ``center`` from ``start``, turning by ``angle`` (rad, right hand about
    ``normal``; negative turns the other way) at ``speed``; ``start - center`` must be normal to
    ``normal`` (its length is the radius).

    >>> quarter = arc(center=(0, 0), start=(1, 0), angle=math.pi / 2, speed=0.5)
    >>> round(quarter.length, 12), round(quarter.duration, 12)
    (1.570796326795, 3.14159265359)
    """
    return Path("arc", _point(start, "start")[None, :], speed, profile, acceleration,
                center=_point(center, "center"), angle=real_number(angle, "angle", finite=False), normal=_point(normal, "normal"))


def waypoints(points: npt.ArrayLike, speed: float, profile: _Profile = "constant",
              acceleration: Optional[float] = None) -> Path:
    """Straight segments through ``points`` ((N, 2) or (N, 3), N >= 2) at ``speed``; the profile
    runs over the whole polyline (the tip does not stop at the corners)."""
    return Path("waypoints", _points(points, "points"), speed, profile, acceleration)
