"""Several controllers on one scenario, side by side (``impedance compare``).

:func:`compare` runs the scenario once per controller kind (the scenario's
``controller.kind`` replaced, everything else unchanged), and with an output
folder writes::

    DIR/<controller>/result.npz, meta.json   every run (SimulationResult.save)
    DIR/metrics.md, DIR/metrics.csv          one row per controller (SUMMARY_COLUMNS)
    DIR/overlay_<kind>.png, .svg             the runs overlaid (OVERLAY_KINDS)

:func:`summarise` gives the numbers of one run that the comparison and the
sweeps (:mod:`impedance.sweep`) tabulate, from
:meth:`~impedance.result.SimulationResult.metrics` plus the error of the
force along the constraint normal ``n`` (the scenario's
``controller.force_tracking.normal``, in the sign convention of ``f``, eq. 5).
"""

from __future__ import annotations

import csv
import difflib
import io
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from .errors import InvalidInputError, ScenarioError, SimulationError
from .result import (
    RESULT_FILE,
    SETTLING_TOLERANCE,
    SimulationResult,
    atomic_write,
    atomic_write_text,
    check_save_target,
    render_markdown,
)
from .scenario import CONTROLLERS, Scenario, load_scenario

if TYPE_CHECKING:  # pragma: no cover - matplotlib is imported only to draw (workers never do)
    from matplotlib.figure import Figure

__all__ = [
    "OVERLAY_KINDS",
    "SUMMARY_COLUMNS",
    "Column",
    "Comparison",
    "RunSummary",
    "check_controllers",
    "compare",
    "constraint_normal",
    "markdown_rows",
    "markdown_table",
    "overlay_figures",
    "summarise",
    "write_csv",
]


@dataclass(frozen=True)
class Column:
    """One number of :class:`RunSummary` in the tables."""

    key: str
    """Field of :class:`RunSummary`, and the CSV / Parquet / JSON column (values in SI
    units: m, N, N m, s)."""
    header: str
    """Markdown header (its unit may be scaled)."""
    scale: float
    """Markdown value = ``scale`` * SI value."""


SUMMARY_COLUMNS: tuple[Column, ...] = (
    Column("position_error_rms", "‖e‖ rms [mm]", 1e3),
    Column("position_error_max", "‖e‖ max [mm]", 1e3),
    Column("force_error_bound", "‖f_d − f‖ bound [N]", 1.0),
    Column("normal_force_error", "normal-force error max [N]", 1.0),
    Column("torque_peak", "τ peak [N m]", 1.0),
    Column("settling_time", "time to 1 mm band [s]", 1.0),
)
"""The numbers tabulated per run, in table order. rms and max are over the
window (the last 5 s), bound, peak and the band time over the whole run."""


@dataclass(frozen=True)
class RunSummary:
    """The numbers of one run that the comparison and sweep tables show.

    "Last 5 s" is :meth:`SimulationResult.metrics`' default window (the whole
    run when it is shorter); bound, peak and settling use the whole run.
    """

    position_error_rms: float
    """RMS of ‖e‖ over the window [m]."""
    position_error_max: float
    """max ‖e‖ over the window [m]."""
    force_error_bound: float
    """max ‖f_d − f‖ over the run [N] (the bound of eq. 24)."""
    normal_force_error: float
    """max |nᵀ (f_d − f)| over the window [N], ``n`` the unit constraint normal."""
    torque_peak: float
    """max |τ_j| over the joints and the run [N m]."""
    settling_time: float
    """First time [s] after which ‖e‖ stays below 1 mm; nan if never."""
    window: tuple[float, float]
    """The window ``(t0, t1)`` [s]."""
    complete: bool
    """False when the run stopped early (the numbers are of the part that ran)."""
    message: str = ""
    """Why the run stopped early, or ``""``."""

    def row(self) -> dict[str, Any]:
        """The summary as a JSON-friendly flat dict: :data:`SUMMARY_COLUMNS`,
        ``window_start``, ``window_end`` [s] (nan as ``None``), ``complete``, ``message``."""
        names = [c.key for c in SUMMARY_COLUMNS]
        values = [getattr(self, name) for name in names] + list(self.window)
        row: dict[str, Any] = {
            name: (float(v) if math.isfinite(v) else None)
            for name, v in zip([*names, "window_start", "window_end"], values, strict=True)
        }
        return {**row, "complete": self.complete, "message": self.message}


