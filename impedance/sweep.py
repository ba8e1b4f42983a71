"""Parameter sweeps: many runs of one scenario, in parallel, resumable (``impedance sweep``).

A sweep is a base scenario, a grid ``{dotted key: values}`` (keys as in
:meth:`~impedance.scenario.Scenario.with_overrides`) and optionally a number of
seeds ``N``. Its runs are every combination of the grid's values (the first
key varying slowest), each repeated with the seeds ``0 ... N-1`` when ``N`` is
given. :func:`plan_sweep` checks every run's scenario before any work.

**What the seed controls.** ``sensor.seed`` (the force-sensor noise,
:mod:`impedance.sensor`) always, and ``disturbance.seed`` when the run's
``disturbance.kind`` is ``"band_limited"``. Nothing else in a run is random:
a run is a deterministic function of its scenario, so the same run gives the
same numbers on any worker (tested for 1 and 2 processes and Dask).

**Runs and resuming.** A run's id is the first 12 hex digits of the SHA-256
of the canonical JSON of its full scenario (validated, defaults filled, grid
values and seed applied), so equal runs share an id however their values were
spelled, and editing the base scenario changes every id. When a run finishes,
its record (id, grid values, seed, :class:`~impedance.compare.RunSummary` row,
wall time) is written atomically to ``DIR/runs/<id>.json``; a rerun skips every
id that already has a file, so an interrupted sweep loses only the runs that
were in flight. The worker processes only compute; the parent writes.

**Outputs** (``DIR``)::

    runs/<id>.json          one record per finished run
    table.csv               one row per run of the plan, in plan order
    table.md                the same as a Markdown table (numbers in table units)
    table.parquet           the same, when pyarrow is installed
    summary_<key>.png       every summary column against each grid key
    sweep.json              the plan: base scenario, grid, seeds, run ids

Executors: ``"process"`` runs ``workers`` worker processes (each rebuilds its
runs from their scenario dicts), or runs in this process when ``workers`` is
1. Workers are forked from this process when it runs a single thread (they
start at once, with the package and its compiled kernels already loaded), and
otherwise from a fork server that imported the package once (forking a
multi-threaded process, e.g. a Jupyter kernel, is unsafe); where neither
exists, spawned; ``"dask"`` submits to a ``dask.distributed`` scheduler at ``scheduler``
(``pip install 'impedance[dask]'``), or to a local cluster of ``workers``
processes on 127.0.0.1 when no address is given.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import multiprocessing
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, TextIO

import numpy as np

from .compare import SUMMARY_COLUMNS, RunSummary, markdown_rows, summarise, write_csv
from .errors import ImpedanceError, InvalidInputError, OutputError, ScenarioError, SimulationError
from .result import atomic_write, atomic_write_text
from .scenario import Scenario, load_scenario, parse_value

if TYPE_CHECKING:  # pragma: no cover - matplotlib is imported only to draw (workers never do)
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "EXECUTORS",
    "RunRecord",
    "RunTask",
    "SweepPlan",
    "SweepProgress",
    "SweepResult",
    "check_executor",
    "describe_executor",
    "execute",
    "parse_grid",
    "plan_sweep",
    "progress_line",
    "run_id",
    "run_sweep",
    "summary_figures",
    "sweep",
]

EXECUTORS = ("process", "dask")
"""The ways to run a sweep's runs."""

SEEDED_KEYS = ("sensor.seed", "disturbance.seed")
"""The scenario keys that ``seeds`` sets (see the module docstring)."""

CONNECT_TIMEOUT = "3s"
"""How long to try to reach a Dask scheduler."""


# --------------------------------------------------------------------------- grid


def _split_values(text: str) -> list[str]:
    """Split ``text`` at the commas outside brackets and quotes: ``1,[2, 3],"a,b"``
    gives ``["1", "[2, 3]", '"a,b"']``."""
    parts, depth, quote, start = [], 0, "", 0
    for i, char in enumerate(text):
        if quote:
            quote = "" if char == quote else quote
        elif char in "\"'":
            quote = char
        elif char in "[{":
            depth += 1
        elif char in "]}":
            depth -= 1
        elif char == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts]


