"""Runs the plotting tests draw, computed once per session (per xdist worker)."""

from __future__ import annotations

import pytest

from impedance import load_scenario, simulate
from impedance.results import SimulationResult
from tests.support.surfaces import PANDA_ON_A_SPHERE

SPHERE = {
    **PANDA_ON_A_SPHERE,
    "environment.rest.offset": [0.5, 0.0, 0.1],
    "environment.shape.tool_radius": 0.0,
    "simulation.horizon": 6.0,
}
"""panda_approach_press_slide on a sphere (centre 0.5, 0, 0.1 m, radius 0.15 m):
the slide crosses it, in contact from 4.45 to 5.55 s."""


@pytest.fixture(scope="session")
def sphere_run() -> SimulationResult:
    """The Panda pressing and sliding over SPHERE (about 2 s to compute): the
    readability walk's curved-surface run and the surface path's."""
    return simulate(load_scenario("panda_approach_press_slide").with_overrides(SPHERE))
