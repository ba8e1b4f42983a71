"""Unmeasured disturbance forces ``f_tilde(t)`` on the tip (Section 5, Figs. 5-7).

``M_r r̈ + C_r ṙ + G_r = J^{-T} tau + f + f_tilde``: the disturbance acts on
the plant and the controller never measures it. Forces [N], world axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from .._params import Integer, Number, check_fields, param
from .._validate import as_integer, readonly
from ..bounds import MAX_COMPONENTS, MAX_JOINTS, MAX_SEED

__all__ = [
    "BandLimitedDisturbance",
    "Disturbance",
    "NoDisturbance",
    "RotatingDisturbance",
]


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
    bound: float = field(default=0.0, init=False)
    """Always 0 N."""

    def __post_init__(self) -> None:
        as_integer(self.dim, "disturbance dim", low=1, high=MAX_JOINTS)

    def force(self, t: float | np.ndarray) -> np.ndarray:
        if isinstance(t, float):  # the simulator's hot path (np.shape costs more than the zeros)
            return np.zeros(self.dim)
        return np.zeros((*np.shape(t), self.dim))


@dataclass(frozen=True)
class RotatingDisturbance:
    """``f_tilde(t) = amplitude [cos(omega t), sin(omega t)]`` [N]: constant norm
    ``amplitude``, rotating at ``omega`` [rad/s]. The default for Figs. 5-7
    (docs/paper-reading.md) is ``amplitude = 0.25`` N, ``omega = 5`` rad/s
    (planar tasks only)."""

    amplitude: float = param(
        0.25, Number(0.0), "rotating: |f_tilde|", unit="[N]", key="disturbance.amplitude"
    )
    omega: float = param(5.0, Number(), "rotating:", unit="[rad/s]", key="disturbance.omega")

    def __post_init__(self) -> None:
        check_fields(self)  # each field's check (a param: the scenario's [disturbance] key)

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

    bound: float = param(
        0.25, Number(0.0), "band_limited: bound on |f_tilde|", unit="[N]", key="disturbance.bound"
    )
    cutoff: float = param(
        2.0,
        Number(0.0, strict_low=True),
        "band_limited:",
        unit="[Hz]",
        key="disturbance.cutoff",
    )
    seed: int = param(0, Integer(0, MAX_SEED), "band_limited: RNG seed", key="disturbance.seed")
    dim: int = 2
    components: int = param(
        8, Integer(1, MAX_COMPONENTS), "band_limited: sinusoids", key="disturbance.components"
    )
    _params: tuple[np.ndarray, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        check_fields(self)  # each field's check (a param: the scenario's [disturbance] key)
        as_integer(self.dim, "disturbance dim", low=1, high=MAX_JOINTS)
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
