"""Robots from the ``example-robot-data`` PyPI package used as test fixtures.

Each :class:`RobotEntry` names a URDF file and the serial chain ``base -> tip``
(two link names) that limbkin and the Pinocchio oracle are compared on.

The URDF files are located at run time from the installed distribution's
file list (the cmeel wheel ships them under
``cmeel.prefix/share/example-robot-data/robots``; recent wheels no longer
ship an importable ``example_robot_data`` Python module), so no
site-packages path is hard-coded.

``covers`` tags what an entry is meant to exercise; ``test_oracle.py`` checks
every tag against the parsed model, so the tags cannot silently go stale:

* ``fixed``      -- fixed joints on the chain (flanges, grippers, tool frames);
* ``prismatic``  -- at least one prismatic joint on the chain;
* ``continuous`` -- at least one continuous (unbounded revolute) joint;
* ``subtree``    -- the chain is one limb of a tree (dual-arm robot, humanoid,
  legged robot): the URDF has movable joints off the chain;
* ``leg``        -- a leg of a legged robot, base link fixed;
* ``offroot``    -- the base link is not the URDF root link.
"""

from __future__ import annotations

import functools
import importlib.metadata
from dataclasses import dataclass
from pathlib import Path, PurePath

DISTRIBUTION = "example-robot-data"
TAGS = frozenset({"fixed", "prismatic", "continuous", "subtree", "leg", "offroot"})


@functools.cache
def robots_dir() -> Path:
    """Directory holding the ``*_description`` folders of example-robot-data."""
    dist = importlib.metadata.distribution(DISTRIBUTION)
    for file in dist.files or ():
        parts = file.parts
        if "example-robot-data" in parts and "robots" in parts:
            prefix = PurePath(*parts[: parts.index("robots") + 1])
            path = Path(str(dist.locate_file(prefix)))
            if path.is_dir():
                return path
    raise RuntimeError(f"no robots/ directory in the installed {DISTRIBUTION!r} distribution")


@dataclass(frozen=True)
class RobotEntry:
    """One serial chain ``base -> tip`` of one URDF file."""

    id: str
    relpath: str  # relative to robots_dir()
    base: str
    tip: str
    covers: frozenset[str]

    @property
    def urdf(self) -> Path:
        """Absolute path of the URDF file."""
        return robots_dir() / self.relpath

    def __str__(self) -> str:  # readable pytest ids
        return self.id


def _entry(id: str, relpath: str, base: str, tip: str, *covers: str) -> RobotEntry:
    assert set(covers) <= TAGS, covers
    return RobotEntry(id, relpath, base, tip, frozenset(covers))


CATALOG: tuple[RobotEntry, ...] = (
    # Arms with fixed flange / hand / tool joints.
    _entry("panda", "panda_description/urdf/panda.urdf", "panda_link0", "panda_hand", "fixed"),
    _entry(
        "panda_finger",
        "panda_description/urdf/panda.urdf",
        "panda_link0",
        "panda_leftfinger",
        "fixed",
        "prismatic",
        "subtree",
    ),
    _entry("ur5", "ur_description/urdf/ur5_robot.urdf", "base_link", "ee_link", "fixed", "offroot"),
    _entry("xarm7", "xarm_description/urdf/xarm7.urdf", "world", "link_eef", "fixed"),
    _entry("z1", "z1_description/urdf/z1.urdf", "world", "gripperMover", "fixed"),
    _entry(
        "kinova",
        "kinova_description/robots/kinova.urdf",
        "base",
        "j2s6s200_end_effector",
        "fixed",
        "continuous",
    ),
    # Mobile manipulators: prismatic torso lift + arm (PR2 also has continuous rolls).
    _entry(
        "pr2_right_arm",
        "pr2_description/urdf/pr2.urdf",
        "base_footprint",
        "r_gripper_tool_frame",
        "fixed",
        "prismatic",
        "continuous",
        "subtree",
    ),
    _entry(
        "tiago_arm",
        "tiago_description/robots/tiago.urdf",
        "base_footprint",
        "hand_grasping_frame",
        "fixed",
        "prismatic",
        "subtree",
    ),
    # One arm of a dual-arm robot / humanoid.
    _entry(
        "baxter_left_finger",
        "baxter_description/urdf/baxter.urdf",
        "base",
        "l_gripper_l_finger_tip",
        "fixed",
        "prismatic",
        "subtree",
    ),
    _entry(
        "talos_left_arm",
        "talos_data/robots/talos_reduced.urdf",
        "torso_2_link",
        "gripper_left_base_link",
        "fixed",
        "subtree",
        "offroot",
    ),
    _entry(
        "g1_right_arm",
        "g1_description/urdf/g1_29dof_rev_1_0.urdf",
        "pelvis",
        "right_rubber_hand",
        "fixed",
        "subtree",
    ),
    _entry(
        "g1_left_arm_from_torso",
        "g1_description/urdf/g1_29dof_rev_1_0.urdf",
        "torso_link",
        "left_rubber_hand",
        "fixed",
        "subtree",
        "offroot",
    ),
    _entry(
        "icub_left_arm",
        "icub_description/robots/icub_reduced.urdf",
        "base_link",
        "l_gripper",
        "fixed",
        "subtree",
    ),
    # One leg of a legged robot, base fixed.
    _entry(
        "solo12_fl_leg",
        "solo_description/robots/solo12.urdf",
        "base_link",
        "FL_FOOT",
        "fixed",
        "subtree",
        "leg",
    ),
    _entry(
        "anymal_lf_leg",
        "anymal_c_simple_description/urdf/anymal.urdf",
        "base",
        "LF_FOOT",
        "fixed",
        "subtree",
        "leg",
    ),
    _entry(
        "hyq_lf_leg",
        "hyq_description/robots/hyq_no_sensors.urdf",
        "base_link",
        "lf_foot",
        "fixed",
        "subtree",
        "leg",
    ),
    # Only continuous joints.
    _entry(
        "double_pendulum",
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        "base_link",
        "link2",
        "continuous",
    ),
)

BY_ID: dict[str, RobotEntry] = {e.id: e for e in CATALOG}
