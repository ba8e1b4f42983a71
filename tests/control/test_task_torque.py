"""The one torque map, in operational form, against inverse dynamics (RNEA).

Every task's torque is (*) of impedance/control/operational.py,
``τ = Jᵀ (Λ u₀ + μ + p - f) + Nᵀ τ₀``, evaluated by the task strategy the
controller chose (impedance/control/tasks/): for a square, undamped task as
``M J⁻¹ (u₀ - J̇ q̇) + h - Jᵀ f`` (one LU solve, compiled), otherwise with
``M⁻¹`` and a Cholesky solve. The oracle (tests/support/rnea_torque.py) is the
same equation as inverse dynamics at ``q̈* = J̄ (u₀ - J̇ q̇)``, by other
arithmetic (Pinocchio's RNEA, NumPy's solves): the paper's RNEA form for m = n.

Checked on the paper's arm (m = n = 2), the UR5 (pose: m = n = 6; position:
m = 3 < n) and the Panda (position m = 3, pose m = 6, n = 7, the posture
torque in the null space), at seeded random non-singular states; and that an
error planted in the operational form fails the same check (a 1e-8 relative
change of ``h``, a dropped ``J̇ q̇``, an unprojected posture torque).

Tolerance: case 2 of tests/support/tolerance.py, ``evaluated(scale)`` with the
scale of the oracle's terms times the condition number of the system solved
(cond(J), or cond(J M⁻¹ Jᵀ) cond(M): what the solves amplify round-off by).
Measured over 50 states: at most 1.3 % of it on the paper's arm, 0.4 % on the
UR5, 0.1 % on the Panda (also with NumPy's SIMD kernels and numba's host CPU
off). The planted change of ``h`` exceeds it 19 times on the Panda (whose
tolerance carries cond(J M⁻¹ Jᵀ) cond(M)) and 5e4 times on the paper's arm; the
others by far more.
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance.control.tasks.redundant as redundant_module
import impedance.control.tasks.square as square_module
from impedance import RobotModel
from impedance.control.operational import operational_torque, operational_torque_square
from impedance.control.orientation import OrientationImpedance
from impedance.control.posture import PostureTask
from impedance.control.tasks import choose_task, task_options
from impedance.errors import SingularConfigurationError
from tests.support.adaptive_cases import N_STATES, controller_for, random_gains, random_inputs
from tests.support.arm_cases import ROBOTS, UR5_HOME, random_state
from tests.support.rnea_torque import rnea_torque
from tests.support.tolerance import evaluated

ARMS = {"paper": RobotModel.paper_arm, **ROBOTS}
"""The paper's arm and the real arms (tests/support/arm_cases.py), by id."""


def _strategy(robot):
    """The controller's task strategy for ``robot``: a stiff posture task toward a
    random-ish rest (it matters where there is a null space), an orientation
    impedance for a pose."""
    rest = UR5_HOME if robot.name == "ur5" else robot.reference_posture
    posture = PostureTask.create(robot, rest=rest, stiffness=50.0, damping=10.0)
    orientation = None
    if robot.task.is_pose:
        orientation = OrientationImpedance(robot.frame_rotation(rest), 300.0, 40.0)
    return choose_task(robot, task_options(robot, posture, orientation, None)), posture


def _worst_error(rng, robot, count=N_STATES) -> float:
    """The largest ``|τ - τ_oracle| / tolerance`` of the chosen strategy's torque
    over ``count`` random states (u₀ on every task row, a random force)."""
    strategy, posture = _strategy(robot)
    worst = 0.0
    for _ in range(count):
        q, dq = random_state(rng, robot)
        _, _, J, drift, _ = robot.kinematics(q, dq)
        u0 = rng.normal(scale=2.0, size=J.shape[0])
        f = rng.normal(scale=10.0, size=robot.task_dim)
        tau = strategy.task_torque(q, dq, J, drift, u0, f)
        tau0 = posture.torque(q, dq, None, robot.nonlinear_effects(q, dq))
        oracle = rnea_torque(robot, q, dq, u0, f, tau0)
        worst = max(worst, float(np.max(np.abs(tau - oracle.tau))) / evaluated(oracle.scale))
    return worst


@pytest.mark.numerics
@pytest.mark.parametrize("arm", list(ARMS))
def test_the_operational_form_is_inverse_dynamics(rng, arm):
    assert _worst_error(rng, ARMS[arm]()) <= 1.0


PLANTED = {
    "h off by 1e-8": lambda M, h, J, drift, u0, f, *rest: (M, h * (1.0 + 1e-8), J, drift, u0, f),
    "drift dropped": lambda M, h, J, drift, u0, f, *rest: (M, h, J, 0.0 * drift, u0, f),
}
"""Errors planted in the arguments of the operational form (a function of its
inputs, as the square and the redundant task call it)."""


