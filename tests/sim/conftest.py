"""The simulation tests' shared runs (session-scoped: each costs about a second).

``paper_run`` is the bundled paper scenario as shipped (10 s, continuous mode,
the default tolerances); ``disturbed_run`` the paper_disturbed scenario. Do not
mutate them (results are read-only anyway).
"""

from __future__ import annotations

import pytest

import impedance
from impedance.results.result import SimulationResult
from impedance.scenario import Scenario, load_scenario


@pytest.fixture(scope="session")
def paper_scenario() -> Scenario:
    return load_scenario("paper")


@pytest.fixture(scope="session")
def paper_run(paper_scenario) -> SimulationResult:
    return impedance.simulate(paper_scenario)


@pytest.fixture(scope="session")
def disturbed_run() -> SimulationResult:
    return impedance.simulate("paper_disturbed")
