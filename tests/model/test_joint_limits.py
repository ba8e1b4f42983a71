"""Joint limits (impedance.model.joint_limits): read-only copies of the model's
limits, a lower limit above the upper one refused, and the joints a posture puts
outside named with their limits."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance.errors import InvalidInputError, ModelLoadError
from impedance.model.joint_limits import JointLimits
from impedance.resources import PAPER_URDF, urdf_dir


def _model() -> pin.Model:
    model = pin.buildModelFromUrdf(str(urdf_dir() / PAPER_URDF))
    model.lowerPositionLimit = np.array([-1.0, -2.0])
    model.upperPositionLimit = np.array([1.0, 2.0])
    return model


def test_limits_are_read_only_copies_with_the_joint_names():
    model = _model()
    limits = JointLimits.of(model, "arm")
    assert limits.names == ("joint1", "joint2")
    np.testing.assert_array_equal(limits.lower, [-1.0, -2.0])
    np.testing.assert_array_equal(limits.upper, [1.0, 2.0])
    assert not limits.lower.flags.writeable
    assert not limits.upper.flags.writeable
    model.lowerPositionLimit = np.array([-5.0, -5.0])
    np.testing.assert_array_equal(limits.lower, [-1.0, -2.0])  # a copy


def test_lower_above_upper_is_refused_naming_the_joint():
    model = _model()
    model.lowerPositionLimit = np.array([-1.0, 3.0])
    with pytest.raises(ModelLoadError, match=r"arm: joints \['joint2'\] have a lower position"):
        JointLimits.of(model, "arm")


def test_violations_name_each_joint_outside_and_its_limit():
    limits = JointLimits.of(_model(), "arm")
    assert limits.violations([0.0, 0.0]) == []
    assert limits.violations([1.0, -2.0]) == []  # the limits themselves are inside
    assert limits.violations([1.5, -2.5]) == [
        "joint1 = 1.5 rad > upper limit 1",
        "joint2 = -2.5 rad < lower limit -2",
    ]
    q = np.array([0.5, 0.5])
    assert limits.check(q, "q [rad]", "arm") is q
    with pytest.raises(
        InvalidInputError, match=r"arm: q0 \[rad\] is outside the joint limits: joint2"
    ):
        limits.check(np.array([0.0, 2.5]), "q0 [rad]", "arm")
