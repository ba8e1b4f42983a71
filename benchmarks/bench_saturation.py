"""What the actuators' saturation and the run's saturation record cost (issue #22:
at most 5 % on the paper and Panda runs).

Times ``impedance.simulate`` (outputs included) of the paper scenario and
``sims/panda_plane.toml``, in continuous mode and in sampled mode (1 kHz, RK4
holds), median of ``--repeats`` runs after one warm-up, and prints one JSON
line of medians [s] of the process's CPU time (``time.process_time``: on a
shared machine the wall time also counts the waits for a core). With ``--ab``
each run is timed with the actuators on (``limits.torque = "model"``) and off
(``"none"``), alternating in one process: the saturation's own cost.

Run it once with the package before the change and once after, alternating
(``PYTHONPATH`` set to each tree), and compare the medians::

    PYTHONPATH=../old python benchmarks/bench_saturation.py
    PYTHONPATH=. python benchmarks/bench_saturation.py

Measured when the saturation came (issue #22; CPU time, two processes of each,
5 runs each, on the shared 2-core machine): the change's cost is within the
noise, new / old = 0.95 (paper, continuous), 0.98 (paper, sampled), 0.90
(Panda, continuous), 1.015 (Panda, sampled); with ``--ab`` (7 runs) actuators
on / off = 1.005, 1.012, 1.037, 1.021.

Timings on a shared machine are noisy: compare medians of runs interleaved.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

RUNS = {
    "paper continuous": ("paper", {}),
    "paper sampled": ("paper", {"simulation.mode": "sampled"}),
    "panda continuous": ("panda_plane", {}),
    "panda sampled": ("panda_plane", {"simulation.mode": "sampled"}),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="timed runs per scenario (median)")
    parser.add_argument("--only", default=",".join(RUNS), help="comma-separated run names")
    parser.add_argument("--ab", action="store_true", help="actuators on against off")
    args = parser.parse_args(argv)
    import impedance

    out = {}
    for label in args.only.split(","):
        name, overrides = RUNS[label]
        scenario = impedance.load_scenario(name).with_overrides(overrides)
        variants = {"": scenario}
        if args.ab:
            variants = {" on": scenario, " off": scenario.with_overrides({"limits.torque": "none"})}
        times: dict[str, list[float]] = {key: [] for key in variants}
        for variant in variants.values():
            impedance.simulate(variant)  # warm-up: numba's caches, imports
        for _ in range(args.repeats):
            for key, variant in variants.items():
                start = time.process_time()
                impedance.simulate(variant)
                times[key].append(time.process_time() - start)
        for key, values in times.items():
            out[label + key] = statistics.median(values)
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
