"""The adaptive impedance controller of Section 4.

* With an exact model the closed loop is ``r_ddot = u_0`` (SPEC-NOTES), and
  ``r_ddot = u_0 + M_r^{-1} f_tilde`` with an unmeasured disturbance; checked
  through the plant's own forward dynamics (ABA) and ``J ddq + J_dot dq`` from
  ``RobotModel.terms``, not through anything the controller computes.
* The two algebraic forms of the law agree.
* ``adaptive_law`` against an index-by-index implementation of eqs. (8),
  (21)-(23) and ``u_0``, with non-symmetric, non-diagonal ``P_1`` and full gains.
* Purity, the initial state, the state layout and bad input.

Tolerances: every quantity here is a handful of flops on numbers of order
1-100 with ``cond(J) <= MAX_COND``; rounding is ~``cond * eps`` relative, i.e.
~1e-14. The tolerances (1e-9 absolute on accelerations, 1e-10 relative on
torques, 1e-12 relative for the index loops) leave a large margin while any
modelling slip (a transpose, a sign, a missing term) is >= 1e-3 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance import RobotModel
from impedance.controller import (
    AdaptiveImpedanceController,
    AdaptiveState,
    adaptive_law,
)
from impedance.errors import InvalidInputError
from impedance.gains import AdaptiveGains
from impedance.lyapunov import design_from_Q
from impedance.scenario import load_scenario
from impedance.trajectory import TrajectoryPoint

MAX_COND = 10.0
"""States are drawn with cond(J) <= MAX_COND (well away from singularities)."""
N_STATES = 8
"""Random states per check."""
ACC_TOL = 1e-9
"""Closed-loop acceleration tolerance [m/s^2] (times max(1, |u0|))."""


# ----------------------------------------------------------------- helpers


def random_spd(rng: np.random.Generator, k: int, floor: float, scale: float = 1.0) -> np.ndarray:
    X = scale * rng.normal(size=(k, k))
    return X @ X.T + floor * np.eye(k)


def random_gains(rng: np.random.Generator, m: int = 2) -> AdaptiveGains:
    """Full (non-diagonal) gains that pass validation: A_m = SPD + skew, B_m SPD (then
    M_x is Hurwitz: V = |e_dot|^2/2 + e^T B_m e/2 has V_dot = -e_dot^T sym(A_m) e_dot,
    and LaSalle), P from eq. (11) with a block-diagonal PD Q (a full Q is rejected by
    AdaptiveGains, see test_gains_lyapunov), full non-symmetric initial estimates."""
    skew = rng.normal(size=(m, m))
    A_m = random_spd(rng, m, 10.0, 2.0) + 2.0 * (skew - skew.T)
    B_m = random_spd(rng, m, 100.0, 5.0)
    Q = np.zeros((2 * m, 2 * m))
    Q[:m, :m] = random_spd(rng, m, 1.0)
    Q[m:, m:] = random_spd(rng, m, 1.0)
    design = design_from_Q(A_m, B_m, Q)
    gains = AdaptiveGains.create(
        m,
        Q_a=random_spd(rng, m, 0.5),
        Q_b=random_spd(rng, m, 0.5),
        Q_c=random_spd(rng, m, 0.5),
        A_m=A_m,
        B_m=B_m,
        P_1=design.P_1,
        P_2=design.P_2,
        A_hat0=rng.uniform(10.0, 50.0, (m, m)),
        B_hat0=rng.uniform(10.0, 50.0, (m, m)),
        c_hat0=rng.uniform(-1.0, 1.0, m),
    )
    # The checks below would not see a P_1 / P_1^T or Q / Q^T slip with symmetric gains.
    for name in ("P_1", "A_m", "A_hat0", "B_hat0"):
        M = getattr(gains, name)
        assert np.max(np.abs(M - M.T)) > 1e-3 * np.max(np.abs(M)), name
    for name in ("P_1", "P_2", "Q_a", "Q_b", "Q_c", "A_m", "B_m"):
        M = getattr(gains, name)
        assert np.max(np.abs(M - np.diag(np.diag(M)))) > 1e-3 * np.max(np.abs(M)), name
    return gains


def regular_q(rng: np.random.Generator, robot: RobotModel) -> np.ndarray:
    while True:
        q = rng.uniform(-np.pi, np.pi, robot.nq)
        if robot.condition_number(q) <= MAX_COND:
            return q


def random_inputs(rng: np.random.Generator, robot: RobotModel, m: int):
    """A joint state with well-conditioned J, a measured force, a reference point
    near the tip and a controller state."""
    q = regular_q(rng, robot)
    dq = rng.uniform(-2.0, 2.0, robot.nq)
    r = robot.forward_kinematics(q)
    f = rng.uniform(-10.0, 10.0, m)
    ref = TrajectoryPoint(
        p=r + rng.uniform(-0.05, 0.05, m),
        v=rng.uniform(-0.5, 0.5, m),
        a=rng.uniform(-2.0, 2.0, m),
    )
    state = random_state(rng, m)
    return q, dq, f, ref, state


def random_state(rng: np.random.Generator, m: int, lead: tuple[int, ...] = ()) -> np.ndarray:
    return np.concatenate(
        [
            rng.uniform(-0.05, 0.05, (*lead, 2 * m)),  # e_m, e_m_dot
            rng.uniform(-0.02, 0.02, (*lead, m + 2 * m * m)),  # the integrals
        ],
        axis=-1,
    )


def task_acceleration(plant: RobotModel, q, dq, ddq) -> np.ndarray:
    terms = plant.terms(q, dq)
    return terms.J @ ddq + terms.J_dot @ dq


@pytest.fixture(scope="module")
def paper_gains() -> AdaptiveGains:
    return AdaptiveGains.paper()


def controller_for(robot: RobotModel, gains: AdaptiveGains) -> AdaptiveImpedanceController:
    """A controller with its own copy of the robot model (same dynamics), so the
    plant's and the controller's Pinocchio Data are separate."""
    own = RobotModel(robot.pin_model, robot.frame, robot.task_axes, robot.gravity)
    return AdaptiveImpedanceController(own, gains)


def law_by_loops(g: AdaptiveGains, ref: TrajectoryPoint, r, r_dot, state) -> dict:
    """Eqs. (8), (21)-(23) and u_0 written out index by index, from the paper."""
    m = g.dim
    x = [float(v) for v in state]
    e_m = x[0:m]
    de_m = x[m : 2 * m]
    I_w = x[2 * m : 3 * m]
    I_wde = [[x[3 * m + j * m + k] for k in range(m)] for j in range(m)]
    I_we = [[x[3 * m + m * m + j * m + k] for k in range(m)] for j in range(m)]
    e = [ref.p[i] - r[i] for i in range(m)]
    de = [ref.v[i] - r_dot[i] for i in range(m)]
    xi = [e[i] - e_m[i] for i in range(m)]
    dxi = [de[i] - de_m[i] for i in range(m)]
    # varpi = P_1^T xi + P_2^T xi_dot: varpi_i = sum_j P1[j, i] xi_j + P2[j, i] xi_dot_j
    w = [sum(g.P_1[j, i] * xi[j] + g.P_2[j, i] * dxi[j] for j in range(m)) for i in range(m)]
    # (21): c_hat_i = c0_i - sum_j Qc[i, j] (int varpi_j + varpi_j)
    c_hat = [g.c_hat0[i] - sum(g.Q_c[i, j] * (I_w[j] + w[j]) for j in range(m)) for i in range(m)]
    # (22): A_hat[i, k] = A0[i, k] + sum_j Qa[i, j] (int varpi_j de_k + varpi_j de_k)
    A_hat = [
        [
            g.A_hat0[i, k] + sum(g.Q_a[i, j] * (I_wde[j][k] + w[j] * de[k]) for j in range(m))
            for k in range(m)
        ]
        for i in range(m)
    ]
    # (23): B_hat[i, k] = B0[i, k] + sum_j Qb[i, j] (int varpi_j e_k + varpi_j e_k)
    B_hat = [
        [
            g.B_hat0[i, k] + sum(g.Q_b[i, j] * (I_we[j][k] + w[j] * e[k]) for j in range(m))
            for k in range(m)
        ]
        for i in range(m)
    ]
    u0 = [
        ref.a[i]
        + sum(A_hat[i][k] * de[k] for k in range(m))
        + sum(B_hat[i][k] * e[k] for k in range(m))
        - c_hat[i]
        for i in range(m)
    ]
    # (8): e_m_ddot = -A_m e_m_dot - B_m e_m
    dde_m = [-sum(g.A_m[i, j] * de_m[j] + g.B_m[i, j] * e_m[j] for j in range(m)) for i in range(m)]
    return {
        "u0": np.array(u0),
        "e": np.array(e),
        "de": np.array(de),
        "varpi": np.array(w),
        "A_hat": np.array(A_hat),
        "B_hat": np.array(B_hat),
        "c_hat": np.array(c_hat),
        "d_e_m": np.array(de_m),
        "d_de_m": np.array(dde_m),
        "d_int_varpi": np.array(w),
        "d_int_varpi_de": np.array([[w[j] * de[k] for k in range(m)] for j in range(m)]),
        "d_int_varpi_e": np.array([[w[j] * e[k] for k in range(m)] for j in range(m)]),
    }


def assert_law_matches(out, expected: dict, m: int) -> None:
    for name in ("u0", "e", "de", "varpi", "A_hat", "B_hat", "c_hat"):
        ref = expected[name]
        np.testing.assert_allclose(
            getattr(out, name), ref, rtol=1e-12, atol=1e-12 * max(1.0, np.max(np.abs(ref)))
        )
    d = AdaptiveState.view(out.state_dot, m)
    for field, name in zip(
        d,
        ("d_e_m", "d_de_m", "d_int_varpi", "d_int_varpi_de", "d_int_varpi_e"),
        strict=True,
    ):
        ref = expected[name]
        np.testing.assert_allclose(field, ref, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(ref).max()))


# --------------------------------------------------- (1) closed loop r_ddot = u0


def test_closed_loop_is_u0_with_exact_model(rng, any_robot, paper_gains):
    ctrl = controller_for(any_robot, paper_gains)
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, any_robot, 2)
        out = ctrl.compute(0.3, q, dq, f, ref, state)
        ddq = any_robot.forward_dynamics(q, dq, out.tau, f)
        r_ddot = task_acceleration(any_robot, q, dq, ddq)
        u0 = out.law.u0
        np.testing.assert_allclose(r_ddot, u0, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(u0).max()))


def test_closed_loop_is_u0_with_random_full_gains(rng, paper_arm):
    ctrl = controller_for(paper_arm, random_gains(rng))
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
        out = ctrl.compute(1.0, q, dq, f, ref, state)
        r_ddot = task_acceleration(paper_arm, q, dq, paper_arm.forward_dynamics(q, dq, out.tau, f))
        u0 = out.law.u0
        np.testing.assert_allclose(r_ddot, u0, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(u0).max()))


def test_closed_loop_with_disturbance(rng, any_robot, paper_gains):
    """An unmeasured f_tilde on the plant: r_ddot = u0 + M_r^{-1} f_tilde (SPEC-NOTES)."""
    ctrl = controller_for(any_robot, paper_gains)
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, any_robot, 2)
        f_tilde = rng.uniform(-1.0, 1.0, 2)
        out = ctrl.compute(0.0, q, dq, f, ref, state)
        ddq = any_robot.forward_dynamics(q, dq, out.tau, f + f_tilde)
        r_ddot = task_acceleration(any_robot, q, dq, ddq)
        M_r = any_robot.operational_terms(q, dq).M_r
        shift = np.linalg.solve(M_r, f_tilde)
        assert np.max(np.abs(shift)) > 1e-3  # the disturbance's effect is far above tolerance
        expected = out.law.u0 + shift
        np.testing.assert_allclose(
            r_ddot, expected, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(expected).max())
        )


def test_closed_loop_check_detects_model_mismatch(rng, paper_arm, paper_gains):
    """The r_ddot = u0 check is sensitive: a controller whose model has 5 % less
    gravity leaves a residual J M^{-1} dG, orders of magnitude above ACC_TOL."""
    wrong = RobotModel(paper_arm.pin_model, "tip", ("x", "y"), (0.0, -9.81 * 0.95, 0.0))
    ctrl = AdaptiveImpedanceController(wrong, paper_gains)
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    out = ctrl.compute(0.0, q, dq, f, ref, state)
    r_ddot = task_acceleration(paper_arm, q, dq, paper_arm.forward_dynamics(q, dq, out.tau, f))
    assert np.max(np.abs(r_ddot - out.law.u0)) > 1e-3


# --------------------------------------------------- (2) the two forms of the law


def test_operational_space_form_equals_rnea_form(rng, any_robot):
    ctrl = controller_for(any_robot, random_gains(rng))
    for _ in range(N_STATES):
        q, dq, f, ref, state = random_inputs(rng, any_robot, 2)
        out = ctrl.compute(0.0, q, dq, f, ref, state)
        terms = any_robot.terms(q, dq)
        ops = any_robot.operational_terms(q, dq)
        r_dot = terms.J @ dq
        parts = [
            terms.J.T @ (ops.M_r @ out.law.u0),
            terms.J.T @ (ops.C_r @ r_dot),
            terms.J.T @ ops.G_r,
            -terms.J.T @ f,
        ]
        tau = np.sum(parts, axis=0)  # tau = J^T (M_r u0 + C_r r_dot + G_r - f)
        scale = max(np.abs(p).max() for p in parts)
        np.testing.assert_allclose(out.tau, tau, rtol=0.0, atol=1e-10 * scale)


# --------------------------------------------------- (3) adaptive_law by loops


@pytest.mark.parametrize("m", [1, 2, 3])
def test_adaptive_law_entry_by_entry(rng, m):
    gains = random_gains(rng, m) if m > 1 else paper_like_1d()
    for _ in range(N_STATES):
        r = rng.uniform(-0.5, 0.5, m)
        r_dot = rng.uniform(-1.0, 1.0, m)
        ref = TrajectoryPoint(
            r + rng.uniform(-0.05, 0.05, m), rng.uniform(-1, 1, m), rng.uniform(-2, 2, m)
        )
        state = random_state(rng, m)
        out = adaptive_law(gains, ref, r, r_dot, state)
        assert_law_matches(out, law_by_loops(gains, ref, r, r_dot, state), m)


def paper_like_1d() -> AdaptiveGains:
    """The paper's (scalar) gains, on one task axis."""
    return AdaptiveGains.create(1, **{**load_scenario("paper")["gains"], "c_hat0": 1.0})


