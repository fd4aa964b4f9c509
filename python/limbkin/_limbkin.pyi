"""Kinematics and dynamics of serial limbs (compiled core of the `limbkin` package).

Type stubs of the Rust extension module ``limbkin._limbkin`` (see crates/limbkin-py).
Every ``q`` / ``qd`` accepts any real array-like of shape ``(dof,)`` or ``(B, dof)``;
results are new float64 arrays, or the caller's ``out`` array (float64, C-contiguous,
writeable, exact shape), which is then returned.
"""

import os
from collections.abc import Callable, Iterable, Sequence
from typing import Any, ClassVar, Literal, TypedDict, final, overload

import numpy as np
import numpy.typing as npt
from limbkin.path import Path
from limbkin.results import IkResult, ScanResult, SingularityReport, Trajectory
from limbkin._progress import ProgressLike

__version__: str
__all__ = [
    "__version__",
    "Robot",
    "LimbkinError",
    "UrdfError",
    "ModelError",
    "SingularError",
    "ConvergenceError",
    "ModelWarning",
    "SimulationError",
    "rotation_to_rpy",
    "rotation_to_quaternion",
    "rpy_to_rotation",
    "quaternion_to_rotation",
    "URDF_LIMITS",
]

_Float64Array = npt.NDArray[np.float64]
_Reference = Literal["local", "world", "local_world_aligned"]
_Convention = Literal["standard", "modified"]
_JointType = Literal["revolute", "continuous", "prismatic"]
_Seed = int | Sequence[int] | np.random.SeedSequence | np.random.BitGenerator | np.random.Generator | None
# external wrenches: frame name -> [fx, fy, fz, nx, ny, nz], shape (6,) or (B, 6)
_Wrenches = dict[str, npt.ArrayLike]
_TorqueCallback = Callable[[float, _Float64Array, _Float64Array], npt.ArrayLike]
# rows of the 6 × dof Jacobian [v; ω]: "full", "linear" (0-2), "angular" (3-5) or indices
_Task = Literal["full", "linear", "angular"] | Sequence[int]
_InverseMethod = Literal["inverse", "pinv", "dls", "adaptive"]
_IkTask = Literal["pose", "position", "orientation"]

# Every batched method of Robot, in declaration order (crates/limbkin-py/src/methods.rs;
# not in __all__, read by the tests): dicts with "name" (str), "inputs" (the per-state
# inputs, q first, each (dof,) or (B, dof)), "f_ext" (bool: takes f_ext=None,
# f_ext_reference="local"), "options" (keyword option -> default, None or a str), "shape"
# (the per-state output: an int, "dof" or "dof+k" per axis; (): a float) and "out" (bool).
BATCHED_METHODS: tuple[dict[str, Any], ...]
URDF_LIMITS: dict[str, int]

class _Trajectory(TypedDict):
    """The result of ``Robot.simulate`` (S = steps + 1 samples)."""

    t: _Float64Array  # (S,)
    q: _Float64Array  # (S, dof)
    qd: _Float64Array  # (S, dof)
    qdd: _Float64Array  # (S, dof)
    tau: _Float64Array  # (S, dof), the driving torque (without the passive part)

def rotation_to_rpy(r: npt.ArrayLike) -> _Float64Array:
    """Roll, pitch, yaw with R = Rz(yaw)·Ry(pitch)·Rx(roll), pitch in [-pi/2, pi/2].

    ``r``: (3, 3) rotations or (4, 4) poses, or a batch of them; returns (3,) or (B, 3).
    """

def rotation_to_quaternion(r: npt.ArrayLike) -> _Float64Array:
    """Unit quaternion (w, x, y, z), w >= 0, of (3, 3) / (4, 4) or batched: (4,) or (B, 4)."""