def parse_grid(items: Sequence[str]) -> dict[str, list[Any]]:
    """``["key=v1,v2,...", ...]`` (the command line's ``--grid``) as a grid dict.

    Values parse like ``--set`` values (:func:`~impedance.scenario.parse_value`);
    commas inside brackets or quotes do not split (``sensor.bias=[0, 0],[1, -1]``).
    Raises :class:`ScenarioError` for a missing ``=``, an empty value or a key
    given twice.
    """
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ScenarioError(
                f"--grid expects key=v1,v2,... (e.g. mismatch.mass_scale=0.5,1,2), got {item!r}"
            )
        if key in grid:
            raise ScenarioError(f"--grid {key} given twice; list all its values in one --grid")
        values = _split_values(text)
        if not any(values):
            raise ScenarioError(f"--grid {key}= has no values; give key=v1,v2,...")
        if not all(values):
            raise ScenarioError(f"--grid {item!r}: empty value (two commas in a row?)")
        grid[key] = [parse_value(v) for v in values]
    return grid


# --------------------------------------------------------------------------- plan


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


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def run_id(scenario: Mapping[str, Any]) -> str:
    """The id of the run of a full (validated) scenario dict: 12 hex digits."""
    return hashlib.sha256(_canonical(scenario).encode()).hexdigest()[:12]


@dataclass(frozen=True, eq=False)
class SweepPlan:
    """Every run of a sweep, checked (:func:`plan_sweep`)."""

    scenario: Scenario
    """The base scenario."""
    grid: dict[str, tuple[Any, ...]]
    seeds: int | None
    tasks: tuple[RunTask, ...]
    """The runs, in plan (and table) order."""

    def pending(self, out: str | os.PathLike[str]) -> list[RunTask]:
        """The runs without a record in ``out/runs`` yet."""
        done = _finished_ids(Path(out))
        return [task for task in self.tasks if task.run_id not in done]

    def describe(self) -> str:
        """E.g. ``"12 runs (grid 3 x 2, seeds 0-1)"``."""
        grid = "grid " + " x ".join(str(len(v)) for v in self.grid.values()) if self.grid else ""
        seeds = f"seeds 0-{self.seeds - 1}" if self.seeds else "no seeds"
        runs = f"{len(self.tasks)} run{'s' if len(self.tasks) != 1 else ''}"
        return f"{runs} ({grid or 'no grid'}, {seeds})"


