"""Tables of :class:`~impedance.results.metrics.Metrics`: one column registry,
one Markdown renderer and one CSV writer for every table of the package.

A table is a list of rows (:meth:`Metrics.row` plus label columns such as
``run``, ``controller`` or a sweep's grid keys) and a choice of
:data:`COLUMNS`: :data:`RUN_COLUMNS` for ``impedance run`` and ``make paper``,
:data:`COMPARE_COLUMNS` for comparisons and sweeps. Every table has a
``window [s]`` column (the evaluation window of the row), and every header
names its column's span: ``window`` (that evaluation window), ``whole run``
(from the first sample), ``at the end`` (the last sample). Numbers are shown
in the column's unit (millimetres for position errors) with four significant
digits; per-axis and per-joint values are comma-separated.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from ..errors import InvalidInputError
from ..io import atomic_write
from .contact_metrics import CONTACT_COLUMN_SPECS, with_contact_columns
from .metrics import Metrics

__all__ = [
    "COLUMNS",
    "COMPARE_COLUMNS",
    "RUN_COLUMNS",
    "SPANS",
    "Column",
    "metrics_table",
    "render_markdown",
    "rows_table",
    "write_csv",
]


SPANS = {
    "window": ", window",
    "run": ", whole run",
    "end": " at the end",
    "touch": ", after the first touch",
    "impact": ", impact window",
    "steady": ", steady window",
    "contact": ", in contact",
}
"""The spans of time a column is taken over, as its header names them after
the quantity (the contact spans: :mod:`impedance.results.contact_metrics`)."""


@dataclass(frozen=True)
class Column:
    """How one :class:`Metrics` number is shown."""

    key: str
    """Field of :meth:`Metrics.row` (SI units)."""
    quantity: str
    """What it is, e.g. ``"‖e‖ max"`` (no ``|``: it would split a Markdown cell;
    a maximum of a signed quantity is of its absolute value)."""
    unit: str
    """The unit shown, e.g. ``"mm"`` (``""`` for a count)."""
    span: str
    """A key of :data:`SPANS`: the span of time it is taken over."""
    scale: float = 1.0
    """Shown value = ``scale`` * SI value."""
    empty: str = "n/a"
    """What an empty number (nan, ``None``) shows, e.g. ``never`` for a settling time."""

    @property
    def header(self) -> str:
        """The Markdown header: quantity, span and unit, e.g. ``"‖e‖ max, window [mm]"``."""
        unit = f" [{self.unit}]" if self.unit else ""
        return f"{self.quantity}{SPANS[self.span]}{unit}"

    def cell(self, value: Any) -> str:
        """``value`` (a number, a list of numbers or ``None``) as table text."""
        if isinstance(value, list):
            return ", ".join(self.cell(v) for v in value) or self.empty
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return self.empty
        return f"{self.scale * value:.4g}"


COLUMNS: dict[str, Column] = {
    c.key: c
    for c in (
        Column("position_error_max_window", "‖e‖ max", "mm", "window", 1e3),
        Column("position_error_rms_window", "‖e‖ rms", "mm", "window", 1e3),
        Column("force_error_max_window", "f_d − f max per axis", "N", "window"),
        Column("force_error_norm_max_window", "‖f_d − f‖ max", "N", "window"),
        Column("normal_force_error_max_window", "normal-force error max", "N", "window"),
        Column("torque_max_window", "τ max per joint", "N m", "window"),
        Column("position_error_max_run", "‖e‖ max", "mm", "run", 1e3),
        Column("force_error_norm_max_run", "‖f_d − f‖ max", "N", "run"),
        Column("torque_max_run", "τ max per joint", "N m", "run"),
        Column("position_error_final", "‖e‖", "mm", "end", 1e3),
        Column("settling_time", "settling time", "s", "run", empty="never"),
    )
}
"""Every column, by :class:`Metrics` field."""
COLUMNS.update({spec[0]: Column(*spec) for spec in CONTACT_COLUMN_SPECS})  # contact_metrics

RUN_COLUMNS = (
    "position_error_max_window",
    "position_error_rms_window",
    "force_error_norm_max_window",
    "torque_max_window",
    "position_error_max_run",
    "force_error_norm_max_run",
    "torque_max_run",
    "position_error_final",
    "settling_time",
)
"""The columns of a run's table (``impedance run``, ``make paper``)."""