def rpy_to_rotation(rpy: npt.ArrayLike) -> _Float64Array:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll) from (3,) or (B, 3): (3, 3) or (B, 3, 3)."""

def quaternion_to_rotation(q: npt.ArrayLike) -> _Float64Array:
    """Rotation of a (w, x, y, z) quaternion (normalized here), (4,) or (B, 4): (3, 3) or (B, 3, 3)."""

# The built-in models of the core (limbkin_core::robots); private (not in __all__),
# wrapped by limbkin.robots.
def _builtin(name: str, **params: float) -> Robot:
    """A built-in model by name, its parameters (e.g. ``l1``) by keyword, the others at their defaults.

    An unknown name is a ``ModelError`` listing the built-in names; an unknown parameter,
    or a value that is not a real number, a ``TypeError``; a non-finite value a ``ValueError``.
    """

def _builtin_names() -> list[str]:
    """The names ``_builtin`` takes, in catalogue order."""

# The anthropometric segment tables of the core (limbkin_core::human::segments); private
# (not in __all__), wrapped by limbkin.human.tables.
def _segment_table(source: str = "de_leva", sex: str = "male") -> list[dict[str, Any]]:
    """The rows of de Leva's (1996) Table 4 or Winter's (2009) Table 4.1 as dicts, each with
    the table's ``stature``, ``body_mass`` and ``citation``; unknown names a ``ValueError``."""

# The scaled human models of the core (limbkin_core::human::models); private, wrapped by
# limbkin.human.models (which checks the arguments first).
def _human_arm(
    side: str, dof: str, mass: float, height: float, sex: str, source: str,
    lengths: dict[str, float] | None, load: float,
) -> Robot:
    """The scaled arm (see ``limbkin.human.arm``)."""

def _human_leg(
    side: str, mass: float, height: float, sex: str, source: str, lengths: dict[str, float] | None, load: float
) -> Robot:
    """The scaled leg (see ``limbkin.human.leg``)."""

def _human_lifting(mass: float, height: float, sex: str, lengths: dict[str, float] | None, load: float) -> Robot:
    """The lifting chain (see ``limbkin.human.lifting``)."""

def _human_constants() -> dict[str, Any]:
    """The models' ``RANGES_OF_MOTION``, ``LIFTING_JOINTS``, ``LIFTING_POSTURES``,
    ``ANKLE_HEIGHT_FRACTION`` and ``WINTER_FOOT_LENGTH_FRACTION``."""

class LimbkinError(Exception):
    """Base class of every limbkin error."""

class UrdfError(LimbkinError):
    """The URDF cannot be read or holds no usable chain."""

class ModelError(LimbkinError):
    """The model is invalid."""

class SingularError(LimbkinError):
    """A representation or matrix is singular here."""

class ConvergenceError(LimbkinError):
    """An iterative solver did not converge."""

class SimulationError(LimbkinError):
    """A simulation diverged: a state, acceleration or torque became non-finite."""

class ModelWarning(UserWarning):
    """Doubtful but common model data (loaded anyway)."""

