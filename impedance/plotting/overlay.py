"""Several runs of one scenario overlaid: position, error, force and torque
figures (``impedance compare`` writes them)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .figures import BAND
from .protocol import RunLike, check_run
from .style import column_axes, finish, new_figure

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
) -> Figure:
    """One axes per ``(ylabel, signal, reference)``: ``signal(run)`` of every
    run solid, labelled by its name in ``runs``, and ``reference(first run)``
    dashed black (when given)."""
    if not runs:
        raise InvalidInputError("overlay: no runs")
    for name, run in runs.items():
        check_run(run, f"overlay: run {name!r}")
    fig = new_figure(len(panels))
    axes = column_axes(fig, len(panels))
    first = next(iter(runs.values()))
    for ax, (ylabel, signal, reference) in zip(axes, panels, strict=True):
        for i, (name, run) in enumerate(runs.items()):
            label = name if run.complete else f"{name} (incomplete)"
            ax.plot(run.t, signal(run), color=f"C{i}", linewidth=1.3, label=label)
        if reference is not None:
            ax.plot(first.t, reference(first), "k--", linewidth=1.1, label="desired")
        if log:
            ax.set_yscale("log")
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
            runs, f"{name}: position error", [(r"$\|e\|$ [m]", _error_norm, None)], log=True
        ),
    }
    band = figures["error"].axes[0]
    band.axhline(BAND, color="0.4", linestyle=":", label=f"{1e3 * BAND:g} mm band")
    band.legend(loc="best", fontsize="small")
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
        [(rf"$\tau_{j + 1}$ [N m]", _axis("tau", j), None) for j in range(first.n_joints)],
    )
    return {kind: figures[kind] for kind in OVERLAY_KINDS}
