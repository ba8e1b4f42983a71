"""Task spaces (impedance.model.task) and what RobotModel does with them: the
pose task's Jacobian rows and J̇ q̇ against finite differences of the
forward kinematics, joint limits, the reference posture, inverse kinematics of
redundant and pose tasks, and the messages for tasks a robot cannot hold."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance import RobotModel
from impedance.errors import InvalidInputError, ModelLoadError, UnknownFrameError, WorkspaceError
from impedance.model.orientation import orientation_error
from impedance.model.task import TaskSpace
from tests.support.arm_cases import UR5_HOME, fd_drift, fd_jacobian, panda, random_state, ur5


def test_task_space_rows_and_dimensions():
    planar = TaskSpace.create("position", ("x", "y"))
    assert (planar.dim, planar.translation_dim, planar.rows.tolist()) == (2, 2, [0, 1])
    swapped = TaskSpace.create("position", ("z", "x"))
    assert swapped.rows.tolist() == [2, 0]
    assert not isinstance(swapped.row_index(), slice)  # not consecutive: an index array
    pose = TaskSpace.create("pose")
    assert (pose.dim, pose.translation_dim, pose.rows.tolist()) == (6, 3, [0, 1, 2, 3, 4, 5])
    assert pose.row_index() == slice(0, 6)
    assert pose.describe() == "pose (x, y, z + orientation)"
    # a task-axes vector in world axes: zero on the axes the task lacks
    assert swapped.to_world([1.0, 2.0]).tolist() == [2.0, 0.0, 1.0]
    assert pose.to_world([1.0, 2.0, 3.0]).tolist() == [1.0, 2.0, 3.0]


@pytest.mark.parametrize(
    ("kind", "axes", "n", "match"),
    [
        ("pose", None, 2, r"m = 6 rows.*n = 2 joints.*planar arm holds a position task"),
        ("pose", ("x", "y"), 7, "translation axes are x, y, z"),
        ("position", ("x", "y", "z"), 2, r"m = 3 axes.*n = 2 joints.*at most 2"),
        ("orientation", None, 7, "task: expected one of 'position', 'pose'"),
        ("position", ("x", "x"), 7, "distinct"),
    ],
)
def test_tasks_a_robot_cannot_hold(kind, axes, n, match):
    with pytest.raises(InvalidInputError, match=match):
        TaskSpace.create(kind, axes, n)


def test_pose_task_on_the_planar_arm_is_refused():
    with pytest.raises(InvalidInputError, match=r"task = 'pose'.*planar_2link.*n = 2"):
        RobotModel.paper_arm(task="pose")


@pytest.mark.parametrize(
    "robot", [lambda: panda("pose"), lambda: ur5("pose")], ids=["panda", "ur5"]
)
def test_pose_kinematics_against_finite_differences(robot, rng):
    """J's six rows (translation, then the world angular velocity) and J̇ q̇'s are
    the derivatives of the forward kinematics; dr is the translation rows' J q̇."""
    arm = robot()
    for _ in range(4):
        q, dq = random_state(rng, arm)
        r, dr, J, drift, R = arm.kinematics(q, dq)
        assert J.shape == (6, arm.nq)
        assert drift.shape == (6,)
        assert r.shape == dr.shape == (3,)
        np.testing.assert_allclose(J, fd_jacobian(arm, q), rtol=0, atol=1e-8)
        np.testing.assert_allclose(drift, fd_drift(arm, q, dq), rtol=0, atol=1e-7)
        np.testing.assert_allclose(dr, J[:3] @ dq, rtol=0, atol=1e-15)
        np.testing.assert_allclose(R, arm.frame_rotation(q), atol=1e-15)
        assert np.abs(drift[3:]).max() > 1e-3  # the angular rows are not trivially zero