@pytest.mark.parametrize("lead", [(7,), (3, 4)])
def test_adaptive_law_batch_equals_per_sample(rng, lead):
    m = 2
    gains = random_gains(rng, m)
    r = rng.uniform(-0.5, 0.5, (*lead, m))
    r_dot = rng.uniform(-1.0, 1.0, (*lead, m))
    ref = TrajectoryPoint(
        r + rng.uniform(-0.05, 0.05, r.shape),
        rng.uniform(-1, 1, r.shape),
        rng.uniform(-2, 2, r.shape),
    )
    states = random_state(rng, m, lead)
    batch = adaptive_law(gains, ref, r, r_dot, states)
    assert batch.A_hat.shape == (*lead, m, m)
    assert batch.state_dot.shape == states.shape
    for idx in np.ndindex(*lead):
        single = adaptive_law(
            gains, TrajectoryPoint(*(x[idx] for x in ref)), r[idx], r_dot[idx], states[idx]
        )
        for name, a, b in zip(batch._fields, batch, single, strict=True):
            # matmul over a stack may round differently from a single product: ~ulps
            np.testing.assert_allclose(a[idx], b, rtol=1e-13, atol=1e-13, err_msg=name)


def test_compute_uses_the_adaptive_law_at_the_measured_tip(rng, paper_arm):
    gains = random_gains(rng)
    ctrl = controller_for(paper_arm, gains)
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    out = ctrl.compute(0.0, q, dq, f, ref, state)
    terms = paper_arm.terms(q, dq)
    assert_law_matches(out.law, law_by_loops(gains, ref, terms.r, terms.r_dot, state), 2)
    np.testing.assert_array_equal(out.state_dot, out.law.state_dot)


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
        np.testing.assert_allclose(law.state_dot[k], out.state_dot, rtol=1e-12, atol=1e-14)


