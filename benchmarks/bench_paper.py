"""Benchmark of the paper scenario (issue: "Speed (a benchmark, not a timed test)").

Prints, measured in one run on this machine:

1. the controller's step latency (``AdaptiveImpedanceController._compute``, the
   unchecked evaluation the continuous simulation makes; ``bench_step.py`` times
   the checked ``step``),
   median over many calls at states taken from a paper run [us];
2. the wall time and real-time factor of the 10 s paper scenario at the
   default accuracy, outputs included (``impedance.simulate``), median
   of several runs;
3. in the same run, the wall time of ``sims/approach_press_slide.toml`` (10 s
   on a unilateral table with friction, contact events located), and its ratio
   to the paper run's (target <= 2);
4. in the same run, the time of the plain closed-form NumPy implementation
   (``benchmarks/plain_numpy.py``) integrated with ``solve_ivp``, with RK45
   and with LSODA, each at the loosest tolerance of a ladder that makes it at
   least as accurate as the package (tip position against a tight DOP853
   reference), on the package's output grid; the ratio is taken to the faster
   of the two;
5. the wall time of the light command-line calls (``impedance list``,
   ``impedance --help``, ``impedance --version``), each a fresh process of the
   installed console script, beside a bare ``python -c pass`` (the
   interpreter's own start-up), median of several calls.

The tables go into ``docs/benchmark.md`` (sections ``paper``, ``contact`` and
``cli``, :mod:`page`) unless ``--no-page``.

Usage: ``make bench`` or ``.venv/bin/python benchmarks/bench_paper.py [--repeats N] [--no-page]``.
Timings on a shared machine are noisy: compare medians and ratios of one run.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import plain_numpy
from page import publish, table

from impedance import simulate
from impedance.scenario import load_scenario

TOLERANCE_LADDER = (
    (3e-6, 1e-9),
    (1e-6, 3e-10),
    (3e-7, 1e-10),
    (1e-7, 3e-11),
    (3e-8, 1e-11),
    (1e-8, 3e-12),
    (3e-9, 1e-12),
)
PLAIN_METHODS = ("RK45", "LSODA")


def step_latency_us(calls: int) -> float:
    """Median latency of one controller evaluation [us] over ``calls`` calls,
    cycling through states of a 1 s paper run."""
    scenario = load_scenario("paper").with_overrides({"simulation.horizon": 1.0})
    problem = scenario.build()
    result = simulate(problem)
    controller, contact = problem.controller, problem.contact
    n = problem.plant.nq
    states = np.hstack([result.q, result.dq])[::10]
    xc = controller.initial_state(result.e[0], result.de[0])
    samples = []
    clock = time.perf_counter_ns
    for k in range(calls):
        i = k % len(states)
        t = float(result.t[::10][i])
        q, dq = states[i, :n], states[i, n:]
        f = contact.force(t, result.r[::10][i])
        reference = problem.desired.evaluate(t)
        start = clock()
        controller._compute(t, q, dq, f, reference, xc)  # the unchecked hot path (ClosedLoop.rhs)
        samples.append(clock() - start)
    return statistics.median(samples) / 1e3


CLI_CALLS = (["list"], ["--help"], ["--version"])
"""The command-line calls that must stay light (target <= 0.5 s each)."""


def cli_walls(repeats: int) -> dict[str, float]:
    """Median wall time [s] of each of :data:`CLI_CALLS`, and of ``python -c
    pass``, each a new process (calls interleaved)."""
    script = str(Path(sys.executable).parent / "impedance")
    commands = {"python -c pass": [sys.executable, "-c", "pass"]}
    commands.update({f"impedance {' '.join(a)}": [script, *a] for a in CLI_CALLS})
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeats):
        for name, argv in commands.items():
            start = time.perf_counter()
            subprocess.run(argv, check=True, capture_output=True)
            times[name].append(time.perf_counter() - start)
    return {name: statistics.median(ts) for name, ts in times.items()}


def as_accurate(run, reference_r, error, ladder=TOLERANCE_LADDER, methods=PLAIN_METHODS):
    """For each method, the loosest ``(rtol, atol)`` of ``ladder`` at which
    ``run(rtol, atol, method)`` is as accurate as ``error`` [m] (its ``r`` against
    ``reference_r``, up to rounding): ``{method: (rtol, atol, its error)}``."""
    found = {}
    for method in methods:
        for rtol, atol in ladder:
            plain_error = float(np.max(np.abs(run(rtol, atol, method).r - reference_r)))
            if plain_error <= error * 1.01:  # as accurate, up to rounding
                break
        found[method] = (rtol, atol, plain_error)
    return found


def median_walls(functions, repeats: int, clock=time.perf_counter) -> list[tuple[float, object]]:
    """Median time [s] (wall, or another ``clock``: ``time.process_time`` for
    the CPU time) and last output of each function, the calls interleaved so
    that drifting machine load affects all of them alike."""
    times: list[list[float]] = [[] for _ in functions]
    outputs: list[object] = [None] * len(functions)
    for _ in range(repeats):
        for i, fn in enumerate(functions):
            start = clock()
            outputs[i] = fn()
            times[i].append(clock() - start)
    return [(statistics.median(ts), out) for ts, out in zip(times, outputs, strict=True)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per timing (median)")
    parser.add_argument("--calls", type=int, default=20000, help="controller calls to time")
    parser.add_argument("--no-page", action="store_true", help="print only (leave the page)")
    args = parser.parse_args(argv)

    scenario = load_scenario("paper")
    horizon, dt = scenario["simulation.horizon"], scenario["simulation.sample_period"]
    tight = {"simulation.method": "DOP853", "simulation.rtol": 3e-12, "simulation.atol": 1e-14}
    reference = simulate(scenario.with_overrides(tight))

    latency = step_latency_us(args.calls)
    error = float(np.max(np.abs(simulate(scenario).r - reference.r)))
    plain = as_accurate(  # method -> (rtol, atol, tip error)
        lambda rtol, atol, method: plain_numpy.run(
            horizon=horizon, dt=dt, rtol=rtol, atol=atol, method=method
        ),
        reference.r,
        error,
    )

    def plain_run(method: str):
        rtol, atol, _ = plain[method]
        return lambda: plain_numpy.run(horizon=horizon, dt=dt, rtol=rtol, atol=atol, method=method)

    contact = load_scenario("approach_press_slide")
    timed = median_walls(
        [
            lambda: simulate(scenario),
            lambda: simulate(contact),
            *(plain_run(method) for method in PLAIN_METHODS),
        ],
        args.repeats,
    )
    (wall, result), (contact_wall, contact_result) = timed[0], timed[1]
    plain_timed = dict(zip(PLAIN_METHODS, timed[2:], strict=True))

    fastest = min(plain_wall for plain_wall, _ in plain_timed.values())
    rows = [
        (
            "controller evaluation (`AdaptiveImpedanceController._compute`, unchecked: the "
            f"simulator's), median of {args.calls}",
            f"{latency:.1f} us",
            "<= 20 us",
        ),
        (
            f"paper scenario, {horizon:g} s, default accuracy (tip error {error:.1e} m), outputs "
            f"included ({result.stats['method']}, {result.stats['nfev']} evaluations)",
            f"{wall:.3f} s",
            "<= 0.15 s",
        ),
    ]
    for method, (plain_wall, run) in plain_timed.items():
        rtol, atol, plain_error = plain[method]
        rows.append(
            (
                f"plain closed-form NumPy (`benchmarks/plain_numpy.py`), {method}, as accurate "
                f"(tip error {plain_error:.1e} m at rtol {rtol:g}, atol {atol:g}; "
                f"{run.nfev} evaluations)",
                f"{plain_wall:.3f} s",
                "",
            )
        )
    rows.append(("ratio package / faster plain", f"**{wall / fastest:.2f}**", "<= 0.5"))
    publish(
        "paper",
        [
            f"Medians of {args.repeats}, timed interleaved:",
            "",
            *table(["what", "measured", "target"], rows),
        ],
        write=not args.no_page,
    )
    events = contact_result.stats["contact_events"]
    publish(
        "contact",
        table(
            ["run", "wall", "evaluations"],
            [
                ("paper (10 s)", f"{wall:.3f} s", result.stats["nfev"]),
                (
                    f"approach_press_slide ({contact['simulation.horizon']:g} s, {events} contact "
                    "events, friction)",
                    f"{contact_wall:.3f} s",
                    contact_result.stats["nfev"],
                ),
                (
                    "ratio approach_press_slide / paper (target <= 2)",
                    f"**{contact_wall / wall:.2f}**",
                    "",
                ),
            ],
        ),
        write=not args.no_page,
    )
    cli_repeats = max(args.repeats, 7)
    rows = [
        (f"`{name}`", f"{cli_wall:.3f} s", "" if name.startswith("python") else "<= 0.5 s")
        for name, cli_wall in cli_walls(cli_repeats).items()
    ]
    publish(
        "cli",
        [
            f"Each call a new process, median of {cli_repeats}:",
            "",
            *table(["call", "wall", "target"], rows),
        ],
        write=not args.no_page,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
