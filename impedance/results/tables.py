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

A table wider than :data:`TERMINAL_WIDTH` characters is transposed
(:func:`fit_width`): a row per metric, a column per run, and list values split
into a row per joint or axis if it is still too wide. The CSV
(:func:`write_csv`) holds the same numbers in the same units, its column
names carrying them (``position_error_max_window [mm]``).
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
    "TERMINAL_WIDTH",
    "Column",
    "csv_header",
    "fit_width",
    "metrics_table",
    "render_markdown",
    "rows_table",
    "write_csv",
]


TERMINAL_WIDTH = 100
"""Characters a table's line may take before :func:`fit_width` transposes it."""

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
    per: str = ""
    """``"joint"`` or ``"axis"`` for a list value (one number per joint or task
    axis), ``""`` for a number."""

    @property
    def header(self) -> str:
        """The Markdown header: quantity, span and unit, e.g. ``"‖e‖ max, window [mm]"``."""
        unit = f" [{self.unit}]" if self.unit else ""
        return f"{self.quantity}{SPANS[self.span]}{unit}"

    def cell(self, value: Any) -> str:
        """``value`` (a number, a list of numbers or ``None``) as table text."""
        if isinstance(value, list):
            return ", ".join(self.cell(v) for v in value) or self.empty
        if isinstance(value, str):
            return value or self.empty
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return self.empty
        return f"{self.scale * value:.4g}"

    def shown(self, value: Any) -> Any:
        """``value`` in the shown unit (``scale`` applied; lists element-wise,
        ``None`` kept): what the CSV writes."""
        if isinstance(value, list):
            return [self.shown(v) for v in value]
        if value is None or isinstance(value, bool) or not isinstance(value, int | float):
            return value
        return value if self.scale == 1.0 else self.scale * value


