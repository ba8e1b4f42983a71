"""Figures of contact with a unilateral surface.

* :func:`shade_contacts`: shades the contact intervals of a run (the start
  and end times the simulator's events located) on time axes; the position
  and force figures call it, so a run on a surface shows its contact phases;
* :func:`contact_force_figure`: the contact force in the surface's own frame,
  the normal force ``f_n`` and the tangential force ``|f_t|`` [N] against
  time (the force figure of a run on a surface), with the target that the
  run's controller has: its desired force ``f_d`` (the baselines), the
  force its law converges to (the adaptive law), or none; the title says which;
* :func:`contact_figure`: the normal force ``f_n = nᵀ f`` [N] against the
  penetration ``δ = max(0, -nᵀ (r - r_e))`` [mm]: the normal law as the tip
  met it, with its hysteresis (a damped surface returns less force on the
  way out than it took on the way in).

They read what a :class:`~impedance.results.result.SimulationResult` of a
unilateral contact records, ``contact_intervals``, ``environment``,
``controller_parameters`` and its contact frames (``contact_frame()``,
``equilibrium_contact_frame()``), as optional attributes: any other run
draws nothing extra (the plotting layer sits below the results and computes
no surface geometry of its own).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .decimate import plot_series
from .layout import column_axes, finish, new_figure, single_axes
from .protocol import RunLike, check_run
from .span import NOTE
from .style import ACTUAL, DESIRED, figure_title

__all__ = [
    "CONTACT_SHADE",
    "NO_CONTACT",
    "ForceTarget",
    "contact_figure",
    "contact_force_figure",
    "contact_frame_of",
    "force_target",
    "has_contact",
    "never_touched",
    "note_no_contact",
    "regulates_force",
    "shade_contacts",
    "split_force",
]

CONTACT_SHADE: dict[str, Any] = {"color": "0.55", "alpha": 0.18, "linewidth": 0.0, "zorder": 0}
"""How a contact interval is shaded."""


NO_CONTACT = "no contact: the tool never touched the surface in this run"
"""The note of a contact figure of a run that recorded no contact interval."""


def _intervals(run: Any) -> np.ndarray | None:
    spans = getattr(run, "contact_intervals", None)
    return None if spans is None else np.asarray(spans, dtype=float).reshape(-1, 2)


def _environment(run: Any) -> dict[str, Any]:
    """The run's contact description (``{}`` when it records none)."""
    environment = getattr(run, "environment", None)
    return environment if isinstance(environment, dict) else {}


def has_contact(run: Any) -> bool:
    """True when ``run`` recorded contact intervals and the surface: a plane's
    normal, or a curved surface its contact frame can be computed on."""
    if _intervals(run) is None:
        return False
    if _environment(run).get("normal") is not None:
        return True
    return _environment(run).get("kind") == "surface" and contact_frame_of(run) is not None


def never_touched(run: Any) -> bool:
    """True when ``run`` recorded contact intervals and there are none: the
    surface was there, the tool never touched it."""
    spans = _intervals(run)
    return spans is not None and len(spans) == 0


def note_no_contact(run: Any, axes: Sequence[Axes], y: float = 0.5) -> None:
    """Write :data:`NO_CONTACT` across each of ``axes`` (at height ``y`` of the
    axes) when ``run`` :func:`never_touched` its surface: the figure is empty
    (or its force zero) because nothing happened, not because it failed."""
    if not never_touched(run):
        return
    for ax in axes:
        ax.text(
            0.5,
            y,
            NO_CONTACT,
            ha="center",
            va="center",
            transform=ax.transAxes,
            **{**NOTE, "fontsize": "small"},
        )


def contact_frame_of(run: Any, which: str = "contact_frame") -> Any:
    """The run's contact force in the surface's frame (``which``:
    ``"contact_frame"``, the recorded force; ``"equilibrium_contact_frame"``,
    the force on the desired motion), a
    :class:`~impedance.results.contact_frame.ContactFrame`; ``None`` for a run
    without contact intervals or a surface."""
    method = getattr(run, which, None)
    if _intervals(run) is None or not callable(method):
        return None
    return method()


