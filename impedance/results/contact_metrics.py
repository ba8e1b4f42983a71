"""Contact metrics of a run on a unilateral surface: impact, bounces, force
tracking along the normal, friction and penetration.

They are part of the one summary (:class:`~impedance.results.metrics.Metrics`
holds them as ``contact`` and merges them into its row, so every table and
sweep record has them) for a run that recorded contact intervals, with ``n``
the surface's outward unit normal (``environment.normal``):

* ``f_n = nᵀ f`` [N], the normal force; ``f_t = f - f_n n`` [N], the
  tangential (friction) force; ``δ = max(0, -nᵀ (r - r_e))`` [m], the
  penetration (``r_e`` the surface's point);
* normal force error ``nᵀ (f_d - f)`` [N], for a controller that regulates a
  force (:func:`regulates_force`: its recorded parameters name an ``f_d``, the
  classical and force-tracking baselines); the adaptive law has no ``f_d``
  input (docs/paper-reading.md, eq. (6)), so its run has no ``f_n`` error
  (nan, "n/a" in the tables): the force it converges to is the surface's
  force on ``r_d`` (:mod:`~impedance.results.contact_equilibrium`).

Windows (``t₁`` the first touch, the start of the first contact interval):

==================================  =====================================================
number                              over
==================================  =====================================================
``contact_count``                   the contact intervals (events located by the simulator)
``contact_losses``                  interval ends before the run's end (after ``t₁``)
``impact_force_peak``               max ``f_n``, ``[t₁, t₁ + impact_window]``
``steady_contact_force``            median ``f_n``, ``[t₁ + impact_window, t₁ + impact_window
                                    + steady_window]`` (the steady window)
``impact_overshoot``                peak minus steady [N]; ``_ratio``: over the steady force
``force_settling_time``             from ``t₁`` to the last sample before the end of the steady
                                    window with ``|f_n - steady| > settling_band · steady``
``normal_force_error_rms``,         every sample in contact (``contact_state``)
``normal_force_error_contact_max``
``tangential_force_max``,           every sample in contact
``tangential_force_rms``
``penetration_max``                 the whole run
``path_error_rms``,                 every sample in contact: ``‖(I - n nᵀ)(r_d - r)‖``, the
``path_error_max``                  error along the surface (its part along ``n`` is the press)
``tool_misalignment_rms``,          every sample in contact: the angle [deg] between the tool
``tool_misalignment_max``           axis and ``-n`` (a pose task that follows the surface
                                    records its ``tool_axis``; nan without it)
==================================  =====================================================

Defaults: ``impact_window`` 0.5 s (:data:`IMPACT_WINDOW`), ``steady_window``
0.5 s (:data:`STEADY_WINDOW`), ``settling_band`` 5 % (:data:`SETTLING_BAND`).
A number without samples to take it over is nan (``None`` in rows); a run
that never touches has ``first_contact`` nan and zero counts.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_number, as_vector
from ..bounds import safe_norm
from ..errors import InvalidInputError

__all__ = [
    "CONTACT_COLUMNS",
    "CONTACT_COLUMN_SPECS",
    "IMPACT_WINDOW",
    "SETTLING_BAND",
    "STEADY_WINDOW",
    "SURFACE_COLUMNS",
    "ContactMetrics",
    "compute_contact_metrics",
    "regulates_force",
    "with_contact_columns",
]

IMPACT_WINDOW = 0.5
"""Length [s] of the impact window after the first touch."""
STEADY_WINDOW = 0.5
"""Length [s] of the steady window, after the impact window."""
SETTLING_BAND = 0.05
"""Relative band around the steady force of ``force_settling_time`` (5 %)."""


def regulates_force(controller_parameters: Any) -> bool:
    """True when a run's controller takes a desired force ``f_d`` as input:
    its recorded parameters name one (classical impedance, force tracking; not
    the adaptive law). The figures apply the same rule
    (:func:`impedance.plotting.contact.regulates_force`, tested equal)."""
    return isinstance(controller_parameters, dict) and "f_d" in controller_parameters


@dataclass(frozen=True, eq=False)
class ContactMetrics:
    """Contact numbers of one run (see the module docstring for the windows)."""

    first_contact: float
    """Time of the first touch ``t₁`` [s]; nan if the tip never touched."""
    contact_count: int
    """Number of contact intervals."""
    contact_losses: int
    """Contacts that ended before the run did (a bounce, or leaving the surface)."""
    impact_force_peak: float
    """max ``f_n`` in the impact window [N]."""
    steady_contact_force: float
    """Median ``f_n`` in the steady window [N]."""
    impact_overshoot: float
    """``impact_force_peak - steady_contact_force`` [N]."""
    impact_overshoot_ratio: float
    """``impact_overshoot / steady_contact_force`` (nan for a zero steady force)."""
    force_settling_time: float
    """Time after ``t₁`` [s] from which ``f_n`` stays within the band around the
    steady force until the end of the steady window; nan if it never does."""
    normal_force_error_rms: float
    """RMS of ``nᵀ (f_d - f)`` over the samples in contact [N]; nan without a
    desired force (a controller that regulates none)."""
    normal_force_error_contact_max: float
    """max ``|nᵀ (f_d - f)|`` over the samples in contact [N]; nan without ``f_d``."""
    tangential_force_max: float
    """max ``‖f_t‖`` over the samples in contact [N]."""
    tangential_force_rms: float
    """RMS of ``‖f_t‖`` over the samples in contact [N]."""
    penetration_max: float
    """max penetration ``δ`` over the run [m]."""
    path_error_rms: float = math.nan
    """RMS of the error along the surface ``‖(I - n nᵀ)(r_d - r)‖`` in contact [m]."""
    path_error_max: float = math.nan
    """max of the error along the surface in contact [m]."""
    tool_misalignment_rms: float = math.nan
    """RMS angle between the tool axis and ``-n`` in contact [deg] (nan: not recorded)."""
    tool_misalignment_max: float = math.nan
    """max angle between the tool axis and ``-n`` in contact [deg] (nan: not recorded)."""
    impact_window: float = IMPACT_WINDOW
    """[s]."""
    steady_window: float = STEADY_WINDOW
    """[s]."""
    settling_band: float = SETTLING_BAND
    """Relative band of ``force_settling_time``."""

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly: floats and ints, nan as ``None``."""
        return {f.name: _clean(getattr(self, f.name)) for f in dataclasses.fields(self)}

    def row(self) -> dict[str, Any]:
        """The entries a table or sweep row gets (the window lengths prefixed ``contact_``)."""
        values = self.as_dict()
        for name in ("impact_window", "steady_window", "settling_band"):
            values[f"contact_{name}"] = values.pop(name)
        return values


