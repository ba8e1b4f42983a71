"""The orientation error of a pose task (impedance.model.orientation):
``e_R = log3(R_d Rᵀ)``, world axes.

* zero at the target;
* the right sign: a frame turned by a small angle θ about a world axis a from
  its target has ``e_R = -θ a`` (the rotation back), and turning it along
  ``e_R`` reduces the error;
* continuous where a quaternion-based error jumps: along a path across the
  quaternion's sign flip (the frame's rotation angle crossing pi) the error is
  the smooth, linear function of the path it should be;
* correct at ``pi - 1e-6``: magnitude and axis to 1e-9.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance.errors import InvalidInputError
from impedance.model.orientation import (
    check_rotation,
    orientation_error,
    orientation_error_batch,
    rotation_from_rpy,
    rpy_from_rotation,
)

AXES = np.eye(3)


def _random_rotation(rng) -> np.ndarray:
    return pin.exp3(rng.uniform(-np.pi, np.pi) * _unit(rng.normal(size=3)))


def _unit(v):
    return v / np.linalg.norm(v)


def test_zero_at_the_target(rng):
    for _ in range(20):
        R = _random_rotation(rng)
        np.testing.assert_allclose(orientation_error(R, R), 0.0, atol=1e-15)


@pytest.mark.parametrize("axis", [0, 1, 2], ids=["x", "y", "z"])
@pytest.mark.parametrize("theta", [1e-3, -1e-3, 0.2])
def test_sign_of_a_small_rotation_about_each_axis(rng, axis, theta):
    """R = exp(θ a) R_d (turned by θ about world axis a): e_R = -θ a exactly (log3 of
    exp(-θ a)), and a step of the frame along e_R reduces |e_R|."""
    a = AXES[axis]
    for _ in range(5):
        R_d = _random_rotation(rng)
        R = pin.exp3(theta * a) @ R_d
        e = orientation_error(R_d, R)
        np.testing.assert_allclose(e, -theta * a, rtol=0, atol=1e-14)
        turned = pin.exp3(0.1 * e) @ R  # the frame's angular velocity along e for 0.1 s
        assert np.linalg.norm(orientation_error(R_d, turned)) < np.linalg.norm(e)


def test_continuous_through_the_quaternion_sign_flip():
    """The frame turns about z from 179 deg to 181 deg (its quaternion, taken with
    w >= 0, flips sign at 180 deg), the target sits at 179.5 deg. The error is
    (179.5 deg - angle) z all along: linear, no jump. A quaternion-difference error
    (the vector part of q_d q*, with q from each matrix) flips there: the test
    covers the case that breaks such an error."""
    angles = np.radians(np.linspace(179.0, 181.0, 401))
    target = np.radians(179.5)
    R_d = pin.exp3(target * AXES[2])
    errors = np.array([orientation_error(R_d, pin.exp3(a * AXES[2])) for a in angles])
    np.testing.assert_allclose(errors[:, :2], 0.0, atol=1e-12)
    np.testing.assert_allclose(errors[:, 2], target - angles, rtol=0, atol=1e-12)
    assert np.max(np.abs(np.diff(errors[:, 2]))) < 2 * np.radians(2.0 / 400)

    def quaternion(R):
        q = pin.Quaternion(R)
        return -q.coeffs() if q.w < 0 else q.coeffs()  # (x, y, z, w), w >= 0

    qs = np.array([quaternion(pin.exp3(a * AXES[2])) for a in angles])
    assert np.max(np.abs(np.diff(qs[:, 2]))) > 1.0  # the quaternion's z flips sign
    qd = quaternion(R_d)
    naive = qd[3] * qs[:, :3] - qs[:, 3:4] * qd[:3] - np.cross(qd[:3], qs[:, :3])
    # ... and so does a quaternion error: it jumps (100 x its step elsewhere) and past the
    # flip points away from the target (the wrong sign), where log3's does not.
    steps = np.abs(np.diff(naive[:, 2]))
    assert steps.max() > 100 * np.median(steps)
    assert np.any(np.sign(naive[:, 2]) != np.sign(errors[:, 2]))


def test_correct_near_pi(rng):
    """R_d Rᵀ a rotation by pi - 1e-6 about a random axis: |e_R| = pi - 1e-6 and its
    axis to 1e-9 (the symmetric part of R_d Rᵀ gives the axis there)."""
    for _ in range(20):
        axis = _unit(rng.normal(size=3))
        R = _random_rotation(rng)
        R_d = pin.exp3((np.pi - 1e-6) * axis) @ R
        e = orientation_error(R_d, R)
        np.testing.assert_allclose(e, (np.pi - 1e-6) * axis, rtol=0, atol=1e-9)


def test_batch_is_sample_by_sample(rng):
    R_d = _random_rotation(rng)
    Rs = np.array([_random_rotation(rng) for _ in range(6)])
    batch = orientation_error_batch(R_d, Rs)
    for R, e in zip(Rs, batch, strict=True):
        np.testing.assert_array_equal(e, orientation_error(R_d, R))


def test_rpy_round_trip_and_convention(rng):
    """rotation_from_rpy is Rz(yaw) Ry(pitch) Rx(roll) (fixed world axes)."""
    rpy = np.array([0.3, -0.4, 1.1])
    R = rotation_from_rpy(rpy)
    expected = pin.exp3(rpy[2] * AXES[2]) @ pin.exp3(rpy[1] * AXES[1]) @ pin.exp3(rpy[0] * AXES[0])
    np.testing.assert_allclose(R, expected, atol=1e-15)
    np.testing.assert_allclose(rpy_from_rotation(R), rpy, atol=1e-14)


@pytest.mark.parametrize(
    "bad",
    [np.eye(2), np.diag([1.0, 1.0, -1.0]), 2.0 * np.eye(3), "eye", np.full((3, 3), np.nan)],
    ids=["2x2", "reflection", "scaled", "string", "nan"],
)
def test_check_rotation_refuses_what_is_not_a_rotation(bad):
    with pytest.raises(InvalidInputError, match="target"):
        check_rotation(bad, "target")
    assert check_rotation(np.eye(3)).shape == (3, 3)
