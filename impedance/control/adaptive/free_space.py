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

from ..._params import Choice, Number, check_fields, param
from ...errors import GainsError

__all__ = ["OUT_OF_CONTACT_MODES", "OutOfContact"]

OUT_OF_CONTACT_MODES = ("adapt", "freeze", "leak")
"""``controller.adaptation.out_of_contact`` values."""

_KEY = "controller.adaptation."
"""The scenario table of the option; its keys, defaults and checks are the
fields' (:func:`~impedance._params.param`), which the scenario schema reads."""


@dataclass(frozen=True)
class OutOfContact:
    """The adaptation out of contact (see the module docstring)."""

    mode: str = param(
        "adapt",
        Choice(OUT_OF_CONTACT_MODES),
        "adaptive: with |f| below force_threshold, adapt (the paper's law), freeze "
        "the integrals of (21)-(23), or leak them back to zero",
        key=_KEY + "out_of_contact",
    )
    """``"adapt"`` (the paper's law), ``"freeze"`` or ``"leak"``."""
    force_threshold: float = param(
        0.5,
        Number(0.0),
        "adaptive: |f| below which it is out of contact",
        unit="[N]",
        key=_KEY + "force_threshold",
    )
    """‖f‖ [N] below which the measured force means "out of contact"."""
    leakage: float = param(
        1.0,
        Number(0.0, strict_low=True),
        "adaptive, leak: decay rate of the integrals",
        unit="[1/s]",
        key=_KEY + "leakage",
    )
    """σ [1/s]: decay rate of the integrals in ``"leak"`` mode."""

    def __post_init__(self) -> None:
        check_fields(self, error=GainsError)  # each field's check, naming its scenario key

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
