"""The one summary of a run: tracking, force and torque numbers over documented windows.

:func:`compute_metrics` is a plain function of a run's arrays; every table of
the package (a run's, a comparison's, a sweep's) shows columns of its
:class:`Metrics` (:mod:`impedance.results.tables`), and sweeps store
:meth:`Metrics.row`. ‖·‖ is the Euclidean norm over the task axes.

Windows: ``*_max``, ``*_rms`` and the normal-force error are over the
evaluation window (default: the last :data:`DEFAULT_WINDOW` seconds of the
run, or all of it when shorter); ``*_peak``, ``*_bound``, ``*_final`` and the
settling time over the whole run.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_number, readonly
from ..errors import InvalidInputError

__all__ = ["DEFAULT_WINDOW", "SETTLING_TOLERANCE", "Metrics", "compute_metrics", "resolve_window"]

SETTLING_TOLERANCE = 1e-3
"""Default ‖e‖ threshold [m] of :attr:`Metrics.settling_time` (1 mm)."""

DEFAULT_WINDOW = 5.0
"""Length [s] of the default evaluation window: the run's last 5 s."""


@dataclass(frozen=True, eq=False)
class Metrics:
    """Summary numbers of one run (see the module docstring for the windows)."""

    window: tuple[float, float]
    """Evaluation window ``(t0, t1)`` [s]."""
    position_error_max: float
    """max ‖e‖ over the window [m]."""
    position_error_rms: float
    """RMS of ‖e‖ over the window [m] (time-weighted, trapezoidal rule)."""
    position_error_peak: float
    """max ‖e‖ over the whole run [m]."""
    position_error_final: float
    """‖e‖ at the last sample [m]."""
    settling_time: float
    """First time [s] after which ‖e‖ stays below ``settling_tolerance``; nan if never."""
    force_error_max: np.ndarray
    """max |f_d - f| per task axis over the window [N], (m,)."""
    force_error_bound: float
    """max ‖f_d - f‖ over the whole run [N] (the bound of eq. (24))."""
    normal_force_error: float
    """max |nᵀ (f_d - f)| over the window [N] along the unit constraint normal
    ``n``; nan when no normal was given."""
    torque_peak: np.ndarray
    """max |tau| per joint over the whole run [N m], (n,)."""
    settling_tolerance: float = SETTLING_TOLERANCE
    """‖e‖ threshold of ``settling_time`` [m]."""
    complete: bool = True
    """False when the run stopped early (the numbers are of the part that ran)."""
    message: str = ""
    """Why the run stopped early, or ``""``."""
    contact: Any = None
    """The contact metrics of a run on a unilateral surface
    (:class:`~impedance.results.contact_metrics.ContactMetrics`), else ``None``."""

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly copy: floats and lists of floats; nan becomes ``None``
        (``contact``: its own ``as_dict``, or ``None``)."""
        out = {
            f.name: _clean(getattr(self, f.name))
            for f in dataclasses.fields(self)
            if f.name != "contact"
        }
        out["contact"] = None if self.contact is None else self.contact.as_dict()
        return out

    def row(self) -> dict[str, Any]:
        """The flat row of the tables and sweep records: every number in SI units
        (nan as ``None``, per-axis values as lists), ``window_start``,
        ``window_end`` [s], ``complete`` and ``message``, and the contact
        metrics' entries when there are some."""
        values = self.as_dict()
        start, end = values.pop("window")
        values.pop("contact")
        contact = {} if self.contact is None else self.contact.row()
        return {**values, **contact, "window_start": start, "window_end": end}

    @classmethod
    def failed(cls, message: str) -> Metrics:
        """The metrics of a run that could not start: every number nan."""
        nan, empty = math.nan, np.full(0, math.nan)
        return cls(
            window=(nan, nan),
            position_error_max=nan,
            position_error_rms=nan,
            position_error_peak=nan,
            position_error_final=nan,
            settling_time=nan,
            force_error_max=empty,
            force_error_bound=nan,
            normal_force_error=nan,
            torque_peak=empty,
            complete=False,
            message=message,
        )


def _clean(value: Any) -> Any:
    if isinstance(value, bool | str):
        return value
    if isinstance(value, np.ndarray | tuple | list):
        return [_clean(v) for v in value]
    value = float(value)
    return value if math.isfinite(value) else None


