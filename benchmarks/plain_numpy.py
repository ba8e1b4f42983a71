"""A plain, closed-form NumPy simulation of the paper's Section 5 (no Pinocchio).

Written for the benchmark as the yardstick a reader would write by hand: the
textbook two-link dynamics, the adaptive impedance law of Section 4 with the
adaptation laws (21)-(23) and the reference model (8), the contact (5), all in
one right-hand side integrated by ``scipy.integrate.solve_ivp``; outputs
computed vectorised over the samples afterwards. It hard-codes the paper's
arm and the adopted reading of the paper (docs/paper-reading.md), and it
doubles as an independent end-to-end check of the package
(``tests/test_end_to_end.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

L1 = L2 = 0.3  # [m]
M1 = M2 = 0.1  # [kg]
I1 = I2 = 0.3  # [kg m^2]
LC1 = LC2 = 0.15  # [m]
GRAV = 9.81  # [m/s^2], along -y

K_E = 150.0  # [N/m]
QA = QB = QC = 1.5
A_M, B_M = 20.0, 400.0
P1, P2 = 1.25, 6.56
A0, B0 = 45.0, 30.0
C0 = np.array([1.0, 1.0])
EYE = np.eye(2)


def desired(t):
    """r_d, dr_d, ddr_d [m, m/s, m/s^2]: x_d = -0.1 cos 2t, y_d = 0.35 - 0.1 cos 2t."""
    c, s = np.cos(2.0 * t), np.sin(2.0 * t)
    p = np.stack([-0.1 * c, 0.35 - 0.1 * c], axis=-1)
    v = np.stack([0.2 * s, 0.2 * s], axis=-1)
    a = np.stack([0.4 * c, 0.4 * c], axis=-1)
    return p, v, a


def rest(t):
    """r_e(t) [m]: x_e = 0.05 - 0.1 cos 2t, y_e = 0.3 - 0.1 cos 2t."""
    c = np.cos(2.0 * t)
    return np.stack([0.05 - 0.1 * c, 0.3 - 0.1 * c], axis=-1)


def _mat(a, b, c, d):
    return np.stack([np.stack([a, b], axis=-1), np.stack([c, d], axis=-1)], axis=-2)


def _vec(a, b):
    return np.stack([a, b], axis=-1)


def _mv(A, x):
    return (A @ x[..., None])[..., 0]


def arm(q, dq):
    """M, C dq + G, J, dJ dq, r, dr of the two-link arm (closed form);
    for one state (2,) or a run (N, 2)."""
    q1, q2 = q[..., 0], q[..., 1]
    dq1, dq2 = dq[..., 0], dq[..., 1]
    c1, s1, c2, s2 = np.cos(q1), np.sin(q1), np.cos(q2), np.sin(q2)
    c12, s12 = np.cos(q1 + q2), np.sin(q1 + q2)
    m11 = M1 * LC1**2 + I1 + M2 * (L1**2 + LC2**2 + 2 * L1 * LC2 * c2) + I2
    m12 = M2 * (LC2**2 + L1 * LC2 * c2) + I2
    m22 = M2 * LC2**2 + I2 + 0.0 * c2
    M = _mat(m11, m12, m12, m22)
    h = M2 * L1 * LC2 * s2
    g2 = M2 * LC2 * GRAV * c12
    nle = _vec(
        -h * dq2 * dq1 - h * (dq1 + dq2) * dq2 + (M1 * LC1 + M2 * L1) * GRAV * c1 + g2,
        h * dq1 * dq1 + g2,
    )
    J = _mat(-L1 * s1 - L2 * s12, -L2 * s12, L1 * c1 + L2 * c12, L2 * c12)
    w = dq1 + dq2
    drift = _vec(-L1 * c1 * dq1 * dq1 - L2 * c12 * w * w, -L1 * s1 * dq1 * dq1 - L2 * s12 * w * w)
    r = _vec(L1 * c1 + L2 * c12, L1 * s1 + L2 * s12)
    return M, nle, J, drift, r, _mv(J, dq)


def law(e, de, xc):
    """u_0 - ddr_d, the diagnostics and the controller-state derivative (eqs. 8,
    21-23); xc = [e_m, de_m, int varpi, int varpi de^T (2x2), int varpi e^T (2x2)]."""
    lead = e.shape[:-1]
    e_m, de_m, iv = xc[..., 0:2], xc[..., 2:4], xc[..., 4:6]
    ivde, ive = xc[..., 6:10].reshape(*lead, 2, 2), xc[..., 10:14].reshape(*lead, 2, 2)
    varpi = P1 * (e - e_m) + P2 * (de - de_m)
    ode, oe = varpi[..., :, None] * de[..., None, :], varpi[..., :, None] * e[..., None, :]
    c_hat = C0 - QC * (iv + varpi)
    A_hat = A0 * EYE + QA * (ivde + ode)
    B_hat = B0 * EYE + QB * (ive + oe)
    u0 = _mv(A_hat, de) + _mv(B_hat, e) - c_hat
    dxc = np.concatenate(
        [de_m, -A_M * de_m - B_M * e_m, varpi, ode.reshape(*lead, 4), oe.reshape(*lead, 4)],
        axis=-1,
    )
    return u0, A_hat, c_hat, dxc


def torque(t, q, dq, xc):
    """The Section 4 control law and what the plant needs, for one state or a run."""
    M, nle, J, drift, r, dr = arm(q, dq)
    p, v, a = desired(t)
    f = K_E * (rest(t) - r)
    u0, A_hat, c_hat, dxc = law(p - r, v - dr, xc)
    ddq_star = np.linalg.solve(J, (a + u0 - drift)[..., None])[..., 0]
    tau = _mv(M, ddq_star) + nle - _mv(np.swapaxes(J, -1, -2), f)
    return tau, M, nle, J, f, r, p, A_hat, c_hat, dxc


def rhs(t, y):
    q, dq, xc = y[0:2], y[2:4], y[4:]
    tau, M, nle, J, f, *_, dxc = torque(t, q, dq, xc)
    ddq = np.linalg.solve(M, tau + J.T @ f - nle)  # eq. (1)
    return np.concatenate([dq, ddq, dxc])


def initial_state():
    """The arm at rest with r(0) = r_d(0), elbow q2 > 0 (docs/paper-reading.md)."""
    p, v, _ = desired(0.0)
    x, y = p
    c2 = (x * x + y * y - L1**2 - L2**2) / (2 * L1 * L2)
    q2 = np.arccos(c2)
    q1 = np.arctan2(y, x) - np.arctan2(L2 * np.sin(q2), L1 + L2 * c2)
    xc0 = np.concatenate([np.zeros(2), v, np.zeros(10)])  # e_m(0) = e(0) = 0
    return np.concatenate([[q1, q2], [0.0, 0.0], xc0])


@dataclass(frozen=True)
class PlainRun:
    t: np.ndarray
    q: np.ndarray
    tau: np.ndarray
    r: np.ndarray
    f: np.ndarray
    e: np.ndarray
    A_hat: np.ndarray
    c_hat: np.ndarray
    nfev: int


def run(horizon=10.0, dt=1e-3, rtol=3e-6, atol=1e-9, method="RK45") -> PlainRun:
    """Integrate, then compute the outputs vectorised over the samples."""
    grid = np.linspace(0.0, horizon, round(horizon / dt) + 1)
    sol = solve_ivp(rhs, (0.0, horizon), initial_state(), method, grid, rtol=rtol, atol=atol)
    Y = sol.y.T
    q, dq, xc = Y[:, 0:2], Y[:, 2:4], Y[:, 4:]
    tau, _, _, _, f, r, p, A_hat, c_hat, _ = torque(grid, q, dq, xc)
    return PlainRun(grid, q, tau, r, f, p - r, A_hat, c_hat, int(sol.nfev))
