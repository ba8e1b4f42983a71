"""Figures of one run, laid out like the paper's.

* :func:`position_figure`: ``x, x_d, y, y_d`` against ``t`` (paper Figs. 2 and 5);
* :func:`force_figure`: ``f`` and ``f_d`` per axis (Figs. 3 and 6); on a
  unilateral surface ``f_n`` and ``|f_t|`` in the surface's frame instead
  (:func:`~impedance.plotting.contact.contact_force_figure`);
* :func:`torque_figure`: ``τ_1, τ_2`` (Figs. 4 and 7);
* :func:`gains_figure`: how the adapted ``Â, B̂`` entries and ``ĉ`` components
  move from their initial values, eqs. (21)-(23) (not in the paper; runs of
  the adaptive controller);
* :func:`error_figure`: ‖e‖ and the reference model's ‖e_m‖ on a log axis;
* :func:`lyapunov_figure`: the tracking part of the Lyapunov function,
  ``V = xᵀ P x`` of eqs. (10)-(11), on a log axis (adaptive runs);
* :func:`~impedance.plotting.path.path_figure`: the tip's path in the task
  plane (or space) with the desired path and the constraint.

Each takes a run (:class:`~impedance.plotting.protocol.RunLike`, e.g. a
:class:`~impedance.results.result.SimulationResult`) and returns a
:class:`matplotlib.figure.Figure`. Display one in a notebook by leaving it as a
cell's value; write it with :func:`~impedance.plotting.save.save_figure`.
Task-axis names come from the run's robot (``x, y`` for the paper's arm),
else ``1 ... m``; titles carry the run's name.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .contact import (
    contact_figure,
    contact_force_figure,
    contact_frame_of,
    has_contact,
    shade_contacts,
)
from .decimate import plot_series
from .layout import column_axes, finish, new_figure
from .limits import (
    LIMIT_SHOWN,
    SATURATION_MIN_WIDTH,
    SATURATION_SHADE,
    effort_limits,
    saturated_spans,
    saturation_note,
)
from .path import path_figure
from .protocol import RunLike, check_run
from .span import LOG_DECADES, NOTE, floor_log_axis
from .style import (
    ACTUAL,
    DESIRED,
    coincident,
    figure_title,
    series_style,
    task_symbol,
    torque_label,
)
from .surface_path import has_surface_path, surface_path_figure

__all__ = [
    "ADAPTED",
    "BAND",
    "FIGURE_KINDS",
    "applicable_kinds",
    "error_figure",
    "force_figure",
    "gains_figure",
    "lyapunov_figure",
    "path_figure",
    "plot",
    "position_figure",
    "surface_path_figure",
    "torque_figure",
]

BAND = 1e-3
"""The ‖e‖ band [m] the error figure draws: the settling tolerance of the
metrics (:data:`impedance.results.metrics.SETTLING_TOLERANCE`, tested equal)."""

ADAPTED = ("A_hat", "B_hat", "c_hat")
"""The diagnostics the gains figure draws (the adaptive controller's)."""

HATS = {"A": "\u00c2", "B": "B\u0302", "c": "\u0109"}
"""The estimates' symbols in plain text: Â, B̂ (B and a combining circumflex), ĉ."""

LYAPUNOV = "V"
"""The diagnostic the Lyapunov figure draws (the adaptive controller's)."""


def position_figure(
    result: RunLike, title: str | None = None, *, constraint: bool = False
) -> Figure:
    """Position tracking (paper Figs. 2 and 5): one axes per task axis with the
    actual position ``r`` [m] solid and the desired ``r_d`` [m] dashed, against
    ``t`` [s]. With ``constraint``, the constraint's rest position ``r_e`` [m]
    (eq. (5)) is drawn dotted too. The legend (once, beside the first axes)
    names the lines of every axes."""
    m = result.task_dim
    fig = new_figure(m)
    axes = column_axes(fig, m)
    for i, ax in enumerate(axes):
        plot_series(ax, result.t, result.r[:, i], label=r"tip $r$", color="C0", **ACTUAL)
        plot_series(ax, result.t, result.r_d[:, i], label=r"desired $r_d$", color="C1", **DESIRED)
        if constraint:
            plot_series(
                ax,
                result.t,
                result.r_e[:, i],
                label=r"rest point $r_e$",
                linestyle=":",
                linewidth=1.2,
                color="0.4",
            )
        ax.set_ylabel(f"{task_symbol(result, 'r', i)} [m]")
    shade_contacts(result, axes)
    return finish(fig, axes, figure_title(result, "position tracking", title))


def force_figure(result: RunLike, title: str | None = None) -> Figure:
    """Force tracking (paper Figs. 3 and 6): one axes per task axis with the
    contact force ``f = K_e (r_e - r)`` [N] (eq. (5)) solid and the desired
    force ``f_d`` [N] dashed, against ``t`` [s]. A run on a unilateral
    surface (it recorded contact intervals and a surface) gets its force in
    the surface's frame instead, ``f_n`` and ``|f_t|`` with its controller's
    target (:func:`~impedance.plotting.contact.contact_force_figure`); the
    paper's bilateral spring keeps this figure."""
    if contact_frame_of(result) is not None:
        return contact_force_figure(result, title)
    m = result.task_dim
    fig = new_figure(m)
    axes = column_axes(fig, m)
    for i, ax in enumerate(axes):
        plot_series(ax, result.t, result.f[:, i], label=r"contact $f$", color="C0", **ACTUAL)
        plot_series(ax, result.t, result.f_d[:, i], label=r"desired $f_d$", color="C1", **DESIRED)
        ax.set_ylabel(f"{task_symbol(result, 'f', i)} [N]")
    shade_contacts(result, axes)
    return finish(fig, axes, figure_title(result, "contact force", title))


def torque_figure(result: RunLike, title: str | None = None) -> Figure:
    """Joint torques (paper Figs. 4 and 7): one axes per joint with the torque
    ``τ_j`` [N m] the joint got against ``t`` [s] (named by its y label; no
    legend). A joint whose torque comes within :data:`LIMIT_SHOWN` of its
    actuator's effort limit (the run's saturation record,
    :mod:`impedance.results.saturation`) has the limits ``±τ_max`` drawn dashed,
    and the intervals where it saturated shaded (each at least
    :data:`SATURATION_MIN_WIDTH` of the run wide, so that one of a few samples
    is seen); a note above the axes' right end says what the dashed lines are
    and, for a joint that saturated, for how much of the run, from when and how
    far beyond the limit the law asked (:func:`saturation_note`)."""
    n = result.n_joints
    fig = new_figure(n, legend=False)
    axes = column_axes(fig, n)
    limits = effort_limits(result)
    saturated = result.diagnostics.get("saturated")
    record = getattr(result, "stats", {}).get("saturation") or {}
    duration = float(result.t[-1] - result.t[0]) if len(result.t) else 0.0
    for j, ax in enumerate(axes):
        plot_series(ax, result.t, result.tau[:, j], color=f"C{j % 10}", **ACTUAL)
        peak = float(np.max(np.abs(result.tau[:, j]), initial=0.0))
        limit = limits[j]
        if limit is not None and peak < LIMIT_SHOWN * limit:
            limit = None  # far from it: the limits would only flatten the curve
        if limit is not None:
            for sign in (1.0, -1.0):
                ax.axhline(sign * limit, color="0.3", linestyle="--", linewidth=1.0)
        spans = [] if saturated is None else saturated_spans(result.t, saturated[:, j] > 0.0)
        for start, end in spans:
            end = max(end, start + SATURATION_MIN_WIDTH * duration)
            ax.axvspan(start, end, **SATURATION_SHADE)
        note = saturation_note(record, j, limit, bool(spans))
        if note:
            ax.set_title(note, loc="right", **NOTE)
        ax.set_ylabel(torque_label(j))
    return finish(fig, axes, figure_title(result, "joint torques", title))


def gains_figure(result: RunLike, title: str | None = None) -> Figure:
    """How the adapted impedance parameters move, against ``t`` [s], three
    axes: every entry of ``Â - Â(t₀)`` [1/s] (eq. (22)), of ``B̂ - B̂(t₀)``
    [1/s²] (eq. (23)) and every component of ``ĉ - ĉ(t₀)`` [m/s²] (eq. (21)),
    each from its value at the first sample (given in the legend, ``Â[x,y]
    from 0``; plain text, which draws in half the time of mathtext): the changes
    are small beside the values (the paper's ``Â`` moves by 0.003 from 45), so
    each axis' span floor is relative to the parameters, not to their changes.
    Entries get distinct line styles; one that moves as an earlier entry says
    so in the legend (``(on ...)``)."""
    check_run(result, "gains_figure")
    missing = [name for name in ADAPTED if name not in result.diagnostics]
    if missing:
        raise InvalidInputError(
            f"gains_figure: {result.name!r} records no adapted parameters (its controller "
            f"adapts nothing; missing {', '.join(missing)})"
        )
    A_hat, B_hat, c_hat = (result.diagnostics[name] for name in ADAPTED)
    m = result.task_dim
    fig = new_figure(3)
    axes = column_axes(fig, 3)
    names = result.task_axes
    pairs = [(a, b) for a in range(m) for b in range(m)]
    panels = [
        (
            axes[0],
            [A_hat[:, a, b] for a, b in pairs],
            [f"{HATS['A']}[{names[a]},{names[b]}]" for a, b in pairs],
            f"{HATS['A']} − {HATS['A']}(t₀) [1/s]",
        ),
        (
            axes[1],
            [B_hat[:, a, b] for a, b in pairs],
            [f"{HATS['B']}[{names[a]},{names[b]}]" for a, b in pairs],
            f"{HATS['B']} − {HATS['B']}(t₀) [1/s²]",
        ),
        (
            axes[2],
            [c_hat[:, i] for i in range(m)],
            [f"{HATS['c']}[{names[i]}]" for i in range(m)],
            f"{HATS['c']} − {HATS['c']}(t₀) [m/s²]",
        ),
    ]
    scales = []
    for ax, series, symbols, ylabel in panels:
        changes = [s - s[0] for s in series]
        for i, (change, same) in enumerate(zip(changes, coincident(changes), strict=True)):
            label = f"{symbols[i]} from {series[i][0]:.4g}"
            if same is not None:
                label += f" (on {symbols[same]})"
            plot_series(ax, result.t, change, label=label, **series_style(i))
        ax.set_ylabel(ylabel)
        # the span floor is relative to the parameters, not to their changes
        scales.append(max(float(np.nanmax(np.abs(s))) for s in series))
    return finish(
        fig, axes, figure_title(result, "adapted impedance parameters", title), scales=scales
    )


def _norms(arr: np.ndarray) -> np.ndarray:
    """‖·‖ per sample, zeros left out (a log axis cannot show them)."""
    norm = np.linalg.norm(arr, axis=1)
    return np.where(norm > 0.0, norm, np.nan)


def error_figure(
    result: RunLike,
    title: str | None = None,
    *,
    tolerance: float | None = BAND,
) -> Figure:
    """Position error norm ‖e‖ [m] (solid) and, when the controller has a
    reference model, its ‖e_m‖ [m] (eq. (8), dashed) against ``t`` [s], on a
    log axis floored :data:`~impedance.plotting.style.LOG_DECADES` decades
    below its largest value (the rest is round-off: the reference model's
    error decays to 1e-60). Zero values are left out (a log axis cannot show
    them; a curve that is zero throughout says so in the legend, as does one
    that lies below the floor throughout: the reference model's ‖e_m‖ of
    round-off beside an ‖e‖ of millimetres); the axis is linear if nothing is
    positive. ``tolerance`` [m] draws
    the settling threshold of the metrics (``None``: no line)."""
    fig = new_figure(1)
    (ax,) = column_axes(fig, 1)
    curves = [(result.e, "‖e‖", ACTUAL)]
    if "e_m" in result.diagnostics:
        curves.append((result.diagnostics["e_m"], "‖eₘ‖ (reference model)", DESIRED))
    drawn, lines = [], []
    for arr, label, style in curves:
        norm = _norms(arr)
        drawn.append(norm)
        if np.all(np.isnan(norm)):
            label += ": zero throughout"  # nothing to draw on a log axis
        lines.append(plot_series(ax, result.t, norm, label=label, **style))
    if tolerance is not None:
        ax.axhline(tolerance, color="0.4", linestyle=":", label=f"{1e3 * tolerance:g} mm")
        drawn.append(np.array([tolerance]))
    floor_log_axis(ax, drawn, "m")
    bottom = ax.get_ylim()[0] if ax.get_yscale() == "log" else -np.inf
    for line, norm in zip(lines, drawn, strict=False):
        if np.any(np.isfinite(norm)) and np.nanmax(norm) < bottom:
            # under the floor throughout: round-off, not drawn; the legend says so
            line.set_label(f"{line.get_label()}:\nround-off, below the axis")
    ax.set_ylabel("‖e‖ [m]")
    return finish(fig, [ax], figure_title(result, "position error", title))


def lyapunov_figure(result: RunLike, title: str | None = None) -> Figure:
    """The tracking part of the Lyapunov function of Theorem 1, ``V = xᵀ P x``
    with ``x = (ξ, ξ̇)``, ``ξ = e - e_m`` (eqs. (10)-(11)), against ``t`` [s]
    on a log axis (floored ``2 LOG_DECADES`` decades down: ``V`` is quadratic
    in ``ξ``). It is the ``V`` the adaptive controller records; the proof's
    full function adds the estimation errors of ``Â, B̂, ĉ``, so this part
    need not decrease. Raises :class:`InvalidInputError` for a run without ``V``."""
    check_run(result, "lyapunov_figure")
    if LYAPUNOV not in result.diagnostics:
        raise InvalidInputError(
            f"lyapunov_figure: {result.name!r} records no Lyapunov function {LYAPUNOV!r} "
            "(only the adaptive controller does)"
        )
    V = np.asarray(result.diagnostics[LYAPUNOV], dtype=float)
    fig = new_figure(1)
    (ax,) = column_axes(fig, 1)
    shown = np.where(V > 0.0, V, np.nan)
    plot_series(ax, result.t, shown, label="V = xᵀ P x, x = (ξ, ξ\u0307)", **ACTUAL)
    floor_log_axis(ax, [shown], decades=2 * LOG_DECADES)
    ax.set_ylabel("xᵀ P x (unit of P times m²)")
    return finish(
        fig, [ax], figure_title(result, "tracking Lyapunov function, eqs. (10)-(11)", title)
    )


FIGURE_KINDS: dict[str, Callable[..., Figure]] = {
    "position": position_figure,
    "force": force_figure,
    "torque": torque_figure,
    "gains": gains_figure,
    "error": error_figure,
    "path": path_figure,
    "lyapunov": lyapunov_figure,
    "contact": contact_figure,  # runs on a unilateral surface (plotting/contact.py)
    "surface_path": surface_path_figure,  # the contact point on the surface (surface_path.py)
}
"""The figure functions by the ``kind`` name used in :func:`plot`."""


def applicable_kinds(result: RunLike) -> tuple[str, ...]:
    """The figure kinds that apply to ``result``: ``"gains"`` only for a
    controller that adapts (it records ``A_hat, B_hat, c_hat``), ``"lyapunov"``
    only for one that records ``V``, ``"path"`` only for a task of 2 or 3 axes,
    ``"contact"`` only on a unilateral surface, ``"surface_path"`` only on a
    plane or a charted surface of a 3-D task."""
    applies = {
        "gains": all(name in result.diagnostics for name in ADAPTED),
        "lyapunov": LYAPUNOV in result.diagnostics,
        "path": result.task_dim in (2, 3),
        "contact": has_contact(result),
        "surface_path": has_surface_path(result),
    }
    return tuple(kind for kind in FIGURE_KINDS if applies.get(kind, True))


def plot(result: RunLike, kind: str = "all", **kwargs: Any) -> Figure | dict[str, Figure]:
    """The figure of ``kind`` (a key of :data:`FIGURE_KINDS`, ``kwargs`` passed
    on), or with ``"all"`` a dict of every figure that applies to the run
    (:func:`applicable_kinds`; no ``kwargs``)."""
    check_run(result, "plot")
    if kind == "all":
        if kwargs:
            raise InvalidInputError(
                f"plot: kind 'all' takes no options, got {', '.join(sorted(kwargs))}; "
                "ask for one kind to pass options"
            )
        return {name: FIGURE_KINDS[name](result) for name in applicable_kinds(result)}
    try:
        make = FIGURE_KINDS[kind]
    except (KeyError, TypeError):
        raise InvalidInputError(
            f"plot: unknown kind {kind!r}; expected 'all' or one of {', '.join(FIGURE_KINDS)}"
        ) from None
    options = [name for name in inspect.signature(make).parameters if name != "result"]
    unknown = sorted(set(kwargs) - set(options))
    if unknown:
        raise InvalidInputError(
            f"plot: kind {kind!r} takes the options {', '.join(options)}; got {', '.join(unknown)}"
        )
    return make(result, **kwargs)
