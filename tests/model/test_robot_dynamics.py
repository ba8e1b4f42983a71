"""The terms RobotModel returns satisfy the identities of rigid-body dynamics.

Every identity is checked against an independent computation (finite
differences of another RobotModel output, or a different Pinocchio algorithm),
on both robots, at several seeded random states.

Finite differences are central, ``(f(x + h d) - f(x - h d)) / 2h``. Their error
is bounded by the truncation ``h^2/6 |f'''|`` plus the rounding of the two
evaluations, ``~4 eps |f| / h`` (each value computed to a few ulps). With
``h = 1e-5`` and ``|f|, |f'''| <= 1`` that is ``~2e-11 + ~1e-10``;
:func:`fd_tolerance` computes the bound from the actual scales and multiplies it
by a safety factor of 10, which still leaves errors of any real modelling
mistake (>= 1e-4 relative) many orders of magnitude above the tolerance.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from impedance.model.robot import RobotModel

pytestmark = (
    pytest.mark.numerics
)  # case 2 of tests/support/tolerance.py: each identity by another algorithm

EPS = np.finfo(float).eps
H = 1e-5
"""Central-difference step [rad] (near the optimum (eps)^(1/3) ~ 6e-6 for unit scales)."""
N_STATES = 6
"""Random states per robot and identity."""
DQ_MAX = 2.0
"""Joint velocities are drawn uniformly in [-DQ_MAX, DQ_MAX] rad/s."""
MAX_CONDITION = 100.0
"""Largest cond(J) accepted for the operational-space checks."""


def fd_tolerance(h: float, f_max: float, d3_max: float, safety: float = 10.0) -> float:
    """Error bound of a central difference: truncation ``h^2/6 |f'''|`` plus rounding
    ``4 eps |f| / h``, times ``safety``."""
    return safety * (h * h / 6.0 * d3_max + 4.0 * EPS * f_max / h)


def central_diff(f: Callable[[np.ndarray], np.ndarray], x: np.ndarray, d: np.ndarray, h: float):
    """Directional derivative of ``f`` at ``x`` along ``d`` (central difference)."""
    return (np.asarray(f(x + h * d)) - np.asarray(f(x - h * d))) / (2.0 * h)


def reach(robot: RobotModel) -> float:
    """Distance from the base to the tip with the arm stretched out (q = 0): a bound on
    |r| and on every derivative of r along a unit joint direction, for both robots
    (their bases lie on the task plane's origin)."""
    return float(np.linalg.norm(robot.forward_kinematics(np.zeros(robot.nq))))


def random_state(rng: np.random.Generator, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Any configuration (singular ones included) and a velocity."""
    return rng.uniform(-np.pi, np.pi, robot.nq), rng.uniform(-DQ_MAX, DQ_MAX, robot.nq)


def regular_state(rng: np.random.Generator, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """A state away from the singularities q2 = 0, pi (either elbow), cond(J) < 100."""
    while True:
        q = np.array([rng.uniform(-np.pi, np.pi), rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 2.8)])
        if robot.condition_number(q) < MAX_CONDITION:
            return q, rng.uniform(-DQ_MAX, DQ_MAX, robot.nq)


def christoffel_from_fd(robot: RobotModel, q: np.ndarray, dq: np.ndarray, h: float) -> np.ndarray:
    """``c_ij = sum_k 0.5 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) dq_k`` with ``dM/dq_k``
    by central differences of ``RobotModel.terms(...).M``."""
    n = robot.nq
    zero = np.zeros(n)
    dM = [central_diff(lambda x: robot.terms(x, zero).M, q, e, h) for e in np.eye(n)]
    C = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            C[i, j] = sum(0.5 * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) * dq[k] for k in range(n))
    return C


def operational_inertia_rate(robot: RobotModel, q, dq, condition: float) -> np.ndarray:
    """``dM_r = d/dt M_r(q + t dq)`` (M_r depends on q only), by a central difference
    of step ``H / cond(J)``: M_r ~ 1/sigma_min(J)^2, its derivatives grow with cond(J)."""
    h = H / condition
    return central_diff(lambda x: robot.operational_terms(x, dq).M_r, q, dq, h)


# --------------------------------------------------------------------- kinematics
def test_jacobian_is_derivative_of_forward_kinematics(any_robot, rng):
    L = reach(any_robot)
    # |r| <= L and |d^3 r / dq_k^3| <= L: see reach().
    tol = fd_tolerance(H, L, L)
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        J_fd = np.column_stack(
            [central_diff(any_robot.forward_kinematics, q, e, H) for e in np.eye(any_robot.nq)]
        )
        np.testing.assert_allclose(terms.J, J_fd, rtol=0, atol=tol)
        np.testing.assert_allclose(any_robot.jacobian(q), J_fd, rtol=0, atol=tol)
        # r and dr: the tip position and its time derivative along dq.
        np.testing.assert_allclose(terms.r, any_robot.forward_kinematics(q), rtol=0, atol=1e-15)
        s = np.abs(dq).sum()
        dr_fd = central_diff(any_robot.forward_kinematics, q, dq, H)
        np.testing.assert_allclose(terms.dr, dr_fd, rtol=0, atol=fd_tolerance(H, L, L * s**3))


def test_jacobian_time_variation_is_derivative_of_jacobian(any_robot, rng):
    L = reach(any_robot)
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        # d/dt J(q + t dq) at t = 0. Along dq each derivative gains a factor |dq|_1:
        # |J| <= L, |d^3 J/dt^3| <= L |dq|_1^3.
        s = np.abs(dq).sum()
        dJ_fd = central_diff(any_robot.jacobian, q, dq, H)
        np.testing.assert_allclose(terms.dJ, dJ_fd, rtol=0, atol=fd_tolerance(H, L, L * s**3))


def test_kinematics_agrees_with_terms(any_robot, rng):
    """kinematics() (the controller's fast path) returns r, J dq, J, dJ dq and
    the frame's rotation."""
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        r, dr, J, drift, R = any_robot.kinematics(q, dq)
        np.testing.assert_allclose(R, any_robot.frame_rotation(q), rtol=0, atol=1e-15)
        # Same quantities from different Pinocchio algorithms: agreement to rounding.
        np.testing.assert_allclose(r, terms.r, rtol=0, atol=1e-14)
        np.testing.assert_allclose(J, terms.J, rtol=0, atol=1e-14)
        np.testing.assert_allclose(dr, terms.dr, rtol=0, atol=1e-13)
        np.testing.assert_allclose(drift, terms.dJ @ dq, rtol=0, atol=1e-13)


def test_one_joint_robot_has_matrix_jacobians(one_link_urdf, rng):
    """Pinocchio's bindings return a 6 x 1 Jacobian as a vector; the model keeps
    J (1, 1), and J, dJ, dr agree with the closed form of a 0.3 m link."""
    robot = RobotModel.from_urdf(one_link_urdf, "tip", ("y",))
    q, dq = rng.uniform(-np.pi, np.pi, 1), rng.uniform(-DQ_MAX, DQ_MAX, 1)
    J_closed = np.array([[0.3 * np.cos(q[0])]])  # y = 0.3 sin q
    dJ_closed = np.array([[-0.3 * np.sin(q[0]) * dq[0]]])
    terms = robot.terms(q, dq)
    r, dr, J, drift, _ = robot.kinematics(q, dq)
    for value in (terms.J, J, robot.jacobian(q), robot.position_and_jacobian(q)[1]):
        np.testing.assert_allclose(value, J_closed, rtol=0, atol=1e-15)
    np.testing.assert_allclose(terms.dJ, dJ_closed, rtol=0, atol=1e-15)
    np.testing.assert_allclose(drift, dJ_closed @ dq, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r, 0.3 * np.sin(q), rtol=0, atol=1e-15)
    np.testing.assert_allclose(dr, J_closed @ dq, rtol=0, atol=1e-15)
    assert dr.shape == terms.dr.shape == (1,)


def test_kinematics_batch_is_kinematics_at_every_sample(any_robot, rng):
    states = [random_state(rng, any_robot) for _ in range(N_STATES)]
    q, dq = (np.array(column) for column in zip(*states, strict=True))
    batch = any_robot.kinematics_batch(q, dq)
    for k in range(N_STATES):
        for got, want in zip(batch, any_robot.kinematics(q[k], dq[k]), strict=True):
            np.testing.assert_array_equal(got[k], want)


# ----------------------------------------------------------------------- dynamics
def test_inertia_matrix_symmetric_positive_definite(any_robot, rng):
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        M = any_robot.terms(q, dq).M
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M)[0] > 0.0
        # 0.5 dq^T M dq is the kinetic energy Pinocchio computes by another algorithm.
        assert any_robot.kinetic_energy(q, dq) == pytest.approx(0.5 * dq @ M @ dq, rel=1e-13)


def test_coriolis_matrix_is_christoffel_form(any_robot, rng):
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        m = np.abs(terms.M).max()
        # Each dM/dq_k: |M| <= m and, for a two-link arm (M = A + B cos q2 + ...,
        # |B| <= |A|), |d^3 M / dq_k^3| <= m. c_ij sums 3 such terms times |dq_k|.
        tol = 1.5 * np.abs(dq).sum() * fd_tolerance(H, m, m)
        C_fd = christoffel_from_fd(any_robot, q, dq, H)
        np.testing.assert_allclose(terms.C, C_fd, rtol=0, atol=tol)


def test_dm_minus_2c_is_skew_symmetric(any_robot, rng):
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        m = np.abs(terms.M).max()
        s = np.abs(dq).sum()
        # dM = dM/dq . dq = d/dt M(q + t dq): |M| <= m, |d^3/dt^3 M| <= m s^3.
        tol = 2.0 * fd_tolerance(H, m, m * s**3)
        dM = central_diff(lambda x, dq=dq: any_robot.terms(x, dq).M, q, dq, H)
        N = dM - 2.0 * terms.C
        np.testing.assert_allclose(N + N.T, 0.0, rtol=0, atol=tol)
        # Not vacuous: at a generic state dM and C are far from zero.
        assert np.abs(dM).max() > 1e4 * tol


def test_rnea_is_m_ddq_plus_c_dq_plus_g(any_robot, rng):
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        # RNEA at zero acceleration: C dq + G (different algorithm, so agreement to
        # rounding, ~1e-16 times the torque scale ~0.5 N m).
        tau0 = any_robot.inverse_dynamics(q, dq, np.zeros(any_robot.nq))
        np.testing.assert_allclose(tau0, terms.C @ dq + terms.G, rtol=0, atol=1e-14)
        np.testing.assert_allclose(
            any_robot.inverse_dynamics(q, np.zeros(any_robot.nq), np.zeros(any_robot.nq)),
            terms.G,
            rtol=0,
            atol=1e-14,
        )
        ddq = rng.uniform(-5.0, 5.0, any_robot.nq)
        tau = any_robot.inverse_dynamics(q, dq, ddq)
        np.testing.assert_allclose(tau, terms.M @ ddq + terms.C @ dq + terms.G, rtol=0, atol=1e-13)


def test_forward_dynamics_solves_equation_of_motion(any_robot, rng):
    """ABA with a task-space force f: M ddq + C dq + G = tau + J^T f (eq. 1)."""
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        terms = any_robot.terms(q, dq)
        tau = rng.normal(scale=0.5, size=any_robot.nq)
        f = rng.normal(scale=2.0, size=any_robot.task_dim)
        ddq = any_robot.forward_dynamics(q, dq, tau, f)
        lhs = terms.M @ ddq + terms.C @ dq + terms.G
        np.testing.assert_allclose(lhs, tau + terms.J.T @ f, rtol=0, atol=1e-13)
        ddq0 = any_robot.forward_dynamics(q, dq, tau)
        np.testing.assert_allclose(any_robot.inverse_dynamics(q, dq, ddq0), tau, atol=1e-13)


def test_gravity_is_gradient_of_potential_energy(any_robot, rng):
    L = reach(any_robot)
    total_mass = sum(inertia.mass for inertia in any_robot.pin_model.inertias[1:])
    g = float(np.linalg.norm(any_robot.gravity))
    # |V| <= m g L (the potential is zero at the base height) and so are its
    # derivatives along a unit joint direction.
    vmax = total_mass * g * L
    tol = fd_tolerance(H, vmax, vmax)
    for _ in range(N_STATES):
        q, dq = random_state(rng, any_robot)
        G = any_robot.terms(q, dq).G
        G_fd = np.array(
            [central_diff(any_robot.potential_energy, q, e, H) for e in np.eye(any_robot.nq)]
        )
        np.testing.assert_allclose(G, G_fd, rtol=0, atol=tol)
        assert np.abs(G).max() > 1e6 * tol


# ---------------------------------------------------------- along a simulated motion
def _simulate(robot: RobotModel, q0, dq0, t_end: float, tau, **options):
    def rhs(t, y):
        q, dq = y[: robot.nq], y[robot.nq :]
        return np.r_[dq, robot.forward_dynamics(q, dq, tau(t, q))]

    sol = solve_ivp(rhs, (0.0, t_end), np.r_[q0, dq0], method="DOP853", **options)
    assert sol.success, sol.message
    return sol


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_tip_acceleration_along_simulated_motion(any_robot, rng):
    """ddr = J ddq + dJ dq, against the second time derivative of fk(q(t))."""
    robot = any_robot
    n = robot.nq
    rtol = atol = 1e-12
    h = 1e-3  # time step of the difference stencil [s]
    for _ in range(2):
        q0, dq0 = random_state(rng, robot)
        m = np.abs(robot.terms(q0, dq0).M).max()

        # Gravity compensation plus a smooth torque, ~1 rad/s^2 on either robot.
        def tau(t, q, m=m):
            return robot.terms(q, np.zeros(n)).G + m * np.array([np.sin(1.3 * t), np.cos(0.7 * t)])

        sol = _simulate(robot, q0, dq0, 1.0, tau, rtol=rtol, atol=atol, dense_output=True)

        def fk(t, sol=sol):
            return robot.forward_kinematics(sol.sol(t)[:n])

        # 5-point second derivative: truncation h^4/90 |r^(6)| ~ 1e-14 |omega|^6 L ~ 5e-12
        # (|omega| ~ 3 rad/s, L <= 0.6 m). The dense output's error, ~atol + rtol |q| ~ 5e-12
        # rad times |dr/dq| <= L, is amplified at most by (1 + 16 + 30 + 16 + 1)/12/h^2 ~ 5e6:
        # ~1.6e-5 m/s^2 in the worst case, ~5e-8 observed.
        tol = 64.0 / 12.0 / h**2 * reach(robot) * (atol + rtol * np.abs(sol.y[:n]).max())
        drift_seen = 0.0
        for t in np.linspace(0.1, 0.9, 9):
            y = sol.sol(t)
            q, dq = y[:n], y[n:]
            terms = robot.terms(q, dq)
            ddq = robot.forward_dynamics(q, dq, tau(t, q))
            ddr = terms.J @ ddq + terms.dJ @ dq
            ddr_fd = (
                -fk(t + 2 * h) + 16 * fk(t + h) - 30 * fk(t) + 16 * fk(t - h) - fk(t - 2 * h)
            ) / (12 * h * h)
            np.testing.assert_allclose(ddr, ddr_fd, rtol=0, atol=tol)
            drift_seen = max(drift_seen, float(np.abs(terms.dJ @ dq).max()))
        # The dJ dq term is large against the tolerance: leaving it out would fail.
        assert drift_seen > 1e3 * tol


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_energy_conserved_without_torque(any_robot, rng):
    robot = any_robot
    n = robot.nq
    rtol, atol = 1e-10, 1e-12
    zero = np.zeros(n)
    for _ in range(2):
        q0, dq0 = random_state(rng, robot)
        sol = _simulate(robot, q0, dq0, 5.0, lambda t, q: zero, rtol=rtol, atol=atol)
        energy = np.array(
            [robot.kinetic_energy(y[:n], y[n:]) + robot.potential_energy(y[:n]) for y in sol.y.T]
        )
        kinetic = np.array([robot.kinetic_energy(y[:n], y[n:]) for y in sol.y.T])
        # Tolerance: the local errors DOP853 admits per step, atol + rtol |y_i| per state
        # component, weighted by the energy's sensitivity |dE/dy_i| (dE/dq = G + C^T dq,
        # dE/ddq = M dq), summed over the steps (linear accumulation), times 10.
        bound = 0.0
        for y in sol.y.T[:-1]:
            terms = robot.terms(y[:n], y[n:])
            grad = np.r_[terms.G + terms.C.T @ y[n:], terms.M @ y[n:]]
            bound += np.abs(grad) @ (atol + rtol * np.abs(y))
        tol = 10.0 * bound  # ~2e-8 to 4e-8 J (arm), ~1e-6 J (pendulum)
        assert np.abs(energy - energy[0]).max() <= tol  # observed <= 4e-11 J
        # Not vacuous: energy moves between kinetic and potential by far more than tol.
        assert np.ptp(kinetic) > 1e4 * tol


# ------------------------------------------------------------- operational space
def test_operational_inertia_symmetric_positive_definite(any_robot, rng):
    for _ in range(N_STATES):
        q, dq = regular_state(rng, any_robot)
        op = any_robot.operational_terms(q, dq)
        scale = np.abs(op.M_r).max()
        # J^{-T} M J^{-1} in floating point: symmetric to rounding, ~cond(J)^2 eps.
        np.testing.assert_allclose(op.M_r, op.M_r.T, rtol=0, atol=1e-13 * scale)
        assert np.linalg.eigvalsh(0.5 * (op.M_r + op.M_r.T))[0] > 0.0
        # Independent: the task-space kinetic energy 0.5 dr^T M_r dr equals T.
        dr = any_robot.terms(q, dq).dr
        assert 0.5 * dr @ op.M_r @ dr == pytest.approx(any_robot.kinetic_energy(q, dq), rel=1e-11)


def test_operational_dm_r_minus_2c_r_is_skew_symmetric(any_robot, rng):
    for _ in range(N_STATES):
        q, dq = regular_state(rng, any_robot)
        op = any_robot.operational_terms(q, dq)
        dM_r = operational_inertia_rate(any_robot, q, dq, op.condition)
        N = dM_r - 2.0 * op.C_r
        # |dM_r| <= ~|M_r| (1 + |dq|_1) cond(J). The FD error (step H / cond) is observed
        # <= 6e-9 of that scale for cond < 100; a wrong C_r errs by O(1) of it.
        scale = np.abs(op.M_r).max() * (1.0 + np.abs(dq).sum()) * op.condition
        tol = 1e-7 * scale
        np.testing.assert_allclose(N + N.T, 0.0, rtol=0, atol=tol)
        assert np.abs(dM_r).max() > 1e3 * tol  # not vacuous


def test_operational_space_equation(any_robot, rng):
    """M_r ddr + C_r dr + G_r = J^{-T} tau + f (eq. 3) under forward dynamics."""
    for _ in range(N_STATES):
        q, dq = regular_state(rng, any_robot)
        op = any_robot.operational_terms(q, dq)
        terms = any_robot.terms(q, dq)
        tau = rng.normal(scale=0.5, size=any_robot.nq)
        f = rng.normal(scale=2.0, size=any_robot.task_dim)
        ddq = any_robot.forward_dynamics(q, dq, tau, f)
        ddr = terms.J @ ddq + terms.dJ @ dq
        lhs = op.M_r @ ddr + op.C_r @ terms.dr + op.G_r
        rhs = np.linalg.solve(terms.J.T, tau) + f
        # Algebraic identity: rounding only, amplified by cond(J) < 100.
        scale = max(np.abs(op.M_r @ ddr).max(), np.abs(rhs).max(), np.abs(op.G_r).max())
        np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * scale)
        assert op.condition == pytest.approx(np.linalg.cond(terms.J), rel=1e-12)
        np.testing.assert_allclose(op.J_inv @ terms.J, np.eye(any_robot.nq), atol=1e-13)
