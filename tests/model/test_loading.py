"""Loading (impedance.model.loading): each loader's named result, the robot the
RobotModel loaders construct from it, and the pickled robot rebuilt from its
constructor's arguments. The constructor's refusals of bad models are in
test_robot_errors.py, the spec's fields in test_spec.py."""

from __future__ import annotations

import pickle

import numpy as np
import pinocchio as pin
import pytest

from impedance.errors import InvalidInputError, ModelLoadError, UnknownFrameError
from impedance.model import example_robots
from impedance.model.loading import (
    LoadedModel,
    check_structure,
    load_example_robot_data,
    load_spec,
    load_urdf,
)
from impedance.model.robot import RobotModel
from impedance.model.spec import RobotSpec
from impedance.resources import PAPER_URDF, urdf_dir
from tests.support.arm_cases import PANDA_FINGERS, panda, random_state


def test_urdf_result_names_the_bundled_file_and_has_no_posture():
    loaded = load_urdf(urdf_dir() / PAPER_URDF)
    assert isinstance(loaded, LoadedModel)
    assert loaded.name == "planar_2link"
    assert loaded.source == ("urdf", PAPER_URDF, ())  # portable: the file name only
    assert loaded.reference_posture is None
    assert list(loaded.model.names[1:]) == ["joint1", "joint2"]
    # Gravity is the robot's to set, not the loader's: Pinocchio's default.
    np.testing.assert_array_equal(loaded.model.gravity.linear, [0.0, 0.0, -9.81])


def test_urdf_outside_the_package_is_recorded_by_absolute_path(one_link_urdf):
    loaded = load_urdf(str(one_link_urdf))
    assert loaded.source == ("urdf", str(one_link_urdf.resolve()), ())
    assert loaded.name == "one_link"


def test_example_robot_result_drops_the_locked_joints_from_model_and_posture():
    loaded = load_example_robot_data("panda", list(PANDA_FINGERS))
    full = example_robots.load_model("panda")
    assert loaded.source == ("example_robot_data", "panda", PANDA_FINGERS)
    assert loaded.model.nq == full.model.nq - 2 == 7
    assert not set(PANDA_FINGERS) & set(loaded.model.names)
    # The SRDF posture of the kept joints, matched by name, not by position.
    kept = [full.model.idx_qs[full.model.getJointId(j)] for j in loaded.model.names[1:]]
    np.testing.assert_array_equal(loaded.reference_posture, full.q0[kept])
    assert loaded.reference_posture is not None
    assert np.any(loaded.reference_posture != 0.0)  # the SRDF's, not the neutral posture


def test_loaders_hand_out_models_the_caller_owns():
    first = load_example_robot_data("panda")
    first.model.gravity = pin.Motion(np.array([1.0, 2.0, 3.0]), np.zeros(3))
    second = load_example_robot_data("panda")
    assert second.model is not first.model
    np.testing.assert_array_equal(second.model.gravity.linear, [0.0, 0.0, -9.81])


@pytest.mark.parametrize(
    ("locked", "error", "match"),
    [
        ("panda_finger_joint1", InvalidInputError, "expected a list of joint names"),
        (["panda_fnger_joint1"], ModelLoadError, "did you mean 'panda_finger_joint1'"),
    ],
)
def test_bad_locked_joints(locked, error, match):
    with pytest.raises(error, match=match):
        load_example_robot_data("panda", locked)


def test_spec_loads_each_source_and_refuses_a_python_model():
    urdf = load_spec(RobotModel.paper_arm().spec, ())
    assert urdf.source == ("urdf", PAPER_URDF, ())
    robot = panda("pose")
    again = load_spec(robot.spec, robot.spec.locked_joints)
    assert again.source == ("example_robot_data", "panda", PANDA_FINGERS)
    assert again.model == load_example_robot_data("panda", PANDA_FINGERS).model
    spec = RobotSpec(source="model", name="mine", frame="tip", task_axes=("x",), gravity=(0, 0, 0))
    with pytest.raises(ModelLoadError, match="built from a Pinocchio model in Python"):
        load_spec(spec, ())


def test_robot_loaders_construct_from_the_loaders_result():
    """from_example_robot_data is the constructor on load_example_robot_data's
    result: same model (gravity aside), source, label and reference posture."""
    loaded = load_example_robot_data("panda", PANDA_FINGERS)
    robot = panda("pose")
    direct = RobotModel(
        loaded.model,
        "panda_hand_tcp",
        ("x", "y", "z"),
        robot.gravity,
        name=loaded.name,
        source=loaded.source,
        task="pose",
        reference_posture=loaded.reference_posture,
    )
    assert robot.same_robot(direct)
    assert robot.spec == direct.spec
    assert robot.name == direct.name == "panda"
    np.testing.assert_array_equal(robot.reference_posture, direct.reference_posture)
    # A keyword of the caller overrides the loaded label.
    assert RobotModel.paper_arm(name="arm").name == "arm"


def test_check_structure_names_the_nearest_frame():
    model = load_urdf(urdf_dir() / PAPER_URDF).model
    check_structure(model, "tip", "arm")  # passes
    with pytest.raises(UnknownFrameError, match=r"'tp' is not in model 'arm' \(did you mean 'tip'"):
        check_structure(model, "tp", "arm")
    with pytest.raises(ModelLoadError, match="no joints"):
        check_structure(pin.Model(), "universe", "empty")


def test_pickled_pose_robot_is_rebuilt_with_everything_it_was_built_with(rng):
    """A pose task with locked joints, a reference posture and a label of its own
    comes back equal: model, task, limits, posture, spec, and the same numbers."""
    robot = RobotModel.from_example_robot_data(
        "panda",
        "panda_hand_tcp",
        task="pose",
        locked_joints=PANDA_FINGERS,
        max_condition=1e4,
        name="my panda",
        reference_posture=panda("pose").reference_posture + 0.01,
    )
    clone = pickle.loads(pickle.dumps(robot))
    assert clone.same_robot(robot)
    assert (clone.name, clone.max_condition, clone.task, clone.spec) == (
        robot.name,
        robot.max_condition,
        robot.task,
        robot.spec,
    )
    for a, b in [
        (clone.reference_posture, robot.reference_posture),
        (clone.lower_limits, robot.lower_limits),
        (clone.upper_limits, robot.upper_limits),
    ]:
        np.testing.assert_array_equal(a, b)
        assert not a.flags.writeable
    q, dq = random_state(rng, robot)
    for a, b in zip(clone.kinematics(q, dq), robot.kinematics(q, dq), strict=True):
        np.testing.assert_array_equal(a, b)  # same arithmetic, same process
