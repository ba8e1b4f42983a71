"""Textbook closed-form dynamics of the paper's two-link planar arm (Section 5).

Not a test module: an independent reference for the Pinocchio-based
:class:`impedance.RobotModel`, importable from tests and benchmarks as
``from tests.support.closed_form import ...``.

Conventions (docs/paper-reading.md, Section 5): joints rotate about z, the arm moves in the
world x-y plane, gravity ``g`` along -y, ``q = (q1, q2)`` with ``q1`` measured
from the x axis and ``q2`` relative to link 1, ``r = (x, y)`` is the tip of link 2.

    M(q) ddq + C(q, dq) dq + G(q) = tau

with ``C`` in Christoffel form, so that ``dM - 2 C`` is skew-symmetric. Time
derivatives are written ``d<name>`` as in the package (``dJ`` is J-dot).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "PAPER",
    "ArmParams",
    "C",
    "G",
    "J",
    "M",
    "dJ",
    "fk",
    "forward_dynamics",
    "inverse_dynamics",
    "inverse_kinematics",
    "kinetic_energy",
    "potential_energy",
]


@dataclass(frozen=True, slots=True)
class ArmParams:
    """Two-link planar arm parameters (SI units)."""

    l1: float = 0.3
    """Length of link 1, joint 1 to joint 2 [m]."""
    l2: float = 0.3
    """Length of link 2, joint 2 to the tip [m]."""
    m1: float = 0.1
    """Mass of link 1 [kg]."""
    m2: float = 0.1
    """Mass of link 2 [kg]."""
    I1: float = 0.3
    """Moment of inertia of link 1 about its centre of mass, axis z [kg m^2]."""
    I2: float = 0.3
    """Moment of inertia of link 2 about its centre of mass, axis z [kg m^2]."""
    lc1: float = 0.15
    """Joint 1 to the centre of mass of link 1 [m]."""
    lc2: float = 0.15
    """Joint 2 to the centre of mass of link 2 [m]."""
    g: float = 9.81
    """Gravity along -y [m/s^2]."""


PAPER = ArmParams()
"""The parameters printed in the paper's Section 5."""


def _q(q) -> tuple[float, float]:
    q = np.asarray(q, dtype=float)
    return float(q[0]), float(q[1])


def M(q, p: ArmParams = PAPER) -> np.ndarray:
    """Joint-space inertia matrix [kg m^2]."""
    _, q2 = _q(q)
    c2 = np.cos(q2)
    m11 = p.m1 * p.lc1**2 + p.I1 + p.m2 * (p.l1**2 + p.lc2**2 + 2.0 * p.l1 * p.lc2 * c2) + p.I2
    m12 = p.m2 * (p.lc2**2 + p.l1 * p.lc2 * c2) + p.I2
    m22 = p.m2 * p.lc2**2 + p.I2
    return np.array([[m11, m12], [m12, m22]])


def C(q, dq, p: ArmParams = PAPER) -> np.ndarray:
    """Coriolis/centrifugal matrix in Christoffel form [kg m^2/s]:
    ``[[-h dq2, -h (dq1 + dq2)], [h dq1, 0]]`` with ``h = m2 l1 lc2 sin q2``."""
    _, q2 = _q(q)
    dq1, dq2 = _q(dq)
    h = p.m2 * p.l1 * p.lc2 * np.sin(q2)
    return np.array([[-h * dq2, -h * (dq1 + dq2)], [h * dq1, 0.0]])


def G(q, p: ArmParams = PAPER) -> np.ndarray:
    """Generalised gravity torque [N m] (gravity along -y)."""
    q1, q2 = _q(q)
    c1, c12 = np.cos(q1), np.cos(q1 + q2)
    g2 = p.m2 * p.lc2 * p.g * c12
    return np.array([(p.m1 * p.lc1 + p.m2 * p.l1) * p.g * c1 + g2, g2])


def fk(q, p: ArmParams = PAPER) -> np.ndarray:
    """Tip position ``r = (x, y)`` [m]."""
    q1, q2 = _q(q)
    return np.array(
        [
            p.l1 * np.cos(q1) + p.l2 * np.cos(q1 + q2),
            p.l1 * np.sin(q1) + p.l2 * np.sin(q1 + q2),
        ]
    )


def J(q, p: ArmParams = PAPER) -> np.ndarray:
    """Task Jacobian ``dr/dq`` [m/rad]."""
    q1, q2 = _q(q)
    s1, c1 = np.sin(q1), np.cos(q1)
    s12, c12 = np.sin(q1 + q2), np.cos(q1 + q2)
    return np.array(
        [
            [-p.l1 * s1 - p.l2 * s12, -p.l2 * s12],
            [p.l1 * c1 + p.l2 * c12, p.l2 * c12],
        ]
    )


def dJ(q, dq, p: ArmParams = PAPER) -> np.ndarray:
    """Time derivative of ``J`` along ``dq`` [m/(rad s)]."""
    q1, q2 = _q(q)
    dq1, dq2 = _q(dq)
    s1, c1 = np.sin(q1), np.cos(q1)
    s12, c12 = np.sin(q1 + q2), np.cos(q1 + q2)
    w12 = dq1 + dq2
    return np.array(
        [
            [-p.l1 * c1 * dq1 - p.l2 * c12 * w12, -p.l2 * c12 * w12],
            [-p.l1 * s1 * dq1 - p.l2 * s12 * w12, -p.l2 * s12 * w12],
        ]
    )


def inverse_dynamics(q, dq, ddq, p: ArmParams = PAPER) -> np.ndarray:
    """``tau = M ddq + C dq + G`` [N m]."""
    dq = np.asarray(dq, dtype=float)
    return M(q, p) @ np.asarray(ddq, dtype=float) + C(q, dq, p) @ dq + G(q, p)


def forward_dynamics(q, dq, tau, p: ArmParams = PAPER) -> np.ndarray:
    """``ddq = M^{-1} (tau - C dq - G)`` [rad/s^2]."""
    dq = np.asarray(dq, dtype=float)
    return np.linalg.solve(M(q, p), np.asarray(tau, dtype=float) - C(q, dq, p) @ dq - G(q, p))


def kinetic_energy(q, dq, p: ArmParams = PAPER) -> float:
    """``0.5 dq^T M dq`` [J]."""
    dq = np.asarray(dq, dtype=float)
    return float(0.5 * dq @ M(q, p) @ dq)


def potential_energy(q, p: ArmParams = PAPER) -> float:
    """Gravitational potential energy [J], zero at the base's height (y = 0)."""
    q1, q2 = _q(q)
    y1 = p.lc1 * np.sin(q1)
    y2 = p.l1 * np.sin(q1) + p.lc2 * np.sin(q1 + q2)
    return float(p.g * (p.m1 * y1 + p.m2 * y2))


def inverse_kinematics(r, elbow: int = +1, p: ArmParams = PAPER) -> np.ndarray:
    """Joint angles putting the tip at ``r``; ``elbow`` is the sign of ``q2``."""
    x, y = _q(r)
    c2 = (x * x + y * y - p.l1**2 - p.l2**2) / (2.0 * p.l1 * p.l2)
    if not -1.0 <= c2 <= 1.0:
        raise ValueError(f"r = {(x, y)} is out of reach")
    q2 = elbow * np.arccos(c2)
    q1 = np.arctan2(y, x) - np.arctan2(p.l2 * np.sin(q2), p.l1 + p.l2 * np.cos(q2))
    q1 = np.mod(q1 + np.pi, 2.0 * np.pi) - np.pi
    return np.array([q1, q2])
