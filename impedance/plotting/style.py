"""The look shared by every figure of the package: sizes, line styles, labels.

Public so that other layers' figures (the comparison overlays, the sweep
summaries) are drawn the same way. Figures are built directly
(:class:`matplotlib.figure.Figure`, not :mod:`matplotlib.pyplot`): no global
figure registry, no window, any backend.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .protocol import RunLike

__all__ = [
    "ACTUAL",
    "DESIRED",
    "LOG_DECADES",
    "REFERENCE",
    "ROW_HEIGHT",
    "SERIES",
    "WIDTH",
    "coincident",
    "column_axes",
    "figure_title",
    "finish",
    "floor_log_axis",
    "new_figure",
    "series_style",
    "task_symbol",
]

WIDTH = 7.0
"""Figure width [in]."""
ROW_HEIGHT = 2.4
"""Height per axes [in]."""
DESIRED: dict[str, Any] = {"linestyle": "--", "linewidth": 1.4}
"""Line style of a desired or reference signal."""
ACTUAL: dict[str, Any] = {"linestyle": "-", "linewidth": 1.4}
"""Line style of a measured signal."""
REFERENCE: dict[str, Any] = {
    "color": "0.55",
    "linestyle": "-",
    "linewidth": 4.0,
    "alpha": 0.45,
    "zorder": 1,
}
"""A reference drawn under several runs (a desired signal): wide, light grey,
beneath them, so that no run's line hides it and it hides none."""
SERIES: tuple[dict[str, Any], ...] = (
    {"linestyle": "-", "linewidth": 2.6, "alpha": 0.8},
    {"linestyle": "--", "linewidth": 1.9},
    {"linestyle": "-.", "linewidth": 1.5},
    {"linestyle": ":", "linewidth": 1.8},
    {"linestyle": (0, (5, 1, 1, 1, 1, 1)), "linewidth": 1.3},
    {"linestyle": (0, (1, 1)), "linewidth": 1.1},
)
"""Styles of series that may lie on each other (runs overlaid, matrix entries):
each later one narrower and broken, drawn above, so that a line under another
stays visible around it."""
LOG_DECADES = 6
"""A log axis shows at most this many decades below its largest value: smaller
values are round-off of the integration (``rtol`` 5e-8), not signal."""


def series_style(i: int, color: str | None = None) -> dict[str, Any]:
    """Keyword arguments of series ``i`` (:data:`SERIES`, cycled), in colour
    ``color`` (default the ``i``-th of the colour cycle), drawn above series ``i - 1``."""
    return {**SERIES[i % len(SERIES)], "color": color or f"C{i % 10}", "zorder": 2 + i}


def coincident(series: Sequence[np.ndarray]) -> list[int | None]:
    """For each series, the index of the first earlier one it cannot be told
    from when drawn (equal to 1e-6 of the largest magnitude among them), or
    ``None``: so a legend can say why a line is not seen on its own."""
    scale = max((float(np.max(np.abs(s))) for s in series if np.size(s)), default=0.0)
    same: list[int | None] = []
    for j in range(len(series)):
        same.append(
            next(
                (
                    i
                    for i in range(j)
                    if np.shape(series[i]) == np.shape(series[j])
                    and bool(np.all(np.abs(series[j] - series[i]) <= 1e-6 * scale))
                ),
                None,
            )
        )
    return same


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
    if bottom >= top:
        bottom, top = bottom / 10.0, top * 10.0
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
            fontsize="x-small",
            color="0.35",
            transform=ax.transAxes,
        )


def task_symbol(run: RunLike, base: str, i: int, extra: str = "") -> str:
    """Mathtext for component ``i`` of task vector ``base`` (``r`` gives ``x`` when
    the axes are named), with an optional extra subscript such as ``d``."""
    axis = run.task_axes[i]
    named = run.named_axes
    if base == "r":
        if named:
            return f"${axis}_{{{extra}}}$" if extra else f"${axis}$"
        return f"$r_{{{extra},{axis}}}$" if extra else f"$r_{{{axis}}}$"
    sub = f"{axis}{extra}" if named else (f"{extra},{axis}" if extra else axis)
    return f"${base}_{{{sub}}}$"


def figure_title(run: RunLike, what: str, given: str | None) -> str:
    """``given``, or ``"<run name>: <what>"`` (marked when the run is incomplete)."""
    if given is not None:
        return given
    text = f"{run.name}: {what}"
    if not run.complete:
        text += " (incomplete run)"
    return text


def new_figure(rows: int) -> Figure:
    """A figure sized for ``rows`` stacked axes, constrained layout."""
    return Figure(figsize=(WIDTH, 0.8 + ROW_HEIGHT * rows), layout="constrained")


def column_axes(fig: Figure, rows: int) -> list[Axes]:
    """``rows`` axes stacked in one column, sharing the time axis."""
    return list(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])


def finish(fig: Figure, axes: Sequence[Axes], text: str) -> Figure:
    """Grid, legends where there are labels, the time label and the title."""
    for ax in axes:
        ax.grid(True, alpha=0.35)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(text)
    return fig
