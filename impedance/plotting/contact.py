"""Figures of contact with a unilateral surface.

* :func:`shade_contacts`: shades the contact intervals of a run (the start
  and end times the simulator's events located) on time axes; the position
  and force figures call it, so a run on a surface shows its contact phases;
* :func:`contact_figure`: the normal force ``f_n = nᵀ f`` [N] against the
  penetration ``δ = max(0, -nᵀ (r - r_e))`` [mm]: the normal law as the tip
  met it, with its hysteresis (a damped surface returns less force on the
  way out than it took on the way in).

Both read what a :class:`~impedance.results.result.SimulationResult` of a
unilateral contact records, ``contact_intervals`` and ``environment``
(``normal``), as optional attributes: any other run draws nothing extra.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .layout import finish, new_figure, single_axes
from .protocol import RunLike, check_run
from .style import ACTUAL, figure_title

__all__ = ["CONTACT_SHADE", "contact_figure", "has_contact", "shade_contacts"]

CONTACT_SHADE: dict[str, Any] = {"color": "0.55", "alpha": 0.18, "linewidth": 0.0, "zorder": 0}
"""How a contact interval is shaded."""


def _intervals(run: Any) -> np.ndarray | None:
    spans = getattr(run, "contact_intervals", None)
    return None if spans is None else np.asarray(spans, dtype=float).reshape(-1, 2)


def _environment(run: Any) -> dict[str, Any]:
    """The run's contact description (``{}`` when it records none)."""
    environment = getattr(run, "environment", None)
    return environment if isinstance(environment, dict) else {}


def has_contact(run: Any) -> bool:
    """True when ``run`` recorded contact intervals and the surface's normal."""
    return _intervals(run) is not None and _environment(run).get("normal") is not None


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
    """The normal force ``f_n`` [N] against the penetration ``δ`` [mm], one curve
    over the run's samples, and the normal law's
    elastic part ``K_e δ`` (Kelvin–Voigt) or ``K_e δ^ν`` (Hunt–Crossley) dashed."""
    check_run(result, "contact_figure")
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
    return finish(
        fig, [ax], figure_title(result, "normal force against penetration", title), xlabel=None
    )
