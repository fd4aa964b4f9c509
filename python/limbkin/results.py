"""What the analysis and control methods of :class:`limbkin.Robot` return: plain frozen
dataclasses of numpy arrays (made in Rust, ``crates/limbkin-py/src/{analysis,control}.rs``).

>>> import limbkin
>>> report = limbkin.robots.planar_2r().singularity([0.3, 1.2], task=[0, 1])
>>> report.rank, report.is_singular, report.lost_directions.shape
(2, False, (2, 0))
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Union

import numpy as np
import numpy.typing as npt

__all__ = ["IkResult", "ScanResult", "SingularityReport", "Trajectory"]

_Array = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class SingularityReport:
    """The singular value decomposition ``J = U Σ Vᵀ`` of a task Jacobian (m × dof, the task
    rows of a frame's Jacobian) at one configuration, and what it says (``Robot.singularity``).

    - ``singular_values``: (k,), k = min(m, dof), descending;
    - ``rank``: the number of singular values above ``tol`` (default ``max(m, dof) · ε · σ_max``);
    - ``condition``: σ_max / σ_min, ``inf`` at a singularity (rank < m);
    - ``manipulability``: Yoshikawa's √det(J Jᵀ) = σ_1 ⋯ σ_m (0 when dof < m);
    - ``is_singular``: rank < m: some task direction cannot be moved in;
    - ``sigma_min``: σ_m, the smallest task-space singular value (0 when dof < m);
    - ``lost_directions``: (m, m − rank), orthonormal columns: the task directions in which the
      frame cannot move (left singular vectors with σ ≤ tol);
    - ``null_motions``: (dof, dof − rank), orthonormal columns: the joint velocities that do
      not move the frame (right singular vectors beyond the rank; a redundant arm's self-motions).
    """

    singular_values: _Array
    rank: int
    tol: float
    condition: float
    manipulability: float
    is_singular: bool
    sigma_min: float
    lost_directions: _Array
    null_motions: _Array


@dataclass(frozen=True, eq=False)
class ScanResult:
    """Singular configurations found by ``Robot.singularity_scan``, sorted by ``sigma_min``
    (ascending): ``q`` (K, dof) and ``sigma_min`` (K,), local minima of σ_min below the
    threshold, duplicates dropped."""

    q: _Array
    sigma_min: _Array

    def __len__(self) -> int:
        return int(self.sigma_min.shape[0])


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A run of ``Robot.follow_path``, K samples ``t = 0, dt, …`` (the last at or after the
    path's duration):

    ``t`` (K,); ``q``, ``qd`` (K, dof): the joint positions and the commanded joint
    velocities (``q[k+1] = q[k] + dt qd[k]``); ``x_desired``, ``x`` (K, 3): the desired and
    the actual tip position (base frame); ``error`` (K,): ``|x_desired − x|``; ``sigma_min``,
    ``manipulability`` (K,): of the task Jacobian; ``scale`` (K,): the uniform factor that
    kept ``qd`` within the joint velocity and position limits (1: no limit reached).
    """

    t: _Array
    q: _Array
    qd: _Array
    x_desired: _Array
    x: _Array
    error: _Array
    sigma_min: _Array
    manipulability: _Array
    scale: _Array

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def header(self) -> list[str]:
        """The CSV column names: ``t, q1 … qn, qd1 … qdn, x_desired_x … z, x_x … z, error,
        sigma_min, manipulability, scale``."""
        n = self.q.shape[1]
        return (["t"] + [f"q{i + 1}" for i in range(n)] + [f"qd{i + 1}" for i in range(n)]
                + [f"x_desired_{a}" for a in "xyz"] + [f"x_{a}" for a in "xyz"]
                + ["error", "sigma_min", "manipulability", "scale"])

    def to_csv(self, path: Union[str, os.PathLike[str]]) -> None:
        """Writes one row per sample under a header line (:meth:`header`), numbers with 17
        significant digits (they read back exactly)."""
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"path: expected a file path (str or os.PathLike), got {type(path).__name__}")
        table = np.column_stack([self.t, self.q, self.qd, self.x_desired, self.x, self.error,
                                 self.sigma_min, self.manipulability, self.scale])
        np.savetxt(path, table, fmt="%.17g", delimiter=",", header=",".join(self.header()), comments="")


@dataclass(frozen=True, eq=False)
class IkResult:
    """The outcome of ``Robot.ik`` (also when it failed): for one target, ``q`` (dof,) and
    Python numbers; for B targets, ``q`` (B, dof) and arrays (B,).

    ``q``: the best configuration found (within the joint limits); ``success``: both
    residuals within ``tol``; ``iterations``: Levenberg–Marquardt iterations over all
    attempts; ``restarts``: random restarts used; ``position_error`` (m) and
    ``orientation_error`` (rad): ``|p_target − p|`` and ``|log(R_target Rᵀ)|`` at ``q``.
    """

    q: _Array
    success: Union[bool, npt.NDArray[np.bool_]]
    iterations: Union[int, npt.NDArray[np.int64]]
    restarts: Union[int, npt.NDArray[np.int64]]
    position_error: Union[float, _Array]
    orientation_error: Union[float, _Array]