COMPARE_COLUMNS = (
    "position_error_rms_window",
    "position_error_max_window",
    "force_error_norm_max_window",
    "normal_force_error_max_window",
    "torque_max_window",
    "position_error_max_run",
    "torque_max_run",
    "settling_time",
)
"""The columns of a comparison's and a sweep's table. The whole-run force
error is left out: it is set at t = 0 by the initial state, the same for every
controller (it is in the CSV and :class:`Metrics`)."""


def render_markdown(headers: Sequence[str], rows: Sequence[Sequence[str]], labels: int = 1) -> str:
    """A Markdown table (no trailing newline) of cell texts: the first ``labels``
    columns left-aligned with ``|`` escaped, the others (numbers) right-aligned."""
    lines = [
        "| " + " | ".join(headers) + " |",
        "|" + "---|" * labels + "---:|" * (len(headers) - labels),
    ]
    for cells in rows:
        escaped = [str(c).replace("|", "\\|") for c in cells[:labels]]
        lines.append("| " + " | ".join([*escaped, *cells[labels:]]) + " |")
    return "\n".join(lines)


def rows_table(
    rows: Sequence[Mapping[str, Any]],
    labels: Sequence[str],
    columns: Sequence[str] = COMPARE_COLUMNS,
) -> str:
    """A Markdown table of rows holding :meth:`Metrics.row` entries: the
    ``labels`` columns as given (an incomplete run marked), the window, then
    ``columns`` (keys of :data:`COLUMNS`)."""
    unknown = [key for key in columns if key not in COLUMNS]
    if unknown:
        raise InvalidInputError(f"unknown table column(s) {unknown}; known: {list(COLUMNS)}")
    headers = [*labels, "window [s]", *(COLUMNS[key].header for key in columns)]
    table = []
    for row in rows:
        cells = [str(row[key]) for key in labels]
        if cells and not row["complete"]:
            cells[-1] += " (incomplete)"
        start, end = row["window_start"], row["window_end"]
        cells.append("n/a" if start is None else f"{start:.4g}–{end:.4g}")
        cells.extend(COLUMNS[key].cell(row[key]) for key in columns)
        table.append(cells)
    return render_markdown(headers, table, len(labels))


def metrics_table(
    rows: Mapping[str, Metrics], columns: Sequence[str] = RUN_COLUMNS, *, label: str = "run"
) -> str:
    """A Markdown table of :class:`Metrics`, one row per named run (no trailing newline)."""
    table = []
    for name, m in rows.items():
        if not isinstance(m, Metrics):
            raise InvalidInputError(
                f"metrics_table: row {name!r} is a {type(m).__name__}, expected Metrics"
            )
        table.append({label: name, **m.row()})
    return rows_table(table, [label], with_contact_columns(tuple(columns), table))


def write_csv(path: str | os.PathLike[str], rows: Sequence[Mapping[str, Any]]) -> Path:
    """Write ``rows`` (dicts with the same keys) as CSV, atomically. Floats are
    written exactly (``repr``), ``None`` as an empty cell, lists as JSON."""
    if not rows:
        raise InvalidInputError("write_csv: no rows to write")
    columns = list(rows[0])

    def encode(value: Any) -> Any:
        if value is None:
            return ""
        if isinstance(value, list | dict):
            return json.dumps(value)
        return repr(value) if isinstance(value, float) else value

    def write(fh: IO[bytes]) -> None:
        text = io.TextIOWrapper(fh, encoding="utf-8", newline="")
        try:
            writer = csv.writer(text)
            writer.writerow(columns)
            for row in rows:
                writer.writerow([encode(row[c]) for c in columns])
            text.flush()
        finally:
            text.detach()

    return atomic_write(path, write)