COLUMNS: dict[str, Column] = {
    c.key: c
    for c in (
        Column("position_error_max_window", "‖e‖ max", "mm", "window", 1e3),
        Column("position_error_rms_window", "‖e‖ rms", "mm", "window", 1e3),
        Column("force_error_max_window", "f_d − f max per axis", "N", "window", per="axis"),
        Column("force_error_norm_max_window", "‖f_d − f‖ max", "N", "window"),
        Column("normal_force_error_max_window", "normal-force error max", "N", "window"),
        Column("torque_max_window", "τ max per joint", "N m", "window", per="joint"),
        Column("position_error_max_run", "‖e‖ max", "mm", "run", 1e3),
        Column("force_error_norm_max_run", "‖f_d − f‖ max", "N", "run"),
        Column("torque_max_run", "τ max per joint", "N m", "run", per="joint"),
        Column("position_error_final", "‖e‖", "mm", "end", 1e3),
        Column("settling_time", "settling time", "s", "run", empty="never"),
        Column("saturated_run", "saturated", "", "run"),  # results/saturation.py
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


SATURATED = "saturated_run"
"""The column every table of runs with effort limits ends with (:meth:`Metrics.row`'s
``saturated_run``, :mod:`impedance.results.saturation`): ``no``, or the saturated joints."""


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


def render_transposed(
    headers: Sequence[str],
    rows: Sequence[Sequence[str]],
    labels: int = 1,
    split: Mapping[int, str] | None = None,
) -> str:
    """The table of :func:`render_markdown` turned on its side: a ``metric``
    column of the headers after the first ``labels``, then one column per row
    (headed by its labels). ``split`` maps a column index to ``"joint"`` or
    ``"axis"``: that column's comma-separated cells become a row per element."""
    split = split or {}
    names = [" / ".join(str(c) for c in cells[:labels]) for cells in rows]
    lines: list[list[str]] = []
    for j in range(labels, len(headers)):
        values = [cells[j] for cells in rows]
        if j in split and any(", " in v for v in values):
            parts = [v.split(", ") for v in values]
            for k in range(max(len(p) for p in parts)):
                element = [p[k] if k < len(p) else "" for p in parts]
                lines.append([f"{headers[j]}, {split[j]} {k + 1}", *element])
        else:
            lines.append([headers[j], *values])
    return render_markdown(["metric", *names], lines, 1)


def fit_width(
    headers: Sequence[str],
    rows: Sequence[Sequence[str]],
    labels: int = 1,
    split: Mapping[int, str] | None = None,
    width: int = TERMINAL_WIDTH,
) -> str:
    """:func:`render_markdown` if its lines fit ``width`` characters (or there
    is no row), else :func:`render_transposed` (list cells split per joint or
    axis if the turned table is still too wide, and only then)."""

    def widest(text: str) -> int:
        return max(len(line) for line in text.splitlines())

    wide = render_markdown(headers, rows, labels)
    if widest(wide) <= width or not rows:
        return wide
    turned = render_transposed(headers, rows, labels)
    if widest(turned) <= width or not split:
        return turned
    return render_transposed(headers, rows, labels, split)


def rows_table(
    rows: Sequence[Mapping[str, Any]],
    labels: Sequence[str],
    columns: Sequence[str] = COMPARE_COLUMNS,
    *,
    width: int | None = None,
) -> str:
    """A Markdown table of rows holding :meth:`Metrics.row` entries: the
    ``labels`` columns as given (an incomplete run marked), the window, then
    ``columns`` (keys of :data:`COLUMNS`). With ``width``, fitted to that many
    characters by :func:`fit_width` (a few rows turned on their side)."""
    unknown = [key for key in columns if key not in COLUMNS]
    if unknown:
        raise InvalidInputError(f"unknown table column(s) {unknown}; known: {list(COLUMNS)}")
    if SATURATED not in columns and any(row.get(SATURATED) for row in rows):
        columns = (*columns, SATURATED)  # runs with effort limits: did they saturate?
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
    if width is None:
        return render_markdown(headers, table, len(labels))
    first = len(labels) + 1  # the labels and the window
    split = {first + j: COLUMNS[key].per for j, key in enumerate(columns) if COLUMNS[key].per}
    return fit_width(headers, table, len(labels), split, width)


def metrics_table(
    rows: Mapping[str, Metrics],
    columns: Sequence[str] = RUN_COLUMNS,
    *,
    label: str = "run",
    width: int | None = TERMINAL_WIDTH,
) -> str:
    """A Markdown table of :class:`Metrics`, one row per named run (no trailing
    newline), fitted to ``width`` characters (:func:`fit_width`; ``None``: one
    row per run whatever its width)."""
    table = []
    for name, m in rows.items():
        if not isinstance(m, Metrics):
            raise InvalidInputError(
                f"metrics_table: row {name!r} is a {type(m).__name__}, expected Metrics"
            )
        table.append({label: name, **m.row()})
    return rows_table(table, [label], with_contact_columns(tuple(columns), table), width=width)


def csv_header(key: str) -> str:
    """The CSV column name of a row entry: the key and the unit its numbers are
    in (:data:`COLUMNS`' shown unit; ``[s]`` for the window bounds; nothing for
    a label, a count or a flag), e.g. ``"position_error_max_window [mm]"``."""
    if key in COLUMNS:
        unit = COLUMNS[key].unit
    else:
        unit = "s" if key in ("window_start", "window_end") else ""
    return f"{key} [{unit}]" if unit else key


def write_csv(path: str | os.PathLike[str], rows: Sequence[Mapping[str, Any]]) -> Path:
    """Write ``rows`` (dicts with the same keys) as CSV, atomically: the numbers
    of :data:`COLUMNS` in the unit the Markdown table shows (millimetres for
    position errors), each column named with its unit (:func:`csv_header`).
    Floats are written exactly (``repr``), ``None`` as an empty cell, lists as
    JSON."""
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
            writer.writerow([csv_header(c) for c in columns])
            for row in rows:
                writer.writerow(
                    [encode(COLUMNS[c].shown(row[c]) if c in COLUMNS else row[c]) for c in columns]
                )
            text.flush()
        finally:
            text.detach()

    return atomic_write(path, write)
