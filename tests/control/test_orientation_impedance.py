"""The fixed orientation impedance of a pose task's angular rows
(impedance.control.orientation): its formula, written out here, and what it
does: the rotational closed loop ``ω̇ = u_ω`` (an exact model) brings a frame
back to its target from 2.5 rad away, as a critically damped
``ë + 2 ω_R ė + ω_R² e = 0`` would (``e₀ (1 + ω_R t) e^{-ω_R t}``: 1.2e-5 rad
after 15 time constants; the bound 1e-4 rad leaves room for the large-angle
nonlinearity)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

from impedance.control.orientation import OrientationImpedance


def test_formula(rng):
    for _ in range(10):
        R_d = pin.exp3(rng.normal(size=3))
        R = pin.exp3(rng.normal(scale=0.5, size=3)) @ R_d
        omega = rng.normal(size=3)
        K, D = np.diag([100.0, 200.0, 300.0]), np.diag([20.0, 28.0, 35.0])
        u, e = OrientationImpedance(R_d, [100.0, 200.0, 300.0], [20.0, 28.0, 35.0]).acceleration(
            R, omega
        )
        e_hand = pin.log3(R_d @ R.T)
        np.testing.assert_allclose(e, e_hand, atol=1e-15)
        np.testing.assert_allclose(u, K @ e_hand - D @ omega, rtol=1e-14, atol=1e-12)


def test_the_rotation_returns_to_its_target():
    """Integrate Ṙ = [ω]× R, ω̇ = u_ω(R, ω) from a 2.5 rad error, at rest: the error
    falls below 1e-4 rad after 1.5 s (ω_R = 10 rad/s) and never grows past its start."""
    R_d = pin.exp3(np.array([0.3, -0.2, 0.1]))
    impedance = OrientationImpedance(R_d, 100.0, 20.0)
    R0 = pin.exp3(2.5 * np.array([0.0, 0.6, 0.8])) @ R_d

    def rhs(t, y):
        R, omega = y[:9].reshape(3, 3), y[9:]
        u, _ = impedance.acceleration(R, omega)
        return np.concatenate([(pin.skew(omega) @ R).ravel(), u])

    sol = solve_ivp(rhs, (0.0, 1.5), np.concatenate([R0.ravel(), np.zeros(3)]), rtol=1e-10,
                    atol=1e-12, dense_output=True)  # fmt: skip
    errors = [
        np.linalg.norm(pin.log3(R_d @ sol.sol(t)[:9].reshape(3, 3).T))
        for t in np.linspace(0, 1.5, 151)
    ]
    assert abs(errors[0] - 2.5) < 1e-9
    assert max(errors) <= errors[0] + 1e-9
    assert errors[-1] < 1e-4
