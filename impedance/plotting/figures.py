"""Figures of one run, laid out like the paper's.

* :func:`position_figure`: ``x, x_d, y, y_d`` against ``t`` (paper Figs. 2 and 5);
* :func:`force_figure`: ``f`` and ``f_d`` per axis (Figs. 3 and 6);
* :func:`torque_figure`: ``τ_1, τ_2`` (Figs. 4 and 7);
* :func:`gains_figure`: the adapted ``Â, B̂`` entries and ``ĉ`` components, eqs. (21)-(23)
  (not in the paper; runs of the adaptive controller);
* :func:`error_figure`: ‖e‖ and the reference model's ‖e_m‖ on a log axis.

Each takes a run (:class:`~impedance.plotting.protocol.RunLike`, e.g. a
:class:`~impedance.results.result.SimulationResult`) and returns a
:class:`matplotlib.figure.Figure`. Display one in a notebook by leaving it as a
cell's value; write it with :func:`~impedance.plotting.save.save_figure`.
Task-axis names come from the run's robot (``x, y`` for the paper's arm),
else ``1 ... m``; titles carry the run's name.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .contact import contact_figure, has_contact, shade_contacts
from .protocol import RunLike, check_run
from .style import ACTUAL, DESIRED, column_axes, figure_title, finish, new_figure, task_symbol

__all__ = [
    "ADAPTED",
    "BAND",
    "FIGURE_KINDS",
    "applicable_kinds",
    "error_figure",
    "force_figure",
    "gains_figure",
    "plot",
    "position_figure",
    "torque_figure",
]

BAND = 1e-3
"""The ‖e‖ band [m] the error figure draws: the settling tolerance of the
metrics (:data:`impedance.results.metrics.SETTLING_TOLERANCE`, tested equal)."""

ADAPTED = ("A_hat", "B_hat", "c_hat")
"""The diagnostics the gains figure draws (the adaptive controller's)."""


def position_figure(
    result: RunLike, title: str | None = None, *, constraint: bool = False
) -> Figure:
    """Position tracking (paper Figs. 2 and 5): one axes per task axis with the
    actual position ``r`` [m] solid and the desired ``r_d`` [m] dashed, against
    ``t`` [s]. With ``constraint``, the constraint's rest position ``r_e`` [m]
    (eq. (5)) is drawn dotted too."""
    m = result.task_dim
    fig = new_figure(m)
    axes = column_axes(fig, m)
    for i, ax in enumerate(axes):
        ax.plot(result.t, result.r[:, i], label=task_symbol(result, "r", i), **ACTUAL)
        ax.plot(result.t, result.r_d[:, i], label=task_symbol(result, "r", i, "d"), **DESIRED)
        if constraint:
            ax.plot(
                result.t,
                result.r_e[:, i],
                label=task_symbol(result, "r", i, "e"),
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
    force ``f_d`` [N] dashed, against ``t`` [s]."""
    m = result.task_dim
    fig = new_figure(m)
    axes = column_axes(fig, m)
    for i, ax in enumerate(axes):
        ax.plot(result.t, result.f[:, i], label=task_symbol(result, "f", i), **ACTUAL)
        ax.plot(result.t, result.f_d[:, i], label=task_symbol(result, "f", i, "d"), **DESIRED)
        ax.set_ylabel(f"{task_symbol(result, 'f', i)} [N]")
    shade_contacts(result, axes)
    return finish(fig, axes, figure_title(result, "contact force", title))


def torque_figure(result: RunLike, title: str | None = None) -> Figure:
    """Joint torques (paper Figs. 4 and 7): one axes per joint with the
    commanded torque ``τ_j`` [N m] against ``t`` [s]."""
    n = result.n_joints
    fig = new_figure(n)
    axes = column_axes(fig, n)
    for j, ax in enumerate(axes):
        symbol = rf"$\tau_{{{j + 1}}}$"
        ax.plot(result.t, result.tau[:, j], label=symbol, color=f"C{j}", **ACTUAL)
        ax.set_ylabel(f"{symbol} [N m]")
    return finish(fig, axes, figure_title(result, "joint torques", title))


def gains_figure(result: RunLike, title: str | None = None) -> Figure:
    """The adapted impedance parameters against ``t`` [s], three axes: every
    entry of ``Â`` [1/s] (eq. (22)), every entry of ``B̂`` [1/s²] (eq. (23)) and
    every component of ``ĉ`` [m/s²] (eq. (21))."""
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
    named = result.named_axes
    names = result.task_axes

    def sub(a: int, b: int) -> str:
        return f"{names[a]}{names[b]}" if named else f"{names[a]},{names[b]}"

    for ax, arr, sym, unit in (
        (axes[0], A_hat, r"\hat{A}", "[1/s]"),
        (axes[1], B_hat, r"\hat{B}", "[1/s$^2$]"),
    ):
        for a in range(m):
            for b in range(m):
                ax.plot(result.t, arr[:, a, b], label=f"${sym}_{{{sub(a, b)}}}$", **ACTUAL)
        ax.set_ylabel(f"${sym}$ {unit}")
    for i in range(m):
        axes[2].plot(result.t, c_hat[:, i], label=rf"$\hat{{c}}_{{{names[i]}}}$", **ACTUAL)
    axes[2].set_ylabel(r"$\hat{c}$ [m/s$^2$]")
    return finish(fig, axes, figure_title(result, "adapted impedance parameters", title))


def error_figure(
    result: RunLike,
    title: str | None = None,
    *,
    tolerance: float | None = BAND,
) -> Figure:
    """Position error norm ‖e‖ [m] (solid) and, when the controller has a
    reference model, its ‖e_m‖ [m] (eq. (8), dashed) against ``t`` [s], on a
    log axis. Zero values are left out (a log axis cannot show them); the axis
    is linear if nothing is positive. ``tolerance`` [m] draws the settling
    threshold of the metrics (``None``: no line)."""
    fig = new_figure(1)
    (ax,) = column_axes(fig, 1)
    positive = False
    curves = [(result.e, r"$\|e\|$", ACTUAL)]
    if "e_m" in result.diagnostics:
        curves.append((result.diagnostics["e_m"], r"$\|e_m\|$ (reference model)", DESIRED))
    for arr, label, style in curves:
        norm = np.linalg.norm(arr, axis=1)
        positive |= bool(np.any(norm > 0.0))
        ax.plot(result.t, np.where(norm > 0.0, norm, np.nan), label=label, **style)
    if tolerance is not None:
        ax.axhline(tolerance, color="0.4", linestyle=":", label=f"{1e3 * tolerance:g} mm")
        positive = True
    if positive:
        ax.set_yscale("log")
    ax.set_ylabel(r"$\|e\|$ [m]")
    return finish(fig, [ax], figure_title(result, "position error", title))


FIGURE_KINDS: dict[str, Callable[..., Figure]] = {
    "position": position_figure,
    "force": force_figure,
    "torque": torque_figure,
    "gains": gains_figure,
    "error": error_figure,
    "contact": contact_figure,  # runs on a unilateral surface (plotting/contact.py)
}
"""The figure functions by the ``kind`` name used in :func:`plot`."""


def applicable_kinds(result: RunLike) -> tuple[str, ...]:
    """The figure kinds that apply to ``result``: all but ``"gains"`` for a
    controller that adapts nothing, and ``"contact"`` only on a unilateral surface."""
    adapts = all(name in result.diagnostics for name in ADAPTED)
    return tuple(
        kind
        for kind in FIGURE_KINDS
        if (adapts or kind != "gains") and (kind != "contact" or has_contact(result))
    )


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
    return make(result, **kwargs)
