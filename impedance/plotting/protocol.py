"""What the figures read of a run: the :class:`RunLike` protocol.

The plotting layer draws anything shaped like a run, so it sits below the
result container and never imports it; a
:class:`~impedance.results.result.SimulationResult` is one.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..errors import InvalidInputError

__all__ = ["RunLike", "check_run"]


@runtime_checkable
class RunLike(Protocol):
    """The arrays (time along axis 0, SI units) and labels the figures use."""

    @property
    def t(self) -> np.ndarray:
        """Time [s], (N,)."""
        ...

    @property
    def tau(self) -> np.ndarray:
        """Joint torques [N m], (N, n)."""
        ...

    @property
    def r(self) -> np.ndarray:
        """Tip position [m], (N, m)."""
        ...

    @property
    def r_d(self) -> np.ndarray:
        """Desired tip position [m], (N, m)."""
        ...

    @property
    def r_e(self) -> np.ndarray:
        """Constraint rest position [m], (N, m)."""
        ...

    @property
    def f(self) -> np.ndarray:
        """Contact force on the tip [N], (N, m)."""
        ...

    @property
    def f_d(self) -> np.ndarray:
        """Desired contact force [N], (N, m)."""
        ...

    @property
    def e(self) -> np.ndarray:
        """Position error [m], (N, m)."""
        ...

    @property
    def complete(self) -> bool:
        """False when the run stopped early."""
        ...

    @property
    def diagnostics(self) -> Mapping[str, np.ndarray]:
        """The controller's recorded quantities by name (``A_hat``, ``c_hat``, ``e_m`` ...)."""
        ...

    @property
    def name(self) -> str: ...

    @property
    def task_axes(self) -> tuple[str, ...]: ...

    @property
    def named_axes(self) -> bool:
        """True when the task axes are world axes (``x``, ``y`` ...), not numbers."""
        ...

    @property
    def task_dim(self) -> int: ...

    @property
    def n_joints(self) -> int: ...


def check_run(run: Any, where: str) -> None:
    """Raise :class:`~impedance.errors.InvalidInputError` unless ``run`` is :class:`RunLike`."""
    if not isinstance(run, RunLike):
        raise InvalidInputError(
            f"{where}: expected a SimulationResult (or a run-like object), got {type(run).__name__}"
        )
