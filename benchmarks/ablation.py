"""What does the work in the adaptive law: the ablation tables of docs/baselines.md.

Runs every named bundled scenario (default: all of them; every one has a
contact) with the three controllers and the two ablations of the adaptive law
(``adaptive-frozen``: Â, B̂, ĉ held at their initial values; ``adaptive-c-only``:
only ĉ adapts), through :func:`impedance.studies.comparison.compare`, and
prints one Markdown table per scenario: the metrics of ``impedance compare``
(window: the scenario's metrics window) and how far each estimate moved over
the run (max over entries of max - min), then one line saying which part of
the law makes the adaptive law's difference against its frozen self::

    PYTHONPATH=. .venv/bin/python benchmarks/ablation.py [SCENARIO ...] [--set KEY=VALUE ...]

The numbers are deterministic (a re-run on another machine differs at the
integrator's tolerance, docs/testing.md), so the tables can be redone and
compared.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from impedance.resources import bundled_scenarios
from impedance.scenario import load_scenario
from impedance.studies.comparison import compare

KINDS = ("adaptive", "adaptive-c-only", "adaptive-frozen", "classical", "force-tracking")
ESTIMATES = ("A_hat", "B_hat", "c_hat")


def _moved(result, name: str) -> float:
    """max over entries of (max - min) over the run of diagnostic ``name``; nan if not recorded."""
    try:
        values = np.asarray(result.diagnostics[name])
    except KeyError:
        return float("nan")
    return float(np.ptp(values.reshape(len(values), -1), axis=0).max())


def _cell(value: float, scale: float = 1.0, digits: str = ".3g") -> str:
    return "n/a" if not np.isfinite(value) else format(value * scale, digits)


def table(name: str, overrides: dict[str, object]) -> str:
    """The Markdown table and verdict of one scenario."""
    scenario = load_scenario(name)
    if overrides:
        scenario = scenario.with_overrides(overrides)
    start = time.perf_counter()
    comparison = compare(scenario, KINDS, formats=())
    wall = time.perf_counter() - start
    window = next(iter(comparison.metrics.values())).window
    lines = [
        f"#### `{name}` (window {window[0]:g}-{window[1]:g} s)",
        "",
        "| controller | ‖e‖ rms [mm] | ‖e‖ max [mm] | normal-force err max [N] | "
        "‖f_d - f‖ max [N] | ΔÂ [1/s] | ΔB̂ [1/s²] | Δĉ [m/s²] | ĉ final [m/s²] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    rms = {}
    for kind in KINDS:
        m, result = comparison.metrics[kind], comparison.results[kind]
        rms[kind] = m.position_error_rms_window
        moved = [_moved(result, e) for e in ESTIMATES]
        try:
            c_final = np.asarray(result.diagnostics["c_hat"])[-1]
            final = "(" + ", ".join(f"{v:.3g}" for v in c_final) + ")"
        except KeyError:
            final = "n/a"
        flag = "" if m.complete else f" (stopped: {m.message[:40]})"
        lines.append(
            f"| {kind}{flag} | {_cell(m.position_error_rms_window, 1e3)} | "
            f"{_cell(m.position_error_max_window, 1e3)} | "
            f"{_cell(m.normal_force_error_max_window)} | "
            f"{_cell(m.force_error_norm_max_window)} | "
            + " | ".join(_cell(v, digits=".2g") for v in moved)
            + f" | {final} |"
        )
    full, c_only, frozen = rms["adaptive"], rms["adaptive-c-only"], rms["adaptive-frozen"]
    gap = frozen - full
    lines.append("")
    if abs(gap) <= 0.01 * max(full, 1e-12):
        verdict = "adaptation changes the rms error by under 1 %"
    else:
        share = (frozen - c_only) / gap
        verdict = (
            f"frozen - adaptive = {gap * 1e3:.3g} mm rms; ĉ alone gives {100 * share:.0f} % "
            f"of it, Â and B̂ the remaining {100 * (1 - share):.0f} % "
            f"(c-only - adaptive = {(c_only - full) * 1e3:.3g} mm)"
        )
    best = min(("classical", "force-tracking"), key=lambda k: rms[k])
    lines.append(
        f"Ablation: {verdict}. Best baseline: {best}, {rms[best] * 1e3:.3g} mm rms "
        f"({wall:.0f} s for the five runs)."
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*", help="bundled scenario names (default: all)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    overrides: dict[str, object] = {}
    for item in args.set:
        key, _, value = item.partition("=")
        overrides[key] = float(value)
    names = args.scenarios or list(bundled_scenarios())
    for name in names:
        print(table(name, overrides), end="\n\n", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
