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
   CPU time, median of at least five runs interleaved) with each hold: the fixed-step RK4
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

The tables go into ``docs/benchmark.md`` (sections ``step``, ``holds``,
``mujoco`` and ``peer``, :mod:`page`) unless ``--no-page``.

Usage: ``make bench`` or ``.venv/bin/python benchmarks/bench_step.py [--steps N] [--repeats N]
[--only latency,holds,mujoco,peer] [--no-page]``.
Timings on a shared machine are noisy: compare medians and ratios of one run
(sections 2, 3 and 5 in CPU time, ``time.process_time``).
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
from page import publish, table
from plain_sampled import plain_sampled

from impedance import Measurement, simulate
from impedance.control.controller import TaskSpaceController
from impedance.scenario import load_scenario
from impedance.sim.hold import HOLD_METHODS, PinocchioPlant

PARTS = ("latency", "holds", "mujoco", "peer")
"""The sections ``--only`` selects (all by default)."""

BUDGET_US = 1000.0
"""A 1 kHz loop's period [us]."""
CPU_REPEATS = 5
"""The fewest runs of each loop in the sections timed in CPU time (``holds``,
``peer``: ``time.process_time``, interleaved medians; on a machine shared
with other jobs wall times drift by 2x, the CPU times and their ratios far less)."""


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


def sampled_holds(name: str, repeats: int) -> list[str]:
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
    repeats = max(repeats, CPU_REPEATS)
    timed = median_walls(calls, repeats, time.process_time)
    walls = {hold: wall for hold, (wall, _) in zip(runs, timed, strict=False)}
    results = {hold: out for hold, (_, out) in zip(runs, timed, strict=False)}
    adaptive = results["adaptive"]
    rows = []
    for hold in HOLD_METHODS:
        run = results[hold]
        versus = hold != "adaptive"
        rows.append(
            (
                hold,
                f"{walls[hold]:.3f} s",
                f"{walls['adaptive'] / walls[hold]:.2f}",
                run.stats["nfev"],
                f"{np.abs(run.r - continuous.r).max():.2e} m",
                f"{np.abs(run.r - adaptive.r).max():.1e} m" if versus else "",
                f"{np.abs(run.f - adaptive.f).max():.1e} N" if versus else "",
                run.stats["refined_holds"] if versus else "",
            )
        )
    lines = [
        f"`{name}`, sampled at 1 kHz, {scenario['simulation.horizon']:g} s, outputs included, "
        f"CPU time, median of {repeats}, interleaved (ratio: the adaptive hold's time over "
        "each's):",
        "",
        *table(
            [
                "hold",
                "CPU time",
                "ratio to adaptive",
                "plant evaluations",
                "tip vs continuous",
                "tip vs adaptive",
                "force vs adaptive",
                "holds divided",
            ],
            rows,
        ),
    ]
    if plain:
        wall, tips = timed[-1]
        lines += [
            "",
            f"The same run as one hand-inlined loop (`benchmarks/plain_sampled.py`: Heun's "
            f"arithmetic, tips only): {wall:.3f} s of CPU, {walls['adaptive'] / wall:.2f} "
            f"times faster than the adaptive hold, tips "
            f"{np.abs(tips - results['heun'].r).max():.1e} m from the Heun hold's. "
            f"The package's Heun run over it: **{walls['heun'] / wall:.2f}** "
            f"(RK4: {walls['rk4'] / wall:.2f}; target <= 1.2). Against the adaptive hold (the "
            f"sampled mode before): Heun **{walls['adaptive'] / walls['heun']:.2f}** times "
            f"faster, RK4 {walls['adaptive'] / walls['rk4']:.2f} (target >= 5).",
        ]
    return lines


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


