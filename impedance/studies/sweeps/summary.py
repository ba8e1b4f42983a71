"""A sweep's summary figures: every table number against each grid key.

A number that does not vary over the sweep beyond round-off (a relative
spread below :data:`FLAT_SPREAD`) is drawn as the flat line it is, with its
value written in the panel, instead of an axis magnified onto round-off.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ...errors import InvalidInputError
from ...results.tables import COLUMNS, COMPARE_COLUMNS
from .plan import canonical

__all__ = ["FLAT_SPREAD", "figure_name", "summary_figures", "summary_keys"]

FLAT_SPREAD = 1e-6
"""A panel whose values spread by less than this fraction of their largest
magnitude does not vary: the integration's tolerances (``rtol`` 5e-8 by
default) put differences of that order into any number of a run."""


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def summary_keys(rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> list[str]:
    """The keys :func:`summary_figures` draws a figure for: the grid keys that
    take more than one value; without any, the seed (or the first key)."""
    varying = [k for k in keys if len({canonical(row[k]) for row in rows}) > 1]
    seeded = bool(rows) and "seed" in rows[0]
    return varying or (["seed"] if seeded or not keys else list(keys)[:1])


def figure_name(key: str) -> str:
    """The :func:`summary_figures` name of ``key``'s figure (its file: ``summary_<name>``)."""
    return key.replace(".", "_")


def summary_figures(
    rows: Sequence[Mapping[str, Any]],
    keys: Sequence[str],
    *,
    against: Sequence[str] | None = None,
) -> dict[str, Figure]:
    """For each grid key that takes more than one value, a figure of every
    number of :data:`~impedance.results.tables.COMPARE_COLUMNS` against the key's values
    (the largest entry of a per-joint or per-axis number):
    one line per combination of the other keys, the mean over seeds with a
    min-max band. Without such keys, the numbers against the seed (or, with no
    seeds either, against the first key). Incomplete runs are drawn hollow.

    ``against``: draw only the figures of these keys (each one of
    :func:`summary_keys`), in the order given; a figure costs about half a
    second to draw. Raises :class:`~impedance.errors.InvalidInputError` for
    a key that has no figure."""
    chosen = summary_keys(rows, keys)
    if against is not None:
        if isinstance(against, str):
            raise InvalidInputError(
                f"summary_figures: against is a list of keys, got the string {against!r}; "
                f"pass [{against!r}]"
            )
        missing = [key for key in against if key not in chosen]
        if missing:
            raise InvalidInputError(
                f"summary_figures: no summary figure against {missing} "
                f"(the keys that vary, or the seed: {chosen})"
            )
        chosen = list(against)
    figures = {}
    for key in chosen:
        others = [k for k in keys if k != key]
        xs = list(dict.fromkeys(canonical(row[key]) for row in rows))
        labels = [json.loads(x) for x in xs]
        numeric = all(_is_number(v) for v in labels)
        position = {x: (labels[i] if numeric else i) for i, x in enumerate(xs)}
        groups: dict[str, list[Mapping[str, Any]]] = {}
        for row in rows:
            name = ", ".join(f"{k}={canonical(row[k])}" for k in others)
            groups.setdefault(name, []).append(row)
        # Fixed margins: constrained layout would be half the sweep's serial tail.
        n_rows = math.ceil(len(COMPARE_COLUMNS) / 2)
        fig = Figure(figsize=(9.0, 2.5 * n_rows))
        fig.subplots_adjust(left=0.09, right=0.98, bottom=0.06, top=0.94, wspace=0.3, hspace=0.5)
        axes = fig.subplots(n_rows, 2, squeeze=False).ravel()
        for ax in axes[len(COMPARE_COLUMNS) :]:
            ax.set_visible(False)
        for ax, column in zip(axes, (COLUMNS[key] for key in COMPARE_COLUMNS), strict=False):
            ax.ticklabel_format(axis="y", useOffset=False)
            drawn = [
                _summary_line(ax, members, key, column.key, column.scale, position, f"C{i}", name)
                for i, (name, members) in enumerate(groups.items())
            ]
            if not any(drawn):
                ax.text(0.5, 0.5, "no values (never)", ha="center", transform=ax.transAxes)
            else:
                _mark_flat(ax, column.unit)
            ax.set_ylabel(column.header, fontsize="small")
            ax.set_xlabel(key)
            ax.grid(True, alpha=0.35)
            if not numeric:
                ax.set_xticks(range(len(labels)), [str(v) for v in labels])
        if len(groups) > 1:
            axes[0].legend(fontsize="x-small")
        fig.suptitle(f"sweep over {key}: {len(rows)} runs")
        figures[figure_name(key)] = fig
    return figures


def _mark_flat(ax: Axes, unit: str) -> bool:
    """When the panel's values do not vary (:data:`FLAT_SPREAD`), centre a
    window of +-5 % (or +-1 for zero) on them and write the value; True then."""
    values = np.concatenate([np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return False
    low, high = float(values.min()), float(values.max())
    size = max(abs(low), abs(high))
    if high - low > FLAT_SPREAD * size:
        return False
    middle = 0.5 * (low + high)
    half = 0.05 * size if size > 0.0 else 1.0
    ax.set_ylim(middle - half, middle + half)
    ax.text(
        0.5,
        0.88,
        f"does not vary: {middle:.6g} {unit} (spread {high - low:.1g})",
        ha="center",
        va="top",
        fontsize="small",
        transform=ax.transAxes,
    )
    return True


def _summary_line(
    ax: Axes,
    rows: Sequence[Mapping[str, Any]],
    key: str,
    column: str,
    scale: float,
    position: Mapping[str, float],
    color: str,
    label: str,
) -> bool:
    """One group's ``scale * row[column]`` against ``position[row[key]]``: mean
    over repeats (seeds), min-max band, incomplete runs circled. False when
    the group has no value to draw."""
    by_x: dict[float, list[float]] = {}
    hollow = []
    for row in rows:
        x = position[canonical(row[key])]
        value = row[column]
        if isinstance(value, list):
            value = max((v for v in value if v is not None), default=None)
        if value is not None:
            by_x.setdefault(x, []).append(scale * value)
            if not row["complete"]:
                hollow.append((x, scale * value))
    if not by_x:
        return False
    xs = np.array(sorted(by_x))
    samples = [np.array(by_x[v]) for v in xs]
    ax.plot(xs, [s.mean() for s in samples], "o-", color=color, markersize=4, label=label or None)
    if any(len(s) > 1 for s in samples):
        lo, hi = [s.min() for s in samples], [s.max() for s in samples]
        ax.fill_between(xs, lo, hi, color=color, alpha=0.2, linewidth=0)
    if hollow:
        hx, hy = zip(*hollow, strict=True)
        ax.plot(hx, hy, "o", markerfacecolor="white", color=color, markersize=6)
    return True
