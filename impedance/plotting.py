"""Figures of a :class:`~impedance.result.SimulationResult`, laid out like the paper's.

* :func:`position_figure`: ``x, x_d, y, y_d`` against ``t`` (paper Figs. 2 and 5);
* :func:`force_figure`: ``f`` and ``f_d`` per axis (Figs. 3 and 6);
* :func:`torque_figure`: ``τ_1, τ_2`` (Figs. 4 and 7);
* :func:`gains_figure`: the adapted ``Â, B̂`` entries and ``ĉ`` components, eqs. (21)-(23)
  (not in the paper);
* :func:`error_figure`: ‖e‖ and the reference model's ‖e_m‖ on a log axis.

Every function returns a :class:`matplotlib.figure.Figure` built directly (not
through :mod:`matplotlib.pyplot`): no global figure registry, no window, any
backend. Display one in a notebook by leaving it as a cell's value; write it
with :func:`save_figure`. Task-axis names come from the scenario's
``robot.task_axes`` when present (``x, y`` for the paper's arm), else
``1 ... m``; titles carry the scenario's ``name``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any

import matplotlib as mpl
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .errors import InvalidInputError
from .result import SETTLING_TOLERANCE, SimulationResult, atomic_write

__all__ = [
    "FIGURE_KINDS",
    "error_figure",
    "force_figure",
    "gains_figure",
    "paper_figures",
    "plot",
    "position_figure",
    "save_figure",
    "torque_figure",
]

_WIDTH = 7.0  # [in]
_ROW_HEIGHT = 2.4  # [in] per axes
_DESIRED = {"linestyle": "--", "linewidth": 1.4}
_ACTUAL = {"linestyle": "-", "linewidth": 1.4}


# --------------------------------------------------------------------------- helpers


def _named_axes(result: SimulationResult) -> bool:
    """True when the scenario names the task axes (``x``, ``y``, ...)."""
    robot = result.scenario.get("robot")
    return isinstance(robot, dict) and robot.get("task_axes") is not None


def _task_symbol(result: SimulationResult, base: str, i: int, extra: str = "") -> str:
    """Mathtext for component ``i`` of task vector ``base`` (``r`` gives ``x`` when
    the axes are named), with an optional extra subscript such as ``d``."""
    axis = result.task_axes[i]
    if base == "r":
        if _named_axes(result):
            return f"${axis}_{{{extra}}}$" if extra else f"${axis}$"
        return f"$r_{{{extra},{axis}}}$" if extra else f"$r_{{{axis}}}$"
    sub = f"{axis}{extra}" if _named_axes(result) else (f"{extra},{axis}" if extra else axis)
    return f"${base}_{{{sub}}}$"


def _title(result: SimulationResult, what: str, title: str | None) -> str:
    if title is not None:
        return title
    text = f"{result.name}: {what}"
    if not result.complete:
        text += " (incomplete run)"
    return text


def _column(fig: Figure, rows: int) -> list[Axes]:
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    return list(axes)


def _new_figure(rows: int) -> Figure:
    return Figure(figsize=(_WIDTH, 0.8 + _ROW_HEIGHT * rows), layout="constrained")


def _finish(fig: Figure, axes: Sequence[Axes], title: str) -> Figure:
    for ax in axes:
        ax.grid(True, alpha=0.35)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------- figures


def position_figure(
    result: SimulationResult, title: str | None = None, *, constraint: bool = False
) -> Figure:
    """Position tracking (paper Figs. 2 and 5): one axes per task axis with the
    actual position ``r`` [m] solid and the desired ``r_d`` [m] dashed, against
    ``t`` [s]. With ``constraint``, the constraint's rest position ``r_e`` [m]
    (eq. (5)) is drawn dotted too."""
    m = result.task_dim
    fig = _new_figure(m)
    axes = _column(fig, m)
    for i, ax in enumerate(axes):
        ax.plot(result.t, result.r[:, i], label=_task_symbol(result, "r", i), **_ACTUAL)
        ax.plot(result.t, result.r_d[:, i], label=_task_symbol(result, "r", i, "d"), **_DESIRED)
        if constraint:
            ax.plot(
                result.t,
                result.r_e[:, i],
                label=_task_symbol(result, "r", i, "e"),
                linestyle=":",
                linewidth=1.2,
                color="0.4",
            )
        ax.set_ylabel(f"{_task_symbol(result, 'r', i)} [m]")
    return _finish(fig, axes, _title(result, "position tracking", title))


def force_figure(result: SimulationResult, title: str | None = None) -> Figure:
    """Force tracking (paper Figs. 3 and 6): one axes per task axis with the
    contact force ``f = K_e (r_e - r)`` [N] (eq. (5)) solid and the desired
    force ``f_d`` [N] dashed, against ``t`` [s]."""
    m = result.task_dim
    fig = _new_figure(m)
    axes = _column(fig, m)
    for i, ax in enumerate(axes):
        ax.plot(result.t, result.f[:, i], label=_task_symbol(result, "f", i), **_ACTUAL)
        ax.plot(result.t, result.f_d[:, i], label=_task_symbol(result, "f", i, "d"), **_DESIRED)
        ax.set_ylabel(f"{_task_symbol(result, 'f', i)} [N]")
    return _finish(fig, axes, _title(result, "contact force", title))


def torque_figure(result: SimulationResult, title: str | None = None) -> Figure:
    """Joint torques (paper Figs. 4 and 7): one axes per joint with the
    commanded torque ``τ_j`` [N m] against ``t`` [s]."""
    n = result.n_joints
    fig = _new_figure(n)
    axes = _column(fig, n)
    for j, ax in enumerate(axes):
        symbol = rf"$\tau_{{{j + 1}}}$"
        ax.plot(result.t, result.tau[:, j], label=symbol, color=f"C{j}", **_ACTUAL)
        ax.set_ylabel(f"{symbol} [N m]")
    return _finish(fig, axes, _title(result, "joint torques", title))


def gains_figure(result: SimulationResult, title: str | None = None) -> Figure:
    """The adapted impedance parameters against ``t`` [s], three axes: every
    entry of ``Â`` [1/s] (eq. (22)), every entry of ``B̂`` [1/s²] (eq. (23)) and
    every component of ``ĉ`` [m/s²] (eq. (21))."""
    m = result.task_dim
    fig = _new_figure(3)
    axes = _column(fig, 3)
    named = _named_axes(result)
    names = result.task_axes

    def sub(a: int, b: int) -> str:
        return f"{names[a]}{names[b]}" if named else f"{names[a]},{names[b]}"

    for ax, arr, sym, unit in (
        (axes[0], result.A_hat, r"\hat{A}", "[1/s]"),
        (axes[1], result.B_hat, r"\hat{B}", "[1/s$^2$]"),
    ):
        for a in range(m):
            for b in range(m):
                ax.plot(result.t, arr[:, a, b], label=f"${sym}_{{{sub(a, b)}}}$", **_ACTUAL)
        ax.set_ylabel(f"${sym}$ {unit}")
    for i in range(m):
        axes[2].plot(result.t, result.c_hat[:, i], label=rf"$\hat{{c}}_{{{names[i]}}}$", **_ACTUAL)
    axes[2].set_ylabel(r"$\hat{c}$ [m/s$^2$]")
    return _finish(fig, axes, _title(result, "adapted impedance parameters", title))


def error_figure(
    result: SimulationResult,
    title: str | None = None,
    *,
    tolerance: float | None = SETTLING_TOLERANCE,
) -> Figure:
    """Position error norm ‖e‖ [m] (solid) and the reference model's ‖e_m‖ [m]
    (eq. (8), dashed) against ``t`` [s], on a log axis. Zero values are left
    out (a log axis cannot show them); the axis is linear if nothing is
    positive. ``tolerance`` [m] draws the settling threshold of
    :meth:`~impedance.result.SimulationResult.metrics` (``None``: no line)."""
    fig = _new_figure(1)
    (ax,) = _column(fig, 1)
    positive = False
    for arr, label, style in (
        (result.e, r"$\|e\|$", _ACTUAL),
        (result.e_m, r"$\|e_m\|$ (reference model)", _DESIRED),
    ):
        norm = np.linalg.norm(arr, axis=1)
        positive |= bool(np.any(norm > 0.0))
        ax.plot(result.t, np.where(norm > 0.0, norm, np.nan), label=label, **style)
    if tolerance is not None:
        ax.axhline(tolerance, color="0.4", linestyle=":", label=f"{1e3 * tolerance:g} mm")
        positive = True
    if positive:
        ax.set_yscale("log")
    ax.set_ylabel(r"$\|e\|$ [m]")
    return _finish(fig, [ax], _title(result, "position error", title))


FIGURE_KINDS: dict[str, Callable[..., Figure]] = {
    "position": position_figure,
    "force": force_figure,
    "torque": torque_figure,
    "gains": gains_figure,
    "error": error_figure,
}
"""The figure functions by the ``kind`` name used in :func:`plot`."""


def plot(result: SimulationResult, kind: str = "all", **kwargs: Any) -> Figure | dict[str, Figure]:
    """The figure of ``kind`` (a key of :data:`FIGURE_KINDS`, ``kwargs`` passed
    on), or with ``"all"`` a dict of every figure by kind (no ``kwargs``)."""
    if kind == "all":
        if kwargs:
            raise InvalidInputError(
                f"plot: kind 'all' takes no options, got {', '.join(sorted(kwargs))}; "
                "ask for one kind to pass options"
            )
        return {name: make(result) for name, make in FIGURE_KINDS.items()}
    try:
        make = FIGURE_KINDS[kind]
    except (KeyError, TypeError):
        raise InvalidInputError(
            f"plot: unknown kind {kind!r}; expected 'all' or one of {', '.join(FIGURE_KINDS)}"
        ) from None
    return make(result, **kwargs)


# --------------------------------------------------------------------------- files

_REPRODUCIBLE = {"svg": {"Date": None}, "pdf": {"CreationDate": None}}


def save_figure(
    fig: Figure,
    path_without_suffix: str | os.PathLike[str],
    formats: Sequence[str] = ("png", "svg"),
    *,
    dpi: float = 150,
) -> list[Path]:
    """Write ``fig`` as ``path_without_suffix.<format>`` for every format.

    Each file is written atomically (temporary file in the same folder, then
    ``os.replace``); missing folders are created and existing files replaced.
    SVG and PDF are written without a creation date (and SVG with fixed ids),
    so the same figure gives the same bytes. Returns the paths in ``formats``
    order. Raises :class:`~impedance.errors.InvalidInputError` for a format
    matplotlib cannot write and :class:`~impedance.errors.OutputError` when a
    file cannot be written.
    """
    if isinstance(formats, str):
        formats = (formats,)
    supported = fig.canvas.get_supported_filetypes()
    bad = [f for f in formats if f not in supported]
    if bad or not formats:
        raise InvalidInputError(
            f"save_figure: unsupported format(s) {bad or '(none given)'}; "
            f"matplotlib writes {', '.join(sorted(supported))}"
        )
    base = Path(path_without_suffix)
    paths = []
    for fmt in formats:
        path = base.with_name(f"{base.name}.{fmt}")

        def write(fh: IO[bytes], fmt: str = fmt) -> None:
            with mpl.rc_context({"svg.hashsalt": "impedance"}):
                fig.savefig(fh, format=fmt, dpi=dpi, metadata=_REPRODUCIBLE.get(fmt))

        paths.append(atomic_write(path, write))
    return paths


def paper_figures(
    result: SimulationResult,
    out_dir: str | os.PathLike[str],
    numbers: Sequence[int] = (2, 3, 4),
    gains_name: str | None = None,
    *,
    formats: Sequence[str] = ("png", "svg"),
    dpi: float = 150,
) -> list[Path]:
    """Write the paper's three figures of one run, plus the gains figure, to ``out_dir``.

    ``numbers = (a, b, c)`` are the paper's figure numbers: ``(2, 3, 4)`` for
    the undisturbed run, ``(5, 6, 7)`` for the disturbed one. Writes
    ``fig{a}_position``, ``fig{b}_force``, ``fig{c}_torque`` and the
    :func:`gains_figure` as ``gains_name`` (default ``fig{a}-{c}_gains``), each
    in every format (``dpi`` for raster ones). Returns the paths written.
    """
    try:
        a, b, c = (int(k) for k in numbers)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"paper_figures: numbers must be three figure numbers, e.g. (2, 3, 4), got {numbers!r}"
        ) from None
    if gains_name is None:
        gains_name = f"fig{a}-{c}_gains"
    if not gains_name or Path(gains_name).name != gains_name:
        raise InvalidInputError(
            f"paper_figures: gains_name must be a plain file name without folder, got "
            f"{gains_name!r}"
        )
    suffix = "" if result.complete else " (incomplete run)"
    out = Path(out_dir)
    jobs = (
        (f"fig{a}_position", position_figure, f"Position tracking (cf. paper Fig. {a})"),
        (f"fig{b}_force", force_figure, f"Contact force (cf. paper Fig. {b})"),
        (f"fig{c}_torque", torque_figure, f"Joint torques (cf. paper Fig. {c})"),
        (gains_name, gains_figure, "Adapted impedance parameters, eqs. (21)-(23)"),
    )
    paths: list[Path] = []
    for stem, make, what in jobs:
        fig = make(result, title=f"{what}: {result.name}{suffix}")
        paths.extend(save_figure(fig, out / stem, formats, dpi=dpi))
    return paths
