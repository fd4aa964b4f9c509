"""Pinocchio oracle for one serial chain ``base -> tip`` of a URDF.

Conventions (those of limbkin):

* ``q`` has one entry per movable chain joint (revolute, continuous,
  prismatic), base -> tip.  Pinocchio stores a continuous joint as
  ``(cos t, sin t)`` (nq=2, nv=1); :meth:`PinChain.to_pin_q` maps.
* Poses and Jacobians are expressed in the *base link* frame, not in
  Pinocchio's universe: ``T = oMf[base]^-1 * oMf[F]``; WORLD Jacobians are
  mapped by the 6x6 action of ``oMf[base]^-1``, LOCAL_WORLD_ALIGNED ones by
  rotating both 3-row blocks by ``R_base^T``, LOCAL ones are unchanged.
  The base is fixed, so Jacobian time derivatives map the same way.
* 6-vectors are ``[linear; angular]`` (Pinocchio's order).
* A frame name is looked up as a link (BODY frame) first, so a link that
  shares its name with a joint (ANYmal's ``LF_HAA``) means the link.
"""

from __future__ import annotations

import functools
import zlib
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from robots_catalog import RobotEntry

Array = npt.NDArray[np.float64]

REFERENCES: dict[str, pin.ReferenceFrame] = {
    "local": pin.ReferenceFrame.LOCAL,
    "world": pin.ReferenceFrame.WORLD,
    "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
}


def frame_id(model: pin.Model, name: str) -> int:
    """Id of frame ``name``, preferring the link (BODY) frame of that name."""
    if model.existFrame(name, pin.FrameType.BODY):
        return int(model.getFrameId(name, pin.FrameType.BODY))
    if model.existFrame(name):
        return int(model.getFrameId(name))
    raise KeyError(f"no frame {name!r} in model {model.name!r}")


def chain_frames(model: pin.Model, base: str, tip: str) -> list[int]:
    """Frame ids on the kinematic path base -> tip (both link frames included).

    Follows ``Frame.parentFrame`` (link -> its joint -> parent link ...) from
    the tip; raises if the base link is not an ancestor of the tip link.
    """
    base_id, fid = frame_id(model, base), frame_id(model, tip)
    path = [fid]
    while fid != base_id:
        if fid == 0:
            raise ValueError(f"link {base!r} is not an ancestor of link {tip!r}")
        fid = int(model.frames[fid].parentFrame)
        path.append(fid)
    return path[::-1]


# --- base-frame re-expression, shared by the oracle and its self-check -------
# Each takes a model/data on which the matching Pinocchio algorithm has been run
# and updateFramePlacements called.


def pose_in_base(model: pin.Model, data: pin.Data, base_fid: int, fid: int) -> Array:
    """4x4 pose of frame ``fid`` in the base link frame."""
    return np.array(data.oMf[base_fid].actInv(data.oMf[fid]).homogeneous)


def _reexpress(data: pin.Data, base_fid: int, jac: Array, reference: str) -> Array:
    oMb = data.oMf[base_fid]
    if reference == "world":
        return np.array(oMb.inverse().action @ jac)
    if reference == "local_world_aligned":
        rt = oMb.rotation.T
        return np.vstack([rt @ jac[:3], rt @ jac[3:]])
    return jac


def jacobian_in_base(
    model: pin.Model, data: pin.Data, base_fid: int, fid: int, reference: str
) -> Array:
    """Frame Jacobian (6 x nv) after ``computeJointJacobians``, base-frame expressed."""
    jac = np.array(pin.getFrameJacobian(model, data, fid, REFERENCES[reference]))
    return _reexpress(data, base_fid, jac, reference)


def jacobian_dot_in_base(
    model: pin.Model, data: pin.Data, base_fid: int, fid: int, reference: str
) -> Array:
    """dJ/dt (6 x nv) after ``computeJointJacobiansTimeVariation``, base-frame expressed."""
    djac = np.array(
        pin.getFrameJacobianTimeVariation(model, data, fid, REFERENCES[reference])
    )
    return _reexpress(data, base_fid, djac, reference)


