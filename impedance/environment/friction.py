"""Regularised Coulomb friction on a surface the tip slides along.

::

    f_t = -μ f_n v_t / sqrt(‖v_t‖² + v_ε²)

``v_t`` [m/s] is the tip's velocity along the surface (relative to the
surface, which may move), ``f_n`` [N] the normal force, ``μ`` the friction
coefficient and ``v_ε`` [m/s] the regularising speed. It opposes the slip,
its magnitude stays below ``μ f_n`` (and tends to it once ``‖v_t‖ ≫ v_ε``),
and it is smooth through zero slip, where it behaves like a viscous damper
``-(μ f_n / v_ε) v_t``: no stick–slip switching, so no events, at the price of
a slow creep under a tangential load below ``μ f_n`` (docs/paper-reading.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._params import Number, check_fields, param
from ..errors import InvalidInputError

__all__ = ["RegularisedCoulomb", "check_surface_laws"]


@dataclass(frozen=True)
class RegularisedCoulomb:
    """Coulomb friction with coefficient ``mu`` >= 0, regularised below the
    slip speed ``speed`` ``v_ε`` [m/s] > 0 (see the module docstring)."""

    mu: float = param(
        0.0,
        Number(0.0),
        "plane: Coulomb friction coefficient mu >= 0",
        key="environment.friction.mu",
    )
    speed: float = param(
        1e-3,
        Number(0.0, strict_low=True),
        "plane: regularising slip speed v_eps > 0",
        unit="[m/s]",
        key="environment.friction.speed",
    )

    def __post_init__(self) -> None:
        check_fields(self)  # each field's check (a param: the scenario's key)

    def force(self, f_n: Any, v_t: np.ndarray) -> np.ndarray:
        """The friction force [N] (shape of ``v_t``, (..., m)) for the normal force
        ``f_n`` [N] (...,) and the tangential slip velocity ``v_t`` [m/s] (..., m)."""
        speed = np.sqrt(np.sum(v_t * v_t, axis=-1) + self.speed * self.speed)
        return (-self.mu * np.asarray(f_n) / speed)[..., None] * v_t

    def as_dict(self) -> dict[str, Any]:
        return {"kind": "regularised_coulomb", "mu": self.mu, "speed": self.speed}


def check_surface_laws(law: Any, friction: Any, law_type: type) -> None:
    """A unilateral surface's normal ``law`` (an instance of ``law_type``, the
    :class:`~impedance.environment.normal_law.NormalLaw` protocol) and its
    ``friction`` (:class:`RegularisedCoulomb` or ``None``), or
    :class:`~impedance.errors.InvalidInputError` naming the scenario key."""
    if not isinstance(law, law_type):
        raise InvalidInputError(
            "environment.law: expected a normal law (KelvinVoigt, HuntCrossley), got "
            f"{type(law).__name__}"
        )
    if friction is not None and not isinstance(friction, RegularisedCoulomb):
        raise InvalidInputError(
            "environment.friction: expected RegularisedCoulomb or None, got "
            f"{type(friction).__name__}"
        )
