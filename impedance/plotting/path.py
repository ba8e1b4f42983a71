"""The tip's path in the task plane (or in 3-D for a spatial task): :func:`path_figure`."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .layout import LEGEND_COLUMN, WIDTH, finish, single_axes
from .protocol import RunLike, check_run
from .style import ACTUAL, REFERENCE, figure_title

__all__ = ["path_figure"]

_STILL = 1e-9
"""A rest point that moves less than this [m] over the run is a fixed point."""
FIXED_REST = {"color": "0.45", "markersize": 8, "markeredgewidth": 1.8, "linestyle": "none"}
"""A fixed rest point's marker (a wide line through one point draws nothing)."""


def _constraint_line(r_e: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The line the rest points ``r_e`` move along, as (centre, unit direction),
    when they move along one (their spread has one principal direction); else None."""
    centre = r_e.mean(axis=0)
    spread = r_e - centre
    if np.max(np.linalg.norm(spread, axis=1)) < _STILL:
        return None
    _, sv, vt = np.linalg.svd(spread, full_matrices=False)
    if len(sv) > 1 and sv[1] > 1e-6 * sv[0]:
        return None  # not along a line: the trace alone is drawn
    return centre, vt[0]


def path_figure(result: RunLike, title: str | None = None) -> Figure:
    """The tip's path ``r`` [m] (solid, start ``o`` and end ``s`` marked) over
    the desired path ``r_d`` [m] (wide, light) and the constraint: the path of its rest
    point ``r_e`` [m] (wide grey, eq. (5); a fixed one marked ``x``) and, when that
    is a segment of a line, the line through it (dotted), in the task plane with
    equal axes, or in 3-D for three task axes. The limits hold ``r``, ``r_d`` and
    ``r_e``, but for the fixed ``r_e`` of a unilateral surface (a point of its
    frame: the plane's point, the sphere's centre), marked only when inside them.
    Raises :class:`InvalidInputError` for other task dimensions."""
    check_run(result, "path_figure")
    m = result.task_dim
    if m not in (2, 3):
        raise InvalidInputError(
            f"path_figure: draws a task of 2 or 3 axes, {result.name!r} has {m} "
            f"({', '.join(result.task_axes)})"
        )
    r, r_d, r_e = (np.asarray(a, dtype=float) for a in (result.r, result.r_d, result.r_e))
    fig = Figure(figsize=(WIDTH + LEGEND_COLUMN, WIDTH * (0.8 if m == 2 else 0.9)))
    ax = single_axes(fig, "3d" if m == 3 else None)

    def draw(points: np.ndarray, *args: Any, **kwargs: Any) -> None:
        ax.plot(*(points[:, i] for i in range(m)), *args, **kwargs)

    still = bool(np.max(np.linalg.norm(r_e - r_e[:1], axis=1), initial=0.0) < _STILL)
    # a unilateral surface's fixed r_e is a point of its frame (a plane's point, a
    # sphere's centre), not where the tip goes: it does not set the limits
    apart = still and getattr(result, "contact_intervals", None) is not None
    everything = np.vstack([r, r_d] if apart else [r, r_d, r_e])
    low, high = everything.min(axis=0), everything.max(axis=0)
    pad = 0.08 * max(float(np.max(high - low)), 1e-3)
    if not still:
        draw(r_e, label=r"constraint: rest point $r_e(t)$", **REFERENCE)
    elif not apart or bool(np.all((r_e[0] >= low - pad) & (r_e[0] <= high + pad))):
        draw(r_e[:1], "x", **FIXED_REST, label=r"constraint: rest point $r_e$ (fixed)")
    line = _constraint_line(r_e)
    if line is not None:
        centre, direction = line
        along = (everything - centre) @ direction  # the line over the drawn region
        ends = centre + np.outer([along.min(), along.max()], direction)
        draw(ends, color="0.45", linestyle=":", linewidth=1.0, label="constraint line")
    draw(r_d, label=r"desired $r_d$", **{**REFERENCE, "color": "C2", "alpha": 0.4})
    draw(r, color="C0", label=r"tip $r$", **ACTUAL)
    draw(r[:1], "o", color="C0", markersize=6, label="start")
    draw(r[-1:], "s", color="C0", markersize=6, label="end")
    names = result.task_axes if result.named_axes else [f"r_{a}" for a in result.task_axes]
    ax.set_xlabel(f"${names[0]}$ [m]")
    ax.set_ylabel(f"${names[1]}$ [m]")
    if m == 3:
        ax.set_zlabel(f"${names[2]}$ [m]")  # type: ignore[attr-defined]  # Axes3D
        centre, half = (low + high) / 2, np.max(high - low) / 2 + pad
        for i, setter in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):  # type: ignore[attr-defined]
            setter(centre[i] - half, centre[i] + half)
    else:
        ax.set_aspect("equal")
        ax.set_xlim(low[0] - pad, high[0] + pad)
        ax.set_ylim(low[1] - pad, high[1] + pad)
    return finish(fig, [ax], figure_title(result, "tip path in the task space", title), xlabel=None)
