"""The sweep tests' shared base scenario and serial sweep (session-scoped)."""

from __future__ import annotations

import pytest

from impedance.scenario import Scenario, load_scenario
from impedance.studies.sweeps import SweepResult, sweep

SHORT = {"simulation.horizon": 0.5}
GRID = {"disturbance.kind": ["band_limited", "rotating"]}


@pytest.fixture(scope="session")
def base() -> Scenario:
    """The paper scenario on a 0.5 s horizon."""
    return load_scenario("paper").with_overrides(SHORT)


@pytest.fixture(scope="session")
def grid() -> dict:
    """The serial sweep's grid (a fresh copy)."""
    return {key: list(values) for key, values in GRID.items()}


@pytest.fixture(scope="session")
def serial(base, tmp_path_factory) -> tuple:
    """GRID (2 points) x 2 seeds in this process: (folder, SweepResult). Do not
    write into the folder (copy it)."""
    out = tmp_path_factory.mktemp("serial")
    result: SweepResult = sweep(base, GRID, out, seeds=2)
    return out, result
