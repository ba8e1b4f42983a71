"""What the adaptation does out of contact: an option, off by default.

The paper's adaptation laws (21)-(23) have no force input: they keep
adapting in free space, driven by the reference-model error alone. On a
surface that the tip can leave, one may prefer the estimates to hold (or to
relax) while there is no contact. The controller cannot see the surface: it
decides from the force it measures, ``‖f‖ < force_threshold`` meaning "out of
contact". Then:

* ``"adapt"``: the paper's law (the default);
* ``"freeze"``: the integrals ``∫ϖ``, ``∫ϖ ėᵀ``, ``∫ϖ eᵀ`` stop (their
  integrands are zero), so the integral parts of ``Â, B̂, ĉ`` hold; the
  proportional parts (``Q ϖ ...``) still act, and vanish with ``ϖ``;
* ``"leak"``: the integrals decay as ``d/dt ∫ = -σ ∫`` (σ = ``leakage``
  [1/s]), so the estimates relax towards ``Â(0), B̂(0), ĉ(0)`` (the
  σ-modification of adaptive control, applied only out of contact).

The reference model (8) runs on in every case. In contact the law is the
paper's. The switch is a discontinuity of the controller's state derivative
at ``‖f‖ = force_threshold``, which the integrator meets like any other.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..._validate import as_choice, as_number
from ...errors import GainsError

__all__ = ["OUT_OF_CONTACT_MODES", "OutOfContact"]

OUT_OF_CONTACT_MODES = ("adapt", "freeze", "leak")
"""``controller.adaptation.out_of_contact`` values."""


@dataclass(frozen=True)
class OutOfContact:
    """The adaptation out of contact (see the module docstring)."""

    mode: str = "adapt"
    """``"adapt"`` (the paper's law), ``"freeze"`` or ``"leak"``."""
    force_threshold: float = 0.5
    """‖f‖ [N] below which the measured force means "out of contact"."""
    leakage: float = 1.0
    """σ [1/s]: decay rate of the integrals in ``"leak"`` mode."""

    def __post_init__(self) -> None:
        key = "controller.adaptation"
        as_choice(self.mode, f"{key}.out_of_contact", OUT_OF_CONTACT_MODES, error=GainsError)
        threshold = as_number(
            self.force_threshold, f"{key}.force_threshold", low=0.0, unit="[N]", error=GainsError
        )
        leakage = as_number(
            self.leakage, f"{key}.leakage", low=0.0, strict_low=True, unit="[1/s]", error=GainsError
        )
        object.__setattr__(self, "force_threshold", threshold)
        object.__setattr__(self, "leakage", leakage)

    @property
    def active(self) -> bool:
        """False for the paper's law (``"adapt"``)."""
        return self.mode != "adapt"

    def as_dict(self) -> dict[str, Any]:
        return {
            "out_of_contact": self.mode,
            "force_threshold": self.force_threshold,
            "leakage": self.leakage,
        }
