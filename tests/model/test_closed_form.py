"""RobotModel.paper_arm() against the textbook closed form of tests/closed_form.py.

The two are computed independently (Pinocchio's spatial algorithms on the URDF
versus hand-derived formulas with the paper's numbers), so agreement to 1e-12
on every term means the URDF, the loader's gravity and the frame conventions are
the paper's. Entries are O(1) or smaller (|M| < 0.7 kg m^2, |G| < 0.6 N m,
|J| <= 0.6 m/rad, |C| < 0.03 kg m^2/s for |dq| <= 3 rad/s), so an absolute 1e-12
is ~1e4 ulps: rounding only.
"""

from __future__ import annotations

import numpy as np
import pytest

import tests.support.closed_form as cf
from tests.support.closed_form import PAPER, ArmParams

pytestmark = (
    pytest.mark.numerics
)  # case 2 of tests/support/tolerance.py: Pinocchio against the closed form

ATOL = 1e-12
N_STATES = 25


def _states(rng, n=N_STATES):
    for _ in range(n):
        yield rng.uniform(-np.pi, np.pi, 2), rng.uniform(-3.0, 3.0, 2)


def test_closed_form_by_hand():
    """The closed form itself, at two configurations worked out by hand with the
    paper's numbers (l = 0.3, lc = 0.15, m = 0.1, I = 0.3, g = 9.81)."""
    # q = 0: M11 = m lc^2 + I + m (l^2 + lc^2 + 2 l lc) + I = 0.00225 + 0.3 + 0.02025 + 0.3
    np.testing.assert_allclose(
        cf.M([0.0, 0.0]), [[0.6225, 0.30675], [0.30675, 0.30225]], rtol=0, atol=1e-15
    )
    # q2 = pi/2: the cos q2 terms vanish.
    np.testing.assert_allclose(
        cf.M([0.3, np.pi / 2]), [[0.6135, 0.30225], [0.30225, 0.30225]], rtol=0, atol=1e-15
    )
    # Stretched along x: G1 = (m lc + m l + m lc) g = 0.06 * 9.81, G2 = m lc g.
    np.testing.assert_allclose(cf.G([0.0, 0.0]), [0.5886, 0.14715], rtol=0, atol=1e-15)
    # Pointing straight up: no gravity torque.
    np.testing.assert_allclose(cf.G([np.pi / 2, 0.0]), [0.0, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(cf.fk([np.pi / 2, -np.pi / 2]), [0.3, 0.3], rtol=0, atol=1e-15)
    # h = m l lc sin q2 = 0.0045 at q2 = pi/2.
    np.testing.assert_allclose(
        cf.C([0.0, np.pi / 2], [1.0, 2.0]), [[-0.009, -0.0135], [0.0045, 0.0]], atol=1e-15
    )
    assert cf.potential_energy([np.pi / 2, 0.0]) == pytest.approx(
        9.81 * (0.1 * 0.15 + 0.1 * 0.45), rel=1e-15
    )
    assert ArmParams(0.3, 0.3, 0.1, 0.1, 0.3, 0.3, 0.15, 0.15, 9.81) == PAPER


def test_closed_form_is_self_consistent(rng):
    """J and dJ are the derivatives of fk and J; C is skew-consistent with M."""
    h = 1e-5  # central differences: error ~h^2/6 * 0.6 + 4 eps * 0.6 / h ~ 3e-10 at most
    for q, dq in _states(rng, 10):
        J_fd = np.column_stack([(cf.fk(q + h * e) - cf.fk(q - h * e)) / (2 * h) for e in np.eye(2)])
        np.testing.assert_allclose(cf.J(q), J_fd, rtol=0, atol=1e-9)
        dJ_fd = (cf.J(q + h * dq) - cf.J(q - h * dq)) / (2 * h)
        np.testing.assert_allclose(cf.dJ(q, dq), dJ_fd, rtol=0, atol=1e-8)
        dM = (cf.M(q + h * dq) - cf.M(q - h * dq)) / (2 * h)
        N = dM - 2 * cf.C(q, dq)
        np.testing.assert_allclose(N + N.T, 0.0, rtol=0, atol=1e-9)


def test_joint_space_terms_match_closed_form(paper_arm, rng):
    for q, dq in _states(rng):
        t = paper_arm.terms(q, dq)
        np.testing.assert_allclose(t.M, cf.M(q), rtol=0, atol=ATOL)
        np.testing.assert_allclose(t.C, cf.C(q, dq), rtol=0, atol=ATOL)
        np.testing.assert_allclose(t.G, cf.G(q), rtol=0, atol=ATOL)
        np.testing.assert_allclose(t.J, cf.J(q), rtol=0, atol=ATOL)
        np.testing.assert_allclose(t.dJ, cf.dJ(q, dq), rtol=0, atol=ATOL)
        np.testing.assert_allclose(t.r, cf.fk(q), rtol=0, atol=ATOL)
        np.testing.assert_allclose(t.dr, cf.J(q) @ dq, rtol=0, atol=ATOL)
        np.testing.assert_allclose(paper_arm.forward_kinematics(q), cf.fk(q), rtol=0, atol=ATOL)
        np.testing.assert_allclose(paper_arm.jacobian(q), cf.J(q), rtol=0, atol=ATOL)


def test_dynamics_and_energy_match_closed_form(paper_arm, rng):
    for q, dq in _states(rng):
        ddq = rng.uniform(-5.0, 5.0, 2)
        tau = rng.uniform(-1.0, 1.0, 2)
        # |tau| <= ~4 N m here: 1e-12 relative to that scale.
        np.testing.assert_allclose(
            paper_arm.inverse_dynamics(q, dq, ddq),
            cf.inverse_dynamics(q, dq, ddq),
            rtol=0,
            atol=4 * ATOL,
        )
        # ddq = M^{-1}(...): cond(M) ~ 7, |ddq| ~ 3 rad/s^2.
        np.testing.assert_allclose(
            paper_arm.forward_dynamics(q, dq, tau),
            cf.forward_dynamics(q, dq, tau),
            rtol=0,
            atol=10 * ATOL,
        )
        assert paper_arm.kinetic_energy(q, dq) == pytest.approx(cf.kinetic_energy(q, dq), abs=ATOL)
        assert paper_arm.potential_energy(q) == pytest.approx(cf.potential_energy(q), abs=ATOL)


def test_operational_terms_match_closed_form(paper_arm, rng):
    for _ in range(N_STATES):
        q = np.array([rng.uniform(-np.pi, np.pi), rng.choice([-1, 1]) * rng.uniform(0.3, 2.8)])
        dq = rng.uniform(-3.0, 3.0, 2)
        op = paper_arm.operational_terms(q, dq)
        J_inv = np.linalg.inv(cf.J(q))
        M_r = J_inv.T @ cf.M(q) @ J_inv
        C_r = J_inv.T @ (cf.M(q) @ (-J_inv @ cf.dJ(q, dq) @ J_inv) + cf.C(q, dq) @ J_inv)
        G_r = J_inv.T @ cf.G(q)
        # J^{-1} amplifies rounding by up to cond(J)^2 ~ 1e2 (q2 in [0.3, 2.8]); scale-aware.
        scale = max(1.0, np.abs(M_r).max())
        np.testing.assert_allclose(op.M_r, M_r, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(op.C_r, C_r, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(op.G_r, G_r, rtol=0, atol=1e-10 * scale)


def test_inverse_kinematics_matches_closed_form(paper_arm, rng):
    for _ in range(10):
        radius = rng.uniform(0.05, 0.58)
        phi = rng.uniform(-np.pi, np.pi)
        r = radius * np.array([np.cos(phi), np.sin(phi)])
        for elbow in (+1, -1):
            q = paper_arm.inverse_kinematics(r, elbow=elbow)
            # Newton's answer to tol 1e-12 m; near the workspace boundary dq = J^{-1} dr
            # amplifies that by cond(J) (< 1e3 for radius <= 0.58 m).
            np.testing.assert_allclose(q, cf.inverse_kinematics(r, elbow), rtol=0, atol=1e-8)