def _clean(value: Any) -> Any:
    if isinstance(value, int | bool):
        return value
    value = float(value)
    return value if math.isfinite(value) else None


def compute_contact_metrics(
    t: np.ndarray,
    r: np.ndarray,
    r_e: np.ndarray,
    f: np.ndarray,
    f_d: np.ndarray | None,
    normal: Any,
    contact_state: np.ndarray,
    contact_intervals: np.ndarray,
    *,
    penetration: np.ndarray | None = None,
    r_d: np.ndarray | None = None,
    tool_axis: np.ndarray | None = None,
    impact_window: float = IMPACT_WINDOW,
    steady_window: float = STEADY_WINDOW,
    settling_band: float = SETTLING_BAND,
) -> ContactMetrics:
    """:class:`ContactMetrics` of a run: time ``t`` [s] (N,), tip position ``r``
    and the surface's point ``r_e`` [m] (N, m), contact force ``f`` and its
    target ``f_d`` [N] (N, m), the surface's outward ``normal`` (m,) or, on a
    curved surface, the unit normal at each sample (N, m) with the tool's
    ``penetration`` [m] (N,) (:func:`~impedance.results.contact_frame.contact_frame`),
    the contact state (N,) and intervals (K, 2) [s] the simulator recorded;
    ``r_d`` [m] (N, m), the desired position (the path error; ``None``: nan) and
    ``tool_axis`` (N, 3), the tool's unit axis (the misalignment; ``None``: nan)."""
    m = r.shape[1]
    if np.ndim(normal) == 2:  # a curved surface: unit normals per sample, given
        n = np.asarray(normal, dtype=float)
    else:
        n = as_vector(normal, m, "contact metrics: normal")
        length = safe_norm(n)  # without overflow for entries near 1e308
        if not length > 0.0:
            raise InvalidInputError(f"contact metrics: normal must be nonzero, got {n.tolist()}")
        n = n / length
    impact = as_number(impact_window, "impact_window", low=0.0, strict_low=True, unit="[s]")
    steady = as_number(steady_window, "steady_window", low=0.0, strict_low=True, unit="[s]")
    band = as_number(settling_band, "settling_band", low=0.0, strict_low=True)
    f_n = np.einsum("ij,ij->i", f, np.broadcast_to(n, f.shape))
    tangential = np.linalg.norm(f - f_n[:, None] * n, axis=1)
    if f_d is None:
        error = np.full(len(t), math.nan)
    else:
        error = np.einsum("ij,ij->i", f_d - f, np.broadcast_to(n, f.shape))
    depth = np.maximum((r_e - r) @ n, 0.0) if penetration is None else penetration
    inside = np.asarray(contact_state, dtype=bool)
    spans = np.asarray(contact_intervals, dtype=float).reshape(-1, 2)
    nan = math.nan
    count = len(spans)
    first = float(spans[0, 0]) if count else nan
    losses = int(np.sum(spans[:, 1] < t[-1])) if count else 0
    peak = steady_force = settle = nan
    if count:
        in_impact = (t >= first) & (t <= first + impact)
        steady_end = first + impact + steady
        in_steady = (t > first + impact) & (t <= steady_end)
        peak = _max(f_n[in_impact])
        steady_force = float(np.median(f_n[in_steady])) if np.any(in_steady) else nan
        settle = _settling(t, f_n, first, steady_end, steady_force, band)
    overshoot = peak - steady_force
    ratio = overshoot / steady_force if steady_force > 0.0 else nan
    return ContactMetrics(
        first_contact=first,
        contact_count=count,
        contact_losses=losses,
        impact_force_peak=peak,
        steady_contact_force=steady_force,
        impact_overshoot=overshoot,
        impact_overshoot_ratio=ratio,
        force_settling_time=settle,
        normal_force_error_rms=_rms(error[inside]),
        normal_force_error_contact_max=_max(np.abs(error[inside])),
        tangential_force_max=_max(tangential[inside]),
        tangential_force_rms=_rms(tangential[inside]),
        penetration_max=float(np.max(depth)),
        **_surface_numbers(r, r_d, tool_axis, np.broadcast_to(n, f.shape), inside),
        impact_window=impact,
        steady_window=steady,
        settling_band=band,
    )


