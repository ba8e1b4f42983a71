"""Force-tracking impedance control (after Seraji & Colbaugh 1997 and Jung,
Hsia & Bonitz 2004): a baseline that drives the normal force to its target.

Along the constraint normal ``n`` the stiffness term is replaced by an
integral of the force error, along the tangent the position impedance of
eq. (4) stays. With ``N = n nᵀ``, ``T = I - N`` and ``z = ∫ (f_d - f) dt``::

    M_m ë + D_m ė + K_m T e = (f_d - f) + K_I N z

i.e. ``A = M_m^{-1} D_m``, ``B = M_m^{-1} K_m T``,
``c = M_m^{-1} ((f_d - f) + K_I N z)``. Along ``n`` (for a scalar impedance
``m, d`` and a contact stiffness ``k_e``) the force loop has the characteristic
polynomial ``m s^3 + d s^2 + k_e s + K_I k_e``: stable for ``0 < K_I < d / m``,
and then the normal force error goes to zero.

Out of contact (the measured ``‖f‖`` at or below ``contact_force``, default
0 N: the exact zero a unilateral surface measures off it) the law is the
classical position impedance without a force target, ``M_m ë + D_m ė + K_m e
= -f``, and the integral ``z`` is held: along ``n`` there is nothing to track
(``f_d`` in free space would push the tool along ``-n`` without bound, no
stiffness along ``n`` holding it), so the tool rests at ``r_d`` until it
touches. A bilateral spring (eq. 5, the paper's arm) measures a nonzero force
everywhere: there the law is the one above throughout, bit for bit. Once in
contact the normal axis is force-controlled and ignores ``r_d``'s normal
component, so the tool stays on a surface when ``r_d`` leaves it.
"""

from __future__ import annotations

from typing import Any, ClassVar, NamedTuple

import numpy as np

from ..._validate import as_number, as_vector, readonly
from ...bounds import safe_norm
from ...errors import GainsError
from ...model.robot import RobotModel
from ...signals import SignalSpec
from ..controller import TaskSpaceController
from ..output import LawOutput
from .classical import (
    DEFAULT_TARGET_DAMPING,
    DEFAULT_TARGET_MASS,
    DEFAULT_TARGET_STIFFNESS,
    ClassicalImpedanceController,
)

__all__ = [
    "DEFAULT_CONTACT_FORCE",
    "DEFAULT_FORCE_GAIN",
    "ForceTrackingImpedanceController",
    "ForceTrackingLawOutput",
]

DEFAULT_FORCE_GAIN = 5.0
"""``K_I`` [1/s] when none is given (``[controller.force_tracking] K_I``): within
``0 < K_I < D_m / M_m`` (20 /s) for the default target impedance."""

DEFAULT_CONTACT_FORCE = 0.0
"""``contact_force`` [N] by default: in contact exactly where the measured
force is nonzero (a unilateral surface measures an exact zero off it; a noisy
sensor needs a threshold above its noise)."""


class ForceTrackingLawOutput(NamedTuple):
    """What the force-tracking law computes (shapes (..., m))."""

    u0: np.ndarray
    """Commanded task acceleration u_0 [m/s^2]."""
    e: np.ndarray
    """Position error r_d - r [m]."""
    de: np.ndarray
    """Velocity error dr_d - dr [m/s]."""
    c: np.ndarray
    """Offset of u_0, ``M_m^{-1} ((f_d - f) + K_I N z)`` [m/s^2]."""
    z: np.ndarray
    """The force-error integral ``z = ∫ (f_d - f) dt`` [N s] (the state)."""
    dstate: np.ndarray
    """``dz = f_d - f`` [N]."""


class ForceTrackingImpedanceController(ClassicalImpedanceController):
    """Force-tracking impedance: classical impedance along the tangent, an
    integral of the force error along the unit ``normal`` with gain ``K_I``
    [1/s] (stable for ``0 < K_I < D_m / M_m`` along the normal). State:
    ``z = ∫ (f_d - f) dt`` [N s], starting at zero. In contact only: where
    the measured ``‖f‖`` is at most ``contact_force`` [N] (default 0) the law is
    the classical impedance with all of ``K_m`` and no ``f_d``, and ``z`` is
    held (module docstring)."""

    name = "force-tracking"

    DIAGNOSTICS: ClassVar[dict[str, SignalSpec]] = {
        **ClassicalImpedanceController.DIAGNOSTICS,
        "c": SignalSpec("m/s^2", "impedance offset M_m⁻¹ (f_d − f + K_I N z)", "task"),
        "z": SignalSpec("N s", "force-error integral ∫(f_d − f)", "task"),
    }

    def __init__(
        self,
        model: RobotModel,
        M_m=DEFAULT_TARGET_MASS,
        D_m=DEFAULT_TARGET_DAMPING,
        K_m=DEFAULT_TARGET_STIFFNESS,
        *,
        f_d,
        K_I=DEFAULT_FORCE_GAIN,
        normal,
        contact_force=DEFAULT_CONTACT_FORCE,
        **options: Any,
    ) -> None:
        TaskSpaceController.__init__(self, model, **options)  # the model's type, before reading it
        n = as_vector(normal, model.task_dim, "normal", error=GainsError)
        length = safe_norm(n)  # without overflow for entries near 1e308
        if not length > 0.0:
            raise GainsError("normal must be a nonzero vector")
        K_I = as_number(K_I, "K_I", low=0.0, strict_low=True, unit="[1/s]", error=GainsError)
        contact_force = as_number(
            contact_force, "contact_force", low=0.0, unit="[N]", error=GainsError
        )
        n = n / length
        self.normal = readonly(n)
        self.K_I = K_I
        self.contact_force = contact_force
        self._N = readonly(np.outer(n, n))
        super().__init__(model, M_m, D_m, K_m, f_d=f_d, **options)
        self._B_free = readonly(self._M_inv @ self.K_m)  # out of contact: all of K_m

    def _stiffness(self) -> np.ndarray:
        return self.K_m @ (np.eye(self.dim) - self._N)

    @property
    def law_state_size(self) -> int:
        return self.dim

    def _offset(self, force_error: np.ndarray, state: np.ndarray) -> np.ndarray:
        return force_error + self.K_I * (state @ self._N.T)

    def law(self, reference, r, dr, f, state) -> LawOutput:
        u0, e, de, c, force_error = self._terms(reference, r, dr, f, state)
        z = np.broadcast_to(state, e.shape)
        touching = (np.linalg.norm(f, axis=-1) > self.contact_force)[..., None]
        if not np.all(touching):  # free space: position impedance, no f_d, z held
            c_free = -f @ self._M_inv.T
            u0_free = reference.a + de @ self._A.T + e @ self._B_free.T - c_free
            u0 = np.where(touching, u0, u0_free)
            c = np.where(touching, c, c_free)
            force_error = np.where(touching, force_error, 0.0)
        return ForceTrackingLawOutput(u0, e, de, c, z, force_error)

    def parameters(self) -> dict[str, Any]:
        return {
            **super().parameters(),
            "K_I": self.K_I,
            "normal": self.normal.tolist(),
            "contact_force": self.contact_force,
        }
