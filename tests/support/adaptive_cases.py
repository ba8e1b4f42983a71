"""Shared cases of the control tests (tests/control/): random full gains, random
controller inputs, and the adaptive law written out index by index.

Not a test module: import it as ``from tests.support.adaptive_cases import ...``.
Everything here is independent of
the package's layout helpers: the flat controller state is indexed by hand, in
the documented order ``e_m, de_m, ∫ϖ, ∫ϖ deᵀ (row-major), ∫ϖ eᵀ (row-major)``.
"""

from __future__ import annotations

import numpy as np

from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.adaptive.lyapunov import design_from_Q
from impedance.model.robot import RobotModel
from impedance.model.trajectory import TrajectoryPoint
from impedance.resources import scenario_dir

MAX_COND = 10.0
"""States are drawn with cond(J) <= MAX_COND (well away from singularities)."""
N_STATES = 8
"""Random states per check."""
ACC_TOL = 1e-9
"""Closed-loop acceleration tolerance [m/s^2] (times max(1, |u0|))."""


def random_spd(rng: np.random.Generator, k: int, floor: float, scale: float = 1.0) -> np.ndarray:
    X = scale * rng.normal(size=(k, k))
    return X @ X.T + floor * np.eye(k)


def random_gains(rng: np.random.Generator, m: int = 2) -> AdaptiveGains:
    """Full (non-diagonal) gains that pass validation: A_m = SPD + skew, B_m SPD (then
    M_x is Hurwitz: V = |de|^2/2 + e^T B_m e/2 has dV = -de^T sym(A_m) de, and
    LaSalle), P from eq. (11) with a block-diagonal PD Q, full non-symmetric
    initial estimates."""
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
    if m == 1:
        return gains
    # The checks would not see a P_1 / P_1^T or Q / Q^T slip with symmetric gains.
    for name in ("P_1", "A_m", "A_hat0", "B_hat0"):
        M = getattr(gains, name)
        assert np.max(np.abs(M - M.T)) > 1e-3 * np.max(np.abs(M)), name
    for name in ("P_1", "P_2", "Q_a", "Q_b", "Q_c", "A_m", "B_m"):
        M = getattr(gains, name)
        assert np.max(np.abs(M - np.diag(np.diag(M)))) > 1e-3 * np.max(np.abs(M)), name
    return gains


def paper_like_1d() -> AdaptiveGains:
    """The paper's (scalar) gains, from sims/paper.toml, on one task axis."""
    import tomllib

    gains = tomllib.loads((scenario_dir() / "paper.toml").read_text(encoding="utf-8"))["gains"]
    return AdaptiveGains.create(1, **{**gains, "c_hat0": 1.0})


def regular_q(rng: np.random.Generator, robot: RobotModel) -> np.ndarray:
    while True:
        q = rng.uniform(-np.pi, np.pi, robot.nq)
        if robot.condition_number(q) <= MAX_COND:
            return q


def random_state(rng: np.random.Generator, m: int, lead: tuple[int, ...] = ()) -> np.ndarray:
    """A flat adaptive-controller state (length 3m + 2m^2), small errors and integrals."""
    return np.concatenate(
        [
            rng.uniform(-0.05, 0.05, (*lead, 2 * m)),  # e_m, de_m
            rng.uniform(-0.02, 0.02, (*lead, m + 2 * m * m)),  # the integrals
        ],
        axis=-1,
    )


def random_inputs(rng: np.random.Generator, robot: RobotModel, m: int):
    """A joint state with well-conditioned J, a measured force, a reference point
    near the tip and an adaptive-controller state."""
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


def random_reference(rng: np.random.Generator, r: np.ndarray) -> TrajectoryPoint:
    """A reference near ``r`` (any leading axes)."""
    return TrajectoryPoint(
        r + rng.uniform(-0.05, 0.05, r.shape),
        rng.uniform(-1.0, 1.0, r.shape),
        rng.uniform(-2.0, 2.0, r.shape),
    )


