"""Several runs of one scenario overlaid: position, error, force and torque
figures (``impedance compare`` writes them).

Runs often lie on each other (two controllers with the same torque at
``t = 0``, a baseline that tracks like another): each run gets its own colour
and line style, each later one narrower and broken and drawn above the
earlier ones (:data:`~impedance.plotting.style.SERIES`), so a line under
another stays visible around it; a run named after a controller kind gets
that kind's style in every figure (:func:`~impedance.plotting.style.run_styles`).
A reference (the desired signal) is a wide light band beneath them all.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .decimate import plot_series
from .figures import BAND
from .layout import column_axes, finish, new_figure
from .protocol import RunLike, check_run
from .span import floor_log_axis
from .style import REFERENCE, run_styles, torque_label

__all__ = ["OVERLAY_KINDS", "overlay", "overlay_figures"]

Signal = Callable[[RunLike], np.ndarray]

OVERLAY_KINDS = ("position", "error", "force", "torque")
"""The figures of :func:`overlay_figures`."""


def overlay(
    runs: Mapping[str, RunLike],
    title: str,
    panels: Sequence[tuple[str, Signal, Signal | None]],
    *,
    log: bool = False,
    levels: Mapping[str, float] | None = None,
) -> Figure:
    """One axes per ``(ylabel, signal, reference)``: ``signal(run)`` of every
    run in its own style (:func:`~impedance.plotting.style.run_styles`),
    labelled by its name in ``runs``, and ``reference(first run)`` as a light
    band beneath them (when given). ``levels`` ``{label: value}`` are drawn as
    dotted horizontal lines in every axes. ``log``: a log axis, floored
    :data:`~impedance.plotting.style.LOG_DECADES` decades below its top."""
    if not runs:
        raise InvalidInputError("overlay: no runs")
    for name, run in runs.items():
        check_run(run, f"overlay: run {name!r}")
    fig = new_figure(len(panels))
    axes = column_axes(fig, len(panels))
    first = next(iter(runs.values()))
    styles = run_styles(runs)
    for ax, (ylabel, signal, reference) in zip(axes, panels, strict=True):
        drawn = []
        if reference is not None:
            plot_series(ax, first.t, reference(first), label="desired", **REFERENCE)
        for name, run in runs.items():
            label = name if run.complete else f"{name} (incomplete)"
            drawn.append(signal(run))
            plot_series(ax, run.t, drawn[-1], label=label, **styles[name])
        for text, value in (levels or {}).items():
            ax.axhline(value, color="0.4", linestyle=":", label=text)
            drawn.append(np.array([value]))
        if log:
            unit = ylabel.rsplit("[", 1)[-1].rstrip("]") if ylabel.endswith("]") else ""
            floor_log_axis(ax, drawn, unit)
        ax.set_ylabel(ylabel)
    return finish(fig, axes, title)


def _component(field: str, direction: np.ndarray) -> Signal:
    return lambda run: getattr(run, field) @ direction


def _axis(field: str, i: int) -> Signal:
    return lambda run: getattr(run, field)[:, i]


def _error_norm(run: RunLike) -> np.ndarray:
    """‖e‖ [m], zeros left out (a log axis cannot show them)."""
    norm = np.linalg.norm(run.e, axis=1)
    return np.where(norm > 0.0, norm, np.nan)


def overlay_figures(
    runs: Mapping[str, RunLike], normal: np.ndarray | None = None
) -> dict[str, Figure]:
    """The runs overlaid, by :data:`OVERLAY_KINDS` name: ``"position"`` (each
    task axis [m] with ``r_d`` dashed), ``"error"`` (‖e‖ [m], log, with the
    1 mm band), ``"force"`` (for a 2-D task with a constraint ``normal``: the
    force along the unit normal ``n`` and the tangent ``t`` [N]; else per task
    axis; targets dashed) and ``"torque"`` (τ_j [N m])."""
    if not runs:
        raise InvalidInputError("overlay_figures: no runs")
    first = next(iter(runs.values()))
    check_run(first, "overlay_figures")
    name, axes = first.name, first.task_axes
    figures = {
        "position": overlay(
            runs,
            f"{name}: position",
            [(f"{a} [m]", _axis("r", i), _axis("r_d", i)) for i, a in enumerate(axes)],
        ),
        "error": overlay(
            runs,
            f"{name}: position error",
            [("‖e‖ [m]", _error_norm, None)],
            log=True,
            levels={f"{1e3 * BAND:g} mm band": BAND},
        ),
    }
    if normal is not None and first.task_dim == 2:
        n = np.asarray(normal, dtype=float)
        n = n / np.linalg.norm(n)
        tangent = np.array([-n[1], n[0]])
        figures["force"] = overlay(
            runs,
            f"{name}: contact force along the normal n and the tangent t",
            [
                (r"$n^T f$ [N]", _component("f", n), _component("f_d", n)),
                (r"$t^T f$ [N]", _component("f", tangent), _component("f_d", tangent)),
            ],
        )
    else:
        figures["force"] = overlay(
            runs,
            f"{name}: contact force",
            [(f"$f_{{{a}}}$ [N]", _axis("f", i), _axis("f_d", i)) for i, a in enumerate(axes)],
        )
    figures["torque"] = overlay(
        runs,
        f"{name}: joint torques",
        [(torque_label(j), _axis("tau", j), None) for j in range(first.n_joints)],
    )
    return {kind: figures[kind] for kind in OVERLAY_KINDS}