def _surface_numbers(
    r: np.ndarray,
    r_d: np.ndarray | None,
    tool_axis: np.ndarray | None,
    n: np.ndarray,
    inside: np.ndarray,
) -> dict[str, float]:
    """The path error along the surface [m] and the tool's misalignment with
    ``-n`` [deg] over the samples in contact (nan for what is not given)."""
    out: dict[str, float] = {}
    if r_d is not None:
        e = np.asarray(r_d, dtype=float) - r
        along = e - np.einsum("ij,ij->i", e, n)[:, None] * n
        size = np.linalg.norm(along, axis=1)[inside]
        out |= {"path_error_rms": _rms(size), "path_error_max": _max(size)}
    if tool_axis is not None and np.shape(tool_axis) == n.shape:
        axis = np.asarray(tool_axis, dtype=float)
        cos = -np.einsum("ij,ij->i", axis, n) / np.linalg.norm(axis, axis=1)
        angle = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))[inside]
        out |= {"tool_misalignment_rms": _rms(angle), "tool_misalignment_max": _max(angle)}
    return out


def _max(values: np.ndarray) -> float:
    return float(np.max(values)) if values.size else math.nan


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(values**2))) if values.size else math.nan


def _settling(
    t: np.ndarray, f_n: np.ndarray, start: float, end: float, target: float, band: float
) -> float:
    """Time after ``start`` [s] from which ``|f_n - target| <= band target`` holds
    up to ``end``; nan if the last sample before ``end`` is outside the band."""
    if not (target > 0.0):
        return math.nan
    window = (t >= start) & (t <= end)
    outside = np.flatnonzero(window & (np.abs(f_n - target) > band * target))
    if outside.size == 0:
        return 0.0
    k = int(outside[-1])
    if k + 1 >= len(t) or t[k + 1] > end:
        return math.nan
    return float(t[k + 1] - start)


