"""The actuators' effort limits on a torque axes: when to draw them, how to
shade a saturated interval and what the note above the axes says
(:func:`~impedance.plotting.figures.torque_figure` and the torque overlay of
:mod:`~impedance.plotting.overlay`), from the run's saturation record
(``stats["saturation"]``, :mod:`impedance.results.saturation`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .protocol import RunLike

__all__ = [
    "LIMIT_SHOWN",
    "SATURATION_MIN_WIDTH",
    "SATURATION_SHADE",
    "effort_limits",
    "saturated_spans",
    "saturation_note",
]

LIMIT_SHOWN = 0.5
"""The torque figure draws a joint's effort limits when its torque reaches this
fraction of them (below, the limits would only flatten the curve)."""

SATURATION_SHADE: dict[str, Any] = {"color": "C3", "alpha": 0.3, "linewidth": 0, "zorder": 0}
"""How the torque figure shades a saturated interval."""

SATURATION_MIN_WIDTH = 0.01
"""A saturated interval is shaded at least this fraction of the run wide (one of
two samples of a 3 s run is 0.3 % of it: 3 pixels, not seen)."""


def saturation_note(record: dict[str, Any], j: int, limit: float | None, saturated: bool) -> str:
    """The note above joint ``j``'s torque axes: ``"dashed: ±87 N m effort limit"``
    when its ``limit`` [N m] is drawn, and when it ``saturated``, from the run's
    saturation ``record`` (``stats["saturation"]``), ``"shaded: saturated 0.333 %
    of the samples from t = 0.44 s, asked 1.5 x"``; ``""`` when neither."""
    parts = [] if limit is None else [f"dashed: ±{limit:.4g} N m effort limit"]
    if saturated:
        fraction = (record.get("fraction") or [0.0] * (j + 1))[j]
        first = (record.get("first_time") or [None] * (j + 1))[j]
        peak = (record.get("peak") or [None] * (j + 1))[j]
        counted = record.get("counted_over", "samples")
        text = f"shaded: saturated {100 * fraction:.3g} % of the {counted}"
        if first is not None:
            text += f" from t = {first:.3g} s"
        if peak is not None:
            text += f", asked {peak:.3g} x the limit"
        parts.append(text)
    return "; ".join(parts)


def effort_limits(run: RunLike) -> list[float | None]:
    """The actuators' effort limits [N m] per joint the run's saturation record
    holds (``stats["saturation"]``), ``None`` for a joint without one."""
    record = getattr(run, "stats", {}).get("saturation") or {}
    limits = record.get("effort_limit") or [None] * run.n_joints
    return [None if x is None else float(x) for x in limits]


def saturated_spans(t: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    """The stretches ``[t_start, t_end]`` [s] where ``mask`` holds, each ending at
    the next sample (a stretch of one sample is one sample period wide)."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    last = len(t) - 1
    return [
        (float(t[a]), float(t[min(b, last)])) for a, b in zip(edges[::2], edges[1::2], strict=True)
    ]