def _parameters(run: Any) -> dict[str, Any]:
    parameters = getattr(run, "controller_parameters", None)
    return parameters if isinstance(parameters, dict) else {}


def regulates_force(run: Any) -> bool:
    """True when the run's controller takes a desired force ``f_d`` as input:
    its recorded parameters name one (classical impedance, force tracking).
    The same rule as :func:`impedance.results.contact_metrics.regulates_force`
    (tested equal)."""
    return "f_d" in _parameters(run)


def _adapts_offset(run: Any) -> bool:
    """True for an adaptive law that integrates ``ĉ`` (eq. (21)): its
    equilibrium is ``e = 0`` (the ``adaptive-frozen`` ablation, which holds
    ``ĉ``, rests at ``B̂⁻¹ ĉ(0)`` instead)."""
    parameters = _parameters(run)
    return "Q_c" in parameters and "c_hat" in parameters.get("adapting", ["c_hat"])


class ForceTarget(NamedTuple):
    """What the force figure draws dashed beside a run's contact force."""

    kind: str
    """``"desired"`` (the controller's ``f_d``), ``"equilibrium"`` (the force
    the adaptive law converges to) or ``"none"``."""
    f_n: np.ndarray | None
    """Its normal part [N] (N,), nan where it does not apply; ``None`` for ``"none"``."""
    f_t: np.ndarray | None
    """Its tangential magnitude [N] (N,)."""
    caption: str
    """What the dashed lines are, for the figure's title."""


def split_force(force: np.ndarray, frame: Any) -> tuple[np.ndarray, np.ndarray]:
    """A force [N] (N, m) along the normals of ``frame`` (a
    :class:`~impedance.results.contact_frame.ContactFrame`) and across them:
    ``(nᵀ f, |f - (nᵀ f) n|)``, each (N,)."""
    force = np.asarray(force, dtype=float)
    along = np.einsum("ij,ij->i", force, frame.normal)
    return along, np.linalg.norm(force - along[:, None] * frame.normal, axis=1)


def force_target(run: Any, frame: Any) -> ForceTarget:
    """The target of a run's contact force in the surface's ``frame`` (the
    run's :class:`~impedance.results.contact_frame.ContactFrame`):

    * a controller with a desired force (:func:`regulates_force`): ``f_d`` split
      along the frame's normal, ``nᵀ f_d`` and ``|f_d - (nᵀ f_d) n|``; force
      tracking applies it only where the measured ``‖f‖`` exceeds its
      ``contact_force`` (elsewhere nan: not drawn);
    * an adaptive law that integrates ``ĉ``: no ``f_d`` input; its equilibrium
      is ``e = 0``, so the force it converges to is the surface's force on the
      desired motion (``equilibrium_contact_frame``,
      :mod:`impedance.results.contact_equilibrium`);
    * any other run: nothing."""
    parameters = _parameters(run)
    if regulates_force(run):
        along, across = split_force(run.f_d, frame)
        caption = "dashed: the desired force f_d"
        if "contact_force" in parameters:  # force tracking: f_d in contact only
            threshold = float(parameters["contact_force"])
            off = np.linalg.norm(np.asarray(run.f, dtype=float), axis=1) <= threshold
            along, across = np.where(off, np.nan, along), np.where(off, np.nan, across)
            caption += f", applied in contact (‖f‖ > {threshold:g} N)"
        return ForceTarget("desired", along, across, caption)
    if _adapts_offset(run):
        limit = contact_frame_of(run, "equilibrium_contact_frame")
        if limit is not None:
            return ForceTarget(
                "equilibrium",
                limit.f_n,
                limit.f_t_norm,
                "dashed: the law's equilibrium e = 0, the surface's force on r_d (no f_d input)",
            )
    return ForceTarget("none", None, None, "no target (the controller regulates no force)")


