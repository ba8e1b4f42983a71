"""The contact force on the desired motion: where the adaptive law converges.

The adaptive law has no ``f_d`` input, and no target stiffness ``K_m`` either:
its torque map cancels the measured force (``- Jᵀ f``), so with the
controller's model equal to the plant's the error obeys eq. (7),
``ë + Â ė + B̂ e = ĉ``, whatever the surface does (docs/paper-reading.md,
"The closed loop is r̈ = u₀"). At an equilibrium of the law every integral
of (21)-(23) is constant, so ``ϖ = P₁ᵀ ξ + P₂ᵀ ξ̇ = 0``; the reference model
(8) ``ë_m + A_m ė_m + B_m e_m = 0`` drives ``e_m`` to zero, hence ``ξ = e - e_m``
and ``e`` go to zero too (Theorem 1), and ``ĉ`` ends where it cancels what the
model misses (a payload's weight). ``A_m, B_m`` set how fast ``e → 0``, not
where: the tip ends **on** ``r_d(t)``, and the contact force tends to the
surface's own force at the desired motion::

    f_eq(t) = F(t, r_d(t), ṙ_d(t)):
    δ_d = -g(r_d)            (plane: -nᵀ (r_d - p₀); surface: the tool's signed distance)
    δ̇_d = -nᵀ (ṙ_d - ṗ₀)
    f_n,eq = law(δ_d, δ̇_d)   (Kelvin–Voigt: max(0, K_e δ_d + D_e δ̇_d); Hunt–Crossley alike)
    f_t,eq = friction(f_n,eq, (I - n nᵀ)(ṙ_d - ṗ₀))

At rest on a fixed surface (``ṙ_d = 0``) this is ``K_e δ_d n`` (Kelvin–Voigt)
or ``K_e δ_d^ν n`` (Hunt–Crossley), without friction: tested against a long
simulated run at rest in contact. (On the paper's bilateral spring the same
limit is ``K_e (r_e - r_d)``, eq. (24) with ``e = 0``.) A plane's rate
``ṗ₀`` is taken from its recorded points ``r_e`` by central differences
(exactly zero for a fixed plane); a surface does not move.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..environment.friction import RegularisedCoulomb
from ..environment.normal_law import HuntCrossley, KelvinVoigt
from .contact_frame import ContactFrame, surface_points

__all__ = ["equilibrium_contact_frame"]


def _normal_law(spec: Mapping[str, Any]) -> KelvinVoigt | HuntCrossley | None:
    """The normal law a result's ``environment.law`` records, or ``None``."""
    kind = spec.get("kind")
    if kind == "kelvin_voigt":
        return KelvinVoigt(spec["stiffness"], spec.get("damping", 0.0))
    if kind == "hunt_crossley":
        return HuntCrossley(spec["stiffness"], spec.get("exponent", 1.5), spec.get("damping", 0.0))
    return None


def _friction(spec: Mapping[str, Any] | None) -> RegularisedCoulomb | None:
    if not spec or not spec.get("mu"):
        return None
    return RegularisedCoulomb(mu=spec["mu"], speed=spec["speed"])


def equilibrium_contact_frame(
    t: np.ndarray,
    r_d: np.ndarray,
    dr_d: np.ndarray,
    r_e: np.ndarray,
    environment: Mapping[str, Any],
) -> ContactFrame | None:
    """The surface's force [N] at the desired motion ``r_d`` [m], ``ṙ_d`` [m/s]
    (N, m) at the times ``t`` [s] (N,), in the surface's frame at ``r_d``: the
    contact force the adaptive law converges to (module docstring). ``r_e``
    [m] (N, m) is the plane's recorded point; ``environment`` the result's
    record. ``None`` for a contact without a surface (the paper's spring) or
    a record it cannot rebuild (a mesh file gone, an unknown law)."""
    kind = environment.get("kind")
    law = _normal_law(environment.get("law") or {})
    if law is None or kind not in ("plane", "surface"):
        return None
    at = surface_points(r_d, r_e, environment)
    if at is None:
        return None
    normal, point, gap = at
    velocity = np.asarray(dr_d, dtype=float)
    if kind == "plane":  # relative to a moving plane's recorded point
        velocity = velocity - (np.gradient(r_e, t, axis=0) if len(t) > 1 else np.zeros_like(r_e))
    rate = np.einsum("ij,ij->i", velocity, normal)  # -δ̇_d
    f_n = np.asarray(law.force(-gap, -rate), dtype=float)
    friction = _friction(environment.get("friction"))
    if friction is None:
        f_t = np.zeros_like(normal)
    else:
        f_t = friction.force(f_n, velocity - rate[:, None] * normal)
    return ContactFrame(normal, f_n, f_t, point, np.maximum(-gap, 0.0))
