"""Sweep throughput: runs per minute with 1 and 2 workers, and what limits the speed-up.

A Monte Carlo sweep of the paper scenario (sims/paper.toml, full 10 s horizon)
under a seeded band-limited disturbance, ``--runs`` seeds (default 64), run
from scratch into a temporary folder, ``--repeat`` rounds (default 3) of each
worker count in turn; the numbers are the medians over rounds, so that a
drift of the machine's speed hits both worker counts alike. Every run costs
about the same, so the speed-up measures the executor, not load balance.
Wall time includes starting the workers and writing the tables and figures.
Before any timing, one run in this process loads what every later run reuses
(NumPy, SciPy, Pinocchio, the compiled adaptive law, matplotlib), so that
neither worker count pays those one-time costs for the other: forked workers
inherit them.

The speed-up is split into its two causes:

- **per-run cost**: the mean wall time of one run on its worker with 2 workers
  over the same with 1 (each run's record holds it). More than 1 when the two
  processes slow each other down.
- **the host's co-run penalty**, measured without any executor: ``--corun``
  runs (default 16) of the sweep's first tasks in this process alone, then the
  same in two independent processes at once; the ratio of their median run
  times. Measured before and after the sweeps.

``speed-up x per-run cost`` is the speed-up the executor would give if a run
cost the same with both cores busy: what the executor itself loses (start,
serial tail, load balance) is its distance from 2.

    make bench-sweep
    .venv/bin/python benchmarks/bench_sweep.py [--runs 64] [--workers 1,2] [--repeat 3]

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
import statistics
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

from impedance.studies.sweeps import RunTask, execute, plan_sweep, run_sweep


def _cpu_seconds() -> float:
    """User + system CPU time [s] of this process and its finished (reaped) children."""
    usage = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    return sum(u.ru_utime + u.ru_stime for u in usage)


def _run_times(tasks: list[RunTask]) -> list[float]:
    """Wall time [s] of each task run in this process."""
    times = []
    for task in tasks:
        start = time.perf_counter()
        execute(task)
        times.append(time.perf_counter() - start)
    return times


def corun_penalty(tasks: list[RunTask]) -> tuple[float, float]:
    """Median run time [s] alone, and its ratio with two independent processes
    running the same tasks at once (no executor between them)."""
    alone = statistics.median(_run_times(tasks))
    with ProcessPoolExecutor(2) as pool:
        pair = [pool.submit(_run_times, tasks) for _ in range(2)]
        together = statistics.median(t for future in pair for t in future.result())
    return alone, together / alone


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=64, help="runs (seeds) per sweep")
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    parser.add_argument("--horizon", type=float, default=10.0, help="simulated time per run [s]")
    parser.add_argument("--corun", type=int, default=16, help="runs per co-run probe (0: none)")
    parser.add_argument("--repeat", type=int, default=3, help="rounds of all worker counts")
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
    probe = list(plan.tasks[: args.corun])
    penalties = []

    def corun(when: str) -> None:
        if probe:
            alone, penalty = corun_penalty(probe)
            penalties.append(penalty)
            print(
                f"co-run probe {when}: {alone:.3f} s a run alone, x{penalty:.2f} with two "
                f"independent processes at once (ceiling {2 / penalty:.2f})"
            )

    print(f"load average before: {os.getloadavg()[0]:.2f}")
    corun("before")
    worker_counts = [int(w) for w in args.workers.split(",")]
    rounds: dict[int, list[dict[str, float]]] = {w: [] for w in worker_counts}
    for round_ in range(args.repeat):
        for workers in worker_counts:
            cpu = _cpu_seconds()
            with tempfile.TemporaryDirectory(prefix="bench-sweep-") as out:
                result = run_sweep(plan, out, workers=workers)
            run_time = statistics.fmean(result.run_times_s)
            cpu = _cpu_seconds() - cpu
            if result.ran != len(plan.tasks) or result.failed:
                print(f"unexpected: {result.ran} ran, {result.failed} incomplete", file=sys.stderr)
                return 1
            rounds[workers].append(
                {
                    "wall_time_s": result.wall_time_s,
                    "runs_per_min": result.throughput,
                    "cpu_s": cpu,
                    "mean_run_time_s": run_time,
                }
            )
            print(
                f"round {round_ + 1}, {workers} worker(s): {result.wall_time_s:5.1f} s, "
                f"{result.throughput:6.1f} runs/min, {run_time:.3f} s a run, "
                f"{cpu / result.wall_time_s:.2f} cores busy"
            )
    corun("after")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    numbers: dict[str, object] = {"runs": len(plan.tasks), "horizon_s": args.horizon}
    if penalties:
        numbers["corun_penalty"] = penalties
    median = {
        w: {key: statistics.median(r[key] for r in rows) for key in rows[0]}
        for w, rows in rounds.items()
    }
    for workers, row in median.items():
        numbers[str(workers)] = {**row, "rounds": rounds[workers]}
        print(f"{workers} worker(s), median of {args.repeat}: {row['runs_per_min']:.1f} runs/min")
    if 1 in median:
        for workers, row in median.items():
            if workers == 1:
                continue
            speedups = [
                r["runs_per_min"] / one["runs_per_min"]
                for r, one in zip(rounds[workers], rounds[1], strict=True)
            ]
            speedup = row["runs_per_min"] / median[1]["runs_per_min"]
            cost = row["mean_run_time_s"] / median[1]["mean_run_time_s"]
            numbers[str(workers)].update(
                speedup=speedup, round_speedups=speedups, run_cost_ratio=cost
            )
            print(
                f"speed-up with {workers} workers: {speedup:.2f} (rounds: "
                f"{', '.join(f'{x:.2f}' for x in speedups)}); a run cost x{cost:.2f} of its "
                f"time alone; at equal cost the speed-up would be {speedup * cost:.2f}"
            )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(numbers, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
