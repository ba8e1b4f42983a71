"""How far an axis spans: floors that keep round-off from being magnified.

A run's signals carry the integrator's round-off (``rtol`` 5e-8, and 1e-16
relative in the arithmetic). Left to matplotlib, an axis over a signal that is
constant to round-off spans 1e-14 and labels its ticks ``1e-10+4.5e-1``: the
noise is drawn as if it were the signal. Every axes of every figure of the
package goes through :func:`fit_axes`, which applies two rules:

* **Span floor.** A linear axis never spans less than
  ``max(SPAN_FLOORS[unit], RELATIVE_SPAN_FLOOR * scale)``, where ``unit`` is
  read from the axis label (``"x [m]"`` gives ``"m"``) and ``scale`` is the
  largest magnitude the axis shows (or a magnitude given: the gains figure
  draws the *changes* of ``Â``, so its scale is ``Â`` itself). The absolute
  floors are 1 µm for positions (a thousandth of the 1 mm error band),
  1 mN for forces and torques, 1e-6 for gains and anything else; the relative
  one, 1e-6, is twenty times the integrator's ``rtol``. An axis whose view
  (the data with matplotlib's margins, or limits a figure set) spans less is
  *flat*: its data, constant to round-off, are drawn as a flat line in the
  middle of ``±max(floor, FLAT_RELATIVE_HALF_SPAN * |value|)`` (so 0.45 m
  reads 0.4496 ... 0.4504, not 0.45 ± 1e-13), with a note saying so.
* **No offset notation.** Tick labels are plain numbers (``useOffset`` off;
  below 1e-3 as multiples of a power of ten written above the axis,
  :data:`POWER_LIMITS`); log axes label their ticks as plain text ``1e-03``
  (no mathtext: it takes twice as long to draw) and show at least one decade
  and at most :data:`LOG_DECADES` below the top (:func:`floor_log_axis`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import Any, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.ticker import (
    LogFormatter,
    LogLocator,
    NullFormatter,
    NullLocator,
    ScalarFormatter,
)

__all__ = [
    "DEFAULT_SPAN_FLOOR",
    "FLAT_RELATIVE_HALF_SPAN",
    "LOG_DECADES",
    "NOTE",
    "POWER_LIMITS",
    "RELATIVE_SPAN_FLOOR",
    "SPAN_FLOORS",
    "AxisFit",
    "fit_axes",
    "fit_axis",
    "floor_log_axis",
    "span_floor",
    "unit_of",
]

RELATIVE_SPAN_FLOOR = 1e-6
"""An axis spans at least this fraction of the largest magnitude it shows."""
SPAN_FLOORS: dict[str, float] = {"m": 1e-6, "mm": 1e-3, "N": 1e-3, "N m": 1e-3, "s": 1e-6}
"""The absolute span floor of a linear axis by the unit in its label."""
DEFAULT_SPAN_FLOOR = 1e-6
"""The absolute span floor of any other unit (gains [1/s], [1/s²], [m/s²]; no unit)."""
FLAT_RELATIVE_HALF_SPAN = 1e-3
"""A flat signal of value ``v`` is drawn in ``v ± max(floor, 1e-3 |v|)``."""
LOG_DECADES = 6
"""A log axis shows at most this many decades below its largest value: smaller
values are round-off of the integration (``rtol`` 5e-8), not signal."""
MINOR_TICK_DECADES = 3
"""A log axis over more decades has no minor ticks (they would be a dense
comb, and each tick costs ~1 ms to draw)."""
POWER_LIMITS = (-3, 4)
"""Ticks below 1e-3 or from 1e4 are labelled as multiples of a power of ten
written above the axis (``1e-5``): short labels, the value read directly."""
NOTE: dict[str, Any] = {"fontsize": "x-small", "color": "0.35"}
"""Style of a note written inside an axes (flat signal, log floor)."""

_UNIT = re.compile(r"\[([^\[\]]*)\]\s*$")


class AxisFit(NamedTuple):
    """What :func:`fit_axis` found and did for one axis."""

    low: float
    """Lower view limit before the fit (NaN on a log axis)."""
    high: float
    """Upper view limit before the fit."""
    floor: float
    """The span floor applied (NaN when none applies)."""
    flat: bool
    """True when the data spanned less than the floor and were centred."""


def unit_of(label: str) -> str:
    """The unit in the trailing brackets of an axis label, mathtext removed:
    ``"$x$ [m]"`` gives ``"m"``, ``"[1/s$^2$]"`` gives ``"1/s^2"``, no brackets ``""``."""
    match = _UNIT.search(label)
    return match.group(1).replace("$", "").strip() if match else ""


def span_floor(unit: str, scale: float) -> float:
    """``max(SPAN_FLOORS.get(unit, DEFAULT_SPAN_FLOOR), RELATIVE_SPAN_FLOOR * |scale|)``."""
    absolute = SPAN_FLOORS.get(unit, DEFAULT_SPAN_FLOOR)
    return max(absolute, RELATIVE_SPAN_FLOOR * abs(float(scale)))


def _axis(ax: Axes, which: str) -> Axis:
    return ax.xaxis if which == "x" else ax.yaxis


def _plain_ticks(axis: Axis, log: bool) -> None:
    if log:
        axis.set_major_locator(LogLocator(numticks=8))
        axis.set_major_formatter(LogFormatter())
        low, high = axis.get_view_interval()
        few = low > 0 and high / low <= 10.0**MINOR_TICK_DECADES
        axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)) if few else NullLocator())
        axis.set_minor_formatter(NullFormatter())
        return
    formatter = axis.get_major_formatter()
    if isinstance(formatter, ScalarFormatter):
        formatter.set_useOffset(False)
        formatter.set_powerlimits(POWER_LIMITS)


def fit_axis(
    ax: Axes, which: str = "y", *, unit: str | None = None, scale: float | None = None
) -> AxisFit:
    """Apply the module's rules to axis ``which`` (``"x"`` or ``"y"``) of ``ax``:
    plain tick labels, and on a linear axis the span floor for ``unit``
    (default: read from the axis label) and ``scale`` (default: the largest
    magnitude of the view limits). An axis whose view (the data and
    matplotlib's margins, or limits set) spans less is centred on the floor's
    span, with a note in the axes' top left for a y axis."""
    axis = _axis(ax, which)
    log = axis.get_scale() == "log"
    _plain_ticks(axis, log)
    if log:
        return AxisFit(np.nan, np.nan, np.nan, False)
    low, high = sorted(ax.get_xlim() if which == "x" else ax.get_ylim())
    if unit is None:
        unit = unit_of(axis.get_label_text())
    floor = span_floor(unit, max(abs(low), abs(high)) if scale is None else scale)
    if high - low >= floor:
        return AxisFit(low, high, floor, False)
    centre = 0.5 * (low + high)
    half = max(floor, FLAT_RELATIVE_HALF_SPAN * abs(centre))
    (ax.set_xlim if which == "x" else ax.set_ylim)(centre - half, centre + half)
    if which == "y":
        ax.text(
            0.01,
            0.97,
            f"flat: varies by less than {floor:.0e}{' ' + unit if unit else ''}",
            ha="left",
            va="top",
            transform=ax.transAxes,
            **NOTE,
        )
    return AxisFit(low, high, floor, True)


def fit_axes(ax: Axes, *, scale: float | None = None) -> tuple[AxisFit, AxisFit]:
    """:func:`fit_axis` on the x and the y axis of ``ax`` (``scale`` for y);
    on a 3-D axes only the plain tick labels (the path figure sets its limits)."""
    if ax.name == "3d":
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # type: ignore[attr-defined]
            _plain_ticks(axis, log=False)
        none = AxisFit(np.nan, np.nan, np.nan, False)
        return none, none
    return fit_axis(ax, "x"), fit_axis(ax, "y", scale=scale)


def floor_log_axis(
    ax: Axes, values: Iterable[np.ndarray], unit: str = "", *, decades: int = LOG_DECADES
) -> None:
    """A log y axis from the largest positive value down ``decades`` decades
    (:data:`LOG_DECADES`; twice that for a quadratic quantity), or to the
    smallest positive value when higher; a note in the axes says when values
    lie below the floor. Linear when nothing is positive."""
    data = [np.asarray(v, dtype=float).ravel() for v in values]
    positive = np.concatenate([d[np.isfinite(d) & (d > 0.0)] for d in data] or [np.zeros(0)])
    if positive.size == 0:
        return
    top = float(positive.max())
    floor = top * 10.0**-decades
    bottom = max(float(positive.min()), floor)
    if bottom >= top / 10.0:  # at least one decade shown
        bottom, top = min(bottom, top) / 10.0**0.5, top * 10.0**0.5
    ax.set_yscale("log")
    ax.set_ylim(bottom / 1.5, top * 1.5)
    if float(positive.min()) < floor:
        ax.text(
            0.99,
            0.02,
            f"floored at {bottom:.0e}{' ' + unit if unit else ''} ({decades} decades "
            "below the top): smaller values are round-off",
            ha="right",
            va="bottom",
            transform=ax.transAxes,
            **NOTE,
        )
