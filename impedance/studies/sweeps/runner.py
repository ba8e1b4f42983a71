"""Running a planned sweep into a folder, resumably: :func:`run_sweep`, :func:`sweep`.

Outputs (``DIR``)::

    runs/<id>.json          one record per finished run
    table.csv               one row per run of the plan, in plan order
    table.md                the same as a Markdown table (numbers in table units)
    table.parquet           the same, when pyarrow is installed
    summary_<key>.png       every table number against each grid key
    sweep.json              the plan: format, base scenario, grid, seeds, run ids

A folder holds one sweep. Running the same sweep again resumes it; a
different one (another grid, seeds, base scenario, or a sweep of another
format) is refused with :class:`~impedance.errors.OutputExistsError` unless
``overwrite`` is true, which first deletes the files a sweep writes
(:func:`check_sweep_folder`, :func:`clear_sweep_folder`); other files are left.
A resumed sweep that runs nothing keeps the summary figures already drawn
from the same records (it draws those missing, in any format asked for).
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..._validate import as_path
from ...errors import InvalidInputError, OutputError, OutputExistsError
from ...io import atomic_write, atomic_write_text, os_reason, remove_stale_temps, write_json
from ...plotting.save import check_formats, save_figure
from ...results.tables import COMPARE_COLUMNS, rows_table, write_csv
from ...scenario.scenario import Scenario
from .executors import check_executor, records
from .plan import SweepPlan, plan_sweep
from .progress import SweepProgress
from .runs import read_record, record_path
from .summary import figure_name, summary_figures, summary_keys

if TYPE_CHECKING:  # pragma: no cover - the annotation only
    from matplotlib.figure import Figure

__all__ = [
    "SWEEP_FORMAT",
    "SweepResult",
    "check_sweep_folder",
    "clear_sweep_folder",
    "run_sweep",
    "sweep",
]

SWEEP_FORMAT = "2"
"""Version of ``sweep.json`` and the run records. 2: the metrics' columns name
their windows (``*_window``, ``*_run``); a folder of another format is a
different sweep."""

PLAN_FILE = "sweep.json"
_OUTPUTS = ("table.csv", "table.md", "table.parquet", PLAN_FILE)
"""The files a sweep writes at the top of its folder (with ``summary_*.png``)."""


@dataclass(frozen=True, eq=False)
class SweepResult:
    """The outcome of :func:`run_sweep`."""

    out: Path
    rows: list[dict[str, Any]]
    """One row per run, in plan order (see :class:`RunRecord`)."""
    run_times_s: tuple[float, ...]
    """Each run's wall time on its worker [s], in plan order."""
    ran: int
    skipped: int
    failed: int
    """Runs of the whole plan that did not complete."""
    wall_time_s: float
    paths: tuple[Path, ...]
    """The tables and summary figures written."""
    table: str
    """The rows as a Markdown table (:func:`~impedance.results.tables.rows_table`)."""
    keys: tuple[str, ...] = ()
    """The grid's keys, in the grid's order."""

    @property
    def throughput(self) -> float:
        """Runs finished by this call per minute of wall time."""
        return 60.0 * self.ran / self.wall_time_s if self.wall_time_s > 0 else math.nan

    def summary_figure(self, key: str) -> Figure:
        """The summary figure of the rows against grid key ``key`` (or ``"seed"``),
        drawn now, whatever ``formats`` the sweep wrote: the figure
        ``summary_<key>.png`` holds (:func:`~.summary.summary_figures`), drawn
        alone. Raises :class:`~impedance.errors.InvalidInputError` for a key
        without one (a key that does not vary)."""
        if not isinstance(key, str):
            raise InvalidInputError(f"summary_figure: key is a grid key name, got {key!r}")
        return summary_figures(self.rows, list(self.keys), against=[key])[figure_name(key)]


def _plan_record(plan: SweepPlan) -> dict[str, Any]:
    """What ``sweep.json`` holds for ``plan`` (JSON-normalised)."""
    record = {
        "format": SWEEP_FORMAT,
        "scenario": plan.scenario.data,
        "source": str(plan.scenario.source) if plan.scenario.source else None,
        "grid": plan.grid,
        "seeds": plan.seeds,
        "runs": [task.run_id for task in plan.tasks],
    }
    return json.loads(json.dumps(record))


_IDENTITY = ("format", "grid", "seeds", "runs")
"""What makes two plans the same sweep: the runs' ids cover the base scenario,
the grid values and the seeds; the grid's keys name the table's columns."""


def check_sweep_folder(
    plan: SweepPlan, out: str | os.PathLike[str], *, overwrite: bool = False
) -> Path:
    """Check that ``plan`` may run into the folder ``out``: it does not exist,
    is empty, or holds this same sweep (which then resumes). Returns ``out``.

    Raises :class:`~impedance.errors.OutputExistsError` when it holds a
    different sweep, or files and no ``sweep.json``, and ``overwrite`` is
    false; :class:`~impedance.errors.OutputError` when ``out`` is a file.
    """
    out = as_path(out, "sweep folder")
    if out.exists() and not out.is_dir():
        raise OutputError(f"cannot write a sweep into {out}: it is a file, not a folder")
    if overwrite or not out.is_dir():
        return out
    stored = out / PLAN_FILE
    if not stored.is_file():
        others = sorted(p.name for p in out.iterdir())
        if others:
            shown = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
            raise OutputExistsError(f"{out} holds files of no sweep ({shown}; no {PLAN_FILE})")
        return out
    try:
        old = json.loads(stored.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):  # nested too deep
        old = None
    if not isinstance(old, dict):
        raise OutputExistsError(f"{out} holds a sweep whose {PLAN_FILE} cannot be read")
    new = _plan_record(plan)
    differ = [key for key in _IDENTITY if old.get(key) != new[key]]
    if differ:
        if "format" in differ:
            what = (
                f"written by another version of impedance (format {old.get('format', '1')!r}, "
                f"this one writes {SWEEP_FORMAT!r})"
            )
        elif differ == ["runs"]:
            what = "its runs differ: another base scenario"
        else:
            what = f"its {' and '.join(differ)} differ"
        raise OutputExistsError(f"{out} holds a different sweep ({what})")
    return out


