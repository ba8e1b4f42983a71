"""Benchmark of the real arms (issue: "The controller on real arms").

Prints, measured in one run on this machine:

1. the controller step latency (``TaskSpaceController._compute``, unchecked: the
   simulator's call; ``bench_step.py`` times the checked ``step``), median over
   many calls at states of a run, of: the adaptive law on the Panda's
   position task (m = 3, n = 7) with its posture task (target <= 40 us); on
   the Panda's pose task (m = 6, the scenario's); on the UR5's 6-D task
   (m = n = 6, target <= 40 us);
2. the wall time of the 12 s Panda scenario (``sims/panda_plane.toml``, 3
   laps) at the default accuracy, outputs included (``impedance.simulate`` of
   the loaded scenario: building the run, the path check, the integration,
   the outputs), median of several runs (target <= 1.5 s);
3. in the same run, the time of a plain NumPy + Pinocchio implementation of
   the same loop (``benchmarks/plain_arms.py``, no package code) integrated
   with ``solve_ivp``, with RK45 and with LSODA, each at the loosest
   tolerance of a ladder that makes it at least as accurate as the package
   (tool position against a tight DOP853 reference of the package), on the
   package's output grid; the ratio is taken to the faster of the two
   (target <= 0.5).

The table goes into ``docs/benchmark.md`` (section ``arms``, :mod:`page`)
unless ``--no-page``.

Usage: ``make bench-arms`` (``make bench`` runs it after the paper's) or
``.venv/bin/python benchmarks/bench_arms.py [--repeats N] [--calls N]``.
Timings on a shared machine are noisy: compare medians and ratios of one run.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import plain_arms
from bench_paper import PLAIN_METHODS, as_accurate, median_walls
from page import publish, table

from impedance import RobotModel, simulate
from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.scenario import load_scenario
from impedance.scenario.controllers import CONTROLLERS

TOLERANCE_LADDER = (
    (1e-5, 1e-8),
    (3e-6, 1e-9),
    (1e-6, 3e-10),
    (3e-7, 1e-10),
    (1e-7, 3e-11),
    (3e-8, 1e-11),
    (1e-8, 3e-12),
)
"""Tolerances tried for the plain loop, loosest first (one step looser than the
paper benchmark's: the Panda's loop is smoother at its scale)."""


def step_latency_us(controller, problem, result, calls: int) -> float:
    """Median latency [us] of ``controller.compute`` over ``calls`` calls, cycling
    through every tenth state of ``result`` (a run of ``problem``)."""
    contact, desired = problem.contact, problem.desired
    n = problem.plant.nq
    index = np.arange(0, len(result.t), 10)
    states = [
        (
            float(result.t[i]),
            result.q[i].copy(),
            result.dq[i].copy(),
            contact.force(float(result.t[i]), result.r[i]),
            desired.evaluate(float(result.t[i])),
            result.controller_state[i].copy(),
        )
        for i in index
    ]
    assert states[0][1].shape == (n,)
    samples = []
    clock = time.perf_counter_ns
    for k in range(calls):
        t, q, dq, f, reference, xc = states[k % len(states)]
        start = clock()
        controller._compute(t, q, dq, f, reference, xc)  # the unchecked hot path (ClosedLoop.rhs)
        samples.append(clock() - start)
    return statistics.median(samples) / 1e3


def position_task_controller(scenario) -> AdaptiveImpedanceController:
    """The Panda scenario's adaptive controller on the position task instead (x, y,
    z; m = 3, a four-dimensional null space for the posture task), same gains."""
    spec = scenario.build().controller.model.spec
    model = RobotModel.from_example_robot_data(
        spec.name, spec.frame, ("x", "y", "z"), spec.gravity, locked_joints=spec.locked_joints
    )
    data = dict(scenario.data)
    data["orientation"] = {**data["orientation"], "target_rpy": []}  # no angular rows
    controller = CONTROLLERS["adaptive"].build(data, model)
    assert isinstance(controller, AdaptiveImpedanceController)
    return controller


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per timing (median)")
    parser.add_argument("--calls", type=int, default=20000, help="controller calls to time")
    parser.add_argument("--no-page", action="store_true", help="print only (leave the page)")
    args = parser.parse_args(argv)

    panda, ur5 = load_scenario("panda_plane"), load_scenario("ur5_plane")
    panda_run, ur5_run = simulate(panda), simulate(ur5)
    panda_problem, ur5_problem = panda.build(), ur5.build()
    position = position_task_controller(panda)
    latency = {
        "Panda, adaptive, position task (m = 3) + posture": step_latency_us(
            position, panda_problem, panda_run, args.calls
        ),
        "Panda, adaptive, pose task (m = 6) + posture": step_latency_us(
            panda_problem.controller, panda_problem, panda_run, args.calls
        ),
        "UR5, adaptive, pose task (m = n = 6)": step_latency_us(
            ur5_problem.controller, ur5_problem, ur5_run, args.calls
        ),
    }

    horizon, dt = panda["simulation.horizon"], panda["simulation.sample_period"]
    tight = {"simulation.method": "DOP853", "simulation.rtol": 1e-11, "simulation.atol": 1e-13}
    reference = simulate(panda.with_overrides(tight))
    error = float(np.max(np.abs(panda_run.r - reference.r)))
    plain = as_accurate(  # method -> (rtol, atol, tool error)
        lambda rtol, atol, method: plain_arms.run(
            horizon=horizon, dt=dt, rtol=rtol, atol=atol, method=method
        ),
        reference.r,
        error,
        TOLERANCE_LADDER,
    )

    def plain_run(method: str):
        rtol, atol, _ = plain[method]
        return lambda: plain_arms.run(horizon=horizon, dt=dt, rtol=rtol, atol=atol, method=method)

    timed = median_walls(
        [lambda: simulate(panda), *(plain_run(method) for method in PLAIN_METHODS)], args.repeats
    )
    (wall, result), plain_timed = timed[0], dict(zip(PLAIN_METHODS, timed[1:], strict=True))

    rows = [
        (
            f"controller step, {name}, median of {args.calls}",
            f"{us:.1f} us",
            "" if "pose task (m = 6) +" in name else "<= 40 us",
        )
        for name, us in latency.items()
    ]
    rows.append(
        (
            f"Panda scenario, {horizon:g} s (3 laps), default accuracy (tool error {error:.1e} m), "
            f"outputs included ({result.stats['method']}, {result.stats['nfev']} evaluations)",
            f"{wall:.3f} s",
            "<= 1.5 s",
        )
    )
    for method, (plain_wall, _) in plain_timed.items():
        rtol, atol, plain_error = plain[method]
        rows.append(
            (
                f"plain NumPy + Pinocchio loop (`benchmarks/plain_arms.py`), {method}, as accurate "
                f"(tool error {plain_error:.1e} m at rtol {rtol:g}, atol {atol:g})",
                f"{plain_wall:.3f} s",
                "",
            )
        )
    fastest = min(plain_wall for plain_wall, _ in plain_timed.values())
    rows.append(("ratio package / faster plain", f"**{wall / fastest:.2f}**", "<= 0.5"))
    publish(
        "arms",
        [
            f"Medians of {args.repeats}, timed interleaved:",
            "",
            *table(["what", "measured", "target"], rows),
        ],
        write=not args.no_page,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