# --- the oracle ---------------------------------------------------------------


class PinChain(NamedTuple):
    """Reduced Pinocchio model of exactly the chain base -> tip.

    Unpacks as ``(model, data, tip_fid, base_fid, joint_ids)``; ``joint_ids[i]``
    is the model's joint index of limbkin's i-th joint (``q[i]``).
    """

    model: pin.Model
    data: pin.Data
    tip_fid: int
    base_fid: int
    joint_ids: tuple[int, ...]

    @property
    def dof(self) -> int:
        return len(self.joint_ids)

    @property
    def joint_names(self) -> list[str]:
        return [str(self.model.names[j]) for j in self.joint_ids]

    @property
    def continuous(self) -> npt.NDArray[np.bool_]:
        """Mask of continuous joints (Pinocchio's unbounded revolute, nq=2)."""
        return np.array([self.model.joints[j].nq == 2 for j in self.joint_ids])

    @property
    def link_names(self) -> list[str]:
        """Link (BODY) frames on the chain, base -> tip."""
        base, tip = self.frame_name(self.base_fid), self.frame_name(self.tip_fid)
        path = chain_frames(self.model, base, tip)
        return [self.frame_name(f) for f in path if self.model.frames[f].type == pin.FrameType.BODY]

    @property
    def limits(self) -> tuple[Array, Array]:
        """URDF position limits in limbkin's convention (continuous: -inf/+inf)."""
        lo, hi = np.empty(self.dof), np.empty(self.dof)
        for i, j in enumerate(self.joint_ids):
            iq = self.model.joints[j].idx_q
            lo[i], hi[i] = self.model.lowerPositionLimit[iq], self.model.upperPositionLimit[iq]
        cont = self.continuous
        lo[cont], hi[cont] = -np.inf, np.inf
        return lo, hi

    def frame_name(self, fid: int) -> str:
        return str(self.model.frames[fid].name)

    def has_frame(self, name: str) -> bool:
        return bool(self.model.existFrame(name))

    def to_pin_q(self, q: npt.ArrayLike) -> Array:
        """limbkin q (one angle per joint) -> Pinocchio q (cos/sin for continuous)."""
        q = np.asarray(q, dtype=np.float64)
        assert q.shape == (self.dof,), q.shape
        q_pin = np.empty(self.model.nq)
        for qi, j in zip(q, self.joint_ids):
            iq = self.model.joints[j].idx_q
            if self.model.joints[j].nq == 2:
                q_pin[iq : iq + 2] = np.cos(qi), np.sin(qi)
            else:
                q_pin[iq] = qi
        return q_pin

    def _fid(self, frame: str | None) -> int:
        return self.tip_fid if frame is None else frame_id(self.model, frame)

    def fk(self, q: npt.ArrayLike, frame: str | None = None) -> Array:
        """4x4 pose of ``frame`` (default: tip) in the base frame."""
        pin.framesForwardKinematics(self.model, self.data, self.to_pin_q(q))
        return pose_in_base(self.model, self.data, self.base_fid, self._fid(frame))

    def jacobian(self, q: npt.ArrayLike, reference: str, frame: str | None = None) -> Array:
        """6 x dof frame Jacobian, base-frame expressed."""
        pin.computeJointJacobians(self.model, self.data, self.to_pin_q(q))
        pin.updateFramePlacements(self.model, self.data)
        return jacobian_in_base(self.model, self.data, self.base_fid, self._fid(frame), reference)

    def jacobian_dot(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, reference: str, frame: str | None = None
    ) -> Array:
        """6 x dof time derivative of :meth:`jacobian` along joint velocity ``qd``."""
        qd = np.asarray(qd, dtype=np.float64)
        pin.computeJointJacobiansTimeVariation(self.model, self.data, self.to_pin_q(q), qd)
        pin.updateFramePlacements(self.model, self.data)
        return jacobian_dot_in_base(
            self.model, self.data, self.base_fid, self._fid(frame), reference
        )