def _describe_point(point: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={_canonical(v)}" for k, v in point.items()) or "(base scenario)"


def plan_sweep(
    scenario: Scenario | str | os.PathLike[str] | Mapping[str, Any],
    grid: Mapping[str, Sequence[Any]],
    seeds: int | None = None,
) -> SweepPlan:
    """The runs of a sweep (see the module docstring), each run's scenario
    validated now. Raises :class:`ScenarioError` for an empty sweep (no grid
    and no seeds), a key with no values, an unknown key or bad value (naming
    the grid point), a seeded key in the grid together with ``seeds``, or two
    grid points that describe the same run."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if seeds is not None and (isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1):
        raise ScenarioError(f"seeds must be an integer >= 1, got {seeds!r}")
    if not isinstance(grid, Mapping):
        raise ScenarioError(f"grid must be a dict {{key: values}}, got {grid!r}")
    if not grid and seeds is None:
        raise ScenarioError(
            "nothing to sweep: give a grid (--grid key=v1,v2,...) or a number of seeds (--seeds N)"
        )
    values: dict[str, tuple[Any, ...]] = {}
    for key, options in grid.items():
        if isinstance(options, str) or not isinstance(options, Sequence) or not options:
            raise ScenarioError(f"grid key {key!r} has no values; give a list of values")
        values[key] = tuple(options)
    if seeds is not None:
        clash = [k for k in SEEDED_KEYS if k in values]
        if clash:
            raise ScenarioError(
                f"--seeds sets {', '.join(SEEDED_KEYS)}; do not also put {', '.join(clash)} "
                "in the grid"
            )
    tasks: list[RunTask] = []
    seen: dict[str, str] = {}
    source = str(scenario.source) if scenario.source else None
    for combination in itertools.product(*values.values()):
        raw = dict(zip(values, combination, strict=True))
        for seed in range(seeds) if seeds is not None else (None,):
            overrides = dict(raw)
            if seed is not None:
                overrides["sensor.seed"] = seed
                kind = raw.get("disturbance.kind", scenario["disturbance.kind"])
                if kind == "band_limited":
                    overrides["disturbance.seed"] = seed
            where = _describe_point({**raw, **({"seed": seed} if seed is not None else {})})
            try:
                run = scenario.with_overrides(overrides)
            except ScenarioError as exc:
                raise ScenarioError(f"grid point {where}: {exc}") from None
            identity = run_id(run.data)
            if identity in seen:
                raise ScenarioError(
                    f"grid points {seen[identity]} and {where} describe the same run; "
                    "remove the repeated value"
                )
            seen[identity] = where
            point = {key: run[key] for key in raw}
            tasks.append(RunTask(identity, run.data, source, point, seed))
    return SweepPlan(scenario, values, seeds, tuple(tasks))


# --------------------------------------------------------------------------- one run


@dataclass(frozen=True)
class RunRecord:
    """A finished run, as stored in ``DIR/runs/<id>.json``."""

    run_id: str
    row: dict[str, Any]
    """The table row: ``run_id``, the grid values, ``seed`` (with seeds), then
    :meth:`RunSummary.row <impedance.compare.RunSummary.row>`."""
    wall_time_s: float
    """Time the run took on its worker [s] (not part of the row)."""


def execute(task: RunTask) -> RunRecord:
    """Run one task (in a worker): rebuild the scenario, simulate, summarise.

    A run that stops early is summarised up to where it stopped (``complete``
    false); one that cannot start (a package error) gets a row with empty
    numbers and the message. Other exceptions propagate: they are bugs.
    """
    from .simulate import simulate

    start = time.perf_counter()
    try:
        source = Path(task.source) if task.source else None
        summary = summarise(simulate(Scenario.from_dict(task.scenario, source)))
    except SimulationError as exc:
        summary = summarise(exc.result) if exc.result is not None else _failed(exc)
    except ImpedanceError as exc:
        summary = _failed(exc)
    row = {"run_id": task.run_id, **task.point}
    if task.seed is not None:
        row["seed"] = task.seed
    row.update(summary.row())
    return RunRecord(task.run_id, row, time.perf_counter() - start)


def _failed(exc: Exception) -> RunSummary:
    nan = math.nan
    return RunSummary(nan, nan, nan, nan, nan, nan, (nan, nan), complete=False, message=str(exc))


def _record_path(out: Path, identity: str) -> Path:
    return out / "runs" / f"{identity}.json"


def _finished_ids(out: Path) -> set[str]:
    folder = out / "runs"
    return {p.stem for p in folder.glob("*.json")} if folder.is_dir() else set()


def _write_json(path: Path, value: Any) -> Path:
    return atomic_write_text(path, json.dumps(value, indent=1, allow_nan=False) + "\n")


def _read_record(path: Path) -> RunRecord:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return RunRecord(data["run_id"], data["row"], data["wall_time_s"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise OutputError(
            f"cannot read the run record {path} ({exc}); delete it to run that run again"
        ) from None


# --------------------------------------------------------------------------- executors


def _in_process(tasks: Sequence[RunTask]) -> Iterator[RunRecord]:
    for task in tasks:
        yield execute(task)


def _worker_context() -> multiprocessing.context.BaseContext:
    """How worker processes start (see the module docstring): a spawned worker
    spends about a second importing NumPy, SciPy, Pinocchio and numba, which
    would be a tenth of a 64-run sweep."""
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    if "forkserver" in methods:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["impedance"])
        return context
    return multiprocessing.get_context("spawn")


def _processes(tasks: Sequence[RunTask], workers: int) -> Iterator[RunRecord]:
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=_worker_context())
    finished = False
    try:
        futures = [pool.submit(execute, task) for task in tasks]
        for future in as_completed(futures):
            yield future.result()
        finished = True
    except BrokenProcessPool as exc:
        raise SimulationError(
            f"a sweep worker process died ({exc}); the runs finished so far are kept, rerun "
            'to resume. In a script, call the sweep under `if __name__ == "__main__":` '
            "(spawned workers import the main module)"
        ) from None
    finally:
        # Every result is in when finished: the workers exit while the caller
        # writes the tables. On an error or interrupt, drop the queued runs and
        # do not wait for the others.
        pool.shutdown(wait=False, cancel_futures=not finished)


def _dask(tasks: Sequence[RunTask], workers: int, scheduler: str | None) -> Iterator[RunRecord]:
    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise InvalidInputError(
            "the dask executor needs dask.distributed: pip install 'impedance[dask]'"
        ) from None
    with ExitStack() as stack:
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            )
            stack.enter_context(cluster)
            client = stack.enter_context(Client(cluster))
        else:
            try:
                client = stack.enter_context(Client(scheduler, timeout=CONNECT_TIMEOUT))
            except (OSError, ValueError, TimeoutError) as exc:
                raise InvalidInputError(
                    f"cannot reach the Dask scheduler at {scheduler!r} within {CONNECT_TIMEOUT}: "
                    f"{exc}. Check the address, or start one with `dask scheduler`"
                ) from None
        futures = [client.submit(execute, task, pure=False) for task in tasks]
        try:
            for future in dask_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)


# --------------------------------------------------------------------------- sweep


class SweepProgress(NamedTuple):
    """Reported after every finished run."""

    done: int
    """Runs with a record, skipped ones included."""
    total: int
    skipped: int
    """Runs found finished at the start."""
    ran: int
    """Runs finished by this call."""
    failed: int
    """Runs of this call that did not complete (stopped early or could not start)."""
    elapsed_s: float
    """Wall time since the start of this call [s]."""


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
    """The rows as a Markdown table (:func:`~impedance.compare.markdown_rows`)."""

    @property
    def throughput(self) -> float:
        """Runs finished by this call per minute of wall time."""
        return 60.0 * self.ran / self.wall_time_s if self.wall_time_s > 0 else math.nan


def check_executor(workers: int, executor: str, scheduler: str | None) -> None:
    """Raise :class:`InvalidInputError` for a worker count below 1, an unknown
    executor, or a scheduler address without the dask executor."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InvalidInputError(f"workers must be an integer >= 1, got {workers!r}")
    if executor not in EXECUTORS:
        raise InvalidInputError(f"executor must be one of {', '.join(EXECUTORS)}, got {executor!r}")
    if scheduler is not None and executor != "dask":
        raise InvalidInputError("a scheduler address needs the dask executor (--executor dask)")


def _runs_here(pending: int, workers: int) -> bool:
    """Whether the process executor runs ``pending`` runs in this process."""
    return workers == 1 or pending <= 1


def describe_executor(pending: int, workers: int, executor: str, scheduler: str | None) -> str:
    """Where :func:`run_sweep` runs ``pending`` runs, in words (for messages)."""
    if executor == "dask":
        return f"the Dask scheduler at {scheduler}" if scheduler else "a local Dask cluster"
    if _runs_here(pending, workers):
        return "this process"
    return f"{min(workers, pending)} worker processes"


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
    _write_json(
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
    if executor == "dask":
        records = _dask(todo, workers, scheduler) if todo else iter(())
    elif _runs_here(len(todo), workers):
        records = _in_process(todo)
    else:
        records = _processes(todo, min(workers, len(todo)))
    ran = failed = 0
    for record in records:
        _write_json(_record_path(out, record.run_id), asdict(record))
        ran += 1
        failed += not record.row["complete"]
        if progress is not None:
            done = skipped + ran
            progress(
                SweepProgress(
                    done, len(plan.tasks), skipped, ran, failed, time.perf_counter() - start
                )
            )
    from .plotting import save_figure

    records = [_read_record(_record_path(out, task.run_id)) for task in plan.tasks]
    rows = [record.row for record in records]
    labels = [*plan.grid, *(["seed"] if plan.seeds is not None else [])]
    table = markdown_rows(rows, labels)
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
        run_times_s=tuple(record.wall_time_s for record in records),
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


def progress_line(stream: TextIO = sys.stderr) -> Callable[[SweepProgress], None]:
    """A ``progress`` callback drawing a one-line bar on ``stream``: redrawn in
    place on a terminal, one line per run otherwise."""
    tty = stream.isatty()

    def show(p: SweepProgress) -> None:
        width = 24
        filled = round(width * p.done / p.total)
        rate = p.ran / p.elapsed_s if p.elapsed_s > 0 else 0.0
        eta = (p.total - p.done) / rate if rate > 0 else math.nan
        eta_text = "--" if math.isnan(eta) else f"{int(eta) // 60}m{int(eta) % 60:02d}s"
        line = (
            f"[{'#' * filled}{'.' * (width - filled)}] {p.done}/{p.total} runs, "
            f"{p.failed} incomplete, {60 * rate:.1f} runs/min, ETA {eta_text}"
        )
        stream.write(f"\r{line}" + ("\n" if p.done == p.total else "") if tty else line + "\n")
        stream.flush()

    return show


# --------------------------------------------------------------------------- figures


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def summary_figures(rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> dict[str, Figure]:
    """For each grid key that takes more than one value, a figure of every
    :data:`~impedance.compare.SUMMARY_COLUMNS` number against the key's values:
    one line per combination of the other keys, the mean over seeds with a
    min-max band. Without such keys, the numbers against the seed (or, with no
    seeds either, against the first key). Incomplete runs are drawn hollow."""
    from matplotlib.figure import Figure

    varying = [k for k in keys if len({_canonical(row[k]) for row in rows}) > 1]
    seeded = bool(rows) and "seed" in rows[0]
    keys = varying or (["seed"] if seeded or not keys else list(keys)[:1])
    figures = {}
    for key in keys:
        others = [k for k in keys if k != key]
        xs = list(dict.fromkeys(_canonical(row[key]) for row in rows))
        labels = [json.loads(x) for x in xs]
        numeric = all(_is_number(v) for v in labels)
        position = {x: (labels[i] if numeric else i) for i, x in enumerate(xs)}
        groups: dict[str, list[Mapping[str, Any]]] = {}
        for row in rows:
            name = ", ".join(f"{k}={_canonical(row[k])}" for k in others)
            groups.setdefault(name, []).append(row)
        # Fixed margins: constrained layout would be half the sweep's serial tail.
        fig = Figure(figsize=(9.0, 7.5))
        fig.subplots_adjust(left=0.09, right=0.98, bottom=0.07, top=0.93, wspace=0.3, hspace=0.42)
        axes = fig.subplots(3, 2, squeeze=False).ravel()
        for ax, column in zip(axes, SUMMARY_COLUMNS, strict=True):
            drawn = [
                _summary_line(ax, members, key, column.key, column.scale, position, f"C{i}", name)
                for i, (name, members) in enumerate(groups.items())
            ]
            if not any(drawn):
                ax.text(0.5, 0.5, "no values (never)", ha="center", transform=ax.transAxes)
            ax.set_ylabel(column.header, fontsize="small")
            ax.set_xlabel(key)
            ax.grid(True, alpha=0.35)
            if not numeric:
                ax.set_xticks(range(len(labels)), [str(v) for v in labels])
        if len(groups) > 1:
            axes[0].legend(fontsize="x-small")
        fig.suptitle(f"sweep over {key}: {len(rows)} runs")
        figures[key.replace(".", "_")] = fig
    return figures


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
        x = position[_canonical(row[key])]
        value = row[column]
        if value is not None:
            by_x.setdefault(x, []).append(scale * value)
            if not row["complete"]:
                hollow.append((x, scale * value))
    if not by_x:
        return False
    x = np.array(sorted(by_x))
    samples = [np.array(by_x[v]) for v in x]
    ax.plot(x, [s.mean() for s in samples], "o-", color=color, markersize=4, label=label or None)
    if any(len(s) > 1 for s in samples):
        lo, hi = [s.min() for s in samples], [s.max() for s in samples]
        ax.fill_between(x, lo, hi, color=color, alpha=0.2, linewidth=0)
    if hollow:
        hx, hy = zip(*hollow, strict=True)
        ax.plot(hx, hy, "o", markerfacecolor="white", color=color, markersize=6)
    return True
