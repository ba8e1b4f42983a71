"""The look shared by every figure of the package: sizes, line styles, labels.

Public so that other layers' figures (the comparison overlays, the sweep
summaries) are drawn the same way. Figures are built directly
(:class:`matplotlib.figure.Figure`, not :mod:`matplotlib.pyplot`): no global
figure registry, no window, any backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .protocol import RunLike

__all__ = [
    "ACTUAL",
    "DESIRED",
    "ROW_HEIGHT",
    "WIDTH",
    "column_axes",
    "figure_title",
    "finish",
    "new_figure",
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
