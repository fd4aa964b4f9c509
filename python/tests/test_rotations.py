"""Orientation extraction against Pinocchio's and against the round trips."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import limbkin

RNG = np.random.default_rng(3)
RPY = np.column_stack([RNG.uniform(-np.pi, np.pi, 200), RNG.uniform(-1.5, 1.5, 200), RNG.uniform(-np.pi, np.pi, 200)])


def test_rpy_to_rotation_matches_pinocchio_and_round_trips() -> None:
    rs = limbkin.rpy_to_rotation(RPY)
    assert rs.shape == (200, 3, 3)
    for rpy, r in zip(RPY, rs):
        np.testing.assert_allclose(r, pin.rpy.rpyToMatrix(*rpy), rtol=0, atol=1e-14)
        np.testing.assert_allclose(limbkin.rotation_to_rpy(r), pin.rpy.matrixToRpy(r), rtol=0, atol=1e-12)
    np.testing.assert_allclose(limbkin.rotation_to_rpy(rs), RPY, rtol=0, atol=1e-12)


def test_quaternions_match_pinocchio_up_to_sign() -> None:
    rs = limbkin.rpy_to_rotation(RPY)
    qs = limbkin.rotation_to_quaternion(rs)
    assert qs.shape == (200, 4)
    assert np.all(qs[:, 0] >= 0.0)
    for q, r in zip(qs, rs):
        c = pin.Quaternion(r).coeffs()  # (x, y, z, w)
        want = np.array([c[3], c[0], c[1], c[2]])
        want *= np.sign(want[0]) if want[0] != 0 else 1.0
        np.testing.assert_allclose(q, want, rtol=0, atol=1e-12)
    np.testing.assert_allclose(limbkin.quaternion_to_rotation(qs), rs, rtol=0, atol=1e-12)


def test_poses_are_accepted_and_bad_shapes_rejected() -> None:
    arm = limbkin.robots.puma560()
    q = arm.random_configuration(seed=2)
    pose = arm.fk(q)
    np.testing.assert_array_equal(limbkin.rotation_to_rpy(pose), limbkin.rotation_to_rpy(pose[:3, :3]))
    with pytest.raises(ValueError, match=r"R: expected shape"):
        limbkin.rotation_to_rpy(np.eye(2))
    with pytest.raises(ValueError, match="zero quaternion"):
        limbkin.quaternion_to_rotation([0, 0, 0, 0])
    with pytest.raises(ValueError, match="NaN"):
        limbkin.rotation_to_quaternion(np.full((3, 3), np.nan))
