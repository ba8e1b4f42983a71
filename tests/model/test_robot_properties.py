"""Property-based versions of the core identities (Hypothesis), on both robots.

The states are arbitrary (singular configurations, zero velocity and the
boundaries of the ranges included); the operational-space properties are only
asked where cond(J) < 100. Tolerances follow tests/model/test_robot_dynamics.py: a central
difference with step h errs by at most ``h^2/6 |f'''| + 4 eps |f| / h``, times 10.
"""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, seed, settings
from hypothesis import strategies as st

EPS = np.finfo(float).eps
H = 1e-5
SEED = 20240601

angle = st.floats(-np.pi, np.pi, allow_nan=False, allow_infinity=False)
rate = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)
pair_of_angles = st.tuples(angle, angle).map(np.array)
pair_of_rates = st.tuples(rate, rate).map(np.array)
torque = st.tuples(*[st.floats(-1.0, 1.0, allow_nan=False)] * 2).map(np.array)
force = st.tuples(*[st.floats(-5.0, 5.0, allow_nan=False)] * 2).map(np.array)

property_settings = settings(max_examples=50, deadline=None)


def fd_tolerance(h, f_max, d3_max, safety=10.0):
    return safety * (h * h / 6.0 * d3_max + 4.0 * EPS * f_max / h)


def central_diff(f, x, d, h=H):
    return (np.asarray(f(x + h * d)) - np.asarray(f(x - h * d))) / (2.0 * h)


@seed(SEED)
@property_settings
@given(q=pair_of_angles)
def test_inertia_symmetric_positive_definite(any_robot, q):
    M = any_robot.terms(q, np.zeros(2)).M
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M)[0] > 0.0


@seed(SEED)
@property_settings
@given(q=pair_of_angles, dq=pair_of_rates)
def test_coriolis_is_christoffel_and_skew(any_robot, q, dq):
    t = any_robot.terms(q, dq)
    zero = np.zeros(2)
    m = np.abs(t.M).max()
    s = np.abs(dq).sum()
    dM = [central_diff(lambda x: any_robot.terms(x, zero).M, q, e) for e in np.eye(2)]
    C_fd = np.array(
        [
            [
                sum(0.5 * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) * dq[k] for k in range(2))
                for j in range(2)
            ]
            for i in range(2)
        ]
    )
    # |M|, |d^3 M/dq_k^3| <= m for a two-link arm; 3 such terms times |dq_k|.
    np.testing.assert_allclose(t.C, C_fd, rtol=0, atol=1.5 * s * fd_tolerance(H, m, m))
    dM_dt = sum(dM[k] * dq[k] for k in range(2))
    N = dM_dt - 2.0 * t.C
    np.testing.assert_allclose(N + N.T, 0.0, rtol=0, atol=2.0 * s * fd_tolerance(H, m, m))


@seed(SEED)
@property_settings
@given(q=pair_of_angles, dq=pair_of_rates, ddq=pair_of_rates)
def test_rnea_consistency(any_robot, q, dq, ddq):
    t = any_robot.terms(q, dq)
    # Two Pinocchio algorithms (RNEA vs CRBA + Coriolis matrix + gravity): rounding only.
    np.testing.assert_allclose(
        any_robot.inverse_dynamics(q, dq, np.zeros(2)), t.C @ dq + t.G, rtol=0, atol=1e-14
    )
    np.testing.assert_allclose(
        any_robot.inverse_dynamics(q, dq, ddq), t.M @ ddq + t.C @ dq + t.G, rtol=0, atol=1e-13
    )


@seed(SEED)
@property_settings
@given(q=pair_of_angles, dq=pair_of_rates)
def test_jacobian_and_its_time_variation(any_robot, q, dq):
    t = any_robot.terms(q, dq)
    L = float(np.linalg.norm(any_robot.forward_kinematics(np.zeros(2))))  # the reach
    J_fd = np.column_stack([central_diff(any_robot.forward_kinematics, q, e) for e in np.eye(2)])
    np.testing.assert_allclose(t.J, J_fd, rtol=0, atol=fd_tolerance(H, L, L))
    s = np.abs(dq).sum()
    dJ_fd = central_diff(any_robot.jacobian, q, dq)
    np.testing.assert_allclose(t.dJ, dJ_fd, rtol=0, atol=fd_tolerance(H, L, L * s**3))


@seed(SEED)
@property_settings
@given(q=pair_of_angles, dq=pair_of_rates, tau=torque, f=force)
def test_operational_space_properties(any_robot, q, dq, tau, f):
    assume(any_robot.condition_number(q) < 100.0)
    op = any_robot.operational_terms(q, dq)
    t = any_robot.terms(q, dq)
    scale = np.abs(op.M_r).max()
    # Property 1: M_r symmetric positive definite.
    np.testing.assert_allclose(op.M_r, op.M_r.T, rtol=0, atol=1e-13 * scale)
    assert np.linalg.eigvalsh(0.5 * (op.M_r + op.M_r.T))[0] > 0.0
    # Property 2: dM_r - 2 C_r skew-symmetric, dM_r = d/dt M_r(q + t dq). M_r ~
    # 1/sigma_min(J)^2: the step is H / cond(J), and |dM_r| <= ~|M_r| (1 + |dq|_1) cond(J).
    # The FD error is <= ~6e-9 of that scale for cond < 100; a wrong C_r errs by O(1) of it.
    dM_r = central_diff(lambda x: any_robot.operational_terms(x, dq).M_r, q, dq, h=H / op.condition)
    N = dM_r - 2.0 * op.C_r
    tol = 1e-7 * scale * (1.0 + np.abs(dq).sum()) * op.condition
    np.testing.assert_allclose(N + N.T, 0.0, rtol=0, atol=tol)
    # Eq. (3) under forward dynamics with torque tau and contact force f.
    ddq = any_robot.forward_dynamics(q, dq, tau, f)
    ddr = t.J @ ddq + t.dJ @ dq
    lhs = op.M_r @ ddr + op.C_r @ t.dr + op.G_r
    rhs = np.linalg.solve(t.J.T, tau) + f
    eq_scale = max(1.0, np.abs(op.M_r @ ddr).max(), np.abs(rhs).max())
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * eq_scale)
