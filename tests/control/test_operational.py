"""The operational-space terms and torque map of redundant and spatial tasks
(impedance.control.operational), on the Panda (n = 7: position m = 3, pose m = 6)
and the UR5 (n = 6, pose m = 6 and position m = 3), at seeded random non-singular
postures (tests/arm_cases.py).

* Λ, μ, p against their definitions, with every derivative taken by central
  differences of what defines it (forward kinematics for J, the inertia matrix
  for the Christoffel term C q̇, the potential energy for G): an error in a
  frame, a row or a sign of Pinocchio's derivative algorithms, or in the way
  the package combines them, shows up at the 1e-2 level, far above the
  1e-6 relative tolerance of the differences (step 1e-6 rad: truncation and
  rounding both ~1e-10 of the terms, amplified by Λ's conditioning, < 1e3 here).
* J̄ is a generalised inverse (J J̄ = I), dynamically consistent (J M⁻¹ Nᵀ = 0),
  N a projector (N² = N): to 1e-10 relative (round-off times cond(Λ⁻¹)).
* The fast torque map equals the formula τ = Jᵀ(Λ u₀ + μ + p - f) + Nᵀ τ₀ of
  the terms, and with m = n (the paper's arm) the paper's RNEA form
  (tests/support/rnea_torque.py; the other tasks' in test_task_torque.py).
* The closed loop with an exact model is r̈ = u₀ whatever τ₀, to 1e-8 m/s^2.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.operational import (
    OperationalTerms,
    operational_terms,
    operational_torque,
)
from impedance.errors import SingularConfigurationError
from tests.support.arm_cases import (
    ROBOTS,
    fd_coriolis,
    fd_drift,
    fd_gravity,
    fd_jacobian,
    mass_matrix,
    random_state,
)
from tests.support.rnea_torque import rnea_torque
from tests.support.tolerance import evaluated

N_STATES = 4
FD_RTOL = 1e-6
"""Relative tolerance of the finite-difference comparisons (module docstring)."""


@pytest.fixture(params=list(ROBOTS), ids=list(ROBOTS))
def arm(request):
    return ROBOTS[request.param]()


def _terms(arm, q, dq) -> tuple[OperationalTerms, object]:
    t = arm.terms(q, dq)
    return operational_terms(t.M, t.C, t.G, t.J, t.dJ, dq), t


def _close(actual, expected, rtol, name):
    scale = max(1.0, float(np.max(np.abs(expected))))
    err = float(np.max(np.abs(actual - expected)))
    assert err <= rtol * scale, f"{name}: max error {err:.3g} > {rtol:g} x {scale:.3g}"


def test_terms_against_their_definitions_by_finite_differences(arm, rng):
    for _ in range(N_STATES):
        q, dq = random_state(rng, arm)
        ops, t = _terms(arm, q, dq)
        J = fd_jacobian(arm, q)
        _close(t.J, J, FD_RTOL, "J")  # Pinocchio's J is the derivative of the kinematics
        M = mass_matrix(arm, q)
        Minv = np.linalg.inv(M)
        Lambda = np.linalg.inv(J @ Minv @ J.T)
        _close(ops.Lambda, Lambda, 1e3 * FD_RTOL, "Lambda")  # cond(Λ) amplifies J's error
        Cdq = fd_coriolis(arm, q, dq)
        drift = fd_drift(arm, q, dq)
        mu = Lambda @ (J @ Minv @ Cdq - drift)
        _close(ops.mu, mu, 1e3 * FD_RTOL, "mu")
        G = fd_gravity(arm, q)
        p = (Minv @ J.T @ Lambda).T @ G
        _close(ops.p, p, 1e3 * FD_RTOL, "p")
        # The terms are not trivial (each would pass a check against zero otherwise).
        assert np.abs(ops.mu).max() > 1e-3
        assert np.abs(ops.p).max() > 1e-2


def test_the_terms_are_the_dynamics_seen_from_the_task(arm, rng):
    """Khatib's operational-space equation of motion: for any τ and no contact,
    ``Λ r̈ + μ + p = J̄ᵀ τ``, with ``r̈ = J q̈ + J̇ q̇`` from the forward dynamics (ABA)."""
    for _ in range(N_STATES):
        q, dq = random_state(rng, arm)
        ops, t = _terms(arm, q, dq)
        tau = rng.normal(scale=10.0, size=arm.nq)
        ddr = t.J @ arm.aba(q, dq, tau) + t.dJ @ dq
        _close(ops.Lambda @ ddr + ops.mu + ops.p, ops.J_bar.T @ tau, 1e-10, "dynamics")


def test_generalised_inverse_consistency_and_projector(arm, rng):
    for _ in range(N_STATES):
        q, dq = random_state(rng, arm)
        ops, t = _terms(arm, q, dq)
        m, n = t.J.shape
        Minv = np.linalg.inv(t.M)
        _close(t.J @ ops.J_bar, np.eye(m), 1e-10, "J J_bar = I")
        _close(t.J @ ops.J_bar @ t.J, t.J, 1e-10, "J J_bar J = J")
        _close(t.J @ Minv @ ops.N.T, np.zeros((m, n)), 1e-10, "J M^-1 N^T = 0")
        _close(ops.N @ ops.N, ops.N, 1e-10, "N^2 = N")
        _close(t.J @ ops.N, np.zeros((m, n)), 1e-10, "J N = 0")
        # the null space has dimension n - m (N = 0 for a square task)
        assert np.linalg.matrix_rank(ops.N, tol=1e-8) == n - m
        assert ops.damping == 0.0


def test_fast_torque_map_is_the_formula(arm, rng):
    """operational_torque (one M⁻¹ from computeMinverse, one Cholesky solve)
    against τ = Jᵀ(Λ u₀ + μ + p - f) + Nᵀ τ₀ from the explicit terms."""
    for _ in range(N_STATES):
        q, dq = random_state(rng, arm)
        ops, t = _terms(arm, q, dq)
        m = t.J.shape[0]
        u0 = rng.normal(size=m)
        f = rng.normal(scale=5.0, size=arm.task_dim)
        wrench = np.concatenate([f, np.zeros(m - arm.task_dim)])
        tau0 = rng.normal(scale=50.0, size=arm.nq)
        expected = t.J.T @ (ops.Lambda @ u0 + ops.mu + ops.p - wrench) + ops.N.T @ tau0
        h = arm.nonlinear_effects(q, dq)
        drift = t.dJ @ dq
        Minv = arm.inverse_mass_matrix(q)
        got = operational_torque(Minv, h, t.J, drift, u0, f, tau0, 0.0)
        _close(got, expected, 1e-10, "tau")
        # k accelerations at once, as the closed loop's Jacobian asks
        many = rng.normal(size=(3, m))
        batch = operational_torque(Minv, h, t.J, drift, many, f, tau0, 0.0)
        for u, row in zip(many, batch, strict=True):
            _close(row, operational_torque(Minv, h, t.J, drift, u, f, tau0, 0.0), 1e-12, "batch")


@pytest.mark.numerics
def test_square_task_is_the_papers_torque_map(paper_arm, rng):
    """m = n: the operational form equals the paper's RNEA form (the oracle of
    tests/support/rnea_torque.py), whatever τ₀ (N = 0): case 2 of the tolerance
    rule, with the scale of the terms times cond(J M⁻¹ Jᵀ) cond(M) (the solves
    of this form)."""
    for _ in range(20):
        q = rng.uniform(-2.0, 2.0, 2)
        q[1] = rng.choice([-1, 1]) * rng.uniform(0.5, 2.5)  # away from the stretched arm
        dq = rng.uniform(-2.0, 2.0, 2)
        _, _, J, drift, _ = paper_arm.kinematics(q, dq)
        u0, f = rng.normal(size=2), rng.normal(scale=5.0, size=2)
        oracle = rnea_torque(paper_arm, q, dq, u0, f)
        h = paper_arm.nonlinear_effects(q, dq)
        Minv = paper_arm.inverse_mass_matrix(q)
        cond = np.linalg.cond(J @ Minv @ J.T) * np.linalg.cond(Minv)
        for tau0 in (None, rng.normal(scale=100.0, size=2)):  # N = 0: τ₀ has no effect
            ops = operational_torque(Minv, h, J, drift, u0, f, tau0, 0.0)
            scale = cond * max(oracle.scale, 0.0 if tau0 is None else np.abs(tau0).max())
            np.testing.assert_allclose(ops, oracle.tau, rtol=0, atol=evaluated(scale))


def test_closed_loop_is_the_commanded_acceleration_whatever_tau0(arm, rng):
    """With an exact model and a measured f, r̈ = J q̈ + J̇ q̇ = u₀ on every task row,
    for large and varying τ₀ (random, up to 300 N m, new at every state)."""
    for _ in range(N_STATES):
        q, dq = random_state(rng, arm)
        _, _, J, drift, _ = arm.kinematics(q, dq)
        m = J.shape[0]
        h = arm.nonlinear_effects(q, dq)
        Minv = arm.inverse_mass_matrix(q)
        f = rng.normal(scale=10.0, size=arm.task_dim)
        u0 = rng.normal(scale=2.0, size=m)
        for scale in (0.0, 30.0, 300.0):
            tau0 = rng.normal(scale=scale, size=arm.nq)
            tau = operational_torque(Minv, h, J, drift, u0, f, tau0, 0.0)
            ddq = arm.aba(q, dq, tau + J[: arm.task_dim].T @ f)
            ddr = J @ ddq + drift
            np.testing.assert_allclose(ddr, u0, rtol=0, atol=1e-8 * max(1.0, np.abs(u0).max()))
            if scale and m < arm.nq:  # τ₀ did something: it moved the joints
                free = arm.aba(q, dq, operational_torque(Minv, h, J, drift, u0, f, None, 0.0))
                assert np.abs(ddq - free - 0.0).max() > 1e-3


def test_rank_deficient_task_blows_up_undamped_and_not_damped():
    """At the UR5's neutral posture (stretched out, wrist aligned) J loses rank:
    the undamped map's torque is enormous (or it refuses), the damped one is
    finite and within its documented bound (torque_bound, tests/control/test_damping.py)."""
    from impedance.control.operational import torque_bound
    from tests.support.arm_cases import ur5

    arm = ur5()
    q, dq = np.zeros(6), np.zeros(6)
    _, _, J, drift, _ = arm.kinematics(q, dq)
    assert np.linalg.svd(J, compute_uv=False)[-1] < 1e-12
    h, Minv = arm.nonlinear_effects(q, dq), arm.inverse_mass_matrix(q)
    u0, f = np.ones(6), np.zeros(3)
    damped = operational_torque(Minv, h, J, drift, u0, f, None, 0.1)
    bound = torque_bound(mass_matrix(arm, q), J, drift, u0, h, f, None, 0.1)
    assert np.linalg.norm(damped) <= bound
    try:
        undamped = np.linalg.norm(operational_torque(Minv, h, J, drift, u0, f, None, 0.0))
    except SingularConfigurationError:
        undamped = np.inf
    assert undamped > 1e6 * bound, (undamped, bound, np.linalg.norm(damped))
    t = arm.terms(q, dq)
    with pytest.raises(SingularConfigurationError):  # the explicit terms refuse
        operational_terms(t.M, t.C, t.G, t.J, t.dJ, dq)