@final
class Robot:
    """A serial chain (robot arm or limb) and everything computed on it.

    6-vectors are ``[linear; angular]``; poses are 4×4 homogeneous matrices in the base
    frame. Not constructible directly: use ``from_urdf``, ``from_urdf_string``,
    ``from_dh`` or ``limbkin.ChainBuilder``.
    """

    __hash__: ClassVar[None]  # type: ignore[assignment]

    # -- construction -------------------------------------------------------------------
    @staticmethod
    def from_urdf(
        path: str | os.PathLike[str],
        base: str | None = None,
        tip: str | None = None,
        strict: bool = False,
        limits: dict[str, int] | None = None,
    ) -> Robot:
        """The chain ``base → tip`` of a URDF file (defaults: root link, single leaf).

        Gravity: the URDF root's −z (9.81 m/s²) in the base frame, the links above the
        base at rest. ``ModelWarning`` for doubtful inertias of links the chain carries
        and for revolute/prismatic joints without ``<limit>`` (loaded unlimited);
        ``strict=True`` makes them errors. ``limits`` overrides some of
        ``limbkin.URDF_LIMITS``; a document beyond one is a ``UrdfError`` naming it.
        """

    @staticmethod
    def from_urdf_string(
        xml: str,
        base: str | None = None,
        tip: str | None = None,
        strict: bool = False,
        limits: dict[str, int] | None = None,
    ) -> Robot:
        """As ``from_urdf``, from the text of a URDF document."""

    @staticmethod
    def from_dh(
        rows: Iterable[dict[str, Any]],
        convention: _Convention = "standard",
        base: npt.ArrayLike | None = None,
        tool: npt.ArrayLike | None = None,
        strict: bool = False,
    ) -> Robot:
        """A chain from DH rows (dicts with ``type`` "R"/"P", ``a``, ``alpha``, ``d``, ``theta`` …)."""

    @staticmethod
    def _from_chain(spec: dict[str, Any], strict: bool = False) -> Robot:
        """Builds a robot from the specification dict of ``limbkin.ChainBuilder``."""

    @staticmethod
    def _from_state(state: bytes) -> Robot:
        """Rebuilds a robot from ``__reduce__``'s state (exact round trip)."""

    def __reduce__(self) -> tuple[Callable[[bytes], Robot], tuple[bytes]]: ...
    def __eq__(self, value: object, /) -> bool: ...

    # -- description --------------------------------------------------------------------
    @property
    def dof(self) -> int:
        """Number of joint variables (length of ``q``)."""

    @property
    def name(self) -> str:
        """Model name."""

    @property
    def base_name(self) -> str:
        """Name of the base link: every pose and WORLD quantity is expressed in it."""

    @property
    def tip_name(self) -> str:
        """Name of the tip link (the tool frame is the tip link composed with ``tool``)."""

    @property
    def joint_names(self) -> list[str]:
        """Names of the joints, base → tip."""

    @property
    def joint_types(self) -> list[_JointType]:
        """"revolute", "continuous" (no position limits) or "prismatic", per joint."""

    @property
    def frame_names(self) -> list[str]:
        """Names of every frame (links, the base, the tool frame, user frames)."""

    @property
    def lower_limits(self) -> _Float64Array:
        """Lower position limits, shape (dof,) (-inf where unbounded)."""

    @property
    def upper_limits(self) -> _Float64Array:
        """Upper position limits, shape (dof,) (+inf where unbounded)."""

    @property
    def velocity_limits(self) -> _Float64Array:
        """Velocity limits, shape (dof,)."""

    @property
    def effort_limits(self) -> _Float64Array:
        """Effort limits, shape (dof,)."""

    @property
    def gravity(self) -> _Float64Array:
        """Gravity in the base frame, shape (3,), default (0, 0, -9.81) m/s²."""

    @gravity.setter
    def gravity(self, g: npt.ArrayLike) -> None: ...
    @property
    def tool(self) -> _Float64Array:
        """Tool transform (tip link → tool frame), shape (4, 4)."""

    @tool.setter
    def tool(self, t: npt.ArrayLike) -> None: ...
    @property
    def diagnostics(self) -> list[str]:
        """Warnings raised while loading (doubtful inertias …), as sentences."""

    # -- kinematics ---------------------------------------------------------------------
    def fk(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Pose of ``frame`` (default: the tool frame): (4, 4) or (B, 4, 4)."""

    def fk_all(self, q: npt.ArrayLike, out: _Float64Array | None = None) -> _Float64Array:
        """Poses of the base and every joint frame: (dof+1, 4, 4) or (B, dof+1, 4, 4)."""

    def jacobian(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Frame Jacobian, rows ``[vx vy vz wx wy wz]``: (6, dof) or (B, 6, dof)."""

    def frame_velocity(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Twist ``[v; ω]`` of ``frame`` moving with ``qd``, ``J(q) q̇``: (6,) or (B, 6)."""

    def fk_jacobian(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
    ) -> tuple[_Float64Array, _Float64Array]:
        """``(fk(q, frame), jacobian(q, frame, reference))`` from one kinematics pass:
        ((4, 4), (6, dof)) or ((B, 4, 4), (B, 6, dof)), bit for bit the separate calls."""

    def jacobian_dot(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Time derivative of ``jacobian`` along ``qd`` (same shape as ``q``)."""

    def analytic_jacobian(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Position and roll-pitch-yaw rates: (6, dof) or (B, 6, dof); may raise SingularError."""

    # -- configurations -----------------------------------------------------------------
    def neutral_configuration(self) -> _Float64Array:
        """Zeros, moved inside the limits where 0 is outside: (dof,)."""

    def random_configuration(self, n: int | None = None, seed: _Seed = None) -> _Float64Array:
        """Uniform within the limits (unbounded joints in [-pi, pi]): (dof,) or (n, dof)."""

    @overload
    def within_limits(self, q: Sequence[float]) -> bool:
        """``lower <= q <= upper`` for every joint of one configuration."""

    @overload
    def within_limits(self, q: Sequence[Sequence[float]]) -> npt.NDArray[np.bool_]:
        """``lower <= q <= upper`` per row of a batch: a (B,) bool array."""

    @overload
    def within_limits(self, q: npt.ArrayLike) -> Any:
        """A bool for a (dof,) array, a (B,) bool array for a (B, dof) batch (the static type
        cannot tell them apart)."""

    def clamp(self, q: npt.ArrayLike) -> _Float64Array:
        """``q`` (same shape) with each joint clipped into its position limits."""

    # -- dynamics -----------------------------------------------------------------------
    @property
    def damping(self) -> _Float64Array:
        """Viscous damping per joint, shape (dof,)."""

    @property
    def friction(self) -> _Float64Array:
        """Coulomb friction per joint, shape (dof,)."""

    @property
    def armature(self) -> _Float64Array:
        """Armature (rotor inertia) per joint, shape (dof,)."""

    @property
    def total_mass(self) -> float:
        """Total mass carried by the movable joints (kg)."""

    def set_joint_dynamics(
        self,
        joint: str,
        damping: float | None = None,
        friction: float | None = None,
        armature: float | None = None,
        stiffness: float | None = None,
        rest_position: float | None = None,
    ) -> None:
        """Sets the passive properties of one joint (by name; ``None`` keeps a value)."""

    def rnea(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        qdd: npt.ArrayLike,
        f_ext: _Wrenches | None = None,
        f_ext_reference: _Reference = "local",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Inverse dynamics τ = M q̈ + C q̇ + g − Σ Jᵀ f_ext: (dof,) or (B, dof)."""

    def gravity_torques(self, q: npt.ArrayLike, out: _Float64Array | None = None) -> _Float64Array:
        """g(q), the torques holding the arm still: (dof,) or (B, dof)."""

    def nonlinear_effects(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, out: _Float64Array | None = None
    ) -> _Float64Array:
        """h = C(q, q̇) q̇ + g(q): (dof,) or (B, dof)."""

    def static_torques(
        self,
        q: npt.ArrayLike,
        f_ext: _Wrenches | None = None,
        f_ext_reference: _Reference = "local",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """τ = g(q) − Σ Jᵀ f_ext: (dof,) or (B, dof)."""

    def mass_matrix(self, q: npt.ArrayLike, out: _Float64Array | None = None) -> _Float64Array:
        """M(q) by CRBA, full and symmetric: (dof, dof) or (B, dof, dof)."""

    def minv(
        self,
        q: npt.ArrayLike,
        method: Literal["auto", "aba", "cholesky"] = "auto",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """M(q)⁻¹, full and symmetric: (dof, dof) or (B, dof, dof); method "auto" is
        "cholesky" up to 8 joints, "aba" beyond."""

    def coriolis_matrix(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, out: _Float64Array | None = None
    ) -> _Float64Array:
        """C(q, q̇) in Christoffel form: (dof, dof) or (B, dof, dof)."""

    def kinetic_energy_per_link(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, out: _Float64Array | None = None
    ) -> _Float64Array:
        """Per-body kinetic energy ½ m v_cg² + ½ ω·I_cg ω: (dof,) or (B, dof)."""

    @overload
    def kinetic_energy(self, q: Sequence[float], qd: Sequence[float]) -> float:
        """T = ½ q̇ᵀ M(q) q̇ of one state."""

    @overload
    def kinetic_energy(self, q: Sequence[Sequence[float]], qd: Sequence[Sequence[float]]) -> _Float64Array:
        """T per row of a batch: (B,)."""

    @overload
    def kinetic_energy(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> Any:
        """A float for (dof,) arrays, a (B,) array for (B, dof) batches."""

    @overload
    def potential_energy(self, q: Sequence[float]) -> float:
        """V = −Σ m g·c of one configuration."""

    @overload
    def potential_energy(self, q: Sequence[Sequence[float]]) -> _Float64Array:
        """V per row of a batch: (B,)."""

    @overload
    def potential_energy(self, q: npt.ArrayLike) -> Any:
        """A float for a (dof,) array, a (B,) array for a (B, dof) batch."""

    def lagrange_torques(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        qdd: npt.ArrayLike,
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """M q̈ + C q̇ + g from M, C and g: (dof,) or (B, dof)."""

    def aba(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        tau: npt.ArrayLike,
        f_ext: _Wrenches | None = None,
        f_ext_reference: _Reference = "local",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Forward dynamics q̈ = M⁻¹ (τ − h + Σ Jᵀ f_ext): (dof,) or (B, dof)."""

    def forward_dynamics(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        tau: npt.ArrayLike,
        f_ext: _Wrenches | None = None,
        f_ext_reference: _Reference = "local",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """``aba`` with the joints' passive torques (URDF damping and friction, springs) added
        to ``tau``; identical to ``aba`` without them."""

    def joint_reaction_wrenches(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        qdd: npt.ArrayLike,
        f_ext: _Wrenches | None = None,
        f_ext_reference: _Reference = "local",
        reference: _Reference = "local",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """Row k: the wrench ``[f; n]`` joint k+1 transmits to its child: (dof, 6) or (B, dof, 6)."""

    def passive_torques(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, out: _Float64Array | None = None
    ) -> _Float64Array:
        """−b q̇ − f_c sign(q̇) − k (q − q_rest): (dof,) or (B, dof)."""

    def simulate(
        self,
        q0: npt.ArrayLike,
        qd0: npt.ArrayLike,
        t_end: float,
        dt: float,
        torque: Literal["pd", "computed_torque"] | _TorqueCallback | npt.ArrayLike | None = None,
        method: Literal["rk4", "semi_implicit_euler"] = "rk4",
        kp: npt.ArrayLike | None = None,
        kd: npt.ArrayLike | None = None,
        q_ref: npt.ArrayLike | None = None,
        qd_ref: npt.ArrayLike | None = None,
        record_every: int = 1,
        progress: bool | ProgressLike | None = None,
    ) -> _Trajectory:
        """Integrates M q̈ + h = τ + τ_passive from (q0, qd0) to ``t_end`` in steps of ``dt``
        (the last step shorter when ``t_end`` is not a whole number of steps).

        ``torque``: None (zero), a number or (dof,) array (constant), ``f(t, q, qd)``,
        "pd" or "computed_torque" (gains ``kp``, ``kd``, reference ``q_ref``, ``qd_ref``;
        for those two only). ``record_every=k``: keep the first sample, every k-th step and
        the last. A state that becomes non-finite raises ``SimulationError``."""

    # -- analysis: what the Jacobian says (crates/limbkin-py/src/analysis.rs) -------------
    def singular_values(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        task: _Task = "full",
    ) -> _Float64Array:
        """σ_1 ≥ … ≥ σ_k (k = min(m, dof)) of the task Jacobian: (k,) or (B, k)."""

    @overload
    def manipulability(
        self,
        q: Sequence[float],
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        task: _Task = "full",
    ) -> float:
        """√det(J Jᵀ) of the task Jacobian at one configuration."""

    @overload
    def manipulability(
        self,
        q: Sequence[Sequence[float]],
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        task: _Task = "full",
    ) -> _Float64Array:
        """√det(J Jᵀ) per row of a batch: (B,)."""

    @overload
    def manipulability(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        task: _Task = "full",
    ) -> Any:
        """A float for a (dof,) array, a (B,) array for a (B, dof) batch."""

    def singularity(
        self,
        q: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        task: _Task = "full",
        tol: float | None = None,
    ) -> SingularityReport:
        """Rank, condition, lost task directions and null motions at one configuration (dof,)."""

    def singularity_scan(
        self,
        samples: int = 10000,
        threshold: float = 1e-3,
        joints: Sequence[int | str] | None = None,
        seed: int = 0,
        refine: bool = True,
        frame: str | None = None,
        task: _Task = "full",
        progress: bool | ProgressLike | None = None,
    ) -> ScanResult:
        """Configurations where σ_min < threshold (local minima, no duplicates), sorted by σ_min."""

    def velocity_ellipsoid(
        self, q: npt.ArrayLike, frame: str | None = None, task: _Task = "linear"
    ) -> tuple[_Float64Array, _Float64Array]:
        """Radii σ_i (m,) and axes (m, m) (columns), or (B, m) and (B, m, m)."""

    def force_ellipsoid(
        self, q: npt.ArrayLike, frame: str | None = None, task: _Task = "linear"
    ) -> tuple[_Float64Array, _Float64Array]:
        """Radii 1/σ_i (m,) and axes (m, m) (columns), or (B, m) and (B, m, m)."""

    # -- statics ------------------------------------------------------------------------
    def wrench_torques(
        self,
        q: npt.ArrayLike,
        wrench: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        gravity: bool = False,
    ) -> _Float64Array:
        """τ = Jᵀ w (+ g(q)) for the wrench (6,) or (B, 6) the frame exerts: (dof,) or (B, dof)."""

    def wrench_from_torques(
        self,
        q: npt.ArrayLike,
        tau: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        out: _Float64Array | None = None,
    ) -> _Float64Array:
        """w = (Jᵀ)⁺ τ, the wrench the torques make the frame exert: (6,) or (B, 6)."""

    @overload
    def force_capacity(
        self,
        q: Sequence[float],
        direction: npt.ArrayLike,
        frame: str | None = None,
        gravity: bool = True,
    ) -> float:
        """The largest force (N) along ``direction`` within the effort limits, one configuration."""

    @overload
    def force_capacity(
        self,
        q: Sequence[Sequence[float]],
        direction: npt.ArrayLike,
        frame: str | None = None,
        gravity: bool = True,
    ) -> _Float64Array:
        """The largest force per row of a batch: (B,)."""

    @overload
    def force_capacity(
        self,
        q: npt.ArrayLike,
        direction: npt.ArrayLike,
        frame: str | None = None,
        gravity: bool = True,
    ) -> Any:
        """A float for one configuration and direction, a (B,) array for a batch of either."""

    # -- control (crates/limbkin-py/src/control.rs) ----------------------------------------
    def joint_velocities(
        self,
        q: npt.ArrayLike,
        twist: npt.ArrayLike,
        frame: str | None = None,
        reference: _Reference = "local_world_aligned",
        task: _Task = "full",
        method: _InverseMethod = "pinv",
        damping: float | None = None,
        threshold: float | None = None,
        weights: npt.ArrayLike | None = None,
        null_gradient: npt.ArrayLike | None = None,
    ) -> _Float64Array:
        """q̇ for the task velocity ``twist`` (m,) or (B, m): (dof,) or (B, dof)."""

    def follow_path(
        self,
        q0: npt.ArrayLike,
        path: Path,
        dt: float,
        method: _InverseMethod = "adaptive",
        gain: float = 1.0,
        task: _Task = "linear",
        frame: str | None = None,
        damping: float | None = None,
        threshold: float | None = None,
    ) -> Trajectory:
        """Resolved-rate control of the frame along ``path`` from ``q0`` in steps of ``dt``."""

    def ik(
        self,
        target: npt.ArrayLike,
        q0: npt.ArrayLike | None = None,
        frame: str | None = None,
        task: _IkTask = "pose",
        tol: float = 1e-9,
        max_iterations: int = 100,
        restarts: int = 50,
        seed: int | None = None,
        raise_on_failure: bool = False,
        progress: bool | ProgressLike | None = None,
    ) -> IkResult:
        """Joint positions within the limits reaching ``target`` (4×4, 3-vector, or a batch)."""