CONTACT_COLUMN_SPECS: tuple[tuple[str, str, str, str, float, str], ...] = (
    ("first_contact", "first touch", "s", "run", 1.0, "never"),
    ("contact_losses", "contact losses", "", "touch", 1.0, "n/a"),
    ("impact_force_peak", "f_n max", "N", "impact", 1.0, "n/a"),
    ("steady_contact_force", "f_n median", "N", "steady", 1.0, "n/a"),
    ("impact_overshoot", "f_n overshoot", "N", "impact", 1.0, "n/a"),
    ("force_settling_time", "f_n settling (5 %)", "s", "touch", 1.0, "never"),
    ("normal_force_error_rms", "f_n error rms", "N", "contact", 1.0, "n/a"),
    ("normal_force_error_contact_max", "f_n error max", "N", "contact", 1.0, "n/a"),
    ("tangential_force_max", "‖f_t‖ max", "N", "contact", 1.0, "n/a"),
    ("penetration_max", "penetration max", "mm", "run", 1e3, "n/a"),
    ("path_error_rms", "path error rms", "mm", "contact", 1e3, "n/a"),
    ("path_error_max", "path error max", "mm", "contact", 1e3, "n/a"),
    ("tool_misalignment_rms", "tool ∠ −n rms", "deg", "contact", 1.0, "n/a"),
    ("tool_misalignment_max", "tool ∠ −n max", "deg", "contact", 1.0, "n/a"),
)
"""The contact columns of the tables (:class:`~impedance.results.tables.Column`'s
fields): key, quantity, unit, span (the windows of the module docstring),
scale, text of an empty cell."""

CONTACT_COLUMNS = tuple(spec[0] for spec in CONTACT_COLUMN_SPECS)
"""Keys of the contact columns, in table order."""

SURFACE_COLUMNS = (
    "path_error_rms",
    "path_error_max",
    "tool_misalignment_rms",
    "tool_misalignment_max",
)
"""The contact columns shown only when a row has them (a curved surface, a
pose task that follows it)."""


def with_contact_columns(columns: tuple[str, ...], rows: list[dict[str, Any]]) -> tuple[str, ...]:
    """``columns`` followed by the contact columns when a row has contact
    metrics (rows without them get empty cells: their keys set to ``None``)."""
    if not any("contact_losses" in row for row in rows):
        return columns
    shown = [
        key
        for key in CONTACT_COLUMNS
        if key not in SURFACE_COLUMNS or any(row.get(key) is not None for row in rows)
    ]
    for row in rows:
        for key in shown:
            row.setdefault(key, None)
    return (*columns, *(key for key in shown if key not in columns))
