"""Shared, generic robot fixtures.

The robots are session-scoped (loading is cheap, but Hypothesis refuses
function-scoped fixtures): a :class:`RobotModel` returns fresh arrays from every
call and is never modified by evaluation, so sharing one is safe. Do not mutate
them; build your own when a test needs a modified robot.

Subsets (markers registered in pyproject.toml): the edit loop's is
``pytest -n 2 -m "not slow and not browser and not notebook"``; ``-m numerics``
selects the comparisons of numbers computed by other arithmetic (the cases 2
and 3 of tests/support/tolerance.py), which CI reruns with
``NPY_DISABLE_CPU_FEATURES="X86_V3" NUMBA_CPU_NAME=generic``. Tests write only
under ``tmp_path`` (no fixed paths or ports), so they run under pytest-xdist.
"""

from __future__ import annotations

import gc
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from impedance import RobotModel

RNG_SEED = 20240601
_WARM = pytest.StashKey[subprocess.Popen]()

LONG_FIRST = ("notebook", "browser")
"""Markers of the suite's longest tests (a notebook's kernel 5-35 s, a page
load 4-20 s): their modules run first."""


WARM_MARKER = "IMPEDANCE_TESTS_WARM_MARKER"
"""The environment variable naming the file :mod:`tests.support.warm_cache`
writes when numba's cache is full (the workers inherit it)."""
WARM_WAIT = 300.0
"""How long a worker waits for the warm-up [s] before it goes on regardless."""


GC_THRESHOLD = (10_000, 10, 10)
"""The cyclic garbage collector's thresholds in a process that runs tests
(Python's default: 700, 10, 10). A worker's heap grows to millions of objects
(the loaded robots, the compiled kernels, matplotlib, the shared runs), and with
the default each of its 20-40 full collections traversed all of them: 8-10 s of
the suite's CPU went to the collector. With a first threshold of 10 000
allocations the collector runs a fourteenth as often: 4.4 s (measured in one
session, the suite without notebooks and browser). Cyclic garbage waits longer
to be freed; no number a test computes changes."""


def _is_worker(config) -> bool:
    return getattr(config, "workerinput", None) is not None


def pytest_configure(config):
    """Under pytest-xdist, the controlling process starts
    :mod:`tests.support.warm_cache` in a process of its own while the workers
    collect (5 s), and each worker waits for it before its first test: the
    kernels are compiled once, not by every worker, the notebook kernel and
    the subprocesses at once (a fresh clone's 7 s of CPU apiece; with the
    cache full the warm-up takes 2 s, within the collection). Every process
    that runs tests sets :data:`GC_THRESHOLD`."""
    gc.set_threshold(*GC_THRESHOLD)
    if _is_worker(config) or not config.getoption("numprocesses", None):
        return
    marker = Path(tempfile.mkdtemp(prefix="impedance-warm-")) / "done"
    os.environ[WARM_MARKER] = str(marker)
    root = Path(__file__).resolve().parents[1]
    config.stash[_WARM] = subprocess.Popen(
        [sys.executable, "-m", "tests.support.warm_cache", str(marker)], cwd=root
    )


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """The controller waits for the warm-up and removes its marker. A worker's
    last act is ``gc.freeze()``: the collections that follow (pytest's at its
    cleanup, the interpreter's at exit) then skip its millions of objects, and
    the controller, which waits for every worker's exit, finishes 0.1 s after
    the last worker instead of 0.5-2 s (measured at the end of the suite)."""
    if _is_worker(config):
        gc.freeze()
    warm = config.stash.get(_WARM, None)
    if warm is not None:
        warm.wait(timeout=WARM_WAIT)
        shutil.rmtree(Path(os.environ.pop(WARM_MARKER)).parent, ignore_errors=True)


def pytest_collection_finish(session):
    """A worker waits here (after its collection) for the warm-up's marker."""
    marker = os.environ.get(WARM_MARKER)
    if not _is_worker(session.config) or not marker:
        return
    deadline = time.monotonic() + WARM_WAIT
    while not Path(marker).exists() and time.monotonic() < deadline:
        time.sleep(0.05)


def pytest_collection_modifyitems(config, items):
    """The modules that hold LONG_FIRST tests go to the front, whole (their
    module fixtures are made once), the rest keep their order: under
    pytest-xdist the long tests start first and the short ones fill the other
    worker, rather than a 35 s notebook starting last while a core idles."""
    long_modules = {
        item.module.__name__
        for item in items
        if any(item.get_closest_marker(m) for m in LONG_FIRST)
    }
    items.sort(key=lambda item: item.module.__name__ not in long_modules)


@pytest.fixture(scope="session")
def paper_arm() -> RobotModel:
    """The paper's two-link arm: x-y plane, gravity -y, task point ``tip``."""
    return RobotModel.paper_arm()


@pytest.fixture(scope="session")
def pendulum() -> RobotModel:
    """example-robot-data's double pendulum: joints about x, moves in the y-z plane,
    gravity -z, task point ``link3`` (the tip)."""
    return RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y", "z"))


ONE_LINK_URDF = """<?xml version="1.0"?>
<robot name="one_link">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="100" velocity="100"/>
  </joint>
  <link name="tip"/>
  <joint name="tip_joint" type="fixed">
    <parent link="link1"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0"/>
  </joint>
</robot>
"""
"""A one-joint arm in the x-y plane (link 0.3 m, 1 kg): the smallest m = n = 1 case."""


@pytest.fixture(scope="session")
def one_link_urdf(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("one_link") / "one_link.urdf"
    path.write_text(ONE_LINK_URDF)
    return path


@pytest.fixture(scope="session", params=["paper_arm", "pendulum"])
def any_robot(request) -> RobotModel:
    """Each of the two-joint robots above, in turn."""
    return request.getfixturevalue(request.param)


@pytest.fixture
def rng() -> np.random.Generator:
    """A freshly seeded generator for each test."""
    return np.random.default_rng(RNG_SEED)
