"""Inverse kinematics (impedance.model.inverse_kinematics, through
RobotModel.inverse_kinematics): both elbows, a guess, unreachable points, bad input.

Solutions are checked with the closed-form forward kinematics of
tests/closed_form.py, not with the solver's own; the comparison with the
closed-form inverse kinematics is in test_closed_form.py.
"""

from __future__ import annotations

import numpy as np
import pytest

import tests.support.closed_form as cf
from impedance.errors import InvalidInputError, WorkspaceError
from impedance.model import inverse_kinematics as ik
from impedance.model.robot import RobotModel
from impedance.resources import PAPER_URDF, urdf_dir


def test_invalid_elbow(paper_arm):
    with pytest.raises(InvalidInputError, match="elbow"):
        paper_arm.inverse_kinematics([0.3, 0.3], elbow=0)
    with pytest.raises(InvalidInputError, match="elbow"):
        paper_arm.inverse_kinematics([0.3, 0.3], elbow=True)  # a bool is not +1


@pytest.mark.parametrize("inertia_weighted", [False, True])
def test_redundant_task_resolves_towards_the_rest_posture(inertia_weighted):
    """One task axis (x) on the two-joint arm: one redundant joint. The solution
    reaches x and, among the postures that do, is the one whose null-space step
    towards the rest posture vanishes: ``(I - J⁺J)(rest - q) = 0`` (joint-space
    metric, the default) or ``N (rest - q) = 0`` with the dynamically consistent
    ``N = I - M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹J`` (inertia-weighted); checked here from the
    closed-form J and M, not the solver's own projector. The two metrics give
    different postures (each condition fails for the other's solution)."""
    one_axis = RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", ("x",))
    rest = np.array([0.4, 1.2])
    q = one_axis.inverse_kinematics([0.3], rest=rest, inertia_weighted=inertia_weighted)
    other = one_axis.inverse_kinematics([0.3], rest=rest, inertia_weighted=not inertia_weighted)
    assert cf.fk(q)[0] == pytest.approx(0.3, abs=1e-12)

    def projector(q: np.ndarray, weighted: bool) -> np.ndarray:
        J = cf.J(q)[:1]
        Winv = np.linalg.inv(cf.M(q)) if weighted else np.eye(2)
        return np.eye(2) - Winv @ J.T @ np.linalg.inv(J @ Winv @ J.T) @ J

    np.testing.assert_allclose(projector(q, inertia_weighted) @ (rest - q), 0.0, atol=1e-9)
    assert np.linalg.norm(projector(other, inertia_weighted) @ (rest - other)) > 1e-3
    assert np.linalg.norm(rest - q) > 0.05  # the rest posture itself does not reach x = 0.3
    # From the stretched-out neutral posture (J = 0 there) no step can be taken.
    with pytest.raises(WorkspaceError, match="rest posture"):
        one_axis.inverse_kinematics([0.3])


@pytest.mark.parametrize("r", [[0.7, 0.0], [0.0, -0.61], [0.5, 0.5], [3.0, 4.0]])
def test_unreachable_point(paper_arm, r):
    for elbow in (+1, -1):
        with pytest.raises(WorkspaceError) as info:
            paper_arm.inverse_kinematics(r, elbow=elbow)
        assert "workspace" in str(info.value)


def test_inverse_kinematics_both_elbows(paper_arm, rng):
    for _ in range(10):
        radius = rng.uniform(0.05, 0.58)  # reach: |l1 - l2| = 0 to l1 + l2 = 0.6 m
        phi = rng.uniform(-np.pi, np.pi)
        r = radius * np.array([np.cos(phi), np.sin(phi)])
        up = paper_arm.inverse_kinematics(r, elbow=+1)
        down = paper_arm.inverse_kinematics(r, elbow=-1)
        assert up[1] > 0.0 > down[1]
        # Two different configurations of one point: q2 mirrored.
        assert up[1] == pytest.approx(-down[1], abs=1e-8)
        for q in (up, down):
            assert np.all(np.abs(q) <= np.pi)
            # Checked with the closed-form forward kinematics, not the solver's own.
            np.testing.assert_allclose(cf.fk(q), r, rtol=0, atol=1e-10)


def test_inverse_kinematics_from_a_guess(paper_arm):
    q_true = np.array([0.4, -1.1])
    q = paper_arm.inverse_kinematics(cf.fk(q_true), elbow=-1, q_guess=[0.3, -1.0])
    np.testing.assert_allclose(q, q_true, rtol=0, atol=1e-9)


# ---------------------------------------------------------- the plain functions
def test_seeds_fan_around_the_circle():
    starts = ik.seeds(3, elbow=-1, count=4)
    assert len(starts) == 4
    for k, start in enumerate(starts):
        # every joint but the last at -pi + k pi/2, the last at the elbow's sign
        np.testing.assert_array_equal(start, [-np.pi + k * np.pi / 2] * 2 + [-1.0])


def test_newton_clips_each_step(paper_arm):
    """With max_iter = 1 one damped step is taken: no joint moves by more than
    MAX_JOINT_STEP, however far the target (here the step would be larger)."""
    q0 = np.array([0.2, 1.0])
    target = cf.fk(np.array([2.0, 1.0]))  # 1.8 rad away along joint 1
    q1, miss = ik.newton(
        paper_arm.position_and_jacobian, paper_arm.forward_kinematics, target, q0, 1e-12, 1
    )
    assert np.max(np.abs(q1 - q0)) == pytest.approx(ik.MAX_JOINT_STEP, abs=1e-15)
    np.testing.assert_allclose(miss, np.linalg.norm(target - cf.fk(q1)), rtol=1e-12)


def test_solve_reports_the_closest_miss(paper_arm):
    """An unreachable target gives no solution and the smallest distance that any
    start reached: no closer than 0.1 m for a point 0.7 m from the base of a 0.6 m arm."""
    target = np.array([0.7, 0.0])
    args = (paper_arm.position_and_jacobian, paper_arm.forward_kinematics, target)
    starts = ik.seeds(2, +1)
    q, miss = ik.solve(*args, +1, starts, 1e-12, 100)
    assert q is None
    assert miss >= 0.1 - 1e-12
    assert miss == min(ik.newton(*args, start, 1e-12, 100)[1] for start in starts)
    # A reachable target on the wrong elbow only: no solution either, but a zero miss.
    q_down = np.array([0.3, -1.0])
    q, miss = ik.solve(*args[:2], cf.fk(q_down), +1, [q_down], 1e-12, 100)
    assert q is None
    assert miss <= 1e-12
