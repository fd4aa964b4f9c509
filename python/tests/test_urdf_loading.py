"""URDF loading from Python: the input limits (``limits=``, ``limbkin.URDF_LIMITS``), the
gravity of a sub-chain against Pinocchio, and the warnings a load gives."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest

import limbkin
import pin_oracle as po
from robots_catalog import CATALOG, RobotEntry

JOINT = ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
         '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
TWO_LINKS = f'<robot name="t"><link name="a"/><link name="b"/>{JOINT}</robot>'


def test_default_limits_are_published_read_only() -> None:
    assert dict(limbkin.URDF_LIMITS) == {
        "max_bytes": 64 << 20, "max_depth": 64, "max_nodes": 4_000_000,
        "max_name_length": 1024, "max_attribute_length": 16 << 10,
    }
    with pytest.raises(TypeError):
        limbkin.URDF_LIMITS["max_depth"] = 1  # type: ignore[index]


def test_a_deeply_nested_document_is_a_urdf_error_naming_the_limit() -> None:
    n = 100_000
    xml = f'<robot name="d"><link name="a">{"<x>" * n}{"</x>" * n}</link></robot>'
    with pytest.raises(limbkin.UrdfError, match="nested deeper than max_depth = 64"):
        limbkin.Robot.from_urdf_string(xml)


@pytest.mark.parametrize(
    "limits, message",
    [
        ({"max_bytes": 100}, "more than max_bytes = 100"),
        ({"max_depth": 2}, "deeper than max_depth = 2"),
        ({"max_nodes": 3}, "more than max_nodes = 3"),
        ({"max_name_length": 0}, "more than max_name_length = 0"),
        ({"max_attribute_length": 1}, "more than max_attribute_length = 1"),
    ],
)
def test_each_limit_can_be_lowered_and_is_named(limits: dict[str, int], message: str, tmp_path) -> None:
    assert limbkin.Robot.from_urdf_string(TWO_LINKS).dof == 1
    with pytest.raises(limbkin.UrdfError, match=message):
        limbkin.Robot.from_urdf_string(TWO_LINKS, limits=limits)
    path = tmp_path / "two.urdf"
    path.write_text(TWO_LINKS)
    with pytest.raises(limbkin.UrdfError, match=message.split(" = ")[0]):
        limbkin.Robot.from_urdf(path, limits=limits)


def test_raising_a_limit_lets_a_document_through() -> None:
    xml = TWO_LINKS.replace("</robot>", "<x>" + "<y>" * 70 + "</y>" * 70 + "</x></robot>")
    with pytest.raises(limbkin.UrdfError, match="max_depth"):
        limbkin.Robot.from_urdf_string(xml)
    assert limbkin.Robot.from_urdf_string(xml, limits={"max_depth": 80}).dof == 1


@pytest.mark.parametrize(
    "limits, exc, message",
    [
        ({"max_deep": 3}, KeyError, "unknown limit 'max_deep'; known: max_bytes, max_depth"),
        ({"max_depth": -1}, ValueError, r"limits\['max_depth'\]: expected a non-negative integer"),
        ({"max_depth": 2.5}, TypeError, "expected a non-negative integer"),
        ({"max_depth": True}, TypeError, "expected a non-negative integer"),
        ({"max_nodes": 1 << 40}, ValueError, "is too large"),
        ({"max_bytes": 10**30}, ValueError, "below 2"),
        ({3: 1}, TypeError, "limits: keys must be strings"),
    ],
)
def test_bad_limits_are_rejected_by_name(limits: dict, exc: type[Exception], message: str) -> None:
    with pytest.raises(exc, match=message):
        limbkin.Robot.from_urdf_string(TWO_LINKS, limits=limits)


def test_a_joint_without_limit_warns_naming_it_and_is_an_error_when_strict() -> None:
    xml = ('<robot name="t"><link name="a"/><link name="b"/><link name="c"/>'
           '<joint name="hinge" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>'
           '<joint name="wheel" type="continuous"><parent link="b"/><child link="c"/></joint></robot>')
    with pytest.warns(limbkin.ModelWarning, match=r'joint "hinge": no <limit>') as caught:
        robot = limbkin.Robot.from_urdf_string(xml)
    assert len(caught) == 1  # the continuous joint needs none
    assert robot.lower_limits[0] == -np.inf and robot.upper_limits[0] == np.inf
    with pytest.raises(limbkin.UrdfError, match="needs <limit>"):
        limbkin.Robot.from_urdf_string(xml, strict=True)


TIAGO = next(e for e in CATALOG if e.id == "tiago_arm")


@pytest.mark.parametrize("base", ["arm_2_link", "arm_3_link", "torso_lift_link"])
def test_a_sub_chain_off_the_root_gets_the_root_gravity(base: str) -> None:
    """Tiago's arm from an inner link: gravity is the root's −z in that link's frame, and
    gravity torques equal Pinocchio's on the same sub-chain (the rest frozen at 0), whose
    gravity is the root's."""
    entry = RobotEntry(f"tiago_from_{base}", TIAGO.relpath, base, TIAGO.tip, frozenset())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = limbkin.Robot.from_urdf(entry.urdf, base=base, tip=entry.tip)
    # warnings only for links the chain carries (not Tiago's antenna or base sensors)
    chain_links = set(robot.frame_names)
    for w in caught:
        link = str(w.message).split('"')[1]
        assert link in chain_links, w.message
    chain = po.pinocchio_chain(entry)
    rest = pin.neutral(chain.model)
    pin.framesForwardKinematics(chain.model, chain.data, rest)
    r_base = chain.data.oMf[chain.base_fid].rotation
    np.testing.assert_allclose(robot.gravity, r_base.T @ [0.0, 0.0, -9.81], atol=1e-12)
    if base != "torso_lift_link":
        assert abs(robot.gravity[2]) < 1.0  # the base's own z is not vertical
    for q in robot.random_configuration(20, seed=4):
        want = pin.computeGeneralizedGravity(chain.model, chain.data, chain.to_pin_q(q))
        np.testing.assert_allclose(robot.gravity_torques(q), want, rtol=0, atol=1e-10)
