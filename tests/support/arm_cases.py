"""Shared cases of the real-arm tests: the Panda (fingers locked) and the UR5 from
example-robot-data, seeded random non-singular postures within their limits, and
finite-difference oracles of the kinematics and dynamics written from their
definitions (forward kinematics, the inertia matrix, the potential energy), not
from Pinocchio's derivative algorithms.

Not a test module: import it as ``from tests.support.arm_cases import ...``.
"""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin

from impedance.model.robot import RobotModel

PANDA_FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
GRAVITY = (0.0, 0.0, -9.81)
MIN_SIGMA = 0.1
"""Random postures have a smallest singular value of J of at least this [m/rad]."""
UR5_HOME = np.array([0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
"""The UR5's home posture [rad] (its neutral q = 0 is singular)."""


@functools.cache
def panda(task: str = "position") -> RobotModel:
    """The Panda, fingers locked, task frame ``panda_hand_tcp``; a position task
    (m = 3, n = 7) or a pose task (m = 6)."""
    return RobotModel.from_example_robot_data(
        "panda", "panda_hand_tcp", ("x", "y", "z"), GRAVITY, locked_joints=PANDA_FINGERS, task=task
    )


@functools.cache
def ur5(task: str = "pose") -> RobotModel:
    """The UR5, task frame ``tool0``; a pose task by default (m = n = 6)."""
    return RobotModel.from_example_robot_data("ur5", "tool0", ("x", "y", "z"), GRAVITY, task=task)


ROBOTS = {
    "panda-position": lambda: panda("position"),
    "panda-pose": lambda: panda("pose"),
    "ur5-pose": lambda: ur5("pose"),
    "ur5-position": lambda: ur5("position"),
}
"""The arms of the parametrised tests, by id."""


def random_posture(rng: np.random.Generator, robot: RobotModel) -> np.ndarray:
    """A posture [rad] within the joint limits (no nearer than 0.1 rad to them,
    and within +-pi of the reference posture) whose task Jacobian has a smallest
    singular value of at least :data:`MIN_SIGMA`."""
    lower = np.maximum(robot.lower_limits + 0.1, robot.reference_posture - np.pi)
    upper = np.minimum(robot.upper_limits - 0.1, robot.reference_posture + np.pi)
    if robot.name == "ur5":  # about the home posture, not the singular neutral one
        lower, upper = UR5_HOME - 1.2, UR5_HOME + 1.2
    for _ in range(1000):
        q = rng.uniform(lower, upper)
        if np.linalg.svd(robot.jacobian(q), compute_uv=False)[-1] >= MIN_SIGMA:
            return q
    raise AssertionError(f"no non-singular posture of {robot.name} found")


def random_state(rng: np.random.Generator, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """A random non-singular posture and a joint velocity of up to 1 rad/s per joint."""
    return random_posture(rng, robot), rng.uniform(-1.0, 1.0, robot.nq)


# ------------------------------------------------------------ oracles
H = 1e-6
"""Central-difference step [rad]: truncation ~H^2 |f'''|, rounding ~1e-16 |f| / H,
both about 1e-10 of the quantities here."""


def _frame(robot: RobotModel, q: np.ndarray) -> pin.SE3:
    model = robot.pin_model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return data.oMf[model.getFrameId(robot.frame)]


def fd_jacobian(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    """The task Jacobian by central differences of the forward kinematics: the
    translation rows of the frame's origin and, for a pose, the world angular
    velocity ``log3(R(q + h e_i) R(q)ᵀ) / h`` (central)."""
    rows = []
    R = _frame(robot, q).rotation
    for i in range(robot.nq):
        step = np.zeros(robot.nq)
        step[i] = H
        plus, minus = _frame(robot, q + step), _frame(robot, q - step)
        linear = (plus.translation - minus.translation) / (2 * H)
        column = [linear[[{"x": 0, "y": 1, "z": 2}[a] for a in robot.task_axes]]]
        if robot.task.is_pose:
            column.append(
                (pin.log3(plus.rotation @ R.T) - pin.log3(minus.rotation @ R.T)) / (2 * H)
            )
        rows.append(np.concatenate(column))
    return np.array(rows).T


def fd_drift(robot: RobotModel, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """``J̇ q̇`` as ``d/ds J(q + s q̇) q̇`` by central differences of the (analytic) J."""
    return (robot.jacobian(q + H * dq) - robot.jacobian(q - H * dq)) @ dq / (2 * H)


def mass_matrix(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    return robot.terms(q, np.zeros(robot.nq)).M


def fd_coriolis(robot: RobotModel, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """``C(q, q̇) q̇`` from the Christoffel symbols of M, by central differences:
    ``C q̇ = Ṁ q̇ - ½ ∂(q̇ᵀ M q̇)/∂q`` with ``Ṁ = d/ds M(q + s q̇)``."""
    dM = (mass_matrix(robot, q + H * dq) - mass_matrix(robot, q - H * dq)) / (2 * H)
    grad = np.empty(robot.nq)
    for i in range(robot.nq):
        step = np.zeros(robot.nq)
        step[i] = H
        plus = dq @ mass_matrix(robot, q + step) @ dq
        minus = dq @ mass_matrix(robot, q - step) @ dq
        grad[i] = (plus - minus) / (2 * H)
    return dM @ dq - 0.5 * grad


def fd_gravity(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    """``G = ∂V/∂q`` by central differences of the potential energy."""
    out = np.empty(robot.nq)
    for i in range(robot.nq):
        step = np.zeros(robot.nq)
        step[i] = H
        out[i] = (robot.potential_energy(q + step) - robot.potential_energy(q - step)) / (2 * H)
    return out