def build_full_model(entry: RobotEntry) -> pin.Model:
    """Fixed-base (no free-flyer) Pinocchio model of the whole URDF."""
    return pin.buildModelFromUrdf(str(entry.urdf))


def path_joint_ids(model: pin.Model, base: str, tip: str) -> list[int]:
    """Movable joints of ``model`` on the chain ``base -> tip``, base -> tip order."""
    path = chain_frames(model, base, tip)
    frames = [model.frames[f] for f in path]
    return [int(f.parentJoint) for f in frames if f.type == pin.FrameType.JOINT]


def chain_joint_ids(model: pin.Model, entry: RobotEntry) -> list[int]:
    """Movable joints of ``model`` on the chain of ``entry``, base -> tip order."""
    return path_joint_ids(model, entry.base, entry.tip)


_JOINT_SUFFIX = "@joint"


def _rename_joints_named_like_links(model: pin.Model) -> None:
    """Work around ``buildReducedModel`` rejecting two frames of one name.

    A URDF joint named like a link (ANYmal's ``LF_HAA``, Z1's ``gripperStator``)
    gives a joint frame and a link frame of one name: ``buildReducedModel``
    raises "Several frames match the filter", also for the frame it makes of a
    locked joint (named after ``model.names``).  Rename such joints (frames and
    ``model.names``) ``NAME@joint``; link frames keep their names.
    """
    links = {f.name for f in model.frames if f.type == pin.FrameType.BODY}
    for frame in model.frames:
        if frame.type != pin.FrameType.BODY and frame.name in links:
            frame.name += _JOINT_SUFFIX
    for j in range(1, model.njoints):
        if model.names[j] in links:
            model.names[j] += _JOINT_SUFFIX


@functools.cache
def pinocchio_chain(entry: RobotEntry) -> PinChain:
    """Oracle for ``entry`` (cached: treat the returned ``data`` as scratch space)."""
    return reduced_chain(build_full_model(entry), entry.base, entry.tip)


def reduced_chain(full: pin.Model, base: str, tip: str) -> PinChain:
    """Oracle for the chain ``base -> tip`` of the fixed-base model ``full`` (not modified).

    Every joint off the chain (above the base, in side branches, below the tip) is locked
    at ``pin.neutral`` (0, continuous: angle 0), as limbkin freezes it.
    """
    full = pin.Model(full)
    keep = path_joint_ids(full, base, tip)
    names = [str(full.names[j]) for j in keep]
    lock = [j for j in range(1, full.njoints) if j not in keep]
    _rename_joints_named_like_links(full)
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    joint_ids = tuple(range(1, model.njoints))
    for j in joint_ids:  # restore the URDF joint names
        model.names[j] = model.names[j].removesuffix(_JOINT_SUFFIX)
    assert [model.names[j] for j in joint_ids] == names
    assert all(model.joints[j].nv == 1 for j in joint_ids), "chain joints must be 1-dof"
    assert model.nv == len(joint_ids)
    tip_fid, base_fid = frame_id(model, tip), frame_id(model, base)
    return PinChain(model, model.createData(), tip_fid, base_fid, joint_ids)


def random_q(chain: PinChain, n: int, seed: int) -> tuple[Array, Array, Array]:
    """``n`` configurations uniform within the joint limits, limbkin parametrisation.

    Continuous joints are drawn from [-pi, pi].  Returns ``(Q, lower, upper)``
    with ``Q`` of shape (n, dof) and the (finite) bounds that were used.
    """
    lo, hi = chain.limits
    lo[chain.continuous], hi[chain.continuous] = -np.pi, np.pi
    Q = np.random.default_rng(seed).uniform(lo, hi, size=(n, chain.dof))
    return Q, lo, hi


def seed_for(entry: RobotEntry, salt: str) -> int:
    """Deterministic per-robot seed (``hash()`` is salted per process)."""
    return zlib.crc32(f"{entry.id}/{salt}".encode())
