"""The environment: the contact model of eq. (5) and unmeasured disturbances.

Both act on the plant, never inside the controller. The contact force is also
what the controller measures; the disturbance ``f_tilde`` is not measured
(Section 5, Figs. 5-7: ``M_r r_ddot + C_r r_dot + G_r = J^{-T} tau + f + f_tilde``).
Forces are the forces the environment exerts on the tip [N], world axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from ._validate import as_matrix, check_positive_definite, readonly
from .errors import InvalidInputError
from .trajectory import Trajectory

__all__ = [
    "BandLimitedDisturbance",
    "Disturbance",
    "LinearContact",
    "NoDisturbance",
    "RotatingDisturbance",
]


@dataclass(frozen=True, eq=False)
class LinearContact:
    """Eq. (5): ``f = K_e (r_e(t) - r)``, a linear spring to a moving rest point.

    ``stiffness`` ``K_e`` [N/m] is a scalar (``K_e I``), a diagonal or an m x m
    symmetric positive definite matrix; ``rest`` is the trajectory ``r_e(t)``.
    As in the paper the spring acts in every direction (bilateral contact).
    """

    stiffness: np.ndarray
    rest: Trajectory

    def __post_init__(self) -> None:
        if not isinstance(self.rest, Trajectory):
            raise InvalidInputError(f"rest must be a Trajectory, got {type(self.rest).__name__}")
        K_e = as_matrix(self.stiffness, self.rest.dim, "K_e [N/m]")
        check_positive_definite(K_e, "K_e [N/m]")
        object.__setattr__(self, "stiffness", readonly(K_e))

    @property
    def dim(self) -> int:
        return self.rest.dim

    def force(self, t: float | np.ndarray, r: np.ndarray) -> np.ndarray:
        """Contact force on the tip [N] at time(s) ``t`` and tip position(s) ``r`` [m]."""
        r_e = self.rest.evaluate(t).p
        return (r_e - r) @ self.stiffness.T


@runtime_checkable
class Disturbance(Protocol):
    """A force ``f_tilde(t)`` [N] on the tip, unmeasured, of ``dim`` components;
    ``bound`` >= its norm."""

    @property
    def dim(self) -> int: ...

    @property
    def bound(self) -> float: ...

    def force(self, t: float | np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True)
class NoDisturbance:
    """``f_tilde = 0`` (Figs. 2-4)."""

    dim: int = 2
    bound: float = 0.0

    def force(self, t: float | np.ndarray) -> np.ndarray:
        if isinstance(t, float):  # the simulator's hot path (np.shape costs more than the zeros)
            return np.zeros(self.dim)
        return np.zeros((*np.shape(t), self.dim))


@dataclass(frozen=True)
class RotatingDisturbance:
    """``f_tilde(t) = amplitude [cos(omega t), sin(omega t)]`` [N]: constant norm
    ``amplitude``, rotating at ``omega`` [rad/s]. SPEC-NOTES' default for
    Figs. 5-7 is ``amplitude = 0.25`` N, ``omega = 5`` rad/s (planar tasks only)."""

    amplitude: float = 0.25
    omega: float = 5.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.amplitude) and self.amplitude >= 0.0):
            raise InvalidInputError(f"amplitude must be >= 0 [N], got {self.amplitude!r}")
        if not np.isfinite(self.omega):
            raise InvalidInputError(f"omega must be finite [rad/s], got {self.omega!r}")

    @property
    def dim(self) -> int:
        return 2

    @property
    def bound(self) -> float:
        return float(self.amplitude)

    def force(self, t: float | np.ndarray) -> np.ndarray:
        angle = self.omega * np.asarray(t, dtype=float)
        return self.amplitude * np.stack([np.cos(angle), np.sin(angle)], axis=-1)


@dataclass(frozen=True, eq=False)
class BandLimitedDisturbance:
    """A seeded random force, band-limited and bounded: ``||f_tilde(t)|| <= bound``.

    ``f_tilde(t) = sum_k a_k u_k cos(2 pi nu_k t + phi_k)`` with ``components``
    terms, frequencies ``nu_k`` uniform in (0, ``cutoff``] [Hz], random unit
    directions ``u_k``, phases ``phi_k`` and weights ``a_k >= 0`` normalised to
    ``sum_k a_k = bound``: the triangle inequality gives the bound at every
    ``t``, and the spectrum has no content above ``cutoff``. The same ``seed``
    gives the same force.
    """

    bound: float = 0.25
    cutoff: float = 2.0
    seed: int = 0
    dim: int = 2
    components: int = 8
    _params: tuple[np.ndarray, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.bound) and self.bound >= 0.0):
            raise InvalidInputError(f"bound must be >= 0 [N], got {self.bound!r}")
        if not (np.isfinite(self.cutoff) and self.cutoff > 0.0):
            raise InvalidInputError(f"cutoff must be > 0 [Hz], got {self.cutoff!r}")
        if not (isinstance(self.components, int) and self.components >= 1):
            raise InvalidInputError(f"components must be an integer >= 1, got {self.components!r}")
        rng = np.random.default_rng(self.seed)
        k = self.components
        nu = self.cutoff * (1.0 - rng.random(k))  # in (0, cutoff]
        phase = rng.uniform(0.0, 2.0 * np.pi, k)
        directions = rng.normal(size=(k, self.dim))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        weights = rng.random(k) + 0.1
        weights *= self.bound / weights.sum()
        params = (2.0 * np.pi * nu, phase, readonly(weights[:, None] * directions))
        object.__setattr__(self, "_params", params)

    def force(self, t: float | np.ndarray) -> np.ndarray:
        omega, phase, vectors = self._params
        angle = np.asarray(t, dtype=float)[..., None] * omega + phase
        return np.cos(angle) @ vectors
