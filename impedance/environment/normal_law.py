"""Normal force laws of a unilateral contact: how hard a surface pushes back.

A law maps the penetration ``δ`` [m] (positive inside the material) and its
rate ``δ̇`` [m/s] to the normal force ``f_n`` [N] the surface exerts, along
its outward normal. Both laws here are clamped so that they never pull::

    Kelvin–Voigt:   f_n = max(0, K_e δ + D_e δ̇)                    for δ > 0, else 0
    Hunt–Crossley:  f_n = max(0, K_e δ^ν (1 + ³⁄₂ d δ̇))            for δ > 0, else 0

(docs/paper-reading.md, "Unilateral contact"). Each law has three faces,
each taking floats (the simulator's hot path, plain arithmetic) or arrays:

* :meth:`force`, the physical law above (what the plant feels and the sensor
  measures);
* :meth:`branch`, the law without its clamps, defined for every ``δ``: what the
  simulator integrates while it knows the surface is pushing, so that the
  right-hand side stays smooth up to the event that ends the contact (the
  integrator never steps over a kink);
* :meth:`contact`, a signed function [m], positive exactly where the law
  pushes (``δ > 0`` and the unclamped force positive); its zeros are the
  only points where the law is not smooth, located as events.

With damping, Kelvin–Voigt jumps at impact: at ``δ = 0⁺`` moving in, it gives
``D_e δ̇ > 0`` (the classical objection to it, and the reason for
Hunt–Crossley, which is continuous there). Both are continuous at release:
the clamp opens where the unclamped force crosses zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._validate import as_number, check_magnitude

__all__ = ["HuntCrossley", "KelvinVoigt", "NormalLaw"]


@runtime_checkable
class NormalLaw(Protocol):
    """A unilateral normal law (see the module docstring). Every method
    broadcasts over leading axes of ``delta`` [m] and ``ddelta`` [m/s]."""

    @property
    def stiffness(self) -> float:
        """``K_e`` [N/m] (Kelvin–Voigt) or [N/m^ν] (Hunt–Crossley)."""
        ...

    def force(self, delta: Any, ddelta: Any) -> Any: ...

    def branch(self, delta: Any, ddelta: Any) -> Any: ...

    def contact(self, delta: Any, ddelta: Any) -> Any: ...

    def as_dict(self) -> dict[str, Any]: ...


def _positive(value: Any, key: str, unit: str) -> float:
    number = as_number(value, key, low=0.0, strict_low=True, unit=unit)
    check_magnitude(number, f"{key} {unit}")
    return number


def _non_negative(value: Any, key: str, unit: str) -> float:
    number = as_number(value, key, low=0.0, unit=unit)
    check_magnitude(number, f"{key} {unit}")
    return number


@dataclass(frozen=True)
class KelvinVoigt:
    """``f_n = max(0, K_e δ + D_e δ̇)`` inside the material (``δ > 0``), else 0.

    ``stiffness`` ``K_e`` [N/m] > 0, ``damping`` ``D_e`` [N s/m] >= 0. Without
    damping it is a lossless spring; with damping it dissipates
    ``D_e ∫ δ̇² dt`` over a closed penetration cycle (less where the clamp
    opens) and jumps to ``D_e δ̇`` at impact.
    """

    stiffness: float
    damping: float = 0.0

    def __post_init__(self) -> None:
        stiffness = _positive(self.stiffness, "environment.stiffness", "[N/m]")
        damping = _non_negative(self.damping, "environment.damping", "[N s/m]")
        object.__setattr__(self, "stiffness", stiffness)
        object.__setattr__(self, "damping", damping)

    def force(self, delta: Any, ddelta: Any) -> Any:
        """The clamped normal force [N] (>= 0, zero for ``δ <= 0``)."""
        push = self.stiffness * delta + self.damping * ddelta
        if isinstance(delta, float):
            return push if delta > 0.0 and push > 0.0 else 0.0
        return np.where(delta > 0.0, np.maximum(push, 0.0), 0.0)

    def branch(self, delta: Any, ddelta: Any) -> Any:
        """``K_e δ + D_e δ̇`` [N] for every ``δ`` (the law without clamps)."""
        return self.stiffness * delta + self.damping * ddelta

    def contact(self, delta: Any, ddelta: Any) -> Any:
        """``min(δ, δ + (D_e / K_e) δ̇)`` [m]: positive exactly where the law pushes."""
        lead = delta + (self.damping / self.stiffness) * ddelta
        return min(delta, lead) if isinstance(delta, float) else np.minimum(delta, lead)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": "kelvin_voigt", "stiffness": self.stiffness, "damping": self.damping}


@dataclass(frozen=True)
class HuntCrossley:
    """``f_n = max(0, K_e δ^ν (1 + ³⁄₂ d δ̇))`` inside the material (``δ > 0``), else 0.

    ``stiffness`` ``K_e`` [N/m^ν] > 0, ``exponent`` ``ν`` > 0 (3/2 for Hertzian
    contact of a sphere), ``damping`` ``d`` [s/m] >= 0 (Hunt and Crossley's
    ``α = 3/2 d``; ``d`` relates to the coefficient of restitution ``e`` by
    ``d ≈ (1 - e) / v_impact`` for small losses). Continuous at impact; the
    clamp opens when the tip leaves faster than ``2 / (3 d)``.
    """

    stiffness: float
    exponent: float = 1.5
    damping: float = 0.0

    def __post_init__(self) -> None:
        stiffness = _positive(self.stiffness, "environment.stiffness", "[N/m^nu]")
        exponent = _positive(self.exponent, "environment.exponent", "(nu)")
        damping = _non_negative(self.damping, "environment.damping", "[s/m]")
        object.__setattr__(self, "stiffness", stiffness)
        object.__setattr__(self, "exponent", exponent)
        object.__setattr__(self, "damping", damping)

    def force(self, delta: Any, ddelta: Any) -> Any:
        """The clamped normal force [N] (>= 0, zero for ``δ <= 0``)."""
        factor = 1.0 + 1.5 * self.damping * ddelta
        if isinstance(delta, float):
            if delta <= 0.0 or factor <= 0.0:
                return 0.0
            try:
                return self.stiffness * delta**self.exponent * factor
            except OverflowError:
                return math.inf
        inside = delta > 0.0
        depth = np.where(inside, delta, 0.0)
        push = self.stiffness * depth**self.exponent * factor
        return np.where(inside, np.maximum(push, 0.0), 0.0)

    def branch(self, delta: Any, ddelta: Any) -> Any:
        """``K_e sign(δ) |δ|^ν (1 + ³⁄₂ d δ̇)`` [N] for every ``δ`` (odd in ``δ``:
        continuous through ``δ = 0``, C¹ for ``ν > 1``)."""
        if isinstance(delta, float):
            try:
                power = math.copysign(abs(delta) ** self.exponent, delta)
            except OverflowError:
                power = math.copysign(math.inf, delta)
        else:
            power = np.sign(delta) * np.abs(delta) ** self.exponent
        return self.stiffness * power * (1.0 + 1.5 * self.damping * ddelta)

    def contact(self, delta: Any, ddelta: Any) -> Any:
        """``min(δ, δ (1 + ³⁄₂ d δ̇))`` [m]: positive exactly where the law pushes
        (``δ > 0`` and ``1 + ³⁄₂ d δ̇ > 0``)."""
        scaled = delta * (1.0 + 1.5 * self.damping * ddelta)
        return min(delta, scaled) if isinstance(delta, float) else np.minimum(delta, scaled)

    def as_dict(self) -> dict[str, Any]:
        return {
            "kind": "hunt_crossley",
            "stiffness": self.stiffness,
            "exponent": self.exponent,
            "damping": self.damping,
        }
