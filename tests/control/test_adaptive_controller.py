"""The adaptive impedance controller of Section 4
(impedance.control.adaptive.controller).

* With an exact model the closed loop is ``ddr = u_0`` (docs/paper-reading.md),
  and ``ddr = u_0 + M_r^{-1} f_tilde`` with an unmeasured disturbance; checked
  through the plant's own forward dynamics (ABA) and ``J ddq + dJ dq`` from
  ``RobotModel.terms``, not through anything the controller computes.
* ``compute`` evaluates the adaptive law at the measured tip, and its state
  derivative is the law's, recomputed index by index.
* Purity, the initial state and bad input.

The law itself is in test_adaptive_law.py, the state layout in
test_state_layout.py, the torque map in test_task_torque.py, what every
controller shares (diagnostics, parameters, batches) in test_controller.py.

Tolerances: every quantity here is a handful of flops on numbers of order
1-100 with ``cond(J) <= MAX_COND``; rounding is ~``cond * eps`` relative, i.e.
~1e-14. The tolerances (1e-9 absolute on accelerations, 1e-12 relative for the
index loops) leave a large margin while any modelling slip (a transpose, a
sign, a missing term) is >= 1e-3 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.adaptive.law import adaptive_law
from impedance.errors import InvalidInputError
from impedance.model.robot import RobotModel
from impedance.model.trajectory import TrajectoryPoint
from tests.support.adaptive_cases import (
    ACC_TOL,
    N_STATES,
    assert_close,
    assert_law_matches,
    controller_for,
    law_by_loops,
    paper_like_1d,
    random_gains,
    random_inputs,
    task_acceleration,
)

# --------------------------------------------------- closed loop ddr = u0


@pytest.mark.slow  # closed-loop runs on both robots
def test_closed_loop_is_u0_with_exact_model(rng, any_robot, paper_gains):
    ctrl = controller_for(any_robot, paper_gains)
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, any_robot, 2)
        out = ctrl.compute(0.3, q, dq, f, ref, state)
        ddq = any_robot.forward_dynamics(q, dq, out.tau, f)
        ddr = task_acceleration(any_robot, q, dq, ddq)
        u0 = out.law.u0
        np.testing.assert_allclose(ddr, u0, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(u0).max()))


def test_closed_loop_is_u0_with_random_full_gains(rng, paper_arm):
    ctrl = controller_for(paper_arm, random_gains(rng))
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
        out = ctrl.compute(1.0, q, dq, f, ref, state)
        ddr = task_acceleration(paper_arm, q, dq, paper_arm.forward_dynamics(q, dq, out.tau, f))
        u0 = out.law.u0
        np.testing.assert_allclose(ddr, u0, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(u0).max()))


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_closed_loop_with_disturbance(rng, any_robot, paper_gains):
    """An unmeasured f_tilde on the plant: ddr = u0 + M_r^{-1} f_tilde (docs/paper-reading.md)."""
    ctrl = controller_for(any_robot, paper_gains)
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, any_robot, 2)
        f_tilde = rng.uniform(-1.0, 1.0, 2)
        out = ctrl.compute(0.0, q, dq, f, ref, state)
        ddq = any_robot.forward_dynamics(q, dq, out.tau, f + f_tilde)
        ddr = task_acceleration(any_robot, q, dq, ddq)
        M_r = any_robot.operational_terms(q, dq).M_r
        shift = np.linalg.solve(M_r, f_tilde)
        assert np.max(np.abs(shift)) > 1e-3  # the disturbance's effect is far above tolerance
        expected = out.law.u0 + shift
        np.testing.assert_allclose(
            ddr, expected, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(expected).max())
        )


def test_closed_loop_check_detects_model_mismatch(rng, paper_arm, paper_gains):
    """The ddr = u0 check is sensitive: a controller whose model has 5 % less
    gravity leaves a residual J M^{-1} dG, orders of magnitude above ACC_TOL."""
    wrong = RobotModel(paper_arm.pin_model, "tip", ("x", "y"), (0.0, -9.81 * 0.95, 0.0))
    ctrl = AdaptiveImpedanceController(wrong, paper_gains)
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    out = ctrl.compute(0.0, q, dq, f, ref, state)
    ddr = task_acceleration(paper_arm, q, dq, paper_arm.forward_dynamics(q, dq, out.tau, f))
    assert np.max(np.abs(ddr - out.law.u0)) > 1e-3


def test_compute_uses_the_adaptive_law_at_the_measured_tip(rng, paper_arm):
    """compute() evaluates the law at the controller model's r, dr; its state
    derivative (ControlOutput.dstate) equals eqs. (8), (21)-(23)'s integrands
    recomputed by hand, flattened by hand in the documented order."""
    gains = random_gains(rng)
    ctrl = controller_for(paper_arm, gains)
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    out = ctrl.compute(0.0, q, dq, f, ref, state)
    terms = paper_arm.terms(q, dq)
    expected = law_by_loops(gains, ref, terms.r, terms.dr, state)
    assert_law_matches(out.law, expected)
    assert_close(out.dstate, expected["dstate"], "dstate")
    # The derivative is not trivially small: a dropped block would fail.
    assert np.min(np.abs(expected["dstate"][:4])) > 1e-6


def test_compute_batch_equals_compute(rng, paper_arm):
    ctrl = controller_for(paper_arm, random_gains(rng))
    samples = [random_inputs(rng, paper_arm, 2) for _ in range(6)]
    q, dq, f = (np.array([s[i] for s in samples]) for i in range(3))
    ref = TrajectoryPoint(*(np.array([s[3][k] for s in samples]) for k in range(3)))
    states = np.array([s[4] for s in samples])
    tau, law = ctrl.compute_batch(q, dq, f, ref, states)
    assert tau.shape == (6, 2)
    for k, (qk, dqk, fk, refk, xk) in enumerate(samples):
        out = ctrl.compute(0.0, qk, dqk, fk, refk, xk)
        np.testing.assert_allclose(tau[k], out.tau, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(law.u0[k], out.law.u0, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(law.dstate[k], out.dstate, rtol=1e-12, atol=1e-14)


# --------------------------------------------------- purity


def _frozen(*arrays):
    out = []
    for a in arrays:
        a = np.array(a, dtype=float)
        a.flags.writeable = False  # any in-place write would raise
        out.append(a)
    return out


def test_compute_is_pure(rng, paper_arm):
    ctrl = controller_for(paper_arm, random_gains(rng))
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    q, dq, f, state = _frozen(q, dq, f, state)
    ref = TrajectoryPoint(*_frozen(*ref))
    copies = [a.copy() for a in (q, dq, f, state, *ref)]

    first = ctrl.compute(0.5, q, dq, f, ref, state)
    again = ctrl.compute(0.5, q, dq, f, ref, state)
    # A different evaluation in between (new state, configuration, reference).
    q2, dq2, f2, ref2, state2 = random_inputs(rng, paper_arm, 2)
    other = ctrl.compute(2.0, q2, dq2, f2, ref2, state2)
    mutated = first.law.A_hat.copy()
    first.dstate[:] = 1e9  # scribbling on an output must not leak into later calls
    third = ctrl.compute(0.5, q, dq, f, ref, state)

    for a, b in zip((q, dq, f, state, *ref), copies, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(again.tau, third.tau)
    np.testing.assert_array_equal(again.dstate, third.dstate)
    for a, b in zip(again.law, third.law, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(mutated, third.law.A_hat)
    np.testing.assert_array_equal(again.tau, ctrl.compute(0.5, q, dq, f, ref, state).tau)
    assert np.max(np.abs(other.tau - again.tau)) > 1e-6  # the other call was really different


def test_time_enters_only_through_the_reference(rng, paper_arm, paper_gains):
    ctrl = controller_for(paper_arm, paper_gains)
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    a = ctrl.compute(0.0, q, dq, f, ref, state)
    b = ctrl.compute(7.3, q, dq, f, ref, state)
    np.testing.assert_array_equal(a.tau, b.tau)


# --------------------------------------------------- state


def test_initial_state(paper_arm, paper_gains):
    ctrl = controller_for(paper_arm, paper_gains)
    e0, de0 = np.array([0.01, -0.02]), np.array([0.3, 0.1])
    x0 = ctrl.initial_state(e0, de0)
    assert x0.shape == (ctrl.state_size,) == (3 * 2 + 2 * 4,)
    s = ctrl.view(x0)
    np.testing.assert_array_equal(s.e_m, e0)
    np.testing.assert_array_equal(s.de_m, de0)
    np.testing.assert_array_equal(s.int_varpi, np.zeros(2))
    np.testing.assert_array_equal(s.int_varpi_de, np.zeros((2, 2)))
    np.testing.assert_array_equal(s.int_varpi_e, np.zeros((2, 2)))
    # xi(0) = 0 and dxi(0) = 0, so varpi(0) = 0 and c_hat, A_hat, B_hat start at their
    # initial values whatever e(0), de(0) are.
    r = np.array([0.1, 0.2])
    ref = TrajectoryPoint(r + e0, de0, np.zeros(2))
    law = adaptive_law(paper_gains, ref, r, np.zeros(2), x0)
    np.testing.assert_allclose(law.varpi, 0.0, atol=1e-15)
    np.testing.assert_allclose(law.A_hat, paper_gains.A_hat0, atol=1e-13)
    np.testing.assert_allclose(law.c_hat, paper_gains.c_hat0, atol=1e-13)


@pytest.mark.parametrize("bad", [[0.0, 0.0, 0.0], [np.nan, 0.0], 0.1])
def test_initial_state_rejects_bad_errors(paper_arm, paper_gains, bad):
    ctrl = controller_for(paper_arm, paper_gains)
    with pytest.raises(InvalidInputError, match=r"e\(0\)"):
        ctrl.initial_state(bad, [0.0, 0.0])
    with pytest.raises(InvalidInputError, match=r"de\(0\)"):
        ctrl.initial_state([0.0, 0.0], bad)


# --------------------------------------------------- bad input


def test_gains_of_the_wrong_dimension(paper_arm):
    with pytest.raises(InvalidInputError, match="task dimension 1"):
        AdaptiveImpedanceController(paper_arm, paper_like_1d())


def test_redundant_task_takes_gains_of_its_dimension(paper_gains):
    """m = 1 < n = 2: the law runs on the one task axis (the null space is the
    posture task's, tests/control/test_operational.py); 2-D gains are refused."""
    one_axis = RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y",))
    assert one_axis.task_dim == 1
    assert one_axis.nq == 2
    controller = AdaptiveImpedanceController(one_axis, paper_like_1d())
    assert controller.dim == 1
    assert set(controller.diagnostic_specs) >= {"cond_J", "damping"}
    with pytest.raises(InvalidInputError, match="task dimension"):
        AdaptiveImpedanceController(one_axis, paper_gains)


def test_wrong_types_are_rejected(paper_arm, paper_gains):
    with pytest.raises(InvalidInputError, match="RobotModel"):
        AdaptiveImpedanceController(paper_arm.pin_model, paper_gains)
    with pytest.raises(InvalidInputError, match="AdaptiveGains"):
        AdaptiveImpedanceController(paper_arm, paper_gains.as_dict())


# --------------------------------------------------- the Lyapunov diagnostic V


def test_tracking_lyapunov_is_the_paper_quadratic_form(paper_arm):
    """V = xᵀ P x, x = (ξ, ξ̇), with the paper's P written out by hand:
    P_0 = 2649 I (docs/paper-reading.md), P_1 = 1.25 I, P_2 = 6.56 I, so
    V = 2649 |ξ|² + 2.5 ξ·ξ̇ + 6.56 |ξ̇|². Rounding of a few flops: rel 1e-12."""
    ctrl = AdaptiveImpedanceController(paper_arm, AdaptiveGains.paper())
    rng = np.random.default_rng(7)
    xi, dxi = rng.normal(size=(5, 2)), rng.normal(size=(5, 2))
    expected = 2649.0 * np.sum(xi**2, 1) + 2.5 * np.sum(xi * dxi, 1) + 6.56 * np.sum(dxi**2, 1)
    np.testing.assert_allclose(ctrl.tracking_lyapunov(xi, dxi), expected, rtol=1e-12)
    assert ctrl.tracking_lyapunov(xi[0], dxi[0]) == pytest.approx(expected[0], rel=1e-12)
    assert ctrl.tracking_lyapunov(np.zeros(2), np.zeros(2)) == 0.0


def test_the_recorded_V_is_of_the_reference_model_error(rng, paper_arm):
    """diagnostics(law)["V"] takes ξ = e - e_m, ξ̇ = ė - ė_m from the law's
    output and the state (not e alone): checked against the form on those."""
    gains = random_gains(rng)
    ctrl = controller_for(paper_arm, gains)
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    law = ctrl.compute(0.0, q, dq, f, ref, state).law
    xi, dxi = law.e - law.e_m, law.de - law.de_m
    assert np.min(np.abs(law.e_m)) > 1e-6  # e_m enters: a V of e alone would differ
    x = np.concatenate([xi, dxi])
    P = gains.lyapunov().P
    assert ctrl.diagnostics(law)["V"] == pytest.approx(float(x @ P @ x), rel=1e-12)
    assert ctrl.diagnostics(law)["V"] > 0.0  # P positive definite, x nonzero
