"""Several runs of one scenario overlaid: position, error, force and torque
figures (``impedance compare`` writes them).

Runs often lie on each other (two controllers with the same torque at
``t = 0``, a baseline that tracks like another): each run gets its own colour
and line style, each later one narrower and broken and drawn above the
earlier ones (:data:`~impedance.plotting.style.SERIES`), so a line under
another stays visible around it; a run named after a controller kind gets
that kind's style in every figure (:func:`~impedance.plotting.style.run_styles`).
A reference (the desired signal) is a wide light band beneath them all.
Runs on a unilateral surface show their contact intervals as strips along
the top of every time axes, one row per run in its colour, and their force
in the surface's frame (``f_n``, ``|f_t|``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .contact import (
    CONTACT_SHADE,
    contact_frame_of,
    never_touched,
    note_no_contact,
    regulates_force,
    split_force,
)
from .decimate import plot_series
from .figures import BAND
from .layout import column_axes, finish, new_figure
from .limits import LIMIT_SHOWN, effort_limits
from .protocol import RunLike, check_run
from .span import NOTE, floor_log_axis
from .style import REFERENCE, coincident, run_styles, torque_label

__all__ = [
    "CONTACT_STRIP",
    "OVERLAY_KINDS",
    "check_overlay_kinds",
    "check_overlay_runs",
    "overlay",
    "overlay_figure",
    "overlay_figures",
    "shade_run_contacts",
]

Signal = Callable[[RunLike], np.ndarray]

CONTACT_STRIP = 0.04
"""Height of one run's contact strip, as a fraction of the axes' height."""

OVERLAY_KINDS = ("position", "error", "force", "torque")
"""The figures of :func:`overlay_figures`, in its order."""


def overlay(
    runs: Mapping[str, RunLike],
    title: str,
    panels: Sequence[tuple[str, Signal, Signal | None]],
    *,
    log: bool = False,
    levels: Mapping[str, float] | None = None,
    reference_run: str | None = None,
    reference_label: str = "desired",
    bounds: Sequence[float | None] | None = None,
) -> Figure:
    """One axes per ``(ylabel, signal, reference)``: ``signal(run)`` of every
    run in its own style (:func:`~impedance.plotting.style.run_styles`),
    labelled by its name in ``runs``, and ``reference(run)`` of the first run
    (or of ``runs[reference_run]``) as a light band beneath them (when given),
    labelled ``reference_label``; each run's contact intervals as a strip
    along the top (:func:`shade_run_contacts`). ``levels`` ``{label: value}`` are drawn as
    dotted horizontal lines in every axes; ``bounds[i]`` (when not ``None``)
    as ``±bounds[i]`` dashed in axes ``i`` (an actuator's effort limit [N m]),
    said in a note above the axes' right end. ``log``: a log axis, floored
    :data:`~impedance.plotting.style.LOG_DECADES` decades below its top."""
    if not runs:
        raise InvalidInputError("overlay: no runs")
    for name, run in runs.items():
        check_run(run, f"overlay: run {name!r}")
    fig = new_figure(len(panels))
    axes = column_axes(fig, len(panels))
    first = next(iter(runs.values()))
    styles = run_styles(runs)
    source = first if reference_run is None else runs[reference_run]
    same: list[list[int | None]] = []  # per panel, the earlier run each run lies on
    for i, (ax, (ylabel, signal, reference)) in enumerate(zip(axes, panels, strict=True)):
        drawn = []
        if reference is not None:
            plot_series(ax, source.t, reference(source), label=reference_label, **REFERENCE)
        for name, run in runs.items():
            label = name if run.complete else f"{name} (incomplete)"
            drawn.append(signal(run))
            plot_series(ax, run.t, drawn[-1], label=label, **styles[name])
        same.append(coincident(drawn))
        for text, value in (levels or {}).items():
            ax.axhline(value, color="0.4", linestyle=":", label=text)
            drawn.append(np.array([value]))
        bound = None if bounds is None else bounds[i]
        if bound is not None:
            for sign in (1.0, -1.0):
                ax.axhline(sign * bound, color="0.3", linestyle="--", linewidth=1.0)
            ax.set_title(f"dashed: ±{bound:.4g} N m effort limit", loc="right", **NOTE)
        if log:
            unit = ylabel.rsplit("[", 1)[-1].rstrip("]") if ylabel.endswith("]") else ""
            floor_log_axis(ax, drawn, unit)
        ax.set_ylabel(ylabel)
    rows = shade_run_contacts(runs, axes, styles)
    finish(fig, axes, title, relabel=_on_earlier(runs, same))
    if rows:  # room above the data for the strips
        for ax in axes:
            _raise_top(ax, rows * CONTACT_STRIP)
    return fig


def _on_earlier(
    runs: Mapping[str, RunLike], same: Sequence[Sequence[int | None]]
) -> dict[str, str]:
    """The legend text of each run that lies on one earlier run in every panel
    (``same``: per panel, :func:`~impedance.plotting.style.coincident` of the
    runs' signals): ``"classical\n(on adaptive)"``, so that a reader who sees
    one line where the legend names two knows why (two baselines in free
    space, each the same law)."""
    names = list(runs)
    labels = [n if run.complete else f"{n} (incomplete)" for n, run in runs.items()]
    relabel = {}
    for j, label in enumerate(labels):
        under = {panel[j] for panel in same}
        if len(under) == 1 and (i := under.pop()) is not None:
            relabel[label] = f"{label}\n(on {names[i]})"
    return relabel


def _raise_top(ax: Axes, fraction: float) -> None:
    """Raise the top of ``ax``'s y range so the data keep their span below
    the top ``fraction`` of the axes (on a log axis, in decades)."""
    low, high = ax.get_ylim()
    if ax.get_yscale() == "log":
        a, b = np.log10(low), np.log10(high)
        ax.set_ylim(low, 10.0 ** (a + (b - a) / (1.0 - fraction)))
    else:
        ax.set_ylim(low, low + (high - low) / (1.0 - fraction))


def _spans_of(run: RunLike) -> np.ndarray:
    """The run's contact intervals [s] (k, 2); (0, 2) for a run without any."""
    spans = getattr(run, "contact_intervals", None)
    return np.zeros((0, 2)) if spans is None else np.asarray(spans, dtype=float).reshape(-1, 2)


def shade_run_contacts(
    runs: Mapping[str, RunLike], axes: Sequence[Axes], styles: Mapping[str, dict]
) -> int:
    """Each run's contact intervals (its ``contact_intervals``) on every one of
    ``axes`` (time on x): a strip :data:`CONTACT_STRIP` high along the top, the
    first run's uppermost, in the run's colour (``styles[name]``), labelled
    "<name> in contact" once per axes; nothing for a run without intervals.
    Returns the number of strip rows (the runs' count when any run has a
    contact interval, else 0)."""
    if not any(np.size(_spans_of(run)) for run in runs.values()):
        return 0  # no run recorded, or had, a contact: no strips, no room kept for them
    for k, (name, run) in enumerate(runs.items()):
        spans = _spans_of(run)
        top = 1.0 - k * CONTACT_STRIP
        shade = {**CONTACT_SHADE, "color": styles[name]["color"], "alpha": 0.55}
        for ax in axes:
            for j, (start, end) in enumerate(spans):
                label = f"{name} in contact" if j == 0 else None
                ax.axvspan(start, end, ymin=top - CONTACT_STRIP, ymax=top, label=label, **shade)
    return len(runs)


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
    1 mm band), ``"force"`` (runs on a unilateral surface: ``f_n`` and ``|f_t|``
    [N] in the surface's frame, :func:`_contact_force_overlay`; else for a 2-D
    task with a constraint ``normal``: the force along the unit normal ``n``
    and the tangent ``t`` [N]; else per task axis; targets as the band) and
    ``"torque"`` (τ_j [N m]). Every figure shows each run's contact intervals
    (:func:`shade_run_contacts`). One figure alone: :func:`overlay_figure`
    (which checks ``runs``)."""
    return {kind: overlay_figure(runs, kind, normal) for kind in OVERLAY_KINDS}


def check_overlay_runs(runs: Mapping[str, RunLike]) -> None:
    """Raise :class:`~impedance.errors.InvalidInputError` unless ``runs`` is a
    non-empty mapping whose first value is a run (:func:`overlay_figures`)."""
    if not isinstance(runs, Mapping):
        raise InvalidInputError(
            f"overlay_figures: expected a mapping of names to runs, got {type(runs).__name__}"
        )
    if not runs:
        raise InvalidInputError("overlay_figures: no runs")
    check_run(next(iter(runs.values())), "overlay_figures")


def check_overlay_kinds(kinds: Sequence[str], where: str) -> None:
    """Raise :class:`~impedance.errors.InvalidInputError` (from ``where``) for a
    kind that is not one of :data:`OVERLAY_KINDS`."""
    unknown = [kind for kind in kinds if kind not in OVERLAY_KINDS]
    if unknown:
        raise InvalidInputError(
            f"{where}: unknown kind(s) {unknown}; the kinds are {', '.join(OVERLAY_KINDS)}"
        )


def overlay_figure(
    runs: Mapping[str, RunLike], kind: str, normal: np.ndarray | None = None
) -> Figure:
    """The :func:`overlay_figures` figure of ``kind`` (one of :data:`OVERLAY_KINDS`),
    drawn alone."""
    check_overlay_kinds([kind], "overlay_figure")
    check_overlay_runs(runs)
    first = next(iter(runs.values()))
    name, axes = first.name, first.task_axes
    if kind == "position":
        return overlay(
            runs,
            f"{name}: position",
            [(f"{a} [m]", _axis("r", i), _axis("r_d", i)) for i, a in enumerate(axes)],
        )
    if kind == "error":
        return overlay(
            runs,
            f"{name}: position error",
            [("‖e‖ [m]", _error_norm, None)],
            log=True,
            levels={f"{1e3 * BAND:g} mm band": BAND},
        )
    if kind == "force":
        frames = {name: contact_frame_of(run) for name, run in runs.items()}
        if all(frame is not None for frame in frames.values()):
            return _contact_force_overlay(runs, frames, name)
        if normal is not None and first.task_dim == 2:
            n = np.asarray(normal, dtype=float)
            n = n / np.linalg.norm(n)
            tangent = np.array([-n[1], n[0]])
            return overlay(
                runs,
                f"{name}: contact force along the normal n and the tangent t",
                [
                    (r"$n^T f$ [N]", _component("f", n), _component("f_d", n)),
                    (r"$t^T f$ [N]", _component("f", tangent), _component("f_d", tangent)),
                ],
            )
        return overlay(
            runs,
            f"{name}: contact force",
            [(f"$f_{{{a}}}$ [N]", _axis("f", i), _axis("f_d", i)) for i, a in enumerate(axes)],
        )
    return overlay(  # "torque"
        runs,
        f"{name}: joint torques",
        [(torque_label(j), _axis("tau", j), None) for j in range(first.n_joints)],
        bounds=_shown_limits(runs),
    )


def _shown_limits(runs: Mapping[str, RunLike]) -> list[float | None]:
    """Per joint, the effort limit [N m] of the first run's actuators when a
    run's torque reaches :data:`~impedance.plotting.limits.LIMIT_SHOWN` of it
    (the torque figure's rule), else ``None``."""
    limits = effort_limits(next(iter(runs.values())))
    peaks = np.max([np.max(np.abs(run.tau), axis=0, initial=0.0) for run in runs.values()], axis=0)
    return [
        None if limit is None or peak < LIMIT_SHOWN * limit else limit
        for limit, peak in zip(limits, peaks, strict=True)
    ]


def _contact_force_overlay(
    runs: Mapping[str, RunLike], frames: Mapping[str, Any], scenario: str
) -> Figure:
    """``f_n`` and ``|f_t|`` [N] of every run in its surface frame (the runs'
    ``contact_frame()``), with the desired force of the first run whose
    controller regulates one (:func:`~impedance.plotting.contact.regulates_force`;
    split along that run's normals) as the band, named after it; no band when
    none does (the adaptive law has no ``f_d`` input). When no run touched its
    surface, the axes say so (:func:`~impedance.plotting.contact.note_no_contact`)."""
    source = next((name for name, run in runs.items() if regulates_force(run)), None)
    by_run = {id(run): frame for run, frame in zip(runs.values(), frames.values(), strict=True)}

    def component(*, normal: bool, desired: bool) -> Signal:
        def signal(run: RunLike) -> np.ndarray:
            frame = by_run[id(run)]  # the same run under two names: the same frame
            if desired:
                return split_force(run.f_d, frame)[0 if normal else 1]
            return frame.f_n if normal else frame.f_t_norm

        return signal

    with_target = source is not None
    fig = overlay(
        runs,
        f"{scenario}: contact force in the surface's frame",
        [
            (
                "normal $f_n$ [N]",
                component(normal=True, desired=False),
                component(normal=True, desired=True) if with_target else None,
            ),
            (
                "tangential $|f_t|$ [N]",
                component(normal=False, desired=False),
                component(normal=False, desired=True) if with_target else None,
            ),
        ],
        reference_run=source,
        reference_label=f"desired f_d ({source})",
    )
    if all(never_touched(run) for run in runs.values()):  # zero forces, for a reason
        note_no_contact(next(iter(runs.values())), fig.axes, y=0.75)
    return fig
