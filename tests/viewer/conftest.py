"""The runs the viewer tests draw, computed once per session."""

from __future__ import annotations

import os

import pytest

import impedance.viewer as viewer
from impedance import load_scenario, simulate
from impedance.results import SimulationResult

HORIZON = 1.0
"""Length of the paper run the viewer tests draw [s]."""
FPS = 30.0
"""Frame rate of the shared scene [1/s]."""


@pytest.fixture(scope="session", autouse=True)
def mesh_cache(tmp_path_factory):
    """The viewer's mesh cache in a folder of this session, not the user's ~/.cache
    (``$IMPEDANCE_CACHE_DIR``); the folder of the entries. The test processes of
    one session (pytest-xdist workers) share it, as the processes of one user
    share theirs: a mesh is simplified once per session, not once per worker
    (entries are written atomically, so two workers may race for one safely)."""
    base = tmp_path_factory.getbasetemp()
    shared = os.environ.get("PYTEST_XDIST_WORKER") is not None  # basetemp's parent: the session's
    folder = (base.parent if shared else base) / "mesh-cache"
    old = os.environ.get("IMPEDANCE_CACHE_DIR")
    os.environ["IMPEDANCE_CACHE_DIR"] = str(folder)
    try:
        yield folder / "meshes"
    finally:
        if old is None:
            os.environ.pop("IMPEDANCE_CACHE_DIR", None)
        else:
            os.environ["IMPEDANCE_CACHE_DIR"] = old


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


UR5_HORIZON = 0.5
"""Length of the UR5 run the viewer tests draw [s]."""


@pytest.fixture(scope="session")
def ur5_run() -> SimulationResult:
    """sims/ur5_plane.toml over UR5_HORIZON = 0.5 s."""
    return simulate(load_scenario("ur5_plane").with_overrides({"simulation.horizon": UR5_HORIZON}))
