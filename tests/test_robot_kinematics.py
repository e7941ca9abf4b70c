"""UR arms: generated URDFs, forward kinematics against references, inverse kinematics."""

from __future__ import annotations

import math
from importlib import metadata

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
import t2a.robot
from t2a.robot import UR20, URArm, matrix_to_pose, pose_to_matrix, ur_params, ur_urdf


def _erd_urdf(model: str) -> str:
    dist = metadata.distribution("example-robot-data")
    files = [f for f in dist.files or () if str(f).endswith(f"urdf/{model}_robot.urdf")]
    if not files:
        pytest.skip(f"example-robot-data ships no {model}_robot.urdf")
    return str(dist.locate_file(files[0]))


def _dh_fk(p, q: np.ndarray) -> np.ndarray:
    """Textbook standard-DH product, written independently of the URDF."""
    d = [p.d1, 0, 0, p.d4, p.d5, p.d6]
    a = [0, p.a2, p.a3, 0, 0, 0]
    alpha = [math.pi / 2, 0, 0, math.pi / 2, -math.pi / 2, 0]
    out = np.eye(4)
    for i in range(6):
        ct, st_ = math.cos(q[i]), math.sin(q[i])
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        out = out @ np.array(
            [
                [ct, -st_ * ca, st_ * sa, a[i] * ct],
                [st_, ct * ca, -ct * sa, a[i] * st_],
                [0, sa, ca, d[i]],
                [0, 0, 0, 1],
            ]
        )
    return out


@pytest.mark.parametrize("model", ["ur3", "ur5", "ur10"])
def test_generated_urdf_matches_example_robot_data(model):
    """The generator, fed UR's published numbers, reproduces externally written URDFs."""
    ours = pin.buildModelFromXML(ur_urdf(model))
    ref = pin.buildModelFromUrdf(_erd_urdf(model))
    d_ours, d_ref = ours.createData(), ref.createData()
    rng = np.random.default_rng(7)
    for _ in range(50):
        q = rng.uniform(-math.pi, math.pi, 6)
        pin.framesForwardKinematics(ours, d_ours, q)
        pin.framesForwardKinematics(ref, d_ref, q)
        t_ours = d_ours.oMf[ours.getFrameId("base")].actInv(d_ours.oMf[ours.getFrameId("tool0")])
        t_ref = d_ref.oMf[ref.getFrameId("base")].actInv(d_ref.oMf[ref.getFrameId("tool0")])
        np.testing.assert_allclose(t_ours.homogeneous, t_ref.homogeneous, atol=1e-9)


@pytest.mark.parametrize("model", ["ur5", "ur20"])
def test_fk_is_the_dh_product(model):
    arm = URArm(model)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, 6)
        np.testing.assert_allclose(arm.fk(q), _dh_fk(arm.params, q), atol=1e-9)


def test_ur20_is_a_subpackage_export():
    arm = t2a.robot.UR20()
    assert arm.params.reach == 1.75
    assert arm.params.d1 == pytest.approx(0.2363)
    # at zero joints the arm lies stretched out along base -x: |a2| + |a3| away
    tool = arm.fk(np.zeros(6))
    assert tool[0, 3] == pytest.approx(-(0.862 + 0.7287), abs=1e-9)


def test_urdf_carries_ur20_limits():
    text = ur_urdf("ur20")
    model = pin.buildModelFromXML(text)
    np.testing.assert_allclose(
        model.upperPositionLimit, [2 * math.pi] * 2 + [math.pi] + [2 * math.pi] * 3
    )
    np.testing.assert_allclose(
        np.degrees(model.velocityLimit), [120, 120, 150, 210, 210, 210], atol=1e-9
    )
    assert 'name="tool0"' in text and 'name="base"' in text and "<cylinder" in text


def test_unknown_model_lists_the_known_ones():
    with pytest.raises(t2a.FeasibilityError, match="ur20"):
        ur_params("ur99")


_ARM = UR20()


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6))
def test_ik_inverts_fk(values):
    """fk(ik(T)) = T within 1e-6 m and 1e-6 rad for reachable poses."""
    q = np.array(values)
    target = _ARM.fk(q)
    sol = _ARM.ik(target, q + 0.3)
    assert sol is not None
    assert _ARM.within_limits(sol)
    got = _ARM.fk(sol)
    assert np.abs(got[:3, 3] - target[:3, 3]).max() < 1e-6
    assert np.linalg.norm(pin.log3(got[:3, :3].T @ target[:3, :3])) < 1e-6


def test_ik_without_seed_and_from_far_away():
    rng = np.random.default_rng(11)
    for _ in range(10):
        q = rng.uniform(-3, 3, 6)
        target = _ARM.fk(q)
        sol = _ARM.ik(target)
        assert sol is not None
        np.testing.assert_allclose(_ARM.fk(sol), target, atol=1e-6)


def test_ik_stays_near_the_seed():
    q = np.array([0.3, -1.2, 1.4, -1.7, -1.57, 0.2])
    target = _ARM.fk(q)
    sol = _ARM.ik(target, q + 0.05)
    assert sol is not None
    np.testing.assert_allclose(sol, q, atol=1e-6)


def test_ik_out_of_reach_is_none():
    target = pose_to_matrix([2.5, 0.0, 0.3, math.pi, 0.0, 0.0])
    assert _ARM.ik(target) is None


def test_ik_all_finds_several_branches():
    q = np.array([0.3, -1.2, 1.4, -1.7, -1.57, 0.2])
    sols = _ARM.ik_all(_ARM.fk(q))
    assert len(sols) >= 4
    for s in sols:
        np.testing.assert_allclose(_ARM.fk(s), _ARM.fk(q), atol=1e-6)


@settings(max_examples=50, deadline=None)
@given(
    st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
    st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
)
def test_pose_matrix_round_trip(xyz, rv):
    pose = np.array([*xyz, *rv])
    again = pose_to_matrix(matrix_to_pose(pose_to_matrix(pose)))
    np.testing.assert_allclose(again, pose_to_matrix(pose), atol=1e-9)


def test_ur20_fk_agrees_with_ur_analytic_ik():
    """An independent implementation of UR's kinematics, when installed."""
    peer = pytest.importorskip("ur_analytic_ik")
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.uniform(-3, 3, 6)
        np.testing.assert_allclose(_ARM.fk(q), peer.ur20.forward_kinematics(*q), atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6))
def test_closed_form_ik_contains_the_configuration(values):
    """Every branch is exact, and one of them is the configuration the pose came from."""
    from t2a.robot.kinematics import analytic_ik

    q = np.array(values)
    if abs(math.sin(q[4])) < 1e-3:  # wrist singularity: infinitely many solutions
        return
    target = _ARM.fk(q)
    sols = analytic_ik(_ARM.params, target)
    assert len(sols) >= 1
    for s in sols:
        np.testing.assert_allclose(_ARM.fk(s), target, atol=1e-8)
    wrapped = (sols - q + math.pi) % (2 * math.pi) - math.pi
    assert np.abs(wrapped).max(axis=1).min() < 1e-6