def contact_force_figure(result: RunLike, title: str | None = None) -> Figure:
    """The contact force in the surface's frame against ``t`` [s]: the normal
    force ``f_n = nᵀ f`` [N] and the tangential (friction) force ``|f_t|``
    [N], ``f_t = f - f_n n`` (the run's ``contact_frame()``: the plane's
    normal, or a curved surface's at the point nearest the tool), solid, the
    contact intervals shaded, and dashed the target :func:`force_target`
    gives (the title says what it is). Raises :class:`InvalidInputError` for
    a run without a surface."""
    check_run(result, "contact_force_figure")
    frame = contact_frame_of(result)
    if frame is None:
        raise InvalidInputError(
            f"contact_force_figure: {result.name!r} has no unilateral surface (no contact "
            "intervals or surface recorded); force_figure draws its force per task axis"
        )
    target = force_target(result, frame)
    fig = new_figure(2)
    axes = column_axes(fig, 2)
    runs = (frame.f_n, frame.f_t_norm)
    targets = (target.f_n, target.f_t)
    names = (("$f_n$", "desired $n^T f_d$"), ("$|f_t|$", "desired $|f_{d,t}|$"))
    if target.kind == "equilibrium":
        names = (("$f_n$", "$f_n$ at e = 0"), ("$|f_t|$", "$|f_t|$ at e = 0"))
    for ax, run, wanted, (name, wanted_name) in zip(axes, runs, targets, names, strict=True):
        plot_series(ax, result.t, run, label=f"{name} (run)", color="C0", **ACTUAL)
        if wanted is not None:
            plot_series(ax, result.t, wanted, label=wanted_name, color="C1", **DESIRED)
    axes[0].set_ylabel("normal $f_n$ [N]")
    axes[1].set_ylabel("tangential $|f_t|$ [N]")
    shade_contacts(result, axes)
    note_no_contact(result, axes, y=0.75)  # above the zero force
    what = f"contact force in the surface's frame; {target.caption}"
    return finish(fig, axes, figure_title(result, what, title))


def shade_contacts(run: Any, axes: Sequence[Axes]) -> None:
    """Shade every contact interval of ``run`` on each of ``axes`` (time on x),
    labelled "in contact" once per axes; nothing for a run without intervals."""
    spans = _intervals(run)
    if spans is None:
        return
    for ax in axes:
        for k, (start, end) in enumerate(spans):
            ax.axvspan(start, end, label="in contact" if k == 0 else None, **CONTACT_SHADE)


def _normal(run: RunLike) -> np.ndarray:
    if not has_contact(run):
        raise InvalidInputError(
            f"contact_figure: {run.name!r} has no unilateral contact (no contact intervals "
            "or surface normal recorded)"
        )
    n = np.array(_environment(run)["normal"], dtype=float)
    return n / float(np.linalg.norm(n))


def contact_figure(result: RunLike, title: str | None = None) -> Figure:
    """The normal force ``f_n`` [N] against the penetration ``δ`` [mm] (in the
    run's contact frame when it has one: on a curved surface the normal and the
    depth at the point nearest the tool), one curve over the run's samples, and the normal law's
    elastic part ``K_e δ`` (Kelvin–Voigt) or ``K_e δ^ν`` (Hunt–Crossley) dashed."""
    check_run(result, "contact_figure")
    frame = contact_frame_of(result)
    if frame is not None:  # a plane's or a curved surface's frame
        f_n, depth = frame.f_n, frame.penetration
    else:
        n = _normal(result)
        f_n = result.f @ n
        depth = np.maximum((result.r_e - result.r) @ n, 0.0)
    fig = new_figure(1)
    ax = single_axes(fig)
    ax.plot(1e3 * depth, f_n, label=r"$f_n$ (run)", color="C0", **ACTUAL)
    law = _environment(result).get("law") or {}
    stiffness = law.get("stiffness")
    if stiffness is not None and depth.max() > 0.0:
        grid = np.linspace(0.0, depth.max(), 200)
        exponent = law.get("exponent", 1.0) if law.get("kind") == "hunt_crossley" else 1.0
        label = r"$K_e\,\delta$" if exponent == 1.0 else rf"$K_e\,\delta^{{{exponent:g}}}$"
        ax.plot(1e3 * grid, stiffness * grid**exponent, "k--", linewidth=1.0, label=label)
    ax.set_xlabel(r"penetration $\delta$ [mm]")
    ax.set_ylabel(r"normal force $f_n$ [N]")
    note_no_contact(result, [ax], y=0.75)
    return finish(
        fig, [ax], figure_title(result, "normal force against penetration", title), xlabel=None
    )
