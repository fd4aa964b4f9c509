"""Built-in models: the lecture's arms and classic DH arms (no file needed)."""

from __future__ import annotations

import math
import warnings

from limbkin._args import real_number
from limbkin._limbkin import ModelWarning, Robot
from limbkin.builder import ChainBuilder


def _length(value: float, name: str) -> float:
    """A link length parameter: a finite real number (m)."""
    return real_number(value, name)


def planar_2r(l1: float = 1.0, l2: float = 1.0) -> Robot:
    """The lecture's planar 2R limb: x = l1 c1 + l2 c12, y = l1 s1 + l2 s12, alpha = q1 + q2."""
    l1, l2 = (_length(v, n) for v, n in ((l1, "l1"), (l2, "l2")))
    return Robot.from_dh([{"type": "R", "a": l1}, {"type": "R", "a": l2}])


def rp_polar() -> Robot:
    """The lecture's RP polar arm: x = q2 cos q1, y = q2 sin q1 (revolute about z, then a
    prismatic joint along the rotated x axis)."""
    return ChainBuilder("rp_polar").revolute("q1", axis=(0, 0, 1)).prismatic("q2", axis=(1, 0, 0)).build()


def rrp(d1: float = 3.0) -> Robot:
    """The lecture's RRP arm, standard DH: (θ1, d=3, a=0, α=-90°), (θ2, 0, 0, -90°), (d3, 0, 0, 0)."""
    h = math.pi / 2
    d1 = _length(d1, "d1")
    return Robot.from_dh([
        {"type": "R", "d": d1, "alpha": -h, "name": "theta1"},
        {"type": "R", "alpha": -h, "name": "theta2"},
        {"type": "P", "name": "d3", "lower": 0.0, "upper": 5.0},
    ])


def puma560() -> Robot:
    """PUMA 560, standard DH (Corke's Robotics Toolbox), with link masses and inertias."""
    h = math.pi / 2
    d = math.radians
    rows = [
        dict(type="R", a=0.0, alpha=h, d=0.0, lower=d(-160), upper=d(160), mass=0.0),
        dict(type="R", a=0.4318, alpha=0.0, d=0.0, lower=d(-45), upper=d(225), mass=17.4,
             com=[-0.3638, 0.006, 0.2275], inertia=[[0.13, 0, 0], [0, 0.524, 0], [0, 0, 0.539]]),
        dict(type="R", a=0.0203, alpha=-h, d=0.15005, lower=d(-225), upper=d(45), mass=4.8,
             com=[-0.0203, -0.0141, 0.070], inertia=[[0.066, 0, 0], [0, 0.086, 0], [0, 0, 0.0125]]),
        dict(type="R", a=0.0, alpha=h, d=0.4318, lower=d(-110), upper=d(170), mass=0.82,
             com=[0, 0.019, 0], inertia=[[0.0018, 0, 0], [0, 0.0013, 0], [0, 0, 0.0018]]),
        dict(type="R", a=0.0, alpha=-h, d=0.0, lower=d(-100), upper=d(100), mass=0.34,
             com=[0, 0, 0], inertia=[[0.0003, 0, 0], [0, 0.0004, 0], [0, 0, 0.0003]]),
        dict(type="R", a=0.0, alpha=0.0, d=0.0, lower=d(-266), upper=d(266), mass=0.09,
             com=[0, 0, 0.032], inertia=[[0.00015, 0, 0], [0, 0.00015, 0], [0, 0, 0.00004]]),
    ]
    # Corke's link-3 inertia breaks the triangle inequality (as published); the diagnostic is
    # kept in robot.diagnostics but not raised as a warning for this built-in model
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelWarning)
        return Robot.from_dh(rows)


def stanford() -> Robot:
    """The Stanford arm (RRPRRR), standard DH (Spong et al. 2006, Table 3.4)."""
    h = math.pi / 2
    return Robot.from_dh([
        dict(type="R", alpha=-h, d=0.412), dict(type="R", alpha=h, d=0.154),
        dict(type="P", lower=0.2, upper=1.0), dict(type="R", alpha=-h),
        dict(type="R", alpha=h), dict(type="R", d=0.263),
    ])


def ur5() -> Robot:
    """UR5 from Universal Robots' published standard DH parameters."""
    h = math.pi / 2
    return Robot.from_dh([
        dict(type="R", d=0.089159, alpha=h), dict(type="R", a=-0.425), dict(type="R", a=-0.39225),
        dict(type="R", d=0.10915, alpha=h), dict(type="R", d=0.09465, alpha=-h), dict(type="R", d=0.0823),
    ])


BUILT_IN = {"planar_2r": planar_2r, "rp_polar": rp_polar, "rrp": rrp, "puma560": puma560,
            "stanford": stanford, "ur5": ur5}
