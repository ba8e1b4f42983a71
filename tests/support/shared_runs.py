"""Runs that several test modules check, simulated once per test process (per
pytest-xdist worker) instead of once per module.

:func:`shared_run` is ``simulate(load_scenario(name).with_overrides(overrides))``
memoised on its arguments. A shared result is a value several tests read: its
arrays (and those of its ``diagnostics``) are made read-only, so a test that
wrote into one would fail at once rather than change what another test sees.
Build your own run when a test needs to change one.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from typing import Any

import numpy as np

from impedance import load_scenario, simulate
from impedance.results import SimulationResult
from tests.support.surfaces import PANDA_ON_A_SPHERE

_RUNS: dict[str, SimulationResult] = {}

PANDA_OVER_A_SPHERE = {
    **PANDA_ON_A_SPHERE,
    "environment.rest.offset": [0.5, 0.0, 0.1],
    "environment.shape.tool_radius": 0.0,
    "simulation.horizon": 6.0,
}
"""panda_approach_press_slide on a sphere (centre 0.5, 0, 0.1 m, radius 0.15 m,
the tool a point): the slide crosses it, in contact from 4.45 to 5.55 s."""


def _read_only(value: Any) -> None:
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif isinstance(value, Mapping):
        for item in value.values():
            _read_only(item)


def shared_run(name: str, overrides: Mapping[str, Any] | None = None) -> SimulationResult:
    """The bundled scenario ``name`` with ``overrides``, simulated once per
    process for every call whose scenario is the same (whatever overrides
    made it); read-only (see the module's docstring)."""
    scenario = load_scenario(name).with_overrides(dict(overrides or {}))
    key = json.dumps(scenario.data, sort_keys=True, default=str)  # equal scenarios share
    if key not in _RUNS:
        result = simulate(scenario)
        for field in dataclasses.fields(result):
            _read_only(getattr(result, field.name))
        _RUNS[key] = result
    return _RUNS[key]


def panda_over_a_sphere() -> SimulationResult:
    """The Panda pressing and sliding over PANDA_OVER_A_SPHERE (6 s, about 1 s
    to compute): the plotting tests' curved-surface run, the viewer's sphere
    and the scenario tests' press on a sphere."""
    return shared_run("panda_approach_press_slide", PANDA_OVER_A_SPHERE)
