"""Runs the plotting tests draw, computed once per session (per xdist worker)."""

from __future__ import annotations

import pytest

from impedance.results import SimulationResult
from tests.support.shared_runs import panda_over_a_sphere


@pytest.fixture(scope="session")
def sphere_run() -> SimulationResult:
    """The Panda pressing and sliding over a sphere (tests/support/shared_runs.py,
    PANDA_OVER_A_SPHERE; in contact from 4.45 to 5.55 s): the readability walk's
    curved-surface run and the surface path's."""
    return panda_over_a_sphere()
