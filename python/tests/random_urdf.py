"""Random serial-chain URDF models for property tests (hypothesis strategies).

:func:`robots` draws a :class:`RandomRobot`: a URDF tree holding one chain ``base -> tip``
with ``1..max_dof`` movable joints, and around it everything limbkin documents how it
treats (README "Conventions", ``limbkin-core/src/parse/urdf.rs``):

* revolute, continuous and prismatic joints on the chain, fixed joints between them (their
  links stay frames, their inertia is lumped into the carrying chain link);
* axes that are unit and aligned, negative, non-unit (``0 0 2``: normalized by both
  parsers) or unaligned (``0.3 -0.5 0.8``);
* joint origins with random ``xyz`` and ``rpy``;
* optionally a prefix ``root -> ... -> base`` of joints above the base (the chain's "world"
  is the base link; joints above it are frozen, so everything is relative to the base);
* side branches: sub-trees hanging off any chain link (also the base, the tip and links
  above the base) by fixed or movable joints.  limbkin freezes the movable ones at 0 and
  adds the sub-tree's inertia to the carrying chain link, as Pinocchio's
  ``buildReducedModel(model, joints_off_the_chain, neutral)`` does;
* physically valid inertias: random mass, principal moments ``(b+c, a+c, a+b)`` (the
  triangle inequality holds) turned by a random rotation, a random centre of mass offset
  with ``rpy``; some links massless (no ``<inertial>``, or ``mass 0``).

Massless links are placed so that every chain joint still moves inertia (the body of the
last movable joint always has mass, and no two consecutive chain bodies are both
massless), so that the mass matrix is positive definite for generic geometry; the tests
still check its conditioning.  :func:`massless_robots` draws models whose chain moves no
inertia at all (for the singular forward-dynamics checks).

Every number is written with ``repr`` (an exact round trip), so limbkin and Pinocchio
read the same doubles.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

import numpy as np
from hypothesis import strategies as st

MOVABLE = ("revolute", "prismatic", "continuous")
KINDS = MOVABLE + ("fixed",)

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Inertial:
    """``<inertial>``: mass, COM origin (xyz, rpy) and the rotational inertia about the COM in
    the inertial frame (symmetric positive definite, triangle inequality on the principal
    moments); all zeros for an explicit ``mass 0`` element."""

    mass: float
    xyz: Vec3
    rpy: Vec3
    inertia: tuple[float, float, float, float, float, float]  # ixx iyy izz ixy ixz iyz

    @property
    def matrix(self) -> np.ndarray:
        ixx, iyy, izz, ixy, ixz, iyz = self.inertia
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


@dataclass(frozen=True)
class Link:
    name: str
    inertial: Inertial | None  # None: no <inertial> element (massless)

    @property
    def mass(self) -> float:
        return 0.0 if self.inertial is None else self.inertial.mass


@dataclass(frozen=True)
class Joint:
    name: str
    kind: str  # one of KINDS
    parent: str
    child: str
    xyz: Vec3
    rpy: Vec3
    axis: Vec3 | None  # None: no <axis> element (fixed joints)
    limit: tuple[float, float, float, float] | None  # lower, upper, effort, velocity
    dynamics: tuple[float, float] | None = None  # damping, friction


@dataclass(frozen=True)
class RandomRobot:
    """A URDF tree and the chain ``base -> tip`` the tests load from it."""

    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    base: str
    tip: str
    chain: tuple[str, ...]  # movable joints on the chain, base -> tip
    name: str = "random"
    notes: tuple[str, ...] = field(default=())  # what was drawn (for failure reports)

    @property
    def dof(self) -> int:
        return len(self.chain)

    def joint(self, name: str) -> Joint:
        return next(j for j in self.joints if j.name == name)

    def link(self, name: str) -> Link:
        return next(lk for lk in self.links if lk.name == name)

    @property
    def chain_joints(self) -> tuple[Joint, ...]:
        return tuple(self.joint(n) for n in self.chain)

    @property
    def off_chain_movable(self) -> tuple[str, ...]:
        """Movable joints that are not on the chain (frozen at 0 by limbkin)."""
        return tuple(j.name for j in self.joints if j.kind != "fixed" and j.name not in self.chain)

    @property
    def root(self) -> str:
        children = {j.child for j in self.joints}
        return next(lk.name for lk in self.links if lk.name not in children)

    def path_links(self) -> list[str]:
        """Links on the path base -> tip (both included)."""
        by_child = {j.child: j for j in self.joints}
        path, link = [self.tip], self.tip
        while link != self.base:
            link = by_child[link].parent
            path.append(link)
        return path[::-1]

    def urdf(self) -> str:
        return to_urdf(self)

    def with_links(self, links: tuple[Link, ...]) -> RandomRobot:
        return replace(self, links=links)

    def __repr__(self) -> str:  # the URDF itself (the tests also note() it on failure)
        return f"RandomRobot(base={self.base!r}, tip={self.tip!r}, dof={self.dof})\n{self.urdf()}"


def _num(x: float) -> str:
    return repr(float(x))


def _vec(v: Vec3) -> str:
    return " ".join(_num(x) for x in v)


def to_urdf(robot: RandomRobot) -> str:
    lines = [f'<robot name="{robot.name}">']
    for link in robot.links:
        if link.inertial is None:
            lines.append(f'  <link name="{link.name}"/>')
            continue
        i = link.inertial
        ixx, iyy, izz, ixy, ixz, iyz = (_num(x) for x in i.inertia)
        lines += [
            f'  <link name="{link.name}">',
            "    <inertial>",
            f'      <origin xyz="{_vec(i.xyz)}" rpy="{_vec(i.rpy)}"/>',
            f'      <mass value="{_num(i.mass)}"/>',
            f'      <inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="{ixy}" ixz="{ixz}" iyz="{iyz}"/>',
            "    </inertial>",
            "  </link>",
        ]
    for j in robot.joints:
        lines += [
            f'  <joint name="{j.name}" type="{j.kind}">',
            f'    <parent link="{j.parent}"/>',
            f'    <child link="{j.child}"/>',
            f'    <origin xyz="{_vec(j.xyz)}" rpy="{_vec(j.rpy)}"/>',
        ]
        if j.axis is not None:
            lines.append(f'    <axis xyz="{_vec(j.axis)}"/>')
        if j.limit is not None:
            lo, hi, effort, velocity = (_num(x) for x in j.limit)
            if j.kind == "continuous":
                lines.append(f'    <limit effort="{effort}" velocity="{velocity}"/>')
            else:
                lines.append(
                    f'    <limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="{velocity}"/>'
                )
        if j.dynamics is not None:
            damping, friction = (_num(x) for x in j.dynamics)
            lines.append(f'    <dynamics damping="{damping}" friction="{friction}"/>')
        lines.append("  </joint>")
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


# --- strategies --------------------------------------------------------------------------

_GRID = 2**15 - 1


# strategies are built once (building and validating them per draw costs more than drawing)
@functools.cache
def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    """A float in [lo, hi] on a grid of 2**16 - 1 values (both ends and the middle included).

    Drawn as a small integer rather than by ``st.floats``: a model of 32 joints makes
    several hundred draws, and integers keep the choice sequence short enough for
    hypothesis (``st.floats`` overruns its buffer beyond ~28 joints).  Shrinks towards the
    middle of the range (0 for origins, angles and axes).
    """
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    return st.integers(-_GRID, _GRID).map(lambda k: mid + half * (k / _GRID))


@functools.cache
def vec3(lo: float, hi: float) -> st.SearchStrategy[Vec3]:
    return st.tuples(_floats(lo, hi), _floats(lo, hi), _floats(lo, hi))


def draw_axis(draw: st.DrawFn) -> Vec3:
    """A joint axis: aligned (±x, ±y, ±z), non-unit aligned, or unaligned (any length)."""
    style = draw(st.sampled_from(("aligned", "negative", "scaled", "unaligned")))
    k = draw(st.integers(0, 2))
    if style == "unaligned":
        v = np.array(draw(vec3(-1.0, 1.0)))
        if np.linalg.norm(v) < 0.2:  # keep the direction well defined
            v[k] = 1.0
        return (float(v[0]), float(v[1]), float(v[2]))
    scale = {"aligned": 1.0, "negative": -1.0}.get(style)
    if scale is None:
        scale = draw(st.sampled_from((2.0, -3.0, 0.5, 10.0)))
    axis = [0.0, 0.0, 0.0]
    axis[k] = scale
    return (axis[0], axis[1], axis[2])


def draw_inertial(draw: st.DrawFn) -> Inertial:
    """A physically valid inertial: principal moments (b+c, a+c, a+b) of a random rigid body
    (a, b, c >= 0 its second moments of mass along its principal axes), a random rotation."""
    mass = draw(_floats(0.05, 5.0))
    a, b, c = draw(vec3(0.0005, 0.05))
    principal = mass * np.array([b + c, a + c, a + b])
    rot_rpy = draw(vec3(-np.pi, np.pi))
    rot = rpy_matrix(rot_rpy)
    inertia = rot @ np.diag(principal) @ rot.T
    com = draw(vec3(-0.2, 0.2))
    com_rpy = draw(vec3(-np.pi, np.pi))
    packed = (
        inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]
    )
    return Inertial(mass, com, com_rpy, tuple(float(x) for x in packed))  # type: ignore[arg-type]


def rpy_matrix(rpy: Vec3) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (URDF's convention)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def draw_joint(draw: st.DrawFn, name: str, kind: str, parent: str, child: str, dynamics: bool) -> Joint:
    xyz = draw(vec3(-0.5, 0.5))
    rpy = draw(vec3(-np.pi, np.pi))
    axis = None if kind == "fixed" else draw_axis(draw)
    limit = None
    if kind != "fixed":
        lower = draw(_floats(-3.0, -0.1))
        upper = draw(_floats(0.1, 3.0))
        limit = (lower, upper, draw(_floats(1.0, 100.0)), draw(_floats(0.5, 10.0)))
        if kind == "continuous" and draw(st.booleans()):
            limit = None  # <limit> is optional for continuous joints
    dyn = None
    if dynamics and kind != "fixed" and draw(st.integers(0, 3)) == 0:
        dyn = (draw(_floats(0.0, 2.0)), draw(_floats(0.0, 1.0)))
    return Joint(name, kind, parent, child, xyz, rpy, axis, limit, dyn)


@st.composite
def robots(
    draw: st.DrawFn,
    min_dof: int = 1,
    max_dof: int = 12,
    side_branches: bool = True,
    prefix: bool = True,
    massless: bool = True,
    dynamics: bool = True,
) -> RandomRobot:
    """A random tree holding a chain of ``min_dof..max_dof`` movable joints (see module doc)."""
    links: list[Link] = []
    joints: list[Joint] = []
    notes: list[str] = []
    counter = {"link": 0, "joint": 0}

    def new_link(prefix_: str, mass: bool) -> str:
        name = f"{prefix_}{counter['link']}"
        counter["link"] += 1
        links.append(Link(name, draw_inertial(draw) if mass else _massless(draw)))
        return name

    def new_joint(kind: str, parent: str, child: str, on_chain: bool) -> Joint:
        name = f"j{counter['joint']}_{kind[:4]}"
        counter["joint"] += 1
        j = draw_joint(draw, name, kind, parent, child, dynamics and on_chain)
        joints.append(j)
        return j

    def maybe_massive() -> bool:
        return not massless or draw(st.integers(0, 4)) > 0  # 1 in 5 massless

    root = new_link("root", maybe_massive())
    base = root
    # joints above the base: frozen, invisible in the base frame
    n_prefix = draw(st.integers(0, 2)) if prefix else 0
    for _ in range(n_prefix):
        child = new_link("pre", maybe_massive())
        new_joint(draw(st.sampled_from(KINDS)), base, child, on_chain=False)
        base = child
    if n_prefix:
        notes.append(f"{n_prefix} joints above the base")

    dof = draw(st.integers(min_dof, max_dof))
    chain: list[str] = []
    path = [base]
    parent = base
    prev_massless = False
    for k in range(dof):
        for _ in range(draw(st.sampled_from((0, 0, 0, 1, 2)))):  # fixed joints before it
            child = new_link("fx", maybe_massive())
            new_joint("fixed", parent, child, on_chain=True)
            path.append(child)
            parent = child
        last = k == dof - 1
        mass = last or prev_massless or maybe_massive()
        prev_massless = not mass
        child = new_link("l", mass)
        j = new_joint(draw(st.sampled_from(MOVABLE)), parent, child, on_chain=True)
        chain.append(j.name)
        path.append(child)
        parent = child
    for _ in range(draw(st.sampled_from((0, 0, 1)))):  # a flange / tool link as the tip
        child = new_link("tool", maybe_massive())
        new_joint("fixed", parent, child, on_chain=True)
        path.append(child)
        parent = child
    tip = parent

    if side_branches:
        # any link so far (prefix, base, chain, tip), the tip and the base more often
        carriers = [tip, base] + [lk.name for lk in links]
        n_branches = draw(st.integers(0, 3))
        for _ in range(n_branches):
            at = draw(st.sampled_from(carriers))
            for _ in range(draw(st.integers(1, 2))):
                child = new_link("side", draw(st.booleans()) or not massless)
                new_joint(draw(st.sampled_from(KINDS)), at, child, on_chain=False)
                at = child
        if n_branches:
            notes.append(f"{n_branches} side branches")
    # shuffle the element order: neither parser may depend on it
    order = draw(st.permutations(range(len(joints))))
    joints = [joints[i] for i in order]
    return RandomRobot(tuple(links), tuple(joints), base, tip, tuple(chain), notes=tuple(notes))


def _massless(draw: st.DrawFn) -> Inertial | None:
    """No <inertial> element, or an explicit zero one."""
    if draw(st.booleans()):
        return None
    return Inertial(0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0,) * 6)  # type: ignore[arg-type]


@st.composite
def massless_robots(draw: st.DrawFn, max_dof: int = 6, only_last: bool = False) -> RandomRobot:
    """A model whose chain moves no inertia: every link below the first movable joint is
    massless (``only_last``: only the links carried by the last movable joint are)."""
    robot = draw(robots(max_dof=max_dof, massless=True))
    by_child = {j.child: j for j in robot.joints}
    chain = set(robot.chain)

    def carried_by(link: str) -> str | None:
        """The last chain joint above ``link`` (None: not below the first chain joint)."""
        while link in by_child:
            j = by_child[link]
            if j.name in chain:
                return j.name
            link = j.parent
        return None

    last = robot.chain[-1]
    links = []
    for lk in robot.links:
        joint = carried_by(lk.name)
        strip = joint is not None and (joint == last or not only_last)
        links.append(Link(lk.name, _massless(draw)) if strip else lk)
    return robot.with_links(tuple(links))