def resolve_window(t: np.ndarray, window: Any = None) -> tuple[float, float]:
    """``window`` as a pair ``(t0, t1)`` [s] with a sample inside; by default the
    last :data:`DEFAULT_WINDOW` s of ``t``. Raises :class:`InvalidInputError`."""
    if window is None:
        t1 = float(t[-1])
        return max(float(t[0]), t1 - DEFAULT_WINDOW), t1
    try:
        t0, t1 = (float(v) for v in window)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"metrics: window must be a pair (t0, t1) of times [s], got {window!r}"
        ) from None
    if not (math.isfinite(t0) and math.isfinite(t1) and t0 <= t1):
        raise InvalidInputError(f"metrics: window must be finite with t0 <= t1, got ({t0}, {t1})")
    if not np.any((t >= t0) & (t <= t1)):
        raise InvalidInputError(
            f"metrics: window ({t0:.6g}, {t1:.6g}) s holds no sample; the run covers "
            f"[{t[0]:.6g}, {t[-1]:.6g}] s"
        )
    return t0, t1


def compute_metrics(
    t: np.ndarray,
    e: np.ndarray,
    f: np.ndarray,
    f_d: np.ndarray,
    tau: np.ndarray,
    *,
    window: Any = None,
    settling_tolerance: float = SETTLING_TOLERANCE,
    normal: Any = None,
    complete: bool = True,
    message: str = "",
) -> Metrics:
    """:class:`Metrics` of a run's time ``t`` [s] (N,), position error ``e`` [m]
    (N, m), contact force ``f`` and its target ``f_d`` [N] (N, m), torques
    ``tau`` [N m] (N, n). ``normal`` is the constraint normal for the
    normal-force error (normalised here; ``None``: that number is nan)."""
    t0, t1 = resolve_window(t, window)
    tol = as_number(
        settling_tolerance, "metrics: settling_tolerance", low=0.0, strict_low=True, unit="[m]"
    )
    inside = (t >= t0) & (t <= t1)
    e_norm = np.linalg.norm(e, axis=1)
    force_err = f_d - f
    e_win, t_win = e_norm[inside], t[inside]
    if t_win.size > 1:
        sq = e_win**2
        mean_sq = np.sum(0.5 * (sq[1:] + sq[:-1]) * np.diff(t_win)) / (t_win[-1] - t_win[0])
    else:
        mean_sq = e_win[0] ** 2
    normal_error = math.nan
    if normal is not None:
        try:
            n = np.asarray(normal, dtype=float)
        except (TypeError, ValueError):
            n = np.full(0, math.nan)
        length = float(np.linalg.norm(n)) if n.shape == (e.shape[1],) else math.nan
        if not (math.isfinite(length) and length > 0.0):
            raise InvalidInputError(
                f"metrics: normal must be a nonzero vector of {e.shape[1]} numbers, got {normal!r}"
            )
        normal_error = float(np.max(np.abs(force_err[inside] @ (n / length))))
    return Metrics(
        window=(t0, t1),
        position_error_max=float(np.max(e_win)),
        position_error_rms=float(np.sqrt(mean_sq)),
        position_error_peak=float(np.max(e_norm)),
        position_error_final=float(e_norm[-1]),
        settling_time=settling_time(t, e_norm, tol),
        force_error_max=readonly(np.max(np.abs(force_err[inside]), axis=0)),
        force_error_bound=float(np.max(np.linalg.norm(force_err, axis=1))),
        normal_force_error=normal_error,
        torque_peak=readonly(np.max(np.abs(tau), axis=0)),
        settling_tolerance=tol,
        complete=bool(complete),
        message=str(message),
    )


def settling_time(t: np.ndarray, e_norm: np.ndarray, tol: float) -> float:
    """First time [s] after which ``e_norm`` stays below ``tol``; linear
    interpolation between the last sample at or above ``tol`` and the next one.
    ``t[0]`` if every sample is below, ``nan`` if the last one is not."""
    above = np.flatnonzero(e_norm >= tol)
    if above.size == 0:
        return float(t[0])
    k = int(above[-1])
    if k == t.size - 1:
        return math.nan
    e0, e1 = e_norm[k], e_norm[k + 1]
    s = (e0 - tol) / (e0 - e1)  # e0 >= tol > e1, so 0 <= s < 1
    return float(t[k] + s * (t[k + 1] - t[k]))
