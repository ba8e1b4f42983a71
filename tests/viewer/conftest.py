"""The runs the viewer tests draw, computed once per session."""

from __future__ import annotations

import pytest

import impedance.viewer as viewer
from impedance import load_scenario, simulate
from impedance.results import SimulationResult

HORIZON = 1.0
"""Length of the paper run the viewer tests draw [s]."""
FPS = 30.0
"""Frame rate of the shared scene [1/s]."""


@pytest.fixture(scope="session")
def run() -> SimulationResult:
    """The paper's scenario over HORIZON = 1 s (about 0.2 s to compute)."""
    return simulate(load_scenario("paper").with_overrides({"simulation.horizon": HORIZON}))


@pytest.fixture(scope="session")
def scene(run) -> viewer.Scene:
    """``run`` drawn at FPS = 30 frames per second on the in-process recorder."""
    return viewer.build_scene(run, fps=FPS)


ARM_HORIZON = 1.0
"""Length of the Panda run the viewer tests draw [s]."""


@pytest.fixture(scope="session")
def panda_run() -> SimulationResult:
    """sims/panda_plane.toml over ARM_HORIZON = 1 s (about 0.3 s to compute)."""
    return simulate(
        load_scenario("panda_plane").with_overrides({"simulation.horizon": ARM_HORIZON})
    )


@pytest.fixture(scope="session")
def panda_scene(panda_run) -> viewer.Scene:
    """``panda_run`` drawn at 20 frames per second on the in-process recorder."""
    return viewer.build_scene(panda_run, fps=20.0)
