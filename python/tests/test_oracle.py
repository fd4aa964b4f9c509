"""Self-checks of the robot catalogue and of the Pinocchio oracle.

Runs with Pinocchio alone (no limbkin import), so the oracle that
``test_vs_pinocchio.py`` trusts is itself checked against the URDF text,
the unreduced model and finite differences.
"""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

import pin_oracle as po
from robots_catalog import BY_ID, CATALOG, TAGS, RobotEntry

REFS = tuple(po.REFERENCES)
TOL = 1e-10


@pytest.fixture(params=CATALOG, ids=str)
def entry(request: pytest.FixtureRequest) -> RobotEntry:
    e: RobotEntry = request.param
    return e


def _link(joint: ET.Element, tag: str) -> str:
    """``link`` attribute of a URDF joint's <parent> or <child> element."""
    elem = joint.find(tag)
    assert elem is not None
    return str(elem.get("link"))


def urdf_tree(entry: RobotEntry) -> tuple[str, dict[str, ET.Element]]:
    """(root link, {child link: URDF <joint>}), read from the XML directly."""
    robot = ET.parse(entry.urdf).getroot()
    joints = robot.findall("joint")  # direct children only (not <transmission>'s)
    by_child = {_link(j, "child"): j for j in joints}
    links = [str(link.get("name")) for link in robot.findall("link")]
    (root,) = [name for name in links if name not in by_child]
    return root, by_child


def urdf_path(by_child: dict[str, ET.Element], base: str, link: str) -> list[ET.Element] | None:
    """<joint> elements from ``base`` down to ``link``; None if base is no ancestor."""
    path = []
    while link != base:
        if link not in by_child:
            return None
        path.append(by_child[link])
        link = _link(path[-1], "parent")
    return path[::-1]


def sample_q_qd(chain: po.PinChain, entry: RobotEntry, n: int) -> tuple[po.Array, po.Array]:
    Q, _, _ = po.random_q(chain, n, po.seed_for(entry, "oracle-q"))
    QD = np.random.default_rng(po.seed_for(entry, "oracle-qd")).uniform(-2, 2, Q.shape)
    return Q, QD


def test_oracle_catalog_requirements() -> None:
    assert len(CATALOG) >= 10
    assert len(BY_ID) == len(CATALOG), "duplicate ids"
    assert (BY_ID["panda"].base, BY_ID["panda"].tip) == ("panda_link0", "panda_hand")
    assert BY_ID["ur5"].tip == "ee_link"
    covered = set().union(*(e.covers for e in CATALOG))
    assert covered == TAGS
    assert any("subtree" in e.covers and "leg" not in e.covers for e in CATALOG), "an arm of a tree"


def test_oracle_chain_matches_urdf(entry: RobotEntry) -> None:
    """Oracle chain == chain read from the URDF text; catalogue tags are true."""
    assert entry.urdf.is_file()
    chain = po.pinocchio_chain(entry)
    root, by_child = urdf_tree(entry)
    joints = urdf_path(by_child, entry.base, entry.tip)
    assert joints is not None, f"{entry.base} is not an ancestor of {entry.tip}"
    types = [j.get("type") for j in joints]
    assert set(types) <= {"fixed", "revolute", "continuous", "prismatic"}
    movable = [j for j in joints if j.get("type") != "fixed"]
    assert all(j.find("mimic") is None for j in movable), "mimic joints are not compared"

    assert chain.joint_names == [j.get("name") for j in movable]
    assert chain.link_names == [entry.base] + [_link(j, "child") for j in joints]
    assert chain.continuous.tolist() == [j.get("type") == "continuous" for j in movable]
    for j, jid in zip(movable, chain.joint_ids):
        is_prismatic = chain.model.joints[jid].shortname().startswith("JointModelP")
        assert is_prismatic == (j.get("type") == "prismatic")

    lo, hi = chain.limits
    for j, lower, upper in zip(movable, lo, hi):
        if j.get("type") != "continuous":
            limit = j.find("limit")
            assert limit is not None
            assert (lower, upper) == (float(limit.get("lower", 0)), float(limit.get("upper", 0)))
            assert lower < upper

    assert ("fixed" in entry.covers) == ("fixed" in types)
    assert ("prismatic" in entry.covers) == ("prismatic" in types)
    assert ("continuous" in entry.covers) == ("continuous" in types)
    # a limb of a tree: movable joints off the chain that do not hang below the tip
    off_chain = [j for j in by_child.values() if j.get("type") != "fixed" and j not in joints]
    branches = [j for j in off_chain if urdf_path(by_child, entry.tip, _link(j, "child")) is None]
    assert ("subtree" in entry.covers) == bool(branches)
    assert ("offroot" in entry.covers) == (entry.base != root)
    assert "leg" not in entry.covers or "subtree" in entry.covers


