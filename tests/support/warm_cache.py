"""Fill numba's cache: a short run of each kind of compiled code (the paper's
law, continuous and sampled, and a redundant arm's), then write the file named
by the first argument (in any case, so that nobody waits for a warm-up that
failed: the tests then compile as they would have).

Run by ``tests/conftest.py`` beside the test workers' collection: on a fresh
clone the workers, the notebook kernel and the tests' subprocesses would
otherwise each compile the same kernels at once (7 s of CPU apiece)."""

from __future__ import annotations

import sys
from pathlib import Path

import impedance


def warm() -> None:
    short = {"simulation.horizon": 0.01}
    impedance.simulate(impedance.load_scenario("paper").with_overrides(short))
    sampled = {**short, "simulation.mode": "sampled"}
    impedance.simulate(impedance.load_scenario("paper").with_overrides(sampled))
    impedance.simulate(impedance.load_scenario("panda_plane").with_overrides(short))


if __name__ == "__main__":
    try:
        warm()
    finally:
        Path(sys.argv[1]).write_text("done\n", encoding="utf-8")
