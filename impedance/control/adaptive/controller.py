"""The adaptive impedance controller of Section 4 (Huang, Ge & Lee).

The task-space law is :func:`~impedance.control.adaptive.law.adaptive_law`
(eqs. 8, 21-23); the torque map is the one every controller shares
(:mod:`impedance.control.operational`, through the task strategy of
:mod:`impedance.control.tasks`). The controller's evolving state is
``(e_m, de_m, ∫ϖ, ∫ϖ ėᵀ, ∫ϖ eᵀ)`` (docs/paper-reading.md): a flat vector of
length ``3m + 2m^2`` that the simulator integrates with the plant.

Beside the law's own quantities the controller records one diagnostic of
Theorem 1's proof: the tracking part of the Lyapunov function,
``V = xᵀ P x`` with ``x = (ξ, ξ̇)``, ``ξ = e - e_m`` (eqs. 10-11)
(:meth:`AdaptiveImpedanceController.tracking_lyapunov`).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ...errors import InvalidInputError
from ...model.robot import RobotModel
from ...signals import SignalSpec
from ..controller import TaskSpaceController
from .free_space import OutOfContact
from .gains import AdaptiveGains
from .law import AdaptiveLawOutput, adaptive_law
from .state import AdaptiveState

__all__ = ["AdaptiveImpedanceController"]


class AdaptiveImpedanceController(TaskSpaceController):
    """Adaptive impedance control of a constrained robot (Huang, Ge & Lee, Section 4).

    Its law's arithmetic is compiled by numba (:mod:`~impedance.control.adaptive.kernel`):
    the constructor compiles it, or loads it from numba's cache, so that the
    first :meth:`step` costs what every other one does.

    Parameters
    ----------
    model:
        The controller's model of the robot (it may differ from the plant's);
        any task with m <= n rows.
    gains:
        :class:`~impedance.control.adaptive.gains.AdaptiveGains` of the model's
        task dimension (its translation axes: the law adapts on the translation
        rows only; a pose's angular rows have a fixed impedance).
    out_of_contact:
        What the adaptation does while the measured force says "no contact"
        (:class:`~impedance.control.adaptive.free_space.OutOfContact`); ``None``:
        the paper's law, which adapts everywhere.
    posture, orientation, damping, limits, force_sensor, max_condition:
        The torque map's and the discrete-time API's options, as in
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
        # P is fixed only up to Q (eq. 11), and P_0 is completed when not given.
        "V": SignalSpec("", "tracking Lyapunov function xᵀ P x, x = (ξ, ξ̇)", "scalar"),
    }

    def __init__(
        self,
        model: RobotModel,
        gains: AdaptiveGains,
        out_of_contact: OutOfContact | None = None,
        **options: Any,
    ) -> None:
        super().__init__(model, **options)
        if out_of_contact is not None and not isinstance(out_of_contact, OutOfContact):
            raise InvalidInputError(
                f"out_of_contact must be OutOfContact or None, got {type(out_of_contact).__name__}"
            )
        self._out_of_contact = out_of_contact if out_of_contact and out_of_contact.active else None
        if not isinstance(gains, AdaptiveGains):
            raise InvalidInputError(f"gains must be AdaptiveGains, got {type(gains).__name__}")
        if gains.dim != model.task_dim:
            raise InvalidInputError(
                f"gains are for task dimension {gains.dim}, the model's is {model.task_dim}"
            )
        self._gains = gains
        self._P = gains.lyapunov().P
        self.warm_up()  # the compiled kernel: compiled or loaded from cache now, not in a step

    @property
    def gains(self) -> AdaptiveGains:
        return self._gains

    @property
    def law_state_size(self) -> int:
        """Length of the law's flat state vector, 3m + 2m^2."""
        return AdaptiveState.size(self._gains.dim)

    def initial_law_state(self, e0: Any, de0: Any) -> np.ndarray:
        """``e_m(0) = e(0)``, ``de_m(0) = de(0)``, integrals zero (docs/paper-reading.md)."""
        m = self._gains.dim
        e0 = self._model.check_r(e0, "e(0) [m]")
        de0 = self._model.check_r(de0, "de(0) [m/s]")
        zeros = np.zeros((m, m))
        return AdaptiveState(e0, de0, np.zeros(m), zeros, zeros).flat()

    def view(self, state: np.ndarray) -> AdaptiveState:
        """Named views into a flat controller state (or a run of them): its
        law's part (a task's states after it, if any, left out)."""
        x = np.asarray(state)
        if self.task_state_size and x.ndim and x.shape[-1] == self.state_size:
            x = x[..., : self.law_state_size]
        return AdaptiveState.view(x, self._gains.dim)

    def law(self, reference, r, dr, f, state) -> AdaptiveLawOutput:
        """:func:`adaptive_law`; the measured force enters only the torque map (and,
        with the out-of-contact option, the choice to adapt)."""
        return adaptive_law(self._gains, reference, r, dr, state, f, self._out_of_contact)

    def tracking_lyapunov(self, xi: np.ndarray, dxi: np.ndarray) -> np.ndarray:
        """``V = xᵀ P x`` with ``x = (ξ, ξ̇)``: the tracking part of the Lyapunov
        function of Theorem 1, with ``P = [[P_0, P_1], [P_1ᵀ, P_2]]`` of eq. (11)
        (:meth:`AdaptiveGains.lyapunov`) and ``ξ = e - e_m`` [m], ``ξ̇ = ė - ė_m``
        [m/s] of the error system (10). Broadcasts over leading axes; its unit
        is that of ``P`` times m². It is not monotone in general: the proof's
        full function adds the estimation errors of ``Â, B̂, ĉ``."""
        x = np.concatenate([np.asarray(xi, dtype=float), np.asarray(dxi, dtype=float)], axis=-1)
        return np.einsum("...i,ij,...j->...", x, self._P, x)

    def diagnostics(self, law: Any) -> dict[str, np.ndarray]:
        """The law's recorded quantities and :meth:`tracking_lyapunov` as ``V``."""
        recorded = {name: getattr(law, name) for name in self.DIAGNOSTICS if name != "V"}
        recorded["V"] = self.tracking_lyapunov(law.e - law.e_m, law.de - law.de_m)
        return recorded

    def parameters(self) -> dict[str, Any]:
        if self._out_of_contact is None:
            return self._gains.as_dict()
        return {**self._gains.as_dict(), "adaptation": self._out_of_contact.as_dict()}