def test_oracle_reduced_matches_full(entry: RobotEntry) -> None:
    """Reduced model == full model with every other joint at a random value.

    Exercises the base-frame re-expression: joints above the base move the
    base in Pinocchio's world but must not change anything in the base frame.
    """
    chain = po.pinocchio_chain(entry)
    full = po.build_full_model(entry)
    fdata = full.createData()
    keep = po.chain_joint_ids(full, entry)
    base = po.frame_id(full, entry.base)
    cols = [full.joints[j].idx_v for j in keep]
    pin.seed(po.seed_for(entry, "full") % 2**31)
    for q, qd in zip(*sample_q_qd(chain, entry, 50)):
        q_full = pin.randomConfiguration(full)
        v_full = np.zeros(full.nv)
        q_pin = chain.to_pin_q(q)
        for j_red, j in zip(chain.joint_ids, keep):
            a, n = chain.model.joints[j_red].idx_q, full.joints[j].nq
            q_full[full.joints[j].idx_q : full.joints[j].idx_q + n] = q_pin[a : a + n]
        v_full[cols] = qd
        pin.computeJointJacobians(full, fdata, q_full)
        pin.computeJointJacobiansTimeVariation(full, fdata, q_full, v_full)
        pin.updateFramePlacements(full, fdata)
        for link in chain.link_names:
            fid = po.frame_id(full, link)
            np.testing.assert_allclose(
                chain.fk(q, link), po.pose_in_base(full, fdata, base, fid), rtol=0, atol=TOL
            )
            for ref in REFS:
                j_full = po.jacobian_in_base(full, fdata, base, fid, ref)
                dj_full = po.jacobian_dot_in_base(full, fdata, base, fid, ref)
                np.testing.assert_allclose(
                    chain.jacobian(q, ref, link), j_full[:, cols], rtol=0, atol=TOL
                )
                np.testing.assert_allclose(
                    chain.jacobian_dot(q, qd, ref, link), dj_full[:, cols], rtol=0, atol=TOL
                )


def test_oracle_derivatives_match_finite_differences(entry: RobotEntry) -> None:
    """J and dJ/dt mean what the names say, for all three references."""
    chain, h = po.pinocchio_chain(entry), 1e-6
    for q, qd in zip(*sample_q_qd(chain, entry, 20)):
        T = chain.fk(q)
        Tp, Tm = chain.fk(q + h * qd), chain.fk(q - h * qd)
        p_dot = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        w_hat = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T
        twist_lwa = np.concatenate([p_dot, [w_hat[2, 1], w_hat[0, 2], w_hat[1, 0]]])
        J = {ref: chain.jacobian(q, ref) for ref in REFS}
        np.testing.assert_allclose(J["local_world_aligned"] @ qd, twist_lwa, rtol=0, atol=1e-7)
        R = np.kron(np.eye(2), T[:3, :3])
        np.testing.assert_allclose(R @ J["local"], J["local_world_aligned"], rtol=0, atol=TOL)
        np.testing.assert_allclose(pin.SE3(T).action @ J["local"], J["world"], rtol=0, atol=TOL)
        for ref in REFS:
            fd = (chain.jacobian(q + h * qd, ref) - chain.jacobian(q - h * qd, ref)) / (2 * h)
            np.testing.assert_allclose(chain.jacobian_dot(q, qd, ref), fd, rtol=0, atol=1e-7)


def test_oracle_is_not_degenerate(entry: RobotEntry) -> None:
    """Wrong signs / swapped references / zero outputs would be visible."""
    chain = po.pinocchio_chain(entry)
    Q, QD = sample_q_qd(chain, entry, 20)
    J = {r: np.stack([chain.jacobian(q, r) for q in Q]) for r in REFS}
    dJ = {r: np.stack([chain.jacobian_dot(q, qd, r) for q, qd in zip(Q, QD)]) for r in REFS}
    for ref in REFS:
        # each column holds a unit joint axis (angular for revolute, linear for prismatic)
        assert np.linalg.norm(J[ref], axis=1).min() >= 1 - 1e-12
        assert np.abs(dJ[ref]).max() > 1e-2
    for a, b in itertools.combinations(REFS, 2):
        assert np.abs(J[a] - J[b]).max() > 1e-2, (a, b)
        assert np.abs(dJ[a] - dJ[b]).max() > 1e-2, (a, b)
    poses = np.stack([chain.fk(q) for q in Q])
    assert np.abs(poses - poses[0]).max() > 1e-2


def test_oracle_random_q(entry: RobotEntry) -> None:
    chain = po.pinocchio_chain(entry)
    Q, lo, hi = po.random_q(chain, 200, 7)
    lower, upper = chain.limits
    assert Q.shape == (200, chain.dof) and lo.shape == hi.shape == (chain.dof,)
    assert np.all((lo <= Q) & (Q <= hi))
    cont = chain.continuous
    assert np.all(lo[cont] == -np.pi) and np.all(hi[cont] == np.pi)
    assert np.all(np.isinf(lower[cont])) and np.all(np.isinf(upper[cont]))
    assert np.array_equal(lo[~cont], lower[~cont]) and np.array_equal(hi[~cont], upper[~cont])
    assert np.array_equal(Q, po.random_q(chain, 200, 7)[0])
    assert not np.array_equal(Q, po.random_q(chain, 200, 8)[0])


def test_oracle_to_pin_q(entry: RobotEntry) -> None:
    chain = po.pinocchio_chain(entry)
    q = po.random_q(chain, 1, 3)[0][0]
    q_pin = chain.to_pin_q(q)
    assert q_pin.shape == (chain.model.nq,)
    assert pin.isNormalized(chain.model, q_pin)
    for qi, j in zip(q, chain.joint_ids):
        a = chain.model.joints[j].idx_q
        expected = [np.cos(qi), np.sin(qi)] if chain.model.joints[j].nq == 2 else [qi]
        assert q_pin[a : a + len(expected)].tolist() == expected
    # a continuous joint is 2*pi periodic, a bounded one is not shifted
    shifted = q + 2 * np.pi * chain.continuous
    np.testing.assert_allclose(chain.fk(shifted), chain.fk(q), rtol=0, atol=1e-12)
