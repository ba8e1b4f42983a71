"""Benchmark of the controller in a real-time loop and of the sampled mode
(issue: "The controller as a library for real loops").

Prints, measured in one run on this machine:

1. the latency of ``TaskSpaceController.step`` (the public, checked call a
   1 kHz loop makes), over 10^5 steps at states of a run, as percentiles
   p50, p99 and the maximum, against the 1 ms budget of a 1 kHz loop, for the
   paper's arm (adaptive, m = n = 2), the Panda (``sims/panda_plane.toml``:
   pose task, m = 6, n = 7, posture in the null space) and the UR5
   (``sims/ur5_plane.toml``, m = n = 6); and the first step after
   construction against the median (the kernel is compiled when the
   controller is built);
2. the sampled mode on the paper scenario at 1 kHz (10 s, outputs included,
   median of several runs interleaved): the fixed-step RK4 hold against the
   adaptive hold (``simulation.hold = "adaptive"``: ``solve_ivp`` on every
   hold, the sampled mode before), the ratio (target >= 5), and each one's tip
   error against the continuous mode (target: no worse than the adaptive
   hold's 1.9e-5 m);
3. the same for ``sims/approach_press_slide.toml`` (unilateral table, a stiff
   regularised friction), where the RK4 hold divides its step;
4. the paper scenario on the MuJoCo plant (if installed), at 1 and 10 physics
   steps per control period.

Usage: ``make bench`` or ``.venv/bin/python benchmarks/bench_step.py [--steps N] [--repeats N]``.
Timings on a shared machine are noisy: compare medians and ratios of one run.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_paper import median_walls

from impedance import Measurement, simulate
from impedance.scenario import load_scenario

BUDGET_US = 1000.0
"""A 1 kHz loop's period [us]."""


def step_latencies(name: str, steps: int) -> tuple[np.ndarray, float]:
    """``steps`` latencies [us] of ``controller.step`` cycling through every
    tenth state of a run of scenario ``name``, and the first step's [us]
    after a fresh construction."""
    scenario = load_scenario(name).with_overrides({"simulation.horizon": 2.0})
    problem = scenario.build()
    result = simulate(problem)
    controller, contact, desired = problem.controller, problem.contact, problem.desired
    index = np.arange(0, len(result.t), 10)
    instants = [
        (
            Measurement(
                result.q[i].copy(),
                result.dq[i].copy(),
                contact.force(float(result.t[i]), result.r[i], result.dr[i]),
            ),
            desired.evaluate(float(result.t[i])),
        )
        for i in index
    ]
    fresh = scenario.build().controller  # constructed now: the first step is timed below
    clock = time.perf_counter_ns
    measurement, reference = instants[0]
    state = fresh.reset(measurement, reference)
    start = clock()
    fresh.step(state, measurement, reference, 1e-3)
    first = (clock() - start) / 1e3
    state = controller.reset(*instants[0])
    samples = np.empty(steps)
    for k in range(steps):
        measurement, reference = instants[k % len(instants)]
        start = clock()
        command = controller.step(state, measurement, reference, 1e-3)
        samples[k] = clock() - start
        state = command.state if k % len(instants) else controller.reset(measurement, reference)
    return samples / 1e3, first


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="steps timed per robot")
    parser.add_argument("--repeats", type=int, default=3, help="runs per timing (median)")
    args = parser.parse_args(argv)

    print(f"controller step latency over {args.steps} steps (budget {BUDGET_US:g} us at 1 kHz):")
    for label, name in (
        ("paper arm", "paper"),
        ("Panda pose", "panda_plane"),
        ("UR5", "ur5_plane"),
    ):
        us, first = step_latencies(name, args.steps)
        p50, p99, worst = np.percentile(us, 50), np.percentile(us, 99), us.max()
        print(
            f"  {label:11s} p50 {p50:6.1f} us  p99 {p99:6.1f} us  max {worst:7.1f} us  "
            f"({100 * p99 / BUDGET_US:4.1f} % of the budget at p99); first step after "
            f"construction {first:6.1f} us ({first / p50:4.1f} x p50; target <= 10)"
        )

    for name in ("paper", "approach_press_slide"):
        scenario = load_scenario(name)
        continuous = simulate(scenario)
        sampled = scenario.with_overrides({"simulation.mode": "sampled"})
        adaptive = sampled.with_overrides({"simulation.hold": "adaptive"})
        (fixed_wall, fixed), (adaptive_wall, old) = median_walls(
            [lambda s=sampled: simulate(s), lambda s=adaptive: simulate(s)], args.repeats
        )
        print(
            f"{name}, sampled at 1 kHz, {scenario['simulation.horizon']:g} s, outputs included "
            f"(median of {args.repeats}):\n"
            f"  RK4 hold:      {fixed_wall:6.3f} s  nfev {fixed.stats['nfev']:6d}  tip vs "
            f"continuous {np.abs(fixed.r - continuous.r).max():.2e} m"
            + (
                f"  holds refined {fixed.stats['refined_holds']}"
                if "refined_holds" in fixed.stats
                else ""
            )
            + "\n"
            f"  adaptive hold: {adaptive_wall:6.3f} s  nfev {old.stats['nfev']:6d}  tip vs "
            f"continuous {np.abs(old.r - continuous.r).max():.2e} m\n"
            f"  ratio adaptive / RK4: {adaptive_wall / fixed_wall:5.2f}"
            + ("   (target >= 5)" if name == "paper" else "")
            + f"   RK4 vs adaptive: tip {np.abs(fixed.r - old.r).max():.1e} m, "
            f"force {np.abs(fixed.f - old.f).max():.1e} N"
        )

    if importlib.util.find_spec("mujoco") is None:
        print("MuJoCo plant: not installed (pip install 'impedance[mujoco]')")
        return 0
    scenario = load_scenario("paper").with_overrides({"simulation.mode": "sampled"})
    for steps in (1, 10):
        pinocchio = scenario.with_overrides({"simulation.hold_steps": steps})
        mujoco = scenario.with_overrides({"plant.engine": "mujoco", "plant.timestep": 1e-3 / steps})
        (pin_wall, pin_run), (mj_wall, mj_run) = median_walls(
            [lambda s=pinocchio: simulate(s), lambda s=mujoco: simulate(s)], args.repeats
        )
        print(
            f"paper on MuJoCo, {steps} RK4 physics step(s) per 1 ms: {mj_wall:6.3f} s "
            f"(Pinocchio hold of {steps}: {pin_wall:6.3f} s); tips apart by "
            f"{np.abs(mj_run.r - pin_run.r).max():.1e} m"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
