"""The adaptive controller's evolving state: the reference model (8) and the
three integrals of the PI adaptation laws (21)-(23), as named views into the
flat vector the simulator integrates (layout: :mod:`~impedance.control.adaptive.layout`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ...errors import InvalidInputError
from .layout import state_layout

__all__ = ["AdaptiveState"]


class AdaptiveState(NamedTuple):
    """Named views into the controller state vector (leading axes allowed)."""

    e_m: np.ndarray
    """Reference-model error e_m [m], (..., m), eq. (8)."""
    de_m: np.ndarray
    """Its rate de_m [m/s], (..., m)."""
    int_varpi: np.ndarray
    """``∫ϖ dt``, (..., m), eq. (21)."""
    int_varpi_de: np.ndarray
    """``∫ϖ ėᵀ dt``, (..., m, m), eq. (22)."""
    int_varpi_e: np.ndarray
    """``∫ϖ eᵀ dt``, (..., m, m), eq. (23)."""

    @staticmethod
    def size(m: int) -> int:
        """Length of the flat state for task dimension m: ``3m + 2m^2``."""
        return state_layout(m)[-1]

    @classmethod
    def view(cls, x: np.ndarray, m: int) -> AdaptiveState:
        """Views (no copies) into a flat state ``x`` of shape (..., 3m + 2m^2);
        :class:`InvalidInputError` for another length."""
        lead = x.shape[:-1]
        e_m, de_m, iv, ivde, ive, end = state_layout(m)
        if x.ndim == 0 or x.shape[-1] != end:
            raise InvalidInputError(
                f"adaptive state: expected {end} entries (3m + 2m^2 for m = {m}), got shape "
                f"{x.shape}"
            )
        return cls(
            e_m=x[..., e_m:de_m],
            de_m=x[..., de_m:iv],
            int_varpi=x[..., iv:ivde],
            int_varpi_de=x[..., ivde:ive].reshape(*lead, m, m),
            int_varpi_e=x[..., ive:end].reshape(*lead, m, m),
        )

    def flat(self) -> np.ndarray:
        """The flat vector (..., 3m + 2m^2), in the layout's order."""
        lead = self.e_m.shape[:-1]
        return np.concatenate(
            [
                self.e_m,
                self.de_m,
                self.int_varpi,
                self.int_varpi_de.reshape(*lead, -1),
                self.int_varpi_e.reshape(*lead, -1),
            ],
            axis=-1,
        )
