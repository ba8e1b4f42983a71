"""The compiled kernel is ready when the controller is: no compile in the first
step; numba's cache in a user folder when the package folder is read-only."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

import impedance

ROOT = Path(impedance.__file__).resolve().parents[1]

_FIRST_STEP = """
import json, statistics, time
import numpy as np
import impedance
from impedance import Measurement
problem = impedance.load_scenario("paper").build()  # constructs the controller: compiles
controller = problem.controller
q, dq = np.array([0.9, 1.6]), np.array([0.2, -0.1])
f = problem.contact.force(0.0, problem.plant.forward_kinematics(q))
reference = problem.desired.evaluate(0.0)
state = controller.reset(Measurement(q, dq, f), reference)
times = []
for _ in range(400):
    start = time.perf_counter()
    command = controller.step(state, Measurement(q, dq, f), reference, 1e-3)
    times.append(time.perf_counter() - start)
    state = command.state
print(json.dumps({"first": times[0], "median": statistics.median(times[1:])}))
"""


def _python(script: str, env: dict[str, str], prefix: tuple[str, ...] = (), **kwargs) -> dict:
    proc = subprocess.run(
        [*prefix, sys.executable, "-c", script],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        **kwargs,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


_KERNELS = (
    "[kernel.law_kernel, kernel.law_rows, square.square_torque_rows, square.square_torque_run]"
)
_CACHE = (
    "from impedance.control.adaptive import kernel\n"
    "from impedance.control import square_kernel as square\n"
    f"at_import = [len(k.signatures) for k in {_KERNELS}]\n"
    + _FIRST_STEP.rsplit("print(", 1)[0]
    + f"""print(json.dumps({{
    "first": times[0],
    "median": statistics.median(times[1:]),
    "hits": sum(kernel.law_kernel.stats.cache_hits.values()),
    "misses": sum(kernel.law_kernel.stats.cache_misses.values()),
    "module": kernel.__file__,
    "at_import": at_import,
    "versions": [len(k.signatures) for k in {_KERNELS}],
}}))
"""
)
"""The first-step script, reporting numba's cache statistics, where the kernel
came from and how many versions of each compiled kernel there are: after the
import (none: compiled on first use), and after the run (one each)."""


def _read_only(folder: Path) -> tuple[str, ...]:
    """A command prefix that runs its command with ``folder`` read-only. As a
    user, the folder's permissions do it; root writes through permissions, so
    for root the command runs in its own mount namespace with ``folder`` bind-
    mounted read-only (a read-only file system, as an installed image's)."""
    if os.geteuid() != 0:
        return ()
    if shutil.which("unshare") is None:
        pytest.skip("root without unshare(1): cannot make a folder read-only for root")
    probe = subprocess.run(
        ["unshare", "-m", "sh", "-c", "mount --bind / / 2>/dev/null"], capture_output=True
    )
    if probe.returncode != 0:
        pytest.skip("root without mount namespaces: cannot make a folder read-only for root")
    mount = 'mount --bind "$0" "$0" && mount -o remount,bind,ro "$0" "$0" && exec "$@"'
    return ("unshare", "-m", "sh", "-c", mount, str(folder))


@pytest.mark.slow
def test_the_first_step_does_not_compile_and_the_cache_goes_to_a_user_folder():
    """An installed package in a folder its user cannot write (a system-wide
    wheel), NUMBA_CACHE_DIR unset, each process with an empty user cache:

    * construction compiles the kernel, and the first step then costs at most
      10 times the median step (a compile in it would be 10^4 times). Measured
      about 7 times: the first call after construction still pays for memory
      the construction's churn left cold (page faults), which no warm-up
      removes; up to three processes (each with its own empty cache) keep that
      noise from failing the test, a compile would be in all three;
    * numba caches the kernel in the user's cache folder ($XDG_CACHE_HOME/numba),
      the package folder stays as it was;
    * a second process loads the kernel from that cache instead of compiling;
    * the import compiles nothing, and each compiled kernel has one version
      (``impedance/control/kernel_types.py``)."""
    base = Path(tempfile.mkdtemp(prefix="impedance-ro-"))
    try:
        site = base / "site"
        shutil.copytree(
            ROOT / "impedance", site / "impedance", ignore=shutil.ignore_patterns("__pycache__")
        )
        for name in ("urdf", "sims"):  # the wheel's data, where resources looks for it
            shutil.copytree(ROOT / name, site / "impedance" / "_data" / name)
        for path in [base, *base.rglob("*")]:
            path.chmod(0o755 if path.is_dir() else 0o644)
        for path in [site, *site.rglob("*")]:
            path.chmod(0o555 if path.is_dir() else 0o444)  # read-only
        prefix = _read_only(site)
        before = sorted(p.relative_to(site) for p in site.rglob("*"))
        ratios: list[float] = []
        for attempt in range(3):
            home = base / f"home{attempt}"
            home.mkdir()
            home.chmod(0o755)
            env = {
                key: value
                for key, value in os.environ.items()
                if key not in ("NUMBA_CACHE_DIR", "PYTHONPATH")
            }
            env.update(
                {"PYTHONPATH": str(site), "HOME": str(home), "XDG_CACHE_HOME": str(home / "cache")}
            )
            first = _python(_CACHE, env, prefix, cwd=str(base))
            assert first["module"].startswith(str(site))  # the read-only copy, not the work tree
            assert first["misses"] >= 1  # compiled, at construction
            assert first["at_import"] == [0, 0, 0, 0]  # nothing compiled by the import
            assert first["versions"] == [1, 1, 1, 1]  # one version each (kernel_types)
            ratios.append(first["first"] / first["median"])
            if ratios[-1] <= 10:
                break
        assert min(ratios) <= 10, ratios
        cached = list((home / "cache" / "numba").rglob("*.nbi"))
        assert cached, "no numba index in the user cache folder"
        assert sorted(p.relative_to(site) for p in site.rglob("*")) == before
        second = _python(_CACHE, env, prefix, cwd=str(base))
        assert second["hits"] >= 1
        assert second["misses"] == 0
    finally:
        for path in [base, *base.rglob("*")]:
            if path.is_dir():
                path.chmod(0o755)
        shutil.rmtree(base, ignore_errors=True)
