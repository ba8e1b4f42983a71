"""Sweep throughput: runs per minute with 1 and 2 worker processes.

A Monte Carlo sweep of the paper scenario (sims/paper.toml, full 10 s horizon)
under a seeded band-limited disturbance, ``--runs`` seeds (default 64), run
from scratch into a temporary folder once per worker count. Every run costs
about the same, so the speed-up measures the executor, not load balance.
Wall time includes starting the workers and writing the tables and figures.
Before any timing, one run in this process loads what every later run reuses
(NumPy, SciPy, Pinocchio, the compiled adaptive law, matplotlib), so that
neither worker count pays those one-time costs for the other: forked workers
inherit them.

    .venv/bin/python benchmarks/bench_sweep.py [--runs 64] [--workers 1,2] [--horizon 10]

Target (issue 6): a speed-up of at least 1.8 with 2 workers on 2 cores. The
machine must be otherwise idle for the number to mean anything: the script
prints the load average, and the CPU time used per wall second ("cores
busy": about 2 for 2 workers when nothing else competes for the cores).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile

from impedance.sweep import plan_sweep, run_sweep


def _cpu_seconds() -> float:
    """User + system CPU time [s] of this process and its finished (reaped) children."""
    usage = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    return sum(u.ru_utime + u.ru_stime for u in usage)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=64, help="runs (seeds) per sweep")
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    parser.add_argument("--horizon", type=float, default=10.0, help="simulated time per run [s]")
    parser.add_argument("--json", metavar="FILE", help="also write the numbers as JSON")
    args = parser.parse_args(argv)
    plan = plan_sweep(
        "paper",
        {"disturbance.kind": ["band_limited"], "simulation.horizon": [args.horizon]},
        seeds=args.runs,
    )
    print(f"{plan.describe()}, paper.toml, horizon {args.horizon:g} s; {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory(prefix="bench-sweep-warmup-") as out:
        run_sweep(plan_sweep("paper", {"simulation.horizon": [0.1]}), out)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    numbers = {}
    for workers in (int(w) for w in args.workers.split(",")):
        cpu = _cpu_seconds()
        with tempfile.TemporaryDirectory(prefix="bench-sweep-") as out:
            result = run_sweep(plan, out, workers=workers)
        cpu = _cpu_seconds() - cpu
        if result.ran != len(plan.tasks) or result.failed:
            print(f"unexpected: {result.ran} ran, {result.failed} incomplete", file=sys.stderr)
            return 1
        busy = cpu / result.wall_time_s
        numbers[workers] = {
            "wall_time_s": result.wall_time_s,
            "runs_per_min": result.throughput,
            "cpu_s": cpu,
        }
        print(
            f"{workers} worker(s): {result.wall_time_s:7.1f} s, {result.throughput:6.1f} runs/min, "
            f"{cpu:6.1f} CPU s ({busy:.2f} cores busy)"
        )
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    if 1 in numbers:
        for workers, row in numbers.items():
            if workers != 1:
                speedup = row["runs_per_min"] / numbers[1]["runs_per_min"]
                row["speedup"] = speedup
                print(f"speed-up with {workers} workers: {speedup:.2f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"runs": len(plan.tasks), "horizon_s": args.horizon, **numbers}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
