"""Long time series reduced to what a figure can show: min/max per pixel column.

A figure column of pixels shows a vertical stroke from the smallest to the
largest value drawn in it; more samples than columns add nothing but drawing
time. :func:`min_max_decimate` keeps, per column of the time axis, the samples
at the column's minimum and maximum (in time order), and the first and last
sample of the series: every extreme is kept exactly, so a peak, a spike or
an impact's overshoot is drawn as tall as it is. :func:`plot_series` draws
a series so reduced to the width of its axes at :data:`PIXELS_PER_INCH`
(the default resolution of :func:`~impedance.plotting.save.save_figure`);
every time-series figure of the package draws through it.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D

from ..errors import InvalidInputError

__all__ = ["PIXELS_PER_INCH", "Polyline", "axes_pixels", "min_max_decimate", "plot_series"]

PIXELS_PER_INCH = 150
"""The resolution [pixel/in] a time axis is reduced to (``save_figure``'s default dpi)."""


class Polyline(NamedTuple):
    """A decimated series: the kept samples of ``t`` [s] and ``y``, in time order."""

    t: np.ndarray
    y: np.ndarray


def min_max_decimate(t: np.ndarray, y: np.ndarray, pixels: int) -> Polyline:
    """The samples of ``y(t)`` at each pixel column's minimum and maximum, in
    time order, with the first and last sample.

    ``t`` (N,) is non-decreasing; ``y`` (N,) may hold NaN (a gap): a column
    with a NaN keeps all its samples, so gaps stay where they are. The span
    ``t[0] ... t[-1]`` is cut into ``pixels`` equal columns. A series of at
    most ``2 * pixels`` samples (at most what the reduction would keep) is
    returned unchanged (the same arrays), as is one whose time does not
    increase. Raises :class:`~impedance.errors.InvalidInputError` for
    mismatched or non-1-D arrays or ``pixels < 1``.
    """
    t = np.asarray(t)
    y = np.asarray(y)
    if t.ndim != 1 or y.shape != t.shape:
        raise InvalidInputError(
            f"min_max_decimate: t and y must be 1-D of one length, got shapes {t.shape} "
            f"and {y.shape}"
        )
    if isinstance(pixels, bool) or not isinstance(pixels, int | np.integer) or pixels < 1:
        raise InvalidInputError(f"min_max_decimate: pixels must be an int >= 1, got {pixels!r}")
    n = t.size
    span = float(t[-1] - t[0]) if n else 0.0
    if n <= 2 * pixels or not span > 0.0 or bool(np.any(np.diff(t) < 0)):
        return Polyline(t, y)
    column = np.minimum(((t - t[0]) * (pixels / span)).astype(np.intp), pixels - 1)
    nan = np.isnan(y)
    # within each column, samples by value: the group's first is its min, last its max
    order = np.lexsort((np.where(nan, np.inf, y), column))
    ordered = column[order]
    first = np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])
    last = np.r_[first[1:] - 1, n - 1]
    keep = np.zeros(n, dtype=bool)
    keep[order[first]] = True
    keep[order[last]] = True
    keep[[0, n - 1]] = True
    if nan.any():
        gappy = np.zeros(pixels, dtype=bool)
        gappy[column[nan]] = True
        keep |= gappy[column]
    return Polyline(t[keep], y[keep])


def axes_pixels(ax: Axes) -> int:
    """The width of ``ax`` in pixels at :data:`PIXELS_PER_INCH` (at least 1)."""
    width_in = ax.get_position().width * ax.get_figure().get_figwidth()  # type: ignore[union-attr]
    return max(1, math.ceil(width_in * PIXELS_PER_INCH))


def plot_series(ax: Axes, t: np.ndarray, y: np.ndarray, **style: Any) -> Line2D:
    """``ax.plot(t, y, **style)`` of ``y`` reduced by :func:`min_max_decimate`
    to the width of ``ax``; returns the line."""
    line = min_max_decimate(np.asarray(t, dtype=float), np.asarray(y, dtype=float), axes_pixels(ax))
    (drawn,) = ax.plot(line.t, line.y, **style)
    return drawn
