"""The one summary of a run: tracking, force and torque numbers, each over one
documented span of time.

:func:`compute_metrics` is a plain function of a run's arrays; every table of
the package (a run's, a comparison's, a sweep's) shows columns of its
:class:`Metrics` (:mod:`impedance.results.tables`), and sweeps store
:meth:`Metrics.row`. ‖·‖ is the Euclidean norm over the task axes.

Every number says its span in its name:

* ``*_window``: over the **evaluation window** ``(t0, t1)`` (default: the
  last :data:`DEFAULT_WINDOW` seconds of the run, or all of it when shorter);
* ``*_run``: over the **whole run**, from its first sample. At ``t = 0`` the
  force error is set by the initial state alone (``f_d - K_e (r_e(0) - r(0))``,
  12.75 N on the paper's scenario, whatever the controller), so the whole-run
  force maximum is a separate number, eq. (24)'s bound, not a comparison of
  controllers;
* ``position_error_final``: at the run's **last sample**;
* ``settling_time``: read over the **whole run**.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_number, readonly
from ..bounds import safe_norm
from ..errors import InvalidInputError

__all__ = ["DEFAULT_WINDOW", "SETTLING_TOLERANCE", "Metrics", "compute_metrics", "resolve_window"]

SETTLING_TOLERANCE = 1e-3
"""Default ‖e‖ threshold [m] of :attr:`Metrics.settling_time` (1 mm)."""

DEFAULT_WINDOW = 5.0
"""Length [s] of the default evaluation window: the run's last 5 s."""


_RENAMED = {
    "position_error_max": "position_error_max_window",
    "position_error_rms": "position_error_rms_window",
    "position_error_peak": "position_error_max_run",
    "force_error_max": "force_error_max_window",
    "force_error_bound": "force_error_norm_max_run",
    "normal_force_error": "normal_force_error_max_window",
    "torque_peak": "torque_max_run",
}
"""Names of earlier versions, which did not say their span, and the new names."""


@dataclass(frozen=True, eq=False)
class Metrics:
    """Summary numbers of one run; the suffix of a name is its span (see the
    module docstring): ``_window`` the evaluation window, ``_run`` the whole run."""

    window: tuple[float, float]
    """Evaluation window ``(t0, t1)`` [s]."""
    position_error_max_window: float
    """max ‖e‖ over the window [m]."""
    position_error_rms_window: float
    """RMS of ‖e‖ over the window [m] (time-weighted, trapezoidal rule)."""
    force_error_max_window: np.ndarray
    """max ``|f_d - f|`` per task axis over the window [N], (m,)."""
    force_error_norm_max_window: float
    """max ‖f_d - f‖ over the window [N]."""
    normal_force_error_max_window: float
    """max ``|nᵀ (f_d - f)|`` over the window [N] along the unit constraint normal
    ``n`` (on a unilateral surface the surface's normal at each sample); nan
    when no normal was given, or on a surface for a controller without ``f_d``."""
    torque_max_window: np.ndarray
    """max ``|τ|`` per joint over the window [N m], (n,)."""
    position_error_max_run: float
    """max ‖e‖ over the whole run [m]."""
    force_error_norm_max_run: float
    """max ‖f_d - f‖ over the whole run [N]: the bound of eq. (24), usually set
    at t = 0 by the initial state."""
    torque_max_run: np.ndarray
    """max ``|τ|`` per joint over the whole run [N m], (n,)."""
    position_error_final: float
    """‖e‖ at the run's last sample [m]."""
    settling_time: float
    """First time [s] after which ‖e‖ stays below ``settling_tolerance``, over
    the whole run; nan if never."""
    settling_tolerance: float = SETTLING_TOLERANCE
    """‖e‖ threshold of ``settling_time`` [m]."""
    complete: bool = True
    """False when the run stopped early (the numbers are of the part that ran)."""
    message: str = ""
    """Why the run stopped early, or ``""``."""
    contact: Any = None
    """The contact metrics of a run on a unilateral surface
    (:class:`~impedance.results.contact_metrics.ContactMetrics`), else ``None``."""
    saturated_run: str = ""
    """Which actuators saturated (:meth:`SaturationRecord.cell
    <impedance.results.saturation.SaturationRecord.cell>`: ``"no"``, or e.g.
    ``"j2 12 %"``); ``""`` for a run without effort limits."""

    def __getattr__(self, name: str) -> Any:
        """The names of earlier versions, with a :class:`DeprecationWarning`."""
        new = _RENAMED.get(name)
        if new is None:
            raise AttributeError(f"Metrics has no attribute {name!r}")
        warnings.warn(
            f"Metrics.{name} is deprecated: use Metrics.{new} (the name says its span)",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(self, new)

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
            position_error_max_window=nan,
            position_error_rms_window=nan,
            force_error_max_window=empty,
            force_error_norm_max_window=nan,
            normal_force_error_max_window=nan,
            torque_max_window=empty,
            position_error_max_run=nan,
            force_error_norm_max_run=nan,
            torque_max_run=empty,
            position_error_final=nan,
            settling_time=nan,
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
    normal-force error (normalised here; ``None``: that number is nan), or a
    surface's unit normal at every sample (N, m), its contact frame."""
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
    if normal is not None and np.ndim(normal) == 2 and np.shape(normal) == e.shape:
        # a surface's unit normal at each sample (its contact frame)
        along = np.einsum("ij,ij->i", force_err[inside], np.asarray(normal, dtype=float)[inside])
        normal_error = float(np.max(np.abs(along)))
    elif normal is not None:
        try:
            n = np.asarray(normal, dtype=float)
        except (TypeError, ValueError):
            n = np.full(0, math.nan)
        length = safe_norm(n) if n.shape == (e.shape[1],) else math.nan
        if not (math.isfinite(length) and length > 0.0):
            raise InvalidInputError(
                f"metrics: normal must be a nonzero vector of {e.shape[1]} numbers, got {normal!r}"
            )
        normal_error = float(np.max(np.abs(force_err[inside] @ (n / length))))
    force_norm = np.linalg.norm(force_err, axis=1)
    torque = np.abs(tau)
    return Metrics(
        window=(t0, t1),
        position_error_max_window=float(np.max(e_win)),
        position_error_rms_window=float(np.sqrt(mean_sq)),
        force_error_max_window=readonly(np.max(np.abs(force_err[inside]), axis=0)),
        force_error_norm_max_window=float(np.max(force_norm[inside])),
        normal_force_error_max_window=normal_error,
        torque_max_window=readonly(np.max(torque[inside], axis=0)),
        position_error_max_run=float(np.max(e_norm)),
        force_error_norm_max_run=float(np.max(force_norm)),
        torque_max_run=readonly(np.max(torque, axis=0)),
        position_error_final=float(e_norm[-1]),
        settling_time=settling_time(t, e_norm, tol),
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
