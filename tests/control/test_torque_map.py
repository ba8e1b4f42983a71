"""The control law of Section 4 as a map from ``u_0`` to joint torque
(impedance.control.torque_map)::

    tau = J^T (M_r u_0 + C_r dr + G_r - f)                                  (*)

evaluated as RNEA at ``ddq* = J^{-1} (u_0 - dJ dq)`` minus ``J^T f``. Checked
against the operational-space form built from RobotModel's terms, the batch
against the single sample, and the singular Jacobian refused.

Tolerances: (*) is a few products of O(1-100) numbers with cond(J) <= 10,
rounding ~1e-14 relative; 1e-10 of the largest term leaves a wide margin.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.torque_map import joint_torque, joint_torque_batch
from impedance.errors import SingularConfigurationError
from tests.support.adaptive_cases import (
    N_STATES,
    controller_for,
    random_gains,
    random_inputs,
    regular_q,
)


def _samples(rng, robot, count=N_STATES):
    """(q, dq, J, drift, u0, f) with a well-conditioned J, from the robot's own kinematics."""
    for _ in range(count):
        q = regular_q(rng, robot)
        dq = rng.uniform(-2.0, 2.0, robot.nq)
        _, _, J, drift, _ = robot.kinematics(q, dq)
        yield q, dq, J, drift, rng.uniform(-5.0, 5.0, robot.task_dim), rng.uniform(-10, 10, 2)


def test_joint_torque_is_the_operational_space_form(rng, any_robot):
    for q, dq, J, drift, u0, f in _samples(rng, any_robot):
        tau = joint_torque(any_robot.rnea, q, dq, J, drift, u0, f)
        terms = any_robot.terms(q, dq)
        ops = any_robot.operational_terms(q, dq)
        parts = [
            terms.J.T @ (ops.M_r @ u0),
            terms.J.T @ (ops.C_r @ terms.dr),
            terms.J.T @ ops.G_r,
            -terms.J.T @ f,
        ]
        expected = np.sum(parts, axis=0)  # tau = J^T (M_r u0 + C_r dr + G_r - f)
        scale = max(np.abs(p).max() for p in parts)
        np.testing.assert_allclose(tau, expected, rtol=0.0, atol=1e-10 * scale)


def test_controller_torque_is_the_operational_space_form(rng, any_robot):
    """What a controller commands is (*) at its law's u_0 and the measured f."""
    ctrl = controller_for(any_robot, random_gains(rng))
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, any_robot, 2)
        out = ctrl.compute(0.0, q, dq, f, ref, state)
        terms = any_robot.terms(q, dq)
        ops = any_robot.operational_terms(q, dq)
        parts = [
            terms.J.T @ (ops.M_r @ out.law.u0),
            terms.J.T @ (ops.C_r @ terms.dr),
            terms.J.T @ ops.G_r,
            -terms.J.T @ f,
        ]
        tau = np.sum(parts, axis=0)
        scale = max(np.abs(p).max() for p in parts)
        np.testing.assert_allclose(out.tau, tau, rtol=0.0, atol=1e-10 * scale)


def test_joint_torque_batch_equals_joint_torque(rng, any_robot):
    samples = list(_samples(rng, any_robot, 6))
    q, dq, J, drift, u0, f = (np.array(column) for column in zip(*samples, strict=True))
    batch = joint_torque_batch(any_robot.rnea, q, dq, J, drift, u0, f)
    assert batch.shape == (6, any_robot.nq)
    for k, sample in enumerate(samples):
        one = joint_torque(any_robot.rnea, *sample)
        # np.linalg.solve over a stack against LAPACK's dgesv directly: ulps apart.
        np.testing.assert_allclose(batch[k], one, rtol=1e-12, atol=1e-12 * np.abs(one).max())


def test_force_enters_as_minus_J_transpose_f(rng, paper_arm):
    """Only the -J^T f term depends on f: the torque is affine in f with slope -J^T."""
    q, dq, J, drift, u0, f = next(_samples(rng, paper_arm, 1))
    without = joint_torque(paper_arm.rnea, q, dq, J, drift, u0, np.zeros(2))
    with_f = joint_torque(paper_arm.rnea, q, dq, J, drift, u0, f)
    np.testing.assert_allclose(with_f - without, -J.T @ f, rtol=0.0, atol=1e-12)


def test_singular_jacobian_is_refused(paper_arm):
    """Exactly singular J (rank one): both forms raise, naming the configuration."""
    q, dq = np.array([0.3, 0.0]), np.zeros(2)
    J = np.array([[1.0, 2.0], [2.0, 4.0]])
    z = np.zeros(2)
    with pytest.raises(SingularConfigurationError, match=r"singular at q = \[0\.3, 0\.0\]"):
        joint_torque(paper_arm.rnea, q, dq, J, z, z, z)
    with pytest.raises(SingularConfigurationError, match="singular"):
        joint_torque_batch(paper_arm.rnea, q[None], dq[None], J[None], z[None], z[None], z[None])