def normal_reference(
    rng: np.random.Generator, lead: tuple[int, ...] = (), m: int = 2
) -> TrajectoryPoint:
    """A reference with standard-normal position, velocity and acceleration."""
    return TrajectoryPoint(*(rng.normal(size=(*lead, m)) for _ in range(3)))


def task_acceleration(plant: RobotModel, q, dq, ddq) -> np.ndarray:
    """``ddr = J ddq + dJ dq`` from the plant's own terms."""
    terms = plant.terms(q, dq)
    return terms.J @ ddq + terms.dJ @ dq


def own_copy(robot: RobotModel) -> RobotModel:
    """The same dynamics in a new RobotModel (its own Pinocchio Data)."""
    return RobotModel(robot.pin_model, robot.frame, robot.task_axes, robot.gravity)


def controller_for(robot: RobotModel, gains: AdaptiveGains) -> AdaptiveImpedanceController:
    """A controller with its own copy of the robot model (same dynamics), so the
    plant's and the controller's Pinocchio Data are separate."""
    return AdaptiveImpedanceController(own_copy(robot), gains)


def law_by_loops(g: AdaptiveGains, ref: TrajectoryPoint, r, dr, state) -> dict:
    """Eqs. (8), (21)-(23) and u_0 written out index by index, from the paper."""
    m = g.dim
    x = [float(v) for v in state]
    e_m = x[0:m]
    de_m = x[m : 2 * m]
    I_w = x[2 * m : 3 * m]
    I_wde = [[x[3 * m + j * m + k] for k in range(m)] for j in range(m)]
    I_we = [[x[3 * m + m * m + j * m + k] for k in range(m)] for j in range(m)]
    e = [ref.p[i] - r[i] for i in range(m)]
    de = [ref.v[i] - dr[i] for i in range(m)]
    xi = [e[i] - e_m[i] for i in range(m)]
    dxi = [de[i] - de_m[i] for i in range(m)]
    # varpi = P_1^T xi + P_2^T dxi: varpi_i = sum_j P1[j, i] xi_j + P2[j, i] dxi_j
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
    # (8): dde_m = -A_m de_m - B_m e_m
    dde_m = [-sum(g.A_m[i, j] * de_m[j] + g.B_m[i, j] * e_m[j] for j in range(m)) for i in range(m)]
    d_int_varpi_de = [[w[j] * de[k] for k in range(m)] for j in range(m)]
    d_int_varpi_e = [[w[j] * e[k] for k in range(m)] for j in range(m)]
    # The state derivative, flattened by hand in the documented order.
    dstate = [*de_m, *dde_m, *w]
    dstate += [v for row in d_int_varpi_de for v in row]
    dstate += [v for row in d_int_varpi_e for v in row]
    return {
        "u0": np.array(u0),
        "e": np.array(e),
        "de": np.array(de),
        "varpi": np.array(w),
        "A_hat": np.array(A_hat),
        "B_hat": np.array(B_hat),
        "c_hat": np.array(c_hat),
        "e_m": np.array(e_m),
        "de_m": np.array(de_m),
        "d_e_m": np.array(de_m),
        "d_de_m": np.array(dde_m),
        "d_int_varpi": np.array(w),
        "d_int_varpi_de": np.array(d_int_varpi_de),
        "d_int_varpi_e": np.array(d_int_varpi_e),
        "dstate": np.array(dstate),
    }


def assert_close(actual, expected, name: str = "") -> None:
    """Agreement to 1e-12 relative (a handful of flops on numbers of order 1-100)."""
    np.testing.assert_allclose(
        actual, expected, rtol=1e-12, atol=1e-12 * max(1.0, np.max(np.abs(expected))), err_msg=name
    )


def assert_law_matches(out, expected: dict) -> None:
    """Every field of an AdaptiveLawOutput against :func:`law_by_loops`."""
    for name in ("u0", "e", "de", "varpi", "A_hat", "B_hat", "c_hat", "e_m", "de_m", "dstate"):
        assert_close(getattr(out, name), expected[name], name)
