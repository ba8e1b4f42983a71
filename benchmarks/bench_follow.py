"""Benchmark of surface following (issue #23): the wall time of the 10 s
sphere wipe (``sims/panda_sphere_wipe.toml``: a curved surface, the
orientation target from the measured force, the circle trajectory) against
the 10 s Panda press-and-slide on a plane (``sims/panda_approach_press_slide.toml``),
median of several runs of each, interleaved, in the same process (target:
ratio <= 2).

Usage: ``make bench-follow`` (``make bench`` runs it last) or
``.venv/bin/python benchmarks/bench_follow.py [--repeats N]``.
Timings on a shared machine are noisy: compare the ratio of one run.
"""

from __future__ import annotations

import argparse
import statistics
import time

from impedance import simulate
from impedance.scenario import load_scenario

SCENARIOS = ("panda_approach_press_slide", "panda_sphere_wipe", "ur5_cylinder_polish")
UNFOLLOWED = "panda_sphere_wipe, follow_surface = false"
"""The sphere wipe with the tool held at its nominal orientation: what following costs."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    scenarios = {name: load_scenario(name) for name in SCENARIOS}
    scenarios[UNFOLLOWED] = scenarios["panda_sphere_wipe"].with_overrides(
        {"orientation.follow_surface": False}
    )
    for scenario in scenarios.values():  # warm-up: compiled kernels, caches
        simulate(scenario.with_overrides({"simulation.horizon": 0.2}))
    walls: dict[str, list[float]] = {name: [] for name in scenarios}
    for _ in range(args.repeats):
        for name, scenario in scenarios.items():
            start = time.perf_counter()
            simulate(scenario)
            walls[name].append(time.perf_counter() - start)
    medians = {name: statistics.median(values) for name, values in walls.items()}
    for name, value in medians.items():
        print(f"{name:42s} {value:7.2f} s (median of {args.repeats})")
    ratio = medians["panda_sphere_wipe"] / medians["panda_approach_press_slide"]
    print(f"ratio panda_sphere_wipe / panda_approach_press_slide: {ratio:.2f} (target <= 2)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
