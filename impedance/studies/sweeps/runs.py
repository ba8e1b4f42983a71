"""One run of a sweep: the task a worker gets (:class:`RunTask`), what it does
with it (:func:`execute`) and the record it leaves (:class:`RunRecord`,
``DIR/runs/<id>.json``)."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...errors import ImpedanceError, OutputError, SimulationError
from ...results.metrics import Metrics
from ...scenario.run import simulate
from ...scenario.scenario import Scenario

__all__ = ["RunRecord", "RunTask", "execute", "finished_ids", "read_record", "record_path"]


@dataclass(frozen=True)
class RunTask:
    """What a worker needs for one run: plain, picklable data."""

    run_id: str
    scenario: dict[str, Any]
    """The run's full scenario (validated data, grid values and seed applied)."""
    source: str | None
    """The base scenario's file (relative URDF paths resolve against it)."""
    point: dict[str, Any]
    """The run's grid values by dotted key (as validated, e.g. ``1`` becomes ``1.0``)."""
    seed: int | None
    """The seed applied to :data:`SEEDED_KEYS`, or ``None`` without ``seeds``."""
    prepared: Scenario | None = field(default=None, compare=False, repr=False)
    """The run's scenario as the plan validated it, with its Problem
    (:attr:`Scenario.problem <impedance.scenario.scenario.Scenario.problem>`):
    a run in the planning process uses it, built once. Pickled (to a worker
    process or a Dask worker) it is its data only, and the worker builds the
    Problem once; ``None``: :func:`execute` validates ``scenario`` itself."""


@dataclass(frozen=True)
class RunRecord:
    """A finished run, as stored in ``DIR/runs/<id>.json``."""

    run_id: str
    row: dict[str, Any]
    """The table row: ``run_id``, the grid values, ``seed`` (with seeds), then
    :meth:`Metrics.row <impedance.results.metrics.Metrics.row>`."""
    wall_time_s: float
    """Time the run took on its worker [s] (not part of the row)."""


def execute(task: RunTask) -> RunRecord:
    """Run one task: simulate the scenario the plan validated (its Problem, or
    in a worker process one built there from the data, once), take the metrics
    (the normal-force error along the scenario's constraint normal).

    A run that stops early is summarised up to where it stopped (``complete``
    false); one that cannot start (a package error) gets a row with empty
    numbers and the message. Other exceptions propagate: they are bugs.
    """
    start = time.perf_counter()
    summary: Metrics
    try:
        scenario = task.prepared
        if scenario is None:
            source = Path(task.source) if task.source else None
            scenario = Scenario.from_dict(task.scenario, source)
        normal = scenario.constraint_normal()
        summary = simulate(scenario).metrics(normal=normal)
    except SimulationError as exc:
        if exc.result is None:
            summary = Metrics.failed(str(exc))
        else:
            summary = exc.result.metrics(normal=normal)
    except ImpedanceError as exc:
        summary = Metrics.failed(str(exc))
    row = {"run_id": task.run_id, **task.point}
    if task.seed is not None:
        row["seed"] = task.seed
    row.update(summary.row())
    return RunRecord(task.run_id, row, time.perf_counter() - start)


def record_path(out: Path, identity: str) -> Path:
    """Where the record of run ``identity`` goes in the sweep folder ``out``."""
    return out / "runs" / f"{identity}.json"


def finished_ids(out: Path) -> set[str]:
    """The ids of the runs with a record in ``out``."""
    folder = out / "runs"
    return {p.stem for p in folder.glob("*.json")} if folder.is_dir() else set()


def read_record(path: Path) -> RunRecord:
    """The record at ``path``, or :class:`OutputError` saying to delete it."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return RunRecord(data["run_id"], data["row"], data["wall_time_s"])
    except (OSError, ValueError, KeyError, TypeError, RecursionError) as exc:  # nested too deep
        raise OutputError(
            f"cannot read the run record {path} ({exc}); delete it to run that run again"
        ) from None
