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

    t: np.ndarray
    """Time [s], (N,)."""
    tau: np.ndarray
    """Joint torques [N m], (N, n)."""
    r: np.ndarray
    """Tip position [m], (N, m)."""
    r_d: np.ndarray
    """Desired tip position [m], (N, m)."""
    r_e: np.ndarray
    """Constraint rest position [m], (N, m)."""
    f: np.ndarray
    """Contact force on the tip [N], (N, m)."""
    f_d: np.ndarray
    """Desired contact force [N], (N, m)."""
    e: np.ndarray
    """Position error [m], (N, m)."""
    complete: bool
    """False when the run stopped early."""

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
            f"{where}: expected a SimulationResult (or a run-like object), got "
            f"{type(run).__name__}"
        )
