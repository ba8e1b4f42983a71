"""Running a planned sweep into a folder, resumably: :func:`run_sweep`, :func:`sweep`.

Outputs (``DIR``)::

    runs/<id>.json          one record per finished run
    table.csv               one row per run of the plan, in plan order
    table.md                the same as a Markdown table (numbers in table units)
    table.parquet           the same, when pyarrow is installed
    summary_<key>.png       every table number against each grid key
    sweep.json              the plan: base scenario, grid, seeds, run ids
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ...io import atomic_write, atomic_write_text, write_json
from ...plotting.save import save_figure
from ...results.tables import COMPARE_COLUMNS, rows_table, write_csv
from ...scenario.scenario import Scenario
from .executors import check_executor, records
from .plan import SweepPlan, plan_sweep
from .progress import SweepProgress
from .runs import read_record, record_path
from .summary import summary_figures

__all__ = ["SweepResult", "run_sweep", "sweep"]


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

    @property
    def throughput(self) -> float:
        """Runs finished by this call per minute of wall time."""
        return 60.0 * self.ran / self.wall_time_s if self.wall_time_s > 0 else math.nan


def run_sweep(
    plan: SweepPlan,
    out: str | os.PathLike[str],
    *,
    workers: int = 1,
    executor: str = "process",
    scheduler: str | None = None,
    progress: Callable[[SweepProgress], None] | None = None,
) -> SweepResult:
    """Run the plan's pending runs into ``out`` (see the module docstring), then
    write the tables and summary figures. ``progress`` is called after every run."""
    check_executor(workers, executor, scheduler)
    out = Path(out)
    start = time.perf_counter()
    write_json(
        out / "sweep.json",
        {
            "scenario": plan.scenario.data,
            "source": str(plan.scenario.source) if plan.scenario.source else None,
            "grid": plan.grid,
            "seeds": plan.seeds,
            "runs": [task.run_id for task in plan.tasks],
        },
    )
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
    for key, figure in summary_figures(rows, list(plan.grid)).items():
        paths.extend(save_figure(figure, out / f"summary_{key}", ("png",)))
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
    )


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
) -> SweepResult:
    """:func:`plan_sweep` then :func:`run_sweep`."""
    plan = plan_sweep(scenario, grid, seeds)
    return run_sweep(
        plan, out, workers=workers, executor=executor, scheduler=scheduler, progress=progress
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