# --------------------------------------------------- (4) purity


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
    first.state_dot[:] = 1e9  # scribbling on an output must not leak into later calls
    third = ctrl.compute(0.5, q, dq, f, ref, state)

    for a, b in zip((q, dq, f, state, *ref), copies, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(again.tau, third.tau)
    np.testing.assert_array_equal(again.state_dot, third.state_dot)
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


# --------------------------------------------------- (5) state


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
    # xi(0) = 0 and xi_dot(0) = 0, so varpi(0) = 0 and c_hat, A_hat, B_hat start at their
    # initial values whatever e(0), e_dot(0) are.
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
    with pytest.raises(InvalidInputError, match=r"e_dot\(0\)"):
        ctrl.initial_state([0.0, 0.0], bad)


@pytest.mark.parametrize("m", [1, 2, 3])
def test_state_view_flat_round_trip(rng, m):
    size = AdaptiveState.size(m)
    assert size == 3 * m + 2 * m * m
    for lead in [(), (5,), (2, 3)]:
        x = rng.normal(size=(*lead, size))
        s = AdaptiveState.view(x, m)
        assert s.int_varpi_de.shape == (*lead, m, m)
        for field in s:
            assert np.shares_memory(field, x)  # views, not copies
        np.testing.assert_array_equal(s.flat(), x)
    # the layout: e_m, e_m_dot, int varpi, then the two m x m integrals row-major
    x = np.arange(size, dtype=float)
    s = AdaptiveState.view(x, m)
    np.testing.assert_array_equal(s.e_m, np.arange(m))
    np.testing.assert_array_equal(s.de_m, np.arange(m, 2 * m))
    np.testing.assert_array_equal(s.int_varpi, np.arange(2 * m, 3 * m))
    for j in range(m):
        for k in range(m):
            assert s.int_varpi_de[j, k] == 3 * m + j * m + k
            assert s.int_varpi_e[j, k] == 3 * m + m * m + j * m + k


# --------------------------------------------------- (6) bad input


def test_gains_of_the_wrong_dimension(paper_arm):
    with pytest.raises(InvalidInputError, match="task dimension 1"):
        AdaptiveImpedanceController(paper_arm, paper_like_1d())


def test_non_square_task_is_rejected(paper_gains):
    one_axis = RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y",))
    assert one_axis.task_dim == 1
    assert one_axis.nq == 2
    with pytest.raises(InvalidInputError, match="as many task axes as joints"):
        AdaptiveImpedanceController(one_axis, paper_like_1d())
    with pytest.raises(InvalidInputError):
        AdaptiveImpedanceController(one_axis, paper_gains)


def test_wrong_types_are_rejected(paper_arm, paper_gains):
    with pytest.raises(InvalidInputError, match="RobotModel"):
        AdaptiveImpedanceController(paper_arm.pin_model, paper_gains)
    with pytest.raises(InvalidInputError, match="AdaptiveGains"):
        AdaptiveImpedanceController(paper_arm, paper_gains.as_dict())


@pytest.mark.parametrize(
    ("r", "state", "p_d"),
    [
        (np.zeros(3), np.zeros(14), np.zeros(2)),  # r too long
        (np.zeros(2), np.zeros(13), np.zeros(2)),  # state too short
        (np.zeros(2), np.zeros(14), np.zeros(1)),  # reference too short
        (np.zeros((4, 3)), np.zeros(14), np.zeros(2)),  # a run with the wrong task length
        (np.zeros((4, 2)), np.zeros((3, 14)), np.zeros(2)),  # leading axes that do not broadcast
    ],
)
def test_adaptive_law_rejects_wrong_lengths(paper_gains, r, state, p_d):
    """The compiled kernel does not check bounds, so the law checks every length
    and refuses with a package error instead of reading past an array."""
    ref = TrajectoryPoint(p_d, np.zeros_like(p_d), np.zeros_like(p_d))
    with pytest.raises(
        InvalidInputError, match=r"adaptive_law: .*length 2 and a state of length 14"
    ):
        adaptive_law(paper_gains, ref, r, np.zeros_like(r), state)
