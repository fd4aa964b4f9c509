"""Scaled human arm, leg and lifting models, built as ordinary :class:`limbkin.Robot` chains.

The chains are built by the Rust core (``limbkin_core::human::models``, the same models for
Rust users, in any scalar type and storage); this module checks the arguments and wraps
them.

Every model is scaled from a segment table (:mod:`limbkin.human.tables`) to a person's body
mass ``mass`` (kg), stature ``height`` (m) and ``sex``:

- segment masses ``m = mass_fraction × mass``;
- segment lengths from the reference subject by stature, ``L = L_ref × height /
  stature_ref`` (de Leva), or ``L = length_fraction × height`` (Winter's Figure 4.1) — or
  measured lengths given as ``lengths={"upper_arm": 0.30, ...}`` (metres);
- centres of mass at ``com_fraction × L`` from the proximal joint on the segment axis;
- inertias about the centre of mass from the radii of gyration, ``I = m (r L)²``
  (the radius of gyration's definition): sagittal radius about the mediolateral axis (y), transverse about
  the anteroposterior axis (x), longitudinal about the long axis. Winter's table gives one
  radius about the centre of mass (used for both transverse axes) and no longitudinal
  radius, for which de Leva's value of the same segment and sex is used.

Axes (every model, at ``q = 0``): x anterior, y to the subject's left, z up (superior);
gravity is along −z (``robot.gravity`` = (0, 0, −9.81)). Limb segments hang along −z at
``q = 0`` (the anatomical position, forearm in mid-position: thumb forward); the foot
points along +x. Positive joint angles are the anatomical motions named by the joints
(flexion, abduction, internal rotation, pronation, radial deviation, dorsiflexion,
inversion) for either ``side``; a left limb mirrors a right one in y.

Joint ranges of motion, the joints' position limits:

- arm: American Academy of Orthopaedic Surgeons (AAOS) values as tabulated by Norkin &
  White, *Measurement of Joint Motion: A Guide to Goniometry*, F. A. Davis, Table A.1:
  shoulder flexion 180°, extension 60°, abduction 180°, medial rotation 70°, lateral
  rotation 90°; elbow flexion 150°, extension 0°; pronation 80°, supination 80° (from
  mid-position); wrist flexion 80°, extension 70°, radial deviation 20°, ulnar deviation
  30°. Table A.1 gives no shoulder adduction, so the abduction joint stops at 0° (the arm
  against the trunk);
- leg: *Merck Manual Professional Version*, "Normal Values for Range of Motion of Joints":
  hip flexion 125°, hyperextension 15°, abduction 45°, adduction 45°, lateral and medial
  rotation 45°; knee flexion 130°; ankle plantar flexion 50°, dorsiflexion 20°; foot
  inversion 35°, eversion 25°.

Loads: ``load=`` (kg) adds a point mass at the hand frame (arm, lifting; at the ankle for
the leg: an ankle weight), as a body named ``"load"``. Any wrench at any frame is applied
instead through the ``f_ext`` argument of the Robot methods, e.g. 20 N downward at the hand:
``robot.static_torques(q, f_ext={"hand": [0, 0, -20, 0, 0, 0]},
f_ext_reference="local_world_aligned")``.

Limits of the models, stated plainly: rigid segments, joints as ideal hinges at the joint
centres, the table's mean proportions scaled by stature alone; the lifting model is
sagittal and symmetric (both legs and both arms lumped), with L5/S1 placed at the
nearest boundary of de Leva's trunk segments (see :func:`lifting`).

>>> import numpy as np
>>> right = arm(mass=75.0, height=1.75)
>>> right.joint_names, right.frame_names
(['shoulder_flexion', 'elbow_flexion'], ['base', 'shoulder', 'elbow', 'wrist', 'hand', 'tool'])
>>> np.round(right.fk(np.zeros(2), frame="hand")[:3, 3], 4)  # hanging: -(L_upper + L_fore + L_hand)
array([ 0.    ,  0.    , -0.6401])
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Dict, List, Literal, Mapping, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from limbkin import _limbkin
from limbkin._args import choice, real_array, real_number
from limbkin._limbkin import Robot
from limbkin.human.tables import SEXES, SOURCES

if TYPE_CHECKING:  # annotations only (stubtest takes runtime Literal aliases for functions)
    from typing_extensions import TypeAlias

    from limbkin.human.tables import _Sex, _Source

    _Side: TypeAlias = Literal["right", "left"]
    _Dof: TypeAlias = Literal["sagittal", "full"]
    _Posture: TypeAlias = Literal["stoop", "squat"]

_CORE = _limbkin._human_constants()

#: Ankle joint height over stature, Winter (2009) Figure 4.1 (Drillis & Contini): 0.039.
ANKLE_HEIGHT_FRACTION: float = _CORE["ANKLE_HEIGHT_FRACTION"]
#: Foot length (heel to toe) over stature, Winter (2009) Figure 4.1: 0.152.
WINTER_FOOT_LENGTH_FRACTION: float = _CORE["WINTER_FOOT_LENGTH_FRACTION"]

#: Joint ranges (lower, upper) in degrees, positive the motion the joint is named after
#: (sources in the module docstring): shoulder flexion (-60, 180), abduction (0, 180),
#: rotation (-90 external, 70 internal), elbow (0, 150), pronation (-80 supination, 80),
#: wrist flexion (-70 extension, 80), deviation (-30 ulnar, 20 radial); hip flexion (-15, 125),
#: abduction (-45, 45), rotation (-45, 45), knee (0, 130), ankle dorsiflexion (-50 plantar, 20),
#: subtalar inversion (-25 eversion, 35).
RANGES_OF_MOTION: Mapping[str, Tuple[float, float]] = MappingProxyType(
    {k: (float(lo), float(hi)) for k, (lo, hi) in _CORE["RANGES_OF_MOTION"].items()})

#: The lifting model's joints, in chain order (feet → hands).
LIFTING_JOINTS: Tuple[str, ...] = tuple(_CORE["LIFTING_JOINTS"])

#: The lifting presets, joint angles in degrees in :data:`LIFTING_JOINTS` order.
#: ``stoop`` (0, 0, 90, 0, 90, 0): knees straight, trunk (pelvis and thorax in line)
#: horizontal, arms vertical; ``squat`` (20, 110, 120, 0, 30, 0): shanks 20° forward (the
#: dorsiflexion limit), thighs horizontal (knees 110°), trunk 30° forward of vertical (hips
#: 120°), arms vertical. Postures defined by this geometry (as the textbooks'
#: horizontal-trunk example is), not measured lifts. The feet are the fixed base, which
#: takes any moment: the presets do not balance the body over the feet (stooped with 20 kg,
#: a 1.75 m man's centre of mass is 0.30 m ahead of his ankles).
LIFTING_POSTURES: Mapping[str, Tuple[float, ...]] = MappingProxyType(
    {k: tuple(float(a) for a in v) for k, v in _CORE["LIFTING_POSTURES"].items()})

_ARM_LENGTHS = ("upper_arm", "forearm", "hand")
_LEG_LENGTHS = ("thigh", "shank", "foot", "ankle_height")
_LIFTING_LENGTHS = ("ankle_height", "shank", "thigh", "pelvis", "trunk", "upper_arm", "forearm", "hand")


# -- argument checks ----------------------------------------------------------------------

def _positive(value: object, name: str) -> float:
    x = real_number(value, name)
    if x <= 0.0:
        raise ValueError(f"{name}: expected a positive number, got {x}")
    return x


def _non_negative(value: object, name: str) -> float:
    x = real_number(value, name)
    if x < 0.0:
        raise ValueError(f"{name}: expected a mass >= 0 (kg), got {x}")
    return x


def _measured(lengths: Optional[Mapping[str, float]], allowed: Sequence[str]) -> Dict[str, float]:
    if lengths is None:
        return {}
    if not isinstance(lengths, Mapping):
        raise TypeError(f"lengths: expected a dict of segment lengths (m), got {type(lengths).__name__}")
    out: Dict[str, float] = {}
    for key, value in lengths.items():
        if key not in allowed:
            raise ValueError(f"lengths: unknown segment {key!r} (this model takes {', '.join(allowed)})")
        out[key] = _positive(value, f"lengths[{key!r}]")
    return out


def _names(source: object, sex: object) -> Tuple[str, str]:
    return choice(source, "source", SOURCES), choice(sex, "sex", SEXES)


# -- the models ---------------------------------------------------------------------------

def arm(side: _Side = "right", mass: float = 75.0, height: float = 1.75, sex: _Sex = "male",
        dof: _Dof = "sagittal", lengths: Optional[Mapping[str, float]] = None,
        source: _Source = "de_leva", load: float = 0.0) -> Robot:
    """A human arm scaled to ``mass`` (kg), ``height`` (m) and ``sex``, base at the shoulder
    (trunk-fixed), as a :class:`limbkin.Robot`.

    ``dof="sagittal"``: ``shoulder_flexion`` and ``elbow_flexion`` about the mediolateral
    axis, the wrist fixed (forearm and hand one body). ``dof="full"``: ``shoulder_flexion``,
    ``shoulder_abduction``, ``shoulder_rotation`` (internal +), ``elbow_flexion``,
    ``forearm_pronation`` (from mid-position), ``wrist_flexion``, ``wrist_deviation``
    (radial +). Segments: upper arm SJC–EJC, forearm EJC–WJC, hand WJC–MET3 (de Leva; for
    Winter: shoulder–elbow, elbow–ulnar styloid, wrist–fingertip lengths of Figure 4.1).
    ``lengths`` may give measured ``upper_arm``, ``forearm``, ``hand`` lengths (m).

    Frames: ``shoulder`` (on the upper arm), ``elbow`` (forearm), ``wrist`` and ``hand``
    (the hand's distal endpoint, the tip frame; the load sits there). Ranges of motion:
    :data:`RANGES_OF_MOTION` (AAOS via Norkin & White Table A.1).

    With the arm held forward horizontally the shoulder torque is ``g Σ m_i x_i``:

    >>> import numpy as np
    >>> a = arm(mass=75.0, height=1.75, load=2.0)
    >>> round(a.total_mass, 4)  # (2.71 + 1.62 + 0.61) % of 75 kg, + 2 kg
    5.705
    >>> np.round(a.gravity_torques(np.array([np.pi / 2, 0.0])), 3)
    array([23.457,  9.997])
    """
    side_name = choice(side, "side", ("right", "left"))
    dof_name = choice(dof, "dof", ("sagittal", "full"))
    mass = _positive(mass, "mass")
    height = _positive(height, "height")
    load = _non_negative(load, "load")
    source_name, sex_name = _names(source, sex)
    measured = _measured(lengths, _ARM_LENGTHS)
    return _limbkin._human_arm(side_name, dof_name, mass, height, sex_name, source_name, measured, load)


def leg(side: _Side = "right", mass: float = 75.0, height: float = 1.75, sex: _Sex = "male",
        lengths: Optional[Mapping[str, float]] = None, source: _Source = "de_leva",
        load: float = 0.0) -> Robot:
    """A human leg scaled to ``mass``, ``height`` and ``sex``, base at the hip joint centre
    (pelvis-fixed), as a :class:`limbkin.Robot`.

    Joints: ``hip_flexion``, ``hip_abduction``, ``hip_rotation`` (internal +),
    ``knee_flexion``, ``ankle_dorsiflexion``, ``subtalar_inversion`` (about the foot's long
    axis). Segments: thigh HJC–KJC, shank KJC–AJC, foot HEEL–TTIP (de Leva; Winter: the
    Figure 4.1 thigh, leg and foot lengths). The heel lies directly below the ankle at the
    ankle height 0.039 × height (Winter's Figure 4.1) and the toe ``foot`` ahead of it: de
    Leva's foot centre of mass is on that heel–toe line at 44.15 % (men) from the heel;
    Winter's (0.50 of lateral malleolus–metatarsal II) is taken half-way from the ankle to
    the toe. Principal axes of the foot: long axis x, sagittal radius about y.
    ``lengths`` keys: ``thigh``, ``shank``, ``foot``, ``ankle_height``.

    Frames: ``hip`` (thigh), ``knee`` (shank), ``ankle``, ``heel``, ``toe`` (foot; ``toe``
    is the tip). ``load`` is an ankle weight (a point mass at ``ankle``).

    >>> import numpy as np
    >>> right = leg(mass=75.0, height=1.75)
    >>> right.joint_names
    ['hip_flexion', 'hip_abduction', 'hip_rotation', 'knee_flexion', 'ankle_dorsiflexion', 'subtalar_inversion']
    >>> np.round(right.fk(np.zeros(6), frame="ankle")[:3, 3], 4) + 0.0  # -(thigh + shank); + 0.0: no "-0."
    array([ 0.   ,  0.   , -0.867])
    """
    side_name = choice(side, "side", ("right", "left"))
    mass = _positive(mass, "mass")
    height = _positive(height, "height")
    load = _non_negative(load, "load")
    source_name, sex_name = _names(source, sex)
    measured = _measured(lengths, _LEG_LENGTHS)
    return _limbkin._human_leg(side_name, mass, height, sex_name, source_name, measured, load)


@dataclass(frozen=True)
class LiftingModel:
    """The lifting model: the chain, the posture's joint angles ``q`` (rad, in
    :data:`LIFTING_JOINTS` order) and what it was built from."""

    robot: Robot
    q: npt.NDArray[np.float64]
    posture: Optional[str]
    load: float
    mass: float
    height: float
    sex: str

    @property
    def joint_angles(self) -> Dict[str, float]:
        """``q`` by joint name, in degrees."""
        return {name: float(np.degrees(v)) for name, v in zip(LIFTING_JOINTS, self.q)}


def lifting(mass: float = 75.0, height: float = 1.75, sex: _Sex = "male", load: float = 0.0,
            posture: Optional[_Posture] = None, q: Optional[npt.ArrayLike] = None,
            lengths: Optional[Mapping[str, float]] = None) -> LiftingModel:
    """A sagittal-plane lifting model from de Leva's (1996) table: feet on the ground (the
    base, the floor below the ankles) → ankles → knees → hips → L5/S1 → shoulders → elbows
    → hands, both sides lumped (two shanks, thighs, upper arms, forearms and hands), the
    load ``load`` (kg) a point mass at the hands.

    Joints (:data:`LIFTING_JOINTS`, about the mediolateral axis; positive = dorsiflexion,
    flexion, forward bending): ``ankle_dorsiflexion``, ``knee_flexion``, ``hip_flexion``,
    ``l5s1_flexion`` (no position limits: no range cited), ``shoulder_flexion``,
    ``elbow_flexion``. Bodies: shank KJC–AJC; thigh HJC–KJC; below L5/S1 the pelvis, de
    Leva's lower trunk (OMPH–MIDH, 11.17 % in men); above it the upper and middle trunk
    (SUPR–OMPH, 32.29 %) with the head (VERT–CERV, its centre of mass placed on the trunk
    axis above C7, the CERV–MIDH length up); upper arm SJC–EJC; forearm and hand (wrist
    straight). The feet are the base (their mass bears on the floor, not on a joint).

    Lengths along the trunk: the pelvis from the hip centres to L5/S1 is the lower trunk's
    length; the trunk from L5/S1 to the shoulder joints is de Leva's MIDS–MIDH length less
    it. **L5/S1 sits at the omphalion level**, the nearest boundary of de Leva's trunk
    segments; the anatomical L5/S1 disc lies lower (the navel is at about L3–L4), which
    ``lengths={"pelvis": ...}`` can move (the mass split stays de Leva's). ``lengths`` keys:
    ``ankle_height`` (default 0.039 × height, Winter's Figure 4.1), ``shank``, ``thigh``,
    ``pelvis``, ``trunk``, ``upper_arm``, ``forearm``, ``hand``.

    Posture: ``q`` (6 angles, rad), or a preset of :data:`LIFTING_POSTURES` (``"stoop"``,
    ``"squat"``), or upright with the arms hanging when both are ``None``. Frames:
    ``ankle``, ``knee``, ``hip``, ``L5S1``, ``shoulder``, ``elbow``, ``wrist``, ``hand``.

    >>> import numpy as np
    >>> lift = lifting(mass=75.0, height=1.75, load=10.0, posture="stoop")
    >>> lift.joint_angles["hip_flexion"], lift.robot.frame_names[4]
    (90.0, 'L5S1')
    >>> round(lift.robot.total_mass, 3)  # 75 kg less both feet (2 × 1.37 %), + the load
    82.945
    >>> np.round(lift.robot.fk(lift.q, frame="hand")[:3, 3], 3)
    array([0.518, 0.   , 0.295])
    """
    mass = _positive(mass, "mass")
    height = _positive(height, "height")
    load = _non_negative(load, "load")
    sex_name = choice(sex, "sex", SEXES)
    if posture is not None and q is not None:
        raise ValueError("posture, q: give one of them, not both")
    if posture is not None:
        preset = LIFTING_POSTURES[choice(posture, "posture", tuple(LIFTING_POSTURES))]
        q_arr = np.radians(np.array(preset, dtype=np.float64))
    elif q is not None:
        q_arr = real_array(q, "q", (len(LIFTING_JOINTS),))
    else:
        q_arr = np.zeros(len(LIFTING_JOINTS))
    measured = _measured(lengths, _LIFTING_LENGTHS)
    robot = _limbkin._human_lifting(mass, height, sex_name, measured, load)
    return LiftingModel(robot=robot, q=q_arr, posture=posture, load=load, mass=mass, height=height, sex=sex_name)


__all__: List[str] = ["ANKLE_HEIGHT_FRACTION", "LIFTING_JOINTS", "LIFTING_POSTURES", "LiftingModel",
                      "RANGES_OF_MOTION", "WINTER_FOOT_LENGTH_FRACTION", "arm", "leg", "lifting"]
