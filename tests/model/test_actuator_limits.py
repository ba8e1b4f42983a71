"""Actuator limits come from the robot's description: the URDF's effort and
velocity limits, exactly; none when the description declares none; a bad
limit refused naming the robot and the joints."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance import RobotModel, load_scenario
from impedance.errors import ModelLoadError
from impedance.model.actuator_limits import ActuatorLimits
from impedance.resources import PAPER_URDF, urdf_dir

URDF = urdf_dir() / PAPER_URDF


def _model(scenario: str) -> RobotModel:
    return load_scenario(scenario).build().controller.model


@pytest.mark.parametrize(
    ("scenario", "effort", "velocity"),
    [
        ("panda_plane", [87] * 4 + [12] * 3, [2.175] * 4 + [2.61] * 3),
        ("ur5_plane", [150] * 3 + [28] * 3, [3.15] * 3 + [3.2] * 3),
        ("paper", [1000, 1000], [1000, 1000]),
    ],
)
def test_the_urdf_limits_exactly(scenario, effort, velocity):
    """The Panda's seven arm joints (its two finger joints locked away), the
    UR5's six, the paper arm's two: the numbers of their URDFs."""
    robot = _model(scenario)
    np.testing.assert_array_equal(robot.effort_limit, effort)
    np.testing.assert_array_equal(robot.velocity_limit, velocity)
    assert not robot.effort_limit.flags.writeable
    assert robot.actuator_limits.as_dict() == {
        "effort": [float(x) for x in effort],
        "velocity": [float(x) for x in velocity],
    }


def _urdf(tmp_path, effort: str, velocity: str) -> str:
    text = URDF.read_text()
    first = text.index('effort="1000"')
    text = text[:first] + f'effort="{effort}"' + text[first + len('effort="1000"') :]
    text = text.replace('effort="1000"', 'effort="0"')  # the second joint: none
    text = text.replace('velocity="1000"', f'velocity="{velocity}"')
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    return str(path)


def test_a_joint_without_a_limit_is_unlimited_and_a_robot_without_any_has_none(tmp_path):
    mixed = RobotModel.from_urdf(_urdf(tmp_path, "50", "0"), "tip", ["x", "y"])
    np.testing.assert_array_equal(mixed.effort_limit, [50.0, np.inf])
    assert mixed.velocity_limit is None  # no joint declares one
    assert mixed.actuator_limits.as_dict()["effort"] == [50.0, None]
    none = RobotModel.from_urdf(_urdf(tmp_path, "0", "0"), "tip", ["x", "y"])
    assert none.effort_limit is None
    assert none.velocity_limit is None


def test_a_model_built_in_code_declares_none():
    model = pin.Model()
    model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    limits = ActuatorLimits.of(model, "coded")
    assert limits.effort is None
    assert limits.velocity is None


@pytest.mark.parametrize("bad", [-1.0, float("nan")])
def test_a_negative_or_nan_limit_is_refused_naming_the_joint(bad):
    model = pin.buildModelFromUrdf(str(URDF))
    limits = model.effortLimit.copy()
    limits[1] = bad
    model.effortLimit = limits
    with pytest.raises(ModelLoadError, match=r"arm: joints \['joint2'\].*effort limit \[N m\]"):
        ActuatorLimits.of(model, "arm")