def clear_sweep_folder(out: str | os.PathLike[str]) -> list[Path]:
    """Delete what a sweep wrote into ``out`` (its records, tables, summary
    figures, ``sweep.json`` and stale temporary files; other files stay);
    return the paths deleted. Raises :class:`~impedance.errors.OutputError`."""
    out = Path(out)
    if not out.is_dir():
        return []
    runs = out / "runs"
    doomed = [out / name for name in _OUTPUTS if (out / name).is_file()]
    doomed += sorted(out.glob("summary_*.png"))
    if runs.is_dir():
        doomed += sorted(runs.glob("*.json"))
    removed = remove_stale_temps(out) + remove_stale_temps(runs)
    for path in doomed:
        try:
            path.unlink()
        except OSError as exc:
            raise OutputError(
                f"cannot clear the sweep folder {out}: {path}: {os_reason(exc)}"
            ) from exc
        removed.append(path)
    if runs.is_dir() and not any(runs.iterdir()):
        runs.rmdir()
    return removed


def run_sweep(
    plan: SweepPlan,
    out: str | os.PathLike[str],
    *,
    workers: int = 1,
    executor: str = "process",
    scheduler: str | None = None,
    progress: Callable[[SweepProgress], None] | None = None,
    overwrite: bool = False,
    formats: Sequence[str] = ("png",),
) -> SweepResult:
    """Run the plan's pending runs into ``out`` (see the module docstring), then
    write the tables and summary figures. ``progress`` is called after every run.
    ``overwrite`` replaces a different sweep in ``out`` (else
    :class:`~impedance.errors.OutputExistsError`, before any run). ``formats``:
    the summary figures' formats (``("png", "svg")`` for both; ``()`` for none)."""
    formats = check_formats(formats, "sweep") if formats else ()
    check_executor(workers, executor, scheduler)
    out = check_sweep_folder(plan, out, overwrite=overwrite)
    start = time.perf_counter()
    if overwrite:
        clear_sweep_folder(out)
    remove_stale_temps(out)
    remove_stale_temps(out / "runs")
    write_json(out / PLAN_FILE, _plan_record(plan))
    todo = plan.pending(out)
    skipped = len(plan.tasks) - len(todo)
    ran = failed = 0
    for record in records(todo, workers, executor, scheduler):
        write_json(record_path(out, record.run_id), asdict(record))
        ran += 1
        failed += not record.row["complete"]
        if progress is not None:
            done = skipped + ran
            progress(
                SweepProgress(
                    done, len(plan.tasks), skipped, ran, failed, time.perf_counter() - start
                )
            )
    done_records = [read_record(record_path(out, task.run_id)) for task in plan.tasks]
    rows = [record.row for record in done_records]
    labels = [*plan.grid, *(["seed"] if plan.seeds is not None else [])]
    table = rows_table(rows, labels, COMPARE_COLUMNS)
    paths = [
        write_csv(out / "table.csv", rows),
        atomic_write_text(out / "table.md", table + "\n"),
    ]
    parquet = _write_parquet(out / "table.parquet", rows)
    if parquet is not None:
        paths.append(parquet)
    if formats:
        paths.extend(_summary_figures(out, rows, list(plan.grid), formats, redraw=ran > 0))
    return SweepResult(
        out=out,
        rows=rows,
        run_times_s=tuple(record.wall_time_s for record in done_records),
        ran=ran,
        skipped=skipped,
        failed=sum(not row["complete"] for row in rows),
        wall_time_s=time.perf_counter() - start,
        paths=tuple(paths),
        table=table,
        keys=tuple(plan.grid),
    )


def _summary_figures(
    out: Path, rows: list[Any], keys: list[str], formats: Sequence[str], *, redraw: bool
) -> list[Path]:
    """The summary figures' files: drawn, unless nothing ran (``redraw`` false)
    and every one of them is there already, drawn from the same records."""
    kept = [
        out / f"summary_{figure_name(key)}.{fmt}"
        for key in summary_keys(rows, keys)
        for fmt in formats
    ]
    if not redraw and all(path.is_file() for path in kept):
        return kept
    paths: list[Path] = []
    for name, figure in summary_figures(rows, keys).items():
        paths.extend(save_figure(figure, out / f"summary_{name}", formats))
    return paths


def sweep(
    scenario: Scenario | str | os.PathLike[str] | Mapping[str, Any],
    grid: Mapping[str, Sequence[Any]],
    out: str | os.PathLike[str],
    *,
    seeds: int | None = None,
    workers: int = 1,
    executor: str = "process",
    scheduler: str | None = None,
    progress: Callable[[SweepProgress], None] | None = None,
    overwrite: bool = False,
    formats: Sequence[str] = ("png",),
) -> SweepResult:
    """:func:`plan_sweep` then :func:`run_sweep`."""
    plan = plan_sweep(scenario, grid, seeds)
    return run_sweep(
        plan,
        out,
        workers=workers,
        executor=executor,
        scheduler=scheduler,
        progress=progress,
        overwrite=overwrite,
        formats=formats,
    )


def _write_parquet(path: Path, rows: list[dict[str, Any]]) -> Path | None:
    """The rows as Parquet, when pyarrow is installed (else ``None``)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    table = pa.Table.from_pylist(rows)
    return atomic_write(path, lambda fh: pq.write_table(table, fh))
