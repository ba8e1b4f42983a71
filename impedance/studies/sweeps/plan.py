"""A sweep's runs: every grid point (and seed), each with its full scenario and
an id that is a hash of it (:func:`plan_sweep`).

Each run's scenario is validated, and its Problem built, when it is planned;
the task keeps that scenario (:attr:`RunTask.prepared`), so a run in this
process is not built again: one Problem per run from plan to record. The
plan holds them while it lives, about 0.1 MB a run for the paper's arm and
0.26 MB for the Panda (measured: resident memory over 100 builds).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ...errors import ScenarioError
from ...scenario.scenario import Scenario, load_scenario
from .runs import RunTask, finished_ids

__all__ = ["SEEDED_KEYS", "SweepPlan", "canonical", "plan_sweep", "run_id"]

SEEDED_KEYS = ("sensor.seed", "disturbance.seed")
"""The scenario keys that ``seeds`` sets (see :mod:`impedance.studies.sweeps`)."""


def canonical(value: Any) -> str:
    """``value`` as canonical JSON (sorted keys, no spaces, finite numbers only)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def run_id(scenario: Mapping[str, Any]) -> str:
    """The id of the run of a full (validated) scenario dict: 12 hex digits."""
    return hashlib.sha256(canonical(scenario).encode()).hexdigest()[:12]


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
        done = finished_ids(Path(out))
        return [task for task in self.tasks if task.run_id not in done]

    def describe(self) -> str:
        """E.g. ``"12 runs (grid 3 x 2, seeds 0-1)"``."""
        grid = "grid " + " x ".join(str(len(v)) for v in self.grid.values()) if self.grid else ""
        seeds = f"seeds 0-{self.seeds - 1}" if self.seeds else "no seeds"
        runs = f"{len(self.tasks)} run{'s' if len(self.tasks) != 1 else ''}"
        return f"{runs} ({grid or 'no grid'}, {seeds})"


def _describe_point(point: Mapping[str, Any]) -> str:
    """The grid point in words, for messages: its values may not be valid yet."""
    text = (f"{k}={json.dumps(v, sort_keys=True, default=repr)}" for k, v in point.items())
    return ", ".join(text) or "(base scenario)"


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
            tasks.append(RunTask(identity, run.data, source, point, seed, run))
    return SweepPlan(scenario, values, seeds, tuple(tasks))