def constraint_normal(scenario: Mapping[str, Any]) -> np.ndarray:
    """The unit constraint normal ``n`` of a scenario dict (its
    ``controller.force_tracking.normal``, sign of ``f`` in eq. 5)."""
    try:
        normal = np.asarray(scenario["controller"]["force_tracking"]["normal"], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise InvalidInputError(
            "the scenario has no controller.force_tracking.normal: give the constraint normal"
        ) from None
    length = float(np.linalg.norm(normal))
    if not (math.isfinite(length) and length > 0.0):
        raise InvalidInputError(f"constraint normal must be a nonzero vector, got {normal}")
    return normal / length


def summarise(
    result: SimulationResult,
    normal: np.ndarray | None = None,
    *,
    tolerance: float = SETTLING_TOLERANCE,
) -> RunSummary:
    """:class:`RunSummary` of ``result``; ``normal`` defaults to the result's
    scenario's :func:`constraint_normal`; ``tolerance`` [m] is the error band."""
    n = constraint_normal(result.scenario) if normal is None else np.asarray(normal, float)
    metrics = result.metrics(settling_tolerance=tolerance)
    t0, t1 = metrics.window
    inside = (result.t >= t0) & (result.t <= t1)
    normal_error = (result.f_d - result.f)[inside] @ (n / np.linalg.norm(n))
    return RunSummary(
        position_error_rms=metrics.position_error_rms,
        position_error_max=metrics.position_error_max,
        force_error_bound=metrics.force_error_bound,
        normal_force_error=float(np.max(np.abs(normal_error))),
        torque_peak=float(np.max(metrics.torque_peak)),
        settling_time=metrics.settling_time,
        window=metrics.window,
        complete=result.complete,
        message=result.message,
    )


# --------------------------------------------------------------------------- tables


def _cell(value: float | None, column: Column) -> str:
    """A number in table units; an empty one is ``never`` (band not entered) or ``n/a``."""
    if value is None:
        return "never" if column.key == "settling_time" else "n/a"
    return f"{column.scale * value:.4g}"


def markdown_table(summaries: Mapping[str, RunSummary]) -> str:
    """A Markdown table of :class:`RunSummary`, one row per controller (no
    trailing newline); incomplete runs are marked."""
    rows = [{"controller": name, **s.row()} for name, s in summaries.items()]
    return markdown_rows(rows, ["controller"])


def markdown_rows(rows: Sequence[Mapping[str, Any]], labels: Sequence[str]) -> str:
    """A Markdown table of rows holding :meth:`RunSummary.row` entries: the
    ``labels`` columns as given, the window, then :data:`SUMMARY_COLUMNS` in
    their table units (an empty number is ``never`` for the settling time,
    else ``n/a``); incomplete runs are marked."""
    headers = [*labels, "window [s]", *(c.header for c in SUMMARY_COLUMNS)]
    table = []
    for row in rows:
        cells = [str(row[key]) for key in labels]
        if not row["complete"]:
            cells[-1] += " (incomplete)"
        start, end = row["window_start"], row["window_end"]
        cells.append("n/a" if start is None else f"{start:.4g}–{end:.4g}")
        cells.extend(_cell(row[column.key], column) for column in SUMMARY_COLUMNS)
        table.append(cells)
    return render_markdown(headers, table, len(labels))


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


# --------------------------------------------------------------------------- figures

Signal = Callable[[SimulationResult], np.ndarray]


def _overlay(
    results: Mapping[str, SimulationResult],
    title: str,
    panels: Sequence[tuple[str, Signal, Signal | None]],
    *,
    log: bool = False,
) -> Figure:
    """One axes per ``(ylabel, signal, reference)``: ``signal(result)`` of every
    run solid, ``reference(first result)`` dashed black (when given)."""
    from .plotting import _column, _finish, _new_figure

    fig = _new_figure(len(panels))
    axes = _column(fig, len(panels))
    first = next(iter(results.values()))
    for ax, (ylabel, signal, reference) in zip(axes, panels, strict=True):
        for i, (name, result) in enumerate(results.items()):
            label = name if result.complete else f"{name} (incomplete)"
            ax.plot(result.t, signal(result), color=f"C{i}", linewidth=1.3, label=label)
        if reference is not None:
            ax.plot(first.t, reference(first), "k--", linewidth=1.1, label="desired")
        if log:
            ax.set_yscale("log")
        ax.set_ylabel(ylabel)
    return _finish(fig, axes, title)


def _component(field: str, direction: np.ndarray) -> Signal:
    return lambda result: getattr(result, field) @ direction


def _error_norm(result: SimulationResult) -> np.ndarray:
    """‖e‖ [m], zeros left out (a log axis cannot show them)."""
    norm = np.linalg.norm(result.e, axis=1)
    return np.where(norm > 0.0, norm, np.nan)


def _axis(field: str, i: int) -> Signal:
    return lambda result: getattr(result, field)[:, i]


def overlay_figures(
    results: Mapping[str, SimulationResult], normal: np.ndarray | None = None
) -> dict[str, Figure]:
    """The runs overlaid, by :data:`OVERLAY_KINDS` name: ``"position"`` (each
    task axis [m] with ``r_d`` dashed), ``"error"`` (‖e‖ [m], log, with the
    1 mm band), ``"force"`` (the force along the unit normal ``n`` and the
    tangent ``t`` [N], targets dashed; 2-D tasks) and ``"torque"`` (τ_j [N m])."""
    if not results:
        raise InvalidInputError("overlay_figures: no results")
    first = next(iter(results.values()))
    name = first.name
    axes = first.task_axes
    n = constraint_normal(first.scenario) if normal is None else np.asarray(normal, float)
    figures = {
        "position": _overlay(
            results,
            f"{name}: position",
            [(f"{a} [m]", _axis("r", i), _axis("r_d", i)) for i, a in enumerate(axes)],
        ),
        "error": _overlay(
            results,
            f"{name}: position error",
            [(r"$\|e\|$ [m]", _error_norm, None)],
            log=True,
        ),
        "torque": _overlay(
            results,
            f"{name}: joint torques",
            [(rf"$\tau_{j + 1}$ [N m]", _axis("tau", j), None) for j in range(first.n_joints)],
        ),
    }
    band = figures["error"].axes[0]
    band.axhline(
        SETTLING_TOLERANCE,
        color="0.4",
        linestyle=":",
        label=f"{1e3 * SETTLING_TOLERANCE:g} mm band",
    )
    band.legend(loc="best", fontsize="small")
    if first.task_dim == 2:
        tangent = np.array([-n[1], n[0]])
        figures["force"] = _overlay(
            results,
            f"{name}: contact force along the normal n and the tangent t",
            [
                (r"$n^T f$ [N]", _component("f", n), _component("f_d", n)),
                (r"$t^T f$ [N]", _component("f", tangent), _component("f_d", tangent)),
            ],
        )
    return figures


OVERLAY_KINDS = ("position", "error", "force", "torque")
"""The figures of :func:`overlay_figures` (``force`` for 2-D tasks only)."""


# --------------------------------------------------------------------------- compare


def check_controllers(names: Sequence[str]) -> tuple[str, ...]:
    """``names`` as a tuple, or :class:`ScenarioError` for an empty list, a
    repeated name or one that is not a controller kind (listing the known ones)."""
    names = tuple(str(n).strip() for n in names)
    if not names or any(not n for n in names):
        raise ScenarioError(f"controllers: expected a list of names from {', '.join(CONTROLLERS)}")
    for name in names:
        if name not in CONTROLLERS:
            near = difflib.get_close_matches(name, CONTROLLERS, n=1)
            hint = f"did you mean {near[0]!r}? " if near else ""
            raise ScenarioError(
                f"unknown controller {name!r}; {hint}known controllers: {', '.join(CONTROLLERS)}"
            )
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ScenarioError(f"controllers: {', '.join(repeated)} given more than once")
    return names


@dataclass(frozen=True, eq=False)
class Comparison:
    """The outcome of :func:`compare`, by controller name in the order given."""

    results: dict[str, SimulationResult]
    """Every run (incomplete when it stopped early)."""
    summaries: dict[str, RunSummary]
    table: str
    """:func:`markdown_table` of the summaries."""
    figures: dict[str, Figure]
    """:func:`overlay_figures`."""
    paths: tuple[Path, ...] = ()
    """Files written (empty without an output folder)."""

    @property
    def failed(self) -> dict[str, str]:
        """Controllers whose run stopped early, with the reason."""
        return {name: s.message for name, s in self.summaries.items() if not s.complete}


def compare(
    scenario: Scenario | str | os.PathLike[str] | Mapping[str, Any],
    controllers: Sequence[str] = CONTROLLERS,
    out: str | os.PathLike[str] | None = None,
    *,
    overwrite: bool = False,
) -> Comparison:
    """Run ``scenario`` once per controller kind and compare the runs.

    A run that stops early (:class:`SimulationError` with a partial result)
    is kept, marked incomplete, and the others still run. With ``out`` the
    files of the module docstring are written; ``overwrite`` replaces earlier
    results there (else :class:`~impedance.errors.OutputError`, raised before
    any run).
    """
    from .simulate import simulate

    names = check_controllers(controllers)
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if out is not None:  # before any run: a refusal to overwrite should not cost a simulation
        for name in names:
            check_save_target(Path(out) / name, overwrite=overwrite)
    results: dict[str, SimulationResult] = {}
    paths: list[Path] = []
    for name in names:
        try:
            result = simulate(scenario.with_overrides({"controller.kind": name}))
        except SimulationError as exc:
            if exc.result is None:
                raise
            result = exc.result
        results[name] = result
        if out is not None:
            paths.append(result.save(Path(out) / name, overwrite=overwrite) / RESULT_FILE)
    normal = constraint_normal(scenario.data)
    summaries = {name: summarise(result, normal) for name, result in results.items()}
    table = markdown_table(summaries)
    figures = overlay_figures(results, normal)
    if out is not None:
        from .plotting import save_figure

        out = Path(out)
        paths.append(atomic_write_text(out / "metrics.md", table + "\n"))
        rows = [{"controller": name, **s.row()} for name, s in summaries.items()]
        paths.append(write_csv(out / "metrics.csv", rows))
        for kind, figure in figures.items():
            paths.extend(save_figure(figure, out / f"overlay_{kind}"))
    return Comparison(results, summaries, table, figures, tuple(paths))
