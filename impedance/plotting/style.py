"""The look shared by every figure of the package: line styles, the
controllers' styles, labels (and, re-exported, the layout of
:mod:`impedance.plotting.layout` and the log floor of :mod:`impedance.plotting.span`).

Public so that other layers' figures (the comparison overlays, the sweep
summaries) and the notebooks are drawn the same way. Figures are built directly
(:class:`matplotlib.figure.Figure`, not :mod:`matplotlib.pyplot`): no global
figure registry, no window, any backend.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .layout import ROW_HEIGHT, WIDTH, column_axes, finish, new_figure
from .protocol import RunLike
from .span import LOG_DECADES, floor_log_axis

__all__ = [
    "ACTUAL",
    "CONTROLLER_STYLES",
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
    "run_styles",
    "series_style",
    "task_symbol",
    "torque_label",
]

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
CONTROLLER_STYLES: dict[str, int] = {
    "adaptive": 0,
    "classical": 1,
    "force-tracking": 2,
    "adaptive-frozen": 3,
    "adaptive-c-only": 4,
}
"""The series (:func:`series_style`) of a run named after a controller kind:
the same colour and line style in every overlay and notebook."""


def series_style(i: int, color: str | None = None) -> dict[str, Any]:
    """Keyword arguments of series ``i`` (:data:`SERIES`, cycled), in colour
    ``color`` (default the ``i``-th of the colour cycle), drawn above series ``i - 1``."""
    return {**SERIES[i % len(SERIES)], "color": color or f"C{i % 10}", "zorder": 2 + i}


def run_styles(names: Iterable[str]) -> dict[str, dict[str, Any]]:
    """The style of each run of an overlay by name: a run named after a
    controller kind (:data:`CONTROLLER_STYLES`) gets that kind's series, every
    other name the next series not taken by a controller present, in order;
    so every run has its own colour and line style, and the wider lines are
    drawn beneath the narrower ones."""
    names = list(dict.fromkeys(names))
    taken = {CONTROLLER_STYLES[n] for n in names if n in CONTROLLER_STYLES}
    free = (i for i in range(len(names) + len(taken) + 1) if i not in taken)
    slots = {n: CONTROLLER_STYLES[n] if n in CONTROLLER_STYLES else next(free) for n in names}
    return {n: series_style(i) for n, i in slots.items()}


def coincident(series: Sequence[np.ndarray]) -> list[int | None]:
    """For each series, the index of the first earlier one it cannot be told
    from when drawn (equal to 1e-6 of the largest magnitude among them, gaps
    ``nan`` at the same samples), or ``None``: so a legend can say why a line
    is not seen on its own."""
    finite = [np.abs(s)[np.isfinite(s)] for s in series]
    scale = max((float(np.max(f)) for f in finite if f.size), default=0.0)
    same: list[int | None] = []
    for j in range(len(series)):
        same.append(next((i for i in range(j) if _alike(series[i], series[j], scale)), None))
    return same


def _alike(a: np.ndarray, b: np.ndarray, scale: float) -> bool:
    """Same shape, gaps (nan) at the same samples, equal to 1e-6 of ``scale`` elsewhere."""
    if np.shape(a) != np.shape(b):
        return False
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    gaps = np.isnan(a)
    if not np.array_equal(gaps, np.isnan(b)):
        return False
    return bool(np.all(np.abs(a[~gaps] - b[~gaps]) <= 1e-6 * scale))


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


_SUBSCRIPT_DIGITS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def torque_label(j: int) -> str:
    """The y label of joint ``j``'s torque (from 0), in plain text: ``"τ₁ [N m]"``
    (no mathtext, which takes twice the time to draw)."""
    return f"τ{str(j + 1).translate(_SUBSCRIPT_DIGITS)} [N m]"


def figure_title(run: RunLike, what: str, given: str | None) -> str:
    """``given``, or ``"<run name>: <what>"`` (marked when the run is incomplete)."""
    if given is not None:
        return given
    text = f"{run.name}: {what}"
    if not run.complete:
        text += " (incomplete run)"
    return text