def opspace_peer(repeats: int) -> list[str]:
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
    repeats = max(repeats, CPU_REPEATS)
    timed = median_walls(calls, repeats, time.process_time)
    peer_wall, tips = timed[-1]
    peer = 1e6 * peer_wall / steps
    reference = problem.desired.evaluate(np.arange(len(tips)) * problem.options.sample_period).p
    rows = [
        (
            "MuJoCo operational-space peer (`plain_mujoco_opspace.py`)",
            f"{peer:.1f} us",
            "1.00",
            f"its M vs Pinocchio's {check_model(problem):.0e} relative; tip within "
            f"{np.abs(tips - reference)[200:].max():.1e} m of r_d after 1 s",
        )
    ]
    for (hold, run), (wall, _) in zip(runs.items(), timed, strict=False):
        per = 1e6 * wall / steps
        parts = step_parts(run, steps)
        total = parts.pop("run")
        split = ", ".join(f"{name} {100 * us / total:.0f} %" for name, us in parts.items())
        rest = 100 * (1 - sum(parts.values()) / total)
        rows.append(
            (
                f"package, {hold} hold",
                f"{per:.1f} us",
                f"**{per / peer:.2f}**",
                f"split of a wrapped run ({total:.1f} us a step): {split}, the loop and the "
                f"outputs {rest:.0f} %",
            )
        )
    return [
        f"`panda_plane` sampled at 1 kHz, {scenario['simulation.horizon']:g} s, CPU time, "
        f"median of {repeats}, interleaved, per control step (target: the package <= 1.5 "
        "times the peer):",
        "",
        *table(["loop", "per step", "ratio to the peer", "notes"], rows, align="lrrl"),
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="steps timed per robot")
    parser.add_argument("--repeats", type=int, default=3, help="runs per timing (median)")
    parser.add_argument(
        "--only", default=",".join(PARTS), help=f"comma-separated sections of {PARTS}"
    )
    parser.add_argument("--no-page", action="store_true", help="print only (leave the page)")
    args = parser.parse_args(argv)
    only = set(args.only.split(","))

    write = not args.no_page
    if "latency" in only:
        publish("step", latencies(args.steps), write=write)
    if "holds" in only:
        lines = []
        for name in ("paper", "approach_press_slide"):
            lines += [*sampled_holds(name, args.repeats), ""]
        publish("holds", lines, write=write)
    if importlib.util.find_spec("mujoco") is None:
        print("MuJoCo plant: not installed (pip install 'impedance[mujoco]')")
        return 0
    if "mujoco" in only:
        publish("mujoco", mujoco_plant(args.repeats), write=write)
    if "peer" in only:
        publish("peer", opspace_peer(args.repeats), write=write)
    return 0


def latencies(steps: int) -> list[str]:
    """Section 1: the controller's step latency on three arms."""
    rows = []
    for label, name in (
        ("paper arm (m = n = 2)", "paper"),
        ("Panda, pose task (m = 6, n = 7, posture)", "panda_plane"),
        ("UR5 (m = n = 6)", "ur5_plane"),
    ):
        us, first = step_latencies(name, steps)
        p50, p99, worst = np.percentile(us, 50), np.percentile(us, 99), us.max()
        rows.append(
            (
                label,
                f"{p50:.0f} us",
                f"{p99:.0f} us ({100 * p99 / BUDGET_US:.0f} %)",
                f"{worst:.0f} us",
                f"{first / p50:.1f}",
            )
        )
    return [
        f"`step` over {steps} steps at states of a run (budget {BUDGET_US:g} us at 1 kHz):",
        "",
        *table(
            ["arm", "p50", "p99 (of the budget)", "max", "first step / p50 (target <= 10)"], rows
        ),
    ]


def mujoco_plant(repeats: int) -> list[str]:
    """Section 4: the paper scenario on the MuJoCo plant."""
    scenario = load_scenario("paper").with_overrides({"simulation.mode": "sampled"})
    rows = []
    for steps in (1, 10):
        pinocchio = scenario.with_overrides({"simulation.hold_steps": steps})
        mujoco = scenario.with_overrides({"plant.engine": "mujoco", "plant.timestep": 1e-3 / steps})
        (pin_wall, pin_run), (mj_wall, mj_run) = median_walls(
            [lambda s=pinocchio: simulate(s), lambda s=mujoco: simulate(s)], repeats
        )
        rows.append(
            (
                steps,
                f"{mj_wall:.3f} s",
                f"{pin_wall:.3f} s",
                f"{np.abs(mj_run.r - pin_run.r).max():.1e} m",
            )
        )
    return [
        f"The paper's 10 s run, sampled at 1 kHz, median of {repeats}:",
        "",
        *table(
            ["RK4 physics steps per 1 ms", "MuJoCo plant", "Pinocchio hold", "tips apart"], rows
        ),
    ]


if __name__ == "__main__":
    sys.exit(main())