def test_joint_limits_are_the_urdfs():
    arm = panda()
    assert arm.upper_limits[3] == pytest.approx(-0.0698)  # joint 4 never straightens
    assert arm.lower_limits[5] == pytest.approx(-0.0175)
    assert not arm.lower_limits.flags.writeable
    assert arm.limit_violations(arm.reference_posture) == []
    q = arm.reference_posture.copy()
    q[3] = 0.1
    (violation,) = arm.limit_violations(q)
    assert violation.startswith("panda_joint4 = 0.1 rad > upper limit -0.0698")
    with pytest.raises(InvalidInputError, match=r"outside the joint limits: panda_joint4"):
        arm.check_limits(q)


def test_reference_posture_is_the_srdf_default():
    np.testing.assert_allclose(
        panda().reference_posture, [0.0, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398]
    )
    # A model built directly has none: the neutral posture, moved into the limits.
    bare = RobotModel(panda().pin_model, "panda_hand_tcp")
    assert bare.reference_posture[3] == pytest.approx(-0.0698)
    assert bare.limit_violations(bare.reference_posture) == []
    with pytest.raises(InvalidInputError, match="reference_posture"):
        RobotModel(panda().pin_model, "panda_hand_tcp", reference_posture=np.zeros(7))


def test_pose_inverse_kinematics_reaches_position_and_orientation(rng):
    arm = ur5()
    R_d = pin.exp3(np.array([0.1, -0.2, 0.05])) @ arm.frame_rotation(UR5_HOME)
    target = arm.forward_kinematics(UR5_HOME) + np.array([0.02, -0.03, -0.05])
    q = arm.inverse_kinematics(target, orientation=R_d, rest=UR5_HOME)
    np.testing.assert_allclose(arm.forward_kinematics(q), target, atol=1e-12)
    np.testing.assert_allclose(orientation_error(R_d, arm.frame_rotation(q)), 0.0, atol=1e-12)
    with pytest.raises(InvalidInputError, match="needs the target orientation"):
        arm.inverse_kinematics(target)
    with pytest.raises(InvalidInputError, match="position task"):
        panda().inverse_kinematics([0.4, 0.0, 0.4], orientation=np.eye(3))


def test_redundant_inverse_kinematics_outside_the_limits_is_refused():
    """A Panda whose joint 1 is limited to +-0.05 rad: a point 45 deg to the side
    is reached (the solution nearest the rest posture turns joint 1 by most of
    it), but not within the limits."""
    model = pin.Model(panda().pin_model)
    model.lowerPositionLimit[0], model.upperPositionLimit[0] = -0.05, 0.05
    narrow = RobotModel(
        model, "panda_hand_tcp", ("x", "y", "z"), reference_posture=panda().reference_posture
    )
    with pytest.raises(WorkspaceError, match=r"outside the joint limits \(panda_joint1 = "):
        narrow.inverse_kinematics([0.3, 0.3, 0.5])
    q = panda().inverse_kinematics([0.3, 0.3, 0.5])  # the robot itself reaches it
    assert abs(q[0]) > 0.05


def test_bad_robot_names_suggest_the_nearest():
    with pytest.raises(ModelLoadError, match=r"'pandaa' is not a robot.*did you mean 'panda'"):
        RobotModel.from_example_robot_data("pandaa", "panda_hand_tcp")
    with pytest.raises(
        ModelLoadError,
        match=r"locked_joints.*did you mean 'panda_finger_joint2' or 'panda_finger_joint1'",
    ):
        RobotModel.from_example_robot_data(
            "panda", "panda_hand_tcp", locked_joints=["panda_finger_joint"]
        )
    with pytest.raises(
        UnknownFrameError, match=r"'panda_hand_tcpp'.*did you mean 'panda_hand_tcp'"
    ):
        RobotModel.from_example_robot_data("panda", "panda_hand_tcpp")


def test_spec_round_trip_keeps_the_task():
    arm = panda("pose")
    spec = arm.spec
    assert (spec.source, spec.name, spec.task) == ("example_robot_data", "panda", "pose")
    assert spec.locked_joints == ("panda_finger_joint1", "panda_finger_joint2")
    again = RobotModel.from_spec(spec)
    assert again.same_robot(arm)
    assert again.task.is_pose
    np.testing.assert_array_equal(again.reference_posture, arm.reference_posture)
