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
   median of several runs interleaved) with each hold: the fixed-step RK4
   and Heun holds against the adaptive hold (``simulation.hold = "adaptive"``:
   ``solve_ivp`` on every hold, the sampled mode before), the ratios (target
   >= 5), each one's tip error against the continuous mode (target: no worse
   than the adaptive hold's 1.9e-5 m), and the same run as one hand-inlined
   loop (``plain_sampled.py``: the floor of a Python loop over Pinocchio's
   calls, with none of the package's checks);
3. the same for ``sims/approach_press_slide.toml`` (unilateral table, a stiff
   regularised friction), where the fixed-step holds divide their step;
4. the paper scenario on the MuJoCo plant (if installed), at 1 and 10 physics
   steps per control period;
5. ``sims/panda_plane.toml`` in sampled mode (RK4 and Heun holds) against a
   MuJoCo operational-space loop on the same arm, payload, spring and
   reference (``plain_mujoco_opspace.py``, mjctrl's ``opspace.py`` style), as
   the time per 1 ms control step (issue target: the package <= 1.5 x the
   peer), with the package's step split into the controller's ``_step``, the
   plant's hold and the rest (the loop, its records and the outputs).

Usage: ``make bench`` or ``.venv/bin/python benchmarks/bench_step.py [--steps N] [--repeats N]
[--only latency,holds,mujoco,peer]``.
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
from plain_sampled import plain_sampled

from impedance import Measurement, simulate
from impedance.control.controller import TaskSpaceController
from impedance.scenario import load_scenario
from impedance.sim.hold import HOLD_METHODS, PinocchioPlant

PARTS = ("latency", "holds", "mujoco", "peer")
"""The sections ``--only`` selects (all by default)."""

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


def sampled_holds(name: str, repeats: int) -> None:
    """Scenario ``name`` in sampled mode at 1 kHz with each hold (and, for the
    paper, the hand-inlined loop of ``plain_sampled.py``), interleaved: wall
    times, ratios to the adaptive hold, accuracy against the continuous mode."""
    scenario = load_scenario(name)
    continuous = simulate(scenario)
    sampled = scenario.with_overrides({"simulation.mode": "sampled"})
    runs = {hold: sampled.with_overrides({"simulation.hold": hold}) for hold in HOLD_METHODS}
    calls = [lambda s=run: simulate(s) for run in runs.values()]
    plain = name == "paper"
    if plain:
        problem = runs["heun"].build()
        calls.append(lambda: plain_sampled(problem))
    timed = median_walls(calls, repeats)
    walls = {hold: wall for hold, (wall, _) in zip(runs, timed, strict=False)}
    results = {hold: out for hold, (_, out) in zip(runs, timed, strict=False)}
    adaptive = results["adaptive"]
    print(
        f"{name}, sampled at 1 kHz, {scenario['simulation.horizon']:g} s, outputs included "
        f"(median of {repeats}); ratio: the adaptive hold's time over each's:"
    )
    for hold in HOLD_METHODS:
        run = results[hold]
        extra = "" if hold == "adaptive" else f"  holds refined {run.stats['refined_holds']}"
        against = (
            ""
            if hold == "adaptive"
            else f"; vs adaptive: tip {np.abs(run.r - adaptive.r).max():.1e} m, "
            f"force {np.abs(run.f - adaptive.f).max():.1e} N"
        )
        print(
            f"  {hold:8s} {walls[hold]:6.3f} s  ratio {walls['adaptive'] / walls[hold]:4.2f}  "
            f"nfev {run.stats['nfev']:6d}  tip vs continuous "
            f"{np.abs(run.r - continuous.r).max():.2e} m{against}{extra}"
        )
    if plain:
        wall, tips = timed[-1]
        print(
            f"  plain loop (plain_sampled.py: Heun's arithmetic, no checks, no named "
            f"results, tips only) {wall:6.3f} s  ratio {walls['adaptive'] / wall:4.2f}  "
            f"tip vs the heun hold {np.abs(tips - results['heun'].r).max():.1e} m\n"
            f"  the package's heun run over the plain loop: {walls['heun'] / wall:4.2f} "
            f"(rk4: {walls['rk4'] / wall:4.2f}; target <= 1.2)\n"
            f"  target: >= 5 x the adaptive hold (the sampled mode before), at no more "
            f"than its {np.abs(adaptive.r - continuous.r).max():.2e} m from the continuous mode"
        )


def step_parts(scenario, steps: int) -> dict[str, float]:
    """The time per control step [us] of one sampled run of ``scenario``: the
    whole run, and in it the controller's ``_step`` and the plant's hold
    (``PinocchioPlant.advance``), timed by wrapping both (which adds a little to
    each); the rest is the loop's own (the instant's plant sample where the hold
    gives none, the records, the reference) and the outputs computed after it."""
    spent = {"controller _step": 0.0, "plant hold": 0.0}
    step, advance = TaskSpaceController._step, PinocchioPlant.advance
    clock = time.perf_counter

    def timed_step(self, *args):
        start = clock()
        out = step(self, *args)
        spent["controller _step"] += clock() - start
        return out

    def timed_advance(self, *args):
        start = clock()
        out = advance(self, *args)
        spent["plant hold"] += clock() - start
        return out

    TaskSpaceController._step, PinocchioPlant.advance = timed_step, timed_advance
    try:
        start = clock()
        simulate(scenario)
        spent["run"] = clock() - start
    finally:
        TaskSpaceController._step, PinocchioPlant.advance = step, advance
    return {name: 1e6 * value / steps for name, value in spent.items()}


def opspace_peer(repeats: int) -> None:
    """``panda_plane`` sampled (RK4, Heun) against the MuJoCo operational-space
    peer: time per control step, interleaved medians, and the package's split."""
    from plain_mujoco_opspace import check_model, plain_mujoco_opspace

    scenario = load_scenario("panda_plane").with_overrides({"simulation.mode": "sampled"})
    problem = scenario.build()
    steps = round(scenario["simulation.horizon"] / scenario["simulation.control_period"])
    posture = np.array(scenario["posture.rest"], dtype=float)
    target = problem.controller.orientation.target
    runs = {hold: scenario.with_overrides({"simulation.hold": hold}) for hold in ("rk4", "heun")}
    calls = [lambda s=run: simulate(s) for run in runs.values()]
    calls.append(lambda: plain_mujoco_opspace(problem, posture, target))
    timed = median_walls(calls, repeats)
    peer_wall, tips = timed[-1]
    peer = 1e6 * peer_wall / steps
    reference = problem.desired.evaluate(np.arange(len(tips)) * problem.options.sample_period).p
    print(
        f"panda_plane sampled at 1 kHz, {scenario['simulation.horizon']:g} s (median of "
        f"{repeats}, interleaved), per control step:\n"
        f"  MuJoCo operational-space peer (plain_mujoco_opspace.py: mj_step1, mj_jacBody, "
        f"mj_solveM, Λ, impedance + null-space posture, qfrc_bias, mj_step2) {peer:6.1f} us "
        f"(its M vs Pinocchio's {check_model(problem):.0e} relative; tip within "
        f"{np.abs(tips - reference)[200:].max():.1e} m of r_d after 1 s)"
    )
    for (hold, run), (wall, _) in zip(runs.items(), timed, strict=False):
        per = 1e6 * wall / steps
        parts = step_parts(run, steps)
        total = parts.pop("run")
        split = ", ".join(f"{name} {100 * us / total:.0f} %" for name, us in parts.items())
        rest = 100 * (1 - sum(parts.values()) / total)
        print(
            f"  package, {hold:4s} hold {per:6.1f} us  ratio to the peer {per / peer:4.2f} "
            f"(target <= 1.5); split of a wrapped run ({total:.1f} us a step): {split}, "
            f"the loop and the outputs {rest:.0f} %"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="steps timed per robot")
    parser.add_argument("--repeats", type=int, default=3, help="runs per timing (median)")
    parser.add_argument(
        "--only", default=",".join(PARTS), help=f"comma-separated sections of {PARTS}"
    )
    args = parser.parse_args(argv)
    only = set(args.only.split(","))

    if "latency" in only:
        latencies(args.steps)
    if "holds" in only:
        for name in ("paper", "approach_press_slide"):
            sampled_holds(name, args.repeats)
    if importlib.util.find_spec("mujoco") is None:
        print("MuJoCo plant: not installed (pip install 'impedance[mujoco]')")
        return 0
    if "mujoco" in only:
        mujoco_plant(args.repeats)
    if "peer" in only:
        opspace_peer(args.repeats)
    return 0


def latencies(steps: int) -> None:
    """Section 1: the controller's step latency on three arms."""
    print(f"controller step latency over {steps} steps (budget {BUDGET_US:g} us at 1 kHz):")
    for label, name in (
        ("paper arm", "paper"),
        ("Panda pose", "panda_plane"),
        ("UR5", "ur5_plane"),
    ):
        us, first = step_latencies(name, steps)
        p50, p99, worst = np.percentile(us, 50), np.percentile(us, 99), us.max()
        print(
            f"  {label:11s} p50 {p50:6.1f} us  p99 {p99:6.1f} us  max {worst:7.1f} us  "
            f"({100 * p99 / BUDGET_US:4.1f} % of the budget at p99); first step after "
            f"construction {first:6.1f} us ({first / p50:4.1f} x p50; target <= 10)"
        )


def mujoco_plant(repeats: int) -> None:
    """Section 4: the paper scenario on the MuJoCo plant."""
    scenario = load_scenario("paper").with_overrides({"simulation.mode": "sampled"})
    for steps in (1, 10):
        pinocchio = scenario.with_overrides({"simulation.hold_steps": steps})
        mujoco = scenario.with_overrides({"plant.engine": "mujoco", "plant.timestep": 1e-3 / steps})
        (pin_wall, pin_run), (mj_wall, mj_run) = median_walls(
            [lambda s=pinocchio: simulate(s), lambda s=mujoco: simulate(s)], repeats
        )
        print(
            f"paper on MuJoCo, {steps} RK4 physics step(s) per 1 ms: {mj_wall:6.3f} s "
            f"(Pinocchio hold of {steps}: {pin_wall:6.3f} s); tips apart by "
            f"{np.abs(mj_run.r - pin_run.r).max():.1e} m"
        )


if __name__ == "__main__":
    sys.exit(main())
