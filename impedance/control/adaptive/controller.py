"""The adaptive impedance controller of Section 4 (Huang, Ge & Lee).

The task-space law is :func:`~impedance.control.adaptive.law.adaptive_law`
(eqs. 8, 21-23); the torque map is the one every controller shares
(:mod:`impedance.control.torque_map`). The controller's evolving state is
``(e_m, de_m, ∫ϖ, ∫ϖ ėᵀ, ∫ϖ eᵀ)`` (docs/paper-reading.md): a flat vector of
length ``3m + 2m^2`` that the simulator integrates with the plant.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ...errors import InvalidInputError
from ...model.robot import RobotModel
from ...signals import SignalSpec
from ..controller import TaskSpaceController
from .gains import AdaptiveGains
from .law import AdaptiveLawOutput, adaptive_law
from .state import AdaptiveState

__all__ = ["AdaptiveImpedanceController"]


class AdaptiveImpedanceController(TaskSpaceController):
    """Adaptive impedance control of a constrained robot (Huang, Ge & Lee, Section 4).

    Parameters
    ----------
    model:
        The controller's model of the robot (it may differ from the plant's);
        any task with m <= n rows.
    gains:
        :class:`~impedance.control.adaptive.gains.AdaptiveGains` of the model's
        task dimension (its translation axes: the law adapts on the translation
        rows only; a pose's angular rows have a fixed impedance).
    posture, orientation, damping:
        The torque map's options, as in
        :class:`~impedance.control.controller.TaskSpaceController`.
    """

    name = "adaptive"

    DIAGNOSTICS: ClassVar[dict[str, SignalSpec]] = {
        "u0": SignalSpec("m/s^2", "commanded task acceleration", "task"),
        "e_m": SignalSpec("m", "reference-model error", "task"),
        "de_m": SignalSpec("m/s", "reference-model error rate", "task"),
        # ϖ = P₁ᵀξ + P₂ᵀξ̇: its unit is that of P₁ times metres; P is fixed only up to Q (eq. 11).
        "varpi": SignalSpec("", "adaptation signal", "task"),
        "A_hat": SignalSpec("1/s", "adapted damping Â", "task_matrix"),
        "B_hat": SignalSpec("1/s^2", "adapted stiffness B̂", "task_matrix"),
        "c_hat": SignalSpec("m/s^2", "adapted offset ĉ", "task"),
    }

    def __init__(self, model: RobotModel, gains: AdaptiveGains, **options: Any) -> None:
        super().__init__(model, **options)
        if not isinstance(gains, AdaptiveGains):
            raise InvalidInputError(f"gains must be AdaptiveGains, got {type(gains).__name__}")
        if gains.dim != model.task_dim:
            raise InvalidInputError(
                f"gains are for task dimension {gains.dim}, the model's is {model.task_dim}"
            )
        self._gains = gains

    @property
    def gains(self) -> AdaptiveGains:
        return self._gains

    @property
    def state_size(self) -> int:
        """Length of the controller's flat state vector, 3m + 2m^2."""
        return AdaptiveState.size(self._gains.dim)

    def initial_state(self, e0: Any, de0: Any) -> np.ndarray:
        """``e_m(0) = e(0)``, ``de_m(0) = de(0)``, integrals zero (docs/paper-reading.md)."""
        m = self._gains.dim
        e0 = self._model.check_r(e0, "e(0) [m]")
        de0 = self._model.check_r(de0, "de(0) [m/s]")
        zeros = np.zeros((m, m))
        return AdaptiveState(e0, de0, np.zeros(m), zeros, zeros).flat()

    def view(self, state: np.ndarray) -> AdaptiveState:
        """Named views into a flat controller state (or a run of them)."""
        return AdaptiveState.view(np.asarray(state), self._gains.dim)

    def law(self, reference, r, dr, f, state) -> AdaptiveLawOutput:
        """:func:`adaptive_law`; the measured force enters only the torque map."""
        return adaptive_law(self._gains, reference, r, dr, state)

    def parameters(self) -> dict[str, Any]:
        return self._gains.as_dict()