@pytest.mark.numerics
@pytest.mark.parametrize("planted", list(PLANTED))
@pytest.mark.parametrize("arm", ["paper", "ur5-pose", "panda-position"])
def test_a_planted_error_fails_the_oracle_check(rng, monkeypatch, arm, planted):
    """The check above fails when the operational form is wrong: an error planted
    in the function the arm's strategy calls (the square form for the paper's
    arm and the UR5's pose, the general form for the Panda)."""
    robot = ARMS[arm]()
    square = robot.task_rows == robot.nq
    module = square_module if square else redundant_module
    name = "operational_torque_square" if square else "operational_torque"
    original = getattr(module, name)
    change = PLANTED[planted]

    def wrong(*args):
        return original(*change(*args), *args[6:])

    assert _worst_error(np.random.default_rng(1), robot, 2) <= 1.0
    monkeypatch.setattr(module, name, wrong)
    assert _worst_error(np.random.default_rng(1), robot, 2) > 1.0


@pytest.mark.numerics
def test_an_unprojected_posture_torque_fails_the_oracle_check(rng, monkeypatch):
    """The Panda's posture torque added to the task torque as it is, not through
    ``Nᵀ``: the oracle's null-space term catches it."""
    robot = ARMS["panda-position"]()

    def unprojected(Minv, h, J, drift, u0, f, tau0, damping):
        return operational_torque(Minv, h, J, drift, u0, f, None, damping) + tau0

    monkeypatch.setattr(redundant_module, "operational_torque", unprojected)
    assert _worst_error(rng, robot, 2) > 1.0


@pytest.mark.numerics
@pytest.mark.parametrize("arm", ["paper", "ur5-pose"])
def test_the_square_form_is_the_general_form(rng, arm):
    """m = n: operational_torque_square (M, one LU solve) and operational_torque
    (M⁻¹, one Cholesky solve) evaluate the same (*)."""
    robot = ARMS[arm]()
    for _ in range(N_STATES):
        q, dq = random_state(rng, robot)
        _, _, J, drift, _ = robot.kinematics(q, dq)
        u0, f = rng.normal(size=robot.nq), rng.normal(scale=5.0, size=robot.task_dim)
        h = robot.nonlinear_effects(q, dq)
        square = operational_torque_square(robot.mass_matrix(q), h, J, drift, u0, f)
        general = operational_torque(robot.inverse_mass_matrix(q), h, J, drift, u0, f, None, 0.0)
        oracle = rnea_torque(robot, q, dq, u0, f)
        scale = oracle.scale * np.linalg.cond(robot.mass_matrix(q))  # M⁻¹ and Λ⁻¹ in the second
        np.testing.assert_allclose(square, general, rtol=0.0, atol=evaluated(scale))


@pytest.mark.parametrize("arm", ["paper", "ur5-pose"])
def test_k_torques_at_one_state_are_the_single_ones(rng, arm):
    """The square form's k rows share one LU factorisation and are, row by row,
    the single-row arithmetic: equal bit for bit (case 1)."""
    robot = ARMS[arm]()
    q, dq = random_state(rng, robot)
    _, _, J, drift, _ = robot.kinematics(q, dq)
    M, h = robot.mass_matrix(q), robot.nonlinear_effects(q, dq)
    u0, f = rng.normal(size=(4, robot.nq)), rng.normal(size=robot.task_dim)
    rows = operational_torque_square(M, h, J, drift, u0, f)
    assert rows.shape == (4, robot.nq)
    for u, row in zip(u0, rows, strict=True):
        np.testing.assert_array_equal(row, operational_torque_square(M, h, J, drift, u, f))


def test_force_enters_as_minus_J_transpose_f(rng, paper_arm):
    """Only the -Jᵀ f term depends on f: the torque is affine in f with slope -Jᵀ."""
    q, dq = random_state(rng, paper_arm)
    _, _, J, drift, _ = paper_arm.kinematics(q, dq)
    M, h, u0, f = (
        paper_arm.mass_matrix(q),
        paper_arm.nonlinear_effects(q, dq),
        *rng.normal(size=(2, 2)),
    )
    without = operational_torque_square(M, h, J, drift, u0, np.zeros(2))
    with_f = operational_torque_square(M, h, J, drift, u0, f)
    np.testing.assert_allclose(
        with_f - without, -J.T @ f, rtol=0.0, atol=evaluated(np.abs(J).max() * 10)
    )


def test_controller_torque_is_the_operational_space_form(rng, any_robot):
    """What a controller commands is (*) at its law's u_0 and the measured f,
    with (*) built from RobotModel's operational-space terms (eq. 3)."""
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


def test_singular_jacobian_is_refused():
    """An exactly singular J (rank one): the square form raises instead of
    dividing by a zero pivot."""
    M, z = np.eye(2), np.zeros(2)
    J = np.array([[1.0, 2.0], [2.0, 4.0]])
    with pytest.raises(SingularConfigurationError, match="the task Jacobian is singular"):
        operational_torque_square(M, z, J, z, z, z)
    with pytest.raises(SingularConfigurationError, match="singular"):
        operational_torque_square(M, z, J, z, np.zeros((3, 2)), z)
